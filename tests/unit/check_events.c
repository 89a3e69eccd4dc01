/*
 * check_events.c - unit tests of gait events as metadata (events.h): slugs,
 * the sorted list, the "# events.SIDE.LABEL:" lines written and read back
 * (a round trip of the times at the stream's precision), malformed lines;
 * the C3D EVENT group of the shipped walking trial (bp_c3d_events(), the
 * eight events as the file's parameters hold them); and the table helpers
 * of table.h: whole-table reads, interpolation on a column, the rate from
 * metadata or the time column.
 */
#include "bonepose/bonepose.h"
#include "bonepose/c3d.h"
#include "events.h"
#include "bonepose/table.h"
#include "testutil.h"

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

START_TEST(test_slug)
{
	char b[16];
	ck_assert_uint_eq(bp_event_slug(b, sizeof b, "Foot Strike"), 11);
	ck_assert_str_eq(b, "foot-strike");
	ck_assert_uint_eq(bp_event_slug(b, sizeof b, "  Left  "), 4);
	ck_assert_str_eq(b, "left");
	bp_event_slug(b, sizeof b, "a.b:c__d--e");
	ck_assert_str_eq(b, "a-b-c__d--e");
	ck_assert_uint_eq(bp_event_slug(b, sizeof b, " .:; "), 0);
	ck_assert_str_eq(b, "");
	ck_assert_uint_eq(bp_event_slug(b, sizeof b, NULL), 0);
	/* Cut to the buffer, never ending in '-'. */
	ck_assert_uint_eq(bp_event_slug(b, 8, "Foot Strike"), 7);
	ck_assert_str_eq(b, "foot-st");
	ck_assert_uint_eq(bp_event_slug(b, 6, "Foot Strike"), 4);
	ck_assert_str_eq(b, "foot");
	ck_assert_uint_eq(bp_event_slug(b, 1, "x"), 0);
}
END_TEST

/* Long labels: kept whole up to an event's room, refused beyond it, never
 * cut (issue 20, item 16: two labels that agreed on their first 63
 * characters became one). */
START_TEST(test_long_labels)
{
	char a[300], b[300], m[700];
	struct bp_events e, f;
	struct bp_meta meta;
	struct bp_error err;
	int added;
	memset(a, 'a', 255);
	a[255] = '\0';
	ck_assert_uint_eq(bp_event_slug_len(a), 255);
	ck_assert_uint_eq(bp_event_slug_len("  Foot  Strike "), 11);
	ck_assert_uint_eq(bp_event_slug_len(" .: "), 0);
	ck_assert_uint_eq(bp_event_slug_len(NULL), 0);
	bp_events_init(&e);
	bp_events_init(&f);
	/* 64 characters that agree on their first 63: two kinds. */
	memcpy(b, a, 63);
	strcpy(b + 63, "1");
	ck_assert_int_eq(bp_events_add(&e, "general", b, 1), BP_OK);
	b[63] = '2';
	ck_assert_int_eq(bp_events_add(&e, "general", b, 2), BP_OK);
	ck_assert_uint_eq(bp_events_times(&e, "general", b, NULL, 0), 1);
	ck_assert_str_ne(e.v[0].label, e.v[1].label);
	ck_assert_int_eq(bp_events_add(&e, "general", a, 3), BP_OK);
	ck_assert_uint_eq(strlen(e.v[2].label), 255);
	strcat(a, "b");
	ck_assert_int_eq(bp_events_add(&e, "general", a, 4), BP_ERANGE);
	ck_assert_int_eq(bp_events_add(&e, a, "x", 4), BP_ERANGE);
	ck_assert_uint_eq(e.n, 3);
	/* Through the metadata and back, whole. */
	bp_meta_init(&meta);
	ck_assert_int_eq(bp_events_to_meta(&e, &meta), BP_OK);
	ck_assert_int_eq(bp_events_from_meta(&f, &meta, &err), BP_OK);
	ck_assert_uint_eq(f.n, 3);
	ck_assert_uint_eq(bp_events_times(&f, "general", b, NULL, 0), 1);
	/* A key too long is refused, not cut. */
	snprintf(m, sizeof m, "events.general.%s", a);
	bp_meta_clear(&meta);
	bp_meta_add(&meta, m, "1");
	ck_assert_int_eq(bp_events_from_meta(&f, &meta, &err), BP_ERANGE);
	ck_assert_msg(strstr(err.msg, "its label has more than 255 characters"),
	              "%s", err.msg);
	/* Taken once: the same side and kind within the tolerance. */
	ck_assert_int_eq(bp_events_add_unique(&e, "Right", "Foot Strike", 1.0,
	                                      0.005, &added), BP_OK);
	ck_assert_int_eq(added, 1);
	ck_assert_int_eq(bp_events_add_unique(&e, "right", "foot-strike", 1.004,
	                                      0.005, &added), BP_OK);
	ck_assert_int_eq(added, 0);
	ck_assert_int_eq(bp_events_add_unique(&e, "right", "foot-strike", 1.006,
	                                      0.005, &added), BP_OK);
	ck_assert_int_eq(added, 1);
	ck_assert_int_eq(bp_events_add_unique(&e, "left", "foot-strike", 1.0,
	                                      0.005, &added), BP_OK);
	ck_assert_int_eq(added, 1);
	ck_assert_uint_eq(e.n, 6);
	bp_meta_free(&meta);
	bp_events_free(&e);
	bp_events_free(&f);
}
END_TEST

