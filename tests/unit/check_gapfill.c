/*
 * check_gapfill.c - unit tests of gap filling (gapfill.h): finding gaps,
 * a 10-frame gap of a smooth walking-like marker trajectory restored by
 * the spline within 0.1 mm (and within the cubic's error bound on a
 * rougher one), linear interpolation exact on straight lines, gaps too
 * long or touching the ends left NaN, neighbouring gaps, and the rigid
 * fill of a cluster marker: exact on a rigid cluster moved by random
 * poses, following a steady drift, and NaN where too few donors are seen.
 */
#include "bonepose/bonepose.h"
#include "gapfill.h"
#include "bonepose/geom.h"
#include "bonepose/rng.h"
#include "testutil.h"

#include <check.h>
#include <gsl/gsl_interp.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define M 400

/* Harmonics of a 1 Hz gait cycle, amplitudes (mm) and phases per
 * coordinate, on a 1.3 m/s progression along X, 100 Hz. */
struct harm {
	double base[3];
	double amp[3][3]; /* [coordinate][harmonic 1..3] */
	double ph[3][3];
};

/* A smooth trajectory: the spline's bound (below) is 0.09 mm. */
static const struct harm smooth = {
	{0, 950, 100},
	{{80, 3, 0}, {20, 4, 0}, {30, 0, 0}},
	{{0, 0.6, 0}, {0.3 + PI / 2, 1 + PI / 2, 0}, {0.2, 0, 0}}};
/* A rougher one (up to the third harmonic, 8 mm): bound 0.84 mm. */
static const struct harm rough = {
	{0, 480, 120},
	{{150, 30, 8}, {30, 12, 4}, {15, 5, 2}},
	{{0, 0.6, 1.1}, {0.3 + PI / 2, 0.9 + PI / 2, 2 + PI / 2},
	 {0.2, 0, 0.5}}};

static void trajectory(double *p, size_t m, size_t stride,
                       const struct harm *h)
{
	size_t i;
	int c, k;
	for (i = 0; i < m; i++) {
		double t = (double)i / 100;
		for (c = 0; c < 3; c++) {
			double v = h->base[c] + (c == 0 ? 1300 * t : 0);
			for (k = 0; k < 3; k++)
				v += h->amp[c][k] *
				     sin(2 * PI * (k + 1) * t + h->ph[c][k]);
			p[i * stride + c] = v;
		}
	}
}

/* Cubic Hermite bound across a gap of L samples: (L + 1)^4 / 384 times
 * the largest fourth derivative per sample^4, the norm over the three
 * coordinates of each coordinate's bound. */
static double hermite_bound(const struct harm *h, size_t L)
{
	double w = 2 * PI / 100, b2 = 0, H = pow((double)L + 1, 4) / 384;
	int c, k;
	for (c = 0; c < 3; c++) {
		double d4 = 0;
		for (k = 0; k < 3; k++)
			d4 += h->amp[c][k] * pow((k + 1) * w, 4);
		b2 += (H * d4) * (H * d4);
	}
	return sqrt(b2);
}

static void cut(double *p, size_t stride, size_t start, size_t len)
{
	size_t i;
	for (i = start; i < start + len; i++)
		p[i * stride] = p[i * stride + 1] = p[i * stride + 2] = NAN;
}

/* The largest distance between p and q over samples [a, b). */
static double maxdist(const double *p, const double *q, size_t stride,
                      size_t a, size_t b)
{
	double e = 0;
	size_t i;
	for (i = a; i < b; i++)
		e = fmax(e, bp_vec_dist(p + i * stride, q + i * stride));
	return e;
}

