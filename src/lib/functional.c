/*
 * functional.c - functional joint centres and axes (functional.h): the
 * range of motion of a relative rotation, the bias compensated sphere
 * fit, SCoRE and SARA.
 *
 * SCoRE and SARA share one least-squares system, A x = b with A the
 * stacked 3 x 6 blocks [R1k -R2k] and b the stacked o2k - o1k; it is
 * accumulated as its normal equations (A^T A / N, A^T b / N), whose
 * eigen-decomposition gives the singular values and right singular
 * vectors of A / sqrt(N).  Squaring the condition number costs nothing
 * here: the singular values of A / sqrt(N) lie between about 0.01 (a
 * noise-level spread of the motion) and sqrt(2).
 */
#include "bonepose/error.h"
#include "bonepose/geom.h"
#include "bonepose/anat.h"
#include "bonepose/functional.h"
#include "linalg.h"
#include "pose.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A matrix is taken as singular below this ratio of its smallest to its
 * largest eigenvalue. */
#define SINGULAR 1e-12

void bp_functional_opts_default(struct bp_functional_opts *o)
{
	o->min_rom = BP_FUNCTIONAL_MIN_ROM;
	o->bias = 1;
	o->noise_sd = NAN;
	o->maxiter = 100;
	o->tol = 1e-9;
	o->max_ratio = BP_SARA_MAX_RATIO;
	o->side = 0;
	bp_vec_set(o->right, 0, 0, 1);
	bp_vec_set(o->ref, 0, 0, 0);
	o->half_length = 40;
}

static int finite9(const double *M)
{
	int i;
	for (i = 0; i < 9; i++)
		if (!isfinite(M[i]))
			return 0;
	return 1;
}

static int pose_finite(const struct bp_pose *P)
{
	return finite9(P->R) && bp_vec_isfinite(P->o);
}

/* ---- range of motion ------------------------------------------------- */

static void rom_nan(struct bp_rom *rom)
{
	int i;
	for (i = 0; i < 3; i++)
		rom->range[i] = NAN;
	for (i = 0; i < 9; i++)
		rom->axis[i] = NAN;
	rom->nframes = 0;
}

/*
 * The rotation nearest M in the Frobenius norm, U diag(1, 1, det UV^T) V^T
 * for M = U S V^T: the rigid fit of bp_pose_svd() from the points +-e_j to
 * the points +-(column j of M), whose cross-covariance is 2 M.  BP_EDEGEN
 * when M is too near rank one for the fit.
 */
static int nearest_rotation(double R[9], const double M[9])
{
	double x[18] = {0}, y[18];
	struct bp_pose P;
	int i, j;
	for (j = 0; j < 3; j++) {
		x[3 * j + j] = 1;
		x[9 + 3 * j + j] = -1;
		for (i = 0; i < 3; i++) {
			y[3 * j + i] = M[3 * i + j];
			y[9 + 3 * j + i] = -M[3 * i + j];
		}
	}
	if (bp_pose_svd(&P, x, y, NULL, 6, NULL) != BP_OK)
		return BP_EDEGEN;
	memcpy(R, P.R, sizeof P.R);
	return BP_OK;
}

/*
 * The rotation vector (unit axis times angle in [0, pi], rad) of the
 * rotation D: the angle from atan2 of the sine (half the norm of the
 * skew part) and the cosine ((trace - 1) / 2), accurate at every angle;
 * near a half turn, where the skew part vanishes, the axis is the
 * dominant column of (D + I) / 2 = u u^T.
 */
static void rotvec(double w[3], const double D[9])
{
	double a[3], s, c, th;
	bp_vec_set(a, D[7] - D[5], D[2] - D[6], D[3] - D[1]);
	s = 0.5 * bp_vec_norm(a);
	c = 0.5 * (D[0] + D[4] + D[8] - 1);
	th = atan2(s, c);
	if (s > 1e-9) {
		bp_vec_scale(w, a, th / (2 * s));
	} else if (c > 0) {
		bp_vec_scale(w, a, 0.5);
	} else {
		int j = 0;
		double u[3];
		if (D[4] > D[3 * j + j])
			j = 1;
		if (D[8] > D[3 * j + j])
			j = 2;
		bp_vec_set(u, D[j], D[3 + j], D[6 + j]);
		u[j] += 1;
		bp_vec_normalize(u);
		if (bp_vec_dot(u, a) < 0)
			bp_vec_scale(u, u, -1);
		bp_vec_scale(w, u, th);
	}
}

