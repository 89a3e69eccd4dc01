#!/bin/bash
# gaitcycles against closed forms: streams whose flexion is a sine of
# time, cut at strikes given in their metadata.  Rows missing (resampled
# in time: the stretch NaN, or bridged by --max-gap within the spline's
# error bound), irregular times; implausible cycles (a missed strike, two
# strikes a microsecond apart, too few frames); each cycle's own events,
# and an output that grows as the input does (its size measured, not its
# time); cycle numbers unique within a trial across sides, as bptidy's
# keys; --points; the messages that list the events a table has; and
# what an outside tester tries (hostile labels, absurd options, cut and
# disordered input).
. "$(dirname "$0")/lib.sh"

# sine [AWK -v OPTIONS]: a kinematics stream at 100 Hz of n rows (300),
# flexion = 20 + 30 sin(2 pi t / 1.1) deg; right strikes at 0.2 + 1.1 k,
# right offs 0.682 s after them, left strikes at 0.75 + 1.1 k, within the
# rows; the rows d0 to d1 - 1 left out; each time moved by jit sin(7 i)
# s; rs: other right strikes ("0.2 1.3 ..."), extra: a metadata line.
sine() {
	awk "$@" 'BEGIN { pi = atan2(0, -1); if (n == "") n = 300; T = n / 100
		print "# bonepose kinematics 1"; print "# rate: 100"
		if (rs == "") for (t = 0.2; t <= T - 0.01; t += 1.1) rs = rs (rs == "" ? "" : " ") t
		for (t = 0.882; t <= T - 0.01; t += 1.1) ro = ro (ro == "" ? "" : " ") t
		for (t = 0.75; t <= T - 0.01; t += 1.1) ls = ls (ls == "" ? "" : " ") t
		print "# events.right.foot-strike: " rs; print "# events.right.foot-off: " ro
		print "# events.left.foot-strike: " ls; if (extra != "") print extra
		print "frame\ttime\tflexion"; m = 0
		for (i = 0; i < n; i++) { if (i >= d0 && i < d1) continue
			printf "%d\t%.9f\t%.9f\n", i, i / 100 + jit * sin(7 * i), 20 + 30 * sin(2 * pi * (i / 100 + jit * sin(7 * i)) / 1.1); m++ }
		print "# end " m }'
}
# err FILE [LO HI]: the largest |flexion - closed form| over the points of
# every cycle of FILE at times outside [LO, HI], the NaN points, and the
# NaN points outside (LO, HI).
err() {
	awk -F '\t' -v lo="${2:-1e9}" -v hi="${3:-1e9}" 'BEGIN { pi = atan2(0, -1) } /^#/ || $1 == "frame" { next }
		$4 == "NaN" { nan++; if (!($2 > lo && $2 < hi)) out++; next }
		$2 >= lo && $2 <= hi { next }
		{ d = $4 - (20 + 30 * sin(2 * pi * $2 / 1.1)); if (d < 0) d = -d; if (d > m) m = d }
		END { printf "%.3g %d %d\n", m, nan, out }' "$1"
}
# cycle FILE N: table N (from 1) of the stream.
cycle() {
	awk -v n="$2" '/^# bonepose/ { t++ } t == n' "$1"
}

