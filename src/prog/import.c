/*
 * import.c - options, point selection and writing shared by the importers
 * of laboratory files (program-support tier: see bpprog.h).
 */
#include "bpprog.h"
#include "axes.h"
#include "bonepose/error.h"
#include "bonepose/meta.h"
#include "bonepose/stream.h"
#include "bonepose/strv.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The long options of c3dtobp that have no short form. */
#define OPT_MODEL_OUTPUTS 256
#define OPT_EVENT_MAP 257
#define OPT_ANALOG 258
#define OPT_FORCES 259
#define OPT_FORCES_RATE 260
#define OPT_COP_MIN 261
/* The new names of --rename or --alias must be column names of a stream
 * (bonepose-stream(5)): not empty, no TAB or line break. */
static void check_to_or_die(const char *opt, const struct bp_rename *r)
{
	size_t i, j;
	for (i = 0; i < r->to.n; i++)
		if (!r->to.v[i][0] || strpbrk(r->to.v[i], "\t\n\r")) {
			char shown[128];   /* control characters as '?' */
			for (j = 0; r->to.v[i][j] && j + 1 < sizeof shown; j++)
				shown[j] = (unsigned char)r->to.v[i][j] < 0x20
				           ? '?' : r->to.v[i][j];
			shown[j] = '\0';
			bp_fatal_usage("%s: the new name '%s' %s", opt, shown,
			               shown[0] ? "holds a TAB or a line break, "
			               "which a stream's column names cannot"
			               : "is empty");
		}
}

/* --rename OLD=NEW,...: each OLD once. */
static void rename_option_or_die(struct bp_import *c, const char *arg)
{
	const char *d;
	int st;
	bp_rename_free(&c->ren);
	if (bp_rename_parse(&c->ren, arg) != BP_OK)
		bp_fatal_usage("invalid --rename '%s' (OLD=NEW,...)", arg);
	check_to_or_die("--rename", &c->ren);
	d = bp_names_dup((const char *const *)c->ren.from.v, c->ren.from.n, &st);
	bp_nomem_or_die(st);
	if (d)
		bp_fatal_usage("--rename renames '%s' twice", d);
}

/* c3dtobp's --analog, --forces and the options of --forces; *forces_only
 * names the last of these given. */
static void stream_option_or_die(struct bp_import *c, int ch, const char *arg,
                          const char **forces_only)
{
	static const char *const rates[] = {"analog", "point", NULL};
	switch (ch) {
	case OPT_ANALOG:
	case OPT_FORCES:
		if (c->what && c->what != (ch == OPT_ANALOG ? BP_IMPORT_ANALOG
		                                            : BP_IMPORT_FORCES))
			bp_fatal_usage("--analog and --forces: one stream at a time");
		c->what = ch == OPT_ANALOG ? BP_IMPORT_ANALOG : BP_IMPORT_FORCES;
		break;
	case OPT_FORCES_RATE:
		c->point_rate = bp_opt_choice_or_die("--forces-rate", arg, rates);
		*forces_only = "--forces-rate";
		break;
	default: /* OPT_COP_MIN */
		c->cop_min = bp_opt_double_or_die("--cop-min", arg, 0, 1e6);
		*forces_only = "--cop-min";
		break;
	}
}

/* The stream chosen and the options that go with it. */
static void check_stream_options_or_die(const struct bp_import *c,
                                 const char *point_only,
                                 const char *forces_only)
{
	if (c->what && point_only)
		bp_fatal_usage("%s is for the points: not with --%s", point_only,
		               c->what == BP_IMPORT_ANALOG ? "analog" : "forces");
	if (c->what != BP_IMPORT_FORCES && forces_only)
		bp_fatal_usage("%s is for --forces", forces_only);
	if (c->what == BP_IMPORT_ANALOG && !bp_axes_is_identity(&c->axes))
		bp_fatal_usage("--axes: the analog channels are written as the "
		               "file holds them (--forces maps the platforms' "
		               "forces)");
}

