/*
 * bpplot - figures of bonepose streams through gnuplot: columns against
 * percent of the gait cycle, time or frame, one curve per table or the
 * mean +- SD band over the tables, several columns as panels, PNG or SVG.
 * See bpplot(1).
 *
 * The program reads every table into memory (table.h) and writes one
 * gnuplot script that holds its data as inline data blocks, every text in
 * it (names, labels, titles) an inert string (gp_string()).  gnuplot runs
 * without a shell on that script and writes the figure to a pipe; bpplot
 * checks that the figure is whole and only then writes it to the output,
 * through the one output path (files.c): an output that is an input is
 * refused, a device or a symbolic link is written through, a full disk is
 * an error, and a failing gnuplot leaves the output as it was.  With
 * --script the script goes to a file instead, for a machine without
 * gnuplot.
 */
#include "bpprog.h"
#include "bonepose/table.h"

#include <errno.h>
#include <fcntl.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

static void usage(void)
{
	printf(
"Usage: bpplot [OPTION]... --output=FIG.png|FIG.svg [FILE]...\n"
"  or:  bpplot --mean --mean-out=FILE [OPTION]... [FILE]\n"
"Plot columns of bonepose streams (the FILEs, or standard input) with\n"
"gnuplot: one panel per column, one curve per table, or with --mean the\n"
"mean +- SD band over the tables; several FILEs are groups drawn in\n"
"colours of their own (left and right cycles, two conditions).\n"
"\n"
"  -o, --output=FIG      the figure, PNG or SVG by its extension ('-':\n"
"                        standard output, with --terminal)\n"
"  -T, --terminal=NAME   png or svg, whatever the extension says\n"
"  -x, --x=COLUMN        the abscissa [percent if the stream has it (gait\n"
"                        cycles), else time, else frame]\n"
"  -y, --y=LIST          the panels: comma-separated columns (names or\n"
"                        globs, a glob giving a panel per match); A+B puts\n"
"                        several columns in one panel [kinematics: its six\n"
"                        components; other kinds: required]\n"
"  -m, --mean            the mean +- SD over the tables of each FILE (rows\n"
"                        matched by position: tables of equal length, as\n"
"                        gait cycles are)\n"
"      --sd=K            the band: mean +- K SD [1]; also the normative\n"
"                        band's\n"
"  -N, --normative=FILE  a reference mean +- SD (a 'normative' stream, from\n"
"                        --mean-out or written by hand): a grey band behind\n"
"                        each panel whose column C it has as C.mean, C.sd\n"
"      --mean-out=FILE   with --mean, write the mean and SD of each column\n"
"                        as a 'normative' stream (one FILE; --output is then\n"
"                        optional)\n"
"  -e, --events          vertical lines at the mean percent of each\n"
"                        '# cycle.events.*' event of the tables\n"
"  -t, --title=TEXT      the figure's title [the input's name]\n"
"      --xlabel=TEXT     the abscissa's label [from the column]\n"
"      --ylabel=TEXT     every panel's ordinate label [name (unit)]\n"
"  -L, --legend=LIST     the groups' names [the FILE names]\n"
"  -l, --layout=RxC      panels in R rows and C columns [at most 3 columns]\n"
"  -s, --size=WxH        pixels [900 wide (300 a column), 300 a row]\n"
"      --script=FILE     write the gnuplot script (data included) to FILE\n"
"                        ('-': standard output) and do not run gnuplot\n"
BP_HELP_QUIET("", "warnings")
BP_HELP_END("")
"\n"
"The environment variable BP_GNUPLOT names the gnuplot to run [gnuplot].\n"
"See bpplot(1), bonepose(7).\n");
	exit(BP_EXIT_OK);
}

struct cmdline {
	const char *output, *terminal, *xcol, *ylist, *title, *xlabel, *ylabel;
	const char *script, *normative, *mean_out;
	struct bp_strv legend;
	int mean, events;
	double sdk;
	long rows, cols, width, height;
	char **inputs;
	int ninputs;
};

enum { O_SD = 256, O_XLABEL, O_YLABEL, O_SCRIPT, O_MEAN_OUT };

static void parse_pair(const char *opt, const char *arg, char sep, long lo,
                       long hi, long *a, long *b)
{
	char buf[64], *x;
	if (strlen(arg) >= sizeof buf || !(x = strchr(strcpy(buf, arg), sep)))
		bp_fatal_usage("%s: '%s' is not N%cM", opt, arg, sep);
	*x = '\0';
	*a = bp_opt_long_or_die(opt, buf, lo, hi);
	*b = bp_opt_long_or_die(opt, x + 1, lo, hi);
}

static void check_args(struct cmdline *c);

static void parse_args(struct cmdline *c, int argc, char **argv)
{
	static const struct option longopts[] = {
		{"events", no_argument, NULL, 'e'},
		{"layout", required_argument, NULL, 'l'},
		{"legend", required_argument, NULL, 'L'},
		{"mean", no_argument, NULL, 'm'},
		{"mean-out", required_argument, NULL, O_MEAN_OUT},
		{"normative", required_argument, NULL, 'N'},
		{"script", required_argument, NULL, O_SCRIPT},
		{"sd", required_argument, NULL, O_SD},
		{"size", required_argument, NULL, 's'},
		{"terminal", required_argument, NULL, 'T'},
		{"title", required_argument, NULL, 't'},
		{"x", required_argument, NULL, 'x'},
		{"xlabel", required_argument, NULL, O_XLABEL},
		{"y", required_argument, NULL, 'y'},
		{"ylabel", required_argument, NULL, O_YLABEL},
		BP_CLI_COMMON_LONGOPTS,
		{NULL, 0, NULL, 0}};
	static const char *const terms[] = {"png", "svg", NULL};
	int ch;
	memset(c, 0, sizeof *c);
	c->sdk = 1;
	bp_strv_init(&c->legend);
	while ((ch = getopt_long(argc, argv, "ehL:l:mN:o:qs:T:t:Vx:y:", longopts,
	                         NULL)) != -1) {
		switch (ch) {
		case 'e':
			c->events = 1;
			break;
		case 'L':
			bp_strv_free(&c->legend);
			if (bp_strv_split_list(&c->legend, optarg) != BP_OK)
				bp_fatal_usage("--legend: invalid list '%s'", optarg);
			break;
		case 'l':
			parse_pair("--layout", optarg, 'x', 1, 20, &c->rows, &c->cols);
			break;
		case 'm':
			c->mean = 1;
			break;
		case O_MEAN_OUT:
			c->mean_out = optarg;
			break;
		case 'N':
			c->normative = optarg;
			break;
		case O_SCRIPT:
			c->script = optarg;
			break;
		case O_SD:
			c->sdk = bp_opt_double_or_die("--sd", optarg, 0, 100);
			break;
		case 's':
			parse_pair("--size", optarg, 'x', 100, 20000, &c->width,
			           &c->height);
			break;
		case 'T':
			c->terminal = terms[bp_opt_choice_or_die("--terminal", optarg,
			                                         terms)];
			break;
		case 't':
			c->title = optarg;
			break;
		case 'x':
			c->xcol = optarg;
			break;
		case O_XLABEL:
			c->xlabel = optarg;
			break;
		case 'y':
			c->ylist = optarg;
			break;
		case O_YLABEL:
			c->ylabel = optarg;
			break;
		default:
			bp_cli_common_option_or_exit(ch, optarg, &c->output, usage);
		}
	}
	c->inputs = argv + optind;
	c->ninputs = argc - optind;
	check_args(c);
}

