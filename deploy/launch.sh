#!/usr/bin/env bash
# Runs one training job as processes on this machine: the learner, the discriminator (when the
# config has demos), its scorers (when the config has discriminator_scorers, --scorers) and N
# actors, each `rilo ROLE`, over ipc:// sockets in the run folder (or the endpoints of the
# config's deployment section).
#
#   deploy/launch.sh CONFIG --out RUN [--actors N] [--force] [-- FLAGS...]
#   deploy/launch.sh --resume RUN [--actors N] [-- FLAGS...]
#   deploy/launch.sh --join RUN [--actors N] [--first-id K]
#
# CONFIG is a TrainConfig text file (rilo train --print-config shows every field); FLAGS are
# rilo train's config flags (--steps, --moves, ...), applied over it. The learner starts
# first and owns RUN; the others start once it has written RUN/config.pbtxt, and take their
# config from there, so every role runs the same one. An actor or a scorer that dies is
# started again (an actor as a new incarnation) after a back-off (1, 2, 4 ... 30 s; counted);
# the discriminator or the
# learner dying stops the job. The job ends when the learner reaches its budget (exit 0), on
# Ctrl-C / SIGTERM (every role saves its state; exit 130), or when a role fails (its exit
# code). Progress and what happened go to stdout and RUN/logs/launch.log; each role logs to
# RUN/logs/ROLE.log.
# --join adds N actors (ids K to K+N-1) to a job whose learner runs elsewhere, another host
# of a cluster say (deploy/slurm/rilo.sbatch): they take RUN/config.pbtxt, once the learner
# has written it, and its endpoints; they are restarted like the others and stop on Ctrl-C /
# SIGTERM, or (exit 3) when every one of them has lost the learner for the deployment's
# peer_timeout_s. RUN must then be a folder both hosts see.
#
# Options: --actors N     actor processes (default 1: the best of 1, 2, 4, 8 on two cores,
#                         docs/deployment.md); 0 runs the learner and discriminator only
#          --first-id K   the first actor id (default 0; ids must differ across a job)
#          --rilo PATH    the rilo binary (default build/bin/rilo)
# Scorers come from the config: discriminator_scorers in CONFIG, or `-- --scorers N`.
set -uo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)

usage() { sed -n '2,/^set -uo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'; }
die() {
  echo "launch: $*" >&2
  exit 2
}

config="" out="" resume=0 join=0 force=0 actors=1 first_id=0 rilo="$here/build/bin/rilo"
flags=()
while [ $# -gt 0 ]; do
  case "$1" in
    -h | --help) usage; exit 0 ;;
    --out) [ $# -ge 2 ] || die "--out needs a folder"; out=$2; shift 2 ;;
    --resume) [ $# -ge 2 ] || die "--resume needs a run folder"; out=$2; resume=1; shift 2 ;;
    --join) [ $# -ge 2 ] || die "--join needs a run folder"; out=$2; join=1; shift 2 ;;
    --actors) [ $# -ge 2 ] || die "--actors needs a count"; actors=$2; shift 2 ;;
    --first-id) [ $# -ge 2 ] || die "--first-id needs an id"; first_id=$2; shift 2 ;;
    --rilo) [ $# -ge 2 ] || die "--rilo needs a path"; rilo=$2; shift 2 ;;
    --force) force=1; shift ;;
    --) shift; flags=("$@"); break ;;
    -*) die "unknown option $1 (see --help)" ;;
    *) [ -z "$config" ] || die "one CONFIG only (got $config and $1)"; config=$1; shift ;;
  esac
done
if ! [[ "$actors" =~ ^[0-9]+$ ]] || [ "$actors" -gt 64 ]; then
  die "--actors $actors is invalid; accepted: 0 to 64"
fi
if ! [[ "$first_id" =~ ^[0-9]+$ ]] || [ "$first_id" -gt 999936 ]; then
  die "--first-id $first_id is invalid; accepted: 0 to 999936"
