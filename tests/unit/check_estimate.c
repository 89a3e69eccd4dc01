/*
 * check_estimate.c - unit tests of the estimator object (estimate.h): each
 * method recovers a rigid motion exactly through the object and gives the
 * same bits as the bare estimators of pose.h; PCT's first-frame
 * relabelling chooses the right axes where the body-fixed rule cannot;
 * each failure has its status and diagnostics, and leaves the next frame
 * unharmed; bad static clusters are refused.
 */
#include "bonepose/bonepose.h"
#include "bonepose/estimate.h"
#include "pose.h"
#include "testutil.h"

#include <check.h>
#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846

static struct bp_rng *rng;

static void setup(void) { rng = bp_rng_new(20261217); }
static void teardown(void) { bp_rng_free(rng); }

/* n markers of an irregular thigh-like cluster (no symmetry). */
static void thigh(double *x, size_t n)
{
	size_t i;
	for (i = 0; i < n; i++) {
		double a = 2 * PI * (double)i / (double)n * 0.8 - 0.9 +
		           0.3 * bp_rng_uniform(rng);
		double rad = 50 + 20 * bp_rng_uniform(rng);
		x[3 * i + 0] = 40 + rad * cos(a);
		x[3 * i + 1] = 500 + 250 * bp_rng_uniform(rng);
		x[3 * i + 2] = 90 + rad * sin(a);
	}
}

static void random_motion(struct bp_pose *T)
{
	tu_random_rotation(rng, T->R, PI);
	bp_vec_set(T->o, 1500 * bp_rng_uniform(rng) - 500,
	           300 * bp_rng_uniform(rng) - 150,
	           400 * bp_rng_uniform(rng) - 200);
}

static struct bp_est *make(enum bp_est_method m, const double *x, size_t n)
{
	struct bp_est_opts o;
	struct bp_est *e;
	struct bp_error err;
	bp_est_opts_default(&o);
	o.method = m;
	ck_assert_msg(bp_est_create(&e, &o, x, n, &err) == BP_OK, "%s",
	              err.msg);
	return e;
}

/* Every method: a rigid motion of the static is recovered exactly, and a
 * landmark of the static follows it (bp_est_local, bp_est_motion). */
START_TEST(test_rigid_each_method)
{
	static const enum bp_est_method ms[4] = {
		BP_EST_GEOMETRIC, BP_EST_SVD, BP_EST_PCTU, BP_EST_PCTA};
	double x[3 * 8], y[3 * 8], lm[3] = {10, 450, 60}, loc[3], got[3],
	       want[3];
	int k, trial;
	for (k = 0; k < 4; k++) {
		size_t n = ms[k] == BP_EST_GEOMETRIC ? 4 : 8;
		struct bp_est *e;
		thigh(x, n);
		e = make(ms[k], x, n);
		ck_assert_int_eq(bp_est_method(e), ms[k]);
		ck_assert_uint_eq(bp_est_nmarkers(e), n);
		bp_est_local(e, lm, loc);
		for (trial = 0; trial < 50; trial++) {
			struct bp_pose T, P, D;
			struct bp_est_diag d;
			/* Each motion a trial of its own: PCT follows the
			 * previous frame, and these are far apart. */
			bp_est_reset(e);
			random_motion(&T);
			tu_move(rng, y, &T, x, n, 0);
			ck_assert_int_eq(bp_est_frame(e, y, &P, &d), BP_EST_OK);
			bp_est_motion(e, &P, &D);
			ck_assert_msg(tu_pose_diff(&D, &T) < 1e-9,
			              "%s trial %d: motion off by %g",
			              bp_est_method_name(ms[k]), trial,
			              tu_pose_diff(&D, &T));
			bp_pose_apply(got, &P, loc);
			bp_pose_apply(want, &T, lm);
			ck_assert_double_le(bp_vec_dist(got, want), 1e-9);
			ck_assert_double_le(d.rms, 1e-9);
			ck_assert_uint_eq(d.nfinite, n);
			ck_assert_uint_eq(d.nused, n);
		}
		bp_est_free(e);
	}
}
END_TEST

