#!/bin/bash
# Faults (bonepose(7), FAULTS; issue 8):
#  - a producer that dies mid-stream (its output cut by head -c, or the
#    process killed): every consumer reports a stream cut short and exits
#    1, and a pipeline under set -o pipefail fails;
#  - a program that fails part way (bad input after good tables) keeps the
#    whole lines it computed and ends its output with an unterminated line,
#    so that the next program sees a stream cut short even when the failure
#    fell between two tables;
#  - 'prog | head -1' ends the upstream program silently, killed by SIGPIPE
#    (status 141), also when SIGPIPE was ignored by the parent;
#  - a full disk (/dev/full, standard output or -o) is an error for every
#    program (skipped, with a message, where /dev/full is not the full
#    device: lib.sh, need_full);
#  - an interrupted Monte Carlo run: errstats writes the complete trials of
#    a broken stream and exits 1; resuming with --first-trial and merging
#    gives the same bytes as the uninterrupted run.
. "$(dirname "$0")/lib.sh"
for p in fblgen addnoise stagen poseest gskin errstats bptotrc bptomot trctobp c3dtobp; do
	[ -x "$BP_BIN/$p" ] || skip "$p not built yet"
done

fblgen > m.tsv
fblgen --static > s.tsv
gskin m.tsv > k.tsv
n=$(wc -c < m.tsv)

# status_of CMD...: run CMD (a pipeline string) under pipefail; prints the
# status, stderr in err.txt.
status_of() {
	set +e
	bash -c "set -o pipefail; $1" > out.txt 2> err.txt < /dev/null
	echo $?
	set -e
}
# cut_short STATUS PROG CMD: CMD exits STATUS and the first line of its
# stderr is PROG's 'stream cut short' report.
cut_short() {
	got=$(status_of "$3")
	[ "$got" = "$1" ] || fail "'$3' exited $got, expected $1: $(head -c 300 err.txt)"
	grep -q "^$2: <stdin>:[0-9]*: stream cut short" err.txt ||
		fail "'$3': no '$2: <stdin>:LINE: stream cut short' in: $(head -c 300 err.txt)"
	ok
}

# --- a producer dies mid-stream -------------------------------------------
for cut in 100 $((n / 3)) $((n - 3)); do
	cut_short 1 addnoise "head -c $cut m.tsv | addnoise -S 1"
	cut_short 1 stagen "head -c $cut m.tsv | stagen -S 1"
	cut_short 1 poseest "head -c $cut m.tsv | poseest --static s.tsv"
	cut_short 1 gskin "head -c $cut m.tsv | gskin"
	cut_short 1 bptotrc "head -c $cut m.tsv | bptotrc"
	cut_short 1 errstats "head -c $cut m.tsv | errstats -r m.tsv -c FH.x"
done
kn=$(wc -c < k.tsv)
cut_short 1 bptomot "head -c $((kn / 2)) k.tsv | bptomot"
cut_short 1 errstats "head -c $((kn / 2)) k.tsv | errstats -r k.tsv"
# the end line lost, or one row lost
cut_short 1 gskin "grep -v '^# end' m.tsv | gskin"
got=$(status_of "sed 50d m.tsv | gskin")
assert_eq "$got" 1 "one row lost"
grep -q '^gskin: <stdin>:[0-9]*: the end line says 110 rows, but the table has 109 (rows lost?)' err.txt || fail "row lost: $(cat err.txt)"; ok
# a killed producer: the pipeline fails with the producer's signal even
# though the consumer (which fails too) is last
got=$(status_of "sh -c 'head -c $((n / 2)) m.tsv; kill -9 \$\$' | gskin")
assert_eq "$got" 1 "killed producer: the consumer's status under pipefail"
grep -q '^gskin: <stdin>:[0-9]*: stream cut short' err.txt || fail "killed producer: $(cat err.txt)"; ok
got=$(status_of "sh -c 'head -c $((n / 2)) m.tsv; kill -9 \$\$' | gskin | cat > /dev/null")
assert_eq "$got" 1 "pipefail pipeline with a killed producer fails"
got=$(status_of "fblgen | addnoise -S 1 --trials 3 | poseest --static s.tsv | gskin | errstats -r k.tsv > /dev/null")
assert_eq "$got" 0 "the same pipeline, unbroken, succeeds"

