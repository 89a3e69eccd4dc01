/*
 * cli.c - start-up, strict option values and provenance (program-support
 * tier: see bpprog.h).
 */
#include "bpprog.h"
#include "axes.h"
#include "bonepose/error.h"
#include "bonepose/strv.h"
#include "bonepose/version.h"
#include "bonepose/num.h"
#include "bonepose/rng.h"

#include <errno.h>
#include <gsl/gsl_errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static int stdout_closed;

int bp_cli_close_stdout(void)
{
	int bad;
	if (stdout_closed)
		return BP_OK;
	stdout_closed = 1;
	errno = 0;
	bad = fflush(stdout) != 0 || ferror(stdout);
	if (fclose(stdout) != 0)
		bad = 1;
	return bad ? BP_EIO : BP_OK;
}

/* At exit: whatever went through stdio to standard output (--help, --version,
 * text tables) must have been written; a full disk is an error, never a
 * silent success. */
static void check_stdout(void)
{
	int e;
	if (stdout_closed)
		return;
	if (bp_cli_close_stdout() == BP_OK)
		return;
	e = errno;
	fprintf(stderr, "%s: write error%s%s\n", bp_progname(), e ? ": " : "",
	        e ? strerror(e) : "");
	_exit(BP_EXIT_FAILURE);
}

void bp_cli_init(const char *argv0)
{
	bp_set_progname(argv0);
	atexit(check_stdout);
	/* A reader that closes the pipe (prog | head) ends the program
	 * silently through SIGPIPE, whatever disposition was inherited: a
	 * parent that ignores SIGPIPE (systemd services, some job runners)
	 * would otherwise turn every early close into a "write error: Broken
	 * pipe" (bonepose(7), EXIT STATUS). */
	signal(SIGPIPE, SIG_DFL);
	/* GSL's default handler aborts: report through return codes. */
	gsl_set_error_handler_off();
	/* The locale is never set from the environment: the C library stays
	 * in the "C" locale, so numbers read and print the same everywhere. */
}

void bp_cli_version_exit(void)
{
	printf("%s (bonepose) %s\n", bp_progname(), BP_VERSION);
	printf("Licence: MIT.  There is NO WARRANTY, to the extent permitted by law.\n");
	if (bp_cli_close_stdout() != BP_OK)
		bp_fatal("write error: %s", strerror(errno));
	exit(BP_EXIT_OK);
}

void bp_cli_operand_or_die(int argc, char **argv, int first,
                           const char **input)
{
	if (first < argc)
		*input = argv[first];
	if (first + 1 < argc)
		bp_fatal_usage("too many operands (one FILE at most)");
}

void bp_cli_common_option_or_exit(int ch, const char *arg, const char **output,
                                  void (*usage)(void))
{
	switch (ch) {
	case 'o':
		if (output) {
			*output = arg;
			return;
		}
		break;
	case 'q':
		bp_set_quiet(1);
		return;
	case 'h':
		usage();
		return;
	case 'V':
		bp_cli_version_exit();
	case '?':
		/* getopt_long() has said what is wrong ("invalid option --
		 * 'x'", "option '--output' requires an argument"): only where
		 * to look follows. */
		bp_fatal_usage_hint();
	default:
		break;
	}
	bp_fatal_usage("invalid option");
}

char *bp_cli_provenance_or_die(int argc, char **argv)
{
	size_t n = strlen(bp_progname()) + strlen(BP_VERSION) + 2;
	int i;
	char *s, *p;
	for (i = 1; i < argc; i++)
		n += strlen(argv[i]) + 1;
	s = malloc(n + 1);
	if (!s)
		bp_fatal_nomem();
	p = s + sprintf(s, "%s %s", bp_progname(), BP_VERSION);
	for (i = 1; i < argc; i++) {
		const char *a;
		*p++ = ' ';
		for (a = argv[i]; *a; a++)
			*p++ = ((unsigned char)*a < 0x20 || *a == 0x7f) ? '?' : *a;
	}
	*p = '\0';
	return s;
}

double bp_opt_double_or_die(const char *opt, const char *arg, double lo,
                            double hi)
{
	double v;
	int st = bp_num_parse(arg, strlen(arg), &v);
	if (st != BP_OK || !*arg || isnan(v))
		bp_fatal_usage("invalid number '%s' for %s", arg, opt);
	if (v < lo || v > hi)
		bp_fatal_usage("%s %s is out of range [%g, %g]", opt, arg, lo, hi);
	return v;
}

