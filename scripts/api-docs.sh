#!/usr/bin/env bash
# Builds the API reference from the headers' /// comments into build/api/html, and fails when a
# public interface of lib/core is undocumented (doxygen's warnings are errors there).
#   scripts/api-docs.sh [OUT_DIR]      (default build/api)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/api}
mkdir -p "$out/core-check" "$out"

# lib/core: only documented entities are extracted, and every warning fails the check.
MARL_API_OUT="$out/core-check" MARL_API_INPUT=lib/core MARL_API_STRIP="$PWD/lib" \
  MARL_API_EXTRACT_ALL=NO MARL_API_WARN_AS_ERROR=NO doxygen docs/api/Doxyfile
if [[ -s "$out/core-check/warnings.txt" ]]; then
  echo "api-docs: lib/core has undocumented or badly documented public interfaces:" >&2
  cat "$out/core-check/warnings.txt" >&2
  exit 1
fi

# The whole library, documented or not.
MARL_API_OUT="$out" MARL_API_INPUT=lib MARL_API_STRIP="$PWD/lib" \
  MARL_API_EXTRACT_ALL=YES MARL_API_WARN_AS_ERROR=NO doxygen docs/api/Doxyfile
echo "api-docs: $out/html/index.html (lib/core fully documented)"