# --- a program that fails part way keeps its whole lines, marks the end ---
# Two good tables, then a bad one: the failure falls between tables.
{ cat m.tsv; cat m.tsv; printf '# bonepose images 1\nframe\n# end 0\n'; } > bad3.tsv
got=$(status_of "addnoise -S 1 bad3.tsv > a.tsv")
assert_eq "$got" 1 "addnoise on a bad third table"
grep -q "^addnoise: bad3.tsv:$((2 * $(wc -l < m.tsv) + 1)): unknown stream kind 'images'" err.txt || fail "addnoise: $(cat err.txt)"; ok
assert_eq "$(grep -c '^# end 110$' a.tsv)" 2 "the two complete tables are kept"
assert_eq "$(tail -c 1 a.tsv | od -An -c | tr -d ' ')" "e" "the output ends without a newline"
assert_eq "$(tail -n 1 a.tsv)" "# bonepose: the program writing this stream failed; the stream is incomplete" "the failure line"
cut_short 1 gskin "gskin < a.tsv"
# ... and down a pipeline, the consumers keep the complete trials too
got=$(status_of "addnoise -S 1 bad3.tsv | poseest --static s.tsv | gskin | errstats -r k.tsv > st.tsv")
assert_eq "$got" 1 "a pipeline over a failing stage fails"
assert_eq "$(grep -c '^estimate	1	110	' st.tsv)" 2 "errstats wrote the two complete trials"
# a failure inside a table's rows: the rows before it are kept, no partial row
head -c $((n / 2)) m.tsv > half.tsv
got=$(status_of "gskin half.tsv > g.tsv")
assert_eq "$got" 1 "gskin on half a stream"
tail -n 1 g.tsv | grep -q '^# bonepose: the program writing this stream failed' || fail "gskin: no failure line"; ok
awk -F '\t' '/^[0-9]/ && NF != 8 { exit 1 }' g.tsv || fail "gskin: a partial row was written"; ok
# a bad row at frame 5000 of a long table, and at frame 5 of a short one
# (issue 17, item 1): every complete row before it is kept, whichever row
# writer the program uses (bp_writer_row_from() in addnoise, poseest and
# stagen --static; bp_writer_num() and bp_writer_endrow() in gskin and the
# importers), then the failure line
fblgen --cycles 50 > f5500.tsv
bad_at() {   # bad_at FRAME NROWS < STREAM: FH.x of FRAME unreadable
	awk -F '\t' -v OFS='\t' -v f="$1" -v n="$2" '
		/^# end / { print "# end " n; next }
		/^#/ || !h { if (!/^#/) h = 1; print; next }
		$1 >= n { next }
		$1 == f { $3 = "x" } { print }'
}
bad_at 5000 5500 < f5500.tsv > bad5000.tsv
bad_at 5 20 < f5500.tsv > bad5.tsv
bptotrc f5500.tsv | awk -F '\t' -v OFS='\t' 'NR > 6 && $1 == 5001 { $3 = "x" } { print }' > bad5000.trc
for f in 5000 5; do
	for cmd in "addnoise -S 1 bad$f.tsv" "poseest --static s.tsv bad$f.tsv" \
		"stagen -S 1 --static bad$f.tsv" "gskin bad$f.tsv" \
		"gskin -p p.tsv bad$f.tsv" "poseest --static s.tsv -p p.tsv bad$f.tsv"; do
		got=$(status_of "$cmd > kept.tsv")
		assert_eq "$got" 1 "'$cmd' exit status"
		grep -q "bad$f.tsv:[0-9]*: column 'FH.x': invalid number 'x'" err.txt ||
			fail "'$cmd': $(head -c 300 err.txt)"; ok
		for out in kept.tsv p.tsv; do
			case $out:$cmd in p.tsv:*-p*|kept.tsv:*) ;; *) continue ;; esac
			assert_eq "$(grep -c '^[0-9]' "$out")" "$f" "'$cmd': complete rows kept in $out"
			assert_eq "$(grep '^[0-9]' "$out" | tail -n 1 | cut -f 1)" "$((f - 1))" "'$cmd': the last row kept in $out"
			assert_eq "$(tail -n 1 "$out")" "# bonepose: the program writing this stream failed; the stream is incomplete" "'$cmd': the failure line in $out"
		done
		rm -f p.tsv
	done
