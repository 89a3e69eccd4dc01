/*
 * knee.c - knee joint models (knee.h): the relative pose of the tibia in
 * the femur as a function of the joint coordinates, its derivatives with
 * respect to the coordinates and the calibration parameters, the
 * projection of a measured relative pose onto a model, and the linkage's
 * tie to the static.
 */
#include "bonepose/error.h"
#include "bonepose/fbl.h"
#include "bonepose/geom.h"
#include "bonepose/knee.h"

#include <ctype.h>
#include <math.h>
#include <string.h>

#define DEG (180.0 / 3.14159265358979323846)
#define RAD (3.14159265358979323846 / 180.0)

static const char *const model_names[] = {"free", "spherical", "universal",
                                          "hinge", "linkage"};

const char *bp_knee_model_name(enum bp_knee_model m)
{
	if ((int)m < 0 || (int)m > (int)BP_KNEE_LINKAGE)
		return NULL;
	return model_names[m];
}

static int name_eq(const char *a, const char *b)
{
	for (; *a && *b; a++, b++)
		if (tolower((unsigned char)*a) != tolower((unsigned char)*b))
			return 0;
	return *a == *b;
}

int bp_knee_model_parse(const char *name, enum bp_knee_model *m)
{
	int i;
	for (i = 0; i <= (int)BP_KNEE_LINKAGE; i++)
		if (name_eq(name, model_names[i])) {
			*m = (enum bp_knee_model)i;
			return BP_OK;
		}
	return BP_EINVAL;
}

int bp_knee_ndof(enum bp_knee_model m)
{
	static const int n[] = {6, 3, 2, 1, 1};
	return (int)m >= 0 && (int)m <= (int)BP_KNEE_LINKAGE ? n[m] : 0;
}

int bp_knee_ntheta(enum bp_knee_model m)
{
	static const int n[] = {0, 3, 3, 4, 0};
	return (int)m >= 0 && (int)m <= (int)BP_KNEE_LINKAGE ? n[m] : 0;
}

/* ---- printable parameters ------------------------------------------- */

static const char *const par_names[6] = {"cx", "cy", "cz", "ux", "uy", "uz"};

size_t bp_knee_params_count(const struct bp_knee_params *p)
{
	switch (p->model) {
	case BP_KNEE_FREE:
	case BP_KNEE_SPHERICAL:
	case BP_KNEE_UNIVERSAL:
		return 3;
	case BP_KNEE_HINGE:
		return 6;
	default:
		return 0;
	}
}

const char *bp_knee_params_name(const struct bp_knee_params *p, size_t i)
{
	return i < bp_knee_params_count(p) ? par_names[i] : NULL;
}

double bp_knee_params_value(const struct bp_knee_params *p, size_t i)
{
	if (i >= bp_knee_params_count(p))
		return NAN;
	return i < 3 ? p->c[i] : p->u[i - 3];
}

int bp_knee_params_set(struct bp_knee_params *p, const char *name, double v)
{
	size_t i, n = bp_knee_params_count(p);
	for (i = 0; i < n; i++)
		if (name_eq(name, par_names[i])) {
			if (i < 3)
				p->c[i] = v;
			else
				p->u[i - 3] = v;
			return BP_OK;
		}
	return BP_EINVAL;
}

void bp_knee_params_default(struct bp_knee_params *p, enum bp_knee_model model)
{
	p->model = model;
	bp_vec_set(p->c, 0, 0, 0);
	bp_vec_set(p->u, 0, 0, 1);
}

int bp_knee_params_epicondyles(struct bp_knee_params *p,
                               enum bp_knee_model model, const double le[3],
                               const double me[3])
{
	bp_knee_params_default(p, model);
	bp_vec_add(p->c, le, me);
	bp_vec_scale(p->c, p->c, 0.5);
	bp_vec_sub(p->u, le, me);
	if (bp_vec_normalize(p->u) == 0)
		return BP_EDEGEN;
	if (p->u[2] < 0)
		bp_vec_scale(p->u, p->u, -1);
	return BP_OK;
}

