/*
 * gaitevents - the gait events of a walking trial: heel strikes and toe
 * offs found from the foot markers by the coordinate-based method of
 * Zeni et al. (2008), or given by the user, written as '# events.SIDE.
 * LABEL:' metadata of the stream, which passes through unchanged.  See
 * gaitevents(1).
 *
 * The events are maxima and minima over the trial, and metadata comes
 * before the rows: each table is read twice (a pipe is spooled to a
 * temporary file), the markers kept in memory on the first pass.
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
"Usage: gaitevents [OPTION]... [FILE]\n"
"Find the foot strikes (heel strikes) and foot offs (toe offs) of a walking\n"
"trial from its foot markers (Zeni et al. 2008), or take them as given,\n"
"and write the stream (FILE or standard input) to standard output with\n"
"the events as '# events.SIDE.LABEL: T1 T2 ...' metadata (seconds on the\n"
"time column): events.right.foot-strike, events.right.foot-off, and the\n"
"same for the left side.\n"
"\n"
"  -s, --side=SIDE       right, left or both [both]\n"
"  -R, --right=HEEL,TOE  the right foot's markers [RHEE,RTOE]\n"
"  -L, --left=HEEL,TOE   the left foot's markers [LHEE,LTOE]\n"
"  -P, --pelvis=LIST     the pelvis: one marker, or several whose centre is\n"
"                        taken [SACR if the stream has it, else LPSI,RPSI]\n"
"  -d, --direction=X,Y,Z the direction of progression (a treadmill) [the\n"
"                        pelvis's mean horizontal velocity]\n"
"  -m, --min-interval=S  the least time between two events of one kind [0.5]\n"
"      --prominence=MM   the least fall of the foot's position on both sides\n"
"                        of an event [10 %% of its range over the trial]\n"
"  -e, --event=SIDE.LABEL=T,...  events given, in seconds (repeat the\n"
"                        option for other kinds): nothing is detected\n"
"  -F, --frames          --event values are (fractional) frame indices\n"
"  -k, --compare         compare the events found with those of the input's\n"
"                        metadata (from c3dtobp): differences in frames\n"
"  -f, --forces=FILE     the trial's force platforms (c3dtobp --forces): their\n"
"                        foot strikes and foot offs replace the markers'\n"
"      --plate-threshold=ON[,OFF]  a contact begins at ON newtons of\n"
"                        normal force and ends below OFF; both are timed\n"
"                        where the force crosses OFF [20,10]\n"
"      --plate-margin=MM a heel this far outside a platform's outline still\n"
"                        counts as on it [50]\n"
"  -l, --list            write a table of the events instead of the stream\n"
BP_HELP_OUTPUT("")
BP_HELP_QUIET("", "summary or warnings")
BP_HELP_END("")
"\n"
"Filter the markers first (lowpass): peaks of noisy trajectories move.\n"
"See gaitevents(1), bonepose(7).\n");
	exit(BP_EXIT_OK);
}

enum { SIDE_RIGHT = 1, SIDE_LEFT = 2 };

struct cmdline {
	int sides;                  /* SIDE_RIGHT | SIDE_LEFT */
	const char *foot[3][2];     /* [side][heel, toe] */
	const char *pelvis;
	double dir[3];
	double minsep, prominence;
	struct bp_strv given;       /* --event, as given */
	int frames, compare, list;
	const char *output, *input;
	const char *forces;         /* --forces */
	double fon, foff;           /* --plate-threshold, N */
	double margin;              /* --plate-margin, mm */
};

enum { O_PROMINENCE = 256, O_PLATE_THRESHOLD, O_PLATE_MARGIN };

static void parse_pair(const char *opt, const char *arg, const char *out[2],
                       char **keep)
{
	char *s = strdup(arg), *comma;
	if (!s)
		bp_fatal_nomem();
	comma = strchr(s, ',');
	if (!comma || comma == s || !comma[1] || strchr(comma + 1, ','))
		bp_fatal_usage("%s: '%s' is not HEEL,TOE", opt, arg);
	*comma = '\0';
	out[0] = s;
	out[1] = comma + 1;
	*keep = s;
}

/* --direction X,Y,Z: a direction with a horizontal part. */
static void parse_direction(struct cmdline *c, const char *arg)
{
	struct bp_strv w = BP_STRV_INIT;
	size_t k;
	if (bp_strv_split_list(&w, arg) != BP_OK || w.n != 3)
		bp_fatal_usage("--direction: '%s' is not X,Y,Z", arg);
	for (k = 0; k < 3; k++)
		c->dir[k] = bp_opt_double_or_die("--direction", w.v[k], -1e6, 1e6);
	bp_strv_free(&w);
	if (c->dir[0] == 0 && c->dir[2] == 0)
		bp_fatal_usage("--direction: '%s' has no horizontal part (X, Z)",
		               arg);
}

/* --plate-threshold ON[,OFF]: OFF half of ON when not given, at most ON. */
static void parse_threshold(struct cmdline *c, const char *arg)
{
	struct bp_strv w = BP_STRV_INIT;
	if (bp_strv_split_list(&w, arg) != BP_OK || w.n < 1 || w.n > 2)
		bp_fatal_usage("--plate-threshold: '%s' is not ON or ON,OFF", arg);
	c->fon = bp_opt_double_or_die("--plate-threshold", w.v[0], 0.001, 1e6);
	c->foff = w.n == 2 ? bp_opt_double_or_die("--plate-threshold", w.v[1], 0,
	                                          1e6)
	                   : c->fon / 2;
	bp_strv_free(&w);
	if (c->foff > c->fon)
		bp_fatal_usage("--plate-threshold: OFF %g N is above ON %g N",
		               c->foff, c->fon);
}

