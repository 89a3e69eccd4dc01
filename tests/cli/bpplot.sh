#!/bin/bash
# bpplot end to end: the gnuplot script it writes (--script, so without
# gnuplot too): terminal, layout, labels with units, the data blocks (a
# curve per table, or the mean and mean +- SD computed independently
# here), the event lines; then, when gnuplot is installed (CI installs
# it), the PNG (its size from the file's header) and the SVG (its size
# and text); no gnuplot is a clear error; bad options and unlike tables;
# hostile texts (C3D labels, metadata, names, options) that gnuplot must
# not run; the figure on standard output, and on a full disk.
. "$(dirname "$0")/lib.sh"

fblgen | addnoise -q -S 1 -n 3 > m3.tsv
fblgen --static > static.tsv
poseest -q -s static.tsv m3.tsv | gskin > k3.tsv

# The default: the six kinematics, a curve per table, against time.
bpplot --script k.gp -o k.png k3.tsv
grep -q '^set terminal pngcairo noenhanced size 960,660 font "Sans,10"$' k.gp || fail "terminal: $(grep terminal k.gp)"; ok
grep -q "^set output 'k.png'$" k.gp || fail "output"; ok
grep -q "^set multiplot layout 2,3 title 'k3.tsv: 3 tables' font \",12\"$" k.gp || fail "layout"; ok
grep -q "^set xlabel 'time (s)'$" k.gp || fail "xlabel"; ok
for l in 'flexion (deg)' 'abduction (deg)' 'internal (deg)' 'anterior (mm)' 'proximal (mm)' 'medial (mm)'; do
	grep -qxF "set ylabel '$l'" k.gp || fail "ylabel $l"; ok
done
assert_eq "$(grep -c '^plot ' k.gp)" 6 "six panels"
# The data block: x then the six columns, three tables of 110 rows as
# index blocks; trial 1's flexion is the stream's.
awk '/^\$G0 << EOD$/ { d = 1; next } /^EOD$/ { d = 0 } d' k.gp > block.tsv
assert_eq "$(grep -c . block.tsv)" 330 "data rows"
assert_eq "$(awk 'p == "" && $0 == "" { n++ } { p = $0 } END { print n + 0 }' block.tsv)" 2 "three index blocks"
awk '/^# bonepose/ { t++ } t == 2' k3.tsv > t1.tsv
paste <(col t1.tsv flexion) <(awk -v RS= 'NR == 2' block.tsv | cut -f 2) | awk '$1 != $2 { exit 1 }' || fail "trial 1 data"; ok
grep -q "index 2 using 1:2 with lines lw 1.5 lc rgb \"#2ca02c\" title 'trial 2'" k.gp || fail "third curve, keyed"; ok

