/*
 * c3d.c - the C3D reader of c3d.h: header, parameter section, point data
 * frame by frame.  Every byte read is bounds-checked against the buffer
 * or the file size first; a problem is reported with the byte offset (from
 * the start of the file) or the parameter it concerns.
 */
#include "bonepose/error.h"
#include "bonepose/strv.h"
#include "bonepose/c3d.h"
#include "bonepose/num.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#if FLT_MANT_DIG != 24 || FLT_MAX_EXP != 128
#error "float must be IEEE 754 binary32"
#endif

#define BLOCK 512L
#define MAX_PARAM_BLOCKS 255

struct param {
	char name[128];
	int group;           /* group number (positive) */
	int type;            /* -1 char, 1 byte, 2 int16, 4 float */
	int ndim;
	int dims[7];
	size_t nelem;        /* product of the dimensions (1 for a scalar) */
	size_t data;         /* offset of the data in the section buffer */
	size_t desc, desclen;/* its description's offset and length */
};

struct group {
	char name[128];
	int id;
	size_t desc, desclen;
};

struct bp_c3d {
	FILE *f;
	long long fsize;
	long long base;      /* byte offset of the header (0, or after the
	                        zero bytes some writers put first) */
	unsigned flags;      /* of bp_c3d_openf() */
	unsigned char *ps;   /* the parameter section */
	size_t pssize;
	size_t psused;       /* bytes of it that its records use */
	long long psoff;     /* its byte offset in the file */
	unsigned long complete; /* frames wholly in the file */
	char *trunc;         /* with BP_C3D_PARTIAL, the message of a file
	                        cut inside its frames, for the first frame
	                        that is not there */
	struct bp_strv warn; /* what the file gets wrong that was read
	                        past */
	struct param *par;
	size_t npar;
	struct group *grp;
	size_t ngrp;
	unsigned char *rec;  /* one frame's point data */
	unsigned char *arec; /* one frame's analog data (bp_c3d_read_analog) */
	struct bp_c3d_analog an; /* the ANALOG group, once bp_c3d_analog()
	                            has read it (an_state 1; -1 failed) */
	int an_state;
	unsigned char hdr[BLOCK]; /* the header block */
	struct bp_c3d_info info;
	char *name;          /* the file's name in messages */
	struct bp_error err; /* the last failure of bp_c3d_read_frame() */
};

static void say(char *msg, size_t n, const char *fmt, ...) BP_PRINTF(3, 4);
static void say(char *msg, size_t n, const char *fmt, ...)
{
	va_list ap;
	if (!msg || !n)
		return;
	va_start(ap, fmt);
	vsnprintf(msg, n, fmt, ap);
	va_end(ap);
}

/* ---- numbers in the processor's formats ------------------------------ */

static unsigned u16(int proc, const unsigned char *b)
{
	if (proc == BP_C3D_MIPS)
		return ((unsigned)b[0] << 8) | b[1];
	return ((unsigned)b[1] << 8) | b[0];
}

static int i16(int proc, const unsigned char *b)
{
	unsigned u = u16(proc, b);
	return u >= 32768u ? (int)u - 65536 : (int)u;
}

double bp_c3d_dec_float(const unsigned char b[4])
{
	/* VAX F: word 0 = b0 | b1 << 8 holds sign, 8-bit exponent (bias 128)
	 * and the top 7 fraction bits; word 1 the low 16 fraction bits.  The
	 * value is 0.1fff... (binary) x 2^(exp - 128). */
	uint32_t bits = ((uint32_t)b[1] << 24) | ((uint32_t)b[0] << 16) |
	                ((uint32_t)b[3] << 8) | (uint32_t)b[2];
	int e = (int)((bits >> 23) & 0xffu);
	double m;
	if (e == 0)
		return (bits >> 31) ? NAN : 0.0;
	m = ldexp((double)((bits & 0x7fffffu) | 0x800000u), e - 128 - 24);
	return (bits >> 31) ? -m : m;
}

static double f32(int proc, const unsigned char *b)
{
	uint32_t bits;
	float f;
	if (proc == BP_C3D_DEC)
		return bp_c3d_dec_float(b);
	if (proc == BP_C3D_MIPS)
		bits = ((uint32_t)b[0] << 24) | ((uint32_t)b[1] << 16) |
		       ((uint32_t)b[2] << 8) | (uint32_t)b[3];
	else
		bits = ((uint32_t)b[3] << 24) | ((uint32_t)b[2] << 16) |
		       ((uint32_t)b[1] << 8) | (uint32_t)b[0];
	memcpy(&f, &bits, sizeof f);
	return (double)f;
}

double bp_c3d_real(int processor, const unsigned char b[4])
{
	return f32(processor, b);
}

unsigned bp_c3d_word(int processor, const unsigned char b[2])
{
	return u16(processor, b);
}

/* ---- file access ----------------------------------------------------- */

static int read_at(struct bp_c3d *c, long long off, void *buf, size_t n,
                   const char *what, char *msg, size_t msgsize)
{
	if (off < 0 || off + (long long)n > c->fsize) {
		say(msg, msgsize,
		    "byte offset %lld: %s needs %zu bytes but the file has "
		    "only %lld (truncated or malformed file)",
		    off, what, n, c->fsize);
		return BP_ETRUNC;
	}
	if (fseeko(c->f, (off_t)off, SEEK_SET) != 0 ||
	    fread(buf, 1, n, c->f) != n) {
		say(msg, msgsize, "byte offset %lld: read error (%s)", off,
		    ferror(c->f) ? strerror(errno) : "unexpected end of file");
		return BP_EIO;
	}
	return BP_OK;
}

/* ---- the parameter section ------------------------------------------- */

static int name_eq(const char *a, const char *b)
{
	for (; *a && *b; a++, b++)
		if (toupper((unsigned char)*a) != toupper((unsigned char)*b))
			return 0;
	return *a == *b;
}

static const struct param *find_param(const struct bp_c3d *c,
                                      const char *group, const char *name)
{
	size_t i, j;
	for (i = 0; i < c->ngrp; i++) {
		if (!name_eq(c->grp[i].name, group))
			continue;
		for (j = 0; j < c->npar; j++)
			if (c->par[j].group == c->grp[i].id &&
			    name_eq(c->par[j].name, name))
				return &c->par[j];
	}
	return NULL;
}

static void copy_name(char *dst, const unsigned char *src, size_t n)
{
	size_t i;
	for (i = 0; i < n; i++)
		dst[i] = (src[i] >= 32 && src[i] < 127) ? (char)src[i] : '?';
	dst[n] = '\0';
}

/* The description whose length byte is at at (none when it runs past
 * the section). */
static void describe(const unsigned char *b, size_t size, size_t at,
                     size_t *desc, size_t *len)
{
	*desc = at + 1;
	*len = at < size ? b[at] : 0;
	if (at >= size || *len > size - *desc)
		*len = 0;
}

/* The record of a parameter (id > 0, its name alen bytes) at offset p of
 * the parameter section, appended to c->par (cap: its room). */
static int param_record(struct bp_c3d *c, size_t p, size_t alen, int id,
                        size_t *capp, char *msg, size_t msgsize)
{
	const unsigned char *b = c->ps;
	size_t q = p + 2 + alen, d, n = 1, k;
	long long at = c->psoff + (long long)p;
	struct param *pr;
	if (c->npar == *capp) {
		size_t nc = *capp ? 2 * *capp : 64;
		struct param *np = realloc(c->par, nc * sizeof *np);
		if (!np) {
			say(msg, msgsize, "out of memory");
			return BP_ENOMEM;
		}
		c->par = np;
		*capp = nc;
	}
	pr = &c->par[c->npar];
	copy_name(pr->name, b + p + 2, alen);
	pr->group = id;
	if (q + 4 > c->pssize) {
		say(msg, msgsize, "byte offset %lld: parameter %s "
		    "runs past the end of the parameter section",
		    at, pr->name);
		return BP_EPARSE;
	}
	pr->type = (signed char)b[q + 2];
	pr->ndim = b[q + 3];
	if (pr->type != -1 && pr->type != 1 && pr->type != 2 &&
	    pr->type != 4) {
		say(msg, msgsize, "byte offset %lld: parameter %s "
		    "has unknown data type %d", at + 2 + (long long)alen + 2,
		    pr->name, pr->type);
		return BP_EPARSE;
	}
	if (pr->ndim > 7) {
		say(msg, msgsize, "byte offset %lld: parameter %s "
		    "has %d dimensions (at most 7)",
		    at + 2 + (long long)alen + 3, pr->name, pr->ndim);
		return BP_EPARSE;
	}
	if (q + 4 + (size_t)pr->ndim > c->pssize) {
		say(msg, msgsize, "byte offset %lld: parameter %s: "
		    "dimensions run past the end of the parameter "
		    "section", at, pr->name);
		return BP_EPARSE;
	}
	for (k = 0; k < (size_t)pr->ndim; k++) {
		pr->dims[k] = b[q + 4 + k];
		n *= (size_t)pr->dims[k];
	}
	pr->nelem = n;
	pr->data = q + 4 + (size_t)pr->ndim;
	d = n * (size_t)(pr->type < 0 ? 1 : pr->type);
	if (d > c->pssize - pr->data) {
		say(msg, msgsize, "byte offset %lld: data of "
		    "parameter %s (%zu bytes) run past the end of the "
		    "parameter section", c->psoff + (long long)pr->data,
		    pr->name, d);
		return BP_EPARSE;
	}
	if (pr->data + d > c->psused)
		c->psused = pr->data + d;
	describe(b, c->pssize, pr->data + d, &pr->desc, &pr->desclen);
	c->npar++;
	return BP_OK;
}

