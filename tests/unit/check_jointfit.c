/*
 * check_jointfit.c - unit tests of jointfit.h: joint centres and axes
 * fitted to marker trajectories and carried into other frames.
 *
 * Truth is built by hand: a pelvis cluster moving in the laboratory, a
 * thigh cluster turning about a known hip centre fixed in the pelvis, a
 * shank cluster turning about a known knee axis fixed in the thigh.  The
 * estimates, carried into every frame by the markers, are compared with
 * the true centre and axis in the laboratory: exactly without noise
 * (1e-6 mm), within 1 mm and 1 deg under 1 mm noise at 30 deg of motion;
 * a rigid change of the laboratory moves them alike; a missing marker,
 * a missing cluster, too little motion, a motion about two axes and a
 * cluster never complete are each met as jointfit.h says, with the
 * message it promises.
 */
#include "bonepose/bonepose.h"
#include "jointfit.h"
#include "testutil.h"

#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define DEG (PI / 180)
#define NF 400

/* The pelvis's markers in its frame (mm) and the right hip centre. */
static const double PEL[4][3] = {
	{0, 0, -120}, {0, 0, 120}, {-160, 30, -45}, {-160, 30, 45}};
static const double HJC[3] = {-50, -80, 85};
/* The thigh's markers in a frame at the hip centre (the femur upright). */
static const double THI[4][3] = {
	{60, -150, 40}, {20, -250, 80}, {-30, -200, 75}, {40, -330, 60}};
/* The knee: centre and axis in the thigh's frame (origin at the hip). */
static const double KNEE[3] = {5, -420, 10};
static double KAXIS[3];        /* unit, nearly along +z: lateral, right */
/* The shank's markers in a frame at the knee centre. */
static const double SHA[4][3] = {
	{50, -120, 45}, {0, -200, 60}, {-40, -150, 50}, {30, -300, 40}};

static struct bp_rng *rng;

static void setup(void)
{
	rng = bp_rng_new(15);
	bp_vec_set(KAXIS, 0.05, -0.08, 1);
	bp_vec_normalize(KAXIS);
}

static void teardown(void) { bp_rng_free(rng); }

/* The pelvis's pose in frame k: walking along x, swaying a little. */
static void pelvis_pose(struct bp_pose *P, size_t k)
{
	double t = (double)k / NF, ax[3] = {0.3, 1, 0.2};
	bp_vec_normalize(ax);
	bp_mat_rot_axis(P->R, ax, 5 * DEG * sin(2 * PI * 3 * t));
	bp_vec_set(P->o, 1500 * t, 900 + 20 * sin(2 * PI * 6 * t),
	           10 * cos(2 * PI * 3 * t));
}

/* The thigh in the pelvis: flexion (about z) and abduction (about x),
 * each sinusoidal over range (peak to peak, rad) at its own frequency,
 * with a 5 deg axial rotation. */
static void thigh_in_pelvis(double R[9], size_t k, double range)
{
	double t = (double)k / NF, A[9], B[9], C[9], D[9];
	bp_mat_rot_z(A, 0.5 * range * sin(2 * PI * 2 * t));
	bp_mat_rot_x(B, 0.5 * range * sin(2 * PI * 3 * t + 1));
	bp_mat_rot_y(C, 5 * DEG * sin(2 * PI * 5 * t));
	bp_mat_mul(D, A, B);
	bp_mat_mul(R, D, C);
}

/* The thigh's pose (frame at the hip centre) in the laboratory. */
static void thigh_pose(struct bp_pose *T, size_t k, double range)
{
	struct bp_pose P, Q;
	pelvis_pose(&P, k);
	thigh_in_pelvis(Q.R, k, range);
	bp_vec_copy(Q.o, HJC);
	bp_pose_compose(T, &P, &Q);
}

/* The shank's pose: flexion about the knee axis, 0 to range. */
static void shank_pose(struct bp_pose *S, size_t k, double range,
                       double second)
{
	struct bp_pose T, Q;
	double t = (double)k / NF, A[9], B[9];
	thigh_pose(&T, k, 30 * DEG);
	bp_mat_rot_axis(A, KAXIS, -0.5 * range * (1 - cos(2 * PI * 2 * t)));
	/* A second rotation (about the shank's long axis) when asked. */
	bp_mat_rot_y(B, 0.5 * second * sin(2 * PI * 3 * t));
	bp_mat_mul(Q.R, A, B);
	bp_vec_copy(Q.o, KNEE);
	bp_pose_compose(S, &T, &Q);
}

