/*
 * poseest - bone pose estimation with anatomical landmark calibration: from
 * the trajectories of a segment's marker cluster and a static (reference)
 * configuration, estimate the pose of a technical frame at every frame
 * (geometric, SVD, PCTu or PCTa) and carry the segment's anatomical
 * landmarks, calibrated in the static posture, with it.  See poseest(1).
 *
 * The estimation itself is the library's estimator object (estimate.h):
 * this program plans the columns of each table, feeds the estimator one
 * frame at a time, writes the landmarks it carries and reports what could
 * not be estimated.
 */
#include "bpprog.h"
#include "bonepose/estimate.h"
#include "linalg.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/*
 * The default residual limit, mm.  A marker exported as 0 0 0 (a gap) or
 * swapped with another pulls the fit by hundreds of mm (about 420 mm RMS
 * on a walking trial); the paper's soft tissue artifacts, up to several
 * times their published amplitudes, stay below a few tens (measured: see
 * poseest(1)), so a frame beyond this is a fault of the data.
 */
#define POSEEST_MAX_RESIDUAL 100
#define BP_STR_(x) #x
#define BP_STR(x) BP_STR_(x)

static void usage(void)
{
	printf(
"Usage: poseest [OPTION]... --static=FILE [FILE]\n"
"Estimate the pose of a segment's technical frame from its marker cluster\n"
"and carry the segment's anatomical landmarks, calibrated in the static\n"
"posture, with it.  Reads a marker stream (FILE or standard input) and\n"
"writes it with the landmark columns replaced by their estimates.\n"
"\n"
"  -m, --method=NAME     geometric, svd, pctu or pcta [svd]\n"
"  -s, --static=FILE     the reference: cluster markers and landmarks in the\n"
"                        static posture (mean of the first table's rows)\n"
"  -c, --cluster=LIST    cluster markers: comma-separated names or globs, or\n"
"                        a '# cluster.NAME:' name of the metadata\n"
"                        [geometric: the --roles; else '# cluster.SEG:';\n"
"                        pelvis: LASI,RASI,LPSI,RPSI; else ATH*,LTH*,PTH*]\n"
"  -l, --landmarks=LIST  landmarks to estimate [the '# segment.SEG:' points\n"
"                        that '# landmarks:' names; femur: FH,LE,ME;\n"
"                        tibia: MC,LC,MM,LM; pelvis: RHJC,LHJC]\n"
"  -g, --segment=SEG     the segment (femur, tibia, pelvis, any name)\n"
"                        [femur]\n"
"  -w, --weights=LIST    svd: NAME=W,... marker weights [all 1]\n"
"  -r, --roles=A,B,C,D   geometric: the markers in the roles of ATH1, ATH2,\n"
"                        LTH3, PTH1 [ATH1,ATH2,LTH3,PTH1]\n"
"  -M, --pcta-min=N      pcta: the fewest cluster markers accepted [5]\n"
"      --pcta-start=FROM pcta: each frame's minimisation starts from unit\n"
"                        masses, or from the previous frame's [unit]\n"
"  -L, --linalg=NAME     the 3x3 SVD and eigensolver: native (Jacobi) or\n"
"                        lapack (dgesvd, dsyev: the reference) [native]\n"
"      --max-residual=MM a frame whose RMS residual (the static cluster\n"
"                        carried by the estimate, against the markers) is\n"
"                        above MM is written NaN with a warning; 0: no\n"
"                        limit [" BP_STR(POSEEST_MAX_RESIDUAL) "]\n"
"  -p, --pose=FILE       also write the technical frame's pose stream\n"
"  -R, --residual        add diagnostic columns poseest.SEG.NAME, NAME: rms,\n"
"                        nused; PCT: eig1-3, close; PCTa: pcta_resid,\n"
"                        pcta_evals\n"
BP_HELP_OUTPUT("")
BP_HELP_QUIET("", "warnings")
BP_HELP_END("")
"\n"
"A frame that cannot be solved is written NaN with a warning; the stream\n"
"goes on.  See poseest(1), bonepose(7).\n");
	exit(BP_EXIT_OK);
}

