/*
 * check_c3dwrite.c - unit tests of c3dwrite.h: reals of the three
 * processor formats against the reader's decoding (DEC's VAX F-floating
 * exact for every 32-bit real of its range, hand-worked bytes of 1.0),
 * small files of each format and storage read back by the reader
 * (points, invalid points, frame numbers past 65535, the parameters
 * copied from one format to another, the header's event block), and the
 * bounds the format sets (the reals' range among them).
 */
#include "bonepose/bonepose.h"
#include "bonepose/c3d.h"
#include "bonepose/c3dwrite.h"
#include "testutil.h"

#include <check.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

START_TEST(test_reals)
{
	static const double v[] = {1.0, -1.0, 0.5, 3.14159265, -1234.5678,
	                           1e-30, 1e30, 0.0, 17.894630432, -807.263427734};
	static const unsigned char one_dec[4] = {0x80, 0x40, 0x00, 0x00};
	unsigned char b[4];
	size_t i;
	int p;
	for (p = BP_C3D_INTEL; p <= BP_C3D_MIPS; p++)
		for (i = 0; i < sizeof v / sizeof v[0]; i++) {
			bp_c3dw_float(p, v[i], b);
			ck_assert_double_eq(bp_c3d_real(p, b), (double)(float)v[i]);
		}
	/* VAX F 1.0: 0.5 x 2^1, exponent 129: word 0x4080, bytes 80 40 00 00. */
	bp_c3dw_float(BP_C3D_DEC, 1.0, b);
	ck_assert_mem_eq(b, one_dec, 4);
	bp_c3dw_float(BP_C3D_DEC, NAN, b);
	ck_assert(isnan(bp_c3d_dec_float(b)));
	/* Below VAX F's range: 0; a pseudo-random sweep of 32-bit reals. */
	bp_c3dw_float(BP_C3D_DEC, 1e-40, b);
	ck_assert_double_eq(bp_c3d_dec_float(b), 0.0);
	{
		unsigned long s = 12345;
		for (i = 0; i < 100000; i++) {
			float f;
			uint32_t bits;
			s = s * 1103515245ul + 12345ul;
			bits = (uint32_t)(s >> 3);
			/* exponents 2 to 253 (VAX F's range, less a margin) */
			bits = (bits & 0x807fffffu) | ((2u + (bits >> 23) % 252u) << 23);
			memcpy(&f, &bits, sizeof f);
			bp_c3dw_float(BP_C3D_DEC, f, b);
			ck_assert_double_eq(bp_c3d_dec_float(b), (double)f);
		}
	}
}
END_TEST

/* Reals beyond every format's range (BP_C3D_REAL_MAX, VAX F's) are
 * refused where they would be stored, not written as infinities: a
 * parameter, a header event, the layout's rate and scale, a valid
 * point's coordinate and a finite analog value (float storage). */
