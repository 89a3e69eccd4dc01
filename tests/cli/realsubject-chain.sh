#!/bin/bash
# chainest on the real walk of tests/data/walk.c3d beside the single-
# segment route (doc/real-subject.md, section 10): the static and the
# landmarks as tests/cli/realsubject-c3d.sh builds them from Plug-in
# Gait's segment points; free equals poseest on both segments, a
# spherical knee centred by SCoRE on the walk reproduces Plug-in Gait's
# knee angles (its knee is a ball joint), and a hinge errs in rotation.
. "$(dirname "$0")/lib.sh"
W=$BP_DATA/walk.c3d
[ -f "$W" ] || fail "no $W (tests/data/README.md)"
c3dtobp -q --model-outputs --axes Y,Z,X -p 'RFEO,RFEA,RFEL,RFEP,RTIO,RTIA,RTIL,RTIP,RKneeAngles' "$W" > walk.tsv
awk -F '\t' -v OFS='\t' -f "$BP_SRC/tests/cli/pig-landmarks.awk" walk.tsv > landmarks.tsv
awk '/^#/ { print; next } !h { print; h = 1; next } n++ == 40 { print; print "# end 1"; exit }' \
	landmarks.tsv | sed 's/^# bonepose markers 1$/&\n# landmarks: FH LE ME LC MC LM MM/' > static.tsv
TH='RFEO,RFEA,RFEL,RFEP' SH='RTIO,RTIA,RTIL,RTIP'
G="gskin --femur FH,LE,ME --tibia MC,LC,MM,LM"
poseest -q --static static.tsv --cluster "$TH" --landmarks FH,LE,ME walk.tsv |
	poseest -q --static static.tsv --cluster "$SH" --landmarks LC,MC,LM,MM --segment tibia | $G > svd.tsv
chain() { # NAME CHAINEST-OPTIONS...
	local n=$1; shift
	chainest --static static.tsv --thigh "$TH" --shank "$SH" "$@" walk.tsv 2> $n.err | $G > $n.tsv
	[ ! -s $n.err ] || fail "$n: messages: $(head -n 2 $n.err)"; ok
	assert_eq "$(grep '^# end' $n.tsv)" "# end 221" "$n: every frame"
}
chain free --joint free
assert_close "$(maxabsdiff svd.tsv free.tsv flexion abduction internal anterior proximal medial)" 0 1e-9 "free vs poseest"
chain sphere --joint spherical --axis functional
# The hinge calibrated over the walk: the wrong model for this knee, whose
# parts of the trial disagree about the axis by degrees (its standard
# errors from the variation between runs of frames, over 2 deg): the
# default --max-se refuses it, with a warning, and keeps SARA's axis.
chainest -q --static static.tsv --thigh "$TH" --shank "$SH" --joint hinge --axis calibrate \
	walk.tsv 2>&1 > /dev/null | grep -q . && fail "-q: still a message"; ok
chainest --static static.tsv --thigh "$TH" --shank "$SH" --joint hinge --axis calibrate \
	walk.tsv 2>&1 > /dev/null | grep -q 'standard errors .* beyond --max-se' ||
	fail "hinge: the calibration is not refused"; ok
chain hinge --joint hinge --axis calibrate --max-se 5,10
# RMS difference (deg) of a component from Plug-in Gait's (abduction is
# its adduction with the sign turned).
rmsd() { # FILE COMPONENT PIG-COLUMN SIGN
	paste <(col "$1" "$2") <(col walk.tsv "$3") | awk -v s="$4" '{ d = $1 - s * $2; q += d * d; n++ }
		END { printf "%.4f\n", sqrt(q / n) }'
}
assert_close "$(rmsd sphere.tsv flexion RKneeAngles.x 1)" 0 0.3 "spherical chain: flexion vs Plug-in Gait"
assert_close "$(rmsd sphere.tsv abduction RKneeAngles.y -1)" 0 0.3 "spherical chain: ab/adduction"
assert_close "$(rmsd sphere.tsv internal RKneeAngles.z 1)" 0 0.3 "spherical chain: rotation"
# A hinge holds the axial rotation at the static's: degrees off.
r=$(rmsd hinge.tsv internal RKneeAngles.z 1)
awk -v r="$r" 'BEGIN { exit !(r > 3) }' || fail "hinge: rotation only $r deg from Plug-in Gait's"; ok
# SCoRE's centre: the knee centre, the femur frame's origin here.
c=$(grep '^# chainest.knee:' sphere.tsv | sed 's/.*cx \([^,]*\), cy \([^,]*\), cz \([^,;]*\).*/\1 \2 \3/')
assert_close "$(echo $c | awk '{ print sqrt($1 * $1 + $2 * $2 + $3 * $3) }')" 0 1 "SCoRE's centre from the knee centre (mm)"
done_ok
