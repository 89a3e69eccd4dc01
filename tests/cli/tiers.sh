#!/bin/bash
# The two tiers of libbonepose (bonepose.h): the core (src/lib,
# include/bonepose) never prints and never exits; the program-support tier
# (src/prog, bpprog.h) is used by the programs only, and each of its
# functions that can end the program says so in its name (bp_fatal*,
# *_or_die, *_or_exit); a program's outputs are opened by that tier alone
# (src/prog/files.c).
. "$(dirname "$0")/lib.sh"
cd "$BP_SRC"

# 1. No call of the core prints to the terminal or ends the process (the
# code only: comments and string literals taken out first).
strip() {
	${CC:-cc} -fpreprocessed -dD -E -P "$1" 2>/dev/null |
		sed -E 's/"([^"\\]|\\.)*"/""/g'
}
pat='\b(exit|_Exit|_exit|abort|atexit|at_quick_exit|quick_exit|perror|printf|vprintf|puts|putchar)[[:space:]]*\(|\bstderr\b|\bstdout\b|bp_(fatal|warn|usage)|_or_die\b|_or_exit\b'
: > "$T/core"
for f in src/lib/*.c src/lib/*.h include/bonepose/*.h; do
	strip "$f" | grep -nE "$pat" | grep -vE 'fflush\(stdout\)' |
		sed "s|^|$f:|" >> "$T/core" || true
done
[ ! -s "$T/core" ] || fail "the core prints or exits:
$(cat "$T/core")"; ok
# The check must see a call (and only a call).
printf 'int f(void) { /* exit(1) */ puts("exit(2)"); exit(3); }\n' > "$T/probe.c"
[ "$(strip "$T/probe.c" | grep -oE "$pat" | tr '\n' ' ')" = "puts( exit( " ] ||
	fail "the probe: $(strip "$T/probe.c" | grep -oE "$pat" | tr '\n' ' ')"; ok

