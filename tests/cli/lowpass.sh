#!/bin/bash
# lowpass end to end on sines (100 Hz, 10 s): the double pass's gain at
# the cutoff is 1/sqrt(2) to 1e-3 (1/2 uncorrected), a sine far below
# passes unchanged to 1e-3 of its amplitude, one far above is attenuated
# as |H(f)|^2 of filter.h says, zero phase (a pulse keeps its peak and
# its symmetry), NaN runs filtered one by one, other columns unchanged;
# the rate from the time column; the residual analysis on noisy markers.
. "$(dirname "$0")/lib.sh"

# Columns: at6 (6 Hz), slow (0.25 Hz), mid (0.5 Hz), fast (30 Hz), all of
# amplitude 10, pulse (a Gaussian at 5 s, SD 0.1 s), keep (passes).
awk 'BEGIN { pi = atan2(0, -1); print "# bonepose kinematics 1"; print "# rate: 100"
	print "frame\ttime\tat6\tslow\tmid\tfast\tpulse\tkeep"
	for (i = 0; i < 1000; i++) { t = i / 100
		printf "%d\t%.2f\t%.9f\t%.9f\t%.9f\t%.9f\t%.9f\t%d\n", i, t,
			10 * sin(2 * pi * 6 * t + 0.4), 10 * sin(2 * pi * 0.25 * t + 0.3),
			10 * sin(2 * pi * 0.5 * t + 1), 10 * sin(2 * pi * 30 * t),
			100 * exp(-((t - 5) / 0.1) ^ 2 / 2), i % 7 }
	print "# end 1000" }' > sine.tsv

# fit FILE COLUMN FREQ: amplitude and phase of the sine of FREQ in COLUMN
# over the middle 5 s (least squares on sin and cos: whole cycles).
fit() {
	col "$1" "$2" | awk -v f="$3" 'BEGIN { pi = atan2(0, -1) }
		NR > 250 && NR <= 750 { t = (NR - 1) / 100; s += $1 * sin(2 * pi * f * t); c += $1 * cos(2 * pi * f * t); n++ }
		END { printf "%.9f %.9f\n", 2 * sqrt(s * s + c * c) / n, atan2(c, s) }'
}
# The double pass of filter.h's design, |H(f)|^2 (corrected: C).
resp() { # F FC FS N CORRECTED
	awk -v f="$1" -v fc="$2" -v fs="$3" -v n="$4" -v cor="$5" 'BEGIN { pi = atan2(0, -1)
		C = cor ? (sqrt(2) - 1) ^ (1 / (2 * n)) : 1
		wc = sin(pi * fc / fs) / cos(pi * fc / fs) / C; w = sin(pi * f / fs) / cos(pi * f / fs)
		printf "%.9f\n", 1 / (1 + (w / wc) ^ (2 * n)) }'
}

lowpass -f 6 -c 'at6,slow,mid,fast,pulse' sine.tsv > f.tsv
set -- $(fit sine.tsv at6 6); a0=$1 p0=$2
set -- $(fit f.tsv at6 6); a1=$1 p1=$2
g=$(awk -v a=$a0 -v b=$a1 'BEGIN { printf "%.6f", b / a }')
printf 'gain at the cutoff (6 Hz, N = 2): %s (1/sqrt(2) = 0.707107)\n' "$g"
assert_close "$g" 0.70710678 1e-3 "gain at the cutoff"
assert_close "$p1" "$p0" 1e-6 "zero phase at the cutoff"
for n in 1 4 7; do
	lowpass -q -f 6 -n $n sine.tsv > fn.tsv
	set -- $(fit fn.tsv at6 6)
	assert_close "$(awk -v b=$1 -v a=$a0 'BEGIN { print b / a }')" 0.70710678 1e-3 "gain at the cutoff, order $n"
