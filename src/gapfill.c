/*
 * gapfill - fill the gaps (runs of missing frames) of the points of a
 * marker stream: linear or cubic spline interpolation, or the rigid-body
 * fill of a marker from the other markers of its cluster; never at the
 * ends of a table, never longer than --max-gap.  See gapfill(1).
 *
 * The filling is the library's streaming filler (gapfill.h), which holds
 * a window of rows, not the table.  The table is read twice (a pipe is
 * spooled to a temporary file): once to count what will be filled, for
 * the metadata that comes before the rows, and once to write it.
 */
#include "bpprog.h"
#include "gapfill.h"
#include "bonepose/table.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const method_names[] = {"linear", "spline", "rigid", NULL};
static const char *const fallback_names[] = {"linear", "spline", "none", NULL};

static void usage(void)
{
	printf(
"Usage: gapfill [OPTION]... [FILE]\n"
"Fill the gaps (runs of missing frames) of the points of a bonepose marker\n"
"stream (FILE or standard input) and write it to standard output.  Gaps at\n"
"the first or last frame of a table are never filled (no extrapolation);\n"
"gaps longer than --max-gap stay NaN.\n"
"\n"
"  -g, --max-gap=N       fill gaps of at most N frames, or of at most a\n"
"                        time with an 's': 0.1s [10]\n"
"  -m, --method=NAME     linear, spline (natural cubic spline through the\n"
"                        samples around the gap) or rigid (the marker\n"
"                        carried by the rest of its cluster) [spline]\n"
"  -p, --points=LIST     points to fill: comma-separated names or globs\n"
"                        [every point not named in '# landmarks:']\n"
"  -c, --cluster=LIST    rigid: a cluster, as names and globs or the name\n"
"                        of a '# cluster.NAME:' or '# segment.SEG:' list;\n"
"                        may be repeated [every such list of the metadata]\n"
"  -f, --fallback=NAME   rigid: linear, spline or none, for the gaps the\n"
"                        rigid fill cannot fill whole and the points of no\n"
"                        cluster [none]\n"
"  -w, --window=N        spline: valid samples used on each side [10]\n"
"  -n, --context=N       rigid: frames on each side that place the marker\n"
"                        in its cluster [10]\n"
BP_HELP_OUTPUT("")
BP_HELP_QUIET("", "summary or warnings")
BP_HELP_END("")
"\n"
"See gapfill(1), bonepose(7).\n");
	exit(BP_EXIT_OK);
}

struct cmdline {
	int method, fallback;
	double maxgap;       /* frames, or seconds if maxgap_s */
	int maxgap_s;
	const char *maxgap_arg;
	const char *points;
	struct bp_strv clusters; /* --cluster, as given */
	long window, context;
	const char *output, *input;
};

static void parse_max_gap(struct cmdline *c, const char *arg)
{
	size_t n = strlen(arg);
	c->maxgap_arg = arg;
	if (n > 1 && arg[n - 1] == 's') {
		char buf[64];
		if (n >= sizeof buf)
			bp_fatal_usage("invalid time '%s' for --max-gap", arg);
		memcpy(buf, arg, n - 1);
		buf[n - 1] = '\0';
		c->maxgap = bp_opt_double_or_die("--max-gap", buf, 1e-9, 1e6);
		c->maxgap_s = 1;
	} else {
		c->maxgap = (double)bp_opt_long_or_die("--max-gap", arg, 1,
		                                       100000000L);
		c->maxgap_s = 0;
	}
}

