/*
 * check_linalg.c - unit tests of the hand-written 3x3 decompositions
 * (linalg.h) against LAPACK (dgesvd, dsyev): singular values and
 * eigenvalues, reconstruction and orthogonality, and the poses
 * bp_pose_svd() and bp_pct_frame() compute with each backend, on random,
 * coplanar, near-collinear and near-isotropic point sets, with
 * |det R - 1| < 1e-12 for every pose.
 */
#include "bonepose/bonepose.h"
#include "linalg.h"
#include "pose.h"
#include "testutil.h"

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NMAX 12
#define PI 3.14159265358979323846
#define EPS 2.220446049250313e-16

static struct bp_rng *rng;

static void setup(void) { rng = bp_rng_new(20261215); }
static void teardown(void)
{
	bp_rng_free(rng);
}

static double fro(const double A[9])
{
	double s = 0;
	int i;
	for (i = 0; i < 9; i++)
		s += A[i] * A[i];
	return sqrt(s);
}

/* max |Q^T Q - I| */
static double orth_err(const double Q[9])
{
	double P[9], e = 0;
	int i;
	bp_mat_tmul(P, Q, Q);
	for (i = 0; i < 9; i++)
		e = fmax(e, fabs(P[i] - (i % 4 == 0)));
	return e;
}

/* |A - U diag(s) V^T| / |A| */
static double svd_resid(const double A[9], const double U[9],
                        const double s[3], const double V[9])
{
	double D[9], n = fro(A);
	int i, j, k;
	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++) {
			double acc = 0;
			for (k = 0; k < 3; k++)
				acc += U[3 * i + k] * s[k] * V[3 * j + k];
			D[3 * i + j] = A[3 * i + j] - acc;
		}
	return n > 0 ? fro(D) / n : fro(D);
}

/* max_j |A v_j - w_j v_j| / |A| */
static double eig_resid(const double A[9], const double w[3],
                        const double V[9])
{
	double e = 0, n = fro(A);
	int i, j;
	for (j = 0; j < 3; j++) {
		double v[3], Av[3], d = 0;
		bp_mat_col(v, V, j);
		bp_mat_vec(Av, A, v);
		for (i = 0; i < 3; i++)
			d += (Av[i] - w[j] * v[i]) * (Av[i] - w[j] * v[i]);
		e = fmax(e, sqrt(d));
	}
	return n > 0 ? e / n : e;
}

/* The angle (rad) of the rotation between A and B. */
static double rot_angle(const double A[9], const double B[9])
{
	double D[9], c;
	bp_mat_tmul(D, A, B);
	c = (D[0] + D[4] + D[8] - 1) / 2;
	/* acos loses accuracy near 0: use the skew part. */
	{
		double sx = D[7] - D[5], sy = D[2] - D[6], sz = D[3] - D[1];
		return atan2(0.5 * sqrt(sx * sx + sy * sy + sz * sz), c);
	}
}

/* ---- point sets --------------------------------------------------------- */

enum kind { RANDOM, COPLANAR, NEAR_COLLINEAR, NEAR_ISOTROPIC, NKINDS };
static const char *const kind_name[NKINDS] = {"random", "coplanar",
                                              "near-collinear",
                                              "near-isotropic"};

