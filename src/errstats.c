/*
 * errstats - errors of an estimated stream against the nominal one, frame
 * by frame, as a stats stream (or the paper's "mean (SD)" table); and the
 * exact merge of stats computed in separate runs.  See errstats(1).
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
"Usage: errstats [OPTION]... --nominal=NOMINAL [ESTIMATED]\n"
"       errstats [OPTION]... --merge STATS...\n"
"       errstats [OPTION]... --realisations [FILE]...\n"
"Compare an estimated stream (ESTIMATED or standard input) with the nominal\n"
"one frame by frame (rows matched on 'frame') and write a stats stream: for\n"
"every component C the error estimated - nominal as C.mean, C.sd (divisor\n"
"n - 1), C.rms and C.maxabs, per trial (table) and pooled over trials with\n"
"95 %% intervals across trials.\n"
"\n"
"  -r, --nominal=FILE    the nominal stream (one table, or one per trial)\n"
"  -m, --merge           operands are stats streams: pool their trials\n"
"  -R, --realisations    summarise stats streams (or values tables) over the\n"
"                        realisations of their trials: per label and\n"
"                        quantity the mean with its interval, SDs between\n"
"                        and within, quantiles, shares\n"
"      --reference=NAME  --realisations: ratios to the label DIR/NAME of\n"
"                        each label DIR/ROW, paired on the realisations\n"
"      --group=NAME=LIST  --realisations: a quantity NAME.rms, the RMS of\n"
"                        the components of LIST (repeatable)\n"
"      --each            --realisations: the realisations' values, a\n"
"                        values table, instead of their summary\n"
"  -l, --label=TEXT      the row label [metadata 'label', or 'estimate']\n"
"  -c, --columns=LIST    components to compare [kinematics: flexion,\n"
"                        abduction,internal,anterior,proximal,medial;\n"
"                        other kinds: every shared column but frame, time]\n"
"  -a, --angles=LIST     components whose errors wrap into [-180, 180)\n"
"                        [kinematics: flexion,abduction,internal; else none]\n"
"  -s, --summary         pooled rows only (no per-trial rows)\n"
"  -t, --table           the paper's layout, 'mean (SD)' per component, as\n"
"                        text for people instead of a stream\n"
"  -d, --digits=N        decimals in --table [1]\n"
BP_HELP_OUTPUT("")
BP_HELP_QUIET("", "warnings")
BP_HELP_END("")
"\n"
"See errstats(1) for the exact meaning of every column.\n");
	exit(BP_EXIT_OK);
}

static const char *const kin_cols[6] = {"flexion",  "abduction", "internal",
                                        "anterior", "proximal",  "medial"};
static const char *const stat_names[4] = {"mean", "sd", "rms", "maxabs"};
static const char *const ci_names[4] = {"mean.lo", "mean.hi", "sd.lo",
                                        "sd.hi"};
/* Per component and trial: mean, sd, rms, maxabs, then mae (mean absolute
 * error, written after the intervals). */
#define NSTAT 5

struct cmdline {
	const char *nominal;
	int merge, summary, table, digits;
	int realisations, each;
	const char *reference;
	struct bp_strv groups;      /* NAME=LIST, as given */
	const char *label, *columns, *angles, *output;
	char **operands;
	int noperands;
};

/* The trial numbers pooled under one label (open addressing on the
 * number's bits): a trial counted twice would shrink the intervals. */
struct trialset {
	double *v;
	unsigned char *used;
	size_t n, cap;
};

/* Pooling over trials: one accumulator per label. */
struct pool {
	char *label;
	size_t ncomp;
	unsigned long trials, frames, skipped;
	/* trials with a realisation number and without: a pool of the former
	 * has its intervals over the realisations (state.rs) */
	unsigned long tagged, untagged;
	struct bp_acc *means, *sds, *maes;  /* per component, over trials */
	/* per component: sum n rms^2 over the trials whose rms is a number
	 * (also divided by rmsmax^2, for when the plain sum overflows), the
	 * frames of those trials, the largest rms, and the largest |error| */
	double *sumsq, *sumsqs, *rmsmax, *maxabs;
	unsigned long *rmsframes;
	struct trialset seen;
};

struct state {
	const struct cmdline *c;
	struct bp_writer *w;
	struct bp_strv comp;         /* component names */
	int comp_set;                /* comp has been decided */
	int header_done;
	struct bp_meta meta;
	struct pool *pools;
	size_t npools;
	/* per label and realisation, per component: the trials' mean, sd and
	 * mae (quantities 3 k, 3 k + 1, 3 k + 2) */
	struct bp_rsum *rs;
	char *prov;
	/* The estimated stream failed after complete trials: they are
	 * written, then its error is reported (exit 1). */
	struct bp_reader *failed;
	unsigned long ncomplete;
};

static void parse_args(struct cmdline *c, int argc, char **argv)
{
	static const struct option longopts[] = {
		{"nominal", required_argument, NULL, 'r'},
		{"merge", no_argument, NULL, 'm'},
		{"label", required_argument, NULL, 'l'},
		{"columns", required_argument, NULL, 'c'},
		{"angles", required_argument, NULL, 'a'},
		{"summary", no_argument, NULL, 's'},
		{"table", no_argument, NULL, 't'},
		{"digits", required_argument, NULL, 'd'},
		{"realisations", no_argument, NULL, 'R'},
		{"reference", required_argument, NULL, 'F'},
		{"group", required_argument, NULL, 'G'},
		{"each", no_argument, NULL, 'E'},
		BP_CLI_COMMON_LONGOPTS,
		{NULL, 0, NULL, 0}};
	int ch;
	memset(c, 0, sizeof *c);
	bp_strv_init(&c->groups);
	c->digits = 1;
	while ((ch = getopt_long(argc, argv, "r:ml:c:a:std:o:qRhV", longopts,
	                         NULL)) != -1) {
		switch (ch) {
		case 'R':
			c->realisations = 1;
			break;
		case 'F':
			if (!*optarg || strchr(optarg, '/'))
				bp_fatal_usage("--reference '%s': a row's name, no '/'",
				               optarg);
			c->reference = optarg;
			break;
		case 'G':
		{
			const char *eq = strchr(optarg, '=');
			if (!eq || eq == optarg || !eq[1])
				bp_fatal_usage("--group '%s' is not NAME=C1,C2,...",
				               optarg);
			bp_nomem_or_die(bp_strv_push(&c->groups, optarg));
			break;
		}
		case 'E':
			c->each = 1;
			break;
		case 'a':
			c->angles = optarg;
			break;
		case 'c':
			c->columns = optarg;
			break;
		case 'd':
			c->digits = (int)bp_opt_long_or_die("--digits", optarg, 0, 12);
			break;
		case 'l':
			/* a stats row starting with '#' reads as a comment */
			if (optarg[0] == '#')
				bp_fatal_usage("--label '%s': a label may not start "
				               "with '#'", optarg);
			c->label = optarg;
			break;
		case 'm':
			c->merge = 1;
			break;
		case 'r':
			c->nominal = optarg;
			break;
		case 's':
			c->summary = 1;
			break;
		case 't':
			c->table = 1;
			break;
		default:
			bp_cli_common_option_or_exit(ch, optarg, &c->output, usage);
		}
	}
	c->operands = argv + optind;
	c->noperands = argc - optind;
	if ((c->reference || c->groups.n || c->each) && !c->realisations)
		bp_fatal_usage("--reference, --group and --each need --realisations");
	if (c->realisations) {
		if (c->merge || c->nominal || c->table || c->summary || c->label ||
		    c->angles)
			bp_fatal_usage("--realisations reads stats streams (or "
			               "values tables): it excludes --merge, "
			               "--nominal, --table, --summary, --label and "
			               "--angles");
		if (c->each && c->reference)
			bp_fatal_usage("--each writes the realisations' values: "
			               "--reference adds nothing to it");
	} else if (c->merge) {
		if (c->nominal)
			bp_fatal_usage("--merge and --nominal exclude each other");
		if (c->noperands < 1)
			bp_fatal_usage("--merge needs at least one stats stream");
	} else {
		if (!c->nominal)
			bp_fatal_usage("missing --nominal=FILE");
		if (c->noperands > 1)
			bp_fatal_usage("too many operands (one ESTIMATED at most)");
	}
}

