/*
 * check_knee.c - unit tests of the knee joint models (knee.h): J(0) = J0,
 * closed forms of the hinge and the Cardan sequence, the analytic
 * derivatives with respect to q and to the calibration parameters against
 * central finite differences (the linkage's implicit differentiation of
 * its closure included), projection round trips, the hinge's point free
 * along its axis, the linkage's tie to a static at an unknown flexion,
 * the printable parameters, and bad input.
 */
#include "bonepose/bonepose.h"
#include "bonepose/fbl.h"
#include "bonepose/knee.h"
#include "subject.h"

#include "testutil.h"

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define RAD (3.14159265358979323846 / 180.0)
#define SUBJECT BP_SRCDATADIR "/subject-male-1.8m.tsv"

/* Finite differences: step h (rad or mm) in q and theta; the central
 * difference's error is h^2/6 |J'''| (about 1e-12 here) plus rounding
 * eps |J| / h (about 1e-13 for an origin of 500 mm), so 1e-7 on rotation
 * entries (per rad) and 1e-7 (1 + |o|) on the origin (mm per rad or per
 * mm) leaves a margin of several orders and still catches any wrong
 * term (those are of order 1). */
#define FD_H 1e-5
#define FD_TOL 1e-7

static struct bp_subject subj;
static struct bp_fbl fbl;
static struct bp_pose J0;   /* the linkage at flexion 0: the static */

static const double *pt(const char *name)
{
	const struct bp_subject_point *q = bp_subject_find(&subj, name);
	ck_assert_msg(q != NULL, "no point %s", name);
	return q->p;
}

static void setup(void)
{
	struct bp_error err;
	struct bp_fbl_params par;
	ck_assert_msg(bp_subject_read(&subj, SUBJECT, &err) == BP_OK, "%s",
	              err.msg);
	bp_fbl_params_default(&par);
	ck_assert_msg(bp_fbl_init(&fbl, &par, pt("ACLF"), pt("PCLF"),
	                          pt("ACLT"), pt("PCLT"), &err) == BP_OK,
	              "%s", err.msg);
	ck_assert_int_eq(bp_fbl_solve(&fbl, 0, &J0), BP_OK);
	bp_fbl_reset(&fbl);
}

static void teardown(void)
{
	bp_subject_free(&subj);
}

/* The knee of each model: hinge about a tilted axis, centres off the
 * origin; the linkage tied to a static whose tibia is off the model's by
 * a rigid offset (so that E is not the identity). */
static void make_knee(struct bp_knee *k, enum bp_knee_model m)
{
	struct bp_knee_params p;
	if (m == BP_KNEE_LINKAGE) {
		struct bp_pose D, Js;
		bp_mat_rot_y(D.R, 2 * RAD);
		bp_vec_set(D.o, 1.0, -0.5, 0.8);
		bp_pose_compose(&Js, &J0, &D);
		ck_assert_int_eq(bp_knee_init_linkage(k, &fbl, &Js, 0, NULL, 0,
		                                      NULL, NULL),
		                 BP_OK);
		ck_assert_double_gt(bp_vec_norm(k->E.o), 1);
		return;
	}
	bp_knee_params_default(&p, m);
	bp_vec_set(p.c, 3, -12, 4);
	bp_vec_set(p.u, 0.1, -0.05, 1);
	ck_assert_int_eq(bp_knee_init(k, &p, &J0, NULL), BP_OK);
}

static void random_q(struct bp_rng *r, enum bp_knee_model m, double *q)
{
	int i, n = bp_knee_ndof(m);
	for (i = 0; i < n; i++)
		q[i] = (i < 3 ? 0.6 : 20) * (2 * bp_rng_uniform(r) - 1);
	if (m == BP_KNEE_LINKAGE)
		q[0] = (5 + 70 * bp_rng_uniform(r)) * RAD;
}

