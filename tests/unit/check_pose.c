/*
 * check_pose.c - unit tests of the bone pose estimators (pose.h): exact
 * recovery of rigid motions and landmarks, SVD against Horn's quaternion
 * closed form (computed independently with GSL), reflections, missing and
 * degenerate markers, PCT axis continuity through an eigenvalue crossing,
 * and PCTa convergence.
 */
#include "bonepose/bonepose.h"
#include "linalg.h"
#include "pose.h"
#include "testutil.h"

#include <check.h>
#include <gsl/gsl_eigen.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NM 12
#define PI 3.14159265358979323846

static struct bp_rng *rng;

static void setup(void) { rng = bp_rng_new(20060307); }
static void teardown(void) { bp_rng_free(rng); }

/* A thigh-like cluster: n markers on a 300 mm long, ~60 mm radius surface
 * around the Y axis, a little irregular. */
static void make_cluster(double *p, size_t n)
{
	size_t q;
	for (q = 0; q < n; q++) {
		double ang = 2 * PI * (double)q / (double)n * 0.7 - 0.8 +
		             0.2 * bp_rng_uniform(rng);
		double rad = 55 + 15 * bp_rng_uniform(rng);
		p[3 * q + 0] = 30 + rad * cos(ang);
		p[3 * q + 1] = 350 + 300 * bp_rng_uniform(rng);
		p[3 * q + 2] = 100 + rad * sin(ang);
	}
}

static void random_pose(struct bp_pose *T, double maxangle)
{
	tu_random_rotation(rng, T->R, maxangle);
	bp_vec_set(T->o, 2000 * bp_rng_uniform(rng) - 1000,
	           1000 * bp_rng_uniform(rng), 400 * bp_rng_uniform(rng) - 200);
}

static double pose_diff(const struct bp_pose *A, const struct bp_pose *B)
{
	double d = 0;
	int i;
	for (i = 0; i < 9; i++)
		d = fmax(d, fabs(A->R[i] - B->R[i]));
	for (i = 0; i < 3; i++)
		d = fmax(d, fabs(A->o[i] - B->o[i]));
	return d;
}

/*
 * Horn (1987): the least-squares rotation is the unit quaternion of the
 * largest eigenvalue of the 4x4 matrix N built from M = sum w x' y'^T.
 * An independent method (GSL's eigensolver, no SVD, no reflection issue).
 */
static void horn_fit(struct bp_pose *P, const double *x, const double *y,
                     const double *w, size_t n)
{
	double xm[3] = {0}, ym[3] = {0}, sw = 0, S[3][3] = {{0}}, N[16], q[4];
	size_t k;
	int i, j, best = 0;
	gsl_matrix_view Nv = gsl_matrix_view_array(N, 4, 4);
	gsl_vector *ev = gsl_vector_alloc(4);
	gsl_matrix *evec = gsl_matrix_alloc(4, 4);
	gsl_eigen_symmv_workspace *ws = gsl_eigen_symmv_alloc(4);
	for (k = 0; k < n; k++) {
		double wk = w ? w[k] : 1;
		if (wk == 0 || isnan(x[3 * k]) || isnan(y[3 * k]) ||
		    isnan(y[3 * k + 1]))
			continue;
		for (i = 0; i < 3; i++) {
			xm[i] += wk * x[3 * k + i];
			ym[i] += wk * y[3 * k + i];
		}
		sw += wk;
	}
	for (i = 0; i < 3; i++) {
		xm[i] /= sw;
		ym[i] /= sw;
	}
	for (k = 0; k < n; k++) {
		double wk = w ? w[k] : 1;
		if (wk == 0 || isnan(x[3 * k]) || isnan(y[3 * k]) ||
		    isnan(y[3 * k + 1]))
			continue;
		for (i = 0; i < 3; i++)
			for (j = 0; j < 3; j++)
				S[i][j] += wk * (x[3 * k + i] - xm[i]) *
				           (y[3 * k + j] - ym[j]);
	}
	N[0] = S[0][0] + S[1][1] + S[2][2];
	N[1] = N[4] = S[1][2] - S[2][1];
	N[2] = N[8] = S[2][0] - S[0][2];
	N[3] = N[12] = S[0][1] - S[1][0];
	N[5] = S[0][0] - S[1][1] - S[2][2];
	N[6] = N[9] = S[0][1] + S[1][0];
	N[7] = N[13] = S[2][0] + S[0][2];
	N[10] = -S[0][0] + S[1][1] - S[2][2];
	N[11] = N[14] = S[1][2] + S[2][1];
	N[15] = -S[0][0] - S[1][1] + S[2][2];
	gsl_eigen_symmv(&Nv.matrix, ev, evec, ws);
	for (i = 1; i < 4; i++)
		if (gsl_vector_get(ev, (size_t)i) > gsl_vector_get(ev, (size_t)best))
			best = i;
	for (i = 0; i < 4; i++)
		q[i] = gsl_matrix_get(evec, (size_t)i, (size_t)best);
	{
		double a = q[0], b = q[1], c = q[2], d = q[3];
		double *R = P->R, Rx[3];
		R[0] = a * a + b * b - c * c - d * d;
		R[1] = 2 * (b * c - a * d);
		R[2] = 2 * (b * d + a * c);
		R[3] = 2 * (b * c + a * d);
		R[4] = a * a - b * b + c * c - d * d;
		R[5] = 2 * (c * d - a * b);
		R[6] = 2 * (b * d - a * c);
		R[7] = 2 * (c * d + a * b);
		R[8] = a * a - b * b - c * c + d * d;
		bp_mat_vec(Rx, R, xm);
		bp_vec_sub(P->o, ym, Rx);
	}
	gsl_eigen_symmv_free(ws);
	gsl_matrix_free(evec);
	gsl_vector_free(ev);
}

