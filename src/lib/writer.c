/*
 * writer.c - the bonepose stream writer (see stream.h and
 * bonepose-stream(5)).
 *
 * The writer formats into its own buffer and hands it to write(2) in large
 * blocks; it remembers where the last whole line ends (every row writer
 * moves that point), and a flush writes whole lines only, so that a
 * program failing part way keeps every complete row and no part of the
 * row it was formatting (bp_writer_abandon()); only a line longer than
 * the buffer goes out in parts.  A
 * failure is recorded once (status and message); later writes are
 * dropped, and the owner's hook, if any, is told at once.
 */
#include "bonepose/error.h"
#include "bonepose/meta.h"
#include "bonepose/num.h"
#include "bonepose/stream.h"
#include "num_fast.h"
#include "stream_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define WBUF (128 * 1024)

struct bp_writer {
	int fd;
	int own_fd;              /* opened by us (closed at the end), not stdout */
	int trunc_pending;       /* a regular file opened without truncating it:
	                            truncate it before writing to it */
	struct bp_error err;     /* the first failure (err.status) */
	void (*onerror)(struct bp_writer *, void *);
	void *onerror_ctx;
	char *buf;
	size_t len;
	size_t line_end;         /* buf[0, line_end) holds whole lines */
	unsigned long long sent; /* bytes written out so far */
	size_t ncols, nfields;
	unsigned long nrows;
	int abandoned;           /* bp_writer_abandon() has run */
};

#define FAILED_LINE "# bonepose: the program writing this stream failed; " \
	"the stream is incomplete"

/* Record the writer's first failure and tell the owner. */
static void fail(struct bp_writer *w, int status, const char *fmt, ...)
	BP_PRINTF(3, 4);
static void fail(struct bp_writer *w, int status, const char *fmt, ...)
{
	va_list ap;
	char text[BP_ERROR_MAX];
	if (w->err.status != BP_OK)
		return;
	va_start(ap, fmt);
	vsnprintf(text, sizeof text, fmt, ap);
	va_end(ap);
	bp_error_set(&w->err, status, "%s", text);
	if (w->onerror)
		w->onerror(w, w->onerror_ctx);
}

int bp_writer_open(struct bp_writer **wp, const char *path,
                   struct bp_error *err)
{
	struct bp_writer *w = calloc(1, sizeof *w);
	const char *shown = path && strcmp(path, "-") != 0 ? path : "<stdout>";
	*wp = NULL;
	if (!w)
		return bp_error_at(err, BP_ENOMEM, shown, 0, "out of memory");
	w->buf = malloc(WBUF + sizeof FAILED_LINE);
	if (!w->buf) {
		free(w);
		return bp_error_at(err, BP_ENOMEM, shown, 0, "out of memory");
	}
	bp_error_clear(&w->err);
	if (!path || strcmp(path, "-") == 0) {
		fflush(stdout);
		w->fd = STDOUT_FILENO;
	} else {
		struct stat st;
		/* Created if absent, but not truncated yet: see the field. */
		w->fd = open(path, O_WRONLY | O_CREAT, 0666);
		if (w->fd < 0) {
			int e = errno;
			free(w->buf);
			free(w);
			return bp_error_at(err, BP_EIO, shown, 0, "%s",
			                   strerror(e));
		}
		w->own_fd = 1;
		w->trunc_pending = fstat(w->fd, &st) != 0 || S_ISREG(st.st_mode);
	}
	*wp = w;
	return BP_OK;
}

int bp_writer_fileno(const struct bp_writer *w) { return w->fd; }

/* Truncate the file before its first write (BP_OK), or record why not. */
static int wtruncate(struct bp_writer *w)
{
	if (!w->trunc_pending)
		return BP_OK;
	w->trunc_pending = 0;
	if (ftruncate(w->fd, 0) != 0) {
		int e = errno;
		fail(w, BP_EIO, "write error: %s", strerror(e));
		return BP_EIO;
	}
	return BP_OK;
}

void bp_writer_on_error(struct bp_writer *w,
                        void (*fn)(struct bp_writer *, void *), void *ctx)
{
	w->onerror = fn;
	w->onerror_ctx = ctx;
}

/* Write buf[0, n) out and keep the rest of the buffer (the start of a line
 * not yet ended) at its start. */
static void wsend(struct bp_writer *w, size_t n)
{
	size_t off = 0;
	if (w->err.status != BP_OK || w->abandoned ||
	    (n > 0 && wtruncate(w) != BP_OK)) {
		w->len = w->line_end = 0;
		return;
	}
	while (off < n) {
		ssize_t k = write(w->fd, w->buf + off, n - off);
		if (k < 0) {
			int e = errno;
			if (e == EINTR)
				continue;
			w->len = w->line_end = 0;
			fail(w, BP_EIO, "write error: %s", strerror(e));
			return;
		}
		off += (size_t)k;
	}
	w->sent += off;
	memmove(w->buf, w->buf + n, w->len - n);
	w->len -= n;
	w->line_end = 0;
}

