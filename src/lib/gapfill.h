/*
 * gapfill.h - filling the gaps of marker trajectories: runs of missing
 * (NaN) samples of a series or of a marker, filled by linear
 * interpolation or by a cubic spline through the valid samples around
 * them, or, for a marker of a cluster, by carrying it rigidly with the
 * other markers of the cluster (the "rigid body fill" of motion-capture
 * software).  Nothing is ever extrapolated in time.
 *
 * Layout.  A trajectory is m samples (frames) of dim values each: sample
 * i is x[i stride], ..., x[i stride + dim - 1] (stride >= dim).  A series
 * is dim 1; a marker is dim 3 (x, y, z in mm), so that an m x 3 array has
 * stride 3 and a marker in a frame-major table of many markers has the
 * row width as stride.  A sample is missing when any of its values is not
 * finite (NaN); a gap is a maximal run of missing samples.  Samples are
 * equally spaced in time, so interpolation is in the sample index.
 *
 * Memory: the functions allocate their work memory and free it before
 * returning (BP_ENOMEM when that fails, the data then untouched); the
 * caller owns every array passed in.  Nothing prints or exits.
 */
#ifndef BONEPOSE_GAPFILL_H
#define BONEPOSE_GAPFILL_H

#include <stddef.h>

/* No limit on the length of the gaps to fill. */
#define BP_GAPFILL_NOLIMIT ((size_t)-1)

/* A gap: samples start .. start + len - 1 are missing, the samples just
 * before and after it (if any) are not. */
struct bp_gap {
	size_t start;  /* first missing sample */
	size_t len;    /* number of missing samples, >= 1 */
};

/*
 * The gaps of the trajectory x (m samples of dim values, stride >= dim >=
 * 1), in order.  Writes the first cap of them to gaps (gaps may be NULL
 * when cap is 0) and returns how many there are, so that a caller can
 * count first and then allocate.  Returns 0 for bad arguments (x NULL,
 * dim 0 or stride < dim).
 */
size_t bp_gapfill_find(const double *x, size_t m, size_t stride, size_t dim,
                       struct bp_gap *gaps, size_t cap);

enum bp_gapfill_method {
	BP_GAPFILL_LINEAR = 0, /* the straight line between the samples that
	                          bound the gap */
	BP_GAPFILL_SPLINE = 1  /* a natural cubic spline (GSL's
	                          gsl_interp_cspline) through up to `window`
	                          valid samples on each side of the gap */
};

struct bp_gapfill_opts {
	int method;      /* enum bp_gapfill_method (default spline) */
	size_t maxlen;   /* gaps of at most maxlen samples are filled
	                    (default 10; BP_GAPFILL_NOLIMIT: all) */
	size_t window;   /* spline: valid samples used on each side of a gap
	                    (default 10; at least 2) */
};

/* Spline, maxlen 10, window 10. */
void bp_gapfill_opts_default(struct bp_gapfill_opts *o);

/* What bp_gapfill_fill() did; gaps = filled_linear + filled_spline +
 * left_edge + left_long. */
struct bp_gapfill_diag {
	size_t gaps;            /* gaps found */
	size_t filled_spline;   /* gaps filled by the spline */
	size_t filled_linear;   /* gaps filled by linear interpolation */
	size_t spline_fallback; /* of filled_linear, gaps where the spline was
	                           asked but a side had fewer than 2 valid
	                           samples before the next gap */
	size_t samples_filled;  /* samples filled */
	size_t left_edge;       /* gaps left because they touch the first or
	                           the last sample (no extrapolation) */
	size_t left_long;       /* gaps left because they are longer than
	                           maxlen */
	size_t samples_left;    /* samples still missing */
};

