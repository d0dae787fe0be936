#!/usr/bin/env bash
# Faults a job of role processes must survive, each with its figures printed:
#  1. thousands of malformed, truncated, multi-frame, wrong-version, wrong-body, unusable and
#     oversized messages at the learner's and the discriminator's trajectory endpoints: each
#     counted under its kind (rilo status), none learned from, the good actor still served,
#     the receiver's memory flat;
#  2. the discriminator stopped (SIGSTOP) for 10 s: the learner's and the actor's memory stay
#     bounded, and after SIGCONT the job drains and learns on;
#  3. the learner killed with SIGKILL three times while it checkpoints after every update:
#     each time it resumes from a whole checkpoint, and the run reaches its budget;
#  4. a random actor of three killed with SIGKILL every 3 s for a minute under
#     deploy/launch.sh: every kill is a counted restart, the job learns on, and nothing more is
#     accepted from an incarnation once it is dead (its receipt stands still).
# Loopback (ipc) only; every wait has a deadline.
# usage: fault_test.sh RILO_BINARY FLOOD_PEER_BINARY
set -u
rilo=$1
flood=$2
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=tests/testing/scratch.sh
. "$here/testing/scratch.sh"
# shellcheck source=tests/testing/cli_helpers.sh
. "$here/testing/cli_helpers.sh"

# shellcheck source=tests/testing/small_job.sh
. "$here/testing/small_job.sh"
small_demos "$tmp/demos.tfrecord" 200 || bad "demos"

rss_kb() { awk '/^VmRSS/ {print $2}' "/proc/$1/status" 2>/dev/null || echo 0; }
# memory_bound WHAT BEFORE AFTER LIMIT_KB: RSS may grow by less than LIMIT_KB. Under the
# sanitizers (LSAN_OPTIONS is set for their tests) freed memory sits in ASan's quarantine, so
# RSS says nothing there: the figures are printed, not checked.
memory_bound() {
  if [ -n "${LSAN_OPTIONS:-}" ]; then
    echo "$1: RSS $2 -> $3 kB (not checked under the sanitizers)"
  elif [ $(($3 - $2)) -lt "$4" ]; then
    ok
  else
    bad "$1: RSS grew from $2 to $3 kB"
  fi
}
# counter RUN ROLE NAME: a counter from rilo status ("learner", "discriminator", "actor 0").
counter() {
  "$rilo" status "$1" 2>/dev/null | grep "^$2 " | grep -o "[ ,]$3 [0-9]*" | grep -o '[0-9]*$'
}
version() { "$rilo" status "$1" 2>/dev/null | grep "^$2 " | awk '{print $7}'; }
# counted RUN ROLE KIND WANT: waits up to 30 s for the role to have taken in the whole flood.
counted() {
  local deadline=$((SECONDS + 30))
  while [ "$SECONDS" -lt "$deadline" ]; do
    [ "$(counter "$1" "$2" "$3")" = "$4" ] && return 0
    sleep 0.5
  done
  return 1
}
# wait_version RUN ROLE ABOVE SECONDS: until the role's policy version exceeds ABOVE.
wait_version() {
  local deadline=$((SECONDS + $4)) v
  while [ "$SECONDS" -lt "$deadline" ]; do
    v=$(version "$1" "$2")
    [ -n "$v" ] && [ "$v" -gt "$3" ] && return 0
    sleep 0.5
  done
  return 1
}
count=500
# flood ENDPOINT ARGS...: floods in the background, staying connected (--hold) until killed;
# sets $sent to its counts once it has sent everything.
flood() {
  # The file exists before the loop reads it: the background job opens it only once forked.
  : >"$tmp/flood.out"
  "$flood" "$1" "$count" --hold 120 "${@:2}" >"$tmp/flood.out" 2>&1 &
  flooder=$!
  pids+=("$flooder")
  local deadline=$((SECONDS + 120))
  while [ "$(grep -c . "$tmp/flood.out")" -lt 5 ] && [ "$SECONDS" -lt "$deadline" ]; do sleep 0.2; done
  sent=$(cat "$tmp/flood.out")
}

# 1a. The learner's endpoint (a run without demos).
run="$tmp/rl"
start learner learner --out "$run" "${small[@]}" --steps 100000000 --quiet
learner=$started
start actor actor --out "$run" --id 0 "${small[@]}"
actor=$started
wait_version "$run" learner 2 60 && ok || bad "the job did not start: $(cat "$tmp/learner.log")"
rss_before=$(rss_kb "$learner")
v_before=$(version "$run" learner)
t0=$SECONDS
flood "ipc://$run/sockets/trajectories" --oversized
for kind in not_protobuf other_version wrong_body multipart rejected; do
  want=$(grep "^$kind " <<<"$sent" | awk '{print $2}')
  counted "$run" learner "$kind" "$want" && ok ||
    bad "learner counted $kind $(counter "$run" learner "$kind"), the flood sent $want"
