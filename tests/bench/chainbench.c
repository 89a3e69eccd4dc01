/*
 * chainbench - micro-benchmark of the joint-constrained estimator
 * (chain.h): the per-frame solve of each knee model on a simulated gait
 * trial, against the two single-segment SVD fits it replaces and against
 * the same hinge fit by GSL's gsl_multifit_nlinear (one workspace reused;
 * trust-region Levenberg-Marquardt, Cholesky, the same analytic Jacobian
 * from bp_chain_residuals()); and the calibration of a hinge axis by both
 * methods.  Built by CMake, neither installed nor a ctest test; run by
 * tools/bench.
 *
 *   chainbench [N [CASE]]   N frames (default 20000), best of 5 passes;
 *                           CASE: only that model's cases (or "calib")
 *
 * The trial: the shipped subject's 12 thigh and 4 shank markers moving
 * through gait cycles of 110 frames at 100 Hz (chaintrial.h), 1 mm of
 * Gaussian noise on every coordinate, each model fitted to a truth of its
 * own kind (the free model to the spherical truth).  Marker generation is
 * outside the timed loop, so no input or output is measured; the time is
 * the process's CPU time.  Output:
 * one "name<TAB>us_per_frame<TAB>frames_per_s<TAB>iter_per_frame" line
 * per case, then "calib.METHOD<TAB>ms<TAB>frames<TAB>iterations<TAB>
 * inner_iterations<TAB>axis_error_deg<TAB>line_error_mm" lines.
 */
#include "bonepose/bonepose.h"
#include "bonepose/chain.h"
#include "bonepose/knee.h"
#include "pose.h"

#include "chaintrial.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define NPER 110

/* The process's CPU time: the machine may be shared, and other load
 * disturbs it less than the wall clock (no I/O is timed). */
