#!/bin/bash
# make install, tested: the build tree installed into a temporary prefix
# (cmake --install BUILD --prefix DIR, as a packager does) holds the
# programs, libbonepose, the core headers (not the program-support tier's
# bpprog.h), bonepose.pc, the man pages of this version, the data, the
# user's tools and the docs; nothing installed names the source tree; the
# installed programs and tools find the installed data from their own place
# (the tree is relocatable); and a C program built with
# "cc $(pkg-config --cflags --libs bonepose)" links against the installed
# library and reads a stream, and so does doc/library.md's example program
# (ptmean.c, taken from the installed doc: it compiles without a warning
# and prints what awk computes from the same stream).
#
# BP_SHARED_TEST=1 (the ctest test cli.install-shared): the same with
# a second build of bonepose as a shared library (-DBUILD_SHARED_LIBS=ON,
# about 20 s of compiling), its soname and its exported symbols (those
# its headers declare) checked too.
. "$(dirname "$0")/lib.sh"
BP_BUILD=${BP_BUILD:?BP_BUILD must name the build tree}
command -v cc >/dev/null || skip "no C compiler (cc)"
command -v pkg-config >/dev/null || skip "no pkg-config"
version=$(sed -n 's/^#define BP_VERSION "\(.*\)"$/\1/p' "$BP_BUILD/include/bonepose/version.h")
[ -n "$version" ] || fail "no BP_VERSION in $BP_BUILD/include/bonepose/version.h"

build=$BP_BUILD
shared=0
if [ "${BP_SHARED_TEST:-0}" = 1 ]; then
	shared=1
	build=$T/build-shared
	cmake -S "$BP_SRC" -B "$build" -DBUILD_SHARED_LIBS=ON -DBONEPOSE_BUILD_TESTS=OFF \
		> cmake.log 2>&1 || { tail -n 20 cmake.log >&2; fail "configure the shared build"; }
	cmake --build "$build" -j 2 > build.log 2>&1 || { tail -n 20 build.log >&2; fail "shared build"; }
	ok
fi

P=$T/prefix
cmake --install "$build" --prefix "$P" > install.log 2>&1 || { tail -n 20 install.log >&2; fail "cmake --install"; }
ok
pc=$(find "$P" -name bonepose.pc)
[ -n "$pc" ] && [ "$(printf '%s\n' "$pc" | wc -l)" = 1 ] || fail "one bonepose.pc expected, found '$pc'"; ok
libdir=$(dirname "$(dirname "$pc")")

# ---- what is installed --------------------------------------------------
for p in "$BP_SRC"/src/*.c; do
	p=$(basename "$p" .c)
	[ -x "$P/bin/$p" ] || fail "program $p not installed"
	[ -f "$P/share/man/man1/$p.1" ] || fail "man page of $p not installed"
done; ok
for t in bonepose-sweep bonepose-paper-study bonepose-session; do
	[ -x "$P/bin/$t" ] || fail "tool $t not installed"
	[ -f "$P/share/man/man1/$t.1" ] || fail "man page of $t not installed"
done; ok
for h in "$BP_SRC"/include/bonepose/*.h; do
	cmp -s "$h" "$P/include/bonepose/$(basename "$h")" || fail "header $(basename "$h") not installed"
done; ok
[ -f "$P/include/bonepose/version.h" ] || fail "version.h not installed"; ok
[ -z "$(find "$P" -name 'bpprog.h' -o -name '*.in' -o -name '*_internal.h' -o -name 'num_fast.h')" ] \
	|| fail "a private or template header installed: $(find "$P" -name 'bpprog.h' -o -name '*.in' -o -name '*_internal.h')"; ok
for d in "$BP_SRC"/data/*; do
	cmp -s "$d" "$P/share/bonepose/$(basename "$d")" || fail "data file $(basename "$d") not installed"
done; ok
for g in "$BP_SRC"/tools/grids/*.grid; do
	cmp -s "$g" "$P/share/bonepose/grids/$(basename "$g")" || fail "grid $(basename "$g") not installed"
done; ok
for h in paper-report paper-chain-report paper-figures plot-artifacts; do
	[ -x "$P/libexec/bonepose/$h" ] || fail "helper $h not installed"
done; ok
for h in paper-report.awk paper-chain-rows.tsv sta-wrong-table.awk; do
	cmp -s "$BP_SRC/tools/$h" "$P/libexec/bonepose/$h" || fail "helper file $h not installed"
done; ok
for f in README.md sweeps.md real-subject.md conventions.md; do
	[ -f "$P/share/doc/bonepose/$f" ] || fail "doc $f not installed"
done; ok
for m in "$P"/share/man/man*/*; do
	assert_eq "$(sed -n 's/^\.Os //p' "$m")" "bonepose $version" "$m: version"
