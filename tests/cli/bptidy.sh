#!/bin/bash
# bptidy end to end: a three-trial kinematics stream and a stream of gait
# cycles flattened into one table that R's read.delim(comment.char = "#")
# and pandas' read_csv(sep="\t", comment="#") read as one numeric table
# (parsed here as they parse: '#' to the end of a line dropped, blank
# lines skipped, the first line the header; with pandas too when python3
# has it), the values and the trial and cycle columns right; --meta,
# --blocks for gnuplot's index; tables of other columns refused.
. "$(dirname "$0")/lib.sh"

# rparse FILE: the table R and pandas see, as "header|rows|fields|numeric
# rows": every line cut at '#', blank lines skipped.
rparse() {
	sed 's/#.*//' "$1" | awk -F '\t' 'NF == 0 || $0 ~ /^[ \t]*$/ { next }
		!h { h = 1; nf = NF; hdr = $0; next }
		{ n++; if (NF != nf) bad++; num = 1
		  for (i = 1; i <= NF; i++) if ($i !~ /^-?[0-9]+(\.[0-9]+)?([eE][-+]?[0-9]+)?$/ && $i != "NaN") num = 0
		  nnum += num }
		END { printf "%s|%d|%d|%d\n", hdr, n, bad + 0, nnum }'
}

fblgen | addnoise -q -S 1 -n 3 | gskin > kin3.tsv
bptidy kin3.tsv > tidy.tsv
grep -q '^# bonepose kinematics 1$' tidy.tsv || fail "kind"; ok
assert_eq "$(grep -c '^# end 330$' tidy.tsv)" 1 "one table of 330 rows"
assert_eq "$(grep -c '^# trial:' tidy.tsv)" 0 "no trial metadata left"
H=$(printf 'trial\tframe\ttime\tflexion\tabduction\tinternal\tanterior\tproximal\tmedial')
assert_eq "$(rparse tidy.tsv)" "$H|330|0|330" "one numeric table (R, pandas)"
# The same recipe on the stream itself: repeated headers, text rows.
rparse kin3.tsv | awk -F '|' '{ exit !($4 < $2) }' || fail "the raw stream should not parse as numbers"; ok
# The trial column and the values.
assert_eq "$(col tidy.tsv trial | uniq -c | awk '{ printf "%s:%s ", $2, $1 }')" "0:110 1:110 2:110 " "trials"
awk '/^# bonepose/ { t++ } t == 2' kin3.tsv > t1.tsv
paste <(col t1.tsv flexion) <(awk -F '\t' '!/^#/ && $1 == 1 { print $4 }' tidy.tsv) |
	awk '$1 != $2 { exit 1 }' || fail "trial 1's flexion, bit for bit"; ok
# bptidy's output is a stream: another bonepose program reads it.
errstats -q -r kin3.tsv -c flexion tidy.tsv > /dev/null 2>&1 || true
gaitevents -q -e right.foot-strike=0 tidy.tsv > /dev/null || fail "tidy output read as a stream"; ok

# Gait cycles with their side (text) and number (within the trial, both
# sides in the order they start: one key per cycle).
fblgen --cycles 3 | gskin | gaitevents -q -F -e right.foot-strike=0,110,220 -e left.foot-strike=55,165 > k.tsv
{ gaitcycles -q -s right -c flexion k.tsv; gaitcycles -q -s left -c flexion k.tsv; } > cyc.tsv
bptidy -m cycle.side,cycle.duration cyc.tsv > ct.tsv
assert_eq "$(grep -v '^#' ct.tsv | head -n 1)" "$(printf 'trial\tcycle\tcycle.side\tcycle.duration\tframe\ttime\tpercent\tflexion')" "cycle header"
assert_eq "$(grep -v '^#' ct.tsv | awk -F '\t' 'NR > 1 { print $2, $3 }' | uniq -c | awk '{ printf "%s %s %s, ", $1, $2, $3 }')" "101 0 right, 101 2 right, 101 1 left, " "cycles and sides"
assert_eq "$(col ct.tsv cycle.duration | sort -u)" "1.1" "duration column"
# R-style parsing: one table, every column numeric but the side.
assert_eq "$(sed 's/#.*//' ct.tsv | awk -F '\t' 'NF && !h { h = 1; next } NF { if ($3 != "right" && $3 != "left") b++; for (i = 1; i <= NF; i++) if (i != 3 && $i !~ /^-?[0-9.]+$/) b++ } END { print b + 0 }')" 0 "cycles parse"

