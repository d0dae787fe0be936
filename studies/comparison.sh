#!/usr/bin/env bash
# The paper's grid-world comparison (its Table 2 / Figure 3 setting) at a budget of our
# choosing: each expert's state-only demos (an A2C agent trained on the dense reward, as the
# paper's, or the shortest-path planner), each learner move style, each imitation method,
# without and with self-exploration, on grid-f and grid-p, over seeds. Each cell trains
# `rilo train --demos ... --method M [--self-explore]` on the sparse env reward for a fixed
# env-step budget and is evaluated on 1,000 fresh maps (seed 12345) for success rate, mean
# steps on success against the planner's optimum, and the share of moves outside the expert's set.
# With --plateau W a cell trains until its training success over the last W env steps is less
# than 1 point above the W before (the paper's rule, over a window these cores can afford),
# or to --steps; the table says which ended each cell.
# A trained expert that is missing or short of --expert-steps is trained first, by
# studies/experts.sh into --expert-runs (once, by whichever cell needs it first).
# Resumable: a cell whose run folder exists continues from its newest checkpoint (a finished
# cell only re-evaluates), so the study can be stopped with Ctrl-C and started again; cell
# results are kept in RUNS/cells.tsv (their learning curves in RUNS/curves.tsv, for
# studies/figures.sh) and the table is rebuilt from it every time.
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
                             [--expert a2c|planner] [--experts "4-way king knight 16-way"]
                             [--expert-steps N] [--expert-runs DIR] [--plateau W]
                             [--learners "4-way king knight 16-way"]
                             [--methods "csd ssd rtgd atd dense sparse"] [--se "off on"]
                             [--seeds "1 2 3"]
                             [--demos-f N] [--demos-p N] [--batch-p N] [--episodes N]
                             [--start-cells paper|left-triangle] [--wall-rule paper|over-walls]
                             [--train-flags "FLAGS"] [--runs DIR] [--rilo PATH]
                             [--jobs N | --slurm [--slurm-args "SBATCH OPTIONS"] | --cell K]
                             [--table-only]
  --steps N       env steps per learner (default 250000, the quickstart's)
  --plateau W     train each cell a window of W env steps at a time until its training
                  success over the last W is less than 1 point above the W before, or
                  --steps is reached (the cap); default 0: --steps for every cell. The paper
                  stops after 1M episodes without a 1% gain, a window beyond these cores
  --size N        map side (default 9; the paper's is 13)
  --maps LIST     maps (default "grid-f grid-p")
  --expert KIND   a2c (default: the paper's, an agent trained on the dense reward by
                  studies/experts.sh, under the paper's start cells and wall rule) or planner
                  (the shortest paths of the expert's moves; the tables in docs/results.md
                  before 2026-12-17 used the 4-way planner)
  --experts LIST  the experts' move styles (default all four, the paper's Figure 3)
  --expert-steps N  env steps of each trained expert (default 5000000 on 13x13 maps, the
                  experts of docs/learning.md; 3000000 below)
  --expert-runs DIR the trained experts' run folders (default: studies/experts.sh's for the
                  size: runs/experts for 13x13, else runs/experts-NxN), MAP-MOVES each; a
                  folder with policy.pb and config.pbtxt alone is a kept expert, used as
                  it is (studies/kept/README.md)
  --learners LIST learner move styles (default all four)
  --methods LIST  imitation methods csd ssd rtgd atd, and the references without demos:
                  dense (the dense reward: the paper's upper bound) and sparse (the sparse
                  reward alone, which the paper says fails); default all six
  --se LIST       self-exploration settings, off and/or on (default both)
  --seeds LIST    training seeds (default "1 2")
  --demos-f N     demos of each expert on grid-f (default 10000, the paper's)
  --demos-p N     ... on grid-p (default 1000, the paper's)
  --batch-p N     episodes per learner update on grid-p (default 64, grid-f's; its episodes
                  are longer, so 16 gives it grid-f's updates per env step: docs/learning.md)
  --episodes N    evaluation episodes per cell (default 1000)
  --start-cells R grid-f start cells for demos and learners: paper (default) or
                  left-triangle, the rule the older tables in docs/results.md were made
                  under (docs/environments.md; with --expert planner only)
  --wall-rule R   grid-p learners: paper (default: walls stop knight and 16-way jumps) or
                  over-walls, the rule the older tables in docs/results.md were made under
                  (with --expert planner only)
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
  --jobs N        run N cells at once on this machine (default 1): N workers, each taking the
                  next cell that no other holds and that has not finished; each cell's output
                  goes to RUNS/jobs/CELL.out, and one line per cell here. Ctrl-C or
                  SIGTERM stops every worker's cell after its checkpoint; run again to go on
  --table-only    rebuild RUNS/results.md from RUNS/cells.tsv and train nothing
A cell with a row in RUNS/cells.tsv and no run folder counts as finished: a study carried to
another machine goes on with RUNS/cells.tsv (and the experts' folders) alone.
EOF
}

steps=250000
size=9
maps="grid-f grid-p"
expert_kind=a2c
experts="4-way king knight 16-way"
expert_steps=""
expert_runs=""
plateau=0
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
slurm=0 slurm_args="" only_cell="" table_only=0 jobs=1
while [ $# -gt 0 ]; do
  case "$1" in
    --steps) steps=$2; shift 2 ;;
    --size) size=$2; shift 2 ;;
    --maps) maps=$2; shift 2 ;;
    --expert) expert_kind=$2; shift 2 ;;
    --experts) experts=$2; shift 2 ;;
    --expert-steps) expert_steps=$2; shift 2 ;;
    --expert-runs) expert_runs=$2; shift 2 ;;
    --plateau) plateau=$2; shift 2 ;;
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
    --jobs) jobs=$2; shift 2 ;;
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
case "$expert_kind" in
  a2c | planner) ;;
  *) echo "comparison.sh: --expert '$expert_kind': accepted: a2c, planner" >&2; exit 2 ;;
