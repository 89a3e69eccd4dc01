/*
 * bptomot - bonepose kinematics streams as an OpenSim storage file
 * (.mot/.sto, version 1), the columns named and signed as a model's
 * coordinates when asked (presets for OpenSim's gait models).  See
 * bptomot(1).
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
"Usage: bptomot [OPTION]... [FILE]...\n"
"Write bonepose kinematics streams (the FILEs or standard input) as one\n"
"OpenSim storage file (.mot/.sto: header, endheader, a time column) on\n"
"standard output.\n"
"\n"
"  -M, --model=NAME      name and sign the knee flexion as the coordinate\n"
"                        of an OpenSim model: gait2392 or gait2354\n"
"                        (knee_angle_r, knee_angle_l = -flexion),\n"
"                        rajagopal2015 (knee_angle_r, knee_angle_l and\n"
"                        their coupled _beta coordinates = flexion)\n"
"  -c, --map=LIST        write only these columns, renamed: COLUMN=NAME or\n"
"                        COLUMN=-NAME (negated), comma-separated\n"
"  -s, --side=SIDE       right or left: the knee of a --model [each\n"
"                        stream's '# side:', or right]\n"
"  -P, --prefix=STR      prefix of the column names without --model or\n"
"                        --map (knee_ gives knee_flexion ...) [none]\n"
"  -m, --mm              keep translations in mm [converted to metres,\n"
"                        OpenSim's unit]\n"
"  -n, --name=TEXT       the first line (the storage's name) [the output\n"
"                        file name, or 'bonepose kinematics']\n"
"  -t, --trial=K         the table (from 0) of a multi-table stream [0]\n"
BP_HELP_OUTPUT("")
BP_HELP_QUIET("", "warnings")
BP_HELP_END("")
"\n"
"Several FILEs (the right and the left knee) are written side by side;\n"
"their times must agree.  Angles stay in degrees (inDegrees=yes).  See\n"
"bptomot(1), bonepose(7).\n");
	exit(BP_EXIT_OK);
}

/* ---- models ------------------------------------------------------------ */

/*
 * The knee coordinates of OpenSim's distributed models, as their .osim
 * files define them (opensim-models, Models/):
 *   - gait2392 and gait2354 (Gait2392_Simbody, Gait2354_Simbody): joint
 *     knee_r (knee_l), coordinate knee_angle_r (knee_angle_l), a rotation
 *     about the femur's +Z axis (to the right on both legs), which turns
 *     the tibia forward: positive in extension; range -120 to 10 deg.  So
 *     knee_angle = -flexion.
 *   - Rajagopal et al. (2016) (Rajagopal2015.osim, renamed
 *     Rajagopal2016.osim in 2023): joint walker_knee_r, coordinate
 *     knee_angle_r about an axis 4 deg off the femur's -Z (left), about
 *     +Z on the left leg's mirrored frame: positive in flexion on both
 *     legs; range 0 to 120 deg, clamped.  The patellofemoral coordinate
 *     knee_angle_r_beta is tied to it by a CoordinateCouplerConstraint
 *     (beta = knee_angle), written too so that the file is complete.
 */
struct coord {
	const char *name;   /* %c: r or l */
	double sign;        /* coordinate = sign x flexion */
	double lo, hi;      /* the model's range, deg */
};

struct model {
	const char *name;
	const char *what;
	struct coord c[2];
	size_t n;
	int clamped;
};

static const struct model models[] = {
	{"gait2392", "gait2392 (knee_angle positive in extension)",
	 {{"knee_angle_%c", -1, -120, 10}}, 1, 0},
	{"gait2354", "gait2354 (knee_angle positive in extension)",
	 {{"knee_angle_%c", -1, -120, 10}}, 1, 0},
	{"rajagopal2015", "rajagopal2015 (knee_angle positive in flexion)",
	 {{"knee_angle_%c", 1, 0, 120}, {"knee_angle_%c_beta", 1, 0, 120}}, 2,
	 1},
};

static const struct model *find_model(const char *name)
{
	size_t i;
	for (i = 0; i < sizeof models / sizeof models[0]; i++)
		if (strcmp(models[i].name, name) == 0)
			return &models[i];
	if (strcmp(name, "rajagopal2016") == 0 || strcmp(name, "rajagopal") == 0)
		return &models[2];
	bp_fatal_usage("--model: unknown '%s' (gait2392, gait2354 or "
	               "rajagopal2015)", name);
}

/* ---- options ------------------------------------------------------------ */

struct mapitem {
	char *src, *dst;
	double sign;
};