done
if [ $shared = 1 ]; then
	so=$libdir/libbonepose.so.$version
	[ -f "$so" ] || fail "no $so"; ok
	readelf -d "$so" | grep -q "SONAME.*\[libbonepose\.so\.0\]" || fail "soname of $so: $(readelf -d "$so" | grep SONAME)"; ok
	[ "$(readlink "$libdir/libbonepose.so.0")" = "libbonepose.so.$version" ] || fail "no libbonepose.so.0 link"; ok
	[ -L "$libdir/libbonepose.so" ] || fail "no libbonepose.so link for the linker"; ok
	[ ! -e "$libdir/libbonepose.a" ] || fail "a static library in the shared install"; ok
	# The programs carry the core (they call its internal functions too).
	! readelf -d "$P/bin/poseest" | grep -q 'NEEDED.*libbonepose' || fail "poseest needs the shared library"; ok
	# The library exports its API and nothing else: the functions and
	# objects that the installed headers declare (gcc -aux-info lists the
	# functions of a translation unit that includes them all).
	for h in "$P"/include/bonepose/*.h; do printf '#include <bonepose/%s>\n' "$(basename "$h")"; done > api.c
	cc -std=c11 -fsyntax-only -aux-info api.aux -I"$P/include" api.c || fail "the installed headers together"
	{ grep -F "/* $P/include/bonepose/" api.aux | sed -n 's/^.*\*\/ extern [^(]*[ *]\([A-Za-z_][A-Za-z0-9_]*\) (.*$/\1/p'
	  cc -std=c11 -E -P -I"$P/include" api.c | sed -n 's/^extern [^(]*[ *]\(bp_[A-Za-z0-9_]*\) *\(\[[^]]*\]\)* *;$/\1/p'
	} | sort -u > api.txt
	[ "$(wc -l < api.txt)" -gt 200 ] || fail "the API from the headers: only $(wc -l < api.txt) names"; ok
	nm -D --defined-only "$so" | awk '{ print $NF }' | sort -u > exported.txt
	if ! cmp -s api.txt exported.txt; then
		diff api.txt exported.txt | sed -n 's/^< /declared, not exported: /p; s/^> /exported, not declared: /p' >&2
		fail "$so exports other symbols than its headers declare"
	fi; ok
	grep -qx bp_est_diag_names exported.txt || fail "the object bp_est_diag_names not exported"; ok
else
	[ -f "$libdir/libbonepose.a" ] || fail "no $libdir/libbonepose.a"; ok
fi
# No file installed names the source tree's data/ or man/ (the debugging
# information of a RelWithDebInfo build names its source files, as usual).
if grep -r -l -F -e "$BP_SRC/data" -e "$BP_SRC/man" -e "$BP_SRC/tools" "$P" > names.txt; then
	fail "installed files naming the source tree: $(tr '\n' ' ' < names.txt)"
fi; ok

# ---- a program built against the installed library ---------------------
# (Built in the tree's bin/ before the tree moves: bonepose.pc names the
# prefix it was installed into, as packagers expect.)
cat > bpcount.c <<'EOF'
/* Read a stream on standard input: its rows and the mean of column A.x;
 * then the installed artifact table, found by the library. */
#include <bonepose/bonepose.h>
#include <bonepose/sta.h>
#include <stdio.h>
#include <stdlib.h>

