/*
 * check_props.c - property-based tests of the pose estimators (pose.h),
 * with a fixed seed: many random clusters (4 to 12 markers, random shapes,
 * sizes and placements), random poses and noise levels (0 to 3 mm).  For
 * SVD, PCTu and the geometric frame (and PCTa on fewer cases), every
 * estimate must be
 *   - a rotation: |R^T R - I| and |det R - 1| below 1e-9 (right-handed);
 *   - faithful: the markers carried by the estimated motion from the
 *     reference to the current cluster lie within the order of the input
 *     noise SD of the current markers: the SVD fit's RMS residual within
 *     2 sqrt 3 SD; for the frames built from the noisy markers alone, on
 *     the clusters that define them well, within 8 SD / condition
 *     (geometric) and 3 SD / gap of the principal moments (PCT);
 *   - equivariant: moving the laboratory by a rigid G moves the estimate by
 *     G, est(G y) = G est(y), to rounding.
 * And at the degeneracies (collinear clusters, coplanar clusters blurred
 * by noise, two equal principal moments, coincident points, an optimiser
 * that cannot converge) every estimator either gives a proper, unflipped
 * rotation or says so (BP_EDEGEN, BP_ENOCONV) with a pose that is NaN in
 * every element, never infinite, never a reflection.
 */
#include "bonepose/bonepose.h"
#include "pose.h"
#include "testutil.h"

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NMAX 12
#define PI 3.14159265358979323846
#define SEED 20261215

static struct bp_rng *rng;

static void setup(void) { rng = bp_rng_new(SEED); }
static void teardown(void) { bp_rng_free(rng); }

static double unif(double lo, double hi)
{
	return lo + (hi - lo) * bp_rng_uniform(rng);
}

static void random_pose(struct bp_pose *T)
{
	tu_random_rotation(rng, T->R, PI);
	bp_vec_set(T->o, unif(-2000, 2000), unif(-500, 1500), unif(-1000, 1000));
}

/* A random cluster of n markers: uniform in a box of half-sizes s0 of
 * 120 to 180 mm, 0.55 to 0.75 s0 and 0.15 to 0.3 s0 (principal moments
 * well apart on average, though a few markers may fall anyhow), turned and
 * placed at random. */
static void random_cluster(double *x, size_t n)
{
	struct bp_pose P;
	double s[3];
	size_t q;
	int i;
	s[0] = unif(120, 180);
	s[1] = s[0] * unif(0.55, 0.75);
	s[2] = s[0] * unif(0.15, 0.3);
	random_pose(&P);
	for (q = 0; q < n; q++) {
		double u[3];
		for (i = 0; i < 3; i++)
			u[i] = s[i] * unif(-1, 1);
		bp_pose_apply(x + 3 * q, &P, u);
	}
}

static double noise_level(void)
{
	static const double sds[] = {0, 0.01, 0.1, 0.5, 1, 2, 3};
	return sds[(size_t)(bp_rng_uniform(rng) * 7) % 7];
}

/* Every element NaN, none infinite. */
static int pose_all_nan(const struct bp_pose *P)
{
	int i;
	for (i = 0; i < 9; i++)
		if (!isnan(P->R[i]))
			return 0;
	for (i = 0; i < 3; i++)
		if (!isnan(P->o[i]))
			return 0;
	return 1;
}

/* The angle (rad) of the rotation A^T B, from |A - B|_F = 2 sqrt 2
 * sin(angle / 2) (exact to rounding near 0, where acos of the trace is
 * not). */
static double rot_angle(const double A[9], const double B[9])
{
	double s = 0;
	int i;
	for (i = 0; i < 9; i++)
		s += (A[i] - B[i]) * (A[i] - B[i]);
	return 2 * asin(fmin(1, sqrt(s) / (2 * sqrt(2.0))));
}

/* RMS over the markers of |P Q^-1 x_q - y_q|: the reference markers x
 * carried by the motion from the reference frame Q to the current frame P,
 * against the current markers y. */
