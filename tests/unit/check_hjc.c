/*
 * check_hjc.c - unit tests of the pelvic frame and the regression hip
 * joint centres (hjc.h): a pelvis of known width and depth, asymmetric,
 * laid out in a rotated and translated laboratory; the centres against
 * values computed by hand from the papers' equations (to 1e-9 mm), left
 * and right mirrored; Davis et al.'s equations evaluated independently in
 * their own axis labelling; invalid and degenerate input.
 */
#include "bonepose/bonepose.h"
#include "hjc.h"
#include "testutil.h"

#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define TOL 1e-9

/*
 * The pelvis in its own frame (mm): ASIS 240 mm apart on the Z axis; the
 * PSIS midpoint S = (-168, 0, 26), off the sagittal plane, so that the
 * depth |O - S| = sqrt(168^2 + 26^2) = 170 mm is the full 3-D distance;
 * the PSIS themselves at different heights (+-10 mm), which their midpoint
 * cancels.
 */
static const double L_LASI[3] = {0, 0, -120}, L_RASI[3] = {0, 0, 120},
                    L_LPSI[3] = {-168, 10, -19}, L_RPSI[3] = {-168, -10, 71},
                    L_SACR[3] = {-168, 0, 26};

/* The laboratory: the pelvis rotated by 0.7 rad about (1, 2, 3) and moved. */
static struct bp_pose G;

static void lab_setup(void)
{
	double ax[3] = {1, 2, 3};
	bp_vec_normalize(ax);
	bp_mat_rot_axis(G.R, ax, 0.7);
	bp_vec_set(G.o, 1234.5, -321.0, 987.6);
}

static void to_lab(double out[3], const double p[3])
{
	bp_pose_apply(out, &G, p);
}

static void lab_pelvis(struct bp_pelvis *pel, int sacrum)
{
	double la[3], ra[3], lp[3], rp[3], sa[3];
	to_lab(la, L_LASI);
	to_lab(ra, L_RASI);
	to_lab(lp, L_LPSI);
	to_lab(rp, L_RPSI);
	to_lab(sa, L_SACR);
	ck_assert_int_eq(sacrum ? bp_hjc_pelvis(pel, la, ra, NULL, NULL, sa)
	                        : bp_hjc_pelvis(pel, la, ra, lp, rp, NULL),
	                 BP_OK);
}

static void assert_vec(const double a[3], const double b[3], double tol)
{
	ck_assert_double_eq_tol(a[0], b[0], tol);
	ck_assert_double_eq_tol(a[1], b[1], tol);
	ck_assert_double_eq_tol(a[2], b[2], tol);
}

/* The method's centres in the lab equal the hand-computed right centre
 * (pelvic frame) mapped by G, and its mirror image for the left. */
static void check_centres(enum bp_hjc_method m, const struct bp_hjc_params *p,
                          const double expect_right[3])
{
	struct bp_pelvis pel;
	double r[3], l[3], er[3], el[3], loc[3], mirror[3];
	int sacrum;
	ck_assert_int_eq(bp_hjc_local(loc, m, 240, 170, p), BP_OK);
	assert_vec(loc, expect_right, 1e-12);
	bp_vec_set(mirror, expect_right[0], expect_right[1], -expect_right[2]);
	to_lab(er, expect_right);
	to_lab(el, mirror);
	for (sacrum = 0; sacrum <= 1; sacrum++) {
		lab_pelvis(&pel, sacrum);
		ck_assert_int_eq(bp_hjc_regress(r, l, &pel, m, p), BP_OK);
		assert_vec(r, er, TOL);
		assert_vec(l, el, TOL);
	}
}

START_TEST(test_pelvis_frame)
{
	struct bp_pelvis pel, pel2;
	double col[3], e[3], g[3], s[3];
	int j;
	lab_setup();
	lab_pelvis(&pel, 0);
	lab_pelvis(&pel2, 1);
	ck_assert_double_eq_tol(pel.pw, 240, 1e-10);
	ck_assert_double_eq_tol(pel.pd, 170, 1e-10);
	/* The built frame is the one the landmarks were laid out in. */
	for (j = 0; j < 3; j++) {
		bp_mat_col(col, pel.frame.R, j);
		bp_vec_set(e, j == 0, j == 1, j == 2);
		bp_mat_vec(g, G.R, e);
		assert_vec(col, g, 1e-14);
		bp_mat_col(col, pel2.frame.R, j);
		assert_vec(col, g, 1e-14);
	}
	assert_vec(pel.frame.o, G.o, 1e-12);
	to_lab(s, L_SACR);
	assert_vec(pel.post, s, 1e-12);
	assert_vec(pel2.post, s, 1e-12);
	ck_assert(bp_mat_orth_error(pel.frame.R) < 1e-14);
	ck_assert_double_eq_tol(bp_mat_det(pel.frame.R), 1, 1e-14);
}
END_TEST

