/*
 * gait.c - gait events by the coordinate-based method of Zeni, Richards &
 * Higginson (2008) and the normalisation of gait cycles to 101 points
 * (gait.h): direction of progression from the pelvis, foot positions
 * relative to it, robust peak detection with parabolic refinement, and
 * natural cubic spline resampling (GSL).
 */
#include "bonepose/error.h"
#include "events.h"
#include "gait.h"
#include "bonepose/geom.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int bp_gait_direction(double dir[3], double *speed, const double *pelvis,
                      size_t m, size_t stride, double fs)
{
	size_t i, first = m, last = m;
	double d[3], len;
	int k;
	if (!dir)
		return BP_EINVAL;
	dir[0] = dir[1] = dir[2] = NAN;
	if (speed)
		*speed = NAN;
	if (!pelvis || stride < 3 || !isfinite(fs) || fs <= 0)
		return BP_EINVAL;
	for (i = 0; i < m; i++)
		if (bp_vec_isfinite(pelvis + i * stride)) {
			if (first == m)
				first = i;
			last = i;
		}
	if (first == m || last == first)
		return BP_EDEGEN;
	for (k = 0; k < 3; k++)
		d[k] = pelvis[last * stride + k] - pelvis[first * stride + k];
	d[1] = 0; /* horizontal: laboratory Y is vertical */
	len = sqrt(d[0] * d[0] + d[2] * d[2]);
	if (speed)
		*speed = len / ((double)(last - first) / fs);
	if (len / ((double)(last - first) / fs) < BP_GAIT_MINSPEED)
		return BP_EDEGEN;
	for (k = 0; k < 3; k++)
		dir[k] = d[k] / len;
	return BP_OK;
}

int bp_gait_relative(double *h, const double *foot, const double *pelvis,
                     size_t m, size_t stride, const double dir[3])
{
	size_t i;
	if (!h || !foot || !pelvis || !dir || stride < 3 || !bp_vec_isfinite(dir))
		return BP_EINVAL;
	for (i = 0; i < m; i++) {
		const double *f = foot + i * stride, *p = pelvis + i * stride;
		if (bp_vec_isfinite(f) && bp_vec_isfinite(p))
			h[i] = (f[0] - p[0]) * dir[0] + (f[1] - p[1]) * dir[1] +
			       (f[2] - p[2]) * dir[2];
		else
			h[i] = NAN;
	}
	return BP_OK;
}

/* Is sample i of h (signed by s) a peak in the sense of bp_gait_peaks()? */
static int is_peak(const double *h, size_t m, size_t i, double s,
                   size_t w, double prom)
{
	size_t lo = i > w ? i - w : 0, hi = i + w < m - 1 ? i + w : m - 1, j;
	double v = s * h[i];
	int fell_left = 0, fell_right = 0;
	if (!(s * h[i - 1] < v && v >= s * h[i + 1]) || !isfinite(h[i - 1]) ||
	    !isfinite(h[i + 1]))
		return 0;
	for (j = lo; j <= hi; j++) {
		double u = s * h[j];
		if (j == i || !isfinite(u))
			continue;
		if (u > v || (u == v && j < i))
			return 0;
		if (v - u >= prom) {
			if (j < i)
				fell_left = 1;
			else
				fell_right = 1;
		}
	}
	return fell_left && fell_right;
}

int bp_gait_peaks(double *ev, size_t cap, size_t *n, const double *h,
                  size_t m, int sign, size_t minsep, double prominence)
{
	size_t i, k = 0;
	double s = sign;
	if (n)
		*n = 0;
	if (!n || !h || (!ev && cap > 0) || (sign != 1 && sign != -1) ||
	    minsep == 0 || !isfinite(prominence) || prominence < 0)
		return BP_EINVAL;
	for (i = 1; i + 1 < m; i++) {
		double a, b, c;
		if (!isfinite(h[i]) || !is_peak(h, m, i, s, minsep, prominence))
			continue;
		if (k < cap) {
			a = h[i - 1];
			b = h[i];
			c = h[i + 1];
			/* The vertex of the parabola through the three samples;
			 * the denominator is nonzero at a strict peak. */
			ev[k] = (double)i + 0.5 * (a - c) / (a - 2 * b + c);
		}
		k++;
	}
	*n = k;
	return BP_OK;
}

