#!/usr/bin/env bash
# deploy/launch.sh as a user drives it: a job of processes reaches its budget, with a
# discriminator when it imitates, and with scorers (one killed comes back, counted); an actor
# killed with SIGKILL comes back as a new incarnation (counted) and the job still finishes; Ctrl-C stops every role with exit 130 and
# --resume continues; a second launch on the same folder and bad arguments are refused. Every
# wait has a deadline.
# usage: launch_test.sh RILO_BINARY
set -u
rilo=$1
here=$(cd "$(dirname "$0")" && pwd)
launch="$here/../deploy/launch.sh"
# shellcheck source=tests/testing/scratch.sh
. "$here/testing/scratch.sh"
# The roles the launcher started, should a check fail while they run.
extra_cleanup() { pkill -KILL -f "rilo .*--out $tmp/" 2>/dev/null; }
# shellcheck source=tests/testing/cli_helpers.sh
. "$here/testing/cli_helpers.sh"

# shellcheck source=tests/testing/small_job.sh
. "$here/testing/small_job.sh"
small_config "$tmp/small.pbtxt"

# A short job: budget reached, exit 0, where things are said.
"$launch" "$tmp/small.pbtxt" --out "$tmp/job" --actors 2 --rilo "$rilo" -- --steps 3000 >"$tmp/job.log" 2>&1 &
pid=$!
pids+=("$pid")
finishes "$pid" 120
[ "$code" -eq 0 ] && ok || bad "launch exited $code: $(cat "$tmp/job.log")"
grep -q "the learner reached its budget" "$tmp/job.log" && ok || bad "no budget line: $(cat "$tmp/job.log")"
grep -q "checkpoints: $tmp/job/checkpoints/" "$tmp/job.log" && ok || bad "no folder summary"
[ -s "$tmp/job/logs/actor-1.log" ] && ok || bad "no log of actor 1"
[ -s "$tmp/job/logs/launch.log" ] && ok || bad "no launch.log"
pgrep -f "rilo .*--out $tmp/job" >/dev/null && bad "roles still running after the job" || ok

# A job that imitates: the launcher starts the discriminator between actors and learner.
expect_ok demos --env grid-f --moves 4-way --size 7 --episodes 40 --out "$tmp/demos.tfrecord" --quiet
"$launch" "$tmp/small.pbtxt" --out "$tmp/imit" --rilo "$rilo" -- --steps 3000 --demos "$tmp/demos.tfrecord" \
  --method atd --self-explore --disc-batch 8 >"$tmp/imit.log" 2>&1 &
pid=$!
pids+=("$pid")
finishes "$pid" 180
[ "$code" -eq 0 ] && ok || bad "an imitating launch exited $code: $(cat "$tmp/imit.log")"
grep -q "discriminator pid" "$tmp/imit.log" && ok || bad "no discriminator started: $(cat "$tmp/imit.log")"
grep -q "[1-9][0-9]* scored" "$tmp/imit/logs/discriminator.out" && ok \
  || bad "the discriminator scored nothing: $(cat "$tmp/imit/logs/discriminator.out")"
compgen -G "$tmp/imit/checkpoints/disc-*" >/dev/null && ok || bad "no discriminator checkpoint"

# doom-myway as processes: the roles take its config from the run folder as any other.
expect_ok demos --env doom-myway --spawn dense --episodes 4 --out "$tmp/doom-demos.tfrecord" --quiet
printf 'env: "doom-myway"\nspawn: "dense"\nframe_size: 16\nenvs_per_actor: 4\nbatch_episodes: 4\ndiscriminator_batch: 4\n' \
  >"$tmp/doom.pbtxt"
"$launch" "$tmp/doom.pbtxt" --out "$tmp/doom" --actors 2 --rilo "$rilo" -- --steps 3000 \
  --demos "$tmp/doom-demos.tfrecord" >"$tmp/doom.log" 2>&1 &
pid=$!
pids+=("$pid")
finishes "$pid" 180
[ "$code" -eq 0 ] && ok || bad "a doom-myway launch exited $code: $(cat "$tmp/doom.log")"
grep -q "[1-9][0-9]* scored" "$tmp/doom/logs/discriminator.out" && ok \
  || bad "the doom-myway discriminator scored nothing: $(cat "$tmp/doom/logs/discriminator.out")"

# Scorers: the discriminator trains D while two scorer processes score with its weights; one
# killed with SIGKILL comes back (counted), and the job finishes.
"$launch" "$tmp/small.pbtxt" --out "$tmp/scorers" --actors 2 --rilo "$rilo" -- --steps 20000 \
  --demos "$tmp/demos.tfrecord" --scorers 2 --disc-train-episodes 4 >"$tmp/scorers.log" 2>&1 &
pid=$!
pids+=("$pid")
for _ in $(seq 1 300); do
  grep -qs "scoring with D's weights" "$tmp/scorers/logs/scorer-0.log" && break
  sleep 0.1
