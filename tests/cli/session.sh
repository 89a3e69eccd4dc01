#!/bin/bash
# tools/session on a directory of C3D files: the walks (one with a blank
# and one with a hostile name), a static left out, a broken file that
# fails alone; the tables against the same programs run by hand; a
# second run that does only what failed; --fresh; one at a time and two
# at a time give the same tables; the options refused.
. "$(dirname "$0")/lib.sh"

S=$BP_SRC/tools/session
D=$BP_SRC/tests/data
mkdir in
cp "$D/walk.c3d" in/walk.c3d
cp "$D/walk.c3d" "in/walk 2.c3d"
hostile='w$(touch pwned)'\''q`touch pwned2`.c3d'
cp "$D/walk.c3d" "in/$hostile"
cp "$D/Sample01-Eb015pi.c3d" in/static1.c3d
head -c 20000 "$D/walk.c3d" > in/broken.c3d
set +e
"$S" --bindir "$BP_BIN" -a Y,Z,X -o out in > run1.out 2> run1.err
rc=$?
set -e
assert_eq "$rc" 1 "a walk failed: exit 1"
[ ! -e pwned ] && [ ! -e pwned2 ] && [ ! -e in/pwned ] || fail "a file name ran as a command"; ok
grep -q '^session: 4 walks, 4 to do' run1.err || fail "the count: $(head -n 1 run1.err)"; ok
grep -q '^session: [1-4]/4 broken.c3d FAILED, about' run1.err || fail "the failure in the progress"; ok
assert_eq "$(grep -c '^session: [1-4]/4 ' run1.err)" 4 "progress: one line a walk"
grep -q 'session: 3 of 4 walks done, 1 failed' run1.err || fail "the summary: $(tail -n 1 run1.err)"; ok
grep -q '^broken.c3d: session: in/broken.c3d: failed (exit 1): c3dtobp: in/broken.c3d: ' out/session.log || fail "the log names the failure"; ok
# The tables: 3 walks x (1 right + 1 left cycle), 101 points each.
assert_eq "$(awk -F '\t' '!/^#/ && $1 != "trial" { k[$3 FS $2 FS $4] = 1 } END { print length(k) }' out/cycles.tsv)" 6 "cycles.tsv: six cycles"
assert_eq "$(grep -vc '^#' out/cycles.tsv)" 607 "cycles.tsv: 6 x 101 rows and a header"
assert_eq "$(awk -F '\t' '!/^#/ && $1 != "source" { print $1 }' out/params.tsv | sort | uniq -c | awk '{ print $1 }' | tr '\n' ' ')" "2 2 2 " "params.tsv: two cycles a walk"
grep -qF "in/$hostile" out/params.tsv || fail "params.tsv: the hostile name as its source"; ok
# The same as the programs by hand.
c3dtobp -q --axes Y,Z,X in/walk.c3d | gapfill -q -g 10 | lowpass -q -f 6 > m.tsv
c3dtobp -q --forces --axes Y,Z,X in/walk.c3d > f.tsv
gaitevents -q -f f.tsv m.tsv > e.tsv
gaitparams -q e.tsv | grep -v '^#' | tail -n +2 > p.txt
awk -F '\t' '!/^#/ && $1 == "in/walk.c3d"' out/params.tsv | cut -f 2- > q.txt
cmp -s p.txt q.txt || fail "params.tsv: not the programs' own"; ok
jointfit -q --hip harrington e.tsv | gskin -q --side right --femur RHJC,RKNE,RKJC --tibia RKJC,RKNE,RAJC,RANK |
	gaitcycles -q | grep -v '^#' | tail -n +2 | cut -f 3- > k.txt
awk -F '\t' '!/^#/ && $3 == "in/walk.c3d" && $4 == "right"' out/cycles.tsv | cut -f 8- > l.txt
cmp -s k.txt l.txt || fail "cycles.tsv: not the programs' own right knee"; ok
if command -v gnuplot > /dev/null; then
	[ -s out/session.png ] || fail "session.png"; ok