struct cmdline {
	enum bp_est_method method;
	const struct bp_est_method_info *mi;  /* the method's row */
	struct bp_est_opts eo;  /* the estimator's options, but the weights */
	const char *static_path, *cluster, *landmarks, *segment, *weights;
	const char *roles, *pose_path, *output, *input;
	int residual;
	long pcta_min;
	int pcta_warm;   /* --pcta-start previous */
	double max_residual;  /* mm; 0: no limit */
	const char *pcta_opt;  /* the last of --pcta-min, --pcta-start given */
	int linalg_given;      /* --linalg */
	enum bp_linalg linalg; /* --linalg */
};

enum { O_PCTA_START = 256, O_MAX_RESIDUAL };

static void check_args(struct cmdline *c);

static void parse_args(struct cmdline *c, int argc, char **argv)
{
	static const struct option longopts[] = {
		{"cluster", required_argument, NULL, 'c'},
		{"segment", required_argument, NULL, 'g'},
		{"landmarks", required_argument, NULL, 'l'},
		{"linalg", required_argument, NULL, 'L'},
		{"max-residual", required_argument, NULL, O_MAX_RESIDUAL},
		{"method", required_argument, NULL, 'm'},
		{"pcta-min", required_argument, NULL, 'M'},
		{"pcta-start", required_argument, NULL, O_PCTA_START},
		{"pose", required_argument, NULL, 'p'},
		{"residual", no_argument, NULL, 'R'},
		{"roles", required_argument, NULL, 'r'},
		{"static", required_argument, NULL, 's'},
		{"weights", required_argument, NULL, 'w'},
		BP_CLI_COMMON_LONGOPTS,
		{NULL, 0, NULL, 0}};
	int ch;
	memset(c, 0, sizeof *c);
	c->method = BP_EST_SVD;
	c->segment = "femur";
	c->pcta_min = BP_EST_PCTA_MIN;
	c->max_residual = POSEEST_MAX_RESIDUAL;
	while ((ch = getopt_long(argc, argv, "c:g:hL:l:M:m:o:p:qRr:s:Vw:", longopts,
	                         NULL)) != -1) {
		switch (ch) {
		case O_MAX_RESIDUAL:
			c->max_residual = bp_opt_double_or_die("--max-residual",
			                                       optarg, 0, 1e12);
			break;
		case 'c':
			c->cluster = optarg;
			break;
		case 'g':
			c->segment = optarg;
			break;
		case 'l':
			c->landmarks = optarg;
			break;
		case 'L':
		{
			/* In the order of enum bp_linalg. */
			static const char *const names[] = {"native", "lapack", NULL};
			c->linalg = (enum bp_linalg)bp_opt_choice_or_die(
			        "--linalg", optarg, names);
			c->linalg_given = 1;
			break;
		}
		case 'M':
			c->pcta_min = bp_opt_long_or_die("--pcta-min", optarg, 3, 1000000);
			c->pcta_opt = "--pcta-min";
			break;
		case 'm':
			c->method = (enum bp_est_method)bp_opt_choice_or_die(
			        "--method", optarg, bp_est_method_names());
			break;
		case O_PCTA_START: {
			static const char *const names[] = {"unit", "previous",
			                                    NULL};
			c->pcta_warm = bp_opt_choice_or_die("--pcta-start", optarg, names);
			c->pcta_opt = "--pcta-start";
			break;
		}
		case 'p':
			c->pose_path = optarg;
			break;
		case 'R':
			c->residual = 1;
			break;
		case 'r':
			c->roles = optarg;
			break;
		case 's':
			c->static_path = optarg;
			break;
		case 'w':
			c->weights = optarg;
			break;
		default:
			bp_cli_common_option_or_exit(ch, optarg, &c->output, usage);
		}
	}
	bp_cli_operand_or_die(argc, argv, optind, &c->input);
	check_args(c);
}

/* The items of a comma list as prose, "A, B and C" (and: the last
 * separator, " and " or ", "), into buf. */
static const char *prose(char *buf, size_t len, const char *list,
                         const char *and)
{
	const char *last = strrchr(list, ',');
	size_t o = 0, i;
	for (i = 0; list[i] && o + 8 < len; i++) {
		if (list[i] != ',') {
			buf[o++] = list[i];
			continue;
		}
		o += (size_t)snprintf(buf + o, len - o, "%s",
		                      list + i == last ? and : ", ");
	}
	buf[o < len ? o : len - 1] = '\0';
	return buf;
}

