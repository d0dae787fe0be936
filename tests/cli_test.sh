#!/usr/bin/env bash
# End-to-end checks of the `rilo` command's log, env and reward tools: the documented commands
# work, bad arguments get a clear message and a non-zero exit, damaged logs are reported, and
# an independent reader (tests/independent_reader.py) agrees with `rilo log stat` on a log
# `rilo demos` wrote. Training, evaluation and resume: train_cli_test.sh.
# usage: cli_test.sh RILO_BINARY PROTO_DIR SYSTEM_PYTHON
set -u
rilo=$1
proto_dir=$2
python=$3
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=tests/testing/scratch.sh
. "$here/testing/scratch.sh"
# shellcheck source=tests/testing/cli_helpers.sh
. "$here/testing/cli_helpers.sh"

# Help everywhere.
for cmd in "" "env" "env show" "demos" "log" "log stat" "log cat" "log repair" "train" "eval" "reward"; do
  # shellcheck disable=SC2086
  if "$rilo" $cmd --help | grep -q "Usage"; then ok; else bad "rilo $cmd --help"; fi
done

# Bad arguments.
expect_fail "bishop" demos --moves bishop --out "$tmp/x.tfrecord"
expect_fail "grid-x" demos --env grid-x --out "$tmp/x.tfrecord"
expect_fail "--out" demos --episodes 3
expect_fail "--episodes" demos --episodes 0 --out "$tmp/x.tfrecord"
expect_fail "size = 40" demos --size 40 --out "$tmp/x.tfrecord"
expect_fail "size = 12" env show --env grid-p --size 12
expect_fail "nonexistent" log stat "$tmp/nonexistent.tfrecord"
expect_fail "unknown" frobnicate
expect_fail "log level 'loud' is unknown; accepted: trace, debug" --log-level loud env show
expect_ok --log-level warn env show --size 7
# The convolution choice from the environment (model/conv3x3.h): a bad value stops the process.
out=$(RILO_CONV3X3=fastest "$rilo" env show 2>&1); status=$?
if [[ $status == 2 && $out == *"RILO_CONV3X3=fastest is not one of default, libtorch, kernel"* ]]; then
  ok
else
  bad "RILO_CONV3X3=fastest: status $status, output: $out"
fi
if RILO_CONV3X3=libtorch "$rilo" env show --size 7 >/dev/null; then ok; else bad "RILO_CONV3X3=libtorch"; fi
printf 'hello world, not a log at all' >"$tmp/text.tfrecord"
expect_fail "no readable log header" log stat "$tmp/text.tfrecord"
if "$rilo" >/dev/null 2>&1; then bad "rilo without a command exited 0"; else ok; fi

# The documented flow.
log="$tmp/demos.tfrecord"
expect_ok demos --env grid-f --moves 4-way --expert planner --episodes 500 --seed 1 --out "$log" --quiet
expect_fail "--force" demos --episodes 5 --out "$log" --quiet
expect_fail "$tmp is a folder" demos --episodes 5 --out "$tmp" --quiet
expect_ok demos --episodes 5 --out "$log" --quiet --force
expect_ok demos --env grid-f --moves 4-way --expert planner --episodes 500 --seed 1 --out "$log" --quiet --force
stat=$("$rilo" log stat "$log")
grep -q "1 header + 500 trajectories" <<<"$stat" && ok || bad "log stat count: $stat"
grep -q "damage:      none" <<<"$stat" && ok || bad "log stat damage: $stat"
grep -q "complete:    yes (500 of 500 requested" <<<"$stat" && ok || bad "log stat completeness: $stat"
# Ctrl-C on demos: exit 130, a whole log that says it is partial.
"$rilo" demos --episodes 100000000 --out "$tmp/partial.tfrecord" --quiet >"$tmp/partial.out" 2>&1 &
pid=$!
pids+=("$pid")
for _ in $(seq 1 200); do [ -s "$tmp/partial.tfrecord" ] && break; sleep 0.1; done
kill -INT "$pid"
wait "$pid"
code=$?
[ "$code" -eq 130 ] && ok || bad "demos after SIGINT exited $code: $(cat "$tmp/partial.out")"
grep -q "is whole but partial" "$tmp/partial.out" && ok || bad "demos SIGINT message: $(cat "$tmp/partial.out")"
pstat=$("$rilo" log stat --strict "$tmp/partial.tfrecord" 2>&1) && ok || bad "partial log is damaged: $pstat"
grep -q "complete:    no, partial" <<<"$pstat" && ok || bad "partial log not reported: $pstat"
lines=$("$rilo" log cat "$log" --json | wc -l)
[ "$lines" -eq 501 ] && ok || bad "log cat --json printed $lines lines, expected 501"
if "$rilo" log cat "$log" --json | "$python" -c '
import json, sys
n = 0
for line in sys.stdin:
    json.loads(line); n += 1
