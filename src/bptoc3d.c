/*
 * bptoc3d - a bonepose marker stream (and knee kinematics, events, a
 * template's analog channels and force platforms) as a C3D file.  See
 * bptoc3d(1).
 */
#include "bpprog.h"
#include "axes.h"
#include "bonepose/c3d.h"
#include "bonepose/c3dwrite.h"
#include "events.h"

#include <ctype.h>
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

static void usage(void)
{
	printf(
"Usage: bptoc3d [OPTION]... [FILE]\n"
"Write the points of a bonepose marker stream (FILE or standard input),\n"
"its events, and knee angles of kinematics streams as a C3D file.\n"
"\n"
"  -a, --axes=MAP        the C3D file's axes as c3dtobp reads them: the file\n"
"                        axes that bonepose x, y, z come from (inverted\n"
"                        here) [X,Y,Z]\n"
"      --processor=P     intel, dec or mips [intel]\n"
"      --integer         16-bit integer storage (POINT:SCALE from the\n"
"                        largest coordinate) [32-bit reals]\n"
"  -u, --units=U         POINT:UNITS: mm or m [mm]\n"
"  -k, --kinematics=NAME=FILE\n"
"                        the knee angles of the kinematics stream FILE as\n"
"                        the model output NAME (POINT:ANGLES, deg), one\n"
"                        option per stream\n"
"      --angles=C        the components' conventions: pig (Plug-in Gait's:\n"
"                        x flexion, y adduction, z internal rotation) or\n"
"                        bonepose (flexion, abduction, internal) [pig]\n"
"  -T, --template=C3D    carry the C3D file's other groups (ANALOG,\n"
"                        FORCE_PLATFORM, SUBJECTS, ...) and its analog\n"
"                        samples over; its frames must be the stream's\n"
"  -r, --rate=HZ         POINT:RATE when the stream has no '# rate:' [from\n"
"                        the time column]\n"
"  -o, --output=FILE     write to FILE instead of standard output\n"
"  -q, --quiet           no warnings on standard error\n"
"  -h, --help            this help, then exit\n"
"  -V, --version         version, then exit\n"
"\n"
"See bptoc3d(1), bonepose(7).\n");
	exit(BP_EXIT_OK);
}

struct kin {
	const char *name, *path;
	struct bp_reader *r;
	long col[3];
};

struct cmdline {
	struct bp_axes axes;
	int processor, is_integer, pig;
	double unit_mm, rate;
	const char *units, *template, *output, *input;
	struct kin *kin;
	size_t nkin;
};

static void add_kin(struct cmdline *c, const char *arg)
{
	const char *eq = strchr(arg, '=');
	struct kin *k;
	size_t i;
	if (!eq || eq == arg || !eq[1])
		bp_fatal_usage("--kinematics: '%s' is not NAME=FILE", arg);
	if ((size_t)(eq - arg) > 255)
		bp_fatal_usage("--kinematics: a name of more than 255 bytes (a C3D "
		               "label's most)");
	if (!(k = realloc(c->kin, (c->nkin + 1) * sizeof *k)))
		bp_fatal_nomem();
	c->kin = k;
	k = &c->kin[c->nkin];
	memset(k, 0, sizeof *k);
	{
		char *n = malloc((size_t)(eq - arg) + 1);
		if (!n)
			bp_fatal_nomem();
		memcpy(n, arg, (size_t)(eq - arg));
		n[eq - arg] = '\0';
		k->name = n;
	}
	k->path = eq + 1;
	for (i = 0; i < c->nkin; i++)
		if (strcmp(c->kin[i].name, k->name) == 0)
			bp_fatal_usage("--kinematics names '%s' twice", k->name);
	c->nkin++;
}