static void parse_args(struct cmdline *c, int argc, char **argv, char **keep)
{
	static const struct option longopts[] = {
		{"compare", no_argument, NULL, 'k'},
		{"direction", required_argument, NULL, 'd'},
		{"event", required_argument, NULL, 'e'},
		{"forces", required_argument, NULL, 'f'},
		{"frames", no_argument, NULL, 'F'},
		{"left", required_argument, NULL, 'L'},
		{"list", no_argument, NULL, 'l'},
		{"min-interval", required_argument, NULL, 'm'},
		{"pelvis", required_argument, NULL, 'P'},
		{"plate-margin", required_argument, NULL, O_PLATE_MARGIN},
		{"plate-threshold", required_argument, NULL, O_PLATE_THRESHOLD},
		{"prominence", required_argument, NULL, O_PROMINENCE},
		{"right", required_argument, NULL, 'R'},
		{"side", required_argument, NULL, 's'},
		BP_CLI_COMMON_LONGOPTS,
		{NULL, 0, NULL, 0}};
	static const char *const side_names[] = {"right", "left", "both", NULL};
	int ch;
	memset(c, 0, sizeof *c);
	c->sides = SIDE_RIGHT | SIDE_LEFT;
	c->foot[SIDE_RIGHT][0] = "RHEE";
	c->foot[SIDE_RIGHT][1] = "RTOE";
	c->foot[SIDE_LEFT][0] = "LHEE";
	c->foot[SIDE_LEFT][1] = "LTOE";
	c->minsep = 0.5;
	c->fon = 20;
	c->foff = 10;
	c->margin = 50;
	bp_strv_init(&c->given);
	while ((ch = getopt_long(argc, argv, "d:e:f:FhkL:lm:o:P:qR:s:V", longopts,
	                         NULL)) != -1) {
		switch (ch) {
		case 'd':
			parse_direction(c, optarg);
			break;
		case 'e':
			bp_nomem_or_die(bp_strv_push(&c->given, optarg));
			break;
		case 'F':
			c->frames = 1;
			break;
		case 'f':
			c->forces = optarg;
			break;
		case O_PLATE_THRESHOLD:
			parse_threshold(c, optarg);
			break;
		case O_PLATE_MARGIN:
			c->margin = bp_opt_double_or_die("--plate-margin", optarg, 0,
			                                 1e4);
			break;
		case 'k':
			c->compare = 1;
			break;
		case 'L':
			parse_pair("--left", optarg, c->foot[SIDE_LEFT], &keep[0]);
			break;
		case 'l':
			c->list = 1;
			break;
		case 'm':
			c->minsep = bp_opt_double_or_die("--min-interval", optarg, 1e-6,
			                                 1e6);
			break;
		case 'P':
			c->pelvis = optarg;
			break;
		case O_PROMINENCE:
			c->prominence = bp_opt_double_or_die("--prominence", optarg, 0,
			                                     1e9);
			break;
		case 'R':
			parse_pair("--right", optarg, c->foot[SIDE_RIGHT], &keep[1]);
			break;
		case 's':
			c->sides = bp_opt_choice_or_die("--side", optarg, side_names) + 1;
			break;
		default:
			bp_cli_common_option_or_exit(ch, optarg, &c->output, usage);
		}
	}
	bp_cli_operand_or_die(argc, argv, optind, &c->input);
	if (c->frames && !c->given.n)
		bp_fatal_usage("--frames applies to --event values");
	if (c->compare && c->given.n)
		bp_fatal_usage("--compare compares detected events: not with "
		               "--event");
	if (c->forces && c->given.n)
		bp_fatal_usage("--forces combines the platforms' events with "
		               "detected ones: not with --event");
}

/* ---- the trial in memory ------------------------------------------------ */

struct trial {
	struct bp_table t;  /* time, then the markers used */
	size_t tcol;
	double rate;
	const char *file;
	long hl;
};

/*
 * The table on the frames of its rate: events are found frame by frame,
 * so rows missing (a step of k frames, k a whole number) become k - 1
 * rows of NaN markers, at their frames' times, and a time column that
 * the rate does not fit (bp_time_check_or_die()) is an error.  A warning
 * counts the frames missing: no event is found next to them.
 */
static void regrid(const struct bp_reader *r, struct trial *tr, size_t index)
{
	struct bp_table *t = &tr->t;
	size_t n = t->nrows, nc = t->ncols, i, j, m = 1, first = 0;
	double *v, *k = malloc(n * sizeof *k);
	if (!k)
		bp_fatal_nomem();
	bp_time_increasing_or_die(r, t->v, n, nc, "events are found frame by "
	                          "frame");
	bp_time_check_or_die(r, t->v, n, nc, tr->rate, NULL, k);
	for (i = 1; i < n && !first; i++)
		if (k[i] > k[i - 1] + 1)
			first = i;
	if (k[n - 1] + 1 == (double)n) {
		free(k);
		return;
	}
	if (k[n - 1] + 1 > 16.0 * (double)n + 1000)
		bp_fatal_at(tr->file, tr->hl, "the time column spans %.0f frames "
		            "at %.9g Hz for %zu rows: more rows missing than the "
		            "table has", k[n - 1] + 1, tr->rate, n);
	m = (size_t)k[n - 1] + 1;
	v = malloc(m * nc * sizeof *v);
	if (!v)
		bp_fatal_nomem();
	for (i = 0, j = 0; j < m; j++) {
		size_t c;
		if ((double)j == k[i]) {
			memcpy(v + j * nc, t->v + i * nc, nc * sizeof *v);
			i++;
			continue;
		}
		/* A frame missing between rows i - 1 and i. */
		v[j * nc] = t->v[(i - 1) * nc] + (t->v[i * nc] - t->v[(i - 1) * nc]) *
		            ((double)j - k[i - 1]) / (k[i] - k[i - 1]);
		for (c = 1; c < nc; c++)
			v[j * nc + c] = NAN;
	}
	bp_warn_at(tr->file, tr->hl, "table %zu: %zu frame%s missing from the "
	           "time column at %.9g Hz (the first after %.9g s): no event is "
	           "found next to them", index, m - n, m - n == 1 ? "" : "s",
	           tr->rate, t->v[(first - 1) * nc]);
	free(t->v);
	t->v = v;
	t->nrows = t->cap = m;
	free(k);
}

/* Read the time column and the named points (each 3 columns, in order)
 * of the table: point k's x is at column 1 + 3 k.  hint[k] says what
 * point k is and which option names it, for the message when it is not
 * in the stream.  With points (events to find), the rate too, and the
 * table on the frames of the rate (regrid()). */
