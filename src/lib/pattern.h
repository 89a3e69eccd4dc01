/*
 * pattern.h - a gait pattern: joint angles over one gait cycle, read from
 * a 'pattern' stream and interpolated periodically (GSL's
 * gsl_interp_cspline_periodic), so that the motion is smooth across
 * cycles.
 *
 * The stream has a column 'cycle' (percent of the gait cycle, strictly
 * increasing, from 0) and one column per angle (deg), for example 'knee'
 * and 'hip'; other columns (such as 'knee.sd') are ignored.  The period is
 * 100 %: a last sample at 100 % closes the cycle, and its value and the
 * 0 % value are both replaced by their mean (a periodic spline needs them
 * equal); without a 100 % sample the 0 % value is repeated there.  An
 * angle beyond BP_PATTERN_MAX_DEG either way is refused (BP_ERANGE).
 */
#ifndef BONEPOSE_PATTERN_H
#define BONEPOSE_PATTERN_H

#include <stddef.h>

#include "bonepose/error.h"

struct bp_pattern;

/* The largest joint angle of a pattern, either way (deg): half a turn. */
#define BP_PATTERN_MAX_DEG 180.0

/*
 * Read the columns named in cols (ncols of them) of the pattern at path.
 * A column not in the file is left out and *present (if not NULL) says
 * which are there.  Returns BP_OK, or an error status with a message
 * "FILE:LINE: what" in err (BP_ERANGE: an angle beyond
 * BP_PATTERN_MAX_DEG).
 */
int bp_pattern_read(struct bp_pattern **pat, const char *path,
                    const char *const *cols, size_t ncols, int *present,
                    struct bp_error *err);
void bp_pattern_free(struct bp_pattern *pat);

/* The value (deg) of column k (as in cols) at a phase in [0, 1) of the
 * cycle (any real phase is reduced modulo 1). NaN if the column is
 * absent. */
double bp_pattern_eval(const struct bp_pattern *pat, size_t k, double phase);

/* Number of samples (including the closing one at 100 %). */
size_t bp_pattern_size(const struct bp_pattern *pat);

#endif
