/*
 * fblgen - the paper's ground truth: a four-bar linkage knee driven by the
 * knee flexion of a gait cycle, with rigid thigh and shank carrying skin
 * markers and anatomical landmarks, moving in the laboratory as in
 * walking.  Writes a marker stream.  See fblgen(1).
 */
#include "bpprog.h"
#include "bonepose/fbl.h"
#include "bonepose/knee.h"
#include "pattern.h"
#include "subject.h"

#include <getopt.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define RAD (3.14159265358979323846 / 180.0)

/* The default true hinge: the linkage's flexion axis, Ry(alpha0) Z with
 * Table 1's alpha0 = 10 deg, through the point of SARA's axis of Table
 * 1's noise-free linkage over the normative gait cycle nearest the
 * epicondyles' midpoint (chainest --joint hinge --axis functional -v on
 * fblgen's stream; rounded to 0.1 mm): the hinge nearest the linkage. */
#define HINGE_C0 -9.1
#define HINGE_C1 -18.8
#define HINGE_C2 1.6


static void usage(void)
{
	printf(
"Usage: fblgen [OPTION]...\n"
"Write the marker stream of a four-bar linkage knee model (Gill & O'Connor\n"
"1996; Cereatti et al. 2006) driven by a gait cycle.\n"
"\n"
"  -k, --knee=MODEL        the true knee: linkage, hinge or spherical\n"
"                          [linkage]\n"
"      --hinge-axis=X,Y,Z  hinge: the flexion axis, femur frame (spherical:\n"
"                          flexion is about the femur's Z axis)\n"
"                          [the linkage's: 0.173648,0,0.984808]\n"
"      --hinge-centre=X,Y,Z  hinge, spherical: a point of the axis (the\n"
"                          spherical centre), femur frame, mm [%g,%g,%g]\n"
"      --abduction=DEG     spherical: amplitude of the ab/adduction [3]\n"
"      --rotation=DEG      spherical: amplitude of the axial rotation [10]\n"
"  -r, --rate=HZ           sampling rate [100]\n"
"  -c, --cycles=N          number of gait cycles (may be fractional) [1]\n"
"  -d, --duration=S        duration of one gait cycle [1.1]\n"
"      --subject=FILE      subject file [data/subject-male-1.8m.tsv]\n"
"      --pattern=FILE      gait pattern, columns cycle, knee, hip\n"
"                          [data/gait-normative.tsv]\n"
"      --params=FILE       linkage parameters (a one-row 'fblparams' table)\n"
"      --l-acl=MM          ACL length [29.9]\n"
"      --l-pcl=MM          PCL length [32.2]\n"
"      --d-femur=MM        femoral attachment distance [12.7]\n"
"      --d-tibia=MM        tibial attachment distance [30.5]\n"
"      --alpha0=DEG        linkage plane about the femoral long axis [10]\n"
"      --theta0=DEG        tibia about its long axis [15]\n"
"  -s, --static            one frame: upright posture, knee at 0 flexion\n"
"                          (the calibration frame)\n"
"      --no-progression    the hip centre stays in place\n"
"      --no-hip            the thigh stays upright (no hip flexion)\n"
"      --speed=MM/S        walking speed [1300]\n"
"      --hip-height=MM     height of the hip centre above the floor [950]\n"
"      --pelvic-tilt=DEG   pelvic anterior tilt: the thigh's angle to the\n"
"                          vertical is hip flexion minus this [10]\n"
"      --attachments       also write the linkage attachment points\n"
"                          ACLF PCLF ACLT PCLT (as landmarks)\n"
BP_HELP_OUTPUT("  ")
BP_HELP_QUIET("  ", "warnings")
BP_HELP_END("  ")
"\n"
"Options given after --params override it.  See fblgen(1), gskin(1).\n",
	HINGE_C0, HINGE_C1, HINGE_C2);
	exit(BP_EXIT_OK);
}

enum { KNEE_LINKAGE, KNEE_HINGE, KNEE_SPHERICAL };

struct cmdline {
	double rate, cycles, duration, speed, hip_height, tilt;
	int knee;                 /* KNEE_LINKAGE, KNEE_HINGE, ... */
	double hu[3], hc[3];      /* the hinge's axis and point, femur frame */
	double abd, rot;          /* spherical: amplitudes, deg */
	const char *subject, *pattern, *output;
	struct bp_fbl_params par;
	int stat, progression, hip, attachments;
};