/* ---- geometric ------------------------------------------------------- */

START_TEST(test_geometric_definition)
{
	/* Hand-made markers: b, c on the X axis of the lab, d above. */
	double a[3] = {0, 100, 5}, b[3] = {-40, 0, 0}, c[3] = {40, 0, 0},
	       d[3] = {0, 20, -30};
	struct bp_pose P;
	double n[3], bc[3], bd[3], y[3], z[3], x[3], ya[3];
	ck_assert_int_eq(bp_pose_geometric(&P, a, b, c, d, NULL), BP_OK);
	/* Independent recomputation of the definition. */
	bp_vec_sub(bc, c, b);
	bp_vec_sub(bd, d, b);
	bp_vec_cross(n, bc, bd);
	bp_vec_normalize(n);
	ck_assert_double_eq_tol(P.o[0], 0, 1e-12);
	ck_assert_double_eq_tol(P.o[1], 0, 1e-12);
	bp_vec_copy(ya, a); /* O = 0 */
	bp_vec_axpy(y, ya, -bp_vec_dot(ya, n), n);
	bp_vec_normalize(y);
	bp_vec_cross(z, n, y);
	if (bp_vec_dot(z, bc) < 0)
		bp_vec_scale(z, z, -1);
	bp_vec_cross(x, y, z);
	ck_assert_double_eq_tol(P.R[1], y[0], 1e-15);
	ck_assert_double_eq_tol(P.R[4], y[1], 1e-15);
	ck_assert_double_eq_tol(P.R[7], y[2], 1e-15);
	ck_assert_double_eq_tol(P.R[2], z[0], 1e-15);
	ck_assert_double_eq_tol(P.R[0], x[0], 1e-15);
	ck_assert(bp_vec_dot(z, bc) > 0);
	ck_assert(fabs(bp_vec_dot(y, n)) < 1e-15);
	ck_assert(bp_mat_orth_error(P.R) < 1e-14);
	/* Degenerate: d on the line b-c; a normal to the plane. */
	{
		double d2[3] = {10, 0, 0}, a2[3] = {0, 0, 50};
		double bd2[3] = {0, 0, 30};
		ck_assert_int_eq(bp_pose_geometric(&P, a, b, c, d2, NULL), BP_EDEGEN);
		ck_assert(isnan(P.o[0]));
		ck_assert_int_eq(bp_pose_geometric(&P, a2, b, c, bd2, NULL), BP_OK);
		d2[1] = 30;
		d2[0] = 0;
		d2[2] = 0; /* plane z = 0; a2 normal to it */
		ck_assert_int_eq(bp_pose_geometric(&P, a2, b, c, d2, NULL), BP_EDEGEN);
		a2[0] = NAN;
		ck_assert_int_eq(bp_pose_geometric(&P, a2, b, c, d, NULL), BP_EINVAL);
	}
}
END_TEST

/* The sign of Z fixed at calibration: where c - b is nearly parallel to
 * Y, a 2 mm shift of c along Z turns the convention's per-frame test over and Z
 * and X flip; with the calibrated side the frame moves by a fraction of a
 * degree.  Away from that case both rules agree. */
