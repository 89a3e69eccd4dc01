/*
 * check_functional.c - unit tests of the functional joint centres and
 * axes (functional.h): the range of motion of known rotations; the sphere
 * fit, SCoRE and SARA exact on noise-free motion, within 1 mm (and 1 deg)
 * under 1 mm marker noise, invariant to a rigid change of the laboratory
 * (or of the frame of the points), and refusing degenerate motion (none, a
 * pure translation, too little, about the wrong number of axes) with the
 * documented status and diagnostic; and bp_symn_eig(), the 6 x 6
 * eigen-decomposition of SCoRE and SARA's normal matrix.
 *
 * The simulated trials use data/subject-male-1.8m.tsv's thigh (twelve
 * markers) and shank (four) clusters, a four-marker pelvis, 1 mm Gaussian
 * noise on every laboratory marker coordinate, and poses from
 * bp_pose_svd(), as a program would compute them.  "check_functional
 * measure" prints the accuracy table quoted in functional.h (20 trials per
 * range, mean and largest error; not part of the test run).
 */
#include "bonepose/bonepose.h"
#include "bonepose/anat.h"
#include "bonepose/functional.h"
#include "linalg.h"
#include "pose.h"
#include "bonepose/rng.h"
#include "testutil.h"

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define DEG (PI / 180)
#define NF 500

/* ---- subject geometry (data/subject-male-1.8m.tsv) ------------------- */

/* Thigh markers in the femur's anatomical frame (mm); FH = (0, 440, 0). */
static const double THIGH[12][3] = {
	{89.0, 307.7, 44.3}, {84.5, 261.3, 42.9}, {78.8, 192.7, 41.1},
	{74.3, 146.3, 39.7}, {5.6, 219.7, 115.5}, {5.8, 169.3, 110.1},
	{6.2, 104.7, 103.2}, {6.4, 54.3, 97.7},   {-69.0, 313.7, 41.3},
	{-64.5, 259.3, 39.9}, {-58.8, 198.7, 38.1}, {-54.3, 144.3, 36.7}};
/* The paper's four-marker cluster ATH1 ATH2 LTH3 PTH1. */
static const int THIGH4[4] = {0, 1, 6, 8};
static const double FH_F[3] = {0, 440, 0};
/* Shank markers in the tibia's anatomical frame. */
static const double SHANK[4][3] = {
	{32, -110, 8}, {0, -160, 52}, {-8, -260, 44}, {-62, -170, -5}};
/* Pelvis markers (LASI, RASI, LPSI, RPSI) in the pelvic frame, and the
 * right hip centre in it (Harrington's for PW 240, PD 170). */
static const double PELVIS[4][3] = {
	{0, 0, -120}, {0, 0, 120}, {-160, 30, -45}, {-160, 30, 45}};
static const double HJC_P[3] = {-50.7, -82.9, 86.5};
/* The knee's true axis in the femur frame: through P0 along AX (unit),
 * slightly oblique; the tibia frame at zero flexion is T0 in the femur's. */
static const double P0[3] = {3, -5, 0};
static double AX[3];
static struct bp_pose T0;

static struct bp_rng *rng;

static void setup(void)
{
	rng = bp_rng_new(20061015);
	bp_vec_set(AX, 0.05, -0.03, 1);
	bp_vec_normalize(AX);
	bp_mat_rot_y(T0.R, 3 * DEG);
	bp_vec_set(T0.o, 0, -45, 2);
}

static void teardown(void) { bp_rng_free(rng); }

/* ---- simulation ------------------------------------------------------ */

static void noisy(double *y, const struct bp_pose *P, const double *x,
                  size_t n, double sd)
{
	tu_move(rng, y, P, x, n, sd);
}

/* The estimated pose of a cluster: bp_pose_svd() from its local layout
 * (NaN if that failed, which these clusters never make it do).  The
 * simulation asserts nothing, so that measure() can run it outside a
 * test. */
static void estimate(struct bp_pose *P, const double *local,
                     const double *lab, size_t n)
{
	bp_pose_svd(P, local, lab, NULL, n, NULL);
}

struct hip_motion {
	double flex, abd, rot; /* rad: amplitudes (half ranges) */
	double trans;          /* mm: amplitude of a translation of the
	                          thigh relative to the pelvis */
	double noise;          /* mm: SD on every lab coordinate */
	int nthigh;            /* 12, or 4 (the paper's cluster) */
};

static void hip_default(struct hip_motion *m, double range)
{
	m->flex = m->abd = 0.5 * range;
	m->rot = 5 * DEG;
	m->trans = 0;
	m->noise = 1;
	m->nthigh = 12;
}

/*
 * A hip calibration trial of n frames: the pelvis swaying a little in the
 * laboratory lab; the femur turning about HJC_P with flexion, abduction
 * and axial rotation at incommensurate frequencies (flexion three cycles),
 * so that the motion fills a square of 2 * amplitude on each side.
 * Outputs (each may be NULL): the estimated pelvis and thigh poses, the
 * thigh markers in the estimated pelvic frame (n x nthigh x 3), and the
 * true pelvis poses.
 */
static void hip_trial(const struct hip_motion *m, const struct bp_pose *lab,
                      size_t n, struct bp_pose *pel, struct bp_pose *thi,
                      double *v, struct bp_pose *pel_true)
{
	double tl[12][3], pl[4][3], ty[12][3], py[4][3];
	size_t k;
	int j, nt = m->nthigh;
	for (j = 0; j < nt; j++)
		bp_vec_copy(tl[j], THIGH[nt == 4 ? THIGH4[j] : j]);
	memcpy(pl, PELVIS, sizeof pl);
	for (k = 0; k < n; k++) {
		double t = (double)k / (double)(n - 1), A[9], B[9], C[9], d[3];
		struct bp_pose P, Psway, rel, F;
		/* Pelvis: +-3 deg about Y, +-2 about Z, a few cm of sway. */
		bp_mat_rot_y(A, 3 * DEG * sin(2 * PI * t));
		bp_mat_rot_z(B, 2 * DEG * sin(2 * PI * 1.3 * t));
		bp_mat_mul(Psway.R, A, B);
		bp_vec_set(Psway.o, 20 * sin(2 * PI * t), 5 * sin(4 * PI * t),
		           10 * cos(2 * PI * t));
		bp_pose_compose(&P, lab, &Psway);
		/* Femur in the pelvis: about HJC_P. */
		bp_mat_rot_z(A, m->flex * sin(2 * PI * 3 * t));
		bp_mat_rot_x(B, m->abd * sin(2 * PI * 3 * 1.618 * t + 0.5));
		bp_mat_mul(C, A, B);
		bp_mat_rot_y(A, m->rot * sin(2 * PI * 2.3 * t + 1));
		bp_mat_mul(rel.R, C, A);
		bp_mat_vec(d, rel.R, FH_F);
		bp_vec_sub(rel.o, HJC_P, d);
		rel.o[0] += m->trans * sin(2 * PI * 2 * t);
		rel.o[1] += 0.5 * m->trans * sin(2 * PI * 3 * t);
		rel.o[2] += 0.3 * m->trans * cos(2 * PI * t);
		bp_pose_compose(&F, &P, &rel);
		noisy(&py[0][0], &P, &pl[0][0], 4, m->noise);
		noisy(&ty[0][0], &F, &tl[0][0], (size_t)nt, m->noise);
		if (pel_true)
			pel_true[k] = P;
		if (pel || v) {
			struct bp_pose Pe;
			estimate(&Pe, &pl[0][0], &py[0][0], 4);
			if (pel)
				pel[k] = Pe;
			if (v)
				for (j = 0; j < nt; j++) {
					double *q = v + 3 * (k * (size_t)nt +
					                     (size_t)j);
					bp_pose_apply_inv(q, &Pe, ty[j]);
				}
		}
		if (thi)
			estimate(thi + k, &tl[0][0], &ty[0][0], (size_t)nt);
	}
}

