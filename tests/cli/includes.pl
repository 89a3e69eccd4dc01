#!/usr/bin/perl
# includes.pl - each source of src/ includes what it uses (tests/cli/
# includes.sh runs it from the tree's top).
#
# A name of bonepose's own (bp_*, BP_*, struct and enum tags bp_*) that a
# file uses must be declared in that file or in a header it includes by
# name: a header that only another header brings in does not count, nor
# does the umbrella bonepose.h, which is for the library's users.  The
# headers are the installed ones (include/bonepose), the library's
# internal ones (src/lib) and the program tier's (src/prog/bpprog.h);
# comments and string literals are taken out first (cc -fpreprocessed).
# A program (src/PROG.c) has one prelude, bpprog.h: what it declares, and
# what the headers it includes declare (the umbrella's, axes.h), counts as
# declared in it; what else a program uses it includes by name.
#
# Given FILE..., those files instead (the tree's headers still).
#
# Prints "FILE: NAME: include HEADER" for each name missing and exits 1 if
# any is; with -u, also "FILE: HEADER: unused" for a header of bonepose
# included and not used.
use strict;
use warnings;

my $unused = @ARGV && $ARGV[0] eq '-u' ? shift : 0;
my $cc = $ENV{CC} || 'cc';

sub text {
	my ($f) = @_;
	my @how = @_ > 1 ? ('-Iinclude', '-Ibuild/include', '-Isrc/lib', '-Isrc/prog')
	                 : ('-fpreprocessed');
	open(my $p, '-|', "$cc @how -dD -E -P $f 2>/dev/null") or die "$cc: $!";
	local $/;
	my $t = <$p>;
	close $p;
	$t =~ s/"(?:[^"\\\n]|\\.)*"/""/g;
	$t =~ s/'(?:[^'\\\n]|\\.)*'/''/g;
	return $t;
}

# The names a text declares or defines.
sub declared {
	my ($t) = @_;
	my %d;
	$d{$1} = 1 while $t =~ /^[ \t]*#[ \t]*define[ \t]+([A-Za-z_]\w*)/mg;
	$d{"$1 $2"} = 1 while $t =~ /\b(struct|enum|union)\s+(bp_\w+)\s*[{;]/g;
	while ($t =~ /\benum\b[^{;()]*\{([^}]*)\}/g) {
		my $b = $1;
		$d{$1} = 1 while $b =~ /\b([A-Za-z_]\w*)\s*(?:=[^,]*)?(?:,|$)/g;
	}
	(my $code = $t) =~ s/^[ \t]*#.*(?:\\\n.*)*$//mg;
	# functions and objects at file scope: a declarator after a type that
	# starts its line (statements are indented)
	$d{$1} = 1 while $code =~ /^(?:[A-Za-z_]\w*[ \t*]+)+((?:bp|BP)_\w+)\s*\(/mg;
	$d{$1} = 1 while $code =~ /^(?:extern\s|static\s|const\s)[^=;(]*?\b(bp_\w+)\s*(?:\[[^\]]*\]\s*)*[=;]/mg;
	$d{$1} = 1 while $code =~ /\btypedef\b[^;]*?\b(bp_\w+)\s*(?:\)\s*\([^;]*)?;/g;
	return \%d;
}

sub used {
	my ($t) = @_;
	my %u;
	(my $code = $t) =~ s/^[ \t]*#[ \t]*include.*$//mg;
	$u{"$1 $2"} = 1 while $code =~ /\b(struct|enum|union)\s+(bp_\w+)/g;
	$code =~ s/\b(?:struct|enum|union)\s+bp_\w+//g;
	$u{$1} = 1 while $code =~ /\b((?:bp|BP)_\w+)/g;
	return \%u;
}

my (@headers, %decl);
push @headers, glob('include/bonepose/*.h'), glob('src/lib/*.h'), 'src/prog/bpprog.h';
push @headers, 'build/include/bonepose/version.h' if -f 'build/include/bonepose/version.h';
for my $h (@headers) {
	(my $name = $h) =~ s{^(?:build/)?include/}{};
	$name =~ s{^src/(?:lib|prog)/}{};
	next if $name eq 'bonepose/bonepose.h';
	my $d = declared(text($h));
	push @{$decl{$_}}, $name for keys %$d;
}

my $prelude = declared(text('src/prog/bpprog.h', 1));

my $bad = 0;
my @files = @ARGV ? @ARGV : sort(glob('src/*.c'), glob('src/lib/*.c'), glob('src/prog/*.c'),
    glob('src/lib/*.h'), 'src/prog/bpprog.h', glob('include/bonepose/*.h'));
for my $f (@files) {
	next if $f eq 'include/bonepose/bonepose.h';
	open(my $fh, '<', $f) or die "$f: $!";
	my $raw = do { local $/; <$fh> };
	close $fh;
	my %inc;
	$inc{$1} = 1 while $raw =~ /^[ \t]*#[ \t]*include[ \t]*["<]([^">]+)[">]/mg;
	(my $self = $f) =~ s{^include/}{};
	$self =~ s{^src/(?:lib|prog)/}{};
	my $t = text($f);
	my $own = declared($t);
	my $use = used($t);
	my %needed;
	for my $n (sort keys %$use) {
		next if $own->{$n} || !$decl{$n};
		next if $f =~ m{^src/[^/]+\.c$} && $inc{'bpprog.h'} && $prelude->{$n};
		my @from = grep { $_ ne $self } @{$decl{$n}};
		next if @from < @{$decl{$n}};
		next if grep { $inc{$_} } @from;
		my ($pick) = sort { ($a =~ /internal|_fast/) <=> ($b =~ /internal|_fast/) } @from;
		print "$f: $n: include $pick\n";
		$bad = 1;
	}
	if ($unused) {
		my %need;
		for my $n (keys %$use) {
			$need{$_} = 1 for @{$decl{$n} || []};
		}
		for my $i (sort keys %inc) {
			next unless grep { $_ eq $i } map { @$_ } values %decl;
			print "$f: $i: unused\n" unless $need{$i};
		}
	}
}
exit $bad;