START_TEST(test_pelvis_invalid)
{
	struct bp_pelvis pel;
	double la[3] = {0, 0, -120}, ra[3] = {0, 0, 120};
	double lp[3] = {-150, 0, -40}, rp[3] = {-150, 0, 40};
	double sa[3] = {-150, 0, 0}, bad[3] = {0, NAN, 0};
	double online[3] = {0, 0, 300};
	/* Neither, both, or half of the posterior forms. */
	ck_assert_int_eq(bp_hjc_pelvis(&pel, la, ra, NULL, NULL, NULL),
	                 BP_EINVAL);
	ck_assert(isnan(pel.pw) && isnan(pel.frame.R[0]) && isnan(pel.post[0]));
	ck_assert_int_eq(bp_hjc_pelvis(&pel, la, ra, lp, rp, sa), BP_EINVAL);
	ck_assert_int_eq(bp_hjc_pelvis(&pel, la, ra, lp, NULL, NULL),
	                 BP_EINVAL);
	ck_assert_int_eq(bp_hjc_pelvis(&pel, la, ra, NULL, rp, sa), BP_EINVAL);
	ck_assert_int_eq(bp_hjc_pelvis(&pel, NULL, ra, lp, rp, NULL),
	                 BP_EINVAL);
	/* NaN landmarks. */
	ck_assert_int_eq(bp_hjc_pelvis(&pel, bad, ra, lp, rp, NULL), BP_EINVAL);
	ck_assert_int_eq(bp_hjc_pelvis(&pel, la, ra, lp, bad, NULL), BP_EINVAL);
	ck_assert_int_eq(bp_hjc_pelvis(&pel, la, ra, NULL, NULL, bad),
	                 BP_EINVAL);
	/* Coincident ASIS; posterior point on the ASIS line. */
	ck_assert_int_eq(bp_hjc_pelvis(&pel, la, la, lp, rp, NULL), BP_EDEGEN);
	ck_assert(isnan(pel.pd) && isnan(pel.frame.o[0]));
	ck_assert_int_eq(bp_hjc_pelvis(&pel, la, ra, NULL, NULL, online),
	                 BP_EDEGEN);
	ck_assert(isnan(pel.pw) && isnan(pel.frame.R[4]));
	/* And the valid case with these points. */
	ck_assert_int_eq(bp_hjc_pelvis(&pel, la, ra, lp, rp, NULL), BP_OK);
	ck_assert_double_eq_tol(pel.pd, 150, 1e-12);
}
END_TEST

/* Hand-computed from Harrington et al. 2007 with PW = 240, PD = 170:
 * x = -0.24 * 170 - 9.9, y = -0.30 * 240 - 10.9, z = 0.33 * 240 + 7.3. */
START_TEST(test_harrington)
{
	const double e[3] = {-50.7, -82.9, 86.5};
	lab_setup();
	check_centres(BP_HJC_HARRINGTON, NULL, e);
}
END_TEST

/* With LL = 900: y = -0.16 * 240 - 0.04 * 900 - 7.1 = -81.5,
 * z = 0.28 * 170 + 0.16 * 240 + 7.9 = 93.9. */
START_TEST(test_harrington_ll)
{
	const double e[3] = {-50.7, -81.5, 93.9};
	struct bp_hjc_params p;
	lab_setup();
	bp_hjc_params_default(&p);
	p.leg_length = 900;
	check_centres(BP_HJC_HARRINGTON_LL, &p, e);
}
END_TEST

/* Bell et al.: -0.19, -0.30, 0.36 of PW = 240. */
START_TEST(test_bell)
{
	const double e[3] = {-45.6, -72.0, 86.4};
	lab_setup();
	check_centres(BP_HJC_BELL, NULL, e);
}
END_TEST

