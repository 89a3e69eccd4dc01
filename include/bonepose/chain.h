/*
 * chain.h - joint-constrained estimation of the femur and tibia poses
 * (multi-body kinematic optimisation, Lu & O'Connor 1999, J Biomech
 * 32:129-134; review Begon et al. 2018): at every frame the femur pose and
 * the knee's coordinates q (knee.h) are fitted together to all markers of
 * a thigh and a shank cluster by weighted least squares,
 *
 *   min  sum_i w_i |R_f x_i + t_f - y_i|^2
 *      + W_s sum_j w_j |R_f (R_J s_j + o_J) + t_f - z_j|^2,
 *
 * with x_i the thigh markers in the femur anatomical frame, s_j the shank
 * markers in the tibia anatomical frame (both from the static: the
 * markers' static positions in the anatomical frames that the static's
 * landmarks define, conventions.md), y_i and z_j their current laboratory
 * positions, and (R_J, o_J) = J(q) the tibia in the femur.  The tibia's
 * pose is then F J(q).  And, over a whole trial, the calibration of the
 * knee's parameters shared by every frame (bp_chain_calibrate()).
 *
 * The per-frame fit (hand-written Levenberg-Marquardt on the normal
 * equations, analytic Jacobian).  The unknowns are a local increment of
 * the femur pose, F <- F (exp([d]x), tau) (R_f <- R_f exp([d]x), t_f <-
 * t_f + R_f tau), and q <- q + dq: 6 + ndof values.  The residuals are
 * taken in the femur frame (R_f^T r, which has the same norm), where the
 * Jacobian of marker p is [-[p]x, I, dp/dq] with p = x_i or R_J s_j + o_J:
 * the normal matrix needs only sums of w, w p and w p p^T over the
 * markers, and the joint's columns.  With per-coordinate weights
 * (opts.wc_thigh, a diagonal weight matrix D_i in the femur frame) the
 * cost is sum e_i^T D_i e_i with e_i = x_i - R_f^T (y_i - t_f), whose
 * exact Jacobian has the rotation block -[R_f^T (y_i - t_f)]x (equal to
 * -[p]x at e = 0, and giving the same gradient as -[p]x when D_i is a
 * multiple of I): those markers' blocks are summed one by one with it,
 * so that the fit's stationary point is the weighted cost's minimum.  Each iteration solves
 * (H + lambda diag H) delta = -g by Cholesky (Marquardt's scaling; lambda
 * starts at 1e-4, divided by 10 after a step that lowers the cost,
 * multiplied by 10 after one that does not).  Converged when the step
 * moves no marker by more than opts.xtol (bounded as |tau| + |d| r_max +
 * sum_k |dq_k| max_j |dp_j/dq_k|), or when a step with lambda < 1 changes
 * the cost by at most 1e-12 of it (the cost is flat to rounding: such a
 * step moves the markers by about 1e-6 of the RMS residual); NOCONV after
 * opts.max_iter iterations or when lambda exceeds 1e10 without a lower
 * cost.  With 12 + 4 markers, 1 mm of noise and frames 10 ms apart, a
 * frame takes about 4 iterations (tests/bench/chainbench.c).
 *
 * Start.  At a first frame, after bp_chain_reset() and after a failed
 * frame: the femur from the SVD fit of the thigh cluster (BP_EST_SVD), q from
 * the projection (bp_knee_project()) of the relative pose of that fit and
 * the shank cluster's SVD fit; with too few shank markers for its SVD, q
 * of the static; with too few thigh markers for the thigh's SVD, the femur
 * from the shank's fit through J at the static's q.  At the next frames:
 * the previous frame's solution.
 *
 * The free model needs no iteration: the two SVD fits are its solution
 * (the cost separates), and q their relative pose; with per-coordinate
 * weights that differ between a marker's axes the femur's fit is not an
 * SVD fit, and the free model is iterated from the SVD fits like the
 * others (its tibia is then F J(q), the shank's own weighted fit).
 *
 * Frames report the single-segment estimator's enum bp_est_status
 * (estimate.h; bp_chain_frame() says what each means here), and
 * diagnostics that mirror its struct bp_est_diag, so that the chain
 * becomes an estimator of the same shape.
 */
#ifndef BONEPOSE_CHAIN_H
#define BONEPOSE_CHAIN_H