static void parse_args(struct cmdline *c, int argc, char **argv)
{
	static const struct option longopts[] = {
		{"cluster", required_argument, NULL, 'c'},
		{"context", required_argument, NULL, 'n'},
		{"fallback", required_argument, NULL, 'f'},
		{"max-gap", required_argument, NULL, 'g'},
		{"method", required_argument, NULL, 'm'},
		{"points", required_argument, NULL, 'p'},
		{"window", required_argument, NULL, 'w'},
		BP_CLI_COMMON_LONGOPTS,
		{NULL, 0, NULL, 0}};
	int ch, fallback_set = 0;
	memset(c, 0, sizeof *c);
	c->method = BP_GAPFILL_SPLINE;
	c->fallback = BP_GAPFILL_NONE;
	c->maxgap = 10;
	c->maxgap_arg = "10";
	c->window = 10;
	c->context = 10;
	bp_strv_init(&c->clusters);
	while ((ch = getopt_long(argc, argv, "c:f:g:hm:n:o:p:qVw:", longopts,
	                         NULL)) != -1) {
		switch (ch) {
		case 'c':
			bp_nomem_or_die(bp_strv_push(&c->clusters, optarg));
			break;
		case 'f': {
			int f = bp_opt_choice_or_die("--fallback", optarg,
			                             fallback_names);
			c->fallback = f == 2 ? BP_GAPFILL_NONE : f;
			fallback_set = 1;
			break;
		}
		case 'g':
			parse_max_gap(c, optarg);
			break;
		case 'm':
			/* In the order of BP_GAPFILL_LINEAR, _SPLINE, _RIGID. */
			c->method = bp_opt_choice_or_die("--method", optarg,
			                                 method_names);
			break;
		case 'n':
			c->context = bp_opt_long_or_die("--context", optarg, 1, 100000);
			break;
		case 'p':
			c->points = optarg;
			break;
		case 'w':
			c->window = bp_opt_long_or_die("--window", optarg, 2, 100000);
			break;
		default:
			bp_cli_common_option_or_exit(ch, optarg, &c->output, usage);
		}
	}
	bp_cli_operand_or_die(argc, argv, optind, &c->input);
	if (c->method != BP_GAPFILL_RIGID && (fallback_set || c->clusters.n))
		bp_fatal_usage("--%s applies to --method=rigid only",
		               fallback_set ? "fallback" : "cluster");
}

/* ---- clusters ---------------------------------------------------------- */

/* The clusters of a table, each a list of point names. */
struct clusters {
	size_t n;
	struct bp_strv *v;
};

static void clusters_add(struct clusters *cl, struct bp_strv *names)
{
	struct bp_strv *v = realloc(cl->v, (cl->n + 1) * sizeof *v);
	if (!v)
		bp_fatal_nomem();
	cl->v = v;
	cl->v[cl->n++] = *names;
	bp_strv_init(names);
}

static void clusters_free(struct clusters *cl)
{
	size_t i;
	for (i = 0; i < cl->n; i++)
		bp_strv_free(&cl->v[i]);
	free(cl->v);
	cl->n = 0;
	cl->v = NULL;
}

/* The clusters: each --cluster (bp_cluster_or_die()), else every
 * cluster and segment list of the metadata, in order, its points of the
 * stream. */
static void get_clusters(const struct cmdline *c, const struct bp_reader *r,
                         struct clusters *cl)
{
	const struct bp_meta *m = bp_reader_meta(r);
	size_t i, klen;
	for (i = 0; i < c->clusters.n; i++) {
		struct bp_strv names = BP_STRV_INIT;
		if (bp_cluster_or_die(r, NULL, c->clusters.v[i], "--cluster",
		                      "cluster", NULL, &names) < 4)
			bp_fatal_at(bp_reader_name(r), bp_reader_line(r),
			            "--cluster %s: %zu point%s of the stream: a rigid "
			            "fill needs a cluster of at least 4",
			            c->clusters.v[i], names.n,
			            names.n == 1 ? "" : "s");
		clusters_add(cl, &names);
	}
	if (c->clusters.n)
		return;
	for (i = 0; i < bp_meta_count(m); i++) {
		const char *v, *key = bp_meta_key(m, i, &klen, &v);
		struct bp_strv names = BP_STRV_INIT;
		if (!key || klen < 8 || (strncmp(key, "cluster.", 8) != 0 &&
		                         strncmp(key, "segment.", 8) != 0))
			continue;
		bp_nomem_or_die(bp_strv_split_words(&names, v));
		clusters_add(cl, &names);
	}
}

/* ---- one table --------------------------------------------------------- */

struct plan {
	struct bp_strv names;           /* the points filled */
	struct bp_gapfill_point *pts;
	size_t **donors;                /* per point, for rigid */
	size_t maxlen;                  /* frames */
	double rate;                    /* Hz, NaN if not known */
};

static void plan_free(struct plan *p)
{
	size_t k;
	for (k = 0; k < p->names.n; k++)
		free(p->donors[k]);
	free(p->donors);
	free(p->pts);
	bp_strv_free(&p->names);
}

/* The donors of point name: the other points of the stream in the first
 * cluster holding it, into d (room for every point); returns how many. */
static size_t donors_of(const struct clusters *cl, const struct bp_reader *r,
                        const char *name, size_t *d)
{
	size_t i, j, n = 0;
	for (i = 0; i < cl->n; i++) {
		if (bp_strv_find(&cl->v[i], name) < 0)
			continue;
		for (j = 0; j < cl->v[i].n; j++) {
			long idx[3];
			if (strcmp(cl->v[i].v[j], name) != 0 &&
			    bp_reader_find_point(r, cl->v[i].v[j], idx) == BP_OK)
				d[n++] = (size_t)idx[0];
		}
		return n;
	}
	return 0;
}

