#!/bin/bash
# gaitparams: the spatio-temporal parameters of a synthetic walk whose
# answers are known in closed form (heels moving at 1000 mm/s, events
# given), the cycles numbered as gaitcycles numbers them, and the walking
# trial of the tests against an independent measure (the pelvis's own
# speed over each cycle) and the parameters' identities.
. "$(dirname "$0")/lib.sh"

# Heels linear in time (so that reading them between rows is exact):
# right (1000 t + 50, 40, 100), left (1000 t - 200, 40, -80), 200 Hz.
# Events: right strikes 0.1, 1.2, off 0.8; left strikes 0.65, 1.75,
# offs 0.25, 1.35.
awk 'BEGIN { OFS = "\t"; print "# bonepose markers 1"; print "# rate: 200"
	print "frame", "time", "RHEE.x", "RHEE.y", "RHEE.z", "LHEE.x", "LHEE.y", "LHEE.z"
	for (k = 0; k <= 400; k++) { t = k / 200
		print k, t, 1000 * t + 50, 40, 100, 1000 * t - 200, 40, -80 }
	print "# end 401" }' > walk.tsv
gaitevents -q -e right.foot-strike=0.1,1.2 -e right.foot-off=0.8 \
	-e left.foot-strike=0.65,1.75 -e left.foot-off=0.25,1.35 walk.tsv > ev.tsv
gaitparams ev.tsv > gp.tsv 2> gp.err
assert_eq "$(head -n 1 gp.tsv)" "# bonepose gaitparams 1" "kind"
assert_eq "$(grep -v '^#' gp.tsv | head -n 1)" "$(printf 'trial\tcycle\tside\tstart\tend\tstride.time\tcadence\tspeed\tstride.length\tstep.time\tstep.length\tstep.width\tstance\tswing\tdouble.support\tsingle.support')" "columns"
# The right cycle 0.1 -> 1.2 s: T 1.1 s; stride 1100 mm; speed 1000 mm/s;
# step (at 1.2 s) right heel - left heel = 250 mm along, 180 mm across;
# step time 1.2 - 0.65; stance (0.8 - 0.1) / 1.1; double support
# ((0.25 - 0.1) + (0.8 - 0.65)) / 1.1; single support (0.65 - 0.25) / 1.1.
row() { awk -F '\t' -v s="$1" '!/^#/ && $3 == s' gp.tsv; }
want() { # FIELD VALUE WHAT
	assert_close "$(row right | cut -f "$1")" "$2" 1e-6 "right cycle: $3"
}
want 2 0 "its number"
want 6 1.1 "stride time"
want 7 109.090909091 "cadence"
want 8 1000 "speed"
want 9 1100 "stride length"
want 10 0.55 "step time"
want 11 250 "step length"
want 12 180 "step width"
want 13 63.636363636 "stance"
want 14 36.363636364 "swing"
want 15 27.272727273 "double support"
want 16 36.363636364 "single support"
# The left cycle 0.65 -> 1.75: its step at 1.75 s is left - right =
# -250 mm (the left heel behind: these heels do not alternate), its foot
# off 1.35, the right foot off 0.8 and no right strike between 0.8 and
# 1.75 but 1.2.
assert_close "$(row left | cut -f 11)" -250 1e-6 "left cycle: step length"
assert_close "$(row left | cut -f 13)" 63.636363636 1e-6 "left cycle: stance"
assert_close "$(row left | cut -f 15)" 27.272727273 1e-6 "left cycle: double support"
assert_eq "$(row left | cut -f 2)" 1 "left cycle: its number"
# The numbers are gaitcycles': right cycle 0, left cycle 1.
assert_eq "$(gaitcycles -q ev.tsv | grep '^# cycle:')" "# cycle: 0" "gaitcycles: the right cycle's number"
assert_eq "$(gaitcycles -q -s left ev.tsv | grep '^# cycle:')" "# cycle: 1" "gaitcycles: the left cycle's number"
# Without foot offs the support times are NaN; the rest stands.
gaitevents -q -e right.foot-strike=0.1,1.2 -e left.foot-strike=0.65,1.75 walk.tsv | gaitparams -q > gp2.tsv
assert_eq "$(awk -F '\t' '!/^#/ && $3 == "right" { print $13, $15, $16, $6 }' gp2.tsv)" "NaN NaN NaN 1.1" "no foot offs"
# In place (a treadmill): no stride, no lengths, no speed.
awk -F '\t' -v OFS='\t' '/^#/ || $1 == "frame" { print; next } { $3 = 50; $6 = -200; print }' walk.tsv |
	gaitevents -q -e right.foot-strike=0.1,1.2 -e left.foot-strike=0.65,1.75 | gaitparams -q > gp3.tsv
