/*
 * trc.c - the TRC reader and writer of trc.h.  The reader holds one line
 * (getline) and splits it in place; the writer prints numbers with
 * bp_num_format(), so that a written file reads back to the same values.
 */
#include "bonepose/error.h"
#include "bonepose/num.h"
#include "bonepose/trc.h"
#include "bonepose/strv.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

struct bp_trc_reader {
	FILE *f;
	int own;
	char *line;
	size_t cap;
	long lineno;
	int nonl;            /* the line read last had no end of line: the
	                        file's last, and maybe cut short */
	char **fld;          /* fields of the line split last */
	size_t nfld, fcap;
	struct bp_trc_header h;
	char *name;          /* the file's name in messages */
	struct bp_error err; /* the last failure of bp_trc_read_row() */
};

/* Turn an internal message "LINE: what" ("0: what" before the first line)
 * into the located form of error.h. */
static int locate(struct bp_error *e, int st, const char *name,
                  const char *msg)
{
	char *end;
	long line = strtol(msg, &end, 10);
	if (end != msg && end[0] == ':' && end[1] == ' ')
		return bp_error_at(e, st, name, line, "%s", end + 2);
	return bp_error_at(e, st, name, 0, "%s", msg);
}

static void say(char *msg, size_t n, const char *fmt, ...) BP_PRINTF(3, 4);
static void say(char *msg, size_t n, const char *fmt, ...)
{
	va_list ap;
	if (!msg || !n)
		return;
	va_start(ap, fmt);
	vsnprintf(msg, n, fmt, ap);
	va_end(ap);
}

static int ieq(const char *a, const char *b)
{
	for (; *a && *b; a++, b++)
		if (tolower((unsigned char)*a) != tolower((unsigned char)*b))
			return 0;
	return *a == *b;
}

double bp_trc_unit_mm(const char *u)
{
	if (ieq(u, "mm"))
		return 1;
	if (ieq(u, "cm"))
		return 10;
	if (ieq(u, "m"))
		return 1000;
	return 0;
}

/* Read the next line into t->line without its end of line; 0 at EOF. */
static int next_line(struct bp_trc_reader *t, int *err)
{
	ssize_t n;
	*err = 0;
	errno = 0;
	n = getline(&t->line, &t->cap, t->f);
	if (n < 0) {
		if (ferror(t->f))
			*err = 1;
		return 0;
	}
	t->lineno++;
	if ((size_t)n != strlen(t->line)) {
		*err = 2;        /* a NUL byte: not a text file */
		return 0;
	}
	t->nonl = n == 0 || (t->line[n - 1] != '\n' && t->line[n - 1] != '\r');
	while (n > 0 && (t->line[n - 1] == '\n' || t->line[n - 1] == '\r'))
		t->line[--n] = '\0';
	return 1;
}

/* Split t->line at TABs (sep_ws: at runs of blanks and TABs, dropping
 * empty fields). */
static int split(struct bp_trc_reader *t, int sep_ws)
{
	char *s = t->line;
	t->nfld = 0;
	for (;;) {
		char *e;
		if (sep_ws) {
			while (*s == ' ' || *s == '\t')
				s++;
			if (!*s)
				break;
		}
		if (t->nfld == t->fcap) {
			size_t nc = t->fcap ? 2 * t->fcap : 64;
			char **nf = realloc(t->fld, nc * sizeof *nf);
			if (!nf)
				return BP_ENOMEM;
			t->fld = nf;
			t->fcap = nc;
		}
		t->fld[t->nfld++] = s;
		e = sep_ws ? s + strcspn(s, " \t") : strchr(s, '\t');
		if (!e || !*e) {
			break;
		}
		*e = '\0';
		s = e + 1;
	}
	return BP_OK;
}

static char *trim(char *s)
{
	size_t n;
	while (*s == ' ')
		s++;
	n = strlen(s);
	while (n > 0 && s[n - 1] == ' ')
		s[--n] = '\0';
	return s;
}

static char *dup_str(const char *s)
{
	size_t n = strlen(s) + 1;
	char *d = malloc(n);
	if (d)
		memcpy(d, s, n);
	return d;
}

static int get_line_or(struct bp_trc_reader *t, const char *what, char *msg,
                       size_t msgsize)
{
	int err;
	if (next_line(t, &err))
		return BP_OK;
	if (err == 2)
		say(msg, msgsize, "%ld: NUL byte: not a text file", t->lineno);
	else if (err)
		say(msg, msgsize, "%ld: read error (%s)", t->lineno,
		    strerror(errno));
	else
		say(msg, msgsize, "%ld: file ends before %s", t->lineno + 1,
		    what);
	return err ? BP_EIO : BP_ETRUNC;
}

