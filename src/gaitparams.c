/*
 * gaitparams - the spatio-temporal parameters of every gait cycle of a
 * walking trial, both sides, as one tidy table.  See gaitparams(1).
 *
 * The events come from the table's '# events.SIDE.LABEL:' metadata
 * (gaitevents, c3dtobp); the heels' positions at the events are the
 * table's, linear in time between rows; the parameters of a cycle are
 * bp_gait_params() of gait.h.  Cycles are numbered as gaitcycles numbers
 * them (within each trial, both sides, in the order they start), so that
 * the two programs' tables join on trial and cycle.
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
"Usage: gaitparams [OPTION]... [FILE]\n"
"Write the spatio-temporal parameters of every gait cycle of the walking\n"
"trials of a marker stream (FILE or standard input), with its events as\n"
"'# events.SIDE.LABEL:' metadata (gaitevents, c3dtobp), as one table: a\n"
"row per cycle and side, from a foot strike to the next, with stride\n"
"time (s), cadence (steps/min), speed (mm/s), stride and step length\n"
"(mm), step time (s), step width (mm), stance, swing, double and single\n"
"support (%% of the cycle).\n"
"\n"
"  -H, --heels=RIGHT,LEFT  the heel markers [RHEE,LHEE]\n"
"  -m, --min-stride=MM   the shortest stride with a direction of\n"
"                        progression: below it the lengths, width and speed\n"
"                        are NaN (a treadmill) [100]\n"
"  -o, --output=FILE     write to FILE instead of standard output\n"
"  -q, --quiet           no summary on standard error\n"
"  -h, --help            this help, then exit\n"
"  -V, --version         version, then exit\n"
"\n"
"Cycles are numbered within each trial, both sides together, in the order\n"
"they start, as gaitcycles numbers them.  See gaitparams(1), bonepose(7).\n");
	exit(BP_EXIT_OK);
}

struct cmdline {
	const char *heel[2];    /* right, left */
	double min_stride;
	const char *output, *input;
	char *keep;
};

static void parse_args(struct cmdline *c, int argc, char **argv)
{
	static const struct option longopts[] = {
		{"heels", required_argument, NULL, 'H'},
		{"min-stride", required_argument, NULL, 'm'},
		BP_CLI_COMMON_LONGOPTS,
		{NULL, 0, NULL, 0}};
	int ch;
	memset(c, 0, sizeof *c);
	c->heel[0] = "RHEE";
	c->heel[1] = "LHEE";
	c->min_stride = 100;
	while ((ch = getopt_long(argc, argv, "H:hm:o:qV", longopts, NULL)) !=
	       -1) {
		switch (ch) {
		case 'H': {
			char *comma;
			free(c->keep);
			if (!(c->keep = strdup(optarg)))
				bp_fatal_nomem();
			comma = strchr(c->keep, ',');
			if (!comma || comma == c->keep || !comma[1] ||
			    strchr(comma + 1, ','))
				bp_fatal_usage("--heels: '%s' is not RIGHT,LEFT", optarg);
			*comma = '\0';
			c->heel[0] = c->keep;
			c->heel[1] = comma + 1;
			break;
		}
		case 'm':
			c->min_stride = bp_opt_double_or_die("--min-stride", optarg, 0,
			                                     1e6);
			break;
		default:
			bp_cli_common_option_or_exit(ch, optarg, &c->output, usage);
		}
	}
	bp_cli_operand_or_die(argc, argv, optind, &c->input);
}

static const char *const side_name[2] = {"right", "left"};

/* The output's columns after trial, cycle and side. */
static const char *const param_names[] = {
	"start", "end", "stride.time", "cadence", "speed", "stride.length",
	"step.time", "step.length", "step.width", "stance", "swing",
	"double.support", "single.support"};
#define NPARAM (sizeof param_names / sizeof param_names[0])

/* The table: time, then the right and the left heel. */
struct trial {
	struct bp_table t;
	const char *file;
	long hl;
};