static void read_trial(struct bp_reader *r, const struct bp_strv *pts,
                       const struct bp_strv *hint, struct trial *tr)
{
	size_t nc = bp_reader_ncols(r), n = 1 + 3 * pts->n, i, k;
	size_t tcol = bp_reader_require_or_die(r, "time");
	size_t *cols = malloc(n * sizeof *cols);
	struct bp_error err;
	int st;
	if (!cols)
		bp_fatal_nomem();
	tr->file = bp_reader_name(r);
	tr->hl = bp_reader_header_line(r);
	cols[0] = tcol;
	for (k = 0; k < pts->n; k++) {
		long idx[3];
		if (bp_reader_find_point(r, pts->v[k], idx) != BP_OK)
			bp_fatal_at(tr->file, tr->hl, "point '%s' is not in the "
			            "stream (%s)", pts->v[k], hint->v[k]);
		for (i = 0; i < 3; i++)
			cols[1 + 3 * k + i] = (size_t)idx[i];
	}
	for (i = 0; i < nc; i++)
		bp_reader_skip(r, i, 1);
	for (i = 0; i < n; i++)
		bp_reader_skip(r, cols[i], 0);
	bp_table_init(&tr->t);
	st = bp_table_read(&tr->t, r, cols, n);
	bp_nomem_or_die(st);
	if (st != BP_OK)
		bp_reader_die(r);
	for (i = 0; i < nc; i++)
		bp_reader_skip(r, i, 0);
	tr->tcol = 0;
	if (tr->t.nrows < 3)
		bp_fatal_at(tr->file, tr->hl, "the table has %zu rows: no events "
		            "to find", tr->t.nrows);
	tr->rate = NAN;
	free(cols);
	if (!pts->n)
		return; /* events given: in seconds, or rows of the table */
	if (bp_table_rate(bp_reader_meta(r), tr->t.v, tr->t.nrows, tr->t.ncols,
	                  &tr->rate, &err) != BP_OK)
		bp_fatal_at(tr->file, tr->hl, "%s", err.msg);
	regrid(r, tr, bp_reader_table_index(r));
}

/* ---- detection ---------------------------------------------------------- */

static const char *const side_slug[3] = {"", "right", "left"};

/* The pelvis points: --pelvis, else SACR, else LPSI and RPSI; and for
 * each its hint (read_trial()). */
static void pelvis_points(const struct cmdline *c, const struct bp_reader *r,
                          struct bp_strv *p, struct bp_strv *hint)
{
	long idx[3];
	size_t n = p->n;
	const char *h;
	if (c->pelvis) {
		if (bp_strv_split_list(p, c->pelvis) != BP_OK)
			bp_fatal_usage("--pelvis: invalid list '%s'", c->pelvis);
		h = "a pelvis point of --pelvis";
	} else if (bp_reader_find_point(r, "SACR", idx) == BP_OK) {
		bp_nomem_or_die(bp_strv_push(p, "SACR"));
		h = "the pelvis: choose it with --pelvis";
	} else {
		bp_nomem_or_die(bp_strv_push(p, "LPSI"));
		bp_nomem_or_die(bp_strv_push(p, "RPSI"));
		h = "the pelvis, the stream having no SACR: choose it with --pelvis";
	}
	for (; n < p->n; n++)
		bp_nomem_or_die(bp_strv_push(hint, h));
}

/* The heel and toe of side, with their hints (read_trial()). */
static void foot_points(const struct cmdline *c, int side, struct bp_strv *p,
                        struct bp_strv *hint)
{
	char h[160];
	size_t j;
	for (j = 0; j < 2; j++) {
		snprintf(h, sizeof h, "the %s %s: choose it with --%s=HEEL,TOE%s",
		         side_slug[side], j ? "toe" : "heel", side_slug[side],
		         c->sides == (SIDE_RIGHT | SIDE_LEFT) ?
		         side == SIDE_LEFT ? ", or --side right for the right foot "
		                             "alone" :
		                             ", or --side left for the left foot "
		                             "alone" : "");
		bp_nomem_or_die(bp_strv_push(p, c->foot[side][j]));
		bp_nomem_or_die(bp_strv_push(hint, h));
	}
}

/* How many of the m frames of a (stride 15) have point p finite, and
 * the pelvis too (p the pelvis itself: 12). */
static size_t seen_with_pelvis(const double *a, size_t m, size_t p)
{
	size_t i, n = 0;
	for (i = 0; i < m; i++)
		n += bp_vec_isfinite(a + 15 * i + p) &&
		     bp_vec_isfinite(a + 15 * i + 12);
	return n;
}

/*
 * Detect the events of the chosen sides into e.  The trial's points are
 * the feet (heel, toe per side, in side order) then the pelvis points.
 * dir receives the direction of progression; unseen[side][0 heel, 1 toe]
 * is 1 for a foot marker seen with the pelvis in fewer than two frames
 * (no event of its kind found).
 */
static void detect(const struct cmdline *c, const struct trial *tr,
                   size_t npelvis, struct bp_events *e, double dir[3],
                   int unseen[3][2])
{
	const struct bp_table *t = &tr->t;
	size_t m = t->nrows, i, k, j, nfoot = 0, cap = m / 2 + 1;
	double *a, *ev = malloc(cap * sizeof *ev);
	struct bp_gait_opts o;
	int side;
	/* Per frame: heel, toe (per side), pelvis centre; stride 15. */
	a = malloc(15 * m * sizeof *a);
	if (!a || !ev)
		bp_fatal_nomem();
	for (side = SIDE_RIGHT; side <= SIDE_LEFT; side++)
		nfoot += (c->sides & side) ? 2 : 0;
	for (i = 0; i < m; i++) {
		const double *row = t->v + i * t->ncols + 1;
		double *q = a + 15 * i;
		for (k = 0; k < 12; k++)
			q[k] = NAN;
		for (k = 0; k < nfoot; k++)
			memcpy(q + 3 * k, row + 3 * k, 3 * sizeof *q);
		for (k = 0; k < 3; k++) {
			double s = 0;
			for (j = 0; j < npelvis; j++)
				s += row[3 * (nfoot + j) + k];
			q[12 + k] = s / (double)npelvis;
		}
	}
	/* The pelvis first: seen, and moving unless --direction is given. */
	if (seen_with_pelvis(a, m, 12) < 2)
		bp_fatal_at(tr->file, tr->hl, "the pelvis is seen whole (all of "
		            "its markers) in fewer than two frames: no events to find "
		            "(choose its markers with --pelvis)");
	if (!(c->dir[0] || c->dir[2]) &&
	    bp_gait_direction(dir, NULL, a + 12, m, 15, tr->rate) != BP_OK)
		bp_fatal_at(tr->file, tr->hl, "no direction of progression: the "
		            "pelvis moves less than %g mm/s on average (a treadmill? "
		            "give --direction)", BP_GAIT_MINSPEED);
	bp_gait_opts_default(&o);
	memcpy(o.dir, c->dir, sizeof o.dir);
	o.minsep = c->minsep;
	o.prominence = c->prominence;
	for (side = SIDE_RIGHT, k = 0; side <= SIDE_LEFT; side++) {
		size_t n, q;
		int st;
		if (!(c->sides & side))
			continue;
		for (j = 0; j < 2; j++) {
			st = (j == 0 ? bp_gait_heel_strikes : bp_gait_toe_offs)(
			        ev, cap, &n, a + 3 * (k + j), a + 12, m, 15, tr->rate, &o,
			        dir);
			bp_nomem_or_die(st);
			/* The pelvis is seen and moves: the foot is not seen. */
			unseen[side][j] = st == BP_EDEGEN;
			if (st == BP_EDEGEN)
				continue;
			if (st != BP_OK)
				bp_fatal_at(tr->file, tr->hl, "--min-interval %g s is less "
				            "than one frame", c->minsep);
			for (q = 0; q < n && q < cap; q++)
				bp_nomem_or_die(bp_events_add(
				        e, side_slug[side],
				        j == 0 ? "foot-strike" : "foot-off",
				        bp_num_quantize(bp_table_value_at(t, tr->tcol, ev[q]))));
		}
		k += 2;
	}
	free(a);
	free(ev);
}

