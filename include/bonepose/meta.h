/*
 * meta.h - the metadata lines of a stream table.
 *
 * A table's metadata is an ordered list of the "#" lines between its first
 * line ("# bonepose KIND VERSION", kept apart) and its header row.  Lines of
 * the form "# key: value" are addressable by key; any other "#" line is a
 * comment and is kept verbatim.  Programs pass every line through and
 * change only the keys they own.
 */
#ifndef BONEPOSE_META_H
#define BONEPOSE_META_H

#include <stddef.h>

#include "bonepose/strv.h"

#pragma GCC visibility push(default)

/*
 * The fields are private: read the lines with bp_meta_count(),
 * bp_meta_line() and bp_meta_key(), change them with the calls below.
 *
 * A change that runs out of memory leaves the lines as they were and is
 * kept: bp_meta_status() returns it from then on, and bp_writer_begin()
 * (stream.h) refuses to write such metadata ("out of memory"), so that a
 * program may make its changes without checking each one and still never
 * writes a table with a line missing.  The changes also return their
 * status, for a caller that wants it at once.
 */
struct bp_meta {
	size_t n_, cap_;  /* private: lines held, room */
	char **line_;     /* private: each without the newline, from '#' */
	int status_;      /* private: BP_OK, or the first failure kept */
};

void bp_meta_init(struct bp_meta *m);
void bp_meta_free(struct bp_meta *m);
/* Remove every line (the failure kept, if any, stays). */
void bp_meta_clear(struct bp_meta *m);
/* Make dst a copy of src (dst initialised), src's failure included. */
void bp_meta_copy(struct bp_meta *dst, const struct bp_meta *src);
/* BP_OK, or the first failure (BP_ENOMEM) of a change since
 * bp_meta_init(). */
int bp_meta_status(const struct bp_meta *m);

/* The number of lines, and line i (from 0; "# ...", without the newline),
 * NULL for i out of range.  The pointer lives until the list changes. */
size_t bp_meta_count(const struct bp_meta *m);
const char *bp_meta_line(const struct bp_meta *m, size_t i);
/* Line i as "# key: value": its key (*klen bytes, not terminated) and, in
 * *value (may be NULL), its value (blanks after the ':' skipped); NULL
 * for a comment line or i out of range. */
const char *bp_meta_key(const struct bp_meta *m, size_t i, size_t *klen,
                        const char **value);

/* Append a raw line (it must start with '#'; a newline in it is refused). */
int bp_meta_add_line(struct bp_meta *m, const char *line);
/* Append "# key: value". */
int bp_meta_add(struct bp_meta *m, const char *key, const char *value);
/* Replace the first "# key: ..." line, or append one. */
int bp_meta_set(struct bp_meta *m, const char *key, const char *value);
/* Replace (or append) "# key: w1 w2 ...": the words of w joined by
 * spaces.  BP_OK or BP_ENOMEM. */
int bp_meta_set_words(struct bp_meta *m, const char *key,
                      const struct bp_strv *w);
/* printf-style value, of any length (BP_ENOMEM, or BP_EINVAL for a
 * format vsnprintf() refuses). */
int bp_meta_setf(struct bp_meta *m, const char *key, const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 3, 4)))
#endif
	;
/* Remove every "# key: ..." line; returns how many. */
size_t bp_meta_remove(struct bp_meta *m, const char *key);
/* Remove every "# key: ..." line whose key starts with prefix
 * ("events."); returns how many. */
size_t bp_meta_remove_prefix(struct bp_meta *m, const char *prefix);
/* The value of the first "# key: ..." line, or NULL.  The pointer is into
 * the list and lives until the list changes. */
const char *bp_meta_get(const struct bp_meta *m, const char *key);
/* The index (bp_meta_line()) of the first "# key: ..." line, or -1. */
long bp_meta_find(const struct bp_meta *m, const char *key);

#pragma GCC visibility pop

#endif