done
got=$(status_of "trctobp bad5000.trc > kept.tsv")
assert_eq "$got" 1 "trctobp on a bad row at frame 5000"
assert_eq "$(grep -c '^[0-9]' kept.tsv)" 5000 "trctobp: complete rows kept"
# The importers' partial output is no complete table (issue 20, item 7):
# no end line, the failure line last, and the next program refuses it
# (read from the file, or piped on).  A TRC file with a bad row, cut
# inside a row or cut at a line's end; a C3D file cut inside its frames.
importer_cut() {   # importer_cut NAME CMD ROWS: CMD > kept.tsv fails, keeps ROWS
	got=$(status_of "$2 > kept.tsv")
	cp err.txt kept.err
	assert_eq "$got" 1 "$1: exit status"
	assert_eq "$(grep -c '^[0-9]' kept.tsv)" "$3" "$1: complete rows kept"
	assert_eq "$(grep -c '^# end' kept.tsv || true)" 0 "$1: no end line"
	assert_eq "$(tail -n 1 kept.tsv)" "# bonepose: the program writing this stream failed; the stream is incomplete" "$1: the failure line"
	cut_short 1 addnoise "addnoise -S 1 < kept.tsv"
	cut_short 1 gapfill "cat kept.tsv | gapfill"
}
importer_cut "trctobp, bad row" "trctobp bad5000.trc" 5000
# the first 50 of the 5500 rows NumFrames announces, then the same cut 7
# bytes into row 50; row 30 made bad
bptotrc f5500.tsv | head -n 56 > cutline.trc
importer_cut "trctobp, cut at a line's end" "trctobp cutline.trc" 50
grep -q '^trctobp: cutline.trc:56: the file ends after 50 complete data rows, but NumFrames says 5500: cut short' kept.err ||
	fail "cut TRC: $(cat kept.err)"; ok
head -c -7 cutline.trc > cutrow.trc
importer_cut "trctobp, cut inside a row" "trctobp cutrow.trc" 49
awk -F '\t' -v OFS='\t' 'NR == 36 { $4 = "1e999" } { print }' cutline.trc > badrow.trc
importer_cut "trctobp, bad row 30" "trctobp badrow.trc" 29
# Sample01-Eb015pi: frames of 336 bytes from byte 5120 (header words 9, 2,
# 3): cut 100 bytes into frame 100, its first 100 frames are kept, as the
# whole file gives them.
S=$BP_SRC/tests/data/Sample01-Eb015pi.c3d
head -c $((5120 + 100 * 336 + 100)) "$S" > cut.c3d
importer_cut "c3dtobp, cut in its frames" "c3dtobp cut.c3d" 100
c3dtobp "$S" | grep '^[0-9]' | head -n 100 > whole100.tsv
grep '^[0-9]' kept.tsv | cmp -s - whole100.tsv || fail "c3dtobp: the kept rows differ from the whole file's"; ok
grep -q "^c3dtobp: cut.c3d: byte offset $((5120 + 100 * 336 + 100)): truncated: 450 frames of 336 bytes" kept.err ||
	fail "c3dtobp cut: $(cat kept.err)"; ok
