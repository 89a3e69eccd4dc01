/*
 * check_gait.c - unit tests of gait events and cycles (gait.h): the peak
 * finder on hand-made series (parabolic refinement exact on a parabola,
 * plateaus, separation, prominence), heel strikes and toe offs on
 * synthetic foot trajectories with known events walking along an oblique
 * direction (noise-free, with noise, and filtered), the treadmill case,
 * cycles of exactly 101 points reproducing a known periodic signal, gaps
 * in a cycle, and the status of a trial with no complete cycle; cycles
 * resampled in time, rows missing, against the closed form.
 */
#include "bonepose/bonepose.h"
#include "filter.h"
#include "gait.h"
#include "bonepose/rng.h"
#include "testutil.h"

#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define FS 100.0
#define NF 600          /* 6 s */
#define T 1.07          /* stride time, s */
#define T0 0.234        /* first heel strike, s */
#define STANCE 0.62     /* toe off, fraction of the cycle */
#define NHS 6           /* strikes at T0 + k T within the trial */
#define ANG 0.61        /* walking direction, rad from laboratory X */

/* The heel's and the toe's positions relative to the pelvis along the
 * direction of progression (mm) at cycle phase f (rad).  Cosine series
 * plus terms c (sin 2f - 2 sin f), whose slope is 0 at f = 0, so the
 * extremum stays at f = 0 while the curve is asymmetric about it. */
static double heel_rel(double f)
{
	return 300 * cos(f) + 40 * cos(2 * f) + 30 * (sin(2 * f) - 2 * sin(f));
}

static double toe_rel(double f)
{
	double g = f - 2 * PI * STANCE;
	return -(320 * cos(g) + 30 * cos(2 * g) + 25 * (sin(2 * g) -
	         2 * sin(g)));
}

/* A periodic "knee angle" over the cycle (deg). */
static double knee(double f)
{
	return 30 + 25 * sin(f + 0.3) + 10 * cos(2 * f) + 3 * sin(3 * f);
}

/* Pelvis, heel and toe (frame-major table: 3 markers, stride 9) of a
 * subject walking at 1.3 m/s along ANG, the pelvis swaying sideways and
 * bobbing, plus N(0, sd^2) on every coordinate. */
static void walk(double *tab, struct bp_rng *rng, double sd)
{
	double d[3] = {cos(ANG), 0, sin(ANG)}, e[3] = {-sin(ANG), 0, cos(ANG)};
	size_t i;
	int k;
	for (i = 0; i < NF; i++) {
		double t = (double)i / FS, f = 2 * PI * (t - T0) / T;
		double *p = tab + 9 * i, *h = p + 3, *o = p + 6;
		double sway = 20 * sin(f / 2), bob = 20 * cos(2 * f);
		for (k = 0; k < 3; k++) {
			p[k] = (k == 1 ? 950 + bob : 0) + 1300 * t * d[k] + sway * e[k];
			h[k] = p[k] + heel_rel(f) * d[k] + 90 * e[k];
			o[k] = p[k] + toe_rel(f) * d[k] + 110 * e[k];
		}
		h[1] = 60 + 40 * fmax(0, sin(f - 0.2 * PI));
		o[1] = 30 + 60 * fmax(0, sin(f - 2 * PI * STANCE));
		for (k = 0; k < 9; k++)
			p[k] += sd > 0 ? bp_rng_gauss(rng, sd) : 0;
	}
}

START_TEST(test_truth)
{
	/* The synthetic curves have their extremes where the test says. */
	double f, best = -1e9, bf = 0, worst = 1e9, wf = 0;
	for (f = -PI; f < PI; f += 1e-5) {
		if (heel_rel(f) > best) {
			best = heel_rel(f);
			bf = f;
		}
		if (toe_rel(f + 2 * PI * STANCE) < worst) {
			worst = toe_rel(f + 2 * PI * STANCE);
			wf = f;
		}
	}
	ck_assert_double_eq_tol(bf, 0, 2e-5);
	ck_assert_double_eq_tol(wf, 0, 2e-5);
}
END_TEST