static void parse_args(struct cmdline *c, int argc, char **argv)
{
	enum { OPT_PROC = 256, OPT_INT, OPT_ANGLES };
	static const struct option longopts[] = {
		{"axes", required_argument, NULL, 'a'},
		{"processor", required_argument, NULL, OPT_PROC},
		{"integer", no_argument, NULL, OPT_INT},
		{"units", required_argument, NULL, 'u'},
		{"kinematics", required_argument, NULL, 'k'},
		{"angles", required_argument, NULL, OPT_ANGLES},
		{"template", required_argument, NULL, 'T'},
		{"rate", required_argument, NULL, 'r'},
		BP_CLI_COMMON_LONGOPTS,
		{NULL, 0, NULL, 0}};
	static const char *const procs[] = {"intel", "dec", "mips", NULL};
	static const char *const units[] = {"mm", "m", NULL};
	static const char *const conv[] = {"pig", "bonepose", NULL};
	int ch;
	memset(c, 0, sizeof *c);
	bp_axes_identity(&c->axes);
	c->processor = BP_C3D_INTEL;
	c->units = "mm";
	c->unit_mm = 1;
	c->pig = 1;
	while ((ch = getopt_long(argc, argv, "a:k:o:qr:T:u:hV", longopts,
	                         NULL)) != -1) {
		switch (ch) {
		case 'a':
			bp_opt_axes_or_die("--axes", optarg, &c->axes);
			break;
		case OPT_PROC:
			c->processor = BP_C3D_INTEL +
			               bp_opt_choice_or_die("--processor", optarg, procs);
			break;
		case OPT_INT:
			c->is_integer = 1;
			break;
		case 'u':
			c->unit_mm = bp_opt_choice_or_die("--units", optarg, units) ?
			             1000 : 1;
			c->units = c->unit_mm == 1 ? "mm" : "m";
			break;
		case 'k':
			add_kin(c, optarg);
			break;
		case OPT_ANGLES:
			c->pig = bp_opt_choice_or_die("--angles", optarg, conv) == 0;
			break;
		case 'T':
			c->template = optarg;
			break;
		case 'r':
			c->rate = bp_opt_double_or_die("--rate", optarg, 1e-6, 1e9);
			break;
		default:
			bp_cli_common_option_or_exit(ch, optarg, &c->output, usage);
		}
	}
	bp_cli_operand_or_die(argc, argv, optind, &c->input);
}

/* What the first pass learns. */
struct pass {
	unsigned long nrows;
	double t0, t1;      /* the first two times */
	double f0;          /* the first frame number (0 without) */
	double maxabs;      /* the largest coordinate, file units */
};

/* The file's coordinates of the points of row v (file units). */
static void file_xyz(const struct cmdline *c, const double *v,
                     long (*idx)[3], size_t n, double *xyz)
{
	size_t i, j;
	for (i = 0; i < n; i++) {
		double q[3];
		for (j = 0; j < 3; j++)
			q[j] = v[idx[i][j]] / c->unit_mm;
		bp_axes_from_bp(&c->axes, q, xyz + 3 * i);
		for (j = 0; j < 3; j++)
			if (xyz[3 * i + j] == 0)
				xyz[3 * i + j] = 0.0;
	}
}

/* The model output of kinematics row v, in the file's components. */
static void angles(const struct cmdline *c, const struct kin *k,
                   const double *v, double out[3])
{
	out[0] = v[k->col[0]];
	out[1] = c->pig ? -v[k->col[1]] : v[k->col[1]];
	out[2] = v[k->col[2]];
	if (out[1] == 0)
		out[1] = 0.0;
}

/* First pass: the rows, their frames and the largest coordinate; every
 * check of the data, so that nothing is written before it fails. */
static void first_pass(const struct cmdline *c, struct bp_reader *r,
                       long (*idx)[3], size_t n, long fcol, long tcol,
                       double *xyz, struct pass *p)
{
	memset(p, 0, sizeof *p);
	p->t0 = p->t1 = NAN;
	while (bp_reader_row_or_die(r)) {
		const double *v = bp_reader_values(r);
		size_t i;
		if (fcol >= 0) {
			double f = v[fcol];
			if (!(fabs(f) <= 1e9) || f != floor(f))
				bp_fatal_at(bp_reader_name(r), bp_reader_line(r),
				            "column 'frame': %g is not a frame number",
				            f);
			if (p->nrows == 0)
				p->f0 = f;
			else if (f != p->f0 + (double)p->nrows)
				bp_fatal_at(bp_reader_name(r), bp_reader_line(r),
				            "column 'frame': %.0f after %.0f: a C3D "
				            "file holds every frame, one after another",
				            f, p->f0 + (double)p->nrows - 1);
		}
		if (tcol >= 0 && p->nrows < 2)
			*(p->nrows == 0 ? &p->t0 : &p->t1) = v[tcol];
		file_xyz(c, v, idx, n, xyz);
		for (i = 0; i < 3 * n; i++) {
			if (!isfinite(xyz[i]))
				continue;
			if (fabs(xyz[i]) > BP_C3D_REAL_MAX)
				bp_fatal_at(bp_reader_name(r), bp_reader_line(r),
				            "a coordinate of %g %s: beyond a C3D "
				            "file's 4-byte reals (%g at most)",
				            xyz[i], c->units, BP_C3D_REAL_MAX);
			if (fabs(xyz[i]) > p->maxabs)
				p->maxabs = fabs(xyz[i]);
		}
		p->nrows++;
	}
}

