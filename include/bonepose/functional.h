/*
 * functional.h - joint centres and axes from a movement trial: the hip
 * joint centre by a sphere fit (Gamage & Lasenby 2002 with Halvorsen's
 * 2003 bias compensation) or by SCoRE (Ehrig et al. 2006), and a hinge
 * axis, such as the knee's flexion axis, by SARA (Ehrig et al. 2007).
 *
 * Segment 1 is the proximal segment (pelvis for the hip, femur for the
 * knee), segment 2 the distal one.  Poses are struct bp_pose (geom.h),
 * p_lab = R p_local + o, one per frame, from any estimator (estimate.h); a
 * frame with a NaN in either pose is left out.  Lengths are mm, angles
 * radians.  Functions never print; on failure the estimates are NaN and
 * the diagnostics hold what was measured (in particular the range of
 * motion, so that a program can say why a trial was refused).
 *
 * Range of motion (bp_functional_rom()).  The relative orientation of
 * segment 2 in segment 1 is Q = R1^T R2.  Its mean Qm is the rotation
 * nearest the average of the Q (the chordal L2 mean), and each frame's
 * deviation is the rotation vector w = log(Q Qm^T), in segment 1's frame.
 * The principal axes of the scatter of the w are the directions of the
 * motion (for the hip: about flexion, abduction and rotation), and the
 * range about each is 2 sqrt(2) times the SD of w along it: the peak-to-
 * peak angle of a motion that swings sinusoidally about that axis (for
 * other time courses it differs: 0.82 of the peak-to-peak of a uniform
 * sweep).  Being built from variances, the ranges do not depend on how the
 * principal axes are chosen when two variances are equal (flexion and
 * abduction of the same amplitude), noise adds to them only in quadrature,
 * and they are what limits the estimates: the three smallest singular
 * values of SCoRE and SARA's matrix (over sqrt(frames)) are, to first
 * order, sqrt(r_j^2 + r_k^2) / 4 for the ranges r_j, r_k about the other
 * two axes.  A centre needs rotation about two axes (about one only, it is
 * undetermined along that axis), so the sphere fit and SCoRE refuse a
 * trial whose second range is below opts.min_rom; an axis needs motion
 * about one, so SARA tests the first range.
 *
 * Measured accuracy ("check_functional measure", tests/unit/
 * check_functional.c): 1 mm Gaussian noise on every laboratory coordinate
 * of every marker (a four-marker pelvis, the thigh and the four-marker
 * shank of data/subject-male-1.8m.tsv), poses by bp_pose_svd(), 500
 * frames, no soft tissue artifact; the hip moving in flexion and
 * abduction, each over the range given, with +-5 deg of axial rotation;
 * the knee flexing from 0 to the range given about a fixed axis.  Mean
 * (and largest) error over 20 trials; the four-marker thigh (ATH1 ATH2
 * LTH3 PTH1) gives about the same, except for the sphere fit (1.2 mm at 15
 * deg):
 *   range            15 deg        30 deg        60 deg
 *   sphere fit, mm   0.95 (2.5)    0.47 (1.2)    0.25 (0.5)
 *     without bias compensation  8.0 (9.0)  1.9 (2.5)  0.37 (0.7)
 *   SCoRE, mm        0.68 (1.2)    0.33 (0.6)    0.16 (0.3)
 *   SARA axis, deg   0.36 (0.7)    0.18 (0.35)   0.10 (0.2)
 *   SARA points, mm  3.1 (5.2)     0.9 (1.8)     0.3 (0.8)
 * (SARA points: the largest distance of the four points, 47 mm either side,
 * from the true axis.)  Errors fall as 1 / sqrt(frames) for SCoRE and SARA;
 * the sphere fit keeps a bias at small ranges, because the pelvis pose's
 * error, carried to the thigh markers, is neither isotropic nor
 * independent between markers as the compensation assumes (1.6 mm at 10
 * deg with 500 frames, 1.4 mm with 1000).  Soft tissue artifact, absent
 * here, dominates in vivo.
 */
#ifndef BONEPOSE_FUNCTIONAL_H
#define BONEPOSE_FUNCTIONAL_H

#include <stddef.h>

#include "bonepose/geom.h"

#pragma GCC visibility push(default)

