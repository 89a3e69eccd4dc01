/*
 * check_c3d.c - the C3D reader on files this test writes byte by byte
 * (independent truth): the three processor formats, integer and float
 * storage, analog words skipped, invalid points, POINT:UNITS, LABELS2
 * continuations, the >65535-frame TRIAL:ACTUAL_*_FIELD convention, VAX
 * floats, and truncated files; and the public samples of tests/data: the
 * header's counts read here from the raw bytes, and the Intel, DEC and MIPS
 * encodings of one recording giving the same coordinates.
 */
#include "bonepose/bonepose.h"
#include "testutil.h"
#include "bonepose/c3d.h"

#include <check.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

struct buf {
	unsigned char *b;
	size_t n, cap;
};

static void put(struct buf *o, const void *p, size_t n)
{
	if (o->n + n > o->cap) {
		o->cap = (o->n + n) * 2 + 1024;
		o->b = realloc(o->b, o->cap);
		ck_assert_ptr_nonnull(o->b);
	}
	memcpy(o->b + o->n, p, n);
	o->n += n;
}

static void put8(struct buf *o, int v)
{
	unsigned char c = (unsigned char)v;
	put(o, &c, 1);
}

static void put16(struct buf *o, int proc, long v)
{
	unsigned u = (unsigned)(v & 0xffff);
	unsigned char c[2];
	if (proc == BP_C3D_MIPS) {
		c[0] = (unsigned char)(u >> 8);
		c[1] = (unsigned char)u;
	} else {
		c[0] = (unsigned char)u;
		c[1] = (unsigned char)(u >> 8);
	}
	put(o, c, 2);
}

static void putf(struct buf *o, int proc, double x)
{
	float f = (float)(proc == BP_C3D_DEC ? 4 * x : x);
	if (f == 0)
		f = 0.0f; /* -0 is the reserved operand of VAX floats */
	uint32_t u;
	unsigned char e[4], c[4];
	memcpy(&u, &f, 4);
	e[0] = (unsigned char)u;
	e[1] = (unsigned char)(u >> 8);
	e[2] = (unsigned char)(u >> 16);
	e[3] = (unsigned char)(u >> 24);
	if (proc == BP_C3D_MIPS) {
		c[0] = e[3]; c[1] = e[2]; c[2] = e[1]; c[3] = e[0];
	} else if (proc == BP_C3D_DEC) {
		c[0] = e[2]; c[1] = e[3]; c[2] = e[0]; c[3] = e[1];
	} else {
		memcpy(c, e, 4);
	}
	put(o, c, 4);
}

/* A parameter record: name, group, type, dims, data (already encoded). */
static void param(struct buf *o, int proc, const char *name, int group,
                  int type, int ndim, const int *dims, const void *data,
                  size_t dlen)
{
	int i;
	put8(o, (int)strlen(name));
	put8(o, group);
	put(o, name, strlen(name));
	put16(o, proc, 2 + 2 + ndim + (long)dlen + 1);
	put8(o, type);
	put8(o, ndim);
	for (i = 0; i < ndim; i++)
		put8(o, dims[i]);
	put(o, data, dlen);
	put8(o, 0);
}

static void group(struct buf *o, int proc, const char *name, int id)
{
	put8(o, (int)strlen(name));
	put8(o, -id);
	put(o, name, strlen(name));
	put16(o, proc, 3);
	put8(o, 0);
}

static double truth(size_t i, unsigned long k, int c)
{
	return c == 0 ? (double)i * 10 + (double)(k % 1000) * 0.5 :
	       c == 1 ? -(double)i - (double)(k % 1000) * 0.25 : 1000.0 + (double)(k % 4096);
}