/* What the options say together: --mean-out's needs, the output and its
 * terminal, the legend's length. */
static void check_args(struct cmdline *c)
{
	if (c->mean_out && !c->mean)
		bp_fatal_usage("--mean-out writes the mean of --mean: give -m");
	if (c->mean_out && c->ninputs > 1)
		bp_fatal_usage("--mean-out: one group, one FILE (cat the tables of "
		               "several into one)");
	if (!c->output && c->mean_out) {
		if (c->script)
			bp_fatal_usage("--script writes a figure's script: give "
			               "--output");
		return;
	}
	if (!c->output)
		bp_fatal_usage("--output=FIG.png or FIG.svg is required");
	if (!c->terminal) {
		const char *dot = strrchr(c->output, '.');
		if (dot && strcmp(dot, ".png") == 0)
			c->terminal = "png";
		else if (dot && strcmp(dot, ".svg") == 0)
			c->terminal = "svg";
		else
			bp_fatal_usage("--output %s: neither .png nor .svg (give "
			               "--terminal)", c->output);
	}
	if (c->legend.n && (int)c->legend.n != (c->ninputs ? c->ninputs : 1))
		bp_fatal_usage("--legend names %zu groups, there are %d inputs",
		               c->legend.n, c->ninputs ? c->ninputs : 1);
}

/* ---- the data ----------------------------------------------------------- */

/* A panel: the columns drawn in it (indices into the plot's columns). */
struct panel {
	size_t n, first;   /* columns first .. first + n - 1 */
};

/* The event lines of one group: per event key, the sum and count of its
 * percents over the tables. */
struct evsum {
	struct bp_strv keys;
	double *sum;
	size_t *cnt;
};

struct group {
	const char *name;
	size_t ntab;
	struct bp_table *tab;   /* columns: x, then the plot's columns */
	char **label;           /* per table: "cycle 3", "trial 0" */
	struct evsum ev;
};

/* The reference band of --normative: its table (the abscissa, then per
 * plotted column its mean and SD, NaN where the file has none). */
struct normative {
	const char *name;
	struct bp_table t;
	unsigned char *has;     /* per plotted column: 1 if the file has it */
	char n[64];             /* '# normative.n:', for the legend, or "" */
};

struct plot {
	struct bp_strv cols;    /* the plotted columns, panel by panel */
	struct normative *norm; /* --normative, or NULL */
	struct panel *pan;
	size_t npan;
	char *xname;
	char kind[64];          /* the first table's kind */
	struct group *g;
	size_t ng;
};

/* Append to the plot's columns those of the table that item matches
 * (a name, or a glob: all matches, in header order). */
static size_t match_columns(const struct bp_reader *r, const char *item,
                            struct bp_strv *out)
{
	size_t i, n = 0, nc = bp_reader_ncols(r);
	if (!bp_is_glob(item)) {
		if (bp_reader_find(r, item) < 0)
			bp_fatal_at(bp_reader_name(r), bp_reader_header_line(r),
			            "column '%s' (from --y) is not in the stream", item);
		bp_nomem_or_die(bp_strv_push(out, item));
		return 1;
	}
	for (i = 0; i < nc; i++) {
		struct bp_select s;
		const char *name = bp_reader_colname(r, i);
		bp_strv_init(&s.pat);
		bp_nomem_or_die(bp_strv_push(&s.pat, item));
		if (bp_select_match(&s, name) && strcmp(name, "frame") &&
		    strcmp(name, "time") && strcmp(name, "percent")) {
			bp_nomem_or_die(bp_strv_push(out, name));
			n++;
		}
		bp_select_free(&s);
	}
	if (!n)
		bp_fatal_at(bp_reader_name(r), bp_reader_header_line(r), "--y: '%s' "
		            "matches no column of the stream", item);
	return n;
}

static void add_panel(struct plot *p, size_t first, size_t n)
{
	struct panel *np = realloc(p->pan, (p->npan + 1) * sizeof *np);
	if (!np)
		bp_fatal_nomem();
	p->pan = np;
	p->pan[p->npan].first = first;
	p->pan[p->npan].n = n;
	p->npan++;
}

/* The panels and the abscissa, from the options and the first table. */
static void plan(const struct cmdline *c, const struct bp_reader *r,
                 struct plot *p)
{
	static const char *const kin = "flexion,abduction,internal,anterior,"
	                               "proximal,medial";
	struct bp_strv items = BP_STRV_INIT;
	const char *list = c->ylist;
	size_t i, j;
	snprintf(p->kind, sizeof p->kind, "%s", bp_reader_kind(r));
	if (!list && strcmp(p->kind, "kinematics") == 0)
		list = kin;
	if (!list)
		bp_fatal_usage("--y=COLUMNS is required for a '%s' stream", p->kind);
	if (bp_strv_split_list(&items, list) != BP_OK)
		bp_fatal_usage("--y: invalid list '%s'", list);
	for (i = 0; i < items.n; i++) {
		struct bp_strv parts = BP_STRV_INIT;
		char *s = items.v[i], *plus;
		size_t first = p->cols.n;
		while ((plus = strchr(s, '+')) != NULL) {
			if (plus == s)
				bp_fatal_usage("--y: invalid panel '%s'", items.v[i]);
			bp_nomem_or_die(bp_strv_pushn(&parts, s, (size_t)(plus - s)));
			s = plus + 1;
		}
		if (!*s)
			bp_fatal_usage("--y: invalid panel '%s'", items.v[i]);
		bp_nomem_or_die(bp_strv_push(&parts, s));
		if (parts.n == 1 && bp_is_glob(parts.v[0])) {
			size_t n = match_columns(r, parts.v[0], &p->cols);
			for (j = 0; j < n; j++)
				add_panel(p, first + j, 1);
		} else {
			for (j = 0; j < parts.n; j++)
				match_columns(r, parts.v[j], &p->cols);
			add_panel(p, first, p->cols.n - first);
		}
		bp_strv_free(&parts);
	}
	bp_strv_free(&items);
	if (c->xcol)
		p->xname = strdup(c->xcol);
	else
		p->xname = strdup(bp_reader_find(r, "percent") >= 0 ? "percent" :
		                  bp_reader_find(r, "time") >= 0 ? "time" : "frame");
	if (!p->xname)
		bp_fatal_nomem();
}

