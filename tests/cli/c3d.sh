#!/bin/bash
# c3dtobp on the C3D format's public samples (tests/data): every
# processor-type and storage variant of one recording gives the same
# coordinates (integer ones within their scale), the labels, rate and frame
# count match the file; axis mapping; and truncated and bit-flipped copies
# never crash the reader (exit 0 or 1 with a located message, run under
# the sanitizer build too).
. "$(dirname "$0")/lib.sh"

D=$BP_DATA
[ -f "$D/Sample01-Eb015pi.c3d" ] || fail "no C3D samples in $D (tests/data/README.md)"

# A sanitizer report must not pass for a data error (exit 1).
export ASAN_OPTIONS=exitcode=99:detect_leaks=1
export UBSAN_OPTIONS=exitcode=99:halt_on_error=1:print_stacktrace=1

# Header word 2 (points) and words 4-5 (first, last frame), read with od
# as independent truth (the MIPS files are big-endian).
hword() { # FILE BYTE-OFFSET BIG-ENDIAN?
	set -- $(od -An -tu1 -j "$2" -N2 "$1") "$3"
	if [ "$3" = 1 ]; then echo $(($1 * 256 + $2)); else echo $(($2 * 256 + $1)); fi
}

# Largest |difference| of all coordinates of two streams, and the number
# of values where only one of them is NaN.
cmpall() {
	paste <(grep -v '^#' "$1" | tail -n +2) <(grep -v '^#' "$2" | tail -n +2) |
	awk -F '\t' '{ n = NF / 2; for (i = 3; i <= n; i++) { a = $i; b = $(i + n)
		if ((a == "NaN") != (b == "NaN")) { bad++; continue }
		if (a == "NaN") continue; d = a - b; if (d < 0) d = -d
		if (d > m) m = d } } END { printf "%.9g %d\n", m, bad }'
}

check_sample() { # REFERENCE NPOINTS NFRAMES VARIANT...
	ref=$1 np=$2 nf=$3; shift 3
	for v in "$ref" "$@"; do
		f=$D/$v
		c3dtobp "$f" > "$v.tsv"
		be=0; case $v in *sgi*) be=1 ;; esac
		assert_eq "$(hword "$f" 2 $be)" "$np" "$v: header point count"
		first=$(hword "$f" 6 $be); last=$(hword "$f" 8 $be)
		assert_eq "$((last - first + 1))" "$nf" "$v: header frame count"
		assert_eq "$(grep -c -v '^#' "$v.tsv")" "$((nf + 1))" "$v: rows"
		assert_eq "$(grep '^# end' "$v.tsv")" "# end $nf" "$v: end line"
		assert_eq "$(grep -v '^#' "$v.tsv" | head -n 1 | tr '\t' '\n' | grep -c '\.x$')" \
			"$np" "$v: points"
		grep -q '^# rate: 50$' "$v.tsv" || fail "$v: rate"; ok
		assert_eq "$(col "$v.tsv" time | sed -n 3p)" "0.04" "$v: time step"
		# Every label is in the file's parameter section as written.
		for l in $(grep -v '^#' "$v.tsv" | head -n 1 | tr '\t' '\n' | sed -n 's/\.x$//p'); do
			LC_ALL=C grep -a -q -F "$l" "$f" || fail "$v: label $l not in the file"
		done; ok
	done
	# Same labels in every variant; coordinates within the integer scale.
	for v in "$@"; do
		assert_eq "$(grep -v '^#' "$v.tsv" | head -n 1)" \
			"$(grep -v '^#' "$ref.tsv" | head -n 1)" "$v: labels as in $ref"
		s=$(sed -n 's/^# c3d.scale: -*//p' "$ref.tsv")
		set -- $(cmpall "$ref.tsv" "$v.tsv")
		assert_eq "$2" 0 "$v: invalid points as in $ref"
		assert_close "$1" 0 "$(awk -v s="$s" 'BEGIN { print s * 1.000001 }')" \
			"$v: coordinates vs $ref (scale $s)"
		printf '%s vs %s: max |diff| %s mm\n' "$v" "$ref" "$1"
	done
}

check_sample Sample01-Eb015pi.c3d 26 450 Sample01-Eb015pr.c3d \
	Sample01-Eb015vi.c3d Sample01-Eb015vr.c3d
