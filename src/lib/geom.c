/*
 * geom.c - small 3-D geometry (see geom.h).
 */
#include "bonepose/error.h"
#include "bonepose/geom.h"

#include <math.h>
#include <string.h>

void bp_vec_set(double v[3], double x, double y, double z)
{
	v[0] = x;
	v[1] = y;
	v[2] = z;
}

void bp_vec_copy(double out[3], const double a[3])
{
	memmove(out, a, 3 * sizeof *a);
}

void bp_vec_add(double out[3], const double a[3], const double b[3])
{
	out[0] = a[0] + b[0];
	out[1] = a[1] + b[1];
	out[2] = a[2] + b[2];
}

void bp_vec_sub(double out[3], const double a[3], const double b[3])
{
	out[0] = a[0] - b[0];
	out[1] = a[1] - b[1];
	out[2] = a[2] - b[2];
}

void bp_vec_scale(double out[3], const double a[3], double s)
{
	out[0] = a[0] * s;
	out[1] = a[1] * s;
	out[2] = a[2] * s;
}

void bp_vec_axpy(double out[3], const double a[3], double s, const double b[3])
{
	out[0] = a[0] + s * b[0];
	out[1] = a[1] + s * b[1];
	out[2] = a[2] + s * b[2];
}

double bp_vec_dot(const double a[3], const double b[3])
{
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

void bp_vec_cross(double out[3], const double a[3], const double b[3])
{
	double x = a[1] * b[2] - a[2] * b[1];
	double y = a[2] * b[0] - a[0] * b[2];
	double z = a[0] * b[1] - a[1] * b[0];
	out[0] = x;
	out[1] = y;
	out[2] = z;
}

double bp_vec_norm(const double a[3])
{
	return sqrt(bp_vec_dot(a, a));
}

double bp_vec_dist(const double a[3], const double b[3])
{
	double d[3];
	bp_vec_sub(d, a, b);
	return bp_vec_norm(d);
}

double bp_vec_normalize(double v[3])
{
	double n = bp_vec_norm(v);
	if (n > 0)
		bp_vec_scale(v, v, 1.0 / n);
	return n;
}

int bp_vec_isfinite(const double v[3])
{
	return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

void bp_mat_identity(double M[9])
{
	static const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
	memcpy(M, I, sizeof I);
}

void bp_mat_col(double out[3], const double M[9], int j)
{
	out[0] = M[j];
	out[1] = M[3 + j];
	out[2] = M[6 + j];
}

void bp_mat_set_cols(double M[9], const double x[3], const double y[3],
                     const double z[3])
{
	int i;
	for (i = 0; i < 3; i++) {
		M[3 * i] = x[i];
		M[3 * i + 1] = y[i];
		M[3 * i + 2] = z[i];
	}
}

void bp_mat_mul(double out[9], const double A[9], const double B[9])
{
	double C[9];
	int i, j;
	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++)
			C[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] +
			               A[3 * i + 2] * B[6 + j];
	memcpy(out, C, sizeof C);
}

void bp_mat_tmul(double out[9], const double A[9], const double B[9])
{
	double C[9];
	int i, j;
	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++)
			C[3 * i + j] = A[i] * B[j] + A[3 + i] * B[3 + j] +
			               A[6 + i] * B[6 + j];
	memcpy(out, C, sizeof C);
}

void bp_mat_transpose(double out[9], const double A[9])
{
	double T[9];
	int i, j;
	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++)
			T[3 * j + i] = A[3 * i + j];
	memcpy(out, T, sizeof T);
}

void bp_mat_vec(double out[3], const double M[9], const double v[3])
{
	double r[3];
	r[0] = M[0] * v[0] + M[1] * v[1] + M[2] * v[2];
	r[1] = M[3] * v[0] + M[4] * v[1] + M[5] * v[2];
	r[2] = M[6] * v[0] + M[7] * v[1] + M[8] * v[2];
	bp_vec_copy(out, r);
}

void bp_mat_tvec(double out[3], const double M[9], const double v[3])
{
	double r[3];
	r[0] = M[0] * v[0] + M[3] * v[1] + M[6] * v[2];
	r[1] = M[1] * v[0] + M[4] * v[1] + M[7] * v[2];
	r[2] = M[2] * v[0] + M[5] * v[1] + M[8] * v[2];
	bp_vec_copy(out, r);
}

