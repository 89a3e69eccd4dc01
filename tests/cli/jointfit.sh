#!/bin/bash
# jointfit on data made in the test (tests/cli/data/hipknee.awk: a pelvis,
# a thigh turning about a known hip centre, a shank about a known knee
# axis) and on fblgen's knee: the EXAMPLES of jointfit(1), run as written
# in the page, with their results against independent truth: the
# regressions computed here by hand from the pelvic markers, the true
# centre and axis of the generator, the nominal flexion of fblgen.
. "$(dirname "$0")/lib.sh"
GEN=$BP_SRC/tests/cli/data/hipknee.awk

# in_page CMD: CMD is one of jointfit(1)'s example lines; run: also run it.
in_page() {
	sed -n '/^\.Sh EXAMPLES/,/^\.Sh /p' "$BP_SRC/man/man1/jointfit.1" | sed -n 's/^\.Dl //p' |
		sed 's/\\e/\\/g' | grep -qxF -- "$1" || fail "'$1' is not an example of jointfit(1)"
	ok
}
run() {
	in_page "$1"
	bash -c "set -o pipefail; $1" || fail "example failed: $1"
	ok
}
# dist FILE A B: the largest distance between points A and B over the rows.
dist() {
	awk -F '\t' -v A="$2" -v B="$3" '/^#/ { next } !h { for (i = 1; i <= NF; i++) {
		if ($i == A ".x") a = i; if ($i == B ".x") b = i }; h = 1; if (!a || !b) exit 1; next }
		{ d = 0; for (k = 0; k < 3; k++) d += ($(a + k) - $(b + k)) ^ 2; d = sqrt(d); if (d > m) m = d }
		END { printf "%.9f\n", m }' "$1"
}

awk -v n=0 -f "$GEN" > static.tsv
awk -v n=300 -f "$GEN" > walk.tsv
awk -v n=500 -v noise=1 -v seed=3 -f "$GEN" > hipmotion.tsv
awk -v n=500 -f "$GEN" > trial.tsv