static void evsum_add(struct evsum *e, const char *key, double v)
{
	long k = bp_strv_find(&e->keys, key);
	if (k < 0) {
		double *s;
		size_t *n;
		bp_nomem_or_die(bp_strv_push(&e->keys, key));
		s = realloc(e->sum, e->keys.n * sizeof *s);
		n = realloc(e->cnt, e->keys.n * sizeof *n);
		if (!s || !n)
			bp_fatal_nomem();
		e->sum = s;
		e->cnt = n;
		k = (long)e->keys.n - 1;
		e->sum[k] = 0;
		e->cnt[k] = 0;
	}
	e->sum[k] += v;
	e->cnt[k]++;
}

/* The '# cycle.events.SIDE.LABEL: P ...' values of a table, named from
 * the cycle's side ('# cycle.side:'): LABEL on its side, "opposite LABEL"
 * on the other, so that right and left cycles pool. */
static void table_events(const struct bp_meta *m, struct evsum *e)
{
	const char *side = bp_meta_get(m, "cycle.side");
	size_t i, len;
	for (i = 0; i < bp_meta_count(m); i++) {
		const char *value, *l = bp_meta_key(m, i, &len, &value), *rest;
		char *key;
		struct bp_strv w = BP_STRV_INIT;
		size_t j;
		if (!l || len < 13 || strncmp(l, "cycle.events.", 13) != 0)
			continue;
		l += 13;
		len -= 13;
		/* (room for "opposite " in front: the key is never cut short,
		 * so that two labels that differ only late stay apart) */
		if (!(key = malloc(len + 10)))
			bp_fatal_nomem();
		memcpy(key, l, len);
		key[len] = '\0';
		rest = strchr(key, '.');
		if (side && (strcmp(side, "left") == 0 || strcmp(side, "right") == 0) &&
		    rest && (strncmp(key, "left.", 5) == 0 ||
		             strncmp(key, "right.", 6) == 0)) {
			int same = (size_t)(rest - key) == strlen(side) &&
			           strncmp(key, side, strlen(side)) == 0;
			len = strlen(rest + 1);
			memmove(key + (same ? 0 : 9), rest + 1, len + 1);
			if (!same)
				memcpy(key, "opposite ", 9);
		}
		bp_nomem_or_die(bp_strv_split_words(&w, value));
		for (j = 0; j < w.n; j++) {
			double v;
			if (bp_num_parse(w.v[j], strlen(w.v[j]), &v) == BP_OK &&
			    isfinite(v))
				evsum_add(e, key, v);
		}
		bp_strv_free(&w);
		free(key);
	}
}

/* Read every table of one input into g. */
static void read_group(const struct cmdline *c, struct plot *p, const char *path,
                       struct group *g)
{
	struct bp_reader *r = bp_reader_open_or_die(path, 0);
	size_t k, *cols = NULL;
	bp_reader_next_table_or_die(r);
	if (!p->xname)
		plan(c, r, p);
	cols = malloc((p->cols.n + 1) * sizeof *cols);
	if (!cols)
		bp_fatal_nomem();
	do {
		struct bp_table *t;
		char lab[64], **nl;
		const char *cy = bp_meta_get(bp_reader_meta(r), "cycle");
		long x = bp_reader_find(r, p->xname);
		int st;
		if (x < 0)
			bp_fatal_at(bp_reader_name(r), bp_reader_header_line(r),
			            "the abscissa '%s' is not a column of the stream%s",
			            p->xname, c->xcol ? "" : " (give --x)");
		cols[0] = (size_t)x;
		for (k = 0; k < p->cols.n; k++) {
			long j = bp_reader_find(r, p->cols.v[k]);
			if (j < 0 && g == p->g)
				bp_fatal_at(bp_reader_name(r), bp_reader_header_line(r),
				            "column '%s' is not in table %zu (it is in the "
				            "first)", p->cols.v[k], bp_reader_table_index(r));
			if (j < 0)
				bp_fatal_at(bp_reader_name(r), bp_reader_header_line(r),
				            "column '%s' is not in table %zu (it is in the "
				            "first table of %s)", p->cols.v[k],
				            bp_reader_table_index(r), p->g[0].name);
			cols[k + 1] = (size_t)j;
		}
		t = realloc(g->tab, (g->ntab + 1) * sizeof *t);
		nl = realloc(g->label, (g->ntab + 1) * sizeof *nl);
		if (!t || !nl)
			bp_fatal_nomem();
		g->tab = t;
		g->label = nl;
		bp_table_init(&g->tab[g->ntab]);
		st = bp_table_read(&g->tab[g->ntab], r, cols, p->cols.n + 1);
		bp_nomem_or_die(st);
		if (st != BP_OK)
			bp_reader_die(r);
		if (cy)
			snprintf(lab, sizeof lab, "cycle %.40s", cy);
		else
			snprintf(lab, sizeof lab, "trial %ld",
			         bp_reader_trial_or_die(r, 0));
		if (!(g->label[g->ntab] = strdup(lab)))
			bp_fatal_nomem();
		table_events(bp_reader_meta(r), &g->ev);
		g->ntab++;
	} while (bp_reader_another_table_or_die(r, 0));
	bp_reader_close(r);
	free(cols);
}

/* --normative: the reference file's abscissa and, for each plotted
 * column C, C.mean and C.sd (a column it lacks has no band: warned). */
static void read_normative(const struct cmdline *c, struct plot *p)
{
	struct bp_reader *r = bp_reader_open_or_die(c->normative, 0);
	struct normative *nm = calloc(1, sizeof *nm);
	size_t k, n = 0, nc = p->cols.n, *cols = malloc((2 * nc + 1) *
	                                                 sizeof *cols);
	const char *v;
	char name[1100];
	long x;
	int st;
	if (!nm || !cols || !(nm->has = calloc(nc + 1, 1)))
		bp_fatal_nomem();
	nm->name = c->normative;
	bp_reader_next_table_or_die(r);
	if ((x = bp_reader_find(r, p->xname)) < 0)
		bp_fatal_at(bp_reader_name(r), bp_reader_header_line(r), "the "
		            "abscissa '%s' is not a column of the normative file",
		            p->xname);
	cols[n++] = (size_t)x;
	for (k = 0; k < nc; k++) {
		long m, sd;
		snprintf(name, sizeof name, "%s.mean", p->cols.v[k]);
		m = bp_reader_find(r, name);
		snprintf(name, sizeof name, "%s.sd", p->cols.v[k]);
		sd = bp_reader_find(r, name);
		if (m < 0 || sd < 0) {
			bp_warn_at(bp_reader_name(r), bp_reader_header_line(r), "no "
			           "'%s.mean' and '%s.sd': no normative band for '%s'",
			           p->cols.v[k], p->cols.v[k], p->cols.v[k]);
			continue;
		}
		nm->has[k] = 1;
		cols[n++] = (size_t)m;
		cols[n++] = (size_t)sd;
	}
	if ((v = bp_meta_get(bp_reader_meta(r), "normative.n")))
		snprintf(nm->n, sizeof nm->n, "%.60s", v);
	bp_table_init(&nm->t);
	st = bp_table_read(&nm->t, r, cols, n);
	bp_nomem_or_die(st);
	if (st != BP_OK)
		bp_reader_die(r);
	bp_reader_close(r);
	free(cols);
	p->norm = nm;
}

