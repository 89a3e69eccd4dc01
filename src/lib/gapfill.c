/*
 * gapfill.c - gap filling of marker trajectories (gapfill.h): finding the
 * runs of missing samples, filling them by linear interpolation or by a
 * natural cubic spline (GSL) through the valid samples around them, and
 * the rigid-body fill of a cluster marker from its donors with the SVD
 * rigid fit of pose.h.
 */
#include "bonepose/error.h"
#include "gapfill.h"
#include "bonepose/geom.h"
#include "pose.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Is sample i of the trajectory seen (all dim values finite)? */
static int seen(const double *x, size_t i, size_t stride, size_t dim)
{
	size_t k;
	for (k = 0; k < dim; k++)
		if (!isfinite(x[i * stride + k]))
			return 0;
	return 1;
}

size_t bp_gapfill_find(const double *x, size_t m, size_t stride, size_t dim,
                       struct bp_gap *gaps, size_t cap)
{
	size_t i = 0, n = 0;
	if (!x || dim == 0 || stride < dim)
		return 0;
	while (i < m) {
		size_t j;
		if (seen(x, i, stride, dim)) {
			i++;
			continue;
		}
		for (j = i + 1; j < m && !seen(x, j, stride, dim); j++)
			;
		if (n < cap && gaps) {
			gaps[n].start = i;
			gaps[n].len = j - i;
		}
		n++;
		i = j;
	}
	return n;
}

void bp_gapfill_opts_default(struct bp_gapfill_opts *o)
{
	o->method = BP_GAPFILL_SPLINE;
	o->maxlen = 10;
	o->window = 10;
}

/* Set every value of samples g.start .. g.start + g.len - 1 to NaN. */
static void blank(double *x, const struct bp_gap *g, size_t stride,
                  size_t dim)
{
	size_t i, k;
	for (i = g->start; i < g->start + g->len; i++)
		for (k = 0; k < dim; k++)
			x[i * stride + k] = NAN;
}

static void fill_linear(double *x, const struct bp_gap *g, size_t stride,
                        size_t dim)
{
	size_t a = g->start - 1, b = g->start + g->len, i, k;
	for (i = g->start; i < b; i++) {
		double s = (double)(i - a) / (double)(b - a);
		for (k = 0; k < dim; k++) {
			double xa = x[a * stride + k], xb = x[b * stride + k];
			x[i * stride + k] = xa + s * (xb - xa);
		}
	}
}

/*
 * The spline through nl samples before the gap and nr after it (abscissae
 * t, nl + nr of them, work array y of the same size), each coordinate in
 * turn.  Returns BP_OK or BP_ENOMEM.
 */
static int fill_spline(double *x, const struct bp_gap *g, size_t stride,
                       size_t dim, size_t nl, size_t nr, double *t,
                       double *y)
{
	size_t n = nl + nr, j, i, k, a = g->start - nl;
	gsl_interp *sp = gsl_interp_alloc(gsl_interp_cspline, n);
	if (!sp)
		return BP_ENOMEM;
	for (j = 0; j < nl; j++)
		t[j] = (double)(a + j);
	for (j = 0; j < nr; j++)
		t[nl + j] = (double)(g->start + g->len + j);
	for (k = 0; k < dim; k++) {
		for (j = 0; j < n; j++)
			y[j] = x[(size_t)t[j] * stride + k];
		/* The abscissae increase strictly and n >= 4: GSL cannot fail. */
		gsl_interp_init(sp, t, y, n);
		for (i = g->start; i < g->start + g->len; i++)
			x[i * stride + k] = gsl_interp_eval(sp, t, y, (double)i, NULL);
	}
	gsl_interp_free(sp);
	return BP_OK;
}

int bp_gapfill_fill(double *x, size_t m, size_t stride, size_t dim,
                    const struct bp_gapfill_opts *opts,
                    struct bp_gapfill_diag *diag)
{
	struct bp_gapfill_opts o;
	struct bp_gapfill_diag d;
	struct bp_gap *gaps = NULL;
	double *t = NULL, *y = NULL;
	size_t ng, q;
	int st = BP_OK;