int bp_functional_rom(struct bp_rom *rom, const double *Q, size_t n)
{
	double M[9] = {0}, Rm[9], RmT[9], S[9] = {0}, wm[3] = {0}, lam[3], V[9];
	double *w;
	size_t k, j, used = 0;
	int i, a, b, st;
	rom_nan(rom);
	for (k = 0; k < n; k++)
		if (finite9(Q + 9 * k)) {
			for (i = 0; i < 9; i++)
				M[i] += Q[9 * k + i];
			used++;
		}
	rom->nframes = used;
	if (used == 0)
		return BP_EINVAL;
	for (i = 0; i < 9; i++)
		M[i] /= (double)used;
	if (nearest_rotation(Rm, M) != BP_OK)
		return BP_EDEGEN;
	bp_mat_transpose(RmT, Rm);
	w = malloc(3 * used * sizeof *w);
	if (!w)
		return BP_ENOMEM;
	/* Deviations from the mean, w = log(Q Qm^T), in segment 1's frame. */
	for (k = 0, j = 0; k < n; k++) {
		double D[9];
		if (!finite9(Q + 9 * k))
			continue;
		bp_mat_mul(D, Q + 9 * k, RmT);
		rotvec(w + 3 * j, D);
		bp_vec_add(wm, wm, w + 3 * j);
		j++;
	}
	bp_vec_scale(wm, wm, 1.0 / (double)used);
	for (j = 0; j < used; j++) {
		double d[3];
		bp_vec_sub(d, w + 3 * j, wm);
		for (a = 0; a < 3; a++)
			for (b = 0; b < 3; b++)
				S[3 * a + b] += d[a] * d[b];
	}
	free(w);
	for (i = 0; i < 9; i++)
		S[i] /= (double)used;
	st = bp_sym3_eig_jacobi(S, lam, V);
	if (st != BP_OK)
		return st;
	/* Decreasing order; 2 sqrt 2 SD is the peak-to-peak angle of a
	 * sinusoid of that SD. */
	for (i = 0; i < 3; i++) {
		double col[3];
		rom->range[i] = 2 * sqrt(2 * fmax(lam[2 - i], 0));
		bp_mat_col(col, V, 2 - i);
		for (a = 0; a < 3; a++)
			rom->axis[3 * a + i] = col[a];
	}
	if (bp_mat_det(rom->axis) < 0)
		for (a = 0; a < 3; a++)
			rom->axis[3 * a + 2] = -rom->axis[3 * a + 2];
	return BP_OK;
}

/* ---- sphere fit ------------------------------------------------------ */

static int point_finite(const double *p)
{
	return isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]);
}

/*
 * The rotation of the markers in v's frame: each frame's rigid fit
 * (bp_pose_svd()) from the fullest frame (most markers seen, the first of
 * them), then bp_functional_rom() of those rotations.
 */
static int marker_rom(struct bp_rom *rom, const double *v, size_t nf,
                      size_t m)
{
	size_t k, p, best = 0, kref = 0;
	double *Q;
	int st;
	for (k = 0; k < nf; k++) {
		size_t seen = 0;
		for (p = 0; p < m; p++)
			seen += point_finite(v + 3 * (k * m + p));
		if (seen > best) {
			best = seen;
			kref = k;
		}
	}
	if (best < 3)
		return BP_EDEGEN;
	Q = malloc(9 * nf * sizeof *Q);
	if (!Q)
		return BP_ENOMEM;
	for (k = 0; k < nf; k++) {
		struct bp_pose P;
		bp_pose_svd(&P, v + 3 * kref * m, v + 3 * k * m, NULL, m, NULL);
		memcpy(Q + 9 * k, P.R, sizeof P.R); /* NaN if the fit failed */
	}
	st = bp_functional_rom(rom, Q, nf);
	free(Q);
	/* No frame fits the fullest one: its markers are collinear. */
	return st == BP_EINVAL ? BP_EDEGEN : st;
}

