/*
 * check_stream.c - unit tests of the stream reader and writer, metadata
 * lists, statistics accumulators and small geometry.
 */
#include "bonepose/bonepose.h"
#include "bonepose/table.h"

#include "testutil.h"

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

/* Write text to a temporary file and return its path (static buffer). */
static const char *tmpwrite_n(const char *text, size_t n);
static const char *tmpwrite(const char *text)
{
	return tmpwrite_n(text, strlen(text));
}

static const char *tmpwrite_n(const char *text, size_t len)
{
	static char path[64];
	FILE *f;
	snprintf(path, sizeof path, "/tmp/check_stream_XXXXXX");
	{
		int fd = mkstemp(path);
		ck_assert_int_ge(fd, 0);
		f = fdopen(fd, "wb");
	}
	ck_assert_ptr_nonnull(f);
	fwrite(text, 1, len, f);
	fclose(f);
	return path;
}

/* Read a whole single-table stream; return the status of the first error
 * (or BP_OK) and the error message in msg, its line in *line. */
static int read_all_n(const char *text, size_t n, char *msg, size_t msz,
                      long *line)
{
	const char *p = tmpwrite_n(text, n);
	struct bp_reader *r;
	int st;
	ck_assert_int_eq(bp_reader_open(&r, p, 0, NULL), BP_OK);
	while ((st = bp_reader_next_table(r)) == BP_OK) {
		while ((st = bp_reader_row(r)) == BP_OK)
			;
		if (st != BP_EOF)
			break;
	}
	if (st == BP_EOF)
		st = BP_OK;
	snprintf(msg, msz, "%s", bp_reader_error(r));
	*line = bp_reader_error_line(r);
	bp_reader_close(r);
	unlink(p);
	return st;
}

static int read_all(const char *text, char *msg, size_t msz, long *line)
{
	return read_all_n(text, strlen(text), msg, msz, line);
}

#define EXPECT_ERR(text, want_line, substr)                                  \
	do {                                                                 \
		char m_[700];                                                \
		long l_ = 0;                                                 \
		int s_ = read_all(text, m_, sizeof m_, &l_);                 \
		ck_assert_msg(s_ != BP_OK, "accepted: %s", text);            \
		ck_assert_msg(strstr(m_, substr) != NULL,                    \
		              "message '%s' lacks '%s'", m_, substr);         \
		ck_assert_int_eq(l_, want_line);                             \
	} while (0)

START_TEST(test_read_basic)
{
	const char *p = tmpwrite("# bonepose markers 1\r\n# landmarks: FH LE\r\n"
	                         "# a free comment\r\n"
	                         "frame\ttime\tA.x\tA.y\tA.z\tnote\r\n"
	                         "0\t0\t1.5\t\tnan\tx y\r\n"
	                         "1\t0.01\t-2e3\tNaN\t3\t\r\n# end 2\r\n");
	struct bp_reader *r;
	const double *v;
	long idx[3];
	struct bp_strv pts = BP_STRV_INIT;
	size_t len;
	const char *t;
	ck_assert_int_eq(bp_reader_open(&r, p, 0, NULL), BP_OK);
	ck_assert_int_eq(bp_reader_next_table(r), BP_OK);
	ck_assert_str_eq(bp_reader_kind(r), "markers");
	ck_assert_uint_eq(bp_reader_ncols(r), 6);
	ck_assert_str_eq(bp_meta_get(bp_reader_meta(r), "landmarks"), "FH LE");
	ck_assert_int_eq(bp_meta_count(bp_reader_meta(r)), 2);
	ck_assert_int_eq(bp_reader_find(r, "A.y"), 3);
	ck_assert_int_eq(bp_reader_find(r, "B.y"), -1);
	ck_assert_int_eq(bp_reader_find_point(r, "A", idx), BP_OK);
	ck_assert_int_eq(idx[2], 4);
	ck_assert_int_eq(bp_reader_points(r, &pts), BP_OK);
	ck_assert_uint_eq(pts.n, 1);
	ck_assert_str_eq(pts.v[0], "A");
	bp_strv_free(&pts);
	bp_reader_set_text(r, 5);
	ck_assert_int_eq(bp_reader_row(r), BP_OK);
	v = bp_reader_values(r);
	ck_assert_double_eq(v[2], 1.5);
	ck_assert(isnan(v[3]) && isnan(v[4]) && isnan(v[5]));
	t = bp_reader_field(r, 5, &len);
	ck_assert_uint_eq(len, 3);
	ck_assert(memcmp(t, "x y", 3) == 0);
	ck_assert_int_eq(bp_reader_row(r), BP_OK);
	ck_assert_double_eq(bp_reader_values(r)[2], -2000.0);
	ck_assert_int_eq(bp_reader_row(r), BP_EOF);
	ck_assert_uint_eq(bp_reader_nrows(r), 2);
	ck_assert_int_eq(bp_reader_next_table(r), BP_EOF);
	bp_reader_close(r);
	unlink(p);
}
END_TEST

