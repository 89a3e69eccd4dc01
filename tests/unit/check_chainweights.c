/*
 * check_chainweights.c - unit tests of a chain's weights object
 * (chainweights.h): its start (copied, defaults 1, no artifact model);
 * the weights it adopts equal those bp_chain_calibrate() returns for the
 * same trial and weights (per-axis weights, moved markers, W_s = 1 /
 * shank_var, the artifact model and its reference for the angles' model,
 * none for the means' or for a trial that does not move the drivers),
 * and a chain built on them fits as the
 * calibration did; a calibration with given weights uses the object's
 * weights and leaves nothing to adopt; a refused calibration, or a
 * second adoption, leaves the weights as they were.
 */
#include "bonepose/chain.h"
#include "bonepose/knee.h"
#include "chaintrial.h"
#include "chainweights.h"
#include "testutil.h"

#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NT CT_NT
#define NS CT_NS
#define NFR 110   /* frames of one gait cycle at 100 Hz */
#define NFRAMES (2 * NFR)

static struct ct_trial tr;
static struct bp_knee truth;
static double *Y, *Z;

/* Two gait cycles of the hinge with 0.5 mm of noise. */
static void setup(void)
{
	struct bp_error err;
	struct bp_rng *r = bp_rng_new(5);
	int f;
	ck_assert_msg(ct_load(&tr, &err) == BP_OK, "%s", err.msg);
	ck_assert_int_eq(ct_knee(&tr, BP_KNEE_HINGE, &truth), BP_OK);
	Y = malloc(sizeof(double) * 3 * NT * NFRAMES);
	Z = malloc(sizeof(double) * 3 * NS * NFRAMES);
	ck_assert(Y && Z && r);
	for (f = 0; f < NFRAMES; f++) {
		struct bp_pose F, T;
		double q[6];
		ck_assert_int_eq(ct_frame(&tr, &truth, f, NFR, r, 0.5, &F, &T, q,
		                          Y + 3 * NT * f, Z + 3 * NS * f),
		                 BP_OK);
	}
	bp_rng_free(r);
}

static void teardown(void)
{
	free(Y);
	free(Z);
	ct_free(&tr);
}

/* Given weights, distinct per marker and axis. */
static void given(double *w, double *wc)
{
	int i;
	for (i = 0; i < NT; i++)
		w[i] = 0.5 + 0.1 * i;
	for (i = 0; i < 3 * NT; i++)
		wc[i] = 1 + 0.05 * i;
}

/* The start: copies, the defaults 1, W_s, no model; nothing to adopt;
 * bp_chain_weights_opts() hands them over. */
START_TEST(test_init)
{
	struct bp_chain_weights cw;
	struct bp_chain_opts o;
	double w[NT], wc[3 * NT], x[3 * NT];
	int i;
	given(w, wc);
	memcpy(x, tr.x[0], sizeof x);
	ck_assert_int_eq(bp_chain_weights_init(&cw, x, NULL, NULL, NT, 2.5),
	                 BP_OK);
	ck_assert_uint_eq(cw.nt, NT);
	ck_assert_ptr_ne(cw.x, x);
	x[0] += 1;  /* a copy */
	ck_assert_double_eq(cw.x[0], tr.x[0][0]);
	ck_assert_mem_eq(cw.x + 1, tr.x[0] + 1, (3 * NT - 1) * sizeof *x);
	for (i = 0; i < NT; i++)
		ck_assert_double_eq(cw.w_thigh[i], 1);
	for (i = 0; i < 3 * NT; i++)
		ck_assert_double_eq(cw.wc_thigh[i], 1);
	ck_assert_double_eq(cw.w_shank_cluster, 2.5);
	ck_assert_ptr_null(cw.sta_coef);
	ck_assert_int_eq(bp_chain_weights_adopt(&cw), BP_EINVAL);
	bp_chain_weights_free(&cw);
	ck_assert_ptr_null(cw.x);
	bp_chain_weights_free(&cw);  /* twice: nothing left */

	ck_assert_int_eq(bp_chain_weights_init(&cw, tr.x[0], w, wc, NT, 1),
	                 BP_OK);
	ck_assert_mem_eq(cw.w_thigh, w, sizeof w);
	ck_assert_mem_eq(cw.wc_thigh, wc, sizeof wc);
	bp_chain_opts_default(&o);
	o.sta_ref[0] = 7;
	bp_chain_weights_opts(&cw, &o);
	ck_assert_ptr_eq(o.w_thigh, cw.w_thigh);
	ck_assert_ptr_eq(o.wc_thigh, cw.wc_thigh);
	ck_assert_ptr_null(o.w_shank);
	ck_assert_ptr_null(o.sta_coef);
	ck_assert_double_eq(o.w_shank_cluster, 1);
	ck_assert_double_eq(o.sta_ref[0], 0);
	bp_chain_weights_free(&cw);
}
END_TEST

