#!/bin/bash
# errstats end to end: statistics against an independent awk computation,
# angle wrapping, NaN frames, frame matching, trials and intervals, the
# exact merge, the human table, realisations (the two-level intervals,
# --realisations, --each, ratios to a reference) and bad input.
. "$(dirname "$0")/lib.sh"

hdr='frame\ttime\tflexion\tabduction\tinternal\tanterior\tproximal\tmedial'
# Nominal: 200 frames of smooth curves.
awk -v h="$hdr" 'BEGIN { print "# bonepose kinematics 1"; printf h "\n";
	for (i = 0; i < 200; i++) printf "%d\t%.4f\t%.6f\t%.6f\t%.6f\t%.6f\t%.6f\t%.6f\n",
		i, i / 100, 30 + 30 * sin(i / 20), 2 * sin(i / 15), 5 + cos(i / 30),
		-3 + i / 50, 1, -2 * sin(i / 40);
	print "# end 200" }' > nom.tsv
# Estimates: three trials of nominal + deterministic "noise"; trial 1 has
# a NaN frame, frame 7 is missing, and an angle that wraps (+360).
for t in 0 1 2; do
	awk -v t=$t -v h="$hdr" 'BEGIN { srand(11 + t); print "# bonepose kinematics 1";
		print "# trial: " t; printf h "\n"; n = 0 }
		/^#/ || /^frame/ { next }
		{ if ($1 == 7) next;
		  printf "%d\t%s", $1, $2;
		  for (c = 3; c <= 8; c++) {
			v = $c + (rand() - 0.5) * (c + t);
			if (c == 5 && $1 == 100) v += 360;
			if (t == 1 && $1 == 50) v = "NaN";
			printf "\t%s", v }
		  printf "\n"; n++ }
		END { print "# end " n }' nom.tsv > est$t.tsv
done
cat est0.tsv est1.tsv est2.tsv > est.tsv

errstats -r nom.tsv -l test est.tsv > stats.tsv
grep -q '^# sd-divisor: n-1$' stats.tsv || fail "sd divisor not stated"; ok
assert_eq "$(col stats.tsv trial | tr '\n' ' ')" "0 1 2 NaN " "trial rows then pooled row"
assert_eq "$(col stats.tsv frames | tr '\n' ' ')" "199 198 199 596 " "frames used"
assert_eq "$(col stats.tsv skipped | tr '\n' ' ')" "1 2 1 4 " "frames skipped (frame 7 is missing from every estimate: issue 17)"

