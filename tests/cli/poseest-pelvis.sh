#!/bin/bash
# poseest --segment pelvis: the pelvis's cluster carries the hip joint
# centres of the static (jointfit) into a trial like any segment's
# landmarks; its defaults (the cluster and landmarks that jointfit's
# metadata names, else LASI,RASI,LPSI,RPSI and RHJC,LHJC), its metadata,
# pose stream and diagnostics.  Truth: tests/cli/data/hipknee.awk, whose
# hip centre is fixed in the pelvis.
. "$(dirname "$0")/lib.sh"
GEN=$BP_SRC/tests/cli/data/hipknee.awk

awk -v n=0 -f "$GEN" > static.tsv
awk -v n=200 -f "$GEN" > walk.tsv
awk -v n=200 -v noise=1 -v seed=7 -f "$GEN" > noisy.tsv
# The static's true hip centre as the landmark RHJC (a hip-centre marker).
sed 's/TRUEHJC\./RHJC./g; s/^# side: right$/# side: right\n# landmarks: RHJC/' static.tsv > s-true.tsv

sed 's/TRUEHJC\./RHJC./g' static.tsv > s-bare.tsv

# Without metadata: the conventional pelvic markers and landmarks RHJC,
# LHJC (LHJC absent from the static is an error); '# landmarks:' keeps
# those it names.
expect_err 1 "poseest: s-bare.tsv: landmark 'LHJC' missing from the static" poseest --static s-bare.tsv --segment pelvis walk.tsv
poseest --static s-true.tsv --segment pelvis -p pose.tsv -R walk.tsv > out.tsv
grep -qx '# poseest.pelvis.landmarks: RHJC' out.tsv || fail "default landmarks filtered by '# landmarks:'"; ok
grep -qx '# poseest.pelvis.cluster: LASI RASI LPSI RPSI' out.tsv || fail "default pelvis cluster"; ok
grep -qx '# poseest.pelvis.method: svd' out.tsv || fail "segment metadata"; ok
m=$(awk -F '\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) { if ($i == "RHJC.x") a = i; if ($i == "TRUEHJC.x") b = i }; h = 1; next }
	{ d = 0; for (k = 0; k < 3; k++) d += ($(a + k) - $(b + k)) ^ 2; if (d > m) m = d } END { printf "%.9f", sqrt(m) }' out.tsv)
assert_close "$m" 0 1e-5 "the static's hip centre carried by the pelvis (noise-free)"
assert_eq "$(grep -v '^#' pose.tsv | head -n 1 | cut -f 3-5)" "pelvis.ox	pelvis.oy	pelvis.oz" "pose columns"
assert_eq "$(col pose.tsv pelvis.r22 | wc -l)" 200 "pose rows"
assert_close "$(col out.tsv poseest.pelvis.rms | sort -g | tail -n 1)" 0 1e-5 "rigid pelvis: no residual"
# With jointfit's metadata nothing needs naming: cluster and landmarks.
jointfit --hip harrington static.tsv > s-hjc.tsv
poseest --static s-hjc.tsv --segment pelvis noisy.tsv > carried.tsv
grep -qx '# poseest.pelvis.landmarks: RHJC LHJC' carried.tsv || fail "landmarks from '# segment.pelvis:'"; ok
# Under 1 mm of noise the carried centre stays within a few mm of the
# regression of each noisy frame (both noisy) and follows the pelvis.
jointfit --hip harrington --rename RHJC=RREG,LHJC=LREG noisy.tsv > reg.tsv
m=$(paste <(col carried.tsv RHJC.x) <(col carried.tsv RHJC.y) <(col carried.tsv RHJC.z) \
	<(col reg.tsv RREG.x) <(col reg.tsv RREG.y) <(col reg.tsv RREG.z) |
	awk '{ d = sqrt(($1-$4)^2 + ($2-$5)^2 + ($3-$6)^2); s += d; n++ } END { printf "%.3f", s / n }')
assert_close "$m" 0 3 "pelvis-carried vs per-frame regression under 1 mm noise (mean, mm)"
printf 'pelvis-carried hip centre vs the regression of each noisy frame: %s mm on average\n' "$m"
# A trial without the pelvic markers: a clear error.
expect_err 1 "poseest: m.tsv:" bash -c "'$BP_SRC/tools/synth-markers' > m.tsv; poseest --static s-hjc.tsv --segment pelvis m.tsv"
done_ok
