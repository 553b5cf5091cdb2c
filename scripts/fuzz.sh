#!/usr/bin/env bash
# Runs the libFuzzer targets of the input loaders (config with overrides, grid maps, game files,
# model files, vehicle files, checkpoints) for SECONDS each, from a seed corpus of the shipped and
# test inputs plus every input that once found a bug (tests/data/fuzz/<target>/), and reports
# executions per second and coverage.
#   scripts/fuzz.sh BUILD_DIR [SECONDS [PARALLEL]]
#     BUILD_DIR configured with CXX=clang++-14 and -DMARL_SANITIZE=ON -DMARL_FUZZ=ON; SECONDS per
#     target, default 10; PARALLEL targets at a time, default 1 (a long run by hand on a machine
#     with cores to spare: scripts/fuzz.sh build/asan 600 2)
# A crash, a sanitizer report, a leak or a hang (10 s on one input) fails the script; libFuzzer
# then writes the input to BUILD_DIR/fuzz-artifacts/. Add it to tests/data/fuzz/<target>/ with
# the fix, so that every later run replays it.
set -euo pipefail
cd "$(dirname "$0")/.."
build=$(cd "${1:?usage: scripts/fuzz.sh BUILD_DIR [SECONDS]}" && pwd)
seconds=${2:-10}
parallel=${3:-1}
if ! [[ $parallel =~ ^[1-9][0-9]*$ ]]; then
  echo "fuzz: PARALLEL must be a positive integer, got '$parallel'" >&2
  exit 2
fi
work="$build/fuzz-work"
artifacts="$build/fuzz-artifacts"
rm -rf "$work"
mkdir -p "$work" "$artifacts"

seed() {  # target, then files or folders to copy into its seed corpus
  local target=$1
  shift
  mkdir -p "$work/$target/seed" "$work/$target/corpus"
  for source in "$@" "tests/data/fuzz/$target"; do
    if [[ -d $source ]]; then
      find "$source" -maxdepth 1 -type f -exec cp {} "$work/$target/seed/" \;
    elif [[ -f $source ]]; then
      cp "$source" "$work/$target/seed/"
    fi
  done
}
seed fuzz_config configs tests/data/bad_configs tests/regression tests/data/bad_game.yaml
seed fuzz_grid_map configs/maps tests/data/maps
seed fuzz_game_file configs/games tests/data/bad_game.yaml tests/data/cyclic_game.yaml
seed fuzz_vehicle_file configs/vehicles.yaml tests/data/bad_vehicles.yaml
seed fuzz_model_file
MARL_FUZZ_SEED="$work/fuzz_model_file/seed/saved" "$build/tests/fuzz_model_file"
seed fuzz_checkpoint
MARL_FUZZ_SEED="$work/fuzz_checkpoint/seed/saved" "$build/tests/fuzz_checkpoint"
rm -rf "$work/fuzz_checkpoint/seed/saved.run"

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
targets=(fuzz_config fuzz_grid_map fuzz_game_file fuzz_vehicle_file fuzz_model_file
         fuzz_checkpoint)
# One target; its table row goes to $work/TARGET.row, and its exit status says whether it found
# anything.
fuzz_one() {
  local target=$1 log="$work/$1.log"
  if ! (cd "$work/$target" && "$build/tests/$target" -max_total_time="$seconds" -timeout=10 \
          -rss_limit_mb=4096 -max_len=65536 -print_final_stats=1 \
          -artifact_prefix="$artifacts/$target-" corpus seed) > "$log" 2>&1; then
    return 1
  fi
  local done_line execs rate cov corp
  done_line=$(grep -E '^#[0-9]+[[:space:]]+DONE' "$log" | tail -1)
  execs=$(sed -nE 's/^stat::number_of_executed_units: *([0-9]+)/\1/p' "$log")
  rate=$(sed -nE 's/^stat::average_exec_per_sec: *([0-9]+)/\1/p' "$log")
  cov=$(sed -nE 's/.* cov: ([0-9]+) .*/\1/p' <<< "$done_line")
  corp=$(sed -nE 's/.* corp: ([0-9]+)\/.*/\1/p' <<< "$done_line")
  printf '%-18s %10s %8s %8s %7s\n' "$target" "$execs" "$rate" "${cov:-?}" "${corp:-?}" \
    > "$work/$target.row"
}
# PARALLEL targets at a time (a long run by hand on several cores); the CI runs them one by one.
failed=()
for ((first = 0; first < ${#targets[@]}; first += parallel)); do
  pids=()
  batch=("${targets[@]:first:parallel}")
  for target in "${batch[@]}"; do
    fuzz_one "$target" &
    pids+=($!)
  done
  for i in "${!batch[@]}"; do
    wait "${pids[$i]}" || failed+=("${batch[$i]}")
  done
  if ((${#failed[@]} > 0)); then break; fi
done
for target in "${failed[@]}"; do
  tail -40 "$work/$target.log"
  echo "fuzz: $target FAILED; the input is in $artifacts/ (log $work/$target.log)" >&2
done
if ((${#failed[@]} > 0)); then exit 1; fi
printf '%-18s %10s %8s %8s %7s\n' target executions exec/s coverage corpus
for target in "${targets[@]}"; do cat "$work/$target.row"; done
echo "fuzz: no crash, leak or hang in ${seconds} s per target (coverage: edges reached)"