static void kin_open(struct cmdline *c, const struct pass *p)
{
	static const char *const cols[] = {"flexion", "abduction", "internal"};
	size_t i, j;
	for (i = 0; i < c->nkin; i++) {
		struct kin *k = &c->kin[i];
		unsigned long n = 0;
		k->r = bp_reader_open_or_die(k->path, BP_READ_REWINDABLE);
		bp_reader_next_table_or_die(k->r);
		bp_reader_expect_kind_or_die(k->r, "kinematics");
		for (j = 0; j < 3; j++)
			k->col[j] = (long)bp_reader_require_or_die(k->r, cols[j]);
		while (bp_reader_row_or_die(k->r))
			n++;
		if (n != p->nrows)
			bp_fatal_at(bp_reader_name(k->r), bp_reader_line(k->r),
			            "%lu rows, the marker stream %lu: the knee "
			            "angles must be of the markers' frames", n,
			            p->nrows);
		bp_reader_rewind_or_die(k->r);
	}
}

/* A write that failed: the output's own message ("write error: No space
 * left on device"), said once. */
static void write_failed(FILE *out)
{
	int e = errno;
	if (out == stdout)
		(void)bp_cli_close_stdout();
	else
		(void)fclose(out);
	bp_fatal("write error%s%s", e ? ": " : "", e ? strerror(e) : "");
}

/* Set a parameter, a failure being fatal. */
static void par_or_die(int st, const char *what)
{
	if (st == BP_ENOMEM)
		bp_fatal_nomem();
	if (st != BP_OK)
		bp_fatal("internal error: parameter %s: status %d", what, st);
}

/* A list of labels as LABELS, LABELS2, ... of 255 rows each. */
static void labels_or_die(struct bp_c3dw *w, const char *name,
                          const char *desc, const char *const *s, size_t n)
{
	size_t k = 0;
	int part = 1;
	do {
		char pn[32];
		size_t m = n - k > 255 ? 255 : n - k;
		if (part == 1)
			snprintf(pn, sizeof pn, "%s", name);
		else
			snprintf(pn, sizeof pn, "%s%d", name, part);
		par_or_die(bp_c3dw_strings(w, "POINT", pn, desc, s + k, m), pn);
		k += m;
		part++;
	} while (k < n);
}

/* The header's 4-character label of event ev, when one gives its side and
 * kind back through the built-in rules: 1, else 0. */
static int header_code(const struct bp_event *ev, char code[5])
{
	struct bp_event_map m;
	char side[BP_EVENT_SIDE_MAX], kind[BP_EVENT_LABEL_MAX];
	size_t i, len = strlen(ev->label);
	int foot = strcmp(ev->label, "foot-strike") == 0 ||
	           strcmp(ev->label, "foot-off") == 0, ok;
	if (foot && (strcmp(ev->side, "right") == 0 ||
	             strcmp(ev->side, "left") == 0)) {
		snprintf(code, 5, "%c%s", ev->side[0] == 'r' ? 'R' : 'L',
		         ev->label[5] == 's' ? "HS" : "TO");
	} else {
		if (strcmp(ev->side, "general") != 0 || len < 1 || len > 4)
			return 0;
		for (i = 0; i < len; i++) {
			if (!isalnum((unsigned char)ev->label[i]))
				return 0;
			code[i] = (char)toupper((unsigned char)ev->label[i]);
		}
		code[len] = '\0';
	}
	bp_event_map_init(&m);
	ok = bp_event_map_apply(&m, "", code, side, kind) >= 0 &&
	     strcmp(side, ev->side) == 0 && strcmp(kind, ev->label) == 0;
	bp_event_map_free(&m);
	return ok;
}

