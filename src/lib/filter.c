/*
 * filter.c - zero-lag Butterworth low-pass filtering (filter.h): the
 * bilinear-transform design with pre-warping and Winter's double-pass
 * correction, realised as second-order sections; the forward-backward
 * pass over each gap-free run with odd reflection at its ends and
 * steady-state starts; and Winter's residual analysis.
 */
#include "bonepose/error.h"
#include "filter.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

static int designed(const struct bp_butter *f)
{
	return f && f->order >= 1 && f->order <= BP_FILTER_MAXORDER &&
	       f->nsect == (f->order + 1) / 2 && isfinite(f->fs) &&
	       isfinite(f->wc) && f->wc > 0;
}

/* Is section k the first-order section of an odd order? */
static int first_order(const struct bp_butter *f, int k)
{
	return f->order % 2 && k == f->nsect - 1;
}

int bp_filter_design(struct bp_butter *f, int order, double fc, double fs,
                     int flags)
{
	double K, C = 1, Kp, K2;
	int k, N = order;
	if (!f)
		return BP_EINVAL;
	memset(f, 0, sizeof *f);
	f->fs = f->fc = f->fc_pass = f->wc = NAN;
	if (order < 1 || order > BP_FILTER_MAXORDER || !isfinite(fs) ||
	    fs <= 0 || !isfinite(fc) || !(fc >= BP_FILTER_FC_MIN * fs) ||
	    !(fc <= BP_FILTER_FC_MAX * fs) || (flags & ~BP_FILTER_UNCORRECTED))
		return BP_EINVAL;
	/* Pre-warping: the analogue prototype's cutoff is tan(pi fc / fs)
	 * (the factor 2 fs of s = 2 fs (z - 1) / (z + 1) cancels out). */
	K = tan(PI * fc / fs);
	if (!(flags & BP_FILTER_UNCORRECTED))
		/* Winter (2009), chapter 3: with n_passes = 2,
		 * C = (2^(1/2) - 1)^(1/(2N)); the double pass is then
		 * 1 / (1 + C^(2N)) = 1/sqrt(2) at K. */
		C = pow(sqrt(2.0) - 1, 1.0 / (2.0 * N));
	Kp = K / C;
	K2 = Kp * Kp;
	f->order = N;
	f->nsect = (N + 1) / 2;
	f->corrected = !(flags & BP_FILTER_UNCORRECTED);
	f->fs = fs;
	f->fc = fc;
	f->wc = Kp;
	f->fc_pass = fs / PI * atan(Kp);
	/* A pole pair Kp (-c +- i sqrt(1 - c^2)), c = sin((2k + 1) pi / (2N)),
	 * is the section Kp^2 / (s^2 + 2 c Kp s + Kp^2); with
	 * s = (1 - 1/z) / (1 + 1/z) it becomes
	 * Kp^2 (1 + 2/z + 1/z^2) / ((1 + 2 c Kp + Kp^2)
	 *   + 2 (Kp^2 - 1) / z + (1 - 2 c Kp + Kp^2) / z^2).
	 * Its delta form: c1 = 2 + a1 = 4 Kp (c + Kp) / a0 and
	 * 1 + a1 + a2 = 4 Kp^2 / a0 = 4 b0, written so that nothing cancels
	 * however small Kp is. */
	for (k = 0; k < N / 2; k++) {
		double zeta = sin((2 * k + 1) * PI / (2.0 * N));
		double a0 = 1 + 2 * zeta * Kp + K2;
		struct bp_biquad *s = &f->sect[k];
		s->b0 = K2 / a0;
		s->b1 = 2 * s->b0;
		s->b2 = s->b0;
		s->a1 = 2 * (K2 - 1) / a0;
		s->a2 = (1 - 2 * zeta * Kp + K2) / a0;
		s->c1 = 4 * Kp * (zeta + Kp) / a0;
	}
	/* The real pole -Kp of an odd order: Kp / (s + Kp) becomes
	 * Kp (1 + 1/z) / ((1 + Kp) + (Kp - 1) / z). */
	if (N % 2) {
		struct bp_biquad *s = &f->sect[N / 2];
		s->b0 = Kp / (1 + Kp);
		s->b1 = s->b0;
		s->b2 = 0;
		s->a1 = (Kp - 1) / (1 + Kp);
		s->a2 = 0;
		s->c1 = 0; /* 1 + a1 = 2 b0: the delta form needs no more */
	}
	return BP_OK;
}