#include <stddef.h>

#include "bonepose/error.h"
#include "bonepose/estimate.h"
#include "bonepose/geom.h"
#include "bonepose/functional.h"
#include "bonepose/knee.h"

#pragma GCC visibility push(default)

/* The smallest Cholesky pivot of the unit-diagonal normal matrix: below
 * it a combination of the unknowns is taken as undetermined (its
 * independent part is below 1e-6 of its own size). */
#define BP_CHAIN_RANK 1e-6
/* A joint coordinate that moves no marker by this much (mm per rad, or
 * per mm) is not determined by the frame (a lone shank marker on a
 * hinge's axis).  The same bound applies to a calibration parameter's
 * RMS effect over a trial once the frames' unknowns have taken up what
 * they can (bp_chain_calibrate()): a knee that never leaves the static's
 * posture, where every parameter's effect vanishes.  A trial whose
 * motion is only noise passes that test: look at the standard errors. */
#define BP_CHAIN_SENS 1e-6

/* One frame's diagnostics, as struct bp_est_diag (fields that do not
 * apply are NaN or 0). */
struct bp_chain_diag {
	double rms;          /* weighted RMS residual, mm: sqrt(cost / sum of
	                        the weights used), the shank's weights times
	                        W_s; NaN unless the fit succeeded */
	size_t nfinite;      /* markers with finite coordinates, thigh and
	                        shank */
	size_t nused;        /* markers used (finite, weight above 0) */
	size_t marker;       /* BP_EST_RANGE: the marker's index (thigh
	                        markers first, then shank markers) */
	double coord;        /* BP_EST_RANGE: its largest coordinate */
	size_t nused_thigh;  /* thigh markers used */
	size_t nused_shank;  /* shank markers used */
	double cost;         /* the weighted sum of squares, mm^2 */
	int iter;            /* Levenberg-Marquardt iterations (0: free) */
	int restart;         /* 1 if started from single-segment fits */
};

/* The drivers of the thigh cluster's artifact model: the knee's first
 * coordinate (the hinge's angle, the others' flexion) and the hip's
 * flexion taken as the femur's sagittal angle in the laboratory,
 * atan2(-Y_f.x, Y_f.y) (Y_f the femur frame's Y axis: the pelvis taken
 * upright, as stagen(1) takes it), both in rad. */
#define BP_CHAIN_NDRV 2

struct bp_chain_opts {
	const double *w_thigh;  /* one weight >= 0 per thigh marker (NULL:
	                           all 1); copied */
	const double *w_shank;  /* one weight >= 0 per shank marker; copied */
	const double *wc_thigh; /* NULL, or three weights >= 0 per thigh
	                           marker (nt x 3) along the femur
	                           anatomical frame's X, Y and Z axes,
	                           multiplying w_thigh: marker i's weight
	                           matrix is w_i diag(wc_i) in the femur
	                           frame (per-coordinate inverse variances,
	                           as an artifact table gives them); a
	                           marker with all three 0 is left out;
	                           copied */
	double w_shank_cluster; /* W_s, the shank cluster's weight [1] */
	int max_iter;           /* iterations per frame, at most [50] */
	double xtol;            /* mm: converged when a step moves no marker
	                           by more than this [1e-6] */
	double max_rms;         /* a frame whose RMS residual exceeds this
	                           (mm) is BP_EST_RESIDUAL [Inf] */
	const double *sta_coef; /* NULL, or the thigh markers' artifact
	                           model: a marker's position in the femur
	                           frame is x_i + sum_k b_ik (d_k - ref_k),
	                           d the drivers (BP_CHAIN_NDRV), b_ik the
	                           3 coefficients (mm/rad) at sta_coef[(i *
	                           BP_CHAIN_NDRV + k) * 3]; copied.  A
	                           frame's drivers come from the previous
	                           frame's solution (the start fits after a
	                           reset), and the frame is fitted again
	                           from its solution with its own */
	double sta_ref[BP_CHAIN_NDRV];  /* ref_k (rad) [0] */
};
/* The defaults in brackets above. */
void bp_chain_opts_default(struct bp_chain_opts *o);

