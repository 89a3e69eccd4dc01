#!/bin/bash
# chainest: femur and tibia through a knee model.  Noise-free: free equals
# poseest --method svd on each segment to 1e-9 mm, and each model recovers
# exactly a truth it can represent (landmarks 1e-6 mm, kinematics 1e-6
# deg); the functional and calibrated hinge axes within 0.5 deg under 1 mm
# of noise; a rigid change of the laboratory frame moves the landmarks
# with it; missing markers are left out and a degenerate frame is NaN with
# a warning, the later frames unaffected; parameters saved and read back
# give the same bytes; the whole pipeline with every model; the artifact
# table's weights (one per marker as --weights, the shank's noise SD as
# --shank-weight, per femoral axis different from both); the trial's own
# weights (the default on a calibration, better than none, reported, off
# with explicit weights, a wrong prior given way), --calib-frames; usage
# errors.
. "$(dirname "$0")/lib.sh"
KIN="flexion abduction internal anterior proximal medial"
LM="FH.x FH.y FH.z LE.x LE.y LE.z ME.x ME.y ME.z MC.x MC.y MC.z LC.x LC.y LC.z MM.x MM.y MM.z LM.x LM.y LM.z"
fblgen --static > static.tsv

# ---- free is two single-segment SVD fits --------------------------------
fblgen | addnoise -q --seed 3 --points '*' | stagen -q --seed 5 --drivers marker > noisy.tsv
chainest --joint free -s static.tsv noisy.tsv > free.tsv
poseest -s static.tsv -m svd -c 'ATH*,LTH*,PTH*' noisy.tsv \
	| poseest -s static.tsv -m svd -g tibia -c shank > svd.tsv
assert_close "$(maxabsdiff free.tsv svd.tsv $LM)" 0 1e-9 "free vs poseest --method svd"

# ---- noise-free: each model recovers a truth it can represent -----------
# exact TRUTH-OPTIONS -- CHAINEST-OPTIONS
exact() {
	local t=() name
	while [ "$1" != -- ]; do t+=("$1"); shift; done; shift
	name=$(printf '%s' "$*" | tr -c 'a-z0-9' _)
	fblgen "${t[@]}" > truth.$name.tsv
	gskin truth.$name.tsv > kin0.$name.tsv
	chainest "$@" -s static.tsv truth.$name.tsv > est.$name.tsv 2> err.$name.txt
	[ ! -s err.$name.txt ] || fail "$*: messages: $(head -n 3 err.$name.txt)"; ok
	assert_close "$(maxabsdiff truth.$name.tsv est.$name.tsv $LM)" 0 1e-6 "$* landmarks"
	gskin est.$name.tsv > kin.$name.tsv
	assert_close "$(maxabsdiff kin0.$name.tsv kin.$name.tsv $KIN)" 0 1e-6 "$* kinematics"
}
par() { # FILE MODEL NAMES VALUES
	printf '# bonepose kneeparams 1\n# model: %s\n%s\n%s\n# end 1\n' "$2" "$3" "$4" > "$1"
}
par hinge.tsv hinge $'cx\tcy\tcz\tux\tuy\tuz' $'-9.1\t-18.8\t1.6\t0.173648178\t0\t0.984807753'
par centre.tsv spherical $'cx\tcy\tcz' $'-9.1\t-18.8\t1.6'
par ucentre.tsv universal $'cx\tcy\tcz' $'-9.1\t-18.8\t1.6'
exact -- --joint free
exact -- --joint linkage
exact -- --joint linkage --static-flexion 0
exact --knee hinge -- --joint hinge --params hinge.tsv
exact --knee hinge -- --joint hinge --axis functional
exact --knee spherical -- --joint spherical --params centre.tsv
exact --knee spherical --rotation 0 -- --joint universal --params ucentre.tsv
# The linkage's flexion at the static is found, not assumed (it is 0).
chainest -v --joint linkage -s static.tsv truth.__joint_linkage.tsv 2>&1 >/dev/null \
	| grep -q 'static flexion 0.0000 deg' || fail "linkage: static flexion"; ok

