/*
 * check_filter.c - unit tests of the zero-lag Butterworth filter
 * (filter.h): the double-pass response against the closed form of the
 * bilinear-transform Butterworth filter, 1/sqrt(2) at the cutoff both
 * computed and measured on long sines, sines far below the cutoff passed
 * unchanged up to the ends, sines far above attenuated as designed, zero
 * phase (fitted phase and the centre of a symmetric pulse), gaps (NaN
 * runs) left alone and runs filtered independently, argument errors, and
 * Winter's residual analysis on harmonics plus white noise; SciPy's
 * sosfiltfilt values, the accuracy over the range of cutoffs, and the
 * check of a time column against the rate (table.h) that lowpass makes.
 */
#include "bonepose/bonepose.h"
#include "filter.h"
#include "bonepose/rng.h"
#include "bonepose/table.h"
#include "testutil.h"

#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

/* The closed form of the double pass: 1 / (1 + (tan(pi f / fs) / Wc)^(2N))
 * with Wc = tan(pi fc / fs) / C (corrected) or tan(pi fc / fs). */
static double closed_form(int N, double fc, double fs, int corrected,
                          double f)
{
	double C = corrected ? pow(sqrt(2.0) - 1, 1.0 / (2 * N)) : 1;
	double wc = tan(PI * fc / fs) / C, w = tan(PI * f / fs);
	return 1 / (1 + pow(w / wc, 2 * N));
}

/* Least-squares amplitude and phase of y[i0..i1) ~ a cos(w i) + b sin(w i)
 * (w in rad per sample): y = A cos(w i - phi). */
static void fit_sine(const double *y, size_t i0, size_t i1, double w,
                     double *amp, double *phi)
{
	double scc = 0, sss = 0, scs = 0, syc = 0, sys = 0, det, a, b;
	size_t i;
	for (i = i0; i < i1; i++) {
		double c = cos(w * (double)i), s = sin(w * (double)i);
		scc += c * c;
		sss += s * s;
		scs += c * s;
		syc += y[i] * c;
		sys += y[i] * s;
	}
	det = scc * sss - scs * scs;
	a = (syc * sss - sys * scs) / det;
	b = (sys * scc - syc * scs) / det;
	*amp = hypot(a, b);
	*phi = atan2(b, a);
}

START_TEST(test_design_errors)
{
	struct bp_butter f;
	double x[8] = {1, 2, 3, 4, 5, 6, 7, 8};
	ck_assert_int_eq(bp_filter_design(&f, 2, 50, 100, 0), BP_EINVAL);
	ck_assert_int_eq(f.order, 0);
	ck_assert(isnan(f.fc) && isnan(f.fs));
	ck_assert_int_eq(bp_filter_design(&f, 2, 60, 100, 0), BP_EINVAL);
	ck_assert_int_eq(bp_filter_design(&f, 2, 0, 100, 0), BP_EINVAL);
	ck_assert_int_eq(bp_filter_design(&f, 2, -1, 100, 0), BP_EINVAL);
	ck_assert_int_eq(bp_filter_design(&f, 2, NAN, 100, 0), BP_EINVAL);
	ck_assert_int_eq(bp_filter_design(&f, 2, 6, 0, 0), BP_EINVAL);
	ck_assert_int_eq(bp_filter_design(&f, 2, 6, INFINITY, 0), BP_EINVAL);
	ck_assert_int_eq(bp_filter_design(&f, 0, 6, 100, 0), BP_EINVAL);
	ck_assert_int_eq(bp_filter_design(&f, BP_FILTER_MAXORDER + 1, 6, 100, 0),
	                 BP_EINVAL);
	ck_assert_int_eq(bp_filter_design(&f, 2, 6, 100, 4), BP_EINVAL);
	ck_assert_int_eq(bp_filter_design(NULL, 2, 6, 100, 0), BP_EINVAL);
	/* A filter that failed to design is refused everywhere. */
	ck_assert(isnan(bp_filter_response(&f, 1)));
	ck_assert_uint_eq(bp_filter_padlen(&f), 0);
	ck_assert_int_eq(bp_filter_zerolag(&f, x, 8, 1, NULL, NULL), BP_EINVAL);
	ck_assert(x[0] == 1 && x[7] == 8);
	/* Just below Nyquist is fine. */
	ck_assert_int_eq(bp_filter_design(&f, 2, 49.9, 100, 0), BP_OK);
	ck_assert(f.fc_pass < 50);
	ck_assert_int_eq(bp_filter_zerolag(&f, x, 8, 0, NULL, NULL), BP_EINVAL);
	ck_assert_int_eq(bp_filter_zerolag(&f, NULL, 8, 1, NULL, NULL),
	                 BP_EINVAL);
	{
		struct bp_filter_opts o;
		bp_filter_opts_default(&o);
		o.minrun = 0;
		ck_assert_int_eq(bp_filter_zerolag(&f, x, 8, 1, &o, NULL),
		                 BP_EINVAL);
	}
	ck_assert_int_eq(bp_filter_zerolag(&f, NULL, 0, 1, NULL, NULL), BP_OK);
}
END_TEST

/* Winter's correction factor, the response at fc, and the closed form
 * everywhere, for every order and cutoffs from 0.5 % to 49 % of fs. */
