/*
 * hjc.c - the pelvic frame and the regression hip joint centres (hjc.h).
 *
 * Every equation is written once, in bp_hjc_local(), in the pelvic frame
 * of hjc.h (X anterior, Y up, Z right); the laboratory positions follow
 * by the frame's pose, the left side by mirroring z.
 */
#include "bonepose/anat.h"
#include "bonepose/error.h"
#include "bonepose/geom.h"
#include "hjc.h"
#include "bonepose/strv.h"

#include <math.h>
#include <string.h>

#define DEG (3.14159265358979323846 / 180.0)

static void pelvis_nan(struct bp_pelvis *pel)
{
	bp_pose_set_nan(&pel->frame);
	pel->pw = pel->pd = NAN;
	bp_vec_set(pel->post, NAN, NAN, NAN);
}

int bp_hjc_pelvis(struct bp_pelvis *pel, const double lasi[3],
                  const double rasi[3], const double lpsi[3],
                  const double rpsi[3], const double sacr[3])
{
	double o[3], s[3], z[3], a[3], x[3], y[3], zz[3];
	struct bp_pose t;
	int st;
	pelvis_nan(pel);
	if (!lasi || !rasi)
		return BP_EINVAL;
	if (sacr && !lpsi && !rpsi) {
		if (!bp_vec_isfinite(sacr))
			return BP_EINVAL;
		bp_vec_copy(s, sacr);
	} else if (!sacr && lpsi && rpsi) {
		if (!bp_vec_isfinite(lpsi) || !bp_vec_isfinite(rpsi))
			return BP_EINVAL;
		bp_vec_add(s, lpsi, rpsi);
		bp_vec_scale(s, s, 0.5);
	} else {
		return BP_EINVAL;
	}
	if (!bp_vec_isfinite(lasi) || !bp_vec_isfinite(rasi))
		return BP_EINVAL;
	bp_vec_add(o, lasi, rasi);
	bp_vec_scale(o, o, 0.5);
	bp_vec_sub(z, rasi, lasi);
	bp_vec_sub(a, o, s);
	/*
	 * bp_frame_yz() with its Y along Z and its Z hint the anterior
	 * direction builds the same orthogonalisation (and degeneracy test)
	 * with the axes renamed: its columns are (Y, Z, X) of the pelvis.
	 */
	st = bp_frame_yz(&t, o, z, a);
	if (st != BP_OK)
		return st;
	bp_mat_col(y, t.R, 0);
	bp_mat_col(zz, t.R, 1);
	bp_mat_col(x, t.R, 2);
	bp_mat_set_cols(pel->frame.R, x, y, zz);
	bp_vec_copy(pel->frame.o, o);
	pel->pw = bp_vec_norm(z);
	pel->pd = bp_vec_norm(a);
	bp_vec_copy(pel->post, s);
	return BP_OK;
}

void bp_hjc_params_default(struct bp_hjc_params *p)
{
	p->leg_length = NAN;
	p->marker_radius = NAN;
	p->x_dis = NAN;
	p->theta = 28.4 * DEG;
	p->beta = 18.0 * DEG;
}

static int positive(double v) { return isfinite(v) && v > 0; }

int bp_hjc_local(double right[3], enum bp_hjc_method m, double pw,
                 double pd, const struct bp_hjc_params *p)
{
	bp_vec_set(right, NAN, NAN, NAN);
	if (!positive(pw))
		return BP_EINVAL;
	switch (m) {
	case BP_HJC_HARRINGTON:
		if (!positive(pd))
			return BP_EINVAL;
		/* Harrington et al. 2007, the PW/PD-only equations. */
		bp_vec_set(right, -0.24 * pd - 9.9, -0.30 * pw - 10.9,
		           0.33 * pw + 7.3);
		return BP_OK;
	case BP_HJC_HARRINGTON_LL:
		if (!positive(pd) || !p || !positive(p->leg_length))
			return BP_EINVAL;
		/* Harrington et al. 2007, with leg length. */
		bp_vec_set(right, -0.24 * pd - 9.9,
		           -0.16 * pw - 0.04 * p->leg_length - 7.1,
		           0.28 * pd + 0.16 * pw + 7.9);
		return BP_OK;
	case BP_HJC_BELL:
		/* Bell et al. 1989/1990, fractions of PW. */
		bp_vec_set(right, -0.19 * pw, -0.30 * pw, 0.36 * pw);
		return BP_OK;
	case BP_HJC_DAVIS: {
		double c, xd, d, ct, st, cb, sb;
		if (!p || !positive(p->leg_length) ||
		    !isfinite(p->marker_radius) || p->marker_radius < 0 ||
		    !isfinite(p->theta) || !isfinite(p->beta) ||
		    (!isnan(p->x_dis) && !isfinite(p->x_dis)))
			return BP_EINVAL;
		/* Davis et al. 1991 eqs. (4)-(7), mapped from their (X
		 * anterior, Y left, Z up) labelling: x = X, y = Z, z = -Y. */
		c = 0.115 * p->leg_length - 15.3;
		xd = isnan(p->x_dis) ? 0.1288 * p->leg_length - 48.56
		                     : p->x_dis;
		d = xd + p->marker_radius;
		ct = cos(p->theta);
		st = sin(p->theta);
		cb = cos(p->beta);
		sb = sin(p->beta);
		bp_vec_set(right, c * ct * sb - d * cb, -c * ct * cb - d * sb,
		           0.5 * pw - c * st);
		return BP_OK;
	}
	}
	return BP_EINVAL;
}