check_sample Sample02-pc_int.c3d 36 89 Sample02-pc_real.c3d \
	Sample02-dec_int.c3d Sample02-dec_real.c3d Sample02-sgi_int.c3d \
	Sample02-sgi_real.c3d
grep -q '^# c3d.processor: dec$' Sample01-Eb015vr.c3d.tsv || fail "DEC seen"; ok
grep -q '^# c3d.storage: float$' Sample02-sgi_real.c3d.tsv || fail "float seen"; ok
grep -q '^# c3d.processor: mips$' Sample02-sgi_real.c3d.tsv || fail "MIPS seen"; ok
# Same float data in all processor formats: exactly the same numbers.
assert_eq "$(cmpall Sample02-pc_real.c3d.tsv Sample02-dec_real.c3d.tsv)" "0 0" "DEC = Intel floats"
assert_eq "$(cmpall Sample02-pc_real.c3d.tsv Sample02-sgi_real.c3d.tsv)" "0 0" "MIPS = Intel floats"

# The header's event block (issue 20, item 19): Sample01 holds RIC, RHS,
# RTO at 2.72, 5.4, 7.32 s, Sample02 RHS, STRT, RMS, LHS, RTO, LMS, STOP,
# LTO, EOF at 0.38 ... 1.76 s (read from the bytes at words 150-234), as
# reals of each file's processor format: every variant gives the same
# events (Sample02-dec_int's block says 8 events: it has no EOF).
evs() { grep -E '^# (events|c3d\.event)' "$1"; }
printf '%s\n' '# c3d.events: 3 (the header'"'"'s event block; times less 0 s, the first frame'"'"'s, as on the time column)' \
	'# c3d.event-map: RIC -> right.foot-strike; RHS -> right.foot-strike; RTO -> right.foot-off' \
	'# events.right.foot-off: 7.32' '# events.right.foot-strike: 2.72 5.4' > s1.ev
for v in Sample01-Eb015pi Sample01-Eb015pr Sample01-Eb015vi Sample01-Eb015vr; do
	evs "$v.c3d.tsv" | cmp -s - s1.ev || fail "$v: events $(evs "$v.c3d.tsv")"; ok
done
printf '%s\n' '# c3d.events: 9 (the header'"'"'s event block; times less 0 s, the first frame'"'"'s, as on the time column)' \
	'# c3d.event-map: RHS -> right.foot-strike; LHS -> left.foot-strike; RTO -> right.foot-off; LTO -> left.foot-off' \
	'# events.general.eof: 1.76' '# events.general.lms: 1.16' '# events.general.rms: 0.72' \
	'# events.general.stop: 1.2' '# events.general.strt: 0.68' '# events.left.foot-off: 1.4' \
	'# events.left.foot-strike: 0.84' '# events.right.foot-off: 0.92' '# events.right.foot-strike: 0.38' > s2.ev
for v in Sample02-pc_int Sample02-pc_real Sample02-dec_real Sample02-sgi_int Sample02-sgi_real; do
	evs "$v.c3d.tsv" | cmp -s - s2.ev || fail "$v: events $(evs "$v.c3d.tsv")"; ok
done
sed '/eof/d; s/^# c3d.events: 9/# c3d.events: 8/' s2.ev > s2dec.ev
evs Sample02-dec_int.c3d.tsv | cmp -s - s2dec.ev || fail "Sample02-dec_int: events $(evs Sample02-dec_int.c3d.tsv)"; ok
# gaitcycles cuts the right cycle of Sample01 at its header's foot strikes
assert_eq "$(gaitcycles -q -s right Sample01-Eb015vr.c3d.tsv | grep '^# cycle.start\|^# cycle.end' | paste -s -d ' ')" \
	"# cycle.start: 2.72 s (frame 136.0000) # cycle.end: 5.4 s (frame 270.0000)" "Sample01: a right cycle from the header's events"

# Metres to mm and missing markers: the tennis recording (POINT:UNITS m).
T3=$D/kinematics_tennis_serve_nan.c3d
c3dtobp "$T3" > tennis.tsv
grep -q '^# c3d.units: m$' tennis.tsv || fail "tennis units"; ok
assert_eq "$(grep -c -v '^#' tennis.tsv)" 1093 "tennis rows"
[ "$(grep -v '^#' tennis.tsv | grep -c NaN)" -gt 0 ] || fail "tennis has missing markers"; ok
# Its points are metres in the file: mm values are in the thousands.
awk -F '\t' '!/^#/ && NR > 20 && $4 != "NaN" { if ($4 > 500 && $4 < 3000) g++; n++ }
	END { exit !(n > 0 && g / n > 0.9) }' tennis.tsv || fail "tennis: m not converted to mm"; ok

