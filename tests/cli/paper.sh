#!/bin/bash
# The paper's study end to end (tools/paper-study), small: the report's
# structure and width; its single-pattern numbers equal to the same
# pipeline run by hand, its realisation numbers equal to errstats
# --realisations of a hand-run pipeline of one realisation model, its
# findings' shares equal to a count of the margins with Wilson's interval
# in closed form; section 3b's reference against itself; the same seed
# the same bytes; and the realisations run as tools/sweep tasks giving the
# same stats as run here, with progress on standard error.
. "$(dirname "$0")/lib.sh"
study=$BP_SRC/tools/paper-study
models="knee-marker hip-shared"
"$study" --trials 4 --realisations 3 --seed 11 --models "$models" --bindir "$BP_BIN" --out run -q
r=run/report.txt
for h in "How to read this report" "0. Pipeline check" "1. Instrumental noise only" "2. Table 3" \
	"3. Table 4" "3b. Beyond the paper" "3b.1 Summary" "3b.2 Each block" "3b.3 What the numbers say" \
	"3b.4 The fitted hinges" "4. The paper's findings" "5. Where the numbers differ"; do
	grep -q "^$h" "$r" || fail "report section '$h' missing"; ok
done
# Every line under 100 columns (item 6 of issue 22).
w=$(awk '{ if (length($0) > m) m = length($0) } END { print m }' "$r")
[ "$w" -lt 100 ] || fail "a report line of $w columns: $(awk -v w="$w" 'length($0) == w' "$r" | head -n 1)"; ok
for e in "geometric, 4 markers" "SVD, 4 markers" "SVD, 12 markers" "PCTu, 4 markers" "PCTu, 12 markers" \
	"PCTa, 12 markers" "PCTa, 4 markers" "SVD (+5 deg)" "PCTu (+5 deg)" "SVD (-5 deg)" "PCTu (-5 deg)"; do
	[ "$(grep -c "^   $e$" "$r")" = 1 ] || fail "estimator '$e' missing"; ok
done
# Table 3's lines, for each of its six estimators; Table 4's for its four.
# (PCTa with 4 markers has its paper and single lines only)
for l in paper single "noise CI" "real. median" "real. mean" "real. SD" "real. CI"; do
	n=$(sed -n '/^2\. Table 3/,/^3\. Table 4/p' "$r" | grep -c "^     $l  ")
	case $l in paper|single) want=7 ;; *) want=6 ;; esac
	assert_eq "$n" $want "Table 3: line '$l' for each estimator"
done
for l in paper single "single mean" "real. median" "real. MAE" "real. CI"; do
	n=$(sed -n '/^3\. Table 4/,/^3b\./p' "$r" | grep -c "^     $l  ")
	assert_eq "$n" 4 "Table 4: line '$l' for each estimator"
done
# Section 1: labelled rows.
for l in RMS mean SD; do
	assert_eq "$(sed -n '/^1\. Instrumental/,/^2\. Table 3/p' "$r" | grep -c "^   [a-z0-9 -]\{13\} $l ")" 6 "section 1: '$l' rows"
done
[ "$(grep -cE '^      single pattern: .*(CONFIRMED|NOT CONFIRMED)$|^   h\. .*: (CONFIRMED|NOT CONFIRMED) ' "$r")" = 8 ] \
	|| [ "$(grep -cE 'CONFIRMED' "$r")" -ge 8 ] || fail "eight findings with a verdict"; ok
for f in b c d e f g; do
	assert_eq "$(sed -n "/^   $f\. /,/^   [a-h]\. /p" "$r" | grep -cE '^      (knee-marker|hip-shared) +3 +[01]\.[0-9]{2} \[')" 2 \
		"finding $f: a frequency per driver model"
done
grep -q '=> exact' "$r" || fail "the error-free pipeline is not exact"; ok
grep -q '^   Checks of this run: pipeline exact; noise bounds hold\.$' "$r" || fail "the run's checks"; ok
[ "$(ls)" = run ] || fail "files left beside the run: $(ls)"; ok
for f in fig3 fig4a fig4b fig5a fig5b fig6a fig6b chain-rotation chain-translation; do
	[ -s run/fig/$f.png ] && [ -s run/fig/$f.svg ] || fail "figure $f missing"; ok
done