/* The laboratories' labels as sides and kinds (issue 20, item 18). */
START_TEST(test_event_map)
{
	static const struct {
		const char *ctx, *label, *side, *kind;
		int how;
	} cases[] = {
		/* Vicon: a context and a label, as before */
		{"Right", "Foot Strike", "right", "foot-strike", BP_EVENT_BUILTIN},
		{"Left", "Foot Off", "left", "foot-off", BP_EVENT_BUILTIN},
		{"General", "Foot Strike", "general", "foot-strike", BP_EVENT_BUILTIN},
		{"General", "Event", "general", "event", BP_EVENT_KEPT},
		/* the side in the label: Qualisys, the header's block */
		{"", "RHS", "right", "foot-strike", BP_EVENT_BUILTIN},
		{"", "LHS", "left", "foot-strike", BP_EVENT_BUILTIN},
		{"", "RTO", "right", "foot-off", BP_EVENT_BUILTIN},
		{"General", "LTO", "left", "foot-off", BP_EVENT_BUILTIN},
		{"", "RFS", "right", "foot-strike", BP_EVENT_BUILTIN},
		{"", "lfs", "left", "foot-strike", BP_EVENT_BUILTIN},
		{"", "RHC", "right", "foot-strike", BP_EVENT_BUILTIN},
		{"", "LHC", "left", "foot-strike", BP_EVENT_BUILTIN},
		{"", "RIC", "right", "foot-strike", BP_EVENT_BUILTIN},
		{"", "LFO", "left", "foot-off", BP_EVENT_BUILTIN},
		{"", "Right Foot Strike", "right", "foot-strike", BP_EVENT_BUILTIN},
		{"", "Left Foot Off", "left", "foot-off", BP_EVENT_BUILTIN},
		{"", "RIGHT_HEEL_STRIKE", "right", "foot-strike", BP_EVENT_BUILTIN},
		{"", "left-toe-off", "left", "foot-off", BP_EVENT_BUILTIN},
		{"", "RightFootContact", "right", "foot-strike", BP_EVENT_BUILTIN},
		{"", "Foot Strike Left", "left", "foot-strike", BP_EVENT_BUILTIN},
		{"", "HS_R", "right", "foot-strike", BP_EVENT_BUILTIN},
		{"", "TO l", "left", "foot-off", BP_EVENT_BUILTIN},
		{"Right", "Initial Contact", "right", "foot-strike", BP_EVENT_BUILTIN},
		{"Left", "HS", "left", "foot-strike", BP_EVENT_BUILTIN},
		{"Right", "RHS", "right", "foot-strike", BP_EVENT_BUILTIN},
		/* no side anywhere: general */
		{"", "Heel Strike", "general", "foot-strike", BP_EVENT_BUILTIN},
		/* a side against its context: kept */
		{"Left", "RHS", "left", "rhs", BP_EVENT_CONFLICT},
		{"Right", "Left Foot Off", "right", "left-foot-off", BP_EVENT_CONFLICT},
		/* not gait events, or not these: kept */
		{"", "STRT", "general", "strt", BP_EVENT_KEPT},
		{"", "RMS", "general", "rms", BP_EVENT_KEPT},
		{"", "EOF", "general", "eof", BP_EVENT_KEPT},
		{"", "HSR", "general", "hsr", BP_EVENT_KEPT},
		{"", "Rstrike", "general", "rstrike", BP_EVENT_KEPT},
		{"Subject 1", "Event", "subject-1", "event", BP_EVENT_KEPT},
		{"", ".:", "general", "event", BP_EVENT_KEPT},
	};
	struct bp_event_map m;
	struct bp_error err;
	char side[BP_EVENT_SIDE_MAX], kind[BP_EVENT_LABEL_MAX], big[400];
	size_t i;
	bp_event_map_init(&m);
	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		int how = bp_event_map_apply(&m, cases[i].ctx, cases[i].label,
		                             side, kind);
		ck_assert_msg(how == cases[i].how && strcmp(side, cases[i].side) == 0 &&
		              strcmp(kind, cases[i].kind) == 0,
		              "'%s' '%s': %d %s.%s, expected %d %s.%s", cases[i].ctx,
		              cases[i].label, how, side, kind, cases[i].how,
		              cases[i].side, cases[i].kind);
	}
	/* The user's rules first; a later one for a label replaces an
	 * earlier; KIND alone keeps the context's side. */
	ck_assert_int_eq(bp_event_map_parse(&m, "RHS=left.foot-off,"
	                                    "Right Heel Contact=Heel Contact,"
	                                    "STRT=general.start,rhs=right.x", &err),
	                 BP_OK);
	ck_assert_uint_eq(m.n, 3);
	ck_assert_int_eq(bp_event_map_apply(&m, "", "R_HS", side, kind),
	                 BP_EVENT_USER);
	ck_assert_str_eq(side, "right");
	ck_assert_str_eq(kind, "x");
	ck_assert_int_eq(bp_event_map_apply(&m, "Left", "right heel contact",
	                                    side, kind), BP_EVENT_USER);
	ck_assert_str_eq(side, "left");
	ck_assert_str_eq(kind, "heel-contact");
	ck_assert_int_eq(bp_event_map_apply(&m, "", "Right Heel Contact", side,
	                                    kind), BP_EVENT_USER);
	ck_assert_str_eq(side, "general");
	ck_assert_int_eq(bp_event_map_apply(&m, "", "LTO", side, kind),
	                 BP_EVENT_BUILTIN);
	/* none: the built-in rules off. */
	ck_assert_int_eq(bp_event_map_parse(&m, "none", &err), BP_OK);
	ck_assert_int_eq(bp_event_map_apply(&m, "", "LTO", side, kind),
	                 BP_EVENT_KEPT);
	ck_assert_str_eq(kind, "lto");
	ck_assert_int_eq(bp_event_map_apply(&m, "", "STRT", side, kind),
	                 BP_EVENT_USER);
	ck_assert_str_eq(kind, "start");
	/* Malformed items. */
	ck_assert_int_eq(bp_event_map_parse(&m, "RHS", &err), BP_EINVAL);
	ck_assert_str_eq(err.msg, "--event-map: 'RHS' is not LABEL=SIDE.KIND, "
	                          "LABEL=KIND or none");
	ck_assert_int_eq(bp_event_map_parse(&m, "a=b,", &err), BP_EINVAL);
	ck_assert_int_eq(bp_event_map_parse(&m, ".-=b", &err), BP_EINVAL);
	ck_assert_int_eq(bp_event_map_parse(&m, "a=.b", &err), BP_EINVAL);
	ck_assert_int_eq(bp_event_map_parse(&m, "a=b.", &err), BP_EINVAL);
	/* Too long for an event: -1, nothing cut. */
	memset(big, 'x', 300);
	big[300] = '\0';
	ck_assert_int_eq(bp_event_map_apply(&m, "", big, side, kind), -1);
	ck_assert_int_eq(bp_event_map_apply(&m, big, "RHS", side, kind), -1);
	bp_event_map_free(&m);
	ck_assert_uint_eq(m.n, 0);
	ck_assert_int_eq(m.builtin, 1);
}
END_TEST