# --trials on a stream of two tables (issue 17, item 15): refused before
# the first trial is written, at the second table's first line
cat m.tsv m.tsv > two.tsv
for cmd in "addnoise -S 1 -n 3" "stagen -S 1 -n 3" "stagen -S 1 --static -n 3"; do
	for how in "two.tsv" "< two.tsv" "- < two.tsv"; do
		got=$(status_of "$cmd $how > t3.tsv")
		assert_eq "$got" 1 "'$cmd $how' exit status"
		grep -q "^${cmd%% *}: [^:]*:$(($(wc -l < m.tsv) + 1)): --trials needs an input of a single table" err.txt ||
			fail "'$cmd $how': $(cat err.txt)"; ok
		assert_eq "$(wc -c < t3.tsv)" 0 "'$cmd $how': nothing written"
	done
done
# a program that fails before writing anything writes nothing
got=$(status_of "gskin k.tsv > none.tsv")
assert_eq "$got" 1 "gskin on a kinematics stream"
assert_eq "$(wc -c < none.tsv)" 0 "no output before the failure, none after"

# --- an output that is an input, two outputs that are one file ---------
# (issue 17, item 2): refused before anything is written or truncated,
# whatever the names (./x and x) and whichever the program opens first;
# the file is left byte for byte as it was.
bptotrc m.tsv > in.trc
perl "$BP_SRC/tests/cli/badinput/mkc3d.pl" in.c3d FH,LE,ME 3
errstats -r k.tsv k.tsv > stin.tsv
cp "$BP_SRC/data/stagen-table2.tsv" sta.tsv
cp "$BP_SRC/data/gait-normative.tsv" pat.tsv
cp "$BP_SRC/data/subject-male-1.8m.tsv" subj.tsv
printf '# bonepose fblparams 1\nL_ACL\n29.9\n# end 1\n' > par.tsv
# same_file_refused FILE CMD: CMD (naming FILE as an input and an output)
# exits 1 saying so, and FILE is unchanged
same_file_refused() {
	cp "$1" keep.bin
	got=$(status_of "$2")
	assert_eq "$got" 1 "'$2' exit status"
	grep -Eq "^${2%% *}: [^ ]*: (the output file is an input|the input file is an output|two outputs name one file)" err.txt ||
		fail "'$2': $(head -c 300 err.txt)"; ok
	cmp -s "$1" keep.bin || fail "'$2' changed $1"; ok
}
for f in m.tsv ./m.tsv "$T/m.tsv"; do
	cp m.tsv x.tsv
	for cmd in "addnoise -S 1 -o $f m.tsv" "addnoise -S 1 --trials 2 -o $f m.tsv" \
		"stagen -S 1 -o $f m.tsv" "stagen -S 1 --static -o $f m.tsv" \
		"poseest --static s.tsv -o $f m.tsv" "gskin -o $f m.tsv" \
		"gskin -o x.tsv -p $f m.tsv" "errstats -r m.tsv -c FH.x -o $f m.tsv" \
		"errstats -r m.tsv -c FH.x -t -o $f m.tsv" "bptotrc -o $f m.tsv" \
		"addnoise -S 1 -o $f < m.tsv" "gskin -o $f - < m.tsv"; do
		same_file_refused m.tsv "$cmd"
	done
	same_file_refused m.tsv "gskin -o ${f%m.tsv}x.tsv -p x.tsv m.tsv"
	same_file_refused m.tsv "poseest --static s.tsv -o ${f%m.tsv}x.tsv -p x.tsv m.tsv"