fi
[ -x "$rilo" ] || die "no rilo binary at $rilo (build with ./deploy/build.sh build, or --rilo PATH)"
[ -n "$out" ] || die "--out RUN is required (or --resume RUN, --join RUN)"
[ $((resume + join)) -le 1 ] || die "--resume and --join do not go together"
if [ "$join" -eq 1 ]; then
  [ -z "$config" ] || die "--join uses the run's own config; drop $config"
  [ "$force" -eq 0 ] || die "--force does not go with --join"
  [ ${#flags[@]} -eq 0 ] || die "--join takes no config flags; the learner's config rules"
  [ "$actors" -ge 1 ] || die "--join needs --actors 1 or more"
elif [ "$resume" -eq 1 ]; then
  [ -z "$config" ] || die "--resume uses the run's own config; drop $config"
  [ -f "$out/config.pbtxt" ] || die "$out holds no run to resume (no config.pbtxt)"
  [ "$force" -eq 0 ] || die "--force starts over; it does not go with --resume"
else
  [ -n "$config" ] || die "a CONFIG file is required (or --resume RUN)"
  [ -f "$config" ] || die "CONFIG $config is not a file"
fi
# The same checks the learner makes, before anything starts; also tells whether it imitates.
if [ "$join" -eq 1 ]; then
  effective=""
elif [ "$resume" -eq 1 ]; then
  effective=$("$rilo" train --resume "$out" --print-config "${flags[@]}" 2>&1) || die "$effective"
else
  effective=$("$rilo" train --config "$config" --print-config "${flags[@]}" 2>&1) || die "$effective"
fi
imitates=0
grep -q '^demos: "..*"' <<<"$effective" && imitates=1
scorers=0
if [ "$imitates" -eq 1 ]; then
  scorers=$(sed -n 's/^discriminator_scorers: \([0-9]*\)$/\1/p' <<<"$effective")
  scorers=${scorers:-0}
fi

mkdir -p "$out/logs" || die "cannot make $out/logs"
launch_log="$out/logs/launch.log"
[ "$join" -eq 1 ] && launch_log="$out/logs/launch-actors-$first_id.log"
say() { echo "[$(date '+%F %T')] launch: $*" | tee -a "$launch_log"; }

declare -A pid_of   # role name -> pid
declare -A restarts # worker (actor-I, scorer-J) -> restarts so far
declare -A streak   # worker -> restarts since it last lived a minute (sets the back-off)
declare -A due      # worker -> SECONDS at which to restart it
declare -A born     # worker -> SECONDS it was started at

start_role() { # NAME ARGS...
  local name=$1
  shift
  "$rilo" "$@" >>"$out/logs/$name.out" 2>&1 &
  pid_of[$name]=$!
}

stop_all() { # SIGNAL: every role, then KILL after 20 s
  local sig=$1 deadline=$((SECONDS + 20)) alive
  for p in "${pid_of[@]}"; do kill "-$sig" "$p" 2>/dev/null; done
  while :; do
    alive=0
    for p in "${pid_of[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
    [ "$alive" -eq 0 ] && break
    if [ "$SECONDS" -ge "$deadline" ]; then
      say "roles still running 20 s after SIG$sig: killing them"
      for p in "${pid_of[@]}"; do kill -KILL "$p" 2>/dev/null; done
      break
    fi
    sleep 0.2
  done
  for p in "${pid_of[@]}"; do wait "$p" 2>/dev/null; done
}

on_signal() {
  trap '' INT TERM # one stop at a time; stop_all kills what does not stop within 20 s
  say "stopping on a signal: every role saves its state"
  stop_all TERM
  report
  if [ "$join" -eq 1 ]; then
    say "stopped"
  else
    say "stopped; continue with: deploy/launch.sh --resume $out --actors $actors"
  fi
  exit 130
}
trap on_signal INT TERM

report() {
  local actor_total=0 scorer_total=0
  for name in "${!restarts[@]}"; do
    case "$name" in
      actor-*) actor_total=$((actor_total + restarts[$name])) ;;
      scorer-*) scorer_total=$((scorer_total + restarts[$name])) ;;
    esac
  done
  say "actor restarts: $actor_total"
  [ "$scorers" -gt 0 ] && say "scorer restarts: $scorer_total"
  say "logs: $out/logs/; metrics: $out/metrics.csv (TensorBoard: $out/events.out.tfevents.*);" \
    "checkpoints: $out/checkpoints/; policy: $out/policy.pb"
}

run_config="$out/config.pbtxt"
# Joining: the learner (elsewhere) makes the run; the actors come once its config is there.
if [ "$join" -eq 1 ]; then
  deadline=$((SECONDS + 300))
  until [ -f "$run_config" ]; do
    [ "$SECONDS" -lt "$deadline" ] || { say "no learner made $run_config within 300 s"; exit 3; }
    sleep 0.5
  done
  say "joining the job in $out with actors $first_id to $((first_id + actors - 1))"
fi

# 1. The learner, alone until it has made the run its own (not when joining one).
if [ "$join" -eq 0 ]; then
  learner_args=(learner --out "$out" --quiet)
  if [ "$resume" -eq 1 ]; then
    learner_args+=(--resume)
  else
    learner_args+=(--config "$config")
    [ "$force" -eq 1 ] && learner_args+=(--force)
  fi
  start_role learner "${learner_args[@]}" "${flags[@]}"
  learner=${pid_of[learner]}
  say "learner pid $learner (log $out/logs/learner.log)"
  deadline=$((SECONDS + 120))
  until grep -qs "pid $learner: trajectories at" "$out/logs/learner.log"; do
    if ! kill -0 "$learner" 2>/dev/null; then
      wait "$learner"
      code=$?
      say "the learner stopped before it started (exit $code):"
      tail -5 "$out/logs/learner.out" | tee -a "$launch_log"
      exit "$code"
    fi
    if [ "$SECONDS" -ge "$deadline" ]; then
      say "the learner did not start within 120 s; stopping it"
      stop_all TERM
      exit 1
    fi
    sleep 0.2
  done
