#!/bin/bash
# tools/chain-heldout on a small run: one realisation of each driver kind
# (the shared drivers' artifact is one per waveform whatever the seed:
# counted once), two noise draws, three rows; its ratios are SVD 12's RMS
# over the row's, as computed again here from its own numbers, and the
# summary has every row under every group.
. "$(dirname "$0")/lib.sh"
"$BP_SRC/tools/chain-heldout" --bindir "$BP_BIN" --seeds 2 --draws 2 --models knee \
	--only self,default-old,best --out ho -q
[ -s ho/summary.txt ] && [ -s ho/ratios.tsv ] || fail "no summary or ratios"; ok
# 2 marker-specific realisations and 1 shared (the second seed's is the
# first's), 3 rows each.
assert_eq "$(tail -n +2 ho/ratios.tsv | wc -l)" 9 "realisations x rows"
assert_eq "$(grep -c '^all realisations (3 realisations)' ho/summary.txt)" 1 "shared drivers counted once"
awk -F '\t' 'NR > 1 && ($10 != $6 / $8 + 0 && ($10 - $6 / $8 > 1e-4 || $6 / $8 - $10 > 1e-4)) { exit 1 }' \
	ho/ratios.tsv || fail "a ratio is not SVD 12's RMS over the row's"; ok
for r in self default-old best; do
	[ "$(grep -c "^  $r  " ho/summary.txt)" = 5 ] || fail "row $r not under the five groups"; ok
	grep -q "^$r: chainest " ho/commands.sh || fail "row $r: no command line"; ok
done
# Its wrong tables are tools/sta-wrong-table.awk's (tests/cli/paper.sh
# checks what they hold).
for w in perm1 perm2 perm3 cycled reversed; do
	awk -F '\t' -v OFS='\t' -v how=$w -f "$BP_SRC/tools/sta-wrong-table.awk" "$BP_SRC/data/stagen-table2.tsv" \
		| cmp -s - ho/work/$w.tsv || fail "wrong table $w"; ok
done
# The hinge nearest the linkage beats SVD 12 in every realisation.
awk -F '\t' '$5 == "best" && ($10 < 1 || $11 < 1) { exit 1 }' ho/ratios.tsv ||
	fail "the nearest hinge worse than SVD 12"; ok
done_ok
