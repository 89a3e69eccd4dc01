#!/bin/bash
# Every man page, as configured into the build tree (BUILD/share/man, what
# make install installs), renders without warnings (groff -ww, mandoc
# -Tlint) and carries the project's version; every program has a man page
# and answers --help and --version with that version, and so do the
# installed tools (bonepose-sweep, bonepose-paper-study, bonepose-session).
. "$(dirname "$0")/lib.sh"
BP_BUILD=${BP_BUILD:?BP_BUILD must name the build tree}
version=$(sed -n 's/^#define BP_VERSION "\(.*\)"$/\1/p' "$BP_BUILD/include/bonepose/version.h")
[ -n "$version" ] || fail "no BP_VERSION in $BP_BUILD/include/bonepose/version.h"
grep -q "^project(bonepose VERSION $version " "$BP_SRC/CMakeLists.txt" || fail "version.h says $version, CMakeLists.txt does not"; ok
nsrc=$(ls "$BP_SRC"/man/man*/*.[157] | wc -l)
assert_eq "$(ls "$BP_BUILD"/share/man/man*/*.[157] | wc -l)" "$nsrc" "every page configured"
for page in "$BP_BUILD"/share/man/man*/*.[157]; do
	assert_eq "$(sed -n 's/^\.Os //p' "$page")" "bonepose $version" "$page: .Os line"
	! grep -n '@[A-Z_]*@' "$page" || fail "$page: a placeholder left"; ok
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
# As man(1) shows them: every example line (.Dl) and every line of a
# literal display (but those holding a TAB, shown as spaces) as written,
# so that it can be pasted; no option with three dashes (.Fl --x); no
# quotation opened inside another (.Ql A , Ql B nests the second in the
# first); no escape left unprinted.
command -v man >/dev/null || fail "no man(1) (Debian package man-db)"
for page in "$BP_BUILD"/share/man/man*/*.[157]; do
	man_text "$page" > shown.txt
	{ sed -n 's/^\.Dl //p' "$page"
	  awk '/^\.Bd -literal/ { b = 1; next } /^\.Ed/ { b = 0 } b && !/^\./ && !/\t/' "$page"; } |
		man_unescape | sed 's/^ *//' | grep -v '^$' > examples.txt || true
	while IFS= read -r l; do
		grep -qxF -- "$l" shown.txt || fail "${page##*/}: man shows '$l' otherwise"
	done < examples.txt; ok
	! grep -n -- '---[A-Za-z]' shown.txt || fail "${page##*/}: an option with three dashes"; ok
	! grep -n '\\[([]' shown.txt || fail "${page##*/}: an escape left in the text"; ok
	LC_ALL=C awk -v f="${page##*/}" '{ s = $0; gsub(/\342\200\230/, "\001", s); gsub(/\342\200\231/, "\002", s)
		gsub(/\342\200\234/, "\003", s); gsub(/\342\200\235/, "\004", s)
		n = split(s, ch, "")
		for (i = 1; i <= n; i++)
			if (ch[i] == "\001" || ch[i] == "\003") { if (d[ch[i]]++) { print f ": a quotation inside another: " $0; bad = 1 } }
			else if (ch[i] == "\002" && d["\001"]) d["\001"]--
			else if (ch[i] == "\004" && d["\003"]) d["\003"]--
	} END { exit bad }' shown.txt >&2 || fail "${page##*/}: nested quotations"; ok
done
for src in "$BP_SRC"/src/*.c; do
	prog=$(basename "$src" .c)
	[ -f "$BP_BUILD/share/man/man1/$prog.1" ] || fail "$prog has no man page"; ok
	"$prog" --help | head -n 1 | grep -q "^Usage: $prog" || fail "$prog --help"; ok
	assert_eq "$("$prog" --version | head -n 1)" "$prog (bonepose) $version" "$prog --version"
	expect_err 2 "$prog: " "$prog" --no-such-option
done
# The installed tools (shell scripts, no main()): a page each, and in the
# source tree their own names (install.sh checks the installed ones).
for t in sweep paper-study session; do
	[ -f "$BP_BUILD/share/man/man1/bonepose-$t.1" ] || fail "bonepose-$t has no man page"; ok
	"$BP_SRC/tools/$t" --help | head -n 1 | grep -q "^$t: " || fail "tools/$t --help"; ok
	assert_eq "$("$BP_SRC/tools/$t" --version)" "$t (bonepose) $version" "tools/$t --version"
	assert_eq "$("$BP_SRC/tools/$t" -V)" "$t (bonepose) $version" "tools/$t -V"
done
done_ok
