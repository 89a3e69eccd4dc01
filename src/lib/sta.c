/*
 * sta.c - the soft tissue artifact model of stagen(1) (sta.h): artifact
 * tables, driver statistics, unit-SD waveforms, and landmark mislocation.
 */
#include "bonepose/anat.h"
#include "bonepose/error.h"
#include "bonepose/geom.h"
#include "bonepose/stream.h"
#include "bonepose/sta.h"
#include "bonepose/datafile.h"
#include "bonepose/meta.h"
#include "bonepose/rng.h"
#include "bonepose/strv.h"
#include "bonepose/table.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define RAD (PI / 180.0)

/* ---- tables ---------------------------------------------------------- */

void bp_sta_table_free(struct bp_sta_table *t)
{
	size_t i;
	if (!t)
		return;
	for (i = 0; i < t->n; i++)
		free(t->m[i].name);
	free(t->m);
	t->m = NULL;
	t->n = 0;
}

long bp_sta_table_find(const struct bp_sta_table *t, const char *name)
{
	size_t i;
	for (i = 0; i < t->n; i++)
		if (strcmp(t->m[i].name, name) == 0)
			return (long)i;
	return -1;
}

void bp_sta_variances(const struct bp_sta_table *t, const char *const *names,
                      size_t n, double noise_sd, int mean_square,
                      int absent_noise, double *var)
{
	size_t i;
	int j;
	for (i = 0; i < n; i++) {
		long m = bp_sta_table_find(t, names[i]);
		const struct bp_sta_marker *a = m >= 0 ? &t->m[m] : NULL;
		for (j = 0; j < 3; j++) {
			double v = noise_sd * noise_sd;
			if (a)
				v += a->sd[j] * a->sd[j] +
				     (mean_square ? a->mean[j] * a->mean[j] : 0);
			else if (!absent_noise)
				v = NAN;
			var[3 * i + j] = v;
		}
	}
}

int bp_sta_marker_weights(const struct bp_sta_table *t,
                          const char *const *names, size_t n,
                          double noise_sd, int mean_square, int per_axis,
                          double *w, double *wc)
{
	double *var = malloc((3 * n + 1) * sizeof *var);
	size_t i;
	int j;
	if (!var)
		return BP_ENOMEM;
	bp_sta_variances(t, names, n, noise_sd, mean_square, 1, var);
	for (i = 0; i < n; i++) {
		const double *v = var + 3 * i;
		double va = 0;
		for (j = 0; j < 3; j++)
			va += v[j] / 3;
		if (per_axis) {
			w[i] = 1;
			for (j = 0; j < 3; j++)
				wc[3 * i + j] = 1 / v[j];
		} else {
			w[i] = 1 / va;
		}
	}
	free(var);
	return BP_OK;
}

/* A row of an artifact table (the marker's name, then the six columns
 * cols[] in v) of file at line as t's next marker. */
static int take_marker(struct bp_sta_table *t, const char *name,
                       const double *v, const char *const *cols,
                       const char *file, long line, struct bp_error *err)
{
	struct bp_sta_marker *m = &t->m[t->n];
	size_t k;
	if (!name[0])
		return bp_error_at(err, BP_EPARSE, file, line,
		                   "empty marker name");
	m->name = strdup(name);
	if (!m->name)
		return bp_error_at(err, BP_ENOMEM, file, 0, "out of memory");
	t->n++;
	if (bp_sta_table_find(t, m->name) != (long)t->n - 1)
		return bp_error_at(err, BP_EPARSE, file, line,
		                   "marker '%s' listed twice", m->name);
	for (k = 0; k < 3; k++) {
		m->mean[k] = v[2 * k];
		m->sd[k] = v[2 * k + 1];
		if (!isfinite(m->mean[k]) || !isfinite(m->sd[k]) ||
		    m->sd[k] < 0)
			return bp_error_at(err, BP_EPARSE, file, line,
			                   "marker '%s': %s and %s must be finite "
			                   "numbers and the SD >= 0", m->name,
			                   cols[2 * k], cols[2 * k + 1]);
	}
	return BP_OK;
}

