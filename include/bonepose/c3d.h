/*
 * c3d.h - reading the 3D points of a C3D motion-capture file.
 *
 * C3D (c3d.org) is the binary format of every motion-capture vendor: a
 * 512-byte header block, a parameter section of groups and parameters
 * (POINT:LABELS, POINT:RATE, ...), then the data blocks, one record per
 * frame holding X, Y, Z and a residual word per point followed by the
 * analog samples of that frame.  This reader
 *
 *   - knows the three processor formats (Intel: little-endian IEEE, DEC:
 *     little-endian integers and VAX F-floating reals, MIPS: big-endian
 *     IEEE), integer storage (POINT:SCALE > 0, coordinates = int16 x
 *     scale) and floating-point storage (POINT:SCALE < 0);
 *   - takes labels from POINT:LABELS and its continuations LABELS2,
 *     LABELS3, ... (files of more than 255 points), the rate from
 *     POINT:RATE, the units from POINT:UNITS (converted to mm);
 *   - takes the frame count from POINT:FRAMES (unsigned 16-bit) below
 *     65535, else TRIAL:ACTUAL_START_FIELD/ACTUAL_END_FIELD (the 32-bit
 *     convention for more than 65535 frames), else POINT:LONG_FRAMES,
 *     else POINT:FRAMES, else the header;
 *   - gives invalid points (a negative residual word) as NaN; reads the
 *     analog channels on request (bp_c3d_read_analog), and the force
 *     platforms from them (forceplate.h);
 *   - reads the events of the EVENT group and of the header's event block;
 *   - holds the parameter section and one frame record (memory is
 *     constant in the number of frames: frames are read by seeking);
 *   - checks every offset against the file: a malformed or truncated file
 *     is an error naming the byte offset or the parameter;
 *   - reads past what the de facto readers (ezc3d, BTK, the vendors'
 *     tools) read past, saying each in info->warnings: zero bytes before
 *     the header, a parameter section pointer of 0 or wrong (block 2 is
 *     tried), a wrong header key byte in a file that is otherwise C3D, a
 *     processor type 1-3 for 84-86, a parameter block count of 0 or too
 *     small, header point and analog counts that disagree with the
 *     parameters (the pair that fits the file's size is read), a data
 *     start of 0 with POINT:DATA_START, parameters of no group, and frame
 *     counts cut to 16 bits in files of more than 65535 frames.  The first
 *     two bytes of the parameter section are ignored, as the specification
 *     says.
 */
#ifndef BONEPOSE_C3D_H
#define BONEPOSE_C3D_H

#include <stddef.h>

#include "bonepose/error.h"

#pragma GCC visibility push(default)

#define BP_C3D_INTEL 1
#define BP_C3D_DEC 2
#define BP_C3D_MIPS 3

/* What the file says about its points. */
struct bp_c3d_info {
	int processor;            /* BP_C3D_INTEL, BP_C3D_DEC or BP_C3D_MIPS */
	int is_float;             /* 1: floating-point storage */
	double scale;             /* POINT:SCALE (or the header's) */
	double rate;              /* frames per second */
	char units[16];           /* POINT:UNITS as written ("mm" if absent) */
	double unit_mm;           /* millimetres per file unit */
	size_t npoints;           /* points per frame */
	char **labels;            /* npoints labels, trailing blanks removed */
	unsigned long first_frame;/* number of the first frame (from 1) */
	unsigned long nframes;    /* frames in the file */
	const char *frames_source;/* where nframes came from, for messages */
	size_t analog_per_frame;  /* analog samples per 3D frame, all channels */
	long data_offset;         /* byte offset of the first frame record */
	size_t frame_bytes;       /* bytes per frame record */
	/* What the file gets wrong that the reader read past, one message
	 * each ("byte offset 0: ...", no file name): a program says them as
	 * warnings. */
	const char *const *warnings;
	size_t nwarnings;
};

struct bp_c3d;

/* Open path ("-" or NULL: standard input; what is not a regular file is
 * copied to a temporary file first).  Returns BP_OK and *c; otherwise *c
 * is NULL and err says what is wrong ("FILE: what"), naming the byte
 * offset or the parameter. */
int bp_c3d_open(struct bp_c3d **c, const char *path, struct bp_error *err);
/* bp_c3d_open() with flags: BP_C3D_PARTIAL opens a file cut inside its
 * frames (one that bp_c3d_open() refuses, BP_ETRUNC) that holds at least
 * one whole frame: the frames wholly in the file read as usual, and
 * reading the first that is not fails with BP_ETRUNC and the message
 * bp_c3d_open() would have given. */
