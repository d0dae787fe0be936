#!/usr/bin/env bash
# Installs the Debian 12 packages rilo builds and tests with, skipping those already present.
# Used by quickstart.sh and test.sh; safe to run again. Needs root (or sudo) only when
# something is missing.
#   --tests   also what only the tests use: a single-node SLURM cluster (slurm-wlm, munge),
#             network namespaces (iproute2) and gnuplot (the study figures' test)
#   --studies also what the studies use beyond the build: gnuplot (studies/figures.sh)
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build ccache pkg-config git clang clang-format libclang-rt-14-dev
  # libraries
  libtorch-dev libopenblas0-pthread libjemalloc-dev
  libzmq3-dev cppzmq-dev
  libprotobuf-dev protobuf-compiler
  libspdlog-dev libfmt-dev libeigen3-dev libcli11-dev
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  # the independent log reader used by the tests
  python3 python3-protobuf
)
case "${1:-}" in
  "") ;;
  --tests) packages+=(slurm-wlm munge iproute2 gnuplot-nox) ;;
  --studies) packages+=(gnuplot-nox) ;;
  -h | --help) sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  *) echo "install_deps: unknown option $1; accepted: --tests, --studies" >&2; exit 2 ;;
esac

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install_deps: installing ${#missing[@]} missing packages: ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    sudo_cmd=(sudo)
  else
    echo "install_deps: error: need root to install ${missing[*]}; rerun as root or install them yourself" >&2
    exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install_deps: done"