# --- resampled in time: rows missing --------------------------------------
# Rows 60 to 89 (0.6 to 0.89 s) missing in the first right cycle (0.2 to
# 1.3 s).  Resampled by row index, 83 of its 101 points were more than
# 1 deg off the closed form at their percent of the cycle, 21 deg at
# 48 %; in time, every point is at its percent's time, the points
# strictly between the rows that bound the stretch (0.59 and 0.9 s) are
# NaN, and every other point is the closed form: within 1e-5 deg more
# than 5 frames from the stretch, within 0.01 deg next to it (the
# spline's natural ends).
sine -v d0=60 -v d1=90 > drop.tsv
gaitcycles drop.tsv > dc.tsv 2> err.txt
cycle dc.tsv 1 > dc1.tsv
set -- $(err dc1.tsv 0.54 0.95)
assert_close "$1" 0 1e-5 "rows missing: the points away from the stretch"
assert_eq "$2 $3" "28 0" "rows missing: NaN exactly within (0.59, 0.9) s"
set -- $(err dc1.tsv 0.59 0.9)
assert_close "$1" 0 1e-2 "rows missing: the points next to the stretch"
assert_eq "$(head -n 1 err.txt)" "gaitcycles: drop.tsv:6: warning: trial 0, cycle 0 (right, 0.2 to 1.3 s): 28 of 101 values NaN: rows missing from 0.59 to 0.9 s (30 frames: --max-gap 30 bridges them)" "rows missing: the warning"
assert_eq "$(col dc1.tsv time | awk 'NR == 37 || NR == 101')" "$(printf '0.596\n1.3')" "rows missing: the points at equal times"
assert_close "$(col dc1.tsv time | awk '{ d = $1 - (0.2 + 0.011 * (NR - 1)); if (d < 0) d = -d; if (d > m) m = d } END { print m + 0 }')" 0 1e-9 "rows missing: every point at its percent's time"
# The second right cycle has all its rows: all of it the closed form.
set -- $(err <(cycle dc.tsv 2))
assert_eq "$2" 0 "the next cycle: no NaN"
assert_close "$1" 0 1e-5 "the next cycle"
# Ten rows missing, bridged by --max-gap 10: every point, within the
# error bound of the cubic spline across a step h = 0.11 s,
# (5/384) h^4 max|f''''| = (5/384) h^4 30 (2 pi / 1.1)^4 deg.
sine -v d0=60 -v d1=70 | gaitcycles -q -g 10 > b.tsv
bound=$(awk 'BEGIN { pi = atan2(0, -1); h = 0.11; printf "%.6f", 5 / 384 * h ^ 4 * 30 * (2 * pi / 1.1) ^ 4 }')
set -- $(err <(cycle b.tsv 1))
assert_eq "$2" 0 "bridged: no NaN"
assert_close "$1" 0 "$bound" "bridged: within the spline's bound $bound deg"
printf 'ten rows missing, bridged: largest error %s deg (bound %s)\n' "$1" "$bound"
# One row missing: one frame, in the singular.
sine -v d0=60 -v d1=61 | gaitcycles 2>&1 > /dev/null | head -n 1 > w.txt
assert_eq "$(cat w.txt)" "gaitcycles: <stdin>:6: warning: trial 0, cycle 0 (right, 0.2 to 1.3 s): 2 of 101 values NaN: rows missing from 0.59 to 0.61 s (1 frame: --max-gap 1 bridges it)" "one row missing"
# --max-gap 9 does not bridge ten.
sine -v d0=60 -v d1=70 | gaitcycles -q -g 9 > b9.tsv
set -- $(err <(cycle b9.tsv 1) 0.59 0.7)
assert_eq "$2 $3" "10 0" "--max-gap 9: ten rows missing stay a gap"
# Irregular times (each row up to 3 ms off its frame, no row missing):
# the points are the closed form to 1e-5 deg (by row index, 1.5e-4 deg
# off, and at uneven times).
sine -v jit=0.003 | gaitcycles -q > j.tsv
set -- $(err j.tsv)
assert_eq "$2" 0 "irregular times: no NaN"
assert_close "$1" 0 1e-5 "irregular times"

