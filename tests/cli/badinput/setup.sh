# setup.sh - the fixtures of the bad-input catalogue, made in the current
# directory (sourced by tests/cli/badinput.sh; BP_SRC is set).
"$BP_SRC/tools/synth-markers" > m.tsv
"$BP_SRC/tools/synth-markers" --static > s.tsv
: > empty.txt
printf '\177ELF\002\001\001\000\000\000\000\000\000\000\000\000\003\000>\000\n' > bin.dat
printf 'frame\ttime\tA.x\n0\t0\t1\n' > noheader.tsv
printf '# bonepose markers 1\n# only metadata\n' > nohdr.tsv
printf '# bonepose markers 1\nframe\ttime\tA.x\tA.x\n# end 0\n' > dup.tsv
printf '# bonepose markers 1\nframe\ttime\tA.x\tA.y\tA.z\n0\t0\t1\t2\n# end 1\n' > short.tsv
printf '# bonepose markers 1\nframe\ttime\tA.x\tA.y\tA.z\n0\t0\t1\t2\t3\t4\n# end 1\n' > long.tsv
printf '# bonepose markers 1\nframe\ttime\tA.x\tA.y\tA.z\n0\t0\t1\t"2"\t3\n# end 1\n' > quoted.tsv
printf '# bonepose markers 1\nframe\ttime\tA.x\tA.y\tA.z\n0\t0\t1\t1e400\t3\n# end 1\n' > range.tsv
printf '# bonepose markers 1\nframe\ttime\tA.x\tA.y\tA.z\n0\t0\t1\t-inf\t3\n# end 1\n' > inf.tsv
printf '# bonepose images 1\nframe\n# end 0\n' > kind.tsv
printf '# bonepose markers 7\nframe\n# end 0\n' > version.tsv
head -n 20 m.tsv > cut.tsv
head -c -1 m.tsv > nonl.tsv
sed 's/^# end 101$/# end 100/' m.tsv > wrongend.tsv
awk '/^# end/ { print "# late comment" } { print }' m.tsv > latecomment.tsv
awk -F '\t' 'BEGIN { OFS = "\t" } /^#/ || /^frame/ { print; next } { for (i = 3; i <= NF; i++) $i = "NaN"; print }' m.tsv > nan.tsv
awk '/^# end/ { print "# end 1"; exit } /^#/ || /^frame/ { print; next } !done { print; done = 1 }' m.tsv > single.tsv
awk 'BEGIN { printf "# bonepose markers 1\nframe"; for (i = 0; i < 1000000; i++) printf "\tc%d", i; printf "\n# end 0\n" }' > wide.tsv
awk 'BEGIN { printf "# bonepose markers 1\nframe\ttime\tA.x\tA.y\tA.z\n0\t0\t"; for (i = 0; i < 70000000; i++) printf "1"; printf "\t2\t3\n# end 1\n" }' > longline.tsv
printf '# bonepose kinematics 1\nframe\ttime\tflexion\tabduction\tinternal\tanterior\tproximal\tmedial\n0\t0\t1\t2\t3\t4\t5\t6\n# end 1\n' > k.tsv
printf '# bonepose kinematics 1\nframe\ttime\tflexion\n0\t0\t1\n# end 1\n' > kshort.tsv
# a dynamic trial whose thigh cluster lacks LTH3, and a static without FH
awk -F '\t' 'BEGIN { OFS = "\t" } /^#/ { print; next } !h { for (i = 1; i <= NF; i++) if ($i !~ /^LTH3\./) keep[i] = 1; h = 1 }
	{ s = ""; for (i = 1; i <= NF; i++) if (keep[i]) s = s (s == "" ? "" : "\t") $i; print s }' m.tsv > nolth3.tsv
awk -F '\t' 'BEGIN { OFS = "\t" } /^#/ { print; next } !h { for (i = 1; i <= NF; i++) if ($i !~ /^FH\./) keep[i] = 1; h = 1 }
	{ s = ""; for (i = 1; i <= NF; i++) if (keep[i]) s = s (s == "" ? "" : "\t") $i; print s }' s.tsv > s-nofh.tsv
