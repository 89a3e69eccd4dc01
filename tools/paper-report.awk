# paper-report.awk - the formatting functions of tools/paper-report and
# tools/paper-chain-report (prepended to their awk programs), the reader
# of errstats' realisations tables, and the margins of the paper's findings.
# Every interval, range and share comes from errstats (--realisations).

function abs(x) { return x < 0 ? -x : x }
function isnum(x) { return x != "" && x != "NaN" && x == x + 0 }
# x with d decimals ("n/a" for none; no "-0.0")
function fmt(x, d) { if (!isnum(x)) return "n/a"
	x = sprintf("%." d "f", x); if (x ~ /^-0\.0*$/) x = substr(x, 2); return x }
# two decimals, one from 10 on (ratios and errors of the chain section)
function f2(x) { return !isnum(x) ? "n/a" : fmt(x, abs(x) >= 9.995 ? 1 : 2) }
function cell(m, s) { return m == "n/a" ? "n/a" : m " (" s ")" }
function range(a, b, d) { return (!isnum(a) || !isnum(b)) ? "n/a" : "[" fmt(a, d) "," fmt(b, d) "]" }
# a share and its interval: 0.52 [0.45,0.60]
function share(p, lo, hi) { return !isnum(p) ? "n/a" : fmt(p, 2) " [" fmt(lo, 2) "," fmt(hi, 2) "]" }
# text wrapped at 96 columns, the first line after first, the others after rest
function wrapi(t, first, rest,   out, line, n, i, a, fresh) { n = split(t, a, " "); line = first; fresh = 1
	for (i = 1; i <= n; i++) {
		if (!fresh && length(line) + 1 + length(a[i]) > 96) { out = out line "\n"; line = rest; fresh = 1 }
		line = line (fresh ? "" : " ") a[i]; fresh = 0 }
	return out line "\n" }
function para(t) { return wrapi(t, "   ", "   ") }
function item(t) { return wrapi(t, "   - ", "     ") }

