#!/usr/bin/env bash
# Rendering across processes (docs/distributed.md), measured on this machine:
#   1. overhead: the same render as 1 process x 2 threads and as mpirun -np 2 x 1 thread,
#      alternated REPS times (default 3); the fastest of each, by the stats' render time_s
#   2. the wire: bytes per tile message (from the root's gather stats) with every effect's
#      counts on, and the root's gather rate: a cheap render over many small tiles from 3
#      ranks, the root's time spent receiving and unpacking them
#   tools/mpi-bench.sh [BUILD_DIR] [REPS]      prints a table; needs mpirun and jq
set -euo pipefail
build=${1:-build}
reps=${2:-3}
bin=$build/adaptrace
[ -x "$bin" ] || { echo "mpi-bench: no $bin" >&2; exit 1; }
command -v mpirun > /dev/null || { echo "mpi-bench: no mpirun (tools/setup.sh installs it)" >&2; exit 1; }
command -v jq > /dev/null || { echo "mpi-bench: needs jq" >&2; exit 1; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

# A render of a few seconds on 2 cores: the default scene, 16 stratified AA rays, soft
# shadows. Both runs shoot the same rays (checked below).
render=(render builtin:default --width 480 --height 360 --aa stratified --aa-rays 16
  --shadows uniform --shadow-rays 8 -q -o "")
best_one=1e9 best_two=1e9
for r in $(seq "$reps"); do
  "$bin" "${render[@]}" --threads 2 --stats "$out/one.json"
  mpirun --oversubscribe -np 2 "$bin" "${render[@]}" --threads 1 --stats "$out/two.json"
  one=$(jq .time_s "$out/one.json") two=$(jq .time_s "$out/two.json")
  echo "mpi-bench: run $r: 1x2 threads $one s, 2 ranks x 1 thread $two s" >&2
  best_one=$(echo "if ($one < $best_one) $one else $best_one" | bc -l)
  best_two=$(echo "if ($two < $best_two) $two else $best_two" | bc -l)
done
[ "$(jq .rays.total "$out/one.json")" = "$(jq .rays.total "$out/two.json")" ] ||
  { echo "mpi-bench: the two renders shot different rays" >&2; exit 1; }
overhead=$(echo "($best_two / $best_one - 1) * 100" | bc -l)

# The wire: every effect on, so that a tile carries every count layer; tiny work per pixel.
wire=(render builtin:default --width 1920 --height 1080 --aa uniform --aa-rays 1 --shadows uniform
  --shadow-rays 1 --glossy uniform --glossy-rays 1 --motion uniform --motion-rays 1 --dof uniform
  --dof-rays 1 --threads 1 -q -o "")
mpirun --oversubscribe -np 3 "$bin" "${wire[@]}" --stats "$out/wire.json"
messages=$(jq .gather.messages "$out/wire.json") bytes=$(jq .gather.bytes "$out/wire.json")
seconds=$(jq .gather.seconds "$out/wire.json")

printf '| measure | value |\n|---|---|\n'
printf '| 1 process x 2 threads, render time_s (fastest of %d) | %.3f s |\n' "$reps" "$best_one"
printf '| 2 ranks x 1 thread, render time_s (fastest of %d) | %.3f s |\n' "$reps" "$best_two"
printf '| overhead of 2 ranks | %+.1f %% |\n' "$overhead"
printf '| tile messages gathered (1920x1080, 16x16 tiles, all effects, 3 ranks) | %d |\n' "$messages"
printf '| bytes per 16x16 tile message | %.0f |\n' "$(echo "$bytes / $messages" | bc -l)"
printf '| root: time receiving + unpacking | %.3f s |\n' "$seconds"
printf '| root gather rate | %.0f MB/s, %.0f tiles/s |\n' "$(echo "$bytes / $seconds / 1e6" | bc -l)" \
  "$(echo "$messages / $seconds" | bc -l)"