void bp_import_args_or_exit(struct bp_import *c, int argc, char **argv,
                            void (*usage)(void), int need_file,
                            const char *what, unsigned flags)
{
	static const struct option longopts[] = {
		{"alias", required_argument, NULL, 'A'},
		{"axes", required_argument, NULL, 'a'},
		{"keep-zeros", no_argument, NULL, 'z'},
		{"landmarks", required_argument, NULL, 'l'},
		{"points", required_argument, NULL, 'p'},
		{"rename", required_argument, NULL, 'r'},
		BP_CLI_COMMON_LONGOPTS,
		{NULL, 0, NULL, 0}};
	static const struct option c3dopts[] = {
		{"alias", required_argument, NULL, 'A'},
		{"analog", no_argument, NULL, OPT_ANALOG},
		{"axes", required_argument, NULL, 'a'},
		{"cop-min", required_argument, NULL, OPT_COP_MIN},
		{"event-map", required_argument, NULL, OPT_EVENT_MAP},
		{"forces", no_argument, NULL, OPT_FORCES},
		{"forces-rate", required_argument, NULL, OPT_FORCES_RATE},
		{"keep-zeros", no_argument, NULL, 'z'},
		{"landmarks", required_argument, NULL, 'l'},
		{"model-outputs", no_argument, NULL, OPT_MODEL_OUTPUTS},
		{"points", required_argument, NULL, 'p'},
		{"rename", required_argument, NULL, 'r'},
		BP_CLI_COMMON_LONGOPTS,
		{NULL, 0, NULL, 0}};
	const char *point_only = NULL, *forces_only = NULL;
	int ch;
	memset(c, 0, sizeof *c);
	c->cop_min = 10;
	bp_strv_init(&c->event_map);
	bp_axes_identity(&c->axes);
	c->axes_spec = "X,Y,Z";
	c->raw_scale = 1;
	while ((ch = getopt_long(argc, argv, "A:a:l:o:p:qr:zhV",
	                         flags & BP_IMPORT_C3D ? c3dopts : longopts,
	                         NULL)) != -1) {
		switch (ch) {
		case OPT_ANALOG:
		case OPT_FORCES:
		case OPT_FORCES_RATE:
		case OPT_COP_MIN:
			stream_option_or_die(c, ch, optarg, &forces_only);
			break;
		case OPT_MODEL_OUTPUTS:
			c->model_outputs = 1;
			point_only = "--model-outputs";
			break;
		case OPT_EVENT_MAP:
			bp_nomem_or_die(bp_strv_push(&c->event_map, optarg));
			break;
		case 'z':
			point_only = "--keep-zeros";
			c->keep_zeros = 1;
			break;
		case 'A':
			point_only = "--alias";
			bp_rename_free(&c->alias);
			if (bp_rename_parse(&c->alias, optarg) != BP_OK)
				bp_fatal_usage("invalid --alias '%s' (OLD=NEW,...)",
				               optarg);
			check_to_or_die("--alias", &c->alias);
			break;
		case 'a':
			bp_opt_axes_or_die("--axes", optarg, &c->axes);
			c->axes_spec = optarg;
			break;
		case 'l':
			point_only = "--landmarks";
			c->landmarks = optarg;
			break;
		case 'p':
			point_only = "--points";
			c->points = optarg;
			break;
		case 'r':
			point_only = "--rename";
			rename_option_or_die(c, optarg);
			break;
		default:
			bp_cli_common_option_or_exit(ch, optarg, &c->output,
			                             usage);
		}
	}
	check_stream_options_or_die(c, point_only, forces_only);
	if (optind < argc)
		c->input = argv[optind++];
	if (need_file && !c->input)
		bp_fatal_usage("no %s FILE given", what);
	if (optind < argc)
		bp_fatal_usage("too many operands (one FILE)");
	/* so that -o naming the file read is refused before it is opened */
	bp_input_note_or_die(c->input);
}

/* Check that every name of a list is among the names written. */
static void check_names_or_die(const char *file, const char *opt,
                        const struct bp_strv *list, const char *const *have,
                        size_t nhave)
{
	size_t i, j;
	for (j = 0; j < list->n; j++) {
		if (bp_is_glob(list->v[j]))
			continue;
		for (i = 0; i < nhave; i++)
			if (strcmp(list->v[j], have[i]) == 0)
				break;
		if (i == nhave)
			bp_fatal("%s: point '%s' (from %s) is not among the "
			         "points written", file, list->v[j], opt);
	}
}

/* Check that every OLD of a --rename or --alias list is in the file. */
static void check_from_or_die(const char *file, const char *opt,
                       const struct bp_rename *r, char *const *labels,
                       size_t n)
{
	size_t i, j;
	for (j = 0; j < r->from.n; j++) {
		for (i = 0; i < n; i++)
			if (strcmp(labels[i], r->from.v[j]) == 0)
				break;
		if (i == n)
			bp_fatal("%s: point '%s' (from %s) is not in the file",
			         file, r->from.v[j], opt);
	}
}