double bp_filter_response(const struct bp_butter *f, double freq)
{
	double w, c1, s1, c2, s2, ur, ui, g = 1;
	int k;
	if (!designed(f) || !isfinite(freq))
		return NAN;
	w = 2 * PI * freq / f->fs;
	/* z^-1 = cos w - i sin w, z^-2 = cos 2w - i sin 2w, and
	 * u = 1 - z^-1 = 2 sin^2(w / 2) + i sin w, without cancellation near
	 * 0 Hz. */
	c1 = cos(w);
	s1 = sin(w);
	c2 = cos(2 * w);
	s2 = sin(2 * w);
	ur = 2 * sin(w / 2) * sin(w / 2);
	ui = s1;
	for (k = 0; k < f->nsect; k++) {
		const struct bp_biquad *s = &f->sect[k];
		double nr, ni, dr, di;
		if (first_order(f, k)) {
			/* b0 (1 + z^-1) / (u + 2 b0 z^-1) */
			nr = s->b0 * (1 + c1);
			ni = -s->b0 * s1;
			dr = ur + 2 * s->b0 * c1;
			di = ui - 2 * s->b0 * s1;
		} else {
			/* b0 (1 + z^-1)^2 / (u^2 + c1 z^-1 u + 4 b0 z^-2) */
			double zr = c1, zi = -s1; /* z^-1 */
			nr = s->b0 * (1 + 2 * c1 + c2);
			ni = -s->b0 * (2 * s1 + s2);
			dr = ur * ur - ui * ui + s->c1 * (zr * ur - zi * ui) +
			     4 * s->b0 * c2;
			di = 2 * ur * ui + s->c1 * (zr * ui + zi * ur) -
			     4 * s->b0 * s2;
		}
		g *= (nr * nr + ni * ni) / (dr * dr + di * di);
	}
	return g;
}

size_t bp_filter_padlen(const struct bp_butter *f)
{
	double rmax = 0, n;
	int k;
	if (!designed(f))
		return 0;
	for (k = 0; k < f->nsect; k++) {
		const struct bp_biquad *s = &f->sect[k];
		double r, disc = s->a1 * s->a1 - 4 * s->a2;
		if (s->a2 == 0)
			r = fabs(s->a1); /* first order: the pole is -a1 */
		else if (disc < 0)
			r = sqrt(s->a2); /* complex pair: |p|^2 = a2 */
		else
			r = 0.5 * (fabs(s->a1) + sqrt(disc));
		if (r > rmax)
			rmax = r;
	}
	if (rmax <= 0)
		return 1;
	if (rmax >= 1)
		return 0; /* cannot happen for a designed filter */
	n = ceil(log(BP_FILTER_PAD_DECAY) / log(rmax));
	return n < 1 ? 1 : (size_t)n;
}

void bp_filter_opts_default(struct bp_filter_opts *o)
{
	o->pad = BP_FILTER_PAD_AUTO;
	o->minrun = 3;
}

/*
 * One pass of the cascade over y[0..n-1] in place, each section started
 * in the steady state of a constant input equal to its first input.
 * Each section runs in delta form: with u = 1 - z^-1, a second-order
 * section's denominator 1 + a1 z^-1 + a2 z^-2 is
 * u^2 + c1 z^-1 u + 4 b0 z^-2, so its recursion is carried by the output
 * y1 and its last step d = y1 - y2:
 *     d <- d - c1 d + b0 ((x - y2) + 2 (x1 - y2) + (x2 - y2)),
 *     y <- y1 + d,
 * and a first-order section's is y <- y1 + b0 ((x - y1) + (x1 - y1)).
 * The coefficients that decide the poles near z = 1 (c1, of the order of
 * the cutoff, b0 of its square) are then held to full relative
 * precision, where a1 = -2 + c1 and a2 = 1 - c1 + 4 b0 would round them
 * away at low cutoffs; and a constant input is a fixed point exactly (no
 * rounded gain at 0 Hz), so a constant passes unchanged to the bit.
 */