START_TEST(test_peaks)
{
	double h[40], ev[8];
	size_t n, i;
	/* A parabola: the vertex exactly. */
	for (i = 0; i < 40; i++)
		h[i] = 50 - 2 * ((double)i - 17.3) * ((double)i - 17.3);
	ck_assert_int_eq(bp_gait_peaks(ev, 8, &n, h, 40, 1, 5, 1), BP_OK);
	ck_assert_uint_eq(n, 1);
	ck_assert_double_eq_tol(ev[0], 17.3, 1e-12);
	ck_assert_int_eq(bp_gait_peaks(ev, 8, &n, h, 40, -1, 5, 1), BP_OK);
	ck_assert_uint_eq(n, 0); /* its minima are at the ends: none */
	/* Minima of the negated series. */
	for (i = 0; i < 40; i++)
		h[i] = -h[i];
	ck_assert_int_eq(bp_gait_peaks(ev, 8, &n, h, 40, -1, 5, 1), BP_OK);
	ck_assert_uint_eq(n, 1);
	ck_assert_double_eq_tol(ev[0], 17.3, 1e-12);
	/* Two peaks 8 apart, a plateau of 3 and a small wiggle. */
	for (i = 0; i < 40; i++)
		h[i] = 0;
	h[5] = 10;
	h[13] = 12; /* 8 samples after the first */
	h[22] = h[23] = h[24] = 10;
	h[31] = 0.5; /* below a prominence of 1 */
	ck_assert_int_eq(bp_gait_peaks(ev, 8, &n, h, 40, 1, 3, 1), BP_OK);
	ck_assert_uint_eq(n, 3);
	ck_assert_double_eq_tol(ev[0], 5, 1e-12);
	ck_assert_double_eq_tol(ev[1], 13, 1e-12);
	/* The plateau: its first sample, moved half a sample to the right
	 * by the parabola through 0, 10, 10. */
	ck_assert_double_eq_tol(ev[2], 22.5, 1e-12);
	/* Separation 8: the first peak is within 8 of a higher one. */
	ck_assert_int_eq(bp_gait_peaks(ev, 8, &n, h, 40, 1, 8, 1), BP_OK);
	ck_assert_uint_eq(n, 2);
	ck_assert_double_eq_tol(ev[0], 13, 1e-12);
	/* Prominence 0.2: the wiggle counts; count only (cap 0). */
	ck_assert_int_eq(bp_gait_peaks(NULL, 0, &n, h, 40, 1, 3, 0.2), BP_OK);
	ck_assert_uint_eq(n, 4);
	/* cap 1 of 4: one written, four counted. */
	ev[1] = -1;
	ck_assert_int_eq(bp_gait_peaks(ev, 1, &n, h, 40, 1, 3, 0.2), BP_OK);
	ck_assert_uint_eq(n, 4);
	ck_assert(ev[1] == -1);
	/* A peak next to a NaN is no peak; a NaN elsewhere in the window is
	 * skipped. */
	h[14] = NAN;
	h[8] = NAN;
	ck_assert_int_eq(bp_gait_peaks(ev, 8, &n, h, 40, 1, 3, 1), BP_OK);
	ck_assert_uint_eq(n, 2);
	ck_assert_double_eq_tol(ev[0], 5, 1e-12);
	/* Arguments. */
	ck_assert_int_eq(bp_gait_peaks(ev, 8, &n, h, 40, 0, 3, 1), BP_EINVAL);
	ck_assert_int_eq(bp_gait_peaks(ev, 8, &n, h, 40, 1, 0, 1), BP_EINVAL);
	ck_assert_int_eq(bp_gait_peaks(ev, 8, &n, h, 40, 1, 3, -1), BP_EINVAL);
	ck_assert_int_eq(bp_gait_peaks(ev, 8, &n, h, 40, 1, 3, NAN), BP_EINVAL);
	ck_assert_int_eq(bp_gait_peaks(NULL, 8, &n, h, 40, 1, 3, 1), BP_EINVAL);
	ck_assert_int_eq(bp_gait_peaks(ev, 8, NULL, h, 40, 1, 3, 1), BP_EINVAL);
	ck_assert_int_eq(bp_gait_peaks(ev, 8, &n, NULL, 40, 1, 3, 1), BP_EINVAL);
	ck_assert_int_eq(bp_gait_peaks(ev, 8, &n, h, 2, 1, 3, 1), BP_OK);
	ck_assert_uint_eq(n, 0);
}
END_TEST

/* The largest error (frames) of the events ev[0..n-1] against the truth
 * (T0 + (k + phase) T) FS. */
static double event_error(const double *ev, size_t n, double phase)
{
	double e = 0;
	size_t k;
	for (k = 0; k < n; k++)
		e = fmax(e, fabs(ev[k] - (T0 + ((double)k + phase) * T) * FS));
	return e;
}