# ---- The single pattern: one configuration equals its pipeline by hand.
c12=ATH1,ATH2,ATH3,ATH4,LTH1,LTH2,LTH3,LTH4,PTH1,PTH2,PTH3,PTH4
fblgen --static > static.tsv
fblgen > nominal-markers.tsv
gskin < nominal-markers.tsv > nominal.tsv
stagen --seed 11 --fixed --drivers marker < nominal-markers.tsv \
	| addnoise --seed 11 --trials 4 --points 'ATH*,LTH*,PTH*' \
	| poseest --static static.tsv --method svd --cluster $c12 \
	| gskin | errstats --nominal nominal.tsv --label sta/svd-12 > hand.tsv
grep -v '^#' hand.tsv > a.tsv
awk '/^#/ { next } !h { print; h = 1; next } $1 == "sta/svd-12"' run/stats.tsv > b.tsv
cmp -s a.tsv b.tsv || { diff a.tsv b.tsv | head -5 >&2; fail "sta/svd-12 differs from the hand-run pipeline"; }; ok
m=$(awk -F '\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
	$(c["trial"]) == "NaN" { printf "%.1f", $(c["flexion.mean"]) }' hand.tsv)
sed -n '/^2\. Table 3/,/^3\. Table 4/p' "$r" | grep -A2 '^   SVD, 12 markers$' | grep -q "^     single  *$m " \
	|| fail "report does not show flexion mean $m for SVD 12"; ok

# ---- The realisations: model knee-marker (stagen seed 11 + 1), three
# realisations of two noise trials, by hand; its summary is the study's.
addnoise -q --seed 11 --trials 6 --points 'ATH*,LTH*,PTH*' nominal-markers.tsv \
	| stagen -q --seed 12 --model knee --drivers marker --realisation-trials 2 \
	| poseest -q --static static.tsv --method svd --cluster thigh12 | gskin \
	| errstats -q --nominal nominal.tsv --label sta-knee-marker/svd-12 > hr.tsv
assert_eq "$(col hr.tsv realisation | tr '\n' ' ')" "0 0 1 1 2 2 NaN " "hand-run realisations"
awk '/^#/ { next } !h { print; h = 1; next } $1 == "sta-knee-marker/svd-12"' run/stats.tsv > c.tsv
cmp -s <(grep -v '^#' hr.tsv) c.tsv || { diff <(grep -v '^#' hr.tsv) c.tsv | head -5 >&2; fail "sta-knee-marker/svd-12 differs from the hand-run pipeline"; }; ok
errstats -q --realisations hr.tsv > hrs.tsv
rq() { awk -F '\t' -v l="$2" -v q="$3" -v k="$4" '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
	$1 == l && $2 == q { print $c[k] }' "$1"; }
for k in mean mean.lo mean.hi p05 p50 p95 sd.within; do
	assert_eq "$(rq run/realisations.tsv sta-knee-marker/svd-12 flexion.mean $k)" \
		"$(rq hrs.tsv sta-knee-marker/svd-12 flexion.mean $k)" "realisations.tsv: SVD 12's flexion.mean $k"
done
med=$(rq hrs.tsv sta-knee-marker/svd-12 flexion.mean p50); sd=$(rq hrs.tsv sta-knee-marker/svd-12 flexion.sd p50)
cellv=$(awk -v m="$med" -v s="$sd" 'BEGIN { printf "%.1f (%.1f)", m, s }')
sed -n '/^2\. Table 3/,/^3\. Table 4/p' "$r" | grep -A7 '^   SVD, 12 markers$' | grep "^     real. median" \
	| grep -qF "$cellv" || fail "Table 3's real. median for SVD 12 is not $cellv"; ok
lo=$(rq hrs.tsv sta-knee-marker/svd-12 flexion.mean mean.lo); hi=$(rq hrs.tsv sta-knee-marker/svd-12 flexion.mean mean.hi)
cellv=$(awk -v a="$lo" -v b="$hi" 'BEGIN { printf "[%.1f,%.1f]", a, b }' | sed 's/-0\.0/0.0/g')
sed -n '/^2\. Table 3/,/^3\. Table 4/p' "$r" | grep -A7 '^   SVD, 12 markers$' | grep "^     real. CI" \
	| grep -qF -- "$cellv" || fail "Table 3's real. CI for SVD 12 is not $cellv"; ok
# The models are independent: stagen seeds 11 + 1 and 11 + 4.
grep -q 'stagen -q --seed 12 --model knee --drivers marker' run/commands.sh || fail "knee-marker's seed"; ok
grep -q 'stagen -q --seed 15 --model hip --drivers shared' run/commands.sh || fail "hip-shared's seed"; ok

# ---- The findings' shares: the margins above 0, counted here, with
# Wilson's interval in closed form; and the report prints them.
# wilson K N: the share K / N and its 95 % Wilson interval, two decimals.
wilson() { awk -v k="$1" -v n="$2" 'BEGIN { z = 1.959963985; p = k / n; c = (p + z * z / (2 * n)) / (1 + z * z / n)
	h = z * sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
	lo = k == 0 ? 0 : c - h; hi = k == n ? 1 : c + h; printf "%.2f %.2f %.2f\n", p, lo, hi }'; }
for f in b c g; do
	l=finding-hip-shared/$f
	read -r k n < <(awk -F '\t' -v l="$l" '$1 == l { n++; if ($3 > 0) k++ } END { print k + 0, n + 0 }' run/margins.tsv)
	assert_eq "$n" 3 "$l: three realisations"
	read -r p wl wh < <(wilson "$k" "$n")
	sed -n "/^   $f\. /,/^   [a-h]\. /p" "$r" | grep -q "^      hip-shared  *3  *$p \[$wl,$wh\]" \
		|| fail "finding $f, hip-shared: not $p [$wl,$wh]"; ok
done

# ---- Section 3b: SVD 12 against itself; the calibrated hinge beats it.
sed -n '/^3b.2/,/^3b.3/p' "$r" | grep -A1 '^   svd-12 ' | head -n 2 | awk '{ print $(NF - 3), $(NF - 2), $(NF - 1) }' > self.txt
assert_eq "$(sort -u self.txt)" "1.00 (1.00-1.00) 0.00" "section 3b: SVD 12's ratio to itself, and its share"
assert_eq "$(rq run/realisations.tsv chain-knee-marker/svd-12 rotation.rms pairs)" 3 "section 3b: three pairs"
b=$(rq run/realisations.tsv chain-knee-marker/linkage-w translation.rms beats)
assert_eq "$b" 1 "section 3b: the weighted linkage beats SVD 12 in translation in every realisation"
grep -q '^   chain-knee-marker  *[01]\.[0-9][0-9] \[' "$r" || fail "section 3b: the targets' shares"; ok
# The trial's own weights (hinge-cal: no weighting option), every weight 1
# (hinge-cal-1), a table as the prior: the study's command lines.
cmdof() { grep -F "'chain-knee-marker/$1'" run/commands.sh | sed 's/ --save-params .*//'; }
case $(cmdof hinge-cal) in *--sta-*|*--weights*|*--shank-weight*|*--trial-weights*) fail "hinge-cal: not chainest's default: $(cmdof hinge-cal)" ;; esac; ok
case $(cmdof hinge-cal-1) in *' --trial-weights off') ;; *) fail "hinge-cal-1: $(cmdof hinge-cal-1)" ;; esac; ok
case $(cmdof hinge-cal-p) in *' --sta-prior '*stagen-table2.tsv) ;; *) fail "hinge-cal-p: $(cmdof hinge-cal-p)" ;; esac; ok
# The wrong tables the study gives (prior -pp/-pc/-pr, weights -wp/-wc/-wr)
# are those of tools/sta-wrong-table.awk, and that script's tables are what
# they say: perm1's ATH1 row is Table 2's 5th row (LTH1), cycled's x
# columns Table 2's y columns, reversed the same 36 SDs in reverse rank.
t2=$BP_SRC/data/stagen-table2.tsv
for w in perm1:pp cycled:pc reversed:pr; do
	f=$(cmdof "hinge-cal-${w#*:}" | sed -n 's/.* --sta-prior \([^ ]*\).*/\1/p')
	[ -n "$f" ] && awk -F '\t' -v OFS='\t' -v how="${w%:*}" -f "$BP_SRC/tools/sta-wrong-table.awk" "$t2" | cmp -s - "$f" \
		|| fail "hinge-cal-${w#*:}: its table is not sta-wrong-table.awk's ${w%:*} ($f)"; ok
	cmdof "hinge-cal-w${w#*:?}" | grep -qF -- "--sta-weights $f " || fail "hinge-cal-w${w#*:?}: not the ${w%:*} table"; ok