/* One frame's solution (NaN unless BP_EST_OK). */
struct bp_chain_result {
	struct bp_pose femur;        /* femur anatomical frame, laboratory */
	struct bp_pose tibia;        /* tibia anatomical frame, laboratory:
	                                femur J(q) */
	double q[BP_KNEE_MAXDOF];    /* the knee's coordinates (knee.h: rad,
	                                and mm for the free model's
	                                translation); NaN beyond its ndof.
	                                They are the model's, relative to
	                                the static, not Grood & Suntay
	                                angles: those come from femur and
	                                tibia (anat.h) */
};

struct bp_chain;

/*
 * Create an estimator from a knee model (copied), the thigh markers x (nt
 * x 3, femur anatomical frame, mm) and the shank markers s (ns x 3, tibia
 * anatomical frame), and options (NULL: defaults).  BP_OK; BP_ENOMEM;
 * BP_EINVAL: a NaN coordinate, a negative or non-finite weight (w_thigh,
 * w_shank, wc_thigh), W_s not
 * positive and finite, max_iter < 1, xtol not positive, max_rms NaN, the
 * knee model unknown; with a message in err (may be NULL).  *c is NULL
 * unless BP_OK.
 */
int bp_chain_create(struct bp_chain **c, const struct bp_knee *knee,
                    const double *x, size_t nt, const double *s, size_t ns,
                    const struct bp_chain_opts *o, struct bp_error *err);
void bp_chain_free(struct bp_chain *c);
/* The knee model (its parameters) that the estimator fits through. */
const struct bp_knee *bp_chain_knee(const struct bp_chain *c);

/*
 * Estimate one frame from the thigh markers y (nt x 3, laboratory, mm) and
 * the shank markers z (ns x 3); a NaN coordinate or a zero weight leaves
 * a marker out.  res receives the poses and q (NaN unless BP_EST_OK),
 * dist (may be NULL; nt + ns values) each marker's distance from its
 * fitted position (mm; NaN for a marker left out or a failed frame), diag
 * (may be NULL) the diagnostics.  The statuses:
 *   BP_EST_OK;
 *   BP_EST_RANGE       a coordinate beyond BP_EST_COORD_MAX (diag.marker,
 *                      diag.coord);
 *   BP_EST_TOO_FEW     too few usable markers for the unknowns: fewer
 *                      than 3 in the thigh and in the shank (no start),
 *                      fewer shank markers than the joint needs (free 3,
 *                      spherical 2, universal, hinge, linkage 1), fewer
 *                      than 3 thigh markers for the free model, or
 *                      3 n < 6 + ndof (diag.nused_thigh, nused_shank);
 *   BP_EST_DEGENERATE  the markers do not determine the unknowns: a joint
 *                      coordinate moves no marker by BP_CHAIN_SENS (a
 *                      lone shank marker on the hinge's axis), or a
 *                      column of the normal matrix scaled to unit
 *                      diagonal has a Cholesky pivot below BP_CHAIN_RANK
 *                      (two shank markers in line with a spherical
 *                      joint's centre), at the start or at the solution;
 *                      or the linkage does not close; or no
 *                      single-segment fit gives a start (collinear
 *                      markers), or (free model) one of the two fails;
 *   BP_EST_NOCONV      not converged within opts.max_iter, or no step
 *                      lowers the cost (diag.iter);
 *   BP_EST_RESIDUAL    the weighted RMS residual exceeds opts.max_rms:
 *                      the fit is kept in dist and diag but not in res;
 *   (BP_EST_MISSING is not used: no one marker is required.)
 * After a failed frame the next one starts again from single-segment
 * fits.
 */
enum bp_est_status bp_chain_frame(struct bp_chain *c, const double *y,
                                  const double *z, struct bp_chain_result *res,
                                  double *dist, struct bp_chain_diag *diag);

/* Forget the previous frame (a new trial): the next frame starts from
 * single-segment fits. */
void bp_chain_reset(struct bp_chain *c);

/*
 * For tests: the weighted residual vector of the fit at the femur pose F
 * and coordinates q, r = sqrt(w) (model - marker) in the laboratory frame
 * (3 (nt + ns) values, thigh markers first; 0 for a marker left out;
 * with per-coordinate weights r = R_f sqrt(D) e, e the femur-frame
 * residual), and (jac, may be NULL) its Jacobian with respect to the
 * unknowns (d, tau, dq) of the local increment described above,
 * row-major 3 (nt + ns) x (6 + ndof): the femur-frame rows [-[p]x, I,
 * dp/dq] that the fit's normal equations are summed from (the same
 * per-marker code), turned into the laboratory; with per-coordinate
 * weights the rotation block is -[sqrt(D) e]x - sqrt(D) [R_f^T (y -
 * t_f)]x (the weight frame turns with the femur), the exact derivative.  BP_OK, or the status of bp_knee_eval() (r and jac NaN).
 */