/* ---- set-up ----------------------------------------------------------- */

static int pose_ok(const struct bp_pose *P)
{
	int i;
	for (i = 0; i < 9; i++)
		if (!isfinite(P->R[i]))
			return 0;
	return bp_vec_isfinite(P->o) && bp_mat_orth_error(P->R) <= 1e-6;
}

int bp_knee_init(struct bp_knee *k, const struct bp_knee_params *p,
                 const struct bp_pose *J0, struct bp_error *err)
{
	struct bp_knee_params q = *p;
	memset(k, 0, sizeof *k);
	if (q.model == BP_KNEE_LINKAGE)
		return bp_error_set(err, BP_EINVAL,
		                    "the linkage is set up from its four-bar "
		                    "model (bp_knee_init_linkage)");
	if ((int)q.model < 0 || (int)q.model > (int)BP_KNEE_LINKAGE)
		return bp_error_set(err, BP_EINVAL, "unknown knee model %d",
		                    (int)q.model);
	if (!pose_ok(J0))
		return bp_error_set(err, BP_EINVAL,
		                    "the static's relative pose is not finite or "
		                    "not a rotation");
	if (!bp_vec_isfinite(q.c))
		return bp_error_set(err, BP_EINVAL, "the joint centre is not finite");
	if (q.model == BP_KNEE_HINGE) {
		if (!bp_vec_isfinite(q.u) || !(bp_vec_normalize(q.u) > 1e-12))
			return bp_error_set(err, BP_EINVAL,
			                    "the hinge's axis direction is null or not "
			                    "finite");
	}
	k->par = q;
	k->J0 = *J0;
	k->q0 = 0;
	bp_pose_identity(&k->E);
	return BP_OK;
}

void bp_knee_reset(struct bp_knee *k)
{
	if (k->par.model == BP_KNEE_LINKAGE)
		bp_fbl_reset(&k->fbl);
}

/* Sum of squared distances of F(q) p_i from J0 p_i, and its derivative
 * with respect to q and Gauss-Newton curvature. */
static int match_cost(struct bp_fbl *m, const struct bp_pose *J0, double q,
                      const double *p, size_t n, double *f, double *df,
                      double *d2f)
{
	struct bp_pose F;
	double w[3], v[3];
	size_t i;
	bp_fbl_reset(m);
	if (bp_fbl_solve_deriv(m, q * DEG, &F, w, v) != BP_OK)
		return BP_EDEGEN;
	*f = *df = *d2f = 0;
	for (i = 0; i < n; i++) {
		double a[3], b[3], r[3], d[3], x[3];
		bp_pose_apply(a, &F, p + 3 * i);
		bp_pose_apply(b, J0, p + 3 * i);
		bp_vec_sub(r, a, b);
		bp_vec_sub(x, a, F.o);
		bp_vec_cross(d, w, x);
		bp_vec_add(d, d, v);
		*f += bp_vec_dot(r, r);
		*df += 2 * bp_vec_dot(r, d);
		*d2f += 2 * bp_vec_dot(d, d);
	}
	return BP_OK;
}

