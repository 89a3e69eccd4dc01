/*
 * check_gapstream.c - unit tests of the streaming gap filler (gapfill.h):
 * on tables of several points with random gaps, the rows it gives back
 * are those of the whole-table functions applied point by point (bit for
 * bit for linear and spline fills, to 1e-9 mm for the rigid fill), gaps
 * at the ends and longer than the limit stay NaN, rows come out within a
 * bounded delay (constant memory), donors' own gaps are never used as
 * data, the rigid fill's fallback, and bad arguments.
 */
#include "bonepose/bonepose.h"
#include "gapfill.h"
#include "bonepose/geom.h"
#include "pose.h"
#include "bonepose/rng.h"
#include "testutil.h"

#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define NP 5             /* points per row */
#define NC (2 + 3 * NP)  /* frame, time, the points */
#define M 600            /* rows */

static size_t col(size_t k) { return 2 + 3 * k; }

/* A table of NP smooth trajectories: point k, coordinate c a sum of two
 * sines of random amplitude and phase. */
static void table(double *t, struct bp_rng *rng)
{
	double a[NP][3][2], ph[NP][3][2];
	size_t i, k, c, h;
	for (k = 0; k < NP; k++)
		for (c = 0; c < 3; c++)
			for (h = 0; h < 2; h++) {
				a[k][c][h] = 10 + 90 * bp_rng_uniform(rng);
				ph[k][c][h] = 2 * PI * bp_rng_uniform(rng);
			}
	for (i = 0; i < M; i++) {
		double tt = (double)i / 100;
		t[i * NC] = (double)i;
		t[i * NC + 1] = tt;
		for (k = 0; k < NP; k++)
			for (c = 0; c < 3; c++) {
				double v = 100.0 * (double)k;
				for (h = 0; h < 2; h++)
					v += a[k][c][h] *
					     sin(2 * PI * (double)(h + 1) * 0.9 * tt +
					         ph[k][c][h]);
				t[i * NC + col(k) + c] = v;
			}
	}
}

/* Random gaps: each point loses runs of 1 to 16 rows (some at the ends),
 * one coordinate or all three. */
static void cut_gaps(double *t, struct bp_rng *rng, size_t npts)
{
	size_t k, i, g;
	for (k = 0; k < npts; k++) {
		for (g = 0; g < 14; g++) {
			size_t len = 1 + (size_t)(16 * bp_rng_uniform(rng));
			size_t s = (size_t)((double)(M - len) * bp_rng_uniform(rng));
			int which = (int)(4 * bp_rng_uniform(rng));
			if (g == 0)
				s = 0; /* one gap at the start */
			if (g == 1)
				s = M - len; /* one at the end */
			for (i = s; i < s + len; i++) {
				if (which == 3) {
					t[i * NC + col(k)] = t[i * NC + col(k) + 1] =
					        t[i * NC + col(k) + 2] = NAN;
				} else {
					t[i * NC + col(k) + which] = NAN;
				}
			}
		}
	}
}

/* Stream the table through s; out receives the rows popped.  Checks that
 * row i is out once row i + delay has been pushed. */
static void run_stream(struct bp_gapfill_stream *s, const double *in,
                       double *out, size_t delay)
{
	size_t i, got = 0;
	for (i = 0; i < M; i++) {
		ck_assert_int_eq(bp_gapfill_stream_push(s, in + i * NC), BP_OK);
		while (bp_gapfill_stream_pop(s, out + got * NC))
			got++;
		ck_assert_msg(got + delay >= i + 1, "row %zu pushed, only %zu out",
		              i, got);
	}
	ck_assert_int_eq(bp_gapfill_stream_end(s), BP_OK);
	while (got < M + 1 && bp_gapfill_stream_pop(s, out + got * NC))
		got++;
	ck_assert_uint_eq(got, M);
	ck_assert_int_eq(bp_gapfill_stream_pop(s, out), 0);
	ck_assert_int_eq(bp_gapfill_stream_push(s, in), BP_EINVAL);
}