done
body() { grep -v '^#' "$1" | grep -v '^marker'; }
f=$(cmdof hinge-cal-pp | sed -n 's/.* --sta-prior \([^ ]*\).*/\1/p')
assert_eq "$(body "$f" | head -n 1 | cut -f 2-)" "$(body "$t2" | sed -n 5p | cut -f 2-)" "perm1: ATH1 has LTH1's row"
assert_eq "$(body "$f" | cut -f 1)" "$(body "$t2" | cut -f 1)" "perm1: the markers' names in place"
f=$(cmdof hinge-cal-pc | sed -n 's/.* --sta-prior \([^ ]*\).*/\1/p')
assert_eq "$(body "$f" | cut -f 2,3)" "$(body "$t2" | cut -f 4,5)" "cycled: x from y"
assert_eq "$(body "$f" | cut -f 6,7)" "$(body "$t2" | cut -f 2,3)" "cycled: z from x"
f=$(cmdof hinge-cal-pr | sed -n 's/.* --sta-prior \([^ ]*\).*/\1/p')
sds() { body "$1" | awk -F '\t' '{ print $3; print $5; print $7 }'; }
assert_eq "$(sds "$f" | sort -g | tr '\n' ' ')" "$(sds "$t2" | sort -g | tr '\n' ' ')" "reversed: the same SDs"
assert_eq "$(body "$f" | cut -f 2,4,6)" "$(body "$t2" | cut -f 2,4,6)" "reversed: the means kept"
# (rank reversal: the cell of Table 2's largest SD gets its smallest)
read -r big small < <(sds "$t2" | sort -g | sed -n '1p;$p' | tr '\n' ' ' | awk '{ print $2, $1 }')
assert_eq "$(paste <(sds "$t2") <(sds "$f") | awk -v b="$big" '$1 == b { print $2; exit }')" "$small" "reversed: largest to smallest"
# A table against none: its margins counted again here from values.tsv
# (hinge-cal's RMS over the row's, minus 1, paired on realisations), the
# share above 0 with Wilson's interval, as the report prints it.
read -r k n < <(awk -F '\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
	$1 == "chain-knee-marker/hinge-cal" { a[$2] = $(c["rotation.rms"]) }
	$1 == "chain-knee-marker/hinge-cal-pc" { b[$2] = $(c["rotation.rms"]) }
	END { for (r in b) { n++; if (a[r] / b[r] - 1 > 0) k++ }; print k + 0, n + 0 }' run/values.tsv)
assert_eq "$n" 3 "hinge-cal-pc against hinge-cal: three pairs"
read -r p wl wh < <(wilson "$k" "$n")
sed -n '/^   A table given against none/,/^   [A-Z]/p' "$r" | grep -q "^   kn-mk  *hinge-cal-pc  *rot $p \[$wl,$wh\] " \
	|| fail "the report's share of hinge-cal-pc against none is not $p [$wl,$wh]"; ok
# The self-weighted hinge against its aims: the report's median ratio is
# errstats'.
m=$(rq run/realisations.tsv chain-knee-marker/hinge-cal rotation.rms ratio.p50 | awk '{ printf "%.2f", $1 }')
grep -q "^   chain-knee-marker  *$m  " "$r" || fail "the self-weighted hinge's median ratio $m not in the report"; ok

# ---- Same seed, same bytes (report, stats, summaries, kinematics).
for f in report.txt stats.tsv realisations.tsv findings.tsv kin/sta_pctu-4.tsv; do cp "run/$f" "$(echo "$f" | tr / _).1"; done
"$study" --trials 4 --realisations 3 --seed 11 --models "$models" --bindir "$BP_BIN" --out run -q --no-figures
for f in report.txt stats.tsv realisations.tsv findings.tsv kin/sta_pctu-4.tsv; do
	cmp -s "$(echo "$f" | tr / _).1" "run/$f" || fail "$f differs between runs"; ok
done

# ---- The realisations as tools/sweep tasks (GNU parallel): the same
# stats as run here, and progress on standard error.
if command -v parallel >/dev/null; then
	SWEEP_PROGRESS_SECONDS=1 "$study" --trials 4 --realisations 3 --seed 11 --models "$models" --bindir "$BP_BIN" \
		--out swp --no-figures --sweep local --block 2 2> swp.err
	grep -q '^sweep: 2/2 tasks done in [0-9]* s$' swp.err || fail "sweep: no progress on standard error ($(tail -n 3 swp.err))"; ok
	# (the same rows: the sweep's come task by task, not label by label)
	cmp -s <(grep -v '^#' run/stats.tsv | sort) <(grep -v '^#' swp/stats.tsv | sort) \
		|| fail "the sweep's stats differ from those run here"; ok
	cmp -s <(grep -v '^#' run/realisations.tsv) <(grep -v '^#' swp/realisations.tsv) || fail "the sweep's summaries differ"; ok
	cmp -s run/report.txt swp/report.txt \
		|| fail "the sweep's report differs from the one run here"; ok
	grep -q ': [0-9.]* CPU s per realisation ([0-9]* CPU s in 2 tasks); [0-9.]* s of one core per realisation' swp/cost.txt || fail "sweep: the cost ($(cat swp/cost.txt))"; ok
fi

# ---- The programs are those of --bindir, also for the figures (issue
# 17): a copy of the tools with no build/ beside them, as in a clean clone
# built only with SANITIZE=1 (build-sanitize/), still draws Figure 3.
mkdir -p clone
cp -r "$BP_SRC/tools" "$BP_SRC/data" clone/
[ -d clone/build ] && fail "clone/build exists"
"clone/tools/paper-study" --trials 1 --realisations 1 --models knee-marker --no-chain --seed 3 \
	--bindir "$BP_BIN" --out run1 -q || fail "paper-study from a tree without build/"
[ -s run1/fig/fig3.png ] || fail "Figure 3 missing"; ok

# ---- --rows: section 3b's rows from another file, and only those.
printf 'svd-12\t*\tthe reference\tsvd\nhinge-cal-1\tchain-knee-*\tevery weight 1\t--joint hinge --axis calibrate --trial-weights off\n' > rows.tsv
"$study" --trials 1 --realisations 1 --models knee-marker --seed 3 --rows rows.tsv --no-figures \
	--bindir "$BP_BIN" --out run2 -q || fail "paper-study --rows"
assert_eq "$(sed -n '/^3b.1/,/^3b.2/p' run2/report.txt | awk '$1 ~ /^(svd|hinge|free|linkage|spherical|universal)/ { print $1 }' | sort -u | tr '\n' ' ')" \
	"hinge-cal-1 svd-12 " "--rows: the report's rows"
expect_err 2 "paper-study: --rows: no file 'nothere.tsv'" "$study" --rows nothere.tsv --out run3 -q

# ---- Instrumental noise alone: every estimator below 2 deg and 4 mm (RMS).
awk -F '\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
	$(c["label"]) ~ /^noise\// && $(c["trial"]) == "NaN" {
		n++
		split("flexion abduction internal", rot, " "); split("anterior proximal medial", tr, " ")
		for (k = 1; k <= 3; k++) {
			if ($(c[rot[k] ".rms"]) >= 2) { print $1, rot[k], $(c[rot[k] ".rms"]); bad = 1 }
			if ($(c[tr[k] ".rms"]) >= 4) { print $1, tr[k], $(c[tr[k] ".rms"]); bad = 1 } } }
	END { exit bad || n != 6 }' run/stats.tsv >&2 || fail "noise-only errors above the paper's bounds"; ok

