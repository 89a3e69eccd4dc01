/*
 * estimate.c - bone pose estimators as library objects (see estimate.h):
 * the calibration on the static cluster, one call per frame, and the state
 * that carries from frame to frame (PCT's axes, PCTa's masses).
 */
#include "bonepose/error.h"
#include "bonepose/geom.h"
#include "bonepose/estimate.h"
#include "pose.h"
#include "bonepose/strv.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct bp_est {
	struct bp_est_opts o;  /* the options (o.weights points to w) */
	size_t n;              /* cluster markers */
	double *x;             /* their static positions, n x 3 (laboratory) */
	double *loc;           /* the same in the static technical frame */
	double *w;             /* SVD weights, n (all 1 for other methods) */
	double *m;             /* PCTa: the masses of the last frame solved,
	                          m[0] NaN when the next starts from unit */
	struct bp_pose T0;     /* the static technical frame */
	int side;              /* geometric: the sign of Z fixed on the static */
	double lambda0;        /* PCTa: sum of squared static moments */
	struct bp_pose prev;   /* PCT: the last frame solved, or NaN */
};

/* One row per method: what a program needs to know of it, what its
 * calibration failure adds to the message, and its calibration and fit. */
struct method {
	struct bp_est_method_info info;
	const char *nocal;   /* why the static can define no frame, besides
	                        "coincident, collinear or too few markers" */
	int (*calibrate)(struct bp_est *e);
	enum bp_est_status (*fit)(struct bp_est *e, const double *y,
	                          struct bp_pose *P, struct bp_est_diag *d,
	                          long miss);
};

static int cal_geometric(struct bp_est *e);
static int cal_svd(struct bp_est *e);
static int cal_pct(struct bp_est *e);
static enum bp_est_status fit_geometric(struct bp_est *e, const double *y,
                                        struct bp_pose *P,
                                        struct bp_est_diag *d, long miss);
static enum bp_est_status fit_svd(struct bp_est *e, const double *y,
                                  struct bp_pose *P, struct bp_est_diag *d,
                                  long miss);
static enum bp_est_status fit_pct(struct bp_est *e, const double *y,
                                  struct bp_pose *P, struct bp_est_diag *d,
                                  long miss);

#define PCT_DEGENERATE "the markers define no principal axes (coincident, " \
                       "collinear, or two equal principal moments)"
#define PCT_NOCAL ", or two equal principal moments"

/* In the order of enum bp_est_method. */
static const struct method methods[] = {
	{{"geometric", BP_EST_WHOLE, 4, "ATH1,ATH2,LTH3,PTH1",
	  "the four-marker geometric frame",
	  "the markers define no geometric frame (collinear)", NULL, NULL, 2},
	 ", or a sign rule that decides nothing", cal_geometric, fit_geometric},
	{{"svd", BP_EST_WEIGHTED | BP_EST_LINALG, 0, NULL,
	  "the static laboratory frame carried by the fit",
	  "the usable markers are (nearly) collinear", NULL, NULL, 2},
	 "", cal_svd, fit_svd},
	{{"pctu", BP_EST_LINALG | BP_EST_WHOLE, 0, NULL,
	  "principal axes of inertia", PCT_DEGENERATE,
	  "PCT needs the whole cluster", NULL, 6},
	 PCT_NOCAL, cal_pct, fit_pct},
	{{"pcta", BP_EST_LINALG | BP_EST_WHOLE | BP_EST_MASSES, 0, NULL,
	  "principal axes of inertia", PCT_DEGENERATE,
	  "PCT needs the whole cluster",
	  "the paper found the PCTa minimisation unsuccessful with four "
	  "(Cereatti et al. 2006); use pctu or svd", 8},
	 PCT_NOCAL, cal_pct, fit_pct},
};

#define NMETHODS (sizeof methods / sizeof *methods)

static const char *const method_names[NMETHODS + 1] = {"geometric", "svd",
                                                       "pctu", "pcta", NULL};

