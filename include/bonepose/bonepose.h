/*
 * bonepose.h - umbrella header of libbonepose.
 *
 * libbonepose holds the code that the bonepose programs share: the stream
 * reader and writer, number parsing and printing, diagnostics, option
 * helpers, random numbers, small geometry and statistics.
 *
 * Naming rules (as in GSL and SoX):
 *   - public functions are bp_<module>_<verb>, macros and enum values BP_...;
 *   - structs are "struct bp_...", opaque where they may grow;
 *   - library-internal symbols are bpi_..., declared in src/lib/internal.h,
 *     and never installed.
 * Library functions return a status and never print or exit, except the
 * bp_fatal* family in diag.h, which exists for programs.
 */
#ifndef BONEPOSE_BONEPOSE_H
#define BONEPOSE_BONEPOSE_H

#define BP_VERSION "0.1.0"

/* Status codes returned by library functions. */
enum bp_status {
	BP_OK = 0,
	BP_EINVAL,   /* invalid argument */
	BP_EPARSE,   /* malformed input */
	BP_ERANGE,   /* number out of range */
	BP_EIO,      /* read or write error */
	BP_ENOMEM,   /* out of memory */
	BP_ETRUNC,   /* stream cut short */
	BP_EDEGEN,   /* degenerate geometry: no unique answer */
	BP_ENOCONV,  /* an iterative method did not converge */
	BP_EOF       /* clean end of input (not an error) */
};

const char *bp_strstatus(int status);

#include "bonepose/num.h"
#include "bonepose/diag.h"
#include "bonepose/meta.h"
#include "bonepose/stream.h"
#include "bonepose/cli.h"
#include "bonepose/rng.h"
#include "bonepose/stats.h"
#include "bonepose/geom.h"
#include "bonepose/anat.h"

#endif
