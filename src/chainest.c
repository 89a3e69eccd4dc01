/*
 * chainest - femur and tibia estimated together through a knee joint
 * model (multi-body kinematic optimisation): at every frame the femur pose
 * and the knee's degrees of freedom are fitted to all markers of a thigh
 * and a shank cluster by weighted least squares, and the femoral and
 * tibial landmarks, calibrated in the static posture, are carried by the
 * two poses.  The knee's parameters come from the static's landmarks, a
 * file, the trial's own relative motion (SARA, SCoRE) or a calibration
 * over the trial.  See chainest(1).
 *
 * The estimation is the library's chain estimator (chain.h) and its
 * calibration; this program plans each table's columns, sets the model up,
 * feeds the estimator one frame at a time, writes the landmarks it carries
 * and reports what could not be estimated.
 */
#include "bpprog.h"
#include "bonepose/chain.h"
#include "bonepose/fbl.h"
#include "bonepose/functional.h"
#include "bonepose/knee.h"
#include "bonepose/sta.h"
#include "chainweights.h"
#include "subject.h"
#include "bonepose/estimate.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define RAD (3.14159265358979323846 / 180.0)
/* Located warnings of failed frames per table before they are counted. */
#define MAX_WARN 10

static void usage(void)
{
	printf(
"Usage: chainest [OPTION]... --static=FILE [FILE]\n"
"Estimate the femur and the tibia together through a knee joint model and\n"
"carry their anatomical landmarks, calibrated in the static posture, with\n"
"them.  Reads a marker stream (FILE or standard input) with a thigh and a\n"
"shank cluster and writes it with the landmark columns replaced by their\n"
"estimates.\n"
"\n"
"  -j, --joint=MODEL     free, spherical, universal, hinge or linkage [hinge]\n"
"  -a, --axis=FROM       the hinge axis or the joint centre: static (the\n"
"                        static's epicondyles), functional (SARA, SCoRE on\n"
"                        the trial), calibrate (fitted over the trial) or\n"
"                        file (--params) [static]\n"
"      --start=FROM      calibrate: start from functional, static or file\n"
"                        [functional]\n"
"  -P, --params=FILE     the knee's parameters (a 'kneeparams' table, as\n"
"                        --save-params writes); implies --axis=file\n"
"  -S, --save-params=FILE  write each table's parameters (and the\n"
"                        calibration's standard errors) to FILE\n"
"      --max-se=DEG,MM   calibrate: standard errors beyond these keep the\n"
"                        start parameters, with a warning [2,5]\n"
"  -s, --static=FILE     the reference: clusters and landmarks in the\n"
"                        static posture (mean of the first table's rows)\n"
"  -t, --thigh=LIST      thigh markers: names, globs or a '# cluster.NAME:'\n"
"                        name [ATH*,LTH*,PTH*]\n"
"  -k, --shank=LIST      shank markers [shank, else ASH*,LSH*,PSH*,MSH*]\n"
"      --femur=FH,LE,ME  the landmarks of the femur frame [FH,LE,ME]\n"
"      --tibia=MC,LC,MM,LM  those of the tibia frame [MC,LC,MM,LM]\n"
"  -w, --weights=LIST    marker weights NAME=W,... (after --sta-weights)\n"
"      --sta-weights=FILE  weights from an artifact table ('default':\n"
"                        stagen's Table 2): thigh markers 1 / (noise SD^2\n"
"                        + the variance) along each femoral axis\n"
"      --sta-isotropic   --sta-weights: one weight per marker, from the mean\n"
"                        of its three variances\n"
"      --sta-mean        --sta-weights: the mean squares (mean^2 + SD^2)\n"
"                        instead of the variances\n"
"      --noise-sd=MM     the instrumental noise SD of --sta-weights [1]\n"
"      --shank-noise-sd=MM  the shank markers' noise SD for --sta-weights\n"
"                        [--noise-sd]\n"
"  -W, --shank-weight=W  the shank cluster's weight as a whole [1]\n"
"      --trial-weights=WHEN  weights estimated from the trial: each thigh\n"
"                        marker's error variance along each femoral axis,\n"
"                        the shank cluster's from its rigidity: auto (when\n"
"                        the trial is read whole, is long enough and no\n"
"                        weights are given), on or off [auto]\n"
"      --sta-prior=FILE  an artifact table combined with the trial's own\n"
"                        estimates (implies --trial-weights=on)\n"
"      --trial-rounds=N  the trial's weights: reweighting rounds, at most [2]\n"
"      --trial-model=M   with the trial's weights, the thigh markers' artifact\n"
"                        model: none, mean (their mean displacements) or\n"
"                        angles (and linear in the knee and hip angles)\n"
"                        [mean]\n"
"      --fbl-params=FILE  linkage: a one-row 'fblparams' table [Table 1]\n");
	printf(
"      --subject=FILE    linkage: the attachment points ACLF PCLF ACLT PCLT\n"
"                        [the shipped subject-male-1.8m.tsv]\n"
"      --static-flexion=DEG  linkage: the model's flexion in the static\n"
"                        [found from the shank markers and landmarks]\n"
"      --max-iter=N      iterations per frame [50]\n"
"      --xtol=MM         converged when a step moves no marker more [1e-6]\n"
"      --max-rms=MM      a frame with a larger RMS residual is NaN [none]\n"
"      --calib-iter=N    calibrate: outer iterations [100]\n"
"      --calib-xtol=MM   calibrate: convergence, as --xtol [1e-6]\n"
"      --calib-method=M  calibrate: joint (Schur) or nested [joint]\n"
"      --calib-frames=N  calibrate on at most N frames of a longer trial,\n"
"                        spread over it (0: all) [2000]\n"
"  -p, --pose=FILE       also write both segments' poses\n"
"  -J, --coords=FILE     also write the joint's coordinates (deg, mm)\n"
"  -R, --residuals=FILE  also write each frame's RMS and marker residuals\n"
"  -v, --verbose         the knee's parameters on standard error\n"
BP_HELP_OUTPUT("")
BP_HELP_QUIET("", "warnings")
BP_HELP_END("")
"\n"
"A frame that cannot be solved is written NaN with a warning; the stream\n"
"goes on.  See chainest(1), bonepose(7).\n");
	exit(BP_EXIT_OK);
}

enum source { SRC_STATIC, SRC_FUNCTIONAL, SRC_CALIBRATE, SRC_FILE };
static const char *const source_names[] = {"static", "functional",
                                           "calibrate", "file", NULL};

struct cmdline {
	enum bp_knee_model joint;
	int source, start;
	const char *static_path, *thigh, *shank, *femur, *tibia;
	const char *params, *save, *fbl_params, *subject, *weights, *sta;
	double noise_sd, shank_sd, shank_weight, static_flexion, max_se_deg,
	       max_se_mm;
	int sta_iso, sta_mean;
	int trial_w;           /* TW_AUTO, TW_ON, TW_OFF */
	int trial_model;       /* enum bp_chain_model */
	int tw_given;          /* --trial-model or --trial-rounds given */
	int given_w;           /* --sta-weights, --weights or --shank-weight */
	const char *sta_prior;
	int start_given;          /* --start */
	const char *calib_opt;    /* the last calibration option given */
	const char *iter_opt;     /* the last of --max-iter and --xtol */
	struct bp_chain_opts copt;
	struct bp_chain_calib_opts calib;
	const char *pose_path, *coords_path, *resid_path, *output, *input;
	int verbose;
};

enum { O_START = 256, O_MAXSE, O_FEMUR, O_TIBIA, O_STA, O_NOISE, O_SNOISE,
       O_STAISO, O_STAMEAN, O_FBL,
       O_SUBJECT, O_FLEX0, O_MAXIT, O_XTOL, O_MAXRMS, O_CITER, O_CXTOL,
       O_CMETHOD, O_TRIALW, O_PRIOR, O_CFRAMES, O_TMODEL, O_TROUNDS };

enum { TW_AUTO, TW_ON, TW_OFF };
/* --trial-weights=auto: the fewest frames of a trial that gets them. */
#define TRIAL_W_MIN_FRAMES 50

