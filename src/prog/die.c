/*
 * die.c - core calls whose failure ends the program (program-support tier:
 * see bpprog.h): the message of the core's error, "PROG: " before it, and
 * exit status 1.  Also the writers that programs open: their write errors
 * are fatal at once, and a program that exits while one is open leaves it
 * with its complete rows and a line marking it incomplete (files.c keeps
 * the list, with every file the program reads and writes).
 */
#include "bpprog.h"
#include "bonepose/anat.h"
#include "bonepose/error.h"
#include "bonepose/stream.h"
#include "bonepose/strv.h"
#include "bonepose/meta.h"
#include "bonepose/num.h"
#include "bonepose/table.h"

#include <math.h>

#include <stdlib.h>
#include <string.h>

void bp_fatal_nomem(void) { bp_fatal("out of memory"); }

void bp_nomem_or_die(int status)
{
	if (status == BP_ENOMEM)
		bp_fatal_nomem();
}

/* ---- readers ---------------------------------------------------------- */

struct bp_reader *bp_reader_open_or_die(const char *path, unsigned flags)
{
	struct bp_reader *r;
	struct bp_error e;
	bp_input_note_or_die(path);
	if (bp_reader_open(&r, path, flags, &e) != BP_OK)
		bp_fatal_error(&e);
	return r;
}

void bp_reader_die(const struct bp_reader *r)
{
	bp_fatal("%s", bp_reader_error(r));
}

void bp_reader_next_table_or_die(struct bp_reader *r)
{
	int st = bp_reader_next_table(r);
	if (st == BP_EOF)
		bp_fatal_at(bp_reader_name(r), bp_reader_line(r),
		            "no table in the stream");
	if (st != BP_OK)
		bp_reader_die(r);
}

void bp_reader_goto_table_or_die(struct bp_reader *r, size_t index,
                                 const char *opt)
{
	int st;
	bp_reader_next_table_or_die(r);
	st = bp_reader_goto_table(r, index);
	if (st == BP_EOF) {
		size_t last = bp_reader_table_index(r);
		bp_fatal("%s: %s %zu: the stream has only %zu table%s (0 to %zu)",
		         bp_reader_name(r), opt, index, last + 1,
		         last ? "s" : "", last);
	}
	if (st != BP_OK)
		bp_reader_die(r);
}

int bp_reader_another_table_or_die(struct bp_reader *r, long trials)
{
	int st = bp_reader_next_table(r);
	if (st == BP_EOF)
		return 0;
	if (st != BP_OK)
		bp_reader_die(r);
	if (trials)
		bp_fatal_at(bp_reader_name(r), bp_reader_table_line(r),
		            "--trials needs an input of a single table");
	return 1;
}

int bp_reader_side_or_die(const struct bp_reader *r, int def)
{
	struct bp_error e;
	int side;
	if (bp_table_side(r, def, &side, &e) != BP_OK)
		bp_fatal_error(&e);
	return side;
}

double bp_reader_meta_number(const struct bp_reader *r, const char *key,
                             double def)
{
	const char *v = bp_meta_get(bp_reader_meta(r), key);
	double x;
	if (!v || bp_num_parse(v, strlen(v), &x) != BP_OK || !isfinite(x))
		return def;
	return x;
}

void bp_reader_single_table_or_die(struct bp_reader *r, const char *opt)
{
	size_t i, nc = bp_reader_ncols(r);
	int st;
	/* Through the rows without parsing their numbers (the passes that
	 * follow do), to the end line and what follows it. */
	for (i = 0; i < nc; i++)
		bp_reader_skip(r, i, 1);
	while (bp_reader_row_or_die(r))
		;
	for (i = 0; i < nc; i++)
		bp_reader_skip(r, i, 0);
	st = bp_reader_next_table(r);
	if (st == BP_OK)
		bp_fatal_at(bp_reader_name(r), bp_reader_table_line(r),
		            "%s needs an input of a single table", opt);
	if (st != BP_EOF || bp_reader_rewind_table(r) != BP_OK)
		bp_reader_die(r);
}

void bp_reader_rewind_or_die(struct bp_reader *r)
{
	if (bp_reader_rewind_table(r) != BP_OK)
		bp_reader_die(r);
}

int bp_reader_row_or_die(struct bp_reader *r)
{
	int st = bp_reader_row(r);
	if (st == BP_OK)
		return 1;
	if (st == BP_EOF)
		return 0;
	bp_reader_die(r);
}

size_t bp_reader_require_or_die(const struct bp_reader *r, const char *name)
{
	long i = bp_reader_find(r, name);
	if (i < 0)
		bp_fatal_at(bp_reader_name(r), bp_reader_header_line(r),
		            "required column '%s' missing from the '%s' stream",
		            name, bp_reader_kind(r));
	return (size_t)i;
}

void bp_reader_expect_kind_or_die(struct bp_reader *r, const char *kind)
{
	if (bp_reader_check_kind(r, kind) != BP_OK)
		bp_reader_die(r);
}

long bp_reader_trial_or_die(struct bp_reader *r, long first)
{
	long k;
	if (bp_reader_trial(r, first, &k) != BP_OK)
		bp_reader_die(r);
	return k;
}

size_t bp_reader_points_or_die(const struct bp_reader *r,
                               struct bp_strv *names)
{
	bp_nomem_or_die(bp_reader_points(r, names));
	return names->n;
}

/* ---- writers ---------------------------------------------------------- */

static void writer_fatal(struct bp_writer *w, void *ctx)
{
	(void)ctx;
	bp_fatal("%s", bp_writer_error(w));
}

struct bp_writer *bp_writer_open_or_die(const char *path)
{
	struct bp_writer *w;
	struct bp_error e;
	if (bp_writer_open(&w, path, &e) != BP_OK)
		bp_fatal_error(&e);
	/* refuses an output that is an input or another output (before
	 * anything is truncated), and abandons w if the program exits while
	 * it is open */
	bp_output_note_writer_or_die(path, w);
	bp_writer_on_error(w, writer_fatal, NULL);
	return w;
}

void bp_writer_close_or_die(struct bp_writer *w)
{
	struct bp_error e;
	bp_output_closed(w);
	if (bp_writer_close(w, &e) != BP_OK)
		bp_fatal_error(&e);
}
