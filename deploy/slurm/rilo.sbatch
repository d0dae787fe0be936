#!/usr/bin/env bash
# One rilo training job on a SLURM allocation: the learner and (when the config imitates) the
# discriminator on the allocation's first node, A actor processes on every node, over tcp://
# endpoints that name the first node (bound on every interface there: deployment.bind_host).
#
#   sbatch [--nodes N] [SBATCH OPTIONS] deploy/slurm/rilo.sbatch CONFIG --out RUN
#          [--actors-per-node A] [--port P] [--rilo PATH] [-- FLAGS...]
#   sbatch [--nodes N] deploy/slurm/rilo.sbatch --resume RUN [...] [-- FLAGS...]
#
# Submit from the rilo checkout (or set RILO_HOME to it). CONFIG and FLAGS are those of
# deploy/launch.sh (rilo train's config and flags). RUN and the checkout must be on a
# filesystem every node sees, as cluster homes and scratch are: the learner writes RUN, the
# actors on the other nodes take its config.pbtxt and log to RUN/logs/. The job ends when the
# learner reaches its budget (exit 0) or fails (its exit code). scancel, or the end of the time
# limit, sends SIGTERM: every role saves its state, and `--resume RUN` continues, on any
# allocation (the endpoints follow the new first node).
#
# Options: --actors-per-node A  actor processes per node (default 1, launch.sh's best on two
#                               cores; more where nodes have more cores)
#          --port P             the first of three tcp ports on the first node (default
#                               20000 + 4 * (job id mod 10000), so that jobs sharing a node
#                               differ)
#          --rilo PATH          the rilo binary (default RILO_HOME/build/bin/rilo)
# Encrypted and authenticated traffic between nodes: make keys with `rilo keys DIR` in a
# shared folder and add `-- --curve-keys DIR`.
#SBATCH --job-name=rilo
#SBATCH --nodes=1
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=2
#SBATCH --output=rilo-%j.out
set -uo pipefail

say() { echo "[$(date '+%F %T')] rilo.sbatch: $*"; }
die() {
  echo "rilo.sbatch: $*" >&2
  exit 2
}

here=${RILO_HOME:-${SLURM_SUBMIT_DIR:-$PWD}}
[ -x "$here/deploy/launch.sh" ] ||
  die "no deploy/launch.sh under $here: submit from the rilo checkout or set RILO_HOME to it"

config="" out="" resume=0 per_node=1 port="" rilo="$here/build/bin/rilo"
flags=()
while [ $# -gt 0 ]; do
  case "$1" in
    -h | --help) sed -n '2,25p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    --out) [ $# -ge 2 ] || die "--out needs a folder"; out=$2; shift 2 ;;
    --resume) [ $# -ge 2 ] || die "--resume needs a run folder"; out=$2; resume=1; shift 2 ;;
    --actors-per-node) [ $# -ge 2 ] || die "--actors-per-node needs a count"; per_node=$2; shift 2 ;;
    --port) [ $# -ge 2 ] || die "--port needs a number"; port=$2; shift 2 ;;
    --rilo) [ $# -ge 2 ] || die "--rilo needs a path"; rilo=$2; shift 2 ;;
    --) shift; flags=("$@"); break ;;
    -*) die "unknown option $1 (see --help)" ;;
    *) [ -z "$config" ] || die "one CONFIG only (got $config and $1)"; config=$1; shift ;;
  esac
done
[ -n "${SLURM_JOB_ID:-}" ] || die "run it with sbatch (no SLURM_JOB_ID here; see --help)"
[ -n "$out" ] || die "--out RUN is required (or --resume RUN)"
if ! [[ "$per_node" =~ ^[0-9]+$ ]] || [ "$per_node" -lt 1 ] || [ "$per_node" -gt 64 ]; then
  die "--actors-per-node $per_node is invalid; accepted: 1 to 64"
fi
[ -n "$port" ] || port=$((20000 + 4 * (SLURM_JOB_ID % 10000)))
if ! [[ "$port" =~ ^[0-9]+$ ]] || [ "$port" -lt 1024 ] || [ "$port" -gt 65533 ]; then
  die "--port $port is invalid; accepted: 1024 to 65533 (it uses P, P+1 and P+2)"
