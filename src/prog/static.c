/*
 * static.c - the static (reference) trial of the estimation programs
 * (poseest(1), chainest(1)): every point's mean position over the first
 * table's rows, its metadata, and the warning that a "static" moves.
 */
#include "bpprog.h"
#include "bonepose/geom.h"
#include "bonepose/stream.h"
#include "bonepose/meta.h"
#include "bonepose/strv.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A point of the static that moves more than this (mm RMS about its mean
 * position) is warned about: the static is not a standing trial. */
#define STATIC_MAX_RMS 5.0


void bp_static_read_or_die(struct bp_static *s, const char *path)
{
	struct bp_reader *r = bp_reader_open_or_die(path, 0);
	long (*idx)[3];
	unsigned long *cnt;
	double *ss;
	size_t i, k;
	s->path = path;
	bp_reader_next_table_or_die(r);
	bp_reader_expect_kind_or_die(r, "markers");
	bp_reader_side_or_die(r, 0);   /* a '# side:' that is neither side */
	bp_meta_init(&s->meta);
	bp_meta_copy(&s->meta, bp_reader_meta(r));
	bp_strv_init(&s->names);
	s->n = bp_reader_points_or_die(r, &s->names);
	s->xyz = calloc(3 * s->n + 1, sizeof *s->xyz);
	idx = malloc((s->n + 1) * sizeof *idx);
	cnt = calloc(3 * s->n + 1, sizeof *cnt);
	ss = calloc(3 * s->n + 1, sizeof *ss);
	if (!s->xyz || !idx || !cnt || !ss)
		bp_fatal_nomem();
	for (i = 0; i < s->n; i++)
		bp_reader_find_point(r, s->names.v[i], idx[i]);
	while (bp_reader_row_or_die(r)) {
		const double *v = bp_reader_values(r);
		for (i = 0; i < s->n; i++)
			for (k = 0; k < 3; k++) {
				double x = v[idx[i][k]];
				if (isfinite(x)) {
					s->xyz[3 * i + k] += x;
					ss[3 * i + k] += x * x;
					cnt[3 * i + k]++;
				}
			}
	}
	for (i = 0; i < 3 * s->n; i++) {
		double m = cnt[i] ? s->xyz[i] / (double)cnt[i] : NAN;
		/* sum (x - m)^2 = sum x^2 - n m^2, kept >= 0 */
		ss[i] = cnt[i] > 1 ? ss[i] - (double)cnt[i] * m * m : 0;
		s->xyz[i] = m;
	}
	/* A dynamic trial given as the static is averaged into a posture no
	 * one stood in: say so, naming the point that moves most. */
	{
		double worst = 0;
		size_t wi = 0;
		for (i = 0; i < s->n; i++) {
			double v = 0;
			for (k = 0; k < 3; k++)
				if (cnt[3 * i + k] > 1 && ss[3 * i + k] > 0)
					v += ss[3 * i + k] / (double)cnt[3 * i + k];
			if (v > worst) {
				worst = v;
				wi = i;
			}
		}
		if (sqrt(worst) > STATIC_MAX_RMS)
			bp_warn_at(path, 0, "point '%s' moves by %.1f mm RMS over "
			           "the %lu rows of the static: not a static "
			           "trial? (its mean posture is used)",
			           s->names.v[wi], sqrt(worst),
			           bp_reader_nrows(r));
	}
	free(ss);
	free(cnt);
	free(idx);
	bp_reader_close(r);
}

/* The static position of point name, or a fatal error naming what it is
 * needed as. */
const double *bp_static_point_or_die(const struct bp_static *s, const char *name,
                                  const char *what)
{
	size_t i;
	for (i = 0; i < s->n; i++)
		if (strcmp(s->names.v[i], name) == 0) {
			if (!bp_vec_isfinite(s->xyz + 3 * i))
				bp_fatal_at(s->path, 0, "%s '%s' has no finite "
				            "position in the static", what, name);
			return s->xyz + 3 * i;
		}
	bp_fatal_at(s->path, 0, "%s '%s' missing from the static", what, name);
}

void bp_static_free(struct bp_static *s)
{
	bp_strv_free(&s->names);
	free(s->xyz);
	bp_meta_free(&s->meta);
}
