#!/bin/bash
# The real-subject workflow without a hip-centre marker, on the Rajagopal
# static and walking trials (out of the tree, their licence being
# unstated: make check-external, BP_TRC_DIR naming their folder; in every
# make check, tests/cli/walkc3d.sh and jointfit.sh cover jointfit):
# the femoral head centre FH by regression from the static's pelvic
# markers (jointfit), ignoring the trial's own R_HJC marker; the distance
# between the two, per method, against its documented bound
# (doc/real-subject.md, section 6); FH carried into the walk by the
# pelvis's cluster; the knee flexion over the right stride within the
# documented bands, its offset from the R_HJC curve; and the MOT for the
# data set's own model (Rajagopal).
. "$(dirname "$0")/lib.sh"

D=$(trc_dir)
PEL=L.ASIS,R.ASIS,L.PSIS,R.PSIS

# The static: clusters, pelvis, landmarks; R_HJC kept under its own name,
# as a reference only.
trctobp -r R.Knee=LE,R.MKnee=ME,R.Ankle=LM,R.MAnkle=MM,L.Knee=LLE,L.MKnee=LME,L.Ankle=LLM,L.MAnkle=LMM \
	-A R.Knee=LC,R.MKnee=MC,L.Knee=LLC,L.MKnee=LMC \
	-p 'R.TH*,R.SH*,L.TH*,L.SH*,?.ASIS,?.PSIS,LE,ME,LC,MC,LM,MM,LLE,LME,LLC,LMC,LLM,LMM,R_HJC,L_HJC' \
	-l LE,ME,LC,MC,LM,MM,LLE,LME,LLC,LMC,LLM,LMM "$D/rajagopal-static_walk_1.trc" > s0.tsv
trctobp -p 'R.TH*,R.SH*,L.TH*,L.SH*,?.ASIS,?.PSIS,R.Heel,L.Heel,S2' "$D/rajagopal-motion_capture_walk.trc" > walk.tsv

# 1. Each regression against the data set's centres (static, mean over
# its rows): the bound is 45 mm for Harrington's, 55 mm for the others.
meandist() { # FILE A B
	awk -F '\t' -v A="$2" -v B="$3" '/^#/ { next } !h { for (i = 1; i <= NF; i++) { if ($i == A ".x") a = i; if ($i == B ".x") b = i }
		h = 1; next } { d = 0; for (k = 0; k < 3; k++) d += ($(a + k) - $(b + k)) ^ 2; s += sqrt(d); n++ }
		END { printf "%.1f\n", s / n }' "$1"
}
for m in harrington harrington-ll bell davis; do
	jointfit -q --hip $m --pelvis $PEL --leg-points R.ASIS,MM,L.ASIS,LMM s0.tsv > h-$m.tsv
	r=$(meandist h-$m.tsv RHJC R_HJC) l=$(meandist h-$m.tsv LHJC L_HJC)
	printf '%-14s FH - R_HJC %5s mm, left %5s mm\n' "$m" "$r" "$l"
	b=55; [ $m = harrington ] && b=45
	assert_close "$r" 0 $b "$m: right centre vs R_HJC (mm)"
	assert_close "$l" 0 $b "$m: left centre vs L_HJC (mm)"
done
# Where the difference lies: in the pelvic frame, mostly antero-posterior.
jointfit -q --hip harrington --pelvis $PEL --rename RHJC=FH,LHJC=LFH s0.tsv > static.tsv
grep -q '^# jointfit.hip.right: harrington (Harrington et al. 2007), in the pelvic frame of L.ASIS R.ASIS L.PSIS R.PSIS' static.tsv || fail "method metadata"; ok

# 2. FH carried by the pelvis's cluster into the walk (cluster and landmark
# from jointfit's metadata), then the thigh and shank as in section 3.
poseest -q --static static.tsv --segment pelvis walk.tsv > pelvis.tsv
grep -qx '# poseest.pelvis.landmarks: FH LFH' pelvis.tsv || fail "the pelvis carries both centres"; ok
poseest -q --static static.tsv --cluster 'R.TH*' --landmarks LE,ME pelvis.tsv |
	poseest -q --static static.tsv --cluster 'R.SH*' --landmarks LC,MC,LM,MM --segment tibia |
	gskin > kin.tsv