START_TEST(test_geometric_side)
{
	double a[3] = {1, 100, 0}, b[3] = {0, 0, 0}, c1[3] = {4, -100, -1},
	       c2[3] = {4, -100, 1}, d[3] = {0, 0, 50};
	struct bp_pose P0, P1, Pf;
	int side = 0, side2, k, flip = 0;
	double dz;
	/* c - b has a component of about +-1 mm along Z: per-frame test
	 * chooses opposite signs for c1 and c2. */
	ck_assert_int_eq(bp_pose_geometric(&P0, a, b, c1, d, &side), BP_OK);
	ck_assert(side == 1 || side == -1);
	ck_assert_int_eq(bp_pose_geometric(&Pf, a, b, c2, d, NULL), BP_OK);
	ck_assert_int_eq(bp_pose_geometric(&P1, a, b, c2, d, &side), BP_OK);
	/* Z is the third column: R[2], R[5], R[8]. */
	dz = P0.R[2] * Pf.R[2] + P0.R[5] * Pf.R[5] + P0.R[8] * Pf.R[8];
	ck_assert_msg(dz < -0.99, "per-frame rule: Z should flip (%g)", dz);
	dz = P0.R[2] * P1.R[2] + P0.R[5] * P1.R[5] + P0.R[8] * P1.R[8];
	ck_assert_msg(dz > 0.999, "calibrated side: Z should stay (%g)", dz);
	ck_assert(fabs(bp_mat_det(P1.R) - 1) < 1e-12);
	/* Generic clusters under random rigid motions: the calibrated side
	 * gives exactly the per-frame frame. */
	{
		double x[3 * NM], y[3 * NM];
		struct bp_pose T0, Ta, Tb, M;
		make_cluster(x, NM);
		side2 = 0;
		ck_assert_int_eq(bp_pose_geometric(&T0, x, x + 3, x + 6, x + 9,
		                                   &side2), BP_OK);
		for (k = 0; k < 200; k++) {
			int j;
			random_pose(&M, PI);
			tu_move(rng, y, &M, x, NM, 0);
			bp_pose_geometric(&Ta, y, y + 3, y + 6, y + 9, NULL);
			bp_pose_geometric(&Tb, y, y + 3, y + 6, y + 9, &side2);
			for (j = 0; j < 9; j++)
				flip |= fabs(Ta.R[j] - Tb.R[j]) > 1e-12;
		}
		ck_assert_int_eq(flip, 0);
	}
}
END_TEST

/* Landmark calibration: local coordinates in the static technical frame,
 * carried by the frame of the moved cluster. */
START_TEST(test_geometric_landmarks_exact)
{
	double x[3 * NM], y[3 * NM], L0[3] = {20, 40, 90}, l[3], L[3], Lt[3];
	struct bp_pose T0, Tk, M;
	int k;
	double err = 0;
	make_cluster(x, NM);
	ck_assert_int_eq(bp_pose_geometric(&T0, x, x + 3, x + 6, x + 9, NULL), BP_OK);
	bp_pose_apply_inv(l, &T0, L0);
	for (k = 0; k < 1000; k++) {
		random_pose(&M, PI);
		tu_move(rng, y, &M, x, NM, 0);
		ck_assert_int_eq(bp_pose_geometric(&Tk, y, y + 3, y + 6, y + 9, NULL),
		                 BP_OK);
		bp_pose_apply(L, &Tk, l);
		bp_pose_apply(Lt, &M, L0);
		err = fmax(err, bp_vec_dist(L, Lt));
	}
	fprintf(stderr, "geometric: noise-free landmark max error %.3g mm\n",
	        err);
	ck_assert(err < 1e-9);
}
END_TEST

/* ---- SVD ------------------------------------------------------------- */

START_TEST(test_svd_exact)
{
	double x[3 * NM], y[3 * NM], err = 0, lerr = 0;
	double L0[3] = {30, 0, 100}, L[3], Lt[3];
	struct bp_pose M, P;
	struct bp_svd_info info;
	int k;
	make_cluster(x, NM);
	for (k = 0; k < 1000; k++) {
		size_t n = k % 2 ? 4 : NM;
		random_pose(&M, PI);
		tu_move(rng, y, &M, x, n, 0);
		ck_assert_int_eq(bp_pose_svd(&P, x, y, NULL, n, &info), BP_OK);
		err = fmax(err, pose_diff(&P, &M));
		bp_pose_apply(L, &P, L0);
		bp_pose_apply(Lt, &M, L0);
		lerr = fmax(lerr, bp_vec_dist(L, Lt));
		ck_assert(info.rms < 1e-9);
		ck_assert_uint_eq(info.nused, n);
	}
	fprintf(stderr, "svd: noise-free pose max error %.3g, landmark %.3g mm\n",
	        err, lerr);
	ck_assert(err < 1e-9);
	ck_assert(lerr < 1e-9);
}
END_TEST

START_TEST(test_svd_vs_horn_noise)
{
	double x[3 * NM], y[3 * NM], w[NM], err = 0, werr = 0;
	struct bp_pose M, P, H;
	struct bp_svd_info info;
	int k;
	size_t q;
	make_cluster(x, NM);
	for (q = 0; q < NM; q++)
		w[q] = 0.2 + 3 * bp_rng_uniform(rng);
	for (k = 0; k < 2000; k++) {
		size_t n = k % 2 ? 4 : NM;
		random_pose(&M, PI);
		tu_move(rng, y, &M, x, n, 1.0);
		ck_assert_int_eq(bp_pose_svd(&P, x, y, NULL, n, &info), BP_OK);
		horn_fit(&H, x, y, NULL, n);
		err = fmax(err, pose_diff(&P, &H));
		ck_assert(bp_mat_orth_error(P.R) < 1e-12);
		ck_assert_int_eq(bp_pose_svd(&P, x, y, w, n, &info), BP_OK);
		horn_fit(&H, x, y, w, n);
		werr = fmax(werr, pose_diff(&P, &H));
	}
	fprintf(stderr, "svd vs horn, 1 mm noise: max |diff| %.3g (weighted %.3g)\n",
	        err, werr);
	ck_assert(err < 1e-9);
	ck_assert(werr < 1e-9);
}
END_TEST

