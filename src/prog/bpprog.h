/*
 * bpprog.h - the program-support tier of libbonepose: what bonepose's own
 * programs (src/PROG.c) share and the core library must not do.
 *
 *   - diagnostics on standard error, in the GNU form "PROG: FILE:LINE:
 *     what is wrong", warnings that -q silences, and exit statuses;
 *   - start-up, the options every program has (-o, -q, -h, -V), strict
 *     option values, provenance lines, the announced automatic seed;
 *   - the _or_die helpers: a core call whose failure ends the program with
 *     the core's message ("PROG: " + the message of error.h) and status 1;
 *   - writers whose write errors are fatal at once, and which, when the
 *     program exits part way, keep every complete row and end with a line
 *     that marks the stream as incomplete (bp_writer_abandon());
 *   - the importers' shared options (c3dtobp, trctobp).
 *
 * Every function here that can end the program says so in its name:
 * bp_fatal*, _or_die (status 1, or 2 for a usage error) and _or_exit (which
 * may also end the program successfully: --help, --version).  This header
 * is not installed: it is no part of the library's interface to others.
 */
#ifndef BONEPOSE_BPPROG_H
#define BONEPOSE_BPPROG_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "bonepose/bonepose.h"
#include "axes.h"
#include "bonepose/error.h"
#include "bonepose/meta.h"
#include "bonepose/stream.h"
#include "bonepose/strv.h"

/* ---- exit statuses and diagnostics (diag.c) -------------------------- */

#define BP_EXIT_OK 0
#define BP_EXIT_FAILURE 1
#define BP_EXIT_USAGE 2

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
/*
 * Warnings of one kind capped: a program that warns per frame prints the
 * first cap of a kind, counts the rest, and at the end of the table says
 * how many there were ("N frames: WHAT (the first CAP shown)").
 */
#define BP_WARN_CAP 10
struct bp_warn_cap {
	const char *what;         /* the kind, for the summary: "frames
	                             without kinematics" */
	unsigned long n;          /* warnings of this kind so far */
	unsigned long cap;        /* how many are printed */
};
void bp_warn_cap_init(struct bp_warn_cap *c, const char *what,
                      unsigned long cap);
/* bp_warn_at() while fewer than c->cap of the kind were printed; counted
 * (also in bp_warning_count()) either way. */
void bp_warn_capped_at(struct bp_warn_cap *c, const char *file, long line,
                       const char *fmt, ...) BP_PRINTF(4, 5);
/* The summary warning when some were not shown ("FILE:LINE: warning: N
 * WHAT, the first CAP shown"); then the count starts again. */
void bp_warn_cap_report(struct bp_warn_cap *c, const char *file, long line);

/* "PROG: FILE:LINE: ..." (file NULL: "PROG: ..."; line 0 leaves it out),
 * a note that is no warning (what a program did: a summary), silenced by
 * -q and not counted by bp_warning_count(). */
void bp_note_at(const char *file, long line, const char *fmt, ...)
	BP_PRINTF(3, 4);
/* The end of a run that failed: exit(status), what the program holds
 * left for exit() to free (the leak checkers check only the runs that
 * end otherwise).  Every bp_fatal*() ends so; a program that has printed
 * its own message calls it directly. */
BP_NORETURN void bp_fatal_exit(int status);
/* "PROG: ..." then exit(BP_EXIT_FAILURE). */
BP_NORETURN void bp_fatal(const char *fmt, ...) BP_PRINTF(1, 2);
/* "PROG: FILE:LINE: ..." then exit(BP_EXIT_FAILURE). */
BP_NORETURN void bp_fatal_at(const char *file, long line, const char *fmt, ...)
	BP_PRINTF(3, 4);
/* "PROG: " and the message of a core failure, then exit(BP_EXIT_FAILURE). */
BP_NORETURN void bp_fatal_error(const struct bp_error *e);
/* "PROG: ...", "Try 'PROG --help' for more information." then exit(2). */
BP_NORETURN void bp_fatal_usage(const char *fmt, ...) BP_PRINTF(1, 2);
/* Only "Try 'PROG --help' for more information.", then exit(2): after a
 * usage error that getopt_long() has reported itself. */
