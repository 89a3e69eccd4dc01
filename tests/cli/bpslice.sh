#!/bin/bash
# bpslice: the rows between times, frames and events (the bounds between
# rows taking the rows beyond them), one row, the mean of a window as a
# static; a gait cycle cut from a slice is the whole trial's cycle; a
# trial's own frame as the static of poseest gives the nominal
# kinematics back.
. "$(dirname "$0")/lib.sh"

awk 'BEGIN { OFS = "\t"; print "# bonepose markers 1"; print "# rate: 200"
	print "frame", "time", "RHEE.x", "RHEE.y", "RHEE.z"
	for (k = 0; k <= 400; k++) { t = k / 200; print k, t, 1000 * t + 50, k % 7, 100 }
	print "# end 401" }' > w.tsv
gaitevents -q -e right.foot-strike=0.1,1.2 -e right.foot-off=0.8 -e left.foot-off=0.25 w.tsv > ev.tsv
rows() { grep -v '^#' "$1" | tail -n +2 | wc -l; }
span() { col "$1" frame | sed -n '1p;$p' | tr '\n' ' '; }
bpslice -q --from 0.1 --to 0.2 ev.tsv > s.tsv
assert_eq "$(span s.tsv)" "20 40 " "times on rows"
bpslice -q --from 0.1025 --to 0.2025 ev.tsv > s.tsv
assert_eq "$(span s.tsv)" "20 41 " "times between rows: the rows beyond"
bpslice -q --from 20f --to 40f ev.tsv > s.tsv
assert_eq "$(span s.tsv)" "20 40 " "frames"
assert_eq "$(grep '^# end' s.tsv)" "# end 21" "frames: the end line"
bpslice -q --to 3f ev.tsv > s.tsv
assert_eq "$(span s.tsv)" "0 3 " "from the start"
bpslice -q --from 398f ev.tsv > s.tsv
assert_eq "$(span s.tsv)" "398 400 " "to the end"
# Between events: the events within the bounds stay, the others go.
bpslice -q --from right.foot-strike#1 --to right.foot-strike#2 ev.tsv > s.tsv
assert_eq "$(span s.tsv)" "20 240 " "between two foot strikes"
assert_eq "$(grep '^# events' s.tsv | tr '\n' '|')" "# events.left.foot-off: 0.25|# events.right.foot-off: 0.8|# events.right.foot-strike: 0.1 1.2|" "the events within"
grep -q '^# slice: rows 20 to 240 of the table (221), 0.1 to 1.2 s$' s.tsv || fail "the slice line"; ok
bpslice -q --from 'right.foot-strike#-1-0.05' ev.tsv > s.tsv
assert_eq "$(span s.tsv)" "230 400 " "the last strike, 50 ms before"
assert_eq "$(grep '^# events' s.tsv | tr '\n' '|')" "# events.right.foot-strike: 1.2|" "after the last strike"
bpslice -q --from right.foot-strike+0.01 ev.tsv > s.tsv
assert_eq "$(span s.tsv)" "22 400 " "#1 by default, an offset"
# (a kind with a dash and no offset was once read as an offset '-strike')
bpslice -q --from right.foot-strike ev.tsv > s.tsv
assert_eq "$(span s.tsv)" "20 400 " "#1 by default, no offset"
bpslice -q --from right.foot-strike-0.025 ev.tsv > s.tsv
assert_eq "$(span s.tsv)" "15 400 " "a negative offset"
# (a bound after the last row once took the last row)
expect_err 1 "bpslice: ev.tsv:" bpslice --from 3 ev.tsv
expect_err 1 "bpslice: ev.tsv:" bpslice --to -1 ev.tsv
# One row: the nearest.
bpslice -q --at 0.5026 ev.tsv > s.tsv
assert_eq "$(span s.tsv)" "101 101 " "--at a time"
bpslice -q --at 33f ev.tsv > s.tsv
assert_eq "$(col s.tsv RHEE.y)" 5 "--at a frame"
# The mean of a window: one row, every column the mean (by awk), the first
# frame, no events.
bpslice -q --from 10f --to 16f --mean ev.tsv > m.tsv
assert_eq "$(rows m.tsv)" 1 "--mean: one row"
assert_eq "$(col m.tsv frame)" 10 "--mean: the first frame"
assert_close "$(col m.tsv time)" 0.065 1e-9 "--mean: the mean time"
assert_close "$(col m.tsv RHEE.y)" "$(awk 'BEGIN { for (k = 10; k <= 16; k++) s += k % 7; printf "%.9f", s / 7 }')" 1e-9 "--mean: a column's mean"
assert_eq "$(grep -c '^# events' m.tsv)" 0 "--mean: no events"
# Missing values are left out of the mean.
awk -F '\t' -v OFS='\t' '!/^#/ && $1 == 12 { $4 = "NaN" } { print }' ev.tsv | bpslice -q --from 10f --to 16f -m > m2.tsv
assert_close "$(col m2.tsv RHEE.y)" "$(awk 'BEGIN { for (k = 10; k <= 16; k++) if (k != 12) { s += k % 7; n++ } printf "%.9f", s / n }')" 1e-9 "--mean: NaN left out"
# Several tables: each sliced.
cat ev.tsv ev.tsv | bpslice -q --from 1f --to 2f > two.tsv
assert_eq "$(grep -c '^# end 2$' two.tsv)" 2 "two tables"

