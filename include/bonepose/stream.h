/*
 * stream.h - reading and writing bonepose streams (bonepose-stream(5)).
 *
 * A stream is a sequence of tables.  Each table is
 *
 *     # bonepose KIND VERSION          first line: kind and format version
 *     # key: value                     metadata and comments, passed through
 *     name<TAB>name<TAB>...            exactly one header row
 *     number<TAB>number<TAB>...        data rows, as many fields as names
 *     # end N                          end of table: N data rows were written
 *
 * The end line is how a consumer tells a complete table from one cut short
 * by a failed producer.  The reader holds one line at a time (constant
 * memory in the number of frames); a reader opened with BP_READ_REWINDABLE
 * can go back to the start of the current table, spooling a pipe to a
 * temporary file when it must.
 */
#ifndef BONEPOSE_STREAM_H
#define BONEPOSE_STREAM_H

#include <stddef.h>
#include <stdio.h>

#include "bonepose/meta.h"

#define BP_STREAM_VERSION 1
/* Limits that turn absurd input into a clear error. */
#define BP_STREAM_MAX_LINE (64L * 1024 * 1024)
#define BP_STREAM_MAX_COLS 65536

struct bp_reader;
struct bp_writer;

/* ---- reader ---------------------------------------------------------- */

#define BP_READ_REWINDABLE 1u

/* Open path ("-" or NULL: standard input).  On failure *r is NULL and the
 * status says why (errno is kept). */
int bp_reader_open(struct bp_reader **r, const char *path, unsigned flags);
void bp_reader_close(struct bp_reader *r);
/* Like bp_reader_open(), but a failure is fatal ("PROG: FILE: reason"). */
struct bp_reader *bp_reader_open_or_die(const char *path, unsigned flags);

/* The name used in messages ("<stdin>" for standard input). */
const char *bp_reader_name(const struct bp_reader *r);
/* The line number (from 1) of the line read last. */
long bp_reader_line(const struct bp_reader *r);
/* The message and line of the last error. */
const char *bp_reader_error(const struct bp_reader *r);
long bp_reader_error_line(const struct bp_reader *r);
/* "FILE:LINE: message" of the last error into buf (n bytes), or
 * "FILE: message" for an error before the first line. */
void bp_reader_format_error(const struct bp_reader *r, char *buf, size_t n);
/* Print "PROG: FILE:LINE: message" for the last error and exit(1). */
void bp_reader_die(const struct bp_reader *r)
#if defined(__GNUC__)
	__attribute__((noreturn))
#endif
	;

/* Open path (NULL or "-": standard input), read its first table's header
 * and check that the table is of the given kind.  BP_OK with *r ready at
 * the first data row; otherwise *r is NULL and msg holds "FILE:LINE: what
 * is wrong" (an empty stream is BP_EPARSE).  For the small data files
 * (patterns, subjects) that programs load whole. */
int bp_reader_open_kind(struct bp_reader **r, const char *path,
                        const char *kind, char *msg, size_t msglen);

/* Read the next table's first line, metadata and header.  BP_OK: a table
 * is ready; BP_EOF: the stream ended cleanly; anything else: an error. */
int bp_reader_next_table(struct bp_reader *r);
/* Like bp_reader_next_table(), but BP_EOF and errors are fatal. */
void bp_reader_next_table_or_die(struct bp_reader *r);

/* Read tables up to the one of ordinal index (from 0), reading through the
 * rows of those before it; a stream with fewer tables is the fatal error
 * "FILE: OPT INDEX: the stream has only N tables (0 to N-1)". */
void bp_reader_goto_table_or_die(struct bp_reader *r, size_t index,
                                 const char *opt);

/* The end of a program's loop over tables: 1 when the next table is
 * ready, 0 at the stream's clean end; an error is fatal, and so is a
 * second table when trials is not 0 ("--trials needs an input of a
 * single table": the table is read again for every trial). */
int bp_reader_another_table(struct bp_reader *r, long trials);

const char *bp_reader_kind(const struct bp_reader *r);
/* Ordinal of the current table in the stream, from 0. */
size_t bp_reader_table_index(const struct bp_reader *r);
const struct bp_meta *bp_reader_meta(const struct bp_reader *r);
size_t bp_reader_ncols(const struct bp_reader *r);
const char *bp_reader_colname(const struct bp_reader *r, size_t col);
/* Index of the column named name, or -1. */
long bp_reader_find(const struct bp_reader *r, const char *name);
/* Like bp_reader_find(), but a missing column is a located fatal error
 * ("required column 'NAME' missing"). */