START_TEST(test_real_range)
{
	static const double ok[] = {1.0, BP_C3D_REAL_MAX, -BP_C3D_REAL_MAX};
	const double bad[] = {2e38, -1e300, INFINITY, NAN};
	struct bp_c3dw *w;
	struct bp_c3dw_layout L;
	unsigned char b[4];
	double xyz[3], ana[2] = {NAN, 1.0}, t = 1e300;
	const char *lab = "RHS";
	FILE *f = tmpfile();
	int p, dims[1] = {1};
	size_t i;
	ck_assert_ptr_nonnull(f);
	/* The bound is a real of every format, exactly. */
	for (p = BP_C3D_INTEL; p <= BP_C3D_MIPS; p++)
		for (i = 0; i < 3; i++) {
			bp_c3dw_float(p, ok[i], b);
			ck_assert_double_eq(bp_c3d_real(p, b), (double)(float)ok[i]);
		}
	ck_assert_int_eq(bp_c3dw_new(&w, BP_C3D_DEC), BP_OK);
	dims[0] = 3;
	ck_assert_int_eq(bp_c3dw_reals(w, "G", "OK", NULL, 1, dims, ok), BP_OK);
	dims[0] = 1;
	for (i = 0; i < 4; i++) {
		ck_assert_int_eq(bp_c3dw_reals(w, "G", "BAD", NULL, 1, dims, bad + i),
		                 BP_ERANGE);
		ck_assert_int_eq(bp_c3dw_real(w, "G", "BAD", NULL, bad[i]), BP_ERANGE);
	}
	ck_assert(!bp_c3dw_has(w, "G", "BAD"));
	ck_assert_int_eq(bp_c3dw_header_events(w, 1, &t, &lab), BP_EINVAL);
	t = -BP_C3D_REAL_MAX;
	ck_assert_int_eq(bp_c3dw_header_events(w, 1, &t, &lab), BP_OK);
	memset(&L, 0, sizeof L);
	L.npoints = 1;
	L.is_float = 1;
	L.scale = 0.1;
	L.rate = 2e38;
	L.first_frame = 1;
	L.nframes = 3;
	ck_assert_int_eq(bp_c3dw_begin(w, f, &L), BP_EINVAL);
	L.rate = 100;
	L.is_float = 0;
	L.scale = 2e38;
	ck_assert_int_eq(bp_c3dw_begin(w, f, &L), BP_EINVAL);
	L.is_float = 1;
	L.scale = 0.1;
	L.analog_channels = 2;
	L.analog_per_frame = 1;
	ck_assert_int_eq(bp_c3dw_begin(w, f, &L), BP_OK);
	/* A valid point beyond the range is refused; one made invalid by a
	 * coordinate that is not finite is written (invalid), as is an
	 * analog NaN. */
	xyz[0] = 1;
	xyz[1] = 2e38;
	xyz[2] = 3;
	ck_assert_int_eq(bp_c3dw_frame(w, f, xyz, ana), BP_ERANGE);
	xyz[2] = NAN;
	ck_assert_int_eq(bp_c3dw_frame(w, f, xyz, ana), BP_OK);
	xyz[2] = 3;
	xyz[1] = -BP_C3D_REAL_MAX;
	ck_assert_int_eq(bp_c3dw_frame(w, f, xyz, ana), BP_OK);
	ana[1] = -1e39;
	ck_assert_int_eq(bp_c3dw_frame(w, f, xyz, ana), BP_ERANGE);
	ana[1] = INFINITY;
	ck_assert_int_eq(bp_c3dw_frame(w, f, xyz, ana), BP_OK);
	/* Two frames refused, three written: the file holds its count. */
	ck_assert_int_eq(bp_c3dw_end(w, f), BP_OK);
	bp_c3dw_free(w);
	fclose(f);
}
END_TEST

