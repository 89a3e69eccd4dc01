#!/bin/bash
# The recording workflow of doc/real-subject.md, section 9, run as the
# document writes it (tools/plot-walk takes the commands from it) on
# tests/data/walk.c3d: the streams of every step, the figures when
# gnuplot is installed, and the figures the document states.
. "$(dirname "$0")/lib.sh"

W=$BP_SRC/tests/data/walk.c3d
[ -f "$W" ] || fail "$W is missing"
fig=--no-figures
command -v gnuplot > /dev/null && fig=
"$BP_SRC/tools/plot-walk" --bindir "$BP_BIN" --c3d "$W" --work work $fig out 2> log.txt ||
	fail "plot-walk: $(tail -n 3 log.txt)"
ok
D=$BP_SRC/doc/real-subject.md
# The document's text on one line, blanks squeezed, for its figures.
DOC=$(tr '\n' ' ' < "$D" | tr -s ' ')
cd work
assert_eq "$(grep -c "^[a-z]" commands.sh)" 12 "the document's commands"

# 1-3: the events from the file, no gaps, 6 Hz.
grep -q '^# events.right.foot-strike: 0.1405 1.22$' walk.tsv || fail "C3D events"; ok
grep -q '^# gapfill.gaps: 0 found' filled.tsv || fail "no gaps in the markers"; ok
grep -q '^# lowpass.cutoff: 6 Hz (-3 dB of the double pass)$' smooth.tsv || fail "6 Hz"; ok
# 4: the comparison, as the document states it.
for k in right.foot-strike:'-4.17 -3.56' right.foot-off:'-2.98 -3.19' left.foot-strike:'-3.93 -3.57' left.foot-off:'-2.62 -1.13'; do
	assert_eq "$(sed -n "s/^# gaitevents.compare.${k%%:*}: //p" events.tsv)" "${k#*:}" "compare ${k%%:*}"
	case $DOC in *"$(echo "${k#*:}" | sed 's/-/−/g; s/ / and /')"*) ok ;; *) fail "the document's ${k%%:*} differences" ;; esac
done
# 5: one cycle per side, 101 points, the knee flexion as the document says.
for s in right left; do
	assert_eq "$(grep -c '^# end 101$' $s.tsv)" 1 "$s: one cycle"
done
# numbered within the trial, both sides together: the right one first
assert_eq "$(grep '^# cycle: ' right.tsv left.tsv | tr '\n' ' ')" "right.tsv:# cycle: 0 left.tsv:# cycle: 1 " "cycle numbers"
feat() {
	awk -F '\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) if ($i == "flexion") c = i; h = 1; next }
		{ p = $1; v = $c; if (p == 0) hs = v; if (p <= 25 && v > lp) { lp = v; lpp = p }
		  if (p >= 25 && p <= 55 && (sm == "" || v < sm)) { sm = v; smp = p }
		  if (p >= 55 && v > sw) { sw = v; swp = p } }
		END { printf "%.1f, a loading peak of %.1f deg at %d %%, a stance minimum of %.1f deg at %d %%, a swing peak of %.1f deg at %d %%\n", hs, lp, lpp, sm, smp, sw, swp }' "$1"
}
r=$(feat right.tsv)
printf 'right knee flexion: %s\n' "$r"
case $DOC in *"$(echo "$r" | cut -d, -f1) deg at foot strike, $(echo "$r" | cut -d, -f2- | sed 's/^ //')"*) ok ;; *) fail "the document's right flexion ($r)" ;; esac
l=$(feat left.tsv | sed 's/a loading peak of //; s/a stance minimum of //; s/a swing peak of //; s/ deg at/ at/g')
printf 'left knee flexion: %s\n' "$l"
case $DOC in *"over the left: $l"*) ok ;; *) fail "the document's left flexion ($l)" ;; esac
# 5: the translations are 0 by construction (both origins midway
# between the knee marker and the knee centre).
for s in right left; do
	assert_eq "$(col $s.tsv anterior proximal medial | awk '{ for (i = 1; i <= NF; i++) if ($i != 0) b++ } END { print NR, b + 0 }')" "101 0" "$s: translations 0"