/* The object's SVD is bp_pose_svd() to the bit, weights included. */
START_TEST(test_svd_same_bits)
{
	double x[3 * 12], y[3 * 12], w[12], w0;
	struct bp_est_opts o;
	struct bp_est *e;
	struct bp_error err;
	size_t i;
	int trial;
	thigh(x, 12);
	for (i = 0; i < 12; i++)
		w[i] = 0.5 + bp_rng_uniform(rng);
	bp_est_opts_default(&o);
	o.weights = w;
	ck_assert_int_eq(bp_est_create(&e, &o, x, 12, &err), BP_OK);
	w0 = w[0];
	w[0] = 1e6;   /* the weights were copied: this changes nothing */
	for (trial = 0; trial < 20; trial++) {
		struct bp_pose T, P, Q;
		struct bp_svd_info info;
		random_motion(&T);
		tu_move(rng, y, &T, x, 12, 1.0);
		ck_assert_int_eq(bp_est_frame(e, y, &P, NULL), BP_EST_OK);
		w[0] = w0;
		ck_assert_int_eq(bp_pose_svd(&Q, x, y, w, 12, &info), BP_OK);
		w[0] = 1e6;
		ck_assert(memcmp(&P, &Q, sizeof P) == 0);
	}
	bp_est_free(e);
}
END_TEST

/*
 * A cluster mirror-symmetric about its own x = 0 plane has a zero third
 * moment along that principal axis, so the body-fixed sign rule of
 * bp_pct_frame() cannot tell the axis from its opposite: taken as it is,
 * the first frame is turned by 180 deg about another axis in about half
 * of the motions.  The object's first-frame relabelling (the labelling
 * that carries the static cluster closest to the markers) finds the
 * motion every time, and later frames follow by continuity.
 */
START_TEST(test_pct_first_frame_relabelling)
{
	static const double half[4][3] = {
		{30, 0, 5}, {22, 120, -14}, {9, -90, 31}, {40, 60, 18}};
	double x[3 * 8], y[3 * 8];
	int trial, raw_wrong = 0, i, j;
	struct bp_pose T0;
	for (i = 0; i < 4; i++)
		for (j = 0; j < 2; j++) {
			double *p = x + 3 * (2 * i + j);
			p[0] = j ? -half[i][0] : half[i][0];
			p[1] = 600 + half[i][1];
			p[2] = 100 + half[i][2];
		}
	ck_assert_int_eq(bp_pct_frame(&T0, x, NULL, 8, NULL, NULL), BP_OK);
	for (trial = 0; trial < 40; trial++) {
		struct bp_est *e = make(BP_EST_PCTU, x, 8);
		struct bp_pose T, P, D, Q, inv, DQ;
		random_motion(&T);
		tu_move(rng, y, &T, x, 8, 0);
		/* The bare frame, as the static's frame would map it. */
		ck_assert_int_eq(bp_pct_frame(&Q, y, NULL, 8, NULL, NULL), BP_OK);
		bp_pose_invert(&inv, &T0);
		bp_pose_compose(&DQ, &Q, &inv);
		raw_wrong += tu_pose_diff(&DQ, &T) > 1e-6;
		/* The object's first frame, and a second frame near it. */
		ck_assert_int_eq(bp_est_frame(e, y, &P, NULL), BP_EST_OK);
		bp_est_motion(e, &P, &D);
		ck_assert_msg(tu_pose_diff(&D, &T) < 1e-9, "trial %d: %g", trial,
		              tu_pose_diff(&D, &T));
		{
			double R[9], ax[3] = {0.3, 1, 0.2};
			struct bp_pose T2 = T;
			bp_vec_normalize(ax);
			bp_mat_rot_axis(R, ax, 0.02);
			bp_mat_mul(T2.R, R, T.R);
			tu_move(rng, y, &T2, x, 8, 0);
			ck_assert_int_eq(bp_est_frame(e, y, &P, NULL), BP_EST_OK);
			bp_est_motion(e, &P, &D);
			ck_assert_double_lt(tu_pose_diff(&D, &T2), 1e-9);
		}
		bp_est_free(e);
	}
	/* The relabelling was needed: the bare rule got some motions wrong. */
	ck_assert_int_gt(raw_wrong, 4);
}
END_TEST

/* Each way a frame can fail, its status and diagnostics; the frame after
 * it is estimated as if nothing had happened. */