/* n points (mm) of the given kind. */
static size_t make_set(double *x, enum kind k)
{
	size_t n = 4 + (size_t)(9 * bp_rng_uniform(rng)), q;
	if (n > NMAX)
		n = NMAX;
	if (k == NEAR_ISOTROPIC)
		n = 8;
	for (q = 0; q < n; q++) {
		double *p = x + 3 * q;
		switch (k) {
		case RANDOM:
			bp_vec_set(p, 100 * bp_rng_uniform(rng),
			           300 * bp_rng_uniform(rng),
			           80 * bp_rng_uniform(rng));
			break;
		case COPLANAR: /* the plane z = 0.4 x - 0.2 y + 7 */
			p[0] = 100 * bp_rng_uniform(rng);
			p[1] = 80 * bp_rng_uniform(rng);
			p[2] = 0.4 * p[0] - 0.2 * p[1] + 7;
			break;
		case NEAR_COLLINEAR: /* 0.1 mm off a 300 mm line */
			{
				double t = 300 * bp_rng_uniform(rng);
				bp_vec_set(p, 0.5 * t + 0.1 * bp_rng_gauss(rng, 1),
				           t + 0.1 * bp_rng_gauss(rng, 1),
				           -0.2 * t + 0.1 * bp_rng_gauss(rng, 1));
			}
			break;
		case NEAR_ISOTROPIC: /* the 8 cube corners, +-1e-6 mm */
		case NKINDS:
			bp_vec_set(p, (q & 1 ? 50 : -50) + 1e-6 * bp_rng_gauss(rng, 1),
			           (q & 2 ? 50 : -50) + 1e-6 * bp_rng_gauss(rng, 1),
			           (q & 4 ? 50 : -50) + 1e-6 * bp_rng_gauss(rng, 1));
			break;
		}
	}
	return n;
}

/* y = R x + t + noise (sd mm). */
static void move(double *y, const double *x, size_t n, double sd)
{
	double R[9], t[3];
	size_t q;
	int i;
	tu_random_rotation(rng, R, PI);
	bp_vec_set(t, 1000 * bp_rng_uniform(rng), 500, -300);
	for (q = 0; q < n; q++) {
		bp_mat_vec(y + 3 * q, R, x + 3 * q);
		for (i = 0; i < 3; i++)
			y[3 * q + i] += t[i] + bp_rng_gauss(rng, sd);
	}
}

/* The centred cross-covariance sum (y - ym)(x - xm)^T. */
static void cross_cov(double C[9], const double *x, const double *y,
                      size_t n)
{
	double xm[3] = {0, 0, 0}, ym[3] = {0, 0, 0};
	size_t q;
	int i, j;
	for (q = 0; q < n; q++)
		for (i = 0; i < 3; i++) {
			xm[i] += x[3 * q + i] / (double)n;
			ym[i] += y[3 * q + i] / (double)n;
		}
	memset(C, 0, 9 * sizeof *C);
	for (q = 0; q < n; q++)
		for (i = 0; i < 3; i++)
			for (j = 0; j < 3; j++)
				C[3 * i + j] += (y[3 * q + i] - ym[i]) *
				                (x[3 * q + j] - xm[j]);
}

/* ---- SVD ---------------------------------------------------------------- */

START_TEST(test_svd_vs_dgesvd)
{
	int k, it;
	for (k = 0; k < NKINDS; k++) {
		double es = 0, er = 0, eo = 0, ea = 0, ed = 0, erms = 0;
		int nok = 0;
		for (it = 0; it < 3000; it++) {
			double x[3 * NMAX], y[3 * NMAX], C[9], U[9], V[9], s[3];
			double U2[9], V2[9], s2[3];
			struct bp_pose Pn, Pl;
			struct bp_svd_info in, il;
			size_t n = make_set(x, (enum kind)k);
			int j, stn, stl;
			move(y, x, n, it % 3 == 0 ? 0 : it % 3 == 1 ? 0.01 : 1.0);
			cross_cov(C, x, y, n);
			ck_assert_int_eq(bp_svd3_jacobi(C, U, s, V), BP_OK);
			ck_assert_int_eq(bp_svd3_lapack(C, U2, s2, V2), BP_OK);
			for (j = 0; j < 3; j++) {
				es = fmax(es, fabs(s[j] - s2[j]) / s2[0]);
				ck_assert(s[j] >= 0);
			}
			ck_assert(s[0] >= s[1] && s[1] >= s[2]);
			er = fmax(er, svd_resid(C, U, s, V));
			eo = fmax(eo, fmax(orth_err(U), orth_err(V)));
			/* The poses of both backends. */
			stn = bp_pose_svd(&Pn, x, y, NULL, n, &in);
			stl = bpi_pose_svd(&Pl, x, y, NULL, n, BP_LINALG_LAPACK, &il);
			ck_assert_int_eq(stn, stl);
			if (stn != BP_OK)
				continue;
			nok++;
			ed = fmax(ed, fmax(fabs(bp_mat_det(Pn.R) - 1),
			                   fabs(bp_mat_det(Pl.R) - 1)));
			ck_assert(bp_mat_orth_error(Pn.R) < 1e-12);
			/* Both are least-squares optima: the same rms. */
			erms = fmax(erms, fabs(in.rms - il.rms) / (il.rms + 1.0));
			ea = fmax(ea, rot_angle(Pn.R, Pl.R) * (s2[1] + s2[2]) /
			                  s2[0]);
		}
		fprintf(stderr, "svd %-14s: %d poses; max |ds|/s1 %.2g, "
		        "|C-USV'|/|C| %.2g, orth %.2g, |det R-1| %.2g, "
		        "angle*(s2+s3)/s1 %.2g rad, |d rms|/(rms+1mm) %.2g\n",
		        kind_name[k], nok, es, er, eo, ed, ea, erms);
		ck_assert(es < 1e-13);
		ck_assert(er < 1e-14);
		ck_assert(eo < 1e-14);
		ck_assert(ed < 1e-12);
		/* The rotation is determined to about eps s1 / (s2 + s3). */
		ck_assert(ea < 1e-12);
		ck_assert(erms < 1e-9);
		ck_assert(nok > (k == NEAR_COLLINEAR ? 0 : 2900));
	}
}
END_TEST