size_t bp_reader_require(const struct bp_reader *r, const char *name);
/* Column indices of NAME.x, NAME.y, NAME.z; BP_EINVAL if any is absent. */
int bp_reader_find_point(const struct bp_reader *r, const char *name,
                         long idx[3]);
/* The point names of the header (every NAME with NAME.x, NAME.y and NAME.z
 * columns), in the order of their .x columns.  *names is malloc'd (free it
 * with bp_words_free()). */
size_t bp_reader_points(const struct bp_reader *r, char ***names);
/* Check that the table is of the given kind: a located fatal error if not. */
void bp_reader_expect_kind(const struct bp_reader *r, const char *kind);

/* The trial number of the current table: its '# trial:' metadata (a
 * non-negative integer; anything else is a located fatal error), or else
 * first + its ordinal in the stream. */
long bp_reader_trial(const struct bp_reader *r, long first);

/* Declare that column col holds text (it is not parsed as a number). */
void bp_reader_set_text(struct bp_reader *r, size_t col);
/* Skip (skip = 1) or parse again (0) the number column col of the current
 * table: a skipped column is split from the row but not parsed, and its
 * value reads NaN (the first pass of a two-pass program that needs a few
 * columns).  A malformed number there is found when it is parsed again.
 * Text columns stay text. */
void bp_reader_skip(struct bp_reader *r, size_t col, int skip);

/* Read the next data row.  BP_OK: a row is ready; BP_EOF: the table's end
 * line was read (and checked); anything else: an error. */
int bp_reader_row(struct bp_reader *r);
/* Like bp_reader_row(), but errors are fatal; returns 1 for a row, 0 at the
 * end of the table. */
int bp_reader_row_or_die(struct bp_reader *r);
/* The values of the row read last (NaN where missing, and in text columns).
 * The array may be modified by the caller; it is overwritten by the next
 * row. */
double *bp_reader_values(struct bp_reader *r);
/* The raw text of field col of the row read last (not NUL-terminated). */
const char *bp_reader_field(const struct bp_reader *r, size_t col,
                            size_t *len);
/* Data rows read so far in the current table. */
unsigned long bp_reader_nrows(const struct bp_reader *r);

/* With BP_READ_REWINDABLE: go back to the start of the current table, so
 * that its rows can be read again (the header stays as it is). */
int bp_reader_rewind_table(struct bp_reader *r);

/* ---- writer ---------------------------------------------------------- */

/* Write errors are fatal (the usual mode for programs). */
#define BP_WRITE_FATAL 1u

/* Open path ("-" or NULL: standard output). */
int bp_writer_open(struct bp_writer **w, const char *path, unsigned flags);
/* Like bp_writer_open() with BP_WRITE_FATAL; a failure is fatal. */
struct bp_writer *bp_writer_open_or_die(const char *path);
/* Flush, check for write errors and close (standard output is closed too,
 * so that a full disk is seen).  Returns BP_OK or BP_EIO. */
int bp_writer_close(struct bp_writer *w);

/* Start a table: first line, metadata lines, header row. */
int bp_writer_begin(struct bp_writer *w, const char *kind,
                    const struct bp_meta *meta, size_t ncols,
                    const char *const *names);
/* Append one field to the current row. */
void bp_writer_num(struct bp_writer *w, double v);
void bp_writer_text(struct bp_writer *w, const char *s);
/* End the current row (it must have as many fields as the header). */
int bp_writer_endrow(struct bp_writer *w);
/* A whole numeric row. */
int bp_writer_row(struct bp_writer *w, const double *v, size_t n);
/*
 * The same bytes as bp_writer_row(w, v, n), for a row computed from the
 * row r read last, whose first columns are r's columns in r's order: a
 * value still bit for bit the one r parsed is copied as r's own text
 * when that text is already exactly what bp_num_format() writes (no
 * leading zeros or '+', at most 6 integer digits, at most 9 decimals and
 * no trailing zero, or "NaN"), instead of being printed again.
 */
int bp_writer_row_from(struct bp_writer *w, const double *v, size_t n,
                       const struct bp_reader *r);
/* End the table with "# end N". */
int bp_writer_end(struct bp_writer *w);
/* The status of the writer: BP_OK or the first error. */
int bp_writer_status(const struct bp_writer *w);

#endif
