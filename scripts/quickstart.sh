#!/usr/bin/env bash
# Sets up a Debian 12 machine for triview (installs only the missing packages), configures,
# builds, then runs one job:
#   demo       render the built-in crowd (triview-demo.png)      [default]
#   impostors  render the built-in 3-view impostor scene (triview-impostors.png)
#   build  build only
#   test   run the whole test suite
#   asan   build with AddressSanitizer + UndefinedBehaviorSanitizer and run the test suite
# Run as root, or with sudo available, from anywhere. TRIVIEW_WERROR=ON in the environment
# makes compiler warnings errors (as CI builds).
set -euo pipefail

job=${1:-demo}
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

packages=(
  cmake ninja-build g++ pkg-config
  pocl-opencl-icd ocl-icd-opencl-dev opencl-c-headers opencl-clhpp-headers clinfo
  libopenimageio-dev openimageio-tools libcli11-dev libgtest-dev libglm-dev libtinygltf-dev libstb-dev nlohmann-json3-dev libassimp-dev  # OIIO's CMake config names its tools
  libgl-dev libegl-dev libegl-mesa0 libosmesa6-dev libgl1-mesa-dri libglfw3-dev # GL display layer
  xvfb xauth # the test of `triview view` under a virtual display
  clang-format # scripts/check-format.sh
  slurm-wlm munge # the test of batch rendering under Slurm (tests/slurm/)
  clang-14 # scripts/compile-kernels-offline.sh: the kernels compiled for GPU targets
  libopencv-dev libembree-dev # benchmark peers only
)

missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if ((${#missing[@]})); then
  echo "== installing: ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

build() { # directory, extra cmake arguments...
  local dir=$1
  shift
  echo "== building in $dir"
  cmake -S "$root" -B "$dir" -G Ninja -DTRIVIEW_WERROR="${TRIVIEW_WERROR:-OFF}" "$@" >/dev/null
  cmake --build "$dir" -- -j"$(nproc)"
}

case "$job" in
  demo)
    build "$root/build"
    "$root/build/triview" demo -o triview-demo.png
    ;;
  impostors)
    build "$root/build"
    "$root/build/triview" demo --scene impostors -o triview-impostors.png
    ;;
  build)
    build "$root/build"
    ;;
  test)
    build "$root/build"
    ctest --test-dir "$root/build" --output-on-failure -j"$(nproc)"
    ;;
  asan)
    build "$root/build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTRIVIEW_SANITIZE=ON
    # The installed-library, offline-kernel and Slurm tests check packaging, kernel sources and
    # scheduling, which the sanitizers do not see into; the release suite runs them.
    ctest --test-dir "$root/build-asan" --output-on-failure -j"$(nproc)" -LE '^(install|kernels|slurm)$'
    ;;
  *)
    echo "usage: $0 [demo|impostors|build|test|asan]" >&2
    exit 2
    ;;
esac
