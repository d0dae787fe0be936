#!/usr/bin/env bash
# Recording and replay of trajectory streams: a run records what its roles receive
# (--record) to RUN/records, whole and readable, with new files on resume; `rilo replay`
# streams a recording into a job of role processes (learner and discriminator, no actors)
# and the learner confirms every trajectory; a damaged recording replays its whole records
# and says what it skipped; Ctrl-C stops a looping replay with its count; bad arguments and a
# missing receiver are refused with the exit codes of rilo --help. Every wait has a deadline.
# usage: replay_test.sh RILO_BINARY
set -u
rilo=$1
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=tests/testing/scratch.sh
. "$here/testing/scratch.sh"
# shellcheck source=tests/testing/cli_helpers.sh
. "$here/testing/cli_helpers.sh"

# shellcheck source=tests/testing/small_job.sh
. "$here/testing/small_job.sh"
small_demos "$tmp/demos.tfrecord" 200 || bad "demos"

# stat_field LOG FIELD: a line of `rilo log stat`.
stat_line() { "$rilo" log stat "$1" 2>&1 | grep "^$2:"; }

# 1. An embedded imitation run records both streams; each file is a clean log whose count is
# what the learner received.
run="$tmp/recorded"
out=$("$rilo" train --out "$run" "${small[@]}" --demos "$tmp/demos.tfrecord" --steps 3000 \
  --record learner_trajectories,scored_trajectories --quiet 2>&1) || bad "recording run: $out"
received=$(grep -o '^messages: [0-9]*' <<<"$out" | grep -o '[0-9]*$')
for stream in learner_trajectories scored_trajectories; do
  log="$run/records/$stream-000000.tfrecord"
  if [ -f "$log" ]; then ok; else bad "no $log: $(ls -R "$run")"; continue; fi
  stat_line "$log" damage | grep -q "none" && ok || bad "$stream damaged: $("$rilo" log stat "$log" 2>&1)"
done
scored=$(stat_line "$run/records/scored_trajectories-000000.tfrecord" records |
  grep -o '+ [0-9]* trajectories' | grep -o '[0-9]*')
[ "$scored" = "$received" ] && ok || bad "recorded $scored scored trajectories, the learner received $received"
# A resume begins new files; the old ones stay as they were.
before=$(md5sum <"$run/records/learner_trajectories-000000.tfrecord")
expect_ok train --resume "$run" --steps 4500 --quiet
[ -f "$run/records/learner_trajectories-000001.tfrecord" ] && ok || bad "no new file on resume: $(ls "$run/records")"
[ "$(md5sum <"$run/records/learner_trajectories-000000.tfrecord")" = "$before" ] && ok ||
  bad "resume changed a recorded file"
expect_fail "scored_trajectories only when the run imitates" train --out "$tmp/x" "${small[@]}" \
  --record scored_trajectories
expect_fail "--record: bogus not in" train --out "$tmp/x" "${small[@]}" --record bogus

# 2. Replay into a job of processes with a discriminator of another method and no actors.
job="$tmp/job"
"$rilo" learner --out "$job" "${small[@]}" --demos "$tmp/demos.tfrecord" --method ssd \
  --steps 100000 --quiet >"$tmp/learner.log" 2>&1 &
learner=$!
pids+=("$learner")
for _ in $(seq 100); do [ -f "$job/config.pbtxt" ] && break; sleep 0.1; done
"$rilo" discriminator --config "$job/config.pbtxt" --out "$job" >"$tmp/disc.log" 2>&1 &
disc=$!
pids+=("$disc")
recorded="$run/records/learner_trajectories-000000.tfrecord"
count=$(stat_line "$recorded" records | grep -o '+ [0-9]* trajectories' | grep -o '[0-9]*')
out=$(timeout 120 "$rilo" replay "$recorded" --to "$job" --quiet 2>&1)
code=$?
[ "$code" -eq 0 ] && ok || bad "replay exited $code: $out"
grep -q "^replay: $count sent .* $count confirmed by the learner" <<<"$out" && ok ||
  bad "not all $count confirmed: $out"

