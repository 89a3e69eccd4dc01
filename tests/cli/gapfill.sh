#!/bin/bash
# gapfill end to end: a 10-frame gap of a smooth walking-like trajectory
# restored by the spline within 0.1 mm, and of real walking markers
# (tests/data/walk.c3d) within the figures of gapfill(1); the rigid fill
# exact on a rigid cluster; gaps longer than --max-gap, and gaps at the
# ends (every method), left NaN; the metadata and the summary count them;
# landmarks only when asked; --max-gap in seconds; the same bytes from a
# pipe as from a file.
. "$(dirname "$0")/lib.sh"

# A 3 s trial at 100 Hz: M, a smooth walking-like marker (harmonics of a
# 1 Hz cycle up to 80 mm on a 1.3 m/s progression; the spline's error
# bound on a 10-frame gap is 0.09 mm), and C1-C4, a rigid cluster turned
# about two axes and carried along; FH a landmark.
gen() {
	awk -v n="${1:-300}" 'BEGIN { pi = atan2(0, -1)
	print "# bonepose markers 1"; print "# rate: 100"; print "# landmarks: FH"
	print "# cluster.thigh: C1 C2 C3 C4"
	split("60 0 0 0 70 0 0 0 80 -50 -40 30", L, " ")
	printf "frame\ttime\tM.x\tM.y\tM.z"
	for (k = 1; k <= 4; k++) printf "\tC%d.x\tC%d.y\tC%d.z", k, k, k
	printf "\tFH.x\tFH.y\tFH.z\n"
	for (i = 0; i < n; i++) { t = i / 100
		x = 1300 * t + 80 * sin(2 * pi * t) + 3 * sin(4 * pi * t + 0.6)
		y = 950 + 20 * sin(2 * pi * t + 0.3 + pi / 2) + 4 * sin(4 * pi * t + 1 + pi / 2)
		z = 100 + 30 * sin(2 * pi * t + 0.2)
		printf "%d\t%.2f\t%.9f\t%.9f\t%.9f", i, t, x, y, z
		a = 0.4 * sin(2 * pi * t); b = 0.2 * cos(2 * pi * 0.7 * t)
		for (k = 0; k < 4; k++) { px = L[3 * k + 1]; py = L[3 * k + 2]; pz = L[3 * k + 3]
			# about z by a, then about x by b, then carried
			qx = cos(a) * px - sin(a) * py; qy = sin(a) * px + cos(a) * py; qz = pz
			rx = qx; ry = cos(b) * qy - sin(b) * qz; rz = sin(b) * qy + cos(b) * qz
			printf "\t%.9f\t%.9f\t%.9f", rx + 1300 * t, ry + 500, rz + 100 }
		printf "\t%.9f\t%.9f\t%.9f\n", x, y + 100, z; }
	print "# end " n }'
}
gen > trial.tsv

# cut FILE POINT FROM TO: POINT missing in frames FROM..TO.
cut_gap() {
	awk -F '\t' -v OFS='\t' -v p="$2" -v a="$3" -v b="$4" '/^#/ { print; next }
		!h { for (i = 1; i <= NF; i++) if ($i == p ".x") c = i; h = 1; print; next }
		$1 >= a && $1 <= b { $c = "NaN"; $(c + 1) = "NaN"; $(c + 2) = "NaN" } { print }' "$1"
}
# err FILE1 FILE2 POINT: the largest distance between POINT's positions.
err() {
	paste <(col "$1" "$3.x") <(col "$1" "$3.y") <(col "$1" "$3.z") \
	      <(col "$2" "$3.x") <(col "$2" "$3.y") <(col "$2" "$3.z") |
	awk '{ if ($4 == "NaN") { print "nan"; bad = 1; exit }
		d = sqrt(($1 - $4) ^ 2 + ($2 - $5) ^ 2 + ($3 - $6) ^ 2); if (d > m) m = d }
		END { if (!bad) printf "%.6g\n", m }'
}

# 1. Spline within 0.1 mm on 10-frame gaps at several phases; linear
# worse by far.
worst=0 worstl=0
for a in 40 77 113 150 188 230; do
	cut_gap trial.tsv M $a $((a + 9)) > cut.tsv
	gapfill -q -p M cut.tsv > s.tsv
	gapfill -q -p M -m linear cut.tsv > l.tsv
	e=$(err trial.tsv s.tsv M) el=$(err trial.tsv l.tsv M)
	worst=$(awk -v a=$worst -v b=$e 'BEGIN { print (b > a ? b : a) }')
	worstl=$(awk -v a=$worstl -v b=$el 'BEGIN { print (b > a ? b : a) }')
