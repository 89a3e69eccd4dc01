/*
 * bptotrc - a bonepose marker stream as a TRC file (the Motion Analysis
 * layout that OpenSim reads).  See bptotrc(1).
 */
#include "bpprog.h"
#include "axes.h"
#include "bonepose/trc.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void usage(void)
{
	printf(
"Usage: bptotrc [OPTION]... [FILE]\n"
"Write the points of a bonepose marker stream (FILE or standard input) as a\n"
"TRC file (OpenSim / Motion Analysis layout) on standard output.\n"
"\n"
"  -a, --axes=MAP        the TRC file's axes as in trctobp: the file axes\n"
"                        that bonepose x, y, z come from (inverted here)\n"
"                        [X,Y,Z]\n"
"  -u, --units=U         units of the TRC file: mm, cm or m [mm]\n"
"  -p, --points=LIST     write only these points (names or globs) [all]\n"
"  -r, --rate=HZ         DataRate when the stream has no '# rate:' [from\n"
"                        the time column]\n"
"  -t, --trial=K         the table (from 0) of a multi-table stream [0]\n"
BP_HELP_OUTPUT("")
BP_HELP_QUIET("", "warnings")
BP_HELP_END("")
"\n"
"Frame# is frame + the stream's '# trc.first-frame:' (1 if absent).\n"
"See bptotrc(1), bonepose(7).\n");
	exit(BP_EXIT_OK);
}

struct cmdline {
	struct bp_axes axes;
	const char *units;
	const char *points;
	double rate;
	long trial;
	const char *output;
	const char *input;
};

static void parse_args(struct cmdline *c, int argc, char **argv)
{
	static const struct option longopts[] = {
		{"axes", required_argument, NULL, 'a'},
		{"points", required_argument, NULL, 'p'},
		{"rate", required_argument, NULL, 'r'},
		{"trial", required_argument, NULL, 't'},
		{"units", required_argument, NULL, 'u'},
		BP_CLI_COMMON_LONGOPTS,
		{NULL, 0, NULL, 0}};
	int ch;
	memset(c, 0, sizeof *c);
	bp_axes_identity(&c->axes);
	c->units = "mm";
	while ((ch = getopt_long(argc, argv, "a:o:p:qr:t:u:hV", longopts,
	                         NULL)) != -1) {
		switch (ch) {
		case 'a':
			bp_opt_axes_or_die("--axes", optarg, &c->axes);
			break;
		case 'p':
			c->points = optarg;
			break;
		case 'r':
			c->rate = bp_opt_double_or_die("--rate", optarg, 1e-6, 1e9);
			break;
		case 't':
			c->trial = bp_opt_long_or_die("--trial", optarg, 0, 1000000000L);
			break;
		case 'u':
			if (bp_trc_unit_mm(optarg) == 0)
				bp_fatal_usage("invalid --units '%s' (mm, cm or m)",
				               optarg);
			c->units = optarg;
			break;
		default:
			bp_cli_common_option_or_exit(ch, optarg, &c->output, usage);
		}
	}
	bp_cli_operand_or_die(argc, argv, optind, &c->input);
	/* The output's name is the PathFileType line's last field (unless
	 * the stream has '# trc.file:'): refused at once if it cannot be. */
	if (c->output && strpbrk(c->output, "\t\n\r"))
		bp_fatal_usage("--output: the file name holds a TAB or a line "
		               "break, which the TRC header (its PathFileType "
		               "line) cannot carry");
}

/* A whole-number metadata value (a frame number or count), def when
 * absent; anything else is an error, not a conversion out of range. */
static long meta_int(const struct bp_reader *r, const char *key, long def)
{
	const char *v = bp_meta_get(bp_reader_meta(r), key);
	double x;
	if (!v)
		return def;
	if (bp_num_parse(v, strlen(v), &x) != BP_OK || !(fabs(x) <= 1e15) ||
	    x != floor(x))
		bp_fatal_at(bp_reader_name(r), bp_reader_meta_line(r, key),
		            "'# %s: %s' is not a whole number", key, v);
	return (long)x;
}

/* The points to write: those of --points (names or globs), in the order
 * of the stream's header. */
static void select_points(const struct cmdline *c, struct bp_reader *r,
                          const struct bp_select *sel, struct bp_strv *pts)
{
	struct bp_strv all = BP_STRV_INIT;
	size_t i;
	bp_reader_points_or_die(r, &all);
	for (i = 0; i < all.n; i++)
		if (!c->points || bp_select_match(sel, all.v[i]))
			bp_nomem_or_die(bp_strv_push(pts, all.v[i]));
	bp_strv_free(&all);
	for (i = 0; i < sel->pat.n; i++)
		if (!bp_is_glob(sel->pat.v[i]) &&
		    bp_strv_find(pts, sel->pat.v[i]) < 0)
			bp_fatal_at(bp_reader_name(r), bp_reader_line(r),
			            "point '%s' (from --points) is not in the "
			            "stream", sel->pat.v[i]);
}

/* First pass: the number of rows and the first two times, and every check
 * of the data, so that nothing is written before it fails. */
static long first_pass(struct bp_reader *r, long fcol, long tcol, double *t0,
                       double *t1)
{
	long nrows = 0;
	*t0 = *t1 = NAN;
	while (bp_reader_row_or_die(r)) {
		const double *v = bp_reader_values(r);
		if (fcol >= 0) {
			double f = v[fcol];
			if (!isnan(f) && (!(fabs(f) <= 1e15) || f != floor(f)))
				bp_fatal_at(bp_reader_name(r), bp_reader_line(r),
				            "column 'frame': %g is not a frame "
				            "number", f);
		}
		if (tcol >= 0 && nrows < 2)
			*(nrows == 0 ? t0 : t1) = v[tcol];
		nrows++;
	}
	return nrows;
}