START_TEST(test_errors)
{
	EXPECT_ERR("", 0, "empty input");
	EXPECT_ERR("frame\ttime\n0\t0\n", 1, "not a bonepose stream");
	EXPECT_ERR("\x7f" "ELF\x01\x02\n", 1, "not a bonepose stream");
	{
		static const char bin[] = "# bonepose markers 1\nfr\0me\n";
		char m[700];
		long l = 0;
		ck_assert_int_eq(read_all_n(bin, sizeof bin - 1, m, sizeof m, &l),
		                 BP_EPARSE);
		ck_assert_ptr_nonnull(strstr(m, "NUL byte"));
		ck_assert_int_eq(l, 2);
	}
	EXPECT_ERR("# bonepose pictures 1\nframe\n# end 0\n", 1,
	           "unknown stream kind 'pictures'");
	EXPECT_ERR("# bonepose markers 2\nframe\n# end 0\n", 1,
	           "unsupported version 2");
	EXPECT_ERR("# bonepose markers\nframe\n# end 0\n", 1,
	           "malformed first line");
	EXPECT_ERR("# bonepose markers 1\n# k: v\n", 2, "no header row");
	EXPECT_ERR("# bonepose markers 1\n# end 0\n", 2, "no header row");
	EXPECT_ERR("# bonepose markers 1\na\tb\ta\n# end 0\n", 2,
	           "duplicate column name 'a' (columns 1 and 3)");
	EXPECT_ERR("# bonepose markers 1\na\t\tb\n# end 0\n", 2,
	           "empty column name (column 2");
	EXPECT_ERR("# bonepose markers 1\na\tb\n1\n# end 1\n", 3,
	           "row has 1 fields, the header has 2");
	EXPECT_ERR("# bonepose markers 1\na\tb\n1\t2\t3\t4\n# end 1\n", 3,
	           "row has 4 fields, the header has 2");
	EXPECT_ERR("# bonepose markers 1\na\tb\n1\tx1\n# end 1\n", 3,
	           "column 'b': invalid number 'x1'");
	EXPECT_ERR("# bonepose markers 1\na\tb\n1\t1e999\n# end 1\n", 3,
	           "column 'b': number out of range '1e999'");
	EXPECT_ERR("# bonepose markers 1\na\tb\n1\tinf\n# end 1\n", 3,
	           "number out of range 'inf'");
	EXPECT_ERR("# bonepose markers 1\na\tb\n1\t2\n", 3, "stream cut short");
	EXPECT_ERR("# bonepose markers 1\na\tb\n1\t2", 3, "no newline");
	EXPECT_ERR("# bonepose markers 1\na\tb\n1\t2\n# end 3\n", 4,
	           "the end line says 3 rows, but the table has 1");
	EXPECT_ERR("# bonepose markers 1\na\n1\n# note\n# end 1\n", 4,
	           "a '#' line inside the table's data");
	EXPECT_ERR("# bonepose markers 1\na\n1\n# bonepose markers 1\n", 4,
	           "a new table starts before");
	EXPECT_ERR("# bonepose markers 1\na\n1\n# end 1\nextra\n", 5,
	           "unexpected line after the end of a table");
	EXPECT_ERR("# bonepose markers 1\na\n1\n# end x\n", 4,
	           "malformed end line");
}
END_TEST

START_TEST(test_long_line)
{
	/* A header line longer than the limit is refused, not swallowed. */
	size_t n = (size_t)BP_STREAM_MAX_LINE + 100, i;
	char *text = malloc(n + 64);
	char m[700];
	long l;
	strcpy(text, "# bonepose markers 1\n");
	for (i = strlen(text); i < n; i++)
		text[i] = 'a';
	text[n] = '\n';
	text[n + 1] = '\0';
	ck_assert_int_ne(read_all(text, m, sizeof m, &l), BP_OK);
	ck_assert_msg(strstr(m, "line longer than") != NULL, "got '%s'", m);
	ck_assert_int_eq(l, 2);
	free(text);
}
END_TEST

START_TEST(test_too_many_columns)
{
	size_t nc = BP_STREAM_MAX_COLS + 1, i;
	char *text = malloc(nc * 8 + 64), *p;
	char m[700];
	long l;
	p = text + sprintf(text, "# bonepose markers 1\n");
	for (i = 0; i < nc; i++)
		p += sprintf(p, i ? "\tc%zu" : "c%zu", i);
	strcpy(p, "\n# end 0\n");
	ck_assert_int_ne(read_all(text, m, sizeof m, &l), BP_OK);
	ck_assert_ptr_nonnull(strstr(m, "too many columns"));
	free(text);
}
END_TEST

START_TEST(test_round_trip)
{
	/* Write tables with the writer, read them back: values within the
	 * printed precision, text and metadata identical. */
	char path[] = "/tmp/check_stream_rtXXXXXX";
	int fd = mkstemp(path);
	struct bp_writer *w;
	struct bp_reader *r;
	struct bp_meta m;
	const char *names[4] = {"frame", "time", "P.x", "label"};
	double vals[1000];
	int t, i;
	ck_assert_int_ge(fd, 0);
	close(fd);
	srand(7);
	for (i = 0; i < 1000; i++)
		vals[i] = ((double)rand() / RAND_MAX - 0.5) * 4000.0 *
		          pow(10.0, (i % 7) - 3);
	vals[3] = NAN;
	bp_meta_init(&m);
	bp_meta_add(&m, "landmarks", "FH");
	bp_meta_add_line(&m, "# plain comment");
	ck_assert_int_eq(bp_writer_open(&w, path, NULL), BP_OK);
	for (t = 0; t < 2; t++) {
		bp_meta_setf(&m, "trial", "%d", t);
		bp_writer_begin(w, "markers", &m, 4, names);
		for (i = 0; i < 1000; i++) {
			bp_writer_num(w, i);
			bp_writer_num(w, i * 0.01);
			bp_writer_num(w, vals[i]);
			bp_writer_text(w, "a\tb");
			bp_writer_endrow(w);
		}
		bp_writer_end(w);
	}
	ck_assert_int_eq(bp_writer_close(w, NULL), BP_OK);
	ck_assert_int_eq(bp_reader_open(&r, path, BP_READ_REWINDABLE, NULL), BP_OK);
	for (t = 0; t < 2; t++) {
		int pass;
		ck_assert_int_eq(bp_reader_next_table(r), BP_OK);
		ck_assert_uint_eq(bp_reader_table_index(r), (size_t)t);
		ck_assert_str_eq(bp_meta_get(bp_reader_meta(r), "trial"),
		                 t ? "1" : "0");
		ck_assert_str_eq(bp_meta_line(bp_reader_meta(r), 1), "# plain comment");
		bp_reader_set_text(r, 3);
		for (pass = 0; pass < 2; pass++) {
			if (pass)
				ck_assert_int_eq(bp_reader_rewind_table(r), BP_OK);
			for (i = 0; i < 1000; i++) {
				const double *v;
				size_t len;
				const char *txt;
				ck_assert_int_eq(bp_reader_row(r), BP_OK);
				v = bp_reader_values(r);
				ck_assert_double_eq(v[0], i);
				if (isnan(vals[i]))
					ck_assert(isnan(v[2]));
				else
					ck_assert_double_eq_tol(v[2], vals[i], 1e-9);
				txt = bp_reader_field(r, 3, &len);
				ck_assert_uint_eq(len, 3);
				ck_assert(memcmp(txt, "a b", 3) == 0);
			}
			ck_assert_int_eq(bp_reader_row(r), BP_EOF);
		}
	}
	ck_assert_int_eq(bp_reader_next_table(r), BP_EOF);
	bp_reader_close(r);
	bp_meta_free(&m);
	unlink(path);
}
END_TEST

