#!/bin/bash
# stagen end to end on a synthetic gait cycle (tools/synth-markers: a rigid
# femur, a hinged tibia, normative knee and hip curves): with --fixed the
# artifact of every marker, expressed in the true femoral frame, has the
# table's mean and SD; over a population of realisations the mean of
# those means and SDs is the table's, within the Monte Carlo error;
# landmarks, shank and other points untouched; static and mislocation;
# seeds, trials, realisations, options and bad input.
. "$(dirname "$0")/lib.sh"
TABLE=$BP_SRC/data/stagen-table2.tsv
"$BP_SRC/tools/synth-markers" > in.tsv
"$BP_SRC/tools/synth-markers" --static > static.tsv

# femstats IN OUT TABLE K: see stagen-femstats.awk.
femstats() {
	awk -F '\t' -v K="$4" -f "$BP_SRC/tests/cli/stagen-femstats.awk" "$3" "$1" "$2"
}

# unchanged_except IN OUT GLOB: every column of OUT not matching GLOB (and
# every data field) is the same text as in IN.
unchanged_except() {
	paste <(grep -v '^#' "$1") <(grep -v '^#' "$2") | awk -F '\t' -v pat="$3" '
	NR == 1 { n = NF / 2; for (i = 1; i <= n; i++) keep[i] = ($i !~ pat); next }
	{ for (i = 1; i <= n; i++) if (keep[i] && $i != $(i + n)) { print "row " NR " col " i; exit 1 } }'
}

# The twelve markers, every model and driver kind, two scales: the fixed
# pattern has the table's statistics exactly.
for model in knee hip mix; do
	for drv in shared marker; do
		for K in 1 2.5; do
			stagen -q -S 7 --fixed --model $model --drivers $drv --scale $K in.tsv > out.tsv
			set -- $(femstats in.tsv out.tsv "$TABLE" $K)
			assert_eq "$3" 36 "$model/$drv: twelve markers, three axes"
			assert_close "$1" 0 0.05 "$model/$drv/K=$K: max |mean - table|"
			assert_close "$2" 0 0.05 "$model/$drv/K=$K: max |SD - table|"
			# They agree far better than 0.05 mm: only rounding.
			assert_close "$1" 0 1e-6 "$model/$drv/K=$K: mean, exact"
			assert_close "$2" 0 1e-6 "$model/$drv/K=$K: SD, exact"
			unchanged_except in.tsv out.tsv '^(ATH|LTH|PTH)[1-4][.]' ||
				fail "$model/$drv: landmarks, shank or time changed"; ok
		done
	done
done
echo "default table, knee/shared: $(femstats in.tsv out.tsv "$TABLE" 2.5)" >&2

# The default table is found without --table, beside the programs
# (BUILD/share/bonepose, the build tree laid out as an installed one); the
# same as the explicit one, except the path the metadata records.
unset BONEPOSE_DATADIR
stagen -S 1 in.tsv > d1.tsv
assert_eq "$(sed -n 's/^# stagen.table: //p' d1.tsv | head -n 1)" \
	"$(dirname "$BP_BIN")/share/bonepose/stagen-table2.tsv" "default table beside the programs"
stagen -S 1 --table "$TABLE" in.tsv > d2.tsv
cmp -s <(grep -v '^# provenance\|^# stagen.table' d1.tsv) <(grep -v '^# provenance\|^# stagen.table' d2.tsv) \
	|| fail "default table differs from data/stagen-table2.tsv"; ok
BONEPOSE_DATADIR=$BP_SRC/data stagen -S 1 in.tsv | grep -v '^# provenance' > d3.tsv
cmp -s <(grep -v '^# provenance' d2.tsv) d3.tsv || fail "BONEPOSE_DATADIR: the table it names"; ok
# Set, the variable is the only place looked at.
mkdir empty
expect_err 1 "stagen: cannot find the data file 'stagen-table2.tsv' in BONEPOSE_DATADIR=$T/empty" \
	env BONEPOSE_DATADIR="$T/empty" stagen in.tsv

# --artifacts writes the same displacements as the femoral-frame ones.
stagen -S 3 --fixed -d marker -m mix -a in.tsv > art.tsv
stagen -S 3 --fixed -d marker -m mix in.tsv > mov.tsv
grep -q '^# bonepose artifacts 1$' art.tsv || fail "artifacts kind"; ok
assert_eq "$(col art.tsv knee | head -n 1)" "5.6" "knee driver = G&S flexion (frame 0)"
assert_eq "$(col art.tsv knee | sed -n 71p)" "58.2" "knee driver at 70 % (frame 70)"
m=$(col art.tsv ATH1.x | awk '{ s += $1; n++ } END { printf "%.6f", s / n }')
assert_close "$m" -1.7 1e-6 "artifacts output: ATH1.x mean"

