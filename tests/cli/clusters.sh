#!/bin/bash
# The one reading of clusters and landmarks (bonepose(7), CLUSTERS AND
# LANDMARKS) in every program that takes them: poseest (--cluster,
# --landmarks), chainest (--thigh, --shank, the segments' landmarks) and
# gapfill (--cluster).  Names and globs in the header's order, a point
# once; one name of a '# cluster.NAME:' or '# segment.NAME:' list, of the
# stream or else of the static; the same refusals with the same words; a
# segment's landmarks from '# segment.SEG:' and '# landmarks:'.
. "$(dirname "$0")/lib.sh"

fblgen --static > static.tsv
fblgen | addnoise -S 1 > trial.tsv
# What poseest and chainest took: their metadata records.
pcl() { sed -n "s/^# poseest\.$1\.$2: //p" "$3"; }

# Names and globs, matched in the header's order (the pattern's points in
# the stream's order, a point named twice taken once).
poseest -q -s static.tsv -c 'PTH*,ATH1,PTH1' trial.tsv > a.tsv
assert_eq "$(pcl femur cluster a.tsv)" "PTH1 PTH2 PTH3 PTH4 ATH1" "globs and names"
# One name: the '# cluster.NAME:' list of the stream ...
poseest -q -s static.tsv -c thigh4 trial.tsv > a.tsv
assert_eq "$(pcl femur cluster a.tsv)" "ATH1 ATH2 LTH3 PTH1" "cluster.thigh4"
# ... or of the static when the stream has none ...
grep -v '^# cluster\.' trial.tsv > bare.tsv
poseest -q -s static.tsv -c thigh4 bare.tsv > a.tsv
assert_eq "$(pcl femur cluster a.tsv)" "ATH1 ATH2 LTH3 PTH1" "cluster.thigh4 of the static"
# ... else a '# segment.NAME:' list (the segment's points, its landmarks
# among them).
poseest -q -s static.tsv -c tibia -g shank -l MC trial.tsv > a.tsv
assert_eq "$(pcl shank cluster a.tsv)" "MC LC MM LM ASH1 LSH1 LSH2 PSH1" "segment.tibia"
gapfill -q -m rigid -c tibia -p 'ASH*' trial.tsv > /dev/null || fail "gapfill -c tibia"; ok
# A program's default list may match in part (no PTH markers here); a
# pattern of the user's that matches nothing is refused.
awk -F '\t' -v OFS='\t' '/^#/ { print; next } !h { for (i = 1; i <= NF; i++) keep[i] = $i !~ /^PTH/; h = 1 }
	{ s = ""; for (i = 1; i <= NF; i++) if (keep[i]) s = s (s == "" ? "" : OFS) $i; print s }' bare.tsv > nopth.tsv
poseest -q -s static.tsv nopth.tsv > a.tsv
assert_eq "$(pcl femur cluster a.tsv)" "ATH1 ATH2 ATH3 ATH4 LTH1 LTH2 LTH3 LTH4" "default globs in part"
for p in "poseest -s static.tsv -c" "gapfill -m rigid -c"; do
	prog=${p%% *}
	expect_err 1 "$prog: nopth.tsv:22: cluster pattern 'PTH*' matches no point of the stream" $p 'ATH*,PTH*' nopth.tsv
	# A name that is no point, and one name that is neither a point nor
	# a list: the same words everywhere.
	expect_err 1 "$prog: trial.tsv:25: cluster marker 'NOPE' is not in the stream (from --cluster ATH1,ATH2,NOPE,ATH3)" $p ATH1,ATH2,NOPE,ATH3 trial.tsv
	expect_err 1 "$prog: trial.tsv:25: cluster marker 'knee' is not in the stream, nor a '# cluster.knee:' or '# segment.knee:' list of its metadata (from --cluster knee)" $p knee trial.tsv
	expect_err 2 "$prog: --cluster: invalid list 'ATH1,,ATH2'" $p ATH1,,ATH2 trial.tsv
done
chainest -q -s static.tsv -t thigh12 -k 'ASH*,LSH*,PSH*' -o a.tsv trial.tsv || fail "chainest"; ok
expect_err 1 "chainest: trial.tsv:25: thigh pattern 'XTH*' matches no point of the stream" chainest -s static.tsv -t 'ATH*,XTH*' trial.tsv
expect_err 1 "chainest: trial.tsv:25: shank marker 'NOPE' is not in the stream (from --shank ASH1,NOPE)" chainest -s static.tsv -k ASH1,NOPE trial.tsv
expect_err 1 "chainest: trial.tsv:25: thigh marker 'knee' is not in the stream, nor a '# cluster.knee:' or '# segment.knee:' list of its metadata (from --thigh knee)" chainest -s static.tsv -t knee trial.tsv
# The shank as a '# segment.tibia:' list (its landmarks among its points).
chainest -q -s static.tsv -t thigh12 -k tibia -J j.tsv trial.tsv > a.tsv 2> err.txt || fail "chainest -k tibia: $(cat err.txt)"; ok

# Landmarks: the '# segment.SEG:' points that '# landmarks:' names ...
poseest -q -s static.tsv trial.tsv > a.tsv
assert_eq "$(pcl femur landmarks a.tsv)" "FH LE ME" "femur landmarks"
# ... all of them when neither the stream nor the static names landmarks
# (the segment's usual ones without a segment list) ...
grep -v '^# landmarks:' static.tsv > s2.tsv
grep -v '^# landmarks:' trial.tsv > t2.tsv
poseest -q -s s2.tsv -c thigh4 t2.tsv > a.tsv
assert_eq "$(pcl femur landmarks a.tsv)" "FH LE ME ATH1 ATH2 ATH3 ATH4 LTH1 LTH2 LTH3 LTH4 PTH1 PTH2 PTH3 PTH4" "no '# landmarks:'"
grep -v '^# segment\.' s2.tsv > s3.tsv
grep -v '^# segment\.' t2.tsv > t3.tsv
poseest -q -s s3.tsv -g tibia -c shank t3.tsv > a.tsv
assert_eq "$(pcl tibia landmarks a.tsv)" "MC LC MM LM" "the tibia's usual landmarks"
# ... and --landmarks: names, and patterns matched against the static.
poseest -q -s static.tsv -l 'M?,FH' trial.tsv > a.tsv
assert_eq "$(pcl femur landmarks a.tsv)" "ME MC MM FH" "--landmarks patterns"
expect_err 1 "poseest: static.tsv: landmark pattern 'Q*' (from --landmarks) matches no point of the static" poseest -s static.tsv -l 'Q*' trial.tsv
done_ok
