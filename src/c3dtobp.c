/*
 * c3dtobp - the 3D points of a C3D motion-capture file as a bonepose
 * marker stream (mm, bonepose axes).  See c3dtobp(1).
 */
#include "bpprog.h"
#include "axes.h"
#include "bonepose/c3d.h"
#include "events.h"
#include "bonepose/forceplate.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void usage(void)
{
	printf(
"Usage: c3dtobp [OPTION]... [FILE]\n"
"  or:  c3dtobp --analog [-o FILE] [FILE]\n"
"  or:  c3dtobp --forces [-a MAP] [--forces-rate=analog|point] [FILE]\n"
"Write the 3D points of the C3D file FILE (or standard input) as a\n"
"bonepose marker stream (millimetres; invalid points as NaN), or its\n"
"analog channels, or its force platforms' reactions.  Model outputs\n"
"stored as points (POINT:ANGLES, FORCES, MOMENTS, POWERS, ...) are left\n"
"out.  The events of the file's EVENT group and of its header's event\n"
"block become metadata lines\n"
"'# events.SIDE.KIND: T1 T2 ...' (seconds on the stream's time axis), the\n"
"usual labels mapped to a side and a kind (RHS, Right Foot Strike, and\n"
"Foot Strike of context Right: events.right.foot-strike).\n"
"\n"
"      --event-map=LIST  map event labels: LABEL=SIDE.KIND or LABEL=KIND\n"
"                        (the context's side), ...; 'none' turns the\n"
"                        built-in mapping off (see c3dtobp(1))\n"
"      --model-outputs   keep the model outputs, in their own units and the\n"
"                        file's axes (see c3dtobp(1))\n"
"      --analog          write the analog channels (an 'analog' stream, one\n"
"                        row per sample, each channel in its units)\n"
"      --forces          write each force platform's reaction (a 'forces'\n"
"                        stream: FPn.force N, FPn.cop mm, FPn.moment N mm;\n"
"                        platform types 1 to 4)\n"
"      --forces-rate=R   analog: every sample; point: one row per frame,\n"
"                        the wrench's mean over the frame [analog]\n"
"      --cop-min=N       no centre of pressure below a normal force of N\n"
"                        newtons (NaN) [10]\n"
BP_IMPORT_OPTIONS_HELP
"See c3dtobp(1), bonepose(7).\n");
	exit(BP_EXIT_OK);
}

/* A label or context as messages and metadata show it: printable ASCII,
 * anything else as '?'. */
static void shown(char *dst, size_t n, const char *s)
{
	size_t k;
	for (k = 0; s[k] && k + 1 < n; k++)
		dst[k] = (unsigned char)s[k] >= 32 && (unsigned char)s[k] < 127
		         ? s[k] : '?';
	dst[k] = '\0';
}

/* The events being gathered: the list, and the labels that the mapping
 * changed (for '# c3d.event-map:'). */
struct gather {
	const char *fname;
	const struct bp_event_map *map;
	struct bp_events e;
	struct bp_strv mapped;    /* "LABEL -> side.kind", each once */
	struct bp_strv conflicts; /* contexts and labels warned about */
};

/* Add one event of the file (context ctx, "" for none) at t s on the
 * stream's time axis; with tol >= 0, not when the list holds one of that
 * side and kind within tol s (*dup then 1). */