# ---- the functional and calibrated axes under 1 mm of noise -------------
fblgen --knee hinge --cycles 3 | addnoise -q --seed 7 --points '*' > hnoisy.tsv
angle() { # PARAMS-FILE: the largest angle (deg) of its axes from the truth
	awk -F '\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
	{ d = $(c["ux"]) * 0.173648178 + $(c["uz"]) * 0.984807753; if (d > 1) d = 1
	  a = atan2(sqrt(1 - d * d), d) * 45 / atan2(1, 1); if (a > m) m = a }
	END { printf "%.6f\n", m }' "$1"
}
for how in functional calibrate; do
	chainest -q --joint hinge --axis $how --save-params $how.tsv -s static.tsv hnoisy.tsv > /dev/null
	assert_close "$(angle $how.tsv)" 0 0.5 "--axis $how: the axis"
done
# The calibration's standard errors in '# chainest.knee:' are those saved
# with --save-params (se1, se2, ...), one per parameter, each as %.3g:
# a centre's three were printed with a '0' after the third ("0.795" as
# "0.7950", "nan" as "nan0").  (A hinge on this spherical knee has
# standard errors of degrees, beyond the default --max-se, which would
# refuse it and save NaN: --max-se keeps it.)
fblgen --knee spherical --cycles 2 | addnoise -q --seed 7 --points '*' > snoisy.tsv
for j in spherical universal hinge; do
	chainest -q --joint $j --axis calibrate --max-se 20,20 --save-params se-$j.tsv -s static.tsv snoisy.tsv > se-$j.out
	want=$(awk -F '\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) if ($i ~ /^se[0-9]$/) c[++n] = i; h = 1; next }
		{ for (k = 1; k <= n; k++) s = s sprintf(" %.3g", $(c[k])); print "se" s }' se-$j.tsv)
	unit="(mm)"; [ $j = hinge ] && unit="(rad, rad, mm, mm)"
	got=$(sed -n 's/^# chainest\.knee: .* frames, \(se .*\)$/\1/p' se-$j.out)
	assert_eq "$got" "$want $unit" "$j: the standard errors in the metadata"
done
# Saved and read back: the same estimates, to the 9 decimals of the
# parameters' file (1e-9 of the axis, a few 1e-7 mm over 400 mm), with
# the same weights (the file holds the knee's parameters, not the weights
# that a trial's own weighting finds).
chainest -q --joint hinge --axis calibrate --trial-weights off --save-params c0.tsv \
	-s static.tsv hnoisy.tsv > a.tsv
chainest -q --joint hinge --params c0.tsv -s static.tsv hnoisy.tsv > b.tsv
assert_close "$(maxabsdiff a.tsv b.tsv $LM)" 0 1e-6 "--params of --save-params"
# A trial whose knee stays as in the static determines no axis: the calibration is
# refused (the start kept) with a warning.
printf '# bonepose pattern 1\ncycle\tknee\thip\n0\t0\t10\n25\t0\t10\n50\t0\t10\n75\t0\t10\n100\t0\t10\n# end 5\n' > still.pat
fblgen --pattern still.pat --cycles 2 | addnoise -q --seed 2 --points '*' > still.tsv
chainest --joint hinge --axis calibrate --start static -s static.tsv still.tsv > /dev/null 2> still.err
grep -q 'warning: calibration: standard errors .* beyond --max-se' still.err || fail "a still trial: no warning ($(head -n 1 still.err))"; ok

# ---- a rigid change of the laboratory frame -----------------------------
# rigid FILE: every point turned by 30 deg about (1, 2, 3) and moved.
rigid() {
	awk -F '\t' -v OFS='\t' 'BEGIN { a = 30 * atan2(1, 1) / 45; n = sqrt(14); x = 1 / n; y = 2 / n; z = 3 / n
		c = cos(a); s = sin(a); t = 1 - c
		R[1,1] = t*x*x + c; R[1,2] = t*x*y - s*z; R[1,3] = t*x*z + s*y
		R[2,1] = t*x*y + s*z; R[2,2] = t*y*y + c; R[2,3] = t*y*z - s*x
		R[3,1] = t*x*z - s*y; R[3,2] = t*y*z + s*x; R[3,3] = t*z*z + c; T[1] = 100; T[2] = -2000; T[3] = 350 }
	/^#/ { print; next }
	!h { for (i = 1; i <= NF; i++) if ($i ~ /\.x$/) X[i] = 1; h = 1; print; next }
	{ for (i in X) { p1 = $i; p2 = $(i + 1); p3 = $(i + 2)
		for (k = 1; k <= 3; k++) v[k] = R[k,1] * p1 + R[k,2] * p2 + R[k,3] * p3 + T[k]
		$i = sprintf("%.9f", v[1]); $(i + 1) = sprintf("%.9f", v[2]); $(i + 2) = sprintf("%.9f", v[3]) }
	  print }' "$1"
}
rigid static.tsv > static.r.tsv
rigid hnoisy.tsv > hnoisy.r.tsv
for j in spherical hinge linkage; do
	chainest -q --joint $j -s static.tsv hnoisy.tsv | gskin -q > k1.$j.tsv
	chainest -q --joint $j -s static.r.tsv hnoisy.r.tsv | gskin -q > k2.$j.tsv
	assert_close "$(maxabsdiff k1.$j.tsv k2.$j.tsv $KIN)" 0 1e-6 "$j: a rigid change of the laboratory"
