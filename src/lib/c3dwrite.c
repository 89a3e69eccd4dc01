/*
 * c3dwrite.c - writing a C3D file (see c3dwrite.h).
 *
 * The layout, from the C3D specification (c3d.org): the header block
 * (512 bytes, 16-bit words counted from 1: word 1 the parameter section's
 * first block and the key 0x50, 2 the points, 3 the analog samples of a
 * frame, all channels, 4 and 5 the first and last frames, 6 the largest
 * gap interpolated, 7-8 POINT:SCALE, 9 the first data block, 10 the
 * analog samples of a channel per frame, 11-12 the rate, 150 the key
 * 12345 of 4-character event labels, 151 the events' count, 153-188 their
 * times, 199-234 their labels), then the parameter section from
 * block 2 (its first four bytes: two reserved, the number of blocks, the
 * processor, 83 + 1, 2 or 3), then the frames from POINT:DATA_START.  A
 * group record is a name length, the group's negative number, the name, a
 * 16-bit offset to the next record (counted from the offset itself), and
 * a description; a parameter record the same with the group's positive
 * number, then the type, the dimensions and the data before the
 * description.  The last record's offset is 0.
 */
#include "bonepose/c3d.h"
#include "bonepose/c3dwrite.h"
#include "bonepose/error.h"

#include <ctype.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define BLOCK 512

struct wparam {
	char name[128];
	char desc[256];
	int group;              /* index into groups */
	int type, ndim, dims[7];
	unsigned char *data;    /* in the writer's format */
	size_t size;
};

struct wgroup {
	char name[128];
	char desc[256];
};

struct bp_c3dw {
	int proc;
	struct wgroup *g;
	size_t ng;
	struct wparam *p;
	size_t np;
	struct bp_c3dw_layout L;
	unsigned long written;
	unsigned long long bytes;  /* written since the header */
	unsigned char *rec;
	size_t recsize;
	size_t nhev;               /* the header's events */
	double hev_time[BP_C3DW_HEADER_EVENTS];
	char hev_label[BP_C3DW_HEADER_EVENTS][4];
};

int bp_c3dw_new(struct bp_c3dw **w, int processor)
{
	*w = NULL;
	if (processor != BP_C3D_INTEL && processor != BP_C3D_DEC &&
	    processor != BP_C3D_MIPS)
		return BP_EINVAL;
	if (!(*w = calloc(1, sizeof **w)))
		return BP_ENOMEM;
	(*w)->proc = processor;
	return BP_OK;
}

void bp_c3dw_free(struct bp_c3dw *w)
{
	size_t i;
	if (!w)
		return;
	for (i = 0; i < w->np; i++)
		free(w->p[i].data);
	free(w->p);
	free(w->g);
	free(w->rec);
	free(w);
}

/* ---- numbers in the processor's formats ------------------------------ */

static void put16(int proc, unsigned v, unsigned char *b)
{
	if (proc == BP_C3D_MIPS) {
		b[0] = (unsigned char)(v >> 8);
		b[1] = (unsigned char)v;
	} else {
		b[0] = (unsigned char)v;
		b[1] = (unsigned char)(v >> 8);
	}
}

void bp_c3dw_float(int proc, double x, unsigned char b[4])
{
	uint32_t bits;
	if (proc == BP_C3D_DEC) {
		/* VAX F: 0.1fff (binary) x 2^(e - 128), the sign at bit 15 of
		 * the first word, the words in little-endian order. */
		int e;
		double m;
		uint32_t fr;
		if (isnan(x)) {
			bits = 0x80000000u;
		} else {
			float f = (float)x;
			m = frexp(fabs((double)f), &e);  /* m in [0.5, 1) */
			if (f == 0 || e + 128 < 1) {
				bits = 0;
			} else if (e + 128 > 255 || isinf(f)) {
				bits = 0x7fffffffu | (f < 0 ? 0x80000000u : 0);
			} else {
				fr = (uint32_t)ldexp(m, 24);  /* exact: 24 bits */
				bits = ((uint32_t)(e + 128) << 23) | (fr & 0x7fffffu) |
				       (f < 0 ? 0x80000000u : 0);
			}
		}
		b[0] = (unsigned char)(bits >> 16);
		b[1] = (unsigned char)(bits >> 24);
		b[2] = (unsigned char)bits;
		b[3] = (unsigned char)(bits >> 8);
		return;
	}
	{
		float f = (float)x;
		memcpy(&bits, &f, sizeof bits);
	}
	if (proc == BP_C3D_MIPS) {
		b[0] = (unsigned char)(bits >> 24);
		b[1] = (unsigned char)(bits >> 16);
		b[2] = (unsigned char)(bits >> 8);
		b[3] = (unsigned char)bits;
	} else {
		b[0] = (unsigned char)bits;
		b[1] = (unsigned char)(bits >> 8);
		b[2] = (unsigned char)(bits >> 16);
		b[3] = (unsigned char)(bits >> 24);
	}
}

