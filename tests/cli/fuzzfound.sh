#!/bin/bash
# Inputs found by the fuzz harnesses (tests/fuzz/, doc/fuzzing.md) that
# once hung or misbehaved, run through the programs: each must end with the
# documented result.  (The harnesses rerun the whole corpus themselves.)
. "$(dirname "$0")/lib.sh"
D=$BP_SRC/tests/cli/data

# A 1.5 KB C3D file claiming 65488 points and no frames: opening it was
# quadratic in the points (more than 15 s under ASan), and c3dtobp wrote a
# stream of 196466 columns that no program reads back.
# (Its POINT:USED says 39 points: a warning comes first, silenced here.)
cp "$D/c3d-65488-points.c3d" q.c3d
expect_err 1 "c3dtobp: q.c3d: 65488 points make 196466 columns, more than a stream holds (65536)" \
	c3dtobp -q q.c3d
c3dtobp -p 'P6548*' q.c3d > q.tsv
assert_eq "$(grep -v '^#' q.tsv | head -n 1 | tr '\t' '\n' | wc -l)" 32 "columns of 10 points"
assert_eq "$(grep -c '^# c3d.points: 65488$' q.tsv)" 1 "points of the file"
assert_eq "$(grep -v '^#' q.tsv | head -n 1 | cut -f 3,30)" "$(printf 'P6548.x\tP65488.x')" "names"
# And the result is a stream the other programs read.
addnoise -q -S 1 q.tsv > n.tsv
assert_eq "$(tail -n 1 n.tsv)" "# end 0" "an empty table read back"

# POINT:FRAMES stored as a float of 4e18 (fuzz_c3d, 2026-12-15): the frame
# count times the frame size overflowed a long long (UB) before the file
# was found too short.
cp "$D/c3d-frames-overflow.c3d" f.c3d
expect_err 1 "c3dtobp: f.c3d: POINT:FRAMES is 4.00581e+18" c3dtobp f.c3d

# ANALOG:RATE / POINT:RATE of some 3e33 (fuzz_c3d, issue 20): comparing
# the header's counts with the parameters' converted a double out of the
# range of size_t (UB); the ratio must now be a count a header holds.
cp "$BP_SRC/tests/fuzz/corpus/c3d/bug-analog-rate-ratio.c3d" r.c3d
expect_err 1 "c3dtobp: r.c3d: byte offset 1516: truncated: 3 frames of 624 bytes" c3dtobp r.c3d

done_ok
