/*
 * reader.c - the bonepose stream reader (see stream.h and
 * bonepose-stream(5)).
 *
 * The reader keeps one block buffer; a line is a pointer into it, valid
 * until the next line is read, and the fields of a row point into that
 * line.  Nothing grows with the number of rows.  Columns are indexed by
 * name once per table (a sorted permutation, which also finds duplicate
 * names), so that looking columns up is a binary search.
 */
#include "bonepose/error.h"
#include "bonepose/meta.h"
#include "bonepose/stream.h"
#include "bonepose/strv.h"
#include "num_fast.h"
#include "stream_internal.h"
#include "bonepose/num.h"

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

	struct bp_error err;      /* the last failure, located */

	enum rstate state;
	int started;             /* a table has been seen */
	char kind[64];
	size_t table_index;
	struct bp_meta meta;
	size_t ncols;
	char *namebuf;           /* the header line, NUL-separated */
	char **names;
	size_t *byname;          /* column indices sorted by name */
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
                                          "pattern", "fblparams",
                                          "kneeparams", "chain-coordinates",
                                          "residuals", "values",
                                          "realisations", "analog", "forces",
                                          "normative", "gaitparams", NULL};

int bpi_stream_kind_known(const char *kind)
{
	int i;
	for (i = 0; known_kinds[i]; i++)
		if (strcmp(kind, known_kinds[i]) == 0)
			return 1;
	return 0;
}

int bp_stream_text_column(const char *kind, const char *name)
{
	/* kind, then its text columns; the list ends with NULL */
	static const char *const text[] = {
		"stats", "label", NULL,
		"artifacts-table", "marker", NULL,
		"subject", "point", "segment", "role", NULL,
		"gaitparams", "side", "source", NULL,
		NULL};
	size_t i = 0;
	while (text[i]) {
		int mine = strcmp(kind, text[i]) == 0;
		for (i++; text[i]; i++)
			if (mine && strcmp(name, text[i]) == 0)
				return 1;
		i++;
	}
	return 0;
}

static int rerr(struct bp_reader *r, int status, const char *fmt, ...)
	BP_PRINTF(3, 4);

/* Record a failure located at line (0: the file only); returns status. */
static int verr_at(struct bp_reader *r, long line, int status,
                   const char *fmt, va_list ap)
{
	char text[BP_ERROR_MAX];
	vsnprintf(text, sizeof text, fmt, ap);
	return bp_error_at(&r->err, status, r->name, line, "%s", text);
}

static int rerr(struct bp_reader *r, int status, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	verr_at(r, r->line, status, fmt, ap);
	va_end(ap);
	return status;
}

static int rerr_at(struct bp_reader *r, long line, int status,
                   const char *fmt, ...) BP_PRINTF(4, 5);
