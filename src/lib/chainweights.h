/*
 * chainweights.h - the weights and thigh artifact model of a
 * joint-constrained fit (chain.h) as one object, and their update from a
 * trial's own calibration (bp_chain_calibrate() with BP_CHAIN_W_TRIAL).
 *
 * A program starts from given weights (an artifact table's, --weights,
 * or 1), may calibrate on a trial, and keeps the weights that trial gave
 * only when it accepts the calibration: bp_chain_weights_calibrate()
 * runs it and holds what it found, bp_chain_weights_adopt() makes that
 * the current weights, and bp_chain_weights_opts() hands the current
 * ones to bp_chain_create() and bp_chain_calibrate().  Internal: the
 * programs' own.
 */
#ifndef BONEPOSE_CHAINWEIGHTS_H
#define BONEPOSE_CHAINWEIGHTS_H

#include "bonepose/chain.h"
#include "bonepose/error.h"
#include "bonepose/knee.h"

#include <stddef.h>

struct bp_chain_weights {
	size_t nt;          /* thigh markers */
	double *x;          /* their local coordinates, femur frame (nt x
	                       3): the x of bp_chain_create() */
	double *w_thigh;    /* their weights (nt) */
	double *wc_thigh;   /* their weights per femoral axis (nt x 3) */
	double w_shank_cluster;  /* W_s */
	const double *sta_coef;  /* NULL, or the artifact model (nt x
	                       BP_CHAIN_NDRV x 3, in coef) */
	double sta_ref[BP_CHAIN_NDRV];
	/* private: the model's storage, and what the last calibration with
	 * the trial's weights found (found 1 until adopted) */
	double *coef, *t_wc, *t_x, *t_coef;
	struct bp_chain_calib_info t_info;
	enum bp_chain_model t_model;
	int found;
};

/*
 * Start cw from nt thigh markers x (nt x 3, copied), weights w (nt; NULL:
 * all 1) and wc (nt x 3; NULL: all 1), and W_s w_shank_cluster; no
 * artifact model.  BP_OK, or BP_ENOMEM (cw then holds nothing).  Free cw
 * with bp_chain_weights_free() after BP_OK.
 */
int bp_chain_weights_init(struct bp_chain_weights *cw, const double *x,
                          const double *w, const double *wc, size_t nt,
                          double w_shank_cluster);
void bp_chain_weights_free(struct bp_chain_weights *cw);

/* o's weights of the thigh, W_s and artifact model become cw's (pointers
 * into cw, valid until it changes); o's shank weights are left. */
void bp_chain_weights_opts(const struct bp_chain_weights *cw,
                           struct bp_chain_opts *o);

/*
 * bp_chain_calibrate() of knee on the trial (Y, Z, nframes; shank
 * markers s, ns) from cw's thigh markers and weights (copts, NULL for
 * bp_chain_opts_default(), with bp_chain_weights_opts() applied).  With
 * o->weighting BP_CHAIN_W_TRIAL, the weights, moved markers and artifact
 * model it finds are kept in cw (o's wc_out, x_out and coef_out are
 * cw's) for bp_chain_weights_adopt() when the status is BP_OK or
 * BP_ENOCONV; cw's current weights do not change.  Returns
 * bp_chain_calibrate()'s status, its info and message.
 */
int bp_chain_weights_calibrate(struct bp_chain_weights *cw,
                               struct bp_knee *knee, const double *s,
                               size_t ns, const double *Y, const double *Z,
                               size_t nframes,
                               const struct bp_chain_opts *copts,
                               const struct bp_chain_calib_opts *o,
                               struct bp_chain_calib_info *info,
                               struct bp_error *err);

/*
 * The trial's weights that the last bp_chain_weights_calibrate() found
 * become cw's: wc_thigh its per-axis weights, w_thigh all 1, x the
 * markers moved by their mean displacements, W_s 1 / shank_var, and with
 * BP_CHAIN_MODEL_ANGLES, when the trial moved a driver enough (sta_on),
 * its artifact model (sta_coef, sta_ref; otherwise the model is kept).
 * BP_OK; BP_EINVAL, cw unchanged, when there is nothing to adopt (no
 * such calibration, a failed one, or adopted already).
 */
int bp_chain_weights_adopt(struct bp_chain_weights *cw);

#endif