/* The points picked, before anything is written: no name twice, few
 * enough for a stream, every --points and --landmarks name among them,
 * at least one (n points of the file could be, nskip were model outputs
 * left out), names a stream can carry. */
static void check_picked_or_die(const struct bp_import *c, const char *fname,
                                const struct bp_strv *pat,
                                const struct bp_strv *lm, size_t n,
                                size_t nskip)
{
	const char *d;
	size_t i;
	int st;
	d = bp_names_dup(c->pnames, c->npick, &st);
	bp_nomem_or_die(st);
	if (d)
		bp_fatal("%s: two points would be named '%s' (see "
		         "--rename, --alias)", fname, d);
	if (3 * c->npick + 2 > BP_STREAM_MAX_COLS)
		bp_fatal("%s: %zu points make %zu columns, more than a stream "
		         "holds (%d): choose some with --points", fname,
		         c->npick, 3 * c->npick + 2, BP_STREAM_MAX_COLS);
	check_names_or_die(fname, "--points", pat, c->pnames, c->npick);
	/* frame and time alone are no marker stream: a selection that
	 * matches nothing, or a file of no points, is an error. */
	if (c->npick == 0) {
		if (c->points)
			bp_fatal("%s: --points '%s' matches none of the file's "
			         "%zu points%s", fname, c->points, n,
			         nskip ? " (model outputs left out: see "
			                 "--model-outputs)" : "");
		if (nskip)
			bp_fatal("%s: no point to write: the file's %zu points "
			         "are model outputs (--model-outputs keeps them)",
			         fname, nskip);
		bp_fatal("%s: no point to write: the file has no points", fname);
	}
	check_names_or_die(fname, "--landmarks", lm, c->pnames, c->npick);
	/* What a stream cannot carry is refused before anything is written:
	 * a column name with a TAB or a line break (a label of the file, or
	 * one given), a landmark with a blank ('# landmarks:' separates the
	 * names by blanks). */
	for (i = 0; i < c->npick; i++)
		if (!c->pnames[i][0] || strpbrk(c->pnames[i], "\t\n\r"))
			bp_fatal("%s: the point name '%s' %s: rename it with "
			         "--rename", fname, c->pnames[i],
			         c->pnames[i][0] ? "holds a TAB or a line break, "
			         "which a stream's column names cannot" : "is empty");
	for (i = 0; i < lm->n; i++)
		if (strpbrk(lm->v[i], " \t\n\r\v\f"))
			bp_fatal_usage("--landmarks: '%s' holds a blank, and '# "
			               "landmarks:' separates names by blanks: "
			               "rename the point with --rename", lm->v[i]);
}

/* The stream's columns: frame, time, then NAME.x NAME.y NAME.z of each
 * point picked. */
static void columns_or_die(struct bp_import *c)
{
	size_t i, j;
	int st;
	bp_strv_init(&c->cols);
	bp_nomem_or_die(bp_strv_push(&c->cols, "frame"));
	bp_nomem_or_die(bp_strv_push(&c->cols, "time"));
	for (i = 0; i < c->npick; i++)
		for (j = 0; j < 3; j++) {
			size_t l = strlen(c->pnames[i]);
			char *s = malloc(l + 3);
			if (!s)
				bp_fatal_nomem();
			memcpy(s, c->pnames[i], l);
			s[l] = '.';
			s[l + 1] = "xyz"[j];
			s[l + 2] = '\0';
			st = bp_strv_push(&c->cols, s);
			free(s);
			bp_nomem_or_die(st);
		}
}

