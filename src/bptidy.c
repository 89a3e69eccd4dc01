/*
 * bptidy - flatten a stream of many tables (trials, cycles) into one
 * "tidy" table: one header row, a column for the trial (and the cycle)
 * of each row, then the tables' own columns, so that pandas and R read it
 * in one call; or, for gnuplot, the tables as blocks separated by two
 * blank lines.  See bptidy(1).
 *
 * It streams: each row is written as it is read (constant memory).  The
 * metadata written is the first table's.
 */
#include "bpprog.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void usage(void)
{
	printf(
"Usage: bptidy [OPTION]... [FILE]\n"
"Flatten the tables of a bonepose stream (FILE or standard input) into one\n"
"table, readable in one call by pandas (read_csv(f, sep=\"\\t\",\n"
"comment=\"#\")) and R (read.delim(f, comment.char = \"#\")): one header row,\n"
"a 'trial' column (the '# trial:' metadata, else the table's ordinal), a\n"
"'cycle' column when the first table has '# cycle:', then the columns the\n"
"tables share.\n"
"\n"
"  -m, --meta=LIST       also a column for each of these metadata keys: a\n"
"                        value that starts with a number gives the number\n"
"                        (its unit dropped), else its text (cycle.side)\n"
"  -b, --blocks          for gnuplot's 'index': the tables as blocks\n"
"                        separated by two blank lines, each with its header\n"
"                        row (not a stream; not for pandas or R)\n"
BP_HELP_OUTPUT("")
BP_HELP_QUIET("", "warnings")
BP_HELP_END("")
"\n"
"Every table must have the columns of the first, in the same order.\n"
"See bptidy(1), bonepose-stream(5).\n");
	exit(BP_EXIT_OK);
}

struct cmdline {
	struct bp_strv meta;   /* --meta keys */
	int blocks;
	const char *output, *input;
};

static void parse_args(struct cmdline *c, int argc, char **argv)
{
	static const struct option longopts[] = {
		{"blocks", no_argument, NULL, 'b'},
		{"meta", required_argument, NULL, 'm'},
		BP_CLI_COMMON_LONGOPTS,
		{NULL, 0, NULL, 0}};
	int ch;
	memset(c, 0, sizeof *c);
	bp_strv_init(&c->meta);
	while ((ch = getopt_long(argc, argv, "bhm:o:qV", longopts, NULL)) != -1) {
		switch (ch) {
		case 'b':
			c->blocks = 1;
			break;
		case 'm':
			if (bp_strv_split_list(&c->meta, optarg) != BP_OK)
				bp_fatal_usage("--meta: invalid list '%s'", optarg);
			break;
		default:
			bp_cli_common_option_or_exit(ch, optarg, &c->output, usage);
		}
	}
	bp_cli_operand_or_die(argc, argv, optind, &c->input);
}

/* The output's columns: trial, [cycle], the --meta keys, then the
 * table's. */
struct layout {
	struct bp_strv names;
	int cycle;            /* a cycle column */
	size_t nfront;        /* columns before the table's */
	int *text;            /* per --meta key: 1 if text */
	struct bp_strv first; /* the first table's column names */
	char kind[64];        /* the first table's kind */
	unsigned char *istext; /* per column: text by the stream format */
};

/* A metadata value of the table as a number into *v: its first word,
 * what follows it (a unit: "1.1 s") dropped; 0 if that is no number. */
static int meta_number(const char *s, double *v)
{
	size_t n;
	if (!s) {
		*v = NAN;
		return 1;
	}
	n = strcspn(s, " \t");
	return n > 0 && bp_num_parse(s, n, v) == BP_OK;
}

static void plan(const struct cmdline *c, const struct bp_reader *r,
                 struct layout *l)
{
	size_t i, nc = bp_reader_ncols(r);
	const struct bp_meta *m = bp_reader_meta(r);
	bp_strv_init(&l->names);
	bp_strv_init(&l->first);
	bp_nomem_or_die(bp_strv_push(&l->names, "trial"));
	l->cycle = bp_meta_get(m, "cycle") != NULL;
	if (l->cycle)
		bp_nomem_or_die(bp_strv_push(&l->names, "cycle"));
	l->text = calloc(c->meta.n + 1, sizeof *l->text);
	if (!l->text)
		bp_fatal_nomem();
	for (i = 0; i < c->meta.n; i++) {
		double v;
		if (bp_strv_find(&l->names, c->meta.v[i]) >= 0)
			bp_fatal_usage("--meta: '%s' is a column of the output already",
			               c->meta.v[i]);
		l->text[i] = !meta_number(bp_meta_get(m, c->meta.v[i]), &v);
		bp_nomem_or_die(bp_strv_push(&l->names, c->meta.v[i]));
	}
	l->nfront = l->names.n;
	snprintf(l->kind, sizeof l->kind, "%s", bp_reader_kind(r));
	l->istext = calloc(nc + 1, 1);
	if (!l->istext)
		bp_fatal_nomem();
	for (i = 0; i < nc; i++) {
		const char *n = bp_reader_colname(r, i);
		if (bp_strv_find(&l->names, n) >= 0)
			bp_fatal_at(bp_reader_name(r), bp_reader_header_line(r),
			            "the table has a column '%s' already: it cannot "
			            "be added", n);
		bp_nomem_or_die(bp_strv_push(&l->first, n));
		l->istext[i] = (unsigned char)bp_stream_text_column(l->kind, n);
	}
	for (i = 0; i < nc; i++)
		bp_nomem_or_die(bp_strv_push(&l->names, l->first.v[i]));
}

