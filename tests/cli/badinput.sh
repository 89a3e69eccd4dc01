#!/bin/bash
# The bad-input catalogue (tests/cli/badinput/cases.tsv): every case exits
# with its status and the first line of its standard error starts with its
# message prefix; none crashes (a signal) or is silent.
. "$(dirname "$0")/lib.sh"
. "$BP_SRC/tests/cli/badinput/setup.sh"
n=0
while IFS=$'\t' read -r status prefix cmd; do
	case $status in '#'*|'') continue ;; esac
	prog=${cmd%% *}
	command -v "$prog" >/dev/null || continue
	set +e
	bash -c "$cmd" > out.txt 2> err.txt < /dev/null
	got=$?
	set -e
	[ $got -lt 128 ] || fail "'$cmd' died of a signal ($got): $(head -c 300 err.txt)"
	[ "$got" = "$status" ] || fail "'$cmd' exited $got, expected $status: $(head -c 300 err.txt)"
	first=$(head -n 1 err.txt)
	case $first in "$prefix"*) ;; *) fail "'$cmd': stderr '$first' does not start with '$prefix'" ;; esac
	ok; n=$((n + 1))
done < "$BP_SRC/tests/cli/badinput/cases.tsv"
[ $n -ge 40 ] || fail "only $n cases ran"
done_ok