/* --max-gap in frames: seconds need the rate, from '# rate:' or else the
 * first two rows' time step (then the reader is rewound). */
static size_t max_gap_frames(const struct cmdline *c, struct bp_reader *r,
                             double *rate)
{
	struct bp_error err;
	double f;
	*rate = NAN;
	if (bp_meta_get(bp_reader_meta(r), "rate") &&
	    bp_table_rate(bp_reader_meta(r), NULL, 0, 1, rate, &err) != BP_OK)
		bp_fatal_at(bp_reader_name(r), bp_reader_header_line(r), "%s",
		            err.msg);
	if (!c->maxgap_s)
		return (size_t)c->maxgap;
	if (!isfinite(*rate)) {
		long tc = bp_reader_find(r, "time");
		double t[2] = {NAN, NAN};
		int k = 0;
		while (tc >= 0 && k < 2 && bp_reader_row_or_die(r))
			t[k++] = bp_reader_values(r)[tc];
		if (bp_reader_rewind_table(r) != BP_OK)
			bp_reader_die(r);
		if (!(t[1] > t[0]))
			bp_fatal_at(bp_reader_name(r), bp_reader_header_line(r),
			            "--max-gap %s: no '# rate:' metadata and no time "
			            "step in the first two rows to turn seconds into "
			            "frames", c->maxgap_arg);
		*rate = 1 / (t[1] - t[0]);
	}
	f = floor(c->maxgap * *rate + 0.5);
	if (f < 1)
		bp_fatal_at(bp_reader_name(r), bp_reader_header_line(r),
		            "--max-gap %s is less than one frame at %g Hz",
		            c->maxgap_arg, *rate);
	return f > 1e8 ? (size_t)1e8 : (size_t)f;
}

static void make_plan(const struct cmdline *c, struct bp_reader *r,
                      struct plan *p)
{
	struct clusters cl = {0, NULL};
	size_t k, np;
	memset(p, 0, sizeof *p);
	bp_strv_init(&p->names);
	p->maxlen = max_gap_frames(c, r, &p->rate);
	np = bp_select_points_or_die(r, c->points, "--points", &p->names);
	if (c->method == BP_GAPFILL_RIGID)
		get_clusters(c, r, &cl);
	p->pts = calloc(np + 1, sizeof *p->pts);
	p->donors = calloc(np + 1, sizeof *p->donors);
	if (!p->pts || !p->donors)
		bp_fatal_nomem();
	for (k = 0; k < np; k++) {
		struct bp_gapfill_point *pt = &p->pts[k];
		long idx[3];
		bp_reader_find_point(r, p->names.v[k], idx);
		pt->col = (size_t)idx[0];
		pt->method = c->method;
		pt->fallback = BP_GAPFILL_NONE;
		if (c->method != BP_GAPFILL_RIGID)
			continue;
		p->donors[k] = malloc(bp_reader_ncols(r) * sizeof **p->donors);
		if (!p->donors[k])
			bp_fatal_nomem();
		pt->ndonors = donors_of(&cl, r, p->names.v[k], p->donors[k]);
		pt->donors = p->donors[k];
		pt->fallback = c->fallback;
		if (pt->ndonors >= 3)
			continue;
		/* No cluster of three other markers: the fallback, or an error. */
		if (c->fallback == BP_GAPFILL_NONE)
			bp_fatal_at(bp_reader_name(r), bp_reader_header_line(r),
			            "--method=rigid: point '%s' has %s (a cluster of "
			            "it and at least 3 other points of the stream is "
			            "needed: --cluster, or --fallback)", p->names.v[k],
			            pt->ndonors ? "fewer than 3 donors" : "no cluster");
		pt->method = c->fallback;
		pt->ndonors = 0;
		pt->donors = NULL;
	}
	clusters_free(&cl);
}

/* The time column of the first pass: a gap is filled over rows taken as
 * consecutive frames, so rows missing (or uneven) are refused, as the
 * filters refuse them.  The rate is the plan's, else the first two
 * finite times' step. */
struct timecol {
	long col;
	double first;
	struct bp_time_check chk;
};

