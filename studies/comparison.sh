#!/usr/bin/env bash
# The paper's grid-world comparison (its Table 2 / Figure 3 setting) at a budget of our
# choosing: a 4-way expert's state-only demos, each learner move style, each imitation method,
# without and with self-exploration, on grid-f and grid-p, over seeds. Each cell trains
# `rilo train --demos ... --method M [--self-explore]` on the sparse env reward for a fixed
# env-step budget and is evaluated on 1,000 fresh maps (seed 12345) for success rate, mean
# steps on success against the planner's optimum, and the share of moves outside the 4-way set.
# Resumable: a cell whose run folder exists continues from its newest checkpoint (a finished
# cell only re-evaluates), so the study can be stopped with Ctrl-C and started again; cell
# results are kept in RUNS/cells.tsv and the table is rebuilt from it every time.
# Writes RUNS/results.md (mean and spread over seeds).
# With --slurm it submits the cells that have not finished as one SLURM job array, a cell per
# task (each resumable as above, each rebuilding the table from whatever has finished), and
# returns; run it again after a time limit or a failure to submit what is left.
set -euo pipefail
cd "$(dirname "$0")/.."
source studies/lib.sh

usage() {
  cat <<'EOF'
usage: studies/comparison.sh [--steps N] [--size N] [--maps "grid-f grid-p"]
                             [--learners "4-way king knight 16-way"]
                             [--methods "csd ssd rtgd atd dense sparse"] [--se "off on"]
                             [--seeds "1 2 3"]
                             [--demos-f N] [--demos-p N] [--batch-p N] [--episodes N]
                             [--start-cells paper|left-triangle] [--wall-rule paper|over-walls]
                             [--train-flags "FLAGS"] [--runs DIR] [--rilo PATH]
                             [--slurm [--slurm-args "SBATCH OPTIONS"]] [--cell K] [--table-only]
  --steps N       env steps per learner (default 250000, the quickstart's)
  --size N        map side (default 9; the paper's is 13)
  --maps LIST     maps (default "grid-f grid-p")
  --learners LIST learner move styles (default all four)
  --methods LIST  imitation methods csd ssd rtgd atd, and the references without demos:
                  dense (the dense reward: the paper's upper bound) and sparse (the sparse
                  reward alone, which the paper says fails); default all six
  --se LIST       self-exploration settings, off and/or on (default both)
  --seeds LIST    training seeds (default "1 2")
  --demos-f N     planner demos of the 4-way expert on grid-f (default 10000, the paper's)
  --demos-p N     ... on grid-p (default 1000, the paper's)
  --batch-p N     episodes per learner update on grid-p (default 64, grid-f's; its episodes
                  are longer, so 16 gives it grid-f's updates per env step: docs/learning.md)
  --episodes N    evaluation episodes per cell (default 1000)
  --start-cells R grid-f start cells for demos and learners: paper (default) or
                  left-triangle, the rule the tables in docs/results.md were made under
                  (docs/environments.md)
  --wall-rule R   grid-p learners: paper (default: walls stop knight and 16-way jumps) or
                  over-walls, the rule the tables in docs/results.md were made under (the
                  4-way expert's demos are the same under both)
  --train-flags F more `rilo train` flags for every new cell, e.g. "--disc-channels 16
                  --disc-train-episodes 4" (stored in each cell's config.pbtxt; give each
                  set of flags its own --runs)
  --runs DIR      run folders, demos and tables (default runs/comparison); a cell folder
                  made with another --size, demo count or batch is refused: give each its own
  --rilo PATH     the rilo binary (default build/bin/rilo)
  --slurm         submit the unfinished cells as a SLURM job array (sbatch; one cell per task,
                  2 CPUs each, output in RUNS/slurm/) and return; RUNS must be on a folder
                  every node sees
  --slurm-args A  more sbatch options for the array, e.g. "--partition=cpu --time=12:00:00"
  --cell K        run only the K-th cell of the list (1-based; what each array task does)
  --table-only    rebuild RUNS/results.md from RUNS/cells.tsv and train nothing
The expert is the 4-way shortest-path planner (an optimal 4-way expert; trained grid-p
experts do not reach it yet, see docs/learning.md).
EOF
}

steps=250000
size=9
maps="grid-f grid-p"
learners="4-way king knight 16-way"
methods="csd ssd rtgd atd dense sparse"
se_list="off on"
seeds="1 2"
demos_f=10000
demos_p=1000
batch_p=64
episodes=1000
runs=runs/comparison
rilo=build/bin/rilo
train_flags=""
start_cells=paper
wall_rule=paper
slurm=0 slurm_args="" only_cell="" table_only=0
while [ $# -gt 0 ]; do
  case "$1" in
    --steps) steps=$2; shift 2 ;;
    --size) size=$2; shift 2 ;;
    --maps) maps=$2; shift 2 ;;
    --learners) learners=$2; shift 2 ;;
    --methods) methods=$2; shift 2 ;;
    --se) se_list=$2; shift 2 ;;
    --seeds) seeds=$2; shift 2 ;;
    --demos-f) demos_f=$2; shift 2 ;;
    --demos-p) demos_p=$2; shift 2 ;;
    --batch-p) batch_p=$2; shift 2 ;;
    --episodes) episodes=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --rilo) rilo=$2; shift 2 ;;
    --train-flags) train_flags=$2; shift 2 ;;
    --start-cells) start_cells=$2; shift 2 ;;
    --wall-rule) wall_rule=$2; shift 2 ;;
    --slurm) slurm=1; shift ;;
    --slurm-args) slurm_args=$2; shift 2 ;;
    --cell) only_cell=$2; shift 2 ;;
    --table-only) table_only=1; shift ;;
    -h | --help) usage; exit 0 ;;
    *) echo "comparison.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
