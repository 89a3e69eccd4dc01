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