done
echo "flood of the learner: $((count * 9 + 1)) bad messages taken in $((SECONDS - t0)) s"
kill "$flooder"
wait_version "$run" learner $((v_before + 3)) 30 && ok || bad "the learner stopped learning under the flood"
rss_after=$(rss_kb "$learner")
echo "learner RSS: ${rss_before} kB before the flood, ${rss_after} kB after"
memory_bound "learner under the flood" "$rss_before" "$rss_after" 65536
lines=$(grep -c "dropped a malformed message\|rejected a trajectory" "$run/logs/learner.log")
echo "learner log: $lines lines for the flood (rate-limited)"
[ "$lines" -le 12 ] && ok || bad "$lines log lines for the flood"
kill -TERM "$learner" "$actor"
finishes "$learner" 60

# 1b and 2. The discriminator's endpoint, then the discriminator stopped for 10 s.
run="$tmp/imit"
start learner2 learner --out "$run" "${small[@]}" --demos "$tmp/demos.tfrecord" \
  --steps 100000000 --quiet
learner=$started
for _ in $(seq 100); do [ -f "$run/config.pbtxt" ] && break; sleep 0.1; done
start disc discriminator --config "$run/config.pbtxt" --out "$run"
disc=$started
start actor2 actor --config "$run/config.pbtxt" --out "$run" --id 0
actor=$started
wait_version "$run" learner 2 60 && ok || bad "the imitation job did not start: $(cat "$tmp/learner2.log")"
rss_before=$(rss_kb "$disc")
flood "ipc://$run/sockets/trajectories"
for kind in not_protobuf other_version wrong_body multipart; do
  want=$(grep "^$kind " <<<"$sent" | awk '{print $2}')
  counted "$run" discriminator "$kind" "$want" && ok ||
    bad "discriminator counted $kind $(counter "$run" discriminator "$kind"), the flood sent $want"
done
kill "$flooder"
sleep 1  # the episodes D forwarded reach the learner
# What the discriminator cannot score it rejects; what it can (a NaN reward) the learner does.
rejected=$(($(counter "$run" discriminator rejected) + $(counter "$run" learner rejected)))
want=$(grep "^rejected " <<<"$sent" | awk '{print $2}')
[ "$rejected" = "$want" ] && ok || bad "$rejected rejected by the discriminator and the learner, the flood sent $want"
rss_after=$(rss_kb "$disc")
echo "discriminator RSS: ${rss_before} kB before the flood, ${rss_after} kB after"
memory_bound "discriminator under the flood" "$rss_before" "$rss_after" 65536

learner_rss=$(rss_kb "$learner")
actor_rss=$(rss_kb "$actor")
kill -STOP "$disc"
sleep 10
learner_rss_stopped=$(rss_kb "$learner")
actor_rss_stopped=$(rss_kb "$actor")
v_stopped=$(version "$run" learner)
echo "discriminator stopped 10 s: learner RSS $learner_rss -> $learner_rss_stopped kB, actor RSS $actor_rss -> $actor_rss_stopped kB"
memory_bound "learner while D was stopped" "$learner_rss" "$learner_rss_stopped" 32768
memory_bound "actor while D was stopped" "$actor_rss" "$actor_rss_stopped" 32768
"$rilo" status "$run" | grep -q "^discriminator  *UNRESPONSIVE" && ok || bad "stopped D not unresponsive: $("$rilo" status "$run")"
kill -CONT "$disc"
wait_version "$run" learner $((v_stopped + 3)) 30 && ok || bad "the job did not drain after SIGCONT"
kill -TERM "$learner" "$disc" "$actor"
finishes "$learner" 60
finishes "$disc" 60
finishes "$actor" 60

# 3. The learner SIGKILLed three times, checkpointing after every update; the actor runs on.
run="$tmp/kills"
start actor3 actor --out "$run" --id 0 "${small[@]}"
actor=$started
# The budget outlasts the three kills (about 10 s in); under the sanitizers, 3-5x slower, half
# of it does (30k env steps took 71 s there, checkpointing every update).
kill_budget=60000
[ -n "${LSAN_OPTIONS:-}" ] && kill_budget=30000
start learner3 learner --out "$run" "${small[@]}" --steps "$kill_budget" --checkpoint-every 1 --quiet
learner=$started
mid_write=0
# The first kill waits for the first checkpoint: a slow start (sanitizers) is no run to resume.
for _ in $(seq 1200); do
  compgen -G "$run/checkpoints/ckpt-*" >/dev/null && break
  sleep 0.1