BP_NORETURN void bp_fatal_usage_hint(void);

/* ---- start-up and options (cli.c) ------------------------------------ */

/* Set the program name from argv[0], turn GSL's aborting error handler off
 * and keep numbers in the C locale (programs never adopt the user's). */
void bp_cli_init(const char *argv0);

/* Flush and close standard output once (stdio's buffer and the descriptor:
 * a full disk shows here); BP_OK or BP_EIO with errno set.  Programs call
 * it instead of fclose(stdout); at exit it runs by itself, and a failure
 * then is reported ("PROG: write error: ...") with exit status 1. */
int bp_cli_close_stdout(void);

/* "PROG (bonepose) VERSION" and the licence line on stdout, then exit 0. */
BP_NORETURN void bp_cli_version_exit(void);

/* The getopt_long() entries of the options bp_cli_common_option_or_exit()
 * handles (--output, --quiet, --help, --version), for the end of every
 * program's table, before its terminator. */
#define BP_CLI_COMMON_LONGOPTS                    \
	{"output", required_argument, NULL, 'o'}, \
	{"quiet", no_argument, NULL, 'q'},        \
	{"help", no_argument, NULL, 'h'},         \
	{"version", no_argument, NULL, 'V'}

/*
 * The options every program shares, for the default: branch of its
 * getopt_long() switch: -o FILE (stored in *output, if output is not
 * NULL), -q (no warnings), -h (usage(), which exits) and -V (version,
 * exit).  '?' (an option that getopt_long() has reported: unknown, or
 * its argument missing or extra) adds only the --help hint; any other CH
 * is the usage error "invalid option".
 */
void bp_cli_common_option_or_exit(int ch, const char *arg, const char **output,
                                  void (*usage)(void));

/* The provenance value "PROG VERSION ARG...", malloc'd: the command line
 * as given, with control characters replaced by '?'. */
char *bp_cli_provenance_or_die(int argc, char **argv);
/* The operands left after the options (argv[first] on): none leaves
 * *input as it is (standard input), one is the input FILE, more are the
 * usage error "too many operands (one FILE at most)". */
void bp_cli_operand_or_die(int argc, char **argv, int first,
                           const char **input);

/* Strict option values: the whole argument must be a number in [lo, hi];
 * anything else is a usage error naming the option ("--sd"). */
double bp_opt_double_or_die(const char *opt, const char *arg, double lo,
                            double hi);
long bp_opt_long_or_die(const char *opt, const char *arg, long lo, long hi);
/* One of a fixed set of words: names is NULL-terminated; the index of the
 * name arg equals, or the usage error "OPT: unknown 'ARG' (a, b or c)". */
int bp_opt_choice_or_die(const char *opt, const char *arg,
                         const char *const *names);
/* A seed: a decimal integer from 0 to 2^64 - 1. */
uint64_t bp_opt_seed_or_die(const char *opt, const char *arg);
/* An axis mapping (axes.h: "X,Z,-Y"), or the usage error that says why
 * not (malformed, or a mirror image). */
void bp_opt_axes_or_die(const char *opt, const char *arg, struct bp_axes *a);
/* Marker weights "NAME=W,...": the names into *names (initialised here),
 * their weights into *w (malloc'd, names->n of them); a W that is not a
 * finite number >= 0, or an item without NAME, is the usage error "OPT:
 * 'ITEM' is not NAME=W with W >= 0", a NAME given twice the usage error
 * "OPT names 'NAME' twice". */
void bp_opt_weights_or_die(const char *opt, const char *arg,
                           struct bp_strv *names, double **w);
/* The same check alone, at option time (the weights kept for later). */
void bp_opt_weights_check_or_die(const char *opt, const char *arg);
/* The seed of a run without --seed: bp_seed_auto(), told on standard
 * error ("no --seed given: using --seed N", unless -q) so that the run
 * can be repeated. */