int bp_chain_residuals(struct bp_chain *c, const struct bp_pose *F,
                       const double *q, const double *y, const double *z,
                       double *r, double *jac);

/* ---- calibration over a trial --------------------------------------- */

/* How the trial's shared parameters are fitted. */
enum bp_chain_calib_method {
	BP_CALIB_JOINT = 0,  /* one Levenberg-Marquardt over theta and every
	                        frame's unknowns, the frames' blocks
	                        eliminated (Schur complement) */
	BP_CALIB_NESTED      /* Levenberg-Marquardt over theta alone, every
	                        frame refitted to convergence at each theta
	                        (the same reduced normal equations); the
	                        joint method falls back to it when it does
	                        not converge or has 5 steps refused */
};

/* Where a calibration's weights come from. */
enum bp_chain_weighting {
	BP_CHAIN_W_GIVEN = 0,  /* the caller's (bp_chain_opts) */
	BP_CHAIN_W_TRIAL       /* estimated from the trial itself (below) */
};

/* The thigh cluster's artifact model of a trial's weighting: the markers'
 * mean displacements, and their displacements linear in the drivers. */
enum bp_chain_model {
	BP_CHAIN_MODEL_NONE = 0,  /* the static's positions */
	BP_CHAIN_MODEL_MEAN,      /* moved by their means over the trial */
	BP_CHAIN_MODEL_ANGLES     /* and linear in the knee and hip angles */
};

/* What the between-cycle standard errors' blocks are. */
enum bp_chain_blocks {
	BP_CHAIN_BLOCKS_NONE = 0,  /* too few frames: no such standard error */
	BP_CHAIN_BLOCKS_CYCLES,    /* cycles (given, or found in the knee's
	                              first coordinate), at least 3 */
	BP_CHAIN_BLOCKS_SEGMENTS   /* fewer cycles: equal runs of frames */
};

struct bp_chain_calib_opts {
	enum bp_chain_calib_method method;  /* [BP_CALIB_JOINT] */
	int max_iter;    /* outer iterations, at most [100] */
	double xtol;     /* mm: converged when a step moves no marker of any
	                    frame by more than this [1e-6] */
	int fit_theta;   /* 1: fit the knee's parameters [1]; 0: keep them,
	                    fit the frames only (with BP_CHAIN_W_TRIAL: the
	                    trial's weights alone, for any model) */
	enum bp_chain_weighting weighting;  /* [BP_CHAIN_W_GIVEN] */
	int max_rounds;  /* BP_CHAIN_W_TRIAL: reweighting rounds, at most
	                    [2] */
	double wtol;     /* BP_CHAIN_W_TRIAL: done when no weight changes by
	                    more than this fraction in a round [0.02] */
	const double *prior;  /* BP_CHAIN_W_TRIAL: NULL, or a table's error
	                    variances (mm^2) of each thigh marker along the
	                    femur frame's X, Y, Z (nt x 3), combined with the
	                    trial's (bp_chain_calibrate()) */
	double *wc_out;  /* BP_CHAIN_W_TRIAL: NULL, or where the thigh
	                    markers' weights found go (nt x 3, mm^-2, the
	                    wc_thigh of bp_chain_opts, w_thigh all 1) */
	enum bp_chain_model model;  /* BP_CHAIN_W_TRIAL: the artifact model
	                    [BP_CHAIN_MODEL_MEAN] */
	double *coef_out;  /* BP_CHAIN_MODEL_ANGLES: NULL, or where its
	                    coefficients go (nt x BP_CHAIN_NDRV x 3, the
	                    sta_coef of bp_chain_opts; sta_ref in info) */
	double *x_out;   /* BP_CHAIN_W_TRIAL: NULL, or where the thigh
	                    markers' local coordinates go, moved by their
	                    mean displacements over the trial (nt x 3, femur
	                    frame, the x of bp_chain_create()) */
	const size_t *cycles;  /* NULL, or the first frames (trial indices,
	                    increasing) of ncycles cycles: the blocks of the
	                    standard errors */
	size_t ncycles;
	size_t max_frames;  /* fit at most this many frames, spread over the
	                    trial (bp_chain_subsample()); 0: all [0] */
};
void bp_chain_calib_opts_default(struct bp_chain_calib_opts *o);

