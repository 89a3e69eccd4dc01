#!/bin/bash
# tools/sweep: a small grid run through GNU parallel gives, configuration by
# configuration, the same data rows as one serial run over all the trials;
# the tidy table and the figure; a run killed midway resumes without
# recomputing what was done; the same tasks over (simulated) ssh logins;
# bad grid specs are located errors.
. "$(dirname "$0")/lib.sh"
command -v parallel >/dev/null || skip "GNU parallel is not installed (tools/install-deps)"
SW="$BP_SRC/tools/sweep"
sw() { c=$1; shift; "$SW" "$c" --bindir "$BP_BIN" -q --no-bar "$@"; }

# data FILE: the rows of a stream without its metadata (provenance and the
# block's addnoise options differ between a task and the serial run).
data() { grep -v '^#' "$1"; }

# The grid (tests/cli/data/sweep-small.grid): 2 estimators x 2 artifact
# scales, 6 trials in blocks of 4: 8 tasks, the last block of each
# configuration short (6 = 4 + 2).
cp "$BP_SRC/tests/cli/data/sweep-small.grid" small.grid
configs="method=svd,scale=1 method=svd,scale=2 method=pctu,scale=1 method=pctu,scale=2"

# ---- the task list: configurations x blocks, seeds and first trials ----
sw tasks small.grid --dir par
[ "$(grep -vc '^#' par/tasks.tsv)" = 9 ] || fail "8 tasks and a header expected"; ok
assert_eq "$(sed -n 2p par/tasks.tsv)" "$(printf 'task\tconfig\tmethod\tscale\tseed\tfirst\ttrials\tstats')" "tasks.tsv header"
assert_eq "$(awk -F '\t' '$1 ~ /^[0-9]/ { printf "%s:%s:%s ", $2, $6, $7 }' par/tasks.tsv)" \
	"method=svd,scale=1:0:4 method=svd,scale=1:4:2 method=svd,scale=2:0:4 method=svd,scale=2:4:2 method=pctu,scale=1:0:4 method=pctu,scale=1:4:2 method=pctu,scale=2:0:4 method=pctu,scale=2:4:2 " \
	"tasks: every configuration, blocks of 4 and 2 from trials 0 and 4"
assert_eq "$(awk -F '\t' '$1 ~ /^[0-9]/ { print $5 }' par/tasks.tsv | sort -u)" 7 "common seed recorded"
[ "$(wc -l < par/tasks.sh)" = 8 ] || fail "tasks.sh: one command per task"; ok
grep -q -- "--first-trial 4 " par/tasks.sh || fail "tasks.sh: the second block starts at trial 4"; ok

# ---- GNU parallel (2 jobs) against the serial reference ----
# (with --progress: done/total lines on standard error, then the last one)
SWEEP_PROGRESS_SECONDS=1 sw run-local small.grid --dir par -j 2 --progress 2> prog.err
[ "$(grep -c . par/joblog)" = 9 ] || fail "joblog: 8 tasks"; ok
grep -q '^sweep: 8/8 tasks done in [0-9]* s$' prog.err || fail "--progress: the last line ($(tail -n 2 prog.err))"; ok
! grep -v '^sweep: [0-9]/8 tasks done\|^sweep: 8 tasks\|^sweep: done' prog.err | grep . >&2 || fail "--progress: other lines"; ok
expect_err 2 "sweep: --progress needs --wait" "$SW" slurm small.grid --dir sl --no-submit --progress
expect_err 2 "sweep: option '--progress' is not one of 'merge'" "$SW" merge small.grid --dir par --progress
awk -F '\t' 'NR > 1 && $7 != 0 { exit 1 }' par/joblog || fail "a task failed"; ok
sw merge small.grid --dir par
sw serial small.grid --dir par
for c in $configs; do
	[ -s "par/results/$c.tsv" ] || fail "no merged results for $c"; ok
	cmp -s <(data "par/results/$c.tsv") <(data "par/serial/$c.tsv") \
		|| fail "$c: the merged tasks differ from the serial run"; ok
	# 6 trial rows and one pooled row with trials = 6.
	assert_eq "$(data "par/results/$c.tsv" | awk -F '\t' 'NR > 1 { n++ } END { print n }')" 7 "$c: rows"
