#!/bin/bash
# gaitevents and gaitcycles end to end: on a synthetic walk with known
# foot strikes and foot offs (off the frames), the events found within one
# frame, with and without noise (filtered first); events given in seconds
# or frames; cycles of exactly 101 points from strike to strike, their
# times and a linear column exact, their metadata; no complete cycle a
# clear error; c3dtobp's C3D events on a file written here and on the
# walking trial, compared with those found (differences in frames).
. "$(dirname "$0")/lib.sh"

# A 4 s walk at 100 Hz: the pelvis (LPSI, RPSI) at 1.2 m/s along X with a
# small sway; each foot's heel ahead of the pelvis by 300 cos(p) + 60
# sin(p)^3 mm (a maximum at p = 0, asymmetric), the toe by -300 cos(q) +
# 50 sin(q)^3 (a minimum at q = 0); stride 1.1 s.  Right strikes at
# 0.3137 + 1.1 k s, right offs 0.62 of a stride later, the left foot half
# a stride after the right.
gen() {
	awk -v n=400 -v sd="${1:-0}" -v seed="${2:-1}" 'function g() { return sqrt(-2 * log(1 - rand())) * cos(2 * atan2(0, -1) * rand()) }
	BEGIN { srand(seed); pi = atan2(0, -1); T = 1.1; hs = 0.3137
	print "# bonepose markers 1"; print "# rate: 100"
	printf "frame\ttime"; split("LPSI RPSI RHEE RTOE LHEE LTOE", P, " ")
	for (k = 1; k <= 6; k++) printf "\t%s.x\t%s.y\t%s.z", P[k], P[k], P[k]; printf "\n"
	for (i = 0; i < n; i++) { t = i / 100; px = 1200 * t + 15 * sin(2 * pi * t / T * 2)
		x[1] = px - 60; y[1] = 950; z[1] = -50; x[2] = px - 60; y[2] = 950; z[2] = 50
		for (s = 0; s < 2; s++) { o = s * T / 2
			p = 2 * pi * (t - hs - o) / T; q = 2 * pi * (t - hs - o - 0.62 * T) / T
			x[3 + 2 * s] = px + 300 * cos(p) + 60 * sin(p) ^ 3; y[3 + 2 * s] = 60; z[3 + 2 * s] = s ? -100 : 100
			x[4 + 2 * s] = px - 300 * cos(q) + 50 * sin(q) ^ 3 + 150; y[4 + 2 * s] = 40; z[4 + 2 * s] = s ? -110 : 110 }
		printf "%d\t%.2f", i, t
		for (k = 1; k <= 6; k++) printf "\t%.6f\t%.6f\t%.6f", x[k] + sd * g(), y[k] + sd * g(), z[k] + sd * g()
		printf "\n" }
	print "# end " n }'
}
# truth SIDE LABEL: the true event frames within the 400 frames.
truth() {
	awk -v side=$1 -v lab=$2 'BEGIN { T = 110; s = 31.37 + (side == "left" ? T / 2 : 0) + (lab == "foot-off" ? 0.62 * T : 0)
		for (k = -2; k < 6; k++) { f = s + k * T; if (f > 1 && f < 398) printf "%.4f\n", f } }'
}
# within FILE SIDE LABEL TOL: the events found match the truth, one to
# one, each within TOL frames; prints the largest difference.
within() {
	local found want
	found=$(gaitevents -q -l "$1" | awk -F '\t' -v k="$2.$3" '$2 == k { print $3 }')
	want=$(truth $2 $3)
	[ "$(echo "$found" | wc -l)" = "$(echo "$want" | wc -l)" ] || fail "$1 $2 $3: found $(echo $found) for $(echo $want)"; ok
	paste <(echo "$want") <(echo "$found") | awk -v t="$4" '{ d = $2 - $1; if (d < 0) d = -d; if (d > m) m = d; if (d > t) bad = 1 }
		END { printf "%.3f\n", m; exit bad }' || fail "$1 $2 $3: events off by more than $4 frames"
	ok
}

gen > walk.tsv
for s in right left; do for l in foot-strike foot-off; do
	printf 'synthetic walk, %s %s: largest error %s frames\n' $s $l "$(within walk.tsv $s $l 1)"
	within walk.tsv $s $l 0.05 > /dev/null