long bp_opt_long_or_die(const char *opt, const char *arg, long lo, long hi)
{
	char *end;
	long v;
	errno = 0;
	v = strtol(arg, &end, 10);
	if (!*arg || *end || errno == ERANGE || arg[0] == ' ')
		bp_fatal_usage("invalid integer '%s' for %s", arg, opt);
	if (v < lo || v > hi)
		bp_fatal_usage("%s %s is out of range [%ld, %ld]", opt, arg, lo, hi);
	return v;
}

int bp_opt_choice_or_die(const char *opt, const char *arg,
                         const char *const *names)
{
	char list[256];
	size_t len = 0;
	int i, n;
	for (n = 0; names[n]; n++)
		if (strcmp(arg, names[n]) == 0)
			return n;
	list[0] = '\0';
	for (i = 0; i < n && len < sizeof list; i++) {
		int k = snprintf(list + len, sizeof list - len, "%s%s",
		                 i == 0 ? "" : i == n - 1 ? " or " : ", ", names[i]);
		if (k < 0)
			break;
		len += (size_t)k;
	}
	bp_fatal_usage("%s: unknown '%s' (%s)", opt, arg, list);
}

void bp_opt_weights_or_die(const char *opt, const char *arg,
                           struct bp_strv *names, double **w)
{
	struct bp_strv items = BP_STRV_INIT;
	size_t i;
	bp_strv_init(names);
	if (bp_strv_split_list(&items, arg) != BP_OK)
		bp_fatal_usage("%s: invalid list '%s'", opt, arg);
	*w = malloc((items.n + 1) * sizeof **w);
	if (!*w)
		bp_fatal_nomem();
	for (i = 0; i < items.n; i++) {
		const char *it = items.v[i], *eq = strchr(it, '=');
		if (!eq || eq == it ||
		    bp_num_parse(eq + 1, strlen(eq + 1), &(*w)[i]) != BP_OK ||
		    !((*w)[i] >= 0) || !isfinite((*w)[i]))
			bp_fatal_usage("%s: '%s' is not NAME=W with W >= 0", opt,
			               it);
		bp_nomem_or_die(bp_strv_pushn(names, it, (size_t)(eq - it)));
	}
	bp_strv_free(&items);
	{
		/* one weight per name: a second would silently win */
		int st;
		const char *d = bp_names_dup((const char *const *)names->v,
		                             names->n, &st);
		bp_nomem_or_die(st);
		if (d)
			bp_fatal_usage("%s names '%s' twice", opt, d);
	}
}

void bp_opt_weights_check_or_die(const char *opt, const char *arg)
{
	struct bp_strv names;
	double *w;
	bp_opt_weights_or_die(opt, arg, &names, &w);
	bp_strv_free(&names);
	free(w);
}

uint64_t bp_cli_seed_auto(void)
{
	uint64_t seed = bp_seed_auto();
	if (!bp_quiet())
		fprintf(stderr, "%s: no --seed given: using --seed %llu\n",
		        bp_progname(), (unsigned long long)seed);
	return seed;
}

uint64_t bp_opt_seed_or_die(const char *opt, const char *arg)
{
	char *end;
	unsigned long long v;
	errno = 0;
	if (!*arg || arg[0] == '-' || arg[0] == '+' || arg[0] == ' ')
		bp_fatal_usage("invalid seed '%s' for %s", arg, opt);
	v = strtoull(arg, &end, 10);
	if (*end || errno == ERANGE)
		bp_fatal_usage("invalid seed '%s' for %s (a decimal integer "
		               "from 0 to 18446744073709551615)", arg, opt);
	return (uint64_t)v;
}

void bp_opt_axes_or_die(const char *opt, const char *arg, struct bp_axes *a)
{
	int st = bp_axes_parse(a, arg);
	if (st == BP_EINVAL)
		bp_fatal_usage("%s %s is a mirror image (its determinant is -1): "
		               "change one sign", opt, arg);
	if (st != BP_OK)
		bp_fatal_usage("invalid %s '%s' (three signed letters such as "
		               "X,Z,-Y)", opt, arg);
}
