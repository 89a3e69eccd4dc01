#!/bin/bash
# bptoc3d: C3D files written from bonepose streams, checked
#   - by round trips through c3dtobp on the repository's files (walk.c3d,
#     Sample01 and Sample02 in each processor format), written in each of
#     the three processor formats: the points, the events, the knee
#     angles as model outputs, and with --template the analog channels
#     and the force platforms, every data row identical;
#   - on synthetic streams (fblgen, more than 255 points, NaN everywhere,
#     zero frames): back to 32-bit real precision, or half of POINT:SCALE
#     with --integer;
#   - by the structure the C3D specification requires, read apart from
#     bonepose's reader (tests/cli/c3dcheck.pl: header, parameter blocks,
#     processor byte, records and their offsets, POINT:DATA_START against
#     the header, event contexts, the frames' size).
. "$(dirname "$0")/lib.sh"

D=$BP_DATA
CK="perl $BP_SRC/tests/cli/c3dcheck.pl"
rows() { grep -v '^#' "$1"; }
same_rows() { # A B WHAT
	cmp -s <(rows "$1") <(rows "$2") || fail "$3: the data rows differ"; ok
}
fact() { # FILE KEY: a fact of c3dcheck.pl
	$CK "$1" | sed -n "s/^$2 //p"
}

# 1. walk.c3d: markers and events, the template's analog channels and
# force platforms, each processor format.
c3dtobp -q "$D/walk.c3d" > w.tsv
c3dtobp -q --analog "$D/walk.c3d" > wa.tsv
c3dtobp -q --forces "$D/walk.c3d" > wf.tsv
for p in intel dec mips; do
	bptoc3d --processor $p -o w-$p.c3d w.tsv
	c3dtobp -q w-$p.c3d > w2.tsv
	same_rows w.tsv w2.tsv "walk, $p"
	assert_eq "$(grep '^# events' w2.tsv)" "$(grep '^# events' w.tsv)" "walk, $p: events"
	assert_eq "$(grep '^# c3d.first-frame' w2.tsv)" "# c3d.first-frame: 153" "walk, $p: first frame"
	bptoc3d --processor $p -T "$D/walk.c3d" -o wt-$p.c3d w.tsv
	c3dtobp -q --analog wt-$p.c3d > wa2.tsv
	same_rows wa.tsv wa2.tsv "walk, $p, --template: analog"
	c3dtobp -q --forces wt-$p.c3d > wf2.tsv
	same_rows wf.tsv wf2.tsv "walk, $p, --template: forces"
	assert_eq "$(grep -c . <(rows wf2.tsv))" 4421 "walk, $p: force rows"
	# The structure, read apart from bonepose.
	pb=$((84 + $(echo "intel dec mips" | tr ' ' '\n' | grep -n "^$p$" | cut -d: -f1) - 1))
	assert_eq "$(fact wt-$p.c3d processor)" $pb "walk, $p: processor byte"
	assert_eq "$(fact wt-$p.c3d points)" 58 "walk, $p: header points"
	assert_eq "$(fact wt-$p.c3d analog)" 4960 "walk, $p: header analog samples (248 x 20)"
	assert_eq "$(fact wt-$p.c3d analog_per_frame)" 20 "walk, $p: analog samples a frame"
	assert_eq "$(fact wt-$p.c3d first) $(fact wt-$p.c3d last)" "153 373" "walk, $p: first and last frames"
	assert_eq "$(fact wt-$p.c3d rate)" 100 "walk, $p: rate"
	assert_eq "$(fact wt-$p.c3d whole_blocks)" yes "walk, $p: whole blocks"
	assert_eq "$(fact wt-$p.c3d contexts)" "Left Left Left Left Right Right Right Right" "walk, $p: contexts"
	assert_eq "$(fact wt-$p.c3d first_point)" "17.8946304 -807.263428 799.347717 0" "walk, $p: the first point"
	# The header's event block: the EVENT group's 8 events, their times
	# and codes (read apart from bonepose), and read back by c3dtobp as
	# the same 8 (the same side, kind and time within half a frame).
	assert_eq "$(fact wt-$p.c3d header_events)" 8 "walk, $p: the header's events"
	assert_eq "$(fact wt-$p.c3d header_event_times)" "$(fact wt-$p.c3d event_times)" "walk, $p: the header's event times"
	assert_eq "$(fact wt-$p.c3d header_event_labels)" "$(fact wt-$p.c3d event_codes)" "walk, $p: the header's event labels"
	grep -q '^# c3d.events: 8 (EVENT group 8, the header.s event block 8, 8 of them in both' w2.tsv ||
		fail "walk, $p: the header's events read back: $(grep '^# c3d.events' w2.tsv)"; ok
