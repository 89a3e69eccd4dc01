/*
 * chain.c - joint-constrained femur and tibia poses (chain.h): the
 * per-frame Levenberg-Marquardt fit of the femur pose and the knee's
 * coordinates to both clusters through a knee model (knee.h), on normal
 * equations assembled from a few sums over the markers and solved by a
 * small Cholesky factorisation.  The calibration over a trial is
 * chaincal.c's, on the internals that chain_internal.h shares.
 */
#include "bonepose/error.h"
#include "bonepose/estimate.h"
#include "bonepose/geom.h"
#include "bonepose/knee.h"
#include "bonepose/chain.h"
#include "pose.h"
#include "chain_internal.h"
#include "linalg.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void bp_chain_opts_default(struct bp_chain_opts *o)
{
	o->w_thigh = NULL;
	o->w_shank = NULL;
	o->wc_thigh = NULL;
	o->w_shank_cluster = 1;
	o->max_iter = 50;
	o->xtol = 1e-6;
	o->max_rms = INFINITY;
	o->sta_coef = NULL;
	o->sta_ref[0] = o->sta_ref[1] = 0;
}

/* ---- the residuals and the normal equations -------------------------- */


/* The arithmetic of the loops below is written out rather than called
 * from geom.h: the calls cost more than the arithmetic (measured: the
 * hinge's solve took 1.5 us per iteration with them, chainbench). */

/* Shank marker s: its femur-frame position p = R_J s + o_J and the
 * columns dp/dq_k, dp/dtheta_l = w x (p - o_J) + v (b, nx x 3). */
static void shank_point(const struct bp_pose *J,
                        const struct bp_knee_deriv *dv, int nx,
                        const double s[3], double p[3], double b[][3])
{
	const double *R = J->R;
	double a[3];
	int k;
	a[0] = R[0] * s[0] + R[1] * s[1] + R[2] * s[2];
	a[1] = R[3] * s[0] + R[4] * s[1] + R[5] * s[2];
	a[2] = R[6] * s[0] + R[7] * s[1] + R[8] * s[2];
	p[0] = a[0] + J->o[0];
	p[1] = a[1] + J->o[1];
	p[2] = a[2] + J->o[2];
	for (k = 0; k < nx; k++) {
		const double *w = dv[k].w;
		b[k][0] = w[1] * a[2] - w[2] * a[1] + dv[k].v[0];
		b[k][1] = w[2] * a[0] - w[0] * a[2] + dv[k].v[1];
		b[k][2] = w[0] * a[1] - w[1] * a[0] + dv[k].v[2];
	}
}


/*
 * Evaluate the fit at (F, q) with the knee k: the cost and (want_h) the
 * normal equations over 6 + nq + nth unknowns (nth > 0: the calibration
 * parameters too), and (dist) each marker's residual distance.  Returns
 * the status of bp_knee_eval().
 */
/* The sums of a frame's normal equations as its markers add to them. */
struct eval_sums {
	double S0, S1[3], S2[6];   /* the isotropic markers' moments */
	double gr[3], gt[3];       /* the gradient's rotation and translation */
	/* The per-coordinate weighted thigh markers' blocks: dd, dtau
	 * (full 3 x 3) and tau-tau (diagonal). */
	double Add[9], Adt[9], Dtt[3];
	double r2max;              /* the largest |p|^2 */
};

/* A thigh marker weighted per femoral axis (D; the residual weighted,
 * De; the marker in the femur frame, yt) added to the sums. */
static void thigh_block(struct eval_sums *s, const double yt[3],
                        const double *D, const double De[3])
{
	/* A = [yt]x: H_dd += A^T D A, H_dtau += A D, H_tautau += D; g_d +=
	 * yt x De, g_tau += De.  Written out without A's zeros (the sums and
	 * products are those of the loops over A that the lower triangle
	 * had, to the bit; the upper triangle mirrors it). */
	const double x0 = yt[0], x1 = yt[1], x2 = yt[2];
	double t;
	int j;
	s->Add[0] += D[1] * x2 * x2 + D[2] * x1 * x1;
	s->Add[4] += D[0] * x2 * x2 + D[2] * x0 * x0;
	s->Add[8] += D[0] * x1 * x1 + D[1] * x0 * x0;
	t = -(D[2] * x0 * x1);
	s->Add[3] += t;
	s->Add[1] += t;
	t = -(D[1] * x0 * x2);
	s->Add[6] += t;
	s->Add[2] += t;
	t = -(D[0] * x1 * x2);
	s->Add[7] += t;
	s->Add[5] += t;
	s->Adt[1] += -x2 * D[1];
	s->Adt[2] += x1 * D[2];
	s->Adt[3] += x2 * D[0];
	s->Adt[5] += -x0 * D[2];
	s->Adt[6] += -x1 * D[0];
	s->Adt[7] += x0 * D[1];
	for (j = 0; j < 3; j++)
		s->Dtt[j] += D[j];
	s->gr[0] += yt[1] * De[2] - yt[2] * De[1];
	s->gr[1] += yt[2] * De[0] - yt[0] * De[2];
	s->gr[2] += yt[0] * De[1] - yt[1] * De[0];
	s->gt[0] += De[0];
	s->gt[1] += De[1];
	s->gt[2] += De[2];
}

