#!/bin/bash
# fblgen | poseest | gskin: on noise-free markers every estimator, with the
# paper's 4- and 12-marker clusters, gives back the nominal knee kinematics
# (fblgen | gskin).  Skipped until fblgen and gskin are built.
. "$(dirname "$0")/lib.sh"
command -v fblgen >/dev/null && command -v gskin >/dev/null ||
	skip "fblgen or gskin not built"
KIN="flexion abduction internal anterior proximal medial"
fblgen --static > static.tsv
fblgen > nominal.tsv
gskin nominal.tsv > kin0.tsv
run() { # NAME TOL POSEEST-OPTIONS...
	name=$1; tol=$2; shift 2
	poseest "$@" -s static.tsv nominal.tsv > est.$name.tsv 2> err.$name.txt
	[ ! -s err.$name.txt ] || fail "$name: messages: $(head -n 3 err.$name.txt)"; ok
	# fblgen writes 1e-9 mm steps; the lever arm from the cluster to FH
	# (about 4 cluster sizes) amplifies that rounding to a few 1e-9, and
	# the 4-marker PCT (two eigenvalues within 5.4 %) by 20 more.
	assert_close "$(maxabsdiff nominal.tsv est.$name.tsv FH.x FH.y FH.z LE.x LE.y LE.z ME.x ME.y ME.z)" 0 $tol "$name landmarks"
	gskin est.$name.tsv > kin.$name.tsv
	assert_close "$(maxabsdiff kin0.tsv kin.$name.tsv $KIN)" 0 1e-6 "$name kinematics"
}
run geometric 1e-8 -m geometric
run svd4 1e-8 -m svd -c ATH1,ATH2,LTH3,PTH1
run svd12 1e-8 -m svd -c 'ATH*,LTH*,PTH*'
run pctu4 1e-7 -m pctu -c ATH1,ATH2,LTH3,PTH1
run pctu12 1e-8 -m pctu -c 'ATH*,LTH*,PTH*'
run pcta12 1e-8 -m pcta -c 'ATH*,LTH*,PTH*'
# The whole pipeline in one go, with noise: runs and gives finite angles.
fblgen | addnoise -q -S 3 | poseest -s static.tsv | gskin > noisy.tsv
assert_eq "$(col noisy.tsv flexion | grep -c NaN || true)" 0 "no NaN with noise"
# Errors of SVD with 12 markers below those of the geometric frame (RMS
# flexion error, 1 mm noise).
fblgen | addnoise -q -S 3 | poseest -m geometric -s static.tsv | gskin > noisyg.tsv
eg=$(paste <(col kin0.tsv flexion) <(col noisyg.tsv flexion) | awk '{ d = $2 - $1; s += d * d; n++ } END { print sqrt(s / n) }')
es=$(paste <(col kin0.tsv flexion) <(col noisy.tsv flexion) | awk '{ d = $2 - $1; s += d * d; n++ } END { print sqrt(s / n) }')
awk -v a=$es -v b=$eg 'BEGIN { exit !(a < b) }' || fail "svd12 flexion RMS $es not below geometric $eg"; ok
# Both segments estimated, with diagnostics: the columns are named per
# segment, gskin reads the result, and running one segment twice is an error.
fblgen | addnoise -q -S 3 | poseest -R -s static.tsv \
	| poseest -R -g tibia -c ASH1,LSH1,LSH2,PSH1 -l MC,LC,MM,LM -s static.tsv > two.tsv
assert_eq "$(col two.tsv poseest.femur.nused | sort -u)" 12 "femur markers used"
assert_eq "$(col two.tsv poseest.tibia.nused | sort -u)" 4 "tibia markers used"
gskin two.tsv > kin2.tsv
assert_eq "$(col kin2.tsv flexion | grep -c NaN || true)" 0 "gskin on both segments' estimates"
expect_err 1 "poseest: two.tsv:" poseest -R -s static.tsv two.tsv
done_ok