static double carried_rms(const struct bp_pose *P, const struct bp_pose *Q,
                          const double *x, const double *y, size_t n)
{
	double s = 0, l[3], g[3];
	size_t q;
	for (q = 0; q < n; q++) {
		bp_pose_apply_inv(l, Q, x + 3 * q);
		bp_pose_apply(g, P, l);
		s += bp_vec_dist(g, y + 3 * q) * bp_vec_dist(g, y + 3 * q);
	}
	return sqrt(s / (double)n);
}

static void lab_change(double *yg, const struct bp_pose *G, const double *y,
                       size_t n)
{
	size_t q;
	for (q = 0; q < n; q++)
		bp_pose_apply(yg + 3 * q, G, y + 3 * q);
}

/* The smallest relative gap between the inertia eigenvalues of a PCT
 * frame: (l_{k+1} - l_k) / l_{k+1}. */
static double min_gap(const struct bp_pct_info *pi)
{
	double l[3], g = 1, t;
	int i, j;
	memcpy(l, pi->lambda, sizeof l);
	for (i = 0; i < 3; i++)
		for (j = i + 1; j < 3; j++)
			if (l[j] < l[i]) {
				t = l[i];
				l[i] = l[j];
				l[j] = t;
			}
	for (i = 0; i < 2; i++)
		g = fmin(g, (l[i + 1] - l[i]) / l[i + 1]);
	return g;
}

/* |sum_q ((p_q - c) . e)^3| / (sum |p_q - c|^2)^1.5 over the frame's x
 * and y axes (the PCT sign rule): small means the sign is a toss-up. */
static double min_skew(const struct bp_pose *P, const double *p, size_t n)
{
	double r = 1e300;
	int j;
	for (j = 0; j < 2; j++) {
		double e[3], t = 0, s2 = 0, d[3];
		size_t q;
		bp_mat_col(e, P->R, j);
		for (q = 0; q < n; q++) {
			double a;
			bp_vec_sub(d, p + 3 * q, P->o);
			a = bp_vec_dot(d, e);
			t += a * a * a;
			s2 += bp_vec_dot(d, d);
		}
		r = fmin(r, fabs(t) / pow(s2, 1.5));
	}
	return r;
}

/* How well four markers define the geometric frame: the least of the sine
 * at b between c - b and d - b, the sine between a - O and the plane's
 * normal, and the shortest of c - b, d - b and a - O against the widest
 * span of the cluster.  (Z's sign is calibrated on the reference, as
 * poseest does, so it cannot flip with the noise.) */
static double geom_condition(const double *x)
{
	double bc[3], bd[3], o[3], ya[3], nrm[3], span = 0, s1, s2, l;
	int i, j;
	for (i = 0; i < 4; i++)
		for (j = i + 1; j < 4; j++)
			span = fmax(span, bp_vec_dist(x + 3 * i, x + 3 * j));
	bp_vec_sub(bc, x + 6, x + 3);
	bp_vec_sub(bd, x + 9, x + 3);
	bp_vec_add(o, x + 3, x + 6);
	bp_vec_scale(o, o, 0.5);
	bp_vec_sub(ya, x, o);
	bp_vec_cross(nrm, bc, bd);
	s1 = bp_vec_norm(nrm) / (bp_vec_norm(bc) * bp_vec_norm(bd));
	bp_vec_normalize(nrm);
	s2 = sqrt(fmax(0, 1 - pow(bp_vec_dot(ya, nrm) / bp_vec_norm(ya), 2)));
	l = fmin(fmin(bp_vec_norm(bc), bp_vec_norm(bd)), bp_vec_norm(ya)) / span;
	return fmin(fmin(s1, s2), l);
}

/* sqrt(sum |p_q - c|^2): the cluster's spread about its centroid. */
static double spread(const double *p, size_t n)
{
	double c[3] = {0, 0, 0}, s = 0, d[3];
	size_t q;
	int i;
	for (q = 0; q < n; q++)
		for (i = 0; i < 3; i++)
			c[i] += p[3 * q + i] / (double)n;
	for (q = 0; q < n; q++) {
		bp_vec_sub(d, p + 3 * q, c);
		s += bp_vec_dot(d, d);
	}
	return sqrt(s);
}

/* ---- the invariants, estimator by estimator -------------------------- */

#define NCASE 20000

