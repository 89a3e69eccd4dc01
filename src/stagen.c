/*
 * stagen - add soft tissue artifacts to the thigh markers of a marker
 * stream: per-marker displacements in the femoral anatomical frame, with
 * waveforms driven by the knee and hip flexion, drawn for every
 * realisation (a subject) from a population whose mean cycle mean and SD
 * are those of an artifact table (the paper's Table 2 by default), or
 * with --fixed that table's means and SDs exactly; and, for static
 * (calibration) streams, the anatomical landmark mislocation.  See
 * stagen(1).
 */
#include "bpprog.h"
#include "bonepose/sta.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Located warnings about unsolvable frames, per table, before a summary. */
#define MAX_FRAME_WARNINGS 10

static void usage(void)
{
	printf(
"Usage: stagen [OPTION]... [FILE]\n"
"Add soft tissue artifacts to the thigh markers of a bonepose marker stream.\n"
"Reads FILE (or standard input) and writes standard output.\n"
"\n"
"  -m, --model=MODEL     driver of the waveforms: knee, hip or mix [knee]\n"
"  -d, --drivers=KIND    shared (one waveform for all: a mostly rigid\n"
"                        artifact) or marker (one per marker and axis: a\n"
"                        deforming cluster) [shared]\n"
"  -f, --fixed           the table's means and SDs exactly, the same for\n"
"                        every trial (the paper's single pattern) [a new\n"
"                        realisation, a subject, drawn per realisation]\n"
"  -R, --realisation-trials=T  trials k T to k T + T - 1 are realisation k\n"
"                        (noise trials of one subject) [1]\n"
"      --spread=LIST     the population's spreads, any of subject=S,\n"
"                        coord=C (log-SDs of the amplitude), offset=F (in\n"
"                        table SDs), shape=B [subject=0.3,coord=0.2,\n"
"                        offset=0.5,shape=0.3]\n"
"  -w, --weight=W        knee weight of the shared mix driver with --fixed,\n"
"                        0..1 [0.5]\n"
"  -k, --scale=K         multiply the artifacts (mean and SD) by K [1]\n"
"  -t, --table=FILE      artifact table [" BP_STA_DEFAULT_TABLE
" in the data directory]\n"
"  -S, --seed=N          seed of the realisations (with --fixed, of the\n"
"                        marker-specific drivers) [chosen and reported]\n"
"  -n, --trials=N        write N trials of a single-table input [1]\n"
"      --first-trial=K   number the trials from K [0]\n"
"  -s, --static          a static (upright) stream: no artifact, the\n"
"                        markers pass unchanged\n"
"  -l, --mislocate=DEG   with --static: rotate LE and ME about the femoral\n"
"                        long axis by DEG (positive: the femoral frame\n"
"                        rotated internally) [0]\n"
"  -a, --artifacts       write the artifacts (femoral frame, mm) and the\n"
"                        drivers instead of the markers\n"
BP_HELP_OUTPUT("")
BP_HELP_QUIET("", "warnings or notes")
BP_HELP_END("")
"\n"
"The femur pose comes from the landmarks FH, LE, ME; the knee flexion from\n"
"them and MC, LC, MM, LM (Grood & Suntay).  See stagen(1), bonepose(7).\n");
	exit(BP_EXIT_OK);
}

struct cmdline {
	enum bp_sta_model model;
	enum bp_sta_share share;
	double weight;
	double scale;
	int fixed;                  /* the table's pattern, no population */
	long per;                   /* trials per realisation */
	struct bp_sta_spread spread;
	const char *table;
	int have_seed;
	uint64_t seed;
	long trials;
	long first_trial;
	int is_static;
	int have_mislocate;
	double mislocate;
	int artifacts;
	const char *output;
	const char *input;
};

static const char *model_names[] = {"knee", "hip", "mix"};
static const char *share_names[] = {"shared", "marker"};

