/*
 * stats.h - running error statistics, mergeable exactly.
 *
 * An accumulator holds the count, mean and sum of squared deviations
 * (Welford), the sum of squares and the largest magnitude.  Two
 * accumulators merge with Chan et al.'s pairwise formula, so statistics
 * computed in pieces pool to those of the whole up to rounding.
 */
#ifndef BONEPOSE_STATS_H
#define BONEPOSE_STATS_H

struct bp_acc {
	unsigned long n;       /* values added (NaN not counted) */
	unsigned long nan;     /* NaN values seen and skipped */
	double mean;           /* running mean */
	double m2;             /* sum of squared deviations from the mean */
	double sumsq;          /* sum of squares */
	double maxabs;         /* largest |value| */
};

void bp_acc_init(struct bp_acc *a);
void bp_acc_add(struct bp_acc *a, double x);
void bp_acc_merge(struct bp_acc *a, const struct bp_acc *b);
double bp_acc_mean(const struct bp_acc *a);   /* NaN if empty */
/* Standard deviation with divisor n - 1 (NaN below two values). */
double bp_acc_sd(const struct bp_acc *a);
double bp_acc_rms(const struct bp_acc *a);    /* NaN if empty */
double bp_acc_maxabs(const struct bp_acc *a); /* NaN if empty */

/* Half-width of the two-sided 95 % Student t interval of a mean from n
 * values with standard deviation sd (NaN below two values). */
double bp_ci95_halfwidth(double sd, unsigned long n);

/* An angle in degrees wrapped into [-180, 180). */
double bp_wrap_deg(double a);

#endif
