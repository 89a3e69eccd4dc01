/*
 * gskin - knee kinematics from landmark trajectories: femoral and tibial
 * anatomical frames from the landmarks of a marker stream, then the joint
 * coordinate system of Grood & Suntay (1983).  See gskin(1).
 */
#include "bpprog.h"
#include "bonepose/estimate.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


static void usage(void)
{
	printf(
"Usage: gskin [OPTION]... [FILE]\n"
"Knee kinematics (Grood & Suntay 1983) from the femoral and tibial landmarks\n"
"of a bonepose marker stream.  Reads FILE (or standard input) and writes a\n"
"kinematics stream: flexion abduction internal (deg), anterior proximal\n"
"medial (mm).\n"
"\n"
"  -f, --femur=FH,LE,ME     names of the femoral head centre and the lateral\n"
"                           and medial epicondyles [FH,LE,ME]\n"
"  -t, --tibia=MC,LC,MM,LM  names of the medial and lateral tibial condyles\n"
"                           and malleoli [MC,LC,MM,LM]\n"
"  -s, --side=SIDE          right or left [the stream's '# side:', or right]\n"
"  -p, --pose=FILE          also write the anatomical frames as a pose stream\n"
BP_HELP_OUTPUT("   ")
BP_HELP_QUIET("   ", "warnings")
BP_HELP_END("   ")
"\n"
"A frame with a missing landmark, or where the floating axis is undefined,\n"
"gives NaN and a warning.  See gskin(1), bonepose(7).\n");
	exit(BP_EXIT_OK);
}

struct cmdline {
	struct bp_strv femur;   /* FH, LE, ME */
	struct bp_strv tibia;   /* MC, LC, MM, LM */
	int side;            /* 0: from the stream */
	const char *pose, *output, *input;
};

/* The landmarks of one segment are distinct points. */
static void distinct(const char *opt, const struct bp_strv *w)
{
	int st;
	const char *d = bp_names_dup((const char *const *)w->v, w->n, &st);
	bp_nomem_or_die(st);
	if (d)
		bp_fatal_usage("%s names '%s' twice", opt, d);
}

static void parse_args(struct cmdline *c, int argc, char **argv)
{
	static const struct option longopts[] = {
		{"femur", required_argument, NULL, 'f'},
		{"tibia", required_argument, NULL, 't'},
		{"side", required_argument, NULL, 's'},
		{"pose", required_argument, NULL, 'p'},
		BP_CLI_COMMON_LONGOPTS,
		{NULL, 0, NULL, 0}};
	const char *femur = "FH,LE,ME", *tibia = "MC,LC,MM,LM";
	int ch;
	c->side = 0;
	c->pose = c->output = c->input = NULL;
	while ((ch = getopt_long(argc, argv, "f:t:s:p:o:qhV", longopts,
	                         NULL)) != -1) {
		switch (ch) {
		case 'f':
			femur = optarg;
			break;
		case 't':
			tibia = optarg;
			break;
		case 's':
		{
			static const char *const names[] = {"right", "left", NULL};
			c->side = bp_opt_choice_or_die("--side", optarg, names) == 0 ? BP_RIGHT
			                                                      : BP_LEFT;
			break;
		}
		case 'p':
			c->pose = optarg;
			break;
		default:
			bp_cli_common_option_or_exit(ch, optarg, &c->output, usage);
		}
	}
	bp_cli_operand_or_die(argc, argv, optind, &c->input);
	bp_strv_init(&c->femur);
	bp_strv_init(&c->tibia);
	bp_nomem_or_die(bp_strv_split_list(&c->femur, femur) == BP_ENOMEM
	                ? BP_ENOMEM : BP_OK);
	if (c->femur.n != 3)
		bp_fatal_usage("--femur needs three names (FH,LE,ME), got '%s'",
		               femur);
	bp_nomem_or_die(bp_strv_split_list(&c->tibia, tibia) == BP_ENOMEM
	                ? BP_ENOMEM : BP_OK);
	if (c->tibia.n != 4)
		bp_fatal_usage("--tibia needs four names (MC,LC,MM,LM), got '%s'",
		               tibia);
	distinct("--femur", &c->femur);
	distinct("--tibia", &c->tibia);
	/* (--pose and --output naming one file, under any names, is refused
	 * when the second is opened: bp_writer_open_or_die().) */
}