/* A shank marker's share of the joint's columns (Hx, nx rows of P):
 * rows d (p x b), tau (b), and among themselves (b_k . b_l); gradient
 * b_k . e into g; c2max the largest |b_k|^2. */
static void joint_columns(double *Hx, double *g, double *c2max, int nx,
                          int P, double w, const double p[3],
                          const double e[3], const double (*b3)[3])
{
	int a, b;
	for (a = 0; a < nx; a++) {
		const double *ba = b3[a];
		double *row = Hx + a * P,
		       nb = ba[0] * ba[0] + ba[1] * ba[1] + ba[2] * ba[2];
		row[0] += w * (p[1] * ba[2] - p[2] * ba[1]);
		row[1] += w * (p[2] * ba[0] - p[0] * ba[2]);
		row[2] += w * (p[0] * ba[1] - p[1] * ba[0]);
		row[3] += w * ba[0];
		row[4] += w * ba[1];
		row[5] += w * ba[2];
		for (b = a; b < nx; b++)
			row[6 + b] += w * (ba[0] * b3[b][0] +
			                   ba[1] * b3[b][1] +
			                   ba[2] * b3[b][2]);
		g[6 + a] += w * (ba[0] * e[0] + ba[1] * e[1] +
		                     ba[2] * e[2]);
		if (nb > c2max[a])
			c2max[a] = nb;
	}
}

/* The frame's normal matrix ne->H (P x P, both triangles) and gradient
 * from the sums and the joint's columns Hx: J_i = [-[p]x, I, b], H_dd =
 * tr(S2) I - S2, H_dtau = [S1]x, H_tautau = S0 I, plus the thigh's
 * per-axis blocks. */
static void normal_matrix(struct neq *ne, const struct eval_sums *s,
                          const double *Hx, int nx, int P)
{
	int a, b;
	double *H = ne->H, tr = s->S2[0] + s->S2[3] + s->S2[5];
	const double Sfull[9] = {s->S2[0], s->S2[1], s->S2[2],
	                         s->S2[1], s->S2[3], s->S2[4],
	                         s->S2[2], s->S2[4], s->S2[5]};
	for (a = 0; a < 3; a++)
		for (b = 0; b < 3; b++) {
			H[a * P + b] = (a == b ? tr : 0) - Sfull[3 * a + b];
			H[(3 + a) * P + 3 + b] = a == b ? s->S0 : 0;
		}
	H[0 * P + 3] = 0;
	H[0 * P + 4] = -s->S1[2];
	H[0 * P + 5] = s->S1[1];
	H[1 * P + 3] = s->S1[2];
	H[1 * P + 4] = 0;
	H[1 * P + 5] = -s->S1[0];
	H[2 * P + 3] = -s->S1[1];
	H[2 * P + 4] = s->S1[0];
	H[2 * P + 5] = 0;
	for (a = 0; a < 3; a++) {
		for (b = 0; b < 3; b++) {
			H[a * P + b] += s->Add[3 * a + b];
			H[a * P + 3 + b] += s->Adt[3 * a + b];
		}
		H[(3 + a) * P + 3 + a] += s->Dtt[a];
	}
	for (a = 0; a < 3; a++)
		for (b = 0; b < 3; b++)
			H[(3 + b) * P + a] = H[a * P + 3 + b];
	for (a = 0; a < nx; a++) {
		const double *row = Hx + a * P;
		for (b = 0; b < 6; b++)
			H[(6 + a) * P + b] = H[b * P + 6 + a] = row[b];
		for (b = a; b < nx; b++)
			H[(6 + a) * P + 6 + b] = H[(6 + b) * P + 6 + a] =
			    row[6 + b];
	}
	for (a = 0; a < 3; a++) {
		ne->g[a] = s->gr[a];
		ne->g[3 + a] = s->gt[a];
	}
}

/* A marker of weight w at p (femur frame, residual e) added to the
 * isotropic sums: its moments, g_d = sum w p x e, g_tau = sum w e. */