poseest -q --static static.tsv --cluster 'L.TH*' --landmarks LLE,LME --segment lfemur pelvis.tsv |
	poseest -q --static static.tsv --cluster 'L.SH*' --landmarks LLC,LMC,LLM,LMM --segment ltibia |
	gskin --side left --femur LFH,LLE,LME --tibia LMC,LLC,LMM,LLM > kin-left.tsv
# The same with the data set's R_HJC as FH, for the offset.
sed 's/\tR_HJC\./\tFH./g; s/^# landmarks: /# landmarks: FH /' s0.tsv > s-rhjc.tsv
poseest -q --static s-rhjc.tsv --cluster 'R.TH*' --landmarks FH,LE,ME walk.tsv |
	poseest -q --static s-rhjc.tsv --cluster 'R.SH*' --landmarks LC,MC,LM,MM --segment tibia |
	gskin > kin0.tsv
assert_eq "$(col kin.tsv flexion | grep -c -i nan || true)" 0 "no NaN flexion"
# FH carried by the thigh instead: the same mean, frames a few deg apart.
poseest -q --static static.tsv --cluster 'R.TH*' --landmarks FH,LE,ME walk.tsv |
	poseest -q --static static.tsv --cluster 'R.SH*' --landmarks LC,MC,LM,MM --segment tibia |
	gskin > kin-thigh.tsv
