/*
 * meta.c - ordered metadata lines of a table (see meta.h), and the first
 * allocation failure of their changes, kept for the writer to refuse.
 */
#include "bonepose/error.h"
#include "bonepose/meta.h"
#include "bonepose/strv.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void bp_meta_init(struct bp_meta *m)
{
	m->n_ = m->cap_ = 0;
	m->line_ = NULL;
	m->status_ = BP_OK;
}

void bp_meta_clear(struct bp_meta *m)
{
	size_t i;
	for (i = 0; i < m->n_; i++)
		free(m->line_[i]);
	m->n_ = 0;
}

void bp_meta_free(struct bp_meta *m)
{
	bp_meta_clear(m);
	free(m->line_);
	bp_meta_init(m);
}

int bp_meta_status(const struct bp_meta *m)
{
	return m->status_;
}

/* The status of a change, the first failure kept. */
static int keep(struct bp_meta *m, int status)
{
	if (status == BP_ENOMEM && m->status_ == BP_OK)
		m->status_ = status;
	return status;
}

static int push(struct bp_meta *m, char *line)
{
	if (!line)
		return keep(m, BP_ENOMEM);
	if (m->n_ == m->cap_) {
		size_t cap = m->cap_ ? 2 * m->cap_ : 16;
		char **l = realloc(m->line_, cap * sizeof *l);
		if (!l) {
			free(line);
			return keep(m, BP_ENOMEM);
		}
		m->line_ = l;
		m->cap_ = cap;
	}
	m->line_[m->n_++] = line;
	return BP_OK;
}

void bp_meta_copy(struct bp_meta *dst, const struct bp_meta *src)
{
	size_t i;
	bp_meta_clear(dst);
	keep(dst, src->status_);
	for (i = 0; i < src->n_; i++)
		bp_meta_add_line(dst, src->line_[i]);
}

int bp_meta_add_line(struct bp_meta *m, const char *line)
{
	if (line[0] != '#' || strpbrk(line, "\n\r"))
		return BP_EINVAL;
	return push(m, strdup(line));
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
	return push(m, make_line(key, value));
}

/* The key of line ("# key: value", blanks after '#'), its length in
 * *klen, its value in *value; NULL for a comment line. */
static const char *line_key(const char *line, size_t *klen,
                            const char **value)
{
	const char *p = line + 1, *colon;
	while (*p == ' ')
		p++;
	if (!(colon = strchr(p, ':')))
		return NULL;
	*klen = (size_t)(colon - p);
	if (value) {
		for (colon++; *colon == ' ' || *colon == '\t'; colon++)
			;
		*value = colon;
	}
	return p;
}

/* Does line hold key?  Returns the value's start or NULL. */
static const char *match_key(const char *line, const char *key)
{
	size_t k, klen;
	const char *v, *p = line_key(line, &klen, &v);
	k = strlen(key);
	return p && klen == k && strncmp(p, key, k) == 0 ? v : NULL;
}

size_t bp_meta_count(const struct bp_meta *m)
{
	return m->n_;
}

const char *bp_meta_line(const struct bp_meta *m, size_t i)
{
	return i < m->n_ ? m->line_[i] : NULL;
}

const char *bp_meta_key(const struct bp_meta *m, size_t i, size_t *klen,
                        const char **value)
{
	return i < m->n_ ? line_key(m->line_[i], klen, value) : NULL;
}

int bp_meta_set(struct bp_meta *m, const char *key, const char *value)
{
	size_t i;
	for (i = 0; i < m->n_; i++) {
		if (match_key(m->line_[i], key)) {
			char *l = make_line(key, value);
			if (!l)
				return keep(m, BP_ENOMEM);
			free(m->line_[i]);
			m->line_[i] = l;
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
			return keep(m, BP_ENOMEM);
		va_start(ap, fmt);
		vsnprintf(v, (size_t)n + 1, fmt, ap);
		va_end(ap);
	}
	st = bp_meta_set(m, key, v);
	if (v != buf)
		free(v);
	return st;
}

/* Remove the lines whose key is key (prefix 0) or starts with it. */
static size_t remove_keys(struct bp_meta *m, const char *key, int prefix)
{
	size_t i, j = 0, removed = 0, k = strlen(key), klen;
	for (i = 0; i < m->n_; i++) {
		const char *p = line_key(m->line_[i], &klen, NULL);
		if (p && (prefix ? klen >= k : klen == k) &&
		    strncmp(p, key, k) == 0) {
			free(m->line_[i]);
			removed++;
		} else {
			m->line_[j++] = m->line_[i];
		}
	}
	m->n_ = j;
	return removed;
}

size_t bp_meta_remove(struct bp_meta *m, const char *key)
{
	return remove_keys(m, key, 0);
}

size_t bp_meta_remove_prefix(struct bp_meta *m, const char *prefix)
{
	return remove_keys(m, prefix, 1);
}

const char *bp_meta_get(const struct bp_meta *m, const char *key)
{
	long i = bp_meta_find(m, key);
	return i < 0 ? NULL : match_key(m->line_[i], key);
}

long bp_meta_find(const struct bp_meta *m, const char *key)
{
	size_t i;
	for (i = 0; i < m->n_; i++)
		if (match_key(m->line_[i], key))
			return (long)i;
	return -1;
}

int bp_meta_set_words(struct bp_meta *m, const char *key,
                      const struct bp_strv *w)
{
	char *v = bp_strv_join(w, " ");
	int st;
	if (!v)
		return keep(m, BP_ENOMEM);
	st = bp_meta_set(m, key, v);
	free(v);
	return st;
}
