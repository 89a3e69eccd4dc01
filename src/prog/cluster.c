/*
 * cluster.c - the markers of a cluster and the landmarks of a segment, as
 * an option, the metadata or a program's default name them (program-
 * support tier: see bpprog.h).  The one reading of such lists, shared by
 * poseest, chainest and gapfill, and written once in bonepose(7),
 * CLUSTERS AND LANDMARKS.
 */
#include "bpprog.h"
#include "bonepose/error.h"
#include "bonepose/stream.h"
#include "bonepose/strv.h"
#include "bonepose/meta.h"

#include <stdio.h>
#include <string.h>

/* A metadata value of r's current table, or else of the static s. */
static const char *meta_either(const struct bp_reader *r,
                               const struct bp_static *s, const char *key)
{
	const char *v = bp_meta_get(bp_reader_meta(r), key);
	return v || !s ? v : bp_meta_get(&s->meta, key);
}

/* The metadata list that the one name of a list names: '# cluster.NAME:',
 * else '# segment.NAME:'; its key into key (len bytes), or NULL. */
static const char *named_list(const struct bp_reader *r,
                              const struct bp_static *s, const char *name,
                              char *key, size_t len)
{
	const char *v;
	snprintf(key, len, "cluster.%s", name);
	if ((v = meta_either(r, s, key)) != NULL)
		return v;
	snprintf(key, len, "segment.%s", name);
	return meta_either(r, s, key);
}

/* Append to out the points of pts that the glob it matches; returns how
 * many it matched.  An invalid pattern is a usage error naming opt. */
static size_t add_matches_or_die(const char *it, const char *opt,
                          const struct bp_strv *pts, struct bp_strv *out)
{
	struct bp_select sel;
	size_t j, n = 0;
	if (bp_select_parse(&sel, it) != BP_OK)
		bp_fatal_usage("%s: invalid pattern '%s'", opt, it);
	for (j = 0; j < pts->n; j++)
		if (bp_select_match(&sel, pts->v[j])) {
			bp_nomem_or_die(bp_strv_add_unique(out, pts->v[j]));
			n++;
		}
	bp_select_free(&sel);
	return n;
}

size_t bp_cluster_or_die(const struct bp_reader *r, const struct bp_static *s,
                         const char *list, const char *opt, const char *what,
                         const char *from, struct bp_strv *out)
{
	struct bp_strv items = BP_STRV_INIT, pts = BP_STRV_INIT;
	const char *file = bp_reader_name(r), *v = NULL;
	long line = bp_reader_line(r);
	char key[300], given[512];
	size_t i;
	if (!from) {
		snprintf(given, sizeof given, "%s %s", opt, list);
		from = given;
	}
	if (bp_strv_split_list(&items, list) != BP_OK)
		bp_fatal_usage("%s: invalid list '%s'", opt, list);
	if (items.n == 1 && !bp_is_glob(items.v[0]) &&
	    (v = named_list(r, s, items.v[0], key, sizeof key)) != NULL) {
		bp_strv_free(&items);
		bp_nomem_or_die(bp_strv_split_words(&items, v));
		if (items.n == 0)
			bp_fatal_at(file, bp_reader_meta_line(r, key), "metadata '%s' names "
			            "no markers", key);
	}
	bp_reader_points_or_die(r, &pts);
	for (i = 0; i < items.n; i++) {
		const char *it = items.v[i];
		if (bp_is_glob(it)) {
			if (add_matches_or_die(it, opt, &pts, out) == 0 && from == given)
				bp_fatal_at(file, line, "%s pattern '%s' matches no "
				            "point of the stream", what, it);
		} else if (bp_strv_find(&pts, it) >= 0) {
			bp_nomem_or_die(bp_strv_add_unique(out, it));
		} else if (items.n == 1 && !v) {
			bp_fatal_at(file, line, "%s marker '%s' is not in the stream, "
			            "nor a '# cluster.%s:' or '# segment.%s:' list of "
			            "its metadata (from %s)", what, it, it, it, from);
		} else {
			bp_fatal_at(file, line, "%s marker '%s' is not in the stream "
			            "(from %s)", what, it, from);
		}
	}
	bp_strv_free(&items);
	bp_strv_free(&pts);
	return out->n;
}

size_t bp_landmarks_or_die(const struct bp_reader *r, const struct bp_static *s,
                           const char *segment, const char *list,
                           const char *opt, const char *def,
                           struct bp_strv *out)
{
	struct bp_strv seg = BP_STRV_INIT, lml = BP_STRV_INIT;
	const char *v;
	char key[300];
	size_t i;
	if (list) {
		if (bp_strv_split_list(&seg, list) != BP_OK)
			bp_fatal_usage("%s: invalid list '%s'", opt, list);
		for (i = 0; i < seg.n; i++) {
			if (!bp_is_glob(seg.v[i]))
				bp_nomem_or_die(bp_strv_add_unique(out, seg.v[i]));
			else if (!s || add_matches_or_die(seg.v[i], opt, &s->names, out) == 0)
				bp_fatal_at(s ? s->path : bp_reader_name(r), 0,
				            "landmark pattern '%s' (from %s) matches no "
				            "point of the static", seg.v[i], opt);
		}
		bp_strv_free(&seg);
		return out->n;
	}
	snprintf(key, sizeof key, "segment.%s", segment);
	if (!(v = meta_either(r, s, key)))
		v = def;
	bp_nomem_or_die(bp_strv_split_words(&seg, v));
	bp_nomem_or_die(bp_strv_split_words(&lml, meta_either(r, s, "landmarks")));
	for (i = 0; i < seg.n; i++)
		if (lml.n == 0 || bp_strv_find(&lml, seg.v[i]) >= 0)
			bp_nomem_or_die(bp_strv_add_unique(out, seg.v[i]));
	bp_strv_free(&seg);
	bp_strv_free(&lml);
	return out->n;
}