/* Same values, NaN where NaN (bit for bit when tol is 0). */
static void same(const double *a, const double *b, double tol)
{
	size_t i;
	for (i = 0; i < (size_t)M * NC; i++) {
		if (isnan(a[i]) || isnan(b[i])) {
			ck_assert_msg(isnan(a[i]) && isnan(b[i]), "value %zu: %g vs %g",
			              i, a[i], b[i]);
			continue;
		}
		if (tol == 0)
			ck_assert_msg(a[i] == b[i], "value %zu: %.17g vs %.17g", i, a[i],
			              b[i]);
		else
			ck_assert_double_eq_tol(a[i], b[i], tol);
	}
}

/* Linear and spline, maxlen 8 and 12: the rows equal those of
 * bp_gapfill_fill() on each point's column of the whole table. */
START_TEST(test_interp_equal)
{
	static double in[M * NC], ref[M * NC], out[M * NC];
	struct bp_rng *rng = bp_rng_new(7);
	struct bp_gapfill_point pts[NP];
	struct bp_gapfill_stream_opts so;
	struct bp_gapfill_stream *s;
	struct bp_gapfill_stream_diag d;
	int method, trial;
	size_t k;
	for (trial = 0; trial < 6; trial++)
		for (method = 0; method < 2; method++) {
			struct bp_gapfill_opts go;
			struct bp_gapfill_diag gd;
			size_t gaps = 0, filled = 0, left = 0, edge = 0, lng = 0;
			size_t sfill = 0, sleft = 0;
			table(in, rng);
			cut_gaps(in, rng, NP);
			memcpy(ref, in, sizeof ref);
			bp_gapfill_opts_default(&go);
			go.method = method;
			go.maxlen = trial % 2 ? 8 : 12;
			for (k = 0; k < NP; k++) {
				ck_assert_int_eq(bp_gapfill_fill(ref + col(k), M, NC, 3, &go,
				                                 &gd), BP_OK);
				gaps += gd.gaps;
				filled += gd.filled_linear + gd.filled_spline;
				edge += gd.left_edge;
				lng += gd.left_long;
				sfill += gd.samples_filled;
				sleft += gd.samples_left;
			}
			left = edge + lng;
			for (k = 0; k < NP; k++) {
				pts[k].col = col(k);
				pts[k].method = method;
				pts[k].fallback = BP_GAPFILL_NONE;
				pts[k].donors = NULL;
				pts[k].ndonors = 0;
			}
			bp_gapfill_stream_opts_default(&so);
			so.maxlen = go.maxlen;
			ck_assert_int_eq(bp_gapfill_stream_new(&s, NC, pts, NP, &so),
			                 BP_OK);
			/* A row waits at most for a gap of maxlen and its context. */
			run_stream(s, in, out, so.maxlen + so.window + 1);
			same(ref, out, 0);
			bp_gapfill_stream_diag(s, &d);
			ck_assert_uint_eq(d.gaps, gaps);
			ck_assert_uint_eq(d.filled_linear + d.filled_spline +
			                  d.spline_as_linear, filled);
			ck_assert_uint_eq(d.left_edge, edge);
			ck_assert_uint_eq(d.left_long, lng);
			ck_assert_uint_eq(d.left_edge + d.left_long, left);
			ck_assert_uint_eq(d.samples_filled, sfill);
			ck_assert_uint_eq(d.samples_left, sleft);
			ck_assert_uint_gt(d.left_edge, 0);
			ck_assert_uint_gt(d.left_long, 0);
			if (method == BP_GAPFILL_SPLINE)
				ck_assert_uint_gt(d.filled_spline, 0);
			{
				size_t f, l, tf = 0, tl = 0;
				for (k = 0; k < NP; k++) {
					bp_gapfill_stream_point(s, k, &f, &l);
					tf += f;
					tl += l;
				}
				ck_assert_uint_eq(tf, sfill);
				ck_assert_uint_eq(tl, sleft);
			}
			bp_gapfill_stream_free(s);
		}
	bp_rng_free(rng);
}
END_TEST

/* A long table through a filler: the rows come out with a delay bounded
 * by maxlen + context whatever the length (memory constant), the first
 * and last rows never filled. */