/* m markers q (local) carried by P into x (frame k), with noise sd. */
static void place(double *x, size_t k, const struct bp_pose *P,
                  const double (*q)[3], size_t m, double sd)
{
	tu_move(rng, x + 3 * k * m, P, &q[0][0], m, sd);
}

struct trial {
	double pel[NF * 12], thi[NF * 12], sha[NF * 12], hjc[NF * 3];
};

/* A hip and knee trial of the given ranges (rad) and noise (mm). */
static void make_trial(struct trial *tr, double hip_range, double knee_range,
                       double second, double sd)
{
	size_t k;
	for (k = 0; k < NF; k++) {
		struct bp_pose P, T, S;
		pelvis_pose(&P, k);
		thigh_pose(&T, k, hip_range);
		shank_pose(&S, k, knee_range, second);
		place(tr->pel, k, &P, PEL, 4, sd);
		place(tr->thi, k, &T, THI, 4, sd);
		place(tr->sha, k, &S, SHA, 4, sd);
		bp_pose_apply(tr->hjc + 3 * k, &P, HJC);
	}
}

/* The true knee centre of frame k: the point of the axis nearest the hip
 * centre (the foot of the perpendicular), and the lab axis. */
static void knee_truth(double c[3], double a[3], size_t k)
{
	struct bp_pose T;
	double d[3], f[3];
	thigh_pose(&T, k, 30 * DEG);
	bp_vec_scale(d, KNEE, -1); /* the hip (thigh origin) minus the knee */
	bp_vec_axpy(f, KNEE, bp_vec_dot(d, KAXIS), KAXIS);
	bp_pose_apply(c, &T, f);
	bp_mat_vec(a, T.R, KAXIS);
}

static double angle(const double a[3], const double b[3])
{
	double c[3];
	bp_vec_cross(c, a, b);
	return atan2(bp_vec_norm(c), bp_vec_dot(a, b));
}

/* The largest distance over the frames between the centre carried by f
 * and the true hip centre. */
static double hip_error(const struct bp_jfit *f, const struct trial *tr)
{
	double e = 0;
	size_t k;
	for (k = 0; k < NF; k++) {
		struct bp_jfit_frame out;
		ck_assert_int_eq(bp_jfit_frame(&out, f, tr->pel + 12 * k,
		                               tr->thi + 12 * k), 2);
		e = fmax(e, bp_vec_dist(out.centre, tr->hjc + 3 * k));
	}
	return e;
}

static void hip_opts(struct bp_jfit_opts *o)
{
	bp_jfit_opts_default(o);
	o->name1 = "pelvis";
	o->name2 = "thigh";
}

static void knee_opts(struct bp_jfit_opts *o, const struct trial *tr)
{
	bp_jfit_opts_default(o);
	o->name1 = "thigh";
	o->name2 = "shank";
	o->ref_point = tr->hjc;
	o->f.side = BP_RIGHT;
}

