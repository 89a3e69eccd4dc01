/*
 * addnoise - add instrumental (stereophotogrammetric) noise to a marker
 * stream: independent zero-mean Gaussian noise on every coordinate of the
 * selected points.  See addnoise(1).
 */
#include "bpprog.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void usage(void)
{
	printf(
"Usage: addnoise [OPTION]... [FILE]\n"
"Add zero-mean Gaussian noise to the points of a bonepose marker stream.\n"
"Reads FILE (or standard input) and writes standard output.\n"
"\n"
"  -s, --sd=MM           standard deviation of the noise per coordinate [1]\n"
"  -p, --points=LIST     points to corrupt: comma-separated names or globs\n"
"                        [every point not named in '# landmarks:']\n"
"  -S, --seed=N          seed of the random numbers [chosen and reported]\n"
"  -n, --trials=N        write N independent realisations of a single-table\n"
"                        input, as a sequence of N tables [1]\n"
"      --first-trial=K   number the trials from K (to split a Monte Carlo\n"
"                        run over machines) [0]\n"
BP_HELP_OUTPUT("")
BP_HELP_QUIET("", "warnings or notes")
BP_HELP_END("")
"\n"
"Trial k draws from GSL's mt19937 seeded from (seed, k), so it is the same\n"
"whether computed alone or among others.  See addnoise(1), bonepose(7).\n");
	exit(BP_EXIT_OK);
}

struct cmdline {
	double sd;
	const char *points;
	int have_seed;
	uint64_t seed;
	long trials;
	long first_trial;
	const char *output;
	const char *input;
};

static void parse_args(struct cmdline *c, int argc, char **argv)
{
	static const struct option longopts[] = {
		{"sd", required_argument, NULL, 's'},
		{"points", required_argument, NULL, 'p'},
		{"seed", required_argument, NULL, 'S'},
		{"trials", required_argument, NULL, 'n'},
		{"first-trial", required_argument, NULL, 'F'},
		BP_CLI_COMMON_LONGOPTS,
		{NULL, 0, NULL, 0}};
	int ch;
	c->sd = 1.0;
	c->points = NULL;
	c->have_seed = 0;
	c->seed = 0;
	c->trials = 0;
	c->first_trial = 0;
	c->output = NULL;
	c->input = NULL;
	while ((ch = getopt_long(argc, argv, "s:p:S:n:o:qhV", longopts, NULL)) !=
	       -1) {
		switch (ch) {
		case 'F':
			c->first_trial = bp_opt_long_or_die("--first-trial", optarg, 0,
			                             1000000000L);
			break;
		case 'n':
			c->trials = bp_opt_long_or_die("--trials", optarg, 1, 10000000L);
			break;
		case 'p':
			c->points = optarg;
			break;
		case 'S':
			c->seed = bp_opt_seed_or_die("--seed", optarg);
			c->have_seed = 1;
			break;
		case 's':
			c->sd = bp_opt_double_or_die("--sd", optarg, 0, 1e6);
			break;
		default:
			bp_cli_common_option_or_exit(ch, optarg, &c->output, usage);
		}
	}
	bp_cli_operand_or_die(argc, argv, optind, &c->input);
}

/* The columns to corrupt in the current table; returns their count. */
static size_t select_columns(const struct cmdline *c, struct bp_reader *r,
                             size_t *cols)
{
	struct bp_strv names = BP_STRV_INIT;
	size_t i, n = 0;
	bp_select_points_or_die(r, c->points, "--points", &names);
	for (i = 0; i < names.n; i++) {
		long idx[3];
		bp_reader_find_point(r, names.v[i], idx);
		cols[n++] = (size_t)idx[0];
		cols[n++] = (size_t)idx[1];
		cols[n++] = (size_t)idx[2];
	}
	if (n == 0)
		bp_warn_at(bp_reader_name(r), bp_reader_line(r),
		           "no point selected: the table passes unchanged");
	bp_strv_free(&names);
	return n;
}

/* Write one noisy copy of the current table (rows from the reader). */
static void noisy_table(const struct cmdline *c, struct bp_reader *r,
                        struct bp_writer *w, struct bp_rng *rng,
                        const char *prov, long trial, const size_t *cols,
                        size_t ncorr)
{
	struct bp_meta meta;
	size_t i, nc = bp_reader_ncols(r);
	const char **names = malloc(nc * sizeof *names);
	if (!names)
		bp_fatal("out of memory");
	for (i = 0; i < nc; i++)
		names[i] = bp_reader_colname(r, i);
	bp_meta_init(&meta);
	bp_meta_copy(&meta, bp_reader_meta(r));
	bp_meta_setf(&meta, "trial", "%ld", trial);
	bp_meta_setf(&meta, "addnoise.seed", "%llu",
	             (unsigned long long)c->seed);
	bp_meta_setf(&meta, "addnoise.sd", "%g", c->sd);
	bp_meta_add(&meta, "provenance", prov);
	bp_writer_begin(w, bp_reader_kind(r), &meta, nc, names);
	bp_rng_reseed(rng, bp_seed_derive(c->seed, "addnoise", (uint64_t)trial));
	while (bp_reader_row_or_die(r)) {
		double *v = bp_reader_values(r);
		for (i = 0; i < ncorr; i++)
			v[cols[i]] += bp_rng_gauss(rng, c->sd);
		bp_writer_row_from(w, v, nc, r);
	}
	bp_writer_end(w);
	bp_meta_free(&meta);
	free(names);
}

int main(int argc, char **argv)
{
	struct cmdline c;
	struct bp_reader *r;
	struct bp_writer *w;
	struct bp_rng *rng;
	char *prov;
	size_t *cols;

	bp_cli_init(argv[0]);
	parse_args(&c, argc, argv);
	prov = bp_cli_provenance_or_die(argc, argv);
	if (!c.have_seed) {
		c.seed = bp_cli_seed_auto();
	}
	r = bp_reader_open_or_die(c.input, c.trials ? BP_READ_REWINDABLE : 0);
	w = bp_writer_open_or_die(c.output);
	rng = bp_rng_new(1);
	if (!rng)
		bp_fatal("out of memory");

	bp_reader_next_table_or_die(r);
	do {
		size_t ncorr;
		bp_reader_expect_kind_or_die(r, "markers");
		if (c.trials)   /* before any trial is written */
			bp_reader_single_table_or_die(r, "--trials");
		cols = malloc(bp_reader_ncols(r) * sizeof *cols);
		if (!cols)
			bp_fatal("out of memory");
		ncorr = select_columns(&c, r, cols);
		if (c.trials) {
			long k;
			for (k = 0; k < c.trials; k++) {
				if (k)
					bp_reader_rewind_or_die(r);
				noisy_table(&c, r, w, rng, prov, c.first_trial + k,
				            cols, ncorr);
			}
		} else {
			noisy_table(&c, r, w, rng, prov,
			            bp_reader_trial_or_die(r, c.first_trial), cols, ncorr);
		}
		free(cols);
	} while (bp_reader_another_table_or_die(r, c.trials));

	bp_rng_free(rng);
	bp_reader_close(r);
	free(prov);
	bp_writer_close_or_die(w);
	return BP_EXIT_OK;
}
