# gen-markers.awk - a synthetic bonepose markers stream for benchmarks:
# N frames (awk -v n=N) at 200 Hz of the paper's 12 thigh skin markers and
# 7 landmarks (conventions.md names), moving through a knee flexion cycle.
# Positions are in mm with 6 decimals; P distinct poses are computed once
# and repeated, so that awk is not the bottleneck.
BEGIN {
	if (n == "") n = 1000000
	P = 2000
	split("ATH1 ATH2 ATH3 ATH4 LTH1 LTH2 LTH3 LTH4 PTH1 PTH2 PTH3 PTH4 " \
	      "FH LE ME MC LC MM LM", name, " ")
	np = 19
	# Thigh-fixed points (mm, femur frame; FH at the origin) and shank
	# points.  The thigh swings about the hip, the shank about the knee.
	for (k = 1; k <= 12; k++) {
		side = int((k - 1) / 4); lev = (k - 1) % 4
		bx[k] = (side == 0 ? 60 : side == 1 ? 0 : -60)
		by[k] = (side == 1 ? 70 : 0) + 5 * lev
		bz[k] = -150 - 60 * lev
	}
	bx[13] = 0;   by[13] = 0;   bz[13] = 0
	bx[14] = 0;   by[14] = 40;  bz[14] = -420
	bx[15] = 0;   by[15] = -40; bz[15] = -420
	bx[16] = 0;   by[16] = -38; bz[16] = -40
	bx[17] = 0;   by[17] = 38;  bz[17] = -40
	bx[18] = 0;   by[18] = -30; bz[18] = -400
	bx[19] = 0;   by[19] = 30;  bz[19] = -410
	pi = atan2(0, -1)
	for (f = 0; f < P; f++) {
		a = 0.5 * sin(2 * pi * f / P)          # hip angle (rad)
		b = 0.6 + 0.6 * sin(2 * pi * f / P + 1) # knee flexion (rad)
		ca = cos(a); sa = sin(a); cb = cos(a + b); sb = sin(a + b)
		s = ""
		for (k = 1; k <= np; k++) {
			if (k <= 15) {
				x = ca * bx[k] + sa * bz[k]; z = -sa * bx[k] + ca * bz[k]
			} else {
				kx = ca * 0 + sa * -420; kz = -sa * 0 + ca * -420
				x = kx + cb * bx[k] + sb * bz[k]; z = kz - sb * bx[k] + cb * bz[k]
			}
			s = s sprintf("\t%.6f\t%.6f\t%.6f", x + 100, by[k] + 900, z + 950)
		}
		body[f] = s
	}
	print "# bonepose markers 1"
	print "# landmarks: FH LE ME MC LC MM LM"
	print "# source: synthetic benchmark stream (tools/bench.d/gen-markers.awk)"
	h = "frame\ttime"
	for (k = 1; k <= np; k++)
		h = h "\t" name[k] ".x\t" name[k] ".y\t" name[k] ".z"
	print h
	for (i = 0; i < n; i++)
		print i "\t" sprintf("%.3f", i / 200) body[i % P]
	print "# end " n
}
