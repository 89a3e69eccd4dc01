/*
 * datafile.c - the run-time lookup of bonepose's data files (datafile.h):
 * $BONEPOSE_DATADIR, else the data directory relative to the running
 * program (so that an installed tree can be moved, and the build tree,
 * laid out like an installed one, works without installing), else the
 * configured installation's.  CMake defines BP_DATADIR (the installed data
 * directory) and BP_DATADIR_REL (the same, relative to the installed
 * program directory) for this file alone.
 */
#include "bonepose/datafile.h"
#include "bonepose/error.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#if !defined(BP_DATADIR) || !defined(BP_DATADIR_REL)
#error "BP_DATADIR and BP_DATADIR_REL must be defined (CMakeLists.txt)"
#endif

/* The longest path of the running program that is looked at; a longer one
 * (which no installation has) only skips the relative place. */
#define EXE_MAX 4096

/* A malloc'd "dir/name", or NULL. */
static char *join(const char *dir, size_t dlen, const char *name)
{
	size_t n = strlen(name);
	char *p = malloc(dlen + n + 2);
	if (!p)
		return NULL;
	memcpy(p, dir, dlen);
	p[dlen] = '/';
	memcpy(p + dlen + 1, name, n + 1);
	return p;
}

/* 1 if name has a ".." component. */
static int has_dotdot(const char *name)
{
	const char *p = name;
	while ((p = strstr(p, "..")) != NULL) {
		if ((p == name || p[-1] == '/') && (p[2] == '\0' || p[2] == '/'))
			return 1;
		p += 2;
	}
	return 0;
}

/*
 * The data directory relative to the running program, malloc'd in *dir
 * (NULL when the program's path cannot be read, as outside Linux).  The
 * program's path from the kernel has no symbolic link and no "..", so the
 * leading "../" of BP_DATADIR_REL can be taken off its directory by text:
 * /opt/bp/bin/stagen and "../share/bonepose" give /opt/bp/share/bonepose.
 * Returns BP_OK or BP_ENOMEM.
 */
static int exe_datadir(char **dir)
{
	char exe[EXE_MAX];
	const char *rel = BP_DATADIR_REL;
	ssize_t n;
	size_t len;
	char *slash;
	*dir = NULL;
	n = readlink("/proc/self/exe", exe, sizeof exe - 1);
	if (n <= 0 || (size_t)n >= sizeof exe - 1 || exe[0] != '/')
		return BP_OK;
	exe[n] = '\0';
	slash = strrchr(exe, '/');
	*slash = '\0';  /* the program's directory ("" for the root) */
	while (strncmp(rel, "../", 3) == 0 || strcmp(rel, "..") == 0) {
		slash = strrchr(exe, '/');
		if (!slash)
			return BP_OK;
		*slash = '\0';
		rel += rel[2] ? 3 : 2;
	}
	len = strlen(exe);
	if (*rel) {
		*dir = join(exe, len, rel);
	} else {  /* the data beside the programs (a relative path ".") */
		*dir = malloc(len + 2);
		if (*dir)
			memcpy(*dir, len ? exe : "/", len ? len + 1 : 2);
	}
	return *dir ? BP_OK : BP_ENOMEM;
}

int bp_datafile_find(const char *name, char **path, struct bp_error *err)
{
	const char *env = getenv(BP_DATADIR_ENV);
	char *rel = NULL, *p;
	const char *dirs[2];
	size_t i, nd = 0;
	int st;

	*path = NULL;
	if (!name || !*name || name[0] == '/' || has_dotdot(name))
		return bp_error_set(err, BP_EINVAL, "invalid data file name '%s' "
		                    "(a name relative to the data directory)",
		                    name ? name : "(null)");
	if (env && *env) {
		p = join(env, strlen(env), name);
		if (!p)
			return bp_error_set(err, BP_ENOMEM, "out of memory");
		if (access(p, R_OK) == 0) {
			*path = p;
			return BP_OK;
		}
		st = bp_error_set(err, BP_EIO, "cannot find the data file '%s' "
		                  "in %s=%s (%s)", name, BP_DATADIR_ENV, env,
		                  strerror(errno));
		free(p);
		return st;
	}
	st = exe_datadir(&rel);
	if (st != BP_OK)
		return bp_error_set(err, st, "out of memory");
	if (rel)
		dirs[nd++] = rel;
	if (!rel || strcmp(rel, BP_DATADIR) != 0)
		dirs[nd++] = BP_DATADIR;
	for (i = 0; i < nd; i++) {
		p = join(dirs[i], strlen(dirs[i]), name);
		if (!p) {
			free(rel);
			return bp_error_set(err, BP_ENOMEM, "out of memory");
		}
		if (access(p, R_OK) == 0) {
			free(rel);
			*path = p;
			return BP_OK;
		}
		free(p);
	}
	st = bp_error_set(err, BP_EIO, "cannot find the data file '%s' in %s%s%s "
	                  "(set %s to the directory that holds it)", name,
	                  dirs[0], nd > 1 ? " or " : "", nd > 1 ? dirs[1] : "",
	                  BP_DATADIR_ENV);
	free(rel);
	return st;
}