START_TEST(test_events)
{
	static double tab[9 * NF];
	double hs[16], to[16], dir[3], speed;
	struct bp_rng *rng = bp_rng_new(2008);
	struct bp_gait_opts o;
	size_t n, nt;
	walk(tab, rng, 0);
	ck_assert_int_eq(bp_gait_direction(dir, &speed, tab, NF, 9, FS), BP_OK);
	ck_assert_double_eq_tol(atan2(dir[2], dir[0]), ANG, 1e-2);
	ck_assert(dir[1] == 0);
	ck_assert_double_eq_tol(speed, 1300, 10);
	ck_assert_int_eq(bp_gait_heel_strikes(hs, 16, &n, tab + 3, tab, NF, 9,
	                                      FS, NULL, dir), BP_OK);
	ck_assert_uint_eq(n, NHS);
	/* Noise-free: within 0.05 frame (measured 0.003). */
	ck_assert_double_lt(event_error(hs, n, 0), 0.05);
	ck_assert_int_eq(bp_gait_toe_offs(to, 16, &nt, tab + 6, tab, NF, 9, FS,
	                                  NULL, NULL), BP_OK);
	/* Toe offs at T0 + (0.62 + k) T: 0.897 .. 5.177 s, five of them. */
	ck_assert_uint_eq(nt, 5);
	ck_assert_double_lt(event_error(to, nt, STANCE), 0.05);

	/* 0.3 mm of noise on every coordinate, unfiltered: within a frame
	 * (measured over 50 seeds: up to 0.84 frame). */
	walk(tab, rng, 0.3);
	ck_assert_int_eq(bp_gait_heel_strikes(hs, 16, &n, tab + 3, tab, NF, 9,
	                                      FS, NULL, NULL), BP_OK);
	ck_assert_uint_eq(n, NHS);
	ck_assert_double_lt(event_error(hs, n, 0), 1);
	ck_assert_int_eq(bp_gait_toe_offs(to, 16, &nt, tab + 6, tab, NF, 9, FS,
	                                  NULL, NULL), BP_OK);
	ck_assert_uint_eq(nt, 5);
	ck_assert_double_lt(event_error(to, nt, STANCE), 1);

	/* 2 mm of noise, then the zero-lag filter at 6 Hz: within a frame
	 * (measured over 50 seeds: up to 0.58 frame). */
	{
		struct bp_butter f;
		int c;
		walk(tab, rng, 2);
		ck_assert_int_eq(bp_filter_design(&f, 2, 6, FS, 0), BP_OK);
		for (c = 0; c < 9; c++)
			ck_assert_int_eq(bp_filter_zerolag(&f, tab + c, NF, 9, NULL,
			                                   NULL), BP_OK);
		ck_assert_int_eq(bp_gait_heel_strikes(hs, 16, &n, tab + 3, tab, NF,
		                                      9, FS, NULL, NULL), BP_OK);
		ck_assert_uint_eq(n, NHS);
		ck_assert_double_lt(event_error(hs, n, 0), 1);
		ck_assert_int_eq(bp_gait_toe_offs(to, 16, &nt, tab + 6, tab, NF, 9,
		                                  FS, NULL, NULL), BP_OK);
		ck_assert_uint_eq(nt, 5);
		ck_assert_double_lt(event_error(to, nt, STANCE), 1);
	}

	/* A minimum separation longer than a stride keeps fewer strikes. */
	walk(tab, rng, 0);
	bp_gait_opts_default(&o);
	o.minsep = 1.2;
	ck_assert_int_eq(bp_gait_heel_strikes(hs, 16, &n, tab + 3, tab, NF, 9,
	                                      FS, &o, NULL), BP_OK);
	ck_assert_uint_lt(n, NHS);
	/* A trial cut 3 frames after a strike does not report it (its fall
	 * is below the prominence), cut 25 frames after it does. */
	ck_assert_int_eq(bp_gait_heel_strikes(hs, 16, &n, tab + 3, tab, 135, 9,
	                                      FS, NULL, NULL), BP_OK);
	ck_assert_uint_eq(n, 1); /* strikes at 23.4 and 130.4 */
	ck_assert_int_eq(bp_gait_heel_strikes(hs, 16, &n, tab + 3, tab, 156, 9,
	                                      FS, NULL, NULL), BP_OK);
	ck_assert_uint_eq(n, 2);
	ck_assert_double_lt(event_error(hs, n, 0), 0.05);
	bp_rng_free(rng);
}
END_TEST

/* On a treadmill the pelvis stays put: no direction from it, but the
 * direction given works. */
START_TEST(test_treadmill)
{
	static double tab[9 * NF];
	double hs[16], dir[3];
	struct bp_gait_opts o;
	size_t i, n;
	int k;
	walk(tab, NULL, 0);
	/* Walking along ANG on a belt: take the progression out. */
	for (i = 0; i < NF; i++)
		for (k = 0; k < 9; k++)
			if (k % 3 != 1)
				tab[9 * i + k] -= 1300 * ((double)i / FS) *
				                  (k % 3 == 0 ? cos(ANG) : sin(ANG));
	ck_assert_int_eq(bp_gait_direction(dir, NULL, tab, NF, 9, FS),
	                 BP_EDEGEN);
	ck_assert(isnan(dir[0]));
	ck_assert_int_eq(bp_gait_heel_strikes(hs, 16, &n, tab + 3, tab, NF, 9,
	                                      FS, NULL, NULL), BP_EDEGEN);
	ck_assert_uint_eq(n, 0);
	bp_gait_opts_default(&o);
	o.dir[0] = 2 * cos(ANG);
	o.dir[1] = 5; /* the vertical part is dropped */
	o.dir[2] = 2 * sin(ANG);
	ck_assert_int_eq(bp_gait_heel_strikes(hs, 16, &n, tab + 3, tab, NF, 9,
	                                      FS, &o, dir), BP_OK);
	ck_assert_uint_eq(n, NHS);
	ck_assert_double_lt(event_error(hs, n, 0), 0.05);
	ck_assert_double_eq_tol(dir[0], cos(ANG), 1e-12);
	ck_assert(dir[1] == 0);
	/* A tiny direction is a direction: its squares would underflow. */
	o.dir[0] = 1e-200 * cos(ANG);
	o.dir[2] = 1e-200 * sin(ANG);
	ck_assert_int_eq(bp_gait_heel_strikes(hs, 16, &n, tab + 3, tab, NF, 9,
	                                      FS, &o, dir), BP_OK);
	ck_assert_uint_eq(n, NHS);
	ck_assert_double_eq_tol(dir[2], sin(ANG), 1e-12);
	/* A vertical direction has no horizontal part. */
	o.dir[0] = o.dir[2] = 0;
	ck_assert_int_eq(bp_gait_heel_strikes(hs, 16, &n, tab + 3, tab, NF, 9,
	                                      FS, &o, NULL), BP_EINVAL);
	/* Other errors. */
	bp_gait_opts_default(&o);
	o.minsep = 0.001;
	ck_assert_int_eq(bp_gait_heel_strikes(hs, 16, &n, tab + 3, tab, NF, 9,
	                                      FS, &o, NULL), BP_EINVAL);
	ck_assert_int_eq(bp_gait_heel_strikes(hs, 16, &n, tab + 3, tab, NF, 2,
	                                      FS, NULL, NULL), BP_EINVAL);
	ck_assert_int_eq(bp_gait_heel_strikes(hs, 16, &n, tab + 3, tab, NF, 9,
	                                      0, NULL, NULL), BP_EINVAL);
	ck_assert_int_eq(bp_gait_toe_offs(hs, 16, NULL, tab + 6, tab, NF, 9, FS,
	                                  NULL, NULL), BP_EINVAL);
	ck_assert_int_eq(bp_gait_direction(dir, NULL, tab, 1, 9, FS), BP_EDEGEN);
	ck_assert_int_eq(bp_gait_relative(NULL, tab, tab, NF, 9, dir),
	                 BP_EINVAL);
	/* A pelvis never seen. */
	for (i = 0; i < NF; i++)
		tab[9 * i] = NAN;
	ck_assert_int_eq(bp_gait_direction(dir, NULL, tab, NF, 9, FS),
	                 BP_EDEGEN);
}
END_TEST