# a collinear static: every thigh marker on one line
awk -F '\t' 'BEGIN { OFS = "\t" } /^#/ { print; next } !h { for (i = 1; i <= NF; i++) n[i] = $i; h = 1; print; next }
	{ for (i = 1; i <= NF; i++) if (n[i] ~ /^(ATH|LTH|PTH)[0-9]\.[xz]$/) $i = 0; print }' s.tsv > s-line.tsv
mkdir unreadable.dir
# --- every program, faults and inconsistent trials (issue 8) ---
# a kinematics stream with NaN everywhere, a stats stream, a pose stream
printf '# bonepose kinematics 1\nframe\ttime\tflexion\tabduction\tinternal\tanterior\tproximal\tmedial\n0\t0\tNaN\tNaN\tNaN\tNaN\tNaN\tNaN\n1\t0.01\tnan\t\tNaN\tNaN\tNaN\tNaN\n# end 2\n' > k-nan.tsv
printf '# bonepose stats 1\nlabel\ttrials\tframes\tflexion.mean\n# end 0\n' > st.tsv
printf '# bonepose pose 1\nframe\ttime\tfemur.ox\n0\t0\t1\n# end 1\n' > p.tsv
# a two-table (two-trial) stream, and the same cut inside its second table
{ cat m.tsv; sed 's/^# bonepose markers 1$/# bonepose markers 1\n# trial: 1/' m.tsv; } > m2.tsv
head -n 150 m2.tsv > m2-cut.tsv
# cut exactly after the first table's header row: metadata, no rows
awk '{ print } /^frame/ { exit }' m.tsv > hdronly.tsv
# a static that is a moving trial, a static of the other side
cp m.tsv s-moving.tsv
sed 's/^# bonepose markers 1$/# bonepose markers 1\n# side: left/' s.tsv > s-left.tsv
# a static whose ATH1 is missing in every row
awk -F '\t' 'BEGIN { OFS = "\t" } /^#/ { print; next } !h { for (i = 1; i <= NF; i++) n[i] = $i; h = 1; print; next }
	{ for (i = 1; i <= NF; i++) if (n[i] ~ /^ATH1\./) $i = "NaN"; print }' s.tsv > s-nanath1.tsv