/* --mean-out: the group's mean and SD (divisor n - 1) per row and
 * column, as a 'normative' stream. */
static void write_mean(const struct cmdline *c, const struct plot *p,
                       const char *prov)
{
	const struct group *G = &p->g[0];
	struct bp_strv names = BP_STRV_INIT;
	struct bp_meta meta;
	struct bp_writer *w;
	size_t i, k, t, nc = p->cols.n;
	double *row = malloc((2 * nc + 1) * sizeof *row);
	char name[1100];
	if (!row)
		bp_fatal_nomem();
	bp_nomem_or_die(bp_strv_push(&names, p->xname));
	for (k = 0; k < nc; k++) {
		snprintf(name, sizeof name, "%s.mean", p->cols.v[k]);
		bp_nomem_or_die(bp_strv_push(&names, name));
		snprintf(name, sizeof name, "%s.sd", p->cols.v[k]);
		bp_nomem_or_die(bp_strv_push(&names, name));
	}
	bp_meta_init(&meta);
	bp_meta_add(&meta, "source", G->name);
	bp_meta_setf(&meta, "normative.n", "%zu", G->ntab);
	bp_meta_set(&meta, "normative.sd", "n - 1 (the sample standard "
	            "deviation over the tables, row by row)");
	bp_meta_add(&meta, "provenance", prov);
	w = bp_writer_open_or_die(c->mean_out);
	bp_writer_begin(w, "normative", &meta, names.n,
	                (const char *const *)names.v);
	for (i = 0; i < G->tab[0].nrows; i++) {
		row[0] = G->tab[0].v[i * G->tab[0].ncols];
		for (k = 0; k < nc; k++) {
			struct bp_acc a;
			bp_acc_init(&a);
			for (t = 0; t < G->ntab; t++)
				bp_acc_add(&a, G->tab[t].v[i * G->tab[t].ncols + k + 1]);
			row[1 + 2 * k] = bp_acc_mean(&a);
			row[2 + 2 * k] = bp_acc_sd(&a);
		}
		bp_writer_row(w, row, 2 * nc + 1);
	}
	bp_writer_end(w);
	bp_writer_close_or_die(w);
	bp_meta_free(&meta);
	bp_strv_free(&names);
	free(row);
}

/* ---- the script --------------------------------------------------------- */

static const char *const palette[] = {"#1f77b4", "#d62728", "#2ca02c",
                                      "#ff7f0e", "#9467bd", "#8c564b",
                                      "#e377c2", "#7f7f7f", "#bcbd22",
                                      "#17becf"};
#define NPAL (sizeof palette / sizeof palette[0])

/*
 * s as a gnuplot string that gnuplot expands in no way: single-quoted
 * pieces, in which it substitutes neither backquotes (shell commands)
 * nor '@' (macros) nor backslashes.  A quote is the constant "'" between
 * two pieces ('it'."'".'s': gnuplot's '' escape is not safe, its scanner
 * taking '''' for the end of a string), a newline the constant "\n" (a
 * title of two lines), any other control character '?'.  The terminals
 * are noenhanced, so ^ _ @ & { } are drawn as they are.
 */
static void gp_string(FILE *f, const char *s)
{
	fputc('\'', f);
	for (; *s; s++) {
		unsigned char ch = (unsigned char)*s;
		if (ch == '\'')
			fputs("'.\"'\".'", f);
		else if (ch == '\n')
			fputs("'.\"\\n\".'", f);
		else if (ch < 32 || ch == 127)
			fputc('?', f);
		else
			fputc(ch, f);
	}
	fputc('\'', f);
}

/* The unit of a column, from its name: kinematics components, marker
 * coordinates, and the angle, force, moment and power "points" of
 * Plug-in Gait files. */
static const char *unit_of(const char *kind, const char *name)
{
	static const char *const deg[] = {"flexion", "abduction", "internal",
	                                  NULL};
	static const char *const mm[] = {"anterior", "proximal", "medial", NULL};
	size_t i, n = strlen(name);
	for (i = 0; deg[i]; i++)
		if (strcmp(name, deg[i]) == 0)
			return "deg";
	for (i = 0; mm[i]; i++)
		if (strcmp(name, mm[i]) == 0)
			return "mm";
	if (strstr(name, "Angle"))
		return "deg";
	if (strstr(name, "Moment"))
		return "N mm";
	if (strstr(name, "Force") || strstr(name, "GRF"))
		return "N";
	if (strstr(name, "Power"))
		return "W";
	if (strcmp(kind, "markers") == 0 && n > 2 && name[n - 2] == '.' &&
	    (name[n - 1] == 'x' || name[n - 1] == 'y' || name[n - 1] == 'z'))
		return "mm";
	if (strcmp(kind, "pose") == 0 && n > 3 &&
	    (strcmp(name + n - 3, ".ox") == 0 || strcmp(name + n - 3, ".oy") == 0 ||
	     strcmp(name + n - 3, ".oz") == 0))
		return "mm";
	return NULL;
}

static void ylabel(const struct cmdline *c, const struct plot *p,
                   const struct panel *pn, FILE *f)
{
	char buf[1024];
	size_t k, len = 0;
	const char *u = NULL;
	int same = 1;
	if (c->ylabel) {
		fputs("set ylabel ", f);
		gp_string(f, c->ylabel);
		fputc('\n', f);
		return;
	}
	buf[0] = '\0';
	for (k = 0; k < pn->n; k++) {
		const char *name = p->cols.v[pn->first + k], *uk;
		uk = unit_of(p->kind, name);
		if (k == 0)
			u = uk;
		else if (!u || !uk || strcmp(u, uk))
			same = 0;
		if (len < sizeof buf - 200)
			len += (size_t)snprintf(buf + len, sizeof buf - len, "%s%s",
			                        k ? ", " : "", name);
	}
	if (same && u && len < sizeof buf - 20)
		snprintf(buf + len, sizeof buf - len, " (%s)", u);
	fputs("set ylabel ", f);
	gp_string(f, buf);
	fputc('\n', f);
}