/* Cycles: exactly 101 points per cycle reproducing the periodic signal
 * (to 5e-5 deg with the true strikes, measured 1.1e-5; to 0.1 deg with the
 * detected ones), consecutive cycles meeting, and the count. */
START_TEST(test_cycles)
{
	static double tab[9 * NF], kn[2 * NF], out[16 * BP_GAIT_NPOINTS];
	double hs[16], truth[NHS], e = 0;
	size_t i, n, nc, miss, c, k;
	walk(tab, NULL, 0);
	for (i = 0; i < NF; i++) {
		kn[2 * i] = knee(2 * PI * ((double)i / FS - T0) / T);
		kn[2 * i + 1] = -1; /* a second column, not to be read */
	}
	for (k = 0; k < NHS; k++)
		truth[k] = (T0 + (double)k * T) * FS;
	ck_assert_int_eq(bp_gait_cycles(NULL, 0, &nc, kn, NF, 2, truth, NHS,
	                                NULL), BP_OK);
	ck_assert_uint_eq(nc, NHS - 1);
	out[(NHS - 1) * BP_GAIT_NPOINTS] = 12345; /* past the cycles */
	ck_assert_int_eq(bp_gait_cycles(out, 16, &nc, kn, NF, 2, truth, NHS,
	                                &miss), BP_OK);
	ck_assert_uint_eq(nc, NHS - 1);
	ck_assert_uint_eq(miss, 0);
	ck_assert(out[(NHS - 1) * BP_GAIT_NPOINTS] == 12345);
	for (c = 0; c < nc; c++)
		for (k = 0; k < BP_GAIT_NPOINTS; k++)
			e = fmax(e, fabs(out[c * BP_GAIT_NPOINTS + k] -
			                 knee(2 * PI * (double)k / 100)));
	ck_assert_double_lt(e, 5e-5);
	for (c = 0; c + 1 < nc; c++)
		ck_assert_double_eq_tol(out[c * BP_GAIT_NPOINTS + 100],
		                        out[(c + 1) * BP_GAIT_NPOINTS], 1e-4);
	/* With the detected strikes. */
	ck_assert_int_eq(bp_gait_heel_strikes(hs, 16, &n, tab + 3, tab, NF, 9,
	                                      FS, NULL, NULL), BP_OK);
	ck_assert_uint_eq(n, NHS);
	ck_assert_int_eq(bp_gait_cycles(out, 16, &nc, kn, NF, 2, hs, n, NULL),
	                 BP_OK);
	for (c = 0, e = 0; c < nc; c++)
		for (k = 0; k < BP_GAIT_NPOINTS; k++)
			e = fmax(e, fabs(out[c * BP_GAIT_NPOINTS + k] -
			                 knee(2 * PI * (double)k / 100)));
	ck_assert_double_lt(e, 0.1);
	/* A missing sample: the points next to it are NaN, the rest right
	 * (cubic on each side of it; natural ends near the gap). */
	kn[2 * 200] = NAN;
	ck_assert_int_eq(bp_gait_cycles(out, 16, &nc, kn, NF, 2, truth, NHS,
	                                &miss), BP_OK);
	ck_assert_uint_ge(miss, 1);
	ck_assert_uint_le(miss, 2);
	for (c = 0; c < nc; c++)
		for (k = 0; k < BP_GAIT_NPOINTS; k++) {
			double v = out[c * BP_GAIT_NPOINTS + k];
			double tk = truth[c] + (double)k * (truth[c + 1] - truth[c]) /
			            100;
			if (fabs(tk - 200) < 1) {
				ck_assert(isnan(v));
			} else {
				ck_assert(isfinite(v));
				if (fabs(tk - 200) > 5)
					ck_assert_double_eq_tol(v,
					        knee(2 * PI * (double)k / 100), 1e-3);
			}
		}
	/* Two samples on their own: linear between them. */
	{
		double x[6] = {NAN, 1, 3, NAN, 7, 8}, o1[BP_GAIT_NPOINTS];
		ck_assert_int_eq(bp_gait_normalize(o1, x, 6, 1, 1, 2, &miss), BP_OK);
		ck_assert_uint_eq(miss, 0);
		ck_assert_double_eq_tol(o1[0], 1, 1e-12);
		ck_assert_double_eq_tol(o1[50], 2, 1e-12);
		ck_assert_double_eq_tol(o1[100], 3, 1e-12);
		ck_assert_int_eq(bp_gait_normalize(o1, x, 6, 1, 1, 5, &miss), BP_OK);
		/* (2, 4) is missing: the points strictly between 25 % and
		 * 75 %. */
		ck_assert_uint_eq(miss, 49);
		ck_assert(isnan(o1[26]) && isfinite(o1[25]));
		ck_assert_double_eq_tol(o1[100], 8, 1e-12);
	}
}
END_TEST