# pandas, when python3 has it.
if python3 -c 'import pandas' 2>/dev/null; then
	out=$(python3 -c 'import pandas as pd
d = pd.read_csv("tidy.tsv", sep="\t", comment="#")
print(d.shape[0], d.shape[1], all(t.kind == "f" or t.kind == "i" for t in d.dtypes), sorted(d["trial"].unique()))')
	assert_eq "$out" "330 9 True [0, 1, 2]" "pandas"
else
	printf 'pandas is not installed: the pandas sub-check is skipped\n'
fi
if command -v Rscript > /dev/null; then
	out=$(Rscript -e 'd <- read.delim("tidy.tsv", comment.char = "#"); cat(nrow(d), ncol(d), all(sapply(d, is.numeric)), "\n")')
	assert_eq "$out" "330 9 TRUE " "R"
fi

# --blocks: two blank lines between tables, each with its header; gnuplot
# picks one by index.
bptidy -b kin3.tsv > blocks.tsv
assert_eq "$(grep -c '^trial	frame' blocks.tsv)" 3 "a header per block"
assert_eq "$(awk 'prev == "" && $0 == "" { n++ } { prev = $0 }' blocks.tsv; awk 'BEGIN { p = "x" } p == "" && $0 == "" { n++ } { p = $0 } END { print n }' blocks.tsv)" 2 "two double blank lines"
if command -v gnuplot > /dev/null; then
	m=$(gnuplot -e "set datafile separator '\t'; stats 'blocks.tsv' index 2 using 'frame':'trial' nooutput; print STATS_max_y, STATS_records" 2>&1 | tail -n 1)
	assert_eq "$m" "2.0 110" "gnuplot index 2"
fi

# bonepose-stream(5)'s R and pandas recipes render with their quotes.
if command -v man > /dev/null; then
	MANWIDTH=200 man -l "$BP_SRC/man/man5/bonepose-stream.5" 2> /dev/null | tr '\n' ' ' | tr -s ' ' > page.txt
	grep -qF 'read.delim(comment.char = "#")' page.txt || fail "bonepose-stream(5): the R recipe"; ok
	grep -qF 'read.delim("knee.tsv", comment.char = "#")' page.txt || fail "bonepose-stream(5): the R example"; ok
	grep -qF 'read_csv(sep="\t", comment="#")' page.txt || fail "bonepose-stream(5): the pandas recipe"; ok
fi

# Numbers are read as every program reads them (issue 20): a missing value
# in any spelling is NaN, a number stays as it was written (bit for bit);
# text, an infinity, blanks around a number are the reader's located
# errors, with --blocks too; a stats stream's label stays text.
printf '# bonepose markers 1\nframe\ttime\tA.x\tA.y\tA.z\n0\t0\tnan\t\t+5\n1\t0.01\tNAN\t1e3\t0.1000000000001\n# end 2\n' > num.tsv
assert_eq "$(bptidy num.tsv | grep '^[0-9]')" "$(printf '0\t0\t0\tNaN\tNaN\t+5\n0\t1\t0.01\tNaN\t1e3\t0.1000000000001')" "numbers as written, missing as NaN"
for v in zz inf -inf ' 12 ' 12x 0x10 1,5 1e400; do
	sed "s/^1\t0.01\tNAN\t1e3/1\t0.01\tNAN\t$v/" num.tsv > bad.tsv
	for b in "" -b; do
		expect_err 1 "bptidy: bad.tsv:4: column 'A.y': " bptidy $b bad.tsv
		grep -qF "'$v'" .err || fail "bptidy $b: the field '$v' not named: $(cat .err)"; ok
	done
done
printf '# bonepose stats 1\nlabel\ttrials\tframes\nsvd 12\t3\t330\n1e3\t1\tnan\n# end 2\n' > st.tsv
assert_eq "$(bptidy st.tsv | grep -v '^#' | sed 1d)" "$(printf '0\tsvd 12\t3\t330\n0\t1e3\t1\tNaN')" "a stats label"

# Refused: tables of other columns, a 'trial' column already.
{ cat kin3.tsv; fblgen; } > mixed.tsv
expect_err 1 "bptidy: mixed.tsv:" bptidy mixed.tsv
assert_eq "$(sed -n 's/^bptidy: mixed.tsv:[0-9]*: //p' .err)" "table 3 has 71 columns, the first table 8: the tables must have the same columns" "mixed columns"
expect_err 1 "bptidy: tidy.tsv:" bptidy tidy.tsv
grep -q "the table has a column 'trial' already" .err || fail "trial column refused"; ok
done_ok
