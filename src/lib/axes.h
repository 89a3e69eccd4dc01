/*
 * axes.h - mapping a file's laboratory axes onto bonepose's (X anterior,
 * Y up, Z right), for the converters' --axes option.
 *
 * A mapping is written as three comma-separated signed axis letters, the
 * file's axes that become bonepose x, y and z: "X,Z,-Y" takes x from the
 * file's X, y from its Z and z from minus its Y (a Z-up laboratory whose Y
 * points to the subject's left).  Each letter is used once, and the mapping
 * must be a rotation (determinant +1): a mirror image would turn a right
 * limb into a left one, so it is refused.
 */
#ifndef BONEPOSE_AXES_H
#define BONEPOSE_AXES_H

#include <stddef.h>

#include "bonepose/strv.h"

struct bp_axes {
	int src[3];   /* file axis (0, 1, 2) giving bonepose axis i */
	int sign[3];  /* +1 or -1 */
};

/* Parse "X,Z,-Y" (letters in either case, an optional '+').  Returns
 * BP_OK, BP_EPARSE (malformed, repeated letter) or BP_EINVAL (a mirror). */
int bp_axes_parse(struct bp_axes *a, const char *spec);
/* The identity "X,Y,Z". */
void bp_axes_identity(struct bp_axes *a);
int bp_axes_is_identity(const struct bp_axes *a);
/* out (bonepose) from in (file axes); in and out may not overlap. */
void bp_axes_to_bp(const struct bp_axes *a, const double in[3], double out[3]);
/* The inverse: file axes from bonepose coordinates. */
void bp_axes_from_bp(const struct bp_axes *a, const double in[3],
                     double out[3]);

/*
 * Point renaming for the converters' --rename: "OLD=NEW,OLD=NEW" (for
 * example "R_HJC=FH,R.Knee=LE").  Names may not contain TAB, '=' or ','.
 */
struct bp_rename {
	struct bp_strv from;   /* the old names */
	struct bp_strv to;     /* the new name of each */
};
/* Parse the list; BP_OK, BP_EPARSE or BP_ENOMEM (then r is empty).  Free
 * with bp_rename_free(). */
int bp_rename_parse(struct bp_rename *r, const char *list);
/* The new name of name (name itself when not renamed). */
const char *bp_rename_apply(const struct bp_rename *r, const char *name);
void bp_rename_free(struct bp_rename *r);

#endif
