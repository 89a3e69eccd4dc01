/*
 * stats.c - running statistics (Welford, Chan's merge) and intervals.  The
 * sums of squares are kept twice: plain, and scaled by the largest
 * magnitude as LAPACK's dnrm2 scales a norm, for when the plain ones
 * overflow (see stats.h).
 */
#include "bonepose/error.h"
#include "bonepose/stats.h"

#include <gsl/gsl_cdf.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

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

void bp_group_init(struct bp_group *g)
{
	g->n = 0;
	g->mean = g->m2 = 0;
}

void bp_group_add(struct bp_group *g, double x)
{
	double d;
	if (isnan(x))
		return;
	g->n++;
	d = x - g->mean;
	g->mean += d / (double)g->n;
	g->m2 += d * (x - g->mean);
}

void bp_twolevel(const struct bp_group *g, size_t ng, struct bp_twolevel *out)
{
	struct bp_acc means;
	double m2 = 0, dfw = 0, inv = 0, hw;
	size_t i;
	bp_acc_init(&means);
	out->values = 0;
	for (i = 0; i < ng; i++) {
		if (!g[i].n)
			continue;
		bp_acc_add(&means, g[i].mean);
		out->values += g[i].n;
		m2 += g[i].m2;
		dfw += (double)g[i].n - 1;
		inv += 1 / (double)g[i].n;
	}
	out->groups = means.n;
	out->mean = bp_acc_mean(&means);
	out->sd_means = bp_acc_sd(&means);
	hw = bp_ci95_halfwidth(out->sd_means, means.n);
	out->lo = out->mean - hw;
	out->hi = out->mean + hw;
	out->sd_within = dfw > 0 ? sqrt(m2 / dfw) : NAN;
	if (isnan(out->sd_within) || isnan(out->sd_means)) {
		out->sd_between = NAN;
	} else {
		double v = out->sd_means * out->sd_means - out->sd_within *
		           out->sd_within * inv / (double)means.n;
		out->sd_between = v > 0 ? sqrt(v) : 0;
	}
}

/*
 * The sort of bp_sort_numbers(), on numbers without NaN: an introsort
 * (quicksort on the median of three, the smaller part first, runs of
 * SORT_RUN or fewer left to one insertion sort, heapsort past 2 log2 n
 * levels), without qsort()'s call of a comparison per pair: several
 * times faster on the calibration's hundreds of values (chaincal.c's
 * medians), and the same sorted sequence.
 */
#define SORT_RUN 16

static void sift_down(double *a, size_t root, size_t n)
{
	double v = a[root];
	size_t c;
	while ((c = 2 * root + 1) < n) {
		if (c + 1 < n && a[c] < a[c + 1])
			c++;
		if (!(v < a[c]))
			break;
		a[root] = a[c];
		root = c;
	}
	a[root] = v;
}

static void heap_sort(double *a, size_t n)
{
	size_t i;
	for (i = n / 2; i-- > 0;)
		sift_down(a, i, n);
	for (i = n; i-- > 1;) {
		double t = a[0];
		a[0] = a[i];
		a[i] = t;
		sift_down(a, 0, i);
	}
}

static void intro_sort(double *a, size_t n, int depth)
{
	while (n > SORT_RUN) {
		double p, t;
		size_t i, j, m = n / 2;
		if (depth-- == 0) {
			heap_sort(a, n);
			return;
		}
		/* the median of a[0], a[m], a[n - 1], which end in order */
		if (a[m] < a[0]) {
			t = a[m]; a[m] = a[0]; a[0] = t;
		}
		if (a[n - 1] < a[m]) {
			t = a[n - 1]; a[n - 1] = a[m]; a[m] = t;
			if (a[m] < a[0]) {
				t = a[m]; a[m] = a[0]; a[0] = t;
			}
		}
		p = a[m];
		/* Hoare's partition of a[1 .. n-2]: a[0] <= p <= a[n - 1]
		 * stop the scans */
		i = 0;
		j = n - 1;
		for (;;) {
			while (a[++i] < p)
				;
			while (p < a[--j])
				;
			if (i >= j)
				break;
			t = a[i]; a[i] = a[j]; a[j] = t;
		}
		/* a[0 .. j] <= p <= a[j + 1 .. n - 1] */
		if (j + 1 < n - j - 1) {
			intro_sort(a, j + 1, depth);
			a += j + 1;
			n -= j + 1;
		} else {
			intro_sort(a + j + 1, n - j - 1, depth);
			n = j + 1;
		}
	}
}

static void insertion_sort(double *a, size_t n)
{
	size_t i, j;
	for (i = 1; i < n; i++) {
		double v = a[i];
		for (j = i; j > 0 && v < a[j - 1]; j--)
			a[j] = a[j - 1];
		a[j] = v;
	}
}

size_t bp_sort_numbers(double *x, size_t n)
{
	size_t i, k = 0;
	int depth = 0;
	for (i = 0; i < n; i++)
		if (!isnan(x[i]))
			x[k++] = x[i];
	for (i = k; i > 1; i >>= 1)
		depth += 2;
	intro_sort(x, k, depth);
	insertion_sort(x, k);
	return k;
}

