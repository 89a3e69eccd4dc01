/*
 * chaincal.c - the calibration of the knee's parameters over a trial
 * (chain.h: bp_chain_calibrate()): least squares over the parameters and
 * every frame's unknowns, the frames' blocks eliminated (Schur complement)
 * or refitted (nested).
 */
#include "bonepose/error.h"
#include "bonepose/estimate.h"
#include "bonepose/geom.h"
#include "bonepose/knee.h"
#include "bonepose/chain.h"
#include "bonepose/stats.h"
#include "pose.h"
#include "chain_internal.h"
#include "linalg.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void bp_chain_calib_opts_default(struct bp_chain_calib_opts *o)
{
	o->method = BP_CALIB_JOINT;
	o->max_iter = 100;
	o->xtol = 1e-6;
	o->fit_theta = 1;
	o->weighting = BP_CHAIN_W_GIVEN;
	o->max_rounds = 2;
	o->wtol = 0.02;
	o->prior = NULL;
	o->wc_out = NULL;
	o->model = BP_CHAIN_MODEL_MEAN;
	o->coef_out = NULL;
	o->x_out = NULL;
	o->cycles = NULL;
	o->ncycles = 0;
	o->max_frames = 0;
}

/* ---- calibration -------------------------------------------------------- */

/*
 * Why the joint least squares with the frames eliminated (Schur
 * complement) by default: each outer iteration costs one evaluation and
 * one small factorisation per frame, like one iteration of the per-frame
 * fit, and Gauss-Newton on the whole problem converges in a few of them
 * (6 for a hinge started 7 deg and 10 mm off).  The nested variant
 * (BP_CALIB_NESTED: every frame refitted to convergence at each trial
 * theta, from the linear prediction of the reduced system, and the outer
 * step from the same reduced normal equations at the frames' optima)
 * takes fewer outer iterations (4-5) but 3 times the per-frame
 * iterations; both reach the same solution.  Measured (chainbench, CPU
 * time, start fits included): 2.8 vs 3.3 ms for 220 frames, 13.8 vs 18.7
 * ms for 1100.  Memory: per frame, the blocks A (p x p), B and A^-1 B
 * (p x m), g and A^-1 g (p), p = 6 + ndof, m parameters.
 */

struct calib {
	struct bp_chain *c;      /* the markers, weights and work space */
	int nq, np, m;           /* per-frame unknowns np = 6 + nq, theta m */
	size_t nf;               /* frames in the calibration */
	size_t *idx;             /* their indices in the trial */
	const double *Y, *Z;
	struct bp_pose *F, *F2;  /* per-frame femur poses: current, trial */
	double *q, *q2;          /* per-frame q (nf x nq) */
	double *A, *B, *g;       /* per-frame blocks: np x np, np x m, np */
	double *X, *yv;          /* Ad^-1 B (np x m), Ad^-1 g (np) */
	double C[BP_KNEE_MAXTHETA * BP_KNEE_MAXTHETA], gth[BP_KNEE_MAXTHETA];
	struct neq glob;         /* the step bound's maxima over all frames */
	double sw;               /* the weights of all frames */
	size_t nobs;             /* markers used in all frames */
	unsigned char *use;      /* per-frame flags of the markers used
	                            (nf x (nt + ns)) */
	double *drv;             /* the artifact model's drivers (nf x NDRV),
	                            when c->coef */
	double ref[BP_CHAIN_NDRV];
	int drv_on[BP_CHAIN_NDRV];  /* the drivers that move enough */
	struct blockset *spare;  /* the blocks of the trial states, or NULL */
};

/* The sums of calib_blocks() at a set of states: the joint method
 * evaluates them at its trial states (the cost of a step and, if it is
 * accepted, the next step's blocks in one pass), kept apart from the
 * current ones until the step is decided (calib_exchange()). */
struct blockset {
	double *A, *B, *g;
	double C[BP_KNEE_MAXTHETA * BP_KNEE_MAXTHETA], gth[BP_KNEE_MAXTHETA];
	double rmax, cmax[P_MAX];
	double sw;
	size_t nobs;
};

static void swap_ptr(double **a, double **b)
{
	double *t = *a;
	*a = *b;
	*b = t;
}

static void swap_num(double *a, double *b, int n)
{
	int i;
	for (i = 0; i < n; i++) {
		double t = a[i];
		a[i] = b[i];
		b[i] = t;
	}
}

/* The current blocks of cb and those of bs exchanged. */
static void calib_exchange(struct calib *cb, struct blockset *bs)
{
	size_t t = cb->nobs;
	swap_ptr(&cb->A, &bs->A);
	swap_ptr(&cb->B, &bs->B);
	swap_ptr(&cb->g, &bs->g);
	swap_num(cb->C, bs->C, BP_KNEE_MAXTHETA * BP_KNEE_MAXTHETA);
	swap_num(cb->gth, bs->gth, BP_KNEE_MAXTHETA);
	swap_num(&cb->glob.rmax, &bs->rmax, 1);
	swap_num(cb->glob.cmax, bs->cmax, P_MAX);
	swap_num(&cb->sw, &bs->sw, 1);
	cb->nobs = bs->nobs;
	bs->nobs = t;
}

/* Frame f's data, with its markers' flags. */
static void calib_data(struct calib *cb, size_t f, struct fitdata *d)
{
	size_t k = cb->idx[f];
	if (cb->c->coef)
		bpi_chain_move(cb->c->x, cb->c->nt, cb->c->coef,
		               cb->drv + f * BP_CHAIN_NDRV, cb->ref, cb->c->xs);
	bpi_chain_fitdata(cb->c, cb->Y + 3 * cb->c->nt * k,
	                  cb->Z + 3 * cb->c->ns * k, d);
	d->use = cb->use + f * (cb->c->nt + cb->c->ns);
}

/* The trial's cost at the states (F, q) with the knee k; NaN if the knee
 * cannot be evaluated at a frame. */
static double calib_cost(struct calib *cb, struct bp_knee *k,
                         const struct bp_pose *F, const double *q)
{
	struct fitdata d;
	double cost = 0;
	size_t f;
	for (f = 0; f < cb->nf; f++) {
		calib_data(cb, f, &d);
		if (bpi_chain_eval(k, cb->nq, 0, &d, &F[f], q + f * (size_t)cb->nq,
		             &cb->c->ne[0], 0, NULL) != BP_OK)
			return NAN;
		cost += cb->c->ne[0].cost;
	}
	return cost;
}

/* Every frame's blocks at the states (F, q); the total cost. */
static int calib_blocks_at(struct calib *cb, struct bp_knee *k,
                           const struct bp_pose *F, const double *q,
                           double *cost)
{
	const int np = cb->np, m = cb->m, P = np + m;
	struct fitdata d;
	struct neq *ne = &cb->c->ne[0];
	size_t f;
	int a, b;
	*cost = 0;
	cb->sw = 0;
	cb->nobs = 0;
	memset(cb->C, 0, sizeof cb->C);
	memset(cb->gth, 0, sizeof cb->gth);
	cb->glob.rmax = 0;
	for (a = 0; a < P; a++)
		cb->glob.cmax[a] = 0;
	for (f = 0; f < cb->nf; f++) {
		double *A = cb->A + f * (size_t)(np * np),
		       *B = cb->B + f * (size_t)(np * m),
		       *g = cb->g + f * (size_t)np;
		calib_data(cb, f, &d);
		if (bpi_chain_eval(k, cb->nq, m, &d, &F[f],
		             q + f * (size_t)cb->nq, ne, 1, NULL) != BP_OK)
			return BP_EDEGEN;
		*cost += ne->cost;
		cb->sw += ne->sw;
		cb->nobs += ne->n;
		if (ne->rmax > cb->glob.rmax)
			cb->glob.rmax = ne->rmax;
		for (a = 6; a < P; a++)
			if (ne->cmax[a] > cb->glob.cmax[a])
				cb->glob.cmax[a] = ne->cmax[a];
		for (a = 0; a < np; a++) {
			for (b = 0; b < np; b++)
				A[a * np + b] = ne->H[a * P + b];
			for (b = 0; b < m; b++)
				B[a * m + b] = ne->H[a * P + np + b];
			g[a] = ne->g[a];
		}
		for (a = 0; a < m; a++) {
			for (b = 0; b < m; b++)
				cb->C[a * m + b] += ne->H[(np + a) * P + np + b];
			cb->gth[a] += ne->g[np + a];
		}
	}
	return BP_OK;
}

/* Every frame's blocks at the current states; the total cost. */
static int calib_blocks(struct calib *cb, struct bp_knee *k, double *cost)
{
	return calib_blocks_at(cb, k, cb->F, cb->q, cost);
}

/*
 * The reduced system over theta: S = C - sum B^T Ad^-1 B and rhs =
 * -g_theta + sum B^T Ad^-1 g, with Ad = A + lf diag A per frame and C
 * damped by lt diag C; X and yv keep Ad^-1 B and Ad^-1 g for the
 * back-substitution.  0, or 1 if a damped block is not positive definite.
 */
