/*
 * bpslice - a part of each table of a stream: between two times, frames
 * or events, or one frame; or the mean of that part as one row (a static
 * trial taken from a walk).  See bpslice(1).
 *
 * Each table is read twice (the reader rewinds it, spooling a pipe): once
 * to find the rows of the slice, once to write them, so that the events
 * written are those within the slice whatever bounds it; memory is
 * constant in the rows.
 */
#include "bpprog.h"
#include "events.h"
#include "bonepose/stats.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void usage(void)
{
	printf(
"Usage: bpslice [OPTION]... [FILE]\n"
"Write a part of each table of a bonepose stream (FILE or standard input)\n"
"with a time column: the rows from --from to --to (both included), or the\n"
"one row nearest --at; with --mean, that part's mean as one row (a static\n"
"trial from a frame or a window of a walk).  A bound is a time in seconds\n"
"(1.25), a frame (120f), 'start', 'end', or an event of the table's\n"
"metadata, SIDE.KIND#N (the Nth, from 1; #-1 the last), with an offset\n"
"in seconds (right.foot-strike#1-0.05).\n"
"\n"
"  -f, --from=WHEN       the first row [start]\n"
"  -t, --to=WHEN         the last row [end]\n"
"  -a, --at=WHEN         the one row nearest WHEN instead\n"
"  -m, --mean            the mean of the rows' every column, missing values\n"
"                        left out, as one row (a static)\n"
"  -o, --output=FILE     write to FILE instead of standard output\n"
"  -q, --quiet           no summary on standard error\n"
"  -h, --help            this help, then exit\n"
"  -V, --version         version, then exit\n"
"\n"
"The rows keep their frame and time; the events within the slice stay in\n"
"its metadata.  See bpslice(1), bonepose(7).\n");
	exit(BP_EXIT_OK);
}

enum when_kind { W_TIME, W_FRAME, W_EVENT, W_START, W_END };

struct when {
	enum when_kind kind;
	double v;             /* time (s) or frame */
	char side[BP_EVENT_SIDE_MAX], label[BP_EVENT_LABEL_MAX];
	long nth;             /* W_EVENT: from 1, or negative from the end */
	double offset;        /* W_EVENT: s */
	const char *text, *opt;
};

struct cmdline {
	struct when from, to, at;
	int has_at, mean;
	const char *output, *input;
};

/* A number that is the whole of s[0..n). */
static int number(const char *s, size_t n, double *v)
{
	return n > 0 && bp_num_parse(s, n, v) == BP_OK && isfinite(*v);
}

static void parse_when(const char *opt, const char *arg, struct when *w)
{
	size_t n = strlen(arg);
	const char *hash, *dot;
	memset(w, 0, sizeof *w);
	w->text = arg;
	w->opt = opt;
	if (strcmp(arg, "start") == 0) {
		w->kind = W_START;
		return;
	}
	if (strcmp(arg, "end") == 0) {
		w->kind = W_END;
		return;
	}
	if (n > 1 && arg[n - 1] == 'f' && number(arg, n - 1, &w->v)) {
		if (w->v != floor(w->v))
			bp_fatal_usage("%s: '%s': a frame is a whole number", opt, arg);
		w->kind = W_FRAME;
		return;
	}
	if (number(arg, n, &w->v)) {
		w->kind = W_TIME;
		return;
	}
	/* SIDE.KIND[#N][(+|-)S] */
	w->kind = W_EVENT;
	w->nth = 1;
	dot = strchr(arg, '.');
	hash = strchr(arg, '#');
	{
		const char *end = hash ? hash : arg + n, *sign = NULL, *p;
		double off;
		/* An offset is a sign and a number that end the bound: the
		 * kind may hold dashes (foot-strike). */
		if (!hash && dot)
			for (p = dot + 2; *p && !sign; p++)
				if ((*p == '+' || *p == '-') &&
				    number(p, strlen(p), &off))
					sign = p;
		if (sign && !hash)
			end = sign;
		if (!dot || dot == arg || dot + 1 >= end ||
		    (size_t)(dot - arg) >= sizeof w->side ||
		    (size_t)(end - dot - 1) >= sizeof w->label)
			bp_fatal_usage("%s: '%s' is not a time (s), a frame (120f), "
			               "start, end or an event SIDE.KIND#N", opt, arg);
		memcpy(w->side, arg, (size_t)(dot - arg));
		memcpy(w->label, dot + 1, (size_t)(end - dot - 1));
		if (hash) {
			char *e;
			w->nth = strtol(hash + 1, &e, 10);
			if (e == hash + 1 || w->nth == 0)
				bp_fatal_usage("%s: '%s': #N counts events from 1 (or from "
				               "the end, -1 the last)", opt, arg);
			sign = *e ? e : NULL;
			if (sign && *sign != '+' && *sign != '-')
				bp_fatal_usage("%s: '%s': after #N, an offset +S or -S "
				               "seconds", opt, arg);
		}
		if (sign && !number(sign, strlen(sign), &w->offset))
			bp_fatal_usage("%s: '%s': the offset '%s' is not a number of "
			               "seconds", opt, arg, sign);
	}
}