START_TEST(test_statuses)
{
	double x[3 * 8], y[3 * 8];
	struct bp_pose T, P, D;
	struct bp_est_diag d;
	struct bp_est *g, *s, *p;
	size_t i;
	thigh(x, 8);
	g = make(BP_EST_GEOMETRIC, x, 4);
	s = make(BP_EST_SVD, x, 8);
	p = make(BP_EST_PCTU, x, 8);
	random_motion(&T);

	/* A missing marker: geometric and PCT need all of them. */
	tu_move(rng, y, &T, x, 8, 0);
	y[3 * 2 + 1] = NAN;
	ck_assert_int_eq(bp_est_frame(g, y, &P, &d), BP_EST_MISSING);
	ck_assert_uint_eq(d.marker, 2);
	ck_assert_uint_eq(d.nfinite, 3);
	ck_assert(isnan(P.o[0]) && isnan(P.R[4]) && isnan(d.rms));
	ck_assert_int_eq(bp_est_frame(p, y, &P, &d), BP_EST_MISSING);
	ck_assert_uint_eq(d.marker, 2);
	/* ... while SVD leaves it out. */
	ck_assert_int_eq(bp_est_frame(s, y, &P, &d), BP_EST_OK);
	ck_assert_uint_eq(d.nused, 7);
	bp_est_motion(s, &P, &D);
	ck_assert_double_lt(tu_pose_diff(&D, &T), 1e-9);

	/* Too few markers for SVD. */
	for (i = 2; i < 8; i++)
		y[3 * i] = NAN;
	ck_assert_int_eq(bp_est_frame(s, y, &P, &d), BP_EST_TOO_FEW);
	ck_assert_uint_eq(d.nused, 2);
	ck_assert(isnan(P.o[1]));

	/* Collinear markers. */
	for (i = 0; i < 8; i++)
		bp_vec_set(y + 3 * i, 10.0 * (double)i, 2.0 * (double)i, 5);
	ck_assert_int_eq(bp_est_frame(s, y, &P, &d), BP_EST_DEGENERATE);
	ck_assert_int_eq(bp_est_frame(g, y, &P, &d), BP_EST_DEGENERATE);
	ck_assert_int_eq(bp_est_frame(p, y, &P, &d), BP_EST_DEGENERATE);

	/* A coordinate beyond any laboratory. */
	tu_move(rng, y, &T, x, 8, 0);
	y[3 * 5 + 2] = -3e13;
	ck_assert_int_eq(bp_est_frame(s, y, &P, &d), BP_EST_RANGE);
	ck_assert_uint_eq(d.marker, 5);
	ck_assert_double_eq(d.coord, 3e13);

	/* After all that, a good frame is exact again. */
	tu_move(rng, y, &T, x, 8, 0);
	ck_assert_int_eq(bp_est_frame(g, y, &P, &d), BP_EST_OK);
	ck_assert_int_eq(bp_est_frame(p, y, &P, &d), BP_EST_OK);
	bp_est_motion(p, &P, &D);
	ck_assert_double_lt(tu_pose_diff(&D, &T), 1e-9);
	ck_assert_int_eq(bp_est_frame(s, y, &P, &d), BP_EST_OK);
	bp_est_motion(s, &P, &D);
	ck_assert_double_lt(tu_pose_diff(&D, &T), 1e-9);
	bp_est_free(g);
	bp_est_free(s);
	bp_est_free(p);
}
END_TEST

/* The residual limit, and PCTa's non-convergence and warm start. */
START_TEST(test_residual_and_pcta)
{
	double x[3 * 8], y[3 * 8];
	struct bp_est_opts o;
	struct bp_est *e;
	struct bp_error err;
	struct bp_pose T, P;
	struct bp_est_diag d;
	thigh(x, 8);
	random_motion(&T);
	tu_move(rng, y, &T, x, 8, 3.0);

	bp_est_opts_default(&o);
	o.max_rms = 0.5;
	ck_assert_int_eq(bp_est_create(&e, &o, x, 8, &err), BP_OK);
	ck_assert_int_eq(bp_est_frame(e, y, &P, &d), BP_EST_RESIDUAL);
	ck_assert_double_gt(d.rms, 0.5);
	ck_assert(isnan(P.o[2]));
	bp_est_free(e);

	/* One evaluation cannot adjust the masses of a deformed cluster. */
	bp_est_opts_default(&o);
	o.method = BP_EST_PCTA;
	o.pcta.maxeval = 1;
	ck_assert_int_eq(bp_est_create(&e, &o, x, 8, &err), BP_OK);
	ck_assert_int_eq(bp_est_frame(e, y, &P, &d), BP_EST_NOCONV);
	ck_assert_int_ge(d.pcta_evals, 1);
	ck_assert(isfinite(d.pcta_resid) && isnan(P.R[0]));
	bp_est_free(e);

	/* Warm start: the same frame twice needs no evaluation the second
	 * time; after reset it starts from unit masses again. */
	bp_est_opts_default(&o);
	o.method = BP_EST_PCTA;
	o.pcta.warm = 1;
	ck_assert_int_eq(bp_est_create(&e, &o, x, 8, &err), BP_OK);
	ck_assert_int_eq(bp_est_frame(e, y, &P, &d), BP_EST_OK);
	ck_assert_int_gt(d.pcta_evals, 0);
	ck_assert_double_le(fabs(d.pcta_resid), 1e-9);
	ck_assert_int_eq(bp_est_frame(e, y, &P, &d), BP_EST_OK);
	ck_assert_int_eq(d.pcta_evals, 0);
	bp_est_reset(e);
	ck_assert_int_eq(bp_est_frame(e, y, &P, &d), BP_EST_OK);
	ck_assert_int_gt(d.pcta_evals, 0);
	bp_est_free(e);
}
END_TEST