static size_t trial_hash(double t, size_t cap)
{
	unsigned long long b;
	memcpy(&b, &t, sizeof b);
	b ^= b >> 29;
	b *= 0xbf58476d1ce4e5b9ull;
	b ^= b >> 32;
	return (size_t)(b & (cap - 1));
}

/* Add trial t to the set: 1, or 0 when it is there already. */
static int trialset_add(struct trialset *ts, double t)
{
	size_t i;
	if (2 * (ts->n + 1) > ts->cap) {
		struct trialset g = {NULL, NULL, 0, ts->cap ? 2 * ts->cap : 64};
		g.v = malloc(g.cap * sizeof *g.v);
		g.used = calloc(g.cap, 1);
		if (!g.v || !g.used)
			bp_fatal_nomem();
		for (i = 0; i < ts->cap; i++)
			if (ts->used[i])
				trialset_add(&g, ts->v[i]);
		free(ts->v);
		free(ts->used);
		*ts = g;
	}
	for (i = trial_hash(t, ts->cap); ts->used[i]; i = (i + 1) & (ts->cap - 1))
		if (ts->v[i] == t)
			return 0;
	ts->used[i] = 1;
	ts->v[i] = t;
	ts->n++;
	return 1;
}

static struct pool *get_pool(struct state *s, const char *label)
{
	size_t i, k;
	struct pool *p;
	for (i = 0; i < s->npools; i++)
		if (strcmp(s->pools[i].label, label) == 0)
			return &s->pools[i];
	p = realloc(s->pools, (s->npools + 1) * sizeof *p);
	if (!p)
		bp_fatal("out of memory");
	s->pools = p;
	p = &s->pools[s->npools++];
	memset(p, 0, sizeof *p);
	p->label = strdup(label);
	p->ncomp = s->comp.n;
	p->means = malloc(s->comp.n * sizeof *p->means);
	p->sds = malloc(s->comp.n * sizeof *p->sds);
	p->maes = malloc(s->comp.n * sizeof *p->maes);
	p->sumsq = calloc(s->comp.n + 1, sizeof *p->sumsq);
	p->sumsqs = calloc(s->comp.n + 1, sizeof *p->sumsqs);
	p->rmsmax = calloc(s->comp.n + 1, sizeof *p->rmsmax);
	p->maxabs = calloc(s->comp.n + 1, sizeof *p->maxabs);
	p->rmsframes = calloc(s->comp.n + 1, sizeof *p->rmsframes);
	if (!p->label || !p->means || !p->sds || !p->maes || !p->sumsq ||
	    !p->sumsqs || !p->rmsmax || !p->maxabs || !p->rmsframes)
		bp_fatal("out of memory");
	for (k = 0; k < s->comp.n; k++) {
		bp_acc_init(&p->means[k]);
		bp_acc_init(&p->sds[k]);
		bp_acc_init(&p->maes[k]);
	}
	return p;
}

static void write_header(struct state *s)
{
	size_t nc = 3 + 4 * s->comp.n + 2 + 5 * s->comp.n + 2, i, k, j = 0;
	char **names = malloc(nc * sizeof *names);
	if (!names)
		bp_fatal("out of memory");
	names[j++] = strdup("label");
	names[j++] = strdup("trials");
	names[j++] = strdup("frames");
	for (i = 0; i < s->comp.n; i++)
		for (k = 0; k < 4; k++) {
			size_t l = strlen(s->comp.v[i]) + 12;
			names[j] = malloc(l);
			snprintf(names[j++], l, "%s.%s", s->comp.v[i], stat_names[k]);
		}
	names[j++] = strdup("trial");
	names[j++] = strdup("skipped");
	for (i = 0; i < s->comp.n; i++)
		for (k = 0; k < 4; k++) {
			size_t l = strlen(s->comp.v[i]) + 12;
			names[j] = malloc(l);
			snprintf(names[j++], l, "%s.%s", s->comp.v[i], ci_names[k]);
		}
	for (i = 0; i < s->comp.n; i++) {
		size_t l = strlen(s->comp.v[i]) + 12;
		names[j] = malloc(l);
		snprintf(names[j++], l, "%s.mae", s->comp.v[i]);
	}
	names[j++] = strdup("realisation");
	names[j++] = strdup("realisations");
	bp_meta_set(&s->meta, "sd-divisor", "n-1");
	bp_meta_set(&s->meta, "interval",
	            "95% Student t interval across trials of the per-trial "
	            "mean and sd; when the trials carry realisation numbers, "
	            "across realisations of their means");
	bp_meta_add(&s->meta, "provenance", s->prov);
	bp_writer_begin(s->w, "stats", &s->meta, nc,
	                (const char *const *)names);
	for (i = 0; i < nc; i++)
		free(names[i]);
	free(names);
	s->header_done = 1;
}

/*
 * Account one trial's statistics (already quantised to their printed
 * values, so that a merge of printed rows gives the same bits) and write
 * its row.  v holds NSTAT values per component.  where/line locate the
 * row for the message when the (label, trial) was pooled already.
 */