/* Rank-deficient, zero, diagonal and non-finite matrices. */
START_TEST(test_svd_special)
{
	static const double Z[9] = {0};
	static const double R1[9] = {1, 2, 3, 2, 4, 6, -1, -2, -3};
	static const double R2[9] = {1, 0, 0, 0, 1, 0, 0, 0, 0};
	static const double D[9] = {-3, 0, 0, 0, 5, 0, 0, 0, 1e-200};
	const double *cases[4] = {Z, R1, R2, D};
	double U[9], V[9], s[3], U2[9], V2[9], s2[3], bad[9];
	int c, j;
	for (c = 0; c < 4; c++) {
		ck_assert_int_eq(bp_svd3_jacobi(cases[c], U, s, V), BP_OK);
		ck_assert_int_eq(bp_svd3_lapack(cases[c], U2, s2, V2), BP_OK);
		ck_assert(orth_err(U) < 1e-15 && orth_err(V) < 1e-15);
		ck_assert(svd_resid(cases[c], U, s, V) < 1e-15);
		for (j = 0; j < 3; j++)
			ck_assert(fabs(s[j] - s2[j]) <= 1e-15 * (s2[0] + 1e-300));
	}
	ck_assert(s[0] == 5 && s[1] == 3 && s[2] == 1e-200);
	memcpy(bad, R1, sizeof bad);
	bad[4] = NAN;
	ck_assert_int_eq(bp_svd3_jacobi(bad, U, s, V), BP_EINVAL);
	ck_assert_int_eq(bp_svd3_lapack(bad, U, s, V), BP_EINVAL);
	bad[4] = INFINITY;
	ck_assert_int_eq(bp_svd3_by(BP_LINALG_NATIVE, bad, U, s, V), BP_EINVAL);
}
END_TEST

/* ---- symmetric eigen-decomposition -------------------------------------- */

/* An inertia-like tensor of the given kind, or a random symmetric one. */
static void make_sym(double A[9], int k)
{
	double x[3 * NMAX], I[9], c[3];
	size_t n;
	int i, j;
	if (k == NKINDS) {
		for (i = 0; i < 3; i++)
			for (j = i; j < 3; j++)
				A[3 * i + j] = A[3 * j + i] = bp_rng_gauss(rng, 100);
		return;
	}
	n = make_set(x, (enum kind)k);
	bp_pct_tensor(I, c, x, NULL, n);
	/* A random orientation (the sets above are axis-aligned). */
	{
		double R[9], T[9];
		tu_random_rotation(rng, R, PI);
		bp_mat_mul(T, R, I);
		for (i = 0; i < 3; i++)
			for (j = 0; j < 3; j++) {
				double acc = 0;
				int m;
				for (m = 0; m < 3; m++)
					acc += T[3 * i + m] * R[3 * j + m];
				A[3 * i + j] = acc;
			}
		for (i = 0; i < 3; i++) /* exactly symmetric */
			for (j = 0; j < i; j++)
				A[3 * i + j] = A[3 * j + i];
	}
}

