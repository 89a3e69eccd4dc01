/*
 * events.c - the events of a trial and their metadata lines (events.h):
 * slugs of sides and labels, a growable list, its sorted order, and the
 * "# events.SIDE.LABEL: T1 T2 ..." lines read and written.
 */
#include "bonepose/error.h"
#include "bonepose/meta.h"
#include "bonepose/num.h"
#include "events.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void bp_events_init(struct bp_events *e)
{
	e->n = e->cap = 0;
	e->v = NULL;
}

void bp_events_free(struct bp_events *e)
{
	free(e->v);
	bp_events_init(e);
}

static int slug_char(unsigned char c)
{
	return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' ||
	       c == '_';
}

/* The slug of src into dst (n bytes, may be 0 with dst NULL: only
 * counted); returns the length of the whole slug, and *cut its length in
 * dst. */
static size_t slug(char *dst, size_t n, const char *src, size_t *cut)
{
	size_t k = 0, kept = 0;
	int sep = 0;
	for (; src && *src; src++) {
		unsigned char c = (unsigned char)*src;
		if (c >= 'A' && c <= 'Z')
			c = (unsigned char)(c - 'A' + 'a');
		if (!slug_char(c)) {
			sep = 1;
			continue;
		}
		/* A run of other characters becomes one '-', but not before
		 * the first kept character. */
		if (sep && k > 0) {
			if (k + 1 < n)
				dst[k] = '-';
			k++;
		}
		sep = 0;
		if (k + 1 < n) {
			dst[k] = (char)c;
			kept = k + 1;
		}
		k++;
	}
	/* Never ending in '-' (only a cut can leave one). */
	while (kept > 0 && dst[kept - 1] == '-')
		kept--;
	if (n)
		dst[kept] = '\0';
	*cut = kept;
	return k;
}

size_t bp_event_slug(char *dst, size_t n, const char *src)
{
	size_t cut;
	if (!dst || n == 0)
		return 0;
	slug(dst, n, src, &cut);
	return cut;
}

size_t bp_event_slug_len(const char *src)
{
	size_t cut;
	return slug(NULL, 0, src, &cut);
}

int bp_events_add(struct bp_events *e, const char *side, const char *label,
                  double t)
{
	struct bp_event ev;
	if (!isfinite(t) ||
	    bp_event_slug(ev.side, sizeof ev.side, side) == 0 ||
	    bp_event_slug(ev.label, sizeof ev.label, label) == 0)
		return BP_EINVAL;
	if (bp_event_slug_len(side) >= sizeof ev.side ||
	    bp_event_slug_len(label) >= sizeof ev.label)
		return BP_ERANGE;
	ev.time = t;
	if (e->n == e->cap) {
		size_t nc = e->cap ? 2 * e->cap : 16;
		struct bp_event *v = realloc(e->v, nc * sizeof *v);
		if (!v)
			return BP_ENOMEM;
		e->v = v;
		e->cap = nc;
	}
	e->v[e->n++] = ev;
	return BP_OK;
}

int bp_events_add_unique(struct bp_events *e, const char *side,
                         const char *label, double t, double tol,
                         int *added)
{
	char sd[BP_EVENT_SIDE_MAX], lb[BP_EVENT_LABEL_MAX];
	size_t i;
	*added = 0;
	if (!isfinite(t) || bp_event_slug(sd, sizeof sd, side) == 0 ||
	    bp_event_slug(lb, sizeof lb, label) == 0)
		return BP_EINVAL;
	for (i = 0; i < e->n; i++)
		if (strcmp(e->v[i].side, sd) == 0 && strcmp(e->v[i].label, lb) == 0 &&
		    fabs(e->v[i].time - t) <= tol)
			return BP_OK;
	*added = 1;
	return bp_events_add(e, side, label, t);
}

