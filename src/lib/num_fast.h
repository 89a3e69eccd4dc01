/*
 * num_fast.h - the inline fast paths of num.c, shared with stream.c's row
 * reader and writer (private to libbonepose; the public API is num.h).
 *
 * bp_num_scan_fast() parses a plain decimal number ([+-]digits[.digits]
 * [e[+-]digits], at most 19 significant digits, significand <= 2^53,
 * decimal exponent within +-22) starting at p and stops at the first byte
 * that cannot continue it.  In that range the value is one correctly
 * rounded multiplication or division of two exactly representable doubles
 * (Clinger 1990), hence bit-identical to strtod().  Anything else returns
 * NULL and the caller takes the exact, validating path (bp_num_parse()).
 *
 * bp_num_format_fast() is the fixed-point printer described in num.h.
 */
#ifndef BONEPOSE_NUM_FAST_H
#define BONEPOSE_NUM_FAST_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "bonepose/num.h"

extern const double bp_num_pow10_exact_[23];
extern const char bp_num_digits2_[201];
extern const uint64_t bp_num_pow10u_[20];
extern const double bp_num_sign_[2];
size_t bp_num_format_big_(char *buf, double v);

#define BP_ISDIGIT_(c) ((unsigned)((unsigned char)(c) - '0') < 10u)

#if defined(__GNUC__)
#define BP_INLINE_ static inline __attribute__((always_inline))
#else
#define BP_INLINE_ static inline
#endif

#if defined(__GNUC__) && defined(__BYTE_ORDER__) && \
	__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
#define BP_SWAR_ 1
/* Eight ASCII digits at once (little-endian load): the bytes are all
 * '0'..'9' when every high nibble is 3 and adding 6 carries into none. */
BP_INLINE_ int bp_num_is8_(uint64_t x)
{
	return ((x & 0xF0F0F0F0F0F0F0F0ULL) |
	        (((x + 0x0606060606060606ULL) & 0xF0F0F0F0F0F0F0F0ULL) >> 4)) ==
	       0x3333333333333333ULL;
}
/* Their value: pairs, then quads, then the eight, by multiply-and-shift
 * (the first byte is the most significant digit). */
BP_INLINE_ uint64_t bp_num_val8_(uint64_t x)
{
	x -= 0x3030303030303030ULL;
	x = (x * 10) + (x >> 8);                   /* pairs in bytes 0,2,4,6 */
	x = (((x & 0x000000FF000000FFULL) * (100 + (1000000ULL << 32))) +
	     (((x >> 16) & 0x000000FF000000FFULL) * (1 + (10000ULL << 32)))) >>
	    32;
	return x;
}
/* A mask with the high bit of every byte of x that is not '0'..'9'
 * (no carries between bytes). */
BP_INLINE_ uint64_t bp_num_nondigit_(uint64_t x)
{
	const uint64_t hi = 0x8080808080808080ULL;
	uint64_t y = x & 0x7F7F7F7F7F7F7F7FULL;
	uint64_t ge30 = (y + 0x5050505050505050ULL) & hi;
	uint64_t ge3a = (y + 0x4646464646464646ULL) & hi;
	return (x & hi) | (ge30 ^ hi) | ge3a;
}
/* The number of leading digit bytes of x (0..8). */
BP_INLINE_ int bp_num_ndig_(uint64_t x)
{
	uint64_t m = bp_num_nondigit_(x);
	return m ? __builtin_ctzll(m) >> 3 : 8;
}
/* The value of the first k (1..8) digit bytes of x. */
BP_INLINE_ uint64_t bp_num_valk_(uint64_t x, int k)
{
	int sh = 8 * (8 - k);
	uint64_t d = (x << sh) - (0x3030303030303030ULL << sh);
	d = (d * 10) + (d >> 8);
	return (((d & 0x000000FF000000FFULL) * (100 + (1000000ULL << 32))) +
	        (((d >> 16) & 0x000000FF000000FFULL) * (1 + (10000ULL << 32)))) >>
	       32;
}
/* The eight decimal digits of a < 10^8 as bytes 0..9, the first digit
 * in byte 0: halves, pairs, digits, by multiply-and-shift in lanes. */
