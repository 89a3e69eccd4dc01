/*
 * stream.c - the bonepose stream reader and writer (see stream.h and
 * bonepose-stream(5)).
 *
 * The reader keeps one block buffer; a line is a pointer into it, valid
 * until the next line is read, and the fields of a row point into that
 * line.  Nothing grows with the number of rows.  The writer formats into
 * its own buffer and hands it to write(2) in large blocks.
 */
#include "bonepose/bonepose.h"
#include "num_fast.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define READ_BLOCK (256 * 1024)

enum rstate { R_START, R_DATA, R_ENDED };

struct bp_reader {
	FILE *f;
	int own;                 /* close f at the end */
	char *name;
	unsigned flags;

	char *buf;               /* bytes [pos, len) not yet consumed */
	size_t cap, len, pos;
	long long offset;        /* file offset of buf[0] */
	int eof;
	long line;               /* number of the line read last */

	char errmsg[600];
	long errline;

	enum rstate state;
	int started;             /* a table has been seen */
	char kind[64];
	size_t table_index;
	struct bp_meta meta;
	size_t ncols;
	char *namebuf;           /* the header line, NUL-separated */
	char **names;
	unsigned char *is_text;
	double *vals;
	double *parsed;          /* vals as parsed (bp_writer_row_from()) */
	unsigned char *canon;    /* field k is canonical (bp_num_canonical_) */
	const char **fstart;
	size_t *flen;
	unsigned long nrows;
	long long data_offset;   /* file offset of the first data row */
	long data_line;          /* line number of the header row */
	long magic_line;         /* line number of the table's first line */
};

static const char *const known_kinds[] = {"markers", "kinematics", "pose",
                                          "stats", "artifacts",
                                          "artifacts-table", "subject",
                                          "pattern", "fblparams", NULL};

static int rerr(struct bp_reader *r, int status, const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 3, 4)))
#endif
	;

static int rerr(struct bp_reader *r, int status, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(r->errmsg, sizeof r->errmsg, fmt, ap);
	va_end(ap);
	r->errline = r->line;
	return status;
}

/* Quote at most 40 bytes of s for a message. */
static const char *quote(const char *s, size_t n, char *out, size_t outsz)
{
	size_t i, j = 0;
	for (i = 0; i < n && j + 5 < outsz; i++) {
		unsigned char c = (unsigned char)s[i];
		if (i == 40) {
			out[j++] = '.';
			out[j++] = '.';
			out[j++] = '.';
			break;
		}
		out[j++] = (c < 0x20 || c >= 0x7f) ? '?' : (char)c;
	}
	out[j] = '\0';
	return out;
}

static int spool(struct bp_reader *r)
{
	FILE *t = tmpfile();
	char *b;
	size_t n;
	if (!t)
		return rerr(r, BP_EIO, "cannot create a temporary file: %s",
		            strerror(errno));
	b = malloc(READ_BLOCK);
	if (!b) {
		fclose(t);
		return BP_ENOMEM;
	}
	while ((n = fread(b, 1, READ_BLOCK, r->f)) > 0) {
		if (fwrite(b, 1, n, t) != n) {
			free(b);
			fclose(t);
			return rerr(r, BP_EIO, "cannot spool input: %s",
			            strerror(errno));
		}
	}
	free(b);
	if (ferror(r->f)) {
		fclose(t);
		return rerr(r, BP_EIO, "read error: %s", strerror(errno));
	}
	if (r->own)
		fclose(r->f);
	rewind(t);
	r->f = t;
	r->own = 1;
	return BP_OK;
}

int bp_reader_open(struct bp_reader **rp, const char *path, unsigned flags)
{
	struct bp_reader *r = calloc(1, sizeof *r);
	int st;
	*rp = NULL;
	if (!r)
		return BP_ENOMEM;
	r->flags = flags;
	bp_meta_init(&r->meta);
	if (!path || strcmp(path, "-") == 0) {
		r->f = stdin;
		r->name = strdup("<stdin>");
	} else {
		struct stat sb;
		r->f = fopen(path, "rb");
		if (!r->f) {
			int e = errno;
			free(r);
			errno = e;
			return BP_EIO;
		}
		if (fstat(fileno(r->f), &sb) == 0 && S_ISDIR(sb.st_mode)) {
			fclose(r->f);
			free(r);
			errno = EISDIR;
			return BP_EIO;
		}
		r->own = 1;
		r->name = strdup(path);
	}
	r->cap = READ_BLOCK;
	r->buf = malloc(r->cap);
	if (!r->name || !r->buf) {
		bp_reader_close(r);
		return BP_ENOMEM;
	}
	if ((flags & BP_READ_REWINDABLE) && fseeko(r->f, 0, SEEK_CUR) != 0) {
		st = spool(r);
		if (st != BP_OK) {
			bp_reader_close(r);
			return st;
		}
	}
	if (flags & BP_READ_REWINDABLE)
		r->offset = ftello(r->f);
	*rp = r;
	return BP_OK;
}