void bp_import_select_or_die(struct bp_import *c, const char *fname,
                             char *const *labels, size_t n,
                             const unsigned char *kind)
{
	struct bp_select sel;
	struct bp_strv lm = BP_STRV_INIT;
	size_t i, j, cap = n + c->alias.from.n + 1, nskip = 0;
	int st;
	bp_strv_init(&sel.pat);
	if (c->points && (st = bp_select_parse(&sel, c->points)) != BP_OK) {
		bp_nomem_or_die(st == BP_ENOMEM ? st : BP_OK);
		bp_fatal_usage("invalid --points list '%s'", c->points);
	}
	if (c->landmarks &&
	    (st = bp_strv_split_list(&lm, c->landmarks)) != BP_OK) {
		bp_nomem_or_die(st == BP_ENOMEM ? st : BP_OK);
		bp_fatal_usage("invalid --landmarks list '%s'", c->landmarks);
	}
	c->pick = malloc(cap * sizeof *c->pick);
	c->pnames = calloc(cap, sizeof *c->pnames);
	c->praw = calloc(cap, 1);
	if (!c->pick || !c->pnames || !c->praw)
		bp_fatal_nomem();
	check_from_or_die(fname, "--rename", &c->ren, labels, n);
	check_from_or_die(fname, "--alias", &c->alias, labels, n);
	c->npick = 0;
	for (i = 0; i < n; i++) {
		const char *nm = bp_rename_apply(&c->ren, labels[i]);
		if (kind && kind[i] == BP_IMPORT_SKIP) {
			nskip++;
			continue;
		}
		if (!c->points || bp_select_match(&sel, nm)) {
			c->praw[c->npick] = kind && kind[i] == BP_IMPORT_RAW;
			c->pnames[c->npick] = nm;
			c->pick[c->npick++] = i;
		}
	}
	for (j = 0; j < c->alias.from.n; j++)
		for (i = 0; i < n; i++)
			if (strcmp(labels[i], c->alias.from.v[j]) == 0) {
				if (kind && kind[i] == BP_IMPORT_SKIP)
					bp_fatal("%s: point '%s' (from --alias) is a "
					         "model output, left out without "
					         "--model-outputs", fname, labels[i]);
				c->praw[c->npick] = kind && kind[i] == BP_IMPORT_RAW;
				c->pnames[c->npick] = c->alias.to.v[j];
				c->pick[c->npick++] = i;
				break;
			}
	check_picked_or_die(c, fname, &sel.pat, &lm, n - nskip, nskip);
	columns_or_die(c);
	bp_select_free(&sel);
	bp_strv_free(&lm);
}

void bp_import_meta_or_die(const struct bp_import *c, struct bp_meta *m,
                    const char *fname, double rate)
{
	bp_meta_add(m, "source", fname);
	bp_meta_setf(m, "rate", "%.17g", rate);
	if (c->landmarks) {
		struct bp_strv lm = BP_STRV_INIT;
		char *v;
		bp_nomem_or_die(bp_strv_split_list(&lm, c->landmarks) ==
		                BP_ENOMEM ? BP_ENOMEM : BP_OK);
		if (!(v = bp_strv_join(&lm, " ")))
			bp_fatal_nomem();
		bp_meta_add(m, "landmarks", v);
		free(v);
		bp_strv_free(&lm);
	}
	bp_meta_add(m, "axes", c->axes_spec);
}

void bp_import_row_or_die(struct bp_import *c, double frame, double time,
                          const double *xyz)
{
	size_t i, j, n = 2 + 3 * c->npick;
	if (!c->row && !(c->row = malloc(n * sizeof *c->row)))
		bp_fatal_nomem();
	if (!c->zeros && !(c->zeros = calloc(c->npick + 1, sizeof *c->zeros)))
		bp_fatal_nomem();
	if (!c->spool && !(c->spool = tmpfile()))
		bp_fatal("cannot create a temporary file: %s", strerror(errno));
	c->row[0] = frame;
	c->row[1] = time;
	for (i = 0; i < c->npick; i++) {
		const double *p = xyz + 3 * c->pick[i];
		double *out = c->row + 2 + 3 * i;
		if (c->praw[i]) {
			/* a model output: no axes, the file's own units */
			for (j = 0; j < 3; j++)
				out[j] = p[j] * c->raw_scale;
		} else if (!c->keep_zeros && p[0] == 0 && p[1] == 0 &&
		           p[2] == 0) {
			/* an exporter's gap: a marker exactly at the origin
			 * of the laboratory is not a measurement */
			out[0] = out[1] = out[2] = NAN;
			c->nzeros++;
			c->zeros[i]++;
		} else {
			bp_axes_to_bp(&c->axes, p, out);
		}
		for (j = 0; j < 3; j++)
			if (out[j] == 0)
				out[j] = 0.0;
	}
	if (fwrite(c->row, sizeof *c->row, n, c->spool) != n)
		bp_fatal("cannot write a temporary file: %s", strerror(errno));
	c->nrows++;
}

/* Sorting helper of zeros_note_or_die(): more triplets first, then stream
 * order. */
static const unsigned long *zero_counts;
static int cmp_zeros(const void *a, const void *b)
{
	size_t i = *(const size_t *)a, j = *(const size_t *)b;
	if (zero_counts[i] != zero_counts[j])
		return zero_counts[i] < zero_counts[j] ? 1 : -1;
	return (i > j) - (i < j);
}

