/*
 * check_chain.c - unit tests of the joint-constrained estimator (chain.h):
 * the free model equals the two single-segment SVD fits; each model
 * recovers exactly, through a gait cycle, a truth it can represent
 * (landmarks and Grood & Suntay angles); the residual Jacobian against
 * central finite differences; invariance to a rigid change of the
 * laboratory frame; a missing marker equals its absence and a zero
 * weight; every status with its NaN outputs; the shank cluster's weight;
 * per-coordinate thigh weights (the exact minimum of their cost, the
 * free model with them, their Jacobian, invalid ones); and the calibration of a hinge axis from a noisy gait trial (both
 * methods) and of a spherical centre, and its failures; the weights from
 * the trial itself on a case of known variances, a table combined with
 * them, the artifact model, and the between-cycle standard errors'
 * coverage and blocks.
 */
#include "bonepose/bonepose.h"
#include "bonepose/chain.h"
#include "bonepose/knee.h"
#include "pose.h"

#include "chaintrial.h"
#include "testutil.h"

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define RAD CT_RAD
#define NT CT_NT
#define NS CT_NS
#define NFR 110   /* frames of one gait cycle at 100 Hz */

static struct ct_trial tr;

static void setup(void)
{
	struct bp_error err;
	ck_assert_msg(ct_load(&tr, &err) == BP_OK, "%s", err.msg);
}

static void teardown(void)
{
	ct_free(&tr);
}

/* The truths (chaintrial.h) and frame k of a cycle of NFR frames. */
static void truth_knee(struct bp_knee *k, enum bp_knee_model m)
{
	ck_assert_int_eq(ct_knee(&tr, m, k), BP_OK);
}

static void frame(struct bp_knee *truth, int k, struct bp_rng *r, double sd,
                  struct bp_pose *F, struct bp_pose *T, double *q, double *y,
                  double *z)
{
	ck_assert_int_eq(ct_frame(&tr, truth, k, NFR, r, sd, F, T, q, y, z),
	                 BP_OK);
}

static struct bp_chain *make_chain(const struct bp_knee *k,
                                   const struct bp_chain_opts *o)
{
	struct bp_chain *c;
	ck_assert_int_eq(bp_chain_create(&c, k, tr.x[0], NT, tr.s[0], NS, o, NULL),
	                 BP_OK);
	return c;
}

/* The largest distance between the landmarks carried by two pairs of
 * poses (mm). */
static double landmark_error(const struct bp_pose *Fa, const struct bp_pose *Ta,
                             const struct bp_pose *Fb, const struct bp_pose *Tb)
{
	double e = 0, a[3], b[3];
	int i;
	for (i = 0; i < 3; i++) {
		bp_pose_apply(a, Fa, tr.lf[i]);
		bp_pose_apply(b, Fb, tr.lf[i]);
		e = fmax(e, bp_vec_dist(a, b));
	}
	for (i = 0; i < 4; i++) {
		bp_pose_apply(a, Ta, tr.lt[i]);
		bp_pose_apply(b, Tb, tr.lt[i]);
		e = fmax(e, bp_vec_dist(a, b));
	}
	return e;
}

/* The largest Grood & Suntay angle difference (deg). */
static double angle_error(const struct bp_pose *Fa, const struct bp_pose *Ta,
                          const struct bp_pose *Fb, const struct bp_pose *Tb)
{
	struct bp_jcs a, b;
	ck_assert_int_eq(bp_grood_suntay(&a, Fa, Ta, BP_RIGHT), BP_OK);
	ck_assert_int_eq(bp_grood_suntay(&b, Fb, Tb, BP_RIGHT), BP_OK);
	return fmax(fabs(a.flexion - b.flexion),
	            fmax(fabs(a.abduction - b.abduction),
	                 fabs(a.internal - b.internal)));
}

static int all_nan(const struct bp_chain_result *res)
{
	int i;
	for (i = 0; i < 3; i++)
		if (!isnan(res->femur.o[i]) || !isnan(res->tibia.o[i]))
			return 0;
	for (i = 0; i < 9; i++)
		if (!isnan(res->femur.R[i]) || !isnan(res->tibia.R[i]))
			return 0;
	for (i = 0; i < BP_KNEE_MAXDOF; i++)
		if (!isnan(res->q[i]))
			return 0;
	return 1;
}

/* The free model is the two SVD fits: to 1e-9 mm at the landmarks, with
 * noisy markers and a missing one. */
START_TEST(test_free_is_svd)
{
	struct bp_knee truth, k;
	struct bp_chain *c;
	struct bp_rng *r = bp_rng_new(1);
	int f;
	truth_knee(&truth, BP_KNEE_SPHERICAL);
	truth_knee(&k, BP_KNEE_FREE);
	c = make_chain(&k, NULL);
	for (f = 0; f < NFR; f += 5) {
		struct bp_pose F, T, Fs, Ts;
		struct bp_chain_result res;
		struct bp_chain_diag dg;
		struct bp_svd_info it, is;
		double q[6], y[NT * 3], z[NS * 3];
		frame(&truth, f, r, 1.0, &F, &T, q, y, z);
		if (f % 10 == 0)
			y[3 * 4 + 1] = NAN;
		ck_assert_int_eq(bp_chain_frame(c, y, z, &res, NULL, &dg),
		                 BP_EST_OK);
		ck_assert_int_eq(bp_pose_svd(&Fs, tr.x[0], y, NULL, NT, &it), BP_OK);
		ck_assert_int_eq(bp_pose_svd(&Ts, tr.s[0], z, NULL, NS, &is), BP_OK);
		ck_assert_double_le(landmark_error(&res.femur, &res.tibia, &Fs, &Ts),
		                    1e-9);
		/* The RMS over both clusters. */
		ck_assert_double_eq_tol(
		    dg.rms * dg.rms * (double)dg.nused,
		    it.rms * it.rms * (double)it.nused +
		        is.rms * is.rms * (double)is.nused,
		    1e-9);
		ck_assert_int_eq(dg.nused_thigh, f % 10 == 0 ? NT - 1 : NT);
		ck_assert_int_eq(dg.iter, 0);
	}
	bp_chain_free(c);
	bp_rng_free(r);
}
END_TEST

/* Each model recovers a noise-free truth of its own kind through a gait
 * cycle, frame after frame: landmarks to 1e-6 mm, Grood & Suntay angles
 * to 1e-6 deg, q to 1e-9. */
START_TEST(test_exact_recovery)
{
	static const enum bp_knee_model models[4] = {
	    BP_KNEE_HINGE, BP_KNEE_SPHERICAL, BP_KNEE_UNIVERSAL, BP_KNEE_LINKAGE};
	int mi;
	for (mi = 0; mi < 4; mi++) {
		struct bp_knee truth;
		struct bp_chain *c;
		double maxl = 0, maxa = 0, maxq = 0, maxrms = 0;
		int f, iters = 0, nq = bp_knee_ndof(models[mi]), i;
		truth_knee(&truth, models[mi]);
		c = make_chain(&truth, NULL);
		for (f = 0; f < NFR; f++) {
			struct bp_pose F, T;
			struct bp_chain_result res;
			struct bp_chain_diag dg;
			double q[6], y[NT * 3], z[NS * 3], dist[NT + NS];
			frame(&truth, f, NULL, 0, &F, &T, q, y, z);
			if (models[mi] == BP_KNEE_LINKAGE) {
				/* The truth is bp_fbl_solve()'s (E = I). */
				struct bp_pose Jf, Tf;
				ck_assert_int_eq(bp_fbl_solve(&tr.fbl, q[0] / RAD, &Jf),
				                 BP_OK);
				bp_pose_compose(&Tf, &F, &Jf);
				ck_assert_double_le(landmark_error(&F, &T, &F, &Tf),
				                    1e-11);
			}
			ck_assert_int_eq(bp_chain_frame(c, y, z, &res, dist, &dg),
			                 BP_EST_OK);
			ck_assert_int_eq(dg.restart, f == 0);
			maxl = fmax(maxl, landmark_error(&res.femur, &res.tibia, &F, &T));
			maxa = fmax(maxa, angle_error(&res.femur, &res.tibia, &F, &T));
			for (i = 0; i < nq; i++)
				maxq = fmax(maxq, fabs(res.q[i] - q[i]));
			for (i = nq; i < BP_KNEE_MAXDOF; i++)
				ck_assert(isnan(res.q[i]));
			for (i = 0; i < NT + NS; i++)
				ck_assert_double_le(dist[i], 1e-6);
			maxrms = fmax(maxrms, dg.rms);
			ck_assert_int_eq(dg.nused, NT + NS);
			iters += dg.iter;
		}
		ck_assert_msg(maxl <= 1e-6, "%s: landmarks %g mm",
		              bp_knee_model_name(models[mi]), maxl);
		ck_assert_msg(maxa <= 1e-6, "%s: angles %g deg",
		              bp_knee_model_name(models[mi]), maxa);
		ck_assert_msg(maxq <= 1e-9, "%s: q %g",
		              bp_knee_model_name(models[mi]), maxq);
		ck_assert_double_le(maxrms, 1e-6);
		/* Warm starts: a few iterations a frame. */
		ck_assert_int_le(iters, 8 * NFR);
		bp_chain_free(c);
	}
}
END_TEST

/* A hinge truth is not a spherical one's and vice versa: the wrong model
 * leaves residuals (the tests above could not pass by fitting anything). */
START_TEST(test_wrong_model)
{
	struct bp_knee truth, k;
	struct bp_chain *c;
	double maxrms = 0;
	int f;
	truth_knee(&truth, BP_KNEE_SPHERICAL);
	truth_knee(&k, BP_KNEE_HINGE);
	c = make_chain(&k, NULL);
	for (f = 0; f < NFR; f += 10) {
		struct bp_pose F, T;
		struct bp_chain_result res;
		struct bp_chain_diag dg;
		double q[6], y[NT * 3], z[NS * 3];
		frame(&truth, f, NULL, 0, &F, &T, q, y, z);
		ck_assert_int_eq(bp_chain_frame(c, y, z, &res, NULL, &dg),
		                 BP_EST_OK);
		maxrms = fmax(maxrms, dg.rms);
	}
	ck_assert_double_gt(maxrms, 1);
	bp_chain_free(c);
}
END_TEST