/* Whether x is a 4-byte real of every format (finite, within
 * BP_C3D_REAL_MAX). */
static int real_fits(double x)
{
	return fabs(x) <= BP_C3D_REAL_MAX;
}

/* ---- the parameter set ----------------------------------------------- */

static int name_eq(const char *a, const char *b)
{
	for (; *a && *b; a++, b++)
		if (toupper((unsigned char)*a) != toupper((unsigned char)*b))
			return 0;
	return *a == *b;
}

static int name_ok(const char *s)
{
	return s && s[0] && strlen(s) < 128;
}

static long find_group(const struct bp_c3dw *w, const char *group)
{
	size_t i;
	for (i = 0; i < w->ng; i++)
		if (name_eq(w->g[i].name, group))
			return (long)i;
	return -1;
}

static long find_param(const struct bp_c3dw *w, long g, const char *name)
{
	size_t i;
	for (i = 0; i < w->np; i++)
		if (w->p[i].group == g && name_eq(w->p[i].name, name))
			return (long)i;
	return -1;
}

int bp_c3dw_has(const struct bp_c3dw *w, const char *group, const char *name)
{
	long g = find_group(w, group);
	return g >= 0 && (!name || find_param(w, g, name) >= 0);
}

static int set_desc(char *dst, const char *desc, size_t n)
{
	if (n > 255)
		return BP_EINVAL;
	memcpy(dst, desc ? desc : "", n);
	dst[n] = '\0';
	return BP_OK;
}

static int group_n(struct bp_c3dw *w, const char *group, const char *desc,
                   size_t desclen, long *gi)
{
	struct wgroup *ng;
	if (!name_ok(group) || desclen > 255)
		return BP_EINVAL;
	if ((*gi = find_group(w, group)) >= 0) {
		if (desc)
			set_desc(w->g[*gi].desc, desc, desclen);
		return BP_OK;
	}
	if (w->ng >= 127)
		return BP_ERANGE;
	if (!(ng = realloc(w->g, (w->ng + 1) * sizeof *ng)))
		return BP_ENOMEM;
	w->g = ng;
	memset(&ng[w->ng], 0, sizeof *ng);
	strcpy(ng[w->ng].name, group);
	set_desc(ng[w->ng].desc, desc, desc ? desclen : 0);
	*gi = (long)w->ng++;
	return BP_OK;
}

int bp_c3dw_group(struct bp_c3dw *w, const char *group, const char *desc)
{
	long gi;
	return group_n(w, group, desc, desc ? strlen(desc) : 0, &gi);
}

/* Dimensions the format can hold: at most 7, each at most 255. */
static int dims_ok(int ndim, const int *dims)
{
	int k;
	if (ndim < 0 || ndim > 7 || (ndim && !dims))
		return 0;
	for (k = 0; k < ndim; k++)
		if (dims[k] < 0 || dims[k] > 255)
			return 0;
	return 1;
}

/* Add (or replace) a parameter whose data, size bytes in the writer's
 * format, are taken over (freed on failure). */