done
printf 'smooth trajectory, 10-frame gaps: spline %s mm, linear %s mm\n' "$worst" "$worstl"
assert_close "$worst" 0 0.1 "spline on a smooth trajectory"
awk -v l=$worstl 'BEGIN { exit !(l > 1 && l < 8) }' || fail "linear error $worstl"; ok
# Every other column and every frame outside the gap passes unchanged.
assert_eq "$(maxabsdiff trial.tsv s.tsv C1.x C4.z FH.y time frame)" 0 "other columns"
assert_eq "$(grep -vc "^#" s.tsv)" "$(grep -vc "^#" trial.tsv)" "as many rows"

# 2. A walking marker of the shipped trial (gapfill(1), ACCURACY): RASI
# within 0.25 mm (measured 0.18), a heel within 2.5 mm (1.4).
W=$BP_SRC/tests/data/walk.c3d
[ -f "$W" ] || fail "$W is missing"
c3dtobp --axes Y,Z,X -p 'LASI,RASI,LPSI,RPSI,RHEE' "$W" > walk.tsv
for mt in RASI:0.25 RHEE:2.5; do
	m=${mt%:*} tol=${mt#*:}
	awk -F '\t' -v OFS='\t' -v m=$m '/^#/ { print; next } !h { for (i = 1; i <= NF; i++)
		if ($i == m ".x") c = i; h = 1; print; next }
		{ f = $1; if (f % 30 >= 10 && f % 30 < 20 && f > 5 && f < 210) { $c = "NaN"; $(c + 1) = "NaN"; $(c + 2) = "NaN" } print }' \
		walk.tsv > wcut.tsv
	gapfill -p $m wcut.tsv > wf.tsv 2> err.txt
	grep -q "^# gapfill.gaps: 7 found, 7 filled (spline 7, linear 0), 0 left" wf.tsv || fail "$m: 7 gaps"; ok
	e=$(err walk.tsv wf.tsv $m)
	printf 'walk.c3d %s, seven 10-frame gaps: spline %s mm\n' $m "$e"
	assert_close "$e" 0 "$tol" "walk.c3d $m spline"
done

# 3. The rigid fill is exact on a rigid cluster (to the printed 1e-9 mm,
# plus the generator's rounding), even across a 30-frame gap.
cut_gap trial.tsv C2 100 129 > cut.tsv
gapfill -m rigid -g 40 -c thigh -p C2 cut.tsv > r.tsv 2> err.txt
assert_close "$(err trial.tsv r.tsv C2)" 0 1e-7 "rigid fill on a rigid cluster"
grep -q '^# gapfill.gaps: 1 found, 1 filled (rigid 1, rigid in part 0, fallback 0), 0 left' r.tsv || fail "rigid metadata"; ok
grep -q '^# gapfill.method: rigid (context 10, fallback none)$' r.tsv || fail "rigid method"; ok
grep -q '^# gapfill.rigid-spread: 0.000 mm' r.tsv || fail "rigid spread"; ok
# The metadata's cluster lists are the default clusters.
gapfill -q -m rigid -g 40 -p C2 cut.tsv > o.tsv
assert_close "$(err trial.tsv o.tsv C2)" 0 1e-7 "rigid, clusters from the metadata"
# M belongs to no cluster: an error, or the fallback.
expect_err 1 "gapfill: cut.tsv:5: --method=rigid: point 'M' has no cluster" gapfill -m rigid -p M,C2 cut.tsv
cut_gap trial.tsv M 40 49 > cutm.tsv
gapfill -q -m rigid -f spline -p M cutm.tsv > o.tsv
assert_close "$(err trial.tsv o.tsv M)" 0 0.1 "fallback spline for a point of no cluster"