START_TEST(test_eig_vs_dsyev)
{
	int k, it;
	for (k = 0; k <= NKINDS; k++) {
		double ew = 0, er = 0, eo = 0, ev = 0;
		for (it = 0; it < 3000; it++) {
			double A[9], w[3], V[9], w2[3], V2[9], w0[3], n;
			int j;
			make_sym(A, k);
			n = fro(A);
			ck_assert_int_eq(bp_sym3_eig_jacobi(A, w, V), BP_OK);
			ck_assert_int_eq(bp_sym3_eig_jacobi(A, w0, NULL), BP_OK);
			ck_assert_int_eq(bp_sym3_eig_lapack(A, w2, V2), BP_OK);
			ck_assert(w[0] <= w[1] && w[1] <= w[2]);
			for (j = 0; j < 3; j++) {
				ew = fmax(ew, fabs(w[j] - w2[j]) / n);
				ck_assert(w0[j] == w[j]);
			}
			er = fmax(er, eig_resid(A, w, V));
			eo = fmax(eo, orth_err(V));
			/* Eigenvectors agree (up to sign) where the gap to
			 * the other eigenvalues is well above roundoff. */
			for (j = 0; j < 3; j++) {
				double gap = HUGE_VAL, a[3], b[3];
				int m;
				for (m = 0; m < 3; m++)
					if (m != j)
						gap = fmin(gap, fabs(w2[j] - w2[m]));
				if (gap < 1e-6 * n)
					continue;
				bp_mat_col(a, V, j);
				bp_mat_col(b, V2, j);
				ev = fmax(ev, (1 - fabs(bp_vec_dot(a, b))) * gap / n);
			}
		}
		fprintf(stderr, "eig %-14s: max |dw|/|A| %.2g, |Av-wv|/|A| %.2g, "
		        "orth %.2g, (1-|v.v'|)*gap/|A| %.2g\n",
		        k == NKINDS ? "symmetric" : kind_name[k], ew, er, eo, ev);
		ck_assert(ew < 1e-14);
		ck_assert(er < 1e-14);
		ck_assert(eo < 1e-14);
		ck_assert(ev < 1e-14);
	}
}
END_TEST

START_TEST(test_eig_special)
{
	static const double Id[9] = {2, 0, 0, 0, 2, 0, 0, 0, 2};
	static const double Z[9] = {0};
	static const double Rep[9] = {1, 1, 0, 1, 1, 0, 0, 0, 2};
	static const double Near[9] = {1, 1e-9, 0, 1e-9, 1 + 1e-9, 0, 0, 0, 1};
	/* The scatter of collinear points: rank 1. */
	static const double Lin[9] = {1, 2, 3, 2, 4, 6, 3, 6, 9};
	const double *cases[5] = {Id, Z, Rep, Near, Lin};
	double w[3], V[9], w2[3], V2[9], bad[9];
	int c, j;
	for (c = 0; c < 5; c++) {
		ck_assert_int_eq(bp_sym3_eig_jacobi(cases[c], w, V), BP_OK);
		ck_assert_int_eq(bp_sym3_eig_lapack(cases[c], w2, V2), BP_OK);
		ck_assert(orth_err(V) < 1e-15);
		ck_assert(eig_resid(cases[c], w, V) < 1e-15);
		for (j = 0; j < 3; j++)
			ck_assert(fabs(w[j] - w2[j]) <= 1e-15 * (fro(cases[c]) + 1e-300));
	}
	ck_assert(w[0] <= 1e-15 && w[1] <= 1e-15 && fabs(w[2] - 14) < 1e-14);
	memcpy(bad, Id, sizeof bad);
	bad[8] = NAN;
	ck_assert_int_eq(bp_sym3_eig_jacobi(bad, w, V), BP_EINVAL);
	ck_assert_int_eq(bp_sym3_eig_by(BP_LINALG_LAPACK, bad, w, NULL), BP_EINVAL);
}
END_TEST

