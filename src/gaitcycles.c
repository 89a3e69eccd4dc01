/*
 * gaitcycles - cut a trial at its gait events into the cycles of one
 * side, each resampled in time to 0, 1, ..., 100 % of the cycle (or
 * --points points), one table per cycle.  See gaitcycles(1).
 *
 * The events come from the table's '# events.SIDE.LABEL:' metadata
 * (gaitevents, c3dtobp); the resampling is bp_gait_resample() of gait.h,
 * on every column of the table held in memory (table.h), at equal times
 * between the cycle's two events whatever rows the table lacks.  Each
 * cycle table carries the events within the cycle only, so that the
 * output grows as the input does.
 */
#include "bpprog.h"
#include "events.h"
#include "gait.h"
#include "bonepose/table.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void usage(void)
{
	printf(
"Usage: gaitcycles [OPTION]... [FILE]\n"
"Cut each table of a stream (FILE or standard input) at the foot strikes\n"
"of one side ('# events.SIDE.foot-strike:' metadata, from gaitevents or\n"
"c3dtobp) into gait cycles, resample each in time to 101 points, 0 to\n"
"100 %% of the cycle, and write one table per cycle: 'frame' 0 to 100,\n"
"'time' (the trial's time at each point), 'percent', then every other\n"
"column.\n"
"\n"
"  -s, --side=SIDE       right or left [right]\n"
"  -e, --event=LABEL     the event that starts and ends a cycle\n"
"                        [foot-strike]\n"
"  -c, --columns=LIST    columns to keep: names or globs [all]\n"
"  -r, --rename=LIST     rename columns: OLD=NEW,... (RKneeAngles.z=flexion:\n"
"                        the left and right cycles of one quantity under one\n"
"                        name)\n"
"  -n, --points=N        points per cycle, 2 to 1001 [101]\n"
"  -g, --max-gap=N       interpolate across up to N missing samples (rows\n"
"                        missing, or NaN values) [0: none; the points there\n"
"                        are NaN]\n"
"      --min-frames=N    leave out, with a warning, a cycle that spans fewer\n"
"                        than N frames [the points less one, 100]\n"
"      --tolerance=PCT   warn of a cycle whose duration is more than PCT %%\n"
"                        from the median of the trial's cycles [25]\n"
BP_HELP_OUTPUT("")
BP_HELP_QUIET("", "summary or warnings")
BP_HELP_END("")
"\n"
"Cycles are numbered within each trial, both sides together, in the order\n"
"they start.  A table without one complete cycle (two events of the kind\n"
"within its frames) is an error.  See gaitcycles(1), bonepose(7).\n");
	exit(BP_EXIT_OK);
}

struct cmdline {
	const char *side, *event, *columns, *output, *input;
	struct bp_rename ren;
	size_t points;      /* per cycle */
	long max_gap;       /* missing samples bridged */
	long min_frames;    /* -1: the points */
	double tolerance;   /* % of the median duration */
};

enum { O_MIN_FRAMES = 256, O_TOLERANCE };

static void parse_args(struct cmdline *c, int argc, char **argv)
{
	static const struct option longopts[] = {
		{"columns", required_argument, NULL, 'c'},
		{"event", required_argument, NULL, 'e'},
		{"max-gap", required_argument, NULL, 'g'},
		{"min-frames", required_argument, NULL, O_MIN_FRAMES},
		{"points", required_argument, NULL, 'n'},
		{"rename", required_argument, NULL, 'r'},
		{"side", required_argument, NULL, 's'},
		{"tolerance", required_argument, NULL, O_TOLERANCE},
		BP_CLI_COMMON_LONGOPTS,
		{NULL, 0, NULL, 0}};
	static const char *const sides[] = {"right", "left", NULL};
	static char label[BP_EVENT_LABEL_MAX];
	int ch;
	memset(c, 0, sizeof *c);
	c->side = "right";
	c->event = "foot-strike";
	c->points = BP_GAIT_NPOINTS;
	c->min_frames = -1;
	c->tolerance = 25;
	while ((ch = getopt_long(argc, argv, "c:e:g:hn:o:qr:s:V", longopts,
	                         NULL)) != -1) {
		switch (ch) {
		case 'c':
			c->columns = optarg;
			break;
		case 'e':
			if (bp_event_slug_len(optarg) >= sizeof label)
				bp_fatal_usage("--event: '%.100s': a label of %zu "
				               "characters at most", optarg,
				               sizeof label - 1);
			if (bp_event_slug(label, sizeof label, optarg) == 0)
				bp_fatal_usage("--event: invalid label '%s'", optarg);
			c->event = label;
			break;
		case 'g':
			c->max_gap = bp_opt_long_or_die("--max-gap", optarg, 0, 1000000);
			break;
		case 'n':
			c->points = (size_t)bp_opt_long_or_die("--points", optarg, 2,
			                                       1001);
			break;
		case O_MIN_FRAMES:
			c->min_frames = bp_opt_long_or_die("--min-frames", optarg, 0,
			                                   1000000000);
			break;
		case 'r':
			bp_rename_free(&c->ren);
			if (bp_rename_parse(&c->ren, optarg) != BP_OK)
				bp_fatal_usage("invalid --rename '%s' (OLD=NEW,...)", optarg);
			break;
		case 's':
			c->side = sides[bp_opt_choice_or_die("--side", optarg, sides)];
			break;
		case O_TOLERANCE:
			c->tolerance = bp_opt_double_or_die("--tolerance", optarg, 0, 1e6);
			break;
		default:
			bp_cli_common_option_or_exit(ch, optarg, &c->output, usage);
		}
	}
	bp_cli_operand_or_die(argc, argv, optind, &c->input);
}

