/*
 * axes.c - signed axis permutations of axes.h (the converters' --axes).
 */
#include "bonepose/error.h"
#include "bonepose/strv.h"
#include "axes.h"

#include <ctype.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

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
	struct bp_strv items = BP_STRV_INIT;
	size_t i;
	int st;
	bp_strv_init(&r->from);
	bp_strv_init(&r->to);
	st = bp_strv_split_list(&items, list);
	for (i = 0; st == BP_OK && i < items.n; i++) {
		const char *w = items.v[i], *eq = strchr(w, '=');
		if (!eq || eq == w || !eq[1] || strchr(eq + 1, '=') ||
		    strchr(w, '\t'))
			st = BP_EPARSE;
		else if (bp_strv_pushn(&r->from, w, (size_t)(eq - w)) != BP_OK ||
		         bp_strv_push(&r->to, eq + 1) != BP_OK)
			st = BP_ENOMEM;
	}
	bp_strv_free(&items);
	if (st != BP_OK)
		bp_rename_free(r);
	return st;
}

const char *bp_rename_apply(const struct bp_rename *r, const char *name)
{
	long i = bp_strv_find(&r->from, name);
	return i >= 0 ? r->to.v[i] : name;
}

void bp_rename_free(struct bp_rename *r)
{
	bp_strv_free(&r->from);
	bp_strv_free(&r->to);
}
