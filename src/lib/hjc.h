/*
 * hjc.h - the pelvic frame and the hip joint centre (HJC) predicted by
 * regression from pelvic landmarks: Harrington et al. 2007 (with and
 * without leg length), Bell et al. 1989/1990 and Davis et al. 1991.
 *
 * The pelvic frame is the ISB pelvis frame (Wu et al. 2002, J Biomech
 * 35:543-548) in bonepose's axis convention, X anterior, Y up, Z right:
 * origin O at the midpoint of the two anterior superior iliac spines (LASI,
 * RASI); Z along RASI - LASI; X perpendicular to Z in the plane of the two
 * ASIS and the posterior point S (the midpoint of the two posterior superior
 * iliac spines, or one sacral marker), pointing anterior (towards O from S);
 * Y = Z x X, upwards.  Harrington et al. and Bell et al. state their
 * equations in this frame; Davis et al. use another labelling of the same
 * frame (see BP_HJC_DAVIS).
 *
 * Pelvic width PW = |RASI - LASI| and pelvic depth PD = |O - S| (the full
 * 3-D distance), both in mm.  Leg length LL is the clinical ASIS to medial
 * malleolus length (mm).  All equations give the right centre; the left
 * one is its mirror image in the pelvis's sagittal plane (z negated).
 *
 * These are population regressions: the error against imaging is
 * typically 1 to 3 cm (figures under each method).  Functional methods
 * (functional.h) do better when the hip moves enough.
 *
 * Functions return BP_OK or a status of bonepose.h, never print, and
 * leave NaN in every output on failure.
 */
#ifndef BONEPOSE_HJC_H
#define BONEPOSE_HJC_H

#include "bonepose/geom.h"

/* The pelvis built from its landmarks (laboratory frame, mm). */
struct bp_pelvis {
	struct bp_pose frame; /* pelvic frame: columns X anterior, Y up,
	                         Z right; origin O (mid-ASIS), lab, mm */
	double pw;            /* pelvic width |RASI - LASI|, mm */
	double pd;            /* pelvic depth |O - S|, mm (S: mid-PSIS or
	                         the sacral marker) */
	double post[3];       /* S in the laboratory, mm */
};

/*
 * Build the pelvic frame and PW, PD from LASI, RASI and either both
 * posterior superior iliac spines (lpsi and rpsi, sacr NULL) or one sacral
 * marker (sacr, lpsi and rpsi NULL), all laboratory positions in mm.
 * BP_EINVAL: a NULL ASIS, a NaN coordinate, or neither or both posterior
 * forms (or one PSIS alone).  BP_EDEGEN: coincident ASIS, or S on the
 * ASIS line (to within the 1e-9 of bp_frame_yz()).  On failure every field
 * is NaN.
 */
int bp_hjc_pelvis(struct bp_pelvis *pel, const double lasi[3],
                  const double rasi[3], const double lpsi[3],
                  const double rpsi[3], const double sacr[3]);

/* bp_hjc_pelvis() of m markers y (m x 3): LASI, RASI, then LPSI, RPSI (m
 * 4) or SACR (m 3); BP_EINVAL for another m. */
int bp_hjc_pelvis_markers(struct bp_pelvis *pel, const double *y, size_t m);

enum bp_hjc_method {
	/*
	 * Harrington, Zavatsky, Lawson, Yuan & Theologis 2007, J Biomech
	 * 40:595-602, the single-variable equations the paper proposes
	 * (pelvic MRI of 8 adults, 14 children and 10 children with cerebral
	 * palsy; HJC from a sphere fitted to the femoral head), mm:
	 *   x = -0.24 PD - 9.9
	 *   y = -0.30 PW - 10.9
	 *   z =  0.33 PW + 7.3
	 * Published accuracy: the paper reports leave-one-out cross-
	 * validation errors of about 5 mm (x), 4 mm (y) and 3 mm (z) for its
	 * equations, and up to 31 mm for the older regressions on the same
	 * scans.  Against CT in 67 hips, Mantovani, Ng & Lamontagne 2016
	 * (Gait Posture 44:48-54) measured 12.3 +- 5.9 mm.
	 */
	BP_HJC_HARRINGTON = 0,
	/*
	 * Harrington et al. 2007, the equations with leg length (the best
	 * predictors of their regression analysis), mm:
	 *   x = -0.24 PD - 9.9
	 *   y = -0.16 PW - 0.04 LL - 7.1
	 *   z =  0.28 PD + 0.16 PW + 7.9
	 * Accuracy as BP_HJC_HARRINGTON.
	 */
	BP_HJC_HARRINGTON_LL,
	/*
	 * Bell, Brand & Pedersen 1989 (Hum Mov Sci 8:3-16) and Bell, Pedersen
	 * & Brand 1990 (J Biomech 23:617-621): the centre as fractions of PW
	 * from the mid-ASIS (radiographs of adults; "30 % distal, 14 % medial
	 * of the ASIS"), in the form that Harrington et al. 2007 and later
	 * comparisons tabulate in this frame:
	 *   x = -0.19 PW,  y = -0.30 PW,  z = 0.36 PW
	 * (z = 0.5 - 0.14 of PW from the mid-ASIS).  Bell et al. 1989 give
	 * the adult centre as 22 % of PW posterior to the ASIS; the 19 %
	 * here is the form Harrington et al. 2007 compare against and the one
	 * in common use (they differ by 7 mm for PW = 240 mm).  Published
	 * accuracy: within 3.3 cm of the true centre with 95 % certainty
	 * (1989, adults).
	 */
	BP_HJC_BELL,
	/*
	 * Davis, Ounpuu, Tyburski & Gage 1991, Hum Mov Sci 10:575-587, eqs.
	 * (4)-(7), the conventional gait model (Plug-in Gait):
	 *   C = 0.115 LL - 15.3 (mm),  theta = 28.4 deg,  beta = 18 deg,
	 *   X_D = C cos(theta) sin(beta) - (x_dis + r) cos(beta)
	 *   Y_D = S (C sin(theta) - PW / 2),  S = +1 right, -1 left
	 *   Z_D = -C cos(theta) cos(beta) - (x_dis + r) sin(beta)
	 * with r the marker radius and x_dis the antero-posterior ASIS to
	 * hip-centre distance in the pelvis's sagittal plane, measured in the
	 * clinical examination or, when not measured, the Plug-in Gait
	 * regression x_dis = 0.1288 LL - 48.56 (mm).  Davis's frame (X_D, Y_D,
	 * Z_D) has the same origin and plane as this one but X_D anterior,
	 * Y_D from RASI towards LASI (left) and Z_D upwards, so that
	 *   x = X_D,  y = Z_D,  z = -Y_D:
	 *   x = C cos(theta) sin(beta) - (x_dis + r) cos(beta)
	 *   y = -C cos(theta) cos(beta) - (x_dis + r) sin(beta)
	 *   z = PW / 2 - C sin(theta)   (right centre)
	 * The paper reports no accuracy of its own; against imaging the
	 * centre is typically 2 to 3 cm off: 25.0 +- 6.7 mm against CT in 67
	 * hips (Mantovani et al. 2016), up to 31 mm against MRI (Harrington et
	 * al. 2007).  Implementations round the angles differently (theta
	 * 0.496 or 0.5 rad, beta 0.314 rad): bp_hjc_params.theta and .beta.
	 */
	BP_HJC_DAVIS
};