START_TEST(test_cluster)
{
	struct bp_jfit_cluster c;
	struct bp_error err;
	struct bp_pose P, T;
	double x[3 * 12], y[12], loc[3], p[9], e[3];
	size_t k, used;
	/* Frame 0 lacks a marker: the reference is frame 1. */
	for (k = 0; k < 3; k++) {
		pelvis_pose(&P, k * 50);
		tu_move(rng, x + 12 * k, &P, &PEL[0][0], 4, 0);
	}
	x[4] = NAN;
	ck_assert_int_eq(bp_jfit_cluster_init(&c, x, 3, 4, "pelvis", &err),
	                 BP_OK);
	ck_assert_uint_eq(c.ref_frame, 1);
	ck_assert(memcmp(c.ref, x + 12, sizeof y) == 0);
	/* The pose of frame 2 moves frame 1's markers onto frame 2's. */
	ck_assert_int_eq(bp_jfit_cluster_pose(&T, &c, x + 24), BP_OK);
	for (k = 0; k < 4; k++) {
		bp_pose_apply(e, &T, c.ref + 3 * k);
		ck_assert_double_le(bp_vec_dist(e, x + 24 + 3 * k), 1e-9);
	}
	/* A point fixed in the pelvis sits at one place in its frame. */
	for (k = 0; k < 3; k++) {
		pelvis_pose(&P, k * 50);
		bp_pose_apply(p + 3 * k, &P, HJC);
	}
	ck_assert_int_eq(bp_jfit_local_mean(loc, &c, x, p, 3, &used), BP_OK);
	ck_assert_uint_eq(used, 3);
	ck_assert_double_le(bp_vec_dist(loc, p + 3), 1e-9);
	/* Two markers: no pose, NaN. */
	memcpy(y, x + 24, sizeof y);
	y[0] = y[3] = NAN;
	ck_assert_int_eq(bp_jfit_cluster_pose(&T, &c, y), BP_EDEGEN);
	ck_assert(isnan(T.o[0]) && isnan(T.R[4]));
	bp_jfit_cluster_free(&c);
	/* Never complete, collinear, too few markers. */
	x[16] = x[28] = NAN;
	ck_assert_int_eq(bp_jfit_cluster_init(&c, x, 3, 4, "pelvis", &err),
	                 BP_EDEGEN);
	ck_assert_ptr_null(c.ref);
	ck_assert_msg(strstr(err.msg, "the pelvis cluster (4 markers) is never "
	                     "complete in the trial") != NULL, "%s", err.msg);
	for (k = 0; k < 4; k++)
		bp_vec_set(y + 3 * k, 10.0 * (double)k, 2.0 * (double)k, 0);
	ck_assert_int_eq(bp_jfit_cluster_init(&c, y, 1, 4, "thigh", &err),
	                 BP_EDEGEN);
	ck_assert_msg(strstr(err.msg, "collinear") != NULL, "%s", err.msg);
	ck_assert_int_eq(bp_jfit_cluster_init(&c, y, 1, 2, "thigh", &err),
	                 BP_EINVAL);
	ck_assert_int_eq(bp_jfit_cluster_init(&c, y, 0, 4, "thigh", NULL),
	                 BP_EINVAL);
}
END_TEST

START_TEST(test_score_exact)
{
	static struct trial tr;
	struct bp_jfit f;
	struct bp_jfit_opts o;
	struct bp_error err;
	make_trial(&tr, 30 * DEG, 60 * DEG, 0, 0);
	hip_opts(&o);
	ck_assert_int_eq(bp_jfit_run(&f, BP_JFIT_SCORE, tr.pel, 4, tr.thi, 4, NF,
	                             &o, &err), BP_OK);
	ck_assert_double_le(hip_error(&f, &tr), 1e-6);
	ck_assert_double_le(f.rms, 1e-6);
	ck_assert_uint_eq(f.nused, NF);
	/* Both motions swing over 30 deg: the two largest ranges. */
	ck_assert_double_eq_tol(f.rom.range[0] / DEG, 30, 3);
	ck_assert_double_eq_tol(f.rom.range[1] / DEG, 30, 3);
	ck_assert(isnan(f.axis1[0]) && isnan(f.ratio));
	bp_jfit_free(&f);
}
END_TEST

START_TEST(test_sphere_exact)
{
	static struct trial tr;
	struct bp_jfit f;
	struct bp_jfit_opts o;
	struct bp_error err;
	make_trial(&tr, 30 * DEG, 60 * DEG, 0, 0);
	hip_opts(&o);
	ck_assert_int_eq(bp_jfit_run(&f, BP_JFIT_SPHERE, tr.pel, 4, tr.thi, 4,
	                             NF, &o, &err), BP_OK);
	ck_assert_double_le(hip_error(&f, &tr), 1e-6);
	bp_jfit_free(&f);
}
END_TEST

/* 1 mm noise on every coordinate, 30 deg of motion: the centre carried
 * into the frames is within 1 mm of the truth on average (the fit's
 * error), and scatters about it by the poses' noise, for both methods. */