uint64_t bp_cli_seed_auto(void);

/* ---- core calls that end the program on failure (die.c) -------------- */

/* Out of memory: "PROG: out of memory", exit 1. */
BP_NORETURN void bp_fatal_nomem(void);
/* Check a status of a call that can only run out of memory. */
void bp_nomem_or_die(int status);

struct bp_reader *bp_reader_open_or_die(const char *path, unsigned flags);
/* Print the reader's last error ("PROG: FILE:LINE: message"), exit 1. */
BP_NORETURN void bp_reader_die(const struct bp_reader *r);
/* The first table of the stream: its end (an empty stream) is "no table in
 * the stream". */
void bp_reader_next_table_or_die(struct bp_reader *r);
/* Table index of the stream (opt names the option that asked for it): too
 * few tables is "FILE: OPT INDEX: the stream has only N tables (0 to
 * N-1)". */
void bp_reader_goto_table_or_die(struct bp_reader *r, size_t index,
                                 const char *opt);
/* The end of a program's loop over tables: 1 when the next table is
 * ready, 0 at the stream's clean end; an error is fatal, and so is a
 * second table when trials is not 0 ("--trials needs an input of a
 * single table": the table is read again for every trial). */
int bp_reader_another_table_or_die(struct bp_reader *r, long trials);
/* Before a program writes several trials of its input's one table (opt:
 * "--trials"): read the table through, its numbers not parsed, check that
 * the stream ends after it ("OPT needs an input of a single table",
 * located at the next table), and rewind to its first row.  r must be
 * rewindable and at the start of its first table's rows. */
void bp_reader_single_table_or_die(struct bp_reader *r, const char *opt);
/* bp_reader_rewind_table(), a failure being fatal. */
void bp_reader_rewind_or_die(struct bp_reader *r);
/* bp_reader_row(): 1 for a row, 0 at the end of the table. */
int bp_reader_row_or_die(struct bp_reader *r);
/* bp_reader_find(), a missing column being the located error "required
 * column 'NAME' missing from the 'KIND' stream". */
size_t bp_reader_require_or_die(const struct bp_reader *r, const char *name);
void bp_reader_expect_kind_or_die(struct bp_reader *r, const char *kind);
long bp_reader_trial_or_die(struct bp_reader *r, long first);
/* The side of the current table's '# side:' (BP_RIGHT, BP_LEFT), or def
 * without one; any other value is fatal, located at its line. */
int bp_reader_side_or_die(const struct bp_reader *r, int def);
/* The current table's '# KEY:' as a finite number, or def when it is
 * absent or not one. */
double bp_reader_meta_number(const struct bp_reader *r, const char *key,
                             double def);
/* Append the header's point names to names (bp_reader_points()); returns
 * names->n. */
size_t bp_reader_points_or_die(const struct bp_reader *r,
                               struct bp_strv *names);

/*
 * A writer whose failures end the program at once ("PROG: write error:
 * ...", exit 1) and which bp_writer_abandon() finishes if the program
 * exits while it is open (a failure elsewhere, bp_fatal, exit).  Its file
 * is noted as an output (files.c, below): one that is an input or another
 * output is refused, and left as it was.
 */
struct bp_writer *bp_writer_open_or_die(const char *path);
/* Close a writer of bp_writer_open_or_die(): a write error is fatal. */
void bp_writer_close_or_die(struct bp_writer *w);

/* ---- a filter's loop over its tables (filter.c) --------------------- */

/* A program that reads a stream and writes one, a table at a time:
 *   bp_filter_open_or_die(&f, argc, argv, c.input, flags, c.output);
 *   while (bp_filter_table_or_die(&f))
 *           process_table(&c, f.r, f.w, f.prov);
 *   bp_filter_close_or_die(&f); */
