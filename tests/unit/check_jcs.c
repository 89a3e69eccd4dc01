/*
 * check_jcs.c - unit tests of the anatomical frames and bp_grood_suntay()
 * (anat.h) on constructed frames with known angles and translations:
 * pure and combined cases, a non-orthogonal case where projection onto
 * the axes differs from the decomposition, invariance to the laboratory
 * pose, landmark-built frames, the left knee, degenerate input.
 */
#include "bonepose/bonepose.h"

#include "testutil.h"

#include <check.h>
#include <math.h>
#include <stdlib.h>

#define RAD (3.14159265358979323846 / 180.0)

/* The tibia relative to the femur for known Grood & Suntay angles (right
 * knee, deg): R = Rz(-flexion) Rx(-abduction) Ry(internal); origin
 * O_t = -medial e1 + anterior e2 + proximal e3 (non-orthogonal basis). */
static void construct(struct bp_pose *T, double f, double b, double t,
                      double ant, double prox, double med)
{
	double A[9], B[9], C[9], M[9], e1[3] = {0, 0, 1}, e2[3], e3[3];
	bp_mat_rot_z(A, -f * RAD);
	bp_mat_rot_x(B, -b * RAD);
	bp_mat_rot_y(C, t * RAD);
	bp_mat_mul(M, A, B);
	bp_mat_mul(T->R, M, C);
	bp_mat_col(e3, T->R, 1);
	bp_vec_cross(e2, e3, e1);
	bp_vec_normalize(e2);
	bp_vec_scale(T->o, e1, -med);
	bp_vec_axpy(T->o, T->o, ant, e2);
	bp_vec_axpy(T->o, T->o, prox, e3);
}

static void expect(const struct bp_jcs *k, double f, double b, double t,
                   double ant, double prox, double med, double tol)
{
	ck_assert_double_eq_tol(k->flexion, f, tol);
	ck_assert_double_eq_tol(k->abduction, b, tol);
	ck_assert_double_eq_tol(k->internal, t, tol);
	ck_assert_double_eq_tol(k->anterior, ant, tol);
	ck_assert_double_eq_tol(k->proximal, prox, tol);
	ck_assert_double_eq_tol(k->medial, med, tol);
}

static const double cases[][6] = {
	{0, 0, 0, 0, 0, 0},
	{30, 0, 0, 0, 0, 0},      /* pure flexion */
	{-10, 0, 0, 0, 0, 0},     /* hyperextension */
	{0, 7, 0, 0, 0, 0},       /* pure abduction */
	{0, -7, 0, 0, 0, 0},      /* adduction */
	{0, 0, 20, 0, 0, 0},      /* pure internal rotation */
	{0, 0, -20, 0, 0, 0},
	{0, 0, 0, 5, 0, 0},       /* pure translations */
	{0, 0, 0, 0, -45, 0},
	{0, 0, 0, 0, 0, 3},
	{60, 10, -15, 12, -40, 4},  /* combined */
	{110, -25, 35, -8, -30, -6},
	{170, 40, 170, 20, 10, -20},
	{45, 60, -100, 3, -50, 9},
};

START_TEST(test_constructed)
{
	size_t i;
	for (i = 0; i < sizeof cases / sizeof *cases; i++) {
		const double *c = cases[i];
		struct bp_pose F, T;
		struct bp_jcs k;
		bp_pose_identity(&F);
		construct(&T, c[0], c[1], c[2], c[3], c[4], c[5]);
		ck_assert_int_eq(bp_grood_suntay(&k, &F, &T, BP_RIGHT), BP_OK);
		expect(&k, c[0], c[1], c[2], c[3], c[4], c[5], 1e-9);
	}
}
END_TEST

/* Moving both frames by one laboratory pose changes nothing. */
START_TEST(test_lab_invariance)
{
	struct bp_pose L, F0, T0, F, T;
	struct bp_jcs k;
	double ax[3] = {0.3, -0.5, 0.8};
	size_t i;
	bp_vec_normalize(ax);
	bp_mat_rot_axis(L.R, ax, 1.234);
	bp_vec_set(L.o, 1000, 900, -300);
	for (i = 0; i < sizeof cases / sizeof *cases; i++) {
		const double *c = cases[i];
		/* The femur turned and moved too. */
		bp_mat_rot_x(F0.R, 0.2);
		bp_vec_set(F0.o, 10, 400, 5);
		construct(&T0, c[0], c[1], c[2], c[3], c[4], c[5]);
		bp_pose_compose(&T0, &F0, &T0);
		bp_pose_compose(&F, &L, &F0);
		bp_pose_compose(&T, &L, &T0);
		ck_assert_int_eq(bp_grood_suntay(&k, &F, &T, BP_RIGHT), BP_OK);
		expect(&k, c[0], c[1], c[2], c[3], c[4], c[5], 1e-9);
	}
}
END_TEST

/* With abduction the JCS basis is not orthogonal: projecting O_t - O_f on
 * the axes gives other numbers than the decomposition, which is right. */