/* The events of the stream's metadata as the EVENT group: the capture's
 * frame 1 at time 0, the stream's time 0 at its first frame.  The
 * header's event block holds them too when that loses none: at most 18,
 * each labelled in 4 characters that give its side and kind back (the
 * built-in rules of c3dtobp's reading): RHS, RTO, LHS, LTO for the feet's
 * strikes and offs, a general event's kind of 1 to 4 letters or digits
 * in capitals (STRT); else the block is left empty. */
static void events_or_die(struct bp_c3dw *w, const struct bp_reader *r,
                          double t0)
{
	struct bp_events e;
	struct bp_error err;
	const char **ctx, **lab;
	double *times;
	long *icons, *flags;
	char (*buf)[2][BP_EVENT_LABEL_MAX];
	size_t i, n;
	int dims[2], header = 1;
	char hcode[BP_C3DW_HEADER_EVENTS][5];
	bp_events_init(&e);
	if (bp_events_from_meta(&e, bp_reader_meta(r), &err) != BP_OK)
		bp_fatal_at(bp_reader_name(r), bp_reader_table_line(r), "%s",
		            err.msg);
	n = e.n;
	if (n > 255)
		bp_fatal_at(bp_reader_name(r), bp_reader_table_line(r), "%zu "
		            "events: a C3D EVENT group holds at most 255", n);
	if (!n) {
		bp_events_free(&e);
		return;
	}
	ctx = malloc(n * sizeof *ctx);
	lab = malloc(n * sizeof *lab);
	times = malloc(2 * n * sizeof *times);
	icons = malloc(n * sizeof *icons);
	flags = malloc(n * sizeof *flags);
	buf = malloc(n * sizeof *buf);
	if (!ctx || !lab || !times || !icons || !flags || !buf)
		bp_fatal_nomem();
	for (i = 0; i < n; i++) {
		const struct bp_event *ev = &e.v[i];
		double t = ev->time + t0, m = floor(t / 60);
		char *cx = buf[i][0], *lb = buf[i][1];
		if (!(fabs(t) <= BP_C3D_REAL_MAX))
			bp_fatal_at(bp_reader_name(r), bp_reader_table_line(r),
			            "event %s.%s at %g s: beyond a C3D file's "
			            "4-byte reals (%g at most)", ev->side, ev->label,
			            ev->time, BP_C3D_REAL_MAX);
		if (strcmp(ev->side, "right") == 0)
			strcpy(cx, "Right");
		else if (strcmp(ev->side, "left") == 0)
			strcpy(cx, "Left");
		else if (strcmp(ev->side, "general") == 0)
			strcpy(cx, "General");
		else
			snprintf(cx, BP_EVENT_LABEL_MAX, "%s", ev->side);
		/* Vicon's icons: 1 foot strike, 2 foot off, 0 other. */
		icons[i] = 0;
		if (strcmp(ev->label, "foot-strike") == 0) {
			strcpy(lb, "Foot Strike");
			icons[i] = 1;
		} else if (strcmp(ev->label, "foot-off") == 0) {
			strcpy(lb, "Foot Off");
			icons[i] = 2;
		} else {
			snprintf(lb, BP_EVENT_LABEL_MAX, "%s", ev->label);
		}
		flags[i] = 0;
		ctx[i] = cx;
		lab[i] = lb;
		times[2 * i] = m;
		times[2 * i + 1] = t - 60 * m;
		if (header && i < BP_C3DW_HEADER_EVENTS)
			header = header_code(ev, hcode[i]);
	}
	if (header && n <= BP_C3DW_HEADER_EVENTS) {
		double ht[BP_C3DW_HEADER_EVENTS];
		const char *hl[BP_C3DW_HEADER_EVENTS];
		for (i = 0; i < n; i++) {
			ht[i] = e.v[i].time + t0;
			hl[i] = hcode[i];
		}
		par_or_die(bp_c3dw_header_events(w, n, ht, hl),
		           "the header's event block");
	}
	par_or_die(bp_c3dw_int(w, "EVENT", "USED", "number of events",
	                       (long)n), "EVENT:USED");
	par_or_die(bp_c3dw_strings(w, "EVENT", "CONTEXTS", "event contexts",
	                           ctx, n), "EVENT:CONTEXTS");
	par_or_die(bp_c3dw_strings(w, "EVENT", "LABELS", "event labels", lab,
	                           n), "EVENT:LABELS");
	par_or_die(bp_c3dw_strings(w, "EVENT", "DESCRIPTIONS",
	                           "event descriptions", NULL, 0),
	           "EVENT:DESCRIPTIONS");
	dims[0] = 2;
	dims[1] = (int)n;
	par_or_die(bp_c3dw_reals(w, "EVENT", "TIMES", "event times: minutes, "
	                         "seconds", 2, dims, times), "EVENT:TIMES");
	par_or_die(bp_c3dw_ints(w, "EVENT", "ICON_IDS", "event icons", 1,
	                        dims + 1, icons), "EVENT:ICON_IDS");
	par_or_die(bp_c3dw_ints(w, "EVENT", "GENERIC_FLAGS", "generic events",
	                        1, dims + 1, flags), "EVENT:GENERIC_FLAGS");
	free(ctx);
	free(lab);
	free(times);
	free(icons);
	free(flags);
	free(buf);
	bp_events_free(&e);
}

