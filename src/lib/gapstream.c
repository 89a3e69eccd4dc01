/*
 * gapstream.c - the streaming gap filler of gapfill.h: rows arrive one at
 * a time; each point's gaps are tracked as they open and close, and a gap
 * is filled, once its context after it has arrived, by the whole-table
 * functions (bp_gapfill_fill(), bp_gapfill_rigid()) applied to a slice
 * holding that gap and its context only.  Rows go out in order as soon as
 * no gap that may still be filled covers them, so memory is bounded by
 * the longest gap filled plus the context.
 */
#include "bonepose/error.h"
#include "gapfill.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum gstate {
	G_RUN,     /* in a run of seen samples */
	G_OPEN,    /* in a gap that may still be filled */
	G_LEFT,    /* in a gap that will be left (at the start, or too long) */
	G_PENDING  /* after a gap that may be filled, awaiting its context */
};

struct pstate {
	enum gstate st;
	size_t run_start;   /* first row of the current (or last) seen run */
	size_t before;      /* first row of the run before the gap */
	size_t gs, ge;      /* the gap's first row, the first row after it */
	int left_edge;      /* G_LEFT: 1 at the start, 0 too long */
	size_t ctx;         /* context rows the point's methods need */
	size_t filled, left;
};

struct bp_gapfill_stream {
	size_t ncols, npts;
	struct bp_gapfill_point *pts;
	struct pstate *ps;
	struct bp_gapfill_stream_opts o;
	size_t ctxmax;
	double *orig, *out;  /* rows base .. nread - 1 */
	size_t cap;          /* rows of room in each */
	size_t base, nread, next; /* next: the next row to give */
	int ended;
	double *work;        /* slices: (maxdonors + 2) x 3 x slice rows */
	size_t workrows;
	const double **dptr; /* donor pointers into work */
	size_t maxdonors;
	struct bp_gapfill_stream_diag d;
};

void bp_gapfill_stream_opts_default(struct bp_gapfill_stream_opts *o)
{
	o->maxlen = 10;
	o->window = 10;
	o->nref = 10;
}

void bp_gapfill_stream_free(struct bp_gapfill_stream *s)
{
	if (!s)
		return;
	free(s->pts);
	free(s->ps);
	free(s->orig);
	free(s->out);
	free(s->work);
	free(s->dptr);
	free(s);
}

static int method_ok(int m)
{
	return m == BP_GAPFILL_LINEAR || m == BP_GAPFILL_SPLINE;
}

int bp_gapfill_stream_new(struct bp_gapfill_stream **sp, size_t ncols,
                          const struct bp_gapfill_point *pts, size_t npts,
                          const struct bp_gapfill_stream_opts *opts)
{
	struct bp_gapfill_stream *s;
	size_t k, j;
	*sp = NULL;
	if (!pts || npts == 0 || ncols < 3)
		return BP_EINVAL;
	s = calloc(1, sizeof *s);
	if (!s)
		return BP_ENOMEM;
	if (opts)
		s->o = *opts;
	else
		bp_gapfill_stream_opts_default(&s->o);
	s->d.rigid_spread = NAN;
	if (s->o.maxlen == 0 || s->o.window < 2 || s->o.nref == 0) {
		free(s);
		return BP_EINVAL;
	}
	s->ncols = ncols;
	s->npts = npts;
	for (k = 0; k < npts; k++) {
		const struct bp_gapfill_point *p = &pts[k];
		if (p->col > ncols - 3)
			goto inval;
		if (p->method == BP_GAPFILL_RIGID) {
			if (p->ndonors < 3 || !p->donors ||
			    (p->fallback != BP_GAPFILL_NONE && !method_ok(p->fallback)))
				goto inval;
			for (j = 0; j < p->ndonors; j++)
				if (p->donors[j] > ncols - 3 || p->donors[j] == p->col)
					goto inval;
			if (p->ndonors > s->maxdonors)
				s->maxdonors = p->ndonors;
		} else if (!method_ok(p->method)) {
			goto inval;
		}
	}
	s->pts = malloc(npts * sizeof *s->pts);
	s->ps = calloc(npts, sizeof *s->ps);
	s->dptr = malloc((s->maxdonors + 1) * sizeof *s->dptr);
	if (!s->pts || !s->ps || !s->dptr) {
		bp_gapfill_stream_free(s);
		return BP_ENOMEM;
	}
	memcpy(s->pts, pts, npts * sizeof *s->pts);
	for (k = 0; k < npts; k++) {
		const struct bp_gapfill_point *p = &s->pts[k];
		size_t c = 1;
		if (p->method == BP_GAPFILL_SPLINE ||
		    (p->method == BP_GAPFILL_RIGID &&
		     p->fallback == BP_GAPFILL_SPLINE))
			c = s->o.window;
		if (p->method == BP_GAPFILL_RIGID && s->o.nref > c)
			c = s->o.nref;
		s->ps[k].ctx = c;
		s->ps[k].st = G_RUN;
		if (c > s->ctxmax)
			s->ctxmax = c;
	}
	*sp = s;
	return BP_OK;
inval:
	free(s);
	return BP_EINVAL;
}