/* --event values into e. */
static void given_events(const struct cmdline *c, const struct trial *tr,
                         struct bp_events *e)
{
	size_t i, j;
	for (i = 0; i < c->given.n; i++) {
		char *spec = c->given.v[i], *eq = strchr(spec, '='), *dot;
		struct bp_strv vals = BP_STRV_INIT;
		char side[BP_EVENT_SIDE_MAX], label[BP_EVENT_LABEL_MAX];
		dot = strchr(spec, '.');
		if (!eq || !dot || dot > eq || dot == spec || dot + 1 == eq ||
		    bp_strv_split_list(&vals, eq + 1) != BP_OK)
			bp_fatal_usage("--event: '%s' is not SIDE.LABEL=T,T,...", spec);
		if ((size_t)(dot - spec) >= sizeof side ||
		    (size_t)(eq - dot - 1) >= sizeof label)
			bp_fatal_usage("--event: '%.*s': a side of %zu characters at "
			               "most, a label of %zu", (int)(eq - spec > 100 ? 100 :
			               eq - spec), spec, sizeof side - 1,
			               sizeof label - 1);
		memcpy(side, spec, (size_t)(dot - spec));
		side[dot - spec] = '\0';
		memcpy(label, dot + 1, (size_t)(eq - dot - 1));
		label[eq - dot - 1] = '\0';
		/* The stream's sides (bonepose-stream(5)), and a label that is
		 * a slug once its blanks and signs are dashes. */
		bp_event_slug(side, sizeof side, side);
		if (strcmp(side, "right") && strcmp(side, "left") &&
		    strcmp(side, "general"))
			bp_fatal_usage("--event: '%s': the side is right, left or "
			               "general", spec);
		if (bp_event_slug(label, sizeof label, label) == 0)
			bp_fatal_usage("--event: '%s': the label has no letter or "
			               "digit", spec);
		for (j = 0; j < vals.n; j++) {
			double v = bp_opt_double_or_die("--event", vals.v[j], -1e9, 1e9);
			if (c->frames) {
				v = bp_table_value_at(&tr->t, tr->tcol, v);
				if (isnan(v))
					bp_fatal_at(tr->file, tr->hl, "--event %s: frame %s is "
					            "outside the table's %zu rows", spec,
					            vals.v[j], tr->t.nrows);
			}
			if (bp_events_add(e, side, label, bp_num_quantize(v)) == BP_ENOMEM)
				bp_fatal_nomem();
		}
		bp_strv_free(&vals);
	}
}

/* ---- comparison ------------------------------------------------------- */

/* A difference in frames, to 0.01 frame. */
static double frames01(double d)
{
	return floor(100 * d + 0.5) / 100;
}

/* The difference (frames) of the nearest event of found to each of ref
 * (one side and label), NaN where none is within half the minimum
 * interval; into d (nref values). */
static void differences(const double *ref, size_t nref, const double *found,
                        size_t nfound, double rate, double minsep, double *d)
{
	size_t i, j;
	for (i = 0; i < nref; i++) {
		double best = NAN;
		for (j = 0; j < nfound; j++)
			if (isnan(best) || fabs(found[j] - ref[i]) < fabs(best))
				best = found[j] - ref[i];
		d[i] = fabs(best) <= minsep / 2 ? frames01(best * rate) : NAN;
	}
}

/* Compare e with the events ref of the input, kind by kind: metadata
 * lines, a note, and into cmp (per event of e, the reference and the
 * difference, NaN if none). */
static void compare(const struct cmdline *c, const struct trial *tr,
                    const struct bp_events *ref, const struct bp_events *e,
                    struct bp_meta *m, double *cref, double *cdiff)
{
	int side;
	size_t j, i, q;
	for (i = 0; i < e->n; i++)
		cref[i] = cdiff[i] = NAN;
	for (side = SIDE_RIGHT; side <= SIDE_LEFT; side++) {
		for (j = 0; j < 2 && (c->sides & side); j++) {
			const char *label = j == 0 ? "foot-strike" : "foot-off";
			size_t nr = bp_events_times(ref, side_slug[side], label, NULL, 0);
			size_t nf = bp_events_times(e, side_slug[side], label, NULL, 0);
			double *rt = malloc((nr + 1) * sizeof *rt);
			double *ft = malloc((nf + 1) * sizeof *ft);
			double *d = malloc((nr + 1) * sizeof *d);
			char key[128], *txt;
			struct bp_strv w = BP_STRV_INIT;
			if (!rt || !ft || !d)
				bp_fatal_nomem();
			bp_events_times(ref, side_slug[side], label, rt, nr);
			bp_events_times(e, side_slug[side], label, ft, nf);
			differences(rt, nr, ft, nf, tr->rate, c->minsep, d);
			for (q = 0; q < nr; q++) {
				char num[BP_NUM_BUFSIZE + 1];
				bp_num_format_z(num, d[q]);
				bp_nomem_or_die(bp_strv_push(&w, num));
			}
			/* Each detected event's nearest reference, for --list. */
			for (i = 0; i < e->n; i++) {
				double best = NAN;
				if (strcmp(e->v[i].side, side_slug[side]) ||
				    strcmp(e->v[i].label, label))
					continue;
				for (q = 0; q < nr; q++)
					if (isnan(best) ||
					    fabs(rt[q] - e->v[i].time) < fabs(best - e->v[i].time))
						best = rt[q];
				if (fabs(best - e->v[i].time) <= c->minsep / 2) {
					cref[i] = best;
					cdiff[i] = frames01((e->v[i].time - best) * tr->rate);
				}
			}
			snprintf(key, sizeof key, "gaitevents.compare.%s.%s",
			         side_slug[side], label);
			if (!(txt = bp_strv_join(&w, " ")))
				bp_fatal_nomem();
			bp_meta_set(m, key, nr ? txt : "no events in the input");
			if (nr) {
				bp_note_at(tr->file, 0, "%s %s: %zu found, %zu in the input; "
				           "found - input: %s frames", side_slug[side], label,
				           nf, nr, txt);
			} else {
				char *has = bp_events_present_or_die(ref);
				bp_warn_at(tr->file, 0, "%s %s: %zu found, none in the input "
				           "to compare with (no events.%s.%s; the input has: "
				           "%s)", side_slug[side], label, nf, side_slug[side],
				           label, has);
				free(has);
			}
			free(txt);
			bp_strv_free(&w);
			free(rt);
			free(ft);
			free(d);
		}
	}
}