START_TEST(test_find)
{
	double x[12] = {NAN, 1, 2, NAN, NAN, 5, 6, 7, NAN, 9, NAN, NAN};
	double p[5 * 3] = {0, 0, 0, 1, NAN, 1, 2, 2, 2, 3, 3, INFINITY, 4, 4, 4};
	struct bp_gap g[4];
	ck_assert_uint_eq(bp_gapfill_find(x, 12, 1, 1, NULL, 0), 4);
	ck_assert_uint_eq(bp_gapfill_find(x, 12, 1, 1, g, 2), 4);
	ck_assert_uint_eq(g[0].start, 0);
	ck_assert_uint_eq(g[0].len, 1);
	ck_assert_uint_eq(g[1].start, 3);
	ck_assert_uint_eq(g[1].len, 2);
	ck_assert_uint_eq(bp_gapfill_find(x, 12, 1, 1, g, 4), 4);
	ck_assert_uint_eq(g[2].start, 8);
	ck_assert_uint_eq(g[2].len, 1);
	ck_assert_uint_eq(g[3].start, 10);
	ck_assert_uint_eq(g[3].len, 2);
	/* Every other sample from the second (stride 2): 1, NaN, 5, 7, 9,
	 * NaN. */
	ck_assert_uint_eq(bp_gapfill_find(x + 1, 6, 2, 1, g, 4), 2);
	ck_assert_uint_eq(g[0].start, 1);
	ck_assert_uint_eq(g[0].len, 1);
	ck_assert_uint_eq(g[1].start, 5);
	ck_assert_uint_eq(g[1].len, 1);
	/* A marker: a frame is missing if any coordinate is. */
	ck_assert_uint_eq(bp_gapfill_find(p, 5, 3, 3, g, 4), 2);
	ck_assert_uint_eq(g[0].start, 1);
	ck_assert_uint_eq(g[0].len, 1);
	ck_assert_uint_eq(g[1].start, 3);
	ck_assert_uint_eq(bp_gapfill_find(p, 5, 3, 1, g, 4), 0);
	ck_assert_uint_eq(bp_gapfill_find(NULL, 5, 3, 3, g, 4), 0);
	ck_assert_uint_eq(bp_gapfill_find(p, 5, 2, 3, g, 4), 0);
	ck_assert_uint_eq(bp_gapfill_find(p, 5, 3, 0, g, 4), 0);
	ck_assert_uint_eq(bp_gapfill_find(p, 0, 3, 3, g, 4), 0);
}
END_TEST

/* The brief's case: 10-frame gaps anywhere in the smooth trajectory. */
START_TEST(test_spline_smooth)
{
	static double p[3 * M], q[3 * M];
	struct bp_gapfill_opts o;
	struct bp_gapfill_diag d;
	double es = 0, el = 0;
	size_t g0;
	trajectory(p, M, 3, &smooth);
	ck_assert_double_lt(hermite_bound(&smooth, 10), 0.1);
	bp_gapfill_opts_default(&o);
	for (g0 = 20; g0 + 30 < M; g0 += 3) {
		memcpy(q, p, sizeof q);
		cut(q, 3, g0, 10);
		o.method = BP_GAPFILL_SPLINE;
		ck_assert_int_eq(bp_gapfill_fill(q, M, 3, 3, &o, &d), BP_OK);
		ck_assert_uint_eq(d.gaps, 1);
		ck_assert_uint_eq(d.filled_spline, 1);
		ck_assert_uint_eq(d.samples_filled, 10);
		ck_assert_uint_eq(d.samples_left, 0);
		es = fmax(es, maxdist(p, q, 3, g0, g0 + 10));
		/* The valid samples keep every bit. */
		ck_assert(q[3 * (g0 - 1)] == p[3 * (g0 - 1)]);
		ck_assert(q[3 * (g0 + 10) + 2] == p[3 * (g0 + 10) + 2]);
		memcpy(q, p, sizeof q);
		cut(q, 3, g0, 10);
		o.method = BP_GAPFILL_LINEAR;
		ck_assert_int_eq(bp_gapfill_fill(q, M, 3, 3, &o, &d), BP_OK);
		ck_assert_uint_eq(d.filled_linear, 1);
		ck_assert_uint_eq(d.spline_fallback, 0);
		el = fmax(el, maxdist(p, q, 3, g0, g0 + 10));
	}
	/* Measured: 0.087 mm and 5.4 mm. */
	ck_assert_double_lt(es, 0.1);
	ck_assert_double_gt(el, 1);
	ck_assert_double_lt(el, 8);
}
END_TEST

/* On the rough trajectory the spline's error is that of the cubic: within
 * 1.3 times the Hermite bound and not far below it (measured 1.02 times
 * the 0.84 mm bound); a window of 2 to 40 samples changes little. */
