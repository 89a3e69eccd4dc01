/*
 * check_forceplate.c - unit tests of forceplate.h: the reaction of a
 * type 2 platform worked by hand, type 1 and type 3 platforms against the
 * same reaction, the box mean at the point rate (closed forms for r odd
 * and even, at the first frame and after), and the four platforms of the
 * shipped walking trial as its parameters describe them.
 */
#include "bonepose/bonepose.h"
#include "bonepose/c3d.h"
#include "bonepose/forceplate.h"
#include "testutil.h"

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define EPS 1e-9

/* A platform centred at (100, 200, 0), its axes x = -X, y = +Y, z = -Z
 * (the vendors' numbering of corners on a Z-up floor), channels 0..n-1. */
static void plate(struct bp_forceplate *p, int type)
{
	static const double c[4][3] = {{-200, 400, 0}, {400, 400, 0},
	                               {400, 0, 0}, {-200, 0, 0}};
	size_t j;
	memset(p, 0, sizeof *p);
	p->type = type;
	p->nch = type == 3 ? 8 : 6;
	for (j = 0; j < p->nch; j++) {
		p->channel[j] = j;
		p->chscale[j] = 1;
	}
	memcpy(p->corner, c, sizeof c);
	p->centre[0] = 100;
	p->centre[1] = 200;
	p->axis[0][0] = -1;
	p->axis[1][1] = 1;
	p->axis[2][2] = -1;
}

static void check_reaction(const struct bp_forceplate *p, const double *ch)
{
	double fm[6], f[3], cop[3], m[3];
	bp_forceplate_wrench(p, ch, fm);
	bp_forceplate_reaction(p, fm, 10, f, cop, m);
	/* F (10, 20, -800) N in the platform's axes is (-10, 20, 800) in the
	 * laboratory; the centre of pressure (-9.5, -19, 0) from the centre
	 * is (9.5, -19, 0); the free moment 500 N mm about z (down) is -500
	 * about Z. */
	ck_assert_double_eq_tol(f[0], -10, EPS);
	ck_assert_double_eq_tol(f[1], 20, EPS);
	ck_assert_double_eq_tol(f[2], 800, EPS);
	ck_assert_double_eq_tol(cop[0], 100 + 9.5, EPS);
	ck_assert_double_eq_tol(cop[1], 200 - 19, EPS);
	ck_assert_double_eq_tol(cop[2], 0, EPS);
	ck_assert_double_eq_tol(m[0], 0, EPS);
	ck_assert_double_eq_tol(m[1], 0, EPS);
	ck_assert_double_eq_tol(m[2], -500, EPS);
}

/*
 * Type 2 by hand: F = (10, 20, -800) N and M = (16000, -8000, 500) N mm
 * about the transducer's origin, the surface's centre at o = (0, 0, -40)
 * mm from it.  About the centre, M + F x o = (16000 - 800, -8000 + 400,
 * 500) = (15200, -7600, 500); the centre of pressure px = -My / Fz =
 * -9.5, py = Mx / Fz = -19; the free moment Mz + Fx py - Fy px = 500 -
 * 190 + 190 = 500.
 */
START_TEST(test_type2)
{
	struct bp_forceplate p;
	const double ch[6] = {10, 20, -800, 16000, -8000, 500};
	double fm[6];
	plate(&p, 2);
	p.origin[2] = -40;
	bp_forceplate_wrench(&p, ch, fm);
	ck_assert_double_eq_tol(fm[3], 15200, EPS);
	ck_assert_double_eq_tol(fm[4], -7600, EPS);
	ck_assert_double_eq_tol(fm[5], 500, EPS);
	check_reaction(&p, ch);
	/* Below the threshold: the force, no centre of pressure. */
	{
		double f[3], cop[3], m[3];
		bp_forceplate_reaction(&p, fm, 900, f, cop, m);
		ck_assert_double_eq_tol(f[2], 800, EPS);
		ck_assert(isnan(cop[0]) && isnan(cop[1]) && isnan(cop[2]));
		ck_assert(isnan(m[2]));
	}
}
END_TEST

/* The same reaction from a type 1 platform (its channels the centre of
 * pressure and the free moment) and from a type 4 one (a calibration
 * matrix 2 I, the channels half the type 2's). */
START_TEST(test_type1_type4)
{
	struct bp_forceplate p;
	const double c1[6] = {10, 20, -800, -9.5, -19, 500};
	const double c4[6] = {5, 10, -400, 8000, -4000, 250};
	size_t i;
	plate(&p, 1);
	check_reaction(&p, c1);
	plate(&p, 4);
	p.origin[2] = -40;
	for (i = 0; i < 6; i++)
		p.cal[i][i] = 2;
	check_reaction(&p, c4);
}
END_TEST

/*
 * Type 3: sensors at (+-a, +-b) = (+-200, +-150) mm, the surface az0 =
 * -40 mm from their plane.  The channels of the same reaction: about the
 * sensors' plane M_S = M_C - F x (0, 0, az0) = (15200 + 800, -7600 - 400,
 * 500) = (16000, -8000, 500); fx12 + fx34 = 10, fx34 - fx12 = Mz / b;
 * fy14 = fy23 = 10; the vertical forces from Fz, Mx / b, My / a with
 * fz1 - fz2 + fz3 - fz4 = 0.
 */