static int parse_params(struct bp_c3d *c, char *msg, size_t msgsize)
{
	size_t p = 4, cap = 0, gcap = 0;
	const unsigned char *b = c->ps;
	int proc = c->info.processor;
	while (p + 2 <= c->pssize) {
		int nlen = (signed char)b[p], id = (signed char)b[p + 1];
		size_t alen = (size_t)(nlen < 0 ? -nlen : nlen), q;
		int off;
		long long at = c->psoff + (long long)p;
		if (nlen == 0 || id == 0) {
			c->psused = p + 2 > c->psused ? p + 2 : c->psused;
			break;
		}
		if (p + 2 + alen + 2 > c->pssize) {
			say(msg, msgsize, "byte offset %lld: parameter record runs "
			    "past the end of the parameter section", at);
			return BP_EPARSE;
		}
		q = p + 2 + alen;
		off = i16(proc, b + q);
		if (id < 0) {
			if (c->ngrp == gcap) {
				size_t nc = gcap ? 2 * gcap : 16;
				struct group *g = realloc(c->grp, nc * sizeof *g);
				if (!g)
					goto nomem;
				c->grp = g;
				gcap = nc;
			}
			copy_name(c->grp[c->ngrp].name, b + p + 2, alen);
			c->grp[c->ngrp].id = -id;
			describe(b, c->pssize, q + 2, &c->grp[c->ngrp].desc,
			         &c->grp[c->ngrp].desclen);
			c->ngrp++;
			if (q + 2 > c->psused)
				c->psused = q + 2;
		} else {
			int st = param_record(c, p, alen, id, &cap, msg, msgsize);
			if (st != BP_OK)
				return st;
		}
		if (off == 0)
			break;
		if (off < 0) {
			say(msg, msgsize, "byte offset %lld: negative offset %d to "
			    "the next parameter record", c->psoff + (long long)q, off);
			return BP_EPARSE;
		}
		p = q + (size_t)off;
	}
	return BP_OK;
nomem:
	say(msg, msgsize, "out of memory");
	return BP_ENOMEM;
}

/* The element i of a numeric parameter as a double. */
static double pnum(const struct bp_c3d *c, const struct param *p, size_t i)
{
	const unsigned char *d = c->ps + p->data;
	switch (p->type) {
	case 1:
		return (double)d[i];
	case 2:
		return (double)i16(c->info.processor, d + 2 * i);
	case 4:
		return f32(c->info.processor, d + 4 * i);
	default:
		return NAN;
	}
}

long bp_c3d_param_number(const struct bp_c3d *c, const char *group,
                         const char *name, double *v)
{
	const struct param *p = find_param(c, group, name);
	if (!p || p->type < 0)
		return -1;
	if (v)
		*v = p->nelem ? pnum(c, p, 0) : NAN;
	return (long)p->nelem;
}

/* Row r (of dims[0] characters) of a character parameter, trimmed. */
static size_t prow(const struct bp_c3d *c, const struct param *p, size_t r,
                   char *buf, size_t bufsize)
{
	size_t w = p->ndim ? (size_t)p->dims[0] : 1, n, i;
	const unsigned char *s = c->ps + p->data + r * w;
	n = w < bufsize - 1 ? w : bufsize - 1;
	for (i = 0; i < n; i++)
		buf[i] = (char)s[i];
	while (n > 0 && (buf[n - 1] == ' ' || buf[n - 1] == '\0'))
		n--;
	buf[n] = '\0';
	return strlen(buf);
}

long bp_c3d_param_string(const struct bp_c3d *c, const char *group,
                         const char *name, char *buf, size_t bufsize)
{
	const struct param *p = find_param(c, group, name);
	if (!p || p->type != -1 || !bufsize)
		return -1;
	if (p->nelem == 0) {
		buf[0] = '\0';
		return 0;
	}
	return (long)prow(c, p, 0, buf, bufsize);
}

long bp_c3d_param_row(const struct bp_c3d *c, const char *group,
                      const char *name, size_t row, char *buf,
                      size_t bufsize)
{
	const struct param *p = find_param(c, group, name);
	size_t w, rows;
	if (!p || p->type != -1 || !bufsize)
		return -1;
	w = p->ndim ? (size_t)p->dims[0] : 1;
	rows = w ? p->nelem / w : 0;
	if (row >= rows)
		return -1;
	return (long)prow(c, p, row, buf, bufsize);
}

/* ---- labels ---------------------------------------------------------- */

/* Sorting helpers of unique_labels(). */
static char *const *sort_labels;
static int cmp_label_idx(const void *a, const void *b)
{
	size_t i = *(const size_t *)a, j = *(const size_t *)b;
	int c = strcmp(sort_labels[i], sort_labels[j]);
	return c ? c : (i < j ? -1 : i > j);
}
static int cmp_label(const void *a, const void *b)
{
	return strcmp(*(char *const *)a, *(char *const *)b);
}

/*
 * Make the names unique: the second, third ... point of a repeated label
 * gets "_2", "_3", ... in file order, skipping any suffixed name that is
 * itself a label of the file (A, A, A_2 gives A, A_3, A_2).  Sorting keeps
 * this n log n for the 65535 points a file may have.  Each label has room
 * for 16 more bytes.
 */
static int unique_labels(char **lab, size_t n)
{
	size_t *idx = malloc((n + 1) * sizeof *idx), i, g;
	char **sorted = malloc((n + 1) * sizeof *sorted);
	int *suf = calloc(n + 1, sizeof *suf);
	if (!idx || !sorted || !suf) {
		free(idx);
		free(sorted);
		free(suf);
		return BP_ENOMEM;
	}
	for (i = 0; i < n; i++) {
		idx[i] = i;
		sorted[i] = lab[i];
	}
	sort_labels = lab;
	qsort(idx, n, sizeof *idx, cmp_label_idx);
	qsort(sorted, n, sizeof *sorted, cmp_label);
	for (g = 0; g < n;) {
		size_t e = g + 1;
		int k = 2;
		while (e < n && strcmp(lab[idx[e]], lab[idx[g]]) == 0)
			e++;
		for (i = g + 1; i < e; i++) {
			char cand[300], *cp = cand;
			for (;; k++) {
				snprintf(cand, sizeof cand, "%s_%d", lab[idx[i]], k);
				if (!bsearch(&cp, sorted, n, sizeof *sorted,
				             cmp_label))
					break;
			}
			suf[idx[i]] = k++;
		}
		g = e;
	}
	for (i = 0; i < n; i++)
		if (suf[i])
			snprintf(lab[i] + strlen(lab[i]), 16, "_%d", suf[i]);
	free(idx);
	free(sorted);
	free(suf);
	return BP_OK;
}