const char *const bp_est_diag_names[BP_EST_NDIAG] = {
	"rms", "nused", "eig1", "eig2", "eig3", "close", "pcta_resid",
	"pcta_evals"};

static const struct method *method_of(enum bp_est_method m)
{
	return (unsigned)m < NMETHODS ? &methods[m] : NULL;
}

const struct bp_est_method_info *bp_est_method_info(enum bp_est_method m)
{
	return method_of(m) ? &method_of(m)->info : NULL;
}

const char *bp_est_method_name(enum bp_est_method m)
{
	return bp_name_at(method_names, NMETHODS, (long)m);
}

const char *const *bp_est_method_names(void)
{
	return method_names;
}

int bp_est_method_parse(const char *name, enum bp_est_method *m)
{
	long i = bp_name_index(method_names, NMETHODS, name);
	if (i < 0)
		return BP_EINVAL;
	*m = (enum bp_est_method)i;
	return BP_OK;
}

size_t bp_est_min_markers(const struct bp_est_opts *o)
{
	const struct method *me = method_of(o->method);
	if (!me)
		return 3;
	if (me->info.nmarkers)
		return me->info.nmarkers;
	return me->info.flags & BP_EST_MASSES && o->pcta_min > 3 ? o->pcta_min : 3;
}

const char *bp_est_status_str(enum bp_est_status s)
{
	switch (s) {
	case BP_EST_OK: return "estimated";
	case BP_EST_MISSING: return "a marker is missing";
	case BP_EST_TOO_FEW: return "too few markers";
	case BP_EST_DEGENERATE: return "the markers define no frame";
	case BP_EST_NOCONV: return "did not converge";
	case BP_EST_RANGE: return "a coordinate out of range";
	case BP_EST_RESIDUAL: return "residual above the limit";
	}
	return "unknown status";
}

void bp_est_opts_default(struct bp_est_opts *o)
{
	memset(o, 0, sizeof *o);
	o->method = BP_EST_SVD;
	o->weights = NULL;
	o->pcta_min = BP_EST_PCTA_MIN;
	bp_pcta_opts_default(&o->pcta);
	o->max_rms = HUGE_VAL;
	o->diagnostics = 1;
	o->linalg = BP_LINALG_NATIVE;
}

void bp_est_free(struct bp_est *e)
{
	if (!e)
		return;
	free(e->x);
	free(e->loc);
	free(e->w);
	free(e->m);
	free(e);
}

/* The static technical frame of each method and what else it fixes. */
static int cal_geometric(struct bp_est *e)
{
	e->side = 0;
	return bp_pose_geometric(&e->T0, e->x, e->x + 3, e->x + 6, e->x + 9,
	                         &e->side);
}

static int cal_svd(struct bp_est *e)
{
	/* The reference is the technical frame: the laboratory's. */
	struct bp_pose P;
	bp_pose_identity(&e->T0);
	return bpi_pose_svd(&P, e->x, e->x, e->w, e->n, e->o.linalg, NULL);
}

static int cal_pct(struct bp_est *e)
{
	e->lambda0 = bp_pct_lambda(e->x, NULL, e->n);
	return bpi_pct_frame(&e->T0, e->x, NULL, e->n, NULL, e->o.linalg, NULL);
}

static int calibrate(struct bp_est *e, struct bp_error *err)
{
	const struct method *me = method_of(e->o.method);
	int st = me->calibrate(e);
	if (st != BP_OK)
		return bp_error_set(err, st == BP_EINVAL ? BP_EINVAL : BP_EDEGEN,
		                    "the static cluster defines no %s frame (%s: "
		                    "coincident, collinear or too few markers%s)",
		                    me->info.name, bp_strstatus(st), me->nocal);
	return BP_OK;
}