START_TEST(test_type3)
{
	struct bp_forceplate p;
	double a = 200, b = 150, s = -800, u = 16000 / b, w = -8000 / a;
	double ch[8];
	ch[0] = (10 - 500 / b) / 2;
	ch[1] = (10 + 500 / b) / 2;
	ch[2] = ch[3] = 10;
	ch[4] = (s + u - w) / 4;
	ch[5] = (s + u + w) / 4;
	ch[6] = (s - u + w) / 4;
	ch[7] = (s - u - w) / 4;
	plate(&p, 3);
	p.origin[0] = a;
	p.origin[1] = b;
	p.origin[2] = -40;
	check_reaction(&p, ch);
}
END_TEST

/* The box mean of a ramp (sample i of the trial holds i in every
 * component) is the ramp at the frame's first sample; at the first frame
 * it is the mean of the samples there are. */
START_TEST(test_frame_mean)
{
	double prev[6 * 5], cur[6 * 5], fm[6];
	size_t r, i, j;
	for (r = 1; r <= 5; r++) {
		for (i = 0; i < r; i++)
			for (j = 0; j < 6; j++) {
				prev[6 * i + j] = (double)(3 * r + i);
				cur[6 * i + j] = (double)(4 * r + i);
			}
		bp_forceplate_frame_mean(prev, cur, r, fm);
		for (j = 0; j < 6; j++)
			ck_assert_double_eq_tol(fm[j], 4.0 * (double)r, EPS);
		bp_forceplate_frame_mean(NULL, cur, r, fm);
		/* r 1: the sample; 2: (0 + 1 / 2) / 1.5; 3: (0 + 1) / 2;
		 * 4: (0 + 1 + 2 / 2) / 2.5; 5: (0 + 1 + 2) / 3 */
		{
			static const double want[] = {0, 1.0 / 3, 0.5, 0.8, 1};
			ck_assert_double_eq_tol(fm[0] - 4.0 * (double)r, want[r - 1],
			                        EPS);
		}
	}
	/* A NaN in the box: NaN. */
	cur[6 * 1] = NAN;
	bp_forceplate_frame_mean(prev, cur, 4, fm);
	ck_assert(isnan(fm[0]));
	ck_assert(!isnan(fm[1]));
}
END_TEST

/* walk.c3d: four AMTI platforms, 2000 samples/s, corners on the floor. */
START_TEST(test_walk)
{
	const char *src = getenv("BP_SRC");
	char path[4096];
	struct bp_c3d *c;
	struct bp_forceplate *fp;
	const struct bp_c3d_analog *a;
	struct bp_strv notes = BP_STRV_INIT;
	struct bp_error err;
	double *v;
	size_t n, k;
	snprintf(path, sizeof path, "%s/tests/data/walk.c3d", src ? src : ".");
	ck_assert_int_eq(bp_c3d_open(&c, path, &err), BP_OK);
	ck_assert_int_eq(bp_c3d_analog(c, &a), BP_OK);
	ck_assert_uint_eq(a->nchannels, 248);
	ck_assert_uint_eq(a->per_frame, 20);
	ck_assert_double_eq_tol(a->rate, 2000, EPS);
	ck_assert_str_eq(a->labels[2], "Force.Fz1");
	ck_assert_str_eq(a->units[3], "Nmm");
	ck_assert_int_eq(bp_forceplates_read(c, &fp, &n, &notes, &err), BP_OK);
	ck_assert_uint_eq(n, 4);
	ck_assert_uint_eq(notes.n, 0);
	for (k = 0; k < n; k++) {
		ck_assert_int_eq(fp[k].type, 2);
		ck_assert_uint_eq(fp[k].channel[0], 6 * k);
		ck_assert_uint_eq(fp[k].channel[5], 6 * k + 5);
		ck_assert_double_eq_tol(fp[k].axis[0][0], -1, EPS);
		ck_assert_double_eq_tol(fp[k].axis[1][1], 1, EPS);
		ck_assert_double_eq_tol(fp[k].axis[2][2], -1, EPS);
	}
	ck_assert_double_eq_tol(fp[0].centre[0], 0, EPS);
	ck_assert_double_eq_tol(fp[0].centre[1], 765, EPS);
	ck_assert_double_eq_tol(fp[3].centre[1], -259, EPS);
	/* Frame 40, sample 0: the fourth platform's Fz channel, as stored
	 * (-767.6 N to the dump's precision). */
	v = malloc(a->nchannels * a->per_frame * sizeof *v);
	ck_assert_ptr_nonnull(v);
	ck_assert_int_eq(bp_c3d_read_analog(c, 40, v), BP_OK);
	ck_assert_double_eq_tol(v[20], -767.6, 0.05);
	ck_assert_int_eq(bp_c3d_read_analog(c, 221, v), BP_EINVAL);
	free(v);
	free(fp);
	bp_strv_free(&notes);
	bp_c3d_close(c);
}
END_TEST

int main(void)
{
	Suite *s = suite_create("forceplate");
	TCase *tc = tcase_create("core");
	tcase_add_test(tc, test_type2);
	tcase_add_test(tc, test_type1_type4);
	tcase_add_test(tc, test_type3);
	tcase_add_test(tc, test_frame_mean);
	tcase_add_test(tc, test_walk);
	suite_add_tcase(s, tc);
	return tu_run(s);
}