/* No complete cycle, and the other errors. */
START_TEST(test_cycles_errors)
{
	double x[50], out[3 * BP_GAIT_NPOINTS], o1[BP_GAIT_NPOINTS];
	double one[1] = {10}, bad[3] = {10, 10, 20}, far[2] = {10, 49.5};
	size_t nc = 99, i, miss;
	for (i = 0; i < 50; i++)
		x[i] = (double)i;
	ck_assert_int_eq(bp_gait_cycles(out, 3, &nc, x, 50, 1, one, 1, NULL),
	                 BP_EINVAL);
	ck_assert_uint_eq(nc, 0);
	nc = 99;
	ck_assert_int_eq(bp_gait_cycles(out, 3, &nc, x, 50, 1, one, 0, NULL),
	                 BP_EINVAL);
	ck_assert_uint_eq(nc, 0);
	ck_assert_int_eq(bp_gait_cycles(out, 3, &nc, x, 50, 1, bad, 3, NULL),
	                 BP_EINVAL);
	ck_assert_int_eq(bp_gait_cycles(out, 3, &nc, x, 50, 1, far, 2, NULL),
	                 BP_EINVAL);
	ck_assert_int_eq(bp_gait_cycles(NULL, 3, &nc, x, 50, 1, bad + 1, 2,
	                                NULL), BP_EINVAL);
	ck_assert_int_eq(bp_gait_cycles(out, 3, &nc, x, 50, 1, bad + 1, 2,
	                                NULL), BP_OK);
	ck_assert_uint_eq(nc, 1);
	for (i = 0; i < BP_GAIT_NPOINTS; i++)
		ck_assert_double_eq_tol(out[i], 10 + 0.1 * (double)i, 1e-9);
	ck_assert_int_eq(bp_gait_normalize(o1, x, 50, 1, 20, 20, &miss),
	                 BP_EINVAL);
	ck_assert(isnan(o1[0]) && isnan(o1[100]));
	ck_assert_int_eq(bp_gait_normalize(o1, x, 50, 1, -1, 20, &miss),
	                 BP_EINVAL);
	ck_assert_int_eq(bp_gait_normalize(o1, x, 50, 1, 1, 49.01, &miss),
	                 BP_EINVAL);
	ck_assert_int_eq(bp_gait_normalize(o1, x, 50, 0, 1, 20, &miss),
	                 BP_EINVAL);
	ck_assert_int_eq(bp_gait_normalize(o1, x, 50, 1, NAN, 20, &miss),
	                 BP_EINVAL);
	ck_assert_int_eq(bp_gait_normalize(NULL, x, 50, 1, 1, 20, &miss),
	                 BP_EINVAL);
	/* The whole series, end to end. */
	ck_assert_int_eq(bp_gait_normalize(o1, x, 50, 1, 0, 49, &miss), BP_OK);
	ck_assert_double_eq_tol(o1[0], 0, 1e-12);
	ck_assert_double_eq_tol(o1[100], 49, 1e-12);
	ck_assert_double_eq_tol(o1[37], 0.49 * 37, 1e-9);
}
END_TEST

/* The knee curve of a cycle from T0 + 2 T, sampled at 100 Hz with the
 * rows of [drop0, drop1) missing: times and values, compacted, into t
 * and x (2 columns: time, value); returns the rows kept. */
static size_t dropped(double *tx, size_t drop0, size_t drop1)
{
	size_t i, n = 0;
	for (i = 0; i < NF; i++) {
		if (i >= drop0 && i < drop1)
			continue;
		tx[2 * n] = (double)i / FS;
		tx[2 * n + 1] = knee(2 * PI * ((double)i / FS - T0) / T);
		n++;
	}
	return n;
}

/* Resampling in time: a cycle whose table lacks a stretch of rows is
 * resampled at equal times (the points against the closed form), the
 * stretch NaN unless maxstep bridges it, within the spline's accuracy
 * then; a straight line exact at irregular times; bp_gait_normalize()
 * bit for bit on regular samples; other numbers of points. */
