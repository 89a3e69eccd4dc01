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

struct bp_meta {
	size_t n, cap;
	char **lines;   /* each without the newline, starting with '#' */
};

void bp_meta_init(struct bp_meta *m);
void bp_meta_free(struct bp_meta *m);
void bp_meta_clear(struct bp_meta *m);
/* Make dst a copy of src (dst initialised). */
void bp_meta_copy(struct bp_meta *dst, const struct bp_meta *src);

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
/* The value of the first "# key: ..." line, or NULL.  The pointer is into
 * the list and lives until the list changes. */
const char *bp_meta_get(const struct bp_meta *m, const char *key);
/* The index in m->lines of the first "# key: ..." line, or -1. */
long bp_meta_find(const struct bp_meta *m, const char *key);

#endif