static const char *xlabel_of(const char *x)
{
	if (strcmp(x, "percent") == 0)
		return "gait cycle (%)";
	if (strcmp(x, "time") == 0)
		return "time (s)";
	return x;
}

static void put_num(FILE *f, double v)
{
	char b[BP_NUM_BUFSIZE + 1];
	bp_num_format_z(b, v);
	fputs(b, f);
}

/* The data blocks: curves, $G<g>: x and every column, the tables as
 * blocks for 'index'; means, $M<g>: x, then per column mean, mean - K SD,
 * mean + K SD. */
static void data_blocks(const struct cmdline *c, const struct plot *p, FILE *f)
{
	size_t g, t, i, k, nc = p->cols.n;
	if (p->norm) {
		/* $N: x, then per column mean - K SD, mean + K SD */
		const struct bp_table *T = &p->norm->t;
		fputs("$N << EOD\n", f);
		for (i = 0; i < T->nrows; i++) {
			const double *v = T->v + i * T->ncols;
			size_t j = 1;
			put_num(f, v[0]);
			for (k = 0; k < nc; k++) {
				double m = NAN, s = NAN;
				if (p->norm->has[k]) {
					m = v[j];
					s = v[j + 1];
					j += 2;
				}
				fputc('\t', f);
				put_num(f, m - c->sdk * s);
				fputc('\t', f);
				put_num(f, m + c->sdk * s);
			}
			fputc('\n', f);
		}
		fputs("EOD\n", f);
	}
	for (g = 0; g < p->ng; g++) {
		const struct group *G = &p->g[g];
		if (!c->mean) {
			fprintf(f, "$G%zu << EOD\n", g);
			for (t = 0; t < G->ntab; t++) {
				const struct bp_table *T = &G->tab[t];
				if (t)
					fputs("\n\n", f);
				for (i = 0; i < T->nrows; i++) {
					for (k = 0; k < nc + 1; k++) {
						if (k)
							fputc('\t', f);
						put_num(f, T->v[i * T->ncols + k]);
					}
					fputc('\n', f);
				}
			}
			fputs("EOD\n", f);
			continue;
		}
		fprintf(f, "$M%zu << EOD\n", g);
		for (i = 0; i < G->tab[0].nrows; i++) {
			put_num(f, G->tab[0].v[i * G->tab[0].ncols]);
			for (k = 0; k < nc; k++) {
				struct bp_acc a;
				double m, s;
				bp_acc_init(&a);
				for (t = 0; t < G->ntab; t++)
					bp_acc_add(&a, G->tab[t].v[i * G->tab[t].ncols + k + 1]);
				m = bp_acc_mean(&a);
				s = bp_acc_sd(&a);
				fputc('\t', f);
				put_num(f, m);
				fputc('\t', f);
				put_num(f, isnan(s) ? NAN : m - c->sdk * s);
				fputc('\t', f);
				put_num(f, isnan(s) ? NAN : m + c->sdk * s);
			}
			fputc('\n', f);
		}
		fputs("EOD\n", f);
	}
}

/* Every panel has something to draw: a row with a finite abscissa and a
 * finite value of one of its columns, in one of the tables (else gnuplot
 * fails with a message about its ranges). */
static void check_drawable(const struct plot *p)
{
	size_t i, g, t, k, row;
	for (i = 0; i < p->npan; i++) {
		const struct panel *pn = &p->pan[i];
		int any = 0;
		for (g = 0; g < p->ng && !any; g++)
			for (t = 0; t < p->g[g].ntab && !any; t++) {
				const struct bp_table *T = &p->g[g].tab[t];
				for (row = 0; row < T->nrows && !any; row++) {
					const double *v = T->v + row * T->ncols;
					for (k = 0; k < pn->n && !any; k++)
						any = isfinite(v[0]) &&
						      isfinite(v[pn->first + k + 1]);
				}
			}
		if (!any)
			bp_fatal("%s%snothing to draw in the panel of '%s'%s: no row "
			         "of %s has a finite '%s' and a finite value there",
			         p->ng == 1 ? p->g[0].name : "", p->ng == 1 ? ": " : "",
			         p->cols.v[pn->first], pn->n > 1 ? " and others" : "",
			         p->ng > 1 ? "any input" : p->g[0].ntab == 1 ?
			         "the table" : "any table", p->xname);
	}
}

/* Tables of a mean must be alike: as many rows, the same abscissae. */
static void check_mean(const struct plot *p)
{
	size_t g, t, i;
	for (g = 0; g < p->ng; g++) {
		const struct group *G = &p->g[g];
		const struct bp_table *A = &G->tab[0];
		for (t = 1; t < G->ntab; t++) {
			const struct bp_table *B = &G->tab[t];
			if (B->nrows != A->nrows)
				bp_fatal("%s: --mean: table %zu has %zu rows, table 0 %zu: "
				         "the mean needs tables of equal length (gait "
				         "cycles from gaitcycles)", G->name, t, B->nrows,
				         A->nrows);
			for (i = 0; i < A->nrows; i++) {
				double a = A->v[i * A->ncols], b = B->v[i * B->ncols];
				if (!(fabs(a - b) <= 1e-6 * fmax(1, fabs(a))))
					bp_fatal("%s: --mean: table %zu's abscissa %s is %g at "
					         "row %zu, table 0's %g: the tables must share "
					         "it", G->name, t, p->xname, b, i + 1, a);
			}
		}
	}
}

/* The colour of group g, column k of the panel, table t. */
static const char *colour(const struct cmdline *c, const struct plot *p,
                          const struct panel *pn, size_t g, size_t k, size_t t)
{
	if (p->ng > 1)
		return palette[g % NPAL];
	if (pn->n > 1 || c->mean)
		return palette[k % NPAL];
	return palette[t % NPAL];
}

/* The legend entries a panel would have. */
static size_t nentries(const struct cmdline *c, const struct plot *p,
                       const struct panel *pn)
{
	size_t g, n = 0;
	if (c->mean || p->ng > 1)
		return p->ng * pn->n;
	for (g = 0; g < p->ng; g++)
		n += p->g[g].ntab;
	return pn->n > 1 ? pn->n : n;
}