/* Subject measurements and constants of the regressions. */
struct bp_hjc_params {
	double leg_length;    /* LL, ASIS to medial malleolus, mm (Harrington
	                         with leg length, Davis) */
	double marker_radius; /* r, mm (Davis): the ASIS markers' radius */
	double x_dis;         /* mm (Davis); NaN: 0.1288 LL - 48.56 */
	double theta, beta;   /* rad (Davis): 28.4 and 18 deg by default */
};

/* All NaN except theta = 28.4 deg and beta = 18 deg (in radians). */
void bp_hjc_params_default(struct bp_hjc_params *p);

/*
 * The right hip joint centre in the pelvic frame (mm) by method m from
 * pw and pd (mm; pd is read by the Harrington methods only) and p (may be
 * NULL for the methods that need no parameter: Harrington without leg
 * length, Bell).  The left centre is (x, y, -z).  BP_EINVAL: an unknown
 * method, pw (or a pd that is read) not finite and positive, or a
 * parameter the method needs that is missing: LL not finite and positive,
 * r not finite and >= 0, a non-finite x_dis, theta or beta (Davis).
 */
int bp_hjc_local(double right[3], enum bp_hjc_method m, double pw,
                 double pd, const struct bp_hjc_params *p);

/*
 * Both hip joint centres in the laboratory (mm): bp_hjc_local() mapped
 * through pel->frame, the left one mirrored in z.  Status as
 * bp_hjc_local(); BP_EINVAL also for a pelvis whose frame is NaN.
 */
int bp_hjc_regress(double right[3], double left[3],
                   const struct bp_pelvis *pel, enum bp_hjc_method m,
                   const struct bp_hjc_params *p);

/*
 * Both centres of one frame from its pelvic markers y (m x 3,
 * bp_hjc_pelvis_markers()): the right by p[0]'s parameters, the left by
 * p[1]'s (each leg its own length); pw, unless NaN, replaces the markers'
 * pelvic width (a width measured on the subject, as the conventional
 * gait model's InterAsisDistance).  NaN where the pelvis cannot be built
 * or a side cannot be regressed.  Returns bp_hjc_pelvis_markers()'s
 * status.
 */
int bp_hjc_regress_markers(double right[3], double left[3], const double *y,
                           size_t m, double pw, enum bp_hjc_method method,
                           const struct bp_hjc_params p[2]);

/*
 * How far centres c (n x 3, lab, mm; NaN where unknown) of one side
 * (BP_RIGHT, BP_LEFT) lie from the regression of Harrington et al. 2007
 * on the pelvic markers pel (n x m x 3, bp_hjc_pelvis_markers()): the
 * mean distance over the frames with both, NaN when none has.  A
 * functional centre far from it (the regressions err by 1 to 3 cm) was
 * fitted on a motion that does not define it.
 */
double bp_hjc_regression_gap(const double *pel, size_t m, const double *c,
                             size_t n, int side);

/* The method's name ("harrington", "harrington-ll", "bell", "davis"), or
 * NULL for an unknown value. */
const char *bp_hjc_method_name(enum bp_hjc_method m);

/* The method named s (as bp_hjc_method_name()); BP_OK or BP_EINVAL (m
 * untouched). */
int bp_hjc_method_parse(enum bp_hjc_method *m, const char *s);

#endif
