/*
 * forceplate.c - the force platforms of forceplate.h: their description
 * from the FORCE_PLATFORM group, and the reaction from one sample.
 */
#include "bonepose/c3d.h"
#include "bonepose/error.h"
#include "bonepose/forceplate.h"
#include "bonepose/geom.h"
#include "bonepose/strv.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A unit as compared: lower case, without blanks, dots, stars and middle
 * dots ("N.mm", "N mm", "N*mm" and "N·mm" are "nmm"). */
static void unit_key(char *dst, size_t n, const char *u)
{
	size_t k = 0;
	for (; *u && k + 1 < n; u++) {
		unsigned char ch = (unsigned char)*u;
		if (ch == ' ' || ch == '.' || ch == '*' || ch == '-')
			continue;
		if (ch == 0xc2 && (unsigned char)u[1] == 0xb7) {
			u++;
			continue;
		}
		dst[k++] = (char)tolower(ch);
	}
	dst[k] = '\0';
}

/* What a channel's values are: a force, a length (type 1's centre of
 * pressure) or a moment. */
enum quantity { FORCE, LENGTH, MOMENT };

/* The factor from a channel's unit to N, mm or N mm; 0 for a unit not
 * known.  A channel without units is in N, mm (a length or a moment's
 * length in the points' unit, unit_mm mm). */
static double unit_factor(const char *unit, enum quantity q, double unit_mm)
{
	static const struct {
		const char *key;
		enum quantity q;
		double f;
	} known[] = {
		{"n", FORCE, 1},       {"nt", FORCE, 1},       {"newton", FORCE, 1},
		{"kn", FORCE, 1000},   {"mm", LENGTH, 1},      {"cm", LENGTH, 10},
		{"m", LENGTH, 1000},   {"nmm", MOMENT, 1},     {"ntmm", MOMENT, 1},
		{"nm", MOMENT, 1000},  {"ntm", MOMENT, 1000},  {"knm", MOMENT, 1e6},
		{"ncm", MOMENT, 10}};
	char key[64];
	size_t i;
	unit_key(key, sizeof key, unit);
	if (!key[0])
		return q == FORCE ? 1 : unit_mm;
	for (i = 0; i < sizeof known / sizeof known[0]; i++)
		if (known[i].q == q && strcmp(key, known[i].key) == 0)
			return known[i].f;
	return 0;
}

/* The quantity of a platform's channel j. */
static enum quantity channel_quantity(int type, size_t j)
{
	if (type == 3)
		return FORCE;
	if (j < 3)
		return FORCE;
	if (type == 1)
		return j < 5 ? LENGTH : MOMENT;
	return MOMENT;
}

/* Element i of FORCE_PLATFORM:name (as read into v, nv of them) or a
 * message that it is too short. */
static int need(const char *fname, const char *name, long nv, size_t want,
                size_t plate, struct bp_error *err)
{
	if (nv < 0)
		return bp_error_at(err, BP_EPARSE, fname, 0, "FORCE_PLATFORM:%s "
		                   "is missing (%zu platform%s used)", name, plate,
		                   plate == 1 ? "" : "s");
	if ((size_t)nv < want)
		return bp_error_at(err, BP_EPARSE, fname, 0, "FORCE_PLATFORM:%s "
		                   "has %ld values, too few for platform %zu", name,
		                   nv, plate);
	return BP_OK;
}

/* The platform's axes and centre from its corners. */
static int plate_axes(struct bp_forceplate *p, const char *fname, size_t k,
                      struct bp_error *err)
{
	double x[3], y[3], z[3];
	size_t i, j;
	for (j = 0; j < 3; j++) {
		p->centre[j] = 0;
		for (i = 0; i < 4; i++)
			p->centre[j] += p->corner[i][j] / 4;
	}
	bp_vec_sub(x, p->corner[0], p->corner[1]);
	bp_vec_sub(y, p->corner[0], p->corner[3]);
	bp_vec_cross(z, x, y);
	if (!bp_vec_isfinite(z) || bp_vec_normalize(z) <= 0 ||
	    bp_vec_normalize(x) <= 0)
		return bp_error_at(err, BP_EPARSE, fname, 0, "FORCE_PLATFORM:"
		                   "CORNERS: the corners of platform %zu span no "
		                   "plane", k + 1);
	bp_vec_cross(y, z, x);
	bp_vec_copy(p->axis[0], x);
	bp_vec_copy(p->axis[1], y);
	bp_vec_copy(p->axis[2], z);
	return BP_OK;
}

