/*
 * check_sta.c - unit tests of the soft tissue artifact module (sta.h):
 * table loading (the shipped Table 2 and malformed files), the exactness
 * of the unit-SD waveforms (shaped or not), the population of
 * realisations against Table 2, the weights, the markers' variances and
 * weights from a table, the hip driver, and the landmark mislocation
 * with its effect on the Grood & Suntay angles (closed forms of a hinge
 * knee seen through a femoral frame turned about its long axis).
 */
#include "bonepose/bonepose.h"
#include "bonepose/sta.h"

#include "testutil.h"

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define PI 3.14159265358979323846
#define D (PI / 180)

static const char *tmpwrite(const char *text)
{
	static char path[64];
	FILE *f;
	int fd;
	snprintf(path, sizeof path, "/tmp/check_sta_XXXXXX");
	fd = mkstemp(path);
	ck_assert_int_ge(fd, 0);
	f = fdopen(fd, "wb");
	ck_assert_ptr_nonnull(f);
	fputs(text, f);
	fclose(f);
	return path;
}

START_TEST(test_table2)
{
	struct bp_sta_table t;
	struct bp_error e;
	char path[1024];
	const char *src = getenv("BP_SRC");
	long i;
	snprintf(path, sizeof path, "%s/data/stagen-table2.tsv", src ? src : ".");
	ck_assert_int_eq(bp_sta_table_load(&t, path, &e), BP_OK);
	ck_assert_uint_eq(t.n, 12);
	ck_assert_int_eq(t.side, BP_RIGHT);
	i = bp_sta_table_find(&t, "ATH2");
	ck_assert_int_eq(i, 1);
	ck_assert_double_eq(t.m[i].mean[0], -7.7);
	ck_assert_double_eq(t.m[i].sd[0], 7.3);    /* the doubtful "(73)" */
	i = bp_sta_table_find(&t, "LTH3");
	ck_assert_double_eq(t.m[i].mean[1], 4.0);  /* the lost mean */
	ck_assert_double_eq(t.m[i].sd[1], 1.2);
	i = bp_sta_table_find(&t, "PTH4");
	ck_assert_double_eq(t.m[i].mean[2], -2.7);
	ck_assert_double_eq(t.m[i].sd[2], 2.5);
	ck_assert_int_eq(bp_sta_table_find(&t, "FH"), -1);
	bp_sta_table_free(&t);
}
END_TEST