static int parse_num(const char *s, double *v)
{
	return bp_num_parse(s, strlen(s), v);
}

/* Line 1, "PathFileType 4 (X/Y/Z) FILE": h->file. */
static int path_line(struct bp_trc_reader *t, char *msg, size_t msgsize)
{
	struct bp_trc_header *h = &t->h;
	int st;
	if ((st = get_line_or(t, "the PathFileType line", msg, msgsize)))
		return st;
	if (strchr(t->line, '\r')) {
		say(msg, msgsize, "1: the lines end in a carriage return only "
		    "(CR, old Mac OS line ends): convert them to LF, for "
		    "example with tr '\\r' '\\n'");
		return BP_EPARSE;
	}
	if (strncmp(t->line, "\xEF\xBB\xBFPathFileType", 15) == 0) {
		say(msg, msgsize, "1: a UTF-8 byte-order mark (bytes EF BB BF) "
		    "before 'PathFileType': save the file without it");
		return BP_EPARSE;
	}
	if (strncmp(t->line, "PathFileType", 12) != 0) {
		say(msg, msgsize, "1: not a TRC file (no 'PathFileType' line)");
		return BP_EPARSE;
	}
	{
		/* The file name follows "(X/Y/Z)" after a TAB or blanks. */
		char *s = strstr(t->line, "(X/Y/Z)");
		s = s ? s + 7 : t->line + strlen(t->line);
		while (*s == ' ' || *s == '\t')
			s++;
		h->file = dup_str(s);
	}
	return h->file ? BP_OK : BP_ENOMEM;
}

/* The values of lines 2 (the keys) and 3 (their values) that the reader
 * takes; NaN (and have_units 0) for a key absent. */
struct trc_keys {
	double rate, cam, orate, nf, nm, ostart, onf;
	int have_units;
};

static int header_keys(struct bp_trc_reader *t, struct trc_keys *k,
                       char *msg, size_t msgsize)
{
	struct bp_trc_header *h = &t->h;
	char *keys[16];
	size_t nkeys, i;
	int st;
	k->rate = k->cam = k->orate = k->nf = k->nm = k->ostart = k->onf = NAN;
	k->have_units = 0;
	if ((st = get_line_or(t, "the header keys", msg, msgsize)))
		return st;
	if ((st = split(t, 1)))
		return st;
	nkeys = t->nfld < 16 ? t->nfld : 16;
	{
		/* Keep the keys: the next line reuses the buffer. */
		static const size_t KLEN = 32;
		char *kb = malloc(16 * KLEN);
		if (!kb)
			return BP_ENOMEM;
		for (i = 0; i < nkeys; i++) {
			keys[i] = kb + i * KLEN;
			snprintf(keys[i], KLEN, "%s", t->fld[i]);
		}
		if ((st = get_line_or(t, "the header values", msg, msgsize))) {
			free(kb);
			return st;
		}
		if ((st = split(t, 1))) {
			free(kb);
			return st;
		}
		if (t->nfld != nkeys) {
			say(msg, msgsize, "3: %zu header values for %zu keys on "
			    "line 2", t->nfld, nkeys);
			free(kb);
			return BP_EPARSE;
		}
		for (i = 0; i < nkeys; i++) {
			double v = NAN;
			const char *val = t->fld[i];
			if (ieq(keys[i], "Units")) {
				snprintf(h->units, sizeof h->units, "%s", val);
				k->have_units = 1;
				continue;
			}
			if (parse_num(val, &v) != BP_OK || !isfinite(v)) {
				say(msg, msgsize, "3: value '%.40s' of %s is not "
				    "a number", val, keys[i]);
				free(kb);
				return BP_EPARSE;
			}
			if (ieq(keys[i], "DataRate"))
				k->rate = v;
			else if (ieq(keys[i], "CameraRate"))
				k->cam = v;
			else if (ieq(keys[i], "NumFrames"))
				k->nf = v;
			else if (ieq(keys[i], "NumMarkers"))
				k->nm = v;
			else if (ieq(keys[i], "OrigDataRate"))
				k->orate = v;
			else if (ieq(keys[i], "OrigDataStartFrame"))
				k->ostart = v;
			else if (ieq(keys[i], "OrigNumFrames"))
				k->onf = v;
		}
		free(kb);
	}
	return BP_OK;
}

/* Line 4: Frame#, Time, then the nm names (each followed by two empty
 * fields), into h->names. */