assert n == 501
'; then ok; else bad "log cat --json is not one JSON object per line"; fi

# An independent reader agrees with log stat.
if indep=$("$python" "$here/independent_reader.py" "$proto_dir" "$log" 2>&1); then
  ok
  want_success=$(awk '/^success:/ {print $2}' <<<"$stat")
  got_success=$(awk '/^success / {print $2}' <<<"$indep")
  [ "$want_success" = "$got_success" ] && ok || bad "success: rilo $want_success, independent $got_success"
  want_len=$(awk '/^mean length:/ {print $3}' <<<"$stat")
  got_len=$(awk '/^mean_length / {print $2}' <<<"$indep")
  [ "$want_len" = "$got_len" ] && ok || bad "mean length: rilo $want_len, independent $got_len"
  grep -q "^trajectories 500$" <<<"$indep" && ok || bad "independent count: $indep"
else
  bad "independent reader failed: $indep"
fi

# A torn tail is reported (tolerant by default) and fails --strict.
size=$(stat -c %s "$log")
head -c $((size - 5)) "$log" >"$tmp/torn.tfrecord"
torn=$("$rilo" log stat "$tmp/torn.tfrecord" 2>&1) && ok || bad "tolerant stat of a torn log failed"
grep -q "499 trajectories" <<<"$torn" && ok || bad "torn log count: $torn"
grep -q "torn tail" <<<"$torn" && ok || bad "torn tail not reported: $torn"
expect_fail "torn tail" log stat --strict "$tmp/torn.tfrecord"

# A flipped bit in the middle is reported and the record is not printed.
cp "$log" "$tmp/flip.tfrecord"
printf '\x55' | dd of="$tmp/flip.tfrecord" bs=1 seek=$((size / 2)) conv=notrunc status=none
flip=$("$rilo" log stat "$tmp/flip.tfrecord" 2>&1)
grep -q "499 trajectories" <<<"$flip" && ok || bad "bit-flipped log count: $flip"
expect_fail "checksum" log cat --strict "$tmp/flip.tfrecord"
# log repair salvages the whole records into a clean log.
repair=$("$rilo" log repair "$tmp/flip.tfrecord" "$tmp/repaired.tfrecord" 2>&1) && ok || bad "log repair: $repair"
grep -q "header + 499 trajectories" <<<"$repair" && ok || bad "log repair count: $repair"
"$rilo" log stat --strict "$tmp/repaired.tfrecord" | grep -q "1 header + 499 trajectories" && ok \
  || bad "repaired log is not clean"
expect_fail "overwrite" log repair "$tmp/flip.tfrecord" "$tmp/repaired.tfrecord"
expect_fail "no readable log header" log stat /dev/zero

# env show, text and PNG.
show=$("$rilo" env show --env grid-f --moves knight --seed 7 --png "$tmp/map.png")
grep -q "knight moves, 13x13" <<<"$show" && ok || bad "env show: $show"
[ "$(grep -c '^#' <<<"$show")" -eq 13 ] && ok || bad "env show did not print 13 map rows"
[ "$(head -c 8 "$tmp/map.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] && ok \
  || bad "env show --png wrote no PNG"
expect_ok env show --env grid-p --moves 16-way --seed 3
# doom-myway: the sparse spawn, and its view beside the map (672x294: the 160x120 frame
# doubled and the level at a third, with margins).
show=$("$rilo" env show --env doom-myway --seed 2 --png "$tmp/doom.png")
grep -q "doom-myway, sparse spawn, seed 2" <<<"$show" && grep -q "player at (240.0, -176.0)" <<<"$show" &&
  grep -q "limit 525 actions of 4 tics" <<<"$show" && ok || bad "env show doom-myway: $show"
[ "$(head -c 24 "$tmp/doom.png" | od -An -tx1 -j16 | tr -d ' \n')" = "000002a000000126" ] && ok ||
  bad "env show doom-myway --png: not a 672x294 PNG"