esac
if [ "$expert_kind" = a2c ] && { [ "$start_cells" != paper ] || [ "$wall_rule" != paper ]; }; then
  echo "comparison.sh: --start-cells $start_cells / --wall-rule $wall_rule: the trained experts" \
    "are made under the paper's rules; give --expert planner for the older ones" >&2
  exit 2
fi
for moves in $experts $learners; do
  case "$moves" in
    4-way | king | knight | 16-way) ;;
    *) echo "comparison.sh: unknown move style '$moves' (4-way king knight 16-way)" >&2; exit 2 ;;
  esac
done
if [ -z "$expert_steps" ]; then
  # 9x9: the grid-f 4-way expert reached 87.3% greedy at 1M and 97.3% at 3M (docs/learning.md).
  expert_steps=3000000
  [ "$size" -ge 13 ] 2>/dev/null && expert_steps=5000000
fi
for n in "$steps" "$size" "$demos_f" "$demos_p" "$batch_p" "$episodes" "$expert_steps" "$plateau" ${only_cell:+"$only_cell"}; do
  [[ "$n" =~ ^[0-9]+$ ]] || { echo "comparison.sh: '$n' is not a count" >&2; exit 2; }
done
for seed in $seeds; do
  [[ "$seed" =~ ^[0-9]+$ ]] || {
    echo "comparison.sh: --seeds '$seeds': '$seed' is not a seed; give whole numbers separated by spaces (\"1 2 3\")" >&2
    exit 2
  }
done
[ -n "${seeds// /}" ] || { echo "comparison.sh: --seeds is empty; give whole numbers separated by spaces (\"1 2 3\")" >&2; exit 2; }
for se in $se_list; do
  [[ "$se" == off || "$se" == on ]] || { echo "comparison.sh: --se takes off and/or on, not '$se'" >&2; exit 2; }
done
[[ "$jobs" =~ ^[0-9]+$ ]] && [ "$jobs" -ge 1 ] ||
  { echo "comparison.sh: --jobs '$jobs': accepted: a whole number of cells at once, 1 or more" >&2; exit 2; }
if [ "$jobs" -gt 1 ] && { [ "$slurm" -eq 1 ] || [ -n "$only_cell" ]; }; then
  echo "comparison.sh: --jobs $jobs runs the cells on this machine; --slurm and --cell pick" \
    "other ways: give one of them" >&2
  exit 2