static void defaults(struct cmdline *c)
{
	memset(c, 0, sizeof *c);
	c->joint = BP_KNEE_HINGE;
	c->source = SRC_STATIC;
	c->start = SRC_FUNCTIONAL;
	c->femur = "FH,LE,ME";
	c->tibia = "MC,LC,MM,LM";
	c->noise_sd = NAN;
	c->shank_sd = NAN;
	c->shank_weight = 1;
	c->static_flexion = NAN;
	c->max_se_deg = 2;
	c->max_se_mm = 5;
	bp_chain_opts_default(&c->copt);
	bp_chain_calib_opts_default(&c->calib);
	c->calib.max_frames = 2000;
	c->trial_model = BP_CHAIN_MODEL_MEAN;
}

/* The solver's options; 1 if ch was one of them. */
static int solver_option(struct cmdline *c, int ch, const char *arg)
{
	static const char *const cm[] = {"joint", "nested", NULL};
	/* for the options that do nothing in some combinations */
	if (ch == O_MAXIT)
		c->iter_opt = "--max-iter";
	else if (ch == O_XTOL)
		c->iter_opt = "--xtol";
	else if (ch == O_CITER)
		c->calib_opt = "--calib-iter";
	else if (ch == O_CXTOL)
		c->calib_opt = "--calib-xtol";
	else if (ch == O_CMETHOD)
		c->calib_opt = "--calib-method";
	else if (ch == O_MAXSE)
		c->calib_opt = "--max-se";
	switch (ch) {
	case O_MAXIT:
		c->copt.max_iter = (int)bp_opt_long_or_die("--max-iter", arg, 1,
		                                           100000);
		return 1;
	case O_XTOL:
		c->copt.xtol = bp_opt_double_or_die("--xtol", arg, 1e-15, 1e3);
		return 1;
	case O_MAXRMS:
		c->copt.max_rms = bp_opt_double_or_die("--max-rms", arg, 0, 1e12);
		return 1;
	case O_CITER:
		c->calib.max_iter = (int)bp_opt_long_or_die("--calib-iter", arg, 1,
		                                            100000);
		return 1;
	case O_CXTOL:
		c->calib.xtol = bp_opt_double_or_die("--calib-xtol", arg, 1e-15,
		                                     1e3);
		return 1;
	case O_CMETHOD:
		c->calib.method = (enum bp_chain_calib_method)bp_opt_choice_or_die(
		        "--calib-method", arg, cm);
		return 1;
	case O_CFRAMES:
		c->calib.max_frames = (size_t)bp_opt_long_or_die("--calib-frames",
		                                                 arg, 0, 1000000000);
		if (c->calib.max_frames > 0 && c->calib.max_frames < 10)
			bp_fatal_usage("--calib-frames: '%s': 0, or at least 10",
			               arg);
		return 1;
	case O_TROUNDS:
		c->calib.max_rounds = (int)bp_opt_long_or_die("--trial-rounds", arg,
		                                              0, 1000);
		c->tw_given = 1;
		return 1;
	case O_TMODEL: {
		static const char *const tm[] = {"none", "mean", "angles", NULL};
		c->trial_model = bp_opt_choice_or_die("--trial-model", arg, tm);
		c->tw_given = 1;
		return 1;
	}
	case O_TRIALW: {
		static const char *const tw[] = {"auto", "on", "off", NULL};
		c->trial_w = bp_opt_choice_or_die("--trial-weights", arg, tw);
		return 1;
	}
	case O_MAXSE: {
		double v[3];
		char buf[256];
		snprintf(buf, sizeof buf, "%s,0", arg);
		bp_opt_vec3_or_die("--max-se", buf, v);
		if (!(v[0] > 0) || !(v[1] > 0))
			bp_fatal_usage("--max-se: '%s' is not DEG,MM (both above "
			               "0)", arg);
		c->max_se_deg = v[0];
		c->max_se_mm = v[1];
		return 1;
	}
	}
	return 0;
}

/* The model's and the inputs' options; 1 if ch was one of them. */
static int model_option(struct cmdline *c, int ch, const char *arg)
{
	static const char *const models[] = {"free", "spherical", "universal",
	                                     "hinge", "linkage", NULL};
	static const char *const starts[] = {"static", "functional", "file",
	                                     NULL};
	static const int start_src[] = {SRC_STATIC, SRC_FUNCTIONAL, SRC_FILE};
	switch (ch) {
	case 'j':
		c->joint = (enum bp_knee_model)bp_opt_choice_or_die("--joint", arg,
		                                                    models);
		return 1;
	case 'a':
		c->source = bp_opt_choice_or_die("--axis", arg, source_names);
		return 1;
	case O_START:
		c->start = start_src[bp_opt_choice_or_die("--start", arg, starts)];
		c->start_given = 1;
		return 1;
	case 'P': c->params = arg; return 1;
	case 'S': c->save = arg; return 1;
	case 's': c->static_path = arg; return 1;
	case 't': c->thigh = arg; return 1;
	case 'k': c->shank = arg; return 1;
	case O_FEMUR: c->femur = arg; return 1;
	case O_TIBIA: c->tibia = arg; return 1;
	case 'w': c->weights = arg; c->given_w = 1; return 1;
	case O_STA: c->sta = arg; c->given_w = 1; return 1;
	case O_PRIOR: c->sta_prior = arg; return 1;
	case O_NOISE:
		c->noise_sd = bp_opt_double_or_die("--noise-sd", arg, 1e-6, 1e6);
		return 1;
	case O_SNOISE:
		c->shank_sd = bp_opt_double_or_die("--shank-noise-sd", arg, 1e-6,
		                                   1e6);
		return 1;
	case O_STAISO: c->sta_iso = 1; return 1;
	case O_STAMEAN: c->sta_mean = 1; return 1;
	case 'W':
		c->shank_weight = bp_opt_double_or_die("--shank-weight", arg, 1e-12,
		                                       1e12);
		c->given_w = 1;
		return 1;
	case O_FBL: c->fbl_params = arg; return 1;
	case O_SUBJECT: c->subject = arg; return 1;
	case O_FLEX0:
		c->static_flexion = bp_opt_double_or_die("--static-flexion", arg,
		                                         -30, 150);
		return 1;
	case 'p': c->pose_path = arg; return 1;
	case 'J': c->coords_path = arg; return 1;
	case 'R': c->resid_path = arg; return 1;
	case 'v': c->verbose = 1; return 1;
	}
	return 0;
}

static void check_args(struct cmdline *c, int source_given)
{
	int rot = c->joint != BP_KNEE_FREE && c->joint != BP_KNEE_LINKAGE;
	if (!c->static_path)
		bp_fatal_usage("--static=FILE is required (the reference "
		               "configuration)");
	if (c->params && !source_given)
		c->source = SRC_FILE;
	if (!rot && source_given)
		bp_fatal_usage("--axis=%s: the %s model has no axis or centre",
		               source_names[c->source],
		               bp_knee_model_name(c->joint));
	if (!rot && c->params)
		bp_fatal_usage("--params: the %s model has no parameters to "
		               "read (linkage: --fbl-params)",
		               bp_knee_model_name(c->joint));
	if (c->source == SRC_FILE && !c->params)
		bp_fatal_usage("--axis=file needs --params=FILE");
	if (c->source == SRC_CALIBRATE && c->start == SRC_FILE && !c->params)
		bp_fatal_usage("--start=file needs --params=FILE");
	if (c->params && c->source != SRC_FILE &&
	    !(c->source == SRC_CALIBRATE && c->start == SRC_FILE))
		bp_fatal_usage("--params with --axis=%s: nothing would read it",
		               source_names[c->source]);
	if (c->save && !rot)
		bp_fatal_usage("--save-params: the %s model has no parameters",
		               bp_knee_model_name(c->joint));
	if ((c->fbl_params || c->subject || !isnan(c->static_flexion)) &&
	    c->joint != BP_KNEE_LINKAGE)
		bp_fatal_usage("--fbl-params, --subject and --static-flexion "
		               "apply to --joint=linkage only");
	/* An option that would do nothing here is a usage error naming what
	 * it needs, never a silent no-op (--noise-sd also qualifies
	 * --sta-prior). */
	if (!c->sta && (c->sta_iso || c->sta_mean ||
	                (!isnan(c->noise_sd) && !c->sta_prior) ||
	                !isnan(c->shank_sd)))
		bp_fatal_usage("%s qualifies --sta-weights, which is not given",
		               c->sta_iso ? "--sta-isotropic"
		               : c->sta_mean ? "--sta-mean"
		               : !isnan(c->shank_sd) ? "--shank-noise-sd"
		                                     : "--noise-sd");
	if (c->sta_prior && c->sta)
		bp_fatal_usage("--sta-prior and --sta-weights: give one table");
	if (c->sta_prior && c->trial_w == TW_OFF)
		bp_fatal_usage("--sta-prior needs the trial's weights "
		               "(--trial-weights=off)");
	if (c->tw_given && c->trial_w == TW_OFF)
		bp_fatal_usage("--trial-model and --trial-rounds qualify the "
		               "trial's weights, which --trial-weights=off turns "
		               "off");
	if (c->sta_prior)
		c->trial_w = TW_ON;
	if (c->source != SRC_CALIBRATE && (c->start_given || c->calib_opt))
		bp_fatal_usage("%s applies to --axis=calibrate only",
		               c->start_given ? "--start" : c->calib_opt);
	/* free, unless the thigh is weighted per axis, is two closed-form
	 * SVD fits: nothing iterates */
	if (c->joint == BP_KNEE_FREE && c->iter_opt && (!c->sta || c->sta_iso) &&
	    c->trial_w != TW_ON)
		bp_fatal_usage("%s: --joint=free is solved in closed form (an SVD "
		               "fit per segment) unless --sta-weights or "
		               "--trial-weights=on weights the thigh per axis",
		               c->iter_opt);
	if (c->weights) /* checked now, before any input is read */
		bp_opt_weights_check_or_die("--weights", c->weights);
	if (isnan(c->noise_sd))
		c->noise_sd = 1;
	if (isnan(c->shank_sd))
		c->shank_sd = c->noise_sd;
	c->copt.w_shank_cluster = c->shank_weight;
}