static void marker_sums(struct eval_sums *s, double w, const double p[3],
                        const double e[3])
{
	double r2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
	if (r2 > s->r2max)
		s->r2max = r2;
	s->S0 += w;
	s->S1[0] += w * p[0];
	s->S1[1] += w * p[1];
	s->S1[2] += w * p[2];
	s->S2[0] += w * p[0] * p[0];
	s->S2[1] += w * p[0] * p[1];
	s->S2[2] += w * p[0] * p[2];
	s->S2[3] += w * p[1] * p[1];
	s->S2[4] += w * p[1] * p[2];
	s->S2[5] += w * p[2] * p[2];
	s->gr[0] += w * (p[1] * e[2] - p[2] * e[1]);
	s->gr[1] += w * (p[2] * e[0] - p[0] * e[2]);
	s->gr[2] += w * (p[0] * e[1] - p[1] * e[0]);
	s->gt[0] += w * e[0];
	s->gt[1] += w * e[1];
	s->gt[2] += w * e[2];
}

int bpi_chain_eval(struct bp_knee *k, int nq, int nth,
                    const struct fitdata *d, const struct bp_pose *F,
                    const double *q, struct neq *ne, int want_h, double *dist)
{
	struct bp_pose J;
	struct bp_knee_deriv dv[BP_KNEE_MAXDOF + BP_KNEE_MAXTHETA];
	struct eval_sums sa;
	double Hx[P_MAX * P_MAX]; /* columns of the joint part, below */
	double c2max[BP_KNEE_MAXDOF + BP_KNEE_MAXTHETA];
	double cost = 0, sw = 0;
	const int nx = nq + nth, P = 6 + nx;
	int st, a;
	size_t i, n = 0;
	memset(&sa, 0, sizeof sa);
	st = bp_knee_eval(k, q, &J, dv, nth ? dv + nq : NULL);
	if (st != BP_OK)
		return st;
	if (want_h) {
		memset(Hx, 0, sizeof(double) * (size_t)(nx * P));
		memset(ne->g, 0, sizeof(double) * (size_t)P);
		for (a = 0; a < nx; a++)
			c2max[a] = 0;
	}
	for (i = 0; i < d->nt + d->ns; i++) {
		double yt[3], p[3], e[3], w, ee, b3[BP_KNEE_MAXDOF +
		                                    BP_KNEE_MAXTHETA][3];
		int shank = i >= d->nt;
		if (!d->use[i]) {
			if (dist)
				dist[i] = NAN;
			continue;
		}
		if (!shank && d->wt3) {
			/* Weights D along the femur frame's axes: the
			 * exact Jacobian [-[yt]x, I] (chain.h). */
			const double *D = d->wt3 + 3 * i;
			double De[3], r2;
			int j;
			bpi_to_femur(yt, F, d->y + 3 * i);
			for (j = 0; j < 3; j++) {
				e[j] = d->x[3 * i + j] - yt[j];
				De[j] = D[j] * e[j];
			}
			ee = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
			cost += e[0] * De[0] + e[1] * De[1] + e[2] * De[2];
			sw += (D[0] + D[1] + D[2]) / 3;
			n++;
			if (dist)
				dist[i] = sqrt(ee);
			if (!want_h)
				continue;
			r2 = d->x[3 * i] * d->x[3 * i] +
			     d->x[3 * i + 1] * d->x[3 * i + 1] +
			     d->x[3 * i + 2] * d->x[3 * i + 2];
			if (r2 > sa.r2max)
				sa.r2max = r2;
			thigh_block(&sa, yt, D, De);
			continue;
		}
		if (!shank) {
			w = d->wt[i];
			p[0] = d->x[3 * i];
			p[1] = d->x[3 * i + 1];
			p[2] = d->x[3 * i + 2];
			bpi_to_femur(yt, F, d->y + 3 * i);
		} else {
			size_t j = i - d->nt;
			w = d->ws[j];
			shank_point(&J, dv, want_h ? nx : 0, d->s + 3 * j, p, b3);
			bpi_to_femur(yt, F, d->z + 3 * j);
		}
		e[0] = p[0] - yt[0];
		e[1] = p[1] - yt[1];
		e[2] = p[2] - yt[2];
		ee = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
		cost += w * ee;
		sw += w;
		n++;
		if (dist)
			dist[i] = sqrt(ee);
		if (!want_h)
			continue;
		marker_sums(&sa, w, p, e);
		if (!shank)
			continue;
		joint_columns(Hx, ne->g, c2max, nx, P, w, p, e,
		              (const double (*)[3])b3);
	}
	ne->cost = cost;
	ne->sw = sw;
	ne->n = n;
	if (want_h) {
		ne->rmax = sqrt(sa.r2max);
		for (a = 0; a < nx; a++)
			ne->cmax[6 + a] = sqrt(c2max[a]);
	}
	if (!want_h)
		return BP_OK;
	normal_matrix(ne, &sa, Hx, nx, P);
	return BP_OK;
}