/* ---- one table ----------------------------------------------------------- */

static void list_events(struct bp_writer *w, const struct bp_events *e,
                        const struct trial *tr, const double *cref,
                        const double *cdiff, int with_cmp, double trial,
                        const char *prov, int first)
{
	static const char *const names[] = {"trial", "label", "frame", "time",
	                                    "reference", "difference"};
	size_t i;
	if (first) {
		struct bp_meta m;
		bp_meta_init(&m);
		bp_meta_add(&m, "gaitevents.list", "one row per event: label SIDE."
		            "LABEL, frame (fractional row index), time (s)" );
		if (with_cmp)
			bp_meta_add(&m, "gaitevents.compare", "reference: the input's "
			            "nearest event of the kind (s); difference: frames, "
			            "found - reference");
		bp_meta_add(&m, "provenance", prov);
		bp_writer_begin(w, "stats", &m, with_cmp ? 6 : 4, names);
		bp_meta_free(&m);
	}
	for (i = 0; i < e->n; i++) {
		char lab[BP_EVENT_SIDE_MAX + BP_EVENT_LABEL_MAX + 2];
		snprintf(lab, sizeof lab, "%s.%s", e->v[i].side, e->v[i].label);
		bp_writer_num(w, trial);
		bp_writer_text(w, lab);
		bp_writer_num(w, bp_num_quantize(bp_table_row_at(&tr->t, tr->tcol,
		                                          e->v[i].time)));
		bp_writer_num(w, e->v[i].time);
		if (with_cmp) {
			bp_writer_num(w, cref[i]);
			bp_writer_num(w, cdiff[i]);
		}
		bp_writer_endrow(w);
	}
}

/* The metadata that say how the events were found: the method, the
 * markers, the direction of progression and the shortest interval. */
static void method_meta(const struct cmdline *c, const struct bp_strv *pts,
                        size_t npelvis, const double dir[3],
                        struct bp_meta *meta)
{
	struct bp_strv pl = BP_STRV_INIT;
	char mk[600], *pj;
	size_t i, len = 0;
	int side;
	if (c->given.n) {
		bp_meta_set(meta, "gaitevents.method", "given (--event)");
		return;
	}
	for (i = pts->n - npelvis; i < pts->n; i++)
		bp_nomem_or_die(bp_strv_push(&pl, pts->v[i]));
	if (!(pj = bp_strv_join(&pl, " ")))
		bp_fatal_nomem();
	bp_meta_set(meta, "gaitevents.method", "Zeni et al. 2008: foot-strike "
	            "at the heel's farthest ahead of the pelvis, foot-off at the "
	            "toe's farthest behind");
	for (side = SIDE_RIGHT; side <= SIDE_LEFT; side++)
		if (c->sides & side && len < 300)
			len += (size_t)snprintf(mk + len, sizeof mk - len,
			                        "%s%s %s %s", len ? ", " : "",
			                        side_slug[side], c->foot[side][0],
			                        c->foot[side][1]);
	snprintf(mk + len, sizeof mk - len, ", pelvis %.250s", pj);
	bp_meta_set(meta, "gaitevents.markers", mk);
	bp_meta_setf(meta, "gaitevents.direction", "%.4f %.4f %.4f%s", dir[0],
	             dir[1], dir[2],
	             c->dir[0] || c->dir[2] ? " (--direction)"
	                                     : " (the pelvis's mean velocity)");
	bp_meta_setf(meta, "gaitevents.min-interval", "%g s", c->minsep);
	free(pj);
	bp_strv_free(&pl);
}

/* "s" unless n is 1. */
static const char *plural(size_t n)
{
	return n == 1 ? "" : "s";
}

/* The events found replace the input's of the same side and label; a kind
 * of which none is found keeps the input's, with a warning (the stream
 * goes on, as with a frame an estimator cannot solve) and a
 * '# gaitevents.not-found:' line.  The counts are noted unless --compare
 * said more. */
static void events_meta(const struct cmdline *c, const struct bp_reader *r,
                        const struct trial *tr, const struct bp_events *e,
                        const struct bp_events *ref, int unseen[3][2],
                        struct bp_meta *meta)
{
	struct bp_strv nf = BP_STRV_INIT;
	char key[64], item[128], why[400];
	size_t j, n[2];
	int side;
	for (side = SIDE_RIGHT; side <= SIDE_LEFT && !c->given.n; side++) {
		if (!(c->sides & side))
			continue;
		for (j = 0; j < 2; j++) {
			const char *label = j == 0 ? "foot-strike" : "foot-off";
			size_t nref = bp_events_times(ref, side_slug[side], label, NULL,
			                              0);
			n[j] = bp_events_times(e, side_slug[side], label, NULL, 0);
			snprintf(key, sizeof key, "events.%s.%s", side_slug[side], label);
			if (n[j]) {
				bp_meta_remove(meta, key);
				continue;
			}
			snprintf(why, sizeof why, "table %zu: no %s %s found (%s %s "
			         "%s)", bp_reader_table_index(r), side_slug[side],
			         j == 0 ? "foot strike" : "foot off",
			         j == 0 ? "the heel" : "the toe", c->foot[side][j],
			         unseen[side][j] ? "is seen with the pelvis in fewer "
			                           "than two frames" :
			         j == 0 ? "never peaks ahead of the pelvis by "
			                  "--prominence within --min-interval" :
			                  "never dips behind the pelvis by --prominence "
			                  "within --min-interval");
			if (nref) {
				snprintf(item, sizeof item, "%s.%s (the input's %zu kept)",
				         side_slug[side], label, nref);
				bp_warn_at(tr->file, 0, "%s: the input's %zu %s kept", why,
				           nref, key);
			} else {
				char *has = bp_events_present_or_die(ref);
				snprintf(item, sizeof item, "%s.%s (none in the input)",
				         side_slug[side], label);
				bp_warn_at(tr->file, 0, "%s, and the input has no %s; it "
				           "has: %s", why, key, has);
				free(has);
			}
			bp_nomem_or_die(bp_strv_push(&nf, item));
		}
		if (!c->compare)
			bp_note_at(tr->file, 0, "table %zu: %s: %zu foot strike%s, %zu "
			           "foot off%s", bp_reader_table_index(r),
			           side_slug[side], n[0], plural(n[0]), n[1],
			           plural(n[1]));
	}
	if (nf.n) {
		char *txt = bp_strv_join(&nf, ", ");
		if (!txt)
			bp_fatal_nomem();
		bp_meta_set(meta, "gaitevents.not-found", txt);
		free(txt);
	}
	bp_strv_free(&nf);
	bp_nomem_or_die(bp_events_to_meta(e, meta));
}

