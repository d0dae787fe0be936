#!/usr/bin/env bash
# End-to-end checks of the `rilo` command: the documented commands work, bad arguments get a
# clear message and a non-zero exit, damaged logs are reported, and an independent reader
# (tests/independent_reader.py) agrees with `rilo log stat` on a log `rilo demos` wrote.
# usage: cli_test.sh RILO_BINARY PROTO_DIR SYSTEM_PYTHON
set -u
rilo=$1
proto_dir=$2
python=$3
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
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

# train and eval, tiny: a run folder with metrics and a policy that eval can play.
run="$tmp/run"
small=(--env grid-f --moves king --size 7 --channels 4 --hidden 16 --batch 16 --envs 8)
expect_fail "--out" train "${small[@]}" --steps 500
"$rilo" train "${small[@]}" --print-config | grep -q "^hidden: 16$" && ok || bad "train --print-config"
printf 'channels: 4\nhidden: 16\nbogus_field: 3\n' >"$tmp/bad.pbtxt"
expect_fail "bogus_field" train --config "$tmp/bad.pbtxt" --out "$tmp/never"
printf 'env: "grid-f"\nsize: 7\nchannels: 4\nhidden: 12\n' >"$tmp/good.pbtxt"
"$rilo" train --config "$tmp/good.pbtxt" --hidden 16 --print-config | grep -q "^hidden: 16$" \
  && ok || bad "flags do not override the config file"
# A printed config read back over the defaults is the same config, zeros included (0: wait
# forever, no decay), as role processes read a run's config.pbtxt.
"$rilo" train "${small[@]}" --peer-timeout 0 --lr-decay-steps 0 --print-config >"$tmp/zeros.pbtxt"
grep -qx "  peer_timeout_s: 0" "$tmp/zeros.pbtxt" && grep -qx "learning_rate_decay_steps: 0" \
  "$tmp/zeros.pbtxt" && ok || bad "--print-config left out zeros: $(cat "$tmp/zeros.pbtxt")"
"$rilo" train --config "$tmp/zeros.pbtxt" --print-config | cmp -s - "$tmp/zeros.pbtxt" && ok ||
  bad "a printed config read back differs: $("$rilo" train --config "$tmp/zeros.pbtxt" --print-config | diff - "$tmp/zeros.pbtxt")"
# A section's fields have flags too (deployment.*), and its checks name the field.
"$rilo" train "${small[@]}" --weights-endpoint tcp://node1:5002 --bind-host '*' \
  --print-config | tr -d '\n ' | grep -q 'weights:"tcp://node1:5002".*bind_host:"\*"' \
  && ok || bad "deployment flags are not in the config"
expect_fail 'bind_host = "eth0:1"' learner "${small[@]}" --out "$tmp/never" --bind-host eth0:1
expect_fail "cannot bind tcp://nohost.invalid:5003" learner "${small[@]}" --out "$tmp/never-bound" \
  --trajectories-endpoint tcp://nohost.invalid:5003 --weights-endpoint tcp://nohost.invalid:5004
expect_fail "learning_rate = 5" train "${small[@]}" --lr 5 --out "$run"
expect_fail "learner_threads = 17" train "${small[@]}" --learner-threads 17 --out "$run"
expect_fail "fp16" train "${small[@]}" --precision fp16 --out "$run"
# grid-f start cells: the paper's by default, the old rule by name, anything else refused.
"$rilo" train "${small[@]}" --print-config | grep -q '^start_cells: "paper"$' && ok ||
  bad "train's default start cells are not the paper's"
expect_fail "left-triangle" train "${small[@]}" --start-cells left --out "$run"
expect_ok env show --start-cells left-triangle --size 9
# grid-p's wall rule likewise: the paper's by default, the old rule by name.
"$rilo" train "${small[@]}" --print-config | grep -q '^wall_rule: "paper"$' && ok ||
  bad "train's default wall rule is not the paper's"