/* Do the markers determine the n unknowns of normal equations ne: every
 * joint coordinate moves some marker by at least BP_CHAIN_SENS mm per
 * unit (a marker on a hinge's axis is not moved, to rounding: a column
 * of rounding errors would pass the scale-free test), and bp_full_rank()? */
static int determined(const struct neq *ne, int n)
{
	int k;
	for (k = 6; k < n; k++)
		if (!(ne->cmax[k] >= BP_CHAIN_SENS))
			return 0;
	return bp_full_rank(ne->H, n, n, BP_CHAIN_RANK);
}

/* ---- steps -------------------------------------------------------------- */

/* F (exp([d]x), tau) and q + dq. */
void bpi_chain_step(struct bp_pose *F2, double *q2, const struct bp_pose *F,
                       const double *q, const double *delta, int nq)
{
	double E[9], ax[3], a, Rt[3];
	int k;
	bp_vec_copy(ax, delta);
	a = bp_vec_normalize(ax);
	if (a > 0) {
		bp_mat_rot_axis(E, ax, a);
		bp_mat_mul(F2->R, F->R, E);
	} else {
		memcpy(F2->R, F->R, sizeof F2->R);
	}
	bp_mat_vec(Rt, F->R, delta + 3);
	bp_vec_add(F2->o, F->o, Rt);
	for (k = 0; k < nq; k++)
		q2[k] = q[k] + delta[6 + k];
}

/* The most a step moves a marker (linearised bound). */
double bpi_chain_step_bound(const double *delta, int n, const struct neq *ne)
{
	double b = bp_vec_norm(delta + 3) + bp_vec_norm(delta) * ne->rmax;
	int k;
	for (k = 6; k < n; k++)
		b += fabs(delta[k]) * ne->cmax[k];
	return b;
}

/*
 * Levenberg-Marquardt from (F, q) (chain.h).  ne and tmp are work space;
 * on return ne holds the normal equations of the last accepted point.
 * Returns BP_EST_OK, _NOCONV or _DEGENERATE; *iter the iterations.
 */
enum bp_est_status bpi_chain_lm(struct bp_knee *k, int nq,
                                     const struct fitdata *d,
                                     struct bp_pose *F, double *q,
                                     int max_iter, double xtol,
                                     struct neq **ne, struct neq **tmp,
                                     int *iter)
{
	const int n = 6 + nq;
	double lambda = LM_LAMBDA0, delta[NP_MAX], q2[BP_KNEE_MAXDOF];
	struct bp_pose F2;
	int it = 0, flat;
	*iter = 0;
	if (bpi_chain_eval(k, nq, 0, d, F, q, *ne, 1, NULL) != BP_OK ||
	    !determined(*ne, n))
		return BP_EST_DEGENERATE;
	while (it < max_iter) {
		int st = bp_solve_damped((*ne)->H, (*ne)->g, n, n, lambda, delta);
		it++;
		if (st < 0) {
			*iter = it;
			return BP_EST_DEGENERATE;
		}
		if (st > 0) {
			lambda *= 10;
			if (lambda > LM_LAMBDA_MAX)
				break;
			continue;
		}
		bpi_chain_step(&F2, q2, F, q, delta, nq);
		if (bpi_chain_step_bound(delta, n, *ne) <= xtol) {
			*F = F2;
			memcpy(q, q2, sizeof(double) * (size_t)nq);
			*iter = it;
			return determined(*ne, n) ? BP_EST_OK
			                          : BP_EST_DEGENERATE;
		}
		st = bpi_chain_eval(k, nq, 0, d, &F2, q2, *tmp, 1, NULL);
		/* Near a Gauss-Newton step (lambda < 1: at least half of it in
		 * every scaled direction), a flat cost is the minimum. */
		flat = st == BP_OK && lambda < 1 &&
		       fabs((*ne)->cost - (*tmp)->cost) <= LM_FLAT * (*ne)->cost;
		if (st == BP_OK && (*tmp)->cost <= (*ne)->cost) {
			struct neq *sw = *ne;
			*ne = *tmp;
			*tmp = sw;
			*F = F2;
			memcpy(q, q2, sizeof(double) * (size_t)nq);
			lambda = fmax(lambda / 10, LM_LAMBDA_MIN);
			if (flat) {
				*iter = it;
				return determined(*ne, n) ? BP_EST_OK
				                          : BP_EST_DEGENERATE;
			}
		} else if (flat) {
			/* No lower cost, but no higher either beyond
			 * rounding: the minimum to working precision. */
			*iter = it;
			return determined(*ne, n) ? BP_EST_OK
			                          : BP_EST_DEGENERATE;
		} else {
			lambda *= 10;
			if (lambda > LM_LAMBDA_MAX)
				break;
		}
	}
	*iter = it;
	return BP_EST_NOCONV;
}