done; done
# With 1 mm of noise on every coordinate, filtered at 6 Hz first.
gen 1 7 | lowpass -q -f 6 > noisy.tsv
for s in right left; do for l in foot-strike foot-off; do
	printf 'noisy walk filtered at 6 Hz, %s %s: largest error %s frames\n' $s $l "$(within noisy.tsv $s $l 1)"
done; done

# The stream passes unchanged but for its metadata.
gaitevents walk.tsv > ev.tsv 2> err.txt
paste <(grep -v '^#' walk.tsv) <(grep -v '^#' ev.tsv) | awk -F '\t' 'NR > 1 { n = NF / 2
	for (i = 1; i <= n; i++) if ($i + 0 != $(i + n) + 0) exit 1 }' || fail "rows changed"; ok
grep -q '^# gaitevents.markers: right RHEE RTOE, left LHEE LTOE, pelvis LPSI RPSI$' ev.tsv || fail "markers metadata"; ok
grep -q '^# gaitevents.direction: 1.0000 0.0000 0.0000 (the pelvis' ev.tsv || fail "direction metadata"; ok
assert_eq "$(grep -c '^# events\.' ev.tsv)" 4 "four event lines"
assert_eq "$(head -n 1 err.txt)" "gaitevents: walk.tsv: table 0: right: 4 foot strikes, 3 foot offs" "summary"
# One side, other markers, SACR as the pelvis.
sed 's/RPSI\./SACR./g' walk.tsv > sacr.tsv
gaitevents -q -s left -L LHEE,LTOE sacr.tsv | grep -q '^# gaitevents.markers: left LHEE LTOE, pelvis SACR$' || fail "SACR"; ok
# A foot or pelvis marker absent: the message names the option that
# chooses it.
expect_err 1 "gaitevents: walk.tsv:3: point 'LHEEL' is not in the stream (the left heel: choose it with --left=HEEL,TOE, or --side right for the right foot alone)" gaitevents -L LHEEL,LTOE walk.tsv
expect_err 1 "gaitevents: walk.tsv:3: point 'RHEEL' is not in the stream (the right heel: choose it with --right=HEEL,TOE)" gaitevents -s right -R RHEEL,RTOE walk.tsv
expect_err 1 "gaitevents: walk.tsv:3: point 'SACRUM' is not in the stream (a pelvis point of --pelvis)" gaitevents -P SACRUM walk.tsv
sed 's/LPSI\./LASI./g' walk.tsv > nopsi.tsv
expect_err 1 "gaitevents: nopsi.tsv:3: point 'LPSI' is not in the stream (the pelvis, the stream having no SACR: choose it with --pelvis)" gaitevents nopsi.tsv

# A kind of event not found (the first 0.6 s: no right foot off, no left
# foot strike) keeps the input's events of that kind, says so, and the
# stream goes on (exit 0, as with a frame an estimator cannot solve);
# the message lists the events the input has.
awk '/^# end/ { print "# end 60"; exit } /^#/ || /^frame/ { print; next } ++n <= 60' walk.tsv |
	sed '2a # events.right.foot-strike: 0.31\n# events.right.foot-off: 0.99\n# events.general.rhs: 0.31' > short.tsv
