#!/bin/bash
# stagen in the paper's pipeline, on fblgen's model (skipped, exit 77, until
# fblgen, poseest and gskin are built):
#  - on a noise-free fblgen stream, with --fixed every marker's artifact
#    in the true femoral frame has Table 2's mean and SD (0.05 mm);
#  - the static frame carries no artifact; landmarks and shank untouched;
#  - with --mislocate +5 and no other error, poseest calibrated on the
#    mislocated static reproduces exactly the kinematics of a femoral frame
#    turned 5 deg internally, whose internal rotation is offset by about
#    -5 deg (the tibia appears externally rotated) and whose abduction
#    shows the cross-talk -asin(sin 5 sin flexion) of the turned flexion
#    axis; flexion almost unchanged.
. "$(dirname "$0")/lib.sh"
for p in fblgen poseest gskin; do
	[ -x "$BP_BIN/$p" ] || skip "$p not built yet"
done
TABLE=$BP_SRC/data/stagen-table2.tsv
C12=ATH1,ATH2,ATH3,ATH4,LTH1,LTH2,LTH3,LTH4,PTH1,PTH2,PTH3,PTH4
femstats() {
	awk -F '\t' -v K="$4" -f "$BP_SRC/tests/cli/stagen-femstats.awk" "$3" "$1" "$2"
}
unchanged_except() {
	paste <(grep -v '^#' "$1") <(grep -v '^#' "$2") | awk -F '\t' -v pat="$3" '
	NR == 1 { n = NF / 2; for (i = 1; i <= n; i++) keep[i] = ($i !~ pat); next }
	{ for (i = 1; i <= n; i++) if (keep[i] && $i != $(i + n)) { print "row " NR " col " i; exit 1 } }'
}

fblgen > move.tsv
fblgen --static > static.tsv

for drv in shared marker; do
	for model in knee hip mix; do
		stagen -q -S 3 --fixed -d $drv -m $model move.tsv > sta.tsv
		set -- $(femstats move.tsv sta.tsv "$TABLE" 1)
		echo "fblgen, $model/$drv: max |mean err| $1, max |SD err| $2 mm over $3 coordinates" >&2
		assert_eq "$3" 36 "$model/$drv: twelve markers, three axes"
		assert_close "$1" 0 0.05 "$model/$drv: mean per marker and axis"
		assert_close "$2" 0 0.05 "$model/$drv: SD per marker and axis"
		unchanged_except move.tsv sta.tsv '^(ATH|LTH|PTH)[1-4][.]' ||
			fail "$model/$drv: landmarks or shank moved"; ok
	done
done
# After addnoise (landmarks exact), the same.
addnoise -S 4 move.tsv | stagen -q --fixed > noisy-sta.tsv
addnoise -S 4 move.tsv > noisy.tsv
set -- $(femstats noisy.tsv noisy-sta.tsv "$TABLE" 1)
assert_close "$1" 0 0.05 "after addnoise: means"
assert_close "$2" 0 0.05 "after addnoise: SDs"

# The static: no artifact.
stagen --static static.tsv > st.tsv
unchanged_except static.tsv st.tsv '^$' || fail "static changed"; ok

# Mislocation.
stagen --static --mislocate 5 static.tsv > static-ml.tsv
poseest --static static-ml.tsv --method svd --cluster "$C12" < move.tsv | gskin > est.tsv
fblgen | gskin > nom.tsv
# The exact expectation: the movement's own landmarks mislocated.
stagen --static --mislocate 5 move.tsv | gskin > expect.tsv
d=$(maxabsdiff est.tsv expect.tsv flexion abduction internal)
assert_close "$d" 0 1e-6 "poseest carries the calibrated mislocation exactly"
paste <(col nom.tsv flexion) <(col est.tsv flexion) <(col nom.tsv abduction) \
	<(col est.tsv abduction) <(col nom.tsv internal) <(col est.tsv internal) > cmp.tsv
read -r fl ab in inmin inmax abx < <(awk '{ d = atan2(0, -1) / 180; n++
	ef = $2 - $1; ea = $4 - $3; ei = $6 - $5
	sf += ef; si += ei; if (n == 1 || ei < mn) mn = ei; if (n == 1 || ei > mx) mx = ei
	# abduction cross-talk of the turned axis: -asin(sin 5 sin flexion)
	x = ea + atan2(sin(5 * d) * sin($1 * d), 1) / d; if (x < 0) x = -x; if (x > ax) ax = x
	a = ea < 0 ? -ea : ea; if (a > am) am = a }
	END { printf "%.4f %.4f %.4f %.4f %.4f %.4f\n", sf / n, am, si / n, mn, mx, ax }' cmp.tsv)
echo "mislocate +5: flexion error mean $fl, abduction |error| max $ab (model residual $abx), internal error mean $in [$inmin, $inmax] deg" >&2
assert_close "$in" -4.5 0.6 "internal rotation offset about -5 deg (femur frame internally rotated)"
awk -v a="$inmin" -v b="$inmax" 'BEGIN { exit !(a > -5.1 && b < -2) }' || fail "internal error range [$inmin, $inmax]"; ok
assert_close "$fl" 0 0.5 "flexion almost unchanged"
awk -v a="$ab" 'BEGIN { exit !(a > 3 && a < 6) }' || fail "abduction cross-talk at high flexion ($ab)"; ok
assert_close "$abx" 0 1 "abduction cross-talk follows -asin(sin 5 sin flexion)"
stagen --static --mislocate -5 static.tsv > static-mlm.tsv
poseest --static static-mlm.tsv --method svd --cluster "$C12" < move.tsv | gskin > estm.tsv
inm=$(paste <(col nom.tsv internal) <(col estm.tsv internal) | awk '{ s += $2 - $1; n++ } END { printf "%.4f", s / n }')
echo "mislocate -5: internal error mean $inm deg" >&2
assert_close "$inm" 4.5 0.6 "-5 deg: offset about +5 deg"
# The EXAMPLES of stagen(1), as written in the page, in order.
sed -n '/^\.Sh EXAMPLES/,/^\.Sh SEE/p' "$BP_SRC/man/man1/stagen.1" | sed -n '/^\.Bd/,/^\.Ed/p' \
	| grep -v '^\.' | sed 's/\\e$/\\/' > examples.sh
assert_eq "$(grep -c . examples.sh)" 7 "stagen(1): seven example lines"
mkdir ex && (cd ex && bash -e -o pipefail ../examples.sh > out.txt) || fail "an example of stagen(1) failed"; ok
grep -q '^estimate ' ex/out.txt || fail "stagen(1) example: the errstats table"; ok
assert_eq "$(grep -c '^# realisation:' ex/subject3.tsv)" 1 "stagen(1) example: one subject"
grep -q '^# stagen.pattern: fixed' ex/art.tsv || fail "stagen(1) example: the fixed pattern"; ok
done_ok
