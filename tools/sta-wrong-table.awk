# sta-wrong-table.awk - a wrong artifact table from a right one (an
# artifacts-table stream, stagen(1)): what a laboratory would give if its
# table were another subject's or mislabelled.  Run with -F '\t' -v OFS='\t'
# -v how=HOW, HOW one of
#   perm1, perm2, perm3  the rows given to other markers (three fixed
#                        permutations: 5 9 1 12 2 7 11 3 10 4 8 6,
#                        9 12 5 1 11 2 4 8 3 6 10 7, the order reversed)
#   cycled               the axes cycled, x <- y <- z <- x
#   reversed             the SDs' ranks reversed over the table's cells (the
#                        largest SD where the smallest was)
# (tools/chain-heldout and tools/paper-study's wrong-table rows.)
BEGIN {
	if (how !~ /^(perm[123]|cycled|reversed)$/) {
		print "sta-wrong-table.awk: how must be perm1, perm2, perm3, cycled or reversed" > "/dev/stderr"
		bad = 1; exit 2
	}
}
/^# end/ { next }
/^#/ { print; next }
$1 == "marker" { print; next }
{ n++; name[n] = $1; for (j = 2; j <= 7; j++) v[n, j] = $j }
END {
	if (bad) exit 2
	if (how ~ /^perm[123]$/) {
		split(how == "perm1" ? "5 9 1 12 2 7 11 3 10 4 8 6" : how == "perm2" ? "9 12 5 1 11 2 4 8 3 6 10 7" : "12 11 10 9 8 7 6 5 4 3 2 1", p, " ")
		for (i = 1; i <= n; i++) { printf "%s", name[i]; for (j = 2; j <= 7; j++) printf "\t%s", v[p[i], j]; printf "\n" }
	} else if (how == "cycled") {
		for (i = 1; i <= n; i++) printf "%s\t%s\t%s\t%s\t%s\t%s\t%s\n", name[i], v[i, 4], v[i, 5], v[i, 6], v[i, 7], v[i, 2], v[i, 3]
	} else {
		# ranks of the SDs (columns 3, 5, 7) reversed
		m = 0; for (i = 1; i <= n; i++) for (j = 3; j <= 7; j += 2) { m++; key[m] = i SUBSEP j; val[m] = v[i, j] }
		for (a = 1; a <= m; a++) for (b = a + 1; b <= m; b++) if (val[b] < val[a]) { t = val[a]; val[a] = val[b]; val[b] = t; t = key[a]; key[a] = key[b]; key[b] = t }
		for (a = 1; a <= m; a++) v[key[a]] = val[m + 1 - a]
		for (i = 1; i <= n; i++) { printf "%s", name[i]; for (j = 2; j <= 7; j++) printf "\t%s", v[i, j]; printf "\n" }
	}
	printf "# end %d\n", n
}