gaitevents short.tsv > se.tsv 2> err.txt || fail "no event found: exit status"; ok
assert_eq "$(grep '^# events\.' se.tsv | tr '\n' '|')" "# events.right.foot-off: 0.99|# events.general.rhs: 0.31|# events.left.foot-off: 0.445658965|# events.right.foot-strike: 0.313765118|" "no event found: the input's kept"
grep -qx '# gaitevents.not-found: right.foot-off (the input.s 1 kept), left.foot-strike (none in the input)' se.tsv || fail "no event found: metadata"; ok
assert_eq "$(sed -n 1p err.txt)" "gaitevents: short.tsv: warning: table 0: no right foot off found (the toe RTOE never dips behind the pelvis by --prominence within --min-interval): the input's 1 events.right.foot-off kept" "no event found: the warning"
assert_eq "$(sed -n 2p err.txt)" "gaitevents: short.tsv: table 0: right: 1 foot strike, 0 foot offs" "the summary, in the singular"
assert_eq "$(sed -n 3p err.txt)" "gaitevents: short.tsv: warning: table 0: no left foot strike found (the heel LHEE never peaks ahead of the pelvis by --prominence within --min-interval), and the input has no events.left.foot-strike; it has: general.rhs (1), right.foot-off (1), right.foot-strike (1)" "no event found, none in the input: what it has"
# --compare with a kind the input lacks (an export without contexts, its
# events 'general'): what the input has.  With the standard lines that
# an importer writes for such labels, the comparison works.
sed 's/^# events.right.foot-strike:/# events.general.rhs:/' ev.tsv | sed '/^# events.\(left\|right\)/d' > vend.tsv
gaitevents -k -s right vend.tsv > /dev/null 2> err.txt
assert_eq "$(sed -n 1p err.txt)" "gaitevents: vend.tsv: warning: right foot-strike: 4 found, none in the input to compare with (no events.right.foot-strike; the input has: general.rhs (4))" "--compare: the events the input has"
sed 's/^# events.general.rhs:/# events.right.foot-strike:/' vend.tsv | gaitevents -k -s right 2>&1 > /dev/null | sed -n 1p > k.txt
assert_eq "$(cat k.txt)" "gaitevents: <stdin>: right foot-strike: 4 found, 4 in the input; found - input: 0 0 0 0 frames" "--compare: standard lines"
# Rows missing from a stream at 100 Hz (frames 100 to 109): the table is
# taken on its frames, the missing ones NaN: the events away from them
# are the same as with every row, the frame of --list counts frames, not
# rows, and the foot off next to the gap (99.57) is not found, with a
# warning.  A '# rate:' that the time column belies is an error.
awk -F '\t' '/^#/ || /^frame/ { print; next } !($1 >= 100 && $1 < 110)' walk.tsv | sed 's/^# end 400$/# end 390/' > wd.tsv
gaitevents -l wd.tsv > wdl.tsv 2> err.txt
assert_eq "$(head -n 1 err.txt)" "gaitevents: wd.tsv:3: warning: table 0: 10 frames missing from the time column at 100 Hz (the first after 0.99 s): no event is found next to them" "rows missing: the warning"
assert_eq "$(diff <(gaitevents -q -l walk.tsv | grep -v '^#') <(grep -v '^#' wdl.tsv) | grep '^[<>]' | tr '\t' ' ')" "< 0 right.foot-off 99.5658965 0.995658965" "rows missing: the events, one lost"
expect_err 1 "gaitevents: <stdin>:2: '# rate: 50' disagrees with the time column, whose median step is 0.01 s (100 Hz)" bash -c "sed 's/^# rate: 100/# rate: 50/' walk.tsv | gaitevents"
expect_err 1 "gaitevents: <stdin>:54: time 0.505 s is 1.5 samples (at 100 Hz) after the previous row's, not a whole number: not sampled at a constant rate" bash -c "awk -F '\t' -v OFS='\t' '!/^#/ && \$1 == 50 { \$2 = 0.505 } { print }' walk.tsv | gaitevents"
# Given events need no rate: a time column of any steps.
sed '/^# rate:/d' wd.tsv | gaitevents -q -e right.foot-strike=0.5 | grep -q '^# events.right.foot-strike: 0.5$' || fail "given events, irregular times"; ok

# Events given: seconds, or frames turned into times.
gaitevents -q -e right.foot-strike=0.5,1.6 -e left.foot-off=2 walk.tsv > g.tsv
grep -q '^# events.right.foot-strike: 0.5 1.6$' g.tsv || fail "given seconds"; ok
grep -q '^# gaitevents.method: given (--event)$' g.tsv || fail "given method"; ok
gaitevents -q -F -e right.foot-strike=50.5,160 walk.tsv | grep -q '^# events.right.foot-strike: 0.505 1.6$' || fail "given frames"; ok
expect_err 1 "gaitevents: walk.tsv:3: --event right.foot-strike=500: frame 500 is outside the table's 400 rows" gaitevents -F -e right.foot-strike=500 walk.tsv
expect_err 2 "gaitevents: --event: 'right=1' is not SIDE.LABEL=T,T,..." gaitevents -e right=1 walk.tsv
expect_err 2 "gaitevents: --frames applies to --event values" gaitevents -F walk.tsv