/* Static clusters the methods cannot calibrate on. */
START_TEST(test_create_refusals)
{
	double x[3 * 8], line[3 * 5], w[8] = {1, 1, 1, -1, 1, 1, 1, 1};
	struct bp_est_opts o;
	struct bp_est *e = (struct bp_est *)&o;
	struct bp_error err;
	size_t i;
	thigh(x, 8);
	bp_est_opts_default(&o);
	o.method = BP_EST_GEOMETRIC;
	ck_assert_int_eq(bp_est_create(&e, &o, x, 5, &err), BP_EINVAL);
	ck_assert_ptr_null(e);
	ck_assert_ptr_nonnull(strstr(err.msg, "exactly 4"));
	o.method = BP_EST_PCTA;
	ck_assert_int_eq(bp_est_create(&e, &o, x, 4, &err), BP_EINVAL);
	ck_assert_ptr_nonnull(strstr(err.msg, "at least 5"));
	o.method = BP_EST_SVD;
	ck_assert_int_eq(bp_est_create(&e, &o, x, 2, &err), BP_EINVAL);
	o.weights = w;
	ck_assert_int_eq(bp_est_create(&e, &o, x, 8, &err), BP_EINVAL);
	ck_assert_ptr_nonnull(strstr(err.msg, "weight 4"));
	o.weights = NULL;
	x[3 * 6 + 1] = NAN;
	ck_assert_int_eq(bp_est_create(&e, &o, x, 8, &err), BP_EINVAL);
	ck_assert_ptr_nonnull(strstr(err.msg, "marker 7"));
	for (i = 0; i < 5; i++)
		bp_vec_set(line + 3 * i, 1.0 * (double)i, 3.0 * (double)i, 2);
	ck_assert_int_eq(bp_est_create(&e, &o, line, 5, &err), BP_EDEGEN);
	ck_assert_ptr_nonnull(strstr(err.msg, "defines no svd frame"));
	o.method = BP_EST_PCTU;
	ck_assert_int_eq(bp_est_create(&e, &o, line, 5, &err), BP_EDEGEN);
	ck_assert_ptr_null(e);
}
END_TEST

/* The linear-algebra backend is an option of the object: with
 * BP_LINALG_LAPACK its SVD and PCT frames are the LAPACK decompositions'
 * to the bit, and an estimator of each backend lives beside the other. */
START_TEST(test_linalg_option)
{
	double x[3 * 12], y[3 * 12];
	struct bp_est_opts o;
	struct bp_est *en, *el, *pl;
	struct bp_error err;
	int trial;
	thigh(x, 12);
	bp_est_opts_default(&o);
	ck_assert_int_eq(o.linalg, BP_LINALG_NATIVE);
	ck_assert_int_eq(bp_est_create(&en, &o, x, 12, &err), BP_OK);
	o.linalg = BP_LINALG_LAPACK;
	ck_assert_int_eq(bp_est_create(&el, &o, x, 12, &err), BP_OK);
	o.method = BP_EST_PCTU;
	ck_assert_int_eq(bp_est_create(&pl, &o, x, 12, &err), BP_OK);
	for (trial = 0; trial < 20; trial++) {
		struct bp_pose T, Pn, Pl, Q, R;
		struct bp_pct_info pi;
		random_motion(&T);
		tu_move(rng, y, &T, x, 12, 1.0);
		ck_assert_int_eq(bp_est_frame(en, y, &Pn, NULL), BP_EST_OK);
		ck_assert_int_eq(bp_est_frame(el, y, &Pl, NULL), BP_EST_OK);
		ck_assert_int_eq(bp_pose_svd(&Q, x, y, NULL, 12, NULL), BP_OK);
		ck_assert(memcmp(&Pn, &Q, sizeof Q) == 0);
		ck_assert_int_eq(bpi_pose_svd(&Q, x, y, NULL, 12, BP_LINALG_LAPACK,
		                              NULL), BP_OK);
		ck_assert(memcmp(&Pl, &Q, sizeof Q) == 0);
		/* PCT, after its first frame (no relabelling): the frame
		 * following the previous one. */
		bp_est_reset(pl);
		ck_assert_int_eq(bp_est_frame(pl, y, &R, NULL), BP_EST_OK);
		tu_move(rng, y, &T, x, 12, 1.0);
		ck_assert_int_eq(bpi_pct_frame(&Q, y, NULL, 12, &R,
		                               BP_LINALG_LAPACK, &pi), BP_OK);
		ck_assert_int_eq(bp_est_frame(pl, y, &R, NULL), BP_EST_OK);
		ck_assert(memcmp(&R, &Q, sizeof Q) == 0);
	}
	bp_est_free(en);
	bp_est_free(el);
	bp_est_free(pl);
}
END_TEST