done
# The same bytes from standard input.
bptoc3d < w.tsv | cmp -s - w-intel.c3d || fail "standard input"; ok
# The template's groups other than POINT and EVENT: all of them.
for g in ANALOG FORCE_PLATFORM SUBJECTS PROCESSING; do
	[ "$(grep -c "$g" <(strings wt-intel.c3d))" -ge 1 ] || fail "walk --template: no $g group"; ok
done
assert_eq "$(c3dtobp -q --forces wt-dec.c3d | grep '^# forces.FP1.corners')" \
	"$(grep '^# forces.FP1.corners' wf.tsv)" "walk, dec: FORCE_PLATFORM:CORNERS converted"
# Axes: written back through the inverse mapping.
c3dtobp -q --axes Y,Z,X "$D/walk.c3d" > wy.tsv
bptoc3d --axes Y,Z,X -o wy.c3d wy.tsv
c3dtobp -q wy.c3d > wy2.tsv
same_rows w.tsv wy2.tsv "walk --axes Y,Z,X, read without"
# A template of other frames is refused, before the output is touched.
echo untouched > keep.c3d
expect_err 1 "bptoc3d: wy.tsv:1: frames 153 to 373, and the template $D/Sample02-pc_real.c3d holds frames 1 to 89" \
	bptoc3d -T "$D/Sample02-pc_real.c3d" -o keep.c3d wy.tsv
assert_eq "$(cat keep.c3d)" untouched "refused: the output is left as it was"
head -n 30 w.tsv | sed '$d' > w10.tsv; echo "# end 10" >> w10.tsv
sed -i '/^# end 221$/d' w10.tsv
expect_err 1 "bptoc3d: w10.tsv:1: frames 153 to 162, and the template $D/walk.c3d holds frames 153 to 373" \
	bptoc3d -T "$D/walk.c3d" -o x.c3d w10.tsv
cp "$D/walk.c3d" own.c3d
expect_err 1 "bptoc3d: own.c3d: the output file is an input" bptoc3d -T own.c3d -o own.c3d w.tsv
cmp -s own.c3d "$D/walk.c3d" || fail "the template was written"; ok

# 2. Sample01 and Sample02: every format, written in each, in the file's
# own storage (--integer for the integer files, whose scale is kept).
for f in Sample01-Eb015pi Sample01-Eb015pr Sample01-Eb015vi Sample01-Eb015vr \
	Sample02-dec_int Sample02-dec_real Sample02-pc_int Sample02-pc_real Sample02-sgi_int Sample02-sgi_real; do
	c3dtobp -q "$D/$f.c3d" > s.tsv
	c3dtobp -q --analog "$D/$f.c3d" > sa.tsv
	c3dtobp -q --forces "$D/$f.c3d" > sf.tsv
	I=; grep -q '^# c3d.storage: integer' s.tsv && I=--integer
	for p in intel dec mips; do
		bptoc3d $I --processor $p -T "$D/$f.c3d" -o s.c3d s.tsv
		c3dtobp -q s.c3d > s2.tsv
		same_rows s.tsv s2.tsv "$f, $p $I"
		c3dtobp -q --analog s.c3d > sa2.tsv
		same_rows sa.tsv sa2.tsv "$f, $p $I: analog"
		c3dtobp -q --forces s.c3d > sf2.tsv
		same_rows sf.tsv sf2.tsv "$f, $p $I: forces"
		assert_eq "$(fact s.c3d list_end)" zero-offset "$f, $p: the last record's offset 0"
	done
	[ -z "$I" ] || assert_eq "$(fact s.c3d scale)" "$(fact "$D/$f.c3d" scale)" "$f: the integer scale kept"
	# The header's event block as the file's own (its events all have a
	# code: Sample01's RIC, a right foot strike, becomes RHS).
	srt() { tr ' ' '\n' | sort | tr '\n' ' '; }
	assert_eq "$(fact s.c3d header_event_times | srt)" "$(fact "$D/$f.c3d" header_event_times | srt)" "$f: the header's event times"
	assert_eq "$(fact s.c3d header_event_labels | srt)" "$(fact "$D/$f.c3d" header_event_labels | sed 's/RIC/RHS/' | srt)" "$f: the header's event labels"
