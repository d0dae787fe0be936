#!/usr/bin/env bash
# A job secured with CURVE over tcp loopback (deployment.curve_keys, rilo keys): a learner and
# an actor with the job's keys train to the budget; an actor whose key is not on the allowlist
# gets nothing in (no weights) and nothing out (the learner receives nothing from it), is
# refused in the learner's log, and gives up with exit code 3; missing key files are refused
# before anything starts; a replay with the job's replay key is confirmed. Deadlines on every wait.
# usage: secured_job_test.sh RILO_BINARY
set -u
rilo=$1
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=tests/testing/scratch.sh
. "$here/testing/scratch.sh"
# shellcheck source=tests/testing/cli_helpers.sh
. "$here/testing/cli_helpers.sh"

# config KEYS PORT [PEER_TIMEOUT_S]: a small job over tcp loopback at PORT and PORT+1,
# secured with KEYS; its roles give up on a silent peer after PEER_TIMEOUT_S (default 6).
config() {
  cat <<CONFIG
env: "grid-f" moves: "king" size: 7 channels: 4 hidden: 16 batch_episodes: 8 envs_per_actor: 8
deployment {
  trajectories: "tcp://127.0.0.1:$2"
  weights: "tcp://127.0.0.1:$(($2 + 1))"
  curve_keys: "$1"
  peer_timeout_s: ${3:-6}
}
CONFIG
}
port=$((20000 + RANDOM % 20000))

expect_ok keys "$tmp/keys"
for f in server.key server.pub clients/actor.key allowed/actor.pub allowed/replay.pub; do
  [ -f "$tmp/keys/$f" ] && ok || bad "rilo keys made no $f"
done
[ "$(stat -c %a "$tmp/keys/server.key")" = 600 ] && ok || bad "server.key is readable by others"
expect_fail "holds a server pair already" keys "$tmp/keys"
expect_fail "exists; a key is never replaced" keys "$tmp/keys" --client actor

# A secured job to its budget; a replay of what it recorded into a second secured job.
config "$tmp/keys" "$port" >"$tmp/job.pbtxt"
"$rilo" learner --config "$tmp/job.pbtxt" --out "$tmp/job" --steps 2000 --record learner_trajectories \
  --quiet >"$tmp/learner.log" 2>&1 &
learner=$!
pids+=("$learner")
"$rilo" actor --config "$tmp/job.pbtxt" --out "$tmp/job" --id 0 >"$tmp/actor.log" 2>&1 &
actor=$!
pids+=("$actor")
finishes "$learner" 120
[ "$code" -eq 0 ] && ok || bad "secured learner exited $code: $(cat "$tmp/learner.log")"
grep -q "CURVE: serving with" "$tmp/learner.log" && ok || bad "not secured: $(cat "$tmp/learner.log")"
grep -q "^messages: [1-9][0-9]* received, 0 malformed" "$tmp/learner.log" && ok ||
  bad "secured learner received nothing: $(cat "$tmp/learner.log")"
finishes "$actor" 30

# A stranger: the job's server.pub, but a client key from another folder.
"$rilo" keys "$tmp/other" >/dev/null || bad "second key folder"
mkdir -p "$tmp/stranger/clients"
cp "$tmp/keys/server.pub" "$tmp/stranger/"
cp "$tmp/other/clients/actor.key" "$tmp/stranger/clients/"
config "$tmp/stranger" "$port" >"$tmp/stranger.pbtxt"
"$rilo" learner --config "$tmp/job.pbtxt" --out "$tmp/guarded" --steps 2000 --quiet \
  >"$tmp/guarded.log" 2>&1 &
learner=$!
pids+=("$learner")
"$rilo" actor --config "$tmp/stranger.pbtxt" --out "$tmp/guarded" --id 0 >"$tmp/stranger.log" 2>&1 &
stranger=$!
pids+=("$stranger")
finishes "$stranger" 60
[ "$code" -eq 3 ] && ok || bad "stranger actor exited $code: $(cat "$tmp/stranger.log")"
grep -q "gave up waiting for the learner's weights" "$tmp/stranger.log" && ok ||
  bad "stranger got weights: $(cat "$tmp/stranger.log")"
finishes "$learner" 60
[ "$code" -eq 3 ] && ok || bad "guarded learner exited $code: $(cat "$tmp/guarded.log")"
grep -q "refused a client: from 127.0.0.1, mechanism CURVE, public key .* is not allowed" \
  "$tmp/guarded.log" && ok || bad "no refusal logged: $(cat "$tmp/guarded.log")"
# Its last status: nothing received from the stranger.
out=$("$rilo" status "$tmp/guarded" 2>&1)
grep -q "^learner  *exited .*received 0, " <<<"$out" && ok || bad "the stranger's episodes arrived: $out"
grep -q "^learner .*curve_refused [1-9]" <<<"$out" && ok || bad "no refusal counted: $out"

# Missing keys are a config error, before any folder is made.
config "$tmp/no-such-keys" "$port" >"$tmp/nokeys.pbtxt"
expect_fail "no-such-keys/server.key" learner --config "$tmp/nokeys.pbtxt" --out "$tmp/nokeys"
[ ! -e "$tmp/nokeys" ] && ok || bad "a refused learner made its folder"
expect_fail "no-such-keys/clients/actor.key" actor --config "$tmp/nokeys.pbtxt" --out "$tmp/nokeys" --id 0

# Replay into a secured job with the job's replay key (from the run's config). Its learner
# waits 60 s for the replay's first episode: a slow start (sanitizers) is no lost peer.
config "$tmp/keys" "$port" 60 >"$tmp/replayed.pbtxt"
"$rilo" learner --config "$tmp/replayed.pbtxt" --out "$tmp/replayed" --steps 100000 --quiet \
  >"$tmp/replayed.log" 2>&1 &
learner=$!
pids+=("$learner")
for _ in $(seq 100); do [ -f "$tmp/replayed/config.pbtxt" ] && break; sleep 0.1; done
out=$(timeout 120 "$rilo" replay "$tmp/job/records/learner_trajectories-000000.tfrecord" \
  --to "$tmp/replayed" --quiet 2>&1)
code=$?
[ "$code" -eq 0 ] && ok || bad "secured replay exited $code: $out; the learner: $(cat "$tmp/replayed.log")"
grep -q "^replay: \([0-9]*\) sent .* \1 confirmed by the learner" <<<"$out" && ok ||
  bad "secured replay not confirmed: $out"
# rilo status --endpoint on a secured job: with the job's keys it sees the learner (and the
# replayer's incarnation); without them, nothing.
weights="tcp://127.0.0.1:$((port + 1))"
out=$("$rilo" status --endpoint "$weights" --curve-keys "$tmp/keys" 2>&1)
grep -q "^learner at $weights: version" <<<"$out" && grep -q "^  actor 1000001 " <<<"$out" && ok ||
  bad "secured status --endpoint: $out"
"$rilo" status --endpoint "$weights" --timeout 2 >"$tmp/status-plain.log" 2>&1
code=$?
[ "$code" -eq 3 ] && ok || bad "status without the keys exited $code: $(cat "$tmp/status-plain.log")"
kill -INT "$learner"
finishes "$learner" 60

finish