/* Clusters where a naive SVD (R = U V^T) is a reflection: a mirrored
 * configuration, and coplanar markers with noise. */
START_TEST(test_svd_reflection)
{
	double x[3 * NM], y[3 * NM], mir[3 * NM], err = 0;
	struct bp_pose M, P, H;
	struct bp_svd_info info;
	int k, nrefl = 0, nrefl_plane = 0;
	size_t q;
	make_cluster(x, NM);
	for (q = 0; q < NM; q++) { /* mirror image: z -> 2 z0 - z */
		mir[3 * q] = x[3 * q];
		mir[3 * q + 1] = x[3 * q + 1];
		mir[3 * q + 2] = 200 - x[3 * q + 2];
	}
	for (k = 0; k < 500; k++) {
		random_pose(&M, PI);
		tu_move(rng, y, &M, mir, NM, 0.5);
		ck_assert_int_eq(bp_pose_svd(&P, x, y, NULL, NM, &info), BP_OK);
		nrefl += info.reflection;
		ck_assert(fabs(bp_mat_det(P.R) - 1) < 1e-12);
		horn_fit(&H, x, y, NULL, NM);
		err = fmax(err, pose_diff(&P, &H));
	}
	/* Coplanar reference (a flat plate of 4 markers), noisy current: the
	 * cross-covariance has rank 2, and the sign of U's third column is
	 * arbitrary.  LAPACK's choice makes U V^T a reflection in about half
	 * the frames (counted); the Jacobi SVD completes U by u1 x u2.  Both
	 * must give the proper rotation. */
	{
		double xp[12] = {0, 0, 0, 80, 0, 0, 80, 60, 0, 10, 50, 0};
		struct bp_pose L;
		for (k = 0; k < 2000; k++) {
			random_pose(&M, PI);
			tu_move(rng, y, &M, xp, 4, 1.0);
			ck_assert_int_eq(bpi_pose_svd(&L, xp, y, NULL, 4,
			                              BP_LINALG_LAPACK, &info),
			                 BP_OK);
			nrefl_plane += info.reflection;
			ck_assert_int_eq(bp_pose_svd(&P, xp, y, NULL, 4, &info),
			                 BP_OK);
			ck_assert(fabs(bp_mat_det(P.R) - 1) < 1e-12);
			ck_assert(fabs(bp_mat_det(L.R) - 1) < 1e-12);
			horn_fit(&H, xp, y, NULL, 4);
			err = fmax(err, pose_diff(&P, &H));
			err = fmax(err, pose_diff(&L, &H));
		}
	}
	fprintf(stderr, "svd reflections corrected: %d/500 mirrored, %d/2000 "
	        "coplanar (LAPACK); max |diff| vs horn %.3g\n", nrefl,
	        nrefl_plane, err);
	ck_assert_int_eq(nrefl, 500);
	ck_assert(nrefl_plane > 0);
	ck_assert(err < 1e-9);
}
END_TEST

START_TEST(test_svd_missing)
{
	double x[3 * NM], y[3 * NM], w[NM];
	struct bp_pose M, P, H;
	struct bp_svd_info info;
	size_t q;
	make_cluster(x, NM);
	random_pose(&M, 2);
	tu_move(rng, y, &M, x, NM, 0);
	/* One and nine missing markers (current or reference side). */
	y[3 * 5 + 1] = NAN;
	ck_assert_int_eq(bp_pose_svd(&P, x, y, NULL, NM, &info), BP_OK);
	ck_assert_uint_eq(info.nused, NM - 1);
	ck_assert(pose_diff(&P, &M) < 1e-9);
	for (q = 3; q < NM; q++)
		y[3 * q] = NAN;
	ck_assert_int_eq(bp_pose_svd(&P, x, y, NULL, NM, &info), BP_OK);
	ck_assert_uint_eq(info.nused, 3);
	ck_assert(pose_diff(&P, &M) < 1e-9);
	y[3] = NAN;
	ck_assert_int_eq(bp_pose_svd(&P, x, y, NULL, NM, &info), BP_EDEGEN);
	ck_assert_uint_eq(info.nused, 2);
	ck_assert(isnan(P.o[0]) && isnan(P.R[4]));
	/* With noise, missing = weight 0 (same as Horn on the rest). */
	tu_move(rng, y, &M, x, NM, 1);
	for (q = 0; q < NM; q++)
		w[q] = q == 2 || q == 7 ? 0 : 1;
	ck_assert_int_eq(bp_pose_svd(&P, x, y, w, NM, &info), BP_OK);
	y[6] = NAN;
	y[21] = NAN;
	ck_assert_int_eq(bp_pose_svd(&H, x, y, NULL, NM, &info), BP_OK);
	ck_assert(pose_diff(&P, &H) < 1e-12);
	w[0] = -1;
	ck_assert_int_eq(bp_pose_svd(&P, x, y, w, NM, &info), BP_EINVAL);
}
END_TEST