/* |dR_fd - [w]x R| and |do_fd - v| / (1 + |o|). */
static void check_deriv(const struct bp_pose *Jp, const struct bp_pose *Jm,
                        const struct bp_pose *J,
                        const struct bp_knee_deriv *d, double h,
                        const char *what, int k)
{
	double W[9] = {0, -d->w[2], d->w[1], d->w[2], 0, -d->w[0], -d->w[1],
	               d->w[0], 0},
	       WR[9];
	int i;
	bp_mat_mul(WR, W, J->R);
	for (i = 0; i < 9; i++) {
		double fd = (Jp->R[i] - Jm->R[i]) / (2 * h);
		ck_assert_msg(fabs(fd - WR[i]) <= FD_TOL,
		              "%s %d: dR[%d] %.12g vs fd %.12g", what, k, i, WR[i],
		              fd);
	}
	for (i = 0; i < 3; i++) {
		double fd = (Jp->o[i] - Jm->o[i]) / (2 * h);
		ck_assert_msg(fabs(fd - d->v[i]) <=
		                  FD_TOL * (1 + bp_vec_norm(J->o)),
		              "%s %d: do[%d] %.12g vs fd %.12g", what, k, i,
		              d->v[i], fd);
	}
}

/* J(0) = J0 for the rotation models, J(q0) = J0 for the linkage. */
START_TEST(test_static)
{
	int m;
	for (m = BP_KNEE_FREE; m <= BP_KNEE_LINKAGE; m++) {
		struct bp_knee k;
		struct bp_pose J;
		double q[BP_KNEE_MAXDOF] = {0, 0, 0, 0, 0, 0};
		int i;
		make_knee(&k, (enum bp_knee_model)m);
		q[0] = k.q0;
		ck_assert_int_eq(bp_knee_eval(&k, q, &J, NULL, NULL), BP_OK);
		for (i = 0; i < 9; i++)
			ck_assert_double_eq_tol(J.R[i], k.J0.R[i], 1e-14);
		for (i = 0; i < 3; i++)
			ck_assert_double_eq_tol(J.o[i], k.J0.o[i], 1e-12);
	}
}
END_TEST

/* Closed forms: the hinge about Z through c is a rotation about Z of the
 * static, the point c stays put; the spherical model is the Cardan
 * sequence Rz Rx Ry about c; the free model adds its translation. */
START_TEST(test_closed_forms)
{
	struct bp_knee k;
	struct bp_knee_params p;
	struct bp_pose J;
	double q[6] = {0.4, -0.2, 0.3, 5, -7, 11}, A[9], B[9], C[9], M[9],
	       R[9], ct[3], cJ[3], Ji0c[3];
	struct bp_pose J0i;
	int i, m;
	bp_knee_params_default(&p, BP_KNEE_HINGE);
	bp_vec_set(p.c, 10, -20, 5);
	ck_assert_int_eq(bp_knee_init(&k, &p, &J0, NULL), BP_OK);
	ck_assert_int_eq(bp_knee_eval(&k, q, &J, NULL, NULL), BP_OK);
	bp_mat_rot_z(A, 0.4);
	bp_mat_mul(R, A, J0.R);
	for (i = 0; i < 9; i++)
		ck_assert_double_eq_tol(J.R[i], R[i], 1e-14);
	/* The point of the tibia at c in the static stays at c. */
	bp_pose_invert(&J0i, &J0);
	bp_pose_apply(Ji0c, &J0i, p.c);
	bp_pose_apply(cJ, &J, Ji0c);
	for (i = 0; i < 3; i++)
		ck_assert_double_eq_tol(cJ[i], p.c[i], 1e-12);
	for (m = BP_KNEE_FREE; m <= BP_KNEE_SPHERICAL; m++) {
		p.model = (enum bp_knee_model)m;
		ck_assert_int_eq(bp_knee_init(&k, &p, &J0, NULL), BP_OK);
		ck_assert_int_eq(bp_knee_eval(&k, q, &J, NULL, NULL), BP_OK);
		bp_mat_rot_z(A, q[0]);
		bp_mat_rot_x(B, q[1]);
		bp_mat_mul(C, A, B);
		bp_mat_rot_y(A, q[2]);
		bp_mat_mul(M, C, A);
		bp_mat_mul(R, M, J0.R);
		for (i = 0; i < 9; i++)
			ck_assert_double_eq_tol(J.R[i], R[i], 1e-14);
		bp_pose_apply(cJ, &J, Ji0c);
		for (i = 0; i < 3; i++) {
			ct[i] = p.c[i] + (m == BP_KNEE_FREE ? q[3 + i] : 0);
			ck_assert_double_eq_tol(cJ[i], ct[i], 1e-12);
		}
	}
}
END_TEST