START_TEST(test_spline_bound)
{
	static double p[3 * M], q[3 * M];
	struct bp_gapfill_opts o;
	double bound = hermite_bound(&rough, 10), e = 0;
	size_t g0;
	trajectory(p, M, 3, &rough);
	bp_gapfill_opts_default(&o);
	for (g0 = 40; g0 + 50 < M; g0 += 2) {
		memcpy(q, p, sizeof q);
		cut(q, 3, g0, 10);
		ck_assert_int_eq(bp_gapfill_fill(q, M, 3, 3, &o, NULL), BP_OK);
		e = fmax(e, maxdist(p, q, 3, g0, g0 + 10));
	}
	ck_assert_double_lt(e, 1.3 * bound);
	ck_assert_double_gt(e, 0.5 * bound);
	o.window = 40;
	memcpy(q, p, sizeof q);
	cut(q, 3, 200, 10);
	ck_assert_int_eq(bp_gapfill_fill(q, M, 3, 3, &o, NULL), BP_OK);
	ck_assert_double_lt(maxdist(p, q, 3, 200, 210), 1.3 * bound);
	/* Shorter gaps: the error falls as (L + 1)^4 (5 samples: 0.06 mm). */
	o.window = 10;
	memcpy(q, p, sizeof q);
	cut(q, 3, 200, 5);
	ck_assert_int_eq(bp_gapfill_fill(q, M, 3, 3, &o, NULL), BP_OK);
	ck_assert_double_lt(maxdist(p, q, 3, 200, 205),
	                    1.3 * hermite_bound(&rough, 5));
}
END_TEST

/* Linear interpolation is exact on a straight line, in a table of two
 * markers and a time column (stride 7): the other columns are untouched. */
START_TEST(test_linear_line)
{
	static double t[7 * 100];
	struct bp_gapfill_opts o;
	struct bp_gapfill_diag d;
	size_t i, k;
	for (i = 0; i < 100; i++) {
		t[7 * i] = (double)i / 100;
		for (k = 0; k < 3; k++) {
			t[7 * i + 1 + k] = 10 + 1300 * t[7 * i] * (double)(k + 1) - 3 *
			                   (double)k;
			t[7 * i + 4 + k] = -(double)(i * k);
		}
	}
	for (i = 30; i < 37; i++)
		t[7 * i + 2] = NAN; /* one coordinate is enough */
	t[7 * 50 + 3] = NAN;
	bp_gapfill_opts_default(&o);
	o.method = BP_GAPFILL_LINEAR;
	ck_assert_int_eq(bp_gapfill_fill(t + 1, 100, 7, 3, &o, &d), BP_OK);
	ck_assert_uint_eq(d.gaps, 2);
	ck_assert_uint_eq(d.filled_linear, 2);
	ck_assert_uint_eq(d.samples_filled, 8);
	for (i = 0; i < 100; i++) {
		ck_assert(t[7 * i] == (double)i / 100);
		for (k = 0; k < 3; k++) {
			ck_assert_double_eq_tol(t[7 * i + 1 + k],
			                        10 + 1300 * t[7 * i] * (double)(k + 1) -
			                        3 * (double)k, 1e-9);
			ck_assert(t[7 * i + 4 + k] == -(double)(i * k));
		}
	}
	/* The spline is exact on a line too (a natural spline through
	 * collinear points is the line). */
	for (i = 30; i < 37; i++)
		t[7 * i + 2] = NAN;
	o.method = BP_GAPFILL_SPLINE;
	ck_assert_int_eq(bp_gapfill_fill(t + 1, 100, 7, 3, &o, &d), BP_OK);
	ck_assert_uint_eq(d.filled_spline, 1);
	for (i = 30; i < 37; i++)
		ck_assert_double_eq_tol(t[7 * i + 2], 7 + 2600 * t[7 * i], 1e-9);
}
END_TEST

/* Long gaps and gaps at the ends stay NaN (all three coordinates), with
 * their counts; the limit is inclusive. */
