# lib.sh - shared helpers of the tests in tests/external/: the tests of
# recordings that cannot be in the tree (the OpenSim Rajagopal TRC
# trials, whose licence is unstated).  make check-external runs them,
# with BP_TRC_DIR naming the folder that holds rajagopal-static_walk_1.trc
# and rajagopal-motion_capture_walk.trc; make check does not (every test
# it runs has its data in the tree).  Source it first thing:
#   . "$(dirname "$0")/lib.sh"
# The helpers of tests/cli/lib.sh, and trc_dir: the folder, or a failure
# that says what is missing (these tests are asked for: they never skip).
. "$(dirname "${BASH_SOURCE[0]}")/../cli/lib.sh"

trc_dir() {
	local f
	[ -n "$BP_TRC_DIR" ] || fail "BP_TRC_DIR is not set: it must name the folder of the OpenSim Rajagopal trials (rajagopal-static_walk_1.trc, rajagopal-motion_capture_walk.trc)"
	for f in rajagopal-static_walk_1.trc rajagopal-motion_capture_walk.trc; do
		[ -f "$BP_TRC_DIR/$f" ] || fail "BP_TRC_DIR=$BP_TRC_DIR does not hold $f"
	done
	printf '%s\n' "$BP_TRC_DIR"
}