static void time_row(struct bp_reader *r, struct timecol *tc, double t)
{
	struct bp_error err;
	int st = BP_OK;
	if (tc->col < 0 || !isfinite(t))
		return;
	if (!(tc->chk.rate > 0)) {
		if (isnan(tc->first)) {
			tc->first = t;
			return;
		}
		bp_time_check_init(&tc->chk, 1 / (t - tc->first));
		if (!(tc->chk.rate > 0) || !isfinite(tc->chk.rate))
			bp_fatal_at(bp_reader_name(r), bp_reader_line(r), "time %.9g s "
			            "after %.9g s: rows repeated or out of order", t,
			            tc->first);
		st = bp_time_check_row(&tc->chk, tc->first, &err);
	}
	if (st == BP_OK)
		st = bp_time_check_row(&tc->chk, t, &err);
	if (st != BP_OK)
		bp_fatal_at(bp_reader_name(r), bp_reader_line(r), "%s (a gap is "
		            "filled over consecutive frames)", err.msg);
}

/* Run the filler over the rows of the table; with w, write them (else,
 * the first pass, check the time column). */
static void fill_rows(const struct cmdline *c, struct bp_reader *r,
                      const struct plan *p, struct bp_writer *w,
                      struct bp_gapfill_stream **sp)
{
	struct bp_gapfill_stream_opts so;
	struct bp_gapfill_stream *s;
	struct timecol tc;
	size_t nc = bp_reader_ncols(r);
	double *row = malloc((nc + 1) * sizeof *row);
	int st;
	tc.col = w ? -1 : bp_reader_find(r, "time");
	tc.first = NAN;
	bp_time_check_init(&tc.chk, p->rate);
	if (!row)
		bp_fatal_nomem();
	so.maxlen = p->maxlen;
	so.window = (size_t)c->window;
	so.nref = (size_t)c->context;
	st = bp_gapfill_stream_new(&s, nc, p->pts, p->names.n, &so);
	bp_nomem_or_die(st);
	if (st != BP_OK)
		bp_fatal("internal error: the gap filler refused its plan");
	while (bp_reader_row_or_die(r)) {
		if (tc.col >= 0)
			time_row(r, &tc, bp_reader_values(r)[tc.col]);
		bp_nomem_or_die(bp_gapfill_stream_push(s, bp_reader_values(r)));
		while (bp_gapfill_stream_pop(s, row))
			if (w)
				bp_writer_row(w, row, nc);
	}
	bp_nomem_or_die(bp_gapfill_stream_end(s));
	while (bp_gapfill_stream_pop(s, row))
		if (w)
			bp_writer_row(w, row, nc);
	free(row);
	*sp = s;
}

/* "N frames" or "N frames (T s at R Hz)". */
static void meta_max_gap(const struct cmdline *c, const struct plan *p,
                         struct bp_meta *m)
{
	if (c->maxgap_s)
		bp_meta_setf(m, "gapfill.max-gap", "%zu frames (%g s at %g Hz)",
		             p->maxlen, c->maxgap, p->rate);
	else
		bp_meta_setf(m, "gapfill.max-gap", "%zu frames", p->maxlen);
}

/* The metadata and the summary of what the filler did. */
static void report(const struct cmdline *c, const struct bp_reader *r,
                   const struct plan *p, const struct bp_gapfill_stream *s,
                   struct bp_meta *m)
{
	struct bp_gapfill_stream_diag d;
	struct bp_strv per = BP_STRV_INIT;
	char filled[256], left[256];
	size_t k, nfill;
	bp_gapfill_stream_diag(s, &d);
	nfill = d.filled_linear + d.filled_spline + d.spline_as_linear +
	        d.filled_rigid + d.filled_fallback + d.partial_rigid;
	if (c->method == BP_GAPFILL_RIGID)
		/* The fallback fills the gaps the rigid fill could not and the
		 * points of no cluster. */
		snprintf(filled, sizeof filled, "%zu filled (rigid %zu, rigid in "
		         "part %zu, %s %zu)", nfill, d.filled_rigid, d.partial_rigid,
		         c->fallback == BP_GAPFILL_NONE ? "fallback"
		                                        : fallback_names[c->fallback],
		         d.filled_fallback + d.filled_linear + d.filled_spline +
		                 d.spline_as_linear);
	else
		snprintf(filled, sizeof filled, "%zu filled (spline %zu, linear %zu)",
		         nfill, d.filled_spline, d.filled_linear + d.spline_as_linear);
	snprintf(left, sizeof left, "%zu left (%zu at the ends, %zu longer than "
	         "%zu frames, %zu without donors)",
	         d.left_edge + d.left_long + d.left_nodonors, d.left_edge,
	         d.left_long, p->maxlen, d.left_nodonors);
	for (k = 0; k < p->names.n; k++) {
		size_t f, l;
		char buf[300];
		bp_gapfill_stream_point(s, k, &f, &l);
		if (!f)
			continue;
		snprintf(buf, sizeof buf, "%s:%zu", p->names.v[k], f);
		bp_nomem_or_die(bp_strv_push(&per, buf));
	}
	bp_meta_setf(m, "gapfill.gaps", "%zu found, %s, %s", d.gaps, filled,
	             left);
	bp_meta_setf(m, "gapfill.samples", "%zu filled, %zu left missing",
	             d.samples_filled, d.samples_left);
	bp_nomem_or_die(bp_meta_set_words(m, "gapfill.filled", &per));
	if (c->method == BP_GAPFILL_RIGID && isfinite(d.rigid_spread))
		bp_meta_setf(m, "gapfill.rigid-spread", "%.3f mm (the largest RMS "
		             "wander of a filled marker in its cluster around a gap)",
		             d.rigid_spread);
	bp_note_at(bp_reader_name(r), 0, "table %zu: %zu points, %zu gaps: %s, "
	           "%s; %zu samples filled", bp_reader_table_index(r),
	           p->names.n, d.gaps, filled, left, d.samples_filled);
	bp_strv_free(&per);
}