	memset(&d, 0, sizeof d);
	if (diag)
		*diag = d;
	if (opts)
		o = *opts;
	else
		bp_gapfill_opts_default(&o);
	if ((!x && m > 0) || dim == 0 || stride < dim || o.maxlen == 0 ||
	    (o.method != BP_GAPFILL_LINEAR && o.method != BP_GAPFILL_SPLINE) ||
	    (o.method == BP_GAPFILL_SPLINE && o.window < 2))
		return BP_EINVAL;
	if (m == 0)
		return BP_OK;
	ng = bp_gapfill_find(x, m, stride, dim, NULL, 0);
	if (ng == 0)
		return BP_OK;
	gaps = malloc(ng * sizeof *gaps);
	if (o.method == BP_GAPFILL_SPLINE) {
		/* No more than m samples around any gap. */
		size_t w = o.window < m ? o.window : m;
		t = malloc(2 * w * sizeof *t);
		y = malloc(2 * w * sizeof *y);
	}
	if (!gaps || (o.method == BP_GAPFILL_SPLINE && (!t || !y))) {
		st = BP_ENOMEM;
		goto done;
	}
	bp_gapfill_find(x, m, stride, dim, gaps, ng);
	d.gaps = ng;
	/* Gaps in order: the samples between gap q and its neighbours are
	 * original data whatever was filled before. */
	for (q = 0; q < ng; q++) {
		const struct bp_gap *g = &gaps[q];
		size_t end = g->start + g->len, nl, nr, lo, hi;
		if (g->start == 0 || end == m) {
			blank(x, g, stride, dim);
			d.left_edge++;
			d.samples_left += g->len;
			continue;
		}
		if (g->len > o.maxlen) {
			blank(x, g, stride, dim);
			d.left_long++;
			d.samples_left += g->len;
			continue;
		}
		/* The valid run before the gap starts after the previous gap,
		 * the one after it ends at the next gap. */
		lo = q > 0 ? gaps[q - 1].start + gaps[q - 1].len : 0;
		hi = q + 1 < ng ? gaps[q + 1].start : m;
		nl = g->start - lo;
		nr = hi - end;
		if (o.method == BP_GAPFILL_SPLINE && nl >= 2 && nr >= 2) {
			if (nl > o.window)
				nl = o.window;
			if (nr > o.window)
				nr = o.window;
			st = fill_spline(x, g, stride, dim, nl, nr, t, y);
			if (st != BP_OK)
				goto done;
			d.filled_spline++;
		} else {
			if (o.method == BP_GAPFILL_SPLINE)
				d.spline_fallback++;
			fill_linear(x, g, stride, dim);
			d.filled_linear++;
		}
		d.samples_filled += g->len;
	}
done:
	free(gaps);
	free(t);
	free(y);
	if (diag)
		*diag = d;
	return st;
}

/* ---- rigid-body fill --------------------------------------------------- */

void bp_rigid_opts_default(struct bp_rigid_opts *o)
{
	o->maxlen = BP_GAPFILL_NOLIMIT;
	o->nref = 10;
}

/* Work memory of the rigid fill. */
struct rigid_work {
	const double *const *donors;
	size_t nd, stride;
	double *X;      /* the cluster configuration, nd x 3 */
	double *Xs;     /* its running sums, nd x 3 */
	size_t *cnt;    /* donors' counts in the sums */
	double *Y;      /* the donors of one frame, nd x 3 */
	size_t *ctx;    /* context frames, up to 2 nref */
	int *side;      /* 0 before the gap, 1 after */
	struct bp_pose *P; /* their poses */
	int *ok;        /* 1 if the pose was fitted */
};

/* Gather the donors of frame f into w->Y (NaN for those not seen);
 * returns how many are seen. */
static size_t gather(struct rigid_work *w, size_t f)
{
	size_t j, k, n = 0;
	for (j = 0; j < w->nd; j++) {
		const double *p = w->donors[j] + f * w->stride;
		int ok = isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]);
		for (k = 0; k < 3; k++)
			w->Y[3 * j + k] = ok ? p[k] : NAN;
		n += (size_t)ok;
	}
	return n;
}

/* Fit the pose of frame f's donors to w->X; 1 on success. */
static int fit_frame(struct rigid_work *w, size_t f, struct bp_pose *P)
{
	if (gather(w, f) < 3)
		return 0;
	return bp_pose_svd(P, w->X, w->Y, NULL, w->nd, NULL) == BP_OK;
}

