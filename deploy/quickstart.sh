#!/usr/bin/env bash
# The main job on a bare Debian 12 machine: installs what is missing, builds into build/, then
# shows the paper's central effect on the embedded default (three roles as threads of one
# process over inproc://):
#   1. planner demos of a 4-way expert on grid-f (states only),
#   2. a knight learner imitating them with CSD (consecutive-state pairs, the baseline that
#      fails across action spaces) and with ATD plus self-exploration (RILO), each for a fixed
#      env-step budget, on the sparse env reward,
#   3. both evaluated on the same 1,000 fresh maps, printed side by side with the expert's and
#      the planner's mean steps.
# The 13x13 map needs more env steps than fit in 15 minutes on 2 cores, so the quickstart
# runs a 9x9 map (say so in its output); docs/results.md has the paper-size study.
# Environment: RILO_QUICKSTART_OUT (default runs/quickstart), RILO_QUICKSTART_STEPS (env steps
# per learner, default 250000), RILO_QUICKSTART_SIZE (map side, default 9).
set -euo pipefail
cd "$(dirname "$0")/.."

if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then
  sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi

./deploy/install_deps.sh
./deploy/build.sh build

out=${RILO_QUICKSTART_OUT:-runs/quickstart}
steps=${RILO_QUICKSTART_STEPS:-250000}
size=${RILO_QUICKSTART_SIZE:-9}
[[ "$steps" =~ ^[0-9]+$ ]] || { echo "quickstart: RILO_QUICKSTART_STEPS '$steps' is not a count" >&2; exit 2; }
[[ "$size" =~ ^[0-9]+$ ]] || { echo "quickstart: RILO_QUICKSTART_SIZE '$size' is not a number" >&2; exit 2; }
mkdir -p "$out"
rilo=./build/bin/rilo
demos="$out/demos-f${size}-4way.tfrecord"
start=$SECONDS

echo
echo "== the main job: a 4-way expert teaches a knight (grid-f, ${size}x${size} map; the paper's"
echo "   13x13 needs more than this job's 15 minutes: see docs/results.md)"
echo
echo "== 1/4 planner demos: grid-f ${size}x${size}, 4-way, 10000 episodes (states only)"
"$rilo" demos --env grid-f --size "$size" --moves 4-way --expert planner --episodes 10000 \
  --seed 1 --out "$demos" --force --quiet | tee "$out/demos.txt"
expert_steps=$(awk '/mean actions on success/ {print $NF}' "$out/demos.txt")

train() {  # name, then extra flags
  local name=$1
  shift
  "$rilo" train --env grid-f --size "$size" --moves knight --demos "$demos" --steps "$steps" \
    --seed 1 --out "$out/$name" --force "$@"
}
echo
echo "== 2/4 knight learner, CSD (consecutive states), $steps env steps"
train knight-csd --method csd
echo
echo "== 3/4 knight learner, ATD with self-exploration (RILO), $steps env steps"
train knight-atd-se --method atd --self-explore

echo
echo "== 4/4 evaluation on 1000 fresh maps (seed 12345)"
for name in knight-csd knight-atd-se; do
  "$rilo" eval --policy "$out/$name" --episodes 1000 --expert-moves 4-way | tee "$out/$name-eval.txt"
done

field() {  # eval file, line pattern, field number
  awk -v p="$2" -v n="$3" '$0 ~ p {v = $n; gsub(",", "", v)} END {print (v == "" ? "-" : v)}' "$1"
}
echo
echo "knight learner imitating a 4-way planner expert, grid-f ${size}x${size}, $steps env steps each"
printf '%-16s %9s %16s %16s %14s\n' method success "steps (success)" "knight planner" "4-way expert"
for name in knight-csd knight-atd-se; do
  f="$out/$name-eval.txt"
  printf '%-16s %9s %16s %16s %14s\n' "${name#knight-}" "$(field "$f" '^success rate' 3)" \
    "$(field "$f" '^mean steps on success' 5)" "$(field "$f" '^mean steps on success' 8)" \
    "$expert_steps"
done
echo
echo "The paper: CSD stays under 5% when the action spaces are disjoint; ATD with self-"
echo "exploration reaches the best success rates. The knight's shortest paths are shorter than"
echo "the 4-way expert's, so a learner that only copied the expert could not match the planner."
echo "quickstart done in $((SECONDS - start)) s after the build; runs in $out/"
echo "next: tensorboard --logdir $out, or the study: studies/comparison.sh --help"