fi
[ -x "$rilo" ] || { echo "comparison.sh: no rilo binary at $rilo (run ./deploy/build.sh)" >&2; exit 2; }
[ -n "$expert_runs" ] || { [ "$size" = 13 ] && expert_runs=runs/experts || expert_runs=runs/experts-${size}x${size}; }
mkdir -p "$runs"
cells_tsv="$runs/cells.tsv"
touch "$cells_tsv"
curves_tsv="$runs/curves.tsv"
touch "$curves_tsv"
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
# The cells, in the order they run: "map expert learner method se seed" each. The references
# without demos do not depend on the expert: they run once per learner, under the first expert.
cells=()
for map in $maps; do for expert in $experts; do for learner in $learners; do
  for method in $methods; do
    if { [ "$method" = dense ] || [ "$method" = sparse ]; } && [ "$expert" != "${experts%% *}" ]; then
      continue
    fi
    for se in $(se_of "$method"); do for seed in $seeds; do
      cells+=("$map $expert $learner $method $se $seed")
    done; done
  done
done; done; done
total=${#cells[@]}
if [ -n "$only_cell" ] && { [ "$only_cell" -lt 1 ] || [ "$only_cell" -gt "$total" ]; }; then
  echo "comparison.sh: --cell $only_cell is invalid; accepted: 1 to $total (the cells of this list)" >&2
  exit 2
fi
# A cell's folder: MAP-LEARNER-METHOD[-se]-sSEED for the 4-way planner (the names the older
# tables were made with) and the references, MAP-KIND-EXPERT-to-LEARNER-... otherwise.
cell_name() { # MAP EXPERT LEARNER METHOD SE SEED
  local name="$1-$3-$4"
  if [ "$4" != dense ] && [ "$4" != sparse ] && { [ "$expert_kind" != planner ] || [ "$2" != 4-way ]; }; then
    name="$1-$expert_kind-$2-to-$3-$4"
  fi
  [ "$5" = on ] && name="$name-se"
  echo "$name-s$6"
}
# cells.tsv rows without the 12th column (the expert) were made with the 4-way planner.
expert_label() { [ "$1" = dense ] || [ "$1" = sparse ] && echo "-" || echo "$expert_kind:$2"; }

# This study's settings as this script's arguments, for --slurm's array tasks and --jobs'
# workers to add --cell to.
here=$(pwd)
again=("$here/studies/comparison.sh" --steps "$steps" --size "$size" --maps "$maps"
  --expert "$expert_kind" --experts "$experts" --expert-steps "$expert_steps"
  --expert-runs "$(realpath -m "$expert_runs")" --plateau "$plateau" --learners "$learners" --methods "$methods" --se "$se_list" --seeds "$seeds"
  --demos-f "$demos_f" --demos-p "$demos_p" --batch-p "$batch_p" --episodes "$episodes"
  --start-cells "$start_cells" --wall-rule "$wall_rule" --train-flags "$train_flags" --runs "$(realpath "$runs")" --rilo "$(realpath "$rilo")")

# stop_reason RUN: why the cell is done ("cap", or "plateau" with the gain), or nothing when it
# should train on.
stop_reason() {
  [ -f "$1/metrics.csv" ] || return 0
  local learned gain
  learned=$(last_metric "$1" env_steps)
  if [ "$learned" -ge "$steps" ]; then
    echo cap
  elif [ "$plateau" -gt 0 ] && [ "$learned" -ge $((2 * plateau)) ]; then
    gain=$(window_gain "$1" "$plateau")
    if awk -v g="$gain" 'BEGIN {exit !(g < 1)}'; then echo "plateau (gain $gain points)"; fi
  fi
}
# cell_finished NAME: the cell has its row, and its run has stopped (by the cap or the plateau
# rule) or its folder is elsewhere (a study carried to another machine). --slurm submits,
# and --jobs' workers take, only the cells for which it fails.
cell_finished() {
  has_row "$cells_tsv" "$1" && { [ ! -d "$runs/$1" ] || [ -n "$(stop_reason "$runs/$1")" ]; }
}

# --slurm: the unfinished cells as one job array of this script with --cell, and return.
if [ "$slurm" -eq 1 ]; then
  command -v sbatch >/dev/null || { echo "comparison.sh: --slurm needs sbatch on PATH" >&2; exit 2; }
  todo=()
  for ((k = 1; k <= total; k++)); do
    # shellcheck disable=SC2086 # the cell's words
    name=$(cell_name ${cells[k - 1]})
    cell_finished "$name" || todo+=("$k")
  done
  if [ ${#todo[@]} -eq 0 ]; then
    echo "comparison.sh: all $total cells have finished; the table: $runs/results.md"
    exit 0
  fi
  mkdir -p "$runs/slurm"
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

# next_target RUN [EXTRA]: the env steps to train RUN to next (a new cell: ""): --steps, or with
# --plateau two windows first and one more at a time after; EXTRA 0 gives the target the run
# last trained to.
next_target() {
  local learned=0 target
  [ -n "$1" ] && [ -f "$1/metrics.csv" ] && learned=$(last_metric "$1" env_steps)
  if [ "$plateau" -eq 0 ]; then
    target=$steps
  elif [ "${2:-1}" = 0 ]; then
    target=$(( learned < 2 * plateau ? 2 * plateau : learned ))
  else
    target=$(( learned < 2 * plateau ? 2 * plateau : learned + plateau ))
  fi
  echo $(( target > steps ? steps : target ))
}

# The trained expert MAP MOVES: its folder, trained first (studies/experts.sh) where it is
# missing or short of --expert-steps, once, by whichever cell needs it first.
expert_of() {
  local folder="$expert_runs/$1-$2"
  # A kept expert (policy.pb and config.pbtxt without the run's metrics) is used as it is.
  if [ -f "$folder/policy.pb" ] && [ ! -f "$folder/metrics.csv" ]; then
    echo "$folder"
    return
  fi
  # A kept config whose snapshot stayed behind (git keeps only configs: studies/kept/README.md).
  if [ -f "$folder/config.pbtxt" ] && [ ! -f "$folder/metrics.csv" ]; then
    echo "comparison.sh: $folder holds config.pbtxt but no policy.pb (a kept expert without" \
      "its snapshot): copy the snapshot in (cp EXPERT_RUN/policy.pb $folder/), or train the" \
      "expert into another --expert-runs" >&2
    exit 2
  fi
  mkdir -p "$expert_runs"
  (
    flock 9
    if [ ! -f "$folder/metrics.csv" ] || [ "$(last_metric "$folder" env_steps)" -lt "$expert_steps" ]; then
      echo "   training the $1 $2 expert first ($expert_steps env steps, $folder)" >&2
      studies/experts.sh --size "$size" --cells "$1:$2" --runs "$expert_runs" \
        --steps "$expert_steps" --rilo "$rilo" --quiet >&2
    fi
  ) 9>"$expert_runs/.$1-$2.lock" || exit 1
  echo "$folder"
}

# demos MAP MOVES COUNT: the expert's demos for the map, made once (by whichever cell needs
# them first). The 4-way planner's grid-f demos under the paper's start cells are named for
# them; the left triangle's keep the name they had before the setting existed, so older run
# folders stay whole. A trained expert's demos hold its failures too (the paper's experts
# were agents, not planners); DEMOS.txt keeps `rilo demos`'s summary of them.
demos_of() {
  local demos
  if [ "$expert_kind" = planner ]; then
    local suffix=""
    [ "$1" = grid-f ] && [ "$start_cells" = paper ] && suffix="-paper-starts"
    local style=${2//-/}
    demos="$runs/demos-$1$size-$style-$3$suffix.tfrecord"
  else
    demos="$runs/demos-$1$size-a2c-$2-$3.tfrecord"
  fi
  # The subshell's status is tested (`|| exit 1`), which turns errexit off inside it: each
  # step that can fail says so itself, or a failed `rilo demos` would leave its partial log
  # in place as the demos.
  (
    flock 9
    if [ ! -f "$demos" ]; then
      if [ "$expert_kind" = planner ]; then
        "$rilo" demos --env "$1" --size "$size" --moves "$2" --expert planner --episodes "$3" \
          --start-cells "$start_cells" --seed 1 --out "$demos.tmp" --force --quiet >"$demos.txt" ||
          { rm -f "$demos.tmp"; exit 1; }
      else
        local expert
        expert=$(expert_of "$1" "$2") || exit 1
        "$rilo" demos --expert "$expert" --episodes "$3" --seed 1 --out "$demos.tmp" --force \
          --quiet >"$demos.txt" || { rm -f "$demos.tmp"; exit 1; }
        # The paper's experts solve their task; say so when this one falls short of the targets
        # (docs/learning.md: 95% on grid-f, 90% on grid-p).
        local rate target=0.95
        [ "$1" = grid-p ] && target=0.90
        rate=$(awk '/^success rate/ {print $3}' "$demos.txt")
        if awk -v r="$rate" -v t="$target" 'BEGIN {exit !(r < t)}'; then
          echo "comparison.sh: warning: the $1 $2 expert ($expert) reached the goal in only" \
            "$rate of its demos (target $target); its failures are in the demos too" >&2
        fi
      fi
      mv "$demos.tmp" "$demos" || exit 1
      local summary
      summary=$(<"$demos.txt")
      printf '%s\n' "${summary//"$demos.tmp"/"$demos"}" >"$demos.txt"  # the name it has now
    fi
  ) 9>"$demos.lock" || exit 1
  echo "$demos"
}

# --jobs N: N workers, each in a process group of its own (one signal stops a worker's whole
# cell, and waiting for its rilo to save is waiting for the group to empty). Each goes down
# the list and runs, as this script with --cell, the next cell whose lock
# (RUNS/.cell-NAME.lock) it gets and that has no row yet (or a row and a run that has not
# stopped). A worker stops at its first failed cell; the others go on down the list.
if [ "$jobs" -gt 1 ] && [ "$table_only" -eq 0 ]; then
  mkdir -p "$runs/jobs"
  worker() { # W
    local k name log rc
    for ((k = 1; k <= total; k++)); do
      # shellcheck disable=SC2086 # the cell's words
      name=$(cell_name ${cells[k - 1]})
      log="$runs/jobs/$name.out"  # appended to: a resumed cell's earlier output stays
      rc=0
      (
        flock -n 9 || exit 201     # another worker holds it
        cell_finished "$name" && exit 202
        echo "== cell $k/$total: $name: started by worker $1 ($log)"
        echo "== $(date '+%F %T'): cell $k/$total, worker $1" >>"$log"
        "${again[@]}" --cell "$k" >>"$log" 2>&1
      ) 9>"$runs/.cell-$name.lock" || rc=$?
      case $rc in
        0) echo "== cell $k/$total: $name: done ($(grep -h '^   success' "$log" | tail -n 1 |
             sed 's/^   //; s/,.*//'))" ;;
        201 | 202) ;;
        *)
          echo "comparison.sh: cell $k/$total ($name) failed (exit $rc); worker $1 stops." \
            "Its output, $log, ends:" >&2
          tail -5 "$log" | sed 's/^/  /' >&2
          return 1 ;;
      esac
    done
  }
  echo "comparison.sh: $total cells, $jobs at once (each cell's output in $runs/jobs/)"
  workers=()
  stopped=0
  trap 'stopped=1; for p in "${workers[@]}"; do kill -TERM -- "-$p" 2>/dev/null || true; done' INT TERM
  set -m  # each worker in a process group of its own
  for ((w = 1; w <= jobs; w++)); do
    worker "$w" &
    workers+=("$!")
  done
  set +m
  failed=0
  for p in "${workers[@]}"; do
    rc=0
    wait "$p" || rc=$?
    # A signal's trap ends the wait before the worker does: wait on.
    while kill -0 "$p" 2>/dev/null; do rc=0; wait "$p" || rc=$?; done
    [ "$rc" -eq 0 ] || failed=1
  done
  trap - INT TERM
  if [ "$stopped" -eq 1 ]; then
    # The scripts die at once; a rilo that was training saves its checkpoint first.
    for p in "${workers[@]}"; do
      while kill -0 -- "-$p" 2>/dev/null; do sleep 0.2; done
    done
    echo "comparison.sh: stopped; each cell that was running kept its checkpoint: run again to go on" >&2
    exit 130
  fi
  [ "$failed" -eq 0 ] || exit 1
  table_only=1  # every cell has its row: the table below