/* Write a C3D file; returns its path (static buffer reused). */
static const char *write_c3d(int proc, int is_float, size_t np,
                             unsigned long nf, int analog, const char *units,
                             double unit_mm)
{
	static char path[64];
	struct buf o = {NULL, 0, 0}, ps = {NULL, 0, 0}, enc = {NULL, 0, 0};
	double scale = is_float ? -0.25 : 0.25;
	size_t i, nblocks, pad;
	unsigned long k;
	int fd, dims[2];
	FILE *f;

	/* Parameter section. */
	put8(&ps, 1);
	put8(&ps, 0x50);
	put8(&ps, 0); /* number of blocks: patched below */
	put8(&ps, 83 + proc);
	group(&ps, proc, "POINT", 1);
	group(&ps, proc, "TRIAL", 2);
	enc.n = 0; put16(&enc, proc, (long)np);
	param(&ps, proc, "USED", 1, 2, 0, NULL, enc.b, enc.n);
	enc.n = 0; putf(&enc, proc, scale);
	param(&ps, proc, "SCALE", 1, 4, 0, NULL, enc.b, enc.n);
	enc.n = 0; putf(&enc, proc, 120.0);
	param(&ps, proc, "RATE", 1, 4, 0, NULL, enc.b, enc.n);
	dims[0] = (int)strlen(units);
	param(&ps, proc, "UNITS", 1, -1, 1, dims, units, strlen(units));
	enc.n = 0; put16(&enc, proc, nf > 65535 ? 65535 : (long)nf);
	param(&ps, proc, "FRAMES", 1, 2, 0, NULL, enc.b, enc.n);
	for (i = 0; i < np; i += 255) {
		size_t n = np - i < 255 ? np - i : 255, j;
		char lab[255 * 4 + 1], pname[32];
		for (j = 0; j < n; j++)
			snprintf(lab + 4 * j, 5, "M%03zu", (i + j) % 1000);
		dims[0] = 4;
		dims[1] = (int)n;
		if (i == 0)
			strcpy(pname, "LABELS");
		else
			snprintf(pname, sizeof pname, "LABELS%zu", i / 255 + 1);
		param(&ps, proc, pname, 1, -1, 2, dims, lab, 4 * n);
	}
	if (nf > 65535) {
		dims[0] = 2;
		enc.n = 0; put16(&enc, proc, 1); put16(&enc, proc, 0);
		param(&ps, proc, "ACTUAL_START_FIELD", 2, 2, 1, dims, enc.b, enc.n);
		enc.n = 0; put16(&enc, proc, (long)(nf % 65536));
		put16(&enc, proc, (long)(nf / 65536));
		param(&ps, proc, "ACTUAL_END_FIELD", 2, 2, 1, dims, enc.b, enc.n);
	}
	put8(&ps, 0);
	put8(&ps, 0);
	nblocks = (ps.n + 511) / 512;
	ps.b[2] = (unsigned char)nblocks;
	pad = nblocks * 512 - ps.n;
	for (i = 0; i < pad; i++)
		put8(&ps, 0);

	/* Header block. */
	put8(&o, 2);
	put8(&o, 0x50);
	put16(&o, proc, (long)np);
	put16(&o, proc, analog);
	put16(&o, proc, 1);
	put16(&o, proc, nf > 65535 ? 65535 : (long)nf);
	put16(&o, proc, 0);
	putf(&o, proc, scale);
	put16(&o, proc, (long)(2 + nblocks));
	put16(&o, proc, analog ? 1 : 0);
	putf(&o, proc, 120.0);
	while (o.n < 512)
		put8(&o, 0);
	put(&o, ps.b, ps.n);

	/* Data. */
	for (k = 0; k < nf; k++) {
		for (i = 0; i < np; i++) {
			int c, invalid = (i == 1 && k == 2);
			for (c = 0; c < 3; c++) {
				double v = truth(i, k, c) / unit_mm;
				if (is_float)
					putf(&o, proc, v);
				else
					put16(&o, proc, lround(v / scale));
			}
			if (is_float)
				putf(&o, proc, invalid ? -1.0 : 0.0);
			else
				put16(&o, proc, invalid ? -1 : 0);
		}
		for (i = 0; i < (size_t)analog; i++) {
			if (is_float)
				putf(&o, proc, 12345.0);
			else
				put16(&o, proc, -32000);
		}
	}
	while (o.n % 512)
		put8(&o, 0);

	snprintf(path, sizeof path, "/tmp/check_c3d.XXXXXX");
	fd = mkstemp(path);
	ck_assert_int_ge(fd, 0);
	f = fdopen(fd, "wb");
	ck_assert_ptr_nonnull(f);
	ck_assert_uint_eq(fwrite(o.b, 1, o.n, f), o.n);
	fclose(f);
	free(o.b);
	free(ps.b);
	free(enc.b);
	return path;
}