# Cycles: percent on x, the mean +- SD over the tables.
fblgen --cycles 4 | addnoise -q -S 2 | gskin | gaitevents -q -F -e right.foot-strike=0,110,220,330 | gaitcycles -q > cyc.tsv
bpplot -m --sd 2 -y flexion+abduction,medial --script c.gp -o c.svg cyc.tsv
grep -q '^set terminal svg noenhanced size 660,360' c.gp || fail "svg terminal"; ok
grep -q "^set xlabel 'gait cycle (%)'$" c.gp || fail "percent label"; ok
grep -q '^set xrange \[0:100\]$' c.gp || fail "percent range"; ok
grep -qxF "set ylabel 'flexion, abduction (deg)'" c.gp || fail "two-column label"; ok
grep -q "title 'cyc.tsv: 3 tables, mean ± 2 SD'" c.gp || fail "mean title"; ok
awk '/^\$M0 << EOD$/ { d = 1; next } /^EOD$/ { d = 0 } d' c.gp > mean.tsv
assert_eq "$(grep -c . mean.tsv)" 101 "101 mean rows"
# Row 51 (50 %): the mean and SD of the three cycles' flexion, here.
want=$(awk '/^# bonepose/ { t++ } !/^#/ && $1 == 50 { print $4 }' cyc.tsv | awk '{ s += $1; q += $1 * $1; n++ } END { m = s / n; sd = sqrt((q - n * m * m) / (n - 1)); printf "%.6f %.6f %.6f\n", m, m - 2 * sd, m + 2 * sd }')
got=$(sed -n 51p mean.tsv | awk '{ printf "%.6f %.6f %.6f\n", $2, $3, $4 }')
assert_eq "$got" "$want" "mean and mean +- 2 SD at 50 %"
grep -q 'filledcurves fc rgb "#1f77b4" fs transparent solid 0.22' c.gp || fail "band"; ok
grep -q "title 'flexion (n = 3)'" c.gp || fail "mean key"; ok
# Events as lines at their mean percent.
gaitcycles -q cyc.tsv > /dev/null 2>&1 || true
fblgen --cycles 3 | gskin | gaitevents -q -F -e right.foot-strike=0,110,220 -e right.foot-off=70,180 -e left.foot-strike=55,165 | gaitcycles -q > ev.tsv
bpplot -m -e -y flexion --script e.gp -o e.png ev.tsv
grep -q '^set arrow 2 from 63.636, graph 0 to 63.636, graph 1 nohead dt 2' e.gp || fail "foot-off line: $(grep arrow e.gp)"; ok
grep -q "^set label 1 'opposite foot-strike' at 50, graph 0.03" e.gp || fail "opposite strike label: $(grep label e.gp)"; ok
# Groups: one colour each, named.
bpplot -m -L slow,fast -y flexion --script g.gp -o g.png ev.tsv ev.tsv
grep -q "lc rgb \"#1f77b4\" title 'slow (n = 2)'" g.gp && grep -q "lc rgb \"#d62728\" title 'fast (n = 2)'" g.gp || fail "groups"; ok
# A glob: a panel per column; the layout and size by option.
bpplot -y 'ATH1.*' -l 1x3 -s 900x300 -t 'ATH1' --script a.gp -o a.png m3.tsv
grep -q "^set multiplot layout 1,3 title 'ATH1'" a.gp || fail "glob layout"; ok
grep -qxF "set ylabel 'ATH1.y (mm)'" a.gp || fail "marker unit"; ok

# Text from the data, the options and the file names reaches gnuplot as
# inert strings (issue 20): C3D point labels that would run a command in a
# gnuplot double-quoted string (backquotes), close a single-quoted one (a
# quote, two quotes before a backquote), expand a macro (@), read as
# enhanced-text markup or as XML; an event name and a cycle number in the
# metadata, an input and an output name, a legend, a title (two lines and
# a TAB) and axis labels alike.  The script holds no backquote or '@'
# outside its single-quoted strings (gnuplot expands both elsewhere, in
# double-quoted strings too); with gnuplot, nothing runs (no pwn* file
# appears) and every text is in the SVG as it was given.
labels='A`touch${IFS}pwn1`,B$(touch${IFS}pwn2),C'"'"'`touch${IFS}pwn3`,D'"''"'`touch${IFS}pwn4`,E@GPVAL_PWD^_{}&<b>,F"`touch${IFS}pwn5`"'
perl "$BP_SRC/tests/cli/badinput/mkc3d.pl" hostile.c3d "$labels" 201
hin='in`touch${IFS}pwn6`'"'"'x.tsv'
c3dtobp hostile.c3d | gaitevents -q -F -e right.foot-strike=0,100,200 | gaitcycles -q |
	sed -e 's/^# cycle: \(.*\)$/# cycle: \1`touch${IFS}pwn7`/' \
	    -e 's/^# cycle.side: right$/&\n# cycle.events.right.H`touch${IFS}pwn8`'"''"'x: 50/' > "$hin"
assert_eq "$(grep -m 1 '^frame' "$hin" | tr '\t' '\n' | sed -n 's/\.x$//p' | paste -sd ,)" "$labels" "the hostile labels in the stream"
hfig='o`touch${IFS}pwn9`'"'"'.svg'
htitle=$(printf 'T`touch${IFS}pwna`\tone\ntwo@GPVAL_PWD')
bpplot -e -y '*.x,*.y+*.z' --script h1.gp -o "$hfig" "$hin"
bpplot -m -y 'A*.y' -L 'L`touch${IFS}pwnb`,M'"'"'`touch${IFS}pwnc`' -t "$htitle" \
	--xlabel 'X`touch${IFS}pwnd`' --ylabel 'Y`touch${IFS}pwne`' --script h2.gp -o h2.svg "$hin" "$hin"