static void plot_panel(const struct cmdline *c, const struct plot *p,
                       const struct panel *pn, int keyed, FILE *f)
{
	size_t g, k, t, n = 0;
	fputs("plot ", f);
	/* The reference band first: behind the curves. */
	for (k = 0; p->norm && k < pn->n; k++) {
		size_t col = pn->first + k;
		char title[600];
		if (!p->norm->has[col])
			continue;
		snprintf(title, sizeof title, "%s%s%s%s", p->norm->name,
		         p->norm->n[0] ? " (n = " : "", p->norm->n,
		         p->norm->n[0] ? ")" : "");
		fprintf(f, "%s$N using 1:%zu:%zu with filledcurves fc rgb "
		        "\"#b0b0b0\" fs transparent solid 0.35 noborder title ",
		        n++ ? ", \\\n  " : "", 2 + 2 * col, 3 + 2 * col);
		gp_string(f, keyed && k == 0 ? title : "");
	}
	for (g = 0; g < p->ng; g++) {
		const struct group *G = &p->g[g];
		for (k = 0; k < pn->n; k++) {
			size_t col = pn->first + k;
			const char *name = p->cols.v[col];
			char title[512];
			if (c->mean) {
				const char *rgb = colour(c, p, pn, g, k, 0);
				if (p->ng > 1 && pn->n > 1)
					snprintf(title, sizeof title, "%s %s (n = %zu)", G->name,
					         name, G->ntab);
				else if (p->ng > 1)
					snprintf(title, sizeof title, "%s (n = %zu)", G->name,
					         G->ntab);
				else
					snprintf(title, sizeof title, "%s (n = %zu)", name,
					         G->ntab);
				fprintf(f, "%s", n++ ? ", \\\n  " : "");
				/* No band below two tables: the SD is undefined. */
				if (G->ntab > 1)
					fprintf(f, "$M%zu using 1:%zu:%zu with filledcurves fc "
					        "rgb \"%s\" fs transparent solid 0.22 noborder "
					        "notitle, \\\n  ", g, 3 + 3 * col, 4 + 3 * col, rgb);
				fprintf(f, "$M%zu using 1:%zu with lines lw 2 lc rgb \"%s\" "
				        "title ", g, 2 + 3 * col, rgb);
				gp_string(f, keyed ? title : "");
				continue;
			}
			for (t = 0; t < G->ntab; t++) {
				const char *rgb = colour(c, p, pn, g, k, t);
				const char *tt = "";
				if (keyed && p->ng > 1 && t == 0)
					tt = pn->n > 1 ? (snprintf(title, sizeof title, "%s %s",
					                           G->name, name), title)
					               : G->name;
				else if (keyed && p->ng == 1 && pn->n > 1 && t == 0)
					tt = name;
				else if (keyed && p->ng == 1 && pn->n == 1)
					tt = G->label[t];
				fprintf(f, "%s$G%zu index %zu using 1:%zu with lines lw %s lc "
				        "rgb \"%s\" title ", n++ ? ", \\\n  " : "", g, t,
				        col + 2, G->ntab > 20 ? "0.8" : "1.5", rgb);
				gp_string(f, tt);
			}
		}
	}
	fputc('\n', f);
}

/* The event lines: set arrow and label at each mean percent (a key that
 * an earlier group has is not labelled again: the lines lie close). */
static void event_lines(const struct plot *p, FILE *f)
{
	size_t g, k, h;
	int id = 1;
	for (g = 0; g < p->ng; g++) {
		const struct evsum *e = &p->g[g].ev;
		for (k = 0; k < e->keys.n; k++) {
			double x = e->sum[k] / (double)e->cnt[k];
			int seen = 0;
			for (h = 0; h < g; h++)
				seen |= bp_strv_find(&p->g[h].ev.keys, e->keys.v[k]) >= 0;
			fprintf(f, "set arrow %d from %.6g, graph 0 to %.6g, graph 1 "
			        "nohead dt 2 lw 1.2 lc rgb \"%s\"\n", id, x, x,
			        p->ng > 1 ? palette[g % NPAL] : "#555555");
			if (!seen) {
				fprintf(f, "set label %d ", id);
				gp_string(f, e->keys.v[k]);
				fprintf(f, " at %.6g, graph 0.03 rotate by 90 left offset "
				        "-0.6,0 font \",8\" tc rgb \"#555555\"\n", x);
			}
			id++;
		}
	}
}

/* The panels' layout and the figure's size: the options', else at most
 * three panels a row, 300 pixels a panel (700 for one column). */
static void layout_or_die(struct cmdline *c, const struct plot *p)
{
	if (!c->rows) {
		c->cols = p->npan < 3 ? (long)p->npan : 3;
		c->rows = ((long)p->npan + c->cols - 1) / c->cols;
	}
	if (!c->width) {
		c->width = c->cols == 1 ? 700 : 300 * c->cols + 60;
		c->height = 300 * c->rows + 60;
	}
	if ((size_t)(c->rows * c->cols) < p->npan)
		bp_fatal_usage("--layout %ldx%ld holds %ld panels, there are %zu",
		               c->rows, c->cols, c->rows * c->cols, p->npan);
}

/* The script: the figure to standard output, or (fig not NULL) to the
 * file fig, for a script that runs elsewhere. */
static void script(const struct cmdline *c, const struct plot *p,
                   const char *fig, FILE *f)
{
	long rows = c->rows, cols = c->cols, w = c->width, h = c->height;
	size_t i, ntab = 0;
	int keyed = 0;
	char title[1024];
	for (i = 0; i < p->ng; i++)
		ntab += p->g[i].ntab;
	fputs("# bpplot: a gnuplot script with its data (run: gnuplot FILE)\n", f);
	if (strcmp(c->terminal, "png") == 0)
		fprintf(f, "set terminal pngcairo noenhanced size %ld,%ld font "
		        "\"Sans,10\"\n", w, h);
	else
		fprintf(f, "set terminal svg noenhanced size %ld,%ld font \"Sans,10\" "
		        "background rgb \"white\"\n", w, h);
	fputs("set output", f);
	if (fig) {
		fputc(' ', f);
		gp_string(f, fig);
	}
	fputc('\n', f);
	fputs("set datafile separator \"\\t\"\n"
	      "set datafile missing \"NaN\"\n"
	      "set grid lc rgb \"#dddddd\" lw 1\nset border 3 lc rgb \"#444444\"\n"
	      "set tics nomirror\nset key top left Left reverse samplen 2 "
	      "font \",9\" noopaque\n", f);
	if (strcmp(p->xname, "percent") == 0)
		fputs("set xrange [0:100]\nset xtics 0,20,100\n", f);
	else
		fputs("set autoscale xfix\n", f);
	data_blocks(c, p, f);
	if (c->title)
		snprintf(title, sizeof title, "%s", c->title);
	else {
		size_t len = 0;
		for (i = 0; i < p->ng && len < 600; i++)
			len += (size_t)snprintf(title + len, sizeof title - len, "%s%s",
			                        i ? ", " : "", p->g[i].name);
		snprintf(title + len, sizeof title - len, ": %zu table%s%s", ntab,
		         ntab == 1 ? "" : "s", c->mean ? ", mean \xc2\xb1 " : "");
		if (c->mean) {
			len = strlen(title);
			snprintf(title + len, sizeof title - len, "%g SD", c->sdk);
		}
	}
	fprintf(f, "set multiplot layout %ld,%ld title ", rows, cols);
	gp_string(f, title);
	fputs(" font \",12\"\n", f);
	fputs("set xlabel ", f);
	gp_string(f, c->xlabel ? c->xlabel : xlabel_of(p->xname));
	fputc('\n', f);
	if (c->events && strcmp(p->xname, "percent") == 0)
		event_lines(p, f);
	for (i = 0; i < p->npan; i++) {
		const struct panel *pn = &p->pan[i];
		/* A legend in the first panel (groups, tables), and in every
		 * panel of several columns; only when readable. */
		keyed = (i == 0 || pn->n > 1) && nentries(c, p, pn) <= 12 &&
		        (c->mean || p->ng > 1 || pn->n > 1 || ntab > 1 || p->norm);
		fputs(keyed ? "set key\n" : "unset key\n", f);
		ylabel(c, p, pn, f);
		plot_panel(c, p, pn, keyed, f);
	}
	fputs("unset multiplot\nset output\n", f);
}