/* Platform k's channels, checked against the analog channels, and their
 * units. */
static int plate_channels(struct bp_forceplate *p, const struct bp_c3d *c,
                          const struct bp_c3d_analog *a, const char *fname,
                          size_t k, size_t nplates, double unit_mm,
                          struct bp_error *err)
{
	int dims[7];
	double v[BP_FP_MAXCH];
	size_t rows, j;
	long nv;
	int st;
	if (bp_c3d_param_dims(c, "FORCE_PLATFORM", "CHANNEL", dims) < 1)
		return need(fname, "CHANNEL", -1, 0, nplates, err);
	rows = (size_t)dims[0];
	if (rows < p->nch)
		return bp_error_at(err, BP_EPARSE, fname, 0, "FORCE_PLATFORM:"
		                   "CHANNEL has %zu rows; platform %zu, of type "
		                   "%d, has %zu channels", rows, k + 1, p->type,
		                   p->nch);
	nv = bp_c3d_param_numbers(c, "FORCE_PLATFORM", "CHANNEL", NULL, 0);
	if ((st = need(fname, "CHANNEL", nv, rows * (k + 1), k + 1, err)) !=
	    BP_OK)
		return st;
	{
		double *all = malloc((size_t)nv * sizeof *all);
		if (!all)
			return bp_error_at(err, BP_ENOMEM, fname, 0, "out of memory");
		bp_c3d_param_numbers(c, "FORCE_PLATFORM", "CHANNEL", all,
		                     (size_t)nv);
		for (j = 0; j < p->nch; j++)
			v[j] = all[rows * k + j];
		free(all);
	}
	for (j = 0; j < p->nch; j++) {
		enum quantity q = channel_quantity(p->type, j);
		const char *u;
		if (!(v[j] >= 1 && v[j] <= (double)a->nchannels &&
		      v[j] == floor(v[j])))
			return bp_error_at(err, BP_EPARSE, fname, 0,
			                   "FORCE_PLATFORM:CHANNEL: channel %zu of "
			                   "platform %zu is %g, not an analog channel "
			                   "(1 to %zu)", j + 1, k + 1, v[j],
			                   a->nchannels);
		p->channel[j] = (size_t)v[j] - 1;
		u = a->units[p->channel[j]];
		/* Type 4's channels are the calibration matrix's inputs
		 * (volts); its outputs are in N and N times the points' unit. */
		p->chscale[j] = p->type == 4 ? 1 : unit_factor(u, q, unit_mm);
		if (p->chscale[j] == 0)
			return bp_error_at(err, BP_EPARSE, fname, 0, "ANALOG:UNITS: "
			                   "channel %zu (%s) of platform %zu is in "
			                   "'%s', not a unit of %s known here",
			                   p->channel[j] + 1, a->labels[p->channel[j]],
			                   k + 1, u, q == FORCE ? "force (N, kN)" :
			                   q == LENGTH ? "length (mm, cm, m)" :
			                   "moment (N mm, N m)");
	}
	return BP_OK;
}

/* Platform k's calibration matrix (type 4): CAL_MATRIX of dimensions 6,
 * 6 and at least k + 1; element (i, j) at i + 6 j. */
