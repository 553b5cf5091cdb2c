#!/usr/bin/env bash
# Installs the Debian packages marl-run needs, skipping those already installed.
#   scripts/setup-deps.sh          what building and running marl-run needs (with Node and npm,
#                                  which fetch the 3-D viewer's pinned three.js into
#                                  viewer/node_modules from the npm registry)
#   scripts/setup-deps.sh --test   also what the test suite, benchmarks and the Python scripts
#                                  (plot, sweep, regress) need
#   scripts/setup-deps.sh --peers  also the PyTorch and libtorch peers of the DQN benchmark
#                                  (bench/compare.py; large, and needed by nothing else)
set -euo pipefail

packages=(
  cmake ninja-build g++ pkg-config git
  libeigen3-dev libyaml-cpp-dev libode-dev
  # Only the OpenCV modules we use: libopencv-dev would pull in about a hundred more packages.
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev libopencv-videoio-dev
  # the marl_run Python module (python/), built where these are found
  pybind11-dev python3-dev python3-numpy
)
case "${1:-}" in
  "" | --test | --peers) ;;
  *)
    echo "setup-deps: unknown option ${1} (--test or --peers)" >&2
    exit 2
    ;;
esac
if [[ "${1:-}" == "--peers" ]]; then
  # Debian's torch calls whatever libblas.so.3 is; the reference BLAS would make the peers
  # several times slower than a user's PyTorch. The serial OpenBLAS keeps them on one thread.
  packages+=(python3 python3-yaml python3-torch libtorch-dev libopenblas0-serial)
fi
if [[ "${1:-}" == "--test" ]]; then
  packages+=(libgtest-dev libbenchmark-dev clang-format doxygen
             # the sanitizer build and the libFuzzer targets of the input loaders
             clang-14 libclang-rt-14-dev
             python3 python3-numpy python3-matplotlib python3-yaml
             # what PettingZoo and Gymnasium (../shared/pydeps, for the module's tests) import
             python3-cloudpickle python3-typing-extensions
             # a real one-node Slurm cluster for the sweep backend's test
             slurmctld slurmd slurm-client munge
             # the 3-D viewer's test in a real browser
             chromium chromium-driver python3-selenium)
fi
# Node and npm from Debian, unless a node and npm are already on the PATH (another packaging
# of Node would conflict with Debian's npm).
if ! command -v node > /dev/null || ! command -v npm > /dev/null; then
  packages+=(nodejs npm)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]} > 0)); then
  echo "setup-deps: installing ${missing[*]}"
  sudo=()
  if [[ $(id -u) -ne 0 ]]; then
    sudo=(sudo)
  fi
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends \
    "${missing[@]}"
fi

# The viewer's JavaScript, exactly as viewer/package-lock.json pins it (marl-run builds it in).
viewer="$(dirname "$0")/../viewer"
pinned=$(sed -n 's/.*"three": "\([0-9.]*\)".*/\1/p' "$viewer/package.json")
installed=$(sed -n 's/^  "version": "\([0-9.]*\)".*/\1/p' \
  "$viewer/node_modules/three/package.json" 2> /dev/null || true)
if [[ "$installed" != "$pinned" ]]; then
  echo "setup-deps: npm ci in viewer/ (three $pinned)"
  (cd "$viewer" && npm ci --no-audit --no-fund --loglevel=error)
fi
