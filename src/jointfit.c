/*
 * jointfit - estimated joint centres and axes added to a marker stream as
 * landmarks: the hip joint centre by regression from the pelvic markers
 * (hjc.h) or functionally from the thigh's motion in the pelvis, and the
 * knee's functional flexion axis as two points carried by the thigh and
 * two by the shank (jointfit.h, functional.h).  See jointfit(1).
 *
 * The program plans the columns, reads a table's rows when a fit needs
 * them, runs the fits of the library and writes every row with the new
 * points.
 */
#include "bpprog.h"
#include "hjc.h"
#include "jointfit.h"
#include "bonepose/functional.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEG (180.0 / 3.14159265358979323846)

static void usage(void)
{
	printf(
"Usage: jointfit [OPTION]... [FILE]\n"
"Add estimated hip joint centres and knee axes to a marker stream (FILE or\n"
"standard input) as landmarks, so that poseest and gskin use them.\n"
"\n"
"  -H, --hip=METHOD        the hip joint centre: harrington, harrington-ll,\n"
"                          bell or davis (regression from the pelvic markers\n"
"                          of each frame), sphere or score (functional, from\n"
"                          the thigh's motion in the pelvis)\n"
"  -K, --knee=METHOD       the knee's flexion axis: sara (functional)\n"
"  -P, --pelvis=LIST       the pelvic markers: LASI,RASI,LPSI,RPSI, or\n"
"                          LASI,RASI,SACR with one sacral marker\n"
"                          [LASI,RASI,LPSI,RPSI]\n"
"  -s, --side=SIDE         right, left or both [both for a regression alone;\n"
"                          else the stream's '# side:', or right]\n"
"  -t, --thigh=LIST        the thigh's cluster of markers (sphere, score,\n"
"                          sara)\n"
"  -k, --shank=LIST        the shank's cluster of markers (sara)\n"
"  -T, --trial=FILE        fit the functional methods on this movement trial\n"
"                          [each table of the input itself]\n"
"  -L, --leg-length=R[,L]  leg length, ASIS to medial malleolus, mm\n"
"                          (harrington-ll, davis)\n"
"  -l, --leg-points=A,B[,C,D]  measure it: the mean distance from A to B\n"
"                          (right leg) and C to D (left leg) over the rows\n"
"      --pelvic-width=MM   the pelvic width PW, measured on the subject\n"
"                          [|RASI - LASI| of each frame]\n"
"      --marker-radius=MM  davis: the ASIS markers' radius [7]\n"
"      --x-dis=R[,L]       davis: ASIS to hip centre, antero-posterior, mm\n"
"                          [0.1288 LL - 48.56]\n"
"      --knee-ref=NAME     sara: the knee centre is the axis point nearest\n"
"                          this point [the hip centre: the mechanical axis]\n"
"      --malleolus=NAME,MM sara: also write the medial malleolus, MM medial\n"
"                          of the lateral malleolus marker NAME along the\n"
"                          knee axis\n"
"      --half-width=MM     sara: the axis points lie MM either side of the\n"
"                          knee centre [40]\n"
"      --max-ratio=R       sara: the largest ratio of the two smallest\n"
"                          singular values accepted for a hinge [0.5]\n"
"  -m, --min-rom=DEG       the smallest range of motion accepted [10]\n"
"  -R, --rename=LIST       rename the points written: OLD=NEW,... (RHJC=FH)\n"
"  -v, --verbose           the fits' residuals and ranges of motion on\n"
"                          standard error\n"
BP_HELP_OUTPUT("  ")
BP_HELP_QUIET("  ", "warnings")
BP_HELP_END("  ")
"\n"
"Points written, for side S (R or L): SHJC (the hip centre), SLE, SME (the\n"
"knee axis carried by the thigh), SLC, SMC (carried by the shank), SMM.\n"
"See jointfit(1), bonepose(7).\n");
	exit(BP_EXIT_OK);
}

/* What a run computes. */
enum hip { HIP_NONE = -1, HIP_REGRESS, HIP_FUNCTIONAL };

struct cmdline {
	enum hip hip;
	enum bp_hjc_method regress;     /* HIP_REGRESS */
	enum bp_jfit_method hipfit;     /* HIP_FUNCTIONAL */
	int knee;                       /* --knee sara */
	struct bp_strv pelvis, thigh, shank;
	int side;                       /* BP_RIGHT, BP_LEFT, 0: both; 2:
	                                   unset */
	const char *trial;
	double leg[2], xdis[2];         /* right, left; NaN: not given */
	struct bp_strv legpts;          /* A,B[,C,D] */
	double radius;
	double pw;                      /* --pelvic-width; NaN: measured */
	const char *knee_ref;
	const char *mall;               /* --malleolus NAME */
	double mall_width;
	double half_width;
	double max_ratio;               /* SARA's s6 / s5 */
	double min_rom;                 /* rad */
	struct bp_rename ren;
	int verbose;
	const char *output, *input;
};

enum {
	O_RADIUS = 256, O_XDIS, O_KNEEREF, O_MALL, O_HALF, O_RATIO, O_PW
};

/* One or two numbers ("R" or "R,L") into v[0], v[1] (v[1] = v[0] when one
 * is given). */
static void two_numbers(const char *opt, const char *arg, double lo,
                        double hi, double v[2])
{
	struct bp_strv w = BP_STRV_INIT;
	size_t i;
	if (bp_strv_split_list(&w, arg) != BP_OK || w.n < 1 || w.n > 2)
		bp_fatal_usage("%s: '%s' is not one or two numbers (R or R,L)",
		               opt, arg);
	for (i = 0; i < w.n; i++)
		v[i] = bp_opt_double_or_die(opt, w.v[i], lo, hi);
	if (w.n == 1)
		v[1] = v[0];
	bp_strv_free(&w);
}