/* A file of two points over nf frames, first frame first, read back. */
static void one_file(int proc, int is_float, unsigned long first,
                     unsigned long nf)
{
	static const char *const lab[] = {"FH", "A_long_label"};
	static const char *const hl[] = {"RHS", "STRT", "L"};
	static const double ht[] = {0.5, 61.25, 1e-3};
	struct bp_c3d_event *hv;
	size_t nh;
	struct bp_c3dw *w;
	struct bp_c3dw_layout L;
	struct bp_c3d *c;
	struct bp_error err;
	const struct bp_c3d_info *in;
	char path[] = "/tmp/check_c3dwrite_XXXXXX";
	double xyz[6], got[6];
	unsigned long k;
	int fd = mkstemp(path);
	FILE *f;
	ck_assert_int_ge(fd, 0);
	f = fdopen(fd, "wb");
	ck_assert_ptr_nonnull(f);
	ck_assert_int_eq(bp_c3dw_new(&w, proc), BP_OK);
	ck_assert_int_eq(bp_c3dw_strings(w, "POINT", "LABELS", "labels", lab, 2),
	                 BP_OK);
	ck_assert_int_eq(bp_c3dw_string(w, "POINT", "UNITS", NULL, "mm"), BP_OK);
	ck_assert_int_eq(bp_c3dw_header_events(w, 3, ht, hl), BP_OK);
	memset(&L, 0, sizeof L);
	L.npoints = 2;
	L.is_float = is_float;
	L.scale = is_float ? 0.1 : 0.05;
	L.rate = 120;
	L.first_frame = first;
	L.nframes = nf;
	ck_assert_int_eq(bp_c3dw_begin(w, f, &L), BP_OK);
	for (k = 0; k < nf; k++) {
		xyz[0] = 1.5 + (double)(k % 100);
		xyz[1] = -250.25;
		xyz[2] = 1000;
		xyz[3] = k % 2 ? NAN : 10;
		xyz[4] = 20;
		xyz[5] = 30;
		ck_assert_int_eq(bp_c3dw_frame(w, f, xyz, NULL), BP_OK);
	}
	ck_assert_int_eq(bp_c3dw_frame(w, f, xyz, NULL), BP_ERANGE);
	ck_assert_int_eq(bp_c3dw_end(w, f), BP_OK);
	ck_assert_int_eq(fclose(f), 0);
	bp_c3dw_free(w);

	ck_assert_int_eq(bp_c3d_open(&c, path, &err), BP_OK);
	in = bp_c3d_info(c);
	ck_assert_int_eq(in->processor, proc);
	ck_assert_int_eq(in->is_float, is_float);
	ck_assert_uint_eq(in->npoints, 2);
	ck_assert_str_eq(in->labels[1], "A_long_label");
	ck_assert_uint_eq(in->first_frame, first);
	ck_assert_uint_eq(in->nframes, nf);
	ck_assert_double_eq_tol(in->rate, 120, 1e-9);
	ck_assert_uint_eq(in->nwarnings, 0);
	ck_assert_int_eq(bp_c3d_header_events(c, &hv, &nh, &err), BP_OK);
	ck_assert_uint_eq(nh, 3);
	for (k = 0; k < 3; k++) {
		ck_assert_str_eq(hv[k].label, hl[k]);
		ck_assert_double_eq_tol(hv[k].time, ht[k], 1e-6 * ht[k]);
	}
	free(hv);
	for (k = 0; k < nf; k += nf > 10 ? 7919 : 1) {
		ck_assert_int_eq(bp_c3d_read_frame(c, k, got), BP_OK);
		ck_assert_double_eq_tol(got[0], 1.5 + (double)(k % 100),
		                        is_float ? 1e-5 : 0.025);
		ck_assert_double_eq_tol(got[1], -250.25, is_float ? 1e-9 : 1e-5);
		if (k % 2)
			ck_assert(isnan(got[3]) && isnan(got[4]) && isnan(got[5]));
		else
			ck_assert_double_eq_tol(got[5], 30, is_float ? 1e-9 : 1e-5);
	}
	bp_c3d_close(c);
	remove(path);
}

START_TEST(test_files)
{
	int p;
	for (p = BP_C3D_INTEL; p <= BP_C3D_MIPS; p++) {
		one_file(p, 1, 1, 5);
		one_file(p, 0, 153, 4);
		one_file(p, 1, 7, 0);
	}
	/* Past 65535 frames: the TRIAL fields carry them. */
	one_file(BP_C3D_INTEL, 0, 70000, 70001);
}
END_TEST