case "$start_cells" in
  paper | left-triangle) ;;
  *) echo "comparison.sh: --start-cells '$start_cells': accepted: paper, left-triangle" >&2; exit 2 ;;
esac
case "$wall_rule" in
  paper | over-walls) ;;
  *) echo "comparison.sh: --wall-rule '$wall_rule': accepted: paper, over-walls" >&2; exit 2 ;;
esac
for n in "$steps" "$size" "$demos_f" "$demos_p" "$batch_p" "$episodes" ${only_cell:+"$only_cell"}; do
  [[ "$n" =~ ^[0-9]+$ ]] || { echo "comparison.sh: '$n' is not a count" >&2; exit 2; }
done
for se in $se_list; do
  [[ "$se" == off || "$se" == on ]] || { echo "comparison.sh: --se takes off and/or on, not '$se'" >&2; exit 2; }
done
[ -x "$rilo" ] || { echo "comparison.sh: no rilo binary at $rilo (run ./deploy/build.sh)" >&2; exit 2; }
mkdir -p "$runs"
cells_tsv="$runs/cells.tsv"
touch "$cells_tsv"
# Cells finishing at once (array tasks) take turns at cells.tsv and the table.
lock="$runs/.cells.lock"

for method in $methods; do
  case "$method" in
    csd | ssd | rtgd | atd | dense | sparse) ;;
    *) echo "comparison.sh: unknown method '$method' (csd ssd rtgd atd dense sparse)" >&2; exit 2 ;;
  esac
done
# The references without demos have no self-exploration (nothing to explore from).
se_of() { if [ "$1" = dense ] || [ "$1" = sparse ]; then echo off; else echo "$se_list"; fi; }
# The cells, in the order they run: "map learner method se seed" each.
cells=()
for map in $maps; do for learner in $learners; do for method in $methods; do
  for se in $(se_of "$method"); do for seed in $seeds; do
    cells+=("$map $learner $method $se $seed")
  done; done
