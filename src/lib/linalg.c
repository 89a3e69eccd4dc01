/*
 * linalg.c - 3x3 symmetric eigen-decomposition and SVD (linalg.h): cyclic
 * Jacobi, one-sided (Hestenes) Jacobi, and the LAPACK reference.
 *
 * Both Jacobi methods work on a copy scaled by a power of two (exact), so
 * that no square over- or underflows, and stop when every off-diagonal
 * element (eigen) or every column pair's inner product (SVD) is negligible
 * relative to its own diagonal or column norms: the results are accurate
 * to a few ulps of the matrix norm, as LAPACK's.  Zero columns (a
 * rank-deficient cross-covariance) are left alone instead of rotated
 * forever, and U is completed by cross products.
 */
#include "bonepose/error.h"
#include "bonepose/estimate.h"
#include "bonepose/geom.h"
#include "linalg.h"

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <string.h>

/* LAPACK, Fortran calling convention (gfortran: hidden string lengths). */
extern void dgesvd_(const char *jobu, const char *jobvt, const int *m,
                    const int *n, double *a, const int *lda, double *s,
                    double *u, const int *ldu, double *vt, const int *ldvt,
                    double *work, const int *lwork, int *info, size_t ljobu,
                    size_t ljobvt);
extern void dsyev_(const char *jobz, const char *uplo, const int *n, double *a,
                   const int *lda, double *w, double *work, const int *lwork,
                   int *info, size_t ljobz, size_t luplo);

#define MAX_SWEEPS 60

int bp_sym3_eig_by(enum bp_linalg la, const double A[9], double w[3],
                   double V[9])
{
	return la == BP_LINALG_LAPACK ? bp_sym3_eig_lapack(A, w, V)
	                              : bp_sym3_eig_jacobi(A, w, V);
}

int bp_svd3_by(enum bp_linalg la, const double A[9], double U[9], double s[3],
               double V[9])
{
	return la == BP_LINALG_LAPACK ? bp_svd3_lapack(A, U, s, V)
	                              : bp_svd3_jacobi(A, U, s, V);
}

static int all_finite(const double A[9])
{
	int i;
	for (i = 0; i < 9; i++)
		if (!isfinite(A[i]))
			return 0;
	return 1;
}

/* The power of two 2^-e that brings max |A_ij| into [0.5, 1); 1 for 0. */
static double pow2_scale(const double A[9])
{
	double m = 0;
	int i, e;
	for (i = 0; i < 9; i++)
		m = fmax(m, fabs(A[i]));
	if (m == 0)
		return 1;
	(void)frexp(m, &e);
	return ldexp(1.0, -e);
}

/* The Jacobi rotation for cot(2 phi) = theta: c = cos(phi), s = sin(phi)
 * for the smaller root, t = tan(phi) (t^2 + 2 t theta - 1 = 0). */
static double jacobi_rot(double theta, double *c, double *s)
{
	double t;
	if (fabs(theta) > 1e150)
		t = 0.5 / theta;
	else
		t = (theta >= 0 ? 1.0 : -1.0) /
		    (fabs(theta) + sqrt(theta * theta + 1));
	*c = 1 / sqrt(t * t + 1);
	*s = t * *c;
	return t;
}

/* ---- symmetric eigen-decomposition: cyclic Jacobi -------------------- */