static void add_event(struct gather *g, const char *ctx, const char *label,
                      double t, double tol, int *dup)
{
	char side[BP_EVENT_SIDE_MAX], kind[BP_EVENT_LABEL_MAX];
	char sc[128], sl[128], item[1024];
	int how = bp_event_map_apply(g->map, ctx, label, side, kind), added = 1;
	shown(sc, sizeof sc, ctx);
	shown(sl, sizeof sl, label);
	if (how < 0) {
		/* (A C3D label has at most 255 bytes: it always fits.) */
		bp_warn_at(g->fname, 0, "event '%s': its label or context is "
		           "longer than an event's (255 characters): left out", sl);
		return;
	}
	if (how == BP_EVENT_CONFLICT) {
		snprintf(item, sizeof item, "%s:%s", sc, sl);
		if (bp_strv_find(&g->conflicts, item) < 0) {
			bp_nomem_or_die(bp_strv_push(&g->conflicts, item));
			bp_warn_at(g->fname, 0, "event '%s' of context '%s': the "
			           "label names the other side: kept as "
			           "events.%s.%s (--event-map maps it)", sl, sc, side,
			           kind);
		}
	} else if (how != BP_EVENT_KEPT) {
		/* Listed when it is not what the context and label say as they
		 * are (Right, Foot Strike: right.foot-strike). */
		char ps[BP_EVENT_SIDE_MAX], pk[BP_EVENT_LABEL_MAX];
		if (bp_event_slug(ps, sizeof ps, ctx) == 0)
			strcpy(ps, "general");
		bp_event_slug(pk, sizeof pk, label);
		if (strcmp(ps, side) != 0 || strcmp(pk, kind) != 0) {
			snprintf(item, sizeof item, "%s%s%s -> %s.%s", sc,
			         sc[0] ? ":" : "", sl, side, kind);
			bp_nomem_or_die(bp_strv_add_unique(&g->mapped, item));
		}
	}
	if (tol >= 0) {
		bp_nomem_or_die(bp_events_add_unique(&g->e, side, kind, t, tol,
		                                     &added) == BP_ENOMEM
		                ? BP_ENOMEM : BP_OK);
		*dup = !added;
	} else {
		bp_nomem_or_die(bp_events_add(&g->e, side, kind, t) == BP_ENOMEM
		                ? BP_ENOMEM : BP_OK);
	}
}

/* A failure of the library's event reading, located as a warning (the
 * message is "FILE: what"): the points are still good. */
static void events_warn(const char *fname, const struct bp_error *err,
                        const char *which)
{
	size_t n = strlen(fname);
	const char *what = strncmp(err->msg, fname, n) == 0 &&
	                   err->msg[n] == ':' ? err->msg + n + 2 : err->msg;
	bp_warn_at(fname, 0, "%s (%s are left out)", what, which);
}

/*
 * The events of the EVENT group and of the header's event block as '#
 * events.SIDE.KIND:' metadata, their labels mapped to sides and kinds
 * (events.h: "RHS" becomes right.foot-strike) and their times moved onto
 * the stream's time axis (frame k of the stream at k / rate): the
 * capture's frame f is at (f - 1) / rate in the file's times, and the
 * stream starts at the file's first frame.  An event of the header's
 * block that the EVENT group holds too (the same side and kind within
 * half a frame) is taken once.  A malformed EVENT group or event block is
 * warned about and left out: the points are still good.
 */
static void events_meta_or_die(struct bp_c3d *f, const char *fname,
                               const struct bp_event_map *map,
                               struct bp_meta *meta)
{
	const struct bp_c3d_info *in = bp_c3d_info(f);
	struct bp_c3d_event *ev = NULL, *hv = NULL;
	struct bp_error err;
	struct gather g;
	double t0 = ((double)in->first_frame - 1) / in->rate;
	size_t n = 0, nh = 0, k, ndup = 0;
	int st;
	g.fname = fname;
	g.map = map;
	bp_events_init(&g.e);
	bp_strv_init(&g.mapped);
	bp_strv_init(&g.conflicts);
	st = bp_c3d_events(f, &ev, &n, &err);
	bp_nomem_or_die(st == BP_ENOMEM ? st : BP_OK);
	if (st != BP_OK)
		events_warn(fname, &err, "the EVENT group's events");
	st = bp_c3d_header_events(f, &hv, &nh, &err);
	bp_nomem_or_die(st == BP_ENOMEM ? st : BP_OK);
	if (st != BP_OK)
		events_warn(fname, &err, "the header's events");
	for (k = 0; k < n; k++)
		add_event(&g, ev[k].context, ev[k].label,
		          bp_num_quantize(ev[k].time - t0), -1, NULL);
	for (k = 0; k < nh; k++) {
		int dup = 0;
		add_event(&g, hv[k].context, hv[k].label,
		          bp_num_quantize(hv[k].time - t0), n ? 0.5 / in->rate : -1,
		          &dup);
		ndup += (size_t)dup;
	}
	if (n && nh)
		bp_meta_setf(meta, "c3d.events", "%zu (EVENT group %zu, the "
		             "header's event block %zu, %zu of them in both, taken "
		             "once; times less %.9g s, the first frame's, as on the "
		             "time column)", n + nh - ndup, n, nh, ndup, t0);
	else if (n || nh)
		bp_meta_setf(meta, "c3d.events", "%zu (%s; times less %.9g s, the "
		             "first frame's, as on the time column)", n + nh,
		             n ? "EVENT group" : "the header's event block", t0);
	if (g.mapped.n) {
		char *v = bp_strv_join(&g.mapped, "; ");
		if (!v)
			bp_fatal_nomem();
		bp_meta_add(meta, "c3d.event-map", v);
		free(v);
	}
	if (g.e.n)
		bp_nomem_or_die(bp_events_to_meta(&g.e, meta));
	bp_events_free(&g.e);
	bp_strv_free(&g.mapped);
	bp_strv_free(&g.conflicts);
	free(ev);
	free(hv);
}

