#!/bin/bash
# TRC and MOT: a stream written as TRC and read back is the same stream (to
# the printed precision), missing markers included; units and axes round
# trip; real recordings (the C3D samples of tests/data) written as TRC and
# read back are the same numbers, and a TRC file read then written gives
# the same file's numbers (on the OpenSim Rajagopal trials too, in
# tests/external/trc-roundtrip.sh); bptomot writes OpenSim's storage layout;
# bad input is located.
. "$(dirname "$0")/lib.sh"

# A stream of three points over 50 frames, with missing values.
awk 'BEGIN { print "# bonepose markers 1"; print "# rate: 100"
	print "frame\ttime\tA.x\tA.y\tA.z\tB.1.x\tB.1.y\tB.1.z\tC.x\tC.y\tC.z"
	for (i = 0; i < 50; i++) {
		a = (i == 7) ? "NaN\tNaN\tNaN" : sprintf("%.6f\t%.6f\t%.6f", 100 + i / 3, -i * 1.25, 1000 / (i + 1))
		printf "%d\t%g\t%s\t%.9f\t%d\t-0.000000001\t%g\t%g\t%g\n", i, i / 100, a, i * 0.123456789, i, i, -i, 1e5 + i
	}
	print "# end 50" }' > in.tsv

data() { grep -v '^#' "$1"; }

bptotrc in.tsv > a.trc
assert_eq "$(head -n 1 a.trc | cut -f 1-3)" "PathFileType	4	(X/Y/Z)" "PathFileType line"
assert_eq "$(sed -n 2p a.trc)" "DataRate	CameraRate	NumFrames	NumMarkers	Units	OrigDataRate	OrigDataStartFrame	OrigNumFrames" "keys line"
assert_eq "$(sed -n 3p a.trc)" "100	100	50	3	mm	100	1	50" "values line"
assert_eq "$(sed -n 4p a.trc)" "Frame#	Time	A			B.1			C		" "names line"
assert_eq "$(sed -n 5p a.trc)" "		X1	Y1	Z1	X2	Y2	Z2	X3	Y3	Z3" "X1 Y1 Z1 line"
assert_eq "$(sed -n 7p a.trc | cut -f 1,2)" "1	0" "Frame# from 1"
assert_eq "$(sed -n 14p a.trc | cut -f 3-5)" "		" "missing marker: empty fields"
trctobp a.trc > b.tsv
for c in A.x A.y A.z B.1.x B.1.y B.1.z C.x C.y C.z time; do
	assert_eq "$(maxabsdiff in.tsv b.tsv $c)" 0 "stream -> TRC -> stream: $c"
done
assert_eq "$(col b.tsv frame | tail -n 1)" 49 "frames from 0"
grep -q '^# rate: 100$' b.tsv || fail "rate"; ok
# TRC -> stream -> TRC gives the same file.
bptotrc b.tsv > c.trc
cmp -s a.trc c.trc || fail "TRC -> stream -> TRC changed the file"; ok

# Units: written in metres, read back in mm.
bptotrc -u m in.tsv > m.trc
assert_eq "$(sed -n 3p m.trc | cut -f 5)" m "units m"
assert_eq "$(sed -n 7p m.trc | cut -f 3)" 0.1 "100 mm written as 0.1 m"
trctobp m.trc > m.tsv
# (issue 17, item 17) to the stream's last digit: 12 decimals of a metre,
# 10 of a cm, the 9 of a mm
for u in m cm; do
	bptotrc -u $u in.tsv | trctobp > $u.tsv
	for c in A.x A.y A.z B.1.x B.1.y B.1.z C.x C.y C.z time; do
		assert_eq "$(maxabsdiff in.tsv $u.tsv $c)" 0 "$u round trip: $c"
	done
done
assert_eq "$(sed -n 8p m.trc | cut -f 6-8)" "0.000123456789	0.001	-0.000000000001" "B.1 in metres, 12 decimals"
# a value finite in metres but not in mm is an error, not NaN
sed '7s/^1\t0\t0.1\t/1\t0\t1e306\t/' m.trc > mbig.trc
expect_err 1 "trctobp: mbig.trc:7: field 3 (X of A): 1e+306 m is out of range in mm" trctobp mbig.trc