/* Halvorsen's noise variance at centre c (w: points about the origin o,
 * mean: each marker's mean, cnt: its count). */
static double sphere_sigma2(const double *w, size_t nf, size_t m,
                            const size_t *cnt, const double c[3])
{
	double num = 0, den = 0;
	size_t k, p;
	for (p = 0; p < m; p++) {
		double um = 0;
		if (cnt[p] < 2)
			continue;
		for (k = 0; k < nf; k++) {
			const double *q = w + 3 * (k * m + p);
			if (point_finite(q))
				um += pow(bp_vec_dist(q, c), 2);
		}
		um /= (double)cnt[p];
		for (k = 0; k < nf; k++) {
			const double *q = w + 3 * (k * m + p);
			if (point_finite(q))
				num += pow(pow(bp_vec_dist(q, c), 2) - um, 2);
		}
		den += 4 * (double)cnt[p] * um;
	}
	return den > 0 ? num / den : 0;
}

/* The sphere fit's sums over the markers seen in 2 frames or more (w: nf
 * x m points about the overall mean, NaN missing; mean: each marker's sum
 * of points, made its mean here; cnt: its count): A = sum C_p, C_p =
 * sum d d^T, and h = sum of the right-hand sides 1/2 sum |w|^2 (w - wm) =
 * 1/2 sum |d|^2 d + C_p wm (d = w - wm), W = sum cnt_p wm.  Returns the
 * points in the sums. */
static size_t sphere_sums(const double *w, size_t nf, size_t m,
                          const size_t *cnt, double *mean, double A[9],
                          double h[3], double W[3])
{
	size_t k, p, npoints = 0;
	int a, b;
	for (p = 0; p < m; p++) {
		double Cp[9] = {0}, m3[3] = {0}, Cw[3], *wm = mean + 3 * p;
		if (cnt[p] < 2)
			continue;
		bp_vec_scale(wm, wm, 1.0 / (double)cnt[p]);
		for (k = 0; k < nf; k++) {
			const double *r = w + 3 * (k * m + p);
			double d[3];
			if (!point_finite(r))
				continue;
			bp_vec_sub(d, r, wm);
			bp_vec_axpy(m3, m3, bp_vec_dot(d, d), d);
			for (a = 0; a < 3; a++)
				for (b = 0; b < 3; b++)
					Cp[3 * a + b] += d[a] * d[b];
		}
		bp_mat_vec(Cw, Cp, wm);
		for (a = 0; a < 9; a++)
			A[a] += Cp[a];
		bp_vec_axpy(h, h, 0.5, m3);
		bp_vec_add(h, h, Cw);
		bp_vec_axpy(W, W, (double)cnt[p], wm);
		npoints += cnt[p];
	}
	return npoints;
}

/* Each marker's radius about the centre cw (the mean distance; into
 * radius, if not NULL, for the markers in the fit) and the sum of the
 * squared deviations of the distances from it. */
static double sphere_radii(const double *w, size_t nf, size_t m,
                           const size_t *cnt, const double cw[3],
                           double *radius)
{
	double ssq = 0;
	size_t k, p;
	for (p = 0; p < m; p++) {
		double rp = 0;
		if (cnt[p] < 2)
			continue;
		for (k = 0; k < nf; k++) {
			const double *r = w + 3 * (k * m + p);
			if (point_finite(r))
				rp += bp_vec_dist(r, cw);
		}
		rp /= (double)cnt[p];
		for (k = 0; k < nf; k++) {
			const double *r = w + 3 * (k * m + p);
			if (point_finite(r))
				ssq += pow(bp_vec_dist(r, cw) - rp, 2);
		}
		if (radius)
			radius[p] = rp;
	}
	return ssq;
}

/* Halvorsen's bias compensation of the centre cw (A, h, W, ntot: the
 * sums of sphere_sums()): (A - s2 N I) c = h - s2 W, s2 given
 * (opts->noise_sd) or re-estimated at each c until c settles; eig the
 * last system's eigenvalues, *iterations its iterations. */