# 3. A damaged copy: a flipped byte inside and a torn tail. It replays exactly the records a
# tolerant read returns, and says what it skipped.
damaged="$tmp/damaged.tfrecord"
cp "$recorded" "$damaged"
size=$(stat -c %s "$damaged")
flip_byte "$damaged" $((size / 2))
truncate -s $((size - 7)) "$damaged"
whole=$("$rilo" log cat "$damaged" --json 2>/dev/null | grep -c '"trajectory"')
out=$(timeout 120 "$rilo" replay "$damaged" --to "$job" --quiet 2>&1)
code=$?
[ "$code" -eq 0 ] && ok || bad "damaged replay exited $code: $out"
grep -q "^replay: $whole sent .* $whole confirmed" <<<"$out" && ok || bad "not $whole whole records: $out"
grep -q "; damage: .*torn tail" <<<"$out" && ok || bad "damage not said: $out"
[ "$whole" -lt "$count" ] && [ "$whole" -gt 0 ] && ok || bad "$whole of $count records survived"

# 4. Ctrl-C stops a looping replay: exit 130 with its count.
# The signal goes once it has sent (a progress line, every 2 s): a slow start (sanitizers) must
# not meet the signal before the handler.
timeout 120 "$rilo" replay "$recorded" --to "$job" --loop --rate 500 >"$tmp/loop.log" 2>&1 &
loop=$!
pids+=("$loop")
for _ in $(seq 1 600); do
  grep -q "^replay: [1-9][0-9]* sent" "$tmp/loop.log" && break
  sleep 0.1
done
kill -INT "$loop"
finishes "$loop" 30
[ "$code" -eq 130 ] && ok || bad "looping replay after SIGINT exited $code: $(cat "$tmp/loop.log")"
# The final count (after the log's own line), not only a progress line.
grep -A1 "^$recorded: [0-9]* trajectories" "$tmp/loop.log" | grep -q "^replay: [1-9][0-9]* sent" &&
  ok || bad "no final count: $(cat "$tmp/loop.log")"
grep -q "replay stopped by a signal" "$tmp/loop.log" && ok || bad "no stop said: $(cat "$tmp/loop.log")"

kill -INT "$learner" "$disc"
finishes "$learner" 60
[ "$code" -eq 130 ] && ok || bad "learner after SIGINT exited $code: $(cat "$tmp/learner.log")"
grep -q "0 malformed, 0 rejected" "$tmp/learner.log" && ok || bad "learner dropped: $(cat "$tmp/learner.log")"
finishes "$disc" 60

# 5. Refusals: the exit codes of rilo --help.
expect_fail "--to = \"tcp://nowhere\" needs a host and a port" replay "$recorded" --to tcp://nowhere
expect_fail "is no run folder that exists" replay "$recorded" --to "$tmp/no-such-run"
expect_fail "File does not exist" replay "$tmp/missing.tfrecord" --to "$job"
expect_ok train --out "$tmp/rl" "${small[@]}" --steps 300 --quiet
expect_fail "does not imitate" replay "$recorded" --to "$tmp/rl" --receiver discriminator
expect_fail "chooses among a run folder's endpoints" replay "$recorded" --to "ipc://$tmp/x" \
  --receiver learner
echo "not a log" >"$tmp/foreign.txt"
expect_fail "foreign.txt" replay "$tmp/foreign.txt" --to "$job"
"$rilo" replay "$recorded" --to "ipc://$tmp/nobody" --peer-timeout 1 >"$tmp/nobody.log" 2>&1
code=$?
[ "$code" -eq 3 ] && ok || bad "replay to nobody exited $code: $(cat "$tmp/nobody.log")"
grep -q "nobody took a trajectory" "$tmp/nobody.log" && ok || bad "no reason: $(cat "$tmp/nobody.log")"

finish