START_TEST(test_resample)
{
	static double tx[2 * NF], o[BP_GAIT_NPOINTS], o2[BP_GAIT_NPOINTS];
	double s = T0 + 2 * T, e = s + T, err = 0, near = 0, worst;
	size_t n, k, miss, nan_pts = 0;
	/* 30 rows (0.3 s) missing in mid-cycle: 3.00 to 3.29 s. */
	n = dropped(tx, 300, 330);
	ck_assert_uint_eq(n, NF - 30);
	ck_assert_int_eq(bp_gait_resample(o, BP_GAIT_NPOINTS, tx, 2, tx + 1, 2,
	                                  n, s, e, 1.5 / FS, &miss), BP_OK);
	for (k = 0; k < BP_GAIT_NPOINTS; k++) {
		double tk = s + (double)k * T / 100, want = knee(2 * PI * k / 100.0);
		if (tk > 2.99 + 1e-9 && tk < 3.30 - 1e-9) {
			ck_assert(isnan(o[k]));
			nan_pts++;
		} else if (tk > 2.99 - 0.05 && tk < 3.30 + 0.05) {
			near = fmax(near, fabs(o[k] - want));
		} else {
			err = fmax(err, fabs(o[k] - want));
		}
	}
	ck_assert_uint_eq(miss, nan_pts);
	ck_assert_uint_eq(nan_pts, 29); /* 31 % of the cycle, 0.31 s */
	/* Measured 1.1e-5 deg away from the stretch, as on a whole cycle;
	 * within 5 frames of it the natural ends of the runs, 5.3e-3. */
	ck_assert_double_lt(err, 5e-5);
	ck_assert_double_lt(near, 1e-2);
	/* Resampled by row instead (the samples taken as equally spaced),
	 * the same rows put the curve at the wrong times: 36 deg off. */
	{
		/* The rows of s and e: 30 fewer before e. */
		double rs = s * FS, re = (e - 0.30) * FS;
		ck_assert_int_eq(bp_gait_normalize(o2, tx + 1, n, 2, rs, re, &miss),
		                 BP_OK);
		for (k = 0, worst = 0; k < BP_GAIT_NPOINTS; k++)
			worst = fmax(worst, fabs(o2[k] - knee(2 * PI * k / 100.0)));
		ck_assert_double_gt(worst, 10);
	}
	/* Five rows missing, bridged (maxstep 0.1 s): every point, within
	 * the spline's error across the 0.06 s step (measured 5.5e-3). */
	n = dropped(tx, 290, 295);
	ck_assert_int_eq(bp_gait_resample(o, BP_GAIT_NPOINTS, tx, 2, tx + 1, 2,
	                                  n, s, e, 1.5 / FS, &miss), BP_OK);
	ck_assert_uint_eq(miss, 5);
	ck_assert_int_eq(bp_gait_resample(o, BP_GAIT_NPOINTS, tx, 2, tx + 1, 2,
	                                  n, s, e, 0.1, &miss), BP_OK);
	ck_assert_uint_eq(miss, 0);
	for (k = 0, err = 0; k < BP_GAIT_NPOINTS; k++)
		err = fmax(err, fabs(o[k] - knee(2 * PI * k / 100.0)));
	ck_assert_double_lt(err, 1e-2);
	/* A straight line at irregular times: exact. */
	for (k = 0; k < 50; k++) {
		tx[2 * k] = 0.1 * (double)k + 0.03 * sin(1.7 * (double)k);
		tx[2 * k + 1] = 3 * tx[2 * k] - 7;
	}
	ck_assert_int_eq(bp_gait_resample(o, 51, tx, 2, tx + 1, 2, 50, 0.5, 4.5,
	                                  1, &miss), BP_OK);
	ck_assert_uint_eq(miss, 0);
	for (k = 0; k < 51; k++)
		ck_assert_double_eq_tol(o[k], 3 * (0.5 + 0.08 * (double)k) - 7,
		                        1e-12);
	/* Regular samples, t = i: bp_gait_normalize(), bit for bit, NaN
	 * samples included. */
	for (k = 0; k < NF; k++) {
		tx[2 * k] = (double)k;
		tx[2 * k + 1] = knee(2 * PI * ((double)k / FS - T0) / T);
	}
	tx[2 * 250 + 1] = tx[2 * 251 + 1] = NAN;
	ck_assert_int_eq(bp_gait_resample(o, BP_GAIT_NPOINTS, tx, 2, tx + 1, 2,
	                                  NF, 203.7, 311.2, 1.5, &miss), BP_OK);
	ck_assert_int_eq(bp_gait_normalize(o2, tx + 1, NF, 2, 203.7, 311.2,
	                                   &n), BP_OK);
	ck_assert_uint_eq(miss, n);
	ck_assert_uint_eq(miss, 2);
	for (k = 0; k < BP_GAIT_NPOINTS; k++)
		ck_assert(memcmp(&o[k], &o2[k], sizeof o[k]) == 0 ||
		          (isnan(o[k]) && isnan(o2[k])));
}
END_TEST

START_TEST(test_resample_errors)
{
	double tx[20], o[5];
	size_t k, miss = 7;
	for (k = 0; k < 10; k++) {
		tx[2 * k] = (double)k;
		tx[2 * k + 1] = (double)k;
	}
	ck_assert_int_eq(bp_gait_resample(o, 5, tx, 2, tx + 1, 2, 10, 1, 5, 1.5,
	                                  &miss), BP_OK);
	ck_assert_double_eq_tol(o[2], 3, 1e-12);
	ck_assert_int_eq(bp_gait_resample(o, 1, tx, 2, tx + 1, 2, 10, 1, 5, 1.5,
	                                  &miss), BP_EINVAL);
	ck_assert(isnan(o[0]));
	ck_assert_int_eq(bp_gait_resample(o, 5, NULL, 2, tx + 1, 2, 10, 1, 5,
	                                  1.5, &miss), BP_EINVAL);
	ck_assert(isnan(o[4]));
	ck_assert_uint_eq(miss, 0);
	ck_assert_int_eq(bp_gait_resample(o, 5, tx, 0, tx + 1, 2, 10, 1, 5, 1.5,
	                                  &miss), BP_EINVAL);
	ck_assert_int_eq(bp_gait_resample(o, 5, tx, 2, tx + 1, 2, 10, -0.5, 5,
	                                  1.5, &miss), BP_EINVAL);
	ck_assert_int_eq(bp_gait_resample(o, 5, tx, 2, tx + 1, 2, 10, 1, 9.5,
	                                  1.5, &miss), BP_EINVAL);
	ck_assert_int_eq(bp_gait_resample(o, 5, tx, 2, tx + 1, 2, 10, 5, 5, 1.5,
	                                  &miss), BP_EINVAL);
	ck_assert_int_eq(bp_gait_resample(o, 5, tx, 2, tx + 1, 2, 10, 1, 5, 0,
	                                  &miss), BP_EINVAL);
	ck_assert_int_eq(bp_gait_resample(o, 5, tx, 2, tx + 1, 2, 10, 1, 5, NAN,
	                                  &miss), BP_EINVAL);
	/* Times that do not increase among the samples used. */
	tx[2 * 4] = tx[2 * 3];
	ck_assert_int_eq(bp_gait_resample(o, 5, tx, 2, tx + 1, 2, 10, 1, 5, 1.5,
	                                  &miss), BP_EINVAL);
	tx[2 * 4] = NAN;
	ck_assert_int_eq(bp_gait_resample(o, 5, tx, 2, tx + 1, 2, 10, 1, 5, 1.5,
	                                  &miss), BP_EINVAL);
	ck_assert_int_eq(bp_gait_resample(NULL, 5, tx, 2, tx + 1, 2, 10, 1, 5,
	                                  1.5, &miss), BP_EINVAL);
}
END_TEST

