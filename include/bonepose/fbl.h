/*
 * fbl.h - the four-bar linkage (FBL) knee model of Gill & O'Connor (1996)
 * as used by Cereatti, Della Croce & Cappozzo (2006), Table 1.
 *
 * The anterior and posterior cruciate ligaments (ACL, PCL) are two
 * inextensible links; with the femoral link (the intercondylar roof, from
 * the ACL to the PCL femoral attachment) and the tibial link (the tibial
 * plateau, from the ACL to the PCL tibial attachment) they form a crossed
 * four-bar linkage.  The linkage has one degree of freedom: the knee
 * flexion angle drives it and the closure gives the tibia's position.
 *
 * Geometry.  The attachment points are given for the zero-offset model
 * (alpha0 = theta0 = 0): the femoral ones in the femur anatomical frame,
 * the tibial ones in the tibia anatomical frame; each pair must share its
 * z coordinate (the linkage plane is sagittal).  Each pair is moved along
 * its own line, about its midpoint, to the distance D_femur or D_tibia of
 * the parameters.  Then
 *   - alpha0 turns the linkage plane (and the femoral attachments) about
 *     the femur's long axis Y_f, so the flexion axis is the femoral
 *     medio-lateral axis turned by alpha0 in the transverse plane;
 *   - the tibial link moves in that plane: it turns by -flexion about the
 *     plane's normal (flexion positive, right-hand rule about Z pointing
 *     right, so that the shank swings back), and its position closes the
 *     linkage;
 *   - the tibia is fixed to its link turned by theta0 - alpha0 about its
 *     own long axis Y_t, so that in upright posture (flexion 0) the tibia
 *     is turned by exactly theta0 (internal rotation) about Y_t relative
 *     to the femur, and the linkage plane still holds the tibial
 *     attachments.
 * The orientation of the tibia relative to the femur is thus
 *   R = Ry(alpha0) Rz(-flexion) Ry(theta0 - alpha0).
 *
 * Closure.  With flexion given, the tibial link's direction w (length
 * D_tibia) is known; T_A is on the circle of radius L_ACL about F_A and on
 * the circle of radius L_PCL about F_P - w: two roots in closed form.  The
 * physical root has both tibial attachments on the distal side of the
 * femoral link's line (away from the femoral head) and the two fibres
 * crossed.  Later solutions follow the previous root (continuity).
 *
 * Lengths in mm; angles in degrees at this interface.
 */
#ifndef BONEPOSE_FBL_H
#define BONEPOSE_FBL_H

#include "bonepose/error.h"
#include "bonepose/geom.h"

#pragma GCC visibility push(default)

/* Table 1 of the paper (after Gill & O'Connor 1996). */
#define BP_FBL_L_ACL 29.9
#define BP_FBL_L_PCL 32.2
#define BP_FBL_D_FEMUR 12.7
#define BP_FBL_D_TIBIA 30.5
#define BP_FBL_ALPHA0 10.0
#define BP_FBL_THETA0 15.0

struct bp_fbl_params {
	double l_acl;    /* ACL length, mm */
	double l_pcl;    /* PCL length, mm */
	double d_femur;  /* distance of the femoral attachments, mm */
	double d_tibia;  /* distance of the tibial attachments, mm */
	double alpha0;   /* linkage plane about the femoral long axis, deg */
	double theta0;   /* tibia about its long axis, deg */
};

/* Table 1's values. */
void bp_fbl_params_default(struct bp_fbl_params *p);
/* Set a parameter by its name (L_ACL, L_PCL, D_femur, D_tibia, alpha0,
 * theta0; case-insensitive, '-' and '_' alike).  BP_EINVAL: unknown name. */
int bp_fbl_params_set(struct bp_fbl_params *p, const char *name, double v);
/* Check the values: lengths finite and positive, angles finite and within
 * (-90, 90).  Returns BP_OK or BP_EINVAL and, then, a message in err. */
int bp_fbl_params_check(const struct bp_fbl_params *p, struct bp_error *err);