#define BP_C3D_PARTIAL 1u
int bp_c3d_openf(struct bp_c3d **c, const char *path, unsigned flags,
                 struct bp_error *err);
void bp_c3d_close(struct bp_c3d *c);
const struct bp_c3d_info *bp_c3d_info(const struct bp_c3d *c);

/* Read frame k (from 0) into xyz (3 * npoints values, mm, file axes; NaN
 * for an invalid point).  Returns BP_OK or an error, whose message
 * ("FILE: what") bp_c3d_error() gives. */
int bp_c3d_read_frame(struct bp_c3d *c, unsigned long k, double *xyz);
const char *bp_c3d_error(const struct bp_c3d *c);
/* The file's name as messages give it ("<stdin>" for standard input). */
const char *bp_c3d_name(const struct bp_c3d *c);

/* Parameter look-up (group and name case-insensitive).  Number of
 * elements, or -1 if absent; the first element as a double in *v.  For
 * character parameters, bp_c3d_param_string copies the first row (blank
 * trimmed) into buf and returns its length, or -1. */
long bp_c3d_param_number(const struct bp_c3d *c, const char *group,
                         const char *name, double *v);
long bp_c3d_param_string(const struct bp_c3d *c, const char *group,
                         const char *name, char *buf, size_t bufsize);

/* Row row (from 0) of a character parameter of two dimensions (a list of
 * names, such as POINT:ANGLES), blank trimmed, into buf (cut to bufsize -
 * 1 characters); its length, or -1 when the parameter is absent, is not
 * of characters, or has no such row. */
long bp_c3d_param_row(const struct bp_c3d *c, const char *group,
                      const char *name, size_t row, char *buf,
                      size_t bufsize);
/* A numeric parameter as an array: its first min(n, elements) elements
 * into v (v may be NULL), in the file's order (the first dimension
 * varying fastest); the number of elements, or -1 when the parameter is
 * absent or of characters. */
long bp_c3d_param_numbers(const struct bp_c3d *c, const char *group,
                          const char *name, double *v, size_t n);
/* A parameter's dimensions into dims (0 past the last); their number (0
 * for a scalar), or -1 when the parameter is absent. */
int bp_c3d_param_dims(const struct bp_c3d *c, const char *group,
                      const char *name, int dims[7]);

/* One parameter as the file stores it, for copying it (c3dwrite.h). */
struct bp_c3d_param {
	const char *group;       /* its group's name ("" for none) */
	const char *group_desc;  /* the group's description, not terminated */
	size_t group_desclen;
	const char *name;
	const char *desc;        /* not terminated */
	size_t desclen;
	int type;                /* -1 characters, 1 bytes, 2 16-bit integers,
	                            4 reals */
	int ndim;
	int dims[7];
	size_t nelem;            /* elements (the dimensions' product) */
	const unsigned char *data; /* nelem x |type| bytes in the processor
	                              format of the file */
	int processor;
};

/* The number of parameters of the file, and parameter i (from 0, in file
 * order) into *p (pointing into c: valid until it is closed): BP_OK, or
 * BP_EINVAL for i out of range. */
size_t bp_c3d_nparams(const struct bp_c3d *c);
int bp_c3d_param_at(const struct bp_c3d *c, size_t i, struct bp_c3d_param *p);

/*
 * The analog channels (ANALOG group).  A frame record holds per_frame
 * samples of each of nchannels channels after its points, sample by
 * sample; sample s of frame k is at (k + s / per_frame) / rate of the
 * points.  A sample's value is (raw - OFFSET) x SCALE x GEN_SCALE, raw
 * the stored integer (signed, or unsigned when ANALOG:FORMAT is
 * UNSIGNED) or real; the units are ANALOG:UNITS as written.  SCALE,
 * OFFSET, LABELS and UNITS are read from their continuations (SCALE2,
 * ...) past 255 channels; a channel without a label is "A1", "A2", ...
 */
struct bp_c3d_analog {
	size_t nchannels;   /* ANALOG:USED (0: none) */
	size_t per_frame;   /* samples of each channel per 3D frame */
	double rate;        /* samples per second: per_frame x the point rate
	                       (ANALOG:RATE, when it disagrees, is warned
	                       about) */
	char **labels;      /* nchannels labels, trimmed */
	char **units;       /* nchannels units, trimmed ("" if none) */
	double *scale;      /* SCALE x GEN_SCALE, per channel */
	double *offset;     /* OFFSET, per channel */
	int is_unsigned;    /* ANALOG:FORMAT UNSIGNED (integer files) */
};