static int marker_names(struct bp_trc_reader *t, double nm, char *msg,
                        size_t msgsize)
{
	struct bp_trc_header *h = &t->h;
	size_t i;
	int st;
	if ((st = get_line_or(t, "the marker names", msg, msgsize)))
		return st;
	if ((st = split(t, 0)))
		return st;
	if (t->nfld < 2 || !ieq(trim(t->fld[0]), "Frame#") ||
	    !ieq(trim(t->fld[1]), "Time")) {
		say(msg, msgsize, "4: expected 'Frame#<TAB>Time<TAB>names'");
		return BP_EPARSE;
	}
	h->names = calloc((size_t)nm + 1, sizeof *h->names);
	if (!h->names)
		return BP_ENOMEM;
	for (i = 2; i < t->nfld; i++) {
		char *nmv = trim(t->fld[i]), *s;
		if (!*nmv)
			continue;
		if (h->nmarkers == (size_t)nm) {
			say(msg, msgsize, "4: more marker names than NumMarkers "
			    "(%zu)", (size_t)nm);
			return BP_EPARSE;
		}
		for (s = nmv; *s; s++)
			if ((unsigned char)*s <= ' ' || *s == 127)
				*s = '_';
		h->names[h->nmarkers] = dup_str(nmv);
		if (!h->names[h->nmarkers])
			return BP_ENOMEM;
		h->nmarkers++;
	}
	if (h->nmarkers != (size_t)nm) {
		say(msg, msgsize, "4: %zu marker names but NumMarkers is %zu",
		    h->nmarkers, (size_t)nm);
		return BP_EPARSE;
	}
	{
		const char *d = bp_names_dup((const char *const *)h->names,
		                             h->nmarkers, &st);
		if (st != BP_OK)
			return st;
		if (d) {
			say(msg, msgsize, "4: marker name '%s' repeated", d);
			return BP_EPARSE;
		}
	}
	return BP_OK;
}

static int read_header(struct bp_trc_reader *t, char *msg, size_t msgsize)
{
	struct bp_trc_header *h = &t->h;
	struct trc_keys k;
	int st;

	if ((st = path_line(t, msg, msgsize)) ||
	    (st = header_keys(t, &k, msg, msgsize)))
		return st;
	if (!(k.rate > 0)) {
		say(msg, msgsize, "3: DataRate missing or not positive");
		return BP_EPARSE;
	}
	if (!(k.nm >= 0 && k.nm <= 1e6 && k.nm == floor(k.nm))) {
		say(msg, msgsize, "3: NumMarkers missing or not a count");
		return BP_EPARSE;
	}
	if (!(k.nf >= 0 && k.nf < 1e12 && k.nf == floor(k.nf))) {
		say(msg, msgsize, "3: NumFrames missing or not a count");
		return BP_EPARSE;
	}
	if (!k.have_units) {
		say(msg, msgsize, "3: Units missing");
		return BP_EPARSE;
	}
	h->unit_mm = bp_trc_unit_mm(h->units);
	if (h->unit_mm == 0) {
		say(msg, msgsize, "3: Units '%s' unknown (mm, cm, m)", h->units);
		return BP_EPARSE;
	}
	h->data_rate = k.rate;
	h->camera_rate = k.cam > 0 ? k.cam : k.rate;
	h->orig_data_rate = k.orate > 0 ? k.orate : k.rate;
	h->nframes = (long)k.nf;
	h->orig_start = k.ostart >= 0 && k.ostart < 1e12 ? (long)k.ostart : 1;
	h->orig_nframes = k.onf >= 0 && k.onf < 1e12 ? (long)k.onf : h->nframes;

	if ((st = marker_names(t, k.nm, msg, msgsize)))
		return st;
	/* Line 5: the X1 Y1 Z1 sub-headers. */
	if ((st = get_line_or(t, "the X1 Y1 Z1 line", msg, msgsize)))
		return st;
	if ((st = split(t, 1)))
		return st;
	if (t->nfld != 3 * h->nmarkers ||
	    (t->nfld && toupper((unsigned char)t->fld[0][0]) != 'X')) {
		say(msg, msgsize, "5: expected %zu sub-headers X1 Y1 Z1 ..., "
		    "found %zu fields", 3 * h->nmarkers, t->nfld);
		return BP_EPARSE;
	}
	return BP_OK;
}

