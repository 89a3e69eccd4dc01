/*
 * lowpass - zero-lag Butterworth low-pass filtering of the columns of a
 * stream, run forwards and backwards within each gap-free run of frames,
 * and Winter's residual analysis to suggest a cutoff.  See lowpass(1).
 *
 * The filter runs backwards from the end of a run, so each table is read
 * twice (a pipe is spooled to a temporary file): the filtered columns and
 * the time go into memory on the first pass (filter.h, table.h), the time
 * is checked against the rate, and the rows are written on the second,
 * the other columns copied as they were.
 */
#include "bpprog.h"
#include "filter.h"
#include "bonepose/table.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void usage(void)
{
	printf(
"Usage: lowpass [OPTION]... --cutoff=HZ [FILE]\n"
"       lowpass [OPTION]... --residual [FILE]\n"
"Filter the columns of a bonepose stream (FILE or standard input) with a\n"
"zero-lag Butterworth low-pass filter, forwards and backwards within each\n"
"run of frames without gaps, and write the stream to standard output.\n"
"With --residual, write instead a table of the cutoffs that Winter's\n"
"residual analysis suggests, per column and pooled.\n"
"\n"
"  -f, --cutoff=HZ       the cutoff: the double pass is -3 dB there (1e-6 to\n"
"                        0.4999 of the rate)\n"
"  -n, --order=N         order of each pass, 1 to 10 (the double pass rolls\n"
"                        off as 2N) [2]\n"
"  -c, --columns=LIST    columns: comma-separated names or globs\n"
"                        [markers: every point coordinate; other kinds:\n"
"                        every column but frame and time]\n"
"  -r, --rate=HZ         the sampling rate [the '# rate:' metadata, else the\n"
"                        time column's step]; a time column must step by\n"
"                        1/rate\n"
"  -u, --uncorrected     design each pass at the cutoff itself, so that the\n"
"                        double pass is -6 dB there (no Winter correction)\n"
"  -p, --pad=N           samples of odd reflection at each end of a run\n"
"                        [long enough for the transient to fall to 1e-6]\n"
"  -R, --residual        Winter's residual analysis: suggested cutoffs\n"
BP_HELP_OUTPUT("")
BP_HELP_QUIET("", "warnings")
BP_HELP_END("")
"\n"
"See lowpass(1), bonepose(7).\n");
	exit(BP_EXIT_OK);
}

struct cmdline {
	double cutoff, rate;
	long order, pad;
	int uncorrected, residual;
	const char *columns, *output, *input;
};

static void parse_args(struct cmdline *c, int argc, char **argv)
{
	static const struct option longopts[] = {
		{"columns", required_argument, NULL, 'c'},
		{"cutoff", required_argument, NULL, 'f'},
		{"order", required_argument, NULL, 'n'},
		{"pad", required_argument, NULL, 'p'},
		{"rate", required_argument, NULL, 'r'},
		{"residual", no_argument, NULL, 'R'},
		{"uncorrected", no_argument, NULL, 'u'},
		BP_CLI_COMMON_LONGOPTS,
		{NULL, 0, NULL, 0}};
	int ch;
	memset(c, 0, sizeof *c);
	c->cutoff = NAN;
	c->rate = NAN;
	c->order = 2;
	c->pad = -1;
	while ((ch = getopt_long(argc, argv, "c:f:hn:o:p:qRr:uV", longopts,
	                         NULL)) != -1) {
		switch (ch) {
		case 'c':
			c->columns = optarg;
			break;
		case 'f':
			c->cutoff = bp_opt_double_or_die("--cutoff", optarg, 1e-9, 1e9);
			break;
		case 'n':
			c->order = bp_opt_long_or_die("--order", optarg, 1,
			                              BP_FILTER_MAXORDER);
			break;
		case 'p':
			c->pad = bp_opt_long_or_die("--pad", optarg, 0, 100000000L);
			break;
		case 'R':
			c->residual = 1;
			break;
		case 'r':
			c->rate = bp_opt_double_or_die("--rate", optarg, 1e-9, 1e9);
			break;
		case 'u':
			c->uncorrected = 1;
			break;
		default:
			bp_cli_common_option_or_exit(ch, optarg, &c->output, usage);
		}
	}
	bp_cli_operand_or_die(argc, argv, optind, &c->input);
	if (!c->residual && isnan(c->cutoff))
		bp_fatal_usage("--cutoff=HZ is required (or --residual, to "
		               "suggest one)");
	if (c->residual && !isnan(c->cutoff))
		bp_fatal_usage("--residual suggests a cutoff: give --cutoff or "
		               "--residual, not both");
}