/* PCTu frames of both backends agree and are rotations. */
START_TEST(test_pct_backends)
{
	int k, it;
	for (k = 0; k < NKINDS; k++) {
		double ea = 0, ed = 0;
		int nok = 0;
		for (it = 0; it < 2000; it++) {
			double x[3 * NMAX], y[3 * NMAX];
			struct bp_pose Pn, Pl;
			struct bp_pct_info in, il;
			size_t n = make_set(x, (enum kind)k);
			int stn, stl;
			move(y, x, n, 0.3);
			stn = bp_pct_frame(&Pn, y, NULL, n, NULL, &in);
			stl = bpi_pct_frame(&Pl, y, NULL, n, NULL, BP_LINALG_LAPACK,
			                    &il);
			ck_assert_int_eq(stn, stl);
			if (stn != BP_OK)
				continue;
			ed = fmax(ed, fmax(fabs(bp_mat_det(Pn.R) - 1),
			                   fabs(bp_mat_det(Pl.R) - 1)));
			ck_assert_int_eq(in.close, il.close);
			if (in.close)
				continue; /* axes not defined: any may do */
			nok++;
			ea = fmax(ea, rot_angle(Pn.R, Pl.R));
		}
		fprintf(stderr, "pct %-14s: %d well-defined frames, max angle "
		        "%.2g rad, |det R-1| %.2g\n", kind_name[k], nok, ea, ed);
		ck_assert(ed < 1e-12);
		ck_assert(ea < 1e-9);
		/* Near-collinear and near-isotropic clusters have two
		 * (nearly) equal moments: flagged, no axes to compare. */
		if (k == RANDOM || k == COPLANAR)
			ck_assert(nok > 1000);
	}
}
END_TEST

/* The backend is an argument, no state: each call of bp_sym3_eig_by()
 * and bp_svd3_by() is the decomposition it names, to the bit. */
START_TEST(test_select)
{
	static const double A[9] = {4, 1, 0.5, 1, 3, 0.25, 0.5, 0.25, 2};
	double w[2][3], V[2][9], U[2][9], s[2][3], W[2][9];
	ck_assert_int_eq(bp_sym3_eig_by(BP_LINALG_LAPACK, A, w[0], V[0]), BP_OK);
	ck_assert_int_eq(bp_sym3_eig_lapack(A, w[1], V[1]), BP_OK);
	ck_assert(memcmp(w[0], w[1], sizeof w[0]) == 0 &&
	          memcmp(V[0], V[1], sizeof V[0]) == 0);
	ck_assert_int_eq(bp_sym3_eig_by(BP_LINALG_NATIVE, A, w[0], V[0]), BP_OK);
	ck_assert_int_eq(bp_sym3_eig_jacobi(A, w[1], V[1]), BP_OK);
	ck_assert(memcmp(w[0], w[1], sizeof w[0]) == 0 &&
	          memcmp(V[0], V[1], sizeof V[0]) == 0);
	ck_assert_int_eq(bp_svd3_by(BP_LINALG_LAPACK, A, U[0], s[0], W[0]), BP_OK);
	ck_assert_int_eq(bp_svd3_lapack(A, U[1], s[1], W[1]), BP_OK);
	ck_assert(memcmp(U[0], U[1], sizeof U[0]) == 0 &&
	          memcmp(s[0], s[1], sizeof s[0]) == 0 &&
	          memcmp(W[0], W[1], sizeof W[0]) == 0);
	ck_assert_int_eq(bp_svd3_by(BP_LINALG_NATIVE, A, U[0], s[0], W[0]), BP_OK);
	ck_assert_int_eq(bp_svd3_jacobi(A, U[1], s[1], W[1]), BP_OK);
	ck_assert(memcmp(U[0], U[1], sizeof U[0]) == 0 &&
	          memcmp(s[0], s[1], sizeof s[0]) == 0 &&
	          memcmp(W[0], W[1], sizeof W[0]) == 0);
}
END_TEST