struct cmdline {
	const char *prefix;
	int mm;
	const char *name;
	long trial;
	const struct model *model;
	struct mapitem *map;
	size_t nmap;
	int side;                   /* 0: from the stream */
	const char *output;
	char **inputs;
	size_t ninputs;
};

static void parse_map(struct cmdline *c, const char *arg)
{
	struct bp_strv w = BP_STRV_INIT;
	size_t i;
	if (bp_strv_split_list(&w, arg) != BP_OK)
		bp_fatal_usage("--map: invalid list '%s'", arg);
	c->map = realloc(c->map, (c->nmap + w.n) * sizeof *c->map);
	if (!c->map)
		bp_fatal_nomem();
	for (i = 0; i < w.n; i++) {
		char *eq = strchr(w.v[i], '=');
		struct mapitem *m = &c->map[c->nmap];
		const char *dst;
		if (!eq || eq == w.v[i] || !eq[1] || (eq[1] == '-' && !eq[2]) ||
		    strpbrk(eq + 1, "= \t"))
			bp_fatal_usage("--map: '%s' is not COLUMN=NAME or "
			               "COLUMN=-NAME", w.v[i]);
		*eq = '\0';
		dst = eq + 1;
		m->sign = 1;
		if (*dst == '-') {
			m->sign = -1;
			dst++;
		}
		m->src = strdup(w.v[i]);
		m->dst = strdup(dst);
		if (!m->src || !m->dst)
			bp_fatal_nomem();
		c->nmap++;
	}
	bp_strv_free(&w);
}

static void parse_args(struct cmdline *c, int argc, char **argv)
{
	static const struct option longopts[] = {
		{"map", required_argument, NULL, 'c'},
		{"mm", no_argument, NULL, 'm'},
		{"model", required_argument, NULL, 'M'},
		{"name", required_argument, NULL, 'n'},
		{"prefix", required_argument, NULL, 'P'},
		{"side", required_argument, NULL, 's'},
		{"trial", required_argument, NULL, 't'},
		BP_CLI_COMMON_LONGOPTS,
		{NULL, 0, NULL, 0}};
	static const char *const sides[] = {"right", "left", NULL};
	int ch;
	memset(c, 0, sizeof *c);
	c->prefix = "";
	while ((ch = getopt_long(argc, argv, "c:M:mn:o:P:qs:t:hV", longopts,
	                         NULL)) != -1) {
		switch (ch) {
		case 'c':
			parse_map(c, optarg);
			break;
		case 'M':
			c->model = find_model(optarg);
			break;
		case 'm':
			c->mm = 1;
			break;
		case 'n':
			if (strpbrk(optarg, "\n\r"))
				bp_fatal_usage("--name may not contain a newline");
			c->name = optarg;
			break;
		case 'P':
			if (strpbrk(optarg, "\t\n\r"))
				bp_fatal_usage("--prefix may not contain TAB or "
				               "newline");
			c->prefix = optarg;
			break;
		case 's':
			c->side = bp_opt_choice_or_die("--side", optarg, sides) == 0
			                  ? BP_RIGHT : BP_LEFT;
			break;
		case 't':
			c->trial = bp_opt_long_or_die("--trial", optarg, 0, 1000000000L);
			break;
		default:
			bp_cli_common_option_or_exit(ch, optarg, &c->output, usage);
		}
	}
	if (c->model && c->nmap)
		bp_fatal_usage("give --model or --map, not both");
	if ((c->model || c->nmap) && *c->prefix)
		bp_fatal_usage("--prefix applies without --model and --map");
	if (c->side && !c->model)
		bp_fatal_usage("--side applies to --model");
	c->inputs = argv + optind;
	c->ninputs = (size_t)(argc - optind);
	if (c->ninputs > 1 && c->side)
		bp_fatal_usage("--side with several FILEs: each stream's '# side:' "
		               "names its knee");
	/* Without --name the output's name is the storage's first line:
	 * refused at once if it cannot be. */
	if (!c->name && c->output && strpbrk(c->output, "\n\r"))
		bp_fatal_usage("--output: the file name holds a line break, "
		               "which the storage's first line (its name) cannot "
		               "carry: give --name");
}

/* ---- the columns ------------------------------------------------------- */

struct outcol {
	size_t in;          /* column of the stream */
	char *name;         /* in the storage */
	double scale;       /* sign, and mm to m for translations */
	double lo, hi;      /* the model's range (deg), or -+Inf */
	int clamped;        /* the model clamps the coordinate to it */
	double min, max;    /* the values written */
};