/*
 * Contacts with a platform: a trapezoid of force 0 -> 800 N (samples at
 * 1 ms, rising 4 N a sample from t = 0.1 s, 800 N from 0.3 s to 0.6 s,
 * falling 4 N a sample to 0 at 0.8 s) crosses 10 N at 0.1025 s and
 * 0.7975 s exactly: the events, whatever the upper threshold.  Noise of
 * +-6 N about 12 N before it (crossing 10 N but never 20 N) starts no
 * contact; a second foot loaded at the first sample has no strike, one
 * still loaded at the end no foot off, and a NaN ends a contact unseen.
 */
START_TEST(test_plate_contacts)
{
	enum { N = 1200 };
	static double f[N], t[N];
	struct bp_gait_contact c[4];
	size_t i, n;
	for (i = 0; i < N; i++) {
		double u = (double)i / 1000;
		t[i] = u;
		f[i] = u < 0.1 ? 12 + ((i % 2) ? 6 : -6)
		     : u < 0.3 ? 4 * (double)(i - 100) : u <= 0.6 ? 800
		     : u < 0.8 ? 800 - 4 * (double)(i - 600) : 0;
	}
	/* the noise at the start: below 10 N every other sample */
	ck_assert_int_eq(bp_gait_plate_contacts(c, 4, &n, f, 1, t, 1, N, 20, 10),
	                 BP_OK);
	ck_assert_uint_eq(n, 1);
	ck_assert_double_eq_tol(c[0].on, 0.1025, 1e-12);
	ck_assert_double_eq_tol(c[0].off, 0.7975, 1e-12);
	ck_assert_uint_eq(c[0].first, 105);
	/* A higher upper threshold finds the same events, later. */
	ck_assert_int_eq(bp_gait_plate_contacts(c, 4, &n, f, 1, t, 1, N, 200, 10),
	                 BP_OK);
	ck_assert_uint_eq(n, 1);
	ck_assert_double_eq_tol(c[0].on, 0.1025, 1e-12);
	ck_assert_uint_eq(c[0].first, 150);
	/* Without hysteresis (on = off = 10 N) the noise is contacts. */
	ck_assert_int_eq(bp_gait_plate_contacts(NULL, 0, &n, f, 1, t, 1, N, 10,
	                                        10), BP_OK);
	ck_assert_uint_gt(n, 10);
	/* Loaded at the first sample and at the last. */
	ck_assert_int_eq(bp_gait_plate_contacts(c, 4, &n, f + 300, 1, t + 300, 1,
	                                        200, 20, 10), BP_OK);
	ck_assert_uint_eq(n, 1);
	ck_assert(isnan(c[0].on) && isnan(c[0].off));
	ck_assert_int_eq(bp_gait_plate_contacts(c, 4, &n, f + 300, 1, t + 300, 1,
	                                        800, 20, 10), BP_OK);
	ck_assert(isnan(c[0].on));
	ck_assert_double_eq_tol(c[0].off, 0.7975, 1e-12);
	/* A NaN in the contact: no foot off, nothing until below 10 N. */
	f[400] = NAN;
	ck_assert_int_eq(bp_gait_plate_contacts(c, 4, &n, f, 1, t, 1, N, 20, 10),
	                 BP_OK);
	ck_assert_uint_eq(n, 1);
	ck_assert(isnan(c[0].off));
	f[400] = 800;
	/* Bad arguments. */
	ck_assert_int_eq(bp_gait_plate_contacts(c, 4, &n, f, 1, t, 1, N, 10, 20),
	                 BP_EINVAL);
	ck_assert_int_eq(bp_gait_plate_contacts(c, 4, &n, f, 1, t, 1, 0, 20, 10),
	                 BP_EINVAL);
	ck_assert_int_eq(bp_gait_plate_contacts(NULL, 4, &n, f, 1, t, 1, N, 20,
	                                        10), BP_EINVAL);
}
END_TEST

/* The outline of a 400 x 600 mm platform (x 0..400, z 0..600; Y up): a
 * point inside is minus its distance to the nearest edge; outside, its
 * distance to the outline (to a corner beyond one); the height is
 * ignored. */
