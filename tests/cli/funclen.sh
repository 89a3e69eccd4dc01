#!/bin/bash
# No function in src/ is over 100 lines: the lines of a function's body,
# between the line of its opening brace and that of its closing one (the
# house style puts both alone in column 0).  A longer one is split where
# its parts have names.
. "$(dirname "$0")/lib.sh"
cd "$BP_SRC"
command -v perl > /dev/null || skip "no perl"
# FILE FUNCTION LINES of every function definition
lengths() {
	perl -e '
	for my $f (@ARGV) {
		open(my $fh, "<", $f) or die "$f: $!";
		my @l = <$fh>;
		for (my $i = 0; $i < @l; $i++) {
			next unless $l[$i] =~ /^\{\s*$/;
			my ($j, $head) = ($i - 1, "");
			while ($j >= 0 && $l[$j] !~ /^\s*$/ && $l[$j] !~ /^[}#]/ &&
			       $l[$j] !~ /\*\/\s*$/) { $head = $l[$j] . $head; $j--; }
			my ($name) = $head =~ /(\w+)\s*\(/;
			my $k = $i + 1;
			$k++ while $k < @l && $l[$k] !~ /^\}/;
			printf "%s %s %d\n", $f, $name // "?", $k - $i - 1;
		}
	}' "$@"
}
lengths src/*.c src/lib/*.c src/prog/*.c > "$T/all"
[ "$(wc -l < "$T/all")" -gt 500 ] || fail "only $(wc -l < "$T/all") functions found in src/"; ok
awk '$3 > 100 { print $1 " " $2 ": " $3 " lines (at most 100)" }' "$T/all" > "$T/long"
[ ! -s "$T/long" ] || fail "functions over 100 lines:
$(cat "$T/long")"; ok
# The scan must count a body: 102 lines between the braces.
{ printf 'static int f(void)\n{\n'; for i in $(seq 102); do printf '\tx();\n'; done; printf '}\n'; } > "$T/probe.c"
assert_eq "$(lengths "$T/probe.c" | sed "s|^$T/||")" "probe.c f 102" "the probe"
done_ok