int main(void)
{
	struct bp_reader *r;
	struct bp_error err;
	struct bp_sta_table tab = {0, NULL, BP_RIGHT};
	double sum = 0;
	unsigned long n = 0;
	long col;
	char *path;
	int st;
	if (bp_reader_open(&r, NULL, 0, &err) != BP_OK ||
	    bp_reader_next_table(r) != BP_OK ||
	    (col = bp_reader_find(r, "A.x")) < 0) {
		fprintf(stderr, "bpcount: cannot read the stream\n");
		return 1;
	}
	while ((st = bp_reader_row(r)) == BP_OK) {
		sum += bp_reader_values(r)[col];
		n++;
	}
	if (st != BP_EOF) {
		fprintf(stderr, "bpcount: %s\n", bp_reader_error(r));
		bp_reader_close(r);
		return 1;
	}
	bp_reader_close(r);
	printf("bonepose %s (%d): %lu rows, mean A.x %.3f\n", BP_VERSION,
	       BP_VERSION_NUMBER, n, sum / (double)n);
	if (bp_sta_default_table_path(&path, &err) != BP_OK ||
	    bp_sta_table_load(&tab, path, &err) != BP_OK) {
		fprintf(stderr, "bpcount: %s\n", err.msg);
		return 1;
	}
	printf("%s: %zu markers\n", path, tab.n);
	bp_sta_table_free(&tab);
	free(path);
	return 0;
}
EOF
export PKG_CONFIG_PATH=$libdir/pkgconfig
unset PKG_CONFIG_LIBDIR
assert_eq "$(pkg-config --modversion bonepose)" "$version" "pkg-config --modversion"
libs=$(pkg-config --libs bonepose)
if [ $shared = 1 ]; then
	case " $libs " in *" -llapack "*) fail "shared: LAPACK in Libs ($libs)" ;; esac; ok
	case " $(pkg-config --static --libs bonepose) " in *" -llapack "*) ;;
		*) fail "shared: --static lacks LAPACK" ;; esac; ok
else
	for l in -lbonepose -llapack -lgsl -lnlopt -lm; do
		case " $libs " in *" $l "*) ;; *) fail "static: $l not in Libs ($libs)" ;; esac
	done; ok
fi
# Each installed header compiles alone, without a warning: it includes
# what it uses, and only installed headers.
for h in "$P"/include/bonepose/*.h; do
	# shellcheck disable=SC2046
	printf '#include <bonepose/%s>\nint bp_header_probe;\n' "$(basename "$h")" |
		cc -std=c11 -Wall -Wextra -Wpedantic -fsyntax-only -x c - $(pkg-config --cflags bonepose) 2> cc.log ||
		{ cat cc.log >&2; fail "$(basename "$h") does not compile alone"; }
	[ ! -s cc.log ] || fail "$(basename "$h") alone: $(cat cc.log)"
done; ok
# shellcheck disable=SC2046
cc -std=c11 -o "$P/bin/bpcount" bpcount.c $(pkg-config --cflags --libs bonepose) 2> cc.log \
	|| { cat cc.log >&2; fail "cc \$(pkg-config --cflags --libs bonepose)"; }
ok
# The example program of doc/library.md, as installed, compiles without a
# warning.
awk '/^```c$/ { getline; if ($0 ~ /^\/\* ptmean\.c:/) b = 1 } /^```$/ { b = 0 } b' \
	"$P/share/doc/bonepose/library.md" > ptmean.c
grep -q '^int main' ptmean.c || fail "no ptmean.c in doc/library.md"; ok
# shellcheck disable=SC2046
cc -std=c11 -Wall -Wextra -Wpedantic -o "$P/bin/ptmean" ptmean.c $(pkg-config --cflags --libs bonepose) 2> cc.log ||
	{ cat cc.log >&2; fail "doc/library.md's ptmean.c does not compile"; }
[ ! -s cc.log ] || fail "doc/library.md's ptmean.c: $(cat cc.log)"; ok
# ---- the installed tree works on its own, from wherever it is -----------
# Only the installed programs on PATH; no BONEPOSE_DATADIR.
unset BONEPOSE_DATADIR
mv "$P" "$T/moved"
P=$T/moved
libdir=$P/${libdir#"$T/prefix/"}
IPATH=$P/bin:/usr/bin:/bin
PATH=$IPATH fblgen > markers.tsv
PATH=$IPATH stagen --seed 3 markers.tsv > sta.tsv
assert_eq "$(sed -n 's/^# stagen.table: //p' sta.tsv | head -n 1)" "$P/share/bonepose/stagen-table2.tsv" \
	"installed stagen: the moved tree's table"
PATH=$IPATH "$P/bin/poseest" --version | grep -q "^poseest (bonepose) $version$" || fail "poseest --version"; ok
# The installed tools: the programs and data of their own tree.
PATH=$IPATH bonepose-sweep serial "$BP_SRC/tests/cli/data/sweep-small.grid" --dir sw -q
assert_eq "$(grep -vc '^#' sw/serial/method=svd,scale=1.tsv)" 8 "bonepose-sweep: a header, 6 trials, the pooled row"
grep -q "^# provenance: poseest $version " sw/serial/method=svd,scale=1.tsv \
	|| fail "bonepose-sweep ran other programs than the installed ones"; ok
# bonepose-session(1)'s example, on the installed programs.
cp "$BP_SRC/tests/data/walk.c3d" .
PATH=$IPATH run bonepose-session 'mkdir lab && for i in $(seq -w 1 10); do ln -s "$PWD/walk.c3d" lab/walk$i.c3d; done'
PATH=$IPATH run bonepose-session 'bonepose-session -a Y,Z,X -o lab-out lab' 2> session.err
tail -n 1 session.err | grep -q '^bonepose-session: 10 of 10 walks done: .*/lab-out/cycles.tsv (20 cycles), .*/lab-out/params.tsv$' ||
	fail "bonepose-session: the summary: $(tail -n 1 session.err)"; ok
