#!/usr/bin/env bash
# The main job on a bare Debian 12 machine: installs what is missing, builds into build/, then
# runs the embedded default. Until the learning stage lands that is: record 10,000 planner-
# expert demos for grid-f (4-way), show their statistics, and draw one map.
# Output goes to runs/quickstart/ (RILO_QUICKSTART_OUT overrides).
set -euo pipefail
cd "$(dirname "$0")/.."

./deploy/install_deps.sh
./deploy/build.sh build

out=${RILO_QUICKSTART_OUT:-runs/quickstart}
mkdir -p "$out"
rilo=./build/bin/rilo
demos="$out/demos-f-4way.tfrecord"

echo
echo "== 1/3 recording planner-expert demos: grid-f, 4-way, 10000 episodes"
"$rilo" demos --env grid-f --moves 4-way --expert planner --episodes 10000 --seed 1 \
  --out "$demos" --force
echo
echo "== 2/3 statistics of $demos"
"$rilo" log stat "$demos"
echo
echo "== 3/3 one grid-f map (seed 1)"
"$rilo" env show --env grid-f --moves 4-way --seed 1 --png "$out/map-f-seed1.png"
echo
echo "quickstart done: demos in $demos, map picture in $out/map-f-seed1.png"
echo "next: ./build/bin/rilo --help, ./build/bin/rilo log cat $demos --json --limit 3"