START_TEST(test_left)
{
	static double p[3 * M], q[3 * M];
	struct bp_gapfill_opts o;
	struct bp_gapfill_diag d;
	size_t i;
	trajectory(p, M, 3, &smooth);
	memcpy(q, p, sizeof q);
	cut(q, 3, 0, 3);      /* touches the start */
	cut(q, 3, 50, 10);    /* as long as the limit: filled */
	q[3 * 100 + 1] = NAN; /* 11 frames, one coordinate at the first */
	cut(q, 3, 101, 10);
	q[3 * (M - 1)] = NAN; /* the last frame, one coordinate */
	bp_gapfill_opts_default(&o);
	ck_assert_int_eq(bp_gapfill_fill(q, M, 3, 3, &o, &d), BP_OK);
	ck_assert_uint_eq(d.gaps, 4);
	ck_assert_uint_eq(d.filled_spline, 1);
	ck_assert_uint_eq(d.left_edge, 2);
	ck_assert_uint_eq(d.left_long, 1);
	ck_assert_uint_eq(d.samples_filled, 10);
	ck_assert_uint_eq(d.samples_left, 3 + 11 + 1);
	for (i = 0; i < 3; i++)
		ck_assert(isnan(q[3 * i]) && isnan(q[3 * i + 1]) &&
		          isnan(q[3 * i + 2]));
	for (i = 100; i < 111; i++)
		ck_assert(isnan(q[3 * i]) && isnan(q[3 * i + 1]) &&
		          isnan(q[3 * i + 2]));
	ck_assert(isnan(q[3 * (M - 1)]) && isnan(q[3 * (M - 1) + 1]) &&
	          isnan(q[3 * (M - 1) + 2]));
	ck_assert_double_lt(maxdist(p, q, 3, 50, 60), 0.1);
	/* Unlimited: the 11-frame gap is filled, the ends are still not. */
	o.maxlen = BP_GAPFILL_NOLIMIT;
	ck_assert_int_eq(bp_gapfill_fill(q, M, 3, 3, &o, &d), BP_OK);
	ck_assert_uint_eq(d.gaps, 3);
	ck_assert_uint_eq(d.left_edge, 2);
	ck_assert_uint_eq(d.left_long, 0);
	ck_assert(isfinite(q[3 * 105]));
	ck_assert(isnan(q[0]));
	/* All missing, or nothing missing. */
	for (i = 0; i < 3 * M; i++)
		q[i] = NAN;
	ck_assert_int_eq(bp_gapfill_fill(q, M, 3, 3, &o, &d), BP_OK);
	ck_assert_uint_eq(d.gaps, 1);
	ck_assert_uint_eq(d.left_edge, 1);
	ck_assert_uint_eq(d.samples_left, M);
	ck_assert_int_eq(bp_gapfill_fill(p, M, 3, 3, &o, &d), BP_OK);
	ck_assert_uint_eq(d.gaps, 0);
	/* Bad arguments leave the data alone. */
	memcpy(q, p, sizeof q);
	cut(q, 3, 50, 2);
	o.maxlen = 0;
	ck_assert_int_eq(bp_gapfill_fill(q, M, 3, 3, &o, &d), BP_EINVAL);
	bp_gapfill_opts_default(&o);
	o.window = 1;
	ck_assert_int_eq(bp_gapfill_fill(q, M, 3, 3, &o, &d), BP_EINVAL);
	o.window = 10;
	o.method = 2;
	ck_assert_int_eq(bp_gapfill_fill(q, M, 3, 3, &o, &d), BP_EINVAL);
	ck_assert_int_eq(bp_gapfill_fill(q, M, 2, 3, NULL, &d), BP_EINVAL);
	ck_assert_int_eq(bp_gapfill_fill(q, M, 3, 0, NULL, &d), BP_EINVAL);
	ck_assert_int_eq(bp_gapfill_fill(NULL, M, 3, 3, NULL, &d), BP_EINVAL);
	ck_assert(isnan(q[3 * 50]));
	ck_assert_int_eq(bp_gapfill_fill(NULL, 0, 3, 3, NULL, &d), BP_OK);
}
END_TEST

/* Neighbouring gaps: the spline of a gap uses only the original samples
 * between it and its neighbours (checked against GSL called directly),
 * and falls back to linear when a side has fewer than 2. */
