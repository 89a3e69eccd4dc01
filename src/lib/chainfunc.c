/*
 * chainfunc.c - the knee's functional parameters from a trial's own
 * relative motion (chain.h: bp_chain_functional()): single-segment SVD
 * fits of the thigh and shank clusters at every frame, then SARA for a
 * hinge axis and SCoRE for a centre (functional.h).  They serve as the
 * "functional" knee of chainest(1) and as the start of the trial-wide
 * calibration (bp_chain_calibrate()), which needs a start within a few
 * degrees.
 */
#include "bonepose/error.h"
#include "bonepose/geom.h"
#include "bonepose/knee.h"
#include "bonepose/chain.h"
#include "bonepose/functional.h"
#include "pose.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The two single-segment fits of every frame (NaN where one fails); the
 * number of frames where both succeeded. */
static size_t segment_fits(struct bp_pose *pf, struct bp_pose *pt,
                           const double *x, size_t nt, const double *s,
                           size_t ns, const double *Y, const double *Z,
                           size_t nframes)
{
	size_t k, nok = 0;
	for (k = 0; k < nframes; k++) {
		int a = bp_pose_svd(&pf[k], x, Y + 3 * nt * k, NULL, nt, NULL);
		int b = bp_pose_svd(&pt[k], s, Z + 3 * ns * k, NULL, ns, NULL);
		if (a != BP_OK || b != BP_OK) {
			bp_pose_set_nan(&pf[k]);
			bp_pose_set_nan(&pt[k]);
		} else {
			nok++;
		}
	}
	return nok;
}

static void info_init(struct bp_chain_functional_info *info)
{
	memset(info, 0, sizeof *info);
	info->score_status = -1;
}

int bp_chain_functional(struct bp_knee_params *p, enum bp_knee_model m,
                        const double *x, size_t nt, const double *s,
                        size_t ns, const double *Y, const double *Z,
                        size_t nframes, const struct bp_functional_opts *fo,
                        struct bp_chain_functional_info *info,
                        struct bp_error *err)
{
	struct bp_chain_functional_info tmp;
	struct bp_functional_opts o;
	struct bp_pose *pf, *pt;
	int st;
	if (!info)
		info = &tmp;
	info_init(info);
	if (m != BP_KNEE_HINGE && m != BP_KNEE_SPHERICAL &&
	    m != BP_KNEE_UNIVERSAL)
		return bp_error_set(err, BP_EINVAL, "the %s model has no "
		                    "functional parameters",
		                    bp_knee_model_name(m) ? bp_knee_model_name(m)
		                                          : "unknown");
	if (nt < 3 || ns < 3 || nframes == 0)
		return bp_error_set(err, BP_EINVAL, "functional parameters need "
		                    "3 thigh and 3 shank markers and a frame "
		                    "(got %zu, %zu and %zu frames)", nt, ns,
		                    nframes);
	if (fo)
		o = *fo;
	else
		bp_functional_opts_default(&o);
	o.side = 0;
	bp_vec_set(o.ref, 0, 0, 0);
	pf = malloc(2 * nframes * sizeof *pf);
	if (!pf)
		return bp_error_set(err, BP_ENOMEM, "out of memory");
	pt = pf + nframes;
	info->nframes = segment_fits(pf, pt, x, nt, s, ns, Y, Z, nframes);
	if (info->nframes == 0) {
		free(pf);
		return bp_error_set(err, BP_EDEGEN, "no frame where both the "
		                    "thigh and the shank cluster could be fitted");
	}
	st = bp_functional_sara(&info->sara, pf, pt, nframes, &o);
	if (m != BP_KNEE_HINGE)
		info->score_status = bp_functional_score(&info->score, pf, pt,
		                                         nframes, &o);
	free(pf);
	if (st == BP_ENOMEM || info->score_status == BP_ENOMEM)
		return bp_error_set(err, BP_ENOMEM, "out of memory");
	if (m != BP_KNEE_HINGE && info->score_status == BP_OK) {
		bp_knee_params_default(p, m);
		bp_vec_copy(p->c, info->score.c1);
		info->method = 2;
		return BP_OK;
	}
	if (st != BP_OK)
		return bp_error_set(err, st == BP_EINVAL ? BP_EINVAL : BP_EDEGEN,
		                    "SARA refuses the trial: range of motion "
		                    "%.1f deg about the main axis (at least %.1f "
		                    "needed), ratio of the two smallest singular "
		                    "values %.3g (at most %.3g)",
		                    info->sara.rom.range[0] * 180 / 3.14159265358979323846,
		                    o.min_rom * 180 / 3.14159265358979323846,
		                    info->sara.ratio, o.max_ratio);
	bp_knee_params_default(p, m);
	bp_vec_copy(p->c, info->sara.c1);
	if (m == BP_KNEE_HINGE) {
		double sg = info->sara.axis1[2] < 0 ? -1 : 1;
		bp_vec_scale(p->u, info->sara.axis1, sg);
	}
	info->method = 1;
	info->fallback = m != BP_KNEE_HINGE;
	return BP_OK;
}