# TRC files: good, cut in the header, a repeated marker name, text data
printf 'PathFileType\t4\t(X/Y/Z)\tt.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n100\t100\t2\t2\tmm\t100\t1\t2\nFrame#\tTime\tFH\t\t\tLE\nX1\tY1\tZ1\tX2\tY2\tZ2\n\n1\t0\t1\t2\t3\t4\t5\t6\n2\t0.01\t1\t2\t3\t4\t5\t6\n' > t.trc
head -n 2 t.trc > t-cut.trc
sed 's/^2\t0.01\t1\t2/2\t0.5\t1\t2/' t.trc > t-time.trc
sed 's/^Frame#\tTime\tFH\t\t\tLE$/Frame#\tTime\tFH\t\t\tFH/' t.trc > t-dup.trc
sed 's/^2\t0.01\t1\t2/2\t0.01\tone\t2/' t.trc > t-text.trc
sed 's/^100\t100\t2\t2\tmm/100\t100\t2\t2\tfurlongs/' t.trc > t-units.trc
# C3D files: good (3 points, 3 frames), fewer data bytes than frames
perl "$BP_SRC/tests/cli/badinput/mkc3d.pl" ok.c3d FH,LE,ME 3
# gapfill: rows 10 to 19 dropped (the frames of m.tsv, at 100 Hz)
awk -F '\t' '/^#/ || $1 !~ /^1[0-9]$/' m.tsv | sed 's/^# end 101$/# end 91/' > dropped.tsv
# bptoc3d: a coordinate and an event time beyond a C3D file's 4-byte reals
awk -F '\t' -v OFS='\t' 'NR == 10 { $3 = "1e300" } { print }' m.tsv > c3dbig.tsv
awk 'NR == 3 { print "# events.right.foot-strike: 0.1 1e300" } { print }' m.tsv > c3devt.tsv
head -c 1100 ok.c3d > c3d-cut.c3d
head -c 300 ok.c3d > c3d-short.c3d
printf 'P\120' > c3d-tiny.c3d
# Events as laboratories label them (issue 20, items 16, 18, 19): two
# labels of 64 characters that agree on their first 63; labels that carry
# the side, without a context (Qualisys); one that names the other side
# than its context; the header's event block, alone and beside an EVENT
# group holding the same foot strike; a block that says 19 events.
a63=$(printf 'a%.0s' $(seq 63))
perl "$BP_SRC/tests/cli/badinput/mkc3d.pl" ev-long.c3d FH 5 '' '' '' '' ":${a63}1:0.01;:${a63}2:0.02;:${a63}1:0.03"
perl "$BP_SRC/tests/cli/badinput/mkc3d.pl" ev-lab.c3d HEEL,TOE 100 '' '' '' '' ':RHS:0.1;:LHS:0.35;:RTO:0.7;:LTO:0.2;:RHS:0.6;:STRT:0;:rfs:0.65;:Left Foot Off:0.71;Left:Foot Strike:0.36;:HS_R:0.66;:Right Heel Contact:0.67;:LHC:0.37;:RIC:0.68;Right:TO:0.72;:RMS:0.4'
perl "$BP_SRC/tests/cli/badinput/mkc3d.pl" ev-cyc.c3d HEEL 300 '' '' '' '' ':RHS:0.1;:LTO:0.2;:LHS:0.65;:RTO:0.75;:RHS:1.2'
perl "$BP_SRC/tests/cli/badinput/mkc3d.pl" ev-side.c3d HEEL 10 '' '' '' '' 'Left:RHS:0.01;Left:LHS:0.02'
perl "$BP_SRC/tests/cli/badinput/mkc3d.pl" ev-hdr.c3d HEEL 100 '' '' '' '' '' '' 'RHS:0.1;RTO:0.7;LHS:0.35;RHS:0.6;EOF:0.99'
perl "$BP_SRC/tests/cli/badinput/mkc3d.pl" ev-both.c3d HEEL 100 '' '' '' '' 'Right:Foot Strike:0.1;Right:Foot Off:0.7' '' 'RHS:0.1;RHS:0.6;RTO:0.7'
cp ev-hdr.c3d ev-hdr19.c3d
perl -e 'open my $f, "+<", "ev-hdr19.c3d" or die; binmode $f; seek $f, 300, 0; print $f pack("s<", 19)'
# a dynamic trial whose thigh markers are collinear in frame 3 only, and a
# static ten times the size of the cluster (PCTa cannot match its moments)
awk -F '\t' 'BEGIN { OFS = "\t" } /^#/ { print; next } !h { for (i = 1; i <= NF; i++) n[i] = $i; h = 1; print; next }
	$1 == 3 { for (i = 1; i <= NF; i++) if (n[i] ~ /^(ATH|LTH|PTH)[0-9]\.[xz]$/) $i = 0 } { print }' m.tsv > m-line.tsv
awk -F '\t' 'BEGIN { OFS = "\t" } /^#/ { print; next } !h { for (i = 1; i <= NF; i++) n[i] = $i; h = 1; print; next }
	{ for (i = 1; i <= NF; i++) if (n[i] ~ /^(ATH|LTH|PTH)[0-9]\./ || n[i] ~ /^(FH|LE|ME)\./) $i = $i * 10 } { print }' s.tsv > s-big.tsv
# a dynamic trial with the LTH3 y coordinate 1e300 mm in frame 2
awk -F '\t' 'BEGIN { OFS = "\t" } /^#/ { print; next } !h { for (i = 1; i <= NF; i++) n[i] = $i; h = 1; print; next }
	$1 == 2 { for (i = 1; i <= NF; i++) if (n[i] == "LTH3.y") $i = "1e300" } { print }' m.tsv > m-huge.tsv
