# pig-landmarks.awk - bonepose's landmarks from Plug-in Gait's segment
# points (realsubject-c3d.sh, realsubject-chain.sh): a markers stream with
# RFEO RFEL RFEP (femur origin, lateral and proximal points) and RTIO RTIL
# RTIP (tibia) gets FH LE ME LC MC LM MM added, frame by frame:
# FH the femur's proximal point, LE and ME the lateral point mirrored
# about the origin and the lateral point, the condyles the tibia's
# proximal point less and plus its lateral offset, the malleoli the
# tibia's lateral point mirrored about its origin and the lateral point.
# With -v side=left, the left leg's LFEO ... LTIP: Plug-in Gait's lateral
# axis points to the subject's left on both legs, laterally on the left
# one, so there the lateral and medial points change places.
# Run with -F '\t' -v OFS='\t'.
/^#/ { print; next }
!h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1
	P = (side == "left") ? "L" : "R"; m = (side == "left") ? -1 : 1
	printf "%s", $0
	split("FH LE ME LC MC LM MM", L, " ")
	for (j = 1; j <= 7; j++) printf "\t%s.x\t%s.y\t%s.z", L[j], L[j], L[j]
	printf "\n"; next }
{ printf "%s", $0
	for (k = 1; k <= 3; k++) { a = substr("xyz", k, 1)
		fo = $(c[P "FEO." a]); fl = $(c[P "FEL." a]); fp = $(c[P "FEP." a])
		to = $(c[P "TIO." a]); tl = $(c[P "TIL." a]); tp = $(c[P "TIP." a])
		# the medial points (right) or the lateral ones (left)
		fm = fl; tm = tl; fl = 2 * fo - fl; tl = 2 * to - tl
		if (m < 0) { t = fm; fm = fl; fl = t; t = tm; tm = tl; tl = t }
		v["FH", k] = fp; v["LE", k] = fl; v["ME", k] = fm
		v["LC", k] = tp + (tl - to); v["MC", k] = tp + (tm - to)
		v["LM", k] = tl; v["MM", k] = tm }
	for (j = 1; j <= 7; j++) for (k = 1; k <= 3; k++) printf "\t%.9f", v[L[j], k]
	printf "\n" }