START_TEST(test_svd_degenerate)
{
	double x[12] = {0, 0, 0, 10, 20, 30, 20, 40, 60, -5, -10, -15};
	double y[12], same[12];
	struct bp_pose M, P;
	int q;
	/* Collinear reference. */
	random_pose(&M, 1);
	tu_move(rng, y, &M, x, 4, 0);
	ck_assert_int_eq(bp_pose_svd(&P, x, y, NULL, 4, NULL), BP_EDEGEN);
	ck_assert(isnan(P.R[0]));
	/* Coincident current. */
	for (q = 0; q < 12; q++)
		same[q] = 7;
	x[2] = 40;
	ck_assert_int_eq(bp_pose_svd(&P, x, same, NULL, 4, NULL), BP_EDEGEN);
	ck_assert_int_eq(bp_pose_svd(&P, same, same, NULL, 4, NULL), BP_EDEGEN);
	/* Near-collinear current (1e-6 mm off a 60 mm line). */
	tu_move(rng, y, &M, x, 4, 0);
	{
		double yl[12] = {0, 0, 0, 10, 20, 30, 20, 40, 60.000001, -5, -10, -15};
		ck_assert_int_eq(bp_pose_svd(&P, x, yl, NULL, 4, NULL), BP_EDEGEN);
	}
	ck_assert_int_eq(bp_pose_svd(&P, x, y, NULL, 4, NULL), BP_OK);
	ck_assert_int_eq(bp_pose_svd(&P, x, y, NULL, 0, NULL), BP_EDEGEN);
}
END_TEST

/* ---- PCT ------------------------------------------------------------- */

START_TEST(test_pct_exact)
{
	double x[3 * NM], y[3 * NM], L0[3] = {30, 0, 100}, l[3], L[3], Lt[3];
	double lerr = 0, I[9], c[3];
	struct bp_pose T0, Tk, prev, M;
	struct bp_pct_info i0, ik;
	int k;
	make_cluster(x, NM);
	ck_assert_int_eq(bp_pct_frame(&T0, x, NULL, NM, NULL, &i0), BP_OK);
	ck_assert(bp_mat_orth_error(T0.R) < 1e-13);
	ck_assert(i0.lambda[0] < i0.lambda[1] && i0.lambda[1] < i0.lambda[2]);
	/* The frame diagonalises the tensor. */
	bp_pct_tensor(I, c, x, NULL, NM);
	{
		double IR[9], D[9];
		bp_mat_mul(IR, I, T0.R);
		bp_mat_tmul(D, T0.R, IR);
		ck_assert_double_eq_tol(D[0], i0.lambda[0], 1e-8);
		ck_assert_double_eq_tol(D[1], 0, 1e-8);
		ck_assert_double_eq_tol(D[5], 0, 1e-8);
	}
	bp_pose_apply_inv(l, &T0, L0);
	bp_pose_set_nan(&prev);
	for (k = 0; k < 500; k++) {
		/* A big jump first (body-fixed sign rule), then small steps. */
		if (k == 0)
			random_pose(&M, PI);
		else {
			double dR[9], R2[9];
			tu_random_rotation(rng, dR, 0.05);
			bp_mat_mul(R2, dR, M.R);
			memcpy(M.R, R2, sizeof R2);
			M.o[0] += 10;
		}
		tu_move(rng, y, &M, x, NM, 0);
		ck_assert_int_eq(bp_pct_frame(&Tk, y, NULL, NM, k ? &prev : NULL,
		                              &ik), BP_OK);
		prev = Tk;
		bp_pose_apply(L, &Tk, l);
		bp_pose_apply(Lt, &M, L0);
		lerr = fmax(lerr, bp_vec_dist(L, Lt));
		ck_assert(fabs(bp_mat_det(Tk.R) - 1) < 1e-12);
	}
	fprintf(stderr, "pctu: noise-free landmark max error %.3g mm\n", lerr);
	ck_assert(lerr < 1e-9);
}
END_TEST

/*
 * A cluster whose principal moments cross while it turns: p_k(t) =
 * R(t) D(t) q_k with q of diagonal scatter and D = diag(d1(t), 1, 1): the
 * principal axes are R(t) e_j exactly, but the order of the first two
 * eigenvalues changes twice.  Eigenvalue order would swap the axes; the
 * continuity rule must not.
 */
