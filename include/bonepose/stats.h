/*
 * stats.h - running error statistics, mergeable exactly.
 *
 * An accumulator holds the count, mean and sum of squared deviations
 * (Welford), the sum of squares and the largest magnitude.  Two
 * accumulators merge with Chan et al.'s pairwise formula, so statistics
 * computed in pieces pool to those of the whole up to rounding.
 *
 * The two sums of squares are also kept divided by the square of the
 * largest magnitude (the scaling of LAPACK's dnrm2), for when the plain
 * ones overflow: values up to about 1e307 give a finite SD and RMS (an
 * error of 1e300 has an RMS near 1e300, not Inf or NaN), and values whose
 * squares stay finite give the same bits as without the scaling.
 */
#ifndef BONEPOSE_STATS_H
#define BONEPOSE_STATS_H

#pragma GCC visibility push(default)

struct bp_acc {
	unsigned long n;       /* values added (NaN not counted) */
	unsigned long nan;     /* NaN values seen and skipped */
	double mean;           /* running mean */
	double m2;             /* sum of squared deviations from the mean */
	double sumsq;          /* sum of squares */
	double maxabs;         /* largest |value| */
	double m2s, sumsqs;    /* m2 and sumsq divided by maxabs^2 */
};

void bp_acc_init(struct bp_acc *a);
void bp_acc_add(struct bp_acc *a, double x);
void bp_acc_merge(struct bp_acc *a, const struct bp_acc *b);
double bp_acc_mean(const struct bp_acc *a);   /* NaN if empty */
/* Standard deviation with divisor n - 1 (NaN below two values).  SD and
 * RMS are finite whenever the values are (up to about 1e307); beyond, or
 * for an Inf added, they are NaN, never Inf. */
double bp_acc_sd(const struct bp_acc *a);
double bp_acc_rms(const struct bp_acc *a);    /* NaN if empty */
double bp_acc_maxabs(const struct bp_acc *a); /* NaN if empty */

/* Half-width of the two-sided 95 % Student t interval of a mean from n
 * values with standard deviation sd (NaN below two values). */
double bp_ci95_halfwidth(double sd, unsigned long n);

/* An angle in degrees wrapped into [-180, 180). */
double bp_wrap_deg(double a);

#pragma GCC visibility pop

#endif