static void process_table(const struct cmdline *c, struct bp_reader *r,
                          struct bp_writer *w, const char *prov)
{
	struct plan p;
	struct bp_gapfill_stream *s;
	struct bp_meta meta;
	size_t nc = bp_reader_ncols(r), i, k;
	char *used, mbuf[64];
	const char **names;
	bp_reader_expect_kind_or_die(r, "markers");
	make_plan(c, r, &p);
	used = calloc(nc + 1, 1);
	names = malloc((nc + 1) * sizeof *names);
	if (!used || !names)
		bp_fatal_nomem();
	if (p.names.n == 0)
		bp_warn_at(bp_reader_name(r), bp_reader_header_line(r),
		           "no point selected: the table passes unchanged");
	/* First pass: only the columns the filler reads are parsed, and the
	 * time column (fill_rows() checks it). */
	if (bp_reader_find(r, "time") >= 0)
		used[bp_reader_find(r, "time")] = 1;
	for (k = 0; k < p.names.n; k++) {
		for (i = 0; i < 3; i++)
			used[p.pts[k].col + i] = 1;
		for (i = 0; i < p.pts[k].ndonors; i++)
			used[p.pts[k].donors[i]] = used[p.pts[k].donors[i] + 1] =
			        used[p.pts[k].donors[i] + 2] = 1;
	}
	for (i = 0; i < nc; i++) {
		bp_reader_skip(r, i, !used[i]);
		names[i] = bp_reader_colname(r, i);
	}
	bp_meta_init(&meta);
	bp_meta_copy(&meta, bp_reader_meta(r));
	if (p.names.n) {
		fill_rows(c, r, &p, NULL, &s);
		if (bp_reader_rewind_table(r) != BP_OK)
			bp_reader_die(r);
		if (c->method == BP_GAPFILL_SPLINE)
			snprintf(mbuf, sizeof mbuf, "spline (window %ld)", c->window);
		else if (c->method == BP_GAPFILL_RIGID)
			snprintf(mbuf, sizeof mbuf, "rigid (context %ld, fallback %s)",
			         c->context, fallback_names[c->fallback ==
			                 BP_GAPFILL_NONE ? 2 : c->fallback]);
		else
			snprintf(mbuf, sizeof mbuf, "linear");
		bp_meta_set(&meta, "gapfill.method", mbuf);
		meta_max_gap(c, &p, &meta);
		bp_nomem_or_die(bp_meta_set_words(&meta, "gapfill.points", &p.names));
		report(c, r, &p, s, &meta);
		bp_gapfill_stream_free(s);
	}
	bp_meta_add(&meta, "provenance", prov);
	for (i = 0; i < nc; i++)
		bp_reader_skip(r, i, 0);
	bp_writer_begin(w, "markers", &meta, nc, names);
	if (p.names.n) {
		fill_rows(c, r, &p, w, &s);
		bp_gapfill_stream_free(s);
	} else {
		while (bp_reader_row_or_die(r))
			bp_writer_row_from(w, bp_reader_values(r), nc, r);
	}
	bp_writer_end(w);
	bp_meta_free(&meta);
	plan_free(&p);
	free(used);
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
	bp_strv_free(&c.clusters);
	bp_filter_close_or_die(&f);
	return BP_EXIT_OK;
}