/*
 * Davis et al. 1991 with LL = 900, r = 7, PW = 240: C = 88.2, x_dis =
 * 0.1288 * 900 - 48.56 = 67.36 (or a measured 60), theta 28.4 deg, beta
 * 18 deg (and Plug-in Gait's 0.5 and 0.314 rad), evaluated to 12 decimals
 * outside the library.
 */
START_TEST(test_davis)
{
	const double e1[3] = {-46.745477767865, -96.766227443334,
	                      78.049944760002};
	const double e2[3] = {-39.745701807933, -94.491862364735,
	                      78.049944760002};
	const double e3[3] = {-46.817170827616, -96.585468734425,
	                      77.714667495109};
	struct bp_hjc_params p;
	lab_setup();
	bp_hjc_params_default(&p);
	ck_assert_double_eq_tol(p.theta, 28.4 * PI / 180, 1e-15);
	ck_assert_double_eq_tol(p.beta, 18 * PI / 180, 1e-15);
	p.leg_length = 900;
	p.marker_radius = 7;
	check_centres(BP_HJC_DAVIS, &p, e1);
	p.x_dis = 60;
	check_centres(BP_HJC_DAVIS, &p, e2);
	p.x_dis = NAN;
	p.theta = 0.5;
	p.beta = 0.314;
	check_centres(BP_HJC_DAVIS, &p, e3);
}
END_TEST

/*
 * Davis's equations in Davis's own frame, built the way the conventional
 * gait model builds it (Y_D from the mid-ASIS towards LASI, Z_D = Y_D x
 * (S - O) upwards, X_D = Y_D x Z_D anterior), with S = +1 on the right and
 * -1 on the left: the library's mapping to X anterior, Y up, Z right must
 * give the same laboratory points.
 */
START_TEST(test_davis_own_frame)
{
	struct bp_hjc_params p;
	struct bp_pelvis pel;
	double la[3], ra[3], sa[3], o[3], yd[3], zd[3], xd[3], tmp[3];
	double r[3], l[3], c, xdis, X, Y, Z, side;
	lab_setup();
	bp_hjc_params_default(&p);
	p.leg_length = 870;
	p.marker_radius = 9.5;
	to_lab(la, L_LASI);
	to_lab(ra, L_RASI);
	to_lab(sa, L_SACR);
	ck_assert_int_eq(bp_hjc_pelvis(&pel, la, ra, NULL, NULL, sa), BP_OK);
	ck_assert_int_eq(bp_hjc_regress(r, l, &pel, BP_HJC_DAVIS, &p), BP_OK);
	bp_vec_add(o, la, ra);
	bp_vec_scale(o, o, 0.5);
	bp_vec_sub(yd, la, o);
	bp_vec_normalize(yd);
	bp_vec_sub(tmp, sa, o);
	bp_vec_cross(zd, yd, tmp);
	bp_vec_normalize(zd);
	bp_vec_cross(xd, yd, zd);
	c = 0.115 * 870 - 15.3;
	xdis = 0.1288 * 870 - 48.56;
	for (side = 1; side >= -1; side -= 2) {
		double pt[3];
		const double *got = side > 0 ? r : l;
		X = c * cos(p.theta) * sin(p.beta) - (xdis + 9.5) * cos(p.beta);
		Y = side * (c * sin(p.theta) - 0.5 * pel.pw);
		Z = -c * cos(p.theta) * cos(p.beta) -
		    (xdis + 9.5) * sin(p.beta);
		bp_vec_copy(pt, o);
		bp_vec_axpy(pt, pt, X, xd);
		bp_vec_axpy(pt, pt, Y, yd);
		bp_vec_axpy(pt, pt, Z, zd);
		assert_vec(got, pt, TOL);
	}
	/* The right centre is on the right (+Z of the pelvis), below and
	 * behind the ASIS. */
	bp_vec_sub(tmp, r, pel.frame.o);
	bp_mat_tvec(tmp, pel.frame.R, tmp);
	ck_assert(tmp[0] < 0 && tmp[1] < 0 && tmp[2] > 0);
}
END_TEST