static void parse_args(struct cmdline *c, int argc, char **argv)
{
	static const struct option longopts[] = {
		{"joint", required_argument, NULL, 'j'},
		{"axis", required_argument, NULL, 'a'},
		{"start", required_argument, NULL, O_START},
		{"params", required_argument, NULL, 'P'},
		{"save-params", required_argument, NULL, 'S'},
		{"max-se", required_argument, NULL, O_MAXSE},
		{"static", required_argument, NULL, 's'},
		{"thigh", required_argument, NULL, 't'},
		{"shank", required_argument, NULL, 'k'},
		{"femur", required_argument, NULL, O_FEMUR},
		{"tibia", required_argument, NULL, O_TIBIA},
		{"weights", required_argument, NULL, 'w'},
		{"sta-weights", required_argument, NULL, O_STA},
		{"noise-sd", required_argument, NULL, O_NOISE},
		{"shank-noise-sd", required_argument, NULL, O_SNOISE},
		{"sta-isotropic", no_argument, NULL, O_STAISO},
		{"sta-mean", no_argument, NULL, O_STAMEAN},
		{"shank-weight", required_argument, NULL, 'W'},
		{"fbl-params", required_argument, NULL, O_FBL},
		{"subject", required_argument, NULL, O_SUBJECT},
		{"static-flexion", required_argument, NULL, O_FLEX0},
		{"max-iter", required_argument, NULL, O_MAXIT},
		{"xtol", required_argument, NULL, O_XTOL},
		{"max-rms", required_argument, NULL, O_MAXRMS},
		{"calib-iter", required_argument, NULL, O_CITER},
		{"calib-xtol", required_argument, NULL, O_CXTOL},
		{"calib-method", required_argument, NULL, O_CMETHOD},
		{"calib-frames", required_argument, NULL, O_CFRAMES},
		{"trial-weights", required_argument, NULL, O_TRIALW},
		{"sta-prior", required_argument, NULL, O_PRIOR},
		{"trial-model", required_argument, NULL, O_TMODEL},
		{"trial-rounds", required_argument, NULL, O_TROUNDS},
		{"pose", required_argument, NULL, 'p'},
		{"coords", required_argument, NULL, 'J'},
		{"residuals", required_argument, NULL, 'R'},
		{"verbose", no_argument, NULL, 'v'},
		BP_CLI_COMMON_LONGOPTS,
		{NULL, 0, NULL, 0}};
	int ch, source_given = 0;
	defaults(c);
	while ((ch = getopt_long(argc, argv, "a:hJ:j:k:o:P:p:qR:S:s:t:VvW:w:",
	                         longopts, NULL)) != -1) {
		source_given |= ch == 'a';
		if (!model_option(c, ch, optarg) && !solver_option(c, ch, optarg))
			bp_cli_common_option_or_exit(ch, optarg, &c->output, usage);
	}
	bp_cli_operand_or_die(argc, argv, optind, &c->input);
	check_args(c, source_given);
}

/* ---- the static: anatomical frames and the knee's static pose -------- */

struct ref {
	struct bp_static st;
	int side;                   /* BP_RIGHT or BP_LEFT */
	struct bp_strv fl, tl;      /* the frames' landmark names (3 and 4) */
	struct bp_pose F0, T0, J0;  /* femur, tibia (laboratory) and the
	                               tibia in the femur, in the static */
};

static void frame_names(struct bp_strv *v, const char *list, size_t n,
                        const char *opt)
{
	if (bp_strv_split_list(v, list) != BP_OK || v->n != n)
		bp_fatal_usage("%s: '%s' is not a list of %zu landmark names", opt,
		               list, n);
}

static void ref_read(const struct cmdline *c, struct ref *f)
{
	const double *p[4];
	const char *sd;
	size_t i;
	bp_static_read_or_die(&f->st, c->static_path);
	bp_strv_init(&f->fl);
	bp_strv_init(&f->tl);
	frame_names(&f->fl, c->femur, 3, "--femur");
	frame_names(&f->tl, c->tibia, 4, "--tibia");
	sd = bp_meta_get(&f->st.meta, "side");
	f->side = sd && strcmp(sd, "left") == 0 ? BP_LEFT : BP_RIGHT;
	for (i = 0; i < 3; i++)
		p[i] = bp_static_point_or_die(&f->st, f->fl.v[i], "femoral landmark");
	if (bp_femur_frame(&f->F0, p[0], p[1], p[2], f->side) != BP_OK)
		bp_fatal_at(c->static_path, 0, "the femoral landmarks %s are "
		            "collinear: no femur frame", c->femur);
	for (i = 0; i < 4; i++)
		p[i] = bp_static_point_or_die(&f->st, f->tl.v[i], "tibial landmark");
	if (bp_tibia_frame(&f->T0, p[0], p[1], p[2], p[3], f->side) != BP_OK)
		bp_fatal_at(c->static_path, 0, "the tibial landmarks %s define "
		            "no tibia frame", c->tibia);
	{
		struct bp_pose Fi;
		bp_pose_invert(&Fi, &f->F0);
		bp_pose_compose(&f->J0, &Fi, &f->T0);
	}
}

static void ref_free(struct ref *f)
{
	bp_static_free(&f->st);
	bp_strv_free(&f->fl);
	bp_strv_free(&f->tl);
}

/* ---- per table: clusters, landmarks, weights ------------------------- */

struct seg {
	struct bp_strv names;  /* markers or landmarks */
	long (*idx)[3];        /* their input columns (-1: none) */
	double *loc;           /* in the segment's anatomical frame, n x 3 */
	double *w;             /* markers: weights */
	double *wc;            /* thigh: per-coordinate weights along the
	                          femur frame's axes (n x 3), multiplying w */
};

struct table {
	struct seg th, sh;     /* thigh and shank clusters */
	struct seg lf, lt;     /* femoral and tibial landmarks */
	struct bp_strv out;    /* output columns */
	size_t nin;            /* input columns */
	long framecol, timecol, trial;
	struct bp_knee knee;
	struct bp_chain *ch;
	double *rows;          /* the trial's input rows (buffered tables) */
	size_t nrows;
	int tw;                /* 1: weights from the trial */
	struct bp_chain_weights wt;  /* the chain's: th's, then the trial's */
	double *prior;         /* --sta-prior: the thigh markers' variances
	                          (nt x 3, NaN: not in the table) */
};

/* A metadata value of the stream, or else of the static. */
static const char *meta_either(const struct bp_reader *r,
                               const struct ref *f, const char *key)
{
	const char *v = bp_meta_get(bp_reader_meta(r), key);
	return v ? v : bp_meta_get(&f->st.meta, key);
}

/* The local coordinates (frame P of the static) and input columns of the
 * names of g; weights 1. */