/*
 * Fill the gaps of x (layout above) in place.  A gap of at most maxlen
 * samples that has a valid sample on both sides is filled, all dim values
 * of each sample together; a gap touching either end of the trajectory,
 * or longer than maxlen, is left, and every value of its samples is set
 * to NaN (a sample with one NaN coordinate is missing as a whole).
 *   - Linear: x(i) = x(a) + (i - a) (x(b) - x(a)) / (b - a), a and b the
 *     valid samples that bound the gap; exact on a straight line.
 *   - Spline: the natural cubic spline, in the sample index, through the
 *     up to `window` valid samples on each side that come before the
 *     neighbouring gap or end (only original samples: a gap filled
 *     before is never used as data), each coordinate on its own.  With
 *     window samples on each side the natural end conditions, far from
 *     the gap, do not reach it (their effect falls by about 3.7 per
 *     sample).  When a side has fewer than 2 such samples, the gap is
 *     filled linearly (counted in spline_fallback).
 * Accuracy.  The spline's error across a gap of L samples is about that
 * of cubic Hermite interpolation, (L + 1)^4 / 384 times the largest
 * fourth derivative (per sample^4), measured up to 15 % more; linear
 * interpolation's is (L + 1)^2 / 8 times the second derivative.  On a
 * smooth 100 Hz walking-like trajectory (1 Hz harmonics of 3 to 80 mm on
 * a 1.3 m/s progression, check_gapfill.c) 10-sample gaps are restored
 * within 0.09 mm by the spline and 5.4 mm linearly; a 25 mm harmonic at
 * 2 Hz alone costs the spline 0.27 mm, and on a leg of two 400 mm
 * segments driven by the normative hip and knee curves
 * (data/gait-normative.tsv) it errs by up to 2.7 mm 350 mm down the
 * thigh and 8.2 mm at the ankle (linear: 18 and 48 mm).  The spline passes
 * through the samples next to the gap and takes its slopes from them, so
 * it carries their noise into the gap amplified: white noise of SD s
 * becomes about 3.7 s RMS in a 10-sample gap (linear: 0.8 s).
 * opts NULL: defaults; diag may be NULL.
 * Returns BP_OK; BP_EINVAL (x untouched) for x NULL with m > 0, dim 0,
 * stride < dim, an unknown method, maxlen 0 or window < 2; BP_ENOMEM.
 */
int bp_gapfill_fill(double *x, size_t m, size_t stride, size_t dim,
                    const struct bp_gapfill_opts *opts,
                    struct bp_gapfill_diag *diag);

/* ---- rigid-body fill --------------------------------------------------- */

struct bp_rigid_opts {
	size_t maxlen;  /* gaps of at most maxlen frames are filled (default
	                   BP_GAPFILL_NOLIMIT) */
	size_t nref;    /* frames used on each side of a gap to learn the
	                   marker's place in the cluster (default 10; >= 1) */
};

/* maxlen BP_GAPFILL_NOLIMIT, nref 10. */
void bp_rigid_opts_default(struct bp_rigid_opts *o);

/* What bp_gapfill_rigid() did. */
struct bp_rigid_diag {
	size_t gaps;            /* gaps of the target */
	size_t gaps_filled;     /* gaps with every frame filled */
	size_t gaps_partial;    /* gaps with some frames filled, some left */
	size_t gaps_nocontext;  /* gaps left whole: no frame next to them
	                           where the target and 3 non-collinear
	                           donors are seen */
	size_t gaps_long;       /* gaps left because longer than maxlen */
	size_t frames_filled;
	size_t frames_nodonors; /* frames of gaps with context left NaN:
	                           fewer than 3 non-collinear donors seen */
	double spread;          /* the largest, over the gaps filled, RMS
	                           distance (mm) of the target's cluster
	                           coordinates in the context frames from
	                           their mean: 0 on a rigid cluster, a measure
	                           of how far the fill can be trusted; NaN if
	                           no gap was filled */
};