/* dJ/dq against central differences, every model, random q. */
START_TEST(test_deriv_q)
{
	struct bp_rng *r = bp_rng_new(11);
	int m, t;
	for (m = BP_KNEE_FREE; m <= BP_KNEE_LINKAGE; m++)
		for (t = 0; t < 20; t++) {
			struct bp_knee k;
			struct bp_pose J, Jp, Jm;
			struct bp_knee_deriv d[BP_KNEE_MAXDOF];
			double q[BP_KNEE_MAXDOF], qq[BP_KNEE_MAXDOF];
			int i, n = bp_knee_ndof((enum bp_knee_model)m);
			make_knee(&k, (enum bp_knee_model)m);
			random_q(r, (enum bp_knee_model)m, q);
			ck_assert_int_eq(bp_knee_eval(&k, q, &J, d, NULL), BP_OK);
			for (i = 0; i < n; i++) {
				memcpy(qq, q, sizeof qq);
				qq[i] = q[i] + FD_H;
				ck_assert_int_eq(bp_knee_eval(&k, qq, &Jp, NULL, NULL),
				                 BP_OK);
				qq[i] = q[i] - FD_H;
				ck_assert_int_eq(bp_knee_eval(&k, qq, &Jm, NULL, NULL),
				                 BP_OK);
				check_deriv(&Jp, &Jm, &J, &d[i], FD_H,
				            bp_knee_model_name((enum bp_knee_model)m),
				            i);
			}
		}
	bp_rng_free(r);
}
END_TEST

/* The linkage's derivative in fbl.h's own terms, at flexions over the
 * whole gait range and beyond (-10 to 120 deg), with Table 1 and with
 * other offsets. */
START_TEST(test_deriv_linkage)
{
	struct bp_fbl_params par;
	struct bp_fbl m;
	int k, f;
	for (k = 0; k < 2; k++) {
		bp_fbl_params_default(&par);
		if (k) {
			par.alpha0 = -20;
			par.theta0 = 5;
			par.l_acl = 33;
		}
		ck_assert_int_eq(bp_fbl_init(&m, &par, pt("ACLF"), pt("PCLF"),
		                             pt("ACLT"), pt("PCLT"), NULL),
		                 BP_OK);
		for (f = -10; f <= 120; f += 5) {
			struct bp_pose T, Tp, Tm;
			struct bp_knee_deriv d;
			double h = FD_H / RAD; /* deg */
			ck_assert_int_eq(bp_fbl_solve_deriv(&m, f, &T, d.w, d.v),
			                 BP_OK);
			ck_assert_int_eq(bp_fbl_solve(&m, f + h, &Tp), BP_OK);
			ck_assert_int_eq(bp_fbl_solve(&m, f - h, &Tm), BP_OK);
			check_deriv(&Tp, &Tm, &T, &d, FD_H, "fbl", f);
			/* The derivative is not trivially small: the tibia
			 * rolls back (mm per rad). */
			ck_assert_double_gt(bp_vec_norm(d.v), 1);
		}
	}
}
END_TEST