START_TEST(test_rewind_pipe)
{
	/* A pipe is spooled to a temporary file when rewinding is asked. */
	int fds[2];
	struct bp_reader *r;
	const char *text = "# bonepose stats 1\nx\n1\n2\n# end 2\n";
	ck_assert_int_eq(pipe(fds), 0);
	ck_assert_int_eq(write(fds[1], text, strlen(text)), (int)strlen(text));
	close(fds[1]);
	ck_assert_int_eq(dup2(fds[0], 0), 0);
	close(fds[0]);
	clearerr(stdin);
	ck_assert_int_eq(bp_reader_open(&r, "-", BP_READ_REWINDABLE, NULL), BP_OK);
	ck_assert_str_eq(bp_reader_name(r), "<stdin>");
	ck_assert_int_eq(bp_reader_next_table(r), BP_OK);
	ck_assert_int_eq(bp_reader_row(r), BP_OK);
	ck_assert_int_eq(bp_reader_row(r), BP_OK);
	ck_assert_double_eq(bp_reader_values(r)[0], 2.0);
	ck_assert_int_eq(bp_reader_rewind_table(r), BP_OK);
	ck_assert_int_eq(bp_reader_row(r), BP_OK);
	ck_assert_double_eq(bp_reader_values(r)[0], 1.0);
	ck_assert_int_eq(bp_reader_line(r), 3);
	bp_reader_close(r);
}
END_TEST

START_TEST(test_write_error)
{
	struct bp_writer *w;
	const char *names[1] = {"x"};
	const char *full = tu_full_device("a writer on /dev/full fails with BP_EIO");
	int i;
	if (!full)
		return;
	ck_assert_int_eq(bp_writer_open(&w, full, NULL), BP_OK);
	bp_writer_begin(w, "stats", NULL, 1, names);
	for (i = 0; i < 100000; i++)
		bp_writer_row(w, (double[]){1.0}, 1);
	bp_writer_end(w);
	ck_assert_int_eq(bp_writer_close(w, NULL), BP_EIO);
}
END_TEST

/* Read the whole file at path (malloc'd, NUL-terminated). */
static char *slurp(const char *path, size_t *n)
{
	FILE *f = fopen(path, "rb");
	char *b;
	long len;
	ck_assert_ptr_nonnull(f);
	fseek(f, 0, SEEK_END);
	len = ftell(f);
	rewind(f);
	b = malloc((size_t)len + 1);
	ck_assert_ptr_nonnull(b);
	ck_assert_uint_eq(fread(b, 1, (size_t)len, f), (size_t)len);
	b[len] = '\0';
	fclose(f);
	*n = (size_t)len;
	return b;
}