# 2. The core and its headers know nothing of the program tier.
bad=$(grep -lE '#include[[:space:]]*"bpprog\.h"' src/lib/* include/bonepose/* 2>/dev/null || true)
[ -z "$bad" ] || fail "the core includes bpprog.h: $bad"; ok
# ... and only programs (src/*.c, the benchmarks, the leak checkers'
# probe program) include it.
bad=$(grep -rlE '#include[[:space:]]*"bpprog\.h"' src tests tools 2>/dev/null |
	grep -vE '^src/[a-z0-9]+\.c$|^src/prog/|^tests/bench/|^tests/cli/leakcheck\.sh$' || true)
[ -z "$bad" ] || fail "bpprog.h used outside the programs: $bad"; ok

# 3. A program-tier function whose body can end the program is named so.
for f in src/prog/*.c; do
	awk -v F="$f" '
	/^[a-z].*[a-z0-9_]+\(/ && !/;[[:space:]]*$/ {
		s = $0; sub(/\(.*/, "", s); n = split(s, w, /[ *]+/); name = w[n]; body = 0
	}
	name != "" && /^\{/ { body = 1 }
	body && /(\<exit|bp_fatal[a-z_]*|_or_die|_or_exit|usage)[[:space:]]*\(/ { ends[name] = 1 }
	/^\}/ { body = 0; name = "" }
	END {
		for (n in ends)
			if (n !~ /^bp_fatal|_die$|_exit$/ && n !~ /^(vmsg|writer_fatal|check_stdout|writers_at_exit)$/)
				print F ": " n
	}' "$f"
done > "$T/misnamed"
[ ! -s "$T/misnamed" ] || fail "functions that can exit without saying so:
$(cat "$T/misnamed")"; ok

# 4. The installed headers do not declare the program tier's functions.
bad=$(grep -nE '\b(bp_fatal|bp_warn|bp_cli_|bp_opt_|bp_import_)[a-z_]*\(' include/bonepose/*.h || true)
[ -z "$bad" ] || fail "program-tier declarations in installed headers: $bad"; ok
# 5. The fields of struct bp_meta are private to meta.c (meta.h): the
# others read the lines through bp_meta_count(), bp_meta_line() and
# bp_meta_key() (check_stream.c alone sets them, to hand the writer lines
# that bp_meta_add_line() would refuse).
bad=$(for f in src/*.c src/lib/*.c src/prog/*.c tests/unit/*.c tests/fuzz/*.c tests/bench/*.c tools/*.c; do
	case $f in src/lib/meta.c|tests/unit/check_stream.c) continue ;; esac
	strip "$f" | grep -nE '(\.|->)(n_|cap_|line_|status_)' | sed "s|^|$f:|"
done)
[ -z "$bad" ] || fail "struct bp_meta's private fields used: $bad"; ok
# 6. One output path (bonepose(7), FAULTS; issue 20): no program opens,
# creates, truncates, removes or renames a file, or runs a shell, itself.
# Its outputs go through src/prog/files.c (bp_output_open_or_die(),
# bp_writer_open_or_die() in die.c, the one caller of the core's
# bp_writer_open()), which refuses an output that is one of the inputs and
# writes through a device or a symbolic link; so no program can forget it.
# (tmpfile() is allowed: an anonymous scratch file.)  In the core, only
# the stream writer (writer.c) opens a file for writing, and nothing
# removes or renames one.
fs='\b(fopen|freopen|fdopen|open|openat|creat|popen|system|mkstemp|mkostemp|mkfifo|mknod|remove|unlink|unlinkat|rename|renameat|truncate|ftruncate|link|symlink|rmdir)[[:space:]]*\('
: > "$T/outputs"
for f in src/*.c src/prog/*.c; do
	case $f in src/prog/files.c) continue ;; esac
	p=$fs
	[ "$f" = src/prog/die.c ] || p="$fs|\bbp_writer_open[[:space:]]*\("
	strip "$f" | grep -nE "$p" | sed "s|^|$f:|" >> "$T/outputs" || true
done
for f in src/lib/*.c; do
	strip "$f" | grep -nE '\b(creat|popen|system|mkstemp|mkostemp|mkfifo|mknod|remove|unlink|unlinkat|rename|renameat|truncate|link|symlink|rmdir)[[:space:]]*\(' |
		sed "s|^|$f:|" >> "$T/outputs" || true
	[ "$f" = src/lib/writer.c ] && continue
	strip "$f" | grep -nE '\b(O_WRONLY|O_RDWR|O_CREAT|O_TRUNC|O_APPEND|ftruncate)\b' | sed "s|^|$f:|" >> "$T/outputs" || true
	# (the modes of fopen and the like, string literals: comments dropped only)
	${CC:-cc} -fpreprocessed -dD -E -P "$f" 2>/dev/null |
		grep -nE '\b(fopen|fdopen|freopen)[[:space:]]*\([^;]*"[^"]*[wa+]' | sed "s|^|$f:|" >> "$T/outputs" || true
done
[ ! -s "$T/outputs" ] || fail "files opened for writing, or removed, outside src/prog/files.c:
$(cat "$T/outputs")"; ok
# The checks must see such a call.
printf 'int f(char *p) { /* remove(p) */ FILE *f = fopen(p, "w"); return rename(p, "x") + open(p, O_CREAT); }\n' > "$T/probe.c"
[ "$(strip "$T/probe.c" | grep -oE "$fs" | tr '\n' ' ')" = "fopen( rename( open( " ] ||
	fail "the probe: $(strip "$T/probe.c" | grep -oE "$fs" | tr '\n' ' ')"; ok
[ "$(${CC:-cc} -fpreprocessed -dD -E -P "$T/probe.c" 2>/dev/null | grep -cE '\b(fopen|fdopen|freopen)[[:space:]]*\([^;]*"[^"]*[wa+]')" = 1 ] ||
	fail "the probe: fopen's mode"; ok
done_ok