done
# Plug-in Gait's own flexion over the same cycles (the events of the
# same filtered heel and toe markers; the model outputs keep the file's
# axes: flexion is x), as the document states it, and
# bonepose's offset from it.
c3dtobp -q --model-outputs --axes Y,Z,X -p '?PSI,?HEE,?TOE,?KneeAngles' walk.c3d |
	lowpass -q -f 6 -c '?PSI.*,?HEE.*,?TOE.*' | gaitevents -q > pig.tsv
gaitcycles -q -s right -c RKneeAngles.x -r RKneeAngles.x=flexion pig.tsv > pigr.tsv
gaitcycles -q -s left -c LKneeAngles.x -r LKneeAngles.x=flexion pig.tsv > pigl.tsv
pr=$(feat pigr.tsv | sed 's/a loading peak of //; s/a stance minimum of //; s/a swing peak of //; s/ deg at/ at/g')
pl=$(feat pigl.tsv | sed 's/a loading peak of //; s/a stance minimum of //; s/a swing peak of //; s/ deg at/ at/g')
printf 'Plug-in Gait knee flexion: right %s; left %s\n' "$pr" "$pl"
case $DOC in *"over the same cycles: $pr (right); $pl (left)"*) ok ;; *) fail "the document's Plug-in Gait flexion ($pr; $pl)" ;; esac
for s in right:1.5:pigr left:0.5:pigl; do
	set -- $(echo "$s" | tr : ' ')
	assert_close "$(paste <(col $1.tsv flexion) <(col $3.tsv flexion) | awk '{ d += $1 - $2 } END { printf "%.2f", d / NR }')" "$2" 0.05 "$1: mean offset from Plug-in Gait"
done
assert_close "$(sed -n 's/^# cycle.events.right.foot-off: //p' right.tsv)" 65.9 0.05 "right foot off"
# 7: the tidy table parses as one numeric table (the side as text).
assert_eq "$(sed 's/#.*//' walk-tidy.tsv | awk -F '\t' 'NF && !h { h = 1; n = NF; next } NF { r++; if (NF != n) b++
	for (i = 1; i <= NF; i++) if (i != 3 && $i !~ /^-?[0-9.]+$/) b++ } END { print r, b + 0 }')" "202 0" "tidy table"
# bonepose(7), RECORDINGS AS LABORATORIES HAVE THEM, shows the same
# workflow: its block runs and gives the same cycles.
mkdir ../man7 && cp walk.c3d ../man7/ && cd ../man7
sed -n '/^\.Sh RECORDINGS AS LABORATORIES/,/^\.Ed/p' "$BP_SRC/man/man7/bonepose.7" |
	sed -n '/^\.Bd -literal/,/^\.Ed/p' | sed '1d;$d; s/\\e$/\\/' > block.sh
assert_eq "$(grep -c '^[a-z]' block.sh)" 11 "bonepose(7): the block's commands"
[ -z "$fig" ] || sed -i '/bpplot/d; /|$/d' block.sh
bash -eu -o pipefail block.sh 2> log.txt || fail "bonepose(7) block: $(tail -n 3 log.txt)"; ok
for f in right left walk-tidy; do
	cmp -s $f.tsv ../work/$f.tsv || fail "bonepose(7) block: $f.tsv differs from the document's"; ok
done
cd ../work
# 6: the figures.
if [ -z "$fig" ]; then
	for f in walk-cycles walk-mean; do
		assert_eq "$(od -An -tu1 -j16 -N8 ../out/$f.png | awk '{ printf "%dx%d", $1 * 16777216 + $2 * 65536 + $3 * 256 + $4, $5 * 16777216 + $6 * 65536 + $7 * 256 + $8 }')" 960x360 "$f.png size"
		grep -q 'abduction (deg)' ../out/$f.svg || fail "$f.svg"; ok
	done
	grep -q 'flexion (n = 2)' ../out/walk-mean.svg || fail "the mean's key"; ok
fi
done_ok