/* The template's groups but POINT and EVENT (TRIAL's frames are the
 * writer's). */
static void template_or_die(struct bp_c3dw *w, const struct bp_c3d *t)
{
	size_t i, n = bp_c3d_nparams(t);
	for (i = 0; i < n; i++) {
		struct bp_c3d_param p;
		int st;
		bp_c3d_param_at(t, i, &p);
		if (!p.group[0] || strcasecmp(p.group, "POINT") == 0 ||
		    strcasecmp(p.group, "EVENT") == 0)
			continue;
		st = bp_c3dw_copy(w, &p);
		if (st == BP_ENOMEM)
			bp_fatal_nomem();
		if (st != BP_OK)
			bp_fatal_at(bp_c3d_name(t), 0, "parameter %s:%s cannot be "
			            "copied (status %d)", p.group, p.name, st);
	}
}

/* What main() hands from step to step. */
struct job {
	struct cmdline *c;
	struct bp_reader *r;
	struct bp_strv pts;         /* the stream's points */
	size_t npts;
	long (*idx)[3];
	double *xyz, *ana;          /* a frame's points; its analog samples */
	double first_meta;          /* '# c3d.first-frame:' [1] */
	struct pass p;
	struct bp_c3dw_layout L;
	struct bp_c3dw *w;
	struct bp_c3d *tpl;         /* --template, or NULL */
	const struct bp_c3d_analog *an;
};

/* The stream's points, checked against what a C3D label holds. */
static void points_or_die(struct job *j)
{
	struct bp_reader *r = j->r;
	struct cmdline *c = j->c;
	size_t i;
	bp_reader_points_or_die(r, &j->pts);
	j->npts = j->pts.n;
	for (i = 0; i < c->nkin; i++)
		if (bp_strv_find(&j->pts, c->kin[i].name) >= 0)
			bp_fatal_usage("--kinematics: '%s' is a point of the marker "
			               "stream", c->kin[i].name);
	if (j->npts + c->nkin > 65535)
		bp_fatal_at(bp_reader_name(r), bp_reader_header_line(r), "%zu "
		            "points: a C3D file holds at most 65535",
		            j->npts + c->nkin);
	for (i = 0; i < j->npts; i++) {
		const char *v = j->pts.v[i];
		size_t l = strlen(v);
		if (l > 255)
			bp_fatal_at(bp_reader_name(r), bp_reader_header_line(r),
			            "point '%.40s...': a name of %zu bytes, and a C3D "
			            "label holds at most 255", v, l);
		if (v[l - 1] == ' ' || v[0] == ' ')
			bp_fatal_at(bp_reader_name(r), bp_reader_header_line(r),
			            "point '%s': a C3D label's blanks at either end "
			            "are not read back", v);
		if (strchr(v, ' ') && !bp_quiet())
			bp_warn_at(bp_reader_name(r), bp_reader_header_line(r),
			           "point '%s': written as it is; c3dtobp reads the "
			           "blanks of a label as '_'", v);
	}
	j->idx = malloc((j->npts + 1) * sizeof *j->idx);
	j->xyz = malloc((3 * (j->npts + c->nkin) + 1) * sizeof *j->xyz);
	if (!j->idx || !j->xyz)
		bp_fatal_nomem();
	for (i = 0; i < j->npts; i++)
		bp_reader_find_point(r, j->pts.v[i], j->idx[i]);
}