/* The trial's weights adopted are bp_chain_calibrate()'s for the same
 * trial from the same weights, for both artifact models and both
 * fit_theta; the current weights do not change before the adoption, and
 * a second adoption is refused. */
START_TEST(test_adopt_equals_calibrate)
{
	static const enum bp_chain_model models[2] = {BP_CHAIN_MODEL_MEAN,
	                                              BP_CHAIN_MODEL_ANGLES};
	double w[NT], wc[3 * NT];
	int mo, fit;
	given(w, wc);
	for (mo = 0; mo < 2; mo++)
		for (fit = 0; fit < 2; fit++) {
			struct bp_chain_weights cw;
			struct bp_chain_opts co;
			struct bp_chain_calib_opts o;
			struct bp_chain_calib_info ia, ib;
			struct bp_knee ka = truth, kb = truth;
			double wo[3 * NT], xo[3 * NT],
			       coef[3 * BP_CHAIN_NDRV * NT];
			int i, sta;
			bp_chain_opts_default(&co);
			co.w_thigh = w;
			co.wc_thigh = wc;
			co.w_shank_cluster = 3;
			bp_chain_calib_opts_default(&o);
			o.weighting = BP_CHAIN_W_TRIAL;
			o.model = models[mo];
			o.fit_theta = fit;
			o.wc_out = wo;
			o.x_out = xo;
			o.coef_out = coef;
			ck_assert_int_eq(bp_chain_calibrate(&ka, tr.x[0], NT, tr.s[0],
			                                    NS, Y, Z, NFRAMES, &co, &o,
			                                    &ia, NULL),
			                 BP_OK);
			ck_assert_int_eq(bp_chain_weights_init(&cw, tr.x[0], w, wc, NT,
			                                       3),
			                 BP_OK);
			o.wc_out = o.x_out = o.coef_out = NULL;  /* cw's */
			bp_chain_opts_default(&co);   /* cw's weights, not these */
			ck_assert_int_eq(bp_chain_weights_calibrate(&cw, &kb, tr.s[0],
			                                            NS, Y, Z, NFRAMES,
			                                            &co, &o, &ib, NULL),
			                 BP_OK);
			ck_assert_mem_eq(&ka.par, &kb.par, sizeof ka.par);
			ck_assert_double_eq(ia.rms, ib.rms);
			ck_assert_int_eq(ia.rounds, ib.rounds);
			/* not adopted yet */
			ck_assert_mem_eq(cw.w_thigh, w, sizeof w);
			ck_assert_mem_eq(cw.wc_thigh, wc, sizeof wc);
			ck_assert_mem_eq(cw.x, tr.x[0], sizeof wc);
			ck_assert_double_eq(cw.w_shank_cluster, 3);

			ck_assert_int_eq(bp_chain_weights_adopt(&cw), BP_OK);
			for (i = 0; i < NT; i++)
				ck_assert_double_eq(cw.w_thigh[i], 1);
			ck_assert_mem_eq(cw.wc_thigh, wo, sizeof wo);
			ck_assert_mem_eq(cw.x, xo, sizeof xo);
			ck_assert_double_eq(cw.w_shank_cluster, 1 / ia.shank_var);
			sta = ia.sta_on[0] || ia.sta_on[1];
			if (models[mo] == BP_CHAIN_MODEL_ANGLES) {
				ck_assert_int_eq(sta, 1);  /* gait moves both */
				ck_assert_ptr_nonnull(cw.sta_coef);
				ck_assert_mem_eq(cw.sta_coef, coef, sizeof coef);
				ck_assert_mem_eq(cw.sta_ref, ia.sta_ref,
				                 sizeof cw.sta_ref);
			} else {
				ck_assert_ptr_null(cw.sta_coef);
				ck_assert_double_eq(cw.sta_ref[0], 0);
			}
			/* once only: a second adoption changes nothing */
			cw.wc_thigh[0] = -1;
			ck_assert_int_eq(bp_chain_weights_adopt(&cw), BP_EINVAL);
			ck_assert_double_eq(cw.wc_thigh[0], -1);
			bp_chain_weights_free(&cw);
		}
}
END_TEST