# Axes: --axes X,Z,-Y on both sides round-trips; in the file Z = -y.
bptotrc --axes X,Z,-Y in.tsv > ax.trc
assert_eq "$(sed -n 8p ax.trc | cut -f 11)" "-1" "file Z = bonepose y"
assert_eq "$(sed -n 8p ax.trc | cut -f 10)" "-100001" "file Y = -(bonepose z)"
trctobp --axes X,Z,-Y ax.trc > ax.tsv
assert_eq "$(maxabsdiff in.tsv ax.tsv A.x A.y A.z C.x C.y C.z)" 0 "axes round trip"

# Selection, renaming, landmarks.
trctobp -r A=FH -p 'FH,C' -l FH a.trc > s.tsv
assert_eq "$(data s.tsv | head -n 1)" "frame	time	FH.x	FH.y	FH.z	C.x	C.y	C.z" "rename and select"
grep -q '^# landmarks: FH$' s.tsv || fail "landmarks"; ok
trctobp -A A=LC a.trc > al.tsv
assert_eq "$(maxabsdiff al.tsv in.tsv A.x)" 0 "alias keeps the original"
paste <(col al.tsv LC.z) <(col in.tsv A.z) | awk '$1 != $2 { exit 1 }' || fail "alias LC = A"; ok
expect_err 1 "trctobp: a.trc: two points would be named 'C'" trctobp -A A=C a.trc
expect_err 1 "trctobp: a.trc: point 'Q' (from --alias) is not in the file" trctobp -A Q=R a.trc
bptotrc -p C in.tsv | sed -n 3,4p > sel.txt
assert_eq "$(head -n 1 sel.txt | cut -f 4)" 1 "one marker selected"

# Input from standard input, CRLF line ends, padded header, blank line.
sed 's/$/\r/' a.trc | sed '3s/\t/ \t\t /g' | trctobp > crlf.tsv
assert_eq "$(maxabsdiff in.tsv crlf.tsv A.x C.z)" 0 "CRLF and padded header"

# Bad input.
head -n 3 a.trc > short.trc
expect_err 1 "trctobp: short.trc:4: file ends before the marker names" trctobp short.trc
sed '3s/\t3\t/\t4\t/' a.trc > nm.trc
expect_err 1 "trctobp: nm.trc:4: 3 marker names but NumMarkers is 4" trctobp nm.trc
sed '9s/\t[^\t]*/\tx1/3' a.trc > bad.trc
expect_err 1 "trctobp: bad.trc:9: field 4 ('x1', Y of A) is not a number" trctobp bad.trc
sed '3s/mm/furlong/' a.trc > u.trc
expect_err 1 "trctobp: u.trc:3: Units 'furlong' unknown" trctobp u.trc
printf 'hello\n' > no.trc
expect_err 1 "trctobp: no.trc:1: not a TRC file" trctobp no.trc
# A file cut at the end of a line (its last row lost): the 49 rows are
# kept, the stream is marked incomplete, and the next program refuses it
# (issue 20, item 7); more rows than NumFrames lose nothing: a warning.
sed '$d' a.trc > cut.trc
expect_err 1 "trctobp: cut.trc:55: the file ends after 49 complete data rows, but NumFrames says 50: cut short" trctobp cut.trc
trctobp cut.trc > cut.tsv 2> /dev/null || true
assert_eq "$(grep -c '^[0-9]' cut.tsv)" 49 "cut TRC: the complete rows kept"
assert_eq "$(grep -c '^# end' cut.tsv || true)" 0 "cut TRC: no end line"
assert_eq "$(tail -n 1 cut.tsv)" "# bonepose: the program writing this stream failed; the stream is incomplete" "cut TRC: the failure line"
expect_err 1 "bptotrc: cut.tsv:" bptotrc cut.tsv
sed '3s/\t50\t/\t48\t/' a.trc > many.trc
trctobp many.trc > many.tsv 2> many.err
grep -q 'warning: 50 data rows, but NumFrames says 48' many.err || fail "NumFrames warning: $(cat many.err)"; ok
assert_eq "$(grep '^# end' many.tsv)" "# end 50" "more rows than NumFrames: all read"
printf '# bonepose kinematics 1\nframe\ttime\tflexion\n0\t0\t1\n# end 1\n' > kin.tsv
expect_err 1 "bptotrc: kin.tsv:1: expected a 'markers' stream" bptotrc kin.tsv
expect_err 2 "bptotrc: invalid --units 'ft'" bptotrc -u ft in.tsv
need_full "bptotrc -o /dev/full" && expect_err 1 "bptotrc: write error" bptotrc -o "$FULL" in.tsv
# Multi-table streams: one table per TRC file, chosen with --trial.
{ cat in.tsv; sed 's/^0\t0\t100/0\t0\t777/' in.tsv; } > two.tsv
bptotrc -t 1 two.tsv > t1.trc
assert_eq "$(sed -n 7p t1.trc | cut -f 3)" 777 "--trial 1"
expect_err 1 "bptotrc: two.tsv: --trial 5: the stream has only 2 tables (0 to 1)" bptotrc -t 5 two.tsv

