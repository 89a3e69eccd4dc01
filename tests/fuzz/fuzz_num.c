/*
 * fuzz_num.c - libFuzzer harness for the number parser and printer: the
 * parser must agree with strtod (C locale) on every input it accepts, and
 * formatting then parsing must reproduce a value within 0.5e-9 (or exactly
 * for the exponent form).
 */
#define _GNU_SOURCE
#include "bonepose/bonepose.h"

#include <locale.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	char buf[600], out[BP_NUM_BUFSIZE + 1];
	double v, w, ref;
	char *end;
	int st;
	if (size >= sizeof buf)
		return 0;
	memcpy(buf, data, size);
	buf[size] = '\0';
	if (memchr(buf, '\0', size))
		return 0;
	st = bp_num_parse(buf, size, &v);
	if (st == BP_OK && size > 0 && !isnan(v)) {
		ref = strtod(buf, &end);
		if (end != buf + size || memcmp(&ref, &v, sizeof v) != 0)
			abort();
	}
	if (st == BP_OK && !isnan(v)) {
		size_t n = bp_num_format_z(out, v);
		if (bp_num_parse(out, n, &w) != BP_OK)
			abort();
		if (fabs(v) < 9.2e18 ? fabs(w - v) > 0.5e-9 + fabs(v) * 4e-16
		                     : w != v)
			abort();
	}
	return 0;
}