fi
# Again, the broken walk mended: only it is done.
cp "$D/walk.c3d" in/broken.c3d
"$S" --bindir "$BP_BIN" -a Y,Z,X -o out in 2> run2.err
grep -q '^session: 4 walks, 1 to do' run2.err || fail "resumed: $(head -n 1 run2.err)"; ok
grep -q 'session: 4 of 4 walks done' run2.err || fail "resumed: the summary"; ok
assert_eq "$(awk -F '\t' '!/^#/ && $1 != "source"' out/params.tsv | wc -l)" 8 "resumed: eight cycles"
# Nothing to do, then --fresh; and two at a time against one at a time.
"$S" -q --bindir "$BP_BIN" -a Y,Z,X -o out in
cp out/params.tsv params-1.tsv; cp out/cycles.tsv cycles-1.tsv
"$S" --bindir "$BP_BIN" -a Y,Z,X -o out --fresh -j 2 in 2> run3.err
grep -q '^session: 4 walks, 4 to do, 2 at a time' run3.err || fail "--fresh: $(head -n 1 run3.err)"; ok
cmp -s <(grep -v '^#' params-1.tsv) <(grep -v '^#' out/params.tsv) || fail "-j 2: other parameters"; ok
cmp -s <(grep -v '^#' cycles-1.tsv) <(grep -v '^#' out/cycles.tsv) || fail "-j 2: other cycles"; ok
# The statics and walks by pattern: the static named so is left out above;
# a pattern matching none.
expect_err 1 "session: in: no walk matches 'x*.c3d'" "$S" --bindir "$BP_BIN" --walks 'x*.c3d' -o o2 in
expect_err 1 "session: --out is the directory of the walks" "$S" --bindir "$BP_BIN" -o in in
# ... by another name too (a link to it, or ./in/.), and nothing is made in
# it when refused.
ls in > in.before
ln -s in inlink
expect_err 1 "session: --out is the directory of the walks" "$S" --bindir "$BP_BIN" -o inlink in
expect_err 1 "session: --out is the directory of the walks" "$S" --bindir "$BP_BIN" -o ./in/. in
ls in | cmp -s - in.before || fail "--out refused: files made in the walks' directory: $(ls in | tr '\n' ' ')"; ok
expect_err 1 "session: /dev/null: cannot make the session's directory" "$S" --bindir "$BP_BIN" -o /dev/null in
expect_err 2 "session: --jobs: 'many' is not a number of jobs" "$S" -j many in
expect_err 2 "session: --cutoff: 'fast' is not a cutoff in Hz" "$S" --cutoff fast in
expect_err 2 "session: --axes: 'X,X,Y'" "$S" -a X,X,Y in
# The programs' options judged by the programs, once, before any trial
# (each trial failed on them before, or, for the chain's, the session
# passed with no chain cycles).
expect_err 2 "session: --max-gap: gapfill: --max-gap -5 is out of range" "$S" --bindir "$BP_BIN" --max-gap -5 -o o3 in
expect_err 2 "session: --hip: jointfit: --hip: unknown 'bogus'" "$S" --bindir "$BP_BIN" --hip bogus -o o3 in
expect_err 2 "session: --static-at: bpslice: --at: 'soon' is not a time" "$S" --bindir "$BP_BIN" --knee chain --static-at soon -o o3 in
[ ! -e o3 ] || fail "a usage error made --out"; ok
expect_err 2 "session: no DIR of C3D files given" "$S"
expect_err 1 "session: nodir: not a directory" "$S" nodir
"$S" --version | grep -q '^session (bonepose) ' || fail "--version"; ok
"$S" --help | grep -q '^  tools/session \[OPTION\]... DIR' || fail "--help"; ok
# --c3d-out: the walk annotated, read back: its knee angles are the
# session's flexion (Plug-in Gait's x) to float precision, its platforms
# the file's own reaction.
mkdir one && cp "$D/walk.c3d" one/
"$S" -q --bindir "$BP_BIN" -a Y,Z,X --c3d-out -o oneout one
A=oneout/trials/walk/annotated.c3d
c3dtobp -q --model-outputs -p RKneeAngles "$A" > ka.tsv
d=$(paste <(col ka.tsv RKneeAngles.x) <(col oneout/trials/walk/knee-right.tsv flexion) |
	awk '{ d = $1 - $2; if (d < 0) d = -d; if (d > m) m = d } END { printf "%.3g", m }')
