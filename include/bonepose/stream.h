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

#include "bonepose/error.h"
#include "bonepose/meta.h"
#include "bonepose/strv.h"

#pragma GCC visibility push(default)

#define BP_STREAM_VERSION 1
/* Limits that turn absurd input into a clear error. */
#define BP_STREAM_MAX_LINE (64L * 1024 * 1024)
#define BP_STREAM_MAX_COLS 65536

struct bp_reader;
struct bp_writer;

/* ---- reader ---------------------------------------------------------- */

#define BP_READ_REWINDABLE 1u

/* Open path ("-" or NULL: standard input).  BP_OK; otherwise *r is NULL and
 * err says why ("PATH: No such file or directory"). */
int bp_reader_open(struct bp_reader **r, const char *path, unsigned flags,
                   struct bp_error *err);
void bp_reader_close(struct bp_reader *r);

/* The name used in messages ("<stdin>" for standard input). */
const char *bp_reader_name(const struct bp_reader *r);
/* The line number (from 1) of the line read last. */
long bp_reader_line(const struct bp_reader *r);
/* The message of the last failure, located: "FILE:LINE: what is wrong"
 * ("FILE: what is wrong" before the first line); its line (0: none). */
const char *bp_reader_error(const struct bp_reader *r);
long bp_reader_error_line(const struct bp_reader *r);

/* Open path (NULL or "-": standard input), read its first table's header
 * and check that the table is of the given kind.  BP_OK with *r ready at
 * the first data row; otherwise *r is NULL and err holds "FILE:LINE: what
 * is wrong" (an empty stream is BP_EPARSE).  For the small data files
 * (patterns, subjects) that programs load whole. */
int bp_reader_open_kind(struct bp_reader **r, const char *path,
                        const char *kind, struct bp_error *err);

/* Read the next table's first line, metadata and header.  BP_OK: a table
 * is ready; BP_EOF: the stream ended cleanly; anything else: an error. */
int bp_reader_next_table(struct bp_reader *r);
/* Read tables up to the one of ordinal index (from 0), reading through the
 * rows of those before it.  BP_OK; BP_EOF when the stream has fewer tables
 * (bp_reader_table_index() is then that of its last); or an error. */
int bp_reader_goto_table(struct bp_reader *r, size_t index);

const char *bp_reader_kind(const struct bp_reader *r);
/* BP_OK if the current table is of the given kind; otherwise BP_EPARSE
 * and the error "expected a 'KIND' stream, got a 'K' stream", located at
 * the table's first line. */
int bp_reader_check_kind(struct bp_reader *r, const char *kind);
/* Ordinal of the current table in the stream, from 0. */
size_t bp_reader_table_index(const struct bp_reader *r);
const struct bp_meta *bp_reader_meta(const struct bp_reader *r);
/* The line number of the current table's header row. */
long bp_reader_header_line(const struct bp_reader *r);
/* The line number of the current table's first line ("# bonepose ..."). */
long bp_reader_table_line(const struct bp_reader *r);
/* The line number of the current table's first "# key: ..." metadata
 * line, or of the table's first line when it has none: where a message
 * about that metadata points. */
long bp_reader_meta_line(const struct bp_reader *r, const char *key);
size_t bp_reader_ncols(const struct bp_reader *r);
const char *bp_reader_colname(const struct bp_reader *r, size_t col);
/* Index of the column named name, or -1 (a binary search: columns are
 * indexed by name once per table). */
long bp_reader_find(const struct bp_reader *r, const char *name);
/* The indices of the columns names[0..n-1] into idx: BP_OK; BP_EPARSE
 * at the first one absent, "FILE:LINE: required column 'NAME' missing"
 * located at the header row. */
int bp_reader_require(const struct bp_reader *r, const char *const *names,
                      size_t n, size_t *idx, struct bp_error *err);