# stats streams whose trial rows are edited into nonsense counts
errstats -r k.tsv k.tsv > st1.tsv
awk -F '\t' 'BEGIN { OFS = "\t" } /^#/ { print; next } !h { h = 1; print; next } !d { $3 = -5; d = 1 } { print }' st1.tsv > st-neg.tsv
awk -F '\t' 'BEGIN { OFS = "\t" } /^#/ { print; next } !h { h = 1; print; next } !d { $2 = 3; d = 1 } { print }' st1.tsv > st-three.tsv
awk -F '\t' 'BEGIN { OFS = "\t" } /^#/ { print; next } !h { h = 1; for (i = 1; i <= NF; i++) if ($i == "trial") c = i; print; next } !d { $c = 0.5; d = 1 } { print }' st1.tsv > st-half.tsv
# absurd frame numbers and TRC metadata for bptotrc
awk -F '\t' 'BEGIN { OFS = "\t" } /^#/ || /^frame/ { print; next } { $1 = $1 == 2 ? 1e300 : $1; print }' m.tsv > m-bigframe.tsv
sed 's/^# landmarks:/# trc.first-frame: one\n# landmarks:/' m.tsv > m-badfirst.tsv
# a TRC file of 333334 markers (a million columns), one frame
awk -v n=333334 'BEGIN { printf "PathFileType\t4\t(X/Y/Z)\tw.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n100\t100\t1\t%d\tmm\t100\t1\t1\nFrame#\tTime", n
	for (i = 0; i < n; i++) printf "\tM%d\t\t", i; printf "\n"
	for (i = 0; i < n; i++) printf "\tX%d\tY%d\tZ%d", i + 1, i + 1, i + 1; printf "\n\n1\t0"
	for (i = 0; i < 3 * n; i++) printf "\t%d", i % 1000; printf "\n" }' > wide.trc
# a C3D file whose two points share a label
perl "$BP_SRC/tests/cli/badinput/mkc3d.pl" dup.c3d FH,FH 2
perl "$BP_SRC/tests/cli/badinput/mkc3d.pl" dup3.c3d FH,FH,FH_2,FH 2
# two kinematics tables, the second losing a row
{ cat k.tsv; sed 's/^# end 1$/# end 2/' k.tsv; } > k2bad.tsv
# four markers on a square (two equal principal moments): a static that is
# one, a static that is not, and a trial whose frame 0 is one
printf '# bonepose markers 1\n# landmarks: FH\nframe\ttime\tA.x\tA.y\tA.z\tB.x\tB.y\tB.z\tC.x\tC.y\tC.z\tD.x\tD.y\tD.z\tFH.x\tFH.y\tFH.z\n0\t0\t50\t0\t0\t0\t50\t0\t-50\t0\t0\t0\t-50\t0\t0\t400\t0\n# end 1\n' > sq-s.tsv
printf '# bonepose markers 1\n# landmarks: FH\nframe\ttime\tA.x\tA.y\tA.z\tB.x\tB.y\tB.z\tC.x\tC.y\tC.z\tD.x\tD.y\tD.z\tFH.x\tFH.y\tFH.z\n0\t0\t60\t0\t0\t0\t50\t0\t-50\t0\t0\t0\t-40\t0\t0\t400\t0\n# end 1\n' > sq-s2.tsv
printf '# bonepose markers 1\n# landmarks: FH\nframe\ttime\tA.x\tA.y\tA.z\tB.x\tB.y\tB.z\tC.x\tC.y\tC.z\tD.x\tD.y\tD.z\n0\t0\t50\t0\t0\t0\t50\t0\t-50\t0\t0\t0\t-50\t0\n1\t0.01\t60\t0\t0\t0\t50\t0\t-50\t0\t0\t0\t-40\t0\n# end 2\n' > sq.tsv
# --- issue 17 (importers) ---
# a C3D of no points claiming 4e9 frames (POINT:LONG_FRAMES), the same with
# 8 analog words a frame; points listed in POINT:ANGLES (a model's output)
# in a file in metres
perl "$BP_SRC/tests/cli/badinput/mkc3d.pl" c3d-long0.c3d '' 0 4e9
perl "$BP_SRC/tests/cli/badinput/mkc3d.pl" c3d-longa.c3d '' 0 4e9 8
perl "$BP_SRC/tests/cli/badinput/mkc3d.pl" c3d-angles.c3d FH,LE,KA 3 '' '' KA m
perl "$BP_SRC/tests/cli/badinput/mkc3d.pl" c3d-allangles.c3d KA 3 '' '' KA
# a TRC file whose LE is exported as 0 0 0 in frame 2 (a gap), and one cut
# inside its last row
sed 's/^2\t0.01\t1\t2\t3\t4\t5\t6$/2\t0.01\t1\t2\t3\t0\t0\t0/' t.trc > t-zero.trc
head -c -6 t.trc > t-cutrow.trc
head -c -1 t.trc > t-nonl.trc
# twelve markers exported as 0 0 0: M1 to M12 in frame 1, M11 and M12 in
# frame 2, M12 in frame 3 (issue 20, item 22: the warning names them)
awk 'BEGIN { OFS = "\t"
	printf "PathFileType\t4\t(X/Y/Z)\tz.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n100\t100\t3\t12\tmm\t100\t1\t3\nFrame#\tTime"
	for (i = 1; i <= 12; i++) printf "\tM%d\t\t", i; printf "\n\t"
	for (i = 1; i <= 12; i++) printf "\tX%d\tY%d\tZ%d", i, i, i; printf "\n\n"
	for (f = 1; f <= 3; f++) { printf "%d\t%g", f, (f - 1) / 100
		for (i = 1; i <= 12; i++) printf (f == 1 || (f == 2 && i >= 11) || i == 12) ? "\t0\t0\t0" : "\t1\t2\t3"
		printf "\n" } }' > t-zeros12.trc
