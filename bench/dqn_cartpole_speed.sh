#!/usr/bin/env bash
# End-to-end DQN speed on CartPole-v1 (issue configuration): 4-64-64-2 relu, batch 32, replay
# capacity 10,000 with proportional prioritization, Adam, one update per environment step, one
# thread. Prints environment steps per second for each build found, with uniform replay run in
# the same script as the baseline. Usage: bench/dqn_cartpole_speed.sh [STEPS]
set -euo pipefail
cd "$(dirname "$0")/.."
steps=${1:-50000}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for build in build/test build/release build/native; do
  [[ -x $build/marl-run ]] || continue
  for prioritized in true false; do
    out=$tmp/$(basename "$build")-$prioritized
    "$build/marl-run" configs/cartpole_dqn.yaml --quiet --out "$out" \
      algorithm.total_steps="$steps" algorithm.learning_starts=32 algorithm.double_dqn=false \
      replay.prioritized=$prioritized evaluation.every="$steps" evaluation.episodes=1
    wall=$(grep -o '"wall_time_s": [0-9.e+-]*' "$out/summary.json" | awk '{print $2}')
    awk -v b="$build" -v p="$prioritized" -v s="$steps" -v w="$wall" 'BEGIN {
      printf "%-14s prioritized=%-5s %8d steps in %6.2f s: %8.0f steps/s (%.1fx the 12,700 steps/s quoted for mlpack)\n",
             b, p, s, w, s / w, s / w / 12700 }'
  done
done