/* --spread=subject=S,coord=C,offset=F,shape=B, any of them. */
static void parse_spread(struct bp_sta_spread *sp, const char *arg)
{
	static const char *const names[] = {"subject", "coord", "offset",
	                                    "shape", NULL};
	struct bp_strv nm = BP_STRV_INIT;
	double *v;
	size_t i;
	bp_opt_weights_or_die("--spread", arg, &nm, &v);
	for (i = 0; i < nm.n; i++) {
		int k = bp_opt_choice_or_die("--spread", nm.v[i], names);
		if (v[i] > 10)
			bp_fatal_usage("--spread: %s=%g is beyond 10", nm.v[i], v[i]);
		if (k == 0)
			sp->subject = v[i];
		else if (k == 1)
			sp->coord = v[i];
		else if (k == 2)
			sp->offset = v[i];
		else
			sp->shape = v[i];
	}
	bp_strv_free(&nm);
	free(v);
}

/* What the options say together. */
static void check_args_or_die(const struct cmdline *c, int have_weight,
                              int have_pop)
{
	if (c->have_mislocate && !c->is_static)
		bp_fatal_usage("--mislocate applies to the static (calibration) "
		               "stream: give --static too");
	if (c->artifacts && c->is_static)
		bp_fatal_usage("--artifacts and --static exclude each other");
	if (have_weight && !(c->model == BP_STA_MIX && c->share == BP_STA_SHARED &&
	                     c->fixed))
		bp_fatal_usage("--weight needs --fixed --model mix --drivers shared "
		               "(a population draws the mix's phase per "
		               "realisation)");
	if (have_pop && c->fixed)
		bp_fatal_usage("--realisation-trials and --spread describe the "
		               "population of realisations: they exclude --fixed");
}

static void parse_args(struct cmdline *c, int argc, char **argv)
{
	static const struct option longopts[] = {
		{"artifacts", no_argument, NULL, 'a'},
		{"drivers", required_argument, NULL, 'd'},
		{"first-trial", required_argument, NULL, 'F'},
		{"fixed", no_argument, NULL, 'f'},
		{"realisation-trials", required_argument, NULL, 'R'},
		{"spread", required_argument, NULL, 'P'},
		{"mislocate", required_argument, NULL, 'l'},
		{"model", required_argument, NULL, 'm'},
		{"scale", required_argument, NULL, 'k'},
		{"trials", required_argument, NULL, 'n'},
		{"static", no_argument, NULL, 's'},
		{"seed", required_argument, NULL, 'S'},
		{"table", required_argument, NULL, 't'},
		{"weight", required_argument, NULL, 'w'},
		BP_CLI_COMMON_LONGOPTS,
		{NULL, 0, NULL, 0}};
	int ch, have_weight = 0, have_pop = 0;
	memset(c, 0, sizeof *c);
	c->model = BP_STA_KNEE;
	c->share = BP_STA_SHARED;
	c->weight = 0.5;
	c->scale = 1;
	c->per = 1;
	c->spread.subject = BP_STA_SPREAD_SUBJECT;
	c->spread.coord = BP_STA_SPREAD_COORD;
	c->spread.offset = BP_STA_SPREAD_OFFSET;
	c->spread.shape = BP_STA_SPREAD_SHAPE;
	while ((ch = getopt_long(argc, argv, "ad:fhk:l:m:n:o:qR:sS:t:Vw:",
	                         longopts, NULL)) != -1) {
		switch (ch) {
		case 'a':
			c->artifacts = 1;
			break;
		case 'f':
			c->fixed = 1;
			break;
		case 'R':
			c->per = bp_opt_long_or_die("--realisation-trials", optarg, 1,
			                            1000000000L);
			have_pop = 1;
			break;
		case 'P':
			parse_spread(&c->spread, optarg);
			have_pop = 1;
			break;
		case 'd':
		{
			/* In the order of enum bp_sta_share. */
			static const char *const names[] = {"shared", "marker", NULL};
			c->share = (enum bp_sta_share)bp_opt_choice_or_die("--drivers", optarg,
			                                            names);
			break;
		}
		case 'F':
			c->first_trial = bp_opt_long_or_die("--first-trial", optarg, 0,
			                             1000000000L);
			break;
		case 'k':
			c->scale = bp_opt_double_or_die("--scale", optarg, 0, 1000);
			break;
		case 'l':
			c->mislocate = bp_opt_double_or_die("--mislocate", optarg, -90, 90);
			c->have_mislocate = 1;
			break;
		case 'm':
		{
			/* In the order of enum bp_sta_model. */
			static const char *const names[] = {"knee", "hip", "mix", NULL};
			c->model = (enum bp_sta_model)bp_opt_choice_or_die("--model", optarg,
			                                            names);
			break;
		}
		case 'n':
			c->trials = bp_opt_long_or_die("--trials", optarg, 1, 10000000L);
			break;
		case 's':
			c->is_static = 1;
			break;
		case 'S':
			c->seed = bp_opt_seed_or_die("--seed", optarg);
			c->have_seed = 1;
			break;
		case 't':
			c->table = optarg;
			break;
		case 'w':
			c->weight = bp_opt_double_or_die("--weight", optarg, 0, 1);
			have_weight = 1;
			break;
		default:
			bp_cli_common_option_or_exit(ch, optarg, &c->output, usage);
		}
	}
	bp_cli_operand_or_die(argc, argv, optind, &c->input);
	check_args_or_die(c, have_weight, have_pop);
}