START_TEST(test_response)
{
	static const double fcs[] = {0.5, 2, 6, 15, 30, 45, 49};
	struct bp_butter f;
	double maxerr = 0, maxfc = 0;
	int N, c;
	size_t i, j;
	ck_assert_int_eq(bp_filter_design(&f, 2, 6, 100, 0), BP_OK);
	/* Winter's 0.802 for N = 2: the prewarped cutoffs' ratio. */
	ck_assert_double_eq_tol(tan(PI * 6 / 100) / f.wc, 0.802, 5e-4);
	ck_assert_int_eq(f.corrected, 1);
	for (N = 1; N <= BP_FILTER_MAXORDER; N++)
		for (c = 0; c < 2; c++)
			for (i = 0; i < sizeof fcs / sizeof *fcs; i++) {
				double fc = fcs[i], g;
				ck_assert_int_eq(bp_filter_design(&f, N, fc, 100,
				                 c ? 0 : BP_FILTER_UNCORRECTED), BP_OK);
				ck_assert_int_eq(f.nsect, (N + 1) / 2);
				g = bp_filter_response(&f, fc);
				if (c)
					maxfc = fmax(maxfc,
					             fabs(g - BP_FILTER_GAIN_AT_FC));
				else
					ck_assert_double_eq_tol(g, 0.5, 1e-12);
				/* The delta form: exactly 1 at 0 Hz. */
				ck_assert(bp_filter_response(&f, 0) == 1);
				ck_assert_double_eq_tol(bp_filter_response(&f, 50), 0,
				                        1e-12);
				/* Periodic in f with period fs, even in f. */
				ck_assert_double_eq_tol(bp_filter_response(&f, 100 + fc),
				                        g, 1e-9);
				ck_assert_double_eq_tol(bp_filter_response(&f, -fc), g,
				                        1e-12);
				for (j = 0; j <= 200; j++) {
					double fr = 0.2499 * (double)j, e;
					e = fabs(bp_filter_response(&f, fr) -
					         closed_form(N, fc, 100, c, fr));
					maxerr = fmax(maxerr, e);
				}
				/* The pass's own cutoff: -3 dB of one pass there. */
				ck_assert_double_eq_tol(
					bp_filter_response(&f, f.fc_pass), 0.5, 1e-9);
			}
	ck_assert_double_le(maxfc, 1e-12);
	ck_assert_double_le(maxerr, 1e-11);
}
END_TEST

/* The input of the reference values below: three sines and a line,
 * 240 samples at 100 Hz. */
static double ref_input(size_t i)
{
	double t = (double)i / 100;
	return 40 * sin(2 * PI * 0.8 * t + 0.5) + 7 * sin(2 * PI * 9 * t + 1.1) +
	       3 * cos(2 * PI * 23 * t) + 0.25 * (double)i;
}

/*
 * Against SciPy: the same input filtered by scipy.signal.sosfiltfilt
 * (SciPy 1.17.1, NumPy 2.4.6) with sos = butter(N, 2 fc_pass / fs,
 * output='sos'), padtype='odd' and padlen the padding used here (the
 * automatic one, cut to 239 for N = 8), fc_pass the pass's own cutoff of
 * filter.h (Winter's correction, or fc itself uncorrected).  SciPy's pass
 * is the same filter (odd extension, each pass started in the steady
 * state of its first sample) run in the transposed direct form; the two
 * agree to rounding.  Samples 0, 1, 2, 10, 60, 119, 180, 237, 238, 239.
 */
START_TEST(test_scipy)
{
	static const struct {
		int order, flags;
		double fc;
		double y[10];
	} ref[] = {
		{2, 0, 6, {28.415473676007053, 27.463705517918193,
		           26.634183650474125, 36.967329333263891,
		           -0.6046713179419636, 36.189405966328302,
		           41.612329866619973, 53.359229836661797,
		           53.812568026823179, 54.155523758541619}},
		{3, BP_FILTER_UNCORRECTED, 10,
		 {28.415474037710535, 27.276119105523673, 26.15229170157891,
		  38.557542009696654, -1.7288331622531024, 34.567162102094414,
		  43.360233543490068, 54.772357540030086, 54.55303110139586,
		  54.155526877765773}},
		{8, 0, 4, {28.415474262771511, 28.643080207231989,
		           28.901663425949554, 34.516162929305473,
		           0.25672412559458169, 37.637136117119553,
		           40.150336047630169, 51.018473054477141,
		           52.593529866434153, 54.15554129485114}},
		{1, 0, 2, {28.415472694027045, 28.601761030841658,
		           28.819334321974726, 35.809525846370413,
		           0.96886357883991692, 36.649783656650435,
		           40.8701333126278, 51.434915934187366,
		           52.773464113882646, 54.155532082871339}},
	};
	static const size_t at[10] = {0, 1, 2, 10, 60, 119, 180, 237, 238, 239};
	double x[240], maxe = 0;
	size_t k, i;
	for (k = 0; k < sizeof ref / sizeof *ref; k++) {
		struct bp_butter f;
		ck_assert_int_eq(bp_filter_design(&f, ref[k].order, ref[k].fc, 100,
		                                  ref[k].flags), BP_OK);
		for (i = 0; i < 240; i++)
			x[i] = ref_input(i);
		ck_assert_int_eq(bp_filter_zerolag(&f, x, 240, 1, NULL, NULL),
		                 BP_OK);
		for (i = 0; i < 10; i++)
			maxe = fmax(maxe, fabs(x[at[i]] - ref[k].y[i]));
	}
	ck_assert_double_le(maxe, 1e-11);
}
END_TEST

/*
 * Low cutoffs and the highest: the delta form keeps the poles near z = 1
 * to full precision, so a constant passes exactly and a line and a sine
 * at a tenth of the cutoff come out as the closed form says, to 1e-9 of
 * their amplitude two paddings from the ends (the transposed direct form
 * was 4e-8 off at 1e-5 fs, order 2, and 2e-9 at 1e-4 fs, order 10), and
 * the design refuses cutoffs outside [BP_FILTER_FC_MIN, BP_FILTER_FC_MAX]
 * times fs.
 */