/* --integer: the best resolution that holds the largest coordinate (and
 * the angles, which share the scale); a stream read from an integer file
 * keeps its scale, when its coordinates fit: they are then whole
 * multiples of it, and are written back as they were. */
static double integer_scale(struct job *j)
{
	struct cmdline *c = j->c;
	struct bp_reader *r = j->r;
	size_t k;
	double scale, s;
	const char *sto, *u;
	for (k = 0; k < c->nkin; k++) {
		while (bp_reader_row_or_die(c->kin[k].r)) {
			double a[3];
			size_t i;
			angles(c, &c->kin[k], bp_reader_values(c->kin[k].r), a);
			for (i = 0; i < 3; i++)
				if (isfinite(a[i]) && fabs(a[i]) > j->p.maxabs)
					j->p.maxabs = fabs(a[i]);
		}
		bp_reader_rewind_or_die(c->kin[k].r);
	}
	scale = j->p.maxabs > 0 ? j->p.maxabs / 32767 : 1;
	s = bp_reader_meta_number(r, "c3d.scale", NAN);
	sto = bp_meta_get(bp_reader_meta(r), "c3d.storage");
	u = bp_meta_get(bp_reader_meta(r), "c3d.units");
	if (sto && strcmp(sto, "integer") == 0 && s > 0 && u &&
	    strcmp(u, "mm") == 0 && c->unit_mm == 1 && j->p.maxabs / s <= 32767)
		scale = s;
	return scale;
}

/* The file's layout: rate, first frame, frames, points, storage. */
static void layout_or_die(struct job *j)
{
	struct cmdline *c = j->c;
	struct bp_reader *r = j->r;
	struct bp_c3dw_layout *L = &j->L;
	memset(L, 0, sizeof *L);
	L->rate = c->rate > 0 ? c->rate : bp_reader_meta_number(r, "rate", NAN);
	if (!(L->rate > 0) && j->p.t1 > j->p.t0)
		L->rate = 1.0 / (j->p.t1 - j->p.t0);
	if (!(L->rate > 0) || !isfinite(L->rate))
		bp_fatal_at(bp_reader_name(r), bp_reader_table_line(r), "no "
		            "'# rate:' and no time step to take POINT:RATE from: "
		            "give --rate");
	j->first_meta = bp_reader_meta_number(r, "c3d.first-frame", 1);
	if (!(j->first_meta >= 1 && j->first_meta <= 4294967295.0) ||
	    j->first_meta != floor(j->first_meta))
		bp_fatal_at(bp_reader_name(r), bp_reader_meta_line(r,
		            "c3d.first-frame"), "'# c3d.first-frame:' is not a "
		            "frame number from 1");
	if (!(j->first_meta + j->p.f0 >= 1))
		bp_fatal_at(bp_reader_name(r), bp_reader_header_line(r) + 1,
		            "the first frame, %.0f, would be before the capture's "
		            "frame 1 ('# c3d.first-frame:' %.0f)", j->p.f0,
		            j->first_meta);
	L->first_frame = (unsigned long)(j->first_meta + j->p.f0);
	L->nframes = j->p.nrows;
	L->npoints = j->npts + c->nkin;
	L->is_float = !c->is_integer;
	L->scale = c->is_integer ? integer_scale(j) : 0.1;
}

/* --template: the template's frames must be the stream's; its groups and
 * its analog channels are copied. */
