/*
 * strv.c - growable string vectors, list splitting and name selection
 * (see strv.h).
 */
#include "bonepose/error.h"
#include "bonepose/strv.h"

#include <fnmatch.h>
#include <stdlib.h>
#include <string.h>

void bp_strv_init(struct bp_strv *s)
{
	s->n = s->cap = 0;
	s->v = NULL;
}

void bp_strv_free(struct bp_strv *s)
{
	size_t i;
	for (i = 0; i < s->n; i++)
		free(s->v[i]);
	free(s->v);
	bp_strv_init(s);
}

/* Room for one more string and the terminating NULL. */
static int grow(struct bp_strv *s)
{
	char **nv;
	size_t cap;
	if (s->n + 2 <= s->cap)
		return BP_OK;
	cap = s->cap ? 2 * s->cap : 8;
	nv = realloc(s->v, cap * sizeof *nv);
	if (!nv)
		return BP_ENOMEM;
	s->v = nv;
	s->cap = cap;
	return BP_OK;
}

int bp_strv_pushn(struct bp_strv *s, const char *str, size_t len)
{
	char *c;
	if (grow(s) != BP_OK || !(c = malloc(len + 1)))
		return BP_ENOMEM;
	memcpy(c, str, len);
	c[len] = '\0';
	s->v[s->n++] = c;
	s->v[s->n] = NULL;
	return BP_OK;
}

int bp_strv_push(struct bp_strv *s, const char *str)
{
	return bp_strv_pushn(s, str, strlen(str));
}

long bp_strv_find(const struct bp_strv *s, const char *str)
{
	size_t i;
	for (i = 0; i < s->n; i++)
		if (strcmp(s->v[i], str) == 0)
			return (long)i;
	return -1;
}

int bp_strv_add_unique(struct bp_strv *s, const char *str)
{
	return bp_strv_find(s, str) >= 0 ? BP_OK : bp_strv_push(s, str);
}

int bp_strv_copy(struct bp_strv *dst, const struct bp_strv *src)
{
	size_t i;
	for (i = 0; i < src->n; i++)
		if (bp_strv_push(dst, src->v[i]) != BP_OK)
			return BP_ENOMEM;
	return BP_OK;
}

/* Undo the appends since n0. */
static int rollback(struct bp_strv *s, size_t n0, int st)
{
	while (s->n > n0)
		free(s->v[--s->n]);
	if (s->v)
		s->v[s->n] = NULL;
	return st;
}

int bp_strv_split_words(struct bp_strv *s, const char *value)
{
	size_t n0 = s->n;
	const char *p = value;
	if (!value)
		return BP_OK;
	for (;;) {
		const char *b;
		while (*p == ' ' || *p == '\t' || *p == ',')
			p++;
		if (!*p)
			return BP_OK;
		b = p;
		while (*p && *p != ' ' && *p != '\t' && *p != ',')
			p++;
		if (bp_strv_pushn(s, b, (size_t)(p - b)) != BP_OK)
			return rollback(s, n0, BP_ENOMEM);
	}
}

int bp_strv_split_list(struct bp_strv *s, const char *list)
{
	size_t n0 = s->n;
	const char *p = list;
	for (;;) {
		const char *b = p;
		while (*p && *p != ',')
			p++;
		if (p == b)
			return rollback(s, n0, BP_EPARSE);
		if (bp_strv_pushn(s, b, (size_t)(p - b)) != BP_OK)
			return rollback(s, n0, BP_ENOMEM);
		if (!*p)
			return BP_OK;
		p++;
	}
}

char *bp_strv_join(const struct bp_strv *s, const char *sep)
{
	size_t len = 1, i, ls = strlen(sep);
	char *out, *p;
	for (i = 0; i < s->n; i++)
		len += strlen(s->v[i]) + (i ? ls : 0);
	if (!(out = malloc(len)))
		return NULL;
	p = out;
	for (i = 0; i < s->n; i++) {
		size_t l = strlen(s->v[i]);
		if (i) {
			memcpy(p, sep, ls);
			p += ls;
		}
		memcpy(p, s->v[i], l);
		p += l;
	}
	*p = '\0';
	return out;
}

static int cmp_str(const void *a, const void *b)
{
	return strcmp(*(const char *const *)a, *(const char *const *)b);
}

const char *bp_names_dup(const char *const *w, size_t n, int *st)
{
	const char **s;
	const char *d = NULL;
	size_t i;
	if (st)
		*st = BP_OK;
	if (n < 2)
		return NULL;
	if (!(s = malloc(n * sizeof *s))) {
		if (st)
			*st = BP_ENOMEM;
		return NULL;
	}
	memcpy(s, w, n * sizeof *s);
	qsort(s, n, sizeof *s, cmp_str);
	for (i = 1; i < n && !d; i++)
		if (strcmp(s[i - 1], s[i]) == 0)
			d = s[i];
	free(s);
	return d;
}

long bp_name_index(const char *const *names, size_t n, const char *s)
{
	size_t i;
	for (i = 0; s && i < n; i++)
		if (strcmp(s, names[i]) == 0)
			return (long)i;
	return -1;
}

const char *bp_name_at(const char *const *names, size_t n, long i)
{
	return i >= 0 && (size_t)i < n ? names[i] : NULL;
}

int bp_select_parse(struct bp_select *s, const char *list)
{
	bp_strv_init(&s->pat);
	return bp_strv_split_list(&s->pat, list);
}

int bp_select_match(const struct bp_select *s, const char *name)
{
	size_t i;
	for (i = 0; i < s->pat.n; i++)
		if (fnmatch(s->pat.v[i], name, 0) == 0)
			return 1;
	return 0;
}

void bp_select_free(struct bp_select *s) { bp_strv_free(&s->pat); }

int bp_is_glob(const char *s) { return strpbrk(s, "*?[") != NULL; }