/* The cluster's poses in the nc context frames: against the reference
 * configuration (that of context frame best), then against the mean
 * configuration of the donors in those frames, into w->P and w->ok. */
static void context_poses(struct rigid_work *w, size_t nc, size_t best)
{
	size_t c, j, k;
	gather(w, w->ctx[best]);
	memcpy(w->X, w->Y, 3 * w->nd * sizeof *w->X);
	for (c = 0; c < nc; c++)
		w->ok[c] = fit_frame(w, w->ctx[c], &w->P[c]);
	memset(w->Xs, 0, 3 * w->nd * sizeof *w->Xs);
	memset(w->cnt, 0, w->nd * sizeof *w->cnt);
	for (c = 0; c < nc; c++) {
		if (!w->ok[c])
			continue;
		gather(w, w->ctx[c]);
		for (j = 0; j < w->nd; j++) {
			double l[3];
			if (!isfinite(w->Y[3 * j]))
				continue;
			bp_pose_apply_inv(l, &w->P[c], w->Y + 3 * j);
			for (k = 0; k < 3; k++)
				w->Xs[3 * j + k] += l[k];
			w->cnt[j]++;
		}
	}
	for (j = 0; j < w->nd; j++)
		for (k = 0; k < 3; k++)
			w->X[3 * j + k] = w->cnt[j] ?
			                  w->Xs[3 * j + k] / (double)w->cnt[j] : NAN;
	for (c = 0; c < nc; c++)
		if (w->ok[c])
			w->ok[c] = fit_frame(w, w->ctx[c], &w->P[c]);
}

/*
 * One gap of the target: returns the number of frames filled, or
 * (size_t)-1 when the gap has no usable context; *spread receives the
 * RMS spread of the target's cluster coordinates in the context.
 */
static size_t rigid_gap(double *target, const struct bp_gap *g, size_t lo,
                        size_t hi, size_t nref, struct rigid_work *w,
                        double *spread)
{
	size_t nc = 0, c, k, i, n, best = 0, bestn = 0, nfill = 0;
	size_t end = g->start + g->len, nb = 0, na = 0, nq = 0;
	double qb[3] = {0, 0, 0}, qa[3] = {0, 0, 0}, ss = 0, tb = 0, ta = 0;
	const size_t st = w->stride;

	/* Context: up to nref seen frames on each side, within [lo, hi),
	 * nearest the gap first. */
	for (i = g->start, n = 0; i > lo && n < nref; i--, n++) {
		w->ctx[nc] = i - 1;
		w->side[nc++] = 0;
	}
	for (i = end, n = 0; i < hi && n < nref; i++, n++) {
		w->ctx[nc] = i;
		w->side[nc++] = 1;
	}
	/* The reference configuration: the context frame seeing the most
	 * donors (the first such, nearest the gap before it). */
	for (c = 0; c < nc; c++) {
		n = gather(w, w->ctx[c]);
		if (n > bestn) {
			bestn = n;
			best = c;
		}
	}
	if (bestn < 3)
		return (size_t)-1;
	context_poses(w, nc, best);
	/* The target in the cluster frame, before and after the gap. */
	for (c = 0; c < nc; c++) {
		double l[3];
		if (!w->ok[c])
			continue;
		bp_pose_apply_inv(l, &w->P[c], target + w->ctx[c] * st);
		for (k = 0; k < 3; k++) {
			if (w->side[c])
				qa[k] += l[k];
			else
				qb[k] += l[k];
		}
		if (w->side[c]) {
			ta += (double)w->ctx[c];
			na++;
		} else {
			tb += (double)w->ctx[c];
			nb++;
		}
	}
	if (nb + na == 0)
		return (size_t)-1;
	for (k = 0; k < 3; k++) {
		qb[k] = nb ? qb[k] / (double)nb : 0;
		qa[k] = na ? qa[k] / (double)na : 0;
	}
	tb = nb ? tb / (double)nb : 0;
	ta = na ? ta / (double)na : 0;
	if (!nb) {
		memcpy(qb, qa, sizeof qb);
		tb = ta - 1;
	}
	if (!na) {
		memcpy(qa, qb, sizeof qa);
		ta = tb + 1;
	}
	/* The spread about each side's mean. */
	for (c = 0; c < nc; c++) {
		double l[3];
		const double *q = w->side[c] ? qa : qb;
		if (!w->ok[c])
			continue;
		bp_pose_apply_inv(l, &w->P[c], target + w->ctx[c] * st);
		for (k = 0; k < 3; k++)
			ss += (l[k] - q[k]) * (l[k] - q[k]);
		nq++;
	}
	*spread = sqrt(ss / (double)nq);
	/* Carry the target through the gap. */
	for (i = g->start; i < end; i++) {
		struct bp_pose P;
		double q[3], s;
		if (!fit_frame(w, i, &P)) {
			for (k = 0; k < 3; k++)
				target[i * st + k] = NAN;
			continue;
		}
		/* The gap lies between the two context means: tb < i < ta. */
		s = ((double)i - tb) / (ta - tb);
		for (k = 0; k < 3; k++)
			q[k] = (1 - s) * qb[k] + s * qa[k];
		bp_pose_apply(target + i * st, &P, q);
		nfill++;
	}
	return nfill;
}