/* Make room in the buffer: write out its whole lines, so that a row being
 * formatted stays in the buffer until it is ended (and bp_writer_abandon()
 * can leave it out); only a line longer than the buffer goes out in
 * parts. */
static void wflush(struct bp_writer *w)
{
	wsend(w, w->line_end > 0 ? w->line_end : w->len);
}

/* At least need bytes of room (need <= WBUF). */
static void wroom(struct bp_writer *w, size_t need)
{
	if (WBUF - w->len < need)
		wflush(w);
	if (WBUF - w->len < need)
		wsend(w, w->len);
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

int bp_writer_close(struct bp_writer *w, struct bp_error *err)
{
	int st;
	if (!w)
		return BP_OK;
	if (w->err.status != BP_OK)
		bp_writer_abandon(w);   /* it reads as incomplete */
	wsend(w, w->len);
	if (w->err.status == BP_OK && !w->abandoned)
		wtruncate(w);   /* nothing written: the file is left empty */
	if (w->own_fd && close(w->fd) != 0 && w->err.status == BP_OK) {
		int e = errno;
		bp_error_set(&w->err, BP_EIO, "write error: %s", strerror(e));
	}
	/* Nothing is buffered in stdio: a full disk or a closed pipe was seen
	 * by write(2) itself. */
	st = w->err.status;
	if (st != BP_OK && err)
		*err = w->err;
	free(w->buf);
	free(w);
	return st;
}

int bp_writer_status(const struct bp_writer *w) { return w->err.status; }
const char *bp_writer_error(const struct bp_writer *w) { return w->err.msg; }

void bp_writer_abandon(struct bp_writer *w)
{
	size_t off = 0;
	/* (After a write error nothing more can be written; after a refusal
	 * of what the stream cannot carry, the complete lines still can.) */
	if (w->err.status == BP_EIO || w->abandoned)
		return;
	w->abandoned = 1;
	w->len = w->line_end;
	/* (No fail() here: the owner's hook may exit, and this runs at exit.) */
	if (w->trunc_pending) {
		w->trunc_pending = 0;
		if (ftruncate(w->fd, 0) != 0)
			return;
	}
	if (w->sent + w->len == 0)
		return;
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
	w->len = w->line_end = 0;
}

void bp_writer_discard(struct bp_writer *w)
{
	if (!w)
		return;
	if (w->sent > 0)
		bp_writer_abandon(w);
	if (w->own_fd)
		close(w->fd);
	free(w->buf);
	free(w);
}

static int cmp_str(const void *a, const void *b)
{
	return strcmp(*(const char *const *)a, *(const char *const *)b);
}

/* The table's first line, metadata and header must read back as they are
 * (bonepose-stream(5)): BP_OK, or the failure recorded. */
static int check_header(struct bp_writer *w, const char *kind,
                        const struct bp_meta *meta, size_t ncols,
                        const char *const *names)
{
	size_t i, len = 0;
	const char **sorted;
	if (!bpi_stream_kind_known(kind)) {
		fail(w, BP_EINVAL, "internal error: unknown stream kind '%.40s'",
		     kind);
		return w->err.status;
	}
	if (ncols == 0 || ncols > BP_STREAM_MAX_COLS) {
		fail(w, BP_EINVAL, "cannot write a '%s' table of %zu columns: a "
		     "table has 1 to %d", kind, ncols, BP_STREAM_MAX_COLS);
		return w->err.status;
	}
	if (meta && bp_meta_status(meta) != BP_OK) {
		/* a change of the metadata ran out of memory: a line is
		 * missing */
		fail(w, BP_ENOMEM, "out of memory");
		return w->err.status;
	}
	for (i = 0; meta && i < bp_meta_count(meta); i++) {
		const char *l = bp_meta_line(meta, i);
		size_t n = strlen(l);
		if (l[0] != '#' || strpbrk(l, "\n\r") ||
		    strncmp(l, "# bonepose ", 11) == 0 ||
		    (strncmp(l, "# end", 5) == 0 && (l[5] == '\0' || l[5] == ' ')) ||
		    n >= (size_t)BP_STREAM_MAX_LINE) {
			fail(w, BP_EINVAL, "cannot write the metadata line "
			     "'%.60s' (not one '#' line, or one that a reader "
			     "takes for a table's first or end line)", l);
			return w->err.status;
		}
	}
	for (i = 0; i < ncols; i++) {
		const char *c = names[i];
		if (!c[0] || strpbrk(c, "\t\n\r") || (i == 0 && c[0] == '#')) {
			fail(w, BP_EINVAL, "cannot write the column name '%.60s': "
			     "%s", c, !c[0] ? "it is empty" : c[0] == '#' ?
			     "a header may not start with '#'" :
			     "it holds a TAB or a line break");
			return w->err.status;
		}
		len += strlen(c) + 1;
	}
	if (len > (size_t)BP_STREAM_MAX_LINE) {
		fail(w, BP_EINVAL, "cannot write a header row of %zu bytes: a "
		     "line holds at most %ld", len, (long)BP_STREAM_MAX_LINE);
		return w->err.status;
	}
	sorted = malloc(ncols * sizeof *sorted);
	if (!sorted) {
		fail(w, BP_ENOMEM, "out of memory");
		return w->err.status;
	}
	memcpy(sorted, names, ncols * sizeof *sorted);
	qsort(sorted, ncols, sizeof *sorted, cmp_str);
	for (i = 1; i < ncols; i++)
		if (strcmp(sorted[i - 1], sorted[i]) == 0) {
			fail(w, BP_EINVAL, "cannot write the column name '%.60s' "
			     "twice", sorted[i]);
			break;
		}
	free(sorted);
	return w->err.status;
}

int bp_writer_begin(struct bp_writer *w, const char *kind,
                    const struct bp_meta *meta, size_t ncols,
                    const char *const *names)
{
	size_t i;
	char line[96];
	int k;
	if (w->err.status != BP_OK ||
	    check_header(w, kind, meta, ncols, names) != BP_OK)
		return w->err.status;
	k = snprintf(line, sizeof line, "# bonepose %s %d\n", kind,
	             BP_STREAM_VERSION);
	wput(w, line, (size_t)k);
	if (meta)
		for (i = 0; i < bp_meta_count(meta); i++) {
			wput(w, bp_meta_line(meta, i), strlen(bp_meta_line(meta, i)));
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
	return w->err.status;
}

void bp_writer_num(struct bp_writer *w, double v)
{
	if (w->err.status != BP_OK)
		return;
	wroom(w, BP_NUM_BUFSIZE + 2);
	if (w->nfields++)
		w->buf[w->len++] = '\t';
	w->len += bp_num_format_fast(w->buf + w->len, v);
}

void bp_writer_text(struct bp_writer *w, const char *s)
{
	const char *p;
	if (w->err.status != BP_OK)
		return;
	if (w->nfields == 0 && s[0] == '#') {
		/* a reader would take the row for a comment */
		fail(w, BP_EINVAL, "cannot write a row that starts with '#' "
		     "(the text '%.60s')", s);
		return;
	}
	if (w->nfields++)
		wput(w, "\t", 1);
	for (p = s; *p; p++) {
		char c = (*p == '\t' || *p == '\n' || *p == '\r') ? ' ' : *p;
		wput(w, &c, 1);
	}
}

int bp_writer_endrow(struct bp_writer *w)
{
	if (w->err.status != BP_OK)
		return w->err.status;
	if (w->nfields != w->ncols) {
		fail(w, BP_EINVAL, "internal error: a row of %zu fields for %zu "
		     "columns", w->nfields, w->ncols);
		w->nfields = 0;
		return w->err.status;
	}
	wput(w, "\n", 1);
	w->line_end = w->len;
	w->nfields = 0;
	w->nrows++;
	return w->err.status;
}

int bp_writer_row(struct bp_writer *w, const double *v, size_t n)
{
	size_t i;
	if (w->err.status != BP_OK)
		return w->err.status;
	if (w->nfields == 0 && n == w->ncols && n &&
	    n < (WBUF - 1) / (BP_NUM_BUFSIZE + 1)) {
		/* The whole row into the buffer at once (room checked once). */
		char *b, *b0;
		wroom(w, n * (BP_NUM_BUFSIZE + 1) + 1);
		b0 = b = w->buf + w->len;
		b += bp_num_format_fast(b, v[0]);
		for (i = 1; i < n; i++) {
			*b++ = '\t';
			b += bp_num_format_fast(b, v[i]);
		}
		*b++ = '\n';
		w->len += (size_t)(b - b0);
		w->line_end = w->len;
		w->nrows++;
		return w->err.status;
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
	struct bpi_row_view rv;
	size_t i, m;
	char *b, *b0;
	if (w->err.status != BP_OK)
		return w->err.status;
	if (!(w->nfields == 0 && n == w->ncols && n &&
	      n < (WBUF - 1) / (BP_NUM_BUFSIZE + 1)) ||
	    !bpi_reader_row_view(r, &rv))
		return bp_writer_row(w, v, n);
	m = n < rv.ncols ? n : rv.ncols;
	/* As bp_writer_row(): room for n fields of BP_NUM_BUFSIZE bytes (a
	 * canonical field has at most 17). */
	wroom(w, n * (BP_NUM_BUFSIZE + 1) + 1);
	b0 = b = w->buf + w->len;
	for (i = 0; i < n; i++) {
		if (i)
			*b++ = '\t';
		if (i < m && rv.canon[i] && same_bits(v[i], rv.parsed[i])) {
			/* 1 to 17 bytes, by overlapping fixed-size copies
			 * inside the field */
			const char *f = rv.text[i];
			size_t len = rv.len[i];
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
	w->line_end = w->len;
	w->nrows++;
	return w->err.status;
}

int bp_writer_end(struct bp_writer *w)
{
	char line[64];
	int k;
	if (w->err.status != BP_OK)
		return w->err.status;
	k = snprintf(line, sizeof line, "# end %lu\n", w->nrows);
	wput(w, line, (size_t)k);
	w->line_end = w->len;
	return w->err.status;
}