done
lowpass -f 6 -u sine.tsv > fu.tsv
set -- $(fit fu.tsv at6 6)
assert_close "$(awk -v b=$1 -v a=$a0 'BEGIN { print b / a }')" 0.5 1e-3 "uncorrected gain at the cutoff"
grep -q '^# lowpass.cutoff: 6 Hz (-6 dB of the double pass)$' fu.tsv || fail "uncorrected metadata"; ok
# Far below: unchanged to 1e-3 of the amplitude, ends included.
assert_close "$(maxabsdiff sine.tsv f.tsv slow)" 0 0.01 "0.25 Hz sine unchanged"
d=$(paste <(col sine.tsv mid) <(col f.tsv mid) | awk 'NR > 30 && NR <= 970 { d = $1 - $2; if (d < 0) d = -d; if (d > m) m = d } END { print m }')
assert_close "$d" 0 0.01 "0.5 Hz sine unchanged away from the ends"
# Far above: attenuated as designed (within 5 % of |H|^2 = 8.9e-4).
set -- $(fit f.tsv fast 30); af=$(awk -v a=$1 'BEGIN { print a / 10 }')
h=$(resp 30 6 100 2 1)
printf 'gain at 30 Hz: %s, |H|^2 %s\n' "$af" "$h"
assert_close "$af" "$h" "$(awk -v h=$h 'BEGIN { print 0.05 * h }')" "attenuation at 30 Hz"
assert_close "$(resp 6 6 100 2 1)" 0.70710678 1e-9 "the formula at fc"
# Zero phase: the pulse keeps its peak sample and its symmetry.
assert_eq "$(col f.tsv pulse | awk '{ if ($1 > m) { m = $1; k = NR - 1 } } END { print k }')" 500 "pulse peak"
assert_close "$(col f.tsv pulse | awk '{ v[NR - 1] = $1 } END { for (k = 1; k < 200; k++) { d = v[500 - k] - v[500 + k]; if (d < 0) d = -d; if (d > m) m = d } print m }')" 0 1e-6 "pulse symmetric"
# Other columns unchanged.
assert_eq "$(maxabsdiff sine.tsv f.tsv frame time keep)" 0 "frame, time, keep"

# NaN runs: a gap in the middle of a column; each run is filtered as a
# table of its own would be, the NaN stay.
awk -F '\t' -v OFS='\t' '/^[0-9]/ && $1 >= 400 && $1 < 420 { $5 = "NaN" } { print }' sine.tsv > gap.tsv
lowpass -q -f 6 -c mid gap.tsv > g.tsv
assert_eq "$(awk -F '\t' '/^[0-9]/ && $1 >= 400 && $1 < 420 { print $5 }' g.tsv | sort -u)" NaN "NaN stay"
{ grep '^#' sine.tsv | grep -v '^# end'; grep -v '^#' sine.tsv | head -n 401; echo '# end 400'; } > part1.tsv
lowpass -q -f 6 -c mid part1.tsv > p1.tsv
d=$(paste <(col g.tsv mid | head -n 400) <(col p1.tsv mid) | awk '{ d = $1 - $2; if (d < 0) d = -d; if (d > m) m = d } END { print m + 0 }')
assert_close "$d" 0 1e-9 "a run is filtered on its own"
grep -q '^# lowpass.runs: 2 filtered (0 with shorter padding)' g.tsv || fail "runs metadata"; ok
grep -q '^# lowpass.columns: 1 (mid)$' g.tsv || fail "columns metadata"; ok
grep -q '^# lowpass.pad: 42 samples$' f.tsv || fail "pad metadata"; ok
grep -q '^# lowpass.filter: Butterworth, order 2 each way, zero lag (forwards and backwards); each pass -3 dB at 7.43088 Hz' f.tsv || fail "filter metadata"; ok

