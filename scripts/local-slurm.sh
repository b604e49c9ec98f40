#!/usr/bin/env bash
# A real one-node SLURM cluster on this machine, for `campaign run --executor slurm`'s
# tests and worked example: munged, slurmctld and slurmd from Debian's `munge` and
# `slurm-wlm`, with a slurm.conf written for this machine (its hostname, cores and
# memory, from `slurmd -C`) in a folder of its own.
#
#   scripts/local-slurm.sh start    installs what is missing, starts the daemons, waits until the node is idle
#   scripts/local-slurm.sh stop     stops exactly the daemons that `start` started (by their pid files)
#   scripts/local-slurm.sh status   what runs, and sinfo
#   scripts/local-slurm.sh env      the line that points SLURM's commands at this cluster
#
# Folder: $WHEELSOIL_SLURM_DIR (default /var/tmp/wheelsoil-slurm): slurm.conf, the munge
# key and socket, state, spool, logs, pid files. The commands (sbatch, squeue, ...) find
# the cluster through SLURM_CONF=<folder>/slurm.conf; when /etc/slurm/slurm.conf does not
# exist, `start` links it there too (and `stop` removes that link), so plain `sbatch` works.
# Ports: $WHEELSOIL_SLURM_PORT (slurmctld, default 6817) and the next one (slurmd).
#
# Run as root (the daemons run as root: SlurmUser=root). Checked on Debian 12 (slurm-wlm
# 22.05) in a container without systemd or cgroup delegation, hence
# ProctrackType=proctrack/linuxproc and TaskPlugin=task/none (no cgroups), and no
# accounting daemon: campaign follows jobs with squeue and `scontrol show job` and the
# workers' own outcome files (README, "Running on a cluster").
set -euo pipefail

dir="${WHEELSOIL_SLURM_DIR:-/var/tmp/wheelsoil-slurm}"
port="${WHEELSOIL_SLURM_PORT:-6817}"
conf="$dir/slurm.conf"
export SLURM_CONF="$conf"

say() { echo "local-slurm: $*"; }
die() { echo "local-slurm: $*" >&2; exit 1; }

# slurm-wlm and munge, from the project's one package list (install-deps.sh's
# WHEELSOIL_WITH_SLURM extra); quiet, but its refusal (missing packages, not root) shows
install_missing() {
  WHEELSOIL_WITH_SLURM=1 "$(dirname "$0")/install-deps.sh" >/dev/null
}

# pid in pid file $1 if that process is alive, else nothing
live_pid() {
  [[ -s "$1" ]] || return 1
  local pid
  pid=$(cat "$1")
  kill -0 "$pid" 2>/dev/null && echo "$pid"
}

write_conf() {
  local host node mem
  host=$(hostname -s)
  # "NodeName=vm CPUs=2 Boards=1 SocketsPerBoard=1 CoresPerSocket=2 ThreadsPerCore=1 RealMemory=24105"
  node=$(slurmd -C | head -n 1)
  mem=$(sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p' <<<"$node")
  # leave the machine 5 % of its memory, or slurmd sees less than configured and drains the node
  node="${node% RealMemory=*} RealMemory=$(( mem * 95 / 100 ))"
  mkdir -p "$dir"/{state,spool,log,munge}
  cat >"$conf" <<EOF
# Written by scripts/local-slurm.sh for $host: one node, every daemon as root.
ClusterName=wheelsoil-local
SlurmctldHost=$host
SlurmctldPort=$port
SlurmdPort=$(( port + 1 ))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
# no cgroups here: processes are tracked by parentage, tasks are not bound
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
# no slurmdbd: finished jobs stay visible to 'scontrol show job' for MinJobAge seconds
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MinJobAge=600
# SIGTERM, then SIGKILL this much later: the workers' time to write a checkpoint
KillWait=30
ReturnToService=2
SlurmdTimeout=300
# small on purpose, so that a 7-run study is split into two arrays (a real cluster's is ~1001+)
MaxArraySize=${WHEELSOIL_SLURM_MAX_ARRAY_SIZE:-5}
$node State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
}

start_munge() {
  if live_pid "$dir/munged.pid" >/dev/null; then return 0; fi
  [[ -s "$dir/munge/munge.key" ]] || { dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none; }
  chmod 700 "$dir/munge"
  chmod 400 "$dir/munge/munge.key"
  munged --force --socket="$dir/munge/munge.socket" --key-file="$dir/munge/munge.key" \
    --pid-file="$dir/munged.pid" --log-file="$dir/log/munged.log" --seed-file="$dir/munge/munged.seed"
}

start() {
  install_missing
  write_conf
  start_munge
  if ! live_pid "$dir/slurmctld.pid" >/dev/null; then slurmctld -f "$conf"; fi
  if ! live_pid "$dir/slurmd.pid" >/dev/null; then slurmd -f "$conf"; fi
  if [[ ! -e /etc/slurm/slurm.conf ]]; then
    mkdir -p /etc/slurm
    ln -s "$conf" /etc/slurm/slurm.conf
    touch "$dir/linked-etc"
  fi
  local state=""
  for _ in $(seq 1 60); do
    state=$(sinfo --noheader -o '%T' 2>/dev/null | head -n 1 || true)
    if [[ "$state" == "idle" ]]; then
      say "node $(hostname -s) idle; export SLURM_CONF=$conf"
      return 0
    fi
    # a node left down or drained by an earlier run of the script comes back
    if [[ "$state" == down* || "$state" == drain* ]]; then
      scontrol update nodename="$(hostname -s)" state=resume >/dev/null 2>&1 || true
    fi
    sleep 1
  done
  die "the node is not idle after 60 s (state '$state'); logs in $dir/log"
}

stop_one() {
  local name=$1 file="$dir/$1.pid" pid
  pid=$(live_pid "$file") || return 0
  kill "$pid"
  for _ in $(seq 1 100); do
    kill -0 "$pid" 2>/dev/null || { say "$name ($pid) stopped"; rm -f "$file"; return 0; }
    sleep 0.1
  done
  kill -9 "$pid" 2>/dev/null || true
  say "$name ($pid) killed"
  rm -f "$file"
}

stop() {
  # the jobs go first, while the daemons can still end them cleanly
  if live_pid "$dir/slurmctld.pid" >/dev/null; then scancel --quiet --user="$(id -un)" 2>/dev/null || true; fi
  stop_one slurmd
  stop_one slurmctld
  stop_one munged
  if [[ -e "$dir/linked-etc" ]]; then
    [[ -L /etc/slurm/slurm.conf && "$(readlink /etc/slurm/slurm.conf)" == "$conf" ]] && rm -f /etc/slurm/slurm.conf
    rm -f "$dir/linked-etc"
  fi
}

status() {
  local any=0
  for d in munged slurmctld slurmd; do
    if pid=$(live_pid "$dir/$d.pid"); then say "$d running (pid $pid)"; any=1; else say "$d not running"; fi
  done
  (( any )) && sinfo 2>/dev/null || true
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status) status ;;
  env) echo "export SLURM_CONF=$conf" ;;
  *) echo "usage: $0 start|stop|status|env" >&2; exit 2 ;;
esac
