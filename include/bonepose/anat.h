/*
 * anat.h - anatomical frames and the Grood & Suntay knee joint coordinate
 * system, exactly as conventions.md defines them.
 *
 * Frames are right-handed with X anterior, Y proximal, Z to the subject's
 * right on both legs.  side is BP_RIGHT or BP_LEFT: on a left leg the
 * medial-lateral hints are mirrored so that Z still points to the right,
 * and the joint angles and translations keep their clinical meaning (see
 * bp_grood_suntay()).
 */
#ifndef BONEPOSE_ANAT_H
#define BONEPOSE_ANAT_H

#include "bonepose/geom.h"

#pragma GCC visibility push(default)

#define BP_RIGHT 1
#define BP_LEFT (-1)

/* Below this |e3 x e1| the floating axis is taken as undefined (the
 * abduction would exceed about 84 deg; numerics-notes.md). */
#define BP_JCS_MIN_FLOATING 0.1

/*
 * Femur: origin at the midpoint of LE and ME, Y towards FH, Z perpendicular
 * to Y in the plane of FH, LE, ME pointing right (ME to LE on a right leg),
 * X = Y x Z.  BP_OK, BP_EINVAL (a NaN landmark) or BP_EDEGEN (collinear
 * landmarks); the pose is NaN unless BP_OK.
 */
int bp_femur_frame(struct bp_pose *P, const double FH[3], const double LE[3],
                   const double ME[3], int side);

/*
 * Tibia: origin at the midpoint of MC and LC, Y from the midpoint of MM and
 * LM towards the origin, Z perpendicular to Y in the plane of Y and LC - MC
 * pointing right, X = Y x Z.
 */
int bp_tibia_frame(struct bp_pose *P, const double MC[3], const double LC[3],
                   const double MM[3], const double LM[3], int side);

/* Knee kinematics: degrees and millimetres. */
struct bp_jcs {
	double flexion;    /* positive in flexion */
	double abduction;  /* positive in abduction (valgus) */
	double internal;   /* positive in internal rotation of the tibia */
	double anterior;   /* tibia anterior of the femur, along e2 */
	double proximal;   /* along e3 (the tibial long axis) */
	double medial;     /* tibia medial, along -e1 (right leg) */
};

/*
 * Grood & Suntay (1983): e1 = Z_f, e3 = Y_t, e2 = unit(e3 x e1);
 * flexion = atan2(-(e2.Y_f), e2.X_f), abduction = asin(-(e1.e3)),
 * internal = atan2(e2.Z_t, e2.X_t); O_t - O_f = q1 e1 + q2 e2 + q3 e3
 * (non-orthogonal decomposition), anterior = q2, proximal = q3,
 * medial = -q1.  On a left knee abduction, internal and medial change sign
 * (mirror image of the right knee).  Returns BP_OK, BP_EINVAL (NaN input)
 * or BP_EDEGEN (floating axis undefined); all fields are NaN unless BP_OK.
 */
int bp_grood_suntay(struct bp_jcs *out, const struct bp_pose *femur,
                    const struct bp_pose *tibia, int side);

#pragma GCC visibility pop

#endif
