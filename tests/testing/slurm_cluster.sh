# shellcheck shell=bash disable=SC2034 # slurm_cluster_problem is for the caller
# A single-node SLURM cluster for the tests (sourced, not run): munged, slurmctld and slurmd
# from Debian's munge and slurm-wlm, with their key, config, state, spool and logs in a
# folder of the caller's and ports nobody else uses. The system's own munge and slurm (if any)
# are left alone. Needs root (slurmd runs jobs as their user).
#   slurm_cluster_start DIR   starts it and exports SLURM_CONF; returns non-zero and sets
#                             slurm_cluster_problem when it cannot start
#   slurm_cluster_stop        stops what it started

slurm_cluster_pids=()

# A free tcp port on this machine (the kernel picks it).
slurm_free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("", 0)); print(s.getsockname()[1])'
}

slurm_cluster_start() {
  local dir=$1 node cpus memory p
  slurm_cluster_problem=""
  if [ "$(id -u)" -ne 0 ]; then
    slurm_cluster_problem="not root (slurmd must run as root)"
    return 1
  fi
  for p in munged mungekey slurmctld slurmd sbatch squeue scontrol; do
    if ! command -v "$p" >/dev/null; then
      slurm_cluster_problem="no $p (apt-get install slurm-wlm munge; ./deploy/install_deps.sh --tests does)"
      return 1
    fi
  done
  node=$(hostname -s)
  cpus=$(nproc)
  memory=$(awk '/MemTotal/ {print int($2 / 1024)}' /proc/meminfo)
  mkdir -p "$dir/munge" "$dir/state" "$dir/spool" "$dir/log" || return 1
  chmod 700 "$dir" "$dir/munge"
  : >"$dir/plugstack.conf"
  if ! mungekey --create --keyfile="$dir/munge/munge.key" 2>"$dir/log/mungekey.log"; then
    slurm_cluster_problem="mungekey failed: $(cat "$dir/log/mungekey.log")"
    return 1
  fi
  if ! munged --force --socket="$dir/munge/socket" --key-file="$dir/munge/munge.key" \
    --log-file="$dir/log/munged.log" --pid-file="$dir/munge/munged.pid" \
    --seed-file="$dir/munge/munged.seed" 2>>"$dir/log/munged.log"; then
    slurm_cluster_problem="munged did not start: $(tail -3 "$dir/log/munged.log")"
    return 1
  fi
  slurm_cluster_pids+=("$(cat "$dir/munge/munged.pid")")
  cat >"$dir/slurm.conf" <<EOF
ClusterName=rilotest
SlurmctldHost=$node
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$(slurm_free_port)
SlurmdPort=$(slurm_free_port)
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
PlugStackConfig=$dir/plugstack.conf
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
KillWait=20
NodeName=$node CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=rilotest Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF="$dir/slurm.conf"
  if ! slurmctld -f "$SLURM_CONF" 2>>"$dir/log/slurmctld.log"; then
    slurm_cluster_problem="slurmctld did not start: $(tail -3 "$dir/log/slurmctld.log")"
    return 1
  fi
  slurm_cluster_wait_pid "$dir/slurmctld.pid"
  if ! slurmd -f "$SLURM_CONF" 2>>"$dir/log/slurmd.log"; then
    slurm_cluster_problem="slurmd did not start: $(tail -3 "$dir/log/slurmd.log")"
    return 1
  fi
  slurm_cluster_wait_pid "$dir/slurmd.pid"
  # The node is up once the controller has heard from slurmd.
  local deadline=$((SECONDS + 60))
  until sinfo --noheader --format=%t 2>/dev/null | grep -qE '^(idle|mix|alloc)'; do
    if [ "$SECONDS" -ge "$deadline" ]; then
      slurm_cluster_problem="the node did not come up within 60 s: $(sinfo 2>&1 | tail -1);" \
        "$(tail -2 "$dir/log/slurmd.log")"
      return 1
    fi
    sleep 0.5
  done
}

# Waits (10 s at most) for a daemon's pid file and notes its pid.
slurm_cluster_wait_pid() {
  local deadline=$((SECONDS + 10))
  until [ -s "$1" ] || [ "$SECONDS" -ge "$deadline" ]; do sleep 0.2; done
  [ -s "$1" ] && slurm_cluster_pids+=("$(cat "$1")")
}

slurm_cluster_stop() {
  local p
  if [ -n "${SLURM_CONF:-}" ]; then scancel --quiet --user="$(id -un)" 2>/dev/null; fi
  for p in "${slurm_cluster_pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  sleep 1
  for p in "${slurm_cluster_pids[@]}"; do kill -KILL "$p" 2>/dev/null; done
  slurm_cluster_pids=()
}
