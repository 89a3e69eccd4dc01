/*
 * timecol.c - the time column of a table held whole (program-support
 * tier: see bpprog.h): the checks that gaitcycles, gaitevents and lowpass
 * make before they take a table in time or on the frames of its rate,
 * with their failures located at the row, or at what gave the rate.
 */
#include "bpprog.h"
#include "bonepose/table.h"
#include "bonepose/error.h"
#include "bonepose/stream.h"
#include "bonepose/meta.h"

#include <math.h>

void bp_time_increasing_or_die(const struct bp_reader *r, const double *time,
                               size_t n, size_t stride, const char *why)
{
	long line = bp_reader_header_line(r) + 1;
	size_t i;
	for (i = 0; i < n; i++) {
		double t = time[i * stride];
		if (!isfinite(t))
			bp_fatal_at(bp_reader_name(r), line + (long)i, "the time is "
			            "NaN: %s", why);
		if (i > 0 && !(t > time[(i - 1) * stride]))
			bp_fatal_at(bp_reader_name(r), line + (long)i, "the time "
			            "column does not increase: %s", why);
	}
}

void bp_time_check_or_die(const struct bp_reader *r, const double *time,
                          size_t n, size_t stride, double rate,
                          const char *opt, double *k)
{
	const char *file = bp_reader_name(r);
	const char *meta = bp_meta_get(bp_reader_meta(r), "rate");
	long hl = bp_reader_header_line(r);
	struct bp_error err;
	size_t row;
	int st = k ? bp_table_time_grid(time, n, stride, rate, k, &row, &err)
	           : bp_table_check_time(time, n, stride, rate, &row, &err);
	if (st == BP_OK)
		return;
	bp_nomem_or_die(st);
	if (row < n)
		bp_fatal_at(file, hl + 1 + (long)row, "%s", err.msg);
	if (opt)
		bp_fatal_at(file, hl, "%s %g Hz %s", opt, rate, err.msg);
	if (meta)
		bp_fatal_at(file, bp_reader_meta_line(r, "rate"), "'# rate: %s' %s",
		            meta, err.msg);
	bp_fatal_at(file, hl, "the rate %g Hz %s", rate, err.msg);
}
