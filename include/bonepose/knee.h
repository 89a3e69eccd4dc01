/*
 * knee.h - knee joint models for multi-body kinematic optimisation: the
 * pose J(q; theta) of the tibia anatomical frame in the femur anatomical
 * frame as a function of the joint's degrees of freedom q and of its
 * parameters theta, with analytic derivatives dJ/dq and (for the models a
 * trial can calibrate) dJ/dtheta.  chain.h fits femur and tibia poses
 * through such a model (Lu & O'Connor 1999, J Biomech 32:129-134; knee
 * models after Richard et al. 2016; review Begon et al. 2018).
 *
 * Models.  Rot_z, Rot_x, Rot_y are rotations about the femur frame's axes
 * (Z medio-lateral, pointing right; X anterior; Y proximal), Rot(u, a)
 * about the unit vector u, T(p) a translation, and J0 the static's
 * relative pose (below).  Angles are radians, lengths mm.
 *   free       6 DoF, q = (a, b, g, tx, ty, tz):
 *              J = T(t) T(c) Rot_z(a) Rot_x(b) Rot_y(g) T(-c) J0.
 *              Fitting it is two independent single-segment fits.
 *   spherical  3 rotations about a centre c fixed in the femur and (through
 *              J0) in the tibia, q = (a, b, g):
 *              J = T(c) Rot_z(a) Rot_x(b) Rot_y(g) T(-c) J0, a Cardan
 *              sequence of flexion about the femoral medio-lateral axis,
 *              ab/adduction about the floating antero-posterior axis and
 *              rotation about the tibial long axis (relative to the
 *              static), singular only at b = +-90 deg.
 *   universal  q = (a, b): J = T(c) Rot_z(a) Rot_x(b) T(-c) J0, flexion
 *              about the femoral medio-lateral axis through c, then
 *              ab/adduction about the floating antero-posterior axis; the
 *              tibia's axial rotation is that of the static.
 *   hinge      q = (a): J = T(c) Rot(u, a) T(-c) J0, c a point of the axis
 *              and u its unit direction, both in the femur frame.
 *   linkage    q = (flexion): the four-bar linkage of fbl.h,
 *              J = F(q) E, F(q) = bp_fbl_solve() and E a constant offset of
 *              the tibia (below).
 *
 * How a model is tied to the static.  J0 is the pose of the tibia
 * anatomical frame in the femur anatomical frame in the static trial (both
 * frames from the static's landmarks, anat.h): for the rotation models
 * J(0) = J0 exactly, whatever theta, so q is the motion from the static
 * and the markers' local coordinates are those of the static.  The
 * linkage has its own tibia: the static's is taken to differ from it by a
 * rigid offset E fixed in the tibia (landmark placement, the model's
 * idealisation), carried unchanged at every flexion: E = F(q0)^-1 J0, so
 * that J(q0) = J0 exactly.  q0 is the model's flexion at the static.  For
 * the simulation's static (fblgen --static) the knee is at flexion 0 and
 * the model's tibia is the anatomical one: give q0 = 0, and E is the
 * identity to rounding.  For real data q0 is not known:
 * bp_knee_init_linkage() then takes the flexion that brings given tibia
 * points (markers or landmarks, in the tibia frame) closest, in least
 * squares, to where the static has them, and reports the remaining RMS
 * distance; E takes up the rest, so the assumption is that the static's
 * tibia is the model's up to a constant rigid offset.
 *
 * Derivatives.  The derivative of J along one coordinate (q_k or theta_l)
 * is written as a pair (w, v) in the femur frame: dR/dq_k = [w]x R (w is
 * the angular rate, rad per unit of q_k) and do/dq_k = v (mm per unit),
 * R and o being J's rotation and origin.  For the rotation models
 * dR/dq_k = [a_k]x R with a_1 = Z, a_2 = Rot_z(a) X, a_3 = Rot_z(a)
 * Rot_x(b) Y (hinge: a_1 = u), and v = a_k x (o - c - t).
 *
 * Calibration parameters theta (bp_knee_ntheta()): the spherical and
 * universal centre c (3: dtheta = dc); the hinge's axis, 4 local
 * coordinates about the current (u, c) with (e1, e2) = bp_knee_hinge_basis(u):
 * u <- unit(u + t1 e1 + t2 e2), c <- c + t3 e1 + t4 e2.  The position of c
 * along the axis changes nothing (a rotation about u commutes with a
 * translation along u), so it is not a parameter.
 *
 * A struct bp_knee is plain data (no pointers): copy it by assignment.
 * The linkage keeps which closure root it follows (fbl.h), so evaluating
 * it changes the struct; bp_knee_reset() forgets the root.
 */