START_TEST(test_neighbours)
{
	double x[60], y[60], ta[13], ya[13];
	struct bp_gapfill_opts o;
	struct bp_gapfill_diag d;
	gsl_interp *sp;
	size_t i, n = 0;
	for (i = 0; i < 60; i++)
		x[i] = 100 * sin(0.13 * (double)i) + 0.02 * (double)(i * i);
	memcpy(y, x, sizeof y);
	/* Gaps [20, 25), [28, 33) with 3 samples between, [34, 36) after
	 * a single sample. */
	for (i = 20; i < 25; i++)
		y[i] = NAN;
	for (i = 28; i < 33; i++)
		y[i] = NAN;
	y[34] = y[35] = NAN;
	bp_gapfill_opts_default(&o);
	ck_assert_int_eq(bp_gapfill_fill(y, 60, 1, 1, &o, &d), BP_OK);
	ck_assert_uint_eq(d.gaps, 3);
	ck_assert_uint_eq(d.filled_spline, 1);
	ck_assert_uint_eq(d.filled_linear, 2);
	ck_assert_uint_eq(d.spline_fallback, 2);
	/* [28, 33): samples 25..27 before it and only sample 33 after: a
	 * single sample on one side, so linear between 27 and 33. */
	for (i = 28; i < 33; i++)
		ck_assert_double_eq_tol(y[i], x[27] + (x[33] - x[27]) *
		                        (double)(i - 27) / 6, 1e-12);
	/* [20, 25): 10 samples 10..19 before, 25..27 after. */
	for (i = 10; i < 20; i++) {
		ta[n] = (double)i;
		ya[n++] = x[i];
	}
	for (i = 25; i < 28; i++) {
		ta[n] = (double)i;
		ya[n++] = x[i];
	}
	sp = gsl_interp_alloc(gsl_interp_cspline, n);
	ck_assert_ptr_nonnull(sp);
	gsl_interp_init(sp, ta, ya, n);
	for (i = 20; i < 25; i++)
		ck_assert_double_eq_tol(y[i],
		                        gsl_interp_eval(sp, ta, ya, (double)i, NULL),
		                        1e-12);
	gsl_interp_free(sp);
	for (i = 34; i < 36; i++)
		ck_assert_double_eq_tol(y[i], x[33] + (x[36] - x[33]) *
		                        (double)(i - 33) / 3, 1e-12);
}
END_TEST

/* ---- rigid fill ---- */

#define ND 5 /* donors */
#define NF 120

/* A thigh-like cluster: the target (index 0) and ND donors, in the
 * cluster frame. */
static const double cluster[ND + 1][3] = {
	{40, -20, 60}, {0, 0, 0}, {60, 10, 0}, {0, 80, 20},
	{-30, 150, 50}, {50, 120, -40}};

/* Frames NF of the cluster moved by smooth random poses (a rotation
 * about a random axis growing with time plus a walk), frame-major table
 * with (ND + 1) markers of 3 and a time column: stride 3 (ND + 1) + 1. */
#define STRIDE (3 * (ND + 1) + 1)

static void moving_cluster(struct bp_rng *rng, double *tab, double drift)
{
	double ax[3], R0[9];
	size_t i;
	int j;
	tu_random_rotation(rng, R0, PI);
	do {
		bp_vec_set(ax, bp_rng_gauss(rng, 1), bp_rng_gauss(rng, 1),
		           bp_rng_gauss(rng, 1));
	} while (bp_vec_normalize(ax) < 1e-3);
	for (i = 0; i < NF; i++) {
		struct bp_pose T;
		double R1[9];
		bp_mat_rot_axis(R1, ax, 0.8 * sin(0.05 * (double)i));
		bp_mat_mul(T.R, R1, R0);
		bp_vec_set(T.o, 13 * (double)i + 300, 900 + 20 * sin(0.1 *
		           (double)i), 100);
		tab[i * STRIDE + 3 * (ND + 1)] = (double)i / 100;
		for (j = 0; j <= ND; j++) {
			double l[3];
			bp_vec_copy(l, cluster[j]);
			if (j == 0)
				l[1] += drift * (double)i; /* the target slides */
			bp_pose_apply(tab + i * STRIDE + 3 * j, &T, l);
		}
	}
}

static void donor_ptrs(const double *tab, const double *d[ND])
{
	int j;
	for (j = 0; j < ND; j++)
		d[j] = tab + 3 * (j + 1);
}

START_TEST(test_rigid_exact)
{
	static double tab[NF * STRIDE], truth[NF * STRIDE];
	const double *don[ND];
	struct bp_rng *rng = bp_rng_new(1995);
	struct bp_rigid_diag d;
	int rep;
	donor_ptrs(tab, don);
	for (rep = 0; rep < 20; rep++) {
		moving_cluster(rng, tab, 0);
		memcpy(truth, tab, sizeof tab);
		cut(tab, STRIDE, 0, 5);    /* at the start: one side's context */
		cut(tab, STRIDE, 30, 25);  /* long */
		cut(tab, STRIDE, 57, 1);   /* two frames of context between */
		cut(tab, STRIDE, NF - 8, 8); /* at the end */
		/* Some donors missing here and there: 3 of 5 still seen. */
		tab[40 * STRIDE + 3] = NAN;
		tab[41 * STRIDE + 6 + 2] = NAN;
		tab[41 * STRIDE + 9] = NAN;
		tab[56 * STRIDE + 12] = NAN; /* in the context of the 57 gap */
		tab[58 * STRIDE + 15] = NAN;
		ck_assert_int_eq(bp_gapfill_rigid(tab, don, ND, NF, STRIDE, NULL,
		                                  &d), BP_OK);
		ck_assert_uint_eq(d.gaps, 4);
		ck_assert_uint_eq(d.gaps_filled, 4);
		ck_assert_uint_eq(d.frames_filled, 5 + 25 + 1 + 8);
		ck_assert_uint_eq(d.frames_nodonors, 0);
		ck_assert_double_lt(d.spread, 1e-9);
		ck_assert_double_lt(maxdist(truth, tab, STRIDE, 0, NF), 1e-9);
	}
	bp_rng_free(rng);
}
END_TEST