START_TEST(test_abandon)
{
	/* A writer abandoned part way keeps every complete row, whichever
	 * call wrote it (the whole-row fast path of bp_writer_row(), or
	 * field by field), leaves out the row being formatted (also when
	 * the buffer filled up inside it), and ends with the unterminated
	 * failure line.  Rows of 3 fields (the buffer of 128 KiB is flushed
	 * many times before the failure) and of 9000 (about 100 KB: every
	 * row, the one left unended too, fills the buffer part way). */
	static const char failed[] = "# bonepose: the program writing this "
	                             "stream failed; the stream is incomplete";
	static const size_t widths[2] = {3, 9000};
	static const unsigned long nrows[2] = {20011, 6};
	int mode, wi;
	for (wi = 0; wi < 2; wi++)
		for (mode = 0; mode < 2; mode++) {
			char path[] = "/tmp/check_stream_abXXXXXX";
			int fd = mkstemp(path);
			size_t nc = widths[wi], i, n, nlines = 0, nf;
			const char **names = malloc(nc * sizeof *names);
			char (*nm)[24] = malloc(nc * sizeof *nm);
			double *v = malloc(nc * sizeof *v);
			struct bp_writer *w;
			unsigned long k;
			char *text, *p, *last = NULL;
			ck_assert_int_ge(fd, 0);
			close(fd);
			for (i = 0; i < nc; i++) {
				snprintf(nm[i], sizeof nm[i], "c%zu", i);
				names[i] = nm[i];
			}
			ck_assert_int_eq(bp_writer_open(&w, path, NULL), BP_OK);
			bp_writer_begin(w, "markers", NULL, nc, names);
			for (k = 0; k < nrows[wi]; k++) {
				for (i = 0; i < nc; i++)
					v[i] = 100000.0 * (double)k + (double)i + 0.125;
				if (mode == 0) {
					bp_writer_row(w, v, nc);
				} else {
					for (i = 0; i < nc; i++)
						bp_writer_num(w, v[i]);
					bp_writer_endrow(w);
				}
			}
			/* a row begun, not ended */
			for (i = 0; i + 1 < nc; i++)
				bp_writer_num(w, 123456.5);
			bp_writer_abandon(w);
			ck_assert_int_eq(bp_writer_close(w, NULL), BP_OK);
			text = slurp(path, &n);
			ck_assert_uint_gt(n, sizeof failed);
			ck_assert_str_eq(text + n - (sizeof failed - 1), failed);
			/* every line but the last: the kind line, then the
			 * header and whole rows */
			for (p = text; (last = strchr(p, '\n')) != NULL; p = last + 1) {
				if (nlines++ == 0)
					continue;
				for (nf = 1; p < last; p++)
					nf += *p == '\t';
				ck_assert_uint_eq(nf, nc);
			}
			ck_assert_uint_eq(nlines, nrows[wi] + 2);
			ck_assert_msg(strcmp(p, failed) == 0, "the last line is "
			              "not the failure line alone (%zu bytes)",
			              strlen(p));
			free(text);
			free(names);
			free(nm);
			free(v);
			unlink(path);
		}
}
END_TEST

START_TEST(test_meta_lines)
{
	/* Where metadata is: the table's first line, each key's own line
	 * (the first of a repeated key), the first line for an absent key;
	 * '# trial:' values from 0 to 2^53 and none beyond, the error
	 * located at that line. */
	const char *text, *p;
	struct bp_reader *r;
	long k = -1;
	text = "# bonepose markers 1\nframe\n# end 0\n# bonepose markers 1\n"
	       "# side: up\n# a comment\n# trial: 9007199254740993\n"
	       "# side: left\nframe\n# end 0\n"
	       "# bonepose markers 1\n# trial: 9007199254740992\n"
	       "frame\n# end 0\n";
	p = tmpwrite(text);
	ck_assert_int_eq(bp_reader_open(&r, p, 0, NULL), BP_OK);
	ck_assert_int_eq(bp_reader_next_table(r), BP_OK);
	ck_assert_int_eq(bp_reader_table_line(r), 1);
	ck_assert_int_eq(bp_reader_meta_line(r, "side"), 1);
	ck_assert_int_eq(bp_reader_trial(r, 5, &k), BP_OK);
	ck_assert_int_eq(k, 5);
	ck_assert_int_eq(bp_reader_next_table(r), BP_OK);
	ck_assert_int_eq(bp_reader_table_line(r), 4);
	ck_assert_int_eq(bp_reader_header_line(r), 9);
	ck_assert_int_eq(bp_reader_meta_line(r, "side"), 5);
	ck_assert_int_eq(bp_reader_meta_line(r, "trial"), 7);
	ck_assert_int_eq(bp_reader_meta_line(r, "landmarks"), 4);
	ck_assert_int_eq(bp_reader_trial(r, 0, &k), BP_EPARSE);
	ck_assert_int_eq(bp_reader_error_line(r), 7);
	ck_assert_ptr_nonnull(strstr(bp_reader_error(r), "9007199254740993"));
	ck_assert_int_eq(bp_reader_next_table(r), BP_OK);
	ck_assert_int_eq(bp_reader_trial(r, 0, &k), BP_OK);
	ck_assert(k == 9007199254740992L);
	ck_assert_int_eq(bp_reader_next_table(r), BP_EOF);
	bp_reader_close(r);
	unlink(p);
}
END_TEST

/* The status of a writer to /dev/null after begin(kind, meta, names). */
static int begin_status(const char *kind, const struct bp_meta *m,
                        size_t n, const char *const *names)
{
	struct bp_writer *w;
	int st;
	ck_assert_int_eq(bp_writer_open(&w, "/dev/null", NULL), BP_OK);
	st = bp_writer_begin(w, kind, m, n, names);
	ck_assert_int_eq(bp_writer_status(w), st);
	bp_writer_close(w, NULL);
	return st;
}