# ok.c3d with FH exported as 0 0 0 in frame 0 (its z, at byte 1032, zeroed)
cp ok.c3d c3d-zero.c3d
perl -e 'open my $f, "+<", "c3d-zero.c3d" or die; binmode $f; seek $f, 1032, 0; print $f pack("f<", 0)'
# --- issue 17 (errstats) ---
# a --summary stats stream; four frames of kinematics, the same with a
# anterior error of 1e300 in frame 2; two nominal trials (0, 1) and two
# estimated ones (1, 2: a run resumed with --first-trial 1); four trials,
# the last of NaN only
errstats -s -r k.tsv k.tsv > st-sum.tsv
awk 'BEGIN { print "# bonepose kinematics 1"; print "frame\ttime\tflexion\tabduction\tinternal\tanterior\tproximal\tmedial"
	for (i = 0; i < 4; i++) printf "%d\t%g\t%d\t2\t3\t4\t5\t6\n", i, i / 100, 10 + i; print "# end 4" }' > k4.tsv
sed 's/^2\t0.02\t12\t2\t3\t4\t/2\t0.02\t12\t2\t3\t1e300\t/' k4.tsv > k4-huge.tsv
for t in 0 1; do sed "s/^# bonepose kinematics 1$/&\n# trial: $t/" k4.tsv; done > k4-nom01.tsv
for t in 1 2; do sed "s/^# bonepose kinematics 1$/&\n# trial: $t/" k4.tsv; done > k4-est12.tsv
{ for t in 0 1 2; do sed "s/^# bonepose kinematics 1$/&\n# trial: $t/" k4.tsv; done
  awk -F '\t' 'BEGIN { OFS = "\t" } /^#/ || /^frame/ { print; next } { for (i = 3; i <= NF; i++) $i = "NaN"; print }' k4.tsv |
  sed 's/^# bonepose kinematics 1$/&\n# trial: 3/'; } > k4-3nan.tsv
# --- issue 17 (poseest, gskin) ---
# LTH3 exported as 0 0 0 in frames 2 to 30; the trial mirrored (a left leg)
# without '# side:'
awk -F '\t' 'BEGIN { OFS = "\t" } /^#/ { print; next } !h { for (i = 1; i <= NF; i++) n[i] = $i; h = 1; print; next }
	$1 >= 2 && $1 <= 30 { for (i = 1; i <= NF; i++) if (n[i] ~ /^LTH3\./) $i = 0 } { print }' m.tsv > m-zero.tsv
awk -F '\t' 'BEGIN { OFS = "\t" } /^#/ { print; next } !h { for (i = 1; i <= NF; i++) n[i] = $i; h = 1; print; next }
	{ for (i = 1; i <= NF; i++) if (n[i] ~ /\.z$/) $i = -$i; print }' m.tsv | grep -v '^# side:' > m-left.tsv
