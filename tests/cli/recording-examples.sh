#!/bin/bash
# The EXAMPLES of c3dtobp(1) (its walking trial), gapfill(1), lowpass(1),
# gaitevents(1), gaitcycles(1), bptidy(1) and bpplot(1), run as written in
# the pages (each command is checked to be in its page) in the order a
# user would, on tests/data/walk.c3d, with their outputs checked.
. "$(dirname "$0")/lib.sh"

W=$BP_SRC/tests/data/walk.c3d
[ -f "$W" ] || fail "$W is missing"
have_gp=0; command -v gnuplot > /dev/null && have_gp=1

# The simulated examples need no recording.
run fblgen 'fblgen --static > static.tsv'
run gapfill "fblgen | gapfill -m rigid -c thigh12 -p 'ATH*,LTH*,PTH*' > filled.tsv"
grep -q '^# gapfill.gaps: 0 found' filled.tsv || fail "simulated thigh: no gaps"; ok
run lowpass "fblgen --cycles 3 | addnoise -S 1 | lowpass -R -c 'ATH1.*'" > res.tsv 2> /dev/null
run gaitevents 'fblgen --cycles 2 | gskin | gaitevents -F -e right.foot-strike=0,110 > kin.tsv'
grep -q '^# events.right.foot-strike: 0 1.1$' kin.tsv || fail "given events"; ok
run gaitcycles 'gaitcycles kin.tsv | bptidy > kin-cycle.tsv'
assert_eq "$(grep -vc '^#' kin-cycle.tsv)" 102 "one cycle of 101 points and a header"
run bpplot 'fblgen | addnoise -S 1 -n 6 | poseest -q -s static.tsv | gskin | bpplot -m -y flexion,abduction --mean-out normal.tsv'
assert_eq "$(grep '^# normative.n:' normal.tsv)" "# normative.n: 6" "normal.tsv: six trials"
run bptidy 'fblgen | addnoise -S 1 -n 3 | gskin | bptidy > trials.tsv'
assert_eq "$(col trials.tsv trial | sort -u | tr '\n' ' ')" "0 1 2 " "three trials"
run bptidy 'fblgen | addnoise -S 1 -n 3 | gskin | bptidy -b > blocks.tsv'
run bpplot "fblgen | bpplot -y 'ATH1.x+ATH1.y+ATH1.z' --script fig.gp -o fig.png"
grep -q "^set output 'fig.png'$" fig.gp || fail "script"; ok
gp="gnuplot -e \"set datafile separator '\\t'; set term dumb; plot 'blocks.tsv' index 1 using 'time':'flexion' with lines\""
in_page bptidy "$gp"
if [ $have_gp = 1 ]; then
	run bptidy "$gp" > dumb.txt
	grep -q "index 1" dumb.txt || fail "gnuplot index"; ok
	run bpplot 'fblgen | gskin | bpplot -o nominal.png'
	run bpplot 'fblgen | addnoise -S 1 -n 5 | poseest -q -s static.tsv | gskin | bpplot -y flexion,abduction -o trials.svg'
	grep -q '<svg' trials.svg || fail "trials.svg"; ok
	run bpplot 'fblgen | addnoise -S 7 | poseest -q -s static.tsv | gskin | bpplot -N normal.tsv --sd 2 -y flexion,abduction -o patient.png'
	[ -s patient.png ] || fail "patient.png"; ok
	run bpplot 'fblgen | gskin | bpplot -T svg -o - > nominal.svg'
	tail -n 2 nominal.svg | grep -qx '</svg>' || fail "nominal.svg on standard output"; ok
fi

cp "$W" walk.c3d
run c3dtobp "c3dtobp --model-outputs --axes Y,Z,X -p '?ASI,?PSI,?HEE,?TOE,?KneeAngles' walk.c3d > walk.tsv"
run c3dtobp "grep '^# events' walk.tsv" > ev.txt
assert_eq "$(wc -l < ev.txt)" 4 "four event lines"
cp "$BP_SRC/tests/data/Sample01-Eb015pi.c3d" .
run c3dtobp "c3dtobp Sample01-Eb015pi.c3d | grep '^# events'" > ev.txt
assert_eq "$(paste -s -d ' ' ev.txt)" "# events.right.foot-off: 7.32 # events.right.foot-strike: 2.72 5.4" "the header's events"
run c3dtobp "c3dtobp --event-map RIC=right.initial-contact Sample01-Eb015pi.c3d | grep '^# events'" > ev.txt
assert_eq "$(paste -s -d ' ' ev.txt)" "# events.right.foot-off: 7.32 # events.right.foot-strike: 5.4 # events.right.initial-contact: 2.72" "--event-map"
run c3dtobp 'c3dtobp --forces --forces-rate point --axes Y,Z,X walk.c3d > grf.tsv'
# The right foot on platform 4 near its first force peak (frame 30: 793
# N, 1.10 body weights of the 73.4 kg subject), the left not yet on
# platform 2.
assert_close "$(col grf.tsv FP4.force.y | sed -n 31p)" 793.14 0.01 "grf.tsv: the right foot's load"
assert_eq "$(col grf.tsv FP2.force.y | sed -n 31p)" 0 "grf.tsv: the left foot in the air"
run c3dtobp 'c3dtobp --forces walk.c3d > grf-2000.tsv'
assert_eq "$(grep '^# rate:' grf-2000.tsv)" "# rate: 2000" "grf-2000.tsv: the analog rate"
run c3dtobp 'c3dtobp --analog walk.c3d > analog.tsv'
assert_eq "$(grep -vc '^#' analog.tsv)" 4421 "analog.tsv: 221 frames x 20 samples and a header"
if [ $have_gp = 1 ]; then
	run c3dtobp 'bpplot -y FP4.force.y,FP2.force.y -o grf.png grf.tsv'
	[ -s grf.png ] || fail "grf.png"; ok