int bp_sta_table_load(struct bp_sta_table *t, const char *path,
                      struct bp_error *err)
{
	static const char *const cols[7] = {"marker", "x.mean", "x.sd",
	                                    "y.mean", "y.sd",   "z.mean",
	                                    "z.sd"};
	struct bp_reader *r;
	struct bp_table tab;
	struct bp_strv names = BP_STRV_INIT;
	size_t ci[7], i;
	long hl;
	int st;

	t->n = 0;
	t->m = NULL;
	t->side = BP_RIGHT;
	bp_table_init(&tab);
	st = bp_reader_open(&r, path, 0, err);
	if (st != BP_OK)
		return st;
	st = bp_reader_next_table(r);
	if (st != BP_OK) {
		if (st == BP_EOF)
			bp_error_at(err, BP_EPARSE, path, bp_reader_line(r),
			            "empty artifact table");
		else
			bp_error_set(err, st, "%s", bp_reader_error(r));
		bp_reader_close(r);
		return st == BP_EOF ? BP_EPARSE : st;
	}
	if (strcmp(bp_reader_kind(r), BP_STA_TABLE_KIND) != 0) {
		st = bp_error_at(err, BP_EPARSE, path, 1, "expected a '%s' "
		                 "file, got a '%s' stream", BP_STA_TABLE_KIND,
		                 bp_reader_kind(r));
		goto out;
	}
	st = bp_table_side(r, BP_RIGHT, &t->side, err);
	if (st == BP_OK)
		st = bp_reader_require(r, cols, 7, ci, err);
	if (st != BP_OK)
		goto out;
	hl = bp_reader_header_line(r);
	st = bp_table_read_text(&tab, r, ci + 1, 6, ci, 1, &names);
	if (st != BP_OK) {
		if (st == BP_ENOMEM)
			bp_error_at(err, st, path, 0, "out of memory");
		else
			bp_error_set(err, st, "%s", bp_reader_error(r));
		goto out;
	}
	t->m = calloc(tab.nrows ? tab.nrows : 1, sizeof *t->m);
	if (!t->m) {
		st = bp_error_at(err, BP_ENOMEM, path, 0, "out of memory");
		goto out;
	}
	for (i = 0; i < tab.nrows; i++) {
		st = take_marker(t, names.v[i], tab.v + 6 * i, cols + 1, path,
		                 hl + 1 + (long)i, err);
		if (st != BP_OK)
			goto out;
	}
	if (t->n == 0) {
		st = bp_error_at(err, BP_EPARSE, path, bp_reader_line(r),
		                 "no marker in the artifact table");
		goto out;
	}
	st = bp_reader_next_table(r);
	if (st != BP_EOF) {
		st = bp_error_at(err, BP_EPARSE, path, bp_reader_line(r),
		                 "an artifact table file holds one table");
		goto out;
	}
	st = BP_OK;
out:
	bp_reader_close(r);
	bp_table_free(&tab);
	bp_strv_free(&names);
	if (st != BP_OK)
		bp_sta_table_free(t);
	return st;
}

int bp_sta_default_table_path(char **path, struct bp_error *err)
{
	return bp_datafile_find(BP_STA_DEFAULT_TABLE, path, err);
}

/* ---- drivers and waveforms --------------------------------------------- */

void bp_sta_stats_init(struct bp_sta_stats *s)
{
	size_t i;
	s->n = 0;
	s->mk = s->mh = s->m2k = s->m2h = s->ckh = 0;
	for (i = 0; i < 5; i++)
		s->qm[i] = 0;
	for (i = 0; i < 15; i++)
		s->qc[i] = 0;
}

/* The index of the co-moment (i, j), i <= j, in qc. */
static size_t qidx(size_t i, size_t j)
{
	return i * 5 - i * (i - 1) / 2 + (j - i);
}