/* A chain on the adopted weights fits a frame of the trial as one built
 * on what bp_chain_calibrate() returned (chain.h: x_out, wc_out, W_s,
 * sta_coef). */
START_TEST(test_chain_on_adopted)
{
	struct bp_chain_weights cw;
	struct bp_chain_opts co;
	struct bp_chain_calib_opts o;
	struct bp_chain_calib_info ia;
	struct bp_chain *a, *b;
	struct bp_knee k = truth;
	double wo[3 * NT], xo[3 * NT], coef[3 * BP_CHAIN_NDRV * NT];
	int f;
	bp_chain_calib_opts_default(&o);
	o.weighting = BP_CHAIN_W_TRIAL;
	o.model = BP_CHAIN_MODEL_ANGLES;
	o.fit_theta = 0;
	o.wc_out = wo;
	o.x_out = xo;
	o.coef_out = coef;
	ck_assert_int_eq(bp_chain_calibrate(&k, tr.x[0], NT, tr.s[0], NS, Y, Z,
	                                    NFRAMES, NULL, &o, &ia, NULL),
	                 BP_OK);
	bp_chain_opts_default(&co);
	co.wc_thigh = wo;
	co.w_shank_cluster = 1 / ia.shank_var;
	co.sta_coef = coef;
	memcpy(co.sta_ref, ia.sta_ref, sizeof co.sta_ref);
	ck_assert_int_eq(bp_chain_create(&a, &truth, xo, NT, tr.s[0], NS, &co,
	                                 NULL),
	                 BP_OK);
	ck_assert_int_eq(bp_chain_weights_init(&cw, tr.x[0], NULL, NULL, NT, 1),
	                 BP_OK);
	k = truth;
	ck_assert_int_eq(bp_chain_weights_calibrate(&cw, &k, tr.s[0], NS, Y, Z,
	                                            NFRAMES, NULL, &o, NULL,
	                                            NULL),
	                 BP_OK);
	ck_assert_int_eq(bp_chain_weights_adopt(&cw), BP_OK);
	bp_chain_opts_default(&co);
	bp_chain_weights_opts(&cw, &co);
	ck_assert_int_eq(bp_chain_create(&b, &truth, cw.x, NT, tr.s[0], NS, &co,
	                                 NULL),
	                 BP_OK);
	for (f = 0; f < 5; f++) {
		struct bp_chain_result ra, rb;
		const double *y = Y + 3 * NT * 20 * f, *z = Z + 3 * NS * 20 * f;
		ck_assert_int_eq(bp_chain_frame(a, y, z, &ra, NULL, NULL), BP_EST_OK);
		ck_assert_int_eq(bp_chain_frame(b, y, z, &rb, NULL, NULL), BP_EST_OK);
		ck_assert_mem_eq(&ra.femur, &rb.femur, sizeof ra.femur);
		ck_assert_mem_eq(ra.q, rb.q, sizeof ra.q);
	}
	bp_chain_free(a);
	bp_chain_free(b);
	bp_chain_weights_free(&cw);
}
END_TEST

/* The angles' model of a trial that hardly moves (one pose, noise
 * only): no driver in the model, so none is adopted (the means' weights
 * and markers are). */
START_TEST(test_angles_refused)
{
	struct bp_chain_weights cw;
	struct bp_chain_calib_opts o;
	struct bp_chain_calib_info info;
	struct bp_knee k = truth;
	struct bp_rng *r = bp_rng_new(9);
	double *Ys = malloc(sizeof(double) * 3 * NT * 60),
	       *Zs = malloc(sizeof(double) * 3 * NS * 60);
	int f;
	ck_assert(Ys && Zs && r);
	for (f = 0; f < 60; f++) {
		struct bp_pose F, T;
		double q[6];
		ck_assert_int_eq(ct_frame(&tr, &truth, 0, NFR, r, 0.5, &F, &T, q,
		                          Ys + 3 * NT * f, Zs + 3 * NS * f),
		                 BP_OK);
	}
	bp_rng_free(r);
	bp_chain_calib_opts_default(&o);
	o.weighting = BP_CHAIN_W_TRIAL;
	o.model = BP_CHAIN_MODEL_ANGLES;
	o.fit_theta = 0;
	ck_assert_int_eq(bp_chain_weights_init(&cw, tr.x[0], NULL, NULL, NT, 1),
	                 BP_OK);
	ck_assert_int_eq(bp_chain_weights_calibrate(&cw, &k, tr.s[0], NS, Ys, Zs,
	                                            60, NULL, &o, &info, NULL),
	                 BP_OK);
	ck_assert_int_eq(info.sta_on[0] || info.sta_on[1], 0);
	ck_assert_int_eq(bp_chain_weights_adopt(&cw), BP_OK);
	ck_assert_ptr_null(cw.sta_coef);
	ck_assert_double_eq(cw.sta_ref[0], 0);
	ck_assert_double_eq(cw.sta_ref[1], 0);
	ck_assert_double_eq(cw.w_shank_cluster, 1 / info.shank_var);
	bp_chain_weights_free(&cw);
	free(Ys);
	free(Zs);
}
END_TEST

