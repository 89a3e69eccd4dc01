/*
 * jointfit.c - functional joint centres and axes from marker clusters,
 * carried into any frame (jointfit.h).
 *
 * The numerical methods are functional.h's; what is done here is the
 * bookkeeping that turns marker trajectories into the two segments'
 * poses, the estimates into the segments' technical frames, and a refusal
 * into a sentence that says what the trial lacked.
 */
#include "bonepose/error.h"
#include "bonepose/geom.h"
#include "bonepose/functional.h"
#include "jointfit.h"
#include "pose.h"
#include "bonepose/strv.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define DEG (180.0 / 3.14159265358979323846)

static const char *const method_names[] = {"sphere", "score", "sara"};

#define NMETHODS (sizeof method_names / sizeof *method_names)

const char *bp_jfit_method_name(enum bp_jfit_method m)
{
	return bp_name_at(method_names, NMETHODS, (long)m);
}

int bp_jfit_method_parse(enum bp_jfit_method *m, const char *s)
{
	long i = bp_name_index(method_names, NMETHODS, s);
	if (i < 0)
		return BP_EINVAL;
	*m = (enum bp_jfit_method)i;
	return BP_OK;
}

/* ---- clusters -------------------------------------------------------- */

static int point_finite(const double *p)
{
	return isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]);
}

static int pose_finite(const struct bp_pose *P)
{
	int i;
	for (i = 0; i < 9; i++)
		if (!isfinite(P->R[i]))
			return 0;
	return bp_vec_isfinite(P->o);
}

int bp_jfit_cluster_init(struct bp_jfit_cluster *c, const double *x,
                         size_t nframes, size_t m, const char *name,
                         struct bp_error *err)
{
	struct bp_pose P;
	size_t k, p;
	c->m = m;
	c->ref = NULL;
	c->ref_frame = 0;
	if (!name)
		name = "cluster";
	if (m < 3 || nframes == 0)
		return bp_error_set(err, BP_EINVAL, "the %s cluster: %s", name,
		                    m < 3 ? "at least 3 markers are needed"
		                          : "no frames");
	for (k = 0; k < nframes; k++) {
		for (p = 0; p < m; p++)
			if (!point_finite(x + 3 * (k * m + p)))
				break;
		if (p == m)
			break;
	}
	if (k == nframes)
		return bp_error_set(err, BP_EDEGEN, "the %s cluster (%zu markers) "
		                    "is never complete in the trial: no frame to "
		                    "take its reference configuration from", name,
		                    m);
	if (bp_pose_svd(&P, x + 3 * k * m, x + 3 * k * m, NULL, m, NULL) !=
	    BP_OK)
		return bp_error_set(err, BP_EDEGEN, "the %s cluster's markers are "
		                    "collinear or coincide (frame %zu): they "
		                    "define no frame", name, k);
	c->ref = malloc(3 * m * sizeof *c->ref);
	if (!c->ref)
		return bp_error_set(err, BP_ENOMEM, "out of memory");
	memcpy(c->ref, x + 3 * k * m, 3 * m * sizeof *c->ref);
	c->ref_frame = k;
	return BP_OK;
}

void bp_jfit_cluster_free(struct bp_jfit_cluster *c)
{
	free(c->ref);
	c->ref = NULL;
}

int bp_jfit_cluster_pose(struct bp_pose *P, const struct bp_jfit_cluster *c,
                         const double *y)
{
	if (!c->ref) {
		bp_pose_set_nan(P);
		return BP_EDEGEN;
	}
	return bp_pose_svd(P, c->ref, y, NULL, c->m, NULL) == BP_OK ? BP_OK
	                                                          : BP_EDEGEN;
}