done
sleep 1
victim=$(pgrep -f "rilo scorer --out $tmp/scorers .*--id 0" | head -1)
[ -n "$victim" ] && ok || bad "no scorer 0 to kill: $(cat "$tmp/scorers.log")"
[ -n "$victim" ] && kill -KILL "$victim"
finishes "$pid" 300
[ "$code" -eq 0 ] && ok || bad "a launch with scorers exited $code: $(tail -5 "$tmp/scorers.log")"
grep -q "2 scorers started" "$tmp/scorers.log" && ok || bad "no scorers started: $(cat "$tmp/scorers.log")"
grep -q "scorer 0 died (exit 137); restart 1" "$tmp/scorers.log" && ok \
  || bad "the scorer's restart not counted: $(cat "$tmp/scorers.log")"
grep -q "scorer restarts: 1" "$tmp/scorers.log" && ok || bad "no scorer restart total: $(tail -4 "$tmp/scorers.log")"
grep -q "training D only" "$tmp/scorers/logs/discriminator.log" && ok || bad "the discriminator scored itself"
grep -q " 0 scored" "$tmp/scorers/logs/discriminator.out" && ok \
  || bad "the training discriminator scored: $(cat "$tmp/scorers/logs/discriminator.out")"
for j in 0 1; do
  grep -q "scorer $j: [0-9]* received, .* [1-9][0-9]* scored" "$tmp/scorers/logs/scorer-$j.out" && ok \
    || bad "scorer $j scored nothing: $(cat "$tmp/scorers/logs/scorer-$j.out")"
done
# Episodes through two scorers overtake each other; the learner takes them, not drops them.
grep -q " 0 duplicates, [1-9][0-9]* reordered" "$tmp/scorers.log" && ok \
  || bad "no reordered episodes taken: $(grep messages "$tmp/scorers.log")"
"$rilo" status "$tmp/scorers" >"$tmp/scorers-status.txt" 2>&1
grep -q "^scorer 1 " "$tmp/scorers-status.txt" && ok || bad "no scorer in status: $(cat "$tmp/scorers-status.txt")"
# Without demos there is nothing to score: refused before anything starts.
"$launch" "$tmp/small.pbtxt" --out "$tmp/noscore" --rilo "$rilo" -- --scorers 1 >"$tmp/noscore.log" 2>&1
[ $? -eq 2 ] && grep -q "discriminator_scorers" "$tmp/noscore.log" && ok \
  || bad "scorers without demos not refused: $(cat "$tmp/noscore.log")"

# A longer job: SIGKILL an actor twice; it is started again (counted) and the job finishes.
"$launch" "$tmp/small.pbtxt" --out "$tmp/kill" --actors 2 --rilo "$rilo" -- --steps 60000 >"$tmp/kill.log" 2>&1 &
pid=$!
pids+=("$pid")
for round in 1 2; do
  victim=""
  for _ in $(seq 1 100); do
    victim=$(pgrep -f "rilo actor --out $tmp/kill .*--id 0" | head -1)
    [ -n "$victim" ] && break
    sleep 0.1
  done
  [ -n "$victim" ] && ok || bad "no actor 0 to kill (round $round)"
  sleep 1
  [ -n "$victim" ] && kill -KILL "$victim"
  for _ in $(seq 1 100); do
    grep -q "actor 0 started again" "$tmp/kill/logs/launch.log" 2>/dev/null \
      && [ "$(grep -c "actor 0 started again" "$tmp/kill/logs/launch.log")" -ge "$round" ] && break
    sleep 0.1
  done
done
finishes "$pid" 300
[ "$code" -eq 0 ] && ok || bad "launch after actor kills exited $code: $(tail -5 "$tmp/kill.log")"
grep -q "actor 0 died (exit 137); restart 2" "$tmp/kill.log" && ok || bad "restarts not counted: $(cat "$tmp/kill.log")"
grep -q "actor restarts: 2" "$tmp/kill.log" && ok || bad "no restart total: $(tail -3 "$tmp/kill.log")"

# Ctrl-C: every role stops and saves (exit 130); a second launch on the folder meanwhile is
# refused; --resume then finishes the job. With job control the launcher gets a process group
# of its own, and SIGINT to the group is what a terminal's Ctrl-C sends (a background job of a
# script would ignore SIGINT instead).
set -m
"$launch" "$tmp/small.pbtxt" --out "$tmp/int" --actors 1 --rilo "$rilo" -- --steps 100000000 >"$tmp/int.log" 2>&1 &
pid=$!
set +m
pids+=("$pid")
for _ in $(seq 1 200); do grep -q "actors started" "$tmp/int.log" 2>/dev/null && break; sleep 0.1; done
"$launch" "$tmp/small.pbtxt" --out "$tmp/int" --actors 1 --rilo "$rilo" --force >"$tmp/second.log" 2>&1
second=$?
[ "$second" -ne 0 ] && grep -q "in use by another rilo run" "$tmp/second.log" && ok \
  || bad "a second launch on a running folder: exit $second, $(cat "$tmp/second.log")"