static int add_labels(struct bp_c3d *c, char *msg, size_t msgsize)
{
	size_t np = c->info.npoints, got = 0, i;
	int k;
	c->info.labels = calloc(np ? np : 1, sizeof *c->info.labels);
	if (!c->info.labels)
		goto nomem;
	for (k = 1; got < np && k < 1000; k++) {
		char pname[16];
		const struct param *p;
		size_t rows, w;
		if (k == 1)
			strcpy(pname, "LABELS");
		else
			snprintf(pname, sizeof pname, "LABELS%d", k);
		p = find_param(c, "POINT", pname);
		if (!p)
			break;
		if (p->type != -1) {
			say(msg, msgsize, "parameter POINT:%s is not of type "
			    "character", pname);
			return BP_EPARSE;
		}
		w = p->ndim ? (size_t)p->dims[0] : 1;
		rows = w ? p->nelem / w : 0;
		for (i = 0; i < rows && got < np; i++) {
			char buf[256], *s;
			prow(c, p, i, buf, sizeof buf);
			for (s = buf; *s; s++)
				if ((unsigned char)*s <= ' ' || *s == 127)
					*s = '_';
			if (!buf[0])
				snprintf(buf, sizeof buf, "P%zu", got + 1);
			c->info.labels[got] = malloc(strlen(buf) + 16);
			if (!c->info.labels[got])
				goto nomem;
			strcpy(c->info.labels[got], buf);
			got++;
		}
	}
	for (; got < np; got++) {
		c->info.labels[got] = malloc(24);
		if (!c->info.labels[got])
			goto nomem;
		snprintf(c->info.labels[got], 24, "P%zu", got + 1);
	}
	if (unique_labels(c->info.labels, np) != BP_OK)
		goto nomem;
	return BP_OK;
nomem:
	say(msg, msgsize, "out of memory");
	return BP_ENOMEM;
}

/* ---- open ------------------------------------------------------------ */

static int units_mm(const char *u, double *mm)
{
	static const struct {
		const char *name;
		double mm;
	} tab[] = {{"mm", 1}, {"millimeters", 1}, {"millimetres", 1},
	           {"cm", 10}, {"m", 1000}, {"meters", 1000},
	           {"metres", 1000}, {"in", 25.4}, {"inch", 25.4},
	           {"inches", 25.4}, {"", 1}};
	size_t i;
	for (i = 0; i < sizeof tab / sizeof tab[0]; i++)
		if (name_eq(u, tab[i].name)) {
			*mm = tab[i].mm;
			return 1;
		}
	return 0;
}

/* Note something the file gets wrong that the reader reads past (the
 * program says it as a warning).  BP_OK or BP_ENOMEM. */
static int note(struct bp_c3d *c, const char *fmt, ...) BP_PRINTF(2, 3);
static int note(struct bp_c3d *c, const char *fmt, ...)
{
	char buf[BP_ERROR_MAX];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	return bp_strv_push(&c->warn, buf);
}

#define NOTE_OR_FAIL(args)                          \
	do {                                        \
		if (note args != BP_OK) {           \
			say(msg, msgsize, "out of memory"); \
			return BP_ENOMEM;           \
		}                                   \
	} while (0)

/*
 * The header block, at the file's start or, in files that some writers
 * begin with a run of zero bytes (ezc3d reads them), after those: c->base
 * is then its offset, and every offset of the file counts from it.  *key
 * is 1 when the header's key byte is right (0x50).
 */
static int read_header(struct bp_c3d *c, int *key, char *msg, size_t msgsize)
{
	unsigned char *h = c->hdr;
	int st;
	if ((st = read_at(c, 0, h, (size_t)BLOCK, "the header block", msg,
	                  msgsize)) != BP_OK)
		return st;
	*key = h[1] == 0x50;
	if (h[0] == 0 && h[1] == 0) {
		/* Find the first byte that is not zero, 64 KB at a time. */
		enum { CHUNK = 65536 };
		unsigned char *b = malloc(CHUNK);
		long long off = 0, z = -1;
		if (!b) {
			say(msg, msgsize, "out of memory");
			return BP_ENOMEM;
		}
		while (z < 0 && off < c->fsize) {
			size_t n = c->fsize - off < CHUNK ? (size_t)(c->fsize - off)
			                                  : (size_t)CHUNK, i;
			if ((st = read_at(c, off, b, n, "the header block", msg,
			                  msgsize)) != BP_OK) {
				free(b);
				return st;
			}
			for (i = 0; i < n && z < 0; i++)
				if (b[i])
					z = off + (long long)i;
			off += (long long)n;
		}
		free(b);
		if (z > 0 && z + BLOCK <= c->fsize &&
		    read_at(c, z, h, (size_t)BLOCK, "the header block", msg,
		            msgsize) == BP_OK && h[1] == 0x50) {
			c->base = z;
			*key = 1;
			NOTE_OR_FAIL((c, "byte offset 0: the file starts with %lld "
			              "zero bytes, then a C3D header: read as a C3D "
			              "file from byte offset %lld", z, z));
		} else if ((st = read_at(c, 0, h, (size_t)BLOCK,
		                         "the header block", msg, msgsize)) != BP_OK) {
			return st;
		}
	}
	return BP_OK;
}

/* Whether the 4 bytes at block blk (from 1) after the base are a
 * parameter section's header: its processor byte.  84, 85, 86 (Intel,
 * DEC, MIPS): *proc that processor; 1, 2, 3 (the same without the 83
 * that the specification adds, which BTK reads): *proc too and *bare 1. */
static int param_header_at(struct bp_c3d *c, long blk, int *proc, int *bare)
{
	unsigned char ph[4];
	long long off = c->base + (long long)(blk - 1) * BLOCK;
	if (blk < 2 || off + 4 > c->fsize ||
	    read_at(c, off, ph, 4, "", NULL, 0) != BP_OK)
		return 0;
	*bare = ph[3] >= 1 && ph[3] <= 3;
	*proc = *bare ? ph[3] : (int)ph[3] - 83;
	return *proc >= BP_C3D_INTEL && *proc <= BP_C3D_MIPS;
}

/*
 * The parameter section: where byte 0 says, or, when that block holds no
 * parameter section (a pointer of 0, or one that is wrong), block 2, the
 * block after the header, where every writer puts it.  Its first two
 * bytes are ignored, as the specification says (they are meaningful only
 * as a file's first word); its block count is the least it is: a section
 * whose records run on past it is read to its last record.
 */
/* The block of the parameter section (*blkp, the header's word at
 * first), its processor type *proc and whether that byte was bare: the
 * header's block, or block 2 where the header's holds no section (a
 * note); the file is no C3D file when the key byte is wrong too. */
static int section_block(struct bp_c3d *c, int key, long *blkp, int *proc,
                         int *bare, char *msg, size_t msgsize)
{
	const unsigned char *h = c->hdr;
	long long at0 = c->base;
	int st;
	if (!param_header_at(c, *blkp, proc, bare)) {
		if (!key) {
			say(msg, msgsize, "byte offset %lld: not a C3D file (key byte "
			    "is 0x%02x, expected 0x50)", at0 + 1, h[1]);
			return BP_EPARSE;
		}
		if (*blkp == 2 || !param_header_at(c, 2, proc, bare)) {
			unsigned char b = 0;
			long long off = at0 + (long long)(*blkp - 1) * BLOCK + 3;
			if (*blkp < 2) {
				say(msg, msgsize, "byte offset %lld: parameter section "
				    "block %ld is impossible (at least 2), and block 2 "
				    "holds no parameter section", at0, *blkp);
				return BP_EPARSE;
			}
			if ((st = read_at(c, off, &b, 1, "the parameter section "
			                  "header", msg, msgsize)) != BP_OK)
				return st;
			say(msg, msgsize, "byte offset %lld: processor type %d unknown "
			    "(84 Intel, 85 DEC, 86 MIPS)", off, b);
			return BP_EPARSE;
		}
		NOTE_OR_FAIL((c, "byte offset %lld: the parameter section is said "
		              "to start at block %ld, %s; block 2 holds one: read "
		              "from there", at0, *blkp,
		              *blkp < 2 ? "which is impossible" : "which holds none"));
		*blkp = 2;
	} else if (*bare && !key) {
		/* A bad key byte and a bare processor byte: no C3D file. */
		say(msg, msgsize, "byte offset %lld: not a C3D file (key byte is "
		    "0x%02x, expected 0x50)", at0 + 1, h[1]);
		return BP_EPARSE;
	}
	return BP_OK;
}