static int plate_cal(struct bp_forceplate *p, const struct bp_c3d *c,
                     const char *fname, size_t k, struct bp_error *err)
{
	int dims[7];
	double *all;
	long nv;
	size_t i, j;
	int nd = bp_c3d_param_dims(c, "FORCE_PLATFORM", "CAL_MATRIX", dims);
	nv = bp_c3d_param_numbers(c, "FORCE_PLATFORM", "CAL_MATRIX", NULL, 0);
	if (nd < 0 || nv < 0)
		return bp_error_at(err, BP_EPARSE, fname, 0, "FORCE_PLATFORM:"
		                   "CAL_MATRIX is missing, and platform %zu is of "
		                   "type 4", k + 1);
	if (nd < 2 || dims[0] != 6 || dims[1] != 6 ||
	    (size_t)nv < 36 * (k + 1))
		return bp_error_at(err, BP_EPARSE, fname, 0, "FORCE_PLATFORM:"
		                   "CAL_MATRIX is not 6 x 6 x %zu or more (platform "
		                   "%zu is of type 4)", k + 1, k + 1);
	if (!(all = malloc((size_t)nv * sizeof *all)))
		return bp_error_at(err, BP_ENOMEM, fname, 0, "out of memory");
	bp_c3d_param_numbers(c, "FORCE_PLATFORM", "CAL_MATRIX", all, (size_t)nv);
	for (i = 0; i < 6; i++)
		for (j = 0; j < 6; j++)
			p->cal[i][j] = all[36 * k + i + 6 * j];
	free(all);
	for (i = 0; i < 6; i++)
		for (j = 0; j < 6; j++)
			if (!isfinite(p->cal[i][j]))
				return bp_error_at(err, BP_EPARSE, fname, 0,
				                   "FORCE_PLATFORM:CAL_MATRIX of platform "
				                   "%zu is not finite", k + 1);
	return BP_OK;
}

static int plate_read(struct bp_forceplate *p, struct bp_c3d *c,
                      const struct bp_c3d_analog *a, const char *fname,
                      size_t k, size_t nplates, const double *types,
                      const double *corners, const double *origins,
                      struct bp_strv *notes, struct bp_error *err)
{
	double unit_mm = bp_c3d_info(c)->unit_mm;
	size_t i, j;
	int st;
	memset(p, 0, sizeof *p);
	if (types[k] != 1 && types[k] != 2 && types[k] != 3 && types[k] != 4)
		return bp_error_at(err, BP_EPARSE, fname, 0, "FORCE_PLATFORM:TYPE:"
		                   " platform %zu is of type %g (types 1, 2, 3 and "
		                   "4 are read)", k + 1, types[k]);
	p->type = (int)types[k];
	p->nch = p->type == 3 ? 8 : 6;
	for (i = 0; i < 4; i++)
		for (j = 0; j < 3; j++)
			p->corner[i][j] = corners[12 * k + 3 * i + j] * unit_mm;
	for (j = 0; j < 3; j++)
		p->origin[j] = origins[3 * k + j] * unit_mm;
	for (i = 0; i < 4; i++)
		if (!bp_vec_isfinite(p->corner[i]))
			return bp_error_at(err, BP_EPARSE, fname, 0, "FORCE_PLATFORM:"
			                   "CORNERS of platform %zu are not finite",
			                   k + 1);
	if (!bp_vec_isfinite(p->origin))
		return bp_error_at(err, BP_EPARSE, fname, 0, "FORCE_PLATFORM:"
		                   "ORIGIN of platform %zu is not finite", k + 1);
	if (p->type == 1) {
		/* Its channels give the centre of pressure itself. */
		p->origin[0] = p->origin[1] = 0;
	}
	if (p->origin[2] > 0) {
		char b[BP_ERROR_MAX];
		snprintf(b, sizeof b, "FORCE_PLATFORM:ORIGIN: platform %zu's "
		         "origin (%g, %g, %g) has a positive z: read as its "
		         "negative, the centre of the surface from the "
		         "transducer's origin", k + 1, origins[3 * k],
		         origins[3 * k + 1], origins[3 * k + 2]);
		if (notes && bp_strv_push(notes, b) != BP_OK)
			return bp_error_at(err, BP_ENOMEM, fname, 0, "out of memory");
		bp_vec_scale(p->origin, p->origin, -1);
	}
	if ((st = plate_axes(p, fname, k, err)) != BP_OK ||
	    (st = plate_channels(p, c, a, fname, k, nplates, unit_mm, err)) !=
	    BP_OK)
		return st;
	if (p->type == 4 && (st = plate_cal(p, c, fname, k, err)) != BP_OK)
		return st;
	if (p->type == 4)
		for (i = 0; i < 6; i++)
			for (j = 0; j < 6; j++)
				p->cal[i][j] *= i < 3 ? 1 : unit_mm;
	return BP_OK;
}

