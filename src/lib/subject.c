/*
 * subject.c - reading subject files (subject.h).
 */
#include "bonepose/anat.h"
#include "bonepose/error.h"
#include "bonepose/fbl.h"
#include "bonepose/geom.h"
#include "bonepose/stream.h"
#include "subject.h"
#include "bonepose/meta.h"
#include "bonepose/strv.h"
#include "bonepose/table.h"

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

int bp_subject_fbl(struct bp_fbl *m, const struct bp_fbl_params *p,
                   const struct bp_subject *s, const char *path,
                   struct bp_error *err)
{
	static const char *const att[4] = {"ACLF", "PCLF", "ACLT", "PCLT"};
	const double *a[4];
	struct bp_error e;
	size_t i;
	for (i = 0; i < 4; i++) {
		const struct bp_subject_point *q = bp_subject_find(s, att[i]);
		if (!q)
			return bp_error_set(err, BP_EINVAL, "%s: no linkage "
			                    "attachment point '%s'", path, att[i]);
		a[i] = q->p;
	}
	if (bp_fbl_init(m, p, a[0], a[1], a[2], a[3], &e) != BP_OK)
		return bp_error_set(err, BP_EINVAL, "%s: %s", path, e.msg);
	return BP_OK;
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

/* Row (point, segment, role; x, y, z) of file at line into s->pt[s->n]. */
static int take_point(struct bp_subject *s, const char *const *text,
                      const double *xyz, const char *file, long line,
                      struct bp_error *err)
{
	struct bp_subject_point *q = &s->pt[s->n];
	const char *f = text[0];
	size_t len = strlen(f), j;
	if (len == 0 || len >= BP_SUBJECT_MAXNAME || strpbrk(f, ". "))
		return bp_error_at(err, BP_EPARSE, file, line, "invalid point "
		                   "name (1 to %d characters, no '.' or space)",
		                   BP_SUBJECT_MAXNAME - 1);
	memcpy(q->name, f, len + 1);
	if (bp_subject_find(s, q->name))
		return bp_error_at(err, BP_EPARSE, file, line,
		                   "point '%s' given twice", q->name);
	f = text[1];
	if (strcmp(f, "femur") == 0)
		q->segment = BP_SEG_FEMUR;
	else if (strcmp(f, "tibia") == 0)
		q->segment = BP_SEG_TIBIA;
	else
		return bp_error_at(err, BP_EPARSE, file, line, "point '%s': "
		                   "segment must be 'femur' or 'tibia'",
		                   q->name);
	f = text[2];
	if (strcmp(f, "marker") == 0)
		q->role = BP_ROLE_MARKER;
	else if (strcmp(f, "landmark") == 0)
		q->role = BP_ROLE_LANDMARK;
	else if (strcmp(f, "fbl") == 0)
		q->role = BP_ROLE_FBL;
	else
		return bp_error_at(err, BP_EPARSE, file, line, "point '%s': role "
		                   "must be 'marker', 'landmark' or 'fbl'",
		                   q->name);
	for (j = 0; j < 3; j++)
		q->p[j] = xyz[j];
	if (!bp_vec_isfinite(q->p))
		return bp_error_at(err, BP_EPARSE, file, line,
		                   "point '%s': a coordinate is missing", q->name);
	return BP_OK;
}

int bp_subject_read(struct bp_subject *s, const char *path,
                    struct bp_error *err)
{
	static const char *const names[6] = {"point", "segment", "role",
	                                      "x", "y", "z"};
	struct bp_reader *r;
	struct bp_table tab;
	struct bp_strv text = BP_STRV_INIT;
	size_t c[6], i;
	long hl;
	int st;

	s->n = 0;
	s->pt = NULL;
	s->moved[0] = s->moved[1] = 0;
	bp_meta_init(&s->meta);
	bp_table_init(&tab);
	st = bp_reader_open_kind(&r, path, "subject", err);
	if (st != BP_OK)
		return st;
	st = bp_reader_require(r, names, 6, c, err);
	if (st != BP_OK) {
		bp_reader_close(r);
		return st;
	}
	bp_meta_copy(&s->meta, bp_reader_meta(r));
	hl = bp_reader_header_line(r);
	st = bp_table_read_text(&tab, r, c + 3, 3, c, 3, &text);
	if (st != BP_OK) {
		if (st == BP_ENOMEM)
			bp_error_set(err, st, "out of memory");
		else
			bp_error_set(err, st, "%s", bp_reader_error(r));
		goto fail;
	}
	s->pt = calloc(tab.nrows ? tab.nrows : 1, sizeof *s->pt);
	if (!s->pt) {
		st = bp_error_set(err, BP_ENOMEM, "out of memory");
		goto fail;
	}
	for (i = 0; i < tab.nrows; i++) {
		st = take_point(s, (const char *const *)text.v + 3 * i,
		                tab.v + 3 * i, bp_reader_name(r), hl + 1 + (long)i,
		                err);
		if (st != BP_OK)
			goto fail;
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
	bp_table_free(&tab);
	bp_strv_free(&text);
	return BP_OK;
fail:
	bp_reader_close(r);
	bp_table_free(&tab);
	bp_strv_free(&text);
	bp_subject_free(s);
	return st;
}