static const char *proc_name(int p)
{
	return p == BP_C3D_INTEL ? "intel" : p == BP_C3D_DEC ? "dec" : "mips";
}

/*
 * The groups of points that hold a model's outputs rather than positions
 * (Plug-in Gait and other models write joint angles, forces, moments and
 * powers as 3-vectors among the points), with the parameter naming their
 * units.  POINT:TYPE_GROUPS, where present, names more (pairs of a list
 * and a unit prefix); MODELED_MARKERS are positions, in the point units,
 * and stay markers.
 */
static const char *const model_groups[][2] = {
	{"ANGLES", "ANGLE_UNITS"},   {"FORCES", "FORCE_UNITS"},
	{"MOMENTS", "MOMENT_UNITS"}, {"POWERS", "POWER_UNITS"},
	{"SCALARS", "SCALAR_UNITS"}, {"REACTIONS", "REACTION_UNITS"}};
#define NMODEL (sizeof model_groups / sizeof model_groups[0])

/* The model-output lists of the file: their names (POINT parameters) and
 * unit parameters, from the table above and POINT:TYPE_GROUPS. */
static void model_lists(const struct bp_c3d *f, struct bp_strv *lists,
                        struct bp_strv *units)
{
	char g[256], u[256];
	size_t i, r;
	for (i = 0; i < NMODEL; i++) {
		bp_nomem_or_die(bp_strv_push(lists, model_groups[i][0]));
		bp_nomem_or_die(bp_strv_push(units, model_groups[i][1]));
	}
	for (r = 0; bp_c3d_param_row(f, "POINT", "TYPE_GROUPS", r, g,
	                             sizeof g) >= 0 &&
	            bp_c3d_param_row(f, "POINT", "TYPE_GROUPS", r + 1, u,
	                             sizeof u - 7) >= 0; r += 2) {
		if (!g[0] || strcmp(g, "MODELED_MARKERS") == 0 ||
		    bp_strv_find(lists, g) >= 0)
			continue;
		strcat(u, "_UNITS");
		bp_nomem_or_die(bp_strv_push(lists, g));
		bp_nomem_or_die(bp_strv_push(units, u));
	}
}

/*
 * Mark the labels listed in a model-output group: BP_IMPORT_SKIP, or
 * BP_IMPORT_RAW with --model-outputs; the metadata says which groups were
 * found, how many points each holds and, when kept, their units.
 */