/* A target sliding steadily over the cluster (0.2 mm per frame, as skin
 * does) is followed exactly through the gap, the two sides joined
 * linearly in time; the spread reports the deformation. */
START_TEST(test_rigid_drift)
{
	static double tab[NF * STRIDE], truth[NF * STRIDE];
	const double *don[ND];
	struct bp_rng *rng = bp_rng_new(7);
	struct bp_rigid_diag d;
	struct bp_rigid_opts o;
	donor_ptrs(tab, don);
	moving_cluster(rng, tab, 0.2);
	memcpy(truth, tab, sizeof tab);
	cut(tab, STRIDE, 40, 30);
	ck_assert_int_eq(bp_gapfill_rigid(tab, don, ND, NF, STRIDE, NULL, &d),
	                 BP_OK);
	ck_assert_uint_eq(d.gaps_filled, 1);
	ck_assert_double_lt(maxdist(truth, tab, STRIDE, 40, 70), 1e-9);
	/* RMS of 0.2 (k - 5.5), k = 1..10, about the side's mean: 0.574. */
	ck_assert_double_eq_tol(d.spread, 0.2 * sqrt(99.0 / 12), 1e-9);
	/* maxlen: the gap is too long now. */
	memcpy(tab, truth, sizeof tab);
	cut(tab, STRIDE, 40, 30);
	bp_rigid_opts_default(&o);
	o.maxlen = 29;
	ck_assert_int_eq(bp_gapfill_rigid(tab, don, ND, NF, STRIDE, &o, &d),
	                 BP_OK);
	ck_assert_uint_eq(d.gaps_long, 1);
	ck_assert_uint_eq(d.frames_filled, 0);
	ck_assert(isnan(tab[50 * STRIDE]));
	ck_assert(isnan(d.spread));
	bp_rng_free(rng);
}
END_TEST

/* Too few donors: frames with 2 donors seen, or 3 collinear ones, stay
 * NaN; so does a gap whose context sees no 3 donors; fewer than 3 donors
 * in all is an error. */