static void read_trial(const struct cmdline *c, struct bp_reader *r,
                       struct trial *tr)
{
	size_t cols[7], nc = bp_reader_ncols(r), i, s;
	int st;
	tr->file = bp_reader_name(r);
	tr->hl = bp_reader_header_line(r);
	cols[0] = bp_reader_require_or_die(r, "time");
	for (s = 0; s < 2; s++) {
		long idx[3];
		if (bp_reader_find_point(r, c->heel[s], idx) != BP_OK)
			bp_fatal_at(tr->file, tr->hl, "point '%s' is not in the stream "
			            "(the %s heel: choose it with --heels=RIGHT,LEFT)",
			            c->heel[s], side_name[s]);
		for (i = 0; i < 3; i++)
			cols[1 + 3 * s + i] = (size_t)idx[i];
	}
	for (i = 0; i < nc; i++)
		bp_reader_skip(r, i, 1);
	for (i = 0; i < 7; i++)
		bp_reader_skip(r, cols[i], 0);
	bp_table_init(&tr->t);
	st = bp_table_read(&tr->t, r, cols, 7);
	bp_nomem_or_die(st);
	if (st != BP_OK)
		bp_reader_die(r);
	for (i = 0; i < nc; i++)
		bp_reader_skip(r, i, 0);
	for (i = 0; i < tr->t.nrows; i++) {
		double ti = tr->t.v[i * tr->t.ncols];
		if (!isfinite(ti) ||
		    (i > 0 && !(ti > tr->t.v[(i - 1) * tr->t.ncols])))
			bp_fatal_at(tr->file, tr->hl + 1 + (long)i, "the time %s: the "
			            "heels are read at the events' times",
			            isfinite(ti) ? "does not increase" : "is NaN");
	}
	if (tr->t.nrows < 2)
		bp_fatal_at(tr->file, tr->hl, "the table has %zu row%s: no gait "
		            "cycle", tr->t.nrows, tr->t.nrows == 1 ? "" : "s");
}

/* Side s's heel at time t (NaN outside the table). */
static void heel_at(const struct trial *tr, int s, double t, double p[3])
{
	double x = bp_table_row_at(&tr->t, 0, t);
	size_t i;
	for (i = 0; i < 3; i++)
		p[i] = bp_table_value_at(&tr->t, 1 + 3 * (size_t)s + i, x);
}

/* The first event of side and label after t0 and before t1, or NaN. */
static double first_between(const struct bp_events *e, const char *side,
                            const char *label, double t0, double t1)
{
	double best = NAN;
	size_t i;
	for (i = 0; i < e->n; i++)
		if (strcmp(e->v[i].side, side) == 0 &&
		    strcmp(e->v[i].label, label) == 0 && e->v[i].time > t0 &&
		    e->v[i].time < t1 && !(e->v[i].time >= best))
			best = e->v[i].time;
	return best;
}

/* Every cycle of the trial, both sides (bp_gait_trial_cycles(): the
 * numbers of gaitcycles); nside[s] the cycles of side s. */
static size_t trial_cycles(const struct bp_events *e, const struct trial *tr,
                           struct bp_gait_cycle *cy, size_t nside[2])
{
	size_t in[2], n, s;
	n = bp_gait_trial_cycles(e, "foot-strike", tr->t.v[0],
	                         tr->t.v[(tr->t.nrows - 1) * tr->t.ncols], cy, in,
	                         NULL);
	if (n == (size_t)-1)
		bp_fatal_nomem();
	for (s = 0; s < 2; s++)
		nside[s] = in[s] > 1 ? in[s] - 1 : 0;
	return n;
}

/* The row of one cycle. */
static void cycle_row(const struct cmdline *c, const struct trial *tr,
                      const struct bp_events *e, const struct bp_gait_cycle *cy,
                      double *v)
{
	int s = cy->side, o = 1 - s;
	double h0[3], h1[3], ch1[3], cfo, cfs;
	struct bp_gait_params p;
	heel_at(tr, s, cy->start, h0);
	heel_at(tr, s, cy->end, h1);
	heel_at(tr, o, cy->end, ch1);
	cfo = first_between(e, side_name[o], "foot-off", cy->start, cy->end);
	cfs = first_between(e, side_name[o], "foot-strike",
	                    isnan(cfo) ? cy->start : cfo, cy->end);
	bp_gait_params(&p, cy->start, cy->end,
	               first_between(e, side_name[s], "foot-off", cy->start,
	                             cy->end),
	               cfo, cfs, h0, h1, ch1, c->min_stride);
	v[0] = cy->start;
	v[1] = cy->end;
	v[2] = p.stride_time;
	v[3] = p.cadence;
	v[4] = p.speed;
	v[5] = p.stride_length;
	v[6] = p.step_time;
	v[7] = p.step_length;
	v[8] = p.step_width;
	v[9] = p.stance;
	v[10] = p.swing;
	v[11] = p.double_support;
	v[12] = p.single_support;
}

