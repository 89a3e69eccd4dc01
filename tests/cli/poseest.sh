#!/bin/bash
# poseest end to end on a synthetic rigid thigh (tests/cli/data/
# poseest-thigh.awk): exact landmarks from noise-free markers for every
# estimator, residual statistics under noise, missing and degenerate
# markers, metadata clusters, multi-table streams, the pose stream, and
# bad input.
. "$(dirname "$0")/lib.sh"
GEN=$BP_SRC/tests/cli/data/poseest-thigh.awk
awk -f "$GEN" > static.tsv
awk -v n=200 -f "$GEN" > move.tsv
LM="FH.x FH.y FH.z LE.x LE.y LE.z ME.x ME.y ME.z"
MK=$(for m in ATH1 ATH2 ATH3 ATH4 LTH1 LTH2 LTH3 LTH4 PTH1 PTH2 PTH3 PTH4 MC; do
	printf '%s.x %s.y %s.z ' $m $m $m; done)

# Noise-free: every estimator reproduces the true landmarks (the output is
# rounded to 1e-9 mm, so 1e-9 is the bound), other columns pass through.
for m in geometric svd pctu pcta; do
	poseest -m $m -s static.tsv move.tsv > out.$m.tsv 2> err.$m.txt
	assert_close "$(maxabsdiff move.tsv out.$m.tsv $LM)" 0 1e-9 "$m noise-free landmarks"
	assert_close "$(maxabsdiff move.tsv out.$m.tsv $MK frame time)" 0 6e-10 "$m pass-through"
	[ ! -s err.$m.txt ] || fail "$m: unexpected messages: $(cat err.$m.txt)"; ok
	grep -q "^# poseest.femur.method: $m\$" out.$m.tsv || fail "$m: no method metadata"; ok
done
grep -q '^# poseest.femur.cluster: ATH1 ATH2 LTH3 PTH1$' out.geometric.tsv || fail "geometric cluster metadata"; ok
grep -q '^# poseest.femur.cluster: ATH1 ATH2 ATH3 ATH4 LTH1 LTH2 LTH3 LTH4 PTH1 PTH2 PTH3 PTH4$' out.svd.tsv || fail "svd cluster metadata"; ok
grep -q '^# poseest.femur.landmarks: FH LE ME$' out.svd.tsv || fail "landmarks from segment metadata"; ok
# A second pass on another segment keeps the first's record: one per
# segment (a single '# poseest.method:' and so on lost the femur's when
# the tibia was estimated).
poseest -m pctu -s static.tsv move.tsv | poseest -s static.tsv -g tibia -c ATH1,ATH2,LTH3,PTH1 -l MC -p tpose.tsv > two.tsv
assert_eq "$(grep '^# poseest\.' two.tsv | tr '\n' '|')" "# poseest.femur.method: pctu|# poseest.femur.cluster: ATH1 ATH2 ATH3 ATH4 LTH1 LTH2 LTH3 LTH4 PTH1 PTH2 PTH3 PTH4|# poseest.femur.landmarks: FH LE ME|# poseest.femur.static: static.tsv|# poseest.tibia.method: svd|# poseest.tibia.cluster: ATH1 ATH2 LTH3 PTH1|# poseest.tibia.landmarks: MC|# poseest.tibia.static: static.tsv|" "two passes, two records"
grep -qx '# poseest.tibia.frame: technical frame of tibia (the static laboratory frame carried by the fit)' tpose.tsv || fail "the pose stream's frame"; ok
# A cluster too small says where it came from: the defaults tried, and
# the option.
awk -F '\t' -v OFS='\t' '/^#/ { print; next } !h { for (i = 1; i <= NF; i++) keep[i] = $i !~ /^(ATH|LTH|PTH)/; h = 1 }
	{ s = ""; for (i = 1; i <= NF; i++) if (keep[i]) s = s (s == "" ? "" : "\t") $i; print s }' move.tsv > nothigh.tsv
