/*
 * check_chainfile.c - unit tests of the knee parameters' file (chain.h:
 * bp_chain_params_begin(), _row(), _read()): a round trip through the
 * writer, the calibration's figures as written, and malformed files, each
 * refused with its status and located message; the size of a
 * calibration's standard errors (bp_chain_calib_se_size()).
 */
#include "bonepose/chain.h"
#include "bonepose/error.h"
#include "bonepose/knee.h"
#include "bonepose/stream.h"

#include "testutil.h"

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char path[64];

static const char *tmppath(void)
{
	int fd;
	snprintf(path, sizeof path, "/tmp/check_chainfile_XXXXXX");
	fd = mkstemp(path);
	ck_assert_int_ge(fd, 0);
	close(fd);
	return path;
}

static const char *tmpwrite(const char *text)
{
	FILE *f = fopen(tmppath(), "wb");
	ck_assert_ptr_nonnull(f);
	fputs(text, f);
	fclose(f);
	return path;
}

static void hinge(struct bp_knee_params *p, double k)
{
	bp_knee_params_default(p, BP_KNEE_HINGE);
	p->c[0] = 1.5 + k;
	p->c[1] = -0.666666667;  /* as many decimals as the streams */
	p->c[2] = 0.000000125 * k;
	p->u[0] = 0.6;
	p->u[1] = -0.0;
	p->u[2] = 0.8;
}

/* A calibration's figures, all distinct. */
static void calib(struct bp_chain_calib_info *c)
{
	int k;
	memset(c, 0, sizeof *c);
	for (k = 0; k < BP_KNEE_MAXTHETA; k++) {
		c->se[k] = 0.001 * (k + 1);
		c->se_noise[k] = 0.0001 * (k + 1);
	}
	c->rms0 = 2.5;
	c->rms = 1.25;
	c->nframes = 321;
	c->blocks = BP_CHAIN_BLOCKS_CYCLES;
	c->nblocks = 7;
}

START_TEST(test_round_trip)
{
	struct bp_knee_params p[3], q;
	struct bp_chain_calib_info cal;
	struct bp_chain_paramfile f;
	struct bp_writer *w;
	struct bp_reader *r;
	struct bp_error err;
	const double *v;
	size_t i, k;
	calib(&cal);
	for (i = 0; i < 3; i++)
		hinge(&p[i], (double)i);
	ck_assert_int_eq(bp_writer_open(&w, tmppath(), &err), BP_OK);
	ck_assert_int_eq(bp_chain_params_begin(w, BP_KNEE_HINGE, "test"),
	                 BP_OK);
	ck_assert_int_eq(bp_chain_params_row(w, 4, &p[0], &cal, 1), BP_OK);
	ck_assert_int_eq(bp_chain_params_row(w, 5, &p[1], &cal, 0), BP_OK);
	ck_assert_int_eq(bp_chain_params_row(w, 6, &p[2], NULL, 1), BP_OK);
	ck_assert_int_eq(bp_writer_end(w), BP_OK);
	ck_assert_int_eq(bp_writer_close(w, &err), BP_OK);

	ck_assert_int_eq(bp_chain_params_read(&f, path, BP_KNEE_HINGE, &err),
	                 BP_OK);
	ck_assert_uint_eq(f.n, 3);
	ck_assert_str_eq(f.model, "hinge");
	for (i = 0; i < 3; i++) {
		q = f.p[i];
		ck_assert_int_eq(q.model, BP_KNEE_HINGE);
		for (k = 0; k < 3; k++) {
			/* the same doubles: their decimals are printed */
			ck_assert(q.c[k] == p[i].c[k]);
			ck_assert(q.u[k] == p[i].u[k]);
		}
	}
	bp_chain_paramfile_free(&f);
	ck_assert_ptr_null(f.p);

	/* The calibration's columns: known, refused (se NaN), none. */
	ck_assert_int_eq(bp_reader_open_kind(&r, path, "kneeparams", &err),
	                 BP_OK);
	ck_assert_str_eq(bp_meta_get(bp_reader_meta(r), "provenance"), "test");
	ck_assert_uint_eq(bp_reader_ncols(r), 1 + 6 + 4 + 3 + 4 + 1);
	ck_assert_str_eq(bp_reader_colname(r, 7), "se1");
	ck_assert_str_eq(bp_reader_colname(r, 14), "se_noise1");
	ck_assert_str_eq(bp_reader_colname(r, 18), "cycles");
	ck_assert_int_eq(bp_reader_row(r), BP_OK);
	v = bp_reader_values(r);
	ck_assert(v[0] == 4 && v[8] == 0.002 && v[11] == 2.5 && v[12] == 1.25 &&
	          v[13] == 321 && v[17] == 0.0004 && v[18] == 7);
	ck_assert_int_eq(bp_reader_row(r), BP_OK);
	v = bp_reader_values(r);
	ck_assert(v[0] == 5 && isnan(v[7]) && v[11] == 2.5 && v[13] == 321 &&
	          isnan(v[14]) && isnan(v[18]));
	ck_assert_int_eq(bp_reader_row(r), BP_OK);
	v = bp_reader_values(r);
	ck_assert(v[0] == 6 && v[1] == 3.5 && isnan(v[7]) && isnan(v[11]) &&
	          isnan(v[13]) && isnan(v[18]));
	ck_assert_int_eq(bp_reader_row(r), BP_EOF);
	bp_reader_close(r);
	unlink(path);
}
END_TEST