/* The method table: its rows in the order of the enum, what each takes,
 * the fewest markers, the diagnostic values. */
START_TEST(test_method_table)
{
	const char *const *names = bp_est_method_names();
	struct bp_est_opts o;
	size_t k;
	for (k = 0; names[k]; k++) {
		const struct bp_est_method_info *mi =
		        bp_est_method_info((enum bp_est_method)k);
		ck_assert_str_eq(mi->name, names[k]);
		ck_assert_str_eq(bp_est_method_name((enum bp_est_method)k),
		                 names[k]);
		ck_assert(mi->ndiag >= 2 && mi->ndiag <= BP_EST_NDIAG);
		ck_assert(mi->frame && mi->degenerate);
	}
	ck_assert_uint_eq(k, 4);
	ck_assert_ptr_null(bp_est_method_info((enum bp_est_method)4));
	ck_assert_uint_eq(bp_est_method_info(BP_EST_GEOMETRIC)->nmarkers, 4);
	ck_assert_str_eq(bp_est_method_info(BP_EST_GEOMETRIC)->roles,
	                 "ATH1,ATH2,LTH3,PTH1");
	ck_assert(bp_est_method_info(BP_EST_SVD)->flags & BP_EST_WEIGHTED);
	ck_assert(!(bp_est_method_info(BP_EST_PCTU)->flags & BP_EST_WEIGHTED));
	ck_assert(!(bp_est_method_info(BP_EST_GEOMETRIC)->flags & BP_EST_LINALG));
	ck_assert_uint_eq(bp_est_method_info(BP_EST_PCTA)->ndiag, 8);
	ck_assert_str_eq(bp_est_diag_names[6], "pcta_resid");
	bp_est_opts_default(&o);
	ck_assert_uint_eq(bp_est_min_markers(&o), 3);
	o.pcta_min = 7;
	ck_assert_uint_eq(bp_est_min_markers(&o), 3);
	o.method = BP_EST_PCTA;
	ck_assert_uint_eq(bp_est_min_markers(&o), 7);
	o.method = BP_EST_GEOMETRIC;
	ck_assert_uint_eq(bp_est_min_markers(&o), 4);
}
END_TEST

START_TEST(test_names)
{
	enum bp_est_method m;
	ck_assert_str_eq(bp_est_method_name(BP_EST_PCTA), "pcta");
	ck_assert_ptr_null(bp_est_method_name((enum bp_est_method)9));
	ck_assert_int_eq(bp_est_method_parse("geometric", &m), BP_OK);
	ck_assert_int_eq(m, BP_EST_GEOMETRIC);
	ck_assert_int_eq(bp_est_method_parse("SVD", &m), BP_EINVAL);
	ck_assert_str_eq(bp_est_status_str(BP_EST_TOO_FEW), "too few markers");
}
END_TEST

int main(void)
{
	Suite *s = suite_create("estimate");
	TCase *tc = tcase_create("core");
	tcase_add_checked_fixture(tc, setup, teardown);
	tcase_add_test(tc, test_rigid_each_method);
	tcase_add_test(tc, test_svd_same_bits);
	tcase_add_test(tc, test_pct_first_frame_relabelling);
	tcase_add_test(tc, test_statuses);
	tcase_add_test(tc, test_residual_and_pcta);
	tcase_add_test(tc, test_create_refusals);
	tcase_add_test(tc, test_linalg_option);
	tcase_add_test(tc, test_method_table);
	tcase_add_test(tc, test_names);
	suite_add_tcase(s, tc);
	return tu_run(s);
}
