#!/bin/bash
# fblgen end to end: frames, metadata, rigidity of the segments and the
# ligament lengths in the written stream, the static frame, parameters,
# reproducibility and bad input.
. "$(dirname "$0")/lib.sh"

fblgen > nom.tsv
assert_eq "$(col nom.tsv frame | wc -l)" 110 "1.1 s at 100 Hz"
assert_eq "$(col nom.tsv time | tail -n 1)" 1.09 "last time"
for k in 'landmarks: FH LE ME MC LC MM LM' 'cluster.thigh4: ATH1 ATH2 LTH3 PTH1' \
	'cluster.thigh12: ATH1 ATH2 ATH3 ATH4 LTH1 LTH2 LTH3 LTH4 PTH1 PTH2 PTH3 PTH4' \
	'cycle-duration: 1.1' 'rate: 100' 'side: right' \
	'fbl: L_ACL 29.9, L_PCL 32.2, D_femur 12.7, D_tibia 30.5, alpha0 10, theta0 15'; do
	grep -qxF "# $k" nom.tsv || fail "metadata '# $k' missing"; ok
done
grep -q '^# segment.femur: FH LE ME ATH1 .* PTH4$' nom.tsv || fail "segment.femur"; ok
grep -q '^# segment.tibia: MC LC MM LM ASH1 LSH1 LSH2 PSH1$' nom.tsv || fail "segment.tibia"; ok
grep -q '^# provenance: fblgen ' nom.tsv || fail "provenance"; ok
assert_eq "$(tail -n 1 nom.tsv)" "# end 110" "end line"

# dist FILE A B: |A - B| per frame.
dist() {
	paste <(col "$1" "$2.x") <(col "$1" "$2.y") <(col "$1" "$2.z") \
	      <(col "$1" "$3.x") <(col "$1" "$3.y") <(col "$1" "$3.z") |
	awk '{ printf "%.12f\n", sqrt(($1-$4)^2 + ($2-$5)^2 + ($3-$6)^2) }'
}
# range: max - min of a column of numbers.
range() { awk 'NR == 1 { a = b = $1 } { if ($1 < a) a = $1; if ($1 > b) b = $1 }
	END { printf "%.12f\n", b - a }'; }

# Rigidity: distances within a segment are constant (the stream carries 9
# decimals, so each distance may move by up to about 2e-9 mm when read
# back; the library itself holds 1e-9, see check_fbl).
for pair in "FH LE" "ATH1 PTH4" "LTH3 ME" "ATH2 LTH1" "MC LM" "LC ASH1" "PSH1 MM" "LSH2 MC"; do
	set -- $pair
	assert_close "$(dist nom.tsv "$1" "$2" | range)" 0 4e-9 "rigid $1-$2"
done
# ... while points of different segments move against each other.
r=$(dist nom.tsv LE MC | range)
awk -v r="$r" 'BEGIN { exit !(r > 1) }' || fail "LE-MC should change: $r"; ok

# Ligament lengths at every frame.
fblgen --attachments > att.tsv
grep -qxF '# landmarks: FH LE ME ACLF PCLF MC LC MM LM ACLT PCLT' att.tsv || fail "attachments as landmarks"; ok
assert_close "$(dist att.tsv ACLF ACLT | range)" 0 4e-9 "ACL constant"
assert_close "$(dist att.tsv PCLF PCLT | range)" 0 4e-9 "PCL constant"
assert_close "$(dist att.tsv ACLF ACLT | head -n 1)" 29.9 2e-9 "ACL length"
assert_close "$(dist att.tsv PCLF PCLT | head -n 1)" 32.2 2e-9 "PCL length"
assert_close "$(dist att.tsv ACLF PCLF | range)" 0 4e-9 "D_femur constant"
assert_close "$(dist att.tsv ACLT PCLT | head -n 1)" 30.5 2e-9 "D_tibia"
fblgen --attachments --l-acl 31 --d-tibia 28 > att2.tsv
assert_close "$(dist att2.tsv ACLF ACLT | tail -n 1)" 31 2e-9 "--l-acl"
assert_close "$(dist att2.tsv ACLT PCLT | tail -n 1)" 28 2e-9 "--d-tibia"

# Static: one frame, thigh upright, the femoral head at the hip height.
fblgen --static > st.tsv
assert_eq "$(col st.tsv frame)" 0 "one static frame"
assert_eq "$(col st.tsv FH.y)" 950 "FH height"
assert_eq "$(col st.tsv LE.y)" 510 "LE 440 mm below FH"
grep -q '^# cycle-duration' st.tsv && fail "static has no cycle"; ok

# Walking: the hip centre moves forward at the speed, and stays put with
# --no-progression; --no-hip keeps the thigh upright.
assert_close "$(col nom.tsv FH.x | tail -n 1)" "$(awk 'BEGIN { print 1.09 * 1300 }')" 1e-6 "progression"
fblgen --no-progression --no-hip > still.tsv
assert_eq "$(col still.tsv FH.x | sort -u)" 0 "no progression"
assert_eq "$(col still.tsv LE.x | sort -u)" 0 "no hip flexion"
# The thigh turns with the hip pattern: at 0 % hip flexion 35.65 (mean of
# the ends) minus the pelvic tilt of 10 deg.
assert_close "$(paste <(col nom.tsv FH.x) <(col nom.tsv LE.x) <(col nom.tsv FH.y) <(col nom.tsv LE.y) |
	head -n 1 | awk '{ print atan2($2 - $1, $3 - $4) * 45 / atan2(1, 1) }')" 25.65 1e-6 "thigh angle"