START_TEST(test_pct_crossing)
{
	double q[3 * 8], y[3 * 8], c[3] = {0}, S[9] = {0}, V[9], lam[3];
	struct bp_pose T, prev, M;
	struct bp_pct_info info;
	int k, i, j, nclose = 0, nswap = 0;
	size_t m;
	double maxerr = 0, mindot = 1;
	make_cluster(q, 8);
	for (m = 0; m < 8; m++)
		for (i = 0; i < 3; i++)
			c[i] += q[3 * m + i] / 8;
	for (m = 0; m < 8; m++)
		for (i = 0; i < 3; i++)
			q[3 * m + i] -= c[i];
	for (m = 0; m < 8; m++)
		for (i = 0; i < 3; i++)
			for (j = 0; j < 3; j++)
				S[3 * i + j] += q[3 * m + i] * q[3 * m + j];
	{ /* rotate q to its principal frame (any method: GSL here) */
		gsl_matrix_view Sv = gsl_matrix_view_array(S, 3, 3);
		gsl_vector *ev = gsl_vector_alloc(3);
		gsl_matrix *evec = gsl_matrix_alloc(3, 3);
		gsl_eigen_symmv_workspace *ws = gsl_eigen_symmv_alloc(3);
		gsl_eigen_symmv(&Sv.matrix, ev, evec, ws);
		gsl_eigen_symmv_sort(ev, evec, GSL_EIGEN_SORT_VAL_ASC);
		for (i = 0; i < 9; i++)
			V[i] = gsl_matrix_get(evec, (size_t)(i / 3), (size_t)(i % 3));
		for (i = 0; i < 3; i++)
			lam[i] = gsl_vector_get(ev, (size_t)i);
		gsl_eigen_symmv_free(ws);
		gsl_matrix_free(evec);
		gsl_vector_free(ev);
		for (m = 0; m < 8; m++) {
			double t[3];
			bp_mat_tvec(t, V, q + 3 * m);
			bp_vec_copy(q + 3 * m, t);
		}
	}
	/* Scatter along x is lam[0] (the smallest), along y lam[1]: the
	 * inertia moments about x and y cross when d1^2 lam0 = lam1. */
	bp_pose_set_nan(&prev);
	bp_mat_identity(M.R);
	bp_vec_set(M.o, 100, 800, 50);
	for (k = 0; k <= 400; k++) {
		double d1 = sqrt(lam[1] / lam[0]) *
		            (1 + 0.3 * sin(2 * PI * (k + 0.37) / 400.0));
		double dR[9], R2[9], Rt[9], axis[3] = {0.3, 1, 0.2};
		for (m = 0; m < 8; m++) {
			double p[3] = {d1 * q[3 * m], q[3 * m + 1], q[3 * m + 2]};
			bp_pose_apply(y + 3 * m, &M, p);
		}
		ck_assert_int_eq(bp_pct_frame(&T, y, NULL, 8, k ? &prev : NULL,
		                              &info), BP_OK);
		nclose += info.close;
		nswap += info.swapped;
		if (k) {
			for (j = 0; j < 3; j++) {
				double a[3], b[3];
				bp_mat_col(a, T.R, j);
				bp_mat_col(b, prev.R, j);
				mindot = fmin(mindot, bp_vec_dot(a, b));
			}
			/* Body-fixed: T.R = M.R T_first.R; T_first.R = ... so
			 * M^T T must stay the first frame's M^T T (diagonal up to
			 * signs and order, fixed). */
			bp_mat_tmul(Rt, M.R, T.R);
			for (i = 0; i < 9; i++)
				maxerr = fmax(maxerr, fabs(Rt[i] - V[i]));
		} else {
			bp_mat_tmul(V, M.R, T.R); /* reuse V as the first M^T T */
		}
		prev = T;
		bp_vec_normalize(axis);
		bp_mat_rot_axis(dR, axis, 0.01);
		bp_mat_mul(R2, dR, M.R);
		memcpy(M.R, R2, sizeof R2);
	}
	fprintf(stderr, "pct crossing: %d frames flagged close, %d reordered, "
	        "min dot %.12f, body-frame drift %.3g\n", nclose, nswap, mindot,
	        maxerr);
	ck_assert(nclose > 0);
	ck_assert(nswap > 0);
	ck_assert(mindot > 0.999);
	ck_assert(maxerr < 1e-9);
}
END_TEST