START_TEST(test_hip_noise)
{
	static struct trial tr;
	struct bp_jfit f;
	struct bp_jfit_opts o;
	struct bp_error err;
	int m, rep;
	hip_opts(&o);
	for (rep = 0; rep < 3; rep++) {
		make_trial(&tr, 30 * DEG, 60 * DEG, 0, 1);
		for (m = BP_JFIT_SPHERE; m <= BP_JFIT_SCORE; m++) {
			double bias[3] = {0, 0, 0}, ss = 0;
			size_t k;
			ck_assert_int_eq(bp_jfit_run(&f, (enum bp_jfit_method)m,
			                             tr.pel, 4, tr.thi, 4, NF, &o,
			                             &err), BP_OK);
			for (k = 0; k < NF; k++) {
				struct bp_jfit_frame out;
				double d[3];
				bp_jfit_frame(&out, &f, tr.pel + 12 * k,
				              tr.thi + 12 * k);
				bp_vec_sub(d, out.centre, tr.hjc + 3 * k);
				bp_vec_axpy(bias, bias, 1.0 / NF, d);
				ss += bp_vec_dot(d, d);
			}
			ck_assert_msg(bp_vec_norm(bias) < 1.0, "%s: %g mm",
			              bp_jfit_method_name((enum bp_jfit_method)m),
			              bp_vec_norm(bias));
			ck_assert_double_lt(sqrt(ss / NF), 2.0);
			/* The distance between the two segments' centres (SCoRE) or the
			 * sphere residual: the noise, about 3 and 1.2 mm here. */
			ck_assert_double_lt(f.rms, m == BP_JFIT_SCORE ? 4.0 : 2.0);
			bp_jfit_free(&f);
		}
	}
}
END_TEST

/* SARA on the knee: the axis within 1e-9 (exact) and 1 deg (1 mm
 * noise), the centre the foot of the hip's perpendicular, the lateral
 * points to the right.  The noisy fit is carried by the noise-free
 * markers, so that what is measured is the fit's error, not the noise of
 * each frame's pose. */
START_TEST(test_sara)
{
	static struct trial tr, tc;
	struct bp_jfit f;
	struct bp_jfit_opts o;
	struct bp_error err;
	int noisy;
	make_trial(&tc, 30 * DEG, 60 * DEG, 0, 0);
	for (noisy = 0; noisy < 2; noisy++) {
		double emax = 0, amax = 0;
		size_t k;
		make_trial(&tr, 30 * DEG, 60 * DEG, 0, noisy);
		knee_opts(&o, &tr);
		ck_assert_int_eq(bp_jfit_run(&f, BP_JFIT_SARA, tr.thi, 4, tr.sha,
		                             4, NF, &o, &err), BP_OK);
		ck_assert_double_gt(f.lateral_cos, 0.9);
		for (k = 0; k < NF; k++) {
			struct bp_jfit_frame out;
			double c[3], a[3], u[3], v[3], m1[3], m2[3];
			knee_truth(c, a, k);
			ck_assert_int_eq(bp_jfit_frame(&out, &f, tc.thi + 12 * k,
			                               tc.sha + 12 * k), 2);
			bp_vec_sub(u, out.lat1, out.med1);
			bp_vec_sub(v, out.lat2, out.med2);
			amax = fmax(amax, fmax(angle(u, a), angle(v, a)));
			bp_vec_add(m1, out.lat1, out.med1);
			bp_vec_scale(m1, m1, 0.5);
			bp_vec_add(m2, out.lat2, out.med2);
			bp_vec_scale(m2, m2, 0.5);
			emax = fmax(emax, fmax(bp_vec_dist(m1, c),
			                       bp_vec_dist(m2, c)));
			/* The lateral points are 40 mm from the centre. */
			ck_assert_double_eq_tol(bp_vec_dist(out.lat1, m1), 40, 1e-9);
		}
		if (!noisy) {
			ck_assert_double_le(amax, 1e-9);
			ck_assert_double_le(emax, 1e-6);
		} else {
			ck_assert_msg(amax <= 1 * DEG, "%g deg", amax / DEG);
			ck_assert_msg(emax <= 2, "%g mm", emax);
		}
		bp_jfit_free(&f);
	}
	/* A left knee: the same axis, lateral now to the left. */
	make_trial(&tr, 30 * DEG, 60 * DEG, 0, 0);
	knee_opts(&o, &tr);
	o.f.side = BP_LEFT;
	ck_assert_int_eq(bp_jfit_run(&f, BP_JFIT_SARA, tr.thi, 4, tr.sha, 4, NF,
	                             &o, &err), BP_OK);
	{
		struct bp_jfit_frame out;
		double c[3], a[3], u[3];
		knee_truth(c, a, 0);
		bp_jfit_frame(&out, &f, tr.thi, tr.sha);
		bp_vec_sub(u, out.lat1, out.med1);
		ck_assert_double_le(fabs(angle(u, a) - PI), 1e-6);
	}
	bp_jfit_free(&f);
}
END_TEST

/* The helpers of the programs' fits: a point's trajectory out of a
 * cluster's array, the centre in every frame, the subject's right, a
 * point carried medially along the axis, the distance of two points. */