START_TEST(test_cutoff_range)
{
	static const struct {
		int order;
		double r; /* fc / fs */
	} c[] = {{2, 1e-5}, {3, 1e-5}, {10, 1e-4}, {2, BP_FILTER_FC_MAX},
	         {10, BP_FILTER_FC_MAX}};
	const double fs = 100;
	struct bp_butter f;
	size_t k, i;
	for (k = 0; k < sizeof c / sizeof *c; k++) {
		double fc = c[k].r * fs, w = 2 * PI * fc / 10 / fs, h, ec = 0,
		       el = 0, es = 0, top;
		size_t pad, m;
		double *y;
		ck_assert_int_eq(bp_filter_design(&f, c[k].order, fc, fs, 0), BP_OK);
		h = bp_filter_response(&f, fc / 10);
		ck_assert_double_eq_tol(h, closed_form(c[k].order, fc, fs, 1,
		                                       fc / 10), 1e-12);
		pad = bp_filter_padlen(&f);
		m = 4 * pad + 1000;
		y = malloc(m * sizeof *y);
		ck_assert_ptr_nonnull(y);
		for (i = 0; i < m; i++)
			y[i] = 100;
		ck_assert_int_eq(bp_filter_zerolag(&f, y, m, 1, NULL, NULL), BP_OK);
		for (i = 0; i < m; i++)
			ec = fmax(ec, fabs(y[i] - 100));
		top = 100 + 0.1 * (double)m;
		for (i = 0; i < m; i++)
			y[i] = 100 + 0.1 * (double)i;
		ck_assert_int_eq(bp_filter_zerolag(&f, y, m, 1, NULL, NULL), BP_OK);
		for (i = 2 * pad; i < m - 2 * pad; i++)
			el = fmax(el, fabs(y[i] - (100 + 0.1 * (double)i)) / top);
		for (i = 0; i < m; i++)
			y[i] = 100 * sin(w * (double)i + 0.3);
		ck_assert_int_eq(bp_filter_zerolag(&f, y, m, 1, NULL, NULL), BP_OK);
		for (i = 2 * pad; i < m - 2 * pad; i++)
			es = fmax(es, fabs(y[i] - h * 100 * sin(w * (double)i + 0.3)) /
			                      100);
		free(y);
		ck_assert_msg(ec == 0, "order %d, fc %g fs: a constant off by %g",
		              c[k].order, c[k].r, ec);
		ck_assert_msg(el <= 1e-9, "order %d, fc %g fs: a line off by %g",
		              c[k].order, c[k].r, el);
		ck_assert_msg(es <= 1e-9, "order %d, fc %g fs: a sine off by %g",
		              c[k].order, c[k].r, es);
	}
	/* The limits, and just outside them. */
	ck_assert_int_eq(bp_filter_design(&f, 2, BP_FILTER_FC_MIN * fs, fs, 0),
	                 BP_OK);
	ck_assert_double_eq_tol(bp_filter_response(&f, f.fc),
	                        BP_FILTER_GAIN_AT_FC, 1e-12);
	ck_assert_double_eq_tol(bp_filter_response(&f, f.fc / 10),
	                        closed_form(2, f.fc, fs, 1, f.fc / 10), 1e-12);
	ck_assert_int_eq(bp_filter_design(&f, 2, 0.99 * BP_FILTER_FC_MIN * fs,
	                                  fs, 0), BP_EINVAL);
	ck_assert_int_eq(bp_filter_design(&f, 2, 1.0001 * BP_FILTER_FC_MAX * fs,
	                                  fs, 0), BP_EINVAL);
	ck_assert_int_eq(bp_filter_design(&f, 2, 1e-9, 100, 0), BP_EINVAL);
}
END_TEST

/*
 * Samples near the largest double: the filter is linear, so a run beyond
 * 2^1000 is filtered scaled by a power of two and comes out as the same
 * run at 1 would, times that power, to the bit (the reflection and the
 * sections' sums overflowed: every sample NaN); so does the residual
 * analysis (its squares overflowed: no cutoff).
 */
START_TEST(test_huge_samples)
{
	enum { M = 400 };
	double x[M], y[M];
	struct bp_butter f;
	struct bp_residual_result a, b;
	struct bp_rng *rng = bp_rng_new(11);
	size_t i;
	for (i = 0; i < M; i++)
		x[i] = 1.5 * sin(0.1 * (double)i) / (1 + 1e-3 * (double)i) +
		       bp_rng_gauss(rng, 0.01);
	ck_assert_int_eq(bp_filter_design(&f, 4, 6, 100, 0), BP_OK);
	for (i = 0; i < M; i++)
		y[i] = ldexp(x[i], 1020);
	ck_assert_int_eq(bp_filter_zerolag(&f, x, M, 1, NULL, NULL), BP_OK);
	ck_assert_int_eq(bp_filter_zerolag(&f, y, M, 1, NULL, NULL), BP_OK);
	for (i = 0; i < M; i++)
		ck_assert(y[i] == ldexp(x[i], 1020));
	ck_assert_int_eq(bp_filter_residual(x, M, 1, 100, NULL, &a, NULL, NULL),
	                 BP_OK);
	ck_assert_int_eq(bp_filter_residual(y, M, 1, 100, NULL, &b, NULL, NULL),
	                 BP_OK);
	ck_assert(a.fc == b.fc);
	ck_assert(b.intercept == ldexp(a.intercept, 1020));
	ck_assert(b.rfit == ldexp(a.rfit, 1020));
	bp_rng_free(rng);
}
END_TEST