START_TEST(test_pct_degenerate)
{
	double x[12] = {0, 0, 0, 10, 20, 30, 20, 40, 60, -5, -10, -15};
	double same[12], m[4] = {1, 1, 1, 1};
	struct bp_pose P;
	int q;
	ck_assert_int_eq(bp_pct_frame(&P, x, NULL, 4, NULL, NULL), BP_EDEGEN);
	ck_assert(isnan(P.o[0]));
	for (q = 0; q < 12; q++)
		same[q] = 3;
	ck_assert_int_eq(bp_pct_frame(&P, same, NULL, 4, NULL, NULL), BP_EDEGEN);
	x[4] = NAN;
	ck_assert_int_eq(bp_pct_frame(&P, x, NULL, 4, NULL, NULL), BP_EINVAL);
	m[1] = -1;
	x[4] = 3;
	ck_assert_int_eq(bp_pct_frame(&P, x, m, 4, NULL, NULL), BP_EINVAL);
	ck_assert_int_eq(bp_pcta_masses(m, x, 4, -1, NULL, NULL), BP_EINVAL);
}
END_TEST

/* ---- PCTa ------------------------------------------------------------ */

START_TEST(test_pcta_exact_and_gradient)
{
	double x[3 * NM], y[3 * NM], m[NM], L0, L[3], Lt[3], l[3];
	double Lm[3] = {30, 0, 100};
	struct bp_pose T0, T, M;
	struct bp_pcta_info info;
	size_t q;
	make_cluster(x, NM);
	L0 = bp_pct_lambda(x, NULL, NM);
	/* Sum of squared eigenvalues = squared Frobenius norm. */
	{
		struct bp_pct_info pi;
		bp_pct_frame(&T0, x, NULL, NM, NULL, &pi);
		ck_assert_double_eq_tol(L0 / (pi.lambda[0] * pi.lambda[0] +
		                              pi.lambda[1] * pi.lambda[1] +
		                              pi.lambda[2] * pi.lambda[2]), 1,
		                        1e-13);
	}
	bp_pose_apply_inv(l, &T0, Lm);
	random_pose(&M, 2);
	tu_move(rng, y, &M, x, NM, 0);
	ck_assert_int_eq(bp_pcta_masses(m, y, NM, L0, NULL, &info), BP_OK);
	for (q = 0; q < NM; q++)
		ck_assert_double_eq_tol(m[q], 1, 1e-12);
	ck_assert_int_eq(bp_pct_frame(&T, y, m, NM, NULL, NULL), BP_OK);
	bp_pose_apply(L, &T, l);
	bp_pose_apply(Lt, &M, Lm);
	ck_assert(bp_vec_dist(L, Lt) < 1e-9);
	/* Gradient of Lambda against central differences. */
	{
		double mm[NM], h = 1e-5;
		for (q = 0; q < NM; q++)
			mm[q] = 0.5 + bp_rng_uniform(rng);
		for (q = 0; q < NM; q++) {
			double I[9], c[3], r[3], r2, g, fp, fm, save = mm[q];
			int i;
			bp_pct_tensor(I, c, y, mm, NM);
			bp_vec_sub(r, y + 3 * q, c);
			r2 = bp_vec_dot(r, r);
			g = r2 * (I[0] + I[4] + I[8]);
			for (i = 0; i < 9; i++)
				g -= I[i] * r[i / 3] * r[i % 3];
			g *= 2;
			mm[q] = save + h;
			fp = bp_pct_lambda(y, mm, NM);
			mm[q] = save - h;
			fm = bp_pct_lambda(y, mm, NM);
			mm[q] = save;
			ck_assert_double_eq_tol((fp - fm) / (2 * h) / g, 1, 1e-6);
		}
	}
}
END_TEST

/* Convergence with 1 mm noise plus a deformation (5 % stretch of one
 * half of the cluster, as a soft tissue artifact would): 12 vs 4 markers. */
static void pcta_rate(size_t n, double sd, double stretch, int *nconv,
                      int ntrial, double *maxres)
{
	double x[3 * NM], y[3 * NM], m[NM], L0;
	struct bp_pose M;
	struct bp_pcta_info info;
	int k;
	size_t q;
	*nconv = 0;
	*maxres = 0;
	make_cluster(x, NM);
	L0 = bp_pct_lambda(x, NULL, n);
	for (k = 0; k < ntrial; k++) {
		double z[3 * NM], s = 0;
		for (q = 0; q < n; q++) {
			bp_vec_copy(z + 3 * q, x + 3 * q);
			if (q % 2)
				z[3 * q + 1] = 500 + (1 + stretch * bp_rng_gauss(rng, 1)) *
				                         (z[3 * q + 1] - 500);
		}
		random_pose(&M, 2);
		tu_move(rng, y, &M, z, n, sd);
		if (bp_pcta_masses(m, y, n, L0, NULL, &info) == BP_OK) {
			(*nconv)++;
			*maxres = fmax(*maxres, fabs(info.resid));
			for (q = 0; q < n; q++) {
				s += m[q];
				ck_assert(m[q] >= 0.1 - 1e-12 && m[q] <= 10 + 1e-12);
			}
			ck_assert_double_eq_tol(s, (double)n, 1e-8);
		}
	}
}

