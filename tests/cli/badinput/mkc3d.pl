#!/usr/bin/perl
# mkc3d.pl OUT LABELS NFRAMES [LONG_FRAMES [ANALOG [ANGLES [UNITS [EVENTS
# [FIRST [HEVENTS]]]]]]] - a small Intel float C3D file for the bad-input
# catalogue and the event tests: points LABELS (comma-separated, '' for
# none), NFRAMES frames at 100 Hz, point i at (10 i + k, -i, 1000 + k) mm
# in frame k.  LONG_FRAMES: also a POINT:LONG_FRAMES parameter of that
# value, with POINT:FRAMES 65535 (the convention for long trials); "cap":
# POINT:FRAMES 65535 and nothing else says more; "trial": POINT:FRAMES
# NFRAMES cut to 16 bits, and TRIAL:ACTUAL_START_FIELD/END_FIELD 1 and
# NFRAMES (two words each); the header's last frame is cut to 16 bits;
# ANALOG: that many analog words per frame claimed by the header (none
# written); ANGLES: those of LABELS listed in POINT:ANGLES (a model's
# output, ANGLE_UNITS deg); UNITS: POINT:UNITS [mm]; EVENTS: an EVENT
# group, "CONTEXT:LABEL:SECONDS;..." (SECONDS from the capture's frame 1;
# a time of 75 s is stored as 1 minute and 15 s; "USED=N;..." first sets
# EVENT:USED to N instead of the count; labels and contexts as long as
# the longest, at least 32 and 16 characters); FIRST: the number of the
# first frame [1]; HEVENTS: the header's event block, "LABEL:SECONDS;..."
# (labels of 4 characters, at most 18 events).  '' leaves one out.
use strict;
use warnings;
my ($out, $labels, $nf, $long, $analog, $angles, $units, $events, $first, $hevents) = @ARGV;
$long = undef if defined $long && $long eq '';
my $conv = '';
if (defined $long && ($long eq 'cap' || $long eq 'trial')) { $conv = $long; $long = undef }
$analog = 0 if !defined $analog || $analog eq '';
$units = 'mm' if !defined $units || $units eq '';
$first = 1 if !defined $first || $first eq '';
my @lab = split /,/, $labels;
my $np = @lab;
my $ps = pack('C4', 1, 0x50, 0, 84);
sub group { my ($n, $id) = @_; pack('Cc', length $n, -$id) . $n . pack('s<C', 3, 0) }
sub param {
	my ($n, $g, $type, $dims, $data) = @_;
	pack('Cc', length $n, $g) . $n . pack('s<', 2 + 2 + @$dims + length($data) + 1)
	  . pack('cC', $type, scalar @$dims) . pack('C*', @$dims) . $data . pack('C', 0);
}
$ps .= group('POINT', 1);
$ps .= param('USED', 1, 2, [], pack('s<', $np));
$ps .= param('SCALE', 1, 4, [], pack('f<', -1));
$ps .= param('RATE', 1, 4, [], pack('f<', 100));
$ps .= param('UNITS', 1, -1, [length $units], $units);
$ps .= param('FRAMES', 1, 2, [], pack('s<', defined $long || $conv eq 'cap' ? -1 : $nf % 65536));
$ps .= param('LONG_FRAMES', 1, 4, [], pack('f<', $long)) if defined $long;
my $w = 4;
$w = length $_ > $w ? length $_ : $w for @lab;
$ps .= param('LABELS', 1, -1, [$w, $np], join('', map { sprintf "%-${w}s", $_ } @lab));
if (defined $angles && $angles ne '') {
	my @a = split /,/, $angles;
	$ps .= param('ANGLES', 1, -1, [$w, scalar @a], join('', map { sprintf "%-${w}s", $_ } @a));
	$ps .= param('ANGLE_UNITS', 1, -1, [3], 'deg');
}
if (defined $events && $events ne '') {
	my @ev = split /;/, $events;
	my $used;
	if ($ev[0] =~ /^USED=(\d+)$/) { $used = $1; shift @ev }
	my @c = map { (split /:/)[0] } @ev;
	my @l = map { (split /:/)[1] } @ev;
	my @t = map { (split /:/)[2] } @ev;
	my $n = @ev;
	$used = $n unless defined $used;
	my ($cw, $lw) = (16, 32);
	for (@c) { $cw = length if length > $cw }
	for (@l) { $lw = length if length > $lw }
	$ps .= group('EVENT', 2);
	$ps .= param('USED', 2, 2, [], pack('s<', $used));
	$ps .= param('CONTEXTS', 2, -1, [$cw, $n], join('', map { sprintf "%-${cw}s", $_ } @c));
	$ps .= param('LABELS', 2, -1, [$lw, $n], join('', map { sprintf "%-${lw}s", $_ } @l));
	$ps .= param('TIMES', 2, 4, [2, $n], pack('f<*', map { (int($_ / 60), $_ - 60 * int($_ / 60)) } @t));
}
if ($conv eq 'trial') {
	$ps .= group('TRIAL', 3);
	$ps .= param('ACTUAL_START_FIELD', 3, 2, [2], pack('s<2', 1, 0));
	$ps .= param('ACTUAL_END_FIELD', 3, 2, [2], pack('S<2', $nf % 65536, int($nf / 65536)));
}
$ps .= pack('C2', 0, 0);
my $nb = int((length($ps) + 511) / 512);
substr($ps, 2, 1) = pack('C', $nb);
$ps .= "\0" x ($nb * 512 - length $ps);
my $h = pack('C2s<3S<s<f<s<2f<', 2, 0x50, $np, $analog, $first, ($first + $nf - 1) % 65536, 0, -1, 2 + $nb, 0, 100);
$h .= "\0" x (512 - length $h);
if (defined $hevents && $hevents ne '') {
	my @ev = split /;/, $hevents;
	substr($h, 298, 4) = pack('s<2', 12345, scalar @ev);
	for my $k (0 .. $#ev) {
		my ($l, $t) = split /:/, $ev[$k];
		substr($h, 304 + 4 * $k, 4) = pack('f<', $t);
		substr($h, 376 + $k, 1) = pack('C', 1);
		substr($h, 396 + 4 * $k, 4) = sprintf '%-4.4s', $l;
	}
}
my $d = '';
for my $k (0 .. $nf - 1) {
	for my $i (0 .. $np - 1) { $d .= pack('f<4', 10 * $i + $k, -$i, 1000 + $k, 0) }
}
open my $f, '>', $out or die "$out: $!";
binmode $f;
print $f $h, $ps, $d;
close $f;
