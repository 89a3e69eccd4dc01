/*
 * chainfile.c - the knee's parameters as a 'kneeparams' table: written
 * one row per trial with the calibration's figures, read back whole; and
 * the size of the calibration's standard errors (chain.h).
 */
#include "bonepose/chain.h"
#include "bonepose/error.h"
#include "bonepose/knee.h"
#include "bonepose/meta.h"
#include "bonepose/stream.h"
#include "bonepose/strv.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void bp_chain_calib_se_size(const struct bp_chain_calib_info *info,
                            enum bp_knee_model m, double *dir, double *pos)
{
	const double *se = info->se;
	if (m == BP_KNEE_HINGE) {
		*dir = hypot(se[0], se[1]);
		*pos = hypot(se[2], se[3]);
	} else {
		*dir = NAN;
		*pos = sqrt(se[0] * se[0] + se[1] * se[1] + se[2] * se[2]);
	}
}

/* "PREFIX1" .. "PREFIXn" onto v. */
static int push_numbered(struct bp_strv *v, const char *prefix, int n)
{
	int k, st = BP_OK;
	for (k = 0; k < n && st == BP_OK; k++) {
		char b[32];
		snprintf(b, sizeof b, "%s%d", prefix, k + 1);
		st = bp_strv_push(v, b);
	}
	return st;
}

static int param_columns(struct bp_strv *n, enum bp_knee_model model)
{
	static const char *const fig[3] = {"rms0", "rms", "frames"};
	struct bp_knee_params p;
	size_t k;
	int st, nth = bp_knee_ntheta(model);
	bp_knee_params_default(&p, model);
	st = bp_strv_push(n, "trial");
	for (k = 0; k < bp_knee_params_count(&p) && st == BP_OK; k++)
		st = bp_strv_push(n, bp_knee_params_name(&p, k));
	if (st == BP_OK)
		st = push_numbered(n, "se", nth);
	for (k = 0; k < 3 && st == BP_OK; k++)
		st = bp_strv_push(n, fig[k]);
	if (st == BP_OK)
		st = push_numbered(n, "se_noise", nth);
	if (st == BP_OK)
		st = bp_strv_push(n, "cycles");
	return st;
}

int bp_chain_params_begin(struct bp_writer *w, enum bp_knee_model model,
                          const char *provenance)
{
	struct bp_meta meta;
	struct bp_strv n = BP_STRV_INIT;
	int st;
	bp_meta_init(&meta);
	bp_meta_set(&meta, "model", bp_knee_model_name(model));
	bp_meta_set(&meta, "frame", "femur anatomical frame, mm; se: the "
	            "calibration's standard errors in its local "
	            "coordinates (knee.h: rad for the hinge's direction, "
	            "mm), from the variation between the trial's cycles "
	            "(runs of frames when it has fewer than 3: cycles "
	            "0); se_noise: the noise's alone");
	if (provenance)
		bp_meta_add(&meta, "provenance", provenance);
	st = param_columns(&n, model);
	if (st == BP_OK)
		st = bp_writer_begin(w, "kneeparams", &meta, n.n,
		                     (const char *const *)n.v);
	bp_strv_free(&n);
	bp_meta_free(&meta);
	return st;
}

int bp_chain_params_row(struct bp_writer *w, long trial,
                        const struct bp_knee_params *p,
                        const struct bp_chain_calib_info *cal, int se_known)
{
	size_t k, np = bp_knee_params_count(p);
	int nth = bp_knee_ntheta(p->model);
	int se = cal && se_known;
	bp_writer_num(w, (double)trial);
	for (k = 0; k < np; k++)
		bp_writer_num(w, bp_knee_params_value(p, k));
	for (k = 0; k < (size_t)nth; k++)
		bp_writer_num(w, se ? cal->se[k] : NAN);
	bp_writer_num(w, cal ? cal->rms0 : NAN);
	bp_writer_num(w, cal ? cal->rms : NAN);
	bp_writer_num(w, cal ? (double)cal->nframes : NAN);
	for (k = 0; k < (size_t)nth; k++)
		bp_writer_num(w, se ? cal->se_noise[k] : NAN);
	bp_writer_num(w, se ? (cal->blocks == BP_CHAIN_BLOCKS_CYCLES
	                               ? (double)cal->nblocks
	                               : 0)
	                    : NAN);
	return bp_writer_endrow(w);
}

void bp_chain_paramfile_free(struct bp_chain_paramfile *f)
{
	free(f->p);
	free(f->model);
	f->p = NULL;
	f->model = NULL;
	f->n = 0;
}

/* The current row of r into f's next parameters. */
static int take_row(struct bp_chain_paramfile *f, struct bp_reader *r,
                    const char *file, enum bp_knee_model m,
                    struct bp_error *err)
{
	const double *v = bp_reader_values(r);
	struct bp_knee_params *q, *grown;
	size_t k;
	grown = realloc(f->p, (f->n + 1) * sizeof *f->p);
	if (!grown)
		return bp_error_set(err, BP_ENOMEM, "out of memory");
	f->p = grown;
	q = &f->p[f->n];
	bp_knee_params_default(q, m);
	for (k = 0; k < bp_knee_params_count(q); k++) {
		const char *name = bp_knee_params_name(q, k);
		long col = bp_reader_find(r, name);
		if (col < 0 || !isfinite(v[col]))
			return bp_error_at(err, BP_EPARSE, file, bp_reader_line(r),
			                   "parameter '%s' is missing", name);
		bp_knee_params_set(q, name, v[col]);
	}
	f->n++;
	return BP_OK;
}

/* The file's rows after its header, checked to be of model m. */
static int read_rows(struct bp_chain_paramfile *f, struct bp_reader *r,
                     const char *file, enum bp_knee_model m,
                     struct bp_error *err)
{
	const char *model = bp_meta_get(bp_reader_meta(r), "model");
	int st;
	if (model && !(f->model = strdup(model)))
		return bp_error_set(err, BP_ENOMEM, "out of memory");
	if (!model || strcmp(model, bp_knee_model_name(m)) != 0)
		return bp_error_at(err, BP_EINVAL, file, 0, "the parameters are "
		                   "of the '%s' model, not of the '%s' model",
		                   model ? model : "(no # model:)",
		                   bp_knee_model_name(m));
	while ((st = bp_reader_row(r)) == BP_OK)
		if ((st = take_row(f, r, file, m, err)) != BP_OK)
			return st;
	if (st != BP_EOF)
		return bp_error_set(err, st, "%s", bp_reader_error(r));
	if (f->n == 0)
		return bp_error_at(err, BP_EPARSE, file, 0,
		                   "no row of parameters");
	return BP_OK;
}

int bp_chain_params_read(struct bp_chain_paramfile *f, const char *path,
                         enum bp_knee_model m, struct bp_error *err)
{
	struct bp_reader *r;
	int st;
	f->n = 0;
	f->p = NULL;
	f->model = NULL;
	st = bp_reader_open_kind(&r, path, "kneeparams", err);
	if (st != BP_OK)
		return st;
	st = read_rows(f, r, path ? path : bp_reader_name(r), m, err);
	bp_reader_close(r);
	if (st != BP_OK) {
		free(f->p);
		f->p = NULL;
		f->n = 0;
	}
	return st;
}