START_TEST(test_writer_refuses)
{
	/* The writer refuses, at bp_writer_begin(), what a reader would not
	 * read back: an unknown kind, no column or more than the limit, an
	 * empty name, a TAB or line break in a name, a header starting with
	 * '#', a name twice, metadata that a reader takes for a table's
	 * first or end line; at the row, a text field that starts a row
	 * with '#'.  What it wrote before is kept and marked incomplete. */
	static const char *const ok[3] = {"frame", "A.x", "label"};
	static const char *const bad[][2] = {{"frame", ""}, {"frame", "a\tb"},
	                                      {"frame", "a\nb"}, {"#x", "y"},
	                                      {"A.x", "A.x"}};
	static const char *const badmeta[] = {"# bonepose markers 1", "# end 3",
	                                      "# end", "no hash", "# a\nb"};
	struct bp_meta m;
	struct bp_writer *w;
	char path[] = "/tmp/check_stream_wrXXXXXX";
	const char **many;
	size_t i, n;
	char *text;
	int fd;
	ck_assert_int_eq(begin_status("markers", NULL, 3, ok), BP_OK);
	ck_assert_int_eq(begin_status("images", NULL, 3, ok), BP_EINVAL);
	ck_assert_int_eq(begin_status("markers", NULL, 0, ok), BP_EINVAL);
	for (i = 0; i < sizeof bad / sizeof bad[0]; i++)
		ck_assert_msg(begin_status("stats", NULL, 2, bad[i]) == BP_EINVAL,
		              "names %zu accepted", i);
	bp_meta_init(&m);
	for (i = 0; i < sizeof badmeta / sizeof badmeta[0]; i++) {
		bp_meta_clear(&m);
		/* (past bp_meta_add_line(), which refuses some of them) */
		m.line_ = realloc(m.line_, sizeof *m.line_);
		m.cap_ = 1;
		m.line_[0] = strdup(badmeta[i]);
		m.n_ = 1;
		ck_assert_msg(begin_status("stats", &m, 3, ok) == BP_EINVAL,
		              "metadata '%s' accepted", badmeta[i]);
	}
	bp_meta_clear(&m);
	bp_meta_add(&m, "endless", "# end 3");   /* a value is fine */
	ck_assert_int_eq(begin_status("stats", &m, 3, ok), BP_OK);
	bp_meta_free(&m);
	/* 65536 columns are a table, 65537 are not */
	many = malloc((BP_STREAM_MAX_COLS + 1) * sizeof *many);
	ck_assert_ptr_nonnull(many);
	for (i = 0; i <= BP_STREAM_MAX_COLS; i++) {
		char *c = malloc(16);
		snprintf(c, 16, "c%zu", i);
		many[i] = c;
	}
	ck_assert_int_eq(begin_status("stats", NULL, BP_STREAM_MAX_COLS, many),
	                 BP_OK);
	ck_assert_int_eq(begin_status("stats", NULL, BP_STREAM_MAX_COLS + 1,
	                              many), BP_EINVAL);
	for (i = 0; i <= BP_STREAM_MAX_COLS; i++)
		free((char *)many[i]);
	free(many);
	/* a label starting a row with '#': the table before it is kept,
	 * marked incomplete; nothing of the refused row */
	fd = mkstemp(path);
	ck_assert_int_ge(fd, 0);
	close(fd);
	ck_assert_int_eq(bp_writer_open(&w, path, NULL), BP_OK);
	bp_writer_begin(w, "stats", NULL, 3, (const char *const[]){"label",
	                "trials", "x"});
	bp_writer_text(w, "ok");
	bp_writer_num(w, 1);
	bp_writer_num(w, 2);
	ck_assert_int_eq(bp_writer_endrow(w), BP_OK);
	bp_writer_text(w, "#12 markers");
	ck_assert_int_eq(bp_writer_status(w), BP_EINVAL);
	ck_assert_ptr_nonnull(strstr(bp_writer_error(w), "starts with '#'"));
	bp_writer_num(w, 1);
	bp_writer_num(w, 2);
	ck_assert_int_eq(bp_writer_endrow(w), BP_EINVAL);
	ck_assert_int_eq(bp_writer_end(w), BP_EINVAL);
	ck_assert_int_eq(bp_writer_close(w, NULL), BP_EINVAL);
	text = slurp(path, &n);
	ck_assert_str_eq(text, "# bonepose stats 1\nlabel\ttrials\tx\nok\t1\t2\n"
	                 "# bonepose: the program writing this stream failed; "
	                 "the stream is incomplete");
	free(text);
	unlink(path);
}
END_TEST

START_TEST(test_writer_truncates_late)
{
	/* An existing file is truncated only at the first write (or at a
	 * close having written nothing): bp_writer_discard() before that
	 * leaves it as it was; after it, the file is finished as
	 * incomplete. */
	char path[] = "/tmp/check_stream_ltXXXXXX";
	static const char *const names[1] = {"x"};
	struct bp_writer *w;
	struct stat a, b;
	char *text;
	size_t n;
	int fd = mkstemp(path);
	ck_assert_int_ge(fd, 0);
	ck_assert_int_eq(write(fd, "keep me\n", 8), 8);
	close(fd);
	ck_assert_int_eq(bp_writer_open(&w, path, NULL), BP_OK);
	ck_assert_int_eq(fstat(bp_writer_fileno(w), &a), 0);
	ck_assert_int_eq(stat(path, &b), 0);
	ck_assert(a.st_ino == b.st_ino && a.st_dev == b.st_dev);
	bp_writer_begin(w, "stats", NULL, 1, names);
	bp_writer_row(w, (double[]){1.5}, 1);
	bp_writer_discard(w);
	text = slurp(path, &n);
	ck_assert_str_eq(text, "keep me\n");
	free(text);
	/* closed having written nothing: emptied */
	ck_assert_int_eq(bp_writer_open(&w, path, NULL), BP_OK);
	ck_assert_int_eq(bp_writer_close(w, NULL), BP_OK);
	text = slurp(path, &n);
	ck_assert_uint_eq(n, 0);
	free(text);
	/* a short table: written over the old bytes, nothing of them left */
	fd = open(path, O_WRONLY | O_TRUNC);
	ck_assert_int_eq(write(fd, "0123456789012345678901234567890123456789"
	                           "0123456789\n", 51), 51);
	close(fd);
	ck_assert_int_eq(bp_writer_open(&w, path, NULL), BP_OK);
	bp_writer_begin(w, "stats", NULL, 1, names);
	bp_writer_row(w, (double[]){1.5}, 1);
	bp_writer_end(w);
	ck_assert_int_eq(bp_writer_close(w, NULL), BP_OK);
	text = slurp(path, &n);
	ck_assert_str_eq(text, "# bonepose stats 1\nx\n1.5\n# end 1\n");
	free(text);
	unlink(path);
}
END_TEST