/*
 * Fill the gaps of the marker TARGET (m frames, frame i at
 * target[i stride .. i stride + 2], mm) from the NDONORS markers
 * donors[0..ndonors-1] of the same cluster, in the same layout and
 * stride (for example pointers to columns of one frame-major table).  No
 * donor may alias the target.  For each gap of the target (frames
 * where one of its coordinates is not finite) of at most maxlen frames:
 *   1. The context is up to nref frames on each side of the gap where the
 *      target is seen (stopping at its neighbouring gap or the trial's
 *      end).  A donor configuration X is taken from the context frame
 *      that sees the most donors, then each context frame's pose P_f is
 *      fitted to X (bp_pose_svd(): least squares, >= 3 non-collinear
 *      donors seen in both), X is replaced by the mean of the donors
 *      brought back into the cluster frame, P_f^-1 d_j(f), over the
 *      context frames, and the poses are fitted again.
 *   2. The target's place in the cluster, q = P_f^-1 t(f), is averaged
 *      (the least-squares estimate given the poses) over the context
 *      before the gap (q_b, at the mean frame index t_b of that context)
 *      and after it (q_a at t_a).
 *   3. In each gap frame g with >= 3 non-collinear donors seen, the pose
 *      P_g is fitted to X and t(g) = P_g q(g), where q(g) is interpolated
 *      linearly in time between (t_b, q_b) and (t_a, q_a), so that a
 *      marker drifting steadily on a deforming cluster is followed and
 *      joins at both ends (t_b < g < t_a: no extrapolation), or is the
 *      one side's q at the trial's ends.  Frames with fewer donors stay
 *      NaN; nothing is carried past them.
 * The fill is exact (to rounding, 1e-9 mm) on a rigid cluster.  Gaps at
 * the ends of the trial are filled as well from the one side's context:
 * this is no extrapolation in time, the donors seen in the frame give the
 * position.  diag may be NULL; opts NULL: defaults.
 * Returns BP_OK; BP_EINVAL (target untouched) for target NULL with
 * m > 0, a NULL donor, ndonors < 3, stride < 3, maxlen 0 or nref 0;
 * BP_ENOMEM.
 */
int bp_gapfill_rigid(double *target, const double *const *donors,
                     size_t ndonors, size_t m, size_t stride,
                     const struct bp_rigid_opts *opts,
                     struct bp_rigid_diag *diag);

/* ---- streaming: the gaps of many points, row by row -------------------- */

/*
 * The streaming gap filler fills the gaps of chosen points of a table
 * that arrives one row at a time (a stream), in memory bounded by the
 * longest gap it fills and the context each method needs, not by the
 * number of rows.  Each gap is filled, once its end and the context after
 * it have arrived, by bp_gapfill_fill() or bp_gapfill_rigid() applied to
 * that gap alone (a slice of the rows from its context before to its
 * context after), so the values are those the whole-table functions give:
 * bit for bit for linear and spline fills, to rounding (1e-9 mm) for the
 * rigid fill, whose context means are taken over shifted frame indices.
 * Only original samples are ever read as data: a filled gap of a donor,
 * or of the point itself, is never used to fill another.  Unlike
 * bp_gapfill_rigid(), the streaming filler never fills a gap that
 * touches the first or last row of the table, by any method: the
 * marker's place in its cluster would then be held from one side only,
 * and no drift followed.
 * Rows are full rows of the table (ncols values each); the filler copies
 * them, and gives them back in order, with the gaps filled (or left NaN
 * in all three coordinates), as soon as no gap that could still be
 * filled covers them.  Memory: two copies of about maxlen + 2 context + 2
 * rows (context = the largest window or nref used).
 */

/* Methods of the streaming filler beyond enum bp_gapfill_method. */
#define BP_GAPFILL_RIGID 2   /* bp_gapfill_rigid() from the point's donors */
#define BP_GAPFILL_NONE (-1) /* no fallback */