int bp_knee_init_linkage(struct bp_knee *k, const struct bp_fbl *m,
                         const struct bp_pose *J0, double q0, const double *p,
                         size_t n, double *match, struct bp_error *err)
{
	struct bp_pose F, Fi;
	size_t i;
	double f, df, d2f;
	memset(k, 0, sizeof *k);
	if (match)
		*match = NAN;
	if (!pose_ok(J0))
		return bp_error_set(err, BP_EINVAL,
		                    "the static's relative pose is not finite or "
		                    "not a rotation");
	if (isinf(q0) || (isnan(q0) && (!p || n == 0)))
		return bp_error_set(err, BP_EINVAL,
		                    "the linkage's flexion at the static is "
		                    "infinite, or unknown without points to find "
		                    "it from");
	for (i = 0; p && i < 3 * n; i++)
		if (!isfinite(p[i]))
			return bp_error_set(err, BP_EINVAL,
			                    "tibia point %zu is not finite", i / 3);
	bp_knee_params_default(&k->par, BP_KNEE_LINKAGE);
	k->fbl = *m;
	k->J0 = *J0;
	if (isnan(q0)) {
		/* A grid over the range, then Gauss-Newton in one variable. */
		double best = INFINITY;
		int g, it;
		for (g = -30; g <= 150; g++)
			if (match_cost(&k->fbl, J0, g * RAD, p, n, &f, &df,
			               &d2f) == BP_OK &&
			    f < best) {
				best = f;
				q0 = g * RAD;
			}
		if (isnan(q0))
			return bp_error_set(err, BP_EDEGEN,
			                    "the linkage closes nowhere in -30 to 150 "
			                    "deg of flexion");
		for (it = 0; it < 50; it++) {
			double step;
			if (match_cost(&k->fbl, J0, q0, p, n, &f, &df, &d2f) !=
			        BP_OK ||
			    !(d2f > 0))
				break;
			step = -df / d2f;
			/* Within the grid's cell: a Newton step beyond it
			 * would leave the basin the grid found. */
			if (fabs(step) > RAD)
				step = step > 0 ? RAD : -RAD;
			q0 += step;
			if (fabs(step) < 1e-13)
				break;
		}
	}
	bp_fbl_reset(&k->fbl);
	if (bp_fbl_solve(&k->fbl, q0 * DEG, &F) != BP_OK) {
		bp_fbl_reset(&k->fbl);
		return bp_error_set(err, BP_EDEGEN,
		                    "the linkage does not close at the static's "
		                    "flexion (%g deg)", q0 * DEG);
	}
	k->q0 = q0;
	bp_pose_invert(&Fi, &F);
	bp_pose_compose(&k->E, &Fi, J0);
	if (match && p && n > 0 &&
	    match_cost(&k->fbl, J0, q0, p, n, &f, &df, &d2f) == BP_OK)
		*match = sqrt(f / (double)n);
	bp_fbl_reset(&k->fbl);
	return BP_OK;
}

/* ---- evaluation -------------------------------------------------------- */

/* The rotation Rot(q) of a rotation model and its axes a_k (knee.h). */
static void rotation(const struct bp_knee *k, const double *q, double Rot[9],
                     double a[3][3])
{
	double A[9], B[9], C[9], ca, sa, cb, sb;
	switch (k->par.model) {
	case BP_KNEE_HINGE:
		bp_mat_rot_axis(Rot, k->par.u, q[0]);
		bp_vec_copy(a[0], k->par.u);
		return;
	case BP_KNEE_UNIVERSAL:
		bp_mat_rot_z(A, q[0]);
		bp_mat_rot_x(B, q[1]);
		bp_mat_mul(Rot, A, B);
		break;
	default: /* free, spherical */
		bp_mat_rot_z(A, q[0]);
		bp_mat_rot_x(B, q[1]);
		bp_mat_mul(C, A, B);
		bp_mat_rot_y(A, q[2]);
		bp_mat_mul(Rot, C, A);
		break;
	}
	ca = cos(q[0]);
	sa = sin(q[0]);
	cb = cos(q[1]);
	sb = sin(q[1]);
	bp_vec_set(a[0], 0, 0, 1);
	bp_vec_set(a[1], ca, sa, 0);
	bp_vec_set(a[2], -sa * cb, ca * cb, sb);
}

static void set_nan(struct bp_pose *J, struct bp_knee_deriv *d, int nd)
{
	int i;
	bp_pose_set_nan(J);
	for (i = 0; d && i < nd; i++) {
		bp_vec_set(d[i].w, NAN, NAN, NAN);
		bp_vec_set(d[i].v, NAN, NAN, NAN);
	}
}