# --- jointfit and bptomot (issue 15) ---
# a pelvis and a right leg (tests/cli/data/hipknee.awk): a static, a motion,
# a motion too small for a centre, one whose thigh marker RTH3 is never
# seen, a static of the left side, one without its pelvic markers
awk -v n=0 -f "$BP_SRC/tests/cli/data/hipknee.awk" > hk.tsv
awk -v n=300 -v noise=0.5 -f "$BP_SRC/tests/cli/data/hipknee.awk" > hkd.tsv
awk -v n=300 -v hip=4 -v noise=0.5 -f "$BP_SRC/tests/cli/data/hipknee.awk" > hks.tsv
awk -F '\t' 'BEGIN { OFS = "\t" } /^#/ { print; next } !h { for (i = 1; i <= NF; i++) n[i] = $i; h = 1; print; next }
	{ for (i = 1; i <= NF; i++) if (n[i] ~ /^RTH3\./) $i = "NaN"; print }' hkd.tsv > hkn.tsv
sed 's/^# side: right$/# side: left/' hk.tsv > hk-left.tsv
awk -F '\t' 'BEGIN { OFS = "\t" } /^#/ { print; next } !h { for (i = 1; i <= NF; i++) n[i] = $i; h = 1; print; next }
	{ for (i = 1; i <= NF; i++) if (n[i] ~ /^.ASI\./) $i = "NaN"; print }' hk.tsv > hk-nopel.tsv
# kinematics: of the left knee over two rows, with other times, with a
# hyperextension, without flexion
printf '# bonepose kinematics 1\n# side: left\nframe\ttime\tflexion\tabduction\tinternal\tanterior\tproximal\tmedial\n0\t0\t1\t2\t3\t4\t5\t6\n1\t0.01\t1\t2\t3\t4\t5\t6\n# end 2\n' > kl2.tsv
printf '# bonepose kinematics 1\n# side: left\nframe\ttime\tflexion\tabduction\tinternal\tanterior\tproximal\tmedial\n0\t5\t1\t2\t3\t4\t5\t6\n# end 1\n' > kl-time.tsv
printf '# bonepose kinematics 1\nframe\ttime\tflexion\tabduction\tinternal\tanterior\tproximal\tmedial\n0\t0\t-5\t2\t3\t4\t5\t6\n1\t0.01\t130\t2\t3\t4\t5\t6\n# end 2\n' > kneg.tsv
printf '# bonepose kinematics 1\nframe\ttime\tabduction\n0\t0\t2\n# end 1\n' > knoflex.tsv
# metadata in error (issue 17): a side that is neither, a trial number
# beyond 2^53 and one at it, a second table without a time step or rate
sed 's/^# side: right$/# side: up/' m.tsv > m-side.tsv
sed 's/^# side: right$/# side: up/' s.tsv > s-side.tsv
sed '1a # trial: 9007199254740993' m.tsv > m-bigtrial.tsv
sed '1a # trial: 9007199254740992' m.tsv > m-maxtrial.tsv
{ cat m.tsv; awk '/^# end/ { print "# end 1"; exit } /^#/ || /^frame/ { print; next } !done { print; done = 1 }' m.tsv; } > m2-norate.tsv
# what a stream cannot carry (issue 17): 2500 points (errstats would write
# 67505 columns), a label starting with '#', a '# trc.file:' with a TAB;
# the normative gait pattern two turns on (knee flexion + 720 deg: the same
# linkage, the same markers, but no joint angle)
awk -v points=2500 -v tables=1 -f "$BP_SRC/tools/bench.d/gen-wide.awk" > w2500.tsv
sed '1a # label: #12 markers' k.tsv > k-hashlabel.tsv
sed "1a # trc.file: a$(printf '\t')b.trc" m.tsv > m-tabfile.tsv
awk -F '\t' -v OFS='\t' '/^#/ || !h { if (!/^#/) h = 1; print; next } { $2 += 720; print }' "$BP_SRC/data/gait-normative.tsv" > pat720.tsv
# the small data files, read whole, their faults located at their rows
# and at the artifact table's '# side:'
printf '# bonepose fblparams 1\nL_ACL\tL_PCL\n30\tNaN\n# end 1\n' > fblp-nan.tsv
printf '# bonepose fblparams 1\nL_ACL\n30\n31\n# end 2\n' > fblp-two.tsv
printf '# bonepose fblparams 1\nL_ACL\n# end 0\n' > fblp-none.tsv
sed 's/^# side: right$/# side: up/' "$BP_SRC/data/stagen-table2.tsv" > sta-side.tsv
awk -F '\t' -v OFS='\t' '/^#/ || !h { if (!/^#/) h = 1; print; next } ++n == 3 { $3 = -1 } { print }' \
	"$BP_SRC/data/stagen-table2.tsv" > sta-sd.tsv