expect_fail "over-walls" train "${small[@]}" --wall-rule none --out "$run"
expect_ok env show --env grid-p --moves knight --wall-rule over-walls --size 9
# Recipes: paper sets what the paper states; the file's values and the flags override it.
paper=$("$rilo" train "${small[@]}" --recipe paper --print-config)
for line in 'recipe: "paper"' 'learning_rate: 0.0001' 'learning_rate_end: 0.0001' \
  'input_encoding: "paper"' 'discriminator_learning_rate: 0.0001'; do
  grep -qx "$line" <<<"$paper" && ok || bad "--recipe paper lacks $line: $paper"
done
# No decay steps (a constant rate), D as wide as the policy (0).
for line in 'learning_rate_decay_steps: 0' 'discriminator_channels: 0'; do
  grep -qx "$line" <<<"$paper" && ok || bad "--recipe paper lacks $line: $paper"
done
"$rilo" train "${small[@]}" --print-config | grep -qx 'recipe: "rilo"' && ok || bad "default recipe"
"$rilo" train "${small[@]}" --recipe paper --lr 0.0003 --print-config |
  grep -qx 'learning_rate: 0.0003' && ok || bad "--lr does not override --recipe paper"
printf 'recipe: "paper"\nepsilon: 0.1\n' >"$tmp/paper.pbtxt"
from_file=$("$rilo" train --config "$tmp/paper.pbtxt" --print-config)
grep -qx 'learning_rate: 0.0001' <<<"$from_file" && grep -qx 'epsilon: 0.1' <<<"$from_file" &&
  ok || bad "a config file's recipe and its own values: $from_file"
"$rilo" train --config "$tmp/paper.pbtxt" --recipe rilo --print-config |
  grep -qx 'learning_rate: 0.0003' && ok || bad "--recipe does not override the file's recipe"
expect_fail "paper" train "${small[@]}" --recipe papr --out "$run"
printf 'recipe: "tuned"\n' >"$tmp/tuned.pbtxt"
expect_fail 'recipe = "tuned" is invalid; accepted: rilo, paper' train --config "$tmp/tuned.pbtxt" \
  --out "$run"
# "auto" trains wherever it runs: bf16 convolutions where the CPU has them, else fp32.
expect_ok train "${small[@]}" --precision auto --steps 1000 --out "$tmp/auto-precision" --quiet
expect_ok train "${small[@]}" --steps 3000 --out "$run"
[ -s "$run/policy.pb" ] && ok || bad "train wrote no policy.pb"
rows=$(($(wc -l <"$run/metrics.csv") - 1))
[ "$rows" -ge 3 ] && ok || bad "metrics.csv has $rows rows"
head -1 "$run/metrics.csv" | grep -q "^step,env_steps" && ok || bad "metrics.csv header"
# The learner's message counters per row: what arrived since the row before. Every episode
# learned from arrived, so the rows' sum of received covers the sum of episodes.
awk -F, 'NR == 1 {for (i = 1; i <= NF; i++) {if ($i == "msgs_received") r = i; if ($i == "episodes") e = i;
                                             if ($i == "msgs_malformed") m = i}; next}
         {received += $r; episodes += $e; malformed += $m}
         END {exit !(r > 0 && received >= episodes && episodes > 0 && malformed == 0)}' \
  "$run/metrics.csv" && ok || bad "msgs_received in metrics.csv: $(head -1 "$run/metrics.csv")"
expect_fail "--force" train "${small[@]}" --steps 500 --out "$run"
# The TensorBoard event file holds one event per metrics row, plus the version event.
events=$(ls "$run"/events.out.tfevents.* | head -1)
if tb=$("$python" "$here/independent_reader.py" --events "$proto_dir" "$events" 2>&1); then
  [ "$(awk '/^events/ {print $2}' <<<"$tb")" -eq $((rows + 1)) ] && ok || bad "events: $tb"
  grep -q "success" <<<"$tb" && grep -q "policy_lag" <<<"$tb" && ok || bad "event tags: $tb"
else
  bad "event file unreadable: $tb"
