/*
 * diag.c - program messages in the GNU form "PROG: FILE:LINE: message"
 * (program-support tier: see bpprog.h).
 */
#include "bpprog.h"
#include "bonepose/error.h"

#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *progname = "bonepose";
static int quiet;
static unsigned long nwarn;
static volatile sig_atomic_t fatal;

/* A run that ends through bp_fatal*() leaves what it holds to exit().
 * LeakSanitizer (make check SANITIZE=1) asks this function at exit
 * whether to check for leaks: it checks every run that ends otherwise
 * (successfully, or by a main that returns a failure). */
#if defined(__SANITIZE_ADDRESS__)
int __lsan_is_turned_off(void);
int __lsan_is_turned_off(void) { return fatal; }
#endif

void bp_fatal_exit(int status)
{
	fatal = 1;
	exit(status);
}

void bp_set_progname(const char *name)
{
	const char *slash = name ? strrchr(name, '/') : NULL;
	if (name && *name)
		progname = slash ? slash + 1 : name;
}

const char *bp_progname(void) { return progname; }
void bp_set_quiet(int q) { quiet = q; }
int bp_quiet(void) { return quiet; }
unsigned long bp_warning_count(void) { return nwarn; }

static void vmsg(const char *file, long line, const char *kind,
                 const char *fmt, va_list ap)
{
	fflush(stdout);
	fprintf(stderr, "%s: ", progname);
	if (file) {
		if (line > 0)
			fprintf(stderr, "%s:%ld: ", file, line);
		else
			fprintf(stderr, "%s: ", file);
	}
	if (kind)
		fprintf(stderr, "%s: ", kind);
	vfprintf(stderr, fmt, ap);
	fputc('\n', stderr);
}

void bp_warn(const char *fmt, ...)
{
	va_list ap;
	nwarn++;
	if (quiet)
		return;
	va_start(ap, fmt);
	vmsg(NULL, 0, "warning", fmt, ap);
	va_end(ap);
}

void bp_warn_at(const char *file, long line, const char *fmt, ...)
{
	va_list ap;
	nwarn++;
	if (quiet)
		return;
	va_start(ap, fmt);
	vmsg(file, line, "warning", fmt, ap);
	va_end(ap);
}

void bp_warn_cap_init(struct bp_warn_cap *c, const char *what,
                      unsigned long cap)
{
	c->what = what;
	c->n = 0;
	c->cap = cap;
}

void bp_warn_capped_at(struct bp_warn_cap *c, const char *file, long line,
                       const char *fmt, ...)
{
	va_list ap;
	if (c->n++ >= c->cap) {
		nwarn++;
		return;
	}
	nwarn++;
	if (quiet)
		return;
	va_start(ap, fmt);
	vmsg(file, line, "warning", fmt, ap);
	va_end(ap);
}

void bp_warn_cap_report(struct bp_warn_cap *c, const char *file, long line)
{
	if (c->n > c->cap)
		bp_warn_at(file, line, "%lu %s, the first %lu shown", c->n,
		           c->what, c->cap);
	c->n = 0;
}

void bp_note_at(const char *file, long line, const char *fmt, ...)
{
	va_list ap;
	if (quiet)
		return;
	va_start(ap, fmt);
	vmsg(file, line, NULL, fmt, ap);
	va_end(ap);
}

void bp_fatal(const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	vmsg(NULL, 0, NULL, fmt, ap);
	va_end(ap);
	bp_fatal_exit(BP_EXIT_FAILURE);
}

void bp_fatal_at(const char *file, long line, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	vmsg(file, line, NULL, fmt, ap);
	va_end(ap);
	bp_fatal_exit(BP_EXIT_FAILURE);
}

void bp_fatal_error(const struct bp_error *e)
{
	bp_fatal("%s", e->msg[0] ? e->msg : bp_strstatus(e->status));
}

void bp_fatal_usage_hint(void)
{
	fflush(stdout);
	fprintf(stderr, "Try '%s --help' for more information.\n", progname);
	bp_fatal_exit(BP_EXIT_USAGE);
}

void bp_fatal_usage(const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	vmsg(NULL, 0, NULL, fmt, ap);
	va_end(ap);
	bp_fatal_usage_hint();
}