struct knee_motion {
	double range;  /* rad: knee flexion from 0 to range */
	double rot;    /* rad: amplitude of an axial rotation of the tibia
	                  (about its long axis) added to the hinge */
	double trans;  /* mm: amplitude of a translation instead of rotation */
	double noise;  /* mm */
	int nthigh;    /* 4 (the paper's cluster), else 12 */
};

/*
 * A knee trial: the femur swinging +-20 deg about its head (fixed in the
 * laboratory lab), the tibia flexing about the line P0 + s AX of the
 * femur frame from 0 to range (two cycles), optionally turning about its
 * long axis too.  Outputs: estimated femur and tibia poses.
 */
static void knee_trial(const struct knee_motion *m, const struct bp_pose *lab,
                       size_t n, struct bp_pose *fem, struct bp_pose *tib)
{
	double tl[12][3], ty[12][3], sy[4][3], fhlab[3] = {0, 900, 100};
	size_t k;
	int j, nt = m->nthigh == 4 ? 4 : 12;
	for (j = 0; j < nt; j++)
		bp_vec_copy(tl[j], THIGH[nt == 4 ? THIGH4[j] : j]);
	for (k = 0; k < n; k++) {
		double t = (double)k / (double)(n - 1), A[9], B[9], d[3];
		double yax[3];
		double q = 0.5 * m->range * (1 - cos(2 * PI * 2 * t));
		struct bp_pose Fl, F, H, X, rel, T;
		bp_mat_rot_z(A, 20 * DEG * sin(2 * PI * 1.5 * t));
		bp_mat_rot_x(B, 3 * DEG * sin(2 * PI * 0.7 * t));
		bp_mat_mul(Fl.R, A, B);
		bp_mat_vec(d, Fl.R, FH_F);
		bp_vec_sub(Fl.o, fhlab, d);
		bp_pose_compose(&F, lab, &Fl);
		/* Hinge about the line through P0 along AX (flexion turns the
		 * shank backwards: a negative angle about a rightward axis). */
		bp_mat_rot_axis(H.R, AX, -q);
		bp_mat_vec(d, H.R, P0);
		bp_vec_sub(H.o, P0, d);
		/* An axial rotation about the tibia's long axis, through P0. */
		bp_vec_set(yax, 0, 1, 0);
		bp_mat_rot_axis(X.R, yax, m->rot * sin(2 * PI * 2.7 * t));
		bp_mat_vec(d, X.R, P0);
		bp_vec_sub(X.o, P0, d);
		X.o[0] += m->trans * sin(2 * PI * 2 * t);
		X.o[1] += 0.5 * m->trans * cos(2 * PI * 3 * t);
		bp_pose_compose(&T, &H, &X);
		bp_pose_compose(&rel, &T, &T0);
		bp_pose_compose(&T, &F, &rel);
		noisy(&ty[0][0], &F, &tl[0][0], (size_t)nt, m->noise);
		noisy(&sy[0][0], &T, &SHANK[0][0], 4, m->noise);
		estimate(fem + k, &tl[0][0], &ty[0][0], (size_t)nt);
		estimate(tib + k, &SHANK[0][0], &sy[0][0], 4);
	}
}

/* The laboratory of most tests: turned 25 deg about the vertical, tilted
 * 4 deg, and moved; the subject's right stays near +Z. */
static void lab_pose(struct bp_pose *L)
{
	double A[9], B[9];
	bp_mat_rot_y(A, 25 * DEG);
	bp_mat_rot_x(B, 4 * DEG);
	bp_mat_mul(L->R, A, B);
	bp_vec_set(L->o, 1500, 80, -400);
}

/* A rigid change of laboratory applied to n poses. */
static void relabel(struct bp_pose *out, const struct bp_pose *G,
                    const struct bp_pose *in, size_t n)
{
	size_t k;
	for (k = 0; k < n; k++)
		bp_pose_compose(out + k, G, in + k);
}

static void change_pose(struct bp_pose *G)
{
	double ax[3] = {-2, 1, 0.5};
	bp_vec_normalize(ax);
	bp_mat_rot_axis(G->R, ax, 0.6);
	bp_vec_set(G->o, -700, 350, 2100);
}

/* Distance from x to the line p + s a (a unit). */
static double line_dist(const double x[3], const double p[3],
                        const double a[3])
{
	double d[3];
	bp_vec_sub(d, x, p);
	bp_vec_axpy(d, d, -bp_vec_dot(d, a), a);
	return bp_vec_norm(d);
}

static double angle(const double a[3], const double b[3])
{
	double c[3];
	bp_vec_cross(c, a, b);
	return atan2(bp_vec_norm(c), bp_vec_dot(a, b));
}

static struct bp_pose *poses(size_t n)
{
	struct bp_pose *p = malloc(n * sizeof *p);
	if (!p)
		abort();
	return p;
}

/* ---- the 6 x 6 eigen-decomposition (linalg.h) ----------------------- */

/* A V = V diag(w) and V^T V = I to rounding, w increasing. */
static void check_eig(const double *A, int n)
{
	double V[64], w[8];
	int i, j, k;
	ck_assert_int_eq(bp_symn_eig(A, n, w, V), BP_OK);
	for (i = 0; i + 1 < n; i++)
		ck_assert_double_le(w[i], w[i + 1]);
	for (i = 0; i < n; i++)
		for (j = 0; j < n; j++) {
			double av = 0, vtv = 0;
			for (k = 0; k < n; k++) {
				av += A[n * i + k] * V[n * k + j];
				vtv += V[n * k + i] * V[n * k + j];
			}
			ck_assert_double_eq_tol(av, V[n * i + j] * w[j], 1e-11);
			ck_assert_double_eq_tol(vtv, i == j, 1e-13);
		}
}

/* Random symmetric matrices of orders 1 to 8 (elements of SD 10), and
 * diagonal ones with a zero and a repeated eigenvalue, slightly coupled. */