PATH=$IPATH run bonepose-sweep 'bonepose-sweep tasks artifact-scale --dir scale -q'
PATH=$IPATH run bonepose-sweep 'head -n 3 scale/tasks.tsv' > scale.txt
grep -q "^# bonepose sweep tasks: grid $P/.*/share/bonepose/grids/artifact-scale.grid, 30 configurations" scale.txt ||
	fail "bonepose-sweep: the ready grid by name: $(head -n 1 scale.txt)"; ok
assert_eq "$(sed -n '3p' scale.txt | cut -f 1-3)" "1	estimator=geometric-4,scale=1	geometric-4" "bonepose-sweep: the first task"
PATH=$IPATH run bonepose-paper-study 'bonepose-paper-study --trials 1 --realisations 1 --models knee-marker --seed 5 --out study --no-figures -q'
grep -q '^2. Table 3' study/report.txt || fail "bonepose-paper-study: no report"; ok
grep -q 'paper' study/report.txt || fail "bonepose-paper-study: the paper's numbers"; ok
grep -q '^3b.2 ' study/report.txt || fail "bonepose-paper-study: section 3b (its rows' table)"; ok
PATH=$IPATH run bonepose-paper-study "sed -n '/^2. Table 3/,/^3. Table 4/p' study/report.txt" > t3.txt
[ "$(grep -c '^   SVD, 12 markers$' t3.txt)" = 1 ] && [ "$(tail -n 1 t3.txt | cut -c 1-10)" = "3. Table 4" ] &&
	grep -A 1 '^   SVD, 12 markers$' t3.txt | tail -n 1 | grep -q '^     paper  ' ||
	fail "bonepose-paper-study: Table 3 $(head -n 3 t3.txt)"; ok
# The tools installed call themselves by their installed names, and say
# their version.
for t in bonepose-sweep bonepose-paper-study bonepose-session; do
	assert_eq "$(PATH=$IPATH $t --version)" "$t (bonepose) $version" "$t --version"
	PATH=$IPATH $t --help > help.txt
	head -n 1 help.txt | grep -q "^$t: " || fail "$t --help: $(head -n 1 help.txt)"; ok
	! grep -n 'tools/\(sweep\|paper-study\)' help.txt || fail "$t --help names its source"; ok
