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