START_TEST(test_helpers)
{
	static struct trial tr;
	static double p[NF * 3], c[NF * 3];
	struct bp_jfit f;
	struct bp_jfit_opts o;
	struct bp_error err;
	double right[3], loc[3];
	const double pel[3 * 6] = {0, 0, 0, 3, 0, 4, 1, 1, 1, 7, 1, 9,
	                           NAN, 0, 0, 1, 1, 1};
	size_t k;
	make_trial(&tr, 30 * DEG, 60 * DEG, 0, 0);
	bp_jfit_point(p, tr.sha, 4, 2, NF);
	for (k = 0; k < NF; k++)
		ck_assert(memcmp(p + 3 * k, tr.sha + 12 * k + 6, 3 * sizeof *p) ==
		          0);
	/* the centre of each frame, NaN where neither cluster is seen */
	knee_opts(&o, &tr);
	ck_assert_int_eq(bp_jfit_run(&f, BP_JFIT_SARA, tr.thi, 4, tr.sha, 4, NF,
	                             &o, &err), BP_OK);
	for (k = 0; k < 12; k++)
		tr.thi[12 * 5 + k] = tr.sha[12 * 5 + k] = NAN;
	bp_jfit_centres(c, &f, tr.thi, tr.sha, NF);
	for (k = 0; k < NF; k++) {
		struct bp_jfit_frame fr;
		double tc[3], ta[3];
		bp_jfit_frame(&fr, &f, tr.thi + 12 * k, tr.sha + 12 * k);
		ck_assert(memcmp(c + 3 * k, fr.centre, sizeof fr.centre) == 0);
		if (k == 5)
			continue;
		knee_truth(tc, ta, k);
		ck_assert_double_le(bp_vec_dist(c + 3 * k, tc), 1e-6);
	}
	ck_assert(isnan(c[15]) && isnan(c[16]) && isnan(c[17]));
	/* shank marker 2 carried 25 mm medially: 25 mm from the marker,
	 * along the axis */
	ck_assert_int_eq(bp_jfit_medial_point(loc, &f, tr.sha, p, NF, 25),
	                 BP_OK);
	for (k = 0; k < NF; k += 7) {
		struct bp_pose P;
		double q[3], d[3], ax[3];
		if (k == 5)
			continue;
		ck_assert_int_eq(bp_jfit_cluster_pose(&P, &f.c2, tr.sha + 12 * k),
		                 BP_OK);
		bp_pose_apply(q, &P, loc);
		bp_mat_vec(ax, P.R, f.axis2);
		bp_vec_sub(d, p + 3 * k, q);
		ck_assert_double_eq_tol(bp_vec_dist(q, p + 3 * k), 25, 1e-9);
		ck_assert_double_eq_tol(bp_vec_dot(d, ax), 25, 1e-9);
	}
	for (k = 0; k < 3 * NF; k++)
		p[k] = NAN;
	ck_assert_int_eq(bp_jfit_medial_point(loc, &f, tr.sha, p, NF, 25),
	                 BP_EDEGEN);
	bp_jfit_free(&f);
	/* the right: LASI to RASI, (3, 0, 4) / 5 twice, a frame without
	 * LASI left out; +Z without a pelvis or when never seen */
	ck_assert_int_eq(bp_jfit_subject_right(right, pel, 2, 3), BP_OK);
	ck_assert_double_eq_tol(right[0], 0.6, 1e-15);
	ck_assert_double_eq_tol(right[1], 0, 1e-15);
	ck_assert_double_eq_tol(right[2], 0.8, 1e-15);
	ck_assert_int_eq(bp_jfit_subject_right(right, pel, 0, 3), BP_OK);
	ck_assert(right[0] == 0 && right[1] == 0 && right[2] == 1);
	ck_assert_int_eq(bp_jfit_subject_right(right, pel + 12, 2, 1), BP_OK);
	ck_assert(right[0] == 0 && right[1] == 0 && right[2] == 1);
	/* from LASI to RASI: 5 and 10 mm, the third frame left out */
	{
		double d;
		size_t used;
		ck_assert_int_eq(bp_jfit_points_distance(&d, pel, 2, 0, 1, 3,
		                                         &used), BP_OK);
		ck_assert_uint_eq(used, 2);
		ck_assert_double_eq_tol(d, 7.5, 1e-15);
		ck_assert_int_eq(bp_jfit_points_distance(&d, pel + 12, 2, 0, 1, 1,
		                                         &used), BP_EDEGEN);
		ck_assert(isnan(d) && used == 0);
	}
}
END_TEST