/* What a table's columns are to stagen. */
struct layout {
	long fh[3], le[3], me[3];          /* femoral landmarks */
	long mc[3], lc[3], mm[3], lm[3];   /* tibial landmarks (if needed) */
	size_t nmov;                       /* markers moved */
	size_t *tab;                       /* their index in the table */
	long (*col)[3];                    /* their columns */
	int side;
};

static void need_point(struct bp_reader *r, const char *name, long idx[3],
                       const char *why)
{
	if (bp_reader_find_point(r, name, idx) != BP_OK)
		bp_fatal_at(bp_reader_name(r), bp_reader_line(r),
		            "landmark '%s' (%s.x, %s.y, %s.z) missing: %s", name,
		            name, name, name, why);
}

static void layout_make(struct layout *L, const struct cmdline *c,
                        struct bp_reader *r, const struct bp_sta_table *tab)
{
	struct bp_strv lm = BP_STRV_INIT;
	size_t i;
	int knee = c->model != BP_STA_HIP;

	memset(L, 0, sizeof *L);
	L->side = bp_reader_side_or_die(r, BP_RIGHT);
	if (c->is_static && !c->have_mislocate)
		return;
	need_point(r, "FH", L->fh, "the femur pose needs FH, LE, ME");
	need_point(r, "LE", L->le, "the femur pose needs FH, LE, ME");
	need_point(r, "ME", L->me, "the femur pose needs FH, LE, ME");
	if (c->is_static)
		return;
	if (knee) {
		const char *why = "the knee driver needs MC, LC, MM, LM";
		need_point(r, "MC", L->mc, why);
		need_point(r, "LC", L->lc, why);
		need_point(r, "MM", L->mm, why);
		need_point(r, "LM", L->lm, why);
	}
	bp_nomem_or_die(bp_strv_split_words(
	        &lm, bp_meta_get(bp_reader_meta(r), "landmarks")));
	L->tab = malloc(tab->n * sizeof *L->tab);
	L->col = malloc(tab->n * sizeof *L->col);
	if (!L->tab || !L->col)
		bp_fatal("out of memory");
	for (i = 0; i < tab->n; i++) {
		long idx[3];
		const char *nm = tab->m[i].name;
		if (bp_reader_find_point(r, nm, idx) != BP_OK)
			continue;
		if (bp_strv_find(&lm, nm) >= 0 || strcmp(nm, "FH") == 0 ||
		    strcmp(nm, "LE") == 0 || strcmp(nm, "ME") == 0) {
			bp_warn_at(bp_reader_name(r), bp_reader_line(r),
			           "'%s' is a landmark: not displaced", nm);
			continue;
		}
		L->tab[L->nmov] = i;
		memcpy(L->col[L->nmov], idx, sizeof idx);
		L->nmov++;
	}
	if (L->nmov == 0)
		bp_warn_at(bp_reader_name(r), bp_reader_line(r),
		           "no marker of the artifact table is in the stream: the "
		           "table passes unchanged");
	bp_strv_free(&lm);
}

