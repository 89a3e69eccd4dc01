/*
 * stats.c - running statistics (Welford, Chan's merge) and intervals.  The
 * sums of squares are kept twice: plain, and scaled by the largest
 * magnitude as LAPACK's dnrm2 scales a norm, for when the plain ones
 * overflow (see stats.h).
 */
#include "bonepose/stats.h"

#include <gsl/gsl_cdf.h>
#include <math.h>

void bp_acc_init(struct bp_acc *a)
{
	a->n = a->nan = 0;
	a->mean = a->m2 = a->sumsq = a->maxabs = 0.0;
	a->m2s = a->sumsqs = 0.0;
}

/* Bring the scaled sums of a to the scale s (above a->maxabs). */
static void rescale(struct bp_acc *a, double s)
{
	double r = a->maxabs / s;
	a->m2s *= r * r;
	a->sumsqs *= r * r;
	a->maxabs = s;
}

void bp_acc_add(struct bp_acc *a, double x)
{
	double d;
	if (isnan(x)) {
		a->nan++;
		return;
	}
	a->n++;
	if (fabs(x) > a->maxabs)
		rescale(a, fabs(x));
	d = x - a->mean;
	a->mean += d / (double)a->n;
	a->m2 += d * (x - a->mean);
	a->sumsq += x * x;
	if (a->maxabs > 0) {
		a->m2s += (d / a->maxabs) * ((x - a->mean) / a->maxabs);
		a->sumsqs += (x / a->maxabs) * (x / a->maxabs);
	}
}

void bp_acc_merge(struct bp_acc *a, const struct bp_acc *b)
{
	double n, d;
	a->nan += b->nan;
	if (b->n == 0)
		return;
	if (a->n == 0) {
		unsigned long nan = a->nan;
		*a = *b;
		a->nan = nan;
		return;
	}
	n = (double)a->n + (double)b->n;
	d = b->mean - a->mean;
	a->m2 += b->m2 + d * d * (double)a->n * (double)b->n / n;
	{
		struct bp_acc c = *b;
		if (c.maxabs > a->maxabs)
			rescale(a, c.maxabs);
		else if (a->maxabs > c.maxabs)
			rescale(&c, a->maxabs);
		if (a->maxabs > 0)
			a->m2s += c.m2s + (d / a->maxabs) * (d / a->maxabs) *
			          (double)a->n * (double)c.n / n;
		a->sumsqs += c.sumsqs;
	}
	a->mean += d * (double)b->n / n;
	a->sumsq += b->sumsq;
	a->n += b->n;
}

/* sqrt(plain / n), or when the plain sum overflowed, maxabs times the
 * scaled one's root; NaN rather than Inf. */
static double root(const struct bp_acc *a, double plain, double scaled,
                   double n)
{
	double v = isfinite(plain) ? sqrt(plain / n)
	                           : a->maxabs * sqrt(scaled / n);
	return isfinite(v) ? v : NAN;
}

double bp_acc_mean(const struct bp_acc *a)
{
	return a->n ? a->mean : NAN;
}

double bp_acc_sd(const struct bp_acc *a)
{
	if (a->n < 2)
		return NAN;
	return root(a, a->m2, a->m2s, (double)(a->n - 1));
}

double bp_acc_rms(const struct bp_acc *a)
{
	return a->n ? root(a, a->sumsq, a->sumsqs, (double)a->n) : NAN;
}

double bp_acc_maxabs(const struct bp_acc *a)
{
	return a->n ? a->maxabs : NAN;
}

double bp_ci95_halfwidth(double sd, unsigned long n)
{
	if (n < 2 || isnan(sd))
		return NAN;
	return gsl_cdf_tdist_Pinv(0.975, (double)(n - 1)) * sd /
	       sqrt((double)n);
}

double bp_wrap_deg(double a)
{
	double w;
	if (!isfinite(a))
		return NAN;
	if (a >= -180.0 && a < 180.0)
		return a;
	w = fmod(a + 180.0, 360.0);
	if (w < 0)
		w += 360.0;
	return w - 180.0;
}
