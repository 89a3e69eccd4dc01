/*
 * fbl.c - the four-bar linkage knee model (fbl.h): closure in closed form
 * on the physical branch, with the paper's alpha0 and theta0 offsets.
 */
#include "bonepose/error.h"
#include "bonepose/geom.h"
#include "bonepose/fbl.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define RAD (3.14159265358979323846 / 180.0)

void bp_fbl_params_default(struct bp_fbl_params *p)
{
	p->l_acl = BP_FBL_L_ACL;
	p->l_pcl = BP_FBL_L_PCL;
	p->d_femur = BP_FBL_D_FEMUR;
	p->d_tibia = BP_FBL_D_TIBIA;
	p->alpha0 = BP_FBL_ALPHA0;
	p->theta0 = BP_FBL_THETA0;
}

/* Names compare case-insensitively, with '-' and '_' alike. */
static int name_eq(const char *a, const char *b)
{
	for (; *a && *b; a++, b++) {
		int ca = *a == '-' ? '_' : tolower((unsigned char)*a);
		int cb = *b == '-' ? '_' : tolower((unsigned char)*b);
		if (ca != cb)
			return 0;
	}
	return *a == *b;
}

int bp_fbl_params_set(struct bp_fbl_params *p, const char *name, double v)
{
	if (name_eq(name, "L_ACL"))
		p->l_acl = v;
	else if (name_eq(name, "L_PCL"))
		p->l_pcl = v;
	else if (name_eq(name, "D_femur"))
		p->d_femur = v;
	else if (name_eq(name, "D_tibia"))
		p->d_tibia = v;
	else if (name_eq(name, "alpha0"))
		p->alpha0 = v;
	else if (name_eq(name, "theta0"))
		p->theta0 = v;
	else
		return BP_EINVAL;
	return BP_OK;
}

int bp_fbl_params_check(const struct bp_fbl_params *p, struct bp_error *err)
{
	const char *bad = NULL;
	if (!(isfinite(p->l_acl) && p->l_acl > 0))
		bad = "L_ACL";
	else if (!(isfinite(p->l_pcl) && p->l_pcl > 0))
		bad = "L_PCL";
	else if (!(isfinite(p->d_femur) && p->d_femur > 0))
		bad = "D_femur";
	else if (!(isfinite(p->d_tibia) && p->d_tibia > 0))
		bad = "D_tibia";
	if (bad) {
		bp_error_set(err, BP_EINVAL, "%s must be a positive length",
		             bad);
		return BP_EINVAL;
	}
	if (!(fabs(p->alpha0) < 90))
		bad = "alpha0";
	else if (!(fabs(p->theta0) < 90))
		bad = "theta0";
	if (bad) {
		bp_error_set(err, BP_EINVAL, "%s must be an angle within (-90, "
		             "90) deg", bad);
		return BP_EINVAL;
	}
	return BP_OK;
}

/* Rotation about Y with exact zeros and one (no rounding of 1 - c + c). */
static void rot_y(double R[9], double a)
{
	double c = cos(a), s = sin(a);
	R[0] = c;  R[1] = 0; R[2] = s;
	R[3] = 0;  R[4] = 1; R[5] = 0;
	R[6] = -s; R[7] = 0; R[8] = c;
}

/* Move a pair of plane points along its line, about its midpoint, to the
 * distance d. */
static int set_distance(double a[2], double b[2], double d)
{
	double m0 = 0.5 * (a[0] + b[0]), m1 = 0.5 * (a[1] + b[1]);
	double u0 = b[0] - a[0], u1 = b[1] - a[1], n = hypot(u0, u1);
	if (!(n > 1e-6))
		return BP_EINVAL;
	u0 /= n;
	u1 /= n;
	a[0] = m0 - 0.5 * d * u0;
	a[1] = m1 - 0.5 * d * u1;
	b[0] = m0 + 0.5 * d * u0;
	b[1] = m1 + 0.5 * d * u1;
	return BP_OK;
}