START_TEST(test_meta_roundtrip)
{
	struct bp_events e, f;
	struct bp_meta m;
	struct bp_error err;
	double t[4];
	bp_events_init(&e);
	bp_events_init(&f);
	bp_meta_init(&m);
	bp_meta_add(&m, "rate", "100");
	bp_meta_add(&m, "events.right.foot-strike", "9 9 9");
	ck_assert_int_eq(bp_events_add(&e, "Right", "Foot Strike", 1.22), BP_OK);
	ck_assert_int_eq(bp_events_add(&e, "Right", "Foot Strike", 0.1405), BP_OK);
	ck_assert_int_eq(bp_events_add(&e, "Left", "Foot Off", 0.29), BP_OK);
	ck_assert_int_eq(bp_events_add(&e, "General", "Event", -0.5), BP_OK);
	ck_assert_int_eq(bp_events_add(&e, "Left", "", 1), BP_EINVAL);
	ck_assert_int_eq(bp_events_add(&e, "Left", "x", NAN), BP_EINVAL);
	ck_assert_uint_eq(e.n, 4);
	ck_assert_uint_eq(bp_events_times(&e, "right", "foot-strike", t, 4), 2);
	ck_assert_double_eq(t[0], 0.1405);
	ck_assert_double_eq(t[1], 1.22);
	ck_assert_uint_eq(bp_events_times(&e, "right", "foot-off", t, 4), 0);
	ck_assert_int_eq(bp_events_to_meta(&e, &m), BP_OK);
	/* The existing line is replaced in place; the others follow in
	 * sorted order. */
	ck_assert_str_eq(bp_meta_line(&m, 1), "# events.right.foot-strike: 0.1405 1.22");
	ck_assert_str_eq(bp_meta_line(&m, 2), "# events.general.event: -0.5");
	ck_assert_str_eq(bp_meta_line(&m, 3), "# events.left.foot-off: 0.29");
	ck_assert_uint_eq(bp_meta_count(&m), 4);
	ck_assert_int_eq(bp_events_from_meta(&f, &m, &err), BP_OK);
	ck_assert_uint_eq(f.n, 4);
	bp_events_sort(&e);
	bp_events_sort(&f);
	{
		size_t i;
		for (i = 0; i < 4; i++) {
			ck_assert_str_eq(e.v[i].side, f.v[i].side);
			ck_assert_str_eq(e.v[i].label, f.v[i].label);
			ck_assert_double_eq(e.v[i].time, f.v[i].time);
		}
	}
	ck_assert_uint_eq(bp_events_remove_meta(&m), 3);
	ck_assert_uint_eq(bp_meta_count(&m), 1);
	/* Malformed lines. */
	bp_meta_add(&m, "events.right", "1");
	ck_assert_int_eq(bp_events_from_meta(&f, &m, &err), BP_EPARSE);
	ck_assert_str_eq(err.msg, "metadata 'events.right': expected "
	                          "'events.SIDE.LABEL'");
	bp_meta_clear(&m);
	bp_meta_add(&m, "events.right.foot-off", "1.5 soon");
	ck_assert_int_eq(bp_events_from_meta(&f, &m, &err), BP_EPARSE);
	ck_assert_str_eq(err.msg, "metadata 'events.right.foot-off': 'soon' is "
	                          "not a time in seconds");
	bp_meta_clear(&m);
	bp_meta_add(&m, "events.right.foot-off", "1e400");
	ck_assert_int_eq(bp_events_from_meta(&f, &m, &err), BP_EPARSE);
	bp_meta_free(&m);
	bp_events_free(&e);
	bp_events_free(&f);
}
END_TEST