static void name_list(const char *opt, const char *arg, struct bp_strv *v)
{
	int st;
	const char *d;
	bp_strv_free(v);
	if (bp_strv_split_list(v, arg) != BP_OK)
		bp_fatal_usage("%s: invalid list '%s'", opt, arg);
	d = bp_names_dup((const char *const *)v->v, v->n, &st);
	bp_nomem_or_die(st);
	if (d)
		bp_fatal_usage("%s names '%s' twice", opt, d);
}

static void parse_method(struct cmdline *c, const char *arg)
{
	enum bp_hjc_method m;
	enum bp_jfit_method f;
	if (bp_hjc_method_parse(&m, arg) == BP_OK) {
		c->hip = HIP_REGRESS;
		c->regress = m;
	} else if (bp_jfit_method_parse(&f, arg) == BP_OK &&
	           f != BP_JFIT_SARA) {
		c->hip = HIP_FUNCTIONAL;
		c->hipfit = f;
	} else {
		bp_fatal_usage("--hip: unknown '%s' (harrington, harrington-ll, "
		               "bell, davis, sphere or score)", arg);
	}
}

static void check_args(struct cmdline *c)
{
	int fit = c->hip == HIP_FUNCTIONAL || c->knee;
	if (c->hip == HIP_NONE && !c->knee)
		bp_fatal_usage("nothing to do: give --hip or --knee");
	if (c->pelvis.n == 0)
		bp_nomem_or_die(bp_strv_split_list(&c->pelvis,
		                                   "LASI,RASI,LPSI,RPSI"));
	if (c->pelvis.n != 3 && c->pelvis.n != 4)
		bp_fatal_usage("--pelvis needs LASI,RASI,LPSI,RPSI or "
		               "LASI,RASI,SACR (4 or 3 names), got %zu",
		               c->pelvis.n);
	if (fit && c->side == 0)
		bp_fatal_usage("--side both: the functional fits are for one "
		               "side at a time (give --side right or left)");
	if (fit && c->thigh.n == 0)
		bp_fatal_usage("--%s %s needs the thigh's cluster (--thigh)",
		               c->knee ? "knee" : "hip",
		               c->knee ? "sara" : bp_jfit_method_name(c->hipfit));
	if (c->knee && c->shank.n == 0)
		bp_fatal_usage("--knee sara needs the shank's cluster (--shank)");
	if (c->knee && c->hip == HIP_NONE && !c->knee_ref)
		bp_fatal_usage("--knee sara needs the hip centre (--hip) or "
		               "--knee-ref, to place the knee centre on the axis");
	if (c->thigh.n && c->thigh.n < 3)
		bp_fatal_usage("--thigh needs at least 3 markers, got %zu",
		               c->thigh.n);
	if (c->shank.n && c->shank.n < 3)
		bp_fatal_usage("--shank needs at least 3 markers, got %zu",
		               c->shank.n);
	if (c->legpts.n && c->legpts.n != 2 && c->legpts.n != 4)
		bp_fatal_usage("--leg-points needs A,B or A,B,C,D (2 or 4 "
		               "names), got %zu", c->legpts.n);
	if (c->legpts.n && !isnan(c->leg[0]))
		bp_fatal_usage("give --leg-length or --leg-points, not both");
	if (c->hip == HIP_REGRESS && (c->regress == BP_HJC_HARRINGTON_LL ||
	                              c->regress == BP_HJC_DAVIS) &&
	    isnan(c->leg[0]) && c->legpts.n == 0)
		bp_fatal_usage("--hip %s needs the leg length (--leg-length or "
		               "--leg-points)", bp_hjc_method_name(c->regress));
	if (c->mall && !c->knee)
		bp_fatal_usage("--malleolus applies to --knee sara");
	if (c->trial && !fit)
		bp_fatal_usage("--trial applies to the functional methods");
}

/* The options that take numbers: 1 if ch is one of them. */
static int number_option(struct cmdline *c, int ch, const char *arg)
{
	switch (ch) {
	case 'L':
		two_numbers("--leg-length", arg, 100, 3000, c->leg);
		break;
	case 'm':
		c->min_rom = bp_opt_double_or_die("--min-rom", arg, 0, 180) / DEG;
		break;
	case O_HALF:
		c->half_width = bp_opt_double_or_die("--half-width", arg,
		                                     1, 1000);
		break;
	case O_MALL: {
		const char *comma = strrchr(arg, ',');
		static char name[256];
		if (!comma || comma == arg ||
		    (size_t)(comma - arg) >= sizeof name)
			bp_fatal_usage("--malleolus: '%s' is not NAME,MM",
			               arg);
		memcpy(name, arg, (size_t)(comma - arg));
		name[comma - arg] = '\0';
		c->mall = name;
		c->mall_width = bp_opt_double_or_die("--malleolus",
		                                     comma + 1, 0, 500);
		break;
	}
	case O_PW:
		c->pw = bp_opt_double_or_die("--pelvic-width", arg, 50,
		                             1000);
		break;
	case O_RATIO:
		c->max_ratio = bp_opt_double_or_die("--max-ratio", arg,
		                                    0, 1);
		break;
	case O_RADIUS:
		c->radius = bp_opt_double_or_die("--marker-radius", arg,
		                                 0, 100);
		break;
	case O_XDIS:
		two_numbers("--x-dis", arg, -500, 500, c->xdis);
		break;
	default:
		return 0;
	}
	return 1;
}

