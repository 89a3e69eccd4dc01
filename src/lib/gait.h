/*
 * gait.h - gait events from foot markers and time normalisation of gait
 * cycles.
 *
 * Events by the coordinate-based method of Zeni, Richards & Higginson
 * (2008, Gait Posture 27:710-714): along the direction of progression, a
 * heel strike is a maximum of the heel marker's position relative to the
 * pelvis (the sacrum, or the centre of the pelvis markers: the foot is
 * farthest ahead), a toe off a minimum of the toe marker's relative
 * position (the foot farthest behind).  The direction of progression is
 * that of the pelvis's mean horizontal velocity over the trial, whatever
 * its heading (not only along laboratory X); this supposes a straight
 * walk, and on a treadmill, where the pelvis hardly travels, the
 * direction must be given.  Peaks are found robustly to noise (a minimum
 * separation and a minimum prominence, below) and refined between frames
 * by the parabola through the peak sample and its two neighbours.
 * Measured on synthetic walks (check_gait.c, 100 Hz, asymmetric peaks):
 * events within 0.003 frame without noise; with 0.3 mm of noise on every
 * coordinate within 0.84 frame unfiltered, and with 2 mm filtered first
 * (bp_filter_zerolag() at 6 Hz) within 0.58 frame: filter before finding
 * events.
 *
 * Layout: marker trajectories are m frames, frame i at p[i stride],
 * p[i stride + 1], p[i stride + 2] (mm, laboratory frame, Y up:
 * conventions.md), NaN when missing; an m x 3 array has stride 3, a
 * marker in a frame-major table of many has the row width.  Frames are
 * sampled at fs Hz.  Events are fractional frame indices (frame 0 is the
 * first; event time = time of frame 0 + index / fs for uniform sampling).
 * Nothing prints or exits; work memory is allocated and freed within each
 * call (BP_ENOMEM), output arrays belong to the caller.
 */
#ifndef BONEPOSE_GAIT_H
#define BONEPOSE_GAIT_H

#include <stddef.h>

/* Points of a normalised cycle: 0, 1, ..., 100 % of the cycle. */
#define BP_GAIT_NPOINTS 101

/* Samples beyond each end of a cycle that its spline goes through. */
#define BP_GAIT_MARGIN 8

/* A mean horizontal pelvis speed below this (mm/s) defines no direction
 * of progression. */
#define BP_GAIT_MINSPEED 100.0

/*
 * The direction of progression: the unit horizontal (Y = 0) vector of the
 * pelvis's mean velocity, from its first to its last seen frame, and in
 * *speed (if not NULL) that mean horizontal speed (mm/s).
 * Returns BP_OK; BP_EDEGEN (dir NaN) when fewer than two frames are seen
 * or the speed is below BP_GAIT_MINSPEED; BP_EINVAL for NULL pointers,
 * stride < 3 or fs not positive and finite.
 */
int bp_gait_direction(double dir[3], double *speed, const double *pelvis,
                      size_t m, size_t stride, double fs);

/*
 * The foot's position relative to the pelvis along dir:
 * h[i] = (foot(i) - pelvis(i)) . dir (mm), NaN where either is missing; h
 * holds m doubles (caller-owned, contiguous).  dir is used as given (pass
 * a unit vector).  Returns BP_OK or BP_EINVAL (NULL pointers, stride < 3,
 * non-finite dir).
 */
int bp_gait_relative(double *h, const double *foot, const double *pelvis,
                     size_t m, size_t stride, const double dir[3]);