static double *orow(struct bp_gapfill_stream *s, size_t i)
{
	return s->orig + (i - s->base) * s->ncols;
}

static double *wrow(struct bp_gapfill_stream *s, size_t i)
{
	return s->out + (i - s->base) * s->ncols;
}

static int seen(const double *row, size_t col)
{
	return isfinite(row[col]) && isfinite(row[col + 1]) &&
	       isfinite(row[col + 2]);
}

/* Set point k of row i of the output missing (all three coordinates). */
static void blank(struct bp_gapfill_stream *s, size_t k, size_t i)
{
	double *w = wrow(s, i) + s->pts[k].col;
	w[0] = w[1] = w[2] = NAN;
}

/* Copy point col of rows lo .. hi - 1 of the original into a contiguous
 * array of stride 3. */
static void slice(struct bp_gapfill_stream *s, size_t col, size_t lo,
                  size_t hi, double *dst)
{
	size_t i;
	for (i = lo; i < hi; i++)
		memcpy(dst + 3 * (i - lo), orow(s, i) + col, 3 * sizeof *dst);
}

/* Room for slices of n rows. */
static int work_room(struct bp_gapfill_stream *s, size_t n)
{
	double *w;
	if (n <= s->workrows)
		return BP_OK;
	w = realloc(s->work, (s->maxdonors + 2) * 3 * n * sizeof *w);
	if (!w)
		return BP_ENOMEM;
	s->work = w;
	s->workrows = n;
	return BP_OK;
}

/* Interpolate the gap of a slice x of n rows (stride 3) by method. */
static int interp(double *x, size_t n, int method, size_t window,
                  struct bp_gapfill_diag *gd)
{
	struct bp_gapfill_opts go;
	go.method = method;
	go.maxlen = BP_GAPFILL_NOLIMIT;
	go.window = window;
	return bp_gapfill_fill(x, n, 3, 3, &go, gd);
}

/*
 * Fill the gap gs .. ge - 1 of point k, whose run before starts at row
 * `before` and whose context after ends before row hi (exclusive).
 */
