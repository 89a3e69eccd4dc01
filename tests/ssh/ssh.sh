#!/bin/bash
# tools/sweep over real ssh logins: starts an OpenSSH server of its own on
# this machine (host key, client key, authorized keys, pid and log files
# in a temporary directory, a port of its own, listening on two loopback
# addresses that stand for two lab servers), runs a small grid through
# GNU parallel with --sshlogin to both, and checks that both ran tasks,
# that the tasks saw a real login (sshd sets SHELL from the password
# database, whatever the caller's environment holds) and that the merged
# results are, configuration by configuration, the data rows of the
# serial run.  The file system is shared, as on lab servers with a common
# home.  Needs root (sshd) and Debian's openssh-server; skipped (77)
# otherwise, and when this machine cannot run an sshd and log in to it
# (the environment, not bonepose); everything after the first login is
# checked.  Run by 'make check-ssh' (tools/install-deps --ssh) and by CI;
# not part of 'make check'.
. "$(dirname "$0")/../cli/lib.sh"
[ "$(id -u)" = 0 ] || skip "the ssh test runs as root (sshd)"
SSHD=$(command -v sshd || echo /usr/sbin/sshd)
[ -x "$SSHD" ] || skip "sshd is not installed (tools/install-deps --ssh)"
for p in ssh ssh-keygen parallel; do
	command -v $p >/dev/null || skip "$p is not installed (tools/install-deps --ssh)"
done
start=$(date +%s)
SW="$BP_SRC/tools/sweep"
D=$T/ssh
mkdir -p "$D"
chmod 755 "$T"
chmod 700 "$D"

stop() {
	[ -s "$D/sshd.pid" ] && kill "$(cat "$D/sshd.pid")" 2>/dev/null
	return 0
}
trap 'stop; rm -rf "$T"' EXIT

# A free port: the first of a few candidates nothing listens on.
port=
for p in $((30000 + $$ % 10000)) $((40000 + $$ % 10000)) $((50000 + $$ % 10000)); do
	if ! ss -Hltn "sport = :$p" 2>/dev/null | grep -q .; then port=$p; break; fi
done
[ -n "$port" ] || skip "no free port"
ssh-keygen -q -t ed25519 -N '' -f "$D/host_key" || fail "ssh-keygen (host)"
ssh-keygen -q -t ed25519 -N '' -f "$D/id" || fail "ssh-keygen (client)"
cp "$D/id.pub" "$D/authorized_keys"
chmod 600 "$D/authorized_keys"
cat > "$D/sshd_config" <<EOF
Port $port
ListenAddress 127.0.0.2
ListenAddress 127.0.0.3
HostKey $D/host_key
PidFile $D/sshd.pid
AuthorizedKeysFile $D/authorized_keys
PermitRootLogin prohibit-password
PubkeyAuthentication yes
PasswordAuthentication no
KbdInteractiveAuthentication no
UsePAM no
StrictModes no
MaxStartups 50:30:100
MaxSessions 50
PrintMotd no
LogLevel ERROR
EOF
mkdir -p /run/sshd   # privilege separation directory
"$SSHD" -t -f "$D/sshd_config" || skip "sshd -t refuses the configuration on this machine"
"$SSHD" -f "$D/sshd_config" -E "$D/sshd.log" || skip "sshd did not start here: $(tail -n 5 "$D/sshd.log")"
sshcmd="ssh -F none -p $port -i $D/id -o BatchMode=yes -o StrictHostKeyChecking=no -o UserKnownHostsFile=/dev/null -o LogLevel=ERROR"
n=0
until $sshcmd root@127.0.0.2 true 2>/dev/null && $sshcmd root@127.0.0.3 true 2>/dev/null; do
	sleep 0.2; n=$((n + 1))
	[ $n -lt 50 ] || skip "no ssh login to this machine after 10 s: $(tail -n 5 "$D/sshd.log")"
done
ok
# A real login: SHELL is the password database's, even when the caller
# has none (as in CI).
login_shell=$(getent passwd root | cut -d: -f7)
assert_eq "$(env -u SHELL $sshcmd root@127.0.0.2 'echo $SHELL')" "$login_shell" "the login sets SHELL"
up=$(date +%s)

# The grid of tests/cli/sweep.sh: 2 x 2 configurations, 6 trials in
# blocks of 4: 8 tasks, over two "servers" with one job slot each, run
# without SHELL in the caller's environment.  The ssh options go to
# parallel's --ssh (a login with spaces is refused: parallel's --resume
# cannot read it back from the joblog).
cp "$BP_SRC/tests/cli/data/sweep-small.grid" small.grid
env -u SHELL "$SW" run-local small.grid --dir sw --bindir "$BP_BIN" -q --no-bar \
	--sshlogin 1/root@127.0.0.2 --sshlogin 1/root@127.0.0.3 -- --ssh "$sshcmd" \
	|| fail "run-local over ssh failed: $(tail -n 3 sw/joblog 2>/dev/null)"
done_at=$(date +%s)
[ "$(grep -c . sw/joblog)" = 9 ] || fail "joblog: 8 tasks"; ok
awk -F '\t' 'NR > 1 && $7 != 0 { exit 1 }' sw/joblog || fail "a task failed"; ok
# The joblog's Host column: both logins used.
hosts=$(awk -F '\t' 'NR > 1 { sub(/.*@/, "", $2); print $2 }' sw/joblog | sort -u | tr '\n' ' ')
assert_eq "$hosts" "127.0.0.2 127.0.0.3 " "both servers ran tasks"
sweep_vs_serial small.grid sw 8 "over ssh"

# A task that fails on a server is a failed task here, and --resume
# retries only it.
printf 'axis m a b\ntrials 1\npipeline { [ {m} = a ] || [ -e ok-{m} ]; } && echo ran-{m}\n' > fails.grid
expect_err 1 "sweep: 1 task(s) failed" "$SW" run-local fails.grid --dir fails --bindir "$BP_BIN" -q --no-bar \
	--sshlogin 1/root@127.0.0.2 -- --ssh "$sshcmd"
touch fails/ok-b
printf '# the other server\n1/root@127.0.0.3\n' > hosts
"$SW" run-local fails.grid --dir fails --bindir "$BP_BIN" -q --no-bar --resume \
	--slf hosts -- --ssh "$sshcmd" || fail "--resume over ssh"
"$SW" status fails.grid --dir fails --bindir "$BP_BIN" | grep -q '^2 of 2 tasks done' || fail "status after --resume"; ok
assert_eq "$(awk -F '\t' 'NR > 1 && $7 == 0' fails/joblog | wc -l)" 2 "each task succeeded once"
end=$(date +%s)
printf 'ssh.sh: sshd up in %d s, 8 tasks over two logins in %d s, whole test %d s\n' \
	$((up - start)) $((done_at - up)) $((end - start))
done_ok
