/*
 * axes.c - signed axis permutations of axes.h (the converters' --axes).
 */
#include "bonepose/bonepose.h"
#include "bonepose/axes.h"

#include <ctype.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

static char *bp_strdup_or_null(const char *s)
{
	size_t n = strlen(s) + 1;
	char *d = malloc(n);
	if (d)
		memcpy(d, s, n);
	return d;
}

void bp_axes_identity(struct bp_axes *a)
{
	int i;
	for (i = 0; i < 3; i++) {
		a->src[i] = i;
		a->sign[i] = 1;
	}
}

int bp_axes_is_identity(const struct bp_axes *a)
{
	int i;
	for (i = 0; i < 3; i++)
		if (a->src[i] != i || a->sign[i] != 1)
			return 0;
	return 1;
}

int bp_axes_parse(struct bp_axes *a, const char *s)
{
	int i, used[3] = {0, 0, 0}, det;
	for (i = 0; i < 3; i++) {
		int sign = 1, c;
		if (*s == '+' || *s == '-')
			sign = *s++ == '-' ? -1 : 1;
		c = toupper((unsigned char)*s);
		if (c < 'X' || c > 'Z')
			return BP_EPARSE;
		s++;
		if (used[c - 'X']++)
			return BP_EPARSE;
		a->src[i] = c - 'X';
		a->sign[i] = sign;
		if (i < 2 && *s++ != ',')
			return BP_EPARSE;
	}
	if (*s)
		return BP_EPARSE;
	/* Determinant of the signed permutation: parity times the signs. */
	det = a->sign[0] * a->sign[1] * a->sign[2];
	{
		int inv = 0, j;
		for (i = 0; i < 3; i++)
			for (j = i + 1; j < 3; j++)
				if (a->src[i] > a->src[j])
					inv++;
		if (inv % 2)
			det = -det;
	}
	return det > 0 ? BP_OK : BP_EINVAL;
}

void bp_axes_to_bp(const struct bp_axes *a, const double in[3], double out[3])
{
	int i;
	for (i = 0; i < 3; i++)
		out[i] = a->sign[i] * in[a->src[i]];
}

void bp_axes_from_bp(const struct bp_axes *a, const double in[3],
                     double out[3])
{
	int i;
	for (i = 0; i < 3; i++)
		out[a->src[i]] = a->sign[i] * in[i];
}

int bp_rename_parse(struct bp_rename *r, const char *list)
{
	char **w;
	size_t n = bp_list_split(list, &w), i;
	r->n = 0;
	r->from = r->to = NULL;
	if (n == 0)
		return BP_EPARSE;
	r->from = calloc(n, sizeof *r->from);
	r->to = calloc(n, sizeof *r->to);
	if (!r->from || !r->to)
		goto bad;
	for (i = 0; i < n; i++) {
		char *eq = strchr(w[i], '=');
		if (!eq || eq == w[i] || !eq[1] || strchr(eq + 1, '=') ||
		    strchr(w[i], '\t'))
			goto bad;
		*eq = '\0';
		r->from[i] = bp_strdup_or_null(w[i]);
		r->to[i] = bp_strdup_or_null(eq + 1);
		r->n = i + 1;
		if (!r->from[i] || !r->to[i])
			goto bad;
	}
	bp_words_free(w, n);
	return BP_OK;
bad:
	bp_words_free(w, n);
	bp_rename_free(r);
	return BP_EPARSE;
}

const char *bp_rename_apply(const struct bp_rename *r, const char *name)
{
	size_t i;
	for (i = 0; i < r->n; i++)
		if (strcmp(r->from[i], name) == 0)
			return r->to[i];
	return name;
}

void bp_rename_free(struct bp_rename *r)
{
	size_t i;
	for (i = 0; i < r->n; i++) {
		free(r->from[i]);
		free(r->to[i]);
	}
	free(r->from);
	free(r->to);
	r->n = 0;
	r->from = r->to = NULL;
}
