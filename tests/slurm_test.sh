#!/usr/bin/env bash
# The cluster path on a single-node SLURM cluster that the test starts itself (munge,
# slurmctld, slurmd; tests/testing/slurm_cluster.sh): deploy/slurm/rilo.sbatch runs an
# imitating job (learner, discriminator, two actors over tcp on the node's name, bound on
# every interface) to its budget, resumes it on a new allocation, and saves every role's state
# when the job is cancelled; a bad config fails the job with a message; studies/comparison.sh
# --slurm runs a two-cell study as a job array and submits nothing once both have finished.
# Exits 77 (skipped, with the reason) only where SLURM cannot start. Every wait has a
# deadline.
# usage: slurm_test.sh RILO_BINARY
set -u
rilo=$(realpath "$1")
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/.." && pwd)
# shellcheck source=tests/testing/scratch.sh
. "$here/testing/scratch.sh"
# shellcheck source=tests/testing/slurm_cluster.sh
. "$here/testing/slurm_cluster.sh"
extra_cleanup() {
  slurm_cluster_stop
  pkill -KILL -f "rilo .*--out $tmp/" 2>/dev/null
}
# shellcheck source=tests/testing/cli_helpers.sh
. "$here/testing/cli_helpers.sh"

if ! slurm_cluster_start "$tmp/cluster"; then
  echo "SKIPPED: SLURM could not start here: $slurm_cluster_problem"
  exit 77
fi
echo "a single-node SLURM cluster on $(hostname -s): $SLURM_CONF"

# shellcheck source=tests/testing/small_job.sh
. "$here/testing/small_job.sh"
small_config "$tmp/small.pbtxt"
small_demos "$tmp/demos.tfrecord"
imitation=(--demos "$tmp/demos.tfrecord" --method csd --disc-batch 8 --peer-timeout 30)
sbatch_file="$repo/deploy/slurm/rilo.sbatch"

# submit_wait OUTPUT SECONDS SBATCH_ARGS...: submits and waits for the job's end; its exit
# code in $code (124 when it outlived SECONDS, and it is cancelled).
submit_wait() {
  local output=$1 seconds=$2
  shift 2
  (cd "$repo" && sbatch --wait --output="$output" "$@" >/dev/null 2>&1) &
  local pid=$!
  pids+=("$pid")
  finishes "$pid" "$seconds"
  [ "$code" -eq 124 ] && scancel --quiet --user="$(id -un)"
}

# 1. A job to its budget: three roles over tcp.
submit_wait "$tmp/job.out" 300 "$sbatch_file" "$tmp/small.pbtxt" --out "$tmp/run" \
  --actors-per-node 2 -- --steps 6000 "${imitation[@]}"
[ "$code" -eq 0 ] && ok || bad "the job exited $code: $(tail -20 "$tmp/job.out")"
grep -q "the learner reached its budget" "$tmp/job.out" && ok || bad "no budget line: $(cat "$tmp/job.out")"
node=$(hostname -s)
grep -q "^  weights: \"tcp://$node:[0-9]*\"" "$tmp/run/config.pbtxt" && ok ||
  bad "the run's weights endpoint does not name $node: $(grep -A8 '^deployment' "$tmp/run/config.pbtxt")"
grep -q '^  bind_host: "\*"' "$tmp/run/config.pbtxt" && ok || bad "no bind_host * in the config"
for f in learner.log discriminator.log actor-0.log actor-1.log; do
  [ -s "$tmp/run/logs/$f" ] && ok || bad "no $f: $(ls "$tmp/run/logs")"
done
grep -q "trajectories to tcp://$node:" "$tmp/run/logs/actor-1.log" && ok || bad "actor 1 not on tcp"
steps=$(awk -F, 'NR == 1 {for (i = 1; i <= NF; i++) if ($i == "env_steps") c = i; next} END {print $c}' \
  "$tmp/run/metrics.csv")
[ "${steps:-0}" -ge 6000 ] && ok || bad "the job learned $steps env steps, not 6000"
pgrep -f "rilo .*--out $tmp/run" >/dev/null && bad "roles still running after the job" || ok

# 2. The same run resumed on a new allocation (another port: the endpoints follow the job).
submit_wait "$tmp/resume.out" 300 "$sbatch_file" --resume "$tmp/run" --actors-per-node 1 \
  -- --steps 9000
[ "$code" -eq 0 ] && ok || bad "the resumed job exited $code: $(tail -20 "$tmp/resume.out")"
grep -q "^resuming from" "$tmp/run/logs/learner.out" && ok || bad "the learner did not say it resumed: $(head -3 "$tmp/run/logs/learner.out")"
steps=$(awk -F, 'NR == 1 {for (i = 1; i <= NF; i++) if ($i == "env_steps") c = i; next} END {print $c}' \
  "$tmp/run/metrics.csv")