void bp_sta_stats_add(struct bp_sta_stats *s, double knee, double hip)
{
	/* Welford's update, with the co-moment of the two drivers. */
	double dk = knee - s->mk, dh = hip - s->mh;
	double b[5] = {knee, hip, knee * knee, knee * hip, hip * hip}, d[5];
	size_t i, j;
	s->n++;
	s->mk += dk / (double)s->n;
	s->mh += dh / (double)s->n;
	s->m2k += dk * (knee - s->mk);
	s->m2h += dh * (hip - s->mh);
	s->ckh += dk * (hip - s->mh);
	/* The same, multivariate, for the quadratic basis. */
	for (i = 0; i < 5; i++) {
		d[i] = b[i] - s->qm[i];
		s->qm[i] += d[i] / (double)s->n;
	}
	for (i = 0; i < 5; i++)
		for (j = i; j < 5; j++)
			s->qc[qidx(i, j)] += d[i] * (b[j] - s->qm[j]);
}

int bp_sta_wave_make(struct bp_sta_wave *w, const struct bp_sta_stats *s,
                     double wk, double wh)
{
	double sk, sh, rho = 0, var, norm;
	w->ck = w->ch = 0;
	w->mk = s->mk;
	w->mh = s->mh;
	w->cq[0] = w->cq[1] = w->cq[2] = w->q0 = 0;
	if (s->n < 2)
		return BP_EDEGEN;
	sk = sqrt(s->m2k / (double)(s->n - 1));
	sh = sqrt(s->m2h / (double)(s->n - 1));
	/* A driver's variation below 1e-9 deg is taken as none. */
	if ((wk != 0 && !(sk > 1e-9)) || (wh != 0 && !(sh > 1e-9)))
		return BP_EDEGEN;
	if (wk != 0 && wh != 0)
		rho = s->ckh / sqrt(s->m2k * s->m2h);
	var = wk * wk + wh * wh + 2 * wk * wh * rho;
	if (!(var > 1e-12 * (wk * wk + wh * wh)))
		return BP_EDEGEN;
	norm = sqrt(var);
	if (wk != 0)
		w->ck = wk / (sk * norm);
	if (wh != 0)
		w->ch = wh / (sh * norm);
	return BP_OK;
}

int bp_sta_wave_shaped(struct bp_sta_wave *w, const struct bp_sta_stats *s,
                       double wk, double wh, double beta)
{
	double a, h, c[5], var = 0, scale = 0, sd;
	size_t i, j;
	int st = bp_sta_wave_make(w, s, wk, wh);
	if (st != BP_OK || beta == 0)
		return st;
	/* u = a (k - mk) + h (h - mh); u + beta u^2 in the basis (k, h,
	 * k^2, k h, h^2), up to a constant. */
	a = w->ck;
	h = w->ch;
	c[0] = a - beta * (2 * a * a * s->mk + 2 * a * h * s->mh);
	c[1] = h - beta * (2 * h * h * s->mh + 2 * a * h * s->mk);
	c[2] = beta * a * a;
	c[3] = 2 * beta * a * h;
	c[4] = beta * h * h;
	for (i = 0; i < 5; i++)
		for (j = 0; j < 5; j++) {
			double q = s->qc[i <= j ? qidx(i, j) : qidx(j, i)];
			var += c[i] * c[j] * q;
			if (i == j)
				scale += c[i] * c[i] * q;
		}
	var /= (double)(s->n - 1);
	scale /= (double)(s->n - 1);
	if (!(var > 1e-12 * scale) || !(var > 0))
		return BP_EDEGEN;
	sd = sqrt(var);
	w->mk = s->qm[0];
	w->mh = s->qm[1];
	w->ck = c[0] / sd;
	w->ch = c[1] / sd;
	w->cq[0] = c[2] / sd;
	w->cq[1] = c[3] / sd;
	w->cq[2] = c[4] / sd;
	w->q0 = w->cq[0] * s->qm[2] + w->cq[1] * s->qm[3] + w->cq[2] * s->qm[4];
	return BP_OK;
}