/* ---- the estimator ------------------------------------------------------- */


static int weights_ok(const double *w, size_t n)
{
	size_t i;
	for (i = 0; w && i < n; i++)
		if (!(w[i] >= 0) || !isfinite(w[i]))
			return 0;
	return 1;
}

int bp_chain_create(struct bp_chain **cp, const struct bp_knee *knee,
                    const double *x, size_t nt, const double *s, size_t ns,
                    const struct bp_chain_opts *o, struct bp_error *err)
{
	struct bp_chain *c;
	struct bp_chain_opts def;
	size_t i, n = nt + ns;
	*cp = NULL;
	if (!o) {
		bp_chain_opts_default(&def);
		o = &def;
	}
	if (bp_knee_ndof(knee->par.model) == 0)
		return bp_error_set(err, BP_EINVAL, "unknown knee model %d",
		                    (int)knee->par.model);
	if (!weights_ok(o->w_thigh, nt) || !weights_ok(o->w_shank, ns) ||
	    !weights_ok(o->wc_thigh, 3 * nt))
		return bp_error_set(err, BP_EINVAL,
		                    "a marker weight is negative or not finite");
	if (!(o->w_shank_cluster > 0) || !isfinite(o->w_shank_cluster))
		return bp_error_set(err, BP_EINVAL,
		                    "the shank cluster's weight must be positive "
		                    "and finite (%g)", o->w_shank_cluster);
	if (o->max_iter < 1 || !(o->xtol > 0) || isnan(o->max_rms))
		return bp_error_set(err, BP_EINVAL,
		                    "bad iteration limit (%d), tolerance (%g) or "
		                    "residual limit (%g)", o->max_iter, o->xtol,
		                    o->max_rms);
	for (i = 0; i < 3 * n; i++)
		if (!isfinite(i < 3 * nt ? x[i] : s[i - 3 * nt]))
			return bp_error_set(err, BP_EINVAL,
			                    "%s marker %zu of the static is not "
			                    "finite", i < 3 * nt ? "thigh" : "shank",
			                    (i < 3 * nt ? i : i - 3 * nt) / 3);
	c = calloc(1, sizeof *c);
	if (!c)
		return bp_error_set(err, BP_ENOMEM, "out of memory");
	c->x = malloc((3 * n + 2 * n + 3 * nt + 1) * sizeof(double));
	c->use = malloc(n + 1);
	if (o->sta_coef) {
		c->coef = malloc((3 * BP_CHAIN_NDRV * nt + 3 * nt + 1) *
		                 sizeof(double));
		if (c->coef) {
			c->xs = c->coef + 3 * BP_CHAIN_NDRV * nt;
			memcpy(c->coef, o->sta_coef,
			       3 * BP_CHAIN_NDRV * nt * sizeof(double));
		}
	}
	if (!c->x || !c->use || (o->sta_coef && !c->coef)) {
		bp_chain_free(c);
		return bp_error_set(err, BP_ENOMEM, "out of memory");
	}
	c->s = c->x + 3 * nt;
	c->wt = c->s + 3 * ns;
	c->ws = c->wt + nt;
	c->wte = c->ws + ns;
	c->wse = c->wte + nt;
	c->wt3 = c->wse + ns;
	memcpy(c->x, x, 3 * nt * sizeof(double));
	memcpy(c->s, s, 3 * ns * sizeof(double));
	c->aniso = 0;
	for (i = 0; i < nt; i++) {
		/* The single-segment starts and the flags of the markers
		 * used take the mean of a marker's three weights. */
		const double *wc = o->wc_thigh ? o->wc_thigh + 3 * i : NULL;
		double w = o->w_thigh ? o->w_thigh[i] : 1.0;
		int j;
		for (j = 0; j < 3; j++)
			c->wt3[3 * i + j] = w * (wc ? wc[j] : 1.0);
		c->wte[i] = c->wt[i] =
		    (c->wt3[3 * i] + c->wt3[3 * i + 1] + c->wt3[3 * i + 2]) / 3;
		if (c->wt3[3 * i] != c->wt3[3 * i + 1] ||
		    c->wt3[3 * i] != c->wt3[3 * i + 2])
			c->aniso = 1;
	}
	for (i = 0; i < ns; i++) {
		c->ws[i] = o->w_shank ? o->w_shank[i] : 1.0;
		c->wse[i] = o->w_shank_cluster * c->ws[i];
	}
	c->knee = *knee;
	bp_knee_reset(&c->knee);
	c->nq = bp_knee_ndof(knee->par.model);
	c->nt = nt;
	c->ns = ns;
	c->o = *o;
	c->o.w_thigh = c->o.w_shank = c->o.wc_thigh = c->o.sta_coef = NULL;
	c->have_prev = 0;
	*cp = c;
	return BP_OK;
}

