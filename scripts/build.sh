#!/usr/bin/env bash
# The quickstart's build: configures BUILD_DIR (default build/release) as a Release build without
# the tests and benchmarks and builds marl-run, with the video and PNG writers it loads at run
# time. --dry-run configures and lists what the build would do, building nothing.
#   scripts/build.sh [--dry-run] [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."

dry_run=()
if [[ "${1:-}" == "--dry-run" ]]; then
  dry_run=(-- -n)
  shift
fi
build=${1:-build/release}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DMARL_BUILD_TESTS=OFF -DMARL_BUILD_BENCH=OFF > /dev/null
cmake --build "$build" --target marl-run "${dry_run[@]}"