static void seg_data(struct bp_reader *r, const struct ref *f, struct seg *g,
                     const struct bp_pose *P, const char *what)
{
	size_t i, n = g->names.n;
	g->idx = malloc((n + 1) * sizeof *g->idx);
	g->loc = malloc((3 * n + 1) * sizeof *g->loc);
	g->w = malloc((n + 1) * sizeof *g->w);
	g->wc = malloc((3 * n + 1) * sizeof *g->wc);
	if (!g->idx || !g->loc || !g->w || !g->wc)
		bp_fatal_nomem();
	for (i = 0; i < n; i++) {
		if (bp_reader_find_point(r, g->names.v[i], g->idx[i]) != BP_OK)
			g->idx[i][0] = g->idx[i][1] = g->idx[i][2] = -1;
		bp_pose_apply_inv(g->loc + 3 * i, P,
		                  bp_static_point_or_die(&f->st, g->names.v[i],
		                                         what));
		g->w[i] = 1;
		g->wc[3 * i] = g->wc[3 * i + 1] = g->wc[3 * i + 2] = 1;
	}
}

/* The clusters (bp_cluster_or_die()): --thigh, else the paper's thigh
 * markers; --shank, else the metadata's '# cluster.shank:', else the
 * shank markers' usual names. */
static void clusters(const struct cmdline *c, struct bp_reader *r,
                     const struct ref *f, struct table *t)
{
	const char *file = bp_reader_name(r);
	const char *shank = c->shank, *from = NULL;
	size_t i;
	if (!shank && meta_either(r, f, "cluster.shank")) {
		shank = "shank";
		from = "the metadata's '# cluster.shank:'";
	} else if (!shank) {
		shank = "ASH*,LSH*,PSH*,MSH*";
		from = "the default ASH*,LSH*,PSH*,MSH*; give --shank";
	}
	bp_cluster_or_die(r, &f->st, c->thigh ? c->thigh : "ATH*,LTH*,PTH*",
	                  "--thigh", "thigh", c->thigh ? NULL : "the default "
	                  "ATH*,LTH*,PTH*; give --thigh", &t->th.names);
	bp_cluster_or_die(r, &f->st, shank, "--shank", "shank", from,
	                  &t->sh.names);
	if (t->th.names.n < 3 || t->sh.names.n < 1)
		bp_fatal_at(file, bp_reader_line(r), "the thigh cluster has %zu "
		            "markers and the shank %zu: at least 3 and 1 are "
		            "needed", t->th.names.n, t->sh.names.n);
	for (i = 0; i < t->sh.names.n; i++)
		if (bp_strv_find(&t->th.names, t->sh.names.v[i]) >= 0)
			bp_fatal_at(file, bp_reader_line(r), "marker '%s' is in "
			            "both clusters", t->sh.names.v[i]);
	seg_data(r, f, &t->th, &f->F0, "thigh marker");
	seg_data(r, f, &t->sh, &f->T0, "shank marker");
}

/* A segment's landmarks: its frame's, then the segment's others
 * (bp_landmarks_or_die(): the '# segment.SEG:' points that '# landmarks:'
 * names). */
static void landmarks(struct bp_reader *r, const struct ref *f,
                      const char *segname, const struct bp_strv *frame,
                      struct seg *g, const struct bp_pose *P)
{
	size_t i;
	for (i = 0; i < frame->n; i++)
		bp_nomem_or_die(bp_strv_add_unique(&g->names, frame->v[i]));
	bp_landmarks_or_die(r, &f->st, segname, NULL, NULL, NULL, &g->names);
	seg_data(r, f, g, P, "landmark");
}

/* An artifact table, "default" the shipped one. */
static void sta_table_or_die(struct bp_sta_table *tab, const char *path)
{
	struct bp_error err;
	char *def = NULL;
	if (strcmp(path, "default") == 0 &&
	    bp_sta_default_table_path(&def, &err) != BP_OK)
		bp_fatal_error(&err);
	if (bp_sta_table_load(tab, def ? def : path, &err) != BP_OK)
		bp_fatal_error(&err);
	free(def);
}

/* --sta-prior: each thigh marker's error variance along each femoral axis
 * about its mean position (which the trial's weighting fits), noise^2 +
 * SD^2, NaN for a marker the table does not have. */
static void prior_table(const struct cmdline *c, struct table *t)
{
	struct bp_sta_table tab;
	sta_table_or_die(&tab, c->sta_prior);
	t->prior = malloc((3 * t->th.names.n + 1) * sizeof *t->prior);
	if (!t->prior)
		bp_fatal_nomem();
	bp_sta_variances(&tab, (const char *const *)t->th.names.v, t->th.names.n,
	                 c->noise_sd, 0, 0, t->prior);
	bp_sta_table_free(&tab);
}

/*
 * Weights: --sta-weights, then --weights.  The inverse of each
 * coordinate's error variance about the marker's static position:
 * instrumental noise plus the table's artifact variance (--sta-mean: its
 * mean square, the mean included, since the model puts the marker where
 * the static has it).  The table's SDs are along the femur anatomical
 * frame's axes, so a thigh marker gets one weight per axis
 * (bp_chain_opts.wc_thigh); --sta-isotropic, and the shank markers (the
 * table's frame is not the tibia's), one weight from the mean of the
 * three.  The shank markers' noise is --shank-noise-sd.
 */
static void weights(const struct cmdline *c, struct bp_reader *r,
                    struct table *t)
{
	struct seg *g[2] = {&t->th, &t->sh};
	struct bp_strv wl;
	double *wv;
	size_t i, k;
	int j;
	if (c->sta) {
		struct bp_sta_table tab;
		sta_table_or_die(&tab, c->sta);
		for (k = 0; k < 2; k++)
			bp_nomem_or_die(bp_sta_marker_weights(
			        &tab, (const char *const *)g[k]->names.v,
			        g[k]->names.n, k ? c->shank_sd : c->noise_sd,
			        c->sta_mean, k == 0 && !c->sta_iso, g[k]->w,
			        g[k]->wc));
		bp_sta_table_free(&tab);
	}
	if (c->sta_prior)
		prior_table(c, t);
	if (!c->weights)
		return;
	bp_opt_weights_or_die("--weights", c->weights, &wl, &wv);
	for (i = 0; i < wl.n; i++) {
		long m = -1;
		for (k = 0; k < 2 && m < 0; k++)
			if ((m = bp_strv_find(&g[k]->names, wl.v[i])) >= 0) {
				g[k]->w[m] = wv[i];
				for (j = 0; j < 3; j++)
					g[k]->wc[3 * m + j] = 1;
			}
		if (m < 0)
			bp_fatal_at(bp_reader_name(r), bp_reader_line(r),
			            "--weights: '%s' is not a cluster marker",
			            wl.v[i]);
	}
	bp_strv_free(&wl);
	free(wv);
}

static void seg_free(struct seg *g)
{
	bp_strv_free(&g->names);
	free(g->idx);
	free(g->loc);
	free(g->w);
	free(g->wc);
}

static void table_free(struct table *t)
{
	seg_free(&t->th);
	seg_free(&t->sh);
	seg_free(&t->lf);
	seg_free(&t->lt);
	bp_strv_free(&t->out);
	bp_chain_free(t->ch);
	free(t->prior);
	bp_chain_weights_free(&t->wt);
	free(t->rows);
}

/* ---- the knee's parameters ------------------------------------------ */

/* --params, read once: the program's words for a file of another
 * model, the library's for the rest. */
static void params_read(const struct cmdline *c,
                        struct bp_chain_paramfile *pf)
{
	struct bp_error err;
	int st;
	bp_input_note_or_die(c->params);
	st = bp_chain_params_read(pf, c->params, c->joint, &err);
	if (st == BP_EINVAL)
		bp_fatal_at(c->params, 0, "the parameters are of the '%s' model, "
		            "not of --joint=%s",
		            pf->model ? pf->model : "(no # model:)",
		            bp_knee_model_name(c->joint));
	if (st != BP_OK)
		bp_fatal_error(&err);
}

/* What the knee's set-up tells the metadata, --verbose and
 * --save-params. */
struct kneeinfo {
	const char *from;      /* "static", "functional", ... */
	int calibrated;        /* 1: bp_chain_calibrate() ran */
	int kept_start;        /* 1: its result was refused */
	struct bp_chain_calib_info cal;
	int weighted;          /* 1: the trial's weights were found */
	struct bp_chain_calib_info wcal;  /* and how (rounds, shank) */
	double match;          /* linkage: the static's fit, mm */
	double q0;             /* linkage: the static's flexion, rad */
};