# clearer messages (issue 17): CR-only line ends and a byte-order mark in a
# stream and a TRC file, TRC rows separated by blanks, a landmark beyond
# any laboratory, a walk without hip flexion
tr '\n' '\r' < m.tsv > cr.tsv
{ printf '\357\273\277'; cat m.tsv; } > bom.tsv
tr '\n' '\r' < t.trc > t-cr.trc
{ printf '\357\273\277'; cat t.trc; } > t-bom.trc
awk 'NR > 6 { gsub("\t", " ") } { print }' t.trc > t-blank.trc
awk -F '\t' 'BEGIN { OFS = "\t" } /^#/ { print; next } !h { for (i = 1; i <= NF; i++) n[i] = $i; h = 1; print; next }
	$1 == 2 { for (i = 1; i <= NF; i++) if (n[i] == "LE.y") $i = "1e300" } { print }' m.tsv > m-hugele.tsv
fblgen --no-hip > nohip.tsv
# a second table of an unknown kind, after a good first (the programs that
# write only table 0 read on to the next and fail there)
{ cat k.tsv; echo '# bonepose nope 1'; } > k2kind.tsv
{ cat m.tsv; echo '# bonepose nope 1'; } > m2kind.tsv
# --- gap filling, filtering, gait events and cycles, tidy tables, plots ---
# feet and a pelvis that stands still (a treadmill without --direction)
awk 'BEGIN { print "# bonepose markers 1"; print "# rate: 100"; printf "frame\ttime"
	n = split("RHEE RTOE LHEE LTOE LPSI RPSI", P, " ")
	for (k = 1; k <= n; k++) printf "\t%s.x\t%s.y\t%s.z", P[k], P[k], P[k]; printf "\n"
	for (i = 0; i < 300; i++) { printf "%d\t%.2f", i, i / 100
		for (k = 1; k <= n; k++) printf "\t%.3f\t50\t%d", (k < 5 ? 300 * sin(i / 17) : 0), k
		printf "\n" }
	print "# end 300" }' > still.tsv
# the same stated at 50 Hz (its time steps at 100), and cut; a kinematics
# trial with events (right strikes 0.2, 1.3, 2.4 s, left 0.75, 1.85 s),
# the same with its right strikes a microsecond apart, with vendor labels
# for them (no side), with a time that is NaN
sed 's/^# rate: 100$/# rate: 50/' still.tsv > still50.tsv
head -n 20 still.tsv > still-cut.tsv
# the same with its right foot never seen, with its pelvis never seen
awk -F '\t' -v OFS='\t' '/^#/ || /^frame/ { print; next } { for (i = 3; i <= 8; i++) $i = "NaN"; print }' still.tsv > still-nanr.tsv
awk -F '\t' -v OFS='\t' '/^#/ || /^frame/ { print; next } { for (i = 15; i <= 20; i++) $i = "NaN"; print }' still.tsv > still-nanp.tsv
awk 'BEGIN { print "# bonepose kinematics 1"; print "# events.right.foot-strike: 0.2 1.3 2.4"; print "# events.left.foot-strike: 0.75 1.85"
	print "frame\ttime\tflexion"; for (i = 0; i < 300; i++) printf "%d\t%.2f\t%.6f\n", i, i / 100, 20 + 30 * sin(i / 17.5); print "# end 300" }' > kev.tsv