done

# ---- missing markers and degenerate frames ------------------------------
# blank FILE COLS ROWS: the named columns NaN in the data rows listed.
blank() {
	awk -F '\t' -v OFS='\t' -v cols="$2" -v rows="$3" 'BEGIN { nc = split(cols, C, ","); nr = split(rows, Rw, ",")
		for (i = 1; i <= nr; i++) W[Rw[i]] = 1 }
	/^#/ { print; next }
	!h { for (i = 1; i <= NF; i++) for (k = 1; k <= nc; k++) if ($i ~ "^" C[k] "\\.") B[i] = 1; h = 1; print; next }
	{ n++; if (n in W) for (i in B) $i = "NaN"; print }' "$1"
}
chainest -q --joint hinge -s static.tsv hnoisy.tsv > full.tsv
blank hnoisy.tsv ATH1,PSH1 5,6 > miss.tsv
chainest --joint hinge -s static.tsv miss.tsv > miss.out 2> miss.err
[ ! -s miss.err ] || fail "missing markers: messages $(head -n 2 miss.err)"; ok
[ "$(col miss.out FH.x | sed -n 5p)" != NaN ] || fail "a frame with two markers missing is NaN"; ok
# Every shank marker missing: no knee coordinate; the frame is NaN with a
# warning, and the next frames are those of the full run.
blank hnoisy.tsv ASH1,LSH1,LSH2,PSH1 10 > deg.tsv
chainest --joint hinge -s static.tsv deg.tsv > deg.out 2> deg.err
grep -q 'frame 9: .*too few' deg.err || fail "degenerate frame: no warning ($(head -n 1 deg.err))"; ok
[ "$(col deg.out MC.x | sed -n 10p)" = NaN ] || fail "degenerate frame not NaN"; ok
# (The next frame starts again from single-segment fits, so it converges
# to the same solution within the solver's 1e-6 mm, not to the bit.)
after=$(for c in $LM; do paste <(col deg.out $c | sed -n '11,$p') <(col full.tsv $c | sed -n '11,$p'); done |
	awk '{ d = $1 - $2; if (d < 0) d = -d; if (d > m || $1 != $1 + 0) m = ($1 != $1 + 0) ? 1e300 : d } END { printf "%.3g\n", m }')
assert_close "$after" 0 1e-5 "frames after the degenerate one"

# ---- optional streams ---------------------------------------------------
chainest -q --joint hinge --params hinge.tsv -s static.tsv -p pose.tsv -J coords.tsv -R res.tsv hnoisy.tsv > /dev/null
for f in pose coords res; do [ -s $f.tsv ] || fail "no $f stream"; ok; done
[ "$(col coords.tsv knee.angle | wc -l)" = "$(col hnoisy.tsv frame | wc -l)" ] || fail "coords rows"; ok
col res.tsv ATH1.res | awk '$1 != $1 + 0 || $1 < 0 || $1 > 10 { exit 1 }' || fail "residuals"; ok