#ifndef BONEPOSE_KNEE_H
#define BONEPOSE_KNEE_H

#include <stddef.h>

#include "bonepose/error.h"
#include "bonepose/fbl.h"
#include "bonepose/geom.h"

#pragma GCC visibility push(default)

enum bp_knee_model {
	BP_KNEE_FREE = 0,
	BP_KNEE_SPHERICAL,
	BP_KNEE_UNIVERSAL,
	BP_KNEE_HINGE,
	BP_KNEE_LINKAGE
};

/* The most degrees of freedom (free) and calibration parameters (hinge). */
#define BP_KNEE_MAXDOF 6
#define BP_KNEE_MAXTHETA 4

/* "free", "spherical", "universal", "hinge", "linkage"; NULL if unknown. */
const char *bp_knee_model_name(enum bp_knee_model m);
/* BP_OK, or BP_EINVAL for an unknown name (case-insensitive). */
int bp_knee_model_parse(const char *name, enum bp_knee_model *m);
/* Degrees of freedom: 6, 3, 2, 1, 1 (0 for an unknown model). */
int bp_knee_ndof(enum bp_knee_model m);
/* Calibration parameters: 0, 3, 3, 4, 0. */
int bp_knee_ntheta(enum bp_knee_model m);

/* The parameters of a rotation model: what calibration fits, and what a
 * program prints and reads back (bp_knee_params_name/value/set). */
struct bp_knee_params {
	enum bp_knee_model model;
	double c[3];   /* free, spherical, universal: the centre; hinge: a point
	                  of the axis; femur anatomical frame, mm */
	double u[3];   /* hinge: the axis direction, unit, femur frame */
};

/* The printable parameters of p's model: cx cy cz (free, spherical,
 * universal), cx cy cz ux uy uz (hinge), none (linkage). */
size_t bp_knee_params_count(const struct bp_knee_params *p);
/* The name and value of printable parameter i (NULL and NaN beyond the
 * count). */
const char *bp_knee_params_name(const struct bp_knee_params *p, size_t i);
double bp_knee_params_value(const struct bp_knee_params *p, size_t i);
/* Set a printable parameter by name (case-insensitive).  BP_EINVAL: not a
 * parameter of the model. */
int bp_knee_params_set(struct bp_knee_params *p, const char *name, double v);
/* c = 0, u = Z (the femoral medio-lateral axis through the origin). */
void bp_knee_params_default(struct bp_knee_params *p,
                            enum bp_knee_model model);
/* The parameters of model from the femoral epicondyles le and me (femur
 * anatomical frame, mm), as a static posture gives them: the centre c at
 * their midpoint, the hinge's axis u along le - me, signed to point to the
 * right (u_z >= 0).  BP_OK, or BP_EDEGEN when they coincide (u is then
 * not a direction). */
int bp_knee_params_epicondyles(struct bp_knee_params *p,
                               enum bp_knee_model model, const double le[3],
                               const double me[3]);

struct bp_knee {
	struct bp_knee_params par;
	struct bp_pose J0;   /* the static's tibia in the femur (see above) */
	struct bp_fbl fbl;   /* linkage: the model and its closure root */
	double q0;           /* linkage: the model's flexion at the static, rad
	                        (0 for the other models) */
	struct bp_pose E;    /* linkage: the offset F(q0)^-1 J0 (identity for
	                        the other models) */
};