/* The columns to filter: --columns, else every point coordinate of a
 * markers stream or every column but frame and time; returns how many.
 * cols has room for every column. */
static size_t columns(const struct cmdline *c, const struct bp_reader *r,
                      size_t *cols)
{
	size_t n = 0, i, nc = bp_reader_ncols(r);
	if (c->columns)
		return bp_select_columns_or_die(r, c->columns, "--columns", cols);
	if (strcmp(bp_reader_kind(r), "markers") == 0) {
		struct bp_strv pts = BP_STRV_INIT;
		bp_reader_points_or_die(r, &pts);
		for (i = 0; i < pts.n; i++) {
			long idx[3];
			bp_reader_find_point(r, pts.v[i], idx);
			cols[n++] = (size_t)idx[0];
			cols[n++] = (size_t)idx[1];
			cols[n++] = (size_t)idx[2];
		}
		bp_strv_free(&pts);
		return n;
	}
	for (i = 0; i < nc; i++)
		if (strcmp(bp_reader_colname(r, i), "frame") != 0 &&
		    strcmp(bp_reader_colname(r, i), "time") != 0)
			cols[n++] = i;
	return n;
}

/* The first pass: the columns into t (time last, if the table has one),
 * the other columns skipped; the rate. */
static double read_columns(const struct cmdline *c, struct bp_reader *r,
                           const size_t *cols, size_t n, struct bp_table *t)
{
	size_t nc = bp_reader_ncols(r), i, *rc = malloc((n + 2) * sizeof *rc);
	long tc = bp_reader_find(r, "time");
	struct bp_error err;
	double rate = c->rate;
	int st;
	if (!rc)
		bp_fatal_nomem();
	for (i = 0; i < nc; i++)
		bp_reader_skip(r, i, 1);
	for (i = 0; i < n; i++) {
		rc[i] = cols[i];
		bp_reader_skip(r, cols[i], 0);
	}
	if (tc >= 0) {
		rc[n] = (size_t)tc;
		bp_reader_skip(r, (size_t)tc, 0);
	}
	st = bp_table_read(t, r, rc, n + (tc >= 0));
	bp_nomem_or_die(st);
	if (st != BP_OK)
		bp_reader_die(r);
	for (i = 0; i < nc; i++)
		bp_reader_skip(r, i, 0);
	if (isnan(rate) &&
	    bp_table_rate(bp_reader_meta(r), tc >= 0 ? t->v + n : NULL,
	                  t->nrows, t->ncols, &rate, &err) != BP_OK)
		bp_fatal_at(bp_reader_name(r), bp_reader_header_line(r),
		            "%s: give --rate", err.msg);
	/* The filter assumes uniform samples at the rate, whatever gave it. */
	if (tc >= 0)
		bp_time_check_or_die(r, t->v + n, t->nrows, t->ncols, rate,
		                     isnan(c->rate) ? NULL : "--rate", NULL);
	free(rc);
	return rate;
}

/* ---- filtering --------------------------------------------------------- */

