/*
 * trctobp - the markers of a TRC file (Motion Analysis / OpenSim layout)
 * as a bonepose marker stream (mm, bonepose axes).  See trctobp(1).
 */
#include "bpprog.h"
#include "axes.h"
#include "bonepose/table.h"
#include "bonepose/trc.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void usage(void)
{
	printf(
"Usage: trctobp [OPTION]... [FILE]\n"
"Write the markers of the TRC file FILE (or standard input) as a bonepose\n"
"marker stream (millimetres; empty fields as NaN).\n"
"\n"
BP_IMPORT_OPTIONS_HELP
"See trctobp(1), bonepose(7).\n");
	exit(BP_EXIT_OK);
}

/* The reader's messages are "LINE: what" for the file's content and a bare
 * reason (strerror) when the file cannot be opened at all. */
int main(int argc, char **argv)
{
	struct bp_import c;
	struct bp_trc_reader *t;
	const struct bp_trc_header *h;
	struct bp_meta meta;
	struct bp_error err;
	char *prov;
	const char *fname;
	double *xyz, frame, time;
	long nrows = 0;
	struct bp_time_check tc;
	int st, time_warned = 0;

	bp_cli_init(argv[0]);
	bp_import_args_or_exit(&c, argc, argv, usage, 0, "TRC", 0);
	prov = bp_cli_provenance_or_die(argc, argv);
	fname = c.input && strcmp(c.input, "-") ? c.input : "<stdin>";
	if (bp_trc_open(&t, c.input, &err) != BP_OK)
		bp_fatal_error(&err);
	h = bp_trc_get_header(t);
	bp_import_select_or_die(&c, fname, h->names, h->nmarkers, NULL);
	xyz = malloc((3 * h->nmarkers + 1) * sizeof *xyz);
	if (!xyz)
		bp_fatal("out of memory");

	/* The first row gives the file's first frame number (kept so that
	 * bptotrc writes the same Frame# back). */
	st = bp_trc_read_row(t, &frame, &time, xyz);
	if (st != BP_OK && st != BP_EOF)
		bp_fatal("%s", bp_trc_error(t));

	bp_meta_init(&meta);
	bp_import_meta_or_die(&c, &meta, fname, h->data_rate);
	if (h->file[0])
		bp_meta_add(&meta, "trc.file", h->file);
	bp_meta_add(&meta, "trc.units", h->units);
	bp_meta_setf(&meta, "trc.camera-rate", "%.17g", h->camera_rate);
	bp_meta_setf(&meta, "trc.orig-data-rate", "%.17g", h->orig_data_rate);
	bp_meta_setf(&meta, "trc.orig-data-start-frame", "%ld", h->orig_start);
	bp_meta_setf(&meta, "trc.orig-num-frames", "%ld", h->orig_nframes);
	if (st == BP_OK)
		bp_meta_setf(&meta, "trc.first-frame", "%.17g", frame);
	bp_meta_add(&meta, "provenance", prov);

	/* Fewer rows than NumFrames is a file cut short (a copy or an export
	 * that stopped): the rows are kept, the stream is marked incomplete;
	 * a last line without its end of line is then no complete row either
	 * (its last number may be cut).  More rows lose nothing: a warning. */
	bp_time_check_init(&tc, h->data_rate);
	while (st == BP_OK) {
		if (bp_trc_unterminated(t) && nrows + 1 < h->nframes)
			break;
		/* Times off DataRate's grid (rows dropped, a time mistyped) are
		 * kept as the file has them, with a word: the filters refuse
		 * them downstream, and say where. */
		if (!time_warned && bp_time_check_row(&tc, time, &err) == BP_EDEGEN) {
			bp_warn_at(fname, bp_trc_line(t), "Time: %s (at DataRate; "
			           "the times are kept as the file has them)", err.msg);
			time_warned = 1;
		}
		bp_import_row_or_die(&c, (double)nrows, time, xyz);
		nrows++;
		st = bp_trc_read_row(t, &frame, &time, xyz);
		if (st != BP_OK && st != BP_EOF)
			bp_import_flush_and_die(&c, &meta, bp_trc_error(t));
	}
	if (nrows < h->nframes) {
		char msg[BP_ERROR_MAX];
		snprintf(msg, sizeof msg, "%s:%ld: the file ends after %ld "
		         "complete data rows, but NumFrames says %ld: cut short "
		         "(or, if the rows are all there, NumFrames on line 3 is "
		         "wrong)", fname, bp_trc_line(t), nrows, h->nframes);
		bp_import_flush_and_die(&c, &meta, msg);
	}
	bp_import_write_or_die(&c, &meta);
	if (nrows > h->nframes)
		bp_warn_at(fname, bp_trc_line(t), "%ld data rows, but NumFrames "
		           "says %ld", nrows, h->nframes);

	free(xyz);
	bp_meta_free(&meta);
	bp_import_free(&c);
	bp_trc_close(t);
	free(prov);
	return BP_EXIT_OK;
}