done

# 3. Knee angles as model outputs (Plug-in Gait's components: x flexion,
# y adduction = -abduction, z internal rotation), from kinematics streams
# made of walk.c3d's own RKneeAngles and LKneeAngles.
c3dtobp -q --model-outputs -p 'LKneeAngles,RKneeAngles' "$D/walk.c3d" > ka.tsv
for S in L R; do
	awk -F '\t' -v OFS='\t' -v S=$S '/^# bonepose/ { print "# bonepose kinematics 1"; next } /^#/ { print; next }
		!h { for (i = 1; i <= NF; i++) if ($i == S "KneeAngles.x") j = i
		     print "frame", "time", "flexion", "abduction", "internal"; h = 1; next }
		{ y = $(j + 1); if (y ~ /^-/) y = substr(y, 2); else if (y != "NaN" && y != "0") y = "-" y
		  print $1, $2, $j, y, $(j + 2) }' ka.tsv > k$S.tsv
done
bptoc3d -k LKneeAngles=kL.tsv -k RKneeAngles=kR.tsv -o k.c3d w.tsv
c3dtobp -q --model-outputs -p 'LKneeAngles,RKneeAngles' k.c3d > kb.tsv
same_rows ka.tsv kb.tsv "knee angles as model outputs"
assert_eq "$(fact k.c3d angles)" "LKneeAngles,RKneeAngles" "POINT:ANGLES"
c3dtobp -q k.c3d > k2.tsv
same_rows w.tsv k2.tsv "knee angles: the markers unchanged"
grep -q '^# c3d.model-outputs: 2 left out .*ANGLES 2 (deg)' k2.tsv || fail "ANGLE_UNITS deg"; ok
bptoc3d --angles bonepose -k RKneeAngles=kR.tsv -o kbp.c3d w.tsv
assert_eq "$(paste <(c3dtobp -q --model-outputs -p RKneeAngles kbp.c3d | col /dev/stdin RKneeAngles.y) <(col kR.tsv abduction) | awk '$1 != $2' | wc -l)" 0 \
	"--angles bonepose: y is the abduction"
awk '/^# end/ { print "# end 5"; exit } /^#/ || !h { print; if (!/^#/) h = 1; next } n++ < 5' kR.tsv > k10.tsv
expect_err 1 "bptoc3d: k10.tsv:" bptoc3d -k RKneeAngles=k10.tsv w.tsv
grep -q '5 rows, the marker stream 221: the knee angles must be of the markers' "$T/.err" || fail "k10: $(cat "$T/.err")"; ok

# 3b. Plug-in Gait's signs, measured on both knees (the left's rotation
# and ab/adduction were the mirror convention's until measured): a
# spherical chain on Plug-in Gait's own segments of each leg (SCoRE's
# centre; realsubject-chain.sh does the right) through bptoc3d reproduces
# the file's RKneeAngles and LKneeAngles, each component within 0.3 deg
# RMS (0.07 to 0.09 deg on the left; a sign turned in y or z: 5.5 or 29
# deg), with correlations of 0.99 and more.
for side in right left; do
	S=$(printf %s $side | cut -c1 | tr rl RL)
	c3dtobp -q --model-outputs --axes Y,Z,X -p "${S}FEO,${S}FEA,${S}FEL,${S}FEP,${S}TIO,${S}TIA,${S}TIL,${S}TIP" "$D/walk.c3d" |
		awk -F '\t' -v OFS='\t' -v side=$side -f "$BP_SRC/tests/cli/pig-landmarks.awk" > pl.tsv
	awk '/^#/ { print; next } !h { print; h = 1; next } n++ == 40 { print; print "# end 1"; exit }' pl.tsv > ps.tsv
	chainest -q --static ps.tsv --thigh "${S}FEO,${S}FEA,${S}FEL,${S}FEP" --shank "${S}TIO,${S}TIA,${S}TIL,${S}TIP" \
		--joint spherical --axis functional pl.tsv | gskin -q --side $side --femur FH,LE,ME --tibia MC,LC,MM,LM > pk-$side.tsv
	bptoc3d -q -a Y,Z,X -k ${S}KneeAngles=pk-$side.tsv -o pk.c3d pl.tsv
	c3dtobp -q --model-outputs -p ${S}KneeAngles pk.c3d > pkb.tsv
	c3dtobp -q --model-outputs -p ${S}KneeAngles "$D/walk.c3d" > pka.tsv
	for a in x y z; do
		paste <(col pkb.tsv ${S}KneeAngles.$a) <(col pka.tsv ${S}KneeAngles.$a) | awk '{ d = $1 - $2; q += d * d; n++
			sa += $1; sb += $2; aa += $1 * $1; bb += $2 * $2; ab += $1 * $2 }
			END { printf "%.4f %.5f\n", sqrt(q / n), (ab - sa * sb / n) / sqrt((aa - sa * sa / n) * (bb - sb * sb / n)) }' > rr.txt
		read -r rms r < rr.txt
		assert_close "$rms" 0 0.3 "Plug-in Gait's signs: ${S}KneeAngles.$a RMS (deg)"
		awk -v r="$r" 'BEGIN { exit !(r > 0.99) }' || fail "Plug-in Gait's signs: ${S}KneeAngles.$a r $r"; ok
	done