sed 's/^# events.right.foot-strike: .*/# events.right.foot-strike: 0.5 0.500001/' kev.tsv > kev-close.tsv
sed 's/^# events.right.foot-strike:/# events.general.rhs:/' kev.tsv > kev-vendor.tsv
awk -F '\t' -v OFS='\t' '$1 == 7 { $2 = "NaN" } { print }' kev.tsv > kev-tnan.tsv
# a malformed events line; a table with a 'trial' column; a stream of
# two tables of different columns
sed 's/^# landmarks:/# events.right: 0.5\n# landmarks:/' m.tsv > ev-bad.tsv
printf '# bonepose kinematics 1\nframe\ttime\ttrial\n0\t0\t1\n# end 1\n' > k-trial.tsv
{ cat m.tsv; cat k.tsv; } > mk.tsv
# bptidy (issue 20): a numeric field that is text, an infinity, a number
# among blanks; a stats label (text) and a bad count; two tables of one
# header but two kinds; two tables, the second cut short
printf '# bonepose markers 1\nframe\ttime\tA.x\tA.y\tA.z\n0\t0\t1\tzz\t3\n# end 1\n' > tidy-zz.tsv
printf '# bonepose markers 1\nframe\ttime\tA.x\tA.y\tA.z\n0\t0\t1\tinf\t3\n# end 1\n' > tidy-inf.tsv
printf '# bonepose markers 1\nframe\ttime\tA.x\tA.y\tA.z\n0\t0\t1\t 12 \t3\n# end 1\n' > tidy-sp.tsv
printf '# bonepose stats 1\nlabel\ttrials\tframes\nsvd 12\t1\t110\nnan\t1\t1e3\n# end 2\n' > tidy-st.tsv
printf '# bonepose stats 1\nlabel\ttrials\tframes\nsvd\tzz\t110\n# end 1\n' > tidy-stzz.tsv
printf '# bonepose kinematics 1\nframe\ttime\tflexion\n0\t0\t1\n# end 1\n# bonepose pose 1\nframe\ttime\tflexion\n0\t0\t1\n# end 1\n' > tidy-kinds.tsv
{ cat m.tsv; head -n 30 m.tsv; } > tidy-cut2.tsv
# a --meta value that is a number in the first table, a word in the second
printf '# bonepose kinematics 1\n# cycle.duration: 1 s\nframe\ttime\tflexion\n0\t0\t1\n# end 1\n# bonepose kinematics 1\n# cycle.duration: one s\nframe\ttime\tflexion\n0\t0\t1\n# end 1\n' > tidy-meta.tsv
# a stats label of 10000 bytes, a metadata value with a TAB
awk 'BEGIN { printf "# bonepose stats 1\n# note: a\tb\nlabel\ttrials\n"; for (i = 0; i < 10000; i++) printf "a"; printf "\t1\n# end 1\n" }' > tidy-long.tsv
# bpplot (issue 20): a table without rows, one whose abscissa is NaN; a
# second input without the first's column; stand-ins for gnuplot that
# fail, die, write nothing, or a figure cut short with status 0
printf '# bonepose kinematics 1\nframe\ttime\tflexion\n# end 0\n' > k0.tsv
printf '# bonepose kinematics 1\nframe\ttime\tflexion\n0\tNaN\t1\n1\tNaN\t2\n# end 2\n' > k-nantime.tsv
printf '# bonepose kinematics 1\nframe\ttime\tabduction\n0\t0\t1\n# end 1\n' > k-abd.tsv
printf '#!/bin/sh\ncat > /dev/null; echo "line 3: undefined variable: x" >&2; exit 1\n' > gp-fail
printf '#!/bin/sh\nkill -9 $$\n' > gp-die
printf '#!/bin/sh\ncat > /dev/null\n' > gp-none
printf '#!/bin/sh\ncat > /dev/null; printf "\\211PNG\\r\\n\\032\\n0123456789012345678901"\n' > gp-cut
chmod +x gp-fail gp-die gp-none gp-cut
# a C3D file whose EVENT:USED claims more events than it holds
perl "$BP_SRC/tests/cli/badinput/mkc3d.pl" ev-used.c3d FH 5 '' '' '' '' 'USED=3;Right:Foot Strike:0.02'
