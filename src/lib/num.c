/*
 * num.c - number parsing and printing for every stream (see num.h).
 *
 * Parsing: a Clinger fast path.  When the decimal significand has at most
 * 19 digits, fits in 2^53 and the decimal exponent is within +-22, the
 * value is one exactly rounded multiplication or division of two exactly
 * representable doubles, hence the same double strtod() returns.  Every
 * other spelling goes to strtod_l() with a C locale object.
 *
 * Printing: fixed point.  The integer part is taken exactly (trunc), the
 * fraction (exact too: v - trunc(v) has no rounding error) is scaled by
 * 1e9 and rounded to an integer, so the printed text is within 0.5e-9 (plus
 * one ulp of the fraction) of v.  This is several times faster than
 * printf("%.9f") and gives the same digits except at exact ties.
 */
#define _GNU_SOURCE
#include "bonepose/bonepose.h"

#include <errno.h>
#include <locale.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const double pow10_exact[23] = {
	1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
	1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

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
	char buf[512];
	char *end;
	double v;
	if (len >= sizeof buf)
		return BP_EPARSE;
	memcpy(buf, s, len);
	buf[len] = '\0';
	errno = 0;
	v = strtod_l(buf, &end, c_locale());
	if (end != buf + len)
		return BP_EPARSE;
	if (isinf(v))
		return BP_ERANGE;
	*out = v;
	return BP_OK;
}

int bp_num_parse(const char *s, size_t len, double *out)
{
	const char *p = s, *e = s + len;
	int neg = 0, nsig = 0, any = 0;
	uint64_t m = 0;
	int exp10 = 0;

	if (len == 0) {
		*out = NAN;
		return BP_OK;
	}
	if (*p == '-' || *p == '+') {
		neg = (*p == '-');
		p++;
	}
	/* Integer digits, then fraction digits; leading zeros are not
	 * significant, and only the first 19 significant digits are kept
	 * (more than that always takes the exact slow path). */
	while (p < e && *p >= '0' && *p <= '9') {
		any = 1;
		if (nsig || *p != '0') {
			if (nsig < 19)
				m = m * 10 + (uint64_t)(*p - '0');
			nsig++;
		}
		p++;
	}
	if (p < e && *p == '.') {
		p++;
		while (p < e && *p >= '0' && *p <= '9') {
			any = 1;
			if (nsig || *p != '0') {
				if (nsig < 19)
					m = m * 10 + (uint64_t)(*p - '0');
				nsig++;
			}
			exp10--;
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
		int eneg = 0, ev = 0, edig = 0;
		if (q < e && (*q == '-' || *q == '+')) {
			eneg = (*q == '-');
			q++;
		}
		while (q < e && *q >= '0' && *q <= '9') {
			if (ev < 100000)
				ev = ev * 10 + (*q - '0');
			edig++;
			q++;
		}
		if (!edig)
			return BP_EPARSE;
		exp10 += eneg ? -ev : ev;
		p = q;
	}
	if (p != e)
		return BP_EPARSE;
	if (nsig > 19 || m > ((uint64_t)1 << 53) || exp10 < -22 || exp10 > 22)
		return parse_slow(s, len, out);
	{
		double v = (double)m;
		if (exp10 < 0)
			v /= pow10_exact[-exp10];
		else
			v *= pow10_exact[exp10];
		*out = neg ? -v : v;
	}
	return BP_OK;
}

static const char digits2[201] =
	"00010203040506070809101112131415161718192021222324252627282930313233"
	"34353637383940414243444546474849505152535455565758596061626364656667"
	"6869707172737475767778798081828384858687888990919293949596979899";

/* Write the decimal digits of u (u > 0 or u == 0) ending at end; returns
 * the start. */
static char *utoa_rev(char *end, uint64_t u)
{
	while (u >= 100) {
		unsigned d = (unsigned)(u % 100) * 2;
		u /= 100;
		*--end = digits2[d + 1];
		*--end = digits2[d];
	}
	if (u >= 10) {
		unsigned d = (unsigned)u * 2;
		*--end = digits2[d + 1];
		*--end = digits2[d];
	} else {
		*--end = (char)('0' + u);
	}
	return end;
}

size_t bp_num_format(char *buf, double v)
{
	char tmp[BP_NUM_BUFSIZE];
	char *end = tmp + sizeof tmp, *start;
	double a, ip, fp;
	uint64_t iu, fu;
	int neg;
	size_t n;

	if (!isfinite(v)) {
		memcpy(buf, "NaN", 3);
		return 3;
	}
	neg = signbit(v) != 0;
	a = neg ? -v : v;
	if (a >= 9.2e18) {
		int k = snprintf(buf, BP_NUM_BUFSIZE, "%.17g", v);
		return (size_t)k;
	}
	ip = trunc(a);
	fp = a - ip;                 /* exact */
	iu = (uint64_t)ip;
	fu = (uint64_t)llround(fp * 1e9);
	if (fu >= 1000000000u) {     /* the fraction rounded up to 1 */
		fu -= 1000000000u;
		iu++;
	}
	if (fu) {
		int i, nd = 9;
		while (fu % 10 == 0) {
			fu /= 10;
			nd--;
		}
		for (i = 0; i < nd; i++) {
			*--end = (char)('0' + fu % 10);
			fu /= 10;
		}
		*--end = '.';
	}
	start = utoa_rev(end, iu);
	if (neg && (iu || end != tmp + sizeof tmp))
		*--start = '-';
	n = (size_t)(tmp + sizeof tmp - start);
	memcpy(buf, start, n);
	return n;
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
