/*
 * stats.c - running statistics (Welford, Chan's merge) and intervals.
 */
#include "bonepose/bonepose.h"

#include <gsl/gsl_cdf.h>
#include <math.h>

void bp_acc_init(struct bp_acc *a)
{
	a->n = a->nan = 0;
	a->mean = a->m2 = a->sumsq = a->maxabs = 0.0;
}

void bp_acc_add(struct bp_acc *a, double x)
{
	double d;
	if (isnan(x)) {
		a->nan++;
		return;
	}
	a->n++;
	d = x - a->mean;
	a->mean += d / (double)a->n;
	a->m2 += d * (x - a->mean);
	a->sumsq += x * x;
	if (fabs(x) > a->maxabs)
		a->maxabs = fabs(x);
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
	a->mean += d * (double)b->n / n;
	a->sumsq += b->sumsq;
	if (b->maxabs > a->maxabs)
		a->maxabs = b->maxabs;
	a->n += b->n;
}

double bp_acc_mean(const struct bp_acc *a)
{
	return a->n ? a->mean : NAN;
}

double bp_acc_sd(const struct bp_acc *a)
{
	if (a->n < 2)
		return NAN;
	return sqrt(a->m2 / (double)(a->n - 1));
}

double bp_acc_rms(const struct bp_acc *a)
{
	return a->n ? sqrt(a->sumsq / (double)a->n) : NAN;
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
