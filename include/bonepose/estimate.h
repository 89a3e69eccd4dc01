/*
 * estimate.h - bone pose estimators as library objects.
 *
 * An estimator is created once for a segment, from a method, the static
 * (reference) positions of the segment's cluster markers and options; it
 * then takes one frame of marker positions at a time and returns the pose
 * of the segment's technical frame, a status saying why a frame could not
 * be solved, and diagnostics.  The object owns what carries from the
 * static and from frame to frame:
 *   - the calibration: the technical frame of the static cluster, the
 *     geometric method's side of the plane, PCTa's reference moments;
 *   - PCT's axis continuity: axes matched to the previous frame, and at a
 *     first frame (or after a failure) the relabelling of the principal
 *     axes that carries the static cluster closest to the markers;
 *   - PCTa's warm start from the previous frame's masses.
 *
 * The pose returned is that of the technical frame in the laboratory.  The
 * rigid motion from the static posture to the current one,
 * D = P T0^-1 (bp_est_motion()), carries any point given in the static's
 * laboratory coordinates, such as an anatomical landmark calibrated in the
 * static, to its estimate in the current frame.
 *
 * Methods (Cereatti, Della Croce & Cappozzo 2006): the four-marker
 * geometric frame (bonepose(7), CONVENTIONS), the weighted least-squares
 * rigid fit of the static cluster by the SVD of the cross-covariance
 * (Soderkvist & Wedin 1993, with the reflection correction), and the point
 * cluster technique, the principal axes of the cluster's inertia with
 * unit (PCTu) or adjusted (PCTa) masses (Andriacchi et al. 1998).  A
 * multi-segment estimator (a chain of segments through a joint model,
 * chain.h) reports its frames with the same enum bp_est_status and
 * struct bp_est_diag.
 */
#ifndef BONEPOSE_ESTIMATE_H
#define BONEPOSE_ESTIMATE_H

#include <stddef.h>

#include "bonepose/error.h"
#include "bonepose/geom.h"

#pragma GCC visibility push(default)

/* The 3x3 SVD and symmetric eigen-decompositions of the SVD and PCT fits
 * (bp_est_opts.linalg). */
enum bp_linalg {
	BP_LINALG_NATIVE = 0, /* hand-written Jacobi methods, several times
	                         faster for 3x3 */
	BP_LINALG_LAPACK = 1  /* LAPACK dgesvd and dsyev, the reference */
};

/* Two inertia eigenvalues whose ratio is below this are flagged as too
 * close to define their axes reliably (bp_est_diag.close). */
#define BP_PCT_CLOSE 1.01

/* Options of the PCTa mass adjustment (Cereatti et al. 2006): the masses
 * that make the inertia's sum of squared moments that of the static. */
struct bp_pcta_opts {
	double mmin, mmax;  /* bounds of each mass (total fixed at n) */
	double tol;         /* converged when |Lambda/Lambda0 - 1| <= tol */
	int maxeval;        /* evaluations of the objective, at most */
	int warm;           /* start from the previous frame's masses
	                       (clamped into the bounds), not unit masses */
};
/* mmin 0.1, mmax 10, tol 1e-9, maxeval 500, warm 0. */
void bp_pcta_opts_default(struct bp_pcta_opts *o);
/* NLopt's name of a result code (bp_est_diag.nlopt_status), for
 * messages: "roundoff-limited", "maximum evaluations reached", ... */
const char *bp_pcta_status_str(int nlopt_status);

enum bp_est_method {
	BP_EST_GEOMETRIC = 0,  /* four markers in the roles of the paper's
	                          ATH1, ATH2, LTH3, PTH1 */
	BP_EST_SVD,            /* weighted least-squares rigid fit */
	BP_EST_PCTU,           /* principal axes, unit masses */
	BP_EST_PCTA            /* principal axes, adjusted masses */
};

/* "geometric", "svd", "pctu", "pcta"; NULL for an unknown method. */
const char *bp_est_method_name(enum bp_est_method m);
/* The method named name: BP_OK, or BP_EINVAL for an unknown name. */
int bp_est_method_parse(const char *name, enum bp_est_method *m);
/* The methods' names in the order of enum bp_est_method, NULL-terminated
 * (for an option's choices). */
const char *const *bp_est_method_names(void);

