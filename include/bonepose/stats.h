/*
 * stats.h - running error statistics, mergeable exactly; summaries over
 * realisations (two levels, quantiles) and intervals of proportions.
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

#include <stddef.h>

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

/*
 * Summaries over realisations: a Monte Carlo study of two levels,
 * artifact realisations and the noise trials within each.  A group holds
 * the values of one realisation (Welford; NaN skipped).
 */
struct bp_group {
	unsigned long n;   /* values added */
	double mean;       /* their mean */
	double m2;         /* the sum of their squared deviations */
};

void bp_group_init(struct bp_group *g);
void bp_group_add(struct bp_group *g, double x);

/* The two-level summary of groups (realisations) of values (trials). */
struct bp_twolevel {
	unsigned long groups;  /* groups with at least one value */
	unsigned long values;  /* the values in them */
	double mean;           /* the mean of the group means */
	/* The 95 % Student t interval of that mean from the spread of the
	 * group means (R - 1 degrees of freedom, R the groups): the
	 * between-realisation variance with the within one it carries, not
	 * the pooled values.  NaN below two groups. */
	double lo, hi;
	double sd_means;       /* SD of the group means (divisor R - 1) */
	/* The pooled within-group SD, sqrt(sum m2 / sum (n_g - 1)) (NaN when
	 * no group has two values), and the moment estimate of the SD of the
	 * groups' true means, sqrt(max(0, sd_means^2 - sd_within^2 mean(1 /
	 * n_g))) (one-way random effects; NaN without sd_within). */
	double sd_within, sd_between;
};

void bp_twolevel(const struct bp_group *g, size_t ng, struct bp_twolevel *out);

/* Sort x ascending with its NaNs dropped: the numbers kept, first. */
size_t bp_sort_numbers(double *x, size_t n);
/* The p quantile (0 <= p <= 1) of n sorted numbers: type 7 of Hyndman &
 * Fan (1996), R's default, x[j] + (h - j) (x[j + 1] - x[j]) with h = (n -
 * 1) p, j = floor h (0-based).  NaN for n = 0 or p outside [0, 1]. */
double bp_quantile_sorted(const double *x, size_t n, double p);

/*
 * Intervals of a proportion, k successes in n, at two-sided confidence
 * conf (0.95): Wilson's score interval (Wilson 1927; method 3 of Newcombe
 * 1998, recommended by Brown, Cai & DasGupta 2001) and the exact
 * Clopper-Pearson interval (Newcombe's method 5).  BP_OK, or BP_EINVAL
 * (n = 0, k > n, conf outside (0, 1)) with NaN bounds.
 */
int bp_wilson(unsigned long k, unsigned long n, double conf, double *lo,
              double *hi);
int bp_clopper_pearson(unsigned long k, unsigned long n, double conf,
                       double *lo, double *hi);

/*
 * Values by label, realisation and quantity, summarised over the
 * realisations (errstats --realisations).  Every value added is one trial
 * of its realisation, keyed by a number (the realisation's, or a trial's
 * own); a realisation's value is the mean of its trials'.
 */
struct bp_rsum;

struct bp_rsum *bp_rsum_new(size_t nquantities);   /* NULL: no memory */
void bp_rsum_free(struct bp_rsum *r);
/* Add one trial of (label, key): nquantities values (NaN skipped).
 * BP_OK or BP_ENOMEM. */
int bp_rsum_add(struct bp_rsum *r, const char *label, double key,
                const double *values);
size_t bp_rsum_nlabels(const struct bp_rsum *r);
const char *bp_rsum_label(const struct bp_rsum *r, size_t label);
/* The label's index, or -1. */
long bp_rsum_find(const struct bp_rsum *r, const char *label);
/* The label's realisations, in ascending key order: their number, and
 * for the j-th its key, trials and realisation value of quantity q. */
size_t bp_rsum_nreal(const struct bp_rsum *r, size_t label);
double bp_rsum_key(const struct bp_rsum *r, size_t label, size_t j);
unsigned long bp_rsum_trials(const struct bp_rsum *r, size_t label, size_t j);
double bp_rsum_value(const struct bp_rsum *r, size_t label, size_t j,
                     size_t q);

/* A quantity of a label over its realisations. */
struct bp_rsummary {
	struct bp_twolevel tl;   /* mean and its interval, the SDs */
	double q[5];             /* quantiles 0.05 0.25 0.5 0.75 0.95 */
	/* the share of realisations whose value is above 0, with its 95 %
	 * Wilson interval */
	double pos, pos_lo, pos_hi;
	/* Against a reference label, paired on the realisations' keys: the
	 * ratio reference / label of the realisations' values (above 1: the
	 * label's value is the smaller), its mean with the 95 % Student t
	 * interval over the pairs, its quantiles, and the share of pairs in
	 * which it is above 1 (the label beats the reference) with its
	 * Wilson interval.  pairs 0 (and NaN) without a reference. */
	unsigned long pairs;
	double ratio_mean, ratio_lo, ratio_hi, ratio_q[5];
	double beats, beats_lo, beats_hi;
};

/* The summary of quantity q of label (ref: the reference label, -1 for
 * none).  BP_OK or BP_ENOMEM. */
int bp_rsum_summary(const struct bp_rsum *r, size_t label, size_t q,
                    long ref, struct bp_rsummary *out);

/* An angle in degrees wrapped into [-180, 180). */
double bp_wrap_deg(double a);

#pragma GCC visibility pop

#endif