/* The marker count and the static positions the method can take. */
static int check_input(const struct bp_est_opts *o, const double *x,
                       size_t n, struct bp_error *err)
{
	const struct method *me = method_of(o->method);
	size_t i;
	if (!me)
		return bp_error_set(err, BP_EINVAL, "unknown estimation method");
	if (me->info.nmarkers && n != me->info.nmarkers)
		return bp_error_set(err, BP_EINVAL, "the %s method needs "
		                    "exactly %zu markers, got %zu", me->info.name,
		                    me->info.nmarkers, n);
	if (n < 3)
		return bp_error_set(err, BP_EINVAL, "the cluster has %zu markers: "
		                    "at least 3 are needed", n);
	if (n < bp_est_min_markers(o))
		return bp_error_set(err, BP_EINVAL, "%s needs at least %zu "
		                    "cluster markers, got %zu", me->info.name,
		                    bp_est_min_markers(o), n);
	for (i = 0; i < n; i++) {
		if (!bp_vec_isfinite(x + 3 * i))
			return bp_error_set(err, BP_EINVAL, "static marker %zu has "
			                    "no finite position", i + 1);
		if (o->weights && me->info.flags & BP_EST_WEIGHTED &&
		    !(o->weights[i] >= 0 && isfinite(o->weights[i])))
			return bp_error_set(err, BP_EINVAL, "weight %zu is not a "
			                    "finite number >= 0", i + 1);
	}
	return BP_OK;
}

int bp_est_create(struct bp_est **ep, const struct bp_est_opts *o,
                  const double *x, size_t n, struct bp_error *err)
{
	struct bp_est *e;
	size_t i;
	int st;
	*ep = NULL;
	if ((st = check_input(o, x, n, err)) != BP_OK)
		return st;
	e = calloc(1, sizeof *e);
	if (!e || !(e->x = malloc(3 * n * sizeof *e->x)) ||
	    !(e->loc = malloc(3 * n * sizeof *e->loc)) ||
	    !(e->w = malloc(n * sizeof *e->w)) ||
	    !(e->m = malloc(n * sizeof *e->m))) {
		bp_est_free(e);
		return bp_error_set(err, BP_ENOMEM, "out of memory");
	}
	e->o = *o;
	e->n = n;
	memcpy(e->x, x, 3 * n * sizeof *x);
	for (i = 0; i < n; i++)
		e->w[i] = o->weights && method_of(o->method)->info.flags &
		                                BP_EST_WEIGHTED
		                  ? o->weights[i]
		                  : 1.0;
	e->o.weights = e->w;
	if ((st = calibrate(e, err)) != BP_OK) {
		bp_est_free(e);
		return st;
	}
	for (i = 0; i < n; i++)
		bp_pose_apply_inv(e->loc + 3 * i, &e->T0, e->x + 3 * i);
	bp_est_reset(e);
	*ep = e;
	return BP_OK;
}

void bp_est_reset(struct bp_est *e)
{
	bp_pose_set_nan(&e->prev);
	e->m[0] = NAN;   /* no previous masses: the next frame starts unit */
}

enum bp_est_method bp_est_method(const struct bp_est *e)
{
	return e->o.method;
}
size_t bp_est_nmarkers(const struct bp_est *e) { return e->n; }
const struct bp_pose *bp_est_static_frame(const struct bp_est *e)
{
	return &e->T0;
}

void bp_est_local(const struct bp_est *e, const double p[3], double local[3])
{
	bp_pose_apply_inv(local, &e->T0, p);
}

void bp_est_motion(const struct bp_est *e, const struct bp_pose *P,
                   struct bp_pose *D)
{
	struct bp_pose inv;
	bp_pose_invert(&inv, &e->T0);
	bp_pose_compose(D, P, &inv);
}

/* Sum of squared distances of the static cluster carried by P from the
 * markers y, each weighted by w. */
