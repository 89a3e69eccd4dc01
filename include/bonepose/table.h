/*
 * table.h - a stream table held in memory, for the methods that need a
 * whole trial at once (a zero-lag filter runs backwards from the end;
 * gait events are maxima over the trial; a cycle is resampled between two
 * events), and the sampling rate of a table.
 *
 * The stream reader (stream.h) holds one row at a time; bp_table_read()
 * reads the rest of the current table into a frame-major array of chosen
 * columns, so that column j of row i is v[i ncols + j] and a column is a
 * series of stride ncols, the layout the programs' filters take.
 * Memory: 8 bytes per row and column kept, grown by doubling.
 */
#ifndef BONEPOSE_TABLE_H
#define BONEPOSE_TABLE_H

#include <stddef.h>

#include "bonepose/error.h"
#include "bonepose/meta.h"
#include "bonepose/stream.h"
#include "bonepose/strv.h"

#pragma GCC visibility push(default)

struct bp_table {
	size_t nrows;  /* rows held */
	size_t ncols;  /* values per row */
	size_t cap;    /* rows of room */
	double *v;     /* nrows x ncols values, row-major; NaN where missing */
};

void bp_table_init(struct bp_table *t);
void bp_table_free(struct bp_table *t);

/*
 * Read the remaining rows of r's current table into t (emptied first):
 * for each row the values of the NCOLS columns cols[0..ncols-1] of r, in
 * that order (cols NULL: every column of r, ncols must then be its
 * count).  Returns BP_OK at the table's end line; the reader's status on
 * a read error (its message in bp_reader_error(r)); BP_EINVAL for a
 * column index out of range or ncols 0; BP_ENOMEM.  On failure t holds
 * the rows read before.
 */
int bp_table_read(struct bp_table *t, struct bp_reader *r,
                  const size_t *cols, size_t ncols);
/*
 * bp_table_read() that also keeps the text of the NTEXT columns tcols[]
 * (declared text: bp_reader_set_text()): row i's field of tcols[j] is
 * appended to text as its entry i ntext + j (ntext 0: tcols and text may
 * be NULL).  For the small data files that name their rows (markers,
 * points).  A table's rows follow its header row line by line, so row i
 * of the rows read was line bp_reader_header_line(r) + 1 + i when they
 * were read from the table's start.
 */
int bp_table_read_text(struct bp_table *t, struct bp_reader *r,
                       const size_t *cols, size_t ncols,
                       const size_t *tcols, size_t ntext,
                       struct bp_strv *text);

/* The side of the current table's "# side:" metadata into *side:
 * BP_RIGHT for "right", BP_LEFT for "left" (anat.h), def without one.
 * BP_OK; BP_EPARSE for any other value, "FILE:LINE: '# side:' must be
 * 'right' or 'left', not 'X'", located at its line. */
int bp_table_side(const struct bp_reader *r, int def, int *side,
                  struct bp_error *err);

/* Column col of t at the fractional row index x, linear between rows;
 * NaN for x outside [0, nrows - 1] or col out of range. */
double bp_table_value_at(const struct bp_table *t, size_t col, double x);

/* The inverse for a column that increases (a time column): the
 * fractional row index where column col takes the value s, linear between
 * rows, by bisection; NaN for s outside [first, last] value. */
double bp_table_row_at(const struct bp_table *t, size_t col, double s);

/*
 * The sampling rate (Hz) of a table: its "# rate:" metadata if present,
 * else from its time column (time[0], time[stride], ..., n samples, s):
 * (n - 1) / (last - first) when the steps agree within 1e-3 of their mean
 * (a recording at a constant rate, printed to 1e-9 s).
 * Returns BP_OK with *rate; BP_EPARSE when "# rate:" is not a positive
 * finite number ("metadata 'rate': 'X' is not a positive rate in Hz");
 * BP_EDEGEN when there is no rate to take: no "# rate:" and no time
 * column (time NULL), fewer than 2 finite times, times that do not
 * increase or steps that differ.  *rate is NaN on failure.
 */
int bp_table_rate(const struct bp_meta *m, const double *time, size_t n,
                  size_t stride, double *rate, struct bp_error *err);

