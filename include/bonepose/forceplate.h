/*
 * forceplate.h - the force platforms of a C3D file (FORCE_PLATFORM group)
 * and the ground reaction each one measures.
 *
 * A platform is described by its type, its analog channels, the corners
 * of its surface and an origin (and, for type 4, a calibration matrix):
 *
 *   type 1: Fx, Fy, Fz, the centre of pressure Px, Py and the free
 *           moment Tz, in the platform's axes;
 *   type 2: Fx, Fy, Fz, Mx, My, Mz about the transducer's origin (AMTI,
 *           Bertec);
 *   type 3: eight forces of four sensors, fx12, fx34, fy14, fy23, fz1,
 *           fz2, fz3, fz4 (Kistler), the sensors at (+-a, +-b) of the
 *           platform's centre, ORIGIN being (a, b, az0);
 *   type 4: as type 2 after the 6 x 6 matrix FORCE_PLATFORM:CAL_MATRIX:
 *           [F; M] = CAL x channels.
 *
 * The platform's axes come from its corners c1..c4 (FORCE_PLATFORM:
 * CORNERS, the laboratory's axes and the points' units): x along c1 - c2,
 * z along x x (c1 - c4) (into the floor for the usual numbering, corner 1
 * at +x +y), y = z x x; the centre of the surface is the mean of the
 * corners.  ORIGIN is the centre of the surface seen from the transducer's
 * origin, in the platform's axes: its z is negative (the surface above
 * the origin, z pointing down); a file that gives the opposite vector (z
 * positive) is read as its negative, as the de facto readers do.
 *
 * The channels hold, by the format's convention, the reaction of the
 * platform on what stands on it, in the platform's axes.  From the force F
 * and the moment M about the centre of the surface, the centre of
 * pressure is p = (-My / Fz, Mx / Fz, 0) from that centre, and the free
 * moment about it T = M + F x p = (0, 0, Mz + Fx py - Fy px): the
 * reaction's wrench reduced to a force through p and a moment about the
 * platform's normal.  Units: N for forces, mm for positions, N mm for
 * moments, whatever the file's (its channels' units say: N, kN; N mm,
 * N m; a moment channel without units is in N times the points' unit).
 */
#ifndef BONEPOSE_FORCEPLATE_H
#define BONEPOSE_FORCEPLATE_H

#include <stddef.h>

#include "bonepose/c3d.h"
#include "bonepose/error.h"
#include "bonepose/strv.h"

#pragma GCC visibility push(default)

#define BP_FP_MAXCH 8

struct bp_forceplate {
	int type;                  /* 1, 2, 3 or 4 */
	size_t nch;                /* its channels: 6, or 8 for type 3 */
	size_t channel[BP_FP_MAXCH]; /* their indices among the file's analog
	                              channels (from 0) */
	double chscale[BP_FP_MAXCH]; /* to N, mm or N mm */
	double corner[4][3];       /* mm, the file's axes */
	double centre[3];          /* the mean of the corners */
	double axis[3][3];         /* axis[j]: the platform's axis j, a unit
	                              vector in the file's axes */
	double origin[3];          /* the centre of the surface from the
	                              transducer's origin, platform axes, mm
	                              (z <= 0); type 3: a, b, az0 */
	double cal[6][6];          /* type 4: the calibration matrix */
};

/*
 * The force platforms of the file: FORCE_PLATFORM:USED of them, from
 * TYPE, CHANNEL, CORNERS, ORIGIN and CAL_MATRIX (type 4).  *fp is
 * malloc'd (the caller frees it; NULL when there are none) and *n their
 * number; what the file gets wrong that is read past (an origin of
 * positive z) is pushed on notes ("FORCE_PLATFORM: platform 2: ...").
 * Returns BP_OK (*n 0 when the file has no FORCE_PLATFORM group or none
 * used); BP_EPARSE with err "FILE: FORCE_PLATFORM...: what" for a type
 * other than 1-4, a channel that is not an analog channel, corners that
 * span no plane, a parameter too short for the platforms used, or a
 * channel of units not known; errors of bp_c3d_analog(); BP_ENOMEM.
 */
int bp_forceplates_read(struct bp_c3d *c, struct bp_forceplate **fp,
                        size_t *n, struct bp_strv *notes,
                        struct bp_error *err);

/* From one sample of every analog channel (as bp_c3d_read_analog gives
 * them, sample[channel]), the force (fm[0..2], N) and the moment about
 * the centre of the surface (fm[3..5], N mm), in the platform's axes.
 * These may be averaged over samples before bp_forceplate_reaction(). */
void bp_forceplate_wrench(const struct bp_forceplate *p,
                          const double *sample, double fm[6]);

/* The wrench at the point rate: the mean of per-sample wrenches (r
 * samples a frame, 6 values each, as bp_forceplate_wrench() gives them)
 * over one frame's length centred on the frame's time, its first sample:
 * a box of the samples within half a frame of it, the two at exactly
 * half a frame (r even) weighing one half each.  cur holds frame k's
 * wrenches, prev frame k - 1's (NULL at the first frame, where the mean
 * is over the samples there are).  A NaN among them makes the mean NaN. */
void bp_forceplate_frame_mean(const double *prev, const double *cur,
                              size_t r, double fm[6]);

/* The reaction in the file's axes from fm: the force (N), the centre of
 * pressure (mm) and the free moment (N mm, a vector along the platform's
 * normal).  The centre of pressure and the free moment are NaN when the
 * normal force |Fz| is below fz_min N (no foot on the platform); a value
 * that is not finite is NaN. */
void bp_forceplate_reaction(const struct bp_forceplate *p,
                            const double fm[6], double fz_min,
                            double force[3], double cop[3],
                            double moment[3]);

#pragma GCC visibility pop

#endif