# ---- the whole pipeline with every model --------------------------------
fblgen | gskin > nominal.tsv
for j in free spherical universal hinge linkage; do
	for a in static functional calibrate; do
		case $j:$a in free:[fc]*|linkage:[fc]*) continue ;; esac
		case $j:$a in universal:[fc]*|spherical:[fc]*) q=-q ;; *) q= ;; esac
		# (free and linkage have no axis to take: --axis is refused)
		ax="--axis $a"; case $j in free|linkage) ax= ;; esac
		fblgen | addnoise -q --seed 1 --points 'ATH*,LTH*,PTH*' | stagen -q --seed 2 \
			| chainest $q --joint $j $ax -s static.tsv | gskin | errstats -q -r nominal.tsv > e.tsv \
			|| fail "pipeline $j $a"
		col e.tsv flexion.rms | awk '$1 != $1 + 0 || $1 > 10 { exit 1 }' || fail "pipeline $j $a: flexion RMS"; ok
	done
done

# ---- weights from an artifact table ---------------------------------------
# One weight per marker (--sta-isotropic) is --weights with 1 / (1 +
# the mean of the three variances), or of the mean squares with
# --sta-mean; the shank's noise SD s is --shank-weight 1 / s^2 (its
# markers are not in the table); the weights per femoral axis differ from
# both.
tab=$BP_SRC/data/stagen-table2.tsv
fblgen | addnoise -q --seed 4 --points 'ATH*,LTH*,PTH*' | stagen -q --seed 6 --drivers marker > wtrial.tsv
for mean in 0 1; do
	wl=$(awk -F '\t' -v m=$mean '/^#/ || $1 == "marker" { next }
		{ v = ($3 * $3 + $5 * $5 + $7 * $7) / 3; if (m) v += ($2 * $2 + $4 * $4 + $6 * $6) / 3
		  printf "%s%s=%.17g", n++ ? "," : "", $1, 1 / (1 + v) }' "$tab")
	opt=; [ $mean = 1 ] && opt=--sta-mean
	chainest -s static.tsv --sta-weights default --sta-isotropic $opt wtrial.tsv > wiso.tsv
	chainest -s static.tsv --weights "$wl" wtrial.tsv > wlist.tsv
	assert_close "$(maxabsdiff wiso.tsv wlist.tsv $LM)" 0 1e-6 "--sta-isotropic $opt vs --weights"
done
chainest -s static.tsv --sta-weights default --shank-noise-sd 0.1 wtrial.tsv > wsd.tsv
chainest -s static.tsv --sta-weights default -W 100 wtrial.tsv > wW.tsv
assert_close "$(maxabsdiff wsd.tsv wW.tsv $LM)" 0 1e-6 "--shank-noise-sd 0.1 vs --shank-weight 100"
chainest -s static.tsv --sta-weights default wtrial.tsv > waxis.tsv
chainest -s static.tsv --sta-weights default --sta-isotropic wtrial.tsv > wiso.tsv
maxabsdiff waxis.tsv wiso.tsv $LM | awk '$1 > 0.01 { f = 1 } END { exit !f }' \
	|| fail "weights per femoral axis should differ from one weight per marker"; ok
# An option that would do nothing in the combination given is a usage
# error naming what it needs ('--noise-sd' without '--sta-weights' was
# ignored; '--weights A=1,A=2' used the last).
expect_err 2 "chainest: --sta-mean qualifies --sta-weights, which is not given" chainest --sta-mean -s static.tsv
expect_err 2 "chainest: --noise-sd qualifies --sta-weights, which is not given" chainest --noise-sd 2 -s static.tsv
expect_err 2 "chainest: --shank-noise-sd qualifies --sta-weights, which is not given" chainest --shank-noise-sd 2 -s static.tsv
expect_err 2 "chainest: --weights names 'ATH1' twice" chainest --weights ATH1=1,LTH1=3,ATH1=2 -s static.tsv
expect_err 2 "chainest: --start applies to --axis=calibrate only" chainest --start static -s static.tsv
for o in "--max-se 1,2" "--calib-iter 5" "--calib-xtol 1e-3" "--calib-method nested"; do
	expect_err 2 "chainest: ${o%% *} applies to --axis=calibrate only" chainest $o --axis functional -s static.tsv
done
expect_err 2 "chainest: --axis=static: the free model has no axis or centre" chainest --joint free --axis static -s static.tsv
expect_err 2 "chainest: --axis=static: the linkage model has no axis or centre" chainest --joint linkage --axis static -s static.tsv
expect_err 2 "chainest: --max-iter: --joint=free is solved in closed form" chainest --joint free --max-iter 5 -s static.tsv
expect_err 2 "chainest: --xtol: --joint=free is solved in closed form" chainest --joint free --sta-weights default --sta-isotropic --xtol 1e-3 -s static.tsv
# ... and where they do something, they are taken: --noise-sd changes the
# weights of --sta-weights, --xtol the free model weighted per axis.
chainest -q --sta-weights default -s static.tsv wtrial.tsv > n1.tsv
chainest -q --sta-weights default --noise-sd 3 -s static.tsv wtrial.tsv > n3.tsv
d=$(maxabsdiff n1.tsv n3.tsv $LM)
awk -v d="$d" 'BEGIN { exit !(d > 1e-6) }' || fail "--noise-sd 3 changes nothing ($d mm)"; ok
chainest -q --joint free --sta-weights default --xtol 1e-3 -s static.tsv wtrial.tsv > x1.tsv
chainest -q --joint free --sta-weights default -s static.tsv wtrial.tsv > x0.tsv
d=$(maxabsdiff x0.tsv x1.tsv $LM)
awk -v d="$d" 'BEGIN { exit !(d > 0) }' || fail "--xtol changes nothing for free weighted per axis"; ok

# ---- weights from the trial itself ----------------------------------------
# The default on a calibration: the trial's weights, reported; none with
# --trial-weights=off or explicit weights, whose outputs are those of the
# option alone; --trial-weights=on reads a streamed source whole.  On
# the paper's configuration (one realisation of marker-specific drivers,
# 5 noise draws) the trial's weights, with the artifact model or
# without, lower both pooled RMS errors of the calibrated hinge to less
# than 0.6 of the unweighted default's before them (measured: 0.40 and
# 0.38; 0.39 and 0.54 with the model).
fblgen | stagen -q --seed 5007 --drivers marker --model mix |
	addnoise -q --seed 105007 --trials 5 --points 'ATH*,LTH*,PTH*' > ttrial.tsv
fblgen | gskin > tnominal.tsv
pooled() { # KINEMATICS: mean over the trials of the pooled rotation and translation RMS
	errstats -q --nominal tnominal.tsv "$1" | awk -F '\t' '/^#/ { next }
	!h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
	$(c["trial"]) != "NaN" { r += sqrt(($(c["flexion.rms"])^2 + $(c["abduction.rms"])^2 + $(c["internal.rms"])^2) / 3)
		t += sqrt(($(c["anterior.rms"])^2 + $(c["proximal.rms"])^2 + $(c["medial.rms"])^2) / 3); n++ }
	END { printf "%.4f %.4f\n", r / n, t / n }'
}
for m in off mean angles; do
	case $m in off) o="--trial-weights off" ;; *) o="--trial-model $m" ;; esac
	chainest -q -s static.tsv --thigh thigh12 --axis calibrate $o ttrial.tsv > tw.$m.tsv
	gskin -q tw.$m.tsv > twk.$m.tsv