struct bp_chain_calib_info {
	double cost0;     /* the trial's weighted sum of squares (mm^2) at the
	                     start parameters, each frame fitted */
	double cost;      /* at the fitted parameters */
	double rms0, rms; /* the same as weighted RMS residuals, mm (with
	                     the trial's weights, rms0 at the caller's and
	                     rms at the trial's) */
	int iter;         /* outer iterations (both methods' with the
	                     fallback) */
	int fallback;     /* 1: the joint method did not converge (within
	                     max_iter, or it had 5 steps refused) and the
	                     nested one went on from its best point (a
	                     stiff trial: the shank weighted far above the
	                     thigh), for max_iter more */
	long inner;       /* per-frame iterations in all, start fits
	                     included */
	size_t nframes;   /* frames in the calibration */
	size_t nfailed;   /* frames left out: their start fit failed */
	double se[BP_KNEE_MAXTHETA];  /* standard errors of the fitted
	                     parameters in their local coordinates (knee.h:
	                     rad for the hinge's direction, mm for points),
	                     from the variation between the trial's blocks
	                     (blocks): the delete-a-block jackknife; where
	                     there are no blocks, se_noise; NaN beyond the
	                     model's parameters or on failure */
	double se_noise[BP_KNEE_MAXTHETA];  /* the noise's alone: sigma
	                     sqrt((S^-1)_ll), S the reduced normal matrix and
	                     sigma^2 the residual variance per unit weight,
	                     as if the frames' residuals were independent */
	enum bp_chain_blocks blocks;  /* what se's blocks are */
	size_t nblocks;   /* how many */
	size_t stride;    /* 1, or k: one frame in each run of k
	                     (max_frames, bp_chain_subsample()) */
	int rounds;       /* BP_CHAIN_W_TRIAL: reweighting rounds made */
	double shrink;    /* BP_CHAIN_W_TRIAL with a prior: its weight in
	                     the last round (1: the table's variances, scaled;
	                     0: the trial's); NaN without one */
	double sta_ref[BP_CHAIN_NDRV];  /* BP_CHAIN_MODEL_ANGLES: the drivers'
	                     means over the trial (rad) */
	int sta_on[BP_CHAIN_NDRV];  /* BP_CHAIN_MODEL_ANGLES: 1 for each
	                     driver in the model: one that moves 10 deg
	                     between its 5th and 95th percentiles, with at
	                     least 4 thigh markers (its coefficients 0
	                     otherwise) */
	double shank_var; /* BP_CHAIN_W_TRIAL: the shank cluster's error
	                     variance per coordinate (mm^2) from its own
	                     rigid fits; W_s = 1 / shank_var */
};