# The rate: from the time column without '# rate:'; --rate overrides.
grep -v '^# rate' sine.tsv > norate.tsv
lowpass -q -f 6 norate.tsv | grep -q '^# lowpass.rate: 100 Hz$' || fail "rate from time"; ok
cut -f 1,3- sine.tsv > notime.tsv
lowpass -q -f 6 -r 200 notime.tsv | grep -q '^# lowpass.rate: 200 Hz$' || fail "--rate"; ok
# The time column, when there is one, must step by 1/rate whatever gave
# the rate: a wrong '# rate:' or --rate, or rows dropped, would be
# filtered at the wrong cutoff (12 Hz for 6 at 200 Hz under '# rate: 100'),
# so they are refused, at the rate's line or at the row.
expect_err 1 "lowpass: sine.tsv:3: --rate 200 Hz disagrees with the time column, whose median step is 0.01 s (100 Hz)" lowpass -f 6 -r 200 sine.tsv
sed 's/^# rate: 100$/# rate: 200/' sine.tsv > rate200.tsv
expect_err 1 "lowpass: rate200.tsv:2: '# rate: 200' disagrees with the time column, whose median step is 0.01 s (100 Hz)" lowpass -f 6 rate200.tsv
expect_err 1 "lowpass: rate200.tsv:2: '# rate: 200' disagrees" lowpass -R rate200.tsv
awk -F '\t' '/^[0-9]/ && $1 >= 400 && $1 < 420 { next } /^# end/ { print "# end 980"; next } { print }' sine.tsv > drop.tsv
expect_err 1 "lowpass: drop.tsv:404: time 4.2 s is 21 samples (at 100 Hz) after the previous row's, not 1: rows missing, or not sampled at a constant rate" lowpass -f 6 drop.tsv
awk -F '\t' -v OFS='\t' '/^[0-9]/ { $2 = sprintf("%.9f", $1 / 100.2) } { print }' sine.tsv > drift.tsv
expect_err 1 "lowpass: drift.tsv:130: time 1.25748503 s is 125.749 samples (at 100 Hz) after the first row's, not 126: the time column's rate is 100.2 Hz" lowpass -f 6 drift.tsv
# Times printed to 3 decimals at 120 Hz (a fifth of a sample) pass.
awk -F '\t' -v OFS='\t' '/^# rate/ { $0 = "# rate: 120" } /^[0-9]/ { $2 = sprintf("%.3f", $1 / 120) } { print }' sine.tsv > t120.tsv
lowpass -q -f 6 t120.tsv | grep -q '^# lowpass.rate: 120 Hz$' || fail "times to 3 decimals"; ok

