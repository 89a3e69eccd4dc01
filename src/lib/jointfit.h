/*
 * jointfit.h - functional joint centres and axes fitted to the marker
 * trajectories of a trial, and carried into any frame by the markers.
 *
 * functional.h fits a centre or an axis to the poses of two segments.
 * This module gives those poses from marker clusters and keeps what is
 * needed to use the result anywhere else: each cluster's reference
 * configuration (its markers in the first frame of the fit trial in which
 * they are all seen) defines a technical frame, every frame's pose is the
 * least-squares rigid fit (bp_pose_svd()) of that configuration to the
 * markers seen, and the estimates are stored in the two technical frames.
 * A later frame, of the same trial or of another one (a static trial, a
 * walk) in which the same markers are seen, carries them to the
 * laboratory: the centre by both segments (their midpoint, the SCoRE
 * estimate of the lab), an axis by each segment (its lateral and medial
 * points, in the femur for the femoral frame and in the shank for the
 * tibial one).
 *
 * Segment 1 is the proximal segment (the pelvis for the hip, the thigh
 * for the knee), segment 2 the distal one.  Positions are laboratory
 * millimetres, x[3 (k m + p) + i] for marker p of frame k; NaN marks a
 * missing marker.  Angles are radians.  Functions never print: a refusal
 * is a status and a message in a struct bp_error, which names the
 * segments and says what was measured (the range of motion, for one).
 */
#ifndef BONEPOSE_JOINTFIT_H
#define BONEPOSE_JOINTFIT_H

#include <stddef.h>

#include "bonepose/error.h"
#include "bonepose/functional.h"
#include "bonepose/geom.h"

enum bp_jfit_method {
	BP_JFIT_SPHERE = 0,  /* centre: sphere fit of segment 2's markers in
	                        segment 1 (bp_functional_sphere()) */
	BP_JFIT_SCORE,       /* centre: SCoRE (bp_functional_score()) */
	BP_JFIT_SARA         /* axis: SARA (bp_functional_sara()) */
};

/* "sphere", "score", "sara"; NULL for an unknown value. */
const char *bp_jfit_method_name(enum bp_jfit_method m);
/* The method named s: BP_OK, or BP_EINVAL (m untouched). */
int bp_jfit_method_parse(enum bp_jfit_method *m, const char *s);

/* A marker cluster's technical frame. */
struct bp_jfit_cluster {
	size_t m;          /* markers */
	double *ref;       /* m x 3, mm, lab: the markers in the reference
	                      frame; the technical frame is the laboratory
	                      frame of that instant, carried by the fit */
	size_t ref_frame;  /* that frame's index in the fit trial */
};

/*
 * The reference configuration of m markers: their positions in the first
 * of nframes frames (x, nframes x m x 3) in which all are finite.  BP_OK;
 * BP_EINVAL (m < 3, nframes 0), BP_EDEGEN (no complete frame, or markers
 * collinear or coincident there: they define no frame), BP_ENOMEM; err
 * (may be NULL) says which, naming the cluster name.  On failure c->ref is
 * NULL.  Free with bp_jfit_cluster_free().
 */
int bp_jfit_cluster_init(struct bp_jfit_cluster *c, const double *x,
                         size_t nframes, size_t m, const char *name,
                         struct bp_error *err);
void bp_jfit_cluster_free(struct bp_jfit_cluster *c);

/* The pose of the cluster's technical frame given its markers y (m x 3,
 * lab, NaN for a missing one): the SVD fit of the reference to the
 * markers seen.  BP_OK; BP_EDEGEN (fewer than 3 markers, or collinear:
 * P is NaN). */
int bp_jfit_cluster_pose(struct bp_pose *P, const struct bp_jfit_cluster *c,
                         const double *y);

/*
 * The mean, over the nframes frames of x (the cluster's markers, nframes x
 * m x 3) and p (one point, nframes x 3), of p in the cluster's technical
 * frame: where a point measured in a trial (a marker, a landmark, a
 * centre) sits in the segment.  *used (may be NULL) receives the frames
 * averaged (both the pose and p finite).  BP_OK, or BP_EDEGEN (no such
 * frame: local is NaN).
 */
int bp_jfit_local_mean(double local[3], const struct bp_jfit_cluster *c,
                       const double *x, const double *p, size_t nframes,
                       size_t *used);

struct bp_jfit_opts {
	struct bp_functional_opts f;  /* min_rom, the sphere fit's options,
	                                 SARA's max_ratio, side, right and
	                                 half_length; f.ref is set from
	                                 ref_point */
	const double *ref_point;      /* SARA: nframes x 3, mm, lab (NaN where
	                                 unknown): the point whose nearest
	                                 axis point is the centre, for example
	                                 the hip centre (the centre of the
	                                 knee is then the foot of the femur's
	                                 mechanical axis); required */
	const char *name1, *name2;    /* segment names for messages
	                                 ["segment 1", "segment 2"] */
};
/* bp_functional_opts_default(), no reference point, default names. */
void bp_jfit_opts_default(struct bp_jfit_opts *o);

