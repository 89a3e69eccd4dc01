/*
 * fuzz_c3d.c - libFuzzer harness for the C3D reader: the input is a whole
 * C3D file (written to a memfd and opened by its /proc/self/fd path, as a
 * real file is, with BP_C3D_PARTIAL as c3dtobp opens it); the header,
 * the parameter look-ups and every frame are read, the warnings, and the
 * events of the EVENT group and of the header's event block, each mapped
 * to a side and kind as c3dtobp maps them; the analog channels of the
 * first frames and the force platforms' reactions from them.  A failure
 * must come with a
 * message; every value read (an event's time included) must be finite or
 * NaN (never Inf); a mapped side and kind are never empty.  Any crash,
 * leak, hang or UB report is a bug.
 * Seeds (tests/fuzz/corpus/c3d/) were written by write_c3d() of
 * tests/unit/check_c3d.c: the three processor formats, integer and float.
 */
#define _GNU_SOURCE
#include "bonepose/bonepose.h"
#include "fuzz_memfile.h"
#include "bonepose/c3d.h"
#include "events.h"
#include "bonepose/forceplate.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>


int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	const char *path;
	struct bp_c3d *c;
	const struct bp_c3d_info *in;
	struct bp_error err;
	char buf[64];
	double v, *xyz;
	unsigned long k, nf;
	size_t i;
	path = fuzz_memfile("fuzz_c3d", data, size);
	bp_error_clear(&err);
	if (bp_c3d_openf(&c, path, BP_C3D_PARTIAL, &err) != BP_OK) {
		if (c != NULL || !err.msg[0])
			abort();
		return 0;
	}
	in = bp_c3d_info(c);
	for (i = 0; i < in->npoints; i++)
		if (in->labels[i] == NULL)
			abort();
	(void)bp_c3d_param_number(c, "POINT", "RATE", &v);
	(void)bp_c3d_param_string(c, "POINT", "UNITS", buf, sizeof buf);
	(void)bp_c3d_param_string(c, "point", "labels", buf, 1);
	for (k = 0; bp_c3d_param_row(c, "POINT", "LABELS", k, buf,
	                             sizeof buf) >= 0; k++)
		if (strlen(buf) >= sizeof buf)
			abort();
	(void)bp_c3d_param_row(c, "POINT", "ANGLES", 0, buf, 1);
	for (i = 0; i < in->nwarnings; i++)
		if (!in->warnings[i] || !in->warnings[i][0])
			abort();
	{
		struct bp_c3d_event *ev;
		struct bp_event_map map;
		size_t ne, pass;
		bp_event_map_init(&map);
		for (pass = 0; pass < 2; pass++) {
			int st = pass ? bp_c3d_header_events(c, &ev, &ne, &err)
			              : bp_c3d_events(c, &ev, &ne, &err);
			if (st != BP_OK && (ev != NULL || ne != 0 || !err.msg[0]))
				abort();
			if (pass && ne > 18)
				abort();
			for (i = 0; i < ne; i++) {
				char side[BP_EVENT_SIDE_MAX], kind[BP_EVENT_LABEL_MAX];
				if (!isfinite(ev[i].time) || (!pass && !ev[i].context[0]))
					abort();
				if (bp_event_map_apply(&map, ev[i].context, ev[i].label,
				                       side, kind) < 0 ||
				    !side[0] || !kind[0])
					abort();
			}
			free(ev);
		}
		bp_event_map_free(&map);
	}
	xyz = malloc((3 * in->npoints + 1) * sizeof *xyz);
	if (xyz == NULL)
		abort();
	/* The first frames, then the last (a file may claim millions, and
	 * reading 65535 empty frames made most inputs slow), then one past
	 * the end, which must fail with a message. */
	nf = in->nframes < 1000 ? in->nframes : 1000;
	for (k = 0; k <= nf; k++) {
		unsigned long f = k < nf ? k : in->nframes - 1;
		if (k == nf && in->nframes == 0)
			break;
		if (bp_c3d_read_frame(c, f, xyz) != BP_OK) {
			if (!bp_c3d_error(c)[0])
				abort();
			break;
		}
		for (i = 0; i < 3 * in->npoints; i++)
			if (isinf(xyz[i]))
				abort();
	}
	if (bp_c3d_read_frame(c, in->nframes, xyz) == BP_OK ||
	    !bp_c3d_error(c)[0])
		abort();
	free(xyz);
	{
		const struct bp_c3d_analog *a;
		struct bp_forceplate *fp = NULL;
		struct bp_strv notes = BP_STRV_INIT;
		size_t np = 0, n, s, j;
		double *an, fm[6], f[3], cop[3], m[3];
		int st = bp_c3d_analog(c, &a);
		if (st != BP_OK) {
			if (!bp_c3d_error(c)[0])
				abort();
			bp_c3d_close(c);
			return 0;
		}
		st = bp_forceplates_read(c, &fp, &np, &notes, &err);
		if (st != BP_OK && (fp != NULL || np != 0 || !err.msg[0]))
			abort();
		n = a->nchannels * a->per_frame;
		an = malloc((n + 1) * sizeof *an);
		if (an == NULL)
			abort();
		for (k = 0; k < nf && k < 20; k++) {
			if (bp_c3d_read_analog(c, k, an) != BP_OK) {
				if (!bp_c3d_error(c)[0])
					abort();
				break;
			}
			for (i = 0; i < n; i++)
				if (isinf(an[i]))
					abort();
			for (j = 0; j < np; j++)
				for (s = 0; s < a->per_frame; s++) {
					bp_forceplate_wrench(&fp[j], an + s * a->nchannels,
					                     fm);
					bp_forceplate_reaction(&fp[j], fm, 10, f, cop, m);
				}
		}
		free(an);
		free(fp);
		bp_strv_free(&notes);
	}
	bp_c3d_close(c);
	return 0;
}