/*
 * The time column against the rate (table.h), which lowpass checks before
 * it filters: uniform times pass (rounded to a fifth of a sample too, and
 * with NaN times), another rate is told by the median step, a dropped
 * stretch, a repeated row and a slowly drifting rate by their row.
 */
START_TEST(test_time_check)
{
	enum { M = 400 };
	double t[M], u[M];
	struct bp_error err;
	size_t i, row;
	for (i = 0; i < M; i++)
		t[i] = 2.5 + (double)i / 100;
	ck_assert_int_eq(bp_table_check_time(t, M, 1, 100, &row, &err), BP_OK);
	ck_assert_uint_eq(row, M);
	/* Times to 3 decimals at 120 Hz (a fifth of a sample), NaN times. */
	for (i = 0; i < M; i++)
		u[i] = round((double)i / 120 * 1000) / 1000;
	u[7] = u[8] = NAN;
	ck_assert_int_eq(bp_table_check_time(u, M, 1, 120, &row, &err), BP_OK);
	/* Sampled at 200 Hz under a rate of 100: the median. */
	for (i = 0; i < M; i++)
		u[i] = (double)i / 200;
	ck_assert_int_eq(bp_table_check_time(u, M, 1, 100, &row, &err),
	                 BP_EDEGEN);
	ck_assert_uint_eq(row, M);
	ck_assert_str_eq(err.msg, "disagrees with the time column, whose "
	                 "median step is 0.005 s (200 Hz)");
	/* Rows 100 to 109 dropped: the first row after them. */
	for (i = 0; i < M; i++)
		u[i] = (double)(i < 100 ? i : i + 10) / 100;
	ck_assert_int_eq(bp_table_check_time(u, M, 1, 100, &row, &err),
	                 BP_EDEGEN);
	ck_assert_uint_eq(row, 100);
	ck_assert_str_eq(err.msg, "time 1.1 s is 11 samples (at 100 Hz) after "
	                 "the previous row's, not 1: rows missing, or not sampled "
	                 "at a constant rate");
	/* A row repeated (the same time twice). */
	memcpy(u, t, sizeof u);
	u[50] = u[49];
	ck_assert_int_eq(bp_table_check_time(u, M, 1, 100, &row, &err),
	                 BP_EDEGEN);
	ck_assert_uint_eq(row, 50);
	ck_assert_str_eq(err.msg, "time 2.99 s is 0 samples (at 100 Hz) after "
	                 "the previous row's, not 1: rows repeated or out of "
	                 "order, or not sampled at a constant rate");
	/* A rate 1 % off: every step within a quarter of a sample, the sum
	 * off by more after 26 rows. */
	for (i = 0; i < M; i++)
		u[i] = (double)i / 101;
	ck_assert_int_eq(bp_table_check_time(u, M, 1, 100, &row, &err),
	                 BP_EDEGEN);
	ck_assert_uint_eq(row, 26);
	ck_assert_str_eq(err.msg, "time 0.257425743 s is 25.7426 samples (at "
	                 "100 Hz) after the first row's, not 26: the time "
	                 "column's rate is 101 Hz");
	/* A strided column, NaN before the first time; no time at all. */
	for (i = 0; i < M / 2; i++) {
		u[2 * i] = i < 3 ? NAN : (double)i / 100;
		u[2 * i + 1] = -1;
	}
	ck_assert_int_eq(bp_table_check_time(u, M / 2, 2, 100, &row, &err),
	                 BP_OK);
	for (i = 0; i < M; i++)
		u[i] = NAN;
	ck_assert_int_eq(bp_table_check_time(u, M, 1, 100, &row, &err), BP_OK);
	ck_assert_int_eq(bp_table_check_time(t, M, 1, 0, &row, &err),
	                 BP_EINVAL);
	ck_assert_int_eq(bp_table_check_time(t, M, 1, NAN, &row, &err),
	                 BP_EINVAL);
}
END_TEST

/* bp_time_check_row() on the rows of u, one after another: the status,
 * and the row and message of its first failure, as bp_table_check_time()
 * on the whole column (whose median test passes here). */
static void stream_as_table(const double *u, size_t n, double rate)
{
	struct bp_time_check c;
	struct bp_error e1, e2;
	size_t i, row;
	int st1 = bp_table_check_time(u, n, 1, rate, &row, &e1), st2 = BP_OK;
	bp_time_check_init(&c, rate);
	for (i = 0; i < n && st2 == BP_OK; i++)
		st2 = bp_time_check_row(&c, u[i], &e2);
	ck_assert_int_eq(st2, st1);
	if (st1 == BP_OK)
		return;
	ck_assert_uint_eq(i - 1, row);
	ck_assert_str_eq(e2.msg, e1.msg);
}

START_TEST(test_time_check_stream)
{
	enum { M = 400 };
	double u[M];
	struct bp_time_check c;
	struct bp_error err;
	size_t i;
	for (i = 0; i < M; i++)
		u[i] = 2.5 + (double)i / 100;
	stream_as_table(u, M, 100);
	for (i = 0; i < M; i++)
		u[i] = round((double)i / 120 * 1000) / 1000;
	u[7] = u[8] = NAN;
	stream_as_table(u, M, 120);
	/* Rows dropped, a row repeated, a rate 1 % off, NaN first. */
	for (i = 0; i < M; i++)
		u[i] = (double)(i < 100 ? i : i + 10) / 100;
	stream_as_table(u, M, 100);
	for (i = 0; i < M; i++)
		u[i] = 2.5 + (double)i / 100;
	u[50] = u[49];
	stream_as_table(u, M, 100);
	for (i = 0; i < M; i++)
		u[i] = (double)i / 101;
	stream_as_table(u, M, 100);
	for (i = 0; i < M; i++)
		u[i] = i < 3 ? NAN : (double)(i + 10) / 100;
	u[200] = 2.5;
	stream_as_table(u, M, 100);
	/* No rate. */
	bp_time_check_init(&c, 0);
	ck_assert_int_eq(bp_time_check_row(&c, 1, &err), BP_EINVAL);
}
END_TEST