/* The state perturbed by the local increment of chain.h. */
static void perturb(const struct bp_pose *F, const double *q, int a, double h,
                    struct bp_pose *F2, double *q2, int nq)
{
	double e[3] = {0, 0, 0}, E[9], Re[3];
	*F2 = *F;
	memcpy(q2, q, sizeof(double) * (size_t)nq);
	if (a < 3) {
		e[a] = 1;
		bp_mat_rot_axis(E, e, h);
		bp_mat_mul(F2->R, F->R, E);
	} else if (a < 6) {
		e[a - 3] = h;
		bp_mat_vec(Re, F->R, e);
		bp_vec_add(F2->o, F->o, Re);
	} else {
		q2[a - 6] += h;
	}
}

/* The residual vector's Jacobian against central differences, at a state
 * off the solution, every model, a marker missing, shank weighted.  The
 * difference's error is h^2/6 |r'''| (r''' up to |p| ~ 500 mm per rad^3)
 * plus rounding 1e-16 |r| / h: with h = 1e-5 both are below 1e-7, and the
 * tolerance is 1e-6 (mm per rad or per mm), far below the columns' sizes
 * (1 to 500). */
START_TEST(test_residual_jacobian)
{
	struct bp_rng *r = bp_rng_new(3);
	int m;
	for (m = BP_KNEE_FREE; m <= 2 * BP_KNEE_LINKAGE + 1; m++) {
		struct bp_knee k;
		struct bp_chain *c;
		struct bp_chain_opts o;
		struct bp_pose F, T, F2;
		double q[6], q2[6], y[NT * 3], z[NS * 3];
		double res[3 * (NT + NS)], rp[3 * (NT + NS)], rm[3 * (NT + NS)],
		    jac[3 * (NT + NS) * 12], w[NS] = {1, 2, 0.5, 1}, wc[3 * NT];
		const double h = 1e-5;
		/* The second round: per-coordinate thigh weights. */
		const int aniso = m > BP_KNEE_LINKAGE;
		int nq, n, a, i;
		if (aniso)
			m -= BP_KNEE_LINKAGE + 1;
		nq = bp_knee_ndof((enum bp_knee_model)m);
		n = 6 + nq;
		truth_knee(&k, (enum bp_knee_model)m);
		bp_chain_opts_default(&o);
		o.w_shank = w;
		o.w_shank_cluster = 3;
		for (i = 0; i < 3 * NT; i++)
			wc[i] = 0.2 + 0.3 * (i % 7);
		if (aniso)
			o.wc_thigh = wc;
		c = make_chain(&k, &o);
		frame(&k, 37, r, 1.0, &F, &T, q, y, z);
		z[3 * 2] = NAN;
		/* Off the solution. */
		perturb(&F, q, 2, 0.02, &F2, q2, nq);
		F = F2;
		for (i = 0; i < nq; i++)
			q[i] += 0.01;
		ck_assert_int_eq(bp_chain_residuals(c, &F, q, y, z, res, jac), BP_OK);
		for (i = 0; i < 3; i++)
			ck_assert_double_eq(res[3 * (NT + 2) + i], 0);
		for (a = 0; a < n; a++) {
			perturb(&F, q, a, h, &F2, q2, nq);
			ck_assert_int_eq(bp_chain_residuals(c, &F2, q2, y, z, rp, NULL),
			                 BP_OK);
			perturb(&F, q, a, -h, &F2, q2, nq);
			ck_assert_int_eq(bp_chain_residuals(c, &F2, q2, y, z, rm, NULL),
			                 BP_OK);
			for (i = 0; i < 3 * (NT + NS); i++) {
				double fd = (rp[i] - rm[i]) / (2 * h);
				ck_assert_msg(fabs(fd - jac[i * n + a]) <= 1e-6,
				              "%s%s: row %d col %d: %.10g vs fd %.10g",
				              bp_knee_model_name((enum bp_knee_model)m),
				              aniso ? " (per-coordinate weights)" : "", i,
				              a, jac[i * n + a], fd);
			}
		}
		/* The residuals themselves: sqrt(w) (model - marker). */
		{
			struct bp_pose J, Tm;
			double p[3], sw = sqrt(3 * w[3]);
			ck_assert_int_eq(bp_knee_eval(&k, q, &J, NULL, NULL), BP_OK);
			bp_pose_compose(&Tm, &F, &J);
			bp_pose_apply(p, &Tm, tr.s[3]);
			for (i = 0; i < 3; i++)
				ck_assert_double_eq_tol(res[3 * (NT + 3) + i],
				                        sw * (p[i] - z[9 + i]), 1e-9);
			bp_pose_apply(p, &F, tr.x[5]);
			if (aniso) {
				/* R sqrt(D) R^T (model - marker). */
				double d[3], e[3];
				bp_vec_sub(d, p, y + 15);
				bp_mat_tvec(e, F.R, d);
				for (i = 0; i < 3; i++)
					e[i] *= sqrt(wc[15 + i]);
				bp_mat_vec(p, F.R, e);
				for (i = 0; i < 3; i++)
					ck_assert_double_eq_tol(res[15 + i], p[i], 1e-9);
			} else {
				for (i = 0; i < 3; i++)
					ck_assert_double_eq_tol(res[15 + i],
					                        p[i] - y[15 + i], 1e-9);
			}
		}
		bp_chain_free(c);
		if (aniso)
			m += BP_KNEE_LINKAGE + 1;
	}
	bp_rng_free(r);
}
END_TEST

/* A rigid change G of the laboratory: the poses become G P, q and the
 * residuals do not change (noisy markers, a sequence of frames).  The
 * fits stop where the cost is flat to rounding (chain.c, LM_FLAT), which
 * leaves the least determined coordinate (the tibia's axial rotation,
 * with shank markers 50 mm from its axis) uncertain by about 1e-9 rad:
 * hence 1e-7 rad on q, and 1e-6 mm at the landmarks. */
START_TEST(test_lab_invariance)
{
	static const enum bp_knee_model models[3] = {
	    BP_KNEE_HINGE, BP_KNEE_SPHERICAL, BP_KNEE_LINKAGE};
	struct bp_rng *r = bp_rng_new(4);
	struct bp_pose G;
	int mi;
	tu_random_rotation(r, G.R, 3.0);
	bp_vec_set(G.o, 1234.5, -300, 2500);
	for (mi = 0; mi < 3; mi++) {
		struct bp_knee k;
		struct bp_chain *c1, *c2;
		struct bp_chain_opts o;
		int f, i;
		truth_knee(&k, models[mi]);
		bp_chain_opts_default(&o);
		o.xtol = 1e-10;
		c1 = make_chain(&k, &o);
		c2 = make_chain(&k, &o);
		for (f = 0; f < NFR; f += 3) {
			struct bp_pose F, T, GF, GT;
			struct bp_chain_result a, b;
			struct bp_chain_diag da, db;
			double q[6], y[NT * 3], z[NS * 3], gy[NT * 3], gz[NS * 3];
			frame(&k, f, r, 1.0, &F, &T, q, y, z);
			for (i = 0; i < NT; i++)
				bp_pose_apply(gy + 3 * i, &G, y + 3 * i);
			for (i = 0; i < NS; i++)
				bp_pose_apply(gz + 3 * i, &G, z + 3 * i);
			ck_assert_int_eq(bp_chain_frame(c1, y, z, &a, NULL, &da),
			                 BP_EST_OK);
			ck_assert_int_eq(bp_chain_frame(c2, gy, gz, &b, NULL, &db),
			                 BP_EST_OK);
			bp_pose_compose(&GF, &G, &a.femur);
			bp_pose_compose(&GT, &G, &a.tibia);
			ck_assert_double_le(landmark_error(&GF, &GT, &b.femur, &b.tibia),
			                    1e-6);
			for (i = 0; i < bp_knee_ndof(models[mi]); i++)
				ck_assert_msg(fabs(a.q[i] - b.q[i]) <= 1e-7,
				              "%s frame %d q[%d]: %.3g",
				              bp_knee_model_name(models[mi]), f, i,
				              a.q[i] - b.q[i]);
			ck_assert_double_eq_tol(da.rms, db.rms, 1e-9);
			/* With 1 mm of noise the fit leaves a residual. */
			ck_assert_double_gt(da.rms, 0.3);
		}
		bp_chain_free(c1);
		bp_chain_free(c2);
	}
	bp_rng_free(r);
}
END_TEST

/* A NaN marker is left out: the fit equals that of an estimator without
 * the marker, and that with the marker weighted 0. */
START_TEST(test_missing)
{
	struct bp_rng *r = bp_rng_new(5);
	struct bp_knee k;
	struct bp_chain *ca, *cb, *cw;
	struct bp_chain_opts o;
	double xb[NT - 1][3], sb[NS - 1][3], wt[NT], ws[NS];
	const int mt = 6, ms = 2; /* the markers left out */
	int f, i;
	truth_knee(&k, BP_KNEE_HINGE);
	ca = make_chain(&k, NULL);
	for (i = 0; i < NT - 1; i++)
		bp_vec_copy(xb[i], tr.x[i < mt ? i : i + 1]);
	for (i = 0; i < NS - 1; i++)
		bp_vec_copy(sb[i], tr.s[i < ms ? i : i + 1]);
	ck_assert_int_eq(bp_chain_create(&cb, &k, xb[0], NT - 1, sb[0], NS - 1,
	                                 NULL, NULL),
	                 BP_OK);
	bp_chain_opts_default(&o);
	for (i = 0; i < NT; i++)
		wt[i] = i == mt ? 0 : 1;
	for (i = 0; i < NS; i++)
		ws[i] = i == ms ? 0 : 1;
	o.w_thigh = wt;
	o.w_shank = ws;
	cw = make_chain(&k, &o);
	for (f = 0; f < NFR; f += 2) {
		struct bp_pose F, T;
		struct bp_chain_result a, b, w;
		struct bp_chain_diag da, db;
		double q[6], y[NT * 3], z[NS * 3], yb[(NT - 1) * 3],
		    zb[(NS - 1) * 3], dist[NT + NS], distb[NT + NS - 2];
		frame(&k, f, r, 1.0, &F, &T, q, y, z);
		for (i = 0; i < NT - 1; i++)
			bp_vec_copy(yb + 3 * i, y + 3 * (i < mt ? i : i + 1));
		for (i = 0; i < NS - 1; i++)
			bp_vec_copy(zb + 3 * i, z + 3 * (i < ms ? i : i + 1));
		ck_assert_int_eq(bp_chain_frame(cw, y, z, &w, NULL, &db),
		                 BP_EST_OK);
		/* Weighted 0: finite but not used. */
		ck_assert_int_eq(db.nfinite, NT + NS);
		ck_assert_int_eq(db.nused, NT + NS - 2);
		y[3 * mt + 2] = NAN;
		z[3 * ms] = NAN;
		ck_assert_int_eq(bp_chain_frame(ca, y, z, &a, dist, &da),
		                 BP_EST_OK);
		ck_assert_int_eq(bp_chain_frame(cb, yb, zb, &b, distb, &db),
		                 BP_EST_OK);
		ck_assert_double_le(landmark_error(&a.femur, &a.tibia, &b.femur,
		                                   &b.tibia),
		                    1e-9);
		ck_assert_double_le(landmark_error(&a.femur, &a.tibia, &w.femur,
		                                   &w.tibia),
		                    1e-9);
		ck_assert_double_eq_tol(a.q[0], b.q[0], 1e-12);
		ck_assert_double_eq_tol(da.rms, db.rms, 1e-12);
		ck_assert_int_eq(da.nused, NT + NS - 2);
		ck_assert_int_eq(da.nfinite, NT + NS - 2);
		ck_assert_int_eq(da.nused_shank, NS - 1);
		ck_assert(isnan(dist[mt]) && isnan(dist[NT + ms]));
		ck_assert_double_eq_tol(dist[NT + ms + 1], distb[NT - 1 + ms],
		                        1e-12);
	}
	bp_chain_free(ca);
	bp_chain_free(cb);
	bp_chain_free(cw);
	bp_rng_free(r);
}
END_TEST