/* bp_est_method_info.flags: what a method takes and needs. */
#define BP_EST_WEIGHTED 1u  /* marker weights (bp_est_opts.weights) */
#define BP_EST_LINALG 2u    /* a 3x3 decomposition (bp_est_opts.linalg) */
#define BP_EST_MASSES 4u    /* the mass adjustment: bp_est_opts.pcta and
                               pcta_min, its fewest markers */
#define BP_EST_WHOLE 8u     /* every marker in every frame */

/*
 * What a program needs to know of a method, so that its options, columns
 * and messages follow the method without naming it.
 */
struct bp_est_method_info {
	const char *name;       /* "svd" */
	unsigned flags;         /* BP_EST_WEIGHTED, ... */
	size_t nmarkers;        /* exactly this many markers (0: any) */
	const char *roles;      /* nmarkers != 0: the markers' roles, in the
	                           paper's names ("ATH1,ATH2,LTH3,PTH1") */
	const char *frame;      /* what the technical frame is ("principal
	                           axes of inertia") */
	const char *degenerate; /* a BP_EST_DEGENERATE frame, in words ("the
	                           usable markers are (nearly) collinear") */
	const char *missing;    /* why a BP_EST_MISSING frame is one (NULL:
	                           no more to say) */
	const char *few;        /* a cluster below bp_est_min_markers():
	                           why, and what to do (NULL: no more) */
	size_t ndiag;           /* its diagnostic values
	                           (bp_est_diag_values()) */
};
/* The method's row of the table; NULL for an unknown method. */
const struct bp_est_method_info *bp_est_method_info(enum bp_est_method m);

/* Why a frame could not be estimated (its pose is then NaN). */
enum bp_est_status {
	BP_EST_OK = 0,
	BP_EST_MISSING,     /* a marker the method needs in every frame is
	                       missing (geometric, PCT): diag.marker */
	BP_EST_TOO_FEW,     /* fewer usable markers than the method needs
	                       (SVD: 3): diag.nused */
	BP_EST_DEGENERATE,  /* the markers define no frame: coincident,
	                       collinear, or (PCT) two equal principal
	                       moments */
	BP_EST_NOCONV,      /* an iterative part did not converge (PCTa's
	                       mass adjustment): diag.nlopt_status */
	BP_EST_RANGE,       /* a coordinate beyond BP_EST_COORD_MAX:
	                       diag.marker, diag.coord */
	BP_EST_RESIDUAL     /* the fit's RMS residual exceeds the limit of
	                       the options (diag.rms) */
};
/* A short phrase for the status ("too few markers"). */
const char *bp_est_status_str(enum bp_est_status s);

/* A marker coordinate beyond this (mm: a million km, far beyond any
 * laboratory, far below where the fits' sums of squares overflow) makes
 * its frame BP_EST_RANGE. */
#define BP_EST_COORD_MAX 1e12

/* PCTa is refused on clusters smaller than this by default (the paper
 * found the minimisation unsuccessful with four markers). */
#define BP_EST_PCTA_MIN 5

/* What one frame's estimation tells besides the pose.  Fields that do not
 * apply to the method, or could not be computed, are NaN (doubles) or 0. */
struct bp_est_diag {
	double rms;          /* RMS distance, mm, of the static cluster carried
	                        by the estimated frame from the markers with
	                        finite coordinates (weighted by the SVD
	                        weights); NaN unless the fit succeeded */
	size_t nfinite;      /* cluster markers with finite coordinates */
	size_t nused;        /* markers that entered the fit (SVD: finite and
	                        of weight above 0) */
	size_t marker;       /* BP_EST_MISSING, BP_EST_RANGE: the index of the
	                        marker (in the static's order) */
	double coord;        /* BP_EST_RANGE: that marker's largest coordinate */
	double eig[3];       /* PCT: the principal moments along the frame's
	                        x, y, z axes (mass mm^2) */
	int close;           /* PCT: 1 if two moments are within BP_PCT_CLOSE */
	double pcta_resid;   /* PCTa: Lambda / Lambda0 - 1 at the solution */
	int pcta_evals;      /* PCTa: objective evaluations (-1: the mass
	                        adjustment did not run) */
	int nlopt_status;    /* PCTa: NLopt's result code */
};

