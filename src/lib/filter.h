/*
 * filter.h - zero-lag low-pass filtering of sampled series: a Butterworth
 * filter designed by the bilinear transform and run as cascaded
 * second-order sections in delta form, applied forwards and backwards (the
 * "double pass" of Winter, Biomechanics and Motor Control of Human
 * Movement, 4th ed., Wiley 2009, chapter 3) with odd reflection at the
 * ends, gap-free runs filtered one by one, and Winter's residual analysis
 * to suggest a cutoff.
 *
 * A series is m samples x[0], x[stride], ..., x[(m - 1) stride] taken at
 * fs Hz (one coordinate of a marker in an m x 3 array has stride 3; a
 * column of a frame-major table has the row width as stride).  A NaN (or
 * any non-finite) sample is a gap: it is never read into a filter and
 * never written.  Cutoffs and sampling rates are in Hz.  Nothing here
 * prints or exits; the functions that need work memory allocate it and
 * free it before they return (BP_ENOMEM if that fails), and no function
 * keeps memory between calls.
 *
 * The cutoff.  A Butterworth filter of order N has the squared magnitude
 * 1 / (1 + (W / Wc)^(2N)) in the pre-warped analogue frequency
 * W = tan(pi f / fs); the bilinear transform maps it exactly onto the
 * digital frequency f.  Run twice (forwards, then backwards) the
 * magnitude is squared: the double pass has |H(f)|^2 of one pass.  So
 * that the double pass is -3 dB (1/sqrt(2)) at the requested cutoff fc,
 * each pass is designed at the corrected pre-warped cutoff
 *
 *     Wc = tan(pi fc / fs) / C,  C = (2^(1/n_passes) - 1)^(1/(2N)),
 *
 * with n_passes = 2 here (Winter 2009, chapter 3; C = 0.802 for
 * N = 2).  The correction is applied to the pre-warped frequency, so that
 * the double-pass response at fc is exactly 1/sqrt(2) whatever fc / fs,
 * and each pass's own -3 dB cutoff, fc_pass = (fs / pi) atan(Wc), stays
 * below fs / 2 however close fc is to it.  This corrected design is the
 * default; BP_FILTER_UNCORRECTED designs each pass at fc itself, so that
 * the double pass is -6 dB (1/2) at fc.  "Order" always means the order N
 * of one pass: the double pass rolls off as a filter of order 2N.
 */
#ifndef BONEPOSE_FILTER_H
#define BONEPOSE_FILTER_H

#include <stddef.h>

/* The highest order of one pass (sections of two poles, one first-order
 * section for odd orders). */
#define BP_FILTER_MAXORDER 10
#define BP_FILTER_MAXSECT ((BP_FILTER_MAXORDER + 1) / 2)

/* Flags of bp_filter_design(). */
#define BP_FILTER_UNCORRECTED 1 /* each pass at fc: the double pass is 1/2
                                   there, not 1/sqrt(2) */

/*
 * The cutoffs the design keeps accurate, as fractions of the sampling
 * rate: from BP_FILTER_FC_MIN fs to BP_FILTER_FC_MAX fs.  Within them a
 * constant passes exactly, and a line and a sine of a tenth of the
 * cutoff come out as the closed form says (the line unchanged, the sine
 * times |H(f)|^2) to 1e-11 of their amplitude or better, two paddings or
 * more from the ends of a run (measured for every order at 1e-5 fs and
 * 0.4999 fs, for orders 1 to 4 at 1e-6 fs; check_filter.c tests orders
 * 2, 3 and 10 to 1e-9).  The transposed direct form that the delta form
 * replaced was off by 4e-8 at 1e-5 fs (order 2) and 2e-9 at 1e-4 fs
 * (order 10).  Beyond 0.4999 fs the poles approach z = -1 and the
 * rounding grows (7e-10 at 0.49999 fs, order 10).
 */
#define BP_FILTER_FC_MIN 1e-6
#define BP_FILTER_FC_MAX 0.4999

/* The double-pass magnitude at the requested cutoff of the default
 * (corrected) design. */
#define BP_FILTER_GAIN_AT_FC 0.70710678118654752440

/*
 * One second-order section, y[i] = b0 x[i] + b1 x[i-1] + b2 x[i-2]
 * - a1 y[i-1] - a2 y[i-2] (b1 = 2 b0, b2 = b0: the bilinear transform's
 * double zero at z = -1).  It runs in delta form (filter.c): with
 * u = 1 - z^-1 the denominator is u^2 + c1 z^-1 u + 4 b0 z^-2, c1 = 2 + a1
 * computed from the design without cancellation, so the poles near z = 1
 * of a low cutoff are held to full precision and the gain at 0 Hz is
 * exactly 1 (1 + a1 + a2 = 4 b0).  A first-order section has b2 = a2 = 0,
 * b1 = b0, c1 = 0 (its denominator is u + 2 b0 z^-1).
 */
struct bp_biquad {
	double b0, b1, b2; /* numerator (feed-forward) coefficients */
	double a1, a2;     /* denominator coefficients, a0 = 1 */
	double c1;         /* 2 + a1, the delta form's (0: first order) */
};