# Cycles: from strike to strike, 101 points each.
gaitcycles ev.tsv > cyc.tsv 2> err.txt
assert_eq "$(grep -c '^# bonepose markers 1$' cyc.tsv)" 3 "three right cycles"
assert_eq "$(grep -c '^# end 101$' cyc.tsv)" 3 "101 points each"
assert_eq "$(head -n 1 err.txt)" "gaitcycles: ev.tsv: table 0: 3 right cycles (4 events.right.foot-strike within the table, 0 outside)" "cycles summary"
awk '/^# bonepose/ { t++ } t == 2' cyc.tsv > c1.tsv
assert_eq "$(col c1.tsv frame | tr '\n' ' ' | cut -d' ' -f1-3,99-101)" "0 1 2 98 99 100" "frame 0..100"
assert_eq "$(paste <(col c1.tsv frame) <(col c1.tsv percent) | awk '$1 != $2' | wc -l)" 0 "percent = frame"
# Numbered within the trial, both sides' cycles together in the order
# they start (right at 0.31, 1.41, 2.51 s, left at 0.86, 1.96 s): the
# second right cycle is the trial's third.
grep -q '^# cycle: 2$' c1.tsv || fail "cycle number"; ok
grep -q '^# cycle.side: right$' c1.tsv || fail "cycle side"; ok
grep -q '^# trial: 0$' c1.tsv || fail "cycle trial"; ok
# The cycle's times are the strikes found, and a column linear in time
# (the pelvis's x less its sway: LPSI.x is not) is resampled exactly: the
# time column itself, at start + k (end - start) / 100.
s=$(grep -v '^#' <(gaitevents -q -l walk.tsv) | awk -F '\t' '$2 == "right.foot-strike" { print $4 }' | sed -n 2p)
e=$(grep -v '^#' <(gaitevents -q -l walk.tsv) | awk -F '\t' '$2 == "right.foot-strike" { print $4 }' | sed -n 3p)
assert_close "$(col c1.tsv time | head -n 1)" "$s" 1e-9 "cycle start"
assert_close "$(col c1.tsv time | tail -n 1)" "$e" 1e-9 "cycle end"
assert_close "$(col c1.tsv time | awk -v s=$s -v e=$e '{ d = $1 - (s + (NR - 1) * (e - s) / 100); if (d < 0) d = -d; if (d > m) m = d } END { print m + 0 }')" 0 2e-9 "times evenly spaced"
assert_close "$(sed -n 's/^# cycle.events.right.foot-off: //p' c1.tsv)" 62 0.05 "foot off at 62 %"
assert_close "$(sed -n 's/^# cycle.events.left.foot-strike: //p' c1.tsv)" 50 0.05 "opposite strike at 50 %"
assert_close "$(sed -n 's/^# cycle.events.left.foot-off: //p' c1.tsv)" 12 0.05 "opposite foot off at 12 %"
# The heel's relative position over a cycle is the generator's curve:
# at 0 % its maximum, 300 mm ahead of the pelvis centre.
paste <(col c1.tsv RHEE.x) <(col c1.tsv LPSI.x) | head -n 1 | awk '{ d = $1 - ($2 + 60) - 300; exit !(d > -0.1 && d < 0.1) }' || fail "heel at the strike"; ok
# The left side, a column subset, renamed.
gaitcycles -q -s left -c 'LHEE.x' -r LHEE.x=heel ev.tsv > l.tsv
assert_eq "$(grep -v '^#' l.tsv | head -n 1)" "$(printf 'frame\ttime\tpercent\theel')" "columns kept and renamed"
assert_eq "$(grep -c "^# end 101$" l.tsv)" 2 "two left cycles"
expect_err 1 "gaitcycles: ev.tsv:12: two columns would be named 'time'" gaitcycles -c LHEE.x -r LHEE.x=time ev.tsv
# No complete cycle: a clear error; events outside the table counted.
gaitevents -q -e right.foot-strike=0.5,9 walk.tsv > one.tsv
expect_err 1 "gaitcycles: one.tsv:6: no complete right gait cycle: 1 'events.right.foot-strike' event within the table's times (1 outside), and a cycle needs two" gaitcycles one.tsv
expect_err 1 "gaitcycles: walk.tsv:3: no complete right gait cycle: 0 'events.right.foot-strike' events" gaitcycles walk.tsv
# Any kind with a time column: kinematics, events given in frames.
fblgen --cycles 2 | gskin | gaitevents -q -F -e right.foot-strike=0,110 | gaitcycles -q > k.tsv
assert_eq "$(grep -c '^# end 101$' k.tsv)" 1 "one kinematics cycle"
fblgen | gskin > nom.tsv
# The one simulated cycle resampled at 101 points of 1.1 s: at 1 % the
# time is 0.011 s, between frames 1 and 2.
assert_close "$(col k.tsv time | sed -n 2p)" 0.011 1e-9 "time at 1 %"
assert_close "$(col k.tsv flexion | head -n 1)" "$(col nom.tsv flexion | head -n 1)" 1e-9 "flexion at 0 %"