static void trial_row(struct state *s, const char *label, double trial,
                      double realisation, unsigned long frames,
                      unsigned long skipped, const double *v,
                      const char *where, long line)
{
	struct pool *p = get_pool(s, label);
	size_t k;
	if (!trialset_add(&p->seen, trial))
		bp_fatal_at(where, line, "label '%s', trial %.17g: pooled "
		            "already (a stream given twice, or trials numbered "
		            "twice): every trial counts once", label, trial);
	p->trials++;
	p->frames += frames;
	p->skipped += skipped;
	if (isnan(realisation)) {
		p->untagged++;
	} else {
		double *q = malloc(3 * s->comp.n * sizeof *q + 1);
		if (!q || (!s->rs && !(s->rs = bp_rsum_new(3 * s->comp.n))))
			bp_fatal_nomem();
		for (k = 0; k < s->comp.n; k++) {
			q[3 * k] = v[NSTAT * k];
			q[3 * k + 1] = v[NSTAT * k + 1];
			q[3 * k + 2] = v[NSTAT * k + 4];
		}
		bp_nomem_or_die(bp_rsum_add(s->rs, label, realisation, q));
		free(q);
		p->tagged++;
	}
	if (p->tagged && p->untagged)
		bp_fatal_at(where, line, "label '%s': trials with realisation "
		            "numbers and trials without: give them labels of "
		            "their own", label);
	for (k = 0; k < s->comp.n; k++) {
		const double *x = v + NSTAT * k;
		bp_acc_add(&p->means[k], x[0]);
		bp_acc_add(&p->sds[k], x[1]);
		bp_acc_add(&p->maes[k], x[4]);
		if (!isnan(x[2]) && frames > 0) {
			double r = x[2];
			if (r > p->rmsmax[k]) {
				double q = p->rmsmax[k] / r;
				p->sumsqs[k] *= q * q;
				p->rmsmax[k] = r;
			}
			p->sumsq[k] += (double)frames * r * r;
			if (p->rmsmax[k] > 0)
				p->sumsqs[k] += (double)frames * (r / p->rmsmax[k]) *
				                (r / p->rmsmax[k]);
			p->rmsframes[k] += frames;
		}
		if (x[3] > p->maxabs[k])
			p->maxabs[k] = x[3];
	}
	if (s->c->summary || s->c->table)
		return;
	if (!s->header_done)
		write_header(s);
	bp_writer_text(s->w, label);
	bp_writer_num(s->w, 1);
	bp_writer_num(s->w, (double)frames);
	for (k = 0; k < s->comp.n; k++) {
		size_t j;
		for (j = 0; j < 4; j++)
			bp_writer_num(s->w, v[NSTAT * k + j]);
	}
	bp_writer_num(s->w, trial);
	bp_writer_num(s->w, (double)skipped);
	for (k = 0; k < 4 * s->comp.n; k++)
		bp_writer_num(s->w, NAN);
	for (k = 0; k < s->comp.n; k++)
		bp_writer_num(s->w, v[NSTAT * k + 4]);
	bp_writer_num(s->w, realisation);
	bp_writer_num(s->w, NAN);
	bp_writer_endrow(s->w);
}

/* The two-level summary of quantity q of pool p's realisations. */
static void over_realisations(const struct state *s, const struct pool *p,
                              size_t q, struct bp_twolevel *t)
{
	struct bp_rsummary r;
	long li = bp_rsum_find(s->rs, p->label);
	bp_nomem_or_die(bp_rsum_summary(s->rs, (size_t)li, q, -1, &r));
	*t = r.tl;
}

/* The pooled values of p: mean, sd, rms, maxabs, the intervals, mae.
 * Trials of realisations: the mean, sd and mae are the means of the
 * realisations' means, the intervals from their spread. */
static void pooled(const struct state *s, const struct pool *p, size_t k,
                   double out[9])
{
	double m = bp_acc_mean(&p->means[k]), sd = bp_acc_mean(&p->sds[k]);
	double hm = bp_ci95_halfwidth(bp_acc_sd(&p->means[k]), p->means[k].n);
	double hs = bp_ci95_halfwidth(bp_acc_sd(&p->sds[k]), p->sds[k].n);
	double nf = (double)p->rmsframes[k];
	out[0] = m;
	out[1] = sd;
	/* over the frames of the trials whose rms is a number: a trial of
	 * no number adds nothing, and none gives NaN, not 0 */
	out[2] = !p->rmsframes[k] ? NAN :
	         isfinite(p->sumsq[k]) ? sqrt(p->sumsq[k] / nf) :
	         p->rmsmax[k] * sqrt(p->sumsqs[k] / nf);
	if (!isfinite(out[2]))
		out[2] = NAN;
	out[3] = p->frames ? p->maxabs[k] : NAN;
	out[4] = m - hm;
	out[5] = m + hm;
	out[6] = sd - hs;
	out[7] = sd + hs;
	out[8] = bp_acc_mean(&p->maes[k]);
	if (p->tagged) {
		struct bp_twolevel t;
		over_realisations(s, p, 3 * k, &t);
		out[0] = t.mean;
		out[4] = t.lo;
		out[5] = t.hi;
		over_realisations(s, p, 3 * k + 1, &t);
		out[1] = t.mean;
		out[6] = t.lo;
		out[7] = t.hi;
		over_realisations(s, p, 3 * k + 2, &t);
		out[8] = t.mean;
	}
}

/* The realisations of pool p's trials (0 when they carry none). */
static unsigned long pool_realisations(const struct state *s,
                                       const struct pool *p)
{
	return p->tagged ? bp_rsum_nreal(s->rs, (size_t)bp_rsum_find(s->rs,
	                                                            p->label))
	                 : 0;
}

/* The trials of a pooled row: those that entered the means (a trial of
 * no frame compared has NaN statistics and enters none). */
static unsigned long pooled_trials(const struct state *s,
                                   const struct pool *p)
{
	return s->comp.n ? p->means[0].n : p->trials;
}

static void finish_stream(struct state *s)
{
	size_t i, k;
	if (!s->header_done)
		write_header(s);
	for (i = 0; i < s->npools; i++) {
		const struct pool *p = &s->pools[i];
		double ci[9 * 64], *cv = ci;
		if (s->comp.n > 64)
			cv = malloc(9 * s->comp.n * sizeof *cv);
		if (!cv)
			bp_fatal("out of memory");
		bp_writer_text(s->w, p->label);
		bp_writer_num(s->w, (double)pooled_trials(s, p));
		bp_writer_num(s->w, (double)p->frames);
		for (k = 0; k < s->comp.n; k++) {
			size_t j;
			pooled(s, p, k, cv + 9 * k);
			for (j = 0; j < 4; j++)
				bp_writer_num(s->w, cv[9 * k + j]);
		}
		bp_writer_num(s->w, NAN);
		bp_writer_num(s->w, (double)p->skipped);
		for (k = 0; k < s->comp.n; k++) {
			size_t j;
			for (j = 4; j < 8; j++)
				bp_writer_num(s->w, cv[9 * k + j]);
		}
		for (k = 0; k < s->comp.n; k++)
			bp_writer_num(s->w, cv[9 * k + 8]);
		bp_writer_num(s->w, NAN);
		bp_writer_num(s->w, (double)pool_realisations(s, p));
		bp_writer_endrow(s->w);
		if (cv != ci)
			free(cv);
	}
	bp_writer_end(s->w);
}

/* The human table: "mean (SD)" per component, one line per label. */
static void finish_table(struct state *s, FILE *out)
{
	size_t i, k, lw = 5;
	for (i = 0; i < s->npools; i++)
		if (strlen(s->pools[i].label) > lw)
			lw = strlen(s->pools[i].label);
	fprintf(out, "%-*s  %6s", (int)lw, "label", "trials");
	for (k = 0; k < s->comp.n; k++)
		fprintf(out, "  %-14s", s->comp.v[k]);
	fputc('\n', out);
	for (i = 0; i < s->npools; i++) {
		const struct pool *p = &s->pools[i];
		fprintf(out, "%-*s  %6lu", (int)lw, p->label,
		        pooled_trials(s, p));
		for (k = 0; k < s->comp.n; k++) {
			double v[9];
			char cell[64];
			pooled(s, p, k, v);
			snprintf(cell, sizeof cell, "%.*f (%.*f)", s->c->digits,
			         v[0] == 0 ? 0.0 : v[0], s->c->digits, v[1]);
			fprintf(out, "  %-14s", cell);
		}
		fputc('\n', out);
	}
}