/*
 * Calibrate the parameters theta (knee.h: the spherical or universal
 * centre, the hinge's axis) of knee over a trial of nframes frames, thigh
 * markers Y (nframes x nt x 3, laboratory) and shank markers Z (nframes x
 * ns x 3), by least squares over theta and every frame's femur pose and q
 * together (a two-level least squares as Reinbolt et al. 2005, J Biomech
 * 38:621-626), from knee's current parameters (a functional estimate).
 * x, s, copts as bp_chain_create().  Frames are first fitted one by one
 * with the start parameters (bp_chain_frame(), in order); those that fail
 * are left out.  On BP_OK, knee's parameters are the fitted ones; the
 * hinge's point is the point of the fitted axis nearest the start point
 * (its position along the axis is not identifiable).  info may be NULL.
 * With o->max_frames, only bp_chain_subsample()'s frames are fitted.
 *
 * The standard errors (info->se): the delete-a-block jackknife of theta
 * over the trial's cycles (o->cycles, or found where the knee's first
 * coordinate rises through the middle of its range; at least 3, merged
 * into at most 20 blocks), or over 10 runs of frames with fewer cycles,
 * each deletion taken to first order (one Newton step of the reduced
 * problem); never below the noise's (info->se_noise).  They count what
 * varies between the blocks, not a bias that every cycle shares.
 *
 * With o->weighting BP_CHAIN_W_TRIAL, the weights come from the trial
 * (chaincal.c explains how): each thigh marker's mean displacement
 * (o->x_out) and error variance per femoral axis (weights in o->wc_out)
 * by o->max_rounds rounds of reweighted least squares, combined with
 * o->prior's variances by empirical Bayes shrinkage (info->shrink), the
 * shank cluster by its own rigidity (info->shank_var, W_s its inverse),
 * and with o->model BP_CHAIN_MODEL_ANGLES the markers' displacements
 * linear in the knee and hip angles (o->coef_out, info->sta_ref,
 * info->sta_on); copts' weights multiply them.  bp_chain_create() with
 * x_out, wc_out (w_thigh NULL), w_shank_cluster 1 / shank_var and
 * sta_coef, sta_ref fits the frames as the calibration did.  With
 * o->fit_theta 0 the knee's parameters are kept and only the frames are
 * fitted: the trial's weights alone, for any model (no standard errors).
 *
 * Failures come with a message in err (may be NULL).
 * BP_EINVAL: a model without calibration parameters (free, linkage) with
 * fit_theta, bad options or markers; BP_EDEGEN: no frame could be fitted, or the trial
 * does not determine theta (at the start parameters, a diagonal entry of
 * the reduced normal matrix below BP_CHAIN_SENS^2 times the sum of
 * the weights, or a pivot of its unit-diagonal Cholesky factor below
 * BP_CHAIN_RANK); BP_ENOCONV: not converged within max_iter (the joint
 * method: nor the nested one after it, info->fallback); BP_ENOMEM.  knee
 * is unchanged unless BP_OK or BP_ENOCONV (the best parameters found
 * then).
 */
/*
 * The frames a calibration with max_frames fits of a trial of nframes
 * (all when max_frames is 0 or at least nframes): one in each run of k =
 * ceil(nframes / max_frames) frames, at an offset within the run that the
 * golden ratio's multiples spread over it (i k + floor(frac(0.618... i)
 * k)), so that a periodic movement is sampled at all its phases (every
 * k-th frame would see only a few when k is near a multiple of half its
 * period).  bp_chain_subsample_count() is how many,
 * bp_chain_subsample() the index of the i-th, increasing.
 */
size_t bp_chain_subsample_count(size_t nframes, size_t max_frames);
size_t bp_chain_subsample(size_t nframes, size_t max_frames, size_t i);

int bp_chain_calibrate(struct bp_knee *knee, const double *x, size_t nt,
                       const double *s, size_t ns, const double *Y,
                       const double *Z, size_t nframes,
                       const struct bp_chain_opts *copts,
                       const struct bp_chain_calib_opts *o,
                       struct bp_chain_calib_info *info,
                       struct bp_error *err);

/* ---- functional parameters from a trial ----------------------------- */

/* What bp_chain_functional() measured. */
struct bp_chain_functional_info {
	size_t nframes;      /* frames whose two single-segment fits succeeded */
	int method;          /* 1: SARA (the hinge, or a centre on SARA's axis
	                        when SCoRE refused the trial), 2: SCoRE */
	int fallback;        /* 1: SCoRE refused (too little motion about a
	                        second axis) and the centre is SARA's point */
	int score_status;    /* SCoRE's status (BP_OK; -1: not run) */
	struct bp_sara sara; /* SARA's result (run for every model) */
	struct bp_score score; /* SCoRE's (spherical, universal) */
};