/* The text columns of the stream format (bonepose-stream(5)): these and
 * no others, and only in their own kind of table. */
START_TEST(test_text_columns)
{
	static const struct { const char *kind, *name; int text; } c[] = {
		{"stats", "label", 1}, {"artifacts-table", "marker", 1},
		{"subject", "point", 1}, {"subject", "segment", 1},
		{"subject", "role", 1}, {"stats", "trials", 0},
		{"stats", "marker", 0}, {"kinematics", "label", 0},
		{"markers", "point", 0}, {"subject", "x", 0},
		{"nope", "label", 0}, {"", "", 0}};
	size_t i;
	for (i = 0; i < sizeof c / sizeof c[0]; i++)
		ck_assert_msg(bp_stream_text_column(c[i].kind, c[i].name) ==
		              c[i].text, "%s %s", c[i].kind, c[i].name);
}
END_TEST

/* The small data files' idiom: required columns, the "# side:" rule,
 * a whole table with its text columns, and each row's line. */
START_TEST(test_small_file)
{
	static const char *const want[3] = {"name", "b", "a"};
	static const char *const nope[2] = {"a", "c"};
	const char *text =
		"# bonepose stats 1\n"
		"# side: left\n"
		"a\tname\tb\n"          /* line 3 */
		"1\tone\t2\n"
		"NaN\t\t4\n"
		"5\tthree words\t6\n"   /* line 6 */
		"# end 3\n";
	struct bp_reader *r;
	struct bp_error e;
	struct bp_table t;
	struct bp_strv names = BP_STRV_INIT;
	size_t idx[3];
	int side;
	ck_assert_int_eq(bp_reader_open(&r, tmpwrite(text), 0, &e), BP_OK);
	ck_assert_int_eq(bp_reader_next_table(r), BP_OK);
	ck_assert_int_eq(bp_reader_require(r, nope, 2, idx, &e), BP_EPARSE);
	ck_assert_int_eq(e.line, 3);
	ck_assert_str_eq(strchr(e.msg, ' ') + 1, "required column 'c' missing");
	ck_assert_int_eq(bp_reader_require(r, want, 3, idx, &e), BP_OK);
	ck_assert_uint_eq(idx[0], 1);
	ck_assert_uint_eq(idx[1], 2);
	ck_assert_uint_eq(idx[2], 0);
	ck_assert_int_eq(bp_table_side(r, BP_RIGHT, &side, &e), BP_OK);
	ck_assert_int_eq(side, BP_LEFT);
	bp_table_init(&t);
	ck_assert_int_eq(bp_table_read_text(&t, r, idx + 1, 2, idx, 1, &names),
	                 BP_OK);
	ck_assert_uint_eq(t.nrows, 3);
	ck_assert_uint_eq(names.n, 3);
	ck_assert_str_eq(names.v[0], "one");
	ck_assert_str_eq(names.v[1], "");
	ck_assert_str_eq(names.v[2], "three words");
	ck_assert_double_eq(t.v[0], 2);
	ck_assert_double_eq(t.v[1], 1);
	ck_assert(isnan(t.v[3]));
	ck_assert_double_eq(t.v[4], 6);
	ck_assert_int_eq(bp_reader_header_line(r) + 1 + 2, 6);
	ck_assert_int_eq(bp_table_read_text(&t, r, idx, 1, idx, 1, NULL),
	                 BP_EINVAL);
	bp_strv_free(&names);
	bp_table_free(&t);
	bp_reader_close(r);
	/* no "# side:": the default; another value: refused at its line */
	ck_assert_int_eq(bp_reader_open(&r, tmpwrite("# bonepose markers 1\n"
	                 "# a: b\nframe\n# end 0\n"), 0, &e), BP_OK);
	ck_assert_int_eq(bp_reader_next_table(r), BP_OK);
	ck_assert_int_eq(bp_table_side(r, BP_RIGHT, &side, &e), BP_OK);
	ck_assert_int_eq(side, BP_RIGHT);
	bp_reader_close(r);
	ck_assert_int_eq(bp_reader_open(&r, tmpwrite("# bonepose markers 1\n"
	                 "# a: b\n# side: up\nframe\n# end 0\n"), 0, &e),
	                 BP_OK);
	ck_assert_int_eq(bp_reader_next_table(r), BP_OK);
	ck_assert_int_eq(bp_table_side(r, BP_LEFT, &side, &e), BP_EPARSE);
	ck_assert_int_eq(side, BP_LEFT);
	ck_assert_int_eq(e.line, 3);
	ck_assert_str_eq(strchr(e.msg, ' ') + 1,
	                 "'# side:' must be 'right' or 'left', not 'up'");
	bp_reader_close(r);
}
END_TEST