done
same_file_refused k.tsv "bptomot -o ./k.tsv k.tsv"
same_file_refused k.tsv "errstats -r ./k.tsv -o k.tsv m.tsv"
same_file_refused k.tsv "errstats -r k.tsv -o ./k.tsv k.tsv"
same_file_refused stin.tsv "errstats --merge stin.tsv -o ./stin.tsv"
same_file_refused s.tsv "poseest --static s.tsv -o ./s.tsv m.tsv"
same_file_refused in.trc "trctobp -o ./in.trc in.trc"
same_file_refused in.trc "trctobp -o in.trc < in.trc"
same_file_refused in.c3d "c3dtobp -o ./in.c3d in.c3d"
same_file_refused sta.tsv "stagen -S 1 --table sta.tsv -o ./sta.tsv m.tsv"
same_file_refused pat.tsv "fblgen --pattern pat.tsv -o ./pat.tsv"
same_file_refused subj.tsv "fblgen --subject subj.tsv -o ./subj.tsv"
same_file_refused par.tsv "fblgen --params par.tsv -o ./par.tsv"
# bptidy's blocks for gnuplot, bpplot's script and figure (issue 20): the
# one output path, bpplot's before it runs gnuplot (none is needed here)
for cmd in "bptidy -b -o ./m.tsv m.tsv" "bptidy -b -o m.tsv < m.tsv" \
	"bptidy -o ./m.tsv m.tsv" "bptidy -b m.tsv >> m.tsv"; do
	same_file_refused m.tsv "$cmd"
done
for cmd in "bpplot --script ./k.tsv -o k.png k.tsv" "bpplot --script k.tsv -o k.png < k.tsv" \
	"bpplot -T png -o ./k.tsv k.tsv" "bpplot -T svg -o k.tsv < k.tsv" \
	"bpplot -T svg -o - k.tsv >> k.tsv" "bpplot --script - -o k.png k.tsv >> k.tsv"; do
	same_file_refused k.tsv "$cmd"
done
# standard output that is the input: refused (the shell has truncated a
# '>' file already; '>>' would read the program's own output back)
cp m.tsv x.tsv
got=$(status_of "gskin x.tsv >> x.tsv")
assert_eq "$got" 1 "gskin x.tsv >> x.tsv"
grep -q "^gskin: <stdout>: the output file is an input" err.txt || fail "gskin x.tsv >> x.tsv: $(cat err.txt)"; ok
cmp -s x.tsv m.tsv || fail "gskin x.tsv >> x.tsv wrote to x.tsv"; ok
# standard input named twice
got=$(status_of "errstats -r - < k.tsv")
assert_eq "$got" 1 "errstats -r - with the estimate on standard input"
grep -q "^errstats: <stdin>: standard input is named as two inputs" err.txt || fail "errstats -r -: $(cat err.txt)"; ok
# what may be shared still is: one input twice, /dev/null as -p and output
errstats -r k.tsv k.tsv > /dev/null
gskin -p /dev/null m.tsv > /dev/null
gskin -o /dev/null < m.tsv
ok

# --- | head ends upstream programs silently -------------------------------
fblgen --cycles 40 > big.tsv
gskin big.tsv > bigk.tsv
bptotrc big.tsv > big.trc
perl "$BP_SRC/tests/cli/badinput/mkc3d.pl" big.c3d \
	"$(seq -f 'M%03g' -s , 1 40 | sed 's/,$//')" 3000
errstats -r k.tsv <(addnoise -S 1 --trials 2000 -s 0 m.tsv | gskin) > bigst.tsv
for cmd in "fblgen --cycles 40" "addnoise -S 1 --trials 20 m.tsv" \
	"stagen -S 1 --trials 20 m.tsv" "poseest --static s.tsv big.tsv" \
	"gskin big.tsv" "errstats -r k.tsv <(addnoise -S 1 --trials 2000 -s 0 m.tsv | gskin)" \
	"errstats --merge bigst.tsv" "bptotrc big.tsv" "bptomot bigk.tsv" \
	"trctobp big.trc" "c3dtobp big.c3d"; do
	for ign in "" "trap '' PIPE; "; do
		set +e
		bash -c "$ign$cmd 2> err.txt | head -n 1 > /dev/null; exit \${PIPESTATUS[0]}"
		got=$?
		set -e
		case $got in
		141|0) ;;
		*) fail "'$ign$cmd | head -1' exited $got: $(head -c 300 err.txt)" ;;
		esac
		# (under BP_VALGRIND, memcheck's own report of a process killed
		# mid-run, the memory it still held, is not the program's)
		grep -v '^==[0-9]*==' err.txt > err2.txt || true
		[ ! -s err2.txt ] || fail "'$ign$cmd | head -1' said: $(head -c 300 err2.txt)"
		ok
	done
