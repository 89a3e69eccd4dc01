/*
 * check_fbl.c - unit tests of the four-bar linkage knee (fbl.h), the gait
 * pattern (pattern.h) and the subject file (subject.h): ligament lengths
 * and link lengths held, physical and continuous branch, the orientation
 * formula, rigidity of the segments through a gait cycle, zero offsets
 * giving a pure flexion, theta0 in upright posture, roll-back, the
 * shipped cluster's inertia eigenvalues against the paper's, bad input.
 */
#include "bonepose/bonepose.h"
#include "bonepose/fbl.h"
#include "pattern.h"
#include "subject.h"

#include "testutil.h"

#include <check.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_matrix.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define RAD (3.14159265358979323846 / 180.0)
#define SUBJECT BP_SRCDATADIR "/subject-male-1.8m.tsv"
#define PATTERN BP_SRCDATADIR "/gait-normative.tsv"

static struct bp_subject subj;

static void load(void)
{
	struct bp_error err;
	const char *msg = err.msg;
	ck_assert_msg(bp_subject_read(&subj, SUBJECT, &err) == BP_OK,
	              "%s", msg);
}

static void unload(void)
{
	bp_subject_free(&subj);
}

static const double *pt(const char *name)
{
	const struct bp_subject_point *q = bp_subject_find(&subj, name);
	ck_assert_msg(q != NULL, "no point %s", name);
	return q->p;
}

static void init(struct bp_fbl *m, const struct bp_fbl_params *p)
{
	struct bp_error err;
	const char *msg = err.msg;
	ck_assert_msg(bp_fbl_init(m, p, pt("ACLF"), pt("PCLF"), pt("ACLT"),
	                          pt("PCLT"), &err) == BP_OK,
	              "%s", msg);
}

/* Ligaments and links hold at every flexion from -10 to 140 deg, the
 * branch stays physical and moves continuously. */
START_TEST(test_closure)
{
	struct bp_fbl_params par;
	struct bp_fbl m;
	double af[3], pf[3], at[3], pt_[3], prev[3] = {0, 0, 0};
	int i, k;
	for (k = 0; k < 2; k++) {
		bp_fbl_params_default(&par);
		if (k) {
			par.alpha0 = -20;
			par.theta0 = 5;
			par.l_acl = 33;
		}
		init(&m, &par);
		bp_fbl_attachments(&m, af, pf, at, pt_);
		ck_assert_double_eq_tol(bp_vec_dist(af, pf), par.d_femur, 1e-12);
		ck_assert_double_eq_tol(bp_vec_dist(at, pt_), par.d_tibia, 1e-12);
		for (i = -100; i <= 1400; i++) {
			struct bp_pose T;
			double f = i * 0.1, ta[3], tp[3], roots[2][2];
			int phys[2], n;
			ck_assert_int_eq(bp_fbl_solve(&m, f, &T), BP_OK);
			bp_pose_apply(ta, &T, at);
			bp_pose_apply(tp, &T, pt_);
			ck_assert_double_eq_tol(bp_vec_dist(ta, af), par.l_acl, 1e-9);
			ck_assert_double_eq_tol(bp_vec_dist(tp, pf), par.l_pcl, 1e-9);
			ck_assert_double_le(bp_mat_orth_error(T.R), 1e-12);
			/* Continuity: 0.1 deg moves the tibia by far less than
			 * a millimetre. */
			if (i > -100)
				ck_assert_double_le(bp_vec_dist(T.o, prev), 0.2);
			bp_vec_copy(prev, T.o);
			/* The root taken is a physical one in the gait range. */
			n = bp_fbl_roots(&m, f, roots, phys);
			ck_assert_int_eq(n, 2);
			if (f >= 0 && f <= 80) {
				int j = hypot(roots[0][0] - m.prev[0],
				              roots[0][1] - m.prev[1]) < 1e-9 ? 0 : 1;
				ck_assert_double_lt(hypot(roots[j][0] - m.prev[0],
				                          roots[j][1] - m.prev[1]),
				                    1e-9);
				ck_assert(phys[j]);
			}
		}
	}
}
END_TEST

