/*
 * c3dwrite.h - writing a C3D file: the header block, the parameter
 * section and the frames, in the three processor formats (Intel:
 * little-endian IEEE reals; DEC: little-endian integers and VAX
 * F-floating reals; MIPS: big-endian IEEE), with floating-point storage
 * (POINT:SCALE < 0) or integer storage (coordinates = int16 x SCALE).
 *
 * A writer holds a parameter set (groups and their parameters, in the
 * order they were first given) and writes it, then one frame record at a
 * time (memory is constant in the number of frames).  It sets the
 * parameters that must agree with the header and the frames itself:
 * POINT:USED, SCALE, RATE, FRAMES (cut to 65535, the largest unsigned
 * 16-bit value), DATA_START, TRIAL:ACTUAL_START_FIELD and
 * ACTUAL_END_FIELD (32-bit frame numbers as two 16-bit words, low word
 * first) and ANALOG:USED when there are analog samples.  Functions return
 * statuses and never print.
 */
#ifndef BONEPOSE_C3DWRITE_H
#define BONEPOSE_C3DWRITE_H

#include <stddef.h>
#include <stdio.h>

#include "bonepose/c3d.h"
#include "bonepose/error.h"

#pragma GCC visibility push(default)

struct bp_c3dw;

/* The largest magnitude a 4-byte real holds in all three processor
 * formats (VAX F-floating's, just under 2^127; IEEE single's is twice
 * that).  A real beyond it, or one not finite, is refused where the
 * writer would store it (parameters, header, frames) rather than written
 * as an infinity or a saturated number that a reader takes for invalid. */
#define BP_C3D_REAL_MAX 1.7e38

/* A new writer of processor format processor (BP_C3D_INTEL, BP_C3D_DEC,
 * BP_C3D_MIPS); BP_OK, BP_EINVAL (a processor unknown), BP_ENOMEM. */
int bp_c3dw_new(struct bp_c3dw **w, int processor);
void bp_c3dw_free(struct bp_c3dw *w);

/*
 * Parameters.  A name (of a group or a parameter) has 1 to 127 bytes
 * and is compared case-insensitively, a description at most 255 bytes;
 * the group is created when it is first named.  Giving a parameter again
 * replaces it in its place.  BP_OK; BP_EINVAL for a name or description
 * out of those bounds, a dimension above 255 or more than 7 of them;
 * BP_ERANGE for a parameter over 32767 bytes (a record's offset is a
 * 16-bit word) or an integer out of the 16-bit range; BP_ENOMEM.
 */
int bp_c3dw_group(struct bp_c3dw *w, const char *group, const char *desc);
/* Integers (type 2): values of -32768 to 65535 (above 32767: the
 * unsigned reading, as POINT:FRAMES). */
int bp_c3dw_ints(struct bp_c3dw *w, const char *group, const char *name,
                 const char *desc, int ndim, const int *dims,
                 const long *v);
/* Reals (type 4), each rounded to the 32-bit real of the format;
 * BP_ERANGE for a value not finite or beyond BP_C3D_REAL_MAX. */
int bp_c3dw_reals(struct bp_c3dw *w, const char *group, const char *name,
                  const char *desc, int ndim, const int *dims,
                  const double *v);
/* One integer or one real: a parameter of one dimension of one element. */
int bp_c3dw_int(struct bp_c3dw *w, const char *group, const char *name,
                const char *desc, long v);
int bp_c3dw_real(struct bp_c3dw *w, const char *group, const char *name,
                 const char *desc, double v);
/* Characters (type -1): n strings as rows padded with blanks to the
 * longest (at least 1 byte; each at most 255 bytes, else BP_ERANGE):
 * dimensions (width, n); n 0 gives one blank row, as the vendors write an
 * empty list. */
int bp_c3dw_strings(struct bp_c3dw *w, const char *group, const char *name,
                    const char *desc, const char *const *s, size_t n);
/* A single string: dimensions (length). */
int bp_c3dw_string(struct bp_c3dw *w, const char *group, const char *name,
                   const char *desc, const char *s);
