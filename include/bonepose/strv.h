/*
 * strv.h - a growable vector of strings, for every list of names that
 * bonepose builds (points of a header, cluster markers, landmarks,
 * components), and the two list syntaxes of the interfaces: the
 * space-separated words of a metadata value ("# landmarks: FH LE ME") and
 * the comma-separated items of an option ("ATH*,LTH3").
 *
 * A vector owns its strings.  v[n] is NULL, so v can be passed where a
 * NULL-terminated array is expected.  Functions that can run out of memory
 * return BP_ENOMEM and leave the vector as it was.
 */
#ifndef BONEPOSE_STRV_H
#define BONEPOSE_STRV_H

#include <stddef.h>

#pragma GCC visibility push(default)

struct bp_strv {
	size_t n;    /* strings held */
	size_t cap;  /* room for this many before growing (and the NULL) */
	char **v;    /* v[0..n-1], each malloc'd; v[n] == NULL; NULL while
	                empty and never grown */
};

#define BP_STRV_INIT {0, 0, NULL}

void bp_strv_init(struct bp_strv *s);
/* Free the strings and the array; the vector is empty again. */
void bp_strv_free(struct bp_strv *s);

/* Append a copy of str (of its first len bytes): BP_OK or BP_ENOMEM. */
int bp_strv_push(struct bp_strv *s, const char *str);
int bp_strv_pushn(struct bp_strv *s, const char *str, size_t len);
/* Append a copy of str unless the vector holds it already. */
int bp_strv_add_unique(struct bp_strv *s, const char *str);
/* The index of the first string equal to str, or -1. */
long bp_strv_find(const struct bp_strv *s, const char *str);
/* Make dst (initialised) a copy of src. */
int bp_strv_copy(struct bp_strv *dst, const struct bp_strv *src);

/* Append the words of a metadata value: items separated by spaces, TABs
 * or commas (none is an empty list).  value NULL appends nothing. */
int bp_strv_split_words(struct bp_strv *s, const char *value);
/* Append the items of a comma-separated list.  An empty item ("a,,b", a
 * leading or trailing comma, "") is BP_EPARSE and appends nothing. */
int bp_strv_split_list(struct bp_strv *s, const char *list);
/* The strings joined by sep, malloc'd ("" for none), or NULL when out of
 * memory. */
char *bp_strv_join(const struct bp_strv *s, const char *sep);

/* A string that appears twice among w[0], ..., w[n - 1] (the smallest
 * such, in strcmp order), or NULL; *st (may be NULL) is BP_OK or
 * BP_ENOMEM.  Sorting: a million names are checked in n log n. */
const char *bp_names_dup(const char *const *w, size_t n, int *st);

/* The names of a fixed set (methods, models): the index of s among the n
 * names, or -1 (s NULL included); and names[i], or NULL when i is not a
 * valid index. */
long bp_name_index(const char *const *names, size_t n, const char *s);
const char *bp_name_at(const char *const *names, size_t n, long i);

/*
 * Name selection: a comma-separated list of names or glob patterns
 * (fnmatch(3): "ATH*,LTH3").
 */
struct bp_select {
	struct bp_strv pat;
};
/* BP_OK; BP_EPARSE for an empty list or item; BP_ENOMEM. */
int bp_select_parse(struct bp_select *s, const char *list);
/* 1 if name matches any pattern. */
int bp_select_match(const struct bp_select *s, const char *name);
void bp_select_free(struct bp_select *s);
/* 1 if s has glob characters (*, ?, [). */
int bp_is_glob(const char *s);

#pragma GCC visibility pop

#endif
