/*
 * c3dtobp - the 3D points of a C3D motion-capture file as a bonepose
 * marker stream (mm, bonepose axes).  See c3dtobp(1).
 */
#include "bonepose/bonepose.h"
#include "bonepose/axes.h"
#include "bonepose/c3d.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void usage(void)
{
	printf(
"Usage: c3dtobp [OPTION]... FILE\n"
"Write the 3D points of the C3D file FILE as a bonepose marker stream\n"
"(millimetres; invalid points as NaN; analog data are skipped).\n"
"\n"
"  -a, --axes=MAP        the file's axes that become bonepose x, y, z, for\n"
"                        example X,Z,-Y for a Z-up laboratory [X,Y,Z]\n"
"  -r, --rename=LIST     rename points: OLD=NEW,... (R_HJC=FH,R.Knee=LE)\n"
"  -A, --alias=LIST      also write point OLD under the name NEW: OLD=NEW,...\n"
"                        (R.Knee=LC: one marker as two landmarks)\n"
"  -p, --points=LIST     write only these points (names or globs, after\n"
"                        renaming) [all]\n"
"  -l, --landmarks=LIST  declare these points anatomical landmarks\n"
"                        ('# landmarks:' metadata) [none]\n"
"  -o, --output=FILE     write to FILE instead of standard output\n"
"  -q, --quiet           no warnings on standard error\n"
"  -h, --help            this help, then exit\n"
"  -V, --version         version, then exit\n"
"\n"
"Bonepose axes: X anterior, Y up, Z to the subject's right.\n"
"See c3dtobp(1), bonepose(7).\n");
	exit(BP_EXIT_OK);
}

struct cmdline {
	struct bp_axes axes;
	const char *axes_spec;
	struct bp_rename ren;
	struct bp_rename alias;
	const char *points;
	const char *landmarks;
	const char *output;
	const char *input;
};

static void parse_args(struct cmdline *c, int argc, char **argv)
{
	static const struct option longopts[] = {
		{"alias", required_argument, NULL, 'A'},
		{"axes", required_argument, NULL, 'a'},
		{"landmarks", required_argument, NULL, 'l'},
		{"output", required_argument, NULL, 'o'},
		{"points", required_argument, NULL, 'p'},
		{"quiet", no_argument, NULL, 'q'},
		{"rename", required_argument, NULL, 'r'},
		{"help", no_argument, NULL, 'h'},
		{"version", no_argument, NULL, 'V'},
		{NULL, 0, NULL, 0}};
	int ch, st;
	memset(c, 0, sizeof *c);
	bp_axes_identity(&c->axes);
	c->axes_spec = "X,Y,Z";
	while ((ch = getopt_long(argc, argv, "A:a:l:o:p:qr:hV", longopts,
	                         NULL)) != -1) {
		switch (ch) {
		case 'A':
			bp_rename_free(&c->alias);
			if (bp_rename_parse(&c->alias, optarg) != BP_OK)
				bp_usage_error("invalid --alias '%s' (OLD=NEW,...)",
				               optarg);
			break;
		case 'a':
			st = bp_axes_parse(&c->axes, optarg);
			if (st == BP_EINVAL)
				bp_usage_error("--axes %s is a mirror image (its "
				               "determinant is -1): change one sign",
				               optarg);
			if (st != BP_OK)
				bp_usage_error("invalid --axes '%s' (three signed "
				               "letters such as X,Z,-Y)", optarg);
			c->axes_spec = optarg;
			break;
		case 'h':
			usage();
			break;
		case 'l':
			c->landmarks = optarg;
			break;
		case 'o':
			c->output = optarg;
			break;
		case 'p':
			c->points = optarg;
			break;
		case 'q':
			bp_set_quiet(1);
			break;
		case 'r':
			bp_rename_free(&c->ren);
			if (bp_rename_parse(&c->ren, optarg) != BP_OK)
				bp_usage_error("invalid --rename '%s' (OLD=NEW,...)",
				               optarg);
			break;
		case 'V':
			bp_cli_version();
			break;
		default:
			bp_usage_error("invalid option");
		}
	}
	if (optind < argc)
		c->input = argv[optind++];
	if (!c->input)
		bp_usage_error("no C3D FILE given");
	if (optind < argc)
		bp_usage_error("too many operands (one FILE)");
}

static const char *proc_name(int p)
{
	return p == BP_C3D_INTEL ? "intel" : p == BP_C3D_DEC ? "dec" : "mips";
}

/* Check that every name of a list is among the names written. */
static void check_names(const char *file, const char *opt, char **list,
                        size_t n, const char *const *have, size_t nhave)
{
	size_t i, j;
	for (j = 0; j < n; j++) {
		if (strpbrk(list[j], "*?["))
			continue;
		for (i = 0; i < nhave; i++)
			if (strcmp(list[j], have[i]) == 0)
				break;
		if (i == nhave)
			bp_fatal("%s: point '%s' (from %s) is not among the "
			         "points written", file, list[j], opt);
	}
}

/* Check that every OLD of a --rename or --alias list is in the file. */
static void check_from(const char *file, const char *opt,
                       const struct bp_rename *r, char *const *labels,
                       size_t n)
{
	size_t i, j;
	for (j = 0; j < r->n; j++) {
		for (i = 0; i < n; i++)
			if (strcmp(labels[i], r->from[j]) == 0)
				break;
		if (i == n)
			bp_fatal("%s: point '%s' (from %s) is not in the file",
			         file, r->from[j], opt);
	}
}

