#!/usr/bin/env bash
# A single-node Slurm for the tests, from Debian 12's slurm-wlm and munge:
#   slurm_fixture.sh start DIR   writes DIR/slurm.conf for this host (2 CPUs), starts munged
#                                (unless one answers already), slurmctld and slurmd, waits until
#                                the node is idle, and writes DIR/env (SLURM_CONF=...). Where
#                                Slurm is not installed or this is not root, it writes DIR/skip
#                                with the reason and exits 0, so that the tests skip with it;
#                                where Slurm is there but does not start, it fails (exit 1).
#   slurm_fixture.sh stop DIR    stops what start started (by process id) and removes DIR.
# No systemd and cgroup v1 on the project's machines: proctrack/linuxproc, task/none. Ports
# 16817/16818, not Slurm's defaults, so a cluster's own daemons are left alone.
set -uo pipefail
cmd=${1:?start|stop}
dir=${2:?state folder}

stop() {
  for f in slurmd slurmctld munged; do
    [ -f "$dir/$f.pid" ] || continue
    pid=$(cat "$dir/$f.pid")
    [ -n "$pid" ] && kill "$pid" 2>/dev/null
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null
  done
  rm -rf "$dir"
}

skip() {
  echo "$*" > "$dir/skip"
  echo "slurm fixture: skipped: $*"
  exit 0
}

fail() {
  echo "slurm fixture: $*" >&2
  exit 1
}

if [ "$cmd" = stop ]; then
  stop
  exit 0
fi
[ "$cmd" = start ] || { echo "usage: $0 start|stop DIR" >&2; exit 2; }

[ -d "$dir" ] && stop  # leftovers of an earlier run that was killed
mkdir -p "$dir/state" "$dir/spool" "$dir/log"
for p in slurmctld slurmd sbatch squeue munged; do
  command -v "$p" >/dev/null 2>&1 || [ -x "/usr/sbin/$p" ] ||
    skip "Slurm is not installed ($p missing; scripts/test.sh installs slurm-wlm and munge)"
done
[ "$(id -u)" = 0 ] || skip "slurmd must run as root to start jobs (CI runs the tests as root)"

# munge: reuse a running munged (a systemd machine runs one), else start one as user munge.
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  [ -f /etc/munge/munge.key ] || fail "no /etc/munge/munge.key (the munge package writes it)"
  mkdir -p /run/munge && chown munge:munge /run/munge
  runuser -u munge -- /usr/sbin/munged --force || fail "munged does not start"
  for _ in $(seq 50); do munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break; sleep 0.1; done
  cp /run/munge/munged.pid "$dir/munged.pid"
  munge -n | unmunge >/dev/null 2>&1 || fail "munged does not answer"
fi

host=$(hostname -s)
cat > "$dir/slurm.conf" <<EOF
ClusterName=rbpftest
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
SchedulerParameters=sched_interval=2
MinJobAge=600
KillWait=10
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldPort=16817
SlurmdPort=16818
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$dir/slurm.conf"
scontrol ping 2>/dev/null | grep -q UP &&
  fail "another slurmctld answers on port 16817 (a fixture not stopped: kill it first)"
/usr/sbin/slurmctld -c || fail "slurmctld does not start: $(tail -3 "$dir/log/slurmctld.log")"
/usr/sbin/slurmd -c || fail "slurmd does not start: $(tail -3 "$dir/log/slurmd.log")"
# Each daemon writes its pid file after it has forked: wait for it (5 s at most), then check
# that the process lives.
for f in slurmctld slurmd; do
  pid=""
  for _ in $(seq 50); do
    pid=$(cat "$dir/$f.pid" 2>/dev/null)
    [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null && break
    sleep 0.1
  done
  { [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; } ||
    fail "$f exited after it started: $(tail -3 "$dir/log/$f.log")"
done
for _ in $(seq 150); do
  state=$(sinfo -h -N -o %t 2>/dev/null | head -1)
  [ "$state" = idle ] && break
  sleep 0.2
done
[ "$state" = idle ] || fail "the node is '$state', not idle, after 30 s: $(tail -3 "$dir/log/slurmd.log")"
echo "export SLURM_CONF='$dir/slurm.conf'" > "$dir/env"
echo "slurm fixture: node $host idle (Slurm $(sinfo -V | cut -d' ' -f2)), SLURM_CONF=$dir/slurm.conf"