/* The small dense solves, against closed forms: a Cholesky factor known
 * in advance, the solution of a system built from it, the damped step of
 * a diagonal system, the rank test, a rotation put back, and the
 * eigen-solves. */
START_TEST(test_dense)
{
	/* L known, A = L L^T, b = A x for x known */
	static const double L0[16] = {2, 0, 0, 0, 1, 3, 0, 0, -1, 0.5, 1.5, 0,
	                              0.25, -2, 1, 0.5};
	static const double x0[4] = {1, -2, 0.5, 3};
	double A[16], L[16], b[4], x[4], g[4], H[16];
	int i, j, k;
	for (i = 0; i < 4; i++)
		for (j = 0; j < 4; j++) {
			A[4 * i + j] = 0;
			for (k = 0; k < 4; k++)
				A[4 * i + j] += L0[4 * i + k] * L0[4 * j + k];
		}
	memcpy(L, A, sizeof A);
	ck_assert_int_eq(bp_chol(L, 4, 4), 0);
	for (i = 0; i < 4; i++)
		for (j = 0; j <= i; j++)
			ck_assert_double_eq_tol(L[4 * i + j], L0[4 * i + j], 1e-14);
	for (i = 0; i < 4; i++) {
		b[i] = 0;
		for (j = 0; j < 4; j++)
			b[i] += A[4 * i + j] * x0[j];
	}
	bp_chol_solve(L, 4, 4, b);
	for (i = 0; i < 4; i++)
		ck_assert_double_eq_tol(b[i], x0[i], 1e-13);
	/* the damped step solves (A + lambda diag A) x = -g */
	for (i = 0; i < 4; i++) {
		g[i] = 0;
		for (j = 0; j < 4; j++)
			g[i] -= (A[4 * i + j] + (i == j ? 0.5 * A[4 * i + j] : 0)) * x0[j];
	}
	ck_assert_int_eq(bp_solve_damped(A, g, 4, 4, 0.5, x), 0);
	for (i = 0; i < 4; i++)
		ck_assert_double_eq_tol(x[i], x0[i], 1e-12);
	/* a diagonal system: x_i = -g_i / (h_i (1 + lambda)) */
	memset(H, 0, sizeof H);
	for (i = 0; i < 4; i++) {
		H[5 * i] = i + 1.0;
		g[i] = 2.0 * (i + 1);
	}
	ck_assert_int_eq(bp_solve_damped(H, g, 4, 4, 3, x), 0);
	for (i = 0; i < 4; i++)
		ck_assert_double_eq_tol(x[i], -0.5, 1e-15);
	/* not positive definite: 1; an unknown nothing depends on: -1 */
	memcpy(H, A, sizeof A);
	H[1] = H[4] = 10 * sqrt(A[0] * A[5]);
	ck_assert_int_eq(bp_solve_damped(H, g, 4, 4, 0, x), 1);
	ck_assert_int_eq(bp_full_rank(H, 4, 4, 1e-6), 0);
	ck_assert_int_eq(bp_chol(H, 4, 4), -1);
	memcpy(H, A, sizeof A);
	H[10] = 0;
	ck_assert_int_eq(bp_solve_damped(H, g, 4, 4, 1, x), -1);
	ck_assert_int_eq(bp_full_rank(A, 4, 4, 1e-6), 1);
	ck_assert_int_eq(bp_full_rank(A, BP_DENSE_MAX + 1, 4, 1e-6), 0);
	/* two columns 1e-8 from parallel: the second pivot is the sine of
	 * their angle, sqrt(1 - (1 - 1e-8)^2) = 1.4e-4 */
	{
		double N[4] = {1, 1 - 1e-8, 1 - 1e-8, 1};
		ck_assert_int_eq(bp_full_rank(N, 2, 2, 2e-4), 0);
		ck_assert_int_eq(bp_full_rank(N, 2, 2, 1e-4), 1);
	}
}
END_TEST