/* The TRC header from the options, the stream's metadata (what trctobp
 * kept of the file it read) and the first pass. */
static long make_header(const struct cmdline *c, const struct bp_reader *r,
                        long nrows, double t0, double t1,
                        const struct bp_strv *pts, struct bp_trc_header *h)
{
	long first;
	memset(h, 0, sizeof *h);
	h->data_rate = c->rate > 0 ? c->rate
	                            : bp_reader_meta_number(r, "rate", NAN);
	if (!(h->data_rate > 0) && t1 > t0)
		h->data_rate = 1.0 / (t1 - t0);
	if (!(h->data_rate > 0) || !isfinite(h->data_rate))
		bp_fatal_at(bp_reader_name(r), bp_reader_table_line(r), "no "
		            "'# rate:' and no time step to take DataRate from: "
		            "give --rate");
	h->camera_rate = bp_reader_meta_number(r, "trc.camera-rate",
	                                       h->data_rate);
	h->orig_data_rate = bp_reader_meta_number(r, "trc.orig-data-rate",
	                                          h->data_rate);
	first = meta_int(r, "trc.first-frame", 1);
	h->orig_start = meta_int(r, "trc.orig-data-start-frame", first);
	h->nframes = nrows;
	h->orig_nframes = meta_int(r, "trc.orig-num-frames", nrows);
	snprintf(h->units, sizeof h->units, "%s", c->units);
	h->unit_mm = bp_trc_unit_mm(c->units);
	h->nmarkers = pts->n;
	h->names = pts->v;
	{
		const char *f = bp_meta_get(bp_reader_meta(r), "trc.file");
		h->file = (char *)(f ? f : c->output ? c->output : "bonepose");
		if (f && strchr(f, '\t'))
			bp_fatal_at(bp_reader_name(r),
			            bp_reader_meta_line(r, "trc.file"),
			            "'# trc.file:' holds a TAB, which the TRC header "
			            "(its PathFileType line) cannot carry");
	}
	return first;
}

/* Second pass: every row, in the file's axes. */
static void write_rows(const struct cmdline *c, struct bp_reader *r,
                       const struct bp_trc_header *h, long (*idx)[3],
                       long fcol, long tcol, long first, FILE *out)
{
	double *xyz = malloc((3 * h->nmarkers + 1) * sizeof *xyz);
	long k = 0;
	size_t i, j;
	if (!xyz)
		bp_fatal_nomem();
	bp_reader_rewind_or_die(r);
	while (bp_reader_row_or_die(r)) {
		double *v = bp_reader_values(r);
		long fr = fcol >= 0 && !isnan(v[fcol]) ? (long)v[fcol] : k;
		for (i = 0; i < h->nmarkers; i++) {
			double q[3];
			for (j = 0; j < 3; j++)
				q[j] = v[idx[i][j]];
			bp_axes_from_bp(&c->axes, q, xyz + 3 * i);
			for (j = 0; j < 3; j++)
				if (xyz[3 * i + j] == 0)
					xyz[3 * i + j] = 0.0;
		}
		bp_trc_write_row(out, h, fr + first,
		                 tcol >= 0 ? v[tcol] : (double)k / h->data_rate,
		                 xyz);
		k++;
	}
	free(xyz);
}

int main(int argc, char **argv)
{
	struct cmdline c;
	struct bp_reader *r;
	struct bp_trc_header h;
	struct bp_select sel;
	struct bp_strv pts = BP_STRV_INIT;
	FILE *out;
	size_t i;
	long (*idx)[3], nrows, first, tcol, fcol;
	double t0, t1;
	int st;

	bp_cli_init(argv[0]);
	parse_args(&c, argc, argv);
	bp_strv_init(&sel.pat);
	if (c.points && bp_select_parse(&sel, c.points) != BP_OK)
		bp_fatal_usage("invalid --points list '%s'", c.points);
	r = bp_reader_open_or_die(c.input, BP_READ_REWINDABLE);
	bp_reader_goto_table_or_die(r, (size_t)c.trial, "--trial");
	bp_reader_expect_kind_or_die(r, "markers");
	tcol = bp_reader_find(r, "time");
	fcol = bp_reader_find(r, "frame");
	select_points(&c, r, &sel, &pts);
	idx = malloc((pts.n + 1) * sizeof *idx);
	if (!idx)
		bp_fatal_nomem();
	for (i = 0; i < pts.n; i++)
		bp_reader_find_point(r, pts.v[i], idx[i]);
	nrows = first_pass(r, fcol, tcol, &t0, &t1);
	first = make_header(&c, r, nrows, t0, t1, &pts, &h);

	out = bp_output_open_or_die(c.output);
	if (bp_trc_write_header(out, &h) == BP_EINVAL)
		bp_fatal("internal error: a TRC header field holds a TAB or a "
		         "line break");
	write_rows(&c, r, &h, idx, fcol, tcol, first, out);
	bp_output_close_or_die(out);
	bp_strv_free(&pts);
	free(idx);
	bp_select_free(&sel);

	st = bp_reader_next_table(r);
	if (st == BP_OK && c.trial == 0 && !bp_quiet())
		bp_warn_at(bp_reader_name(r), bp_reader_line(r),
		           "the stream has more tables: only table 0 was written "
		           "(choose another with --trial)");
	else if (st != BP_OK && st != BP_EOF)
		bp_reader_die(r);
	bp_reader_close(r);
	return BP_EXIT_OK;
}