int bp_jfit_local_mean(double local[3], const struct bp_jfit_cluster *c,
                       const double *x, const double *p, size_t nframes,
                       size_t *used)
{
	double s[3] = {0, 0, 0};
	size_t k, n = 0;
	bp_vec_set(local, NAN, NAN, NAN);
	for (k = 0; k < nframes; k++) {
		struct bp_pose P;
		double q[3];
		if (!point_finite(p + 3 * k) ||
		    bp_jfit_cluster_pose(&P, c, x + 3 * k * c->m) != BP_OK)
			continue;
		bp_pose_apply_inv(q, &P, p + 3 * k);
		bp_vec_add(s, s, q);
		n++;
	}
	if (used)
		*used = n;
	if (n == 0)
		return BP_EDEGEN;
	bp_vec_scale(local, s, 1.0 / (double)n);
	return BP_OK;
}

/* ---- the fit --------------------------------------------------------- */

void bp_jfit_opts_default(struct bp_jfit_opts *o)
{
	bp_functional_opts_default(&o->f);
	o->ref_point = NULL;
	o->name1 = "segment 1";
	o->name2 = "segment 2";
}

static void fit_nan(struct bp_jfit *f)
{
	double *v[] = {f->centre1, f->centre2, f->axis1, f->axis2,
	               f->lat1,    f->med1,    f->lat2,  f->med2};
	size_t i;
	for (i = 0; i < sizeof v / sizeof v[0]; i++)
		bp_vec_set(v[i], NAN, NAN, NAN);
	f->rms = f->axis_rms = NAN;
}

/* The words for a refused fit, from what was measured. */
static int refusal(struct bp_jfit *f, const struct bp_jfit_opts *o, int st,
                   struct bp_error *err)
{
	const double *r = f->rom.range;
	int centre = f->method != BP_JFIT_SARA;
	fit_nan(f);
	if (st == BP_ENOMEM)
		return bp_error_set(err, st, "out of memory");
	if (st == BP_ENOCONV)
		return bp_error_set(err, st, "the sphere fit's bias compensation "
		                    "did not converge in %d iterations",
		                    o->f.maxiter);
	if (f->nused == 0)
		return bp_error_set(err, BP_EDEGEN, "no frame of the trial has "
		                    "both the %s and the %s posed (3 of their "
		                    "markers seen, not collinear)", o->name1,
		                    o->name2);
	if (st == BP_EDEGEN && centre && !(r[1] >= o->f.min_rom))
		return bp_error_set(err, st, "the %s turns relative to the %s by "
		                    "%.1f deg about its second axis of motion "
		                    "(%.1f, %.1f and %.1f deg about the three, %zu "
		                    "frames): a centre needs at least %.1f deg "
		                    "about two axes", o->name2, o->name1,
		                    r[1] * DEG, r[0] * DEG, r[1] * DEG, r[2] * DEG,
		                    f->nused, o->f.min_rom * DEG);
	if (st == BP_EDEGEN && !centre && !(r[0] >= o->f.min_rom))
		return bp_error_set(err, st, "the %s turns relative to the %s by "
		                    "%.1f deg about its main axis of motion (%zu "
		                    "frames): an axis needs at least %.1f deg",
		                    o->name2, o->name1, r[0] * DEG, f->nused,
		                    o->f.min_rom * DEG);
	if (st == BP_EDEGEN && !centre && !(f->ratio <= o->f.max_ratio))
		return bp_error_set(err, st, "the %s does not turn about one axis "
		                    "relative to the %s (%.1f, %.1f and %.1f deg "
		                    "about its three axes of motion; singular value "
		                    "ratio %.2f, at most %.2f for a hinge)",
		                    o->name2, o->name1, r[0] * DEG, r[1] * DEG,
		                    r[2] * DEG, f->ratio, o->f.max_ratio);
	if (st == BP_EDEGEN && !centre && o->f.side != 0 &&
	    !(fabs(f->lateral_cos) >= BP_SARA_MIN_LATERAL_COS))
		return bp_error_set(err, st, "the axis found makes %.0f deg with "
		                    "the subject's medio-lateral direction (at "
		                    "most %.0f accepted): is the subject's right "
		                    "direction right?",
		                    acos(fmin(fabs(f->lateral_cos), 1)) * DEG,
		                    acos(BP_SARA_MIN_LATERAL_COS) * DEG);
	if (st == BP_EDEGEN)
		return bp_error_set(err, st, "the motion of the %s relative to the "
		                    "%s defines no %s (a singular fit: %.1f, %.1f "
		                    "and %.1f deg of motion about its three axes)",
		                    o->name2, o->name1, centre ? "centre" : "axis",
		                    r[0] * DEG, r[1] * DEG, r[2] * DEG);
	return bp_error_set(err, st, "invalid options of the %s fit",
	                    bp_jfit_method_name(f->method));
}