/* The default smallest range of motion accepted: 10 deg (in radians). */
#define BP_FUNCTIONAL_MIN_ROM (10.0 * 3.14159265358979323846 / 180.0)
/* SARA: the default largest s6 / s5 accepted (opts.max_ratio). */
#define BP_SARA_MAX_RATIO 0.5
/* SARA: the axis must make less than 60 deg with the subject's medio-
 * lateral direction (|cos| >= 0.5) for its lateral end to be named. */
#define BP_SARA_MIN_LATERAL_COS 0.5

struct bp_functional_opts {
	double min_rom;     /* rad: smallest range of motion accepted (the
	                       second range for a centre, the first for an
	                       axis); 0 accepts any */
	/* sphere fit */
	int bias;           /* 1: Halvorsen's bias compensation; 0: none */
	double noise_sd;    /* mm: the markers' noise SD if known; NaN:
	                       estimated from the residuals */
	int maxiter;        /* bias compensation iterations, at most */
	double tol;         /* mm: converged when the centre moves less */
	/* SARA */
	double max_ratio;   /* largest s6 / s5 accepted */
	int side;           /* BP_RIGHT, BP_LEFT (anat.h): the axis points
	                       from medial to lateral; 0: no rule */
	double right[3];    /* lab direction of the subject's right */
	double ref[3];      /* mm, segment 1: the point on the axis reported
	                       is the one nearest ref */
	double half_length; /* mm: the lateral and medial points lie this far
	                       either side of that point */
};

/* min_rom BP_FUNCTIONAL_MIN_ROM, bias 1, noise_sd NaN, maxiter 100,
 * tol 1e-9 mm, max_ratio BP_SARA_MAX_RATIO, side 0, right (0, 0, 1), ref
 * (0, 0, 0), half_length 40 mm. */
void bp_functional_opts_default(struct bp_functional_opts *o);

/* Range of motion of a relative rotation (see above). */
struct bp_rom {
	double range[3];  /* rad, decreasing: 2 sqrt(2) SD of the rotation
	                     about each principal axis */
	double axis[9];   /* row-major rotation; column i is the principal
	                     axis of range[i], unit, in segment 1's frame
	                     (its sign arbitrary) */
	size_t nframes;   /* frames used */
};

/*
 * The range of motion of n relative rotations Q (n row-major 3 x 3
 * matrices, each the orientation of segment 2 in segment 1; a matrix with
 * a NaN is left out).  BP_OK; BP_EINVAL if no matrix is finite;
 * BP_EDEGEN if the rotations are spread so widely (about 90 deg and more
 * from one another in every direction) that their mean is undefined;
 * BP_ENOMEM.  On failure rom's ranges and axes are NaN.
 */
int bp_functional_rom(struct bp_rom *rom, const double *Q, size_t n);

/* ---- sphere fit ------------------------------------------------------ */

struct bp_sphere_info {
	size_t nframes;     /* frames with at least one marker */
	size_t npoints;     /* marker positions in the fit */
	double rms;         /* mm: RMS over all points of |v - c| - r_p */
	double sigma;       /* mm: noise SD used by the bias compensation
	                       (given or estimated); 0 without it */
	int iterations;     /* bias compensation iterations */
	double eig[3];      /* mm^2, increasing: eigenvalues of the (bias
	                       compensated) scatter matrix per point; the
	                       smallest is the motion's spread in its least
	                       spread direction */
	struct bp_rom rom;  /* the markers' rotation, from per-frame rigid
	                       fits (bp_pose_svd()) to the fullest frame */
};