static unsigned char *model_outputs(const struct bp_c3d *f,
                                    const struct bp_import *c,
                                    struct bp_meta *m)
{
	const struct bp_c3d_info *in = bp_c3d_info(f);
	unsigned char *kind = calloc(in->npoints + 1, 1);
	struct bp_strv lists = BP_STRV_INIT, units = BP_STRV_INIT;
	char name[256], unit[64], *d = NULL;
	size_t g, r, i, total = 0, len = 0;
	if (!kind)
		bp_fatal_nomem();
	model_lists(f, &lists, &units);
	for (g = 0; g < lists.n; g++) {
		size_t found = 0;
		for (r = 0; bp_c3d_param_row(f, "POINT", lists.v[g], r, name,
		                             sizeof name) >= 0; r++)
			for (i = 0; i < in->npoints; i++)
				if (!kind[i] && name[0] &&
				    strcmp(in->labels[i], name) == 0) {
					kind[i] = c->model_outputs ? BP_IMPORT_RAW
					                           : BP_IMPORT_SKIP;
					found++;
					break;
				}
		if (!found)
			continue;
		total += found;
		if (bp_c3d_param_string(f, "POINT", units.v[g], unit,
		                        sizeof unit) <= 0)
			strcpy(unit, "units unknown");
		{
			size_t need = len + strlen(lists.v[g]) + strlen(unit) + 40;
			char *nd = realloc(d, need);
			if (!nd)
				bp_fatal_nomem();
			d = nd;
			len += (size_t)snprintf(d + len, need - len, "%s%s %zu (%s)",
			                        len ? ", " : "", lists.v[g], found,
			                        unit);
		}
	}
	if (total)
		bp_meta_setf(m, "c3d.model-outputs", "%zu %s: %s", total,
		             c->model_outputs ? "kept, in their own units and the "
		                                "file's axes" :
		                                "left out (--model-outputs keeps "
		                                "them)", d);
	free(d);
	bp_strv_free(&lists);
	bp_strv_free(&units);
	return kind;
}

/* The file's warnings from index *from on (those that reading the analog
 * channels or the platforms added), said once. */
static void warn_new(const struct bp_c3d *f, const char *fname, size_t *from)
{
	const struct bp_c3d_info *in = bp_c3d_info(f);
	for (; *from < in->nwarnings; (*from)++)
		bp_warn_at(fname, 0, "%s", in->warnings[*from]);
}

static const struct bp_c3d_analog *analog_or_die(struct bp_c3d *f,
                                                 const char *fname,
                                                 size_t *warned)
{
	const struct bp_c3d_analog *a;
	if (bp_c3d_analog(f, &a) != BP_OK)
		bp_fatal("%s", bp_c3d_error(f));
	warn_new(f, fname, warned);
	if (a->nchannels == 0)
		bp_fatal_at(fname, 0, "the file has no analog channels "
		            "(ANALOG:USED is 0 or absent)");
	return a;
}

/* A channel's label as a column name: itself, or "A<n>" when it is empty,
 * holds a TAB, a line break or a character a column cannot begin with,
 * or is a label an earlier channel has (warned). */
static void analog_columns_or_die(const struct bp_c3d_analog *a,
                                  const char *fname, struct bp_strv *cols)
{
	size_t i;
	char b[64], sl[128];
	bp_nomem_or_die(bp_strv_push(cols, "frame"));
	bp_nomem_or_die(bp_strv_push(cols, "time"));
	for (i = 0; i < a->nchannels; i++) {
		const char *l = a->labels[i];
		int bad = strpbrk(l, "\t\r\n") != NULL || l[0] == '#';
		if (bad || bp_strv_find(cols, l) >= 0) {
			snprintf(b, sizeof b, "A%zu", i + 1);
			shown(sl, sizeof sl, l);
			bp_warn_at(fname, 0, "analog channel %zu's label '%s' %s: "
			           "written as %s", i + 1, sl, bad ? "cannot be a "
			           "column name" : "is an earlier channel's", b);
			l = b;
		}
		bp_nomem_or_die(bp_strv_push(cols, l));
	}
}

/* The units of the channels, in column order, for '# analog.units:':
 * blanks as '_', none as '-'. */
static void analog_units_meta_or_die(const struct bp_c3d_analog *a,
                                     struct bp_meta *meta)
{
	struct bp_strv u = BP_STRV_INIT;
	char b[256], *v;
	size_t i, k;
	for (i = 0; i < a->nchannels; i++) {
		shown(b, sizeof b, a->units[i][0] ? a->units[i] : "-");
		for (k = 0; b[k]; k++)
			if (b[k] == ' ')
				b[k] = '_';
		bp_nomem_or_die(bp_strv_push(&u, b));
	}
	if (!(v = bp_strv_join(&u, " ")))
		bp_fatal_nomem();
	bp_meta_add(meta, "analog.units", v);
	free(v);
	bp_strv_free(&u);
}

