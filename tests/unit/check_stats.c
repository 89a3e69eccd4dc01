/*
 * check_stats.c - unit tests of the summaries over realisations and the
 * intervals of proportions (stats.h): quantiles against closed forms,
 * Wilson and Clopper-Pearson intervals against the published values of
 * Newcombe (1998, Table II) and their closed forms, and the two-level
 * summary against a hand-computed case and against simulated two-level
 * data of known between- and within-realisation SDs, with the coverage of
 * its interval beside that of the interval over the pooled values; and
 * the values by label and realisation (bp_rsum) that errstats summarises.
 */
#include "bonepose/bonepose.h"

#include "testutil.h"

#include <check.h>
#include <math.h>
#include <stdlib.h>

START_TEST(test_quantile)
{
	double a[5] = {5, 1, 4, 2, 3}, b[5] = {1, 2, 3, 4, 10};
	double c[6] = {NAN, 2, NAN, -1, 7, NAN}, one = 42;
	ck_assert_uint_eq(bp_sort_numbers(a, 5), 5);
	ck_assert(a[0] == 1 && a[4] == 5);
	ck_assert_double_eq(bp_quantile_sorted(a, 5, 0.5), 3);
	ck_assert_double_eq(bp_quantile_sorted(a, 5, 0.25), 2);
	ck_assert_double_eq_tol(bp_quantile_sorted(a, 5, 0.05), 1.2, 1e-15);
	ck_assert_double_eq_tol(bp_quantile_sorted(a, 5, 0.95), 4.8, 1e-15);
	ck_assert_double_eq(bp_quantile_sorted(a, 5, 0), 1);
	ck_assert_double_eq(bp_quantile_sorted(a, 5, 1), 5);
	/* R: quantile(c(1, 2, 3, 4, 10), 0.9) is 7.6 */
	ck_assert_double_eq_tol(bp_quantile_sorted(b, 5, 0.9), 7.6, 1e-14);
	ck_assert_double_eq(bp_quantile_sorted(&one, 1, 0.3), 42);
	ck_assert(isnan(bp_quantile_sorted(a, 0, 0.5)));
	ck_assert(isnan(bp_quantile_sorted(a, 5, 1.5)));
	ck_assert(isnan(bp_quantile_sorted(a, 5, NAN)));
	/* NaN dropped */
	ck_assert_uint_eq(bp_sort_numbers(c, 6), 3);
	ck_assert(c[0] == -1 && c[1] == 2 && c[2] == 7);
	ck_assert_double_eq(bp_quantile_sorted(c, 3, 0.5), 2);
}
END_TEST

static int cmp_num(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return x < y ? -1 : x > y;
}

/* bp_sort_numbers() against qsort() on every length to 300 and some
 * longer, of random values, few distinct values, sorted, reversed and
 * organ-pipe runs (its quicksort's bad cases): the same sequence, bit
 * for bit. */
START_TEST(test_sort_numbers)
{
	static double a[5000], b[5000];
	size_t lens[] = {1000, 1023, 4096, 5000}, n, i, li;
	int kind;
	unsigned long r = 12345;
	for (kind = 0; kind < 5; kind++)
		for (li = 0; li < 300 + 4; li++) {
			n = li < 300 ? li : lens[li - 300];
			for (i = 0; i < n; i++) {
				r = r * 6364136223846793005UL + 1442695040888963407UL;
				switch (kind) {
				case 0: a[i] = (double)(r >> 11) * 0x1p-53 - 0.5; break;
				case 1: a[i] = (double)((r >> 33) % 4); break;
				case 2: a[i] = (double)i; break;
				case 3: a[i] = -(double)i; break;
				default: a[i] = (double)(i < n / 2 ? i : n - i); break;
				}
				b[i] = a[i];
			}
			ck_assert_uint_eq(bp_sort_numbers(a, n), n);
			qsort(b, n, sizeof *b, cmp_num);
			for (i = 0; i < n; i++)
				ck_assert_msg(a[i] == b[i], "kind %d, n %zu, [%zu]: %g vs %g",
				              kind, n, i, a[i], b[i]);
		}
}
END_TEST

/* Newcombe RG (1998), Two-sided confidence intervals for the single
 * proportion: comparison of seven methods, Stat Med 17:857-872, Table II,
 * methods 3 (Wilson) and 5 (Clopper-Pearson), to four decimals. */
static const struct {
	unsigned long k, n;
	double wlo, whi, clo, chi;
} newcombe[] = {
	{81, 263, 0.2553, 0.3662, 0.2527, 0.3676},
	{15, 148, 0.0624, 0.1605, 0.0578, 0.1617},
	{0, 20, 0.0000, 0.1611, 0.0000, 0.1684},
	{1, 29, 0.0061, 0.1718, 0.0009, 0.1776},
};