double bp_sta_wave_eval(const struct bp_sta_wave *w, double knee, double hip)
{
	double z = 0;
	if (w->ck != 0)
		z += w->ck * (knee - w->mk);
	if (w->ch != 0)
		z += w->ch * (hip - w->mh);
	/* (a term of zero weight is left out: its driver may be NaN) */
	if (w->cq[0] != 0)
		z += w->cq[0] * knee * knee;
	if (w->cq[1] != 0)
		z += w->cq[1] * knee * hip;
	if (w->cq[2] != 0)
		z += w->cq[2] * hip * hip;
	return z - w->q0;
}

void bp_sta_weights(double *wk, double *wh, enum bp_sta_model model,
                    enum bp_sta_share share, double mixw, struct bp_rng *rng)
{
	double u = bp_rng_uniform(rng);
	if (share == BP_STA_SHARED) {
		*wk = model == BP_STA_HIP ? 0 : model == BP_STA_KNEE ? 1 : mixw;
		*wh = model == BP_STA_KNEE ? 0 : model == BP_STA_HIP ? 1
		                                                    : 1 - mixw;
		return;
	}
	switch (model) {
	case BP_STA_KNEE:
		*wk = u < 0.5 ? -1 : 1;
		*wh = 0;
		break;
	case BP_STA_HIP:
		*wk = 0;
		*wh = u < 0.5 ? -1 : 1;
		break;
	default:
		*wk = cos(2 * PI * u);
		*wh = sin(2 * PI * u);
		break;
	}
}

/* A log-normal factor of mean 1 and log-SD sd from the normal deviate z. */
static double unit_lognormal(double sd, double z)
{
	return exp(sd * z - sd * sd / 2);
}

void bp_sta_realise(struct bp_sta_coord *c, const struct bp_sta_table *t,
                    enum bp_sta_model model, enum bp_sta_share share,
                    const struct bp_sta_spread *sp, struct bp_rng *rng)
{
	double g = unit_lognormal(sp->subject, bp_rng_gauss(rng, 1));
	double swk = 0, swh = 0, sbeta = 0;
	size_t i, j;
	if (share == BP_STA_SHARED) {
		bp_sta_weights(&swk, &swh, model, BP_STA_MARKER, 0.5, rng);
		sbeta = sp->shape * bp_rng_gauss(rng, 1);
	}
	for (i = 0; i < t->n; i++)
		for (j = 0; j < 3; j++) {
			struct bp_sta_coord *x = &c[3 * i + j];
			double a, e;
			if (share == BP_STA_MARKER) {
				bp_sta_weights(&x->wk, &x->wh, model, BP_STA_MARKER,
				               0.5, rng);
				x->beta = sp->shape * bp_rng_gauss(rng, 1);
			} else {
				x->wk = swk;
				x->wh = swh;
				x->beta = sbeta;
			}
			a = g * unit_lognormal(sp->coord, bp_rng_gauss(rng, 1));
			e = bp_rng_gauss(rng, 1);
			x->mean = a * (t->m[i].mean[j] + sp->offset * t->m[i].sd[j] * e);
			x->sd = a * t->m[i].sd[j];
		}
}

double bp_sta_hip_flexion(const struct bp_pose *f)
{
	/* Column 1 of the row-major R is Y_f: R[1], R[4], R[7]. */
	return atan2(-f->R[1], f->R[4]) / RAD;
}

int bp_sta_mislocate(double LE[3], double ME[3], const double FH[3],
                     double deg, int side)
{
	double o[3], y[3], R[9], d[3], e[3];
	if (!bp_vec_isfinite(LE) || !bp_vec_isfinite(ME) || !bp_vec_isfinite(FH) ||
	    !isfinite(deg))
		return BP_EINVAL;
	bp_vec_add(o, LE, ME);
	bp_vec_scale(o, o, 0.5);
	bp_vec_sub(y, FH, o);
	if (!(bp_vec_normalize(y) > 0))
		return BP_EDEGEN;
	bp_mat_rot_axis(R, y, (side == BP_LEFT ? -deg : deg) * RAD);
	bp_vec_sub(d, LE, o);
	bp_mat_vec(e, R, d);
	bp_vec_add(LE, o, e);
	bp_vec_sub(d, ME, o);
	bp_mat_vec(e, R, d);
	bp_vec_add(ME, o, e);
	return BP_OK;
}