static double cross2(const double u[2], const double v[2])
{
	return u[0] * v[1] - u[1] * v[0];
}

int bp_fbl_init(struct bp_fbl *m, const struct bp_fbl_params *p,
                const double af[3], const double pf[3], const double at[3],
                const double pt[3], struct bp_error *err)
{
	if (bp_fbl_params_check(p, err) != BP_OK)
		return BP_EINVAL;
	if (!bp_vec_isfinite(af) || !bp_vec_isfinite(pf) ||
	    !bp_vec_isfinite(at) || !bp_vec_isfinite(pt)) {
		bp_error_set(err, BP_EINVAL, "an attachment point is not finite");
		return BP_EINVAL;
	}
	if (fabs(af[2] - pf[2]) > 1e-6 || fabs(at[2] - pt[2]) > 1e-6) {
		int fem = fabs(af[2] - pf[2]) > 1e-6;
		bp_error_set(err, BP_EINVAL, "the %s attachments are not in "
		             "one sagittal plane (their z differ by %g mm)",
		             fem ? "femoral" : "tibial",
		             fem ? fabs(af[2] - pf[2]) : fabs(at[2] - pt[2]));
		return BP_EINVAL;
	}
	m->par = *p;
	m->fa[0] = af[0]; m->fa[1] = af[1];
	m->fp[0] = pf[0]; m->fp[1] = pf[1];
	m->ta[0] = at[0]; m->ta[1] = at[1];
	m->tp[0] = pt[0]; m->tp[1] = pt[1];
	m->zf = 0.5 * (af[2] + pf[2]);
	m->zt = 0.5 * (at[2] + pt[2]);
	if (set_distance(m->fa, m->fp, p->d_femur) != BP_OK ||
	    set_distance(m->ta, m->tp, p->d_tibia) != BP_OK) {
		bp_error_set(err, BP_EINVAL, "the ACL and PCL attachments "
		             "coincide");
		return BP_EINVAL;
	}
	/* The distal side is told from the femoral head's direction (+y):
	 * the femoral link must not run along the long axis. */
	if (fabs(m->fp[0] - m->fa[0]) < 0.1 * p->d_femur) {
		bp_error_set(err, BP_EINVAL, "the femoral link runs along the "
		             "femoral long axis: the distal side is undefined");
		return BP_EINVAL;
	}
	rot_y(m->RL, p->alpha0 * RAD);
	rot_y(m->RG, (p->theta0 - p->alpha0) * RAD);
	m->have_prev = 0;
	return BP_OK;
}

void bp_fbl_reset(struct bp_fbl *m)
{
	m->have_prev = 0;
}

/* The tibial link turned by -flexion: Q v. */
static void turn(double out[2], double c, double s, const double v[2])
{
	out[0] = c * v[0] + s * v[1];
	out[1] = -s * v[0] + c * v[1];
}

/* Do segments p1-p2 and q1-q2 meet? */
static int segments_cross(const double p1[2], const double p2[2],
                          const double q1[2], const double q2[2])
{
	double r[2] = {p2[0] - p1[0], p2[1] - p1[1]};
	double s[2] = {q2[0] - q1[0], q2[1] - q1[1]};
	double qp[2] = {q1[0] - p1[0], q1[1] - p1[1]};
	double den = cross2(r, s), t, u;
	if (den == 0)
		return 0;
	t = cross2(qp, s) / den;
	u = cross2(qp, r) / den;
	return t >= 0 && t <= 1 && u >= 0 && u <= 1;
}