/* The grid of a table with rows missing (gaitevents): each row's sample,
 * gaps of whole samples allowed, the rest refused as the uniform check
 * refuses it; and the median step, blind to a dropped stretch. */
START_TEST(test_time_grid)
{
	enum { M = 400 };
	double u[M], k[M], step;
	struct bp_error err;
	size_t i, row;
	/* Rows 100 to 109 dropped, times to 3 decimals, a NaN time. */
	for (i = 0; i < M; i++)
		u[i] = round((double)(i < 100 ? i : i + 10) / 120 * 1000) / 1000 + 7;
	u[3] = NAN;
	ck_assert_int_eq(bp_table_time_grid(u, M, 1, 120, k, &row, &err), BP_OK);
	ck_assert_uint_eq(row, M);
	ck_assert(isnan(k[3]));
	for (i = 0; i < M; i++)
		if (i != 3)
			ck_assert_double_eq(k[i], (double)(i < 100 ? i : i + 10));
	ck_assert_int_eq(bp_table_time_step(u, M, 1, &step), BP_OK);
	ck_assert_double_eq_tol(step, 1.0 / 120, 1e-3 / 2);
	/* The uniform check refuses the gap the grid takes. */
	ck_assert_int_eq(bp_table_check_time(u, M, 1, 120, &row, &err),
	                 BP_EDEGEN);
	ck_assert_uint_eq(row, 100);
	/* A step of a sample and a half. */
	for (i = 0; i < M; i++)
		u[i] = (double)i / 100;
	u[50] = 0.505;
	ck_assert_int_eq(bp_table_time_grid(u, M, 1, 100, k, &row, &err),
	                 BP_EDEGEN);
	ck_assert_uint_eq(row, 50);
	ck_assert_str_eq(err.msg, "time 0.505 s is 1.5 samples (at 100 Hz) after "
	                 "the previous row's, not a whole number: not sampled "
	                 "at a constant rate");
	/* A row repeated; a rate that the median belies; a drift. */
	u[50] = u[49];
	ck_assert_int_eq(bp_table_time_grid(u, M, 1, 100, NULL, &row, &err),
	                 BP_EDEGEN);
	ck_assert_uint_eq(row, 50);
	ck_assert_str_eq(err.msg, "time 0.49 s is 0 samples (at 100 Hz) after the "
	                 "previous row's: rows repeated or out of order");
	u[50] = 0.5;
	ck_assert_int_eq(bp_table_time_grid(u, M, 1, 50, k, &row, &err),
	                 BP_EDEGEN);
	ck_assert_uint_eq(row, M);
	ck_assert_str_eq(err.msg, "disagrees with the time column, whose "
	                 "median step is 0.01 s (100 Hz)");
	for (i = 0; i < M; i++)
		u[i] = (double)i / 101;
	ck_assert_int_eq(bp_table_time_grid(u, M, 1, 100, k, &row, &err),
	                 BP_EDEGEN);
	ck_assert_uint_eq(row, 26);
	ck_assert_str_eq(err.msg, "time 0.257425743 s is 25.7426 samples (at "
	                 "100 Hz) after the first row's, not 26: the time "
	                 "column's rate is 101 Hz");
	/* One finite time: its sample is 0, there is no step. */
	for (i = 0; i < M; i++)
		u[i] = i == 9 ? 1 : NAN;
	ck_assert_int_eq(bp_table_time_grid(u, M, 1, 100, k, &row, &err), BP_OK);
	ck_assert_double_eq(k[9], 0);
	ck_assert_int_eq(bp_table_time_step(u, M, 1, &step), BP_OK);
	ck_assert(isnan(step));
}
END_TEST

/* Measured on long sines: amplitude ratio as designed at fc, 2 fc and
 * 5 fc, zero phase, and both ends right for a slow sine. */
START_TEST(test_sines)
{
	const double fs = 100, fc = 6;
	const size_t m = 4000;
	static const double mult[] = {0.05, 0.5, 1, 2, 5};
	double *x = malloc(m * sizeof *x), *y = malloc(m * sizeof *y);
	struct bp_butter f;
	struct bp_filter_diag d;
	int N;
	size_t k, i;
	ck_assert_ptr_nonnull(x);
	ck_assert_ptr_nonnull(y);
	for (N = 2; N <= 8; N += 2) {
		ck_assert_int_eq(bp_filter_design(&f, N, fc, fs, 0), BP_OK);
		for (k = 0; k < sizeof mult / sizeof *mult; k++) {
			double fr = mult[k] * fc, w = 2 * PI * fr / fs, amp, phi;
			double want = bp_filter_response(&f, fr), phase = 0.3;
			for (i = 0; i < m; i++) {
				x[i] = 100 * cos(w * (double)i - phase);
				y[i] = x[i];
			}
			ck_assert_int_eq(bp_filter_zerolag(&f, y, m, 1, NULL, &d),
			                 BP_OK);
			ck_assert_uint_eq(d.runs, 1);
			ck_assert_uint_eq(d.runs_filtered, 1);
			ck_assert_uint_eq(d.samples_filtered, m);
			/* Away from the ends (500 samples, longer than the
			 * padding). */
			fit_sine(y, 500, m - 500, w, &amp, &phi);
			ck_assert_double_eq_tol(amp / 100, want,
			                        1e-6 + 1e-4 * want);
			if (mult[k] == 1)
				ck_assert_double_eq_tol(amp / 100,
				                        BP_FILTER_GAIN_AT_FC, 1e-3);
			/* Zero phase: the phase is the input's. */
			if (want > 1e-3)
				ck_assert_double_eq_tol(phi, phase, 1e-6);
			if (mult[k] <= 0.05)
				/* Far below the cutoff: unchanged everywhere,
				 * ends included (the padding). */
				for (i = 0; i < m; i++)
					ck_assert_double_eq_tol(y[i], x[i], 0.1);
		}
	}
	free(x);
	free(y);
}
END_TEST