START_TEST(test_long_table)
{
	struct bp_gapfill_point p = {0, BP_GAPFILL_SPLINE, BP_GAPFILL_NONE,
	                             NULL, 0};
	struct bp_gapfill_stream *s;
	struct bp_gapfill_stream_diag d;
	double row[3], o[3];
	size_t i, got = 0, n = 200000, maxlag = 0;
	ck_assert_int_eq(bp_gapfill_stream_new(&s, 3, &p, 1, NULL), BP_OK);
	for (i = 0; i < n; i++) {
		int missing = i % 97 < 5 || i >= n - 2;
		row[0] = missing ? NAN : (double)i;
		row[1] = missing ? NAN : 2 * (double)i;
		row[2] = missing ? NAN : 7;
		ck_assert_int_eq(bp_gapfill_stream_push(s, row), BP_OK);
		while (bp_gapfill_stream_pop(s, o)) {
			/* A straight line: the spline restores it. */
			if (got >= 5 && got < n - 2) {
				ck_assert_double_eq_tol(o[0], (double)got, 1e-9);
				ck_assert_double_eq_tol(o[1], 2 * (double)got, 1e-9);
			}
			got++;
		}
		if (i + 1 - got > maxlag)
			maxlag = i + 1 - got;
	}
	ck_assert_int_eq(bp_gapfill_stream_end(s), BP_OK);
	while (bp_gapfill_stream_pop(s, o)) {
		if (got >= n - 2)
			ck_assert(isnan(o[0]) && isnan(o[2]));
		got++;
	}
	ck_assert_uint_eq(got, n);
	ck_assert_uint_le(maxlag, 10 + 10 + 1);
	bp_gapfill_stream_diag(s, &d);
	ck_assert_uint_eq(d.left_edge, 2);
	ck_assert_uint_eq(d.samples_left, 5 + 2);
	ck_assert_uint_eq(d.filled_spline, d.gaps - 2);
	bp_gapfill_stream_free(s);
}
END_TEST

/* A rigid cluster of NP markers moved by random poses: the rigid fill of
 * interior gaps is exact and equals bp_gapfill_rigid() on the whole
 * table; end gaps stay NaN (the whole-table function fills them). */
START_TEST(test_rigid)
{
	static double in[M * NC], ref[M * NC], out[M * NC], truth[M * NC];
	struct bp_rng *rng = bp_rng_new(11);
	double local[NP][3];
	size_t donors[NP][NP - 1], i, k, j, c;
	struct bp_gapfill_point pts[NP];
	struct bp_gapfill_stream *s;
	struct bp_gapfill_stream_diag d;
	for (k = 0; k < NP; k++)
		for (c = 0; c < 3; c++)
			local[k][c] = 100 * (2 * bp_rng_uniform(rng) - 1);
	for (i = 0; i < M; i++) {
		struct bp_pose P;
		double tt = (double)i / 100;
		double ax[3] = {sin(tt), 1, cos(0.5 * tt)};
		bp_vec_normalize(ax);
		bp_mat_rot_axis(P.R, ax, 0.8 * sin(2 * PI * 0.7 * tt));
		bp_vec_set(P.o, 1300 * tt, 900 + 30 * sin(2 * PI * tt), 50);
		in[i * NC] = (double)i;
		in[i * NC + 1] = tt;
		for (k = 0; k < NP; k++)
			bp_pose_apply(in + i * NC + col(k), &P, local[k]);
	}
	memcpy(truth, in, sizeof truth);
	/* Gaps in points 0 and 1 only, so that 3 donors are always seen. */
	cut_gaps(in, rng, 2);
	memcpy(ref, in, sizeof ref);
	for (k = 0; k < NP; k++) {
		for (j = 0, c = 0; j < NP; j++)
			if (j != k)
				donors[k][c++] = col(j);
		pts[k].col = col(k);
		pts[k].method = BP_GAPFILL_RIGID;
		pts[k].fallback = BP_GAPFILL_NONE;
		pts[k].donors = donors[k];
		pts[k].ndonors = NP - 1;
	}
	{
		struct bp_gapfill_stream_opts so;
		bp_gapfill_stream_opts_default(&so);
		so.maxlen = 16;
		ck_assert_int_eq(bp_gapfill_stream_new(&s, NC, pts, NP, &so), BP_OK);
	}
	run_stream(s, in, out, 16 + 10 + 1);
	/* The whole-table rigid fill of points 0 and 1, from the original
	 * donors. */
	for (k = 0; k < 2; k++) {
		const double *dp[NP - 1];
		struct bp_rigid_opts ro;
		for (j = 0; j < NP - 1; j++)
			dp[j] = in + donors[k][j];
		bp_rigid_opts_default(&ro);
		ro.maxlen = 16;
		ck_assert_int_eq(bp_gapfill_rigid(ref + col(k), dp, NP - 1, M, NC,
		                                  &ro, NULL), BP_OK);
	}
	for (i = 0; i < M; i++)
		for (k = 0; k < 2; k++) {
			const double *o = out + i * NC + col(k);
			const double *r = ref + i * NC + col(k);
			const double *t = truth + i * NC + col(k);
			const double *x = in + i * NC + col(k);
			int gap = !(isfinite(x[0]) && isfinite(x[1]) && isfinite(x[2]));
			/* The gaps at the ends: NaN here, filled by the other. */
			int atend = 0;
			size_t e;
			for (e = i; gap && e < M; e++) {
				const double *y = in + e * NC + col(k);
				if (isfinite(y[0]) && isfinite(y[1]) && isfinite(y[2]))
					break;
			}
			if (gap && e == M)
				atend = 1;
			for (e = i; gap && !atend; e--) {
				const double *y = in + e * NC + col(k);
				if (isfinite(y[0]) && isfinite(y[1]) && isfinite(y[2]))
					break;
				if (e == 0) {
					atend = 1;
					break;
				}
			}
			if (atend) {
				ck_assert(isnan(o[0]) && isnan(o[1]) && isnan(o[2]));
				continue;
			}
			if (isnan(r[0])) { /* longer than maxlen */
				ck_assert(isnan(o[0]) && isnan(o[1]) && isnan(o[2]));
				continue;
			}
			for (c = 0; c < 3; c++) {
				ck_assert_double_eq_tol(o[c], r[c], 1e-9);
				ck_assert_double_eq_tol(o[c], t[c], 1e-9);
			}
		}
	bp_gapfill_stream_diag(s, &d);
	ck_assert_uint_gt(d.filled_rigid, 10);
	ck_assert_uint_eq(d.left_edge, 4);
	ck_assert_uint_eq(d.partial_rigid + d.left_nodonors, 0);
	ck_assert_double_lt(d.rigid_spread, 1e-9);
	bp_gapfill_stream_free(s);
	bp_rng_free(rng);
}
END_TEST