# Independent computation, trial by trial, with awk (two-pass SD).
comp="flexion abduction internal anterior proximal medial"
for t in 0 1 2; do
	k=3
	for c in $comp; do
		ref=$(awk -F '\t' -v k=$k -v wrap=$([ $k -le 5 ] && echo 1 || echo 0) '
			FNR == 1 { f++ } /^#/ || /^frame/ { next }
			f == 1 { nom[$1] = $k; next }
			{ skip = 0; for (j = 3; j <= 8; j++) if ($j == "NaN") skip = 1;
			  if (skip || !($1 in nom)) next;
			  d = $k - nom[$1];
			  if (wrap) { while (d >= 180) d -= 360; while (d < -180) d += 360 }
			  e[++n] = d; s += d; q += d * d; a = d < 0 ? -d : d; if (a > m) m = a; sa += a }
			END { mean = s / n; for (i = 1; i <= n; i++) v += (e[i] - mean) ^ 2;
			  printf "%.12f %.12f %.12f %.12f %.12f\n", mean, sqrt(v / (n - 1)), sqrt(q / n), m, sa / n }' nom.tsv est$t.tsv)
		set -- $ref
		row=$((t + 1))
		for s in mean sd rms maxabs mae; do
			got=$(col stats.tsv $c.$s | sed -n ${row}p)
			assert_close "$got" "$1" 1e-9 "trial $t $c.$s"
			shift
		done
		k=$((k + 1))
	done
done

# Pooled row: mean of trial means, mean of trial SDs, t interval.
for c in flexion medial; do
	set -- $(col stats.tsv $c.mean | head -n 3 | awk '{ x[NR] = $1; s += $1 }
		END { m = s / 3; for (i = 1; i <= 3; i++) v += (x[i] - m) ^ 2;
		h = 4.302652729911 * sqrt(v / 2) / sqrt(3); printf "%.12f %.12f %.12f\n", m, m - h, m + h }')
	assert_close "$(col stats.tsv $c.mean | tail -n 1)" "$1" 1e-9 "pooled $c.mean"
	assert_close "$(col stats.tsv $c.mean.lo | tail -n 1)" "$2" 1e-8 "pooled $c.mean.lo"
	assert_close "$(col stats.tsv $c.mean.hi | tail -n 1)" "$3" 1e-8 "pooled $c.mean.hi"
	m=$(col stats.tsv $c.sd | head -n 3 | awk '{ s += $1 } END { printf "%.12f", s / 3 }')
	assert_close "$(col stats.tsv $c.sd | tail -n 1)" "$m" 1e-9 "pooled $c.sd"
done
# The wrap: internal error at frame 100 is small, not 360.
assert_close "$(col stats.tsv internal.maxabs | head -n 1)" 2 2 "angle wrapped"

# Merge: stats of separate runs pool to exactly the one-run result.
errstats -r nom.tsv -l test est0.tsv > s0.tsv
cat est1.tsv est2.tsv | errstats -r nom.tsv -l test > s12.tsv
errstats --merge s0.tsv s12.tsv > merged.tsv
grep -v '^# provenance' stats.tsv | grep -v '^# trial' > a.tsv
grep -v '^# provenance' merged.tsv | grep -v '^# trial' > b.tsv
cmp -s a.tsv b.tsv || { diff a.tsv b.tsv | head >&2; fail "merge differs from one run"; }; ok
# Merging a merged file again changes nothing.
errstats --merge merged.tsv | grep -v '^# provenance' | grep -v '^# trial' > c.tsv
cmp -s b.tsv c.tsv || fail "merge is not idempotent"; ok

# Per-trial nominal tables are paired with the estimated ones.
cat nom.tsv nom.tsv nom.tsv > nom3.tsv
errstats -r nom3.tsv -l test est.tsv | grep -v '^# provenance' > d.tsv
grep -v '^# provenance' stats.tsv > e.tsv
cmp -s d.tsv e.tsv || fail "per-trial nominal tables"; ok

# Summary and the human table.
assert_eq "$(errstats -r nom.tsv -s est.tsv | grep -vc '^#')" 2 "summary: header + pooled row"
errstats -r nom.tsv -l 'SVD 12' -t est.tsv > table.txt
head -n 1 table.txt | grep -q 'flexion' || fail "table header"; ok
m=$(col stats.tsv flexion.mean | tail -n 1); s=$(col stats.tsv flexion.sd | tail -n 1)
want=$(awk -v m="$m" -v s="$s" 'BEGIN { printf "%.1f (%.1f)", m, s }')
grep -q "^SVD 12 .*$want" table.txt || fail "table cell '$want' not in: $(cat table.txt)"; ok

# Same input, same bytes.
errstats -r nom.tsv -l test est.tsv | cmp -s - stats.tsv && ok || fail "not reproducible"

# Realisations: six trials in three realisations ('# realisation:' as
# stagen writes it): trial rows carry their number, the pooled row's mean
# and interval come from the three realisation means (t with 2 degrees of
# freedom), not from the six trials; merging keeps that.
for t in 0 1 2 3 4 5; do
	awk -v t=$t -v r=$((t / 2)) 'BEGIN { srand(30 + t) }
		/^# bonepose/ { print; print "# trial: " t; print "# realisation: " r; next }
		/^#/ || /^frame/ { print; next }
		{ printf "%s\t%s", $1, $2; for (c = 3; c <= 8; c++) printf "\t%.6f", $c + 3 * r * r + (rand() - 0.5) * 2
		  printf "\n" }' nom.tsv
done > estr.tsv
errstats -r nom.tsv -l b/row estr.tsv > sr.tsv
assert_eq "$(col sr.tsv realisation | tr '\n' ' ')" "0 0 1 1 2 2 NaN " "trial rows: their realisations"
assert_eq "$(col sr.tsv realisations | tail -n 1)" 3 "pooled row: three realisations"
assert_eq "$(col stats.tsv realisations | tail -n 1)" 0 "trials without realisations: 0"
# two-level by awk: realisation means, their SD, the within SD, between
twolevel() { awk '{ r = int((NR - 1) / 2); s[r] += $1; x[NR] = $1 } END {
	for (r = 0; r < 3; r++) { m[r] = s[r] / 2; g += m[r] } g /= 3
	for (r = 0; r < 3; r++) v += (m[r] - g) ^ 2; v /= 2
	for (i = 1; i <= 6; i++) w += (x[i] - m[int((i - 1) / 2)]) ^ 2; w /= 3
	h = 4.302652729911 * sqrt(v / 3); b = v - w / 2
	printf "%.12f %.12f %.12f %.12f %.12f %.12f\n", g, g - h, g + h, sqrt(w), (b > 0 ? sqrt(b) : 0), m[1] }'; }
set -- $(col sr.tsv flexion.mean | head -n 6 | twolevel)
assert_close "$(col sr.tsv flexion.mean | tail -n 1)" "$1" 1e-9 "realisations: pooled mean"
assert_close "$(col sr.tsv flexion.mean.lo | tail -n 1)" "$2" 1e-8 "realisations: mean.lo from the realisation means"
assert_close "$(col sr.tsv flexion.mean.hi | tail -n 1)" "$3" 1e-8 "realisations: mean.hi from the realisation means"
errstats --merge sr.tsv | grep -v '^# provenance' | cmp -s - <(grep -v '^# provenance' sr.tsv) \
	|| fail "realisations: merge changes the stream"; ok
# --realisations: the same mean and interval, the SDs within and between,
# the median of three realisation means (the middle one: realisation 1's,
# whose offset 3 lies between 0 and 12).
errstats --realisations sr.tsv > rs.tsv
grep -q '^# bonepose realisations 1$' rs.tsv || fail "realisations: kind"; ok
rq() { awk -F '\t' -v q="$2" -v c="$3" -v l="${4:-b/row}" '/^#/ { next } !h { for (i = 1; i <= NF; i++) k[$i] = i; h = 1; next }
	$1 == l && $2 == q { print $k[c] }' "$1"; }
assert_eq "$(rq rs.tsv flexion.mean realisations):$(rq rs.tsv flexion.mean values)" 3:6 "realisations, values"
assert_close "$(rq rs.tsv flexion.mean mean)" "$1" 1e-9 "--realisations: mean"
assert_close "$(rq rs.tsv flexion.mean mean.lo)" "$2" 1e-8 "--realisations: mean.lo"
assert_close "$(rq rs.tsv flexion.mean sd.within)" "$4" 1e-8 "--realisations: sd.within"
assert_close "$(rq rs.tsv flexion.mean sd.between)" "$5" 1e-8 "--realisations: sd.between"
assert_close "$(rq rs.tsv flexion.mean p50)" "$6" 1e-9 "--realisations: median"
assert_eq "$(grep -vc '^#' rs.tsv)" 31 "six components x five statistics, and the header"
# --each: the realisations' values, which summarise again to the same
# mean and median (no within SD left: one row a realisation).
errstats --realisations --each sr.tsv > each.tsv
grep -q '^# bonepose values 1$' each.tsv || fail "--each: a values table"; ok
assert_eq "$(col each.tsv realisation | tr '\n' ' ')" "0 1 2 " "--each: one row a realisation"
assert_eq "$(col each.tsv trials | tr '\n' ' ')" "2 2 2 " "--each: trials"
assert_close "$(col each.tsv flexion.mean | sed -n 2p)" "$6" 1e-9 "--each: realisation 1's mean"
errstats --realisations each.tsv > rs2.tsv
assert_close "$(rq rs2.tsv flexion.mean mean)" "$1" 1e-9 "--each read back: mean"
assert_eq "$(rq rs2.tsv flexion.mean sd.within)" NaN "--each read back: no within SD"
# Ratios to a reference, paired on realisations (5 has no pair, 3 none),
# the share that beats it with its Wilson interval (closed forms), and a
# group's RMS.
printf '# bonepose values 1\nlabel\trealisation\tx.rms\ty.rms\n' > v.tsv
printf 'b/ref\t%s\t2\t2\n' 0 1 2 3 >> v.tsv
printf 'b/row\t0\t1\t1\nb/row\t1\t4\t4\nb/row\t2\t1\t1\nb/row\t5\t1\t7\n# end 8\n' >> v.tsv
errstats -R --reference ref --group g=x,y v.tsv > vr.tsv
assert_eq "$(rq vr.tsv x.rms pairs):$(rq vr.tsv x.rms ratio.p50)" 3:2 "pairs, median ratio (2, 0.5, 2)"
assert_close "$(rq vr.tsv x.rms ratio.mean)" 1.5 1e-12 "ratio mean"
assert_close "$(rq vr.tsv x.rms ratio.hi)" "$(awk 'BEGIN { printf "%.12f", 1.5 + 4.302652729911 * sqrt(0.75) / sqrt(3) }')" 1e-8 "ratio interval"
read -r lo hi < <(awk 'BEGIN { z = 1.959963985; n = 3; k = 2; p = k / n; c = (p + z * z / (2 * n)) / (1 + z * z / n)
	h = z * sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n); printf "%.12f %.12f\n", c - h, c + h }')
assert_close "$(rq vr.tsv x.rms beats)" 0.666666667 1e-9 "beats: two of three"
assert_close "$(rq vr.tsv x.rms beats.lo)" "$lo" 1e-8 "beats: Wilson's low bound"
assert_close "$(rq vr.tsv x.rms beats.hi)" "$hi" 1e-8 "beats: Wilson's high bound"
assert_close "$(rq vr.tsv x.rms pos.lo)" "$(awk 'BEGIN { z = 1.959963985; printf "%.12f", 4 / (4 + z * z) }')" 1e-8 "pos: 4 of 4, Wilson"
assert_close "$(rq vr.tsv g.rms p95)" 4.85 1e-9 "group g: RMS of x and y (1, 4, 1, 5), p95: 4 + 0.85 (5 - 4)"
assert_eq "$(rq vr.tsv x.rms pairs b/ref):$(rq vr.tsv x.rms beats b/ref)" 4:0 "the reference against itself"
expect_err 1 "errstats: --reference nosuch: no label's reference" errstats -R --reference nosuch v.tsv
expect_err 2 "errstats: --reference, --group and --each need --realisations" errstats --each sr.tsv
expect_err 2 "errstats: --realisations reads stats streams" errstats -R -r nom.tsv sr.tsv
expect_err 2 "errstats: --group 'g' is not NAME=C1,C2,..." errstats -R --group g v.tsv
expect_err 1 "errstats: v.tsv:2: required column 'z.rms' missing" errstats -R --group g=x,z v.tsv
sed 's/^# realisation: 1$/# realisation: 1.5/' estr.tsv > badr.tsv
expect_err 1 "errstats: badr.tsv:" errstats -r nom.tsv badr.tsv
grep -q "'# realisation: 1.5' is not a realisation number" "$T/.err" || fail "bad realisation named"; ok
cat est0.tsv estr.tsv | sed '0,/^# trial: 0$/s//# trial: 9/' > mixed.tsv
expect_err 1 "errstats: mixed.tsv:" errstats -r nom.tsv -l x mixed.tsv
grep -q "trials with realisation numbers and trials without" "$T/.err" || fail "mixed trials refused"; ok

# The example of errstats(1): two realisations of three trials, the PCT
# against the SVD, rotations pooled.
if command -v fblgen >/dev/null && command -v poseest >/dev/null; then
	fblgen --static > static.tsv
	fblgen | gskin > nominal.tsv
	fblgen | addnoise -S 1 -n 6 | stagen -S 2 -R 3 > sta.tsv
	for m in svd pctu; do
		poseest --static static.tsv --method $m sta.tsv | gskin \
			| errstats -r nominal.tsv -l "b/$m"
	done > two.tsv
	errstats --realisations --reference svd \
		--group rotation=flexion,abduction,internal two.tsv > ex.tsv
	assert_eq "$(rq ex.tsv rotation.rms realisations b/pctu):$(rq ex.tsv rotation.rms pairs b/pctu)" 2:2 \
		"example: two realisations, paired"
	awk -v r="$(rq ex.tsv rotation.rms ratio.p50 b/pctu)" 'BEGIN { exit !(r > 0 && r < 1) }' \
		|| fail "example: PCTu's rotations worse than SVD's"; ok
fi

# Bad input.
expect_err 2 "errstats: missing --nominal" errstats est.tsv
expect_err 2 "errstats: --merge and --nominal exclude" errstats -m -r nom.tsv s0.tsv
printf '# bonepose markers 1\nframe\ttime\tA.x\tA.y\tA.z\n0\t0\t1\t2\t3\n# end 1\n' > mk.tsv
expect_err 1 "errstats: nom.tsv:" errstats -r nom.tsv mk.tsv
printf '# bonepose kinematics 1\nframe\ttime\tflexion\n0\t0\t1\n# end 1\n' > short.tsv
expect_err 1 "errstats: short.tsv:2: required column 'abduction' missing" errstats -r nom.tsv short.tsv
awk '/^2\t/ { next } { print }' est0.tsv | sed 's/^# end 199/# end 198/' > gap.tsv
errstats -r nom.tsv gap.tsv > /dev/null || fail "gaps in frames are allowed"; ok
awk 'NR == 4 { s = $0; next } NR == 5 { print; print s; next } { print }' est0.tsv > unsorted.tsv
expect_err 1 "errstats: unsorted.tsv:5: frame numbers must ascend" errstats -r nom.tsv unsorted.tsv
expect_err 1 "errstats: est0.tsv:1: expected a 'stats' stream" errstats -m est0.tsv s0.tsv
done_ok