done

# 4. Synthetic streams.  fblgen: 32-bit reals.
fblgen > f.tsv
bptoc3d -o f.c3d f.tsv
c3dtobp -q f.c3d > f2.tsv
pts=$(grep -v '^#' f.tsv | head -n 1 | tr '\t' '\n' | grep '\.[xyz]$' | tr '\n' ' ')
rel=$(paste <(rows f.tsv | sed 1d | cut -f3-) <(rows f2.tsv | sed 1d | cut -f3-) | awk -F '\t' '{ n = NF / 2
	for (i = 1; i <= n; i++) { a = $i; b = $(i + n); d = a - b; if (d < 0) d = -d; s = a < 0 ? -a : a
	if (s > 1 && d / s > m) m = d / s; if (s <= 1 && d > m) m = d } } END { printf "%.3g\n", m }')
awk -v r="$rel" 'BEGIN { exit !(r <= 6e-8) }' || fail "fblgen: relative error $rel beyond a 32-bit real's"; ok
printf 'fblgen: relative difference after a float round trip: %s\n' "$rel"
# --integer: the best scale, the error within half of it.
bptoc3d --integer -o fi.c3d f.tsv
c3dtobp -q fi.c3d > fi2.tsv
mx=$(rows f.tsv | sed 1d | cut -f3- | tr '\t' '\n' | awk '{ a = $1 < 0 ? -$1 : $1; if (a > m) m = a } END { printf "%.9g\n", m }')
sc=$(fact fi.c3d scale)
assert_close "$sc" "$(awk -v m="$mx" 'BEGIN { printf "%.9g", m / 32767 }')" 1e-9 "--integer: POINT:SCALE = max |coordinate| / 32767"
e=$(paste <(rows f.tsv | sed 1d | cut -f3-) <(rows fi2.tsv | sed 1d | cut -f3-) | awk -F '\t' '{ n = NF / 2
	for (i = 1; i <= n; i++) { d = $i - $(i + n); if (d < 0) d = -d; if (d > m) m = d } } END { printf "%.9g\n", m }')
awk -v e="$e" -v s="$sc" 'BEGIN { exit !(e <= s / 2 * 1.0001 && e > 0) }' || fail "--integer: error $e, scale $sc"; ok
printf -- '--integer: POINT:SCALE %s mm, largest error %s mm\n' "$sc" "$e"
# --units m: POINT:UNITS m, read back in mm.
bptoc3d --units m -o fm.c3d f.tsv
c3dtobp -q fm.c3d > fm2.tsv
assert_eq "$(grep '^# c3d.units' fm2.tsv)" "# c3d.units: m" "--units m"
assert_close "$(maxabsdiff f.tsv fm2.tsv LE.x LE.y LE.z)" 0 1e-3 "--units m: within a 32-bit real of metres"
# Landmarks: described as such.
grep -q 'landmark' <(strings f.c3d) || fail "landmarks: no description"; ok
# More than 255 points: LABELS2.
awk 'BEGIN { OFS = "\t"; print "# bonepose markers 1"; print "# rate: 50"; h = "frame\ttime"
	for (i = 1; i <= 300; i++) h = h "\tP" i ".x\tP" i ".y\tP" i ".z"; print h
	for (k = 0; k < 3; k++) { r = k "\t" k / 50; for (i = 1; i <= 300; i++) r = r "\t" (i % 7 ? i : "NaN") "\t" (i % 7 ? -i : "NaN") "\t" (i % 7 ? k * 1000 : "NaN"); print r }
	print "# end 3" }' > many.tsv
