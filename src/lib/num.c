/*
 * num.c - number parsing and printing for every stream (see num.h).
 *
 * Parsing: a Clinger fast path (bp_num_scan_fast() in num_fast.h).  When
 * the decimal significand has at most 19 digits, fits in 2^53 and the
 * decimal exponent is within +-22, the value is one exactly rounded
 * multiplication or division of two exactly representable doubles, hence
 * the same double strtod() returns.  Every other spelling is validated
 * here and goes to strtod_l() with a C locale object.
 *
 * Printing: fixed point (bp_num_format_fast()).  The integer part is taken
 * exactly (truncation), the fraction (exact too: v - trunc(v) has no
 * rounding error) is scaled by 1e9 and rounded to an integer, so the
 * printed text is within 0.5e-9 of v.  When the scaled fraction lands on
 * exactly .5, fma() gives the exact residual of the product, and an exact
 * tie goes to even: the digits are those of printf("%.9f") (trailing zeros
 * removed), at a tenth of its cost.  |v| >= 9.2e18 is printed "%.17g" in the C
 * locale.
 */
#define _GNU_SOURCE
#include "bonepose/error.h"
#include "bonepose/num.h"
#include "num_fast.h"

#include <errno.h>
#include <locale.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const double bp_num_pow10_exact_[23] = {
	1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
	1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

const double bp_num_sign_[2] = {1.0, -1.0};

const uint64_t bp_num_pow10u_[20] = {
	1ULL, 10ULL, 100ULL, 1000ULL, 10000ULL, 100000ULL, 1000000ULL,
	10000000ULL, 100000000ULL, 1000000000ULL, 10000000000ULL,
	100000000000ULL, 1000000000000ULL, 10000000000000ULL,
	100000000000000ULL, 1000000000000000ULL, 10000000000000000ULL,
	100000000000000000ULL, 1000000000000000000ULL,
	10000000000000000000ULL};

static int ieq(const char *s, size_t len, const char *word)
{
	size_t i;
	if (strlen(word) != len)
		return 0;
	for (i = 0; i < len; i++) {
		char c = s[i];
		if (c >= 'A' && c <= 'Z')
			c = (char)(c - 'A' + 'a');
		if (c != word[i])
			return 0;
	}
	return 1;
}

static locale_t c_locale(void)
{
	static locale_t loc;
	if (!loc)
		loc = newlocale(LC_ALL_MASK, "C", (locale_t)0);
	return loc;
}

/* The exact fallback: strtod_l on a NUL-terminated copy. */
static int parse_slow(const char *s, size_t len, double *out)
{
	char small[512], *buf = small;
	char *end;
	double v;
	int st = BP_OK;
	if (len >= sizeof small) {
		buf = malloc(len + 1);
		if (!buf)
			return BP_ENOMEM;
	}
	memcpy(buf, s, len);
	buf[len] = '\0';
	errno = 0;
	v = strtod_l(buf, &end, c_locale());
	if (end != buf + len)
		st = BP_EPARSE;
	else if (isinf(v))
		st = BP_ERANGE;
	else
		*out = v;
	if (buf != small)
		free(buf);
	return st;
}

/* The validating general path: the grammar of a decimal number
 * ([+-]digits[.digits][(e|E)[+-]digits], at least one digit), NaN
 * spellings, infinities (BP_ERANGE), and strtod_l() for the value. */
static int parse_general(const char *s, size_t len, double *out)
{
	const char *p = s, *e = s + len;
	int any = 0;

	if (p < e && (*p == '-' || *p == '+'))
		p++;
	while (p < e && BP_ISDIGIT_(*p)) {
		any = 1;
		p++;
	}
	if (p < e && *p == '.') {
		p++;
		while (p < e && BP_ISDIGIT_(*p)) {
			any = 1;
			p++;
		}
	}
	if (!any) {
		/* Not a decimal number: NaN spellings, or an error. */
		const char *q = s;
		size_t ql = len;
		if (*q == '-' || *q == '+') {
			q++;
			ql--;
		}
		if (ieq(q, ql, "nan")) {
			*out = NAN;
			return BP_OK;
		}
		if (ieq(q, ql, "inf") || ieq(q, ql, "infinity"))
			return BP_ERANGE;
		return BP_EPARSE;
	}
	if (p < e && (*p == 'e' || *p == 'E')) {
		const char *q = p + 1;
		if (q < e && (*q == '-' || *q == '+'))
			q++;
		if (!(q < e && BP_ISDIGIT_(*q)))
			return BP_EPARSE;
		while (q < e && BP_ISDIGIT_(*q))
			q++;
		p = q;
	}
	if (p != e)
		return BP_EPARSE;
	return parse_slow(s, len, out);
}

int bp_num_parse(const char *s, size_t len, double *out)
{
	const char *e = s + len;
	if (len == 0) {
		*out = NAN;
		return BP_OK;
	}
	if (bp_num_scan_fast(s, e, out) == e)
		return BP_OK;
	return parse_general(s, len, out);
}

const char bp_num_digits2_[201] =
	"00010203040506070809101112131415161718192021222324252627282930313233"
	"34353637383940414243444546474849505152535455565758596061626364656667"
	"6869707172737475767778798081828384858687888990919293949596979899";

/* |v| >= 9.2e18: "%.17g" (exact round trip), printed in the C locale
 * whatever the process's locale is. */
size_t bp_num_format_big_(char *buf, double v)
{
	locale_t old = uselocale(c_locale());
	int k = snprintf(buf, BP_NUM_BUFSIZE, "%.17g", v);
	uselocale(old);
	return k > 0 ? (size_t)k : 0;
}

size_t bp_num_format(char *buf, double v)
{
	return bp_num_format_fast(buf, v);
}

size_t bp_num_format_z(char *buf, double v)
{
	size_t n = bp_num_format(buf, v);
	buf[n] = '\0';
	return n;
}

double bp_num_quantize(double v)
{
	char buf[BP_NUM_BUFSIZE];
	double out;
	size_t n = bp_num_format(buf, v);
	if (bp_num_parse(buf, n, &out) != BP_OK)
		return NAN;
	return out;
}