START_TEST(test_hjc_invalid)
{
	struct bp_hjc_params p;
	struct bp_pelvis pel;
	double r[3], l[3];
	bp_hjc_params_default(&p);
	/* Leg length missing for the methods that need it. */
	ck_assert_int_eq(bp_hjc_local(r, BP_HJC_HARRINGTON_LL, 240, 170, &p),
	                 BP_EINVAL);
	ck_assert(isnan(r[0]) && isnan(r[1]) && isnan(r[2]));
	ck_assert_int_eq(bp_hjc_local(r, BP_HJC_HARRINGTON_LL, 240, 170, NULL),
	                 BP_EINVAL);
	ck_assert_int_eq(bp_hjc_local(r, BP_HJC_DAVIS, 240, 170, NULL),
	                 BP_EINVAL);
	p.leg_length = 900;
	/* Davis needs the marker radius too, >= 0. */
	ck_assert_int_eq(bp_hjc_local(r, BP_HJC_DAVIS, 240, 170, &p),
	                 BP_EINVAL);
	p.marker_radius = -1;
	ck_assert_int_eq(bp_hjc_local(r, BP_HJC_DAVIS, 240, 170, &p),
	                 BP_EINVAL);
	p.marker_radius = 0;
	ck_assert_int_eq(bp_hjc_local(r, BP_HJC_DAVIS, 240, NAN, &p), BP_OK);
	p.x_dis = INFINITY;
	ck_assert_int_eq(bp_hjc_local(r, BP_HJC_DAVIS, 240, 170, &p),
	                 BP_EINVAL);
	p.x_dis = NAN;
	p.leg_length = -5;
	ck_assert_int_eq(bp_hjc_local(r, BP_HJC_DAVIS, 240, 170, &p),
	                 BP_EINVAL);
	/* Widths and depths. */
	ck_assert_int_eq(bp_hjc_local(r, BP_HJC_BELL, 0, 170, NULL), BP_EINVAL);
	ck_assert_int_eq(bp_hjc_local(r, BP_HJC_BELL, 240, NAN, NULL), BP_OK);
	ck_assert_int_eq(bp_hjc_local(r, BP_HJC_HARRINGTON, 240, NAN, NULL),
	                 BP_EINVAL);
	ck_assert_int_eq(bp_hjc_local(r, BP_HJC_HARRINGTON, NAN, 170, NULL),
	                 BP_EINVAL);
	ck_assert_int_eq(bp_hjc_local(r, (enum bp_hjc_method)7, 240, 170, NULL),
	                 BP_EINVAL);
	ck_assert(isnan(r[0]));
	/* A pelvis that failed to build. */
	bp_pose_set_nan(&pel.frame);
	pel.pw = 240;
	pel.pd = 170;
	ck_assert_int_eq(bp_hjc_regress(r, l, &pel, BP_HJC_BELL, NULL),
	                 BP_EINVAL);
	ck_assert(isnan(r[0]) && isnan(l[2]));
}
END_TEST

START_TEST(test_method_names)
{
	enum bp_hjc_method m = BP_HJC_BELL, k;
	for (k = BP_HJC_HARRINGTON; k <= BP_HJC_DAVIS; k++) {
		const char *name = bp_hjc_method_name(k);
		ck_assert_ptr_nonnull(name);
		ck_assert_int_eq(bp_hjc_method_parse(&m, name), BP_OK);
		ck_assert_int_eq(m, k);
	}
	ck_assert_str_eq(bp_hjc_method_name(BP_HJC_HARRINGTON_LL),
	                 "harrington-ll");
	ck_assert_ptr_null(bp_hjc_method_name((enum bp_hjc_method)4));
	m = BP_HJC_BELL;
	ck_assert_int_eq(bp_hjc_method_parse(&m, "Davis"), BP_EINVAL);
	ck_assert_int_eq(bp_hjc_method_parse(&m, NULL), BP_EINVAL);
	ck_assert_int_eq(m, BP_HJC_BELL);
}
END_TEST

/* The four pelvic markers in the laboratory, as a marker array. */
static void lab_markers(double y[12])
{
	lab_setup();
	to_lab(y, L_LASI);
	to_lab(y + 3, L_RASI);
	to_lab(y + 6, L_LPSI);
	to_lab(y + 9, L_RPSI);
}

/* The pelvis of a marker array is bp_hjc_pelvis() of its markers, bit for
 * bit; how far centres lie from the regression of Harrington et al.
 * 2007: the mean of known offsets, over the frames with both. */