int bp_sym3_eig_jacobi(const double A[9], double w[3], double V[9])
{
	static const int P[3] = {0, 0, 1}, Q[3] = {1, 2, 2};
	double a[3][3], v[3][3], sc, fro2 = 0, floor2;
	int i, j, k, sweep, rotated = 1;
	if (!all_finite(A))
		return BP_EINVAL;
	sc = pow2_scale(A);
	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++) {
			a[i][j] = (j >= i ? A[3 * i + j] : A[3 * j + i]) * sc;
			v[i][j] = i == j;
			fro2 += a[i][j] * a[i][j];
		}
	/* An off-diagonal element below eps^2 |A| moves no eigenvalue or
	 * eigenvector by anything representable at |A|'s scale. */
	floor2 = fro2 * DBL_EPSILON * DBL_EPSILON * DBL_EPSILON * DBL_EPSILON;
	for (sweep = 0; sweep < MAX_SWEEPS && rotated; sweep++) {
		rotated = 0;
		for (k = 0; k < 3; k++) {
			int p = P[k], q = Q[k], r = 3 - p - q;
			double apq = a[p][q], theta, t, c, s, arp, arq;
			if (apq == 0)
				continue;
			if (fabs(apq) <= 0.125 * DBL_EPSILON *
			                         sqrt(fabs(a[p][p]) * fabs(a[q][q])) ||
			    apq * apq <= floor2) {
				a[p][q] = a[q][p] = 0;
				continue;
			}
			/* The rotation that zeroes a_pq. */
			theta = (a[q][q] - a[p][p]) / (2 * apq);
			t = jacobi_rot(theta, &c, &s);
			a[p][p] -= t * apq;
			a[q][q] += t * apq;
			a[p][q] = a[q][p] = 0;
			arp = a[r][p];
			arq = a[r][q];
			a[r][p] = a[p][r] = c * arp - s * arq;
			a[r][q] = a[q][r] = s * arp + c * arq;
			for (i = 0; i < 3; i++) {
				double vp = v[i][p], vq = v[i][q];
				v[i][p] = c * vp - s * vq;
				v[i][q] = s * vp + c * vq;
			}
			rotated = 1;
		}
	}
	if (rotated)
		return BP_ENOCONV;
	/* Sort ascending (three elements: insertion), columns with them. */
	{
		int ord[3] = {0, 1, 2};
		for (i = 1; i < 3; i++)
			for (j = i; j > 0 && a[ord[j]][ord[j]] < a[ord[j - 1]][ord[j - 1]];
			     j--) {
				int tmp = ord[j];
				ord[j] = ord[j - 1];
				ord[j - 1] = tmp;
			}
		for (j = 0; j < 3; j++) {
			w[j] = a[ord[j]][ord[j]] / sc;
			if (V)
				for (i = 0; i < 3; i++)
					V[3 * i + j] = v[i][ord[j]];
		}
	}
	return BP_OK;
}

/* ---- SVD: one-sided Jacobi ------------------------------------------- */

static double dot3(const double a[3], const double b[3])
{
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(double out[3], const double a[3], const double b[3])
{
	out[0] = a[1] * b[2] - a[2] * b[1];
	out[1] = a[2] * b[0] - a[0] * b[2];
	out[2] = a[0] * b[1] - a[1] * b[0];
}

static void unit3(double v[3])
{
	double n = sqrt(dot3(v, v));
	v[0] /= n;
	v[1] /= n;
	v[2] /= n;
}

int bp_svd3_jacobi(const double A[9], double U[9], double s[3], double V[9])
{
	static const int P[3] = {0, 0, 1}, Q[3] = {1, 2, 2};
	/* Columns: wc[j] is column j of A V, vc[j] column j of V. */
	double wc[3][3], vc[3][3], sv[3], sc, fro2 = 0, tiny2;
	double u[3][3];
	int i, j, k, sweep, rotated = 1, ord[3] = {0, 1, 2};
	if (!all_finite(A))
		return BP_EINVAL;
	sc = pow2_scale(A);
	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++) {
			wc[j][i] = A[3 * i + j] * sc;
			vc[j][i] = i == j;
			fro2 += wc[j][i] * wc[j][i];
		}
	if (fro2 == 0) {
		for (i = 0; i < 9; i++)
			U[i] = V[i] = (i % 4 == 0);
		s[0] = s[1] = s[2] = 0;
		return BP_OK;
	}
	/* A column this short is roundoff (a zero singular value): it is
	 * orthogonal to everything, and rotating it would never converge. */
	tiny2 = fro2 * 4 * DBL_EPSILON * DBL_EPSILON;
	for (sweep = 0; sweep < MAX_SWEEPS && rotated; sweep++) {
		rotated = 0;
		for (k = 0; k < 3; k++) {
			int p = P[k], q = Q[k];
			double al = dot3(wc[p], wc[p]), be = dot3(wc[q], wc[q]);
			double ga = dot3(wc[p], wc[q]), zeta, c, sn;
			if (ga == 0 || al <= tiny2 || be <= tiny2 ||
			    fabs(ga) <= 8 * DBL_EPSILON * sqrt(al) * sqrt(be))
				continue;
			/* The rotation of columns p, q that makes them
			 * orthogonal: cot(2 phi) = (be - al) / (2 ga). */
			zeta = (be - al) / (2 * ga);
			(void)jacobi_rot(zeta, &c, &sn);
			for (i = 0; i < 3; i++) {
				double wp = wc[p][i], wq = wc[q][i];
				double vp = vc[p][i], vq = vc[q][i];
				wc[p][i] = c * wp - sn * wq;
				wc[q][i] = sn * wp + c * wq;
				vc[p][i] = c * vp - sn * vq;
				vc[q][i] = sn * vp + c * vq;
			}
			rotated = 1;
		}
	}
	if (rotated)
		return BP_ENOCONV;
	for (j = 0; j < 3; j++) { /* |w_j|, without underflow */
		double m = fmax(fabs(wc[j][0]), fmax(fabs(wc[j][1]), fabs(wc[j][2])));
		sv[j] = 0;
		if (m > 0) {
			double a = wc[j][0] / m, b = wc[j][1] / m, c = wc[j][2] / m;
			sv[j] = m * sqrt(a * a + b * b + c * c);
		}
	}
	for (i = 1; i < 3; i++)
		for (j = i; j > 0 && sv[ord[j]] > sv[ord[j - 1]]; j--) {
			int tmp = ord[j];
			ord[j] = ord[j - 1];
			ord[j - 1] = tmp;
		}
	/* U: u1 = w1 / s1; u2 = w2 / s2 made exactly orthogonal to u1 (or
	 * any unit vector orthogonal to u1 if s2 is roundoff); u3 = +-u1 x
	 * u2, the sign that of w3 (so that A = U S V^T) when w3 is not 0. */
	for (i = 0; i < 3; i++)
		u[0][i] = wc[ord[0]][i] / sv[ord[0]];
	if (sv[ord[1]] * sv[ord[1]] > tiny2) {
		double d;
		for (i = 0; i < 3; i++)
			u[1][i] = wc[ord[1]][i] / sv[ord[1]];
		d = dot3(u[0], u[1]);
		for (i = 0; i < 3; i++)
			u[1][i] -= d * u[0][i];
	} else {
		double e[3] = {0, 0, 0};
		int m = 0;
		for (i = 1; i < 3; i++)
			if (fabs(u[0][i]) < fabs(u[0][m]))
				m = i;
		e[m] = 1;
		cross3(u[1], u[0], e);
	}
	unit3(u[1]);
	cross3(u[2], u[0], u[1]);
	if (dot3(u[2], wc[ord[2]]) < 0)
		for (i = 0; i < 3; i++)
			u[2][i] = -u[2][i];
	for (j = 0; j < 3; j++) {
		s[j] = sv[ord[j]] / sc;
		for (i = 0; i < 3; i++) {
			U[3 * i + j] = u[j][i];
			V[3 * i + j] = vc[ord[j]][i];
		}
	}
	return BP_OK;
}