static void filter_table(const struct cmdline *c, struct bp_reader *r,
                         struct bp_writer *w, const char *prov)
{
	size_t nc = bp_reader_ncols(r), i, n, k;
	size_t *cols = malloc((nc + 1) * sizeof *cols);
	const char **names = malloc((nc + 1) * sizeof *names);
	struct bp_table t;
	struct bp_butter f;
	struct bp_filter_opts fo;
	struct bp_filter_diag d, sum;
	struct bp_meta meta;
	double rate;
	const char *file = bp_reader_name(r);
	long hl = bp_reader_header_line(r);
	if (!cols || !names)
		bp_fatal_nomem();
	n = columns(c, r, cols);
	if (n == 0)
		bp_warn_at(file, hl, "no column selected: the table passes "
		           "unchanged");
	bp_table_init(&t);
	rate = read_columns(c, r, cols, n, &t);
	if (c->cutoff < BP_FILTER_FC_MIN * rate)
		bp_fatal_at(file, hl, "--cutoff %g Hz: below %g Hz, the lowest "
		            "cutoff the filter keeps accurate at %g Hz (%g of the "
		            "rate)", c->cutoff, BP_FILTER_FC_MIN * rate, rate,
		            BP_FILTER_FC_MIN);
	if (c->cutoff > BP_FILTER_FC_MAX * rate)
		bp_fatal_at(file, hl, "--cutoff %g Hz: above %g Hz, the highest "
		            "cutoff the filter keeps accurate at %g Hz (%g of the "
		            "rate, below half of it)", c->cutoff,
		            BP_FILTER_FC_MAX * rate, rate, BP_FILTER_FC_MAX);
	if (bp_filter_design(&f, (int)c->order, c->cutoff, rate,
	                     c->uncorrected ? BP_FILTER_UNCORRECTED : 0) != BP_OK)
		bp_fatal_at(file, hl, "--cutoff %g Hz at %g Hz: no filter",
		            c->cutoff, rate);
	bp_filter_opts_default(&fo);
	if (c->pad >= 0)
		fo.pad = (size_t)c->pad;
	memset(&sum, 0, sizeof sum);
	for (k = 0; k < n; k++) {
		bp_nomem_or_die(bp_filter_zerolag(&f, t.v + k, t.nrows, t.ncols,
		                                  &fo, &d));
		sum.runs += d.runs;
		sum.runs_filtered += d.runs_filtered;
		sum.runs_shortpad += d.runs_shortpad;
		sum.samples_unfiltered += d.samples_unfiltered;
		sum.samples_filtered += d.samples_filtered;
		sum.pad = d.pad;
	}
	if (sum.runs_shortpad)
		bp_warn_at(file, hl, "%zu of %zu runs are shorter than the padding "
		           "(%zu samples): their ends may keep some of the filter's "
		           "transient", sum.runs_shortpad, sum.runs, sum.pad);
	if (n && !sum.samples_filtered && !sum.samples_unfiltered)
		bp_warn_at(file, hl, "no finite sample in the %zu selected "
		           "columns: nothing filtered", n);
	if (sum.samples_unfiltered)
		bp_warn_at(file, hl, "%zu samples in runs of fewer than %zu left "
		           "unfiltered", sum.samples_unfiltered, fo.minrun);
	bp_meta_init(&meta);
	bp_meta_copy(&meta, bp_reader_meta(r));
	bp_meta_setf(&meta, "lowpass.cutoff", "%g Hz (%s of the double pass)",
	             c->cutoff, c->uncorrected ? "-6 dB" : "-3 dB");
	bp_meta_setf(&meta, "lowpass.filter", "Butterworth, order %ld each way, "
	             "zero lag (forwards and backwards); each pass -3 dB at "
	             "%.6g Hz (%s)", c->order, f.fc_pass,
	             c->uncorrected ? "uncorrected" : "Winter's correction");
	bp_meta_setf(&meta, "lowpass.rate", "%.9g Hz", rate);
	bp_meta_setf(&meta, "lowpass.pad", "%zu samples", sum.pad);
	bp_meta_setf(&meta, "lowpass.runs", "%zu filtered (%zu with shorter "
	             "padding), %zu samples in runs under %zu left as they were",
	             sum.runs_filtered, sum.runs_shortpad, sum.samples_unfiltered,
	             fo.minrun);
	if (c->columns)
		bp_meta_setf(&meta, "lowpass.columns", "%zu (%s)", n, c->columns);
	else
		bp_meta_setf(&meta, "lowpass.columns", "%zu (%s)", n,
		             strcmp(bp_reader_kind(r), "markers") == 0
		                     ? "every point coordinate"
		                     : "every column but frame and time");
	bp_meta_add(&meta, "provenance", prov);
	for (i = 0; i < nc; i++)
		names[i] = bp_reader_colname(r, i);
	if (bp_reader_rewind_table(r) != BP_OK)
		bp_reader_die(r);
	bp_writer_begin(w, bp_reader_kind(r), &meta, nc, names);
	for (i = 0; bp_reader_row_or_die(r); i++) {
		double *v = bp_reader_values(r);
		for (k = 0; k < n; k++)
			v[cols[k]] = t.v[i * t.ncols + k];
		bp_writer_row_from(w, v, nc, r);
	}
	bp_writer_end(w);
	bp_meta_free(&meta);
	bp_table_free(&t);
	free(cols);
	free(names);
}

/* ---- residual analysis ------------------------------------------------- */