/* Decide the components from the options and the two streams' headers. */
static void choose_components(struct state *s, struct bp_reader *est,
                              struct bp_reader *nom)
{
	size_t i;
	int kin = strcmp(bp_reader_kind(est), "kinematics") == 0;
	if (s->c->columns) {
		const char *d;
		int st = bp_strv_split_list(&s->comp, s->c->columns);
		bp_nomem_or_die(st);
		if (st != BP_OK)
			bp_fatal_usage("invalid --columns list '%s'", s->c->columns);
		d = bp_names_dup((const char *const *)s->comp.v, s->comp.n, &st);
		bp_nomem_or_die(st);
		if (d)
			bp_fatal_usage("--columns names '%s' twice", d);
	} else if (kin) {
		for (i = 0; i < 6; i++)
			bp_nomem_or_die(bp_strv_push(&s->comp, kin_cols[i]));
	} else {
		for (i = 0; i < bp_reader_ncols(est); i++) {
			const char *n = bp_reader_colname(est, i);
			if (strcmp(n, "frame") && strcmp(n, "time") &&
			    bp_reader_find(nom, n) >= 0)
				bp_nomem_or_die(bp_strv_push(&s->comp, n));
		}
		if (!s->comp.n)
			bp_fatal_at(bp_reader_name(est), bp_reader_line(est),
			            "no column to compare with the nominal stream");
	}
}

/* The next row of the estimated stream: 1 for a row, 0 at the end of the
 * table or on an error, which is kept in *err (BP_OK if none). */
static int est_row(struct bp_reader *est, int *err)
{
	int st = bp_reader_row(est);
	if (st == BP_OK)
		return 1;
	if (st != BP_EOF)
		*err = st;
	return 0;
}

/* The two streams of a comparison and what their tables share. */
struct cmp {
	struct bp_reader *est, *nom;
	size_t *ie, *in;          /* the components' columns in each */
	unsigned char *isang;     /* the component is an angle: wrap it */
	size_t fe, fn;            /* the frame columns */
	int single_nominal;       /* 1: one nominal table for every trial;
	                             0: one per trial; -1: not known yet */
	long first_est, first_nom;  /* the first tables' trial numbers */
	long first_nom_line;        /* and the nominal one's line */
};

/* The nominal table must be of the estimated one's kind. */
static void check_kinds(const struct cmp *m, long line)
{
	if (strcmp(bp_reader_kind(m->est), bp_reader_kind(m->nom)) != 0)
		bp_fatal_at(bp_reader_name(m->nom), line,
		            "the nominal stream is a '%s' stream, the estimated "
		            "one a '%s' stream", bp_reader_kind(m->nom),
		            bp_reader_kind(m->est));
}

/* The frame number of the row r read last, which must be above *last. */
static double ascending_frame(struct bp_reader *r, size_t col,
                              double *last)
{
	double f = bp_reader_values(r)[col];
	if (isnan(f) || f <= *last)
		bp_fatal_at(bp_reader_name(r), bp_reader_line(r),
		            "frame numbers must ascend (frame %g)", f);
	*last = f;
	return f;
}

static void open_streams(struct state *s, struct cmp *m)
{
	const struct cmdline *c = s->c;
	struct bp_strv angles = BP_STRV_INIT;
	size_t k, n;
	m->est = bp_reader_open_or_die(c->noperands ? c->operands[0] : NULL, 0);
	m->nom = bp_reader_open_or_die(c->nominal, BP_READ_REWINDABLE);
	m->single_nominal = -1;
	bp_reader_next_table_or_die(m->est);
	bp_reader_next_table_or_die(m->nom);
	check_kinds(m, 1);
	m->first_est = bp_reader_trial_or_die(m->est, 0);
	m->first_nom = bp_reader_trial_or_die(m->nom, 0);
	m->first_nom_line = bp_reader_line(m->nom);
	choose_components(s, m->est, m->nom);
	if (c->angles) {
		/* a malformed list wraps nothing: 'flexion,,abduction' would
		 * leave every angle unwrapped, silently */
		int st = bp_strv_split_list(&angles, c->angles);
		bp_nomem_or_die(st);
		if (st != BP_OK)
			bp_fatal_usage("invalid --angles list '%s'", c->angles);
	}
	else if (strcmp(bp_reader_kind(m->est), "kinematics") == 0)
		bp_nomem_or_die(bp_strv_split_list(&angles,
		                                   "flexion,abduction,internal"));
	bp_meta_copy(&s->meta, bp_reader_meta(m->est));
	bp_meta_remove(&s->meta, "trial");
	bp_meta_remove(&s->meta, "realisation");
	n = s->comp.n;
	m->ie = malloc(n * sizeof *m->ie + 1);
	m->in = malloc(n * sizeof *m->in + 1);
	m->isang = malloc(n + 1);
	if (!m->ie || !m->in || !m->isang)
		bp_fatal_nomem();
	for (k = 0; k < n; k++)
		m->isang[k] = bp_strv_find(&angles, s->comp.v[k]) >= 0;
	/* A name that is no component compared wraps nothing: a typo
	 * (--angles flexon) would leave an angle unwrapped, silently. */
	for (k = 0; c->angles && k < angles.n; k++)
		if (bp_strv_find(&s->comp, angles.v[k]) < 0)
			bp_fatal_usage("--angles names '%s', which is not a "
			               "component compared (see --columns)",
			               angles.v[k]);
	bp_strv_free(&angles);
}

/* Per component: the errors' accumulator and the sum of their |values|. */
struct errs {
	struct bp_acc *acc;
	double *sabs;
	unsigned long skipped;
};

/* The error of every component at the estimated row read last and the
 * nominal row of the same frame: accumulated, or the frame skipped when
 * any is missing. */
static void add_errors(const struct state *s, const struct cmp *m,
                       struct errs *e)
{
	const double *ve = bp_reader_values(m->est);
	const double *vn = bp_reader_values(m->nom);
	size_t k;
	for (k = 0; k < s->comp.n; k++)
		if (isnan(ve[m->ie[k]] - vn[m->in[k]])) {
			e->skipped++;
			return;
		}
	for (k = 0; k < s->comp.n; k++) {
		double d = ve[m->ie[k]] - vn[m->in[k]];
		if (m->isang[k])
			d = bp_wrap_deg(d);
		bp_acc_add(&e->acc[k], d);
		e->sabs[k] += fabs(d);
	}
}

/* Merge join on frame of the current tables (both ascend).  BP_OK, or the
 * estimated stream's error status. */
static int join_tables(const struct state *s, struct cmp *m, struct errs *e)
{
	double last_e = -INFINITY, last_n = -INFINITY, fnom = NAN;
	int more_n = 1, st = BP_OK;
	size_t k;
	int used;
	m->fe = bp_reader_require_or_die(m->est, "frame");
	m->fn = bp_reader_require_or_die(m->nom, "frame");
	for (k = 0; k < s->comp.n; k++) {
		m->ie[k] = bp_reader_require_or_die(m->est, s->comp.v[k]);
		m->in[k] = bp_reader_require_or_die(m->nom, s->comp.v[k]);
		bp_acc_init(&e->acc[k]);
	}
	/* A frame of either stream without its match in the other is
	 * skipped and counted (errstats(1)): an estimate of 10 frames
	 * against a nominal of 110 skips 100.  used: the nominal row read
	 * last has been matched (or is no row yet). */
	used = 1;
	while (est_row(m->est, &st)) {
		double f = ascending_frame(m->est, m->fe, &last_e);
		while (more_n && !(fnom >= f)) {
			if (!used)
				e->skipped++;
			if ((more_n = bp_reader_row_or_die(m->nom))) {
				fnom = ascending_frame(m->nom, m->fn, &last_n);
				used = 0;
			}
		}
		if (!more_n || fnom != f) {
			e->skipped++;
		} else {
			add_errors(s, m, e);
			used = 1;
		}
	}
	if (st == BP_OK) {
		if (more_n && !used)
			e->skipped++;
		while (more_n)
			if ((more_n = bp_reader_row_or_die(m->nom)))
				e->skipped++;
	}
	return st;
}