/* R = Ry(alpha0) Rz(-flexion) Ry(theta0 - alpha0). */
START_TEST(test_orientation)
{
	struct bp_fbl_params par;
	struct bp_fbl m;
	double f;
	bp_fbl_params_default(&par);
	init(&m, &par);
	for (f = 0; f <= 70; f += 7) {
		struct bp_pose T;
		double A[9], B[9], C[9], M[9], R[9];
		int i;
		ck_assert_int_eq(bp_fbl_solve(&m, f, &T), BP_OK);
		bp_mat_rot_y(A, par.alpha0 * RAD);
		bp_mat_rot_z(B, -f * RAD);
		bp_mat_rot_y(C, (par.theta0 - par.alpha0) * RAD);
		bp_mat_mul(M, A, B);
		bp_mat_mul(R, M, C);
		for (i = 0; i < 9; i++)
			ck_assert_double_eq_tol(T.R[i], R[i], 1e-14);
	}
}
END_TEST

/* The laboratory poses of femur and tibia at a flexion and thigh angle,
 * as fblgen moves them. */
static void poses(struct bp_fbl *m, double knee, double thigh,
                  struct bp_pose *F, struct bp_pose *FT)
{
	struct bp_pose T;
	double r[3], hip[3] = {321.5, 950, 0};
	bp_mat_rot_z(F->R, thigh * RAD);
	bp_mat_vec(r, F->R, pt("FH"));
	bp_vec_sub(F->o, hip, r);
	ck_assert_int_eq(bp_fbl_solve(m, knee, &T), BP_OK);
	bp_pose_compose(FT, F, &T);
}

static void jcs_of(const struct bp_pose *F, const struct bp_pose *FT,
                   struct bp_jcs *k)
{
	struct bp_pose Fa, Ta;
	double P[7][3];
	static const char *const nm[7] = {"FH", "LE", "ME", "MC", "LC", "MM",
	                                  "LM"};
	int i;
	for (i = 0; i < 7; i++)
		bp_pose_apply(P[i], i < 3 ? F : FT, pt(nm[i]));
	ck_assert_int_eq(bp_femur_frame(&Fa, P[0], P[1], P[2], BP_RIGHT), BP_OK);
	ck_assert_int_eq(bp_tibia_frame(&Ta, P[3], P[4], P[5], P[6], BP_RIGHT),
	                 BP_OK);
	ck_assert_int_eq(bp_grood_suntay(k, &Fa, &Ta, BP_RIGHT), BP_OK);
}

/* Through a gait cycle: every pairwise distance of a segment's points
 * constant to 1e-9 mm; with zero offsets a pure flexion equal to the
 * input; with Table 1, ab-adduction coupled to flexion and roll-back. */