/* Slow sines, a constant and a line up to the ends.  The odd reflection
 * reverses the curvature, so near the ends a sine of frequency f is off
 * by about 0.21 (f / fc)^2 of its amplitude (filter.h): 6.25e-4 at
 * f = fc / 20, below the 1e-3 asked, and between 0.15 and 0.25 times
 * (f / fc)^2 at fc / 12 (the documented figure).  Order 1 is not flat
 * enough for this: it attenuates 0.5 Hz by 0.3 % already in the middle. */
START_TEST(test_ends)
{
	const size_t m = 600;
	static const double ratio[] = {1.0 / 20, 1.0 / 12};
	double x[600], y[600];
	struct bp_butter f;
	int N;
	size_t i, r;
	for (N = 2; N <= 8; N++) {
		ck_assert_int_eq(bp_filter_design(&f, N, 6, 100, 0), BP_OK);
		for (r = 0; r < 2; r++) {
			double maxe = 0, maxm = 0, phase, q = ratio[r];
			for (phase = 0; phase < 6.3; phase += 0.35) {
				for (i = 0; i < m; i++)
					y[i] = x[i] = 50 * sin(2 * PI * 6 * q *
					                       (double)i / 100 + phase);
				ck_assert_int_eq(bp_filter_zerolag(&f, y, m, 1, NULL,
				                                   NULL), BP_OK);
				/* The end samples themselves are kept (to the
				 * start-up transient's remainder). */
				ck_assert_double_eq_tol(y[0], x[0], 1e-5);
				ck_assert_double_eq_tol(y[m - 1], x[m - 1], 1e-5);
				for (i = 0; i < m; i++) {
					double e = fabs(y[i] - x[i]) / 50;
					if (i < 100 || i + 100 >= m)
						maxe = fmax(maxe, e);
					else
						maxm = fmax(maxm, e);
				}
			}
			if (r == 0)
				ck_assert_double_le(maxe, 1e-3);
			ck_assert_double_le(maxe, 0.25 * q * q);
			ck_assert_double_ge(maxe, 0.15 * q * q);
			ck_assert_double_le(maxm, 1e-4);
		}
		for (i = 0; i < m; i++)
			y[i] = 123.25;
		ck_assert_int_eq(bp_filter_zerolag(&f, y, m, 1, NULL, NULL), BP_OK);
		for (i = 0; i < m; i++)
			ck_assert_double_eq_tol(y[i], 123.25, 1e-10);
		/* A line (350 mm/s at 100 Hz): odd reflection continues it, so
		 * only the start-up transient's remainder (BP_FILTER_PAD_DECAY)
		 * is left. */
		for (i = 0; i < m; i++)
			y[i] = x[i] = -400 + 3.5 * (double)i;
		ck_assert_int_eq(bp_filter_zerolag(&f, y, m, 1, NULL, NULL), BP_OK);
		for (i = 0; i < m; i++)
			ck_assert_double_eq_tol(y[i], x[i], 1e-4);
	}
}
END_TEST

/* A symmetric pulse keeps its centre (no lag), and the output is
 * symmetric about it; a single forward pass would delay it by several
 * samples. */
START_TEST(test_zero_lag_pulse)
{
	double y[401], c = 200.3, best = -1, num = 0, den = 0;
	struct bp_butter f;
	size_t i, ib = 0;
	ck_assert_int_eq(bp_filter_design(&f, 4, 5, 100, 0), BP_OK);
	for (i = 0; i < 401; i++) {
		double t = ((double)i - c) / 6;
		y[i] = 80 * exp(-0.5 * t * t);
	}
	ck_assert_int_eq(bp_filter_zerolag(&f, y, 401, 1, NULL, NULL), BP_OK);
	for (i = 0; i < 401; i++) {
		if (y[i] > best) {
			best = y[i];
			ib = i;
		}
		num += (double)i * y[i];
		den += y[i];
	}
	ck_assert_uint_eq(ib, 200);
	/* The centroid of the filtered pulse is the pulse's centre. */
	ck_assert_double_eq_tol(num / den, c, 1e-6);
	{
		/* Parabola through the peak: within 0.01 sample of c. */
		double a = y[ib - 1], b = y[ib], d = y[ib + 1];
		double off = 0.5 * (a - d) / (a - 2 * b + d);
		ck_assert_double_eq_tol((double)ib + off, c, 0.01);
	}
}
END_TEST

/* Gaps: NaN stays NaN, each run is filtered as if alone, runs shorter
 * than minrun are left alone, short runs get shortened padding, and a
 * strided column leaves its neighbours untouched. */