set -- $(paste <(col kin.tsv flexion) <(col kin-thigh.tsv flexion) | awk '{ d = $1 - $2; s += d; if (d < 0) d = -d; if (d > m) m = d }
	END { printf "%.2f %.2f\n", s / NR, m }')
printf 'FH carried by the pelvis - by the thigh: mean %s deg, largest %s deg\n' "$1" "$2"
assert_close "$1" 0 0.5 "pelvis- vs thigh-carried FH: mean flexion difference (deg)"
assert_close "$2" 0 6 "pelvis- vs thigh-carried FH: largest difference (deg)"
off=$(paste <(col kin.tsv flexion) <(col kin0.tsv flexion) | awk '{ d = $1 - $2; s += d; if (d < m || NR == 1) m = d; if (d > M || NR == 1) M = d }
	END { printf "%.2f %.2f %.2f\n", s / NR, m, M }')
set -- $off
printf 'knee flexion, regression FH - R_HJC FH: mean %s deg (%s to %s)\n' "$1" "$2" "$3"
assert_close "$1" -4.3 2 "flexion offset of the regression centre (deg)"

# 3. The bands of the stride (as sections 4 and 6 document them): each
# knee from its heel strikes (maxima of HEEL.x - S2.x, Zeni et al. 2008).
stride() { # HEEL KINEMATICS: heel strike, loading peak, stance minimum,
	# swing peak, where it is (fraction of the stride)
	paste <(col walk.tsv $1.x) <(col walk.tsv S2.x) <(col $2 flexion) |
		awk '{ print NR - 1, $1 - $2, $3 }' > ev.txt
	hs=$(awk '{ f[NR] = $1; d[NR] = $2 } END { for (i = 3; i <= NR - 2; i++)
		if (d[i] > 200 && d[i] >= d[i-1] && d[i] >= d[i+1] && d[i] >= d[i-2] && d[i] >= d[i+2])
			printf "%d ", f[i] }' ev.txt)
	set -- $hs
	[ $# -ge 2 ] || fail "fewer than two heel strikes of $1 found ($hs)"
	awk -v a="$1" -v b="$2" '$1 >= a && $1 <= b { p = ($1 - a) / (b - a)
		if ($1 == a) hs = $3
		if (p <= 0.25 && (lp == "" || $3 > lp)) lp = $3
		if (p >= 0.15 && p <= 0.5 && (sm == "" || $3 < sm)) sm = $3
		if (p >= 0.55 && (sw == "" || $3 > sw)) { sw = $3; swp = p } }
		END { printf "%.2f %.2f %.2f %.2f %.2f\n", hs, lp, sm, sw, swp }' ev.txt
}
bands() { # SIDE HS-LOW LOADING-LOW then the five values
	side=$1 hlo=$2 llo=$3; shift 3
	printf '%s knee flexion (regression FH): heel strike %s, loading peak %s, stance minimum %s, swing peak %s (at %s of the stride) deg\n' $side "$@"
	awk -v x="$1" -v l="$hlo" 'BEGIN { exit !(x >= l && x <= 10) }' || fail "$side: flexion at heel strike $1"; ok
	awk -v x="$2" -v l="$llo" 'BEGIN { exit !(x >= l && x <= 25) }' || fail "$side: loading peak $2"; ok
	awk -v x="$3" -v l="$2" 'BEGIN { exit !(x < l - 3) }' || fail "$side: stance minimum $3 not below the loading peak $2"; ok
	awk -v x="$4" 'BEGIN { exit !(x >= 55 && x <= 75) }' || fail "$side: swing peak $4"; ok
	awk -v x="$5" 'BEGIN { exit !(x >= 0.6 && x <= 0.85) }' || fail "$side: swing peak at $5 of the stride"; ok
}
bands right -8 12 $(stride R.Heel kin.tsv)
# The left knee reads some 4 deg lower through stance with the data set's
# own L_HJC as well (-12.3 deg at heel strike, 9.3 at the loading peak):
# its bands are wider there.
bands left -15 8 $(stride L.Heel kin-left.tsv)
sed 's/\tL_HJC\./\tLFH./g; s/^# landmarks: /# landmarks: LFH /' s0.tsv > s-lhjc.tsv
poseest -q --static s-lhjc.tsv --cluster 'L.TH*' --landmarks LFH,LLE,LME --segment lfemur walk.tsv |
	poseest -q --static s-lhjc.tsv --cluster 'L.SH*' --landmarks LLC,LMC,LLM,LMM --segment ltibia |
	gskin --side left --femur LFH,LLE,LME --tibia LMC,LLC,LMM,LLM > kin-left0.tsv
set -- $(stride L.Heel kin-left0.tsv)
printf 'left knee flexion (L_HJC): heel strike %s, loading peak %s deg\n' "$1" "$2"
assert_close "$1" -12.3 1 "left knee with L_HJC: heel strike (deg)"
off=$(paste <(col kin-left.tsv flexion) <(col kin-left0.tsv flexion) | awk '{ s += $1 - $2 } END { printf "%.2f", s / NR }')
printf 'left knee flexion, regression FH - L_HJC: mean %s deg\n' "$off"
assert_close "$off" 0.5 1 "left flexion offset of the regression centre (deg)"

# 4. For the data set's own model, both knees: knee_angle = flexion (and
# its beta); the hyperextension at heel strike leaves the clamped range:
# warned.
bptomot --model rajagopal2015 -o knees.mot kin.tsv kin-left.tsv 2> mot.err
grep -q "warning: knee_angle_r spans -" mot.err || fail "range warning for the hyperextension"; ok
assert_eq "$(sed -n 7p knees.mot)" "time	knee_angle_r	knee_angle_r_beta	knee_angle_l	knee_angle_l_beta" "MOT columns"
assert_eq "$(sed -n 3p knees.mot)" "nRows=$(col kin.tsv frame | wc -l)" "MOT rows"
assert_eq "$(paste <(awk -F '\t' 'NR > 7 { print $4 }' knees.mot) <(col kin-left.tsv flexion) | awk '{ d = $1 - $2; if (d < 0) d = -d; if (d > m) m = d } END { print m + 0 }')" 0 "knee_angle_l = left flexion"
done_ok