done; done; done
total=${#cells[@]}
if [ -n "$only_cell" ] && { [ "$only_cell" -lt 1 ] || [ "$only_cell" -gt "$total" ]; }; then
  echo "comparison.sh: --cell $only_cell is invalid; accepted: 1 to $total (the cells of this list)" >&2
  exit 2
fi
cell_name() { # MAP LEARNER METHOD SE SEED
  local name="$1-$2-$3"
  [ "$4" = on ] && name="$name-se"
  echo "$name-s$5"
}

# --slurm: the unfinished cells as one job array of this script with --cell, and return.
if [ "$slurm" -eq 1 ]; then
  command -v sbatch >/dev/null || { echo "comparison.sh: --slurm needs sbatch on PATH" >&2; exit 2; }
  todo=()
  for ((k = 1; k <= total; k++)); do
    # shellcheck disable=SC2086 # the cell's words
    name=$(cell_name ${cells[k - 1]})
    if grep -q "^$name	" "$cells_tsv" && [ -f "$runs/$name/metrics.csv" ] &&
      [ "$(last_metric "$runs/$name" env_steps)" -ge "$steps" ]; then
      continue
    fi
    todo+=("$k")
  done
  if [ ${#todo[@]} -eq 0 ]; then
    echo "comparison.sh: all $total cells have finished; the table: $runs/results.md"
    exit 0
  fi
  mkdir -p "$runs/slurm"
  here=$(pwd)
  again=("$here/studies/comparison.sh" --steps "$steps" --size "$size" --maps "$maps"
    --learners "$learners" --methods "$methods" --se "$se_list" --seeds "$seeds"
    --demos-f "$demos_f" --demos-p "$demos_p" --batch-p "$batch_p" --episodes "$episodes"
    --start-cells "$start_cells" --wall-rule "$wall_rule" --train-flags "$train_flags" --runs "$(realpath "$runs")" --rilo "$(realpath "$rilo")")
  list=$(IFS=,; echo "${todo[*]}")
  # shellcheck disable=SC2086 # the sbatch options are words to split
  job=$(sbatch --parsable --job-name=rilo-comparison --array="$list" --ntasks=1 --cpus-per-task=2 \
    --chdir="$here" --output="$(realpath "$runs")/slurm/cell-%a.out" $slurm_args \
    --wrap="$(printf '%q ' "${again[@]}") --cell \$SLURM_ARRAY_TASK_ID") || exit 1
  echo "comparison.sh: submitted ${#todo[@]} of $total cells as job array $job (tasks $list);"
  echo "  each cell's output: $runs/slurm/cell-K.out; the table, rebuilt as cells finish:"
  echo "  $runs/results.md; after a time limit or a failure, run this again for what is left"
  exit 0
fi

# demos MAP COUNT: the planner's demos for the map, made once (by whichever cell needs them
# first). grid-f demos under the paper's start cells are named for them; the left triangle's
# keep the name they had before the setting existed, so older run folders stay whole.
demos_of() {
  local suffix=""
  [ "$1" = grid-f ] && [ "$start_cells" = paper ] && suffix="-paper-starts"
  local demos="$runs/demos-$1$size-4way-$2$suffix.tfrecord"
  (
    flock 9
    if [ ! -f "$demos" ]; then
      "$rilo" demos --env "$1" --size "$size" --moves 4-way --expert planner --episodes "$2" \
        --start-cells "$start_cells" --seed 1 --out "$demos.tmp" --force --quiet >&2
      mv "$demos.tmp" "$demos"
    fi
  ) 9>"$demos.lock" || exit 1
  echo "$demos"
}

for ((k = 1; k <= total; k++)); do
  [ "$table_only" -eq 1 ] && break
  [ -n "$only_cell" ] && [ "$k" -ne "$only_cell" ] && continue
  read -r map learner method se seed <<<"${cells[k - 1]}"
  count=$demos_f
  batch=64
  [ "$map" = grid-p ] && count=$demos_p && batch=$batch_p
  demos=$(demos_of "$map" "$count")
  name=$(cell_name "$map" "$learner" "$method" "$se" "$seed")
  flags=(--demos "$demos" --method "$method")
  [ "$method" = dense ] || [ "$method" = sparse ] && flags=(--reward "$method")
  [ "$se" = on ] && flags+=(--self-explore)
  out="$runs/$name"
  echo "== cell $k/$total: $name ($steps env steps)"
  if [ -f "$out/config.pbtxt" ]; then
    # A cell's folder name does not hold the map size, demo count or batch: a folder made
    # with other ones is refused, not resumed as if it were this cell.
    want=("size: $size" "batch_episodes: $batch")
    [ "$method" = dense ] || [ "$method" = sparse ] || want+=("demos: \"$demos\"")
    # Folders from before start_cells existed have no line for it, or "" once resumed: the
    # left triangle.
    have_starts=$(grep -E '^start_cells: ' "$out/config.pbtxt" || echo 'start_cells: ""')
    [ "$have_starts" = 'start_cells: ""' ] && have_starts='start_cells: "left-triangle"'
    if [ "$map" = grid-f ] && [ "$have_starts" != "start_cells: \"$start_cells\"" ]; then
      echo "comparison.sh: $out was made with other settings (wants start cells $start_cells," \
        "has '$have_starts'); give another --runs folder" >&2
      exit 2
    fi
    # ... and none (or "") for the wall rule: over-walls.
    have_walls=$(grep -E '^wall_rule: ' "$out/config.pbtxt" || echo 'wall_rule: ""')
    [ "$have_walls" = 'wall_rule: ""' ] && have_walls='wall_rule: "over-walls"'
    if [ "$map" = grid-p ] && [ "$have_walls" != "wall_rule: \"$wall_rule\"" ]; then
      echo "comparison.sh: $out was made with other settings (wants wall rule $wall_rule," \
        "has '$have_walls'); give another --runs folder" >&2
      exit 2
    fi
    for line in "${want[@]}"; do
      if ! grep -qxF "$line" "$out/config.pbtxt"; then
        echo "comparison.sh: $out was made with other settings (wants '$line', has" \
          "'$(grep -E "^${line%%:*}:" "$out/config.pbtxt")'); give another --runs folder" >&2
        exit 2
      fi
    done
    "$rilo" train --resume "$out" --steps "$steps" --quiet
  else
    # shellcheck disable=SC2086 # the extra flags are words to split
    "$rilo" train --env "$map" --size "$size" --moves "$learner" --batch "$batch" "${flags[@]}" \
      --start-cells "$start_cells" --wall-rule "$wall_rule" $train_flags --steps "$steps" --seed "$seed" --out "$out" --quiet
  fi
  learned=$(last_metric "$out" env_steps)
  if [ "$learned" -lt "$steps" ]; then
    echo "comparison.sh: $out stopped at $learned of $steps env steps; run again to continue" >&2
    exit 1
  fi
  result=$("$rilo" eval --policy "$out" --episodes "$episodes" --expert-moves 4-way)
  read -r success _ mean optimum _ outside < <(eval_fields <<<"$result")
  seconds=$(printf '%.0f' "$(last_metric "$out" elapsed_s)")
  (
    flock 9
    grep -v "^$name	" "$cells_tsv" >"$cells_tsv.tmp" || true
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$name" "$map" "$learner" "$method" \
      "$se" "$seed" "$success" "$mean" "$optimum" "$outside" "$seconds" >>"$cells_tsv.tmp"
    mv "$cells_tsv.tmp" "$cells_tsv"
  ) 9>"$lock"
  echo "   success $success, steps on success $mean (planner $optimum), outside 4-way $outside, $seconds s"
done

# The table, one row per (map, learner, method, se), mean and spread (min-max) over seeds.
table() {
  echo "| map | learner | method | SE | seeds | success mean (min-max) | steps on success | planner | outside 4-way | train s |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
  sort -t$'\t' -k2,2 -k3,3 -k4,4 -k5,5 "$cells_tsv" | awk -F'\t' '
    function flush() {
      if (n == 0) return
      printf "| %s | %s | %s | %s | %d | %.1f%% (%.1f-%.1f) | %s | %s | %s | %.0f |\n", k2, k3, k4, k5, n,
             100 * s / n, 100 * lo, 100 * hi, (ms > 0 ? sprintf("%.2f", m / ms) : "-"),
             (ms > 0 ? sprintf("%.2f", p / ms) : "-"), (xs > 0 ? sprintf("%.3f", x / xs) : "-"), t / n
    }
    {
      key = $2 FS $3 FS $4 FS $5
      if (key != last) { flush(); n = s = m = ms = p = x = xs = t = 0; lo = 1; hi = 0; last = key;
                         k2 = $2; k3 = $3; k4 = $4; k5 = $5 }
      n++; s += $7; if ($7 < lo) lo = $7; if ($7 > hi) hi = $7; t += $11
      if ($8 != "-") { m += $8; p += $9; ms++ }
      if ($10 != "-") { x += $10; xs++ }
    }
    END { flush() }'
  echo
  echo "Success at a glance (mean over seeds, %; - where a cell has not run):"
  echo
  echo "| map | learner | csd | csd-se | ssd | ssd-se | rtgd | rtgd-se | atd | atd-se | dense | sparse |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
  sort -t$'\t' -k2,2 -k3,3 "$cells_tsv" | awk -F'\t' '
    BEGIN { ncols = split("csd csd-se ssd ssd-se rtgd rtgd-se atd atd-se dense sparse", cols, " ") }
    function flush(  i, line) {
      if (row == "") return
      line = "| " row_map " | " row_learner " |"
      for (i = 1; i <= ncols; i++)
        line = line " " (n[cols[i]] > 0 ? sprintf("%.1f", 100 * s[cols[i]] / n[cols[i]]) : "-") " |"
      print line
      delete n; delete s
    }
    {
      if ($2 FS $3 != row) { flush(); row = $2 FS $3; row_map = $2; row_learner = $3 }
      col = $4 ($5 == "on" ? "-se" : ""); n[col]++; s[col] += $7
    }
    END { flush() }'
  echo
  echo "(studies/comparison.sh: 4-way planner expert, ${size}x${size} maps, $steps env steps per"
  echo "cell, sparse env reward + lambda 1 imitation reward, fixed normalization; dense and"
  echo "sparse: no demos, that reward alone; eval on $episodes sampled episodes, seed 12345, a"
  if [ -n "$train_flags" ]; then
    echo "self-exploring policy with tau = 0; grid-f start cells: $start_cells; grid-p wall"
    echo "rule: $wall_rule; train flags: $train_flags)"
  else
    echo "self-exploring policy with tau = 0; grid-f start cells: $start_cells; grid-p wall"
    echo "rule: $wall_rule)"
  fi
}
(
  flock 9
  table >"$runs/results.md.tmp" && mv "$runs/results.md.tmp" "$runs/results.md"
) 9>"$lock"
cat "$runs/results.md"