# 4. A gap longer than --max-gap stays NaN (all three coordinates); one
# of exactly --max-gap is filled.
cut_gap trial.tsv M 100 111 > long.tsv
gapfill -g 11 -p M long.tsv > o.tsv 2> err.txt
assert_eq "$(awk -F '\t' '!/^#/ && $1 >= 100 && $1 <= 111 { print $3 $4 $5 }' o.tsv | sort -u)" NaNNaNNaN "long gap left"
grep -q '^# gapfill.gaps: 1 found, 0 filled (spline 0, linear 0), 1 left (0 at the ends, 1 longer than 11 frames, 0 without donors)$' o.tsv || fail "long gap metadata"; ok
grep -q '^# gapfill.samples: 0 filled, 12 left missing$' o.tsv || fail "long gap samples"; ok
assert_eq "$(head -n 1 err.txt)" "gapfill: long.tsv: table 0: 1 points, 1 gaps: 0 filled (spline 0, linear 0), 1 left (0 at the ends, 1 longer than 11 frames, 0 without donors); 0 samples filled" "summary"
gapfill -q -g 12 -p M long.tsv > o.tsv
assert_close "$(err trial.tsv o.tsv M)" 0 0.5 "12-frame gap with --max-gap 12"
# A gap of one coordinate is a gap of the point: all three are filled.
awk -F '\t' -v OFS='\t' '!/^#/ && $1 == 60 { $4 = "NaN" } { print }' trial.tsv > one.tsv
gapfill -q -p M one.tsv > o.tsv
assert_close "$(err trial.tsv o.tsv M)" 0 0.01 "one coordinate missing"

# 5. Never extrapolated: gaps at the first and last frames stay NaN by
# every method, the rigid fill included.
cut_gap trial.tsv C2 0 4 > e1.tsv
cut_gap e1.tsv C2 295 299 > ends.tsv
for m in linear spline rigid; do
	gapfill -m $m -p C2 ends.tsv > o.tsv 2> err.txt
	assert_eq "$(awk -F '\t' '/^[0-9]/ && ($1 <= 4 || $1 >= 295) { print $9 }' o.tsv | sort -u)" NaN "$m: ends left"
	grep -q '^# gapfill.gaps: 2 found, 0 filled .*2 left (2 at the ends, 0 longer' o.tsv || fail "$m: end metadata"; ok
done
# A gap both longer than the limit and at the end counts as at the end.
cut_gap trial.tsv M 280 299 > o1.tsv
gapfill -q -p M o1.tsv | grep -q '^# gapfill.gaps: 1 found, 0 filled (spline 0, linear 0), 1 left (1 at the ends, 0 longer' || fail "long end gap"; ok

# 6. Landmarks are not filled unless asked; --max-gap in seconds.
cut_gap trial.tsv FH 50 54 > lm.tsv
gapfill -q lm.tsv > o.tsv
assert_eq "$(awk -F '\t' '!/^#/ && $1 == 52 { print $(NF) }' o.tsv)" NaN "landmark left by default"
grep -q '^# gapfill.points: M C1 C2 C3 C4$' o.tsv || fail "default points"; ok
gapfill -q -p FH lm.tsv | awk -F '\t' '!/^#/ && $1 == 52 { exit !($(NF) != "NaN") }' || fail "landmark filled when asked"; ok
cut_gap trial.tsv M 100 111 > long.tsv
gapfill -q -g 0.12s -p M long.tsv > o.tsv
grep -q '^# gapfill.max-gap: 12 frames (0.12 s at 100 Hz)$' o.tsv || fail "--max-gap in seconds"; ok
assert_close "$(err trial.tsv o.tsv M)" 0 0.5 "0.12 s = 12 frames"
grep -v '^# rate' long.tsv > norate.tsv
gapfill -q -g 0.12s -p M norate.tsv | grep -q '^# gapfill.max-gap: 12 frames (0.12 s at 100 Hz)$' || fail "rate from the time step"; ok

# 7. Two tables, from a pipe: the same rows as each alone.
cut_gap trial.tsv M 40 49 > a.tsv
{ cat a.tsv; cat long.tsv; } | gapfill -q -g 12 -p M > two.tsv
assert_eq "$(grep -c '^# end 300$' two.tsv)" 2 "two tables"
gapfill -q -g 12 -p M a.tsv | grep -v '^#' > one.out
awk '/^# bonepose/ { t++ } t == 1' two.tsv | grep -v '^#' | cmp -s - one.out || fail "pipe = file"; ok

# 8. Usage.
expect_err 2 "gapfill: --method: unknown 'cubic' (linear, spline or rigid)" gapfill -m cubic trial.tsv
expect_err 2 "gapfill: --fallback applies to --method=rigid only" gapfill -f spline trial.tsv
expect_err 2 "gapfill: --max-gap 0 is out of range" gapfill -g 0 trial.tsv
expect_err 1 "gapfill: trial.tsv:5: point 'NOPE' (from --points) is not in the stream" gapfill -p NOPE trial.tsv
done_ok