# Shared drivers: every coordinate the same standardised waveform; marker
# drivers: different ones (a deforming cluster).
zcorr() { # correlation of two columns of an artifacts stream
	paste <(col "$1" "$2") <(col "$1" "$3") | awk '{ n++; a += $1; b += $2;
		aa += $1 * $1; bb += $2 * $2; ab += $1 * $2 } END {
		print (ab - a * b / n) / sqrt((aa - a * a / n) * (bb - b * b / n)) }'
}
stagen --fixed -a in.tsv > sh.tsv
assert_close "$(zcorr sh.tsv ATH1.x PTH4.z)" 1 1e-9 "shared: same waveform"
assert_close "$(zcorr sh.tsv ATH1.x knee)" 1 1e-9 "shared knee: waveform = knee flexion"
stagen --fixed -a -m hip in.tsv > shh.tsv
assert_close "$(zcorr shh.tsv LTH2.y hip)" 1 1e-9 "shared hip: waveform = hip flexion"
r=$(zcorr art.tsv ATH1.x PTH4.z)
awk -v r="$r" 'BEGIN { exit !(r < 0.99 && r > -0.99) }' || fail "marker drivers: waveforms differ ($r)"; ok
# Hip driver: the femur's sagittal angle; synth-markers swings it by the
# normative hip flexion about lab Z (plus fixed 3 and 5 deg tilts).
h0=$(col shh.tsv hip | head -n 1)
assert_close "$h0" 35.8 0.5 "hip driver at frame 0"

# Reproducible: same seed same bytes (also in another locale); other seed
# other bytes; the fixed pattern with shared drivers needs no seed, a
# population always one (chosen and said when not given).
for p in --fixed ""; do
	for d in marker shared; do
		stagen -S 11 $p -d $d -m mix in.tsv > a.tsv
		LC_ALL=de_DE.UTF-8 stagen -S 11 $p -d $d -m mix in.tsv > b.tsv
		cmp -s a.tsv b.tsv || fail "$p $d: same seed, different bytes"; ok
		stagen -S 12 $p -d $d -m mix in.tsv > c.tsv
		if [ "$p$d" = --fixedshared ]; then
			cmp -s <(grep -v '^# provenance' a.tsv) <(grep -v '^# provenance' c.tsv) \
				|| fail "fixed shared drivers depend on the seed"; ok
		else
			cmp -s a.tsv c.tsv && fail "$p $d: another seed, same bytes"; ok
			grep -q '^# stagen.seed: 11$' a.tsv || fail "$p $d: seed recorded"; ok
		fi
	done
done
stagen --fixed in.tsv 2> e.txt > /dev/null
[ ! -s e.txt ] || fail "fixed shared drivers: no seed note expected ($(cat e.txt))"; ok
stagen in.tsv 2> e.txt > /dev/null
grep -q '^stagen: no --seed given: using --seed [0-9]*$' e.txt || fail "population: the seed chosen is said ($(cat e.txt))"; ok

# Trials: --trials N, derived seeds; a multi-table stream is processed
# table by table, trial k the same as computed alone.
stagen -S 5 --fixed -d marker -n 3 in.tsv > t3.tsv
assert_eq "$(grep -c '^# bonepose markers 1' t3.tsv)" 3 "three tables"
assert_eq "$(grep '^# trial:' t3.tsv | tr '\n' ' ')" "# trial: 0 # trial: 1 # trial: 2 " "trial numbers"
stagen -S 5 --fixed -d marker --first-trial 2 in.tsv | grep -v '^# provenance' > alone.tsv
awk '/^# bonepose/ { t++ } t == 3' t3.tsv | grep -v '^# provenance' > third.tsv
cmp -s alone.tsv third.tsv || fail "trial 2 differs when computed alone"; ok
addnoise -S 1 -n 2 --sd 0 in.tsv > two.tsv
stagen -S 5 --fixed -d marker two.tsv > two-out.tsv
assert_eq "$(grep -c '^# end 101$' two-out.tsv)" 2 "multi-table input"
awk '/^# bonepose/ { t++ } t == 2' two-out.tsv | grep -v '^# provenance' | grep -v '^# addnoise' > t2.tsv
stagen -S 5 --fixed -d marker --first-trial 1 in.tsv | grep -v '^# provenance' | grep -v '^# trial' > t2b.tsv
diff <(grep -v '^# trial' t2.tsv) t2b.tsv > /dev/null || fail "trial 1 from '# trial:' metadata"; ok

