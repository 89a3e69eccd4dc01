/*
 * testutil.h - helpers shared by the unit tests: running a Check suite
 * (every check_*.c), the full device of the write-error tests, and for
 * the estimators (check_pose.c, check_props.c, check_linalg.c) random
 * rotations about random axes and clusters moved rigidly with optional
 * Gaussian noise.  Header-only (each test is its
 * own program); static inline so that a test need not use all.
 */
#ifndef BONEPOSE_TESTUTIL_H
#define BONEPOSE_TESTUTIL_H

#include "bonepose/bonepose.h"
#include "pose.h"

#include <check.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

/* Run every test of S (then free it): the exit status of a test program. */
static inline int tu_run(Suite *s)
{
	SRunner *sr = srunner_create(s);
	int nf;
	srunner_run_all(sr, CK_NORMAL);
	nf = srunner_ntests_failed(sr);
	srunner_free(sr);
	return nf == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}

/* The full device, where every write fails with ENOSPC: $BP_FULL_DEVICE
 * (for the tests only; tests/cli/fulldevice.sh gives /dev/null), else
 * /dev/full.  Its path when it is that device; otherwise NULL, after a
 * "SKIP:" line on standard error saying why and what (the assertion
 * WHAT) is skipped.  Some containers have a /dev/full that is not one.
 * A path that is not a character device is never written. */
static inline const char *tu_full_device(const char *what)
{
	const char *p = getenv("BP_FULL_DEVICE");
	const char *why = NULL;
	struct stat st;
	if (!p || !*p)
		p = "/dev/full";
	if (stat(p, &st) != 0) {
		why = "it does not exist";
	} else if (!S_ISCHR(st.st_mode)) {
		why = "not a character device";
	} else {
		int fd = open(p, O_WRONLY);
		if (fd < 0) {
			why = "it cannot be opened for writing";
		} else {
			ssize_t n = write(fd, "x", 1);
			int e = errno;
			close(fd);
			if (n < 0 && e == ENOSPC)
				return p;
			why = n < 0 ? "a write to it fails otherwise" : "a write to it succeeds";
		}
	}
	fprintf(stderr, "SKIP: %s is not the full device (%s): skipped: %s\n", p,
	        why, what);
	return NULL;
}

/* R: a rotation by an angle uniform in [-maxangle, maxangle] (rad) about
 * an axis uniform on the sphere. */
static inline void tu_random_rotation(struct bp_rng *rng, double R[9],
                                      double maxangle)
{
	double ax[3];
	do {
		bp_vec_set(ax, bp_rng_gauss(rng, 1), bp_rng_gauss(rng, 1),
		           bp_rng_gauss(rng, 1));
	} while (bp_vec_normalize(ax) < 1e-3);
	bp_mat_rot_axis(R, ax, maxangle * (2 * bp_rng_uniform(rng) - 1));
}

/* The largest difference between two poses: of the rotation matrices
 * elements and of the origins per metre (mm / 1000), so that 1e-9 reads
 * "a nano-radian and a micrometre". */
static inline double tu_pose_diff(const struct bp_pose *A,
                                  const struct bp_pose *B)
{
	double d = 0;
	int i;
	for (i = 0; i < 9; i++)
		d = fmax(d, fabs(A->R[i] - B->R[i]));
	for (i = 0; i < 3; i++)
		d = fmax(d, fabs(A->o[i] - B->o[i]) / 1000);
	return d;
}

/* y = T x for n points, plus N(0, sd^2) on every coordinate if sd > 0. */
static inline void tu_move(struct bp_rng *rng, double *y,
                           const struct bp_pose *T, const double *x,
                           size_t n, double sd)
{
	size_t q;
	int i;
	for (q = 0; q < n; q++) {
		bp_pose_apply(y + 3 * q, T, x + 3 * q);
		for (i = 0; i < 3; i++)
			y[3 * q + i] += sd > 0 ? bp_rng_gauss(rng, sd) : 0;
	}
}

#endif
