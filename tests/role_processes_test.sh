#!/usr/bin/env bash
# The roles as processes of their own (rilo learner, rilo discriminator, rilo actor) over
# ipc:// sockets in a run folder: they meet in any start order, a run with a discriminator
# between them reaches its budget, signals stop a role cleanly, a role whose peer is gone
# gives up with exit code 3, a second learner or discriminator in one folder is refused,
# `rilo status` tells live, unresponsive, killed and exited roles apart, and bad endpoints are
# refused naming the field. Every wait has a deadline.
# usage: role_processes_test.sh RILO_BINARY
set -u
rilo=$1
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=tests/testing/scratch.sh
. "$here/testing/scratch.sh"
# shellcheck source=tests/testing/cli_helpers.sh
. "$here/testing/cli_helpers.sh"

# shellcheck source=tests/testing/small_job.sh
. "$here/testing/small_job.sh"

# Actor first, learner second: the actor waits for the weights, then both work.
run="$tmp/rl"
start actor0 actor --out "$run" --id 0 "${small[@]}"
actor=$started
sleep 1
start learner learner --out "$run" "${small[@]}" --steps 3000 --quiet
learner=$started
finishes "$learner" 120
[ "$code" -eq 0 ] && ok || bad "learner exited $code: $(cat "$tmp/learner.log")"
grep -q "^learner done after" "$tmp/learner.log" && ok || bad "no summary: $(cat "$tmp/learner.log")"
grep -q "0 malformed, 0 rejected" "$tmp/learner.log" && ok || bad "learner dropped: $(cat "$tmp/learner.log")"
kill -TERM "$actor"
finishes "$actor" 30
[ "$code" -eq 130 ] && ok || bad "actor after SIGTERM exited $code: $(cat "$tmp/actor0.log")"
grep -q "^actor 0: [1-9][0-9]* episodes sent .* [0-9]* of them not confirmed by the learner at exit" "$tmp/actor0.log" && ok || bad "actor summary: $(cat "$tmp/actor0.log")"
for f in config.pbtxt metrics.csv policy.pb logs/learner.log logs/actor-0.log; do
  [ -e "$run/$f" ] && ok || bad "no $f in the run folder"
done
# The same run resumed by a learner process: the run's own config, a larger budget.
start actor0b actor --out "$run" --id 0 "${small[@]}"
actor=$started
start learner2 learner --out "$run" --resume --steps 4000 --quiet
finishes "$started" 120
[ "$code" -eq 0 ] && ok || bad "resumed learner exited $code: $(cat "$tmp/learner2.log")"
grep -q "resuming from" "$tmp/learner2.log" && ok || bad "no resume: $(cat "$tmp/learner2.log")"
kill -TERM "$actor"
finishes "$actor" 30

# The learner killed with SIGKILL mid-run and started again with --resume: the same actor
# process (no restart) reconnects, and the run reaches its budget from a whole checkpoint.
run="$tmp/relearn"
start actor_r actor --out "$run" --id 0 "${small[@]}"
actor=$started
start lk learner --out "$run" "${small[@]}" --steps 200000 --checkpoint-every 5 --quiet
learner=$started
for _ in $(seq 1 300); do
  [ "$(ls "$run/checkpoints" 2>/dev/null | grep -c '^ckpt-')" -ge 2 ] && break
  sleep 0.1
done
kill -KILL "$learner"
wait "$learner" 2>/dev/null
killed_at=$(tail -1 "$run/metrics.csv" | cut -d, -f2)
start lr learner --out "$run" --resume --steps $((killed_at + 3000)) --quiet
finishes "$started" 120
[ "$code" -eq 0 ] && ok || bad "the learner resumed after SIGKILL exited $code: $(cat "$tmp/lr.log")"
grep -q "resuming from" "$tmp/lr.log" && ok || bad "no resume after SIGKILL: $(cat "$tmp/lr.log")"
kill -0 "$actor" 2>/dev/null && ok || bad "the actor did not outlive the learner: $(cat "$tmp/actor_r.log")"
kill -TERM "$actor"
finishes "$actor" 30
[ "$code" -eq 130 ] && ok || bad "actor after the learner's restart exited $code: $(cat "$tmp/actor_r.log"; tail -5 "$run/logs/actor-0.log")"

# Imitation: the discriminator first (on a folder without a run yet), then the actors, then the
# learner.
expect_ok demos --env grid-f --moves 4-way --size 7 --episodes 40 --out "$tmp/demos.tfrecord" --quiet
imit="$tmp/imit"
imitation=("${small[@]}" --demos "$tmp/demos.tfrecord" --method csd --disc-batch 8)
start disc discriminator --out "$imit" "${imitation[@]}"
disc=$started
sleep 1
start a0 actor --out "$imit" --id 0 "${imitation[@]}"
a0=$started
start a1 actor --out "$imit" --id 1 "${imitation[@]}"
a1=$started
start ilearner learner --out "$imit" "${imitation[@]}" --steps 3000 --checkpoint-every 5 --quiet
learner=$started
# A second discriminator on the same folder is refused: one writer of its checkpoints.
sleep 1
expect_fail "discriminator.lock" discriminator --out "$imit" "${imitation[@]}"
expect_fail "in use by another rilo run" learner --out "$imit" "${imitation[@]}" --force --quiet
finishes "$learner" 180
[ "$code" -eq 0 ] && ok || bad "imitation learner exited $code: $(cat "$tmp/ilearner.log")"
kill -TERM "$disc" "$a0" "$a1"
finishes "$disc" 30
[ "$code" -eq 130 ] && ok || bad "discriminator after SIGTERM exited $code: $(cat "$tmp/disc.log")"
grep -q "[1-9][0-9]* scored" "$tmp/disc.log" && ok || bad "discriminator scored nothing: $(cat "$tmp/disc.log")"
ls "$imit/checkpoints" | grep -q "^disc-" && ok || bad "no discriminator checkpoint"
head -1 "$imit/metrics.csv" | grep -q "tau_rate,imitation_return,d_loss" && ok \
  || bad "imitation metrics columns: $(head -1 "$imit/metrics.csv")"