START_TEST(test_meta)
{
	struct bp_meta m, c;
	struct bp_strv w = BP_STRV_INIT;
	bp_meta_init(&m);
	bp_meta_init(&c);
	ck_assert_int_eq(bp_meta_add_line(&m, "not a comment"), BP_EINVAL);
	ck_assert_int_eq(bp_meta_add_line(&m, "# two\nlines"), BP_EINVAL);
	bp_meta_add(&m, "a", "1");
	bp_meta_add(&m, "provenance", "x 1");
	bp_meta_add(&m, "provenance", "y 2");
	bp_meta_set(&m, "a", "one");
	bp_meta_set(&m, "b", "line\nbreak");
	ck_assert_str_eq(bp_meta_get(&m, "a"), "one");
	ck_assert_str_eq(bp_meta_get(&m, "b"), "line break");
	ck_assert_str_eq(bp_meta_get(&m, "provenance"), "x 1");
	ck_assert_ptr_null(bp_meta_get(&m, "ab"));
	ck_assert_str_eq(bp_meta_line(&m, 0), "# a: one");
	bp_meta_copy(&c, &m);
	ck_assert_uint_eq(bp_meta_remove(&c, "provenance"), 2);
	ck_assert_uint_eq(bp_meta_count(&c), 2);
	ck_assert_uint_eq(bp_meta_count(&m), 4);
	{
		/* a formatted value longer than any buffer, whole: the list of
		 * a long --columns option, say (it was cut at 1023 bytes) */
		char big[3001];
		memset(big, 'x', 3000);
		big[3000] = '\0';
		big[1500] = 'y';
		ck_assert_int_eq(bp_meta_setf(&c, "long", "%zu (%s)", (size_t)42,
		                              big), BP_OK);
		ck_assert_uint_eq(strlen(bp_meta_get(&c, "long")), 3005);
		ck_assert_int_eq(strncmp(bp_meta_get(&c, "long"), "42 (", 4), 0);
		ck_assert_str_eq(bp_meta_get(&c, "long") + 3004, ")");
		ck_assert_int_eq(bp_meta_get(&c, "long")[1504], 'y');
	}
	ck_assert_int_eq(bp_strv_split_words(&w, " FH, LE  ME\t"), BP_OK);
	ck_assert_uint_eq(w.n, 3);
	ck_assert_str_eq(w.v[2], "ME");
	bp_strv_free(&w);
	bp_meta_free(&m);
	bp_meta_free(&c);
}
END_TEST

START_TEST(test_stats)
{
	/* Against a two-pass computation, and a merge of two halves. */
	struct bp_acc a, b, c;
	double x[101], s = 0, q = 0, mean, sd, mx = 0;
	int i;
	bp_acc_init(&a);
	bp_acc_init(&b);
	bp_acc_init(&c);
	for (i = 0; i < 101; i++) {
		x[i] = sin(i * 0.37) * 10 + 3 + (i == 50 ? NAN : 0);
		bp_acc_add(&a, x[i]);
		bp_acc_add(i < 40 ? &b : &c, x[i]);
		if (!isnan(x[i])) {
			s += x[i];
			if (fabs(x[i]) > mx)
				mx = fabs(x[i]);
		}
	}
	mean = s / 100;
	for (i = 0; i < 101; i++)
		if (!isnan(x[i]))
			q += (x[i] - mean) * (x[i] - mean);
	sd = sqrt(q / 99);
	ck_assert_uint_eq(a.n, 100);
	ck_assert_uint_eq(a.nan, 1);
	ck_assert_double_eq_tol(bp_acc_mean(&a), mean, 1e-12);
	ck_assert_double_eq_tol(bp_acc_sd(&a), sd, 1e-12);
	ck_assert_double_eq(bp_acc_maxabs(&a), mx);
	bp_acc_merge(&b, &c);
	ck_assert_uint_eq(b.n, 100);
	ck_assert_uint_eq(b.nan, 1);
	ck_assert_double_eq_tol(bp_acc_mean(&b), mean, 1e-12);
	ck_assert_double_eq_tol(bp_acc_sd(&b), sd, 1e-12);
	ck_assert_double_eq_tol(bp_acc_rms(&b), bp_acc_rms(&a), 1e-12);
	bp_acc_init(&c);
	ck_assert(isnan(bp_acc_mean(&c)) && isnan(bp_acc_sd(&c)));
	/* Values whose squares overflow (issue 17): 1e300, -1e300, 0 have
	 * mean 0, SD 1e300 and RMS sqrt(2/3) 1e300 (closed form), also
	 * merged from two pieces, and an Inf gives NaN, not Inf. */
	bp_acc_add(&c, 1e300);
	bp_acc_add(&c, -1e300);
	bp_acc_add(&c, 0);
	ck_assert_double_eq_tol(bp_acc_mean(&c), 0, 1e285);
	ck_assert_double_eq_tol(bp_acc_sd(&c) / 1e300, 1, 1e-15);
	ck_assert_double_eq_tol(bp_acc_rms(&c) / 1e300, sqrt(2.0 / 3), 1e-15);
	bp_acc_init(&a);
	bp_acc_init(&b);
	bp_acc_add(&a, 0);
	bp_acc_add(&b, 1e300);
	bp_acc_add(&b, -1e300);
	bp_acc_merge(&a, &b);
	ck_assert_double_eq_tol(bp_acc_sd(&a) / 1e300, 1, 1e-15);
	ck_assert_double_eq_tol(bp_acc_rms(&a) / 1e300, sqrt(2.0 / 3), 1e-15);
	bp_acc_add(&a, INFINITY);
	ck_assert(isnan(bp_acc_sd(&a)) && isnan(bp_acc_rms(&a)));
	bp_acc_init(&c);
	/* t(0.975, 9) = 2.262157 */
	ck_assert_double_eq_tol(bp_ci95_halfwidth(1.0, 10),
	                        2.2621571628 / sqrt(10.0), 1e-9);
	ck_assert(isnan(bp_ci95_halfwidth(1.0, 1)));
	ck_assert_double_eq(bp_wrap_deg(180.0), -180.0);
	ck_assert_double_eq(bp_wrap_deg(-180.0), -180.0);
	ck_assert_double_eq_tol(bp_wrap_deg(370.0), 10.0, 1e-12);
	ck_assert_double_eq_tol(bp_wrap_deg(-190.0), 170.0, 1e-12);
	ck_assert(isnan(bp_wrap_deg(INFINITY)));
}
END_TEST