/* The hinge on the transepicondylar axis (LE - ME, pointing right, through
 * their midpoint), or the centre at the epicondyles' midpoint. */
static void static_params(const struct cmdline *c, const struct ref *f,
                          struct bp_knee_params *p)
{
	double le[3], me[3];
	bp_pose_apply_inv(le, &f->F0, bp_static_point_or_die(&f->st, f->fl.v[1],
	                                                     "landmark"));
	bp_pose_apply_inv(me, &f->F0, bp_static_point_or_die(&f->st, f->fl.v[2],
	                                                     "landmark"));
	if (bp_knee_params_epicondyles(p, c->joint, le, me) != BP_OK)
		bp_fatal_at(c->static_path, 0, "the epicondyles coincide");
}

/* The markers of a row into y (thigh) and z (shank). */
static void gather(const struct table *t, const double *v, double *y,
                   double *z)
{
	size_t i, k;
	for (i = 0; i < t->th.names.n; i++)
		for (k = 0; k < 3; k++)
			y[3 * i + k] = v[t->th.idx[i][k]];
	for (i = 0; i < t->sh.names.n; i++)
		for (k = 0; k < 3; k++)
			z[3 * i + k] = v[t->sh.idx[i][k]];
}

/* The markers of the table's rows that a calibration of at most max
 * frames fits (bp_chain_subsample(); 0: all), from its rows: Y (n x nt x
 * 3, to free), Z (n x ns x 3); returns n. */
static size_t trial_markers(const struct table *t, size_t max, double **Y,
                            double **Z)
{
	size_t n = bp_chain_subsample_count(t->nrows, max), nt = t->th.names.n,
	       ns = t->sh.names.n, k;
	*Y = malloc((3 * nt * n + 1) * sizeof **Y);
	*Z = malloc((3 * ns * n + 1) * sizeof **Z);
	if (!*Y || !*Z)
		bp_fatal_nomem();
	for (k = 0; k < n; k++)
		gather(t, t->rows + bp_chain_subsample(t->nrows, max, k) * t->nin,
		       *Y + 3 * nt * k, *Z + 3 * ns * k);
	return n;
}

/* The functional parameters of the table's markers (at most max frames:
 * trial_markers()). */
static void functional_params(const struct cmdline *c, struct bp_reader *r,
                              const struct table *t, size_t max,
                              struct bp_knee_params *p)
{
	struct bp_chain_functional_info info;
	struct bp_error err;
	double *Y, *Z;
	size_t n = trial_markers(t, max, &Y, &Z);
	int st = bp_chain_functional(p, c->joint, t->th.loc, t->th.names.n,
	                             t->sh.loc, t->sh.names.n, Y, Z, n, NULL,
	                             &info, &err);
	free(Y);
	free(Z);
	if (st != BP_OK)
		bp_fatal_at(bp_reader_name(r), bp_reader_line(r), "--axis=%s: %s",
		            source_names[c->source], err.msg);
	if (info.fallback)
		bp_warn_at(bp_reader_name(r), bp_reader_line(r), "SCoRE refuses "
		           "the trial (the knee turns about one axis only): the "
		           "%s centre is SARA's point nearest the epicondyles' "
		           "midpoint, undetermined along the axis",
		           bp_knee_model_name(c->joint));
}

/* Whether the calibration's standard errors are within --max-se. */
static int se_ok(const struct cmdline *c, const struct bp_chain_calib_info *i)
{
	double dir, pos;
	bp_chain_calib_se_size(i, c->joint, &dir, &pos);
	if (c->joint == BP_KNEE_HINGE)
		return dir <= c->max_se_deg * RAD && pos <= c->max_se_mm;
	return pos <= c->max_se_mm;
}

/* The chain's options with the table's weights. */
static struct bp_chain_opts chain_opts(const struct cmdline *c,
                                       const struct table *t)
{
	struct bp_chain_opts o = c->copt;
	o.w_shank = t->sh.w;
	bp_chain_weights_opts(&t->wt, &o);
	return o;
}

/* bp_chain_weights_calibrate() on the table's frames (--calib-frames of
 * them) with its weights, the knee k (fit_theta 0: the trial's weights
 * alone), finding the trial's weights when the table gets them. */
static int run_calibration(const struct cmdline *c, struct table *t,
                           struct bp_knee *k, int fit_theta,
                           struct bp_chain_calib_info *info,
                           struct bp_error *err)
{
	struct bp_chain_opts o = chain_opts(c, t);
	struct bp_chain_calib_opts co = c->calib;
	double *Y, *Z;
	size_t n = trial_markers(t, c->calib.max_frames, &Y, &Z);
	int st;
	co.max_frames = 0;  /* trial_markers() took the frames */
	co.fit_theta = fit_theta;
	if (t->tw) {
		co.weighting = BP_CHAIN_W_TRIAL;
		co.prior = t->prior;
		co.model = (enum bp_chain_model)c->trial_model;
	}
	st = bp_chain_weights_calibrate(&t->wt, k, t->sh.loc, t->sh.names.n, Y,
	                                Z, n, &o, &co, info, err);
	free(Y);
	free(Z);
	return st;
}

/* The trial's weights at the table's knee parameters (the frames fitted,
 * the parameters kept), for the sources other than a calibration, and
 * after a calibration that was refused. */
static void trial_weights(const struct cmdline *c, struct bp_reader *r,
                          struct table *t, struct kneeinfo *ki)
{
	struct bp_chain_calib_info info;
	struct bp_knee k = t->knee;
	struct bp_error err;
	int st = run_calibration(c, t, &k, 0, &info, &err);
	if (st == BP_ENOMEM)
		bp_fatal_nomem();
	if (bp_chain_weights_adopt(&t->wt) == BP_OK) {
		ki->weighted = 1;
		ki->wcal = info;
	} else
		bp_warn_at(bp_reader_name(r), bp_reader_line(r), "the trial's "
		           "weights: %s: the given weights are used", err.msg);
}

static void calibrate(const struct cmdline *c, struct bp_reader *r,
                      struct table *t, struct kneeinfo *ki)
{
	struct bp_knee k = t->knee;
	struct bp_error err;
	const char *file = bp_reader_name(r);
	long line = bp_reader_line(r);
	int st = run_calibration(c, t, &k, 1, &ki->cal, &err);
	ki->calibrated = 1;
	if ((st == BP_OK || st == BP_ENOCONV) && se_ok(c, &ki->cal) &&
	    bp_chain_weights_adopt(&t->wt) == BP_OK) {
		ki->weighted = 1;
		ki->wcal = ki->cal;
	}
	if (st == BP_ENOMEM)
		bp_fatal_nomem();
	if (st == BP_ENOCONV)
		bp_warn_at(file, line, "%s (the best parameters found are "
		           "used)", err.msg);
	else if (st != BP_OK) {
		bp_warn_at(file, line, "calibration: %s: the %s parameters are "
		           "used", err.msg, source_names[c->start]);
		ki->kept_start = 1;
		return;
	}
	if (!se_ok(c, &ki->cal)) {
		double dir, pos;
		bp_chain_calib_se_size(&ki->cal, c->joint, &dir, &pos);
		if (c->joint == BP_KNEE_HINGE)
			bp_warn_at(file, line, "calibration: standard errors %.3g "
			           "deg (direction), %.3g mm (position) beyond "
			           "--max-se: the trial hardly determines the axis "
			           "(too little motion?): the %s parameters are used",
			           dir / RAD, pos, source_names[c->start]);
		else
			bp_warn_at(file, line, "calibration: standard error %.3g mm "
			           "beyond --max-se: the trial hardly determines the "
			           "centre (motion about one axis only?): the %s "
			           "parameters are used", pos, source_names[c->start]);
		ki->kept_start = 1;
		return;
	}
	t->knee = k;
}

