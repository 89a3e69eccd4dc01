/*
 * diag.h - messages of the programs: "PROG: FILE:LINE: what is wrong".
 *
 * These functions are for programs (they print, and bp_fatal* exit); the
 * rest of the library only returns statuses.  Exit statuses are the same
 * for every program: BP_EXIT_OK, BP_EXIT_FAILURE (bad data, numerical or
 * I/O failure), BP_EXIT_USAGE (bad option or argument).
 */
#ifndef BONEPOSE_DIAG_H
#define BONEPOSE_DIAG_H

#define BP_EXIT_OK 0
#define BP_EXIT_FAILURE 1
#define BP_EXIT_USAGE 2

#if defined(__GNUC__)
#define BP_PRINTF(a, b) __attribute__((format(printf, a, b)))
#define BP_NORETURN __attribute__((noreturn))
#else
#define BP_PRINTF(a, b)
#define BP_NORETURN
#endif

/* Set the program name used as the prefix of every message. */
void bp_set_progname(const char *name);
const char *bp_progname(void);

/* Silence warnings (the programs' -q, --quiet). */
void bp_set_quiet(int quiet);
int bp_quiet(void);

/* How many warnings have been printed (or suppressed) so far. */
unsigned long bp_warning_count(void);

/* "PROG: warning: ..." */
void bp_warn(const char *fmt, ...) BP_PRINTF(1, 2);
/* "PROG: FILE:LINE: warning: ..."; line 0 leaves the line out. */
void bp_warn_at(const char *file, long line, const char *fmt, ...)
	BP_PRINTF(3, 4);
/* "PROG: ..." then exit(BP_EXIT_FAILURE). */
BP_NORETURN void bp_fatal(const char *fmt, ...) BP_PRINTF(1, 2);
/* "PROG: FILE:LINE: ..." then exit(BP_EXIT_FAILURE). */
BP_NORETURN void bp_fatal_at(const char *file, long line, const char *fmt, ...)
	BP_PRINTF(3, 4);
/* "PROG: ...", "Try 'PROG --help' for more information." then exit(2). */
BP_NORETURN void bp_usage_error(const char *fmt, ...) BP_PRINTF(1, 2);

#endif