static int rerr_at(struct bp_reader *r, long line, int status,
                   const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	verr_at(r, line, status, fmt, ap);
	va_end(ap);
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
		return rerr(r, BP_ENOMEM, "out of memory");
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

int bp_reader_open(struct bp_reader **rp, const char *path, unsigned flags,
                   struct bp_error *err)
{
	const char *shown = path && strcmp(path, "-") != 0 ? path : "<stdin>";
	struct bp_reader *r = calloc(1, sizeof *r);
	int st;
	*rp = NULL;
	if (!r)
		return bp_error_at(err, BP_ENOMEM, shown, 0, "out of memory");
	r->flags = flags;
	bp_meta_init(&r->meta);
	bp_error_clear(&r->err);
	if (!path || strcmp(path, "-") == 0) {
		r->f = stdin;
	} else {
		struct stat sb;
		r->f = fopen(path, "rb");
		if (!r->f) {
			int e = errno;
			free(r);
			return bp_error_at(err, BP_EIO, shown, 0, "%s",
			                   strerror(e));
		}
		if (fstat(fileno(r->f), &sb) == 0 && S_ISDIR(sb.st_mode)) {
			fclose(r->f);
			free(r);
			return bp_error_at(err, BP_EIO, shown, 0, "%s",
			                   strerror(EISDIR));
		}
		r->own = 1;
	}
	r->name = strdup(shown);
	r->cap = READ_BLOCK;
	r->buf = malloc(r->cap);
	if (!r->name || !r->buf) {
		bp_reader_close(r);
		return bp_error_at(err, BP_ENOMEM, shown, 0, "out of memory");
	}
	if ((flags & BP_READ_REWINDABLE) && fseeko(r->f, 0, SEEK_CUR) != 0) {
		st = spool(r);
		if (st != BP_OK) {
			if (err)
				*err = r->err;
			bp_reader_close(r);
			return st;
		}
	}
	if (flags & BP_READ_REWINDABLE)
		r->offset = ftello(r->f);
	*rp = r;
	return BP_OK;
}

static void free_table(struct bp_reader *r)
{
	free(r->namebuf);
	free(r->names);
	free(r->byname);
	free(r->is_text);
	free(r->vals);
	free(r->parsed);
	free(r->canon);
	free(r->fstart);
	free(r->flen);
	r->namebuf = NULL;
	r->names = NULL;
	r->byname = NULL;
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
const char *bp_reader_error(const struct bp_reader *r) { return r->err.msg; }
long bp_reader_error_line(const struct bp_reader *r) { return r->err.line; }

/* A first "line" with carriage returns but no LF: a file of CR-only line
 * ends. */
static int cr_only(struct bp_reader *r)
{
	return rerr(r, BP_EPARSE, "the lines end in a carriage return only "
	            "(CR, old Mac OS line ends): convert them to LF, for "
	            "example with tr '\\r' '\\n'");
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
				if (r->line == 1 && memchr(start, '\r',
				                           r->len - r->pos))
					return cr_only(r);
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
				if (r->line == 1 && memchr(r->buf, '\r', r->len))
					return cr_only(r);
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
	if (!starts(s, n, "# bonepose ")) {
		if (!r->started && starts(s, n, "\xEF\xBB\xBF# bonepose "))
			return rerr(r, BP_EPARSE, "a UTF-8 byte-order mark "
			            "(bytes EF BB BF) before '# bonepose': save "
			            "the file without it");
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
	if (!bpi_stream_kind_known(kind))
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

/* qsort() has no context argument: the names being sorted. */
static char *const *sort_names;
static int cmp_names(const void *a, const void *b)
{
	const size_t ia = *(const size_t *)a, ib = *(const size_t *)b;
	int c = strcmp(sort_names[ia], sort_names[ib]);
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
	sort_names = r->names;
	qsort(idx, ncols, sizeof *idx, cmp_names);
	r->byname = idx;
	for (k = 1; k < ncols; k++) {
		if (strcmp(r->names[idx[k - 1]], r->names[idx[k]]) == 0) {
			char q[64];
			return rerr(r, BP_EPARSE,
			            "duplicate column name '%s' (columns %zu "
			            "and %zu)",
			            quote(r->names[idx[k]],
			                  strlen(r->names[idx[k]]), q, sizeof q),
			            idx[k - 1] + 1, idx[k] + 1);
		}
	}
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

int bp_reader_goto_table(struct bp_reader *r, size_t index)
{
	int st = r->started ? BP_OK : bp_reader_next_table(r);
	while (st == BP_OK && r->table_index < index)
		st = bp_reader_next_table(r);
	return st;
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

long bp_reader_header_line(const struct bp_reader *r) { return r->data_line; }
long bp_reader_table_line(const struct bp_reader *r) { return r->magic_line; }

long bp_reader_meta_line(const struct bp_reader *r, const char *key)
{
	/* The metadata lines are the lines right after the first: each of
	 * them is one entry of r->meta, in order. */
	long i = bp_meta_find(&r->meta, key);
	return i < 0 ? r->magic_line : r->magic_line + 1 + i;
}

/* strcmp(a, p s) for the first n bytes p of a prefix followed by s. */
static int cmp_cat(const char *a, const char *p, size_t n, const char *s)
{
	size_t i;
	for (i = 0; i < n; i++)
		if (a[i] != p[i])
			return (unsigned char)a[i] < (unsigned char)p[i] ? -1 : 1;
	return strcmp(a + n, s);
}

/* The column named by the n bytes of prefix followed by suffix, or -1. */
static long find_cat(const struct bp_reader *r, const char *prefix, size_t n,
                     const char *suffix)
{
	size_t lo = 0, hi = r->ncols;
	while (lo < hi) {
		size_t mid = lo + (hi - lo) / 2;
		int c = cmp_cat(r->names[r->byname[mid]], prefix, n, suffix);
		if (c == 0)
			return (long)r->byname[mid];
		if (c < 0)
			lo = mid + 1;
		else
			hi = mid;
	}
	return -1;
}

long bp_reader_find(const struct bp_reader *r, const char *name)
{
	return find_cat(r, name, strlen(name), "");
}

int bp_reader_find_point(const struct bp_reader *r, const char *name,
                         long idx[3])
{
	static const char *const ax[3] = {".x", ".y", ".z"};
	size_t n = strlen(name);
	int k;
	for (k = 0; k < 3; k++)
		if ((idx[k] = find_cat(r, name, n, ax[k])) < 0)
			return BP_EINVAL;
	return BP_OK;
}

int bp_reader_require(const struct bp_reader *r, const char *const *names,
                      size_t n, size_t *idx, struct bp_error *err)
{
	size_t i;
	for (i = 0; i < n; i++) {
		long c = bp_reader_find(r, names[i]);
		if (c < 0)
			return bp_error_at(err, BP_EPARSE, r->name,
			                   bp_reader_header_line(r),
			                   "required column '%s' missing",
			                   names[i]);
		idx[i] = (size_t)c;
	}
	return BP_OK;
}

int bp_reader_points(const struct bp_reader *r, struct bp_strv *names)
{
	size_t i, n0 = names->n;
	for (i = 0; i < r->ncols; i++) {
		const char *c = r->names[i];
		size_t l = strlen(c);
		if (l < 3 || strcmp(c + l - 2, ".x") != 0)
			continue;
		if (find_cat(r, c, l - 2, ".y") < 0 ||
		    find_cat(r, c, l - 2, ".z") < 0)
			continue;
		if (bp_strv_pushn(names, c, l - 2) != BP_OK) {
			while (names->n > n0)
				free(names->v[--names->n]);
			if (names->v)
				names->v[names->n] = NULL;
			return BP_ENOMEM;
		}
	}
	return BP_OK;
}

int bp_reader_open_kind(struct bp_reader **r, const char *path,
                        const char *kind, struct bp_error *err)
{
	int st = bp_reader_open(r, path, 0, err);
	if (st != BP_OK)
		return st;
	st = bp_reader_next_table(*r);
	if (st == BP_EOF)
		st = BP_EPARSE;
	if (st == BP_OK)
		st = bp_reader_check_kind(*r, kind);
	if (st != BP_OK) {
		if (err)
			*err = (*r)->err;
		bp_reader_close(*r);
		*r = NULL;
	}
	return st;
}

int bp_reader_check_kind(struct bp_reader *r, const char *kind)
{
	if (strcmp(r->kind, kind) == 0)
		return BP_OK;
	return rerr_at(r, r->magic_line, BP_EPARSE,
	               "expected a '%s' stream, got a '%s' stream", kind,
	               r->kind);
}

int bp_reader_trial(struct bp_reader *r, long first, long *trial)
{
	const char *t = bp_meta_get(&r->meta, "trial");
	char *end;
	long k;
	if (!t) {
		*trial = first + (long)r->table_index;
		return BP_OK;
	}
	errno = 0;
	k = strtol(t, &end, 10);
	if (end == t || *end || k < 0 || errno == ERANGE ||
	    k > 9007199254740992L)
		return rerr_at(r, bp_reader_meta_line(r, "trial"), BP_EPARSE,
		               "malformed '# trial:' value '%s' (a trial number "
		               "from 0 to 2^53 = 9007199254740992)", t);
	*trial = k;
	return BP_OK;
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

/* A '#' line where a row may stand (s, n bytes): the table's end line,
 * checked against the rows read (BP_EOF), or an error. */
static int end_line(struct bp_reader *r, const char *s, size_t n)
{
	unsigned long declared;
	char tmp[64], extra, q[64];
	if (!is_end_line(s, n)) {
		if (starts(s, n, "# bonepose "))
			return rerr(r, BP_ETRUNC,
			            "a new table starts before the '# end' line "
			            "of the previous one (stream cut short?)");
		return rerr(r, BP_EPARSE,
		            "a '#' line inside the table's data; metadata and "
		            "comments go before the header row");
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
		            "the end line says %lu rows, but the table has %lu "
		            "(rows lost?)", declared, r->nrows);
	r->state = R_ENDED;
	return BP_EOF;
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
	if (n && s[0] == '#')
		return end_line(r, s, n);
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


int bpi_reader_row_view(const struct bp_reader *r, struct bpi_row_view *v)
{
	if (r->state != R_DATA || r->nrows == 0)
		return 0;
	v->ncols = r->ncols;
	v->parsed = r->parsed;
	v->canon = r->canon;
	v->text = r->fstart;
	v->len = r->flen;
	return 1;
}