START_TEST(test_gaps)
{
	enum { M = 400 };
	double x[M], y[M], t[3 * M];
	struct bp_butter f;
	struct bp_filter_diag d;
	struct bp_filter_opts o;
	size_t i, pad;
	ck_assert_int_eq(bp_filter_design(&f, 2, 6, 100, 0), BP_OK);
	pad = bp_filter_padlen(&f);
	ck_assert_uint_eq(pad, 42);
	for (i = 0; i < M; i++)
		x[i] = 30 * sin(0.05 * (double)i) + 10 * cos(0.31 * (double)i);
	/* Runs: [0,100) gap [100,110) [110,112) (2 samples) gap [112,120)
	 * [120,140) (20 < pad + 1) gap [140,141) [141,400). */
	for (i = 100; i < 110; i++)
		x[i] = NAN;
	for (i = 112; i < 120; i++)
		x[i] = NAN;
	x[140] = NAN;
	memcpy(y, x, sizeof y);
	ck_assert_int_eq(bp_filter_zerolag(&f, y, M, 1, NULL, &d), BP_OK);
	ck_assert_uint_eq(d.runs, 4);
	ck_assert_uint_eq(d.runs_filtered, 3);
	ck_assert_uint_eq(d.runs_shortpad, 1);
	ck_assert_uint_eq(d.samples_unfiltered, 2);
	ck_assert_uint_eq(d.samples_gap, 19);
	ck_assert_uint_eq(d.samples_filtered, 100 + 20 + 259);
	ck_assert_uint_eq(d.pad, pad);
	for (i = 0; i < M; i++)
		ck_assert(isnan(y[i]) == isnan(x[i]));
	ck_assert(y[110] == x[110] && y[111] == x[111]);
	/* Each run as if filtered alone. */
	{
		double r[259];
		memcpy(r, x + 141, sizeof r);
		ck_assert_int_eq(bp_filter_zerolag(&f, r, 259, 1, NULL, NULL),
		                 BP_OK);
		for (i = 0; i < 259; i++)
			ck_assert(r[i] == y[141 + i]);
		memcpy(r, x, 100 * sizeof *r);
		ck_assert_int_eq(bp_filter_zerolag(&f, r, 100, 1, NULL, NULL),
		                 BP_OK);
		for (i = 0; i < 100; i++)
			ck_assert(r[i] == y[i]);
	}
	/* The filter did something: the 0.31 rad/sample (4.9 Hz) component
	 * is attenuated to about 0.94 in the middle of a run. */
	ck_assert_double_gt(fabs(y[50] - x[50]), 0.01);
	/* minrun 1: the 2-sample run is filtered too (shortened padding). */
	bp_filter_opts_default(&o);
	o.minrun = 1;
	memcpy(y, x, sizeof y);
	ck_assert_int_eq(bp_filter_zerolag(&f, y, M, 1, &o, &d), BP_OK);
	ck_assert_uint_eq(d.runs_filtered, 4);
	ck_assert_uint_eq(d.runs_shortpad, 2);
	ck_assert_uint_eq(d.samples_unfiltered, 0);
	/* pad 0: no padding at all (then a start-up transient shows). */
	o.pad = 0;
	o.minrun = 3;
	memcpy(y, x, sizeof y);
	ck_assert_int_eq(bp_filter_zerolag(&f, y, M, 1, &o, &d), BP_OK);
	ck_assert_uint_eq(d.runs_shortpad, 0);
	ck_assert_uint_eq(d.pad, 0);
	/* A strided column: its neighbours keep every bit. */
	for (i = 0; i < 3 * M; i++)
		t[i] = (double)i * 0.5;
	for (i = 0; i < M; i++)
		t[3 * i + 1] = x[i];
	ck_assert_int_eq(bp_filter_zerolag(&f, t + 1, M, 3, NULL, &d), BP_OK);
	memcpy(y, x, sizeof y);
	ck_assert_int_eq(bp_filter_zerolag(&f, y, M, 1, NULL, NULL), BP_OK);
	for (i = 0; i < M; i++) {
		ck_assert(t[3 * i] == (double)(3 * i) * 0.5);
		ck_assert(t[3 * i + 2] == (double)(3 * i + 2) * 0.5);
		ck_assert(isnan(y[i]) ? isnan(t[3 * i + 1]) : t[3 * i + 1] == y[i]);
	}
	/* Infinities are gaps too (never read, never written). */
	y[0] = 1;
	y[1] = INFINITY;
	y[2] = 2;
	ck_assert_int_eq(bp_filter_zerolag(&f, y, 3, 1, NULL, &d), BP_OK);
	ck_assert(y[0] == 1 && isinf(y[1]) && y[2] == 2);
	ck_assert_uint_eq(d.samples_gap, 1);
	ck_assert_uint_eq(d.samples_unfiltered, 2);
}
END_TEST

/*
 * Residual analysis on a gait-like signal (harmonics of 1 Hz up to
 * 5 Hz, 100 Hz sampling) plus white noise of SD sd: the intercept
 * estimates sd, and the suggested cutoff lies between 4 and 10 Hz, the
 * range Winter's method gives for this band and noise from 0.1 to 1 mm
 * (measured: 9.9, 7.3 and 5.4 Hz).
 */