START_TEST(test_pcta_convergence)
{
	int c12, c4, c12a, c4a;
	double r12, r4, r12a, r4a;
	pcta_rate(NM, 1.0, 0, &c12, 1000, &r12);
	pcta_rate(4, 1.0, 0, &c4, 1000, &r4);
	pcta_rate(NM, 1.0, 0.05, &c12a, 1000, &r12a);
	pcta_rate(4, 1.0, 0.05, &c4a, 1000, &r4a);
	fprintf(stderr, "pcta converged: noise 1 mm: 12 markers %d/1000, 4 "
	        "markers %d/1000; noise + 5%% deformation: 12 markers %d/1000, "
	        "4 markers %d/1000 (max |resid| %.2g %.2g %.2g %.2g)\n",
	        c12, c4, c12a, c4a, r12, r4, r12a, r4a);
	ck_assert(c12 >= 990);
}
END_TEST

/* The warm start: from a solution it stops at once with those masses;
 * from masses that are not numbers it is the cold start; a start outside
 * the bounds is clamped; and it converges from another frame's masses. */
START_TEST(test_pcta_warm)
{
	double x[3 * NM], y[3 * NM], z[3 * NM], m[NM], mc[NM], mw[NM], L0, s;
	struct bp_pose M;
	struct bp_pcta_info info, ic;
	struct bp_pcta_opts o;
	size_t q;
	make_cluster(x, NM);
	L0 = bp_pct_lambda(x, NULL, NM);
	for (q = 0; q < NM; q++) {
		bp_vec_copy(z + 3 * q, x + 3 * q);
		if (q % 2)
			z[3 * q + 1] = 500 + 1.04 * (z[3 * q + 1] - 500);
	}
	random_pose(&M, 2);
	tu_move(rng, y, &M, z, NM, 1.0);
	bp_pcta_opts_default(&o);
	ck_assert_int_eq(o.warm, 0);
	ck_assert_int_eq(bp_pcta_masses(mc, y, NM, L0, &o, &ic), BP_OK);
	ck_assert(ic.nevals > 0);
	/* From its own solution: done without an evaluation, same masses. */
	o.warm = 1;
	memcpy(mw, mc, sizeof mw);
	ck_assert_int_eq(bp_pcta_masses(mw, y, NM, L0, &o, &info), BP_OK);
	ck_assert_int_eq(info.nevals, 0);
	for (q = 0; q < NM; q++)
		ck_assert_double_eq(mw[q], mc[q]);
	/* NaN start: the cold start, to the bit. */
	for (q = 0; q < NM; q++)
		m[q] = q == 3 ? NAN : 2.0;
	ck_assert_int_eq(bp_pcta_masses(m, y, NM, L0, &o, &info), BP_OK);
	ck_assert_int_eq(info.nevals, ic.nevals);
	for (q = 0; q < NM; q++)
		ck_assert_double_eq(m[q], mc[q]);
	/* A start outside the bounds, far from unit masses: clamped, and the
	 * solution meets the constraints. */
	for (q = 0; q < NM; q++)
		m[q] = q % 3 == 0 ? 50.0 : q % 3 == 1 ? -4.0 : 1.3;
	ck_assert_int_eq(bp_pcta_masses(m, y, NM, L0, &o, &info), BP_OK);
	ck_assert(fabs(info.resid) <= o.tol);
	s = 0;
	for (q = 0; q < NM; q++) {
		ck_assert(m[q] >= o.mmin - 1e-12 && m[q] <= o.mmax + 1e-12);
		s += m[q];
	}
	ck_assert_double_eq_tol(s, (double)NM, 1e-8);
	/* Not the cold solution: the start matters. */
	s = 0;
	for (q = 0; q < NM; q++)
		s = fmax(s, fabs(m[q] - mc[q]));
	ck_assert(s > 0.1);
}
END_TEST

static Suite *pose_suite(void)
{
	Suite *s = suite_create("pose");
	TCase *tc = tcase_create("estimators");
	tcase_add_checked_fixture(tc, setup, teardown);
	tcase_set_timeout(tc, 60);
	tcase_add_test(tc, test_geometric_definition);
	tcase_add_test(tc, test_geometric_landmarks_exact);
	tcase_add_test(tc, test_geometric_side);
	tcase_add_test(tc, test_svd_exact);
	tcase_add_test(tc, test_svd_vs_horn_noise);
	tcase_add_test(tc, test_svd_reflection);
	tcase_add_test(tc, test_svd_missing);
	tcase_add_test(tc, test_svd_degenerate);
	tcase_add_test(tc, test_pct_exact);
	tcase_add_test(tc, test_pct_crossing);
	tcase_add_test(tc, test_pct_degenerate);
	tcase_add_test(tc, test_pcta_exact_and_gradient);
	tcase_add_test(tc, test_pcta_convergence);
	tcase_add_test(tc, test_pcta_warm);
	suite_add_tcase(s, tc);
	return s;
}

int main(void) { return tu_run(pose_suite()); }
