#!/usr/bin/env bash
# Sets up a bare Debian 12 machine and runs every test: the normal build, the same tests under
# AddressSanitizer + UndefinedBehaviorSanitizer, the LibTorch-free tests under ThreadSanitizer,
# and a bounded libFuzzer run of the log readers (clang). Exits non-zero on any failure.
#   RILO_TEST_SANITIZE=0  skip the sanitizer builds (ASan + UBSan, and TSan)
#   RILO_FUZZ_SECONDS=N   fuzzing time (default 60; 0 skips the fuzz build)
set -euo pipefail
cd "$(dirname "$0")/.."

./deploy/install_deps.sh --tests

echo "== build and test (build/)"
./deploy/build.sh build
ctest --test-dir build --output-on-failure -j 2

if [ "${RILO_TEST_SANITIZE:-1}" != 0 ]; then
  echo "== ASan + UBSan build and test (build-asan/)"
  ./deploy/build.sh build-asan -DRILO_SANITIZE=ON -DRILO_BUILD_BENCHMARKS=OFF
  ctest --test-dir build-asan --output-on-failure -j 2
  echo "== ThreadSanitizer build and test of the LibTorch-free parts (build-tsan/)"
  ./deploy/build.sh build-tsan -DRILO_TSAN=ON -DRILO_BUILD_BENCHMARKS=OFF
  ctest --test-dir build-tsan --output-on-failure -j 2
fi

fuzz_seconds=${RILO_FUZZ_SECONDS:-60}
if [ "$fuzz_seconds" != 0 ]; then
  echo "== libFuzzer run of the log readers, ${fuzz_seconds}s (build-fuzz/)"
  CC=clang CXX=clang++ ./deploy/build.sh build-fuzz -DRILO_FUZZ=ON -DRILO_BUILD_TESTS=OFF \
    -DRILO_BUILD_BENCHMARKS=OFF -DRILO_FUZZ_SECONDS="$fuzz_seconds"
  ctest --test-dir build-fuzz --output-on-failure
fi
echo "== all tests passed"