START_TEST(test_copy)
{
	/* Sample02's DEC file's parameters copied into a MIPS writer, read
	 * back as the same numbers. */
	char src[4096];
	char path[] = "/tmp/check_c3dwrite_XXXXXX";
	struct bp_c3d *c, *d;
	struct bp_c3dw *w;
	struct bp_c3dw_layout L;
	struct bp_error err;
	double a[64], b[64];
	size_t i;
	int fd = mkstemp(path);
	FILE *f = fdopen(fd, "wb");
	ck_assert_ptr_nonnull(f);
	snprintf(src, sizeof src, "%s/Sample02-dec_real.c3d", BP_TESTDATADIR);
	ck_assert_int_eq(bp_c3d_open(&c, src, &err), BP_OK);
	ck_assert_int_eq(bp_c3dw_new(&w, BP_C3D_MIPS), BP_OK);
	for (i = 0; i < bp_c3d_nparams(c); i++) {
		struct bp_c3d_param p;
		ck_assert_int_eq(bp_c3d_param_at(c, i, &p), BP_OK);
		if (strcmp(p.group, "FORCE_PLATFORM") == 0)
			ck_assert_int_eq(bp_c3dw_copy(w, &p), BP_OK);
	}
	memset(&L, 0, sizeof L);
	L.is_float = 1;
	L.scale = 1;
	L.rate = 50;
	L.first_frame = 1;
	ck_assert_int_eq(bp_c3dw_begin(w, f, &L), BP_OK);
	ck_assert_int_eq(bp_c3dw_end(w, f), BP_OK);
	fclose(f);
	bp_c3dw_free(w);
	ck_assert_int_eq(bp_c3d_open(&d, path, &err), BP_OK);
	ck_assert_int_eq(bp_c3d_info(d)->processor, BP_C3D_MIPS);
	ck_assert_int_eq(bp_c3d_param_numbers(c, "FORCE_PLATFORM", "CORNERS", a,
	                                      64),
	                 bp_c3d_param_numbers(d, "FORCE_PLATFORM", "CORNERS", b,
	                                      64));
	for (i = 0; i < 24; i++)
		ck_assert_double_eq(a[i], b[i]);
	ck_assert_int_eq(bp_c3d_param_numbers(d, "FORCE_PLATFORM", "CHANNEL",
	                                      b, 64), 12);
	bp_c3d_param_numbers(c, "FORCE_PLATFORM", "CHANNEL", a, 64);
	for (i = 0; i < 12; i++)
		ck_assert_double_eq(a[i], b[i]);
	bp_c3d_close(c);
	bp_c3d_close(d);
	remove(path);
}
END_TEST

START_TEST(test_analog)
{
	/* Integer storage, two channels of ANALOG:FORMAT UNSIGNED, two
	 * samples a frame: 40000 (above the signed range) and 7 read back as
	 * stored, and through OFFSET 2048 and SCALE 0.5. */
	static const char *const lab[] = {"Fz", "EMG"};
	char path[] = "/tmp/check_c3dwrite_XXXXXX";
	struct bp_c3dw *w;
	struct bp_c3dw_layout L;
	struct bp_c3d *c;
	struct bp_error err;
	const struct bp_c3d_analog *a;
	double xyz[3] = {1, 2, 3}, an[4] = {40000, 7, 65535, 0}, v[4];
	double scale[2] = {0.5, 0.5}, gen = 1;
	long off[2] = {2048, 2048};
	int two = 2, fd = mkstemp(path);
	FILE *f = fdopen(fd, "wb");
	ck_assert_ptr_nonnull(f);
	ck_assert_int_eq(bp_c3dw_new(&w, BP_C3D_MIPS), BP_OK);
	ck_assert_int_eq(bp_c3dw_strings(w, "ANALOG", "LABELS", NULL, lab, 2),
	                 BP_OK);
	ck_assert_int_eq(bp_c3dw_string(w, "ANALOG", "FORMAT", NULL,
	                                "UNSIGNED"), BP_OK);
	ck_assert_int_eq(bp_c3dw_reals(w, "ANALOG", "SCALE", NULL, 1, &two,
	                               scale), BP_OK);
	ck_assert_int_eq(bp_c3dw_real(w, "ANALOG", "GEN_SCALE", NULL, gen),
	                 BP_OK);
	ck_assert_int_eq(bp_c3dw_ints(w, "ANALOG", "OFFSET", NULL, 1, &two, off),
	                 BP_OK);
	ck_assert_int_eq(bp_c3dw_real(w, "ANALOG", "RATE", NULL, 200), BP_OK);
	memset(&L, 0, sizeof L);
	L.npoints = 1;
	L.analog_channels = 2;
	L.analog_per_frame = 2;
	L.scale = 0.1;
	L.rate = 100;
	L.first_frame = 1;
	L.nframes = 1;
	ck_assert_int_eq(bp_c3dw_begin(w, f, &L), BP_OK);
	ck_assert_int_eq(bp_c3dw_frame(w, f, xyz, an), BP_OK);
	ck_assert_int_eq(bp_c3dw_end(w, f), BP_OK);
	fclose(f);
	bp_c3dw_free(w);
	ck_assert_int_eq(bp_c3d_open(&c, path, &err), BP_OK);
	ck_assert_int_eq(bp_c3d_analog(c, &a), BP_OK);
	ck_assert_uint_eq(a->nchannels, 2);
	ck_assert_uint_eq(a->per_frame, 2);
	ck_assert_int_eq(bp_c3d_read_analog_raw(c, 0, v), BP_OK);
	ck_assert_double_eq(v[0], 40000);
	ck_assert_double_eq(v[1], 7);
	ck_assert_double_eq(v[2], 65535);
	ck_assert_int_eq(bp_c3d_read_analog(c, 0, v), BP_OK);
	ck_assert_double_eq(v[0], (40000 - 2048) * 0.5);
	ck_assert_double_eq(v[1], (7 - 2048) * 0.5);
	bp_c3d_close(c);
	remove(path);
}
END_TEST

