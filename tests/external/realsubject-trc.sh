#!/bin/bash
# The real-subject workflow of doc/real-subject.md on the Rajagopal static
# and walking trials, distributed with OpenSim's Rajagopal model and kept
# out of the tree (their licence is unstated): make check-external, with
# BP_TRC_DIR naming the folder that holds rajagopal-static_walk_1.trc and
# rajagopal-motion_capture_walk.trc (tests/cli/realsubject-c3d.sh runs the
# same workflow on a trial in tests/data in every make check).  TRC ->
# marker streams -> poseest (SVD, thigh and shank clusters, calibrated on
# the static) -> gskin (tibial frame from the shank-tracked femoral
# epicondyles and the malleoli) -> knee
# flexion over the right stride with the shape of normal walking.
# Hip centre: the static trial's R_HJC marker as FH.
. "$(dirname "$0")/lib.sh"

D=$(trc_dir)

trctobp -r R_HJC=FH,R.Knee=LE,R.MKnee=ME,R.Ankle=LM,R.MAnkle=MM \
	-A R.Knee=LC,R.MKnee=MC -p 'R.TH*,R.SH*,FH,LE,ME,LC,MC,LM,MM' \
	-l FH,LE,ME,LC,MC,LM,MM "$D/rajagopal-static_walk_1.trc" > static.tsv
trctobp -p 'R.TH*,R.SH*,R.Heel,S2' "$D/rajagopal-motion_capture_walk.trc" > walk.tsv
poseest --static static.tsv --method svd --cluster 'R.TH*' \
	--landmarks FH,LE,ME --segment femur --residual walk.tsv > thigh.tsv
poseest --static static.tsv --method svd --cluster 'R.SH*' \
	--landmarks LC,MC,LM,MM --segment tibia --residual walk.tsv > shankres.tsv
poseest --static static.tsv --method svd --cluster 'R.SH*' \
	--landmarks LC,MC,LM,MM --segment tibia thigh.tsv > both.tsv
gskin --femur FH,LE,ME --tibia MC,LC,MM,LM both.tsv > kin.tsv
bptomot --prefix knee_ -o kin.mot kin.tsv

nf=$(grep -c -v '^#' walk.tsv); nf=$((nf - 1))
assert_eq "$nf" 238 "walking frames"
# SVD residuals: within a few millimetres, no frame fails.
for fs in thigh.tsv:femur shankres.tsv:tibia; do
	f=${fs%:*} seg=${fs#*:}
	assert_eq "$(col $f poseest.$seg.rms | grep -c -i nan || true)" 0 "$f: no failed frame"
	m=$(col $f poseest.$seg.rms | sort -g | tail -n 1)
	assert_close "$m" 0 4 "$f: largest SVD residual (mm)"
	printf '%s: largest SVD rms residual %s mm\n' "$f" "$m"
done
assert_eq "$(col kin.tsv flexion | grep -c -i nan || true)" 0 "no NaN flexion"

# Right heel strikes (Zeni et al. 2008): maxima of R.Heel.x - S2.x.
paste <(col walk.tsv R.Heel.x) <(col walk.tsv S2.x) <(col kin.tsv flexion) |
	awk '{ print NR - 1, $1 - $2, $3 }' > ev.txt
hs=$(awk '{ f[NR] = $1; d[NR] = $2 } END { for (i = 3; i <= NR - 2; i++)
	if (d[i] > 200 && d[i] >= d[i-1] && d[i] >= d[i+1] && d[i] >= d[i-2] && d[i] >= d[i+2])
		printf "%d ", f[i] }' ev.txt)
set -- $hs
[ $# -ge 2 ] || fail "fewer than two right heel strikes found ($hs)"; ok
h1=$1 h2=$2
printf 'right stride: frames %d to %d\n' "$h1" "$h2"
stats=$(awk -v a="$h1" -v b="$h2" '$1 >= a && $1 <= b { p = ($1 - a) / (b - a)
	if ($1 == a) hs = $3
	if (p <= 0.25 && (lp == "" || $3 > lp)) lp = $3
	if (p >= 0.15 && p <= 0.5 && (sm == "" || $3 < sm)) sm = $3
	if (p >= 0.55 && (sw == "" || $3 > sw)) { sw = $3; swp = p } }
	END { printf "%.2f %.2f %.2f %.2f %.2f\n", hs, lp, sm, sw, swp }' ev.txt)
set -- $stats
printf 'knee flexion: heel strike %s, loading peak %s, stance minimum %s, swing peak %s (at %s of the stride) deg\n' "$@"
awk -v x="$1" 'BEGIN { exit !(x >= -8 && x <= 10) }' || fail "flexion at heel strike $1"; ok
awk -v x="$2" 'BEGIN { exit !(x >= 12 && x <= 25) }' || fail "loading peak $2"; ok
awk -v x="$3" -v l="$2" 'BEGIN { exit !(x < l - 3) }' || fail "stance minimum $3 not below the loading peak $2"; ok
awk -v x="$4" 'BEGIN { exit !(x >= 55 && x <= 75) }' || fail "swing peak $4"; ok
awk -v x="$5" 'BEGIN { exit !(x >= 0.6 && x <= 0.85) }' || fail "swing peak at $5 of the stride"; ok
# The MOT file carries the same flexion.
assert_eq "$(sed -n 3p kin.mot)" "nRows=$nf" "MOT rows"
done_ok
