#!/usr/bin/env bash
# A private one-node Slurm cluster on this machine, for tests/slurm/ and for
# trying scripts/slurm/ out without a real cluster (docs/experiments.md
# "On a Slurm cluster"). Everything lives in DIR: its own munged (key, socket,
# pid, log, seed), slurm.conf on free ports, slurmctld and slurmd with their
# state, spool, logs and pid files. The system's munge and Slurm are never
# touched.
#   scripts/slurm/local_cluster.sh start DIR   start the daemons, wait until the node is idle
#   scripts/slurm/local_cluster.sh stop DIR    cancel its jobs, stop exactly the daemons it started
#   scripts/slurm/local_cluster.sh env DIR     print `export SLURM_CONF=DIR/slurm.conf`
# After start, Slurm's commands talk to this cluster with
#   export SLURM_CONF=DIR/slurm.conf
# Needs Debian's slurmctld, slurmd, slurm-client and munge (scripts/setup.sh).
# Runs as root (SlurmUser root) or as another user (SlurmUser and SlurmdUser
# that user: its jobs then run as that user only).
# Environment: LOCAL_CLUSTER_TIMEOUT (s, default 60) for the node to become idle.
set -euo pipefail

usage() {
  echo "usage: $0 start|stop|env DIR" >&2
  exit 2
}
[ $# -eq 2 ] || usage
action=$1
dir=$2
case "$action" in start | stop | env) ;; *) usage ;; esac

fail() {
  echo "local_cluster.sh: $*" >&2
  exit 1
}

# slurm.conf's first line: what marks DIR as a folder this script made.
conf_mark="# A private one-node cluster made by scripts/slurm/local_cluster.sh"

# The daemons this script starts, in start order; each one's pid is in DIR/run/NAME.pid.
daemons=(munged slurmctld slurmd)

