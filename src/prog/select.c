/*
 * select.c - the points and columns of a table that a program's option
 * chooses (program-support tier: see bpprog.h): comma-separated names and
 * glob patterns, or the program's default, with the plain names that
 * match nothing made fatal errors located at the table's header.
 */
#include "bpprog.h"
#include "bonepose/error.h"
#include "bonepose/stream.h"
#include "bonepose/strv.h"
#include "bonepose/meta.h"

#include <stdlib.h>
#include <string.h>

/* A plain name (not a glob) of sel that is not among names is fatal. */
static void absent_or_die(const struct bp_reader *r, const struct bp_select *sel,
                          const struct bp_strv *names, const char *what,
                          const char *opt)
{
	size_t j;
	for (j = 0; j < sel->pat.n; j++)
		if (!bp_is_glob(sel->pat.v[j]) &&
		    bp_strv_find(names, sel->pat.v[j]) < 0)
			bp_fatal_at(bp_reader_name(r), bp_reader_line(r),
			            "%s '%s' (from %s) is not in the stream", what,
			            sel->pat.v[j], opt);
}

static void parse_or_die(struct bp_select *sel, const char *list,
                         const char *opt)
{
	if (bp_select_parse(sel, list) != BP_OK)
		bp_fatal_usage("invalid %s list '%s'", opt, list);
}

size_t bp_select_points_or_die(const struct bp_reader *r, const char *list,
                               const char *opt, struct bp_strv *out)
{
	struct bp_strv names = BP_STRV_INIT, lm = BP_STRV_INIT;
	struct bp_select sel;
	size_t i;
	bp_strv_init(&sel.pat);
	bp_reader_points_or_die(r, &names);
	if (list)
		parse_or_die(&sel, list, opt);
	else
		bp_nomem_or_die(bp_strv_split_words(
		        &lm, bp_meta_get(bp_reader_meta(r), "landmarks")));
	for (i = 0; i < names.n; i++)
		if (list ? bp_select_match(&sel, names.v[i])
		         : bp_strv_find(&lm, names.v[i]) < 0)
			bp_nomem_or_die(bp_strv_push(out, names.v[i]));
	absent_or_die(r, &sel, &names, "point", opt);
	bp_select_free(&sel);
	bp_strv_free(&names);
	bp_strv_free(&lm);
	return out->n;
}

size_t bp_select_columns_or_die(const struct bp_reader *r, const char *list,
                                const char *opt, size_t *cols)
{
	struct bp_strv names = BP_STRV_INIT;
	struct bp_select sel;
	size_t i, n = 0, nc = bp_reader_ncols(r);
	bp_strv_init(&sel.pat);
	parse_or_die(&sel, list, opt);
	for (i = 0; i < nc; i++) {
		const char *name = bp_reader_colname(r, i);
		bp_nomem_or_die(bp_strv_push(&names, name));
		if (strcmp(name, "frame") == 0 || strcmp(name, "time") == 0)
			continue;
		if (bp_select_match(&sel, name))
			cols[n++] = i;
	}
	absent_or_die(r, &sel, &names, "column", opt);
	bp_select_free(&sel);
	bp_strv_free(&names);
	return n;
}