/* The side of the current table: the option, else '# side:', else right. */
/*
 * The side the data show.  The lateral epicondyle lies to the subject's
 * right of the medial one on a right leg and to the left on a left leg;
 * the subject's right is the direction of progression d crossed with up
 * (Y): with d = X (bonepose's laboratory, X anterior) it is +Z.  d is the
 * horizontal travel of the knee (the epicondyles' midpoint) from the
 * first frame to the last when it exceeds SIDE_TRAVEL (walking, in any
 * direction), else X (a static or a treadmill: the subject faces X).  The
 * verdict is the sign of the mean LE - ME along the right, when its
 * cosine with the right is beyond SIDE_COS (a clear lateral direction).
 */
#define SIDE_TRAVEL 300.0   /* mm */
#define SIDE_COS 0.5

struct side_evidence {
	double lat[3];          /* sum of LE - ME over the frames */
	double first[3], last[3];
	unsigned long n;
};

static void side_add(struct side_evidence *e, const double le[3],
                     const double me[3])
{
	int j;
	for (j = 0; j < 3; j++)
		if (!isfinite(le[j]) || !isfinite(me[j]))
			return;
	for (j = 0; j < 3; j++) {
		e->lat[j] += le[j] - me[j];
		e->last[j] = (le[j] + me[j]) / 2;
		if (!e->n)
			e->first[j] = e->last[j];
	}
	e->n++;
}

/* BP_RIGHT, BP_LEFT, or 0 when the data do not tell. */
static int side_of(const struct side_evidence *e, double *travel)
{
	double d[3] = {1, 0, 0}, dx, dz, h, r[3], l;
	if (!e->n)
		return 0;
	dx = e->last[0] - e->first[0];
	dz = e->last[2] - e->first[2];
	h = hypot(dx, dz);
	*travel = h;
	if (h > SIDE_TRAVEL) {
		d[0] = dx / h;
		d[2] = dz / h;
	}
	/* right = d x Y = (-d_z, 0, d_x) */
	r[0] = -d[2];
	r[1] = 0;
	r[2] = d[0];
	l = sqrt(e->lat[0] * e->lat[0] + e->lat[1] * e->lat[1] +
	         e->lat[2] * e->lat[2]);
	if (!(l > 0))
		return 0;
	h = (e->lat[0] * r[0] + e->lat[2] * r[2]) / l;
	return h > SIDE_COS ? BP_RIGHT : h < -SIDE_COS ? BP_LEFT : 0;
}

/* The stated side against the data's, at the end of a table. */
static void check_side(const struct cmdline *c, const struct bp_reader *r,
                       const char *const nm[7], int side,
                       const struct side_evidence *e)
{
	double travel = 0;
	int seen = side_of(e, &travel);
	const char *from = c->side ? "--side" :
	                   bp_meta_get(bp_reader_meta(r), "side") ?
	                   "'# side:'" : "the default";
	if (seen && seen != side)
		bp_warn_at(bp_reader_name(r), bp_reader_line(r), "the data look "
		           "like a %s leg (%s lies to the subject's %s of %s, "
		           "facing %s), but the side is %s (%s): the angles "
		           "would be mirrored; give --side %s if the leg is %s",
		           seen == BP_LEFT ? "left" : "right", nm[1],
		           seen == BP_LEFT ? "left" : "right", nm[2],
		           travel > SIDE_TRAVEL ? "the direction of walking"
		                                : "laboratory X",
		           side == BP_LEFT ? "left" : "right", from,
		           seen == BP_LEFT ? "left" : "right",
		           seen == BP_LEFT ? "left" : "right");
}

static int table_side(const struct cmdline *c, const struct bp_reader *r)
{
	return c->side ? c->side : bp_reader_side_or_die(r, BP_RIGHT);
}

static const char *const kin_names[] = {"frame", "time", "flexion",
                                        "abduction", "internal", "anterior",
                                        "proximal", "medial"};

static char **pose_names(void)
{
	static const char *const seg[2] = {"femur", "tibia"};
	static const char *const comp[12] = {"ox", "oy", "oz", "r11", "r12",
	                                     "r13", "r21", "r22", "r23", "r31",
	                                     "r32", "r33"};
	char **n = malloc(26 * sizeof *n);
	int s, k;
	if (!n)
		bp_fatal("out of memory");
	n[0] = strdup("frame");
	n[1] = strdup("time");
	for (s = 0; s < 2; s++)
		for (k = 0; k < 12; k++) {
			n[2 + 12 * s + k] = malloc(16);
			if (!n[2 + 12 * s + k])
				bp_fatal("out of memory");
			sprintf(n[2 + 12 * s + k], "%s.%s", seg[s], comp[k]);
		}
	return n;
}

static void write_pose(struct bp_writer *w, const struct bp_pose *P)
{
	int i;
	for (i = 0; i < 3; i++)
		bp_writer_num(w, P->o[i]);
	for (i = 0; i < 9; i++)
		bp_writer_num(w, P->R[i]);
}

