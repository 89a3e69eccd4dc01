/*
 * sta.h - soft tissue artifact model of stagen(1): the table of per-marker
 * artifact means and SDs (the paper's Table 2 by default), the joint-angle
 * drivers and their statistics, the zero-mean unit-SD waveforms built from
 * them, and the anatomical landmark mislocation.
 *
 * The artifact of marker i along femoral axis j at frame t is
 *
 *     a_ij(t) = K (m_ij + s_ij z_ij(t)),
 *
 * in the femoral anatomical frame, with m, s from the table, K the scale,
 * and z_ij = (wk zk(t) + wh zh(t)) / sqrt(wk^2 + wh^2 + 2 wk wh rho), where
 * zk, zh are the knee and hip flexion standardised over the frames of the
 * table (divisor n - 1) and rho their correlation: z has mean 0 and SD 1
 * over those frames exactly (up to rounding), so a has mean K m and SD K s.
 *
 * A population of realisations (stagen's default, bp_sta_realise()): each
 * realisation (a subject) draws every coordinate's mean, SD and waveform,
 *
 *     a_ij(t) = K A_ij (m_ij + f s_ij e_ij) + K A_ij s_ij z_ij(t),
 *     A_ij = exp(S g - S^2 / 2) exp(C c_ij - C^2 / 2),
 *     z_ij = (u + b_ij u^2 - mean) / SD,   u = the waveform above,
 *
 * g, c_ij, e_ij and b_ij / B standard normal deviates (g one per
 * realisation), S, C, f, B the spreads of struct bp_sta_spread: E A = 1,
 * so over the population the mean of a coordinate's cycle mean is m and
 * the mean of its cycle SD is s, Table 2's statistics.  With shared
 * drivers the realisation draws one waveform (sign or phase, and b) for
 * every coordinate; with marker drivers each coordinate its own.
 */
#ifndef BONEPOSE_STA_H
#define BONEPOSE_STA_H

#include <stddef.h>

#include "bonepose/datafile.h"
#include "bonepose/error.h"
#include "bonepose/geom.h"

#pragma GCC visibility push(default)

struct bp_rng;

/* The file kind of an artifact table ("# bonepose artifacts-table 1"). */
#define BP_STA_TABLE_KIND "artifacts-table"
/* The default table's file name, looked for in the data directory. */
#define BP_STA_DEFAULT_TABLE "stagen-table2.tsv"
/* The environment variable naming the data directory (first choice). */
#define BP_STA_DATADIR_ENV BP_DATADIR_ENV

struct bp_sta_marker {
	char *name;      /* marker name, as in the marker stream */
	double mean[3];  /* mean artifact along X, Y, Z of the femur, mm */
	double sd[3];    /* SD (divisor n - 1) along X, Y, Z, mm */
};

struct bp_sta_table {
	size_t n;                  /* markers */
	struct bp_sta_marker *m;   /* in file order */
	int side;                  /* BP_RIGHT or BP_LEFT: the leg of the data */
};

/*
 * Load an artifact table (a bonepose table of kind artifacts-table with
 * columns marker, x.mean, x.sd, y.mean, y.sd, z.mean, z.sd; optional
 * metadata "# side: right|left", default right).  Returns BP_OK, or an
 * error status with a located message in err.  SDs must be >= 0 and
 * finite, means finite, names unique.
 */
int bp_sta_table_load(struct bp_sta_table *t, const char *path,
                      struct bp_error *err);
void bp_sta_table_free(struct bp_sta_table *t);
/* The index of marker name in the table, or -1. */
long bp_sta_table_find(const struct bp_sta_table *t, const char *name);

/*
 * The error variance (mm^2) of each of the n markers names[] along each
 * femoral axis, var[3 i + j]: noise_sd^2 (the instrument's) plus the
 * table's SD^2, and with mean_square its mean^2 too (the error about the
 * marker's static position, where a model puts it, rather than about its
 * mean position).  A marker the table does not have: noise_sd^2 alone
 * when absent_noise, else NaN.  The inverse is a weight table for the
 * estimators (bp_chain_opts, bp_est_opts); chainest(1) --sta-weights and
 * --sta-prior.
 */
void bp_sta_variances(const struct bp_sta_table *t, const char *const *names,
                      size_t n, double noise_sd, int mean_square,
                      int absent_noise, double *var);
/*
 * Weights from those variances (a marker the table does not have: the
 * noise alone).  per_axis: w[i] = 1 and wc[3 i + j] = 1 / var, one weight
 * per femoral axis (bp_chain_opts.wc_thigh); otherwise w[i] = 1 / the
 * mean of the three and wc (may be NULL) untouched: a segment whose frame
 * is not the table's (the shank) or an isotropic estimator.  BP_OK or
 * BP_ENOMEM (w and wc untouched).  chainest(1) --sta-weights.
 */
int bp_sta_marker_weights(const struct bp_sta_table *t,
                          const char *const *names, size_t n,
                          double noise_sd, int mean_square, int per_axis,
                          double *w, double *wc);

/*
 * The default table's path, malloc'd in *path: BP_STA_DEFAULT_TABLE found
 * by bp_datafile_find() ($BONEPOSE_DATADIR, else the data directory
 * relative to the running program, else the installed one).  Returns
 * BP_OK, or BP_EIO (not found: err names where it looked) or BP_ENOMEM
 * with *path NULL.
 */
int bp_sta_default_table_path(char **path, struct bp_error *err);

/* Drivers of the waveforms. */
enum bp_sta_model { BP_STA_KNEE, BP_STA_HIP, BP_STA_MIX };
/* Shared (every coordinate the same waveform) or marker-specific ones. */
enum bp_sta_share { BP_STA_SHARED, BP_STA_MARKER };