struct bp_reader *bp_reader_open_or_die(const char *path, unsigned flags)
{
	struct bp_reader *r;
	int st = bp_reader_open(&r, path, flags);
	if (st == BP_EIO)
		bp_fatal("%s: %s", path ? path : "<stdin>", strerror(errno));
	if (st != BP_OK)
		bp_fatal("%s: %s", path ? path : "<stdin>", bp_strstatus(st));
	return r;
}

static void free_table(struct bp_reader *r)
{
	free(r->namebuf);
	free(r->names);
	free(r->is_text);
	free(r->vals);
	free(r->parsed);
	free(r->canon);
	free(r->fstart);
	free(r->flen);
	r->namebuf = NULL;
	r->names = NULL;
	r->is_text = NULL;
	r->vals = NULL;
	r->parsed = NULL;
	r->canon = NULL;
	r->fstart = NULL;
	r->flen = NULL;
	r->ncols = 0;
}

void bp_reader_close(struct bp_reader *r)
{
	if (!r)
		return;
	if (r->own && r->f)
		fclose(r->f);
	free_table(r);
	bp_meta_free(&r->meta);
	free(r->buf);
	free(r->name);
	free(r);
}

const char *bp_reader_name(const struct bp_reader *r) { return r->name; }
long bp_reader_line(const struct bp_reader *r) { return r->line; }
const char *bp_reader_error(const struct bp_reader *r) { return r->errmsg; }
long bp_reader_error_line(const struct bp_reader *r) { return r->errline; }

void bp_reader_format_error(const struct bp_reader *r, char *buf, size_t n)
{
	if (r->errline > 0)
		snprintf(buf, n, "%s:%ld: %s", r->name, r->errline, r->errmsg);
	else
		snprintf(buf, n, "%s: %s", r->name, r->errmsg);
}

void bp_reader_die(const struct bp_reader *r)
{
	bp_fatal_at(r->name, r->errline, "%s", r->errmsg);
}

/*
 * Read one line into *line (without its newline and a CR before it).
 * BP_OK, BP_EOF at a clean end, or an error.
 */
static int read_line(struct bp_reader *r, char **line, size_t *llen)
{
	for (;;) {
		char *start = r->buf + r->pos;
		char *nl = r->pos < r->len ? memchr(start, '\n', r->len - r->pos)
		                           : NULL;
		size_t n;
		if (nl) {
			n = (size_t)(nl - start);
			r->pos += n + 1;
			r->line++;
			if (n && start[n - 1] == '\r')
				n--;
			if (memchr(start, '\0', n))
				return rerr(r, BP_EPARSE,
				            "binary data (a NUL byte): not a "
				            "bonepose stream");
			*line = start;
			*llen = n;
			return BP_OK;
		}
		if (r->eof) {
			if (r->pos < r->len) {
				r->line++;
				if (memchr(start, '\0', r->len - r->pos))
					return rerr(r, BP_EPARSE,
					            "binary data (a NUL byte): not a "
					            "bonepose stream");
				return rerr(r, BP_ETRUNC,
				            "stream cut short: the last line has "
				            "no newline (did the producer fail?)");
			}
			return BP_EOF;
		}
		/* Keep the partial line, make room, read more. */
		if (r->pos > 0) {
			memmove(r->buf, r->buf + r->pos, r->len - r->pos);
			r->offset += (long long)r->pos;
			r->len -= r->pos;
			r->pos = 0;
		}
		if (r->len == r->cap) {
			char *nb;
			if (r->cap >= (size_t)BP_STREAM_MAX_LINE) {
				r->line++;
				return rerr(r, BP_EPARSE,
				            "line longer than %ld bytes",
				            (long)BP_STREAM_MAX_LINE);
			}
			nb = realloc(r->buf, r->cap * 2);
			if (!nb)
				return rerr(r, BP_ENOMEM, "out of memory");
			r->buf = nb;
			r->cap *= 2;
		}
		{
			size_t got = fread(r->buf + r->len, 1, r->cap - r->len, r->f);
			if (got == 0) {
				if (ferror(r->f))
					return rerr(r, BP_EIO, "read error: %s",
					            strerror(errno));
				r->eof = 1;
			}
			r->len += got;
		}
	}
}