/* Expect status st with NaN outputs. */
static void expect_fail(struct bp_chain *c, const double *y, const double *z,
                        enum bp_est_status st, struct bp_chain_diag *dg)
{
	struct bp_chain_result res;
	double dist[NT + NS];
	int i;
	ck_assert_int_eq(bp_chain_frame(c, y, z, &res, dist, dg), st);
	ck_assert(all_nan(&res));
	if (st != BP_EST_RESIDUAL)
		for (i = 0; i < NT + NS; i++)
			ck_assert(isnan(dist[i]));
}

START_TEST(test_status)
{
	struct bp_rng *r = bp_rng_new(6);
	struct bp_knee k, ks;
	struct bp_chain *c, *cs;
	struct bp_chain_opts o;
	struct bp_chain_diag dg;
	struct bp_chain_result res;
	struct bp_pose F, T;
	double q[6], y[NT * 3], z[NS * 3], y0[NT * 3], z0[NS * 3];
	int i;
	truth_knee(&k, BP_KNEE_HINGE);
	truth_knee(&ks, BP_KNEE_SPHERICAL);
	c = make_chain(&k, NULL);
	cs = make_chain(&ks, NULL);
	frame(&k, 20, r, 0.5, &F, &T, q, y0, z0);

	/* No shank marker: too few for the joint. */
	memcpy(y, y0, sizeof y);
	for (i = 0; i < 3 * NS; i++)
		z[i] = NAN;
	expect_fail(c, y, z, BP_EST_TOO_FEW, &dg);
	ck_assert_int_eq(dg.nused_shank, 0);
	ck_assert_int_eq(dg.nused_thigh, NT);
	/* Two thigh and one shank marker: no start. */
	memcpy(z, z0, sizeof z);
	for (i = 6; i < 3 * NT; i++)
		y[i] = NAN;
	for (i = 3; i < 3 * NS; i++)
		z[i] = NAN;
	expect_fail(c, y, z, BP_EST_TOO_FEW, &dg);
	ck_assert_int_eq(dg.nused, 3);
	/* The spherical joint needs two shank markers. */
	memcpy(y, y0, sizeof y);
	expect_fail(cs, y, z, BP_EST_TOO_FEW, &dg);
	/* ... and the hinge fits with one. */
	ck_assert_int_eq(bp_chain_frame(c, y, z, &res, NULL, &dg), BP_EST_OK);
	ck_assert_int_eq(dg.nused_shank, 1);

	/* The only shank marker on the hinge's axis: q undetermined. */
	{
		struct bp_chain *ca;
		struct bp_pose J0i;
		double sa[NS][3], p[3], za[NS * 3];
		memcpy(sa, tr.s, sizeof sa);
		bp_vec_axpy(p, k.par.c, 30, k.par.u);
		bp_pose_invert(&J0i, &tr.J0);
		bp_pose_apply(sa[0], &J0i, p);
		ck_assert_int_eq(bp_chain_create(&ca, &k, tr.x[0], NT, sa[0], NS,
		                                 NULL, NULL),
		                 BP_OK);
		bp_pose_apply(za, &T, sa[0]);
		for (i = 3; i < 3 * NS; i++)
			za[i] = NAN;
		expect_fail(ca, y0, za, BP_EST_DEGENERATE, &dg);
		bp_chain_free(ca);
	}
	/* The spherical joint's two shank markers in line with its
	 * centre: the rotation about that line is undetermined. */
	{
		struct bp_chain *ca;
		struct bp_pose J0i, Ts;
		double sa[NS][3], p[3], v[3] = {0.2, -1, 0.1}, za[NS * 3], qs[6];
		memcpy(sa, tr.s, sizeof sa);
		bp_pose_invert(&J0i, &tr.J0);
		bp_vec_axpy(p, ks.par.c, 150, v);
		bp_pose_apply(sa[0], &J0i, p);
		bp_vec_axpy(p, ks.par.c, 300, v);
		bp_pose_apply(sa[1], &J0i, p);
		ck_assert_int_eq(bp_chain_create(&ca, &ks, tr.x[0], NT, sa[0], NS,
		                                 NULL, NULL),
		                 BP_OK);
		frame(&ks, 20, NULL, 0, &F, &Ts, qs, y, za);
		bp_pose_apply(za, &Ts, sa[0]);
		bp_pose_apply(za + 3, &Ts, sa[1]);
		for (i = 6; i < 3 * NS; i++)
			za[i] = NAN;
		expect_fail(ca, y, za, BP_EST_DEGENERATE, &dg);
		ck_assert_int_eq(dg.nused_shank, 2);
		/* Off the line, the same two markers determine it. */
		bp_chain_free(ca);
		ck_assert_int_eq(bp_chain_create(&ca, &ks, tr.x[0], NT, tr.s[0],
		                                 NS, NULL, NULL),
		                 BP_OK);
		memcpy(za, z0, sizeof za);
		frame(&ks, 20, NULL, 0, &F, &Ts, qs, y, za);
		for (i = 6; i < 3 * NS; i++)
			za[i] = NAN;
		ck_assert_int_eq(bp_chain_frame(ca, y, za, &res, NULL, &dg),
		                 BP_EST_OK);
		for (i = 0; i < 3; i++)
			ck_assert_double_eq_tol(res.q[i], qs[i], 1e-9);
		bp_chain_free(ca);
	}
	/* Collinear thigh markers and one shank marker: no start. */
	{
		struct bp_chain *cl;
		double xl[NT][3];
		for (i = 0; i < NT; i++)
			bp_vec_set(xl[i], 50, 100 + 10 * i, 40);
		ck_assert_int_eq(bp_chain_create(&cl, &k, xl[0], NT, tr.s[0], NS,
		                                 NULL, NULL),
		                 BP_OK);
		for (i = 0; i < NT; i++)
			bp_pose_apply(y + 3 * i, &F, xl[i]);
		expect_fail(cl, y, z, BP_EST_DEGENERATE, &dg);
		bp_chain_free(cl);
	}
	/* A coordinate out of range. */
	memcpy(y, y0, sizeof y);
	memcpy(z, z0, sizeof z);
	z[3 * 1 + 2] = -2e12;
	expect_fail(c, y, z, BP_EST_RANGE, &dg);
	ck_assert_uint_eq(dg.marker, NT + 1);
	ck_assert_double_eq(dg.coord, -2e12);
	z[3 * 1 + 2] = INFINITY;
	expect_fail(c, y, z, BP_EST_RANGE, &dg);
	ck_assert_uint_eq(dg.marker, NT + 1);

	/* The residual limit: the fit is kept in dist and diag only. */
	bp_chain_opts_default(&o);
	o.max_rms = 0.1;
	{
		struct bp_chain *cr = make_chain(&k, &o);
		double dist[NT + NS];
		ck_assert_int_eq(bp_chain_frame(cr, y0, z0, &res, dist, &dg),
		                 BP_EST_RESIDUAL);
		ck_assert(all_nan(&res));
		ck_assert_double_gt(dg.rms, 0.1);
		ck_assert(isfinite(dist[0]) && isfinite(dist[NT]));
		/* The next frame restarts. */
		ck_assert_int_eq(bp_chain_frame(cr, y0, z0, &res, dist, &dg),
		                 BP_EST_RESIDUAL);
		ck_assert_int_eq(dg.restart, 1);
		bp_chain_free(cr);
	}
	/* One iteration is not enough from single-segment fits. */
	bp_chain_opts_default(&o);
	o.max_iter = 1;
	{
		struct bp_chain *cn = make_chain(&k, &o);
		expect_fail(cn, y0, z0, BP_EST_NOCONV, &dg);
		ck_assert_int_eq(dg.iter, 1);
		bp_chain_free(cn);
	}
	/* After a failure the next frame starts from single-segment fits;
	 * after a success, from the previous frame. */
	ck_assert_int_eq(bp_chain_frame(c, y0, z0, &res, NULL, &dg), BP_EST_OK);
	ck_assert_int_eq(dg.restart, 1);
	ck_assert_int_eq(bp_chain_frame(c, y0, z0, &res, NULL, &dg), BP_EST_OK);
	ck_assert_int_eq(dg.restart, 0);
	bp_chain_reset(c);
	ck_assert_int_eq(bp_chain_frame(c, y0, z0, &res, NULL, &dg), BP_EST_OK);
	ck_assert_int_eq(dg.restart, 1);

	/* Bad options and markers. */
	{
		struct bp_chain *cx;
		struct bp_error err;
		double w[NT], xn[NT][3];
		for (i = 0; i < NT; i++)
			w[i] = 1;
		w[3] = -1;
		bp_chain_opts_default(&o);
		o.w_thigh = w;
		ck_assert_int_eq(bp_chain_create(&cx, &k, tr.x[0], NT, tr.s[0], NS,
		                                 &o, &err),
		                 BP_EINVAL);
		ck_assert_ptr_null(cx);
		ck_assert_int_eq(err.status, BP_EINVAL);
		ck_assert_ptr_nonnull(strstr(err.msg, "weight"));
		bp_chain_opts_default(&o);
		o.xtol = 0;
		ck_assert_int_eq(bp_chain_create(&cx, &k, tr.x[0], NT, tr.s[0], NS,
		                                 &o, NULL),
		                 BP_EINVAL);
		bp_chain_opts_default(&o);
		o.w_shank_cluster = 0;
		ck_assert_int_eq(bp_chain_create(&cx, &k, tr.x[0], NT, tr.s[0], NS,
		                                 &o, NULL),
		                 BP_EINVAL);
		memcpy(xn, tr.x, sizeof xn);
		xn[2][1] = NAN;
		ck_assert_int_eq(bp_chain_create(&cx, &k, xn[0], NT, tr.s[0], NS,
		                                 NULL, &err),
		                 BP_EINVAL);
		ck_assert_str_eq(err.msg, "thigh marker 2 of the static is not "
		                          "finite");
	}
	bp_chain_free(c);
	bp_chain_free(cs);
	bp_rng_free(r);
}
END_TEST

