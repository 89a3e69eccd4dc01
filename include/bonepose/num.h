/*
 * num.h - the one place where numbers are parsed from and printed to text.
 *
 * Parsing gives exactly the double that strtod() gives in the C locale
 * (a Clinger fast path with an exact strtod fallback), whatever locale the
 * process runs in.  Printing is fixed point with BP_NUM_DECIMALS decimals,
 * trailing zeros removed, so that a write/read round trip moves no value by
 * more than 0.5e-9 of its unit; magnitudes of 2^63 and above fall back to
 * the shortest "%.17g" form.  NaN is written "NaN"; infinities are never
 * written (they are written as NaN, the missing value).
 */
#ifndef BONEPOSE_NUM_H
#define BONEPOSE_NUM_H

#include <stddef.h>

#pragma GCC visibility push(default)

#define BP_NUM_DECIMALS 9
/* A buffer of this size holds any number bp_num_format() writes. */
#define BP_NUM_BUFSIZE 40

/*
 * Parse the len bytes at s (no NUL terminator needed) as a decimal number.
 * An empty field and NaN in any case are the missing value (NaN).
 * Returns BP_OK, BP_EPARSE (not a number) or BP_ERANGE (overflow, or an
 * infinity spelled out).
 */
int bp_num_parse(const char *s, size_t len, double *out);

/* Write v to buf (at least BP_NUM_BUFSIZE bytes); returns the length.
 * The text is not NUL-terminated unless you ask for it with
 * bp_num_format_z(). */
size_t bp_num_format(char *buf, double v);
size_t bp_num_format_z(char *buf, double v);

/* The value v becomes after a write/read round trip. */
double bp_num_quantize(double v);

#pragma GCC visibility pop

#endif