# C3D events, on a file written here: Right Foot Strike at 1.05 and 1.35 s,
# Left Foot Off at 75.1 s (1 min 15.1 s), first frame 101 at 100 Hz: on
# the stream's time axis, less 1 s.
perl "$BP_SRC/tests/cli/badinput/mkc3d.pl" ev.c3d HEEL 50 '' '' '' '' 'Right:Foot Strike:1.05;Left:Foot Off:75.1;Right:Foot Strike:1.35' 101
c3dtobp ev.c3d > e.tsv
grep -q '^# events.right.foot-strike: 0.05 0.35$' e.tsv || fail "c3d right foot strikes: $(grep events e.tsv)"; ok
grep -q '^# events.left.foot-off: 74.1$' e.tsv || fail "c3d left foot off"; ok
grep -q '^# c3d.events: 3 (EVENT group; times less 1 s' e.tsv || fail "c3d events count"; ok
# (a cycle of 0.3 s, 30 frames: shorter than a stride, accepted)
gaitcycles -q --min-frames 30 e.tsv > ec.tsv
grep -q '^# cycle.start: 0.05 s (frame 5.0000)$' ec.tsv || fail "cycle from C3D events: $(grep cycle.start ec.tsv)"; ok

# The walking trial: the events found against the file's EVENT group.
W=$BP_SRC/tests/data/walk.c3d
[ -f "$W" ] || fail "$W is missing"
# (the knee angles are a model output, kept in the file's axes:
# flexion is x)
c3dtobp --model-outputs --axes Y,Z,X -p '?ASI,?PSI,?HEE,?TOE,?KneeAngles' "$W" > w.tsv
assert_eq "$(grep -c '^# events\.' w.tsv)" 4 "walk.c3d: four event lines"
grep -q '^# events.right.foot-strike: 0.1405 1.22$' w.tsv || fail "walk.c3d right strikes"; ok
lowpass -q -f 6 -c '?ASI.*,?PSI.*,?HEE.*,?TOE.*' w.tsv | gaitevents -k -l > cmp.tsv 2> err.txt
cat err.txt
assert_eq "$(grep -vc '^#' cmp.tsv)" 9 "walk.c3d: 8 events matched"
col cmp.tsv difference | awk '{ d = $1 < 0 ? -$1 : $1; if (d > 5) exit 1 }' || fail "walk.c3d: an event more than 5 frames off: $(col cmp.tsv difference | tr '\n' ' ')"; ok
# One right and one left cycle, at the events found.
lowpass -q -f 6 -c '?ASI.*,?PSI.*,?HEE.*,?TOE.*' w.tsv | gaitevents -q | gaitcycles -q -c 'RKneeAngles.x' > rk.tsv
assert_eq "$(grep -c '^# end 101$' rk.tsv)" 1 "walk.c3d: one right cycle"
col rk.tsv RKneeAngles.x | awk 'NR > 60 && $1 > m { m = $1 } END { exit !(m > 50 && m < 70) }' || fail "walk.c3d: swing knee flexion"; ok
done_ok