static int sphere_bias(double cw[3], double eig[3], double *s2p,
                       const double A[9], const double h[3],
                       const double W[3], double ntot, const double *w,
                       size_t nf, size_t m, const size_t *cnt,
                       const struct bp_functional_opts *opts,
                       int *iterations)
{
	int known = !isnan(opts->noise_sd), it, a, st;
	for (it = 1;; it++) {
		double Ac[9], hc[3], cn[3], step, s2;
		s2 = known ? opts->noise_sd * opts->noise_sd
		           : sphere_sigma2(w, nf, m, cnt, cw);
		*s2p = s2;
		memcpy(Ac, A, sizeof Ac);
		for (a = 0; a < 3; a++)
			Ac[4 * a] -= s2 * ntot;
		bp_vec_axpy(hc, h, -s2, W);
		st = bp_solve_spd3(cn, Ac, hc, eig, SINGULAR);
		if (st != BP_OK)
			return st;
		step = bp_vec_dist(cn, cw);
		bp_vec_copy(cw, cn);
		*iterations = it;
		if (known || step <= opts->tol)
			return BP_OK;
		if (it >= opts->maxiter)
			return BP_ENOCONV;
	}
}

/* The sum of the finite points of v (nf x m) added to o; the points, and
 * the frames with one or more in *nframes. */
static size_t points_sum(double o[3], const double *v, size_t nf, size_t m,
                         size_t *nframes)
{
	size_t k, p, npts = 0;
	for (k = 0; k < nf; k++) {
		size_t seen = 0;
		for (p = 0; p < m; p++)
			if (point_finite(v + 3 * (k * m + p))) {
				bp_vec_add(o, o, v + 3 * (k * m + p));
				seen++;
			}
		npts += seen;
		*nframes += seen > 0;
	}
	return npts;
}

int bp_functional_sphere(double c[3], double *radius, const double *v,
                         size_t nf, size_t m,
                         const struct bp_functional_opts *opts,
                         struct bp_sphere_info *info)
{
	struct bp_functional_opts def;
	struct bp_sphere_info dummy;
	double o[3] = {0, 0, 0}, A[9] = {0}, h[3] = {0}, W[3] = {0};
	double cw[3], eig[3], s2 = 0, ntot;
	double *w = NULL, *mean = NULL;
	size_t *cnt = NULL;
	size_t k, p, npts = 0, i;
	int st = BP_OK, a;
	if (!opts) {
		bp_functional_opts_default(&def);
		opts = &def;
	}
	if (!info)
		info = &dummy;
	memset(info, 0, sizeof *info);
	info->rms = info->sigma = NAN;
	for (a = 0; a < 3; a++)
		info->eig[a] = NAN;
	rom_nan(&info->rom);
	bp_vec_set(c, NAN, NAN, NAN);
	if (radius)
		for (p = 0; p < m; p++)
			radius[p] = NAN;
	if (m < 3 || nf < 1 || !(opts->min_rom >= 0) ||
	    !(opts->noise_sd >= 0 || isnan(opts->noise_sd)) ||
	    isinf(opts->noise_sd) || opts->maxiter < 1 || !(opts->tol > 0))
		return BP_EINVAL;
	for (i = 0; i < 3 * nf * m; i++)
		if (isinf(v[i]))
			return BP_EINVAL;
	npts = points_sum(o, v, nf, m, &info->nframes);
	if (npts == 0)
		return BP_EDEGEN;
	bp_vec_scale(o, o, 1.0 / (double)npts);
	st = marker_rom(&info->rom, v, nf, m);
	if (st != BP_OK)
		return st;
	if (!(info->rom.range[1] >= opts->min_rom))
		return BP_EDEGEN;
	/* Work about the overall mean o, so that the sums of cubes keep
	 * their precision far from the frame's origin. */
	w = malloc(3 * nf * m * sizeof *w);
	mean = calloc(3 * m, sizeof *mean);
	cnt = calloc(m, sizeof *cnt);
	if (!w || !mean || !cnt) {
		st = BP_ENOMEM;
		goto out;
	}
	for (k = 0; k < nf; k++)
		for (p = 0; p < m; p++) {
			const double *q = v + 3 * (k * m + p);
			double *r = w + 3 * (k * m + p);
			if (!point_finite(q)) {
				bp_vec_set(r, NAN, NAN, NAN);
				continue;
			}
			bp_vec_sub(r, q, o);
			bp_vec_add(mean + 3 * p, mean + 3 * p, r);
			cnt[p]++;
		}
	info->npoints = sphere_sums(w, nf, m, cnt, mean, A, h, W);
	ntot = (double)info->npoints;
	if (info->npoints == 0) {
		st = BP_EDEGEN;
		goto out;
	}
	/* Gamage & Lasenby's estimate. */
	st = bp_solve_spd3(cw, A, h, eig, SINGULAR);
	if (st != BP_OK)
		goto out;
	if (opts->bias) {
		st = sphere_bias(cw, eig, &s2, A, h, W, ntot, w, nf, m, cnt, opts,
		                 &info->iterations);
		if (st != BP_OK)
			goto out;
		info->sigma = sqrt(s2);
	} else {
		info->sigma = 0;
	}
	for (a = 0; a < 3; a++)
		info->eig[a] = eig[a] / ntot;
	info->rms = sqrt(sphere_radii(w, nf, m, cnt, cw, radius) / ntot);
	bp_vec_add(c, cw, o);
out:
	if (st != BP_OK && radius)
		for (p = 0; p < m; p++)
			radius[p] = NAN;
	if (st != BP_OK) {
		info->rms = NAN;
		bp_vec_set(c, NAN, NAN, NAN);
	}
	free(w);
	free(mean);
	free(cnt);
	return st;
}