static int add(struct bp_c3dw *w, const char *group, const char *name,
               const char *desc, size_t desclen, int type, int ndim,
               const int *dims, unsigned char *data, size_t size)
{
	long gi, pi;
	int st, k;
	struct wparam *p;
	if (!name_ok(name) || !dims_ok(ndim, dims) || desclen > 255) {
		free(data);
		return BP_EINVAL;
	}
	if (size + 2 + 2 + 1 + 1 + (size_t)ndim + 1 + desclen > 32767) {
		free(data);
		return BP_ERANGE;
	}
	if ((st = group_n(w, group, NULL, 0, &gi)) != BP_OK) {
		free(data);
		return st;
	}
	if ((pi = find_param(w, gi, name)) >= 0) {
		p = &w->p[pi];
		free(p->data);
	} else {
		struct wparam *np = realloc(w->p, (w->np + 1) * sizeof *np);
		if (!np) {
			free(data);
			return BP_ENOMEM;
		}
		w->p = np;
		p = &np[w->np++];
		strcpy(p->name, name);
		p->group = (int)gi;
	}
	set_desc(p->desc, desc, desclen);
	p->type = type;
	p->ndim = ndim;
	for (k = 0; k < ndim; k++)
		p->dims[k] = dims[k];
	p->data = data;
	p->size = size;
	return BP_OK;
}

static size_t count(int ndim, const int *dims)
{
	size_t n = 1;
	int k;
	for (k = 0; k < ndim; k++)
		n *= (size_t)(dims[k] < 0 ? 0 : dims[k]);
	return n;
}

int bp_c3dw_ints(struct bp_c3dw *w, const char *group, const char *name,
                 const char *desc, int ndim, const int *dims, const long *v)
{
	size_t n, i;
	unsigned char *d;
	if (!dims_ok(ndim, dims))
		return BP_EINVAL;
	n = count(ndim, dims);
	if (!(d = malloc(2 * n + 1)))
		return BP_ENOMEM;
	for (i = 0; i < n; i++) {
		if (v[i] < -32768 || v[i] > 65535) {
			free(d);
			return BP_ERANGE;
		}
		put16(w->proc, (unsigned)(v[i] & 0xffff), d + 2 * i);
	}
	return add(w, group, name, desc, desc ? strlen(desc) : 0, 2, ndim, dims,
	           d, 2 * n);
}

int bp_c3dw_reals(struct bp_c3dw *w, const char *group, const char *name,
                  const char *desc, int ndim, const int *dims,
                  const double *v)
{
	size_t n, i;
	unsigned char *d;
	if (!dims_ok(ndim, dims))
		return BP_EINVAL;
	n = count(ndim, dims);
	for (i = 0; i < n; i++)
		if (!real_fits(v[i]))
			return BP_ERANGE;
	if (!(d = malloc(4 * n + 1)))
		return BP_ENOMEM;
	for (i = 0; i < n; i++)
		bp_c3dw_float(w->proc, v[i], d + 4 * i);
	return add(w, group, name, desc, desc ? strlen(desc) : 0, 4, ndim, dims,
	           d, 4 * n);
}

int bp_c3dw_int(struct bp_c3dw *w, const char *group, const char *name,
                const char *desc, long v)
{
	int one = 1;
	return bp_c3dw_ints(w, group, name, desc, 1, &one, &v);
}

int bp_c3dw_real(struct bp_c3dw *w, const char *group, const char *name,
                 const char *desc, double v)
{
	int one = 1;
	return bp_c3dw_reals(w, group, name, desc, 1, &one, &v);
}

int bp_c3dw_strings(struct bp_c3dw *w, const char *group, const char *name,
                    const char *desc, const char *const *s, size_t n)
{
	size_t width = 1, i, k;
	int dims[2];
	unsigned char *d;
	for (i = 0; i < n; i++) {
		size_t l = strlen(s[i]);
		if (l > 255)
			return BP_ERANGE;
		if (l > width)
			width = l;
	}
	if (n > 255)
		return BP_EINVAL;
	dims[0] = (int)width;
	dims[1] = n ? (int)n : 1;
	if (!(d = malloc(width * (size_t)dims[1])))
		return BP_ENOMEM;
	memset(d, ' ', width * (size_t)dims[1]);
	for (i = 0; i < n; i++)
		for (k = 0; s[i][k]; k++)
			d[i * width + k] = (unsigned char)s[i][k];
	return add(w, group, name, desc, desc ? strlen(desc) : 0, -1, 2, dims, d,
	           width * (size_t)dims[1]);
}

int bp_c3dw_string(struct bp_c3dw *w, const char *group, const char *name,
                   const char *desc, const char *s)
{
	size_t l = strlen(s);
	int dim;
	unsigned char *d;
	if (l > 255)
		return BP_ERANGE;
	dim = (int)l;
	if (!(d = malloc(l + 1)))
		return BP_ENOMEM;
	memcpy(d, s, l);
	return add(w, group, name, desc, desc ? strlen(desc) : 0, -1, 1, &dim, d,
	           l);
}