BP_INLINE_ uint64_t bp_num_dig8_(uint32_t a)
{
	uint64_t v = (uint64_t)(a / 10000u) | ((uint64_t)(a % 10000u) << 32);
	uint64_t q = ((v * 5243u) >> 19) & 0x0000007F0000007FULL; /* /100 */
	v = q | ((v - q * 100u) << 16);
	q = ((v * 103u) >> 10) & 0x000F000F000F000FULL;            /* /10 */
	return q | ((v - q * 10u) << 8);
}
#else
#define BP_SWAR_ 0
#endif

/* Append the digits at *pp to m (8 at a time where possible). */
BP_INLINE_ const char *bp_num_digits_(const char *p, const char *e,
                                      uint64_t *mp)
{
	uint64_t m = *mp;
#if BP_SWAR_
	while (e - p >= 8) {
		uint64_t x;
		memcpy(&x, p, 8);
		if (!bp_num_is8_(x))
			break;
		m = m * 100000000u + bp_num_val8_(x);
		p += 8;
	}
#endif
	while (p < e && BP_ISDIGIT_(*p)) {
		m = m * 10 + (uint64_t)(*p - '0');
		p++;
	}
	*mp = m;
	return p;
}

BP_INLINE_ const char *bp_num_scan_scalar_(const char *p, const char *e,
                                              double *out)
{
	const char *start, *d0, *f0;
	uint64_t m = 0;
	long nd, exp10 = 0;
	int neg = 0;
	double v;

	if (p < e && (*p == '-' || *p == '+')) {
		neg = (*p == '-');
		p++;
	}
	start = p;
	while (p < e && *p == '0')
		p++;
	d0 = p;
	p = bp_num_digits_(p, e, &m);
	nd = (long)(p - d0);
	if (p < e && *p == '.') {
		const char *f1;
		f0 = ++p;
		if (nd == 0)            /* 0.000ddd: leading zeros again */
			while (p < e && *p == '0')
				p++;
		f1 = p;
		p = bp_num_digits_(p, e, &m);
		nd += (long)(p - f1);
		exp10 = -(long)(p - f0);
		if (p == f0 && f0 - 1 == start)
			return NULL;        /* "." or "-." : no digit at all */
	} else if (p == start) {
		return NULL;            /* no digit */
	}
	if (nd > 19)
		return NULL;
	if (p < e && (*p == 'e' || *p == 'E')) {
		const char *q = p + 1;
		long ev = 0;
		int eneg = 0;
		if (q < e && (*q == '-' || *q == '+')) {
			eneg = (*q == '-');
			q++;
		}
		if (!(q < e && BP_ISDIGIT_(*q)))
			return NULL;
		while (q < e && BP_ISDIGIT_(*q)) {
			if (ev < 100000)
				ev = ev * 10 + (*q - '0');
			q++;
		}
		exp10 += eneg ? -ev : ev;
		p = q;
	}
	if (m > ((uint64_t)1 << 53) || exp10 < -22 || exp10 > 22)
		return NULL;
	v = (double)m;
	if (exp10 < 0)
		v /= bp_num_pow10_exact_[-exp10];
	else
		v *= bp_num_pow10_exact_[exp10];
	*out = neg ? -v : v;
	return p;
}

/*
 * Is s[0..n) exactly the text bp_num_format() writes for the value it
 * parses to?  Canonical: "NaN", or an optional '-', an integer part of 1
 * to 6 digits without leading zeros, and optionally '.' and 1 to 9
 * decimals, the last not 0; not "-0".  Such a decimal D is below 1e6 in
 * magnitude, so the double d nearest to it is within half an ulp (at most
 * 2^-34, less than 0.5e-9) of D, and the printer's correctly rounded 9
 * decimals of d, trailing zeros dropped, are D again.
 */