/*
 * Peaks of the series h (m samples, contiguous): maxima for sign +1,
 * minima for sign -1.  Sample i is a peak when, with s = sign:
 *   - s h[i-1] < s h[i] >= s h[i+1], all three finite (so never the first
 *     or last sample, and the first sample of a plateau);
 *   - no finite sample within minsep samples on either side is beyond it
 *     (s h[j] > s h[i]), nor equal to it earlier (one peak per plateau);
 *   - on each side within minsep samples, h comes back by at least
 *     prominence: some finite j with s (h[i] - h[j]) >= prominence (so a
 *     noise wiggle or a peak cut by the end of the trial is not one).
 * Each peak is refined by the parabola through samples i - 1, i, i + 1:
 * i + (h[i-1] - h[i+1]) / (2 (h[i-1] - 2 h[i] + h[i+1])), within half a
 * sample of i.  The first cap of them (in increasing order) are written
 * to ev and *n receives how many there are (call with cap 0 to count).
 * Returns BP_OK or BP_EINVAL (h or n NULL, ev NULL with cap > 0, sign not
 * +-1, minsep 0, prominence negative or not finite).
 */
int bp_gait_peaks(double *ev, size_t cap, size_t *n, const double *h,
                  size_t m, int sign, size_t minsep, double prominence);

struct bp_gait_opts {
	double dir[3];      /* direction of progression (made horizontal and
	                       unit); all 0 (the default): bp_gait_direction()
	                       of the pelvis */
	double minsep;      /* least time between two events of one kind, s
	                       (default 0.5: walking strides last 0.8 to
	                       1.4 s, running ones from 0.6 s) */
	double prominence;  /* least fall of the relative position on both
	                       sides of a peak within minsep, mm; 0 (the
	                       default): 10 % of its range over the trial */
};

/* dir 0, minsep 0.5 s, prominence 0 (automatic). */
void bp_gait_opts_default(struct bp_gait_opts *o);

/*
 * Heel strikes (Zeni et al. 2008): the peaks (bp_gait_peaks(), sign +1)
 * of the heel's position relative to the pelvis along the direction of
 * progression, with minsep = round(opts->minsep fs) frames and the
 * prominence of opts.  Writes the first cap strikes (fractional frame
 * indices, increasing) to ev and their number to *n; dir (NULL or 3
 * doubles) receives the direction used.  opts NULL: defaults.
 * Returns BP_OK (possibly with *n = 0); BP_EDEGEN when the direction
 * cannot be found (bp_gait_direction()) or the relative position has no
 * two finite samples; BP_EINVAL for bad arguments (as above, and minsep
 * under one frame); BP_ENOMEM.
 */
int bp_gait_heel_strikes(double *ev, size_t cap, size_t *n,
                         const double *heel, const double *pelvis, size_t m,
                         size_t stride, double fs,
                         const struct bp_gait_opts *opts, double dir[3]);

/* Toe offs: the same with the toe marker and minima (sign -1). */
int bp_gait_toe_offs(double *ev, size_t cap, size_t *n, const double *toe,
                     const double *pelvis, size_t m, size_t stride,
                     double fs, const struct bp_gait_opts *opts,
                     double dir[3]);

/*
 * One cycle of the series x (m samples, stride >= 1) from fractional
 * sample start to end, normalised to BP_GAIT_NPOINTS points:
 * out[k] = x(start + k (end - start) / 100), k = 0..100, interpolated by
 * the natural cubic spline (GSL's gsl_interp_cspline) through the run of
 * finite samples that holds the point, from BP_GAIT_MARGIN samples before
 * start to BP_GAIT_MARGIN after end where the series has them (so that
 * the natural end conditions, whose effect falls by about 3.7 per sample,
 * stay away from the cycle; linear on a run of 2 samples).  A point
 * whose two neighbouring samples are not both finite is NaN, and
 * *nmissing (if not NULL) counts those.  Measured on a periodic signal
 * (harmonics of 25, 10 and 3 deg over a 1.07 s cycle, 100 Hz): within
 * 1.1e-5 deg.  The samples are taken as equally spaced: a series sampled
 * at times of its own (rows missing) is bp_gait_resample()'s.
 * Returns BP_OK; BP_EINVAL (out all NaN) for out or x NULL, stride 0,
 * start or end not finite, start < 0, end > m - 1 or end <= start;
 * BP_ENOMEM.
 */