/* A count: a whole number from 0 to 2^53. */
static int is_count(double v)
{
	return v >= 0 && v <= 9007199254740992.0 && v == floor(v);
}

/* The realisation of the estimated table, its '# realisation:' (stagen(1)),
 * or NaN without one. */
static double table_realisation(struct bp_reader *r)
{
	const char *t = bp_meta_get(bp_reader_meta(r), "realisation");
	double v;
	if (!t)
		return NAN;
	if (bp_num_parse(t, strlen(t), &v) != BP_OK || !is_count(v))
		bp_fatal_at(bp_reader_name(r), bp_reader_line(r), "'# realisation: "
		            "%s' is not a realisation number (a whole number from "
		            "0)", t);
	return v;
}

/* One estimated table against its nominal one: its trial row.  BP_OK, or
 * the estimated stream's error (the trial is then lost, the complete ones
 * before it are not: bonepose(7), FAULTS). */
static int compare_table(struct state *s, struct cmp *m)
{
	size_t n = s->comp.n, k;
	struct errs e;
	double *v = malloc(NSTAT * n * sizeof *v + 1);
	const char *label = s->c->label;
	double trial = (double)bp_reader_trial_or_die(m->est, 0);
	double real = table_realisation(m->est);
	int st;
	e.acc = malloc(n * sizeof *e.acc + 1);
	e.sabs = calloc(n + 1, sizeof *e.sabs);
	e.skipped = 0;
	if (!e.acc || !v || !e.sabs)
		bp_fatal_nomem();
	if (!label)
		label = bp_meta_get(bp_reader_meta(m->est), "label");
	if (!label)
		label = "estimate";
	check_kinds(m, bp_reader_line(m->nom));
	st = join_tables(s, m, &e);
	if (st == BP_OK) {
		if (e.acc[0].n == 0 && n)
			bp_warn_at(bp_reader_name(m->est), bp_reader_line(m->est),
			           "trial %g: no frame to compare", trial);
		for (k = 0; k < n; k++) {
			double *x = v + NSTAT * k;
			struct bp_acc *a = &e.acc[k];
			double mae = e.sabs[k] / (double)a->n;
			x[0] = bp_num_quantize(bp_acc_mean(a));
			x[1] = bp_num_quantize(bp_acc_sd(a));
			x[2] = bp_num_quantize(bp_acc_rms(a));
			x[3] = bp_num_quantize(bp_acc_maxabs(a));
			x[4] = bp_num_quantize(a->n && isfinite(mae) ? mae : NAN);
			/* errors beyond about 1e307 overflow even the scaled
			 * sums: say so rather than write NaN as if nothing
			 * had been compared */
			if (a->n && (isnan(x[0]) || isnan(x[2]) || isnan(x[4]) ||
			             (a->n > 1 && isnan(x[1]))))
				bp_warn_at(bp_reader_name(m->est),
				           bp_reader_line(m->est),
				           "trial %g: the errors of '%s' (up to %g) "
				           "overflow: some of its statistics are NaN",
				           trial, s->comp.v[k], x[3]);
		}
		trial_row(s, label, trial, real, n ? e.acc[0].n : 0, e.skipped, v,
		          bp_reader_name(m->est), bp_reader_line(m->est));
		s->ncomplete++;
	}
	free(e.acc);
	free(e.sabs);
	free(v);
	return st;
}

/* A nominal table of its own for each trial must be that trial's:
 * pairing them by position would compare an estimate resumed with
 * --first-trial 1 with the nominal of trial 0.  est_trial is the
 * estimated table's trial number, nom_line the nominal table's first
 * line; the nominal trial is its '# trial:', or its position. */
static void check_pairing(struct cmp *m, long est_trial, long nom_trial,
                          long nom_line)
{
	if (est_trial != nom_trial)
		bp_fatal_at(bp_reader_name(m->nom), nom_line,
		            "the nominal table of trial %ld is paired with "
		            "the estimated trial %ld (%s): the nominal stream "
		            "must hold the same trials in the same order, or "
		            "one table for all", nom_trial, est_trial,
		            bp_reader_name(m->est));
}

/* The nominal table of the next trial: the next table of the nominal
 * stream, or its only one again. */
static void next_nominal(struct cmp *m)
{
	if (m->single_nominal != 1) {
		int sn = bp_reader_next_table(m->nom);
		if (sn == BP_EOF && m->single_nominal == -1)
			m->single_nominal = 1;
		else if (sn == BP_EOF)
			bp_fatal_at(bp_reader_name(m->nom), bp_reader_line(m->nom),
			            "the nominal stream has fewer tables than the "
			            "estimated one");
		else if (sn != BP_OK)
			bp_reader_die(m->nom);
		else {
			/* one table per trial: the first pairing is checked
			 * now that it is known to be one */
			if (m->single_nominal == -1)
				check_pairing(m, m->first_est, m->first_nom,
				              m->first_nom_line);
			m->single_nominal = 0;
			check_pairing(m, bp_reader_trial_or_die(m->est, 0),
			              bp_reader_trial_or_die(m->nom, 0),
			              bp_reader_line(m->nom));
		}
	}
	if (m->single_nominal == 1 && bp_reader_rewind_table(m->nom) != BP_OK)
		bp_reader_die(m->nom);
}

/* Before the first comparison: a first estimated trial that is not the
 * nominal's first is right only against a nominal of one table for all
 * trials, so read on to see which it is (the table is read again). */
static void first_pairing(struct cmp *m)
{
	int sn;
	if (m->first_est == m->first_nom)
		return;
	sn = bp_reader_next_table(m->nom);
	if (sn == BP_OK)
		check_pairing(m, m->first_est, m->first_nom, m->first_nom_line);
	if (sn != BP_EOF)
		bp_reader_die(m->nom);
	m->single_nominal = 1;
	if (bp_reader_rewind_table(m->nom) != BP_OK)
		bp_reader_die(m->nom);
}

static void compare(struct state *s)
{
	struct cmp m;
	int st;
	open_streams(s, &m);
	first_pairing(&m);
	do {
		st = compare_table(s, &m);
		if (st == BP_OK && (st = bp_reader_next_table(m.est)) == BP_OK)
			next_nominal(&m);
	} while (st == BP_OK);
	if (st != BP_EOF) {
		if (!s->ncomplete)
			bp_reader_die(m.est);
		s->failed = m.est;
		m.est = NULL;
	}
	if (m.single_nominal != 1 && !s->failed) {
		st = bp_reader_next_table(m.nom);
		/* (single_nominal -1: one estimated table against a nominal
		 * of several, paired by trial number all the same) */
		if (st == BP_OK)
			bp_fatal_at(bp_reader_name(m.nom), bp_reader_line(m.nom),
			            "the nominal stream has more tables than the "
			            "estimated one");
		if (st != BP_OK && st != BP_EOF)
			bp_reader_die(m.nom);
	}
	free(m.ie);
	free(m.in);
	free(m.isang);
	bp_reader_close(m.est);
	bp_reader_close(m.nom);
}