void bp_chain_free(struct bp_chain *c)
{
	if (!c)
		return;
	free(c->x);
	free(c->use);
	free(c->coef);
	free(c);
}

const struct bp_knee *bp_chain_knee(const struct bp_chain *c)
{
	return &c->knee;
}

void bp_chain_reset(struct bp_chain *c)
{
	c->have_prev = 0;
	bp_knee_reset(&c->knee);
}

/* The fewest shank markers that determine the joint's coordinates. */
static size_t min_shank(enum bp_knee_model m)
{
	return m == BP_KNEE_FREE ? 3 : m == BP_KNEE_SPHERICAL ? 2 : 1;
}

/* Mark the usable markers of one frame; BP_EST_RANGE if a coordinate is
 * beyond BP_EST_COORD_MAX (*bad, *coord say which). */
enum bp_est_status bpi_chain_mark_used(const double *y, const double *z,
                                    size_t nt, size_t ns, const double *wt,
                                    const double *ws, unsigned char *use,
                                    size_t *nut, size_t *nus, size_t *nfin,
                                    size_t *bad, double *coord)
{
	size_t i;
	*nut = *nus = *nfin = 0;
	for (i = 0; i < nt + ns; i++) {
		const double *p = i < nt ? y + 3 * i : z + 3 * (i - nt);
		double w = i < nt ? wt[i] : ws[i - nt];
		int j, fin = 1;
		for (j = 0; j < 3; j++) {
			if (fabs(p[j]) > BP_EST_COORD_MAX) {
				*bad = i;
				*coord = p[j];
				return BP_EST_RANGE;
			}
			if (isnan(p[j]))
				fin = 0;
		}
		*nfin += (size_t)fin;
		use[i] = (unsigned char)(fin && w > 0);
		if (use[i]) {
			if (i < nt)
				(*nut)++;
			else
				(*nus)++;
		}
	}
	return BP_EST_OK;
}

/* q of the static: 0, or the linkage's q0. */
static void static_q(const struct bp_knee *k, double *q)
{
	int i;
	for (i = 0; i < BP_KNEE_MAXDOF; i++)
		q[i] = 0;
	if (k->par.model == BP_KNEE_LINKAGE)
		q[0] = k->q0;
}

/* Start from single-segment fits (chain.h).  The free model's solution.
 * Returns BP_EST_OK or BP_EST_DEGENERATE. */
static enum bp_est_status start_fits(struct bp_chain *c, const double *y,
                                       const double *z, struct bp_pose *F,
                                       double *q, struct bp_pose *T)
{
	struct bp_pose Ft, Tt, Fi, Jm;
	int okf, okt;
	okf = bp_pose_svd(&Ft, c->x, y, c->wt, c->nt, NULL) == BP_OK;
	okt = bp_pose_svd(&Tt, c->s, z, c->ws, c->ns, NULL) == BP_OK;
	static_q(&c->knee, q);
	if (T)
		*T = Tt;
	if (c->knee.par.model == BP_KNEE_FREE && !(okf && okt))
		return BP_EST_DEGENERATE;
	if (okf && okt) {
		bp_pose_invert(&Fi, &Ft);
		bp_pose_compose(&Jm, &Fi, &Tt);
		if (bp_knee_project(&c->knee, &Jm, q) != BP_OK)
			static_q(&c->knee, q);
		*F = Ft;
	} else if (okf) {
		*F = Ft;
	} else if (okt) {
		/* J at the static's q is J0: F = T J0^-1. */
		bp_pose_invert(&Fi, &c->knee.J0);
		bp_pose_compose(F, &Tt, &Fi);
	} else {
		return BP_EST_DEGENERATE;
	}
	return BP_EST_OK;
}

static void result_nan(struct bp_chain_result *res)
{
	int i;
	bp_pose_set_nan(&res->femur);
	bp_pose_set_nan(&res->tibia);
	for (i = 0; i < BP_KNEE_MAXDOF; i++)
		res->q[i] = NAN;
}

void bpi_chain_drivers(const struct bp_pose *F, const double *q, double *d)
{
	d[0] = q[0];
	d[1] = atan2(-F->R[1], F->R[4]);
}

void bpi_chain_move(const double *x, size_t nt, const double *coef,
                    const double *d, const double *ref, double *xs)
{
	size_t i;
	int j, k;
	for (i = 0; i < nt; i++)
		for (j = 0; j < 3; j++) {
			double v = x[3 * i + j];
			for (k = 0; k < BP_CHAIN_NDRV; k++)
				v += coef[(i * BP_CHAIN_NDRV + (size_t)k) * 3 + (size_t)j] *
				     (d[k] - ref[k]);
			xs[3 * i + j] = v;
		}
}