static void check_file(int proc, int is_float, const char *units,
                       double unit_mm)
{
	const char *path = write_c3d(proc, is_float, 3, 10, 2, units, unit_mm);
	struct bp_c3d *c;
	const struct bp_c3d_info *in;
	struct bp_error err;
	double xyz[9], tol;
	unsigned long k;
	size_t i;
	int j;
	ck_assert_int_eq(bp_c3d_open(&c, path, &err), BP_OK);
	in = bp_c3d_info(c);
	ck_assert_int_eq(in->processor, proc);
	ck_assert_int_eq(in->is_float, is_float);
	ck_assert_uint_eq(in->npoints, 3);
	ck_assert_uint_eq(in->nframes, 10);
	ck_assert_double_eq(in->rate, 120.0);
	ck_assert_str_eq(in->labels[0], "M000");
	ck_assert_str_eq(in->labels[2], "M002");
	ck_assert_str_eq(in->units, units);
	for (k = 0; k < 10; k++) {
		ck_assert_int_eq(bp_c3d_read_frame(c, k, xyz),
		                 BP_OK);
		for (i = 0; i < 3; i++)
			for (j = 0; j < 3; j++) {
				double v = xyz[3 * i + (size_t)j];
				if (i == 1 && k == 2) {
					ck_assert(isnan(v));
					continue;
				}
				/* Integer: within half the scale (in file units). */
				tol = is_float ? 1e-3 * unit_mm :
				      0.125 * unit_mm + 1e-9;
				ck_assert_msg(fabs(v - truth(i, k, j)) <= tol,
				              "proc %d float %d point %zu frame %lu "
				              "coordinate %d: %g, expected %g", proc,
				              is_float, i, k, j, v, truth(i, k, j));
			}
	}
	ck_assert_int_ne(bp_c3d_read_frame(c, 10, xyz), BP_OK);
	bp_c3d_close(c);
	unlink(path);
}

START_TEST(test_variants)
{
	int proc, fl;
	for (proc = BP_C3D_INTEL; proc <= BP_C3D_MIPS; proc++)
		for (fl = 0; fl <= 1; fl++)
			check_file(proc, fl, "mm", 1);
	check_file(BP_C3D_DEC, 1, "m", 1000);
	check_file(BP_C3D_MIPS, 0, "cm", 10);
}
END_TEST

START_TEST(test_dec_float)
{
	static const unsigned char one[4] = {0x80, 0x40, 0, 0};
	static const unsigned char mone[4] = {0x80, 0xc0, 0, 0};
	static const unsigned char zero[4] = {0, 0, 0x12, 0x34};
	static const unsigned char resv[4] = {0, 0x80, 0, 0};
	/* 0.1 binary x 2^1 = 1; the fraction 0.75 x 2^3 = 6. */
	static const unsigned char six[4] = {0xc0, 0x41, 0, 0};
	ck_assert_double_eq(bp_c3d_dec_float(one), 1.0);
	ck_assert_double_eq(bp_c3d_dec_float(mone), -1.0);
	ck_assert_double_eq(bp_c3d_dec_float(zero), 0.0);
	ck_assert(isnan(bp_c3d_dec_float(resv)));
	ck_assert_double_eq(bp_c3d_dec_float(six), 6.0);
}
END_TEST

START_TEST(test_labels2)
{
	const char *path = write_c3d(BP_C3D_INTEL, 0, 300, 3, 0, "mm", 1);
	struct bp_c3d *c;
	struct bp_error err;
	double *xyz = malloc(900 * sizeof *xyz);
	ck_assert_int_eq(bp_c3d_open(&c, path, &err), BP_OK);
	ck_assert_uint_eq(bp_c3d_info(c)->npoints, 300);
	ck_assert_str_eq(bp_c3d_info(c)->labels[254], "M254");
	ck_assert_str_eq(bp_c3d_info(c)->labels[255], "M255");
	ck_assert_str_eq(bp_c3d_info(c)->labels[299], "M299");
	ck_assert_int_eq(bp_c3d_read_frame(c, 2, xyz), BP_OK);
	ck_assert_double_eq_tol(xyz[3 * 299], truth(299, 2, 0), 0.125);
	bp_c3d_close(c);
	free(xyz);
	unlink(path);
}
END_TEST

/* Repeated labels get "_2", "_3", ... in file order, for 25000 points
 * (all names repeated 25 times).  The search for repeats was quadratic:
 * fuzz_c3d found a 1.5 KB file claiming 65488 points that took more than
 * 15 s to open (tests/cli/data/c3d-65488-points.c3d). */