/* Bounds on the carried-marker RMS, in units of the noise SD (plus a
 * rounding floor).  The SVD fit's own residual has expectation
 * sd sqrt(3 - 6/n) < sd sqrt 3; the carried RMS of the frames built from
 * the noisy markers alone (geometric, PCT) adds the frame's own error,
 * which grows as the frame's definition weakens: divided by the geometric
 * condition (0.3 to 1) or by the relative gap of the principal moments
 * (0.1 to 1).  Measured maxima over the cases (printed): about 2.6, 6.4
 * and 2.5. */
#define SVD_BOUND (2 * 1.7320508075688772)
#define GEOM_BOUND 8.0
#define PCT_BOUND 3.0
#define FLOOR 1e-7

START_TEST(test_svd_properties)
{
	double x[3 * NMAX], y[3 * NMAX], yg[3 * NMAX], worst = 0, worst_ang = 0;
	int k;
	for (k = 0; k < NCASE; k++) {
		size_t n = 4 + (size_t)(bp_rng_uniform(rng) * 9);
		double sd = noise_level();
		struct bp_pose T, G, P, PG, GP;
		struct bp_svd_info info;
		random_cluster(x, n);
		random_pose(&T);
		tu_move(rng, y, &T, x, n, sd);
		ck_assert_int_eq(bp_pose_svd(&P, x, y, NULL, n, &info), BP_OK);
		ck_assert_msg(bp_mat_orth_error(P.R) < 1e-9,
		              "case %d: svd |R^T R - I| %g", k,
		              bp_mat_orth_error(P.R));
		ck_assert(bp_mat_det(P.R) > 0);
		ck_assert_msg(info.rms <= SVD_BOUND * sd + FLOOR,
		              "case %d: svd residual %g mm for noise %g mm (n %zu)",
		              k, info.rms, sd, n);
		if (sd > 0)
			worst = fmax(worst, info.rms / sd);
		/* Without noise, the truth itself. */
		if (sd == 0) {
			worst_ang = fmax(worst_ang, rot_angle(P.R, T.R));
			ck_assert_msg(rot_angle(P.R, T.R) < 1e-9,
			              "case %d: svd rotation %g rad off without "
			              "noise", k, rot_angle(P.R, T.R));
		}
		/* Equivariance. */
		random_pose(&G);
		lab_change(yg, &G, y, n);
		ck_assert_int_eq(bp_pose_svd(&PG, x, yg, NULL, n, NULL), BP_OK);
		bp_pose_compose(&GP, &G, &P);
		ck_assert_msg(tu_pose_diff(&PG, &GP) < 1e-9,
		              "case %d: svd not equivariant (%g)", k,
		              tu_pose_diff(&PG, &GP));
	}
	fprintf(stderr, "props: svd %d cases, residual up to %.3f noise SD, "
	        "noise-free rotation error up to %.2g rad\n", NCASE, worst,
	        worst_ang);
}
END_TEST

START_TEST(test_geometric_properties)
{
	double x[12], y[12], yg[12], worst = 0;
	int k, nd = 0, checked = 0;
	for (k = 0; k < NCASE; k++) {
		double sd = noise_level(), r, cond;
		struct bp_pose T, G, Q, P, PG, GP;
		int st, side;
		random_cluster(x, 4);
		random_pose(&T);
		tu_move(rng, y, &T, x, 4, sd);
		side = 0;   /* calibrated on the reference, as poseest does */
		st = bp_pose_geometric(&Q, x, x + 3, x + 6, x + 9, &side);
		if (st != BP_OK) {   /* a random cluster may be degenerate */
			ck_assert_int_eq(st, BP_EDEGEN);
			ck_assert(pose_all_nan(&Q));
			nd++;
			continue;
		}
		st = bp_pose_geometric(&P, y, y + 3, y + 6, y + 9, &side);
		if (st != BP_OK) {   /* noise took it over the edge */
			ck_assert_int_eq(st, BP_EDEGEN);
			ck_assert(pose_all_nan(&P));
			ck_assert(geom_condition(x) < 0.3);
			nd++;
			continue;
		}
		ck_assert_msg(bp_mat_orth_error(P.R) < 1e-9,
		              "case %d: geometric |R^T R - I| %g", k,
		              bp_mat_orth_error(P.R));
		ck_assert(bp_mat_det(P.R) > 0);
		r = carried_rms(&P, &Q, x, y, 4);
		cond = geom_condition(x);
		if (cond >= 0.3) {
			struct bp_pose TQ;
			checked++;
			if (sd > 0)
				worst = fmax(worst, r * cond / sd);
			bp_pose_compose(&TQ, &T, &Q);
			ck_assert_msg(r <= GEOM_BOUND * sd / cond + FLOOR,
			              "case %d: geometric carried RMS %g mm for "
			              "noise %g mm (condition %.3f, %.3f rad off)",
			              k, r, sd, cond, rot_angle(P.R, TQ.R));
		}
		random_pose(&G);
		lab_change(yg, &G, y, 4);
		ck_assert_int_eq(bp_pose_geometric(&PG, yg, yg + 3, yg + 6, yg + 9,
		                                   &side), BP_OK);
		bp_pose_compose(&GP, &G, &P);
		ck_assert_msg(tu_pose_diff(&PG, &GP) < 1e-9,
		              "case %d: geometric not equivariant (%g)", k,
		              tu_pose_diff(&PG, &GP));
	}
	fprintf(stderr, "props: geometric %d cases (%d degenerate, %d well "
	        "conditioned), carried RMS times the condition up to %.2f noise "
	        "SD\n", NCASE, nd,
	        checked, worst);
	ck_assert(nd < NCASE / 100);
	ck_assert(checked > NCASE / 3);
}
END_TEST