# The last lines of every daemon's log and output (NAME.log, NAME.out), for an error message.
log_tails() {
  local log
  for log in "$dir"/log/*; do
    [ -f "$log" ] || continue
    echo "--- $log (last 15 lines)" >&2
    tail -n 15 "$log" >&2
  done
}

# Is the pid in DIR/run/NAME.pid alive and still that program (not a reused pid)?
running_pid() {
  local name=$1 pid_file="$dir/run/$1.pid" pid
  [ -f "$pid_file" ] || return 1
  pid=$(cat "$pid_file")
  [[ "$pid" =~ ^[0-9]+$ ]] || return 1
  [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "$name" ] || return 1
  echo "$pid"
}

stop_daemon() {
  local name=$1 pid i
  pid=$(running_pid "$name") || { rm -f "$dir/run/$name.pid"; return 0; }
  kill -TERM "$pid" 2>/dev/null || true
  for ((i = 0; i < 100; i++)); do
    [ -d "/proc/$pid" ] || break
    sleep 0.1
  done
  if [ -d "/proc/$pid" ]; then
    echo "local_cluster.sh: $name (pid $pid) still running after 10 s: killing it" >&2
    kill -KILL "$pid" 2>/dev/null || true
  fi
  rm -f "$dir/run/$name.pid"
}

do_stop() {
  [ -d "$dir" ] || fail "$dir: no such folder"
  export SLURM_CONF="$dir/slurm.conf"
  if running_pid slurmctld >/dev/null && [ -f "$SLURM_CONF" ]; then
    # Jobs still running would outlive slurmd: cancel them and give them a moment.
    scancel --full --quiet --user="$(id -un)" 2>/dev/null || true
    local i
    for ((i = 0; i < 50; i++)); do
      [ -z "$(squeue -h -t running,completing -o %i 2>/dev/null)" ] && break
      sleep 0.2
    done
  fi
  local k
  for ((k = ${#daemons[@]} - 1; k >= 0; k--)); do stop_daemon "${daemons[k]}"; done
}

# A TCP port nothing listens on (of a random few; /proc/net/tcp*, state 0A is
# LISTEN); Slurm binds it a moment later.
free_port() {
  local port i listening
  listening=$(awk 'FNR > 1 && $4 == "0A" {split($2, a, ":"); print a[2]}' /proc/net/tcp /proc/net/tcp6 2>/dev/null)
  for ((i = 0; i < 100; i++)); do
    port=$((20000 + RANDOM % 40000))
    grep -qx "$(printf '%04X' "$port")" <<<"$listening" || { echo "$port"; return 0; }
  done
  fail "no free TCP port found"
}

# start_daemon NAME COMMAND...: runs COMMAND (the daemon in the foreground) in
# its own session, stdout and stderr to DIR/log/NAME.out, its pid to DIR/run/NAME.pid.
start_daemon() {
  local name=$1
  shift
  setsid "$@" </dev/null >"$dir/log/$name.out" 2>&1 &
  echo $! >"$dir/run/$name.pid"
}

do_start() {
  local cmd
  export PATH="$PATH:/usr/sbin:/sbin"  # the daemons, for a user without sbin on PATH
  for cmd in munged mungekey slurmctld slurmd sinfo sbatch squeue scancel; do
    command -v "$cmd" >/dev/null ||
      fail "$cmd not found: install Slurm and munge with scripts/setup.sh (Debian: slurmctld slurmd slurm-client munge)"
  done
  local timeout=${LOCAL_CLUSTER_TIMEOUT:-60}
  [[ "$timeout" =~ ^[1-9][0-9]{0,4}$ ]] || fail "LOCAL_CLUSTER_TIMEOUT = '$timeout': expected whole seconds in [1, 99999]"
  [ ! -e "$dir" ] || [ -d "$dir" ] || fail "$dir: exists and is not a folder"
  # DIR's state, spool, log and run folders are made afresh: only in a folder
  # that is empty or one of ours, never in a folder of other files.
  if [ -n "$(ls -A "$dir" 2>/dev/null)" ] && ! head -n 1 "$dir/slurm.conf" 2>/dev/null | grep -q "^$conf_mark"; then
    fail "$dir: not empty and not a local cluster's folder (give a new or empty folder)"
  fi
  mkdir -p "$dir"
  dir=$(cd "$dir" && pwd)
  local name
  for name in "${daemons[@]}"; do
    running_pid "$name" >/dev/null && fail "$dir: a cluster is running there already ($name); stop it first"
  done
  # munged wants its socket's folder open to all (clients connect there) and
  # writable by its owner only.
  chmod 755 "$dir"
  rm -rf "$dir/state" "$dir/spool" "$dir/log" "$dir/run"
  mkdir -p "$dir/state" "$dir/spool" "$dir/log" "$dir/run"

  local user host cpus mem_mib ctld_port slurmd_port
  user=$(id -un)
  host=$(hostname -s)
  cpus=$(nproc)
  mem_mib=$(awk '/^MemTotal:/ {print int($2 / 1024)}' /proc/meminfo)
  # Some margin: slurmd drains a node with less memory than configured.
  mem_mib=$((mem_mib * 9 / 10))
  ctld_port=$(free_port)
  slurmd_port=$(free_port)
  [ "$slurmd_port" != "$ctld_port" ] || slurmd_port=$((ctld_port + 1))

  [ -f "$dir/munge.key" ] || mungekey --create --keyfile="$dir/munge.key" >/dev/null 2>&1 ||
    dd if=/dev/urandom of="$dir/munge.key" bs=1024 count=1 status=none
  chmod 600 "$dir/munge.key"
  start_daemon munged munged --foreground --key-file="$dir/munge.key" --socket="$dir/munge.socket" \
    --pid-file="$dir/munged.pid" --log-file="$dir/log/munged.log" --seed-file="$dir/munged.seed"

  cat >"$dir/slurm.conf" <<EOF
$conf_mark: everything under $dir.
ClusterName=grasp$$
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge.socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/state/slurmctld.pid
SlurmdPidFile=$dir/state/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
SlurmdParameters=config_overrides
# Finished jobs stay visible to scontrol for 10 minutes (no accounting here).
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mib State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF="$dir/slurm.conf"

  local i
  for ((i = 0; i < 50; i++)); do
    [ -S "$dir/munge.socket" ] && break
    running_pid munged >/dev/null || break
    sleep 0.1
  done
  if [ ! -S "$dir/munge.socket" ]; then
    log_tails
    do_stop
    fail "munged did not start (logs above)"
  fi

  start_daemon slurmctld "$(command -v slurmctld)" -D -i -f "$dir/slurm.conf"
  start_daemon slurmd "$(command -v slurmd)" -D -N "$host" -f "$dir/slurm.conf"

  local state=""
  for ((i = 0; i < timeout * 5; i++)); do
    state=$(sinfo -h -n "$host" -o %T 2>/dev/null || true)
    [ "$state" = "idle" ] && break
    for name in "${daemons[@]}"; do
      if ! running_pid "$name" >/dev/null; then
        log_tails
        do_stop
        fail "$name exited during start-up (logs above)"
      fi
    done
    sleep 0.2
  done
  if [ "$state" != "idle" ]; then
    log_tails
    do_stop
    fail "the node is not idle after ${timeout} s (state '${state}'; logs above)"
  fi
  echo "local_cluster.sh: one-node cluster up in $dir (node $host, $cpus CPUs); use: export SLURM_CONF=$dir/slurm.conf"
}

case "$action" in
  start) do_start ;;
  stop) do_stop ;;
  env) echo "export SLURM_CONF=$(cd "$dir" && pwd)/slurm.conf" ;;
esac
