#!/bin/bash
# The leak checkers' rule (bpprog.h, bp_fatal_exit()): a run that
# succeeds must free what it allocated; a run that ends through
# bp_fatal*() leaves what it holds to exit().  A probe built with the
# program tier's diagnostics (src/prog/diag.c) leaks a block on purpose
# and then returns 0 or ends through bp_fatal(): under AddressSanitizer
# (optimised, as make check SANITIZE=1 builds) and under valgrind
# memcheck (tests/tools/vgrun, as make check-valgrind runs it) the first
# is a leak report and a failure, the second neither.
. "$(dirname "$0")/lib.sh"
command -v cc >/dev/null || skip "no C compiler (cc)"
BP_BUILD=${BP_BUILD:?BP_BUILD must name the build tree}
cat > probe.c <<'PROBE'
#include "bpprog.h"
#include <stdlib.h>
#include <string.h>
/* noinline, and the stack scrubbed after: no stale copy of the pointer
 * is left for the checker to find. */
__attribute__((noinline)) static void leak(void)
{
	int i;
	for (i = 0; i < 8; i++) {
		char *volatile p = malloc(100);
		if (p)
			p[0] = 1;
	}
}
__attribute__((noinline)) static void scrub(void)
{
	volatile char b[8192];
	memset((char *)b, 0, sizeof b);
}
int main(int argc, char **argv)
{
	bp_set_progname(argv[0]);
	leak();
	scrub();
	if (argc > 1)
		bp_fatal("a fatal error");
	return 0;
}
PROBE
inc=(-I"$BP_SRC/include" -I"$BP_BUILD/include" -I"$BP_SRC/src/lib" -I"$BP_SRC/src/prog")
src=(probe.c "$BP_SRC/src/prog/diag.c" "$BP_SRC/src/lib/error.c")
cc -std=c11 -O2 -g -fsanitize=address -fno-omit-frame-pointer "${inc[@]}" -o asan "${src[@]}" 2> cc.log ||
	{ cat cc.log >&2; fail "the probe under AddressSanitizer does not build"; }
ok
set +e
ASAN_OPTIONS=detect_leaks=1 ./asan > /dev/null 2> ok.err; st_ok=$?
ASAN_OPTIONS=detect_leaks=1 ./asan fatal > /dev/null 2> fatal.err; st_fatal=$?
set -e
[ $st_ok != 0 ] && grep -q 'ERROR: LeakSanitizer: detected memory leaks' ok.err ||
	fail "asan: a leak of a run that succeeds is not reported (status $st_ok): $(head -c 300 ok.err)"; ok
assert_eq "$st_fatal" 1 "asan: a fatal run's status"
assert_eq "$(cat fatal.err)" "asan: a fatal error" "asan: a fatal run says only its message"
if command -v valgrind > /dev/null; then
	cc -std=c11 -O2 -g "${inc[@]}" -o plain "${src[@]}" || fail "the probe does not build"
	set +e
	"$BP_SRC/tests/tools/vgrun" "$T" plain > /dev/null 2> vok.err; st_ok=$?
	"$BP_SRC/tests/tools/vgrun" "$T" plain fatal > /dev/null 2> vfatal.err; st_fatal=$?
	set -e
	[ $st_ok = 99 ] && grep -q 'definitely lost' vok.err ||
		fail "vgrun: a leak of a run that succeeds is not a failure (status $st_ok): $(head -c 300 vok.err)"; ok
	assert_eq "$st_fatal" 1 "vgrun: a fatal run's status"
	assert_eq "$(head -n 1 vfatal.err)" "plain: a fatal error" "vgrun: a fatal run's message"
fi
done_ok