# bptomot: OpenSim storage layout, translations in metres.
awk 'BEGIN { print "# bonepose kinematics 1"
	print "frame\ttime\tflexion\tabduction\tinternal\tanterior\tproximal\tmedial"
	for (i = 0; i < 20; i++) printf "%d\t%g\t%g\t%g\t%g\t%g\t%g\t%g\n", i, i / 100, 60 * sin(i / 3), -2, i == 5 ? "NaN" : 3, 12.5, -400, 1
	print "# end 20" }' | sed 's/\t3$/\t3/' > k.tsv
bptomot --prefix knee_ -o k.mot k.tsv
assert_eq "$(sed -n 1,6p k.mot | tr '\n' ' ')" "k.mot version=1 nRows=20 nColumns=7 inDegrees=yes endheader " "MOT header"
assert_eq "$(sed -n 7p k.mot)" "time	knee_flexion	knee_abduction	knee_internal	knee_anterior	knee_proximal	knee_medial" "MOT columns"
assert_eq "$(sed -n 8p k.mot)" "0	0	-2	3	0.0125	-0.4	0.001" "MOT first row (mm -> m)"
assert_eq "$(awk 'NR > 7' k.mot | wc -l)" 20 "MOT rows"
assert_eq "$(awk -F '\t' 'NR > 7 { if (NF != 7) bad++ } END { print bad + 0 }' k.mot)" 0 "MOT fields"
# flexion column of the MOT is the stream's (to the printed precision).
assert_eq "$(paste <(col k.tsv flexion) <(awk -F '\t' 'NR > 7 { print $2 }' k.mot) | awk '{ d = $1 - $2; if (d < 0) d = -d; if (d > m) m = d } END { print m + 0 }')" 0 "MOT values"
assert_eq "$(bptomot --mm k.tsv | sed -n 8p | cut -f 5)" 12.5 "--mm"
expect_err 1 "bptomot: in.tsv:1: expected a 'kinematics' stream" bptomot in.tsv

# Real recordings: C3D (tests/data) -> stream -> TRC -> stream gives the
# same numbers, missing samples included, and the TRC header says what
# the C3D header says (od: point count, walk.c3d's model outputs kept
# with --model-outputs; rate; frames).
for f in walk.c3d Sample01-Eb015pi.c3d kinematics_tennis_serve_nan.c3d; do
	c3dtobp -q --model-outputs "$BP_DATA/$f" > c.tsv
	bptotrc c.tsv > c.trc
	trctobp c.trc > cr.tsv
	np=$(od -An -tu2 -j 2 -N 2 "$BP_DATA/$f" | tr -d ' ')
	assert_eq "$(sed -n 3p c.trc | cut -f 4)" "$np" "$f: TRC NumMarkers"
	assert_eq "$(sed -n 3p c.trc | cut -f 1)" "$(sed -n 's/^# rate: //p' c.tsv)" "$f: TRC DataRate"
	assert_eq "$(grep '^# end' cr.tsv)" "$(grep '^# end' c.tsv)" "$f: frames"
	assert_eq "$(data cr.tsv | head -n 1)" "$(data c.tsv | head -n 1)" "$f: the same columns"
	m=$(paste <(data c.tsv | tail -n +2) <(data cr.tsv | tail -n +2) |
		awk -F '\t' '{ n = NF / 2; for (i = 2; i <= n; i++) { a = $i; b = $(i + n)
			if ((a == "NaN") != (b == "NaN")) { print "NaN"; exit }
			if (a == "NaN") continue
			d = a - b; if (d < 0) d = -d; if (d > m) m = d } } END { print m + 0 }')
	assert_eq "$m" 0 "$f: C3D -> TRC -> stream, same numbers"
	bptotrc cr.tsv > cr.trc
	cmp -s c.trc cr.trc || fail "$f: TRC -> stream -> TRC changed the file"; ok
done
assert_eq "$(data c.tsv | grep -c NaN)" "$(data cr.tsv | grep -c NaN)" "tennis: missing markers through TRC"
[ "$(data cr.tsv | grep -c NaN)" -gt 0 ] || fail "tennis: missing markers expected"; ok

done_ok