START_TEST(test_labels_unique)
{
	const char *path = write_c3d(BP_C3D_INTEL, 0, 25000, 1, 0, "mm", 1);
	struct bp_c3d *c;
	struct bp_error err;
	const char *msg = err.msg;
	const struct bp_c3d_info *in;
	ck_assert_msg(bp_c3d_open(&c, path, &err) == BP_OK, "%s", msg);
	in = bp_c3d_info(c);
	ck_assert_uint_eq(in->npoints, 25000);
	ck_assert_str_eq(in->labels[0], "M000");
	ck_assert_str_eq(in->labels[999], "M999");
	ck_assert_str_eq(in->labels[1000], "M000_2");
	ck_assert_str_eq(in->labels[2001], "M001_3");
	ck_assert_str_eq(in->labels[24999], "M999_25");
	bp_c3d_close(c);
	unlink(path);
}
END_TEST

START_TEST(test_long_frames)
{
	const char *path = write_c3d(BP_C3D_MIPS, 0, 1, 70000, 0, "mm", 1);
	struct bp_c3d *c;
	struct bp_error err;
	double xyz[3];
	ck_assert_int_eq(bp_c3d_open(&c, path, &err), BP_OK);
	ck_assert_uint_eq(bp_c3d_info(c)->nframes, 70000);
	ck_assert_str_eq(bp_c3d_info(c)->frames_source,
	                 "TRIAL:ACTUAL_START_FIELD/END_FIELD");
	ck_assert_int_eq(bp_c3d_read_frame(c, 69999, xyz),
	                 BP_OK);
	ck_assert_double_eq_tol(xyz[0], truth(0, 69999, 0), 0.125);
	ck_assert_double_eq_tol(xyz[2], truth(0, 69999, 2), 0.125);
	bp_c3d_close(c);
	unlink(path);
}
END_TEST

START_TEST(test_truncated)
{
	const char *path = write_c3d(BP_C3D_INTEL, 1, 3, 10, 2, "mm", 1);
	struct bp_c3d *c;
	struct bp_error err;
	const char *msg = err.msg;
	/* Cut inside the data (the file is 3 blocks long, 10 frames of 56
	 * bytes from byte 1024). */
	ck_assert_int_eq(truncate(path, 1024 + 5 * 56), 0);
	ck_assert_int_eq(bp_c3d_open(&c, path, &err), BP_ETRUNC);
	ck_assert_ptr_null(c);
	ck_assert_msg(strstr(msg, "byte offset") != NULL, "%s", msg);
	ck_assert_int_eq(truncate(path, 700), 0);
	ck_assert_int_ne(bp_c3d_open(&c, path, &err), BP_OK);
	ck_assert_int_eq(truncate(path, 10), 0);
	ck_assert_int_eq(bp_c3d_open(&c, path, &err), BP_ETRUNC);
	ck_assert_msg(strstr(msg, "byte offset 0: the header block") != NULL,
	              "%s", msg);
	unlink(path);
}
END_TEST

/* Without points, the frames' analog words must still be in the file:
 * the size check was skipped with no points, so a 1 KB file could claim
 * 4e9 frames (issue 17).  10 frames of 2 analog floats from byte 1024,
 * cut after 3 of them. */
START_TEST(test_truncated_analog_only)
{
	const char *path = write_c3d(BP_C3D_INTEL, 1, 0, 10, 2, "mm", 1);
	struct bp_c3d *c;
	struct bp_error err;
	const char *msg = err.msg;
	ck_assert_int_eq(bp_c3d_open(&c, path, &err), BP_OK);
	ck_assert_uint_eq(bp_c3d_info(c)->frame_bytes, 8);
	ck_assert_uint_eq(bp_c3d_info(c)->nframes, 10);
	bp_c3d_close(c);
	ck_assert_int_eq(truncate(path, 1024 + 3 * 8), 0);
	ck_assert_int_eq(bp_c3d_open(&c, path, &err), BP_ETRUNC);
	ck_assert_ptr_null(c);
	ck_assert_msg(strstr(msg, "10 frames of 8 bytes") != NULL, "%s", msg);
	unlink(path);
}
END_TEST

