#!/bin/bash
# Every man page renders without warnings (groff -ww, mandoc -Tlint), and
# every program has a man page and answers --help and --version.
. "$(dirname "$0")/lib.sh"
for page in "$BP_SRC"/man/man*/*.[157]; do
	out=$(groff -mandoc -ww -z "$page" 2>&1) || fail "groff failed on $page"
	[ -z "$out" ] || fail "groff warnings on $page: $out"; ok
	if command -v mandoc >/dev/null; then
		out=$(mandoc -Tlint -W warning "$page" 2>&1) || fail "mandoc: $page: $out"
		[ -z "$out" ] || fail "mandoc warnings on $page: $out"; ok
	fi
	if command -v man >/dev/null; then
		MANWIDTH=80 man -l "$page" > /dev/null 2> err.txt || fail "man -l $page"
		[ ! -s err.txt ] || fail "man -l $page: $(cat err.txt)"; ok
	fi
done
for src in "$BP_SRC"/src/*.c; do
	prog=$(basename "$src" .c)
	[ -f "$BP_SRC/man/man1/$prog.1" ] || fail "$prog has no man page"; ok
	"$prog" --help | head -n 1 | grep -q "^Usage: $prog" || fail "$prog --help"; ok
	"$prog" --version | grep -q "^$prog (bonepose) " || fail "$prog --version"; ok
	expect_err 2 "$prog: " "$prog" --no-such-option
done
done_ok
