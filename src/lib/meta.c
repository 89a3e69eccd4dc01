/*
 * meta.c - ordered metadata lines of a table (see meta.h).
 */
#include "bonepose/bonepose.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void bp_meta_init(struct bp_meta *m)
{
	m->n = m->cap = 0;
	m->lines = NULL;
}

void bp_meta_clear(struct bp_meta *m)
{
	size_t i;
	for (i = 0; i < m->n; i++)
		free(m->lines[i]);
	m->n = 0;
}

void bp_meta_free(struct bp_meta *m)
{
	bp_meta_clear(m);
	free(m->lines);
	bp_meta_init(m);
}

static int push(struct bp_meta *m, char *line)
{
	if (m->n == m->cap) {
		size_t cap = m->cap ? 2 * m->cap : 16;
		char **l = realloc(m->lines, cap * sizeof *l);
		if (!l) {
			free(line);
			return BP_ENOMEM;
		}
		m->lines = l;
		m->cap = cap;
	}
	m->lines[m->n++] = line;
	return BP_OK;
}

void bp_meta_copy(struct bp_meta *dst, const struct bp_meta *src)
{
	size_t i;
	bp_meta_clear(dst);
	for (i = 0; i < src->n; i++)
		bp_meta_add_line(dst, src->lines[i]);
}

int bp_meta_add_line(struct bp_meta *m, const char *line)
{
	char *c;
	if (line[0] != '#' || strpbrk(line, "\n\r"))
		return BP_EINVAL;
	c = strdup(line);
	if (!c)
		return BP_ENOMEM;
	return push(m, c);
}

static char *make_line(const char *key, const char *value)
{
	size_t n = strlen(key) + strlen(value) + 5;
	char *l = malloc(n), *p;
	if (!l)
		return NULL;
	snprintf(l, n, "# %s: %s", key, value);
	/* A value never breaks the line. */
	for (p = l; *p; p++)
		if (*p == '\n' || *p == '\r')
			*p = ' ';
	return l;
}

int bp_meta_add(struct bp_meta *m, const char *key, const char *value)
{
	char *l = make_line(key, value);
	if (!l)
		return BP_ENOMEM;
	return push(m, l);
}

/* Does line hold key?  Returns the value's start or NULL. */
static const char *match_key(const char *line, const char *key)
{
	size_t k = strlen(key);
	const char *p = line + 1;
	while (*p == ' ')
		p++;
	if (strncmp(p, key, k) != 0 || p[k] != ':')
		return NULL;
	p += k + 1;
	while (*p == ' ' || *p == '\t')
		p++;
	return p;
}

int bp_meta_set(struct bp_meta *m, const char *key, const char *value)
{
	size_t i;
	for (i = 0; i < m->n; i++) {
		if (match_key(m->lines[i], key)) {
			char *l = make_line(key, value);
			if (!l)
				return BP_ENOMEM;
			free(m->lines[i]);
			m->lines[i] = l;
			return BP_OK;
		}
	}
	return bp_meta_add(m, key, value);
}

int bp_meta_setf(struct bp_meta *m, const char *key, const char *fmt, ...)
{
	char buf[1024], *v = buf;
	va_list ap;
	int n, st;
	va_start(ap, fmt);
	n = vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	if (n < 0)
		return BP_EINVAL;
	/* a longer value (a long list given on the command line) whole, not
	 * cut at the buffer */
	if ((size_t)n >= sizeof buf) {
		if (!(v = malloc((size_t)n + 1)))
			return BP_ENOMEM;
		va_start(ap, fmt);
		vsnprintf(v, (size_t)n + 1, fmt, ap);
		va_end(ap);
	}
	st = bp_meta_set(m, key, v);
	if (v != buf)
		free(v);
	return st;
}

size_t bp_meta_remove(struct bp_meta *m, const char *key)
{
	size_t i, j = 0, removed = 0;
	for (i = 0; i < m->n; i++) {
		if (match_key(m->lines[i], key)) {
			free(m->lines[i]);
			removed++;
		} else {
			m->lines[j++] = m->lines[i];
		}
	}
	m->n = j;
	return removed;
}

const char *bp_meta_get(const struct bp_meta *m, const char *key)
{
	long i = bp_meta_find(m, key);
	return i < 0 ? NULL : match_key(m->lines[i], key);
}

long bp_meta_find(const struct bp_meta *m, const char *key)
{
	size_t i;
	for (i = 0; i < m->n; i++)
		if (match_key(m->lines[i], key))
			return (long)i;
	return -1;
}

int bp_meta_set_words(struct bp_meta *m, const char *key,
                      const struct bp_strv *w)
{
	char *v = bp_strv_join(w, " ");
	int st;
	if (!v)
		return BP_ENOMEM;
	st = bp_meta_set(m, key, v);
	free(v);
	return st;
}
