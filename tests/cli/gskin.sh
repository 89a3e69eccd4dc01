#!/bin/bash
# gskin end to end: constructed landmark trajectories with known angles and
# translations (pure, combined, non-orthogonal), the left knee, name
# mapping, fblgen | gskin with zero offsets and with Table 1, the pose
# stream, missing landmarks, an undefined floating axis and bad input.
. "$(dirname "$0")/lib.sh"

# Known knee kinematics (flexion abduction internal anterior proximal
# medial) -> landmark positions: femur at the laboratory origin turned by
# 20 deg about Z; tibia R = Rz(-f) Rx(-b) Ry(t) in the femur, origin
# -medial e1 + anterior e2 + proximal e3 (conventions.md).
cat > cases.txt <<'CASES'
0 0 0 0 0 0
35 0 0 0 0 0
0 6 0 0 0 0
0 0 -12 0 0 0
0 0 0 4 -45 2
60 10 -15 12 -40 4
20 25 10 6 -42 8
110 -20 30 -8 -35 -6
10 90 0 0 0 0
CASES
construct() {
	awk -v mirror="${1:-1}" 'function rz(a) { return } BEGIN {
	pi = atan2(0, -1); d = pi / 180
	print "# bonepose markers 1"; print "# landmarks: FH LE ME MC LC MM LM"
	print "# note: constructed"
	printf "frame\ttime"; n = split("FH LE ME MC LC MM LM", nm, " ")
	for (i = 1; i <= n; i++) printf "\t%s.x\t%s.y\t%s.z", nm[i], nm[i], nm[i]
	print ""
	split("0 440 0 0 0 47 0 0 -47 0 0 -40 0 0 40 6 -400 -35 -6 -410 35", L, " ")
	g = 20 * d; cg = cos(g); sg = sin(g)
	}
	{
	f = $1 * d; b = $2 * d; t = $3 * d
	# M = Rz(-f) Rx(-b) Ry(t), row-major
	cf = cos(f); sf = sin(f); cb = cos(b); sb = sin(b); ct = cos(t); st = sin(t)
	# A = Rz(-f), B = Rx(-b), C = Ry(t)
	A[1]=cf; A[2]=sf; A[3]=0; A[4]=-sf; A[5]=cf; A[6]=0; A[7]=0; A[8]=0; A[9]=1
	B[1]=1; B[2]=0; B[3]=0; B[4]=0; B[5]=cb; B[6]=sb; B[7]=0; B[8]=-sb; B[9]=cb
	C[1]=ct; C[2]=0; C[3]=st; C[4]=0; C[5]=1; C[6]=0; C[7]=-st; C[8]=0; C[9]=ct
	for (i = 0; i < 3; i++) for (j = 0; j < 3; j++) {
		s = 0; for (k = 0; k < 3; k++) s += A[3*i+k+1] * B[3*k+j+1]; AB[3*i+j+1] = s }
	for (i = 0; i < 3; i++) for (j = 0; j < 3; j++) {
		s = 0; for (k = 0; k < 3; k++) s += AB[3*i+k+1] * C[3*k+j+1]; M[3*i+j+1] = s }
	e3x = M[2]; e3y = M[5]; e3z = M[8]
	# e2 = unit(e3 x e1), e1 = (0, 0, 1)
	e2x = e3y; e2y = -e3x; e2z = 0; nn = sqrt(e2x^2 + e2y^2)
	if (nn > 0) { e2x /= nn; e2y /= nn }
	ox = $4 * e2x + $5 * e3x; oy = $4 * e2y + $5 * e3y; oz = -$6 + $5 * e3z
	printf "%d\t%d", NR - 1, NR - 1
	for (p = 0; p < 7; p++) {
		x = L[3*p+1]; y = L[3*p+2]; z = L[3*p+3]
		if (p >= 3) {
			X = M[1]*x + M[2]*y + M[3]*z + ox; Y = M[4]*x + M[5]*y + M[6]*z + oy
			Z = M[7]*x + M[8]*y + M[9]*z + oz; x = X; y = Y; z = Z }
		# the laboratory: the whole knee turned by 20 deg about Z
		X = cg * x - sg * y; Y = sg * x + cg * y
		printf "\t%.12f\t%.12f\t%.12f", X, Y, z * mirror
	}
	print ""
	} END { print "# end " NR }' cases.txt
}
construct > con.tsv
gskin con.tsv > conk.tsv 2> err.txt
i=0
while read -r f b t a p m; do
	i=$((i + 1))
	[ "$b" = 90 ] && continue
	row=$(grep -v '^#' conk.tsv | sed -n "$((i + 1))p")
	set -- $row
	assert_close "$3" "$f" 1e-6 "case $i flexion"
	assert_close "$4" "$b" 1e-6 "case $i abduction"
	assert_close "$5" "$t" 1e-6 "case $i internal"
	assert_close "$6" "$a" 1e-6 "case $i anterior"
	assert_close "$7" "$p" 1e-6 "case $i proximal"
	assert_close "$8" "$m" 1e-6 "case $i medial"