START_TEST(test_table_bad)
{
	struct bp_sta_table t;
	struct bp_error e;
	const char *hdr = "# bonepose artifacts-table 1\n"
	                  "marker\tx.mean\tx.sd\ty.mean\ty.sd\tz.mean\tz.sd\n";
	char buf[512];
	snprintf(buf, sizeof buf, "%sA\t1\t1\t1\t1\t1\t1\nA\t1\t1\t1\t1\t1\t1\n"
	         "# end 2\n", hdr);
	ck_assert_int_eq(bp_sta_table_load(&t, tmpwrite(buf), &e), BP_EPARSE);
	ck_assert_int_eq(e.line, 4);
	ck_assert_ptr_nonnull(strstr(e.msg, "twice"));
	snprintf(buf, sizeof buf, "%sA\t1\tNaN\t1\t1\t1\t1\n# end 1\n", hdr);
	ck_assert_int_eq(bp_sta_table_load(&t, tmpwrite(buf), &e), BP_EPARSE);
	ck_assert_int_eq(e.line, 3);
	snprintf(buf, sizeof buf, "%s# end 0\n", hdr);
	ck_assert_int_eq(bp_sta_table_load(&t, tmpwrite(buf), &e), BP_EPARSE);
	ck_assert_ptr_nonnull(strstr(e.msg, "no marker"));
	ck_assert_int_eq(bp_sta_table_load(&t, tmpwrite("# bonepose markers 1\n"
	                 "frame\n# end 0\n"), &e), BP_EPARSE);
	ck_assert_ptr_nonnull(strstr(e.msg, "artifacts-table"));
	snprintf(buf, sizeof buf, "# bonepose artifacts-table 1\n# side: left\n"
	         "marker\tx.mean\tx.sd\ty.mean\ty.sd\tz.mean\tz.sd\n"
	         "A\t1\t2\t3\t4\t5\t6\n# end 1\n");
	ck_assert_int_eq(bp_sta_table_load(&t, tmpwrite(buf), &e), BP_OK);
	ck_assert_int_eq(t.side, BP_LEFT);
	ck_assert_double_eq(t.m[0].sd[2], 6);
	{
		/* A: means 1, 3, 5, SDs 2, 4, 6; B not in the table */
		static const char *const names[2] = {"B", "A"};
		double v[6];
		bp_sta_variances(&t, names, 2, 0.5, 0, 0, v);
		ck_assert(isnan(v[0]) && isnan(v[1]) && isnan(v[2]));
		ck_assert_double_eq(v[3], 0.25 + 4);
		ck_assert_double_eq(v[4], 0.25 + 16);
		ck_assert_double_eq(v[5], 0.25 + 36);
		bp_sta_variances(&t, names, 2, 0.5, 1, 1, v);
		ck_assert_double_eq(v[0], 0.25);
		ck_assert_double_eq(v[2], 0.25);
		ck_assert_double_eq(v[3], 0.25 + 4 + 1);
		ck_assert_double_eq(v[4], 0.25 + 16 + 9);
		ck_assert_double_eq(v[5], 0.25 + 36 + 25);
	}
	{
		/* The weights: the inverse variances per axis, or the inverse
		 * of their mean; B (not in the table) by the noise alone. */
		static const char *const names[2] = {"B", "A"};
		double w[2] = {-1, -1}, wc[6] = {-1, -1, -1, -1, -1, -1};
		ck_assert_int_eq(bp_sta_marker_weights(&t, names, 2, 0.5, 0, 1, w, wc),
		                 BP_OK);
		ck_assert(w[0] == 1 && w[1] == 1);
		ck_assert(wc[0] == 4 && wc[1] == 4 && wc[2] == 4);
		ck_assert_double_eq(wc[3], 1 / 4.25);
		ck_assert_double_eq(wc[5], 1 / 36.25);
		wc[0] = -1;
		ck_assert_int_eq(bp_sta_marker_weights(&t, names, 2, 0.5, 1, 0, w, wc),
		                 BP_OK);
		ck_assert_double_eq_tol(w[0], 4, 1e-15);
		ck_assert_double_eq_tol(w[1], 3 / (5.25 + 25.25 + 61.25), 1e-15);
		ck_assert(wc[0] == -1);  /* untouched */
		ck_assert_int_eq(bp_sta_marker_weights(&t, names, 2, 0.5, 0, 0, w, NULL),
		                 BP_OK);
		ck_assert_double_eq_tol(w[1], 3 / (4.25 + 16.25 + 36.25), 1e-15);
	}
	bp_sta_table_free(&t);
	/* the side by the streams' one rule, located at its line */
	snprintf(buf, sizeof buf, "# bonepose artifacts-table 1\n# source: x\n"
	         "# side: both\n%sA\t1\t2\t3\t4\t5\t6\n# end 1\n",
	         strchr(hdr, '\n') + 1);
	ck_assert_int_eq(bp_sta_table_load(&t, tmpwrite(buf), &e), BP_EPARSE);
	ck_assert_int_eq(e.line, 3);
	ck_assert_ptr_nonnull(strstr(e.msg, "'# side:' must be 'right' or "
	                             "'left', not 'both'"));
	/* a row's line after a row of another fault: the first is told */
	snprintf(buf, sizeof buf, "%sA\t1\t1\t1\t1\t1\t1\n"
	         "B\t1\t-1\t1\t1\t1\t1\nA\t1\t1\t1\t1\t1\t1\n# end 3\n",
	         hdr);
	ck_assert_int_eq(bp_sta_table_load(&t, tmpwrite(buf), &e), BP_EPARSE);
	ck_assert_int_eq(e.line, 4);
	ck_assert_ptr_nonnull(strstr(e.msg, "marker 'B': x.mean and x.sd"));
	ck_assert_int_ne(bp_sta_table_load(&t, "/nonexistent/x.tsv", &e), BP_OK);
}
END_TEST

/* 200 frames of correlated knee and hip drivers, and their statistics. */
static void drivers(struct bp_sta_stats *st, double k[200], double h[200])
{
	int i;
	bp_sta_stats_init(st);
	for (i = 0; i < 200; i++) {
		double t = i / 200.0;
		k[i] = 30 - 25 * cos(2 * PI * t) + 5 * sin(6 * PI * t);
		h[i] = 10 + 25 * cos(2 * PI * t + 0.8);  /* correlated with k */
		bp_sta_stats_add(st, k[i], h[i]);
	}
}

