/*
 * table.c - a stream table read into memory (table.h), the sampling rate
 * of a table from its metadata or its time column, and the check of a
 * time column against a rate.
 */
#include "bonepose/anat.h"
#include "bonepose/error.h"
#include "bonepose/meta.h"
#include "bonepose/num.h"
#include "bonepose/stream.h"
#include "bonepose/strv.h"
#include "bonepose/table.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void bp_table_init(struct bp_table *t)
{
	memset(t, 0, sizeof *t);
}

void bp_table_free(struct bp_table *t)
{
	free(t->v);
	bp_table_init(t);
}

int bp_table_read(struct bp_table *t, struct bp_reader *r,
                  const size_t *cols, size_t ncols)
{
	return bp_table_read_text(t, r, cols, ncols, NULL, 0, NULL);
}

int bp_table_read_text(struct bp_table *t, struct bp_reader *r,
                       const size_t *cols, size_t ncols,
                       const size_t *tcols, size_t ntext,
                       struct bp_strv *text)
{
	size_t nc = bp_reader_ncols(r), j;
	int st;
	if (ncols == 0 || (!cols && ncols != nc) || (ntext && (!tcols || !text)))
		return BP_EINVAL;
	for (j = 0; cols && j < ncols; j++)
		if (cols[j] >= nc)
			return BP_EINVAL;
	for (j = 0; j < ntext; j++) {
		if (tcols[j] >= nc)
			return BP_EINVAL;
		bp_reader_set_text(r, tcols[j]);
	}
	if (t->ncols != ncols) {
		free(t->v);
		t->v = NULL;
		t->cap = 0;
	}
	t->ncols = ncols;
	t->nrows = 0;
	while ((st = bp_reader_row(r)) == BP_OK) {
		const double *v = bp_reader_values(r);
		double *row;
		if (t->nrows == t->cap) {
			size_t ncap = t->cap ? 2 * t->cap : 256;
			double *nv;
			if (ncap > (size_t)-1 / sizeof *nv / ncols)
				return BP_ENOMEM;
			nv = realloc(t->v, ncap * ncols * sizeof *nv);
			if (!nv)
				return BP_ENOMEM;
			t->v = nv;
			t->cap = ncap;
		}
		row = t->v + t->nrows * ncols;
		if (cols)
			for (j = 0; j < ncols; j++)
				row[j] = v[cols[j]];
		else
			memcpy(row, v, ncols * sizeof *row);
		for (j = 0; j < ntext; j++) {
			size_t len;
			const char *f = bp_reader_field(r, tcols[j], &len);
			if (bp_strv_pushn(text, f, len) != BP_OK)
				return BP_ENOMEM;
		}
		t->nrows++;
	}
	return st == BP_EOF ? BP_OK : st;
}

int bp_table_side(const struct bp_reader *r, int def, int *side,
                  struct bp_error *err)
{
	const char *s = bp_meta_get(bp_reader_meta(r), "side");
	*side = def;
	if (!s)
		return BP_OK;
	if (strcmp(s, "right") == 0)
		*side = BP_RIGHT;
	else if (strcmp(s, "left") == 0)
		*side = BP_LEFT;
	else
		return bp_error_at(err, BP_EPARSE, bp_reader_name(r),
		                   bp_reader_meta_line(r, "side"), "'# side:' "
		                   "must be 'right' or 'left', not '%s'", s);
	return BP_OK;
}

double bp_table_value_at(const struct bp_table *t, size_t col, double x)
{
	size_t i;
	double f, a, b;
	if (col >= t->ncols || t->nrows == 0 || !(x >= 0) ||
	    x > (double)(t->nrows - 1))
		return NAN;
	i = (size_t)floor(x);
	a = t->v[i * t->ncols + col];
	f = x - (double)i;
	if (f == 0 || i + 1 >= t->nrows)
		return a;
	b = t->v[(i + 1) * t->ncols + col];
	return a + f * (b - a);
}

double bp_table_row_at(const struct bp_table *t, size_t col, double s)
{
	size_t lo = 0, hi;
	double a, b;
	if (col >= t->ncols || t->nrows == 0)
		return NAN;
	hi = t->nrows - 1;
	a = t->v[col];
	b = t->v[hi * t->ncols + col];
	if (!(s >= a && s <= b))
		return NAN;
	if (hi == 0)
		return 0;
	/* v[lo] <= s <= v[hi] throughout. */
	while (hi - lo > 1) {
		size_t mid = lo + (hi - lo) / 2;
		if (t->v[mid * t->ncols + col] <= s)
			lo = mid;
		else
			hi = mid;
	}
	a = t->v[lo * t->ncols + col];
	b = t->v[hi * t->ncols + col];
	if (s >= b)
		return (double)hi;
	return b > a ? (double)lo + (s - a) / (b - a) : (double)lo;
}