START_TEST(test_wilson)
{
	double lo, hi, lo2, hi2, z = 1.959963984540054;
	size_t i;
	unsigned long k;
	for (i = 0; i < sizeof newcombe / sizeof newcombe[0]; i++) {
		ck_assert_int_eq(bp_wilson(newcombe[i].k, newcombe[i].n, 0.95, &lo,
		                           &hi), BP_OK);
		ck_assert_double_eq_tol(lo, newcombe[i].wlo, 5e-5);
		ck_assert_double_eq_tol(hi, newcombe[i].whi, 5e-5);
	}
	/* Closed forms: k = 0 gives [0, z^2 / (n + z^2)]; n - k mirrors k. */
	bp_wilson(0, 385, 0.95, &lo, &hi);
	ck_assert_double_eq(lo, 0);
	ck_assert_double_eq_tol(hi, z * z / (385 + z * z), 1e-14);
	for (k = 0; k <= 30; k++) {
		bp_wilson(k, 30, 0.9, &lo, &hi);
		bp_wilson(30 - k, 30, 0.9, &lo2, &hi2);
		ck_assert_double_eq_tol(lo, 1 - hi2, 1e-14);
		ck_assert_double_eq_tol(hi, 1 - lo2, 1e-14);
		ck_assert(lo <= k / 30.0 && k / 30.0 <= hi);
	}
	/* The study's full run: 385 realisations keep p = 0.5 within 0.05. */
	bp_wilson(192, 385, 0.95, &lo, &hi);
	ck_assert_double_lt(hi - lo, 0.1);
	bp_wilson(192, 380, 0.95, &lo, &hi);
	ck_assert_double_gt(hi - lo, 0.1);
	ck_assert_int_eq(bp_wilson(3, 2, 0.95, &lo, &hi), BP_EINVAL);
	ck_assert(isnan(lo) && isnan(hi));
	ck_assert_int_eq(bp_wilson(0, 0, 0.95, &lo, &hi), BP_EINVAL);
	ck_assert_int_eq(bp_wilson(1, 2, 1, &lo, &hi), BP_EINVAL);
}
END_TEST

START_TEST(test_clopper_pearson)
{
	double lo, hi;
	size_t i;
	for (i = 0; i < sizeof newcombe / sizeof newcombe[0]; i++) {
		ck_assert_int_eq(bp_clopper_pearson(newcombe[i].k, newcombe[i].n,
		                                    0.95, &lo, &hi), BP_OK);
		ck_assert_double_eq_tol(lo, newcombe[i].clo, 5e-5);
		ck_assert_double_eq_tol(hi, newcombe[i].chi, 5e-5);
	}
	/* Closed forms at the ends: k = 0, hi = 1 - (a/2)^(1/n); k = n, lo =
	 * (a/2)^(1/n); k = 1, lo = 1 - (1 - a/2)^(1/n). */
	bp_clopper_pearson(0, 50, 0.9, &lo, &hi);
	ck_assert_double_eq(lo, 0);
	ck_assert_double_eq_tol(hi, 1 - pow(0.05, 1 / 50.0), 1e-12);
	bp_clopper_pearson(50, 50, 0.9, &lo, &hi);
	ck_assert_double_eq_tol(lo, pow(0.05, 1 / 50.0), 1e-12);
	ck_assert_double_eq(hi, 1);
	bp_clopper_pearson(1, 50, 0.9, &lo, &hi);
	ck_assert_double_eq_tol(lo, 1 - pow(0.95, 1 / 50.0), 1e-12);
	ck_assert_int_eq(bp_clopper_pearson(5, 4, 0.95, &lo, &hi), BP_EINVAL);
}
END_TEST

/* By hand: groups {1, 3}, {5, 7}, {9, 11}: means 2, 6, 10 (SD 4), within
 * variance 2 (three groups of m2 = 2, one degree of freedom each),
 * between 16 - 2 / 2 = 15; the interval t(0.975, 2) 4 / sqrt 3. */