/* Mean and SD (n - 1) of m + s z over a set of correlated drivers. */
START_TEST(test_wave_exact)
{
	struct bp_sta_stats st;
	struct bp_sta_wave w;
	struct bp_rng *rng = bp_rng_new(3);
	double k[200], h[200];
	int i, c;
	drivers(&st, k, h);
	for (c = 0; c < 50; c++) {
		double wk, wh, s1 = 0, s2 = 0, mu, sd;
		bp_sta_weights(&wk, &wh, BP_STA_MIX, BP_STA_MARKER, 0.5, rng);
		ck_assert_double_eq_tol(wk * wk + wh * wh, 1, 1e-12);
		ck_assert_int_eq(bp_sta_wave_make(&w, &st, wk, wh), BP_OK);
		for (i = 0; i < 200; i++) {
			double a = -3.7 + 2.2 * bp_sta_wave_eval(&w, k[i], h[i]);
			s1 += a;
		}
		mu = s1 / 200;
		for (i = 0; i < 200; i++) {
			double a = -3.7 + 2.2 * bp_sta_wave_eval(&w, k[i], h[i]);
			s2 += (a - mu) * (a - mu);
		}
		sd = sqrt(s2 / 199);
		ck_assert_double_eq_tol(mu, -3.7, 1e-12);
		ck_assert_double_eq_tol(sd, 2.2, 1e-12);
	}
	/* Knee only: z is the standardised knee flexion (hip ignored, even
	 * NaN). */
	ck_assert_int_eq(bp_sta_wave_make(&w, &st, 1, 0), BP_OK);
	ck_assert_double_eq_tol(bp_sta_wave_eval(&w, st.mk, NAN), 0, 1e-15);
	/* A constant driver has no unit-SD waveform. */
	bp_sta_stats_init(&st);
	for (i = 0; i < 10; i++)
		bp_sta_stats_add(&st, 12, i);
	ck_assert_int_eq(bp_sta_wave_make(&w, &st, 1, 0), BP_EDEGEN);
	ck_assert_int_eq(bp_sta_wave_make(&w, &st, 0, 1), BP_OK);
	/* Perfectly anticorrelated drivers cancel with equal weights. */
	bp_sta_stats_init(&st);
	for (i = 0; i < 10; i++)
		bp_sta_stats_add(&st, i, -2.0 * i);
	ck_assert_int_eq(bp_sta_wave_make(&w, &st, 1, 1), BP_EDEGEN);
	bp_sta_stats_init(&st);
	bp_sta_stats_add(&st, 1, 1);
	ck_assert_int_eq(bp_sta_wave_make(&w, &st, 1, 0), BP_EDEGEN);
	bp_rng_free(rng);
}
END_TEST

/* The shaped waveforms: mean 0 and SD 1 exactly over the frames for any
 * weights and shape; shape 0 is the unshaped waveform bit for bit; a
 * shape makes the waveform a non-linear function of the drivers. */
START_TEST(test_wave_shaped)
{
	struct bp_sta_stats st;
	struct bp_sta_wave w, w0;
	struct bp_rng *rng = bp_rng_new(7);
	double k[200], h[200];
	int i, c;
	drivers(&st, k, h);
	for (c = 0; c < 50; c++) {
		double wk, wh, beta = c == 0 ? 0 : bp_rng_gauss(rng, 0.5);
		double s1 = 0, s2 = 0, sl = 0, sll = 0, szl = 0, mu, sd, r;
		bp_sta_weights(&wk, &wh, BP_STA_MIX, BP_STA_MARKER, 0.5, rng);
		ck_assert_int_eq(bp_sta_wave_shaped(&w, &st, wk, wh, beta), BP_OK);
		ck_assert_int_eq(bp_sta_wave_make(&w0, &st, wk, wh), BP_OK);
		if (c == 0)
			ck_assert(memcmp(&w, &w0, sizeof w) == 0);
		for (i = 0; i < 200; i++)
			s1 += bp_sta_wave_eval(&w, k[i], h[i]);
		mu = s1 / 200;
		for (i = 0; i < 200; i++) {
			double z = bp_sta_wave_eval(&w, k[i], h[i]);
			double l = bp_sta_wave_eval(&w0, k[i], h[i]);
			s2 += (z - mu) * (z - mu);
			sl += l;
			sll += l * l;
			szl += z * l;
		}
		sd = sqrt(s2 / 199);
		ck_assert_double_eq_tol(mu, 0, 1e-12);
		ck_assert_double_eq_tol(sd, 1, 1e-12);
		/* the correlation with the unshaped waveform: 1 for beta 0,
		 * below for a shape of some size */
		r = (szl - s1 * sl / 200) /
		    sqrt(s2 * (sll - sl * sl / 200));
		if (c == 0)
			ck_assert_double_eq_tol(r, 1, 1e-12);
		else if (fabs(beta) > 0.2)
			ck_assert_double_lt(r, 0.999);
	}
	/* The knee alone with the hip NaN (a model without it). */
	ck_assert_int_eq(bp_sta_wave_shaped(&w, &st, 1, 0, 0.4), BP_OK);
	ck_assert(isfinite(bp_sta_wave_eval(&w, 20, NAN)));
	bp_rng_free(rng);
}
END_TEST