# A Plug-in Gait walking trial (float storage, first frame 153, markers
# and model outputs as points; outputs with gaps): header counts read
# with od, every point, missing samples as NaN, not as zeros.
W=$D/walk.c3d
c3dtobp "$W" > walk.tsv
assert_eq "$(hword "$W" 2 0)" 96 "walk: header point count"
assert_eq "$(( $(hword "$W" 8 0) - $(hword "$W" 6 0) + 1 ))" 221 "walk: header frame count"
grep -q '^# c3d.first-frame: 153$' walk.tsv || fail "walk: first frame"; ok
grep -q '^# rate: 100$' walk.tsv || fail "walk: rate"; ok
assert_eq "$(grep '^# end' walk.tsv)" "# end 221" "walk: frames"
for p in RASI LASI RPSI LPSI RTHI RKNE RTIB RANK RHEE RTOE LKJC RAJC PELO; do
	grep -v '^#' walk.tsv | head -n 1 | grep -q "	$p\.x	" || fail "walk: point $p"
done; ok
assert_eq "$(col walk.tsv RKNE.x | grep -c NaN || true)" 0 "walk: the knee marker is never missing"
# Model outputs (issue 17): of its 96 points, 38 are Plug-in Gait outputs
# (POINT:ANGLES 14, FORCES 10, MOMENTS 8, POWERS 6), left out by default
# (58 markers and joint centres written) and kept, as stored, with
# --model-outputs.
assert_eq "$(grep -v '^#' walk.tsv | head -n 1 | tr '\t' '\n' | grep -c '\.x$')" 58 "walk: markers only"
grep -v '^#' walk.tsv | head -n 1 | grep -q -E 'Angles?\.|Force\.|GRF\.|Moment\.|Power\.' &&
	fail "walk: a model output among the markers"; ok
grep -qx '# c3d.model-outputs: 38 left out (--model-outputs keeps them): ANGLES 14 (deg), FORCES 10 (N), MOMENTS 8 (Nmm), POWERS 6 (W)' walk.tsv ||
	fail "walk: model-outputs metadata: $(grep model-outputs walk.tsv)"; ok
c3dtobp --model-outputs "$W" > walkm.tsv
assert_eq "$(grep -v '^#' walkm.tsv | head -n 1 | tr '\t' '\n' | grep -c '\.x$')" 96 "walk --model-outputs: every point"
grep -v '^#' walkm.tsv | head -n 1 | grep -q "	RKneeAngles\.x	" || fail "walk --model-outputs: RKneeAngles"; ok
[ "$(col walkm.tsv LGroundReactionForce.x | grep -c NaN)" -gt 100 ] || fail "walk: gaps of the force outputs read as NaN"; ok
# a knee flexion angle in degrees: within -30..90 wherever present
assert_eq "$(col walkm.tsv RKneeAngles.x | awk '$1 != "NaN" { n++; if ($1 < -30 || $1 > 90) bad++ } END { print (n > 100 ? bad + 0 : "few") }')" 0 \
	"walk: RKneeAngles.x is degrees of flexion"
assert_eq "$(maxabsdiff walk.tsv walkm.tsv LKNE.x LKNE.z)" 0 "walk: markers the same with --model-outputs"