/* The kinematics of one frame from the seven landmarks p: BP_OK, or an
 * error with *why naming the landmark missing (or, with *huge its
 * coordinate, beyond BP_EST_COORD_MAX), or "femur", "tibia" (collinear
 * or coincident landmarks) or "jcs" (the floating axis undefined); the
 * poses and k are NaN where undefined. */
static int frame_kinematics(double p[7][3], const char *const nm[7], int side,
                            struct bp_pose *F, struct bp_pose *T,
                            struct bp_jcs *k, const char **why,
                            double *huge)
{
	int st = BP_OK;
	size_t i, j;
	*why = NULL;
	*huge = 0;
	for (i = 0; i < 7 && st == BP_OK; i++)
		if (!bp_vec_isfinite(p[i])) {
			*why = nm[i];
			st = BP_EINVAL;
		}
	/* A coordinate beyond any laboratory (as poseest's limit) would
	 * overflow the frames' products and pass for collinear landmarks. */
	for (i = 0; i < 7 && st == BP_OK; i++)
		for (j = 0; j < 3 && st == BP_OK; j++)
			if (fabs(p[i][j]) > BP_EST_COORD_MAX) {
				*why = nm[i];
				*huge = p[i][j];
				st = BP_ERANGE;
			}
	if (st == BP_OK) {
		if ((st = bp_femur_frame(F, p[0], p[1], p[2], side)) != BP_OK)
			*why = "femur";
	} else {
		bp_pose_set_nan(F);
	}
	if (st == BP_OK) {
		if ((st = bp_tibia_frame(T, p[3], p[4], p[5], p[6], side)) !=
		    BP_OK)
			*why = "tibia";
	} else {
		bp_pose_set_nan(T);
	}
	if (st == BP_OK) {
		if ((st = bp_grood_suntay(k, F, T, side)) != BP_OK)
			*why = "jcs";
	} else {
		bp_grood_suntay(k, F, T, side);
	}
	return st;
}

/* The kinds of frame warnings, each capped (bp_warn_cap). */
enum { W_SEGMENT, W_JCS, W_MISSING, W_HUGE, NWARN };

static void warn_frame(struct bp_warn_cap *wc, const struct bp_reader *r,
                       double frame, const char *why, double huge)
{
	char fr[BP_NUM_BUFSIZE];
	bp_num_format_z(fr, frame);
	if (huge != 0)
		bp_warn_capped_at(&wc[W_HUGE], bp_reader_name(r),
		                  bp_reader_line(r), "frame %s: landmark %s has a "
		                  "coordinate of %g mm, beyond %g mm: NaN", fr, why,
		                  huge, BP_EST_COORD_MAX);
	else if (strcmp(why, "femur") == 0 || strcmp(why, "tibia") == 0)
		bp_warn_capped_at(&wc[W_SEGMENT], bp_reader_name(r),
		                  bp_reader_line(r), "frame %s: the %s landmarks "
		                  "are collinear or coincide: NaN", fr, why);
	else if (strcmp(why, "jcs") == 0)
		bp_warn_capped_at(&wc[W_JCS], bp_reader_name(r),
		                  bp_reader_line(r), "frame %s: the floating axis "
		                  "is undefined (femoral medio-lateral and tibial "
		                  "long axes parallel): NaN", fr);
	else
		bp_warn_capped_at(&wc[W_MISSING], bp_reader_name(r),
		                  bp_reader_line(r), "frame %s: landmark %s "
		                  "missing: NaN", fr, why);
}

static void begin_table(const struct bp_reader *r, struct bp_writer *w,
                        struct bp_writer *pw, char *const *pnames,
                        const char *const nm[7], int side, const char *prov)
{
	struct bp_meta meta;
	char jcs[512];
	bp_meta_init(&meta);
	bp_meta_copy(&meta, bp_reader_meta(r));
	bp_meta_set(&meta, "side", side == BP_LEFT ? "left" : "right");
	snprintf(jcs, sizeof jcs, "Grood & Suntay 1983; femur %s %s %s, tibia "
	         "%s %s %s %s", nm[0], nm[1], nm[2], nm[3], nm[4], nm[5],
	         nm[6]);
	bp_meta_set(&meta, "jcs", jcs);
	bp_meta_set(&meta, "units", "flexion abduction internal: deg; "
	                            "anterior proximal medial: mm");
	bp_meta_add(&meta, "provenance", prov);
	bp_writer_begin(w, "kinematics", &meta, 8, kin_names);
	if (pw) {
		bp_meta_set(&meta, "segments", "femur tibia");
		bp_writer_begin(pw, "pose", &meta, 26,
		                (const char *const *)pnames);
	}
	bp_meta_free(&meta);
}