/* The shank cluster's weight: the heavier, the closer the shank markers
 * and the farther the thigh markers, on a truth the model cannot fit. */
START_TEST(test_shank_weight)
{
	struct bp_knee truth, k;
	struct bp_pose F, T;
	double q[6], y[NT * 3], z[NS * 3], prev_s = INFINITY, prev_t = 0;
	double ws[4] = {0.01, 1, 100, 1e4};
	int wi, i;
	truth_knee(&truth, BP_KNEE_SPHERICAL);
	truth_knee(&k, BP_KNEE_HINGE);
	frame(&truth, 30, NULL, 0, &F, &T, q, y, z);
	for (wi = 0; wi < 4; wi++) {
		struct bp_chain_opts o;
		struct bp_chain *c;
		struct bp_chain_result res;
		double dist[NT + NS], st = 0, sth = 0;
		bp_chain_opts_default(&o);
		o.w_shank_cluster = ws[wi];
		c = make_chain(&k, &o);
		ck_assert_int_eq(bp_chain_frame(c, y, z, &res, dist, NULL),
		                 BP_EST_OK);
		for (i = 0; i < NT; i++)
			sth += dist[i] * dist[i];
		for (i = 0; i < NS; i++)
			st += dist[NT + i] * dist[NT + i];
		ck_assert_double_lt(st, prev_s);
		ck_assert_double_gt(sth, prev_t);
		prev_s = st;
		prev_t = sth;
		bp_chain_free(c);
	}
}
END_TEST

/* The weighted cost sum |r|^2 at (F, q) (bp_chain_residuals()). */
static double cost_at(struct bp_chain *c, const struct bp_pose *F,
                      const double *q, const double *y, const double *z)
{
	double r[3 * (NT + NS)], s = 0;
	int i;
	ck_assert_int_eq(bp_chain_residuals(c, F, q, y, z, r, NULL), BP_OK);
	for (i = 0; i < 3 * (NT + NS); i++)
		s += r[i] * r[i];
	return s;
}

/* Per-coordinate thigh weights (opts.wc_thigh), weights from 0.05 to 1
 * along the femur frame's axes as an artifact table gives them, noisy
 * frames:
 * - the fit is the minimum of the weighted cost: its central-difference
 *   gradient along every unknown is below 1e-3 mm^2 per rad or mm (with
 *   the approximate Jacobian -[p]x instead of the exact -[yt]x the
 *   stationary point moves by terms of w |e|^2, about 1 mm^2 per rad;
 *   the fit stops where the cost is flat to rounding, which leaves
 *   gradients near 1e-4; the difference's own error, h^2/6 times a
 *   third derivative near 1e6, is 2e-7 with h = 1e-6), and it differs
 *   from the fit with each
 *   marker's mean weight (the weights matter);
 * - every model, the free one too (iterated, its tibia the shank's SVD
 *   fit to 1e-6 mm);
 * - (w, w, w) equals the marker weight w, through the per-coordinate
 *   code (one weight off by 1e-12 forces it): landmarks within 1e-6 mm;
 * - a rigid change of the laboratory frame changes nothing (1e-6 mm);
 * - noise-free, a hinge truth is recovered to 1e-6 mm;
 * - a negative or NaN weight is BP_EINVAL. */
START_TEST(test_coord_weights)
{
	struct bp_rng *r = bp_rng_new(11);
	double wc[3 * NT], wm[NT], wiso[3 * NT];
	struct bp_pose G;
	int m, i, f;
	for (i = 0; i < NT; i++) {
		wc[3 * i] = 1 / (1 + 0.5 * (i % 5) * (i % 5) * 4.0);
		wc[3 * i + 1] = 1 / (1 + (double)((i * 7) % 4));
		wc[3 * i + 2] = 1 / (1 + 2.0 * (double)((i * 3) % 5));
		wm[i] = (wc[3 * i] + wc[3 * i + 1] + wc[3 * i + 2]) / 3;
		wiso[3 * i] = wiso[3 * i + 1] = wiso[3 * i + 2] = wm[i];
	}
	wiso[5] *= 1 + 1e-12;
	tu_random_rotation(r, G.R, 3.0);
	bp_vec_set(G.o, -800, 450, 1900);
	for (m = BP_KNEE_FREE; m <= BP_KNEE_LINKAGE; m++) {
		struct bp_knee truth, k;
		struct bp_chain_opts o, om;
		struct bp_chain *c, *cm, *cg;
		truth_knee(&truth, BP_KNEE_LINKAGE);
		truth_knee(&k, (enum bp_knee_model)m);
		bp_chain_opts_default(&o);
		o.xtol = 1e-10;
		o.wc_thigh = wc;
		om = o;
		om.wc_thigh = NULL;
		om.w_thigh = wm;
		c = make_chain(&k, &o);
		cg = make_chain(&k, &o);
		cm = make_chain(&k, &om);
		for (f = 5; f < NFR; f += 21) {
			struct bp_pose F, T, F2, Ts, GF, GT;
			struct bp_chain_result a, b, g;
			double q[6], q2[6], y[NT * 3], z[NS * 3], gy[NT * 3],
			    gz[NS * 3];
			const double h = 1e-6;
			const int nq = bp_knee_ndof((enum bp_knee_model)m);
			int u;
			frame(&truth, f, r, 1.0, &F, &T, q, y, z);
			ck_assert_int_eq(bp_chain_frame(c, y, z, &a, NULL, NULL),
			                 BP_EST_OK);
			ck_assert_int_eq(bp_chain_frame(cm, y, z, &b, NULL, NULL),
			                 BP_EST_OK);
			for (u = 0; u < 6 + nq; u++) {
				double cp, cn;
				perturb(&a.femur, a.q, u, h, &F2, q2, nq);
				cp = cost_at(c, &F2, q2, y, z);
				perturb(&a.femur, a.q, u, -h, &F2, q2, nq);
				cn = cost_at(c, &F2, q2, y, z);
				ck_assert_msg(fabs(cp - cn) / (2 * h) <= 1e-3,
				              "%s frame %d unknown %d: gradient %.3g",
				              bp_knee_model_name((enum bp_knee_model)m),
				              f, u, (cp - cn) / (2 * h));
			}
			ck_assert_double_gt(landmark_error(&a.femur, &a.tibia,
			                                   &b.femur, &b.tibia),
			                    0.01);
			if (m == BP_KNEE_FREE) {
				ck_assert_int_eq(bp_pose_svd(&Ts, tr.s[0], z, NULL, NS,
				                             NULL), BP_OK);
				ck_assert_double_le(landmark_error(&Ts, &Ts, &a.tibia,
				                                   &a.tibia), 1e-6);
			}
			for (i = 0; i < NT; i++)
				bp_pose_apply(gy + 3 * i, &G, y + 3 * i);
			for (i = 0; i < NS; i++)
				bp_pose_apply(gz + 3 * i, &G, z + 3 * i);
			ck_assert_int_eq(bp_chain_frame(cg, gy, gz, &g, NULL, NULL),
			                 BP_EST_OK);
			bp_pose_compose(&GF, &G, &a.femur);
			bp_pose_compose(&GT, &G, &a.tibia);
			ck_assert_double_le(landmark_error(&GF, &GT, &g.femur,
			                                   &g.tibia), 1e-6);
		}
		bp_chain_free(c);
		bp_chain_free(cm);
		bp_chain_free(cg);
		/* (w, w, w) is the marker weight w. */
		o.wc_thigh = wiso;
		c = make_chain(&k, &o);
		cm = make_chain(&k, &om);
		for (f = 0; f < NFR; f += 37) {
			struct bp_pose F, T;
			struct bp_chain_result a, b;
			double q[6], y[NT * 3], z[NS * 3];
			frame(&truth, f, r, 1.0, &F, &T, q, y, z);
			ck_assert_int_eq(bp_chain_frame(c, y, z, &a, NULL, NULL),
			                 BP_EST_OK);
			ck_assert_int_eq(bp_chain_frame(cm, y, z, &b, NULL, NULL),
			                 BP_EST_OK);
			ck_assert_double_le(landmark_error(&a.femur, &a.tibia,
			                                   &b.femur, &b.tibia), 1e-6);
		}
		bp_chain_free(c);
		bp_chain_free(cm);
	}
	/* Noise-free, a hinge truth with per-coordinate weights. */
	{
		struct bp_knee k;
		struct bp_chain_opts o;
		struct bp_chain *c;
		truth_knee(&k, BP_KNEE_HINGE);
		bp_chain_opts_default(&o);
		o.xtol = 1e-10;
		o.wc_thigh = wc;
		c = make_chain(&k, &o);
		for (f = 0; f < NFR; f += 9) {
			struct bp_pose F, T;
			struct bp_chain_result a;
			double q[6], y[NT * 3], z[NS * 3];
			frame(&k, f, NULL, 0, &F, &T, q, y, z);
			ck_assert_int_eq(bp_chain_frame(c, y, z, &a, NULL, NULL),
			                 BP_EST_OK);
			ck_assert_double_le(landmark_error(&a.femur, &a.tibia, &F, &T),
			                    1e-6);
		}
		bp_chain_free(c);
		/* Invalid weights. */
		wc[4] = -1;
		ck_assert_int_eq(bp_chain_create(&c, &k, tr.x[0], NT, tr.s[0], NS,
		                                 &o, NULL), BP_EINVAL);
		ck_assert_ptr_null(c);
		wc[4] = NAN;
		ck_assert_int_eq(bp_chain_create(&c, &k, tr.x[0], NT, tr.s[0], NS,
		                                 &o, NULL), BP_EINVAL);
	}
	bp_rng_free(r);
}
END_TEST

/* ---- calibration ---------------------------------------------------- */