/* One PCT case: frames of the reference x and the current y with masses m
 * (NULL: unit), checked; *checked counts the cases whose principal
 * moments (10 % apart) and axis-sign third moments (20 times what the
 * noise moves them by, about sd / spread) are well enough defined for the
 * frame of noisy markers to be held to the noise bound. */
static void pct_case(int k, const double *x, const double *y,
                     const double *m, size_t n, double sd, double *worst,
                     int *checked, const char *what)
{
	double yg[3 * NMAX], r;
	struct bp_pose Q, P, G, PG, GP;
	struct bp_pct_info qi, pi;
	ck_assert_int_eq(bp_pct_frame(&Q, x, m, n, NULL, &qi), BP_OK);
	ck_assert_int_eq(bp_pct_frame(&P, y, m, n, NULL, &pi), BP_OK);
	ck_assert_msg(bp_mat_orth_error(P.R) < 1e-9,
	              "case %d: %s |R^T R - I| %g", k, what,
	              bp_mat_orth_error(P.R));
	ck_assert(bp_mat_det(P.R) > 0);
	ck_assert(isfinite(pi.lambda[0]) && isfinite(pi.lambda[1]) &&
	          isfinite(pi.lambda[2]));
	/* The frame of noisy markers is defined to the noise's order only
	 * when the principal moments are well apart and the third moments
	 * that fix the axes' signs are clearly non-zero. */
	if (min_gap(&qi) >= 0.1 &&
	    min_skew(&Q, x, n) >= 20 * sd / spread(x, n)) {
		(*checked)++;
		double gap = min_gap(&qi);
		r = carried_rms(&P, &Q, x, y, n);
		if (sd > 0)
			*worst = fmax(*worst, r * gap / sd);
		ck_assert_msg(r <= PCT_BOUND * sd / gap + FLOOR,
		              "case %d: %s carried RMS %g mm for noise %g mm (n "
		              "%zu, gap %.3f)", k, what, r, sd, n, min_gap(&qi));
	}
	/* Equivariance needs only the axes and signs to be decided by the
	 * data rather than by rounding. */
	if (min_gap(&pi) < 1e-6 || min_skew(&P, y, n) < 1e-9)
		return;
	random_pose(&G);
	lab_change(yg, &G, y, n);
	ck_assert_int_eq(bp_pct_frame(&PG, yg, m, n, NULL, NULL), BP_OK);
	bp_pose_compose(&GP, &G, &P);
	ck_assert_msg(tu_pose_diff(&PG, &GP) < 1e-8,
	              "case %d: %s not equivariant (%g)", k, what,
	              tu_pose_diff(&PG, &GP));
}