static int calib_schur(struct calib *cb, double lf, double lt, double *S,
                       double *rhs)
{
	const int np = cb->np, m = cb->m;
	double L[NP_MAX * NP_MAX], col[NP_MAX];
	size_t f;
	int a, b, r;
	for (a = 0; a < m; a++) {
		for (b = 0; b < m; b++)
			S[a * m + b] = cb->C[a * m + b] * (a == b ? 1 + lt : 1);
		rhs[a] = -cb->gth[a];
	}
	for (f = 0; f < cb->nf; f++) {
		const double *A = cb->A + f * (size_t)(np * np),
		             *B = cb->B + f * (size_t)(np * m),
		             *g = cb->g + f * (size_t)np;
		double *X = cb->X + f * (size_t)(np * m),
		       *yv = cb->yv + f * (size_t)np;
		memcpy(L, A, sizeof(double) * (size_t)(np * np));
		for (a = 0; a < np; a++)
			L[a * np + a] *= 1 + lf;
		if (bp_chol(L, np, np) != 0)
			return 1;
		for (b = 0; b < m; b++) {
			for (r = 0; r < np; r++)
				col[r] = B[r * m + b];
			bp_chol_solve(L, np, np, col);
			for (r = 0; r < np; r++)
				X[r * m + b] = col[r];
		}
		memcpy(yv, g, sizeof(double) * (size_t)np);
		bp_chol_solve(L, np, np, yv);
		for (a = 0; a < m; a++) {
			for (b = 0; b < m; b++) {
				double s = 0;
				for (r = 0; r < np; r++)
					s += B[r * m + a] * X[r * m + b];
				S[a * m + b] -= s;
			}
			for (r = 0; r < np; r++)
				rhs[a] += B[r * m + a] * yv[r];
		}
	}
	return 0;
}

/* Frame f's step: -(yv + X dth). */
static void calib_backsub(const struct calib *cb, size_t f, const double *dth,
                          double *delta)
{
	const int np = cb->np, m = cb->m;
	const double *X = cb->X + f * (size_t)(np * m),
	             *yv = cb->yv + f * (size_t)np;
	int r, b;
	for (r = 0; r < np; r++) {
		double s = yv[r];
		for (b = 0; b < m; b++)
			s += X[r * m + b] * dth[b];
		delta[r] = -s;
	}
}

/* The bound of theta's part of a step. */
static double theta_bound(const struct calib *cb, const double *dth)
{
	double b = 0;
	int l;
	for (l = 0; l < cb->m; l++)
		b += fabs(dth[l]) * cb->glob.cmax[cb->np + l];
	return b;
}

/* Does the reduced normal matrix S determine theta: every parameter
 * moves the markers, at an RMS of at least BP_CHAIN_SENS mm per
 * unit (rad or mm) that the frames' unknowns cannot take up, and no
 * combination is undetermined (bp_full_rank())? */
static int theta_determined(const struct calib *cb, const double *S)
{
	int l;
	for (l = 0; l < cb->m; l++)
		if (!(S[l * cb->m + l] >= BP_CHAIN_SENS *
		                               BP_CHAIN_SENS * cb->sw))
			return 0;
	return bp_full_rank(S, cb->m, cb->m, BP_CHAIN_RANK);
}

/* Standard errors of theta at the current states: sigma sqrt((S^-1)_ll),
 * S the undamped reduced normal matrix, sigma^2 = cost / (3 n - unknowns)
 * the residual variance per unit weight. */
static int calib_se(struct calib *cb, struct bp_knee *k, double *se)
{
	double S[BP_KNEE_MAXTHETA * BP_KNEE_MAXTHETA], rhs[BP_KNEE_MAXTHETA],
	       e[BP_KNEE_MAXTHETA], cost, dof;
	int l, i;
	if (calib_blocks(cb, k, &cost) != BP_OK ||
	    calib_schur(cb, 0, 0, S, rhs) != 0 || bp_chol(S, cb->m, cb->m) != 0)
		return BP_EDEGEN;
	dof = 3.0 * (double)cb->nobs - (double)cb->nf * cb->np - cb->m;
	for (l = 0; l < cb->m; l++) {
		for (i = 0; i < cb->m; i++)
			e[i] = i == l;
		bp_chol_solve(S, cb->m, cb->m, e);
		se[l] = dof > 0 ? sqrt(cost / dof * e[l]) : NAN;
	}
	return BP_OK;
}

static void calib_swap(struct calib *cb)
{
	struct bp_pose *t = cb->F;
	double *u = cb->q;
	cb->F = cb->F2;
	cb->F2 = t;
	cb->q = cb->q2;
	cb->q2 = u;
}

/*
 * The joint method gives up (BP_ENOCONV, and calib_fit() goes on with the
 * nested one from its best point) after this many refused steps: on a
 * stiff trial its steps, which keep the frames on the stiff joint to
 * first order only, are refused and accepted in turn, each accepted one
 * a small fraction of the way (measured on the paper study's spherical
 * calibrations: 100 iterations, 49 refused, without converging; the
 * nested method then converges in 5).  A well-conditioned calibration
 * converges with fewer refusals (most of the study's hinge fits: 0 to 2)
 * and is not changed; where the nested method takes over, the result
 * agrees to the tolerance (the study's statistics within 1e-5 mm or deg)
 * at about three quarters of the cost.  (A step is refused only after
 * its rescue, joint_rescue(), has failed to lower the cost too; what is
 * still refused then is mostly the theta step itself, after a round's
 * new weights: the spherical model's second fit in the study.)
 */
#define JOINT_REFUSALS 5

/* One method's iterations from the start fits; BP_OK, BP_ENOCONV,
 * BP_EDEGEN. */
/* The nested method's trial: every frame refitted at the trial theta of
 * k2, from the linear prediction (cb->F2, cb->q2); the cost, or NaN when
 * a frame's fit fails.  inner counts the frames' iterations. */
static double nested_refit(struct calib *cb, struct bp_knee *k2,
                           long *inner)
{
	const int nq = cb->nq;
	struct fitdata d;
	struct neq *ne = &cb->c->ne[0], *tmp = &cb->c->ne[1];
	double c2 = 0;
	size_t f;
	for (f = 0; f < cb->nf && !isnan(c2); f++) {
		int fi;
		calib_data(cb, f, &d);
		if (bpi_chain_lm(k2, nq, &d, &cb->F2[f], cb->q2 + f * (size_t)nq,
		                 cb->c->o.max_iter, cb->c->o.xtol, &ne, &tmp,
		                 &fi) != BP_EST_OK)
			c2 = NAN;
		*inner += fi;
	}
	if (!isnan(c2))
		c2 = calib_cost(cb, k2, cb->F2, cb->q2);
	return c2;
}

/*
 * The joint method's rescue of a step that raises the cost: one
 * Gauss-Newton step of every frame's own unknowns at the trial theta of
 * k2, from the linear prediction (cb->F2, cb->q2), kept where it lowers
 * that frame's cost.  A stiff trial (the shank weighted far above the
 * thigh) leaves the predicted frames off the joint to second order, and
 * that error, not theta's step, is what raised the cost: one step takes
 * most of it out (the nested method's refit, cut to one iteration).  On
 * the paper study's calibrations it turns most refusals into accepted
 * steps, the hinge's fits converge without the nested fallback, and the
 * spherical and universal ones need it less; the solution is the same
 * (the joint method's test of convergence is unchanged), to its
 * tolerance.  Returns the trial's cost after it, or NaN.
 */
static double joint_rescue(struct calib *cb, struct bp_knee *k2)
{
	const int nq = cb->nq, np = cb->np;
	struct fitdata d;
	struct neq *ne = &cb->c->ne[0], *tmp = &cb->c->ne[1];
	double delta[NP_MAX], cost = 0;
	size_t f;
	for (f = 0; f < cb->nf; f++) {
		struct bp_pose Fc;
		double qc[BP_KNEE_MAXDOF], *q2 = cb->q2 + f * (size_t)nq;
		calib_data(cb, f, &d);
		if (bpi_chain_eval(k2, nq, 0, &d, &cb->F2[f], q2, ne, 1, NULL) !=
		    BP_OK)
			return NAN;
		if (bp_solve_damped(ne->H, ne->g, np, np, 0, delta) == 0) {
			bpi_chain_step(&Fc, qc, &cb->F2[f], q2, delta, nq);
			if (bpi_chain_eval(k2, nq, 0, &d, &Fc, qc, tmp, 0, NULL) ==
			            BP_OK &&
			    tmp->cost < ne->cost) {
				cb->F2[f] = Fc;
				memcpy(q2, qc, sizeof(double) * (size_t)nq);
				cost += tmp->cost;
				continue;
			}
		}
		cost += ne->cost;
	}
	return cost;
}

/* The cost of the joint method's trial states (cb->F2, cb->q2) with the
 * knee k2, NaN if a frame cannot be evaluated.  Unless cost_only (the
 * last step, or one after a refusal, which is likely refused too), their
 * blocks in the same pass: kept as the current ones (*fused 1) if the
 * cost is at most cost, the step then accepted (they are the numbers
 * calib_blocks() would find there). */
static double joint_trial_cost(struct calib *cb, struct bp_knee *k2,
                               double cost, int cost_only, int *fused)
{
	double c2;
	*fused = 0;
	if (!cb->spare || cost_only)
		return calib_cost(cb, k2, cb->F2, cb->q2);
	calib_exchange(cb, cb->spare);
	if (calib_blocks_at(cb, k2, cb->F2, cb->q2, &c2) != BP_OK)
		c2 = NAN;
	if (isnan(c2) || c2 > cost)
		calib_exchange(cb, cb->spare);
	else
		*fused = 1;
	return c2;
}

/* A refused step: lambda 10 times larger; 1 when the method gives up
 * (the joint one after JOINT_REFUSALS refusals, either past
 * LM_LAMBDA_MAX). */
static int refuse(double *lambda, int nested, int *refused)
{
	*lambda *= 10;
	return (!nested && ++*refused >= JOINT_REFUSALS) ||
	       *lambda > LM_LAMBDA_MAX;
}

