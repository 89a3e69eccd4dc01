/*
 * pose.c - bone pose estimators (pose.h): the paper's geometric frame, the
 * SVD least-squares rigid fit, and the point cluster technique with unit
 * (PCTu) and adjusted (PCTa) masses.  The 3x3 decompositions are those of
 * linalg.h (Jacobi, or LAPACK dgesvd and dsyev), NLopt does the PCTa mass
 * adjustment.
 */
#include "bonepose/error.h"
#include "bonepose/estimate.h"
#include "bonepose/geom.h"
#include "linalg.h"
#include "pose.h"

#include <math.h>
#include <nlopt.h>
#include <stdlib.h>
#include <string.h>

static int finite3(const double *p)
{
	return isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]);
}

/* Is the weighted scatter S (row-major 3x3, positive semidefinite) that
 * of (near-)collinear or coincident points? */
static int scatter_degenerate(const double S[9], enum bp_linalg la)
{
	double w[3], tr, e2;
	/* A quick accept without the eigenvalues w1 >= w2 >= w3 >= 0:
	 * e2 = sum of the principal 2x2 minors = w1 w2 + w1 w3 + w2 w3
	 * <= 3 w1 w2 and tr = w1 + w2 + w3 >= w1, so w2 / w1 >= e2 / (3 tr^2).
	 * Well above the threshold (100 times, for the cancellation in e2)
	 * the points are certainly not collinear; else decide exactly. */
	tr = S[0] + S[4] + S[8];
	e2 = (S[0] * S[4] - S[1] * S[3]) + (S[0] * S[8] - S[2] * S[6]) +
	     (S[4] * S[8] - S[5] * S[7]);
	if (tr > 0 && isfinite(tr) && isfinite(e2) &&
	    e2 >= 300 * BP_POSE_COLLINEAR * BP_POSE_COLLINEAR * tr * tr)
		return 0;
	if (bp_sym3_eig_by(la, S, w, NULL) != BP_OK)
		return 1;
	/* w ascending: w[2] the largest; compare singular values sqrt(w). */
	if (!(w[2] > 0))
		return 1;
	return !(sqrt(fmax(w[1], 0) / w[2]) >= BP_POSE_COLLINEAR);
}

/* ---- geometric ------------------------------------------------------- */

int bp_pose_geometric(struct bp_pose *P, const double a[3], const double b[3],
                      const double c[3], const double d[3], int *side)
{
	double o[3], bc[3], bd[3], nrm[3], ya[3], y[3], z[3], x[3];
	double ln, ly, lz, sc;
	int s;
	if (!finite3(a) || !finite3(b) || !finite3(c) || !finite3(d)) {
		bp_pose_set_nan(P);
		return BP_EINVAL;
	}
	bp_vec_add(o, b, c);
	bp_vec_scale(o, o, 0.5);
	bp_vec_sub(bc, c, b);
	bp_vec_sub(bd, d, b);
	bp_vec_cross(nrm, bc, bd);
	ln = bp_vec_normalize(nrm);
	sc = bp_vec_norm(bc) * bp_vec_norm(bd);
	/* As for the SVD (BP_POSE_COLLINEAR): b, c and d within 1e-4 rad of
	 * one line leave the plane's normal to the noise. */
	if (!(ln > BP_POSE_COLLINEAR * sc)) {
		bp_pose_set_nan(P);
		return BP_EDEGEN;
	}
	bp_vec_sub(ya, a, o);
	bp_vec_axpy(y, ya, -bp_vec_dot(ya, nrm), nrm);
	ly = bp_vec_normalize(y);
	if (!(ly > BP_POSE_COLLINEAR * bp_vec_norm(ya))) {
		bp_pose_set_nan(P);
		return BP_EDEGEN;
	}
	bp_vec_cross(z, nrm, y);
	lz = bp_vec_normalize(z);
	if (!(lz > 0.5)) { /* n and y are orthonormal: |n x y| = 1 */
		bp_pose_set_nan(P);
		return BP_EDEGEN;
	}
	/* The sign of Z: the convention's test, unless the caller fixed it
	 * (at calibration) relative to the orientation of b, c, d.  The test
	 * needs c - b off the Y axis: along it, Z's direction (and X's) would
	 * be the rounding's choice. */
	if (side && *side) {
		s = *side > 0 ? 1 : -1;
	} else {
		if (!(fabs(bp_vec_dot(z, bc)) >
		      BP_POSE_COLLINEAR * bp_vec_norm(bc))) {
			bp_pose_set_nan(P);
			return BP_EDEGEN;
		}
		s = bp_vec_dot(z, bc) < 0 ? -1 : 1;
	}
	if (side && !*side)
		*side = s;
	bp_vec_scale(z, z, s);
	bp_vec_cross(x, y, z);
	bp_mat_set_cols(P->R, x, y, z);
	bp_vec_copy(P->o, o);
	return BP_OK;
}