/* The linkage parameter options, in the order of their option codes. */
static void set_param(struct bp_fbl_params *p, int k, const char *arg)
{
	static const struct {
		const char *opt;
		size_t off;
		double lo, hi;
	} opts[6] = {
		{"--l-acl", offsetof(struct bp_fbl_params, l_acl), 1e-3, 1e4},
		{"--l-pcl", offsetof(struct bp_fbl_params, l_pcl), 1e-3, 1e4},
		{"--d-femur", offsetof(struct bp_fbl_params, d_femur), 1e-3, 1e4},
		{"--d-tibia", offsetof(struct bp_fbl_params, d_tibia), 1e-3, 1e4},
		{"--alpha0", offsetof(struct bp_fbl_params, alpha0), -89.999,
		 89.999},
		{"--theta0", offsetof(struct bp_fbl_params, theta0), -89.999,
		 89.999}};
	*(double *)((char *)p + opts[k].off) =
	        bp_opt_double_or_die(opts[k].opt, arg, opts[k].lo, opts[k].hi);
}

static void knee_defaults(struct cmdline *c)
{
	c->knee = KNEE_LINKAGE;
	bp_vec_set(c->hu, sin(BP_FBL_ALPHA0 * RAD), 0, cos(BP_FBL_ALPHA0 * RAD));
	bp_vec_set(c->hc, HINGE_C0, HINGE_C1, HINGE_C2);
	c->abd = 3;
	c->rot = 10;
}

/* The true knee's options (codes o0 to o0 + 3: --hinge-axis,
 * --hinge-centre, --abduction, --rotation); 1 if ch was one of them. */
static int knee_option(struct cmdline *c, int ch, const char *arg, int o0)
{
	static const char *const names[] = {"linkage", "hinge", "spherical",
	                                    NULL};
	if (ch == 'k')
		c->knee = bp_opt_choice_or_die("--knee", arg, names);
	else if (ch == o0) {
		bp_opt_vec3_or_die("--hinge-axis", arg, c->hu);
		if (bp_vec_normalize(c->hu) == 0)
			bp_fatal_usage("--hinge-axis: a null direction");
	} else if (ch == o0 + 1)
		bp_opt_vec3_or_die("--hinge-centre", arg, c->hc);
	else if (ch == o0 + 2)
		c->abd = bp_opt_double_or_die("--abduction", arg, -60, 60);
	else if (ch == o0 + 3)
		c->rot = bp_opt_double_or_die("--rotation", arg, -60, 60);
	else
		return 0;
	return 1;
}

/* The options (their codes above 255 for the long-only ones). */
enum { O_SUBJECT = 256, O_PATTERN, O_PARAMS, O_LACL, O_LPCL, O_DFEM,
       O_DTIB, O_ALPHA, O_THETA, O_NOPROG, O_NOHIP, O_SPEED, O_HIPH,
       O_TILT, O_ATT, O_HAXIS, O_HCENTRE, O_ABD, O_ROT };
static const struct option longopts[] = {
	{"rate", required_argument, NULL, 'r'},
	{"cycles", required_argument, NULL, 'c'},
	{"duration", required_argument, NULL, 'd'},
	{"subject", required_argument, NULL, O_SUBJECT},
	{"pattern", required_argument, NULL, O_PATTERN},
	{"params", required_argument, NULL, O_PARAMS},
	{"l-acl", required_argument, NULL, O_LACL},
	{"l-pcl", required_argument, NULL, O_LPCL},
	{"d-femur", required_argument, NULL, O_DFEM},
	{"d-tibia", required_argument, NULL, O_DTIB},
	{"alpha0", required_argument, NULL, O_ALPHA},
	{"theta0", required_argument, NULL, O_THETA},
	{"static", no_argument, NULL, 's'},
	{"no-progression", no_argument, NULL, O_NOPROG},
	{"no-hip", no_argument, NULL, O_NOHIP},
	{"speed", required_argument, NULL, O_SPEED},
	{"hip-height", required_argument, NULL, O_HIPH},
	{"pelvic-tilt", required_argument, NULL, O_TILT},
	{"attachments", no_argument, NULL, O_ATT},
	{"knee", required_argument, NULL, 'k'},
	{"hinge-axis", required_argument, NULL, O_HAXIS},
	{"hinge-centre", required_argument, NULL, O_HCENTRE},
	{"abduction", required_argument, NULL, O_ABD},
	{"rotation", required_argument, NULL, O_ROT},
	BP_CLI_COMMON_LONGOPTS,
	{NULL, 0, NULL, 0}};