struct bp_filter {
	struct bp_reader *r;
	struct bp_writer *w;
	char *prov;   /* the provenance (bp_cli_provenance_or_die()) */
	int first;    /* 1 while at the input's first table */
	int started;
};
/* The provenance, then the input (flags as bp_reader_open()) and the
 * output opened, a failure fatal. */
void bp_filter_open_or_die(struct bp_filter *f, int argc, char **argv,
                           const char *input, unsigned flags,
                           const char *output);
/* 1 when the input's next table is ready (the first call: its first, an
 * input without one fatal), 0 at its clean end; an error is fatal. */
int bp_filter_table_or_die(struct bp_filter *f);
/* Close the input, free the provenance, close the output (a write error
 * fatal). */
void bp_filter_close_or_die(struct bp_filter *f);

/* ---- the files a program uses (files.c) ----------------------------- */

/*
 * Every file a program reads or writes is noted by device and inode, in
 * whatever order the program opens them, and what would lose or mix data
 * is fatal ("PROG: NAME: what is wrong (as OTHER)", exit 1) before
 * anything is written or truncated:
 *   - an output that is an input (a regular file or a FIFO: "-o m.tsv
 *     m.tsv", "-o ./m.tsv m.tsv", "> m.tsv" for the input m.tsv);
 *   - two outputs that are one file (a regular file, FIFO or socket: -p
 *     and -o);
 *   - standard input named as two inputs, or one pipe named twice.
 * Inputs may otherwise repeat (errstats -r k.tsv k.tsv), and terminals,
 * /dev/null and the like may be both.  bp_reader_open_or_die() and
 * bp_writer_open_or_die() note their files themselves.
 */

/* Note path (NULL or "-": standard input) as an input, before it is
 * opened: for the inputs that a program opens otherwise (a TRC or C3D
 * file, a data file that a core loader reads).  A path that does not exist
 * is not noted (opening it fails). */
void bp_input_note_or_die(const char *path);

/* A stdio stream for an output that is not a bonepose stream (a TRC file,
 * an OpenSim storage, a text table): path NULL or "-" is standard output;
 * a file is created or truncated once it is known to clash with nothing.
 * Close it with bp_output_close_or_die(), which reports a write error (one
 * message, exit 1). */
FILE *bp_output_open_or_die(const char *path);
void bp_output_close_or_die(FILE *f);
/* Refuse now what bp_output_open_or_die(path) would refuse (an output
 * that is an input or another output, a directory), neither creating nor
 * opening it:
 * for a program that makes its output before it opens it (bpplot runs
 * gnuplot first, so that a failure leaves the file as it was). */
void bp_output_check_or_die(const char *path);

/* For bp_writer_open_or_die() and bp_writer_close_or_die(): note the
 * stream writer w of path as an output (a clash discards w, leaving the
 * file as it was, and is fatal); forget w when it is closed. */
void bp_output_note_writer_or_die(const char *path, struct bp_writer *w);
void bp_output_closed(const struct bp_writer *w);
/* ---- points and columns an option chooses (select.c) ----------------- */

/*
 * Append to names the points of r's current table that list selects
 * (comma-separated names and glob patterns), or, list NULL, every point
 * not named in its '# landmarks:' metadata; returns names->n.  A plain
 * name that is not a point is the fatal error "FILE:LINE: point 'NAME'
 * (from OPT) is not in the stream"; a malformed list a usage error.
 */
size_t bp_select_points_or_die(const struct bp_reader *r, const char *list,
                               const char *opt, struct bp_strv *names);
/*
 * The indices of the columns of r's current table that list selects
 * (names and globs, never 'frame' or 'time'), in header order, into cols
 * (room for every column); returns their number.  A plain name that is no
 * column is fatal ("column 'NAME' (from OPT) is not in the stream").
 */
size_t bp_select_columns_or_die(const struct bp_reader *r, const char *list,
                                const char *opt, size_t *cols);

/* ---- the time column of a table held whole (timecol.c) -------------- */