/* A count of a stats row read back: a whole number from 0 to 2^53. */
static void check_count(const struct bp_reader *r, const char *col, double v)
{
	if (!is_count(v))
		bp_fatal_at(bp_reader_name(r), bp_reader_line(r),
		            "column '%s': %g is not a count", col, v);
}

/* Read the per-trial rows of stats streams and pool them again. */
static void merge(struct state *s)
{
	const struct cmdline *c = s->c;
	int f;
	for (f = 0; f < c->noperands; f++) {
		struct bp_reader *r = bp_reader_open_or_die(c->operands[f], 0);
		unsigned long ntrial_rows = 0;
		int st;
		while ((st = bp_reader_next_table(r)) == BP_OK) {
			size_t il, it, ifr, itr, isk, k, j;
			size_t *cols;
			double *v;
			long ire;
			bp_reader_expect_kind_or_die(r, "stats");
			il = bp_reader_require_or_die(r, "label");
			bp_reader_set_text(r, il);
			it = bp_reader_require_or_die(r, "trials");
			ifr = bp_reader_require_or_die(r, "frames");
			itr = bp_reader_require_or_die(r, "trial");
			isk = bp_reader_require_or_die(r, "skipped");
			/* (a stream of errstats before realisations: none) */
			ire = bp_reader_find(r, "realisation");
			if (!s->comp_set) {
				/* Components: every C with C.mean in the header. */
				s->comp_set = 1;
				for (k = 0; k < bp_reader_ncols(r); k++) {
					const char *nm = bp_reader_colname(r, k);
					size_t l = strlen(nm);
					if (l > 5 && strcmp(nm + l - 5, ".mean") == 0)
						bp_nomem_or_die(bp_strv_pushn(
						        &s->comp, nm, l - 5));
				}
				bp_meta_copy(&s->meta, bp_reader_meta(r));
				bp_meta_remove(&s->meta, "sd-divisor");
				bp_meta_remove(&s->meta, "interval");
			}
			cols = malloc(NSTAT * s->comp.n * sizeof *cols);
			v = malloc(NSTAT * s->comp.n * sizeof *v);
			if (!cols || !v)
				bp_fatal("out of memory");
			for (k = 0; k < s->comp.n; k++)
				for (j = 0; j < NSTAT; j++) {
					/* (any length: a stream's names have no
					 * limit but the line's) */
					size_t l = strlen(s->comp.v[k]) + 16;
					char *name = malloc(l);
					if (!name)
						bp_fatal_nomem();
					snprintf(name, l, "%s.%s", s->comp.v[k],
					         j < 4 ? stat_names[j] : "mae");
					cols[NSTAT * k + j] = bp_reader_require_or_die(r, name);
					free(name);
				}
			while (bp_reader_row_or_die(r)) {
				const double *x = bp_reader_values(r);
				size_t ll;
				const char *lt = bp_reader_field(r, il, &ll);
				char *label;
				if (isnan(x[itr]))
					continue;   /* a pooled row: recomputed */
				check_count(r, "trial", x[itr]);
				check_count(r, "frames", x[ifr]);
				check_count(r, "skipped", x[isk]);
				if (x[it] != 1)
					bp_fatal_at(bp_reader_name(r),
					            bp_reader_line(r),
					            "a trial row (trial %g) must "
					            "count 1 trial, not %g", x[itr],
					            x[it]);
				label = strndup(lt, ll);
				/* as printed (a no-op on errstats' own rows), so
				 * that a merged stream merges again to itself */
				for (k = 0; k < NSTAT * s->comp.n; k++)
					v[k] = bp_num_quantize(x[cols[k]]);
				if (ire >= 0 && !isnan(x[ire]))
					check_count(r, "realisation", x[ire]);
				trial_row(s, label, x[itr], ire >= 0 ? x[ire] : NAN,
				          (unsigned long)x[ifr], (unsigned long)x[isk], v,
				          bp_reader_name(r), bp_reader_line(r));
				ntrial_rows++;
				free(label);
			}
			free(cols);
			free(v);
		}
		if (st != BP_EOF)
			bp_reader_die(r);
		/* pooled rows are recomputed from trial rows: a stream of
		 * none (written with --summary) would add nothing, silently */
		if (!ntrial_rows)
			bp_fatal_at(bp_reader_name(r), 0, "no trial rows to merge "
			            "(a --summary stream holds pooled rows only)");
		bp_reader_close(r);
	}
}

/* ---- --realisations: summaries over the realisations ------------------ */

struct rmode {
	const struct cmdline *c;
	struct bp_strv comp;        /* stats: the components */
	struct bp_strv q;           /* the quantities, fixed by the first table */
	int have_q;
	struct bp_strv *gmem;       /* each group's members */
	struct bp_rsum *rs;
	unsigned char *tag;         /* per label: 1 tagged, 2 untagged seen */
	size_t ntag;
	struct bp_meta meta;
	int have_meta;
};

/* The groups' members, checked against what the first table offers. */
static void rmode_groups(struct rmode *m)
{
	const struct bp_strv *g = &m->c->groups;
	size_t i;
	m->gmem = calloc(g->n + 1, sizeof *m->gmem);
	if (!m->gmem)
		bp_fatal_nomem();
	for (i = 0; i < g->n; i++) {
		const char *eq = strchr(g->v[i], '=');
		int st = bp_strv_split_list(&m->gmem[i], eq + 1);
		bp_nomem_or_die(st);
		if (st != BP_OK)
			bp_fatal_usage("--group '%s': an empty component", g->v[i]);
	}
}

/* The quantities of a table and where each comes from: cols[q] the
 * column of quantity q, or for a group (the last ngroups) unused, its
 * members' '.rms' columns in gcols[g][...]. */