/* A trial of n frames (cycles of NFR) of the truth with noise sd. */
static void trial(struct bp_knee *truth, int n, double sd, unsigned long seed,
                  double **Y, double **Z)
{
	struct bp_rng *r = bp_rng_new(seed);
	int f;
	*Y = malloc(sizeof(double) * 3 * NT * (size_t)n);
	*Z = malloc(sizeof(double) * 3 * NS * (size_t)n);
	ck_assert(*Y && *Z);
	for (f = 0; f < n; f++) {
		struct bp_pose F, T;
		double q[6];
		frame(truth, f % NFR, r, sd, &F, &T, q, *Y + 3 * NT * f,
		      *Z + 3 * NS * f);
	}
	bp_rng_free(r);
}

/* The angle between the axes (deg) and the largest distance of the true
 * axis line from the fitted one within 50 mm of the true point (mm). */
static void axis_errors(const struct bp_knee_params *a,
                        const struct bp_knee_params *b, double *ang,
                        double *dist)
{
	double lam;
	*ang = acos(fmin(1, fabs(bp_vec_dot(a->u, b->u)))) / RAD;
	*dist = 0;
	for (lam = -50; lam <= 50; lam += 25) {
		double p[3], d[3], x[3];
		bp_vec_axpy(p, a->c, lam, a->u);
		bp_vec_sub(d, p, b->c);
		bp_vec_cross(x, d, b->u);
		*dist = fmax(*dist, bp_vec_norm(x));
	}
}

/* A hinge axis 5.4 deg off the femoral medio-lateral axis, recovered from
 * two gait cycles with 1 mm of noise on every marker, started 5, 7 and 10
 * deg and 10 mm off in different directions: direction within 0.5 deg,
 * line within 1 mm, by both methods. */
START_TEST(test_calibrate_hinge)
{
	/* Start angle (deg), the direction of the tilt and of the shift
	 * across the axis in the basis (e1, e2). */
	static const double starts[3][5] = {{5, 1, 0, 0, 1},
	                                    {7, 0.6, 0.8, 0.8, -0.6},
	                                    {10, -0.8, 0.6, -0.6, -0.8}};
	struct bp_knee truth, start;
	double *Y, *Z, e1[3], e2[3], R[9];
	int meth, si;
	const int n = 2 * NFR;
	truth_knee(&truth, BP_KNEE_HINGE);
	trial(&truth, n, 1.0, 7, &Y, &Z);
	bp_knee_hinge_basis(truth.par.u, e1, e2);
	for (si = 0; si < 6; si++) {
		const double *sp = starts[si / 2];
		struct bp_knee k;
		struct bp_chain_calib_opts o;
		struct bp_chain_calib_info info;
		double ax[3], ang0, d0, ang, d, back;
		meth = si % 2;
		start = truth;
		bp_vec_scale(ax, e1, sp[1]);
		bp_vec_axpy(ax, ax, sp[2], e2);
		bp_mat_rot_axis(R, ax, sp[0] * RAD);
		bp_mat_vec(start.par.u, R, truth.par.u);
		bp_vec_axpy(start.par.c, truth.par.c, 10 * sp[3], e1);
		bp_vec_axpy(start.par.c, start.par.c, 10 * sp[4], e2);
		k = start;
		bp_chain_calib_opts_default(&o);
		o.method = (enum bp_chain_calib_method)meth;
		axis_errors(&truth.par, &k.par, &ang0, &d0);
		ck_assert_double_eq_tol(ang0, sp[0], 1e-9);
		ck_assert_int_eq(bp_chain_calibrate(&k, tr.x[0], NT, tr.s[0], NS,
		                                    Y, Z, (size_t)n, NULL, &o, &info, NULL),
		                 BP_OK);
		axis_errors(&truth.par, &k.par, &ang, &d);
		/* The point stays where it started along the axis. */
		{
			double dc[3];
			bp_vec_sub(dc, start.par.c, k.par.c);
			back = fabs(bp_vec_dot(dc, k.par.u));
		}
		if (getenv("BP_VERBOSE"))
			printf("calibrate hinge (%s): start %.2f deg %.2f mm, fitted "
		       "%.3f deg %.3f mm, cost %.1f -> %.1f mm^2 (rms %.3f -> "
		       "%.3f mm), %d iterations, %ld per-frame iterations\n",
		       meth ? "nested" : "joint", ang0, d0, ang, d, info.cost0,
		       info.cost, info.rms0, info.rms, info.iter, info.inner);
		ck_assert_double_le(ang, 0.5);
		ck_assert_double_le(d, 1.0);
		ck_assert_double_le(back, 1e-9);
		ck_assert_double_lt(info.cost, info.cost0);
		ck_assert_uint_eq(info.nframes, (size_t)n);
		ck_assert_uint_eq(info.nfailed, 0);
		/* 1 mm of noise on 3 coordinates: an RMS distance near
		 * sqrt(3) mm, less the fit's degrees of freedom. */
		ck_assert_double_gt(info.rms, 1.3);
		ck_assert_double_lt(info.rms, 1.8);
		ck_assert_double_eq_tol(bp_vec_norm(k.par.u), 1, 1e-12);
		/* The standard errors: the errors found are within a few of
		 * them, and they are small. */
		if (getenv("BP_VERBOSE"))
			printf("  standard errors: %.3f %.3f deg, %.3f %.3f mm\n",
		       info.se[0] / RAD, info.se[1] / RAD, info.se[2], info.se[3]);
		ck_assert_double_lt(info.se[0] / RAD, 0.2);
		ck_assert_double_lt(info.se[2], 0.5);
		ck_assert_double_lt(ang * RAD, 4 * hypot(info.se[0], info.se[1]));
	}
	free(Y);
	free(Z);
}
END_TEST

/* A stiff trial: the true knee a linkage, the model a hinge, 1 mm of
 * noise on the thigh, the shank noise-free and weighted 1e6 times a
 * thigh marker (a noise SD of 0.001 mm against 1 mm).  The joint
 * method's steps keep the frames on the stiff joint to first order only
 * and raise the cost; its rescue (one Gauss-Newton step of each frame at
 * the trial parameters) makes them good (measured: without it the joint
 * method gave up after 5 refused steps and the nested method took over),
 * and it converges alone, at the nested method's solution (axis within
 * 1e-6 rad, point within 1e-4 mm) and at the same cost.  Stopped after
 * 4 iterations (max_iter), the joint method hands over to the nested one
 * (info.fallback), which ends at the same solution. */
START_TEST(test_calibrate_stiff)
{
	struct bp_knee truth, k0, kn, kj, kf;
	struct bp_chain_opts co;
	struct bp_chain_calib_opts o;
	struct bp_chain_calib_info ij, in, inf;
	double *Y, *Z, *Y0, *Z0, ang, d;
	const int n = NFR;
	truth_knee(&truth, BP_KNEE_LINKAGE);
	truth_knee(&k0, BP_KNEE_HINGE);
	trial(&truth, n, 1.0, 12, &Y, &Z);
	trial(&truth, n, 0, 12, &Y0, &Z0);
	bp_chain_opts_default(&co);
	co.w_shank_cluster = 1e6;
	bp_chain_calib_opts_default(&o);
	kj = kn = kf = k0;
	ck_assert_int_eq(bp_chain_calibrate(&kj, tr.x[0], NT, tr.s[0], NS, Y, Z0,
	                                    (size_t)n, &co, &o, &ij, NULL),
	                 BP_OK);
	o.method = BP_CALIB_NESTED;
	ck_assert_int_eq(bp_chain_calibrate(&kn, tr.x[0], NT, tr.s[0], NS, Y, Z0,
	                                    (size_t)n, &co, &o, &in, NULL),
	                 BP_OK);
	o.method = BP_CALIB_JOINT;
	o.max_iter = 4;
	ck_assert_int_eq(bp_chain_calibrate(&kf, tr.x[0], NT, tr.s[0], NS, Y, Z0,
	                                    (size_t)n, &co, &o, &inf, NULL),
	                 BP_OK);
	if (getenv("BP_VERBOSE"))
		printf("stiff calibration: joint %d iterations (fallback %d), "
		       "nested %d, joint stopped at 4 then nested %d; cost "
		       "%.9g vs %.9g\n", ij.iter, ij.fallback, in.iter, inf.iter,
		       ij.cost, in.cost);
	ck_assert_int_eq(ij.fallback, 0);
	ck_assert_int_eq(in.fallback, 0);
	ck_assert_int_eq(inf.fallback, 1);
	ck_assert_int_lt(ij.iter, 20);
	axis_errors(&kn.par, &kj.par, &ang, &d);
	ck_assert_double_le(ang * RAD, 1e-6);
	ck_assert_double_le(d, 1e-4);
	ck_assert_double_eq_tol(ij.cost, in.cost, 1e-6 * in.cost);
	axis_errors(&kn.par, &kf.par, &ang, &d);
	ck_assert_double_le(ang * RAD, 1e-6);
	ck_assert_double_le(d, 1e-4);
	ck_assert_double_eq_tol(inf.cost, in.cost, 1e-6 * in.cost);
	free(Y);
	free(Z);
	free(Y0);
	free(Z0);
}
END_TEST

/* The functional hinge (SARA through bp_chain_functional()) from two gait
 * cycles with 1 mm of noise on every marker: the axis 5.4 deg off the
 * femoral medio-lateral axis within 0.5 deg, pointing right, its line
 * within 2 mm of the true one; a spherical model on the same (flexion-
 * only) trial falls back to SARA's point with info.fallback; the free
 * model and too few markers are BP_EINVAL, a trial without motion
 * BP_EDEGEN with p unchanged. */