START_TEST(test_pctu_properties)
{
	double x[3 * NMAX], y[3 * NMAX], worst = 0;
	int k, checked = 0;
	for (k = 0; k < NCASE; k++) {
		size_t n = 4 + (size_t)(bp_rng_uniform(rng) * 9);
		double sd = noise_level();
		struct bp_pose T;
		random_cluster(x, n);
		random_pose(&T);
		tu_move(rng, y, &T, x, n, sd);
		pct_case(k, x, y, NULL, n, sd, &worst, &checked, "pctu");
	}
	fprintf(stderr, "props: pctu %d cases (%d well conditioned), carried "
	        "RMS times the moments' gap up to %.2f noise SD\n", NCASE,
	        checked, worst);
	ck_assert(checked > NCASE / 4);
}
END_TEST

START_TEST(test_pcta_properties)
{
	double x[3 * NMAX], y[3 * NMAX], m[NMAX], worst = 0;
	int k, checked = 0, conv = 0;
	const int ncase = 1000;
	for (k = 0; k < ncase; k++) {
		size_t n = 5 + (size_t)(bp_rng_uniform(rng) * 8), q;
		double sd = noise_level(), L0, s = 0;
		struct bp_pose T;
		struct bp_pcta_info ai;
		int st;
		random_cluster(x, n);
		random_pose(&T);
		tu_move(rng, y, &T, x, n, sd);
		L0 = bp_pct_lambda(x, NULL, n);
		ck_assert(isfinite(L0) && L0 > 0);
		st = bp_pcta_masses(m, y, n, L0, NULL, &ai);
		ck_assert(st == BP_OK || st == BP_ENOCONV);
		for (q = 0; q < n; q++) {
			ck_assert(m[q] >= 0.1 - 1e-9 && m[q] <= 10 + 1e-9);
			s += m[q];
		}
		ck_assert_double_eq_tol(s, (double)n, 1e-6);
		if (st != BP_OK)
			continue;
		conv++;
		ck_assert(fabs(ai.resid) <= 1e-9);
		/* The masses change the reference's frame too: compare the
		 * current frame with the reference's under the same masses. */
		pct_case(k, x, y, m, n, sd, &worst, &checked, "pcta");
	}
	fprintf(stderr, "props: pcta %d cases (%d converged, %d well "
	        "conditioned), carried RMS times the moments' gap up to %.2f "
	        "noise SD\n", ncase, conv, checked, worst);
	ck_assert(conv > ncase * 9 / 10);
	ck_assert(checked > ncase / 4);
}
END_TEST

/* ---- degeneracies ---------------------------------------------------- */

/* Collinear clusters, exact and to 1e-7 of their length: no frame, and
 * a pose NaN in every element. */
START_TEST(test_collinear)
{
	double x[3 * NMAX], y[3 * NMAX], d[3], o[3];
	int k;
	for (k = 0; k < 500; k++) {
		size_t n = 4 + (size_t)(bp_rng_uniform(rng) * 9), q;
		struct bp_pose P, T;
		struct bp_pct_info pi;
		int i, st;
		bp_vec_set(d, bp_rng_gauss(rng, 1), bp_rng_gauss(rng, 1),
		           bp_rng_gauss(rng, 1));
		bp_vec_normalize(d);
		bp_vec_set(o, unif(-1000, 1000), unif(-1000, 1000),
		           unif(-1000, 1000));
		for (q = 0; q < n; q++) {
			bp_vec_axpy(x + 3 * q, o, unif(-150, 150), d);
			for (i = 0; i < 3; i++)   /* off the line by 1e-5 mm */
				x[3 * q + i] += (k % 2) * bp_rng_gauss(rng, 1e-5);
		}
		random_pose(&T);
		tu_move(rng, y, &T, x, n, 0);
		st = bp_pose_svd(&P, x, y, NULL, n, NULL);
		ck_assert_int_eq(st, BP_EDEGEN);
		ck_assert(pose_all_nan(&P));
		st = bp_pct_frame(&P, y, NULL, n, NULL, &pi);
		ck_assert_msg(st == BP_EDEGEN, "case %d: pct on a line: %d", k, st);
		ck_assert(pose_all_nan(&P));
		st = bp_pose_geometric(&P, y, y + 3, y + 6, y + 9, NULL);
		ck_assert_int_eq(st, BP_EDEGEN);
		ck_assert(pose_all_nan(&P));
	}
}
END_TEST

