#!/usr/bin/perl
# c3dcheck.pl FILE - the structure the C3D specification (c3d.org)
# requires, read apart from bonepose's own reader: the header block (key
# 0x50 at byte 2, the parameter section's block at byte 1, point and
# analog counts, first and last frames, scale, data start, rate), the
# parameter section (its block count, processor byte 84, 85 or 86, every
# group and parameter record and its offset to the next), POINT:USED,
# POINT:DATA_START, POINT:SCALE and POINT:RATE against the header, the
# frames' size against the file's, the events' contexts, and the
# header's event block (words 150-234: key 12345 or 0, at most 18 events,
# finite times, printable labels) beside the EVENT group's times (minutes
# x 60 + seconds) and the 4-character codes its contexts and labels
# make (RHS, RTO, LHS, LTO; ? for others).  Prints one
# "key value" line per fact (the tests compare them); exits 1 with "BAD:
# what" at the first violation.
use strict;
use warnings;
my $f = shift or die "usage: c3dcheck.pl FILE\n";
open(my $fh, '<:raw', $f) or die "$f: $!\n";
local $/;
my $b = <$fh>;
close $fh;
sub bad { print "BAD: @_\n"; exit 1 }
my $size = length $b;
bad("shorter than two blocks") if $size < 1024;
bad(sprintf("key byte 0x%02x, not 0x50", ord(substr($b, 1, 1)))) if ord(substr($b, 1, 1)) != 0x50;
my $pblk = ord(substr($b, 0, 1));
my $ps = ($pblk - 1) * 512;
bad("parameter block $pblk past the end") if $ps + 4 > $size;
my $proc = ord(substr($b, $ps + 3, 1));
bad("processor byte $proc, not 84, 85 or 86") if $proc < 84 || $proc > 86;
my $big = $proc == 86;
sub u16 { my $x = shift; $big ? unpack('n', $x) : unpack('v', $x) }
sub i16 { my $v = u16(shift); $v >= 32768 ? $v - 65536 : $v }
sub real {
	my $x = shift;
	if ($proc == 85) {    # VAX F: 0.1f x 2^(e - 128)
		my $bits = (ord(substr($x, 1, 1)) << 24) | (ord(substr($x, 0, 1)) << 16) |
			(ord(substr($x, 3, 1)) << 8) | ord(substr($x, 2, 1));
		my $e = ($bits >> 23) & 255;
		return 0 if $e == 0;
		my $m = (($bits & 0x7fffff) | 0x800000) / 2**24 * 2**($e - 128);
		return $bits >> 31 ? -$m : $m;
	}
	return unpack($big ? 'f>' : 'f<', $x);
}
sub hw { u16(substr($b, 2 * ($_[0] - 1), 2)) }    # header word, from 1
my %h = (points => hw(2), analog => hw(3), first => hw(4), last => hw(5),
	scale => real(substr($b, 12, 4)), data_start => hw(9), analog_per_frame => hw(10),
	rate => real(substr($b, 20, 4)));
my $nblocks = ord(substr($b, $ps + 2, 1));
bad("parameter section of 0 blocks") if $nblocks == 0;
bad("parameter section past the end") if $ps + 512 * $nblocks > $size;
my $sec = substr($b, $ps, 512 * $nblocks);
my (%grp, %par, $p);
$p = 4;
my $nrec = 0;
my $endmark = 'zero-offset';
while (1) {
	# (A list that runs to the section's end ends there: Sample02's
	# MIPS files point their last record past it.)
	if ($p + 2 > length $sec) { $endmark = 'section-end'; last }
	my $nl = unpack('c', substr($sec, $p, 1));
	my $id = unpack('c', substr($sec, $p + 1, 1));
	if ($nl == 0) { $endmark = 'zero-name'; last }
	$nl = -$nl if $nl < 0;
	my $name = substr($sec, $p + 2, $nl);
	my $q = $p + 2 + $nl;
	my $off = i16(substr($sec, $q, 2));
	bad("record $name: offset $off negative") if $off < 0;
	$nrec++;
	if ($id < 0) {
		$grp{-$id} = $name;
	} else {
		my $type = unpack('c', substr($sec, $q + 2, 1));
		my $nd = ord(substr($sec, $q + 3, 1));
		bad("parameter $name: type $type") unless grep { $_ == $type } (-1, 1, 2, 4);
		my @d = map { ord(substr($sec, $q + 4 + $_, 1)) } 0 .. $nd - 1;
		my $n = 1;
		$n *= $_ for @d;
		my $es = $type < 0 ? 1 : $type;
		my $data = $q + 4 + $nd;
		bad("parameter $name: data past the section") if $data + $n * $es + 1 > length $sec;
		my $dl = ord(substr($sec, $data + $n * $es, 1));
		my $end = $data + $n * $es + 1 + $dl;
		bad("parameter $name: offset $off, its record ends at " . ($end - $q)) if $off && $q + $off < $end;
		$par{"$id:$name"} = [$type, \@d, substr($sec, $data, $n * $es)];
	}
	last if $off == 0;
	$p = $q + $off;
}
# Parameters by GROUP:NAME.
my %P;
for my $k (keys %par) {
	my ($id, $n) = split /:/, $k, 2;
	bad("parameter $n of no group ($id)") unless defined $grp{$id};
	$P{"$grp{$id}:$n"} = $par{$k};
}
sub num { my ($k, $i) = @_; my $v = $P{$k} or return undef; my ($t, $d, $x) = @$v;
	$i //= 0;
	return $t == 2 ? i16(substr($x, 2 * $i, 2)) : $t == 4 ? real(substr($x, 4 * $i, 4)) : ord(substr($x, $i, 1)) }
