#!/bin/bash
# The tests of a full disk where /dev/full is not the full device (some
# containers): they say so and skip those assertions, and the rest of
# each test runs.  Simulated with BP_FULL_DEVICE (lib.sh, testutil.h): the
# tests take /dev/null for the full device, so that an assertion not
# skipped writes to /dev/null and fails.  Run so: fblgen.sh (against its
# normal run; also, as root, with /dev/null mounted over /dev/full in a
# mount namespace of its own), the bad-input catalogue's cases of fblgen
# and gskin, and the unit tests of the stream writer; and the probe
# itself, on /dev/null, a regular file (never written) and no file.
# (About 8 s, most of it the catalogue's fixtures.)
. "$(dirname "$0")/lib.sh"
BP_BUILD=${BP_BUILD:?BP_BUILD must name the build tree}

# ---- the probe ----------------------------------------------------------
probe() { (FULL=$1; full_device; s=$?; printf '%s %s\n' "$s" "$FULL_WHY"; exit $s) }
if full_device; then
	echo "/dev/full is the full device here"
else
	echo "/dev/full is not the full device here ($FULL_WHY): the tests of a full disk skip"
fi
assert_eq "$(probe /dev/null)" "1 a write to it succeeds" "probe: /dev/null"
: > plain.txt
assert_eq "$(probe "$T/plain.txt")" "1 not a character device" "probe: a regular file"
[ ! -s plain.txt ] || fail "the probe wrote into a regular file"; ok
assert_eq "$(probe "$T/nosuch")" "1 it does not exist" "probe: no file"
[ ! -e nosuch ] || fail "the probe created a file"; ok

# Every test that writes to the full device goes through need_full (or
# tu_full_device, or the catalogue's harness): a line naming /dev/full
# elsewhere is a comment or a need_full's WHAT.
(cd "$BP_SRC/tests" && grep -n '/dev/full' cli/*.sh unit/*.c unit/*.h) |
	grep -v -e '^cli/lib\.sh:' -e '^cli/fulldevice\.sh:' -e '^cli/badinput\.sh:' -e '^unit/testutil\.h:' \
		-e 'need_full' -e 'tu_full_device' -e '^[^:]*:[0-9]*:[[:space:]]*#' -e '^[^:]*:[0-9]*:[[:space:]]*/\{0,1\}\*' \
	> direct.txt || true
[ ! -s direct.txt ] || fail "tests that write to /dev/full without need_full (lib.sh): $(cat direct.txt)"; ok

sim=(env BP_FULL_DEVICE=/dev/null)
# ---- a test script: one assertion skipped, the others run ---------------
bash "$BP_SRC/tests/cli/fblgen.sh" > real.out 2> real.err || { cat real.err >&2; fail "fblgen.sh"; }
"${sim[@]}" bash "$BP_SRC/tests/cli/fblgen.sh" > sim.out 2> sim.err ||
	{ cat sim.err >&2; fail "fblgen.sh without a full device"; }
ok
assert_eq "$(grep '^SKIP' sim.err)" "SKIP: /dev/null is not the full device (a write to it succeeds): the assertions on a full disk are skipped:
SKIP:   fblgen -o /dev/full" "fblgen.sh: what it skips"
nreal=$(sed -n 's/^fblgen.sh: \([0-9]*\) checks passed$/\1/p' real.out)
nsim=$(sed -n 's/^fblgen.sh: \([0-9]*\) checks passed$/\1/p' sim.out)
if full_device; then
	assert_eq "$nsim" "$((nreal - 1))" "fblgen.sh: the checks run without a full device"
fi

# And as in such a container, where it can be made (root, a mount
# namespace of its own): /dev/null bound over /dev/full, BP_FULL_DEVICE unset.
if [ "$(id -u)" = 0 ] && unshare -m sh -c 'mount --bind /dev/null /dev/full' 2> /dev/null; then
	unshare -m bash -c 'mount --bind /dev/null /dev/full && exec bash "$1"' sh "$BP_SRC/tests/cli/fblgen.sh" \
		> ns.out 2> ns.err || { cat ns.err >&2; fail "fblgen.sh with /dev/null as /dev/full"; }
	ok
	assert_eq "$(grep '^SKIP' ns.err)" "SKIP: /dev/full is not the full device (a write to it succeeds): the assertions on a full disk are skipped:
SKIP:   fblgen -o /dev/full" "fblgen.sh with /dev/null as /dev/full: what it skips"
	assert_eq "$(cat ns.out)" "$(cat sim.out)" "fblgen.sh with /dev/null as /dev/full: its checks"
else
	echo "no mount namespace here (not root, or no unshare): /dev/full not replaced"
fi

# ---- the bad-input catalogue --------------------------------------------
grep -E $'^[0-9]+\t[^\t]*\t(fblgen|gskin) ' "$BP_SRC/tests/cli/badinput/cases.tsv" > cases.tsv
ncases=$(wc -l < cases.tsv)
nfull=$(grep -c '/dev/full' cases.tsv)
[ "$nfull" -ge 3 ] && [ "$ncases" -ge $((nfull + 10)) ] || fail "catalogue subset: $ncases cases, $nfull on /dev/full"; ok
"${sim[@]}" BP_BADINPUT_CASES="$T/cases.tsv" bash "$BP_SRC/tests/cli/badinput.sh" > bad.out 2> bad.err ||
	{ cat bad.err >&2; fail "badinput.sh without a full device"; }
ok
grep -q "^badinput.sh: $((ncases - nfull)) cases passed, $nfull skipped for want of a full device$" bad.out ||
	fail "badinput.sh: $(cat bad.out)"; ok
assert_eq "$(grep -c '^SKIP:   .*/dev/full' bad.err)" "$nfull" "badinput.sh: one line per skipped case"

# ---- the unit test ------------------------------------------------------
# (Not built without Check: unit.check-missing fails then.)
[ -x "$BP_BUILD/tests/check_stream" ] || { echo "no unit tests in this build (no Check)"; done_ok; }
"${sim[@]}" "$BP_BUILD/tests/check_stream" > unit.out 2>&1 || { cat unit.out >&2; fail "check_stream without a full device"; }
ok
grep -q '^100%: Checks: [0-9]*, Failures: 0, Errors: 0' unit.out || fail "check_stream: $(cat unit.out)"; ok
grep -q '^SKIP: /dev/null is not the full device (a write to it succeeds): skipped: a writer on /dev/full' unit.out ||
	fail "check_stream: no skip message: $(cat unit.out)"; ok
done_ok