static int read_params(struct bp_c3d *c, int key, char *msg, size_t msgsize)
{
	const unsigned char *h = c->hdr;
	long blk = h[0], datablk;
	int proc = 0, bare = 0, st;
	size_t stated, limit;
	long long at0 = c->base;
	if ((st = section_block(c, key, &blk, &proc, &bare, msg, msgsize)) !=
	    BP_OK)
		return st;
	c->psoff = at0 + (long long)(blk - 1) * BLOCK;
	c->info.processor = proc;
	if (bare)
		NOTE_OR_FAIL((c, "byte offset %lld: processor type %d, read as %d "
		              "(%s)", c->psoff + 3, proc, proc + 83,
		              proc == BP_C3D_INTEL ? "Intel" :
		              proc == BP_C3D_DEC ? "DEC" : "MIPS"));
	{
		unsigned char n;
		if ((st = read_at(c, c->psoff + 2, &n, 1, "the parameter section "
		                  "header", msg, msgsize)) != BP_OK)
			return st;
		stated = n;
	}
	/* The section as it says it is; if its records run on past that
	 * (or it says it has no blocks), again up to the data (when the
	 * header says where they start) or 255 blocks, the most a section
	 * can say it has. */
	datablk = (long)u16(proc, h + 16);
	limit = (size_t)(datablk > blk ? datablk - blk : MAX_PARAM_BLOCKS) * BLOCK;
	if (stated * BLOCK > limit)
		limit = stated * BLOCK;
	if ((long long)limit > c->fsize - c->psoff)
		limit = (size_t)(c->fsize - c->psoff);
	c->ps = malloc(limit ? limit : 1);
	if (!c->ps) {
		say(msg, msgsize, "out of memory");
		return BP_ENOMEM;
	}
	if ((st = read_at(c, c->psoff, c->ps, limit, "the parameter section",
	                  msg, msgsize)) != BP_OK)
		return st;
	c->pssize = stated * BLOCK < limit ? stated * BLOCK : limit;
	st = c->pssize ? parse_params(c, msg, msgsize) : BP_EPARSE;
	if (st == BP_EPARSE && limit > c->pssize) {
		/* On a second failure, the first one is told. */
		char first[BP_ERROR_MAX];
		if (c->pssize)
			snprintf(first, sizeof first, "%s", msg);
		else
			snprintf(first, sizeof first, "byte offset %lld: the "
			         "parameter section has 0 blocks", c->psoff + 2);
		c->ngrp = c->npar = 0;
		c->psused = 0;
		c->pssize = limit;
		st = parse_params(c, msg, msgsize);
		if (st == BP_EPARSE)
			say(msg, msgsize, "%s", first);
		if (st != BP_OK)
			return st;
		NOTE_OR_FAIL((c, "byte offset %lld: the parameter section says it "
		              "has %zu block%s, but its records run on to block %zu: "
		              "read to its last record", c->psoff + 2, stated,
		              stated == 1 ? "" : "s",
		              (c->psused + BLOCK - 1) / BLOCK));
	} else if (st != BP_OK) {
		return st;
	}
	if (!key) {
		/* The key byte alone is wrong: the file must otherwise be one
		 * (a processor byte, records, and a POINT group). */
		size_t i;
		for (i = 0; i < c->ngrp && !name_eq(c->grp[i].name, "POINT"); i++)
			;
		if (i == c->ngrp) {
			say(msg, msgsize, "byte offset %lld: not a C3D file (key byte "
			    "is 0x%02x, expected 0x50)", at0 + 1, h[1]);
			return BP_EPARSE;
		}
		NOTE_OR_FAIL((c, "byte offset %lld: the key byte is 0x%02x, not "
		              "0x50, but the rest is a C3D file: read", at0 + 1,
		              h[1]));
	}
	{
		/* Parameters of a group the file does not have are ignored. */
		size_t i, j, orphans = 0;
		for (i = 0; i < c->npar; i++) {
			for (j = 0; j < c->ngrp && c->grp[j].id != c->par[i].group; j++)
				;
			orphans += j == c->ngrp;
		}
		if (orphans)
			NOTE_OR_FAIL((c, "%zu parameter%s of no group in the file (a "
			              "group number no group has): ignored", orphans,
			              orphans == 1 ? "" : "s"));
	}
	return BP_OK;
}

/* The number of points and of analog words per frame: the header's words
 * 2 and 3, or POINT:USED and ANALOG:USED x (ANALOG:RATE / POINT:RATE)
 * where they disagree and only those fit the file's size exactly (the
 * data ending in its last block). */
static int counts(struct bp_c3d *c, char *msg, size_t msgsize)
{
	struct bp_c3d_info *in = &c->info;
	int proc = in->processor;
	size_t hp = u16(proc, c->hdr + 2), ha = u16(proc, c->hdr + 4);
	size_t pp = hp, pa = ha, ws = in->is_float ? 4 : 2, k;
	double v, ar;
	long long room = c->fsize - in->data_offset;
	if (bp_c3d_param_number(c, "POINT", "USED", &v) >= 1 && v >= 0 &&
	    v <= 65535)
		pp = (size_t)v;
	/* (A ratio of rates that is a whole number of samples, and a
	 * count a header word could hold.) */
	if (bp_c3d_param_number(c, "ANALOG", "USED", &v) >= 1 && v >= 0 &&
	    v <= 65535 &&
	    bp_c3d_param_number(c, "ANALOG", "RATE", &ar) >= 1 &&
	    isfinite(ar) && ar > 0 && ar / in->rate <= 65535 &&
	    fabs(ar / in->rate - floor(ar / in->rate + 0.5)) < 1e-6 &&
	    v * floor(ar / in->rate + 0.5) <= 65535)
		pa = (size_t)v * (size_t)floor(ar / in->rate + 0.5);
	in->npoints = hp;
	in->analog_per_frame = ha;
	if (pp == hp && pa == ha)
		return BP_OK;
	for (k = 0; k < 4; k++) {
		size_t np = k & 1 ? pp : hp, na = k & 2 ? pa : ha;
		double need = (double)in->nframes * (double)((np * 4 + na) * ws);
		if (in->nframes > 0 && need <= (double)room &&
		    (double)room - need < BLOCK) {
			in->npoints = np;
			in->analog_per_frame = na;
			NOTE_OR_FAIL((c, "the header says %zu points and %zu analog "
			              "words a frame, the parameters (POINT:USED, "
			              "ANALOG:USED and the rates) %zu and %zu: %zu and "
			              "%zu fit the file's size, and are read", hp, ha,
			              pp, pa, np, na));
			return BP_OK;
		}
	}
	NOTE_OR_FAIL((c, "the header says %zu points and %zu analog words a "
	              "frame, the parameters (POINT:USED, ANALOG:USED and the "
	              "rates) %zu and %zu: the header's are read", hp, ha, pp,
	              pa));
	return BP_OK;
}

/*
 * The number of frames: POINT:FRAMES (unsigned 16 bits) when below 65535;
 * else TRIAL:ACTUAL_START_FIELD/END_FIELD (two words each, the convention
 * for more frames), else POINT:LONG_FRAMES, else POINT:FRAMES, else the
 * header.  TRIAL's count is taken over POINT:FRAMES also when it is more
 * than 65535 and POINT:FRAMES is that count cut to 16 bits.
 */
static int frames(struct bp_c3d *c, char *msg, size_t msgsize)
{
	struct bp_c3d_info *in = &c->info;
	int proc = in->processor;
	const struct param *p, *s, *e;
	double v, pf = -1;
	unsigned long ta = 0, tz = 0;
	int trial = 0;
	unsigned last = u16(proc, c->hdr + 8);
	in->first_frame = u16(proc, c->hdr + 6);
	in->nframes = last >= in->first_frame ? last - in->first_frame + 1 : 0;
	in->frames_source = "the header";
	p = find_param(c, "POINT", "FRAMES");
	if (p && p->nelem >= 1 && p->type > 0)
		pf = p->type == 2 ? (double)u16(proc, c->ps + p->data) :
		     pnum(c, p, 0);
	s = find_param(c, "TRIAL", "ACTUAL_START_FIELD");
	e = find_param(c, "TRIAL", "ACTUAL_END_FIELD");
	if (s && e && s->type == 2 && e->type == 2 && s->nelem >= 2 &&
	    e->nelem >= 2) {
		ta = u16(proc, c->ps + s->data) +
		     65536ul * u16(proc, c->ps + s->data + 2);
		tz = u16(proc, c->ps + e->data) +
		     65536ul * u16(proc, c->ps + e->data + 2);
		trial = 1;
	}
	if (pf >= 0 && pf < 65535 && !(trial && tz >= ta && tz - ta + 1 > 65535 &&
	                                (double)((tz - ta + 1) % 65536) == pf)) {
		in->nframes = (unsigned long)pf;
		in->frames_source = "POINT:FRAMES";
	} else if (trial) {
		if (tz < ta) {
			say(msg, msgsize, "TRIAL:ACTUAL_END_FIELD %lu is before "
			    "TRIAL:ACTUAL_START_FIELD %lu", tz, ta);
			return BP_EPARSE;
		}
		if (pf >= 0 && pf < 65535)
			NOTE_OR_FAIL((c, "POINT:FRAMES says %g frames, "
			              "TRIAL:ACTUAL_START_FIELD/END_FIELD %lu: "
			              "POINT:FRAMES is that count cut to 16 bits, the "
			              "TRIAL count is read", pf, tz - ta + 1));
		in->nframes = tz - ta + 1;
		in->first_frame = ta;
		in->frames_source = "TRIAL:ACTUAL_START_FIELD/END_FIELD";
	} else if (bp_c3d_param_number(c, "POINT", "LONG_FRAMES", &v) >= 1) {
		if (!(v >= 0 && v < 4294967296.0)) {
			say(msg, msgsize, "POINT:LONG_FRAMES is %g", v);
			return BP_EPARSE;
		}
		in->nframes = (unsigned long)v;
		in->frames_source = "POINT:LONG_FRAMES";
	} else if (pf >= 0) {
		if (!(pf < 4294967296.0)) {
			say(msg, msgsize, "POINT:FRAMES is %g", pf);
			return BP_EPARSE;
		}
		in->nframes = (unsigned long)pf;
		in->frames_source = "POINT:FRAMES";
	}
	return BP_OK;
}