# Axis mapping: X,Z,-Y puts file Z into bonepose y and -Y into z.
c3dtobp --axes X,Z,-Y "$D/Sample01-Eb015pi.c3d" > ax.tsv
assert_eq "$(col ax.tsv RTH1.y | sed -n 7p)" "$(col Sample01-Eb015pi.c3d.tsv RTH1.z | sed -n 7p)" "axes: y = Z"
assert_close "$(col ax.tsv RTH1.z | sed -n 7p)" "-$(col Sample01-Eb015pi.c3d.tsv RTH1.y | sed -n 7p)" 0 "axes: z = -Y"
grep -q '^# axes: X,Z,-Y$' ax.tsv || fail "axes metadata"; ok
expect_err 2 "c3dtobp: --axes X,Y,-Z is a mirror image" c3dtobp --axes X,Y,-Z "$T3"
expect_err 2 "c3dtobp: invalid --axes 'X,X,Y'" c3dtobp --axes X,X,Y "$T3"
# Renaming, selection, landmarks.
c3dtobp -r RTH1=FH -p 'FH,RSK*' -l FH "$D/Sample01-Eb015pi.c3d" > sel.tsv
assert_eq "$(grep -v "^#" sel.tsv | head -n 1 | tr "\t" "\n" | grep "\.x$" | tr "\n" " ")" "RSK1.x RSK2.x RSK3.x RSK4.x FH.x " "rename and select (file order)"
grep -q '^# landmarks: FH$' sel.tsv || fail "landmarks metadata"; ok
expect_err 1 "c3dtobp: " c3dtobp -p NOPE "$T3"
expect_err 1 "c3dtobp: nosuch.c3d: No such file" c3dtobp nosuch.c3d
# No FILE operand: standard input, a pipe included (issue 20, item 20):
# the same bytes but the source and provenance lines, for a file of
# every processor type.
for v in Sample01-Eb015vr.c3d Sample02-sgi_int.c3d walk.c3d; do
	cat "$D/$v" | c3dtobp > pipe.tsv
	c3dtobp "$D/$v" | sed "s|^# source: .*|# source: <stdin>|; s|^\(# provenance: c3dtobp [^ ]*\) .*|\1|" > file.tsv
	cmp -s pipe.tsv file.tsv || fail "$v through a pipe: $(diff pipe.tsv file.tsv | head -5)"; ok
	grep -qx '# source: <stdin>' pipe.tsv || fail "$v: source of a pipe"; ok
done
expect_err_in 1 "c3dtobp: <stdin>: byte offset 0: the header block needs 512 bytes but the file has only 0" /dev/null c3dtobp

