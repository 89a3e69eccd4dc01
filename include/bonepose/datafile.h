/*
 * datafile.h - where the data files shipped with bonepose are found.
 *
 * bonepose ships small data files (the artifact table, gait curves, the
 * synthetic subject, the paper's numbers) in one directory, installed as
 * DATADIR/bonepose (for example /usr/local/share/bonepose).  Programs find
 * that directory at run time, in this order:
 *   1. $BONEPOSE_DATADIR, when the variable is set and not empty: the
 *      user's choice, and the only place looked at then;
 *   2. the data directory at its installed place relative to the running
 *      program's own directory (BINDIR/../share/bonepose by default, from
 *      /proc/self/exe): an installed tree that was moved elsewhere as a
 *      whole, and the build tree, which has the same layout;
 *   3. the data directory of the configured installation.
 * The source tree's data/ is never compiled into a program.
 */
#ifndef BONEPOSE_DATAFILE_H
#define BONEPOSE_DATAFILE_H

#include "bonepose/error.h"

#pragma GCC visibility push(default)

/* The environment variable that names the data directory (first choice). */
#define BP_DATADIR_ENV "BONEPOSE_DATADIR"

/*
 * Find the data file name (relative to the data directory, for example
 * "stagen-table2.tsv") in the places above and set *path to its path,
 * malloc'd (the caller frees it).  A file counts as found when it can be
 * opened for reading.
 * Returns BP_OK; BP_EINVAL when name is NULL, empty, absolute or holds a
 * ".." component; BP_EIO when no place has it (err: "cannot find the data
 * file 'NAME' in DIR (...)", naming every directory looked in and how
 * to choose one); BP_ENOMEM.  On failure *path is NULL.
 */
int bp_datafile_find(const char *name, char **path, struct bp_error *err);

#pragma GCC visibility pop

#endif