assert_close "$d" 0 1e-4 "--c3d-out: RKneeAngles.x is the knee's flexion"
c3dtobp -q --forces "$A" | grep -v '^#' > fa.txt
c3dtobp -q --forces "$D/walk.c3d" | grep -v '^#' > fb.txt
cmp -s fa.txt fb.txt || fail "--c3d-out: the platforms' reactions are not the file's"; ok
assert_eq "$(c3dtobp -q "$A" | grep -c '^# events\.')" 4 "--c3d-out: the events"
assert_eq "$(awk -F '\t' '!/^#/ && $1 != "trial" { print $5 }' oneout/cycles.tsv | sort -u | tr '\n' ' ')" "skin " "--knee skin: the knee column"
# Other options: the walk done again without --fresh; the same: not.
"$S" --bindir "$BP_BIN" -a Y,Z,X --c3d-out --cutoff 5 -o oneout one 2> o5.err
grep -q '^session: 1 walks, 1 to do' o5.err || fail "other options: not done again: $(head -n 1 o5.err)"; ok
"$S" --bindir "$BP_BIN" -a Y,Z,X --c3d-out --cutoff 5 -o oneout one 2> o5.err
grep -q '^session: 1 walks, 0 to do' o5.err || fail "the same options: done again: $(head -n 1 o5.err)"; ok
"$S" -q --bindir "$BP_BIN" -a Y,Z,X --c3d-out -o oneout one
# --knee both: each side's knee also by the chain (chainest, a hinge,
# its static the walk's frame at the side's first foot strike, no static
# trial in the directory), beside the skin's, in the tables and the C3D.
"$S" -q --bindir "$BP_BIN" -a Y,Z,X --knee both --c3d-out -o chainout one
CY=chainout/cycles.tsv TW=chainout/trials/walk
assert_eq "$(awk -F '\t' '!/^#/ && $1 != "trial" { n[$4 " " $5]++ } END { for (k in n) print k, n[k] }' $CY | sort | tr '\n' ,)" \
	"left chain 101,left skin 101,right chain 101,right skin 101," "--knee both: a cycle per side and knee"
grep -q "session: the right chain's static: the walk at right.foot-strike#1" $TW/log || fail "--knee both: the static's source in the log"; ok
# The skin's rows as without the chain.
cmp -s <(awk -F '\t' '!/^#/ && $5 == "skin"' oneout/cycles.tsv | cut -f 4-) <(awk -F '\t' '!/^#/ && $5 == "skin"' $CY | cut -f 4-) ||
	fail "--knee both: the skin's cycles changed"; ok
# The chain by hand: the static a frame of the walk's, its chain points
# the knee's points of that frame, chainest and gskin on it.
bpslice -q --at right.foot-strike#1 $TW/centres.tsv > st.tsv
for p in FH=RHJC LE=RKNE ME=RKJC MC=RKJC LC=RKNE MM=RAJC LM=RANK; do
	for a in x y z; do
		assert_eq "$(col $TW/static-chain-right.tsv chain${p%=*}.$a)" "$(col st.tsv ${p#*=}.$a)" "the chain's static: chain${p%=*}.$a"
	done
done
chainest -q --static $TW/static-chain-right.tsv --thigh 'RHJC,RTHI*,RKNE' --shank 'RTIB*,RANK' \
	--femur chainFH,chainLE,chainME --tibia chainMC,chainLC,chainMM,chainLM $TW/centres.tsv |
	gskin -q --side right --femur chainFH,chainLE,chainME --tibia chainMC,chainLC,chainMM,chainLM | gaitcycles -q |
	grep -v '^#' | tail -n +2 | cut -f 3- > kc.txt
awk -F '\t' '!/^#/ && $4 == "right" && $5 == "chain"' $CY | cut -f 8- > lc.txt
cmp -s kc.txt lc.txt || fail "--knee both: not the programs' own chain"; ok
# A chainest usage error (a list its option refuses, known only on the
# stream) fails the trial, with chainest's message, not the sides' chain
# alone; markers the walk lacks leave that side without chain cycles.
set +e
"$S" -q --bindir "$BP_BIN" -a Y,Z,X --knee chain --thigh , -o badlist one 2> badlist.err
rc=$?
set -e
assert_eq "$rc" 1 "--thigh ,: the trial fails"
grep -q "^walk.c3d: session: one/walk.c3d: failed (exit 2): chainest: --thigh: invalid list ','" badlist/session.log ||
	fail "--thigh ,: the log: $(tail -n 1 badlist/session.log)"; ok
"$S" -q --bindir "$BP_BIN" -a Y,Z,X --knee both --thigh '{S}NONE*' -o nochain one
grep -q "^walk.c3d: session: one/walk.c3d: no right knee cycles by the chain" nochain/session.log || fail "no thigh markers: the log"; ok
assert_eq "$(awk -F '\t' '!/^#/ && $1 != "trial" { n[$5]++ } END { print n["skin"] + 0, n["chain"] + 0 }' nochain/cycles.tsv)" "202 0" \
	"no thigh markers: the skin's cycles alone"