done
compgen -G "$run/checkpoints/ckpt-*" >/dev/null && ok ||
  bad "no checkpoint within 120 s: $(cat "$tmp/learner3.log")"
for kill in 1 2 3; do
  sleep "$(awk -v r=$RANDOM 'BEGIN {print 1.5 + r / 32768 * 1.5}')"
  kill -KILL "$learner"
  finishes "$learner" 10
  ls "$run/checkpoints/"*.tmp.* >/dev/null 2>&1 && mid_write=$((mid_write + 1))
  start "learner3-$kill" learner --out "$run" --resume --quiet
  learner=$started
  # Resumed (from a whole checkpoint) before the next kill comes.
  for _ in $(seq 600); do grep -q "resuming from" "$tmp/learner3-$kill.log" && break; sleep 0.1; done
  grep -q "resuming from" "$tmp/learner3-$kill.log" && ok ||
    bad "resume $kill: $(cat "$tmp/learner3-$kill.log")"
done
finishes "$learner" 240
[ "$code" -eq 0 ] && ok || bad "the learner after three kills exited $code: $(cat "$tmp/learner3-3.log")"
grep -q "^learner done after" "$tmp/learner3-3.log" && ok || bad "no budget: $(cat "$tmp/learner3-3.log")"
echo "learner kills: 3, of them $mid_write left a half-written checkpoint behind"
# No half-written checkpoint survives a resume: the next start removes those of dead writers.
ls "$run/checkpoints/"*.tmp.* >/dev/null 2>&1 && bad "temporary checkpoint files left: $(ls "$run/checkpoints")" || ok
kill -TERM "$actor"
finishes "$actor" 30

# 4. Actor churn under the launcher.
small_config "$tmp/churn.pbtxt"
run="$tmp/churn"
"$here/../deploy/launch.sh" "$tmp/churn.pbtxt" --out "$run" --actors 3 --rilo "$rilo" \
  -- --steps 100000000 >"$tmp/churn.log" 2>&1 &
launcher=$!
pids+=("$launcher")
extra_cleanup() { pkill -KILL -f "rilo .*--out $tmp/churn" 2>/dev/null; }
wait_version "$run" learner 5 60 || bad "the churn job did not start: $(cat "$tmp/churn.log")"
steps_before=$(counter "$run" learner env_steps)
kills=0
dead=() # incarnations killed
end=$((SECONDS + 60))
while [ "$SECONDS" -lt "$end" ]; do
  id=$((RANDOM % 3))
  victim=$(pgrep -f "rilo actor --out $run .*--id $id\$" | head -1)
  incarnation=$("$rilo" status "$run" | awk -v id="$id" '$1 == "actor" && $2 == id' |
    grep -o "incarnation [0-9a-f]*" | awk '{print $2}')
  if [ -n "$victim" ] && kill -KILL "$victim" 2>/dev/null; then
    kills=$((kills + 1))
    [ -n "$incarnation" ] && dead+=("$incarnation")
  fi
  sleep 3
done
sleep 2
steps_after=$(counter "$run" learner env_steps)
[ "$steps_after" -gt "$steps_before" ] && ok || bad "no learning under churn ($steps_before, $steps_after)"
restarts=$(grep -c "died (exit 137)" "$run/logs/launch.log")
[ "$restarts" -eq "$kills" ] && ok || bad "$kills kills, $restarts restarts counted: $(cat "$tmp/churn.log")"
# A dead incarnation's receipt (what the learner took from it) does not move any more.
first=$("$rilo" status --endpoint "ipc://$run/sockets/weights" 2>&1)
sleep 3
second=$("$rilo" status --endpoint "ipc://$run/sockets/weights" 2>&1)
moved=0 heard=0
for incarnation in "${dead[@]}"; do
  grep -q "incarnation $incarnation " <<<"$first" && heard=$((heard + 1))
  [ "$(grep "incarnation $incarnation " <<<"$first")" = "$(grep "incarnation $incarnation " <<<"$second")" ] ||
    moved=$((moved + 1))
done
[ "$moved" -eq 0 ] && ok || bad "$moved dead incarnations still delivered: $first / $second"
# The check means something only for incarnations the learner had heard from.
[ "$heard" -gt 0 ] && ok || bad "no dead incarnation in the learner's receipts: $first"
echo "actor churn: $kills kills in 60 s, $restarts restarts counted; env steps $steps_before -> $steps_after;" \
  "$heard of ${#dead[@]} dead incarnations in the receipts, none delivered after death"
kill -TERM "$launcher"
finishes "$launcher" 60
[ "$code" -eq 130 ] && ok || bad "the churn launcher exited $code on SIGTERM"

finish