void bpi_chain_fitdata(const struct bp_chain *c, const double *y,
                       const double *z, struct fitdata *d)
{
	d->nt = c->nt;
	d->ns = c->ns;
	d->x = c->coef ? c->xs : c->x;
	d->s = c->s;
	d->wt = c->wte;
	d->ws = c->wse;
	d->wt3 = c->aniso ? c->wt3 : NULL;
	d->y = y;
	d->z = z;
	d->use = c->use;
}

/* The frame's fit through the knee model from (F, q): Levenberg-Marquardt
 * (again from the static's flexion when a restarted linkage does not close
 * at the projected start; again at the solution's drivers with an
 * artifact model), F's rotation re-orthonormalised.  ne holds the last
 * accepted point's normal equations. */
static enum bp_est_status joint_fit(struct bp_chain *c,
                                    const struct fitdata *d,
                                    struct bp_pose *F, double *q,
                                    struct bp_chain_diag *dg,
                                    struct neq **ne, struct neq **tmp)
{
	const int nq = c->nq;
	enum bp_est_status st;
	int it2;
	st = bpi_chain_lm(&c->knee, nq, d, F, q, c->o.max_iter, c->o.xtol, ne,
	                  tmp, &dg->iter);
	if (st == BP_EST_DEGENERATE && dg->restart &&
	    c->knee.par.model == BP_KNEE_LINKAGE && dg->iter == 0) {
		/* The projected start may be where the linkage does not
		 * close: from the static's flexion instead. */
		static_q(&c->knee, q);
		bp_knee_reset(&c->knee);
		st = bpi_chain_lm(&c->knee, nq, d, F, q, c->o.max_iter, c->o.xtol,
		                  ne, tmp, &it2);
		dg->iter += it2;
	}
	if (st == BP_EST_OK && c->coef) {
		/* Again at the solution's own drivers. */
		double dd[BP_CHAIN_NDRV];
		bpi_chain_drivers(F, q, dd);
		bpi_chain_move(c->x, c->nt, c->coef, dd, c->o.sta_ref, c->xs);
		st = bpi_chain_lm(&c->knee, nq, d, F, q, c->o.max_iter, c->o.xtol,
		                  ne, tmp, &it2);
		dg->iter += it2;
	}
	if (st == BP_EST_OK)
		bp_reorthonormalize(F->R);
	return st;
}

enum bp_est_status bp_chain_frame(struct bp_chain *c, const double *y,
                                    const double *z,
                                    struct bp_chain_result *res, double *dist,
                                    struct bp_chain_diag *diag)
{
	struct bp_chain_diag dg;
	struct fitdata d;
	struct bp_pose F, T;
	double q[BP_KNEE_MAXDOF];
	enum bp_est_status st;
	struct neq *ne = &c->ne[0], *tmp = &c->ne[1];
	size_t i, nut, nus;
	const int nq = c->nq;
	const enum bp_knee_model m = c->knee.par.model;

	memset(&dg, 0, sizeof dg);
	dg.rms = dg.coord = dg.cost = NAN;
	result_nan(res);
	if (dist)
		for (i = 0; i < c->nt + c->ns; i++)
			dist[i] = NAN;
	st = bpi_chain_mark_used(y, z, c->nt, c->ns, c->wt, c->ws, c->use, &nut, &nus,
	               &dg.nfinite, &dg.marker, &dg.coord);
	dg.nused_thigh = nut;
	dg.nused_shank = nus;
	dg.nused = nut + nus;
	if (st == BP_EST_OK &&
	    ((nut < 3 && nus < 3) || nus < min_shank(m) ||
	     (m == BP_KNEE_FREE && nut < 3) ||
	     3 * (nut + nus) < (size_t)(6 + nq)))
		st = BP_EST_TOO_FEW;
	bpi_chain_fitdata(c, y, z, &d);
	if (st == BP_EST_OK) {
		if (!c->have_prev || m == BP_KNEE_FREE) {
			bp_knee_reset(&c->knee);
			dg.restart = 1;
			st = start_fits(c, y, z, &F, q, &T);
		} else {
			F = c->F;
			memcpy(q, c->q, sizeof q);
		}
	}
	if (st == BP_EST_OK && c->coef) {
		/* The artifact model at the start's drivers. */
		double dd[BP_CHAIN_NDRV];
		bpi_chain_drivers(&F, q, dd);
		bpi_chain_move(c->x, c->nt, c->coef, dd, c->o.sta_ref, c->xs);
	}
	if (st == BP_EST_OK && (m != BP_KNEE_FREE || c->aniso || c->coef))
		st = joint_fit(c, &d, &F, q, &dg, &ne, &tmp);
	if (st == BP_EST_OK &&
	    bpi_chain_eval(&c->knee, nq, 0, &d, &F, q, ne, 0, dist) != BP_OK)
		st = BP_EST_DEGENERATE;
	if (st == BP_EST_OK) {
		struct bp_pose J;
		dg.cost = ne->cost;
		dg.rms = ne->sw > 0 ? sqrt(ne->cost / ne->sw) : NAN;
		if (m == BP_KNEE_FREE && !c->aniso && !c->coef) {
			/* The two fits are the solution; the tibia is the
			 * shank's own fit. */
			res->tibia = T;
		} else {
			bp_knee_eval(&c->knee, q, &J, NULL, NULL);
			bp_pose_compose(&res->tibia, &F, &J);
		}
		res->femur = F;
		for (i = 0; i < (size_t)nq; i++)
			res->q[i] = q[i];
		if (dg.rms > c->o.max_rms) {
			st = BP_EST_RESIDUAL;
			result_nan(res);
		}
	} else if (dist) {
		for (i = 0; i < c->nt + c->ns; i++)
			dist[i] = NAN;
	}
	if (st == BP_EST_OK) {
		c->have_prev = 1;
		c->F = F;
		memcpy(c->q, q, sizeof q);
	} else {
		c->have_prev = 0;
		bp_knee_reset(&c->knee);
	}
	if (diag)
		*diag = dg;
	return st;
}