/* Is the command gp (a path, or a name looked up in PATH) there to run? */
static int found(const char *gp)
{
	const char *path = getenv("PATH"), *p;
	char buf[4200];
	if (strchr(gp, '/'))
		return access(gp, X_OK) == 0;
	for (p = path ? path : "/usr/bin:/bin"; ; ) {
		size_t n = strcspn(p, ":");
		snprintf(buf, sizeof buf, "%.*s/%s", (int)(n ? n : 1), n ? p : ".",
		         gp);
		if (access(buf, X_OK) == 0)
			return 1;
		if (!p[n])
			return 0;
		p += n + 1;
	}
}

/* gnuplot's messages (file f, rewound): after a failure, each line as
 * part of the error; after a success, as warnings. */
static void relay(FILE *f, int failed)
{
	char line[1024];
	rewind(f);
	while (fgets(line, sizeof line, f)) {
		size_t n = strlen(line);
		const char *s = line;
		while (n && (line[n - 1] == '\n' || line[n - 1] == '\r'))
			line[--n] = '\0';
		while (*s == ' ')
			s++;
		if (strncmp(s, "\"/dev/fd/0\" ", 12) == 0)
			s += 12;   /* the script's name: "line N: ..." */
		if (!*s || strncmp(s, "gnuplot>", 8) == 0 || *s == '^')
			continue;
		if (failed)
			fprintf(stderr, "%s: gnuplot: %s\n", bp_progname(), s);
		else
			bp_warn("gnuplot: %s", s);
	}
}

/* A temporary file, or the fatal error that says why not. */
static FILE *temporary_or_die(void)
{
	FILE *f = tmpfile();
	if (!f)
		bp_fatal("cannot create a temporary file: %s", strerror(errno));
	return f;
}

/* The figure gnuplot wrote: its bytes in a temporary file, their number,
 * the first 8 and the last 16 of them. */
struct figure {
	FILE *f;
	size_t n;
	unsigned char head[8], tail[16];
};

/* Read gnuplot's standard output (fd) to its end into fig. */
static void spool_figure(int fd, struct figure *fig)
{
	static unsigned char buf[65536];
	fig->f = temporary_or_die();
	fig->n = 0;
	for (;;) {
		ssize_t k = read(fd, buf, sizeof buf);
		size_t m;
		if (k < 0 && errno == EINTR)
			continue;
		if (k < 0)
			bp_fatal("reading gnuplot's figure: %s", strerror(errno));
		if (k == 0)
			break;
		m = (size_t)k;
		if (fig->n < sizeof fig->head)
			memcpy(fig->head + fig->n, buf, m < sizeof fig->head - fig->n ?
			       m : sizeof fig->head - fig->n);
		if (m >= sizeof fig->tail) {
			memcpy(fig->tail, buf + m - sizeof fig->tail, sizeof fig->tail);
		} else {
			memmove(fig->tail, fig->tail + m, sizeof fig->tail - m);
			memcpy(fig->tail + sizeof fig->tail - m, buf, m);
		}
		if (fwrite(buf, 1, m, fig->f) != m)
			bp_fatal("a temporary file: write error: %s", strerror(errno));
		fig->n += m;
	}
	if (fflush(fig->f) != 0 || ferror(fig->f))
		bp_fatal("a temporary file: write error: %s", strerror(errno));
	rewind(fig->f);
}

/* Is fig a whole PNG (its signature, then its IEND chunk last) or SVG
 * file (an XML or svg start, then </svg> last)? */
static int figure_complete(const struct figure *fig, const char *terminal)
{
	static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n',
	                                     0x1a, '\n'};
	static const unsigned char iend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D',
	                                       0xae, 0x42, 0x60, 0x82};
	size_t t = sizeof fig->tail;
	if (strcmp(terminal, "png") == 0)
		return fig->n >= sizeof sig + sizeof iend &&
		       memcmp(fig->head, sig, sizeof sig) == 0 &&
		       memcmp(fig->tail + t - sizeof iend, iend, sizeof iend) == 0;
	while (t > 0 && (fig->tail[t - 1] == '\n' || fig->tail[t - 1] == ' ' ||
	                 fig->tail[t - 1] == '\r' || fig->tail[t - 1] == '\t'))
		t--;
	return fig->n >= sizeof fig->tail &&
	       (memcmp(fig->head, "<?xml", 5) == 0 ||
	        memcmp(fig->head, "<svg", 4) == 0) &&
	       t >= 6 && memcmp(fig->tail + t - 6, "</svg>", 6) == 0;
}

/*
 * Run gnuplot on the script and keep the figure it writes.  gnuplot runs
 * without a shell: its standard input is the script (a temporary file),
 * its standard output a pipe read into fig, its messages another
 * temporary file that follows ours.  A missing gnuplot is an error that
 * says what to do; so are a failing one and a figure that is not whole
 * (gnuplot's terminals do not report their own write errors).  Nothing
 * is written to the output here.
 */