double bp_mat_det(const double M[9])
{
	return M[0] * (M[4] * M[8] - M[5] * M[7]) -
	       M[1] * (M[3] * M[8] - M[5] * M[6]) +
	       M[2] * (M[3] * M[7] - M[4] * M[6]);
}

void bp_mat_rot_axis(double R[9], const double axis[3], double angle)
{
	double c = cos(angle), s = sin(angle), t = 1.0 - c;
	double x = axis[0], y = axis[1], z = axis[2];
	R[0] = t * x * x + c;
	R[1] = t * x * y - s * z;
	R[2] = t * x * z + s * y;
	R[3] = t * x * y + s * z;
	R[4] = t * y * y + c;
	R[5] = t * y * z - s * x;
	R[6] = t * x * z - s * y;
	R[7] = t * y * z + s * x;
	R[8] = t * z * z + c;
}

void bp_mat_rot_x(double R[9], double a)
{
	static const double ax[3] = {1, 0, 0};
	bp_mat_rot_axis(R, ax, a);
}

void bp_mat_rot_y(double R[9], double a)
{
	static const double ax[3] = {0, 1, 0};
	bp_mat_rot_axis(R, ax, a);
}

void bp_mat_rot_z(double R[9], double a)
{
	static const double ax[3] = {0, 0, 1};
	bp_mat_rot_axis(R, ax, a);
}

double bp_mat_orth_error(const double R[9])
{
	double P[9], e = 0;
	int i;
	bp_mat_tmul(P, R, R);
	for (i = 0; i < 9; i++) {
		double d = fabs(P[i] - ((i % 4 == 0) ? 1.0 : 0.0));
		if (d > e)
			e = d;
	}
	if (fabs(bp_mat_det(R) - 1.0) > e)
		e = fabs(bp_mat_det(R) - 1.0);
	return e;
}

void bp_pose_apply(double out[3], const struct bp_pose *P, const double p[3])
{
	double r[3];
	bp_mat_vec(r, P->R, p);
	bp_vec_add(out, r, P->o);
}

void bp_pose_apply_inv(double out[3], const struct bp_pose *P,
                       const double p[3])
{
	double d[3];
	bp_vec_sub(d, p, P->o);
	bp_mat_tvec(out, P->R, d);
}

void bp_pose_compose(struct bp_pose *out, const struct bp_pose *A,
                     const struct bp_pose *B)
{
	struct bp_pose C;
	bp_mat_mul(C.R, A->R, B->R);
	bp_pose_apply(C.o, A, B->o);
	*out = C;
}

void bp_pose_invert(struct bp_pose *out, const struct bp_pose *P)
{
	struct bp_pose C;
	bp_mat_transpose(C.R, P->R);
	bp_mat_vec(C.o, C.R, P->o);
	bp_vec_scale(C.o, C.o, -1.0);
	*out = C;
}

void bp_pose_identity(struct bp_pose *P)
{
	bp_vec_set(P->o, 0, 0, 0);
	bp_mat_identity(P->R);
}

void bp_pose_set_nan(struct bp_pose *P)
{
	int i;
	for (i = 0; i < 3; i++)
		P->o[i] = NAN;
	for (i = 0; i < 9; i++)
		P->R[i] = NAN;
}

int bp_frame_yz(struct bp_pose *P, const double o[3], const double ydir[3],
                const double zhint[3])
{
	double x[3], y[3], z[3];
	double ny, nz;
	if (!bp_vec_isfinite(o) || !bp_vec_isfinite(ydir) ||
	    !bp_vec_isfinite(zhint)) {
		bp_pose_set_nan(P);
		return BP_EINVAL;
	}
	bp_vec_copy(y, ydir);
	ny = bp_vec_normalize(y);
	/* z = zhint minus its component along y. */
	bp_vec_axpy(z, zhint, -bp_vec_dot(zhint, y), y);
	nz = bp_vec_norm(z);
	if (ny == 0 || nz <= 1e-9 * bp_vec_norm(zhint)) {
		bp_pose_set_nan(P);
		return BP_EDEGEN;
	}
	bp_vec_scale(z, z, 1.0 / nz);
	bp_vec_cross(x, y, z);
	bp_mat_set_cols(P->R, x, y, z);
	bp_vec_copy(P->o, o);
	return BP_OK;
}