int bp_knee_eval(struct bp_knee *k, const double *q, struct bp_pose *J,
                 struct bp_knee_deriv *dq, struct bp_knee_deriv *dth)
{
	int nq = bp_knee_ndof(k->par.model), nth = bp_knee_ntheta(k->par.model);
	int i;
	double Rot[9], a[3][3], d0[3], r[3];
	for (i = 0; i < nq; i++)
		if (!isfinite(q[i])) {
			set_nan(J, dq, nq);
			set_nan(J, dth, nth);
			return BP_EINVAL;
		}
	if (k->par.model == BP_KNEE_LINKAGE) {
		struct bp_pose F;
		double w[3], v[3], x[3];
		if (bp_fbl_solve_deriv(&k->fbl, q[0] * DEG, &F, w, v) != BP_OK) {
			set_nan(J, dq, nq);
			return BP_EDEGEN;
		}
		bp_pose_compose(J, &F, &k->E);
		if (dq) {
			/* J = F E: the same rate, and the origin moves with
			 * the link frame: v + w x (o_J - o_F). */
			bp_vec_sub(x, J->o, F.o);
			bp_vec_copy(dq[0].w, w);
			bp_vec_cross(dq[0].v, w, x);
			bp_vec_add(dq[0].v, dq[0].v, v);
		}
		return BP_OK;
	}
	rotation(k, q, Rot, a);
	bp_mat_mul(J->R, Rot, k->J0.R);
	bp_vec_sub(d0, k->J0.o, k->par.c);
	bp_mat_vec(r, Rot, d0);
	bp_vec_add(J->o, r, k->par.c);
	if (k->par.model == BP_KNEE_FREE)
		bp_vec_add(J->o, J->o, q + 3);
	if (dq) {
		int nr = nq < 3 ? nq : 3;
		for (i = 0; i < nr; i++) {
			bp_vec_copy(dq[i].w, a[i]);
			bp_vec_cross(dq[i].v, a[i], r);
		}
		for (i = 3; i < nq; i++) {
			bp_vec_set(dq[i].w, 0, 0, 0);
			bp_vec_set(dq[i].v, 0, 0, 0);
			dq[i].v[i - 3] = 1;
		}
	}
	if (dth && nth == 3) {
		/* d o / d c = I - Rot. */
		for (i = 0; i < 3; i++) {
			int j;
			bp_vec_set(dth[i].w, 0, 0, 0);
			for (j = 0; j < 3; j++)
				dth[i].v[j] = (i == j ? 1.0 : 0.0) - Rot[3 * j + i];
		}
	} else if (dth && nth == 4) {
		/* Turning u by e (perpendicular): the rate of Rot(u, q) is
		 * sin q e + (1 - cos q) u x e (the left Jacobian of the
		 * exponential map applied to q e).  Moving c by e: o moves by
		 * (I - Rot) e. */
		double e[2][3], s = sin(q[0]), c1 = 1 - cos(q[0]), ue[3], Re[3];
		bp_knee_hinge_basis(k->par.u, e[0], e[1]);
		for (i = 0; i < 2; i++) {
			bp_vec_cross(ue, k->par.u, e[i]);
			bp_vec_scale(dth[i].w, e[i], s);
			bp_vec_axpy(dth[i].w, dth[i].w, c1, ue);
			bp_vec_cross(dth[i].v, dth[i].w, r);
			bp_vec_set(dth[2 + i].w, 0, 0, 0);
			bp_mat_vec(Re, Rot, e[i]);
			bp_vec_sub(dth[2 + i].v, e[i], Re);
		}
	}
	return BP_OK;
}

/* ---- projection -------------------------------------------------------- */

/* The angle about u that best matches the rotation M (knee.h). */
static double hinge_angle(const double u[3], const double M[9])
{
	double w[3], Mu[3];
	w[0] = M[7] - M[5];
	w[1] = M[2] - M[6];
	w[2] = M[3] - M[1];
	bp_mat_vec(Mu, M, u);
	return atan2(bp_vec_dot(u, w),
	             M[0] + M[4] + M[8] - bp_vec_dot(u, Mu));
}

