#!/bin/bash
# The bad-input catalogue (tests/cli/badinput/cases.tsv): every case exits
# with its status and the first line of its standard error starts with its
# message prefix; none crashes (a signal) or is silent.
. "$(dirname "$0")/lib.sh"
. "$BP_SRC/tests/cli/badinput/setup.sh"
# BP_BADINPUT_CASES (for tests/cli/fulldevice.sh): another catalogue.
cases=${BP_BADINPUT_CASES:-$BP_SRC/tests/cli/badinput/cases.tsv}
# BP_BADINPUT_SHARD=K/N (tests/CMakeLists.txt): only the cases whose
# index is K modulo N, and the bad-option checks in shard 0 alone, so
# that ctest runs the catalogue as N tests side by side (under valgrind
# a single one would take most of its time limit).
shard=${BP_BADINPUT_SHARD:-0/1}
sk=${shard%/*} sn=${shard#*/}
case $sk$sn in *[!0-9]*|'') fail "BP_BADINPUT_SHARD='$shard' is not K/N" ;; esac
[ "$sn" -ge 1 ] && [ "$sk" -lt "$sn" ] || fail "BP_BADINPUT_SHARD='$shard' is not K/N with K < N"
n=0 want=0 nfull=0 idx=-1
# (Fields split by hand: with IFS=TAB, read would merge the two TABs around
# an empty PREFIX, and such cases ran as nothing.)
while IFS= read -r line; do
	case $line in '#'*|'') continue ;; esac
	idx=$((idx + 1))
	[ $((idx % sn)) = "$sk" ] || continue
	status=${line%%$'\t'*}
	rest=${line#*$'\t'}
	prefix=${rest%%$'\t'*}
	cmd=${rest#*$'\t'}
	want=$((want + 1))
	prog=${cmd%% *}
	[ -n "$cmd" ] && [ "$cmd" != "$rest" ] || fail "malformed case: $line"
	command -v "$prog" >/dev/null || fail "'$cmd': no program '$prog'"
	# A case on a full disk writes to $FULL (lib.sh), skipped where that
	# is not the full device.
	case $cmd in *"/dev/full"*)
		need_full "$cmd" || { nfull=$((nfull + 1)); continue; }
		cmd=${cmd//\/dev\/full/$FULL} ;;
	esac
	set +e
	bash -c "$cmd" > out.txt 2> err.txt < /dev/null
	got=$?
	set -e
	[ $got -lt 128 ] || fail "'$cmd' died of a signal ($got): $(head -c 300 err.txt)"
	[ "$got" = "$status" ] || fail "'$cmd' exited $got, expected $status: $(head -c 300 err.txt)"
	first=$(head -n 1 err.txt)
	case $first in "$prefix"*) ;; *) fail "'$cmd': stderr '$first' does not start with '$prefix'" ;; esac
	# under SANITIZE=1 a report (a memory error, undefined behaviour, a
	# leak of a run that succeeds) is a failure, although the program's
	# own message came first
	! grep -q 'Sanitizer' err.txt || fail "'$cmd': $(grep -m 1 -A 4 'Sanitizer' err.txt)"
	ok; n=$((n + 1))
done < "$cases"
[ $((n + nfull)) -eq $want ] && { [ $((n * sn)) -ge 40 ] || [ -n "${BP_BADINPUT_CASES:-}" ]; } ||
	fail "only $n of $want cases ran ($nfull skipped)"
[ "$sn" = 1 ] || printf 'badinput.sh: shard %s of the catalogue\n' "$shard"
printf 'badinput.sh: %d cases passed, %d skipped for want of a full device\n' "$n" "$nfull"
[ "$sk" = 0 ] || done_ok
# A bad option is told once (getopt's message), then where to look: not
# getopt's message and a second one of the program's own; by every
# program of the tree (src/PROG.c).
for src in "$BP_SRC"/src/*.c; do
	p=$(basename "$src" .c)
	for args in "-Z" "--no-such-option" "-o" "--output" "--help=x"; do
		set +e
		$p $args > out.txt 2> err.txt < /dev/null
		got=$?
		set -e
		[ "$got" = 2 ] || fail "'$p $args' exited $got: $(head -c 300 err.txt)"
		[ "$(wc -l < err.txt)" = 2 ] && [ "$(tail -n 1 err.txt)" = "Try '$p --help' for more information." ] &&
			grep -Eq "^$p: (invalid|unrecognized) option|^$p: option .*(requires|allow)" err.txt ||
			fail "'$p $args' said: $(cat err.txt)"
		ok
	done
done
done_ok
