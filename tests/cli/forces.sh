#!/bin/bash
# c3dtobp --analog and --forces: the analog channels and the force
# platforms' reactions, checked against
#   - platforms of types 1, 2, 3 and 4 whose channels tests/cli/mkfp.pl
#     makes from a known reaction by each type's own equations (points in
#     mm and in m, ORIGIN either way round): force, centre of pressure and
#     free moment back to float precision, at the analog and point rates;
#   - walk.c3d (four AMTI platforms): Vicon's own ground reaction force
#     of each foot (RGroundReactionForce, LGroundReactionForce, stored as
#     points in N/kg) times the subject's 73.4 kg (PROCESSING:Bodymass);
#   - Sample01 and Sample02 (two platforms of type 2, integer and real
#     storage, Intel, DEC and MIPS processors): the same reaction from
#     every format, upward, its centre of pressure on the loaded platform.
. "$(dirname "$0")/lib.sh"

D=$BP_SRC/tests/data
MKFP=$BP_SRC/tests/cli/mkfp.pl

# The known reaction of mkfp.pl at time u (frames): the largest
# |difference| of the stream's columns from it, over the rows whose frame
# is a multiple of STEP (all rows: 1) and away from the first and last
# ROWS rows; with POINT, u is the frame (the point rate), else frame / 4.
known_err() { # FILE POINT SKIP
	awk -F '\t' -v point="$2" -v skip="$3" '
	/^#/ { next }
	$1 == "frame" { next }
	{ rows[n++] = $0 }
	END {
		m = 0
		for (k = skip; k < n - skip; k++) {
			split(rows[k], f, "\t")
			u = point ? f[1] : f[1] / 4
			w[3] = 10 + u; w[4] = -5 + 0.5 * u; w[5] = 700 + 10 * u
			w[6] = 1020 + u; w[7] = 470 + 2 * u; w[8] = 0
			w[9] = 0; w[10] = 0; w[11] = 1000 + 50 * u
			for (i = 3; i <= 11; i++) {
				d = f[i] - w[i]; if (d < 0) d = -d
				if (f[i] == "NaN") d = 1e300
				if (d > m) m = d
			}
		}
		printf "%.6g\n", m
	}' "$1"
}

for t in 1 2 3 4; do
	for u in mm m; do
		for s in 1 -1; do
			perl "$MKFP" fp.c3d $t 10 4 $s $u
			what="type $t, points in $u, ORIGIN sign $s"
			c3dtobp -q --forces fp.c3d > fp.tsv || fail "$what: c3dtobp"
			assert_eq "$(grep -c -v '^#' fp.tsv)" 41 "$what: 40 samples"
			e=$(known_err fp.tsv 0 0)
			assert_close "$e" 0 0.002 "$what: the reaction at the analog rate"
			# At the point rate the box mean of a linear force is its
			# value at the frame (interior frames); the moment p x F,
			# quadratic in u, exceeds its value there by var(u) (p1 x
			# F1), var(u) 0.094 frame^2 for 4 samples: (1.9, -0.9,
			# -0.14) N mm here, which moves the centre of pressure by
			# 0.003 mm and leaves 0.10 to 0.14 N mm in the free moment
			# (0.1056 at frame 1).
			c3dtobp -q --forces --forces-rate point fp.c3d > fpp.tsv
			assert_eq "$(grep -c -v '^#' fpp.tsv)" 11 "$what: 10 frames"
			e=$(known_err fpp.tsv 1 1)
			assert_close "$e" 0.1056 0.001 "$what: the reaction at the point rate"
		done
	done