void bp_gait_opts_default(struct bp_gait_opts *o)
{
	o->dir[0] = o->dir[1] = o->dir[2] = 0;
	o->minsep = 0.5;
	o->prominence = 0;
}

/* Heel strikes (sign +1) or toe offs (sign -1). */
static int events(double *ev, size_t cap, size_t *n, const double *foot,
                  const double *pelvis, size_t m, size_t stride, double fs,
                  const struct bp_gait_opts *opts, double dirout[3],
                  int sign)
{
	struct bp_gait_opts o;
	double dir[3], *h, lo = INFINITY, hi = -INFINITY, prom, wf;
	size_t i, nfin = 0, w;
	int st;
	if (n)
		*n = 0;
	if (dirout)
		dirout[0] = dirout[1] = dirout[2] = NAN;
	if (opts)
		o = *opts;
	else
		bp_gait_opts_default(&o);
	if (!n || !foot || !pelvis || (!ev && cap > 0) || stride < 3 ||
	    !isfinite(fs) || fs <= 0 || !bp_vec_isfinite(o.dir) ||
	    !isfinite(o.minsep) || !isfinite(o.prominence) ||
	    o.prominence < 0)
		return BP_EINVAL;
	wf = floor(o.minsep * fs + 0.5);
	if (!(wf >= 1))
		return BP_EINVAL;
	/* A window wider than the trial is the whole trial. */
	w = wf > (double)m ? (m ? m : 1) : (size_t)wf;
	if (o.dir[0] == 0 && o.dir[1] == 0 && o.dir[2] == 0) {
		st = bp_gait_direction(dir, NULL, pelvis, m, stride, fs);
		if (st != BP_OK)
			return st;
	} else {
		double len = hypot(o.dir[0], o.dir[2]); /* no underflow */
		if (!(len > 0))
			return BP_EINVAL; /* vertical: no horizontal direction */
		dir[0] = o.dir[0] / len;
		dir[1] = 0;
		dir[2] = o.dir[2] / len;
	}
	if (dirout)
		memcpy(dirout, dir, sizeof dir);
	h = malloc((m ? m : 1) * sizeof *h);
	if (!h)
		return BP_ENOMEM;
	bp_gait_relative(h, foot, pelvis, m, stride, dir);
	for (i = 0; i < m; i++)
		if (isfinite(h[i])) {
			lo = fmin(lo, h[i]);
			hi = fmax(hi, h[i]);
			nfin++;
		}
	if (nfin < 2) {
		free(h);
		return BP_EDEGEN;
	}
	prom = o.prominence > 0 ? o.prominence : 0.1 * (hi - lo);
	st = bp_gait_peaks(ev, cap, n, h, m, sign, w, prom);
	free(h);
	return st;
}

int bp_gait_heel_strikes(double *ev, size_t cap, size_t *n,
                         const double *heel, const double *pelvis, size_t m,
                         size_t stride, double fs,
                         const struct bp_gait_opts *opts, double dir[3])
{
	return events(ev, cap, n, heel, pelvis, m, stride, fs, opts, dir, 1);
}

int bp_gait_toe_offs(double *ev, size_t cap, size_t *n, const double *toe,
                     const double *pelvis, size_t m, size_t stride,
                     double fs, const struct bp_gait_opts *opts,
                     double dir[3])
{
	return events(ev, cap, n, toe, pelvis, m, stride, fs, opts, dir, -1);
}

/* ---- cycles ---------------------------------------------------------- */

/* The time of sample i: t[i tstride], or i itself when t is NULL. */
static double sample_time(const double *t, size_t tstride, size_t i)
{
	return t ? t[i * tstride] : (double)i;
}