done < cases.txt
# The last case (abduction 90 deg): undefined floating axis, NaN, warning.
assert_eq "$(col conk.tsv flexion | tail -n 1)" NaN "undefined floating axis"
grep -q '^gskin: con.tsv:[0-9]*: warning: frame 8: the floating axis is undefined' err.txt ||
	fail "floating axis warning: $(cat err.txt)"; ok
grep -qxF '# note: constructed' conk.tsv || fail "metadata passed through"; ok
grep -q '^# provenance: gskin ' conk.tsv || fail "provenance"; ok
grep -q '^# bonepose kinematics 1$' conk.tsv || fail "kind"; ok
assert_eq "$(grep -v '^#' conk.tsv | head -n 1)" "$(printf 'frame\ttime\tflexion\tabduction\tinternal\tanterior\tproximal\tmedial')" "header"
# Non-orthogonal case (abduction 25 deg, translations 6 -42 8): projecting
# onto the axes would give medial = 8 - 42 sin 25 = -9.75, not 8.
assert_close "$(col conk.tsv medial | sed -n 7p)" 8 1e-6 "decomposition, not projection"

# The left knee: the mirror image, with --side left (or '# side: left').
construct -1 > left.tsv
gskin -q --side left left.tsv > leftk.tsv
assert_eq "$(maxabsdiff conk.tsv leftk.tsv flexion abduction internal anterior proximal medial | awk '{ print ($1 < 1e-6) }')" 1 "left = right mirrored"
sed 's/^# note: constructed$/# side: left/' left.tsv | gskin -q > leftk2.tsv
assert_eq "$(maxabsdiff leftk.tsv leftk2.tsv flexion internal medial)" 0 "side from metadata"

# Names mapped by option.
sed 's/\bFH\./HJC./g; s/\bMM\./MMAL./g' con.tsv > renamed.tsv
gskin -q --femur HJC,LE,ME --tibia MC,LC,MMAL,LM renamed.tsv > ren.tsv
assert_eq "$(maxabsdiff conk.tsv ren.tsv flexion abduction internal anterior proximal medial)" 0 "mapped names"
expect_err 1 "gskin: renamed.tsv:4: landmark 'FH' (FH.x, FH.y, FH.z) is not in the stream" gskin renamed.tsv

# A missing landmark in one frame: NaN and a located warning; the stream goes on.
awk -F '\t' -v OFS='\t' '!/^#/ && $1 == "2" { $6 = "NaN" } 1' con.tsv > hole.tsv
gskin hole.tsv > holek.tsv 2> err.txt
assert_eq "$(col holek.tsv anterior | sed -n 3p)" NaN "NaN frame"
assert_eq "$(col holek.tsv frame | wc -l)" 9 "stream goes on"
grep -q '^gskin: hole.tsv:7: warning: frame 2: landmark LE missing: NaN$' err.txt || fail "warning: $(cat err.txt)"; ok