static void parse_args(struct cmdline *c, int argc, char **argv)
{
	static const struct option longopts[] = {
		{"half-width", required_argument, NULL, O_HALF},
		{"hip", required_argument, NULL, 'H'},
		{"knee", required_argument, NULL, 'K'},
		{"knee-ref", required_argument, NULL, O_KNEEREF},
		{"leg-length", required_argument, NULL, 'L'},
		{"leg-points", required_argument, NULL, 'l'},
		{"malleolus", required_argument, NULL, O_MALL},
		{"marker-radius", required_argument, NULL, O_RADIUS},
		{"max-ratio", required_argument, NULL, O_RATIO},
		{"min-rom", required_argument, NULL, 'm'},
		{"pelvic-width", required_argument, NULL, O_PW},
		{"pelvis", required_argument, NULL, 'P'},
		{"rename", required_argument, NULL, 'R'},
		{"shank", required_argument, NULL, 'k'},
		{"side", required_argument, NULL, 's'},
		{"thigh", required_argument, NULL, 't'},
		{"trial", required_argument, NULL, 'T'},
		{"verbose", no_argument, NULL, 'v'},
		{"x-dis", required_argument, NULL, O_XDIS},
		BP_CLI_COMMON_LONGOPTS,
		{NULL, 0, NULL, 0}};
	static const char *const sides[] = {"right", "left", "both", NULL};
	int ch;
	memset(c, 0, sizeof *c);
	c->hip = HIP_NONE;
	c->side = 2;
	c->leg[0] = c->leg[1] = c->xdis[0] = c->xdis[1] = NAN;
	c->radius = 7;
	c->pw = NAN;
	c->half_width = 40;
	c->max_ratio = BP_SARA_MAX_RATIO;
	c->min_rom = BP_FUNCTIONAL_MIN_ROM;
	while ((ch = getopt_long(argc, argv, "H:hK:k:L:l:m:o:P:qR:s:T:t:Vv",
	                         longopts, NULL)) != -1) {
		switch (ch) {
		case 'H':
			parse_method(c, optarg);
			break;
		case 'K':
			if (strcmp(optarg, "sara") != 0)
				bp_fatal_usage("--knee: unknown '%s' (sara)", optarg);
			c->knee = 1;
			break;
		case 'k':
			name_list("--shank", optarg, &c->shank);
			break;
		case 'l':
			name_list("--leg-points", optarg, &c->legpts);
			break;
		case 'P':
			name_list("--pelvis", optarg, &c->pelvis);
			break;
		case 'R':
			bp_rename_free(&c->ren);
			if (bp_rename_parse(&c->ren, optarg) != BP_OK)
				bp_fatal_usage("invalid --rename '%s' (OLD=NEW,...)",
				               optarg);
			break;
		case 's':
			switch (bp_opt_choice_or_die("--side", optarg, sides)) {
			case 0: c->side = BP_RIGHT; break;
			case 1: c->side = BP_LEFT; break;
			default: c->side = 0;
			}
			break;
		case 'T':
			c->trial = optarg;
			break;
		case 't':
			name_list("--thigh", optarg, &c->thigh);
			break;
		case 'v':
			c->verbose = 1;
			break;
		case O_KNEEREF:
			c->knee_ref = optarg;
			break;
		default:
			if (!number_option(c, ch, optarg))
				bp_cli_common_option_or_exit(ch, optarg, &c->output,
				                             usage);
		}
	}
	bp_cli_operand_or_die(argc, argv, optind, &c->input);
	check_args(c);
}

/* ---- the data a fit or a measurement needs --------------------------- */

/* Groups of points, in this order, in one array per data set. */
enum { G_PELVIS, G_THIGH, G_SHANK, G_KREF, G_MALL, G_LEG, NGROUPS };

struct dataset {
	const char *name;       /* the file, for messages */
	struct bp_strv pts;     /* every point, group after group */
	size_t off[NGROUPS + 1];
	size_t n;               /* frames */
	size_t cap;
	double *x;              /* n x pts.n x 3 */
	double *hjc;            /* n x 3: the hip centre of the side (the
	                           knee's reference point) */
};

/* The points of the groups that this data set must hold. */
static void plan_groups(const struct cmdline *c, struct dataset *d,
                        int fitting, int measuring)
{
	size_t g, i;
	for (g = 0; g < NGROUPS; g++) {
		const struct bp_strv *v = NULL;
		struct bp_strv one = BP_STRV_INIT;
		d->off[g] = d->pts.n;
		switch (g) {
		case G_PELVIS:
			if (c->hip != HIP_NONE)
				v = &c->pelvis;
			break;
		case G_THIGH:
			if (c->thigh.n && (fitting || c->hip == HIP_FUNCTIONAL ||
			                   c->knee))
				v = &c->thigh;
			break;
		case G_SHANK:
			if (c->knee)
				v = &c->shank;
			break;
		case G_KREF:
			if (fitting && c->knee && c->knee_ref) {
				bp_nomem_or_die(bp_strv_push(&one, c->knee_ref));
				v = &one;
			}
			break;
		case G_MALL:
			if (fitting && c->mall) {
				bp_nomem_or_die(bp_strv_push(&one, c->mall));
				v = &one;
			}
			break;
		case G_LEG:
			if (measuring)
				v = &c->legpts;
			break;
		}
		if (v)
			for (i = 0; i < v->n; i++)
				bp_nomem_or_die(bp_strv_push(&d->pts, v->v[i]));
		bp_strv_free(&one);
	}
	d->off[NGROUPS] = d->pts.n;
}