int main(int argc, char **argv)
{
	struct cmdline c;
	struct bp_c3d *f;
	const struct bp_c3d_info *in;
	struct bp_writer *w;
	struct bp_meta meta;
	struct bp_select sel = {0, NULL};
	char msg[512], *prov, **lm = NULL;
	const char **names, **pnames;
	size_t *pick, npick = 0, i, j, nlm = 0;
	double *xyz;
	unsigned long k;
	int st;

	bp_cli_init(argv[0]);
	parse_args(&c, argc, argv);
	if (c.points && bp_select_parse(&sel, c.points) != BP_OK)
		bp_usage_error("invalid --points list '%s'", c.points);
	if (c.landmarks && (nlm = bp_list_split(c.landmarks, &lm)) == 0)
		bp_usage_error("invalid --landmarks list '%s'", c.landmarks);
	prov = bp_cli_provenance(argc, argv);
	st = bp_c3d_open(&f, c.input, msg, sizeof msg);
	if (st != BP_OK)
		bp_fatal("%s: %s", c.input, msg);
	in = bp_c3d_info(f);

	pick = malloc((in->npoints + c.alias.n + 1) * sizeof *pick);
	pnames = calloc(in->npoints + c.alias.n + 1, sizeof *pnames);
	names = malloc((3 * (in->npoints + c.alias.n) + 2) * sizeof *names);
	xyz = malloc((3 * in->npoints + 1) * sizeof *xyz);
	if (!pick || !names || !xyz || !pnames)
		bp_fatal("out of memory");
	check_from(c.input, "--rename", &c.ren, in->labels, in->npoints);
	check_from(c.input, "--alias", &c.alias, in->labels, in->npoints);
	for (i = 0; i < in->npoints; i++) {
		const char *nm = bp_rename_apply(&c.ren, in->labels[i]);
		if (!c.points || bp_select_match(&sel, nm)) {
			pnames[npick] = nm;
			pick[npick++] = i;
		}
	}
	for (j = 0; j < c.alias.n; j++)
		for (i = 0; i < in->npoints; i++)
			if (strcmp(in->labels[i], c.alias.from[j]) == 0) {
				pnames[npick] = c.alias.to[j];
				pick[npick++] = i;
				break;
			}
	for (i = 0; i < npick; i++)
		for (j = 0; j < i; j++)
			if (strcmp(pnames[i], pnames[j]) == 0)
				bp_fatal("%s: two points would be named '%s' (see "
				         "--rename, --alias)", c.input, pnames[i]);
	check_names(c.input, "--points", sel.pat, sel.n, pnames, npick);
	check_names(c.input, "--landmarks", lm, nlm, pnames, npick);

	names[0] = "frame";
	names[1] = "time";
	for (i = 0; i < npick; i++)
		for (j = 0; j < 3; j++) {
			size_t l = strlen(pnames[i]) + 3;
			char *s = malloc(l);
			if (!s)
				bp_fatal("out of memory");
			snprintf(s, l, "%s.%c", pnames[i], "xyz"[j]);
			names[2 + 3 * i + j] = s;
		}

	bp_meta_init(&meta);
	bp_meta_add(&meta, "source", c.input);
	bp_meta_setf(&meta, "rate", "%.17g", in->rate);
	if (c.landmarks) {
		char *v = malloc(strlen(c.landmarks) + 1);
		if (!v)
			bp_fatal("out of memory");
		for (i = 0; c.landmarks[i]; i++)
			v[i] = c.landmarks[i] == ',' ? ' ' : c.landmarks[i];
		v[i] = '\0';
		bp_meta_add(&meta, "landmarks", v);
		free(v);
	}
	bp_meta_add(&meta, "axes", c.axes_spec);
	bp_meta_add(&meta, "c3d.processor", proc_name(in->processor));
	bp_meta_add(&meta, "c3d.storage", in->is_float ? "float" : "integer");
	bp_meta_setf(&meta, "c3d.scale", "%.9g", in->scale);
	bp_meta_add(&meta, "c3d.units", in->units);
	bp_meta_setf(&meta, "c3d.points", "%zu", in->npoints);
	bp_meta_setf(&meta, "c3d.first-frame", "%lu", in->first_frame);
	bp_meta_setf(&meta, "c3d.frames", "%lu (from %s)", in->nframes,
	             in->frames_source);
	bp_meta_add(&meta, "provenance", prov);

	w = bp_writer_open_or_die(c.output);
	bp_writer_begin(w, "markers", &meta, 3 * npick + 2, names);
	for (k = 0; k < in->nframes; k++) {
		if (bp_c3d_read_frame(f, k, xyz, msg, sizeof msg) != BP_OK)
			bp_fatal("%s: %s", c.input, msg);
		bp_writer_num(w, (double)k);
		bp_writer_num(w, (double)k / in->rate);
		for (i = 0; i < npick; i++) {
			double out[3];
			bp_axes_to_bp(&c.axes, xyz + 3 * pick[i], out);
			for (j = 0; j < 3; j++)
				bp_writer_num(w, out[j] == 0 ? 0.0 : out[j]);
		}
		bp_writer_endrow(w);
	}
	bp_writer_end(w);

	for (i = 2; i < 3 * npick + 2; i++)
		free((char *)names[i]);
	free(names);
	free(pnames);
	free(pick);
	free(xyz);
	bp_meta_free(&meta);
	bp_select_free(&sel);
	bp_words_free(lm, nlm);
	bp_rename_free(&c.ren);
	bp_rename_free(&c.alias);
	bp_c3d_close(f);
	free(prov);
	return bp_writer_close(w) == BP_OK ? BP_EXIT_OK : BP_EXIT_FAILURE;
}
