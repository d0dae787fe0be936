#!/usr/bin/env bash
# Trains the dense-reward experts (both maps x four move styles) and evaluates each on 1,000
# fresh maps, greedily and sampled, against the planner's optimum on the same maps.
# Resumable: a cell whose run folder exists continues from its newest checkpoint (a finished
# cell only re-evaluates), so the study can be stopped with Ctrl-C and started again; a folder
# made with another map size, seed or recipe is refused rather than resumed as this cell.
# Keeps each expert's figures in RUNS/experts.tsv and prints the markdown table of every
# expert there, also written to RUNS/experts.md.
set -euo pipefail
cd "$(dirname "$0")/.."
source studies/lib.sh

usage() {
  cat <<'EOF_USAGE'
usage: studies/experts.sh [--steps N] [--size N] [--seed N] [--recipe rilo|paper]
                          [--runs DIR] [--cells "grid-f:4-way grid-p:king ..."]
                          [--episodes N] [--train-flags "FLAGS"] [--rilo PATH] [--quiet]
  --steps N        env-step budget per expert (default 5000000; a finished run is extended)
  --size N         map side (default 13, the paper's)
  --seed N         training seed (default 1)
  --recipe R       rilo (default) or paper (docs/learning.md, "Recipes")
  --runs DIR       where the run folders go (default runs/experts for 13x13, else
                   runs/experts-NxN)
  --cells LIST     env:moves pairs to train (default: all eight)
  --episodes N     evaluation episodes per expert (default 1000)
  --train-flags F  more `rilo train` flags for every new expert (stored in its config)
  --rilo PATH      the rilo binary (default build/bin/rilo)
  --quiet          no training progress display
grid-p trains with 16-episode batches (docs/learning.md, "grid-p needs more updates"). Under
the rilo recipe the grid-p king trains with gamma 0.99 unless --train-flags names --gamma: at
the paper's 0.9 it searched one room of four (27-29% on 3 of 3 seeds at 9x9, 0% and 15% at
13x13), at 0.99 it solved every map (docs/learning.md, "The 9x9 grid-p experts, and the
king's discount"). --recipe paper keeps 0.9.
EOF_USAGE
}

steps=5000000
size=13
seed=1
recipe=rilo
runs=""
cells="grid-f:4-way grid-f:king grid-f:knight grid-f:16-way grid-p:4-way grid-p:king grid-p:knight grid-p:16-way"
episodes=1000
rilo=build/bin/rilo
train_flags=""
quiet=()
while [ $# -gt 0 ]; do
  case "$1" in
    --steps) steps=$2; shift 2 ;;
    --size) size=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --recipe) recipe=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --cells) cells=$2; shift 2 ;;
    --episodes) episodes=$2; shift 2 ;;
    --train-flags) train_flags=$2; shift 2 ;;
    --rilo) rilo=$2; shift 2 ;;
    --quiet) quiet=(--quiet); shift ;;
    -h | --help) usage; exit 0 ;;
    *) echo "experts.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
for n in "$steps" "$size" "$seed" "$episodes"; do
  [[ "$n" =~ ^[0-9]+$ ]] || { echo "experts.sh: '$n' is not a count" >&2; exit 2; }
done
case "$recipe" in
  rilo | paper) ;;
  *) echo "experts.sh: --recipe '$recipe': accepted: rilo, paper" >&2; exit 2 ;;
esac
for cell in $cells; do
  case "${cell%%:*}" in grid-f | grid-p) ;; *)
    echo "experts.sh: --cells '$cell': the env is grid-f or grid-p" >&2; exit 2 ;;
  esac
  case "${cell##*:}" in 4-way | king | knight | 16-way) ;; *)
    echo "experts.sh: --cells '$cell': the moves are 4-way, king, knight or 16-way" >&2; exit 2 ;;
  esac