static void parse_args(struct cmdline *c, int argc, char **argv)
{
	int ch;
	struct bp_error err;
	c->rate = 100;
	c->cycles = 1;
	c->duration = 1.1;
	c->speed = 1300;
	c->hip_height = 950;
	c->tilt = 10;
	c->subject = c->pattern = c->output = NULL;
	bp_fbl_params_default(&c->par);
	c->stat = 0;
	c->progression = c->hip = 1;
	c->attachments = 0;
	knee_defaults(c);
	while ((ch = getopt_long(argc, argv, "r:c:d:k:so:qhV", longopts, NULL)) !=
	       -1) {
		if (knee_option(c, ch, optarg, O_HAXIS))
			continue;
		switch (ch) {
		case 'r':
			c->rate = bp_opt_double_or_die("--rate", optarg, 1e-3, 1e6);
			break;
		case 'c':
			c->cycles = bp_opt_double_or_die("--cycles", optarg, 1e-6, 1e5);
			break;
		case 'd':
			c->duration = bp_opt_double_or_die("--duration", optarg, 1e-3,
			                            1e4);
			break;
		case O_SUBJECT:
			c->subject = optarg;
			break;
		case O_PATTERN:
			c->pattern = optarg;
			break;
		case O_PARAMS:
			bp_fbl_params_read_or_die(&c->par, optarg);
			break;
		case O_LACL:
		case O_LPCL:
		case O_DFEM:
		case O_DTIB:
		case O_ALPHA:
		case O_THETA:
			set_param(&c->par, ch - O_LACL, optarg);
			break;
		case 's':
			c->stat = 1;
			break;
		case O_NOPROG:
			c->progression = 0;
			break;
		case O_NOHIP:
			c->hip = 0;
			break;
		case O_SPEED:
			c->speed = bp_opt_double_or_die("--speed", optarg, -1e5, 1e5);
			break;
		case O_HIPH:
			c->hip_height = bp_opt_double_or_die("--hip-height", optarg, -1e5,
			                              1e5);
			break;
		case O_TILT:
			c->tilt = bp_opt_double_or_die("--pelvic-tilt", optarg, -90, 90);
			break;
		case O_ATT:
			c->attachments = 1;
			break;
		default:
			bp_cli_common_option_or_exit(ch, optarg, &c->output, usage);
		}
	}
	if (optind < argc)
		bp_fatal_usage("unexpected operand '%s'", argv[optind]);
	if (bp_fbl_params_check(&c->par, &err) != BP_OK)
		bp_fatal_usage("%s", err.msg);
}

/* A number as the stream writes it (shortest fixed-point form). */
static const char *num(char buf[BP_NUM_BUFSIZE], double v)
{
	bp_num_format_z(buf, v);
	return buf;
}

/* Joint angles of the frame at time t: knee flexion and the thigh's angle
 * to the vertical (deg). */
static void angles(const struct cmdline *c, const struct bp_pattern *pat,
                   int has_hip, double t, double *knee, double *thigh)
{
	double phase = t / c->duration;
	if (c->stat) {
		*knee = 0;
		*thigh = 0;
		return;
	}
	*knee = bp_pattern_eval(pat, 0, phase);
	*thigh = (c->hip && has_hip) ? bp_pattern_eval(pat, 1, phase) - c->tilt
	                             : 0;
}

/* What the simulation is made of: the subject, the gait pattern, the
 * linkage and the points written. */
struct model {
	struct bp_subject subj;
	char *subject_path;
	struct bp_pattern *pat;       /* NULL for --static */
	char *pattern_path;
	int present[2];               /* the pattern's knee and hip columns */
	struct bp_fbl fbl;
	struct bp_knee kt;            /* the hinge or spherical truth */
	double att[4][3];             /* ACLF, PCLF (femur), ACLT, PCLT */
	const double *fh;             /* the femoral head centre, femur frame */
	long nframes;
	size_t np, *idx;              /* the subject's points written */
};

/* A hinge or spherical truth that coincides with the linkage at the
 * static (flexion 0), so that one static serves every true knee. */