/*
 * A frame count of 16 bits (the header's, or POINT:FRAMES) that the file
 * shows to be cut: at its limit (POINT:FRAMES or the header's last frame
 * 65535) with nothing that says more, a header whose last frame is before
 * its first, or a count that the frames the file holds exceed by a
 * multiple of 65536.  The frames the file holds are then read (less
 * trailing frames of zero bytes within its last block: the block's
 * padding).
 */
static int frames_from_size(struct bp_c3d *c, char *msg, size_t msgsize)
{
	struct bp_c3d_info *in = &c->info;
	unsigned long n;
	long long room = c->fsize - in->data_offset, end;
	int hdr = strcmp(in->frames_source, "the header") == 0;
	int pfr = strcmp(in->frames_source, "POINT:FRAMES") == 0;
	unsigned first = u16(in->processor, c->hdr + 6);
	unsigned last = u16(in->processor, c->hdr + 8);
	int capped = (pfr && in->nframes == 65535) || (hdr && last == 65535);
	int backwards = hdr && last < first;
	if ((!hdr && !pfr) || in->frame_bytes == 0 || room <= 0)
		return BP_OK;
	n = (unsigned long)(room / (long long)in->frame_bytes);
	if (n <= in->nframes)
		return BP_OK;
	end = in->data_offset + (long long)n * (long long)in->frame_bytes;
	while (n > in->nframes && end - (long long)in->frame_bytes >=
	                                  c->fsize - BLOCK) {
		/* A frame within the last block whose bytes are all zero. */
		unsigned char b[64];
		long long off = end - (long long)in->frame_bytes;
		int zero = 1, st;
		while (zero && off < end) {
			size_t k = end - off < (long long)sizeof b ? (size_t)(end - off)
			                                          : sizeof b, i;
			if ((st = read_at(c, off, b, k, "the last frame", msg,
			                  msgsize)) != BP_OK)
				return st;
			for (i = 0; i < k; i++)
				zero &= b[i] == 0;
			off += (long long)k;
		}
		if (!zero)
			break;
		n--;
		end -= (long long)in->frame_bytes;
	}
	if (n <= in->nframes ||
	    !(capped || backwards || (n - in->nframes) % 65536 == 0))
		return BP_OK;
	NOTE_OR_FAIL((c, "%s %lu frames (%s), but the file holds %lu: read as "
	              "%lu frames", hdr ? "the header's frame numbers give" :
	              "POINT:FRAMES says", in->nframes,
	              capped ? "the most 16 bits hold, and nothing says more" :
	              backwards ? "its last frame is before its first" :
	              "the file's count cut to 16 bits", n, n));
	in->nframes = n;
	in->frames_source = "the file's size";
	return BP_OK;
}

/* POINT:SCALE, RATE and UNITS (the header's scale and rate without
 * them), checked. */
static int point_params(struct bp_c3d *c, char *msg, size_t msgsize)
{
	const unsigned char *h = c->hdr;
	struct bp_c3d_info *in = &c->info;
	int proc = in->processor;
	double v;
	in->scale = f32(proc, h + 12);
	if (bp_c3d_param_number(c, "POINT", "SCALE", &v) >= 1)
		in->scale = v;
	if (!isfinite(in->scale) || in->scale == 0) {
		say(msg, msgsize, "POINT:SCALE (or the header's scale) is %g",
		    in->scale);
		return BP_EPARSE;
	}
	in->is_float = in->scale < 0;
	in->rate = f32(proc, h + 20);
	if (bp_c3d_param_number(c, "POINT", "RATE", &v) >= 1)
		in->rate = v;
	if (!isfinite(in->rate) || in->rate <= 0) {
		say(msg, msgsize, "POINT:RATE (or the header's frame rate) is "
		    "%g, not a positive rate", in->rate);
		return BP_EPARSE;
	}
	strcpy(in->units, "mm");
	if (bp_c3d_param_string(c, "POINT", "UNITS", in->units,
	                        sizeof in->units) < 0)
		strcpy(in->units, "mm");
	if (!units_mm(in->units, &in->unit_mm)) {
		char *s;
		for (s = in->units; *s; s++)
			if ((unsigned char)*s < 32 || (unsigned char)*s > 126)
				*s = '?';
		say(msg, msgsize, "POINT:UNITS '%s' is not a length unit this "
		    "reader knows (mm, cm, m, in)", in->units);
		return BP_EPARSE;
	}
	return BP_OK;
}

/* The data's first block: the header's word 9, or POINT:DATA_START when
 * that is 0 or points into the parameter section (some writers set only
 * the parameter). */
static int data_block(struct bp_c3d *c, long *datablock, char *msg,
                      size_t msgsize)
{
	const unsigned char *h = c->hdr;
	int proc = c->info.processor;
	double v;
	*datablock = (long)u16(proc, h + 16);
	{
		long pblk = (long)((c->psoff - c->base) / BLOCK) + 1;
		long end = pblk + (long)((c->psused + BLOCK - 1) / BLOCK);
		long pds = -1;
		if (bp_c3d_param_number(c, "POINT", "DATA_START", &v) >= 1 &&
		    isfinite(v))
			pds = (long)(v < 0 ? v + 65536 : v);
		if (*datablock < end && pds >= end) {
			NOTE_OR_FAIL((c, "byte offset %lld: the header's data start "
			              "block is %ld, %s: POINT:DATA_START's %ld is read",
			              c->base + 16, *datablock, *datablock == 0 ?
			              "not set" : "inside the parameter section", pds));
			*datablock = pds;
		}
	}
	if (*datablock < 2) {
		say(msg, msgsize, "byte offset %lld: data start block %ld is "
		    "impossible", c->base + 16, *datablock);
		return BP_EPARSE;
	}
	return BP_OK;
}