[ "${steps:-0}" -ge 9000 ] && ok || bad "the resumed job reached $steps env steps, not 9000"

# 3. scancel: every role saves its state and the job says how to go on.
(cd "$repo" && sbatch --parsable --output="$tmp/cancel.out" "$sbatch_file" "$tmp/small.pbtxt" \
  --out "$tmp/cancelled" -- --steps 100000000 "${imitation[@]}") >"$tmp/cancel.id" 2>&1
job=$(cat "$tmp/cancel.id")
deadline=$((SECONDS + 120))
until grep -qs "actors started" "$tmp/cancel.out" || [ "$SECONDS" -ge "$deadline" ]; do sleep 0.5; done
sleep 3
scancel "$job"
deadline=$((SECONDS + 90))
while squeue --noheader --jobs "$job" 2>/dev/null | grep -q . && [ "$SECONDS" -lt "$deadline" ]; do
  sleep 0.5
done
squeue --noheader --jobs "$job" 2>/dev/null | grep -q . && bad "job $job still there 90 s after scancel" || ok
grep -q "learner stopped by a signal after saving its state" "$tmp/cancelled/logs/learner.out" && ok ||
  bad "the learner did not save on scancel: $(tail -3 "$tmp/cancelled/logs/learner.out")"
grep -q "discriminator stopped by a signal after saving its state" \
  "$tmp/cancelled/logs/discriminator.out" && ok || bad "the discriminator did not save on scancel"
grep -q "continue with: sbatch deploy/slurm/rilo.sbatch --resume $tmp/cancelled" "$tmp/cancel.out" &&
  ok || bad "no resume line: $(tail -5 "$tmp/cancel.out")"
pgrep -f "rilo .*--out $tmp/cancelled" >/dev/null && bad "roles still running after scancel" || ok

# 4. A bad config fails the job, and says why.
submit_wait "$tmp/bad.out" 60 "$sbatch_file" "$tmp/missing.pbtxt" --out "$tmp/never"
[ "$code" -ne 0 ] && [ "$code" -ne 124 ] && ok || bad "a job with a missing config exited $code"
grep -q "missing.pbtxt is not a file" "$tmp/bad.out" && ok || bad "no reason: $(cat "$tmp/bad.out")"
submit_wait "$tmp/bad-flag.out" 60 "$sbatch_file" "$tmp/small.pbtxt" --out "$tmp/never" --port 80
grep -q "port 80 is invalid; accepted: 1024 to 65533" "$tmp/bad-flag.out" && ok ||
  bad "--port 80: $(cat "$tmp/bad-flag.out")"

# 5. The study as a job array: two cells, each a task; the table from both.
study=(--maps grid-f --expert planner --experts 4-way --learners king --methods "csd sparse" --se off --seeds 1 --steps 3000
  --size 7 --demos-f 50 --episodes 20 --runs "$tmp/study" --rilo "$rilo"
  --train-flags "--channels 4 --hidden 16")
(cd "$repo" && studies/comparison.sh --slurm "${study[@]}") >"$tmp/submit.out" 2>&1
grep -q "submitted 2 of 2 cells as job array" "$tmp/submit.out" && ok || bad "submit: $(cat "$tmp/submit.out")"
deadline=$((SECONDS + 300))
while squeue --noheader 2>/dev/null | grep -q . && [ "$SECONDS" -lt "$deadline" ]; do sleep 1; done
squeue --noheader 2>/dev/null | grep -q . && bad "the study array still runs after 300 s" || ok
for cell in grid-f-king-csd-s1 grid-f-king-sparse-s1; do
  grep -q "^$cell	" "$tmp/study/cells.tsv" && ok || bad "no row of $cell: $(cat "$tmp/study"/slurm/*.out)"
done
grep -q "^| grid-f | planner:4-way | king | csd | off | 1 |" "$tmp/study/results.md" &&
  grep -q "^| grid-f | - | king | sparse | off | 1 |" "$tmp/study/results.md" && ok ||
  bad "the table lacks a cell: $(cat "$tmp/study/results.md")"
(cd "$repo" && studies/comparison.sh --slurm "${study[@]}") >"$tmp/again.out" 2>&1
grep -q "all 2 cells have finished" "$tmp/again.out" && ok || bad "resubmitted: $(cat "$tmp/again.out")"
(cd "$repo" && studies/comparison.sh --cell 3 "${study[@]}") >"$tmp/cell3.out" 2>&1 &&
  bad "--cell 3 of 2 accepted" || ok
grep -q "cell 3 is invalid; accepted: 1 to 2" "$tmp/cell3.out" && ok || bad "--cell 3: $(cat "$tmp/cell3.out")"

finish