/* An option of some methods only: "OPT applies to --method=A, B and C
 * only" unless the method has the capability (a flag of
 * bp_est_method_info, or ROLES: a method of fixed roles). */
#define ROLES (1u << 16)
static unsigned capabilities(enum bp_est_method m)
{
	const struct bp_est_method_info *mi = bp_est_method_info(m);
	return mi->flags | (mi->roles ? ROLES : 0);
}

static void applies_or_die(const char *opt, enum bp_est_method m, unsigned cap)
{
	const char *const *names = bp_est_method_names();
	char list[256] = "", buf[256];
	size_t k, o = 0;
	if (capabilities(m) & cap)
		return;
	for (k = 0; names[k]; k++)
		if (capabilities((enum bp_est_method)k) & cap)
			o += (size_t)snprintf(list + o, sizeof list - o, "%s%s",
			                      o ? "," : "", names[k]);
	bp_fatal_usage("%s applies to --method=%s only", opt,
	               prose(buf, sizeof buf, list, " and "));
}

/* What the options say together: the static given, options of a method
 * only with it, roles naming four markers, a segment name; and the
 * estimator's options. */
static void check_args(struct cmdline *c)
{
	c->mi = bp_est_method_info(c->method);
	if (!c->static_path)
		bp_fatal_usage("--static=FILE is required (the reference "
		               "configuration)");
	if (c->weights)
		applies_or_die("--weights", c->method, BP_EST_WEIGHTED);
	if (c->weights) /* checked now, before any input is read */
		bp_opt_weights_check_or_die("--weights", c->weights);
	if (c->roles)
		applies_or_die("--roles", c->method, ROLES);
	if (c->pcta_opt)
		applies_or_die(c->pcta_opt, c->method, BP_EST_MASSES);
	if (c->linalg_given)
		applies_or_die("--linalg", c->method, BP_EST_LINALG);
	if (c->mi->roles && c->roles && c->cluster)
		bp_fatal_usage("--method=%s: give --roles or --cluster, not both",
		               c->mi->name);
	if (c->roles) {
		/* one marker a role: a name twice is no cluster */
		struct bp_strv rv = BP_STRV_INIT;
		const char *d;
		char buf[256];
		int st = bp_strv_split_list(&rv, c->roles);
		bp_nomem_or_die(st == BP_ENOMEM ? st : BP_OK);
		d = bp_names_dup((const char *const *)rv.v, rv.n, &st);
		bp_nomem_or_die(st);
		if (d)
			bp_fatal_usage("--roles names '%s' twice: the roles of %s "
			               "need %zu markers", d,
			               prose(buf, sizeof buf, c->mi->roles, " and "),
			               c->mi->nmarkers);
		bp_strv_free(&rv);
	}
	if (!*c->segment || strpbrk(c->segment, " \t.,"))
		bp_fatal_usage("--segment: invalid name '%s'", c->segment);
	bp_est_opts_default(&c->eo);
	c->eo.method = c->method;
	c->eo.pcta_min = (size_t)c->pcta_min;
	c->eo.pcta.warm = c->pcta_warm;
	c->eo.diagnostics = c->residual;
	if (c->max_residual > 0)
		c->eo.max_rms = c->max_residual;
	c->eo.linalg = c->linalg;
}

/* ---- per table: the cluster, the landmarks, the columns ------------- */

struct table {
	struct bp_strv cl;    /* cluster markers */
	long (*clidx)[3];     /* their columns */
	double *x;            /* their static positions, cl.n x 3 */
	double *w;            /* their SVD weights */
	struct bp_strv lm;    /* landmarks */
	long (*lmout)[3];     /* their output columns */
	double *lmloc;        /* in the static technical frame, lm.n x 3 */
	struct bp_est *est;   /* the estimator, calibrated on the static */
	struct bp_strv out;   /* output columns: the input's, new landmark
	                         columns, diagnostics */
	size_t nin;           /* input columns */
	size_t nres;          /* diagnostic columns (0 without --residual) */
	long framecol, timecol;
	double max_rms;       /* the residual limit, mm (0: none) */
};