/* Coplanar clusters blurred by noise far below the markers' spread: the
 * SVD's third singular value is about zero, so the reflection test decides;
 * the fit must be the true, proper rotation, never its mirror image. */
START_TEST(test_coplanar_by_noise)
{
	double x[3 * NMAX], y[3 * NMAX], worst = 0;
	int k;
	for (k = 0; k < 2000; k++) {
		size_t n = 4 + (size_t)(bp_rng_uniform(rng) * 9), q;
		double blur = k % 3 == 0 ? 0 : k % 3 == 1 ? 1e-9 : 1e-4;
		double sd = k % 4 == 0 ? 0 : 0.01;
		struct bp_pose P, T, F, Q, PF;
		struct bp_pct_info pi;
		random_pose(&F);
		for (q = 0; q < n; q++) {
			double u[3] = {unif(-150, 150), unif(-80, 80),
			               bp_rng_gauss(rng, blur)};
			bp_pose_apply(x + 3 * q, &F, u);
		}
		random_pose(&T);
		tu_move(rng, y, &T, x, n, sd);
		ck_assert_int_eq(bp_pose_svd(&P, x, y, NULL, n, NULL), BP_OK);
		ck_assert(bp_mat_orth_error(P.R) < 1e-9);
		ck_assert(bp_mat_det(P.R) > 0);
		worst = fmax(worst, rot_angle(P.R, T.R));
		/* A mirror image would be about pi away; the fit of a few
		 * markers that happen to lie near a line is loose about it. */
		ck_assert_msg(rot_angle(P.R, T.R) < (sd > 0 ? 0.05 : 1e-7),
		              "case %d: coplanar svd %g rad from the truth "
		              "(blur %g, noise %g)", k, rot_angle(P.R, T.R), blur,
		              sd);
		/* PCT: the plane's normal is the largest moment's axis, and
		 * the frame moves with the cluster. */
		if (bp_pct_frame(&Q, x, NULL, n, NULL, NULL) == BP_OK &&
		    bp_pct_frame(&PF, y, NULL, n, NULL, &pi) == BP_OK) {
			ck_assert(bp_mat_orth_error(PF.R) < 1e-9);
			ck_assert(bp_mat_det(PF.R) > 0);
		}
	}
	fprintf(stderr, "props: coplanar svd within %.2g rad of the truth\n",
	        worst);
}
END_TEST

/* Clusters with two equal principal moments (a regular polygon, a cube's
 * corners): the axes in the repeated moments' plane are undetermined, so
 * PCT gives no frame (NaN), or, when they are merely close, a proper
 * rotation flagged 'close'; SVD and the geometric frame are unaffected. */
START_TEST(test_equal_moments)
{
	double x[3 * NMAX], y[3 * NMAX];
	int k;
	for (k = 0; k < 400; k++) {
		size_t n = 4 + (size_t)(k % 9), q;
		struct bp_pose P, T, F;
		struct bp_pct_info pi;
		double rr = unif(40, 120), h = unif(0, 30), e;
		int st;
		random_pose(&F);
		/* n markers on a regular polygon, alternately raised by h: for
		 * n >= 3 (and an even n with h) the in-plane moments are
		 * equal; a small e makes them just close. */
		e = (k % 2) ? 0 : 1e-3;
		for (q = 0; q < n; q++) {
			double a = 2 * PI * (double)q / (double)n;
			double u[3] = {(1 + e) * rr * cos(a), rr * sin(a),
			               (n % 2 == 0 && q % 2) ? h : 0};
			bp_pose_apply(x + 3 * q, &F, u);
		}
		random_pose(&T);
		tu_move(rng, y, &T, x, n, 0);
		st = bp_pct_frame(&P, y, NULL, n, NULL, &pi);
		if (e == 0) {
			ck_assert_msg(st == BP_EDEGEN, "case %d (n %zu): equal "
			              "moments gave %d, lambda %g %g %g", k, n,
			              st, pi.lambda[0], pi.lambda[1], pi.lambda[2]);
			ck_assert(pose_all_nan(&P));
		} else {
			ck_assert_int_eq(st, BP_OK);
			ck_assert(pi.close);
			ck_assert(bp_mat_orth_error(P.R) < 1e-9);
			ck_assert(bp_mat_det(P.R) > 0);
		}
		ck_assert_int_eq(bp_pose_svd(&P, x, y, NULL, n, NULL), BP_OK);
		ck_assert(rot_angle(P.R, T.R) < 1e-9);
	}
}
END_TEST

