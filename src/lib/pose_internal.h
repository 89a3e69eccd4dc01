/*
 * pose_internal.h - the pose estimators of pose.h with the backend of
 * their 3x3 decompositions chosen (linalg.h), for the estimator objects
 * (estimate.c, bp_est_opts.linalg) and the tests.  bp_pose_svd() and
 * bp_pct_frame() are these with BP_LINALG_NATIVE.  Not installed.
 */
#ifndef BONEPOSE_POSE_INTERNAL_H
#define BONEPOSE_POSE_INTERNAL_H

#include <stddef.h>

#include "bonepose/linalg.h"
#include "bonepose/pose.h"

int bpi_pose_svd(struct bp_pose *P, const double *x, const double *y,
                 const double *w, size_t n, enum bp_linalg la,
                 struct bp_svd_info *info);
int bpi_pct_frame(struct bp_pose *P, const double *p, const double *m,
                  size_t n, const struct bp_pose *prev, enum bp_linalg la,
                  struct bp_pct_info *info);

#endif