# outside_single GP: the backquotes and '@' of the script outside
# single-quoted strings ('...': no escapes; "...": backslash escapes)
outside_single() {
	awk '{ q = ""; for (i = 1; i <= length($0); i++) { c = substr($0, i, 1)
		if (q == "'\''") { if (c == "'\''") q = ""; continue }
		if (q == "\"") { if (c == "\\") { i++; continue } if (c == "\"") { q = ""; continue } }
		else if (c == "'\''" || c == "\"") { q = c; continue }
		if (c == "`" || c == "@") n++ } } END { print n + 0 }' "$1"
}
for s in h1.gp h2.gp; do
	assert_eq "$(outside_single "$s")" 0 "$s: backquotes or '@' outside single quotes"
done
cat > want.gp <<'END'
set output 'o`touch${IFS}pwn9`'."'".'.svg'
set multiplot layout 3,3 title 'in`touch${IFS}pwn6`'."'".'x.tsv: 2 tables' font ",12"
set label 1 'H`touch${IFS}pwn8`'."'".''."'".'x' at 50, graph 0.03 rotate by 90 left offset -0.6,0 font ",8" tc rgb "#555555"
set ylabel 'D'."'".''."'".'`touch${IFS}pwn4`.x (mm)'
set ylabel 'F"`touch${IFS}pwn5`".x (mm)'
  $G0 index 1 using 1:2 with lines lw 1.5 lc rgb "#d62728" title 'cycle 1`touch${IFS}pwn7`'
set multiplot layout 1,1 title 'T`touch${IFS}pwna`?one'."\n".'two@GPVAL_PWD' font ",12"
END
while IFS= read -r l; do
	grep -qxF -- "$l" h1.gp h2.gp || fail "not in the scripts: $l"; ok
done < want.gp
if command -v gnuplot > /dev/null; then
	gnuplot h1.gp 2> gp.err || fail "gnuplot h1.gp: $(cat gp.err)"
	[ -s "$hfig" ] || fail "gnuplot h1.gp wrote no '$hfig'"; ok
	bpplot -e -y '*.x,*.y+*.z' -o h1.svg "$hin"
	bpplot -m -y 'A*.y' -L 'L`touch${IFS}pwnb`,M'"'"'`touch${IFS}pwnc`' -t "$htitle" \
		--xlabel 'X`touch${IFS}pwnd`' --ylabel 'Y`touch${IFS}pwne`' -o h2.svg "$hin" "$hin"
	assert_eq "$(ls | grep '^pwn' | tr '\n' ' ')" "" "files made by the hostile texts"
	cmp -s h1.svg "$hfig" || fail "the figure of bpplot and of its script differ"; ok
	svgtext() { printf '<text>%s</text>' "$(printf '%s' "$1" | sed 's/&/\&amp;/g; s/</\&lt;/g')"; }
	for t in 'A`touch${IFS}pwn1`.x (mm)' 'B$(touch${IFS}pwn2).x (mm)' 'C'"'"'`touch${IFS}pwn3`.x (mm)' \
		'D'"''"'`touch${IFS}pwn4`.x (mm)' 'E@GPVAL_PWD^_{}&<b>.x (mm)' 'F"`touch${IFS}pwn5`".x (mm)' \
		'D'"''"'`touch${IFS}pwn4`.z' 'H`touch${IFS}pwn8`'"''"'x' 'cycle 1`touch${IFS}pwn7`' \
		'in`touch${IFS}pwn6`'"'"'x.tsv: 2 tables'; do
		grep -qF "$(svgtext "$t")" h1.svg || fail "'$t' is not in the SVG"; ok
	done
	for t in 'L`touch${IFS}pwnb` (n = 2)' 'M'"'"'`touch${IFS}pwnc` (n = 2)' 'T`touch${IFS}pwna`?one' \
		'two@GPVAL_PWD' 'X`touch${IFS}pwnd`' 'Y`touch${IFS}pwne`'; do
		grep -qF "$(svgtext "$t")" h2.svg || fail "'$t' is not in the SVG"; ok
	done