static void layout_free(struct layout *L)
{
	free(L->tab);
	free(L->col);
}

static void get3(double p[3], const double *v, const long idx[3])
{
	p[0] = v[idx[0]];
	p[1] = v[idx[1]];
	p[2] = v[idx[2]];
}

/*
 * The femur pose and the drivers of the current row.  Returns 1 if the
 * frame is usable (femur frame defined, the model's drivers finite).
 */
static int frame_drivers(const struct cmdline *c, const struct layout *L,
                         const double *v, struct bp_pose *F, double *knee,
                         double *hip)
{
	double fh[3], le[3], me[3];
	get3(fh, v, L->fh);
	get3(le, v, L->le);
	get3(me, v, L->me);
	*knee = *hip = 0;
	if (!bp_vec_isfinite(fh) || !bp_vec_isfinite(le) ||
	    !bp_vec_isfinite(me) ||
	    bp_femur_frame(F, fh, le, me, L->side) != BP_OK)
		return 0;
	if (c->model != BP_STA_KNEE) {
		*hip = bp_sta_hip_flexion(F);
		if (!isfinite(*hip))
			return 0;
	}
	if (c->model != BP_STA_HIP) {
		double mc[3], lc[3], mm[3], lm[3];
		struct bp_pose Tb;
		struct bp_jcs j;
		get3(mc, v, L->mc);
		get3(lc, v, L->lc);
		get3(mm, v, L->mm);
		get3(lm, v, L->lm);
		if (bp_tibia_frame(&Tb, mc, lc, mm, lm, L->side) != BP_OK ||
		    bp_grood_suntay(&j, F, &Tb, L->side) != BP_OK ||
		    !isfinite(j.flexion))
			return 0;
		*knee = j.flexion;
	}
	return 1;
}

/* Metadata of an output table. */
static void out_meta(struct bp_meta *meta, const struct cmdline *c,
                     struct bp_reader *r, const char *prov, long trial,
                     const char *tabpath)
{
	bp_meta_init(meta);
	bp_meta_copy(meta, bp_reader_meta(r));
	bp_meta_setf(meta, "trial", "%ld", trial);
	if (c->is_static) {
		bp_meta_set(meta, "stagen.static", "no artifact (the upright "
		            "reference posture)");
		if (c->have_mislocate)
			bp_meta_setf(meta, "stagen.mislocate", "%.17g deg (LE, ME "
			             "about Y_f; positive: femoral frame rotated "
			             "internally)", c->mislocate);
	} else {
		bp_meta_set(meta, "stagen.table", tabpath);
		bp_meta_set(meta, "stagen.model", model_names[c->model]);
		bp_meta_set(meta, "stagen.drivers", share_names[c->share]);
		if (c->fixed && c->model == BP_STA_MIX && c->share == BP_STA_SHARED)
			bp_meta_setf(meta, "stagen.weight", "%.17g", c->weight);
		bp_meta_setf(meta, "stagen.scale", "%.17g", c->scale);
		if (c->share == BP_STA_MARKER || !c->fixed)
			bp_meta_setf(meta, "stagen.seed", "%llu",
			             (unsigned long long)c->seed);
		if (c->fixed) {
			bp_meta_set(meta, "stagen.pattern", "fixed: the table's "
			            "means and SDs exactly");
		} else {
			bp_meta_setf(meta, "stagen.pattern", "population: amplitude "
			             "log-SD %.9g (realisation), %.9g (coordinate); "
			             "offset SD %.9g table SD; shape SD %.9g; %ld "
			             "trial%s a realisation", c->spread.subject,
			             c->spread.coord, c->spread.offset,
			             c->spread.shape, c->per, c->per == 1 ? "" : "s");
			bp_meta_setf(meta, "realisation", "%ld", trial / c->per);
		}
		bp_meta_set(meta, "stagen.sd-divisor", "n - 1");
	}
	if (c->artifacts)
		bp_meta_set(meta, "stagen.artifacts", "displacement of each marker "
		            "in the femoral anatomical frame (X anterior, Y "
		            "proximal, Z right), mm; knee, hip: the drivers, deg");
	bp_meta_add(meta, "provenance", prov);
}