/* "s" unless n is 1. */
static const char *plural(size_t n)
{
	return n == 1 ? "" : "s";
}

/* ---- the trial in memory ------------------------------------------------ */

/* The table: column 0 time, column 1 the input's frame (if it has one),
 * then the resampled columns. */
struct trial {
	struct bp_table t;
	size_t first;       /* the first resampled column of t */
	int frame;          /* column 1 is the input's frame */
	double step;        /* the median time step (s) */
	const char *file;
	long hl;
};

/* The columns resampled (--columns, else all but frame and time) into
 * keep, and the table of time, frame and those columns read whole. */
static size_t read_trial(const struct cmdline *c, struct bp_reader *r,
                         long tc, long fc, size_t *keep, size_t *cols,
                         struct trial *tr)
{
	size_t nc = bp_reader_ncols(r), i, k, nkeep, n = 0;
	int st;
	tr->file = bp_reader_name(r);
	tr->hl = bp_reader_header_line(r);
	if (c->columns) {
		nkeep = bp_select_columns_or_die(r, c->columns, "--columns", keep);
	} else {
		for (i = 0, nkeep = 0; i < nc; i++)
			if ((long)i != tc && (long)i != fc)
				keep[nkeep++] = i;
	}
	cols[n++] = (size_t)tc;
	tr->frame = fc >= 0;
	if (tr->frame)
		cols[n++] = (size_t)fc;
	tr->first = n;
	for (k = 0; k < nkeep; k++)
		cols[n++] = keep[k];
	for (i = 0; i < nc; i++)
		bp_reader_skip(r, i, 1);
	for (k = 0; k < n; k++)
		bp_reader_skip(r, cols[k], 0);
	bp_table_init(&tr->t);
	st = bp_table_read(&tr->t, r, cols, n);
	bp_nomem_or_die(st);
	if (st != BP_OK)
		bp_reader_die(r);
	bp_time_increasing_or_die(r, tr->t.v, tr->t.nrows, tr->t.ncols,
	                          "cycles are cut in time");
	for (i = 0; i < nc; i++)
		bp_reader_skip(r, i, 0);
	/* The sampling period that a longer step (rows missing) is
	 * measured against. */
	bp_nomem_or_die(bp_table_time_step(tr->t.v, tr->t.nrows, tr->t.ncols,
	                                   &tr->step));
	return nkeep;
}

/* The cycle's columns: frame, time, percent, then the resampled ones
 * (renamed by --rename), none twice. */
static void out_names(const struct cmdline *c, const struct bp_reader *r,
                      const size_t *keep, size_t nkeep, const char **names)
{
	const char *dup;
	size_t k;
	int st;
	names[0] = "frame";
	names[1] = "time";
	names[2] = "percent";
	for (k = 0; k < nkeep; k++)
		names[3 + k] = bp_rename_apply(&c->ren, bp_reader_colname(r, keep[k]));
	dup = bp_names_dup((const char *const *)names, nkeep + 3, &st);
	bp_nomem_or_die(st);
	if (dup)
		bp_fatal_at(bp_reader_name(r), bp_reader_header_line(r),
		            "two columns would be named '%s' (frame, time and "
		            "percent are the cycle's own)", dup);
}

