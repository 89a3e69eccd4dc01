#!/bin/bash
# tools/sweep on a real Slurm: starts a single-node cluster on this machine
# (munged, slurmctld and slurmd of Debian's slurm-wlm, every file and
# socket in a temporary directory, ports of its own), submits a small
# grid's tasks as a job array (sbatch --array, several tasks per element),
# waits, and checks that the merged results are, configuration by
# configuration, the data rows of the serial run.  Needs root (slurmd
# runs jobs as their user); skipped (77) otherwise or without Slurm.
# Run by 'make check-slurm' (tools/install-deps --slurm installs Slurm);
# not part of 'make check': it takes about half a minute.
. "$(dirname "$0")/../cli/lib.sh"
[ "$(id -u)" = 0 ] || skip "the Slurm test runs as root"
for p in munged munge slurmctld slurmd sbatch sinfo scontrol; do
	command -v $p >/dev/null || skip "$p is not installed (tools/install-deps --slurm)"
done
start=$(date +%s)
SW="$BP_SRC/tools/sweep"
D=$T/slurm
mkdir -p "$D/munge" "$D/state" "$D/spool"
chmod 755 "$T" "$D"
chmod 700 "$D/munge"

stop() {
	local f
	for f in "$D/slurmd.pid" "$D/slurmctld.pid"; do
		[ -s "$f" ] && kill "$(cat "$f")" 2>/dev/null
	done
	[ -S "$D/munge/sock" ] && munged -s --socket="$D/munge/sock" >/dev/null 2>&1
	sleep 1
	return 0
}
trap 'stop; rm -rf "$T"' EXIT

# munge: a key of our own and a socket of our own.
head -c 1024 /dev/urandom > "$D/munge/key"
chmod 400 "$D/munge/key"
munged -f --socket="$D/munge/sock" --key-file="$D/munge/key" --log-file="$D/munge/log" \
	--pid-file="$D/munge/pid" --seed-file="$D/munge/seed" || fail "munged did not start"
munge -S "$D/munge/sock" -n | unmunge -S "$D/munge/sock" > /dev/null || fail "munge does not work"; ok

host=$(hostname -s)
port=$((20000 + $$ % 20000 * 2))
cat > "$D/slurm.conf" <<EOF
ClusterName=bonepose
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$D/munge/sock
CredType=cred/munge
StateSaveLocation=$D/state
SlurmdSpoolDir=$D/spool
SlurmctldPidFile=$D/slurmctld.pid
SlurmdPidFile=$D/slurmd.pid
SlurmctldLogFile=$D/slurmctld.log
SlurmdLogFile=$D/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SchedulerParameters=sched_interval=1,sched_min_interval=0
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=bonepose Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$D/slurm.conf
slurmctld -f "$SLURM_CONF" -i || fail "slurmctld did not start: $(tail -n 5 "$D/slurmctld.log")"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start: $(tail -n 5 "$D/slurmd.log")"
n=0
until [ "$(sinfo -h -o %t 2>/dev/null)" = idle ]; do
	sleep 0.5; n=$((n + 1))
	[ $n -lt 60 ] || fail "the node is not idle after 30 s: $(sinfo 2>&1); $(tail -n 5 "$D/slurmd.log")"
done
ok
up=$(date +%s)

# The grid of tests/cli/sweep.sh in blocks of 2: 12 tasks, 3 per array
# element with --array-max 4.
sed 's/^block 4$/block 2/' "$BP_SRC/tests/cli/data/sweep-small.grid" > small.grid
grep -q '^block 2$' small.grid || fail "the grid has no 'block 4' line"; ok

"$SW" slurm small.grid --dir sw --bindir "$BP_BIN" -q --no-submit --array-max 4
grep -q '^per=3; ntasks=12$' sw/slurm.sh || fail "slurm.sh: 3 tasks per element"; ok
id=$("$SW" slurm small.grid --dir sw --bindir "$BP_BIN" -q --wait --array-max 4) \
	|| fail "the array job failed: $(cat sw/slurm/*.out 2>/dev/null | head -n 5)"
case $id in ''|*[!0-9]*) fail "sbatch gave job id '$id'" ;; esac; ok
done_at=$(date +%s)
[ "$(ls sw/slurm/ | wc -l)" = 4 ] || fail "4 array elements expected: $(ls sw/slurm)"; ok
for e in 1 2 3 4; do [ -f "sw/slurm/${id}_$e.out" ] || fail "no output of element $e"; ok; done
sweep_vs_serial small.grid sw 12 "of the Slurm array"

# A failing task fails its element, and sbatch --wait says so.
printf 'axis m a b\ntrials 1\npipeline [ {m} = a ] && echo x\n' > fails.grid
expect_err 1 "sweep: sbatch failed" "$SW" slurm fails.grid --dir fails --bindir "$BP_BIN" -q --wait
end=$(date +%s)
printf 'slurm.sh: cluster up in %d s, array of 12 tasks done in %d s, whole test %d s\n' \
	$((up - start)) $((done_at - up)) $((end - start))
done_ok