fi

for ((k = 1; k <= total; k++)); do
  [ "$table_only" -eq 1 ] && break
  [ -n "$only_cell" ] && [ "$k" -ne "$only_cell" ] && continue
  read -r map expert learner method se seed <<<"${cells[k - 1]}"
  count=$demos_f
  batch=64
  [ "$map" = grid-p ] && count=$demos_p && batch=$batch_p
  name=$(cell_name "$map" "$expert" "$learner" "$method" "$se" "$seed")
  out="$runs/$name"
  if [ ! -d "$out" ] && has_row "$cells_tsv" "$name"; then
    echo "== cell $k/$total: $name: finished earlier (its row is in $cells_tsv, its folder is elsewhere)"
    continue
  fi
  if [ "$method" = dense ] || [ "$method" = sparse ]; then
    flags=(--reward "$method")
  else
    demos=$(demos_of "$map" "$expert" "$count")
    flags=(--demos "$demos" --method "$method")
  fi
  [ "$se" = on ] && flags+=(--self-explore)
  echo "== cell $k/$total: $name ($steps env steps)"
  if [ -f "$out/config.pbtxt" ]; then
    # A cell's folder name does not hold the map size, demo count or batch: a folder made
    # with other ones is refused, not resumed as if it were this cell.
    want=("size: $size" "batch_episodes: $batch")
    # rilo train stores the demos' absolute path (older folders: the path as given).
    if [ "$method" != dense ] && [ "$method" != sparse ]; then
      have_demos=$(config_field "$out" demos)
      if [ "$(realpath -m "$have_demos")" != "$(realpath -m "$demos")" ]; then
        echo "comparison.sh: $out was made with other settings (wants demos $demos, has" \
          "'$have_demos'); give another --runs folder" >&2
        exit 2
      fi
    fi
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
    stop=$(stop_reason "$out")
    [ -n "$stop" ] || "$rilo" train --resume "$out" --steps "$(next_target "$out")" --quiet
  else
    # shellcheck disable=SC2086 # the extra flags are words to split
    "$rilo" train --env "$map" --size "$size" --moves "$learner" --batch "$batch" "${flags[@]}" \
      --start-cells "$start_cells" --wall-rule "$wall_rule" $train_flags --steps "$(next_target "")" \
      --seed "$seed" --out "$out" --quiet
  fi
  # With --plateau, train on a window at a time until the gain stops (or the cap).
  while stop=$(stop_reason "$out") && [ -z "$stop" ]; do
    learned=$(last_metric "$out" env_steps)
    if [ "$learned" -lt "$(next_target "$out" 0)" ]; then
      echo "comparison.sh: $out stopped at $learned env steps, short of its target; run again to continue" >&2
      exit 1
    fi
    "$rilo" train --resume "$out" --steps "$(next_target "$out")" --quiet
  done
  learned=$(last_metric "$out" env_steps)
  # A trained expert also plays the learner's eval maps: claim 4 compares the learner's steps
  # with the expert's where both reached the goal.
  against=()
  if [ "$expert_kind" = a2c ] && [ "$method" != dense ] && [ "$method" != sparse ]; then
    against=(--against "$expert_runs/$map-$expert")
  fi
  result=$("$rilo" eval --policy "$out" --episodes "$episodes" --expert-moves "$expert" \
    "${against[@]}" --quiet)
  read -r success _ mean optimum _ outside both mine theirs < <(eval_fields <<<"$result")
  seconds=$(printf '%.0f' "$(last_metric "$out" elapsed_s)")
  cpu=$(cpu_seconds "$out")
  (
    flock 9
    grep -v "^$name	" "$cells_tsv" >"$cells_tsv.tmp" || true
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$name" "$map" "$learner" "$method" \
      "$se" "$seed" "$success" "$mean" "$optimum" "$outside" "$seconds" \
      "$(expert_label "$method" "$expert")" "$both" "$mine" "$theirs" "$learned" "${stop%% *}" "$cpu" \
      >>"$cells_tsv.tmp"
    mv "$cells_tsv.tmp" "$cells_tsv"
    # The learning curve in 50 spans of the budget (the same spans for every seed, so that
    # studies/figures.sh can average them), for studies/figures.sh.
    grep -v "^$name	" "$curves_tsv" >"$curves_tsv.tmp" || true
    curve_rows "$out" "$name" "$steps" 50 >>"$curves_tsv.tmp"
    mv "$curves_tsv.tmp" "$curves_tsv"
  ) 9>"$lock"
  echo "   success $success, steps on success $mean (planner $optimum), outside $expert $outside," \
    "where the expert also solved ($both maps): $mine against its $theirs, $seconds s" \
    "(CPU $cpu s), $learned env steps (ended by $stop)"