/* Running statistics of the two drivers over the valid frames. */
struct bp_sta_stats {
	unsigned long n;   /* frames added */
	double mk, mh;     /* means (deg) */
	double m2k, m2h;   /* sums of squared deviations */
	double ckh;        /* sum of the products of the deviations */
	/* The same of the quadratic basis (k, h, k^2, k h, h^2), in deg and
	 * deg^2: its means, and the co-moments, row-major upper triangle
	 * (00 01 02 03 04 11 12 ... 44), for the shaped waveforms. */
	double qm[5];
	double qc[15];
};

void bp_sta_stats_init(struct bp_sta_stats *s);
/* Add one frame (pass 0 for a driver the model does not use). */
void bp_sta_stats_add(struct bp_sta_stats *s, double knee, double hip);

/* A waveform z = ck (knee - mk) + ch (hip - mh), plus, for a shaped one,
 * cq . (k^2, k h, h^2) - q0. */
struct bp_sta_wave {
	double ck, ch;   /* per degree */
	double mk, mh;   /* the drivers' means */
	double cq[3];    /* per degree^2 (0 for an unshaped waveform) */
	double q0;       /* the constant that centres the quadratic part */
};

/*
 * The unit-SD waveform from the weights wk, wh of the standardised knee
 * and hip drivers.  BP_OK, or BP_EDEGEN when fewer than two frames were
 * added, a driver with a non-zero weight has no variation, or the
 * combination has none (the wave is then all zero).
 */
int bp_sta_wave_make(struct bp_sta_wave *w, const struct bp_sta_stats *s,
                     double wk, double wh);
/*
 * The shaped waveform: u the unit-SD waveform of bp_sta_wave_make(), then
 * u + beta u^2 standardised over the frames added (mean 0, SD 1 exactly,
 * up to rounding).  beta 0 is bp_sta_wave_make() itself, bit for bit.
 * BP_OK, or BP_EDEGEN as bp_sta_wave_make(), or when u + beta u^2 does not
 * vary.
 */
int bp_sta_wave_shaped(struct bp_sta_wave *w, const struct bp_sta_stats *s,
                       double wk, double wh, double beta);
double bp_sta_wave_eval(const struct bp_sta_wave *w, double knee, double hip);

/*
 * The weights of one coordinate's waveform.  Shared drivers: knee (1, 0),
 * hip (0, 1), mix (mixw, 1 - mixw), no random numbers used.  Marker
 * drivers: knee (+-1, 0) and hip (0, +-1) with a random sign, mix
 * (cos th, sin th) with th uniform in [0, 2 pi): one uniform deviate from
 * rng per call in every case.
 */
void bp_sta_weights(double *wk, double *wh, enum bp_sta_model model,
                    enum bp_sta_share share, double mixw, struct bp_rng *rng);

/* The spreads of the population of realisations (see the top). */
struct bp_sta_spread {
	double subject;  /* S: log-SD of the realisation's amplitude factor */
	double coord;    /* C: log-SD of each coordinate's own factor */
	double offset;   /* f: SD of a coordinate's mean, in its table SDs */
	double shape;    /* B: SD of a waveform's quadratic coefficient b */
};
/* The defaults (stagen(1), The population). */
#define BP_STA_SPREAD_SUBJECT 0.3
#define BP_STA_SPREAD_COORD 0.2
#define BP_STA_SPREAD_OFFSET 0.5
#define BP_STA_SPREAD_SHAPE 0.3

/* One coordinate of one realisation. */
struct bp_sta_coord {
	double mean, sd;   /* its mean and SD over the cycle, mm (before K) */
	double wk, wh;     /* the weights of its waveform's drivers */
	double beta;       /* the quadratic coefficient of its waveform */
};

/*
 * Draw one realisation of table t: c[3 i + j] for marker i (table order)
 * and axis j.  The deviates, in this order whatever the spreads (so that
 * a spread set to 0 changes no other draw): g (normal); with shared
 * drivers the one waveform's weights (bp_sta_weights() as for marker
 * drivers: one uniform) and b (normal); then for every marker in table
 * order, X, Y, Z: with marker drivers its weights (one uniform) and b
 * (normal), then c_ij and e_ij (normal).  Zero spreads and mixw give the
 * fixed pattern's means and SDs with random signs (phases for the mix).
 */
void bp_sta_realise(struct bp_sta_coord *c, const struct bp_sta_table *t,
                    enum bp_sta_model model, enum bp_sta_share share,
                    const struct bp_sta_spread *sp, struct bp_rng *rng);

/* Hip flexion as the femur's sagittal angle in the laboratory (deg): the
 * angle of Y_f from the vertical in the X-Y plane, positive when the knee is
 * anterior of the hip: atan2(-Y_f.x, Y_f.y).  Assumes an upright pelvis. */
double bp_sta_hip_flexion(const struct bp_pose *femur);

/*
 * Landmark mislocation: rotate LE and ME (in place) about the femoral long
 * axis Y_f (from O_f, their midpoint, to FH) through O_f by deg degrees.
 * Positive deg rotates the anatomical frame internally: about +Y_f on a
 * right leg, about -Y_f on a left leg (side BP_RIGHT or BP_LEFT).  FH and
 * O_f do not move, so Y_f does not either and Z_f, X_f turn by exactly deg.
 * BP_OK, BP_EINVAL (NaN input) or BP_EDEGEN (FH at O_f).
 */
int bp_sta_mislocate(double LE[3], double ME[3], const double FH[3],
                     double deg, int side);

#pragma GCC visibility pop

#endif
