/*
 * error.c - status phrases and the messages of struct bp_error (see
 * error.h).
 */
#include "bonepose/error.h"

#include <stdarg.h>
#include <stdio.h>

const char *bp_strstatus(int status)
{
	switch (status) {
	case BP_OK: return "success";
	case BP_EINVAL: return "invalid argument";
	case BP_EPARSE: return "malformed input";
	case BP_ERANGE: return "number out of range";
	case BP_EIO: return "input/output error";
	case BP_ENOMEM: return "out of memory";
	case BP_ETRUNC: return "stream cut short";
	case BP_EDEGEN: return "degenerate geometry";
	case BP_ENOCONV: return "did not converge";
	case BP_EOF: return "end of input";
	}
	return "unknown status";
}

void bp_error_clear(struct bp_error *e)
{
	if (!e)
		return;
	e->status = BP_OK;
	e->line = 0;
	e->msg[0] = '\0';
}

static int verror(struct bp_error *e, int status, const char *file, long line,
                  const char *fmt, va_list ap)
{
	size_t k = 0;
	int n;
	if (!e)
		return status;
	e->status = status;
	e->line = line > 0 ? line : 0;
	if (file) {
		n = line > 0 ? snprintf(e->msg, sizeof e->msg, "%s:%ld: ", file,
		                        line)
		             : snprintf(e->msg, sizeof e->msg, "%s: ", file);
		k = n < 0 ? 0 : (size_t)n < sizeof e->msg ? (size_t)n
		                                          : sizeof e->msg - 1;
	}
	vsnprintf(e->msg + k, sizeof e->msg - k, fmt, ap);
	return status;
}

int bp_error_set(struct bp_error *e, int status, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	verror(e, status, NULL, 0, fmt, ap);
	va_end(ap);
	return status;
}

int bp_error_at(struct bp_error *e, int status, const char *file, long line,
                const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	verror(e, status, file, line, fmt, ap);
	va_end(ap);
	return status;
}