static void linkage_knee(const struct cmdline *c, const struct ref *f,
                         struct table *t, struct kneeinfo *ki)
{
	struct bp_subject subj;
	struct bp_fbl_params par;
	struct bp_fbl fbl;
	struct bp_error err;
	char *path = c->subject ? NULL : bp_datafile_or_die("subject-male-1.8m.tsv");
	size_t n = t->sh.names.n + t->lt.names.n;
	double *pts = malloc(3 * n * sizeof *pts);
	const char *sp = c->subject ? c->subject : path;
	if (!pts)
		bp_fatal_nomem();
	bp_fbl_params_default(&par);
	if (c->fbl_params)
		bp_fbl_params_read_or_die(&par, c->fbl_params);
	if (bp_subject_read(&subj, sp, &err) != BP_OK)
		bp_fatal_error(&err);
	if (bp_subject_fbl(&fbl, &par, &subj, sp, &err) != BP_OK)
		bp_fatal_error(&err);
	memcpy(pts, t->sh.loc, 3 * t->sh.names.n * sizeof *pts);
	memcpy(pts + 3 * t->sh.names.n, t->lt.loc,
	       3 * t->lt.names.n * sizeof *pts);
	if (bp_knee_init_linkage(&t->knee, &fbl, &f->J0, c->static_flexion * RAD,
	                         pts, n, &ki->match, &err) != BP_OK)
		bp_fatal_at(c->static_path, 0, "linkage: %s", err.msg);
	ki->q0 = t->knee.q0;
	bp_subject_free(&subj);
	free(pts);
	free(path);
}

/* The table's knee model, from the source of its parameters. */
static void knee_setup(const struct cmdline *c, struct bp_reader *r,
                       const struct ref *f,
                       const struct bp_chain_paramfile *pf, size_t tabno,
                       struct table *t, struct kneeinfo *ki)
{
	struct bp_knee_params p;
	struct bp_error err;
	int from = c->source == SRC_CALIBRATE ? c->start : c->source;
	memset(ki, 0, sizeof *ki);
	ki->match = ki->q0 = NAN;
	ki->from = c->joint == BP_KNEE_FREE || c->joint == BP_KNEE_LINKAGE
	                   ? "none (the model has no axis or centre)"
	                   : source_names[c->source];
	if (c->joint == BP_KNEE_LINKAGE) {
		linkage_knee(c, f, t, ki);
		if (t->tw)
			trial_weights(c, r, t, ki);
		return;
	}
	bp_knee_params_default(&p, c->joint);
	if (c->joint != BP_KNEE_FREE && from == SRC_STATIC)
		static_params(c, f, &p);
	else if (c->joint != BP_KNEE_FREE && from == SRC_FUNCTIONAL)
		functional_params(c, r, t,
		                  c->source == SRC_CALIBRATE ? c->calib.max_frames : 0,
		                  &p);
	else if (c->joint != BP_KNEE_FREE && from == SRC_FILE) {
		if (tabno >= pf->n && pf->n > 1)
			bp_fatal_at(c->params, 0, "%zu rows of parameters for more "
			            "tables", pf->n);
		p = pf->p[pf->n > 1 ? tabno : 0];
	}
	if (bp_knee_init(&t->knee, &p, &f->J0, &err) != BP_OK)
		bp_fatal_at(c->static_path, 0, "%s", err.msg);
	if (c->source == SRC_CALIBRATE)
		calibrate(c, r, t, ki);
	if (t->tw && !ki->weighted)
		trial_weights(c, r, t, ki);
}

/* "x: 1.5, y: 2" of the parameters (and the calibration) for the
 * metadata and --verbose. */
static void knee_text(const struct cmdline *c, const struct table *t,
                      const struct kneeinfo *ki, char *buf, size_t len)
{
	const struct bp_knee_params *p = &t->knee.par;
	char nb[BP_NUM_BUFSIZE];
	size_t k, used;
	used = (size_t)snprintf(buf, len, "%s", bp_knee_model_name(c->joint));
	for (k = 0; k < bp_knee_params_count(p) && used < len; k++) {
		bp_num_format_z(nb, bp_knee_params_value(p, k));
		used += (size_t)snprintf(buf + used, len - used, "%s %s %s",
		                         k ? "," : ":", bp_knee_params_name(p, k),
		                         nb);
	}
	if (c->joint == BP_KNEE_LINKAGE && used < len)
		used += (size_t)snprintf(buf + used, len - used, ": static flexion "
		                         "%.4f deg, static fit %.3g mm",
		                         ki->q0 / RAD, ki->match);
	if (!ki->calibrated || used >= len)
		return;
	used += (size_t)snprintf(buf + used, len - used, "; calibrated%s%s: "
	                         "rms %.4g -> %.4g mm over %zu frames, se",
	                         ki->kept_start ? " (refused: start kept)" : "",
	                         ki->cal.fallback ? " (nested after the joint "
	                                            "method)" : "",
	                         ki->cal.rms0, ki->cal.rms, ki->cal.nframes);
	/* one standard error per calibration parameter: 4 for the hinge,
	 * 3 for a centre (the fourth of a centre is no number to print) */
	for (k = 0; k < (size_t)bp_knee_ntheta(c->joint) && used < len; k++)
		used += (size_t)snprintf(buf + used, len - used, " %.3g",
		                         ki->cal.se[k]);
	if (used < len)
		snprintf(buf + used, len - used, " (%s)",
		         c->joint == BP_KNEE_HINGE ? "rad, rad, mm, mm" : "mm");
}

/* "from the trial: ..." of the trial's weights for the metadata: the
 * rounds, the model, the prior's weight, the shank's SD, and each thigh
 * marker's SDs along X, Y, Z (the inverse square roots of its weights,
 * mm).  To free. */
static char *weights_text(const struct cmdline *c, const struct table *t,
                          const struct kneeinfo *ki)
{
	static const char *const models[] = {"none", "mean", "angles"};
	size_t nt = t->th.names.n, len = 256 + 64 * nt, used, i;
	char *b = malloc(len);
	int refused = c->trial_model == BP_CHAIN_MODEL_ANGLES && !t->wt.sta_coef;
	if (!b)
		bp_fatal_nomem();
	used = (size_t)snprintf(b, len, "from the trial: %d rounds, model %s%s, "
	                        "shank SD %.3g mm", ki->wcal.rounds,
	                        models[c->trial_model],
	                        refused ? " (refused: too little motion)" : "",
	                        sqrt(ki->wcal.shank_var));
	if (t->prior && used < len)
		used += (size_t)snprintf(b + used, len - used, ", the table's "
		                         "weight %.3g", ki->wcal.shrink);
	if (used < len)
		used += (size_t)snprintf(b + used, len - used, "; thigh SDs (mm, "
		                         "X Y Z):");
	for (i = 0; i < nt && used < len; i++)
		used += (size_t)snprintf(b + used, len - used, "%s %s %.3g %.3g "
		                         "%.3g", i ? "," : "", t->th.names.v[i],
		                         1 / sqrt(t->wt.wc_thigh[3 * i]),
		                         1 / sqrt(t->wt.wc_thigh[3 * i + 1]),
		                         1 / sqrt(t->wt.wc_thigh[3 * i + 2]));
	return b;
}

/* ---- the table's columns and outputs --------------------------------- */

static void add_col(struct bp_strv *out, const char *a, const char *b)
{
	char buf[512];
	snprintf(buf, sizeof buf, "%s%s", a, b);
	bp_nomem_or_die(bp_strv_push(out, buf));
}

/* Output columns: the input's, then the landmarks absent from it. */
static void plan_columns(struct bp_reader *r, struct table *t)
{
	struct seg *g[2] = {&t->lf, &t->lt};
	size_t i, j, k;
	t->nin = bp_reader_ncols(r);
	for (i = 0; i < t->nin; i++)
		bp_nomem_or_die(bp_strv_push(&t->out, bp_reader_colname(r, i)));
	for (j = 0; j < 2; j++)
		for (i = 0; i < g[j]->names.n; i++) {
			if (g[j]->idx[i][0] >= 0)
				continue;
			for (k = 0; k < 3; k++) {
				add_col(&t->out, g[j]->names.v[i],
				        k == 0 ? ".x" : k == 1 ? ".y" : ".z");
				if (bp_reader_find(r, t->out.v[t->out.n - 1]) >= 0)
					bp_fatal_at(bp_reader_name(r), bp_reader_line(r),
					            "landmark '%s' has only some of its "
					            "x, y, z columns", g[j]->names.v[i]);
				g[j]->idx[i][k] = (long)t->out.n - 1;
			}
		}
	t->framecol = bp_reader_find(r, "frame");
	t->timecol = bp_reader_find(r, "time");
}

struct outputs {
	struct bp_writer *w, *pw, *jw, *rw, *sw;
	const char *prov;
	int saved;             /* the --save-params header is written */
};