expect_err 2 "paper-study: --trials must be" "$study" --trials x
expect_err 2 "paper-study: --models: unknown 'knee-both'" "$study" --models knee-both
expect_err 2 "paper-study: --sweep must be local or slurm" "$study" --sweep cloud
expect_err 2 "paper-study: options after -- go to tools/sweep" "$study" -- -j 2
# A path with a single quote would end the quoting of the pipelines (and
# of the figures' gnuplot scripts): refused before anything runs or is
# made, given or as the current directory of a relative --out.
expect_err 2 "paper-study: --out: 'q'\$(touch pwned)': a path with a quote or a backslash" "$study" --trials 2 --out "q'\$(touch pwned)"
expect_err 2 "paper-study: --out: 'q\"; system(\"touch pwned\"); \"': a path with a quote" "$study" --trials 2 --out 'q"; system("touch pwned"); "'
expect_err 2 "paper-study: --out: 'q\\n': a path with a quote or a backslash" "$study" --trials 2 --out 'q\n'
mkdir "cwd'q"
(cd "cwd'q" && expect_err 2 "paper-study: --out (the current directory): " "$study" --trials 2 --out rel)
cp "$BP_SRC/tools/paper-chain-rows.tsv" "rows'q.tsv"
expect_err 2 "paper-study: --rows: " "$study" --trials 2 --rows "rows'q.tsv" --out run4
[ ! -e pwned ] && [ ! -e "q'\$(touch pwned)" ] && [ ! -e "cwd'q/rel" ] && [ ! -e run4 ] || fail "a quoted path ran or was made"; ok
done_ok