/* dJ/dtheta against central differences of bp_knee_theta_step(). */
START_TEST(test_deriv_theta)
{
	static const enum bp_knee_model models[3] = {
	    BP_KNEE_SPHERICAL, BP_KNEE_UNIVERSAL, BP_KNEE_HINGE};
	struct bp_rng *r = bp_rng_new(12);
	int mi, t;
	for (mi = 0; mi < 3; mi++)
		for (t = 0; t < 20; t++) {
			struct bp_knee k, kp, km;
			struct bp_pose J, Jp, Jm;
			struct bp_knee_deriv dq[BP_KNEE_MAXDOF],
			    dth[BP_KNEE_MAXTHETA];
			double q[BP_KNEE_MAXDOF], th[BP_KNEE_MAXTHETA];
			int i, l, n = bp_knee_ntheta(models[mi]);
			make_knee(&k, models[mi]);
			random_q(r, models[mi], q);
			ck_assert_int_eq(bp_knee_eval(&k, q, &J, dq, dth), BP_OK);
			for (l = 0; l < n; l++) {
				for (i = 0; i < n; i++)
					th[i] = i == l ? FD_H : 0;
				kp = k;
				ck_assert_int_eq(bp_knee_theta_step(&kp, th), BP_OK);
				th[l] = -FD_H;
				km = k;
				ck_assert_int_eq(bp_knee_theta_step(&km, th), BP_OK);
				ck_assert_int_eq(bp_knee_eval(&kp, q, &Jp, NULL, NULL),
				                 BP_OK);
				ck_assert_int_eq(bp_knee_eval(&km, q, &Jm, NULL, NULL),
				                 BP_OK);
				check_deriv(&Jp, &Jm, &J, &dth[l], FD_H,
				            bp_knee_model_name(models[mi]), l);
			}
		}
	bp_rng_free(r);
}
END_TEST

/* project(J(q)) = q for every model. */
START_TEST(test_project)
{
	struct bp_rng *r = bp_rng_new(13);
	int m, t;
	for (m = BP_KNEE_FREE; m <= BP_KNEE_LINKAGE; m++)
		for (t = 0; t < 50; t++) {
			struct bp_knee k;
			struct bp_pose J;
			double q[BP_KNEE_MAXDOF], qp[BP_KNEE_MAXDOF];
			int i, n = bp_knee_ndof((enum bp_knee_model)m);
			make_knee(&k, (enum bp_knee_model)m);
			random_q(r, (enum bp_knee_model)m, q);
			ck_assert_int_eq(bp_knee_eval(&k, q, &J, NULL, NULL), BP_OK);
			ck_assert_int_eq(bp_knee_project(&k, &J, qp), BP_OK);
			for (i = 0; i < n; i++)
				ck_assert_msg(fabs(qp[i] - q[i]) <= 1e-10,
				              "%s q[%d] %.15g vs %.15g",
				              bp_knee_model_name((enum bp_knee_model)m),
				              i, qp[i], q[i]);
		}
	bp_rng_free(r);
}
END_TEST

/* The hinge's point moved along the axis changes nothing. */
START_TEST(test_hinge_along_axis)
{
	struct bp_knee k1, k2;
	struct bp_knee_params p;
	struct bp_pose A, B;
	double q = 0.7;
	int i;
	bp_knee_params_default(&p, BP_KNEE_HINGE);
	bp_vec_set(p.c, 3, -12, 4);
	bp_vec_set(p.u, 0.2, -0.1, 1);
	ck_assert_int_eq(bp_knee_init(&k1, &p, &J0, NULL), BP_OK);
	bp_vec_axpy(p.c, p.c, 37.5, k1.par.u);
	ck_assert_int_eq(bp_knee_init(&k2, &p, &J0, NULL), BP_OK);
	ck_assert_int_eq(bp_knee_eval(&k1, &q, &A, NULL, NULL), BP_OK);
	ck_assert_int_eq(bp_knee_eval(&k2, &q, &B, NULL, NULL), BP_OK);
	for (i = 0; i < 9; i++)
		ck_assert_double_eq_tol(A.R[i], B.R[i], 1e-15);
	for (i = 0; i < 3; i++)
		ck_assert_double_eq_tol(A.o[i], B.o[i], 1e-11);
	/* u is normalised, and the basis is orthonormal and across u. */
	ck_assert_double_eq_tol(bp_vec_norm(k1.par.u), 1, 1e-15);
	{
		double e1[3], e2[3];
		bp_knee_hinge_basis(k1.par.u, e1, e2);
		ck_assert_double_eq_tol(bp_vec_dot(e1, k1.par.u), 0, 1e-15);
		ck_assert_double_eq_tol(bp_vec_dot(e2, k1.par.u), 0, 1e-15);
		ck_assert_double_eq_tol(bp_vec_dot(e1, e2), 0, 1e-15);
		ck_assert_double_eq_tol(bp_vec_norm(e1), 1, 1e-15);
		ck_assert_double_eq_tol(bp_vec_norm(e2), 1, 1e-15);
	}
}
END_TEST