static void true_knee(const struct cmdline *c, struct model *m)
{
	struct bp_knee_params p;
	struct bp_pose J0;
	struct bp_error err;
	bp_knee_params_default(&p, c->knee == KNEE_HINGE ? BP_KNEE_HINGE
	                                                 : BP_KNEE_SPHERICAL);
	bp_vec_copy(p.c, c->hc);
	bp_vec_copy(p.u, c->hu);
	if (bp_fbl_solve(&m->fbl, 0, &J0) != BP_OK)
		bp_fatal("%s: the four-bar linkage does not close at flexion 0",
		         m->subject_path);
	bp_fbl_reset(&m->fbl);
	if (bp_knee_init(&m->kt, &p, &J0, &err) != BP_OK)
		bp_fatal("the true knee: %s", err.msg);
}

static void load_model(const struct cmdline *c, struct model *m)
{
	static const char *const pcols[2] = {"knee", "hip"};
	struct bp_error err;
	m->subject_path = c->subject ? strdup(c->subject)
	                             : bp_datafile_or_die("subject-male-1.8m.tsv");
	if (!m->subject_path)
		bp_fatal_nomem();
	bp_input_note_or_die(m->subject_path);
	if (bp_subject_read(&m->subj, m->subject_path, &err) != BP_OK)
		bp_fatal_error(&err);
	if (!c->stat) {
		m->pattern_path = c->pattern ? strdup(c->pattern)
		                             : bp_datafile_or_die("gait-normative.tsv");
		if (!m->pattern_path)
			bp_fatal_nomem();
		bp_input_note_or_die(m->pattern_path);
		if (bp_pattern_read(&m->pat, m->pattern_path, pcols, 2,
		                    m->present, &err) != BP_OK)
			bp_fatal_error(&err);
		if (!m->present[0])
			bp_fatal("%s: required column 'knee' missing",
			         m->pattern_path);
		if (c->hip && !m->present[1])
			bp_warn("%s: no 'hip' column: the thigh stays upright",
			        m->pattern_path);
	}
	if (bp_subject_fbl(&m->fbl, &c->par, &m->subj, m->subject_path, &err) !=
	    BP_OK)
		bp_fatal_error(&err);
	bp_fbl_attachments(&m->fbl, m->att[0], m->att[1], m->att[2],
	                   m->att[3]);
	if (c->knee != KNEE_LINKAGE)
		true_knee(c, m);
	m->fh = bp_subject_find(&m->subj, "FH")->p;
	m->nframes = c->stat ? 1
	                     : (long)floor(c->cycles * c->duration * c->rate +
	                                   0.5);
	if (m->nframes < 1)
		bp_fatal_usage("--cycles, --duration and --rate give no frame");
	if (c->knee != KNEE_LINKAGE && c->attachments)
		bp_fatal_usage("--attachments: only the linkage knee has them");
	if (m->nframes > 100000000L)
		bp_fatal_usage("more than 10^8 frames");
}

/* The linkage must close at every frame: checked before anything is
 * written. */
static void check_closure(const struct cmdline *c, struct model *m)
{
	long k;
	if (c->knee != KNEE_LINKAGE)
		return;
	for (k = 0; k < m->nframes; k++) {
		struct bp_pose T;
		double knee, thigh, t = (double)k / c->rate;
		angles(c, m->pat, m->present[1], t, &knee, &thigh);
		if (bp_fbl_solve(&m->fbl, knee, &T) != BP_OK)
			bp_fatal("frame %ld (t = %g s): the four-bar linkage does "
			         "not close at a flexion of %g deg (L_ACL %g, "
			         "L_PCL %g, D_femur %g, D_tibia %g mm)", k, t, knee,
			         c->par.l_acl, c->par.l_pcl, c->par.d_femur,
			         c->par.d_tibia);
	}
	bp_fbl_reset(&m->fbl);
}

/* The points written (the subject's order; the attachments only if asked)
 * and the stream's columns. */
