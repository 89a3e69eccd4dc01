/*
 * chainweights.c - a joint-constrained fit's weights and the trial's
 * (chainweights.h).
 */
#include "bonepose/chain.h"
#include "bonepose/error.h"
#include "bonepose/knee.h"
#include "chainweights.h"

#include <stdlib.h>
#include <string.h>

int bp_chain_weights_init(struct bp_chain_weights *cw, const double *x,
                          const double *w, const double *wc, size_t nt,
                          double w_shank_cluster)
{
	size_t k, m = 3 * BP_CHAIN_NDRV * nt + 1;
	memset(cw, 0, sizeof *cw);
	cw->nt = nt;
	cw->x = malloc((3 * nt + 1) * sizeof *cw->x);
	cw->w_thigh = malloc((nt + 1) * sizeof *cw->w_thigh);
	cw->wc_thigh = malloc((3 * nt + 1) * sizeof *cw->wc_thigh);
	cw->coef = malloc(m * sizeof *cw->coef);
	cw->t_wc = malloc((3 * nt + 1) * sizeof *cw->t_wc);
	cw->t_x = malloc((3 * nt + 1) * sizeof *cw->t_x);
	cw->t_coef = malloc(m * sizeof *cw->t_coef);
	if (!cw->x || !cw->w_thigh || !cw->wc_thigh || !cw->coef || !cw->t_wc ||
	    !cw->t_x || !cw->t_coef) {
		bp_chain_weights_free(cw);
		return BP_ENOMEM;
	}
	memcpy(cw->x, x, 3 * nt * sizeof *x);
	for (k = 0; k < nt; k++)
		cw->w_thigh[k] = w ? w[k] : 1;
	for (k = 0; k < 3 * nt; k++)
		cw->wc_thigh[k] = wc ? wc[k] : 1;
	cw->w_shank_cluster = w_shank_cluster;
	return BP_OK;
}

void bp_chain_weights_free(struct bp_chain_weights *cw)
{
	free(cw->x);
	free(cw->w_thigh);
	free(cw->wc_thigh);
	free(cw->coef);
	free(cw->t_wc);
	free(cw->t_x);
	free(cw->t_coef);
	memset(cw, 0, sizeof *cw);
}

void bp_chain_weights_opts(const struct bp_chain_weights *cw,
                           struct bp_chain_opts *o)
{
	o->w_thigh = cw->w_thigh;
	o->wc_thigh = cw->wc_thigh;
	o->w_shank_cluster = cw->w_shank_cluster;
	o->sta_coef = cw->sta_coef;
	memcpy(o->sta_ref, cw->sta_ref, sizeof o->sta_ref);
}

int bp_chain_weights_calibrate(struct bp_chain_weights *cw,
                               struct bp_knee *knee, const double *s,
                               size_t ns, const double *Y, const double *Z,
                               size_t nframes,
                               const struct bp_chain_opts *copts,
                               const struct bp_chain_calib_opts *o,
                               struct bp_chain_calib_info *info,
                               struct bp_error *err)
{
	struct bp_chain_opts co;
	struct bp_chain_calib_opts ko = *o;
	struct bp_chain_calib_info ti;
	int st;
	if (copts)
		co = *copts;
	else
		bp_chain_opts_default(&co);
	bp_chain_weights_opts(cw, &co);
	cw->found = 0;
	if (o->weighting == BP_CHAIN_W_TRIAL) {
		ko.wc_out = cw->t_wc;
		ko.x_out = cw->t_x;
		ko.coef_out = cw->t_coef;
	}
	st = bp_chain_calibrate(knee, cw->x, cw->nt, s, ns, Y, Z, nframes, &co,
	                        &ko, &ti, err);
	if (o->weighting == BP_CHAIN_W_TRIAL &&
	    (st == BP_OK || st == BP_ENOCONV)) {
		cw->t_info = ti;
		cw->t_model = o->model;
		cw->found = 1;
	}
	if (info)
		*info = ti;
	return st;
}

int bp_chain_weights_adopt(struct bp_chain_weights *cw)
{
	const struct bp_chain_calib_info *i = &cw->t_info;
	size_t k, nt = cw->nt;
	if (!cw->found)
		return BP_EINVAL;
	for (k = 0; k < nt; k++)
		cw->w_thigh[k] = 1;
	memcpy(cw->wc_thigh, cw->t_wc, 3 * nt * sizeof *cw->t_wc);
	memcpy(cw->x, cw->t_x, 3 * nt * sizeof *cw->t_x);
	if (cw->t_model == BP_CHAIN_MODEL_ANGLES &&
	    (i->sta_on[0] || i->sta_on[1])) {
		memcpy(cw->coef, cw->t_coef,
		       3 * BP_CHAIN_NDRV * nt * sizeof *cw->t_coef);
		cw->sta_coef = cw->coef;
		memcpy(cw->sta_ref, i->sta_ref, sizeof cw->sta_ref);
	}
	cw->w_shank_cluster = 1 / i->shank_var;
	cw->found = 0;
	return BP_OK;
}