/* A static taken at 25 deg of flexion: bp_knee_init_linkage(, NULL) finds
 * q0 = 25 deg from the shank markers and the tibia landmarks, with a
 * match of 0; the offset E is then the identity; and J(q0) = J0.  A
 * static whose tibia is off the model by a rigid offset gives the offset
 * back. */
START_TEST(test_linkage_static)
{
	static const char *const names[] = {"ASH1", "LSH1", "LSH2", "PSH1",
	                                    "MC",   "LC",   "MM",   "LM"};
	struct bp_knee k;
	struct bp_pose Js, J, D, JsD;
	double p[8][3], match, q;
	int i;
	for (i = 0; i < 8; i++)
		bp_vec_copy(p[i], pt(names[i]));
	bp_fbl_reset(&fbl);
	ck_assert_int_eq(bp_fbl_solve(&fbl, 25, &Js), BP_OK);
	bp_fbl_reset(&fbl);
	ck_assert_int_eq(bp_knee_init_linkage(&k, &fbl, &Js, NAN, p[0], 8,
	                                      &match, NULL),
	                 BP_OK);
	ck_assert_double_eq_tol(k.q0, 25 * RAD, 1e-10);
	ck_assert_double_le(match, 1e-9);
	for (i = 0; i < 9; i++)
		ck_assert_double_eq_tol(k.E.R[i], i % 4 == 0 ? 1 : 0, 1e-10);
	ck_assert_double_le(bp_vec_norm(k.E.o), 1e-8);
	q = k.q0;
	ck_assert_int_eq(bp_knee_eval(&k, &q, &J, NULL, NULL), BP_OK);
	for (i = 0; i < 3; i++)
		ck_assert_double_eq_tol(J.o[i], Js.o[i], 1e-9);
	/* A small rigid offset of the static tibia: q0 near 25 deg, the
	 * offset carried exactly at q0. */
	bp_mat_rot_y(D.R, 2 * RAD);
	bp_vec_set(D.o, 1.0, -0.5, 0.8);
	bp_pose_compose(&JsD, &Js, &D);
	ck_assert_int_eq(bp_knee_init_linkage(&k, &fbl, &JsD, NAN, p[0], 8,
	                                      &match, NULL),
	                 BP_OK);
	ck_assert_double_lt(fabs(k.q0 - 25 * RAD), 3 * RAD);
	ck_assert_double_gt(match, 0.1);
	q = k.q0;
	ck_assert_int_eq(bp_knee_eval(&k, &q, &J, NULL, NULL), BP_OK);
	for (i = 0; i < 9; i++)
		ck_assert_double_eq_tol(J.R[i], JsD.R[i], 1e-12);
	for (i = 0; i < 3; i++)
		ck_assert_double_eq_tol(J.o[i], JsD.o[i], 1e-9);
}
END_TEST

/* The static's parameters from the epicondyles: the midpoint, the unit
 * direction from ME to LE signed to the right, whichever way they lie. */