sleep 2
kill -INT -- "-$pid"
finishes "$pid" 60
[ "$code" -eq 130 ] && ok || bad "launch after SIGINT exited $code: $(tail -5 "$tmp/int.log")"
grep -q "continue with: deploy/launch.sh --resume $tmp/int" "$tmp/int.log" && ok || bad "no resume hint"
pgrep -f "rilo .*--out $tmp/int" >/dev/null && bad "roles still running after SIGINT" || ok
steps=$(tail -1 "$tmp/int/metrics.csv" | cut -d, -f2)
"$launch" --resume "$tmp/int" --actors 1 --rilo "$rilo" -- --steps $((steps + 2000)) >"$tmp/resume.log" 2>&1 &
pid=$!
pids+=("$pid")
finishes "$pid" 120
[ "$code" -eq 0 ] && ok || bad "launch --resume exited $code: $(tail -5 "$tmp/resume.log")"
grep -q "resuming from" "$tmp/int/logs/learner.out" && ok || bad "the learner did not resume"

# Actors that join a job from elsewhere (as on a cluster's other nodes): the learner's
# launcher runs no actors, a second one adds two with ids of their own; when the learner has
# reached its budget, the joined actors lose it (peer_timeout_s) and their launcher exits 3.
# The same timeout bounds the learner's wait for the joined actors' first episodes, which
# under ASan on a loaded machine took more than 3 s: 10 s leaves room.
"$launch" "$tmp/small.pbtxt" --out "$tmp/joined" --actors 0 --rilo "$rilo" -- --steps 3000 \
  --peer-timeout 10 >"$tmp/joined.log" 2>&1 &
head_pid=$!
pids+=("$head_pid")
"$launch" --join "$tmp/joined" --actors 2 --first-id 5 --rilo "$rilo" >"$tmp/joiner.log" 2>&1 &
joiner=$!
pids+=("$joiner")
finishes "$head_pid" 120
[ "$code" -eq 0 ] && ok || bad "the learner's launcher exited $code: $(cat "$tmp/joined.log")"
finishes "$joiner" 60
[ "$code" -eq 3 ] && ok || bad "the joined actors' launcher exited $code: $(cat "$tmp/joiner.log")"
grep -q "every actor here lost the learner" "$tmp/joiner.log" && ok || bad "no end line: $(cat "$tmp/joiner.log")"
[ -s "$tmp/joined/logs/actor-5.log" ] && [ -s "$tmp/joined/logs/actor-6.log" ] && ok ||
  bad "no logs of actors 5 and 6: $(ls "$tmp/joined/logs")"
[ -e "$tmp/joined/logs/actor-0.log" ] && bad "the learner's launcher started an actor" || ok
grep -q "^[0-9]" "$tmp/joined/metrics.csv" && ok || bad "the joined job has no metrics"

# Bad arguments.
expect_launch_fail() { # NEEDLE ARGS...
  local needle=$1 out
  shift
  if out=$("$launch" --rilo "$rilo" "$@" 2>&1); then
    bad "launch.sh $* exited 0"
  elif grep -qF -- "$needle" <<<"$out"; then ok; else bad "launch.sh $*: lacks '$needle': $out"; fi
}
expect_launch_fail "--actors 65 is invalid; accepted: 0 to 64" "$tmp/small.pbtxt" --out "$tmp/x" --actors 65
expect_launch_fail "--first-id -1 is invalid" --join "$tmp/x" --first-id -1
expect_launch_fail "--join uses the run's own config" "$tmp/small.pbtxt" --join "$tmp/x"
expect_launch_fail "--join needs --actors 1 or more" --join "$tmp/x" --actors 0
expect_launch_fail "--join takes no config flags" --join "$tmp/x" -- --steps 5
expect_launch_fail "--resume and --join do not go together" --resume "$tmp/job" --join "$tmp/x"
expect_launch_fail "a CONFIG file is required" --out "$tmp/x"
expect_launch_fail "is not a file" "$tmp/missing.pbtxt" --out "$tmp/x"
expect_launch_fail "holds no run to resume" --resume "$tmp/x"
expect_launch_fail "unknown option --bogus" "$tmp/small.pbtxt" --out "$tmp/x" --bogus
expect_launch_fail "bishop" "$tmp/small.pbtxt" --out "$tmp/x" -- --moves bishop
[ -e "$tmp/x" ] && bad "a refused launch left $tmp/x" || ok
"$launch" --help | grep -q "deploy/launch.sh CONFIG --out RUN" && ok || bad "launch.sh --help"

finish