int bp_c3dw_copy(struct bp_c3dw *w, const struct bp_c3d_param *p)
{
	size_t es = (size_t)(p->type < 0 ? 1 : p->type), n = p->nelem, i;
	unsigned char *d;
	long gi;
	int st;
	if (p->type != -1 && p->type != 1 && p->type != 2 && p->type != 4)
		return BP_EINVAL;
	if ((st = group_n(w, p->group, p->group_desc, p->group_desclen, &gi)) !=
	    BP_OK)
		return st;
	if (!(d = malloc(n * es + 1)))
		return BP_ENOMEM;
	for (i = 0; i < n; i++) {
		const unsigned char *s = p->data + i * es;
		if (es == 1)
			d[i] = s[0];
		else if (es == 2)
			put16(w->proc, bp_c3d_word(p->processor, s), d + 2 * i);
		else if (p->processor == w->proc)
			memcpy(d + 4 * i, s, 4);
		else
			bp_c3dw_float(w->proc, bp_c3d_real(p->processor, s),
			              d + 4 * i);
	}
	return add(w, p->group, p->name, p->desc, p->desclen, p->type, p->ndim,
	           p->dims, d, n * es);
}

/* ---- writing --------------------------------------------------------- */

/* The parameter section's size in bytes, its records included. */
static size_t section_size(const struct bp_c3dw *w)
{
	size_t n = 4, i;
	for (i = 0; i < w->ng; i++)
		n += 2 + strlen(w->g[i].name) + 2 + 1 + strlen(w->g[i].desc);
	for (i = 0; i < w->np; i++)
		n += 2 + strlen(w->p[i].name) + 2 + 2 + (size_t)w->p[i].ndim +
		     w->p[i].size + 1 + strlen(w->p[i].desc);
	return n;
}

static unsigned char *put_record(int proc, unsigned char *b, int id,
                                 const char *name, const struct wparam *p,
                                 const char *desc, int last)
{
	size_t nl = strlen(name), dl = strlen(desc), rest;
	unsigned char *off;
	int k;
	b[0] = (unsigned char)nl;
	b[1] = (unsigned char)(signed char)id;
	memcpy(b + 2, name, nl);
	off = b + 2 + nl;
	b = off + 2;
	if (p) {
		b[0] = (unsigned char)(signed char)p->type;
		b[1] = (unsigned char)p->ndim;
		for (k = 0; k < p->ndim; k++)
			b[2 + k] = (unsigned char)p->dims[k];
		b += 2 + p->ndim;
		memcpy(b, p->data, p->size);
		b += p->size;
	}
	b[0] = (unsigned char)dl;
	memcpy(b + 1, desc, dl);
	b += 1 + dl;
	rest = (size_t)(b - off);
	put16(proc, last ? 0u : (unsigned)rest, off);
	return b;
}

static int set_layout(struct bp_c3dw *w, const struct bp_c3dw_layout *L,
                      long data_start)
{
	long v[2];
	int two = 2, st;
	unsigned long last = L->first_frame + L->nframes - 1;
	if ((st = bp_c3dw_int(w, "POINT", "USED", "number of points",
	                      (long)L->npoints)) != BP_OK ||
	    (st = bp_c3dw_real(w, "POINT", "SCALE", "3D scale factor",
	                       L->is_float ? -L->scale : L->scale)) != BP_OK ||
	    (st = bp_c3dw_real(w, "POINT", "RATE", "3D sample rate",
	                       L->rate)) != BP_OK ||
	    (st = bp_c3dw_int(w, "POINT", "FRAMES", "number of frames",
	                      L->nframes > 65535 ? 65535 : (long)L->nframes)) !=
	    BP_OK ||
	    (st = bp_c3dw_int(w, "POINT", "DATA_START", "first data block",
	                      data_start > 65535 ? 0 : data_start)) != BP_OK)
		return st;
	if (L->nframes == 0)
		last = L->first_frame;
	v[0] = (long)(L->first_frame & 0xffff);
	v[1] = (long)(L->first_frame >> 16);
	if ((st = bp_c3dw_ints(w, "TRIAL", "ACTUAL_START_FIELD", "first frame",
	                       1, &two, v)) != BP_OK)
		return st;
	v[0] = (long)(last & 0xffff);
	v[1] = (long)(last >> 16);
	if ((st = bp_c3dw_ints(w, "TRIAL", "ACTUAL_END_FIELD", "last frame", 1,
	                       &two, v)) != BP_OK)
		return st;
	if (L->analog_channels || bp_c3dw_has(w, "ANALOG", NULL))
		if ((st = bp_c3dw_int(w, "ANALOG", "USED", "analog channels",
		                      (long)L->analog_channels)) != BP_OK)
			return st;
	return BP_OK;
}