static void cascade(const struct bp_butter *f, double *y, size_t n)
{
	int k;
	for (k = 0; k < f->nsect; k++) {
		const struct bp_biquad *s = &f->sect[k];
		double b0 = s->b0, c1 = s->c1;
		double x1 = y[0], x2 = y[0], y1 = y[0], d = 0;
		size_t i;
		if (first_order(f, k)) {
			for (i = 0; i < n; i++) {
				double xi = y[i];
				y1 += b0 * ((xi - y1) + (x1 - y1));
				x1 = xi;
				y[i] = y1;
			}
			continue;
		}
		for (i = 0; i < n; i++) {
			double xi = y[i], y2 = y1 - d;
			d = d - c1 * d + b0 * ((xi - y2) + 2 * (x1 - y2) + (x2 - y2));
			y1 += d;
			x2 = x1;
			x1 = xi;
			y[i] = y1;
		}
	}
}

static void reverse(double *y, size_t n)
{
	size_t i, j;
	for (i = 0, j = n; i + 1 < j; i++) {
		double t = y[i];
		j--;
		y[i] = y[j];
		y[j] = t;
	}
}

/* Above this a run is scaled: the reflection (up to 3 times a sample)
 * and the sections' sums (about 10 times more) would overflow near
 * DBL_MAX. */
#define RUN_SCALE_ABOVE 0x1p1000

/* Filter one run x[0], x[stride], ... of n finite samples with padding p
 * (p <= n - 1), through buf (n + 2 p doubles).  A run of samples beyond
 * RUN_SCALE_ABOVE is filtered scaled by a power of two (exactly: the
 * filter is linear), so that it comes out finite; others are not
 * scaled at all. */
static void filter_run(const struct bp_butter *f, double *x, size_t n,
                       size_t stride, size_t p, double *buf)
{
	size_t i, k, L = n + 2 * p;
	double s = 1, big = 0;
	for (i = 0; i < n; i++)
		big = fmax(big, fabs(x[i * stride]));
	if (big > RUN_SCALE_ABOVE)
		s = ldexp(1, -ilogb(big));
	for (i = 0; i < n; i++)
		buf[p + i] = s * x[i * stride];
	for (k = 1; k <= p; k++) {
		buf[p - k] = 2 * buf[p] - buf[p + k];
		buf[p + n - 1 + k] = 2 * buf[p + n - 1] - buf[p + n - 1 - k];
	}
	cascade(f, buf, L);
	reverse(buf, L);
	cascade(f, buf, L);
	reverse(buf, L);
	for (i = 0; i < n; i++)
		x[i * stride] = buf[p + i] / s;
}

/* bp_filter_zerolag() with its work array (at least m + 2 pad doubles)
 * and resolved padding. */
static void zerolag_work(const struct bp_butter *f, double *x, size_t m,
                         size_t stride, size_t pad, size_t minrun,
                         double *buf, struct bp_filter_diag *d)
{
	size_t i = 0;
	memset(d, 0, sizeof *d);
	d->pad = pad;
	while (i < m) {
		size_t j, n;
		if (!isfinite(x[i * stride])) {
			d->samples_gap++;
			i++;
			continue;
		}
		for (j = i + 1; j < m && isfinite(x[j * stride]); j++)
			;
		n = j - i;
		d->runs++;
		if (n < minrun) {
			d->samples_unfiltered += n;
		} else {
			size_t p = pad < n - 1 ? pad : n - 1;
			if (p < pad)
				d->runs_shortpad++;
			filter_run(f, x + i * stride, n, stride, p, buf);
			d->runs_filtered++;
			d->samples_filtered += n;
		}
		i = j;
	}
}

/* The padding opts asks for, resolved. */
static size_t resolve_pad(const struct bp_butter *f,
                          const struct bp_filter_opts *o)
{
	return o->pad == BP_FILTER_PAD_AUTO ? bp_filter_padlen(f) : o->pad;
}