static int starts(const char *s, size_t n, const char *prefix)
{
	size_t k = strlen(prefix);
	return n >= k && memcmp(s, prefix, k) == 0;
}

static int is_end_line(const char *s, size_t n)
{
	return starts(s, n, "# end") && (n == 5 || s[5] == ' ');
}

/* Parse "# bonepose KIND VERSION". */
static int parse_magic(struct bp_reader *r, const char *s, size_t n)
{
	char tmp[128], q[64];
	char kind[64];
	unsigned long version;
	char extra;
	int i;
	if (!starts(s, n, "# bonepose ")) {
		if (!r->started)
			return rerr(r, BP_EPARSE,
			            "not a bonepose stream: the first line "
			            "must be '# bonepose KIND VERSION', not '%s'",
			            quote(s, n, q, sizeof q));
		return rerr(r, BP_EPARSE,
		            "unexpected line after the end of a table: '%s' "
		            "(a new table starts with '# bonepose KIND VERSION')",
		            quote(s, n, q, sizeof q));
	}
	if (n >= sizeof tmp)
		return rerr(r, BP_EPARSE, "malformed first line of a table");
	memcpy(tmp, s, n);
	tmp[n] = '\0';
	if (sscanf(tmp, "# bonepose %63s %lu%c", kind, &version, &extra) != 2)
		return rerr(r, BP_EPARSE,
		            "malformed first line '%s' (expected '# bonepose "
		            "KIND VERSION')", quote(s, n, q, sizeof q));
	for (i = 0; known_kinds[i]; i++)
		if (strcmp(kind, known_kinds[i]) == 0)
			break;
	if (!known_kinds[i])
		return rerr(r, BP_EPARSE,
		            "unknown stream kind '%s' (known: markers, "
		            "kinematics, pose, stats, artifacts, "
		            "artifacts-table, subject, pattern, fblparams)",
		            kind);
	if (version != BP_STREAM_VERSION)
		return rerr(r, BP_EPARSE,
		            "unsupported version %lu of the '%s' stream (this "
		            "bonepose reads version %d)", version, kind,
		            BP_STREAM_VERSION);
	snprintf(r->kind, sizeof r->kind, "%s", kind);
	return BP_OK;
}

static const struct bp_reader *sort_ctx;
static int cmp_names(const void *a, const void *b)
{
	const size_t ia = *(const size_t *)a, ib = *(const size_t *)b;
	int c = strcmp(sort_ctx->names[ia], sort_ctx->names[ib]);
	if (c)
		return c;
	return ia < ib ? -1 : ia > ib;
}

static int parse_header(struct bp_reader *r, const char *s, size_t n)
{
	size_t i, k, ncols = 1;
	char *p;
	size_t *idx;
	for (i = 0; i < n; i++)
		if (s[i] == '\t')
			ncols++;
	if (n == 0)
		return rerr(r, BP_EPARSE, "empty header row");
	if (ncols > BP_STREAM_MAX_COLS)
		return rerr(r, BP_EPARSE, "too many columns: %zu (the limit is %d)",
		            ncols, BP_STREAM_MAX_COLS);
	free_table(r);
	r->namebuf = malloc(n + 1);
	r->names = malloc(ncols * sizeof *r->names);
	r->is_text = calloc(ncols, 1);
	r->vals = malloc(ncols * sizeof *r->vals);
	r->parsed = malloc(ncols * sizeof *r->parsed);
	r->canon = malloc(ncols);
	r->fstart = malloc(ncols * sizeof *r->fstart);
	r->flen = malloc(ncols * sizeof *r->flen);
	if (!r->namebuf || !r->names || !r->is_text || !r->vals || !r->fstart ||
	    !r->flen || !r->parsed || !r->canon)
		return rerr(r, BP_ENOMEM, "out of memory");
	memcpy(r->namebuf, s, n);
	r->namebuf[n] = '\0';
	r->ncols = ncols;
	p = r->namebuf;
	for (k = 0; k < ncols; k++) {
		char *t = strchr(p, '\t');
		if (t)
			*t = '\0';
		r->names[k] = p;
		if (!*p)
			return rerr(r, BP_EPARSE, "empty column name (column %zu "
			            "of the header row)", k + 1);
		p = t ? t + 1 : p + strlen(p);
	}
	idx = malloc(ncols * sizeof *idx);
	if (!idx)
		return rerr(r, BP_ENOMEM, "out of memory");
	for (k = 0; k < ncols; k++)
		idx[k] = k;
	sort_ctx = r;
	qsort(idx, ncols, sizeof *idx, cmp_names);
	for (k = 1; k < ncols; k++) {
		if (strcmp(r->names[idx[k - 1]], r->names[idx[k]]) == 0) {
			char q[64];
			int st = rerr(r, BP_EPARSE,
			              "duplicate column name '%s' (columns %zu "
			              "and %zu)",
			              quote(r->names[idx[k]],
			                    strlen(r->names[idx[k]]), q, sizeof q),
			              idx[k - 1] + 1, idx[k] + 1);
			free(idx);
			return st;
		}
	}
	free(idx);
	return BP_OK;
}