static void parse_args(struct cmdline *c, int argc, char **argv)
{
	static const struct option longopts[] = {
		{"at", required_argument, NULL, 'a'},
		{"from", required_argument, NULL, 'f'},
		{"mean", no_argument, NULL, 'm'},
		{"to", required_argument, NULL, 't'},
		BP_CLI_COMMON_LONGOPTS,
		{NULL, 0, NULL, 0}};
	int ch, ft = 0;
	memset(c, 0, sizeof *c);
	c->from.kind = W_START;
	c->to.kind = W_END;
	while ((ch = getopt_long(argc, argv, "a:f:hmo:qt:V", longopts, NULL)) !=
	       -1) {
		switch (ch) {
		case 'a':
			parse_when("--at", optarg, &c->at);
			c->has_at = 1;
			break;
		case 'f':
			parse_when("--from", optarg, &c->from);
			ft = 1;
			break;
		case 'm':
			c->mean = 1;
			break;
		case 't':
			parse_when("--to", optarg, &c->to);
			ft = 1;
			break;
		default:
			bp_cli_common_option_or_exit(ch, optarg, &c->output, usage);
		}
	}
	if (c->has_at && ft)
		bp_fatal_usage("--at is one row: not with --from or --to");
	if (c->has_at && (c->at.kind == W_START || c->at.kind == W_END))
		bp_fatal_usage("--at: a time, a frame or an event (for the first or "
		               "last row, --at 0f or --from end)");
	bp_cli_operand_or_die(argc, argv, optind, &c->input);
}

/* ---- one table ------------------------------------------------------- */

/* "1st", "2nd", "3rd", "4th" ... */
static const char *ordinal(long n)
{
	static char b[64];
	long a = n < 0 ? -n : n;
	const char *suf = a % 100 >= 11 && a % 100 <= 13 ? "th" :
	                  a % 10 == 1 ? "st" : a % 10 == 2 ? "nd" :
	                  a % 10 == 3 ? "rd" : "th";
	if (n < 0)
		snprintf(b, sizeof b, "%ld%s from the end", a, suf);
	else
		snprintf(b, sizeof b, "%ld%s", a, suf);
	return b;
}

/* The time of an event bound in the table's events e. */
static double event_time(const struct bp_reader *r, const struct bp_events *e,
                         const struct when *w)
{
	size_t n = bp_events_times(e, w->side, w->label, NULL, 0), k;
	double *ts, t;
	if ((size_t)(w->nth < 0 ? -w->nth : w->nth) > n) {
		char *has = bp_events_present_or_die(e);
		bp_fatal_at(bp_reader_name(r), bp_reader_header_line(r), "%s %s: "
		            "the table has %zu events.%s.%s, not a %s; it has: %s",
		            w->opt, w->text, n, w->side, w->label, ordinal(w->nth),
		            has);
	}
	if (!(ts = malloc((n + 1) * sizeof *ts)))
		bp_fatal_nomem();
	bp_events_times(e, w->side, w->label, ts, n);
	k = w->nth > 0 ? (size_t)(w->nth - 1) : n - (size_t)(-w->nth);
	t = ts[k] + w->offset;
	free(ts);
	return t;
}

/* The bound as a test on a row: for W_TIME and W_EVENT a time, for
 * W_FRAME a frame; *col says which column (0 time, 1 frame, -1 none). */
struct bound {
	int col;
	double v;
};

static struct bound resolve(const struct bp_reader *r,
                            const struct bp_events *e, const struct when *w,
                            long fcol)
{
	struct bound b = {-1, 0};
	switch (w->kind) {
	case W_TIME:
		b.col = 0;
		b.v = w->v;
		break;
	case W_EVENT:
		b.col = 0;
		b.v = event_time(r, e, w);
		break;
	case W_FRAME:
		if (fcol < 0)
			bp_fatal_at(bp_reader_name(r), bp_reader_header_line(r), "%s "
			            "%s: the table has no 'frame' column", w->opt, w->text);
		b.col = 1;
		b.v = w->v;
		break;
	default:
		break;
	}
	return b;
}

/* Within a time's print precision (nine decimals). */
#define TIME_TOL 5e-10