START_TEST(test_outline)
{
	const double c[4][3] = {{400, 0, 600}, {0, 0, 600}, {0, 0, 0},
	                        {400, 0, 0}};
	const double in[3] = {100, 50, 300}, edge[3] = {390, -20, 10};
	const double out[3] = {-30, 0, 300}, corner[3] = {430, 0, 640};
	const double nan3[3] = {NAN, 0, 0};
	ck_assert_double_eq_tol(bp_gait_outline_distance(c, in), -100, 1e-12);
	ck_assert_double_eq_tol(bp_gait_outline_distance(c, edge), -10, 1e-12);
	ck_assert_double_eq_tol(bp_gait_outline_distance(c, out), 30, 1e-12);
	ck_assert_double_eq_tol(bp_gait_outline_distance(c, corner), 50, 1e-12);
	ck_assert(isnan(bp_gait_outline_distance(c, nan3)));
}
END_TEST

/* A cycle worked by hand: strikes 0.1 and 1.2 s, foot off 0.8, the other
 * foot off at 0.25 and down at 0.65; the heel from (50, 0, 100) to
 * (1150, 0, 100) mm, the other at (900, 0, -80) at the second strike. */
START_TEST(test_params)
{
	const double h0[3] = {50, 0, 100}, h1[3] = {1150, 0, 100};
	const double c1[3] = {900, 0, -80}, still[3] = {1100, 0, 100};
	struct bp_gait_params p;
	bp_gait_params(&p, 0.1, 1.2, 0.8, 0.25, 0.65, h0, h1, c1, 100);
	ck_assert_double_eq_tol(p.stride_time, 1.1, 1e-12);
	ck_assert_double_eq_tol(p.cadence, 120 / 1.1, 1e-12);
	ck_assert_double_eq_tol(p.stride_length, 1100, 1e-9);
	ck_assert_double_eq_tol(p.speed, 1000, 1e-9);
	ck_assert_double_eq_tol(p.step_time, 0.55, 1e-12);
	ck_assert_double_eq_tol(p.step_length, 250, 1e-9);
	ck_assert_double_eq_tol(p.step_width, 180, 1e-9);
	ck_assert_double_eq_tol(p.stance, 0.7 / 1.1 * 100, 1e-9);
	ck_assert_double_eq_tol(p.swing, 100 - 0.7 / 1.1 * 100, 1e-9);
	ck_assert_double_eq_tol(p.double_support, 0.3 / 1.1 * 100, 1e-9);
	ck_assert_double_eq_tol(p.single_support, 0.4 / 1.1 * 100, 1e-9);
	/* A walk along -x at 45 degrees: lengths are along the stride. */
	{
		double a0[3] = {0, 0, 0}, a1[3] = {-300, 0, -400}, b1[3];
		/* the other heel 100 back along the stride, 60 to its side */
		b1[0] = -300 + 100 * 0.6 + 60 * 0.8;
		b1[1] = 0;
		b1[2] = -400 + 100 * 0.8 - 60 * 0.6;
		bp_gait_params(&p, 0, 1, NAN, NAN, NAN, a0, a1, b1, 100);
		ck_assert_double_eq_tol(p.stride_length, 500, 1e-9);
		ck_assert_double_eq_tol(p.step_length, 100, 1e-9);
		ck_assert_double_eq_tol(p.step_width, 60, 1e-9);
		ck_assert(isnan(p.stance) && isnan(p.double_support) &&
		          isnan(p.step_time));
	}
	/* Events out of a cycle's order, or outside it, are not used. */
	bp_gait_params(&p, 0.1, 1.2, 0.8, 0.7, 0.65, h0, h1, c1, 100);
	ck_assert(isnan(p.double_support) && isnan(p.single_support));
	ck_assert_double_eq_tol(p.stance, 0.7 / 1.1 * 100, 1e-9);
	bp_gait_params(&p, 0.1, 1.2, 1.3, 0.25, 0.65, h0, h1, c1, 100);
	ck_assert(isnan(p.stance) && isnan(p.swing));
	/* A stride below min_stride: no spatial parameters. */
	bp_gait_params(&p, 0.1, 1.2, 0.8, 0.25, 0.65, still, h1, c1, 100);
	ck_assert(isnan(p.stride_length) && isnan(p.speed) &&
	          isnan(p.step_length) && isnan(p.step_width));
	ck_assert_double_eq_tol(p.cadence, 120 / 1.1, 1e-12);
	/* Not a cycle. */
	bp_gait_params(&p, 1.2, 1.2, 0.8, 0.25, 0.65, h0, h1, c1, 100);
	ck_assert(isnan(p.stride_time) && isnan(p.cadence));
}
END_TEST

static Suite *gait_suite(void)
{
	Suite *s = suite_create("gait");
	TCase *tc = tcase_create("core");
	tcase_set_timeout(tc, 60);
	tcase_add_test(tc, test_truth);
	tcase_add_test(tc, test_peaks);
	tcase_add_test(tc, test_events);
	tcase_add_test(tc, test_treadmill);
	tcase_add_test(tc, test_cycles);
	tcase_add_test(tc, test_cycles_errors);
	tcase_add_test(tc, test_resample);
	tcase_add_test(tc, test_resample_errors);
	tcase_add_test(tc, test_plate_contacts);
	tcase_add_test(tc, test_outline);
	tcase_add_test(tc, test_params);
	suite_add_tcase(s, tc);
	return s;
}

int main(void)
{
	return tu_run(gait_suite());
}
