#!/bin/bash
# bpplot's normative bands: --mean-out writes a group's mean and SD as a
# 'normative' stream (checked against the same statistics computed here
# by awk from the tables), and --normative draws mean +- K SD of such a
# file behind each panel that has its column (the script's data block
# checked number by number), with its legend an inert string.
. "$(dirname "$0")/lib.sh"

fblgen --static > static.tsv
fblgen | addnoise -S 1 -n 6 | poseest -q -s static.tsv | gskin > kin6.tsv
bpplot -m -y flexion,abduction --mean-out norm.tsv kin6.tsv
assert_eq "$(head -n 1 norm.tsv)" "# bonepose normative 1" "kind"
assert_eq "$(grep '^# normative.n:' norm.tsv)" "# normative.n: 6" "n"
assert_eq "$(grep -v '^#' norm.tsv | head -n 1)" "$(printf 'time\tflexion.mean\tflexion.sd\tabduction.mean\tabduction.sd')" "columns"
# Row 40 (time 0.39): mean and SD (n - 1) of the six trials by awk.
awk -F '\t' '/^# bonepose/ { t++; h = 0; next } /^#/ { next }
	!h { for (i = 1; i <= NF; i++) if ($i == "flexion") c = i; h = 1; r = 0; next }
	{ r++; if (r == 40) { x[t] = $c; n++ } }
	END { for (k in x) s += x[k]; m = s / n; for (k in x) q += (x[k] - m) ^ 2;
	      printf "%.6f %.6f\n", m, sqrt(q / (n - 1)) }' kin6.tsv > want.txt
read wm ws < want.txt
got=$(grep -v '^#' norm.tsv | sed -n 41p)
assert_close "$(echo "$got" | cut -f 2)" "$wm" 1e-6 "the mean at row 40"
assert_close "$(echo "$got" | cut -f 3)" "$ws" 1e-6 "the SD at row 40"
assert_close "$(echo "$got" | cut -f 1)" 0.39 1e-9 "the abscissa at row 40"

# --normative: the band is mean +- K SD, drawn first, titled by the file
# and its n; a column the file lacks (internal) has none, with a warning.
fblgen | gskin | bpplot -N norm.tsv --sd 2 -y flexion,internal -o fig.png --script fig.gp 2> warn.txt
grep -q "norm.tsv:6: warning: no 'internal.mean' and 'internal.sd': no normative band for 'internal'" warn.txt || fail "the missing band warned"; ok
awk '/^\$N << EOD/ { on = 1; next } on && /^EOD/ { exit } on { r++; if (r == 40) print }' fig.gp > band.txt
assert_close "$(cut -f 2 band.txt)" "$(awk -v m="$wm" -v s="$ws" 'BEGIN { printf "%.9f", m - 2 * s }')" 1e-6 "the band's low edge"
assert_close "$(cut -f 3 band.txt)" "$(awk -v m="$wm" -v s="$ws" 'BEGIN { printf "%.9f", m + 2 * s }')" 1e-6 "the band's high edge"
assert_eq "$(cut -f 4 band.txt)" NaN "no band for internal"
grep -q "^plot \$N using 1:2:3 with filledcurves .* title 'norm.tsv (n = 6)', " fig.gp || fail "the band first, with its legend"; ok
assert_eq "$(grep -c '^plot \$N' fig.gp)" 1 "one band: flexion's"
# A hostile file name reaches gnuplot as an inert string.
cp norm.tsv 'n`touch${IFS}pwned`'\''.tsv'
fblgen | gskin | bpplot -q -N 'n`touch${IFS}pwned`'\''.tsv' -y flexion -o fig.png --script fig2.gp
grep -qF "title 'n\`touch\${IFS}pwned\`'.\"'\".'.tsv (n = 6)'" fig2.gp || fail "hostile name quoted: $(grep '^plot' fig2.gp)"; ok
if command -v gnuplot > /dev/null; then
	fblgen | gskin | bpplot -q -N 'n`touch${IFS}pwned`'\''.tsv' -y flexion -o fig.png
	[ -s fig.png ] || fail "the figure"; ok
	[ ! -e pwned ] || fail "a file name ran as a command"; ok
	# Without a figure: --mean-out alone.
	rm -f norm2.tsv
	bpplot -m -y flexion --mean-out norm2.tsv kin6.tsv
	assert_eq "$(grep -vc '^#' norm2.tsv)" 111 "--mean-out without --output"
fi

# Refused.
expect_err 2 "bpplot: --mean-out writes the mean of --mean: give -m" bpplot --mean-out x.tsv -y flexion kin6.tsv
expect_err 2 "bpplot: --mean-out: one group, one FILE" bpplot -m --mean-out x.tsv -y flexion kin6.tsv kin6.tsv
expect_err 1 "bpplot: " bpplot -m --mean-out kin6.tsv -y flexion kin6.tsv
grep -q 'kin6.tsv' "$T/.err" || fail "--mean-out onto its input: named"; ok
cmp -s kin6.tsv <(fblgen | addnoise -S 1 -n 6 | poseest -q -s static.tsv | gskin) || fail "--mean-out onto its input: the input clobbered"; ok
expect_err 1 "bpplot: norm.tsv:" bpplot -N norm.tsv -x frame -y flexion -o fig.png kin6.tsv
done_ok