/* How the gaps of one point are filled. */
struct bp_gapfill_point {
	size_t col;            /* column of the point's x; y and z follow */
	int method;            /* BP_GAPFILL_LINEAR, _SPLINE or _RIGID */
	int fallback;          /* _RIGID: what fills a gap the rigid fill
	                          cannot fill in every frame (too few donors
	                          seen): _LINEAR, _SPLINE or BP_GAPFILL_NONE
	                          (those frames stay NaN) */
	const size_t *donors;  /* _RIGID: the columns of the donors' x (the
	                          other markers of the cluster); the array
	                          must live as long as the filler */
	size_t ndonors;        /* _RIGID: at least 3 */
};

struct bp_gapfill_stream_opts {
	size_t maxlen;  /* gaps of at most maxlen rows are filled (>= 1) */
	size_t window;  /* spline: valid samples used on each side (>= 2) */
	size_t nref;    /* rigid: context frames on each side (>= 1) */
};

/* maxlen 10, window 10, nref 10 (those of bp_gapfill_opts_default() and
 * bp_rigid_opts_default()). */
void bp_gapfill_stream_opts_default(struct bp_gapfill_stream_opts *o);

/* What the streaming filler did, over all its points (gaps are counted
 * when decided; after bp_gapfill_stream_end() every gap is). */
struct bp_gapfill_stream_diag {
	size_t gaps;             /* gaps found */
	size_t filled_linear;    /* gaps filled linearly (as asked) */
	size_t filled_spline;    /* gaps filled by the spline */
	size_t spline_as_linear; /* spline asked, a side had fewer than 2
	                            samples: filled linearly */
	size_t filled_rigid;     /* gaps filled by the rigid fill, every
	                            frame */
	size_t filled_fallback;  /* rigid gaps filled by the fallback */
	size_t partial_rigid;    /* rigid gaps filled in some frames only (no
	                            fallback): the others stay NaN */
	size_t left_edge;        /* gaps left: they touch the first or last
	                            row (no extrapolation) */
	size_t left_long;        /* gaps left: longer than maxlen */
	size_t left_nodonors;    /* rigid gaps left: no frame with 3
	                            non-collinear donors and context */
	size_t samples_filled;   /* samples (rows of a point) filled */
	size_t samples_left;     /* samples of gaps left, in whole or part */
	double rigid_spread;     /* the largest bp_rigid_diag spread (mm) over
	                            the gaps filled rigidly; NaN if none */
};

struct bp_gapfill_stream;

/*
 * A filler for rows of NCOLS values and the NPTS points pts[0..npts-1]
 * (copied; donors arrays are not).  opts NULL: defaults.
 * Returns BP_OK and *s; BP_EINVAL (*s NULL) for npts 0, a point whose
 * columns go past ncols, an unknown method or fallback, a rigid point
 * with fewer than 3 donors, a donor column past ncols or equal to the
 * point's, or options out of range; BP_ENOMEM.
 */
int bp_gapfill_stream_new(struct bp_gapfill_stream **s, size_t ncols,
                          const struct bp_gapfill_point *pts, size_t npts,
                          const struct bp_gapfill_stream_opts *opts);
void bp_gapfill_stream_free(struct bp_gapfill_stream *s);

/* Append the next row (ncols values, copied).  BP_OK, BP_EINVAL after
 * bp_gapfill_stream_end(), or BP_ENOMEM. */
int bp_gapfill_stream_push(struct bp_gapfill_stream *s, const double *row);

/* The table has ended: decide its last gaps (those open touch the end).
 * BP_OK or BP_ENOMEM. */
int bp_gapfill_stream_end(struct bp_gapfill_stream *s);

/* The next finished row into row (ncols values): 1 if one was written, 0
 * if none is ready yet (push more, or after the end every row has been
 * given). */
int bp_gapfill_stream_pop(struct bp_gapfill_stream *s, double *row);

void bp_gapfill_stream_diag(const struct bp_gapfill_stream *s,
                            struct bp_gapfill_stream_diag *d);
/* Samples of point k filled and left so far. */
void bp_gapfill_stream_point(const struct bp_gapfill_stream *s, size_t k,
                             size_t *filled, size_t *left);

#endif