struct input {
	struct bp_reader *r;
	long tcol;
	struct outcol *cols;
	size_t ncols;
	long nrows;
};

static int is_translation(const char *n)
{
	return strcmp(n, "anterior") == 0 || strcmp(n, "proximal") == 0 ||
	       strcmp(n, "medial") == 0;
}

static int stream_side(const struct cmdline *c, const struct bp_reader *r)
{
	const char *s = bp_meta_get(bp_reader_meta(r), "side");
	if (c->side)
		return c->side;
	if (!s || strcmp(s, "right") == 0)
		return BP_RIGHT;
	if (strcmp(s, "left") == 0)
		return BP_LEFT;
	bp_fatal_at(bp_reader_name(r), bp_reader_line(r), "'# side:' must be "
	            "'right' or 'left', not '%s' (or give --side)", s);
}

static void add_col(struct input *in, size_t col, const char *name,
                    double scale, double lo, double hi, int clamped)
{
	struct outcol *o;
	in->cols = realloc(in->cols, (in->ncols + 1) * sizeof *in->cols);
	if (!in->cols)
		bp_fatal_nomem();
	o = &in->cols[in->ncols++];
	o->in = col;
	o->name = strdup(name);
	if (!o->name)
		bp_fatal_nomem();
	o->scale = scale;
	o->lo = lo;
	o->hi = hi;
	o->clamped = clamped;
	o->min = INFINITY;
	o->max = -INFINITY;
}

static void plan_columns(const struct cmdline *c, struct input *in)
{
	struct bp_reader *r = in->r;
	size_t i, nc = bp_reader_ncols(r);
	in->tcol = (long)bp_reader_require_or_die(r, "time");
	if (c->model) {
		int side = stream_side(c, r);
		size_t fl = bp_reader_require_or_die(r, "flexion");
		for (i = 0; i < c->model->n; i++) {
			const struct coord *k = &c->model->c[i];
			char name[64];
			snprintf(name, sizeof name, k->name,
			         side == BP_LEFT ? 'l' : 'r');
			add_col(in, fl, name, k->sign, k->lo, k->hi,
			        c->model->clamped);
		}
		return;
	}
	if (c->nmap) {
		for (i = 0; i < c->nmap; i++) {
			long col = bp_reader_find(r, c->map[i].src);
			const char *n = c->map[i].src;
			if (col < 0)
				bp_fatal_at(bp_reader_name(r), bp_reader_line(r),
				            "--map: column '%s' is not in the stream", n);
			add_col(in, (size_t)col, c->map[i].dst,
			        c->map[i].sign * (!c->mm && is_translation(n) ? 1e-3
			                                                      : 1),
			        -INFINITY, INFINITY, 0);
		}
		return;
	}
	for (i = 0; i < nc; i++) {
		const char *n = bp_reader_colname(r, i);
		char *name;
		if ((long)i == in->tcol || strcmp(n, "frame") == 0)
			continue;
		name = malloc(strlen(c->prefix) + strlen(n) + 1);
		if (!name)
			bp_fatal_nomem();
		strcpy(name, c->prefix);
		strcat(name, n);
		add_col(in, i, name, !c->mm && is_translation(n) ? 1e-3 : 1,
		        -INFINITY, INFINITY, 0);
		free(name);
	}
}

/* First pass: the rows, and the range of every column written. */
static void first_pass(struct input *in)
{
	size_t i;
	while (bp_reader_row_or_die(in->r)) {
		const double *v = bp_reader_values(in->r);
		for (i = 0; i < in->ncols; i++) {
			double x = v[in->cols[i].in] * in->cols[i].scale;
			if (isnan(x))
				continue;
			in->cols[i].min = fmin(in->cols[i].min, x);
			in->cols[i].max = fmax(in->cols[i].max, x);
		}
		in->nrows++;
	}
	for (i = 0; i < in->ncols; i++) {
		const struct outcol *o = &in->cols[i];
		if (o->min < o->lo || o->max > o->hi)
			bp_warn_at(bp_reader_name(in->r), 0, "%s spans %.1f to %.1f "
			           "deg, beyond the model's range [%g, %g] deg%s",
			           o->name, o->min, o->max, o->lo, o->hi,
			           o->clamped ? " (the model clamps it)" : "");
	}
}

static void put_num(FILE *f, double v)
{
	char b[BP_NUM_BUFSIZE];
	fwrite(b, 1, bp_num_format(b, v), f);
}

