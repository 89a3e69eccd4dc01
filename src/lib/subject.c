/*
 * subject.c - reading subject files (subject.h).
 */
#include "bonepose/anat.h"
#include "bonepose/error.h"
#include "bonepose/geom.h"
#include "bonepose/stream.h"
#include "subject.h"
#include "bonepose/meta.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void bp_subject_free(struct bp_subject *s)
{
	free(s->pt);
	s->pt = NULL;
	s->n = 0;
	bp_meta_free(&s->meta);
}

const struct bp_subject_point *bp_subject_find(const struct bp_subject *s,
                                               const char *name)
{
	size_t i;
	for (i = 0; i < s->n; i++)
		if (strcmp(s->pt[i].name, name) == 0)
			return &s->pt[i];
	return NULL;
}

static int field_is(const char *f, size_t len, const char *word)
{
	return strlen(word) == len && memcmp(f, word, len) == 0;
}

static const char *const required[] = {"FH", "LE", "ME", "MC", "LC", "MM",
                                       "LM", "ACLF", "PCLF", "ACLT", "PCLT"};
static const int required_seg[] = {0, 0, 0, 1, 1, 1, 1, 0, 0, 1, 1};

/* Re-express the points of one segment in the frame its landmarks give. */
static int reexpress(struct bp_subject *s, int seg)
{
	struct bp_pose P;
	const double *a[4];
	size_t i;
	int st;
	if (seg == BP_SEG_FEMUR) {
		a[0] = bp_subject_find(s, "FH")->p;
		a[1] = bp_subject_find(s, "LE")->p;
		a[2] = bp_subject_find(s, "ME")->p;
		st = bp_femur_frame(&P, a[0], a[1], a[2], BP_RIGHT);
	} else {
		a[0] = bp_subject_find(s, "MC")->p;
		a[1] = bp_subject_find(s, "LC")->p;
		a[2] = bp_subject_find(s, "MM")->p;
		a[3] = bp_subject_find(s, "LM")->p;
		st = bp_tibia_frame(&P, a[0], a[1], a[2], a[3], BP_RIGHT);
	}
	if (st != BP_OK)
		return st;
	s->moved[seg] = 0;
	for (i = 0; i < s->n; i++) {
		double q[3], d;
		if (s->pt[i].segment != seg)
			continue;
		bp_pose_apply_inv(q, &P, s->pt[i].p);
		d = bp_vec_dist(q, s->pt[i].p);
		if (d > s->moved[seg])
			s->moved[seg] = d;
		bp_vec_copy(s->pt[i].p, q);
	}
	return BP_OK;
}

int bp_subject_read(struct bp_subject *s, const char *path,
                    struct bp_error *err)
{
	struct bp_reader *r;
	long c[6];
	static const char *const names[6] = {"point", "segment", "role",
	                                      "x", "y", "z"};
	size_t cap = 0, i, j;
	int st;

	s->n = 0;
	s->pt = NULL;
	s->moved[0] = s->moved[1] = 0;
	bp_meta_init(&s->meta);
	st = bp_reader_open_kind(&r, path, "subject", err);
	if (st != BP_OK)
		return st;
	for (j = 0; j < 6; j++) {
		c[j] = bp_reader_find(r, names[j]);
		if (c[j] < 0) {
			bp_error_at(err, BP_EPARSE, bp_reader_name(r),
			            bp_reader_line(r), "required column '%s' "
			            "missing", names[j]);
			bp_reader_close(r);
			return BP_EPARSE;
		}
	}
	for (j = 0; j < 3; j++)
		bp_reader_set_text(r, (size_t)c[j]);
	bp_meta_copy(&s->meta, bp_reader_meta(r));
	for (;;) {
		struct bp_subject_point *q;
		const char *f;
		size_t len;
		double *v;
		st = bp_reader_row(r);
		if (st == BP_EOF)
			break;
		if (st != BP_OK) {
			bp_error_set(err, st, "%s", bp_reader_error(r));
			goto fail;
		}
		if (s->n == cap) {
			struct bp_subject_point *np;
			cap = cap ? 2 * cap : 32;
			np = realloc(s->pt, cap * sizeof *np);
			if (!np) {
				bp_error_set(err, BP_ENOMEM, "out of memory");
				st = BP_ENOMEM;
				goto fail;
			}
			s->pt = np;
		}
		q = &s->pt[s->n];
		f = bp_reader_field(r, (size_t)c[0], &len);
		st = BP_EPARSE;
		if (len == 0 || len >= BP_SUBJECT_MAXNAME ||
		    memchr(f, '.', len) || memchr(f, ' ', len)) {
			bp_error_at(err, BP_EPARSE, bp_reader_name(r),
			            bp_reader_line(r), "invalid point name (1 "
			            "to %d characters, no '.' or space)",
			            BP_SUBJECT_MAXNAME - 1);
			goto fail;
		}
		memcpy(q->name, f, len);
		q->name[len] = '\0';
		if (bp_subject_find(s, q->name)) {
			bp_error_at(err, BP_EPARSE, bp_reader_name(r),
			            bp_reader_line(r), "point '%s' given twice",
			            q->name);
			goto fail;
		}
		f = bp_reader_field(r, (size_t)c[1], &len);
		if (field_is(f, len, "femur"))
			q->segment = BP_SEG_FEMUR;
		else if (field_is(f, len, "tibia"))
			q->segment = BP_SEG_TIBIA;
		else {
			bp_error_at(err, BP_EPARSE, bp_reader_name(r),
			            bp_reader_line(r), "point '%s': segment "
			            "must be 'femur' or 'tibia'", q->name);
			goto fail;
		}
		f = bp_reader_field(r, (size_t)c[2], &len);
		if (field_is(f, len, "marker"))
			q->role = BP_ROLE_MARKER;
		else if (field_is(f, len, "landmark"))
			q->role = BP_ROLE_LANDMARK;
		else if (field_is(f, len, "fbl"))
			q->role = BP_ROLE_FBL;
		else {
			bp_error_at(err, BP_EPARSE, bp_reader_name(r),
			            bp_reader_line(r), "point '%s': role must "
			            "be 'marker', 'landmark' or 'fbl'",
			            q->name);
			goto fail;
		}
		v = bp_reader_values(r);
		for (j = 0; j < 3; j++)
			q->p[j] = v[c[3 + j]];
		if (!bp_vec_isfinite(q->p)) {
			bp_error_at(err, BP_EPARSE, bp_reader_name(r),
			            bp_reader_line(r), "point '%s': a "
			            "coordinate is missing", q->name);
			goto fail;
		}
		s->n++;
	}
	for (i = 0; i < sizeof required / sizeof *required; i++) {
		const struct bp_subject_point *q = bp_subject_find(s, required[i]);
		if (!q || q->segment != required_seg[i]) {
			bp_error_at(err, BP_EPARSE, bp_reader_name(r), 0,
			            "point '%s' on the %s is required",
			            required[i],
			            required_seg[i] ? "tibia" : "femur");
			st = BP_EPARSE;
			goto fail;
		}
	}
	for (i = 0; i < 2; i++)
		if (reexpress(s, (int)i) != BP_OK) {
			bp_error_at(err, BP_EPARSE, bp_reader_name(r), 0,
			            "the %s landmarks do not define a frame "
			            "(coincident or collinear)",
			            i ? "tibia" : "femur");
			st = BP_EDEGEN;
			goto fail;
		}
	bp_reader_close(r);
	return BP_OK;
fail:
	bp_reader_close(r);
	bp_subject_free(s);
	return st;
}