/* Both roots; 0 when the circles do not meet. */
static int roots(const struct bp_fbl *m, double flex, double X[2][2],
                 double w[2], int phys[2], double distal[2])
{
	double c = cos(flex * RAD), s = sin(flex * RAD);
	double b[2] = {m->tp[0] - m->ta[0], m->tp[1] - m->ta[1]};
	double c2[2], e[2], n[2], d, a, h2, h, r1 = m->par.l_acl,
	       r2 = m->par.l_pcl, u[2], side;
	int k;
	turn(w, c, s, b);
	c2[0] = m->fp[0] - w[0];
	c2[1] = m->fp[1] - w[1];
	e[0] = c2[0] - m->fa[0];
	e[1] = c2[1] - m->fa[1];
	d = hypot(e[0], e[1]);
	if (!(d > 0) || d > r1 + r2 || d < fabs(r1 - r2))
		return 0;
	e[0] /= d;
	e[1] /= d;
	n[0] = -e[1];
	n[1] = e[0];
	a = (r1 * r1 - r2 * r2 + d * d) / (2 * d);
	h2 = r1 * r1 - a * a;
	h = h2 > 0 ? sqrt(h2) : 0;
	u[0] = m->fp[0] - m->fa[0];
	u[1] = m->fp[1] - m->fa[1];
	/* The proximal side of the femoral link's line is the side of +y. */
	side = u[0] > 0 ? 1.0 : -1.0;
	for (k = 0; k < 2; k++) {
		double sg = k ? -1.0 : 1.0, tp[2], va[2], vp[2];
		X[k][0] = m->fa[0] + a * e[0] + sg * h * n[0];
		X[k][1] = m->fa[1] + a * e[1] + sg * h * n[1];
		tp[0] = X[k][0] + w[0];
		tp[1] = X[k][1] + w[1];
		va[0] = X[k][0] - m->fa[0];
		va[1] = X[k][1] - m->fa[1];
		vp[0] = tp[0] - m->fa[0];
		vp[1] = tp[1] - m->fa[1];
		/* Distal: both tibial attachments on the other side from +y. */
		distal[k] = side * (cross2(u, va) + cross2(u, vp));
		phys[k] = side * cross2(u, va) < 0 && side * cross2(u, vp) < 0 &&
		          segments_cross(m->fa, X[k], m->fp, tp);
	}
	return 2;
}

int bp_fbl_roots(const struct bp_fbl *m, double flexion, double ta[2][2],
                 int physical[2])
{
	double w[2], distal[2];
	return roots(m, flexion, ta, w, physical, distal);
}

int bp_fbl_solve(struct bp_fbl *m, double flexion, struct bp_pose *tib)
{
	double X[2][2], w[2], distal[2], Q[9], M[9], p[3], bA[2], c, s;
	int phys[2], k;
	if (!isfinite(flexion) || roots(m, flexion, X, w, phys, distal) != 2) {
		bp_pose_set_nan(tib);
		return BP_EDEGEN;
	}
	if (m->have_prev) {
		double d0 = hypot(X[0][0] - m->prev[0], X[0][1] - m->prev[1]);
		double d1 = hypot(X[1][0] - m->prev[0], X[1][1] - m->prev[1]);
		k = d1 < d0;
	} else if (phys[0] != phys[1]) {
		k = phys[1];
	} else if (phys[0]) {
		k = distal[1] < distal[0];
	} else {
		bp_pose_set_nan(tib);
		return BP_EDEGEN;
	}
	m->have_prev = 1;
	m->prev[0] = X[k][0];
	m->prev[1] = X[k][1];
	/* Tibial link frame in the linkage plane: Rz(-flexion), origin p
	 * with X = p + Q b_A, and the tibial pair brought into the plane. */
	c = cos(flexion * RAD);
	s = sin(flexion * RAD);
	turn(bA, c, s, m->ta);
	p[0] = X[k][0] - bA[0];
	p[1] = X[k][1] - bA[1];
	p[2] = m->zf - m->zt;
	Q[0] = c;  Q[1] = s; Q[2] = 0;
	Q[3] = -s; Q[4] = c; Q[5] = 0;
	Q[6] = 0;  Q[7] = 0; Q[8] = 1;
	bp_mat_mul(M, Q, m->RG);
	bp_mat_mul(tib->R, m->RL, M);
	bp_mat_vec(tib->o, m->RL, p);
	return BP_OK;
}