static void plan_points(const struct cmdline *c, struct model *m,
                        struct bp_strv *names)
{
	size_t i, j;
	m->idx = malloc(m->subj.n * sizeof *m->idx + 1);
	if (!m->idx)
		bp_fatal_nomem();
	m->np = 0;
	for (i = 0; i < m->subj.n; i++) {
		const struct bp_subject_point *q = &m->subj.pt[i];
		if (q->role == BP_ROLE_FBL && !c->attachments)
			continue;
		m->idx[m->np++] = i;
	}
	bp_nomem_or_die(bp_strv_push(names, "frame"));
	bp_nomem_or_die(bp_strv_push(names, "time"));
	for (i = 0; i < m->np; i++) {
		char col[BP_SUBJECT_MAXNAME + 3];
		for (j = 0; j < 3; j++) {
			snprintf(col, sizeof col, "%s.%c",
			         m->subj.pt[m->idx[i]].name, "xyz"[j]);
			bp_nomem_or_die(bp_strv_push(names, col));
		}
	}
}

static void write_meta(const struct cmdline *c, const struct model *m,
                       struct bp_meta *meta, const char *prov)
{
	struct bp_strv lm = BP_STRV_INIT, segf = BP_STRV_INIT,
	               segt = BP_STRV_INIT;
	char b[6][BP_NUM_BUFSIZE];
	size_t i;
	bp_meta_add(meta, "title", "four-bar linkage knee model driven by a "
	                           "gait cycle (fblgen)");
	bp_meta_add(meta, "lab", "X anterior, Y up, Z right; mm");
	bp_meta_add(meta, "side", "right");
	bp_meta_add(meta, "subject", m->subject_path);
	if (m->pattern_path)
		bp_meta_add(meta, "pattern", m->pattern_path);
	for (i = 0; i < m->np; i++) {
		const struct bp_subject_point *q = &m->subj.pt[m->idx[i]];
		if (q->role != BP_ROLE_MARKER)
			bp_nomem_or_die(bp_strv_push(&lm, q->name));
		bp_nomem_or_die(bp_strv_push(
		        q->segment == BP_SEG_FEMUR ? &segf : &segt, q->name));
	}
	bp_nomem_or_die(bp_meta_set_words(meta, "landmarks", &lm));
	bp_nomem_or_die(bp_meta_set_words(meta, "segment.femur", &segf));
	bp_nomem_or_die(bp_meta_set_words(meta, "segment.tibia", &segt));
	bp_strv_free(&lm);
	bp_strv_free(&segf);
	bp_strv_free(&segt);
	for (i = 0; i < bp_meta_count(&m->subj.meta); i++)
		if (strncmp(bp_meta_line(&m->subj.meta, i), "# cluster.", 10) == 0)
			bp_meta_add_line(meta, bp_meta_line(&m->subj.meta, i));
	if (c->attachments)
		bp_meta_add(meta, "ligaments", "ACL ACLF ACLT, PCL PCLF PCLT");
	bp_meta_add(meta, "rate", num(b[0], c->rate));
	if (c->stat) {
		bp_meta_add(meta, "static", "upright posture, knee flexion 0");
	} else {
		bp_meta_add(meta, "cycle-duration", num(b[0], c->duration));
		bp_meta_add(meta, "cycles", num(b[0], c->cycles));
		bp_meta_add(meta, "cycle-phase0", "0");
	}
	if (c->knee == KNEE_HINGE)
		bp_meta_setf(meta, "knee", "hinge, axis (%s, %s, %s) through "
		             "(%s, %s, %s) mm, femur frame", num(b[0], c->hu[0]),
		             num(b[1], c->hu[1]), num(b[2], c->hu[2]),
		             num(b[3], c->hc[0]), num(b[4], c->hc[1]),
		             num(b[5], c->hc[2]));
	else if (c->knee == KNEE_SPHERICAL)
		bp_meta_setf(meta, "knee", "spherical, centre (%s, %s, %s) mm, "
		             "femur frame; ab/adduction %s deg, axial rotation %s "
		             "deg", num(b[0], c->hc[0]), num(b[1], c->hc[1]),
		             num(b[2], c->hc[2]), num(b[3], c->abd),
		             num(b[4], c->rot));
	bp_meta_setf(meta, "fbl", "L_ACL %s, L_PCL %s, D_femur %s, D_tibia %s, "
	             "alpha0 %s, theta0 %s", num(b[0], c->par.l_acl),
	             num(b[1], c->par.l_pcl), num(b[2], c->par.d_femur),
	             num(b[3], c->par.d_tibia), num(b[4], c->par.alpha0),
	             num(b[5], c->par.theta0));
	bp_meta_setf(meta, "thigh", "%s, %s",
	             c->stat || !c->hip ? "upright" : "hip flexion pattern",
	             c->stat || !c->progression ? "no progression"
	                                        : "forward progression");
	if (!c->stat && c->progression)
		bp_meta_add(meta, "speed", num(b[0], c->speed));
	bp_meta_add(meta, "provenance", prov);
}