struct slice {
	unsigned long first, last;   /* rows (from 0) of the slice, inclusive */
	unsigned long n;             /* 0: empty */
	double t0, t1;               /* their times */
	double e0, e1;               /* the events kept: within these times */
};

/*
 * Pass 1: the rows of the slice (or --at's row).  A time bound that falls
 * between two rows takes the row beyond it: the slice starts at the last
 * row at or before --from and ends at the first row at or after --to, so
 * that the bounds (an event's time) lie within the slice's times; a frame
 * bound takes the frames from it (--from) or up to it (--to).
 */
static struct slice find_rows(const struct cmdline *c, struct bp_reader *r,
                              const struct bp_events *e, size_t tcol,
                              long fcol)
{
	struct slice s = {0, 0, 0, NAN, NAN, -INFINITY, INFINITY};
	struct bound from = {-1, 0}, to = {-1, 0}, at = {-1, 0};
	unsigned long i;
	double best = INFINITY, tlast = NAN, tfirst = NAN, lo = INFINITY,
	       hi = -INFINITY;
	unsigned long nfin = 0;
	int has_first = 0, has_last = 0;
	if (c->has_at) {
		at = resolve(r, e, &c->at, fcol);
	} else {
		from = resolve(r, e, &c->from, fcol);
		to = resolve(r, e, &c->to, fcol);
		if (from.col == to.col && from.col >= 0 && from.v > to.v)
			bp_fatal_at(bp_reader_name(r), bp_reader_header_line(r),
			            "--from %s (%.9g%s) is after --to %s (%.9g%s)",
			            c->from.text, from.v, from.col ? "f" : " s",
			            c->to.text, to.v, to.col ? "f" : " s");
	}
	for (i = 0; bp_reader_row_or_die(r); i++) {
		const double *v = bp_reader_values(r);
		double t = v[tcol], f = fcol >= 0 ? v[fcol] : NAN;
		tlast = t;
		if (i == 0)
			tfirst = t;
		if (c->has_at) {
			double x = at.col == 0 ? t : f, d = fabs(x - at.v);
			if (isfinite(x)) {
				lo = fmin(lo, x);
				hi = fmax(hi, x);
				nfin++;
			}
			if (d < best) {
				best = d;
				s.first = s.last = i;
				s.t0 = s.t1 = t;
			}
			continue;
		}
		if ((from.col < 0 && i == 0) ||
		    (from.col == 0 && (i == 0 || t <= from.v + TIME_TOL)) ||
		    (from.col == 1 && !has_first && f >= from.v)) {
			s.first = i;
			s.t0 = t;
			has_first = 1;
		}
		if (to.col == 0 && !has_last && t >= to.v - TIME_TOL) {
			s.last = i;
			s.t1 = t;
			has_last = 1;
		}
		if (to.col == 1 && f <= to.v) {
			s.last = i;
			s.t1 = t;
		}
	}
	if (c->has_at) {
		/* Nearest, but within half a sample of the table's span: a
		 * time or frame beyond it names no row of this table. */
		double half = at.col == 1 ? 0.5
		              : nfin > 1 ? 0.5 * (hi - lo) / (double)(nfin - 1) : 0;
		s.n = best < INFINITY && at.v >= lo - half - TIME_TOL &&
		      at.v <= hi + half + TIME_TOL;
		s.e0 = lo;
		s.e1 = hi;
		return s;
	}
	if (to.col < 0 || (to.col == 0 && !has_last)) {
		s.last = i ? i - 1 : 0;
		s.t1 = tlast;
	}
	s.n = has_first && i && s.last >= s.first &&
	      !(to.col == 1 && !(s.t1 == s.t1)) ? s.last - s.first + 1 : 0;
	/* A time bound beyond the table's times leaves nothing. */
	if ((from.col == 0 && from.v > tlast + TIME_TOL) ||
	    (to.col == 0 && to.v < tfirst - TIME_TOL))
		s.n = 0;
	if (from.col == 0)
		s.e0 = from.v;
	if (to.col == 0)
		s.e1 = to.v;
	return s;
}

/* The metadata: the table's, with the events within the slice only (none
 * for a mean) and a line saying what was taken. */