/* The table again, with the events in its metadata. */
static void copy_table(struct bp_reader *r, struct bp_writer *w,
                       const struct bp_meta *meta)
{
	size_t nc = bp_reader_ncols(r), i;
	const char **names = malloc((nc + 1) * sizeof *names);
	if (!names)
		bp_fatal_nomem();
	for (i = 0; i < nc; i++)
		names[i] = bp_reader_colname(r, i);
	if (bp_reader_rewind_table(r) != BP_OK)
		bp_reader_die(r);
	bp_writer_begin(w, bp_reader_kind(r), meta, nc, names);
	while (bp_reader_row_or_die(r))
		bp_writer_row_from(w, bp_reader_values(r), nc, r);
	bp_writer_end(w);
	free(names);
}

/* ---- events from force platforms ---------------------------------- */

/* The column of side's heel (j 0) or toe (j 1) in the trial's table. */
static size_t foot_col(const struct cmdline *c, int side, size_t j)
{
	size_t k = side == SIDE_LEFT && (c->sides & SIDE_RIGHT) ? 2 : 0;
	return 1 + 3 * (k + j);
}

/* A foot marker of the trial at time tt (mm; NaN outside the trial). */
static void marker_at(const struct trial *tr, size_t col, double tt,
                      double p[3])
{
	double x = bp_table_row_at(&tr->t, 0, tt);
	size_t i;
	for (i = 0; i < 3; i++)
		p[i] = bp_table_value_at(&tr->t, col + i, x);
}

struct plate {
	char name[32];
	size_t fy, cx, cz;      /* columns in the forces table read */
	double corners[4][3];
};

/* The platforms of the forces table (FP1, FP2, ... while FPn.force.y is
 * a column) with their corners from '# forces.FPn.corners:'; the columns
 * to read into cols (time first). */
static size_t plates_or_die(struct bp_reader *fr, struct plate **pl,
                            size_t **cols)
{
	const char *file = bp_reader_name(fr);
	size_t n = 0, k, j;
	char name[64];
	long idx;
	*pl = NULL;
	for (;;) {
		snprintf(name, sizeof name, "FP%zu.force.y", n + 1);
		if (bp_reader_find(fr, name) < 0)
			break;
		n++;
	}
	if (!n)
		bp_fatal_at(file, bp_reader_header_line(fr), "no force platform "
		            "(columns FP1.force.y, FP1.cop.x, ... of c3dtobp "
		            "--forces)");
	*pl = calloc(n, sizeof **pl);
	*cols = malloc((1 + 3 * n) * sizeof **cols);
	if (!*pl || !*cols)
		bp_fatal_nomem();
	(*cols)[0] = bp_reader_require_or_die(fr, "time");
	for (k = 0; k < n; k++) {
		struct plate *p = &(*pl)[k];
		const char *v;
		char key[64], *end;
		snprintf(p->name, sizeof p->name, "FP%zu", k + 1);
		snprintf(name, sizeof name, "%s.force.y", p->name);
		(*cols)[1 + 3 * k] = bp_reader_require_or_die(fr, name);
		snprintf(name, sizeof name, "%s.cop.x", p->name);
		(*cols)[2 + 3 * k] = bp_reader_require_or_die(fr, name);
		snprintf(name, sizeof name, "%s.cop.z", p->name);
		(*cols)[3 + 3 * k] = bp_reader_require_or_die(fr, name);
		p->fy = 1 + 3 * k;
		p->cx = 2 + 3 * k;
		p->cz = 3 + 3 * k;
		snprintf(key, sizeof key, "forces.%s.corners", p->name);
		v = bp_meta_get(bp_reader_meta(fr), key);
		idx = bp_reader_meta_line(fr, key);
		if (!v)
			bp_fatal_at(file, bp_reader_header_line(fr), "no '# %s:' (the "
			            "platform's outline, which c3dtobp --forces writes)",
			            key);
		for (j = 0; j < 12; j++) {
			double x = strtod(v, &end);
			if (end == v || !isfinite(x))
				bp_fatal_at(file, idx, "'# %s:' is not 12 numbers", key);
			p->corners[j / 3][j % 3] = x;
			v = end;
		}
		while (*v == ' ' || *v == '\t')
			v++;
		if (*v)
			bp_fatal_at(file, idx, "'# %s:' is not 12 numbers", key);
	}
	return n;
}

/* One platform event before it is combined. */
struct pevent {
	int side;
	int off;         /* 0 foot strike, 1 foot off */
	double t;
	size_t plate;
};

/* The foot of a strike on platform p at time t: the side whose heel is
 * within --plate-margin of the outline, the nearer to the centre of
 * pressure cop when both are; 0 when none is (warned). */
static int strike_side(const struct cmdline *c, const struct trial *tr,
                       const struct plate *p, double t, const double cop[3])
{
	double d[3] = {NAN, NAN, NAN}, h[3][3];
	int side, best = 0;
	char why[200];
	size_t len = 0;
	for (side = SIDE_RIGHT; side <= SIDE_LEFT; side++) {
		if (!(c->sides & side))
			continue;
		marker_at(tr, foot_col(c, side, 0), t, h[side]);
		d[side] = bp_gait_outline_distance(p->corners, h[side]);
		if (d[side] <= c->margin &&
		    (!best || hypot(h[side][0] - cop[0], h[side][2] - cop[2]) <
		              hypot(h[best][0] - cop[0], h[best][2] - cop[2])))
			best = side;
		len += (size_t)snprintf(why + len, sizeof why - len, "%s%s heel %s",
		                        len ? ", " : "", side_slug[side],
		                        isnan(d[side]) ? "not seen" : "");
		if (!isnan(d[side]))
			len += (size_t)snprintf(why + len, sizeof why - len, "%.0f mm "
			                        "%s", fabs(d[side]), d[side] < 0 ?
			                        "inside" : "outside");
	}
	if (!best)
		bp_warn_at(tr->file, 0, "%s: a foot strike at %.4f s with no heel "
		           "within --plate-margin %g mm of the platform (%s): left "
		           "out", p->name, t, c->margin, why);
	return best;
}