/* Every time of a table read whole (time[0], time[stride], ..., n rows
 * that follow r's header line) finite and increasing, else the fatal
 * error at its row "the time is NaN: WHY" or "the time column does not
 * increase: WHY" (why: "cycles are cut in time"). */
void bp_time_increasing_or_die(const struct bp_reader *r, const double *time,
                               size_t n, size_t stride, const char *why);
/* The time column against the rate that the table is taken at:
 * bp_table_check_time() (table.h), or with k bp_table_time_grid() (rows
 * may be missing; k, n values, receives each row's sample).  A failure
 * is fatal at its row, or, when the rate is at fault, at what gave the
 * rate: the option opt ("--rate 50 Hz disagrees ..."; opt NULL: none),
 * else the '# rate:' line ("'# rate: 50' disagrees ..."), else the
 * header ("the rate 50 Hz disagrees ..."). */
void bp_time_check_or_die(const struct bp_reader *r, const double *time,
                          size_t n, size_t stride, double rate,
                          const char *opt, double *k);

/* ---- events named in messages (eventmsg.c) -------------------------- */

struct bp_events;
/* The kinds of events of e with their counts, in the order of
 * bp_events_sort(): "left.foot-strike (4), general.rhs (3)", or "no
 * events"; malloc'd.  For the messages that say a kind is missing. */
char *bp_events_present_or_die(const struct bp_events *e);

/* ---- the importers' options (import.c: c3dtobp, trctobp) ------------ */

struct bp_import {
	/* options */
	struct bp_axes axes;      /* file axes to bonepose axes */
	const char *axes_spec;    /* as given ("X,Y,Z" by default) */
	struct bp_rename ren;     /* --rename */
	struct bp_rename alias;   /* --alias */
	const char *points;       /* --points, or NULL for all */
	const char *landmarks;    /* --landmarks, or NULL */
	const char *output;       /* --output, or NULL for stdout */
	const char *input;        /* the operand, or NULL */
	int keep_zeros;           /* --keep-zeros: an exact 0 0 0 is a value */
	int model_outputs;        /* --model-outputs (BP_IMPORT_C3D only) */
	struct bp_strv event_map; /* the --event-map values, in order
	                             (BP_IMPORT_C3D only) */
	int what;                 /* BP_IMPORT_POINTS, or --analog or
	                             --forces (BP_IMPORT_C3D only) */
	int point_rate;           /* --forces-rate point */
	double cop_min;           /* --cop-min, N [10] */
	/* the points written, after bp_import_select_or_die() */
	size_t npick;             /* how many */
	size_t *pick;             /* their index among the file's labels */
	const char **pnames;      /* their names in the stream */
	unsigned char *praw;      /* 1: a model output, written as raw_scale
	                             times the file's value, file axes */
	double raw_scale;         /* file units per value given to the rows
	                             (c3dtobp: 1 / mm per file unit) */
	struct bp_strv cols;      /* frame, time, NAME.x, NAME.y, NAME.z, ... */
	/* the rows, kept until the end (the metadata counts the zeros) */
	FILE *spool;              /* binary rows of 2 + 3 npick doubles */
	unsigned long nrows;      /* rows spooled */
	unsigned long nzeros;     /* 0 0 0 triplets read as missing */
	unsigned long *zeros;     /* of them, per point written (npick) */
	double *row;              /* one row's values */
};

/* bp_import_args_or_exit() flags: the C3D importer's own options. */
#define BP_IMPORT_C3D 1u
/* What c3dtobp writes: the points, the analog channels or the force
 * platforms' reactions. */
#define BP_IMPORT_POINTS 0
#define BP_IMPORT_ANALOG 1
#define BP_IMPORT_FORCES 2

/* A label's kind for bp_import_select_or_die(): a marker (0), a model
 * output left out (1), a model output kept, in its own units (2). */
#define BP_IMPORT_MARKER 0
#define BP_IMPORT_SKIP 1
#define BP_IMPORT_RAW 2

