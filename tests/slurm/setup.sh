#!/usr/bin/env bash
# Starts a single-node Slurm (munged, slurmctld, slurmd as root, node on 127.0.0.1) in DIR.
#
#   tests/slurm/setup.sh DIR [CPUS]
#
# Writes DIR/slurm.conf (use it with SLURM_CONF=DIR/slurm.conf), logs in DIR/*.log, and prints
# one line `PIDS munged=<pid> slurmctld=<pid> slurmd=<pid>` once the daemons run (a pid is 0
# when an already running munged is reused). Waits (at most 60 s) for `sinfo` to show the node
# idle, then prints `READY`. Stop the daemons with `kill <pid>`: this script leaves them running.
set -euo pipefail
dir=$(realpath -m "$1")
cpus=${2:-2}
mkdir -p "$dir/spool" "$dir/state" "$dir/munge"
host=$(hostname -s)
cat >"$dir/slurm.conf" <<CONF
ClusterName=pulsescope-ci
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
SlurmctldPort=16817
SlurmdPort=16818
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
SlurmdTimeout=30
InactiveLimit=0
KillWait=2
MinJobAge=300
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$dir/slurm.conf

# munge: a key if there is none, and our own daemon on our own socket.
if [ ! -s /etc/munge/munge.key ]; then
  mkdir -p /etc/munge
  if command -v mungekey >/dev/null 2>&1; then mungekey --create --keyfile=/etc/munge/munge.key --force
  else dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key 2>/dev/null; fi
fi
chmod 600 /etc/munge/munge.key
munged --force --socket="$dir/munge/munge.socket" --pid-file="$dir/munge/munged.pid" \
  --log-file="$dir/munged.log" --seed-file="$dir/munge/seed" --key-file=/etc/munge/munge.key
for _ in $(seq 100); do [ -s "$dir/munge/munged.pid" ] && break; sleep 0.1; done
munged_pid=$(cat "$dir/munge/munged.pid")

slurmctld -f "$dir/slurm.conf" -i
slurmd -f "$dir/slurm.conf"
for _ in $(seq 100); do
  [ -s "$dir/slurmctld.pid" ] && [ -s "$dir/slurmd.pid" ] && break
  sleep 0.1
done
echo "PIDS munged=$munged_pid slurmctld=$(cat "$dir/slurmctld.pid" 2>/dev/null || echo 0) slurmd=$(cat "$dir/slurmd.pid" 2>/dev/null || echo 0)"

for _ in $(seq 600); do
  state=$(sinfo -h -N -o '%T' 2>/dev/null | head -n1 || true)
  if [ "$state" = idle ]; then echo READY; exit 0; fi
  if [ "$state" = down ] || [ "$state" = drained ]; then scontrol update nodename="$host" state=resume >/dev/null 2>&1 || true; fi
  sleep 0.1
done
echo "the node did not become idle within 60 s (state: ${state:-none})" >&2
exit 1