int bp_table_rate(const struct bp_meta *m, const double *time, size_t n,
                  size_t stride, double *rate, struct bp_error *err)
{
	const char *s = m ? bp_meta_get(m, "rate") : NULL;
	size_t i, first = n, last = n, nfin = 0;
	double step, prev = NAN, dmax = 0;
	size_t ip;
	*rate = NAN;
	if (s) {
		double v;
		size_t len = strlen(s);
		while (len && (s[len - 1] == ' ' || s[len - 1] == '\t'))
			len--;
		if (bp_num_parse(s, len, &v) != BP_OK || !isfinite(v) || v <= 0)
			return bp_error_set(err, BP_EPARSE, "metadata 'rate': '%.40s' "
			                    "is not a positive rate in Hz", s);
		*rate = v;
		return BP_OK;
	}
	if (!time || stride == 0)
		return bp_error_set(err, BP_EDEGEN, "no '# rate:' metadata and no "
		                    "time column to take the sampling rate from");
	for (i = 0; i < n; i++) {
		double t = time[i * stride];
		if (!isfinite(t))
			continue;
		if (first == n)
			first = i;
		else if (!(t > prev))
			return bp_error_set(err, BP_EDEGEN, "no '# rate:' metadata, "
			                    "and the time column does not increase "
			                    "(row %zu)", i + 1);
		last = i;
		prev = t;
		nfin++;
	}
	if (nfin < 2)
		return bp_error_set(err, BP_EDEGEN, "no '# rate:' metadata, and "
		                    "fewer than 2 times to take the rate from");
	step = (time[last * stride] - time[first * stride]) /
	       (double)(last - first);
	/* Every step between consecutive finite rows, per row spanned. */
	for (i = first + 1, ip = first; i <= last; i++) {
		double t = time[i * stride];
		if (!isfinite(t))
			continue;
		dmax = fmax(dmax, fabs((t - time[ip * stride]) / (double)(i - ip) -
		                       step));
		ip = i;
	}
	if (dmax > 1e-3 * step)
		return bp_error_set(err, BP_EDEGEN, "no '# rate:' metadata, and the "
		                    "time column is not sampled at a constant rate");
	*rate = 1 / step;
	return BP_OK;
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

/* The first row from f with a finite time, or n. */
static size_t first_finite(const double *time, size_t n, size_t stride,
                           size_t f)
{
	while (f < n && !isfinite(time[f * stride]))
		f++;
	return f;
}

int bp_table_time_step(const double *time, size_t n, size_t stride,
                       double *step)
{
	size_t i, f = first_finite(time, n, stride, 0), p, nst = 0;
	double *st;
	*step = NAN;
	if (f == n)
		return BP_OK;
	st = malloc(n * sizeof *st);
	if (!st)
		return BP_ENOMEM;
	for (i = f + 1, p = f; i < n; i++) {
		double t = time[i * stride];
		if (!isfinite(t))
			continue;
		st[nst++] = (t - time[p * stride]) / (double)(i - p);
		p = i;
	}
	if (nst > 0) {
		qsort(st, nst, sizeof *st, cmp_double);
		*step = nst % 2 ? st[nst / 2]
		                : 0.5 * (st[nst / 2 - 1] + st[nst / 2]);
	}
	free(st);
	return BP_OK;
}

/* The message for row i at time t, off its place on the grid: the step
 * from the previous finite row p (kp samples where want were expected:
 * i - p, or with gaps the nearest whole number) gives it away, else the
 * steps add up to another rate (k samples from the first row f, not K). */
static int off_grid(struct bp_error *err, double t, double rate, int gaps,
                    double kp, double want, double k, double K, double span)
{
	if (!(fabs(kp - want) <= BP_TABLE_TIME_TOL) && !gaps)
		return bp_error_set(err, BP_EDEGEN, "time %.9g s is %.6g samples "
		                    "(at %.9g Hz) after the previous row's, not "
		                    "%.0f: rows %s, or not sampled at a constant "
		                    "rate", t, kp, rate, want,
		                    kp > want ? "missing"
		                              : "repeated or out of order");
	if (gaps && !(kp >= 1 - BP_TABLE_TIME_TOL))
		return bp_error_set(err, BP_EDEGEN, "time %.9g s is %.6g samples "
		                    "(at %.9g Hz) after the previous row's: rows "
		                    "repeated or out of order", t, kp, rate);
	if (!(fabs(kp - want) <= BP_TABLE_TIME_TOL))
		return bp_error_set(err, BP_EDEGEN, "time %.9g s is %.6g samples "
		                    "(at %.9g Hz) after the previous row's, not a "
		                    "whole number: not sampled at a constant rate",
		                    t, kp, rate);
	return bp_error_set(err, BP_EDEGEN, "time %.9g s is %.6g samples (at "
	                    "%.9g Hz) after the first row's, not %.0f: the time "
	                    "column's rate is %.9g Hz", t, k, rate, K, K / span);
}

/* One finite time t of the grid's walk (t0 the first finite row's, tp
 * the previous one's, rows since it): on the grid of rate from t0, one
 * sample after tp (gaps 0: rows samples; gaps 1: a whole number of at
 * least one), *K the samples from t0 so far, updated.  BP_OK, or
 * BP_EDEGEN with off_grid()'s message. */
static int grid_step(struct bp_error *err, double t, double t0, double tp,
                     double rate, int gaps, size_t rows, double *K)
{
	double k = (t - t0) * rate, kp = (t - tp) * rate,
	       want = gaps ? floor(kp + 0.5) : (double)rows;
	if (!(fabs(k - (*K + want)) <= BP_TABLE_TIME_TOL) || want < 1)
		return off_grid(err, t, rate, gaps, kp, want, k, *K + want, t - t0);
	*K += want;
	return BP_OK;
}

/* bp_table_check_time() (gaps 0) and bp_table_time_grid() (gaps 1, the
 * samples in kout when not NULL). */
static int time_grid(const double *time, size_t n, size_t stride,
                     double rate, int gaps, double *kout, size_t *row,
                     struct bp_error *err)
{
	size_t i, f, p;
	double med, Kp = 0;
	int st;
	*row = n;
	if (!isfinite(rate) || rate <= 0 || (!time && n > 0) || stride == 0)
		return bp_error_set(err, BP_EINVAL, "no rate to check the time "
		                    "column against");
	for (i = 0; kout && i < n; i++)
		kout[i] = NAN;
	if ((f = first_finite(time, n, stride, 0)) == n)
		return BP_OK;
	if ((st = bp_table_time_step(time, n, stride, &med)) != BP_OK)
		return bp_error_set(err, st, "out of memory");
	if (isnan(med)) {
		if (kout)
			kout[f] = 0;
		return BP_OK;
	}
	if (!(fabs(med * rate - 1) <= BP_TABLE_TIME_TOL))
		return bp_error_set(err, BP_EDEGEN, "disagrees with the time "
		                    "column, whose median step is %.9g s (%.9g Hz)",
		                    med, 1 / med);
	if (kout)
		kout[f] = 0;
	for (i = f + 1, p = f; i < n; i++) {
		double t = time[i * stride];
		if (!isfinite(t))
			continue;
		if (grid_step(err, t, time[f * stride], time[p * stride], rate,
		              gaps, i - p, &Kp) != BP_OK) {
			*row = i;
			return BP_EDEGEN;
		}
		if (kout)
			kout[i] = Kp;
		p = i;
	}
	return BP_OK;
}

void bp_time_check_init(struct bp_time_check *c, double rate)
{
	memset(c, 0, sizeof *c);
	c->rate = rate;
}

int bp_time_check_row(struct bp_time_check *c, double t,
                      struct bp_error *err)
{
	size_t i = c->rows++;
	int st;
	if (!isfinite(t))
		return BP_OK;
	if (!(isfinite(c->rate) && c->rate > 0))
		return bp_error_set(err, BP_EINVAL, "no rate to check the time "
		                    "column against");
	if (!c->started) {
		c->started = 1;
		c->t0 = c->tp = t;
		c->p = i;
		return BP_OK;
	}
	st = grid_step(err, t, c->t0, c->tp, c->rate, 0, i - c->p, &c->k);
	c->tp = t;
	c->p = i;
	return st;
}

int bp_table_check_time(const double *time, size_t n, size_t stride,
                        double rate, size_t *row, struct bp_error *err)
{
	return time_grid(time, n, stride, rate, 0, NULL, row, err);
}

int bp_table_time_grid(const double *time, size_t n, size_t stride,
                       double rate, double *k, size_t *row,
                       struct bp_error *err)
{
	return time_grid(time, n, stride, rate, 1, k, row, err);
}