done
[ -n "$runs" ] || { [ "$size" = 13 ] && runs=runs/experts || runs=runs/experts-${size}x${size}; }
[ -x "$rilo" ] || { echo "experts.sh: no rilo binary at $rilo (run ./deploy/build.sh)" >&2; exit 2; }
mkdir -p "$runs"
tsv="$runs/experts.tsv"
touch "$tsv"

for cell in $cells; do
  env=${cell%%:*}
  moves=${cell##*:}
  out="$runs/$env-$moves"
  echo "== $env $moves, ${size}x${size}, seed $seed, recipe $recipe -> $out ($steps env steps)"
  if [ -f "$out/config.pbtxt" ]; then
    # A folder's name holds neither the size nor the seed nor the recipe: check them.
    have_recipe=$(config_field "$out" recipe)
    for want in "size: $size" "seed: $seed"; do
      if ! grep -qxF "$want" "$out/config.pbtxt"; then
        echo "experts.sh: $out was made with other settings (wants '$want', has" \
          "'$(grep -E "^${want%%:*}:" "$out/config.pbtxt")'); give another --runs" >&2
        exit 2
      fi
    done
    # A stored "" (or none, from before recipes) is rilo.
    if [ "${have_recipe:-rilo}" != "$recipe" ]; then
      echo "experts.sh: $out was made with recipe ${have_recipe:-rilo}, not $recipe; give another --runs" >&2
      exit 2
    fi
    "$rilo" train --resume "$out" --steps "$steps" "${quiet[@]}"
  else
    batch=64
    [ "$env" = grid-p ] && batch=16
    horizon=()
    if [ "$recipe" = rilo ] && [ "$cell" = grid-p:king ] && [[ " $train_flags " != *" --gamma"[\ =]* ]]; then
      horizon=(--gamma 0.99)
    fi
    # shellcheck disable=SC2086 # the extra flags are words to split
    "$rilo" train --recipe "$recipe" --env "$env" --size "$size" --moves "$moves" --reward dense \
      --batch "$batch" --seed "$seed" "${horizon[@]}" $train_flags --steps "$steps" --out "$out" "${quiet[@]}"
  fi
  result=$("$rilo" eval --policy "$out" --episodes "$episodes" --greedy)
  echo "$result"
  read -r success outcomes mean optimum ratio _ < <(eval_fields <<<"$result")
  # Sampled (epsilon 0): a greedy policy stuck between two cells times out; sampling breaks it.
  sampled_result=$("$rilo" eval --policy "$out" --episodes "$episodes")
  echo "$sampled_result"
  read -r sampled _ < <(eval_fields <<<"$sampled_result")
  learned=$(last_metric "$out" env_steps)
  seconds=$(printf '%.0f' "$(last_metric "$out" elapsed_s)")
  cpu=$(cpu_seconds "$out")
  (
    flock 9
    grep -v "^$env	$moves	" "$tsv" >"$tsv.tmp" || true
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$env" "$moves" "$size" "$seed" \
      "$recipe" "$success" "$outcomes" "$sampled" "$mean" "$optimum" "$ratio" "$learned" \
      "$seconds" "$cpu" >>"$tsv.tmp"
    mv "$tsv.tmp" "$tsv"
  ) 9>"$runs/.experts.lock"
done

{
  echo "| env | moves | greedy success | outcomes | sampled success | steps on success | planner | ratio | env steps | train s | CPU s |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|"
  sort -t$'\t' -k1,1 -k2,2 "$tsv" | awk -F'\t' '{
    o = $7; gsub(/_/, " ", o)
    printf "| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", $1, $2, $6, o, $8, $9, $10, $11, $12, $13,
      (NF >= 14 ? $14 : "-")
  }'
  echo
  echo "(studies/experts.sh: ${size}x${size} maps, seed $seed, recipe $recipe, dense reward; eval:"
  echo "$episodes episodes greedy, then sampled, seed 12345; figures from $tsv)"
} | tee "$runs/experts.md"