/* ---- SCoRE and SARA -------------------------------------------------- */

/*
 * The normal equations of A x = b over the frames with both poses finite:
 * N6 = sum A_k^T A_k / n, r6 = sum A_k^T b_k / n, A_k = [R1k -R2k],
 * b_k = o2k - o1k; and each frame's Q = R1^T R2 (NaN when left out) for
 * the range of motion.  *used receives the count.
 */
static void normal6(double N6[36], double r6[6], double *Q, size_t *used,
                    const struct bp_pose *p1, const struct bp_pose *p2,
                    size_t n)
{
	size_t k;
	int i, j, q;
	memset(N6, 0, 36 * sizeof *N6);
	memset(r6, 0, 6 * sizeof *r6);
	*used = 0;
	for (k = 0; k < n; k++) {
		double Ak[18], b[3];
		if (!pose_finite(p1 + k) || !pose_finite(p2 + k)) {
			for (i = 0; i < 9; i++)
				Q[9 * k + i] = NAN;
			continue;
		}
		for (i = 0; i < 3; i++)
			for (j = 0; j < 3; j++) {
				Ak[6 * i + j] = p1[k].R[3 * i + j];
				Ak[6 * i + 3 + j] = -p2[k].R[3 * i + j];
			}
		bp_vec_sub(b, p2[k].o, p1[k].o);
		for (i = 0; i < 6; i++) {
			for (j = 0; j < 6; j++) {
				double acc = 0;
				for (q = 0; q < 3; q++)
					acc += Ak[6 * q + i] * Ak[6 * q + j];
				N6[6 * i + j] += acc;
			}
			for (q = 0; q < 3; q++)
				r6[i] += Ak[6 * q + i] * b[q];
		}
		bp_mat_tmul(Q + 9 * k, p1[k].R, p2[k].R);
		(*used)++;
	}
	if (*used > 0) {
		for (i = 0; i < 36; i++)
			N6[i] /= (double)*used;
		for (i = 0; i < 6; i++)
			r6[i] /= (double)*used;
	}
}

/* Common first steps of SCoRE and SARA: the normal equations, the range
 * of motion and the eigen-decomposition (w increasing, sv decreasing). */
static int score_system(double w[6], double V[36], double r6[6],
                        double sv[6], struct bp_rom *rom, size_t *used,
                        const struct bp_pose *p1, const struct bp_pose *p2,
                        size_t n)
{
	double N6[36], *Q;
	int st, i;
	for (i = 0; i < 6; i++)
		sv[i] = NAN;
	rom_nan(rom);
	*used = 0;
	if (n == 0)
		return BP_EINVAL;
	Q = malloc(9 * n * sizeof *Q);
	if (!Q)
		return BP_ENOMEM;
	normal6(N6, r6, Q, used, p1, p2, n);
	if (*used == 0) {
		free(Q);
		return BP_EINVAL;
	}
	st = bp_functional_rom(rom, Q, n);
	free(Q);
	if (st != BP_OK)
		return st;
	st = bp_symn_eig(N6, 6, w, V);
	if (st != BP_OK)
		return st;
	for (i = 0; i < 6; i++)
		sv[i] = sqrt(fmax(w[5 - i], 0));
	return BP_OK;
}