/* Every table is of the first table's kind and has its columns. */
static void same_columns(const struct bp_reader *r, const struct layout *l)
{
	size_t i, nc = bp_reader_ncols(r);
	if (nc != l->first.n)
		bp_fatal_at(bp_reader_name(r), bp_reader_header_line(r), "table %zu "
		            "has %zu columns, the first table %zu: the tables must "
		            "have the same columns", bp_reader_table_index(r), nc,
		            l->first.n);
	for (i = 0; i < nc; i++)
		if (strcmp(bp_reader_colname(r, i), l->first.v[i]) != 0)
			bp_fatal_at(bp_reader_name(r), bp_reader_header_line(r),
			            "table %zu: column %zu is '%s', the first table's "
			            "'%s': the tables must have the same columns",
			            bp_reader_table_index(r), i + 1,
			            bp_reader_colname(r, i), l->first.v[i]);
	if (strcmp(bp_reader_kind(r), l->kind) != 0)
		bp_fatal_at(bp_reader_name(r), bp_reader_table_line(r), "table %zu "
		            "is a '%s' table, the first table a '%s' table: the "
		            "tables must be of one kind", bp_reader_table_index(r),
		            bp_reader_kind(r), l->kind);
}

/* Where the rows go: the stream writer, or (--blocks) plain lines. */
struct sink {
	struct bp_writer *w;
	FILE *f;
	int nfields;  /* fields of the current line so far */
	char *buf;    /* a field, NUL-terminated for the writer */
	size_t cap;
};

/* One field of len bytes: a TAB or a line break in it (a metadata value)
 * is a space, as the stream writer writes it, so that it stays one
 * field. */
static void sink_text(struct sink *s, const char *txt, size_t len)
{
	size_t i;
	if (len + 1 > s->cap) {
		char *nb = realloc(s->buf, len + 1);
		if (!nb)
			bp_fatal_nomem();
		s->buf = nb;
		s->cap = len + 1;
	}
	for (i = 0; i < len; i++)
		s->buf[i] = txt[i] == '\t' || txt[i] == '\n' || txt[i] == '\r'
		            ? ' ' : txt[i];
	s->buf[len] = '\0';
	if (s->w) {
		bp_writer_text(s->w, s->buf);
	} else {
		if (s->nfields)
			fputc('\t', s->f);
		fwrite(s->buf, 1, len, s->f);
	}
	s->nfields++;
}

static void sink_num(struct sink *s, double v)
{
	char b[BP_NUM_BUFSIZE + 1];
	size_t n = bp_num_format_z(b, v);
	sink_text(s, b, n);
}

static void sink_endrow(struct sink *s)
{
	if (s->w)
		bp_writer_endrow(s->w);
	else
		fputc('\n', s->f);
	s->nfields = 0;
}

/* One row: the front columns (trial, cycle, --meta), then the table's
 * fields: a number as it was written (the reader has checked it), a
 * missing value (an empty field, NaN in any case) as NaN, a text field
 * as it is (empty: NaN). */
static void write_row(struct sink *s, const struct cmdline *c,
                      const struct layout *l, struct bp_reader *r,
                      const double *front)
{
	const struct bp_meta *m = bp_reader_meta(r);
	const double *v = bp_reader_values(r);
	size_t i, nc = bp_reader_ncols(r), nid = 1 + (size_t)l->cycle;
	for (i = 0; i < l->nfront; i++) {
		if (i >= nid && l->text[i - nid]) {
			const char *v = bp_meta_get(m, c->meta.v[i - nid]);
			sink_text(s, v ? v : "NaN", v ? strlen(v) : 3);
		} else {
			sink_num(s, front[i]);
		}
	}
	for (i = 0; i < nc; i++) {
		size_t len;
		const char *f = bp_reader_field(r, i, &len);
		if (len && (l->istext[i] || !isnan(v[i])))
			sink_text(s, f, len);
		else
			sink_text(s, "NaN", 3);
	}
	sink_endrow(s);
}