expect_ok env show --env doom-myway --spawn dense --seed 5 --width 64 --height 48 --png "$tmp/doom2.png"
# The geodesic agent's episode from the sparse spawn, drawn as a strip.
show=$("$rilo" env show --env doom-myway --actions multi --episode-png "$tmp/episode.png")
grep -q "geodesic agent (multi actions): goal after" <<<"$show" && [ -s "$tmp/episode.png" ] && ok ||
  bad "env show --episode-png: $show"
expect_fail "left" env show --env doom-myway --actions left
expect_fail "far" env show --env doom-myway --spawn far
expect_fail "--width" env show --env doom-myway --width 4
# doom-myway demos: the geodesic agent from the sparse spawn, read back by log stat and cat.
show=$("$rilo" demos --env doom-myway --episodes 4 --quiet --out "$tmp/doom.tfrecord")
grep -q "4 doom-myway single demos by the geodesic expert" <<<"$show" &&
  grep -q "success rate 1.0000" <<<"$show" && ok || bad "demos --env doom-myway: $show"
stat=$("$rilo" log stat "$tmp/doom.tfrecord")
grep -q "env:         doom-myway, sparse spawn, 525 actions allowed" <<<"$stat" &&
  grep -q "outcomes:    goal 4, trap 0, timeout 0" <<<"$stat" && ok || bad "log stat doom: $stat"
"$rilo" log cat "$tmp/doom.tfrecord" --limit 1 | grep -q 'poses: ' && ok || bad "log cat doom: no poses"
expect_fail "--size set grid settings" demos --env doom-myway --size 9 --out "$tmp/x.tfrecord"
expect_fail "--spawn set doom-myway settings" demos --env grid-f --spawn dense --out "$tmp/x.tfrecord"
expect_fail "planner plays grids" demos --env doom-myway --expert planner --out "$tmp/x.tfrecord"
expect_fail "geodesic plays doom-myway" demos --expert geodesic --out "$tmp/x.tfrecord"
expect_fail "--actions set doom-myway settings" env show --env grid-f --actions multi

# The top level: help, version, the exit codes.
"$rilo" help | grep -q "train" && ok || bad "rilo help lists no commands"
"$rilo" --version | grep -q "^rilo [0-9]" && ok || bad "rilo --version"
"$rilo" --help | grep -q "130" && ok || bad "rilo --help documents no exit codes"
# One exit-code scheme: a damaged or foreign input file 1, a wrong command line 2.
"$rilo" log stat "$tmp/text.tfrecord" >/dev/null 2>&1
code=$?
[ "$code" -eq 1 ] && ok || bad "log stat of a foreign file exited $code, expected 1"
"$rilo" train --steps -1 --out "$tmp/never" >/dev/null 2>&1
code=$?
[ "$code" -eq 2 ] && ok || bad "a bad flag exited $code, expected 2"
"$rilo" train --env grid-f --size 7 --lr 5 --out "$tmp/never" >/dev/null 2>&1
code=$?
[ "$code" -eq 2 ] && ok || bad "a bad config value exited $code, expected 2"
"$rilo" train --help | grep -q "\[env_steps\]" && ok || bad "train --help names no config fields"
# rilo reward: ATD on hand-made D outputs. The mean of (0.9, 0.1, 0.2, 0.8) is 0.5, so the clamp
# raises 0.1 and 0.2 to 0.5: mu_1 = (0.1 + 0.5) / 2 = 0.3, mu_2 = (0.5 + 0.2) / 2 = 0.35, and
# fixed normalization gives r = -log mu - log 2.
atd=$("$rilo" reward --method atd --states 3 --d "0.9 0.1 0.2 0.8" 2>&1)
grep -Eq "^1 .* 0\.300000 +1\.203973 +0\.510826$" <<<"$atd" && \
  grep -Eq "^2 .* 0\.350000 +1\.049822 +0\.356675$" <<<"$atd" && ok || bad "rilo reward atd: $atd"
grep -q "step 3: #0 (s0, s3)" <<<"$("$rilo" reward --method rtgd --states 4)" && ok \
  || bad "rilo reward rtgd pairs"
expect_fail "need 2" reward --method csd --states 3 --d "0.5"
expect_fail "'2' is not a D output" reward --method csd --states 3 --d "0.5 2"

finish