done
# a big output is ended by the signal, not by finishing
set +e
bash -c "trap '' PIPE; fblgen --cycles 40 2> err.txt | head -n 1 > /dev/null; exit \${PIPESTATUS[0]}"
got=$?
set -e
assert_eq "$got" 141 "fblgen | head: killed by SIGPIPE although the parent ignored it"

# --- a full disk is an error for every program ----------------------------
printf 'PathFileType\t4\t(X/Y/Z)\tt.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n100\t100\t1\t1\tmm\t100\t1\t1\nFrame#\tTime\tFH\nX1\tY1\tZ1\n\n1\t0\t1\t2\t3\n' > t.trc
perl "$BP_SRC/tests/cli/badinput/mkc3d.pl" ok.c3d FH,LE,ME 3
errstats -r k.tsv k.tsv > st1.tsv
if need_full "a full disk for every program: standard output, -o, --pose, --version, --help"; then
for cmd in "fblgen" "fblgen --static" "addnoise -S 1 m.tsv" "stagen -S 1 m.tsv" \
	"poseest --static s.tsv m.tsv" "gskin m.tsv" "errstats -r k.tsv k.tsv" \
	"errstats -r k.tsv -t k.tsv" "errstats --merge st1.tsv" "bptotrc m.tsv" \
	"bptomot k.tsv" "trctobp t.trc" "c3dtobp ok.c3d"; do
	prog=${cmd%% *}
	for out in "> $FULL" "-o $FULL"; do
		got=$(status_of "$cmd $out")
		assert_eq "$got" 1 "'$cmd $out' exit status"
		grep -q "^$prog: .*No space left on device" err.txt || fail "'$cmd $out': $(cat err.txt)"
		ok
		# one message, not the program's and then the exit check's
		assert_eq "$(wc -l < err.txt)" 1 "'$cmd $out': lines on stderr"
	done
done
got=$(status_of "gskin -p $FULL m.tsv > /dev/null")
assert_eq "$got" 1 "gskin --pose $FULL"
got=$(status_of "poseest --static s.tsv -p $FULL m.tsv > /dev/null")
assert_eq "$got" 1 "poseest --pose $FULL"
for p in fblgen addnoise stagen poseest gskin errstats bptotrc bptomot trctobp c3dtobp; do
	got=$(status_of "$p --version > $FULL")
	assert_eq "$got" 1 "$p --version > $FULL"
	got=$(status_of "$p --help > $FULL")
	assert_eq "$got" 1 "$p --help > $FULL"
done
fi

# --- an interrupted Monte Carlo run loses no complete trial ---------------
addnoise -S 7 --trials 6 m.tsv > n6.tsv
poseest --static s.tsv n6.tsv | gskin | errstats -r k.tsv > full.tsv
c6=$(wc -c < n6.tsv)
# cut inside trial 3 (of 0-5): trials 0, 1 and 2 are complete
got=$(status_of "head -c $((c6 * 7 / 12)) n6.tsv | poseest --static s.tsv | gskin | errstats -r k.tsv > part.tsv")
assert_eq "$got" 1 "the interrupted run fails"
grep -q '^errstats: <stdin>:[0-9]*: stream cut short.*; the 3 complete trials before it are written$' err.txt ||
	fail "errstats on the interrupted run: $(grep errstats err.txt)"; ok
assert_eq "$(awk -F '\t' '$1 == "estimate" && $2 == 1' part.tsv | wc -l)" 3 "three trial rows"
# the complete trials are exactly those of the full run
assert_eq "$(awk -F '\t' '$1 == "estimate" && $2 == 1' part.tsv)" \
	"$(awk -F '\t' '$1 == "estimate" && $2 == 1' full.tsv | head -n 3)" "complete trials unchanged"