int bp_hjc_regress(double right[3], double left[3],
                   const struct bp_pelvis *pel, enum bp_hjc_method m,
                   const struct bp_hjc_params *p)
{
	double r[3], l[3];
	int st, i;
	bp_vec_set(right, NAN, NAN, NAN);
	bp_vec_set(left, NAN, NAN, NAN);
	if (!bp_vec_isfinite(pel->frame.o))
		return BP_EINVAL;
	for (i = 0; i < 9; i++)
		if (!isfinite(pel->frame.R[i]))
			return BP_EINVAL;
	st = bp_hjc_local(r, m, pel->pw, pel->pd, p);
	if (st != BP_OK)
		return st;
	bp_vec_set(l, r[0], r[1], -r[2]);
	bp_pose_apply(right, &pel->frame, r);
	bp_pose_apply(left, &pel->frame, l);
	return BP_OK;
}

int bp_hjc_pelvis_markers(struct bp_pelvis *pel, const double *y, size_t m)
{
	if (m == 4)
		return bp_hjc_pelvis(pel, y, y + 3, y + 6, y + 9, NULL);
	if (m == 3)
		return bp_hjc_pelvis(pel, y, y + 3, NULL, NULL, y + 6);
	return bp_hjc_pelvis(pel, NULL, NULL, NULL, NULL, NULL);
}

int bp_hjc_regress_markers(double right[3], double left[3], const double *y,
                           size_t m, double pw, enum bp_hjc_method method,
                           const struct bp_hjc_params p[2])
{
	struct bp_pelvis pel;
	double dummy[3];
	int st = bp_hjc_pelvis_markers(&pel, y, m);
	bp_vec_set(right, NAN, NAN, NAN);
	bp_vec_set(left, NAN, NAN, NAN);
	if (st != BP_OK)
		return st;
	if (!isnan(pw))
		pel.pw = pw;
	bp_hjc_regress(right, dummy, &pel, method, &p[0]);
	bp_hjc_regress(dummy, left, &pel, method, &p[1]);
	return BP_OK;
}

double bp_hjc_regression_gap(const double *pel, size_t m, const double *c,
                             size_t n, int side)
{
	double s = 0;
	size_t k, used = 0;
	for (k = 0; k < n; k++) {
		struct bp_pelvis pv;
		double r[3], l[3];
		if (bp_hjc_pelvis_markers(&pv, pel + 3 * k * m, m) != BP_OK ||
		    !bp_vec_isfinite(c + 3 * k) ||
		    bp_hjc_regress(r, l, &pv, BP_HJC_HARRINGTON, NULL) != BP_OK)
			continue;
		s += bp_vec_dist(side == BP_LEFT ? l : r, c + 3 * k);
		used++;
	}
	return used ? s / (double)used : NAN;
}

static const char *const method_names[] = {"harrington", "harrington-ll",
                                           "bell", "davis"};

#define NMETHODS (sizeof method_names / sizeof *method_names)

const char *bp_hjc_method_name(enum bp_hjc_method m)
{
	return bp_name_at(method_names, NMETHODS, (long)m);
}

int bp_hjc_method_parse(enum bp_hjc_method *m, const char *s)
{
	long i = bp_name_index(method_names, NMETHODS, s);
	if (i < 0)
		return BP_EINVAL;
	*m = (enum bp_hjc_method)i;
	return BP_OK;
}
