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
 * near-isotropic sets.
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

#endif