/* The common options' lines of every program's --help, defined once
 * (bp_cli_common_option_or_exit() handles them).  The option column is 24
 * characters wide; PAD (a string of spaces, "" as a rule) widens it for a
 * program whose other options are longer.  WHAT: what -q silences
 * ("warnings", "warnings or notes", ...). */
#define BP_HELP_OUTPUT(pad) \
	"  -o, --output=FILE     " pad "write to FILE instead of standard output\n"
#define BP_HELP_QUIET(pad, what) \
	"  -q, --quiet           " pad "no " what " on standard error\n"
#define BP_HELP_END(pad) \
	"  -h, --help            " pad "this help, then exit\n" \
	"  -V, --version         " pad "version, then exit\n"

/* The options of bp_import_args_or_exit(), for the importers' --help. */
#define BP_IMPORT_OPTIONS_HELP \
	"  -a, --axes=MAP        the file's axes that become bonepose x, y, z, for\n" \
	"                        example X,Z,-Y for a Z-up laboratory [X,Y,Z]\n" \
	"  -r, --rename=LIST     rename points: OLD=NEW,... (R_HJC=FH,R.Knee=LE)\n" \
	"  -A, --alias=LIST      also write point OLD under the name NEW: OLD=NEW,...\n" \
	"                        (R.Knee=LC: one marker as two landmarks)\n" \
	"  -p, --points=LIST     write only these points (names or globs, after\n" \
	"                        renaming) [all]\n" \
	"  -l, --landmarks=LIST  declare these points anatomical landmarks\n" \
	"                        ('# landmarks:' metadata) [none]\n" \
	"  -z, --keep-zeros      keep a coordinate triplet of exactly 0 0 0 (by\n" \
	"                        default a gap: written as NaN, and counted)\n" \
	BP_HELP_OUTPUT("") \
	BP_HELP_QUIET("", "warnings") \
	BP_HELP_END("") \
	"\n" \
	"Bonepose axes: X anterior, Y up, Z to the subject's right.\n"

/*
 * Parse the importer options of argv (getopt_long; "-h" calls usage,
 * which must exit).  need_file: an operand is required; what names the
 * file kind in the message ("no C3D FILE given").  flags: BP_IMPORT_C3D
 * also accepts --model-outputs and --event-map.  The file (or standard
 * input) is noted as the input (bp_input_note_or_die()).
 */
void bp_import_args_or_exit(struct bp_import *c, int argc, char **argv,
                            void (*usage)(void), int need_file,
                            const char *what, unsigned flags);

/* Choose and name the points from the file's labels: renames, aliases,
 * the --points selection; kind (NULL: every label a marker) gives each
 * label's BP_IMPORT_MARKER, _SKIP or _RAW.  Names that clash, --rename,
 * --alias, --points or --landmarks names absent from the file, and no
 * point left to write are fatal errors naming fname. */
void bp_import_select_or_die(struct bp_import *c, const char *fname,
                             char *const *labels, size_t nlabels,
                             const unsigned char *kind);

/* The metadata every importer writes first: source, rate, landmarks,
 * axes. */
void bp_import_meta_or_die(const struct bp_import *c, struct bp_meta *m,
                    const char *fname, double rate);

/* Keep one frame: frame, time, then the chosen points of xyz (three
 * values per file label, file axes and mm) in bonepose axes; a marker's
 * triplet of exactly 0 0 0 becomes NaN unless --keep-zeros (counted in
 * nzeros).  The rows are held in a temporary file until
 * bp_import_write_or_die(). */
void bp_import_row_or_die(struct bp_import *c, double frame, double time,
                          const double *xyz);

/* Write the stream: the metadata m (with a 'zero-triplets' line when any
 * triplet became NaN, and a warning saying how many and naming the
 * points), the header and every row kept, to c->output. */