START_TEST(test_gait)
{
	static const char *const cols[2] = {"knee", "hip"};
	struct bp_pattern *pat;
	struct bp_fbl_params par;
	struct bp_fbl m0, m;
	struct bp_pose F0, T0, F, FT;
	struct bp_error err;
	int present[2], i, a, b;
	double dist0[64][64], prev_ant = -1e9, prev_flex = -1e9;
	size_t n = subj.n;
	ck_assert_int_eq(bp_pattern_read(&pat, PATTERN, cols, 2, present, &err), BP_OK);
	ck_assert(present[0] && present[1]);
	ck_assert_int_le(n, 64);
	bp_fbl_params_default(&par);
	init(&m, &par);
	par.alpha0 = par.theta0 = 0;
	init(&m0, &par);
	poses(&m, 0, 0, &F0, &T0);
	for (a = 0; a < (int)n; a++)
		for (b = 0; b < (int)n; b++) {
			double pa[3], pb[3];
			bp_pose_apply(pa, subj.pt[a].segment ? &T0 : &F0, subj.pt[a].p);
			bp_pose_apply(pb, subj.pt[b].segment ? &T0 : &F0, subj.pt[b].p);
			dist0[a][b] = bp_vec_dist(pa, pb);
		}
	bp_fbl_reset(&m);
	for (i = 0; i < 110; i++) {
		double ph = i / 110.0, knee = bp_pattern_eval(pat, 0, ph),
		       thigh = bp_pattern_eval(pat, 1, ph) - 10;
		struct bp_jcs k;
		poses(&m, knee, thigh, &F, &FT);
		for (a = 0; a < (int)n; a++)
			for (b = 0; b < a; b++) {
				double pa[3], pb[3];
				if (subj.pt[a].segment != subj.pt[b].segment)
					continue;
				bp_pose_apply(pa, subj.pt[a].segment ? &FT : &F,
				              subj.pt[a].p);
				bp_pose_apply(pb, subj.pt[b].segment ? &FT : &F,
				              subj.pt[b].p);
				ck_assert_double_eq_tol(bp_vec_dist(pa, pb),
				                        dist0[a][b], 1e-9);
			}
		/* Table 1: coupled abduction (positive, about flexion times
		 * sin alpha0) and internal rotation below theta0. */
		jcs_of(&F, &FT, &k);
		ck_assert_double_gt(k.abduction, 0);
		ck_assert_double_lt(k.abduction, knee * sin(10 * RAD) * 1.05);
		ck_assert_double_le(k.internal, 15 + 1e-9);
		/* Zero offsets: a pure flexion, equal to the input. */
		poses(&m0, knee, thigh, &F, &FT);
		jcs_of(&F, &FT, &k);
		ck_assert_double_eq_tol(k.flexion, knee, 1e-9);
		ck_assert_double_eq_tol(k.abduction, 0, 1e-9);
		ck_assert_double_eq_tol(k.internal, 0, 1e-9);
		ck_assert_double_eq_tol(k.medial, 0, 1e-9);
	}
	/* Roll-back: the anterior translation grows with flexion over the
	 * gait range (0 to 70 deg), for Table 1's values. */
	bp_fbl_reset(&m);
	for (i = 0; i <= 700; i++) {
		struct bp_jcs k;
		poses(&m, i * 0.1, 0, &F, &FT);
		jcs_of(&F, &FT, &k);
		ck_assert_double_gt(k.flexion, prev_flex);
		ck_assert_double_gt(k.anterior, prev_ant);
		prev_flex = k.flexion;
		prev_ant = k.anterior;
		if (i == 0) {
			/* Upright: the internal rotation is theta0. */
			ck_assert_double_eq_tol(k.internal, 15, 1e-9);
			ck_assert_double_eq_tol(k.abduction, 0, 1e-9);
			ck_assert_double_eq_tol(k.flexion, 0, 1e-9);
		}
	}
	ck_assert_double_gt(prev_ant, 15); /* about 20 mm over 0-70 deg */
	bp_pattern_free(pat);
}
END_TEST

START_TEST(test_no_closure)
{
	struct bp_fbl_params par;
	struct bp_fbl m;
	struct bp_pose T;
	struct bp_error err;
	const char *msg = err.msg;
	double z1[3] = {0, 0, 1};
	bp_fbl_params_default(&par);
	par.l_acl = 3;
	par.l_pcl = 3;
	init(&m, &par);
	ck_assert_int_eq(bp_fbl_solve(&m, 20, &T), BP_EDEGEN);
	ck_assert(isnan(T.o[0]) && isnan(T.R[4]));
	bp_fbl_params_default(&par);
	ck_assert_int_eq(bp_fbl_init(&m, &par, z1, pt("PCLF"), pt("ACLT"),
	                             pt("PCLT"), &err), BP_EINVAL);
	ck_assert_msg(strstr(msg, "femoral attachments are not in one") != NULL,
	              "%s", msg);
	par.l_acl = -1;
	ck_assert_int_eq(bp_fbl_params_check(&par, &err), BP_EINVAL);
	ck_assert_msg(strstr(msg, "L_ACL") != NULL, "%s", msg);
	ck_assert_int_eq(bp_fbl_params_set(&par, "d-femur", 9), BP_OK);
	ck_assert_double_eq(par.d_femur, 9);
	ck_assert_int_eq(bp_fbl_params_set(&par, "nope", 9), BP_EINVAL);
}
END_TEST

/* Inertia eigenvalues (unit masses, about the centroid, ascending) of the
 * shipped subject's markers NM[0..N-1], by GSL (independent of the
 * library's LAPACK path). */