START_TEST(test_geom)
{
	double R[9], ax[3] = {1, 2, 2}, v[3] = {3, -1, 2}, w[3], u[3];
	struct bp_pose P, Q, I;
	bp_vec_normalize(ax);
	bp_mat_rot_axis(R, ax, 0.7);
	ck_assert_double_le(bp_mat_orth_error(R), 1e-15);
	/* The axis is fixed by its rotation. */
	bp_mat_vec(w, R, ax);
	ck_assert_double_le(bp_vec_dist(w, ax), 1e-15);
	/* Rotation about z by 90 deg sends x to y. */
	bp_mat_rot_z(R, 1.57079632679489661923);
	bp_mat_vec(w, R, (double[]){1, 0, 0});
	ck_assert_double_le(bp_vec_dist(w, (double[]){0, 1, 0}), 1e-15);
	/* Pose and its inverse. */
	bp_mat_rot_axis(P.R, ax, -1.2);
	bp_vec_set(P.o, 10, -20, 5);
	bp_pose_apply(w, &P, v);
	bp_pose_apply_inv(u, &P, w);
	ck_assert_double_le(bp_vec_dist(u, v), 1e-12);
	bp_pose_invert(&Q, &P);
	bp_pose_compose(&I, &P, &Q);
	ck_assert_double_le(bp_vec_norm(I.o), 1e-12);
	ck_assert_double_le(fabs(I.R[0] - 1) + fabs(I.R[4] - 1) +
	                    fabs(I.R[8] - 1), 1e-14);
	/* The frame builder. */
	ck_assert_int_eq(bp_frame_yz(&P, v, (double[]){0, 2, 0},
	                             (double[]){0, 1, 5}), BP_OK);
	ck_assert_double_le(bp_mat_orth_error(P.R), 1e-15);
	ck_assert_double_le(fabs(P.R[8] - 1), 1e-15);  /* Z = (0,0,1) */
	ck_assert_double_le(fabs(P.R[1 * 3 + 1] - 1), 1e-15); /* Y = (0,1,0) */
	ck_assert_int_eq(bp_frame_yz(&P, v, (double[]){0, 2, 0},
	                             (double[]){0, 5, 0}), BP_EDEGEN);
	ck_assert(isnan(P.R[0]));
}
END_TEST

/* Skipped columns read NaN and are not parsed (a malformed number there
 * passes) until they are parsed again; text columns stay text. */
START_TEST(test_skip)
{
	const char *p = tmpwrite("# bonepose markers 1\nframe\ta\tlabel\tb\n"
	                         "0\t1.5\tx\t2\n1\toops\ty\t3\n# end 2\n");
	struct bp_reader *r;
	const double *v;
	size_t len;
	ck_assert_int_eq(bp_reader_open(&r, p, BP_READ_REWINDABLE, NULL), BP_OK);
	ck_assert_int_eq(bp_reader_next_table(r), BP_OK);
	bp_reader_set_text(r, 2);
	bp_reader_skip(r, 1, 1);
	bp_reader_skip(r, 2, 1);
	ck_assert_int_eq(bp_reader_row(r), BP_OK);
	v = bp_reader_values(r);
	ck_assert(v[0] == 0 && isnan(v[1]) && isnan(v[2]) && v[3] == 2);
	ck_assert(memcmp(bp_reader_field(r, 1, &len), "1.5", 3) == 0 && len == 3);
	ck_assert_int_eq(bp_reader_row(r), BP_OK);
	ck_assert(isnan(bp_reader_values(r)[1]) && bp_reader_values(r)[3] == 3);
	ck_assert_int_eq(bp_reader_row(r), BP_EOF);
	bp_reader_skip(r, 1, 0);
	bp_reader_skip(r, 2, 0); /* still text */
	ck_assert_int_eq(bp_reader_rewind_table(r), BP_OK);
	ck_assert_int_eq(bp_reader_row(r), BP_OK);
	v = bp_reader_values(r);
	ck_assert(v[1] == 1.5 && isnan(v[2]));
	ck_assert_int_eq(bp_reader_row(r), BP_EPARSE);
	ck_assert_msg(strstr(bp_reader_error(r), "column 'a': invalid number 'oops'"),
	              "%s", bp_reader_error(r));
	bp_reader_close(r);
	unlink(p);
}
END_TEST

static Suite *suite(void)
{
	Suite *s = suite_create("stream");
	TCase *tc = tcase_create("core");
	tcase_set_timeout(tc, 60);
	tcase_add_test(tc, test_read_basic);
	tcase_add_test(tc, test_errors);
	tcase_add_test(tc, test_long_line);
	tcase_add_test(tc, test_too_many_columns);
	tcase_add_test(tc, test_round_trip);
	tcase_add_test(tc, test_skip);
	tcase_add_test(tc, test_rewind_pipe);
	tcase_add_test(tc, test_write_error);
	tcase_add_test(tc, test_abandon);
	tcase_add_test(tc, test_writer_refuses);
	tcase_add_test(tc, test_writer_truncates_late);
	tcase_add_test(tc, test_text_columns);
	tcase_add_test(tc, test_small_file);
	tcase_add_test(tc, test_meta);
	tcase_add_test(tc, test_meta_lines);
	tcase_add_test(tc, test_stats);
	tcase_add_test(tc, test_geom);
	suite_add_tcase(s, tc);
	return s;
}

int main(void)
{
	return tu_run(suite());
}