/*
 * Centre c of the spheres on which m markers move about a common centre,
 * each on its own radius: the closed-form least-squares solution of
 * Gamage & Lasenby 2002 (J Biomech 35:87-93), minimising
 * sum_p sum_k (|v_pk - c|^2 - r_p^2)^2, which leads to
 *   sum_p C_p c = 1/2 sum_p sum_k |v_pk|^2 (v_pk - vm_p),
 * C_p = sum_k (v_pk - vm_p)(v_pk - vm_p)^T, vm_p the marker's mean.
 * That estimate is biased by marker noise (per frame, the noise adds
 * sigma^2 I to C_p / N_p and sigma^2 vm_p to the right-hand side / N_p,
 * N_p the marker's frames); with opts->bias,
 * the bias compensated estimate of Halvorsen 2003 (J Biomech 36:999-1008)
 * solves
 *   sum_p (C_p - N_p sigma^2 I) c = 1/2 sum_p sum_k |v_pk|^2 (v_pk - vm_p)
 *                                   - sigma^2 sum_p N_p vm_p,
 * with sigma^2 = sum_p sum_k (u_pk - um_p)^2 / sum_p 4 N_p um_p,
 * u_pk = |v_pk - c|^2 (his estimate from the spread of the squared
 * distances), iterated with c to a fixed point, or with sigma =
 * opts->noise_sd when that is given.  Assumptions: the markers are rigid
 * with segment 2, which turns about a point fixed in the frame of v, and
 * the noise is isotropic, independent and the same for every marker.
 *
 * v: nframes x m positions in segment 1's frame (for the hip, the thigh
 * markers in the pelvic frame), v[3 (k m + p) + i]; NaN marks a missing
 * marker.  radius (m values, may be NULL) receives each marker's radius
 * r_p = mean_k |v_pk - c| (NaN for a marker seen in fewer than 2 frames).
 * Results are in the frame of v; the fit commutes with rigid changes of
 * that frame.
 *
 * BP_EINVAL: m < 3, nframes < 1, an infinite coordinate, or bad options
 * (noise_sd negative, maxiter < 1, tol not positive).  BP_EDEGEN: no frame
 * with 3 or more non-collinear markers (the rotation cannot be measured);
 * info->rom.range[1] below opts->min_rom; or a (compensated) scatter
 * matrix that is not positive definite (smallest eigenvalue <= 1e-12 of
 * the largest: the points do not span a sphere).  BP_ENOCONV: the bias
 * compensation did not converge in opts->maxiter.  BP_ENOMEM.  opts NULL:
 * defaults; info may be NULL.
 *
 * Measured: see the file comment (0.47 mm at a 30 deg range).
 */
int bp_functional_sphere(double c[3], double *radius, const double *v,
                         size_t nframes, size_t m,
                         const struct bp_functional_opts *opts,
                         struct bp_sphere_info *info);

/* ---- SCoRE ----------------------------------------------------------- */

struct bp_score {
	double c1[3];     /* mm: the centre in segment 1's frame */
	double c2[3];     /* mm: the centre in segment 2's frame */
	double lab[3];    /* mm: mean over the frames of the two estimates'
	                     midpoint (R1 c1 + o1 + R2 c2 + o2) / 2, lab */
	double rms;       /* mm: RMS over the frames of
	                     |R1 c1 + o1 - R2 c2 - o2| */
	double sv[6];     /* singular values of the stacked [R1 -R2] over
	                     sqrt(frames), decreasing: three near sqrt(2),
	                     three set by the motion (see the file
	                     comment) */
	struct bp_rom rom;
	size_t nframes;   /* frames used */
};

/*
 * SCoRE, the symmetrical centre of rotation estimation of Ehrig, Taylor,
 * Duda & Heller 2006 ("A survey of formal methods for determining the
 * centre of rotation of ball joints", J Biomech 39:2798-2809): the points
 * c1 fixed in segment 1 and c2 fixed in segment 2 minimising
 *   sum_k |R1k c1 + o1k - R2k c2 - o2k|^2,
 * a linear least-squares problem [R1k -R2k] (c1; c2) = o2k - o1k, solved
 * here by its 6 x 6 normal equations (bp_symn_eig()).  Neither segment
 * need be at rest, and the result does not depend on the laboratory
 * frame.  Assumptions: a ball joint (the centre fixed in both segments)
 * and rigid segments.  Published accuracy (simulation, 1 mm marker noise):
 * within about 3 mm for most methods from 45 deg of spherical range of
 * motion; SCoRE the best, within about 1.2 mm at 20 deg.
 *
 * p1, p2: n poses of segments 1 and 2 (frame k in p1[k], p2[k]).  BP_OK;
 * BP_EINVAL: no frame with both poses finite; BP_EDEGEN: s->rom.range[1]
 * below opts->min_rom (no motion, a pure translation, rotation about one
 * axis only, or too little motion), or a singular normal matrix (smallest
 * eigenvalue <= 1e-12 of the largest); BP_ENOMEM.  opts NULL: defaults.
 * On failure c1, c2, lab and rms are NaN; rom, sv, nframes hold what was
 * measured.
 *
 * Measured: see the file comment (0.33 mm at a 30 deg range).
 */
