/*
 * chain_internal.h - what the per-frame chain estimator (chain.c) shares
 * with the calibration over a trial and the weights estimated from it
 * (chaincal.c): the normal equations of one frame, the small dense
 * algebra, the Levenberg-Marquardt fit of one frame, and the estimator's
 * own data.  Private to the core library: never installed, never included
 * by programs.
 */
#ifndef BONEPOSE_CHAIN_INTERNAL_H
#define BONEPOSE_CHAIN_INTERNAL_H

#include <stddef.h>

#include "bonepose/chain.h"
#include "bonepose/geom.h"
#include "bonepose/knee.h"
#include "bonepose/estimate.h"
#include "linalg.h"

/* Unknowns of one frame (6 + ndof) and with the calibration parameters. */
#define NP_MAX (6 + BP_KNEE_MAXDOF)
#define P_MAX (NP_MAX + BP_KNEE_MAXTHETA)
#if P_MAX > BP_DENSE_MAX
#error "the chain's normal equations exceed linalg.h's dense solves"
#endif

/* Levenberg-Marquardt's damping: start, floor, and the ceiling beyond
 * which no step lowers the cost. */
#define LM_LAMBDA0 1e-4
#define LM_LAMBDA_MIN 1e-15
#define LM_LAMBDA_MAX 1e10
/* A step near a Gauss-Newton step that changes the cost by at most this
 * fraction of it (in either direction) ends the iterations: the cost is
 * then flat to rounding (residuals of about 1 mm computed from
 * coordinates of about 1000 mm carry a relative rounding error near
 * 1e-13, and so does the cost), and such a step moves the markers by
 * about 1e-6 of the RMS residual or less.  Without this test, a
 * tolerance xtol below the rounding would only be met after a series of
 * rejected steps. */
#define LM_FLAT 1e-12

/* One frame's data: local coordinates, effective weights (the shank's
 * times W_s), current positions, and which markers are used. */
struct fitdata {
	size_t nt, ns;
	const double *x, *s, *wt, *ws, *y, *z;
	const double *wt3;          /* NULL, or the thigh markers'
	                               per-coordinate weights (nt x 3,
	                               femur frame), used instead of wt */
	const unsigned char *use;   /* nt + ns flags */
};

/* The normal equations J^T W J, J^T W e of the femur-frame residuals e,
 * over P = 6 + nq + nth unknowns (d, tau, q, theta), and what the step
 * bound needs. */
struct neq {
	double H[P_MAX * P_MAX];  /* row-major P x P, both triangles */
	double g[P_MAX];
	double cost;              /* sum w |e|^2, mm^2 */
	double sw;                /* sum of the weights used */
	size_t n;                 /* markers used */
	double rmax;              /* largest |p| of a marker, femur frame */
	double cmax[P_MAX];       /* q, theta: the largest |dp/dq_k| */
};

struct bp_chain {
	struct bp_knee knee;
	int nq;
	size_t nt, ns;
	double *x, *s;        /* local coordinates */
	double *wt, *ws;      /* the caller's weights (for the SVD starts) */
	double *wte, *wse;    /* effective weights: w_i, W_s w_j */
	double *wt3;          /* per-coordinate: w_i wc_i (nt x 3) */
	int aniso;            /* wt3 is used: some marker's three weights
	                         differ */
	unsigned char *use;
	double *coef;         /* NULL, or the artifact model (nt x NDRV x 3) */
	double *xs;           /* the thigh markers moved by it (nt x 3) */
	struct bp_chain_opts o;
	int have_prev;
	struct bp_pose F;     /* the previous solution */
	double q[BP_KNEE_MAXDOF];
	struct neq ne[2];
};

/* The marker in the femur frame: R^T (y - t). */
static inline void bpi_to_femur(double out[3], const struct bp_pose *F, const double y[3])
{
	const double *R = F->R;
	double d0 = y[0] - F->o[0], d1 = y[1] - F->o[1], d2 = y[2] - F->o[2];
	out[0] = R[0] * d0 + R[3] * d1 + R[6] * d2;
	out[1] = R[1] * d0 + R[4] * d1 + R[7] * d2;
	out[2] = R[2] * d0 + R[5] * d1 + R[8] * d2;
}

/* The frame's cost at (F, q) with the knee k and (want_h) its normal
 * equations over 6 + nq + nth unknowns (nth > 0: the calibration
 * parameters too), and (dist) each marker's residual distance; the status
 * of bp_knee_eval(). */
int bpi_chain_eval(struct bp_knee *k, int nq, int nth,
                   const struct fitdata *d, const struct bp_pose *F,
                   const double *q, struct neq *ne, int want_h, double *dist);
/* F (exp([d]x), tau) and q + dq; the most the step moves a marker. */
void bpi_chain_step(struct bp_pose *F2, double *q2, const struct bp_pose *F,
                    const double *q, const double *delta, int nq);
double bpi_chain_step_bound(const double *delta, int n, const struct neq *ne);
/* Levenberg-Marquardt on one frame from (F, q); ne and tmp work space (ne
 * holds the last accepted point's normal equations). */
enum bp_est_status bpi_chain_lm(struct bp_knee *k, int nq,
                                const struct fitdata *d, struct bp_pose *F,
                                double *q, int max_iter, double xtol,
                                struct neq **ne, struct neq **tmp, int *iter);
/* Mark the usable markers of a frame (BP_EST_RANGE: a coordinate beyond
 * BP_EST_COORD_MAX, *bad and *coord say which). */
enum bp_est_status bpi_chain_mark_used(const double *y, const double *z,
                                       size_t nt, size_t ns, const double *wt,
                                       const double *ws, unsigned char *use,
                                       size_t *nut, size_t *nus, size_t *nfin,
                                       size_t *bad, double *coord);
/* The drivers of the artifact model at femur pose F and coordinates q
 * (chain.h, BP_CHAIN_NDRV). */
void bpi_chain_drivers(const struct bp_pose *F, const double *q, double *d);
/* The thigh markers x (nt x 3) moved by the model coef at drivers d
 * about ref into xs. */
void bpi_chain_move(const double *x, size_t nt, const double *coef,
                    const double *d, const double *ref, double *xs);
/* The fit data of frame (y, z) with c's markers, weights and flags. */
void bpi_chain_fitdata(const struct bp_chain *c, const double *y,
                       const double *z, struct fitdata *d);

#endif