START_TEST(test_bounds)
{
	struct bp_c3dw *w;
	char name[200], s[300];
	const char *rows[1] = {s};
	int dims[2] = {256, 1};
	long v = 70000;
	memset(name, 'N', sizeof name - 1);
	name[sizeof name - 1] = '\0';
	memset(s, 'x', sizeof s - 1);
	s[sizeof s - 1] = '\0';
	ck_assert_int_eq(bp_c3dw_new(&w, 4), BP_EINVAL);
	ck_assert_int_eq(bp_c3dw_new(&w, BP_C3D_INTEL), BP_OK);
	ck_assert_int_eq(bp_c3dw_int(w, "G", name, NULL, 1), BP_EINVAL);
	ck_assert_int_eq(bp_c3dw_int(w, "", "P", NULL, 1), BP_EINVAL);
	ck_assert_int_eq(bp_c3dw_string(w, "G", "S", NULL, s), BP_ERANGE);
	ck_assert_int_eq(bp_c3dw_strings(w, "G", "S", NULL, rows, 1), BP_ERANGE);
	ck_assert_int_eq(bp_c3dw_reals(w, "G", "R", NULL, 2, dims, NULL),
	                 BP_EINVAL);
	ck_assert_int_eq(bp_c3dw_ints(w, "G", "I", NULL, 0, NULL, &v), BP_ERANGE);
	ck_assert_int_eq(bp_c3dw_int(w, "G", "I", NULL, -2), BP_OK);
	ck_assert(bp_c3dw_has(w, "g", "i"));
	ck_assert(!bp_c3dw_has(w, "G", "J"));
	{
		/* The header's event block: at most 18 events, labels of 1 to
		 * 4 printable characters, finite times. */
		double t[19] = {0};
		const char *l[19];
		for (v = 0; v < 19; v++)
			l[v] = "RHS";
		ck_assert_int_eq(bp_c3dw_header_events(w, 18, t, l), BP_OK);
		ck_assert_int_eq(bp_c3dw_header_events(w, 19, t, l), BP_EINVAL);
		l[3] = "RHS1X";
		ck_assert_int_eq(bp_c3dw_header_events(w, 4, t, l), BP_EINVAL);
		l[3] = "";
		ck_assert_int_eq(bp_c3dw_header_events(w, 4, t, l), BP_EINVAL);
		l[3] = "R\tS";
		ck_assert_int_eq(bp_c3dw_header_events(w, 4, t, l), BP_EINVAL);
		l[3] = "RTO";
		t[2] = NAN;
		ck_assert_int_eq(bp_c3dw_header_events(w, 4, t, l), BP_EINVAL);
		ck_assert_int_eq(bp_c3dw_header_events(w, 0, t, l), BP_OK);
	}
	bp_c3dw_free(w);
}
END_TEST

int main(void)
{
	Suite *s = suite_create("c3dwrite");
	TCase *tc = tcase_create("core");
	tcase_set_timeout(tc, 60);
	tcase_add_test(tc, test_reals);
	tcase_add_test(tc, test_real_range);
	tcase_add_test(tc, test_files);
	tcase_add_test(tc, test_copy);
	tcase_add_test(tc, test_analog);
	tcase_add_test(tc, test_bounds);
	suite_add_tcase(s, tc);
	return tu_run(s);
}