int bp_knee_project(const struct bp_knee *k, const struct bp_pose *Jm,
                    double *q)
{
	int nq = bp_knee_ndof(k->par.model), i;
	double M[9], R0t[9];
	for (i = 0; i < nq; i++)
		q[i] = NAN;
	for (i = 0; i < 9; i++)
		if (!isfinite(Jm->R[i]))
			return BP_EINVAL;
	if (!bp_vec_isfinite(Jm->o))
		return BP_EINVAL;
	if (k->par.model == BP_KNEE_LINKAGE) {
		double A[9], B[9], a[3];
		/* F(flexion) E has rotation Rot(a, flexion) RL RG R_E with
		 * a = -RL e_z (fbl.h). */
		bp_mat_mul(A, k->fbl.RL, k->fbl.RG);
		bp_mat_mul(B, A, k->E.R);
		bp_mat_transpose(A, B);
		bp_mat_mul(M, Jm->R, A);
		for (i = 0; i < 3; i++)
			a[i] = -k->fbl.RL[3 * i + 2];
		q[0] = hinge_angle(a, M);
		return BP_OK;
	}
	bp_mat_transpose(R0t, k->J0.R);
	bp_mat_mul(M, Jm->R, R0t);
	if (k->par.model == BP_KNEE_HINGE) {
		q[0] = hinge_angle(k->par.u, M);
		return BP_OK;
	}
	/* M = Rot_z(a) Rot_x(b) Rot_y(g): M21 = sin b, M01 = -sin a cos b,
	 * M11 = cos a cos b, M20 = -cos b sin g, M22 = cos b cos g. */
	q[0] = atan2(-M[1], M[4]);
	q[1] = asin(M[7] > 1 ? 1 : M[7] < -1 ? -1 : M[7]);
	if (nq >= 3)
		q[2] = atan2(-M[6], M[8]);
	if (k->par.model == BP_KNEE_FREE) {
		double d0[3], r[3];
		bp_vec_sub(d0, k->J0.o, k->par.c);
		bp_mat_vec(r, M, d0);
		for (i = 0; i < 3; i++)
			q[3 + i] = Jm->o[i] - r[i] - k->par.c[i];
	}
	return BP_OK;
}

/* ---- calibration parameters ------------------------------------------ */

void bp_knee_hinge_basis(const double u[3], double e1[3], double e2[3])
{
	double ax[3] = {0, 0, 0};
	int i, m = 0;
	for (i = 1; i < 3; i++)
		if (fabs(u[i]) < fabs(u[m]))
			m = i;
	ax[m] = 1;
	bp_vec_axpy(e1, ax, -bp_vec_dot(ax, u), u);
	bp_vec_normalize(e1);
	bp_vec_cross(e2, u, e1);
}

int bp_knee_theta_step(struct bp_knee *k, const double *dth)
{
	int n = bp_knee_ntheta(k->par.model), i;
	for (i = 0; i < n; i++)
		if (!isfinite(dth[i]))
			return BP_EINVAL;
	if (n == 3) {
		bp_vec_add(k->par.c, k->par.c, dth);
		return BP_OK;
	}
	if (n == 4) {
		double e1[3], e2[3], u[3];
		bp_knee_hinge_basis(k->par.u, e1, e2);
		bp_vec_axpy(u, k->par.u, dth[0], e1);
		bp_vec_axpy(u, u, dth[1], e2);
		if (!(bp_vec_normalize(u) > 1e-12))
			return BP_EINVAL;
		bp_vec_axpy(k->par.c, k->par.c, dth[2], e1);
		bp_vec_axpy(k->par.c, k->par.c, dth[3], e2);
		bp_vec_copy(k->par.u, u);
		return BP_OK;
	}
	return BP_EINVAL;
}