static void run_gnuplot(const struct cmdline *c, const struct plot *p,
                        struct figure *fig)
{
	const char *gp = getenv("BP_GNUPLOT");
	const char *name = strcmp(c->output, "-") ? c->output : "<stdout>";
	FILE *sf, *ef;
	int pfd[2], st;
	pid_t pid;
	if (!gp || !*gp)
		gp = "gnuplot";
	if (strlen(gp) > 4000)
		bp_fatal("BP_GNUPLOT: not a usable command name");
	if (!found(gp))
		bp_fatal("%s not found: install gnuplot (Debian: gnuplot-nox), or "
		         "write the script with --script", gp);
	sf = temporary_or_die();
	script(c, p, NULL, sf);
	if (fflush(sf) != 0 || ferror(sf))
		bp_fatal("a temporary file: write error: %s", strerror(errno));
	rewind(sf);
	ef = temporary_or_die();
	if (pipe(pfd) != 0)
		bp_fatal("cannot run %s: %s", gp, strerror(errno));
	fflush(NULL);
	pid = fork();
	if (pid < 0)
		bp_fatal("cannot run %s: %s", gp, strerror(errno));
	if (pid == 0) {
		/* The script as gnuplot's file operand, /dev/fd/0, where the
		 * system has it: gnuplot reads its standard input a byte at a
		 * time, a file through stdio (a script of 1.8 MB: 0.8 s rather
		 * than 2 s). */
		char *av[3];
		/* (through descriptors above 2 first: with a standard stream
		 * closed, a source may be one of 0, 1 and 2 itself) */
		int in = fcntl(fileno(sf), F_DUPFD, 3);
		int out = fcntl(pfd[1], F_DUPFD, 3);
		int err = fcntl(fileno(ef), F_DUPFD, 3);
		if (in < 0 || out < 0 || err < 0 || dup2(in, STDIN_FILENO) < 0 ||
		    dup2(out, STDOUT_FILENO) < 0 || dup2(err, STDERR_FILENO) < 0)
			_exit(127);
		/* gnuplot keeps only its three standard streams */
		close(in);
		close(out);
		close(err);
		if (pfd[0] > 2)
			close(pfd[0]);
		if (pfd[1] > 2)
			close(pfd[1]);
		if (fileno(sf) > 2)
			close(fileno(sf));
		if (fileno(ef) > 2)
			close(fileno(ef));
		av[0] = (char *)gp;
		av[1] = access("/dev/fd/0", R_OK) == 0 ? (char *)"/dev/fd/0" : NULL;
		av[2] = NULL;
		execvp(gp, av);
		dprintf(STDERR_FILENO, "cannot run %s: %s\n", gp, strerror(errno));
		_exit(127);
	}
	close(pfd[1]);
	spool_figure(pfd[0], fig);
	close(pfd[0]);
	fclose(sf);
	while (waitpid(pid, &st, 0) < 0)
		if (errno != EINTR)
			bp_fatal("%s: %s", gp, strerror(errno));
	if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
		int said = fseek(ef, 0, SEEK_END) == 0 && ftell(ef) > 0;
		char how[64];
		if (WIFSIGNALED(st))
			snprintf(how, sizeof how, "was killed by signal %d",
			         WTERMSIG(st));
		else
			snprintf(how, sizeof how, "failed (status %d)",
			         WEXITSTATUS(st));
		fprintf(stderr, "%s: %s %s on the script (write it with --script "
		        "to see it)%s\n", bp_progname(), gp, how,
		        said ? "; it says:" : "");
		relay(ef, 1);
		bp_fatal_exit(BP_EXIT_FAILURE);
	}
	relay(ef, 0);
	fclose(ef);
	if (fig->n == 0)
		bp_fatal("%s: gnuplot wrote no figure", name);
	if (!figure_complete(fig, c->terminal))
		bp_fatal("%s: gnuplot's %s figure (%zu bytes) is not whole", name,
		         c->terminal, fig->n);
}

/* Write the figure to the output, through the one output path (which
 * refuses an output that is an input, and writes through a device or a
 * symbolic link); a write error is fatal. */
static void write_figure(const char *path, struct figure *fig)
{
	static char buf[65536];
	FILE *out = bp_output_open_or_die(path);
	size_t k;
	while ((k = fread(buf, 1, sizeof buf, fig->f)) > 0)
		if (fwrite(buf, 1, k, out) != k) {
			/* the reason now: closing again would not give it */
			int e = errno;
			if (out == stdout)
				bp_cli_close_stdout();
			else
				fclose(out);
			bp_fatal("write error: %s", strerror(e));
		}
	if (ferror(fig->f))
		bp_fatal("a temporary file: read error: %s", strerror(errno));
	bp_output_close_or_die(out);
	fclose(fig->f);
}

int main(int argc, char **argv)
{
	struct cmdline c;
	struct plot p;
	size_t g, t;
	int i, n;

	bp_cli_init(argv[0]);
	parse_args(&c, argc, argv);
	memset(&p, 0, sizeof p);
	bp_strv_init(&p.cols);
	n = c.ninputs ? c.ninputs : 1;
	p.g = calloc((size_t)n, sizeof *p.g);
	if (!p.g)
		bp_fatal_nomem();
	p.ng = (size_t)n;
	for (i = 0; i < n; i++) {
		const char *path = c.ninputs ? c.inputs[i] : NULL;
		struct group *G = &p.g[i];
		bp_strv_init(&G->ev.keys);
		G->name = c.legend.n ? c.legend.v[i] :
		          path && strcmp(path, "-") ? path : "<stdin>";
		read_group(&c, &p, path, G);
	}
	check_drawable(&p);
	if (c.mean)
		check_mean(&p);
	if (c.normative)
		read_normative(&c, &p);
	if (c.mean_out) {
		char *prov = bp_cli_provenance_or_die(argc, argv);
		write_mean(&c, &p, prov);
		free(prov);
	}
	if (!c.output)
		goto done;
	layout_or_die(&c, &p);
	if (c.script) {
		FILE *f = bp_output_open_or_die(c.script);
		script(&c, &p, strcmp(c.output, "-") ? c.output : NULL, f);
		bp_output_close_or_die(f);
	} else {
		struct figure fig;
		/* refused before gnuplot runs; opened once it has succeeded */
		bp_output_check_or_die(c.output);
		run_gnuplot(&c, &p, &fig);
		write_figure(c.output, &fig);
	}
done:
	if (p.norm) {
		bp_table_free(&p.norm->t);
		free(p.norm->has);
		free(p.norm);
	}
	for (g = 0; g < p.ng; g++) {
		for (t = 0; t < p.g[g].ntab; t++) {
			bp_table_free(&p.g[g].tab[t]);
			free(p.g[g].label[t]);
		}
		free(p.g[g].tab);
		free(p.g[g].label);
		bp_strv_free(&p.g[g].ev.keys);
		free(p.g[g].ev.sum);
		free(p.g[g].ev.cnt);
	}
	free(p.g);
	free(p.pan);
	free(p.xname);
	bp_strv_free(&p.cols);
	bp_strv_free(&c.legend);
	return BP_EXIT_OK;
}