/* A static table: markers unchanged, LE and ME mislocated if asked. */
static void static_table(const struct cmdline *c, struct bp_reader *r,
                         struct bp_writer *w, const char *prov, long trial,
                         const struct layout *L)
{
	struct bp_meta meta;
	size_t i, nc = bp_reader_ncols(r);
	const char **names = malloc(nc * sizeof *names);
	unsigned long bad = 0;
	if (!names)
		bp_fatal("out of memory");
	for (i = 0; i < nc; i++)
		names[i] = bp_reader_colname(r, i);
	out_meta(&meta, c, r, prov, trial, NULL);
	bp_writer_begin(w, bp_reader_kind(r), &meta, nc, names);
	while (bp_reader_row_or_die(r)) {
		double *v = bp_reader_values(r);
		if (c->have_mislocate && c->mislocate != 0) {
			double fh[3], le[3], me[3];
			get3(fh, v, L->fh);
			get3(le, v, L->le);
			get3(me, v, L->me);
			if (bp_sta_mislocate(le, me, fh, c->mislocate, L->side) ==
			    BP_OK) {
				for (i = 0; i < 3; i++) {
					v[L->le[i]] = le[i];
					v[L->me[i]] = me[i];
				}
			} else {
				for (i = 0; i < 3; i++)
					v[L->le[i]] = v[L->me[i]] = NAN;
				if (++bad <= MAX_FRAME_WARNINGS)
					bp_warn_at(bp_reader_name(r), bp_reader_line(r),
					           "cannot mislocate: FH, LE, ME "
					           "undefined or degenerate (LE, ME "
					           "written NaN)");
			}
		}
		bp_writer_row_from(w, v, nc, r);
	}
	bp_writer_end(w);
	bp_meta_free(&meta);
	free(names);
}

/* Skip (1) or parse again (0) every column but the landmarks'. */
static void skip_but_landmarks(struct bp_reader *r, const struct layout *L,
                               int skip)
{
	const long *lm[7] = {L->fh, L->le, L->me, L->mc, L->lc, L->mm, L->lm};
	size_t i, nc = bp_reader_ncols(r);
	int j, k;
	for (i = 0; i < nc; i++)
		bp_reader_skip(r, i, skip);
	for (j = 0; j < 7; j++)
		for (k = 0; k < 3; k++)
			if (lm[j][k] >= 0 && (size_t)lm[j][k] < nc)
				bp_reader_skip(r, (size_t)lm[j][k], 0);
}

/* One table with artifacts: pass 1 (drivers' statistics), rewind, pass 2. */
/* Pass 1: the drivers' statistics over the usable frames of the table,
 * from the landmark columns alone (the others are not parsed). */
