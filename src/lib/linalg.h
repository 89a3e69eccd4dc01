/*
 * linalg.h - the 3x3 decompositions of the pose estimators (pose.h): a
 * symmetric eigen-decomposition and a singular value decomposition, each
 * hand-written (cyclic Jacobi, one-sided Jacobi) and each also through
 * LAPACK (dsyev, dgesvd), the reference.  Matrices are row-major double[9].
 *
 * An estimator takes the backend of its options (estimate.h,
 * bp_est_opts.linalg; poseest --linalg): BP_LINALG_NATIVE by default,
 * several times faster than LAPACK for 3x3 and tested against it
 * (tests/unit/check_linalg.c) on random, coplanar, near-collinear and
 * near-isotropic sets.  And the small dense solves of the knee chain and
 * the functional joint fits (Cholesky, the damped step, a rank test,
 * re-orthonormalisation).
 */
#ifndef BONEPOSE_LINALG_H
#define BONEPOSE_LINALG_H

/* enum bp_linalg (BP_LINALG_NATIVE, BP_LINALG_LAPACK), the backend, is
 * estimate.h's: an estimator's option. */
#include "bonepose/estimate.h"

/*
 * Eigen-decomposition of the symmetric A (only its upper triangle is
 * read): eigenvalues w in increasing order, eigenvectors the columns of
 * the orthogonal V (V may be NULL: eigenvalues only).  Returns BP_OK, or
 * BP_ENOCONV if the method did not converge (never seen with finite
 * input), BP_EINVAL for a non-finite A.
 */
int bp_sym3_eig_by(enum bp_linalg la, const double A[9], double w[3],
                   double V[9]);
int bp_sym3_eig_jacobi(const double A[9], double w[3], double V[9]);
int bp_sym3_eig_lapack(const double A[9], double w[3], double V[9]);

/*
 * A = U diag(s) V^T with s in decreasing order (s >= 0) and U, V
 * orthogonal (either may have determinant -1, as LAPACK's).  The columns
 * of U for zero singular values (rank-deficient A, such as the
 * cross-covariance of coplanar points) complete an orthonormal basis.
 * Returns BP_OK, BP_ENOCONV or BP_EINVAL as bp_sym3_eig_by().
 */
int bp_svd3_by(enum bp_linalg la, const double A[9], double U[9], double s[3],
               double V[9]);
int bp_svd3_jacobi(const double A[9], double U[9], double s[3], double V[9]);
int bp_svd3_lapack(const double A[9], double U[9], double s[3], double V[9]);

/* Largest order of bp_symn_eig(). */
#define BP_SYMN_MAX 8

/*
 * Eigen-decomposition of a symmetric n x n matrix (row-major, only its
 * upper triangle is read), 1 <= n <= BP_SYMN_MAX, always through LAPACK
 * dsyev: eigenvalues w (n) in increasing order, eigenvectors the columns of
 * the orthogonal n x n V (row-major; may be NULL).  For the 6 x 6 normal
 * matrices of the functional joint methods (functional.h).  BP_OK,
 * BP_EINVAL (n out of range: nothing is written; or a non-finite element:
 * w and V are NaN) or BP_ENOCONV.
 */
int bp_symn_eig(const double *A, int n, double *w, double *V);

/* ---- small dense solves (the knee chain's normal equations, chain.c and
 * chaincal.c; the functional joint fits, functional.c) ------------------
 * Matrices are row-major with leading dimension lda (>= n). */

/* Largest order of bp_solve_damped() and bp_full_rank(). */
#define BP_DENSE_MAX 16

/* Cholesky A = L L^T of the n x n symmetric positive definite A (its
 * lower triangle read; L's lower triangle written over it): 0, or -1 at a
 * pivot that is not positive. */
int bp_chol(double *A, int n, int lda);
/* Solve L L^T x = b in place (b becomes x), L from bp_chol(). */
void bp_chol_solve(const double *L, int n, int lda, double *b);
/*
 * Solve (H + lambda diag H) x = -g (Levenberg-Marquardt's damped step),
 * on the system scaled to unit diagonal, n <= BP_DENSE_MAX: 0; 1 when the
 * damped matrix is not positive definite (more damping may help); -1 when
 * a diagonal entry is not positive and finite (an unknown nothing depends
 * on) or n is out of range.
 */
int bp_solve_damped(const double *H, const double *g, int n, int lda,
                    double lambda, double *x);
/* Does the n x n normal matrix H determine all its unknowns?  1 if every
 * pivot of the Cholesky factor of its unit-diagonal scaling (the sine of
 * the angle between a column and the span of the earlier ones) is at
 * least tol; 0 otherwise (or n out of range). */
int bp_full_rank(const double *H, int n, int lda, double tol);
/* R (3 I - R^T R) / 2: one Newton-Schulz step of a nearly orthonormal R
 * back onto the rotations (products of rotations drift by rounding; the
 * error ||R^T R - I|| becomes about its square). */
void bp_reorthonormalize(double R[9]);
/* x = A^-1 b for a symmetric 3 x 3 A through its eigen-decomposition
 * (cyclic Jacobi), eig receiving the eigenvalues (increasing): BP_OK;
 * BP_EDEGEN unless A is positive definite, its smallest eigenvalue above
 * singular times its largest. */
int bp_solve_spd3(double x[3], const double A[9], const double b[3],
                  double eig[3], double singular);
/* x = sum over the eigenpairs i >= from of (v_i . r / w_i) v_i: A^-1 r for
 * A = V diag(w) V^T (from 0), or the solution orthogonal to the first
 * eigenvectors (V n x n row-major, its columns the eigenvectors). */
void bp_eig_solve(double *x, const double *w, const double *V,
                  const double *r, int n, int from);

#endif