double bp_quantile_sorted(const double *x, size_t n, double p)
{
	double h, f;
	size_t j;
	if (n == 0 || !(p >= 0 && p <= 1))
		return NAN;
	h = (double)(n - 1) * p;
	j = (size_t)floor(h);
	if (j >= n - 1)
		return x[n - 1];
	f = h - (double)j;
	return f == 0 ? x[j] : x[j] + f * (x[j + 1] - x[j]);
}

/* Check the arguments of a proportion's interval; NaN bounds if bad. */
static int proportion_ok(unsigned long k, unsigned long n, double conf,
                         double *lo, double *hi)
{
	if (n == 0 || k > n || !(conf > 0 && conf < 1)) {
		*lo = *hi = NAN;
		return 0;
	}
	return 1;
}

int bp_wilson(unsigned long k, unsigned long n, double conf, double *lo,
              double *hi)
{
	double z, z2, nn = (double)n, kk = (double)k, c, h;
	if (!proportion_ok(k, n, conf, lo, hi))
		return BP_EINVAL;
	z = gsl_cdf_ugaussian_Pinv(1 - (1 - conf) / 2);
	z2 = z * z;
	c = (kk + z2 / 2) / (nn + z2);
	h = z * sqrt(kk * (nn - kk) / nn + z2 / 4) / (nn + z2);
	*lo = k == 0 ? 0 : fmax(0, c - h);
	*hi = k == n ? 1 : fmin(1, c + h);
	return BP_OK;
}

int bp_clopper_pearson(unsigned long k, unsigned long n, double conf,
                       double *lo, double *hi)
{
	double a;
	if (!proportion_ok(k, n, conf, lo, hi))
		return BP_EINVAL;
	a = (1 - conf) / 2;
	*lo = k == 0 ? 0 : gsl_cdf_beta_Pinv(a, (double)k, (double)(n - k + 1));
	*hi = k == n ? 1 : gsl_cdf_beta_Pinv(1 - a, (double)(k + 1),
	                                     (double)(n - k));
	return BP_OK;
}

/* ---- values by label and realisation ---------------------------------- */

struct rlabel {
	char *name;
	size_t nreal, cap;
	double *keys;           /* ascending */
	unsigned long *trials;  /* per realisation: values added (rows) */
	struct bp_group *g;     /* nreal x nq */
};

struct bp_rsum {
	size_t nq;
	struct rlabel *l;
	size_t n, cap;
	size_t last;            /* the label of the last add (rows come by
	                           label: a fast path) */
};

struct bp_rsum *bp_rsum_new(size_t nq)
{
	struct bp_rsum *r = calloc(1, sizeof *r);
	if (r)
		r->nq = nq;
	return r;
}

void bp_rsum_free(struct bp_rsum *r)
{
	size_t i;
	if (!r)
		return;
	for (i = 0; i < r->n; i++) {
		free(r->l[i].name);
		free(r->l[i].keys);
		free(r->l[i].trials);
		free(r->l[i].g);
	}
	free(r->l);
	free(r);
}

long bp_rsum_find(const struct bp_rsum *r, const char *label)
{
	size_t i;
	if (r->n && strcmp(r->l[r->last].name, label) == 0)
		return (long)r->last;
	for (i = 0; i < r->n; i++)
		if (strcmp(r->l[i].name, label) == 0)
			return (long)i;
	return -1;
}

/* The realisation of key in L: its index, inserted if new (-1: no
 * memory). */
static long rlabel_slot(struct rlabel *L, size_t nq, double key)
{
	size_t lo = 0, hi = L->nreal, i;
	if (L->nreal && L->keys[L->nreal - 1] == key)
		return (long)L->nreal - 1;
	if (L->nreal && L->keys[L->nreal - 1] < key) {
		lo = L->nreal;
	} else {
		while (lo < hi) {
			size_t mid = lo + (hi - lo) / 2;
			if (L->keys[mid] < key)
				lo = mid + 1;
			else
				hi = mid;
		}
		if (lo < L->nreal && L->keys[lo] == key)
			return (long)lo;
	}
	if (L->nreal == L->cap) {
		size_t cap = L->cap ? 2 * L->cap : 16;
		double *k = realloc(L->keys, cap * sizeof *k);
		unsigned long *t;
		struct bp_group *g;
		if (!k)
			return -1;
		L->keys = k;
		t = realloc(L->trials, cap * sizeof *t);
		if (!t)
			return -1;
		L->trials = t;
		g = realloc(L->g, cap * nq * sizeof *g + 1);
		if (!g)
			return -1;
		L->g = g;
		L->cap = cap;
	}
	memmove(L->keys + lo + 1, L->keys + lo, (L->nreal - lo) * sizeof *L->keys);
	memmove(L->trials + lo + 1, L->trials + lo,
	        (L->nreal - lo) * sizeof *L->trials);
	memmove(L->g + (lo + 1) * nq, L->g + lo * nq,
	        (L->nreal - lo) * nq * sizeof *L->g);
	L->keys[lo] = key;
	L->trials[lo] = 0;
	for (i = 0; i < nq; i++)
		bp_group_init(&L->g[lo * nq + i]);
	L->nreal++;
	return (long)lo;
}