static size_t gsize(const struct dataset *d, int g)
{
	return d->off[g + 1] - d->off[g];
}

/* The column indices of the data set's points in the table of r. */
static long (*find_points(struct bp_reader *r, const struct dataset *d))[3]
{
	long (*idx)[3] = malloc((d->pts.n + 1) * sizeof *idx);
	size_t i;
	if (!idx)
		bp_fatal_nomem();
	for (i = 0; i < d->pts.n; i++)
		if (bp_reader_find_point(r, d->pts.v[i], idx[i]) != BP_OK)
			bp_fatal_at(bp_reader_name(r), bp_reader_line(r),
			            "point '%s' (%s.x, %s.y, %s.z) is not in the "
			            "stream", d->pts.v[i], d->pts.v[i], d->pts.v[i],
			            d->pts.v[i]);
	return idx;
}

/* Read the rows of the current table into d. */
static void load_rows(struct bp_reader *r, struct dataset *d)
{
	long (*idx)[3] = find_points(r, d);
	size_t np = d->pts.n, i, k;
	d->name = bp_reader_name(r);
	d->n = 0;
	while (bp_reader_row_or_die(r)) {
		const double *v = bp_reader_values(r);
		if (d->n == d->cap) {
			size_t cap = d->cap ? 2 * d->cap : 1024;
			double *x = realloc(d->x, cap * (3 * np + 1) * sizeof *x);
			if (!x)
				bp_fatal_nomem();
			d->x = x;
			d->cap = cap;
		}
		for (i = 0; i < np; i++)
			for (k = 0; k < 3; k++)
				d->x[3 * (d->n * np + i) + k] = v[idx[i][k]];
		d->n++;
	}
	free(idx);
	if (d->n == 0)
		bp_fatal_at(d->name, bp_reader_line(r), "the table has no rows "
		            "to fit or measure");
}

/* Group g of d as its own array, n x gsize x 3 (malloc'd). */
static double *group_array(const struct dataset *d, int g)
{
	size_t m = gsize(d, g), np = d->pts.n, k;
	double *a = malloc(3 * (d->n * m + 1) * sizeof *a);
	if (!a)
		bp_fatal_nomem();
	for (k = 0; k < d->n; k++)
		memcpy(a + 3 * k * m, d->x + 3 * (k * np + d->off[g]),
		       3 * m * sizeof *a);
	return a;
}

static void dataset_free(struct dataset *d)
{
	bp_strv_free(&d->pts);
	free(d->x);
	free(d->hjc);
	memset(d, 0, sizeof *d);
}

/* ---- the hip centre by regression ------------------------------------ */

struct regression {
	struct bp_hjc_params p[2];   /* right, left */
	const char *leg_src;         /* "given" or "measured ..." */
	size_t npel;                 /* frames with a pelvis */
};

/* The leg lengths: given, or measured over the rows of d. */
static void regression_setup(const struct cmdline *c, const struct dataset *d,
                             struct regression *g)
{
	int s;
	memset(g, 0, sizeof *g);
	for (s = 0; s < 2; s++) {
		bp_hjc_params_default(&g->p[s]);
		g->p[s].leg_length = c->leg[s];
		g->p[s].marker_radius = c->radius;
		g->p[s].x_dis = c->xdis[s];
	}
	g->leg_src = "given";
	if (c->legpts.n && d) {
		double *a = group_array(d, G_LEG);
		size_t nl = gsize(d, G_LEG), used;
		for (s = 0; 2 * s < (int)nl; s++) {
			int st = bp_jfit_points_distance(&g->p[s].leg_length, a, nl,
			                                 (size_t)(2 * s),
			                                 (size_t)(2 * s + 1), d->n,
			                                 &used);
			bp_nomem_or_die(st);
			if (st != BP_OK)
				bp_fatal_at(d->name, 0, "--leg-points: '%s' and '%s' "
				            "are never both seen", c->legpts.v[2 * s],
				            c->legpts.v[2 * s + 1]);
		}
		if (nl == 2)
			g->p[1].leg_length = g->p[0].leg_length;
		g->leg_src = "measured";
		free(a);
	}
}

/* Both centres from one frame's pelvic markers y, counted in g when the
 * pelvis is built. */
static void regress_frame(const struct cmdline *c, struct regression *g,
                          const double *y, double right[3], double left[3])
{
	if (bp_hjc_regress_markers(right, left, y, c->pelvis.n, c->pw,
	                           c->regress, g->p) == BP_OK)
		g->npel++;
}

/* ---- the fits --------------------------------------------------------- */

struct fits {
	int have_hip, have_knee;
	struct bp_jfit hip, knee;
	double mall[3];        /* the medial malleolus in the shank's frame */
	char hip_desc[1024], knee_desc[1024];
};

static const char *side_word(int side)
{
	return side == BP_LEFT ? "left" : "right";
}

static void die_fit(const struct dataset *d, int side, const char *what,
                    const char *method, const struct bp_error *err)
{
	bp_fatal_at(d->name, 0, "the %s %s by %s: %s", side_word(side), what,
	            method, err->msg);
}

static void describe_rom(char *buf, size_t size, const struct bp_jfit *f)
{
	snprintf(buf, size, "range of motion %.1f, %.1f, %.1f deg",
	         f->rom.range[0] * DEG, f->rom.range[1] * DEG,
	         f->rom.range[2] * DEG);
}

/* A functional centre farther than this (mm) from the regression of
 * Harrington et al. 2007 is warned about: the regressions err by 1 to 3
 * cm, a functional fit on a trial whose motion does not define the
 * centre (a walk, say) by 10 to 20 cm along the axis the thigh barely
 * turns about. */