static void rmode_columns(struct rmode *m, struct bp_reader *r, int stats,
                          struct bp_strv *q, size_t **cols, size_t ***gcols)
{
	static const char *const keys[] = {"label", "realisation", "trials",
	                                   "trial", "frames", "skipped", NULL};
	const struct bp_strv *g = &m->c->groups;
	size_t k, j, n = bp_reader_ncols(r);
	*cols = malloc((n * 5 + g->n + 1) * sizeof **cols);
	*gcols = calloc(g->n + 1, sizeof **gcols);
	if (!*cols || !*gcols)
		bp_fatal_nomem();
	if (stats) {
		struct bp_strv comp = BP_STRV_INIT;
		for (k = 0; k < n; k++) {
			const char *nm = bp_reader_colname(r, k);
			size_t l = strlen(nm);
			if (l > 5 && strcmp(nm + l - 5, ".mean") == 0)
				bp_nomem_or_die(bp_strv_pushn(&comp, nm, l - 5));
		}
		if (m->c->columns) {
			struct bp_strv want = BP_STRV_INIT;
			bp_nomem_or_die(bp_strv_split_list(&want, m->c->columns));
			for (k = 0; k < want.n; k++)
				if (bp_strv_find(&comp, want.v[k]) < 0)
					bp_fatal_at(bp_reader_name(r), bp_reader_line(r),
					            "--columns: no component '%s' in the "
					            "stats stream", want.v[k]);
			bp_strv_free(&comp);
			comp = want;
		}
		for (k = 0; k < comp.n; k++)
			for (j = 0; j < NSTAT; j++) {
				const char *st = j < 4 ? stat_names[j] : "mae";
				char *nm = malloc(strlen(comp.v[k]) + 8);
				if (!nm)
					bp_fatal_nomem();
				sprintf(nm, "%s.%s", comp.v[k], st);
				(*cols)[q->n] = bp_reader_require_or_die(r, nm);
				bp_nomem_or_die(bp_strv_push(q, nm));
				free(nm);
			}
		bp_strv_free(&comp);
	} else {
		for (k = 0; k < n; k++) {
			const char *nm = bp_reader_colname(r, k);
			for (j = 0; keys[j] && strcmp(keys[j], nm); j++)
				;
			if (keys[j])
				continue;
			(*cols)[q->n] = k;
			bp_nomem_or_die(bp_strv_push(q, nm));
		}
	}
	for (k = 0; k < g->n; k++) {
		const char *eq = strchr(g->v[k], '=');
		char *nm = malloc((size_t)(eq - g->v[k]) + 8);
		if (!nm)
			bp_fatal_nomem();
		(*gcols)[k] = malloc((m->gmem[k].n + 1) * sizeof ***gcols);
		if (!(*gcols)[k])
			bp_fatal_nomem();
		for (j = 0; j < m->gmem[k].n; j++) {
			char *c = malloc(strlen(m->gmem[k].v[j]) + 8);
			if (!c)
				bp_fatal_nomem();
			sprintf(c, "%s.rms", m->gmem[k].v[j]);
			(*gcols)[k][j] = bp_reader_require_or_die(r, c);
			free(c);
		}
		sprintf(nm, "%.*s.rms", (int)(eq - g->v[k]), g->v[k]);
		bp_nomem_or_die(bp_strv_push(q, nm));
		free(nm);
	}
}

/* The label's tagged (1) or untagged (2) trials: a label may not mix. */
static void rmode_tag(struct rmode *m, const struct bp_reader *r,
                      const char *label, int tag)
{
	long i = bp_rsum_find(m->rs, label);
	if ((size_t)i >= m->ntag) {
		size_t n = 2 * (size_t)i + 16;
		unsigned char *t = realloc(m->tag, n);
		if (!t)
			bp_fatal_nomem();
		memset(t + m->ntag, 0, n - m->ntag);
		m->tag = t;
		m->ntag = n;
	}
	m->tag[i] |= (unsigned char)tag;
	if (m->tag[i] == 3)
		bp_fatal_at(bp_reader_name(r), bp_reader_line(r), "label '%s': "
		            "trials with realisation numbers and trials without: "
		            "give them labels of their own", label);
}

static void rmode_table(struct rmode *m, struct bp_reader *r)
{
	int stats = strcmp(bp_reader_kind(r), "stats") == 0;
	struct bp_strv q = BP_STRV_INIT;
	size_t *cols, **gcols, k, j, ng = m->c->groups.n, nq, il;
	long itr = -1, ire = bp_reader_find(r, "realisation");
	double *v;
	if (!stats && strcmp(bp_reader_kind(r), "values") != 0)
		bp_fatal_at(bp_reader_name(r), 1, "expected a 'stats' stream or "
		            "a 'values' table, got a '%s' stream", bp_reader_kind(r));
	il = bp_reader_require_or_die(r, "label");
	if (stats)
		itr = (long)bp_reader_require_or_die(r, "trial");
	else
		ire = (long)bp_reader_require_or_die(r, "realisation");
	bp_reader_set_text(r, il);
	rmode_columns(m, r, stats, &q, &cols, &gcols);
	if (!m->have_q) {
		m->q = q;
		m->have_q = 1;
		if (!(m->rs = bp_rsum_new(q.n)))
			bp_fatal_nomem();
		bp_meta_copy(&m->meta, bp_reader_meta(r));
		bp_meta_remove(&m->meta, "sd-divisor");
		bp_meta_remove(&m->meta, "interval");
		bp_meta_remove(&m->meta, "realisations");
	} else {
		int same = q.n == m->q.n;
		for (k = 0; same && k < q.n; k++)
			same = strcmp(q.v[k], m->q.v[k]) == 0;
		if (!same)
			bp_fatal_at(bp_reader_name(r), bp_reader_line(r), "its "
			            "quantities are not those of the first table "
			            "(%s, ...)", m->q.n ? m->q.v[0] : "none");
		bp_strv_free(&q);
	}
	nq = m->q.n;
	v = malloc((nq + 1) * sizeof *v);
	if (!v)
		bp_fatal_nomem();
	while (bp_reader_row_or_die(r)) {
		const double *x = bp_reader_values(r);
		size_t ll;
		const char *lt = bp_reader_field(r, il, &ll);
		char *label;
		double key;
		int tag;
		if (stats && isnan(x[itr]))
			continue;   /* a pooled row */
		if (ire >= 0 && !isnan(x[ire])) {
			check_count(r, "realisation", x[ire]);
			key = x[ire];
			tag = 1;
		} else if (stats) {
			check_count(r, "trial", x[itr]);
			key = x[itr];
			tag = 2;
		} else {
			bp_fatal_at(bp_reader_name(r), bp_reader_line(r),
			            "a values row needs its realisation");
		}
		for (k = 0; k < nq - ng; k++)
			v[k] = bp_num_quantize(x[cols[k]]);
		for (k = 0; k < ng; k++) {
			double ss = 0;
			for (j = 0; j < m->gmem[k].n; j++) {
				double y = bp_num_quantize(x[gcols[k][j]]);
				ss += y * y;
			}
			v[nq - ng + k] = sqrt(ss / (double)m->gmem[k].n);
		}
		label = strndup(lt, ll);
		if (!label)
			bp_fatal_nomem();
		bp_nomem_or_die(bp_rsum_add(m->rs, label, key, v));
		rmode_tag(m, r, label, tag);
		free(label);
	}
	for (k = 0; k < ng; k++)
		free(gcols[k]);
	free(gcols);
	free(cols);
	free(v);
}

/* The reference of label i: DIR/NAME for DIR/ROW, NAME for ROW; -1. */
static long rmode_ref(const struct rmode *m, size_t i)
{
	const char *l = bp_rsum_label(m->rs, i), *sl = strrchr(l, '/');
	size_t d = sl ? (size_t)(sl - l) + 1 : 0;
	char *name;
	long ref;
	if (!m->c->reference)
		return -1;
	name = malloc(d + strlen(m->c->reference) + 1);
	if (!name)
		bp_fatal_nomem();
	memcpy(name, l, d);
	strcpy(name + d, m->c->reference);
	ref = bp_rsum_find(m->rs, name);
	free(name);
	return ref;
}