/* The rows of a list parameter (bp_c3d_param_row): POINT:LABELS and its
 * continuation, a one-row parameter, a cut buffer, and what is no list. */
START_TEST(test_param_row)
{
	const char *path = write_c3d(BP_C3D_INTEL, 0, 300, 1, 0, "mm", 1);
	struct bp_c3d *c;
	struct bp_error err;
	char buf[16];
	ck_assert_int_eq(bp_c3d_open(&c, path, &err), BP_OK);
	ck_assert_int_eq(bp_c3d_param_row(c, "POINT", "LABELS", 0, buf,
	                                  sizeof buf), 4);
	ck_assert_str_eq(buf, "M000");
	ck_assert_int_eq(bp_c3d_param_row(c, "point", "labels", 254, buf,
	                                  sizeof buf), 4);
	ck_assert_str_eq(buf, "M254");
	ck_assert_int_eq(bp_c3d_param_row(c, "POINT", "LABELS", 255, buf,
	                                  sizeof buf), -1);
	ck_assert_int_eq(bp_c3d_param_row(c, "POINT", "LABELS2", 44, buf,
	                                  sizeof buf), 4);
	ck_assert_str_eq(buf, "M299");
	ck_assert_int_eq(bp_c3d_param_row(c, "POINT", "LABELS2", 45, buf,
	                                  sizeof buf), -1);
	ck_assert_int_eq(bp_c3d_param_row(c, "POINT", "UNITS", 0, buf,
	                                  sizeof buf), 2);
	ck_assert_str_eq(buf, "mm");
	ck_assert_int_eq(bp_c3d_param_row(c, "POINT", "LABELS", 1, buf, 3), 2);
	ck_assert_str_eq(buf, "M0");
	ck_assert_int_eq(bp_c3d_param_row(c, "POINT", "RATE", 0, buf,
	                                  sizeof buf), -1);
	ck_assert_int_eq(bp_c3d_param_row(c, "POINT", "ANGLES", 0, buf,
	                                  sizeof buf), -1);
	bp_c3d_close(c);
	unlink(path);
}
END_TEST

/* ---- the public samples (tests/data) ------------------------------- */

/* A 16-bit word of the file at byte offset off (big-endian for MIPS). */
static unsigned raw_word(const char *path, long off, int big)
{
	unsigned char b[2];
	FILE *f = fopen(path, "rb");
	ck_assert_ptr_nonnull(f);
	ck_assert_int_eq(fseek(f, off, SEEK_SET), 0);
	ck_assert_uint_eq(fread(b, 1, 2, f), 2);
	fclose(f);
	return big ? (unsigned)b[0] << 8 | b[1] : (unsigned)b[1] << 8 | b[0];
}

static struct bp_c3d *open_sample(const char *name, char *path, size_t n)
{
	struct bp_c3d *c;
	struct bp_error err;
	snprintf(path, n, "%s/%s", BP_TESTDATADIR, name);
	ck_assert_msg(bp_c3d_open(&c, path, &err) == BP_OK, "%s", err.msg);
	return c;
}

/* Header: words 2 (points), 4 and 5 (first and last frame), as the
 * reader's info; the labels and rate the samples' readme files give. */
static void check_header(const char *name, int big, int proc, int is_float,
                         size_t np, unsigned long nf, double rate,
                         const char *label0)
{
	char path[4096];
	struct bp_c3d *c = open_sample(name, path, sizeof path);
	const struct bp_c3d_info *in = bp_c3d_info(c);
	ck_assert_uint_eq(in->npoints, raw_word(path, 2, big));
	ck_assert_uint_eq(in->npoints, np);
	ck_assert_uint_eq(in->nframes,
	                  raw_word(path, 8, big) - raw_word(path, 6, big) + 1);
	ck_assert_uint_eq(in->nframes, nf);
	ck_assert_uint_eq(in->first_frame, raw_word(path, 6, big));
	ck_assert_int_eq(in->processor, proc);
	ck_assert_int_eq(in->is_float, is_float);
	ck_assert_double_eq_tol(in->rate, rate, 1e-6);
	ck_assert_str_eq(in->labels[0], label0);
	bp_c3d_close(c);
}