#define FUNCTIONAL_GAP 50.0

static void fit_hip(const struct cmdline *c, struct dataset *d,
                    struct fits *F, int side)
{
	struct bp_jfit_opts o;
	struct bp_error err;
	double *pel = group_array(d, G_PELVIS), *thi = group_array(d, G_THIGH);
	char rom[128], *pn, *tn;
	double gap;
	bp_jfit_opts_default(&o);
	o.f.min_rom = c->min_rom;
	o.name1 = "pelvis";
	o.name2 = "thigh";
	if (bp_jfit_run(&F->hip, c->hipfit, pel, gsize(d, G_PELVIS), thi,
	                gsize(d, G_THIGH), d->n, &o, &err) != BP_OK)
		die_fit(d, side, "hip centre", bp_jfit_method_name(c->hipfit),
		        &err);
	F->have_hip = 1;
	/* The centre in every frame of the trial, for the knee's fit. */
	d->hjc = malloc(3 * (d->n + 1) * sizeof *d->hjc);
	if (!d->hjc)
		bp_fatal_nomem();
	bp_jfit_centres(d->hjc, &F->hip, pel, thi, d->n);
	gap = bp_hjc_regression_gap(pel, gsize(d, G_PELVIS), d->hjc, d->n,
	                            side);
	if (gap > FUNCTIONAL_GAP)
		bp_warn_at(d->name, 0, "the %s hip centre by %s is %.0f mm from "
		           "the regression centre of Harrington et al. 2007: the "
		           "trial's motion may not define it (record a hip motion "
		           "in flexion and abduction, or use a regression)",
		           side_word(side), bp_jfit_method_name(c->hipfit), gap);
	describe_rom(rom, sizeof rom, &F->hip);
	pn = bp_strv_join(&c->pelvis, " ");
	tn = bp_strv_join(&c->thigh, " ");
	if (!pn || !tn)
		bp_fatal_nomem();
	snprintf(F->hip_desc, sizeof F->hip_desc, "%s (%s) of the thigh %s in "
	         "the pelvis %s, fitted on %s: %zu of %zu frames; %s %.2f mm "
	         "RMS; %s; %.1f mm from the Harrington et al. 2007 regression; "
	         "carried by both clusters",
	         bp_jfit_method_name(c->hipfit),
	         c->hipfit == BP_JFIT_SCORE ? "Ehrig et al. 2006"
	                                    : "Gamage & Lasenby 2002, "
	                                      "Halvorsen 2003",
	         tn, pn, d->name, F->hip.nused, d->n,
	         c->hipfit == BP_JFIT_SCORE ? "centre mismatch"
	                                    : "sphere residual",
	         F->hip.rms, rom, gap);
	free(pn);
	free(tn);
	free(pel);
	free(thi);
}

/* The regression centres of the trial's frames (the knee's reference
 * point when the hip is a regression). */
static void regress_trial(const struct cmdline *c, struct dataset *d,
                          int side)
{
	struct regression g;
	double *pel = group_array(d, G_PELVIS), dummy[3];
	size_t k, m = gsize(d, G_PELVIS);
	regression_setup(c, d, &g);
	d->hjc = malloc(3 * (d->n + 1) * sizeof *d->hjc);
	if (!d->hjc)
		bp_fatal_nomem();
	for (k = 0; k < d->n; k++)
		regress_frame(c, &g, pel + 3 * k * m,
		              side == BP_LEFT ? dummy : d->hjc + 3 * k,
		              side == BP_LEFT ? d->hjc + 3 * k : dummy);
	free(pel);
}

static void fit_knee(const struct cmdline *c, struct dataset *d,
                     struct fits *F, int side)
{
	struct bp_jfit_opts o;
	struct bp_error err;
	double *thi = group_array(d, G_THIGH), *sha = group_array(d, G_SHANK);
	double *ref = NULL;
	char rom[128], *tn, *sn, mall[300] = "";
	bp_jfit_opts_default(&o);
	o.f.min_rom = c->min_rom;
	o.f.side = side;
	o.f.half_length = c->half_width;
	o.f.max_ratio = c->max_ratio;
	{
		double *pel = group_array(d, G_PELVIS);
		bp_nomem_or_die(bp_jfit_subject_right(o.f.right, pel,
		                                      gsize(d, G_PELVIS), d->n));
		free(pel);
	}
	o.name1 = "thigh";
	o.name2 = "shank";
	if (c->knee_ref)
		ref = group_array(d, G_KREF);
	o.ref_point = ref ? ref : d->hjc;
	if (bp_jfit_run(&F->knee, BP_JFIT_SARA, thi, gsize(d, G_THIGH), sha,
	                gsize(d, G_SHANK), d->n, &o, &err) != BP_OK)
		die_fit(d, side, "knee axis", "sara", &err);
	F->have_knee = 1;
	if (c->mall) {
		double *ma = group_array(d, G_MALL);
		if (bp_jfit_medial_point(F->mall, &F->knee, sha, ma, d->n,
		                         c->mall_width) != BP_OK)
			bp_fatal_at(d->name, 0, "--malleolus: '%s' is never seen "
			            "with the shank's cluster", c->mall);
		snprintf(mall, sizeof mall, "; medial malleolus %g mm medial of "
		         "%s along the axis, carried by the shank", c->mall_width,
		         c->mall);
		free(ma);
	}
	describe_rom(rom, sizeof rom, &F->knee);
	tn = bp_strv_join(&c->thigh, " ");
	sn = bp_strv_join(&c->shank, " ");
	if (!tn || !sn)
		bp_fatal_nomem();
	snprintf(F->knee_desc, sizeof F->knee_desc, "sara (Ehrig et al. 2007) "
	         "of the shank %s in the thigh %s, fitted on %s: %zu of %zu "
	         "frames; centre mismatch %.2f mm, axis mismatch %.2f deg RMS; "
	         "%s; singular value ratio %.3f; the centre is the axis point "
	         "nearest %s, the lateral and medial points %g mm either side, "
	         "carried by the thigh (LE, ME) and by the shank (LC, MC)%s",
	         sn, tn, d->name, F->knee.nused, d->n, F->knee.rms,
	         F->knee.axis_rms * DEG, rom, F->knee.ratio,
	         c->knee_ref ? c->knee_ref : "the hip centre", c->half_width,
	         mall);
	free(tn);
	free(sn);
	free(thi);
	free(sha);
	free(ref);
}