int bp_forceplates_read(struct bp_c3d *c, struct bp_forceplate **fp,
                        size_t *n, struct bp_strv *notes,
                        struct bp_error *err)
{
	const struct bp_c3d_analog *a;
	const char *fname;
	double used, *types = NULL, *corners = NULL, *origins = NULL;
	struct bp_forceplate *v = NULL;
	size_t np, k;
	long nt, nc, no;
	int st;
	*fp = NULL;
	*n = 0;
	if (bp_c3d_param_number(c, "FORCE_PLATFORM", "USED", &used) < 1 ||
	    used == 0)
		return BP_OK;
	if ((st = bp_c3d_analog(c, &a)) != BP_OK) {
		bp_error_at(err, st, NULL, 0, "%s", bp_c3d_error(c));
		return st;
	}
	fname = bp_c3d_name(c);
	if (!(isfinite(used) && used >= 1 && used <= 1000 &&
	      used == floor(used)))
		return bp_error_at(err, BP_EPARSE, fname, 0, "FORCE_PLATFORM:USED "
		                   "is %g", used);
	np = (size_t)used;
	nt = bp_c3d_param_numbers(c, "FORCE_PLATFORM", "TYPE", NULL, 0);
	nc = bp_c3d_param_numbers(c, "FORCE_PLATFORM", "CORNERS", NULL, 0);
	no = bp_c3d_param_numbers(c, "FORCE_PLATFORM", "ORIGIN", NULL, 0);
	if ((st = need(fname, "TYPE", nt, np, np, err)) != BP_OK ||
	    (st = need(fname, "CORNERS", nc, 12 * np, np, err)) != BP_OK ||
	    (st = need(fname, "ORIGIN", no, 3 * np, np, err)) != BP_OK)
		return st;
	types = malloc((size_t)nt * sizeof *types);
	corners = malloc((size_t)nc * sizeof *corners);
	origins = malloc((size_t)no * sizeof *origins);
	v = malloc(np * sizeof *v);
	if (!types || !corners || !origins || !v) {
		st = bp_error_at(err, BP_ENOMEM, fname, 0, "out of memory");
		goto done;
	}
	bp_c3d_param_numbers(c, "FORCE_PLATFORM", "TYPE", types, (size_t)nt);
	bp_c3d_param_numbers(c, "FORCE_PLATFORM", "CORNERS", corners,
	                     (size_t)nc);
	bp_c3d_param_numbers(c, "FORCE_PLATFORM", "ORIGIN", origins, (size_t)no);
	for (k = 0; k < np; k++)
		if ((st = plate_read(&v[k], c, a, fname, k, np, types, corners,
		                     origins, notes, err)) != BP_OK)
			goto done;
	*fp = v;
	*n = np;
	v = NULL;
	st = BP_OK;
done:
	free(types);
	free(corners);
	free(origins);
	free(v);
	return st;
}