int bp_reader_next_table(struct bp_reader *r)
{
	char *s;
	size_t n;
	int st;

	/* Finish the current table first, checking it. */
	while (r->state == R_DATA) {
		st = bp_reader_row(r);
		if (st == BP_EOF)
			break;
		if (st != BP_OK)
			return st;
	}
	st = read_line(r, &s, &n);
	if (st == BP_EOF) {
		if (!r->started)
			return rerr(r, BP_EPARSE, "empty input: no stream");
		return BP_EOF;
	}
	if (st != BP_OK)
		return st;
	st = parse_magic(r, s, n);
	if (st != BP_OK)
		return st;
	r->magic_line = r->line;
	if (r->started)
		r->table_index++;
	r->started = 1;
	bp_meta_clear(&r->meta);
	for (;;) {
		st = read_line(r, &s, &n);
		if (st == BP_EOF)
			return rerr(r, BP_ETRUNC,
			            "stream cut short: no header row");
		if (st != BP_OK)
			return st;
		if (n == 0 || s[0] != '#')
			break;
		if (starts(s, n, "# bonepose ") || is_end_line(s, n))
			return rerr(r, BP_EPARSE, "table has no header row");
		{
			char *l = malloc(n + 1);
			if (!l)
				return rerr(r, BP_ENOMEM, "out of memory");
			memcpy(l, s, n);
			l[n] = '\0';
			st = bp_meta_add_line(&r->meta, l);
			free(l);
			if (st != BP_OK)
				return rerr(r, st, "cannot keep metadata line");
		}
	}
	st = parse_header(r, s, n);
	if (st != BP_OK)
		return st;
	r->data_offset = r->offset + (long long)r->pos;
	r->data_line = r->line;
	r->nrows = 0;
	r->state = R_DATA;
	return BP_OK;
}

void bp_reader_next_table_or_die(struct bp_reader *r)
{
	int st = bp_reader_next_table(r);
	if (st == BP_EOF)
		bp_fatal_at(r->name, r->line, "no table in the stream");
	if (st != BP_OK)
		bp_reader_die(r);
}

void bp_reader_goto_table_or_die(struct bp_reader *r, size_t index,
                                 const char *opt)
{
	int st;
	bp_reader_next_table_or_die(r);
	while (r->table_index < index) {
		while (bp_reader_row_or_die(r))
			;
		st = bp_reader_next_table(r);
		if (st == BP_EOF)
			bp_fatal("%s: %s %zu: the stream has only %zu table%s (0 to "
			         "%zu)", r->name, opt, index, r->table_index + 1,
			         r->table_index ? "s" : "", r->table_index);
		if (st != BP_OK)
			bp_reader_die(r);
	}
}

int bp_reader_another_table(struct bp_reader *r, long trials)
{
	int st = bp_reader_next_table(r);
	if (st == BP_EOF)
		return 0;
	if (st != BP_OK)
		bp_reader_die(r);
	if (trials)
		bp_fatal_at(r->name, r->line,
		            "--trials needs an input of a single table");
	return 1;
}

const char *bp_reader_kind(const struct bp_reader *r) { return r->kind; }
size_t bp_reader_table_index(const struct bp_reader *r)
{
	return r->table_index;
}
const struct bp_meta *bp_reader_meta(const struct bp_reader *r)
{
	return &r->meta;
}
size_t bp_reader_ncols(const struct bp_reader *r) { return r->ncols; }
const char *bp_reader_colname(const struct bp_reader *r, size_t col)
{
	return col < r->ncols ? r->names[col] : NULL;
}

long bp_reader_find(const struct bp_reader *r, const char *name)
{
	size_t i;
	for (i = 0; i < r->ncols; i++)
		if (strcmp(r->names[i], name) == 0)
			return (long)i;
	return -1;
}

