/*
 * trc.h - reading and writing TRC marker files (the Motion Analysis layout
 * that OpenSim reads and writes).
 *
 *     PathFileType<TAB>4<TAB>(X/Y/Z)<TAB>FILE
 *     DataRate CameraRate NumFrames NumMarkers Units OrigDataRate
 *         OrigDataStartFrame OrigNumFrames          (keys, TAB separated)
 *     100<TAB>100<TAB>...                           (their values)
 *     Frame#<TAB>Time<TAB>NAME1<TAB><TAB><TAB>NAME2...
 *     <TAB><TAB>X1<TAB>Y1<TAB>Z1<TAB>X2...
 *     (an optional blank line)
 *     1<TAB>0.000<TAB>x<TAB>y<TAB>z...              one row per frame
 *
 * A missing marker has empty fields (trailing empty fields may be left
 * out, except on the file's last line when it has no end of line: that
 * is a file cut inside its last row, BP_ETRUNC).  The reader holds one
 * line at a time; header keys and values may be
 * separated by any run of TABs and blanks (files in the wild pad them).
 * Coordinates are converted to and from mm with the Units key (mm, cm, m).
 */
#ifndef BONEPOSE_TRC_H
#define BONEPOSE_TRC_H

#include <stddef.h>
#include <stdio.h>

#include "bonepose/error.h"

#pragma GCC visibility push(default)

struct bp_trc_header {
	char *file;               /* 4th field of the PathFileType line */
	double data_rate;         /* DataRate (Hz) */
	double camera_rate;       /* CameraRate */
	double orig_data_rate;    /* OrigDataRate */
	long nframes;             /* NumFrames */
	long orig_start;          /* OrigDataStartFrame */
	long orig_nframes;        /* OrigNumFrames */
	char units[16];           /* Units as written */
	double unit_mm;           /* mm per file unit */
	size_t nmarkers;          /* NumMarkers (= the names on line 4) */
	char **names;             /* marker names */
};

/* mm per unit for "mm", "cm", "m" (any case); 0 if unknown. */
double bp_trc_unit_mm(const char *units);

/* ---- reader ---------------------------------------------------------- */

struct bp_trc_reader;

/* Open path ("-" or NULL: standard input) and read the five header lines.
 * On failure *t is NULL and err says "FILE:LINE: what" is wrong. */
int bp_trc_open(struct bp_trc_reader **t, const char *path,
                struct bp_error *err);
void bp_trc_close(struct bp_trc_reader *t);
const struct bp_trc_header *bp_trc_get_header(const struct bp_trc_reader *t);
/* Read the next data row: Frame#, Time and 3 * nmarkers coordinates (mm,
 * NaN where empty).  BP_OK, BP_EOF at the end, or an error, whose message
 * ("FILE:LINE: what") bp_trc_error() gives. */
int bp_trc_read_row(struct bp_trc_reader *t, double *frame, double *time,
                    double *xyz);
const char *bp_trc_error(const struct bp_trc_reader *t);
/* Line number (from 1) of the line read last. */
long bp_trc_line(const struct bp_trc_reader *t);
/* 1 when the line read last had no end of line (the file's last line: a
 * row read from it has every field, but its last number may be cut). */
int bp_trc_unterminated(const struct bp_trc_reader *t);

/* ---- writer ---------------------------------------------------------- */

/* Write the header (h->units says the units of the coordinates written;
 * h->unit_mm must match it).  Returns BP_OK, BP_EIO, or BP_EINVAL (and
 * writes nothing) when h->file or a marker name holds a TAB or a line
 * break, or a name is empty: the header's lines are TAB-separated. */
int bp_trc_write_header(FILE *f, const struct bp_trc_header *h);
/* Write one row; xyz in mm (3 * h->nmarkers values; NaN: empty fields).
 * Coordinates have as many decimals as a stream has in mm (9): 10 in cm,
 * 12 in m, so that a stream written as TRC in any unit reads back to the
 * same numbers. */
int bp_trc_write_row(FILE *f, const struct bp_trc_header *h, long frame,
                     double time, const double *xyz);

#pragma GCC visibility pop

#endif
