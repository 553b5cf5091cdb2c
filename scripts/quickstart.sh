#!/usr/bin/env bash
# Installs what is missing, builds marl-run (Release) and runs the default config.
#   scripts/quickstart.sh [CONFIG.yaml] [marl-run arguments ...]
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup-deps.sh
scripts/build.sh build/release

config=configs/quickstart.yaml
if [[ $# -gt 0 && "$1" != -* && "$1" != *=* ]]; then
  config=$1
  shift
fi
exec build/release/marl-run "$config" "$@"