/*
 * Check a time column (time[0], time[stride], ..., n samples, s) against
 * the sampling rate RATE (Hz) that a filter or a resampling will assume:
 *   1. the median step between rows with finite times (per row between
 *      them) must be 1 / rate within BP_TABLE_TIME_TOL of a sample, else
 *      "disagrees with the time column, whose median step is S s (R Hz)"
 *      and *row = n (the fault is the rate's, not a row's: the caller
 *      names the rate's source first, "'# rate: 100' disagrees ...");
 *   2. every finite time t_i must lie within BP_TABLE_TIME_TOL of a
 *      sample of its place on the rate's grid, t_f + (i - f) / rate (f
 *      the first row with a finite time), else *row = i and the message
 *      says either that the step from the previous finite row is not one
 *      sample ("time T s is K samples (at R Hz) after the previous row's,
 *      not 1: rows missing, or not sampled at a constant rate": a dropped
 *      stretch or uneven rows; "rows repeated or out of order" when it
 *      is less than one sample), or that steps near 1 / rate
 *      add up to another rate ("time T s is K samples (at R Hz) after the
 *      first row's, not N: the time column's rate is R' Hz").
 * Rows whose time is not finite are not checked (and count as rows).  A
 * tolerance of a quarter of a sample admits times printed to a quarter
 * of a sample (a TRC file's 0.008 s at 120 Hz), and refuses a dropped
 * row, which is a whole sample.  Returns BP_OK (*row = n); BP_EDEGEN
 * with *row and the message in err; BP_EINVAL for a rate that is not
 * positive and finite; BP_ENOMEM (the median takes a copy of the steps,
 * 8 bytes a row, freed before returning).
 */
#define BP_TABLE_TIME_TOL 0.25
int bp_table_check_time(const double *time, size_t n, size_t stride,
                        double rate, size_t *row, struct bp_error *err);

/*
 * bp_table_check_time()'s test 2 row by row, for a program that streams
 * and does not keep the table: bp_time_check_init() with the rate (Hz),
 * then bp_time_check_row() with each row's time, in order (a time that
 * is not finite is not checked, and counts as a row).  BP_OK; BP_EDEGEN
 * with bp_table_check_time()'s message for the first row off the grid
 * ("time T s is K samples (at R Hz) after the previous row's, not 1: rows
 * missing, or not sampled at a constant rate", ...); BP_EINVAL for a rate
 * that is not positive and finite.  Test 1 (the median step) is the
 * caller's, who knows where the rate came from.
 */
struct bp_time_check {
	double rate, t0, tp, k;
	size_t rows, p;
	int started;
};
void bp_time_check_init(struct bp_time_check *c, double rate);
int bp_time_check_row(struct bp_time_check *c, double t,
                      struct bp_error *err);

/*
 * The same check for a table that may lack rows (a recording with
 * dropped frames): each finite time must lie within BP_TABLE_TIME_TOL of
 * a sample of the rate's grid, a whole number of samples (one or more)
 * after the previous finite row's, and those steps must add up, within
 * the tolerance, to its time from the first finite row.  k (n values, or
 * NULL) receives each row's sample on the grid, 0 for the first finite
 * row, NaN for a row whose time is not finite.  The failures and their
 * messages are bp_table_check_time()'s, but that a step of several
 * samples is no fault, and a step that is not a whole number of samples
 * says "time T s is K samples (at R Hz) after the previous row's, not a
 * whole number: not sampled at a constant rate" (less than a sample:
 * "... after the previous row's: rows repeated or out of order").
 */
int bp_table_time_grid(const double *time, size_t n, size_t stride,
                       double rate, double *k, size_t *row,
                       struct bp_error *err);

/* The median step (s) between consecutive rows of finite time, per row
 * between them (a sampling period that ignores a dropped stretch), into
 * *step; NaN with fewer than two finite times.  BP_OK, or BP_ENOMEM (the
 * median takes a copy of the steps). */
int bp_table_time_step(const double *time, size_t n, size_t stride,
                       double *step);

#pragma GCC visibility pop

#endif
