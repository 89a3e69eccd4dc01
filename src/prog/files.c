/*
 * files.c - the files a program reads and writes, told apart by device and
 * inode (program-support tier: see bpprog.h).  Every input a program opens
 * through this tier (bp_reader_open_or_die(), bp_input_note_or_die()) and
 * every output (bp_writer_open_or_die(), bp_output_open_or_die()) is
 * noted, so that whichever order they come in, an output that is one of
 * the inputs ("gskin -o m.tsv m.tsv", or "-o ./m.tsv" for "m.tsv"), two
 * outputs that are one file (-p and -o), or standard input named twice
 * are refused before anything is written or truncated.  Names are
 * compared by what they name, never as strings.
 */
#include "bpprog.h"
#include "bonepose/error.h"
#include "bonepose/stream.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

struct used {
	int known;               /* dev, ino and mode hold (fstat or stat) */
	dev_t dev;
	ino_t ino;
	mode_t mode;
	int output;              /* 1: written, 0: read */
	int std;                 /* standard input or output */
	char *name;              /* as in messages: PATH, <stdin>, <stdout> */
	struct bp_writer *w;     /* the stream writer writing it, or NULL */
};

static struct used *used;
static size_t nused, capused;

/* Which clash, if any, a new file (input or output) makes with u: NULL,
 * or the end of the message. */
static const char *clash(const struct used *u, const struct stat *st,
                         int known, int output, int std)
{
	int same = known && u->known && u->dev == st->st_dev &&
	           u->ino == st->st_ino;
	mode_t m = st->st_mode;
	if (!output && !u->output) {
		/* Two readers of one standard input, or of one pipe, would
		 * each get part of it. */
		if (std && u->std)
			return "standard input is named as two inputs, and it "
			       "can be read only once";
		if (same && (S_ISFIFO(m) || S_ISSOCK(m)))
			return "a pipe named as two inputs can be read only once";
		return NULL;
	}
	if (!same)
		return NULL;
	if (output && u->output)
		return S_ISREG(m) || S_ISFIFO(m) || S_ISSOCK(m)
		       ? "two outputs name one file, and their streams "
		         "would mix" : NULL;
	/* An input and an output: a regular file would be overwritten
	 * before (or while) it is read; a FIFO would feed the program its
	 * own output.  (A terminal or a socket is read and written by
	 * design.) */
	if (S_ISREG(m) || S_ISFIFO(m))
		return output ? "the output file is an input, and writing it "
		                "would destroy it before it is read"
		              : "the input file is an output, and writing it "
		                "would destroy it before it is read";
	return NULL;
}

/* Refuse a clash: "NEW: the output file is an input (OTHER), ...".  A
 * stream writer that has not written yet is given up first, so that the
 * file is left as it was. */
static void clash_die(struct used *u, const char *name, const char *why)
{
	char other[BP_ERROR_MAX / 2];
	if (strcmp(u->name, name) != 0)
		snprintf(other, sizeof other, " (as %s)", u->name);
	else
		other[0] = '\0';
	if (u->w) {
		struct bp_writer *w = u->w;
		u->w = NULL;
		bp_writer_discard(w);
	}
	bp_fatal("%s: %s%s", name, why, other);
}

/* At exit, each stream writer still open is abandoned: its complete lines
 * are written, then the line that marks the stream incomplete. */
static void writers_at_exit(void)
{
	size_t i;
	for (i = 0; i < nused; i++)
		if (used[i].w)
			bp_writer_abandon(used[i].w);
}

/* Note a file (path, or the standard stream when std): refuse what
 * clashes with the files noted before; w is its writer, if any. */
