#!/usr/bin/env bash
# The README's own path to videos and PNGs: the quickstart's build (scripts/build.sh, marl-run
# alone) must build the writers marl-run loads at run time, and a program built that way, and
# the same program installed by `cmake --install`, must write a video and a PNG.
#   tests/apps/test_quickstart_build.sh BUILD_DIR
# BUILD_DIR holds marl-run built by `cmake --build BUILD_DIR --target marl-run` and nothing else
# (scripts/test.sh builds it so before building the rest).
set -euo pipefail
cd "$(dirname "$0")/../.."
build=$(cd "${1:?usage: tests/apps/test_quickstart_build.sh BUILD_DIR}" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() {
  echo "quickstart build: FAILED: $*" >&2
  exit 1
}

# 1. What the quickstart's own configuration builds for marl-run includes the writers.
plan=$(scripts/build.sh --dry-run "$work/quickstart")
grep -q 'libmarl_media\.so' <<< "$plan" ||
  fail "scripts/build.sh builds marl-run without libmarl_media.so"

# 2. marl-run built alone writes a video and a PNG of its evaluation.
[[ -f "$build/libmarl_media.so" ]] || fail "building marl-run alone left no libmarl_media.so"
fast=(evaluation.episodes=1 environment.max_decisions=3 --quiet)
"$build/marl-run" configs/uav_team_patrol.yaml "${fast[@]}" evaluation.video=true \
  --out "$work/run" > /dev/null
[[ $(head -c 4 "$work/run/evaluation.avi") == RIFF ]] || fail "no video from the run"
[[ $(head -c 4 "$work/run/evaluation.png" | tail -c 3) == PNG ]] || fail "no PNG from the run"

# 3. Installed, it finds the writers where the install put them, not in the build folder.
cmake --install "$build" --prefix "$work/prefix" > /dev/null
installed="$work/prefix/bin/marl-run"
[[ -x $installed ]] || fail "cmake --install put no marl-run in bin/"
LD_DEBUG=files "$installed" eval "$work/run" --video --episodes 1 > "$work/eval.out" \
  2> "$work/eval.err" || fail "the installed marl-run: $(tail -n 3 "$work/eval.err")"
grep -q "file=$work/prefix/lib[^ ]*/marl-run/libmarl_media.so" "$work/eval.err" ||
  fail "the installed marl-run did not load the installed libmarl_media.so"
cmp -s "$work/run/eval.avi" "$work/run/evaluation.avi" ||
  fail "the installed marl-run's video differs from the run's"
echo "quickstart build: marl-run alone builds its video and PNG writers; a video and a PNG" \
  "written, and again by the installed program"