# The pose stream: the femur origin is the epicondyles' midpoint, rotations orthonormal.
gskin -q --pose pose.tsv con.tsv > /dev/null
grep -q '^# bonepose pose 1$' pose.tsv || fail "pose kind"; ok
assert_eq "$(grep -v '^#' pose.tsv | head -n 1 | cut -f 1-5,26)" "$(printf 'frame\ttime\tfemur.ox\tfemur.oy\tfemur.oz\ttibia.r33')" "pose columns"
assert_close "$(paste <(col pose.tsv femur.ox) <(col con.tsv LE.x) <(col con.tsv ME.x) | sed -n 6p | awk '{ print $1 - ($2 + $3) / 2 }')" 0 1e-9 "femur origin"
paste <(col pose.tsv tibia.r12) <(col pose.tsv tibia.r22) <(col pose.tsv tibia.r32) | head -n 8 |
	awk '{ n = $1^2 + $2^2 + $3^2; if (n < 1 - 1e-8 || n > 1 + 1e-8) exit 1 }' || fail "tibia Y unit"; ok

# fblgen | gskin with alpha0 = theta0 = 0: a pure flexion equal to the
# pattern.  At 50 Hz with a 1 s cycle frame i is at 2 i % of the cycle, a
# node of the pattern (the 0 % and 100 % values are both their mean).
fblgen --alpha0 0 --theta0 0 --rate 50 --duration 1 | gskin > zero.tsv
for c in abduction internal medial; do
	m=$(col zero.tsv $c | awk '{ v = $1 < 0 ? -$1 : $1; if (v > m) m = v } END { printf "%.3g\n", m + 0 }')
	assert_close "$m" 0 1e-9 "zero offsets: $c"
done
expect=$(awk -F '\t' '!/^#/ && $1 != "cycle" && $1 < 100 { print ($1 == 0 ? 5.5 : $2) }' "$BP_SRC/data/gait-normative.tsv")
m=$(paste <(col zero.tsv flexion) <(echo "$expect") | awk '{ d = $1 - $2; if (d < 0) d = -d; if (d > m) m = d } END { printf "%.3g\n", m + 0 }')
assert_close "$m" 0 1e-6 "flexion equals the input pattern"

# Table 1: the upright internal rotation is theta0; roll-back with flexion.
fblgen --static | gskin > up.tsv
assert_close "$(col up.tsv internal)" 15 1e-9 "upright internal = theta0"
assert_close "$(col up.tsv abduction)" 0 1e-9 "upright abduction"
assert_close "$(col up.tsv flexion)" 0 1e-9 "upright flexion"
fblgen --static --theta0 -7 | gskin > up7.tsv
assert_close "$(col up7.tsv internal)" -7 1e-9 "upright internal = theta0 = -7"
fblgen | gskin > nominal.tsv
paste <(col nominal.tsv flexion) <(col nominal.tsv anterior) | sort -g |
	awk 'NR > 1 && $2 <= p { exit 1 } { p = $2 }' || fail "anterior not monotonic in flexion"; ok
# Abduction coupled to flexion by alpha0 (same sign, about sin(alpha0) per deg).
paste <(col nominal.tsv flexion) <(col nominal.tsv abduction) | sort -g |
	awk 'NR > 1 && $2 <= p { exit 1 } { p = $2 }' || fail "abduction not monotonic in flexion"; ok

# Bad input.
printf '# bonepose kinematics 1\nframe\n0\n# end 1\n' > kin.tsv
expect_err 1 "gskin: kin.tsv:1: expected a 'markers' stream" gskin kin.tsv
expect_err 2 "gskin: --side: unknown 'up' (right or left)" gskin --side up con.tsv
expect_err 2 "gskin: --femur needs three names" gskin --femur FH,LE con.tsv
expect_err 1 "gskin: nosuch.tsv: No such file" gskin nosuch.tsv
head -n 7 con.tsv > cut.tsv
expect_err 1 "gskin: cut.tsv:7: stream cut short" gskin cut.tsv
done_ok