/* A rigid change of the laboratory carries every estimate with it. */
START_TEST(test_invariance)
{
	static struct trial tr, tg;
	struct bp_jfit f, g;
	struct bp_jfit_opts o;
	struct bp_pose G;
	double ax[3] = {1, -2, 0.5}, *arr[4], *brr[4];
	size_t k, i, a;
	make_trial(&tr, 30 * DEG, 60 * DEG, 0, 1);
	bp_vec_normalize(ax);
	bp_mat_rot_axis(G.R, ax, 2.0);
	bp_vec_set(G.o, -3000, 200, 4000);
	arr[0] = tr.pel; arr[1] = tr.thi; arr[2] = tr.sha; arr[3] = tr.hjc;
	brr[0] = tg.pel; brr[1] = tg.thi; brr[2] = tg.sha; brr[3] = tg.hjc;
	for (a = 0; a < 4; a++)
		for (k = 0; k < NF * (a == 3 ? 1 : 4); k++)
			bp_pose_apply(brr[a] + 3 * k, &G, arr[a] + 3 * k);
	hip_opts(&o);
	ck_assert_int_eq(bp_jfit_run(&f, BP_JFIT_SCORE, tr.pel, 4, tr.thi, 4, NF,
	                             &o, NULL), BP_OK);
	ck_assert_int_eq(bp_jfit_run(&g, BP_JFIT_SCORE, tg.pel, 4, tg.thi, 4, NF,
	                             &o, NULL), BP_OK);
	for (k = 0; k < NF; k += 37) {
		struct bp_jfit_frame a1, b1;
		double e[3];
		bp_jfit_frame(&a1, &f, tr.pel + 12 * k, tr.thi + 12 * k);
		bp_jfit_frame(&b1, &g, tg.pel + 12 * k, tg.thi + 12 * k);
		bp_pose_apply(e, &G, a1.centre);
		ck_assert_double_le(bp_vec_dist(e, b1.centre), 1e-6);
	}
	ck_assert_double_eq_tol(f.rms, g.rms, 1e-9);
	bp_jfit_free(&f);
	bp_jfit_free(&g);
	knee_opts(&o, &tr);
	ck_assert_int_eq(bp_jfit_run(&f, BP_JFIT_SARA, tr.thi, 4, tr.sha, 4, NF,
	                             &o, NULL), BP_OK);
	o.ref_point = tg.hjc;
	o.f.right[0] = G.R[2];
	o.f.right[1] = G.R[5];
	o.f.right[2] = G.R[8];
	ck_assert_int_eq(bp_jfit_run(&g, BP_JFIT_SARA, tg.thi, 4, tg.sha, 4, NF,
	                             &o, NULL), BP_OK);
	for (k = 0; k < NF; k += 37) {
		struct bp_jfit_frame a1, b1;
		double e[3];
		bp_jfit_frame(&a1, &f, tr.thi + 12 * k, tr.sha + 12 * k);
		bp_jfit_frame(&b1, &g, tg.thi + 12 * k, tg.sha + 12 * k);
		for (i = 0; i < 4; i++) {
			double *p = i == 0 ? a1.lat1 : i == 1 ? a1.med1
			          : i == 2 ? a1.lat2 : a1.med2;
			double *q = i == 0 ? b1.lat1 : i == 1 ? b1.med1
			          : i == 2 ? b1.lat2 : b1.med2;
			bp_pose_apply(e, &G, p);
			ck_assert_double_le(bp_vec_dist(e, q), 1e-6);
		}
	}
	bp_jfit_free(&f);
	bp_jfit_free(&g);
}
END_TEST