/* The cluster (bp_cluster_or_die()): --cluster, or the geometric
 * method's --roles; without them the segment's own '# cluster.SEG:' list
 * when the metadata has one (jointfit writes '# cluster.pelvis:'), else
 * the conventional names: the pelvis's LASI,RASI,LPSI,RPSI, the paper's
 * thigh cluster for any other segment. */
static void resolve_cluster(const struct cmdline *c, struct bp_reader *r,
                            const struct bp_static *s, struct table *t)
{
	const char *file = bp_reader_name(r);
	const char *list = c->cluster, *opt = "--cluster", *dflt = NULL;
	long line = bp_reader_line(r);
	char own[256], from[512], buf[256];
	snprintf(own, sizeof own, "cluster.%s", c->segment);
	if (c->mi->roles && !list && c->roles) {
		list = c->roles;
		opt = "--roles";
	}
	if (list) {
		snprintf(from, sizeof from, "%s %s", opt, list);
	} else if (bp_meta_get(bp_reader_meta(r), own) ||
	           bp_meta_get(&s->meta, own)) {
		list = dflt = c->segment;
		snprintf(from, sizeof from, "the metadata's '# %s:'", own);
	} else {
		list = dflt = c->mi->roles ? c->mi->roles
		              : strcmp(c->segment, "pelvis") == 0
		                      ? "LASI,RASI,LPSI,RPSI"
		                      : "ATH*,LTH*,PTH*";
		snprintf(from, sizeof from, "the default %s of %s%s, the metadata "
		         "having no '# %s:'; give --cluster%s", list,
		         c->mi->roles ? "--method=" : "segment ",
		         c->mi->roles ? c->mi->name : c->segment, own,
		         c->mi->roles ? " or --roles" : "");
	}
	bp_cluster_or_die(r, s, list, opt, "cluster", dflt ? from : NULL, &t->cl);
	if (c->mi->nmarkers && t->cl.n != c->mi->nmarkers)
		bp_fatal_at(file, line, "--method=%s needs exactly %zu markers "
		            "(roles of %s), got %zu (from %s)", c->mi->name,
		            c->mi->nmarkers, prose(buf, sizeof buf, c->mi->roles,
		                                   ", "), t->cl.n, from);
	if (t->cl.n < 3)
		bp_fatal_at(file, line, "the cluster has %zu markers, at least 3 "
		            "are needed (from %s)", t->cl.n, from);
	if (t->cl.n < bp_est_min_markers(&c->eo))
		bp_fatal_at(file, line, "--method=%s needs at least %zu cluster "
		            "markers, got %zu%s%s%s", c->mi->name,
		            bp_est_min_markers(&c->eo), t->cl.n,
		            c->mi->few ? ": " : "", c->mi->few ? c->mi->few : "",
		            c->mi->flags & BP_EST_MASSES ? ", or --pcta-min" : "");
}

/* The cluster's columns, static positions and --weights. */
static void cluster_data(const struct cmdline *c, struct bp_reader *r,
                         const struct bp_static *s, struct table *t)
{
	struct bp_strv wl;
	double *wv;
	size_t i, n = t->cl.n;
	t->clidx = malloc(n * sizeof *t->clidx);
	t->x = malloc(3 * n * sizeof *t->x);
	t->w = malloc(n * sizeof *t->w);
	if (!t->clidx || !t->x || !t->w)
		bp_fatal_nomem();
	for (i = 0; i < n; i++) {
		bp_reader_find_point(r, t->cl.v[i], t->clidx[i]);
		bp_vec_copy(t->x + 3 * i,
		            bp_static_point_or_die(s, t->cl.v[i], "cluster marker"));
		t->w[i] = 1;
	}
	if (!c->weights)
		return;
	bp_opt_weights_or_die("--weights", c->weights, &wl, &wv);
	for (i = 0; i < wl.n; i++) {
		long k = bp_strv_find(&t->cl, wl.v[i]);
		if (k < 0)
			bp_fatal_at(bp_reader_name(r), bp_reader_line(r),
			            "--weights: '%s' is not a cluster marker",
			            wl.v[i]);
		t->w[k] = wv[i];
	}
	bp_strv_free(&wl);
	free(wv);
}