# The population (the default): over 1000 realisations the mean of every
# coordinate's cycle mean and cycle SD is the table's within 4.5 Monte
# Carlo standard errors (72 comparisons; a log-normal amplitude without
# its -S^2/2 would put the SDs 6.7 % high, 5.6 standard errors), while a
# single realisation's SDs range over a factor of several; with no spread
# every realisation has the table's statistics exactly.
popstats() { awk -F '\t' -f "$BP_SRC/tests/cli/stagen-popstats.awk" "$TABLE" "$1"; }
# (these two runs are statistics: under BP_VALGRIND the program itself,
# not its wrapper; the runs below check the same code's memory)
for dm in marker/mix shared/knee; do
	"$BP_BIN/stagen" -q -S 21 -d ${dm%/*} -m ${dm#*/} -a -n 1000 in.tsv > pop.tsv
	read -r nt nc z rel rmin rmax < <(popstats pop.tsv)
	assert_eq "$nt $nc" "1000 36" "$dm population: trials, coordinates"
	assert_close "$z" 0 4.5 "$dm population: largest |z| of the means and SDs against Table 2"
	awk -v a="$rmin" -v b="$rmax" 'BEGIN { exit !(a < 0.6 && b > 1.6) }' \
		|| fail "$dm population: ATH1.x's SD does not vary between realisations ($rmin to $rmax)"; ok
done
stagen -q -S 21 -d marker -m mix -a -n 20 --spread subject=0,coord=0,offset=0 in.tsv > pop0.tsv
read -r nt nc z rel rmin rmax < <(popstats pop0.tsv)
assert_close "$rel" 0 1e-4 "no spread: every SD the table's"
assert_eq "$rmin $rmax" "1.0000 1.0000" "no spread: ATH1.x's SD the table's in every realisation"
# Realisations: --realisation-trials T gives T trials each; the trials of
# one realisation have the same artifacts, the next realisation others,
# and trial k is the same computed alone.
stagen -q -S 4 -d marker -a -n 5 -R 2 in.tsv > r2.tsv
assert_eq "$(grep '^# realisation:' r2.tsv | tr '\n' ' ')" \
	"# realisation: 0 # realisation: 0 # realisation: 1 # realisation: 1 # realisation: 2 " "realisation numbers"