done
# The same configuration run by hand in one pipeline, outside the sweep.
(cd par && addnoise --seed 7 --trials 6 --points 'ATH*,LTH*,PTH*' sta-2.tsv \
	| poseest -q --static static.tsv --method pctu --cluster thigh12 | gskin \
	| errstats -q -r nominal.tsv -l method=pctu,scale=2) > byhand.tsv
cmp -s <(data byhand.tsv) <(data "par/results/method=pctu,scale=2.tsv") || fail "sweep vs the pipeline by hand"; ok

# ---- the tidy table: one row per configuration, axes then statistics ----
t=par/results.tsv
head=$(grep -v '^#' $t | head -n 1)
case $head in "config	method	scale	label	trials	frames	flexion.mean	"*) ok ;; *) fail "results.tsv header: $head" ;; esac
for col in internal.rms internal.rms.lo internal.rms.hi anterior.mae internal.mean.lo; do
	printf '%s\n' "$head" | tr '\t' '\n' | grep -qxF $col || fail "results.tsv: no column $col"; ok
done
[ "$(grep -vc '^#' $t)" = 5 ] || fail "results.tsv: 4 configurations"; ok
row() { awk -F '\t' -v c="$1" -v col="$2" '/^#/ { next } !h { h = 1; for (j = 1; j <= NF; j++) k[$j] = j; next }
	$1 == c { print $k[col] }' $t; }
for c in $configs; do
	assert_eq "$(row "$c" trials)" 6 "$c: pooled trials"
	# The table holds the pooled row of the merged stream, value for value.
	pooled=$(data "par/results/$c.tsv" | awk -F '\t' 'NR == 1 { for (j = 1; j <= NF; j++) k[$j] = j; next }
		$k["trial"] == "NaN" { print $k["internal.rms"] }')
	assert_eq "$(row "$c" internal.rms)" "$pooled" "$c: internal.rms from the merged stream"
	awk -v lo="$(row "$c" internal.rms.lo)" -v r="$pooled" -v hi="$(row "$c" internal.rms.hi)" \
		'BEGIN { exit !(lo > 0 && lo < r && r < hi) }' || fail "$c: interval $(row "$c" internal.rms.lo) $pooled $(row "$c" internal.rms.hi)"; ok
done
assert_eq "$(row method=pctu,scale=2 method):$(row method=pctu,scale=2 scale)" pctu:2 "axis columns"
# Twice the artifact, a larger internal rotation error, for both estimators.
for m in svd pctu; do
	awk -v a="$(row method=$m,scale=1 internal.rms)" -v b="$(row method=$m,scale=2 internal.rms)" \
		'BEGIN { exit !(b > 1.3 * a) }' || fail "$m: internal.rms does not grow with the scale"; ok
done

# ---- the response curve ----
if command -v gnuplot >/dev/null; then
	sw plot small.grid --dir par --x scale --by method --y internal
	for e in png svg dat; do
		[ -s "par/fig/internal-rms-vs-scale.$e" ] || fail "plot: no .$e"; ok
	done
	# Two blocks (svd, pctu) of two points each: x, y, lo, hi.
	assert_eq "$(grep -c '^[0-9]' par/fig/internal-rms-vs-scale.dat)" 4 "plot data points"
	assert_eq "$(awk '/^[0-9]/ && NF == 4 { n++ } END { print n }' par/fig/internal-rms-vs-scale.dat)" 4 "plot data columns"
	expect_err 2 "sweep: --x: no axis" "$SW" plot small.grid --dir par --x nothere
	expect_err 2 "sweep: --y: no column" "$SW" plot small.grid --dir par --y elbow
	expect_err 2 "sweep: --x: axis method has a value that is not a number" "$SW" plot small.grid --dir par --x method --by scale
	expect_err 2 "sweep: several configurations at" "$SW" plot small.grid --dir par --x scale --by none
	# --where fixes an axis: one line, pctu's two points.
	sw plot small.grid --dir par --x scale --by none --where method=pctu --name pctu
	assert_eq "$(grep -c '^[0-9]' par/fig/pctu.dat)" 2 "plot --where"
	# A name (in the output path) with shell or gnuplot code in it stays a
	# name: the same figure and data as without.
	for n in "q'; system('touch pwned'); print '" 'x; touch pwned; y' '$(touch pwned)'; do
		sw plot small.grid --dir par --x scale --by method --y internal --name "$n"
		[ ! -e pwned ] && [ ! -e par/pwned ] && [ ! -e par/fig/pwned ] || fail "plot: code ran from --name $n"; ok
		[ -s "par/fig/$n.png" ] || fail "plot: no figure of the name $n"; ok
		cmp -s "par/fig/$n.dat" par/fig/internal-rms-vs-scale.dat || fail "plot: other data under the name $n"; ok
	done
fi

# ---- the same tasks over ssh logins (a stand-in ssh that runs them here,
# under sh: the task commands must not depend on the login shell).  Like
# sshd, it sets SHELL to the login shell: GNU parallel's remote worker runs
# each job with $SHELL, whatever the environment of the test run. ----
cat > fakessh <<EOF
#!/bin/sh
while [ \$# -gt 0 ]; do case \$1 in -*) shift ;; *) break ;; esac; done
echo "\$1" >> "$T/hosts.log"
shift; [ "\$1" = -- ] && shift
SHELL=/bin/sh exec sh -c "\$*"
EOF
chmod +x fakessh
# ssh options inside a login: refused (parallel's --resume cannot read the
# joblog line back), in --sshlogin and in an --slf file alike.
expect_err 2 "sweep: --sshlogin: '1/ssh -p 2222 labA' holds white space" \
	"$SW" run-local small.grid --dir sp --sshlogin '1/ssh -p 2222 labA'
printf '# lab servers\n1/labA\n\n  2/ssh -p 2222 labB\n' > sp-hosts
expect_err 2 "sweep: --slf sp-hosts: '2/ssh -p 2222 labB' holds white space" \
	"$SW" run-local small.grid --dir sp --bindir "$BP_BIN" --slf sp-hosts
[ ! -e sp ] || fail "a refused login left a sweep directory"; ok
# A login without SHELL: parallel's worker runs nothing and reports
# success; the driver checks the stats files and says so.
sed 's|^SHELL=/bin/sh exec|exec env -u SHELL|' fakessh > noshell-ssh
chmod +x noshell-ssh
printf '1/labA\n' > host1
expect_err 1 "sweep: missing task 1	stats/method=svd,scale=1/t000000000.tsv" \
	"$SW" run-local small.grid --dir noshell --bindir "$BP_BIN" -q --no-bar --slf host1 -- --ssh "$T/noshell-ssh"
assert_eq "$(tail -n 1 "$T/.err")" "sweep: 8 task(s) reported success but left no stats file (does the login on every host set SHELL? GNU parallel runs remote jobs with \$SHELL)" "a login without SHELL"
assert_eq "$(grep -c 'missing task' "$T/.err"):$(grep -c '\.\.\. and 3 more' "$T/.err")" 5:1 "five missing tasks named, then a count"
: > hosts.log
printf '1/labA\n1/labB\n' > hosts
sw run-local small.grid --dir ssh --slf hosts -- --ssh "$T/fakessh"
[ "$(sort -u hosts.log | tr '\n' ' ')" = "labA labB " ] || fail "ssh: both hosts used: $(sort hosts.log | uniq -c)"; ok
[ "$(wc -l < hosts.log)" = 8 ] || fail "ssh: 8 tasks over the logins"; ok
sw merge small.grid --dir ssh
for c in $configs; do
	cmp -s <(data "ssh/results/$c.tsv") <(data "par/serial/$c.tsv") || fail "ssh: $c differs from serial"; ok
done
cmp -s <(grep -v '^#' ssh/results.tsv) <(grep -v '^#' par/results.tsv) || fail "ssh: results.tsv differs"; ok

# ---- resume after a killed run ----
# The same grid, but each task logs that it ran and takes 0.3 s more, so
# that the run can be killed midway.  Blocks of 2: 12 tasks.
sed -e 's/^block 4/block 2/' -e 's/^pipeline /pipeline echo {config} {first} >> runs.log; sleep 0.3; /' small.grid > slow.grid
setsid "$SW" run-local slow.grid --dir slow --bindir "$BP_BIN" -q --no-bar -j 2 &
pid=$!
n=0
while [ "$(ls slow/stats/*/*.tsv 2>/dev/null | wc -l)" -lt 3 ]; do
	sleep 0.05; n=$((n + 1)); [ $n -lt 600 ] || fail "resume: the run did not start"
done
kill -TERM -- -$pid
wait $pid && fail "the killed run exited 0"
sleep 0.5
ndone=$(ls slow/stats/*/*.tsv | wc -l)
[ "$ndone" -ge 3 ] && [ "$ndone" -lt 12 ] || fail "resume: $ndone tasks done at the kill, expected some"; ok
ls slow/stats/*/*.tsv | sort > done-before
for f in $(cat done-before); do md5sum "$f"; done > sums-before
cp slow/joblog joblog-before
cp slow/runs.log runs-before
"$SW" status slow.grid --dir slow --bindir "$BP_BIN" | grep -q "^$ndone of 12 tasks done" || fail "status after the kill"; ok
# Without --resume the earlier run is not silently overwritten.
expect_err 1 "sweep: $T/slow/joblog exists" "$SW" run-local slow.grid --dir slow --bindir "$BP_BIN" -q --no-bar
expect_err 1 "sweep: " "$SW" merge slow.grid --dir slow --bindir "$BP_BIN" -q
sw run-local slow.grid --dir slow -j 2 --resume
"$SW" status slow.grid --dir slow --bindir "$BP_BIN" | grep -q "^12 of 12 tasks done" || fail "status after the resume"; ok
# Nothing done before the kill ran again: every task that had its stats
# file logged one run, its file is unchanged, the joblog kept its lines
# and got one line for each task it did not have.
for f in $(cat done-before); do
	k=${f#slow/stats/}; c=${k%%/*}; first=$((10#$(basename "$f" .tsv | tr -d t)))
	assert_eq "$(grep -cxF "$c $first" slow/runs.log)" 1 "resume: $c trial $first ran once"
done
for f in $(cat done-before); do md5sum "$f"; done | cmp -s - sums-before || fail "resume: a finished task's stats changed"; ok
head -n "$(wc -l < joblog-before)" slow/joblog | cmp -s - joblog-before || fail "resume: the joblog was rewritten"; ok
assert_eq "$(awk -F '\t' 'NR > 1 && $7 == 0 { print $1 }' slow/joblog | sort -n | uniq -d)" "" "resume: no task succeeded twice in the joblog"
assert_eq "$(awk -F '\t' 'NR > 1 && $7 == 0' slow/joblog | wc -l)" 12 "resume: 12 tasks succeeded"
[ -z "$(find slow -name '*.part')" ] || fail "resume: partial files left"; ok
# A second --resume has nothing to do.
cp slow/runs.log runs-after
sw run-local slow.grid --dir slow -j 2 --resume
cmp -s slow/runs.log runs-after || fail "a finished sweep resumed ran tasks again"; ok
sw merge slow.grid --dir slow
for c in $configs; do
	cmp -s <(data "slow/results/$c.tsv") <(data "par/serial/$c.tsv") || fail "resume: $c differs from serial"; ok
done
# --fresh starts over.
sw run-local slow.grid --dir slow -j 2 --fresh
[ "$(grep -c . slow/joblog)" = 13 ] || fail "--fresh: a new joblog"; ok

# ---- seeds per configuration ----
sed 's/^seed 7/seed 7\nseeds config/' small.grid > own.grid
sw tasks own.grid --dir own
assert_eq "$(awk -F '\t' '$1 ~ /^[0-9]/ { print $2, $5 }' own/tasks.tsv | sort -u | awk '{ print $2 }' | sort -u | wc -l)" 4 "seeds config: 4 seeds"
assert_eq "$(awk -F '\t' '$1 ~ /^[0-9]/ { print $2, $5 }' own/tasks.tsv | sort -u | wc -l)" 4 "seeds config: one seed per configuration"
sw tasks own.grid --dir own2
cmp -s own/tasks.tsv own2/tasks.tsv || fail "seeds config: not reproducible"; ok

# ---- named values and excluded combinations ----
cat > ex.grid <<'EOF'
axis method svd pcta
axis cluster c4 c12
value cluster c4 ATH1,ATH2,LTH3,PTH1
value cluster c12 ATH*,LTH*,PTH*
exclude method=pcta,cluster=c4
trials 3
block 2
pipeline echo {method} '{cluster}' {cluster.name}-{first}-{trials}
EOF
sw tasks ex.grid --dir ex
assert_eq "$(awk -F '\t' '$1 ~ /^[0-9]/ { printf "%s ", $2 }' ex/tasks.tsv)" \
	"method=svd,cluster=c4 method=svd,cluster=c4 method=svd,cluster=c12 method=svd,cluster=c12 method=pcta,cluster=c12 method=pcta,cluster=c12 " \
	"exclude: pcta with c4 left out"
grep -qF "{ echo pcta 'ATH*,LTH*,PTH*' c12-2-1 ; }" ex/tasks.sh || fail "named value, .name, first and trials substituted"; ok
sw run-local ex.grid --dir ex
assert_eq "$(cat "ex/stats/method=svd,cluster=c4/t000000002.tsv")" "svd ATH1,ATH2,LTH3,PTH1 c4-2-1" "a named value's task output"

# The shell's ${NAME} is left alone, a value's text may hold placeholders,
# and glob characters in values are not expanded by the driver.
touch ATHx
printf '%s\n' 'axis p ATH* LTH*' 'axis m a' 'value m a m{trials}' 'trials 2' \
	"pipeline x={p.name}; echo \${x} '{p}' {m}" > shell.grid
sw run-local shell.grid --dir shell
assert_eq "$(cat shell/stats/*/*.tsv | tr '\n' ' ')" "ATH* ATH* m2 LTH* LTH* m2 " "\${x}, a placeholder in a value, globs"
rm ATHx

# ---- the ready grids of tools/grids expand as their comments say ----
sw tasks "$BP_SRC/tools/grids/artifact-scale.grid" --dir g1
assert_eq "$(wc -l < g1/tasks.sh)" 120 "artifact-scale.grid: 30 configurations x 4 blocks"
sw tasks "$BP_SRC/tools/grids/surface.grid" --dir g2
assert_eq "$(wc -l < g2/tasks.sh)" 540 "surface.grid: 270 configurations x 2 blocks"
grep -qF -- "--sd 0.5 " g2/tasks.sh && grep -qF "static-10.tsv --method pcta --cluster thigh12" g2/tasks.sh \
	|| fail "surface.grid: noise and mislocation substituted"; ok

# ---- a grid changed under an existing sweep directory is refused ----
sed 's/^trials 6/trials 8/' small.grid > small8.grid
expect_err 1 "sweep: $T/par holds the tasks of another grid" "$SW" tasks small8.grid --dir par --bindir "$BP_BIN" -q

# ---- bad grid specs: located errors, exit 1 ----
bad() { # bad LINE PREFIX-OF-MESSAGE GRID-TEXT
	printf '%s\n' "$3" > bad.grid
	expect_err 1 "sweep: bad.grid:$1: $2" "$SW" tasks bad.grid --dir badd --bindir "$BP_BIN" -q
	rm -rf badd
}
P='pipeline echo {m}'
bad 1 "unknown keyword 'axes'" "axes m a b"
bad 2 "axis 'm' has no values" "trials 1
axis m
$P"
bad 2 "axis 'm' given twice" "axis m a
axis m b
trials 1
$P"
bad 1 "axis 'm': value 'a' twice" "axis m a b a"
bad 1 "axis: bad name '1x'" "axis 1x a"
bad 1 "axis: 'seed' is a built-in placeholder" "axis seed 1 2"
bad 2 "trials: want a positive integer" "axis m a
trials 0
$P"
bad 2 "block: want a positive integer" "axis m a
block x
trials 2
$P"
bad 2 "seeds: 'common' or 'config'" "axis m a
seeds each"
bad 3 "pipeline given twice" "axis m a
$P
$P"
bad 3 "no pipeline" "axis m a
trials 1
"
bad 2 "no 'trials N'" "axis m a
$P"
bad 2 "no axis" "trials 1
$P"
bad 3 "unknown placeholder {n}" "axis m a
trials 1
pipeline echo {m} {n}"
bad 3 "value: no axis 'k'" "axis m a
trials 1
value k a text
$P"
bad 4 "value: axis 'm' has no value 'b'" "axis m a
trials 1
$P
value m b text"
bad 2 "value: want 'value AXIS WORD TEXT'" "axis m a
value m a"
# A continued line is reported at its first line.
bad 3 "unknown placeholder {zz}" "axis m a
trials 1
pipeline echo {m} \\
  {zz}"
bad 2 "exclude: want 'exclude AXIS=VALUE" "axis m a b
exclude m"
bad 2 "exclude: no axis 'k'" "axis m a b
exclude m=a,k=b
trials 1
$P"
bad 2 "exclude: axis 'm' has no value 'c'" "axis m a b
exclude m=c
trials 1
$P"
printf 'axis m a\nexclude m=a\ntrials 1\npipeline echo {m}\n' > none.grid
expect_err 1 "sweep: none.grid: every configuration is excluded" "$SW" tasks none.grid --dir none
expect_err 1 "sweep: cannot read grid 'nothere.grid'" "$SW" tasks nothere.grid
expect_err 2 "sweep: unknown command 'go'" "$SW" go small.grid
expect_err 2 "sweep: unknown option '--nope'" "$SW" tasks small.grid --nope
expect_err 2 "sweep: --jobs must be a positive integer" "$SW" run-local small.grid -j 0
expect_err 2 "sweep: no GRID given" "$SW" tasks
expect_err 2 "sweep: option '--trials' is not one of 'merge'" "$SW" merge small.grid --trials 5
expect_err 2 "sweep: option '--wait' is not one of 'run-local'" "$SW" run-local small.grid --wait
# Values that collide once made file names.
printf 'axis m a/b a_b\ntrials 1\npipeline echo {m}\n' > coll.grid
expect_err 1 "sweep: coll.grid: configurations 'm=a_b' collide" "$SW" tasks coll.grid --dir coll
# A failing task: the run says so, exit 1, and merge refuses.
printf 'axis m a b\ntrials 1\npipeline [ {m} = a ] && echo x\n' > fails.grid
expect_err 1 "sweep: 1 task(s) failed" "$SW" run-local fails.grid --dir fails --bindir "$BP_BIN" -q --no-bar
"$SW" --help | grep -q 'run-local GRID' || fail "--help"; ok
done_ok