START_TEST(test_symn_eig)
{
	double A[64], w[8], V[64];
	int n, i, j, trial;
	for (n = 1; n <= BP_SYMN_MAX; n++) {
		for (trial = 0; trial < 3; trial++) {
			for (i = 0; i < n; i++)
				for (j = i; j < n; j++)
					A[n * i + j] = A[n * j + i] =
					    bp_rng_gauss(rng, 10);
			check_eig(A, n);
		}
		for (i = 0; i < n * n; i++)
			A[i] = 0;
		for (i = 0; i < n; i++)
			A[n * i + i] = i == 0 ? 0 : i < 3 ? 2 : i;
		if (n > 1)
			A[1] = A[n] = 1e-3;
		check_eig(A, n);
	}
	ck_assert_int_eq(bp_symn_eig(A, 0, w, V), BP_EINVAL);
	ck_assert_int_eq(bp_symn_eig(A, BP_SYMN_MAX + 1, w, V), BP_EINVAL);
	A[1] = NAN;
	ck_assert_int_eq(bp_symn_eig(A, 3, w, V), BP_EINVAL);
	ck_assert(isnan(w[0]) && isnan(w[2]) && isnan(V[8]));
}
END_TEST

/* ---- range of motion ------------------------------------------------- */

/* 2 sqrt(2) times the SD (about their mean) of n angles. */
static double spread(const double *x, size_t n)
{
	double m = 0, v = 0;
	size_t k;
	for (k = 0; k < n; k++)
		m += x[k] / (double)n;
	for (k = 0; k < n; k++)
		v += (x[k] - m) * (x[k] - m) / (double)n;
	return 2 * sqrt(2 * v);
}

/* Rotations about one axis u, angles on a uniform grid in [-20, 20] deg,
 * around an offset Q0: each deviation from the mean is (theta - mean) u,
 * so the range is the spread of the angles. */
START_TEST(test_rom_one_axis)
{
	double u[3] = {0.3, -0.5, 0.8}, ax0[3] = {1, 1, 0}, Q0[9], R[9];
	double *Q = malloc(9 * 201 * sizeof *Q), th[201], col[3];
	struct bp_rom rom;
	int k;
	ck_assert_ptr_nonnull(Q);
	bp_vec_normalize(u);
	bp_vec_normalize(ax0);
	bp_mat_rot_axis(Q0, ax0, 1.1);
	for (k = 0; k < 201; k++) {
		th[k] = (-20 + 0.2 * k) * DEG;
		bp_mat_rot_axis(R, u, th[k]);
		bp_mat_mul(Q + 9 * k, R, Q0);
	}
	ck_assert_int_eq(bp_functional_rom(&rom, Q, 201), BP_OK);
	ck_assert_uint_eq(rom.nframes, 201);
	ck_assert_double_eq_tol(rom.range[0], spread(th, 201), 1e-12);
	/* A sinusoid's peak-to-peak for a uniform grid is 0.82 of its width. */
	ck_assert_double_eq_tol(rom.range[0], 40 * DEG * sqrt(2.0 / 3),
	                        0.2 * DEG);
	/* The other two: the square root of rounding errors. */
	ck_assert_double_lt(rom.range[1], 1e-7);
	ck_assert_double_lt(rom.range[2], 1e-7);
	bp_mat_col(col, rom.axis, 0);
	ck_assert_double_eq_tol(fabs(bp_vec_dot(col, u)), 1, 1e-12);
	ck_assert_double_eq_tol(bp_mat_det(rom.axis), 1, 1e-12);
	/* A frame left out (the first, so the rest stay in order). */
	Q[4] = NAN;
	ck_assert_int_eq(bp_functional_rom(&rom, Q, 201), BP_OK);
	ck_assert_uint_eq(rom.nframes, 200);
	ck_assert_double_eq_tol(rom.range[0], spread(th + 1, 200), 1e-12);
	free(Q);
}
END_TEST

/* Two independent grids about two axes: the ranges, in decreasing order,
 * match the two spreads (to the small coupling of composed rotations). */
START_TEST(test_rom_two_axes)
{
	double *Q = malloc(9 * 41 * 41 * sizeof *Q), A[9], B[9];
	double x[3] = {1, 0, 0}, z[3] = {0, 0, 1}, col[3], gz[41], gx[41];
	struct bp_rom rom;
	int i, j;
	ck_assert_ptr_nonnull(Q);
	for (i = 0; i < 41; i++) {
		gz[i] = (-15 + 0.75 * i) * DEG;
		gx[i] = (-5 + 0.25 * i) * DEG;
	}
	for (i = 0; i < 41; i++)
		for (j = 0; j < 41; j++) {
			bp_mat_rot_axis(A, z, gz[i]);
			bp_mat_rot_axis(B, x, gx[j]);
			bp_mat_mul(Q + 9 * (41 * i + j), A, B);
		}
	ck_assert_int_eq(bp_functional_rom(&rom, Q, 41 * 41), BP_OK);
	ck_assert_double_eq_tol(rom.range[0], spread(gz, 41), 0.2 * DEG);
	ck_assert_double_eq_tol(rom.range[1], spread(gx, 41), 0.2 * DEG);
	/* Composing the two turns tilts the axis by up to their product. */
	ck_assert_double_lt(rom.range[2], 1 * DEG);
	bp_mat_col(col, rom.axis, 0);
	ck_assert_double_gt(fabs(bp_vec_dot(col, z)), 0.999);
	bp_mat_col(col, rom.axis, 1);
	ck_assert_double_gt(fabs(bp_vec_dot(col, x)), 0.999);
	ck_assert(bp_mat_orth_error(rom.axis) < 1e-12);
	free(Q);
}
END_TEST

START_TEST(test_rom_invalid)
{
	double Q[9 * 4], u[3] = {0, 1, 0};
	struct bp_rom rom;
	int k;
	for (k = 0; k < 9 * 4; k++)
		Q[k] = NAN;
	ck_assert_int_eq(bp_functional_rom(&rom, Q, 4), BP_EINVAL);
	ck_assert(isnan(rom.range[0]) && isnan(rom.axis[0]));
	ck_assert_int_eq(bp_functional_rom(&rom, Q, 0), BP_EINVAL);
	/* Four quarter turns about one axis: their average has rank one and
	 * no mean rotation. */
	for (k = 0; k < 4; k++)
		bp_mat_rot_axis(Q + 9 * k, u, k * PI / 2);
	ck_assert_int_eq(bp_functional_rom(&rom, Q, 4), BP_EDEGEN);
	ck_assert(isnan(rom.range[1]));
	/* Deviations of a half turn from the mean still measure: two frames
	 * at rest and one turned by pi average to a rotation nearest the
	 * identity; the deviations are 0, 0 and pi about u, of SD
	 * pi sqrt(2) / 3, so the range is 4 pi / 3. */
	bp_mat_identity(Q);
	bp_mat_identity(Q + 9);
	bp_mat_rot_axis(Q + 18, u, PI);
	ck_assert_int_eq(bp_functional_rom(&rom, Q, 3), BP_OK);
	ck_assert_double_eq_tol(rom.range[0], 4 * PI / 3, 1e-9);
	ck_assert_double_lt(rom.range[1], 1e-9);
	ck_assert_double_eq_tol(fabs(rom.axis[3]), 1, 1e-9);
}
END_TEST

/* ---- sphere fit ------------------------------------------------------ */