/* A rigid gap whose donors are missing with it: left NaN without a
 * fallback, filled by the spline with one; a donor's own filled gap is
 * never data. */
START_TEST(test_rigid_fallback)
{
	static double in[M * NC], out[M * NC], out2[M * NC];
	struct bp_rng *rng = bp_rng_new(3);
	size_t donors[3] = {col(1), col(2), col(3)}, i, k;
	struct bp_gapfill_point pts[2];
	struct bp_gapfill_stream *s;
	struct bp_gapfill_stream_diag d;
	table(in, rng);
	/* Point 0 misses rows 100-104; donors 1 and 2 miss 101-103 too (so
	 * that frames 101-103 see one donor); point 1 is filled linearly. */
	for (i = 100; i < 105; i++)
		for (k = 0; k < 3; k++)
			in[i * NC + col(0) + k] = NAN;
	for (i = 101; i < 104; i++)
		for (k = 0; k < 3; k++)
			in[i * NC + col(1) + k] = in[i * NC + col(2) + k] = NAN;
	pts[0].col = col(0);
	pts[0].method = BP_GAPFILL_RIGID;
	pts[0].fallback = BP_GAPFILL_NONE;
	pts[0].donors = donors;
	pts[0].ndonors = 3;
	pts[1].col = col(1);
	pts[1].method = BP_GAPFILL_LINEAR;
	pts[1].fallback = BP_GAPFILL_NONE;
	pts[1].donors = NULL;
	pts[1].ndonors = 0;
	ck_assert_int_eq(bp_gapfill_stream_new(&s, NC, pts, 2, NULL), BP_OK);
	run_stream(s, in, out, 10 + 10 + 1);
	bp_gapfill_stream_diag(s, &d);
	/* Rows 100 and 104 see three donors (no curvature: the cluster is
	 * not rigid here, but they are filled), 101-103 do not. */
	ck_assert_uint_eq(d.partial_rigid, 1);
	ck_assert_uint_eq(d.filled_linear, 1);
	ck_assert(isfinite(out[100 * NC + col(0)]));
	ck_assert(isnan(out[102 * NC + col(0)]));
	ck_assert(isfinite(out[102 * NC + col(1)]));
	bp_gapfill_stream_free(s);
	/* Fallback spline: the whole gap by the spline. */
	pts[0].fallback = BP_GAPFILL_SPLINE;
	ck_assert_int_eq(bp_gapfill_stream_new(&s, NC, pts, 2, NULL), BP_OK);
	run_stream(s, in, out2, 10 + 10 + 1);
	bp_gapfill_stream_diag(s, &d);
	ck_assert_uint_eq(d.filled_fallback, 1);
	ck_assert_uint_eq(d.samples_left, 0);
	{
		double ref[M * 3];
		struct bp_gapfill_opts go;
		for (i = 0; i < M; i++)
			memcpy(ref + 3 * i, in + i * NC + col(0), 3 * sizeof *ref);
		bp_gapfill_opts_default(&go);
		ck_assert_int_eq(bp_gapfill_fill(ref, M, 3, 3, &go, NULL), BP_OK);
		for (i = 100; i < 105; i++)
			for (k = 0; k < 3; k++)
				ck_assert(out2[i * NC + col(0) + k] == ref[3 * i + k]);
	}
	bp_gapfill_stream_free(s);
	bp_rng_free(rng);
}
END_TEST