START_TEST(test_centre)
{
	struct bp_knee_params p;
	struct bp_chain_paramfile f;
	struct bp_writer *w;
	struct bp_error err;
	struct bp_reader *r;
	bp_knee_params_default(&p, BP_KNEE_SPHERICAL);
	bp_vec_set(p.c, 3, -4, 12.5);
	ck_assert_int_eq(bp_writer_open(&w, tmppath(), &err), BP_OK);
	ck_assert_int_eq(bp_chain_params_begin(w, BP_KNEE_SPHERICAL, NULL),
	                 BP_OK);
	ck_assert_int_eq(bp_chain_params_row(w, 0, &p, NULL, 0), BP_OK);
	ck_assert_int_eq(bp_writer_end(w), BP_OK);
	ck_assert_int_eq(bp_writer_close(w, &err), BP_OK);
	ck_assert_int_eq(bp_reader_open_kind(&r, path, "kneeparams", &err),
	                 BP_OK);
	ck_assert_uint_eq(bp_reader_ncols(r), 1 + 3 + 3 + 3 + 3 + 1);
	ck_assert_ptr_null(bp_meta_get(bp_reader_meta(r), "provenance"));
	bp_reader_close(r);
	ck_assert_int_eq(bp_chain_params_read(&f, path, BP_KNEE_SPHERICAL,
	                                      &err), BP_OK);
	ck_assert_uint_eq(f.n, 1);
	ck_assert(f.p[0].c[0] == 3 && f.p[0].c[1] == -4 && f.p[0].c[2] == 12.5);
	bp_chain_paramfile_free(&f);
	/* Another model's reader refuses it, naming the file's. */
	ck_assert_int_eq(bp_chain_params_read(&f, path, BP_KNEE_HINGE, &err),
	                 BP_EINVAL);
	ck_assert_str_eq(f.model, "spherical");
	ck_assert_uint_eq(f.n, 0);
	ck_assert_ptr_nonnull(strstr(err.msg, ": the parameters are of the "
	                             "'spherical' model, not of the 'hinge' "
	                             "model"));
	bp_chain_paramfile_free(&f);
	unlink(path);
}
END_TEST

/* Read text as a hinge file: the status, and err's message after "PATH". */
static int bad(const char *text, const char *msg)
{
	struct bp_chain_paramfile f;
	struct bp_error err;
	size_t len;
	int st;
	tmpwrite(text);
	st = bp_chain_params_read(&f, path, BP_KNEE_HINGE, &err);
	len = strlen(path);
	ck_assert_int_eq(strncmp(err.msg, path, len), 0);
	ck_assert_str_eq(err.msg + len, msg);
	ck_assert_uint_eq(f.n, 0);
	ck_assert_ptr_null(f.p);
	bp_chain_paramfile_free(&f);
	unlink(path);
	return st;
}

