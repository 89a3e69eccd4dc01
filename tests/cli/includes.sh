#!/bin/bash
# Each source of src/ includes what it uses: a name of bonepose's own that
# a file uses is declared in the file or in a header it includes by name
# (tests/cli/includes.pl says how), so that a header can drop an include
# it no longer needs without breaking a file that relied on it.
. "$(dirname "$0")/lib.sh"
cd "$BP_SRC"
command -v perl > /dev/null || skip "no perl"
perl tests/cli/includes.pl > "$T/missing" 2>&1 ||
	fail "includes missing (add them):
$(cat "$T/missing")"; ok
# The check must see a name used through another header's include (a
# status, through stream.h) and not one declared in the file.
cat > "$T/probe.c" <<'PROBE'
#include "bonepose/stream.h"
static int bp_probe_local(void) { return 0; }
int bp_probe(struct bp_reader *r) { (void)r; return bp_probe_local() ? BP_EIO : BP_OK; }
PROBE
perl tests/cli/includes.pl "$T/probe.c" > "$T/probe.out" && fail "the probe passed"
assert_eq "$(sed "s|^$T/||" "$T/probe.out" | sort -u | tr '\n' ';')" \
	"probe.c: BP_EIO: include bonepose/error.h;probe.c: BP_OK: include bonepose/error.h;" "the probe"
done_ok
