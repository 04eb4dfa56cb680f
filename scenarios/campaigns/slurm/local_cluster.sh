#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for trying a campaign's job array (and for
# the test that does): munged, slurmctld and slurmd with a minimal slurm.conf, all state
# under one folder (nothing in /etc/slurm is touched). Run as root.
#   local_cluster.sh start [STATE_DIR]   prints `export SLURM_CONF=...` for sbatch/squeue
#   local_cluster.sh stop  [STATE_DIR]
# Exit 0: up (or stopped); 1: could not start (the logs under STATE_DIR say why).
set -euo pipefail

cmd="${1:-}"
state="${2:-/tmp/homing-slurm}"
conf="$state/slurm.conf"
node="$(hostname -s)"

stop() {
  for pidfile in "$state/slurmd.pid" "$state/slurmctld.pid"; do
    [ -f "$pidfile" ] && kill "$(cat "$pidfile")" 2>/dev/null || true
  done
  [ -f "$state/munged.pid" ] && kill "$(cat "$state/munged.pid")" 2>/dev/null || true
  sleep 1
  rm -f "$state"/*.pid
}

write_conf() {
  local cpus mem_mb
  cpus="$(nproc)"
  mem_mb="$(awk '/MemTotal/ {print int($2 / 1024 * 0.8)}' /proc/meminfo)"
  mkdir -p "$state/ctld" "$state/slurmd"
  cat >"$conf" <<CONF
# A one-node cluster on $node (scenarios/campaigns/slurm/local_cluster.sh).
ClusterName=homing-local
SlurmctldHost=$node(127.0.0.1)
AuthType=auth/munge
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/slurmd
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/slurmctld.log
SlurmdLogFile=$state/slurmd.log
SlurmctldPort=6817
SlurmdPort=6818
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=local Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
}

start() {
  mkdir -p "$state" /run/munge
  chown munge:munge /run/munge 2>/dev/null || true
  if ! pgrep -x munged >/dev/null; then
    sudo_munge=(munged)
    if command -v runuser >/dev/null; then sudo_munge=(runuser -u munge -- munged); fi
    "${sudo_munge[@]}" --pid-file="$state/munged.pid" 2>"$state/munged.log" || munged --force --pid-file="$state/munged.pid"
  fi
  write_conf
  export SLURM_CONF="$conf"
  slurmctld -f "$conf" 2>>"$state/slurmctld.log"
  slurmd -f "$conf" 2>>"$state/slurmd.log"
  for _ in $(seq 1 60); do
    if sinfo -h -o '%t' 2>/dev/null | grep -qE '^(idle|mix|alloc)'; then
      echo "export SLURM_CONF=$conf"
      return 0
    fi
    sleep 1
  done
  echo "local_cluster: the node did not come up; see $state/slurmctld.log and $state/slurmd.log" >&2
  return 1
}

case "$cmd" in
  start) stop; start ;;
  stop) stop ;;
  *) echo "usage: $0 start|stop [STATE_DIR]" >&2; exit 2 ;;
esac
