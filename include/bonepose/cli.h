/*
 * cli.h - what every program's main() shares: start-up, strict option
 * values, --version, provenance lines and name selection.
 */
#ifndef BONEPOSE_CLI_H
#define BONEPOSE_CLI_H

#include <stddef.h>
#include <stdint.h>

/* Set the program name from argv[0], turn GSL's aborting error handler off
 * and keep numbers in the C locale (programs never adopt the user's). */
void bp_cli_init(const char *argv0);

/* Flush and close standard output once (stdio's buffer and the descriptor:
 * a full disk shows here); BP_OK or BP_EIO with errno set.  Programs call
 * it instead of fclose(stdout); at exit it runs by itself, and a failure
 * then is reported ("PROG: write error: ...") with exit status 1. */
int bp_cli_close_stdout(void);

/* "PROG (bonepose) VERSION" and the licence line on stdout, then exit 0. */
void bp_cli_version(void)
#if defined(__GNUC__)
	__attribute__((noreturn))
#endif
	;

/* The getopt_long() entries of the options bp_cli_common_option() handles
 * (--output, --quiet, --help, --version), for the end of every program's
 * table, before its terminator. */
#define BP_CLI_COMMON_LONGOPTS                    \
	{"output", required_argument, NULL, 'o'}, \
	{"quiet", no_argument, NULL, 'q'},        \
	{"help", no_argument, NULL, 'h'},         \
	{"version", no_argument, NULL, 'V'}

/*
 * The options every program shares, for the default: branch of its
 * getopt_long() switch: -o FILE (stored in *output, if output is not
 * NULL), -q (no warnings), -h (usage(), which exits) and -V (version,
 * exit).  Any other CH, an unknown option included, is the usage error
 * "invalid option".
 */
void bp_cli_common_option(int ch, const char *arg, const char **output,
                          void (*usage)(void));

/* The provenance value "PROG VERSION ARG...", malloc'd: the command line
 * as given, with control characters replaced by '?'. */
char *bp_cli_provenance(int argc, char **argv);

/* Strict option values: the whole argument must be a number in [lo, hi];
 * anything else is a usage error naming the option ("--sd"). */
double bp_opt_double(const char *opt, const char *arg, double lo, double hi);
long bp_opt_long(const char *opt, const char *arg, long lo, long hi);
/* One of a fixed set of words: names is NULL-terminated; the index of the
 * name arg equals, or the usage error "OPT: unknown 'ARG' (a, b or c)". */
int bp_opt_choice(const char *opt, const char *arg, const char *const *names);
/* The seed of a run without --seed: bp_seed_auto(), told on standard
 * error ("no --seed given: using --seed N", unless -q) so that the run
 * can be repeated. */
uint64_t bp_cli_seed_auto(void);
/* A seed: a decimal integer from 0 to 2^64 - 1. */
uint64_t bp_opt_seed(const char *opt, const char *arg);

/*
 * Name selection: a comma-separated list of names or glob patterns
 * ("ATH*,LTH3").  bp_select_match() tells whether name matches any of them.
 */
struct bp_select {
	size_t n;
	char **pat;
};
int bp_select_parse(struct bp_select *s, const char *list);
int bp_select_match(const struct bp_select *s, const char *name);
void bp_select_free(struct bp_select *s);

/* A name that appears twice among w[0], ..., w[n - 1] (the smallest such,
 * in strcmp order), or NULL: sorting, so that a file of a million names is
 * checked in n log n, not n^2. */
const char *bp_names_dup(const char *const *w, size_t n);

/* Split a comma-separated list into its items (empty items are refused:
 * returns 0 words and sets *words to NULL).  Free with bp_words_free(). */
size_t bp_list_split(const char *list, char ***words);

#endif