START_TEST(test_functional)
{
	struct bp_knee truth;
	struct bp_knee_params p, q;
	struct bp_chain_functional_info info;
	struct bp_error err;
	double *Y, *Z, ang, d;
	size_t k;
	const int n = 2 * NFR;
	truth_knee(&truth, BP_KNEE_HINGE);
	trial(&truth, n, 1.0, 11, &Y, &Z);
	ck_assert_int_eq(bp_chain_functional(&p, BP_KNEE_HINGE, tr.x[0], NT,
	                                     tr.s[0], NS, Y, Z, (size_t)n, NULL,
	                                     &info, &err), BP_OK);
	axis_errors(&truth.par, &p, &ang, &d);
	ck_assert_double_le(ang, 0.5);
	ck_assert_double_le(d, 2.0);
	ck_assert_double_gt(p.u[2], 0);
	ck_assert_double_eq_tol(bp_vec_norm(p.u), 1, 1e-12);
	ck_assert_int_eq(p.model, BP_KNEE_HINGE);
	ck_assert_uint_eq(info.nframes, (size_t)n);
	ck_assert_int_eq(info.method, 1);
	ck_assert_int_eq(info.fallback, 0);
	/* Spherical on a trial that flexes only: SCoRE refuses, SARA's
	 * point is the centre. */
	ck_assert_int_eq(bp_chain_functional(&q, BP_KNEE_SPHERICAL, tr.x[0], NT,
	                                     tr.s[0], NS, Y, Z, (size_t)n, NULL,
	                                     &info, &err), BP_OK);
	ck_assert_int_eq(info.fallback, 1);
	ck_assert_int_ne(info.score_status, BP_OK);
	ck_assert_double_le(bp_vec_dist(q.c, p.c), 1e-9);
	/* Refusals. */
	ck_assert_int_eq(bp_chain_functional(&q, BP_KNEE_FREE, tr.x[0], NT,
	                                     tr.s[0], NS, Y, Z, (size_t)n, NULL,
	                                     NULL, &err), BP_EINVAL);
	ck_assert_int_eq(bp_chain_functional(&q, BP_KNEE_HINGE, tr.x[0], 2,
	                                     tr.s[0], NS, Y, Z, (size_t)n, NULL,
	                                     NULL, NULL), BP_EINVAL);
	/* Every frame the first one: no motion. */
	for (k = 1; k < (size_t)n; k++) {
		memcpy(Y + 3 * NT * k, Y, sizeof(double) * 3 * NT);
		memcpy(Z + 3 * NS * k, Z, sizeof(double) * 3 * NS);
	}
	q = p;
	ck_assert_int_eq(bp_chain_functional(&q, BP_KNEE_HINGE, tr.x[0], NT,
	                                     tr.s[0], NS, Y, Z, (size_t)n, NULL,
	                                     &info, &err), BP_EDEGEN);
	ck_assert(strstr(err.msg, "SARA refuses") != NULL);
	ck_assert_double_eq(q.u[0], p.u[0]);
	/* No frame where both clusters can be fitted. */
	for (k = 0; k < 3 * NS * (size_t)n; k++)
		Z[k] = NAN;
	ck_assert_int_eq(bp_chain_functional(&q, BP_KNEE_HINGE, tr.x[0], NT,
	                                     tr.s[0], NS, Y, Z, (size_t)n, NULL,
	                                     &info, &err), BP_EDEGEN);
	ck_assert_uint_eq(info.nframes, 0);
	free(Y);
	free(Z);
}
END_TEST

/* A spherical centre from a noise-free trial with three rotations,
 * started 10 mm off: recovered to 1e-6 mm, the cost to nearly 0; the
 * same with the nested method. */
START_TEST(test_calibrate_spherical)
{
	struct bp_knee truth;
	double *Y, *Z;
	int meth;
	truth_knee(&truth, BP_KNEE_SPHERICAL);
	trial(&truth, NFR, 0, 8, &Y, &Z);
	for (meth = 0; meth < 2; meth++) {
		struct bp_knee k = truth;
		struct bp_chain_calib_opts o;
		struct bp_chain_calib_info info;
		struct bp_chain_opts co;
		bp_chain_opts_default(&co);
		co.xtol = 1e-9;
		bp_chain_calib_opts_default(&o);
		o.method = (enum bp_chain_calib_method)meth;
		o.xtol = 1e-9;
		k.par.c[0] += 6;
		k.par.c[1] -= 8;
		ck_assert_int_eq(bp_chain_calibrate(&k, tr.x[0], NT, tr.s[0], NS,
		                                    Y, Z, NFR, &co, &o, &info, NULL),
		                 BP_OK);
		ck_assert_double_le(bp_vec_dist(k.par.c, truth.par.c), 1e-6);
		ck_assert_double_gt(info.rms0, 0.5);
		ck_assert_double_le(info.rms, 1e-6);
	}
	free(Y);
	free(Z);
}
END_TEST

START_TEST(test_calibrate_bad)
{
	struct bp_knee truth, k;
	double *Y, *Z;
	struct bp_chain_calib_info info;
	struct bp_chain_calib_opts o;
	struct bp_error err;
	int f, i, meth, st;
	truth_knee(&truth, BP_KNEE_HINGE);
	trial(&truth, 40, 0.5, 9, &Y, &Z);
	/* Not calibratable. */
	truth_knee(&k, BP_KNEE_LINKAGE);
	ck_assert_int_eq(bp_chain_calibrate(&k, tr.x[0], NT, tr.s[0], NS, Y, Z,
	                                    40, NULL, NULL, &info, &err),
	                 BP_EINVAL);
	ck_assert_str_eq(err.msg,
	                 "the linkage model has no parameters to calibrate");
	/* Bad options. */
	k = truth;
	bp_chain_calib_opts_default(&o);
	o.max_iter = 0;
	ck_assert_int_eq(bp_chain_calibrate(&k, tr.x[0], NT, tr.s[0], NS, Y, Z,
	                                    40, NULL, &o, &info, NULL),
	                 BP_EINVAL);
	/* The knee in the static's posture throughout, the femur moving:
	 * no parameter of the hinge has an effect (EDEGEN).  With noise, a
	 * calibration runs but its standard errors say that the axis is
	 * not determined (several degrees, millimetres), where a gait
	 * trial's are small. */
	for (meth = 0; meth < 2; meth++) {
		struct bp_rng *r = bp_rng_new(10);
		for (f = 0; f < 40; f++) {
			struct bp_pose F;
			ct_femur(&tr, f / 40.0, f / 100.0, &F);
			ct_markers(&tr, &F, &tr.J0, r, meth ? 0.5 : 0,
			           Y + 3 * NT * f, Z + 3 * NS * f);
		}
		bp_rng_free(r);
		k = truth;
		st = bp_chain_calibrate(&k, tr.x[0], NT, tr.s[0], NS, Y, Z, 40,
		                        NULL, NULL, &info, &err);
		if (meth == 0) {
			ck_assert_int_eq(st, BP_EDEGEN);
			ck_assert_ptr_nonnull(strstr(err.msg, "too little motion"));
			ck_assert_double_eq(k.par.c[0], truth.par.c[0]);
			ck_assert(isnan(info.se[0]));
		} else {
			ck_assert_int_ne(st, BP_EDEGEN);
			ck_assert_double_gt(info.se[0] / RAD, 2);
			ck_assert_double_gt(info.se[2], 2);
		}
	}
	/* No frame can be fitted: every shank marker missing. */
	for (i = 0; i < 3 * NS * 40; i++)
		Z[i] = NAN;
	ck_assert_int_eq(bp_chain_calibrate(&k, tr.x[0], NT, tr.s[0], NS, Y, Z,
	                                    40, NULL, NULL, &info, NULL),
	                 BP_EDEGEN);
	ck_assert_uint_eq(info.nfailed, 40);
	ck_assert_uint_eq(info.nframes, 0);
	ck_assert(isnan(info.cost));
	free(Y);
	free(Z);
}
END_TEST

/* ---- the trial's weights and the between-cycle standard errors ------ */

/* The noise SD of thigh marker i along femoral axis j in the tests of
 * the trial's weights: 0.3 to 2.4 mm, a weight range of 64. */
static double known_sd(int i, int j)
{
	static const double sd[6] = {0.3, 0.5, 0.8, 1.2, 1.7, 2.4};
	return sd[(5 * i + 3 * j) % 6];
}

/* A trial of n frames of the truth: every thigh marker with noise
 * N(0, known_sd(i, j)^2) along each femoral axis, every shank coordinate
 * with N(0, ssd^2). */
static void known_trial(struct bp_knee *truth, int n, double ssd,
                        unsigned long seed, double **Y, double **Z)
{
	struct bp_rng *r = bp_rng_new(seed);
	int f, i, j;
	*Y = malloc(sizeof(double) * 3 * NT * (size_t)n);
	*Z = malloc(sizeof(double) * 3 * NS * (size_t)n);
	ck_assert(*Y && *Z);
	for (f = 0; f < n; f++) {
		struct bp_pose F, T;
		double q[6], *y = *Y + 3 * NT * f, *z = *Z + 3 * NS * f;
		frame(truth, f % NFR, r, 0, &F, &T, q, y, z);
		for (i = 0; i < NT; i++) {
			double e[3], le[3];
			for (j = 0; j < 3; j++)
				e[j] = bp_rng_gauss(r, known_sd(i, j));
			bp_mat_vec(le, F.R, e);
			bp_vec_add(y + 3 * i, y + 3 * i, le);
		}
		for (i = 0; i < 3 * NS; i++)
			z[i] += bp_rng_gauss(r, ssd);
	}
	bp_rng_free(r);
}

/* Weights from the trial itself (BP_CHAIN_W_TRIAL) on a case whose
 * variances are known: each thigh coordinate's noise SD along each
 * femoral axis 0.3 to 2.4 mm, six gait cycles (660 frames), with a
 * nearly rigid shank (0.05 mm) and with a noisy one (1.5 mm, where the
 * precise thigh coordinates carry much of the fit).  Every weight found
 * is 1 / sd^2 within 30 % and within 7 % on average over the 36 (a
 * variance from 660 frames has a relative SD of 5.5 %, more where the
 * coordinate's leverage is high: 2 SDs reach 25 %), and the shank's variance is its
 * noise's within 15 %, calibrating the hinge or fitting the frames only.
 * The residuals of a fit with other weights carry the other coordinates'
 * errors into each (the hat matrix's off-diagonal terms): without their
 * correction the 0.3 mm coordinates came out at 0.65 mm after the
 * unweighted first fit (measured). */