# 1. Harrington on the static, against the equations evaluated here: the
# pelvic frame (origin mid-ASIS, Z to RASI, X anterior in the plane of the
# PSIS mid-point) built by hand.
run 'jointfit --hip harrington static.tsv > static-hjc.tsv'
hand=$(awk -F '\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
	function v(n, k) { return $(c[n "." k]) }
	{ for (k = 1; k <= 3; k++) { ax = "xyz"; q = substr(ax, k, 1)
		o[k] = (v("LASI", q) + v("RASI", q)) / 2; z[k] = v("RASI", q) - v("LASI", q)
		s[k] = (v("LPSI", q) + v("RPSI", q)) / 2; a[k] = o[k] - s[k] }
	pw = sqrt(z[1]^2 + z[2]^2 + z[3]^2); pd = sqrt(a[1]^2 + a[2]^2 + a[3]^2)
	for (k = 1; k <= 3; k++) z[k] /= pw
	d = a[1]*z[1] + a[2]*z[2] + a[3]*z[3]; for (k = 1; k <= 3; k++) x[k] = a[k] - d * z[k]
	nx = sqrt(x[1]^2 + x[2]^2 + x[3]^2); for (k = 1; k <= 3; k++) x[k] /= nx
	y[1] = z[2]*x[3] - z[3]*x[2]; y[2] = z[3]*x[1] - z[1]*x[3]; y[3] = z[1]*x[2] - z[2]*x[1]
	lx = -0.24 * pd - 9.9; ly = -0.30 * pw - 10.9; lz = 0.33 * pw + 7.3
	for (k = 1; k <= 3; k++) printf "%.9f %.9f ", o[k] + lx*x[k] + ly*y[k] + lz*z[k], o[k] + lx*x[k] + ly*y[k] - lz*z[k]
	printf "\n"; exit }' static.tsv)
set -- $hand
for k in 1 2 3; do
	ax=$(echo xyz | cut -c$k)
	eval "r=\${$((2 * k - 1))} l=\${$((2 * k))}"
	assert_close "$(col static-hjc.tsv RHJC.$ax)" "$r" 1e-6 "RHJC.$ax by hand"
	assert_close "$(col static-hjc.tsv LHJC.$ax)" "$l" 1e-6 "LHJC.$ax by hand (mirrored)"
done
grep -qx '# landmarks: RHJC LHJC' static-hjc.tsv || fail "landmarks metadata"; ok
grep -qx '# segment.pelvis: RHJC LHJC' static-hjc.tsv || fail "segment.pelvis"; ok
grep -qx '# cluster.pelvis: LASI RASI LPSI RPSI' static-hjc.tsv || fail "cluster.pelvis"; ok
grep -q '^# jointfit.hip.right: harrington (Harrington et al. 2007), in the pelvic frame of LASI RASI LPSI RPSI' static-hjc.tsv || fail "method metadata"; ok
grep -q '^# jointfit.LHJC: left hip joint centre' static-hjc.tsv || fail "point metadata"; ok
printf 'Harrington, static: RHJC %s mm from the true centre (the generator'"'"'s is not the regression'"'"'s)\n' "$(jointfit --hip harrington static.tsv | dist - RHJC TRUEHJC)"

# 2. Carried by the pelvis's cluster into the walk: the regression of every
# frame of the walk itself (the pelvis is rigid).
run 'poseest --static static-hjc.tsv --segment pelvis walk.tsv > walk-hjc.tsv'
jointfit --hip harrington --rename RHJC=RH,LHJC=LH walk-hjc.tsv > both.tsv
assert_close "$(dist both.tsv RHJC RH)" 0 1e-6 "pelvis-carried = per-frame regression (right)"
assert_close "$(dist both.tsv LHJC LH)" 0 1e-6 "pelvis-carried = per-frame regression (left)"
grep -qx '# poseest.pelvis.method: svd' walk-hjc.tsv || fail "poseest pelvis metadata"; ok
grep -qx '# poseest.pelvis.cluster: LASI RASI LPSI RPSI' walk-hjc.tsv || fail "poseest's default pelvis cluster"; ok

# 3. Davis with the subject's measurements: row 0 against the equations
# (Davis et al. 1991 in the ISB frame), PW = 227 mm replacing the markers'.
run 'jointfit --hip davis --leg-length 884,886 --pelvic-width 227 --x-dis 65.3,65.6 walk.tsv > walk-davis.tsv'
hand=$(awk -F '\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
	function v(n, k) { return $(c[n "." k]) }
	{ for (k = 1; k <= 3; k++) { q = substr("xyz", k, 1)
		o[k] = (v("LASI", q) + v("RASI", q)) / 2; z[k] = v("RASI", q) - v("LASI", q)
		s[k] = (v("LPSI", q) + v("RPSI", q)) / 2; a[k] = o[k] - s[k] }
	nz = sqrt(z[1]^2 + z[2]^2 + z[3]^2); for (k = 1; k <= 3; k++) z[k] /= nz
	d = a[1]*z[1] + a[2]*z[2] + a[3]*z[3]; for (k = 1; k <= 3; k++) x[k] = a[k] - d * z[k]
	nx = sqrt(x[1]^2 + x[2]^2 + x[3]^2); for (k = 1; k <= 3; k++) x[k] /= nx
	y[1] = z[2]*x[3] - z[3]*x[2]; y[2] = z[3]*x[1] - z[1]*x[3]; y[3] = z[1]*x[2] - z[2]*x[1]
	pi = 3.14159265358979; th = 28.4 * pi / 180; be = 18 * pi / 180
	# left leg: LL 886, x_dis 65.6
	C = 0.115 * 886 - 15.3; dd = 65.6 + 7
	lx = C * cos(th) * sin(be) - dd * cos(be); ly = -C * cos(th) * cos(be) - dd * sin(be); lz = -(227 / 2 - C * sin(th))
	for (k = 1; k <= 3; k++) printf "%.9f ", o[k] + lx*x[k] + ly*y[k] + lz*z[k]
	printf "\n"; exit }' walk.tsv)
set -- $hand
assert_close "$(col walk-davis.tsv LHJC.x | head -n 1)" "$1" 1e-6 "Davis LHJC.x by hand"
assert_close "$(col walk-davis.tsv LHJC.y | head -n 1)" "$2" 1e-6 "Davis LHJC.y by hand"
assert_close "$(col walk-davis.tsv LHJC.z | head -n 1)" "$3" 1e-6 "Davis LHJC.z by hand"
grep -q '^# jointfit.hip.left: davis (Davis et al. 1991).*leg length 886.0 mm (given), marker radius 7 mm, x_dis 65.6 mm' walk-davis.tsv || fail "Davis metadata"; ok
# Leg length measured from points of the stream: the distance RASI-RANK of
# the static, for both sides (one pair given).
jointfit --hip harrington-ll --leg-points RASI,RANK static.tsv > ll.tsv
ll=$(paste <(col static.tsv RASI.x) <(col static.tsv RASI.y) <(col static.tsv RASI.z) <(col static.tsv RANK.x) <(col static.tsv RANK.y) <(col static.tsv RANK.z) | awk '{ printf "%.1f", sqrt(($1-$4)^2 + ($2-$5)^2 + ($3-$6)^2) }')
grep -q "^# jointfit.hip.right: harrington-ll .*leg length $ll mm (measured)" ll.tsv || fail "measured leg length $ll"; ok

# 4. Functional centres from a hip motion (40 deg in flexion and abduction,
# 1 mm noise), written into the static: within 1 mm of the true centre.
run 'jointfit --hip score --side right --thigh RTHI,RTHI2,RTH3,RKNE --trial hipmotion.tsv static.tsv > static-hjc.tsv'
e=$(dist static-hjc.tsv RHJC TRUEHJC)
assert_close "$e" 0 1 "SCoRE centre in the static (mm)"
printf 'SCoRE from hipmotion.tsv: %s mm from the true centre\n' "$e"
e=$(jointfit --hip sphere --side right --thigh RTHI,RTHI2,RTH3,RKNE --trial hipmotion.tsv static.tsv | dist - RHJC TRUEHJC)
assert_close "$e" 0 1 "sphere fit centre in the static (mm)"
printf 'sphere fit from hipmotion.tsv: %s mm from the true centre\n' "$e"
grep -q '^# jointfit.hip.right: score (Ehrig et al. 2006) of the thigh RTHI RTHI2 RTH3 RKNE in the pelvis LASI RASI LPSI RPSI, fitted on hipmotion.tsv: 500 of 500 frames; centre mismatch [0-9.]* mm RMS; range of motion 3[89].[0-9], 3[89].[0-9], [0-9.]* deg' static-hjc.tsv ||
	fail "functional metadata: $(grep '^# jointfit.hip' static-hjc.tsv)"; ok
# -v says the same on standard error.
jointfit -v --hip score --side right --thigh RTHI,RTHI2,RTH3,RKNE --trial hipmotion.tsv static.tsv 2>&1 >/dev/null |
	grep -q '^jointfit: right hip centre: score (Ehrig et al. 2006)' || fail "--verbose"; ok
# Too little motion: refused, saying what was measured.
awk -v n=500 -v hip=6 -v noise=1 -f "$GEN" > small.tsv
expect_err 1 "jointfit: small.tsv: the right hip centre by score: the thigh turns relative to the pelvis by " \
	jointfit --hip score --side right --thigh RTHI,RTHI2,RTH3,RKNE small.tsv
grep -q 'a centre needs at least 10.0 deg about two axes$' "$T/.err" || fail "refusal message: $(cat "$T/.err")"; ok
expect_err 1 "jointfit: small.tsv: the right hip centre by sphere: the thigh turns relative to the pelvis by " \
	jointfit --hip sphere --side right --thigh RTHI,RTHI2,RTH3,RKNE --trial small.tsv static.tsv
awk -v n=500 -v knee=6 -f "$GEN" > stiff.tsv
expect_err 1 "jointfit: stiff.tsv: the right knee axis by sara: the shank turns relative to the thigh by 6." \
	jointfit --hip harrington --side right --knee sara --thigh RTHI,RTHI2,RTH3,RKNE --shank RTIB,RSH2,RSH3,RANK stiff.tsv
grep -q 'an axis needs at least 10.0 deg$' "$T/.err" || fail "knee refusal message: $(cat "$T/.err")"; ok
# With the range limit lifted, 2 deg of hip motion and 1 mm of noise: the
# sphere fit is singular (refused), SCoRE far off and warned about.
awk -v n=500 -v hip=2 -v noise=1 -f "$GEN" > flat.tsv
expect_err 1 "jointfit: flat.tsv: the right hip centre by sphere: the motion of the thigh relative to the pelvis defines no centre" \
	jointfit --hip sphere --min-rom 0 --side right --thigh RTHI,RTHI2,RTH3,RKNE flat.tsv
expect_err 0 "jointfit: flat.tsv: warning: the right hip centre by score is " \
	jointfit --hip score --min-rom 0 --side right --thigh RTHI,RTHI2,RTH3,RKNE flat.tsv

# 5. The knee's axis from the same trial (noise-free: exact), and the
# knee angles: the flexion the generator imposed, less a constant (the
# femoral axis from the knee centre to the hip is 0.72 deg off the thigh's
# y, the generator's flexion axis).
run 'jointfit --hip score --side right --thigh RTHI,RTHI2,RTH3,RKNE --knee sara --shank RTIB,RSH2,RSH3,RANK --malleolus RANK,70 trial.tsv > trial-axes.tsv'
run 'gskin --femur RHJC,RLE,RME --tibia RMC,RLC,RMM,RANK trial-axes.tsv > knee.tsv'
assert_close "$(dist trial-axes.tsv RHJC TRUEHJC)" 0 1e-5 "SCoRE, noise-free: exact (the generator prints 1e-6 mm)"
axis=$(awk -F '\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
	function v(n, k) { return $(c[n "." substr("xyz", k, 1)]) }
	{ dc = 0; dot = 0; nu = 0; nv = 0
	  for (k = 1; k <= 3; k++) { m = (v("RLE", k) + v("RME", k)) / 2; dc += (m - v("TRUEKC", k))^2
		u = v("RLE", k) - v("RME", k); w = v("TRUEKL", k) - v("TRUEKC", k); dot += u * w; nu += u * u; nv += w * w
		m2 = (v("RLC", k) + v("RMC", k)) / 2; dc2 += 0; e2 = (m2 - v("TRUEKC", k))^2; d2 += e2 }
	  c0 = dot / sqrt(nu * nv); if (c0 > 1) c0 = 1; a = atan2(sqrt(1 - c0 * c0), c0)
	  if (sqrt(dc) > M) M = sqrt(dc); if (a > A) A = a; if (sqrt(d2) > M2) M2 = sqrt(d2); d2 = 0 }
	END { printf "%.9f %.9f %.9f\n", M, A * 180 / 3.14159265358979, M2 }' trial-axes.tsv)
set -- $axis
assert_close "$1" 0 1e-5 "knee centre carried by the thigh (mm)"
assert_close "$2" 0 1e-5 "knee axis direction (deg)"
assert_close "$3" 0 1e-5 "knee centre carried by the shank (mm)"
grep -q '^# jointfit.knee.right: sara (Ehrig et al. 2007) of the shank RTIB RSH2 RSH3 RANK in the thigh RTHI RTHI2 RTH3 RKNE, fitted on trial.tsv' trial-axes.tsv || fail "knee metadata"; ok
grep -qx '# landmarks: RHJC RLE RME RLC RMC RMM' trial-axes.tsv || fail "knee landmarks"; ok
fl=$(paste <(col knee.tsv frame) <(col knee.tsv flexion) | awk '{ kf = 30 * (1 - cos(2 * 3.14159265358979 * 2 * $1 / 500)); d = $2 - kf
	s += d; ss += d * d; n++ } END { m = s / n; printf "%.9f %.9f\n", m, sqrt(ss / n - m * m) }')
set -- $fl
assert_close "$1" 0 1 "flexion - imposed flexion: mean (deg)"
assert_close "$2" 0 1e-5 "flexion - imposed flexion: constant"
printf 'knee flexion from the functional axis: imposed + %s deg (sd %s)\n' "$1" "$2"
# The medial malleolus: 70 mm medial of RANK along the axis.
assert_close "$(dist trial-axes.tsv RMM RANK)" 70 1e-6 "RMM 70 mm from RANK"
# Fitted with 1 mm of noise (hipmotion.tsv: the same motion), carried by
# the noise-free markers: the axis within 1 deg, the hip centre within
# 1 mm, the knee centre within 3 mm (the foot of the hip centre on the
# axis: 0.25 deg of axis error moves it 1.7 mm along the axis, 400 mm
# from the hip).
jointfit --hip score --side right --thigh RTHI,RTHI2,RTH3,RKNE --knee sara --shank RTIB,RSH2,RSH3,RANK --trial hipmotion.tsv trial.tsv > noisy-axes.tsv
axis=$(awk -F '\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
	function v(n, k) { return $(c[n "." substr("xyz", k, 1)]) }
	{ dc = 0; dot = 0; nu = 0; nv = 0
	  for (k = 1; k <= 3; k++) { m = (v("RLE", k) + v("RME", k)) / 2; dc += (m - v("TRUEKC", k))^2
		u = v("RLE", k) - v("RME", k); w = v("TRUEKL", k) - v("TRUEKC", k); dot += u * w; nu += u * u; nv += w * w }
	  c0 = dot / sqrt(nu * nv); if (c0 > 1) c0 = 1; a = atan2(sqrt(1 - c0 * c0), c0)
	  if (sqrt(dc) > M) M = sqrt(dc); if (a > A) A = a }
	END { printf "%.6f %.6f\n", M, A * 180 / 3.14159265358979 }' noisy-axes.tsv)
set -- $axis
assert_close "$2" 0 1 "SARA under 1 mm noise: axis (deg)"
assert_close "$1" 0 3 "SARA under 1 mm noise: knee centre (mm)"
assert_close "$(dist noisy-axes.tsv RHJC TRUEHJC)" 0 1 "SCoRE under 1 mm noise (mm)"
printf 'under 1 mm noise: knee axis within %s deg, knee centre %s mm, hip centre %s mm\n' "$2" "$1" "$(dist noisy-axes.tsv RHJC TRUEHJC)"
# Left side: renamed, mirrored names; a regression of both sides.
jointfit --hip bell --rename RHJC=FH,LHJC=LFH static.tsv | grep -qx '# landmarks: FH LFH' || fail "--rename"; ok

# 6. fblgen's four-bar knee: the functional axis gives the nominal flexion
# shape exactly (r = 1) with a constant offset: the tibial frame from the
# axis points instead of the condyles.
run 'fblgen | jointfit --knee sara --knee-ref FH --thigh ATH1,ATH2,LTH3,PTH1 --shank ASH1,LSH1,LSH2,PSH1 | gskin --femur FH,RLE,RME --tibia RMC,RLC,MM,LM > functional.tsv'
fblgen | gskin > nominal.tsv
st=$(paste <(col functional.tsv flexion) <(col nominal.tsv flexion) | awk '{ d = $1 - $2; s += d; ss += d * d; n++ } END { m = s / n; printf "%.6f %.6f\n", m, sqrt(ss / n - m * m) }')
set -- $st
assert_close "$1" 0 3 "four-bar knee: flexion offset (deg)"
assert_close "$2" 0 0.3 "four-bar knee: flexion offset's SD (deg)"
printf 'four-bar knee: functional flexion = nominal %+.2f deg (SD %.3f)\n' "$1" "$2"
done_ok