/* The analog channels, read from the parameters on the first call:
 * BP_OK and *a (owned by c); BP_EPARSE when the ANALOG group does not
 * describe the frames' samples (bp_c3d_error() says why); BP_ENOMEM.
 * What the group gets wrong that can be read past (ANALOG:RATE against
 * the samples a frame holds) is added to info->warnings. */
int bp_c3d_analog(struct bp_c3d *c, const struct bp_c3d_analog **a);
/* Frame k's analog samples into v (per_frame x nchannels values, sample
 * by sample: v[s * nchannels + channel]), in the channels' units; a value
 * that is not finite is NaN.  Returns BP_OK or an error (bp_c3d_error()). */
int bp_c3d_read_analog(struct bp_c3d *c, unsigned long k, double *v);

/* Frame k's analog samples as stored (the integers, or the reals, before
 * OFFSET and SCALE; unsigned when ANALOG:FORMAT is UNSIGNED), as for
 * bp_c3d_read_analog(). */
int bp_c3d_read_analog_raw(struct bp_c3d *c, unsigned long k, double *v);

/* One event of the EVENT group (as Vicon Nexus, Qualisys and others
 * write it) or of the header's event block.  A row of a character
 * parameter has at most 255 bytes: labels are kept whole. */
struct bp_c3d_event {
	char context[256]; /* EVENT:CONTEXTS, trimmed ("Right", "Left",
	                      "General"); "General" if the file has none;
	                      "" for the header's events, which have none */
	char label[256];   /* EVENT:LABELS, trimmed ("Foot Strike"); the
	                      header's 4 characters (2 in files without the
	                      key 12345 at its word 150), trimmed ("RHS") */
	double time;       /* s from the start of the capture (its frame 1 at
	                      0): EVENT:TIMES, 60 minutes + seconds, rounded
	                      to the 7 significant digits of the stored
	                      32-bit real (1.66050005 is 1.6605) */
};

/*
 * The events of the file's EVENT group: EVENT:USED of them (else as many
 * as EVENT:TIMES holds), from EVENT:LABELS, EVENT:CONTEXTS (optional) and
 * EVENT:TIMES (2 x n reals, minutes and seconds; 1 x n: seconds), in file
 * order.  *ev is malloc'd (the caller frees it; NULL when there are
 * none) and *n their number.  The capture's frame f (TRIAL or header
 * numbering, from 1) is at time (f - 1) / rate, so an event falls at the
 * fractional frame index time rate - (first_frame - 1) of the frames
 * bp_c3d_read_frame() reads.
 * Returns BP_OK (*n 0 when the file has no EVENT group or no events);
 * BP_EPARSE with err "FILE: EVENT:...: what" when the group is malformed
 * (TIMES not numeric or shorter than USED, LABELS not characters or
 * shorter, a non-finite time); BP_ENOMEM.  On failure *ev is NULL, *n 0.
 */
int bp_c3d_events(const struct bp_c3d *c, struct bp_c3d_event **ev,
                  size_t *n, struct bp_error *err);

/*
 * The events of the header's event block (words 150 to 234 of the C3D
 * specification, counting from 1: the key 12345 at word 150 when labels
 * have 4 characters, the number of events at word 151, at most 18, their
 * times at words 153-188 as reals of the file's processor format, their
 * display flags at 189-197, not read, and their labels at 199-234), in
 * file order, as bp_c3d_events() gives them; times from the start of the
 * capture as there.  BP_OK (*n 0 when the block holds none); BP_EPARSE
 * with err "FILE: byte offset N: what" for a count above 18 or a time
 * that is not finite; BP_ENOMEM.
 */
int bp_c3d_header_events(const struct bp_c3d *c, struct bp_c3d_event **ev,
                         size_t *n, struct bp_error *err);

/* Decode a 4-byte real, and a 16-bit unsigned word, of the processor
 * format processor (BP_C3D_INTEL, BP_C3D_DEC, BP_C3D_MIPS). */
double bp_c3d_real(int processor, const unsigned char b[4]);
unsigned bp_c3d_word(int processor, const unsigned char b[2]);

/* Decode a 4-byte VAX F-floating number as stored in a DEC C3D file
 * (exactly; the reserved operand, sign with exponent 0, gives NaN). */
double bp_c3d_dec_float(const unsigned char b[4]);

#pragma GCC visibility pop

#endif
