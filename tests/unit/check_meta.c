/*
 * check_meta.c - a table's metadata (meta.h): the lines read through the
 * iterators, keys and values, removal by key and by prefix, and an
 * allocation failure kept and refused when the writer begins, so that a
 * program's unchecked changes never write a table with a line missing.
 *
 * The allocations of the library's objects in this test go through the
 * wrappers below (the link gives -Wl,--wrap=malloc,--wrap=realloc,
 * --wrap=strdup; tests/CMakeLists.txt): fail_in > 0 makes the fail_in-th
 * next one fail.
 */
#include "bonepose/error.h"
#include "bonepose/meta.h"
#include "bonepose/stream.h"
#include "testutil.h"

#include <check.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

void *__real_malloc(size_t n);
void *__real_realloc(void *p, size_t n);
char *__real_strdup(const char *s);
void *__wrap_malloc(size_t n);
void *__wrap_realloc(void *p, size_t n);
char *__wrap_strdup(const char *s);

static int fail_in;

static int failing(void)
{
	return fail_in > 0 && --fail_in == 0;
}

void *__wrap_malloc(size_t n)
{
	return failing() ? NULL : __real_malloc(n);
}

void *__wrap_realloc(void *p, size_t n)
{
	return failing() ? NULL : __real_realloc(p, n);
}

char *__wrap_strdup(const char *s)
{
	return failing() ? NULL : __real_strdup(s);
}

START_TEST(test_iterators)
{
	struct bp_meta m;
	const char *v, *k;
	size_t klen;
	bp_meta_init(&m);
	bp_meta_add_line(&m, "# a plain comment");
	bp_meta_add(&m, "events.right.foot-strike", "0.5 1.6");
	bp_meta_add(&m, "rate", "100");
	bp_meta_add(&m, "events.left.foot-off", "0.9");
	ck_assert_uint_eq(bp_meta_count(&m), 4);
	ck_assert_str_eq(bp_meta_line(&m, 0), "# a plain comment");
	ck_assert_ptr_null(bp_meta_line(&m, 4));
	ck_assert_ptr_null(bp_meta_key(&m, 0, &klen, &v));
	k = bp_meta_key(&m, 1, &klen, &v);
	ck_assert_uint_eq(klen, strlen("events.right.foot-strike"));
	ck_assert(strncmp(k, "events.right.foot-strike", klen) == 0);
	ck_assert_str_eq(v, "0.5 1.6");
	ck_assert_ptr_nonnull(bp_meta_key(&m, 2, &klen, NULL));
	ck_assert_uint_eq(klen, 4);
	ck_assert_ptr_null(bp_meta_key(&m, 9, &klen, &v));
	ck_assert_uint_eq(bp_meta_remove_prefix(&m, "events."), 2);
	ck_assert_uint_eq(bp_meta_count(&m), 2);
	ck_assert_str_eq(bp_meta_line(&m, 1), "# rate: 100");
	/* A comment that starts like a key is no key. */
	bp_meta_add_line(&m, "# events. not a key");
	ck_assert_uint_eq(bp_meta_remove_prefix(&m, "events."), 0);
	ck_assert_int_eq(bp_meta_status(&m), BP_OK);
	bp_meta_free(&m);
}
END_TEST

/* Every change that allocates, failing: the lines stay as they were, the
 * failure is kept (later changes, a clear and a copy keep it), and the
 * writer refuses the metadata before it writes a byte. */
START_TEST(test_failure_kept)
{
	struct bp_meta m, c;
	struct bp_strv w = BP_STRV_INIT;
	struct bp_writer *wr;
	struct bp_error err;
	const char *cols[] = {"frame", "time"};
	char path[] = "/tmp/check_meta.XXXXXX";
	FILE *f;
	int fd, k;
	bp_strv_push(&w, "FH");
	bp_strv_push(&w, "LE");
	for (k = 0; k < 6; k++) {
		int st;
		bp_meta_init(&m);
		bp_meta_add(&m, "rate", "100");
		fail_in = 1;
		switch (k) {
		case 0: st = bp_meta_add(&m, "title", "x"); break;
		case 1: st = bp_meta_set(&m, "rate", "200"); break;
		case 2: st = bp_meta_setf(&m, "n", "%d", 3); break;
		case 3: st = bp_meta_add_line(&m, "# a comment"); break;
		case 4: st = bp_meta_set_words(&m, "landmarks", &w); break;
		default:
			/* the realloc of a list that is full */
			while (bp_meta_count(&m) < 16)
				bp_meta_add(&m, "more", "1");
			fail_in = 1;
			st = bp_meta_add(&m, "title", "x");
		}
		fail_in = 0;
		ck_assert_msg(st == BP_ENOMEM, "change %d: status %d", k, st);
		ck_assert_int_eq(bp_meta_status(&m), BP_ENOMEM);
		ck_assert_str_eq(bp_meta_get(&m, "rate"), "100");
		ck_assert_ptr_null(bp_meta_get(&m, "title"));
		ck_assert_int_eq(bp_meta_add(&m, "later", "ok"), BP_OK);
		ck_assert_int_eq(bp_meta_status(&m), BP_ENOMEM);
		bp_meta_init(&c);
		bp_meta_copy(&c, &m);
		ck_assert_int_eq(bp_meta_status(&c), BP_ENOMEM);
		ck_assert_str_eq(bp_meta_get(&c, "later"), "ok");
		bp_meta_free(&c);
		bp_meta_clear(&m);
		ck_assert_int_eq(bp_meta_status(&m), BP_ENOMEM);
		/* The writer: nothing written, "out of memory". */
		strcpy(path, "/tmp/check_meta.XXXXXX");
		fd = mkstemp(path);
		ck_assert(fd >= 0);
		close(fd);
		ck_assert_int_eq(bp_writer_open(&wr, path, &err), BP_OK);
		ck_assert_int_eq(bp_writer_begin(wr, "markers", &m, 2, cols),
		                 BP_ENOMEM);
		ck_assert_str_eq(bp_writer_error(wr), "out of memory");
		bp_writer_discard(wr);
		f = fopen(path, "r");
		ck_assert(f && fgetc(f) == EOF);
		fclose(f);
		remove(path);
		/* A fresh init forgets the failure. */
		bp_meta_free(&m);
		ck_assert_int_eq(bp_meta_status(&m), BP_OK);
	}
	bp_strv_free(&w);
}
END_TEST

int main(void)
{
	Suite *s = suite_create("meta");
	TCase *tc = tcase_create("core");
	tcase_add_test(tc, test_iterators);
	tcase_add_test(tc, test_failure_kept);
	suite_add_tcase(s, tc);
	return tu_run(s);
}