static int fill_gap(struct bp_gapfill_stream *s, size_t k, size_t before,
                    size_t gs, size_t ge, size_t hi)
{
	const struct bp_gapfill_point *p = &s->pts[k];
	struct pstate *q = &s->ps[k];
	size_t lo = gs - before > q->ctx ? gs - q->ctx : before;
	size_t n = hi - lo, i, j, nfill = 0;
	double *x;
	int st;
	if ((st = work_room(s, n)) != BP_OK)
		return st;
	x = s->work;
	slice(s, p->col, lo, hi, x);
	if (p->method == BP_GAPFILL_RIGID) {
		struct bp_rigid_opts ro;
		struct bp_rigid_diag rd;
		for (j = 0; j < p->ndonors; j++) {
			double *dj = s->work + 3 * n * (j + 1);
			slice(s, p->donors[j], lo, hi, dj);
			s->dptr[j] = dj;
		}
		ro.maxlen = BP_GAPFILL_NOLIMIT;
		ro.nref = s->o.nref;
		st = bp_gapfill_rigid(x, s->dptr, p->ndonors, n, 3, &ro, &rd);
		if (st != BP_OK)
			return st;
		if (rd.gaps_filled == 1) {
			s->d.filled_rigid++;
			s->d.rigid_spread = isnan(s->d.rigid_spread)
			                            ? rd.spread
			                            : fmax(s->d.rigid_spread, rd.spread);
		} else if (p->fallback != BP_GAPFILL_NONE) {
			struct bp_gapfill_diag gd;
			slice(s, p->col, lo, hi, x);
			st = interp(x, n, p->fallback, s->o.window, &gd);
			if (st != BP_OK)
				return st;
			s->d.filled_fallback++;
		} else if (rd.frames_filled > 0) {
			s->d.partial_rigid++;
		} else {
			s->d.left_nodonors++;
		}
	} else {
		struct bp_gapfill_diag gd;
		st = interp(x, n, p->method, s->o.window, &gd);
		if (st != BP_OK)
			return st;
		if (gd.filled_spline)
			s->d.filled_spline++;
		else if (gd.spline_fallback)
			s->d.spline_as_linear++;
		else
			s->d.filled_linear++;
	}
	for (i = gs; i < ge; i++) {
		const double *v = x + 3 * (i - lo);
		memcpy(wrow(s, i) + p->col, v, 3 * sizeof *v);
		if (isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]))
			nfill++;
		else
			blank(s, k, i);
	}
	q->filled += nfill;
	q->left += (ge - gs) - nfill;
	s->d.samples_filled += nfill;
	s->d.samples_left += (ge - gs) - nfill;
	return BP_OK;
}

/* Point k's gap is left: rows gs .. end - 1 so far are blanked. */
static void leave(struct bp_gapfill_stream *s, size_t k, int edge)
{
	struct pstate *q = &s->ps[k];
	size_t i;
	for (i = q->gs; i < s->nread; i++)
		blank(s, k, i);
	q->st = G_LEFT;
	q->left_edge = edge;
	s->d.gaps++;
	if (edge)
		s->d.left_edge++;
	else
		s->d.left_long++;
	q->left += s->nread - q->gs;
	s->d.samples_left += s->nread - q->gs;
}

/* The first row still needed as data, and the first not given out yet. */
static size_t keep_from(const struct bp_gapfill_stream *s)
{
	size_t k, lo = s->next;
	if (s->nread > s->ctxmax && s->nread - s->ctxmax < lo)
		lo = s->nread - s->ctxmax;
	else if (s->nread <= s->ctxmax)
		lo = 0;
	for (k = 0; k < s->npts; k++) {
		const struct pstate *q = &s->ps[k];
		if (q->st == G_OPEN || q->st == G_PENDING) {
			size_t b = q->gs - q->before > q->ctx ? q->gs - q->ctx
			                                      : q->before;
			if (b < lo)
				lo = b;
		}
	}
	return lo < s->base ? s->base : lo;
}

/* Room for one more row: drop the rows no longer needed, else grow. */
static int row_room(struct bp_gapfill_stream *s)
{
	size_t keep, drop, held, nc;
	double *a, *b;
	if (s->nread - s->base < s->cap)
		return BP_OK;
	keep = keep_from(s);
	drop = keep - s->base;
	held = s->nread - keep;
	if (drop > 0 && held < s->cap) {
		memmove(s->orig, s->orig + drop * s->ncols,
		        held * s->ncols * sizeof *s->orig);
		memmove(s->out, s->out + drop * s->ncols,
		        held * s->ncols * sizeof *s->out);
		s->base = keep;
		/* Keep dropping cheap: move only when at least half is free. */
		if (2 * held <= s->cap)
			return BP_OK;
	}
	nc = s->cap ? 2 * s->cap : 64;
	if (nc > (size_t)-1 / sizeof *a / s->ncols)
		return BP_ENOMEM;
	a = realloc(s->orig, nc * s->ncols * sizeof *a);
	if (!a)
		return BP_ENOMEM;
	s->orig = a;
	b = realloc(s->out, nc * s->ncols * sizeof *b);
	if (!b)
		return BP_ENOMEM;
	s->out = b;
	s->cap = nc;
	return BP_OK;
}