# The cutoffs the design keeps accurate: 1e-6 to 0.4999 of the rate.  At
# the lowest a constant passes exactly (the former transposed direct form
# gave 99.99977799 for 100 there, and 104.685644614 at 1e-6 Hz, which it
# accepted).
expect_err 1 "lowpass: sine.tsv:3: --cutoff 50 Hz: above 49.99 Hz, the highest cutoff the filter keeps accurate at 100 Hz (0.4999 of the rate, below half of it)" lowpass -f 50 sine.tsv
expect_err 1 "lowpass: sine.tsv:3: --cutoff 9e-05 Hz: below 0.0001 Hz, the lowest cutoff the filter keeps accurate at 100 Hz (1e-06 of the rate)" lowpass -f 9e-5 sine.tsv
awk -F '\t' -v OFS='\t' '/^[0-9]/ { $3 = 100 } { print }' sine.tsv > const.tsv
lowpass -q -f 0.0001 -c at6 const.tsv > fconst.tsv
assert_eq "$(col fconst.tsv at6 | sort -u | awk '{ print $1 + 0 }')" 100 "a constant at the lowest cutoff"
lowpass -q -f 49.99 -c at6 const.tsv > fconst.tsv
assert_eq "$(col fconst.tsv at6 | sort -u | awk '{ print $1 + 0 }')" 100 "a constant at the highest cutoff"
# Samples near the largest double come out finite, the same as at 1 times
# 1e307 (they came out NaN without a word).
awk -F '\t' -v OFS='\t' '/^[0-9]/ { $3 = sprintf("%.17g", $3 * 1e307) } { print }' sine.tsv > huge.tsv
lowpass -q -f 6 -c at6 huge.tsv > fhuge.tsv
lowpass -q -f 6 -c at6 sine.tsv > fsmall.tsv
d=$(paste <(col fhuge.tsv at6) <(col fsmall.tsv at6) | awk '{ d = $1 / 1e307 - $2; if (d < 0) d = -d; if (d > m || $1 != $1 + 0) m = ($1 != $1 + 0) ? 1e300 : d } END { printf "%.3g\n", m }')
assert_close "$d" 0 1e-8 "samples of 1e308"
# Nothing to filter is said.
awk -F '\t' -v OFS='\t' '/^[0-9]/ { $5 = "NaN" } { print }' sine.tsv > allnan.tsv
lowpass -f 6 -c mid allnan.tsv > /dev/null 2> err.txt
assert_eq "$(cat err.txt)" "lowpass: allnan.tsv:3: warning: no finite sample in the 1 selected columns: nothing filtered" "all NaN"
awk -F '\t' -v OFS='\t' '/^[0-9]/ && $1 == 7 { $2 = 0.075 } { print }' norate.tsv > uneven.tsv
expect_err 1 "lowpass: uneven.tsv:2: no '# rate:' metadata, and the time column is not sampled at a constant rate: give --rate" lowpass -f 6 uneven.tsv
# A markers stream: every point coordinate by default; two tables.
fblgen --cycles 2 > m.tsv
{ cat m.tsv; cat m.tsv; } | lowpass -q -f 6 > m2.tsv
assert_eq "$(grep -c '^# end 220$' m2.tsv)" 2 "two tables"
n=$(grep -v '^#' m.tsv | head -n 1 | tr '\t' '\n' | grep -c '\.[xyz]$')
grep -q "^# lowpass.columns: $n (every point coordinate)$" m2.tsv || fail "markers default columns"; ok

# Residual analysis: markers with 1 mm of noise: the noise's RMS within
# 15 % of 1, a cutoff between 1 and 10 Hz, a pooled row.
fblgen --cycles 3 | addnoise -q -S 1 > noisy.tsv
lowpass -R -c 'ATH1.*,LTH3.x,LTH3.y' noisy.tsv > res.tsv
grep -q '^# bonepose stats 1$' res.tsv || fail "residual kind"; ok
assert_eq "$(grep -v '^#' res.tsv | head -n 1)" "$(printf 'trial\tlabel\tfc\tnoise\tslope\trfit\tsamples')" "residual header"
assert_eq "$(col res.tsv label | tr '\n' ' ')" "ATH1.x ATH1.y ATH1.z LTH3.x LTH3.y pooled " "residual rows"
col res.tsv noise | awk '{ if ($1 < 0.85 || $1 > 1.15) exit 1 }' || fail "noise estimates: $(col res.tsv noise | tr '\n' ' ')"; ok
col res.tsv fc | awk '{ if (!($1 > 1 && $1 < 10)) exit 1 }' || fail "suggested cutoffs: $(col res.tsv fc | tr '\n' ' ')"; ok
printf 'residual analysis, 1 mm noise: pooled fc %s Hz, noise %s mm\n' "$(col res.tsv fc | tail -n 1)" "$(col res.tsv noise | tail -n 1)"
# Noise-free data: no noise to find, NaN and a warning.
fblgen --cycles 3 | lowpass -R -c FH.y > r0.tsv 2> err.txt
grep -q 'warning: 1 of 1 columns have no suggested cutoff' err.txt || fail "noise-free warning: $(cat err.txt)"; ok
expect_err 2 "lowpass: --cutoff=HZ is required" lowpass sine.tsv
expect_err 2 "lowpass: --residual suggests a cutoff: give --cutoff or --residual, not both" lowpass -R -f 6 sine.tsv
expect_err 2 "lowpass: --order 11 is out of range" lowpass -f 6 -n 11 sine.tsv
expect_err 1 "lowpass: sine.tsv:3: column 'nope' (from --columns) is not in the stream" lowpass -f 6 -c nope sine.tsv
done_ok