/* Segment 2's markers in segment 1's technical frame (the sphere fit's
 * input): NaN where a marker or segment 1's pose is missing. */
static void markers_in(double *v, const struct bp_pose *P1, const double *x2,
                       size_t nframes, size_t m2)
{
	size_t k, p;
	for (k = 0; k < nframes; k++)
		for (p = 0; p < m2; p++) {
			const double *y = x2 + 3 * (k * m2 + p);
			double *q = v + 3 * (k * m2 + p);
			if (pose_finite(P1 + k) && point_finite(y))
				bp_pose_apply_inv(q, P1 + k, y);
			else
				bp_vec_set(q, NAN, NAN, NAN);
		}
}

static int fit_sphere(struct bp_jfit *f, const struct bp_pose *P1,
                      const struct bp_pose *P2, const double *x2,
                      const struct bp_jfit_opts *o)
{
	struct bp_sphere_info info;
	double *v, s[3] = {0, 0, 0};
	size_t k, n = 0, m2 = f->c2.m;
	int st;
	v = malloc(3 * f->nframes * m2 * sizeof *v + 1);
	if (!v)
		return BP_ENOMEM;
	markers_in(v, P1, x2, f->nframes, m2);
	st = bp_functional_sphere(f->centre1, NULL, v, f->nframes, m2, &o->f,
	                          &info);
	free(v);
	f->rom = info.rom;
	if (st != BP_OK)
		return st;
	f->rms = info.rms;
	/* The centre in segment 2: its mean over the frames. */
	for (k = 0; k < f->nframes; k++) {
		double a[3], b[3];
		if (!pose_finite(P1 + k) || !pose_finite(P2 + k))
			continue;
		bp_pose_apply(a, P1 + k, f->centre1);
		bp_pose_apply_inv(b, P2 + k, a);
		bp_vec_add(s, s, b);
		n++;
	}
	if (n == 0)
		return BP_EDEGEN;
	bp_vec_scale(f->centre2, s, 1.0 / (double)n);
	return BP_OK;
}

static int fit_score(struct bp_jfit *f, const struct bp_pose *P1,
                     const struct bp_pose *P2, const struct bp_jfit_opts *o)
{
	struct bp_score s;
	int st = bp_functional_score(&s, P1, P2, f->nframes, &o->f);
	f->rom = s.rom;
	if (st != BP_OK)
		return st;
	bp_vec_copy(f->centre1, s.c1);
	bp_vec_copy(f->centre2, s.c2);
	f->rms = s.rms;
	return BP_OK;
}

static int fit_sara(struct bp_jfit *f, const struct bp_pose *P1,
                    const struct bp_pose *P2, const double *x1,
                    const struct bp_jfit_opts *o, struct bp_error *err)
{
	struct bp_functional_opts fo = o->f;
	struct bp_sara s;
	int st;
	if (!o->ref_point)
		return bp_error_set(err, BP_EINVAL, "the axis fit needs a "
		                    "reference point (where the centre lies along "
		                    "the axis)");
	if (bp_jfit_local_mean(fo.ref, &f->c1, x1, o->ref_point, f->nframes,
	                       NULL) != BP_OK)
		return bp_error_set(err, BP_EINVAL, "the reference point of the "
		                    "axis is never seen with the %s posed",
		                    o->name1);
	st = bp_functional_sara(&s, P1, P2, f->nframes, &fo);
	f->rom = s.rom;
	f->ratio = s.ratio;
	f->lateral_cos = s.lateral_cos;
	if (st != BP_OK)
		return refusal(f, o, st, err);
	bp_vec_copy(f->centre1, s.c1);
	bp_vec_copy(f->centre2, s.c2);
	bp_vec_copy(f->axis1, s.axis1);
	bp_vec_copy(f->axis2, s.axis2);
	bp_vec_copy(f->lat1, s.lat1);
	bp_vec_copy(f->med1, s.med1);
	bp_vec_copy(f->lat2, s.lat2);
	bp_vec_copy(f->med2, s.med2);
	f->rms = s.rms;
	f->axis_rms = s.axis_rms;
	return BP_OK;
}