done
# ORIGIN given the other way round is warned about, once per platform.
perl "$MKFP" fp.c3d 2 10 4 -1
c3dtobp --forces fp.c3d 2> fp.err > /dev/null
assert_eq "$(grep -c 'has a positive z: read as its negative' fp.err)" 1 "ORIGIN warning"
# The stream: its kind, rate and columns, and the platform's description.
perl "$MKFP" fp.c3d 3
c3dtobp --forces fp.c3d > fp.tsv
assert_eq "$(head -n 1 fp.tsv)" "# bonepose forces 1" "forces: kind"
assert_eq "$(grep '^# rate:' fp.tsv)" "# rate: 400" "forces: the analog rate"
assert_eq "$(grep -v '^#' fp.tsv | head -n 1)" "$(printf 'frame\ttime\tFP1.force.x\tFP1.force.y\tFP1.force.z\tFP1.cop.x\tFP1.cop.y\tFP1.cop.z\tFP1.moment.x\tFP1.moment.y\tFP1.moment.z')" "forces: columns"
grep -q '^# forces.FP1: type 3; channels 1 (Fx12) 2 (Fx34) 3 (Fy14) 4 (Fy23) 5 (Fz1) 6 (Fz2) 7 (Fz3) 8 (Fz4)$' fp.tsv || fail "forces: the platform's line"; ok
assert_eq "$(grep '^# forces.FP1.corners:' fp.tsv)" "# forces.FP1.corners: 700 700 0 1300 700 0 1300 300 0 700 300 0" "forces: the corners, file axes"
c3dtobp --forces --axes Y,Z,X fp.c3d | grep -q '^# forces.FP1.corners: 700 0 700 700 0 1300 300 0 1300 300 0 700$' || fail "forces: the corners, bonepose axes"; ok
c3dtobp --forces --forces-rate point fp.c3d | grep -q '^# rate: 100$' || fail "forces: the point rate"; ok
# --axes maps every vector: a Z-up laboratory walking along -X with its
# right at +Y (bonepose x from -X, y from Z, z from Y).
perl "$MKFP" fp.c3d 2
c3dtobp -q --forces fp.c3d > a.tsv
c3dtobp -q --forces --axes=-X,Z,Y fp.c3d > b.tsv
assert_eq "$(paste <(col a.tsv FP1.force.x) <(col b.tsv FP1.force.x) | awk '$1 != -$2' | wc -l)" 0 "--axes: x from -X"
assert_eq "$(paste <(col a.tsv FP1.cop.z) <(col b.tsv FP1.cop.y) | awk '$1 != $2' | wc -l)" 0 "--axes: y from Z"
assert_eq "$(paste <(col a.tsv FP1.moment.z) <(col b.tsv FP1.moment.y) | awk '$1 != $2' | wc -l)" 0 "--axes: the moment too"
# Below --cop-min the centre of pressure and the free moment are NaN, the
# force stays.
c3dtobp -q --forces --cop-min 705 fp.c3d > c.tsv
assert_eq "$(col c.tsv FP1.cop.x | head -n 3 | tr '\n' ' ')" "NaN NaN 1020.5 " "--cop-min: none below it (700, 702.5 N), one at it (705 N)"
assert_eq "$(col c.tsv FP1.moment.z | head -n 2 | tr '\n' ' ')" "NaN NaN " "--cop-min: no free moment below it"
assert_eq "$(col c.tsv FP1.force.z | sed -n 2p)" 702.5 "--cop-min: the force stays"

# --analog: every channel in its units, (raw - OFFSET) x SCALE x GEN_SCALE.
perl "$MKFP" fp.c3d 2 3 2
c3dtobp --analog fp.c3d > an.tsv
assert_eq "$(head -n 1 an.tsv)" "# bonepose analog 1" "analog: kind"
assert_eq "$(grep '^# analog.units:' an.tsv)" "# analog.units: N N N Nmm Nmm Nmm V" "analog: units"
assert_eq "$(grep -v '^#' an.tsv | head -n 1)" "$(printf 'frame\ttime\tFx\tFy\tFz\tMx\tMy\tMz\tSpare')" "analog: columns"
assert_eq "$(col an.tsv Spare | sort -u)" 5 "analog: a constant channel"
assert_eq "$(col an.tsv frame | tr '\n' ' ')" "0 1 2 3 4 5 " "analog: 2 samples x 3 frames"
assert_eq "$(col an.tsv time | tr '\n' ' ')" "0 0.005 0.01 0.015 0.02 0.025 " "analog: times"
# Fx in the platform's axes is -(10 + u)
assert_eq "$(col an.tsv Fx | tr '\n' ' ')" "-10 -10.5 -11 -11.5 -12 -12.5 " "analog: values"

