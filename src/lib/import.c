/*
 * import.c - options, point selection and writing shared by the importers
 * of laboratory files (see import.h).
 */
#include "bonepose/bonepose.h"
#include "bonepose/import.h"

#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void bp_import_args(struct bp_import *c, int argc, char **argv,
                    void (*usage)(void), int need_file, const char *what)
{
	static const struct option longopts[] = {
		{"alias", required_argument, NULL, 'A'},
		{"axes", required_argument, NULL, 'a'},
		{"landmarks", required_argument, NULL, 'l'},
		{"points", required_argument, NULL, 'p'},
		{"rename", required_argument, NULL, 'r'},
		BP_CLI_COMMON_LONGOPTS,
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
		case 'l':
			c->landmarks = optarg;
			break;
		case 'p':
			c->points = optarg;
			break;
		case 'r':
			bp_rename_free(&c->ren);
			if (bp_rename_parse(&c->ren, optarg) != BP_OK)
				bp_usage_error("invalid --rename '%s' (OLD=NEW,...)",
				               optarg);
			{
				size_t i, j;
				for (i = 0; i < c->ren.n; i++)
					for (j = 0; j < i; j++)
						if (!strcmp(c->ren.from[i],
						            c->ren.from[j]))
							bp_usage_error(
							    "--rename renames '%s' "
							    "twice", c->ren.from[i]);
			}
			break;
		default:
			bp_cli_common_option(ch, optarg, &c->output, usage);
		}
	}
	if (optind < argc)
		c->input = argv[optind++];
	if (need_file && !c->input)
		bp_usage_error("no %s FILE given", what);
	if (optind < argc)
		bp_usage_error("too many operands (one FILE)");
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

void bp_import_select(struct bp_import *c, const char *fname,
                      char *const *labels, size_t n)
{
	struct bp_select sel = {0, NULL};
	char **lm = NULL;
	size_t i, j, nlm = 0, cap = n + c->alias.n + 1;
	if (c->points && bp_select_parse(&sel, c->points) != BP_OK)
		bp_usage_error("invalid --points list '%s'", c->points);
	if (c->landmarks && (nlm = bp_list_split(c->landmarks, &lm)) == 0)
		bp_usage_error("invalid --landmarks list '%s'", c->landmarks);
	c->pick = malloc(cap * sizeof *c->pick);
	c->pnames = calloc(cap, sizeof *c->pnames);
	c->cols = malloc((3 * cap + 2) * sizeof *c->cols);
	if (!c->pick || !c->pnames || !c->cols)
		bp_fatal("out of memory");
	check_from(fname, "--rename", &c->ren, labels, n);
	check_from(fname, "--alias", &c->alias, labels, n);
	c->npick = 0;
	for (i = 0; i < n; i++) {
		const char *nm = bp_rename_apply(&c->ren, labels[i]);
		if (!c->points || bp_select_match(&sel, nm)) {
			c->pnames[c->npick] = nm;
			c->pick[c->npick++] = i;
		}
	}
	for (j = 0; j < c->alias.n; j++)
		for (i = 0; i < n; i++)
			if (strcmp(labels[i], c->alias.from[j]) == 0) {
				c->pnames[c->npick] = c->alias.to[j];
				c->pick[c->npick++] = i;
				break;
			}
	{
		const char *d = bp_names_dup(c->pnames, c->npick);
		if (d)
			bp_fatal("%s: two points would be named '%s' (see "
			         "--rename, --alias)", fname, d);
	}
	if (3 * c->npick + 2 > BP_STREAM_MAX_COLS)
		bp_fatal("%s: %zu points make %zu columns, more than a stream "
		         "holds (%d): choose some with --points", fname,
		         c->npick, 3 * c->npick + 2, BP_STREAM_MAX_COLS);
	check_names(fname, "--points", sel.pat, sel.n, c->pnames, c->npick);
	check_names(fname, "--landmarks", lm, nlm, c->pnames, c->npick);
	c->cols[0] = "frame";
	c->cols[1] = "time";
	for (i = 0; i < c->npick; i++)
		for (j = 0; j < 3; j++) {
			size_t l = strlen(c->pnames[i]) + 3;
			char *s = malloc(l);
			if (!s)
				bp_fatal("out of memory");
			snprintf(s, l, "%s.%c", c->pnames[i], "xyz"[j]);
			c->cols[2 + 3 * i + j] = s;
		}
	c->ncols = 3 * c->npick + 2;
	bp_select_free(&sel);
	bp_words_free(lm, nlm);
}

void bp_import_meta(const struct bp_import *c, struct bp_meta *m,
                    const char *fname, double rate)
{
	bp_meta_add(m, "source", fname);
	bp_meta_setf(m, "rate", "%.17g", rate);
	if (c->landmarks) {
		char *v = strdup(c->landmarks), *p;
		if (!v)
			bp_fatal("out of memory");
		for (p = v; *p; p++)
			if (*p == ',')
				*p = ' ';
		bp_meta_add(m, "landmarks", v);
		free(v);
	}
	bp_meta_add(m, "axes", c->axes_spec);
}

void bp_import_row(const struct bp_import *c, struct bp_writer *w,
                   double frame, double time, const double *xyz)
{
	size_t i, j;
	bp_writer_num(w, frame);
	bp_writer_num(w, time);
	for (i = 0; i < c->npick; i++) {
		double out[3];
		bp_axes_to_bp(&c->axes, xyz + 3 * c->pick[i], out);
		for (j = 0; j < 3; j++)
			bp_writer_num(w, out[j] == 0 ? 0.0 : out[j]);
	}
	bp_writer_endrow(w);
}

void bp_import_free(struct bp_import *c)
{
	size_t i;
	if (c->cols)
		for (i = 2; i < c->ncols; i++)
			free((char *)c->cols[i]);
	free(c->cols);
	free(c->pnames);
	free(c->pick);
	bp_rename_free(&c->ren);
	bp_rename_free(&c->alias);
	memset(c, 0, sizeof *c);
}