# Cycles and rate; a pattern, parameter file and options.
assert_eq "$(fblgen --cycles 2.5 --rate 200 --duration 1 | col - frame | wc -l)" 500 "frames"
printf '# bonepose fblparams 1\nL_ACL\ttheta0\n30.5\t-5\n# end 1\n' > p.tsv
fblgen --params p.tsv --theta0 2 --static | grep -q '^# fbl: L_ACL 30.5, .*theta0 2$' || fail "--params then option"; ok
printf '# bonepose pattern 1\ncycle\tknee\n0\t20\n50\t40\n# end 2\n' > short.tsv
expect_err 1 "fblgen: short.tsv:5: a pattern needs at least 3" fblgen --pattern short.tsv
printf '# bonepose pattern 1\ncycle\tknee\n0\t20\n30\t40\n60\t10\n# end 3\n' > pat.tsv
fblgen --pattern pat.tsv -q > pat-out.tsv
assert_eq "$(col pat-out.tsv frame | wc -l)" 110 "own pattern"

# Same bytes every time and in any locale.
fblgen | grep -v '^# provenance' > a.tsv
LC_ALL=de_DE.UTF-8 fblgen | grep -v '^# provenance' > b.tsv
cmp -s a.tsv b.tsv || fail "not reproducible"; ok

# Impossible geometry names the frame and the angle.
expect_err 1 "fblgen: frame 0 (t = 0 s): the four-bar linkage does not close at a flexion of 5.5 deg" \
	fblgen --l-acl 3 --l-pcl 3
expect_err 2 "fblgen: --rate 0 is out of range" fblgen --rate 0
expect_err 2 "fblgen: invalid number 'x' for --alpha0" fblgen --alpha0 x
expect_err 2 "fblgen: unexpected operand" fblgen foo
expect_err 1 "fblgen: nosuch.tsv: No such file" fblgen --subject nosuch.tsv
printf '# bonepose fblparams 1\nL_ACL\tfoo\n30.5\t1\n# end 1\n' > bad.tsv
expect_err 1 "fblgen: bad.tsv:2: unknown parameter 'foo'" fblgen --params bad.tsv
sed 's/^ACLT\ttibia\tfbl\t1.8\t12.5\t0$/ACLT\ttibia\tfbl\t1.8\t12.5\t3/' \
	"$BP_SRC/data/subject-male-1.8m.tsv" > tilted.tsv
expect_err 1 "fblgen: tilted.tsv: the tibial attachments are not in one sagittal plane" \
	fblgen --subject tilted.tsv
grep -v '^MC' "$BP_SRC/data/subject-male-1.8m.tsv" | sed 's/^# end 27$/# end 26/' > nomc.tsv
expect_err 1 "fblgen: nomc.tsv: point 'MC' on the tibia is required" fblgen --subject nomc.tsv
need_full "fblgen -o /dev/full" && expect_err 1 "fblgen: write error" fblgen -o "$FULL"
done_ok