tab() { awk -v k="$2" '/^# bonepose/ { t++ } t == k && !/^#/' "$1"; }
cmp -s <(tab r2.tsv 1) <(tab r2.tsv 2) || fail "the two trials of realisation 0 differ"; ok
cmp -s <(tab r2.tsv 2) <(tab r2.tsv 3) && fail "realisations 0 and 1 have the same artifacts"; ok
stagen -q -S 4 -d marker -a -R 2 --first-trial 3 in.tsv > r2b.tsv
cmp -s <(tab r2.tsv 4) <(tab r2b.tsv 1) || fail "trial 3 differs computed alone"; ok
# Shared drivers: within a realisation every coordinate follows the same
# waveform (correlation 1), shaped (not the knee flexion itself), and its
# sign is drawn per realisation; marker drivers: one waveform each.
stagen -q -S 8 -a -n 40 in.tsv > sh40.tsv
stagen -q -S 8 -a -n 40 --spread shape=0 in.tsv > sh40s.tsv
stagen -q -S 8 -a -n 40 -d marker -m mix in.tsv > mk40.tsv
# corrs FILE A B: the correlation of columns A and B in every table
corrs() { awk -F '\t' -v A="$2" -v B="$3" '/^# end/ { print (ab - a * b / n) / sqrt((aa - a * a / n) * (bb - b * b / n)); n = a = b = aa = bb = ab = 0; h = 0; next }
	/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
	{ x = $c[A]; y = $c[B]; n++; a += x; b += y; aa += x * x; bb += y * y; ab += x * y }' "$1"; }
corrs sh40.tsv ATH1.x PTH4.z | awk '{ if ($1 < 1 - 1e-9) bad++ } END { exit bad > 0 || NR != 40 }' \
	|| fail "shared: a realisation whose coordinates do not share the waveform"; ok
corrs sh40.tsv ATH1.x knee | awk '{ if ($1 > -0.999 && $1 < 0.999) s++ } END { exit s < 20 }' \
	|| fail "shared: the waveforms are not shaped"; ok
corrs sh40s.tsv ATH1.x knee | awk '{ if ($1 > 1 - 1e-9) p++; else if ($1 < -1 + 1e-9) m++ } END { exit !(p + m == 40 && p > 5 && m > 5) }' \
	|| fail "shared, no shape: the waveform is +- the knee flexion, its sign drawn per realisation"; ok
corrs mk40.tsv ATH1.x PTH4.z | awk '{ if ($1 > -0.99 && $1 < 0.99) d++ } END { exit d < 30 }' \
	|| fail "marker drivers: the coordinates share waveforms"; ok
grep -q '^# stagen.pattern: population: amplitude log-SD 0.3 (realisation), 0.2 (coordinate); offset SD 0.5 table SD; shape SD 0.3; 1 trial a realisation$' sh40.tsv \
	|| fail "the population's spreads recorded"; ok

# Static: no artifact, the stream passes unchanged.
stagen --static static.tsv > st.tsv
unchanged_except static.tsv st.tsv '^$' || fail "static changed"; ok
grep -q '^# stagen.static:' st.tsv || fail "static metadata"; ok
# A static (one-frame) stream without --static is refused with a hint.
expect_err 1 "stagen: static.tsv:" stagen -S 1 static.tsv
grep -q 'use --static' "$T/.err" || fail "static hint"; ok

# Mislocation: LE and ME rotated about Y_f by DEG, FH, O_f and the
# epicondylar distance kept; Z_f turned by DEG towards anterior (+X_f) =
# the femoral frame rotated internally (right leg).
stagen --static --mislocate 5 static.tsv > ml.tsv
unchanged_except static.tsv ml.tsv '^(LE|ME)[.]' || fail "mislocate moves only LE, ME"; ok
read -r ang dist dmid < <(paste <(grep -v '^#' static.tsv) <(grep -v '^#' ml.tsv) | awk -F '\t' '
	NR == 1 { n = NF / 2; for (i = 1; i <= n; i++) c[$i] = i; next }
	{ for (k = 0; k < 3; k++) { le0[k] = $(c["LE.x"] + k); me0[k] = $(c["ME.x"] + k)
		le1[k] = $(n + c["LE.x"] + k); me1[k] = $(n + c["ME.x"] + k) } }
	END { # synth-markers static: femur frame = Rx(3) Ry(5) of the lab axes
		d = atan2(0, -1) / 180
		# Z_f and X_f of the true frame (columns 3 and 1 of Rx(3 deg) Ry(5 deg))
		zf[0] = sin(5*d); zf[1] = -sin(3*d)*cos(5*d); zf[2] = cos(3*d)*cos(5*d)
		xf[0] = cos(5*d); xf[1] = sin(3*d)*sin(5*d); xf[2] = -cos(3*d)*sin(5*d)
		for (k = 0; k < 3; k++) { a[k] = le1[k] - me1[k]; b[k] = le0[k] - me0[k] }
		ax = a[0]*xf[0] + a[1]*xf[1] + a[2]*xf[2]; az = a[0]*zf[0] + a[1]*zf[1] + a[2]*zf[2]
		printf "%.9f %.9f %.9f\n", atan2(ax, az) / d,
			sqrt(a[0]^2+a[1]^2+a[2]^2) - sqrt(b[0]^2+b[1]^2+b[2]^2),
			sqrt((le1[0]+me1[0]-le0[0]-me0[0])^2 + (le1[1]+me1[1]-le0[1]-me0[1])^2 + (le1[2]+me1[2]-le0[2]-me0[2])^2) }')
assert_close "$ang" 5 1e-6 "mislocate +5: Z_f turned 5 deg towards X_f"
assert_close "$dist" 0 1e-6 "mislocate keeps |LE - ME|"
assert_close "$dmid" 0 1e-6 "mislocate keeps O_f"
stagen --static --mislocate -5 static.tsv > mlm.tsv
read -r ang < <(paste <(grep -v '^#' static.tsv) <(grep -v '^#' mlm.tsv) | awk -F '\t' '
	NR == 1 { n = NF / 2; for (i = 1; i <= n; i++) c[$i] = i; next }
	{ d = atan2(0, -1) / 180
	  ax = ($(n+c["LE.x"]) - $(n+c["ME.x"])) * cos(5*d) - ($(n+c["LE.z"]) - $(n+c["ME.z"])) * cos(3*d) * sin(5*d) + ($(n+c["LE.y"]) - $(n+c["ME.y"])) * sin(3*d)*sin(5*d)
	  az = ($(n+c["LE.x"]) - $(n+c["ME.x"])) * sin(5*d) + ($(n+c["LE.z"]) - $(n+c["ME.z"])) * cos(3*d) * cos(5*d) - ($(n+c["LE.y"]) - $(n+c["ME.y"])) * sin(3*d)*cos(5*d)
	  printf "%.9f\n", atan2(ax, az) / d }')
assert_close "$ang" -5 1e-6 "mislocate -5"

# Bad options and input.
expect_err 2 "stagen: --mislocate applies to the static" stagen --mislocate 5 in.tsv
expect_err 2 "stagen: --model: unknown 'elbow' (knee, hip or mix)" stagen --model elbow in.tsv
expect_err 2 "stagen: --drivers: unknown 'x' (shared or marker)" stagen --drivers x in.tsv
expect_err 2 "stagen: invalid number 'x' for --scale" stagen --scale x in.tsv
expect_err 2 "stagen: --weight needs" stagen --weight 0.3 in.tsv
expect_err 2 "stagen: --weight needs --fixed" stagen --weight 0.3 -m mix in.tsv
expect_err 2 "stagen: --realisation-trials and --spread describe the population" \
	stagen --fixed --spread shape=0 in.tsv
expect_err 2 "stagen: --spread: unknown 'size' (subject, coord, offset or shape)" \
	stagen --spread size=1 in.tsv
expect_err 2 "stagen: --spread: 'shape=-1' is not NAME=W with W >= 0" stagen --spread shape=-1 in.tsv
expect_err 2 "stagen: --spread: shape=11 is beyond 10" stagen --spread shape=11 in.tsv
expect_err 2 "stagen: --realisation-trials 0 is out of range" stagen -R 0 in.tsv
expect_err 1 "stagen: nosuch.tsv:" stagen --table nosuch.tsv in.tsv
printf '# bonepose artifacts-table 1\nmarker\tx.mean\tx.sd\ty.mean\ty.sd\tz.mean\tz.sd\nATH1\t1\t-2\t0\t0\t0\t0\n# end 1\n' > badtab.tsv
expect_err 1 "stagen: badtab.tsv:3: marker 'ATH1'" stagen --table badtab.tsv in.tsv
printf '# bonepose artifacts-table 1\nmarker\tx.mean\tx.sd\ty.mean\ty.sd\n# end 0\n' > badtab2.tsv
expect_err 1 "stagen: badtab2.tsv:2: required column 'z.mean' missing" stagen --table badtab2.tsv in.tsv
cut -f 1-38 in.tsv > notib.tsv
expect_err 1 "stagen: notib.tsv:" stagen -S 1 notib.tsv
grep -q "landmark 'LE'\|landmark 'FH'\|landmark 'MC'" "$T/.err" || fail "missing landmark named ($(cat "$T/.err"))"; ok
printf '# bonepose kinematics 1\nframe\n0\n# end 1\n' > kin.tsv
expect_err 1 "stagen: kin.tsv:1: expected a 'markers' stream" stagen -S 1 kin.tsv
need_full "stagen -o /dev/full" && expect_err 1 "stagen: write error" stagen -S 1 -o "$FULL" in.tsv
# A frame without the femoral landmarks: thigh markers NaN, warning, goes on.
awk -F '\t' -v OFS='\t' '/^#/ { print; next } !h { h = 1; for (i = 1; i <= NF; i++) if ($i == "FH.x") c = i; print; next }
	{ if ($1 == 50) $c = "NaN"; print }' in.tsv > hole.tsv
stagen -S 1 hole.tsv > hole-out.tsv 2> hole.err
grep -q 'stagen: hole.tsv:56: warning: femur pose' hole.err || fail "located warning ($(cat hole.err))"; ok
assert_eq "$(col hole-out.tsv ATH1.x | sed -n 51p)" NaN "unsolvable frame: NaN"
assert_eq "$(col hole-out.tsv MC.x | sed -n 51p)" "$(col in.tsv MC.x | sed -n 51p)" "shank kept there"
stagen --help | grep -q '^Usage: stagen' || fail "--help"; ok
stagen --version | grep -q '^stagen (bonepose) ' || fail "--version"; ok
done_ok
