/*
 * filter.c - the loop of a program that reads a stream and writes one, a
 * table at a time (program-support tier: see bpprog.h).
 */
#include "bpprog.h"
#include "bonepose/stream.h"

#include <stdlib.h>

void bp_filter_open_or_die(struct bp_filter *f, int argc, char **argv,
                           const char *input, unsigned flags,
                           const char *output)
{
	f->prov = bp_cli_provenance_or_die(argc, argv);
	f->r = bp_reader_open_or_die(input, flags);
	f->w = bp_writer_open_or_die(output);
	f->first = 1;
	f->started = 0;
}

int bp_filter_table_or_die(struct bp_filter *f)
{
	if (!f->started) {
		bp_reader_next_table_or_die(f->r);
		f->started = 1;
		return 1;
	}
	f->first = 0;
	return bp_reader_another_table_or_die(f->r, 0);
}

void bp_filter_close_or_die(struct bp_filter *f)
{
	bp_reader_close(f->r);
	free(f->prov);
	bp_writer_close_or_die(f->w);
}