/* The last sample at or before s (0 if none), and the first at or after
 * it (m - 1 if none), of increasing times: by bisection. */
static void bracket(const double *t, size_t tstride, size_t m, double s,
                    size_t *below, size_t *above)
{
	size_t lo = 0, hi = m - 1;
	if (!t) {
		double f = floor(s), c = ceil(s);
		*below = f < 0 ? 0 : f > (double)(m - 1) ? m - 1 : (size_t)f;
		*above = c < 0 ? 0 : c > (double)(m - 1) ? m - 1 : (size_t)c;
		return;
	}
	/* t[lo] <= s < t[hi] throughout, when s is within them. */
	if (s <= t[0]) {
		*below = *above = 0;
		return;
	}
	if (s >= t[hi * tstride]) {
		*below = *above = hi;
		return;
	}
	while (hi - lo > 1) {
		size_t mid = lo + (hi - lo) / 2;
		if (t[mid * tstride] <= s)
			lo = mid;
		else
			hi = mid;
	}
	*below = lo;
	*above = t[lo * tstride] == s ? lo : hi;
}

/*
 * bp_gait_resample(), and bp_gait_normalize() with t NULL (sample i at
 * time i).  The finite samples of the window [lo, hi] are gathered with
 * their times into ct, cy; a step between two consecutive ones longer
 * than maxstep ends a run, and each point is interpolated on the run
 * that holds it (the spline built once per run).
 */
/* The finite samples (times into *ct, values into *cy, *nf of them,
 * malloc'd) of the cycle [start, end] and BP_GAIT_MARGIN samples beyond
 * it either way, which keep the spline's natural end conditions away
 * from it.  BP_EINVAL for a time there that is not finite or does not
 * increase; BP_ENOMEM. */
static int cycle_samples(const double *t, size_t tstride, const double *x,
                         size_t xstride, size_t m, double start, double end,
                         double **ctp, double **cyp, size_t *nf)
{
	size_t lo, hi, i, below, above;
	double *ct, *cy;
	bracket(t, tstride, m, start, &below, &above);
	lo = below >= BP_GAIT_MARGIN ? below - BP_GAIT_MARGIN : 0;
	bracket(t, tstride, m, end, &below, &above);
	hi = above + BP_GAIT_MARGIN < m - 1 ? above + BP_GAIT_MARGIN : m - 1;
	ct = malloc((hi - lo + 1) * sizeof *ct);
	cy = malloc((hi - lo + 1) * sizeof *cy);
	if (!ct || !cy) {
		free(ct);
		free(cy);
		return BP_ENOMEM;
	}
	*nf = 0;
	for (i = lo; i <= hi; i++) {
		double ti = sample_time(t, tstride, i), yi = x[i * xstride];
		if (!isfinite(ti) ||
		    (i > lo && !(ti > sample_time(t, tstride, i - 1)))) {
			free(ct);
			free(cy);
			return BP_EINVAL;
		}
		if (isfinite(yi)) {
			ct[*nf] = ti;
			cy[(*nf)++] = yi;
		}
	}
	*ctp = ct;
	*cyp = cy;
	return BP_OK;
}