void bp_forceplate_wrench(const struct bp_forceplate *p,
                          const double *sample, double fm[6])
{
	double ch[BP_FP_MAXCH], f[3], m[3], r[3];
	size_t i, j;
	for (j = 0; j < p->nch; j++)
		ch[j] = sample[p->channel[j]] * p->chscale[j];
	switch (p->type) {
	case 1: {
		/* F, the centre of pressure (px, py) from the centre and the
		 * free moment: M about the centre = T + p x F. */
		double pc[3] = {ch[3], ch[4], 0}, t[3] = {0, 0, ch[5]};
		bp_vec_set(f, ch[0], ch[1], ch[2]);
		bp_vec_cross(r, pc, f);
		bp_vec_add(m, t, r);
		break;
	}
	case 3: {
		double a = p->origin[0], b = p->origin[1];
		double z0[3] = {0, 0, p->origin[2]};
		bp_vec_set(f, ch[0] + ch[1], ch[2] + ch[3],
		           ch[4] + ch[5] + ch[6] + ch[7]);
		bp_vec_set(m, b * (ch[4] + ch[5] - ch[6] - ch[7]),
		           a * (-ch[4] + ch[5] + ch[6] - ch[7]),
		           b * (-ch[0] + ch[1]) + a * (ch[2] - ch[3]));
		/* about the surface, az0 above the sensors' plane */
		bp_vec_cross(r, f, z0);
		bp_vec_add(m, m, r);
		break;
	}
	case 4:
		for (i = 0; i < 3; i++) {
			f[i] = m[i] = 0;
			for (j = 0; j < 6; j++) {
				f[i] += p->cal[i][j] * ch[j];
				m[i] += p->cal[i + 3][j] * ch[j];
			}
		}
		bp_vec_cross(r, f, p->origin);
		bp_vec_add(m, m, r);
		break;
	default: /* 2 */
		bp_vec_set(f, ch[0], ch[1], ch[2]);
		bp_vec_set(m, ch[3], ch[4], ch[5]);
		/* M about the centre C = M about the origin O + F x (C - O) */
		bp_vec_cross(r, f, p->origin);
		bp_vec_add(m, m, r);
		break;
	}
	for (j = 0; j < 3; j++) {
		fm[j] = f[j];
		fm[3 + j] = m[j];
	}
}

void bp_forceplate_frame_mean(const double *prev, const double *cur,
                              size_t r, double fm[6])
{
	double wsum = 0, h = (double)r / 2;
	long d;
	size_t j;
	for (j = 0; j < 6; j++)
		fm[j] = 0;
	/* sample d of frame k (d < 0: of frame k - 1) at d / r frames */
	for (d = -(long)(r / 2); (double)d <= h && d < (long)r; d++) {
		double w = fabs((double)d) < h ? 1 : 0.5;
		const double *s = d >= 0 ? cur + 6 * (size_t)d
		                  : prev ? prev + 6 * (size_t)(d + (long)r) : NULL;
		if (!s)
			continue;
		for (j = 0; j < 6; j++)
			fm[j] += w * s[j];
		wsum += w;
	}
	for (j = 0; j < 6; j++)
		fm[j] /= wsum;
}

/* v in the platform's axes to the file's axes. */
static void to_lab(const struct bp_forceplate *p, const double v[3],
                   double out[3])
{
	size_t j;
	for (j = 0; j < 3; j++)
		out[j] = p->axis[0][j] * v[0] + p->axis[1][j] * v[1] +
		         p->axis[2][j] * v[2];
}

void bp_forceplate_reaction(const struct bp_forceplate *p,
                            const double fm[6], double fz_min,
                            double force[3], double cop[3],
                            double moment[3])
{
	const double *f = fm, *m = fm + 3;
	double pc[3], t[3];
	size_t j;
	to_lab(p, f, force);
	for (j = 0; j < 3; j++)
		if (!isfinite(force[j]))
			force[j] = NAN;
	if (!(fabs(f[2]) >= fz_min) || f[2] == 0 || !isfinite(m[0]) ||
	    !isfinite(m[1]) || !isfinite(m[2])) {
		cop[0] = cop[1] = cop[2] = NAN;
		moment[0] = moment[1] = moment[2] = NAN;
		return;
	}
	bp_vec_set(pc, -m[1] / f[2], m[0] / f[2], 0);
	bp_vec_set(t, 0, 0, m[2] + f[0] * pc[1] - f[1] * pc[0]);
	to_lab(p, pc, cop);
	bp_vec_add(cop, cop, p->centre);
	to_lab(p, t, moment);
	for (j = 0; j < 3; j++) {
		if (!isfinite(cop[j]))
			cop[j] = NAN;
		if (!isfinite(moment[j]))
			moment[j] = NAN;
	}
}