static int cmp_event(const void *a, const void *b)
{
	const struct bp_event *x = a, *y = b;
	int c = strcmp(x->side, y->side);
	if (!c)
		c = strcmp(x->label, y->label);
	if (!c)
		c = (x->time > y->time) - (x->time < y->time);
	return c;
}

void bp_events_sort(struct bp_events *e)
{
	if (e->n > 1)
		qsort(e->v, e->n, sizeof *e->v, cmp_event);
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

size_t bp_events_times(const struct bp_events *e, const char *side,
                       const char *label, double *t, size_t cap)
{
	size_t i, k = 0;
	for (i = 0; i < e->n; i++)
		if (strcmp(e->v[i].side, side) == 0 &&
		    strcmp(e->v[i].label, label) == 0) {
			if (k < cap && t)
				t[k] = e->v[i].time;
			k++;
		}
	if (t && cap)
		qsort(t, k < cap ? k : cap, sizeof *t, cmp_double);
	return k;
}

int bp_events_from_meta(struct bp_events *e, const struct bp_meta *m,
                        struct bp_error *err)
{
	size_t i;
	for (i = 0; i < bp_meta_count(m); i++) {
		const char *value, *key;
		size_t klen;
		char kbuf[BP_EVENT_SIDE_MAX + BP_EVENT_LABEL_MAX + 16];
		char side[BP_EVENT_SIDE_MAX], label[BP_EVENT_LABEL_MAX];
		const char *s, *dot;
		key = bp_meta_key(m, i, &klen, &value);
		if (!key || klen < strlen(BP_EVENTS_PREFIX) ||
		    strncmp(key, BP_EVENTS_PREFIX, strlen(BP_EVENTS_PREFIX)) != 0)
			continue;
		if (klen >= sizeof kbuf) {
			/* Never cut: a side or label too long for an event. */
			return bp_error_set(err, BP_ERANGE, "metadata '%.60s...': "
			                    "a key of %zu characters, longer than "
			                    "an event's side and label can be (%d "
			                    "each)", key, klen, BP_EVENT_LABEL_MAX - 1);
		}
		memcpy(kbuf, key, klen);
		kbuf[klen] = '\0';
		s = kbuf + strlen(BP_EVENTS_PREFIX);
		dot = strchr(s, '.');
		if (!dot || dot == s || !dot[1])
			return bp_error_set(err, BP_EPARSE, "metadata '%s': "
			                    "expected 'events.SIDE.LABEL'", kbuf);
		if ((size_t)(dot - s) >= sizeof side ||
		    strlen(dot + 1) >= sizeof label)
			return bp_error_set(err, BP_ERANGE, "metadata '%.60s...': "
			                    "its %s has more than %d characters",
			                    kbuf, (size_t)(dot - s) >= sizeof side ?
			                    "side" : "label",
			                    (size_t)(dot - s) >= sizeof side ?
			                    BP_EVENT_SIDE_MAX - 1 :
			                    BP_EVENT_LABEL_MAX - 1);
		memcpy(side, s, (size_t)(dot - s));
		side[dot - s] = '\0';
		strcpy(label, dot + 1);
		for (;;) {
			double t;
			size_t len;
			int st;
			while (*value == ' ' || *value == '\t' || *value == ',')
				value++;
			if (!*value)
				break;
			len = strcspn(value, " \t,");
			st = bp_num_parse(value, len, &t);
			if (st != BP_OK || !isfinite(t))
				return bp_error_set(err, BP_EPARSE, "metadata '%s': "
				                    "'%.*s' is not a time in seconds",
				                    kbuf, (int)(len > 40 ? 40 : len),
				                    value);
			st = bp_events_add(e, side, label, t);
			if (st == BP_ENOMEM)
				return bp_error_set(err, st, "out of memory");
			if (st != BP_OK)
				return bp_error_set(err, BP_EPARSE, "metadata '%s': "
				                    "invalid side or label", kbuf);
			value += len;
		}
	}
	return BP_OK;
}

size_t bp_events_remove_meta(struct bp_meta *m)
{
	return bp_meta_remove_prefix(m, BP_EVENTS_PREFIX);
}

int bp_events_to_meta(const struct bp_events *e, struct bp_meta *m)
{
	struct bp_events s;
	size_t i = 0, j;
	int st = BP_OK;
	bp_events_init(&s);
	if (e->n) {
		s.v = malloc(e->n * sizeof *s.v);
		if (!s.v)
			return BP_ENOMEM;
		memcpy(s.v, e->v, e->n * sizeof *s.v);
		s.n = s.cap = e->n;
		bp_events_sort(&s);
	}
	while (i < s.n && st == BP_OK) {
		char key[BP_EVENT_SIDE_MAX + BP_EVENT_LABEL_MAX + 16];
		size_t len = 0, cap = 64;
		char *val = malloc(cap);
		if (!val) {
			st = BP_ENOMEM;
			break;
		}
		val[0] = '\0';
		for (j = i; j < s.n && strcmp(s.v[j].side, s.v[i].side) == 0 &&
		            strcmp(s.v[j].label, s.v[i].label) == 0;
		     j++) {
			char num[BP_NUM_BUFSIZE + 1];
			size_t k = bp_num_format_z(num, s.v[j].time);
			if (len + k + 2 > cap) {
				char *nv;
				cap = 2 * (len + k + 2);
				nv = realloc(val, cap);
				if (!nv) {
					st = BP_ENOMEM;
					break;
				}
				val = nv;
			}
			if (len)
				val[len++] = ' ';
			memcpy(val + len, num, k + 1);
			len += k;
		}
		snprintf(key, sizeof key, "%s%s.%s", BP_EVENTS_PREFIX, s.v[i].side,
		         s.v[i].label);
		if (st == BP_OK)
			st = bp_meta_set(m, key, val);
		free(val);
		i = j;
	}
	bp_events_free(&s);
	return st;
}

/* ---- the laboratories' labels ---------------------------------------- */

void bp_event_map_init(struct bp_event_map *m)
{
	m->n = m->cap = 0;
	m->v = NULL;
	m->builtin = 1;
}

void bp_event_map_free(struct bp_event_map *m)
{
	size_t i;
	for (i = 0; i < m->n; i++) {
		free(m->v[i].label);
		free(m->v[i].side);
		free(m->v[i].kind);
	}
	free(m->v);
	bp_event_map_init(m);
}

/* The letters and digits of s, lower case, into dst (n bytes); its whole
 * length (dst holds it when that is below n). */
static size_t compact(char *dst, size_t n, const char *s)
{
	size_t k = 0;
	for (; s && *s; s++) {
		unsigned char c = (unsigned char)*s;
		if (c >= 'A' && c <= 'Z')
			c = (unsigned char)(c - 'A' + 'a');
		if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9')))
			continue;
		if (k + 1 < n)
			dst[k] = (char)c;
		k++;
	}
	if (n)
		dst[k < n ? k : n - 1] = '\0';
	return k;
}

static char *dup_n(const char *s, size_t n)
{
	char *d = malloc(n + 1);
	if (d) {
		memcpy(d, s, n);
		d[n] = '\0';
	}
	return d;
}

/* One item LABEL=SIDE.KIND or LABEL=KIND (len bytes at it). */
static int map_item(struct bp_event_map *m, const char *it, size_t len,
                    struct bp_error *err)
{
	const char *eq = memchr(it, '=', len), *dot;
	char lab[BP_EVENT_LABEL_MAX], *l, *sd = NULL, *kd = NULL;
	size_t i, ll, sl, kl;
	if (len == 4 && memcmp(it, "none", 4) == 0) {
		m->builtin = 0;
		return BP_OK;
	}
	if (!eq)
		return bp_error_set(err, BP_EINVAL, "--event-map: '%.*s' is not "
		                    "LABEL=SIDE.KIND, LABEL=KIND or none",
		                    (int)(len > 80 ? 80 : len), it);
	l = dup_n(it, (size_t)(eq - it));
	if (!l)
		return bp_error_set(err, BP_ENOMEM, "out of memory");
	ll = compact(lab, sizeof lab, l);
	free(l);
	if (ll == 0 || ll >= sizeof lab)
		return bp_error_set(err, BP_EINVAL, "--event-map: '%.*s': the "
		                    "label %s", (int)(len > 80 ? 80 : len), it,
		                    ll ? "is too long" : "has no letter or digit");
	dot = memchr(eq + 1, '.', len - (size_t)(eq + 1 - it));
	sl = dot ? (size_t)(dot - eq - 1) : 0;
	kl = dot ? len - (size_t)(dot + 1 - it) : len - (size_t)(eq + 1 - it);
	if ((dot && !(sd = dup_n(eq + 1, sl))) ||
	    !(kd = dup_n(dot ? dot + 1 : eq + 1, kl))) {
		free(sd);
		return bp_error_set(err, BP_ENOMEM, "out of memory");
	}
	if ((sd && (bp_event_slug_len(sd) == 0 ||
	            bp_event_slug_len(sd) >= BP_EVENT_SIDE_MAX)) ||
	    bp_event_slug_len(kd) == 0 ||
	    bp_event_slug_len(kd) >= BP_EVENT_LABEL_MAX) {
		free(sd);
		free(kd);
		return bp_error_set(err, BP_EINVAL, "--event-map: '%.*s': the "
		                    "side and kind after '=' must have letters or "
		                    "digits (SIDE.KIND or KIND)",
		                    (int)(len > 80 ? 80 : len), it);
	}
	{
		/* As slugs: "Foot Strike" is foot-strike. */
		char b[BP_EVENT_LABEL_MAX];
		bp_event_slug(b, sizeof b, kd);
		strcpy(kd, b);
		if (sd) {
			bp_event_slug(b, sizeof b, sd);
			strcpy(sd, b);
		}
	}
	for (i = 0; i < m->n && strcmp(m->v[i].label, lab) != 0; i++)
		;
	if (i == m->n) {
		if (m->n == m->cap) {
			size_t nc = m->cap ? 2 * m->cap : 8;
			struct bp_event_rule *v = realloc(m->v, nc * sizeof *v);
			if (!v) {
				free(sd);
				free(kd);
				return bp_error_set(err, BP_ENOMEM, "out of memory");
			}
			m->v = v;
			m->cap = nc;
		}
		if (!(m->v[i].label = dup_n(lab, ll))) {
			free(sd);
			free(kd);
			return bp_error_set(err, BP_ENOMEM, "out of memory");
		}
		m->n++;
	} else {
		free(m->v[i].side);
		free(m->v[i].kind);
	}
	m->v[i].side = sd;
	m->v[i].kind = kd;
	return BP_OK;
}

int bp_event_map_parse(struct bp_event_map *m, const char *spec,
                       struct bp_error *err)
{
	const char *p = spec;
	for (;;) {
		size_t len = strcspn(p, ",");
		int st = map_item(m, p, len, err);
		if (st != BP_OK)
			return st;
		if (!p[len])
			return BP_OK;
		p += len + 1;
	}
}

/* The built-in kinds: what a label's letters (after its side) name. */
static const char *builtin_kind(const char *w)
{
	static const char *const strike[] = {
	        "footstrike", "heelstrike", "footcontact", "heelcontact",
	        "initialcontact", "hs", "fs", "hc", "ic", "fc", NULL};
	static const char *const off[] = {"footoff", "toeoff", "fo", "to",
	                                  NULL};
	size_t i;
	for (i = 0; strike[i]; i++)
		if (strcmp(w, strike[i]) == 0)
			return "foot-strike";
	for (i = 0; off[i]; i++)
		if (strcmp(w, off[i]) == 0)
			return "foot-off";
	return NULL;
}

/* The built-in rules on the letters w of a label (raw: the label as
 * written): the kind, and *side "right", "left" or NULL (none in the
 * label). */
static const char *builtin_rule(const char *w, const char *raw,
                                const char **side)
{
	static const char *const names[2][2] = {{"right", "r"}, {"left", "l"}};
	size_t n = strlen(w), i, k;
	const char *kind;
	*side = NULL;
	if ((kind = builtin_kind(w)))
		return kind;
	for (i = 0; i < 2; i++)
		for (k = 0; k < 2; k++) {
			size_t sl = strlen(names[i][k]);
			if (n > sl && strncmp(w, names[i][k], sl) == 0 &&
			    (kind = builtin_kind(w + sl))) {
				*side = names[i][0];
				return kind;
			}
		}
	for (i = 0; i < 2; i++) {
		size_t sl = strlen(names[i][0]);
		char rest[BP_EVENT_LABEL_MAX];
		if (n > sl && n < sizeof rest &&
		    strcmp(w + n - sl, names[i][0]) == 0) {
			memcpy(rest, w, n - sl);
			rest[n - sl] = '\0';
			if ((kind = builtin_kind(rest))) {
				*side = names[i][0];
				return kind;
			}
		}
	}
	/* R or L after a separator at the end: "HS_R", "FO L". */
	{
		size_t r = strlen(raw);
		while (r > 0 && (raw[r - 1] == ' ' || raw[r - 1] == '\t'))
			r--;
		if (r >= 3 && !isalnum((unsigned char)raw[r - 2]) &&
		    (raw[r - 1] == 'R' || raw[r - 1] == 'r' || raw[r - 1] == 'L' ||
		     raw[r - 1] == 'l') && n > 1 && n < BP_EVENT_LABEL_MAX) {
			char rest[BP_EVENT_LABEL_MAX];
			memcpy(rest, w, n - 1);
			rest[n - 1] = '\0';
			if ((kind = builtin_kind(rest))) {
				*side = raw[r - 1] == 'R' || raw[r - 1] == 'r' ? "right"
				                                              : "left";
				return kind;
			}
		}
	}
	return NULL;
}

int bp_event_map_apply(const struct bp_event_map *m, const char *ctx,
                       const char *label, char *side, char *kind)
{
	char w[BP_EVENT_LABEL_MAX];
	const char *ks = NULL, *ls = NULL;
	int how = BP_EVENT_KEPT;
	size_t i;
	if (bp_event_slug_len(ctx) >= BP_EVENT_SIDE_MAX ||
	    bp_event_slug_len(label) >= BP_EVENT_LABEL_MAX ||
	    compact(w, sizeof w, label) >= sizeof w)
		return -1;
	if (bp_event_slug(side, BP_EVENT_SIDE_MAX, ctx) == 0)
		strcpy(side, "general");
	if (bp_event_slug(kind, BP_EVENT_LABEL_MAX, label) == 0)
		strcpy(kind, "event");
	for (i = 0; i < m->n; i++)
		if (strcmp(m->v[i].label, w) == 0) {
			ks = m->v[i].kind;
			ls = m->v[i].side;
			how = BP_EVENT_USER;
			break;
		}
	if (how == BP_EVENT_KEPT && m->builtin && w[0] &&
	    (ks = builtin_rule(w, label, &ls)) != NULL)
		how = BP_EVENT_BUILTIN;
	if (how == BP_EVENT_KEPT)
		return how;
	if (how == BP_EVENT_BUILTIN && ls &&
	    (strcmp(side, "left") == 0 || strcmp(side, "right") == 0) &&
	    strcmp(side, ls) != 0)
		return BP_EVENT_CONFLICT;
	if (ls)
		strcpy(side, ls);
	else if (how == BP_EVENT_USER && strcmp(side, "left") != 0 &&
	         strcmp(side, "right") != 0)
		strcpy(side, "general");
	strcpy(kind, ks);
	return how;
}