done
expect_err 2 "bonepose-sweep: unknown command 'frobnicate'" env PATH="$IPATH" bonepose-sweep frobnicate
assert_eq "$(tail -n 1 "$T/.err")" "Try 'bonepose-sweep --help'." "bonepose-sweep: where to look"
expect_err 1 "bonepose-sweep: cannot read grid 'nosuch'" env PATH="$IPATH" bonepose-sweep tasks nosuch
expect_err 2 "bonepose-paper-study: unknown argument '--frobnicate'" env PATH="$IPATH" bonepose-paper-study --frobnicate
expect_err 2 "bonepose-paper-study: --trials must be" env PATH="$IPATH" bonepose-paper-study --trials x
PATH=$IPATH bonepose-paper-study --trials 1 --realisations 1 --models knee-marker --seed 5 --out study2 --no-figures --no-chain 2> log.txt
grep -q '^bonepose-paper-study: done in [0-9]* s: ' log.txt && ! grep -v '^bonepose-paper-study: ' log.txt ||
	fail "bonepose-paper-study's messages: $(head -n 3 log.txt)"; ok

printf '# bonepose markers 1\nframe\ttime\tA.x\tA.y\tA.z\n0\t0\t1.5\t0\t0\n1\t0.01\t2\tNaN\t0\n2\t0.02\t4\t1\t1\n# end 3\n' > in.tsv
lib=(env "LD_LIBRARY_PATH=$libdir${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}")
# doc/library.md's ptmean on three noisy trials after a table without the
# point: the means and times that awk computes from the same text.
{ cat in.tsv; PATH=$IPATH fblgen | PATH=$IPATH addnoise -S 1 -n 3; } > pt.tsv
"${lib[@]}" "$P/bin/ptmean" ATH1 pt.tsv > pt.out 2> pt.err || { cat pt.err >&2; fail "ptmean"; }
awk -F '\t' -v P=ATH1 '/^# bonepose/ { k++; h = 0; n = 0; sx = sy = sz = 0; split("", c); next }
	/^# end/ { if (n) printf "table %d: %s %.3f %.3f %.3f mm, %d frames, %g to %g s\n", k - 1, P,
		sx / n, sy / n, sz / n, n, t0, t1; next }
	/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
	(P ".x") in c && $(c[P ".x"]) != "NaN" { sx += $(c[P ".x"]); sy += $(c[P ".y"]); sz += $(c[P ".z"])
		if (!n) t0 = $(c["time"]); t1 = $(c["time"]); n++ }' pt.tsv > pt.want
assert_eq "$(wc -l < pt.want)" 3 "ptmean: awk's three tables"
assert_eq "$(cat pt.out)" "$(cat pt.want)" "ptmean: doc/library.md's example"
assert_eq "$("${lib[@]}" "$P/bin/ptmean" A < pt.tsv)" "table 0: A 2.750 0.500 0.500 mm, 2 frames, 0 to 0.02 s" \
	"ptmean: standard input, a row with NaN left out"
head -c 20000 pt.tsv > ptcut.tsv
if "${lib[@]}" "$P/bin/ptmean" ATH1 ptcut.tsv > /dev/null 2> pt.err; then fail "ptmean read a cut stream"; fi
grep -q '^ptmean: ptcut.tsv:[0-9]*: stream cut short' pt.err || fail "ptmean: '$(cat pt.err)'"; ok
if "${lib[@]}" "$P/bin/ptmean" ATH1 nosuch.tsv 2> pt.err; then fail "ptmean read no file"; fi
assert_eq "$(cat pt.err)" "ptmean: nosuch.tsv: No such file or directory" "ptmean: no file"
run=("${lib[@]}" "$P/bin/bpcount")
"${run[@]}" < in.tsv > out.txt 2> err.txt || { cat err.txt >&2; fail "bpcount"; }
v=$(echo "$version" | awk -F . '{ print 10000 * $1 + 100 * $2 + $3 }')
assert_eq "$(sed -n 1p out.txt)" "bonepose $version ($v): 3 rows, mean A.x 2.500" "bpcount: the stream"
assert_eq "$(sed -n 2p out.txt)" "$P/share/bonepose/stagen-table2.tsv: 12 markers" "bpcount: the installed table, found from its own place"
# A bad stream is the library's located message.
printf '# bonepose markers 1\nframe\ttime\tA.x\n0\t0\tx\n# end 1\n' > bad.tsv
if "${run[@]}" < bad.tsv > /dev/null 2> err.txt; then fail "bpcount accepted a bad stream"; fi
grep -q "^bpcount: <stdin>:3: " err.txt || fail "bpcount: message '$(cat err.txt)'"; ok
done_ok