# --- implausible cycles ---------------------------------------------------
# A missed strike (3.5 s): a 2.2 s cycle among 1.1 s ones, warned of and
# named, and marked in its table; the median is over both sides' cycles
# (right 1.1, 1.1, 2.2 s, left 1.1 s x 3).
sine -v n=500 -v rs='0.2 1.3 2.4 4.6' > miss.tsv
gaitcycles miss.tsv > mc.tsv 2> err.txt
assert_eq "$(head -n 1 err.txt)" "gaitcycles: miss.tsv:6: warning: trial 0, cycle 4 (right, 2.4 to 4.6 s) lasts 2.2 s, 100 % more than the median of the trial's 6 cycles (1.1 s): a foot strike missed?" "missed strike: the warning"
assert_eq "$(grep -c '^# cycle.warning: ' mc.tsv)" 1 "missed strike: one cycle marked"
cycle mc.tsv 3 | grep -q '^# cycle.warning: lasts 2.2 s, 100 % more than the median of the trial.s 6 cycles (1.1 s)$' || fail "missed strike: the cycle's mark"; ok
assert_eq "$(grep -c '^# end 101$' mc.tsv)" 3 "missed strike: the cycle kept"
gaitcycles --tolerance 150 miss.tsv 2>&1 > /dev/null | grep -q warning && fail "--tolerance 150: no warning"; ok
# Two strikes a microsecond apart: a cycle of 1e-4 frames, left out (it
# would be 101 copies of one row); --min-frames 0 keeps it, with the
# duration warning.
sine -v rs='0.2 1.3 1.300001 2.4' > dup.tsv
gaitcycles dup.tsv > d.tsv 2> err.txt
assert_eq "$(head -n 1 err.txt)" "gaitcycles: dup.tsv:6: warning: trial 0, cycle 2 (right, 1.3 to 1.300001 s) spans 0 frames, fewer than the 100 intervals of its 101 points: left out (--min-frames accepts shorter cycles)" "close strikes: the warning"
assert_eq "$(sed -n 2p err.txt)" "gaitcycles: dup.tsv: table 0: 2 right cycles of 3, 1 left out (4 events.right.foot-strike within the table, 0 outside)" "close strikes: the summary"
assert_eq "$(grep '^# cycle: ' d.tsv | tr '\n' ' ')" "# cycle: 0 # cycle: 3 " "close strikes: the cycles kept"
gaitcycles --min-frames 0 dup.tsv 2> err.txt | grep -c '^# end 101$' > n.txt
assert_eq "$(cat n.txt)" 3 "--min-frames 0: the short cycle kept"
grep -q "cycle 2 (right, 1.3 to 1.300001 s) lasts 1e-06 s, 100 % less than the median of the trial's 5 cycles (1.1 s): a foot strike too many?" err.txt || fail "--min-frames 0: the duration warning"; ok
# The rule is frames (the duration at the table's rate) against the
# points' intervals: a 0.6 s cycle (60 frames) is refused at 101 points,
# kept at 51.
sine -v n=150 -v rs='0.2 0.8' > short.tsv
expect_err 1 "gaitcycles: short.tsv:6: warning: trial 0, cycle 0 (right, 0.2 to 0.8 s) spans 60 frames, fewer than the 100 intervals of its 101 points: left out" gaitcycles short.tsv
assert_eq "$(sed -n 2p "$T/.err")" "gaitcycles: short.tsv:6: no right cycle written: its one cycle is too short (fewer than 100 frames)" "every cycle refused: an error"
gaitcycles -q -n 51 short.tsv > s51.tsv
assert_eq "$(col s51.tsv percent | tr '\n' ' ' | cut -d' ' -f1-3,50-51)" "0 2 4 98 100" "--points 51: percent"
assert_eq "$(col s51.tsv frame | tail -n 1)" 50 "--points 51: frame"
assert_eq "$(col s51.tsv time | tail -n 1)" 0.8 "--points 51: the last point at the strike"
set -- $(err s51.tsv)
assert_close "$1" 0 1e-4 "--points 51: the closed form"
grep -q '^# rate: 83.3333333$' s51.tsv || fail "--points 51: the cycle table's rate (50 intervals in 0.6 s)"; ok
grep -q '^# gaitcycles.cut: .*resampled in time to 51 points' s51.tsv || fail "--points 51: the cut"; ok