/* ---- the cycles of the trial --------------------------------------------- */

/* Every cycle of the trial, both sides, into cy (room for e->n), sorted
 * and numbered in the order they start (bp_gait_trial_cycles()); returns
 * how many.  *nown, *nin and *nout: the chosen side's cycles and its
 * events within the table and outside. */
static size_t trial_cycles(const struct cmdline *c, const struct bp_events *e,
                           const struct trial *tr, struct bp_gait_cycle *cy,
                           size_t *nown, size_t *nin, size_t *nout)
{
	size_t in[2], out[2], s = strcmp(c->side, "left") == 0;
	size_t n = bp_gait_trial_cycles(e, c->event, tr->t.v[0],
	                                tr->t.v[(tr->t.nrows - 1) * tr->t.ncols],
	                                cy, in, out);
	if (n == (size_t)-1)
		bp_fatal_nomem();
	*nin = in[s];
	*nout = out[s];
	*nown = in[s] > 1 ? in[s] - 1 : 0;
	return n;
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

/* The median duration of the trial's cycles. */
static double median_duration(const struct bp_gait_cycle *cy, size_t n)
{
	double *d = malloc((n + 1) * sizeof *d), m;
	size_t i;
	if (!d)
		bp_fatal_nomem();
	for (i = 0; i < n; i++)
		d[i] = cy[i].end - cy[i].start;
	qsort(d, n, sizeof *d, cmp_double);
	m = n % 2 ? d[n / 2] : 0.5 * (d[n / 2 - 1] + d[n / 2]);
	free(d);
	return m;
}

/* ---- one cycle's table --------------------------------------------------- */

/* What the cycles of a table are cut from and written as. */
struct cut {
	const struct trial *tr;
	struct bp_meta base;         /* the input's metadata, less its
	                                events and per-event lines */
	struct bp_events byt;        /* the trial's events, sorted by time */
	const char **names;          /* the output columns */
	size_t nkeep, nown;          /* resampled columns, the side's cycles */
	double maxstep;              /* the longest step interpolated, s */
	double median;               /* the trial's median cycle duration */
	size_t ncycles;              /* the trial's cycles, both sides */
	long trial;
	struct bp_warn_cap wshort, wlong, wnan;
};

static int cmp_time(const void *a, const void *b)
{
	const struct bp_event *x = a, *y = b;
	return (x->time > y->time) - (x->time < y->time);
}

/* The events within [t0, t1] into m: '# events.SIDE.LABEL:' on the
 * trial's time axis (the cycle's two events included), and every other
 * one as '# cycle.events.SIDE.LABEL:' in % of the cycle. */
static void cycle_events(const struct bp_events *byt, double t0, double t1,
                         struct bp_meta *m)
{
	struct bp_events in;
	size_t lo = 0, hi = byt->n, i, j;
	bp_events_init(&in);
	/* The first event at or after t0. */
	while (lo < hi) {
		size_t mid = lo + (hi - lo) / 2;
		if (byt->v[mid].time < t0)
			lo = mid + 1;
		else
			hi = mid;
	}
	for (i = lo; i < byt->n && byt->v[i].time <= t1; i++)
		bp_nomem_or_die(bp_events_add(&in, byt->v[i].side, byt->v[i].label,
		                              byt->v[i].time));
	bp_events_sort(&in);
	bp_nomem_or_die(bp_events_to_meta(&in, m));
	for (i = 0; i < in.n; i = j) {
		struct bp_strv w = BP_STRV_INIT;
		char key[BP_EVENT_SIDE_MAX + BP_EVENT_LABEL_MAX + 16];
		for (j = i; j < in.n && strcmp(in.v[j].side, in.v[i].side) == 0 &&
		            strcmp(in.v[j].label, in.v[i].label) == 0;
		     j++)
			if (in.v[j].time > t0 && in.v[j].time < t1) {
				char num[BP_NUM_BUFSIZE + 1];
				/* To 0.001 % of the cycle (1e-5 of it). */
				bp_num_format_z(num, floor(1e5 * (in.v[j].time - t0) /
				                           (t1 - t0) + 0.5) / 1e3);
				bp_nomem_or_die(bp_strv_push(&w, num));
			}
		if (w.n) {
			snprintf(key, sizeof key, "cycle.events.%s.%s", in.v[i].side,
			         in.v[i].label);
			bp_nomem_or_die(bp_meta_set_words(m, key, &w));
		}
		bp_strv_free(&w);
	}
	bp_events_free(&in);
}

/* The longest step between the rows around [t0, t1] of the table (from
 * the last row at or before t0 to the first at or after t1) into *gap,
 * its start into *gap_at. */
static void longest_step(const struct bp_table *t, double t0, double t1,
                         double *gap, double *gap_at)
{
	size_t i, lo = (size_t)floor(bp_table_row_at(t, 0, t0));
	size_t hi = (size_t)ceil(bp_table_row_at(t, 0, t1));
	*gap = 0;
	*gap_at = t0;
	for (i = lo; i < hi; i++) {
		double d = t->v[(i + 1) * t->ncols] - t->v[i * t->ncols];
		if (d > *gap) {
			*gap = d;
			*gap_at = t->v[i * t->ncols];
		}
	}
}

/* The input's frame at time s: its frame column, linear in time between
 * rows (the row index without one). */
static double frame_at(const struct trial *tr, double s)
{
	double x = bp_table_row_at(&tr->t, 0, s);
	return tr->frame ? bp_table_value_at(&tr->t, 1, x) : x;
}

/* The side's cycle k (of cu->nown) cy, if it is long enough: resampled,
 * checked and written as one table; returns 1 if written. */
static int write_cycle(const struct cmdline *c, const struct bp_reader *r,
                       struct bp_writer *w, const char *prov, struct cut *cu,
                       const struct bp_gait_cycle *cy, size_t k, double *out,
                       double *res)
{
	const struct trial *tr = cu->tr;
	const struct bp_table *t = &tr->t;
	size_t np = c->points, j, p, miss, nmiss = 0;
	double minf = c->min_frames < 0 ? (double)(np - 1) :
	                                  (double)c->min_frames;
	double t0 = cy->start, t1 = cy->end, d = t1 - t0, gap, gap_at, dev, lost;
	/* Its frames: the duration in sampling periods, whatever rows are
	 * missing (to 0.01 frame). */
	double frames = floor(100 * d / tr->step + 0.5) / 100;
	char what[160], n0[BP_NUM_BUFSIZE + 1], n1[BP_NUM_BUFSIZE + 1];
	char nd[BP_NUM_BUFSIZE + 1];
	struct bp_meta m;
	snprintf(what, sizeof what, "trial %ld, cycle %ld (%s, %.9g to %.9g s)",
	         cu->trial, cy->number, c->side, t0, t1);
	if (frames < minf) {
		if (c->min_frames < 0)
			bp_warn_capped_at(&cu->wshort, tr->file, tr->hl, "%s spans %.9g "
			                  "frame%s, fewer than the %zu intervals of its %zu "
			                  "points: left out (--min-frames accepts shorter "
			                  "cycles)", what, frames, frames == 1 ? "" : "s",
			                  np - 1, np);
		else
			bp_warn_capped_at(&cu->wshort, tr->file, tr->hl, "%s spans %.9g "
			                  "frame%s, fewer than --min-frames %ld: left out",
			                  what, frames, frames == 1 ? "" : "s",
			                  c->min_frames);
		return 0;
	}
	longest_step(t, t0, t1, &gap, &gap_at);
	for (j = 0; j < cu->nkeep; j++) {
		int st = bp_gait_resample(out + j * np, np, t->v, t->ncols,
		                          t->v + tr->first + j, t->ncols, t->nrows, t0,
		                          t1, cu->maxstep, &miss);
		bp_nomem_or_die(st);
		nmiss += miss;
	}
	bp_meta_init(&m);
	bp_meta_copy(&m, &cu->base);
	bp_meta_setf(&m, "trial", "%ld", cu->trial);
	bp_meta_setf(&m, "cycle", "%ld", cy->number);
	bp_meta_set(&m, "cycle.side", c->side);
	/* The times as the events' (the stream's number format). */
	bp_num_format_z(n0, t0);
	bp_num_format_z(n1, t1);
	bp_num_format_z(nd, d);
	bp_meta_setf(&m, "cycle.start", "%s s (frame %.4f)", n0, frame_at(tr, t0));
	bp_meta_setf(&m, "cycle.end", "%s s (frame %.4f)", n1, frame_at(tr, t1));
	bp_meta_setf(&m, "cycle.duration", "%s s", nd);
	bp_meta_setf(&m, "cycle.frames", "%.9g", frames);
	/* The cycle's rows are its points: a rate the input states is the
	 * recording's, not the cycle table's. */
	if (bp_meta_get(&m, "rate"))
		bp_meta_setf(&m, "rate", "%.9g", (double)(np - 1) / d);
	dev = 100 * (d - cu->median) / cu->median;
	if (cu->ncycles >= 2 && fabs(dev) > c->tolerance) {
		char why[200];
		snprintf(why, sizeof why, "lasts %.4g s, %.3g %% %s than the "
		         "median of the trial's %zu cycles (%.4g s)", d, fabs(dev),
		         dev > 0 ? "more" : "less", cu->ncycles, cu->median);
		bp_meta_set(&m, "cycle.warning", why);
		bp_warn_capped_at(&cu->wlong, tr->file, tr->hl, "%s %s: a foot "
		                  "strike %s?", what, why,
		                  dev > 0 ? "missed" : "too many");
	}
	cycle_events(&cu->byt, t0, t1, &m);
	bp_meta_setf(&m, "gaitcycles.cut", "at events.%s.%s, %zu of the "
	             "table's %zu %s cycle%s, resampled in time to %zu points by "
	             "a natural cubic spline", c->side, c->event, k + 1, cu->nown,
	             c->side, plural(cu->nown), np);
	bp_meta_add(&m, "provenance", prov);
	bp_writer_begin(w, bp_reader_kind(r), &m, cu->nkeep + 3, cu->names);
	for (p = 0; p < np; p++) {
		res[0] = (double)p;
		res[1] = p + 1 == np ? t1 : t0 + (double)p * d / (double)(np - 1);
		res[2] = 100 * (double)p / (double)(np - 1);
		for (j = 0; j < cu->nkeep; j++)
			res[3 + j] = out[j * np + p];
		bp_writer_row(w, res, cu->nkeep + 3);
	}
	bp_writer_end(w);
	bp_meta_free(&m);
	lost = floor(gap / tr->step + 0.5) - 1;
	if (nmiss && gap > cu->maxstep)
		bp_warn_capped_at(&cu->wnan, tr->file, tr->hl, "%s: %zu of %zu "
		                  "values NaN: rows missing from %.9g to %.9g s (%.0f "
		                  "frame%s: --max-gap %.0f bridges %s)", what, nmiss,
		                  np * cu->nkeep, gap_at, gap_at + gap, lost,
		                  lost == 1 ? "" : "s", lost, lost == 1 ? "it" : "them");
	else if (nmiss)
		bp_warn_capped_at(&cu->wnan, tr->file, tr->hl, "%s: %zu of %zu "
		                  "values NaN: samples missing (fill the gaps first, "
		                  "gapfill(1), or bridge them, --max-gap)", what, nmiss,
		                  np * cu->nkeep);
	return 1;
}

/* What every cycle of a trial takes: its events in time order, the
 * trial's metadata less what each cycle carries of its own, the capped
 * warnings. */
static void cut_events_meta(struct cut *cu, const struct bp_events *e,
                            const struct bp_meta *meta)
{
	size_t i;
	bp_events_init(&cu->byt);
	for (i = 0; i < e->n; i++)
		bp_nomem_or_die(bp_events_add(&cu->byt, e->v[i].side,
		                              e->v[i].label, e->v[i].time));
	if (cu->byt.n > 1)
		qsort(cu->byt.v, cu->byt.n, sizeof *cu->byt.v, cmp_time);
	bp_meta_init(&cu->base);
	bp_meta_copy(&cu->base, meta);
	/* The trial's own event lines, and the per-event comparison of
	 * gaitevents, would repeat in every cycle: each carries its own. */
	bp_events_remove_meta(&cu->base);
	bp_meta_remove_prefix(&cu->base, "gaitevents.compare.");
	bp_meta_remove_prefix(&cu->base, "cycle.");
	bp_warn_cap_init(&cu->wshort, "cycles left out as too short",
	                 BP_WARN_CAP);
	bp_warn_cap_init(&cu->wlong, "cycles of an unusual duration",
	                 BP_WARN_CAP);
	bp_warn_cap_init(&cu->wnan, "cycles with NaN values", BP_WARN_CAP);
}

static void process_table(const struct cmdline *c, struct bp_reader *r,
                          struct bp_writer *w, const char *prov)
{
	const char *file = bp_reader_name(r);
	long hl = bp_reader_header_line(r);
	size_t nc = bp_reader_ncols(r), i, k, ncy, nin, nout, nwritten = 0;
	size_t *cols = malloc((nc + 2) * sizeof *cols);
	size_t *keep = malloc((nc + 1) * sizeof *keep);
	const char **names = malloc((nc + 3) * sizeof *names);
	struct bp_events e;
	struct bp_error err;
	struct trial tr;
	struct cut cu;
	struct bp_gait_cycle *cy;
	double *out, *res;
	long tc = bp_reader_find(r, "time"), fc = bp_reader_find(r, "frame");
	if (!cols || !keep || !names)
		bp_fatal_nomem();
	cu.trial = bp_reader_trial_or_die(r, 0);
	if (tc < 0)
		bp_fatal_at(file, hl, "required column 'time' missing: cycles are "
		            "cut in time");
	bp_events_init(&e);
	if (bp_events_from_meta(&e, bp_reader_meta(r), &err) != BP_OK)
		bp_fatal_at(file, hl, "%s", err.msg);
	bp_events_sort(&e);
	cu.nkeep = read_trial(c, r, tc, fc, keep, cols, &tr);
	cy = malloc((e.n + 1) * sizeof *cy);
	if (!cy)
		bp_fatal_nomem();
	if (tr.t.nrows >= 2) {
		ncy = trial_cycles(c, &e, &tr, cy, &cu.nown, &nin, &nout);
	} else {
		ncy = cu.nown = nin = 0;
		nout = bp_events_times(&e, c->side, c->event, NULL, 0);
	}
	if (cu.nown == 0) {
		char *has = bp_events_present_or_die(&e);
		bp_fatal_at(file, hl, "no complete %s gait cycle: %zu "
		            "'events.%s.%s' event%s within the table's times (%zu "
		            "outside), and a cycle needs two; the table has: %s",
		            c->side, nin, c->side, c->event, plural(nin), nout, has);
	}
	out = malloc((cu.nkeep + 1) * c->points * sizeof *out);
	res = malloc((cu.nkeep + 3) * sizeof *res);
	if (!out || !res)
		bp_fatal_nomem();
	out_names(c, r, keep, cu.nkeep, names);
	cu.tr = &tr;
	cu.names = names;
	cu.maxstep = ((double)c->max_gap + 1.5) * tr.step;
	cu.median = median_duration(cy, ncy);
	cu.ncycles = ncy;
	cut_events_meta(&cu, &e, bp_reader_meta(r));
	for (i = 0, k = 0; i < ncy; i++)
		if (strcmp(cy[i].side ? "left" : "right", c->side) == 0)
			nwritten += (size_t)write_cycle(c, r, w, prov, &cu, &cy[i], k++,
			                                out, res);
	bp_warn_cap_report(&cu.wshort, file, hl);
	bp_warn_cap_report(&cu.wlong, file, hl);
	bp_warn_cap_report(&cu.wnan, file, hl);
	if (nwritten == 0)
		bp_fatal_at(file, hl, "no %s cycle written: %s too short (fewer "
		            "than %ld frames)", c->side,
		            cu.nown == 1 ? "its one cycle is" : "every cycle is",
		            c->min_frames < 0 ? (long)c->points - 1 : c->min_frames);
	if (nwritten < cu.nown)
		bp_note_at(file, 0, "table %zu: %zu %s cycle%s of %zu, %zu left out "
		           "(%zu events.%s.%s within the table, %zu outside)",
		           bp_reader_table_index(r), nwritten, c->side,
		           plural(nwritten), cu.nown, cu.nown - nwritten, nin, c->side,
		           c->event, nout);
	else
		bp_note_at(file, 0, "table %zu: %zu %s cycle%s (%zu events.%s.%s "
		           "within the table, %zu outside)", bp_reader_table_index(r),
		           nwritten, c->side, plural(nwritten), nin, c->side, c->event,
		           nout);
	bp_meta_free(&cu.base);
	bp_events_free(&cu.byt);
	bp_table_free(&tr.t);
	bp_events_free(&e);
	free(cy);
	free(out);
	free(res);
	free(cols);
	free(keep);
	free(names);
}

int main(int argc, char **argv)
{
	struct cmdline c;
	struct bp_filter f;

	bp_cli_init(argv[0]);
	parse_args(&c, argc, argv);
	bp_filter_open_or_die(&f, argc, argv, c.input, 0, c.output);
	while (bp_filter_table_or_die(&f))
		process_table(&c, f.r, f.w, f.prov);
	bp_rename_free(&c.ren);
	bp_filter_close_or_die(&f);
	return BP_EXIT_OK;
}