int bp_c3dw_header_events(struct bp_c3dw *w, size_t n, const double *times,
                          const char *const *labels)
{
	size_t i, k, len;
	if (n > BP_C3DW_HEADER_EVENTS)
		return BP_EINVAL;
	for (i = 0; i < n; i++) {
		len = strlen(labels[i]);
		if (!real_fits(times[i]) || len < 1 || len > 4)
			return BP_EINVAL;
		for (k = 0; k < len; k++)
			if (labels[i][k] < 32 || labels[i][k] > 126)
				return BP_EINVAL;
	}
	for (i = 0; i < n; i++) {
		w->hev_time[i] = times[i];
		memset(w->hev_label[i], ' ', 4);
		memcpy(w->hev_label[i], labels[i], strlen(labels[i]));
	}
	w->nhev = n;
	return BP_OK;
}

int bp_c3dw_begin(struct bp_c3dw *w, FILE *f, const struct bp_c3dw_layout *L)
{
	unsigned char hdr[BLOCK], *ps, *b;
	size_t size, nblocks, i, j, nrec, r;
	long data_start;
	int st;
	unsigned long last;
	if (!(L->rate > 0) || !real_fits(L->rate) || L->npoints > 65535 ||
	    L->first_frame < 1 || L->nframes > 4294967295ul - L->first_frame + 1 ||
	    !(L->scale > 0) || !real_fits(L->scale) ||
	    L->analog_channels * L->analog_per_frame > 65535 ||
	    (L->analog_channels && !L->analog_per_frame))
		return BP_EINVAL;
	w->L = *L;
	/* DATA_START's value does not change the section's size. */
	if ((st = set_layout(w, L, 0)) != BP_OK)
		return st;
	size = section_size(w);
	nblocks = (size + BLOCK - 1) / BLOCK;
	if (nblocks > 255)
		return BP_ERANGE;
	data_start = 2 + (long)nblocks;
	if ((st = set_layout(w, L, data_start)) != BP_OK)
		return st;
	if (!(ps = calloc(nblocks, BLOCK)))
		return BP_ENOMEM;
	ps[0] = 1;
	ps[1] = 0x50;
	ps[2] = (unsigned char)nblocks;
	ps[3] = (unsigned char)(83 + w->proc);
	b = ps + 4;
	nrec = w->ng + w->np;
	r = 0;
	for (i = 0; i < w->ng; i++) {
		b = put_record(w->proc, b, -(int)(i + 1), w->g[i].name, NULL,
		               w->g[i].desc, ++r == nrec);
		for (j = 0; j < w->np; j++)
			if (w->p[j].group == (int)i)
				b = put_record(w->proc, b, (int)(i + 1), w->p[j].name,
				               &w->p[j], w->p[j].desc, ++r == nrec);
	}
	memset(hdr, 0, sizeof hdr);
	last = L->first_frame + L->nframes - 1;
	if (L->nframes == 0)
		last = L->first_frame - 1;
	hdr[0] = 2;
	hdr[1] = 0x50;
	put16(w->proc, (unsigned)L->npoints, hdr + 2);
	put16(w->proc, (unsigned)(L->analog_channels * L->analog_per_frame),
	      hdr + 4);
	put16(w->proc, L->first_frame > 65535 ? 65535u : (unsigned)L->first_frame,
	      hdr + 6);
	put16(w->proc, last > 65535 ? 65535u : (unsigned)last, hdr + 8);
	put16(w->proc, 10, hdr + 10);
	bp_c3dw_float(w->proc, L->is_float ? -L->scale : L->scale, hdr + 12);
	put16(w->proc, (unsigned)(data_start > 65535 ? 0 : data_start), hdr + 16);
	put16(w->proc, (unsigned)L->analog_per_frame, hdr + 18);
	bp_c3dw_float(w->proc, L->rate, hdr + 20);
	/* The event block: the key, the count (word 151), the times (words
	 * 153-188), the display flags (189-197: 0, on), the labels (199-234). */
	put16(w->proc, 12345, hdr + 298);
	put16(w->proc, (unsigned)w->nhev, hdr + 300);
	for (i = 0; i < w->nhev; i++) {
		bp_c3dw_float(w->proc, w->hev_time[i], hdr + 304 + 4 * i);
		memcpy(hdr + 396 + 4 * i, w->hev_label[i], 4);
	}
	w->recsize = (L->npoints * 4 + L->analog_channels * L->analog_per_frame) *
	             (L->is_float ? 4 : 2);
	free(w->rec);
	if (!(w->rec = malloc(w->recsize + 1))) {
		free(ps);
		return BP_ENOMEM;
	}
	w->written = 0;
	w->bytes = 0;
	st = fwrite(hdr, 1, BLOCK, f) == BLOCK &&
	     fwrite(ps, BLOCK, nblocks, f) == nblocks ? BP_OK : BP_EIO;
	free(ps);
	w->bytes = (unsigned long long)BLOCK * (1 + nblocks);
	return st;
}

