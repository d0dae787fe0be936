#!/usr/bin/env bash
# End-to-end env states/s of a training job as processes (deploy/launch.sh) with N actor
# processes, against the embedded single-process pipeline (rilo train) on the same config,
# in one run so that the ratios mean something on a noisy machine. Each job learns STEPS env
# steps from scratch; states/s is the learner's env steps over its training time (the last
# row of metrics.csv: env_steps / elapsed_s), so start-up is left out the same way for both.
#
# usage: bench/launch_scaling.sh [--steps N] [--actors "1 2 4 8"] [--scorers "0 1 2"]
#                                [--rilo PATH] [-- FLAGS...]
#   FLAGS are rilo train's config flags (default: the default config, grid-f 4-way dense).
#   --scorers runs each actor count with each number of scorer processes (an imitating
#   config: FLAGS with --demos); the embedded run keeps the config's own.
# Prints one row per job: states/s, the ratio to the embedded run, and the stale share.
set -euo pipefail
cd "$(dirname "$0")/.."
steps=200000
counts="1 2 4 8"
scorer_counts=""
rilo=build/bin/rilo
usage() { sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; }
while [ $# -gt 0 ]; do
  case "$1" in
    --steps) steps=$2; shift 2 ;;
    --actors) counts=$2; shift 2 ;;
    --scorers) scorer_counts=$2; shift 2 ;;
    --rilo) rilo=$2; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    --) shift; break ;;
    *) echo "launch_scaling.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ "$steps" =~ ^[0-9]+$ ]] || { echo "launch_scaling.sh: --steps $steps is not a count" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$rilo" train --print-config --steps "$steps" "$@" >"$tmp/config.pbtxt"

# states/s from a run folder's metrics.csv: env_steps / elapsed_s of the last row.
rate() { awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i } END { printf "%.0f", $col["env_steps"] / $col["elapsed_s"] }' "$1/metrics.csv"; }
# The share of received trajectories the learner dropped as stale, from its summary line.
stale() { grep -o "[0-9]* received, .* [0-9]* stale" "$1" | awk '{ r = $1; s = $(NF - 1); printf "%.2f", (r > 0 ? s / r : 0) }'; }

"$rilo" train --config "$tmp/config.pbtxt" --out "$tmp/embedded" --quiet >"$tmp/embedded.log" 2>&1
embedded=$(rate "$tmp/embedded")
printf '%-34s %10s %8s %6s\n' "job" "states/s" "ratio" "stale"
printf '%-34s %10s %8s %6s\n' "embedded (rilo train)" "$embedded" "1.00" "$(stale "$tmp/embedded.log")"
for n in $counts; do
  for s in ${scorer_counts:-none}; do
    job="launch-$n-$s" label="launch.sh --actors $n" flags=()
    if [ "$s" != none ]; then
      label+=" --scorers $s"
      flags=(-- --scorers "$s")
    fi
    ./deploy/launch.sh "$tmp/config.pbtxt" --out "$tmp/$job" --actors "$n" --rilo "$rilo" "${flags[@]}" >"$tmp/$job.log" 2>&1
    r=$(rate "$tmp/$job")
    printf '%-34s %10s %8s %6s\n' "$label" "$r" "$(awk -v a="$r" -v b="$embedded" 'BEGIN { printf "%.2f", a / b }')" \
      "$(stale "$tmp/$job/logs/learner.out")"
  done
done