fi
run gapfill 'gapfill walk.tsv > filled.tsv' 2> /dev/null
run gapfill 'gapfill -m rigid -c LASI,RASI,LPSI,RPSI -f spline -g 0.2s walk.tsv > filled.tsv' 2> /dev/null
grep -q '^# gapfill.max-gap: 20 frames (0.2 s at 100 Hz)$' filled.tsv || fail "0.2 s"; ok
run lowpass 'lowpass -f 6 walk.tsv > smooth.tsv'
run lowpass "lowpass -f 8 -n 4 -c '?HEE.*,?TOE.*' walk.tsv > smooth.tsv"
grep -q '^# lowpass.columns: 12 (?HEE.\*,?TOE.\*)$' smooth.tsv || fail "foot columns"; ok
run gaitevents 'lowpass -f 6 walk.tsv | gaitevents -k > events.tsv' 2> cmp.txt
assert_eq "$(grep -c 'found - input' cmp.txt)" 4 "comparison summary"
run gaitevents 'lowpass -f 6 walk.tsv | gaitevents -q -k -l' > list.tsv
assert_eq "$(grep -vc '^#' list.tsv)" 9 "eight events listed"
run gaitcycles 'lowpass -f 6 walk.tsv | gaitevents -q | gaitcycles > right-all.tsv' 2> /dev/null
assert_eq "$(grep -c '^# end 101$' right-all.tsv)" 1 "one right cycle"
run gaitcycles 'gaitcycles -c RKneeAngles.x -r RKneeAngles.x=flexion events.tsv > right.tsv' 2> /dev/null
run gaitcycles 'gaitcycles -s left -c LKneeAngles.x -r LKneeAngles.x=flexion events.tsv > left.tsv' 2> /dev/null
run bptidy 'cat right.tsv left.tsv | bptidy -m cycle.side > cycles.tsv'
assert_eq "$(col cycles.tsv cycle.side | uniq -c | awk '{ printf "%s %s ", $1, $2 }')" "101 right 101 left " "sides"
if [ $have_gp = 1 ]; then
	run bpplot 'bpplot -m -e -L right,left -y flexion -o knee.png right.tsv left.tsv'
	[ -s knee.png ] || fail "knee.png"; ok
fi
mkdir n51 && cp events.tsv n51/ && cd n51
run gaitcycles 'gaitcycles -n 51 -g 5 events.tsv > right.tsv' 2> /dev/null
assert_eq "$(grep -c '^# end 51$' right.tsv) $(col right.tsv percent | sed -n 2p)" "1 2" "51 points, 2 % apart"
cd ..
# (after the examples that take events.tsv from the markers alone)
run gaitevents 'c3dtobp --forces --axes Y,Z,X walk.c3d > grf.tsv'
run gaitevents 'lowpass -f 6 walk.tsv | gaitevents -f grf.tsv > events.tsv' 2> plates.txt
assert_eq "$(grep -c 'from the platforms instead of the markers' plates.txt)" 2 "platforms: strikes and offs"
assert_eq "$(grep '^# events.right.foot-strike:' events.tsv)" "# events.right.foot-strike: 0.140034518 1.226140814" "platforms: the right foot's strikes"
run bpslice 'bpslice --from right.foot-strike#1 --to right.foot-strike#2 events.tsv > cycle.tsv' 2> /dev/null
assert_eq "$(col cycle.tsv frame | sed -n '1p;$p' | tr '\n' ' ')" "14 123 " "cycle.tsv: the frames around the strikes"
run bpslice 'bpslice --at 0f walk.tsv > static.tsv' 2> /dev/null
assert_eq "$(grep -vc '^#' static.tsv)" 2 "static.tsv: one row"
run bpslice 'bpslice --to 0.1 --mean walk.tsv > mean.tsv' 2> /dev/null
assert_eq "$(col mean.tsv frame) $(col mean.tsv time)" "0 0.05" "mean.tsv: the first 11 rows' mean"
run gaitparams 'c3dtobp --forces --axes Y,Z,X walk.c3d > grf.tsv'
run gaitparams 'c3dtobp --axes Y,Z,X walk.c3d | lowpass -f 6 | gaitevents -f grf.tsv | gaitparams > params.tsv' 2> /dev/null
assert_eq "$(awk -F '\t' '!/^#/ && $3 == "right" { printf "%.3f %.1f %.0f %.0f %.0f %.1f %.1f", $6, $7, $8, $9, $11, $13, $15 }' params.tsv)" "1.086 110.5 921 1000 479 64.8 24.4" "params.tsv: the right cycle as gaitparams(1) quotes it"
done_ok