/* The femur and tibia of a frame: the linkage's (bp_fbl_segments()), or
 * the femur moved as the linkage's and the tibia through the hinge or
 * spherical truth: q = -flexion (knee.h's rotations are right-handed
 * about Z pointing right, flexion swings the shank back), and for the
 * spherical knee ab/adduction abd sin(2 pi phase) and axial rotation
 * rot cos(2 pi phase) about the floating and the tibial axes. */
static void knee_segments(const struct cmdline *c, struct model *m,
                          const double hip[3], double thigh, double knee,
                          double t, struct bp_pose *F, struct bp_pose *FT)
{
	struct bp_pose J;
	double q[3], w = 2 * 3.14159265358979323846 * t / c->duration;
	if (c->knee == KNEE_LINKAGE) {
		bp_fbl_segments(&m->fbl, m->fh, hip, thigh, knee, F, FT);
		return;
	}
	bp_fbl_segments(&m->fbl, m->fh, hip, thigh, 0, F, FT);
	q[0] = -knee * RAD;
	q[1] = c->stat ? 0 : c->abd * RAD * sin(w);
	q[2] = c->stat ? 0 : c->rot * RAD * cos(w);
	if (bp_knee_eval(&m->kt, q, &J, NULL, NULL) != BP_OK)
		bp_fatal("the true knee cannot be evaluated at flexion %g deg",
		         knee);
	bp_pose_compose(FT, F, &J);
}

/* Every frame: the segments' poses, then each point carried by its
 * segment. */
static void write_frames(const struct cmdline *c, struct model *m,
                         struct bp_writer *w)
{
	long k;
	size_t i;
	for (k = 0; k < m->nframes; k++) {
		struct bp_pose F, FT;
		double knee, thigh, t = (double)k / c->rate, hip[3];
		angles(c, m->pat, m->present[1], t, &knee, &thigh);
		bp_vec_set(hip, (!c->stat && c->progression) ? c->speed * t : 0,
		           c->hip_height, 0);
		knee_segments(c, m, hip, thigh, knee, t, &F, &FT);
		bp_writer_num(w, (double)k);
		bp_writer_num(w, t);
		for (i = 0; i < m->np; i++) {
			const struct bp_subject_point *q = &m->subj.pt[m->idx[i]];
			const double *p = q->p;
			double out[3];
			if (q->role == BP_ROLE_FBL)
				p = m->att[strcmp(q->name, "ACLF") == 0   ? 0
				           : strcmp(q->name, "PCLF") == 0 ? 1
				           : strcmp(q->name, "ACLT") == 0 ? 2
				                                          : 3];
			bp_pose_apply(out, q->segment == BP_SEG_FEMUR ? &F : &FT,
			              p);
			bp_writer_num(w, out[0]);
			bp_writer_num(w, out[1]);
			bp_writer_num(w, out[2]);
		}
		bp_writer_endrow(w);
	}
}

int main(int argc, char **argv)
{
	struct cmdline c;
	struct model m;
	struct bp_writer *w;
	struct bp_meta meta;
	struct bp_strv names = BP_STRV_INIT;
	char *prov;

	bp_cli_init(argv[0]);
	parse_args(&c, argc, argv);
	prov = bp_cli_provenance_or_die(argc, argv);
	memset(&m, 0, sizeof m);
	load_model(&c, &m);
	check_closure(&c, &m);
	plan_points(&c, &m, &names);
	bp_meta_init(&meta);
	write_meta(&c, &m, &meta, prov);
	w = bp_writer_open_or_die(c.output);
	bp_writer_begin(w, "markers", &meta, names.n,
	                (const char *const *)names.v);
	write_frames(&c, &m, w);
	bp_writer_end(w);

	bp_strv_free(&names);
	free(m.idx);
	bp_meta_free(&meta);
	bp_pattern_free(m.pat);
	bp_subject_free(&m.subj);
	free(m.subject_path);
	free(m.pattern_path);
	free(prov);
	bp_writer_close_or_die(w);
	return BP_EXIT_OK;
}
