#!/bin/bash
# Check is for the unit tests only: a fresh copy of the tree, configured
# with the Check library hidden from pkg-config (a pkg-config directory
# holding every other module of the system), runs make paper (a small
# study: 1 trial of the single pattern, 1 artifact realisation of one
# driver model, no figures, no chain models) and make install; its
# configure says that the unit tests are off and why, and its ctest does
# not pass without them (one test stands in for them and fails, naming the
# package).  Configured again with Check visible, the same build has its
# unit tests back.
# (About 30 s on 2 cores, most of it compiling the copy at -O0.)
. "$(dirname "$0")/lib.sh"
# Nothing here runs the programs of BP_BIN: the copy builds its own.
[ "${BP_VALGRIND:-0}" = 1 ] && skip "the copy's programs do not run under valgrind: nothing to check"
grep -q '^BONEPOSE_SANITIZE:BOOL=ON$' "${BP_BUILD:?}/CMakeCache.txt" 2>/dev/null &&
	skip "the copy is not a sanitizer build: the normal build's make check runs this test"
for t in cmake make pkg-config cc tar; do
	command -v $t >/dev/null || skip "no $t"
done

# ---- the copy: the tree's files, no build ------------------------------
mkdir clone
if [ "$(git -C "$BP_SRC" rev-parse --show-toplevel 2>/dev/null)" = "$BP_SRC" ]; then
	# what a clone has, with the work tree's changes
	(cd "$BP_SRC" && git ls-files -z --cached --others --exclude-standard |
		tar --null -T - --ignore-failed-read -cf - 2>/dev/null) | tar -xf - -C clone
else
	(cd "$BP_SRC" && tar --exclude='./build*' --exclude=./out --exclude=./bench-results -cf - .) |
		tar -xf - -C clone
fi
[ -f clone/Makefile ] && [ -f clone/tests/CMakeLists.txt ] || fail "the copy of the tree"; ok
[ ! -e clone/build ] || fail "the copy has a build/"; ok

# ---- Check hidden from pkg-config ---------------------------------------
mkdir pc
IFS=: read -r -a dirs <<< "$(pkg-config --variable pc_path pkg-config)"
for d in "${dirs[@]}"; do
	for f in "$d"/*.pc; do
		[ -e "$f" ] || continue
		b=${f##*/}
		[ "$b" = check.pc ] || [ -e "pc/$b" ] || ln -s "$f" "pc/$b"
	done
done
hide=(env -u MAKEFLAGS -u MAKELEVEL -u MFLAGS PKG_CONFIG_LIBDIR="$T/pc" PKG_CONFIG_PATH=
	CMAKE_BUILD_TYPE=Debug)
! "${hide[@]}" pkg-config --exists check || fail "Check is not hidden"; ok
"${hide[@]}" pkg-config --exists gsl nlopt || fail "the build's modules are hidden too"; ok

# ---- make paper, make install -------------------------------------------
# (gnuplot is not needed without figures: when it is missing, make is told
# that deps-plot is done, so that the test installs nothing.)
old=()
"$BP_SRC/tools/install-deps" --check --plot > /dev/null 2>&1 || old=(-o deps-plot)
t0=$SECONDS
"${hide[@]}" make -C clone "${old[@]}" paper \
	PAPER_FLAGS='--trials 1 --realisations 1 --models knee-marker --no-figures --no-chain -q' > paper.log 2>&1 ||
	{ tail -n 30 paper.log >&2; fail "make paper without Check"; }
ok
echo "make paper without Check: $((SECONDS - t0)) s"
grep -q '^-- bonepose: the unit tests are off: the Check library (Debian package: check) was not found' paper.log ||
	fail "configure does not say that the unit tests are off: $(grep -i check paper.log | head -n 5)"; ok
grep -q '^2\. Table 3' clone/out/paper/report.txt || fail "make paper: no report"; ok
[ "$(grep -c '^finding-knee-marker/b	margin	1	' clone/out/paper/findings.tsv)" = 1 ] ||
	fail "make paper: no findings over the realisation ($(grep -v '^#' clone/out/paper/findings.tsv | head -n 3))"; ok
"${hide[@]}" make -C clone install DESTDIR="$T/stage" > install.log 2>&1 ||
	{ tail -n 30 install.log >&2; fail "make install without Check"; }
ok
[ -x stage/usr/local/bin/poseest ] && [ -x stage/usr/local/bin/bonepose-paper-study ] ||
	fail "make install without Check: $(find stage -maxdepth 4 | head)"; ok

# ---- ctest does not pass without the unit tests -------------------------
cd clone/build
[ -z "$(find . -maxdepth 2 -name 'check_*' -type f -perm -u+x)" ] || fail "unit tests built without Check"; ok
[ "$(ctest -N | grep -c ' unit\.')" = 1 ] && ctest -N | grep -q ' unit\.check-missing$' ||
	fail "ctest's unit tests without Check: $(ctest -N | grep ' unit\.')"; ok
if ctest -R '^unit\.' --output-on-failure > ctest.log 2>&1; then
	fail "ctest passes its unit tests without Check"
fi
grep -q 'the unit tests are off: .*(Debian package: check).*install it (tools/install-deps --test)' ctest.log ||
	fail "the failing test does not say why: $(cat ctest.log)"; ok

# ---- Check installed later: the same build finds it ---------------------
if pkg-config --exists check; then
	env -u MAKEFLAGS -u MAKELEVEL -u MFLAGS cmake . > cmake.log 2>&1 || { tail cmake.log >&2; fail "reconfigure"; }
	nunit=$(ls "$BP_SRC"/tests/unit/check_*.c | wc -l)
	[ "$(ctest -N | grep -c ' unit\.check_[a-z0-9_]*$')" = "$nunit" ] ||
		fail "configured again with Check: $(ctest -N | grep -c ' unit\.check_') unit tests, not $nunit"; ok
	! ctest -N | grep -q 'unit\.check-missing' || fail "the stand-in test stays with Check found"; ok
	! grep -q 'unit tests are off' cmake.log || fail "configure with Check says the tests are off"; ok
fi
done_ok