static void cluster_eigenvalues(const char *const *nm, int n, double e[3])
{
	gsl_matrix *I = gsl_matrix_calloc(3, 3);
	gsl_vector *ev = gsl_vector_alloc(3);
	gsl_eigen_symm_workspace *ws = gsl_eigen_symm_alloc(3);
	double c[3] = {0, 0, 0};
	int i, a, b;
	for (i = 0; i < n; i++)
		bp_vec_axpy(c, c, 1.0 / n, pt(nm[i]));
	for (i = 0; i < n; i++) {
		double r[3];
		bp_vec_sub(r, pt(nm[i]), c);
		for (a = 0; a < 3; a++)
			for (b = 0; b < 3; b++)
				*gsl_matrix_ptr(I, a, b) +=
					(a == b ? bp_vec_dot(r, r) : 0) - r[a] * r[b];
	}
	gsl_eigen_symm(I, ev, ws);
	for (a = 0; a < 3; a++)
		e[a] = gsl_vector_get(ev, a);
	for (a = 0; a < 3; a++)
		for (b = a + 1; b < 3; b++)
			if (e[b] < e[a]) {
				double t = e[a];
				e[a] = e[b];
				e[b] = t;
			}
	gsl_eigen_symm_free(ws);
	gsl_vector_free(ev);
	gsl_matrix_free(I);
}

/* The twelve-marker cluster: inertia eigenvalues within 3 % of the
 * paper's reference configuration (50190, 81340, 113790 mm^2). */
/* bp_fbl_segments(): the femoral head at the hip, the femur turned about
 * the laboratory Z by the thigh angle, the tibia carried by the linkage
 * (its pose relative to the femur that of bp_fbl_solve()), the ligaments
 * of their lengths in the laboratory; upright, the tibia is turned by
 * theta0 about its long axis; no closure gives NaN poses. */
START_TEST(test_segments)
{
	struct bp_fbl_params par;
	struct bp_fbl m, ref;
	struct bp_pose F, T, S, inv, rel;
	double hip[3] = {812.5, 951.25, -3.75}, q[3], a[3], b[3], yax[3];
	static const double thighs[4] = {0, 25, -12.5, 80};
	static const double knees[4] = {0, 40, 5, 110};
	int k, i;
	bp_fbl_params_default(&par);
	init(&m, &par);
	init(&ref, &par);
	for (k = 0; k < 4; k++) {
		ck_assert_int_eq(bp_fbl_segments(&m, pt("FH"), hip, thighs[k],
		                                 knees[k], &F, &T), BP_OK);
		bp_pose_apply(q, &F, pt("FH"));
		ck_assert_double_le(bp_vec_dist(q, hip), 1e-12);
		/* the femur's long axis leans by the thigh angle, in the
		 * sagittal plane, the knee forwards for a positive one */
		bp_mat_col(yax, F.R, 1);
		ck_assert_double_eq(yax[2], 0);
		ck_assert_double_le(fabs(atan2(-yax[0], yax[1]) / RAD -
		                         thighs[k]), 1e-12);
		ck_assert_double_eq(F.R[8], 1);
		ck_assert_double_le(bp_mat_orth_error(F.R), 1e-15);
		/* the tibia relative to the femur is the linkage's */
		ck_assert_int_eq(bp_fbl_solve(&ref, knees[k], &S), BP_OK);
		bp_pose_invert(&inv, &F);
		bp_pose_compose(&rel, &inv, &T);
		for (i = 0; i < 9; i++)
			ck_assert_double_le(fabs(rel.R[i] - S.R[i]), 1e-12);
		for (i = 0; i < 3; i++)
			ck_assert_double_le(fabs(rel.o[i] - S.o[i]), 1e-9);
		/* the cruciates keep their lengths in the laboratory */
		{
			double af[3], pf[3], at[3], ptt[3];
			bp_fbl_attachments(&m, af, pf, at, ptt);
			bp_pose_apply(a, &F, af);
			bp_pose_apply(b, &T, at);
			ck_assert_double_le(fabs(bp_vec_dist(a, b) - par.l_acl),
			                    1e-9);
			bp_pose_apply(a, &F, pf);
			bp_pose_apply(b, &T, ptt);
			ck_assert_double_le(fabs(bp_vec_dist(a, b) - par.l_pcl),
			                    1e-9);
		}
	}
	/* upright: the tibia is the femur turned by theta0 about Y */
	bp_fbl_reset(&m);
	ck_assert_int_eq(bp_fbl_segments(&m, pt("FH"), hip, 0, 0, &F, &T),
	                 BP_OK);
	{
		double R[9];
		bp_mat_rot_y(R, par.theta0 * RAD);
		for (i = 0; i < 9; i++)
			ck_assert_double_le(fabs(T.R[i] - R[i]), 1e-12);
	}
	/* no closure: both poses NaN */
	par.l_acl = 5;
	par.l_pcl = 60;
	init(&m, &par);
	ck_assert_int_eq(bp_fbl_segments(&m, pt("FH"), hip, 10, 30, &F, &T),
	                 BP_EDEGEN);
	ck_assert(isnan(F.o[0]) && isnan(T.R[0]));
}
END_TEST