START_TEST(test_sphere_exact)
{
	struct hip_motion m;
	struct bp_pose L, *Ptrue = poses(NF);
	double *v = malloc(3 * NF * 12 * sizeof *v), c[3], r[12], d[3];
	struct bp_sphere_info info;
	struct bp_functional_opts o;
	int j, bias;
	ck_assert_ptr_nonnull(v);
	lab_pose(&L);
	hip_default(&m, 30 * DEG);
	m.noise = 0;
	hip_trial(&m, &L, NF, NULL, NULL, v, Ptrue);
	bp_functional_opts_default(&o);
	for (bias = 0; bias <= 1; bias++) {
		o.bias = bias;
		ck_assert_int_eq(
		    bp_functional_sphere(c, r, v, NF, 12, &o, &info), BP_OK);
		ck_assert_double_lt(bp_vec_dist(c, HJC_P), 1e-8);
		for (j = 0; j < 12; j++) {
			bp_vec_sub(d, THIGH[j], FH_F);
			ck_assert_double_eq_tol(r[j], bp_vec_norm(d), 1e-8);
		}
		ck_assert_double_lt(info.rms, 1e-8);
		ck_assert_double_lt(info.sigma, 1e-6);
		ck_assert_uint_eq(info.nframes, NF);
		ck_assert_uint_eq(info.npoints, NF * 12);
		ck_assert(info.eig[0] > 0 && info.eig[0] <= info.eig[1]);
		/* The motion fills 30 x 30 deg, plus +-5 deg of rotation (to
		 * which composing flexion and abduction adds a few). */
		ck_assert_double_eq_tol(info.rom.range[0], 30 * DEG, 1.5 * DEG);
		ck_assert_double_eq_tol(info.rom.range[1], 30 * DEG, 1.5 * DEG);
		ck_assert_double_eq_tol(info.rom.range[2], 11 * DEG, 2 * DEG);
	}
	free(v);
	free(Ptrue);
}
END_TEST

/*
 * The thigh markers in the estimated pelvic frame carry, besides their own
 * 1 mm, the pelvis pose's error (about 2 mm at the thigh, the same for all
 * markers of a frame), which is neither isotropic nor independent as the
 * bias compensation assumes: the sphere fit needs more frames than SCoRE
 * for the same accuracy, 1000 for 1 mm at 30 deg with a margin (0.45 mm
 * typical and 1.0 mm at worst in 40 trials of 500 frames; 0.32 and 0.66 mm
 * with 1000).
 */
#define NS (2 * NF)
START_TEST(test_sphere_noise)
{
	struct hip_motion m;
	struct bp_pose L;
	double *v = malloc(3 * NS * 12 * sizeof *v), c[3], r[12], d[3], cg[3];
	struct bp_sphere_info info, ig;
	struct bp_functional_opts o;
	int j;
	ck_assert_ptr_nonnull(v);
	lab_pose(&L);
	hip_default(&m, 30 * DEG);
	hip_trial(&m, &L, NS, NULL, NULL, v, NULL);
	ck_assert_int_eq(bp_functional_sphere(c, r, v, NS, 12, NULL, &info),
	                 BP_OK);
	ck_assert_double_lt(bp_vec_dist(c, HJC_P), 1.0);
	for (j = 0; j < 12; j++) {
		bp_vec_sub(d, THIGH[j], FH_F);
		ck_assert_double_eq_tol(r[j], bp_vec_norm(d), 1.0);
	}
	/* The residual and the estimated noise: the thigh markers' 1 mm plus
	 * the pelvis pose's error carried to the thigh. */
	ck_assert(info.rms > 0.5 && info.rms < 3);
	ck_assert(info.sigma > 0.8 && info.sigma < 3);
	ck_assert(info.iterations >= 2 && info.iterations < 100);
	/* Without the compensation the same data give a worse centre. */
	bp_functional_opts_default(&o);
	o.bias = 0;
	ck_assert_int_eq(bp_functional_sphere(cg, NULL, v, NS, 12, &o, &ig),
	                 BP_OK);
	ck_assert(ig.sigma == 0);
	ck_assert_int_eq(ig.iterations, 0);
	ck_assert_double_gt(bp_vec_dist(cg, HJC_P), bp_vec_dist(c, HJC_P));
	/* A known noise SD: one solve, close to the estimated one's. */
	o.bias = 1;
	o.noise_sd = info.sigma;
	ck_assert_int_eq(bp_functional_sphere(cg, NULL, v, NS, 12, &o, &ig),
	                 BP_OK);
	ck_assert_int_eq(ig.iterations, 1);
	ck_assert_double_eq_tol(ig.sigma, info.sigma, 1e-12);
	ck_assert_double_lt(bp_vec_dist(cg, c), 1e-6);
	free(v);
}
END_TEST

/* Missing markers: every marker gone in a third of the frames, one never
 * seen; the fit still holds and that marker's radius is NaN. */
START_TEST(test_sphere_missing)
{
	struct hip_motion m;
	struct bp_pose L;
	double *v = malloc(3 * NS * 12 * sizeof *v), c[3], r[12];
	struct bp_sphere_info info;
	size_t k, kept = 0;
	int j;
	ck_assert_ptr_nonnull(v);
	lab_pose(&L);
	hip_default(&m, 30 * DEG);
	hip_trial(&m, &L, NS, NULL, NULL, v, NULL);
	for (k = 0; k < NS; k++)
		for (j = 0; j < 12; j++)
			if ((k + (size_t)j) % 3 == 0 || j == 5)
				v[3 * (k * 12 + (size_t)j) + (k % 3)] = NAN;
			else
				kept++;
	ck_assert_int_eq(bp_functional_sphere(c, r, v, NS, 12, NULL, &info),
	                 BP_OK);
	ck_assert_double_lt(bp_vec_dist(c, HJC_P), 1.0);
	ck_assert(isnan(r[5]) && isfinite(r[4]));
	ck_assert_uint_eq(info.npoints, kept);
	ck_assert_uint_eq(info.nframes, NS);
	free(v);
}
END_TEST

/* The fit commutes with a rigid change of the points' frame. */
START_TEST(test_sphere_invariance)
{
	struct hip_motion m;
	struct bp_pose L, G;
	double *v = malloc(3 * NF * 12 * sizeof *v), *v2 = malloc(3 * NF * 12 *
	                                                           sizeof *v2);
	double c[3], c2[3], gc[3], r[12], r2[12];
	struct bp_sphere_info i1, i2;
	size_t q;
	int j;
	ck_assert_ptr_nonnull(v);
	ck_assert_ptr_nonnull(v2);
	lab_pose(&L);
	change_pose(&G);
	hip_default(&m, 30 * DEG);
	hip_trial(&m, &L, NF, NULL, NULL, v, NULL);
	for (q = 0; q < NF * 12; q++)
		bp_pose_apply(v2 + 3 * q, &G, v + 3 * q);
	ck_assert_int_eq(bp_functional_sphere(c, r, v, NF, 12, NULL, &i1),
	                 BP_OK);
	ck_assert_int_eq(bp_functional_sphere(c2, r2, v2, NF, 12, NULL, &i2),
	                 BP_OK);
	bp_pose_apply(gc, &G, c);
	ck_assert_double_lt(bp_vec_dist(gc, c2), 1e-8);
	for (j = 0; j < 12; j++)
		ck_assert_double_eq_tol(r[j], r2[j], 1e-8);
	ck_assert_double_eq_tol(i1.rms, i2.rms, 1e-9);
	ck_assert_double_eq_tol(i1.sigma, i2.sigma, 1e-9);
	for (j = 0; j < 3; j++)
		ck_assert_double_eq_tol(i1.rom.range[j], i2.rom.range[j], 1e-9);
	free(v);
	free(v2);
}
END_TEST