int bp_fbl_solve_deriv(struct bp_fbl *m, double flexion, struct bp_pose *tib,
                       double w[3], double v[3])
{
	double c, s, b[2], d[2], dd[2], ea[2], ep[2], det, rhs, dX[2], bA[2],
	       dp[3];
	int i;
	if (bp_fbl_solve(m, flexion, tib) != BP_OK) {
		bp_vec_set(w, NAN, NAN, NAN);
		bp_vec_set(v, NAN, NAN, NAN);
		return BP_EDEGEN;
	}
	c = cos(flexion * RAD);
	s = sin(flexion * RAD);
	b[0] = m->tp[0] - m->ta[0];
	b[1] = m->tp[1] - m->ta[1];
	turn(d, c, s, b);
	/* d(Q v)/dflexion = (Q v)_y, -(Q v)_x per radian. */
	dd[0] = d[1];
	dd[1] = -d[0];
	/* ea . X' = 0 and ep . (X' + d') = 0, X = T_A (m->prev). */
	ea[0] = m->prev[0] - m->fa[0];
	ea[1] = m->prev[1] - m->fa[1];
	ep[0] = m->prev[0] + d[0] - m->fp[0];
	ep[1] = m->prev[1] + d[1] - m->fp[1];
	det = cross2(ea, ep);
	if (!(fabs(det) > 1e-9 * hypot(ea[0], ea[1]) * hypot(ep[0], ep[1]))) {
		bp_pose_set_nan(tib);
		bp_vec_set(w, NAN, NAN, NAN);
		bp_vec_set(v, NAN, NAN, NAN);
		return BP_EDEGEN;
	}
	rhs = -(ep[0] * dd[0] + ep[1] * dd[1]);
	dX[0] = -ea[1] * rhs / det;
	dX[1] = ea[0] * rhs / det;
	/* The link frame's origin p = X - Q b_A (bp_fbl_solve()). */
	turn(bA, c, s, m->ta);
	dp[0] = dX[0] - bA[1];
	dp[1] = dX[1] + bA[0];
	dp[2] = 0;
	bp_mat_vec(v, m->RL, dp);
	/* R = RL Rz(-flexion) RG: dR = -[RL e_z]x R. */
	for (i = 0; i < 3; i++)
		w[i] = -m->RL[3 * i + 2];
	return BP_OK;
}

void bp_fbl_attachments(const struct bp_fbl *m, double af[3], double pf[3],
                        double at[3], double pt[3])
{
	double v[3];
	if (af) {
		bp_vec_set(v, m->fa[0], m->fa[1], m->zf);
		bp_mat_vec(af, m->RL, v);
	}
	if (pf) {
		bp_vec_set(v, m->fp[0], m->fp[1], m->zf);
		bp_mat_vec(pf, m->RL, v);
	}
	/* Tibial attachments: in the link frame (x, y, zt); in the tibia
	 * frame RG^T of that. */
	if (at) {
		bp_vec_set(v, m->ta[0], m->ta[1], m->zt);
		bp_mat_tvec(at, m->RG, v);
	}
	if (pt) {
		bp_vec_set(v, m->tp[0], m->tp[1], m->zt);
		bp_mat_tvec(pt, m->RG, v);
	}
}

int bp_fbl_segments(struct bp_fbl *m, const double fh[3], const double hip[3],
                    double thigh, double flexion, struct bp_pose *femur,
                    struct bp_pose *tibia)
{
	struct bp_pose T;
	double r[3];
	if (bp_fbl_solve(m, flexion, &T) != BP_OK) {
		bp_pose_set_nan(femur);
		bp_pose_set_nan(tibia);
		return BP_EDEGEN;
	}
	/* A rotation about Z, with its zeros exact. */
	bp_mat_rot_z(femur->R, thigh * RAD);
	femur->R[2] = femur->R[5] = femur->R[6] = femur->R[7] = 0;
	femur->R[8] = 1;
	bp_mat_vec(r, femur->R, fh);
	bp_vec_sub(femur->o, hip, r);
	bp_pose_compose(tibia, femur, &T);
	return BP_OK;
}