static double carried_ssq(const struct bp_est *e, const struct bp_pose *P,
                          const double *y, double *sw)
{
	double ssq = 0;
	size_t i;
	*sw = 0;
	for (i = 0; i < e->n; i++) {
		double q[3];
		if (!bp_vec_isfinite(y + 3 * i) || e->w[i] == 0)
			continue;
		bp_pose_apply(q, P, e->loc + 3 * i);
		bp_vec_sub(q, q, y + 3 * i);
		ssq += e->w[i] * bp_vec_dot(q, q);
		*sw += e->w[i];
	}
	return ssq;
}

/*
 * PCT at a first frame (no previous frame to follow): eigenvalue order and
 * the third-moment sign rule are body-fixed only while the eigenvalues are
 * well apart.  Choose, among the 24 right-handed relabellings of the axes
 * (signed permutations of determinant +1), the one that carries the static
 * cluster closest to the current markers.
 */
static void pct_first_frame(const struct bp_est *e, struct bp_pose *P,
                            const double *y)
{
	static const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
	                                {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
	struct bp_pose best = *P, cand;
	double bestssq = HUGE_VAL, sw;
	int k, sg, j, r;
	for (k = 0; k < 6; k++)
		for (sg = 0; sg < 8; sg++) {
			double ssq;
			for (j = 0; j < 3; j++) {
				int col = perms[k][j];
				double sign = (sg >> j) & 1 ? -1.0 : 1.0;
				for (r = 0; r < 3; r++)
					cand.R[3 * r + j] = sign * P->R[3 * r + col];
			}
			if (bp_mat_det(cand.R) < 0)
				continue;
			bp_vec_copy(cand.o, P->o);
			ssq = carried_ssq(e, &cand, y, &sw);
			if (ssq < bestssq) {
				bestssq = ssq;
				best = cand;
			}
		}
	*P = best;
}

/* The first marker with a coordinate beyond BP_EST_COORD_MAX, or -1. */
static long out_of_range(const struct bp_est *e, const double *y,
                         double *coord)
{
	size_t i, k;
	for (i = 0; i < e->n; i++)
		for (k = 0; k < 3; k++)
			if (fabs(y[3 * i + k]) > BP_EST_COORD_MAX &&
			    isfinite(y[3 * i + k])) {
				*coord = fabs(y[3 * i + k]);
				return (long)i;
			}
	return -1;
}

static enum bp_est_status pct(struct bp_est *e, const double *y,
                              struct bp_pose *P, struct bp_est_diag *d)
{
	struct bp_pct_info pi;
	const double *mm = NULL;
	double I[9], c[3], IR[9], D[9];
	int k;
	if (method_of(e->o.method)->info.flags & BP_EST_MASSES) {
		struct bp_pcta_info ai;
		struct bp_pcta_opts po = e->o.pcta;
		if (!isfinite(e->m[0]))
			po.warm = 0;   /* no previous masses: unit */
		if (bp_pcta_masses(e->m, y, e->n, e->lambda0, &po, &ai) !=
		    BP_OK) {
			d->pcta_resid = ai.resid;
			d->pcta_evals = ai.nevals;
			d->nlopt_status = ai.nlopt_status;
			e->m[0] = NAN;   /* the next starts unit */
			return BP_EST_NOCONV;
		}
		d->pcta_resid = ai.resid;
		d->pcta_evals = ai.nevals;
		d->nlopt_status = ai.nlopt_status;
		mm = e->m;
	}
	if (bpi_pct_frame(P, y, mm, e->n,
	                  isfinite(e->prev.R[0]) ? &e->prev : NULL, e->o.linalg,
	                  &pi) != BP_OK)
		return BP_EST_DEGENERATE;
	if (!isfinite(e->prev.R[0]))
		pct_first_frame(e, P, y);
	if (e->o.diagnostics) {
		/* The moments along the frame's axes. */
		bp_pct_tensor(I, c, y, mm, e->n);
		bp_mat_mul(IR, I, P->R);
		bp_mat_tmul(D, P->R, IR);
		for (k = 0; k < 3; k++)
			d->eig[k] = D[4 * k];
	}
	d->close = pi.close;
	e->prev = *P;
	return BP_EST_OK;
}

/* Each method's fit of one frame, before the residual check (miss: the
 * first marker missing, or -1). */
static enum bp_est_status fit_geometric(struct bp_est *e, const double *y,
                                        struct bp_pose *P,
                                        struct bp_est_diag *d, long miss)
{
	if (miss >= 0)
		return BP_EST_MISSING;
	d->nused = 4;
	return bp_pose_geometric(P, y, y + 3, y + 6, y + 9, &e->side) == BP_OK
	               ? BP_EST_OK
	               : BP_EST_DEGENERATE;
}

static enum bp_est_status fit_svd(struct bp_est *e, const double *y,
                                  struct bp_pose *P, struct bp_est_diag *d,
                                  long miss)
{
	struct bp_svd_info info;
	int st = bpi_pose_svd(P, e->x, y, e->w, e->n, e->o.linalg, &info);
	(void)miss;
	d->nused = info.nused;
	if (st == BP_OK)
		return BP_EST_OK;
	return info.nused < 3 ? BP_EST_TOO_FEW : BP_EST_DEGENERATE;
}

static enum bp_est_status fit_pct(struct bp_est *e, const double *y,
                                  struct bp_pose *P, struct bp_est_diag *d,
                                  long miss)
{
	if (miss >= 0)
		return BP_EST_MISSING;
	d->nused = e->n;
	return pct(e, y, P, d);
}

void bp_est_diag_values(const struct bp_est *e, enum bp_est_status st,
                        const struct bp_est_diag *d, double *out)
{
	double v[BP_EST_NDIAG];
	size_t k;
	v[0] = d->rms;
	v[1] = (double)d->nfinite;
	for (k = 0; k < 3; k++)
		v[2 + k] = d->eig[k];
	v[5] = st == BP_EST_OK ? (double)d->close : NAN;
	v[6] = d->pcta_resid;
	v[7] = d->pcta_evals >= 0 ? (double)d->pcta_evals : NAN;
	for (k = 0; k < method_of(e->o.method)->info.ndiag; k++)
		out[k] = v[k];
}

static void diag_clear(struct bp_est_diag *d)
{
	d->rms = NAN;
	d->nused = d->nfinite = d->marker = 0;
	d->coord = NAN;
	d->eig[0] = d->eig[1] = d->eig[2] = NAN;
	d->close = 0;
	d->pcta_resid = NAN;
	d->pcta_evals = -1;
	d->nlopt_status = 0;
}

enum bp_est_status bp_est_frame(struct bp_est *e, const double *y,
                                struct bp_pose *P, struct bp_est_diag *diag)
{
	struct bp_est_diag dummy;
	struct bp_est_diag *d = diag ? diag : &dummy;
	enum bp_est_status st;
	long miss = -1, big;
	size_t i;
	diag_clear(d);
	for (i = 0; i < e->n; i++) {
		if (bp_vec_isfinite(y + 3 * i))
			d->nfinite++;
		else if (miss < 0)
			miss = (long)i;
	}
	/* Coordinates beyond any laboratory would overflow the squares of
	 * the fits and pass for a degenerate cluster. */
	if ((big = out_of_range(e, y, &d->coord)) >= 0) {
		d->marker = (size_t)big;
		st = BP_EST_RANGE;
	} else {
		st = method_of(e->o.method)->fit(e, y, P, d, miss);
		if (st == BP_EST_MISSING)
			d->marker = (size_t)miss;
	}
	if (st == BP_EST_OK && (e->o.diagnostics || e->o.max_rms < HUGE_VAL)) {
		/* RMS distance of the static cluster, carried by the estimated
		 * technical frame, from the markers. */
		double sw, ssq = carried_ssq(e, P, y, &sw);
		d->rms = sw > 0 ? sqrt(ssq / sw) : NAN;
		if (d->rms > e->o.max_rms)
			st = BP_EST_RESIDUAL;
	}
	if (st != BP_EST_OK)
		bp_pose_set_nan(P);
	return st;
}