/* Refused motion: the status, NaN outputs, and the range diagnostic. */
static void sphere_refused(const struct hip_motion *m, double rom1_lo,
                           double rom1_hi, const struct bp_functional_opts *o)
{
	struct bp_pose L;
	double *v = malloc(3 * NF * 12 * sizeof *v), c[3], r[12];
	struct bp_sphere_info info;
	ck_assert_ptr_nonnull(v);
	lab_pose(&L);
	hip_trial(m, &L, NF, NULL, NULL, v, NULL);
	ck_assert_int_eq(bp_functional_sphere(c, r, v, NF, 12, o, &info),
	                 BP_EDEGEN);
	ck_assert(isnan(c[0]) && isnan(c[1]) && isnan(c[2]));
	ck_assert(isnan(r[0]) && isnan(r[11]) && isnan(info.rms));
	if (rom1_hi > 0) {
		ck_assert_double_ge(info.rom.range[1], rom1_lo);
		ck_assert_double_le(info.rom.range[1], rom1_hi);
	}
	free(v);
}

START_TEST(test_sphere_degenerate)
{
	struct hip_motion m;
	struct bp_functional_opts o;
	double v[3 * 2 * 3] = {0}, c[3];
	/* No motion: the range is the pose noise, a fraction of a degree. */
	hip_default(&m, 0);
	m.rot = 0;
	sphere_refused(&m, 0, 2 * DEG, NULL);
	/* A pure translation, 20 mm: no rotation either. */
	m.trans = 20;
	sphere_refused(&m, 0, 2 * DEG, NULL);
	/* Below the threshold: 8 deg each way. */
	hip_default(&m, 8 * DEG);
	sphere_refused(&m, 7 * DEG, 9 * DEG, NULL);
	/* Flexion, 40 deg, with +-3 deg of axial rotation: nearly a hinge,
	 * the centre ill-determined along its axis; the second range is the
	 * 6 deg of axial rotation. */
	hip_default(&m, 40 * DEG);
	m.abd = 0;
	m.rot = 3 * DEG;
	sphere_refused(&m, 5 * DEG, 7 * DEG, NULL);
	/* Let any range through: a noise-free translation leaves a singular
	 * scatter matrix. */
	bp_functional_opts_default(&o);
	o.min_rom = 0;
	hip_default(&m, 0);
	m.rot = 0;
	m.trans = 20;
	m.noise = 0;
	sphere_refused(&m, 0, 0, &o);
	/* Invalid: too few markers, infinite coordinates, options. */
	ck_assert_int_eq(bp_functional_sphere(c, NULL, v, 3, 2, NULL, NULL),
	                 BP_EINVAL);
	ck_assert(isnan(c[0]));
	v[4] = INFINITY;
	ck_assert_int_eq(bp_functional_sphere(c, NULL, v, 2, 3, NULL, NULL),
	                 BP_EINVAL);
	v[4] = 0;
	o.noise_sd = -1;
	ck_assert_int_eq(bp_functional_sphere(c, NULL, v, 2, 3, &o, NULL),
	                 BP_EINVAL);
	bp_functional_opts_default(&o);
	o.tol = 0;
	ck_assert_int_eq(bp_functional_sphere(c, NULL, v, 2, 3, &o, NULL),
	                 BP_EINVAL);
	/* Three coincident markers: the rotation cannot be measured. */
	ck_assert_int_eq(bp_functional_sphere(c, NULL, v, 2, 3, NULL, NULL),
	                 BP_EDEGEN);
}
END_TEST

/* ---- SCoRE ----------------------------------------------------------- */

START_TEST(test_score_exact)
{
	struct hip_motion m;
	struct bp_pose L, *pel = poses(NF), *thi = poses(NF), *Pt = poses(NF);
	struct bp_score s;
	double lab[3] = {0, 0, 0}, q[3];
	size_t k;
	lab_pose(&L);
	hip_default(&m, 30 * DEG);
	m.noise = 0;
	hip_trial(&m, &L, NF, pel, thi, NULL, Pt);
	ck_assert_int_eq(bp_functional_score(&s, pel, thi, NF, NULL), BP_OK);
	ck_assert_double_lt(bp_vec_dist(s.c1, HJC_P), 1e-8);
	ck_assert_double_lt(bp_vec_dist(s.c2, FH_F), 1e-8);
	ck_assert_double_lt(s.rms, 1e-8);
	for (k = 0; k < NF; k++) {
		bp_pose_apply(q, Pt + k, HJC_P);
		bp_vec_axpy(lab, lab, 1.0 / NF, q);
	}
	ck_assert_double_lt(bp_vec_dist(s.lab, lab), 1e-8);
	ck_assert_uint_eq(s.nframes, NF);
	/* Singular values: three near sqrt(2), three the motion's spread. */
	ck_assert(s.sv[0] >= s.sv[1] && s.sv[4] >= s.sv[5] && s.sv[5] > 0.01);
	ck_assert_double_gt(s.sv[2], 1.3);
	ck_assert_double_lt(s.sv[3], 0.3);
	ck_assert_double_eq_tol(s.rom.range[1], 30 * DEG, 1.5 * DEG);
	free(pel);
	free(thi);
	free(Pt);
}
END_TEST

START_TEST(test_score_noise)
{
	struct hip_motion m;
	struct bp_pose L, *pel = poses(NF), *thi = poses(NF), *Pt = poses(NF);
	struct bp_score s;
	double lab[3] = {0, 0, 0}, q[3];
	size_t k;
	lab_pose(&L);
	hip_default(&m, 30 * DEG);
	hip_trial(&m, &L, NF, pel, thi, NULL, Pt);
	/* A few frames lost. */
	pel[10].o[1] = NAN;
	thi[20].R[3] = NAN;
	ck_assert_int_eq(bp_functional_score(&s, pel, thi, NF, NULL), BP_OK);
	ck_assert_uint_eq(s.nframes, NF - 2);
	ck_assert_double_lt(bp_vec_dist(s.c1, HJC_P), 1.0);
	ck_assert_double_lt(bp_vec_dist(s.c2, FH_F), 1.0);
	for (k = 0; k < NF; k++) {
		bp_pose_apply(q, Pt + k, HJC_P);
		bp_vec_axpy(lab, lab, 1.0 / NF, q);
	}
	ck_assert_double_lt(bp_vec_dist(s.lab, lab), 1.0);
	ck_assert(s.rms > 0.3 && s.rms < 3);
	free(pel);
	free(thi);
	free(Pt);
}
END_TEST