/*
 * The functional knee parameters of model m (hinge, spherical, universal)
 * from a trial's own relative motion: every frame's femur and tibia poses
 * from the single-segment SVD fits (bp_pose_svd(), unit weights) of the
 * thigh markers x (nt x 3, femur anatomical frame, mm) to Y (nframes x nt
 * x 3, laboratory) and of the shank markers s (ns x 3, tibia anatomical
 * frame) to Z; a frame where either fit fails is left out.  Then
 *   hinge      SARA (Ehrig et al. 2007, J Biomech 40:2150-2157,
 *              functional.h): u its axis in the femur frame, signed to
 *              point to the right (u_z >= 0: the femur frame's Z axis
 *              points right on both legs), c its point nearest the femur
 *              frame's origin (the epicondyles' midpoint);
 *   spherical, universal  SCoRE's centre in the femur frame (Ehrig et al.
 *              2006, J Biomech 39:2798-2809); when SCoRE refuses the
 *              trial because the knee turned about one axis only (gait:
 *              flexion), the centre is SARA's point (info->fallback),
 *              where the centre is determined across the axis but not
 *              along it.
 * fo (NULL: bp_functional_opts_default()) passes the methods' options
 * (min_rom, max_ratio); its ref and side are set here.  The assumptions
 * are the methods': rigid clusters and a fixed axis or centre, so soft
 * tissue artifact biases the result (the trial-wide calibration,
 * bp_chain_calibrate(), starts from it and removes much of that bias).
 * BP_OK: p holds the model and the parameters; BP_EINVAL (a model without
 * such parameters, nt or ns below 3, no frames); BP_EDEGEN (no frame
 * with both fits; SARA refused the trial: too little motion, or a second
 * axis of rotation nearly as large, info->sara.rom and ratio say which);
 * BP_ENOMEM; with a message in err (may be NULL).  p is unchanged unless
 * BP_OK; info (may be NULL) holds what was measured.
 */
int bp_chain_functional(struct bp_knee_params *p, enum bp_knee_model m,
                        const double *x, size_t nt, const double *s,
                        size_t ns, const double *Y, const double *Z,
                        size_t nframes, const struct bp_functional_opts *fo,
                        struct bp_chain_functional_info *info,
                        struct bp_error *err);

/* How well a calibration determined the knee (info->se): the hinge's
 * direction (rad, the hypotenuse of its two standard errors) in *dir and
 * position (mm, of its two) in *pos; a centre's position (mm, of its
 * three) in *pos and *dir NaN.  NaN where the standard errors are. */
void bp_chain_calib_se_size(const struct bp_chain_calib_info *info,
                            enum bp_knee_model m, double *dir, double *pos);

/* ---- the parameters' file (chainest --save-params, --params) --------- */

/*
 * A 'kneeparams' table: one row per trial, the trial's number ("trial"),
 * the knee's parameters by their names (bp_knee_params_name()), the
 * calibration's standard errors se1..seK (K = bp_knee_ntheta()), rms0,
 * rms, frames, se_noise1..se_noiseK and cycles (its blocks, 0 for runs of
 * frames), NaN where no calibration gave them; '# model:' names the model.
 * bp_chain_params_begin() writes the header on w (provenance, may be NULL:
 * a '# provenance:' line), bp_chain_params_row() one row (cal NULL: no
 * calibration ran; se_known 0: it ran and its result was refused, so that
 * its standard errors are NaN).  They return the writer's status.
 */
struct bp_writer;
int bp_chain_params_begin(struct bp_writer *w, enum bp_knee_model model,
                          const char *provenance);
int bp_chain_params_row(struct bp_writer *w, long trial,
                        const struct bp_knee_params *p,
                        const struct bp_chain_calib_info *cal, int se_known);

/* A 'kneeparams' file read whole: its rows' parameters. */
struct bp_chain_paramfile {
	size_t n;                   /* rows */
	struct bp_knee_params *p;   /* n of them, of the model asked for */
	char *model;                /* the file's '# model:' (NULL: none) */
};

/*
 * Read the parameters of model m from the 'kneeparams' file path (NULL or
 * "-": standard input); the messages name path as given.  BP_OK: f holds
 * at least one row.  BP_EINVAL: the file's model is not m (f->model holds
 * the file's, NULL when it names none; err: "PATH: the parameters are of
 * the 'X' model, not of the 'Y' model"); BP_EPARSE, BP_ETRUNC, BP_EIO:
 * the file cannot be read as one ("PATH:LINE: expected a 'kneeparams'
 * stream, got a 'K' stream"; "PATH:LINE: parameter 'cx' is missing", a
 * row without that column or with a value that is not finite; "PATH: no
 * row of parameters"; the reader's own); BP_ENOMEM.  err (may be NULL)
 * says which; f->n is 0 on failure.  Free f with bp_chain_paramfile_free()
 * in either case.
 */
int bp_chain_params_read(struct bp_chain_paramfile *f, const char *path,
                         enum bp_knee_model m, struct bp_error *err);
void bp_chain_paramfile_free(struct bp_chain_paramfile *f);

#pragma GCC visibility pop

#endif