static void rmode_write(struct rmode *m, char *prov)
{
	static const char *const sum_cols[] = {
		"label", "quantity", "realisations", "values", "mean", "mean.lo",
		"mean.hi", "sd.means", "sd.between", "sd.within", "p05", "p25",
		"p50", "p75", "p95", "pos", "pos.lo", "pos.hi", "pairs",
		"ratio.mean", "ratio.lo", "ratio.hi", "ratio.p05", "ratio.p25",
		"ratio.p50", "ratio.p75", "ratio.p95", "beats", "beats.lo",
		"beats.hi"};
	struct bp_writer *w = bp_writer_open_or_die(m->c->output);
	size_t i, j, k, nl = m->rs ? bp_rsum_nlabels(m->rs) : 0, nref = 0;
	if (!m->have_q)
		bp_fatal("no table to summarise");
	bp_meta_add(&m->meta, "provenance", prov);
	if (m->c->each) {
		struct bp_strv h = BP_STRV_INIT;
		bp_nomem_or_die(bp_strv_push(&h, "label"));
		bp_nomem_or_die(bp_strv_push(&h, "realisation"));
		bp_nomem_or_die(bp_strv_push(&h, "trials"));
		for (k = 0; k < m->q.n; k++)
			bp_nomem_or_die(bp_strv_push(&h, m->q.v[k]));
		bp_meta_set(&m->meta, "values", "per label and realisation, the "
		            "mean over its trials of each quantity");
		bp_writer_begin(w, "values", &m->meta, h.n,
		                (const char *const *)h.v);
		for (i = 0; i < nl; i++)
			for (j = 0; j < bp_rsum_nreal(m->rs, i); j++) {
				bp_writer_text(w, bp_rsum_label(m->rs, i));
				bp_writer_num(w, bp_rsum_key(m->rs, i, j));
				bp_writer_num(w, (double)bp_rsum_trials(m->rs, i, j));
				for (k = 0; k < m->q.n; k++)
					bp_writer_num(w, bp_rsum_value(m->rs, i, j, k));
				bp_writer_endrow(w);
			}
		bp_strv_free(&h);
	} else {
		bp_meta_set(&m->meta, "realisations", "per label and quantity, "
		            "over its realisations (each the mean of its "
		            "trials): the mean and its 95% Student t interval "
		            "from their spread; SDs of the means, between (moment "
		            "estimate) and within; quantiles (type 7); pos, the "
		            "share above 0, beats, the share with ratio > 1, with "
		            "95% Wilson intervals; ratio = reference / label, "
		            "paired on the realisations");
		if (m->c->reference)
			bp_meta_set(&m->meta, "reference", m->c->reference);
		bp_writer_begin(w, "realisations", &m->meta,
		                sizeof sum_cols / sizeof sum_cols[0], sum_cols);
		for (i = 0; i < nl; i++) {
			long ref = rmode_ref(m, i);
			nref += ref >= 0;
			for (k = 0; k < m->q.n; k++) {
				struct bp_rsummary r;
				bp_nomem_or_die(bp_rsum_summary(m->rs, i, k, ref, &r));
				bp_writer_text(w, bp_rsum_label(m->rs, i));
				bp_writer_text(w, m->q.v[k]);
				bp_writer_num(w, (double)r.tl.groups);
				bp_writer_num(w, (double)r.tl.values);
				bp_writer_num(w, r.tl.mean);
				bp_writer_num(w, r.tl.lo);
				bp_writer_num(w, r.tl.hi);
				bp_writer_num(w, r.tl.sd_means);
				bp_writer_num(w, r.tl.sd_between);
				bp_writer_num(w, r.tl.sd_within);
				for (j = 0; j < 5; j++)
					bp_writer_num(w, r.q[j]);
				bp_writer_num(w, r.pos);
				bp_writer_num(w, r.pos_lo);
				bp_writer_num(w, r.pos_hi);
				bp_writer_num(w, (double)r.pairs);
				bp_writer_num(w, r.ratio_mean);
				bp_writer_num(w, r.ratio_lo);
				bp_writer_num(w, r.ratio_hi);
				for (j = 0; j < 5; j++)
					bp_writer_num(w, r.ratio_q[j]);
				bp_writer_num(w, r.beats);
				bp_writer_num(w, r.beats_lo);
				bp_writer_num(w, r.beats_hi);
				bp_writer_endrow(w);
			}
		}
		if (m->c->reference && nl && !nref)
			bp_fatal("--reference %s: no label's reference (DIR/%s for "
			         "DIR/ROW) is in the input", m->c->reference,
			         m->c->reference);
	}
	bp_writer_end(w);
	bp_writer_close_or_die(w);
}

static void realisations(const struct cmdline *c, char *prov)
{
	struct rmode m;
	int f, nf = c->noperands ? c->noperands : 1;
	size_t k;
	memset(&m, 0, sizeof m);
	m.c = c;
	bp_meta_init(&m.meta);
	rmode_groups(&m);
	for (f = 0; f < nf; f++) {
		struct bp_reader *r = bp_reader_open_or_die(
		        c->noperands ? c->operands[f] : NULL, 0);
		int st;
		while ((st = bp_reader_next_table(r)) == BP_OK)
			rmode_table(&m, r);
		if (st != BP_EOF)
			bp_reader_die(r);
		bp_reader_close(r);
	}
	rmode_write(&m, prov);
	for (k = 0; k < c->groups.n; k++)
		bp_strv_free(&m.gmem[k]);
	free(m.gmem);
	free(m.tag);
	bp_strv_free(&m.q);
	bp_rsum_free(m.rs);
	bp_meta_free(&m.meta);
}

int main(int argc, char **argv)
{
	struct cmdline c;
	struct state s;
	size_t i;
	int rc;

	bp_cli_init(argv[0]);
	parse_args(&c, argc, argv);
	memset(&s, 0, sizeof s);
	s.c = &c;
	s.prov = bp_cli_provenance_or_die(argc, argv);
	if (c.realisations) {
		realisations(&c, s.prov);
		free(s.prov);
		bp_strv_free(&c.groups);
		return BP_EXIT_OK;
	}
	bp_meta_init(&s.meta);
	if (!c.table)
		s.w = bp_writer_open_or_die(c.output);
	if (c.merge)
		merge(&s);
	else
		compare(&s);
	rc = BP_EXIT_OK;
	if (c.table) {
		FILE *out = bp_output_open_or_die(c.output);
		finish_table(&s, out);
		bp_output_close_or_die(out);
	} else {
		finish_stream(&s);
		bp_writer_close_or_die(s.w);
	}
	if (s.failed)
		bp_fatal("%s; the %lu complete trial%s before it %s written",
		            bp_reader_error(s.failed), s.ncomplete,
		            s.ncomplete == 1 ? "" : "s",
		            s.ncomplete == 1 ? "is" : "are");
	for (i = 0; i < s.npools; i++) {
		free(s.pools[i].label);
		free(s.pools[i].means);
		free(s.pools[i].sds);
		free(s.pools[i].maes);
		free(s.pools[i].sumsq);
		free(s.pools[i].sumsqs);
		free(s.pools[i].rmsmax);
		free(s.pools[i].rmsframes);
		free(s.pools[i].maxabs);
		free(s.pools[i].seen.v);
		free(s.pools[i].seen.used);
	}
	free(s.pools);
	bp_rsum_free(s.rs);
	bp_strv_free(&s.comp);
	bp_strv_free(&c.groups);
	bp_meta_free(&s.meta);
	free(s.prov);
	return rc;
}