START_TEST(test_score_invariance)
{
	struct hip_motion m;
	struct bp_pose L, G, *pel = poses(NF), *thi = poses(NF),
	                     *pel2 = poses(NF), *thi2 = poses(NF);
	struct bp_score s, s2;
	double gl[3];
	int i;
	lab_pose(&L);
	change_pose(&G);
	hip_default(&m, 30 * DEG);
	hip_trial(&m, &L, NF, pel, thi, NULL, NULL);
	relabel(pel2, &G, pel, NF);
	relabel(thi2, &G, thi, NF);
	ck_assert_int_eq(bp_functional_score(&s, pel, thi, NF, NULL), BP_OK);
	ck_assert_int_eq(bp_functional_score(&s2, pel2, thi2, NF, NULL), BP_OK);
	ck_assert_double_lt(bp_vec_dist(s.c1, s2.c1), 1e-8);
	ck_assert_double_lt(bp_vec_dist(s.c2, s2.c2), 1e-8);
	bp_pose_apply(gl, &G, s.lab);
	ck_assert_double_lt(bp_vec_dist(gl, s2.lab), 1e-8);
	ck_assert_double_eq_tol(s.rms, s2.rms, 1e-9);
	for (i = 0; i < 6; i++)
		ck_assert_double_eq_tol(s.sv[i], s2.sv[i], 1e-12);
	for (i = 0; i < 3; i++)
		ck_assert_double_eq_tol(s.rom.range[i], s2.rom.range[i], 1e-12);
	free(pel);
	free(thi);
	free(pel2);
	free(thi2);
}
END_TEST

static void score_refused(const struct hip_motion *m, double lo, double hi,
                          const struct bp_functional_opts *o)
{
	struct bp_pose L, *pel = poses(NF), *thi = poses(NF);
	struct bp_score s;
	lab_pose(&L);
	hip_trial(m, &L, NF, pel, thi, NULL, NULL);
	ck_assert_int_eq(bp_functional_score(&s, pel, thi, NF, o), BP_EDEGEN);
	ck_assert(isnan(s.c1[0]) && isnan(s.c2[2]) && isnan(s.lab[1]) &&
	          isnan(s.rms));
	ck_assert_uint_eq(s.nframes, NF);
	ck_assert(isfinite(s.sv[5]));
	if (hi > 0) {
		ck_assert_double_ge(s.rom.range[1], lo);
		ck_assert_double_le(s.rom.range[1], hi);
	}
	free(pel);
	free(thi);
}

START_TEST(test_score_degenerate)
{
	struct hip_motion m;
	struct bp_functional_opts o;
	struct bp_pose p[2];
	struct bp_score s;
	hip_default(&m, 0);
	m.rot = 0;
	score_refused(&m, 0, 2 * DEG, NULL);
	m.trans = 20;
	score_refused(&m, 0, 2 * DEG, NULL);
	hip_default(&m, 8 * DEG);
	score_refused(&m, 7 * DEG, 9 * DEG, NULL);
	hip_default(&m, 40 * DEG);
	m.abd = 0;
	m.rot = 3 * DEG;
	score_refused(&m, 5 * DEG, 7 * DEG, NULL);
	/* Any range let through: without noise, no motion leaves the normal
	 * matrix singular. */
	bp_functional_opts_default(&o);
	o.min_rom = 0;
	hip_default(&m, 0);
	m.rot = 0;
	m.noise = 0;
	score_refused(&m, 0, 0, &o);
	/* No usable frame; bad options. */
	bp_pose_set_nan(p);
	bp_pose_identity(p + 1);
	ck_assert_int_eq(bp_functional_score(&s, p, p + 1, 1, NULL), BP_EINVAL);
	ck_assert(isnan(s.c1[0]) && s.nframes == 0);
	ck_assert_int_eq(bp_functional_score(&s, p, p + 1, 0, NULL), BP_EINVAL);
	o.min_rom = -1;
	ck_assert_int_eq(bp_functional_score(&s, p + 1, p + 1, 1, &o),
	                 BP_EINVAL);
}
END_TEST

/* ---- SARA ------------------------------------------------------------ */

/* The true axis in the tibia frame: T0^-1 of the femur-frame line. */
static void tibia_axis(double p[3], double a[3])
{
	bp_pose_apply_inv(p, &T0, P0);
	bp_mat_tvec(a, T0.R, AX);
}

static void sara_opts(struct bp_functional_opts *o)
{
	bp_functional_opts_default(o);
	o->side = BP_RIGHT;
	o->half_length = 47;
}

START_TEST(test_sara_exact)
{
	struct knee_motion m = {40 * DEG, 0, 0, 0, 12};
	struct bp_pose L, *fem = poses(NF), *tib = poses(NF);
	struct bp_functional_opts o;
	struct bp_sara s;
	double pt[3], at[3], near[3], d[3];
	lab_pose(&L);
	knee_trial(&m, &L, NF, fem, tib);
	sara_opts(&o);
	ck_assert_int_eq(bp_functional_sara(&s, fem, tib, NF, &o), BP_OK);
	/* The axis, pointing to the right (lateral) on this right knee. */
	ck_assert_double_lt(angle(s.axis1, AX), 1e-9);
	tibia_axis(pt, at);
	ck_assert_double_lt(angle(s.axis2, at), 1e-9);
	/* The point nearest the reference (the origin): the foot of the
	 * perpendicular from the origin to the line. */
	bp_vec_axpy(near, P0, -bp_vec_dot(P0, AX), AX);
	ck_assert_double_lt(bp_vec_dist(s.c1, near), 1e-7);
	bp_pose_apply_inv(d, &T0, near);
	ck_assert_double_lt(bp_vec_dist(s.c2, d), 1e-7);
	/* The two points 47 mm either side, lateral at +Z. */
	bp_vec_axpy(d, near, 47, AX);
	ck_assert_double_lt(bp_vec_dist(s.lat1, d), 1e-7);
	bp_vec_axpy(d, near, -47, AX);
	ck_assert_double_lt(bp_vec_dist(s.med1, d), 1e-7);
	ck_assert_double_gt(s.lat1[2], s.med1[2]);
	ck_assert_double_lt(line_dist(s.lat2, pt, at), 1e-7);
	ck_assert_double_lt(line_dist(s.med2, pt, at), 1e-7);
	ck_assert_double_lt(s.rms, 1e-7);
	ck_assert_double_lt(s.axis_rms, 1e-9);
	ck_assert_double_lt(s.ratio, 1e-5);
	ck_assert_double_gt(s.lateral_cos, 0.85);
	ck_assert_double_eq_tol(s.rom.range[0], 40 * DEG, 0.5 * DEG);
	/* Another reference point moves the point along the axis only. */
	bp_vec_set(o.ref, 10, 20, 30);
	ck_assert_int_eq(bp_functional_sara(&s, fem, tib, NF, &o), BP_OK);
	bp_vec_sub(d, o.ref, P0);
	bp_vec_axpy(near, P0, bp_vec_dot(d, AX), AX);
	ck_assert_double_lt(bp_vec_dist(s.c1, near), 1e-7);
	free(fem);
	free(tib);
}
END_TEST