static void score_nan(struct bp_score *s)
{
	int i;
	for (i = 0; i < 6; i++)
		s->sv[i] = NAN;
	rom_nan(&s->rom);
	s->nframes = 0;
	bp_vec_set(s->c1, NAN, NAN, NAN);
	bp_vec_set(s->c2, NAN, NAN, NAN);
	bp_vec_set(s->lab, NAN, NAN, NAN);
	s->rms = NAN;
}

int bp_functional_score(struct bp_score *s, const struct bp_pose *p1,
                        const struct bp_pose *p2, size_t n,
                        const struct bp_functional_opts *opts)
{
	struct bp_functional_opts def;
	double w[6], V[36], r6[6], x[6], lab[3] = {0, 0, 0}, ssq = 0;
	size_t k;
	int st;
	if (!opts) {
		bp_functional_opts_default(&def);
		opts = &def;
	}
	score_nan(s);
	if (!(opts->min_rom >= 0))
		return BP_EINVAL;
	st = score_system(w, V, r6, s->sv, &s->rom, &s->nframes, p1, p2, n);
	if (st != BP_OK)
		return st;
	if (!(s->rom.range[1] >= opts->min_rom))
		return BP_EDEGEN;
	if (!(w[5] > 0) || !(w[0] > SINGULAR * w[5]))
		return BP_EDEGEN;
	bp_eig_solve(x, w, V, r6, 6, 0);
	for (k = 0; k < n; k++) {
		double e1[3], e2[3];
		if (!pose_finite(p1 + k) || !pose_finite(p2 + k))
			continue;
		bp_pose_apply(e1, p1 + k, x);
		bp_pose_apply(e2, p2 + k, x + 3);
		bp_vec_axpy(lab, lab, 0.5, e1);
		bp_vec_axpy(lab, lab, 0.5, e2);
		ssq += pow(bp_vec_dist(e1, e2), 2);
	}
	bp_vec_copy(s->c1, x);
	bp_vec_copy(s->c2, x + 3);
	bp_vec_scale(s->lab, lab, 1.0 / (double)s->nframes);
	s->rms = sqrt(ssq / (double)s->nframes);
	return BP_OK;
}

static void sara_nan(struct bp_sara *s)
{
	double *v[] = {s->axis1, s->axis2, s->c1,   s->c2,
	               s->lat1,  s->med1,  s->lat2, s->med2};
	size_t i;
	for (i = 0; i < sizeof v / sizeof v[0]; i++)
		bp_vec_set(v[i], NAN, NAN, NAN);
	s->rms = s->axis_rms = s->ratio = s->lateral_cos = NAN;
	for (i = 0; i < 6; i++)
		s->sv[i] = NAN;
	rom_nan(&s->rom);
	s->nframes = 0;
}

/* Leave only the diagnostics of a refused axis. */
static int sara_refuse(struct bp_sara *s)
{
	double *v[] = {s->axis1, s->axis2, s->c1,   s->c2,
	               s->lat1,  s->med1,  s->lat2, s->med2};
	size_t i;
	for (i = 0; i < sizeof v / sizeof v[0]; i++)
		bp_vec_set(v[i], NAN, NAN, NAN);
	s->rms = s->axis_rms = NAN;
	return BP_EDEGEN;
}