assert_eq "$(awk -F '\t' '!/^#/ && $3 == "right" { print $8, $9, $11, $12, $7 }' gp3.tsv)" "NaN NaN NaN NaN 109.090909091" "in place"
# Two trials: the trial column, cycles numbered in each.
cat ev.tsv ev.tsv | sed '0,/^# end/!s/^# bonepose markers 1$/# bonepose markers 1\n# trial: 1/' > two.tsv
gaitparams -q two.tsv > gp4.tsv
assert_eq "$(awk -F '\t' '!/^#/ && $1 != "trial" { printf "%s:%s ", $1, $2 }' gp4.tsv)" "0:0 0:1 1:0 1:1 " "two trials"

# walk.c3d with the platforms' events: stance = double + single support
# (both are parts of it), swing = 100 - stance, and the speed within 3 %
# of the pelvis's (the sacrum's mean forward speed over the cycle), an
# independent measure of the same walk.
W=$BP_SRC/tests/data/walk.c3d
c3dtobp -q --axes Y,Z,X "$W" | lowpass -q -f 6 > wm.tsv
c3dtobp -q --forces --axes Y,Z,X "$W" > wf.tsv
gaitevents -q -f wf.tsv wm.tsv > wev.tsv
gaitparams wev.tsv > wgp.tsv 2> wgp.err
grep -q 'table 0: right: 1 cycle, cadence 110.5 steps/min, speed 921 mm/s on average' wgp.err || fail "walk: the summary: $(cat wgp.err)"; ok
awk -F '\t' '!/^#/ && $1 != "trial" { d = $13 - $15 - $16; if (d < 0) d = -d; if (d > 1e-6) bad++
	d = $13 + $14 - 100; if (d < 0) d = -d; if (d > 1e-6) bad++; n++ } END { print n, bad + 0 }' wgp.tsv > id.txt
assert_eq "$(cat id.txt)" "2 0" "walk: stance = double + single support, swing = 100 - stance"
for side in right left; do
	read t0 t1 v < <(awk -F '\t' -v s=$side '!/^#/ && $3 == s { print $4, $5, $8 }' wgp.tsv)
	pv=$(awk -F '\t' -v t0="$t0" -v t1="$t1" '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
		{ x = ($c["LPSI.x"] + $c["RPSI.x"]) / 2; if (!a && $2 >= t0) { a = 1; x0 = x; s0 = $2 } if ($2 <= t1) { x1 = x; s1 = $2 } }
		END { printf "%.1f", (x1 - x0) / (s1 - s0) }' wm.tsv)
	printf 'walk.c3d, %s cycle: speed %s mm/s, the pelvis %s mm/s\n' $side "$v" "$pv"
	assert_close "$v" "$pv" "$(awk -v p="$pv" 'BEGIN { print 0.03 * p }')" "walk: the $side cycle's speed against the pelvis's"
done

# Refused.
expect_err 1 "gaitparams: walk.tsv:3: no complete gait cycle" gaitparams walk.tsv
expect_err 1 "gaitparams: ev.tsv:" gaitparams -H RHEEL,LHEE ev.tsv
grep -q "point 'RHEEL' is not in the stream (the right heel: choose it with --heels=RIGHT,LEFT)" "$T/.err" || fail "the heel named"; ok
expect_err 2 "gaitparams: --heels: 'RHEE' is not RIGHT,LEFT" gaitparams -H RHEE ev.tsv
expect_err 2 "gaitparams: invalid number 'x' for --min-stride" gaitparams -m x ev.tsv
gskin < <(fblgen) > kin.tsv
expect_err 1 "gaitparams: " gaitparams kin.tsv
done_ok