/* Missing markers and clusters. */
START_TEST(test_missing)
{
	static struct trial tr;
	struct bp_jfit f;
	struct bp_jfit_opts o;
	struct bp_jfit_frame out;
	size_t k, used = 0;
	make_trial(&tr, 30 * DEG, 60 * DEG, 0, 0);
	/* One thigh marker gone in a frame in three, two in frame 5. */
	for (k = 0; k < NF; k += 3)
		bp_vec_set(tr.thi + 12 * k + 3 * (k % 4), NAN, NAN, NAN);
	bp_vec_set(tr.thi + 12 * 5, NAN, NAN, NAN);
	bp_vec_set(tr.thi + 12 * 5 + 3, NAN, NAN, NAN);
	hip_opts(&o);
	ck_assert_int_eq(bp_jfit_run(&f, BP_JFIT_SCORE, tr.pel, 4, tr.thi, 4, NF,
	                             &o, NULL), BP_OK);
	ck_assert_uint_eq(f.nused, NF - 1);
	ck_assert_uint_eq(f.c2.ref_frame, 1);
	for (k = 0; k < NF; k++)
		if (k != 5)
			used += bp_vec_dist(bp_jfit_frame(&out, &f, tr.pel + 12 * k,
			                                  tr.thi + 12 * k) == 2
			                            ? out.centre : tr.pel,
			                    tr.hjc + 3 * k) < 1e-6;
	ck_assert_uint_eq(used, NF - 1);
	/* Frame 5: the pelvis alone carries the centre. */
	ck_assert_int_eq(bp_jfit_frame(&out, &f, tr.pel + 60, tr.thi + 60), 1);
	ck_assert_double_le(bp_vec_dist(out.centre, tr.hjc + 15), 1e-6);
	/* Neither: NaN. */
	bp_vec_set(tr.pel + 60, NAN, NAN, NAN);
	bp_vec_set(tr.pel + 63, NAN, NAN, NAN);
	ck_assert_int_eq(bp_jfit_frame(&out, &f, tr.pel + 60, tr.thi + 60), 0);
	ck_assert(isnan(out.centre[0]) && isnan(out.centre[2]));
	bp_jfit_free(&f);
}
END_TEST

/* Refusals, each with what was measured in the message. */
START_TEST(test_refused)
{
	static struct trial tr;
	struct bp_jfit f;
	struct bp_jfit_opts o;
	struct bp_error err;
	int m;
	/* 5 deg of hip motion. */
	make_trial(&tr, 5 * DEG, 60 * DEG, 0, 0);
	hip_opts(&o);
	for (m = BP_JFIT_SPHERE; m <= BP_JFIT_SCORE; m++) {
		ck_assert_int_eq(bp_jfit_run(&f, (enum bp_jfit_method)m, tr.pel, 4,
		                             tr.thi, 4, NF, &o, &err), BP_EDEGEN);
		ck_assert_msg(strstr(err.msg, "the thigh turns relative to the "
		                     "pelvis by ") && strstr(err.msg, "a centre "
		                     "needs at least 10.0 deg about two axes"),
		              "%s", err.msg);
		ck_assert_double_lt(f.rom.range[1], 10 * DEG);
		ck_assert(isnan(f.centre1[0]) && isnan(f.rms));
		bp_jfit_free(&f);
	}
	/* min_rom 0 accepts it (and the fit is still exact). */
	o.f.min_rom = 0;
	ck_assert_int_eq(bp_jfit_run(&f, BP_JFIT_SCORE, tr.pel, 4, tr.thi, 4, NF,
	                             &o, &err), BP_OK);
	ck_assert_double_le(hip_error(&f, &tr), 1e-5);
	bp_jfit_free(&f);
	/* The knee: 5 deg, then a second rotation as large as the first. */
	knee_opts(&o, &tr);
	make_trial(&tr, 30 * DEG, 5 * DEG, 0, 0);
	ck_assert_int_eq(bp_jfit_run(&f, BP_JFIT_SARA, tr.thi, 4, tr.sha, 4, NF,
	                             &o, &err), BP_EDEGEN);
	ck_assert_msg(strstr(err.msg, "the shank turns relative to the thigh "
	                     "by 5.") && strstr(err.msg, "an axis needs at "
	                     "least 10.0 deg"), "%s", err.msg);
	bp_jfit_free(&f);
	make_trial(&tr, 30 * DEG, 60 * DEG, 60 * DEG, 0);
	ck_assert_int_eq(bp_jfit_run(&f, BP_JFIT_SARA, tr.thi, 4, tr.sha, 4, NF,
	                             &o, &err), BP_EDEGEN);
	ck_assert_msg(strstr(err.msg, "does not turn about one axis") != NULL,
	              "%s", err.msg);
	ck_assert_double_gt(f.ratio, 0.5);
	bp_jfit_free(&f);
	/* The subject's right along the laboratory's x: the axis is not
	 * medio-lateral. */
	make_trial(&tr, 30 * DEG, 60 * DEG, 0, 0);
	bp_vec_set(o.f.right, 1, 0, 0);
	ck_assert_int_eq(bp_jfit_run(&f, BP_JFIT_SARA, tr.thi, 4, tr.sha, 4, NF,
	                             &o, &err), BP_EDEGEN);
	ck_assert_msg(strstr(err.msg, "medio-lateral direction") != NULL, "%s",
	              err.msg);
	bp_jfit_free(&f);
	/* No reference point; one never seen. */
	knee_opts(&o, &tr);
	o.ref_point = NULL;
	ck_assert_int_eq(bp_jfit_run(&f, BP_JFIT_SARA, tr.thi, 4, tr.sha, 4, NF,
	                             &o, &err), BP_EINVAL);
	bp_jfit_free(&f);
	{
		static double nan3[NF * 3];
		size_t k;
		for (k = 0; k < 3 * NF; k++)
			nan3[k] = NAN;
		o.ref_point = nan3;
		ck_assert_int_eq(bp_jfit_run(&f, BP_JFIT_SARA, tr.thi, 4, tr.sha,
		                             4, NF, &o, &err), BP_EINVAL);
		bp_jfit_free(&f);
	}
	/* Never both clusters posed: the thigh in the first half only, the
	 * pelvis in the second. */
	{
		size_t k;
		for (k = 0; k < NF; k++) {
			double *x = k < NF / 2 ? tr.pel : tr.thi;
			size_t i;
			for (i = 0; i < 12; i++)
				x[12 * k + i] = NAN;
		}
		hip_opts(&o);
		ck_assert_int_eq(bp_jfit_run(&f, BP_JFIT_SCORE, tr.pel, 4, tr.thi,
		                             4, NF, &o, &err), BP_EDEGEN);
		ck_assert_msg(strstr(err.msg, "no frame of the trial has both the "
		                     "pelvis and the thigh posed") != NULL, "%s",
		              err.msg);
		bp_jfit_free(&f);
	}
	/* An unknown method. */
	ck_assert_int_eq(bp_jfit_run(&f, (enum bp_jfit_method)7, tr.pel, 4,
	                             tr.thi, 4, NF, NULL, &err), BP_EINVAL);
	bp_jfit_free(&f);
}
END_TEST