static int setup(struct bp_c3d *c, char *msg, size_t msgsize)
{
	const unsigned char *h = c->hdr;
	struct bp_c3d_info *in = &c->info;
	int st, key;
	long datablock;
	long long need;

	if ((st = read_header(c, &key, msg, msgsize)) != BP_OK)
		return st;
	if ((st = read_params(c, key, msg, msgsize)) != BP_OK) {
		/* With a wrong key byte, a parameter section that cannot be
		 * read means the file is no C3D file at all: say that, not
		 * what its bytes happened to look like. */
		if (!key && st == BP_EPARSE)
			say(msg, msgsize, "byte offset %lld: not a C3D file (key "
			    "byte is 0x%02x, expected 0x50)", c->base + 1, h[1]);
		return st;
	}
	if ((st = point_params(c, msg, msgsize)) != BP_OK)
		return st;
	if ((st = frames(c, msg, msgsize)) != BP_OK)
		return st;
	if ((st = data_block(c, &datablock, msg, msgsize)) != BP_OK)
		return st;
	in->data_offset = (long)(c->base + (datablock - 1) * BLOCK);
	if ((st = counts(c, msg, msgsize)) != BP_OK)
		return st;
	{
		size_t ws = in->is_float ? 4 : 2;
		in->frame_bytes = (in->npoints * 4 + in->analog_per_frame) * ws;
	}
	if ((st = frames_from_size(c, msg, msgsize)) != BP_OK)
		return st;
	/* The frame count may come from a 32-bit field or a float: the
	 * product can exceed any integer type (fuzz_c3d).  Every frame's
	 * record, points and analog samples, must be in the file, also when
	 * there are no points: a 1 KB file claiming 4e9 frames of analog data
	 * is truncated, not 4e9 frames to write. */
	c->complete = in->nframes;
	if ((double)in->nframes * (double)in->frame_bytes >
	    (double)(LLONG_MAX / 2)) {
		say(msg, msgsize, "byte offset %lld: truncated: %lu frames of %zu "
		    "bytes (frame count from %s) need more bytes than any file "
		    "holds, the file has %lld", c->fsize, in->nframes,
		    in->frame_bytes, in->frames_source, c->fsize);
		need = LLONG_MAX;
	} else {
		need = in->nframes > 0 ? (long long)in->data_offset +
		                                 (long long)in->nframes *
		                                         (long long)in->frame_bytes
		                       : 0;
		if (need > c->fsize)
			say(msg, msgsize, "byte offset %lld: truncated: %lu frames of "
			    "%zu bytes from byte offset %ld (frame count from %s) "
			    "need %lld bytes, the file has %lld", c->fsize,
			    in->nframes, in->frame_bytes, in->data_offset,
			    in->frames_source, need, c->fsize);
	}
	if (need > c->fsize) {
		c->complete = c->fsize > in->data_offset && in->frame_bytes ?
		              (unsigned long)((c->fsize - in->data_offset) /
		                              (long long)in->frame_bytes) : 0;
		if (c->complete > in->nframes)
			c->complete = in->nframes;
		if (!(c->flags & BP_C3D_PARTIAL) || c->complete == 0)
			return BP_ETRUNC;
		/* Kept for the first frame that is not in the file. */
		if (!(c->trunc = strdup(msg))) {
			say(msg, msgsize, "out of memory");
			return BP_ENOMEM;
		}
	}
	if ((st = add_labels(c, msg, msgsize)) != BP_OK)
		return st;
	c->rec = malloc(in->npoints * 4 * 4 + 1);
	if (!c->rec) {
		say(msg, msgsize, "out of memory");
		return BP_ENOMEM;
	}
	in->warnings = (const char *const *)c->warn.v;
	in->nwarnings = c->warn.n;
	return BP_OK;
}

/* Replace c->f by a temporary file holding the rest of its bytes. */
static int spool(struct bp_c3d *c, char *msg, size_t msgsize)
{
	char buf[65536];
	size_t n;
	FILE *t = tmpfile();
	if (!t) {
		say(msg, msgsize, "cannot create a temporary file: %s",
		    strerror(errno));
		return BP_EIO;
	}
	while ((n = fread(buf, 1, sizeof buf, c->f)) > 0)
		if (fwrite(buf, 1, n, t) != n)
			break;
	if (ferror(c->f) || ferror(t) || fflush(t) != 0) {
		say(msg, msgsize, "cannot copy the input: %s", strerror(errno));
		fclose(t);
		return BP_EIO;
	}
	fclose(c->f);
	c->f = t;
	return BP_OK;
}

static int c3d_open(struct bp_c3d **cp, const char *path, unsigned flags,
                    char *msg, size_t msgsize)
{
	struct bp_c3d *c;
	int st;
	*cp = NULL;
	c = calloc(1, sizeof *c);
	if (!c) {
		say(msg, msgsize, "out of memory");
		return BP_ENOMEM;
	}
	c->flags = flags;
	bp_strv_init(&c->warn);
	if (!path || strcmp(path, "-") == 0) {
		int fd = dup(STDIN_FILENO);
		c->f = fd >= 0 ? fdopen(fd, "rb") : NULL;
		if (!c->f && fd >= 0)
			close(fd);
	} else {
		c->f = fopen(path, "rb");
	}
	if (!c->f) {
		say(msg, msgsize, "%s", strerror(errno));
		free(c);
		return BP_EIO;
	}
	{
		/* The reader seeks: a regular file is read in place; anything
		 * else (a pipe, a terminal, a /proc file that says it has 0
		 * bytes) is first copied to a temporary file. */
		struct stat sb;
		int known = fstat(fileno(c->f), &sb) == 0;
		if (known && S_ISDIR(sb.st_mode)) {
			say(msg, msgsize, "%s", strerror(EISDIR));
			bp_c3d_close(c);
			return BP_EIO;
		}
		if (!known || !S_ISREG(sb.st_mode) || sb.st_size == 0) {
			st = spool(c, msg, msgsize);
			if (st != BP_OK) {
				bp_c3d_close(c);
				return st;
			}
		}
	}
	if (fseeko(c->f, 0, SEEK_END) != 0 || (c->fsize = ftello(c->f)) < 0) {
		say(msg, msgsize, "not a seekable file (%s)", strerror(errno));
		bp_c3d_close(c);
		return BP_EIO;
	}
	st = setup(c, msg, msgsize);
	if (st != BP_OK) {
		bp_c3d_close(c);
		return st;
	}
	*cp = c;
	return BP_OK;
}

int bp_c3d_open(struct bp_c3d **cp, const char *path, struct bp_error *err)
{
	return bp_c3d_openf(cp, path, 0, err);
}

int bp_c3d_openf(struct bp_c3d **cp, const char *path, unsigned flags,
                 struct bp_error *err)
{
	const char *shown = path && strcmp(path, "-") != 0 ? path : "<stdin>";
	char msg[BP_ERROR_MAX];
	int st = c3d_open(cp, path, flags, msg, sizeof msg);
	if (st != BP_OK)
		return bp_error_at(err, st, shown, 0, "%s", msg);
	bp_error_clear(&(*cp)->err);
	if (!((*cp)->name = strdup(shown))) {
		bp_c3d_close(*cp);
		*cp = NULL;
		return bp_error_at(err, BP_ENOMEM, shown, 0, "out of memory");
	}
	return BP_OK;
}

const char *bp_c3d_error(const struct bp_c3d *c) { return c->err.msg; }

const char *bp_c3d_name(const struct bp_c3d *c) { return c->name; }

static void analog_free(struct bp_c3d_analog *a)
{
	size_t i;
	for (i = 0; a->labels && i < a->nchannels; i++)
		free(a->labels[i]);
	for (i = 0; a->units && i < a->nchannels; i++)
		free(a->units[i]);
	free(a->labels);
	free(a->units);
	free(a->scale);
	free(a->offset);
	memset(a, 0, sizeof *a);
}

void bp_c3d_close(struct bp_c3d *c)
{
	size_t i;
	if (!c)
		return;
	if (c->f)
		fclose(c->f);
	if (c->info.labels)
		for (i = 0; i < c->info.npoints; i++)
			free(c->info.labels[i]);
	free(c->info.labels);
	free(c->ps);
	free(c->par);
	free(c->grp);
	free(c->rec);
	free(c->arec);
	analog_free(&c->an);
	free(c->name);
	free(c->trunc);
	bp_strv_free(&c->warn);
	free(c);
}

const struct bp_c3d_info *bp_c3d_info(const struct bp_c3d *c)
{
	return &c->info;
}

static int read_frame(struct bp_c3d *c, unsigned long k, double *xyz,
                      char *msg, size_t msgsize)
{
	const struct bp_c3d_info *in = &c->info;
	size_t ws = in->is_float ? 4 : 2, n = in->npoints * 4 * ws, i, j;
	long long off = (long long)in->data_offset +
	                (long long)k * (long long)in->frame_bytes;
	int st, proc = in->processor;
	char what[64];
	if (k >= in->nframes) {
		say(msg, msgsize, "frame %lu: the file has %lu frames", k,
		    in->nframes);
		return BP_EINVAL;
	}
	if (k >= c->complete) {
		/* A file cut inside its frames, opened with BP_C3D_PARTIAL. */
		say(msg, msgsize, "%s", c->trunc ? c->trunc : "truncated");
		return BP_ETRUNC;
	}
	if (n == 0)
		return BP_OK;
	snprintf(what, sizeof what, "frame %lu", k);
	if ((st = read_at(c, off, c->rec, n, what, msg, msgsize)) != BP_OK)
		return st;
	for (i = 0; i < in->npoints; i++) {
		const unsigned char *b = c->rec + i * 4 * ws;
		double res, q[3];
		if (in->is_float) {
			for (j = 0; j < 3; j++)
				q[j] = f32(proc, b + 4 * j) * in->unit_mm;
			res = f32(proc, b + 12);
		} else {
			for (j = 0; j < 3; j++)
				q[j] = (double)i16(proc, b + 2 * j) * in->scale *
				       in->unit_mm;
			res = (double)i16(proc, b + 6);
		}
		for (j = 0; j < 3; j++)
			xyz[3 * i + j] = (res < 0 || !isfinite(q[j])) ? NAN : q[j];
	}
	return BP_OK;
}

