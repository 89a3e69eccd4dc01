/*
 * fuzz_memfile.h - the fuzz input as a file: the harnesses' readers open
 * paths, so each input is written to one memfd (created on first use,
 * emptied and refilled for every input) and opened as /proc/self/fd/N.
 * No disk I/O, no temporary file left behind.  Header-only: each harness
 * is its own program.
 */
#ifndef BONEPOSE_FUZZ_MEMFILE_H
#define BONEPOSE_FUZZ_MEMFILE_H

/* memfd_create() needs _GNU_SOURCE, defined by the harness before any
 * include. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <unistd.h>

/* The path of a file that holds exactly DATA[0..SIZE-1]; aborts (a harness
 * failure, not a finding) if the memfd cannot be made or written. */
static inline const char *fuzz_memfile(const char *name, const uint8_t *data,
                                       size_t size)
{
	static int fd = -1;
	static char path[64];
	if (fd < 0) {
		fd = memfd_create(name, 0);
		if (fd < 0)
			abort();
		snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
	}
	if (ftruncate(fd, 0) != 0 ||
	    pwrite(fd, data, size, 0) != (ssize_t)size)
		abort();
	return path;
}

#endif