void bp_import_write_or_die(struct bp_import *c, struct bp_meta *m);
/* A file that fails part way (a bad or cut row): the complete rows read
 * before it are written as bp_import_write_or_die() writes them, but not
 * the table's end: the stream then ends with the line that marks it
 * incomplete (bp_writer_abandon(); bonepose(7), FAULTS), "PROG: msg" is
 * printed and the program exits with BP_EXIT_FAILURE.  Before any row,
 * nothing is written. */
BP_NORETURN void bp_import_flush_and_die(struct bp_import *c,
                                         struct bp_meta *m, const char *msg);

void bp_import_free(struct bp_import *c);

/* ---- the static (reference) trial (static.c) ------------------------ */

struct bp_static {
	const char *path;
	size_t n;             /* points */
	struct bp_strv names; /* their names */
	double *xyz;          /* n x 3, the mean over the static's rows (NaN
	                         for a point never seen) */
	struct bp_meta meta;  /* the static's metadata */
};

/* Read the first table of a markers stream as the static: each point's
 * mean over the rows; a warning names the point that moves most if it
 * moves more than 5 mm RMS (not a static trial). */
void bp_static_read_or_die(struct bp_static *s, const char *path);
/* The static position of point name, or the fatal error "WHAT 'NAME'
 * missing from the static" (or "has no finite position"). */
const double *bp_static_point_or_die(const struct bp_static *s,
                                     const char *name, const char *what);
void bp_static_free(struct bp_static *s);

/* ---- clusters and landmarks (cluster.c) ----------------------------- */

/*
 * The one reading of a cluster and of a segment's landmarks
 * (bonepose(7), CLUSTERS AND LANDMARKS).  Metadata is looked up in r's
 * current table, else in the static s (NULL: none).
 *
 * bp_cluster_or_die() appends to out the markers that list names and
 * returns out->n: comma-separated point names and glob patterns, matched
 * against the points of r's table in its header's order (a point once),
 * or one plain name of a metadata list, '# cluster.NAME:' else
 * '# segment.NAME:', whose words are then the list.  opt names the
 * option in usage errors ("--cluster: invalid list"), what the markers
 * in the others ("WHAT marker 'X' is not in the stream (from FROM)").
 * from NULL: the list is the user's (opt's), and from is "OPT LIST"; a
 * pattern that matches no point is then an error too ("WHAT pattern 'P'
 * matches no point of the stream").  from given: a program's default,
 * whose patterns may match nothing.  A name that is no point is always
 * fatal, located at the table's header.
 */
size_t bp_cluster_or_die(const struct bp_reader *r, const struct bp_static *s,
                         const char *list, const char *opt, const char *what,
                         const char *from, struct bp_strv *out);
/*
 * bp_landmarks_or_die() appends to out the landmarks of segment SEG and
 * returns out->n: list (opt's) when not NULL, its names as given (a
 * landmark need not be a point of the stream) and its patterns matched
 * against the static's points; else the points of '# segment.SEG:' (def,
 * the segment's usual landmarks, when the metadata has no such line;
 * may be NULL) that '# landmarks:' names, or all of them when the
 * metadata names no landmarks.
 */
size_t bp_landmarks_or_die(const struct bp_reader *r, const struct bp_static *s,
                           const char *segment, const char *list,
                           const char *opt, const char *def,
                           struct bp_strv *out);

/* ---- shipped data and model files (data.c) --------------------------- */

/* The path of a shipped data file, malloc'd, as bp_datafile_find()
 * (datafile.h) finds it; not found is a fatal error with its message. */
char *bp_datafile_or_die(const char *name);

/* A point or direction X,Y,Z (three finite numbers, commas between), or
 * the usage error naming the option. */
void bp_opt_vec3_or_die(const char *opt, const char *arg, double v[3]);

struct bp_fbl_params;
/* Read a one-row 'fblparams' table (fblgen(1) --params) into p, over the
 * values it has already: a missing value, an unknown parameter or more
 * than one row is a located fatal error. */
void bp_fbl_params_read_or_die(struct bp_fbl_params *p, const char *path);

#endif
