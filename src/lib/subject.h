/*
 * subject.h - a subject file: the static positions of the markers, the
 * anatomical landmarks and the four-bar linkage attachment points, each in
 * its segment's frame (femur or tibia), read from a 'subject' stream.
 *
 *     # bonepose subject 1
 *     # cluster.thigh4: ATH1 ATH2 LTH3 PTH1        (passed to the output)
 *     point   segment role     x    y    z
 *     FH      femur   landmark 0    440  0
 *     ATH1    femur   marker   ...
 *     ACLF    femur   fbl      ...
 *
 * segment is 'femur' or 'tibia'; role is 'marker' (a skin marker),
 * 'landmark' (an anatomical landmark) or 'fbl' (a linkage attachment:
 * ACLF and PCLF on the femur, ACLT and PCLT on the tibia, all four
 * required).  The femur landmarks FH, LE, ME and the tibia landmarks MC,
 * LC, MM, LM are required: the points may be given in any frame fixed in
 * their segment, and bp_subject_read() re-expresses every point in the
 * anatomical frame those landmarks define (anat.h, right leg).
 */
#ifndef BONEPOSE_SUBJECT_H
#define BONEPOSE_SUBJECT_H

#include "bonepose/error.h"
#include "bonepose/fbl.h"

#include <stddef.h>

#include "bonepose/meta.h"

#define BP_SEG_FEMUR 0
#define BP_SEG_TIBIA 1

#define BP_ROLE_MARKER 0
#define BP_ROLE_LANDMARK 1
#define BP_ROLE_FBL 2

#define BP_SUBJECT_MAXNAME 64

struct bp_subject_point {
	char name[BP_SUBJECT_MAXNAME];
	int segment;   /* BP_SEG_... */
	int role;      /* BP_ROLE_... */
	double p[3];   /* mm, in the segment's anatomical frame */
};

struct bp_subject {
	size_t n;
	struct bp_subject_point *pt;
	struct bp_meta meta;   /* the file's metadata lines */
	double moved[2];       /* how far re-expression moved the points (mm,
	                          max over the segment's points), per segment */
};

/* Read and check a subject file.  BP_OK, or an error status with a message
 * "FILE:LINE: what" in err (s is then empty). */
int bp_subject_read(struct bp_subject *s, const char *path,
                    struct bp_error *err);
void bp_subject_free(struct bp_subject *s);
/* The point called name, or NULL. */
const struct bp_subject_point *bp_subject_find(const struct bp_subject *s,
                                               const char *name);

/* The four-bar linkage of parameters p on the subject's attachment points
 * (ACLF, PCLF on the femur, ACLT, PCLT on the tibia: bp_fbl_init()).
 * BP_OK, or BP_EINVAL with "PATH: what is wrong" in err (path: the
 * subject file's name, for the message). */
int bp_subject_fbl(struct bp_fbl *m, const struct bp_fbl_params *p,
                   const struct bp_subject *s, const char *path,
                   struct bp_error *err);

#endif