START_TEST(test_twolevel_hand)
{
	struct bp_group g[4];
	struct bp_twolevel t;
	double v[3][2] = {{1, 3}, {5, 7}, {9, 11}};
	int i, j;
	for (i = 0; i < 4; i++)
		bp_group_init(&g[i]);
	for (i = 0; i < 3; i++)
		for (j = 0; j < 2; j++)
			bp_group_add(&g[i], v[i][j]);
	bp_group_add(&g[3], NAN);   /* an empty group counts for nothing */
	bp_twolevel(g, 4, &t);
	ck_assert_uint_eq(t.groups, 3);
	ck_assert_uint_eq(t.values, 6);
	ck_assert_double_eq_tol(t.mean, 6, 1e-14);
	ck_assert_double_eq_tol(t.sd_means, 4, 1e-14);
	ck_assert_double_eq_tol(t.sd_within, sqrt(2), 1e-14);
	ck_assert_double_eq_tol(t.sd_between, sqrt(15), 1e-14);
	ck_assert_double_eq_tol((t.hi - t.mean), 4.302652729749464 * 4 / sqrt(3),
	                        1e-9);
	ck_assert_double_eq_tol((t.mean - t.lo), (t.hi - t.mean), 1e-14);
	/* One value per group: no within SD; one group: no interval. */
	bp_group_init(&g[0]);
	bp_group_add(&g[0], 1);
	bp_group_init(&g[1]);
	bp_group_add(&g[1], 2);
	bp_twolevel(g, 2, &t);
	ck_assert(isnan(t.sd_within) && isnan(t.sd_between) && isfinite(t.hi));
	bp_twolevel(g, 1, &t);
	ck_assert(isnan(t.lo) && isnan(t.hi) && t.mean == 1);
}
END_TEST

/* Simulated two-level data, mean 10, between-realisation SD 3, within SD
 * 2, T = 5 trials a realisation: the SDs recovered from 4000
 * realisations; and over 2000 studies of 10 realisations, the interval
 * covers the mean 95 % of the time (within 3.5 binomial SEs), where the
 * Student t interval over the 50 pooled trials covers it far less often
 * (about 69 %: its standard error misses the between variance). */
START_TEST(test_twolevel_simulated)
{
	enum { T = 5, NG = 4000, NS = 2000, NR = 10 };
	struct bp_rng *rng = bp_rng_new(2022);
	struct bp_group *g = malloc(NG * sizeof *g);
	struct bp_twolevel t;
	double sb = 3, sw = 2, mu = 10;
	int i, j, s, cover = 0, cover_pooled = 0;
	ck_assert_ptr_nonnull(g);
	for (i = 0; i < NG; i++) {
		double m = mu + bp_rng_gauss(rng, sb);
		bp_group_init(&g[i]);
		for (j = 0; j < T; j++)
			bp_group_add(&g[i], m + bp_rng_gauss(rng, sw));
	}
	bp_twolevel(g, NG, &t);
	/* SEs: sw / sqrt(2 NG (T - 1)) ~ 0.011, sb about 0.036 */
	ck_assert_double_eq_tol(t.sd_within, sw, 0.05);
	ck_assert_double_eq_tol(t.sd_between, sb, 0.15);
	ck_assert_double_eq_tol(t.mean, mu, 4 * sqrt((sb * sb + sw * sw / T) / NG));
	for (s = 0; s < NS; s++) {
		struct bp_acc all;
		double hw;
		bp_acc_init(&all);
		for (i = 0; i < NR; i++) {
			double m = mu + bp_rng_gauss(rng, sb);
			bp_group_init(&g[i]);
			for (j = 0; j < T; j++) {
				double x = m + bp_rng_gauss(rng, sw);
				bp_group_add(&g[i], x);
				bp_acc_add(&all, x);
			}
		}
		bp_twolevel(g, NR, &t);
		cover += t.lo <= mu && mu <= t.hi;
		hw = bp_ci95_halfwidth(bp_acc_sd(&all), all.n);
		cover_pooled += fabs(bp_acc_mean(&all) - mu) <= hw;
	}
	ck_assert_double_eq_tol(cover / (double)NS, 0.95,
	                        3.5 * sqrt(0.95 * 0.05 / NS));
	ck_assert_double_lt(cover_pooled / (double)NS, 0.8);
	free(g);
	bp_rng_free(rng);
}
END_TEST

/* Values by label and realisation: keys in any order come out ascending,
 * a realisation's value is the mean of its trials; the summary's mean,
 * interval and quantiles are those of the realisation values; the ratio
 * against a reference pairs realisations by key (unpaired ones left
 * out) and counts those in which the label is below it. */