/* The population over many realisations of Table 2: the mean of every
 * coordinate's mean and SD is the table's within 4.5 standard errors of
 * the Monte Carlo; no spread gives the table exactly; shared drivers give
 * every coordinate the same waveform, marker drivers not; a spread set to
 * 0 changes no other draw. */
START_TEST(test_realise)
{
	enum { NR = 20000 };
	struct bp_sta_table t;
	struct bp_error e;
	struct bp_sta_spread sp = {BP_STA_SPREAD_SUBJECT, BP_STA_SPREAD_COORD,
	                           BP_STA_SPREAD_OFFSET, BP_STA_SPREAD_SHAPE};
	struct bp_sta_spread none = {0, 0, 0, 0}, noshape = sp;
	struct bp_rng *rng = bp_rng_new(11), *rng2 = bp_rng_new(11);
	struct bp_sta_coord *c, *c2;
	double *sm, *smm, *ss, *sss;
	char path[1024];
	const char *src = getenv("BP_SRC");
	size_t q, nq, r;
	snprintf(path, sizeof path, "%s/data/stagen-table2.tsv", src ? src : ".");
	ck_assert_int_eq(bp_sta_table_load(&t, path, &e), BP_OK);
	nq = 3 * t.n;
	c = malloc(nq * sizeof *c);
	c2 = malloc(nq * sizeof *c2);
	sm = calloc(nq, sizeof *sm);
	smm = calloc(nq, sizeof *smm);
	ss = calloc(nq, sizeof *ss);
	sss = calloc(nq, sizeof *sss);
	ck_assert(c && c2 && sm && smm && ss && sss);
	for (r = 0; r < NR; r++) {
		bp_sta_realise(c, &t, BP_STA_MIX, BP_STA_MARKER, &sp, rng);
		for (q = 0; q < nq; q++) {
			sm[q] += c[q].mean;
			smm[q] += c[q].mean * c[q].mean;
			ss[q] += c[q].sd;
			sss[q] += c[q].sd * c[q].sd;
		}
	}
	for (q = 0; q < nq; q++) {
		double m = t.m[q / 3].mean[q % 3], s = t.m[q / 3].sd[q % 3];
		double am = sm[q] / NR, as = ss[q] / NR;
		double sem = sqrt((smm[q] / NR - am * am) / (NR - 1));
		double ses = sqrt((sss[q] / NR - as * as) / (NR - 1));
		ck_assert_double_le(fabs(am - m), 4.5 * sem);
		ck_assert_double_le(fabs(as - s), 4.5 * ses);
		/* the spread is there: a realisation's SD varies by ~37 % */
		ck_assert_double_gt(ses * sqrt(NR - 1.0), 0.25 * s);
	}
	/* No spread: the table's means and SDs, random signs. */
	bp_sta_realise(c, &t, BP_STA_KNEE, BP_STA_MARKER, &none, rng);
	for (q = 0; q < nq; q++) {
		ck_assert_double_eq(c[q].mean, t.m[q / 3].mean[q % 3]);
		ck_assert_double_eq(c[q].sd, t.m[q / 3].sd[q % 3]);
		ck_assert(fabs(c[q].wk) == 1 && c[q].wh == 0 && c[q].beta == 0);
	}
	/* Shared: one waveform for all; marker: one each. */
	bp_sta_realise(c, &t, BP_STA_MIX, BP_STA_SHARED, &sp, rng);
	for (q = 1; q < nq; q++)
		ck_assert(c[q].wk == c[0].wk && c[q].wh == c[0].wh &&
		          c[q].beta == c[0].beta);
	bp_sta_realise(c, &t, BP_STA_MIX, BP_STA_MARKER, &sp, rng);
	ck_assert(c[1].wk != c[0].wk && c[1].beta != c[0].beta);
	/* The same deviates without a shape: only beta changes. */
	noshape.shape = 0;
	bp_rng_reseed(rng, 5);
	bp_rng_reseed(rng2, 5);
	bp_sta_realise(c, &t, BP_STA_MIX, BP_STA_MARKER, &sp, rng);
	bp_sta_realise(c2, &t, BP_STA_MIX, BP_STA_MARKER, &noshape, rng2);
	for (q = 0; q < nq; q++) {
		ck_assert(c[q].mean == c2[q].mean && c[q].sd == c2[q].sd);
		ck_assert(c[q].wk == c2[q].wk && c2[q].beta == 0);
	}
	free(c);
	free(c2);
	free(sm);
	free(smm);
	free(ss);
	free(sss);
	bp_rng_free(rng);
	bp_rng_free(rng2);
	bp_sta_table_free(&t);
}
END_TEST

