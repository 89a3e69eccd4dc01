/*
 * pose.h - bone pose estimators: the pose of a technical frame from the
 * positions of a cluster of markers (poseest(1)).
 *
 * Four estimators, as compared by Cereatti, Della Croce & Cappozzo 2006:
 *   - bp_pose_geometric(): the paper's four-marker frame (conventions.md);
 *   - bp_pose_svd(): weighted least-squares rigid fit of a reference
 *     configuration (Soderkvist & Wedin 1993; Challis 1995; Cappozzo et al.
 *     1997), 3x3 SVD (linalg.h: Jacobi; an estimator object may take
 *     LAPACK dgesvd, estimate.h) with the reflection correction;
 *   - bp_pct_frame(): point cluster technique, principal axes of the
 *     cluster's inertia tensor (Andriacchi et al. 1998), with unit or given
 *     masses (PCTu), and axis order and sign kept continuous;
 *   - bp_pcta_masses(): the PCTa mass adjustment (NLopt), after which
 *     bp_pct_frame() gives the PCTa frame.
 * Points are arrays of n rows of 3 doubles (mm).  A NaN coordinate marks a
 * missing marker.  Functions return BP_OK or a status of bonepose.h and
 * never print.
 */
#ifndef BONEPOSE_POSE_H
#define BONEPOSE_POSE_H

#include <stddef.h>

#include "bonepose/estimate.h"
#include "bonepose/geom.h"

/*
 * A point set is taken as (near-)collinear, so that a rotation about its
 * line is undetermined, when the second singular value of its centred,
 * weighted coordinates is below this fraction of the first: the points
 * leave their best-fit line by less than 1e-4 of their spread (0.01 mm on
 * a 100 mm cluster).
 */
#define BP_POSE_COLLINEAR 1e-4

/* Two inertia eigenvalues closer than this fraction of the largest are
 * taken as equal (to rounding): their axes are undetermined and PCT gives
 * no frame (BP_EDEGEN). */
#define BP_PCT_REPEATED 1e-9

/* ---- geometric ------------------------------------------------------- */

/*
 * The paper's four-marker technical frame, with marker roles a, b, c, d
 * (ATH1, ATH2, LTH3, PTH1 in the paper): origin O = (b + c) / 2;
 * n = unit((c - b) x (d - b)); Y = unit of (a - O) projected on the plane
 * of b, c, d; Z = s unit(n x Y), s = +-1; X = Y x Z.
 *
 * The sign s: with SIDE NULL or *SIDE == 0, the convention's rule,
 * Z . (c - b) > 0, and *SIDE (if given) receives the s chosen.  With *SIDE
 * = +1 or -1, s = *SIDE whatever the test says.  Calibrate once with
 * *SIDE = 0 on the static cluster and pass the same SIDE for every frame:
 * the frame is then body-fixed (n and Y are), whereas the per-frame test
 * flips Z and X whenever c - b turns across the plane normal to Z, which
 * skin artifacts do when c - b is nearly parallel to Y.
 * BP_EINVAL: a NaN marker; BP_EDEGEN: b, c, d collinear, or a - O normal to
 * their plane, or, when the rule picks s, c - b along Y (so that it
 * decides nothing), to within BP_POSE_COLLINEAR (the sine of the angle
 * between c - b and d - b, or between a - O and the normal; the cosine
 * between c - b and Z).
 * The pose is NaN unless BP_OK.
 */
int bp_pose_geometric(struct bp_pose *P, const double a[3], const double b[3],
                      const double c[3], const double d[3], int *side);

/* ---- SVD ------------------------------------------------------------- */

struct bp_svd_info {
	size_t nused;     /* markers in the fit (finite in both, weight > 0) */
	double rms;       /* sqrt(sum w |y - (R x + t)|^2 / sum w), mm */
	double s[3];      /* singular values of the cross-covariance */
	int reflection;   /* 1 if det(U V^T) < 0 was corrected */
};

/*
 * Rigid fit y_i ~ R x_i + t minimising sum w_i |y_i - R x_i - t|^2 over
 * rotations R (det +1): with centroids xm, ym and
 * C = sum w_i (y_i - ym)(x_i - xm)^T = U S V^T,
 * R = U diag(1, 1, det(U V^T)) V^T, t = ym - R xm.  x: reference, y:
 * current, n points; w: weights (NULL: all 1; negative is BP_EINVAL).
 * A point with a NaN coordinate in x or y, or weight 0, is left out.
 * BP_EDEGEN when fewer than 3 points are left or the points left are
 * (near-)collinear in x or in y (BP_POSE_COLLINEAR); the pose is NaN then.
 * info may be NULL; it is filled as far as known.
 */
