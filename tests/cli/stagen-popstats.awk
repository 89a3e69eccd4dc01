# stagen-popstats.awk - for the stagen tests: given an artifact table and
# an artifacts stream of many trials (stagen --artifacts --trials N), the
# mean and SD (divisor n - 1) of every coordinate over each trial's cycle,
# then over the trials the mean of those means and of those SDs, each
# against the table as a z score (its difference over its Monte Carlo
# standard error, the SD over the trials over sqrt N).  Prints the number
# of trials, the coordinates, the largest |z|, the largest relative
# difference of a mean SD from the table's, and the smallest and largest
# per-trial SD of ATH1.x over its table SD (how much the realisations
# vary); with -v verbose=1 a line per coordinate first.
#   awk -F '\t' -f stagen-popstats.awk TABLE ARTIFACTS

FNR == 1 { file++ }
file == 1 && /^#/ { next }
file == 1 { if (!h1) { h1 = 1; next }
	for (j = 0; j < 3; j++) { c = $1 "." substr("xyz", j + 1, 1); M[c] = $(2 + 2 * j); S[c] = $(3 + 2 * j) }
	next }
/^# end/ { flush(); next }
/^#/ { next }
!inh { for (i = 1; i <= NF; i++) name[i] = $i; nf = NF; inh = 1; next }
# (sums of the differences from the trial's first value: no cancellation)
{ n++; for (i = 5; i <= nf; i++) { if (n == 1) s0[i] = $i
	s1[i] += $i - s0[i]; s2[i] += ($i - s0[i]) ^ 2 } }
function flush(   i, m, v, sd) { if (!n) return; nt++
	for (i = 5; i <= nf; i++) { m = s1[i] / n; v = (s2[i] - n * m * m) / (n - 1); sd = sqrt(v > 0 ? v : 0)
		m += s0[i]; A[i] += m; AA[i] += m * m; B[i] += sd; BB[i] += sd * sd; s1[i] = s2[i] = 0
		if (name[i] == "ATH1.x") { r = sd / S[name[i]]; if (nt == 1 || r < rmin) rmin = r; if (nt == 1 || r > rmax) rmax = r } }
	n = 0; inh = 0 }
END { worst = 0; rel = 0
	for (i = 5; i <= nf; i++) { c = name[i]
		am = A[i] / nt; sem = sqrt((AA[i] / nt - am * am) * nt / (nt - 1) / nt)
		as = B[i] / nt; ses = sqrt((BB[i] / nt - as * as) * nt / (nt - 1) / nt)
		# (no spread: every trial has the table's value, to rounding)
		zm = sem > 1e-9 ? (am - M[c]) / sem : ((am - M[c]) ^ 2 < 1e-12 ? 0 : 1e9)
		zs = ses > 1e-9 ? (as - S[c]) / ses : ((as - S[c]) ^ 2 < 1e-12 ? 0 : 1e9)
		if (zm < 0) zm = -zm; if (zs < 0) zs = -zs
		if (zm > worst) worst = zm; if (zs > worst) worst = zs
		d = S[c] > 0 ? (as - S[c]) / S[c] : 0; if (d < 0) d = -d; if (d > rel) rel = d
		if (verbose) printf "%s mean %.4f (table %.1f, se %.4f), SD %.4f (table %.1f, se %.4f)\n", c, am, M[c], sem, as, S[c], ses }
	printf "%d %d %.3f %.4f %.4f %.4f\n", nt, nf - 4, worst, rel, rmin, rmax }