expect_err 1 "poseest: nothigh.tsv:$(grep -c '^#' move.tsv): the cluster has 0 markers, at least 3 are needed (from the default ATH*,LTH*,PTH* of segment femur, the metadata having no '# cluster.femur:'; give --cluster)" poseest -s static.tsv nothigh.tsv
expect_err 1 "poseest: nothigh.tsv:$(grep -c '^#' move.tsv): cluster marker 'ATH1' is not in the stream (from the default ATH1,ATH2,LTH3,PTH1 of --method=geometric, the metadata having no '# cluster.femur:'; give --cluster or --roles)" poseest -m geometric -s static.tsv nothigh.tsv
# Metadata cluster names, other roles, 4-marker SVD and PCTu: exact too.
poseest -c thigh4 -s static.tsv move.tsv > o.tsv
assert_close "$(maxabsdiff move.tsv o.tsv $LM)" 0 1e-9 "svd --cluster thigh4"
poseest -m pctu -c ATH1,ATH2,LTH3,PTH1 -s static.tsv move.tsv > o.tsv
assert_close "$(maxabsdiff move.tsv o.tsv $LM)" 0 1e-9 "pctu 4 markers"
poseest -m geometric -r ATH3,PTH2,LTH4,ATH1 -s static.tsv move.tsv > o.tsv
assert_close "$(maxabsdiff move.tsv o.tsv $LM)" 0 1e-9 "geometric, other roles"
poseest -m pcta --pcta-min 4 -c thigh4 -s static.tsv move.tsv > o.tsv
assert_close "$(maxabsdiff move.tsv o.tsv $LM)" 0 1e-9 "pcta 4 markers, --pcta-min 4"
# A landmark absent from the input stream is added; MC as a landmark of
# another segment is carried by the thigh's frame only when asked.
awk -F '\t' -v OFS='\t' '/^#/ { print; next } { NF = NF - 12; print }' move.tsv |
	sed 's/^# end/# end/' > nolm.tsv
poseest -l FH,LE -s static.tsv nolm.tsv > o.tsv
assert_close "$(maxabsdiff move.tsv o.tsv FH.x FH.y FH.z LE.x LE.y LE.z)" 0 1e-9 "landmarks appended"

# The pose stream: at frame 0 the thigh is turned by b = 0.15 sin(1) about
# the laboratory X axis (the generator's motion); SVD's technical frame is
# the static laboratory frame, so its R is that rotation.
poseest -s static.tsv -p pose.tsv move.tsv > /dev/null
grep -q '^# bonepose pose 1$' pose.tsv || fail "pose stream kind"; ok
b=$(awk 'BEGIN { printf "%.12f", 0.15 * sin(1) }')
assert_close "$(col pose.tsv femur.r22 | head -n 1)" "$(awk -v b=$b 'BEGIN { printf "%.12f", cos(b) }')" 1e-9 "pose r22"
assert_close "$(col pose.tsv femur.r32 | head -n 1)" "$(awk -v b=$b 'BEGIN { printf "%.12f", sin(b) }')" 1e-9 "pose r32"
# The static sits at T0 = (0, 500, 100): o = T0 - R T0.
assert_close "$(col pose.tsv femur.oz | head -n 1)" "$(awk -v b=$b 'BEGIN { printf "%.12f", 100 - (500 * sin(b) + 100 * cos(b)) }')" 1e-9 "pose origin"

# Noise of SD s on the 12 markers: the SVD residual obeys
# E[rms^2] = s^2 3 (n - 2) / n (6 parameters fitted out of 3n), and
# PCTu's eigenvalue diagnostics of the noise-free run are constant.
addnoise -q -S 11 -s 1 -p 'ATH*,LTH*,PTH*' move.tsv > noisy.tsv
poseest -R -s static.tsv noisy.tsv > o.tsv
ms=$(col o.tsv poseest.femur.rms | awk '{ s += $1 * $1; n++ } END { printf "%.6f", s / n }')
assert_close "$ms" 2.5 0.15 "svd mean squared residual (12 markers, 1 mm)"
assert_eq "$(col o.tsv poseest.femur.nused | sort -u)" 12 "markers used"
e12=$(maxabsdiff move.tsv o.tsv $LM)
poseest -c thigh4 -s static.tsv noisy.tsv > o4.tsv
e4=$(maxabsdiff move.tsv o4.tsv $LM)
awk -v a=$e12 -v b=$e4 'BEGIN { exit !(a < b) }' || fail "12 markers ($e12) not better than 4 ($e4)"; ok
poseest -m pctu -R -s static.tsv move.tsv > o.tsv
for e in eig1 eig2 eig3; do
	assert_close "$(col o.tsv poseest.femur.$e | sort -g | awk 'NR == 1 { a = $1 } { b = $1 } END { printf "%.12g", b - a }')" 0 1e-8 "constant $e, rigid cluster"
done
assert_close "$(col o.tsv poseest.femur.rms | sort -g | tail -n 1)" 0 1e-8 "pctu rms, rigid cluster"
# Weight 0 is the same as a missing marker.
poseest -w ATH1=0,PTH2=2.5 -s static.tsv noisy.tsv > w.tsv
awk -F '\t' -v OFS='\t' '/^#/ { print; next } !h { h = 1; print; next } { $3 = "NaN"; print }' noisy.tsv > nan1.tsv
poseest -w PTH2=2.5 -s static.tsv nan1.tsv > w2.tsv
assert_close "$(maxabsdiff w.tsv w2.tsv $LM)" 0 1e-9 "weight 0 = missing"