BP_INLINE_ int bp_num_canonical_(const char *s, size_t n)
{
	size_t i = 0, k;
	if (n == 3 && s[0] == 'N' && s[1] == 'a' && s[2] == 'N')
		return 1;
	if (n > 17 || n == 0)
		return 0;
	if (s[0] == '-') {
		i = 1;
		if (n == 2 && s[1] == '0')
			return 0;
	}
	k = i;
	while (i < n && BP_ISDIGIT_(s[i]))
		i++;
	k = i - k; /* integer digits */
	if (k == 0 || k > 6 || (k > 1 && s[i - k] == '0'))
		return 0;
	if (i == n)
		return 1;
	if (s[i] != '.')
		return 0;
	k = ++i;
	while (i < n && BP_ISDIGIT_(s[i]))
		i++;
	return i == n && i - k >= 1 && i - k <= 9 && s[n - 1] != '0';
}

/* The scalar scan, and whether the number it scanned is canonical. */
BP_INLINE_ const char *bp_num_scan_scalar_c_(const char *p, const char *e,
                                             double *out, int *canon)
{
	const char *q = bp_num_scan_scalar_(p, e, out);
	*canon = q ? bp_num_canonical_(p, (size_t)(q - p)) : 0;
	return q;
}

/*
 * The common case without a loop or a data-dependent branch per digit:
 * integer part and fraction of at most 8 digits each (9 + more digits of
 * fraction continue byte by byte), no exponent, at most 19 digits in all
 * (leading zeros counted, which only sends more cases to the scalar scan).
 * Needs 8 readable bytes at the integer part and at the fraction; what the
 * number does not cover is looked at only through the non-digit mask.
 */
BP_INLINE_ const char *bp_num_scan_fast_c(const char *p, const char *e,
                                           double *out, int *canon)
{
#if BP_SWAR_
	const char *s0 = p;
	uint64_t x, m;
	int k, j = 0, neg, dot, lead0;
	double v;
	if (e - p < 9)
		return bp_num_scan_scalar_c_(s0, e, out, canon);
	neg = (*p == '-');           /* no branch: signs are coin tosses */
	p += neg;
	if (e - p < 8)
		return bp_num_scan_scalar_c_(s0, e, out, canon);
	memcpy(&x, p, 8);
	k = bp_num_ndig_(x);
	if (k == 0 || k == 8)
		return bp_num_scan_scalar_c_(s0, e, out, canon);
	lead0 = (k > 1) & (*p == '0');
	m = bp_num_valk_(x, k);
	p += k;
	dot = (*p == '.');
	if (dot) {
		p++;
		if (e - p < 8)
			return bp_num_scan_scalar_c_(s0, e, out, canon);
		memcpy(&x, p, 8);
		j = bp_num_ndig_(x);
		if (j) {
			m = m * bp_num_pow10u_[j] + bp_num_valk_(x, j);
			p += j;
			if (j == 8)
				while (p < e && BP_ISDIGIT_(*p)) {
					m = m * 10 + (uint64_t)(*p - '0');
					p++;
					j++;
				}
		}
	}
	if ((p < e && (*p == 'e' || *p == 'E')) || k + j > 19 ||
	    m > ((uint64_t)1 << 53) || j > 22)
		return bp_num_scan_scalar_c_(s0, e, out, canon);
	v = (double)m / bp_num_pow10_exact_[j];
	/* times +-1 (exact, and -0 for "-0"): a compiler turns ?: into a
	 * branch here, mispredicted when signs are coin tosses */
	*out = v * bp_num_sign_[neg];
	/* Canonical (bp_num_canonical_()), from what the scan saw. */
	*canon = (k <= 6) & !lead0 &
	         (dot ? (j >= 1) & (j <= 9) & (p[-1] != '0')
	              : !(neg & (m == 0)));
	return p;
#else
	return bp_num_scan_scalar_c_(p, e, out, canon);
#endif
}

/* bp_num_scan_fast_c() without the canonical flag. */
BP_INLINE_ const char *bp_num_scan_fast(const char *p, const char *e,
                                        double *out)
{
	int canon;
	return bp_num_scan_fast_c(p, e, out, &canon);
}

