#!/usr/bin/perl
# mkfp.pl OUT TYPE [NFRAMES [RATIO [ORIGIN_SIGN [UNITS]]]] - a small Intel
# float C3D file with one force platform of TYPE (1, 2, 3 or 4) whose
# channels are made from a known reaction by the platform's own equations
# (the forward model, written here apart from the reader), for the force
# platform tests.  One point, NFRAMES [10] frames at 100 Hz, RATIO [4]
# analog samples a frame, the platform's channels first, then one channel
# "Spare" that holds 5.
#
# The platform: its surface centre at (1000, 500, 0) mm, 600 x 400 mm, in
# a Z-up laboratory, corners numbered as the vendors do (corner 1 at -X
# +Y), so that its axes are x = -X, y = +Y, z = -Z (down).  The reaction,
# in the laboratory's axes, at time u (in frames: frame k, sample s at
# u = k + s / RATIO):
#   force   (10 + u, -5 + 0.5 u, 700 + 10 u) N
#   centre of pressure (1020 + u, 470 + 2 u, 0) mm
#   free moment (0, 0, 1000 + 50 u) N mm
# ORIGIN (the surface centre from the transducer's origin, platform axes)
# is (6, -4, -40) mm (type 3: a = 200, b = 150, az0 = -40); ORIGIN_SIGN
# -1 writes it negated (the vector the other way, z positive).  Each
# channel is stored as (value / (SCALE x GEN_SCALE)) + OFFSET with SCALE
# 2, GEN_SCALE 0.5 and OFFSET 3 (the reader must undo all three).  Type
# 4's CAL_MATRIX is diag(2, 3, 4, 5, 6, 7) with 0.1 at row 3, column 1
# (Fz gets 0.1 of channel 1): the element (i, j) stored at i + 6 j.
# UNITS: "mm" [the channels' moments in N mm], or "m" (the points in m,
# the moments in N m, the corners and origin in m).  BAD makes the file
# wrong in one way: "type" (TYPE 5), "channel" (a CHANNEL of 99), "unit"
# (the first channel in lbf), "corners" (four corners at one point),
# "cal" (type 4 without CAL_MATRIX).
use strict;
use warnings;
my ($out, $type, $nf, $r, $osign, $units, $bad) = @ARGV;
$bad = '' if !defined $bad;
$nf = 10 if !defined $nf || $nf eq '';
$r = 4 if !defined $r || $r eq '';
$osign = 1 if !defined $osign || $osign eq '';
$units = 'mm' if !defined $units || $units eq '';
my $L = $units eq 'm' ? 0.001 : 1;    # file length unit per mm
my ($scale, $gen, $off) = (2, 0.5, 3);
my $nch = $type == 3 ? 8 : 6;
my $nan = $nch + 1;

# laboratory -> platform axes: x = -X, y = +Y, z = -Z
sub to_plate { my ($x, $y, $z) = @_; (-$x, $y, -$z) }
sub cross {
	my ($a, $b) = @_;
	($a->[1] * $b->[2] - $a->[2] * $b->[1], $a->[2] * $b->[0] - $a->[0] * $b->[2],
	 $a->[0] * $b->[1] - $a->[1] * $b->[0]);
}
my @centre = (1000, 500, 0);
my @origin = (6, -4, -40);
my ($ka, $kb) = (200, 150);
@origin = ($ka, $kb, -40) if $type == 3;

# The channels at time u, in N and N mm (before units and storage).
sub channels {
	my ($u) = @_;
	my @F = to_plate(10 + $u, -5 + 0.5 * $u, 700 + 10 * $u);
	my @p = to_plate(20 + $u, -30 + 2 * $u, 0);
	my @T = to_plate(0, 0, 1000 + 50 * $u);
	my @pxF = cross(\@p, \@F);
	my @MC = map { $T[$_] + $pxF[$_] } 0 .. 2;     # about the centre
	return (@F, $p[0], $p[1], $T[2]) if $type == 1;
	if ($type == 3) {
		# about the sensors' plane: M_S = M_C - F x (0, 0, az0)
		my @c = cross(\@F, [0, 0, $origin[2]]);
		my @MS = map { $MC[$_] - $c[$_] } 0 .. 2;
		my ($s, $u1, $w) = ($F[2], $MS[0] / $kb, $MS[1] / $ka);
		return (($F[0] - $MS[2] / $kb) / 2, ($F[0] + $MS[2] / $kb) / 2,
		        $F[1] / 2, $F[1] / 2,
		        ($s + $u1 - $w) / 4, ($s + $u1 + $w) / 4,
		        ($s - $u1 + $w) / 4, ($s - $u1 - $w) / 4);
	}
	# about the transducer's origin: M_O = M_C + o x F
	my @oxF = cross(\@origin, \@F);
	my @MO = map { $MC[$_] + $oxF[$_] } 0 .. 2;
	return (@F, @MO) if $type == 2;
	# type 4: v = CAL^-1 [F; M]
	my @d = (2, 3, 4, 5, 6, 7);
	my @v = map { ($_ < 3 ? $F[$_] : $MO[$_ - 3]) / $d[$_] } 0 .. 5;
	$v[2] = ($F[2] - 0.1 * $v[0]) / $d[2];
	return @v;
}