/* Column indices of NAME.x, NAME.y, NAME.z; BP_EINVAL if any is absent. */
int bp_reader_find_point(const struct bp_reader *r, const char *name,
                         long idx[3]);
/* Append to names the point names of the header (every NAME with NAME.x,
 * NAME.y and NAME.z columns), in the order of their .x columns: BP_OK or
 * BP_ENOMEM. */
int bp_reader_points(const struct bp_reader *r, struct bp_strv *names);

/* The trial number of the current table into *trial: its '# trial:'
 * metadata (an integer from 0 to 2^53, so that it survives a number
 * column of a stats stream; anything else is BP_EPARSE, located at the
 * metadata line), or else first + its ordinal in the stream. */
int bp_reader_trial(struct bp_reader *r, long first, long *trial);

/* Whether the column name of a table of kind holds text by the stream
 * format (bonepose-stream(5)): a stats table's label, an artifacts-table's
 * marker, a subject's point, segment and role.  Every other column holds
 * numbers. */
int bp_stream_text_column(const char *kind, const char *name);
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

/* Open path ("-" or NULL: standard output).  BP_OK; otherwise *w is NULL
 * and err says why.  The file is created if it does not exist; an
 * existing regular file is truncated only when the writer first writes to
 * it (or when it is closed or abandoned having written nothing), so that
 * until then the owner can still give the writer up with
 * bp_writer_discard() and leave the file as it was: a program that finds
 * its output to be one of its inputs. */
int bp_writer_open(struct bp_writer **w, const char *path,
                   struct bp_error *err);
/* The file descriptor w writes to (to tell, with fstat(), which file it
 * is); w keeps it. */
int bp_writer_fileno(const struct bp_writer *w);
/* Give w up and free it, writing nothing that it still holds: a file it
 * has not written to yet is left as it was (neither written nor
 * truncated); one it has written to is finished as by bp_writer_abandon(),
 * so that it reads as incomplete. */
void bp_writer_discard(struct bp_writer *w);
/* Flush, check for write errors and close.  Returns BP_OK, or BP_EIO with
 * err (may be NULL) saying "write error: REASON".  w is freed either way. */
int bp_writer_close(struct bp_writer *w, struct bp_error *err);

/* Call fn(w, ctx) once, at the writer's first failure (a write error, a
 * row of the wrong length), when the writer has already recorded it
 * (bp_writer_status(), bp_writer_error()).  The program tier uses it to
 * make write errors fatal at once; without a hook the writer stops writing
 * and keeps the status for bp_writer_close(). */
void bp_writer_on_error(struct bp_writer *w,
                        void (*fn)(struct bp_writer *w, void *ctx),
                        void *ctx);

/* Start a table: first line, metadata lines, header row. */
int bp_writer_begin(struct bp_writer *w, const char *kind,
                    const struct bp_meta *meta, size_t ncols,
                    const char *const *names);
/* Append one field to the current row. */
void bp_writer_num(struct bp_writer *w, double v);
void bp_writer_text(struct bp_writer *w, const char *s);
/* End the current row (it must have as many fields as the header, or the
 * writer fails with BP_EINVAL). */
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
/* The status of the writer: BP_OK or the first error, and its message. */
int bp_writer_status(const struct bp_writer *w);
const char *bp_writer_error(const struct bp_writer *w);

/*
 * The program writing w is failing part way through its output: write the
 * whole lines formatted so far, then an unterminated line saying so, which
 * every bonepose reader reports as a stream cut short (even when the
 * failure fell between two tables), and write nothing more.  What was
 * computed before the failure (complete tables, complete rows) is kept; a
 * partial output is never taken for a complete one.  Nothing is written
 * for a writer that has failed already or has written nothing.  The
 * program tier calls it at exit for every writer still open; the writer
 * must still be freed with bp_writer_close().
 */
void bp_writer_abandon(struct bp_writer *w);

#pragma GCC visibility pop

#endif