bptoc3d -o many.c3d many.tsv
c3dtobp -q many.c3d > many2.tsv
same_rows many.tsv many2.tsv "300 points"
assert_eq "$(fact many.c3d labels | tr ',' '\n' | sed -n '1p;255p;256p;300p' | tr '\n' ' ')" "P1 P255 P256 P300 " "LABELS and LABELS2"
# NaN everywhere, and zero frames.
printf '# bonepose markers 1\n# rate: 10\nframe\ttime\tA.x\tA.y\tA.z\n0\t0\tNaN\tNaN\tNaN\n1\t0.1\tNaN\tNaN\tNaN\n# end 2\n' > nan.tsv
for I in "" --integer; do
	bptoc3d $I -o nan.c3d nan.tsv
	c3dtobp -q nan.c3d > nan2.tsv
	same_rows nan.tsv nan2.tsv "NaN everywhere $I"
done
printf '# bonepose markers 1\n# rate: 10\nframe\ttime\tA.x\tA.y\tA.z\n# end 0\n' > zero.tsv
bptoc3d -o zero.c3d zero.tsv
c3dtobp -q zero.c3d > zero2.tsv
same_rows zero.tsv zero2.tsv "zero frames"
assert_eq "$(fact zero.c3d frames)" 0 "zero frames: the header"
# Events: other kinds and sides, times past a minute (TIMES: minutes and
# seconds), on the stream's time axis.
awk 'BEGIN { OFS = "\t"; print "# bonepose markers 1"; print "# rate: 100"; print "# c3d.first-frame: 6001"
	print "# events.right.foot-strike: 0.5 61.25"; print "# events.general.strt: 0"; print "# events.left.foot-off: 2.03"
	print "frame\ttime\tA.x\tA.y\tA.z"; for (k = 0; k < 7000; k++) print k, k / 100, k, 1, 2; print "# end 7000" }' > ev.tsv
bptoc3d -o ev.c3d ev.tsv
c3dtobp -q ev.c3d > ev2.tsv
assert_eq "$(grep '^# events' ev2.tsv | sort)" "$(grep '^# events' ev.tsv | sort)" "events: other kinds, past a minute"
assert_eq "$(fact ev.c3d contexts)" "Right Right General Left" "events: contexts"
assert_eq "$(fact ev.c3d first)" 6001 "events: the first frame"
assert_eq "$(fact ev.c3d header_event_times) $(fact ev.c3d header_event_labels)" "60.5 121.25 60 62.03 RHS RHS STRT LTO" \
	"events: the header's, on the capture's axis"
# Events that 4 characters cannot give back, or more than 18: the header
# left empty, the EVENT group holding them all.
for e in 'general.start: 0' 'right.toe-touch: 1' 'left.foot-strike: 0.2\n# events.general.x-y: 0.1' \
	"right.foot-strike: $(awk 'BEGIN { for (i = 1; i <= 19; i++) printf "%s%g", (i > 1 ? " " : ""), i / 10 }')"; do
	printf "# bonepose markers 1\n# rate: 10\n# events.$e\nframe\ttime\tA.x\tA.y\tA.z\n0\t0\t1\t2\t3\n# end 1\n" > eh.tsv
	bptoc3d -o eh.c3d eh.tsv
	assert_eq "$(fact eh.c3d header_events)" 0 "events $e: the header's block empty"
	c3dtobp -q eh.c3d > eh2.tsv
	assert_eq "$(grep '^# events' eh2.tsv | sort)" "$(grep '^# events' eh.tsv | sort)" "events $e: all of them in the EVENT group"
done