START_TEST(test_names_helpers)
{
	enum bp_jfit_method m = BP_JFIT_SPHERE;
	double a[6] = {0, 0, 0, 1, 1, 1}, b[6] = {3, 4, 0, 1, 1, NAN}, d, u[3];
	size_t used;
	ck_assert_str_eq(bp_jfit_method_name(BP_JFIT_SARA), "sara");
	ck_assert_ptr_null(bp_jfit_method_name((enum bp_jfit_method)3));
	ck_assert_int_eq(bp_jfit_method_parse(&m, "score"), BP_OK);
	ck_assert_int_eq(m, BP_JFIT_SCORE);
	ck_assert_int_eq(bp_jfit_method_parse(&m, "Score"), BP_EINVAL);
	ck_assert_int_eq(m, BP_JFIT_SCORE);
	ck_assert_int_eq(bp_jfit_mean_distance(&d, a, b, 2, &used), BP_OK);
	ck_assert_double_eq_tol(d, 5, 1e-12);
	ck_assert_uint_eq(used, 1);
	ck_assert_int_eq(bp_jfit_mean_direction(u, a, b, 2), BP_OK);
	ck_assert_double_eq_tol(u[0], 0.6, 1e-12);
	ck_assert_double_eq_tol(u[1], 0.8, 1e-12);
	b[0] = NAN;
	ck_assert_int_eq(bp_jfit_mean_distance(&d, a, b, 2, NULL), BP_EDEGEN);
	ck_assert(isnan(d));
	ck_assert_int_eq(bp_jfit_mean_direction(u, a, b, 2), BP_EDEGEN);
	ck_assert(isnan(u[1]));
}
END_TEST

static Suite *jointfit_suite(void)
{
	Suite *s = suite_create("jointfit");
	TCase *tc = tcase_create("core");
	tcase_add_checked_fixture(tc, setup, teardown);
	tcase_set_timeout(tc, 60);
	tcase_add_test(tc, test_cluster);
	tcase_add_test(tc, test_score_exact);
	tcase_add_test(tc, test_sphere_exact);
	tcase_add_test(tc, test_hip_noise);
	tcase_add_test(tc, test_sara);
	tcase_add_test(tc, test_helpers);
	tcase_add_test(tc, test_invariance);
	tcase_add_test(tc, test_missing);
	tcase_add_test(tc, test_refused);
	tcase_add_test(tc, test_names_helpers);
	suite_add_tcase(s, tc);
	return s;
}

int main(void)
{
	return tu_run(jointfit_suite());
}
