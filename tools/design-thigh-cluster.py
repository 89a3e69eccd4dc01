#!/usr/bin/env python3
# design-thigh-cluster.py - how the twelve thigh markers of
# data/subject-male-1.8m.tsv were placed (run it to reproduce them).
#
# Three columns of four markers (ATH anterolateral, LTH lateral, PTH
# posterolateral, numbered proximal to distal) around a thigh axis 10 mm
# anterior and 20 mm lateral of the femur's mechanical axis, rows centred
# 225 mm above the epicondyles, tapering by 10 % per 100 mm.  Three scale
# factors (row spacing H, anterior-posterior half-distance A, lateral depth
# D) are solved by fixed-point iteration so that the inertia tensor of the
# cluster with unit masses, I = sum(|r|^2 E - r r^T) about the centroid, has
# the eigenvalues of the paper's reference configuration (50190, 81340,
# 113790 mm^2): for a scatter S = sum r r^T the inertia eigenvalues are
# tr(S) - s_i, so each eigenvalue fixes one spread.  Coordinates are then
# rounded to 0.1 mm.  Prints the eigenvalues, their errors (%) and the
# markers (femur anatomical frame, mm).
import math
def eig3(S):
    # symmetric 3x3 eigenvalues (Cardano)
    a,b,c=S[0][0],S[1][1],S[2][2]; d,e,f=S[0][1],S[1][2],S[0][2]
    p1=d*d+e*e+f*f
    q=(a+b+c)/3
    p2=(a-q)**2+(b-q)**2+(c-q)**2+2*p1
    p=math.sqrt(p2/6)
    B=[[(S[i][j]-(q if i==j else 0))/p for j in range(3)] for i in range(3)]
    detB=(B[0][0]*(B[1][1]*B[2][2]-B[1][2]*B[2][1])-B[0][1]*(B[1][0]*B[2][2]-B[1][2]*B[2][0])+B[0][2]*(B[1][0]*B[2][1]-B[1][1]*B[2][0]))
    r=max(-1,min(1,detB/2)); phi=math.acos(r)/3
    e1=q+2*p*math.cos(phi); e3=q+2*p*math.cos(phi+2*math.pi/3); e2=3*q-e1-e3
    return sorted([e1,e2,e3])
def inertia(P):
    n=len(P); c=[sum(p[i] for p in P)/n for i in range(3)]
    I=[[0]*3 for _ in range(3)]
    for p in P:
        r=[p[i]-c[i] for i in range(3)]; rr=sum(x*x for x in r)
        for i in range(3):
            for j in range(3):
                I[i][j]+=(rr if i==j else 0)-r[i]*r[j]
    return eig3(I)
target=[50190,81340,113790]
x0,z0,yc=10.0,20.0,225.0
# The lateral column sits LOFF mm distal of the other two.  With the three
# columns level (LOFF = 0) the paper's four-marker subset ATH1 ATH2 LTH3
# PTH1 spreads about as much vertically as antero-posteriorly, its two
# smaller inertia eigenvalues differ by 5 % (16900, 17800 mm^2) and the
# PCT axes about the flexion axis are undefined (1 mm of noise gives
# flexion errors of tens of degrees).  LOFF = -80 keeps the twelve-marker
# eigenvalues and separates the four-marker ones (16800, 31400, 48000).
LOFF=-80.0
def make(A,D,H):
    # A: AP half-distance, D: lateral depth (B - s), H: vertical scale
    P={}
    rows=[1.025,0.40,-0.40,-1.025]
    for k,h in enumerate(rows):
        y=yc+H*h*100
        t=1+0.10*h   # taper: wider proximally
        P['ATH%d'%(k+1)]=(x0+A*t, y+4*(k%2), z0+22*t)
        P['LTH%d'%(k+1)]=(x0-4*t, y-8+LOFF, z0+(22+D)*t)
        P['PTH%d'%(k+1)]=(x0-A*t, y-4*(k%2)+6, z0+22*t-3)
    return P
A,D,H=72,58,1.0
for it in range(200):
    P=make(A,D,H); ev=inertia(list(P.values()))
    trS=sum(ev)/2; s=[trS-e for e in ev]  # s sorted descending: long, ap, ml
    ts=[sum(target)/2-t for t in target]
    H*=math.sqrt(ts[0]/s[0]); A*=math.sqrt(ts[1]/s[1]); D*=math.sqrt(ts[2]/s[2])
P=make(A,D,H)
P={k:tuple(round(v,1) for v in p) for k,p in P.items()}
ev=inertia(list(P.values()))
print(A,D,H, ev, [100*(e-t)/t for e,t in zip(ev,target)])
print('four-marker cluster ATH1 ATH2 LTH3 PTH1:', inertia([P[n] for n in ('ATH1','ATH2','LTH3','PTH1')]))
for k in sorted(P, key=lambda n:(n[0],n)):
    print(k, *P[k])