int bp_jfit_run(struct bp_jfit *f, enum bp_jfit_method method,
                const double *x1, size_t m1, const double *x2, size_t m2,
                size_t nframes, const struct bp_jfit_opts *opts,
                struct bp_error *err)
{
	struct bp_jfit_opts def;
	struct bp_pose *P1 = NULL, *P2 = NULL;
	size_t k;
	int st, i;
	memset(f, 0, sizeof *f);
	f->method = method;
	f->nframes = nframes;
	fit_nan(f);
	f->ratio = f->lateral_cos = NAN;
	for (i = 0; i < 3; i++)
		f->rom.range[i] = NAN;
	for (i = 0; i < 9; i++)
		f->rom.axis[i] = NAN;
	if (!opts) {
		bp_jfit_opts_default(&def);
		opts = &def;
	}
	if (!bp_jfit_method_name(method))
		return bp_error_set(err, BP_EINVAL, "unknown joint fit method");
	st = bp_jfit_cluster_init(&f->c1, x1, nframes, m1, opts->name1, err);
	if (st == BP_OK)
		st = bp_jfit_cluster_init(&f->c2, x2, nframes, m2, opts->name2,
		                          err);
	if (st != BP_OK)
		return st;
	P1 = malloc(nframes * sizeof *P1);
	P2 = malloc(nframes * sizeof *P2);
	if (!P1 || !P2) {
		free(P1);
		free(P2);
		return bp_error_set(err, BP_ENOMEM, "out of memory");
	}
	for (k = 0; k < nframes; k++) {
		int a = bp_jfit_cluster_pose(P1 + k, &f->c1, x1 + 3 * k * m1);
		int b = bp_jfit_cluster_pose(P2 + k, &f->c2, x2 + 3 * k * m2);
		f->nused += a == BP_OK && b == BP_OK;
	}
	if (method == BP_JFIT_SARA) {
		st = fit_sara(f, P1, P2, x1, opts, err);
	} else {
		st = method == BP_JFIT_SCORE ? fit_score(f, P1, P2, opts)
		                             : fit_sphere(f, P1, P2, x2, opts);
		if (st != BP_OK)
			st = refusal(f, opts, st, err);
	}
	free(P1);
	free(P2);
	return st;
}

void bp_jfit_free(struct bp_jfit *f)
{
	bp_jfit_cluster_free(&f->c1);
	bp_jfit_cluster_free(&f->c2);
}

int bp_jfit_frame(struct bp_jfit_frame *out, const struct bp_jfit *f,
                  const double *y1, const double *y2)
{
	struct bp_pose P1, P2;
	double a[3], b[3];
	int ok1 = bp_jfit_cluster_pose(&P1, &f->c1, y1) == BP_OK;
	int ok2 = bp_jfit_cluster_pose(&P2, &f->c2, y2) == BP_OK;
	/* A NaN pose carries NaN: no test needed for the points below. */
	bp_pose_apply(a, &P1, f->centre1);
	bp_pose_apply(b, &P2, f->centre2);
	if (ok1 && ok2 && point_finite(a) && point_finite(b)) {
		bp_vec_add(out->centre, a, b);
		bp_vec_scale(out->centre, out->centre, 0.5);
	} else {
		bp_vec_copy(out->centre, ok1 && point_finite(a) ? a : b);
	}
	bp_pose_apply(out->lat1, &P1, f->lat1);
	bp_pose_apply(out->med1, &P1, f->med1);
	bp_pose_apply(out->lat2, &P2, f->lat2);
	bp_pose_apply(out->med2, &P2, f->med2);
	return ok1 + ok2;
}