# walk.c3d: each foot's reaction against Vicon's (N/kg) x 73.4 kg, over
# the frames where Vicon gives one: the right foot on platform 4, the left
# on platform 2.
W=$D/walk.c3d
c3dtobp --forces --forces-rate point "$W" > wf.tsv
c3dtobp --model-outputs -p 'RGroundReactionForce,LGroundReactionForce' "$W" > wg.tsv 2>/dev/null
for side in R:FP4 L:FP2; do
	s=${side%%:*}; p=${side#*:}
	e=$(for c in x y z; do
		paste <(col wf.tsv $p.force.$c) <(col wg.tsv ${s}GroundReactionForce.$c)
	done | awk '$2 != "NaN" { n++; d = $1 - 73.4 * $2; if (d < 0) d = -d;
		if (d > m) m = d } END { printf "%d %.3f\n", n / 3, m }')
	printf 'walk.c3d, %s foot on %s: %s frames, max |bonepose - 73.4 x Vicon| %s N\n' $s $p ${e% *} ${e#* }
	[ "${e% *}" -ge 60 ] || fail "walk.c3d $s: only ${e% *} frames compared"; ok
	assert_close "${e#* }" 0 1.5 "walk.c3d $s: the ground reaction force"
done
# The analog rate: 20 samples a frame, 4420 rows; its frame 20 x 20 is
# the point rate's frame 20 within the box mean's smoothing.
c3dtobp --forces "$W" > wa.tsv
assert_eq "$(grep -c -v '^#' wa.tsv)" 4421 "walk.c3d: 221 x 20 samples"

# Sample01 and Sample02: every format gives the same reaction; the
# vertical force (Z up) is upward, and where it exceeds 100 N the centre
# of pressure lies on that platform (its corners' x and y span).
for set in "Sample01 Eb015pi Eb015pr Eb015vi Eb015vr" "Sample02 pc_int pc_real dec_int dec_real sgi_int sgi_real"; do
	set -- $set; base=$1; shift; ref=
	for v in "$@"; do
		c3dtobp -q --forces --forces-rate point "$D/$base-$v.c3d" | grep -v '^#' > s-$v.tsv
		if [ -z "$ref" ]; then ref=s-$v.tsv; continue; fi
		cmp -s "$ref" s-$v.tsv || fail "$base-$v: not the reaction of $ref"; ok
	done
	neg=$(awk -F '\t' 'NR > 1 && ($5 < -20 || $14 < -20)' "$ref" | wc -l)
	assert_eq "$neg" 0 "$base: the vertical force is upward"
done
c3dtobp -q --forces "$D/Sample01-Eb015pi.c3d" | awk -F '\t' '
	/^# forces.FP/ { next } /^#/ { next } $1 == "frame" { next }
	$5 > 100 && ($6 < 57 || $6 > 522 || $7 < 1242 || $7 > 1752) { bad++ }
	$5 > 100 { n++ }
	END { print n + 0, bad + 0 }' > cop.txt
read n bad < cop.txt
[ "$n" -gt 100 ] || fail "Sample01: only $n loaded samples on platform 1"; ok
assert_eq "$bad" 0 "Sample01: the centre of pressure on platform 1"

# gaitevents --forces on walk.c3d: the platforms' strikes and foot offs
# replace the markers' (Zeni's, from the filtered markers); against the
# file's own events (Vicon's, from its platforms: 0.1405, 0.7035 s foot
# strikes, 0.844, 1.372 s foot offs) within 1 ms; the right foot's second
# strike, on platform 1 (the file's 1.22 s), within 10 ms.
c3dtobp -q --axes Y,Z,X "$W" | lowpass -q -f 6 > wm.tsv
c3dtobp -q --forces --axes Y,Z,X "$W" > wfb.tsv
gaitevents -f wfb.tsv wm.tsv > ge.tsv 2> ge.err
ev() { grep "^# events.$1:" ge.tsv | cut -d ' ' -f "$2"; }
assert_close "$(ev right.foot-strike 3)" 0.1405 0.001 "plates: right foot strike on FP4"
assert_close "$(ev left.foot-strike 3)" 0.7035 0.001 "plates: left foot strike on FP2"
assert_close "$(ev right.foot-off 3)" 0.844 0.001 "plates: right foot off FP4"
assert_close "$(ev left.foot-off 4)" 1.372 0.001 "plates: left foot off FP2"
assert_close "$(ev right.foot-strike 4)" 1.22 0.01 "plates: right foot strike on FP1"
# The left foot's first foot off (before any platform) stays the markers'.
gaitevents -q wm.tsv > gk.tsv
assert_eq "$(grep '^# events.left.foot-off:' gk.tsv | cut -d ' ' -f 3)" "$(ev left.foot-off 3)" "plates: a markers' event kept"
grep -q '^# gaitevents.plates: FP1 right.foot-strike 1.2261 (markers 1.1844: +41.7 ms); FP2 left.foot-strike 0.7031' ge.tsv || fail "plates: the metadata"; ok
grep -q 'table 0: 3 foot strikes from the platforms instead of the markers' ge.err || fail "plates: the note"; ok
# Only the right foot: the left foot's strike on FP2 has no right heel
# near it, and is left out with a warning.
gaitevents -s right -f wfb.tsv wm.tsv > /dev/null 2> ge1.err
grep -q 'warning: FP2: a foot strike at 0.7031 s with no heel within --plate-margin 50 mm of the platform (right heel' ge1.err || fail "plates: no heel on FP2"; ok
# A higher threshold finds the same strikes (timed at the lower one).
gaitevents -q --plate-threshold 100,10 -f wfb.tsv wm.tsv > ge2.tsv
assert_eq "$(grep '^# events' ge2.tsv)" "$(grep '^# events' ge.tsv)" "plates: --plate-threshold 100,10"
# Refused.
expect_err 2 "gaitevents: --forces combines the platforms' events with detected ones: not with --event" gaitevents -f wfb.tsv -e right.foot-strike=0.1 wm.tsv
expect_err 2 "gaitevents: --plate-threshold: OFF 30 N is above ON 20 N" gaitevents -f wfb.tsv --plate-threshold 20,30 wm.tsv
expect_err 2 "gaitevents: invalid number 'x' for --plate-threshold" gaitevents -f wfb.tsv --plate-threshold x wm.tsv
expect_err 1 "gaitevents: wm.tsv:" gaitevents -f wm.tsv wm.tsv
grep -v '^# forces.FP3.corners' wfb.tsv > nocorner.tsv
expect_err 1 "gaitevents: nocorner.tsv:" gaitevents -f nocorner.tsv wm.tsv
grep -q "no '# forces.FP3.corners:'" "$T/.err" || fail "plates: the missing outline named"; ok
cat wm.tsv wm.tsv > wm2.tsv
expect_err 1 "gaitevents: wfb.tsv: 1 table, fewer than the markers'" gaitevents -q -f wfb.tsv wm2.tsv

# Refused: what is not there, and options that do not go together.
perl "$BP_SRC/tests/cli/badinput/mkc3d.pl" nofp.c3d A,B 3
expect_err 1 "c3dtobp: nofp.c3d: the file has no analog channels" c3dtobp --forces nofp.c3d
expect_err 2 "c3dtobp: --analog and --forces: one stream at a time" c3dtobp --analog --forces fp.c3d
expect_err 2 "c3dtobp: --points is for the points: not with --forces" c3dtobp --forces -p A fp.c3d
expect_err 2 "c3dtobp: --cop-min is for --forces" c3dtobp --cop-min 5 fp.c3d
expect_err 2 "c3dtobp: --axes: the analog channels are written as the file holds them" c3dtobp --analog --axes Z,Y,-X fp.c3d
expect_err 2 "c3dtobp: --forces-rate: unknown 'video'" c3dtobp --forces --forces-rate video fp.c3d
# A platform type not read, a channel not among the analog channels, a
# unit not known, corners on one point, type 4 without its matrix.
bad() { perl "$MKFP" bad.c3d "$1" 10 4 1 mm "$2"; expect_err 1 "c3dtobp: bad.c3d: $3" c3dtobp --forces bad.c3d; }
bad 2 type "FORCE_PLATFORM:TYPE: platform 1 is of type 5 (types 1, 2, 3 and 4 are read)"
bad 2 channel "FORCE_PLATFORM:CHANNEL: channel 3 of platform 1 is 99, not an analog channel (1 to 7)"
bad 2 unit "ANALOG:UNITS: channel 1 (Fx) of platform 1 is in 'lbf', not a unit of force (N, kN) known here"
bad 2 corners "FORCE_PLATFORM:CORNERS: the corners of platform 1 span no plane"
bad 4 cal "FORCE_PLATFORM:CAL_MATRIX is missing, and platform 1 is of type 4"
# --analog of those files still works: the channels are fine.
c3dtobp --analog bad.c3d > /dev/null || fail "--analog of a file whose platform is wrong"; ok
done_ok