START_TEST(test_weights)
{
	struct bp_rng *rng = bp_rng_new(5);
	double wk, wh;
	int i, pos = 0;
	bp_sta_weights(&wk, &wh, BP_STA_KNEE, BP_STA_SHARED, 0.5, rng);
	ck_assert(wk == 1 && wh == 0);
	bp_sta_weights(&wk, &wh, BP_STA_HIP, BP_STA_SHARED, 0.5, rng);
	ck_assert(wk == 0 && wh == 1);
	bp_sta_weights(&wk, &wh, BP_STA_MIX, BP_STA_SHARED, 0.3, rng);
	ck_assert(wk == 0.3 && wh == 0.7);
	for (i = 0; i < 1000; i++) {
		bp_sta_weights(&wk, &wh, BP_STA_KNEE, BP_STA_MARKER, 0.5, rng);
		ck_assert(fabs(wk) == 1 && wh == 0);
		pos += wk > 0;
	}
	ck_assert_int_gt(pos, 430);
	ck_assert_int_lt(pos, 570);
	bp_rng_free(rng);
}
END_TEST

START_TEST(test_hip)
{
	struct bp_pose P;
	double R[9];
	bp_pose_identity(&P);
	ck_assert_double_eq_tol(bp_sta_hip_flexion(&P), 0, 1e-12);
	/* Femur swung forwards by 30 deg about lab Z: knee anterior of hip. */
	bp_mat_rot_z(R, 30 * D);
	memcpy(P.R, R, sizeof R);
	ck_assert_double_eq_tol(bp_sta_hip_flexion(&P), 30, 1e-12);
	/* A rotation about the femur's own long axis changes nothing. */
	{
		double A[9], B[9];
		bp_mat_rot_y(A, 20 * D);
		bp_mat_mul(B, R, A);
		memcpy(P.R, B, sizeof B);
		ck_assert_double_eq_tol(bp_sta_hip_flexion(&P), 30, 1e-12);
	}
}
END_TEST

/* A femur in a general pose, its landmarks, and a hinged tibia. */
static void hinge(struct bp_pose *F, struct bp_pose *Tb, double fh[3],
                  double le[3], double me[3], double flex)
{
	double A[9], B[9], C[9], lfh[3] = {0, 420, 0}, lle[3] = {0, 4, 42},
	       lme[3] = {0, -4, -42}, o[3] = {100, 500, -30};
	bp_mat_rot_z(A, 25 * D);
	bp_mat_rot_x(B, -4 * D);
	bp_mat_mul(C, A, B);
	bp_mat_rot_y(A, 7 * D);
	bp_mat_mul(F->R, C, A);
	bp_vec_copy(F->o, o);
	bp_pose_apply(fh, F, lfh);
	bp_pose_apply(le, F, lle);
	bp_pose_apply(me, F, lme);
	bp_mat_rot_z(A, -flex * D);
	bp_mat_mul(Tb->R, F->R, A);
	bp_vec_copy(Tb->o, o);
	Tb->o[1] -= 10;
}