fi
# Resume continues the version count; a damaged newest checkpoint falls back to the one before.
last=$(tail -1 "$run/metrics.csv" | cut -d, -f1)
last_elapsed=$(tail -1 "$run/metrics.csv" | cut -d, -f3)
newest=$(ls "$run/checkpoints" | sort | tail -1)
printf 'garbage' >"$run/checkpoints/ckpt-9999999999.pt"
# A row past the newest checkpoint, as a run killed between checkpoints leaves behind.
tail -1 "$run/metrics.csv" | sed "s/^$last,/$((last + 1)),/" >>"$run/metrics.csv"
# A run from before start_cells existed has none in its config; it resumes on the rule it
# trained under (left-triangle) and keeps the field unset (written as "" from then on).
sed -i '/^start_cells/d; /^wall_rule/d; /^recipe/d' "$run/config.pbtxt"
resumed=$("$rilo" train --resume "$run" --steps 6000 --quiet 2>&1) && ok || bad "resume failed: $resumed"
grep -qx 'start_cells: ""' "$run/config.pbtxt" && ok || bad "resume set start_cells in an old run"
grep -qx 'wall_rule: ""' "$run/config.pbtxt" && ok || bad "resume set wall_rule in an old run"
grep -qx 'recipe: ""' "$run/config.pbtxt" && ok || bad "resume set a recipe in an old run"
grep -q "is damaged" <<<"$resumed" && ok || bad "damaged checkpoint not reported: $resumed"
grep -q "resuming from .*$newest" <<<"$resumed" && ok || bad "did not resume from $newest: $resumed"
first=$(awk -F, -v last="$last" 'NR > 1 && $1 == last + 1 {print $1; exit}' "$run/metrics.csv")
[ -n "$first" ] && ok || bad "no update $((last + 1)) after resuming at $last"
dups=$(cut -d, -f1 "$run/metrics.csv" | sort | uniq -d | wc -l)
[ "$dups" -eq 0 ] && ok || bad "metrics.csv repeats $dups steps after resuming"
# elapsed_s counts the training time of both runs.
awk -F, -v last="$last" -v e="$last_elapsed" 'NR > 1 && $1 == last + 1 {exit !($3 >= e)}' \
  "$run/metrics.csv" && ok || bad "elapsed_s restarted after resuming"
# TensorBoard shows no step twice after the resume (the killed run's extra row is trimmed).
tb_steps=""
for f in "$run"/events.out.tfevents.*; do
  tb_steps+=" $("$python" "$here/independent_reader.py" --events "$proto_dir" "$f" | awk '/^steps/ {$1 = ""; print}')"
done
tb_dups=$(tr ' ' '\n' <<<"$tb_steps" | grep -v '^$' | sort | uniq -d | wc -l)
[ "$tb_dups" -eq 0 ] && ok || bad "TensorBoard events repeat $tb_dups steps after resuming"
# A finished run resumed with its own budget trains nothing (a study's rerun only re-evaluates).
rows_before=$(wc -l <"$run/metrics.csv")
again=$("$rilo" train --resume "$run" --steps 6000 --quiet 2>&1) && ok || bad "resume of a finished run: $again"
grep -q "learned already; nothing to train" <<<"$again" && ok || bad "finished run not reported: $again"
[ "$(wc -l <"$run/metrics.csv")" -eq "$rows_before" ] && ok || bad "a finished run trained again"
# SIGINT stops cleanly with a final checkpoint and exit code 130; while it trains, the folder
# has one writer: a second train in it is refused with the first one's pid.
"$rilo" train "${small[@]}" --steps 100000000 --out "$tmp/sigint" --quiet >"$tmp/sigint.log" 2>&1 &
pid=$!
for _ in $(seq 1 300); do [ -s "$tmp/sigint/metrics.csv" ] && [ "$(wc -l <"$tmp/sigint/metrics.csv")" -gt 3 ] && break; sleep 0.1; done
expect_fail "in use by another rilo run (pid $pid)" train --resume "$tmp/sigint" --quiet
expect_fail "in use by another rilo run (pid $pid)" train "${small[@]}" --out "$tmp/sigint" --force --quiet
kill -INT "$pid"
wait "$pid"
code=$?
[ "$code" -eq 130 ] && ok || bad "train after SIGINT exited $code, expected 130: $(cat "$tmp/sigint.log")"
grep -q "^stopped after" "$tmp/sigint.log" && ok || bad "no clean stop: $(cat "$tmp/sigint.log")"
grep -q "rilo train --resume" "$tmp/sigint.log" && ok || bad "no resume hint after SIGINT"
ls "$tmp/sigint/checkpoints/" | grep -q "ckpt-" && ok || bad "no checkpoint after SIGINT"
# Flags that change what the run is are refused on resume, naming the fields, and the stored
# config stays as it was; the run still resumes afterwards.
cp "$tmp/sigint/config.pbtxt" "$tmp/config-before.pbtxt"
expect_fail "moves: the run has \"king\", asked \"knight\"" train --resume "$tmp/sigint" --moves knight --quiet
expect_fail "channels: the run has 4, asked 8" train --resume "$tmp/sigint" --channels 8 --quiet
expect_fail 'recipe: the run has "rilo", asked "paper"' train --resume "$tmp/sigint" --recipe paper \
  --quiet