int bp_trc_open(struct bp_trc_reader **tp, const char *path,
                struct bp_error *err)
{
	const char *shown = path && strcmp(path, "-") != 0 ? path : "<stdin>";
	struct bp_trc_reader *t = calloc(1, sizeof *t);
	struct stat sb;
	char msg[BP_ERROR_MAX];
	int st;
	*tp = NULL;
	if (!t || !(t->name = strdup(shown))) {
		free(t);
		return bp_error_at(err, BP_ENOMEM, shown, 0, "out of memory");
	}
	bp_error_clear(&t->err);
	if (!path || strcmp(path, "-") == 0) {
		t->f = stdin;
	} else {
		t->f = fopen(path, "r");
		t->own = 1;
		if (!t->f) {
			st = bp_error_at(err, BP_EIO, shown, 0, "%s",
			                 strerror(errno));
			bp_trc_close(t);
			return st;
		}
		if (fstat(fileno(t->f), &sb) == 0 && S_ISDIR(sb.st_mode)) {
			bp_trc_close(t);
			return bp_error_at(err, BP_EIO, shown, 0, "%s",
			                   strerror(EISDIR));
		}
	}
	st = read_header(t, msg, sizeof msg);
	if (st == BP_ENOMEM)
		say(msg, sizeof msg, "out of memory");
	if (st != BP_OK) {
		locate(err, st, shown, msg);
		bp_trc_close(t);
		return st;
	}
	*tp = t;
	return BP_OK;
}

const char *bp_trc_error(const struct bp_trc_reader *t) { return t->err.msg; }

void bp_trc_close(struct bp_trc_reader *t)
{
	size_t i;
	if (!t)
		return;
	if (t->own && t->f)
		fclose(t->f);
	if (t->h.names)
		for (i = 0; i < t->h.nmarkers; i++)
			free(t->h.names[i]);
	free(t->h.names);
	free(t->h.file);
	free(t->name);
	free(t->line);
	free(t->fld);
	free(t);
}

const struct bp_trc_header *bp_trc_get_header(const struct bp_trc_reader *t)
{
	return &t->h;
}

long bp_trc_line(const struct bp_trc_reader *t)
{
	return t->lineno;
}

int bp_trc_unterminated(const struct bp_trc_reader *t)
{
	return t->nonl;
}

static int read_row(struct bp_trc_reader *t, double *frame, double *time,
                    double *xyz, char *msg, size_t msgsize)
{
	size_t n = 3 * t->h.nmarkers, i;
	int err, st;
	for (;;) {
		if (!next_line(t, &err)) {
			if (err == 2)
				say(msg, msgsize, "%ld: NUL byte: not a text file",
				    t->lineno);
			else if (err)
				say(msg, msgsize, "%ld: read error (%s)",
				    t->lineno, strerror(errno));
			return err ? BP_EIO : BP_EOF;
		}
		if (t->line[strspn(t->line, " \t")] != '\0')
			break;   /* blank lines are skipped */
	}
	if ((st = split(t, 0)))
		return st;
	/* A row may leave out its trailing empty fields, but the file's last
	 * line, without an end of line, and short of fields is a file cut
	 * inside its last row (its last number may be cut too: 274.31 read
	 * as 27). */
	if (t->nonl && t->nfld < n + 2) {
		say(msg, msgsize, "%ld: file cut short inside its last row (%zu "
		    "of %zu fields, no end of line)", t->lineno, t->nfld, n + 2);
		return BP_ETRUNC;
	}
	if (t->nfld < 2) {
		say(msg, msgsize, "%ld: a data row needs Frame# and Time%s",
		    t->lineno, t->nfld && strchr(t->fld[0], ' ') ? " (its fields are "
		    "separated by blanks: a TRC row's are TAB-separated)" : "");
		return BP_EPARSE;
	}
	for (i = 0; i < 2; i++) {
		double v;
		char *s = trim(t->fld[i]);
		if (parse_num(s, &v) != BP_OK || !isfinite(v)) {
			say(msg, msgsize, "%ld: %s '%.40s' is not a number%s",
			    t->lineno, i ? "Time" : "Frame#", s, strchr(s, ' ')
			    ? " (fields separated by blanks? a TRC row's are "
			      "TAB-separated)" : "");
			return BP_EPARSE;
		}
		if (i)
			*time = v;
		else
			*frame = v;
	}
	for (i = 0; i < n; i++) {
		double v = NAN;
		if (i + 2 < t->nfld) {
			char *s = trim(t->fld[i + 2]);
			if (parse_num(s, &v) != BP_OK || isinf(v)) {
				say(msg, msgsize, "%ld: field %zu ('%.40s', %s of "
				    "%s) is not a number%s", t->lineno, i + 3, s,
				    i % 3 == 0 ? "X" : i % 3 == 1 ? "Y" : "Z",
				    t->h.names[i / 3], strchr(s, ' ') ? " (fields "
				    "separated by blanks? a TRC row's are "
				    "TAB-separated)" : "");
				return BP_EPARSE;
			}
		}
		xyz[i] = v * t->h.unit_mm;
		if (isinf(xyz[i])) {
			/* finite in the file's unit, beyond a double in mm */
			say(msg, msgsize, "%ld: field %zu (%s of %s): %g %s is "
			    "out of range in mm", t->lineno, i + 3,
			    i % 3 == 0 ? "X" : i % 3 == 1 ? "Y" : "Z",
			    t->h.names[i / 3], v, t->h.units);
			return BP_ERANGE;
		}
	}
	for (i = n + 2; i < t->nfld; i++)
		if (*trim(t->fld[i])) {
			say(msg, msgsize, "%ld: %zu fields, more than the %zu of "
			    "%zu markers", t->lineno, t->nfld, n + 2,
			    t->h.nmarkers);
			return BP_EPARSE;
		}
	return BP_OK;
}