static int resample(double *out, size_t npoints, const double *t,
                    size_t tstride, const double *x, size_t xstride,
                    size_t m, double start, double end, double maxstep,
                    size_t *nmissing)
{
	double *ct, *cy, t0, tm;
	size_t k, j = 0, nf = 0, r0 = 0, r1 = 0, miss = 0;
	gsl_interp *sp = NULL;
	int have = 0; /* 1: [r0, r1] is the current run (indices into ct) */
	int st;
	if (nmissing)
		*nmissing = 0;
	if (!out)
		return BP_EINVAL;
	for (k = 0; k < npoints; k++)
		out[k] = NAN;
	if (!x || xstride == 0 || (t && tstride == 0) || npoints < 2 ||
	    m < 2 || !isfinite(start) || !isfinite(end) || end <= start ||
	    !(maxstep > 0))
		return BP_EINVAL;
	t0 = sample_time(t, tstride, 0);
	tm = sample_time(t, tstride, m - 1);
	if (!(start >= t0) || !(end <= tm))
		return BP_EINVAL;
	st = cycle_samples(t, tstride, x, xstride, m, start, end, &ct, &cy, &nf);
	if (st != BP_OK)
		return st;
	for (k = 0; k < npoints; k++) {
		double tk = k + 1 == npoints ? end :
		            start + (double)k * (end - start) /
		            (double)(npoints - 1);
		size_t use;
		if (nf < 2 || tk < ct[0] || tk > ct[nf - 1]) {
			miss++;
			continue;
		}
		/* ct[j] <= tk < ct[j + 1], or tk = ct[j + 1] at the last. */
		while (j + 2 < nf && ct[j + 1] <= tk)
			j++;
		use = j;
		/* On a sample that ends a run, the step to its left serves. */
		if (ct[j + 1] - ct[j] > maxstep && tk == ct[j] && j > 0 &&
		    ct[j] - ct[j - 1] <= maxstep)
			use = j - 1;
		if (ct[use + 1] - ct[use] > maxstep) {
			miss++;
			continue;
		}
		if (!have || use < r0 || use + 1 > r1) {
			/* The run around the step [use, use + 1]. */
			if (sp) {
				gsl_interp_free(sp);
				sp = NULL;
			}
			for (r0 = use; r0 > 0 && ct[r0] - ct[r0 - 1] <= maxstep; r0--)
				;
			for (r1 = use + 1; r1 + 1 < nf && ct[r1 + 1] - ct[r1] <= maxstep;
			     r1++)
				;
			have = 1;
			if (r1 - r0 + 1 >= 3) {
				sp = gsl_interp_alloc(gsl_interp_cspline, r1 - r0 + 1);
				if (!sp) {
					free(ct);
					free(cy);
					for (k = 0; k < npoints; k++)
						out[k] = NAN;
					return BP_ENOMEM;
				}
				gsl_interp_init(sp, ct + r0, cy + r0, r1 - r0 + 1);
			}
		}
		if (sp) {
			if (gsl_interp_eval_e(sp, ct + r0, cy + r0, tk, NULL, &out[k]) !=
			    GSL_SUCCESS) {
				out[k] = NAN;
				miss++;
			}
		} else {
			double s = (tk - ct[use]) / (ct[use + 1] - ct[use]);
			out[k] = cy[use] + s * (cy[use + 1] - cy[use]);
		}
	}
	if (sp)
		gsl_interp_free(sp);
	free(ct);
	free(cy);
	if (nmissing)
		*nmissing = miss;
	return BP_OK;
}

int bp_gait_normalize(double out[BP_GAIT_NPOINTS], const double *x,
                      size_t m, size_t stride, double start, double end,
                      size_t *nmissing)
{
	/* Samples at 0, 1, ..., m - 1: a step of more than one sample is a
	 * missing one. */
	return resample(out, BP_GAIT_NPOINTS, NULL, 0, x, stride, m, start, end,
	                1.5, nmissing);
}

int bp_gait_resample(double *out, size_t npoints, const double *t,
                     size_t tstride, const double *x, size_t xstride,
                     size_t m, double start, double end, double maxstep,
                     size_t *nmissing)
{
	size_t k;
	if (!t) {
		if (nmissing)
			*nmissing = 0;
		for (k = 0; out && k < npoints; k++)
			out[k] = NAN;
		return BP_EINVAL;
	}
	return resample(out, npoints, t, tstride, x, xstride, m, start, end,
	                maxstep, nmissing);
}

