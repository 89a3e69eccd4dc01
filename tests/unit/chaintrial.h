/*
 * chaintrial.h - simulated trials for the joint-constrained estimator's
 * tests (check_chain.c) and benchmark (tests/bench/chainbench.c): the
 * shipped subject's twelve thigh and four shank markers and anatomical
 * landmarks in their anatomical frames, the four-bar linkage of Table 1
 * and its static (flexion 0), and femur motion as fblgen(1) moves it
 * (thigh angle from the normative hip flexion minus 10 deg of pelvic
 * tilt, forward progression at 1.3 m/s) plus a 3 deg ab/adduction sway so
 * that the motion is not planar; and a truth knee per model with its
 * coordinates over the cycle.  Header-only, static inline functions.
 */
#ifndef BONEPOSE_CHAINTRIAL_H
#define BONEPOSE_CHAINTRIAL_H

#include "bonepose/bonepose.h"
#include "bonepose/fbl.h"
#include "bonepose/knee.h"
#include "pattern.h"
#include "subject.h"

#include <math.h>
#include <string.h>

#define CT_RAD (3.14159265358979323846 / 180.0)
#define CT_NT 12
#define CT_NS 4

struct ct_trial {
	struct bp_subject subj;
	struct bp_pattern *pat;   /* columns knee, hip (deg) */
	struct bp_fbl fbl;        /* Table 1's linkage */
	struct bp_pose J0;        /* the static: the linkage at flexion 0 */
	double x[CT_NT][3];       /* thigh markers, femur anatomical frame */
	double s[CT_NS][3];       /* shank markers, tibia anatomical frame */
	double lf[3][3];          /* FH, LE, ME, femur frame */
	double lt[4][3];          /* MC, LC, MM, LM, tibia frame */
};

static inline const double *ct_point(const struct ct_trial *t,
                                     const char *name)
{
	const struct bp_subject_point *q = bp_subject_find(&t->subj, name);
	return q ? q->p : NULL;
}

/* Load the subject and the pattern of the source tree; BP_OK or a status
 * with a message in err. */
static inline int ct_load(struct ct_trial *t, struct bp_error *err)
{
	static const char *const cols[2] = {"knee", "hip"};
	static const char *const lf[3] = {"FH", "LE", "ME"};
	static const char *const lt[4] = {"MC", "LC", "MM", "LM"};
	struct bp_fbl_params par;
	int present[2], st, i;
	size_t k, nt = 0, ns = 0;
	memset(t, 0, sizeof *t);
	st = bp_subject_read(&t->subj, BP_SRCDATADIR "/subject-male-1.8m.tsv",
	                     err);
	if (st != BP_OK)
		return st;
	st = bp_pattern_read(&t->pat, BP_SRCDATADIR "/gait-normative.tsv", cols,
	                     2, present, err);
	if (st != BP_OK)
		return st;
	for (k = 0; k < t->subj.n; k++) {
		const struct bp_subject_point *q = &t->subj.pt[k];
		if (q->role != BP_ROLE_MARKER)
			continue;
		if (q->segment == BP_SEG_FEMUR && nt < CT_NT)
			bp_vec_copy(t->x[nt++], q->p);
		else if (q->segment == BP_SEG_TIBIA && ns < CT_NS)
			bp_vec_copy(t->s[ns++], q->p);
	}
	if (nt != CT_NT || ns != CT_NS)
		return bp_error_set(err, BP_EINVAL,
		                    "expected %d thigh and %d shank markers", CT_NT,
		                    CT_NS);
	for (i = 0; i < 3; i++)
		bp_vec_copy(t->lf[i], ct_point(t, lf[i]));
	for (i = 0; i < 4; i++)
		bp_vec_copy(t->lt[i], ct_point(t, lt[i]));
	bp_fbl_params_default(&par);
	st = bp_fbl_init(&t->fbl, &par, ct_point(t, "ACLF"), ct_point(t, "PCLF"),
	                 ct_point(t, "ACLT"), ct_point(t, "PCLT"), err);
	if (st != BP_OK)
		return st;
	st = bp_fbl_solve(&t->fbl, 0, &t->J0);
	bp_fbl_reset(&t->fbl);
	return st;
}

static inline void ct_free(struct ct_trial *t)
{
	bp_pattern_free(t->pat);
	bp_subject_free(&t->subj);
}

/* Knee flexion (deg) at a phase of the gait cycle. */
static inline double ct_flexion(const struct ct_trial *t, double phase)
{
	return bp_pattern_eval(t->pat, 0, phase);
}