static void template_open_or_die(struct job *j)
{
	struct cmdline *c = j->c;
	struct bp_reader *r = j->r;
	struct bp_c3dw_layout *L = &j->L;
	const struct bp_c3d_info *ti;
	struct bp_error err;
	bp_input_note_or_die(c->template);
	if (bp_c3d_open(&j->tpl, c->template, &err) != BP_OK)
		bp_fatal("%s", err.msg);
	ti = bp_c3d_info(j->tpl);
	if (ti->nframes != j->p.nrows || ti->first_frame != L->first_frame)
		bp_fatal_at(bp_reader_name(r), bp_reader_table_line(r),
		            "frames %lu to %lu, and the template %s holds frames "
		            "%lu to %lu: the stream must be of the template's "
		            "frames", L->first_frame,
		            L->first_frame + j->p.nrows - 1, c->template,
		            ti->first_frame, ti->first_frame + ti->nframes - 1);
	if (fabs(ti->rate - L->rate) > 1e-6 * L->rate)
		bp_fatal_at(bp_reader_name(r), bp_reader_table_line(r),
		            "rate %g Hz, and the template %s %g Hz", L->rate,
		            c->template, ti->rate);
	if (ti->analog_per_frame && c->is_integer && ti->is_float)
		bp_fatal_usage("--integer: the template %s stores its analog "
		               "samples as reals, which 16-bit integers cannot "
		               "hold", c->template);
	if (ti->analog_per_frame) {
		if (bp_c3d_analog(j->tpl, &j->an) != BP_OK)
			bp_fatal("%s", bp_c3d_error(j->tpl));
		L->analog_channels = j->an->nchannels;
		L->analog_per_frame = j->an->per_frame;
		j->ana = malloc((j->an->nchannels * j->an->per_frame + 1) *
		                sizeof *j->ana);
		if (!j->ana)
			bp_fatal_nomem();
	}
	template_or_die(j->w, j->tpl);
}

/* Whether name is a word of the '# landmarks:' line lm. */
static int is_landmark(const char *lm, const char *name)
{
	size_t l = strlen(name);
	const char *s = lm;
	while (lm && (s = strstr(s, name)) != NULL) {
		if ((s == lm || s[-1] == ' ') && (s[l] == ' ' || s[l] == '\0'))
			return 1;
		s += l;
	}
	return 0;
}

/* POINT: the markers, then the model outputs. */
static void point_group_or_die(struct job *j)
{
	struct cmdline *c = j->c;
	struct bp_strv labels = BP_STRV_INIT, descs = BP_STRV_INIT,
	               angs = BP_STRV_INIT;
	const char *lm = bp_meta_get(bp_reader_meta(j->r), "landmarks");
	size_t i;
	for (i = 0; i < j->npts; i++) {
		bp_nomem_or_die(bp_strv_push(&labels, j->pts.v[i]));
		bp_nomem_or_die(bp_strv_push(&descs, is_landmark(lm, j->pts.v[i])
		                             ? "landmark" : ""));
	}
	for (i = 0; i < c->nkin; i++) {
		bp_nomem_or_die(bp_strv_push(&labels, c->kin[i].name));
		bp_nomem_or_die(bp_strv_push(&descs, c->pig ? "knee angles: "
		                             "flexion, adduction, internal rotation"
		                             : "knee angles: flexion, abduction, "
		                             "internal rotation"));
		bp_nomem_or_die(bp_strv_push(&angs, c->kin[i].name));
	}
	par_or_die(bp_c3dw_group(j->w, "POINT", "3D point parameters"), "POINT");
	labels_or_die(j->w, "LABELS", "point labels",
	              (const char *const *)labels.v, labels.n);
	labels_or_die(j->w, "DESCRIPTIONS", "point descriptions",
	              (const char *const *)descs.v, descs.n);
	par_or_die(bp_c3dw_string(j->w, "POINT", "UNITS", "3D units", c->units),
	           "POINT:UNITS");
	if (c->nkin) {
		par_or_die(bp_c3dw_strings(j->w, "POINT", "ANGLES", "angle outputs",
		                           (const char *const *)angs.v, angs.n),
		           "POINT:ANGLES");
		par_or_die(bp_c3dw_string(j->w, "POINT", "ANGLE_UNITS",
		                          "angle units", "deg"), "POINT:ANGLE_UNITS");
	}
	bp_strv_free(&labels);
	bp_strv_free(&descs);
	bp_strv_free(&angs);
}