static double now(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static volatile double sink;

static struct ct_trial tr;

/* N frames of the truth with 1 mm of noise. */
static int make_trial(struct bp_knee *truth, long n, double *Y, double *Z)
{
	struct bp_rng *r = bp_rng_new(2024);
	long k;
	if (!r)
		return BP_ENOMEM;
	for (k = 0; k < n; k++) {
		struct bp_pose F, T;
		double q[BP_KNEE_MAXDOF];
		if (ct_frame(&tr, truth, k, NPER, r, 1.0, &F, &T, q,
		             Y + 3 * CT_NT * k, Z + 3 * CT_NS * k) != BP_OK) {
			bp_rng_free(r);
			return BP_EDEGEN;
		}
	}
	bp_rng_free(r);
	return BP_OK;
}

/* ---- GSL's multifit_nlinear on the same problem ----------------------- */

/* The unknowns x are an increment from a base state (F0, q0), as in
 * chain.h: F = F0 (exp([d]x), tau), q = q0 + dq.  The Jacobian given is
 * that of the local increment at the current point, exact at x = 0 and
 * off by O(|d|) elsewhere (GSL only needs it for its steps). */
struct gsl_ctx {
	struct bp_chain *c;
	const double *y, *z;
	struct bp_pose F0;
	double q0[BP_KNEE_MAXDOF];
	int nq;
	double r[3 * (CT_NT + CT_NS)], J[3 * (CT_NT + CT_NS) * 12];
};

static void ctx_state(const struct gsl_ctx *c, const gsl_vector *x,
                      struct bp_pose *F, double *q)
{
	double d[3], E[9], a, t[3], Rt[3];
	int i;
	for (i = 0; i < 3; i++) {
		d[i] = gsl_vector_get(x, (size_t)i);
		t[i] = gsl_vector_get(x, (size_t)(3 + i));
	}
	a = bp_vec_normalize(d);
	if (a > 0) {
		bp_mat_rot_axis(E, d, a);
		bp_mat_mul(F->R, c->F0.R, E);
	} else {
		*F = c->F0;
	}
	bp_mat_vec(Rt, c->F0.R, t);
	bp_vec_add(F->o, c->F0.o, Rt);
	for (i = 0; i < c->nq; i++)
		q[i] = c->q0[i] + gsl_vector_get(x, (size_t)(6 + i));
}

static int gsl_f(const gsl_vector *x, void *p, gsl_vector *f)
{
	struct gsl_ctx *c = p;
	struct bp_pose F;
	double q[BP_KNEE_MAXDOF];
	size_t i;
	ctx_state(c, x, &F, q);
	if (bp_chain_residuals(c->c, &F, q, c->y, c->z, c->r, NULL) != BP_OK)
		return GSL_EDOM;
	for (i = 0; i < f->size; i++)
		gsl_vector_set(f, i, c->r[i]);
	return GSL_SUCCESS;
}

static int gsl_df(const gsl_vector *x, void *p, gsl_matrix *J)
{
	struct gsl_ctx *c = p;
	struct bp_pose F;
	double q[BP_KNEE_MAXDOF];
	size_t i, j, n = J->size2;
	ctx_state(c, x, &F, q);
	if (bp_chain_residuals(c->c, &F, q, c->y, c->z, c->r, c->J) != BP_OK)
		return GSL_EDOM;
	for (i = 0; i < J->size1; i++)
		for (j = 0; j < n; j++)
			gsl_matrix_set(J, i, j, c->J[i * n + j]);
	return GSL_SUCCESS;
}

/* Fit every frame with GSL from the previous frame's solution; returns
 * the seconds and the iterations. */
static double run_gsl(struct bp_knee *k, const double *Y, const double *Z,
                      long n, long *iters, long *fails)
{
	const gsl_multifit_nlinear_type *T = gsl_multifit_nlinear_trust;
	gsl_multifit_nlinear_parameters par =
	    gsl_multifit_nlinear_default_parameters();
	gsl_multifit_nlinear_fdf fdf;
	gsl_multifit_nlinear_workspace *w;
	struct gsl_ctx c;
	gsl_vector *x0;
	struct bp_chain_result res;
	struct bp_chain_diag dg;
	double t0, t;
	long f;
	int np, i;
	memset(&c, 0, sizeof c);
	if (bp_chain_create(&c.c, k, tr.x[0], CT_NT, tr.s[0], CT_NS, NULL, NULL) !=
	    BP_OK)
		return NAN;
	c.nq = bp_knee_ndof(k->par.model);
	np = 6 + c.nq;
	par.trs = gsl_multifit_nlinear_trs_lm;
	par.solver = gsl_multifit_nlinear_solver_cholesky;
	par.scale = gsl_multifit_nlinear_scale_marquardt;
	fdf.f = gsl_f;
	fdf.df = gsl_df;
	fdf.fvv = NULL;
	fdf.n = 3 * (CT_NT + CT_NS);
	fdf.p = (size_t)np;
	fdf.params = &c;
	w = gsl_multifit_nlinear_alloc(T, &par, fdf.n, fdf.p);
	x0 = gsl_vector_calloc(fdf.p);
	/* The first frame's start from the estimator's own first frame. */
	bp_chain_frame(c.c, Y, Z, &res, NULL, &dg);
	c.F0 = res.femur;
	memcpy(c.q0, res.q, sizeof c.q0);
	*iters = *fails = 0;
	t0 = now();
	for (f = 0; f < n; f++) {
		int info, st;
		gsl_vector *x;
		c.y = Y + 3 * CT_NT * f;
		c.z = Z + 3 * CT_NS * f;
		gsl_vector_set_zero(x0);
		gsl_multifit_nlinear_init(x0, &fdf, w);
		/* xtol is relative to x + xtol: about 1e-12 absolute for
		 * increments near 0, like chain.h's 1e-6 mm at 500 mm. */
		st = gsl_multifit_nlinear_driver(50, 1e-6, 1e-12, 0, NULL, NULL,
		                                 &info, w);
		if (st != GSL_SUCCESS)
			(*fails)++;
		*iters += (long)gsl_multifit_nlinear_niter(w);
		x = gsl_multifit_nlinear_position(w);
		{
			struct bp_pose F;
			double q[BP_KNEE_MAXDOF];
			ctx_state(&c, x, &F, q);
			c.F0 = F;
			for (i = 0; i < c.nq; i++)
				c.q0[i] = q[i];
		}
	}
	t = now() - t0;
	sink = c.q0[0];
	gsl_vector_free(x0);
	gsl_multifit_nlinear_free(w);
	bp_chain_free(c.c);
	return t;
}

/* ---- the cases --------------------------------------------------------- */

static void line(const char *name, double t, long n, double iters)
{
	printf("%s\t%.3f\t%.0f\t%.2f\n", name, 1e6 * t / (double)n,
	       (double)n / t, iters);
}

int main(int argc, char **argv)
{
	static const enum bp_knee_model models[5] = {
	    BP_KNEE_HINGE, BP_KNEE_LINKAGE, BP_KNEE_UNIVERSAL, BP_KNEE_SPHERICAL,
	    BP_KNEE_FREE};
	long n = argc > 1 ? strtol(argv[1], NULL, 10) : 20000, f;
	const char *only = argc > 2 ? argv[2] : NULL;
	double *Y, *Z;
	struct bp_error err;
	int mi, pass;
	if (n < 1)
		n = 1;
	/* A frame GSL cannot solve is counted, not fatal. */
	gsl_set_error_handler_off();
	if (ct_load(&tr, &err) != BP_OK) {
		fprintf(stderr, "chainbench: %s\n", err.msg);
		return 1;
	}
	Y = malloc(sizeof(double) * 3 * CT_NT * (size_t)n);
	Z = malloc(sizeof(double) * 3 * CT_NS * (size_t)n);
	if (!Y || !Z)
		return 1;
	printf("case\tus_per_frame\tframes_per_s\titer_per_frame\n");
	for (mi = 0; mi < 5; mi++) {
		struct bp_knee truth, k;
		struct bp_chain *c;
		double best = INFINITY, bsvd = INFINITY;
		long iters = 0, fails = 0;
		if (only && strcmp(only, bp_knee_model_name(models[mi])) != 0)
			continue;
		ct_knee(&tr, models[mi] == BP_KNEE_FREE ? BP_KNEE_SPHERICAL
		                                        : models[mi],
		        &truth);
		ct_knee(&tr, models[mi], &k);
		if (make_trial(&truth, n, Y, Z) != BP_OK ||
		    bp_chain_create(&c, &k, tr.x[0], CT_NT, tr.s[0], CT_NS,
		                    NULL, NULL) != BP_OK)
			return 1;
		for (pass = 0; pass < 5; pass++) {
			double t0 = now(), t;
			iters = fails = 0;
			bp_chain_reset(c);
			for (f = 0; f < n; f++) {
				struct bp_chain_result res;
				struct bp_chain_diag dg;
				if (bp_chain_frame(c, Y + 3 * CT_NT * f,
				                   Z + 3 * CT_NS * f, &res, NULL,
				                   &dg) != BP_EST_OK)
					fails++;
				iters += dg.iter;
				sink = res.q[0];
			}
			t = now() - t0;
			best = fmin(best, t);
			if (mi == 0) {
				/* The baseline: the two single-segment fits. */
				t0 = now();
				for (f = 0; f < n; f++) {
					struct bp_pose P, Q;
					bp_pose_svd(&P, tr.x[0], Y + 3 * CT_NT * f, NULL,
					            CT_NT, NULL);
					bp_pose_svd(&Q, tr.s[0], Z + 3 * CT_NS * f, NULL,
					            CT_NS, NULL);
					sink = P.o[0] + Q.o[0];
				}
				bsvd = fmin(bsvd, now() - t0);
			}
		}
		if (fails)
			fprintf(stderr, "chainbench: %s: %ld failed frames\n",
			        bp_knee_model_name(models[mi]), fails);
		if (mi == 0)
			line("svd.thigh+shank", bsvd, n, 0);
		{
			char name[64];
			snprintf(name, sizeof name, "chain.%s",
			         bp_knee_model_name(models[mi]));
			line(name, best, n, (double)iters / (double)n);
		}
		if (models[mi] == BP_KNEE_HINGE && !only) {
			double bg = INFINITY;
			for (pass = 0; pass < 3; pass++)
				bg = fmin(bg, run_gsl(&k, Y, Z, n, &iters, &fails));
			if (fails)
				fprintf(stderr, "chainbench: gsl: %ld frames not "
				                "converged\n", fails);
			line("gsl.hinge", bg, n, (double)iters / (double)n);
		}
		bp_chain_free(c);
	}

	/* Calibration of the hinge axis: two and ten gait cycles, started
	 * 7 deg and 10 mm off (as check_chain). */
	if (only && strcmp(only, "calib") != 0) {
		free(Y);
		free(Z);
		ct_free(&tr);
		return 0;
	}
	printf("calib\tms\tframes\titerations\tinner_iterations\taxis_deg\t"
	       "line_mm\n");
	{
		struct bp_knee truth, start;
		double e1[3], e2[3], ax[3], R[9];
		long nf[2] = {2 * NPER, 10 * NPER};
		int ni, meth;
		ct_knee(&tr, BP_KNEE_HINGE, &truth);
		start = truth;
		bp_knee_hinge_basis(truth.par.u, e1, e2);
		bp_vec_scale(ax, e1, 0.6);
		bp_vec_axpy(ax, ax, 0.8, e2);
		bp_mat_rot_axis(R, ax, 7 * CT_RAD);
		bp_mat_vec(start.par.u, R, truth.par.u);
		bp_vec_axpy(start.par.c, truth.par.c, 8, e1);
		bp_vec_axpy(start.par.c, start.par.c, -6, e2);
		for (ni = 0; ni < 2; ni++) {
			if (nf[ni] > n) {
				free(Y);
				free(Z);
				Y = malloc(sizeof(double) * 3 * CT_NT * (size_t)nf[ni]);
				Z = malloc(sizeof(double) * 3 * CT_NS * (size_t)nf[ni]);
				if (!Y || !Z)
					return 1;
				n = nf[ni];
			}
			make_trial(&truth, nf[ni], Y, Z);
			for (meth = 0; meth < 2; meth++) {
				struct bp_chain_calib_opts o;
				struct bp_chain_calib_info info;
				struct bp_knee k = start;
				double best = INFINITY, ang, dist = 0, lam;
				for (pass = 0; pass < 3; pass++) {
					double t0 = now();
					k = start;
					bp_chain_calib_opts_default(&o);
					o.method = (enum bp_chain_calib_method)meth;
					if (bp_chain_calibrate(&k, tr.x[0], CT_NT, tr.s[0],
					                       CT_NS, Y, Z, (size_t)nf[ni],
					                       NULL, &o, &info, NULL) != BP_OK)
						fprintf(stderr, "chainbench: calibration "
						                "failed\n");
					best = fmin(best, now() - t0);
				}
				ang = acos(fmin(1, fabs(bp_vec_dot(k.par.u,
				                                   truth.par.u)))) /
				      CT_RAD;
				for (lam = -50; lam <= 50; lam += 25) {
					double p[3], d[3], x[3];
					bp_vec_axpy(p, truth.par.c, lam, truth.par.u);
					bp_vec_sub(d, p, k.par.c);
					bp_vec_cross(x, d, k.par.u);
					dist = fmax(dist, bp_vec_norm(x));
				}
				printf("calib.%s.%ld\t%.2f\t%ld\t%d\t%ld\t%.3f\t%.3f\n",
				       meth ? "nested" : "joint", nf[ni], 1e3 * best,
				       nf[ni], info.iter, info.inner, ang, dist);
			}
		}
	}
	free(Y);
	free(Z);
	ct_free(&tr);
	return 0;
}