START_TEST(test_cluster_inertia)
{
	static const double paper[3] = {50190, 81340, 113790};
	static const char *const nm[12] = {"ATH1", "ATH2", "ATH3", "ATH4",
	                                   "LTH1", "LTH2", "LTH3", "LTH4",
	                                   "PTH1", "PTH2", "PTH3", "PTH4"};
	double e[3];
	int a;
	cluster_eigenvalues(nm, 12, e);
	for (a = 0; a < 3; a++) {
		printf("cluster eigenvalue %d: %.1f mm^2 (paper %.0f, %+.3f %%)\n",
		       a + 1, e[a], paper[a], 100 * (e[a] - paper[a]) / paper[a]);
		ck_assert_double_le(fabs(e[a] - paper[a]), 0.03 * paper[a]);
	}
}
END_TEST

/* The four-marker cluster ATH1 ATH2 LTH3 PTH1 must define principal
 * axes: consecutive eigenvalues at least 10000 mm^2 (and 25 %) apart, so
 * that 1 mm of noise moves the PCT axes by about a degree, not by tens
 * (a level layout of the three columns gave 16900 and 17800 mm^2). */
START_TEST(test_cluster4_inertia)
{
	static const char *const nm[4] = {"ATH1", "ATH2", "LTH3", "PTH1"};
	double e[3];
	int a;
	cluster_eigenvalues(nm, 4, e);
	for (a = 0; a < 2; a++) {
		printf("four-marker eigenvalues %.1f, %.1f mm^2\n", e[a], e[a + 1]);
		ck_assert_double_ge(e[a + 1] - e[a], 10000);
		ck_assert_double_ge(e[a + 1], 1.25 * e[a]);
	}
}
END_TEST

/* The shipped subject is given in its anatomical frames already, and the
 * landmarks sit where the header says. */
START_TEST(test_subject)
{
	ck_assert_double_le(subj.moved[0], 1e-9);
	ck_assert_double_le(subj.moved[1], 1e-9);
	ck_assert_double_eq(pt("FH")[1], 440);
	ck_assert_int_eq(bp_subject_find(&subj, "ATH1")->role, BP_ROLE_MARKER);
	ck_assert_int_eq(bp_subject_find(&subj, "MC")->segment, BP_SEG_TIBIA);
	ck_assert_ptr_eq(bp_subject_find(&subj, "NOPE"), NULL);
	ck_assert_ptr_ne(bp_meta_get(&subj.meta, "cluster.thigh4"), NULL);
}
END_TEST

/* The linkage on the subject's attachment points: the one bp_fbl_init()
 * builds on them, bit for bit; bad parameters named with the file. */
START_TEST(test_subject_fbl)
{
	struct bp_fbl_params par;
	struct bp_fbl a, b;
	struct bp_pose Ta, Tb;
	struct bp_error err;
	int k;
	bp_fbl_params_default(&par);
	init(&a, &par);
	ck_assert_int_eq(bp_subject_fbl(&b, &par, &subj, "s.tsv", &err), BP_OK);
	ck_assert_int_eq(bp_fbl_solve(&a, 30, &Ta), BP_OK);
	ck_assert_int_eq(bp_fbl_solve(&b, 30, &Tb), BP_OK);
	for (k = 0; k < 9; k++)
		ck_assert(Ta.R[k] == Tb.R[k]);
	for (k = 0; k < 3; k++)
		ck_assert(Ta.o[k] == Tb.o[k]);
	par.l_acl = -1;
	ck_assert_int_eq(bp_subject_fbl(&b, &par, &subj, "s.tsv", &err),
	                 BP_EINVAL);
	ck_assert_int_eq(strncmp(err.msg, "s.tsv: ", 7), 0);
	ck_assert_ptr_nonnull(strstr(err.msg, "L_ACL"));
}
END_TEST