START_TEST(test_sample_headers)
{
	check_header("Sample02-pc_real.c3d", 0, BP_C3D_INTEL, 1, 36, 89, 50, "RFT1");
	check_header("Sample02-dec_real.c3d", 0, BP_C3D_DEC, 1, 36, 89, 50, "RFT1");
	check_header("Sample02-sgi_real.c3d", 1, BP_C3D_MIPS, 1, 36, 89, 50, "RFT1");
	check_header("Sample02-sgi_int.c3d", 1, BP_C3D_MIPS, 0, 36, 89, 50, "RFT1");
	check_header("Sample01-Eb015vr.c3d", 0, BP_C3D_DEC, 1, 26, 450, 50, "RFT1");
	check_header("walk.c3d", 0, BP_C3D_INTEL, 1, 96, 221, 100, "PELO");
}
END_TEST

/* Every frame of the float variants: the same numbers to the bit (the
 * same floats, in three encodings); the integer variant within one step
 * of its scale of them (the sample's integer values differ from its float
 * ones by up to one step, not half: measured, 0.28 mm); invalid points
 * invalid in all. */
START_TEST(test_sample_encodings)
{
	static const char *const names[] = {
		"Sample02-pc_real.c3d", "Sample02-dec_real.c3d",
		"Sample02-sgi_real.c3d", "Sample02-pc_int.c3d"};
	struct bp_c3d *c[4];
	double *xyz[4], scale = 0;
	char path[4096];
	unsigned long k, nf;
	size_t i, j, n, nnan = 0, nbig = 0;
	for (i = 0; i < 4; i++) {
		c[i] = open_sample(names[i], path, sizeof path);
		xyz[i] = malloc(3 * bp_c3d_info(c[i])->npoints * sizeof(double));
		ck_assert_ptr_nonnull(xyz[i]);
	}
	n = 3 * bp_c3d_info(c[0])->npoints;
	nf = bp_c3d_info(c[0])->nframes;
	scale = fabs(bp_c3d_info(c[3])->scale);
	ck_assert(scale > 0 && scale < 1);
	for (k = 0; k < nf; k++) {
		for (i = 0; i < 4; i++)
			ck_assert_int_eq(bp_c3d_read_frame(c[i], k, xyz[i]), BP_OK);
		for (j = 0; j < n; j++) {
			if (isnan(xyz[0][j])) {
				nnan++;
				for (i = 1; i < 4; i++)
					ck_assert(isnan(xyz[i][j]));
				continue;
			}
			ck_assert(xyz[1][j] == xyz[0][j]);
			ck_assert(xyz[2][j] == xyz[0][j]);
			nbig += fabs(xyz[0][j]) > 50;
			ck_assert_msg(fabs(xyz[3][j] - xyz[0][j]) <= scale * 1.000001,
			              "frame %lu value %zu: integer %.9g, float %.9g",
			              k, j, xyz[3][j], xyz[0][j]);
		}
	}
	/* Most values are valid, and they are coordinates in mm (hundreds). */
	ck_assert_uint_lt(nnan, n * nf / 2);
	ck_assert_uint_gt(nbig, (n * nf - nnan) / 2);
	for (i = 0; i < 4; i++) {
		free(xyz[i]);
		bp_c3d_close(c[i]);
	}
}
END_TEST

/* The header's event block of every variant: the same labels and times
 * (read here from the Intel file's bytes at 298-467: the key 12345, the
 * count, the floats, the 4-character labels), whatever the processor
 * format of the floats.  Sample02-dec_int's block says 8 events, the
 * others' 9 (an EOF). */