/* A fitted centre or axis and its diagnostics. */
struct bp_jfit {
	enum bp_jfit_method method;
	struct bp_jfit_cluster c1, c2;  /* the two technical frames */
	double centre1[3];   /* mm, segment 1's technical frame: the centre
	                        (SARA: the axis point nearest the reference
	                        point) */
	double centre2[3];   /* the same point in segment 2's technical frame
	                        (the sphere fit: its mean over the frames) */
	double axis1[3];     /* SARA: unit axis, medial to lateral with a
	                        side, segment 1 (NaN for a centre) */
	double axis2[3];     /* SARA: the same in segment 2 */
	double lat1[3], med1[3];  /* SARA: centre1 -+ f.half_length axis1 */
	double lat2[3], med2[3];  /* SARA: the same points in segment 2 */
	double rms;          /* mm: sphere: RMS of |v - c| - r_p; SCoRE and
	                        SARA: RMS distance between the centre carried
	                        by each segment */
	double axis_rms;     /* rad: SARA's RMS angle between the axis carried
	                        by each segment; NaN otherwise */
	double ratio;        /* SARA: s6 / s5; NaN otherwise */
	double lateral_cos;  /* SARA: cosine to the lateral direction */
	struct bp_rom rom;   /* segment 2's rotation in segment 1 */
	size_t nframes;      /* frames of the trial */
	size_t nused;        /* frames in the fit (both poses known) */
};

/*
 * Fit the centre (BP_JFIT_SPHERE, BP_JFIT_SCORE) or the axis
 * (BP_JFIT_SARA) of the joint between segment 1, whose m1 markers are x1
 * (nframes x m1 x 3), and segment 2 (x2, m2 markers), over the nframes
 * frames of a trial.  The sphere fit takes segment 2's markers in
 * segment 1's technical frame.  opts NULL: defaults (not for SARA, which
 * needs a reference point).
 *
 * BP_OK, and f filled; otherwise every estimate of f is NaN, its
 * diagnostics hold what was measured (f->rom, f->nused, f->ratio) and err
 * says why, in words for the user: BP_EINVAL (fewer than 3 markers in a
 * cluster, no frames, bad options, SARA without a reference point seen
 * in a frame), BP_EDEGEN (a cluster never complete or collinear; no frame
 * with both poses; a range of motion below opts->f.min_rom: "the thigh
 * turns relative to the pelvis by 6.1 deg about its second axis of
 * motion (...): a centre needs at least 10 deg about two axes"; SARA's
 * motion not about one axis, or its axis not medio-lateral; a singular
 * fit), BP_ENOCONV (the sphere fit's bias compensation), BP_ENOMEM.
 * Free with bp_jfit_free() in either case.
 */
int bp_jfit_run(struct bp_jfit *f, enum bp_jfit_method method,
                const double *x1, size_t m1, const double *x2, size_t m2,
                size_t nframes, const struct bp_jfit_opts *opts,
                struct bp_error *err);
void bp_jfit_free(struct bp_jfit *f);

/* The estimates in one frame, in the laboratory (mm). */
struct bp_jfit_frame {
	double centre[3];  /* the mean of the centre carried by each segment
	                      seen (one alone if the other is not) */
	double lat1[3], med1[3];  /* SARA: carried by segment 1 */
	double lat2[3], med2[3];  /* SARA: carried by segment 2 */
};

/*
 * Carry the fit of f into a frame whose markers are y1 (m1 x 3) and y2
 * (m2 x 3), NaN where missing.  What a segment that cannot be posed would
 * carry is NaN.  Returns the number of segments posed (0, 1 or 2).
 */
int bp_jfit_frame(struct bp_jfit_frame *out, const struct bp_jfit *f,
                  const double *y1, const double *y2);

/*
 * Helpers for the inputs of the fits, over n frames of two points a and b
 * (n x 3 each, NaN where missing): the mean distance |b - a| (*d; *used
 * frames with both), and the mean direction of b - a (dir, unit: for the
 * subject's right, from the left to the right anterior superior iliac
 * spine).  BP_OK, or BP_EDEGEN when no frame has both (or the mean
 * direction is null); the outputs are NaN then.
 */
int bp_jfit_mean_distance(double *d, const double *a, const double *b,
                          size_t n, size_t *used);
int bp_jfit_mean_direction(double dir[3], const double *a, const double *b,
                           size_t n);

/* Point j of each of the n frames of x (n x m x 3) into p (n x 3). */
void bp_jfit_point(double *p, const double *x, size_t m, size_t j, size_t n);

/* bp_jfit_mean_distance() from point a to point b of the n frames of x
 * (n x m x 3): a leg's length from two of its markers, say.  BP_OK,
 * BP_EDEGEN (never both seen: *d NaN) or BP_ENOMEM. */
int bp_jfit_points_distance(double *d, const double *x, size_t m, size_t a,
                            size_t b, size_t n, size_t *used);

/* The centre of f (bp_jfit_frame()) in each of the n frames of x1 (n x
 * m1 x 3) and x2 (n x m2 x 3) into c (n x 3, NaN where neither segment
 * can be posed). */
void bp_jfit_centres(double *c, const struct bp_jfit *f, const double *x1,
                     const double *x2, size_t n);

/* The subject's right in the laboratory over the n frames of the pelvic
 * markers pel (n x m x 3, LASI and RASI first): the mean direction from
 * LASI to RASI, or the laboratory's +Z when m is 0 or the two are never
 * seen together.  BP_OK or BP_ENOMEM (right +Z). */
int bp_jfit_subject_right(double right[3], const double *pel, size_t m,
                          size_t n);

/* A point of segment 2 of the axis fit f (SARA) from its trajectory p (n
 * x 3) in the trial whose segment 2 markers are x2 (n x m2 x 3): its mean
 * in segment 2's technical frame (bp_jfit_local_mean()), moved medial mm
 * along -axis2 (to the medial side: the medial malleolus from the
 * lateral).  BP_OK, or BP_EDEGEN (never seen with the cluster: local
 * NaN). */
int bp_jfit_medial_point(double local[3], const struct bp_jfit *f,
                         const double *x2, const double *p, size_t n,
                         double medial);

#endif