/* Which root: the physical one at the first call, then continuity. */
struct bp_fbl {
	struct bp_fbl_params par;
	double fa[2], fp[2];   /* femoral attachments, linkage plane (x, y) */
	double ta[2], tp[2];   /* tibial attachments, tibial link (x, y) */
	double zf, zt;         /* z of the femoral and tibial pairs */
	double RL[9];          /* linkage plane in the femur: Ry(alpha0) */
	double RG[9];          /* tibia in its link: Ry(theta0 - alpha0) */
	int have_prev;
	double prev[2];        /* T_A of the previous solution */
};

/*
 * Set the model up from the parameters and the four attachment points of
 * the zero-offset model (femoral: femur frame; tibial: tibia frame).
 * BP_OK, or BP_EINVAL with a message: bad parameters, a pair not in one
 * sagittal plane (z differs by more than 1e-6 mm), coincident points, a
 * femoral link parallel to the femoral long axis.
 */
int bp_fbl_init(struct bp_fbl *m, const struct bp_fbl_params *p,
                const double acl_femur[3], const double pcl_femur[3],
                const double acl_tibia[3], const double pcl_tibia[3],
                struct bp_error *err);

/* Forget the previous solution (the next one is chosen as the first). */
void bp_fbl_reset(struct bp_fbl *m);

/*
 * The pose of the tibia anatomical frame in the femur anatomical frame at
 * the given flexion (deg).  BP_OK, or BP_EDEGEN when the linkage does not
 * close at this flexion (the pose is then NaN and the state unchanged).
 */
int bp_fbl_solve(struct bp_fbl *m, double flexion, struct bp_pose *tibia);

/*
 * As bp_fbl_solve(), and the derivative of the pose with respect to the
 * flexion in radians (the closure differentiated implicitly): dR/dflexion
 * = [w]x R and do/dflexion = v, with w (rad/rad) and v (mm/rad) in the
 * femur frame.  Differentiating |T_A - F_A| = L_ACL and |T_A + d - F_P| =
 * L_PCL (d the tibial link, turning at -1 rad/rad) gives two linear
 * equations in dT_A/dflexion whose determinant is the cross product of
 * the two fibres: BP_EDEGEN (NaN pose, w, v) when they are parallel to
 * within 1e-9 rad (the instant centre at infinity), as when the linkage
 * does not close.
 */
int bp_fbl_solve_deriv(struct bp_fbl *m, double flexion, struct bp_pose *tibia,
                       double w[3], double v[3]);

/*
 * The femur and tibia anatomical frames in the laboratory, as fblgen(1)
 * moves them: the femur turned by thigh (deg) about the laboratory Z axis
 * (positive when the knee moves anteriorly: hip flexion in the sagittal
 * plane), with its point fh (femur frame: the femoral head centre) at hip
 * (laboratory); the tibia the femur composed with bp_fbl_solve() at the
 * knee flexion (deg): tibia = femur * (tibia in femur).  BP_OK, or
 * BP_EDEGEN when the linkage does not close (both poses NaN, the state
 * unchanged).
 */
int bp_fbl_segments(struct bp_fbl *m, const double fh[3], const double hip[3],
                    double thigh, double flexion, struct bp_pose *femur,
                    struct bp_pose *tibia);

/* The attachment points of the model (with the offsets and the distances
 * applied): femoral ones in the femur frame, tibial ones in the tibia
 * frame.  Any pointer may be NULL. */
void bp_fbl_attachments(const struct bp_fbl *m, double acl_femur[3],
                        double pcl_femur[3], double acl_tibia[3],
                        double pcl_tibia[3]);

/* Both roots at a flexion (for tests): T_A in the linkage plane, and for
 * each root whether it is physical (distal and crossed).  Returns the
 * number of roots (0 or 2). */
int bp_fbl_roots(const struct bp_fbl *m, double flexion, double ta[2][2],
                 int physical[2]);

#pragma GCC visibility pop

#endif