static void driver_stats(const struct cmdline *c, struct bp_reader *r,
                         const struct layout *L, struct bp_sta_stats *st)
{
	bp_sta_stats_init(st);
	skip_but_landmarks(r, L, 1);
	while (bp_reader_row_or_die(r)) {
		struct bp_pose F;
		double k, h;
		if (frame_drivers(c, L, bp_reader_values(r), &F, &k, &h))
			bp_sta_stats_add(st, k, h);
	}
	skip_but_landmarks(r, L, 0);
	bp_reader_rewind_or_die(r);
}

/* No waveform of unit SD: say which driver does not vary (or that the
 * two cancel in the mix), and what to do. */
static void no_wave_die(const struct cmdline *c, const struct bp_reader *r,
                        const struct bp_sta_stats *st)
{
	/* as bp_sta_wave_make(): below 1e-9 deg SD a driver is constant */
	int kv = st->n >= 2 && sqrt(st->m2k / (double)(st->n - 1)) > 1e-9;
	int hv = st->n >= 2 && sqrt(st->m2h / (double)(st->n - 1)) > 1e-9;
	const char *f = bp_reader_name(r);
	long l = bp_reader_line(r);
	if (c->model != BP_STA_HIP && !kv)
		bp_fatal_at(f, l, "the knee driver (knee flexion) does not vary "
		            "over the %lu usable frames of the table: no waveform "
		            "of unit SD (a static trial? use --static)", st->n);
	if (c->model != BP_STA_KNEE && !hv)
		bp_fatal_at(f, l, "--model %s needs the hip driver (the thigh's "
		            "angle to the vertical), which does not vary over the "
		            "%lu usable frames of the table (a trial without hip "
		            "flexion, such as fblgen --no-hip?): use --model knee",
		            model_names[c->model], st->n);
	bp_fatal_at(f, l, "the knee and hip drivers cancel in the mix (they "
	            "are perfectly correlated over the %lu usable frames of the "
	            "table): no waveform of unit SD: change --weight or use "
	            "--model knee", st->n);
}

/* The waveforms of trial and its coordinates' means and SDs (co): every
 * table marker draws its weights, present or not, so that a marker's
 * artifact does not depend on the others.  With --fixed the table's
 * means and SDs and the drivers' weights drawn per trial; else
 * realisation trial / T of the population. */
static struct bp_sta_wave *make_waves(const struct cmdline *c,
                                      const struct bp_reader *r,
                                      struct bp_rng *rng, long trial,
                                      const struct layout *L,
                                      const struct bp_sta_table *tab,
                                      const struct bp_sta_stats *st,
                                      struct bp_sta_coord *co)
{
	struct bp_sta_wave *wave = malloc((tab->n * 3 + 1) * sizeof *wave);
	size_t i;
	if (!wave)
		bp_fatal_nomem();
	if (c->fixed) {
		bp_rng_reseed(rng, bp_seed_derive(c->seed, "stagen",
		                                  (uint64_t)trial));
		for (i = 0; i < tab->n * 3; i++) {
			bp_sta_weights(&co[i].wk, &co[i].wh, c->model, c->share,
			               c->weight, rng);
			co[i].beta = 0;
			co[i].mean = tab->m[i / 3].mean[i % 3];
			co[i].sd = tab->m[i / 3].sd[i % 3];
		}
	} else {
		bp_rng_reseed(rng, bp_seed_derive(c->seed, "stagen-realisation",
		                                  (uint64_t)(trial / c->per)));
		bp_sta_realise(co, tab, c->model, c->share, &c->spread, rng);
	}
	for (i = 0; i < tab->n * 3; i++)
		if (bp_sta_wave_shaped(&wave[i], st, co[i].wk, co[i].wh,
		                       co[i].beta) != BP_OK && L->nmov > 0)
			no_wave_die(c, r, st);
	return wave;
}

/* Output columns: the input's, or with --artifacts frame, time, knee, hip
 * and the artifact of each marker moved. */