static void sara_noise_check(double range, size_t n)
{
	struct knee_motion m = {range, 0, 0, 1, 12};
	struct bp_pose L, *fem = poses(n), *tib = poses(n);
	struct bp_functional_opts o;
	struct bp_sara s;
	double pt[3], at[3];
	lab_pose(&L);
	knee_trial(&m, &L, n, fem, tib);
	sara_opts(&o);
	ck_assert_int_eq(bp_functional_sara(&s, fem, tib, n, &o), BP_OK);
	ck_assert_double_lt(angle(s.axis1, AX), 1 * DEG);
	tibia_axis(pt, at);
	ck_assert_double_lt(angle(s.axis2, at), 1 * DEG);
	ck_assert_double_lt(line_dist(s.lat1, P0, AX), 1.0);
	ck_assert_double_lt(line_dist(s.med1, P0, AX), 1.0);
	ck_assert_double_lt(line_dist(s.lat2, pt, at), 1.0);
	ck_assert_double_lt(line_dist(s.med2, pt, at), 1.0);
	ck_assert_double_gt(s.lat1[2], s.med1[2]);
	ck_assert(s.ratio < 0.2 && s.rms > 0.1 && s.rms < 3);
	ck_assert(s.axis_rms > 0 && s.axis_rms < 2 * DEG);
	free(fem);
	free(tib);
}

/*
 * Under 1 mm noise, the points' error is mostly the shank cluster's: its
 * four markers, 100 to 260 mm below the knee, carry about 3 mm of noise
 * to the knee in each frame (s.rms), so at 30 deg the points need about
 * 1000 frames to be within 1 mm (0.7 mm typical at 500: functional.h).
 */
START_TEST(test_sara_noise)
{
	sara_noise_check(30 * DEG, 2 * NF);
	sara_noise_check(60 * DEG, NF);
}
END_TEST

START_TEST(test_sara_side_invariance)
{
	struct knee_motion m = {30 * DEG, 0, 0, 1, 12};
	struct bp_pose L, G, *fem = poses(NF), *tib = poses(NF),
	                     *fem2 = poses(NF), *tib2 = poses(NF);
	struct bp_functional_opts o;
	struct bp_sara s, s2;
	double zax[3] = {0, 0, 1};
	int i;
	lab_pose(&L);
	change_pose(&G);
	knee_trial(&m, &L, NF, fem, tib);
	sara_opts(&o);
	ck_assert_int_eq(bp_functional_sara(&s, fem, tib, NF, &o), BP_OK);
	/* A rigid change of laboratory, the subject's right with it. */
	relabel(fem2, &G, fem, NF);
	relabel(tib2, &G, tib, NF);
	bp_mat_vec(o.right, G.R, zax);
	ck_assert_int_eq(bp_functional_sara(&s2, fem2, tib2, NF, &o), BP_OK);
	for (i = 0; i < 3; i++) {
		ck_assert_double_eq_tol(s.axis1[i], s2.axis1[i], 1e-10);
		ck_assert_double_eq_tol(s.axis2[i], s2.axis2[i], 1e-10);
		ck_assert_double_eq_tol(s.lat1[i], s2.lat1[i], 1e-8);
		ck_assert_double_eq_tol(s.med2[i], s2.med2[i], 1e-8);
	}
	ck_assert_double_eq_tol(s.rms, s2.rms, 1e-9);
	ck_assert_double_eq_tol(s.ratio, s2.ratio, 1e-9);
	ck_assert_double_eq_tol(s.lateral_cos, s2.lateral_cos, 1e-12);
	/* Left side: lateral is to the left, so the ends swap. */
	bp_vec_set(o.right, 0, 0, 1);
	o.side = BP_LEFT;
	ck_assert_int_eq(bp_functional_sara(&s2, fem, tib, NF, &o), BP_OK);
	for (i = 0; i < 3; i++) {
		ck_assert_double_eq_tol(s2.axis1[i], -s.axis1[i], 1e-12);
		ck_assert_double_eq_tol(s2.lat1[i], s.med1[i], 1e-9);
		ck_assert_double_eq_tol(s2.med2[i], s.lat2[i], 1e-9);
	}
	/* No side: the largest component of axis1 is positive. */
	o.side = 0;
	ck_assert_int_eq(bp_functional_sara(&s2, fem, tib, NF, &o), BP_OK);
	ck_assert_double_gt(s2.axis1[2], 0.9);
	ck_assert(isnan(s2.lateral_cos));
	free(fem);
	free(tib);
	free(fem2);
	free(tib2);
}
END_TEST

static void sara_refused(const struct knee_motion *m, double lo, double hi,
                         const struct bp_functional_opts *o)
{
	struct bp_pose L, *fem = poses(NF), *tib = poses(NF);
	struct bp_sara s;
	lab_pose(&L);
	knee_trial(m, &L, NF, fem, tib);
	ck_assert_int_eq(bp_functional_sara(&s, fem, tib, NF, o), BP_EDEGEN);
	ck_assert(isnan(s.axis1[0]) && isnan(s.c2[1]) && isnan(s.lat1[2]) &&
	          isnan(s.med2[0]) && isnan(s.rms) && isnan(s.axis_rms));
	ck_assert_uint_eq(s.nframes, NF);
	if (hi > 0) {
		ck_assert_double_ge(s.rom.range[0], lo);
		ck_assert_double_le(s.rom.range[0], hi);
	}
	free(fem);
	free(tib);
}