START_TEST(test_markers_gap)
{
	struct bp_pelvis a, b;
	double y[12], pel[3 * 12], c[3 * 3], r[3], l[3];
	const double off[2][3] = {{3, 4, 0}, {0, 12, 0}};
	size_t k;
	int side;
	lab_markers(y);
	lab_pelvis(&a, 0);
	ck_assert_int_eq(bp_hjc_pelvis_markers(&b, y, 4), BP_OK);
	ck_assert(memcmp(&a, &b, sizeof a) == 0);
	to_lab(y + 6, L_SACR);
	lab_pelvis(&a, 1);
	ck_assert_int_eq(bp_hjc_pelvis_markers(&b, y, 3), BP_OK);
	ck_assert(memcmp(&a, &b, sizeof a) == 0);
	ck_assert_int_eq(bp_hjc_pelvis_markers(&b, y, 5), BP_EINVAL);
	ck_assert(isnan(b.pw));
	/* three frames of the 4-marker pelvis; the third's centre unknown */
	to_lab(y + 6, L_LPSI);
	for (k = 0; k < 3; k++)
		memcpy(pel + 12 * k, y, sizeof y);
	ck_assert_int_eq(bp_hjc_regress(r, l, &a, BP_HJC_HARRINGTON, NULL),
	                 BP_OK);
	for (side = BP_LEFT; side <= BP_RIGHT; side += 2) {
		for (k = 0; k < 2; k++)
			bp_vec_add(c + 3 * k, side == BP_LEFT ? l : r, off[k]);
		bp_vec_set(c + 6, NAN, NAN, NAN);
		ck_assert_double_eq_tol(bp_hjc_regression_gap(pel, 4, c, 3, side),
		                        8.5, 1e-9);
	}
	bp_vec_set(c, NAN, NAN, NAN);
	bp_vec_set(c + 3, NAN, NAN, NAN);
	ck_assert(isnan(bp_hjc_regression_gap(pel, 4, c, 3, BP_RIGHT)));
}
END_TEST

/* Each side by its own parameters, a measured width in place of the
 * markers': the centres bp_hjc_regress() gives on that pelvis. */
START_TEST(test_regress_markers)
{
	struct bp_pelvis a;
	struct bp_hjc_params p[2];
	double y[12], r[3], l[3], er[3], el[3], dummy[3];
	double pw;
	lab_markers(y);
	bp_hjc_params_default(&p[0]);
	bp_hjc_params_default(&p[1]);
	p[0].leg_length = 900;
	p[1].leg_length = 800;
	for (pw = 240; pw <= 300; pw += 60) {
		lab_pelvis(&a, 0);
		if (pw != 240)   /* 240: the markers' own */
			a.pw = pw;
		ck_assert_int_eq(bp_hjc_regress(er, dummy, &a,
		                                BP_HJC_HARRINGTON_LL, &p[0]), BP_OK);
		ck_assert_int_eq(bp_hjc_regress(dummy, el, &a,
		                                BP_HJC_HARRINGTON_LL, &p[1]), BP_OK);
		ck_assert_int_eq(bp_hjc_regress_markers(r, l, y, 4,
		                                        pw == 240 ? NAN : pw,
		                                        BP_HJC_HARRINGTON_LL, p),
		                 BP_OK);
		ck_assert(memcmp(r, er, sizeof r) == 0);
		ck_assert(memcmp(l, el, sizeof l) == 0);
	}
	/* the two legs differ: not one centre mirrored */
	ck_assert_double_gt(fabs(bp_vec_dist(r, y + 3) - bp_vec_dist(l, y)),
	                    1);
	ck_assert_int_eq(bp_hjc_regress_markers(r, l, y, 2, NAN,
	                                        BP_HJC_HARRINGTON, p),
	                 BP_EINVAL);
	ck_assert(isnan(r[0]) && isnan(l[2]));
}
END_TEST

static Suite *hjc_suite(void)
{
	Suite *s = suite_create("hjc");
	TCase *tc = tcase_create("core");
	tcase_add_test(tc, test_pelvis_frame);
	tcase_add_test(tc, test_pelvis_invalid);
	tcase_add_test(tc, test_markers_gap);
	tcase_add_test(tc, test_regress_markers);
	tcase_add_test(tc, test_harrington);
	tcase_add_test(tc, test_harrington_ll);
	tcase_add_test(tc, test_bell);
	tcase_add_test(tc, test_davis);
	tcase_add_test(tc, test_davis_own_frame);
	tcase_add_test(tc, test_hjc_invalid);
	tcase_add_test(tc, test_method_names);
	suite_add_tcase(s, tc);
	return s;
}

int main(void) { return tu_run(hjc_suite()); }