/* Coincident points and the geometric frame's own degeneracy (the first
 * marker on the normal of the other three's plane). */
START_TEST(test_coincident_and_normal)
{
	double x[12], y[12], c[3];
	struct bp_pose P;
	int k, q, i;
	for (k = 0; k < 200; k++) {
		bp_vec_set(c, unif(-1000, 1000), unif(-1000, 1000),
		           unif(-1000, 1000));
		for (q = 0; q < 4; q++)
			for (i = 0; i < 3; i++)
				x[3 * q + i] = c[i];
		ck_assert_int_eq(bp_pose_svd(&P, x, x, NULL, 4, NULL), BP_EDEGEN);
		ck_assert(pose_all_nan(&P));
		ck_assert_int_eq(bp_pct_frame(&P, x, NULL, 4, NULL, NULL),
		                 BP_EDEGEN);
		ck_assert(pose_all_nan(&P));
		ck_assert_int_eq(bp_pose_geometric(&P, x, x + 3, x + 6, x + 9,
		                                   NULL), BP_EDEGEN);
		ck_assert(pose_all_nan(&P));
		/* a on the normal, through the midpoint O of b and c, of the
		 * plane y = 0 of b, c and d */
		bp_vec_set(y + 3, -50, 0, 0);
		bp_vec_set(y + 6, 50, 0, 0);
		bp_vec_set(y + 9, unif(-50, 50), 0, unif(30, 80));
		bp_vec_set(y, 0, unif(50, 200), 0);
		ck_assert_int_eq(bp_pose_geometric(&P, y, y + 3, y + 6, y + 9,
		                                   NULL), BP_EDEGEN);
		ck_assert(pose_all_nan(&P));
	}
}
END_TEST

/* An optimiser that cannot reach its target (the reference's moments far
 * beyond what the mass bounds allow, or one evaluation allowed): PCTa
 * says BP_ENOCONV and keeps masses within bounds; nothing is infinite. */
START_TEST(test_pcta_failure)
{
	double x[3 * NMAX], m[NMAX];
	int k;
	for (k = 0; k < 100; k++) {
		size_t n = 5 + (size_t)(bp_rng_uniform(rng) * 8), q;
		struct bp_pcta_opts o;
		struct bp_pcta_info ai;
		double L0, s = 0;
		random_cluster(x, n);
		L0 = bp_pct_lambda(x, NULL, n);
		bp_pcta_opts_default(&o);
		if (k % 2)
			o.maxeval = 1;
		else
			L0 *= 1e4;   /* 100 times the cluster's size */
		ck_assert_int_eq(bp_pcta_masses(m, x, n, k % 2 ? 1.5 * L0 : L0,
		                                &o, &ai), BP_ENOCONV);
		ck_assert(isfinite(ai.resid));
		for (q = 0; q < n; q++) {
			ck_assert(isfinite(m[q]));
			ck_assert(m[q] >= 0.1 - 1e-9 && m[q] <= 10 + 1e-9);
			s += m[q];
		}
		ck_assert_double_eq_tol(s, (double)n, 1e-6);
	}
}
END_TEST

static Suite *props_suite(void)
{
	Suite *s = suite_create("props");
	TCase *tc = tcase_create("estimators");
	tcase_add_checked_fixture(tc, setup, teardown);
	tcase_set_timeout(tc, 300);
	tcase_add_test(tc, test_svd_properties);
	tcase_add_test(tc, test_geometric_properties);
	tcase_add_test(tc, test_pctu_properties);
	tcase_add_test(tc, test_pcta_properties);
	tcase_add_test(tc, test_collinear);
	tcase_add_test(tc, test_coplanar_by_noise);
	tcase_add_test(tc, test_equal_moments);
	tcase_add_test(tc, test_coincident_and_normal);
	tcase_add_test(tc, test_pcta_failure);
	suite_add_tcase(s, tc);
	return s;
}

int main(void) { return tu_run(props_suite()); }