/* The walking trial's EVENT group (values read from its parameter section
 * independently): 8 events, times in minutes and seconds. */
START_TEST(test_c3d_walk)
{
	static const struct {
		const char *ctx, *label;
		double t;
	} want[8] = {{"Left", "Foot Strike", 2.2235}, {"Left", "Foot Off", 2.892},
	             {"Right", "Foot Strike", 1.6605}, {"Right", "Foot Off", 2.364},
	             {"Left", "Foot Strike", 3.33}, {"Left", "Foot Off", 1.81},
	             {"Right", "Foot Strike", 2.74}, {"Right", "Foot Off", 3.5}};
	const char *src = getenv("BP_SRC");
	char path[4096];
	struct bp_c3d *c;
	struct bp_c3d_event *ev;
	struct bp_error err;
	size_t n, i;
	snprintf(path, sizeof path, "%s/tests/data/walk.c3d", src ? src : ".");
	/* (in the tree: a missing file is a failure, not a skip) */
	ck_assert_msg(access(path, R_OK) == 0, "%s is missing", path);
	ck_assert_int_eq(bp_c3d_open(&c, path, &err), BP_OK);
	ck_assert_int_eq(bp_c3d_events(c, &ev, &n, &err), BP_OK);
	ck_assert_uint_eq(n, 8);
	for (i = 0; i < 8; i++) {
		ck_assert_str_eq(ev[i].context, want[i].ctx);
		ck_assert_str_eq(ev[i].label, want[i].label);
		/* Rounded to the float's 7 digits: the time as written. */
		ck_assert_double_eq(ev[i].time, want[i].t);
	}
	ck_assert_uint_eq(bp_c3d_info(c)->first_frame, 153);
	free(ev);
	bp_c3d_close(c);
}
END_TEST