static void table(const struct cmdline *c, struct bp_reader *r,
                  struct bp_writer *w, struct bp_writer *pw,
                  char *const *pnames, const char *prov)
{
	long idx[7][3];
	const char *nm[7];
	size_t fcol, tcol, i;
	struct bp_warn_cap wc[NWARN];
	struct side_evidence se;
	int side = table_side(c, r), j;

	bp_reader_expect_kind_or_die(r, "markers");
	fcol = bp_reader_require_or_die(r, "frame");
	tcol = bp_reader_require_or_die(r, "time");
	for (i = 0; i < 3; i++)
		nm[i] = c->femur.v[i];
	for (i = 0; i < 4; i++)
		nm[3 + i] = c->tibia.v[i];
	for (i = 0; i < 7; i++)
		if (bp_reader_find_point(r, nm[i], idx[i]) != BP_OK)
			bp_fatal_at(bp_reader_name(r), bp_reader_line(r),
			            "landmark '%s' (%s.x, %s.y, %s.z) is not in the "
			            "stream%s", nm[i], nm[i], nm[i], nm[i],
			            "; map the names with --femur or --tibia");
	bp_warn_cap_init(&wc[W_SEGMENT], "frames with collinear or "
	                 "coincident landmarks", BP_WARN_CAP);
	bp_warn_cap_init(&wc[W_JCS], "frames with an undefined floating axis",
	                 BP_WARN_CAP);
	bp_warn_cap_init(&wc[W_MISSING], "frames with a landmark missing",
	                 BP_WARN_CAP);
	bp_warn_cap_init(&wc[W_HUGE], "frames with a landmark coordinate "
	                 "out of range", BP_WARN_CAP);
	memset(&se, 0, sizeof se);
	begin_table(r, w, pw, pnames, nm, side, prov);
	while (bp_reader_row_or_die(r)) {
		const double *v = bp_reader_values(r);
		double p[7][3];
		struct bp_pose F, T;
		struct bp_jcs k;
		const char *why;
		double huge;
		for (i = 0; i < 7; i++)
			for (j = 0; j < 3; j++)
				p[i][j] = v[idx[i][j]];
		side_add(&se, p[1], p[2]);
		if (frame_kinematics(p, nm, side, &F, &T, &k, &why, &huge) !=
		    BP_OK)
			warn_frame(wc, r, v[fcol], why, huge);
		bp_writer_num(w, v[fcol]);
		bp_writer_num(w, v[tcol]);
		bp_writer_num(w, k.flexion);
		bp_writer_num(w, k.abduction);
		bp_writer_num(w, k.internal);
		bp_writer_num(w, k.anterior);
		bp_writer_num(w, k.proximal);
		bp_writer_num(w, k.medial);
		bp_writer_endrow(w);
		if (pw) {
			bp_writer_num(pw, v[fcol]);
			bp_writer_num(pw, v[tcol]);
			write_pose(pw, &F);
			write_pose(pw, &T);
			bp_writer_endrow(pw);
		}
	}
	for (j = 0; j < NWARN; j++)
		bp_warn_cap_report(&wc[j], bp_reader_name(r), bp_reader_line(r));
	check_side(c, r, nm, side, &se);
	bp_writer_end(w);
	if (pw)
		bp_writer_end(pw);
}

int main(int argc, char **argv)
{
	struct cmdline c;
	struct bp_reader *r;
	struct bp_writer *w, *pw = NULL;
	char *prov, **pnames = NULL;
	int st, i;

	bp_cli_init(argv[0]);
	parse_args(&c, argc, argv);
	prov = bp_cli_provenance_or_die(argc, argv);
	r = bp_reader_open_or_die(c.input, 0);
	w = bp_writer_open_or_die(c.output);
	if (c.pose) {
		pw = bp_writer_open_or_die(c.pose);
		pnames = pose_names();
	}
	bp_reader_next_table_or_die(r);
	do {
		table(&c, r, w, pw, pnames, prov);
		st = bp_reader_next_table(r);
	} while (st == BP_OK);
	if (st != BP_EOF)
		bp_reader_die(r);
	bp_reader_close(r);
	if (pnames) {
		for (i = 0; i < 26; i++)
			free(pnames[i]);
		free(pnames);
	}
	if (pw)
		bp_writer_close_or_die(pw);
	bp_writer_close_or_die(w);
	bp_strv_free(&c.femur);
	bp_strv_free(&c.tibia);
	free(prov);
	return BP_EXIT_OK;
}