START_TEST(test_epicondyles)
{
	struct bp_knee_params p;
	const double le[3] = {3, 4, 50}, me[3] = {1, 2, -50};
	const double s = 1 / sqrt(4 + 4 + 10000.0);
	ck_assert_int_eq(bp_knee_params_epicondyles(&p, BP_KNEE_HINGE, le, me),
	                 BP_OK);
	ck_assert_int_eq(p.model, BP_KNEE_HINGE);
	ck_assert(p.c[0] == 2 && p.c[1] == 3 && p.c[2] == 0);
	ck_assert_double_eq_tol(p.u[0], 2 * s, 1e-15);
	ck_assert_double_eq_tol(p.u[1], 2 * s, 1e-15);
	ck_assert_double_eq_tol(p.u[2], 100 * s, 1e-15);
	/* a left leg's lateral epicondyle is at -Z: u still points right */
	ck_assert_int_eq(bp_knee_params_epicondyles(&p, BP_KNEE_SPHERICAL, me,
	                                            le), BP_OK);
	ck_assert_int_eq(p.model, BP_KNEE_SPHERICAL);
	ck_assert(p.c[0] == 2 && p.c[1] == 3 && p.c[2] == 0);
	ck_assert_double_eq_tol(p.u[2], 100 * s, 1e-15);
	ck_assert_int_eq(bp_knee_params_epicondyles(&p, BP_KNEE_HINGE, le, le),
	                 BP_EDEGEN);
}
END_TEST

START_TEST(test_params)
{
	struct bp_knee_params p;
	enum bp_knee_model m;
	size_t i;
	char up[16];
	for (i = 0; i <= BP_KNEE_LINKAGE; i++) {
		const char *nm = bp_knee_model_name((enum bp_knee_model)i);
		size_t j;
		ck_assert_ptr_nonnull(nm);
		for (j = 0; nm[j] && j + 1 < sizeof up; j++)
			up[j] = (char)(nm[j] - 'a' + 'A');
		up[j] = 0;
		ck_assert_int_eq(bp_knee_model_parse(up, &m), BP_OK);
		ck_assert_int_eq(m, (int)i);
	}
	ck_assert_int_eq(bp_knee_model_parse("ball", &m), BP_EINVAL);
	ck_assert_ptr_null(bp_knee_model_name((enum bp_knee_model)99));
	bp_knee_params_default(&p, BP_KNEE_HINGE);
	ck_assert_uint_eq(bp_knee_params_count(&p), 6);
	for (i = 0; i < 6; i++)
		ck_assert_int_eq(bp_knee_params_set(&p, bp_knee_params_name(&p, i),
		                                    (double)i + 0.5),
		                 BP_OK);
	ck_assert_double_eq(p.c[1], 1.5);
	ck_assert_double_eq(p.u[2], 5.5);
	ck_assert_double_eq(bp_knee_params_value(&p, 4), 4.5);
	ck_assert(isnan(bp_knee_params_value(&p, 6)));
	ck_assert_ptr_null(bp_knee_params_name(&p, 6));
	ck_assert_int_eq(bp_knee_params_set(&p, "CX", -1), BP_OK);
	ck_assert_double_eq(p.c[0], -1);
	p.model = BP_KNEE_SPHERICAL;
	ck_assert_uint_eq(bp_knee_params_count(&p), 3);
	ck_assert_int_eq(bp_knee_params_set(&p, "ux", 1), BP_EINVAL);
	p.model = BP_KNEE_LINKAGE;
	ck_assert_uint_eq(bp_knee_params_count(&p), 0);
	ck_assert_int_eq(bp_knee_ndof(BP_KNEE_UNIVERSAL), 2);
	ck_assert_int_eq(bp_knee_ntheta(BP_KNEE_HINGE), 4);
	ck_assert_int_eq(bp_knee_ntheta(BP_KNEE_LINKAGE), 0);
}
END_TEST