/* Whether side's foot is in stance at t by the markers' events e: after
 * a foot strike with no foot off between, or before a first foot off
 * with no strike before it. */
static int in_stance(const struct bp_events *e, int side, double t)
{
	double last_fs = -INFINITY, last_fo = -INFINITY, first_fo = INFINITY;
	size_t j;
	for (j = 0; j < e->n; j++) {
		const struct bp_event *v = &e->v[j];
		if (strcmp(v->side, side_slug[side]) != 0)
			continue;
		if (strcmp(v->label, "foot-strike") == 0 && v->time <= t &&
		    v->time > last_fs)
			last_fs = v->time;
		if (strcmp(v->label, "foot-off") == 0) {
			if (v->time <= t && v->time > last_fo)
				last_fo = v->time;
			if (v->time < first_fo)
				first_fo = v->time;
		}
	}
	if (last_fs > -INFINITY)
		return last_fs > last_fo;
	return t < first_fo;
}

/* Whether the other foot stands on platform p at a frame of the contact
 * [on, off]: in stance by the markers' events e, and its heel or toe
 * inside the outline by more than --plate-margin (a foot swinging over
 * the platform does not count, nor one landing on the next platform, its
 * heel over this one's edge while the markers' strike, early, already
 * counts it in stance). */
static int other_foot_on(const struct cmdline *c, const struct trial *tr,
                         const struct bp_events *e, const struct plate *p,
                         int side, double on, double off)
{
	int other = side == SIDE_RIGHT ? SIDE_LEFT : SIDE_RIGHT;
	double q[3], t, step = 1 / tr->rate;
	size_t j;
	if (!(c->sides & other))
		return 0;
	for (t = on; t <= off; t += step) {
		if (!in_stance(e, other, t))
			continue;
		for (j = 0; j < 2; j++) {
			marker_at(tr, foot_col(c, other, j), t, q);
			if (bp_gait_outline_distance(p->corners, q) < -c->margin)
				return 1;
		}
	}
	return 0;
}

/* The platforms' events of the forces table read from fr. */
static size_t platform_events_or_die(const struct cmdline *c,
                                     struct bp_reader *fr,
                                     const struct trial *tr,
                                     const struct bp_events *e,
                                     struct pevent **pe)
{
	struct bp_table ft;
	struct plate *pl;
	size_t *cols, np, k, i, n = 0, cap = 0, nc;
	struct bp_gait_contact *ct = NULL;
	int st;
	np = plates_or_die(fr, &pl, &cols);
	bp_table_init(&ft);
	st = bp_table_read(&ft, fr, cols, 1 + 3 * np);
	bp_nomem_or_die(st);
	if (st != BP_OK)
		bp_reader_die(fr);
	*pe = NULL;
	for (k = 0; k < np; k++) {
		const struct plate *p = &pl[k];
		if (bp_gait_plate_contacts(NULL, 0, &nc, ft.v + p->fy, ft.ncols,
		                           ft.v, ft.ncols, ft.nrows, c->fon,
		                           c->foff) != BP_OK)
			bp_fatal("%s: the force table is empty", p->name);
		ct = realloc(ct, (nc + 1) * sizeof *ct);
		if (!ct)
			bp_fatal_nomem();
		bp_gait_plate_contacts(ct, nc, &nc, ft.v + p->fy, ft.ncols, ft.v,
		                       ft.ncols, ft.nrows, c->fon, c->foff);
		for (i = 0; i < nc; i++) {
			double cop[3];
			int side;
			if (isnan(ct[i].on))
				continue; /* loaded from the start: whose foot? */
			cop[0] = ft.v[ct[i].first * ft.ncols + p->cx];
			cop[1] = 0;
			cop[2] = ft.v[ct[i].first * ft.ncols + p->cz];
			side = strike_side(c, tr, p, ct[i].on, cop);
			if (!side)
				continue;
			if (n + 2 > cap) {
				cap = 2 * cap + 8;
				*pe = realloc(*pe, cap * sizeof **pe);
				if (!*pe)
					bp_fatal_nomem();
			}
			(*pe)[n++] = (struct pevent){side, 0, ct[i].on, k};
			if (isnan(ct[i].off))
				continue;
			if (other_foot_on(c, tr, e, p, side, ct[i].on, ct[i].off)) {
				bp_warn_at(tr->file, 0, "%s: both feet on it between %.4f "
				           "and %.4f s: its foot off is left out", p->name,
				           ct[i].on, ct[i].off);
				continue;
			}
			(*pe)[n++] = (struct pevent){side, 1, ct[i].off, k};
		}
	}
	free(ct);
	free(cols);
	free(pl);
	bp_table_free(&ft);
	return n;
}

/*
 * --forces: the platforms' events replace the detected event of the same
 * side and kind nearest to each (within half --min-interval), or are
 * added; '# gaitevents.plates:' lists them with the difference from the
 * markers' event, and a note sums the differences up.
 */