sub rows { my $v = $P{$_[0]} or return (); my ($t, $d, $x) = @$v; my $w = $d->[0] || 1;
	map { my $s = substr($x, $_ * $w, $w); $s =~ s/ +$//; $s } 0 .. (length($x) / $w) - 1 }
bad("no POINT:USED") unless defined num('POINT:USED');
bad("POINT:USED " . num('POINT:USED') . ", header $h{points}") if num('POINT:USED') != $h{points};
bad("POINT:DATA_START " . (num('POINT:DATA_START') // 'absent') . ", header $h{data_start}")
	if !defined num('POINT:DATA_START') || num('POINT:DATA_START') != $h{data_start};
bad("POINT:SCALE " . num('POINT:SCALE') . ", header $h{scale}") if num('POINT:SCALE') != $h{scale};
bad("POINT:RATE " . num('POINT:RATE') . ", header $h{rate}") if num('POINT:RATE') != $h{rate};
bad("data start $h{data_start} inside the parameters") if $h{data_start} < $pblk + $nblocks;
my $ws = $h{scale} < 0 ? 4 : 2;
my $nf = $h{last} - $h{first} + 1;
my $fb = ($h{points} * 4 + $h{analog}) * $ws;
my $need = ($h{data_start} - 1) * 512 + $nf * $fb;
bad("frames need $need bytes, the file has $size") if $need > $size;
my $whole = $size % 512 ? "no" : "yes";
my @ctx = rows('EVENT:CONTEXTS');
for (@ctx) { bad("event context '$_'") unless /^(Right|Left|General)$/ }
printf "processor %d\nblocks %d\nrecords %d\ngroups %d\nlist_end %s\n", $proc, $nblocks, $nrec,
	scalar keys %grp, $endmark;
printf "%s %s\n", $_, $h{$_} for sort keys %h;
print "frames $nf\nwhole_blocks $whole\n";
print "events ", scalar(@ctx), "\n";
print "contexts @ctx\n" if @ctx;
# The header's event block, and the EVENT group's times and codes.
my $hkey = hw(150);
bad("header event key $hkey, not 12345 or 0") if $hkey != 12345 && $hkey != 0;
my $nhe = hw(151);
bad("header events $nhe, more than 18") if $nhe > 18;
my $lw = $hkey == 12345 ? 4 : 2;
my (@het, @hel);
for my $k (0 .. $nhe - 1) {
	my $t = real(substr($b, 304 + 4 * $k, 4));
	bad("header event $k: time $t") unless $t == $t && abs($t) < 1e30;
	my $l = substr($b, 396 + $lw * $k, $lw);
	bad("header event $k: label not printable") if $l =~ /[^\x20-\x7e]/;
	$l =~ s/ +$//;
	push @het, sprintf('%.7g', $t);
	push @hel, $l;
}
print "header_events $nhe\n";
print "header_event_times @het\nheader_event_labels @hel\n" if $nhe;
my @elab = rows('EVENT:LABELS');
my $net = num('EVENT:USED') // 0;
if ($net) {
	print "event_times ", join(' ', map { sprintf '%.7g', num('EVENT:TIMES', 2 * $_) * 60 + num('EVENT:TIMES', 2 * $_ + 1) } 0 .. $net - 1), "\n";
	print "event_codes ", join(' ', map { my $c = $ctx[$_] // ''; my $l = $elab[$_] // '';
		$c =~ /^(Right|Left)$/ && $l =~ /^Foot (Strike|Off)$/ ? substr($c, 0, 1) . ($l eq 'Foot Strike' ? 'HS' : 'TO') : '?' } 0 .. $net - 1), "\n";
}
print "labels ", join(',', rows('POINT:LABELS'), map { rows("POINT:LABELS$_") } 2 .. 9), "\n";
print "angles ", join(',', rows('POINT:ANGLES')), "\n" if $P{'POINT:ANGLES'};
print "first_point ", join(' ', map { sprintf '%.9g', $_ } ($ws == 4
	? map { real(substr($b, ($h{data_start} - 1) * 512 + 4 * $_, 4)) } 0 .. 3
	: map { i16(substr($b, ($h{data_start} - 1) * 512 + 2 * $_, 2)) * $h{scale} } 0 .. 2)), "\n" if $nf > 0 && $h{points};