static const char *tmpwrite(const char *text)
{
	static char path[64];
	int fd;
	FILE *f;
	snprintf(path, sizeof path, "/tmp/check_fbl_XXXXXX");
	fd = mkstemp(path);
	ck_assert_int_ge(fd, 0);
	f = fdopen(fd, "w");
	fputs(text, f);
	fclose(f);
	return path;
}

START_TEST(test_bad_files)
{
	static const char *const cols[1] = {"knee"};
	struct bp_subject s;
	struct bp_pattern *pat;
	struct bp_error err;
	const char *msg = err.msg;
	const char *p;
	/* A subject without the tibia's landmarks. */
	p = tmpwrite("# bonepose subject 1\npoint\tsegment\trole\tx\ty\tz\n"
	             "FH\tfemur\tlandmark\t0\t400\t0\n# end 1\n");
	ck_assert_int_ne(bp_subject_read(&s, p, &err), BP_OK);
	ck_assert_msg(strstr(msg, "point 'LE' on the femur is required"), "%s",
	              msg);
	unlink(p);
	p = tmpwrite("# bonepose subject 1\npoint\tsegment\trole\tx\ty\tz\n"
	             "FH\thumerus\tlandmark\t0\t400\t0\n# end 1\n");
	ck_assert_int_ne(bp_subject_read(&s, p, &err), BP_OK);
	ck_assert_msg(strstr(msg, ":3: point 'FH': segment must be"), "%s", msg);
	unlink(p);
	/* Patterns: the period closes by the mean of the ends. */
	p = tmpwrite("# bonepose pattern 1\ncycle\tknee\n0\t10\n25\t20\n50\t30\n"
	             "75\t20\n100\t12\n# end 5\n");
	ck_assert_int_eq(bp_pattern_read(&pat, p, cols, 1, NULL, &err), BP_OK);
	ck_assert_double_eq_tol(bp_pattern_eval(pat, 0, 0), 11, 1e-12);
	ck_assert_double_eq_tol(bp_pattern_eval(pat, 0, 1), 11, 1e-12);
	ck_assert_double_eq_tol(bp_pattern_eval(pat, 0, 0.5), 30, 1e-12);
	ck_assert_double_eq_tol(bp_pattern_eval(pat, 0, 2.25), 20, 1e-12);
	ck_assert_double_eq_tol(bp_pattern_eval(pat, 0, -0.75), 20, 1e-12);
	/* Smooth across the period: equal slopes either side of 0. */
	ck_assert_double_eq_tol(bp_pattern_eval(pat, 0, 1e-6) -
	                            bp_pattern_eval(pat, 0, 0),
	                        bp_pattern_eval(pat, 0, 0) -
	                            bp_pattern_eval(pat, 0, -1e-6), 1e-9);
	bp_pattern_free(pat);
	unlink(p);
	p = tmpwrite("# bonepose pattern 1\ncycle\tknee\n0\t10\n50\t20\n40\t30\n"
	             "# end 3\n");
	ck_assert_int_ne(bp_pattern_read(&pat, p, cols, 1, NULL, &err), BP_OK);
	ck_assert_msg(strstr(msg, ":5: 'cycle' must increase"), "%s", msg);
	unlink(p);
}
END_TEST

static Suite *suite(void)
{
	Suite *s = suite_create("fbl");
	TCase *tc = tcase_create("core");
	tcase_add_checked_fixture(tc, load, unload);
	tcase_add_test(tc, test_closure);
	tcase_add_test(tc, test_orientation);
	tcase_add_test(tc, test_gait);
	tcase_add_test(tc, test_no_closure);
	tcase_add_test(tc, test_segments);
	tcase_add_test(tc, test_cluster_inertia);
	tcase_add_test(tc, test_cluster4_inertia);
	tcase_add_test(tc, test_subject);
	tcase_add_test(tc, test_subject_fbl);
	tcase_add_test(tc, test_bad_files);
	tcase_set_timeout(tc, 60);
	suite_add_tcase(s, tc);
	return s;
}

int main(void)
{
	return tu_run(suite());
}