cmp -s "$tmp/sigint/config.pbtxt" "$tmp/config-before.pbtxt" && ok || bad "a refused resume rewrote config.pbtxt"
sig_steps=$(tail -1 "$tmp/sigint/metrics.csv" | cut -d, -f2)
expect_ok train --resume "$tmp/sigint" --steps $((sig_steps + 500)) --checkpoint-every 3 --quiet
# A flipped byte in the newest checkpoint is found: the one before is used.
newest=$(ls "$tmp/sigint/checkpoints" | sort | tail -1)
ckpt="$tmp/sigint/checkpoints/$newest"
flip_byte "$ckpt" $(($(stat -c %s "$ckpt") / 2))
flipped=$("$rilo" train --resume "$tmp/sigint" --steps $((sig_steps + 900)) --quiet 2>&1) && ok \
  || bad "resume past a flipped checkpoint failed: $flipped"
grep -q "$newest is damaged (.*checksum" <<<"$flipped" && ok || bad "flipped checkpoint not reported: $flipped"
# A flipped byte in policy.pb is refused by eval, not played.
cp "$tmp/sigint/policy.pb" "$tmp/flipped-policy.pb"
flip_byte "$tmp/flipped-policy.pb" $(($(stat -c %s "$tmp/flipped-policy.pb") / 2))
expect_fail "checksum" eval --policy "$tmp/flipped-policy.pb" --episodes 5
# A folder with run files but no config.pbtxt is not overwritten without --force.
mkdir -p "$tmp/leftover/checkpoints"
echo "step" >"$tmp/leftover/metrics.csv"
expect_fail "--force" train "${small[@]}" --steps 500 --out "$tmp/leftover"
[ -e "$tmp/leftover/metrics.csv" ] && ok || bad "refused run deleted metrics.csv"
expect_ok train "${small[@]}" --steps 500 --out "$tmp/leftover" --force --quiet
# Bad numbers and paths are refused with what is accepted; nothing aborts.
expect_fail "-1 is negative" train "${small[@]}" --steps -1 --out "$tmp/never"
expect_fail "out of range" train "${small[@]}" --seed 99999999999999999999 --out "$tmp/never"
expect_fail "abc is not a whole number" demos --size abc --out "$tmp/never.tfrecord"
expect_fail "out of range" reward --method atd --states 100000
expect_fail "batch_episodes = 100000" train --env grid-f --size 7 --batch 100000 --steps 2000 --out "$tmp/never"
printf 'x' >"$tmp/afile"
expect_fail "is a file" train "${small[@]}" --steps 500 --out "$tmp/afile"
for args in "train ${small[*]} --steps 500 --out $tmp/afile/run" \
  "demos --episodes 3 --out $tmp/afile/x.tfrecord" \
  "env show --png $tmp/afile/map.png" \
  "log repair $log $tmp/afile/repaired.tfrecord" \
  "eval --policy $run --episodes 3 --seed 1"; do
  # shellcheck disable=SC2086
  "$rilo" $args >"$tmp/unwritable.log" 2>&1
  code=$?
  case "$args" in
  eval*) [ "$code" -eq 0 ] && ok || bad "rilo $args exited $code" ;;
  *) { [ "$code" -eq 1 ] || [ "$code" -eq 2 ]; } && grep -q "rilo: error: .*afile" "$tmp/unwritable.log" \
    && ok || bad "rilo $args into an unwritable path exited $code: $(cat "$tmp/unwritable.log")" ;;
  esac
