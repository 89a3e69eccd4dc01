#!/bin/bash
# The TRC round trip on the OpenSim Rajagopal trials (not in the tree:
# their licence is unstated; make check-external BP_TRC_DIR=DIR): read
# then written gives the same numbers, and the right thigh cluster is
# there.  tests/cli/trc.sh runs the same round trips on TRC files made
# from the C3D samples in the tree.
. "$(dirname "$0")/lib.sh"

D=$(trc_dir)
for f in rajagopal-static_walk_1.trc rajagopal-motion_capture_walk.trc; do
	trctobp "$D/$f" > r.tsv
	bptotrc r.tsv > r.trc
	nm=$(sed -n 3p "$D/$f" | awk '{ print $4 }')
	nf=$(sed -n 3p "$D/$f" | awk '{ print $3 }')
	assert_eq "$(grep '^# end' r.tsv)" "# end $nf" "$f: frames"
	assert_eq "$(grep -v '^#' r.tsv | head -n 1 | tr '\t' '\n' | grep -c '\.x$')" "$nm" "$f: markers"
	for p in R.TH1 R.TH2 R.TH3 R.Knee R.Ankle; do
		grep -v '^#' r.tsv | head -n 1 | grep -q "	$p\.x	" || fail "$f: $p"
	done; ok
	m=$(paste <(grep -v '^[[:space:]]*$' "$D/$f" | tail -n +6) <(grep -v '^[[:space:]]*$' r.trc | tail -n +6) |
		awk -F '\t' -v n=$((2 + 3 * nm)) '{ for (i = 1; i <= n; i++) { a = $i; b = $(i + n)
			if ((a ~ /^ *$/) != (b ~ /^ *$/)) { print "empty"; exit }
			d = a - b; if (d < 0) d = -d; if (d > m) m = d } } END { print m + 0 }')
	assert_eq "$m" 0 "$f: read then written, same numbers"
done
done_ok