/* The landmarks to estimate (bp_landmarks_or_die()): --landmarks, else
 * the '# segment.SEG:' points that '# landmarks:' names, the segment's
 * usual ones if the metadata has no such list. */
static void resolve_landmarks(const struct cmdline *c, struct bp_reader *r,
                              const struct bp_static *s, struct table *t)
{
	const char *def = strcmp(c->segment, "femur") == 0   ? "FH LE ME"
	                  : strcmp(c->segment, "tibia") == 0  ? "MC LC MM LM"
	                  : strcmp(c->segment, "pelvis") == 0 ? "RHJC LHJC"
	                                                      : NULL;
	if (bp_landmarks_or_die(r, s, c->segment, c->landmarks, "--landmarks",
	                        def, &t->lm) == 0)
		bp_fatal_at(bp_reader_name(r), bp_reader_line(r),
		            "no landmarks of segment '%s' found in the metadata "
		            "('# segment.%s:' and '# landmarks:'): give --landmarks",
		            c->segment, c->segment);
}

/* The estimator of the table, calibrated on the static, and the landmarks
 * in its static technical frame. */
static void calibrate(const struct cmdline *c, const struct bp_static *s,
                      struct table *t)
{
	struct bp_est_opts o = c->eo;
	struct bp_error err;
	size_t i;
	o.weights = t->w;
	t->max_rms = c->max_residual;
	if (bp_est_create(&t->est, &o, t->x, t->cl.n, &err) != BP_OK)
		bp_fatal_at(s->path, 0, "%s", err.msg);
	t->lmloc = malloc(3 * t->lm.n * sizeof *t->lmloc + 1);
	if (!t->lmloc)
		bp_fatal_nomem();
	for (i = 0; i < t->lm.n; i++)
		bp_est_local(t->est, bp_static_point_or_die(s, t->lm.v[i], "landmark"),
		             t->lmloc + 3 * i);
}

/* "NAME.x", "NAME.y", "NAME.z" for k = 0, 1, 2 ("poseest.SEG.NAME" and
 * others alike): a + b + c into the output columns. */
static void add_column(struct bp_strv *out, const char *a, const char *b,
                       const char *c)
{
	size_t la = strlen(a), lb = strlen(b), lc = strlen(c);
	char *s = malloc(la + lb + lc + 1);
	if (!s)
		bp_fatal_nomem();
	memcpy(s, a, la);
	memcpy(s + la, b, lb);
	memcpy(s + la + lb, c, lc + 1);
	bp_nomem_or_die(bp_strv_push(out, s));
	free(s);
}

/* Output columns: the input's, then landmarks absent from it, then the
 * diagnostics poseest.SEG.NAME (so that one stream can carry those of the
 * femur and the tibia). */
static void plan_columns(const struct cmdline *c, struct bp_reader *r,
                         struct table *t)
{
	const char *file = bp_reader_name(r);
	char seg[300];
	size_t i, k;
	t->nin = bp_reader_ncols(r);
	for (i = 0; i < t->nin; i++)
		bp_nomem_or_die(bp_strv_push(&t->out, bp_reader_colname(r, i)));
	t->lmout = malloc((t->lm.n + 1) * sizeof *t->lmout);
	if (!t->lmout)
		bp_fatal_nomem();
	for (i = 0; i < t->lm.n; i++) {
		if (bp_reader_find_point(r, t->lm.v[i], t->lmout[i]) == BP_OK)
			continue;
		for (k = 0; k < 3; k++) {
			add_column(&t->out, t->lm.v[i], ".", k == 0 ? "x"
			                                     : k == 1 ? "y" : "z");
			if (bp_reader_find(r, t->out.v[t->out.n - 1]) >= 0)
				bp_fatal_at(file, bp_reader_line(r),
				            "landmark '%s' has only some of its "
				            "x, y, z columns", t->lm.v[i]);
			t->lmout[i][k] = (long)t->out.n - 1;
		}
	}
	t->nres = c->residual ? c->mi->ndiag : 0;
	snprintf(seg, sizeof seg, "%s.", c->segment);
	for (i = 0; i < t->nres; i++) {
		add_column(&t->out, "poseest.", seg, bp_est_diag_names[i]);
		if (bp_reader_find(r, t->out.v[t->out.n - 1]) >= 0)
			bp_fatal_at(file, bp_reader_line(r),
			            "the input has a column '%s' already "
			            "(poseest run twice on one segment?)",
			            t->out.v[t->out.n - 1]);
	}
	t->framecol = bp_reader_find(r, "frame");
	t->timecol = bp_reader_find(r, "time");
}