/* --analog: every channel, one row per sample. */
static void write_analog(struct bp_import *c, struct bp_c3d *f,
                         const char *fname, struct bp_meta *meta,
                         size_t *warned)
{
	const struct bp_c3d_info *in = bp_c3d_info(f);
	const struct bp_c3d_analog *a = analog_or_die(f, fname, warned);
	struct bp_strv cols = BP_STRV_INIT;
	struct bp_writer *w;
	size_t n = a->nchannels * a->per_frame, s, i;
	double *v = malloc((n + 1) * sizeof *v), *row;
	unsigned long k;
	row = malloc((a->nchannels + 2) * sizeof *row);
	if (!v || !row)
		bp_fatal_nomem();
	analog_columns_or_die(a, fname, &cols);
	bp_meta_setf(meta, "rate", "%.17g", a->rate);
	bp_meta_setf(meta, "analog.channels", "%zu (%zu samples a frame of "
	             "the points, at %.9g samples/s)", a->nchannels,
	             a->per_frame, a->rate);
	analog_units_meta_or_die(a, meta);
	w = bp_writer_open_or_die(c->output);
	bp_writer_begin(w, "analog", meta, cols.n,
	                (const char *const *)cols.v);
	for (k = 0; k < in->nframes; k++) {
		if (bp_c3d_read_analog(f, k, v) != BP_OK)
			bp_fatal("%s", bp_c3d_error(f));
		for (s = 0; s < a->per_frame; s++) {
			double j = (double)k * (double)a->per_frame + (double)s;
			row[0] = j;
			row[1] = bp_num_quantize(j / a->rate);
			for (i = 0; i < a->nchannels; i++)
				row[2 + i] = v[s * a->nchannels + i];
			bp_writer_row(w, row, a->nchannels + 2);
		}
	}
	bp_writer_end(w);
	bp_writer_close_or_die(w);
	bp_strv_free(&cols);
	free(v);
	free(row);
}

/* The platforms' description as metadata. */
static void forces_meta_or_die(const struct bp_forceplate *fp, size_t np,
                               const struct bp_c3d_analog *a,
                               const struct bp_import *c,
                               struct bp_meta *meta)
{
	size_t k, j;
	bp_meta_setf(meta, "forces.platforms", "%zu", np);
	for (k = 0; k < np; k++) {
		char key[64], chans[1024], lab[128];
		size_t len = 0;
		chans[0] = '\0';
		for (j = 0; j < fp[k].nch && len < sizeof chans - 200; j++) {
			shown(lab, sizeof lab, a->labels[fp[k].channel[j]]);
			len += (size_t)snprintf(chans + len, sizeof chans - len,
			                        "%s%zu (%s)", j ? " " : "",
			                        fp[k].channel[j] + 1, lab);
		}
		snprintf(key, sizeof key, "forces.FP%zu", k + 1);
		bp_meta_setf(meta, key, "type %d; channels %s", fp[k].type, chans);
		{
			double q[4][3];
			for (j = 0; j < 4; j++)
				bp_axes_to_bp(&c->axes, fp[k].corner[j], q[j]);
			snprintf(key, sizeof key, "forces.FP%zu.corners", k + 1);
			bp_meta_setf(meta, key, "%.9g %.9g %.9g %.9g %.9g %.9g %.9g "
			             "%.9g %.9g %.9g %.9g %.9g", q[0][0], q[0][1],
			             q[0][2], q[1][0], q[1][1], q[1][2], q[2][0],
			             q[2][1], q[2][2], q[3][0], q[3][1], q[3][2]);
		}
	}
	bp_meta_setf(meta, "forces.cop-min", "%.9g N (below it, no centre of "
	             "pressure nor free moment: NaN)", c->cop_min);
	if (c->point_rate)
		bp_meta_setf(meta, "forces.rate", "point (the mean of the "
		             "wrench over one frame's %zu samples, centred on the "
		             "frame)", a->per_frame);
	else
		bp_meta_setf(meta, "forces.rate", "analog (%.9g samples/s)",
		             a->rate);
}

/* One row of the forces stream: each platform's force, centre of
 * pressure and free moment from its wrench fm (6 values a platform), in
 * bonepose axes. */
