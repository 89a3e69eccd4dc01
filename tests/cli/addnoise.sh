#!/bin/bash
# addnoise end to end: noise statistics, landmarks untouched, seeds,
# trials, options and bad input.
. "$(dirname "$0")/lib.sh"

# A stream of 20000 frames of two points at fixed positions; FH is a
# landmark and must stay exact.
awk 'BEGIN { print "# bonepose markers 1"; print "# landmarks: FH";
	print "frame\ttime\tA.x\tA.y\tA.z\tFH.x\tFH.y\tFH.z";
	for (i = 0; i < 20000; i++) printf "%d\t%g\t10\t-20\t30\t1\t2\t3\n", i, i / 100;
	print "# end 20000" }' > in.tsv

addnoise --seed 42 --sd 2 in.tsv > out.tsv
# Mean within 4 standard errors (2/sqrt(20000) = 0.014), SD within 2 %.
for c in A.x A.y A.z; do
	base=$(col in.tsv $c | head -n 1)
	stats=$(paste <(col out.tsv $c) | awk -v b="$base" '{ d = $1 - b; s += d; q += d * d; n++ }
		END { m = s / n; printf "%.6f %.6f\n", m, sqrt((q - n * m * m) / (n - 1)) }')
	set -- $stats
	assert_close "$1" 0 0.057 "$c noise mean"
	assert_close "$2" 2 0.04 "$c noise SD"
done
assert_eq "$(col out.tsv FH.x | sort -u)" "1" "landmark FH untouched"
assert_eq "$(col out.tsv frame | tail -n 1)" "19999" "frames pass through"
grep -q '^# addnoise.seed: 42$' out.tsv || fail "seed not recorded"; ok
grep -q '^# provenance: addnoise ' out.tsv || fail "no provenance line"; ok
grep -q '^# landmarks: FH$' out.tsv || fail "metadata not passed through"; ok

# Same seed, same bytes; another seed, other bytes; locale changes nothing.
addnoise --seed 42 --sd 2 < in.tsv | tail -n +2 > a.tsv
LC_ALL=de_DE.UTF-8 addnoise --seed 42 --sd 2 < in.tsv | tail -n +2 > b.tsv
cmp -s a.tsv b.tsv || fail "same seed gave different bytes"; ok
addnoise --seed 43 --sd 2 < in.tsv | tail -n +2 > c.tsv
cmp -s a.tsv c.tsv && fail "another seed gave the same bytes"; ok

# Trials: N tables, trial k equal to trial k computed alone.
head -n 13 in.tsv > small.tsv; echo '# end 10' >> small.tsv
addnoise -S 5 -n 3 small.tsv > t3.tsv
assert_eq "$(grep -c '^# bonepose markers 1' t3.tsv)" 3 "three tables"
assert_eq "$(grep '^# trial:' t3.tsv | tr '\n' ' ')" "# trial: 0 # trial: 1 # trial: 2 " "trial numbers"
addnoise -S 5 --first-trial 2 small.tsv | grep -v '^# provenance' > alone.tsv
awk '/^# bonepose/ { t++ } t == 3' t3.tsv | grep -v '^# provenance' > third.tsv
cmp -s alone.tsv third.tsv || fail "trial 2 differs when computed alone"; ok
# A multi-table input is processed table by table (trials kept).
addnoise -S 9 t3.tsv > t3b.tsv
assert_eq "$(grep -c '^# end 10$' t3b.tsv)" 3 "multi-table input"

# Point selection by name and glob.
addnoise -S 1 -p 'F*' small.tsv > sel.tsv
assert_eq "$(col sel.tsv A.x | sort -u)" "10" "A not selected"
[ "$(col sel.tsv FH.x | sort -u | wc -l)" -gt 1 ] || fail "FH selected by glob"; ok

# Bad input and bad options.
expect_err 2 "addnoise: invalid number 'x' for --sd" addnoise --sd x small.tsv
expect_err 2 "addnoise: --sd -1 is out of range" addnoise --sd -1 small.tsv
expect_err 2 "addnoise: invalid seed" addnoise --seed -3 small.tsv
expect_err 1 "addnoise: small.tsv:" addnoise -S 1 -p NOPE small.tsv
expect_err 1 "addnoise: nosuch.tsv: No such file" addnoise -S 1 nosuch.tsv
expect_err 1 "addnoise: t3.tsv:" addnoise -S 1 -n 2 t3.tsv
printf '# bonepose kinematics 1\nframe\n0\n# end 1\n' > kin.tsv
expect_err 1 "addnoise: kin.tsv:1: expected a 'markers' stream" addnoise -S 1 kin.tsv
need_full "addnoise -o /dev/full" && expect_err 1 "addnoise: write error" addnoise -S 1 -o "$FULL" small.tsv
head -n 8 small.tsv > cut.tsv
expect_err 1 "addnoise: cut.tsv:8: stream cut short" addnoise -S 1 cut.tsv
addnoise --help | grep -q '^Usage: addnoise' || fail "--help"; ok
addnoise --version | grep -q '^addnoise (bonepose) ' || fail "--version"; ok
done_ok
