/*
 * error.h - status codes and error messages of the core library.
 *
 * Every core function that can fail returns an enum bp_status.  Where a
 * failure needs words (what is wrong, in which file and on which line), the
 * message goes into a struct bp_error, in one of two places:
 *   - calls on a handle (a reader, a writer, a C3D or TRC file) keep it in
 *     the handle: bp_reader_error(r), bp_c3d_error(c), ...;
 *   - calls that have no handle (constructors, loaders of small data files,
 *     checks of parameters) take a struct bp_error * as their last argument
 *     (NULL when the caller wants only the status).
 * A message reads "FILE:LINE: what is wrong", "FILE: what is wrong" or
 * "what is wrong" (lower case, no final period), ready to follow "PROG: " in
 * a program's diagnostic (GNU Coding Standards, 4.4).  The core never
 * prints and never exits: the program-support tier (src/prog/bpprog.h)
 * turns failures into messages and exit statuses.
 */
#ifndef BONEPOSE_ERROR_H
#define BONEPOSE_ERROR_H

#include <stddef.h>

#pragma GCC visibility push(default)

#if defined(__GNUC__)
#define BP_PRINTF(a, b) __attribute__((format(printf, a, b)))
#define BP_NORETURN __attribute__((noreturn))
#else
#define BP_PRINTF(a, b)
#define BP_NORETURN
#endif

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

/* A short phrase for a status ("malformed input"). */
const char *bp_strstatus(int status);

#define BP_ERROR_MAX 640

struct bp_error {
	int status;              /* the failure's enum bp_status; BP_OK: none */
	long line;               /* the line it is located at (from 1), or 0 */
	char msg[BP_ERROR_MAX];  /* the whole message, location included */
};

void bp_error_clear(struct bp_error *e);
/* Fill e (if not NULL) with status and the printf-style message; returns
 * status, so that "return bp_error_set(err, BP_EINVAL, ...)" reads well. */
int bp_error_set(struct bp_error *e, int status, const char *fmt, ...)
	BP_PRINTF(3, 4);
/* The same, located: "FILE:LINE: message", or "FILE: message" when line is
 * 0 or less (file NULL: no location). */
int bp_error_at(struct bp_error *e, int status, const char *file, long line,
                const char *fmt, ...) BP_PRINTF(5, 6);

#pragma GCC visibility pop

#endif