int bp_pose_svd(struct bp_pose *P, const double *x, const double *y,
                const double *w, size_t n, struct bp_svd_info *info);

/* ---- point cluster technique ----------------------------------------- */

/*
 * Inertia tensor of point masses about their mass centre:
 * c = sum m_i p_i / sum m_i, I = sum m_i (|r_i|^2 E - r_i r_i^T), r_i =
 * p_i - c (row-major I, units of m mm^2).  m NULL: unit masses.  BP_EINVAL
 * for a NaN point, a negative mass or a zero total mass.
 */
int bp_pct_tensor(double I[9], double c[3], const double *p, const double *m,
                  size_t n);

struct bp_pct_info {
	double lambda[3]; /* eigenvalues along the frame's x, y, z axes */
	int close;        /* 1 if two eigenvalues are within BP_PCT_CLOSE */
	int swapped;      /* 1 if the axis order differs from eigenvalue order */
	int flipped;      /* axes whose sign was changed for continuity */
};

/*
 * The PCT technical frame of n points with masses m (NULL: unit): origin
 * at the mass centre, axes the principal axes of inertia (linalg.h:
 * Jacobi; an estimator object may take LAPACK dsyev).
 * Without prev (NULL), the axes are in increasing eigenvalue order and
 * each of x, y has the sign that makes the third moment sum m (r . e)^3
 * positive (a body-fixed rule), z = x X y.  With prev (the frame of the
 * previous frame), each axis is matched to the previous axis with the
 * largest |dot| (best of the 6 orders), its sign made to agree with it,
 * and the frame kept right-handed by flipping the least certain axis.
 * BP_EINVAL for NaN input; BP_EDEGEN when the tensor has a zero or
 * repeated-to-roundoff eigenvalue pattern that defines no frame (all
 * points coincident or collinear, or two principal moments equal within
 * BP_PCT_REPEATED: info->lambda then holds them, in increasing order, and
 * info->close is 1).  The pose is NaN unless BP_OK.
 */
int bp_pct_frame(struct bp_pose *P, const double *p, const double *m,
                 size_t n, const struct bp_pose *prev,
                 struct bp_pct_info *info);

/* bp_pose_svd() and bp_pct_frame() with the backend of their 3x3
 * decompositions chosen (those two are these with BP_LINALG_NATIVE): for
 * the estimator objects (estimate.c, bp_est_opts.linalg) and the tests. */
int bpi_pose_svd(struct bp_pose *P, const double *x, const double *y,
                 const double *w, size_t n, enum bp_linalg la,
                 struct bp_svd_info *info);
int bpi_pct_frame(struct bp_pose *P, const double *p, const double *m,
                  size_t n, const struct bp_pose *prev, enum bp_linalg la,
                  struct bp_pct_info *info);

/* The sum of the squared eigenvalues of the inertia tensor of p with
 * masses m (its squared Frobenius norm); NaN on bad input. */
double bp_pct_lambda(const double *p, const double *m, size_t n);

/* The options of the PCTa mass adjustment, struct bp_pcta_opts and
 * bp_pcta_opts_default(), are estimate.h's. */

struct bp_pcta_info {
	double resid;       /* Lambda(m) / Lambda0 - 1 at the solution */
	int nevals;         /* objective evaluations */
	int nlopt_status;   /* NLopt's result code */
};

/*
 * PCTa masses: minimise f(m) = (Lambda(m) / Lambda0 - 1)^2, Lambda the sum
 * of squared inertia eigenvalues of the current points, subject to
 * mmin <= m_i <= mmax and sum m_i = n, from unit masses (or, with
 * opts->warm, from the finite masses m holds: the previous frame's), with NLopt's
 * LD_SLSQP and the analytic gradient dLambda/dm_i = 2 <I, A(r_i)>,
 * A(r) = |r|^2 E - r r^T.  m (n values) receives the masses.  BP_OK: the
 * relative residual is within opts->tol; BP_ENOCONV: it is not (m holds
 * the best masses found); BP_EINVAL: bad input (NaN points, n < 2,
 * Lambda0 <= 0).  opts NULL: defaults.
 */
int bp_pcta_masses(double *m, const double *p, size_t n, double lambda0,
                   const struct bp_pcta_opts *opts, struct bp_pcta_info *info);
/* bp_pcta_status_str(), the words of bp_pcta_info.nlopt_status, is
 * estimate.h's. */

#endif