done
[ -s "$tmp/afile" ] && [ "$(cat "$tmp/afile")" = x ] && ok || bad "a refused command changed $tmp/afile"
# The top level: help, version, the exit codes.
"$rilo" help | grep -q "train" && ok || bad "rilo help lists no commands"
"$rilo" --version | grep -q "^rilo [0-9]" && ok || bad "rilo --version"
"$rilo" --help | grep -q "130" && ok || bad "rilo --help documents no exit codes"
# One exit-code scheme: a damaged or foreign input file 1, a wrong command line 2.
"$rilo" log stat "$tmp/text.tfrecord" >/dev/null 2>&1
code=$?
[ "$code" -eq 1 ] && ok || bad "log stat of a foreign file exited $code, expected 1"
"$rilo" eval --policy "$tmp/flipped-policy.pb" --episodes 5 >/dev/null 2>&1
code=$?
[ "$code" -eq 1 ] && ok || bad "eval of a damaged policy exited $code, expected 1"
"$rilo" train --steps -1 --out "$tmp/never" >/dev/null 2>&1
code=$?
[ "$code" -eq 2 ] && ok || bad "a bad flag exited $code, expected 2"
"$rilo" train --env grid-f --size 7 --lr 5 --out "$tmp/never" >/dev/null 2>&1
code=$?
[ "$code" -eq 2 ] && ok || bad "a bad config value exited $code, expected 2"
"$rilo" train --help | grep -q "\[env_steps\]" && ok || bad "train --help names no config fields"
eval_out=$("$rilo" eval --policy "$run" --episodes 50 --expert-moves 4-way 2>&1)
grep -q "^success rate" <<<"$eval_out" && ok || bad "eval: $eval_out"
grep -q "moves outside the 4-way set" <<<"$eval_out" && ok || bad "eval --expert-moves: $eval_out"
expect_fail "bishop" eval --policy "$run" --expert-moves bishop
expect_fail "not a rilo policy" eval --policy "$log"
# Demos from the trained policy: states only, in the policy's own environment.
expect_ok demos --expert "$run" --episodes 40 --out "$tmp/policy-demos.tfrecord" --quiet
pstat=$("$rilo" log stat "$tmp/policy-demos.tfrecord")
grep -q "1 header + 40 trajectories" <<<"$pstat" && grep -q "move style:  king" <<<"$pstat" \
  && ok || bad "policy demos: $pstat"
"$rilo" log cat "$tmp/policy-demos.tfrecord" --json | grep -q '"actions"' \
  && bad "policy demos hold actions" || ok
expect_fail "come from the policy" demos --expert "$run" --moves knight --out "$tmp/x.tfrecord"
expect_fail "accepted: planner" demos --expert "$tmp/no-such-run" --out "$tmp/x.tfrecord"

# Imitation: planner demos of a 4-way expert, a knight learner with ATD and self-exploration;
# resume restores the discriminator too; demos of another env are refused.
expect_ok demos --env grid-f --moves 4-way --size 7 --episodes 60 --out "$tmp/demos-7.tfrecord" --quiet
imit="$tmp/imit"
learner_flags=(--env grid-f --moves knight --size 7 --channels 4 --hidden 16 --batch 16 --envs 8
  --method atd --self-explore --disc-batch 8)