# What the de facto readers (ezc3d, BTK) and the vendors' tools read past
# (issue 20, item 21): each quirk patched into a copy of a sample, read
# with its stated warning and the same markers as the clean file.
patch_c3d() { # OUT SRC OFFSET BYTE...: a copy of SRC with bytes replaced
	out=$1 src=$2; shift 2
	cp "$src" "$out"
	perl -e 'open my $f, "+<", shift or die; binmode $f; seek $f, shift, 0; print $f pack("C*", @ARGV)' "$out" "$@"
}
quirk() { # NAME FILE WARNING (the whole first line after 'c3dtobp: FILE: warning: ')
	c3dtobp "$2" > q.tsv 2> q.err || fail "$1: exit status $? ($(cat q.err))"
	assert_eq "$(head -n 1 q.err)" "c3dtobp: $2: warning: $3" "$1: the warning"
	grep -v '^#' q.tsv | cmp -s - clean.tsv || fail "$1: the markers differ from the clean file's"; ok
}
S1=$D/Sample01-Eb015pi.c3d
c3dtobp "$S1" 2> clean.err | grep -v '^#' > clean.tsv
assert_eq "$(cat clean.err)" "" "the clean sample has no warning"
# (nor has any recording of tests/data: the checks warn of faults only)
for f in "$D"/*.c3d; do
	c3dtobp "$f" 2>&1 > /dev/null | grep -q . && fail "$f: $(c3dtobp "$f" 2>&1 > /dev/null | head -n 1)"; ok
done
{ head -c 7 /dev/zero; cat "$S1"; } > q-zeros.c3d
quirk "zero bytes before the header" q-zeros.c3d "byte offset 0: the file starts with 7 zero bytes, then a C3D header: read as a C3D file from byte offset 7"
patch_c3d q-ptr0.c3d "$S1" 0 0
quirk "parameter pointer 0" q-ptr0.c3d "byte offset 0: the parameter section is said to start at block 0, which is impossible; block 2 holds one: read from there"
patch_c3d q-ptr5.c3d "$S1" 0 5
quirk "parameter pointer wrong" q-ptr5.c3d "byte offset 0: the parameter section is said to start at block 5, which holds none; block 2 holds one: read from there"
patch_c3d q-hkey.c3d "$S1" 1 81
quirk "header key byte 0x51" q-hkey.c3d "byte offset 1: the key byte is 0x51, not 0x50, but the rest is a C3D file: read"
patch_c3d q-bare.c3d "$S1" 515 1
quirk "processor type 1" q-bare.c3d "byte offset 515: processor type 1, read as 84 (Intel)"
patch_c3d q-nblk1.c3d "$S1" 514 1
quirk "parameter blocks 1 of 9" q-nblk1.c3d "byte offset 514: the parameter section says it has 1 block, but its records run on to block 9: read to its last record"
patch_c3d q-nblk0.c3d "$S1" 514 0
quirk "parameter blocks 0" q-nblk0.c3d "byte offset 514: the parameter section says it has 0 blocks, but its records run on to block 9: read to its last record"
patch_c3d q-used.c3d "$S1" 2 25 0
quirk "header point count off" q-used.c3d "the header says 25 points and 64 analog words a frame, the parameters (POINT:USED, ANALOG:USED and the rates) 26 and 64: 26 and 64 fit the file's size, and are read"
patch_c3d q-dstart.c3d "$S1" 16 0 0
quirk "DATA_START in POINT only" q-dstart.c3d "byte offset 16: the header's data start block is 0, not set: POINT:DATA_START's 11 is read"
# SUBJECT:WEIGHT's record at byte 4026 names group 5 in its second byte:
# group 9 is none of the file's.
patch_c3d q-orphan.c3d "$S1" 4027 9
quirk "a parameter of no group" q-orphan.c3d "1 parameter of no group in the file (a group number no group has): ignored"
# The parameter section's first two bytes (its "key" 0x50 and pointer)
# mean nothing after a header, as the specification says: ignored, no
# warning.
patch_c3d q-pkey.c3d "$S1" 512 0 0
c3dtobp q-pkey.c3d > q.tsv 2> q.err
assert_eq "$(cat q.err)" "" "parameter section key bytes: no warning"
grep -v '^#' q.tsv | cmp -s - clean.tsv || fail "parameter section key bytes: markers differ"; ok
# A key byte that is wrong in a file that is no C3D file stays refused.
# Fixed bytes, not random ones: block 2 with no processor byte, and
# block 2 that looks like a parameter section (processor byte 84, 85 or
# 86) whose first record is a parameter of an unknown data type.
nokey() { # NAME BYTE3-OF-BLOCK2
	perl -e 'my $b = "\x02\x51" . ("\xa7" x 510);
	         my $p = "\x01\x50\x02" . chr($ARGV[0]) . "\x01\x01A\x05\x00\x86";
	         print $b, $p, "\xa7" x (1488 - length $p);' "$2" > "$1"
	expect_err 1 "c3dtobp: $1: byte offset 1: not a C3D file (key byte is 0x51, expected 0x50)" c3dtobp "$1"
}
nokey q-nokey.c3d 7
nokey q-nokey-84.c3d 84
nokey q-nokey-85.c3d 85
nokey q-nokey-86.c3d 86
# More than 65535 frames (70000 of one point, independent truth: frame k
# holds (k, 0, 1000 + k) mm): POINT:FRAMES at its 16-bit limit and nothing
# else, or cut to 16 bits beside TRIAL's two-word fields, or cut to 16
# bits alone; POINT:LONG_FRAMES is the convention and needs no warning.
M=$BP_SRC/tests/cli/badinput/mkc3d.pl
long_ok() { # NAME FILE: 70000 frames, the last one right
	c3dtobp "$2" > q.tsv 2> q.err || fail "$1: $(cat q.err)"
	assert_eq "$(grep '^# end' q.tsv)" "# end 70000" "$1: frames"
	assert_eq "$(grep -v '^#' q.tsv | tail -n 1)" "69999	699.99	69999	0	70999" "$1: the last frame"
}
perl "$M" q-cap.c3d FH 70000 cap
long_ok "POINT:FRAMES 65535" q-cap.c3d
assert_eq "$(cat q.err)" "c3dtobp: q-cap.c3d: warning: POINT:FRAMES says 65535 frames (the most 16 bits hold, and nothing says more), but the file holds 70000: read as 70000 frames" "POINT:FRAMES 65535: warning"
perl "$M" q-trial.c3d FH 70000 trial
long_ok "POINT:FRAMES cut, TRIAL fields" q-trial.c3d
assert_eq "$(cat q.err)" "c3dtobp: q-trial.c3d: warning: POINT:FRAMES says 4464 frames, TRIAL:ACTUAL_START_FIELD/END_FIELD 70000: POINT:FRAMES is that count cut to 16 bits, the TRIAL count is read" "TRIAL fields: warning"
perl "$M" q-wrap.c3d FH 70000
long_ok "POINT:FRAMES cut to 16 bits" q-wrap.c3d
assert_eq "$(cat q.err)" "c3dtobp: q-wrap.c3d: warning: POINT:FRAMES says 4464 frames (the file's count cut to 16 bits), but the file holds 70000: read as 70000 frames" "cut POINT:FRAMES: warning"
perl "$M" q-long.c3d FH 70000 70000
long_ok "POINT:LONG_FRAMES" q-long.c3d
assert_eq "$(cat q.err)" "" "POINT:LONG_FRAMES: no warning"
# The zero bytes that pad the last block are no frames.
{ cat q-cap.c3d; head -c 200 /dev/zero; } > q-pad.c3d
long_ok "POINT:FRAMES 65535, the last block padded" q-pad.c3d

# Robustness: truncated and bit-flipped copies of one file.  Every run must
# end with 0 or 1 (a message "c3dtobp: FILE: ..."), never a crash.
src=$D/Sample02-pc_int.c3d
size=$(wc -c < "$src")
run_one() {
	set +e
	c3dtobp "$1" > /dev/null 2> fz.err
	rc=$?
	set -e
	case $rc in
	0) nok=$((nok + 1)) ;;
	1) nerr=$((nerr + 1))
	   head -n 1 fz.err | grep -q "^c3dtobp: $1: " || fail "$2: message '$(head -n 1 fz.err)'" ;;
	*) cat fz.err >&2; fail "$2: exit status $rc" ;;
	esac
}
# Under valgrind (make check-valgrind) a run costs about a second, and the
# 480 copies would pass ctest's 600 s: a tenth of them there (the sanitizer
# build runs them all).
stride=1
[ "${BP_VALGRIND:-0}" = 1 ] && stride=10
nok=0 nerr=0 ntrunc=0
for n in 0 1 2 3 4 100 511 512 513 515 516 600 1023 1024 1030 2048 \
	$(seq 2100 $((397 * stride)) $size) $((size - 1)); do
	head -c "$n" "$src" > cut.c3d
	run_one cut.c3d "truncated to $n bytes"
	ntrunc=$((ntrunc + 1))
done
# A file cut in its data is an error naming a byte offset.
head -c $((size / 2)) "$src" > cut.c3d
expect_err 1 "c3dtobp: cut.c3d: byte offset" c3dtobp cut.c3d
# Bit flips: header and parameter section (where offsets live) mostly.
nflip=0
seed=1
for i in $(seq 1 $((400 / stride))); do
	seed=$(( (seed * 1103515245 + 12345) % 2147483648 ))
	if [ $((i % 4)) -eq 0 ]; then off=$((seed % size)); else off=$((seed % 2048)); fi
	bit=$(( (seed / 4096) % 8 ))
	cp "$src" flip.c3d
	byte=$(od -An -tu1 -j "$off" -N1 "$src")
	nb=$(( byte ^ (1 << bit) ))
	printf "\\$(printf %03o "$nb")" | dd of=flip.c3d bs=1 seek="$off" conv=notrunc status=none
	run_one flip.c3d "bit $bit of byte $off flipped"
	nflip=$((nflip + 1))
done
# Random byte runs overwriting the parameter section.
for i in $(seq 1 $((60 / stride))); do
	seed=$(( (seed * 1103515245 + 12345) % 2147483648 ))
	off=$((512 + seed % 1536))
	cp "$src" flip.c3d
	head -c 4096 /dev/zero | tr '\0' "\\$(printf %03o $(( (seed / 65536) % 256 )))" |
		head -c $(( 1 + seed % 64 )) | dd of=flip.c3d bs=1 seek="$off" conv=notrunc status=none
	run_one flip.c3d "bytes overwritten at $off"
	nflip=$((nflip + 1))
done
printf 'fuzz: %d truncated, %d corrupted copies: %d read, %d refused\n' \
	"$ntrunc" "$nflip" "$nok" "$nerr"
[ "$nerr" -gt "$ntrunc" ] || fail "too few refusals"; ok
done_ok