size_t bp_reader_require(const struct bp_reader *r, const char *name)
{
	long i = bp_reader_find(r, name);
	if (i < 0)
		bp_fatal_at(r->name, r->data_line,
		            "required column '%s' missing from the '%s' stream",
		            name, r->kind);
	return (size_t)i;
}

int bp_reader_find_point(const struct bp_reader *r, const char *name,
                         long idx[3])
{
	static const char *const ax[3] = {".x", ".y", ".z"};
	char col[256];
	int k;
	for (k = 0; k < 3; k++) {
		if (snprintf(col, sizeof col, "%s%s", name, ax[k]) >=
		    (int)sizeof col)
			return BP_EINVAL;
		idx[k] = bp_reader_find(r, col);
		if (idx[k] < 0)
			return BP_EINVAL;
	}
	return BP_OK;
}

size_t bp_reader_points(const struct bp_reader *r, char ***names)
{
	size_t i, n = 0;
	char **w = malloc((r->ncols + 1) * sizeof *w);
	*names = w;
	if (!w)
		bp_fatal("out of memory");
	for (i = 0; i < r->ncols; i++) {
		const char *c = r->names[i];
		size_t l = strlen(c);
		long idx[3];
		char *base;
		if (l < 3 || strcmp(c + l - 2, ".x") != 0)
			continue;
		base = strndup(c, l - 2);
		if (!base)
			bp_fatal("out of memory");
		if (bp_reader_find_point(r, base, idx) == BP_OK)
			w[n++] = base;
		else
			free(base);
	}
	return n;
}

int bp_reader_open_kind(struct bp_reader **r, const char *path,
                        const char *kind, char *msg, size_t msglen)
{
	int st = bp_reader_open(r, path, 0);
	if (st != BP_OK) {
		snprintf(msg, msglen, "%s: %s", path ? path : "<stdin>",
		         strerror(errno));
		*r = NULL;
		return st;
	}
	st = bp_reader_next_table(*r);
	if (st != BP_OK) {
		bp_reader_format_error(*r, msg, msglen);
		st = st == BP_EOF ? BP_EPARSE : st;
	} else if (strcmp((*r)->kind, kind) != 0) {
		snprintf(msg, msglen, "%s:%ld: expected a '%s' stream, got a '%s' "
		         "stream", (*r)->name, (*r)->magic_line, kind, (*r)->kind);
		st = BP_EPARSE;
	}
	if (st != BP_OK) {
		bp_reader_close(*r);
		*r = NULL;
	}
	return st;
}

void bp_reader_expect_kind(const struct bp_reader *r, const char *kind)
{
	if (strcmp(r->kind, kind) != 0)
		bp_fatal_at(r->name, r->magic_line,
		            "expected a '%s' stream, got a '%s' stream", kind,
		            r->kind);
}

void bp_reader_set_text(struct bp_reader *r, size_t col)
{
	if (col < r->ncols)
		r->is_text[col] = 1;
}

/* is_text: 0 a number, 1 text, 2 a skipped number (both of the latter go
 * past the number scan and read NaN). */
void bp_reader_skip(struct bp_reader *r, size_t col, int skip)
{
	if (col < r->ncols && r->is_text[col] != 1)
		r->is_text[col] = skip ? 2 : 0;
}