imitation=("${learner_flags[@]}" --demos "$tmp/demos-7.tfrecord")
# Started with a relative demos path: the run stores it absolute, so it resumes from anywhere.
(cd "$tmp" && "$rilo" train "${learner_flags[@]}" --demos demos-7.tfrecord --steps 3000 \
  --checkpoint-every 10 --out "$imit" --quiet) >"$tmp/imit.log" 2>&1 && ok \
  || bad "imitation run failed: $(cat "$tmp/imit.log")"
head -1 "$imit/metrics.csv" | grep -q "tau_rate,imitation_return,d_loss" && ok \
  || bad "imitation metrics columns: $(head -1 "$imit/metrics.csv")"
ls "$imit/checkpoints" | grep -q "^disc-" && ok || bad "no discriminator checkpoint"
grep -q '^self_explore: true$' "$imit/config.pbtxt" && grep -q '^imitation_method: "atd"$' \
  "$imit/config.pbtxt" && ok || bad "imitation settings not stored in config.pbtxt"
resumed=$("$rilo" train --resume "$imit" --steps 5000 --quiet 2>&1) && ok || bad "imitation resume: $resumed"
grep -q "discriminator resumed from .*disc-" <<<"$resumed" && ok \
  || bad "discriminator not restored on resume: $resumed"
grep -q "episodes scored" <<<"$resumed" && ok || bad "no discriminator summary: $resumed"
grep -q "^demos: \"/" "$imit/config.pbtxt" && ok || bad "demos path not stored absolute: $(grep demos "$imit/config.pbtxt")"
expect_fail "demos: the run has" train --resume "$imit" --demos '' --quiet
(cd / && "$rilo" train --resume "$imit" --steps 6000 --quiet >/dev/null 2>&1) && ok \
  || bad "imitation resume from another directory failed"
# A self-exploring policy is evaluated in its free mode (tau 0) unless told otherwise.
grep -q "tau 0," <<<"$("$rilo" eval --policy "$imit" --episodes 20)" && ok || bad "eval tau auto"
grep -q "tau 1," <<<"$("$rilo" eval --policy "$imit" --episodes 20 --tau 1)" && ok || bad "eval --tau 1"
expect_fail "tau" eval --policy "$imit" --tau 2
expect_ok demos --env grid-p --moves 4-way --size 7 --episodes 5 --out "$tmp/demos-p.tfrecord" --quiet
expect_fail "holds grid-p" train "${learner_flags[@]}" --demos "$tmp/demos-p.tfrecord" \
  --steps 100 --out "$tmp/wrong-env"
expect_fail "rilo demos --env grid-f --size 7" train "${learner_flags[@]}" \
  --demos "$tmp/demos-p.tfrecord" --steps 100 --out "$tmp/wrong-env"
[ -e "$tmp/wrong-env/config.pbtxt" ] && bad "refused demos left a run folder behind" || ok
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
expect_fail "gail" train "${imitation[@]}" --method gail --out "$tmp/never"
expect_fail "discriminator_threads = 17 is invalid; accepted: 0 (two on two cores or more) to 16" \
  train "${imitation[@]}" --disc-threads 17 --out "$tmp/never"
expect_fail "discriminator_train_episodes = 9 is invalid; accepted: 0 (every scored episode) to discriminator_batch (8)" \
  train "${imitation[@]}" --disc-train-episodes 9 --out "$tmp/never"
# D on a minibatch of the scored episodes trains, is stored in the run config, and resumes.
minibatch="$tmp/imit-minibatch"
expect_ok train "${imitation[@]}" --disc-train-episodes 2 --steps 2000 --out "$minibatch" --quiet
grep -q '^discriminator_train_episodes: 2$' "$minibatch/config.pbtxt" && ok \
  || bad "discriminator_train_episodes not stored: $(grep discriminator "$minibatch/config.pbtxt")"
expect_ok train --resume "$minibatch" --steps 3000 --quiet
expect_fail "self_explore" train "${small[@]}" --self-explore --out "$tmp/never"

finish
