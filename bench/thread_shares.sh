#!/usr/bin/env bash
# Where a running `rilo train` spends the machine: the CPU share of each of its threads (the
# roles name theirs: rilo-learner, rilo-shard-N, rilo-disc, rilo-actor-N) over a window, from
# the kernel's per-thread tick counts (/proc/PID/task/*/stat), and the run's env steps/s in
# that window from its metrics.csv.
#
# usage: bench/thread_shares.sh [--wait S] [--window S] [--rilo PATH] -- TRAIN_FLAGS...
#   --wait S     seconds to let the run warm up before the window (default 10)
#   --window S   seconds measured (default 20)
#   --rilo PATH  the rilo binary (default build/bin/rilo)
# TRAIN_FLAGS are `rilo train`'s, --out included; the run is stopped (SIGINT, so it
# checkpoints) after the window. 100% is one core.
# Example:
#   bench/thread_shares.sh -- --env grid-f --moves 4-way --demos d.tfrecord --method atd \
#     --steps 1000000 --out /tmp/shares --force --quiet
set -euo pipefail
cd "$(dirname "$0")/.."
wait_s=10
window=20
rilo=build/bin/rilo
usage() { sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; }
while [ $# -gt 0 ]; do
  case "$1" in
    --wait) wait_s=$2; shift 2 ;;
    --window) window=$2; shift 2 ;;
    --rilo) rilo=$2; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    --) shift; break ;;
    *) echo "thread_shares.sh: unknown argument '$1' (TRAIN_FLAGS go after --)" >&2; usage >&2; exit 2 ;;
  esac
done
for n in "$wait_s" "$window"; do
  [[ "$n" =~ ^[1-9][0-9]*$ ]] || { echo "thread_shares.sh: '$n' is not a positive number of seconds" >&2; exit 2; }
done
[ $# -gt 0 ] || { echo "thread_shares.sh: no rilo train flags after --" >&2; usage >&2; exit 2; }
out=""
args=("$@")
for ((i = 0; i < ${#args[@]} - 1; ++i)); do [ "${args[i]}" = --out ] && out=${args[i + 1]}; done
[ -n "$out" ] || { echo "thread_shares.sh: the train flags need --out" >&2; exit 2; }

log=$(mktemp)
trap 'rm -f "$log" "$log".1 "$log".2' EXIT
"$rilo" train "$@" >"$log" 2>&1 &
pid=$!
ticks=$(getconf CLK_TCK)
snapshot() {  # tid name ticks, one line per thread
  for t in /proc/"$pid"/task/*; do
    [ -r "$t/stat" ] || continue
    # Fields after the ")" that ends the name: utime and stime are the 12th and 13th.
    printf '%s %s %s\n' "$(basename "$t")" "$(cat "$t/comm" 2>/dev/null || echo '?')" \
      "$(sed 's/.*) //' "$t/stat" | awk '{print $12 + $13}')"
  done | sort
}
env_steps() { [ -f "$out/metrics.csv" ] && tail -1 "$out/metrics.csv" | cut -d, -f2 || echo 0; }
sleep "$wait_s"
kill -0 "$pid" 2>/dev/null || { echo "thread_shares.sh: the run ended before the window:" >&2; cat "$log" >&2; exit 1; }
snapshot >"$log.1"
steps_before=$(env_steps)
sleep "$window"
snapshot >"$log.2"
steps_after=$(env_steps)
kill -INT "$pid" 2>/dev/null || true
wait "$pid" || true
join "$log.1" "$log.2" | awk -v s="$window" -v hz="$ticks" '
  { share = ($5 - $3) / hz / s * 100; if (share > 0.5) printf "%-16s %5.0f%%\n", $2, share; total += share }
  END { printf "%-16s %5.0f%%\n", "all threads", total }'
echo "env steps/s in the window: $(( (steps_after - steps_before) / window )) (from $out/metrics.csv)"