int bp_filter_zerolag(const struct bp_butter *f, double *x, size_t m,
                      size_t stride, const struct bp_filter_opts *opts,
                      struct bp_filter_diag *diag)
{
	struct bp_filter_opts o;
	struct bp_filter_diag d;
	double *buf;
	size_t pad;
	if (diag)
		memset(diag, 0, sizeof *diag);
	if (opts)
		o = *opts;
	else
		bp_filter_opts_default(&o);
	if (!designed(f) || (!x && m > 0) || stride == 0 || o.minrun == 0)
		return BP_EINVAL;
	if (m == 0)
		return BP_OK;
	pad = resolve_pad(f, &o);
	/* The padding of a run never exceeds n - 1 < m samples. */
	if (pad > m)
		pad = m;
	buf = malloc((m + 2 * pad) * sizeof *buf);
	if (!buf)
		return BP_ENOMEM;
	zerolag_work(f, x, m, stride, pad, o.minrun, buf, &d);
	d.pad = resolve_pad(f, &o);
	free(buf);
	if (diag)
		*diag = d;
	return BP_OK;
}

/* ---- residual analysis --------------------------------------------------- */

void bp_residual_opts_default(struct bp_residual_opts *o)
{
	memset(o, 0, sizeof *o);
}

struct resid_ctx {
	const double *x;   /* the contiguous copy of the series */
	double *y;         /* its filtered copy */
	double *buf;       /* work of zerolag_work() */
	size_t m;
	double fs;
	double rscale;     /* the residuals are summed divided by this: 1,
	                      or a power of two for samples whose squares
	                      would overflow */
	int order, flags;
	size_t minrun;
};

/* R(fc), or NaN if the design fails. */
static double residual_at(struct resid_ctx *c, double fc)
{
	struct bp_butter f;
	struct bp_filter_diag d;
	double ss = 0;
	size_t i, n = 0, pad;
	if (bp_filter_design(&f, c->order, fc, c->fs, c->flags) != BP_OK)
		return NAN;
	memcpy(c->y, c->x, c->m * sizeof *c->y);
	pad = bp_filter_padlen(&f);
	if (pad > c->m)
		pad = c->m;
	zerolag_work(&f, c->y, c->m, 1, pad, c->minrun, c->buf, &d);
	for (i = 0; i < c->m; i++)
		if (isfinite(c->x[i])) {
			double e = (c->x[i] - c->y[i]) / c->rscale;
			ss += e * e;
			n++;
		}
	return n ? c->rscale * sqrt(ss / (double)n) : NAN;
}

/* Is grid cutoff g within the fitted range? */
static int in_fit(double g, const struct bp_residual_opts *o, double step)
{
	return g >= o->fitlo - 1e-9 * step && g <= o->fithi + 1e-9 * step;
}

/* The options with their defaults filled in (opts NULL: all defaults) for
 * a rate fs: BP_OK, or BP_EINVAL for options out of range. */
static int residual_opts(struct bp_residual_opts *o,
                         const struct bp_residual_opts *opts, double fs)
{
	if (opts)
		*o = *opts;
	else
		bp_residual_opts_default(o);
	if (o->order == 0)
		o->order = 2;
	if (o->ngrid == 0)
		o->ngrid = 100;
	if (o->fmin == 0)
		o->fmin = fs / 200;
	if (o->fmax == 0)
		o->fmax = 0.45 * fs;
	if (o->fitlo == 0)
		o->fitlo = 0.25 * fs;
	if (o->fithi == 0)
		o->fithi = o->fmax;
	if (o->order < 1 || o->order > BP_FILTER_MAXORDER || o->ngrid < 4 ||
	    (o->flags & ~BP_FILTER_UNCORRECTED) || !isfinite(o->fmin) ||
	    !isfinite(o->fmax) || o->fmin <= 0 || o->fmax <= o->fmin ||
	    o->fmax >= fs / 2 || !(o->fitlo <= o->fithi))
		return BP_EINVAL;
	return BP_OK;
}

/* The least-squares line of the residuals R over the cutoffs G of the
 * fitted range (r->nfit of them), in centred form: r's slope, intercept
 * and RMS deviation (computed on residuals divided by rscale). */