int bp_gait_normalize(double out[BP_GAIT_NPOINTS], const double *x,
                      size_t m, size_t stride, double start, double end,
                      size_t *nmissing);

/*
 * One cycle of the series x sampled at the times t, resampled in time:
 * out[k] = x(start + k (end - start) / (npoints - 1)), k = 0 ..
 * npoints - 1 (the last point at end itself), for m samples at the
 * times t[i tstride] (s, finite, strictly increasing) of the values
 * x[i xstride] (NaN where missing).  The interpolant is the natural cubic
 * spline (gsl_interp_cspline) with the times as abscissae, through the
 * run of samples that holds the point: consecutive finite samples, each
 * at most maxstep after the one before (a longer step, rows missing or
 * NaN samples in between, ends a run), taken from BP_GAIT_MARGIN samples
 * before start to BP_GAIT_MARGIN after end where the series has them;
 * linear on a run of 2.  A point that no run of two samples or more
 * spans is NaN, counted in *nmissing (if not NULL).  So a cycle is
 * resampled at equal times whatever rows its table lacks, and a
 * stretch wider than maxstep is never bridged.  With t[i] = i and maxstep
 * 1.5 it is bp_gait_normalize() at npoints 101.
 * Returns BP_OK; BP_EINVAL (out all NaN, if out is not NULL) for t, x or
 * out NULL, a stride 0, npoints < 2, m < 2, start or end not finite,
 * end <= start, start < t[0], end > t[(m - 1) tstride], maxstep not
 * positive (or NaN), or times within the samples used that do not
 * increase; BP_ENOMEM.
 */
int bp_gait_resample(double *out, size_t npoints, const double *t,
                     size_t tstride, const double *x, size_t xstride,
                     size_t m, double start, double end, double maxstep,
                     size_t *nmissing);

/*
 * The complete cycles of x between consecutive heel strikes hs[0..nhs-1]
 * of one foot (fractional frame indices, strictly increasing), cycle c
 * from hs[c] to hs[c + 1], each normalised by bp_gait_normalize() into
 * out[c BP_GAIT_NPOINTS .. c BP_GAIT_NPOINTS + 100].  There are
 * nhs - 1 cycles; *ncycles receives that number and the first cap are
 * written (cap 0 and out NULL to count); *nmissing (if not NULL) the
 * number of NaN points written.
 * Returns BP_OK; BP_EINVAL (*ncycles 0) when there is no complete cycle,
 * that is fewer than 2 heel strikes (a program should say so: "no
 * complete gait cycle"), and for bad arguments (x or ncycles NULL, out
 * NULL with cap > 0, heel strikes not strictly increasing or outside
 * [0, m - 1]); BP_ENOMEM.
 */
int bp_gait_cycles(double *out, size_t cap, size_t *ncycles, const double *x,
                   size_t m, size_t stride, const double *hs, size_t nhs,
                   size_t *nmissing);

/* ---- the cycles of a trial ------------------------------------------ */

/* A gait cycle of a trial: from an event of its side to the next. */
struct bp_gait_cycle {
	double start, end;  /* s */
	int side;           /* 0 right, 1 left */
	long number;        /* within the trial, both sides */
};

struct bp_events;

/*
 * The cycles of both sides of a trial: from each event 'events.SIDE.
 * label' to the next distinct one of its side, for the events within the
 * trial's times [t0, t1]; sorted by their start (the right side first at
 * a tie) and numbered from 0 in that order, so that every program that
 * numbers cycles (gaitcycles, gaitparams) gives a cycle the same number.
 * out has room for e->n cycles; nin[s] and nout[s] receive the events of
 * side s (0 right, 1 left) within and outside [t0, t1] (either may be
 * NULL).  Returns the number of cycles; (size_t)-1 when out of memory.
 */