done
grep -q '^# chainest.weights: from the trial: [0-9] rounds, model mean, shank SD' tw.mean.tsv ||
	fail "the default: no '# chainest.weights:' line"; ok
grep -q '^# chainest.weights:' tw.off.tsv && fail "--trial-weights off: a weights line"; ok
e_off=$(pooled twk.off.tsv) e_mean=$(pooled twk.mean.tsv) e_ang=$(pooled twk.angles.tsv)
awk -v a="$e_off" -v b="$e_mean" -v c="$e_ang" 'BEGIN { split(a, x, " "); split(b, y, " "); split(c, z, " ")
	exit !(y[1] < 0.6 * x[1] && y[2] < 0.6 * x[2] && z[1] < 0.6 * x[1] && z[2] < 0.6 * x[2]) }' ||
	fail "the trial's weights: RMS off $e_off, mean $e_mean, angles $e_ang (deg, mm)"; ok
chainest -q -s static.tsv --thigh thigh12 --axis calibrate --sta-weights default ttrial.tsv > tx1.tsv
chainest -q -s static.tsv --thigh thigh12 --axis calibrate --sta-weights default --trial-weights off ttrial.tsv > tx2.tsv
cmp -s <(grep -v '^# provenance' tx1.tsv) <(grep -v '^# provenance' tx2.tsv) ||
	fail "explicit weights: the trial's weights are not off"; ok