# 5. What a C3D file cannot hold, refused before anything is written.
perl -e 'print "# bonepose markers 1\n# rate: 10\nframe\ttime\t", join("\t", map { ("A" x 256) . ".$_" } qw(x y z)), "\n0\t0\t1\t2\t3\n# end 1\n"' > long.tsv
expect_err 1 "bptoc3d: long.tsv:3: point 'AAAA" bptoc3d -o keep.c3d long.tsv
assert_eq "$(cat keep.c3d)" untouched "long label: the output is left as it was"
perl -e 'print "# bonepose markers 1\n# rate: 10\nframe\ttime\t", join("\t", map { ("A" x 255) . ".$_" } qw(x y z)), "\n0\t0\t1\t2\t3\n# end 1\n"' > l255.tsv
bptoc3d -o l255.c3d l255.tsv
c3dtobp -q l255.c3d > l2552.tsv
same_rows l255.tsv l2552.tsv "a label of 255 bytes"
printf '# bonepose markers 1\n# rate: 10\nframe\ttime\tA.x\tA.y\tA.z\n0\t0\t1e9\t0\t0\n# end 1\n' > huge.tsv
bptoc3d --integer -o huge.c3d huge.tsv
assert_close "$(c3dtobp -q huge.c3d | col /dev/stdin A.x)" 1e9 1e5 "--integer: a large coordinate fits"
expect_err 1 "bptoc3d: $T/w.tsv: the output file is an input" bptoc3d -o "$T/w.tsv" w.tsv
ln -s w.tsv link.tsv
expect_err 1 "bptoc3d: link.tsv: the output file is an input" bptoc3d -o link.tsv w.tsv
bptoc3d -o /dev/null w.tsv || fail "-o /dev/null"; ok

# 6. The examples of bptoc3d(1).
cp "$D/walk.c3d" .
run bptoc3d 'c3dtobp -q walk.c3d | bptoc3d -o walk2.c3d'
cmp -s <(c3dtobp -q walk2.c3d | grep -v '^#') <(c3dtobp -q walk.c3d | grep -v '^#') || fail "example 1: the points"; ok
run bptoc3d 'c3dtobp -q --axes Y,Z,X walk.c3d | jointfit -q --hip davis --leg-length 884,886 --pelvic-width 227 --x-dis 65.3,65.6 > markers.tsv'
run bptoc3d 'gskin -q --femur RHJC,RKNE,RKJC --tibia RKJC,RKNE,RAJC,RANK markers.tsv > right.tsv'
run bptoc3d 'gskin -q --side left --femur LHJC,LKNE,LKJC --tibia LKJC,LKNE,LAJC,LANK markers.tsv > left.tsv'
run bptoc3d 'bptoc3d -a Y,Z,X -T walk.c3d -k RKneeAngles=right.tsv -k LKneeAngles=left.tsv -o walk-k.c3d markers.tsv'
c3dtobp -q --model-outputs -p 'RKneeAngles,LKneeAngles' walk-k.c3d > ex.tsv
for S in R L; do
	s=right; [ $S = L ] && s=left
	assert_close "$(paste <(col ex.tsv ${S}KneeAngles.x) <(col $s.tsv flexion) | awk '{ d = $1 - $2; if (d < 0) d = -d; if (d > m) m = d } END { print m + 0 }')" 0 1e-5 "example: $S x = flexion"
	assert_close "$(paste <(col ex.tsv ${S}KneeAngles.y) <(col $s.tsv abduction) | awk '{ d = $1 + $2; if (d < 0) d = -d; if (d > m) m = d } END { print m + 0 }')" 0 1e-5 "example: $S y = -abduction"
	assert_close "$(paste <(col ex.tsv ${S}KneeAngles.z) <(col $s.tsv internal) | awk '{ d = $1 - $2; if (d < 0) d = -d; if (d > m) m = d } END { print m + 0 }')" 0 1e-5 "example: $S z = internal"
done
cmp -s <(c3dtobp -q --forces walk-k.c3d | grep -v '^#') <(grep -v '^#' wf.tsv) || fail "example: the force platforms"; ok
c3dtobp -q --axes Y,Z,X walk-k.c3d | grep -v '^#' | head -n 1 | grep -q 'RHJC.x' || fail "example: the hip centres as points"; ok
run bptoc3d 'c3dtobp -q walk.c3d | bptoc3d --processor dec --integer > walk-dec.c3d'
assert_eq "$(fact walk-dec.c3d processor)" 85 "example: DEC"
c3dtobp -q walk-dec.c3d > wdec.tsv
assert_close "$(maxabsdiff wdec.tsv w.tsv RKNE.x RKNE.y RKNE.z)" 0 "$(fact walk-dec.c3d scale)" "example: DEC integers within one step"
done_ok