int bp_reader_row(struct bp_reader *r)
{
	char *s, *p, *e;
	size_t n, k;
	int st;
	char q[64];

	if (r->state != R_DATA)
		return BP_EOF;
	st = read_line(r, &s, &n);
	if (st == BP_EOF)
		return rerr(r, BP_ETRUNC,
		            "stream cut short: the table has no '# end' line "
		            "(did the producer fail?)");
	if (st != BP_OK)
		return st;
	if (n && s[0] == '#') {
		unsigned long declared;
		char tmp[64], extra;
		if (!is_end_line(s, n)) {
			if (starts(s, n, "# bonepose "))
				return rerr(r, BP_ETRUNC,
				            "a new table starts before the '# end' "
				            "line of the previous one (stream cut "
				            "short?)");
			return rerr(r, BP_EPARSE,
			            "a '#' line inside the table's data; metadata "
			            "and comments go before the header row");
		}
		if (n >= sizeof tmp)
			return rerr(r, BP_EPARSE, "malformed end line");
		memcpy(tmp, s, n);
		tmp[n] = '\0';
		if (sscanf(tmp, "# end %lu%c", &declared, &extra) != 1)
			return rerr(r, BP_EPARSE,
			            "malformed end line '%s' (expected '# end N')",
			            quote(s, n, q, sizeof q));
		if (declared != r->nrows)
			return rerr(r, BP_ETRUNC,
			            "the end line says %lu rows, but the table has "
			            "%lu (rows lost?)", declared, r->nrows);
		r->state = R_ENDED;
		return BP_EOF;
	}
	p = s;
	e = s + n;
	for (k = 0;; k++) {
		char *t;
		size_t fl;
		if (k >= r->ncols) {
			size_t nf = k + 1;
			t = memchr(p, '\t', (size_t)(e - p));
			while (t) {
				t = memchr(t + 1, '\t', (size_t)(e - t - 1));
				nf++;
			}
			return rerr(r, BP_EPARSE,
			            "row has %zu fields, the header has %zu", nf,
			            r->ncols);
		}
		/* Fast path: scan the number and the field in one pass; the
		 * field must end right where the number does. */
		if (!r->is_text[k]) {
			int canon;
			const char *q = bp_num_scan_fast_c(p, e, &r->vals[k],
			                                   &canon);
			if (q && (q == e || *q == '\t')) {
				r->canon[k] = (unsigned char)canon;
				r->fstart[k] = p;
				r->flen[k] = (size_t)(q - p);
				if (q == e)
					break;
				p = (char *)q + 1;
				continue;
			}
		}
		t = memchr(p, '\t', (size_t)(e - p));
		fl = t ? (size_t)(t - p) : (size_t)(e - p);
		r->fstart[k] = p;
		r->flen[k] = fl;
		r->canon[k] = 0;
		if (r->is_text[k]) {
			r->vals[k] = NAN;
		} else {
			st = bp_num_parse(p, fl, &r->vals[k]);
			if (st != BP_OK)
				return rerr(r, st, "column '%s': %s '%s'",
				            r->names[k],
				            st == BP_ERANGE ? "number out of range"
				                            : "invalid number",
				            quote(p, fl, q, sizeof q));
			r->canon[k] = (unsigned char)bp_num_canonical_(p, fl);
		}
		if (!t)
			break;
		p = t + 1;
	}
	if (k + 1 != r->ncols)
		return rerr(r, BP_EPARSE, "row has %zu fields, the header has %zu",
		            k + 1, r->ncols);
	memcpy(r->parsed, r->vals, r->ncols * sizeof *r->vals);
	r->nrows++;
	return BP_OK;
}

int bp_reader_row_or_die(struct bp_reader *r)
{
	int st = bp_reader_row(r);
	if (st == BP_OK)
		return 1;
	if (st == BP_EOF)
		return 0;
	bp_reader_die(r);
}

double *bp_reader_values(struct bp_reader *r) { return r->vals; }

const char *bp_reader_field(const struct bp_reader *r, size_t col,
                            size_t *len)
{
	*len = r->flen[col];
	return r->fstart[col];
}

unsigned long bp_reader_nrows(const struct bp_reader *r) { return r->nrows; }

int bp_reader_rewind_table(struct bp_reader *r)
{
	if (!(r->flags & BP_READ_REWINDABLE))
		return rerr(r, BP_EINVAL, "stream not opened rewindable");
	if (fseeko(r->f, (off_t)r->data_offset, SEEK_SET) != 0)
		return rerr(r, BP_EIO, "cannot seek: %s", strerror(errno));
	clearerr(r->f);
	r->offset = r->data_offset;
	r->len = r->pos = 0;
	r->eof = 0;
	r->line = r->data_line;
	r->nrows = 0;
	r->state = R_DATA;
	return BP_OK;
}

/* ---- writer ---------------------------------------------------------- */

#define WBUF (128 * 1024)

struct bp_writer {
	int fd;
	FILE *f;                 /* opened by us, or NULL for stdout */
	unsigned flags;
	int status;
	int err;                 /* errno of the first error */
	char *buf;
	size_t len;
	size_t line_end;         /* buf[0, line_end) holds whole lines */
	unsigned long long sent; /* bytes written out so far */
	size_t ncols, nfields;
	unsigned long nrows;
	struct bp_writer *next;  /* the list of open writers */
};

/*
 * A program that exits (bp_fatal) with a writer still open failed part way
 * through its output.  At exit, the whole lines it has formatted are
 * written, then an unterminated line: every bonepose reader reports that
 * as a stream cut short, even when the failure fell between two tables,
 * so a partial output is never taken for a complete one, and what was
 * computed before the failure (complete tables, complete rows) is kept.
 */