/* A designed low-pass filter: plain data, no memory to free. */
struct bp_butter {
	int order;          /* N, the order of one pass */
	int nsect;          /* number of sections, (N + 1) / 2 */
	int corrected;      /* 1: Winter's correction applied (the default) */
	double fs;          /* sampling rate, Hz */
	double fc;          /* requested cutoff of the double pass, Hz */
	double fc_pass;     /* -3 dB cutoff of one pass, Hz */
	double wc;          /* pre-warped cutoff of one pass, tan(pi fc_pass
	                       / fs) (dimensionless) */
	struct bp_biquad sect[BP_FILTER_MAXSECT]; /* first nsect used; each
	                       has unit gain at 0 Hz */
};

/*
 * Design a Butterworth low-pass filter of order ORDER (1 to
 * BP_FILTER_MAXORDER) for the double pass with cutoff FC at sampling rate
 * FS (both Hz), by the bilinear transform with pre-warping and Winter's
 * correction (the file comment), unless FLAGS holds BP_FILTER_UNCORRECTED.
 * The analogue poles Wc exp(i pi (2k + N + 1) / (2N)), k = 0..N-1, are
 * paired into sections; each section's gain at 0 Hz is 1.
 * Returns BP_OK, or BP_EINVAL (and *f with order 0 and NaN frequencies,
 * which every other function refuses) for an order out of range, a
 * non-finite or non-positive fs, fc outside [BP_FILTER_FC_MIN fs,
 * BP_FILTER_FC_MAX fs] (so also fc <= 0 and fc >= fs / 2), or an unknown
 * flag.
 */
int bp_filter_design(struct bp_butter *f, int order, double fc, double fs,
                     int flags);

/*
 * The magnitude response of the double pass, |H(f)|^2 with H the
 * frequency response of one pass, at FREQ Hz, evaluated from the
 * sections' coefficients at z = exp(2 pi i freq / fs) (so it is what the
 * filter does, rounding included, not a formula).  It is 1 at 0 Hz,
 * BP_FILTER_GAIN_AT_FC at fc (corrected design), 0 at fs / 2, and
 * periodic in freq with period fs.  NaN for a non-finite freq or a filter
 * not designed.
 */
double bp_filter_response(const struct bp_butter *f, double freq);

/*
 * The automatic end padding of f, in samples: long enough for the
 * envelope r^k of the slowest pole (the largest pole radius r of the
 * digital filter) to fall below BP_FILTER_PAD_DECAY, so that the start-up
 * transient of each pass has died out before the data begin.  For
 * fc = 6 Hz and fs = 100 Hz it is 42 samples for N = 2 and 183 for N = 8;
 * it scales as fs / fc and grows with the order (the poles near the
 * imaginary axis decay slowest).  0 for a filter not designed.
 */
#define BP_FILTER_PAD_DECAY 1e-6
size_t bp_filter_padlen(const struct bp_butter *f);

/* pad: use bp_filter_padlen(). */
#define BP_FILTER_PAD_AUTO ((size_t)-1)

/* Options of bp_filter_zerolag(). */
struct bp_filter_opts {
	size_t pad;     /* samples of odd reflection at each end of a run;
	                   BP_FILTER_PAD_AUTO (the default): bp_filter_padlen() */
	size_t minrun;  /* runs of fewer samples are left unfiltered
	                   (default 3; at least 1) */
};

/* pad BP_FILTER_PAD_AUTO, minrun 3. */
void bp_filter_opts_default(struct bp_filter_opts *o);

/* What bp_filter_zerolag() did. */
struct bp_filter_diag {
	size_t runs;            /* gap-free runs in the series */
	size_t runs_filtered;   /* runs filtered, with full or shortened
	                           padding */
	size_t runs_shortpad;   /* of those, runs shorter than pad + 1
	                           samples, filtered with padding n - 1: their
	                           ends may keep some transient */
	size_t pad;             /* the full padding used, samples */
	size_t samples_filtered;
	size_t samples_unfiltered; /* finite samples in runs shorter than
	                           minrun, left as they were */
	size_t samples_gap;     /* non-finite samples, left as they were */
};