struct bp_est_opts {
	enum bp_est_method method;
	const double *weights;    /* SVD: one weight >= 0 per marker, in the
	                             static's order (NULL: all 1); copied */
	size_t pcta_min;          /* PCTa: the fewest markers accepted
	                             [BP_EST_PCTA_MIN] */
	struct bp_pcta_opts pcta; /* PCTa: bounds, tolerance, warm start */
	double max_rms;           /* a frame whose RMS residual exceeds this
	                             (mm) is BP_EST_RESIDUAL [Inf: no limit] */
	int diagnostics;          /* 1: compute diag.rms (and PCT's diag.eig)
	                             for every frame; 0: only when the residual
	                             limit needs it (a few per cent faster) [1] */
	enum bp_linalg linalg;    /* the 3x3 SVD and eigen-decompositions
	                             (enum bp_linalg) [BP_LINALG_NATIVE] */
};
/* SVD, no weights, pcta_min BP_EST_PCTA_MIN, bp_pcta_opts_default(), no
 * residual limit, diagnostics on, the native decompositions. */
void bp_est_opts_default(struct bp_est_opts *o);

/* The fewest markers the method of o accepts: 3, the exact count of a
 * method of roles, or pcta_min for one with BP_EST_MASSES. */
size_t bp_est_min_markers(const struct bp_est_opts *o);

/* The names of the diagnostic values, in their order: "rms", "nused",
 * "eig1", "eig2", "eig3", "close", "pcta_resid", "pcta_evals"; a method
 * has the first bp_est_method_info.ndiag of them. */
#define BP_EST_NDIAG 8
extern const char *const bp_est_diag_names[BP_EST_NDIAG];

struct bp_est;

/*
 * Create an estimator from the static positions x of n cluster markers
 * (n x 3, mm, laboratory) and the options, and calibrate it: the static
 * technical frame T0 (SVD: the laboratory frame itself), the geometric
 * side, PCTa's Lambda0.  For the geometric method, x holds the markers in
 * the roles of ATH1, ATH2, LTH3, PTH1 in that order (n = 4).
 * Returns BP_OK; otherwise *e is NULL and err says why: BP_EINVAL (the
 * wrong number of markers for the method, a NaN static position, a
 * negative weight), BP_EDEGEN (the static cluster defines no frame of the
 * method: coincident, collinear, or for PCT two equal principal moments,
 * or for the geometric method a side rule that decides nothing) or
 * BP_ENOMEM.
 */
int bp_est_create(struct bp_est **e, const struct bp_est_opts *o,
                  const double *x, size_t n, struct bp_error *err);
void bp_est_free(struct bp_est *e);

enum bp_est_method bp_est_method(const struct bp_est *e);
size_t bp_est_nmarkers(const struct bp_est *e);
/* The static technical frame T0, in the laboratory. */
const struct bp_pose *bp_est_static_frame(const struct bp_est *e);

/*
 * Estimate one frame from the current positions y (n x 3, the static's
 * marker order; NaN for a missing marker).  P receives the technical
 * frame's pose (NaN unless BP_EST_OK); diag (may be NULL) what is known of
 * the fit.  A failed frame leaves the state as the last frame solved left
 * it: PCT's axes follow that frame, and after a PCTa frame that did not
 * converge the next starts from unit masses.
 */
enum bp_est_status bp_est_frame(struct bp_est *e, const double *y,
                                struct bp_pose *P, struct bp_est_diag *diag);

/* The coordinates of p (a point of the static, laboratory) in the static
 * technical frame: bp_pose_apply(out, &P, local) carries it to a frame
 * whose technical frame is P, as a landmark calibrated in the static. */
void bp_est_local(const struct bp_est *e, const double p[3],
                  double local[3]);

/* The frame's diagnostic values, as named by bp_est_diag_names, into
 * out (bp_est_method_info.ndiag of them): the RMS residual, the markers
 * with finite coordinates, PCT's moments and closeness flag (NaN unless
 * the frame was solved), PCTa's residual and evaluations (NaN when the
 * adjustment did not run). */
void bp_est_diag_values(const struct bp_est *e, enum bp_est_status st,
                        const struct bp_est_diag *d, double *out);

/* Forget the previous frame (a new trial begins): the next frame is
 * estimated as a first one. */
void bp_est_reset(struct bp_est *e);

/* The motion D = P T0^-1 from the static posture to the estimated frame:
 * bp_pose_apply(out, D, p) carries point p of the static to the current
 * frame.  NaN when P is. */
void bp_est_motion(const struct bp_est *e, const struct bp_pose *P,
                   struct bp_pose *D);

#pragma GCC visibility pop

#endif