static void forces_row(const struct bp_import *c,
                       const struct bp_forceplate *fp, size_t np,
                       const double *fm, double *row)
{
	size_t k, j;
	for (k = 0; k < np; k++) {
		double v[3][3], *out = row + 9 * k;
		bp_forceplate_reaction(&fp[k], fm + 6 * k, c->cop_min, v[0],
		                       v[1], v[2]);
		for (j = 0; j < 3; j++)
			bp_axes_to_bp(&c->axes, v[j], out + 3 * j);
	}
}

/* --forces: each platform's reaction, at the analog rate or the points'. */
static void write_forces(struct bp_import *c, struct bp_c3d *f,
                         const char *fname, struct bp_meta *meta,
                         size_t *warned)
{
	static const char *const part[] = {"force", "cop", "moment"};
	const struct bp_c3d_info *in = bp_c3d_info(f);
	const struct bp_c3d_analog *a = analog_or_die(f, fname, warned);
	struct bp_strv cols = BP_STRV_INIT, notes = BP_STRV_INIT;
	struct bp_forceplate *fp;
	struct bp_writer *w;
	struct bp_error err;
	size_t np, r = a->per_frame, nv, s, k, j, q;
	double *v, *wr[2], *fm, *row;
	unsigned long fr;
	char name[64];
	int st = bp_forceplates_read(f, &fp, &np, &notes, &err);
	bp_nomem_or_die(st == BP_ENOMEM ? st : BP_OK);
	if (st != BP_OK)
		bp_fatal_error(&err);
	if (np == 0)
		bp_fatal_at(fname, 0, "the file has no force platforms "
		            "(FORCE_PLATFORM:USED is 0 or absent)");
	for (k = 0; k < notes.n; k++)
		bp_warn_at(fname, 0, "%s", notes.v[k]);
	bp_nomem_or_die(bp_strv_push(&cols, "frame"));
	bp_nomem_or_die(bp_strv_push(&cols, "time"));
	for (k = 0; k < np; k++)
		for (q = 0; q < 3; q++)
			for (j = 0; j < 3; j++) {
				snprintf(name, sizeof name, "FP%zu.%s.%c", k + 1, part[q],
				         "xyz"[j]);
				bp_nomem_or_die(bp_strv_push(&cols, name));
			}
	nv = a->nchannels * r;
	v = malloc(nv * sizeof *v);
	fm = malloc(6 * np * sizeof *fm);
	row = malloc((2 + 9 * np) * sizeof *row);
	for (q = 0; q < 2; q++)
		wr[q] = malloc(6 * np * r * sizeof *wr[q]);
	if (!v || !fm || !row || !wr[0] || !wr[1])
		bp_fatal_nomem();
	bp_meta_setf(meta, "rate", "%.17g", c->point_rate ? in->rate : a->rate);
	forces_meta_or_die(fp, np, a, c, meta);
	w = bp_writer_open_or_die(c->output);
	bp_writer_begin(w, "forces", meta, cols.n, (const char *const *)cols.v);
	/* wr[1] holds frame fr's wrenches (platform k, sample s at
	 * 6 (k r + s)), wr[0] the frame before. */
	for (fr = 0; fr < in->nframes; fr++) {
		double *t = wr[0];
		wr[0] = wr[1];
		wr[1] = t;
		if (bp_c3d_read_analog(f, fr, v) != BP_OK)
			bp_fatal("%s", bp_c3d_error(f));
		for (s = 0; s < r; s++)
			for (k = 0; k < np; k++)
				bp_forceplate_wrench(&fp[k], v + s * a->nchannels,
				                     wr[1] + 6 * (k * r + s));
		for (s = 0; s < (c->point_rate ? 1 : r); s++) {
			double j0 = c->point_rate ? (double)fr
			            : (double)fr * (double)r + (double)s;
			for (k = 0; k < np; k++) {
				if (c->point_rate)
					bp_forceplate_frame_mean(
					        fr ? wr[0] + 6 * k * r : NULL,
					        wr[1] + 6 * k * r, r, fm + 6 * k);
				else
					memcpy(fm + 6 * k, wr[1] + 6 * (k * r + s),
					       6 * sizeof *fm);
			}
			row[0] = j0;
			row[1] = bp_num_quantize(j0 / (c->point_rate ? in->rate
			                                             : a->rate));
			forces_row(c, fp, np, fm, row + 2);
			bp_writer_row(w, row, 2 + 9 * np);
		}
	}
	bp_writer_end(w);
	bp_writer_close_or_die(w);
	for (q = 0; q < 2; q++)
		free(wr[q]);
	free(v);
	free(fm);
	free(row);
	free(fp);
	bp_strv_free(&cols);
	bp_strv_free(&notes);
}