/* Every fit of the run on the data set d (read from the table of r). */
static void run_fits(const struct cmdline *c, struct bp_reader *r,
                     struct dataset *d, struct fits *F, int side)
{
	memset(F, 0, sizeof *F);
	plan_groups(c, d, 1, c->legpts.n && c->hip == HIP_REGRESS && c->knee);
	load_rows(r, d);
	if (c->hip == HIP_FUNCTIONAL)
		fit_hip(c, d, F, side);
	else if (c->hip == HIP_REGRESS && c->knee && !c->knee_ref)
		regress_trial(c, d, side);
	if (c->knee)
		fit_knee(c, d, F, side);
	if (c->verbose) {
		if (F->have_hip)
			fprintf(stderr, "jointfit: %s hip centre: %s\n",
			        side_word(side), F->hip_desc);
		if (F->have_knee)
			fprintf(stderr, "jointfit: %s knee axis: %s\n",
			        side_word(side), F->knee_desc);
	}
}

static void fits_free(struct fits *F)
{
	if (F->have_hip)
		bp_jfit_free(&F->hip);
	if (F->have_knee)
		bp_jfit_free(&F->knee);
	F->have_hip = F->have_knee = 0;
}

/* ---- the output ------------------------------------------------------- */

enum { P_HJC, P_LE, P_ME, P_LC, P_MC, P_MM, NPTS };
static const char *const roles[NPTS] = {"HJC", "LE", "ME", "LC", "MC", "MM"};

struct plan {
	int sides[2];                /* the sides written */
	size_t nsides;
	int want[2][NPTS];           /* which points of each side */
	char names[2][NPTS][256];
	long col[2][NPTS];           /* output column of NAME.x */
	struct bp_strv out;          /* output columns */
	size_t nin;
};

static void plan_points(const struct cmdline *c, int side, struct plan *p)
{
	size_t s, j;
	if (side == 0) {
		p->sides[0] = BP_RIGHT;
		p->sides[1] = BP_LEFT;
		p->nsides = 2;
	} else {
		p->sides[0] = side;
		p->nsides = 1;
	}
	for (s = 0; s < p->nsides; s++)
		for (j = 0; j < NPTS; j++) {
			char def[16];
			p->want[s][j] = j == P_HJC ? c->hip != HIP_NONE
			              : j == P_MM ? c->knee && c->mall
			                          : c->knee;
			snprintf(def, sizeof def, "%c%s",
			         p->sides[s] == BP_LEFT ? 'L' : 'R', roles[j]);
			snprintf(p->names[s][j], sizeof p->names[s][j], "%s",
			         bp_rename_apply(&c->ren, def));
		}
}

/* The output columns: the input's, then the new points'. */
static void plan_columns(struct bp_reader *r, struct plan *p)
{
	static const char *const ax[3] = {".x", ".y", ".z"};
	size_t i, s, j, k;
	bp_strv_free(&p->out);
	p->nin = bp_reader_ncols(r);
	for (i = 0; i < p->nin; i++)
		bp_nomem_or_die(bp_strv_push(&p->out, bp_reader_colname(r, i)));
	for (s = 0; s < p->nsides; s++)
		for (j = 0; j < NPTS; j++) {
			if (!p->want[s][j])
				continue;
			p->col[s][j] = (long)p->out.n;
			for (k = 0; k < 3; k++) {
				char n[300];
				snprintf(n, sizeof n, "%s%s", p->names[s][j], ax[k]);
				if (bp_reader_find(r, n) >= 0 ||
				    bp_strv_find(&p->out, n) >= 0)
					bp_fatal_at(bp_reader_name(r), bp_reader_line(r),
					            "point '%s' is in the stream already "
					            "(rename the output with --rename "
					            "%s=NEW)", p->names[s][j],
					            p->names[s][j]);
				bp_nomem_or_die(bp_strv_push(&p->out, n));
			}
		}
}

/* Append the words of w to the metadata list key (once each). */
static void meta_append(struct bp_meta *m, const char *key,
                        const struct bp_strv *w)
{
	struct bp_strv v = BP_STRV_INIT;
	size_t i;
	bp_nomem_or_die(bp_strv_split_words(&v, bp_meta_get(m, key)));
	for (i = 0; i < w->n; i++)
		bp_nomem_or_die(bp_strv_add_unique(&v, w->v[i]));
	bp_nomem_or_die(bp_meta_set_words(m, key, &v));
	bp_strv_free(&v);
}