/* With the given weights (BP_CHAIN_W_GIVEN) the calibration is
 * bp_chain_calibrate()'s with the object's weights, and there is nothing
 * to adopt; a refused calibration (no frames) after an adoption leaves
 * the adopted weights. */
START_TEST(test_given_and_refused)
{
	struct bp_chain_weights cw;
	struct bp_chain_opts co;
	struct bp_chain_calib_opts o;
	struct bp_chain_calib_info ib;
	struct bp_knee ka = truth, kb = truth;
	struct bp_error err;
	double w[NT], wc[3 * NT], sw[3 * NT], sx[3 * NT], sws;
	given(w, wc);
	bp_chain_opts_default(&co);
	co.w_thigh = w;
	co.wc_thigh = wc;
	bp_chain_calib_opts_default(&o);
	ck_assert_int_eq(bp_chain_calibrate(&ka, tr.x[0], NT, tr.s[0], NS, Y, Z,
	                                    NFRAMES, &co, &o, NULL, NULL),
	                 BP_OK);
	ck_assert_int_eq(bp_chain_weights_init(&cw, tr.x[0], w, wc, NT, 1),
	                 BP_OK);
	ck_assert_int_eq(bp_chain_weights_calibrate(&cw, &kb, tr.s[0], NS, Y, Z,
	                                            NFRAMES, NULL, &o, &ib, NULL),
	                 BP_OK);
	ck_assert_mem_eq(&ka.par, &kb.par, sizeof ka.par);
	ck_assert_int_eq(bp_chain_weights_adopt(&cw), BP_EINVAL);
	ck_assert_mem_eq(cw.w_thigh, w, sizeof w);
	ck_assert_mem_eq(cw.wc_thigh, wc, sizeof wc);

	/* the trial's, adopted; then a refused one */
	o.weighting = BP_CHAIN_W_TRIAL;
	o.fit_theta = 0;
	kb = truth;
	ck_assert_int_eq(bp_chain_weights_calibrate(&cw, &kb, tr.s[0], NS, Y, Z,
	                                            NFRAMES, NULL, &o, NULL,
	                                            NULL),
	                 BP_OK);
	ck_assert_int_eq(bp_chain_weights_adopt(&cw), BP_OK);
	memcpy(sw, cw.wc_thigh, sizeof sw);
	memcpy(sx, cw.x, sizeof sx);
	sws = cw.w_shank_cluster;
	/* a calibration found, then a refused one: nothing to adopt */
	ck_assert_int_eq(bp_chain_weights_calibrate(&cw, &kb, tr.s[0], NS, Y, Z,
	                                            NFRAMES, NULL, &o, NULL,
	                                            NULL),
	                 BP_OK);
	ck_assert_int_ne(bp_chain_weights_calibrate(&cw, &kb, tr.s[0], NS, Y, Z,
	                                            0, NULL, &o, NULL, &err),
	                 BP_OK);
	ck_assert(err.msg[0] != '\0');
	ck_assert_int_eq(bp_chain_weights_adopt(&cw), BP_EINVAL);
	ck_assert_mem_eq(cw.wc_thigh, sw, sizeof sw);
	ck_assert_mem_eq(cw.x, sx, sizeof sx);
	ck_assert_double_eq(cw.w_shank_cluster, sws);
	bp_chain_weights_free(&cw);
}
END_TEST

static Suite *chainweights_suite(void)
{
	Suite *s = suite_create("chainweights");
	TCase *tc = tcase_create("core");
	tcase_add_checked_fixture(tc, setup, teardown);
	tcase_set_timeout(tc, 60);
	tcase_add_test(tc, test_init);
	tcase_add_test(tc, test_adopt_equals_calibrate);
	tcase_add_test(tc, test_chain_on_adopted);
	tcase_add_test(tc, test_angles_refused);
	tcase_add_test(tc, test_given_and_refused);
	suite_add_tcase(s, tc);
	return s;
}

int main(void)
{
	return tu_run(chainweights_suite());
}