int main(int argc, char **argv)
{
	struct bp_import c;
	struct bp_c3d *f;
	const struct bp_c3d_info *in;
	struct bp_event_map map;
	unsigned char *kind = NULL;
	struct bp_meta meta;
	struct bp_error err;
	char *prov;
	const char *fname;
	double *xyz;
	unsigned long k;
	size_t i, warned;

	bp_cli_init(argv[0]);
	bp_import_args_or_exit(&c, argc, argv, usage, 0, "C3D", BP_IMPORT_C3D);
	bp_event_map_init(&map);
	for (i = 0; i < c.event_map.n; i++) {
		int st = bp_event_map_parse(&map, c.event_map.v[i], &err);
		bp_nomem_or_die(st == BP_ENOMEM ? st : BP_OK);
		if (st != BP_OK)
			bp_fatal_usage("%s", err.msg);
	}
	prov = bp_cli_provenance_or_die(argc, argv);
	fname = c.input && strcmp(c.input, "-") ? c.input : "<stdin>";
	/* A file cut inside its frames is opened: its complete frames are
	 * written, then the failure (bonepose(7), FAULTS). */
	if (bp_c3d_openf(&f, c.input, BP_C3D_PARTIAL, &err) != BP_OK)
		bp_fatal_error(&err);
	in = bp_c3d_info(f);
	for (i = 0; i < in->nwarnings; i++)
		bp_warn_at(fname, 0, "%s", in->warnings[i]);
	warned = in->nwarnings;
	bp_meta_init(&meta);
	bp_import_meta_or_die(&c, &meta, fname, in->rate);
	if (c.what == BP_IMPORT_POINTS) {
		kind = model_outputs(f, &c, &meta);
		c.raw_scale = 1 / in->unit_mm;
		bp_import_select_or_die(&c, fname, in->labels, in->npoints,
		                        kind);
	}
	bp_meta_add(&meta, "c3d.processor", proc_name(in->processor));
	bp_meta_add(&meta, "c3d.storage", in->is_float ? "float" : "integer");
	bp_meta_setf(&meta, "c3d.scale", "%.9g", in->scale);
	bp_meta_add(&meta, "c3d.units", in->units);
	bp_meta_setf(&meta, "c3d.points", "%zu", in->npoints);
	bp_meta_setf(&meta, "c3d.first-frame", "%lu", in->first_frame);
	bp_meta_setf(&meta, "c3d.frames", "%lu (from %s)", in->nframes,
	             in->frames_source);
	events_meta_or_die(f, fname, &map, &meta);
	bp_meta_add(&meta, "provenance", prov);

	if (c.what == BP_IMPORT_ANALOG)
		write_analog(&c, f, fname, &meta, &warned);
	else if (c.what == BP_IMPORT_FORCES)
		write_forces(&c, f, fname, &meta, &warned);
	if (c.what != BP_IMPORT_POINTS)
		goto done;
	if (!(xyz = malloc((3 * in->npoints + 1) * sizeof *xyz)))
		bp_fatal_nomem();
	for (k = 0; k < in->nframes; k++) {
		if (bp_c3d_read_frame(f, k, xyz) != BP_OK)
			bp_import_flush_and_die(&c, &meta, bp_c3d_error(f));
		bp_import_row_or_die(&c, (double)k, (double)k / in->rate, xyz);
	}
	bp_import_write_or_die(&c, &meta);
	free(xyz);
done:
	bp_meta_free(&meta);
	bp_event_map_free(&map);
	bp_import_free(&c);
	bp_c3d_close(f);
	free(prov);
	free(kind);
	return BP_EXIT_OK;
}