/* The header and parameter section, then every frame. */
static void write_or_die(struct job *j, FILE *out)
{
	struct cmdline *c = j->c;
	struct bp_reader *r = j->r;
	const struct bp_c3dw_layout *L = &j->L;
	unsigned long k = 0;
	int st = bp_c3dw_begin(j->w, out, L);
	if (st == BP_ERANGE)
		bp_fatal_at(bp_reader_name(r), bp_reader_header_line(r), "the "
		            "parameters need more than 255 blocks, a C3D file's "
		            "most");
	else if (st == BP_ENOMEM)
		bp_fatal_nomem();
	else if (st == BP_EINVAL)
		bp_fatal_at(bp_reader_name(r), bp_reader_header_line(r), "frames "
		            "%lu to %lu at %g Hz: not a C3D file's", L->first_frame,
		            L->first_frame + L->nframes - 1, L->rate);
	else if (st != BP_OK)
		write_failed(out);
	bp_reader_rewind_or_die(r);
	while (bp_reader_row_or_die(r)) {
		size_t i;
		file_xyz(c, bp_reader_values(r), j->idx, j->npts, j->xyz);
		for (i = 0; i < c->nkin; i++) {
			if (!bp_reader_row_or_die(c->kin[i].r))
				bp_fatal("internal error: kinematics rows");
			angles(c, &c->kin[i], bp_reader_values(c->kin[i].r),
			       j->xyz + 3 * (j->npts + i));
		}
		if (j->ana && bp_c3d_read_analog_raw(j->tpl, k, j->ana) != BP_OK)
			bp_fatal("%s", bp_c3d_error(j->tpl));
		st = bp_c3dw_frame(j->w, out, j->xyz, j->ana);
		if (st == BP_ERANGE && L->is_float)
			bp_fatal_at(bp_reader_name(r), bp_reader_line(r), "a knee "
			            "angle or an analog value beyond a C3D file's "
			            "4-byte reals (%g at most)", BP_C3D_REAL_MAX);
		if (st == BP_ERANGE)
			bp_fatal_at(bp_reader_name(r), bp_reader_line(r), "a value "
			            "does not fit a 16-bit integer (--integer)");
		if (st != BP_OK)
			write_failed(out);
		k++;
	}
	if (bp_c3dw_end(j->w, out) != BP_OK)
		write_failed(out);
}

int main(int argc, char **argv)
{
	struct cmdline c;
	struct job j;
	FILE *out;
	size_t i;
	int st;

	bp_cli_init(argv[0]);
	parse_args(&c, argc, argv);
	memset(&j, 0, sizeof j);
	j.c = &c;
	bp_strv_init(&j.pts);
	j.r = bp_reader_open_or_die(c.input, BP_READ_REWINDABLE);
	bp_reader_next_table_or_die(j.r);
	bp_reader_expect_kind_or_die(j.r, "markers");
	points_or_die(&j);
	first_pass(&c, j.r, j.idx, j.npts, bp_reader_find(j.r, "frame"),
	           bp_reader_find(j.r, "time"), j.xyz, &j.p);
	kin_open(&c, &j.p);
	layout_or_die(&j);
	if (bp_c3dw_new(&j.w, c.processor) != BP_OK)
		bp_fatal_nomem();
	if (c.template)
		template_open_or_die(&j);
	point_group_or_die(&j);
	events_or_die(j.w, j.r, (j.first_meta - 1) / j.L.rate);
	out = bp_output_open_or_die(c.output);
	write_or_die(&j, out);
	bp_output_close_or_die(out);

	bp_c3dw_free(j.w);
	if (j.tpl)
		bp_c3d_close(j.tpl);
	free(j.ana);
	free(j.idx);
	free(j.xyz);
	for (i = 0; i < c.nkin; i++) {
		bp_reader_close(c.kin[i].r);
		free((char *)c.kin[i].name);
	}
	free(c.kin);
	bp_strv_free(&j.pts);
	st = bp_reader_next_table(j.r);
	if (st == BP_OK && !bp_quiet())
		bp_warn_at(bp_reader_name(j.r), bp_reader_line(j.r), "the stream "
		           "has more tables: only table 0 was written");
	else if (st != BP_OK && st != BP_EOF)
		bp_reader_die(j.r);
	bp_reader_close(j.r);
	return BP_EXIT_OK;
}