int bp_gait_cycles(double *out, size_t cap, size_t *ncycles, const double *x,
                   size_t m, size_t stride, const double *hs, size_t nhs,
                   size_t *nmissing)
{
	size_t c, miss = 0;
	if (ncycles)
		*ncycles = 0;
	if (nmissing)
		*nmissing = 0;
	if (!ncycles || !x || (!out && cap > 0) || stride == 0 || !hs ||
	    nhs < 2 || m < 2)
		return BP_EINVAL;
	for (c = 0; c < nhs; c++)
		if (!isfinite(hs[c]) || hs[c] < 0 || hs[c] > (double)(m - 1) ||
		    (c > 0 && !(hs[c] > hs[c - 1])))
			return BP_EINVAL;
	for (c = 0; c + 1 < nhs && c < cap; c++) {
		size_t mc;
		int st = bp_gait_normalize(out + c * BP_GAIT_NPOINTS, x, m, stride,
		                           hs[c], hs[c + 1], &mc);
		if (st != BP_OK)
			return st;
		miss += mc;
	}
	*ncycles = nhs - 1;
	if (nmissing)
		*nmissing = miss;
	return BP_OK;
}

/* ---- events from a force platform ---------------------------------- */

/* The time where the force crosses level between samples i and i + 1. */
static double crossing(const double *fz, size_t fs, const double *t,
                       size_t ts, size_t i, double level)
{
	double a = fz[i * fs], b = fz[(i + 1) * fs];
	double ta = t[i * ts], tb = t[(i + 1) * ts];
	if (b == a)
		return tb;
	return ta + (tb - ta) * (level - a) / (b - a);
}

int bp_gait_plate_contacts(struct bp_gait_contact *c, size_t cap, size_t *nc,
                           const double *fz, size_t fstride, const double *t,
                           size_t tstride, size_t n, double on, double off)
{
	/* 0: unloaded, 1: rising (above off, not yet on), 2: in a contact,
	 * 3: not known (at the start, or after a missing sample) */
	int state = 3;
	size_t i, k = 0, below = 0;
	if (!nc || (!c && cap > 0) || !fz || !t || !fstride || !tstride ||
	    n == 0 || !(off >= 0) || !(on >= off))
		return BP_EINVAL;
	for (i = 0; i < n; i++) {
		double f = fz[i * fstride];
		if (isnan(f)) {
			if (state == 2 && k < cap)
				c[k].off = NAN;
			k += state == 2;
			state = 3;
			continue;
		}
		if (state == 3) {
			if (f < off) {
				state = 0;
				below = i;
			} else if (f >= on && i == 0) {
				/* loaded from the first sample: no strike */
				if (k < cap) {
					c[k].on = NAN;
					c[k].first = 0;
				}
				state = 2;
			}
			continue;
		}
		if (state == 2) {
			if (f < off) {
				if (k < cap)
					c[k].off = crossing(fz, fstride, t, tstride, i - 1,
					                    off);
				k++;
				state = 0;
				below = i;
			}
			continue;
		}
		if (f < off) {
			state = 0;
			below = i;
		} else if (f >= on) {
			if (k < cap) {
				c[k].on = crossing(fz, fstride, t, tstride, below, off);
				c[k].first = i;
			}
			state = 2;
		} else {
			state = 1;
		}
	}
	if (state == 2) {
		if (k < cap)
			c[k].off = NAN;
		k++;
	}
	*nc = k;
	return BP_OK;
}

double bp_gait_outline_distance(const double c[4][3], const double p[3])
{
	double d = INFINITY;
	int inside = 0;
	size_t i;
	if (!isfinite(p[0]) || !isfinite(p[2]))
		return NAN;
	for (i = 0; i < 4; i++) {
		const double *a = c[i], *b = c[(i + 1) % 4];
		double ex = b[0] - a[0], ez = b[2] - a[2], l2 = ex * ex + ez * ez;
		double u, dx, dz;
		if (!isfinite(a[0]) || !isfinite(a[2]))
			return NAN;
		/* the crossing count of a ray along +x */
		if ((a[2] > p[2]) != (b[2] > p[2]) &&
		    p[0] < a[0] + (p[2] - a[2]) * ex / ez)
			inside = !inside;
		u = l2 > 0 ? ((p[0] - a[0]) * ex + (p[2] - a[2]) * ez) / l2 : 0;
		u = u < 0 ? 0 : u > 1 ? 1 : u;
		dx = p[0] - (a[0] + u * ex);
		dz = p[2] - (a[2] + u * ez);
		if (sqrt(dx * dx + dz * dz) < d)
			d = sqrt(dx * dx + dz * dz);
	}
	return inside ? -d : d;
}