# Against the file's own Plug-in Gait knee angles, frame by frame: the
# chain's flexion (r 0.9997 right, 0.9995 left; the skin's 0.9997,
# 0.9996) and the hinge's fixed abduction (a range of 0.2 deg where the
# skin's is 5.4 and 7.5).
c3dtobp -q --model-outputs --axes Y,Z,X -p RKneeAngles,LKneeAngles "$D/walk.c3d" > pig.tsv
corr() { paste <(col "$1" "$2") <(col "$3" "$4") | awk '{ n++; a += $1; b += $2; aa += $1 * $1; bb += $2 * $2; ab += $1 * $2 }
	END { printf "%.4f", (ab - a * b / n) / sqrt((aa - a * a / n) * (bb - b * b / n)) }'; }
range() { col "$1" "$2" | awk 'NR == 1 || $1 < a { a = $1 } NR == 1 || $1 > b { b = $1 } END { printf "%.1f", b - a }'; }
for side in right left; do
	L=$(printf %s $side | cut -c1 | tr rl RL)
	r=$(corr $TW/knee-chain-$side.tsv flexion pig.tsv ${L}KneeAngles.x)
	awk -v r="$r" 'BEGIN { exit !(r > 0.999) }' || fail "$side chain: flexion r $r with Plug-in Gait's"; ok
	awk -v a="$(range $TW/knee-chain-$side.tsv flexion)" -v b="$(range $TW/knee-$side.tsv flexion)" 'BEGIN { exit !(a - b < 2 && b - a < 2) }' ||
		fail "$side chain: flexion's range $(range $TW/knee-chain-$side.tsv flexion) deg, the skin's $(range $TW/knee-$side.tsv flexion)"; ok
	awk -v a="$(range $TW/knee-chain-$side.tsv abduction)" 'BEGIN { exit !(a < 0.5) }' || fail "$side chain: not a hinge's abduction"; ok
done
# The annotated C3D: the chain's angles as RKneeAnglesChain.
c3dtobp -q --model-outputs -p RKneeAnglesChain,LKneeAnglesChain,RKneeAngles $TW/annotated.c3d > kca.tsv
d=$(paste <(col kca.tsv LKneeAnglesChain.x) <(col $TW/knee-chain-left.tsv flexion) |
	awk '{ d = $1 - $2; if (d < 0) d = -d; if (d > m) m = d } END { printf "%.3g", m }')
assert_close "$d" 0 1e-4 "--knee both --c3d-out: LKneeAnglesChain.x is the chain's flexion"
assert_close "$(maxabsdiff <(col kca.tsv RKneeAngles.x | sed 1iflexion) <(col ka.tsv RKneeAngles.x | sed 1iflexion) flexion)" 0 0 "--knee both --c3d-out: RKneeAngles the skin's"
# A static trial in the directory: the frame of the right strike made a
# C3D file of 5 frames (the static's mean is the frame): the right chain
# as from the walk's frame, to the file's 32-bit precision (1.5e-6 deg);
# a static that is none (Sample01's markers) gives way to the walk's
# frame.
mkdir st
cp "$D/walk.c3d" st/walk.c3d
bpslice -q --at right.foot-strike#1 $TW/smooth.tsv | awk -F '\t' -v OFS='\t' '/^# end/ { print "# end 5"; next }
	/^#/ || !h { h = h || !/^#/; print; next } { for (i = 0; i < 5; i++) { print; $1++; $2 += 0.01 } }' > st5.tsv
bptoc3d -q -a Y,Z,X -o st/walk-static.c3d st5.tsv
"$S" -q --bindir "$BP_BIN" -a Y,Z,X --knee chain -o stout st
grep -q "session: the static trial: st/walk-static.c3d" stout/trials/walk/log || fail "the static trial: not used"; ok
assert_eq "$(awk -F '\t' '!/^#/ && $1 != "trial" { print $5 }' stout/cycles.tsv | sort -u)" chain "--knee chain: the chain's alone"
assert_close "$(maxabsdiff stout/trials/walk/knee-chain-right.tsv $TW/knee-chain-right.tsv flexion abduction internal)" 0 1e-4 \
	"the static trial: the right chain as from the walk's frame"
# A static trial without the right thigh's markers: chainest refuses
# it for the right chain, which takes the walk's frame; the left's is the
# static trial's.
awk -F '\t' -v OFS='\t' '/^#/ { print; next } !h { for (i = 1; i <= NF; i++) if ($i !~ /^RTHI/) k[++n] = i; h = 1 }
	{ o = $(k[1]); for (j = 2; j <= n; j++) o = o OFS $(k[j]); print o }' st5.tsv > st5b.tsv
bptoc3d -q -a Y,Z,X -o st/walk-static.c3d st5b.tsv
"$S" -q --bindir "$BP_BIN" -a Y,Z,X --knee chain --fresh -o stout st
assert_eq "$(grep "^session: the .* chain's static: " stout/trials/walk/log)" \
	"session: the right chain's static: the walk at right.foot-strike#1
session: the left chain's static: the static trial's mean" "a static trial of no right thigh: the statics"
assert_close "$(maxabsdiff stout/trials/walk/knee-chain-right.tsv $TW/knee-chain-right.tsv flexion abduction internal)" 0 0 \
	"a static trial of no right thigh: the right chain from the walk's frame"
cp "$D/Sample01-Eb015pi.c3d" st/walk-static.c3d
"$S" -q --bindir "$BP_BIN" -a Y,Z,X --knee chain --fresh -o stout st
grep -q "session: st/walk-static.c3d: not a static for the chain; the walk's frame instead" stout/trials/walk/log ||
	grep -q "the static trial is no static for the right chain; the walk's frame instead" stout/trials/walk/log || fail "a static that is none: $(cat stout/trials/walk/log)"; ok
assert_close "$(maxabsdiff stout/trials/walk/knee-chain-right.tsv $TW/knee-chain-right.tsv flexion abduction internal)" 0 0 \
	"a static that is none: the walk's frame"
# Of two statics, the one whose name begins most like the walk's.
mv st/walk-static.c3d st/other-static.c3d
bptoc3d -q -a Y,Z,X -o st/walk-static.c3d st5.tsv
"$S" -q --bindir "$BP_BIN" -a Y,Z,X --knee chain --fresh -o stout st
grep -q "session: the static trial: st/walk-static.c3d" stout/trials/walk/log || fail "of two statics: $(grep 'static trial' stout/trials/walk/log)"; ok
expect_err 2 "session: --knee: 'bone' is not skin, chain or both" "$S" --knee bone one
expect_err 2 "session: --joint: 'ball' is not free" "$S" --joint ball one
expect_err 2 "session: --femur: 'RHJC,RKNE' is not three points" "$S" --femur RHJC,RKNE one
# bonepose(7)'s block (Force platforms, parameters, slices and a
# session) runs after the block before it, whose files it takes.
mkdir man7 && cd man7
cp "$D/walk.c3d" .
c3dtobp --axes Y,Z,X -p '?ASI,?PSI,?THI,?KNE,?TIB,?ANK,?HEE,?TOE,?KJC,?AJC' walk.c3d > walk.tsv
gapfill -q walk.tsv | lowpass -q -f 6 > smooth.tsv
gaitevents -q smooth.tsv > ev.tsv
jointfit -q --hip davis --leg-length 884,886 --pelvic-width 227 --x-dis 65.3,65.6 ev.tsv |
	gskin -q --side right --femur RHJC,RKNE,RKJC --tibia RKJC,RKNE,RAJC,RANK > rknee.tsv
sed -n '/^\.Ss Force platforms, parameters, slices and a session/,/^\.Ed/p' "$BP_SRC/man/man7/bonepose.7" |
	sed -n '/^\.Bd -literal/,/^\.Ed/p' | sed '1d;$d; s/\\e$/\\/' |
	sed 's|^bonepose-session |"$S" --bindir "$BP_BIN" |' > block.sh
assert_eq "$(grep -c '^[a-z"]' block.sh)" 8 "bonepose(7): the block's commands"
S=$S bash -eu -o pipefail block.sh 2> log.txt || fail "bonepose(7) block: $(tail -n 3 log.txt)"; ok
assert_eq "$(awk -F '\t' '!/^#/ && $3 == "right" { printf "%.3f %.1f %.0f %.0f %.1f", $6, $7, $8, $9, $13 }' params.tsv)" "1.086 110.5 921 1000 64.8" "bonepose(7): the right cycle's parameters"
assert_eq "$(grep -vc '^#' static.tsv)" 2 "bonepose(7): the static"
assert_eq "$(awk -F '\t' '!/^#/ && $1 != "source"' lab-out/params.tsv | wc -l)" 4 "bonepose(7): the session's parameters"
assert_eq "$(awk -F '\t' '!/^#/ && $1 != "trial" { n[$3 " " $4 " " $5]++ } END { for (k in n) if (n[k] == 101) c++; print c }' lab-out/cycles.tsv)" 8 "bonepose(7): the session's cycles, skin and chain"
cd ..
done_ok
