#!/usr/bin/env bash
# The paper's ViZDoom comparison (section 4.3) on doom-myway: trains the `single` expert on the
# dense spawn with the dense reward, records its demos (states only; from its own spawn or,
# with --demo-spawn sparse, from the learners'), then for each learner
# action space on the sparse spawn trains every method with and without self-exploration and
# the plain sparse-reward baseline (no demos), and evaluates each: success rate, mean actions
# on success, and mean actions over all episodes (a timeout counted with its 525 actions, as
# the paper counts its 2100 tics), once as the policy chooses and once with the random actions
# it trained with (its config's epsilon, 0.05 by default: some policies reach the vest only
# when those unstick them).
# Resumable: a run folder that exists continues from its newest checkpoint (a finished one
# only re-evaluates), so the study can be stopped with Ctrl-C and started again; a folder made
# with another seed is refused. A cell with a row in RUNS/cells.tsv and no run folder counts
# as finished, and an expert with its row and its demos log but no folder is not trained
# again: a study carried to another machine goes on from RUNS/cells.tsv and the demos alone
# (studies/kept/doom/). Keeps every cell's figures in RUNS/cells.tsv and prints the
# markdown table of all of them, also written to RUNS/doom.md.
set -euo pipefail
cd "$(dirname "$0")/.."
source studies/lib.sh

usage() {
  cat <<'EOF_USAGE'
usage: studies/doom.sh [--expert-steps N] [--steps N] [--seeds "1 2 ..."]
                       [--learners "single multi right"] [--methods "csd ssd rtgd atd"]
                       [--se both|on|off] [--no-baseline] [--demos N]
                       [--demo-spawn dense|sparse] [--episodes N]
                       [--runs DIR] [--train-flags "FLAGS"] [--rilo PATH] [--quiet]
                       [--table-only]
  --expert-steps N  env steps of the dense-spawn expert (default 1500000; a finished run
                    is extended)
  --steps N         env steps per learner cell (default 2000000)
  --seeds LIST      learner seeds (default 1); the expert and its demos are seed 1's
  --learners LIST   learner action spaces (default: single multi right)
  --methods LIST    discriminator inputs (default: csd ssd rtgd atd)
  --se MODE         self-exploration: both (default), on or off
  --no-baseline     leave out the sparse-reward runs without demos
  --demos N         expert episodes recorded (default 30, the paper's)
  --demo-spawn S    where the expert's demos start: dense (default, its own spawn) or sparse
                    (the learners'; the paper does not say which); a cell folder made with
                    the other demos is refused
  --episodes N      evaluation episodes per run and epsilon (default 300)
  --runs DIR        where the run folders go (default runs/doom)
  --train-flags F   more `rilo train` flags for every new run (stored in its config)
  --rilo PATH       the rilo binary (default build/bin/rilo)
  --quiet           no training progress display
  --table-only      rebuild RUNS/doom.md from RUNS/cells.tsv; trains and plays nothing
A cell with a row in RUNS/cells.tsv and no run folder counts as finished; so does the expert
when RUNS/demos-N.tfrecord is there too (studies/kept/doom/ holds both for this study).
EOF_USAGE
}

expert_steps=1500000
steps=2000000
seeds=1
learners="single multi right"
methods="csd ssd rtgd atd"
se=both
baseline=1
demos=30
demo_spawn=dense
episodes=300
runs=runs/doom
train_flags=""
rilo=build/bin/rilo
quiet=()
table_only=0
while [ $# -gt 0 ]; do
  case "$1" in
    --expert-steps) expert_steps=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --seeds) seeds=$2; shift 2 ;;
    --learners) learners=$2; shift 2 ;;
    --methods) methods=$2; shift 2 ;;
    --se) se=$2; shift 2 ;;
    --no-baseline) baseline=0; shift ;;
    --demos) demos=$2; shift 2 ;;
    --demo-spawn) demo_spawn=$2; shift 2 ;;
    --episodes) episodes=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --train-flags) train_flags=$2; shift 2 ;;
    --rilo) rilo=$2; shift 2 ;;
    --quiet) quiet=(--quiet); shift ;;
    --table-only) table_only=1; shift ;;
    -h | --help) usage; exit 0 ;;
    *) echo "doom.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
refuse() { echo "doom.sh: $*" >&2; exit 2; }
for n in "$expert_steps" "$steps" "$demos" "$episodes" $seeds; do
  [[ "$n" =~ ^[0-9]+$ ]] || refuse "'$n' is not a count"
done
[ -n "$seeds" ] || refuse "--seeds is empty"
for l in $learners; do
  case "$l" in single | multi | right) ;; *) refuse "--learners '$l': accepted: single, multi, right" ;; esac
done
for m in $methods; do
  case "$m" in csd | ssd | rtgd | atd) ;; *) refuse "--methods '$m': accepted: csd, ssd, rtgd, atd" ;; esac
done
case "$demo_spawn" in dense | sparse) ;; *) refuse "--demo-spawn '$demo_spawn': accepted: dense, sparse" ;; esac
case "$se" in both) se_modes="off on" ;; on | off) se_modes=$se ;; *)
  refuse "--se '$se': accepted: both, on, off" ;;
