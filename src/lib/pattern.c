/*
 * pattern.c - gait patterns read from a stream and interpolated with a
 * periodic cubic spline (pattern.h).
 */
#include "bonepose/error.h"
#include "bonepose/stream.h"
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

static int grow(double **a, size_t n)
{
	double *b = realloc(*a, n * sizeof *b);
	if (!b)
		return BP_ENOMEM;
	*a = b;
	return BP_OK;
}

int bp_pattern_read(struct bp_pattern **out, const char *path,
                    const char *const *cols, size_t ncols, int *present,
                    struct bp_error *err)
{
	struct bp_reader *r;
	struct bp_pattern *p;
	long xc, *yc = NULL;
	size_t k, cap = 0, n = 0;
	int st;

	*out = NULL;
	st = bp_reader_open_kind(&r, path, "pattern", err);
	if (st != BP_OK)
		return st;
	xc = bp_reader_find(r, "cycle");
	if (xc < 0) {
		bp_error_at(err, BP_EPARSE, bp_reader_name(r),
		            bp_reader_line(r), "required column 'cycle' missing");
		bp_reader_close(r);
		return BP_EPARSE;
	}
	p = calloc(1, sizeof *p);
	yc = calloc(ncols ? ncols : 1, sizeof *yc);
	if (!p || !yc)
		goto nomem;
	p->ncols = ncols;
	p->y = calloc(ncols ? ncols : 1, sizeof *p->y);
	p->interp = calloc(ncols ? ncols : 1, sizeof *p->interp);
	if (!p->y || !p->interp)
		goto nomem;
	for (k = 0; k < ncols; k++) {
		yc[k] = bp_reader_find(r, cols[k]);
		if (present)
			present[k] = yc[k] >= 0;
	}
	for (;;) {
		double *v;
		st = bp_reader_row(r);
		if (st == BP_EOF)
			break;
		if (st != BP_OK) {
			bp_error_set(err, st, "%s", bp_reader_error(r));
			goto fail;
		}
		v = bp_reader_values(r);
		if (n + 2 > cap) {
			cap = cap ? 2 * cap : 64;
			if (grow(&p->x, cap) != BP_OK)
				goto nomem;
			for (k = 0; k < ncols; k++)
				if (yc[k] >= 0 && grow(&p->y[k], cap) != BP_OK)
					goto nomem;
		}
		if (!isfinite(v[xc]) || (n == 0 && v[xc] != 0) ||
		    (n > 0 && !(v[xc] > p->x[n - 1])) || v[xc] > 100) {
			bp_error_at(err, BP_EPARSE, bp_reader_name(r),
			            bp_reader_line(r), "'cycle' must increase "
			            "strictly from 0 to at most 100 (got %g)",
			            v[xc]);
			st = BP_EPARSE;
			goto fail;
		}
		p->x[n] = v[xc];
		for (k = 0; k < ncols; k++) {
			if (yc[k] < 0)
				continue;
			if (!isfinite(v[yc[k]])) {
				bp_error_at(err, BP_EPARSE, bp_reader_name(r),
				            bp_reader_line(r),
				            "column '%s': a missing value",
				            cols[k]);
				st = BP_EPARSE;
				goto fail;
			}
			/* A joint angle lies within half a turn either way
			 * (beyond it, 1080 deg would pass for 0). */
			if (fabs(v[yc[k]]) > BP_PATTERN_MAX_DEG) {
				bp_error_at(err, BP_ERANGE, bp_reader_name(r),
				            bp_reader_line(r),
				            "column '%s': %g deg is not a joint "
				            "angle (at most %g either way)", cols[k],
				            v[yc[k]], BP_PATTERN_MAX_DEG);
				st = BP_ERANGE;
				goto fail;
			}
			p->y[k][n] = v[yc[k]];
		}
		n++;
	}
	if (n < 3 || (n < 4 && p->x[n - 1] == 100)) {
		bp_error_at(err, BP_EPARSE, bp_reader_name(r),
		            bp_reader_line(r), "a pattern needs at least 3 "
		            "samples in the cycle");
		st = BP_EPARSE;
		goto fail;
	}
	/* Close the period. */
	if (p->x[n - 1] != 100) {
		p->x[n] = 100;
		for (k = 0; k < ncols; k++)
			if (yc[k] >= 0)
				p->y[k][n] = p->y[k][0];
		n++;
	} else {
		for (k = 0; k < ncols; k++)
			if (yc[k] >= 0)
				p->y[k][0] = p->y[k][n - 1] =
					0.5 * (p->y[k][0] + p->y[k][n - 1]);
	}
	p->n = n;
	for (k = 0; k < ncols; k++) {
		if (yc[k] < 0)
			continue;
		p->interp[k] = gsl_interp_alloc(gsl_interp_cspline_periodic, n);
		if (!p->interp[k])
			goto nomem;
		if (gsl_interp_init(p->interp[k], p->x, p->y[k], n) !=
		    GSL_SUCCESS) {
			bp_error_at(err, BP_EPARSE, bp_reader_name(r), 0,
			            "column '%s': the periodic spline could "
			            "not be built", cols[k]);
			st = BP_EPARSE;
			goto fail;
		}
	}
	bp_reader_close(r);
	free(yc);
	*out = p;
	return BP_OK;
nomem:
	bp_error_set(err, BP_ENOMEM, "out of memory");
	st = BP_ENOMEM;
fail:
	bp_reader_close(r);
	free(yc);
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