static void residual_row(struct bp_writer *w, double trial, const char *name,
                         const struct bp_residual_result *res)
{
	bp_writer_num(w, trial);
	bp_writer_text(w, name);
	bp_writer_num(w, res->fc);
	bp_writer_num(w, res->intercept);
	bp_writer_num(w, res->slope);
	bp_writer_num(w, res->rfit);
	bp_writer_num(w, (double)res->nsamples);
	bp_writer_endrow(w);
}

static void residual_table(const struct cmdline *c, struct bp_reader *r,
                           struct bp_writer *w, const char *prov, int first)
{
	static const char *const names[] = {"trial", "label", "fc", "noise",
	                                    "slope", "rfit", "samples"};
	size_t nc = bp_reader_ncols(r), n, k, i;
	size_t *cols = malloc((nc + 1) * sizeof *cols);
	struct bp_residual_opts ro;
	struct bp_residual_result res;
	struct bp_table t;
	double rate, trial = (double)bp_reader_trial_or_die(r, 0), *pool;
	const char *file = bp_reader_name(r);
	long hl = bp_reader_header_line(r);
	size_t nfail = 0;
	if (!cols)
		bp_fatal_nomem();
	n = columns(c, r, cols);
	bp_table_init(&t);
	rate = read_columns(c, r, cols, n, &t);
	bp_residual_opts_default(&ro);
	ro.order = (int)c->order;
	ro.flags = c->uncorrected ? BP_FILTER_UNCORRECTED : 0;
	if (first) {
		struct bp_meta meta;
		bp_meta_init(&meta);
		bp_meta_setf(&meta, "lowpass.residual", "Winter's residual "
		             "analysis: R(fc), the RMS of data minus filtered data, "
		             "on %d cutoffs from %g to %g Hz; a line fitted over %g "
		             "to %g Hz meets 0 Hz at the noise's RMS; fc is where R "
		             "comes down to it", 100, rate / 200, 0.45 * rate,
		             0.25 * rate, 0.45 * rate);
		bp_meta_setf(&meta, "lowpass.order", "%ld each way%s", c->order,
		             c->uncorrected ? " (uncorrected)" : "");
		bp_meta_add(&meta, "provenance", prov);
		bp_writer_begin(w, "stats", &meta, 7, names);
		bp_meta_free(&meta);
	}
	for (k = 0; k < n; k++) {
		int st = bp_filter_residual(t.v + k, t.nrows, t.ncols, rate, &ro,
		                            &res, NULL, NULL);
		bp_nomem_or_die(st);
		if (st == BP_EINVAL)
			bp_fatal_at(file, hl, "column '%s': %zu rows: too few for the "
			            "residual analysis (at least 200 finite samples)",
			            bp_reader_colname(r, cols[k]), t.nrows);
		nfail += st != BP_OK;
		residual_row(w, trial, bp_reader_colname(r, cols[k]), &res);
	}
	if (nfail)
		bp_warn_at(file, hl, "%zu of %zu columns have no suggested cutoff "
		           "(NaN): no noise above the signal, or no signal below "
		           "the grid", nfail, n);
	/* Pooled: every column end to end, each its own run (a NaN between
	 * them), so that R(fc) is the RMS over all of them. */
	if (n > 1) {
		pool = malloc((n * (t.nrows + 1) + 1) * sizeof *pool);
		if (!pool)
			bp_fatal_nomem();
		for (k = 0; k < n; k++) {
			for (i = 0; i < t.nrows; i++)
				pool[k * (t.nrows + 1) + i] = t.v[i * t.ncols + k];
			pool[k * (t.nrows + 1) + t.nrows] = NAN;
		}
		bp_nomem_or_die(bp_filter_residual(pool, n * (t.nrows + 1), 1, rate,
		                                   &ro, &res, NULL, NULL));
		residual_row(w, trial, "pooled", &res);
		free(pool);
	}
	bp_table_free(&t);
	free(cols);
}

int main(int argc, char **argv)
{
	struct cmdline c;
	struct bp_filter f;

	bp_cli_init(argv[0]);
	parse_args(&c, argc, argv);
	bp_filter_open_or_die(&f, argc, argv, c.input,
	                      c.residual ? 0 : BP_READ_REWINDABLE, c.output);
	while (bp_filter_table_or_die(&f)) {
		if (c.residual)
			residual_table(&c, f.r, f.w, f.prov, f.first);
		else
			filter_table(&c, f.r, f.w, f.prov);
	}
	if (c.residual)
		bp_writer_end(f.w);
	bp_filter_close_or_die(&f);
	return BP_EXIT_OK;
}