esac
tsv="$runs/cells.tsv"
if [ "$table_only" = 1 ]; then
  [ -s "$tsv" ] || refuse "--table-only: $tsv is missing or empty (no cell has finished there)"
else
  [ -x "$rilo" ] || refuse "no rilo binary at $rilo (run ./deploy/build.sh)"
  mkdir -p "$runs"
  touch "$tsv"
fi

# check_seed DIR SEED: refuses a run folder made with another seed.
check_seed() {
  [ ! -f "$1/config.pbtxt" ] || grep -qxF "seed: $2" "$1/config.pbtxt" ||
    refuse "$1 was made with another seed ('$(grep -E '^seed:' "$1/config.pbtxt")'); give another --runs"
}

# train DIR SEED BUDGET FLAGS...: a new doom-myway run, or the folder's run resumed to BUDGET.
train() {
  local dir=$1 seed=$2 budget=$3
  shift 3
  check_seed "$dir" "$seed"
  if [ -f "$dir/config.pbtxt" ]; then
    "$rilo" train --resume "$dir" --steps "$budget" "${quiet[@]}"
  else
    # shellcheck disable=SC2086 # the extra flags are words to split
    "$rilo" train --env doom-myway --seed "$seed" "$@" $train_flags --steps "$budget" \
      --out "$dir" "${quiet[@]}"
  fi
}

# play_policy DIR EPSILON: `rilo eval` of the run's policy on its own spawn, echoed; sets
# played="success outcomes actions-on-success actions-over-all". Not called in $(...): errexit
# does not reach into a command substitution, and a failed eval must stop the study.
play_policy() {
  local result all success outcomes on_success
  result=$("$rilo" eval --policy "$1" --episodes "$episodes" --epsilon "$2" --quiet)
  echo "$result"
  all=$(sed -n 's/^mean steps over all episodes \([0-9.]*\).*/\1/p' <<<"$result")
  read -r success outcomes on_success _ < <(eval_fields <<<"$result")
  played="$success $outcomes $on_success ${all:--}"
}

# evaluate NAME DIR LEARNER METHOD SE SEED: plays the run's policy without random actions and
# with its training's epsilon, and keeps its row in cells.tsv (columns 12-14: the second play).
evaluate() {
  local name=$1 dir=$2
  local epsilon plain random
  epsilon=$(config_field "$dir" epsilon)
  play_policy "$dir" 0
  plain=$played
  play_policy "$dir" "${epsilon:-0.05}"
  random=$played
  read -r success outcomes on_success all <<<"$plain"
  read -r e_success _ e_on_success e_all <<<"$random"
  (
    flock 9
    grep -v "^$name	" "$tsv" >"$tsv.tmp" || true
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$name" "$3" "$4" "$5" "$6" \
      "$success" "$outcomes" "$on_success" "$all" "$(last_metric "$dir" env_steps)" \
      "$(printf '%.0f' "$(last_metric "$dir" elapsed_s)")" "$e_success" "$e_on_success" "$e_all" \
      >>"$tsv.tmp"
    mv "$tsv.tmp" "$tsv"
  ) 9>"$runs/.cells.lock"
}

# write_tables: RUNS/doom.md (printed too) from RUNS/cells.tsv: every row, then the paper's
# table (learners by method and SE).
write_tables() {
  {
    echo "| run | learner | method | SE | seed | success | outcomes | actions on success | actions, all episodes | success, epsilon | actions on success, epsilon | actions, all, epsilon | env steps | train s |"
    echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    # Rows from before the second play have 11 columns: "-" there.
    sort -t$'\t' -k2,2 -k3,3 -k4,4 -k5,5n "$tsv" | awk -F'\t' '{
      o = $7; gsub(/_/, " ", o)
      for (c = 12; c <= 14; c++) if ($c == "") $c = "-"
      printf "| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", $1, $2, $3, $4, $5, $6, o, $8, $9, $12, $13, $14, $10, $11
    }'
    echo
    echo "(studies/doom.sh: doom-myway, learners on the sparse spawn, $demos expert demos from the"
    echo "$demo_spawn spawn; eval: $episodes sampled episodes on each run's own spawn, seed 12345,"
    echo "without random actions and (epsilon columns) with its training's epsilon, 0.05 unless its"
    echo "config says; a timeout counts with its actions, 525 at the default 2100 tics; figures from"
    echo "$tsv)"
    echo
    echo "The paper's table: each learner's success without random actions / actions over all"
    echo "episodes, a cell's seeds in order (\"-\": not run):"
    echo
    echo "| learner | CSD | CSD + SE | SSD | SSD + SE | RTGD | RTGD + SE | ATD | ATD + SE | sparse reward alone |"
    echo "|---|---|---|---|---|---|---|---|---|---|"
    awk -F'\t' '
      $3 == "expert" { next }
      {
        column = $3 == "sparse" ? "sparse" : $3 ($4 == "on" ? "-se" : "")
        figure[$2, column, $5] = sprintf("%.1f%% / %.0f", 100 * $6, $9)
        if ($5 + 0 > last_seed) last_seed = $5 + 0
        ran[$2] = 1
      }
      END {
        split("csd csd-se ssd ssd-se rtgd rtgd-se atd atd-se sparse", columns, " ")
        split("single multi right", learners, " ")
        for (l = 1; l <= 3; l++) {
          if (!(learners[l] in ran)) continue
          line = "| " learners[l] " |"
          for (c = 1; c <= 9; c++) {
            text = ""
            for (s = 1; s <= last_seed; s++)
              if ((learners[l], columns[c], s) in figure)
                text = text (text == "" ? "" : ", ") figure[learners[l], columns[c], s]
            line = line " " (text == "" ? "-" : text) " |"
          }
          print line
        }
      }' "$tsv"
  } | tee "$runs/doom.md"
}
if [ "$table_only" = 1 ]; then
  write_tables
  exit 0