/* ---- LAPACK ---------------------------------------------------------- */

int bp_sym3_eig_lapack(const double A[9], double w[3], double V[9])
{
	double a[9], work[64];
	int n = 3, lda = 3, lwork = 64, info = 0, i, j;
	if (!all_finite(A))
		return BP_EINVAL;
	/* Column-major a[i + 3j] = A_ij, from the upper triangle. */
	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++)
			a[i + 3 * j] = j >= i ? A[3 * i + j] : A[3 * j + i];
	dsyev_(V ? "V" : "N", "U", &n, a, &lda, w, work, &lwork, &info, 1, 1);
	if (info != 0)
		return BP_ENOCONV;
	if (V)
		for (i = 0; i < 3; i++)
			for (j = 0; j < 3; j++)
				V[3 * i + j] = a[i + 3 * j];
	return BP_OK;
}

int bp_svd3_lapack(const double A[9], double U[9], double s[3], double V[9])
{
	double a[9], u[9], vt[9], work[64];
	int three = 3, lwork = 64, info = 0, i, j;
	if (!all_finite(A))
		return BP_EINVAL;
	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++)
			a[i + 3 * j] = A[3 * i + j];
	dgesvd_("A", "A", &three, &three, a, &three, s, u, &three, vt, &three,
	        work, &lwork, &info, 1, 1);
	if (info != 0)
		return BP_ENOCONV;
	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++) {
			U[3 * i + j] = u[i + 3 * j];
			V[3 * i + j] = vt[j + 3 * i]; /* V = (V^T)^T */
		}
	return BP_OK;
}

int bp_symn_eig(const double *A, int n, double *w, double *V)
{
	double a[BP_SYMN_MAX * BP_SYMN_MAX], work[64];
	int lda = n, lwork = 64, info = 0, i, j;
	if (n < 1 || n > BP_SYMN_MAX)
		return BP_EINVAL;
	for (i = 0; i < n * n; i++)
		if (!isfinite(A[i])) {
			for (j = 0; j < n; j++)
				w[j] = NAN;
			if (V)
				for (j = 0; j < n * n; j++)
					V[j] = NAN;
			return BP_EINVAL;
		}
	for (i = 0; i < n; i++)
		for (j = 0; j < n; j++)
			a[i + n * j] = j >= i ? A[n * i + j] : A[n * j + i];
	dsyev_(V ? "V" : "N", "U", &n, a, &lda, w, work, &lwork, &info, 1, 1);
	if (info != 0)
		return BP_ENOCONV;
	if (V)
		for (i = 0; i < n; i++)
			for (j = 0; j < n; j++)
				V[n * i + j] = a[i + n * j];
	return BP_OK;
}