# --- each cycle carries its own events ------------------------------------
# The first right cycle (0.2 to 1.3 s): its two strikes and the events
# between them on the trial's time axis, the others in percent; the
# trial's other events and gaitevents' per-event comparison not repeated.
sine -v extra='# gaitevents.compare.right.foot-strike: -1 -2 -3' > k.tsv
gaitcycles -q k.tsv > kc.tsv
cycle kc.tsv 1 > kc1.tsv
assert_eq "$(grep '^# events\.' kc1.tsv | tr '\n' '|')" "# events.left.foot-strike: 0.75|# events.right.foot-off: 0.882|# events.right.foot-strike: 0.2 1.3|" "the cycle's own events"
assert_eq "$(grep '^# cycle.events\.' kc1.tsv | tr '\n' '|')" "# cycle.events.left.foot-strike: 50|# cycle.events.right.foot-off: 62|" "the cycle's events in percent"
grep -q 'gaitevents.compare' kc.tsv && fail "the comparison repeated"; ok
grep -q '^# rate: 90.9090909$' kc1.tsv || fail "the cycle table's own rate"; ok
# The output grows as the input: at 10 and at 160 cycles (4 and 64 kB of
# event lines), the metadata per cycle and the output's size over the
# input's are the same within 5 % (what grows is the digits of the
# times).  Repeating the trial's events in every cycle made the metadata
# per cycle 5.4 times as large at 160 cycles, and the output 1.8 times
# the input.
for c in 10 160; do
	sine -v n=$((110 * c + 30)) > in$c.tsv
	gaitcycles -q in$c.tsv > big$c.tsv
	assert_eq "$(grep -c '^# end 101$' big$c.tsv)" $c "$c cycles"
	eval "meta$c=\$(( \$(grep '^#' big$c.tsv | wc -c) / c ))"
	eval "ratio$c=\$(awk -v o=\$(wc -c < big$c.tsv) -v i=\$(wc -c < in$c.tsv) 'BEGIN { print o / i }')"
done
printf 'metadata per cycle: %s bytes at 10 cycles, %s at 160; output / input: %s and %s\n' $meta10 $meta160 $ratio10 $ratio160
assert_close "$(awk -v a=$meta10 -v b=$meta160 'BEGIN { print b / a }')" 1 0.05 "metadata per cycle constant"
assert_close "$(awk -v a=$ratio10 -v b=$ratio160 'BEGIN { print b / a }')" 1 0.05 "output linear in the input"

# --- cycle numbers unique within a trial ----------------------------------
# Right cycles start at 0.2, 1.3 s, left at 0.75, 1.85 s: numbered 0, 2
# and 1, 3, so the tidy table of both sides has one (trial, cycle) per
# cycle; a second trial numbers its own from 0.
{ sine; sine | sed '1a # trial: 1'; } > two.tsv
gaitcycles -s right two.tsv > r.tsv 2> err.txt
gaitcycles -q -s left two.tsv > l.tsv
assert_eq "$(grep '^# cycle: ' r.tsv | tr '\n' ' ')" "# cycle: 0 # cycle: 2 # cycle: 0 # cycle: 2 " "right cycle numbers"
assert_eq "$(grep '^# cycle: ' l.tsv | tr '\n' ' ')" "# cycle: 1 # cycle: 3 # cycle: 1 # cycle: 3 " "left cycle numbers"
cat r.tsv l.tsv | bptidy -m cycle.side > tidy.tsv
assert_eq "$(awk -F '\t' '/^#/ { next } !h { h = 1; next } { k[$1 " " $2 " " $3]++ } END { for (x in k) { n++; if (k[x] != 101) b++ } print n, b + 0 }' tidy.tsv)" "8 0" "tidy table: 8 cycles, one key each"
cat r.tsv l.tsv | bptidy > tidy2.tsv
assert_eq "$(awk -F '\t' '/^#/ { next } !h { h = 1; next } { k[$1 " " $2]++ } END { for (x in k) if (k[x] != 101) b++; print b + 0 }' tidy2.tsv)" 0 "tidy table without the side: no key twice"
assert_eq "$(head -n 1 err.txt)" "gaitcycles: two.tsv: table 0: 2 right cycles (3 events.right.foot-strike within the table, 0 outside)" "summary"
sine -v n=200 | gaitcycles -s left 2>&1 > /dev/null | grep -qx 'gaitcycles: <stdin>: table 0: 1 left cycle (2 events.left.foot-strike within the table, 0 outside)' ||
	fail "summary: one cycle"; ok