fi

# Errors.
expect_err 2 "bpplot: --output=FIG.png or FIG.svg is required" bpplot k3.tsv
expect_err 2 "bpplot: --output k.pdf: neither .png nor .svg (give --terminal)" bpplot -o k.pdf k3.tsv
expect_err 2 "bpplot: --y=COLUMNS is required for a 'markers' stream" bpplot -o m.png m3.tsv
expect_err 1 "bpplot: m3.tsv:" bpplot -y NOPE -o m.png m3.tsv
expect_err 2 "bpplot: --legend names 2 groups, there are 1 inputs" bpplot -L a,b -o k.png k3.tsv
{ cat cyc.tsv; head -n 30 k3.tsv | sed '$d'; grep -m1 '^# end' k3.tsv | sed 's/110/0/'; } > /dev/null
expect_err 1 "bpplot: <stdin>: --mean: table 1 has 101 rows" bash -c "{ cat k3.tsv | awk '/^# bonepose/ { t++ } t == 1'; awk '/^# bonepose/ { t++ } t == 1' cyc.tsv; } | bpplot -m -y flexion -o x.png"
expect_err 2 "bpplot: --layout 1x2 holds 2 panels, there are 6" bpplot -l 1x2 -o k.png k3.tsv
expect_err 1 "bpplot: no-gnuplot-here not found: install gnuplot" env BP_GNUPLOT=no-gnuplot-here bpplot -o k.png k3.tsv

# The figures themselves, with gnuplot.
if command -v gnuplot > /dev/null; then
	bpplot -s 800x500 -o k.png k3.tsv
	assert_eq "$(od -An -tx1 -N8 k.png | tr -d ' \n')" 89504e470d0a1a0a "PNG signature"
	assert_eq "$(od -An -tu1 -j16 -N8 k.png | awk '{ printf "%dx%d", $1 * 16777216 + $2 * 65536 + $3 * 256 + $4, $5 * 16777216 + $6 * 65536 + $7 * 256 + $8 }')" 800x500 "PNG size"
	[ "$(wc -c < k.png)" -gt 20000 ] || fail "PNG too small to hold six panels"; ok
	bpplot -m -e -y flexion+abduction -o c.svg cyc.tsv
	grep -q '<svg' c.svg || fail "SVG"; ok
	grep -q 'width="700" height="360"' c.svg || fail "SVG size: $(grep -m1 '<svg' c.svg)"; ok
	grep -q 'gait cycle (%)' c.svg && grep -q 'flexion, abduction (deg)' c.svg && grep -q 'flexion (n = 3)' c.svg || fail "SVG text"; ok
	# gnuplot's failure is reported (an unwritable output).
	expect_err 1 "bpplot: " bpplot -o /nonexistent/dir/k.png k3.tsv
	# The figure on standard output, the same bytes as in a file; a full
	# disk is an error (issue 20).
	bpplot -T svg -o - k3.tsv > k-stdout.svg
	bpplot -o k-file.svg k3.tsv
	cmp -s k-stdout.svg k-file.svg || fail "-o - and -o FILE differ"; ok
	# standard input closed: a temporary file then takes descriptor 0
	bpplot -o k-closed.svg k3.tsv <&-
	cmp -s k-closed.svg k-file.svg || fail "bpplot with standard input closed"; ok
	if need_full "bpplot on a full disk"; then
		ln -s "$FULL" full.png
		expect_err 1 "bpplot: write error: No space left on device" bpplot -o full.png k3.tsv
		expect_err 1 "bpplot: write error: No space left on device" bash -c "bpplot -T svg -o - k3.tsv > $FULL"
		[ -L full.png ] || fail "the link to the full device was replaced"; ok
	fi
else
	printf 'gnuplot is not installed: the figures are not rendered\n'
fi
done_ok
