/*
 * pattern.c - gait patterns read from a stream and interpolated with a
 * periodic cubic spline (pattern.h).
 */
#include "bonepose/error.h"
#include "bonepose/stream.h"
#include "bonepose/table.h"
#include "pattern.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct bp_pattern {
	size_t n, ncols;
	double *x;           /* percent, n samples, x[n-1] = x[0] + 100 */
	double **y;          /* per column: n values, or NULL if absent */
	gsl_interp **interp; /* per column */
};

void bp_pattern_free(struct bp_pattern *p)
{
	size_t k;
	if (!p)
		return;
	for (k = 0; k < p->ncols; k++) {
		if (p->interp && p->interp[k])
			gsl_interp_free(p->interp[k]);
		if (p->y)
			free(p->y[k]);
	}
	free(p->interp);
	free(p->y);
	free(p->x);
	free(p);
}

/* The rows of tab (the cycle, then the columns present: column k at
 * at[k], or absent at 0) into p->x and p->y, with room for the sample
 * that closes the period; row n was line hl + 1 + n of file. */
static int take_rows(struct bp_pattern *p, const struct bp_table *tab,
                     const size_t *at, const char *const *cols,
                     const char *file, long hl, struct bp_error *err)
{
	size_t k, n;
	p->x = malloc((tab->nrows + 1) * sizeof *p->x);
	if (!p->x)
		return bp_error_set(err, BP_ENOMEM, "out of memory");
	for (k = 0; k < p->ncols; k++) {
		if (!at[k])
			continue;
		p->y[k] = malloc((tab->nrows + 1) * sizeof *p->y[k]);
		if (!p->y[k])
			return bp_error_set(err, BP_ENOMEM, "out of memory");
	}
	for (n = 0; n < tab->nrows; n++) {
		const double *v = tab->v + n * tab->ncols;
		long line = hl + 1 + (long)n;
		if (!isfinite(v[0]) || (n == 0 && v[0] != 0) ||
		    (n > 0 && !(v[0] > p->x[n - 1])) || v[0] > 100)
			return bp_error_at(err, BP_EPARSE, file, line, "'cycle' "
			                   "must increase strictly from 0 to at "
			                   "most 100 (got %g)", v[0]);
		p->x[n] = v[0];
		for (k = 0; k < p->ncols; k++) {
			double y;
			if (!at[k])
				continue;
			y = v[at[k]];
			if (!isfinite(y))
				return bp_error_at(err, BP_EPARSE, file, line,
				                   "column '%s': a missing value",
				                   cols[k]);
			/* A joint angle lies within half a turn either way
			 * (beyond it, 1080 deg would pass for 0). */
			if (fabs(y) > BP_PATTERN_MAX_DEG)
				return bp_error_at(err, BP_ERANGE, file, line,
				                   "column '%s': %g deg is not a "
				                   "joint angle (at most %g either "
				                   "way)", cols[k], y,
				                   BP_PATTERN_MAX_DEG);
			p->y[k][n] = y;
		}
	}
	return BP_OK;
}

/* Close the period of the n samples (at 100 %, the first sample's values,
 * or the mean of the two ends when the last is at 100) and build the
 * splines. */
static int close_period(struct bp_pattern *p, size_t n, const size_t *at,
                        const char *const *cols, const char *file,
                        struct bp_error *err)
{
	size_t k;
	if (p->x[n - 1] != 100) {
		p->x[n] = 100;
		for (k = 0; k < p->ncols; k++)
			if (at[k])
				p->y[k][n] = p->y[k][0];
		n++;
	} else {
		for (k = 0; k < p->ncols; k++)
			if (at[k])
				p->y[k][0] = p->y[k][n - 1] =
					0.5 * (p->y[k][0] + p->y[k][n - 1]);
	}
	p->n = n;
	for (k = 0; k < p->ncols; k++) {
		if (!at[k])
			continue;
		p->interp[k] = gsl_interp_alloc(gsl_interp_cspline_periodic, n);
		if (!p->interp[k])
			return bp_error_set(err, BP_ENOMEM, "out of memory");
		if (gsl_interp_init(p->interp[k], p->x, p->y[k], n) !=
		    GSL_SUCCESS)
			return bp_error_at(err, BP_EPARSE, file, 0, "column '%s': "
			                   "the periodic spline could not be "
			                   "built", cols[k]);
	}
	return BP_OK;
}

int bp_pattern_read(struct bp_pattern **out, const char *path,
                    const char *const *cols, size_t ncols, int *present,
                    struct bp_error *err)
{
	static const char *const cycle[1] = {"cycle"};
	struct bp_reader *r;
	struct bp_pattern *p;
	struct bp_table tab;
	size_t *ci = NULL, *at = NULL, k, n, nc = 1;
	long hl;
	int st;

	*out = NULL;
	bp_table_init(&tab);
	st = bp_reader_open_kind(&r, path, "pattern", err);
	if (st != BP_OK)
		return st;
	p = calloc(1, sizeof *p);
	ci = calloc(ncols + 1, sizeof *ci);   /* cycle, then those present */
	at = calloc(ncols + 1, sizeof *at);   /* column k's place in ci, or 0 */
	if (!p || !ci || !at)
		goto nomem;
	st = bp_reader_require(r, cycle, 1, ci, err);
	if (st != BP_OK)
		goto fail;
	p->ncols = ncols;
	p->y = calloc(ncols ? ncols : 1, sizeof *p->y);
	p->interp = calloc(ncols ? ncols : 1, sizeof *p->interp);
	if (!p->y || !p->interp)
		goto nomem;
	for (k = 0; k < ncols; k++) {
		long c = bp_reader_find(r, cols[k]);
		if (present)
			present[k] = c >= 0;
		if (c >= 0) {
			at[k] = nc;
			ci[nc++] = (size_t)c;
		}
	}
	hl = bp_reader_header_line(r);
	st = bp_table_read(&tab, r, ci, nc);
	if (st != BP_OK) {
		if (st == BP_ENOMEM)
			goto nomem;
		bp_error_set(err, st, "%s", bp_reader_error(r));
		goto fail;
	}
	st = take_rows(p, &tab, at, cols, bp_reader_name(r), hl, err);
	if (st != BP_OK)
		goto fail;
	n = tab.nrows;
	if (n < 3 || (n < 4 && p->x[n - 1] == 100)) {
		bp_error_at(err, BP_EPARSE, bp_reader_name(r),
		            bp_reader_line(r), "a pattern needs at least 3 "
		            "samples in the cycle");
		st = BP_EPARSE;
		goto fail;
	}
	st = close_period(p, n, at, cols, bp_reader_name(r), err);
	if (st != BP_OK)
		goto fail;
	bp_reader_close(r);
	bp_table_free(&tab);
	free(ci);
	free(at);
	*out = p;
	return BP_OK;
nomem:
	bp_error_set(err, BP_ENOMEM, "out of memory");
	st = BP_ENOMEM;
fail:
	bp_reader_close(r);
	bp_table_free(&tab);
	free(ci);
	free(at);
	bp_pattern_free(p);
	return st;
}

double bp_pattern_eval(const struct bp_pattern *p, size_t k, double phase)
{
	double x, y;
	if (k >= p->ncols || !p->interp[k] || !isfinite(phase))
		return NAN;
	x = 100.0 * (phase - floor(phase));
	if (x >= 100)
		x = 0;
	if (gsl_interp_eval_e(p->interp[k], p->x, p->y[k], x, NULL, &y) !=
	    GSL_SUCCESS)
		return NAN;
	return y;
}

size_t bp_pattern_size(const struct bp_pattern *p)
{
	return p->n;
}