fi

expert="$runs/expert-single-dense"
# The dense spawn's log keeps the name it had before --demo-spawn.
demo_log="$runs/demos-$demos.tfrecord"
[ "$demo_spawn" = dense ] || demo_log="$runs/demos-$demos-$demo_spawn.tfrecord"
if [ ! -d "$expert" ] && [ -f "$demo_log" ] && has_row "$tsv" expert-single-dense; then
  echo "== expert: finished earlier (its row is in $tsv, its demos in $demo_log, its folder" \
    "is elsewhere)"
else
  # A finished expert with its row is not resumed: two calls in one folder at once would both
  # resume it, and its run's lock would refuse the second.
  check_seed "$expert" 1
  if has_row "$tsv" expert-single-dense && [ -f "$expert/metrics.csv" ] &&
    [ "$(last_metric "$expert" env_steps)" -ge "$expert_steps" ]; then
    echo "== expert: $expert finished earlier ($(last_metric "$expert" env_steps) env steps; its row is in $tsv)"
  else
    echo "== expert: single, dense spawn, dense reward -> $expert ($expert_steps env steps)"
    train "$expert" 1 "$expert_steps" --moves single --spawn dense --reward dense
    evaluate expert-single-dense "$expert" single expert - 1
  fi
  # Newer weights make new demos.
  if [ ! -f "$demo_log" ] || [ "$expert/policy.pb" -nt "$demo_log" ]; then
    echo "== $demos demos of $expert from the $demo_spawn spawn -> $demo_log"
    # The expert's own spawn is the dense one: no --spawn then (binaries before it took one).
    spawn_flag=()
    [ "$demo_spawn" = dense ] || spawn_flag=(--spawn "$demo_spawn")
    "$rilo" demos --expert "$expert" "${spawn_flag[@]}" --episodes "$demos" --out "$demo_log" \
      --force "${quiet[@]}" | tee "$demo_log.txt"
  fi
fi
expert_success=$(awk -F'\t' '$1 == "expert-single-dense" {print $6}' "$tsv")
if awk -v s="$expert_success" 'BEGIN {exit !(s < 0.9)}'; then
  echo "warning: the expert ($expert) reached the vest in only $expert_success of its eval" \
    "episodes (the paper's reaches it reliably); its demos show what it does" >&2
fi

# cell NAME LEARNER METHOD SE SEED FLAGS...: trains and evaluates one learner cell, or says
# that it finished earlier.
cell() {
  local name=$1 learner=$2 method=$3 mode=$4 seed=$5
  shift 5
  if [ ! -d "$runs/$name" ] && has_row "$tsv" "$name"; then
    echo "== $name: finished earlier (its row is in $tsv, its folder is elsewhere)"
    return
  fi
  # Cell names do not say which demos a cell imitates: a folder of other demos is refused.
  # The config holds the log's absolute path, so the file names are compared (a study
  # folder may move).
  local have
  have=$(config_field "$runs/$name" demos)
  if [ -n "$have" ] && [ "$method" != sparse ] && [ "${have##*/}" != "${demo_log##*/}" ]; then
    refuse "$runs/$name imitates $have, not $demo_log (--demo-spawn $demo_spawn); give another --runs"
  fi
  echo "== $name ($steps env steps)"
  train "$runs/$name" "$seed" "$steps" --moves "$learner" --spawn sparse "$@"
  evaluate "$name" "$runs/$name" "$learner" "$method" "$mode" "$seed"
}

for seed in $seeds; do
  for learner in $learners; do
    for method in $methods; do
      for mode in $se_modes; do
        se_flag=() se_name=""
        [ "$mode" = on ] && se_flag=(--self-explore) se_name=-se
        cell "$learner-$method$se_name-s$seed" "$learner" "$method" "$mode" "$seed" \
          --demos "$demo_log" --method "$method" "${se_flag[@]}"
      done
    done
    if [ "$baseline" = 1 ]; then
      cell "$learner-sparse-s$seed" "$learner" sparse - "$seed" --reward sparse
    fi
  done
done

write_tables
