/*
 * geom.h - small 3-D geometry: vectors, 3x3 matrices, rigid poses.
 *
 * Vectors are double[3]; matrices are double[9] in row-major order; a
 * rotation matrix's columns are the axes of a frame in the coordinates of
 * the frame it is expressed in (as in pose streams, conventions.md).
 * Angles are radians here; the programs convert at their interfaces.
 */
#ifndef BONEPOSE_GEOM_H
#define BONEPOSE_GEOM_H

#pragma GCC visibility push(default)

/* A rigid pose: p_outer = R p_local + o. */
struct bp_pose {
	double o[3];  /* origin, mm */
	double R[9];  /* row-major; columns are the local axes */
};

void bp_vec_set(double v[3], double x, double y, double z);
void bp_vec_copy(double out[3], const double a[3]);
void bp_vec_add(double out[3], const double a[3], const double b[3]);
void bp_vec_sub(double out[3], const double a[3], const double b[3]);
void bp_vec_scale(double out[3], const double a[3], double s);
/* out = a + s b */
void bp_vec_axpy(double out[3], const double a[3], double s, const double b[3]);
double bp_vec_dot(const double a[3], const double b[3]);
void bp_vec_cross(double out[3], const double a[3], const double b[3]);
double bp_vec_norm(const double a[3]);
double bp_vec_dist(const double a[3], const double b[3]);
/* Normalise in place; returns the old length (0 leaves v as it is). */
double bp_vec_normalize(double v[3]);
int bp_vec_isfinite(const double v[3]);

void bp_mat_identity(double M[9]);
/* Column j of M. */
void bp_mat_col(double out[3], const double M[9], int j);
void bp_mat_set_cols(double M[9], const double x[3], const double y[3],
                     const double z[3]);
void bp_mat_mul(double out[9], const double A[9], const double B[9]);
/* out = A^T B */
void bp_mat_tmul(double out[9], const double A[9], const double B[9]);
void bp_mat_transpose(double out[9], const double A[9]);
void bp_mat_vec(double out[3], const double M[9], const double v[3]);
/* out = M^T v */
void bp_mat_tvec(double out[3], const double M[9], const double v[3]);
double bp_mat_det(const double M[9]);
/* Rotation by angle (rad) about a unit axis (Rodrigues). */
void bp_mat_rot_axis(double R[9], const double axis[3], double angle);
/* Rotations about the coordinate axes. */
void bp_mat_rot_x(double R[9], double angle);
void bp_mat_rot_y(double R[9], double angle);
void bp_mat_rot_z(double R[9], double angle);
/* max |R^T R - I| and |det R - 1|, for tests and checks. */
double bp_mat_orth_error(const double R[9]);

/* Local point to outer coordinates, and back. */
void bp_pose_apply(double out[3], const struct bp_pose *P, const double p[3]);
void bp_pose_apply_inv(double out[3], const struct bp_pose *P,
                       const double p[3]);
/* out = A B (B's local frame expressed through A into A's outer frame). */
void bp_pose_compose(struct bp_pose *out, const struct bp_pose *A,
                     const struct bp_pose *B);
void bp_pose_invert(struct bp_pose *out, const struct bp_pose *P);
void bp_pose_identity(struct bp_pose *P);
void bp_pose_set_nan(struct bp_pose *P);

/*
 * The frame built the way conventions.md builds anatomical frames: origin
 * o, Y along ydir, Z perpendicular to Y in the plane of ydir and zhint with
 * Z . zhint > 0, X = Y x Z.  Returns BP_OK, or BP_EDEGEN (and a NaN pose)
 * when ydir is null or zhint is (nearly) parallel to it: sin of the angle
 * between them below 1e-9.
 */
int bp_frame_yz(struct bp_pose *P, const double o[3], const double ydir[3],
                const double zhint[3]);

#pragma GCC visibility pop

#endif
