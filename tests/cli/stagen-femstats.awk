# stagen-femstats.awk - for the stagen tests: given an artifact table, a
# marker stream IN and stagen's output OUT (single tables, same rows), the
# per-marker and per-axis mean and SD (divisor n - 1) of R_f^T (p_out -
# p_in), R_f the femoral anatomical frame of IN's FH, LE, ME (right leg);
# prints the largest |mean - K m|, the largest |SD - K s| and the number of
# coordinates compared.
#   awk -F '\t' -v K=SCALE -f stagen-femstats.awk TABLE IN OUT

FNR == 1 { file++ }
/^#/ { next }
file == 1 { if (!h1) { h1 = 1; next } nt++; tm[nt] = $1
	for (j = 0; j < 3; j++) { M[$1, j] = $(2 + 2 * j); S[$1, j] = $(3 + 2 * j) }
	next }
file == 2 { if (!h2) { h2 = 1; for (i = 1; i <= NF; i++) c[$i] = i; next }
	nr++; for (i = 1; i <= NF; i++) IN[nr, i] = $i; next }
file == 3 { if (!h3) { h3 = 1; next } r++
	for (k = 1; k <= 3; k++) { a = substr("xyz", k, 1)
		fh[k] = IN[r, c["FH." a]]; le[k] = IN[r, c["LE." a]]; me[k] = IN[r, c["ME." a]]
		o[k] = (le[k] + me[k]) / 2; y[k] = fh[k] - o[k]; zz[k] = le[k] - me[k] }
	n = sqrt(y[1]^2 + y[2]^2 + y[3]^2); for (k = 1; k <= 3; k++) y[k] /= n
	p = zz[1]*y[1] + zz[2]*y[2] + zz[3]*y[3]
	for (k = 1; k <= 3; k++) zz[k] -= p * y[k]
	n = sqrt(zz[1]^2 + zz[2]^2 + zz[3]^2); for (k = 1; k <= 3; k++) zz[k] /= n
	x[1] = y[2]*zz[3] - y[3]*zz[2]; x[2] = y[3]*zz[1] - y[1]*zz[3]; x[3] = y[1]*zz[2] - y[2]*zz[1]
	for (t = 1; t <= nt; t++) { m = tm[t]; if (!((m ".x") in c)) continue
		for (k = 1; k <= 3; k++) { a = substr("xyz", k, 1)
			d[k] = $(c[m "." a]) - IN[r, c[m "." a]] }
		v[0] = d[1]*x[1] + d[2]*x[2] + d[3]*x[3]
		v[1] = d[1]*y[1] + d[2]*y[2] + d[3]*y[3]
		v[2] = d[1]*zz[1] + d[2]*zz[2] + d[3]*zz[3]
		for (j = 0; j < 3; j++) { s1[m, j] += v[j]; s2[m, j] += v[j] * v[j] } }
}
END { em = es = 0; nc = 0
	for (t = 1; t <= nt; t++) { m = tm[t]; if (!((m ".x") in c)) continue
		for (j = 0; j < 3; j++) { mu = s1[m, j] / r
			sd = sqrt((s2[m, j] - r * mu * mu) / (r - 1))
			e = mu - K * M[m, j]; if (e < 0) e = -e; if (e > em) em = e
			e = sd - K * S[m, j]; if (e < 0) e = -e; if (e > es) es = e; nc++ } }
	printf "%.3g %.3g %d\n", em, es, nc }