# resume from trial 3 and merge: the pooled rows are those of the full run
addnoise -S 7 --first-trial 3 --trials 3 m.tsv | poseest --static s.tsv | gskin |
	errstats -r k.tsv > rest.tsv
errstats --merge part.tsv rest.tsv > merged.tsv
assert_eq "$(grep -v '^#' merged.tsv)" "$(grep -v '^#' full.tsv)" "resumed and merged = uninterrupted"
# the broken output of errstats itself is still a complete stats stream
assert_eq "$(tail -n 1 part.tsv)" "# end 4" "part.tsv is a complete table"

# --- bpplot's figure and script, bptidy's blocks (issue 20) -------------
# A full disk is an error.  A stand-in for gnuplot writes a whole SVG of
# 200 kB (more than any buffer) to bpplot, so that this runs without
# gnuplot too; the full device is also named through a symbolic link,
# which stays (bpplot used to remove its output first, then gnuplot,
# which reports no write error, wrote a regular file there).
cat > fakegp <<'END'
#!/bin/sh
cat > /dev/null
printf '<?xml version="1.0"?>\n<svg>\n'
awk 'BEGIN { for (i = 0; i < 4000; i++) printf "<!-- %045d -->\n", i }'
printf '</svg>\n'
END
chmod +x fakegp
ln -s "$FULL" full.svg
if need_full "bpplot and bptidy -b on a full disk"; then
	for cmd in "bptidy -b m.tsv > $FULL" "bptidy -b -o $FULL m.tsv" \
		"bpplot --script $FULL -o k.png k.tsv" "bpplot --script - -o k.png k.tsv > $FULL" \
		"BP_GNUPLOT=./fakegp bpplot -T svg -o - k.tsv > $FULL" \
		"BP_GNUPLOT=./fakegp bpplot -T svg -o $FULL k.tsv" \
		"BP_GNUPLOT=./fakegp bpplot -o full.svg k.tsv"; do
		got=$(status_of "$cmd")
		assert_eq "$got" 1 "'$cmd' exit status"
		grep -Eq "^(bpplot|bptidy): write error: No space left on device$" err.txt || fail "'$cmd': $(cat err.txt)"; ok
		assert_eq "$(wc -l < err.txt)" 1 "'$cmd': lines on stderr"
	done
	[ -L full.svg ] && [ "$(readlink full.svg)" = "$FULL" ] && [ -c "$FULL" ] ||
		fail "bpplot -o full.svg replaced the link to the full device"; ok
fi
# An output is opened and written through, never removed or replaced
# (issue 20): a symbolic link to a file (the file is written), one to
# /dev/null, a FIFO (its reader gets the figure); the paths stay as they
# were.
./fakegp < /dev/null > want.svg
ln -s target.svg link.svg
BP_GNUPLOT=./fakegp bpplot -o link.svg k.tsv
[ -L link.svg ] && cmp -s target.svg want.svg || fail "bpplot -o LINK: not written through the link"; ok
bptidy -b m.tsv > want.txt
ln -s target.txt link.txt
bptidy -b -o link.txt m.tsv
[ -L link.txt ] && cmp -s target.txt want.txt || fail "bptidy -b -o LINK: not written through the link"; ok
ln -s /dev/null null.svg
BP_GNUPLOT=./fakegp bpplot -o null.svg k.tsv
[ -L null.svg ] && [ "$(readlink null.svg)" = /dev/null ] && [ -c /dev/null ] || fail "bpplot -o LINK-TO-/dev/null"; ok
mkfifo fig.fifo
timeout 60 cat fig.fifo > got.svg &
BP_GNUPLOT=./fakegp timeout 60 bpplot -T svg -o fig.fifo k.tsv
wait $!
[ -p fig.fifo ] && cmp -s got.svg want.svg || fail "bpplot -o FIFO: the FIFO replaced, or its reader without the figure"; ok

done_ok