static struct bp_writer *open_writers;

#define FAILED_LINE "# bonepose: the program writing this stream failed; " \
	"the stream is incomplete"

static void writers_at_exit(void)
{
	struct bp_writer *w;
	for (w = open_writers; w; w = w->next) {
		size_t off = 0;
		if (w->status != BP_OK)
			continue;
		w->len = w->line_end;
		if (w->sent + w->len == 0)
			continue;
		memcpy(w->buf + w->len, FAILED_LINE, sizeof FAILED_LINE - 1);
		w->len += sizeof FAILED_LINE - 1;
		while (off < w->len) {
			ssize_t k = write(w->fd, w->buf + off, w->len - off);
			if (k < 0 && errno == EINTR)
				continue;
			if (k <= 0)
				break;
			off += (size_t)k;
		}
	}
}

static void writer_link(struct bp_writer *w)
{
	static int registered;
	if (!registered) {
		registered = 1;
		atexit(writers_at_exit);
	}
	w->next = open_writers;
	open_writers = w;
}

static void writer_unlink(struct bp_writer *w)
{
	struct bp_writer **p;
	for (p = &open_writers; *p; p = &(*p)->next)
		if (*p == w) {
			*p = w->next;
			return;
		}
}

int bp_writer_open(struct bp_writer **wp, const char *path, unsigned flags)
{
	struct bp_writer *w = calloc(1, sizeof *w);
	*wp = NULL;
	if (!w)
		return BP_ENOMEM;
	w->buf = malloc(WBUF + sizeof FAILED_LINE);
	if (!w->buf) {
		free(w);
		return BP_ENOMEM;
	}
	w->flags = flags;
	if (!path || strcmp(path, "-") == 0) {
		fflush(stdout);
		w->fd = STDOUT_FILENO;
	} else {
		w->f = fopen(path, "wb");
		if (!w->f) {
			int e = errno;
			free(w->buf);
			free(w);
			errno = e;
			return BP_EIO;
		}
		w->fd = fileno(w->f);
	}
	writer_link(w);
	*wp = w;
	return BP_OK;
}

struct bp_writer *bp_writer_open_or_die(const char *path)
{
	struct bp_writer *w;
	if (bp_writer_open(&w, path, BP_WRITE_FATAL) != BP_OK)
		bp_fatal("%s: %s", path, strerror(errno));
	return w;
}

static void wflush(struct bp_writer *w)
{
	size_t off = 0;
	if (w->status != BP_OK) {
		w->len = 0;
		return;
	}
	while (off < w->len) {
		ssize_t k = write(w->fd, w->buf + off, w->len - off);
		if (k < 0) {
			if (errno == EINTR)
				continue;
			w->status = BP_EIO;
			w->err = errno;
			if (w->flags & BP_WRITE_FATAL)
				bp_fatal("write error: %s", strerror(errno));
			break;
		}
		off += (size_t)k;
	}
	w->sent += off;
	w->len = 0;
	w->line_end = 0;
}

static void wput(struct bp_writer *w, const char *s, size_t n)
{
	while (n) {
		size_t room = WBUF - w->len;
		size_t k = n < room ? n : room;
		memcpy(w->buf + w->len, s, k);
		w->len += k;
		s += k;
		n -= k;
		if (w->len == WBUF)
			wflush(w);
	}
}

int bp_writer_close(struct bp_writer *w)
{
	int st;
	if (!w)
		return BP_OK;
	writer_unlink(w);
	wflush(w);
	if (w->f) {
		if (fclose(w->f) != 0 && w->status == BP_OK) {
			w->status = BP_EIO;
			w->err = errno;
		}
	}
	/* Nothing is buffered in stdio: a full disk or a closed pipe was seen
	 * by write(2) itself. */
	st = w->status;
	if (st != BP_OK && (w->flags & BP_WRITE_FATAL))
		bp_fatal("write error: %s", strerror(w->err));
	free(w->buf);
	free(w);
	return st;
}

int bp_writer_status(const struct bp_writer *w) { return w->status; }

int bp_writer_begin(struct bp_writer *w, const char *kind,
                    const struct bp_meta *meta, size_t ncols,
                    const char *const *names)
{
	size_t i;
	char line[96];
	int k = snprintf(line, sizeof line, "# bonepose %s %d\n", kind,
	                 BP_STREAM_VERSION);
	wput(w, line, (size_t)k);
	if (meta)
		for (i = 0; i < meta->n; i++) {
			wput(w, meta->lines[i], strlen(meta->lines[i]));
			wput(w, "\n", 1);
		}
	for (i = 0; i < ncols; i++) {
		if (i)
			wput(w, "\t", 1);
		wput(w, names[i], strlen(names[i]));
	}
	wput(w, "\n", 1);
	w->line_end = w->len;
	w->ncols = ncols;
	w->nfields = 0;
	w->nrows = 0;
	return w->status;
}