START_TEST(test_sara_degenerate)
{
	struct knee_motion m = {0, 0, 0, 1, 12};
	struct bp_functional_opts o;
	struct bp_pose L, *pel = poses(NF), *thi = poses(NF), p[2];
	struct hip_motion hm;
	struct bp_sara s;
	sara_opts(&o);
	/* No motion, a pure translation, too little flexion (the range of
	 * no motion is the four-marker shank's orientation noise). */
	sara_refused(&m, 0, 3 * DEG, &o);
	m.trans = 15;
	sara_refused(&m, 0, 3 * DEG, &o);
	m.trans = 0;
	m.range = 8 * DEG;
	sara_refused(&m, 7 * DEG, 9 * DEG, &o);
	/* Rotation about two axes: 30 deg of flexion with +-12 deg of axial
	 * rotation; the ratio says why. */
	m.range = 30 * DEG;
	m.rot = 12 * DEG;
	sara_refused(&m, 25 * DEG, 35 * DEG, &o);
	{
		struct bp_pose *fem = poses(NF), *tib = poses(NF);
		lab_pose(&L);
		knee_trial(&m, &L, NF, fem, tib);
		ck_assert_int_eq(bp_functional_sara(&s, fem, tib, NF, &o),
		                 BP_EDEGEN);
		ck_assert_double_gt(s.ratio, BP_SARA_MAX_RATIO);
		/* Accepted once the ratio allowed is raised. */
		o.max_ratio = 0.9;
		ck_assert_int_eq(bp_functional_sara(&s, fem, tib, NF, &o),
		                 BP_OK);
		o.max_ratio = BP_SARA_MAX_RATIO;
		free(fem);
		free(tib);
	}
	/* A hip-like motion (pelvis and thigh, flexion and abduction). */
	hip_default(&hm, 30 * DEG);
	lab_pose(&L);
	hip_trial(&hm, &L, NF, pel, thi, NULL, NULL);
	ck_assert_int_eq(bp_functional_sara(&s, pel, thi, NF, &o), BP_EDEGEN);
	ck_assert_double_gt(s.ratio, 0.7);
	ck_assert(isnan(s.axis1[0]));
	/* A good hinge whose axis is not medio-lateral in this laboratory:
	 * the subject's right said to be vertical. */
	m.rot = 0;
	bp_vec_set(o.right, 0, 1, 0);
	{
		struct bp_pose *fem = poses(NF), *tib = poses(NF);
		knee_trial(&m, &L, NF, fem, tib);
		ck_assert_int_eq(bp_functional_sara(&s, fem, tib, NF, &o),
		                 BP_EDEGEN);
		ck_assert_double_lt(s.lateral_cos, BP_SARA_MIN_LATERAL_COS);
		ck_assert(s.ratio < 0.2 && isnan(s.lat1[0]) && isnan(s.rms));
		free(fem);
		free(tib);
	}
	/* Invalid input. */
	sara_opts(&o);
	bp_pose_identity(p);
	bp_pose_identity(p + 1);
	o.side = 2;
	ck_assert_int_eq(bp_functional_sara(&s, p, p + 1, 1, &o), BP_EINVAL);
	o.side = BP_RIGHT;
	o.half_length = 0;
	ck_assert_int_eq(bp_functional_sara(&s, p, p + 1, 1, &o), BP_EINVAL);
	o.half_length = 40;
	bp_vec_set(o.right, 0, 0, 0);
	ck_assert_int_eq(bp_functional_sara(&s, p, p + 1, 1, &o), BP_EINVAL);
	bp_vec_set(o.right, 0, 0, 1);
	o.ref[1] = NAN;
	ck_assert_int_eq(bp_functional_sara(&s, p, p + 1, 1, &o), BP_EINVAL);
	ck_assert(isnan(s.axis1[0]) && isnan(s.ratio) && s.nframes == 0);
	o.ref[1] = 0;
	bp_pose_set_nan(p);
	ck_assert_int_eq(bp_functional_sara(&s, p, p + 1, 1, &o), BP_EINVAL);
	free(pel);
	free(thi);
}
END_TEST

/* ---- measurement ----------------------------------------------------- */

/* One trial of each method at a range (rad) with an nt-marker thigh: the
 * errors of the sphere fit with and without bias compensation and of
 * SCoRE (mm), of SARA's axis (deg) and points (mm). */
static void measure_trial(double x[5], double range, int nt,
                          const struct bp_pose *L, struct bp_pose *a,
                          struct bp_pose *b, double *v)
{
	struct hip_motion hm;
	struct knee_motion km = {0, 0, 0, 1, 0};
	struct bp_functional_opts o;
	struct bp_sphere_info si;
	struct bp_score sc;
	struct bp_sara sa;
	double c[3], pt[3], at[3];
	size_t m = (size_t)nt;
	hip_default(&hm, range);
	hm.nthigh = nt;
	hip_trial(&hm, L, NF, a, b, v, NULL);
	bp_functional_opts_default(&o);
	o.min_rom = 0;
	bp_functional_sphere(c, NULL, v, NF, m, &o, &si);
	x[0] = bp_vec_dist(c, HJC_P);
	o.bias = 0;
	bp_functional_sphere(c, NULL, v, NF, m, &o, &si);
	x[1] = bp_vec_dist(c, HJC_P);
	bp_functional_score(&sc, a, b, NF, &o);
	x[2] = bp_vec_dist(sc.c1, HJC_P);
	km.range = range;
	km.nthigh = nt;
	knee_trial(&km, L, NF, a, b);
	sara_opts(&o);
	o.min_rom = 0;
	bp_functional_sara(&sa, a, b, NF, &o);
	tibia_axis(pt, at);
	x[3] = fmax(angle(sa.axis1, AX), angle(sa.axis2, at)) / DEG;
	x[4] = fmax(line_dist(sa.lat1, P0, AX), line_dist(sa.med1, P0, AX));
	x[4] = fmax(x[4], line_dist(sa.lat2, pt, at));
	x[4] = fmax(x[4], line_dist(sa.med2, pt, at));
}

/* The accuracy table of functional.h: 20 trials at each range. */
static int measure(void)
{
	static const double ranges[] = {15, 30, 60};
	struct bp_pose L, *a = malloc(NF * sizeof *a);
	struct bp_pose *b = malloc(NF * sizeof *b);
	double *v = malloc(3 * NF * 12 * sizeof *v);
	size_t ir;
	int trial, nt, q;
	if (!a || !b || !v)
		return EXIT_FAILURE;
	setup();
	lab_pose(&L);
	printf("# error at 1 mm marker noise, %d frames, 20 trials: "
	       "mean max\n", NF);
	printf("range\tcluster\tsphere_bc\tsphere_gl\tscore\t"
	       "sara_deg\tsara_mm\n");
	for (ir = 0; ir < sizeof ranges / sizeof ranges[0]; ir++)
		for (nt = 12; nt >= 4; nt -= 8) {
			double e[5][2] = {{0}}, x[5];
			for (trial = 0; trial < 20; trial++) {
				bp_rng_reseed(rng, 1000 + (unsigned long)trial);
				measure_trial(x, ranges[ir] * DEG, nt, &L, a, b,
				              v);
				for (q = 0; q < 5; q++) {
					e[q][0] += x[q] / 20;
					e[q][1] = fmax(e[q][1], x[q]);
				}
			}
			printf("%.0f\t%d", ranges[ir], nt);
			for (q = 0; q < 5; q++)
				printf("\t%.2f %.2f", e[q][0], e[q][1]);
			printf("\n");
		}
	teardown();
	free(a);
	free(b);
	free(v);
	return EXIT_SUCCESS;
}

static Suite *functional_suite(void)
{
	Suite *s = suite_create("functional");
	TCase *tc = tcase_create("core");
	tcase_add_checked_fixture(tc, setup, teardown);
	tcase_set_timeout(tc, 60);
	tcase_add_test(tc, test_symn_eig);
	tcase_add_test(tc, test_rom_one_axis);
	tcase_add_test(tc, test_rom_two_axes);
	tcase_add_test(tc, test_rom_invalid);
	tcase_add_test(tc, test_sphere_exact);
	tcase_add_test(tc, test_sphere_noise);
	tcase_add_test(tc, test_sphere_missing);
	tcase_add_test(tc, test_sphere_invariance);
	tcase_add_test(tc, test_sphere_degenerate);
	tcase_add_test(tc, test_score_exact);
	tcase_add_test(tc, test_score_noise);
	tcase_add_test(tc, test_score_invariance);
	tcase_add_test(tc, test_score_degenerate);
	tcase_add_test(tc, test_sara_exact);
	tcase_add_test(tc, test_sara_noise);
	tcase_add_test(tc, test_sara_side_invariance);
	tcase_add_test(tc, test_sara_degenerate);
	suite_add_tcase(s, tc);
	return s;
}

int main(int argc, char **argv)
{
	if (argc > 1 && strcmp(argv[1], "measure") == 0)
		return measure();
	return tu_run(functional_suite());
}