static void begin_output(const struct cmdline *c, struct bp_reader *r,
                         struct bp_writer *w, const struct plan *p,
                         struct fits F[2], const struct regression *g,
                         const char *prov)
{
	struct bp_meta meta;
	struct bp_strv all = BP_STRV_INIT, hips = BP_STRV_INIT;
	size_t s, j;
	bp_meta_init(&meta);
	bp_meta_copy(&meta, bp_reader_meta(r));
	for (s = 0; s < p->nsides; s++) {
		const char *sw = side_word(p->sides[s]);
		char key[300];
		for (j = 0; j < NPTS; j++)
			if (p->want[s][j])
				bp_nomem_or_die(bp_strv_push(&all, p->names[s][j]));
		if (c->hip == HIP_REGRESS) {
			const struct bp_hjc_params *q = &g->p[p->sides[s] ==
			                                      BP_LEFT];
			char *pn = bp_strv_join(&c->pelvis, " ");
			char extra[256] = "";
			if (!pn)
				bp_fatal_nomem();
			if (c->regress == BP_HJC_HARRINGTON_LL ||
			    c->regress == BP_HJC_DAVIS)
				snprintf(extra, sizeof extra, "; leg length %.1f mm "
				         "(%s)", q->leg_length, g->leg_src);
			if (c->regress == BP_HJC_DAVIS) {
				size_t l = strlen(extra);
				if (isnan(q->x_dis))
					snprintf(extra + l, sizeof extra - l, ", marker "
					         "radius %g mm, x_dis 0.1288 LL - 48.56 = "
					         "%.1f mm", q->marker_radius,
					         0.1288 * q->leg_length - 48.56);
				else
					snprintf(extra + l, sizeof extra - l, ", marker "
					         "radius %g mm, x_dis %g mm",
					         q->marker_radius, q->x_dis);
			}
			snprintf(key, sizeof key, "jointfit.hip.%s", sw);
			bp_meta_setf(&meta, key, "%s (%s), in the pelvic frame of %s "
			             "(ISB), every frame%s",
			             bp_hjc_method_name(c->regress),
			             c->regress == BP_HJC_BELL ? "Bell et al. 1989, 1990"
			             : c->regress == BP_HJC_DAVIS ? "Davis et al. 1991"
			             : "Harrington et al. 2007", pn, extra);
			free(pn);
		} else if (c->hip == HIP_FUNCTIONAL) {
			snprintf(key, sizeof key, "jointfit.hip.%s", sw);
			bp_meta_set(&meta, key, F[s].hip_desc);
		}
		if (c->hip != HIP_NONE)
			bp_nomem_or_die(bp_strv_push(&hips, p->names[s][P_HJC]));
		if (c->knee) {
			snprintf(key, sizeof key, "jointfit.knee.%s", sw);
			bp_meta_set(&meta, key, F[s].knee_desc);
		}
		for (j = 0; j < NPTS; j++) {
			static const char *const what[NPTS] = {
				"hip joint centre",
				"lateral point of the knee's functional axis, "
				"carried by the thigh",
				"medial point of the knee's functional axis, "
				"carried by the thigh",
				"lateral point of the knee's functional axis, "
				"carried by the shank",
				"medial point of the knee's functional axis, "
				"carried by the shank",
				"medial malleolus, from the lateral one along the "
				"knee axis"};
			if (!p->want[s][j])
				continue;
			snprintf(key, sizeof key, "jointfit.%s", p->names[s][j]);
			bp_meta_setf(&meta, key, "%s %s (jointfit.%s.%s)", sw,
			             what[j], j == P_HJC ? "hip" : "knee", sw);
		}
	}
	meta_append(&meta, "landmarks", &all);
	if (hips.n) {
		meta_append(&meta, "segment.pelvis", &hips);
		if (!bp_meta_get(&meta, "cluster.pelvis"))
			bp_nomem_or_die(bp_meta_set_words(&meta, "cluster.pelvis",
			                                  &c->pelvis));
	}
	bp_meta_add(&meta, "provenance", prov);
	bp_writer_begin(w, "markers", &meta, p->out.n,
	                (const char *const *)p->out.v);
	bp_meta_free(&meta);
	bp_strv_free(&all);
	bp_strv_free(&hips);
}

/* One point into the output row. */
static void put(double *out, long col, const double v[3])
{
	out[col] = v[0];
	out[col + 1] = v[1];
	out[col + 2] = v[2];
}

/* Every row of the table with its new points. */
static void write_rows(const struct cmdline *c, struct bp_reader *r,
                       struct bp_writer *w, const struct plan *p,
                       const struct dataset *rows, struct fits F[2],
                       struct regression *g)
{
	long (*idx)[3] = find_points(r, rows);
	size_t np = rows->pts.n, i, k, s;
	double *y = malloc((3 * np + 1) * sizeof *y);
	double *out = malloc((p->out.n + 1) * sizeof *out);
	if (!y || !out)
		bp_fatal_nomem();
	while (bp_reader_row_or_die(r)) {
		const double *v = bp_reader_values(r);
		double hr[3], hl[3];
		for (i = 0; i < np; i++)
			for (k = 0; k < 3; k++)
				y[3 * i + k] = v[idx[i][k]];
		for (i = 0; i < p->nin; i++)
			out[i] = v[i];
		if (c->hip == HIP_REGRESS)
			regress_frame(c, g, y + 3 * rows->off[G_PELVIS], hr, hl);
		for (s = 0; s < p->nsides; s++) {
			struct bp_jfit_frame fr;
			if (c->hip == HIP_REGRESS)
				put(out, p->col[s][P_HJC],
				    p->sides[s] == BP_LEFT ? hl : hr);
			if (F[s].have_hip) {
				bp_jfit_frame(&fr, &F[s].hip,
				              y + 3 * rows->off[G_PELVIS],
				              y + 3 * rows->off[G_THIGH]);
				put(out, p->col[s][P_HJC], fr.centre);
			}
			if (F[s].have_knee) {
				bp_jfit_frame(&fr, &F[s].knee,
				              y + 3 * rows->off[G_THIGH],
				              y + 3 * rows->off[G_SHANK]);
				put(out, p->col[s][P_LE], fr.lat1);
				put(out, p->col[s][P_ME], fr.med1);
				put(out, p->col[s][P_LC], fr.lat2);
				put(out, p->col[s][P_MC], fr.med2);
				if (c->mall) {
					struct bp_pose P;
					double mm[3];
					bp_jfit_cluster_pose(&P, &F[s].knee.c2,
					                     y + 3 * rows->off[G_SHANK]);
					bp_pose_apply(mm, &P, F[s].mall);
					put(out, p->col[s][P_MM], mm);
				}
			}
		}
		bp_writer_row_from(w, out, p->out.n, r);
	}
	bp_writer_end(w);
	free(idx);
	free(y);
	free(out);
}