static int calib_run(struct calib *cb, struct bp_knee *k,
                     const struct bp_chain_calib_opts *o, double *cost,
                     int *iter, long *inner)
{
	const int np = cb->np, m = cb->m, nq = cb->nq;
	double S[BP_KNEE_MAXTHETA * BP_KNEE_MAXTHETA], rhs[BP_KNEE_MAXTHETA],
	       S0[BP_KNEE_MAXTHETA * BP_KNEE_MAXTHETA], rhs0[BP_KNEE_MAXTHETA],
	       dth[BP_KNEE_MAXTHETA], delta[NP_MAX], lambda = LM_LAMBDA0, tb;
	struct bp_knee k2;
	size_t f;
	int it = 0, have_blocks = 0, refused = 0, fused, refused_last = 0;
	const int nested = o->method == BP_CALIB_NESTED;
	*iter = 0;
	while (it < o->max_iter) {
		double c2, bound;
		int st;
		if (!have_blocks) {
			if (calib_blocks(cb, k, cost) != BP_OK)
				return BP_EDEGEN;
			/* The undamped reduced system: does the trial
			 * determine theta (at the start point), and the
			 * nested method's system. */
			if ((it == 0 || nested) &&
			    calib_schur(cb, 0, 0, S0, rhs0) != 0)
				return BP_EDEGEN;
			if (it == 0 && !theta_determined(cb, S0))
				return BP_EDEGEN;
			for (st = 0; st < m; st++)
				rhs0[st] = -rhs0[st];
			have_blocks = 1;
		}
		it++;
		*iter = it;
		if (nested) {
			/* The frames at their optima, theta damped.  The
			 * back-substitution below uses X and yv of the
			 * undamped frames (calib_schur(0, 0) last). */
			st = bp_solve_damped(S0, rhs0, m, m, lambda, dth);
		} else {
			if (calib_schur(cb, lambda, lambda, S, rhs) != 0) {
				if (refuse(&lambda, nested, &refused))
					return BP_ENOCONV;
				continue;
			}
			for (st = 0; st < m; st++)
				rhs[st] = -rhs[st];
			st = bp_solve_damped(S, rhs, m, m, 0, dth);
		}
		if (st < 0)
			return BP_EDEGEN;
		k2 = *k;
		if (st > 0 || bp_knee_theta_step(&k2, dth) != BP_OK) {
			if (refuse(&lambda, nested, &refused))
				return BP_ENOCONV;
			continue;
		}
		bound = 0;
		for (f = 0; f < cb->nf; f++) {
			double b;
			calib_backsub(cb, f, dth, delta);
			b = bpi_chain_step_bound(delta, np, &cb->glob);
			if (b > bound)
				bound = b;
			bpi_chain_step(&cb->F2[f], cb->q2 + f * (size_t)nq, &cb->F[f],
			           cb->q + f * (size_t)nq, delta, nq);
		}
		tb = theta_bound(cb, dth);
		fused = 0;
		if (nested) {
			bound = 0;
			c2 = nested_refit(cb, &k2, inner);
		} else {
			c2 = joint_trial_cost(cb, &k2, *cost,
			                      bound + tb <= o->xtol || refused_last,
			                      &fused);
		}
		bound += tb;
		if (!nested && bound > o->xtol && !isnan(c2) && c2 > *cost)
			c2 = joint_rescue(cb, &k2);
		if (bound <= o->xtol && !isnan(c2)) {
			*k = k2;
			calib_swap(cb);
			*cost = c2;
			return BP_OK;
		}
		if (!isnan(c2) && c2 <= *cost) {
			*k = k2;
			calib_swap(cb);
			*cost = c2;
			lambda = fmax(lambda / 10, LM_LAMBDA_MIN);
			have_blocks = fused;
			refused_last = 0;
		} else {
			refused_last = 1;
			if (refuse(&lambda, nested, &refused))
				return BP_ENOCONV;
		}
	}
	return BP_ENOCONV;
}

/* Every frame refitted from its state with the knee k (the frames only,
 * fit_theta 0); the trial's cost.  A frame that fails keeps its state. */
static int calib_refit(struct calib *cb, struct bp_knee *k, double *cost,
                       long *inner)
{
	struct neq *ne = &cb->c->ne[0], *tmp = &cb->c->ne[1];
	struct fitdata d;
	size_t f;
	for (f = 0; f < cb->nf; f++) {
		struct bp_pose F = cb->F[f];
		double q[BP_KNEE_MAXDOF];
		int it;
		memcpy(q, cb->q + f * (size_t)cb->nq,
		       sizeof(double) * (size_t)cb->nq);
		calib_data(cb, f, &d);
		if (bpi_chain_lm(k, cb->nq, &d, &F, q, cb->c->o.max_iter,
		                 cb->c->o.xtol, &ne, &tmp, &it) == BP_EST_OK) {
			cb->F[f] = F;
			memcpy(cb->q + f * (size_t)cb->nq, q,
			       sizeof(double) * (size_t)cb->nq);
		}
		*inner += it;
	}
	return calib_blocks(cb, k, cost);
}

/* One fit at the current weights: theta and the frames (the joint
 * method, the nested one after it when it does not converge), or the
 * frames alone. */
