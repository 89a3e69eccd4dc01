/*
 * import.h - what the importers of laboratory files (c3dtobp, trctobp)
 * share: their options (--axes, --rename, --alias, --points, --landmarks,
 * --output), the choice and naming of the points written, the common
 * metadata and the writing of one frame.
 */
#ifndef BONEPOSE_IMPORT_H
#define BONEPOSE_IMPORT_H

#include <stddef.h>

#include "bonepose/axes.h"
#include "bonepose/cli.h"
#include "bonepose/meta.h"
#include "bonepose/stream.h"

struct bp_import {
	/* options */
	struct bp_axes axes;      /* file axes to bonepose axes */
	const char *axes_spec;    /* as given ("X,Y,Z" by default) */
	struct bp_rename ren;     /* --rename */
	struct bp_rename alias;   /* --alias */
	const char *points;       /* --points, or NULL for all */
	const char *landmarks;    /* --landmarks, or NULL */
	const char *output;       /* --output, or NULL for stdout */
	const char *input;        /* the operand, or NULL */
	/* the points written, after bp_import_select() */
	size_t npick;             /* how many */
	size_t *pick;             /* their index among the file's labels */
	const char **pnames;      /* their names in the stream */
	const char **cols;        /* frame, time, NAME.x, NAME.y, NAME.z, ... */
	size_t ncols;
};

/* The options of bp_import_args(), for the importers' --help. */
#define BP_IMPORT_OPTIONS_HELP \
	"  -a, --axes=MAP        the file's axes that become bonepose x, y, z, for\n" \
	"                        example X,Z,-Y for a Z-up laboratory [X,Y,Z]\n" \
	"  -r, --rename=LIST     rename points: OLD=NEW,... (R_HJC=FH,R.Knee=LE)\n" \
	"  -A, --alias=LIST      also write point OLD under the name NEW: OLD=NEW,...\n" \
	"                        (R.Knee=LC: one marker as two landmarks)\n" \
	"  -p, --points=LIST     write only these points (names or globs, after\n" \
	"                        renaming) [all]\n" \
	"  -l, --landmarks=LIST  declare these points anatomical landmarks\n" \
	"                        ('# landmarks:' metadata) [none]\n" \
	"  -o, --output=FILE     write to FILE instead of standard output\n" \
	"  -q, --quiet           no warnings on standard error\n" \
	"  -h, --help            this help, then exit\n" \
	"  -V, --version         version, then exit\n" \
	"\n" \
	"Bonepose axes: X anterior, Y up, Z to the subject's right.\n"

/*
 * Parse the importer options of argv (getopt_long; "-h" calls usage,
 * which must exit).  need_file: an operand is required; what names the
 * file kind in the message ("no C3D FILE given").
 */
void bp_import_args(struct bp_import *c, int argc, char **argv,
                    void (*usage)(void), int need_file, const char *what);

/* Choose and name the points from the file's labels: renames, aliases,
 * the --points selection; names that clash, and --rename, --alias,
 * --points or --landmarks names absent from the file, are fatal errors
 * naming fname. */
void bp_import_select(struct bp_import *c, const char *fname,
                      char *const *labels, size_t nlabels);

/* The metadata every importer writes first: source, rate, landmarks,
 * axes. */
void bp_import_meta(const struct bp_import *c, struct bp_meta *m,
                    const char *fname, double rate);

/* Write one frame: frame, time, then the chosen points of xyz (three
 * values per file label, file axes and mm) in bonepose axes. */
void bp_import_row(const struct bp_import *c, struct bp_writer *w,
                   double frame, double time, const double *xyz);

void bp_import_free(struct bp_import *c);

#endif