size_t bp_gait_trial_cycles(const struct bp_events *e, const char *label,
                            double t0, double t1, struct bp_gait_cycle *out,
                            size_t nin[2], size_t nout[2]);

/* ---- spatio-temporal parameters ------------------------------------- */

/*
 * The spatio-temporal parameters of one gait cycle of a side (the
 * ipsilateral foot), from its foot strike fs0 to the next, fs1 (s), with
 * the events within it: the ipsilateral foot off fo, the contralateral
 * foot off cfo and foot strike cfs (NaN when not known), and the heels'
 * positions (mm, laboratory frame, Y up): the ipsilateral heel at fs0 and
 * at fs1, the contralateral heel at fs1.  Definitions (Perry & Burnfield
 * 2010; Whittle 2007; the Vicon and pyCGM2 conventions):
 *
 *   stride time     fs1 - fs0 (s); cadence 120 / stride time (steps/min)
 *   stride length   the heel's horizontal displacement from fs0 to fs1
 *                   (mm); it gives the direction of progression d
 *   speed           stride length / stride time (mm/s)
 *   step time       fs1 - cfs (s): from the contralateral foot strike
 *   step length     (heel - contralateral heel) . d at fs1 (mm)
 *   step width      the horizontal distance across d between the heels at
 *                   fs1 (mm)
 *   stance          (fo - fs0) / stride time (%); swing 100 - stance
 *   double support  ((cfo - fs0) + (fo - cfs)) / stride time (%): the two
 *                   periods with both feet down
 *   single support  (cfs - cfo) / stride time (%): the contralateral swing
 *
 * A parameter whose events or positions are not known is NaN, and so are
 * those of an order of events that is not a cycle's (fs0 < cfo < cfs < fo
 * < fs1), and the spatial ones when the stride is shorter than min_stride
 * mm (walking in place: no direction of progression).
 */
struct bp_gait_params {
	double stride_time, cadence, stride_length, speed;
	double step_time, step_length, step_width;
	double stance, swing, double_support, single_support;
};

void bp_gait_params(struct bp_gait_params *p, double fs0, double fs1,
                    double fo, double cfo, double cfs, const double heel0[3],
                    const double heel1[3], const double cheel1[3],
                    double min_stride);

/* ---- events from a force platform ---------------------------------- */

/*
 * The contacts of a foot with a force platform, from its normal force fz
 * (N, n samples at fz[i fstride], their times t[i tstride], s, increasing)
 * by a threshold with hysteresis: a contact begins where the force reaches
 * on N, having been below off N (off <= on), and ends where it falls below
 * off again.  Both events are timed where the force crosses off, linearly
 * between the two samples around it, so that the upper threshold makes
 * the detection robust to noise without delaying the strike.  A contact
 * loaded at the first sample has no strike (on NaN), one still loaded at
 * the last no foot off (off NaN); a missing sample (NaN) ends a contact
 * without a foot off and starts nothing until the force is seen below off.
 */
struct bp_gait_contact {
	double on;     /* s, the foot strike, or NaN */
	double off;    /* s, the foot off, or NaN */
	size_t first;  /* the first sample at or above on */
};

/* The contacts into c (the first cap; cap 0 and c NULL to count), their
 * number in *nc.  BP_OK; BP_EINVAL for bad arguments (off > on, off < 0,
 * n 0, NULL pointers, a stride of 0). */
int bp_gait_plate_contacts(struct bp_gait_contact *c, size_t cap, size_t *nc,
                           const double *fz, size_t fstride, const double *t,
                           size_t tstride, size_t n, double on, double off);

/* The horizontal distance (mm; x and z, Y up) from p to the outline of the
 * quadrilateral corners c[0..3] (a force platform's surface, its corners
 * in order around it): negative inside, positive outside; NaN when p or a
 * corner is not finite. */
double bp_gait_outline_distance(const double c[4][3], const double p[3]);

#endif