BP_INLINE_ size_t bp_num_format_fast(char *buf, double v)
{
	char *p = buf, *q;
	double a, x;
	uint64_t iu, fu;
	int n;

	if (!isfinite(v)) {
		memcpy(buf, "NaN", 3);
		return 3;
	}
	a = fabs(v);
	if (a >= 9.2e18)
		return bp_num_format_big_(buf, v);
	iu = (uint64_t)(int64_t)a;           /* trunc: exact, a < 2^63 */
	x = (a - (double)iu) * 1e9;          /* the fraction is exact */
	fu = (uint64_t)(int64_t)x;
	{
		double rem = x - (double)fu; /* exact: x < 2^30 */
		fu += (uint64_t)(rem > 0.5);   /* no branch: it is a coin toss */
		if (rem == 0.5) {
			/* x may be a rounded product: the exact residual
			 * decides, and an exact tie goes to even (as printf's
			 * "%.9f" does), so that the digits are exactly those
			 * of "%.9f". */
			double res = fma(a - (double)iu, 1e9, -x);
			if (res > 0 || (res == 0 && (fu & 1)))
				fu++;
		}
	}
	if (fu >= 1000000000u) {             /* the fraction rounded up to 1 */
		fu -= 1000000000u;
		iu++;
	}
	/* The sign, without a branch: written always, kept if negative and
	 * not rounded to zero (no "-0"). */
	*p = '-';
	p += (int)(v < 0) & (int)((iu | fu) != 0);
#if BP_SWAR_
	if (iu < 100000000u) {
		/* Branch-free: 8 digit bytes stored at once, the leading zeros
		 * shifted out (the bytes past the number are overwritten or
		 * lie beyond the returned length). */
		uint64_t w = bp_num_dig8_((uint32_t)iu);
		int nz = w ? __builtin_ctzll(w) >> 3 : 7;
		w >>= 8 * nz;
		w += 0x3030303030303030ULL;
		memcpy(p, &w, 8);
		p += 8 - nz;
		if (fu) {
			unsigned d9 = (unsigned)(fu % 10u);
			uint64_t f = bp_num_dig8_((uint32_t)(fu / 10u));
			uint64_t fz = f + 0x3030303030303030ULL;
			p[0] = '.';
			memcpy(p + 1, &fz, 8);
			p[9] = (char)('0' + d9);
			p += d9 ? 10 : 9 - (__builtin_clzll(f) >> 3);
		}
		return (size_t)(p - buf);
	}
#endif
	n = 1;
	while (n < 20 && iu >= bp_num_pow10u_[n])
		n++;
	q = p + n;
	while (iu >= 100) {
		unsigned d = (unsigned)(iu % 100) * 2;
		iu /= 100;
		*--q = bp_num_digits2_[d + 1];
		*--q = bp_num_digits2_[d];
	}
	if (iu >= 10) {
		unsigned d = (unsigned)iu * 2;
		*--q = bp_num_digits2_[d + 1];
		*--q = bp_num_digits2_[d];
	} else {
		*--q = (char)('0' + iu);
	}
	p += n;
	if (fu) {
		/* digits 1-5 and 6-9 of the fraction, independently */
		unsigned hi = (unsigned)(fu / 10000u);   /* < 100000 */
		unsigned lo = (unsigned)(fu % 10000u);
		unsigned h2 = hi / 100u, l2 = lo / 100u;
		p[0] = '.';
		p[1] = (char)('0' + h2 / 100u);
		memcpy(p + 2, bp_num_digits2_ + 2 * (h2 % 100u), 2);
		memcpy(p + 4, bp_num_digits2_ + 2 * (hi % 100u), 2);
		memcpy(p + 6, bp_num_digits2_ + 2 * l2, 2);
		memcpy(p + 8, bp_num_digits2_ + 2 * (lo % 100u), 2);
		p += 10;
		while (p[-1] == '0')
			p--;
	}
	return (size_t)(p - buf);
}

#endif