/* The cycles of one table as rows; returns how many. */
static size_t process_table(const struct cmdline *c, struct bp_reader *r,
                            struct bp_writer *w, const char *prov,
                            int first)
{
	long trial = bp_reader_trial_or_die(r, 0);
	struct bp_events e;
	struct bp_error err;
	struct trial tr;
	struct bp_gait_cycle *cy;
	size_t n, i, j, nside[2];
	double v[NPARAM], mean[2][2] = {{0, 0}, {0, 0}};
	size_t nm[2][2] = {{0, 0}, {0, 0}};
	bp_events_init(&e);
	if (bp_events_from_meta(&e, bp_reader_meta(r), &err) != BP_OK)
		bp_fatal_at(bp_reader_name(r), bp_reader_header_line(r), "%s",
		            err.msg);
	read_trial(c, r, &tr);
	if (!(cy = malloc((e.n + 1) * sizeof *cy)))
		bp_fatal_nomem();
	n = trial_cycles(&e, &tr, cy, nside);
	if (n == 0) {
		char *has = bp_events_present_or_die(&e);
		bp_fatal_at(tr.file, tr.hl, "no complete gait cycle: a cycle needs "
		            "two foot strikes of a side within the table's times; "
		            "the table has: %s", has);
	}
	if (first) {
		const char *names[3 + NPARAM];
		struct bp_meta meta;
		names[0] = "trial";
		names[1] = "cycle";
		names[2] = "side";
		for (j = 0; j < NPARAM; j++)
			names[3 + j] = param_names[j];
		bp_meta_init(&meta);
		bp_meta_add(&meta, "source", tr.file);
		bp_meta_setf(&meta, "gaitparams.heels", "right %s, left %s",
		             c->heel[0], c->heel[1]);
		bp_meta_set(&meta, "gaitparams.units", "start end stride.time "
		            "step.time s; cadence steps/min; speed mm/s; "
		            "stride.length step.length step.width mm; stance swing "
		            "double.support single.support % of the cycle");
		bp_meta_setf(&meta, "gaitparams.min-stride", "%g mm", c->min_stride);
		bp_meta_add(&meta, "provenance", prov);
		bp_writer_begin(w, "gaitparams", &meta, 3 + NPARAM, names);
		bp_meta_free(&meta);
	}
	for (i = 0; i < n; i++) {
		cycle_row(c, &tr, &e, &cy[i], v);
		bp_writer_num(w, (double)trial);
		bp_writer_num(w, (double)cy[i].number);
		bp_writer_text(w, side_name[cy[i].side]);
		for (j = 0; j < NPARAM; j++)
			bp_writer_num(w, v[j]);
		bp_writer_endrow(w);
		/* cadence and speed, for the summary */
		for (j = 0; j < 2; j++)
			if (isfinite(v[3 + j])) {
				mean[cy[i].side][j] += v[3 + j];
				nm[cy[i].side][j]++;
			}
	}
	for (j = 0; j < 2; j++)
		bp_note_at(tr.file, 0, "table %zu: %s: %zu cycle%s, cadence %.1f "
		           "steps/min, speed %.0f mm/s on average",
		           bp_reader_table_index(r), side_name[j], nside[j],
		           nside[j] == 1 ? "" : "s",
		           nm[j][0] ? mean[j][0] / (double)nm[j][0] : NAN,
		           nm[j][1] ? mean[j][1] / (double)nm[j][1] : NAN);
	free(cy);
	bp_table_free(&tr.t);
	bp_events_free(&e);
	return n;
}

int main(int argc, char **argv)
{
	struct cmdline c;
	struct bp_filter f;

	bp_cli_init(argv[0]);
	parse_args(&c, argc, argv);
	bp_filter_open_or_die(&f, argc, argv, c.input, 0, c.output);
	while (bp_filter_table_or_die(&f)) {
		bp_reader_expect_kind_or_die(f.r, "markers");
		process_table(&c, f.r, f.w, f.prov, f.first);
	}
	bp_writer_end(f.w);
	bp_filter_close_or_die(&f);
	free(c.keep);
	return BP_EXIT_OK;
}