/* The points whose triplets of exactly 0 0 0 were read as missing, in the
 * metadata (how many) and a warning that names them, the most first (how
 * many frames each; the first BP_WARN_CAP named, the others counted). */
static void zeros_note_or_die(const struct bp_import *c, struct bp_meta *m)
{
	size_t *ord, i, np = 0, len = 0, cap = 64;
	char *names;
	if (!c->nzeros)
		return;
	bp_meta_setf(m, "zero-triplets", "%lu read as missing (exactly 0 0 0; "
	             "--keep-zeros keeps them)", c->nzeros);
	ord = malloc((c->npick + 1) * sizeof *ord);
	names = malloc(cap);
	if (!ord || !names)
		bp_fatal_nomem();
	names[0] = '\0';
	for (i = 0; i < c->npick; i++)
		if (c->zeros[i])
			ord[np++] = i;
	zero_counts = c->zeros;
	qsort(ord, np, sizeof *ord, cmp_zeros);
	for (i = 0; i < np && i < BP_WARN_CAP; i++) {
		const char *nm = c->pnames[ord[i]];
		size_t need = len + strlen(nm) + 48;
		if (need > cap) {
			char *nn = realloc(names, cap = 2 * need);
			if (!nn)
				bp_fatal_nomem();
			names = nn;
		}
		len += (size_t)snprintf(names + len, cap - len, "%s%s %lu frame%s",
		                        i ? ", " : "", nm, c->zeros[ord[i]],
		                        c->zeros[ord[i]] == 1 ? "" : "s");
	}
	if (np > BP_WARN_CAP)
		snprintf(names + len, cap - len, " and %zu more point%s",
		         np - BP_WARN_CAP, np - BP_WARN_CAP == 1 ? "" : "s");
	bp_warn_at(c->input && strcmp(c->input, "-") ? c->input : "<stdin>", 0,
	           "%lu coordinate triplet%s of exactly 0 0 0 read as missing "
	           "(NaN), of %zu point%s: %s; --keep-zeros keeps them",
	           c->nzeros, c->nzeros == 1 ? "" : "s", np, np == 1 ? "" : "s",
	           names);
	free(names);
	free(ord);
}

/* The metadata, header and every row kept, through a writer opened on
 * c->output; the table's end is left to the caller. */
static struct bp_writer *write_rows_or_die(struct bp_import *c,
                                           struct bp_meta *m)
{
	struct bp_writer *w;
	size_t n = 2 + 3 * c->npick;
	unsigned long k;
	zeros_note_or_die(c, m);
	if (c->spool && (fflush(c->spool) != 0 || fseek(c->spool, 0, SEEK_SET)))
		bp_fatal("cannot read a temporary file back: %s",
		         strerror(errno));
	w = bp_writer_open_or_die(c->output);
	bp_writer_begin(w, "markers", m, c->cols.n,
	                (const char *const *)c->cols.v);
	for (k = 0; k < c->nrows; k++) {
		size_t j;
		if (fread(c->row, sizeof *c->row, n, c->spool) != n)
			bp_fatal("cannot read a temporary file back: %s",
			         ferror(c->spool) ? strerror(errno)
			                          : "it is shorter");
		for (j = 0; j < n; j++)
			bp_writer_num(w, c->row[j]);
		bp_writer_endrow(w);
	}
	return w;
}

void bp_import_write_or_die(struct bp_import *c, struct bp_meta *m)
{
	struct bp_writer *w = write_rows_or_die(c, m);
	bp_writer_end(w);
	bp_writer_close_or_die(w);
}

void bp_import_flush_and_die(struct bp_import *c, struct bp_meta *m,
                             const char *msg)
{
	/* The rows before the failure, without the table's end: the writer
	 * is left open, and the exit abandons it (bpprog.h), ending the
	 * stream with the line that marks it incomplete.  No row read: no
	 * output at all, as a program that fails before writing. */
	if (c->nrows > 0)
		write_rows_or_die(c, m);
	bp_fatal("%s", msg);
}

void bp_import_free(struct bp_import *c)
{
	bp_strv_free(&c->cols);
	if (c->spool)
		fclose(c->spool);
	free(c->row);
	free(c->zeros);
	free(c->praw);
	free(c->pnames);
	free(c->pick);
	bp_rename_free(&c->ren);
	bp_rename_free(&c->alias);
	bp_strv_free(&c->event_map);
	memset(c, 0, sizeof *c);
}