/* ---- small dense solves ------------------------------------------------ */

int bp_chol(double *A, int n, int lda)
{
	int i, j, k;
	for (j = 0; j < n; j++) {
		double s = A[j * lda + j];
		for (k = 0; k < j; k++)
			s -= A[j * lda + k] * A[j * lda + k];
		if (!(s > 0))
			return -1;
		s = sqrt(s);
		A[j * lda + j] = s;
		for (i = j + 1; i < n; i++) {
			double t = A[i * lda + j];
			for (k = 0; k < j; k++)
				t -= A[i * lda + k] * A[j * lda + k];
			A[i * lda + j] = t / s;
		}
	}
	return 0;
}

void bp_chol_solve(const double *L, int n, int lda, double *b)
{
	int i, k;
	for (i = 0; i < n; i++) {
		double s = b[i];
		for (k = 0; k < i; k++)
			s -= L[i * lda + k] * b[k];
		b[i] = s / L[i * lda + i];
	}
	for (i = n - 1; i >= 0; i--) {
		double s = b[i];
		for (k = i + 1; k < n; k++)
			s -= L[k * lda + i] * b[k];
		b[i] = s / L[i * lda + i];
	}
}

/* The scales 1 / sqrt(H_ii) to unit diagonal: 0, or -1 for a diagonal
 * entry that is not positive and finite or n out of range. */
static int unit_scales(const double *H, int n, int lda, double *sc)
{
	int i;
	if (n < 1 || n > BP_DENSE_MAX)
		return -1;
	for (i = 0; i < n; i++) {
		double h = H[i * lda + i];
		if (!(h > 0) || !isfinite(h))
			return -1;
		sc[i] = 1 / sqrt(h);
	}
	return 0;
}

int bp_solve_damped(const double *H, const double *g, int n, int lda,
                    double lambda, double *x)
{
	double A[BP_DENSE_MAX * BP_DENSE_MAX], sc[BP_DENSE_MAX];
	int i, j;
	if (unit_scales(H, n, lda, sc) != 0)
		return -1;
	for (i = 0; i < n; i++) {
		for (j = 0; j <= i; j++)
			A[i * n + j] = H[i * lda + j] * sc[i] * sc[j];
		A[i * n + i] = 1 + lambda;
		x[i] = -g[i] * sc[i];
	}
	if (bp_chol(A, n, n) != 0)
		return 1;
	bp_chol_solve(A, n, n, x);
	for (i = 0; i < n; i++)
		x[i] *= sc[i];
	return 0;
}

int bp_full_rank(const double *H, int n, int lda, double tol)
{
	double A[BP_DENSE_MAX * BP_DENSE_MAX], sc[BP_DENSE_MAX];
	int i, j;
	if (unit_scales(H, n, lda, sc) != 0)
		return 0;
	for (i = 0; i < n; i++)
		for (j = 0; j <= i; j++)
			A[i * n + j] = H[i * lda + j] * sc[i] * sc[j];
	if (bp_chol(A, n, n) != 0)
		return 0;
	for (i = 0; i < n; i++)
		if (!(A[i * n + i] >= tol))
			return 0;
	return 1;
}

void bp_reorthonormalize(double R[9])
{
	double P[9], Q[9];
	int i;
	bp_mat_tmul(P, R, R);
	for (i = 0; i < 9; i++)
		P[i] = ((i % 4 == 0) ? 1.5 : 0.0) - 0.5 * P[i];
	bp_mat_mul(Q, R, P);
	memcpy(R, Q, sizeof Q);
}

int bp_solve_spd3(double x[3], const double A[9], const double b[3],
                  double eig[3], double singular)
{
	double V[9], y[3];
	int i, st = bp_sym3_eig_jacobi(A, eig, V);
	if (st != BP_OK)
		return st;
	if (!(eig[2] > 0) || !(eig[0] > singular * eig[2]))
		return BP_EDEGEN;
	bp_mat_tvec(y, V, b);
	for (i = 0; i < 3; i++)
		y[i] /= eig[i];
	bp_mat_vec(x, V, y);
	return BP_OK;
}

void bp_eig_solve(double *x, const double *w, const double *V,
                  const double *r, int n, int from)
{
	int i, j;
	for (j = 0; j < n; j++)
		x[j] = 0;
	for (i = from; i < n; i++) {
		double d = 0;
		for (j = 0; j < n; j++)
			d += V[n * j + i] * r[j];
		d /= w[i];
		for (j = 0; j < n; j++)
			x[j] += d * V[n * j + i];
	}
}