fi
out=$(realpath -m "$out")

mapfile -t nodes < <(scontrol show hostnames "${SLURM_JOB_NODELIST:?}")
[ ${#nodes[@]} -ge 1 ] || die "no nodes in SLURM_JOB_NODELIST=$SLURM_JOB_NODELIST"
head=${nodes[0]}
weights="tcp://$head:$((port + 2))"
endpoints=(--trajectories-endpoint "tcp://$head:$port" --scored-endpoint "tcp://$head:$((port + 1))"
  --weights-endpoint "$weights" --bind-host '*')
say "job $SLURM_JOB_ID: learner on $head, $per_node actors on each of ${nodes[*]}; weights at $weights"

# 1. The learner and the discriminator, here on the first node, with the job's endpoints.
if [ "$resume" -eq 1 ]; then
  "$here/deploy/launch.sh" --resume "$out" --actors 0 --rilo "$rilo" -- "${flags[@]}" "${endpoints[@]}" &
else
  [ -n "$config" ] || die "a CONFIG file is required (or --resume RUN)"
  "$here/deploy/launch.sh" "$config" --out "$out" --actors 0 --rilo "$rilo" -- "${flags[@]}" "${endpoints[@]}" &
fi
head_pid=$!
actors_pid=""

# SIGNAL to the actors' launchers, through SLURM: srun would cancel its step (SIGKILL) on a
# signal of its own, where a launcher stops its actors cleanly.
signal_actors() {
  local step
  for step in $(squeue --steps --noheader --format=%i --jobs "$SLURM_JOB_ID" 2>/dev/null); do
    case "$step" in *.batch | *.extern) ;; *) scancel --quiet --signal="$1" "$step" ;; esac
  done
}
stop() { # SIGNAL: both launchers, which stop their roles (saving their state)
  [ -n "$actors_pid" ] && signal_actors "$1"
  kill "-$1" "$head_pid" 2>/dev/null
}
on_signal() {
  trap '' INT TERM
  say "stopping on a signal: every role saves its state"
  stop TERM
  wait "$head_pid" 2>/dev/null
  [ -n "$actors_pid" ] && wait "$actors_pid" 2>/dev/null
  say "stopped; continue with: sbatch deploy/slurm/rilo.sbatch --resume $out"
  exit 130
}
trap on_signal INT TERM

# 2. The actors, once the run's config names this job's endpoints (a resumed run's config
# still names the last allocation's until the learner has rewritten it).
deadline=$((SECONDS + 300))
until grep -qsF "weights: \"$weights\"" "$out/config.pbtxt"; do
  if ! kill -0 "$head_pid" 2>/dev/null; then
    wait "$head_pid"
    code=$?
    say "the learner's launcher stopped before the learner started (exit $code)"
    exit "$code"
  fi
  if [ "$SECONDS" -ge "$deadline" ]; then
    say "the learner did not start within 300 s; stopping"
    stop TERM
    wait "$head_pid"
    exit 1
  fi
  sleep 0.5
done
# One launcher per node, each with its own actor ids; srun forwards SIGTERM to them.
srun --overlap --nodes="${#nodes[@]}" --ntasks-per-node=1 --kill-on-bad-exit=0 \
  bash -c 'exec "$0" --join "$1" --actors "$2" --first-id $(($2 * SLURM_PROCID)) --rilo "$3"' \
  "$here/deploy/launch.sh" "$out" "$per_node" "$rilo" &
actors_pid=$!

# 3. The learner's end is the job's end.
wait "$head_pid"
code=$?
say "the learner's launcher ended (exit $code); stopping the actors"
signal_actors TERM
deadline=$((SECONDS + 30))
while kill -0 "$actors_pid" 2>/dev/null && [ "$SECONDS" -lt "$deadline" ]; do sleep 0.5; done
kill -KILL "$actors_pid" 2>/dev/null
wait "$actors_pid" 2>/dev/null
say "run folder: $out (logs/, metrics.csv, checkpoints/, policy.pb)"
exit "$code"