int bp_trc_read_row(struct bp_trc_reader *t, double *frame, double *time,
                    double *xyz)
{
	char msg[BP_ERROR_MAX];
	int st = read_row(t, frame, time, xyz, msg, sizeof msg);
	if (st != BP_OK && st != BP_EOF)
		locate(&t->err, st, t->name, msg);
	return st;
}

/* ---- writer ---------------------------------------------------------- */

static void put_num(FILE *f, double v)
{
	char b[BP_NUM_BUFSIZE];
	size_t n = bp_num_format(b, v);
	fwrite(b, 1, n, f);
}

/* A coordinate in the file's unit, with as many decimals as the stream
 * has in mm (9): 10 in cm, 12 in m, so that the TRC file and the stream it
 * came from hold the same numbers (trailing zeros left out). */
static void put_coord(FILE *f, double mm, double unit_mm)
{
	char b[512];
	int dec = 9 + (int)lround(log10(unit_mm)), n;
	if (unit_mm == 1 || dec <= 9 || dec > 20) {
		put_num(f, mm);
		return;
	}
	n = snprintf(b, sizeof b, "%.*f", dec, mm / unit_mm);
	if (n <= 0 || (size_t)n >= sizeof b) {
		put_num(f, mm / unit_mm);
		return;
	}
	while (n > 0 && b[n - 1] == '0')
		n--;
	if (n > 0 && b[n - 1] == '.')
		n--;
	if (n == 2 && b[0] == '-' && b[1] == '0')   /* "-0": 0 */
		fputc('0', f);
	else
		fwrite(b, 1, (size_t)n, f);
}

int bp_trc_write_header(FILE *f, const struct bp_trc_header *h)
{
	size_t i;
	/* What the header cannot carry: its lines are TAB-separated fields. */
	if (h->file && strpbrk(h->file, "\t\n\r"))
		return BP_EINVAL;
	for (i = 0; i < h->nmarkers; i++)
		if (!h->names[i][0] || strpbrk(h->names[i], "\t\n\r"))
			return BP_EINVAL;
	fprintf(f, "PathFileType\t4\t(X/Y/Z)\t%s\n", h->file ? h->file : "");
	fputs("DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\t"
	      "OrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n", f);
	put_num(f, h->data_rate);
	fputc('\t', f);
	put_num(f, h->camera_rate);
	fprintf(f, "\t%ld\t%zu\t%s\t", h->nframes, h->nmarkers, h->units);
	put_num(f, h->orig_data_rate);
	fprintf(f, "\t%ld\t%ld\n", h->orig_start, h->orig_nframes);
	fputs("Frame#\tTime", f);
	for (i = 0; i < h->nmarkers; i++)
		fprintf(f, "\t%s\t\t", h->names[i]);
	fputs("\n\t", f);
	for (i = 0; i < h->nmarkers; i++)
		fprintf(f, "\tX%zu\tY%zu\tZ%zu", i + 1, i + 1, i + 1);
	fputs("\n\n", f);
	return ferror(f) ? BP_EIO : BP_OK;
}

int bp_trc_write_row(FILE *f, const struct bp_trc_header *h, long frame,
                     double time, const double *xyz)
{
	size_t i;
	fprintf(f, "%ld\t", frame);
	put_num(f, time);
	for (i = 0; i < 3 * h->nmarkers; i++) {
		fputc('\t', f);
		if (isfinite(xyz[i]))
			put_coord(f, xyz[i], h->unit_mm);
	}
	fputc('\n', f);
	return ferror(f) ? BP_EIO : BP_OK;
}