START_TEST(test_residual)
{
	enum { M = 2000 };
	static double x[M];
	double gf[100], gr[100];
	struct bp_rng *rng = bp_rng_new(2008);
	struct bp_residual_result res;
	struct bp_residual_opts o;
	double sd;
	size_t i;
	for (sd = 0.1; sd <= 1.01; sd *= sqrt(10.0)) {
		for (i = 0; i < M; i++) {
			double t = (double)i / 100;
			x[i] = 100 * sin(2 * PI * t) + 30 * sin(4 * PI * t + 1) +
			       10 * sin(6 * PI * t + 2) + 3 * sin(10 * PI * t) +
			       bp_rng_gauss(rng, sd);
		}
		ck_assert_int_eq(bp_filter_residual(x, M, 1, 100, NULL, &res, gf,
		                                    gr), BP_OK);
		ck_assert_double_ge(res.fc, 4);
		ck_assert_double_le(res.fc, 10.5);
		ck_assert_double_eq_tol(res.intercept, sd, 0.15 * sd);
		ck_assert_double_lt(res.slope, 0);
		ck_assert_uint_eq(res.nfit, 45);
		ck_assert_uint_eq(res.nsamples, M);
		ck_assert_double_eq_tol(gf[0], 0.5, 1e-12);
		ck_assert_double_eq_tol(gf[99], 45, 1e-12);
		/* R falls from the signal's size to below the noise. */
		ck_assert_double_gt(gr[0], 10);
		ck_assert_double_lt(gr[99], sd);
	}
	/* More noise, lower cutoff: the same signal at sd 3 and 10. */
	{
		double prev = 1e9;
		for (sd = 1; sd <= 10.01; sd *= sqrt(10.0)) {
			for (i = 0; i < M; i++) {
				double t = (double)i / 100;
				x[i] = 100 * sin(2 * PI * t) + 30 * sin(4 * PI * t + 1) +
				       bp_rng_gauss(rng, sd);
			}
			ck_assert_int_eq(bp_filter_residual(x, M, 1, 100, NULL, &res,
			                                    NULL, NULL), BP_OK);
			ck_assert_double_lt(res.fc, prev);
			prev = res.fc;
		}
	}
	/* Strided with gaps: the same answer as the contiguous copy without
	 * the gap samples' residuals. */
	{
		static double t2[2 * M];
		struct bp_residual_result r2;
		for (i = 0; i < M; i++) {
			t2[2 * i] = x[i];
			t2[2 * i + 1] = -1;
		}
		for (i = 700; i < 720; i++)
			x[i] = t2[2 * i] = NAN;
		ck_assert_int_eq(bp_filter_residual(x, M, 1, 100, NULL, &res, NULL,
		                                    NULL), BP_OK);
		ck_assert_int_eq(bp_filter_residual(t2, M, 2, 100, NULL, &r2, NULL,
		                                    NULL), BP_OK);
		ck_assert(res.fc == r2.fc);
		ck_assert_uint_eq(res.nsamples, M - 20);
	}
	/* Pure noise: no signal to keep, the curve starts below the line's
	 * intercept (BP_EDEGEN; measured on 200 seeds of 8000 samples: the
	 * intercept is 2 to 5 % above R(fmin)); a constant has no noise
	 * (slope 0). */
	{
		static double z[8000];
		bp_rng_reseed(rng, 3);
		for (i = 0; i < 8000; i++)
			z[i] = bp_rng_gauss(rng, 1);
		ck_assert_int_eq(bp_filter_residual(z, 8000, 1, 100, NULL, &res,
		                                    gf, gr), BP_EDEGEN);
		ck_assert(isnan(res.fc));
		ck_assert_double_lt(gr[0], res.intercept);
		ck_assert_double_eq_tol(res.intercept, 1, 0.06);
	}
	for (i = 0; i < M; i++)
		x[i] = 5;
	ck_assert_int_eq(bp_filter_residual(x, M, 1, 100, NULL, &res, NULL,
	                                    NULL), BP_EDEGEN);
	ck_assert(isnan(res.fc));
	/* Bad arguments. */
	ck_assert_int_eq(bp_filter_residual(x, 150, 1, 100, NULL, &res, NULL,
	                                    NULL), BP_EINVAL);
	ck_assert_int_eq(bp_filter_residual(x, M, 1, 0, NULL, &res, NULL,
	                                    NULL), BP_EINVAL);
	ck_assert_int_eq(bp_filter_residual(x, M, 0, 100, NULL, &res, NULL,
	                                    NULL), BP_EINVAL);
	ck_assert_int_eq(bp_filter_residual(x, M, 1, 100, NULL, NULL, NULL,
	                                    NULL), BP_EINVAL);
	bp_residual_opts_default(&o);
	o.fmax = 50;
	ck_assert_int_eq(bp_filter_residual(x, M, 1, 100, &o, &res, NULL,
	                                    NULL), BP_EINVAL);
	bp_residual_opts_default(&o);
	o.fitlo = 44.9;
	ck_assert_int_eq(bp_filter_residual(x, M, 1, 100, &o, &res, NULL,
	                                    NULL), BP_EINVAL);
	ck_assert(isnan(res.fc));
	bp_residual_opts_default(&o);
	o.order = BP_FILTER_MAXORDER + 1;
	ck_assert_int_eq(bp_filter_residual(x, M, 1, 100, &o, &res, NULL,
	                                    NULL), BP_EINVAL);
	bp_rng_free(rng);
}
END_TEST

static Suite *filter_suite(void)
{
	Suite *s = suite_create("filter");
	TCase *tc = tcase_create("core");
	tcase_set_timeout(tc, 60);
	tcase_add_test(tc, test_design_errors);
	tcase_add_test(tc, test_response);
	tcase_add_test(tc, test_scipy);
	tcase_add_test(tc, test_cutoff_range);
	tcase_add_test(tc, test_time_check);
	tcase_add_test(tc, test_time_check_stream);
	tcase_add_test(tc, test_time_grid);
	tcase_add_test(tc, test_huge_samples);
	tcase_add_test(tc, test_sines);
	tcase_add_test(tc, test_ends);
	tcase_add_test(tc, test_zero_lag_pulse);
	tcase_add_test(tc, test_gaps);
	tcase_add_test(tc, test_residual);
	suite_add_tcase(s, tc);
	return s;
}

int main(void)
{
	return tu_run(filter_suite());
}