static void out_columns(const struct cmdline *c, const struct bp_reader *r,
                        const struct layout *L,
                        const struct bp_sta_table *tab, struct bp_strv *out)
{
	size_t i, j;
	if (!c->artifacts) {
		for (i = 0; i < bp_reader_ncols(r); i++)
			bp_nomem_or_die(bp_strv_push(out, bp_reader_colname(r, i)));
		return;
	}
	bp_nomem_or_die(bp_strv_push(out, "frame"));
	bp_nomem_or_die(bp_strv_push(out, "time"));
	bp_nomem_or_die(bp_strv_push(out, "knee"));
	bp_nomem_or_die(bp_strv_push(out, "hip"));
	for (i = 0; i < L->nmov; i++)
		for (j = 0; j < 3; j++) {
			const char *nm = tab->m[L->tab[i]].name;
			size_t n = strlen(nm);
			char *col = malloc(n + 3);
			if (!col)
				bp_fatal_nomem();
			memcpy(col, nm, n);
			col[n] = '.';
			col[n + 1] = "xyz"[j];
			col[n + 2] = '\0';
			bp_nomem_or_die(bp_strv_push(out, col));
			free(col);
		}
}

/* The artifact of marker i of the layout at the drivers k, h: in the
 * femur frame (NaN without a femur pose). */
static void artifact(const struct cmdline *c, const struct layout *L,
                     const struct bp_sta_coord *co,
                     const struct bp_sta_wave *wave, size_t i, int okf,
                     double k, double h, double mirror, double a[3])
{
	size_t j;
	for (j = 0; j < 3; j++) {
		size_t q = 3 * L->tab[i] + j;
		double z = bp_sta_wave_eval(&wave[q], k, h);
		a[j] = c->scale * (co[q].mean + co[q].sd * z);
	}
	a[2] *= mirror;
	if (!okf)
		a[0] = a[1] = a[2] = NAN;
}

/* Pass 2: every row, with its markers displaced (or, with --artifacts,
 * the drivers and the artifacts). */
static void displace_rows(const struct cmdline *c, struct bp_reader *r,
                          struct bp_writer *w, const struct layout *L,
                          const struct bp_sta_table *tab,
                          const struct bp_sta_coord *co,
                          const struct bp_sta_wave *wave)
{
	size_t i, j, nc = bp_reader_ncols(r);
	unsigned long bad = 0;
	double mirror = L->side == tab->side ? 1 : -1;
	long tcol = bp_reader_find(r, "time"), fcol = bp_reader_find(r, "frame");
	while (bp_reader_row_or_die(r)) {
		double *v = bp_reader_values(r);
		struct bp_pose F;
		double k, h;
		int okf = frame_drivers(c, L, v, &F, &k, &h);
		if (!okf && L->nmov > 0 && ++bad <= MAX_FRAME_WARNINGS)
			bp_warn_at(bp_reader_name(r), bp_reader_line(r),
			           "femur pose or driver undefined (landmarks "
			           "missing or degenerate): thigh markers written "
			           "NaN");
		if (c->artifacts) {
			bp_writer_num(w, fcol >= 0 ? v[fcol] : NAN);
			bp_writer_num(w, tcol >= 0 ? v[tcol] : NAN);
			bp_writer_num(w, okf && c->model != BP_STA_HIP ? k : NAN);
			bp_writer_num(w, okf && c->model != BP_STA_KNEE ? h : NAN);
		}
		for (i = 0; i < L->nmov; i++) {
			double a[3], d[3];
			artifact(c, L, co, wave, i, okf, k, h, mirror, a);
			if (c->artifacts) {
				for (j = 0; j < 3; j++)
					bp_writer_num(w, a[j]);
				continue;
			}
			bp_mat_vec(d, F.R, a);
			for (j = 0; j < 3; j++)
				v[L->col[i][j]] = okf ? v[L->col[i][j]] + d[j] : NAN;
		}
		if (c->artifacts)
			bp_writer_endrow(w);
		else
			bp_writer_row_from(w, v, nc, r);
	}
	if (bad > MAX_FRAME_WARNINGS)
		bp_warn_at(bp_reader_name(r), bp_reader_line(r),
		           "%lu frames in all without a femur pose or driver", bad);
}