int bp_c3d_read_frame(struct bp_c3d *c, unsigned long k, double *xyz)
{
	char msg[BP_ERROR_MAX];
	int st = read_frame(c, k, xyz, msg, sizeof msg);
	if (st != BP_OK)
		bp_error_at(&c->err, st, c->name, 0, "%s", msg);
	return st;
}

/* ---- numeric parameters as arrays --------------------------------------- */

long bp_c3d_param_numbers(const struct bp_c3d *c, const char *group,
                          const char *name, double *v, size_t n)
{
	const struct param *p = find_param(c, group, name);
	size_t i;
	if (!p || p->type < 0)
		return -1;
	for (i = 0; v && i < n && i < p->nelem; i++)
		v[i] = pnum(c, p, i);
	return (long)p->nelem;
}

int bp_c3d_param_dims(const struct bp_c3d *c, const char *group,
                      const char *name, int dims[7])
{
	const struct param *p = find_param(c, group, name);
	int i;
	if (!p)
		return -1;
	for (i = 0; i < 7; i++)
		dims[i] = i < p->ndim ? p->dims[i] : 0;
	return p->ndim;
}

/* ---- analog channels ------------------------------------------------------ */

/* Row i of the character parameter ANALOG:name (or of its continuations
 * name2, name3, ... of 255 rows each, for more than 255 channels) into a
 * malloc'd string; "" when no parameter holds that row; NULL when out of
 * memory. */
static char *analog_row(const struct bp_c3d *c, const char *name, size_t i)
{
	char pname[64], buf[256];
	const struct param *p = find_param(c, "ANALOG", name);
	size_t w, rows, k = 1;
	buf[0] = '\0';
	while (p && p->type == -1) {
		w = p->ndim ? (size_t)p->dims[0] : 1;
		rows = w ? p->nelem / w : 0;
		if (i < rows) {
			prow(c, p, i, buf, sizeof buf);
			break;
		}
		if (rows == 0)
			break;
		i -= rows;
		snprintf(pname, sizeof pname, "%s%zu", name, ++k);
		p = find_param(c, "ANALOG", pname);
	}
	return strdup(buf);
}

/* Element i of the numeric parameter ANALOG:name or its continuations;
 * dflt when no parameter holds it. */
static double analog_num(const struct bp_c3d *c, const char *name, size_t i,
                         double dflt)
{
	char pname[64];
	const struct param *p = find_param(c, "ANALOG", name);
	size_t k = 1;
	while (p && p->type > 0) {
		if (i < p->nelem)
			return pnum(c, p, i);
		if (p->nelem == 0)
			break;
		i -= p->nelem;
		snprintf(pname, sizeof pname, "%s%zu", name, ++k);
		p = find_param(c, "ANALOG", pname);
	}
	return dflt;
}

static int analog_setup(struct bp_c3d *c, char *msg, size_t msgsize)
{
	struct bp_c3d_analog *a = &c->an;
	const struct bp_c3d_info *in = &c->info;
	double used = NAN, rate = NAN, gen = 1, v;
	char fmt[32];
	size_t i;
	if (bp_c3d_param_number(c, "ANALOG", "USED", &used) < 1) {
		/* No ANALOG:USED: channels only when the header says there
		 * are analog samples, which cannot be split without it. */
		if (in->analog_per_frame == 0)
			return BP_OK;
		say(msg, msgsize, "the frames hold %zu analog samples, but "
		    "ANALOG:USED (the number of channels) is missing",
		    in->analog_per_frame);
		return BP_EPARSE;
	}
	if (!isfinite(used) || used < 0 || used > 65535) {
		say(msg, msgsize, "ANALOG:USED is %g", used);
		return BP_EPARSE;
	}
	a->nchannels = (size_t)used;
	if (a->nchannels == 0)
		return BP_OK;
	if (in->analog_per_frame % a->nchannels) {
		say(msg, msgsize, "ANALOG:USED is %zu, but a frame holds %zu "
		    "analog samples, not a whole number of samples a channel",
		    a->nchannels, in->analog_per_frame);
		return BP_EPARSE;
	}
	a->per_frame = in->analog_per_frame / a->nchannels;
	if (a->per_frame == 0) {
		say(msg, msgsize, "ANALOG:USED is %zu, but the frames hold no "
		    "analog samples", a->nchannels);
		return BP_EPARSE;
	}
	a->rate = in->rate * (double)a->per_frame;
	if (bp_c3d_param_number(c, "ANALOG", "RATE", &rate) >= 1 &&
	    !(isfinite(rate) && fabs(rate - a->rate) <= 1e-6 * a->rate))
		NOTE_OR_FAIL((c, "ANALOG:RATE is %g, but the frames hold %zu "
		              "samples a channel at %g frames/s: %g samples/s "
		              "read", rate, a->per_frame, in->rate, a->rate));
	if (bp_c3d_param_number(c, "ANALOG", "GEN_SCALE", &v) >= 1) {
		if (!isfinite(v) || v == 0) {
			say(msg, msgsize, "ANALOG:GEN_SCALE is %g", v);
			return BP_EPARSE;
		}
		gen = v;
	}
	a->is_unsigned = bp_c3d_param_string(c, "ANALOG", "FORMAT", fmt,
	                                     sizeof fmt) > 0 &&
	                 strcmp(fmt, "UNSIGNED") == 0;
	a->labels = calloc(a->nchannels, sizeof *a->labels);
	a->units = calloc(a->nchannels, sizeof *a->units);
	a->scale = malloc(a->nchannels * sizeof *a->scale);
	a->offset = malloc(a->nchannels * sizeof *a->offset);
	c->arec = malloc(in->analog_per_frame * 4);
	if (!a->labels || !a->units || !a->scale || !a->offset || !c->arec)
		goto nomem;
	for (i = 0; i < a->nchannels; i++) {
		double sc = analog_num(c, "SCALE", i, 1);
		double off = analog_num(c, "OFFSET", i, 0);
		if (!isfinite(sc) || !isfinite(off)) {
			say(msg, msgsize, "ANALOG:SCALE or OFFSET of channel %zu "
			    "is not finite", i + 1);
			return BP_EPARSE;
		}
		a->scale[i] = sc * gen;
		a->offset[i] = off;
		if (!(a->labels[i] = analog_row(c, "LABELS", i)) ||
		    !(a->units[i] = analog_row(c, "UNITS", i)))
			goto nomem;
		if (!a->labels[i][0]) {
			char b[32];
			free(a->labels[i]);
			snprintf(b, sizeof b, "A%zu", i + 1);
			if (!(a->labels[i] = strdup(b)))
				goto nomem;
		}
	}
	return BP_OK;
nomem:
	say(msg, msgsize, "out of memory");
	return BP_ENOMEM;
}

int bp_c3d_analog(struct bp_c3d *c, const struct bp_c3d_analog **a)
{
	char msg[BP_ERROR_MAX];
	int st;
	*a = NULL;
	if (c->an_state == 0) {
		size_t nw = c->warn.n;
		st = analog_setup(c, msg, sizeof msg);
		if (st != BP_OK) {
			analog_free(&c->an);
			c->an_state = -1;
			bp_error_at(&c->err, st, c->name, 0, "%s", msg);
			return st;
		}
		c->an_state = 1;
		if (c->warn.n != nw) {
			c->info.warnings = (const char *const *)c->warn.v;
			c->info.nwarnings = c->warn.n;
		}
	}
	if (c->an_state < 0)
		return BP_EPARSE;
	*a = &c->an;
	return BP_OK;
}

static int read_analog(struct bp_c3d *c, unsigned long k, double *v,
                       int raw_only)
{
	const struct bp_c3d_info *in = &c->info;
	const struct bp_c3d_analog *a;
	size_t ws = in->is_float ? 4 : 2, n, i, ch;
	long long off;
	char msg[BP_ERROR_MAX], what[64];
	int st, proc = in->processor;
	if ((st = bp_c3d_analog(c, &a)) != BP_OK)
		return st;
	n = a->nchannels * a->per_frame;
	if (k >= in->nframes || k >= c->complete) {
		/* the same messages as for the points */
		st = read_frame(c, k, NULL, msg, sizeof msg);
		bp_error_at(&c->err, st, c->name, 0, "%s", msg);
		return st;
	}
	if (n == 0)
		return BP_OK;
	off = (long long)in->data_offset + (long long)k *
	      (long long)in->frame_bytes + (long long)(in->npoints * 4 * ws);
	snprintf(what, sizeof what, "frame %lu's analog samples", k);
	if ((st = read_at(c, off, c->arec, n * ws, what, msg, sizeof msg)) !=
	    BP_OK) {
		bp_error_at(&c->err, st, c->name, 0, "%s", msg);
		return st;
	}
	for (i = 0; i < n; i++) {
		const unsigned char *b = c->arec + i * ws;
		double raw = in->is_float ? f32(proc, b) :
		             a->is_unsigned ? (double)u16(proc, b) :
		             (double)i16(proc, b);
		ch = i % a->nchannels;
		v[i] = raw_only ? raw : (raw - a->offset[ch]) * a->scale[ch];
		if (!isfinite(v[i]))
			v[i] = NAN;
	}
	return BP_OK;
}