my $ps = pack('C4', 1, 0x50, 0, 84);
sub group { my ($n, $id) = @_; pack('Cc', length $n, -$id) . $n . pack('s<C', 3, 0) }
sub param {
	my ($n, $g, $t, $dims, $data) = @_;
	pack('Cc', length $n, $g) . $n . pack('s<', 2 + 2 + @$dims + length($data) + 1)
	  . pack('cC', $t, scalar @$dims) . pack('C*', @$dims) . $data . pack('C', 0);
}
sub strs { my ($w, @s) = @_; join '', map { sprintf "%-${w}s", $_ } @s }
$ps .= group('POINT', 1);
$ps .= param('USED', 1, 2, [], pack('s<', 1));
$ps .= param('SCALE', 1, 4, [], pack('f<', -1));
$ps .= param('RATE', 1, 4, [], pack('f<', 100));
$ps .= param('UNITS', 1, -1, [length $units], $units);
$ps .= param('FRAMES', 1, 2, [], pack('s<', $nf));
$ps .= param('LABELS', 1, -1, [4, 1], 'HEEL');
my @lab = $type == 3 ? qw(Fx12 Fx34 Fy14 Fy23 Fz1 Fz2 Fz3 Fz4) :
          $type == 1 ? qw(Fx Fy Fz Px Py Tz) : qw(Fx Fy Fz Mx My Mz);
push @lab, 'Spare';
my $mu = $units eq 'm' ? 'Nm' : 'Nmm';
my @un = $type == 3 ? ('N') x 8 : $type == 1 ? ('N', 'N', 'N', $units, $units, $mu) :
         $type == 4 ? ('V') x 6 : ('N', 'N', 'N', $mu, $mu, $mu);
push @un, 'V';
$un[0] = 'lbf' if $bad eq 'unit';
$ps .= group('ANALOG', 2);
$ps .= param('USED', 2, 2, [], pack('s<', $nan));
$ps .= param('RATE', 2, 4, [], pack('f<', 100 * $r));
$ps .= param('GEN_SCALE', 2, 4, [], pack('f<', $gen));
$ps .= param('SCALE', 2, 4, [$nan], pack('f<*', ($scale) x $nan));
$ps .= param('OFFSET', 2, 2, [$nan], pack('s<*', ($off) x $nan));
$ps .= param('LABELS', 2, -1, [8, $nan], strs(8, @lab));
$ps .= param('UNITS', 2, -1, [4, $nan], strs(4, @un));
$ps .= group('FORCE_PLATFORM', 3);
$ps .= param('USED', 3, 2, [], pack('s<', 1));
$ps .= param('TYPE', 3, 2, [1], pack('s<', $bad eq 'type' ? 5 : $type));
my @chan = 1 .. $nch;
$chan[2] = 99 if $bad eq 'channel';
$ps .= param('CHANNEL', 3, 2, [$nch, 1], pack('s<*', @chan));
my @corners = (-300, 200, 0, 300, 200, 0, 300, -200, 0, -300, -200, 0);
for my $i (0 .. 3) {
	$corners[3 * $i] += $centre[0];
	$corners[3 * $i + 1] += $centre[1];
}
@corners = (1, 2, 3) x 4 if $bad eq 'corners';
$ps .= param('CORNERS', 3, 4, [3, 4, 1], pack('f<*', map { $_ * $L } @corners));
$ps .= param('ORIGIN', 3, 4, [3, 1], pack('f<*', map { $osign * $_ * $L } @origin));
if ($type == 4 && $bad ne 'cal') {
	my @cal = (0) x 36;
	my @d = (2, 3, 4, 5, 6, 7);
	$cal[$_ + 6 * $_] = $d[$_] for 0 .. 5;
	$cal[2 + 6 * 0] = 0.1;
	$ps .= param('CAL_MATRIX', 3, 4, [6, 6, 1], pack('f<*', @cal));
}
$ps .= pack('C2', 0, 0);
my $nb = int((length($ps) + 511) / 512);
substr($ps, 2, 1) = pack('C', $nb);
$ps .= "\0" x ($nb * 512 - length $ps);
my $h = pack('C2s<3S<s<f<s<2f<', 2, 0x50, 1, $nan * $r, 1, $nf, 0, -1, 2 + $nb, $r, 100);
$h .= "\0" x (512 - length $h);
my $d = '';
for my $k (0 .. $nf - 1) {
	$d .= pack('f<4', 1000 * $L, 500 * $L, 0, 0);
	for my $s (0 .. $r - 1) {
		my @c = channels($k + $s / $r);
		# lengths and moments in the file's units
		if ($units eq 'm') {
			if ($type == 1) { $c[3] *= $L; $c[4] *= $L; $c[5] *= $L }
			elsif ($type == 2) { $c[$_] *= $L for 3 .. 5 }
			elsif ($type == 4 && $bad ne 'cal') { $c[$_] *= $L for 3 .. 5 }
		}
		push @c, 5;
		$d .= pack('f<*', map { $_ / ($scale * $gen) + $off } @c);
	}
}
open my $f, '>', $out or die "$out: $!";
binmode $f;
print $f $h, $ps, $d;
close $f;