# A realisations table (errstats --realisations): R[label, quantity, column].
function read_realisations(file,   line, f, n, i, nh) {
	nh = 0
	while ((getline line < file) > 0) {
		if (line ~ /^#/) continue
		n = split(line, f, "\t")
		if (!nh) { for (i = 1; i <= n; i++) RCOL[i] = f[i]; nh = n; continue }
		for (i = 3; i <= n; i++) R[f[1], f[2], RCOL[i]] = f[i]
		RLAB[f[1]] = 1
	}
	close(file)
}
function rv(l, q, c) { return ((l, q, c) in R) ? R[l, q, c] : "NaN" }

# ---- the paper's findings, as margins -------------------------------------
# From X[label, quantity] (labels sta/ROW, mis+5/ROW, mis-5/ROW and
# noise/ROW: one realisation's values, or the single pattern's means): MG[f],
# above 0 when finding f holds (NaN when its rows are missing), and the
# figures behind it in FV[...].  The margins (the report gives their units):
#  a  the smallest 1 - RMS / bound over the noise rows (bounds 2 deg, 4 mm)
#  b  the best other estimator's sum of the six RMS errors over the best
#     SVD's, minus 1
#  c  PCTu 4's sum over the geometric 4's, minus 0.9
#  d  PCTa 12's sum of the six SDs (the larger of its two starts) over PCTu
#     12's, minus 1.1
#  e  the smallest of SVD 4 - SVD 12 in the SD of abduction and of internal
#     rotation and, for the offsets, the largest |mean| of SVD 12 - SVD 4
#  f  1 - |log2(x / target)|, the smaller for x the median over the
#     estimators of their largest rotation error (target 5 deg) and of their
#     largest translation error (10 mm): above 0 within a factor of two
#  g  the distance inside the 2.5-7.5 deg band of the smaller of the two
#     mislocations' additions to SVD 12's mean absolute internal error
function score(l,   k, t) { t = 0; for (k = 1; k <= 6; k++) t += X[l, KC[k] ".rms"]; return t }
function sdsum(l,   k, t) { t = 0; for (k = 1; k <= 6; k++) t += X[l, KC[k] ".sd"]; return t }
function has(l) { return isnum(X[l, "flexion.rms"]) }
function median_of(a, n,   i, j, t) {
	for (i = 2; i <= n; i++) for (j = i; j > 1 && a[j - 1] > a[j]; j--) { t = a[j]; a[j] = a[j - 1]; a[j - 1] = t }
	return n == 0 ? "NaN" : n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2 }
function log2(x) { return log(x) / log(2) }
function findings(   i, k, l, m, v, n, bs, bo, r, t, MR, MT, nr, o, a, aw, s) {
	split("flexion abduction internal anterior proximal medial", KC, " ")
	n = split("geometric-4 svd-4 pctu-4 svd-12 pctu-12 pcta-12", NOISEROWS, " ")
	m = 1e300; v = 0
	for (i = 1; i <= n; i++) { l = "noise/" NOISEROWS[i]; if (!has(l)) continue; v++
		for (k = 1; k <= 6; k++) { o = 1 - X[l, KC[k] ".rms"] / (k <= 3 ? 2 : 4); if (o < m) m = o } }
	MG["a"] = v ? m : "NaN"
	n = split("geometric-4 svd-4 svd-12 pctu-4 pctu-12 pcta-12 pcta-12w", STAROWS, " ")
	bs = bo = 1e300; FV["b.best"] = ""
	for (i = 1; i <= n; i++) { l = "sta/" STAROWS[i]; if (!has(l)) continue
		s = score(l); if (s < bs && s < bo) { FV["b.best"] = l; FV["b.sum"] = s }
		if (l ~ /svd/) { if (s < bs) bs = s } else if (s < bo) bo = s }
	MG["b"] = (bs < 1e300 && bo < 1e300) ? bo / bs - 1 : "NaN"
	FV["c.p"] = score("sta/pctu-4"); FV["c.g"] = score("sta/geometric-4")
	MG["c"] = has("sta/pctu-4") && has("sta/geometric-4") ? FV["c.p"] / FV["c.g"] - 0.9 : "NaN"
	a = sdsum("sta/pcta-12"); aw = has("sta/pcta-12w") ? sdsum("sta/pcta-12w") : a; s = sdsum("sta/pctu-12")
	FV["d.a"] = a; FV["d.aw"] = has("sta/pcta-12w") ? aw : "NaN"; FV["d.s"] = s
	MG["d"] = has("sta/pcta-12") && has("sta/pctu-12") ? (a > aw ? a : aw) / s - 1.1 : "NaN"
	FV["e.a4"] = X["sta/svd-4", "abduction.sd"]; FV["e.a12"] = X["sta/svd-12", "abduction.sd"]
	FV["e.i4"] = X["sta/svd-4", "internal.sd"]; FV["e.i12"] = X["sta/svd-12", "internal.sd"]
	o = -1e300; FV["e.off"] = 0
	for (k = 1; k <= 6; k++) { v = abs(X["sta/svd-12", KC[k] ".mean"]) - abs(X["sta/svd-4", KC[k] ".mean"])
		if (v > o) o = v; if (v >= 0) FV["e.off"]++ }
	m = FV["e.a4"] - FV["e.a12"]; v = FV["e.i4"] - FV["e.i12"]; if (v < m) m = v; if (o < m) m = o
	MG["e"] = has("sta/svd-4") && has("sta/svd-12") ? m : "NaN"
	nr = 0
	for (i = 1; i <= n; i++) { l = "sta/" STAROWS[i]; if (!has(l)) continue
		r = t = 0
		for (k = 1; k <= 6; k++) { v = X[l, KC[k] ".maxabs"]; if (k <= 3 && v > r) r = v; if (k > 3 && v > t) t = v }
		nr++; MR[nr] = r; MT[nr] = t }
	FV["f.r"] = median_of(MR, nr); FV["f.t"] = median_of(MT, nr)
	if (nr && FV["f.r"] > 0 && FV["f.t"] > 0) {
		m = 1 - abs(log2(FV["f.r"] / 5)); v = 1 - abs(log2(FV["f.t"] / 10)); MG["f"] = v < m ? v : m
	} else MG["f"] = "NaN"
	FV["g.p"] = X["mis+5/svd-12", "internal.mae"] - X["sta/svd-12", "internal.mae"]
	FV["g.m"] = X["mis-5/svd-12", "internal.mae"] - X["sta/svd-12", "internal.mae"]
	m = FV["g.p"] - 2.5; v = 7.5 - FV["g.p"]; if (v < m) m = v
	v = FV["g.m"] - 2.5; if (v < m) m = v; v = 7.5 - FV["g.m"]; if (v < m) m = v
	MG["g"] = has("mis+5/svd-12") && has("mis-5/svd-12") && has("sta/svd-12") ? m : "NaN"
}