int bp_functional_score(struct bp_score *s, const struct bp_pose *p1,
                        const struct bp_pose *p2, size_t n,
                        const struct bp_functional_opts *opts);

/* ---- SARA ------------------------------------------------------------ */

struct bp_sara {
	double axis1[3];  /* unit axis direction in segment 1's frame */
	double axis2[3];  /* the same axis in segment 2's frame */
	double c1[3];     /* mm: point on the axis nearest opts->ref, seg. 1 */
	double c2[3];     /* mm: the corresponding point in segment 2 */
	double lat1[3];   /* mm: c1 + h axis1 (lateral with a side), seg. 1 */
	double med1[3];   /* mm: c1 - h axis1 (medial), segment 1 */
	double lat2[3];   /* mm: c2 + h axis2, segment 2 */
	double med2[3];   /* mm: c2 - h axis2, segment 2 */
	double rms;       /* mm: RMS over the frames of
	                     |R1 c1 + o1 - R2 c2 - o2| */
	double axis_rms;  /* rad: RMS angle between R1 axis1 and R2 axis2 */
	double ratio;     /* s6 / s5, the smallest two singular values */
	double lateral_cos; /* cosine of the angle between the mean lab
	                       axis (R1 axis1) and the lateral direction
	                       (side x opts->right); NaN without a side */
	double sv[6];     /* as bp_score.sv */
	struct bp_rom rom;
	size_t nframes;
};

/*
 * SARA, the symmetrical axis of rotation approach of Ehrig, Taylor, Duda
 * & Heller 2007 ("A survey of formal methods for determining functional
 * joint axes", J Biomech 40:2150-2157): with the same stacked matrix
 * A = [R1k -R2k] as SCoRE, the axis is the right singular vector of A's
 * smallest singular value s6, (a1; a2): a1 and a2, normalised, are the
 * axis in segment 1's and segment 2's frames (R1k a1 = R2k a2 for a
 * perfect hinge), and the least-squares solutions of A (c1; c2) = o2 - o1
 * form the line x0 + t (a1; a2), x0 the minimum-norm solution.  The point
 * reported is the one whose c1 is nearest opts->ref.  With a side, axis1
 * (and axis2) are signed to point from medial to lateral: towards
 * side x opts->right in the laboratory, on average over the frames.
 * Assumptions: a hinge (the axis fixed in both segments), rigid segments.
 * Published accuracy (a simulated joint with marker errors standing for
 * skin artifact): nearly all methods within 1 mm RMS at 90 deg of motion;
 * at 5 deg about 1.2 cm for the best (a geometric axis fit, with a
 * stationary axis).
 *
 * Refused (BP_EDEGEN) when the motion cannot define one axis:
 * s->rom.range[0] below opts->min_rom (no motion, a pure translation, too
 * little motion); or s->ratio = s6 / s5 above opts->max_ratio (the
 * motion turns about a second axis nearly as much as about the first, so
 * the hinge axis cannot be told from the other: for a hinge s6 is the
 * noise and s5 about range[0] / 4); or, with a
 * side, |s->lateral_cos| below BP_SARA_MIN_LATERAL_COS (the axis is not
 * medio-lateral enough to name its lateral end).  BP_EINVAL: no frame with
 * both poses finite, a side other than BP_RIGHT, BP_LEFT or 0, a non-
 * finite ref or right (or a null right with a side), half_length not
 * finite and positive, a negative min_rom or max_ratio.  BP_ENOMEM.  opts
 * NULL: defaults.  On failure the axes and points, rms and axis_rms are
 * NaN; the rest is filled as far as measured.
 *
 * Measured: see the file comment (0.18 deg and 0.9 mm at a 30 deg range:
 * the points' error is mostly the four-marker shank's noise carried 100 to
 * 260 mm up to the knee).
 */
int bp_functional_sara(struct bp_sara *s, const struct bp_pose *p1,
                       const struct bp_pose *p2, size_t n,
                       const struct bp_functional_opts *opts);

#pragma GCC visibility pop

#endif
