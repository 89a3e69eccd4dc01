# lib.sh - shared helpers of the end-to-end tests in tests/cli/.
# Source it first thing:  . "$(dirname "$0")/lib.sh"
# Environment (set by ctest): BP_BIN (the built programs, BUILD/bin),
# BP_BUILD (the build tree), BP_SRC (the source tree); BP_TRC_DIR, for
# the tests of tests/external/ (make check-external) that source this
# too, a folder of the OpenSim Rajagopal TRC trials (not in the tree,
# their licence being unstated).  Samples in the tree: $BP_DATA
# (tests/data, see its README.md).  Each script runs in a fresh
# temporary directory ($T), removed at exit; it exits 0 on success, 1 on
# the first failure, 77 to be reported as skipped.
set -eu
BP_BIN=${BP_BIN:?BP_BIN must name the directory of the built programs}
BP_SRC=${BP_SRC:-$(cd "$(dirname "$0")/../.." && pwd)}
BP_DATA=$BP_SRC/tests/data
BP_TRC_DIR=${BP_TRC_DIR:-}
PATH=$BP_BIN:$PATH
export LC_ALL=C
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
cd "$T"
NCHECK=0

fail() { printf 'FAIL: %s\n' "$*" >&2; exit 1; }
ok() { NCHECK=$((NCHECK + 1)); }
skip() { printf 'SKIP: %s\n' "$*" >&2; exit 77; }
done_ok() { printf '%s: %d checks passed\n' "$(basename "$0")" "$NCHECK"; exit 0; }

# The full device, where every write fails with ENOSPC: the tests of a
# full disk write to $FULL.  In some containers /dev/full is not that
# device; there need_full says so and the assertion that needs it is
# skipped, while the rest of the test runs.  BP_FULL_DEVICE (for the
# tests only) names another path to take for it: tests/cli/fulldevice.sh
# gives /dev/null, so that the skips are tested too.
FULL=${BP_FULL_DEVICE:-/dev/full}
FULL_WHY=
# full_device: 0 if $FULL is the full device; otherwise 1, the reason in
# FULL_WHY.  (A path that is not a character device is never written.)
full_device() {
	local err
	if [ ! -e "$FULL" ]; then
		FULL_WHY="it does not exist"
	elif [ ! -c "$FULL" ]; then
		FULL_WHY="not a character device"
	elif ! { : > "$FULL"; } 2>/dev/null; then
		FULL_WHY="it cannot be opened for writing"
	elif err=$( { printf x > "$FULL"; } 2>&1 ); then
		FULL_WHY="a write to it succeeds"
	else
		case $err in
		*"No space left on device"*) FULL_WHY=; return 0 ;;
		esac
		FULL_WHY="a write to it fails otherwise: ${err##*: }"
	fi
	return 1
}
# need_full WHAT: 0 if $FULL is the full device; otherwise say that the
# assertion WHAT is skipped (and why, the first time) and return 1:
#   need_full "prog -o /dev/full" && expect_err 1 "prog: write error" prog -o "$FULL"
FULL_STATE=
need_full() {
	if [ -z "$FULL_STATE" ]; then
		if full_device; then FULL_STATE=yes; else
			FULL_STATE=no
			printf 'SKIP: %s is not the full device (%s): the assertions on a full disk are skipped:\n' \
				"$FULL" "$FULL_WHY" >&2
		fi
	fi
	[ "$FULL_STATE" = yes ] && return 0
	printf 'SKIP:   %s\n' "$1" >&2
	return 1
}

# BP_VALGRIND=1: every program runs under valgrind memcheck
# (tests/tools/vgrun); a memory error, or a definite leak of a run that
# succeeds, makes it exit 99, which fails the test.
if [ "${BP_VALGRIND:-0}" = 1 ]; then
	command -v valgrind >/dev/null || skip "valgrind is not installed"
	mkdir -p "$T/.vg"
	for p in "$BP_BIN"/*; do
		[ -f "$p" ] && [ -x "$p" ] || continue
		printf '#!/bin/sh\nexec "%s" "%s" "%s" "$@"\n' "$BP_SRC/tests/tools/vgrun" "$BP_BIN" "${p##*/}" > "$T/.vg/${p##*/}"
		chmod +x "$T/.vg/${p##*/}"
	done
	PATH=$T/.vg:$PATH
fi

# expect_err STATUS PREFIX CMD...: CMD must exit with STATUS and the first
# line of its standard error must start with PREFIX.
expect_err() {
	want=$1; prefix=$2; shift 2
	set +e
	"$@" >"$T/.out" 2>"$T/.err" </dev/null
	got=$?
	set -e
	[ "$got" = "$want" ] || fail "'$*' exited $got, expected $want (stderr: $(head -c 300 "$T/.err"))"
	first=$(head -n 1 "$T/.err")
	case $first in
	"$prefix"*) ;;
	*) fail "'$*': stderr '$first' does not start with '$prefix'" ;;
	esac
	ok
}

