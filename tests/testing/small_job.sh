# shellcheck shell=bash disable=SC2154,SC2034 # rilo is the caller's; small is for the caller
# Shared by the shell tests that run whole jobs (sourced, not run; after scratch.sh, with
# rilo=PATH): a config small enough to train in seconds, as flags and as a file, and planner
# demos for it.

# The small job as config flags (the same settings small_config writes).
small=(--env grid-f --moves king --size 7 --channels 4 --hidden 16 --batch 8 --envs 8)

# small_config FILE: a 7x7 grid-f king-move job with a tiny network and batch.
small_config() {
  cat >"$1" <<'CONFIG'
env: "grid-f"
moves: "king"
size: 7
channels: 4
hidden: 16
batch_episodes: 8
envs_per_actor: 8
CONFIG
}

# small_demos FILE [EPISODES]: 4-way planner demos on 7x7 grid-f (default 100 episodes).
small_demos() {
  "$rilo" demos --env grid-f --size 7 --moves 4-way --expert planner --episodes "${2:-100}" \
    --seed 1 --out "$1" --quiet >/dev/null
}