/* ---- helpers --------------------------------------------------------- */

int bp_jfit_mean_distance(double *d, const double *a, const double *b,
                          size_t n, size_t *used)
{
	double s = 0;
	size_t k, u = 0;
	for (k = 0; k < n; k++)
		if (point_finite(a + 3 * k) && point_finite(b + 3 * k)) {
			s += bp_vec_dist(a + 3 * k, b + 3 * k);
			u++;
		}
	if (used)
		*used = u;
	*d = u ? s / (double)u : NAN;
	return u ? BP_OK : BP_EDEGEN;
}

int bp_jfit_mean_direction(double dir[3], const double *a, const double *b,
                           size_t n)
{
	double s[3] = {0, 0, 0};
	size_t k;
	for (k = 0; k < n; k++) {
		double u[3];
		if (!point_finite(a + 3 * k) || !point_finite(b + 3 * k))
			continue;
		bp_vec_sub(u, b + 3 * k, a + 3 * k);
		if (bp_vec_normalize(u) > 0)
			bp_vec_add(s, s, u);
	}
	if (!(bp_vec_normalize(s) > 1e-9)) {
		bp_vec_set(dir, NAN, NAN, NAN);
		return BP_EDEGEN;
	}
	bp_vec_copy(dir, s);
	return BP_OK;
}

void bp_jfit_point(double *p, const double *x, size_t m, size_t j, size_t n)
{
	size_t k;
	for (k = 0; k < n; k++)
		memcpy(p + 3 * k, x + 3 * (k * m + j), 3 * sizeof *p);
}

int bp_jfit_points_distance(double *d, const double *x, size_t m, size_t a,
                            size_t b, size_t n, size_t *used)
{
	double *pa = malloc(3 * (n + 1) * sizeof *pa);
	double *pb = malloc(3 * (n + 1) * sizeof *pb);
	int st = BP_ENOMEM;
	*d = NAN;
	if (pa && pb) {
		bp_jfit_point(pa, x, m, a, n);
		bp_jfit_point(pb, x, m, b, n);
		st = bp_jfit_mean_distance(d, pa, pb, n, used);
	}
	free(pa);
	free(pb);
	return st;
}

void bp_jfit_centres(double *c, const struct bp_jfit *f, const double *x1,
                     const double *x2, size_t n)
{
	size_t k;
	for (k = 0; k < n; k++) {
		struct bp_jfit_frame fr;
		bp_jfit_frame(&fr, f, x1 + 3 * k * f->c1.m, x2 + 3 * k * f->c2.m);
		bp_vec_copy(c + 3 * k, fr.centre);
	}
}

int bp_jfit_subject_right(double right[3], const double *pel, size_t m,
                          size_t n)
{
	double *a, *b;
	bp_vec_set(right, 0, 0, 1);
	if (m == 0)
		return BP_OK;
	a = malloc(3 * (n + 1) * sizeof *a);
	b = malloc(3 * (n + 1) * sizeof *b);
	if (!a || !b) {
		free(a);
		free(b);
		return BP_ENOMEM;
	}
	bp_jfit_point(a, pel, m, 0, n);
	bp_jfit_point(b, pel, m, 1, n);
	if (bp_jfit_mean_direction(right, a, b, n) != BP_OK)
		bp_vec_set(right, 0, 0, 1);
	free(a);
	free(b);
	return BP_OK;
}

int bp_jfit_medial_point(double local[3], const struct bp_jfit *f,
                         const double *x2, const double *p, size_t n,
                         double medial)
{
	if (bp_jfit_local_mean(local, &f->c2, x2, p, n, NULL) != BP_OK)
		return BP_EDEGEN;
	bp_vec_axpy(local, local, -medial, f->axis2);
	return BP_OK;
}