# A gait cycle cut from a slice padded by 0.2 s is the trial's own cycle
# to print precision (the natural spline that resamples it reaches a few
# frames beyond the cycle: without padding its first points differ, by
# 0.005 mm at 1 % and below 1e-7 mm from 9 %).
fblgen --cycles 3 | gaitevents -q -F -e right.foot-strike=0,110,220,329 > trial.tsv
gaitcycles -q trial.tsv | grep -v '^#' | sed -n 103,204p > all.txt
gaitcycles -q <(bpslice -q --from 'right.foot-strike#2-0.2' --to 'right.foot-strike#3+0.2' trial.tsv) | grep -v '^#' > one.txt
assert_eq "$(wc -l < one.txt)" 102 "one cycle from the slice"
d=$(paste all.txt one.txt | awk -F '\t' 'NR > 1 { n = NF / 2; for (i = 1; i <= n; i++) { d = $i - $(i + n); if (d < 0) d = -d; if (d > m) m = d } } END { printf "%.3g", m }')
assert_close "$d" 0 2e-9 "the slice's cycle is the trial's second"
# A trial's frame as the static: noise-free markers give the nominal
# kinematics back (landmarks from the same trial).
bpslice -q --at 0f trial.tsv > st.tsv
poseest -q -s st.tsv trial.tsv | gskin > est.tsv
gskin trial.tsv > nom.tsv
assert_close "$(maxabsdiff est.tsv nom.tsv flexion abduction internal anterior proximal medial)" 0 1e-6 "static from the trial's frame 0"

# Refused.
expect_err 2 "bpslice: --at is one row: not with --from or --to" bpslice --at 1 --to 2 ev.tsv
expect_err 2 "bpslice: --from: 'x.y#0': #N counts events from 1" bpslice --from 'x.y#0' ev.tsv
expect_err 2 "bpslice: --from: 'soon' is not a time (s), a frame (120f), start, end or an event SIDE.KIND#N" bpslice --from soon ev.tsv
expect_err 2 "bpslice: --to: '1.5f': a frame is a whole number" bpslice --to 1.5f ev.tsv
expect_err 1 "bpslice: ev.tsv:" bpslice --from 'right.foot-strike#3' ev.tsv
grep -q 'the table has 2 events.right.foot-strike, not a 3rd; it has: left.foot-off (1), right.foot-off (1), right.foot-strike (2)' "$T/.err" || fail "the missing event: $(cat "$T/.err")"; ok
expect_err 1 "bpslice: ev.tsv:" bpslice --from 1.5 --to 0.5 ev.tsv
grep -q 'is after --to' "$T/.err" || fail "from after to"; ok
expect_err 1 "bpslice: ev.tsv:" bpslice --from 500f ev.tsv
grep -q 'no row from --from 500f' "$T/.err" || fail "an empty slice"; ok
printf '# bonepose stats 1\nlabel\ttime\nA\t1\n# end 1\n' > st2.tsv
expect_err 1 "bpslice: st2.tsv:2: column 'label' holds text" bpslice st2.tsv
expect_err 1 "bpslice: ev.tsv:" bpslice -o ev.tsv ev.tsv
head -c 3000 ev.tsv > cut.tsv
expect_err 1 "bpslice: cut.tsv:" bpslice cut.tsv
done_ok