static void open_inputs(const struct cmdline *c, struct input *in, size_t n)
{
	size_t k, i, j, a;
	for (k = 0; k < n; k++) {
		const char *path = c->ninputs ? c->inputs[k] : NULL;
		in[k].r = bp_reader_open_or_die(path, BP_READ_REWINDABLE);
		bp_reader_goto_table_or_die(in[k].r, (size_t)c->trial, "--trial");
		bp_reader_expect_kind_or_die(in[k].r, "kinematics");
		plan_columns(c, &in[k]);
		first_pass(&in[k]);
		if (in[k].nrows != in[0].nrows)
			bp_fatal("%s: %ld rows, but %s has %ld: the streams must be "
			         "of the same frames", bp_reader_name(in[k].r),
			         in[k].nrows, bp_reader_name(in[0].r), in[0].nrows);
	}
	/* No name twice (two streams of the same side, say). */
	for (k = 0; k < n; k++)
		for (i = 0; i < in[k].ncols; i++)
			for (a = 0; a <= k; a++)
				for (j = 0; j < (a == k ? i : in[a].ncols); j++)
					if (strcmp(in[k].cols[i].name, in[a].cols[j].name) == 0)
						bp_fatal("%s: column '%s' again (from %s): give "
						         "streams of different sides, or --map",
						         bp_reader_name(in[k].r),
						         in[k].cols[i].name,
						         bp_reader_name(in[a].r));
}

static void write_storage(const struct cmdline *c, struct input *in, size_t n,
                          FILE *out)
{
	size_t k, i, ncols = 0;
	long row;
	for (k = 0; k < n; k++)
		ncols += in[k].ncols;
	fprintf(out, "%s\nversion=1\nnRows=%ld\nnColumns=%zu\ninDegrees=yes\n"
	        "endheader\ntime", c->name ? c->name :
	        c->output ? c->output : "bonepose kinematics", in[0].nrows,
	        ncols + 1);
	for (k = 0; k < n; k++)
		for (i = 0; i < in[k].ncols; i++)
			fprintf(out, "\t%s", in[k].cols[i].name);
	fputc('\n', out);
	for (k = 0; k < n; k++)
		bp_reader_rewind_or_die(in[k].r);
	for (row = 0; row < in[0].nrows; row++) {
		double t0 = NAN;
		for (k = 0; k < n; k++) {
			const double *v;
			if (!bp_reader_row_or_die(in[k].r))
				bp_fatal_at(bp_reader_name(in[k].r),
				            bp_reader_line(in[k].r), "the table ended "
				            "early on the second reading");
			v = bp_reader_values(in[k].r);
			if (k == 0) {
				t0 = v[in[k].tcol];
				put_num(out, t0);
			} else if (!(fabs(v[in[k].tcol] - t0) <= 1e-6)) {
				bp_fatal_at(bp_reader_name(in[k].r),
				            bp_reader_line(in[k].r), "time %g, but %s has "
				            "%g in the same row: the streams must be of "
				            "the same frames", v[in[k].tcol],
				            bp_reader_name(in[0].r), t0);
			}
			for (i = 0; i < in[k].ncols; i++) {
				fputc('\t', out);
				put_num(out, v[in[k].cols[i].in] * in[k].cols[i].scale);
			}
		}
		fputc('\n', out);
	}
}

int main(int argc, char **argv)
{
	struct cmdline c;
	struct input *in;
	FILE *out;
	size_t n, k, i;
	int st;

	bp_cli_init(argv[0]);
	parse_args(&c, argc, argv);
	n = c.ninputs ? c.ninputs : 1;
	in = calloc(n, sizeof *in);
	if (!in)
		bp_fatal_nomem();
	open_inputs(&c, in, n);

	out = bp_output_open_or_die(c.output);
	write_storage(&c, in, n, out);
	bp_output_close_or_die(out);

	for (k = 0; k < n; k++) {
		st = bp_reader_next_table(in[k].r);
		if (st == BP_OK && c.trial == 0)
			bp_warn_at(bp_reader_name(in[k].r), bp_reader_line(in[k].r),
			           "the stream has more tables: only table 0 was "
			           "written (choose another with --trial)");
		else if (st != BP_OK && st != BP_EOF)
			bp_reader_die(in[k].r);
		for (i = 0; i < in[k].ncols; i++)
			free(in[k].cols[i].name);
		free(in[k].cols);
		bp_reader_close(in[k].r);
	}
	for (i = 0; i < c.nmap; i++) {
		free(c.map[i].src);
		free(c.map[i].dst);
	}
	free(c.map);
	free(in);
	return BP_EXIT_OK;
}