# The discriminator process keeps its own rows, one per D update.
head -1 "$imit/discriminator/metrics.csv" | grep -q "^step,d_loss,d_expert_accuracy" && ok \
  || bad "no discriminator metrics: $(head -2 "$imit/discriminator/metrics.csv" 2>&1)"
[ "$(wc -l <"$imit/discriminator/metrics.csv")" -gt 2 ] && ok || bad "discriminator metrics rows"
finishes "$a0" 30
finishes "$a1" 30

# A role whose peer never comes gives up at the deadline with exit code 3, naming it.
printf 'deployment { peer_timeout_s: 2 }\n' >"$tmp/short.pbtxt"
start lonely actor --out "$tmp/lonely" --id 4 --config "$tmp/short.pbtxt" "${small[@]}"
finishes "$started" 30
[ "$code" -eq 3 ] && ok || bad "a lonely actor exited $code: $(cat "$tmp/lonely.log")"
grep -q "gave up waiting for the learner's weights at ipc://$tmp/lonely/sockets/weights" \
  "$tmp/lonely.log" && ok || bad "lonely actor message: $(cat "$tmp/lonely.log")"
start lonely_learner learner --out "$tmp/lonely-learner" --config "$tmp/short.pbtxt" "${small[@]}" --quiet
finishes "$started" 30
[ "$code" -eq 3 ] && ok || bad "a lonely learner exited $code: $(cat "$tmp/lonely_learner.log")"
ls "$tmp/lonely-learner/checkpoints" | grep -q "^ckpt-" && ok || bad "the lonely learner saved no checkpoint"

# rilo status: each role's heartbeat. Live while it runs, UNRESPONSIVE within 5 s of a
# SIGSTOP, KILLED after a SIGKILL, exited after a clean stop.
run="$tmp/watched"
start learner learner --out "$run" "${small[@]}" --steps 100000000 --quiet
learner=$started
start actor0 actor --out "$run" --id 0 "${small[@]}"
actor=$started
sleep 3
out=$("$rilo" status "$run" 2>&1)
grep -q "^learner  *live  *$learner .*received [1-9]" <<<"$out" && ok || bad "learner not live: $out"
grep -q "^actor 0  *live  *$actor .*incarnation .*episodes_sent [1-9]" <<<"$out" && ok ||
  bad "actor not live: $out"
# The actor's lag: the learner's version less its own, both as the status files say.
learner_v=$(grep "^learner " <<<"$out" | awk '{print $7}')
actor_line=$(grep "^actor 0 " <<<"$out")
actor_v=$(awk '{print $8}' <<<"$actor_line")
actor_lag=$(awk '{print $9}' <<<"$actor_line")
[ "$actor_lag" = "$((learner_v - actor_v))" ] && ok || bad "actor lag $actor_lag, versions $learner_v and $actor_v: $out"
# --endpoint: the same job as the learner's weights stream shows it, without the folder.
out=$("$rilo" status --endpoint "ipc://$run/sockets/weights" 2>&1)
grep -q "^learner at ipc://$run/sockets/weights: version [1-9]" <<<"$out" && ok ||
  bad "status --endpoint: $out"
grep -q "^  actor 0  *incarnation [0-9a-f]*  [1-9][0-9]* episodes received" <<<"$out" && ok ||
  bad "status --endpoint lacks actor 0: $out"
expect_fail "no weights from the learner at ipc://$tmp/none/weights within 1.0 s" \
  status --endpoint "ipc://$tmp/none/weights" --timeout 1
expect_fail "needs a run folder RUN or --endpoint" status
kill -STOP "$actor"
sleep 5
out=$("$rilo" status "$run" 2>&1)
grep -q "^actor 0  *UNRESPONSIVE" <<<"$out" && ok || bad "stopped actor not unresponsive: $out"
kill -KILL "$actor"
kill -CONT "$actor" 2>/dev/null
sleep 0.5
out=$("$rilo" status "$run" 2>&1)
grep -q "^actor 0  *KILLED" <<<"$out" && ok || bad "killed actor not KILLED: $out"
kill -TERM "$learner"
finishes "$learner" 60
out=$("$rilo" status "$run" 2>&1)
grep -q "^learner  *exited" <<<"$out" && ok || bad "stopped learner not exited: $out"
expect_fail "has no status/ folder" status "$tmp"

# Bad deployments and flags are refused before anything starts.
printf 'deployment { weights: "inproc://w" }\n' >"$tmp/inproc.pbtxt"
expect_fail "deployment.weights" learner --out "$tmp/never" --config "$tmp/inproc.pbtxt" --quiet
[ -e "$tmp/never" ] && bad "a refused learner left $tmp/never" || ok
printf 'deployment { trajectories: "tcp://127.0.0.1" }\n' >"$tmp/noport.pbtxt"
expect_fail "tcp://HOST:PORT" actor --out "$tmp/never" --id 0 --config "$tmp/noport.pbtxt"
expect_fail "--id" actor --out "$tmp/never"
expect_fail "--out" learner --quiet
expect_fail "no demos" discriminator --out "$tmp/never"
for cmd in learner discriminator actor; do
  "$rilo" $cmd --help | grep -q "peer_timeout_s" && ok || bad "rilo $cmd --help"
done

finish