void bp_writer_num(struct bp_writer *w, double v)
{
	if (WBUF - w->len < BP_NUM_BUFSIZE + 2)
		wflush(w);
	if (w->nfields++)
		w->buf[w->len++] = '\t';
	w->len += bp_num_format_fast(w->buf + w->len, v);
}

void bp_writer_text(struct bp_writer *w, const char *s)
{
	const char *p;
	if (w->nfields++)
		wput(w, "\t", 1);
	for (p = s; *p; p++) {
		char c = (*p == '\t' || *p == '\n' || *p == '\r') ? ' ' : *p;
		wput(w, &c, 1);
	}
}

int bp_writer_endrow(struct bp_writer *w)
{
	if (w->nfields != w->ncols)
		bp_fatal("internal error: a row of %zu fields for %zu columns",
		         w->nfields, w->ncols);
	wput(w, "\n", 1);
	w->line_end = w->len;
	w->nfields = 0;
	w->nrows++;
	return w->status;
}

int bp_writer_row(struct bp_writer *w, const double *v, size_t n)
{
	size_t i;
	if (w->nfields == 0 && n == w->ncols && n &&
	    n < (WBUF - 1) / (BP_NUM_BUFSIZE + 1)) {
		/* The whole row into the buffer at once (room checked once). */
		char *b, *b0;
		if (WBUF - w->len < n * (BP_NUM_BUFSIZE + 1) + 1)
			wflush(w);
		b0 = b = w->buf + w->len;
		b += bp_num_format_fast(b, v[0]);
		for (i = 1; i < n; i++) {
			*b++ = '\t';
			b += bp_num_format_fast(b, v[i]);
		}
		*b++ = '\n';
		w->len += (size_t)(b - b0);
		w->nrows++;
		return w->status;
	}
	for (i = 0; i < n; i++)
		bp_writer_num(w, v[i]);
	return bp_writer_endrow(w);
}

static int same_bits(double a, double b)
{
	uint64_t x, y;
	memcpy(&x, &a, sizeof x);
	memcpy(&y, &b, sizeof y);
	return x == y;
}

int bp_writer_row_from(struct bp_writer *w, const double *v, size_t n,
                       const struct bp_reader *r)
{
	size_t i, m = n < r->ncols ? n : r->ncols;
	char *b, *b0;
	if (!(w->nfields == 0 && n == w->ncols && n &&
	      n < (WBUF - 1) / (BP_NUM_BUFSIZE + 1)) || r->state != R_DATA ||
	    r->nrows == 0)
		return bp_writer_row(w, v, n);
	/* As bp_writer_row(): room for n fields of BP_NUM_BUFSIZE bytes (a
	 * canonical field has at most 17). */
	if (WBUF - w->len < n * (BP_NUM_BUFSIZE + 1) + 1)
		wflush(w);
	b0 = b = w->buf + w->len;
	for (i = 0; i < n; i++) {
		if (i)
			*b++ = '\t';
		if (i < m && r->canon[i] && same_bits(v[i], r->parsed[i])) {
			/* 1 to 17 bytes, by overlapping fixed-size copies
			 * inside the field */
			const char *f = r->fstart[i];
			size_t len = r->flen[i];
			if (len >= 8) {
				memcpy(b, f, 8);
				if (len > 16)
					memcpy(b + 8, f + 8, 8);
				memcpy(b + len - 8, f + len - 8, 8);
			} else if (len >= 4) {
				memcpy(b, f, 4);
				memcpy(b + len - 4, f + len - 4, 4);
			} else {
				size_t j;
				for (j = 0; j < len; j++)
					b[j] = f[j];
			}
			b += len;
		} else {
			b += bp_num_format_fast(b, v[i]);
		}
	}
	*b++ = '\n';
	w->len += (size_t)(b - b0);
	w->nrows++;
	return w->status;
}

int bp_writer_end(struct bp_writer *w)
{
	char line[64];
	int k = snprintf(line, sizeof line, "# end %lu\n", w->nrows);
	wput(w, line, (size_t)k);
	w->line_end = w->len;
	return w->status;
}