static void table_free(struct table *t)
{
	bp_strv_free(&t->cl);
	bp_strv_free(&t->lm);
	bp_strv_free(&t->out);
	free(t->clidx);
	free(t->x);
	free(t->w);
	free(t->lmout);
	free(t->lmloc);
	bp_est_free(t->est);
}

/* ---- the outputs of one table ---------------------------------------- */

struct outputs {
	struct bp_writer *w, *pw;
	const char *prov;
};

/* The metadata key "poseest.SEG.NAME" of the segment's record (the
 * segment's name has no '.', blank or ','); the buffer of one call. */
static const char *seg_key(const struct cmdline *c, const char *name)
{
	static char key[512];
	snprintf(key, sizeof key, "poseest.%s.%s", c->segment, name);
	return key;
}

/* The pose stream's header: frame, time, then SEG.ox ... SEG.r33. */
static void begin_pose(const struct cmdline *c, const struct table *t,
                       struct bp_meta *meta, struct bp_writer *pw)
{
	static const char *const suffix[12] = {"ox",  "oy",  "oz",  "r11",
	                                       "r12", "r13", "r21", "r22",
	                                       "r23", "r31", "r32", "r33"};
	struct bp_strv pn = BP_STRV_INIT;
	size_t k;
	if (t->framecol >= 0)
		bp_nomem_or_die(bp_strv_push(&pn, "frame"));
	if (t->timecol >= 0)
		bp_nomem_or_die(bp_strv_push(&pn, "time"));
	for (k = 0; k < 12; k++)
		add_column(&pn, c->segment, ".", suffix[k]);
	bp_meta_setf(meta, seg_key(c, "frame"), "technical frame of %s (%s)",
	             c->segment, c->mi->frame);
	bp_writer_begin(pw, "pose", meta, pn.n, (const char *const *)pn.v);
	bp_strv_free(&pn);
}

static void begin_outputs(const struct cmdline *c, struct bp_reader *r,
                          const struct bp_static *s, const struct table *t,
                          struct outputs *o)
{
	struct bp_meta meta;
	bp_meta_init(&meta);
	bp_meta_copy(&meta, bp_reader_meta(r));
	/* One record per segment: a second pass (the tibia after the femur)
	 * keeps the first's. */
	bp_meta_set(&meta, seg_key(c, "method"), c->mi->name);
	bp_nomem_or_die(bp_meta_set_words(&meta, seg_key(c, "cluster"), &t->cl));
	bp_nomem_or_die(bp_meta_set_words(&meta, seg_key(c, "landmarks"),
	                                  &t->lm));
	bp_meta_set(&meta, seg_key(c, "static"), s->path);
	bp_meta_add(&meta, "provenance", o->prov);
	bp_writer_begin(o->w, bp_reader_kind(r), &meta, t->out.n,
	                (const char *const *)t->out.v);
	if (o->pw)
		begin_pose(c, t, &meta, o->pw);
	bp_meta_free(&meta);
}

/* ---- the frames of one table ----------------------------------------- */

struct counts {
	unsigned long frames, failed, noconv, close;
};

/* The frame warnings of a table, one cap per kind (bp_warn_cap): a
 * recording with a marker lost for a minute warns ten times, then counts. */
struct warns {
	struct bp_warn_cap kind[BP_EST_RESIDUAL + 1];
};

static void warns_init(struct warns *w)
{
	static const char *const what[BP_EST_RESIDUAL + 1] = {
		"frames", "frames with a coordinate out of range",
		"frames with a marker missing", "frames with too few markers",
		"frames that did not converge", "frames of a degenerate cluster",
		"frames whose residual is above --max-residual"};
	size_t i;
	for (i = 0; i <= BP_EST_RESIDUAL; i++)
		bp_warn_cap_init(&w->kind[i], what[i], BP_WARN_CAP);
}

