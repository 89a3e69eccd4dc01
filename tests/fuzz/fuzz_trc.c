/*
 * fuzz_trc.c - libFuzzer harness for the TRC reader: the input is a whole
 * TRC file (a memfd opened by its /proc/self/fd path); the header and every
 * row are read, and the writer re-emits them.  A failure must come with a
 * message; no value read may be Inf.  Seeds (tests/fuzz/corpus/trc/) were
 * written by bptotrc from tools/synth-markers.
 */
#define _GNU_SOURCE
#include "bonepose/bonepose.h"
#include "fuzz_memfile.h"
#include "bonepose/trc.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

static FILE *devnull;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	const char *path;
	struct bp_trc_reader *t;
	const struct bp_trc_header *h;
	struct bp_error err;
	double frame, time, *xyz;
	size_t i;
	int st;
	if (devnull == NULL && (devnull = fopen("/dev/null", "w")) == NULL)
		abort();
	path = fuzz_memfile("fuzz_trc", data, size);
	bp_error_clear(&err);
	if (bp_trc_open(&t, path, &err) != BP_OK) {
		if (t != NULL || !err.msg[0])
			abort();
		return 0;
	}
	h = bp_trc_get_header(t);
	for (i = 0; i < h->nmarkers; i++)
		if (h->names[i] == NULL)
			abort();
	xyz = malloc((3 * h->nmarkers + 1) * sizeof *xyz);
	if (xyz == NULL)
		abort();
	if (h->unit_mm > 0)
		(void)bp_trc_write_header(devnull, h);
	for (;;) {
		st = bp_trc_read_row(t, &frame, &time, xyz);
		if (st == BP_EOF)
			break;
		if (st != BP_OK) {
			if (!bp_trc_error(t)[0])
				abort();
			break;
		}
		if (isinf(frame) || isinf(time))
			abort();
		for (i = 0; i < 3 * h->nmarkers; i++)
			if (isinf(xyz[i]))
				abort();
		if (h->unit_mm > 0 && isfinite(frame) && fabs(frame) < 1e15)
			(void)bp_trc_write_row(devnull, h, (long)frame, time, xyz);
		if (bp_trc_unterminated(t)) {
			/* A row without an end of line is the file's last. */
			st = bp_trc_read_row(t, &frame, &time, xyz);
			if (st != BP_EOF)
				abort();
			break;
		}
	}
	(void)bp_trc_line(t);
	free(xyz);
	bp_trc_close(t);
	return 0;
}