START_TEST(test_reorthonormalize)
{
	/* a rotation about (1, 2, 3) by 0.7 rad, each entry off by up to 1e-4 */
	double R[9], P[9], e0 = 0, e1 = 0;
	double u[3] = {1, 2, 3}, c = cos(0.7), s = sin(0.7);
	int i;
	bp_vec_normalize(u);
	for (i = 0; i < 9; i++) {
		int a = i / 3, b = i % 3;
		double cross = 0;
		if (a != b) {
			int k = 3 - a - b;
			cross = ((b - a + 3) % 3 == 1 ? -1 : 1) * u[k];
		}
		R[i] = (a == b ? c : 0) + (1 - c) * u[a] * u[b] + s * cross;
		R[i] += 1e-4 * sin(3.0 * i + 1);
	}
	bp_mat_tmul(P, R, R);
	for (i = 0; i < 9; i++)
		e0 = fmax(e0, fabs(P[i] - (i % 4 == 0)));
	bp_reorthonormalize(R);
	bp_mat_tmul(P, R, R);
	for (i = 0; i < 9; i++)
		e1 = fmax(e1, fabs(P[i] - (i % 4 == 0)));
	ck_assert(e0 > 1e-5);
	ck_assert_msg(e1 < 10 * e0 * e0, "%g -> %g", e0, e1);
}
END_TEST

START_TEST(test_eig_solves)
{
	static const double A[9] = {4, 1, 0.5, 1, 3, 0.25, 0.5, 0.25, 2};
	static const double x0[3] = {1, -1, 2};
	double b[3], x[3], eig[3], w[3], V[9], S[9] = {1, 0, 0, 0, 1, 0, 0, 0, 0};
	int i, j;
	for (i = 0; i < 3; i++) {
		b[i] = 0;
		for (j = 0; j < 3; j++)
			b[i] += A[3 * i + j] * x0[j];
	}
	ck_assert_int_eq(bp_solve_spd3(x, A, b, eig, 1e-12), BP_OK);
	for (i = 0; i < 3; i++)
		ck_assert_double_eq_tol(x[i], x0[i], 1e-13);
	ck_assert(eig[0] <= eig[1] && eig[1] <= eig[2]);
	ck_assert_int_eq(bp_solve_spd3(x, S, b, eig, 1e-12), BP_EDEGEN);
	/* from 0: A^-1 r; from 1: without the smallest eigenpair */
	ck_assert_int_eq(bp_sym3_eig_jacobi(A, w, V), BP_OK);
	bp_eig_solve(x, w, V, b, 3, 0);
	for (i = 0; i < 3; i++)
		ck_assert_double_eq_tol(x[i], x0[i], 1e-13);
	bp_eig_solve(x, w, V, b, 3, 1);
	{
		double d = 0, dx = 0;
		for (i = 0; i < 3; i++) {
			d += V[3 * i] * x[i];        /* along the first eigenvector */
			dx += V[3 * i] * x0[i];
		}
		ck_assert_double_eq_tol(d, 0, 1e-13);
		for (i = 0; i < 3; i++)
			ck_assert_double_eq_tol(x[i], x0[i] - dx * V[3 * i], 1e-13);
	}
}
END_TEST

static Suite *linalg_suite(void)
{
	Suite *s = suite_create("linalg");
	TCase *tc = tcase_create("jacobi-vs-lapack");
	tcase_add_checked_fixture(tc, setup, teardown);
	tcase_set_timeout(tc, 120);
	tcase_add_test(tc, test_svd_vs_dgesvd);
	tcase_add_test(tc, test_svd_special);
	tcase_add_test(tc, test_eig_vs_dsyev);
	tcase_add_test(tc, test_eig_special);
	tcase_add_test(tc, test_pct_backends);
	tcase_add_test(tc, test_select);
	tcase_add_test(tc, test_dense);
	tcase_add_test(tc, test_reorthonormalize);
	tcase_add_test(tc, test_eig_solves);
	suite_add_tcase(s, tc);
	return s;
}

int main(void) { return tu_run(linalg_suite()); }