static void warns_report(struct warns *w, const struct bp_reader *r)
{
	size_t i;
	for (i = 0; i <= BP_EST_RESIDUAL; i++)
		bp_warn_cap_report(&w->kind[i], bp_reader_name(r),
		                   bp_reader_line(r));
}

/* The warning for a frame the estimator could not solve. */
static void warn_frame(struct warns *w, const struct table *t,
                       const struct bp_reader *r, long frame,
                       enum bp_est_status st, const struct bp_est_diag *d)
{
	const char *file = bp_reader_name(r);
	long line = bp_reader_line(r);
	struct bp_warn_cap *c = &w->kind[st];
	const struct bp_est_method_info *mi =
	        bp_est_method_info(bp_est_method(t->est));
	switch (st) {
	case BP_EST_OK:
		break;
	case BP_EST_RANGE:
		bp_warn_capped_at(c, file, line, "frame %ld: marker '%s' has a "
		                  "coordinate of %.3g mm, beyond %.0e mm", frame,
		                  t->cl.v[d->marker], d->coord, BP_EST_COORD_MAX);
		break;
	case BP_EST_MISSING:
		bp_warn_capped_at(c, file, line, "frame %ld: marker '%s' "
		                  "missing%s%s%s", frame, t->cl.v[d->marker],
		                  mi->missing ? " (" : "",
		                  mi->missing ? mi->missing : "",
		                  mi->missing ? ")" : "");
		break;
	case BP_EST_TOO_FEW:
		bp_warn_capped_at(c, file, line, "frame %ld: %zu usable markers, "
		                  "need 3", frame, d->nused);
		break;
	case BP_EST_NOCONV:
		bp_warn_capped_at(c, file, line, "frame %ld: pcta: the mass "
		                  "adjustment did not converge (nlopt: %s, "
		                  "relative residual %.3g)", frame,
		                  bp_pcta_status_str(d->nlopt_status),
		                  d->pcta_resid);
		break;
	case BP_EST_DEGENERATE:
		bp_warn_capped_at(c, file, line, "frame %ld: %s", frame,
		                  mi->degenerate);
		break;
	case BP_EST_RESIDUAL:
		bp_warn_capped_at(c, file, line, "frame %ld: %s (%.3g mm, "
		                  "--max-residual %g): a marker exported as 0 0 "
		                  "0, swapped or mislabelled?", frame,
		                  bp_est_status_str(st), d->rms,
		                  t->max_rms);
		break;
	}
}

/* The output row: the input's values, the landmarks carried by P, the
 * diagnostics. */
static void fill_row(const struct table *t, const double *v,
                     const struct bp_pose *P, enum bp_est_status st,
                     const struct bp_est_diag *d, double *out)
{
	size_t i, k;
	for (i = 0; i < t->nin; i++)
		out[i] = v[i];
	for (i = 0; i < t->lm.n; i++) {
		double L[3];
		bp_pose_apply(L, P, t->lmloc + 3 * i);
		for (k = 0; k < 3; k++)
			out[t->lmout[i][k]] = L[k];
	}
	if (t->nres)
		bp_est_diag_values(t->est, st, d, out + t->out.n - t->nres);
}

static void write_pose(const struct table *t, const double *v,
                       const struct bp_pose *P, struct bp_writer *pw)
{
	size_t k;
	if (t->framecol >= 0)
		bp_writer_num(pw, v[t->framecol]);
	if (t->timecol >= 0)
		bp_writer_num(pw, v[t->timecol]);
	for (k = 0; k < 3; k++)
		bp_writer_num(pw, P->o[k]);
	for (k = 0; k < 9; k++)
		bp_writer_num(pw, P->R[k]);
	bp_writer_endrow(pw);
}