int bp_gapfill_stream_push(struct bp_gapfill_stream *s, const double *row)
{
	size_t k, i;
	int st;
	if (s->ended)
		return BP_EINVAL;
	if ((st = row_room(s)) != BP_OK)
		return st;
	i = s->nread++;
	memcpy(orow(s, i), row, s->ncols * sizeof *row);
	memcpy(wrow(s, i), row, s->ncols * sizeof *row);
	for (k = 0; k < s->npts; k++) {
		struct pstate *q = &s->ps[k];
		int sn = seen(row, s->pts[k].col);
		switch (q->st) {
		case G_PENDING:
			if (!sn) {
				/* The next gap starts: the context after ends here. */
				if ((st = fill_gap(s, k, q->before, q->gs, q->ge, i)) !=
				    BP_OK)
					return st;
				q->before = q->ge;
				q->gs = i;
				q->st = G_OPEN;
			} else if (i + 1 - q->ge >= q->ctx) {
				if ((st = fill_gap(s, k, q->before, q->gs, q->ge,
				                   i + 1)) != BP_OK)
					return st;
				q->st = G_RUN;
				q->run_start = q->ge;
			}
			break;
		case G_RUN:
			if (!sn) {
				q->before = q->run_start;
				q->gs = i;
				q->st = G_OPEN;
				if (i == 0)
					leave(s, k, 1);
			}
			break;
		case G_OPEN:
			if (sn) {
				s->d.gaps++;
				q->ge = i;
				q->st = G_PENDING;
				if (q->ctx <= 1) {
					if ((st = fill_gap(s, k, q->before, q->gs, q->ge,
					                   i + 1)) != BP_OK)
						return st;
					q->st = G_RUN;
					q->run_start = i;
				}
			} else if (i + 1 - q->gs > s->o.maxlen) {
				leave(s, k, 0);
			}
			break;
		case G_LEFT:
			if (sn) {
				q->st = G_RUN;
				q->run_start = i;
			} else {
				blank(s, k, i);
				q->left++;
				s->d.samples_left++;
			}
			break;
		}
	}
	return BP_OK;
}

int bp_gapfill_stream_end(struct bp_gapfill_stream *s)
{
	size_t k;
	int st;
	if (s->ended)
		return BP_OK;
	for (k = 0; k < s->npts; k++) {
		struct pstate *q = &s->ps[k];
		if (q->st == G_PENDING) {
			if ((st = fill_gap(s, k, q->before, q->gs, q->ge, s->nread)) !=
			    BP_OK)
				return st;
			q->st = G_RUN;
		} else if (q->st == G_OPEN) {
			/* It touches the end: never extrapolated. */
			leave(s, k, 1);
		} else if (q->st == G_LEFT && !q->left_edge) {
			/* A gap too long that reaches the end is counted as one at
			 * the end, as bp_gapfill_fill() counts it. */
			s->d.left_long--;
			s->d.left_edge++;
			q->left_edge = 1;
		}
	}
	s->ended = 1;
	return BP_OK;
}

int bp_gapfill_stream_pop(struct bp_gapfill_stream *s, double *row)
{
	size_t k, lim = s->nread;
	if (!s->ended)
		for (k = 0; k < s->npts; k++) {
			const struct pstate *q = &s->ps[k];
			if ((q->st == G_OPEN || q->st == G_PENDING) && q->gs < lim)
				lim = q->gs;
		}
	if (s->next >= lim)
		return 0;
	memcpy(row, wrow(s, s->next), s->ncols * sizeof *row);
	s->next++;
	return 1;
}

void bp_gapfill_stream_diag(const struct bp_gapfill_stream *s,
                            struct bp_gapfill_stream_diag *d)
{
	*d = s->d;
}

void bp_gapfill_stream_point(const struct bp_gapfill_stream *s, size_t k,
                             size_t *filled, size_t *left)
{
	if (k >= s->npts) {
		*filled = *left = 0;
		return;
	}
	*filled = s->ps[k].filled;
	*left = s->ps[k].left;
}
