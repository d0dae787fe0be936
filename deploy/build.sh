#!/usr/bin/env bash
# Configures and builds rilo with CMake + Ninja into a build folder.
# usage: deploy/build.sh BUILD_DIR [extra cmake -D options...]
# The compiler comes from CC / CXX as usual (default: the system g++).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -lt 1 ]; then
  echo "usage: $0 BUILD_DIR [cmake options...]" >&2
  exit 2
fi
dir=$1
shift
# ccache keys without this checkout's path: a fresh clone elsewhere (CI's, /tmp/fresh) reuses
# what an earlier build on this machine compiled (debug info then names the first path).
export CCACHE_BASEDIR="$PWD"
export CCACHE_NOHASHDIR=1
cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE="${RILO_BUILD_TYPE:-RelWithDebInfo}" "$@"
cmake --build "$dir" -j "$(nproc)"