static void begin_stream(const struct table *t, struct bp_writer *w,
                         const char *kind, struct bp_meta *meta,
                         struct bp_strv *names)
{
	struct bp_strv all = BP_STRV_INIT;
	size_t i;
	if (t->framecol >= 0)
		bp_nomem_or_die(bp_strv_push(&all, "frame"));
	if (t->timecol >= 0)
		bp_nomem_or_die(bp_strv_push(&all, "time"));
	for (i = 0; i < names->n; i++)
		bp_nomem_or_die(bp_strv_push(&all, names->v[i]));
	bp_writer_begin(w, kind, meta, all.n, (const char *const *)all.v);
	bp_strv_free(&all);
	bp_strv_free(names);
}

/* The joint coordinates' names: the model's, knee.h's order. */
static const char *const coord_names[5][6] = {
	{"rz", "rx", "ry", "tx", "ty", "tz"},
	{"rz", "rx", "ry"},
	{"rz", "rx"},
	{"angle"},
	{"flexion"}};

static void begin_extra(const struct cmdline *c, const struct table *t,
                        struct bp_meta *meta, struct outputs *o)
{
	static const char *const sfx[12] = {".ox", ".oy", ".oz", ".r11", ".r12",
	                                    ".r13", ".r21", ".r22", ".r23",
	                                    ".r31", ".r32", ".r33"};
	static const char *const res[6] = {"rms", "cost", "iter", "nused",
	                                   "status", "restart"};
	struct bp_strv n = BP_STRV_INIT;
	size_t i;
	if (o->pw) {
		for (i = 0; i < 24; i++)
			add_col(&n, i < 12 ? "femur" : "tibia", sfx[i % 12]);
		begin_stream(t, o->pw, "pose", meta, &n);
	}
	if (o->jw) {
		for (i = 0; i < (size_t)bp_knee_ndof(c->joint); i++)
			add_col(&n, "knee.", coord_names[c->joint][i]);
		bp_meta_set(meta, "chainest.coords", "the knee model's coordinates "
		            "relative to the static (chainest(1)): deg, and mm "
		            "for translations");
		begin_stream(t, o->jw, "chain-coordinates", meta, &n);
	}
	if (o->rw) {
		for (i = 0; i < 6; i++)
			add_col(&n, "chainest.", res[i]);
		for (i = 0; i < t->th.names.n + t->sh.names.n; i++)
			add_col(&n, i < t->th.names.n ? t->th.names.v[i]
			                             : t->sh.names.v[i - t->th.names.n],
			        ".res");
		begin_stream(t, o->rw, "residuals", meta, &n);
	}
}

static void begin_outputs(const struct cmdline *c, struct bp_reader *r,
                          const struct table *t, const struct kneeinfo *ki,
                          struct outputs *o)
{
	struct bp_meta meta;
	char kt[1024];
	bp_meta_init(&meta);
	bp_meta_copy(&meta, bp_reader_meta(r));
	bp_meta_set(&meta, "chainest.joint", bp_knee_model_name(c->joint));
	bp_meta_set(&meta, "chainest.axis", ki->from);
	knee_text(c, t, ki, kt, sizeof kt);
	bp_meta_set(&meta, "chainest.knee", kt);
	if (c->verbose)
		fprintf(stderr, "%s: %s: %s\n", bp_progname(), bp_reader_name(r),
		        kt);
	if (ki->weighted) {
		char *wt = weights_text(c, t, ki);
		bp_meta_set(&meta, "chainest.weights", wt);
		if (c->verbose)
			fprintf(stderr, "%s: %s: weights %s\n", bp_progname(),
			        bp_reader_name(r), wt);
		free(wt);
	}
	bp_nomem_or_die(bp_meta_set_words(&meta, "chainest.thigh", &t->th.names));
	bp_nomem_or_die(bp_meta_set_words(&meta, "chainest.shank", &t->sh.names));
	bp_meta_set(&meta, "chainest.static", c->static_path);
	bp_meta_add(&meta, "provenance", o->prov);
	bp_writer_begin(o->w, bp_reader_kind(r), &meta, t->out.n,
	                (const char *const *)t->out.v);
	begin_extra(c, t, &meta, o);
	bp_meta_free(&meta);
}

/* One row of --save-params: the trial, the parameters, the calibration. */
static void save_params(const struct cmdline *c, const struct table *t,
                        const struct kneeinfo *ki, struct outputs *o)
{
	if (!o->saved) {
		bp_nomem_or_die(bp_chain_params_begin(o->sw, c->joint, o->prov));
		o->saved = 1;
	}
	bp_chain_params_row(o->sw, t->trial, &t->knee.par,
	                    ki->calibrated ? &ki->cal : NULL, !ki->kept_start);
}

/* ---- the frames ------------------------------------------------------ */

struct counts {
	unsigned long frames, failed, warned;
};

/* A marker's name by its index in the chain (thigh first). */
static const char *marker_name(const struct table *t, size_t i)
{
	return i < t->th.names.n ? t->th.names.v[i]
	                         : t->sh.names.v[i - t->th.names.n];
}

static void warn_frame(const struct cmdline *c, const struct table *t,
                       const struct bp_reader *r, long frame,
                       enum bp_est_status st, const struct bp_chain_diag *d)
{
	const char *file = bp_reader_name(r);
	long line = bp_reader_line(r);
	switch (st) {
	case BP_EST_OK:
	case BP_EST_MISSING:
		break;
	case BP_EST_RANGE:
		bp_warn_at(file, line, "frame %ld: marker '%s' has a coordinate "
		           "of %.3g mm, beyond %.0e mm", frame,
		           marker_name(t, d->marker), d->coord, BP_EST_COORD_MAX);
		break;
	case BP_EST_TOO_FEW:
		bp_warn_at(file, line, "frame %ld: %zu thigh and %zu shank markers "
		           "usable: too few for the %s model", frame,
		           d->nused_thigh, d->nused_shank,
		           bp_knee_model_name(c->joint));
		break;
	case BP_EST_DEGENERATE:
		bp_warn_at(file, line, "frame %ld: the markers do not determine "
		           "the femur and the knee's coordinates (collinear "
		           "markers, a coordinate that moves no marker, or a "
		           "linkage that does not close)", frame);
		break;
	case BP_EST_NOCONV:
		bp_warn_at(file, line, "frame %ld: no convergence in %d "
		           "iterations", frame, d->iter);
		break;
	case BP_EST_RESIDUAL:
		bp_warn_at(file, line, "frame %ld: %s (%.3g mm)", frame,
		           bp_est_status_str(st), d->rms);
		break;
	}
}


static void write_leading(const struct table *t, const double *v,
                          struct bp_writer *w)
{
	if (t->framecol >= 0)
		bp_writer_num(w, v[t->framecol]);
	if (t->timecol >= 0)
		bp_writer_num(w, v[t->timecol]);
}

/* The optional streams' rows. */
static void write_extra(const struct cmdline *c, const struct table *t,
                        const double *v, const struct bp_chain_result *res,
                        enum bp_est_status st, const struct bp_chain_diag *d,
                        const double *dist, struct outputs *o)
{
	size_t k, nm = t->th.names.n + t->sh.names.n;
	if (o->pw) {
		write_leading(t, v, o->pw);
		for (k = 0; k < 3; k++)
			bp_writer_num(o->pw, res->femur.o[k]);
		for (k = 0; k < 9; k++)
			bp_writer_num(o->pw, res->femur.R[k]);
		for (k = 0; k < 3; k++)
			bp_writer_num(o->pw, res->tibia.o[k]);
		for (k = 0; k < 9; k++)
			bp_writer_num(o->pw, res->tibia.R[k]);
		bp_writer_endrow(o->pw);
	}
	if (o->jw) {
		write_leading(t, v, o->jw);
		for (k = 0; k < (size_t)bp_knee_ndof(c->joint); k++)
			bp_writer_num(o->jw, k < 3 ? res->q[k] / RAD : res->q[k]);
		bp_writer_endrow(o->jw);
	}
	if (o->rw) {
		write_leading(t, v, o->rw);
		bp_writer_num(o->rw, d->rms);
		bp_writer_num(o->rw, d->cost);
		bp_writer_num(o->rw, (double)d->iter);
		bp_writer_num(o->rw, (double)d->nused);
		bp_writer_num(o->rw, (double)st);
		bp_writer_num(o->rw, (double)d->restart);
		for (k = 0; k < nm; k++)
			bp_writer_num(o->rw, dist[k]);
		bp_writer_endrow(o->rw);
	}
}