START_TEST(test_sample_header_events)
{
	static const char *const names[] = {
		"Sample01-Eb015pi.c3d", "Sample01-Eb015pr.c3d",
		"Sample01-Eb015vi.c3d", "Sample01-Eb015vr.c3d",
		"Sample02-pc_int.c3d", "Sample02-pc_real.c3d",
		"Sample02-dec_int.c3d", "Sample02-dec_real.c3d",
		"Sample02-sgi_int.c3d", "Sample02-sgi_real.c3d"};
	static const char *const lab1[] = {"RIC", "RHS", "RTO"};
	static const double t1[] = {2.72, 5.4, 7.32};
	static const char *const lab2[] = {"RHS", "STRT", "RMS", "LHS", "RTO",
	                                   "LMS", "STOP", "LTO", "EOF"};
	static const double t2[] = {0.38, 0.68, 0.72, 0.84, 0.92, 1.16, 1.2,
	                            1.4, 1.76};
	char path[4096];
	size_t i, k, n;
	for (i = 0; i < sizeof names / sizeof names[0]; i++) {
		struct bp_c3d *c = open_sample(names[i], path, sizeof path);
		struct bp_c3d_event *ev;
		struct bp_error err;
		int two = names[i][7] == '2';
		size_t want = !two ? 3 : strstr(names[i], "dec_int") ? 8 : 9;
		ck_assert_int_eq(bp_c3d_header_events(c, &ev, &n, &err), BP_OK);
		ck_assert_msg(n == want, "%s: %zu events", names[i], n);
		for (k = 0; k < n; k++) {
			ck_assert_str_eq(ev[k].label, two ? lab2[k] : lab1[k]);
			ck_assert_str_eq(ev[k].context, "");
			ck_assert_double_eq(ev[k].time, two ? t2[k] : t1[k]);
		}
		/* No EVENT group in these files. */
		free(ev);
		ck_assert_int_eq(bp_c3d_events(c, &ev, &n, &err), BP_OK);
		ck_assert_uint_eq(n, 0);
		bp_c3d_close(c);
	}
	/* The raw bytes of the Intel file agree: key, count. */
	snprintf(path, sizeof path, "%s/Sample01-Eb015pi.c3d", BP_TESTDATADIR);
	ck_assert_uint_eq(raw_word(path, 298, 0), 12345);
	ck_assert_uint_eq(raw_word(path, 300, 0), 3);
	snprintf(path, sizeof path, "%s/Sample02-sgi_int.c3d", BP_TESTDATADIR);
	ck_assert_uint_eq(raw_word(path, 298, 1), 12345);
	ck_assert_uint_eq(raw_word(path, 300, 1), 9);
}
END_TEST

/* A file cut inside its frames opened with BP_C3D_PARTIAL: its whole
 * frames read, the next is the truncation bp_c3d_open() reports. */
START_TEST(test_partial)
{
	const char *path = write_c3d(BP_C3D_INTEL, 1, 3, 10, 2, "mm", 1);
	struct bp_c3d *c;
	struct bp_error err;
	char want[BP_ERROR_MAX];
	double xyz[9];
	unsigned long k;
	ck_assert_int_eq(truncate(path, 1024 + 5 * 56 + 20), 0);
	ck_assert_int_eq(bp_c3d_open(&c, path, &err), BP_ETRUNC);
	snprintf(want, sizeof want, "%s", err.msg);
	ck_assert_int_eq(bp_c3d_openf(&c, path, BP_C3D_PARTIAL, &err), BP_OK);
	ck_assert_uint_eq(bp_c3d_info(c)->nframes, 10);
	for (k = 0; k < 5; k++) {
		ck_assert_int_eq(bp_c3d_read_frame(c, k, xyz), BP_OK);
		ck_assert_double_eq_tol(xyz[0], truth(0, k, 0), 1e-4);
	}
	ck_assert_int_eq(bp_c3d_read_frame(c, 5, xyz), BP_ETRUNC);
	ck_assert_str_eq(bp_c3d_error(c), want);
	bp_c3d_close(c);
	/* Not one whole frame: refused at once. */
	ck_assert_int_eq(truncate(path, 1024 + 20), 0);
	ck_assert_int_eq(bp_c3d_openf(&c, path, BP_C3D_PARTIAL, &err), BP_ETRUNC);
	ck_assert_ptr_null(c);
	unlink(path);
}
END_TEST

int main(void)
{
	Suite *s = suite_create("c3d");
	TCase *tc = tcase_create("core");
	tcase_set_timeout(tc, 60);
	tcase_add_test(tc, test_variants);
	tcase_add_test(tc, test_dec_float);
	tcase_add_test(tc, test_labels2);
	tcase_add_test(tc, test_labels_unique);
	tcase_add_test(tc, test_long_frames);
	tcase_add_test(tc, test_truncated);
	tcase_add_test(tc, test_truncated_analog_only);
	tcase_add_test(tc, test_param_row);
	tcase_add_test(tc, test_sample_headers);
	tcase_add_test(tc, test_sample_encodings);
	tcase_add_test(tc, test_sample_header_events);
	tcase_add_test(tc, test_partial);
	suite_add_tcase(s, tc);
	return tu_run(s);
}
