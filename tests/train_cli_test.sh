#!/usr/bin/env bash
# End-to-end checks of `rilo train`, `rilo eval` and `rilo demos --expert` at a tiny size: a
# run folder with metrics, TensorBoard events and a policy; resume (damaged checkpoints, old
# configs, a finished run); SIGINT and a second writer; flags refused on resume; imitation
# with its discriminator; bad numbers and unwritable paths refused with what is accepted.
# (Split from cli_test.sh so that each stays short under the sanitizers.)
# usage: train_cli_test.sh RILO_BINARY PROTO_DIR SYSTEM_PYTHON
set -u
rilo=$1
proto_dir=$2
python=$3
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=tests/testing/scratch.sh
. "$here/testing/scratch.sh"
# shellcheck source=tests/testing/cli_helpers.sh
. "$here/testing/cli_helpers.sh"
# shellcheck source=studies/lib.sh
. "$here/../studies/lib.sh"  # last_metric

# A small log of planner demos: what eval and log repair are given below.
log="$tmp/demos.tfrecord"
expect_ok demos --env grid-f --moves 4-way --expert planner --episodes 20 --seed 1 --out "$log" --quiet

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
"$rilo" train "${small[@]}" --gamma 0.99 --print-config | grep -qx 'gamma: 0.99' && ok ||
  bad "--gamma is not in the config"
expect_fail "gamma = 1.5" train "${small[@]}" --gamma 1.5 --out "$run"
expect_fail "learner_threads = 17" train "${small[@]}" --learner-threads 17 --out "$run"
expect_fail "learner_pieces = 17" train "${small[@]}" --learner-pieces 17 --out "$run"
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
# cpu_of FILE: the CPU seconds (user + system) of the shell's ended children in `times >FILE`
# (the builtin runs in this shell there; in a command substitution it would see a subshell's).
cpu_of() {
  awk 'NR == 2 {n = 0; for (i = 1; i <= 2; i++) {split($i, t, /[ms]/); n += 60 * t[1] + t[2]}; print n}' "$1"
}
times >"$tmp/times-before"
expect_ok train "${small[@]}" --steps 3000 --out "$run"
times >"$tmp/times-after"
cpu_used=$(awk -v a="$(cpu_of "$tmp/times-before")" -v b="$(cpu_of "$tmp/times-after")" 'BEGIN {print b - a}')
[ -s "$run/policy.pb" ] && ok || bad "train wrote no policy.pb"
# cpu_s is the process's CPU time, all its threads: positive, never falling, and no more than
# the process used as its parent saw it (the last row comes before the last checkpoint and
# the shutdown).
awk -F, -v used="$cpu_used" 'NR == 1 {for (i = 1; i <= NF; i++) if ($i == "cpu_s") c = i; next}
    {if ($c < last) fell = 1; last = $c}
    END {exit !(c > 0 && !fell && last > 0 && last <= used + 0.02)}' "$run/metrics.csv" &&
  ok || bad "cpu_s in metrics.csv: $(tail -1 "$run/metrics.csv"), the process used $cpu_used s"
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
last_cpu=$(awk -F, 'NR == 1 {for (i = 1; i <= NF; i++) if ($i == "cpu_s") c = i} END {print $c}' \
  "$run/metrics.csv")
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
# ... and cpu_s their CPU time: the resumed run's first row carries the first run's on.
awk -F, -v last="$last" -v cpu="$last_cpu" 'NR == 1 {for (i = 1; i <= NF; i++) if ($i == "cpu_s") c = i; next}
    c && $1 == last + 1 {carried = ($c >= cpu + 0); found = 1}
    END {exit !(found && carried && cpu > 0)}' "$run/metrics.csv" && ok ||
  bad "cpu_s restarted after resuming (the first run ended at $last_cpu)"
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
pids+=("$pid")
for _ in $(seq 1 300); do [ -s "$tmp/sigint/metrics.csv" ] && [ "$(wc -l <"$tmp/sigint/metrics.csv")" -gt 3 ] && break; sleep 0.1; done
expect_fail "in use by another rilo run (pid $pid)" train --resume "$tmp/sigint" --quiet
expect_fail "in use by another rilo run (pid $pid)" train "${small[@]}" --out "$tmp/sigint" --force --quiet
kill -INT "$pid"
wait "$pid"
code=$?
[ "$code" -eq 130 ] && ok || bad "train after SIGINT exited $code, expected 130: $(cat "$tmp/sigint.log")"
grep -q "^stopped after" "$tmp/sigint.log" && ok || bad "no clean stop: $(cat "$tmp/sigint.log")"
grep -q "rilo train --resume" "$tmp/sigint.log" && ok || bad "no resume hint after SIGINT"
compgen -G "$tmp/sigint/checkpoints/ckpt-*" >/dev/null && ok || bad "no checkpoint after SIGINT"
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
"$rilo" eval --policy "$tmp/flipped-policy.pb" --episodes 5 >/dev/null 2>&1
code=$?
[ "$code" -eq 1 ] && ok || bad "eval of a damaged policy exited $code, expected 1"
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
compgen -G "$imit/checkpoints/disc-*" >/dev/null && ok || bad "no discriminator checkpoint"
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
expect_fail "discriminator_train_every = -1 is invalid; accepted: 0 or 1 (every batch, the paper's) to 1000" \
  train "${imitation[@]}" --disc-train-every -1 --out "$tmp/never"