int bp_chain_residuals(struct bp_chain *c, const struct bp_pose *F,
                       const double *q, const double *y, const double *z,
                       double *r, double *jac)
{
	struct bp_pose J;
	struct bp_knee_deriv dv[BP_KNEE_MAXDOF];
	const int nq = c->nq, n = 6 + nq;
	size_t i, nt = c->nt, ns = c->ns, nut, nus, nfin, bad;
	double coord;
	int st;
	bpi_chain_mark_used(y, z, nt, ns, c->wt, c->ws, c->use, &nut, &nus, &nfin, &bad,
	          &coord);
	st = bp_knee_eval(&c->knee, q, &J, dv, NULL);
	for (i = 0; i < nt + ns; i++) {
		double yt[3], p[3], e[3], rl[3], b3[BP_KNEE_MAXDOF][3], col[3],
		       cl[3], s3[3], se[3];
		int a, row;
		if (st != BP_OK || !c->use[i]) {
			double v = st != BP_OK ? NAN : 0;
			for (row = 0; row < 3; row++) {
				r[3 * i + row] = v;
				for (a = 0; jac && a < n; a++)
					jac[(3 * i + row) * n + a] = v;
			}
			continue;
		}
		if (i < nt) {
			for (row = 0; row < 3; row++)
				s3[row] = sqrt(c->aniso ? c->wt3[3 * i + row]
				                        : c->wte[i]);
			bp_vec_copy(p, c->x + 3 * i);
			bpi_to_femur(yt, F, y + 3 * i);
		} else {
			s3[0] = s3[1] = s3[2] = sqrt(c->wse[i - nt]);
			shank_point(&J, dv, nq, c->s + 3 * (i - nt), p, b3);
			bpi_to_femur(yt, F, z + 3 * (i - nt));
		}
		bp_vec_sub(e, p, yt);
		for (row = 0; row < 3; row++)
			se[row] = s3[row] * e[row];
		bp_mat_vec(rl, F->R, se);
		for (row = 0; row < 3; row++)
			r[3 * i + row] = rl[row];
		if (!jac)
			continue;
		/* Femur-frame columns [-[p]x, I, b] scaled by the weights'
		 * square roots, turned into the laboratory by R; the
		 * rotation's as -[sqrt(D) e]x - sqrt(D) [yt]x, which is
		 * -sqrt(w) [p]x for a weight w on all three axes. */
		for (a = 0; a < n; a++) {
			double extra[3] = {0, 0, 0};
			if (a < 3) {
				double ea[3] = {0, 0, 0};
				ea[a] = 1;
				bp_vec_cross(col, ea, yt);
				bp_vec_cross(extra, ea, se);
			} else if (a < 6) {
				bp_vec_set(col, 0, 0, 0);
				col[a - 3] = 1;
			} else if (i >= nt) {
				bp_vec_copy(col, b3[a - 6]);
			} else {
				bp_vec_set(col, 0, 0, 0);
			}
			for (row = 0; row < 3; row++)
				col[row] = s3[row] * col[row] + extra[row];
			bp_mat_vec(cl, F->R, col);
			for (row = 0; row < 3; row++)
				jac[(3 * i + row) * n + a] = cl[row];
		}
	}
	return st;
}