done

# The table, one row per (map, expert, learner, method, se), mean and spread (min-max) over
# seeds; the references (expert "-") first.
table() {
  echo "| map | expert | learner | method | SE | seeds | success mean (min-max) | steps on success | planner | outside expert's moves | steps where the expert also solved: learner / expert | env steps (min-max), ended by | train s | CPU s |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
  cells_rows "$cells_tsv" | sort -t$'\t' -k2,2 -k12,12 -k3,3 -k4,4 -k5,5 | awk -F'\t' '
    function flush() {
      if (n == 0) return
      printf "| %s | %s | %s | %s | %s | %d | %.1f%% (%.1f-%.1f) | %s | %s | %s | %s | %s | %.0f | %s |\n", k2, k12, k3, k4, k5, n,
             100 * s / n, 100 * lo, 100 * hi, (ms > 0 ? sprintf("%.2f", m / ms) : "-"),
             (ms > 0 ? sprintf("%.2f", p / ms) : "-"), (xs > 0 ? sprintf("%.3f", x / xs) : "-"),
             (bs > 0 ? sprintf("%.2f / %.2f (%d maps)", bm / bs, bt / bs, bn / bs) : "-"),
             (es > 0 ? sprintf("%.2fM-%.2fM, %s", elo / 1e6, ehi / 1e6, ended) : "-"), t / n,
             (cs > 0 ? sprintf("%.0f", c / cs) (cs < n ? sprintf(" (%d of %d)", cs, n) : "") : "-")
    }
    {
      key = $2 FS $12 FS $3 FS $4 FS $5
      if (key != last) { flush(); n = s = m = ms = p = x = xs = t = bs = bm = bt = bn = es = c = cs = 0; lo = 1; hi = 0;
                         ended = ""; delete why; last = key;
                         k2 = $2; k12 = $12; k3 = $3; k4 = $4; k5 = $5 }
      n++; s += $7; if ($7 < lo) lo = $7; if ($7 > hi) hi = $7; t += $11
      if ($8 != "-") { m += $8; p += $9; ms++ }
      if ($10 != "-") { x += $10; xs++ }
      if ($13 != "" && $14 != "-") { bn += $13; bm += $14; bt += $15; bs++ }
      if ($18 != "" && $18 != "-") { c += $18; cs++ }
      if ($16 != "") {
        if (es == 0 || $16 < elo) elo = $16; if (es == 0 || $16 > ehi) ehi = $16; es++
        why[$17]++; ended = ""; for (w in why) ended = ended (ended == "" ? "" : ", ") w " " why[w]
      }
    }
    END { flush() }'
  echo
  echo "Success at a glance (mean over seeds, %; - where a cell has not run; dense and sparse do"
  echo "not depend on the expert):"
  echo
  echo "| map | expert | learner | csd | csd-se | ssd | ssd-se | rtgd | rtgd-se | atd | atd-se | dense | sparse |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
  cells_rows "$cells_tsv" | awk -F'\t' '
    BEGIN { ncols = split("csd csd-se ssd ssd-se rtgd rtgd-se atd atd-se dense sparse", cols, " ") }
    {
      col = $4 ($5 == "on" ? "-se" : "")
      if ($12 == "-") { rn[$2 FS $3 FS col]++; rs[$2 FS $3 FS col] += $7; next }
      row = $2 FS $12 FS $3; rows[row] = 1; n[row FS col]++; s[row FS col] += $7
    }
    END {
      for (row in rows) {
        split(row, f, FS); line = "| " f[1] " | " f[2] " | " f[3] " |"
        for (i = 1; i <= ncols; i++) {
          c = cols[i]; ref = f[1] FS f[3] FS c
          if (c == "dense" || c == "sparse")
            v = (rn[ref] > 0 ? sprintf("%.1f", 100 * rs[ref] / rn[ref]) : "-")
          else
            v = (n[row FS c] > 0 ? sprintf("%.1f", 100 * s[row FS c] / n[row FS c]) : "-")
          line = line " " v " |"
        }
        print line
      }
    }' | sort
  local demos_summaries=("$runs"/demos-*.tfrecord.txt)
  if [ -f "${demos_summaries[0]}" ]; then
    echo
    echo "The experts' demos (\`rilo demos\`'s summary of each file):"
    echo
    for f in "${demos_summaries[@]}"; do
      echo "- $(basename "${f%.txt}"): $(grep -h '^success rate' "$f")"
    done
  fi
  echo
  local budget="$steps env steps per cell"
  [ "$plateau" -gt 0 ] && budget="cells to a 1-point plateau over $plateau env steps, capped at $steps"
  echo "(studies/comparison.sh: $expert_kind experts, ${size}x${size} maps, $budget,"
  echo "sparse env reward + lambda 1 imitation reward, fixed normalization; dense and"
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
