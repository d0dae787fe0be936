#!/usr/bin/env bash
# The study scripts end to end at a toy size (7x7 maps, a few thousand env steps, tiny nets):
# studies/experts.sh trains and tabulates an expert and refuses its folder for another seed;
# studies/comparison.sh makes a trained (a2c) expert's demos, runs an imitation cell and a
# reference, keeps the expert in every row and table, counts a cell whose row is kept and
# whose folder is gone as finished (a study carried to another machine), runs cells two at a
# time with --jobs (and stops them on SIGTERM), submits with --slurm only the cells that have
# not stopped (by the cap or the plateau rule), and refuses bad settings by name; studies/figures.sh draws the bar chart and the learning curves as PNG, and
# studies/path_strip.sh the paths of two policies on the same maps, and studies/shared_steps.sh
# compares their steps where both reached the goal; studies/doom.sh runs the
# ViZDoom comparison's cells on doom-myway at a toy size and resumes them.
# The figures need gnuplot (./deploy/install_deps.sh --tests installs it).
# usage: studies_test.sh RILO_BINARY
set -u
rilo=$(realpath "$1")
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/.." && pwd)
# shellcheck source=tests/testing/scratch.sh
. "$here/testing/scratch.sh"
# shellcheck source=tests/testing/cli_helpers.sh
. "$here/testing/cli_helpers.sh"
# shellcheck source=studies/lib.sh
. "$repo/studies/lib.sh"