START_TEST(test_trial_weights)
{
	static const double ssd[2] = {0.05, 1.5};
	struct bp_knee truth;
	int cs, fit;
	const int n = 6 * NFR;
	truth_knee(&truth, BP_KNEE_HINGE);
	for (cs = 0; cs < 2; cs++) {
		double *Y, *Z;
		known_trial(&truth, n, ssd[cs], 31 + (unsigned long)cs, &Y, &Z);
		for (fit = 0; fit < 2; fit++) {
			struct bp_knee k = truth;
			struct bp_chain_calib_opts o;
			struct bp_chain_calib_info info;
			double wc[3 * NT], xo[3 * NT], worst = 0, mean = 0;
			int i, j;
			bp_chain_calib_opts_default(&o);
			o.weighting = BP_CHAIN_W_TRIAL;
			o.fit_theta = fit;
			o.wc_out = wc;
			o.x_out = xo;
			ck_assert_int_eq(bp_chain_calibrate(&k, tr.x[0], NT, tr.s[0], NS,
			                                    Y, Z, (size_t)n, NULL, &o,
			                                    &info, NULL),
			                 BP_OK);
			ck_assert_int_ge(info.rounds, 1);
			for (i = 0; i < NT; i++)
				for (j = 0; j < 3; j++) {
					double sd = known_sd(i, j),
					       rel = wc[3 * i + j] * sd * sd - 1;
					if (fabs(rel) > fabs(worst))
						worst = rel;
					mean += fabs(rel) / (3 * NT);
					ck_assert_msg(fabs(rel) <= 0.3, "shank %g, fit %d: "
					              "marker %d axis %d: weight %g, "
					              "1/sd^2 %g", ssd[cs], fit, i, j,
					              wc[3 * i + j], 1 / (sd * sd));
					/* The means: noise only, so the markers
					 * hardly move (SD 2.4 / sqrt(660) = 0.09 mm). */
					ck_assert_double_le(fabs(xo[3 * i + j] - tr.x[i][j]),
					                    0.5);
				}
			ck_assert_double_le(mean, 0.07);
			ck_assert_double_eq_tol(info.shank_var / (ssd[cs] * ssd[cs]),
			                        1, 0.15);
			if (getenv("BP_VERBOSE"))
				printf("trial weights (shank %g mm, fit %d): worst "
				       "weight %+.1f %%, mean |error| %.1f %%, shank "
				       "var %.4g (%.4g), %d rounds\n", ssd[cs], fit,
				       100 * worst, 100 * mean, info.shank_var,
				       ssd[cs] * ssd[cs], info.rounds);
		}
		free(Y);
		free(Z);
	}
}
END_TEST

/* The prior (a table of variances) combined with the trial's: the true
 * table prevails (its weight near 1, the weights found within 15 % of
 * the truth), a wrong one (the rows given to other markers) gives way
 * to the trial (its weight near 0, the weights within 15 % again), and a
 * true table scaled by 3 is still taken at its pattern. */
START_TEST(test_trial_prior)
{
	struct bp_knee truth;
	double *Y, *Z, prior[3 * NT], wc[3 * NT];
	int cs, i, j;
	const int n = 6 * NFR;
	truth_knee(&truth, BP_KNEE_HINGE);
	known_trial(&truth, n, 0.05, 41, &Y, &Z);
	for (cs = 0; cs < 3; cs++) {
		struct bp_knee k = truth;
		struct bp_chain_calib_opts o;
		struct bp_chain_calib_info info;
		for (i = 0; i < NT; i++)
			for (j = 0; j < 3; j++) {
				int m = cs == 1 ? (i + 5) % NT : i;
				double sd = known_sd(m, j);
				prior[3 * i + j] = (cs == 2 ? 3 : 1) * sd * sd;
			}
		bp_chain_calib_opts_default(&o);
		o.weighting = BP_CHAIN_W_TRIAL;
		o.prior = prior;
		o.wc_out = wc;
		ck_assert_int_eq(bp_chain_calibrate(&k, tr.x[0], NT, tr.s[0], NS, Y,
		                                    Z, (size_t)n, NULL, &o, &info,
		                                    NULL),
		                 BP_OK);
		if (getenv("BP_VERBOSE"))
			printf("prior %d: its weight %.3f\n", cs, info.shrink);
		if (cs == 1)
			ck_assert_double_lt(info.shrink, 0.1);
		else
			ck_assert_double_gt(info.shrink, 0.5);
		for (i = 0; i < NT; i++)
			for (j = 0; j < 3; j++) {
				double sd = known_sd(i, j);
				ck_assert_double_eq_tol(wc[3 * i + j] * sd * sd, 1, 0.15);
			}
	}
	free(Y);
	free(Z);
}
END_TEST

/* The thigh markers y moved by displacements d (NT x 3, femur frame of
 * pose F) with noise N(0, sdt^2), the shank markers z with N(0, sds^2). */
static void displace(const struct bp_pose *F, double d[][3],
                     struct bp_rng *r, double sdt, double sds, double *y,
                     double *z)
{
	int i, j;
	for (i = 0; i < NT; i++) {
		double dl[3];
		bp_mat_vec(dl, F->R, d[i]);
		for (j = 0; j < 3; j++)
			y[3 * i + j] += dl[j] + bp_rng_gauss(r, sdt);
	}
	for (i = 0; i < 3 * NS; i++)
		z[i] += bp_rng_gauss(r, sds);
}

/* The hinge's error from the truth in the calibration's local
 * coordinates about the fitted axis (knee.h): the direction's components
 * along (e1, e2) (rad) and the true line's offset from the fitted point
 * along them (mm). */
static void local_errors(const struct bp_knee_params *fit,
                         const struct bp_knee_params *truth, double *err)
{
	double e1[3], e2[3], d[3], u[3], lam;
	bp_knee_hinge_basis(fit->u, e1, e2);
	bp_vec_copy(u, truth->u);
	if (bp_vec_dot(u, fit->u) < 0)
		bp_vec_scale(u, u, -1);
	err[0] = bp_vec_dot(u, e1);
	err[1] = bp_vec_dot(u, e2);
	/* The true line's point nearest the fitted point. */
	bp_vec_sub(d, fit->c, truth->c);
	lam = bp_vec_dot(d, u);
	bp_vec_axpy(d, truth->c, lam, u);
	bp_vec_sub(d, d, fit->c);
	err[2] = bp_vec_dot(d, e1);
	err[3] = bp_vec_dot(d, e2);
}

/* The standard errors from the variation between cycles cover the truth
 * at their nominal rate.  Eight gait cycles of a hinge knee, each with
 * its own rigid offset of the thigh cluster from the femur (rotations
 * N(0, 0.4 deg^2) and translations N(0, 0.8 mm^2) about every axis,
 * fixed within the cycle), 0.3 mm of noise: each cycle's offset biases
 * the calibrated axis its own way, so that the axis errs by far more
 * than the noise alone would make it.  Over 150 seeds, the 95 % interval
 * +-t(7) se (the jackknife over the 8 cycles has 7 degrees of freedom)
 * holds the truth in 89 to 99 % of the 600 cases (4 parameters per
 * seed; the binomial SD of 0.95 over 150 independent seeds is 1.8 %,
 * and the parameters of a seed are not independent), where the noise's
 * standard error alone holds it in fewer than 60 %. */
START_TEST(test_cycle_se)
{
	const int nc = 8, n = 8 * NFR, nseeds = 150;
	const double t7 = 2.3646;
	struct bp_knee truth;
	size_t cycles[8];
	int s, c, l, cover = 0, cover_noise = 0, total = 0;
	double *Y = malloc(sizeof(double) * 3 * NT * (size_t)n),
	       *Z = malloc(sizeof(double) * 3 * NS * (size_t)n);
	ck_assert(Y && Z);
	truth_knee(&truth, BP_KNEE_HINGE);
	for (c = 0; c < nc; c++)
		cycles[c] = (size_t)(c * NFR);
	for (s = 0; s < nseeds; s++) {
		struct bp_rng *r = bp_rng_new(1000 + (unsigned long)s);
		struct bp_knee k = truth;
		struct bp_chain_calib_opts o;
		struct bp_chain_calib_info info;
		double w[3], t[3], err[4], off[NT][3];
		int f, i, j;
		for (f = 0; f < n; f++) {
			struct bp_pose F, T;
			double q[6], *y = Y + 3 * NT * f, *z = Z + 3 * NS * f;
			if (f % NFR == 0)
				for (j = 0; j < 3; j++) {
					w[j] = bp_rng_gauss(r, 0.4 * RAD);
					t[j] = bp_rng_gauss(r, 0.8);
				}
			frame(&truth, f % NFR, r, 0, &F, &T, q, y, z);
			for (i = 0; i < NT; i++) {
				bp_vec_cross(off[i], w, tr.x[i]);
				bp_vec_add(off[i], off[i], t);
			}
			displace(&F, off, r, 0.3, 0.3, y, z);
		}
		bp_rng_free(r);
		bp_chain_calib_opts_default(&o);
		o.cycles = cycles;
		o.ncycles = (size_t)nc;
		ck_assert_int_eq(bp_chain_calibrate(&k, tr.x[0], NT, tr.s[0], NS, Y,
		                                    Z, (size_t)n, NULL, &o, &info,
		                                    NULL),
		                 BP_OK);
		ck_assert_int_eq(info.blocks, BP_CHAIN_BLOCKS_CYCLES);
		ck_assert_uint_eq(info.nblocks, (size_t)nc);
		local_errors(&k.par, &truth.par, err);
		for (l = 0; l < 4; l++) {
			cover += fabs(err[l]) <= t7 * info.se[l];
			cover_noise += fabs(err[l]) <= t7 * info.se_noise[l];
			total++;
		}
	}
	if (getenv("BP_VERBOSE"))
		printf("cycle standard errors: coverage %.3f (the noise's: "
		       "%.3f) over %d\n", (double)cover / total,
		       (double)cover_noise / total, total);
	ck_assert_double_ge((double)cover / total, 0.89);
	ck_assert_double_le((double)cover / total, 0.99);
	ck_assert_double_lt((double)cover_noise / total, 0.6);
	free(Y);
	free(Z);
}
END_TEST

/* The cycles found in the knee's flexion: eight gait cycles give seven
 * rises through the mid-range after the first, so seven blocks (the
 * ends joined); one cycle gives runs of frames. */
START_TEST(test_cycles_found)
{
	struct bp_knee truth;
	double *Y, *Z;
	int nc;
	truth_knee(&truth, BP_KNEE_HINGE);
	for (nc = 1; nc <= 8; nc += 7) {
		struct bp_knee k = truth;
		struct bp_chain_calib_info info;
		trial(&truth, nc * NFR, 0.5, 51, &Y, &Z);
		ck_assert_int_eq(bp_chain_calibrate(&k, tr.x[0], NT, tr.s[0], NS, Y,
		                                    Z, (size_t)(nc * NFR), NULL, NULL,
		                                    &info, NULL),
		                 BP_OK);
		if (nc == 8) {
			ck_assert_int_eq(info.blocks, BP_CHAIN_BLOCKS_CYCLES);
			ck_assert_uint_eq(info.nblocks, 7);
		} else {
			ck_assert_int_eq(info.blocks, BP_CHAIN_BLOCKS_SEGMENTS);
			ck_assert_uint_eq(info.nblocks, 10);
		}
		ck_assert_double_ge(info.se[0], info.se_noise[0]);
		free(Y);
		free(Z);
	}
}
END_TEST