# D stepping on one batch of every 4 takes about a quarter of the steps of the paper's D in a
# run of the same length (each scored batch, part batches included, counts as one).
every="$tmp/imit-every"
expect_ok train "${imitation[@]}" --disc-train-every 4 --steps 2000 --out "$every" --quiet
grep -q '^discriminator_train_every: 4$' "$every/config.pbtxt" && ok \
  || bad "discriminator_train_every not stored: $(grep discriminator "$every/config.pbtxt")"
expect_ok train "${imitation[@]}" --steps 2000 --out "$tmp/imit-every-1" --quiet
n4=$(last_metric "$every" d_updates) n1=$(last_metric "$tmp/imit-every-1" d_updates)
[ "${n4%.*}" -ge 1 ] && [ $((2 * ${n4%.*})) -le $((${n1%.*} + 2)) ] && ok \
  || bad "D steps with --disc-train-every 4: $n4, without: $n1"
expect_ok train --resume "$every" --steps 3000 --quiet
expect_fail "self_explore" train "${small[@]}" --self-explore --out "$tmp/never"

# doom-myway end to end: geodesic demos, an imitating run on small frames (Pathak's policy,
# the paper's ViZDoom D), its config, a resume, and eval of its policy.
expect_ok demos --env doom-myway --spawn dense --episodes 6 --out "$tmp/doom-demos.tfrecord" --quiet
doom=(--env doom-myway --spawn dense --frame-size 16 --envs 4 --batch 4 --disc-batch 4
  --demos "$tmp/doom-demos.tfrecord" --self-explore --checkpoint-every 1)
expect_ok train "${doom[@]}" --steps 3000 --out "$tmp/doom" --quiet
grep -q '^conv_layers: 4$' "$tmp/doom/config.pbtxt" && grep -q '^discriminator_hidden: 64$' "$tmp/doom/config.pbtxt" &&
  grep -q '^spawn: "dense"$' "$tmp/doom/config.pbtxt" && ok || bad "doom config: $(head -c 600 "$tmp/doom/config.pbtxt")"
expect_ok train --resume "$tmp/doom" --steps 5000 --quiet
show=$("$rilo" eval --policy "$tmp/doom" --episodes 4)
grep -q "doom-myway, single actions, dense spawn" <<<"$show" && grep -q "mean steps over all episodes" <<<"$show" &&
  ok || bad "eval doom: $show"
expect_fail "--paths-out is for grid policies" eval --policy "$tmp/doom" --paths-out "$tmp/doom-paths.txt"
# Away from its own spawn: evaluated, and its demos recorded, where the learners start.
show=$("$rilo" eval --policy "$tmp/doom" --episodes 2 --spawn sparse --quiet)
grep -q "doom-myway, single actions, sparse spawn" <<<"$show" && ok || bad "eval doom --spawn: $show"
expect_fail "--spawn is for doom-myway policies" eval --policy "$run" --spawn sparse
expect_fail "far" eval --policy "$tmp/doom" --spawn far
expect_ok demos --expert "$tmp/doom" --spawn sparse --episodes 2 --out "$tmp/doom-sparse.tfrecord" --quiet
expect_ok demos --expert "$tmp/doom" --episodes 2 --out "$tmp/doom-own.tfrecord" --quiet
"$rilo" log stat "$tmp/doom-sparse.tfrecord" | grep -q "env: *doom-myway, sparse spawn" &&
  "$rilo" log stat "$tmp/doom-own.tfrecord" | grep -q "env: *doom-myway, dense spawn" && ok ||
  bad "demos --spawn: $("$rilo" log stat "$tmp/doom-sparse.tfrecord")"
expect_fail "--actions come from the policy" demos --expert "$tmp/doom" --actions multi --out "$tmp/never.tfrecord"
expect_fail "a spawn is for doom-myway experts" demos --expert "$run" --spawn dense --out "$tmp/never.tfrecord"
[ ! -e "$tmp/never.tfrecord" ] && ok || bad "a refused demos left $tmp/never.tfrecord"
# A person can watch what the policy does: its first episode as a strip of frames.
show=$("$rilo" eval --policy "$tmp/doom" --episodes 2 --quiet --episode-png "$tmp/doom-episode.png")
grep -q "drawn to $tmp/doom-episode.png" <<<"$show" &&
  [ "$(head -c 8 "$tmp/doom-episode.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] && ok ||
  bad "eval --episode-png: $show"
expect_fail "exists" eval --policy "$tmp/doom" --episodes 2 --episode-png "$tmp/doom-episode.png"
expect_fail "--episode-png is for doom-myway" eval --policy "$run" --episode-png "$tmp/grid.png"
expect_fail "holds doom-myway" train "${small[@]}" --demos "$tmp/doom-demos.tfrecord" --out "$tmp/never"
expect_fail "size = 9 is invalid; accepted: unset for doom-myway" train --env doom-myway --size 9 --out "$tmp/never"
expect_fail "moves = 4-way" train --env doom-myway --moves 4-way --out "$tmp/never"
expect_fail "spawn" train --env grid-f --spawn dense --out "$tmp/never"

finish