# Missing markers: frame 50 lacks ATH1 (SVD still exact); frame 100 keeps
# only two markers (NaN and a located warning); frame 101 is unaffected.
awk -F '\t' -v OFS='\t' '/^#/ { print; next } !h { h = 1; print; next }
	$1 == 50 { $3 = "NaN" } $1 == 100 { for (i = 3; i <= 32; i++) $i = "NaN" } { print }' move.tsv > miss.tsv
poseest -s static.tsv miss.tsv > o.tsv 2> err.txt
assert_close "$(maxabsdiff move.tsv o.tsv $LM | head -n 1)" 1e300 0 "NaN frame present"
line=$(grep -n '^100	' miss.tsv | cut -d: -f1)
assert_eq "$(head -n 1 err.txt)" "poseest: miss.tsv:$line: warning: frame 100: 2 usable markers, need 3" "missing-marker warning"
assert_eq "$(awk -F '\t' '!/^#/ && $1 == 100 { print $(NF - 11) }' o.tsv)" NaN "frame 100 is NaN"
for f in 50 99 101 199; do
	d=$(paste <(awk -F '\t' -v f=$f '!/^#/ && $1 == f' move.tsv | cut -f 39-47 | tr '\t' '\n') \
	          <(awk -F '\t' -v f=$f '!/^#/ && $1 == f' o.tsv | cut -f 39-47 | tr '\t' '\n') |
		awk '{ d = $1 - $2; if (d < 0) d = -d; if (d > m) m = d } END { printf "%.3g", m }')
	assert_close "$d" 0 1e-9 "frame $f after/around the gap"
done
# Geometric and PCT need every cluster marker: NaN + warning, exit 0.
poseest -m geometric -s static.tsv miss.tsv > o.tsv 2> err.txt
grep -q "warning: frame 50: marker 'ATH1' missing" err.txt || fail "geometric missing warning"; ok
poseest -m pctu -s static.tsv miss.tsv > o.tsv 2> err.txt
grep -q "warning: frame 50: marker 'ATH1' missing (PCT needs the whole cluster)" err.txt || fail "pct missing warning"; ok
assert_eq "$(grep -c 'of 200 frames could not be estimated' err.txt)" 1 "summary warning"

# Degenerate markers: all coincident, then collinear, in the movement: NaN
# frames with warnings, never a crash.
awk -F '\t' -v OFS='\t' '/^#/ { print; next } !h { h = 1; print; next }
	{ for (i = 3; i <= 38; i++) $i = (i % 3 == 0) ? 7 : (i % 3 == 1 ? 8 : 9); print }' move.tsv > same.tsv
for m in geometric svd pctu pcta; do
	poseest -m $m -s static.tsv same.tsv > o.tsv 2> err.txt
	assert_eq "$(awk -F '\t' '!/^#/ && $1 ~ /^[0-9]/ { print $(NF - 8) }' o.tsv | sort -u)" NaN "$m coincident: NaN"
	grep -q 'warning: frame 0: ' err.txt || fail "$m coincident: no warning"; ok
done
awk -F '\t' -v OFS='\t' '/^#/ { print; next } !h { h = 1; print; next }
	{ for (k = 0; k < 12; k++) { $(3 + 3 * k) = k; $(4 + 3 * k) = 2 * k; $(5 + 3 * k) = 3 * k }; print }' move.tsv > line.tsv
poseest -s static.tsv line.tsv > o.tsv 2> err.txt
grep -q 'warning: frame 3: the usable markers are (nearly) collinear' err.txt || fail "collinear warning"; ok
# ... and in the static: a clear fatal error.
awk -F '\t' -v OFS='\t' '/^#/ { print; next } !h { h = 1; print; next }
	{ for (k = 0; k < 12; k++) { $(3 + 3 * k) = k; $(4 + 3 * k) = 2 * k; $(5 + 3 * k) = 3 * k }; print }' static.tsv > sline.tsv
expect_err 1 "poseest: sline.tsv: the static cluster defines no svd frame" poseest -s sline.tsv move.tsv