/* ---- SVD ------------------------------------------------------------- */

int bp_pose_svd(struct bp_pose *P, const double *x, const double *y,
                const double *w, size_t n, struct bp_svd_info *info)
{
	return bpi_pose_svd(P, x, y, w, n, BP_LINALG_NATIVE, info);
}

int bpi_pose_svd(struct bp_pose *P, const double *x, const double *y,
                 const double *w, size_t n, enum bp_linalg la,
                 struct bp_svd_info *info)
{
	double xm[3] = {0, 0, 0}, ym[3] = {0, 0, 0}, sw = 0;
	double C[9] = {0}, Sx[9] = {0}, Sy[9] = {0};
	double s[3], Um[9], Vm[9], R[9], ssq = 0;
	int i, j, k;
	size_t q, nused = 0;
	struct bp_svd_info dummy;
	/* Which points are in the fit, when there are few enough to keep. */
	unsigned char use[64];
	const int keep = n <= sizeof use;
#define BP_USED_(q)                                                          \
	(keep ? use[q]                                                       \
	      : ((w ? w[q] : 1.0) != 0 && finite3(x + 3 * (q)) &&            \
	         finite3(y + 3 * (q))))
	if (!info)
		info = &dummy;
	memset(info, 0, sizeof *info);
	info->rms = NAN;
	bp_pose_set_nan(P);
	for (q = 0; q < n; q++) {
		double wq = w ? w[q] : 1.0;
		int u;
		if (!(wq >= 0) || !isfinite(wq))
			return BP_EINVAL;
		u = wq != 0 && finite3(x + 3 * q) && finite3(y + 3 * q);
		if (keep)
			use[q] = (unsigned char)u;
		if (!u)
			continue;
		for (i = 0; i < 3; i++) {
			xm[i] += wq * x[3 * q + i];
			ym[i] += wq * y[3 * q + i];
		}
		sw += wq;
		nused++;
	}
	info->nused = nused;
	if (nused < 3)
		return BP_EDEGEN;
	for (i = 0; i < 3; i++) {
		xm[i] /= sw;
		ym[i] /= sw;
	}
	for (q = 0; q < n; q++) {
		double wq = w ? w[q] : 1.0, dx[3], dy[3];
		if (!BP_USED_(q))
			continue;
		for (i = 0; i < 3; i++) {
			dx[i] = x[3 * q + i] - xm[i];
			dy[i] = y[3 * q + i] - ym[i];
		}
		for (i = 0; i < 3; i++)
			for (j = 0; j < 3; j++) {
				C[3 * i + j] += wq * dy[i] * dx[j];
				Sx[3 * i + j] += wq * dx[i] * dx[j];
				Sy[3 * i + j] += wq * dy[i] * dy[j];
			}
	}
	if (scatter_degenerate(Sx, la) || scatter_degenerate(Sy, la))
		return BP_EDEGEN;
	if (bp_svd3_by(la, C, Um, s, Vm) != BP_OK)
		return BP_ENOCONV;
	for (i = 0; i < 3; i++)
		info->s[i] = s[i];
	{
		/* d = det(U V^T) = det(U) det(V), each +-1. */
		double dd = bp_mat_det(Um) * bp_mat_det(Vm) < 0 ? -1.0 : 1.0;
		info->reflection = dd < 0;
		for (i = 0; i < 3; i++)
			for (j = 0; j < 3; j++) {
				double acc = 0;
				for (k = 0; k < 3; k++)
					acc += Um[3 * i + k] * (k == 2 ? dd : 1.0) *
					       Vm[3 * j + k];
				R[3 * i + j] = acc;
			}
	}
	memcpy(P->R, R, sizeof R);
	{
		double Rx[3];
		bp_mat_vec(Rx, R, xm);
		bp_vec_sub(P->o, ym, Rx);
	}
	for (q = 0; q < n; q++) {
		double wq = w ? w[q] : 1.0, e[3];
		const double *xq = x + 3 * q;
		if (!BP_USED_(q))
			continue;
		/* e = y - (R x + o), as bp_pose_apply() computes it */
		for (i = 0; i < 3; i++)
			e[i] = y[3 * q + i] -
			       ((R[3 * i] * xq[0] + R[3 * i + 1] * xq[1] +
			         R[3 * i + 2] * xq[2]) + P->o[i]);
		ssq += wq * (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
	}
#undef BP_USED_
	info->rms = sqrt(ssq / sw);
	return BP_OK;
}

/* ---- point cluster technique ----------------------------------------- */

int bp_pct_tensor(double I[9], double c[3], const double *p, const double *m,
                  size_t n)
{
	double M = 0, S[9] = {0}, tr;
	size_t q;
	int i, j;
	c[0] = c[1] = c[2] = 0;
	for (q = 0; q < n; q++) {
		double mq = m ? m[q] : 1.0;
		if (!finite3(p + 3 * q) || !(mq >= 0) || !isfinite(mq))
			return BP_EINVAL;
		for (i = 0; i < 3; i++)
			c[i] += mq * p[3 * q + i];
		M += mq;
	}
	if (!(M > 0))
		return BP_EINVAL;
	for (i = 0; i < 3; i++)
		c[i] /= M;
	for (q = 0; q < n; q++) {
		double mq = m ? m[q] : 1.0, r[3];
		bp_vec_sub(r, p + 3 * q, c);
		for (i = 0; i < 3; i++)
			for (j = 0; j < 3; j++)
				S[3 * i + j] += mq * r[i] * r[j];
	}
	/* I = tr(S) E - S (S = sum m r r^T, the scatter). */
	tr = S[0] + S[4] + S[8];
	for (i = 0; i < 9; i++)
		I[i] = -S[i];
	I[0] += tr;
	I[4] += tr;
	I[8] += tr;
	return BP_OK;
}

double bp_pct_lambda(const double *p, const double *m, size_t n)
{
	double I[9], c[3], L = 0;
	int i;
	if (bp_pct_tensor(I, c, p, m, n) != BP_OK)
		return NAN;
	for (i = 0; i < 9; i++)
		L += I[i] * I[i];
	return L;
}

/* Third moment of the points about c along e. */
static double third_moment(const double *p, const double *m, size_t n,
                           const double c[3], const double e[3])
{
	double t = 0;
	size_t q;
	for (q = 0; q < n; q++) {
		double r[3], d;
		bp_vec_sub(r, p + 3 * q, c);
		d = bp_vec_dot(r, e);
		t += (m ? m[q] : 1.0) * d * d * d;
	}
	return t;
}

int bp_pct_frame(struct bp_pose *P, const double *p, const double *m,
                 size_t n, const struct bp_pose *prev,
                 struct bp_pct_info *info)
{
	return bpi_pct_frame(P, p, m, n, prev, BP_LINALG_NATIVE, info);
}

int bpi_pct_frame(struct bp_pose *P, const double *p, const double *m,
                  size_t n, const struct bp_pose *prev, enum bp_linalg la,
                  struct bp_pct_info *info)
{
	double I[9], c[3], lam[3], V[9], S[9], tr, ax[3][3], out[3][3], ol[3];
	int st, i, j, perm[3] = {0, 1, 2};
	struct bp_pct_info dummy;
	if (!info)
		info = &dummy;
	memset(info, 0, sizeof *info);
	info->lambda[0] = info->lambda[1] = info->lambda[2] = NAN;
	bp_pose_set_nan(P);
	st = bp_pct_tensor(I, c, p, m, n);
	if (st != BP_OK)
		return st;
	/* Collinear or coincident points: the scatter has rank < 2. */
	tr = (I[0] + I[4] + I[8]) / 2;
	for (i = 0; i < 9; i++)
		S[i] = -I[i];
	S[0] += tr;
	S[4] += tr;
	S[8] += tr;
	if (scatter_degenerate(S, la))
		return BP_EDEGEN;
	if (bp_sym3_eig_by(la, I, lam, V) != BP_OK)
		return BP_ENOCONV;
	/* Two equal principal moments (a symmetric cluster): the axes in
	 * their plane are any pair, chosen by rounding, not by the data. */
	if (!(lam[1] - lam[0] > BP_PCT_REPEATED * lam[2]) ||
	    !(lam[2] - lam[1] > BP_PCT_REPEATED * lam[2])) {
		info->lambda[0] = lam[0];
		info->lambda[1] = lam[1];
		info->lambda[2] = lam[2];
		info->close = 1;
		return BP_EDEGEN;
	}
	for (j = 0; j < 3; j++)
		bp_mat_col(ax[j], V, j);
	if (!prev || !isfinite(prev->R[0])) {
		for (j = 0; j < 2; j++)
			if (third_moment(p, m, n, c, ax[j]) < 0)
				bp_vec_scale(ax[j], ax[j], -1);
		bp_vec_cross(ax[2], ax[0], ax[1]);
		for (j = 0; j < 3; j++) {
			bp_vec_copy(out[j], ax[j]);
			ol[j] = lam[j];
		}
	} else {
		static const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
		                                {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
		double pa[3][3], best = -1, dots[3], mind = 2;
		int k, b = 0, weak = 0;
		for (j = 0; j < 3; j++)
			bp_mat_col(pa[j], prev->R, j);
		for (k = 0; k < 6; k++) {
			double sc = 0;
			for (j = 0; j < 3; j++)
				sc += fabs(bp_vec_dot(pa[j], ax[perms[k][j]]));
			if (sc > best) {
				best = sc;
				b = k;
			}
		}
		for (j = 0; j < 3; j++) {
			perm[j] = perms[b][j];
			bp_vec_copy(out[j], ax[perm[j]]);
			ol[j] = lam[perm[j]];
			dots[j] = bp_vec_dot(pa[j], out[j]);
			if (dots[j] < 0) {
				bp_vec_scale(out[j], out[j], -1);
				dots[j] = -dots[j];
				info->flipped++;
			}
			if (dots[j] < mind) {
				mind = dots[j];
				weak = j;
			}
		}
		{
			double Rt[9];
			bp_mat_set_cols(Rt, out[0], out[1], out[2]);
			if (bp_mat_det(Rt) < 0)
				bp_vec_scale(out[weak], out[weak], -1);
		}
		info->swapped = b != 0;
	}
	bp_mat_set_cols(P->R, out[0], out[1], out[2]);
	bp_vec_copy(P->o, c);
	for (j = 0; j < 3; j++)
		info->lambda[j] = ol[j];
	/* lam ascending. */
	info->close = (lam[0] > 0 ? lam[1] / lam[0] < BP_PCT_CLOSE : 1) ||
	              lam[2] / lam[1] < BP_PCT_CLOSE;
	return BP_OK;
}

/* ---- PCTa ------------------------------------------------------------ */

void bp_pcta_opts_default(struct bp_pcta_opts *o)
{
	o->mmin = 0.1;
	o->mmax = 10;
	o->tol = 1e-9;
	o->maxeval = 500;
	o->warm = 0;
}

struct pcta_ctx {
	const double *p;
	size_t n;
	double lambda0;
	int nevals;
};

/* f(m) = (Lambda(m) / Lambda0 - 1)^2 and its gradient. */
static double pcta_obj(unsigned n, const double *m, double *grad, void *data)
{
	struct pcta_ctx *ctx = data;
	double I[9], c[3], L = 0, e;
	unsigned q;
	int i;
	ctx->nevals++;
	if (bp_pct_tensor(I, c, ctx->p, m, n) != BP_OK) {
		if (grad)
			for (q = 0; q < n; q++)
				grad[q] = 0;
		return HUGE_VAL;
	}
	for (i = 0; i < 9; i++)
		L += I[i] * I[i];
	e = L / ctx->lambda0 - 1;
	if (grad) {
		for (q = 0; q < n; q++) {
			/* dLambda/dm_q = 2 <I, |r|^2 E - r r^T> */
			double r[3], r2, dot;
			bp_vec_sub(r, ctx->p + 3 * q, c);
			r2 = bp_vec_dot(r, r);
			dot = r2 * (I[0] + I[4] + I[8]);
			for (i = 0; i < 9; i++)
				dot -= I[i] * r[i / 3] * r[i % 3];
			grad[q] = 2 * e * 2 * dot / ctx->lambda0;
		}
	}
	return e * e;
}

/* The equality constraint sum m - n = 0. */
static double pcta_total(unsigned n, const double *m, double *grad,
                         void *data)
{
	double s = 0;
	unsigned q;
	(void)data;
	for (q = 0; q < n; q++) {
		s += m[q];
		if (grad)
			grad[q] = 1;
	}
	return s - (double)n;
}

static void unit_masses(double *m, size_t n)
{
	size_t q;
	for (q = 0; q < n; q++)
		m[q] = 1.0;
}

int bp_pcta_masses(double *m, const double *p, size_t n, double lambda0,
                   const struct bp_pcta_opts *opts, struct bp_pcta_info *info)
{
	struct bp_pcta_opts def;
	struct pcta_ctx ctx;
	struct bp_pcta_info dummy;
	nlopt_opt opt;
	double *lb, *ub, fmin = 0, L;
	nlopt_result res;
	size_t q;
	if (!info)
		info = &dummy;
	info->resid = NAN;
	info->nevals = 0;
	info->nlopt_status = 0;
	if (!opts) {
		bp_pcta_opts_default(&def);
		opts = &def;
	}
	if (opts->warm) {
		/* The start given, clamped into the bounds; unit masses if any
		 * is not a number. */
		for (q = 0; q < n && isfinite(m[q]); q++)
			;
		if (q < n)
			unit_masses(m, n);
		for (q = 0; q < n; q++)
			m[q] = m[q] < opts->mmin ? opts->mmin
			       : m[q] > opts->mmax ? opts->mmax : m[q];
	} else {
		unit_masses(m, n);
	}
	if (n < 2 || !(lambda0 > 0) || !isfinite(lambda0))
		return BP_EINVAL;
	for (q = 0; q < n; q++)
		if (!finite3(p + 3 * q))
			return BP_EINVAL;
	ctx.p = p;
	ctx.n = n;
	ctx.lambda0 = lambda0;
	ctx.nevals = 0;
	/* The start may already solve the problem (a rigid cluster). */
	L = bp_pct_lambda(p, m, n);
	if (fabs(L / lambda0 - 1) <= opts->tol) {
		info->resid = L / lambda0 - 1;
		info->nlopt_status = NLOPT_SUCCESS;
		return BP_OK;
	}
	opt = nlopt_create(NLOPT_LD_SLSQP, (unsigned)n);
	lb = malloc(2 * n * sizeof *lb);
	if (!opt || !lb) {
		if (opt)
			nlopt_destroy(opt);
		free(lb);
		return BP_ENOMEM;
	}
	ub = lb + n;
	for (q = 0; q < n; q++) {
		lb[q] = opts->mmin;
		ub[q] = opts->mmax;
	}
	nlopt_set_lower_bounds(opt, lb);
	nlopt_set_upper_bounds(opt, ub);
	nlopt_set_min_objective(opt, pcta_obj, &ctx);
	nlopt_add_equality_constraint(opt, pcta_total, NULL, 1e-12 * (double)n);
	/* Stop as soon as the relative residual is within tol: f = resid^2. */
	nlopt_set_stopval(opt, 0.25 * opts->tol * opts->tol);
	nlopt_set_xtol_rel(opt, 1e-12);
	nlopt_set_maxeval(opt, opts->maxeval);
	nlopt_set_initial_step1(opt, 0.05);
	res = nlopt_optimize(opt, m, &fmin);
	info->nlopt_status = (int)res;
	info->nevals = ctx.nevals;
	nlopt_destroy(opt);
	free(lb);
	L = bp_pct_lambda(p, m, n);
	info->resid = L / lambda0 - 1;
	if (!isfinite(L) || res < 0 || !(fabs(info->resid) <= opts->tol))
		return BP_ENOCONV;
	return BP_OK;
}

const char *bp_pcta_status_str(int nlopt_status)
{
	const char *s = nlopt_result_to_string((nlopt_result)nlopt_status);
	return s ? s : "unknown NLopt result";
}