static void fit_line(struct bp_residual_result *r, const double *G,
                     const double *R, const struct bp_residual_opts *o,
                     double step, double rscale)
{
	double mf = 0, mr = 0, vff = 0, vfr = 0, ss = 0, nn = (double)r->nfit;
	size_t k;
	for (k = 0; k < o->ngrid; k++)
		if (in_fit(G[k], o, step)) {
			mf += G[k] / nn;
			mr += R[k] / nn;
		}
	for (k = 0; k < o->ngrid; k++)
		if (in_fit(G[k], o, step)) {
			vff += (G[k] - mf) * (G[k] - mf);
			vfr += (G[k] - mf) * (R[k] - mr);
		}
	r->slope = vfr / vff;
	r->intercept = mr - r->slope * mf;
	for (k = 0; k < o->ngrid; k++)
		if (in_fit(G[k], o, step)) {
			double e = (R[k] - (r->intercept + r->slope * G[k])) / rscale;
			ss += e * e;
		}
	r->rfit = rscale * sqrt(ss / nn);
}

int bp_filter_residual(const double *x, size_t m, size_t stride, double fs,
                       const struct bp_residual_opts *opts,
                       struct bp_residual_result *res, double *curve_fc,
                       double *curve_r)
{
	struct bp_residual_opts o;
	struct bp_residual_result r;
	struct bp_filter_opts fo;
	struct resid_ctx c;
	double *xc = NULL, *G = NULL, *R = NULL, step, lo, hi;
	size_t i, k, nfin = 0, kx;
	int st = BP_OK;

	memset(&r, 0, sizeof r);
	r.fc = r.intercept = r.slope = r.rfit = NAN;
	if (res)
		*res = r;
	if (!res || (!x && m > 0) || stride == 0 || !isfinite(fs) || fs <= 0 ||
	    residual_opts(&o, opts, fs) != BP_OK)
		return BP_EINVAL;
	for (i = 0; i < m; i++)
		if (isfinite(x[i * stride]))
			nfin++;
	if (nfin < 2 * o.ngrid)
		return BP_EINVAL;
	step = (o.fmax - o.fmin) / (double)(o.ngrid - 1);
	for (k = 0, r.nfit = 0; k < o.ngrid; k++)
		if (in_fit(o.fmin + (double)k * step, &o, step))
			r.nfit++;
	if (r.nfit < 3) {
		r.nfit = 0;
		*res = r;
		return BP_EINVAL;
	}

	bp_filter_opts_default(&fo);
	c.m = m;
	c.fs = fs;
	c.order = o.order;
	c.flags = o.flags;
	c.minrun = fo.minrun;
	xc = malloc(m * sizeof *xc);
	c.y = malloc(m * sizeof *c.y);
	/* Paddings are cut to m samples, so 3 m doubles always do. */
	c.buf = malloc(3 * m * sizeof *c.buf);
	G = malloc(o.ngrid * sizeof *G);
	R = malloc(o.ngrid * sizeof *R);
	if (!xc || !c.y || !c.buf || !G || !R) {
		st = BP_ENOMEM;
		goto done;
	}
	c.rscale = 1;
	for (i = 0; i < m; i++) {
		xc[i] = x[i * stride];
		if (isfinite(xc[i]) && fabs(xc[i]) > 0x1p500)
			c.rscale = fmax(c.rscale, ldexp(1, ilogb(xc[i])));
	}
	c.x = xc;

	for (k = 0; k < o.ngrid; k++) {
		G[k] = k + 1 == o.ngrid ? o.fmax : o.fmin + (double)k * step;
		R[k] = residual_at(&c, G[k]);
		if (curve_fc)
			curve_fc[k] = G[k];
		if (curve_r)
			curve_r[k] = R[k];
	}
	r.nsamples = nfin;

	fit_line(&r, G, R, &o, step, c.rscale);
	if (!(r.slope < 0) || !(R[0] > r.intercept)) {
		st = BP_EDEGEN;
		goto done;
	}
	for (kx = 1; kx < o.ngrid; kx++)
		if (R[kx] <= r.intercept)
			break;
	if (kx == o.ngrid) {
		st = BP_EDEGEN;
		goto done;
	}
	/* R(lo) > a >= R(hi): bisection. */
	lo = G[kx - 1];
	hi = G[kx];
	while (hi - lo > 1e-4 * step) {
		double mid = 0.5 * (lo + hi), rm = residual_at(&c, mid);
		if (rm > r.intercept)
			lo = mid;
		else
			hi = mid;
	}
	r.fc = 0.5 * (lo + hi);
done:
	free(xc);
	free(c.y);
	free(c.buf);
	free(G);
	free(R);
	if (st != BP_OK)
		r.fc = NAN;
	*res = r;
	return st;
}