/* The side of the current table when --side was not given. */
static int table_side(const struct cmdline *c, const struct bp_reader *r)
{
	const char *s;
	if (c->side != 2)
		return c->side;
	if (c->hip == HIP_REGRESS && !c->knee)
		return 0;
	s = bp_meta_get(bp_reader_meta(r), "side");
	if (!s || strcmp(s, "right") == 0)
		return BP_RIGHT;
	if (strcmp(s, "left") == 0)
		return BP_LEFT;
	bp_fatal_at(bp_reader_name(r), bp_reader_line(r), "'# side:' must be "
	            "'right' or 'left', not '%s' (or give --side)", s);
}

struct run {
	struct fits F[2];         /* per side written (one for a fit) */
	int fitted;               /* the fits of --trial, done once */
	int trial_side;
};

static void process_table(const struct cmdline *c, struct bp_reader *r,
                          struct bp_writer *w, struct run *run,
                          const char *prov)
{
	struct plan p;
	struct dataset rows;
	struct regression g;
	int side, fit = c->hip == HIP_FUNCTIONAL || c->knee;
	int measure = c->legpts.n && c->hip == HIP_REGRESS;
	memset(&p, 0, sizeof p);
	memset(&rows, 0, sizeof rows);
	bp_reader_expect_kind_or_die(r, "markers");
	side = table_side(c, r);
	if (run->fitted && side != run->trial_side)
		bp_fatal_at(bp_reader_name(r), bp_reader_line(r), "the table is of "
		            "the %s side, the --trial fit of the %s side",
		            side_word(side), side_word(run->trial_side));
	plan_points(c, side, &p);
	plan_columns(r, &p);
	/* The fits on the table itself, or the measurement of the legs:
	 * a first pass over its rows. */
	if ((fit && !c->trial) || measure) {
		struct dataset d;
		memset(&d, 0, sizeof d);
		if (fit && !c->trial) {
			run_fits(c, r, &d, run->F, side);
		} else {
			plan_groups(c, &d, 0, 1);
			load_rows(r, &d);
		}
		regression_setup(c, &d, &g);
		dataset_free(&d);
		if (bp_reader_rewind_table(r) != BP_OK)
			bp_reader_die(r);
	} else {
		regression_setup(c, NULL, &g);
	}
	plan_groups(c, &rows, 0, 0);
	begin_output(c, r, w, &p, run->F, &g, prov);
	write_rows(c, r, w, &p, &rows, run->F, &g);
	if (c->hip == HIP_REGRESS && g.npel == 0)
		bp_warn_at(bp_reader_name(r), bp_reader_line(r), "no frame has "
		           "the pelvic markers (%s ...): every hip centre is NaN",
		           c->pelvis.v[0]);
	if (fit && !c->trial)
		fits_free(&run->F[0]);
	dataset_free(&rows);
	bp_strv_free(&p.out);
}

/* The fits of --trial, on its first table. */
static void fit_trial(const struct cmdline *c, struct run *run)
{
	struct bp_reader *t = bp_reader_open_or_die(c->trial, 0);
	struct dataset d;
	bp_reader_next_table_or_die(t);
	bp_reader_expect_kind_or_die(t, "markers");
	run->trial_side = table_side(c, t);
	memset(&d, 0, sizeof d);
	run_fits(c, t, &d, run->F, run->trial_side);
	run->fitted = 1;
	dataset_free(&d);
	bp_reader_close(t);
}

int main(int argc, char **argv)
{
	struct cmdline c;
	struct bp_reader *r;
	struct bp_writer *w;
	struct run run;
	char *prov;
	int st;

	bp_cli_init(argv[0]);
	parse_args(&c, argc, argv);
	prov = bp_cli_provenance_or_die(argc, argv);
	memset(&run, 0, sizeof run);
	if (c.trial)
		fit_trial(&c, &run);
	r = bp_reader_open_or_die(c.input, BP_READ_REWINDABLE);
	w = bp_writer_open_or_die(c.output);
	bp_reader_next_table_or_die(r);
	do {
		process_table(&c, r, w, &run, prov);
		st = bp_reader_next_table(r);
	} while (st == BP_OK);
	if (st != BP_EOF)
		bp_reader_die(r);
	bp_reader_close(r);
	fits_free(&run.F[0]);
	bp_writer_close_or_die(w);
	bp_strv_free(&c.pelvis);
	bp_strv_free(&c.thigh);
	bp_strv_free(&c.shank);
	bp_strv_free(&c.legpts);
	bp_rename_free(&c.ren);
	free(prov);
	return BP_EXIT_OK;
}