chainest -q -s static.tsv --thigh thigh12 --trial-weights on ttrial.tsv > ton.tsv
grep -q '^# chainest.weights: from the trial' ton.tsv || fail "--trial-weights on: no weights line"; ok
# A wrong table as a prior gives way to the trial: its weight is small.
awk -F '\t' -v OFS='\t' '/^#/ || $1 == "marker" { print; next }
	{ t = $3; $3 = $5; $5 = $7; $7 = t; print }' "$tab" > cycled.tsv
chainest -q -s static.tsv --thigh thigh12 --axis calibrate --sta-prior cycled.tsv ttrial.tsv > tp.tsv
w=$(grep '^# chainest.weights:' tp.tsv | head -n 1 | sed "s/.*the table's weight \([^;]*\);.*/\1/")
assert_close "$w" 0 0.2 "a cycled table's weight as a prior"
# --calib-frames: a long trial is fitted on every k-th frame.
fblgen --cycles 30 | addnoise -q --seed 8 --points '*' > long.tsv
chainest -q -s static.tsv --axis calibrate --calib-frames 300 -S lp.tsv long.tsv > /dev/null
assert_eq "$(col lp.tsv frames)" 300 "--calib-frames 300 of 3300 frames"
assert_eq "$(col lp.tsv cycles)" 20 "the standard errors' blocks: 20 of the 30 cycles' groups"

# ---- usage errors -------------------------------------------------------
expect_err 2 "chainest: --static=FILE is required" chainest
expect_err 2 "chainest: --joint: unknown" chainest --joint knee -s static.tsv
expect_err 2 "chainest: --axis=functional: the free model" chainest --joint free --axis functional -s static.tsv
expect_err 2 "chainest: --axis=file needs --params" chainest --axis file -s static.tsv
expect_err_in 1 "chainest: hinge.tsv: the parameters are of the 'hinge' model" hnoisy.tsv chainest --joint spherical --params hinge.tsv -s static.tsv
# The tables and the subject it reads are inputs: an output onto one is
# refused before anything is written, the file left as it was.
cp "$BP_SRC/data/stagen-table2.tsv" tab.tsv
cp "$BP_SRC/data/subject-male-1.8m.tsv" subj.tsv
cp tab.tsv tab0.tsv
cp subj.tsv subj0.tsv
expect_err_in 1 "chainest: tab.tsv: the output file is an input" hnoisy.tsv chainest -s static.tsv --sta-weights tab.tsv -o tab.tsv
expect_err_in 1 "chainest: ./tab.tsv: the output file is an input" hnoisy.tsv chainest -s static.tsv --sta-prior tab.tsv -R ./tab.tsv
expect_err_in 1 "chainest: subj.tsv: the output file is an input" hnoisy.tsv chainest -s static.tsv --joint linkage --subject subj.tsv -p subj.tsv
cmp -s tab.tsv tab0.tsv || fail "--sta-weights FILE -o FILE: the table clobbered"; ok
cmp -s subj.tsv subj0.tsv || fail "--subject FILE -p FILE: the subject clobbered"; ok
done_ok