START_TEST(test_rsum)
{
	struct bp_rsum *r = bp_rsum_new(2);
	struct bp_rsummary s;
	double v[2];
	/* label "x/row": realisations 2, 0, 1 (trials 1 + 3, 2 + 4, 5 + 7),
	 * quantity 1 = -quantity 0; "x/ref": realisations 0, 1, 3 of 6, 6, 1 */
	static const double rows[][3] = {{2, 1, 0}, {0, 2, 0}, {2, 3, 0}, {1, 5, 0},
	                                 {0, 4, 0}, {1, 7, 0}};
	static const double refs[][2] = {{0, 6}, {3, 1}, {1, 6}};
	size_t i;
	ck_assert_ptr_nonnull(r);
	for (i = 0; i < 6; i++) {
		v[0] = rows[i][1];
		v[1] = -rows[i][1];
		ck_assert_int_eq(bp_rsum_add(r, "x/row", rows[i][0], v), BP_OK);
	}
	for (i = 0; i < 3; i++) {
		v[0] = refs[i][1];
		v[1] = NAN;
		ck_assert_int_eq(bp_rsum_add(r, "x/ref", refs[i][0], v), BP_OK);
	}
	ck_assert_uint_eq(bp_rsum_nlabels(r), 2);
	ck_assert_int_eq(bp_rsum_find(r, "x/ref"), 1);
	ck_assert_int_eq(bp_rsum_find(r, "y"), -1);
	ck_assert_str_eq(bp_rsum_label(r, 0), "x/row");
	ck_assert_uint_eq(bp_rsum_nreal(r, 0), 3);
	for (i = 0; i < 3; i++) {
		ck_assert_double_eq(bp_rsum_key(r, 0, i), (double)i);
		ck_assert_uint_eq(bp_rsum_trials(r, 0, i), 2);
	}
	ck_assert_double_eq(bp_rsum_value(r, 0, 0, 0), 3);
	ck_assert_double_eq(bp_rsum_value(r, 0, 1, 0), 6);
	ck_assert_double_eq(bp_rsum_value(r, 0, 2, 0), 2);
	ck_assert(isnan(bp_rsum_value(r, 1, 0, 1)));
	ck_assert_int_eq(bp_rsum_summary(r, 0, 0, 1, &s), BP_OK);
	/* values 3, 6, 2: mean 11/3, the two-level summary of the three
	 * realisations (within: pairs 2,4 / 5,7 / 1,3, m2 2 each) */
	ck_assert_uint_eq(s.tl.groups, 3);
	ck_assert_uint_eq(s.tl.values, 6);
	ck_assert_double_eq_tol(s.tl.mean, 11.0 / 3, 1e-14);
	ck_assert_double_eq_tol(s.tl.sd_within, sqrt(2), 1e-14);
	ck_assert_double_eq_tol(s.q[2], 3, 1e-14);
	ck_assert_double_eq_tol(s.q[0], 2.1, 1e-14);
	ck_assert_double_eq_tol(s.q[4], 5.7, 1e-14);
	ck_assert_double_eq(s.pos, 1);
	/* pairs: realisations 0 (6 / 3 = 2) and 1 (6 / 6 = 1); 1 beats it
	 * not, 0 does: one of two */
	ck_assert_uint_eq(s.pairs, 2);
	ck_assert_double_eq_tol(s.ratio_mean, 1.5, 1e-14);
	ck_assert_double_eq_tol(s.ratio_q[2], 1.5, 1e-14);
	ck_assert_double_eq(s.beats, 0.5);
	{
		double lo, hi;
		bp_wilson(1, 2, 0.95, &lo, &hi);
		ck_assert(s.beats_lo == lo && s.beats_hi == hi);
	}
	/* the negated quantity: no realisation above 0; no reference */
	ck_assert_int_eq(bp_rsum_summary(r, 0, 1, -1, &s), BP_OK);
	ck_assert_double_eq(s.pos, 0);
	ck_assert_double_eq(s.pos_lo, 0);
	ck_assert_uint_eq(s.pairs, 0);
	ck_assert(isnan(s.ratio_mean) && isnan(s.beats));
	/* a quantity without any value */
	ck_assert_int_eq(bp_rsum_summary(r, 1, 1, -1, &s), BP_OK);
	ck_assert_uint_eq(s.tl.groups, 0);
	ck_assert(isnan(s.tl.mean) && isnan(s.q[2]) && isnan(s.pos));
	bp_rsum_free(r);
}
END_TEST

static Suite *suite(void)
{
	Suite *s = suite_create("stats");
	TCase *tc = tcase_create("core");
	tcase_add_test(tc, test_quantile);
	tcase_add_test(tc, test_sort_numbers);
	tcase_add_test(tc, test_wilson);
	tcase_add_test(tc, test_clopper_pearson);
	tcase_add_test(tc, test_twolevel_hand);
	tcase_add_test(tc, test_twolevel_simulated);
	tcase_add_test(tc, test_rsum);
	suite_add_tcase(s, tc);
	return s;
}

int main(void)
{
	return tu_run(suite());
}