/*
 * A rotation model (free, spherical, universal, hinge) from its parameters
 * and the static's relative pose J0.  u is normalised.  BP_OK, or
 * BP_EINVAL with a message in err (may be NULL): the linkage (use
 * bp_knee_init_linkage()), an unknown model, a non-finite parameter, a
 * null u (hinge), J0 not finite or its rotation not orthonormal to within
 * 1e-6.
 */
int bp_knee_init(struct bp_knee *k, const struct bp_knee_params *p,
                 const struct bp_pose *J0, struct bp_error *err);

/*
 * The linkage model m (bp_fbl_init()) tied to the static J0.  q0 finite
 * (rad): the model's flexion at the static, as for the simulation (0).
 * q0 NaN: found as the flexion in [-30, 150] deg minimising
 * sum |F(q) p_i - J0 p_i|^2 over the n points p (n x 3, tibia frame, mm;
 * the static's shank markers or tibia landmarks): a 1-degree grid, then
 * Gauss-Newton.  *match (may be NULL) receives the RMS of those distances
 * at q0 (mm; NaN when q0 was given and p is NULL).  BP_OK; BP_EINVAL (J0
 * as for bp_knee_init(), q0 NaN without points, NaN points);
 * BP_EDEGEN: the linkage does not close at the given q0 or anywhere in
 * the search range; with a message in err (may be NULL).  The model's
 * root is reset on return.
 */
int bp_knee_init_linkage(struct bp_knee *k, const struct bp_fbl *m,
                         const struct bp_pose *J0, double q0,
                         const double *p, size_t n, double *match,
                         struct bp_error *err);

/* Forget the linkage's closure root (the next evaluation takes the
 * physical one, fbl.h); nothing for the other models. */
void bp_knee_reset(struct bp_knee *k);

/* The derivative of a pose along one coordinate (see above). */
struct bp_knee_deriv {
	double w[3];   /* angular rate, femur frame: dR = [w]x R */
	double v[3];   /* rate of the origin, femur frame: do = v */
};

/*
 * J = J(q) (q: bp_knee_ndof() values); dq (may be NULL) the derivatives
 * along each q_k; dth (may be NULL; bp_knee_ntheta() entries) those along
 * the calibration parameters at their current values (for the linkage and
 * the free model there are none).  BP_OK; BP_EDEGEN when the linkage does
 * not close at q (or its fibres are parallel); BP_EINVAL for a non-finite
 * q.  J and the derivatives are NaN unless BP_OK.
 */
int bp_knee_eval(struct bp_knee *k, const double *q, struct bp_pose *J,
                 struct bp_knee_deriv *dq, struct bp_knee_deriv *dth);

/*
 * The coordinates q of the model nearest the relative pose Jm (tibia in
 * femur), as a start for a fit: free and spherical exactly (the Cardan
 * angles of R R0^T; free also the translation), universal the first two of
 * those angles; hinge the angle about u maximising tr(Rot(u, q)^T R R0^T),
 * q = atan2(u . w, tr M - u^T M u) with M = R R0^T and w the axial vector
 * of M - M^T; linkage the same about the linkage's fixed flexion axis,
 * from its pose at flexion 0.  Only the rotation is used except for the
 * free model.  BP_OK; BP_EINVAL for a non-finite Jm (q is NaN then).
 */
int bp_knee_project(const struct bp_knee *k, const struct bp_pose *Jm,
                    double *q);

/* The orthonormal pair perpendicular to the unit u that the hinge's
 * calibration parameters use: e1 from the coordinate axis least aligned
 * with u, e2 = u x e1. */
void bp_knee_hinge_basis(const double u[3], double e1[3], double e2[3]);

/*
 * Move the calibration parameters by dth (bp_knee_ntheta() values, local
 * coordinates as above) and return BP_OK, or BP_EINVAL (not calibratable,
 * non-finite dth, or the hinge's u + t1 e1 + t2 e2 null).
 */
int bp_knee_theta_step(struct bp_knee *k, const double *dth);

#pragma GCC visibility pop

#endif
