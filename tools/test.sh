#!/usr/bin/env bash
# Sets up (packages + build, as needed) and runs the test suite with CTest.
#   tools/test.sh              the whole suite, Release, in build/
#   tools/test.sh --sanitize   the whole suite under ASan + UBSan, in build-sanitize/
#   tools/test.sh --tsan       the threaded tests (renderer, determinism of every method,
#                              interrupts of a real process) under ThreadSanitizer, in build-tsan/
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--baseline" ]; then
  echo "tools/test.sh: build-baseline/ has only the CLI (tools/render-matrix.sh compares it)" >&2
  exit 2
fi
build_dir=$(tools/setup.sh "$@")
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
# Leaks inside assimp's readers on malformed files are assimp's (tools/lsan.supp says which).
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tools/lsan.supp:print_suppressions=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
ctest_args=()
if [ "${1:-}" = "--tsan" ]; then
  # TBB and Embree are not instrumented: tools/tsan.supp says what is suppressed and why.
  # The CLI processes the interrupt tests start inherit these options.
  export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/tools/tsan.supp}
  ctest_args=(-R '^(Renderer\.|[A-Za-z]*/?Determinism\.|[A-Za-z]*/?Interrupt\.)')
fi
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" "${ctest_args[@]}"