# failing_rilo COMMAND: $tmp/rilo-no-COMMAND, a rilo whose COMMAND writes part of its --out
# (where it has one), says "COMMAND failed" and exits 1; every other command is the real one.
failing_rilo() {
  cat >"$tmp/rilo-no-$1" <<EOF_WRAPPER
#!/usr/bin/env bash
if [ "\$1" = $1 ]; then
  while [ \$# -gt 0 ] && [ "\$1" != --out ]; do shift; done
  [ \$# -lt 2 ] || echo partial >"\$2"
  echo "$1 failed" >&2
  exit 1
fi
exec "$rilo" "\$@"
EOF_WRAPPER
  chmod +x "$tmp/rilo-no-$1"
}

tiny=(--channels 4 --hidden 16)
# 1. An expert, its table row, and a refusal of its folder for another seed.
"$repo/studies/experts.sh" --size 7 --steps 3000 --cells grid-f:4-way --episodes 20 \
  --train-flags "${tiny[*]}" --runs "$tmp/experts" --rilo "$rilo" --quiet >"$tmp/experts.out" 2>&1 ||
  bad "experts.sh failed: $(tail -5 "$tmp/experts.out")"
[ "$(cut -f1-5 "$tmp/experts/experts.tsv")" = "$(printf 'grid-f\t4-way\t7\t1\trilo')" ] && ok ||
  bad "experts.tsv: $(cat "$tmp/experts/experts.tsv")"
grep -qE '^\| grid-f \| 4-way \| [0-9.]+ \| goal [0-9]+, trap [0-9]+, timeout [0-9]+ \| [0-9.]+ \|.* \| [0-9]+ \|$' \
  "$tmp/experts/experts.md" && ok || bad "experts.md: $(cat "$tmp/experts/experts.md")"
"$repo/studies/experts.sh" --size 7 --seed 2 --steps 3000 --cells grid-f:4-way --runs "$tmp/experts" \
  --rilo "$rilo" --quiet >"$tmp/seed2.out" 2>&1 && bad "experts.sh resumed a seed-1 folder as seed 2" || ok
grep -q "was made with other settings (wants 'seed: 2', has 'seed: 1')" "$tmp/seed2.out" && ok ||
  bad "seed 2: $(cat "$tmp/seed2.out")"
# The grid-p king trains with gamma 0.99 under the rilo recipe, unless the flags name another;
# the paper's recipe keeps its 0.9, and other experts keep the recipe's.
for case in "rilo||grid-p:king|0.99" "rilo|--gamma 0.95|grid-p:king|0.95" \
  "rilo|--gamma=0.97|grid-p:king|0.97" "paper||grid-p:king|0.9" "rilo||grid-p:knight|0.9"; do
  IFS='|' read -r recipe flags cell want <<<"$case"
  kdir="$tmp/king-$recipe-${flags// /}-${cell#*:}"
  # shellcheck disable=SC2086 # the flags are words
  "$repo/studies/experts.sh" --size 7 --steps 600 --cells "$cell" --episodes 5 --recipe "$recipe" \
    --train-flags "${tiny[*]} $flags" --runs "$kdir" --rilo "$rilo" --quiet >"$kdir.out" 2>&1 ||
    bad "experts.sh $case failed: $(tail -3 "$kdir.out")"
  got=$(grep '^gamma:' "$kdir/grid-p-${cell#*:}/config.pbtxt")
  [ "$got" = "gamma: $want" ] && ok || bad "experts.sh $case: $got, want gamma: $want"
done
for args in "--recipe fast" "--cells grid-q:4-way" "--cells grid-f:queen" "--steps many"; do
  # shellcheck disable=SC2086 # the arguments are words
  out=$("$repo/studies/experts.sh" $args --rilo "$rilo" 2>&1) && bad "experts.sh $args exited 0" || ok
  grep -qF "'${args#* }'" <<<"$out" && ok || bad "experts.sh $args does not name the value: $out"
done

# 2. A study with that expert: an imitation cell and the dense reference.
study=(--size 7 --maps grid-f --expert a2c --experts 4-way --expert-steps 3000
  --expert-runs "$tmp/experts" --learners king --methods "csd dense" --se off --seeds 1
  --steps 3000 --demos-f 50 --episodes 20 --runs "$tmp/study" --rilo "$rilo"
  --train-flags "${tiny[*]}")
"$repo/studies/comparison.sh" "${study[@]}" >"$tmp/study.out" 2>&1 ||
  bad "comparison.sh failed: $(tail -5 "$tmp/study.out")"
demos="$tmp/study/demos-grid-f7-a2c-4-way-50.tfrecord"
"$rilo" log stat "$demos" >"$tmp/stat.out" 2>&1 && grep -q "rilo demos --expert $tmp/experts/grid-f-4-way" \
  "$tmp/stat.out" && ok || bad "the demos are not the trained expert's: $(cat "$tmp/stat.out")"
grep -q '^success rate' "$demos.txt" && ok || bad "no summary of the demos: $(cat "$demos.txt")"
grep -q "^wrote $demos: 50 " "$demos.txt" && ok || bad "the summary names another file: $(cat "$demos.txt")"
# The toy expert is far from the target, and the study says so.
grep -q "warning: the grid-f 4-way expert ($tmp/experts/grid-f-4-way) reached the goal in only" \
  "$tmp/study.out" && ok || bad "no warning of a weak expert: $(cat "$tmp/study.out")"
[ "$(cut -f1 "$tmp/study/cells.tsv" | sort | tr '\n' ' ')" = "grid-f-a2c-4-way-to-king-csd-s1 grid-f-king-dense-s1 " ] &&
  ok || bad "cells: $(cat "$tmp/study/cells.tsv")"
[ "$(awk -F'\t' '{print $1 ":" $12}' "$tmp/study/cells.tsv" | sort | tr '\n' ' ')" = \
  "grid-f-a2c-4-way-to-king-csd-s1:a2c:4-way grid-f-king-dense-s1:- " ] && ok ||
  bad "the expert column: $(cat "$tmp/study/cells.tsv")"
grep -q '^| grid-f | a2c:4-way | king | csd | off | 1 | ' "$tmp/study/results.md" &&
  grep -q '^| grid-f | - | king | dense | off | 1 | ' "$tmp/study/results.md" &&
  grep -qE '^\| grid-f \| a2c:4-way \| king \| [0-9.]+ \| - \| - \| - \| - \| - \| - \| - \| [0-9.]+ \| - \|$' \
    "$tmp/study/results.md" && ok || bad "the tables: $(cat "$tmp/study/results.md")"
# Each cell's CPU seconds (metrics.csv's cpu_s), in its row and in the table.
awk -F'\t' '!($18 ~ /^[0-9]+$/ && $18 > 0) {exit 1}' "$tmp/study/cells.tsv" && ok ||
  bad "the CPU column: $(cat "$tmp/study/cells.tsv")"
grep -qE '^\| grid-f \| a2c:4-way \| king \| csd \| off \| 1 \| .* \| [0-9]+ \| [0-9]+ \|$' "$tmp/study/results.md" &&
  ok || bad "the table's CPU column: $(cat "$tmp/study/results.md")"
# A run resumed from one older than the column has "nan" rows: its CPU is not known.
(
  # shellcheck source=../studies/lib.sh
  . "$repo/studies/lib.sh"
  mkdir -p "$tmp/cpu/new" "$tmp/cpu/resumed" "$tmp/cpu/old"
  printf 'step,env_steps,cpu_s\n1,10,1.2\n2,20,3.6\n' >"$tmp/cpu/new/metrics.csv"
  printf 'step,env_steps,cpu_s\n1,10,nan\n2,20,3.6\n' >"$tmp/cpu/resumed/metrics.csv"
  printf 'step,env_steps\n1,10\n2,20\n' >"$tmp/cpu/old/metrics.csv"
  echo "$(cpu_seconds "$tmp/cpu/new") $(cpu_seconds "$tmp/cpu/resumed") $(cpu_seconds "$tmp/cpu/old")"
) >"$tmp/cpu.out"
[ "$(cat "$tmp/cpu.out")" = "4 - -" ] && ok || bad "cpu_seconds: $(cat "$tmp/cpu.out"), wants 4 - -"
[ "$(cut -f1 "$tmp/study/curves.tsv" | sort -u | wc -l)" -eq 2 ] && ok ||
  bad "curves.tsv lacks a cell: $(cut -f1 "$tmp/study/curves.tsv" | sort | uniq -c)"

# 3. A kept row without its folder is finished; the row stays.
before=$(sort "$tmp/study/cells.tsv")
rm -rf "$tmp/study/grid-f-king-dense-s1"
"$repo/studies/comparison.sh" "${study[@]}" >"$tmp/carried.out" 2>&1 || bad "rerun: $(tail -5 "$tmp/carried.out")"
grep -q "grid-f-king-dense-s1: finished earlier" "$tmp/carried.out" && ok || bad "carried: $(cat "$tmp/carried.out")"
[ ! -d "$tmp/study/grid-f-king-dense-s1" ] && [ "$(sort "$tmp/study/cells.tsv")" = "$before" ] && ok ||
  bad "the carried cell was run again or its row changed"

# A kept expert (policy.pb and config.pbtxt alone) is used as it is, not trained again.
mkdir -p "$tmp/kept/grid-f-4-way"
cp "$tmp/experts/grid-f-4-way/policy.pb" "$tmp/experts/grid-f-4-way/config.pbtxt" "$tmp/kept/grid-f-4-way/"
"$repo/studies/comparison.sh" "${study[@]}" --expert-runs "$tmp/kept" --methods csd \
  --expert-steps 999999 --runs "$tmp/kept-study" >"$tmp/kept.out" 2>&1 ||
  bad "kept expert: $(tail -5 "$tmp/kept.out")"
! grep -q "training the grid-f 4-way expert" "$tmp/kept.out" && [ ! -e "$tmp/kept/grid-f-4-way/metrics.csv" ] &&
  "$rilo" log stat "$tmp/kept-study/demos-grid-f7-a2c-4-way-50.tfrecord" 2>&1 |
  grep -q "rilo demos --expert $tmp/kept/grid-f-4-way" && ok || bad "the kept expert: $(cat "$tmp/kept.out")"

# A kept expert's config without its snapshot (git holds only configs) is refused by name,
# before anything trains into the kept folder.
mkdir -p "$tmp/configs-only/grid-f-4-way"
cp "$tmp/experts/grid-f-4-way/config.pbtxt" "$tmp/configs-only/grid-f-4-way/"
if "$repo/studies/comparison.sh" "${study[@]}" --expert-runs "$tmp/configs-only" --methods csd \
  --runs "$tmp/configs-only-study" >"$tmp/configs-only.out" 2>&1; then
  bad "a kept config without policy.pb was accepted"
else
  grep -q "$tmp/configs-only/grid-f-4-way holds config.pbtxt but no policy.pb" "$tmp/configs-only.out" &&
    [ "$(ls "$tmp/configs-only/grid-f-4-way")" = config.pbtxt ] && ok ||
    bad "config without policy.pb: $(cat "$tmp/configs-only.out"; ls "$tmp/configs-only/grid-f-4-way")"
fi

# A stopped imitation cell resumes when --runs is relative (to the repository, where the
# script works): the config holds the demos' absolute path.
rel=$(realpath --relative-to="$repo" "$tmp/relative")
"$repo/studies/comparison.sh" "${study[@]}" --methods csd --steps 1500 --runs "$rel" >"$tmp/rel1.out" 2>&1 &&
  "$repo/studies/comparison.sh" "${study[@]}" --methods csd --steps 3000 --runs "$rel" >"$tmp/rel2.out" 2>&1 &&
  [ "$(last_metric "$tmp/relative/grid-f-a2c-4-way-to-king-csd-s1" env_steps)" -ge 3000 ] && ok ||
  bad "resuming with a relative --runs: $(tail -3 "$tmp/rel1.out" "$tmp/rel2.out")"

# A failed `rilo demos` stops the study: its partial log is not kept as the demos, and no cell
# trains (a rilo whose demos writes part of its --out and fails).
failing_rilo demos
out=$("$repo/studies/comparison.sh" "${study[@]}" --methods csd --rilo "$tmp/rilo-no-demos" \
  --runs "$tmp/no-demos" 2>&1) && bad "comparison.sh went on past a failed rilo demos: $out" || ok
grep -q "demos failed" <<<"$out" && [ ! -e "$tmp/no-demos/demos-grid-f7-a2c-4-way-50.tfrecord" ] &&
  [ ! -e "$tmp/no-demos/grid-f-a2c-4-way-to-king-csd-s1" ] && ok ||
  bad "after a failed rilo demos: $out; $(ls "$tmp/no-demos")"

# 4. Bad settings, each named.
fails() { # NEEDLE ARGS...
  local needle=$1 out
  shift
  if out=$("$repo/studies/comparison.sh" "$@" 2>&1); then bad "comparison.sh $* exited 0"
  elif grep -qF -- "$needle" <<<"$out"; then ok
  else bad "comparison.sh $*: lacks '$needle': $out"; fi
}
fails "--expert 'oracle': accepted: a2c, planner" "${study[@]}" --expert oracle
fails "--start-cells left-triangle / --wall-rule paper: the trained experts" "${study[@]}" \
  --start-cells left-triangle
fails "unknown move style 'queen'" "${study[@]}" --experts queen
fails "'lots' is not a count" "${study[@]}" --expert-steps lots
# A comma list is refused before any cell folder is made (it used to make "...-s2,3").
fails "--seeds '2,3': '2,3' is not a seed" "${study[@]}" --runs "$tmp/seeds" --seeds 2,3
[ ! -e "$tmp/seeds" ] && ok || bad "--seeds 2,3 left $(ls "$tmp/seeds")"
fails "--seeds is empty" "${study[@]}" --seeds " "

# 5. The plateau rule: the window gain on a known curve, then a cell that stops by it or at
# its cap, and says which.
mkdir -p "$tmp/curve"
{
  echo "step,env_steps,success"
  i=0
  for v in 0.1 0.1 0.1 0.1 0.5 0.5 0.5 0.6; do i=$((i + 1)); echo "$i,$((500 * i)),$v"; done
} >"$tmp/curve/metrics.csv"
[ "$(window_gain "$tmp/curve" 1000)" = "5.000" ] && [ "$(window_gain "$tmp/curve" 2000)" = "42.500" ] &&
  ok || bad "window_gain: $(window_gain "$tmp/curve" 1000), $(window_gain "$tmp/curve" 2000)"
"$repo/studies/comparison.sh" "${study[@]}" --methods dense --learners 4-way --steps 12000 \
  --plateau 2000 --runs "$tmp/plateau" >"$tmp/plateau.out" 2>&1 || bad "plateau: $(tail -5 "$tmp/plateau.out")"
read -r learned ended < <(awk -F'\t' '{print $16, $17}' "$tmp/plateau/cells.tsv")
trained=$(last_metric "$tmp/plateau/grid-f-4-way-dense-s1" env_steps)
if [ "$ended" = cap ]; then
  [ "$learned" -ge 12000 ] && ok || bad "ended by the cap at $learned env steps"
elif [ "$ended" = plateau ]; then
  [ "$learned" -ge 4000 ] && [ "$learned" -lt 12000 ] && [ "$learned" = "$trained" ] &&
    grep -q "ended by plateau (gain" "$tmp/plateau.out" && ok ||
    bad "ended by a plateau at $learned env steps (trained $trained): $(cat "$tmp/plateau.out")"
else
  bad "no reason the cell ended: $(cat "$tmp/plateau/cells.tsv")"
fi
grep -qE "^\| grid-f \| - \| 4-way \| dense \| off \| 1 \| .* \| 0\.[0-9]+M-0\.[0-9]+M, $ended 1 \|" \
  "$tmp/plateau/results.md" && ok || bad "the table's ended-by column: $(cat "$tmp/plateau/results.md")"

# --slurm submits only the cells that have not stopped: a cell with its row whose run stopped
# by the plateau rule (a flat curve, under the cap) is finished, as is one at its cap; a cell
# without a row is not. (sbatch here records what it is given.)
mkdir -p "$tmp/fakebin" "$tmp/slurm-stopped"
cat >"$tmp/fakebin/sbatch" <<EOF_SBATCH
#!/usr/bin/env bash
printf '%s\n' "\$@" >"$tmp/sbatch.args"
echo 4242
EOF_SBATCH
chmod +x "$tmp/fakebin/sbatch"
flat_run() { # CELL LAST_ENV_STEPS
  mkdir -p "$tmp/slurm-stopped/$1"
  { echo "step,env_steps,success"; for ((i = 1; 500 * i <= $2; i++)); do echo "$i,$((500 * i)),0.3"; done; } \
    >"$tmp/slurm-stopped/$1/metrics.csv"
  printf '%s\tkept\n' "$1" >>"$tmp/slurm-stopped/cells.tsv"
}
flat_run grid-f-4-way-dense-s1 6000  # plateau: gain 0 over the last 2000 steps, under 12000
flat_run grid-f-king-dense-s1 12000  # the cap
PATH="$tmp/fakebin:$PATH" "$repo/studies/comparison.sh" "${study[@]}" --methods dense \
  --learners "4-way king knight" --steps 12000 --plateau 2000 --runs "$tmp/slurm-stopped" --slurm \
  >"$tmp/slurm-stopped.out" 2>&1 &&
  grep -q "submitted 1 of 3 cells as job array 4242 (tasks 3)" "$tmp/slurm-stopped.out" &&
  grep -qx -- "--array=3" "$tmp/sbatch.args" && ok ||
  bad "--slurm with stopped cells: $(cat "$tmp/slurm-stopped.out" "$tmp/sbatch.args")"

# 5b. --jobs: two workers run each of six cells once, both at work; a second call finds them
# all done; SIGTERM stops the running cells after their checkpoints (no rilo left behind),
# and a call again finishes them; a failed cell stops its worker and the study and names its
# output; bad values are refused.
jobs=("${study[@]}" --methods csd --learners "4-way king knight" --seeds "1 2" --jobs 2)
"$repo/studies/comparison.sh" "${jobs[@]}" --runs "$tmp/jobs" >"$tmp/jobs.out" 2>&1 ||
  bad "--jobs 2 failed: $(tail -5 "$tmp/jobs.out")"
started=$(grep -c ': started by worker ' "$tmp/jobs.out")
[ "$(cut -f1 "$tmp/jobs/cells.tsv" | sort -u | wc -l)" = 6 ] && [ "$(wc -l <"$tmp/jobs/cells.tsv")" = 6 ] &&
  [ "$started" = 6 ] && [ "$(grep ': started by worker ' "$tmp/jobs.out" | cut -d: -f2 | sort -u | wc -l)" = 6 ] &&
  grep -q ': started by worker 1 ' "$tmp/jobs.out" && grep -q ': started by worker 2 ' "$tmp/jobs.out" &&
  [ -s "$tmp/jobs/jobs/grid-f-a2c-4-way-to-knight-csd-s2.out" ] && grep -q '^| grid-f | a2c:4-way | knight | csd | off | 2 | ' "$tmp/jobs/results.md" &&
  ok || bad "--jobs 2: $(cat "$tmp/jobs.out" "$tmp/jobs/cells.tsv")"
cp "$tmp/jobs/cells.tsv" "$tmp/jobs-before.tsv"
"$repo/studies/comparison.sh" "${jobs[@]}" --runs "$tmp/jobs" >"$tmp/jobs2.out" 2>&1 &&
  ! grep -q 'started by worker' "$tmp/jobs2.out" && cmp -s "$tmp/jobs/cells.tsv" "$tmp/jobs-before.tsv" &&
  ok || bad "--jobs 2 again: $(cat "$tmp/jobs2.out")"
"$repo/studies/comparison.sh" "${jobs[@]}" --steps 100000000 --runs "$tmp/jobs-term" >"$tmp/term.out" 2>&1 &
study_pid=$!
for _ in $(seq 600); do
  [ "$(find "$tmp/jobs-term" -name 'ckpt-*.pt' 2>/dev/null | wc -l)" -ge 2 ] && break
  sleep 0.1
done
kill -TERM "$study_pid"
rc=0
wait "$study_pid" || rc=$?
[ "$rc" = 130 ] && ! pgrep -f -- "--out $tmp/jobs-term/" >/dev/null && [ ! -s "$tmp/jobs-term/cells.tsv" ] &&
  grep -q 'stopped; each cell that was running kept its checkpoint' "$tmp/term.out" && ok ||
  bad "--jobs stopped by SIGTERM: exit $rc, $(cat "$tmp/term.out"; pgrep -af -- "$tmp/jobs-term/")"
"$repo/studies/comparison.sh" "${jobs[@]}" --runs "$tmp/jobs-term" >"$tmp/term2.out" 2>&1 &&
  [ "$(wc -l <"$tmp/jobs-term/cells.tsv")" = 6 ] && ok || bad "--jobs after SIGTERM: $(tail -5 "$tmp/term2.out")"
failing_rilo train
out=$("$repo/studies/comparison.sh" "${jobs[@]}" --rilo "$tmp/rilo-no-train" --runs "$tmp/jobs-fail" 2>&1) &&
  bad "--jobs went on past failed cells: $out" || ok
grep -q "cell 1/6 (grid-f-a2c-4-way-to-4-way-csd-s1) failed (exit 1); worker [12] stops" <<<"$out" &&
  grep -q "$tmp/jobs-fail/jobs/grid-f-a2c-4-way-to-4-way-csd-s1.out, ends:" <<<"$out" && grep -q "train failed" <<<"$out" &&
  [ "$(grep -c 'started by worker' <<<"$out")" = 2 ] && [ ! -s "$tmp/jobs-fail/cells.tsv" ] && ok ||
  bad "--jobs with failing cells: $out"
fails "--jobs '0': accepted: a whole number of cells at once, 1 or more" "${study[@]}" --jobs 0
fails "--jobs 'two': accepted" "${study[@]}" --jobs two
fails "--jobs 2 runs the cells on this machine; --slurm and --cell" "${study[@]}" --jobs 2 --cell 1

# 6. The figures.
if command -v gnuplot >/dev/null; then
  "$repo/studies/figures.sh" --runs "$tmp/study" --out "$tmp/figures" >"$tmp/figures.out" 2>&1 ||
    bad "figures.sh failed: $(cat "$tmp/figures.out")"
  for f in study-bars-grid-f-a2c-4-way.png study-curves-grid-f-a2c-4-way-king.png; do
    [ "$(head -c 4 "$tmp/figures/$f" 2>/dev/null | od -An -c | tr -d ' ')" = "211PNG" ] && ok ||
      bad "$f is not a PNG: $(cat "$tmp/figures.out")"
  done
  # The path strip: the expert and a learner on the same maps; maps that differ are refused.
  "$rilo" eval --policy "$tmp/experts/grid-f-4-way" --greedy --episodes 5 --paths-out "$tmp/e.tsv" \
    --quiet >/dev/null && "$rilo" eval --policy "$tmp/study/grid-f-a2c-4-way-to-king-csd-s1" \
    --maps-from "$tmp/e.tsv" --paths-out "$tmp/l.tsv" --quiet >/dev/null &&
    "$rilo" eval --policy "$tmp/study/grid-f-a2c-4-way-to-king-csd-s1" --episodes 5 --seed 9 \
      --paths-out "$tmp/other.tsv" --quiet >/dev/null || bad "eval --paths-out / --maps-from failed"
  [ "$(grep -vc '^#' "$tmp/l.tsv")" -eq 5 ] && [ "$(grep -v '^#' "$tmp/l.tsv" | cut -f5-6 | sort -u)" = "$(printf '7\t7')" ] &&
    ok || bad "the learner's paths: $(cat "$tmp/l.tsv")"
  "$repo/studies/path_strip.sh" --paths "expert=$tmp/e.tsv king=$tmp/l.tsv" --maps 3 \
    --out "$tmp/strip.png" >"$tmp/strip.out" 2>&1 &&
    [ "$(head -c 4 "$tmp/strip.png" | od -An -c | tr -d ' ')" = "211PNG" ] && ok ||
    bad "path_strip.sh: $(cat "$tmp/strip.out")"
  out=$("$repo/studies/path_strip.sh" --paths "expert=$tmp/e.tsv other=$tmp/other.tsv" --maps 3 \
    --out "$tmp/never.png" 2>&1) && bad "path_strip.sh drew paths of other maps" || ok
  grep -q "differ at map 0" <<<"$out" && [ ! -e "$tmp/never.png" ] && ok || bad "other maps: $out"
  out=$("$repo/studies/figures.sh" --runs "$tmp/nothing" 2>&1) && bad "figures.sh of nothing exited 0" || ok
  grep -q "$tmp/nothing/cells.tsv is missing or empty" <<<"$out" && ok || bad "figures.sh of nothing: $out"
else
  bad "gnuplot is not installed (./deploy/install_deps.sh --tests)"
fi

# studies/shared_steps.sh: steps compared only where both reached the goal, on the same maps.
# Three maps; both reach the goal only on episode 0 (4 steps against 8), so the means are of
# that map alone; episode 2's map differs in the third file, and a short line is refused.
m1=$(printf '1%.0s' {1..9}) m2="111101111" m3="111121111"
printf '# rilo eval paths\nA\t0\tgoal\t4\t3\t3\t%s\t4,5\nA\t1\tgoal\t6\t3\t3\t%s\t4\nA\t2\ttrap\t1\t3\t3\t%s\t4\n' \
  "$m1" "$m2" "$m3" >"$tmp/sa.tsv"
printf 'B\t0\tgoal\t8\t3\t3\t%s\t4,3\nB\t1\ttimeout\t20\t3\t3\t%s\t4\nB\t2\tgoal\t5\t3\t3\t%s\t4\n' \
  "$m1" "$m2" "$m3" >"$tmp/sb.tsv"
sed '3s/\t4$/\t3/' "$tmp/sb.tsv" >"$tmp/sc.tsv"
out=$("$repo/studies/shared_steps.sh" "$tmp/sa.tsv" "$tmp/sb.tsv" 2>&1) &&
  [ "$out" = "shared 1 of 3 maps: A 4.00 steps, B 8.00 steps, A/B 0.500" ] && ok || bad "shared_steps.sh: $out"
out=$("$repo/studies/shared_steps.sh" "$tmp/sa.tsv" "$tmp/sc.tsv" 2>&1) && bad "shared_steps.sh compared other maps" || ok
grep -q "differ at episode 2" <<<"$out" && ok || bad "shared_steps.sh, other maps: $out"
head -2 "$tmp/sb.tsv" | cut -f1-7 >"$tmp/sd.tsv"
out=$("$repo/studies/shared_steps.sh" "$tmp/sa.tsv" "$tmp/sd.tsv" 2>&1) && bad "shared_steps.sh read a damaged file" || ok
grep -q "sd.tsv:1: 7 fields" <<<"$out" && ok || bad "shared_steps.sh, damaged: $out"

# 7. studies/doom.sh at a toy size (16x16 frames, 50-action episodes, a few hundred env steps):
# the expert, its demos, one method with and without self-exploration and the sparse baseline
# for two learners; a second call resumes every run and keeps one row each; demos from the
# sparse spawn are recorded there; bad settings are refused by value, and a folder of another
# seed or of other demos is refused. Each run is played twice, without random actions and with
# its config's epsilon (0.2 here). The page has the paper's table, and --table-only writes it.
printf 'timeout_tics: 200\nepsilon: 0.2\n' >"$tmp/short.pbtxt"
doom=(--expert-steps 600 --steps 600 --learners "single right" --methods csd --episodes 2 --demos 2
  --runs "$tmp/doom" --rilo "$rilo" --quiet
  --train-flags "--config $tmp/short.pbtxt --frame-size 16 --channels 4 --hidden 16 --batch 2 --envs 2 --disc-batch 2")
"$repo/studies/doom.sh" "${doom[@]}" >"$tmp/doom.out" 2>&1 || bad "doom.sh failed: $(tail -5 "$tmp/doom.out")"
want="expert-single-dense right-csd-s1 right-csd-se-s1 right-sparse-s1 single-csd-s1 single-csd-se-s1 single-sparse-s1 "
[ "$(cut -f1 "$tmp/doom/cells.tsv" | sort | tr '\n' ' ')" = "$want" ] && ok || bad "doom cells: $(cat "$tmp/doom/cells.tsv")"
grep -q "warning: the expert ($tmp/doom/expert-single-dense) reached the vest in only" "$tmp/doom.out" &&
  ok || bad "no warning of a weak doom expert: $(cat "$tmp/doom.out")"
grep -q "^wrote $tmp/doom/demos-2.tfrecord: 2 doom-myway single demos by the $tmp/doom/expert-single-dense expert" \
  "$tmp/doom/demos-2.tfrecord.txt" && ok || bad "doom demos: $(cat "$tmp/doom/demos-2.tfrecord.txt")"
[ "$(grep -c '^episodes 2 (sampled, epsilon 0.000, ' "$tmp/doom.out")" = 7 ] &&
  [ "$(grep -c '^episodes 2 (sampled, epsilon 0.200, ' "$tmp/doom.out")" = 7 ] &&
  awk -F'\t' 'NF != 14 {exit 1}' "$tmp/doom/cells.tsv" && ok || bad "doom plays: $(cat "$tmp/doom.out")"
grep -q '^| single-csd-se-s1 | single | csd | on | 1 | [0-9.]* | goal [0-9]*, trap 0, timeout [0-9]* | [-0-9.]* | [0-9.]* | [0-9.]* | [-0-9.]* | [0-9.]* | 600 |' \
  "$tmp/doom/doom.md" && ok || bad "doom.md: $(cat "$tmp/doom/doom.md")"
# The paper's table: a learner's row has CSD with and without SE and the baseline, "-" for the
# methods that did not run; --table-only writes the same page again without a rilo.
f='[0-9.]*% / [0-9]*'
grep -q "^| single | $f | $f | - | - | - | - | - | - | $f |\$" "$tmp/doom/doom.md" &&
  grep -q "^| right | $f | $f | - | - | - | - | - | - | $f |\$" "$tmp/doom/doom.md" && ok ||
  bad "the paper's table: $(cat "$tmp/doom/doom.md")"
cp "$tmp/doom/doom.md" "$tmp/doom-before.md"
rm "$tmp/doom/doom.md"
"$repo/studies/doom.sh" "${doom[@]}" --rilo "$tmp/no-rilo" --table-only >"$tmp/table.out" 2>&1 &&
  cmp -s "$tmp/doom/doom.md" "$tmp/doom-before.md" && ok ||
  bad "--table-only: $(cat "$tmp/table.out"; diff "$tmp/doom-before.md" "$tmp/doom/doom.md")"
out=$("$repo/studies/doom.sh" --table-only --runs "$tmp/no-study" 2>&1) && bad "--table-only without rows exited 0" || ok
grep -qF "$tmp/no-study/cells.tsv is missing or empty" <<<"$out" && [ ! -e "$tmp/no-study" ] && ok ||
  bad "--table-only without rows: $out"
grep -q "^spawn: \"sparse\"$" "$tmp/doom/right-csd-s1/config.pbtxt" && grep -q '^moves: "right"$' "$tmp/doom/right-csd-s1/config.pbtxt" &&
  grep -q '^spawn: "dense"$' "$tmp/doom/expert-single-dense/config.pbtxt" && ok || bad "doom cell configs"
# (through another spelling of the folder: a run's config holds its demos' absolute path)
"$repo/studies/doom.sh" "${doom[@]}" --runs "$tmp/./doom" --steps 1200 --learners single --se on --no-baseline >"$tmp/doom2.out" 2>&1 ||
  bad "doom.sh resumed failed: $(tail -5 "$tmp/doom2.out")"
[ "$(grep -c '^single-csd-se-s1	' "$tmp/doom/cells.tsv")" = 1 ] && [ "$(cut -f10 -d'	' <(grep '^single-csd-se-s1	' "$tmp/doom/cells.tsv"))" -ge 1200 ] &&
  [ "$(wc -l <"$tmp/doom/cells.tsv")" = 7 ] && ok || bad "doom resume: $(cat "$tmp/doom/cells.tsv")"
# A finished expert is not resumed: a second call in the folder goes on while a first holds
# the expert's run lock (here flock(1) holds it).
out=$(flock "$tmp/doom/expert-single-dense/run.lock" "$repo/studies/doom.sh" "${doom[@]}" --learners single --se off --no-baseline 2>&1) ||
  bad "doom.sh beside a held expert failed: $out"
grep -q "^== expert: $tmp/doom/expert-single-dense finished earlier ([0-9]* env steps" <<<"$out" && ok ||
  bad "doom.sh resumed a finished expert: $out"
# A failed evaluation stops the study and leaves the cell's row as it was (a rilo whose eval
# fails; the runs themselves are finished).
failing_rilo eval
cp "$tmp/doom/cells.tsv" "$tmp/cells-before.tsv"
out=$("$repo/studies/doom.sh" "${doom[@]}" --rilo "$tmp/rilo-no-eval" --learners single --se off --no-baseline 2>&1) &&
  bad "doom.sh went on past a failed evaluation: $out" || ok
grep -q "eval failed" <<<"$out" && cmp -s "$tmp/doom/cells.tsv" "$tmp/cells-before.tsv" && ok ||
  bad "doom.sh after a failed evaluation: $out; $(diff "$tmp/cells-before.tsv" "$tmp/doom/cells.tsv")"
# Demos from the learners' spawn: recorded there, and a cell folder of the other demos refused.
out=$("$repo/studies/doom.sh" "${doom[@]}" --demo-spawn sparse --learners single --se on --no-baseline 2>&1) &&
  bad "doom.sh --demo-spawn sparse resumed a cell of the dense demos" || ok
grep -qF "single-csd-se-s1 imitates $tmp/doom/demos-2.tfrecord, not $tmp/doom/demos-2-sparse.tfrecord" <<<"$out" &&
  ok || bad "doom.sh --demo-spawn: $out"
"$rilo" log stat "$tmp/doom/demos-2-sparse.tfrecord" | grep -q "env: *doom-myway, sparse spawn" &&
  "$rilo" log stat "$tmp/doom/demos-2.tfrecord" | grep -q "env: *doom-myway, dense spawn" && ok ||
  bad "doom demos' spawns: $("$rilo" log stat "$tmp/doom/demos-2-sparse.tfrecord")"
for args in "--learners left" "--methods gail" "--se maybe" "--steps many" "--demo-spawn far"; do
  # shellcheck disable=SC2086 # the arguments are words
  out=$("$repo/studies/doom.sh" $args --rilo "$rilo" 2>&1) && bad "doom.sh $args exited 0" || ok
  grep -qF "'${args#* }'" <<<"$out" && ok || bad "doom.sh $args does not name the value: $out"
done
sed -i 's/^seed: 1$/seed: 5/' "$tmp/doom/expert-single-dense/config.pbtxt"
out=$("$repo/studies/doom.sh" "${doom[@]}" 2>&1) && bad "doom.sh resumed a seed-5 expert as seed 1" || ok
grep -q "was made with another seed ('seed: 5')" <<<"$out" && ok || bad "doom seed: $out"
# Carried to another machine: rows and demos without the folders count as finished.
mkdir "$tmp/doom-elsewhere"
mv "$tmp/doom/expert-single-dense" "$tmp/doom/single-csd-s1" "$tmp/doom-elsewhere/"
out=$("$repo/studies/doom.sh" "${doom[@]}" --learners single --se off --no-baseline 2>&1) ||
  bad "doom.sh without the folders failed: $out"
grep -q "^== expert: finished earlier" <<<"$out" && grep -q "^== single-csd-s1: finished earlier" <<<"$out" &&
  [ ! -e "$tmp/doom/expert-single-dense" ] && [ ! -e "$tmp/doom/single-csd-s1" ] &&
  [ "$(wc -l <"$tmp/doom/cells.tsv")" = 7 ] && ok || bad "doom.sh retrained a finished cell: $out"
finish