# expect_err_in STATUS PREFIX INPUT CMD...: as expect_err with INPUT as stdin.
expect_err_in() {
	want=$1; prefix=$2; input=$3; shift 3
	set +e
	"$@" >"$T/.out" 2>"$T/.err" <"$input"
	got=$?
	set -e
	[ "$got" = "$want" ] || fail "'$* < $input' exited $got, expected $want (stderr: $(head -c 300 "$T/.err"))"
	first=$(head -n 1 "$T/.err")
	case $first in
	"$prefix"*) ;;
	*) fail "'$* < $input': stderr '$first' does not start with '$prefix'" ;;
	esac
	ok
}

# assert_close A B TOL WHAT: |A - B| <= TOL (numbers as text).
assert_close() {
	awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d;
		exit !(d <= t + 0) }' || fail "$4: $1 vs $2 (tolerance $3)"
	ok
}

# assert_eq A B WHAT: the same text.
assert_eq() {
	[ "$1" = "$2" ] || fail "$3: '$1' != '$2'"
	ok
}

# col FILE NAME: the values of column NAME of a single-table stream.
col() {
	awk -F '\t' -v name="$2" '/^#/ { next } !h { for (i = 1; i <= NF; i++)
		if ($i == name) c = i; h = 1; if (!c) exit 1; next } { print $c }' "$1"
}

# maxabsdiff FILE1 FILE2 COLUMN...: the largest |difference| of the named
# columns between two single-table streams of the same rows.
maxabsdiff() {
	f1=$1; f2=$2; shift 2
	for c in "$@"; do
		paste <(col "$f1" "$c") <(col "$f2" "$c")
	done | awk -F '\t' 'BEGIN { m = 0 } { d = $1 - $2; if (d < 0) d = -d;
		if ($1 == "NaN" || $2 == "NaN") { if ($1 != $2) m = 1e300; next }
		if (d > m) m = d } END { printf "%.17g\n", m }'
}

# sweep_vs_serial GRID DIR NTASKS HOW: for the grid of
# tests/cli/data/sweep-small.grid (2 x 2 configurations, 6 trials) run
# into DIR: all NTASKS tasks done, and the merged results equal,
# configuration by configuration, the data rows of the serial run (a
# header, 6 trials and the pooled row), the table holding the 4
# configurations.  HOW names the run in messages ("over ssh").
sweep_vs_serial() {
	local grid=$1 dir=$2 n=$3 how=$4 c
	"$BP_SRC/tools/sweep" status "$grid" --dir "$dir" --bindir "$BP_BIN" \
		| grep -q "^$n of $n tasks done" || fail "$how: status"; ok
	"$BP_SRC/tools/sweep" merge "$grid" --dir "$dir" --bindir "$BP_BIN" -q
	"$BP_SRC/tools/sweep" serial "$grid" --dir "$dir" --bindir "$BP_BIN" -q
	for c in method=svd,scale=1 method=svd,scale=2 method=pctu,scale=1 method=pctu,scale=2; do
		cmp -s <(grep -v '^#' "$dir/results/$c.tsv") <(grep -v '^#' "$dir/serial/$c.tsv") \
			|| fail "$c: the results $how differ from the serial run"; ok
		[ "$(grep -vc '^#' "$dir/results/$c.tsv")" = 8 ] || fail "$c: header, 6 trials, pooled row"; ok
	done
	[ "$(grep -vc '^#' "$dir/results.tsv")" = 5 ] || fail "results.tsv: 4 configurations"; ok
}

# man_unescape: lines of a page's source as roff prints them (the escapes
# the pages use in examples: \e \(dq \(aq \- \&).
man_unescape() {
	sed 's/\\e/\x01/g; s/\\(dq/"/g; s/\\(aq/'"'"'/g; s/\\-/-/g; s/\\&//g; s/\x01/\\/g'
}
# man_text FILE: the page as man(1) shows it (UTF-8 where the C.UTF-8
# locale exists), 1000 columns wide so that no line is broken, without
# the indents; cached in $T/.man.
man_text() {
	local r=$T/.man/${1//\//_} loc=C
	if [ ! -f "$r" ]; then
		mkdir -p "$T/.man"
		locale -a 2>/dev/null | grep -qix 'c\.utf-\{0,1\}8' && loc=C.UTF-8
		LC_ALL=$loc MANWIDTH=1000 man -l "$1" 2>/dev/null | sed 's/^ *//' > "$r" ||
			fail "man -l $1"
	fi
	cat "$r"
}
# in_page PAGE CMD: CMD is one of the example lines (.Dl) of the EXAMPLES
# of man page PAGE (section 1; "PAGE.7" for another section), and man(1)
# shows it as written, so that a reader can paste it.
in_page() {
	local f=$BP_SRC/man/man1/$1.1
	case $1 in *.[0-9]) f=$BP_SRC/man/man${1##*.}/$1 ;; esac
	sed -n '/^\.Sh EXAMPLES/,/^\.Sh /p' "$f" | sed -n 's/^\.Dl //p' |
		man_unescape | grep -qxF -- "$2" || fail "'$2' is not an example of $1"
	if command -v man >/dev/null; then
		man_text "$f" | grep -qxF -- "$2" || fail "$1: man shows the example '$2' otherwise"
	fi
	ok
}
# run PAGE CMD: CMD is an example of PAGE, and it succeeds.
run() {
	in_page "$1" "$2"
	bash -c "$2" || fail "example of $1 failed: $2"
	ok
}