int bp_functional_sara(struct bp_sara *s, const struct bp_pose *p1,
                       const struct bp_pose *p2, size_t n,
                       const struct bp_functional_opts *opts)
{
	struct bp_functional_opts def;
	double w[6], V[36], r6[6], x0[6], a1[3], a2[3], n1, n2, t, d[3];
	double mlab[3] = {0, 0, 0}, ssq = 0, asq = 0, h;
	size_t k;
	int st, i;
	if (!opts) {
		bp_functional_opts_default(&def);
		opts = &def;
	}
	sara_nan(s);
	h = opts->half_length;
	if (!(opts->min_rom >= 0) || !(opts->max_ratio >= 0) || !(h > 0) ||
	    !isfinite(h) || !bp_vec_isfinite(opts->ref) ||
	    (opts->side != 0 && opts->side != BP_RIGHT &&
	     opts->side != BP_LEFT) ||
	    (opts->side != 0 && (!bp_vec_isfinite(opts->right) ||
	                         bp_vec_norm(opts->right) == 0)))
		return BP_EINVAL;
	st = score_system(w, V, r6, s->sv, &s->rom, &s->nframes, p1, p2, n);
	if (st != BP_OK)
		return st;
	if (w[1] > 0)
		s->ratio = sqrt(fmax(w[0], 0) / w[1]);
	if (!(s->rom.range[0] >= opts->min_rom))
		return BP_EDEGEN;
	if (!(s->ratio <= opts->max_ratio) || !(w[1] > SINGULAR * w[5]))
		return BP_EDEGEN;
	/* The axis: the right singular vector of the smallest singular
	 * value; each half is the axis in its segment's frame. */
	for (i = 0; i < 3; i++) {
		a1[i] = V[6 * i];
		a2[i] = V[6 * (i + 3)];
	}
	n1 = bp_vec_norm(a1);
	n2 = bp_vec_norm(a2);
	if (!(n1 > 0.1) || !(n2 > 0.1))
		return sara_refuse(s);
	/* The minimum-norm solution, then the point of the line
	 * x0 + t (a1; a2) whose segment-1 half is nearest ref. */
	bp_eig_solve(x0, w, V, r6, 6, 1);
	bp_vec_sub(d, opts->ref, x0);
	t = bp_vec_dot(a1, d) / (n1 * n1);
	bp_vec_axpy(s->c1, x0, t, a1);
	bp_vec_axpy(s->c2, x0 + 3, t, a2);
	bp_vec_scale(s->axis1, a1, 1.0 / n1);
	bp_vec_scale(s->axis2, a2, 1.0 / n2);
	for (k = 0; k < n; k++) {
		double e1[3], e2[3], u1[3], u2[3], cr[3];
		if (!pose_finite(p1 + k) || !pose_finite(p2 + k))
			continue;
		bp_pose_apply(e1, p1 + k, s->c1);
		bp_pose_apply(e2, p2 + k, s->c2);
		ssq += pow(bp_vec_dist(e1, e2), 2);
		bp_mat_vec(u1, p1[k].R, s->axis1);
		bp_mat_vec(u2, p2[k].R, s->axis2);
		bp_vec_cross(cr, u1, u2);
		asq += pow(atan2(bp_vec_norm(cr), bp_vec_dot(u1, u2)), 2);
		bp_vec_add(mlab, mlab, u1);
	}
	s->rms = sqrt(ssq / (double)s->nframes);
	s->axis_rms = sqrt(asq / (double)s->nframes);
	/* Orientation: medial to lateral with a side, else a fixed sign. */
	if (opts->side != 0) {
		double lat[3], cs;
		bp_vec_scale(lat, opts->right, (double)opts->side);
		cs = bp_vec_dot(mlab, lat) /
		     (bp_vec_norm(mlab) * bp_vec_norm(lat));
		if (cs < 0) {
			bp_vec_scale(s->axis1, s->axis1, -1);
			bp_vec_scale(s->axis2, s->axis2, -1);
			cs = -cs;
		}
		s->lateral_cos = cs;
		if (!(cs >= BP_SARA_MIN_LATERAL_COS))
			return sara_refuse(s);
	} else {
		int j = 0;
		for (i = 1; i < 3; i++)
			if (fabs(s->axis1[i]) > fabs(s->axis1[j]))
				j = i;
		if (s->axis1[j] < 0) {
			bp_vec_scale(s->axis1, s->axis1, -1);
			bp_vec_scale(s->axis2, s->axis2, -1);
		}
	}
	bp_vec_axpy(s->lat1, s->c1, h, s->axis1);
	bp_vec_axpy(s->med1, s->c1, -h, s->axis1);
	bp_vec_axpy(s->lat2, s->c2, h, s->axis2);
	bp_vec_axpy(s->med2, s->c2, -h, s->axis2);
	return BP_OK;
}