/* ---- spatio-temporal parameters ------------------------------------- */

void bp_gait_params(struct bp_gait_params *p, double fs0, double fs1,
                    double fo, double cfo, double cfs, const double heel0[3],
                    const double heel1[3], const double cheel1[3],
                    double min_stride)
{
	double T = fs1 - fs0, dx, dz, L, d[2], sx, sz;
	p->stride_time = p->cadence = p->stride_length = p->speed = NAN;
	p->step_time = p->step_length = p->step_width = NAN;
	p->stance = p->swing = p->double_support = p->single_support = NAN;
	if (!(T > 0))
		return;
	p->stride_time = T;
	p->cadence = 120 / T;
	/* the events within the cycle, in a cycle's order */
	if (!(fo > fs0 && fo < fs1))
		fo = NAN;
	if (!(cfo > fs0 && cfo < fs1))
		cfo = NAN;
	if (!(cfs > fs0 && cfs < fs1))
		cfs = NAN;
	if (!isnan(cfo) && !isnan(cfs) && !(cfo < cfs))
		cfo = cfs = NAN;
	if (!isnan(cfs) && !isnan(fo) && !(cfs < fo))
		cfs = fo = NAN;
	p->stance = (fo - fs0) / T * 100;
	p->swing = 100 - p->stance;
	p->double_support = ((cfo - fs0) + (fo - cfs)) / T * 100;
	p->single_support = (cfs - cfo) / T * 100;
	p->step_time = fs1 - cfs;
	dx = heel1[0] - heel0[0];
	dz = heel1[2] - heel0[2];
	L = sqrt(dx * dx + dz * dz);
	if (!(L >= min_stride))
		return;
	p->stride_length = L;
	p->speed = L / T;
	d[0] = dx / L;
	d[1] = dz / L;
	sx = heel1[0] - cheel1[0];
	sz = heel1[2] - cheel1[2];
	p->step_length = sx * d[0] + sz * d[1];
	p->step_width = fabs(sx * d[1] - sz * d[0]);
}

/* ---- the cycles of a trial ------------------------------------------ */

static int cmp_gait_cycle(const void *a, const void *b)
{
	const struct bp_gait_cycle *x = a, *y = b;
	if (x->start != y->start)
		return (x->start > y->start) - (x->start < y->start);
	return x->side - y->side;
}

size_t bp_gait_trial_cycles(const struct bp_events *e, const char *label,
                            double t0, double t1, struct bp_gait_cycle *out,
                            size_t nin[2], size_t nout[2])
{
	static const char *const sides[2] = {"right", "left"};
	double *ts = malloc((e->n + 1) * sizeof *ts);
	size_t n = 0, i, k, m, outside;
	int s;
	if (!ts)
		return (size_t)-1;
	for (s = 0; s < 2; s++) {
		m = bp_events_times(e, sides[s], label, ts, e->n);
		for (i = 0, k = 0, outside = 0; i < m; i++)
			if (!(ts[i] >= t0 && ts[i] <= t1))
				outside++;
			else if (k == 0 || ts[i] > ts[k - 1])
				ts[k++] = ts[i];
		if (nin)
			nin[s] = k;
		if (nout)
			nout[s] = outside;
		for (i = 0; i + 1 < k; i++) {
			out[n].start = ts[i];
			out[n].end = ts[i + 1];
			out[n++].side = s;
		}
	}
	free(ts);
	qsort(out, n, sizeof *out, cmp_gait_cycle);
	for (i = 0; i < n; i++)
		out[i].number = (long)i;
	return n;
}
