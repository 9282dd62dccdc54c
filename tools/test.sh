#!/usr/bin/env bash
# Sets up (packages + build, as needed) and runs the whole test suite with CTest.
#   tools/test.sh [--sanitize]   the second form builds and tests under ASan + UBSan
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=$(tools/setup.sh "$@")
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)"