/* One frame: solve it, fill the output row out (the input's values v and
 * the landmarks carried by the two poses), write the optional streams. */
static void solve_frame(const struct cmdline *c, struct table *t,
                        const struct bp_reader *r, const double *v,
                        double *buf, double *out, struct outputs *o,
                        struct counts *n)
{
	const struct seg *g[2] = {&t->lf, &t->lt};
	size_t nt = t->th.names.n, i, j, k;
	double *y = buf, *z = buf + 3 * nt;
	double *dist = z + 3 * t->sh.names.n;
	struct bp_chain_result res;
	struct bp_chain_diag d;
	enum bp_est_status st;
	gather(t, v, y, z);
	st = bp_chain_frame(t->ch, y, z, &res, o->rw ? dist : NULL, &d);
	n->frames++;
	if (st != BP_EST_OK) {
		long frame = t->framecol >= 0 && fabs(v[t->framecol]) <= 1e15
		                     ? (long)v[t->framecol]
		                     : (long)n->frames - 1;
		if (n->failed++ < MAX_WARN)
			warn_frame(c, t, r, frame, st, &d);
	}
	for (i = 0; i < t->nin; i++)
		out[i] = v[i];
	for (j = 0; j < 2; j++)
		for (i = 0; i < g[j]->names.n; i++) {
			double L[3];
			bp_pose_apply(L, j ? &res.tibia : &res.femur, g[j]->loc + 3 * i);
			for (k = 0; k < 3; k++)
				out[g[j]->idx[i][k]] = L[k];
		}
	write_extra(c, t, v, &res, st, &d, dist, o);
}

/* Read the whole table into t->rows (the parameters that the trial
 * defines need every frame first): its input values, 8 bytes a column,
 * the array grown by half. */
static void buffer_rows(struct bp_reader *r, struct table *t)
{
	size_t cap = 0;
	while (bp_reader_row_or_die(r)) {
		if (t->nrows == cap) {
			cap = cap ? cap + cap / 2 : 256;
			t->rows = realloc(t->rows, cap * t->nin * sizeof *t->rows);
			if (!t->rows)
				bp_fatal_nomem();
		}
		memcpy(t->rows + t->nrows * t->nin, bp_reader_values(r),
		       t->nin * sizeof *t->rows);
		t->nrows++;
	}
	if (t->nrows == 0)
		bp_fatal_at(bp_reader_name(r), bp_reader_line(r), "--axis=%s: the "
		            "table has no rows", "functional or calibrate");
}

static void estimate_rows(const struct cmdline *c, struct table *t,
                          struct bp_reader *r, struct outputs *o,
                          struct counts *n, int buffered)
{
	size_t nm = t->th.names.n + t->sh.names.n, i;
	double *buf = malloc(4 * nm * sizeof *buf);
	double *out = malloc((t->out.n + 1) * sizeof *out);
	if (!buf || !out)
		bp_fatal_nomem();
	if (buffered) {
		for (i = 0; i < t->nrows; i++) {
			solve_frame(c, t, r, t->rows + i * t->nin, buf, out, o, n);
			bp_writer_row(o->w, out, t->out.n);
		}
	} else {
		while (bp_reader_row_or_die(r)) {
			solve_frame(c, t, r, bp_reader_values(r), buf, out, o, n);
			bp_writer_row_from(o->w, out, t->out.n, r);
		}
	}
	free(buf);
	free(out);
}

static void end_outputs(struct outputs *o)
{
	bp_writer_end(o->w);
	if (o->pw)
		bp_writer_end(o->pw);
	if (o->jw)
		bp_writer_end(o->jw);
	if (o->rw)
		bp_writer_end(o->rw);
}

static void process_table(const struct cmdline *c, struct bp_reader *r,
                          const struct ref *f,
                          const struct bp_chain_paramfile *pf, size_t tabno,
                          struct outputs *o)
{
	struct table t;
	struct kneeinfo ki;
	struct counts n = {0, 0, 0};
	struct bp_chain_opts co = c->copt;
	struct bp_error err;
	const char *sd = bp_meta_get(bp_reader_meta(r), "side");
	const char *ss = bp_meta_get(&f->st.meta, "side");
	int buffered = c->source == SRC_FUNCTIONAL || c->source == SRC_CALIBRATE ||
	               c->trial_w == TW_ON;
	memset(&t, 0, sizeof t);
	bp_reader_expect_kind_or_die(r, "markers");
	if (sd && ss && strcmp(sd, ss) != 0)
		bp_fatal_at(bp_reader_name(r), bp_reader_line(r), "the stream is "
		            "of the %s side, the static %s of the %s side", sd,
		            c->static_path, ss);
	t.trial = bp_reader_trial_or_die(r, (long)tabno);
	clusters(c, r, f, &t);
	landmarks(r, f, "femur", &f->fl, &t.lf, &f->F0);
	landmarks(r, f, "tibia", &f->tl, &t.lt, &f->T0);
	weights(c, r, &t);
	bp_nomem_or_die(bp_chain_weights_init(&t.wt, t.th.loc, t.th.w, t.th.wc,
	                                      t.th.names.n, c->shank_weight));
	plan_columns(r, &t);
	if (buffered)
		buffer_rows(r, &t);
	t.tw = c->trial_w == TW_ON ||
	          (c->trial_w == TW_AUTO && buffered && !c->given_w &&
	           t.nrows >= TRIAL_W_MIN_FRAMES);
	knee_setup(c, r, f, pf, tabno, &t, &ki);
	co = chain_opts(c, &t);
	if (bp_chain_create(&t.ch, &t.knee, t.wt.x, t.th.names.n, t.sh.loc,
	                    t.sh.names.n, &co, &err) != BP_OK)
		bp_fatal("%s", err.msg);
	begin_outputs(c, r, &t, &ki, o);
	if (o->sw)
		save_params(c, &t, &ki, o);
	estimate_rows(c, &t, r, o, &n, buffered);
	end_outputs(o);
	if (n.failed)
		bp_warn_at(bp_reader_name(r), bp_reader_line(r), "%lu of %lu "
		           "frames could not be estimated (written NaN)", n.failed,
		           n.frames);
	table_free(&t);
}

/* The files read for every table, noted as inputs before any output is
 * opened, so that none is written over ("default": the shipped one). */
static void note_inputs(const struct cmdline *c)
{
	const char *in[3] = {c->sta, c->sta_prior, c->subject};
	size_t i;
	for (i = 0; i < 3; i++)
		if (in[i] && (i == 2 || strcmp(in[i], "default") != 0))
			bp_input_note_or_die(in[i]);
}

static struct bp_writer *open_opt(const char *path)
{
	return path ? bp_writer_open_or_die(path) : NULL;
}

int main(int argc, char **argv)
{
	struct cmdline c;
	struct ref f;
	struct bp_chain_paramfile pf = {0, NULL, NULL};
	struct bp_reader *r;
	struct outputs o;
	size_t tabno = 0;
	char *prov;
	int st;

	bp_cli_init(argv[0]);
	parse_args(&c, argc, argv);
	prov = bp_cli_provenance_or_die(argc, argv);
	ref_read(&c, &f);
	if (c.params)
		params_read(&c, &pf);
	note_inputs(&c);
	r = bp_reader_open_or_die(c.input, 0);
	memset(&o, 0, sizeof o);
	o.w = bp_writer_open_or_die(c.output);
	o.pw = open_opt(c.pose_path);
	o.jw = open_opt(c.coords_path);
	o.rw = open_opt(c.resid_path);
	o.sw = open_opt(c.save);
	o.prov = prov;
	bp_reader_next_table_or_die(r);
	do {
		process_table(&c, r, &f, &pf, tabno++, &o);
		st = bp_reader_next_table(r);
	} while (st == BP_OK);
	if (st != BP_EOF)
		bp_reader_die(r);
	bp_reader_close(r);
	ref_free(&f);
	bp_chain_paramfile_free(&pf);
	free(prov);
	if (o.sw) {
		bp_writer_end(o.sw);
		bp_writer_close_or_die(o.sw);
	}
	bp_writer_close_or_die(o.w);
	if (o.pw)
		bp_writer_close_or_die(o.pw);
	if (o.jw)
		bp_writer_close_or_die(o.jw);
	if (o.rw)
		bp_writer_close_or_die(o.rw);
	return BP_EXIT_OK;
}