int bp_gapfill_rigid(double *target, const double *const *donors,
                     size_t ndonors, size_t m, size_t stride,
                     const struct bp_rigid_opts *opts,
                     struct bp_rigid_diag *diag)
{
	struct bp_rigid_opts o;
	struct bp_rigid_diag d;
	struct rigid_work w;
	struct bp_gap *gaps = NULL;
	size_t ng, q, j, nc;
	int st = BP_OK;

	memset(&d, 0, sizeof d);
	d.spread = NAN;
	if (diag)
		*diag = d;
	if (opts)
		o = *opts;
	else
		bp_rigid_opts_default(&o);
	if ((!target && m > 0) || !donors || ndonors < 3 || stride < 3 ||
	    o.maxlen == 0 || o.nref == 0)
		return BP_EINVAL;
	for (j = 0; j < ndonors; j++)
		if (!donors[j] || donors[j] == target)
			return BP_EINVAL;
	if (m == 0)
		return BP_OK;
	ng = bp_gapfill_find(target, m, stride, 3, NULL, 0);
	if (ng == 0)
		return BP_OK;
	nc = 2 * (o.nref < m ? o.nref : m);
	memset(&w, 0, sizeof w);
	w.donors = donors;
	w.nd = ndonors;
	w.stride = stride;
	gaps = malloc(ng * sizeof *gaps);
	w.X = malloc(3 * ndonors * sizeof *w.X);
	w.Xs = malloc(3 * ndonors * sizeof *w.Xs);
	w.Y = malloc(3 * ndonors * sizeof *w.Y);
	w.cnt = malloc(ndonors * sizeof *w.cnt);
	w.ctx = malloc(nc * sizeof *w.ctx);
	w.side = malloc(nc * sizeof *w.side);
	w.ok = malloc(nc * sizeof *w.ok);
	w.P = malloc(nc * sizeof *w.P);
	if (!gaps || !w.X || !w.Xs || !w.Y || !w.cnt || !w.ctx || !w.side ||
	    !w.ok || !w.P) {
		st = BP_ENOMEM;
		goto done;
	}
	bp_gapfill_find(target, m, stride, 3, gaps, ng);
	d.gaps = ng;
	for (q = 0; q < ng; q++) {
		const struct bp_gap *g = &gaps[q];
		size_t lo = q > 0 ? gaps[q - 1].start + gaps[q - 1].len : 0;
		size_t hi = q + 1 < ng ? gaps[q + 1].start : m, n;
		double spread = NAN;
		if (g->len > o.maxlen) {
			blank(target, g, stride, 3);
			d.gaps_long++;
			continue;
		}
		n = rigid_gap(target, g, lo, hi, o.nref, &w, &spread);
		if (n == (size_t)-1) {
			blank(target, g, stride, 3);
			d.gaps_nocontext++;
			continue;
		}
		d.frames_filled += n;
		d.frames_nodonors += g->len - n;
		if (n == g->len)
			d.gaps_filled++;
		else if (n > 0)
			d.gaps_partial++;
		if (n > 0)
			d.spread = isnan(d.spread) ? spread : fmax(d.spread, spread);
	}
done:
	free(gaps);
	free(w.X);
	free(w.Xs);
	free(w.Y);
	free(w.cnt);
	free(w.ctx);
	free(w.side);
	free(w.ok);
	free(w.P);
	if (diag)
		*diag = d;
	return st;
}