START_TEST(test_invalid)
{
	size_t donors[3] = {3, 6, 9}, bad[3] = {0, 3, 6};
	struct bp_gapfill_point p = {0, BP_GAPFILL_RIGID, BP_GAPFILL_NONE,
	                             donors, 3};
	struct bp_gapfill_stream_opts o;
	struct bp_gapfill_stream *s = (struct bp_gapfill_stream *)&p;
	ck_assert_int_eq(bp_gapfill_stream_new(&s, 12, &p, 1, NULL), BP_OK);
	bp_gapfill_stream_free(s);
	ck_assert_int_eq(bp_gapfill_stream_new(&s, 11, &p, 1, NULL), BP_EINVAL);
	ck_assert_ptr_null(s);
	ck_assert_int_eq(bp_gapfill_stream_new(&s, 12, &p, 0, NULL), BP_EINVAL);
	p.ndonors = 2;
	ck_assert_int_eq(bp_gapfill_stream_new(&s, 12, &p, 1, NULL), BP_EINVAL);
	p.ndonors = 3;
	p.donors = bad;
	ck_assert_int_eq(bp_gapfill_stream_new(&s, 12, &p, 1, NULL), BP_EINVAL);
	p.donors = donors;
	p.fallback = 7;
	ck_assert_int_eq(bp_gapfill_stream_new(&s, 12, &p, 1, NULL), BP_EINVAL);
	p.fallback = BP_GAPFILL_NONE;
	p.method = 9;
	ck_assert_int_eq(bp_gapfill_stream_new(&s, 12, &p, 1, NULL), BP_EINVAL);
	p.method = BP_GAPFILL_LINEAR;
	p.col = 10;
	ck_assert_int_eq(bp_gapfill_stream_new(&s, 12, &p, 1, NULL), BP_EINVAL);
	p.col = 0;
	bp_gapfill_stream_opts_default(&o);
	o.maxlen = 0;
	ck_assert_int_eq(bp_gapfill_stream_new(&s, 12, &p, 1, &o), BP_EINVAL);
	bp_gapfill_stream_opts_default(&o);
	o.window = 1;
	ck_assert_int_eq(bp_gapfill_stream_new(&s, 12, &p, 1, &o), BP_EINVAL);
	bp_gapfill_stream_opts_default(&o);
	o.nref = 0;
	ck_assert_int_eq(bp_gapfill_stream_new(&s, 12, &p, 1, &o), BP_EINVAL);
}
END_TEST

int main(void)
{
	Suite *s = suite_create("gapstream");
	TCase *tc = tcase_create("core");
	tcase_set_timeout(tc, 60);
	tcase_add_test(tc, test_interp_equal);
	tcase_add_test(tc, test_long_table);
	tcase_add_test(tc, test_rigid);
	tcase_add_test(tc, test_rigid_fallback);
	tcase_add_test(tc, test_invalid);
	suite_add_tcase(s, tc);
	return tu_run(s);
}