START_TEST(test_mislocate)
{
	struct bp_pose F, Tb, Fm, Fr;
	struct bp_jcs j0, j1;
	double fh[3], le[3], me[3], le0[3], Ry[9];
	double flex, deg;
	for (deg = -5; deg <= 5; deg += 10) {
		for (flex = 0; flex <= 60; flex += 15) {
			hinge(&F, &Tb, fh, le, me, flex);
			bp_vec_copy(le0, le);
			ck_assert_int_eq(bp_sta_mislocate(le, me, fh, deg, BP_RIGHT),
			                 BP_OK);
			ck_assert_double_eq_tol(bp_vec_dist(le, me), 2 * sqrt(16 + 42 * 42),
			                        1e-9);
			ck_assert_int_eq(bp_femur_frame(&Fm, fh, le, me, BP_RIGHT), BP_OK);
			/* The mislocated frame is the true one turned by deg about
			 * +Y_f (internal rotation, right leg). */
			bp_mat_rot_y(Ry, deg * D);
			bp_mat_mul(Fr.R, F.R, Ry);
			{
				int i;
				for (i = 0; i < 9; i++)
					ck_assert_double_eq_tol(Fm.R[i], Fr.R[i], 1e-12);
				for (i = 0; i < 3; i++)
					ck_assert_double_eq_tol(Fm.o[i], F.o[i], 1e-9);
			}
			ck_assert_int_eq(bp_grood_suntay(&j0, &F, &Tb, BP_RIGHT), BP_OK);
			ck_assert_int_eq(bp_grood_suntay(&j1, &Fm, &Tb, BP_RIGHT), BP_OK);
			ck_assert_double_eq_tol(j0.flexion, flex, 1e-9);
			/* Closed forms of a hinge seen through the turned frame:
			 * abduction = -asin(sin deg sin flex), tan(internal) =
			 * -tan(deg) cos(flex) (-deg at full extension), and
			 * tan(flexion') = tan(flex) cos(deg). */
			ck_assert_double_eq_tol(j1.abduction,
			                        -asin(sin(deg * D) * sin(flex * D)) / D,
			                        1e-9);
			ck_assert_double_eq_tol(j1.flexion,
			                        atan(tan(flex * D) * cos(deg * D)) / D,
			                        1e-9);
			ck_assert_double_eq_tol(j1.internal,
			                        -atan(tan(deg * D) * cos(flex * D)) / D,
			                        1e-9);
			if (flex == 0)
				ck_assert_double_eq_tol(j1.internal, -deg, 1e-9);
		}
	}
	/* Left leg: positive is internal too, i.e. about -Y_f. */
	hinge(&F, &Tb, fh, le, me, 0);
	ck_assert_int_eq(bp_sta_mislocate(le, me, fh, 5, BP_LEFT), BP_OK);
	{
		double z[3], zf[3], xf[3];
		bp_vec_sub(z, le, me);
		bp_vec_normalize(z);
		bp_mat_col(zf, F.R, 2);
		bp_mat_col(xf, F.R, 0);
		ck_assert_double_eq_tol(atan2(bp_vec_dot(z, xf), bp_vec_dot(z, zf)) / D,
		                        -5, 1e-9);
	}
	/* Degenerate and NaN input. */
	bp_vec_set(fh, 0, 0, 0);
	bp_vec_set(le, 1, 0, 0);
	bp_vec_set(me, -1, 0, 0);
	ck_assert_int_eq(bp_sta_mislocate(le, me, fh, 5, BP_RIGHT), BP_EDEGEN);
	le[0] = NAN;
	ck_assert_int_eq(bp_sta_mislocate(le, me, fh, 5, BP_RIGHT), BP_EINVAL);
}
END_TEST

static Suite *suite(void)
{
	Suite *s = suite_create("sta");
	TCase *tc = tcase_create("core");
	tcase_add_test(tc, test_table2);
	tcase_add_test(tc, test_table_bad);
	tcase_add_test(tc, test_wave_exact);
	tcase_add_test(tc, test_wave_shaped);
	tcase_add_test(tc, test_realise);
	tcase_add_test(tc, test_weights);
	tcase_add_test(tc, test_hip);
	tcase_add_test(tc, test_mislocate);
	suite_add_tcase(s, tc);
	return s;
}

int main(void)
{
	return tu_run(suite());
}
