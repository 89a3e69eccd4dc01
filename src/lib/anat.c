/*
 * anat.c - anatomical frames and the Grood & Suntay knee JCS (anat.h).
 */
#include "bonepose/error.h"
#include "bonepose/geom.h"
#include "bonepose/anat.h"

#include <math.h>

#define DEG (180.0 / 3.14159265358979323846)

int bp_femur_frame(struct bp_pose *P, const double FH[3], const double LE[3],
                   const double ME[3], int side)
{
	double o[3], y[3], z[3];
	bp_vec_add(o, LE, ME);
	bp_vec_scale(o, o, 0.5);
	bp_vec_sub(y, FH, o);
	if (side == BP_LEFT)
		bp_vec_sub(z, ME, LE);
	else
		bp_vec_sub(z, LE, ME);
	return bp_frame_yz(P, o, y, z);
}

int bp_tibia_frame(struct bp_pose *P, const double MC[3], const double LC[3],
                   const double MM[3], const double LM[3], int side)
{
	double o[3], im[3], y[3], z[3];
	bp_vec_add(o, MC, LC);
	bp_vec_scale(o, o, 0.5);
	bp_vec_add(im, MM, LM);
	bp_vec_scale(im, im, 0.5);
	bp_vec_sub(y, o, im);
	if (side == BP_LEFT)
		bp_vec_sub(z, MC, LC);
	else
		bp_vec_sub(z, LC, MC);
	return bp_frame_yz(P, o, y, z);
}

static void jcs_nan(struct bp_jcs *j)
{
	j->flexion = j->abduction = j->internal = NAN;
	j->anterior = j->proximal = j->medial = NAN;
}

int bp_grood_suntay(struct bp_jcs *out, const struct bp_pose *f,
                    const struct bp_pose *t, int side)
{
	double Xf[3], Yf[3], Zf[3], Xt[3], Yt[3], Zt[3];
	double e1[3], e2[3], e3[3], d[3];
	double n, c, d1, d3, q1, q2, q3;
	int i;
	for (i = 0; i < 9; i++)
		if (!isfinite(f->R[i]) || !isfinite(t->R[i])) {
			jcs_nan(out);
			return BP_EINVAL;
		}
	if (!bp_vec_isfinite(f->o) || !bp_vec_isfinite(t->o)) {
		jcs_nan(out);
		return BP_EINVAL;
	}
	bp_mat_col(Xf, f->R, 0);
	bp_mat_col(Yf, f->R, 1);
	bp_mat_col(Zf, f->R, 2);
	bp_mat_col(Xt, t->R, 0);
	bp_mat_col(Yt, t->R, 1);
	bp_mat_col(Zt, t->R, 2);
	bp_vec_copy(e1, Zf);
	bp_vec_copy(e3, Yt);
	bp_vec_cross(e2, e3, e1);
	n = bp_vec_normalize(e2);
	if (!(n >= BP_JCS_MIN_FLOATING)) {
		jcs_nan(out);
		return BP_EDEGEN;
	}
	c = bp_vec_dot(e1, e3);
	if (c > 1)
		c = 1;
	if (c < -1)
		c = -1;
	out->flexion = atan2(-bp_vec_dot(e2, Yf), bp_vec_dot(e2, Xf)) * DEG;
	out->abduction = asin(-c) * DEG;
	out->internal = atan2(bp_vec_dot(e2, Zt), bp_vec_dot(e2, Xt)) * DEG;
	/* Non-orthogonal decomposition: e2 is orthogonal to e1 and e3. */
	bp_vec_sub(d, t->o, f->o);
	q2 = bp_vec_dot(d, e2);
	d1 = bp_vec_dot(d, e1);
	d3 = bp_vec_dot(d, e3);
	q1 = (d1 - c * d3) / (1.0 - c * c);
	q3 = (d3 - c * d1) / (1.0 - c * c);
	out->anterior = q2;
	out->proximal = q3;
	out->medial = -q1;
	if (side == BP_LEFT) {
		out->abduction = -out->abduction;
		out->internal = -out->internal;
		out->medial = -out->medial;
	}
	return BP_OK;
}
