# gen.awk: a synthetic thigh: 12 cluster markers, femoral landmarks FH LE ME
# and a tibial point MC (not of the femur), moved rigidly.
# -v n=FRAMES (0: the static, one upright row)
function rot(px, py, pz,   x1, y1, z1, x2, y2, z2) {
	# R = Rz(a) Rx(b) Ry(c), then translation
	x1 = cc * px + sc * pz; y1 = py; z1 = -sc * px + cc * pz
	x2 = x1; y2 = cb * y1 - sb * z1; z2 = sb * y1 + cb * z1
	X = ca * x2 - sa * y2 + tx; Y = sa * x2 + ca * y2 + ty; Z = z2 + tz
}
BEGIN {
	OFS = "\t"
	np = split("ATH1 ATH2 ATH3 ATH4 LTH1 LTH2 LTH3 LTH4 PTH1 PTH2 PTH3 PTH4 FH LE ME MC", nm, " ")
	split("62 58 60 57 10 14 8 -12 -55 -50 -57 -52 0 3 -2 5", px, " ")
	split("330 270 205 150 320 262 198 140 335 268 210 148 430 0 2 -40", py, " ")
	split("8 -6 4 -3 68 63 70 61 10 -8 5 -4 -8 42 -41 1", pz, " ")
	print "# bonepose markers 1"
	print "# landmarks: FH LE ME MC"
	print "# segment.femur: ATH1 ATH2 ATH3 ATH4 LTH1 LTH2 LTH3 LTH4 PTH1 PTH2 PTH3 PTH4 FH LE ME"
	print "# cluster.thigh4: ATH1 ATH2 LTH3 PTH1"
	print "# cluster.thigh12: ATH1 ATH2 ATH3 ATH4 LTH1 LTH2 LTH3 LTH4 PTH1 PTH2 PTH3 PTH4"
	h = "frame" OFS "time"
	for (i = 1; i <= np; i++) h = h OFS nm[i] ".x" OFS nm[i] ".y" OFS nm[i] ".z"
	print h
	rows = n ? n : 1
	for (f = 0; f < rows; f++) {
		t = f / 100
		a = n ? 0.6 * sin(2 * 3.14159265358979 * t) : 0
		b = n ? 0.15 * sin(2 * 3.14159265358979 * t + 1) : 0
		c = n ? 0.25 * cos(2 * 3.14159265358979 * t) - 0.25 : 0
		ca = cos(a); sa = sin(a); cb = cos(b); sb = sin(b); cc = cos(c); sc = sin(c)
		tx = n ? 1200 * t : 0; ty = n ? 500 + 20 * sin(6.28 * t) : 500; tz = n ? 100 : 100
		line = f OFS t
		for (i = 1; i <= np; i++) {
			rot(px[i], py[i], pz[i])
			if (nm[i] == "MC") { X = 10; Y = 300; Z = 5 }
			line = line OFS sprintf("%.12f\t%.12f\t%.12f", X, Y, Z)
		}
		print line
	}
	print "# end " rows
}
