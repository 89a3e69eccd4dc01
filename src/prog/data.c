/*
 * data.c - the program tier's access to shipped data and model files: a
 * data file found (datafile.h) or the program ends, and the four-bar linkage's parameter
 * table that fblgen(1) and chainest(1) read, and a point option X,Y,Z
 * (bpprog.h).
 */
#include "bpprog.h"
#include "bonepose/datafile.h"
#include "bonepose/fbl.h"
#include "bonepose/error.h"
#include "bonepose/num.h"
#include "bonepose/stream.h"
#include "bonepose/strv.h"
#include "bonepose/table.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

char *bp_datafile_or_die(const char *name)
{
	struct bp_error err;
	char *p;
	if (bp_datafile_find(name, &p, &err) != BP_OK)
		bp_fatal_error(&err);
	return p;
}

void bp_fbl_params_read_or_die(struct bp_fbl_params *p, const char *path)
{
	struct bp_reader *r = bp_reader_open_or_die(path, 0);
	struct bp_table t;
	size_t i, nc;
	long hl;
	int st;
	bp_reader_next_table_or_die(r);
	bp_reader_expect_kind_or_die(r, "fblparams");
	nc = bp_reader_ncols(r);
	hl = bp_reader_header_line(r);
	bp_table_init(&t);
	st = bp_table_read(&t, r, NULL, nc);
	bp_nomem_or_die(st);
	if (st != BP_OK)
		bp_reader_die(r);
	if (t.nrows == 0)
		bp_fatal_at(bp_reader_name(r), bp_reader_line(r),
		            "no row of parameters");
	for (i = 0; i < nc; i++) {
		const char *name = bp_reader_colname(r, i);
		if (!isfinite(t.v[i]))
			bp_fatal_at(bp_reader_name(r), hl + 1,
			            "parameter '%s' is missing", name);
		if (bp_fbl_params_set(p, name, t.v[i]) != BP_OK)
			bp_fatal_at(bp_reader_name(r), hl,
			            "unknown parameter '%s' (L_ACL, L_PCL, "
			            "D_femur, D_tibia, alpha0, theta0)", name);
	}
	if (t.nrows > 1)
		bp_fatal_at(bp_reader_name(r), hl + 2,
		            "more than one row of parameters");
	bp_table_free(&t);
	bp_reader_close(r);
}

void bp_opt_vec3_or_die(const char *opt, const char *arg, double v[3])
{
	struct bp_strv parts = BP_STRV_INIT;
	size_t k;
	if (bp_strv_split_list(&parts, arg) != BP_OK || parts.n != 3)
		bp_fatal_usage("%s: '%s' is not X,Y,Z", opt, arg);
	for (k = 0; k < 3; k++)
		if (bp_num_parse(parts.v[k], strlen(parts.v[k]), &v[k]) != BP_OK ||
		    !isfinite(v[k]))
			bp_fatal_usage("%s: '%s' is not X,Y,Z (three finite "
			               "numbers)", opt, arg);
	bp_strv_free(&parts);
}