/* A parameter as another file stores it (bp_c3d_param_at()): its data
 * converted from that file's processor format to the writer's. */
int bp_c3dw_copy(struct bp_c3dw *w, const struct bp_c3d_param *p);
/* Whether the set holds group:name (name NULL: the group). */
int bp_c3dw_has(const struct bp_c3dw *w, const char *group, const char *name);

/*
 * The header's event block (words 150 to 234): n events, at most
 * BP_C3DW_HEADER_EVENTS, each a time in seconds on the capture's axis
 * (frame f at (f - 1) / rate) written as a 4-byte real, a label of 1 to 4
 * printable characters (blank-padded; key 12345, 4-character labels) and
 * the display flag 0 (on).  bp_c3dw_begin() writes them; n = 0 (the
 * default) leaves the block empty.  BP_OK; BP_EINVAL for more events, a
 * time not finite or beyond BP_C3D_REAL_MAX, a label empty, longer or
 * not printable.
 */
#define BP_C3DW_HEADER_EVENTS 18
int bp_c3dw_header_events(struct bp_c3dw *w, size_t n, const double *times,
                          const char *const *labels);

/* The frames' layout. */
struct bp_c3dw_layout {
	size_t npoints;            /* points per frame */
	size_t analog_channels;    /* analog channels (0: none) */
	size_t analog_per_frame;   /* samples of each channel per frame */
	int is_float;              /* 1: floating-point storage */
	double scale;              /* integer storage: mm... per unit (> 0);
	                              floating point: the magnitude written
	                              negated as POINT:SCALE (> 0) */
	double rate;               /* frames per second (> 0) */
	unsigned long first_frame; /* number of the first frame (>= 1) */
	unsigned long nframes;     /* frames to be written */
};

/*
 * Write the header block and the parameter section to f (at its current
 * position, taken as the file's start), after setting the parameters the
 * layout decides (above).  BP_OK; BP_EINVAL for a layout out of range (a
 * rate or a scale not positive or beyond BP_C3D_REAL_MAX, over 65535
 * points, a first frame of 0 or
 * one whose last frame is beyond 2^32 - 1, integer storage of a scale
 * not positive); BP_ERANGE for a parameter section of more than 255
 * blocks; BP_EIO when writing fails; BP_ENOMEM.
 */
int bp_c3dw_begin(struct bp_c3dw *w, FILE *f, const struct bp_c3dw_layout *L);
/*
 * One frame record: xyz, 3 x npoints coordinates in the file's units and
 * axes (a point with a coordinate that is not finite is written invalid:
 * zeros and a residual word of -1; valid points have residual 0), and
 * analog, analog_per_frame x analog_channels stored values (sample by
 * sample, as bp_c3d_read_analog_raw() gives them; NULL: zeros).  Integer
 * storage rounds coordinates / scale and the analog values to 16-bit
 * integers (analog values of 32768 to 65535 as their unsigned reading,
 * for ANALOG:FORMAT UNSIGNED).  BP_OK; BP_ERANGE for a coordinate or value that does not
 * fit (a 16-bit integer, integer storage; beyond BP_C3D_REAL_MAX, float
 * storage: a valid point's coordinate, a finite analog value; an analog
 * value not finite is copied as it is) or a frame beyond
 * the layout's count (nothing is written then); BP_EIO.
 */
int bp_c3dw_frame(struct bp_c3dw *w, FILE *f, const double *xyz,
                  const double *analog);
/* Pad the last block with zeros; BP_OK; BP_EINVAL when fewer frames were
 * written than the layout said; BP_EIO. */
int bp_c3dw_end(struct bp_c3dw *w, FILE *f);

/* Encode x as a 4-byte real of the processor's format (DEC: VAX
 * F-floating, exact for every finite 32-bit real of its range; beyond it
 * the largest magnitude; a NaN as the reserved operand, which
 * bp_c3d_dec_float() reads as NaN). */
void bp_c3dw_float(int processor, double x, unsigned char b[4]);

#pragma GCC visibility pop

#endif