START_TEST(test_bad_input)
{
	struct bp_knee k, kl;
	struct bp_knee_params p;
	struct bp_pose J, Jbad = J0;
	struct bp_knee_deriv d[1];
	double q = NAN, qs[6], th[4] = {0, 0, 0, 0}, pts[3] = {0, -100, 0};
	struct bp_error err;
	bp_knee_params_default(&p, BP_KNEE_HINGE);
	bp_vec_set(p.u, 0, 0, 0);
	ck_assert_int_eq(bp_knee_init(&k, &p, &J0, &err), BP_EINVAL);
	ck_assert_str_eq(err.msg,
	                 "the hinge's axis direction is null or not finite");
	bp_vec_set(p.u, 0, 0, 1);
	p.c[1] = NAN;
	ck_assert_int_eq(bp_knee_init(&k, &p, &J0, NULL), BP_EINVAL);
	p.c[1] = 0;
	Jbad.R[0] = 2;
	ck_assert_int_eq(bp_knee_init(&k, &p, &Jbad, NULL), BP_EINVAL);
	p.model = BP_KNEE_LINKAGE;
	ck_assert_int_eq(bp_knee_init(&k, &p, &J0, NULL), BP_EINVAL);
	p.model = BP_KNEE_HINGE;
	ck_assert_int_eq(bp_knee_init(&k, &p, &J0, NULL), BP_OK);
	/* NaN q: EINVAL and NaN outputs. */
	ck_assert_int_eq(bp_knee_eval(&k, &q, &J, d, NULL), BP_EINVAL);
	ck_assert(isnan(J.o[0]) && isnan(J.R[4]) && isnan(d[0].w[0]));
	ck_assert_int_eq(bp_knee_project(&k, &Jbad, qs), BP_OK);
	Jbad.o[2] = NAN;
	ck_assert_int_eq(bp_knee_project(&k, &Jbad, qs), BP_EINVAL);
	ck_assert(isnan(qs[0]));
	/* Not calibratable; a non-finite step. */
	th[0] = NAN;
	ck_assert_int_eq(bp_knee_theta_step(&k, th), BP_EINVAL);
	ck_assert_int_eq(bp_knee_init_linkage(&kl, &fbl, &J0, 0, NULL, 0, NULL, NULL),
	                 BP_OK);
	th[0] = 0;
	ck_assert_int_eq(bp_knee_theta_step(&kl, th), BP_EINVAL);
	/* The linkage does not close at 170 deg (past its crossed branch):
	 * EDEGEN and NaN. */
	q = 400 * RAD;
	{
		double ta[2][2];
		int phys[2], flex;
		/* Find a flexion where the circles do not meet, if any. */
		for (flex = 100; flex < 360; flex++)
			if (bp_fbl_roots(&fbl, flex, ta, phys) == 0)
				break;
		if (flex < 360) {
			q = flex * RAD;
			ck_assert_int_eq(bp_knee_eval(&kl, &q, &J, d, NULL),
			                 BP_EDEGEN);
			ck_assert(isnan(J.o[1]) && isnan(d[0].v[0]));
		}
	}
	/* The linkage's q0 unknown without points; infinite q0. */
	ck_assert_int_eq(bp_knee_init_linkage(&kl, &fbl, &J0, NAN, NULL, 0,
	                                      NULL, NULL),
	                 BP_EINVAL);
	ck_assert_int_eq(bp_knee_init_linkage(&kl, &fbl, &J0, INFINITY, pts, 1,
	                                      NULL, NULL),
	                 BP_EINVAL);
	pts[0] = NAN;
	ck_assert_int_eq(bp_knee_init_linkage(&kl, &fbl, &J0, NAN, pts, 1,
	                                      NULL, NULL),
	                 BP_EINVAL);
}
END_TEST

static Suite *knee_suite(void)
{
	Suite *s = suite_create("knee");
	TCase *tc = tcase_create("core");
	tcase_add_checked_fixture(tc, setup, teardown);
	tcase_add_test(tc, test_static);
	tcase_add_test(tc, test_closed_forms);
	tcase_add_test(tc, test_deriv_q);
	tcase_add_test(tc, test_deriv_linkage);
	tcase_add_test(tc, test_deriv_theta);
	tcase_add_test(tc, test_project);
	tcase_add_test(tc, test_hinge_along_axis);
	tcase_add_test(tc, test_linkage_static);
	tcase_add_test(tc, test_epicondyles);
	tcase_add_test(tc, test_params);
	tcase_add_test(tc, test_bad_input);
	suite_add_tcase(s, tc);
	return s;
}

int main(void) { return tu_run(knee_suite()); }