/* A value as a 16-bit integer, up to hi (32767; 65535 for analog
 * samples, which ANALOG:FORMAT UNSIGNED reads unsigned): BP_ERANGE when
 * it does not fit. */
static int put_int(int proc, double x, double hi, unsigned char *b)
{
	double r = floor(x + 0.5);
	if (!(r >= -32768 && r <= hi))
		return BP_ERANGE;
	put16(proc, (unsigned)((long)r & 0xffff), b);
	return BP_OK;
}

int bp_c3dw_frame(struct bp_c3dw *w, FILE *f, const double *xyz,
                  const double *analog)
{
	const struct bp_c3dw_layout *L = &w->L;
	size_t i, j, na = L->analog_channels * L->analog_per_frame;
	unsigned char *b = w->rec;
	int fl = L->is_float, st;
	if (w->written >= L->nframes)
		return BP_ERANGE;
	if (fl) {
		/* Checked first: a frame is written whole or not at all. */
		for (i = 0; i < L->npoints; i++) {
			const double *q = xyz + 3 * i;
			if (isfinite(q[0]) && isfinite(q[1]) && isfinite(q[2]) &&
			    !(real_fits(q[0]) && real_fits(q[1]) && real_fits(q[2])))
				return BP_ERANGE;
		}
		for (i = 0; analog && i < na; i++)
			if (isfinite(analog[i]) && !real_fits(analog[i]))
				return BP_ERANGE;
	}
	for (i = 0; i < L->npoints; i++) {
		const double *q = xyz + 3 * i;
		int valid = isfinite(q[0]) && isfinite(q[1]) && isfinite(q[2]);
		for (j = 0; j < 3; j++) {
			double x = valid ? q[j] : 0.0;
			if (fl)
				bp_c3dw_float(w->proc, x, b);
			else if ((st = put_int(w->proc, x / L->scale, 32767, b)) !=
			         BP_OK)
				return st;
			b += fl ? 4 : 2;
		}
		if (fl)
			bp_c3dw_float(w->proc, valid ? 0.0 : -1.0, b);
		else
			put16(w->proc, valid ? 0u : 0xffffu, b);
		b += fl ? 4 : 2;
	}
	for (i = 0; i < na; i++) {
		double x = analog ? analog[i] : 0.0;
		if (fl)
			bp_c3dw_float(w->proc, x, b);
		else if ((st = put_int(w->proc, x, 65535, b)) != BP_OK)
			return st;
		b += fl ? 4 : 2;
	}
	if (fwrite(w->rec, 1, w->recsize, f) != w->recsize)
		return BP_EIO;
	w->written++;
	w->bytes += w->recsize;
	return BP_OK;
}

int bp_c3dw_end(struct bp_c3dw *w, FILE *f)
{
	static const unsigned char zero[BLOCK];
	size_t pad = (size_t)((BLOCK - w->bytes % BLOCK) % BLOCK);
	if (w->written != w->L.nframes)
		return BP_EINVAL;
	if (pad && fwrite(zero, 1, pad, f) != pad)
		return BP_EIO;
	w->bytes += pad;
	return BP_OK;
}