/* The artifact model (BP_CHAIN_MODEL_ANGLES): a thigh cluster whose
 * every marker moves linearly with the knee's angle (a deformation: the
 * field's rigid part taken out, 6 mm/rad SD per coordinate, 5 mm over
 * the cycle's flexion) and with the hip's (as stagen(1)'s hip driver has
 * it, the femur's sagittal angle in the laboratory; 15 mm/rad, 5 mm over
 * the cycle), 4 cycles, 0.3 mm of noise.  Weighted and with the means
 * alone, the calibrated axis takes up what the deformation pulls it (a
 * deformation is not orthogonal to the axis' effect once the shank
 * holds the tibia); with the model the axis is found within 0.3 deg and
 * 0.5 mm, at least 3 times closer in direction, and the model's hip
 * coefficients are the truth's (less the rotation about the hinge's
 * line, which the hinge's angle takes up) within 10 % RMS.  With 3 thigh
 * markers the model is not used (too little left beside the joint's own
 * freedom). */
START_TEST(test_trial_model)
{
	const int n = 4 * NFR;
	struct bp_knee truth;
	struct bp_rng *r = bp_rng_new(61);
	double *Y = malloc(sizeof(double) * 3 * NT * (size_t)n),
	       *Z = malloc(sizeof(double) * 3 * NS * (size_t)n), b[NT][3],
	       bk[NT][3], hm = 0, qm = 0, err[2][2],
	       coef[NT * BP_CHAIN_NDRV * 3];
	int f, i, j, mo;
	ck_assert(Y && Z);
	truth_knee(&truth, BP_KNEE_HINGE);
	for (i = 0; i < NT; i++)
		for (j = 0; j < 3; j++) {
			b[i][j] = bp_rng_gauss(r, 15);
			bk[i][j] = bp_rng_gauss(r, 6);
		}
	{
		/* The knee's field less its rigid part: least squares on
		 * w x x_i + t (6 unknowns). */
		double H[36] = {0}, g[6] = {0};
		int a, c2;
		for (i = 0; i < NT; i++) {
			const double *p = tr.x[i];
			double Jr[3][6] = {{0, p[2], -p[1], 1, 0, 0},
			                   {-p[2], 0, p[0], 0, 1, 0},
			                   {p[1], -p[0], 0, 0, 0, 1}};
			for (j = 0; j < 3; j++)
				for (a = 0; a < 6; a++) {
					g[a] += Jr[j][a] * bk[i][j];
					for (c2 = 0; c2 < 6; c2++)
						H[6 * a + c2] += Jr[j][a] * Jr[j][c2];
				}
		}
		/* Gaussian elimination (H is positive definite). */
		for (a = 0; a < 6; a++)
			for (c2 = a + 1; c2 < 6; c2++) {
				double fct = H[6 * c2 + a] / H[6 * a + a];
				int e;
				for (e = a; e < 6; e++)
					H[6 * c2 + e] -= fct * H[6 * a + e];
				g[c2] -= fct * g[a];
			}
		for (a = 5; a >= 0; a--) {
			for (c2 = a + 1; c2 < 6; c2++)
				g[a] -= H[6 * a + c2] * g[c2];
			g[a] /= H[6 * a + a];
		}
		for (i = 0; i < NT; i++) {
			const double *p = tr.x[i];
			double wx[3];
			bp_vec_cross(wx, g, p);
			for (j = 0; j < 3; j++)
				bk[i][j] -= wx[j] + g[3 + j];
		}
	}
	for (f = 0; f < NFR; f++) {
		struct bp_pose F;
		double q[6];
		ct_femur(&tr, (double)f / NFR, f / 100.0, &F);
		hm += atan2(-F.R[1], F.R[4]) / NFR;
		ct_q(&tr, BP_KNEE_HINGE, (double)f / NFR, q);
		qm += q[0] / NFR;
	}
	for (f = 0; f < n; f++) {
		struct bp_pose F, T;
		double q[6], *y = Y + 3 * NT * f, *z = Z + 3 * NS * f, h,
		       d[NT][3];
		frame(&truth, f % NFR, r, 0, &F, &T, q, y, z);
		h = atan2(-F.R[1], F.R[4]) - hm;
		for (i = 0; i < NT; i++)
			for (j = 0; j < 3; j++)
				d[i][j] = b[i][j] * h + bk[i][j] * (q[0] - qm);
		displace(&F, d, r, 0.3, 0.05, y, z);
	}
	bp_rng_free(r);
	for (mo = 0; mo < 2; mo++) {
		struct bp_knee k = truth;
		struct bp_chain_calib_opts o;
		struct bp_chain_calib_info info;
		double loc[4];
		bp_chain_calib_opts_default(&o);
		o.weighting = BP_CHAIN_W_TRIAL;
		o.model = mo ? BP_CHAIN_MODEL_ANGLES : BP_CHAIN_MODEL_MEAN;
		o.coef_out = coef;
		ck_assert_int_eq(bp_chain_calibrate(&k, tr.x[0], NT, tr.s[0], NS, Y,
		                                    Z, (size_t)n, NULL, &o, &info,
		                                    NULL),
		                 BP_OK);
		axis_errors(&truth.par, &k.par, &err[mo][0], &err[mo][1]);
		local_errors(&k.par, &truth.par, loc);
		if (getenv("BP_VERBOSE"))
			printf("artifact model %d: axis %.3f deg, %.3f mm\n", mo,
			       err[mo][0], err[mo][1]);
		if (mo) {
			ck_assert_int_eq(info.sta_on[0], 1);
			ck_assert_int_eq(info.sta_on[1], 1);
		}
	}
	ck_assert_double_le(err[1][0], 0.3);
	ck_assert_double_le(err[1][1], 0.5);
	ck_assert_double_le(3 * err[1][0], err[0][0]);
	{
		/* The truth's hip field less its rotation about the hinge's
		 * line, against the model's. */
		double g[NT][3], num = 0, den = 0, a, e2 = 0, t2 = 0;
		for (i = 0; i < NT; i++) {
			double dd[3];
			bp_vec_sub(dd, tr.x[i], truth.par.c);
			bp_vec_cross(g[i], truth.par.u, dd);
			num += bp_vec_dot(b[i], g[i]);
			den += bp_vec_dot(g[i], g[i]);
		}
		a = num / den;
		for (i = 0; i < NT; i++)
			for (j = 0; j < 3; j++) {
				double tv = b[i][j] - a * g[i][j],
				       mv = coef[(i * BP_CHAIN_NDRV + 1) * 3 + j];
				e2 += (mv - tv) * (mv - tv);
				t2 += tv * tv;
			}
		if (getenv("BP_VERBOSE"))
			printf("artifact model: hip coefficients %.1f %% RMS off\n",
			       100 * sqrt(e2 / t2));
		ck_assert_double_le(sqrt(e2 / t2), 0.1);
	}
	{
		struct bp_knee k = truth;
		struct bp_chain_calib_opts o;
		struct bp_chain_calib_info info;
		double *Y3 = malloc(sizeof(double) * 9 * (size_t)n);
		ck_assert(Y3);
		for (f = 0; f < n; f++)
			memcpy(Y3 + 9 * f, Y + 3 * NT * f, 9 * sizeof(double));
		bp_chain_calib_opts_default(&o);
		o.weighting = BP_CHAIN_W_TRIAL;
		o.model = BP_CHAIN_MODEL_ANGLES;
		ck_assert_int_eq(bp_chain_calibrate(&k, tr.x[0], 3, tr.s[0], NS, Y3,
		                                    Z, (size_t)n, NULL, &o, &info,
		                                    NULL),
		                 BP_OK);
		ck_assert_int_eq(info.sta_on[0] + info.sta_on[1], 0);
		free(Y3);
	}
	free(Y);
	free(Z);
}
END_TEST

/* The subsample of a long trial: increasing, within the trial, as many
 * as bp_chain_subsample_count() says (at most max_frames), all frames
 * when the trial is short; and of 1000 gait cycles of 220 frames at
 * most 2000 frames (runs of 111, half a cycle: every 111th frame would
 * fall on 2 phases) fall on at least 150 of the 220 phases. */
START_TEST(test_subsample)
{
	unsigned char seen[220];
	size_t i, n, prev = 0, phases = 0;
	ck_assert_uint_eq(bp_chain_subsample_count(500, 2000), 500);
	ck_assert_uint_eq(bp_chain_subsample_count(500, 0), 500);
	for (i = 0; i < 500; i++)
		ck_assert_uint_eq(bp_chain_subsample(500, 2000, i), i);
	n = bp_chain_subsample_count(220000, 2000);
	ck_assert_uint_le(n, 2000);
	ck_assert_uint_ge(n, 1980);
	memset(seen, 0, sizeof seen);
	for (i = 0; i < n; i++) {
		size_t f = bp_chain_subsample(220000, 2000, i);
		ck_assert_uint_lt(f, 220000);
		if (i > 0)
			ck_assert_uint_gt(f, prev);
		prev = f;
		phases += !seen[f % 220];
		seen[f % 220] = 1;
	}
	ck_assert_uint_ge(phases, 150);
}
END_TEST

static Suite *chain_suite(void)
{
	Suite *s = suite_create("chain");
	TCase *tc = tcase_create("core");
	tcase_add_checked_fixture(tc, setup, teardown);
	tcase_set_timeout(tc, 60);
	tcase_add_test(tc, test_free_is_svd);
	tcase_add_test(tc, test_exact_recovery);
	tcase_add_test(tc, test_wrong_model);
	tcase_add_test(tc, test_residual_jacobian);
	tcase_add_test(tc, test_lab_invariance);
	tcase_add_test(tc, test_missing);
	tcase_add_test(tc, test_status);
	tcase_add_test(tc, test_shank_weight);
	tcase_add_test(tc, test_coord_weights);
	tcase_add_test(tc, test_calibrate_hinge);
	tcase_add_test(tc, test_calibrate_spherical);
	tcase_add_test(tc, test_calibrate_stiff);
	tcase_add_test(tc, test_functional);
	tcase_add_test(tc, test_calibrate_bad);
	tcase_add_test(tc, test_trial_weights);
	tcase_add_test(tc, test_trial_prior);
	tcase_add_test(tc, test_cycles_found);
	tcase_add_test(tc, test_trial_model);
	tcase_add_test(tc, test_subsample);
	suite_add_tcase(s, tc);
	/* 150 calibrations of 880 frames: minutes under the sanitizers. */
	tc = tcase_create("coverage");
	tcase_add_checked_fixture(tc, setup, teardown);
	tcase_set_timeout(tc, 900);
	tcase_add_test(tc, test_cycle_se);
	suite_add_tcase(s, tc);
	return s;
}

int main(void) { return tu_run(chain_suite()); }