/* The --blocks output while it is written: a program that exits part
 * way (a bad row, a stream cut short) ends it with the line that every
 * bonepose stream ends with then (bonepose(7), FAULTS), so that a person
 * or a script reading it later is told that it is incomplete; gnuplot
 * skips it as a comment. */
static FILE *blocks;

static void blocks_at_exit(void)
{
	if (blocks)
		fputs("# bonepose: the program writing this stream failed; the "
		      "stream is incomplete", blocks);
}

int main(int argc, char **argv)
{
	struct cmdline c;
	struct bp_reader *r;
	struct sink sk = {NULL, NULL, 0, NULL, 0};
	struct layout l;
	char *prov;
	double *front;
	size_t k, nid;
	long ord = 0;

	bp_cli_init(argv[0]);
	parse_args(&c, argc, argv);
	prov = bp_cli_provenance_or_die(argc, argv);
	r = bp_reader_open_or_die(c.input, 0);
	bp_reader_next_table_or_die(r);
	plan(&c, r, &l);
	nid = 1 + (size_t)l.cycle;
	front = malloc((l.nfront + 1) * sizeof *front);
	if (!front)
		bp_fatal_nomem();
	if (c.blocks) {
		sk.f = bp_output_open_or_die(c.output);
		blocks = sk.f;
		atexit(blocks_at_exit);
	} else {
		struct bp_meta m;
		bp_meta_init(&m);
		bp_meta_copy(&m, bp_reader_meta(r));
		bp_meta_remove(&m, "trial");
		bp_meta_remove(&m, "cycle");
		bp_meta_setf(&m, "bptidy.columns", "%s from each table's "
		             "metadata (else its ordinal), then the tables' columns; "
		             "the metadata above is the first table's",
		             l.cycle ? "trial and cycle" : "trial");
		bp_meta_add(&m, "provenance", prov);
		sk.w = bp_writer_open_or_die(c.output);
		bp_writer_begin(sk.w, bp_reader_kind(r), &m, l.names.n,
		                (const char *const *)l.names.v);
		bp_meta_free(&m);
	}
	do {
		const struct bp_meta *m = bp_reader_meta(r);
		size_t nc = bp_reader_ncols(r), i;
		same_columns(r, &l);
		/* The numbers are read as every program reads them (a field
		 * that is no number, an infinity, is a located error) and
		 * copied as they were written, bit for bit; a text column of
		 * the format (a stats stream's label) stays text. */
		for (i = 0; i < nc; i++)
			if (l.istext[i])
				bp_reader_set_text(r, i);
		front[0] = (double)bp_reader_trial_or_die(r, 0);
		if (l.cycle) {
			const char *cy = bp_meta_get(m, "cycle");
			double v = NAN;
			if (cy && !meta_number(cy, &v))
				bp_fatal_at(bp_reader_name(r), bp_reader_header_line(r),
				            "metadata 'cycle': '%.40s' is not a number", cy);
			front[1] = cy ? v : (double)ord;
		}
		for (k = 0; k < c.meta.n; k++) {
			const char *mv = bp_meta_get(m, c.meta.v[k]);
			front[nid + k] = NAN;
			if (!l.text[k] && !meta_number(mv, &front[nid + k]))
				bp_fatal_at(bp_reader_name(r),
				            bp_reader_meta_line(r, c.meta.v[k]),
				            "metadata '%s': '%.40s' is not a number, and "
				            "the column is numeric (the first table's "
				            "value is a number or missing)",
				            c.meta.v[k], mv);
		}
		ord++;
		if (sk.f) {
			if (bp_reader_table_index(r) > 0)
				fputs("\n\n", sk.f);
			fprintf(sk.f, "# table %zu\n", bp_reader_table_index(r));
			for (i = 0; i < l.names.n; i++)
				sink_text(&sk, l.names.v[i], strlen(l.names.v[i]));
			sink_endrow(&sk);
		}
		while (bp_reader_row_or_die(r))
			write_row(&sk, &c, &l, r, front);
	} while (bp_reader_another_table_or_die(r, 0));
	if (sk.w) {
		bp_writer_end(sk.w);
		bp_writer_close_or_die(sk.w);
	} else {
		blocks = NULL;
		bp_output_close_or_die(sk.f);
	}
	bp_reader_close(r);
	bp_strv_free(&l.names);
	bp_strv_free(&l.first);
	bp_strv_free(&c.meta);
	free(l.text);
	free(l.istext);
	free(sk.buf);
	free(front);
	free(prov);
	return BP_EXIT_OK;
}