# Bad input: a static without a landmark, an absent cluster marker or
# metadata cluster, PCTa on four markers, usage errors.
awk -F '\t' -v OFS='\t' '{ if (/^#/) { print; next } NF = 38; print }' static.tsv > nofh.tsv
expect_err 1 "poseest: nofh.tsv: landmark 'FH' missing from the static" poseest -s nofh.tsv move.tsv
expect_err 1 "poseest: move.tsv:6: cluster marker 'ATH9' is not in the stream" poseest -c ATH1,ATH9,LTH3 -s static.tsv move.tsv
expect_err 1 "poseest: move.tsv:6: cluster marker 'thigh8' is not in the stream" poseest -c thigh8 -s static.tsv move.tsv
expect_err 1 "poseest: move.tsv:6: --method=pcta needs at least 5 cluster markers, got 4" poseest -m pcta -c thigh4 -s static.tsv move.tsv
expect_err 1 "poseest: move.tsv:6: --method=geometric needs exactly 4 markers" poseest -m geometric -c thigh12 -s static.tsv move.tsv
expect_err 2 "poseest: --method: unknown 'kabsch' (geometric, svd, pctu or pcta)" poseest -m kabsch -s static.tsv move.tsv
expect_err 2 "poseest: --static=FILE is required" poseest move.tsv
expect_err 2 "poseest: --weights applies to --method=svd only" poseest -m pctu -w ATH1=2 -s static.tsv move.tsv
# One weight per name (the last of two was used); the options of one
# method are refused with another, where they would do nothing.
expect_err 2 "poseest: --weights names 'ATH1' twice" poseest -w ATH1=1,LTH1=2,ATH1=2 -s static.tsv move.tsv
expect_err 2 "poseest: --pcta-min applies to --method=pcta only" poseest -m svd --pcta-min 4 -s static.tsv move.tsv
expect_err 2 "poseest: --pcta-start applies to --method=pcta only" poseest -m pctu --pcta-start unit -s static.tsv move.tsv
expect_err 2 "poseest: --linalg applies to --method=svd, pctu and pcta" poseest -m geometric --linalg native -s static.tsv move.tsv
expect_err 2 "poseest: --weights: 'ATH1=-1' is not NAME=W" poseest -w ATH1=-1 -s static.tsv move.tsv
expect_err 1 "poseest: no-such.tsv: " poseest -s no-such.tsv move.tsv
expect_err 1 "poseest: move.tsv:6: no landmarks of segment 'shank'" poseest -g shank -s static.tsv move.tsv < /dev/null

# Multi-table stream (two trials): both estimated; the static is read once
# (from a pipe).  Same bytes twice, in any locale.
{ cat move.tsv; cat noisy.tsv; } > two.tsv
poseest -m pctu -s <(cat static.tsv) two.tsv > o2.tsv
assert_eq "$(grep -c '^# end 200$' o2.tsv)" 2 "two tables out"
awk '/^# bonepose/ { t++ } t == 1' o2.tsv > first.tsv
assert_close "$(maxabsdiff move.tsv first.tsv $LM)" 0 1e-9 "first table exact"
poseest -m pcta -s static.tsv noisy.tsv | tail -n +2 > a.tsv
LC_ALL=de_DE.UTF-8 poseest -m pcta -s static.tsv noisy.tsv | tail -n +2 > b.tsv
cmp -s a.tsv b.tsv || fail "pcta output not reproducible"; ok

# --linalg lapack (the reference dgesvd, dsyev) and the default Jacobi
# agree to the last printed digit; an unknown backend is a usage error.
for m in svd pctu; do
	poseest -m $m -s static.tsv noisy.tsv > n.tsv
	poseest -m $m --linalg lapack -s static.tsv noisy.tsv > l.tsv
	poseest -m $m --linalg=native -s static.tsv noisy.tsv > n2.tsv
	assert_close "$(maxabsdiff n.tsv l.tsv $LM)" 0 2e-9 "$m: --linalg lapack = native"
	cmp -s <(grep -v '^# provenance' n.tsv) <(grep -v '^# provenance' n2.tsv) || fail "--linalg=native is the default"; ok
done
expect_err 2 "poseest: --linalg: unknown 'gsl' (native or lapack)" poseest --linalg gsl -s static.tsv move.tsv

# --pcta-start previous: each frame's mass adjustment starts from the
# previous frame's masses.  Exact on the rigid movement (unit masses solve
# every frame); on the noisy one every frame converges, and the landmarks
# move by a fraction of the noise against the default start from unit masses.
poseest -m pcta --pcta-start previous -s static.tsv move.tsv > o.tsv
assert_close "$(maxabsdiff move.tsv o.tsv $LM)" 0 1e-9 "pcta --pcta-start previous, rigid"
poseest -m pcta -s static.tsv noisy.tsv > pu.tsv
poseest -m pcta --pcta-start=previous -s static.tsv noisy.tsv > pp.tsv 2> err.txt
[ ! -s err.txt ] || fail "--pcta-start previous: warnings: $(head -n 2 err.txt)"; ok
d=$(maxabsdiff pu.tsv pp.tsv $LM)
awk -v d="$d" 'BEGIN { exit !(d > 1e-6 && d < 3) }' || fail "--pcta-start previous vs unit: landmarks differ by $d mm"; ok
poseest -m pcta --pcta-start unit -s static.tsv noisy.tsv | grep -v '^# provenance' | cmp -s - <(grep -v '^# provenance' pu.tsv) || fail "--pcta-start unit is the default"; ok
expect_err 2 "poseest: --pcta-start: unknown 'last' (unit or previous)" poseest -m pcta --pcta-start last -s static.tsv move.tsv
poseest --help | grep -q -- '--linalg=NAME' || fail "--linalg in --help"; ok
done_ok