static void slice_meta(const struct cmdline *c, const struct bp_reader *r,
                       const struct bp_events *e, const struct slice *s,
                       const char *prov, struct bp_meta *m)
{
	struct bp_events in;
	size_t i;
	bp_meta_init(m);
	bp_meta_copy(m, bp_reader_meta(r));
	bp_events_remove_meta(m);
	bp_events_init(&in);
	for (i = 0; i < e->n && !c->mean; i++)
		if (e->v[i].time >= fmax(s->t0, s->e0) - TIME_TOL &&
		    e->v[i].time <= fmin(s->t1, s->e1) + TIME_TOL)
			bp_nomem_or_die(bp_events_add(&in, e->v[i].side, e->v[i].label,
			                              e->v[i].time));
	bp_nomem_or_die(bp_events_to_meta(&in, m));
	bp_events_free(&in);
	bp_meta_setf(m, "slice", "rows %lu to %lu of the table (%lu), %.9g to "
	             "%.9g s%s", s->first, s->last, s->last - s->first + 1,
	             s->t0, s->t1, c->mean ? ", their mean" : "");
	bp_meta_add(m, "provenance", prov);
}

static void process_table(const struct cmdline *c, struct bp_reader *r,
                          struct bp_writer *w, const char *prov)
{
	const char *file = bp_reader_name(r);
	long hl = bp_reader_header_line(r), fcol = bp_reader_find(r, "frame");
	size_t tcol, nc = bp_reader_ncols(r), i;
	const char **names = malloc((nc + 1) * sizeof *names);
	struct bp_acc *acc = NULL;
	struct bp_events e;
	struct bp_error err;
	struct bp_meta meta;
	struct slice s;
	unsigned long row = 0;
	double first_frame = NAN;
	if (!names)
		bp_fatal_nomem();
	tcol = bp_reader_require_or_die(r, "time");
	for (i = 0; i < nc; i++) {
		names[i] = bp_reader_colname(r, i);
		if (bp_stream_text_column(bp_reader_kind(r), names[i]))
			bp_fatal_at(file, hl, "column '%s' holds text: a slice is of a "
			            "time series", names[i]);
	}
	bp_events_init(&e);
	if (bp_events_from_meta(&e, bp_reader_meta(r), &err) != BP_OK)
		bp_fatal_at(file, hl, "%s", err.msg);
	s = find_rows(c, r, &e, tcol, fcol);
	if (!s.n && c->has_at)
		bp_fatal_at(file, hl, "table %zu: --at %s: no row within half a "
		            "sample of it (the table's %s run from %.9g to %.9g%s)",
		            bp_reader_table_index(r), c->at.text,
		            c->at.kind == W_FRAME ? "frames" : "times", s.e0, s.e1,
		            c->at.kind == W_FRAME ? "" : " s");
	if (!s.n)
		bp_fatal_at(file, hl, "table %zu: no row from --from %s to --to %s",
		            bp_reader_table_index(r), c->from.text ? c->from.text :
		            "start", c->to.text ? c->to.text : "end");
	if (bp_reader_rewind_table(r) != BP_OK)
		bp_reader_die(r);
	slice_meta(c, r, &e, &s, prov, &meta);
	bp_writer_begin(w, bp_reader_kind(r), &meta, nc, names);
	if (c->mean) {
		if (!(acc = malloc(nc * sizeof *acc)))
			bp_fatal_nomem();
		for (i = 0; i < nc; i++)
			bp_acc_init(&acc[i]);
	}
	while (bp_reader_row_or_die(r)) {
		const double *v = bp_reader_values(r);
		if (row >= s.first && row <= s.last) {
			if (!c->mean)
				bp_writer_row_from(w, v, nc, r);
			else
				for (i = 0; i < nc; i++)
					bp_acc_add(&acc[i], v[i]);
			if (row == s.first && fcol >= 0)
				first_frame = v[fcol];
		}
		row++;
	}
	if (c->mean) {
		double *out = malloc((nc + 1) * sizeof *out);
		if (!out)
			bp_fatal_nomem();
		for (i = 0; i < nc; i++)
			out[i] = bp_acc_mean(&acc[i]);
		/* The row is the slice's first frame, at its mean time. */
		if (fcol >= 0)
			out[fcol] = first_frame;
		bp_writer_row(w, out, nc);
		free(out);
		free(acc);
	}
	bp_writer_end(w);
	bp_note_at(file, 0, "table %zu: rows %lu to %lu (%lu of %lu), %.9g to "
	           "%.9g s%s", bp_reader_table_index(r), s.first, s.last,
	           s.last - s.first + 1, row, s.t0, s.t1,
	           c->mean ? ": their mean" : "");
	bp_meta_free(&meta);
	bp_events_free(&e);
	free(names);
}

int main(int argc, char **argv)
{
	struct cmdline c;
	struct bp_filter f;

	bp_cli_init(argv[0]);
	parse_args(&c, argc, argv);
	bp_filter_open_or_die(&f, argc, argv, c.input, BP_READ_REWINDABLE,
	                      c.output);
	while (bp_filter_table_or_die(&f))
		process_table(&c, f.r, f.w, f.prov);
	bp_filter_close_or_die(&f);
	return BP_EXIT_OK;
}
