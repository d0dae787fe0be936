#!/usr/bin/env bash
# Trains the dense-reward experts (both maps x four move styles) with the default recipe and
# evaluates each on 1,000 fresh maps, greedily and sampled, against the planner's optimum on the
# same maps.
# Resumable: a cell whose run folder exists continues from its newest checkpoint (a finished
# cell only re-evaluates), so the study can be stopped with Ctrl-C and started again.
# Prints a markdown table and writes it to RUNS/experts.md.
set -euo pipefail
cd "$(dirname "$0")/.."
source studies/lib.sh

usage() {
  cat <<'EOF'
usage: studies/experts.sh [--steps N] [--runs DIR] [--cells "grid-f:4-way grid-p:king ..."]
                          [--episodes N] [--rilo PATH]
  --steps N      env-step budget per expert (default 5000000; a finished run is extended)
  --runs DIR     where the run folders go (default runs/experts)
  --cells LIST   env:moves pairs to train (default: all eight)
  --episodes N   evaluation episodes per expert (default 1000)
  --rilo PATH    the rilo binary (default build/bin/rilo)
EOF
}

steps=5000000
runs=runs/experts
cells="grid-f:4-way grid-f:king grid-f:knight grid-f:16-way grid-p:4-way grid-p:king grid-p:knight grid-p:16-way"
episodes=1000
rilo=build/bin/rilo
while [ $# -gt 0 ]; do
  case "$1" in
    --steps) steps=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --cells) cells=$2; shift 2 ;;
    --episodes) episodes=$2; shift 2 ;;
    --rilo) rilo=$2; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    *) echo "experts.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
[[ "$steps" =~ ^[0-9]+$ ]] || { echo "experts.sh: --steps '$steps' is not a count" >&2; exit 2; }
[ -x "$rilo" ] || { echo "experts.sh: no rilo binary at $rilo (run ./deploy/build.sh)" >&2; exit 2; }
mkdir -p "$runs"

rows=()
for cell in $cells; do
  env=${cell%%:*}
  moves=${cell##*:}
  out="$runs/$env-$moves"
  echo "== $env $moves -> $out ($steps env steps)"
  if [ -f "$out/config.pbtxt" ]; then
    "$rilo" train --resume "$out" --steps "$steps"
  else
    # grid-p episodes are ~46 steps long: 16-episode batches give it grid-f's update count per
    # env step, which it needs to learn at all (docs/learning.md).
    batch=64
    [ "$env" = grid-p ] && batch=16
    "$rilo" train --env "$env" --moves "$moves" --reward dense --batch "$batch" --steps "$steps" \
      --out "$out"
  fi
  result=$("$rilo" eval --policy "$out" --episodes "$episodes" --greedy)
  echo "$result"
  read -r success outcomes mean optimum ratio _ < <(eval_fields <<<"$result")
  outcomes=${outcomes//_/ }
  # Sampled (epsilon 0): a greedy policy stuck between two cells times out; sampling breaks it.
  sampled_result=$("$rilo" eval --policy "$out" --episodes "$episodes")
  echo "$sampled_result"
  read -r sampled _ < <(eval_fields <<<"$sampled_result")
  learned=$(last_metric "$out" env_steps)
  seconds=$(last_metric "$out" elapsed_s)
  rows+=("| $env | $moves | $success | $outcomes | $sampled | $mean | $optimum | $ratio | $learned | $(printf '%.0f' "$seconds") |")
done

{
  echo "| env | moves | greedy success | outcomes | sampled success | steps on success | planner | ratio | env steps | train s |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
  printf '%s\n' "${rows[@]}"
  echo
  echo "(studies/experts.sh --steps $steps; eval: $episodes episodes greedy, then sampled, seed 12345)"
} | tee "$runs/experts.md"