START_TEST(test_nonorthogonal)
{
	struct bp_pose F, T;
	struct bp_jcs k;
	double d[3], e1[3] = {0, 0, 1}, e3[3];
	bp_pose_identity(&F);
	construct(&T, 20, 25, 10, 6, -42, 8);
	ck_assert_int_eq(bp_grood_suntay(&k, &F, &T, BP_RIGHT), BP_OK);
	expect(&k, 20, 25, 10, 6, -42, 8, 1e-9);
	bp_vec_sub(d, T.o, F.o);
	bp_mat_col(e3, T.R, 1);
	/* medial by projection: -(d . e1) = 8 - 42 sin(25 deg), far off */
	ck_assert(fabs(-bp_vec_dot(d, e1) - 8) > 10);
	ck_assert(fabs(bp_vec_dot(d, e3) - (-42)) > 2);
	/* The exact values of the projections. */
	ck_assert_double_eq_tol(-bp_vec_dot(d, e1), 8 - 42 * sin(25 * RAD),
	                        1e-9);
}
END_TEST

/* Frames built from landmarks placed in the anatomical frames. */
static void landmarks(const struct bp_pose *F, const struct bp_pose *T,
                      double P[7][3], double mirror)
{
	static const double loc[7][3] = {
		{0, 440, 0}, {0, 0, 47}, {0, 0, -47},          /* FH LE ME */
		{0, 0, -40}, {0, 0, 40}, {6, -400, -35}, {-6, -410, 35}};
	int i;
	for (i = 0; i < 7; i++) {
		double q[3] = {loc[i][0], loc[i][1], loc[i][2]};
		bp_pose_apply(P[i], i < 3 ? F : T, q);
		P[i][2] *= mirror;
	}
}

START_TEST(test_landmark_frames)
{
	size_t i;
	for (i = 0; i < sizeof cases / sizeof *cases; i++) {
		const double *c = cases[i];
		struct bp_pose F0, T, F, Tt, Fl, Tl;
		struct bp_jcs k;
		double P[7][3];
		bp_mat_rot_z(F0.R, 0.3);
		bp_vec_set(F0.o, 200, 500, 100);
		construct(&T, c[0], c[1], c[2], c[3], c[4], c[5]);
		bp_pose_compose(&T, &F0, &T);
		landmarks(&F0, &T, P, 1.0);
		ck_assert_int_eq(bp_femur_frame(&F, P[0], P[1], P[2], BP_RIGHT),
		                 BP_OK);
		ck_assert_int_eq(bp_tibia_frame(&Tt, P[3], P[4], P[5], P[6],
		                                BP_RIGHT), BP_OK);
		ck_assert_double_le(bp_mat_orth_error(F.R), 1e-12);
		ck_assert_int_eq(bp_grood_suntay(&k, &F, &Tt, BP_RIGHT), BP_OK);
		expect(&k, c[0], c[1], c[2], c[3], c[4], c[5], 1e-9);
		/* The left knee: the mirror image (z -> -z) gives the same
		 * clinical angles and translations. */
		landmarks(&F0, &T, P, -1.0);
		ck_assert_int_eq(bp_femur_frame(&Fl, P[0], P[1], P[2], BP_LEFT),
		                 BP_OK);
		ck_assert_int_eq(bp_tibia_frame(&Tl, P[3], P[4], P[5], P[6],
		                                BP_LEFT), BP_OK);
		ck_assert_double_ge(bp_mat_det(Fl.R), 1 - 1e-12);
		ck_assert_int_eq(bp_grood_suntay(&k, &Fl, &Tl, BP_LEFT), BP_OK);
		expect(&k, c[0], c[1], c[2], c[3], c[4], c[5], 1e-9);
	}
}
END_TEST

START_TEST(test_degenerate)
{
	struct bp_pose F, T;
	struct bp_jcs k;
	double a[3] = {0, 0, 0}, b[3] = {0, 1, 0}, c[3] = {0, 2, 0};
	bp_pose_identity(&F);
	/* Abduction of 90 deg: e3 parallel to e1. */
	construct(&T, 10, 90, 0, 0, 0, 0);
	ck_assert_int_eq(bp_grood_suntay(&k, &F, &T, BP_RIGHT), BP_EDEGEN);
	ck_assert(isnan(k.flexion) && isnan(k.medial));
	/* Just inside the limit (|e3 x e1| = cos 84 deg > 0.1) it works. */
	construct(&T, 10, 84, 5, 1, 2, 3);
	ck_assert_int_eq(bp_grood_suntay(&k, &F, &T, BP_RIGHT), BP_OK);
	expect(&k, 10, 84, 5, 1, 2, 3, 1e-6);
	T.o[1] = NAN;
	ck_assert_int_eq(bp_grood_suntay(&k, &F, &T, BP_RIGHT), BP_EINVAL);
	ck_assert(isnan(k.internal));
	/* Collinear femoral landmarks. */
	ck_assert_int_eq(bp_femur_frame(&F, c, a, b, BP_RIGHT), BP_EDEGEN);
	ck_assert(isnan(F.R[0]));
}
END_TEST

static Suite *suite(void)
{
	Suite *s = suite_create("jcs");
	TCase *tc = tcase_create("core");
	tcase_add_test(tc, test_constructed);
	tcase_add_test(tc, test_lab_invariance);
	tcase_add_test(tc, test_nonorthogonal);
	tcase_add_test(tc, test_landmark_frames);
	tcase_add_test(tc, test_degenerate);
	suite_add_tcase(s, tc);
	return s;
}

int main(void)
{
	return tu_run(suite());
}