#define HDR "# bonepose kneeparams 1\n# model: hinge\n"
#define COLS "trial\tcx\tcy\tcz\tux\tuy\tuz\n"

START_TEST(test_malformed)
{
	struct bp_chain_paramfile f;
	struct bp_error err;
	ck_assert_int_eq(bad("# bonepose pose 1\na\n1\n# end 1\n",
	                     ":1: expected a 'kneeparams' stream, got a 'pose' "
	                     "stream"), BP_EPARSE);
	ck_assert_int_eq(bad("", ": empty input: no stream"), BP_EPARSE);
	ck_assert_int_eq(bad("# bonepose kneeparams 1\n" COLS "0\t1\t2\t3\t0\t0"
	                     "\t1\n# end 1\n", ": the parameters are of the "
	                     "'(no # model:)' model, not of the 'hinge' model"),
	                 BP_EINVAL);
	ck_assert_int_eq(bad(HDR "trial\tcx\tcy\tcz\tux\tuy\n0\t1\t2\t3\t0\t0"
	                     "\n# end 1\n", ":4: parameter 'uz' is missing"),
	                 BP_EPARSE);
	ck_assert_int_eq(bad(HDR COLS "0\t1\t2\t3\t0\t0\t1\n1\t1\tnan\t3\t0\t0"
	                     "\t1\n# end 2\n", ":5: parameter 'cy' is missing"),
	                 BP_EPARSE);
	ck_assert_int_eq(bad(HDR COLS "# end 0\n", ": no row of parameters"),
	                 BP_EPARSE);
	ck_assert_int_eq(bad(HDR COLS "0\t1\t2\t3\t0\t0\t1\n",
	                     ":4: stream cut short: the table has no '# end' "
	                     "line (did the producer fail?)"), BP_ETRUNC);
	/* No such file: the reader's message, nothing to free. */
	ck_assert_int_eq(bp_chain_params_read(&f, "/nonexistent/k.tsv",
	                                      BP_KNEE_HINGE, &err), BP_EIO);
	ck_assert_ptr_nonnull(strstr(err.msg, "/nonexistent/k.tsv: "));
	ck_assert_ptr_null(f.p);
	ck_assert_ptr_null(f.model);
}
END_TEST

/* Pythagorean triples: the sizes exact. */
START_TEST(test_se_size)
{
	struct bp_chain_calib_info c;
	double dir, pos;
	memset(&c, 0, sizeof c);
	c.se[0] = 0.003;
	c.se[1] = 0.004;
	c.se[2] = 6;
	c.se[3] = 8;
	bp_chain_calib_se_size(&c, BP_KNEE_HINGE, &dir, &pos);
	ck_assert_double_eq_tol(dir, 0.005, 1e-17);
	ck_assert_double_eq_tol(pos, 10, 1e-14);
	c.se[0] = 2;
	c.se[1] = 3;
	c.se[2] = 6;
	bp_chain_calib_se_size(&c, BP_KNEE_SPHERICAL, &dir, &pos);
	ck_assert(isnan(dir));
	ck_assert_double_eq_tol(pos, 7, 1e-14);
	c.se[1] = NAN;
	bp_chain_calib_se_size(&c, BP_KNEE_UNIVERSAL, &dir, &pos);
	ck_assert(isnan(pos));
}
END_TEST

static Suite *suite(void)
{
	Suite *s = suite_create("chainfile");
	TCase *tc = tcase_create("core");
	tcase_add_test(tc, test_round_trip);
	tcase_add_test(tc, test_centre);
	tcase_add_test(tc, test_malformed);
	tcase_add_test(tc, test_se_size);
	suite_add_tcase(s, tc);
	return s;
}

int main(void)
{
	return tu_run(suite());
}