fi

# 2. The discriminator, when the run imitates.
if [ "$imitates" -eq 1 ]; then
  disc_args=(discriminator --out "$out" --config "$run_config")
  [ "$resume" -eq 1 ] && disc_args+=(--resume)
  start_role discriminator "${disc_args[@]}"
  say "discriminator pid ${pid_of[discriminator]} (log $out/logs/discriminator.log)"
fi

# 3. The scorers (when the discriminator has them) and the actors: the workers, restarted when
# they die.
start_worker() { # NAME: actor-I or scorer-J
  start_role "$1" "${1%%-*}" --out "$out" --config "$run_config" --id "${1#*-}"
  born[$1]=$SECONDS
}
declare -A lost # worker -> 1 once it stopped because it lost the learner (joined actors only)
workers=()
if [ "$join" -eq 0 ]; then
  for ((j = 0; j < scorers; j++)); do workers+=("scorer-$j"); done
fi
for ((i = first_id; i < first_id + actors; i++)); do workers+=("actor-$i"); done
for name in "${workers[@]}"; do
  restarts[$name]=0
  streak[$name]=0
  start_worker "$name"
done
[ "$scorers" -gt 0 ] && [ "$join" -eq 0 ] &&
  say "$scorers scorers started (logs $out/logs/scorer-*.log)"
[ "$actors" -gt 0 ] && say "$actors actors started (logs $out/logs/actor-*.log)"

# 4. Watch: the learner's end ends the job; a dead actor comes back after a back-off.
while :; do
  if [ "$join" -eq 0 ] && ! kill -0 "$learner" 2>/dev/null; then
    wait "$learner"
    code=$?
    unset 'pid_of[learner]'
    if [ "$code" -eq 0 ]; then
      say "the learner reached its budget"
    else
      say "the learner stopped (exit $code)"
    fi
    stop_all TERM
    tail -2 "$out/logs/learner.out" | tee -a "$launch_log"
    report
    exit "$code"
  fi
  if [ "$imitates" -eq 1 ] && ! kill -0 "${pid_of[discriminator]}" 2>/dev/null; then
    wait "${pid_of[discriminator]}"
    code=$?
    unset 'pid_of[discriminator]'
    say "the discriminator stopped (exit $code): $(tail -2 "$out/logs/discriminator.out" | tr '\n' ' ')"
    say "stopping the job (its state is saved: deploy/launch.sh --resume $out)"
    stop_all TERM
    report
    exit "$([ "$code" -eq 0 ] && echo 1 || echo "$code")"
  fi
  for name in "${workers[@]}"; do
    label="${name%%-*} ${name#*-}" # actor 3, scorer 0
    if [ -n "${pid_of[$name]:-}" ] && ! kill -0 "${pid_of[$name]}" 2>/dev/null; then
      wait "${pid_of[$name]}"
      code=$?
      unset "pid_of[$name]"
      # Joined actors that lost the learner (exit 3) are not restarted: the job is over, or
      # its learner is down for longer than the run allows.
      if [ "$join" -eq 1 ] && [ "$code" -eq 3 ]; then
        lost[$name]=1
        say "$label lost the learner (exit 3): $(tail -1 "$out/logs/$name.out")"
        if [ "${#lost[@]}" -eq "$actors" ]; then
          report
          say "every actor here lost the learner; stopping"
          exit 3
        fi
        continue
      fi
      # A life of a minute or more resets the back-off.
      [ $((SECONDS - born[$name])) -ge 60 ] && streak[$name]=0
      backoff=$((1 << (streak[$name] < 5 ? streak[$name] : 5)))
      [ "$backoff" -gt 30 ] && backoff=30
      streak[$name]=$((streak[$name] + 1))
      restarts[$name]=$((restarts[$name] + 1))
      due[$name]=$((SECONDS + backoff))
      say "$label died (exit $code); restart ${restarts[$name]} in ${backoff} s"
    fi
    if [ -z "${pid_of[$name]:-}" ] && [ -n "${due[$name]:-}" ] && [ "$SECONDS" -ge "${due[$name]}" ]; then
      unset "due[$name]"
      start_worker "$name"
      say "$label started again (pid ${pid_of[$name]})"
    fi
  done
  sleep 0.5
done
