/*
 * trial.c - the trial number of a table (see bp_reader_trial() in
 * stream.h): Monte Carlo streams carry one table per trial, each marked
 * "# trial: k", so that every random stage seeds trial k alike.
 */
#include "bonepose/bonepose.h"

#include <errno.h>
#include <stdlib.h>

long bp_reader_trial(const struct bp_reader *r, long first)
{
	const char *t = bp_meta_get(bp_reader_meta(r), "trial");
	char *end;
	long k;
	if (!t)
		return first + (long)bp_reader_table_index(r);
	errno = 0;
	k = strtol(t, &end, 10);
	if (end == t || *end || k < 0 || errno == ERANGE)
		bp_fatal_at(bp_reader_name(r), bp_reader_line(r),
		            "malformed '# trial:' value '%s' (a trial number "
		            "from 0)", t);
	return k;
}