/*
 * Zero-lag filtering of the series x (m samples, stride >= 1) in place
 * with the designed filter f.  Each run of consecutive finite samples is
 * filtered on its own:
 *   1. the run of n samples is extended at each end by p = min(pad, n - 1)
 *      samples of odd reflection about its end values:
 *      x[-k] = 2 x[0] - x[k] and x[n-1+k] = 2 x[n-1] - x[n-1-k],
 *      k = 1..p, which continues the run's value and slope;
 *   2. the cascade is run forwards over the extended run, every section
 *      started in the steady state of a constant input equal to its first
 *      input (so a constant passes exactly, and only the change of slope
 *      and curvature over the padding starts a transient, which dies out
 *      within the padding);
 *   3. the result is run backwards, started the same way at its end;
 *   4. the padding is cut off and the run written back.
 * The reflection continues value and slope but reverses the curvature, so
 * within a few samples of each end (about fs / (2 pi fc)) a component of
 * frequency f and amplitude A is distorted by up to about 0.21 A
 * (f / fc)^2 for N >= 2 (measured on sines: 1.4e-3 A at f = fc / 12,
 * 3.6e-4 A at fc / 24), against (f / fc)^(2N) in the middle.  The first
 * and last samples themselves are kept (to about 1e-8 A, what is left of
 * the start-up transient), the odd extension being symmetric about them;
 * so noise on an end sample stays there.
 * A run with a sample beyond 2^1000 in magnitude is filtered scaled by a
 * power of two and scaled back, exactly (the filter is linear), so that
 * samples of any finite size come out finite; other runs are not scaled.
 * Runs of fewer than opts->minrun samples are left as they were (counted
 * in samples_unfiltered).  Non-finite samples are neither read nor
 * written.  opts NULL: bp_filter_opts_default(); diag may be NULL.
 * Allocates one work array of m + 2 pad doubles, freed before returning.
 * Returns BP_OK; BP_EINVAL for a filter not designed, x NULL with m > 0,
 * stride 0 or minrun 0 (x untouched); BP_ENOMEM (x untouched).
 */
int bp_filter_zerolag(const struct bp_butter *f, double *x, size_t m,
                      size_t stride, const struct bp_filter_opts *opts,
                      struct bp_filter_diag *diag);

/* ---- Winter's residual analysis ---------------------------------------- */

/* Options of bp_filter_residual(); 0 in a field means its default. */
struct bp_residual_opts {
	int order;          /* order of one pass (default 2, Winter's) */
	int flags;          /* flags of bp_filter_design() (default 0:
	                       corrected) */
	size_t ngrid;       /* cutoffs in the grid (default 100; at least 4) */
	double fmin, fmax;  /* grid, Hz: ngrid cutoffs evenly spaced from fmin
	                       to fmax (defaults fs / 200 and 0.45 fs) */
	double fitlo, fithi; /* the straight line is fitted to the grid
	                       cutoffs in [fitlo, fithi], Hz (defaults
	                       0.25 fs and fmax); at least 3 must fall in */
};

/* All fields 0: the defaults above, resolved when fs is known. */
void bp_residual_opts_default(struct bp_residual_opts *o);

struct bp_residual_result {
	double fc;          /* suggested cutoff, Hz; NaN unless BP_OK */
	double intercept;   /* a: the fitted line's value at 0 Hz, the
	                       estimated RMS of the noise (units of x) */
	double slope;       /* the line's slope, units of x per Hz */
	double rfit;        /* RMS deviation of the grid residuals from the
	                       line over the fitted range (units of x): a
	                       large value says the range is not straight */
	size_t nfit;        /* grid points in the fit */
	size_t nsamples;    /* finite samples in the residuals */
};

/*
 * Winter's residual analysis (Winter 2009, chapter 3): for each
 * cutoff fc_k of the grid, filter a copy of x (bp_filter_zerolag() with
 * order and flags of opts and the default padding and minimum run) and
 * compute the residual
 * R(fc_k) = sqrt(mean over finite samples of (x - x_filtered)^2).
 * Above the signal's band R falls only because more noise passes, almost
 * linearly in fc: a straight line fitted by least squares to R over
 * [fitlo, fithi] and extended to 0 Hz has the intercept a, the estimate
 * of the noise's RMS.  The suggested cutoff is where R(fc) = a, the
 * lowest cutoff at which the signal left in the residual adds no more
 * than the noise: the first grid interval where R crosses a is found and
 * the crossing refined by bisection on fc (R computed at each trial
 * cutoff) to 1e-4 of the grid step.
 * The method assumes noise that is white up to fmax: on data already
 * smoothed by the recording system R is nearly 0 over the fitted range
 * and the suggestion comes out too high.  Measured on harmonics of 1 Hz
 * up to 5 Hz (3 to 100 mm) at 100 Hz with white noise of 0.1, 0.32 and
 * 1 mm: 9.9, 7.3 and 5.4 Hz, a within 10 % of the noise SD; on white
 * noise alone a comes out 2 to 5 % above R(fmin) (BP_EDEGEN below).
 * Samples whose squares would overflow are summed scaled by a power of
 * two, so that R, a and rfit stay finite.
 * curve_fc and curve_r (each NULL or ngrid doubles, caller-owned) receive
 * the grid and R.  Allocates about 5 m doubles of work memory, freed
 * before returning.
 * Returns BP_OK; BP_EINVAL for bad arguments (fs, a grid outside
 * (0, fs/2), fewer than 3 fit points, fewer than 2 x ngrid finite samples,
 * x NULL); BP_EDEGEN when the line does not fall with fc (slope >= 0: no
 * noise to measure), when R(fmin) <= a already (the series is all noise)
 * or when R stays above a over the whole grid; BP_ENOMEM.  On failure
 * res->fc is NaN, the other fields as far as computed.
 */
int bp_filter_residual(const double *x, size_t m, size_t stride, double fs,
                       const struct bp_residual_opts *opts,
                       struct bp_residual_result *res, double *curve_fc,
                       double *curve_r);

#endif