static void note_or_die(const char *name, const struct stat *st, int known,
                        int output, int std, struct bp_writer *w)
{
	size_t i;
	struct used *u;
	for (i = 0; i < nused; i++) {
		const char *why = clash(&used[i], st, known, output, std);
		if (why) {
			if (w)
				bp_writer_discard(w);
			clash_die(&used[i], name, why);
		}
	}
	if (nused == capused) {
		size_t cap = capused ? 2 * capused : 8;
		struct used *nu = realloc(used, cap * sizeof *nu);
		if (!nu)
			bp_fatal_nomem();
		used = nu;
		capused = cap;
	}
	u = &used[nused];
	memset(u, 0, sizeof *u);
	u->name = strdup(name);
	if (!u->name)
		bp_fatal_nomem();
	u->known = known;
	if (known) {
		u->dev = st->st_dev;
		u->ino = st->st_ino;
		u->mode = st->st_mode;
	}
	u->output = output;
	u->std = std;
	u->w = w;
	nused++;
	if (w) {
		static int registered;
		if (!registered) {
			registered = 1;
			atexit(writers_at_exit);
		}
	}
}

static int is_std(const char *path)
{
	return !path || strcmp(path, "-") == 0;
}

void bp_input_note_or_die(const char *path)
{
	struct stat st;
	int std = is_std(path);
	int known = std ? fstat(STDIN_FILENO, &st) == 0 : stat(path, &st) == 0;
	if (!std && !known)
		return;   /* opening it will fail, with the reason */
	note_or_die(std ? "<stdin>" : path, &st, known, 0, std, NULL);
}

void bp_output_note_writer_or_die(const char *path, struct bp_writer *w)
{
	struct stat st;
	int known = fstat(bp_writer_fileno(w), &st) == 0;
	note_or_die(is_std(path) ? "<stdout>" : path, &st, known, 1,
	            is_std(path), w);
}

void bp_output_closed(const struct bp_writer *w)
{
	size_t i;
	for (i = 0; i < nused; i++)
		if (used[i].w == w)
			used[i].w = NULL;
}

void bp_output_check_or_die(const char *path)
{
	struct stat st;
	size_t i;
	int std = is_std(path);
	if (!(std ? fstat(STDOUT_FILENO, &st) == 0 : stat(path, &st) == 0))
		return;   /* a new file, or one that opening will refuse */
	if (!std && S_ISDIR(st.st_mode))
		bp_fatal("%s: %s", path, strerror(EISDIR));
	for (i = 0; i < nused; i++) {
		const char *why = clash(&used[i], &st, 1, 1, std);
		if (why)
			clash_die(&used[i], std ? "<stdout>" : path, why);
	}
}

FILE *bp_output_open_or_die(const char *path)
{
	struct stat st;
	FILE *f;
	size_t i;
	int fd, known;
	if (is_std(path)) {
		known = fstat(STDOUT_FILENO, &st) == 0;
		note_or_die("<stdout>", &st, known, 1, 1, NULL);
		return stdout;
	}
	/* Opened without truncating, so that a clash leaves the file as it
	 * was. */
	fd = open(path, O_WRONLY | O_CREAT, 0666);
	if (fd < 0)
		bp_fatal("%s: %s", path, strerror(errno));
	known = fstat(fd, &st) == 0;
	for (i = 0; i < nused; i++) {
		const char *why = clash(&used[i], &st, known, 1, 0);
		if (why) {
			close(fd);
			clash_die(&used[i], path, why);
		}
	}
	if ((!known || S_ISREG(st.st_mode)) && ftruncate(fd, 0) != 0)
		bp_fatal("%s: %s", path, strerror(errno));
	f = fdopen(fd, "w");
	if (!f)
		bp_fatal("%s: %s", path, strerror(errno));
	note_or_die(path, &st, known, 1, 0, NULL);
	return f;
}

void bp_output_close_or_die(FILE *f)
{
	int bad;
	if (f == stdout) {
		/* Closed once here, so that the check at exit does not report
		 * the same failure again. */
		if (bp_cli_close_stdout() != BP_OK)
			bp_fatal("write error%s%s", errno ? ": " : "",
			         errno ? strerror(errno) : "");
		return;
	}
	errno = 0;
	bad = fflush(f) != 0 || ferror(f);
	if (fclose(f) != 0)
		bad = 1;
	if (bad)
		bp_fatal("write error%s%s", errno ? ": " : "",
		         errno ? strerror(errno) : "");
}