# --- messages that list the events present --------------------------------
# A table whose events carry vendor labels (no side), as an export
# without contexts gives: the message says what the table has.
sine | sed 's/^# events.right.foot-strike:/# events.general.rhs:/; s/^# events.left.foot-strike:/# events.general.lhs:/' > vend.tsv
expect_err 1 "gaitcycles: vend.tsv:6: no complete right gait cycle: 0 'events.right.foot-strike' events within the table's times (0 outside), and a cycle needs two; the table has: general.lhs (3), general.rhs (3), right.foot-off (2)" gaitcycles vend.tsv
printf '# bonepose kinematics 1\nframe\ttime\tflexion\n0\t0\t1\n1\t0.01\t2\n# end 2\n' > none.tsv
expect_err 1 "gaitcycles: none.tsv:2: no complete right gait cycle: 0 'events.right.foot-strike' events within the table's times (0 outside), and a cycle needs two; the table has: no events" gaitcycles none.tsv

# --- an outside tester ----------------------------------------------------
# A time that is NaN, or goes back: located at its row.
sine | awk -F '\t' -v OFS='\t' '$1 == 40 { $2 = "NaN" } { print }' > tnan.tsv
expect_err 1 "gaitcycles: tnan.tsv:47: the time is NaN: cycles are cut in time" gaitcycles tnan.tsv
sine | awk -F '\t' -v OFS='\t' '$1 == 40 { $2 = 0.385 } { print }' > tback.tsv
expect_err 1 "gaitcycles: tback.tsv:47: the time column does not increase: cycles are cut in time" gaitcycles tback.tsv
# Absurd options.
expect_err 2 "gaitcycles: --points 1 is out of range" gaitcycles -n 1 k.tsv
expect_err 2 "gaitcycles: --points 1002 is out of range" gaitcycles -n 1002 k.tsv
expect_err 2 "gaitcycles: invalid integer 'x' for --max-gap" gaitcycles -g x k.tsv
expect_err 2 "gaitcycles: --max-gap -1 is out of range" gaitcycles -g -1 k.tsv
expect_err 2 "gaitcycles: --tolerance -5 is out of range" gaitcycles --tolerance -5 k.tsv
expect_err 2 "gaitcycles: invalid number 'nan' for --tolerance" gaitcycles --tolerance nan k.tsv
expect_err 2 "gaitcycles: --min-frames -1 is out of range" gaitcycles --min-frames -1 k.tsv
# A label with blanks and capitals is the same kind (slugs), a label of
# shell syntax is only text, and a huge --max-gap bridges what it can.
sine | sed 's/^# events.right.foot-strike:/# events.right.Foot Strike:/' | gaitcycles -q | grep -c '^# end 101$' > n.txt
assert_eq "$(cat n.txt)" 2 "a C3D-style label"
sine | sed 's/^# events.right.foot-strike:/# events.right.$(touch x):/' > hostile.tsv
gaitcycles -q -e '$(touch x)' hostile.tsv | grep -c '^# end 101$' > n.txt
assert_eq "$(cat n.txt) $(ls x 2> /dev/null | wc -l)" "2 0" "a hostile label"
sine -v d0=60 -v d1=90 | gaitcycles -q -g 1000000 | grep -c NaN > n.txt || true
assert_eq "$(cat n.txt)" 0 "--max-gap 1000000"
# Events at the first and the last row's times, and beyond them.
sine -v rs='0 1.1 2.2 2.99 3.5' | gaitcycles 2>&1 > /dev/null -n 11 --min-frames 0 | tail -n 1 > s.txt
assert_eq "$(cat s.txt)" "gaitcycles: <stdin>: table 0: 3 right cycles (4 events.right.foot-strike within the table, 1 outside)" "events at the ends"
done_ok