START_TEST(test_rigid_few)
{
	static double tab[NF * STRIDE], truth[NF * STRIDE];
	const double *don[ND];
	struct bp_rng *rng = bp_rng_new(11);
	struct bp_rigid_diag d;
	size_t i;
	int j;
	donor_ptrs(tab, don);
	moving_cluster(rng, tab, 0);
	memcpy(truth, tab, sizeof tab);
	cut(tab, STRIDE, 20, 10);
	for (j = 3; j <= 5; j++) /* frame 24: donors 1, 2 only */
		cut(tab + 3 * j, STRIDE, 24, 1);
	cut(tab + 3 * 5, STRIDE, 25, 1); /* frame 25: 4 donors, fine */
	cut(tab, STRIDE, 60, 5);
	for (i = 0; i < NF; i++) /* donors 3-5 gone from 50 to 80 */
		if (i >= 50 && i < 80)
			for (j = 3; j <= 5; j++)
				cut(tab + 3 * j, STRIDE, i, 1);
	ck_assert_int_eq(bp_gapfill_rigid(tab, don, ND, NF, STRIDE, NULL, &d),
	                 BP_OK);
	ck_assert_uint_eq(d.gaps, 2);
	ck_assert_uint_eq(d.gaps_partial, 1);
	ck_assert_uint_eq(d.gaps_nocontext, 1);
	ck_assert_uint_eq(d.frames_filled, 9);
	ck_assert_uint_eq(d.frames_nodonors, 1);
	ck_assert(isnan(tab[24 * STRIDE]) && isnan(tab[24 * STRIDE + 2]));
	ck_assert_double_lt(maxdist(truth, tab, STRIDE, 20, 24), 1e-9);
	ck_assert_double_lt(maxdist(truth, tab, STRIDE, 25, 30), 1e-9);
	for (i = 60; i < 65; i++)
		ck_assert(isnan(tab[i * STRIDE + 1]));

	/* Collinear donors: three on a line. */
	{
		static const double line[4][3] = {{0, 0, 0}, {0, 50, 0},
		                                   {0, 120, 0}, {30, 30, 30}};
		static double t2[30 * 15];
		const double *d2[4];
		for (i = 0; i < 30; i++) {
			struct bp_pose T;
			tu_random_rotation(rng, T.R, PI);
			bp_vec_set(T.o, 10 * (double)i, 0, 0);
			bp_pose_apply(t2 + 15 * i, &T, cluster[0]);
			for (j = 0; j < 4; j++)
				bp_pose_apply(t2 + 15 * i + 3 * (j + 1), &T, line[j]);
		}
		for (j = 0; j < 4; j++)
			d2[j] = t2 + 3 * (j + 1);
		cut(t2, 15, 10, 3);
		cut(t2 + 12, 15, 11, 1); /* the fourth donor, frame 11 */
		ck_assert_int_eq(bp_gapfill_rigid(t2, d2, 4, 30, 15, NULL, &d),
		                 BP_OK);
		ck_assert_uint_eq(d.frames_filled, 2);
		ck_assert_uint_eq(d.frames_nodonors, 1);
		ck_assert(isnan(t2[15 * 11]));
		ck_assert(isfinite(t2[15 * 12]));
		/* All three donors left are collinear everywhere. */
		cut(t2, 15, 20, 2);
		ck_assert_int_eq(bp_gapfill_rigid(t2, d2, 3, 30, 15, NULL, &d),
		                 BP_OK);
		ck_assert_uint_eq(d.gaps_nocontext, 2);
		ck_assert_uint_eq(d.frames_filled, 0);
	}

	/* Arguments. */
	ck_assert_int_eq(bp_gapfill_rigid(tab, don, 2, NF, STRIDE, NULL, &d),
	                 BP_EINVAL);
	ck_assert_int_eq(bp_gapfill_rigid(tab, don, ND, NF, 2, NULL, &d),
	                 BP_EINVAL);
	ck_assert_int_eq(bp_gapfill_rigid(NULL, don, ND, NF, STRIDE, NULL, &d),
	                 BP_EINVAL);
	ck_assert_int_eq(bp_gapfill_rigid(tab, NULL, ND, NF, STRIDE, NULL, &d),
	                 BP_EINVAL);
	don[2] = tab; /* a donor that is the target */
	ck_assert_int_eq(bp_gapfill_rigid(tab, don, ND, NF, STRIDE, NULL, &d),
	                 BP_EINVAL);
	don[2] = NULL;
	ck_assert_int_eq(bp_gapfill_rigid(tab, don, ND, NF, STRIDE, NULL, &d),
	                 BP_EINVAL);
	{
		struct bp_rigid_opts o;
		donor_ptrs(tab, don);
		bp_rigid_opts_default(&o);
		o.nref = 0;
		ck_assert_int_eq(bp_gapfill_rigid(tab, don, ND, NF, STRIDE, &o,
		                                  &d), BP_EINVAL);
		bp_rigid_opts_default(&o);
		o.maxlen = 0;
		ck_assert_int_eq(bp_gapfill_rigid(tab, don, ND, NF, STRIDE, &o,
		                                  &d), BP_EINVAL);
	}
	bp_rng_free(rng);
}
END_TEST

static Suite *gapfill_suite(void)
{
	Suite *s = suite_create("gapfill");
	TCase *tc = tcase_create("core");
	tcase_set_timeout(tc, 60);
	tcase_add_test(tc, test_find);
	tcase_add_test(tc, test_spline_smooth);
	tcase_add_test(tc, test_spline_bound);
	tcase_add_test(tc, test_linear_line);
	tcase_add_test(tc, test_left);
	tcase_add_test(tc, test_neighbours);
	tcase_add_test(tc, test_rigid_exact);
	tcase_add_test(tc, test_rigid_drift);
	tcase_add_test(tc, test_rigid_few);
	suite_add_tcase(s, tc);
	return s;
}

int main(void)
{
	return tu_run(gapfill_suite());
}
