#!/usr/bin/env bash
# Installs what adaptrace needs from Debian 12 (only what is missing) and builds it.
#   tools/setup.sh [--sanitize|--tsan|--baseline]
#     -> build/ (Release), build-sanitize/ (ASan + UBSan), build-tsan/ (ThreadSanitizer) or
#        build-baseline/ (Release CLI only, -DADAPTRACE_CPU=default: the SSE2 code paths)
# Idempotent: with everything installed and nothing changed it returns in seconds.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(cmake ninja-build g++ ccache pkg-config libembree-dev libtbb-dev libopenexr-dev libstb-dev
  nlohmann-json3-dev libcli11-dev libfmt-dev libgtest-dev libgmock-dev libbenchmark-dev
  libassimp-dev assimp-testmodels libboost-dev libopenmpi-dev openmpi-bin)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "adaptrace setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  [ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq "${missing[@]}" >&2
fi

build_dir=build
build_targets=()
cmake_args=(-G Ninja -DCMAKE_BUILD_TYPE=Release)
if [ "${1:-}" = "--sanitize" ]; then
  build_dir=build-sanitize
  # -O1 -g1: quick to build and still fast enough to run the suite; asserts on.
  cmake_args=(-G Ninja -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g1"
    -DADAPTRACE_SANITIZE=ON -DADAPTRACE_BUILD_BENCH=OFF)
elif [ "${1:-}" = "--tsan" ]; then
  build_dir=build-tsan
  # -O1 -g1 (asserts on): TSan slows the renderer 5-15x, so keep the code optimised.
  cmake_args=(-G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1"
    -DADAPTRACE_TSAN=ON -DADAPTRACE_BUILD_BENCH=OFF)
elif [ "${1:-}" = "--baseline" ]; then
  build_dir=build-baseline
  # Any x86-64 (SSE2): the lane types' baseline branches, byte-compared with build/ by CI.
  cmake_args=(-G Ninja -DCMAKE_BUILD_TYPE=Release -DADAPTRACE_CPU=default
    -DADAPTRACE_BUILD_TESTS=OFF -DADAPTRACE_BUILD_BENCH=OFF)
  build_targets=(--target adaptrace)
elif [ -n "${1:-}" ]; then
  echo "usage: tools/setup.sh [--sanitize|--tsan|--baseline]" >&2
  exit 2
fi
if [ ! -f "$build_dir/build.ninja" ]; then
  cmake -S . -B "$build_dir" "${cmake_args[@]}" >&2
fi
cmake --build "$build_dir" -j "$(nproc)" "${build_targets[@]}" >&2
echo "$build_dir"