/* A stream file of the given text, read back as a table. */
static struct bp_reader *reader_of(const char *text)
{
	static char path[64];
	struct bp_reader *r;
	FILE *f;
	int fd;
	snprintf(path, sizeof path, "/tmp/check_events.XXXXXX");
	fd = mkstemp(path);
	ck_assert_int_ge(fd, 0);
	f = fdopen(fd, "w");
	fputs(text, f);
	fclose(f);
	ck_assert_int_eq(bp_reader_open(&r, path, 0, NULL), BP_OK);
	unlink(path);
	ck_assert_int_eq(bp_reader_next_table(r), BP_OK);
	return r;
}

START_TEST(test_table)
{
	struct bp_reader *r = reader_of(
	        "# bonepose kinematics 1\nframe\ttime\tflexion\n"
	        "0\t0.5\t10\n1\t0.52\t12\n2\t0.54\tNaN\n3\t0.56\t20\n# end 4\n");
	struct bp_table t;
	struct bp_error err;
	size_t cols[2] = {2, 1};
	double rate;
	bp_table_init(&t);
	ck_assert_int_eq(bp_table_read(&t, r, cols, 2), BP_OK);
	ck_assert_uint_eq(t.nrows, 4);
	ck_assert_uint_eq(t.ncols, 2);
	ck_assert_double_eq(t.v[2], 12);
	ck_assert_double_eq(t.v[3], 0.52);
	ck_assert(isnan(t.v[4]));
	/* Interpolation along a column, and its inverse on the time. */
	ck_assert_double_eq_tol(bp_table_value_at(&t, 0, 0.25), 10.5, 1e-12);
	ck_assert_double_eq(bp_table_value_at(&t, 0, 3), 20);
	ck_assert(isnan(bp_table_value_at(&t, 0, 3.5)));
	ck_assert(isnan(bp_table_value_at(&t, 0, -0.1)));
	ck_assert(isnan(bp_table_value_at(&t, 2, 0)));
	ck_assert_double_eq_tol(bp_table_row_at(&t, 1, 0.53), 1.5, 1e-12);
	ck_assert_double_eq(bp_table_row_at(&t, 1, 0.5), 0);
	ck_assert_double_eq(bp_table_row_at(&t, 1, 0.56), 3);
	ck_assert(isnan(bp_table_row_at(&t, 1, 0.57)));
	/* The rate: from the times (50 Hz), or the metadata. */
	ck_assert_int_eq(bp_table_rate(NULL, t.v + 1, 4, 2, &rate, &err), BP_OK);
	ck_assert_double_eq_tol(rate, 50, 1e-9);
	{
		struct bp_meta m;
		bp_meta_init(&m);
		bp_meta_add(&m, "rate", "120 ");
		ck_assert_int_eq(bp_table_rate(&m, NULL, 0, 1, &rate, &err), BP_OK);
		ck_assert_double_eq(rate, 120);
		bp_meta_set(&m, "rate", "fast");
		ck_assert_int_eq(bp_table_rate(&m, NULL, 0, 1, &rate, &err),
		                 BP_EPARSE);
		ck_assert(isnan(rate));
		ck_assert_str_eq(err.msg, "metadata 'rate': 'fast' is not a "
		                          "positive rate in Hz");
		bp_meta_free(&m);
	}
	/* Uneven, decreasing or too few times: no rate. */
	{
		double u[4] = {0, 0.01, 0.03, 0.04}, d[3] = {0, 0.01, 0.01};
		ck_assert_int_eq(bp_table_rate(NULL, u, 4, 1, &rate, &err),
		                 BP_EDEGEN);
		ck_assert_int_eq(bp_table_rate(NULL, d, 3, 1, &rate, &err),
		                 BP_EDEGEN);
		ck_assert_int_eq(bp_table_rate(NULL, d, 1, 1, &rate, &err),
		                 BP_EDEGEN);
		ck_assert_int_eq(bp_table_rate(NULL, NULL, 0, 1, &rate, &err),
		                 BP_EDEGEN);
	}
	ck_assert_int_eq(bp_table_read(&t, r, cols, 0), BP_EINVAL);
	cols[0] = 3;
	ck_assert_int_eq(bp_table_read(&t, r, cols, 2), BP_EINVAL);
	bp_table_free(&t);
	bp_reader_close(r);
}
END_TEST

int main(void)
{
	Suite *s = suite_create("events");
	TCase *tc = tcase_create("core");
	tcase_add_test(tc, test_slug);
	tcase_add_test(tc, test_long_labels);
	tcase_add_test(tc, test_event_map);
	tcase_add_test(tc, test_meta_roundtrip);
	tcase_add_test(tc, test_c3d_walk);
	tcase_add_test(tc, test_table);
	suite_add_tcase(s, tc);
	return tu_run(s);
}