static int calib_fit(struct calib *cb, struct bp_knee *k,
                     const struct bp_chain_calib_opts *o,
                     struct bp_chain_calib_info *info)
{
	int st, it = 0;
	if (!o->fit_theta)
		return calib_refit(cb, k, &info->cost, &info->inner);
	st = calib_run(cb, k, o, &info->cost, &it, &info->inner);
	info->iter += it;
	if (st == BP_ENOCONV && o->method == BP_CALIB_JOINT) {
		/* A stiff trial (a shank weighted far above the thigh, which
		 * ties the femur to the tibia through the joint): the joint
		 * step leaves the frames off that constraint to second order
		 * and is refused again and again.  The nested method refits
		 * the frames at every trial theta: it goes on from the best
		 * point found. */
		struct bp_chain_calib_opts o2 = *o;
		o2.method = BP_CALIB_NESTED;
		info->fallback = 1;
		it = 0;
		st = calib_run(cb, k, &o2, &info->cost, &it, &info->inner);
		info->iter += it;
	}
	return st;
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

/* The median of the n values v (no NaN), sorted in place. */
static double median_of(double *v, size_t n)
{
	bp_sort_numbers(v, n);
	return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* ---- the standard errors from the variation between cycles --------- */

/*
 * The blocks of the trial (chain.h, bp_chain_calibrate()): the caller's
 * cycles, or cycles found in the knee's first coordinate (the hinge's
 * angle, the flexion of the others): one starts where the coordinate
 * rises through its mid-range, (p5 + p95) / 2, from below the band of
 * +-10 % of that range about it to above it.  The frames before the
 * first cycle's start join the first cycle, those after the last full
 * cycle the last.  At least 3 cycles make the blocks (consecutive cycles
 * merged into at most BLOCKS_MAX); with fewer, SEGMENTS runs of frames of
 * equal length, at least 5 frames each.  Fills start[] (calibration
 * frame indices, BLOCKS_MAX + 1 entries) and returns their number.
 */
#define BLOCKS_MAX 20
#define SEGMENTS 10

static size_t calib_cycles(const struct calib *cb,
                           const struct bp_chain_calib_opts *o,
                           size_t *start, enum bp_chain_blocks *kind)
{
	size_t *b = malloc((cb->nf + 1) * sizeof *b), nb = 0, f, k, n = 0;
	*kind = BP_CHAIN_BLOCKS_NONE;
	if (!b)
		return 0;
	if (o->cycles) {
		/* The first calibration frame of each given cycle. */
		for (k = 0, f = 0; k < o->ncycles; k++) {
			while (f < cb->nf && cb->idx[f] < o->cycles[k])
				f++;
			if (f < cb->nf && (nb == 0 || b[nb - 1] != f))
				b[nb++] = f;
		}
		/* Every given cycle is whole: the last runs to the end. */
		if (nb > 0)
			b[0] = 0;
		n = nb;
	} else if (cb->nq > 0 && cb->nf >= 2) {
		double *v = malloc(cb->nf * sizeof *v), lo, hi, mid, band;
		int above = -1;
		if (!v) {
			free(b);
			return 0;
		}
		for (f = 0; f < cb->nf; f++)
			v[f] = cb->q[f * (size_t)cb->nq];
		qsort(v, cb->nf, sizeof *v, cmp_double);
		lo = v[(size_t)(0.05 * (double)(cb->nf - 1))];
		hi = v[(size_t)(0.95 * (double)(cb->nf - 1))];
		free(v);
		mid = 0.5 * (lo + hi);
		band = 0.1 * (hi - lo);
		for (f = 0; f < cb->nf && hi - lo > 1e-6; f++) {
			double x = cb->q[f * (size_t)cb->nq];
			if (x < mid - band) {
				above = 0;
			} else if (x > mid + band) {
				if (above == 0)
					b[nb++] = f;
				above = 1;
			}
		}
		/* nb rises: nb - 1 full cycles, the ends joined to them. */
		if (nb >= 2) {
			n = nb - 1;
			b[0] = 0;
			/* b[1 .. n-1] start the others; b[nb - 1], the
			 * last rise, joins the tail to the last cycle. */
		}
	}
	if (n >= 3) {
		*kind = BP_CHAIN_BLOCKS_CYCLES;
		for (k = 0; k < BLOCKS_MAX && k < n; k++)
			start[k] = b[k * n / (n < BLOCKS_MAX ? n : BLOCKS_MAX)];
		n = n < BLOCKS_MAX ? n : BLOCKS_MAX;
	} else if (cb->nf >= 3 * 5) {
		*kind = BP_CHAIN_BLOCKS_SEGMENTS;
		n = cb->nf / 5 < SEGMENTS ? cb->nf / 5 : SEGMENTS;
		for (k = 0; k < n; k++)
			start[k] = k * cb->nf / n;
	} else {
		n = 0;
	}
	free(b);
	return n;
}

/*
 * The delete-a-block jackknife of theta at the converged states, each
 * block's deletion taken to first order (one Newton step of the reduced
 * problem, which is what the fit would do from the full trial's
 * solution): with S_f and r_f frame f's share of the reduced normal
 * matrix and gradient (its own unknowns eliminated), S and R their sums,
 * S_b and r_b those of block b,
 *   theta_(-b) - theta = -(S - S_b)^-1 (R - r_b),
 * and var = (B - 1) / B sum_b (d_b - mean d)(d_b - mean d)^T.  se gets the
 * square roots of its diagonal.
 */
static int calib_jackknife(struct calib *cb, struct bp_knee *k,
                           const size_t *start, size_t nb, double *se)
{
	const int np = cb->np, m = cb->m, P = np + m;
	const int mm = BP_KNEE_MAXTHETA;
	double (*Sb)[BP_KNEE_MAXTHETA * BP_KNEE_MAXTHETA] =
	        calloc(nb, sizeof *Sb);
	double (*rb)[BP_KNEE_MAXTHETA] = calloc(nb, sizeof *rb);
	double (*db)[BP_KNEE_MAXTHETA] = calloc(nb, sizeof *db);
	double S[BP_KNEE_MAXTHETA * BP_KNEE_MAXTHETA] = {0},
	       R[BP_KNEE_MAXTHETA] = {0}, mean[BP_KNEE_MAXTHETA] = {0},
	       L[NP_MAX * NP_MAX], X[NP_MAX * BP_KNEE_MAXTHETA], yv[NP_MAX],
	       col[NP_MAX];
	struct neq *ne = &cb->c->ne[0];
	struct fitdata d;
	size_t f, b = 0;
	int a, c, r, st = BP_OK;
	(void)mm;
	if (!Sb || !rb || !db) {
		st = BP_ENOMEM;
		goto out;
	}
	for (f = 0; f < cb->nf; f++) {
		while (b + 1 < nb && f >= start[b + 1])
			b++;
		calib_data(cb, f, &d);
		if (bpi_chain_eval(k, cb->nq, m, &d, &cb->F[f],
		                   cb->q + f * (size_t)cb->nq, ne, 1, NULL) != BP_OK) {
			st = BP_EDEGEN;
			goto out;
		}
		for (a = 0; a < np; a++)
			for (c = 0; c < np; c++)
				L[a * np + c] = ne->H[a * P + c];
		if (bp_chol(L, np, np) != 0) {
			st = BP_EDEGEN;
			goto out;
		}
		for (c = 0; c < m; c++) {
			for (r = 0; r < np; r++)
				col[r] = ne->H[r * P + np + c];
			bp_chol_solve(L, np, np, col);
			for (r = 0; r < np; r++)
				X[r * m + c] = col[r];
		}
		memcpy(yv, ne->g, sizeof(double) * (size_t)np);
		bp_chol_solve(L, np, np, yv);
		for (a = 0; a < m; a++) {
			double ra = ne->g[np + a];
			for (r = 0; r < np; r++)
				ra -= ne->H[r * P + np + a] * yv[r];
			rb[b][a] += ra;
			R[a] += ra;
			for (c = 0; c < m; c++) {
				double s = ne->H[(np + a) * P + np + c];
				for (r = 0; r < np; r++)
					s -= ne->H[r * P + np + a] * X[r * m + c];
				Sb[b][a * m + c] += s;
				S[a * m + c] += s;
			}
		}
	}
	for (b = 0; b < nb; b++) {
		double Sm[BP_KNEE_MAXTHETA * BP_KNEE_MAXTHETA];
		for (a = 0; a < m * m; a++)
			Sm[a] = S[a] - Sb[b][a];
		if (bp_chol(Sm, m, m) != 0) {
			st = BP_EDEGEN;
			goto out;
		}
		for (a = 0; a < m; a++)
			db[b][a] = -(R[a] - rb[b][a]);
		bp_chol_solve(Sm, m, m, db[b]);
		for (a = 0; a < m; a++)
			mean[a] += db[b][a] / (double)nb;
	}
	for (a = 0; a < m; a++) {
		double v = 0;
		for (b = 0; b < nb; b++)
			v += (db[b][a] - mean[a]) * (db[b][a] - mean[a]);
		se[a] = sqrt(v * (double)(nb - 1) / (double)nb);
	}
out:
	free(Sb);
	free(rb);
	free(db);
	return st;
}

/* ---- the calibration ------------------------------------------------- */

/* ---- the weights and the means from the trial ----------------------- */

/*
 * The trial's weighting (BP_CHAIN_W_TRIAL).  A thigh marker's error along
 * each axis of the femur frame is the artifact's displacement from its
 * static position plus noise.  The displacement has a mean over the trial
 * (Table 2's are up to 7.7 mm) and a variation about it; the model puts
 * the marker at its static position, so that the mean is error too.  A
 * round (iteratively reweighted least squares) estimates both from the
 * fit's residuals e = x - R^T (y - t) at every frame:
 *
 * The mean: each marker's mean residual becomes part of its position in
 * the thigh cluster (its local coordinates x move by it), less the part
 * the joint's own coordinates take up at every frame (a rotation about
 * the hinge's line, about the centre of the spherical and universal
 * joints; all of the rigid part for the free model, whose femur pose is
 * free): those directions of the cluster's mean offset are not
 * determined by the trial.  The rest of the rigid part is: the static's
 * relative pose ties the joint's coordinates to the static's posture.
 *
 * The variance about it: e^2 / (1 - h), h the fit's leverage of the
 * coordinate (the share of its own error that the coordinate's weight
 * lets the fit take up; e^2 / (1 - h) has the error's variance as its
 * expectation whatever the weight), averaged over the frames robustly:
 * each value capped at nine times the median's normal-consistent scale
 * (median / 0.4549, three SDs of a Gaussian error; artifacts are smooth
 * waveforms, which the cap leaves whole, and a gross error, a swapped or
 * mislabelled marker, is capped).  A variance is at least 1/100 of the
 * median over the coordinates.  The weights are the inverses (times the
 * caller's), and the trial is fitted again with them and the new means.
 *
 * The rounds stop when no variance changes by more than wtol, or after
 * max_rounds (2 by default): the fixed point of the iteration is not the
 * truth.  The joint's parameters take up the part of the artifact that
 * moves the cluster rigidly with the knee (the hinge's axis tilts and
 * shifts with it), and a coordinate whose artifact goes there looks more
 * precise than it is; weighted up, it pulls the axis further its way.
 * Over held-out artifact realisations the second round gave the best
 * estimates, and ten rounds lost a third of the gain in translation
 * (tools/chain-heldout, chainest(1)).
 *
 * The shank cluster: its rigidity over the trial, from its own rigid
 * fits (bp_pose_svd()) at every frame: the residual sum of squares over
 * 3 n - 6 degrees of freedom, n its markers, the same robust mean over
 * the frames.  A rigid, noise-free shank fits to rounding, so its
 * variance is floored at 1e-4 times the smallest thigh coordinate's (its
 * weight at most 10^4 times the most trusted thigh coordinate's: a noise
 * of 0.01 mm against 1 mm).  A shank with fewer than 3 markers, whose
 * rigidity no fit shows, gets the thigh coordinates' median variance.
 * The shank's own rigid artifact, if any, is invisible to its fits.
 */

#define W_MED_GAUSS 0.45493642311957  /* median of chi^2(1) */
#define W_MED_GAUSS6 0.89135          /* median of chi^2(6) / 6 */
#define W_CAP 9.0                      /* the cap, in squared scales */
#define W_FLOOR 0.01                   /* of the median variance */
#define W_SHANK_FLOOR 1e-4             /* of the smallest thigh one */
#define W_HMAX 0.95                    /* the largest leverage used */

/* The robust mean of the n values v (reordered): the mean of the values
 * capped at W_CAP times the median's normal-consistent scale (med_gauss:
 * the median of the values' distribution for a unit variance). */
static double robust_mean(double *v, size_t n, double med_gauss)
{
	double cap, sum = 0;
	size_t i;
	if (n == 0)
		return NAN;
	cap = W_CAP * median_of(v, n) / med_gauss;
	for (i = 0; i < n; i++)
		sum += v[i] < cap ? v[i] : cap;
	return sum / (double)n;
}

/* The shank cluster's error variance per coordinate and unit weight from
 * its own rigid fits; NaN without a frame of 3 markers. */
static double shank_rigidity(const struct calib *cb, double *tmp)
{
	const struct bp_chain *c = cb->c;
	double *w = malloc((c->ns + 1) * sizeof *w);
	size_t f, n = 0, j;
	if (!w)
		return NAN;
	for (f = 0; f < cb->nf; f++) {
		const unsigned char *use = cb->use + f * (c->nt + c->ns) + c->nt;
		struct bp_pose T;
		struct bp_svd_info si;
		size_t nu = 0;
		double sw = 0;
		for (j = 0; j < c->ns; j++) {
			w[j] = use[j] ? c->ws[j] : 0;
			nu += use[j];
			sw += w[j];
		}
		if (nu >= 3 && bp_pose_svd(&T, c->s, cb->Z + 3 * c->ns * cb->idx[f],
		                           w, c->ns, &si) == BP_OK)
			tmp[n++] = si.rms * si.rms * sw / (3.0 * (double)nu - 6);
	}
	free(w);
	return n ? robust_mean(tmp, n, W_MED_GAUSS6) : NAN;
}

/*
 * A table's variances (prior, nt x 3, NaN: none) combined with the
 * trial's (v, nt x 3, replaced), in logarithms: the trial's log variance
 * L is shrunk towards the table's P, scaled to the trial by their median
 * difference c (a table right but for its scale is still right), by the
 * empirical Bayes factor s2 / (s2 + tau2): s2 the trial's sampling
 * variance of L (the delete-a-block jackknife over the trial's cycles or
 * runs of frames, pooled over the coordinates), tau2 the table's spread
 * about the trial beyond that, mean (L - P - c)^2 - s2 (at least 0).  A
 * table that agrees with the trial within its sampling error prevails;
 * one that does not (rows of other markers, axes swapped) gives way to
 * the trial, the more so the longer the trial.  res holds the squared
 * residuals (nf x nt x 3), tmp nf values of work space.
 */
static void combine_prior(const struct calib *cb,
                          const struct bp_chain_calib_opts *o,
                          const double *res, double *v, const double *prior,
                          double *tmp, double *shrink_out)
{
	const size_t n3 = 3 * cb->c->nt;
	size_t start[BLOCKS_MAX + 1], nb, i, f, b, m, nd = 0, ns2 = 0;
	enum bp_chain_blocks kind;
	double s2 = 0, d2 = 0, c, tau2, shrink, bs[BLOCKS_MAX], bn[BLOCKS_MAX];
	nb = calib_cycles(cb, o, start, &kind);
	for (i = m = 0; i < n3; i++)
		if (prior[i] > 0 && !isnan(v[i]))
			tmp[m++] = log(v[i] / prior[i]);
	if (m == 0)
		return;
	c = median_of(tmp, m);
	for (i = 0; i < n3; i++) {
		double cap, tot = 0, cnt = 0, mean = 0, var = 0, d, l[BLOCKS_MAX];
		if (!(prior[i] > 0) || isnan(v[i]))
			continue;
		d = log(v[i] / prior[i]) - c;
		d2 += d * d;
		nd++;
		for (f = m = 0; f < cb->nf; f++)
			if (!isnan(res[f * n3 + i]))
				tmp[m++] = res[f * n3 + i];
		if (nb < 3 || m < 3)
			continue;
		cap = W_CAP * median_of(tmp, m) / W_MED_GAUSS;
		for (b = 0; b < nb; b++)
			bs[b] = bn[b] = 0;
		for (f = 0, b = 0; f < cb->nf; f++) {
			double r = res[f * n3 + i];
			while (b + 1 < nb && f >= start[b + 1])
				b++;
			if (isnan(r))
				continue;
			r = r < cap ? r : cap;
			bs[b] += r;
			bn[b] += 1;
			tot += r;
			cnt += 1;
		}
		for (b = 0; b < nb; b++) {
			l[b] = cnt > bn[b] && tot > bs[b]
			               ? log((tot - bs[b]) / (cnt - bn[b]))
			               : NAN;
			mean += l[b] / (double)nb;
		}
		for (b = 0; b < nb; b++)
			var += (l[b] - mean) * (l[b] - mean);
		var *= (double)(nb - 1) / (double)nb;
		if (isfinite(var)) {
			s2 += var;
			ns2++;
		}
	}
	if (nd == 0)
		return;
	s2 = ns2 ? s2 / (double)ns2 : 0;
	tau2 = fmax(0, d2 / (double)nd - s2);
	shrink = s2 + tau2 > 0 ? s2 / (s2 + tau2) : 1;
	*shrink_out = shrink;
	for (i = 0; i < n3; i++)
		if (prior[i] > 0 && !isnan(v[i]))
			v[i] = exp(log(v[i]) - shrink * (log(v[i] / prior[i]) - c));
}

/*
 * The generators of the cluster offsets that the joint's coordinates take
 * up (above), as fields over the thigh markers: G (up to 6 fields of nt x
 * 3 values).  Returns how many.
 */
static int free_offsets(const struct calib *cb, const struct bp_knee *k,
                        double *G)
{
	const struct bp_chain *c = cb->c;
	const size_t nt = c->nt;
	double axes[6][3], pt[3] = {0, 0, 0};
	int na = 0, nv = 0, a, j;
	size_t i;
	switch (k->par.model) {
	case BP_KNEE_HINGE:
		bp_vec_copy(axes[na++], k->par.u);
		bp_vec_copy(pt, k->par.c);
		break;
	case BP_KNEE_SPHERICAL:
	case BP_KNEE_UNIVERSAL:
		for (a = 0; a < 3; a++) {
			bp_vec_set(axes[na], 0, 0, 0);
			axes[na++][a] = 1;
		}
		bp_vec_copy(pt, k->par.c);
		break;
	case BP_KNEE_FREE:
		for (a = 0; a < 3; a++) {
			bp_vec_set(axes[na], 0, 0, 0);
			axes[na++][a] = 1;
		}
		nv = 3;
		break;
	default:
		break;
	}
	for (a = 0; a < na; a++)
		for (i = 0; i < nt; i++) {
			double d[3];
			bp_vec_sub(d, c->x + 3 * i, pt);
			bp_vec_cross(G + (size_t)a * 3 * nt + 3 * i, axes[a], d);
		}
	for (a = 0; a < nv; a++)
		for (i = 0; i < nt; i++)
			for (j = 0; j < 3; j++)
				G[(size_t)(na + a) * 3 * nt + 3 * i + j] = j == a;
	return na + nv;
}

/* Remove from the field dx (nt x 3) its least-squares part in the span
 * of the ng fields G (each nt x 3). */
static void project_out(double *dx, const double *G, int ng, size_t nt)
{
	double H[36], g[6];
	size_t i;
	int a, b;
	if (ng == 0)
		return;
	for (a = 0; a < ng; a++) {
		const double *ga = G + (size_t)a * 3 * nt;
		g[a] = 0;
		for (i = 0; i < 3 * nt; i++)
			g[a] += ga[i] * dx[i];
		for (b = 0; b < ng; b++) {
			const double *gb = G + (size_t)b * 3 * nt;
			H[a * ng + b] = 0;
			for (i = 0; i < 3 * nt; i++)
				H[a * ng + b] += ga[i] * gb[i];
		}
	}
	if (bp_chol(H, ng, ng) != 0)
		return;
	bp_chol_solve(H, ng, ng, g);
	for (a = 0; a < ng; a++)
		for (i = 0; i < 3 * nt; i++)
			dx[i] -= g[a] * G[(size_t)a * 3 * nt + i];
}

/* The six rigid fields (rotations about the origin, translations). */
static void rigid_fields(const double *x, size_t nt, double *G)
{
	size_t i;
	int a, j;
	for (a = 0; a < 3; a++)
		for (i = 0; i < nt; i++) {
			double e[3] = {0, 0, 0};
			e[a] = 1;
			bp_vec_cross(G + (size_t)a * 3 * nt + 3 * i, e, x + 3 * i);
			for (j = 0; j < 3; j++)
				G[(size_t)(3 + a) * 3 * nt + 3 * i + j] = j == a;
		}
}

/*
 * The artifact model (above): every thigh marker's residuals yt - x over
 * the frames regressed on 1 (MEAN) and on the drivers about their means
 * (ANGLES); the constant moves its local coordinates, the slopes are the
 * model's coefficients.  Each field of the increments (nt x 3) loses its
 * least-squares part in the span of what the joint's coordinates and
 * parameters take up: the constant and the hip's slopes as in
 * free_offsets(), the knee's slopes all of their rigid part (a rigid
 * displacement that follows the knee's angle is, to first order, the
 * hinge's axis tilted and moved, or the centre moved).  dx (nt x 3 x 3)
 * is work space.
 */
static void calib_means(struct calib *cb, const struct bp_knee *k,
                        enum bp_chain_model model, double *dx)
{
	struct bp_chain *c = cb->c;
	const size_t nt = c->nt, nm = nt + c->ns;
	int np = 1, col_of[1 + BP_CHAIN_NDRV];
	double Gs[6 * 3 * 64], *G = Gs;
	struct fitdata d;
	size_t f, i, j;
	int a, b, ng;
	if (nt > 64 && !(G = malloc(6 * 3 * nt * sizeof *G)))
		return;
	col_of[0] = 0;
	for (a = 0; model == BP_CHAIN_MODEL_ANGLES && a < BP_CHAIN_NDRV; a++)
		if (cb->drv_on[a])
			col_of[np++] = 1 + a;
	memset(dx, 0, 3 * nt * (1 + BP_CHAIN_NDRV) * sizeof *dx);
	for (i = 0; i < nt; i++) {
		double A[9] = {0}, r[3][3] = {{0}}, u[3] = {1, 0, 0};
		for (f = 0; f < cb->nf; f++) {
			double yt[3];
			if (!cb->use[f * nm + i])
				continue;
			calib_data(cb, f, &d);
			bpi_to_femur(yt, &cb->F[f], d.y + 3 * i);
			u[0] = 1;
			for (a = 1; a < np; a++)
				u[a] = cb->drv[f * BP_CHAIN_NDRV + (size_t)col_of[a] - 1] -
				       cb->ref[col_of[a] - 1];
			for (a = 0; a < np; a++) {
				for (b = 0; b < np; b++)
					A[a * np + b] += u[a] * u[b];
				for (j = 0; j < 3; j++)
					r[a][j] += u[a] * (yt[j] - d.x[3 * i + j]);
			}
		}
		if (bp_chol(A, np, np) != 0)
			continue;
		for (j = 0; j < 3; j++) {
			double col[3];
			for (a = 0; a < np; a++)
				col[a] = r[a][j];
			bp_chol_solve(A, np, np, col);
			for (a = 0; a < np; a++)
				dx[(size_t)col_of[a] * 3 * nt + 3 * i + j] = col[a];
		}
	}
	ng = free_offsets(cb, k, G);
	project_out(dx, G, ng, nt);
	for (i = 0; i < 3 * nt; i++)
		c->x[i] += dx[i];
	for (a = 1; c->coef && a < 1 + BP_CHAIN_NDRV; a++) {
		double *fld = dx + (size_t)a * 3 * nt;
		if (a == 1) {
			rigid_fields(c->x, nt, G);
			project_out(fld, G, 6, nt);
		} else {
			ng = free_offsets(cb, k, G);
			project_out(fld, G, ng, nt);
		}
		for (i = 0; i < nt; i++)
			for (j = 0; j < 3; j++)
				c->coef[(i * BP_CHAIN_NDRV + (size_t)a - 1) * 3 + j] +=
				        fld[3 * i + j];
	}
	if (G != Gs)
		free(G);
}

/* C = A B, n x n. */
static void matmul(int n, const double *A, const double *B, double *C)
{
	int a, b, e;
	for (a = 0; a < n; a++)
		for (b = 0; b < n; b++) {
			double t = 0;
			for (e = 0; e < n; e++)
				t += A[a * n + e] * B[e * n + b];
			C[a * n + b] = t;
		}
}

/*
 * One round's variances var (nt x 3, updated; vnew work space) from the
 * residuals at the current states with the knee k, and from them (and
 * the prior) the weights of cb->c (wu3: the caller's thigh weights, nt x
 * 3) and the shank's (shank_var0 its rigidity).  res (nf x nt x 3) and
 * tmp (nf + 3 nt) are work space.  *change: the largest |log| ratio of a
 * new variance to the old.
 */
/* The used thigh coordinates' Jacobian rows [-[yt]x, I, 0] of a frame
 * (rows of J, stride NP_MAX; their weights w, their squared residuals r)
 * and H less their share (Sm, np x np): the shank's. */
static void thigh_rows(const struct fitdata *d, const struct bp_pose *F,
                       size_t nt, int np, double *J, double *w, double *r,
                       double *Sm)
{
	size_t i, j;
	int a, b;
	for (i = 0; i < nt; i++) {
		double yt[3];
		if (!d->use[i])
			continue;
		bpi_to_femur(yt, F, d->y + 3 * i);
		for (j = 0; j < 3; j++) {
			double *row = J + (3 * i + j) * NP_MAX,
			       e = d->x[3 * i + j] - yt[j];
			for (a = 0; a < np; a++)
				row[a] = 0;
			row[0] = j == 0 ? 0 : j == 1 ? -yt[2] : yt[1];
			row[1] = j == 0 ? yt[2] : j == 1 ? 0 : -yt[0];
			row[2] = j == 0 ? -yt[1] : j == 1 ? yt[0] : 0;
			row[3 + j] = 1;
			w[3 * i + j] = d->wt3 ? d->wt3[3 * i + j] : d->wt[i];
			r[3 * i + j] = e * e;
			for (a = 0; a < 6; a++)
				for (b = 0; b < 6; b++)
					Sm[a * np + b] -= w[3 * i + j] * row[a] * row[b];
		}
	}
}

/* A frame's share of the reweighting's sums: the shank's error carried
 * into each thigh residual, J M Hs M J^T (Sm = M Hs M; the shank's
 * weights the inverse of its variance), into sbar and cnt; and E e_c^2 =
 * sum_k (delta_ck - P_ck)^2 var_k + the shank's, P = J M J^T W the fit's
 * hat matrix, into G (n3 x n3).  V: work space, n3 rows of NP_MAX. */
static void hat_terms(size_t n3, int np, const double *J, const double *M,
                      const double *Sm, const double *w, const double *r,
                      double *V, double *sbar, double *cnt, double *G)
{
	size_t ci, ck;
	int a, b;
	for (ci = 0; ci < n3; ci++) {
		const double *row = J + ci * NP_MAX;
		double *v = V + ci * NP_MAX, sc = 0;
		if (isnan(r[ci]))
			continue;
		for (a = 0; a < np; a++) {
			double t = 0, u = 0;
			for (b = 0; b < np; b++) {
				t += row[b] * M[b * np + a];
				u += row[b] * Sm[b * np + a];
			}
			v[a] = t;
			sc += u * row[a];
		}
		sbar[ci] += sc;
		cnt[ci] += 1;
	}
	for (ci = 0; ci < n3; ci++) {
		const double *v = V + ci * NP_MAX;
		if (isnan(r[ci]))
			continue;
		/* J M J^T is symmetric: each pair once. */
		for (ck = ci; ck < n3; ck++) {
			const double *row = J + ck * NP_MAX;
			double h = v[0] * row[0] + v[1] * row[1] + v[2] * row[2] +
			           v[3] * row[3] + v[4] * row[4] + v[5] * row[5],
			       p, q;
			if (isnan(r[ck]))
				continue;
			p = (ci == ck) - w[ck] * h;
			q = (ci == ck) - w[ci] * h;
			G[ci * n3 + ck] += p * p;
			if (ck != ci)
				G[ck * n3 + ci] += q * q;
		}
	}
}

/* G x = vnew by Gauss-Seidel from x = var (into x; each x_i at least
 * 1e-12 var_i), over the coordinates with a value and a positive
 * diagonal, to 1e-9 relative or 100 rounds. */
static void gauss_seidel(double *x, const double *G, const double *vnew,
                         const double *var, size_t n3)
{
	size_t i, j;
	int it;
	for (i = 0; i < n3; i++)
		x[i] = var[i];
	for (it = 0; it < 100; it++) {
		double dmax = 0;
		for (i = 0; i < n3; i++) {
			double rhs;
			if (isnan(vnew[i]) || !(G[i * n3 + i] > 0))
				continue;
			rhs = vnew[i];
			for (j = 0; j < n3; j++)
				if (j != i && !isnan(vnew[j]))
					rhs -= G[i * n3 + j] * x[j];
			rhs /= G[i * n3 + i];
			if (!(rhs > 1e-12 * var[i]))
				rhs = 1e-12 * var[i];
			if (fabs(rhs - x[i]) > dmax * x[i])
				dmax = fabs(rhs - x[i]) / x[i];
			x[i] = rhs;
		}
		if (dmax < 1e-9)
			break;
	}
}

/* The chain's weights from the variances: each thigh coordinate's its
 * unit weight wu3 over its variance var (anisotropic), each shank
 * marker's its weight over the shank's variance. */
static void set_weights(struct bp_chain *c, const double *wu3,
                        const double *var, double shank_var)
{
	size_t i, j;
	for (i = 0; i < c->nt; i++) {
		double m = 0;
		for (j = 0; j < 3; j++) {
			c->wt3[3 * i + j] = wu3[3 * i + j] / var[3 * i + j];
			m += c->wt3[3 * i + j] / 3;
		}
		c->wte[i] = m;
	}
	c->aniso = 1;
	for (j = 0; j < c->ns; j++)
		c->wse[j] = c->ws[j] / shank_var;
}

static int calib_reweight(struct calib *cb, struct bp_knee *k,
                          const struct bp_chain_calib_opts *o,
                          const double *wu3, double shank_var0, double *var,
                          double *vnew, double *res, double *tmp,
                          struct bp_chain_calib_info *info, double *change)
{
	struct bp_chain *c = cb->c;
	const size_t nt = c->nt, n3 = 3 * nt;
	const int np = cb->np;
	struct neq *ne = &c->ne[0];
	struct fitdata d;
	double L[NP_MAX * NP_MAX], M[NP_MAX * NP_MAX], Sm[NP_MAX * NP_MAX],
	       T[NP_MAX * NP_MAX], col[NP_MAX], vmin = INFINITY, vmed;
	double *G = calloc(n3 * n3 + 3 * n3 + 1, sizeof *G), *sbar = G + n3 * n3,
	       *cnt = sbar + n3, *J = cnt + n3, *V, *w;
	size_t f, i, j, n;
	int a, b;
	if (!G)
		return BP_ENOMEM;
	V = malloc((2 * n3 * NP_MAX + n3 + 1) * sizeof *V);
	if (!V) {
		free(G);
		return BP_ENOMEM;
	}
	J = V + n3 * NP_MAX;
	w = J + n3 * NP_MAX;
	for (f = 0; f < cb->nf; f++) {
		const struct bp_pose *F = &cb->F[f];
		double *r = res + f * n3;
		calib_data(cb, f, &d);
		for (i = 0; i < n3; i++)
			r[i] = NAN;
		if (bpi_chain_eval(k, cb->nq, 0, &d, F, cb->q + f * (size_t)cb->nq,
		                   ne, 1, NULL) != BP_OK) {
			free(G);
			free(V);
			return BP_EDEGEN;
		}
		memcpy(L, ne->H, sizeof(double) * (size_t)(np * np));
		if (bp_chol(L, np, np) != 0)
			continue;
		for (b = 0; b < np; b++) {
			for (a = 0; a < np; a++)
				col[a] = a == b;
			bp_chol_solve(L, np, np, col);
			for (a = 0; a < np; a++)
				M[a * np + b] = col[a];
		}
		/* The used thigh coordinates' Jacobian rows [-[yt]x, I, 0]
		 * (J, w their weights), and H less their share: the shank's. */
		memcpy(Sm, ne->H, sizeof(double) * (size_t)(np * np));
		thigh_rows(&d, F, nt, np, J, w, r, Sm);
		/* The shank's error carried into a thigh residual: J M Hs M
		 * J^T (the shank's weights the inverse of its variance). */
		matmul(np, Sm, M, T);
		matmul(np, M, T, Sm);
		hat_terms(n3, np, J, M, Sm, w, r, V, sbar, cnt, G);
	}
	/* The variances: the robust mean squares less what the shank and
	 * the other coordinates carry into them through the fit, solved by
	 * Gauss-Seidel (the system is dominated by its diagonal, (1 -
	 * h)^2), from the last round's. */
	for (i = 0; i < n3; i++) {
		size_t m = 0;
		for (f = 0; f < cb->nf; f++)
			if (!isnan(res[f * n3 + i]))
				tmp[m++] = res[f * n3 + i];
		vnew[i] = m >= 3 ? robust_mean(tmp, m, W_MED_GAUSS) - sbar[i] / cnt[i]
		                 : NAN;
		for (j = 0; j < n3 && cnt[i] > 0; j++)
			G[i * n3 + j] /= cnt[i];
	}
	gauss_seidel(tmp, G, vnew, var, n3);
	for (i = 0; i < n3; i++)
		vnew[i] = isnan(vnew[i]) || !(G[i * n3 + i] > 0) ? NAN : tmp[i];
	free(G);
	free(V);
	if (o->prior)
		combine_prior(cb, o, res, vnew, o->prior, tmp, &info->shrink);
	for (i = n = 0; i < 3 * nt; i++)
		if (!isnan(vnew[i]))
			tmp[n++] = vnew[i];
	if (n == 0)
		return BP_EDEGEN;
	vmed = median_of(tmp, n);
	*change = 0;
	for (i = 0; i < 3 * nt; i++) {
		double v = isnan(vnew[i]) ? var[i] : vnew[i];
		if (v < W_FLOOR * vmed)
			v = W_FLOOR * vmed;
		if (fabs(log(v / var[i])) > *change)
			*change = fabs(log(v / var[i]));
		var[i] = v;
		if (v < vmin)
			vmin = v;
	}
	info->shank_var = isnan(shank_var0)
	                          ? vmed
	                          : fmax(shank_var0, W_SHANK_FLOOR * vmin);
	set_weights(c, wu3, var, info->shank_var);
	return BP_OK;
}

/* The artifact model's drivers at every frame's state; first: their
 * means become the reference, and a driver is used only if it moves by
 * STA_MIN_RANGE between its 5th and 95th percentiles over the trial and
 * the thigh has 4 markers (a rigid displacement takes 6 of 3 n
 * coordinates: with 3 markers the model would be little more than the
 * joint's own freedom). */
#define STA_MIN_RANGE (10 * 3.14159265358979323846 / 180)
static void calib_drivers(struct calib *cb, int first)
{
	size_t f;
	int a;
	for (f = 0; f < cb->nf; f++)
		bpi_chain_drivers(&cb->F[f], cb->q + f * (size_t)cb->nq,
		                  cb->drv + f * BP_CHAIN_NDRV);
	if (!first)
		return;
	for (a = 0; a < BP_CHAIN_NDRV; a++) {
		double m = 0, *v = cb->drv + cb->nf * BP_CHAIN_NDRV, lo, hi;
		for (f = 0; f < cb->nf; f++) {
			v[f] = cb->drv[f * BP_CHAIN_NDRV + (size_t)a];
			m += v[f];
		}
		cb->ref[a] = m / (double)cb->nf;
		qsort(v, cb->nf, sizeof *v, cmp_double);
		lo = v[(size_t)(0.05 * (double)(cb->nf - 1))];
		hi = v[(size_t)(0.95 * (double)(cb->nf - 1))];
		cb->drv_on[a] = hi - lo >= STA_MIN_RANGE && cb->c->nt >= 4;
	}
}

/* The work space of the trial's weighting. */
struct wspace {
	double *wu3;         /* the caller's thigh weights (nt x 3) */
	double *var, *vnew;  /* the coordinates' variances (nt x 3) */
	double *dx;          /* the model's step (3 x nt x 3) */
	double *res;         /* the corrected squared residuals (nf x nt x 3) */
	double *tmp;         /* nf + 3 nt values */
	double shank_var0;   /* the shank's rigidity */
};

static int wspace_init(struct wspace *w, const struct calib *cb)
{
	const struct bp_chain *c = cb->c;
	size_t nt = c->nt, i, j;
	memset(w, 0, sizeof *w);
	w->wu3 = malloc((18 * nt + 1) * sizeof(double));
	w->res = malloc((3 * nt * cb->nf + 1) * sizeof(double));
	w->tmp = malloc((cb->nf + 3 * nt + 1) * sizeof(double));
	if (!w->wu3 || !w->res || !w->tmp)
		return BP_ENOMEM;
	w->var = w->wu3 + 3 * nt;
	w->vnew = w->var + 3 * nt;
	w->dx = w->vnew + 3 * nt;
	for (i = 0; i < nt; i++)
		for (j = 0; j < 3; j++) {
			w->wu3[3 * i + j] = c->aniso ? c->wt3[3 * i + j] : c->wte[i];
			w->var[3 * i + j] = 1;
		}
	w->shank_var0 = shank_rigidity(cb, w->tmp);
	return BP_OK;
}

static void wspace_free(struct wspace *w)
{
	free(w->wu3);
	free(w->res);
	free(w->tmp);
}

/* The trial's weighting (above): round 0 at the caller's thigh weights
 * and the shank's rigidity, then the rounds. */
#define ROUND_XTOL 1e-3  /* mm */

static int calib_trial(struct calib *cb, struct bp_knee *k,
                       const struct bp_chain_calib_opts *o, struct wspace *ws,
                       struct bp_chain_calib_info *info)
{
	struct bp_chain *c = cb->c;
	struct bp_chain_calib_opts loose;
	double change;
	size_t i;
	int st;
	if (o->model == BP_CHAIN_MODEL_ANGLES) {
		c->coef = calloc(3 * BP_CHAIN_NDRV * c->nt + 3 * c->nt + 1,
		                 sizeof(double));
		cb->drv = malloc(((BP_CHAIN_NDRV + 1) * cb->nf + 1) * sizeof(double));
		if (!c->coef || !cb->drv)
			return BP_ENOMEM;
		c->xs = c->coef + 3 * BP_CHAIN_NDRV * c->nt;
		calib_drivers(cb, 1);
	}
	info->shank_var = isnan(ws->shank_var0)
	                          ? 1
	                          : fmax(ws->shank_var0, W_SHANK_FLOOR);
	for (i = 0; i < 3 * c->nt; i++)
		c->wt3[i] = ws->wu3[i];
	for (i = 0; i < c->nt; i++)
		c->wte[i] = (c->wt3[3 * i] + c->wt3[3 * i + 1] + c->wt3[3 * i + 2]) / 3;
	for (i = 0; i < c->ns; i++)
		c->wse[i] = c->ws[i] / info->shank_var;
	c->aniso = 1;
	/* The fits before the last stop at ROUND_XTOL: the next round's
	 * weights do not depend on what a tighter one would change. */
	loose = *o;
	loose.xtol = fmax(o->xtol, ROUND_XTOL);
	st = calib_fit(cb, k, o->max_rounds > 0 ? &loose : o, info);
	while ((st == BP_OK || st == BP_ENOCONV) && info->rounds < o->max_rounds) {
		int last;
		if (c->coef)
			calib_drivers(cb, 0);
		if (o->model != BP_CHAIN_MODEL_NONE)
			calib_means(cb, k, o->model, ws->dx);
		st = calib_reweight(cb, k, o, ws->wu3, ws->shank_var0, ws->var,
		                    ws->vnew, ws->res, ws->tmp, info, &change);
		if (st != BP_OK)
			break;
		info->rounds++;
		last = info->rounds == o->max_rounds || change <= log1p(o->wtol);
		st = calib_fit(cb, k, last ? o : &loose, info);
		if (last)
			break;
	}
	return st;
}

static size_t subsample_run(size_t nframes, size_t max_frames)
{
	return max_frames > 0 && nframes > max_frames
	               ? (nframes + max_frames - 1) / max_frames
	               : 1;
}

size_t bp_chain_subsample_count(size_t nframes, size_t max_frames)
{
	size_t k = subsample_run(nframes, max_frames);
	return (nframes + k - 1) / k;
}

size_t bp_chain_subsample(size_t nframes, size_t max_frames, size_t i)
{
	size_t k = subsample_run(nframes, max_frames), f;
	double u = 0.6180339887498949 * (double)i;
	if (k == 1)
		return i;
	f = i * k + (size_t)((u - floor(u)) * (double)k);
	return f < nframes ? f : nframes - 1;
}

/* The joint method's blocks at its trial states, for nsel frames, in bs
 * (cb->spare); the memory to free, or NULL (none: the method then
 * evaluates the trial's cost alone, and the blocks after it). */
static double *calib_spare(struct calib *cb, size_t nsel,
                           struct blockset *bs)
{
	double *mem = malloc((nsel * (size_t)(cb->np * cb->np + cb->np * cb->m +
	                                      cb->np) + 1) * sizeof(double));
	if (!mem)
		return NULL;
	memset(bs, 0, sizeof *bs);
	bs->A = mem;
	bs->B = bs->A + nsel * (size_t)(cb->np * cb->np);
	bs->g = bs->B + nsel * (size_t)(cb->np * cb->m);
	cb->spare = bs;
	return mem;
}

/* The options of a calibration checked; *m the parameters it fits. */
static int calib_check(const struct bp_chain_calib_opts *o,
                       const struct bp_knee *knee, size_t nt, int *m,
                       struct bp_error *err)
{
	const int trial = o->weighting == BP_CHAIN_W_TRIAL;
	size_t f;
	*m = o->fit_theta ? bp_knee_ntheta(knee->par.model) : 0;
	if (o->fit_theta && *m == 0)
		return bp_error_set(err, BP_EINVAL,
		                    "the %s model has no parameters to calibrate",
		                    bp_knee_model_name(knee->par.model)
		                        ? bp_knee_model_name(knee->par.model)
		                        : "unknown");
	if (o->max_iter < 1 || !(o->xtol > 0) ||
	    (o->method != BP_CALIB_JOINT && o->method != BP_CALIB_NESTED))
		return bp_error_set(err, BP_EINVAL,
		                    "bad calibration method (%d), iteration limit "
		                    "(%d) or tolerance (%g)", (int)o->method,
		                    o->max_iter, o->xtol);
	if ((o->weighting != BP_CHAIN_W_GIVEN && !trial) ||
	    (trial && (o->max_rounds < 0 || !(o->wtol > 0))))
		return bp_error_set(err, BP_EINVAL,
		                    "bad weighting (%d), rounds (%d) or tolerance "
		                    "(%g)", (int)o->weighting, o->max_rounds,
		                    o->wtol);
	for (f = 0; o->prior && f < 3 * nt; f++)
		if (!(o->prior[f] > 0) && !isnan(o->prior[f]))
			return bp_error_set(err, BP_EINVAL, "a prior variance is not "
			                    "positive (%g)", o->prior[f]);
	return BP_OK;
}

/* The start: every one of the nsel frames of the subsample fitted in
 * order at the start parameters (into cb's frames; those that fail left
 * out, info->nfailed), info->cost0 their cost, *sw0 their weights. */
static void calib_start(struct calib *cb, size_t nframes, size_t nsel,
                        const struct bp_chain_calib_opts *o,
                        struct bp_chain_calib_info *info, double *sw0)
{
	const size_t nt = cb->c->nt, ns = cb->c->ns;
	const double *Y = cb->Y, *Z = cb->Z;
	size_t sel, f;
	info->cost0 = 0;
	for (sel = 0; sel < nsel; sel++) {
		struct bp_chain_result res;
		struct bp_chain_diag dg;
		f = bp_chain_subsample(nframes, o->max_frames, sel);
		if (bp_chain_frame(cb->c, Y + 3 * nt * f, Z + 3 * ns * f, &res,
		                   NULL, &dg) != BP_EST_OK) {
			info->nfailed++;
			info->inner += dg.iter;
			continue;
		}
		info->inner += dg.iter;
		info->cost0 += dg.cost;
		if (dg.rms > 0)
			*sw0 += dg.cost / (dg.rms * dg.rms);
		cb->idx[cb->nf] = f;
		cb->F[cb->nf] = res.femur;
		memcpy(cb->q + cb->nf * (size_t)cb->nq, res.q,
		       sizeof(double) * (size_t)cb->nq);
		memcpy(cb->use + cb->nf * (nt + ns), cb->c->use, nt + ns);
		cb->nf++;
	}
}

/* The standard errors of the fitted parameters: the noise's alone, and
 * from the variation between the trial's cycles (a jackknife over its
 * blocks), at least the noise's. */
static void calib_errors(struct calib *cb, struct bp_knee *k,
                         const struct bp_chain_calib_opts *o,
                         struct bp_chain_calib_info *info)
{
	size_t f, bstart[BLOCKS_MAX + 1], nb;
	if (calib_se(cb, k, info->se_noise) != BP_OK)
		for (f = 0; f < BP_KNEE_MAXTHETA; f++)
			info->se_noise[f] = NAN;
	nb = calib_cycles(cb, o, bstart, &info->blocks);
	info->nblocks = nb;
	if (nb >= 3 &&
	    calib_jackknife(cb, k, bstart, nb, info->se) == BP_OK) {
		/* The noise's share is in the blocks' variation;
		 * a jackknife below it (blocks that agree by
		 * chance) gives way to it. */
		for (f = 0; f < (size_t)cb->m; f++)
			info->se[f] = fmax(info->se[f], info->se_noise[f]);
	} else {
		info->blocks = BP_CHAIN_BLOCKS_NONE;
		info->nblocks = 0;
		memcpy(info->se, info->se_noise, sizeof info->se);
	}
}

/* What a calibration gives out: the parameters (a hinge's point the
 * axis point nearest the start's c0) into knee, and, weighted by the
 * trial, its weights, displacements and artifact coefficients. */
static void calib_outputs(const struct calib *cb, struct bp_knee *k,
                          const double c0[3], struct bp_knee *knee,
                          const struct bp_chain_calib_opts *o, int trial,
                          struct bp_chain_calib_info *info)
{
	const size_t nt = cb->c->nt;
	if (k->par.model == BP_KNEE_HINGE) {
		/* The point of the axis nearest the start point. */
		double dc[3];
		bp_vec_sub(dc, c0, k->par.c);
		bp_vec_axpy(k->par.c, k->par.c, bp_vec_dot(dc, k->par.u),
		            k->par.u);
	}
	knee->par = k->par;
	if (trial && o->wc_out)
		memcpy(o->wc_out, cb->c->wt3, 3 * nt * sizeof(double));
	if (trial && o->x_out)
		memcpy(o->x_out, cb->c->x, 3 * nt * sizeof(double));
	if (trial && o->coef_out) {
		if (cb->c->coef)
			memcpy(o->coef_out, cb->c->coef,
			       3 * BP_CHAIN_NDRV * nt * sizeof(double));
		else
			memset(o->coef_out, 0,
			       3 * BP_CHAIN_NDRV * nt * sizeof(double));
	}
	memcpy(info->sta_ref, cb->ref, sizeof info->sta_ref);
	if (cb->c->coef)
		memcpy(info->sta_on, cb->drv_on, sizeof info->sta_on);
}

/* The words of a calibration that failed (BP_EDEGEN) or did not
 * converge (BP_ENOCONV). */
static void calib_message(int st, const struct bp_chain_calib_opts *o,
                          const struct bp_knee *k,
                          const struct bp_chain_calib_info *info,
                          struct bp_error *err)
{
	if (st == BP_EDEGEN)
		bp_error_set(err, st,
		             o->fit_theta ? "the trial does not determine the %s's "
		                            "parameters (too little motion of the "
		                            "knee)"
		                          : "the %s's frames could not be fitted",
		             bp_knee_model_name(k->par.model));
	else if (st == BP_ENOCONV)
		bp_error_set(err, st,
		             "the calibration did not converge in %d iterations",
		             info->iter);
}

int bp_chain_calibrate(struct bp_knee *knee, const double *x, size_t nt,
                       const double *s, size_t ns, const double *Y,
                       const double *Z, size_t nframes,
                       const struct bp_chain_opts *copts,
                       const struct bp_chain_calib_opts *o,
                       struct bp_chain_calib_info *info, struct bp_error *err)
{
	struct bp_chain_calib_opts def;
	struct bp_chain_calib_info dummy;
	struct calib cb;
	struct wspace ws;
	struct bp_knee k;
	struct bp_pose *poses = NULL;
	struct blockset spare;
	double c0[3], *mem = NULL, *spare_mem = NULL, sw0 = 0;
	size_t f, per, nsel, stride;
	int st, trial;
	if (!info)
		info = &dummy;
	memset(info, 0, sizeof *info);
	memset(&ws, 0, sizeof ws);
	memset(&cb, 0, sizeof cb);
	info->cost0 = info->cost = info->rms0 = info->rms = NAN;
	info->shank_var = info->shrink = NAN;
	for (f = 0; f < BP_KNEE_MAXTHETA; f++)
		info->se[f] = info->se_noise[f] = NAN;
	if (!o) {
		bp_chain_calib_opts_default(&def);
		o = &def;
	}
	trial = o->weighting == BP_CHAIN_W_TRIAL;
	if ((st = calib_check(o, knee, nt, &cb.m, err)) != BP_OK)
		return st;
	st = bp_chain_create(&cb.c, knee, x, nt, s, ns, copts, err);
	if (st != BP_OK)
		return st;
	cb.nq = cb.c->nq;
	cb.np = 6 + cb.nq;
	cb.Y = Y;
	cb.Z = Z;
	stride = subsample_run(nframes, o->max_frames);
	nsel = bp_chain_subsample_count(nframes, o->max_frames);
	info->stride = stride;
	per = (size_t)(cb.np * cb.np + 2 * cb.np * cb.m + 2 * cb.np +
	               2 * cb.nq);
	cb.idx = malloc((nsel + 1) * sizeof *cb.idx);
	cb.use = malloc(nsel * (nt + ns) + 1);
	/* The swaps of current and trial states (calib_swap()) exchange
	 * the halves of poses and of mem. */
	cb.F = poses = malloc((2 * nsel + 1) * sizeof *cb.F);
	mem = malloc((per * nsel + 1) * sizeof(double));
	if (!cb.idx || !cb.F || !mem || !cb.use) {
		st = bp_error_set(err, BP_ENOMEM, "out of memory");
		goto out;
	}
	cb.F2 = cb.F + nsel;
	cb.A = mem;
	cb.B = cb.A + nsel * (size_t)(cb.np * cb.np);
	cb.X = cb.B + nsel * (size_t)(cb.np * cb.m);
	cb.g = cb.X + nsel * (size_t)(cb.np * cb.m);
	cb.yv = cb.g + nsel * (size_t)cb.np;
	cb.q = cb.yv + nsel * (size_t)cb.np;
	cb.q2 = cb.q + nsel * (size_t)cb.nq;
	if (o->fit_theta)
		spare_mem = calib_spare(&cb, nsel, &spare);
	calib_start(&cb, nframes, nsel, o, info, &sw0);
	info->nframes = cb.nf;
	if (cb.nf == 0) {
		info->cost0 = NAN;
		st = bp_error_set(err, BP_EDEGEN,
		                  "no frame of the %zu could be fitted", nsel);
		goto out;
	}
	k = cb.c->knee;
	bp_vec_copy(c0, k.par.c);
	if (trial) {
		st = wspace_init(&ws, &cb);
		if (st == BP_OK)
			st = calib_trial(&cb, &k, o, &ws, info);
		if (st == BP_ENOMEM) {
			bp_error_set(err, st, "out of memory");
			goto out;
		}
	} else {
		st = calib_fit(&cb, &k, o, info);
	}
	calib_message(st, o, &k, info, err);
	if (st == BP_OK || st == BP_ENOCONV) {
		calib_outputs(&cb, &k, c0, knee, o, trial, info);
		if (o->fit_theta)
			calib_errors(&cb, &k, o, info);
		info->rms0 = sqrt(info->cost0 / (trial ? sw0 : cb.sw));
		info->rms = sqrt(info->cost / cb.sw);
	} else {
		info->cost = NAN;
	}
out:
	wspace_free(&ws);
	free(cb.idx);
	free(cb.use);
	free(cb.drv);
	free(poses);
	free(mem);
	free(spare_mem);
	bp_chain_free(cb.c);
	return st;
}
