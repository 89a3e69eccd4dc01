/*
 * chaincal.c - the calibration of the knee's parameters over a trial
 * (chain.h: bp_chain_calibrate()): least squares over the parameters and
 * every frame's unknowns, the frames' blocks eliminated (Schur complement)
 * or refitted (nested).
 */
#include "bonepose/bonepose.h"
#include "bonepose/chain.h"
#include "bonepose/pose.h"
#include "chain_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void bp_chain_calib_opts_default(struct bp_chain_calib_opts *o)
{
	o->method = BP_CALIB_JOINT;
	o->max_iter = 100;
	o->xtol = 1e-6;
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
};

/* Frame f's data (its markers marked). */
static void calib_data(struct calib *cb, size_t f, struct fitdata *d)
{
	size_t nut, nus, nfin, bad, k = cb->idx[f];
	double coord;
	const double *y = cb->Y + 3 * cb->c->nt * k,
	             *z = cb->Z + 3 * cb->c->ns * k;
	bpi_chain_mark_used(y, z, cb->c->nt, cb->c->ns, cb->c->wt, cb->c->ws, cb->c->use,
	          &nut, &nus, &nfin, &bad, &coord);
	bpi_chain_fitdata(cb->c, y, z, d);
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

/* Every frame's blocks at the current states; the total cost. */
static int calib_blocks(struct calib *cb, struct bp_knee *k, double *cost)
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
		if (bpi_chain_eval(k, cb->nq, m, &d, &cb->F[f],
		             cb->q + f * (size_t)cb->nq, ne, 1, NULL) != BP_OK)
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
		if (bpi_cholesky(L, np, np) != 0)
			return 1;
		for (b = 0; b < m; b++) {
			for (r = 0; r < np; r++)
				col[r] = B[r * m + b];
			bpi_chol_solve(L, np, np, col);
			for (r = 0; r < np; r++)
				X[r * m + b] = col[r];
		}
		memcpy(yv, g, sizeof(double) * (size_t)np);
		bpi_chol_solve(L, np, np, yv);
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
 * combination is undetermined (bpi_full_rank())? */
static int theta_determined(const struct calib *cb, const double *S)
{
	int l;
	for (l = 0; l < cb->m; l++)
		if (!(S[l * cb->m + l] >= BP_CHAIN_SENS *
		                               BP_CHAIN_SENS * cb->sw))
			return 0;
	return bpi_full_rank(S, cb->m, cb->m);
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
	    calib_schur(cb, 0, 0, S, rhs) != 0 || bpi_cholesky(S, cb->m, cb->m) != 0)
		return BP_EDEGEN;
	dof = 3.0 * (double)cb->nobs - (double)cb->nf * cb->np - cb->m;
	for (l = 0; l < cb->m; l++) {
		for (i = 0; i < cb->m; i++)
			e[i] = i == l;
		bpi_chol_solve(S, cb->m, cb->m, e);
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

/* One method's iterations from the start fits; BP_OK, BP_ENOCONV,
 * BP_EDEGEN. */
static int calib_run(struct calib *cb, struct bp_knee *k,
                     const struct bp_chain_calib_opts *o, double *cost,
                     int *iter, long *inner)
{
	const int np = cb->np, m = cb->m, nq = cb->nq;
	double S[BP_KNEE_MAXTHETA * BP_KNEE_MAXTHETA], rhs[BP_KNEE_MAXTHETA],
	       S0[BP_KNEE_MAXTHETA * BP_KNEE_MAXTHETA], rhs0[BP_KNEE_MAXTHETA],
	       dth[BP_KNEE_MAXTHETA], delta[NP_MAX], lambda = LM_LAMBDA0;
	struct bp_knee k2;
	size_t f;
	int it = 0, have_blocks = 0;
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
			st = bpi_solve_damped(S0, rhs0, m, m, lambda, dth);
		} else {
			if (calib_schur(cb, lambda, lambda, S, rhs) != 0) {
				lambda *= 10;
				if (lambda > LM_LAMBDA_MAX)
					return BP_ENOCONV;
				continue;
			}
			for (st = 0; st < m; st++)
				rhs[st] = -rhs[st];
			st = bpi_solve_damped(S, rhs, m, m, 0, dth);
		}
		if (st < 0)
			return BP_EDEGEN;
		k2 = *k;
		if (st > 0 || bp_knee_theta_step(&k2, dth) != BP_OK) {
			lambda *= 10;
			if (lambda > LM_LAMBDA_MAX)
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
		if (nested) {
			/* Refit every frame at the trial theta, from the
			 * linear prediction. */
			struct fitdata d;
			struct neq *ne = &cb->c->ne[0], *tmp = &cb->c->ne[1];
			bound = 0;
			c2 = 0;
			for (f = 0; f < cb->nf && !isnan(c2); f++) {
				int fi;
				calib_data(cb, f, &d);
				if (bpi_chain_lm(&k2, nq, &d, &cb->F2[f],
				             cb->q2 + f * (size_t)nq,
				             cb->c->o.max_iter, cb->c->o.xtol, &ne,
				             &tmp, &fi) != BP_EST_OK)
					c2 = NAN;
				*inner += fi;
			}
			if (!isnan(c2))
				c2 = calib_cost(cb, &k2, cb->F2, cb->q2);
		} else {
			c2 = calib_cost(cb, &k2, cb->F2, cb->q2);
		}
		bound += theta_bound(cb, dth);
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
			have_blocks = 0;
		} else {
			lambda *= 10;
			if (lambda > LM_LAMBDA_MAX)
				return BP_ENOCONV;
		}
	}
	return BP_ENOCONV;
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
	struct bp_knee k;
	struct bp_pose *poses;
	double c0[3], *mem;
	size_t f, per;
	int st;
	if (!info)
		info = &dummy;
	memset(info, 0, sizeof *info);
	info->cost0 = info->cost = info->rms0 = info->rms = NAN;
	for (f = 0; f < BP_KNEE_MAXTHETA; f++)
		info->se[f] = NAN;
	if (!o) {
		bp_chain_calib_opts_default(&def);
		o = &def;
	}
	memset(&cb, 0, sizeof cb);
	cb.m = bp_knee_ntheta(knee->par.model);
	if (cb.m == 0)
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
	st = bp_chain_create(&cb.c, knee, x, nt, s, ns, copts, err);
	if (st != BP_OK)
		return st;
	cb.nq = cb.c->nq;
	cb.np = 6 + cb.nq;
	cb.Y = Y;
	cb.Z = Z;
	per = (size_t)(cb.np * cb.np + 2 * cb.np * cb.m + 2 * cb.np +
	               2 * cb.nq);
	cb.idx = malloc((nframes + 1) * sizeof *cb.idx);
	/* The swaps of current and trial states (calib_swap()) exchange
	 * the halves of poses and of mem. */
	cb.F = poses = malloc((2 * nframes + 1) * sizeof *cb.F);
	mem = malloc((per * nframes + 1) * sizeof(double));
	if (!cb.idx || !cb.F || !mem) {
		st = bp_error_set(err, BP_ENOMEM, "out of memory");
		goto out;
	}
	cb.F2 = cb.F + nframes;
	cb.A = mem;
	cb.B = cb.A + nframes * (size_t)(cb.np * cb.np);
	cb.X = cb.B + nframes * (size_t)(cb.np * cb.m);
	cb.g = cb.X + nframes * (size_t)(cb.np * cb.m);
	cb.yv = cb.g + nframes * (size_t)cb.np;
	cb.q = cb.yv + nframes * (size_t)cb.np;
	cb.q2 = cb.q + nframes * (size_t)cb.nq;
	/* The start: every frame fitted in order at the start parameters. */
	info->cost0 = 0;
	for (f = 0; f < nframes; f++) {
		struct bp_chain_result res;
		struct bp_chain_diag dg;
		if (bp_chain_frame(cb.c, Y + 3 * nt * f, Z + 3 * ns * f, &res,
		                   NULL, &dg) != BP_EST_OK) {
			info->nfailed++;
			info->inner += dg.iter;
			continue;
		}
		info->inner += dg.iter;
		info->cost0 += dg.cost;
		cb.idx[cb.nf] = f;
		cb.F[cb.nf] = res.femur;
		memcpy(cb.q + cb.nf * (size_t)cb.nq, res.q,
		       sizeof(double) * (size_t)cb.nq);
		cb.nf++;
	}
	info->nframes = cb.nf;
	if (cb.nf == 0) {
		info->cost0 = NAN;
		st = bp_error_set(err, BP_EDEGEN,
		                  "no frame of the %zu could be fitted", nframes);
		goto out;
	}
	k = cb.c->knee;
	bp_vec_copy(c0, k.par.c);
	st = calib_run(&cb, &k, o, &info->cost, &info->iter, &info->inner);
	if (st == BP_ENOCONV && o->method == BP_CALIB_JOINT) {
		/* A stiff trial (a shank weighted far above the thigh, which
		 * ties the femur to the tibia through the joint): the joint
		 * step leaves the frames off that constraint to second order
		 * and is refused again and again.  The nested method refits
		 * the frames at every trial theta: it goes on from the best
		 * point found. */
		struct bp_chain_calib_opts o2 = *o;
		int it2 = 0;
		o2.method = BP_CALIB_NESTED;
		info->fallback = 1;
		st = calib_run(&cb, &k, &o2, &info->cost, &it2, &info->inner);
		info->iter += it2;
	}
	if (st == BP_EDEGEN)
		bp_error_set(err, st,
		             "the trial does not determine the %s's parameters "
		             "(too little motion of the knee)",
		             bp_knee_model_name(k.par.model));
	else if (st == BP_ENOCONV)
		bp_error_set(err, st,
		             "the calibration did not converge in %d iterations",
		             info->iter);
	if (st == BP_OK || st == BP_ENOCONV) {
		if (k.par.model == BP_KNEE_HINGE) {
			/* The point of the axis nearest the start point. */
			double dc[3];
			bp_vec_sub(dc, c0, k.par.c);
			bp_vec_axpy(k.par.c, k.par.c, bp_vec_dot(dc, k.par.u),
			            k.par.u);
		}
		knee->par = k.par;
		if (calib_se(&cb, &k, info->se) != BP_OK)
			for (f = 0; f < BP_KNEE_MAXTHETA; f++)
				info->se[f] = NAN;
		info->rms0 = sqrt(info->cost0 / cb.sw);
		info->rms = sqrt(info->cost / cb.sw);
	} else {
		info->cost = NAN;
	}
out:
	free(cb.idx);
	free(poses);
	free(mem);
	bp_chain_free(cb.c);
	return st;
}