int bp_rsum_add(struct bp_rsum *r, const char *label, double key,
                const double *values)
{
	long li = bp_rsum_find(r, label), j;
	struct rlabel *L;
	size_t q;
	if (li < 0) {
		if (r->n == r->cap) {
			size_t cap = r->cap ? 2 * r->cap : 16;
			struct rlabel *nl = realloc(r->l, cap * sizeof *nl);
			if (!nl)
				return BP_ENOMEM;
			r->l = nl;
			r->cap = cap;
		}
		L = &r->l[r->n];
		memset(L, 0, sizeof *L);
		if (!(L->name = malloc(strlen(label) + 1)))
			return BP_ENOMEM;
		strcpy(L->name, label);
		li = (long)r->n++;
	}
	r->last = (size_t)li;
	L = &r->l[li];
	if ((j = rlabel_slot(L, r->nq, key)) < 0)
		return BP_ENOMEM;
	L->trials[j]++;
	for (q = 0; q < r->nq; q++)
		bp_group_add(&L->g[(size_t)j * r->nq + q], values[q]);
	return BP_OK;
}

size_t bp_rsum_nlabels(const struct bp_rsum *r)
{
	return r->n;
}

const char *bp_rsum_label(const struct bp_rsum *r, size_t label)
{
	return r->l[label].name;
}

size_t bp_rsum_nreal(const struct bp_rsum *r, size_t label)
{
	return r->l[label].nreal;
}

double bp_rsum_key(const struct bp_rsum *r, size_t label, size_t j)
{
	return r->l[label].keys[j];
}

unsigned long bp_rsum_trials(const struct bp_rsum *r, size_t label, size_t j)
{
	return r->l[label].trials[j];
}

double bp_rsum_value(const struct bp_rsum *r, size_t label, size_t j,
                     size_t q)
{
	const struct bp_group *g = &r->l[label].g[j * r->nq + q];
	return g->n ? g->mean : NAN;
}

static const double rsum_p[5] = {0.05, 0.25, 0.5, 0.75, 0.95};

/* Quantiles of x (n values, NaN among them), sorted in place. */
static void quantiles5(double *x, size_t n, double q[5])
{
	size_t k = bp_sort_numbers(x, n), i;
	for (i = 0; i < 5; i++)
		q[i] = bp_quantile_sorted(x, k, rsum_p[i]);
}

int bp_rsum_summary(const struct bp_rsum *r, size_t label, size_t q,
                    long ref, struct bp_rsummary *out)
{
	const struct rlabel *L = &r->l[label];
	struct bp_group *g = calloc(L->nreal + 1, sizeof *g);
	double *x = malloc(L->nreal * sizeof *x + 1);
	unsigned long npos = 0, nval = 0, nb = 0;
	size_t j, i;
	if (!g || !x) {
		free(g);
		free(x);
		return BP_ENOMEM;
	}
	for (j = 0; j < L->nreal; j++) {
		g[j] = L->g[j * r->nq + q];
		x[j] = g[j].n ? g[j].mean : NAN;
		if (g[j].n) {
			nval++;
			npos += g[j].mean > 0;
		}
	}
	bp_twolevel(g, L->nreal, &out->tl);
	quantiles5(x, L->nreal, out->q);
	out->pos = nval ? (double)npos / (double)nval : NAN;
	bp_wilson(npos, nval, 0.95, &out->pos_lo, &out->pos_hi);
	/* Paired ratios: the keys of both labels ascend, a merge. */
	out->pairs = 0;
	out->ratio_mean = out->ratio_lo = out->ratio_hi = NAN;
	out->beats = out->beats_lo = out->beats_hi = NAN;
	for (i = 0; i < 5; i++)
		out->ratio_q[i] = NAN;
	if (ref >= 0) {
		const struct rlabel *R = &r->l[ref];
		struct bp_acc a;
		size_t k = 0;
		bp_acc_init(&a);
		for (j = 0, i = 0; j < L->nreal && i < R->nreal;) {
			if (L->keys[j] < R->keys[i]) {
				j++;
			} else if (R->keys[i] < L->keys[j]) {
				i++;
			} else {
				double v = bp_rsum_value(r, label, j, q);
				double w = bp_rsum_value(r, (size_t)ref, i, q);
				double t = w / v;
				if (isfinite(t)) {
					x[k++] = t;
					bp_acc_add(&a, t);
					nb += t > 1;
				}
				i++;
				j++;
			}
		}
		out->pairs = k;
		if (k) {
			double hw = bp_ci95_halfwidth(bp_acc_sd(&a), a.n);
			out->ratio_mean = bp_acc_mean(&a);
			out->ratio_lo = out->ratio_mean - hw;
			out->ratio_hi = out->ratio_mean + hw;
			quantiles5(x, k, out->ratio_q);
			out->beats = (double)nb / (double)k;
			bp_wilson(nb, k, 0.95, &out->beats_lo, &out->beats_hi);
		}
	}
	free(g);
	free(x);
	return BP_OK;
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