static void combine_plates_or_die(const struct cmdline *c,
                                  struct bp_reader *fr,
                                  const struct trial *tr, struct bp_events *e,
                                  struct bp_meta *meta, size_t index)
{
	struct pevent *pe;
	struct bp_strv items = BP_STRV_INIT;
	size_t n = platform_events_or_die(c, fr, tr, e, &pe), i, j;
	size_t nrep[2] = {0, 0}, nadd = 0;
	double sum[2] = {0, 0}, lo[2] = {INFINITY, INFINITY};
	double hi[2] = {-INFINITY, -INFINITY};
	char item[256];
	for (i = 0; i < n; i++) {
		const char *label = pe[i].off ? "foot-off" : "foot-strike";
		size_t best = e->n;
		double bd = INFINITY;
		for (j = 0; j < e->n; j++)
			if (strcmp(e->v[j].side, side_slug[pe[i].side]) == 0 &&
			    strcmp(e->v[j].label, label) == 0 &&
			    fabs(e->v[j].time - pe[i].t) < bd) {
				bd = fabs(e->v[j].time - pe[i].t);
				best = j;
			}
		if (best < e->n && bd <= c->minsep / 2) {
			double d = (pe[i].t - e->v[best].time) * 1000;
			snprintf(item, sizeof item, "%s.%s %.4f (markers %.4f: "
			         "%+.1f ms)", side_slug[pe[i].side], label, pe[i].t,
			         e->v[best].time, d);
			e->v[best].time = bp_num_quantize(pe[i].t);
			sum[pe[i].off] += d;
			lo[pe[i].off] = d < lo[pe[i].off] ? d : lo[pe[i].off];
			hi[pe[i].off] = d > hi[pe[i].off] ? d : hi[pe[i].off];
			nrep[pe[i].off]++;
		} else {
			snprintf(item, sizeof item, "%s.%s %.4f (no markers' event "
			         "within %g s: added)", side_slug[pe[i].side], label,
			         pe[i].t, c->minsep / 2);
			bp_nomem_or_die(bp_events_add(e, side_slug[pe[i].side], label,
			                              bp_num_quantize(pe[i].t)));
			nadd++;
		}
		{
			char full[300];
			snprintf(full, sizeof full, "FP%zu %s", pe[i].plate + 1, item);
			bp_nomem_or_die(bp_strv_push(&items, full));
		}
	}
	bp_events_sort(e);
	bp_meta_setf(meta, "gaitevents.plate-threshold", "%g N up, %g N down "
	             "(events where the normal force crosses %g N); heels "
	             "within %g mm of a platform", c->fon, c->foff, c->foff,
	             c->margin);
	if (items.n) {
		char *v = bp_strv_join(&items, "; ");
		if (!v)
			bp_fatal_nomem();
		bp_meta_set(meta, "gaitevents.plates", v);
		free(v);
	} else {
		bp_meta_set(meta, "gaitevents.plates", "none (no foot strike on a "
		            "platform)");
	}
	for (j = 0; j < 2; j++)
		if (nrep[j])
			bp_note_at(tr->file, 0, "table %zu: %zu foot %s%s from the "
			           "platforms instead of the markers': platform - "
			           "markers %+.1f ms on average (%+.1f to %+.1f)", index,
			           nrep[j], j ? "off" : "strike", plural(nrep[j]),
			           sum[j] / (double)nrep[j], lo[j], hi[j]);
	if (nadd)
		bp_note_at(tr->file, 0, "table %zu: %zu event%s from the platforms "
		           "added (no markers' event near)", index, nadd,
		           plural(nadd));
	bp_strv_free(&items);
	free(pe);
}

static void process_table(const struct cmdline *c, struct bp_reader *r,
                          struct bp_reader *fr, struct bp_writer *w,
                          const char *prov, int first)
{
	struct bp_strv pts = BP_STRV_INIT, hint = BP_STRV_INIT;
	struct bp_events e, ref;
	struct trial tr;
	struct bp_meta meta;
	struct bp_error err;
	double dir[3] = {NAN, NAN, NAN}, *cref = NULL, *cdiff = NULL;
	double trial = (double)bp_reader_trial_or_die(r, 0);
	size_t npelvis = 0;
	int side, unseen[3][2] = {{0, 0}, {0, 0}, {0, 0}};
	bp_events_init(&e);
	bp_events_init(&ref);
	if (bp_events_from_meta(&ref, bp_reader_meta(r), &err) != BP_OK)
		bp_fatal_at(bp_reader_name(r), bp_reader_header_line(r), "%s",
		            err.msg);
	if (!c->given.n) {
		bp_reader_expect_kind_or_die(r, "markers");
		for (side = SIDE_RIGHT; side <= SIDE_LEFT; side++)
			if (c->sides & side)
				foot_points(c, side, &pts, &hint);
		npelvis = pts.n;
		pelvis_points(c, r, &pts, &hint);
		npelvis = pts.n - npelvis;
	}
	read_trial(r, &pts, &hint, &tr);
	if (c->given.n)
		given_events(c, &tr, &e);
	else
		detect(c, &tr, npelvis, &e, dir, unseen);
	bp_events_sort(&e);
	bp_meta_init(&meta);
	bp_meta_copy(&meta, bp_reader_meta(r));
	method_meta(c, &pts, npelvis, dir, &meta);
	if (fr) {
		if (first)
			bp_reader_next_table_or_die(fr);
		else if (!bp_reader_another_table_or_die(fr, 0))
			bp_fatal_at(bp_reader_name(fr), 0, "%zu table%s, fewer than "
			            "the markers' (one forces table a trial)",
			            bp_reader_table_index(fr) + 1,
			            plural(bp_reader_table_index(fr) + 1));
		combine_plates_or_die(c, fr, &tr, &e, &meta,
		                      bp_reader_table_index(r));
	}
	if (c->compare) {
		cref = malloc((e.n + 1) * sizeof *cref);
		cdiff = malloc((e.n + 1) * sizeof *cdiff);
		if (!cref || !cdiff)
			bp_fatal_nomem();
		compare(c, &tr, &ref, &e, &meta, cref, cdiff);
	}
	events_meta(c, r, &tr, &e, &ref, unseen, &meta);
	bp_meta_add(&meta, "provenance", prov);
	if (c->list)
		/* Read to the end of the table: it has been, by read_trial(). */
		list_events(w, &e, &tr, cref, cdiff, c->compare, trial, prov, first);
	else
		copy_table(r, w, &meta);
	bp_meta_free(&meta);
	bp_events_free(&e);
	bp_events_free(&ref);
	bp_strv_free(&pts);
	bp_strv_free(&hint);
	bp_table_free(&tr.t);
	free(cref);
	free(cdiff);
}

int main(int argc, char **argv)
{
	struct cmdline c;
	struct bp_reader *r, *fr = NULL;
	struct bp_writer *w;
	char *prov, *keep[2] = {NULL, NULL};
	int first = 1;

	bp_cli_init(argv[0]);
	parse_args(&c, argc, argv, keep);
	prov = bp_cli_provenance_or_die(argc, argv);
	r = bp_reader_open_or_die(c.input, c.list ? 0 : BP_READ_REWINDABLE);
	if (c.forces)
		fr = bp_reader_open_or_die(c.forces, 0);
	w = bp_writer_open_or_die(c.output);
	bp_reader_next_table_or_die(r);
	do {
		process_table(&c, r, fr, w, prov, first);
		first = 0;
	} while (bp_reader_another_table_or_die(r, 0));
	if (fr)
		bp_reader_close(fr);
	if (c.list)
		bp_writer_end(w);
	bp_reader_close(r);
	bp_strv_free(&c.given);
	free(keep[0]);
	free(keep[1]);
	free(prov);
	bp_writer_close_or_die(w);
	return BP_EXIT_OK;
}