/* The femur's laboratory pose at a phase and time (s). */
static inline void ct_femur(const struct ct_trial *t, double phase,
                            double time, struct bp_pose *F)
{
	double A[9], B[9], r[3], hip[3];
	double thigh = bp_pattern_eval(t->pat, 1, phase) - 10;
	double sway = 3 * sin(2 * 3.14159265358979323846 * phase);
	bp_mat_rot_z(A, thigh * CT_RAD);
	bp_mat_rot_x(B, sway * CT_RAD);
	bp_mat_mul(F->R, A, B);
	bp_vec_set(hip, 1300 * time, 950, 0);
	bp_mat_vec(r, F->R, ct_point(t, "FH"));
	bp_vec_sub(F->o, hip, r);
}

/* The markers of femur pose F and knee pose J (tibia in femur), with
 * N(0, sd^2) on every coordinate when sd > 0: y (CT_NT x 3), z (CT_NS x
 * 3). */
static inline void ct_markers(const struct ct_trial *t, const struct bp_pose *F,
                              const struct bp_pose *J, struct bp_rng *r,
                              double sd, double *y, double *z)
{
	struct bp_pose T;
	int i, j;
	bp_pose_compose(&T, F, J);
	for (i = 0; i < CT_NT; i++) {
		bp_pose_apply(y + 3 * i, F, t->x[i]);
		for (j = 0; j < 3 && sd > 0; j++)
			y[3 * i + j] += bp_rng_gauss(r, sd);
	}
	for (i = 0; i < CT_NS; i++) {
		bp_pose_apply(z + 3 * i, &T, t->s[i]);
		for (j = 0; j < 3 && sd > 0; j++)
			z[3 * i + j] += bp_rng_gauss(r, sd);
	}
}

/* The truths of the tests and the benchmark, one per model: a hinge
 * about an axis 5.4 deg off the femoral medio-lateral axis through
 * (-5, -10, 3) mm, spherical, universal and free joints about that point,
 * the linkage of Table 1 (q0 = 0).  BP_OK or the status of knee.h. */
static inline int ct_knee(const struct ct_trial *t, enum bp_knee_model m,
                          struct bp_knee *k)
{
	struct bp_knee_params p;
	if (m == BP_KNEE_LINKAGE)
		return bp_knee_init_linkage(k, &t->fbl, &t->J0, 0, NULL, 0, NULL, NULL);
	bp_knee_params_default(&p, m);
	bp_vec_set(p.c, -5, -10, 3);
	bp_vec_set(p.u, 0.08, -0.05, 1);
	return bp_knee_init(k, &p, &t->J0, NULL);
}

/* The truth's coordinates at a phase: the normative knee flexion, and for
 * the models that have them 5 deg of ab/adduction, 10 deg of axial
 * rotation and a few millimetres of translation over the cycle. */
static inline void ct_q(const struct ct_trial *t, enum bp_knee_model m,
                        double phase, double *q)
{
	double w = 2 * 3.14159265358979323846 * phase;
	int i;
	for (i = 0; i < BP_KNEE_MAXDOF; i++)
		q[i] = 0;
	q[0] = ct_flexion(t, phase) * CT_RAD;
	if (m == BP_KNEE_SPHERICAL || m == BP_KNEE_UNIVERSAL ||
	    m == BP_KNEE_FREE)
		q[1] = 5 * CT_RAD * sin(w);
	if (m == BP_KNEE_SPHERICAL || m == BP_KNEE_FREE)
		q[2] = 10 * CT_RAD * cos(w);
	if (m == BP_KNEE_FREE) {
		q[3] = 3 * sin(w);
		q[4] = -2 * cos(w);
		q[5] = 1;
	}
}

/* Frame k of a trial at 100 Hz with cycles of nper frames: the truth's
 * femur and tibia poses F, T, its coordinates q and the markers y, z
 * with noise sd.  BP_OK or the status of bp_knee_eval(). */
static inline int ct_frame(const struct ct_trial *t, struct bp_knee *truth,
                           long k, int nper, struct bp_rng *r, double sd,
                           struct bp_pose *F, struct bp_pose *T, double *q,
                           double *y, double *z)
{
	struct bp_pose J;
	double ph = (double)(k % nper) / nper;
	int st;
	ct_femur(t, ph, (double)k / 100.0, F);
	ct_q(t, truth->par.model, ph, q);
	st = bp_knee_eval(truth, q, &J, NULL, NULL);
	if (st != BP_OK)
		return st;
	bp_pose_compose(T, F, &J);
	ct_markers(t, F, &J, r, sd, y, z);
	return BP_OK;
}

#endif