static void artifact_table(const struct cmdline *c, struct bp_reader *r,
                           struct bp_writer *w, struct bp_rng *rng,
                           const char *prov, long trial, const struct layout *L,
                           const struct bp_sta_table *tab, const char *tabpath)
{
	struct bp_meta meta;
	struct bp_sta_stats st;
	struct bp_sta_wave *wave;
	struct bp_sta_coord *co = malloc((tab->n * 3 + 1) * sizeof *co);
	struct bp_strv out = BP_STRV_INIT;
	if (!co)
		bp_fatal_nomem();
	driver_stats(c, r, L, &st);
	wave = make_waves(c, r, rng, trial, L, tab, &st, co);
	out_columns(c, r, L, tab, &out);
	out_meta(&meta, c, r, prov, trial, tabpath);
	bp_writer_begin(w, c->artifacts ? "artifacts" : bp_reader_kind(r), &meta,
	                out.n, (const char *const *)out.v);
	displace_rows(c, r, w, L, tab, co, wave);
	bp_writer_end(w);
	bp_meta_free(&meta);
	bp_strv_free(&out);
	free(wave);
	free(co);
}

int main(int argc, char **argv)
{
	struct cmdline c;
	struct bp_reader *r;
	struct bp_writer *w;
	struct bp_rng *rng;
	struct bp_sta_table tab = {0, NULL, BP_RIGHT};
	char *prov, *tabpath = NULL;

	bp_cli_init(argv[0]);
	parse_args(&c, argc, argv);
	prov = bp_cli_provenance_or_die(argc, argv);
	if (!c.is_static) {
		struct bp_error err;
		if (!c.table) {
			if (bp_sta_default_table_path(&tabpath, &err) != BP_OK)
				bp_fatal_error(&err);
		} else if (!(tabpath = strdup(c.table))) {
			bp_fatal("out of memory");
		}
		bp_input_note_or_die(tabpath);
		if (bp_sta_table_load(&tab, tabpath, &err) != BP_OK)
			bp_fatal_error(&err);
		if ((c.share == BP_STA_MARKER || !c.fixed) && !c.have_seed) {
			c.seed = bp_cli_seed_auto();
		}
	}
	r = bp_reader_open_or_die(c.input, c.is_static && !c.trials
	                                       ? 0 : BP_READ_REWINDABLE);
	w = bp_writer_open_or_die(c.output);
	rng = bp_rng_new(1);
	if (!rng)
		bp_fatal("out of memory");

	bp_reader_next_table_or_die(r);
	do {
		struct layout L;
		long k, ntab = c.trials ? c.trials : 1;
		bp_reader_expect_kind_or_die(r, "markers");
		if (c.trials)   /* before any trial is written */
			bp_reader_single_table_or_die(r, "--trials");
		layout_make(&L, &c, r, &tab);
		for (k = 0; k < ntab; k++) {
			long trial = c.trials ? c.first_trial + k
			                      : bp_reader_trial_or_die(r, c.first_trial);
			if (k)
				bp_reader_rewind_or_die(r);
			if (c.is_static)
				static_table(&c, r, w, prov, trial, &L);
			else
				artifact_table(&c, r, w, rng, prov, trial, &L, &tab,
				               tabpath);
		}
		layout_free(&L);
	} while (bp_reader_another_table_or_die(r, c.trials));

	bp_rng_free(rng);
	bp_reader_close(r);
	bp_sta_table_free(&tab);
	free(tabpath);
	free(prov);
	bp_writer_close_or_die(w);
	return BP_EXIT_OK;
}