int bp_c3d_read_analog(struct bp_c3d *c, unsigned long k, double *v)
{
	return read_analog(c, k, v, 0);
}

int bp_c3d_read_analog_raw(struct bp_c3d *c, unsigned long k, double *v)
{
	return read_analog(c, k, v, 1);
}

/* ---- the parameters as stored ---------------------------------------- */

size_t bp_c3d_nparams(const struct bp_c3d *c)
{
	return c->npar;
}

int bp_c3d_param_at(const struct bp_c3d *c, size_t i, struct bp_c3d_param *p)
{
	const struct param *q;
	size_t g;
	int k;
	if (i >= c->npar)
		return BP_EINVAL;
	q = &c->par[i];
	memset(p, 0, sizeof *p);
	p->group = "";
	p->group_desc = "";
	for (g = 0; g < c->ngrp; g++)
		if (c->grp[g].id == q->group) {
			p->group = c->grp[g].name;
			p->group_desc = (const char *)c->ps + c->grp[g].desc;
			p->group_desclen = c->grp[g].desclen;
			break;
		}
	p->name = q->name;
	p->desc = (const char *)c->ps + q->desc;
	p->desclen = q->desclen;
	p->type = q->type;
	p->ndim = q->ndim;
	for (k = 0; k < q->ndim; k++)
		p->dims[k] = q->dims[k];
	p->nelem = q->nelem;
	p->data = c->ps + q->data;
	p->processor = c->info.processor;
	return BP_OK;
}

/* ---- events ---------------------------------------------------------- */

/* Row i of the character parameter EVENT:name into buf, or "" when the
 * parameter has fewer rows. */
static void event_row(const struct bp_c3d *c, const struct param *p, size_t i,
                      char *buf, size_t bufsize)
{
	size_t w = p->ndim ? (size_t)p->dims[0] : 1;
	buf[0] = '\0';
	if (w && i < p->nelem / w)
		prow(c, p, i, buf, bufsize);
}

/* The times are stored as 32-bit reals: 1.6605 is stored as 1.66050005;
 * the 7 significant digits a float holds give back the time as written. */
static double float_digits(double t)
{
	char b[32];
	double v = t;
	snprintf(b, sizeof b, "%.7g", t);
	bp_num_parse(b, strlen(b), &v);
	return v;
}

int bp_c3d_events(const struct bp_c3d *c, struct bp_c3d_event **ev,
                  size_t *n, struct bp_error *err)
{
	const struct param *used, *times, *labels, *ctx;
	size_t k, ne, per, w;
	struct bp_c3d_event *v;
	double u;
	*ev = NULL;
	*n = 0;
	times = find_param(c, "EVENT", "TIMES");
	labels = find_param(c, "EVENT", "LABELS");
	ctx = find_param(c, "EVENT", "CONTEXTS");
	used = find_param(c, "EVENT", "USED");
	if (!times && !labels)
		return BP_OK;
	if (!times || times->type < 0)
		return bp_error_at(err, BP_EPARSE, c->name, 0, "EVENT:TIMES is %s",
		                   times ? "not numeric" : "missing");
	/* Minutes and seconds (2 x n), or seconds alone (1 x n, or a
	 * vector). */
	per = times->ndim >= 2 && times->dims[0] == 2 ? 2 : 1;
	if (times->ndim >= 2 && times->dims[0] > 2)
		return bp_error_at(err, BP_EPARSE, c->name, 0, "EVENT:TIMES has "
		                   "%d rows (2: minutes and seconds)",
		                   times->dims[0]);
	ne = times->nelem / per;
	if (used && used->type > 0 && used->nelem >= 1) {
		u = pnum(c, used, 0);
		if (used->type == 2 && u < 0)
			u += 65536;
		if (!(u >= 0) || u > (double)ne)
			return bp_error_at(err, BP_EPARSE, c->name, 0, "EVENT:USED "
			                   "says %g events, EVENT:TIMES holds %zu",
			                   u, ne);
		ne = (size_t)u;
	}
	if (ne == 0)
		return BP_OK;
	if (!labels || labels->type != -1)
		return bp_error_at(err, BP_EPARSE, c->name, 0, "EVENT:LABELS is %s",
		                   labels ? "not of type character" : "missing");
	w = labels->ndim ? (size_t)labels->dims[0] : 1;
	if (!w || labels->nelem / w < ne)
		return bp_error_at(err, BP_EPARSE, c->name, 0, "EVENT:LABELS has "
		                   "%zu labels for %zu events",
		                   w ? labels->nelem / w : 0, ne);
	if (ctx && ctx->type != -1)
		return bp_error_at(err, BP_EPARSE, c->name, 0, "EVENT:CONTEXTS is "
		                   "not of type character");
	v = calloc(ne, sizeof *v);
	if (!v)
		return bp_error_at(err, BP_ENOMEM, c->name, 0, "out of memory");
	for (k = 0; k < ne; k++) {
		double t = per == 2 ? 60 * pnum(c, times, 2 * k) +
		                              pnum(c, times, 2 * k + 1)
		                    : pnum(c, times, k);
		if (!isfinite(t)) {
			free(v);
			return bp_error_at(err, BP_EPARSE, c->name, 0, "EVENT:TIMES: "
			                   "event %zu has no finite time", k + 1);
		}
		v[k].time = float_digits(t);
		event_row(c, labels, k, v[k].label, sizeof v[k].label);
		if (ctx)
			event_row(c, ctx, k, v[k].context, sizeof v[k].context);
		if (!v[k].context[0])
			strcpy(v[k].context, "General");
	}
	*ev = v;
	*n = ne;
	return BP_OK;
}

/* The header's event block (bytes from the header's start; words 150 to
 * 234 of the specification, counting from 1). */
#define HEV_KEY 298       /* 12345: labels of 4 characters, else 2 */
#define HEV_COUNT 300     /* number of events, at most 18 */
#define HEV_TIMES 304     /* 18 reals, s */
#define HEV_LABELS 396    /* 18 labels */
#define HEV_MAX 18

int bp_c3d_header_events(const struct bp_c3d *c, struct bp_c3d_event **ev,
                         size_t *n, struct bp_error *err)
{
	const unsigned char *h = c->hdr;
	int proc = c->info.processor;
	unsigned ne = u16(proc, h + HEV_COUNT), k;
	size_t w = u16(proc, h + HEV_KEY) == 12345 ? 4 : 2;
	long long at = c->base + HEV_COUNT;
	struct bp_c3d_event *v;
	*ev = NULL;
	*n = 0;
	if (ne == 0)
		return BP_OK;
	if (ne > HEV_MAX)
		return bp_error_at(err, BP_EPARSE, c->name, 0, "byte offset %lld: "
		                   "the header's event block says %u events (at "
		                   "most %d)", at, ne, HEV_MAX);
	v = calloc(ne, sizeof *v);
	if (!v)
		return bp_error_at(err, BP_ENOMEM, c->name, 0, "out of memory");
	for (k = 0; k < ne; k++) {
		double t = f32(proc, h + HEV_TIMES + 4 * k);
		size_t i, len = 0;
		if (!isfinite(t)) {
			free(v);
			return bp_error_at(err, BP_EPARSE, c->name, 0, "byte offset "
			                   "%lld: the header's event %u has no finite "
			                   "time", c->base + HEV_TIMES + 4 * k, k + 1);
		}
		v[k].time = float_digits(t);
		for (i = 0; i < w; i++) {
			unsigned char b = h[HEV_LABELS + w * k + i];
			v[k].label[len++] = b >= 32 && b < 127 ? (char)b : ' ';
		}
		while (len > 0 && v[k].label[len - 1] == ' ')
			len--;
		v[k].label[len] = '\0';
		/* No context: the label says the side, if anything does. */
		v[k].context[0] = '\0';
	}
	*ev = v;
	*n = ne;
	return BP_OK;
}