static void estimate_rows(struct table *t, struct bp_reader *r,
                          struct outputs *o, struct counts *n)
{
	struct warns w;
	size_t ncl = t->cl.n, i, k;
	double *y = malloc(3 * ncl * sizeof *y);
	double *out = malloc((t->out.n + 1) * sizeof *out);
	if (!y || !out)
		bp_fatal_nomem();
	warns_init(&w);
	while (bp_reader_row_or_die(r)) {
		const double *v = bp_reader_values(r);
		struct bp_est_diag d;
		struct bp_pose P;
		enum bp_est_status st;
		long frame = t->framecol >= 0 && fabs(v[t->framecol]) <= 1e15
		                     ? (long)v[t->framecol]
		                     : (long)bp_reader_nrows(r) - 1;
		for (i = 0; i < ncl; i++)
			for (k = 0; k < 3; k++)
				y[3 * i + k] = v[t->clidx[i][k]];
		st = bp_est_frame(t->est, y, &P, &d);
		n->frames++;
		if (st != BP_EST_OK) {
			warn_frame(&w, t, r, frame, st, &d);
			n->failed++;
			n->noconv += st == BP_EST_NOCONV;
		} else {
			n->close += (unsigned long)d.close;
		}
		fill_row(t, v, &P, st, &d, out);
		bp_writer_row_from(o->w, out, t->out.n, r);
		if (o->pw)
			write_pose(t, v, &P, o->pw);
	}
	warns_report(&w, r);
	free(y);
	free(out);
}

static void report(const struct bp_reader *r, const struct counts *n)
{
	const char *file = bp_reader_name(r);
	long line = bp_reader_line(r);
	if (n->failed)
		bp_warn_at(file, line, "%lu of %lu frames could not be estimated "
		           "(written NaN)", n->failed, n->frames);
	if (n->noconv)
		bp_warn_at(file, line, "pcta: %lu of %lu frames did not converge",
		           n->noconv, n->frames);
	if (n->close)
		bp_warn_at(file, line, "%lu of %lu frames have two inertia "
		           "eigenvalues within a ratio of %g: their axes are "
		           "poorly defined (see poseest.SEG.close with "
		           "--residual)", n->close, n->frames, BP_PCT_CLOSE);
}

static void process_table(const struct cmdline *c, struct bp_reader *r,
                          const struct bp_static *s, struct outputs *o)
{
	struct table t;
	struct counts n = {0, 0, 0, 0};
	const char *sd = bp_meta_get(bp_reader_meta(r), "side");
	const char *ss = bp_meta_get(&s->meta, "side");
	memset(&t, 0, sizeof t);
	bp_reader_expect_kind_or_die(r, "markers");
	bp_reader_side_or_die(r, 0);   /* a '# side:' that is neither side */
	/* A static of the other leg calibrates nothing of this one. */
	if (sd && ss && strcmp(sd, ss) != 0)
		bp_fatal_at(bp_reader_name(r), bp_reader_line(r), "the stream is "
		            "of the %s side, the static %s of the %s side", sd,
		            s->path, ss);
	resolve_cluster(c, r, s, &t);
	cluster_data(c, r, s, &t);
	resolve_landmarks(c, r, s, &t);
	calibrate(c, s, &t);
	plan_columns(c, r, &t);
	begin_outputs(c, r, s, &t, o);
	estimate_rows(&t, r, o, &n);
	bp_writer_end(o->w);
	if (o->pw)
		bp_writer_end(o->pw);
	report(r, &n);
	table_free(&t);
}

int main(int argc, char **argv)
{
	struct cmdline c;
	struct bp_static s;
	struct bp_reader *r;
	struct outputs o;
	char *prov;
	int st;

	bp_cli_init(argv[0]);
	parse_args(&c, argc, argv);
	prov = bp_cli_provenance_or_die(argc, argv);
	bp_static_read_or_die(&s, c.static_path);
	r = bp_reader_open_or_die(c.input, 0);
	o.w = bp_writer_open_or_die(c.output);
	o.pw = c.pose_path ? bp_writer_open_or_die(c.pose_path) : NULL;
	o.prov = prov;
	bp_reader_next_table_or_die(r);
	do {
		process_table(&c, r, &s, &o);
		st = bp_reader_next_table(r);
	} while (st == BP_OK);
	if (st != BP_EOF)
		bp_reader_die(r);
	bp_reader_close(r);
	bp_static_free(&s);
	free(prov);
	bp_writer_close_or_die(o.w);
	if (o.pw)
		bp_writer_close_or_die(o.pw);
	return BP_EXIT_OK;
}
