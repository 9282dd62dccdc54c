#!/usr/bin/env bash
# Rendering across processes (docs/distributed.md), measured on this machine:
#   1. overhead: the same render as 1 process x 2 threads and as mpirun -np 2 x 1 thread,
#      alternated REPS times (default 3); the fastest of each, by the stats' render time_s
#      (root: from the first tile to the last gathered) and by CPU time (user + sys of every
#      process: start-up, scene, BVH, MPI and the communication threads included), which is
#      the steadier figure on a shared machine where wall time is the share of the cores a
#      process gets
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
render=(render builtin:default --width 320 --height 240 --aa stratified --aa-rays 16
  --shadows uniform --shadow-rays 8 -q -o "")
calc() { awk "BEGIN { printf \"%.6f\", $1 }"; }
best_one=1e9 best_two=1e9 cpu_one=1e9 cpu_two=1e9
for r in $(seq "$reps"); do
  /usr/bin/time -f "%U %S" -o "$out/one.time" "$bin" "${render[@]}" --threads 2 --stats "$out/one.json"
  /usr/bin/time -f "%U %S" -o "$out/two.time" \
    mpirun --oversubscribe -np 2 "$bin" "${render[@]}" --threads 1 --stats "$out/two.json"
  one=$(jq .time_s "$out/one.json") two=$(jq .time_s "$out/two.json")
  c1=$(awk '{ print $1 + $2 }' "$out/one.time") c2=$(awk '{ print $1 + $2 }' "$out/two.time")
  echo "mpi-bench: run $r: 1x2 threads $one s (cpu $c1 s), 2 ranks x 1 thread $two s (cpu $c2 s)" >&2
  best_one=$(calc "$one < $best_one ? $one : $best_one")
  best_two=$(calc "$two < $best_two ? $two : $best_two")
  cpu_one=$(calc "$c1 < $cpu_one ? $c1 : $cpu_one")
  cpu_two=$(calc "$c2 < $cpu_two ? $c2 : $cpu_two")
done
[ "$(jq .rays.total "$out/one.json")" = "$(jq .rays.total "$out/two.json")" ] ||
  { echo "mpi-bench: the two renders shot different rays" >&2; exit 1; }

# The wire: every effect on, so that a tile carries every count layer; tiny work per pixel.
wire=(render builtin:default --width 1920 --height 1080 --aa uniform --aa-rays 1 --shadows uniform
  --shadow-rays 1 --glossy uniform --glossy-rays 1 --motion uniform --motion-rays 1 --dof uniform
  --dof-rays 1 --threads 1 -q -o "")
mpirun --oversubscribe -np 3 "$bin" "${wire[@]}" --stats "$out/wire.json" 2> /dev/null
messages=$(jq .gather.messages "$out/wire.json") bytes=$(jq .gather.bytes "$out/wire.json")
seconds=$(jq .gather.seconds "$out/wire.json")

printf '| measure | value |\n|---|---|\n'
printf '| 1 process x 2 threads: render time_s, CPU time (fastest of %d) | %.3f s, %.3f s |\n' "$reps" "$best_one" "$cpu_one"
printf '| 2 ranks x 1 thread: render time_s, CPU time (fastest of %d) | %.3f s, %.3f s |\n' "$reps" "$best_two" "$cpu_two"
printf '| overhead of 2 ranks: render time_s, CPU time | %+.1f %%, %+.1f %% |\n' "$(calc "($best_two / $best_one - 1) * 100")" \
  "$(calc "($cpu_two / $cpu_one - 1) * 100")"
printf '| tile messages gathered (1920x1080, 16x16 tiles, all effects on, 3 ranks) | %d |\n' "$messages"
printf '| bytes per tile message (mean; a full 16x16 tile is 27,872) | %.0f |\n' "$(calc "$bytes / $messages")"
printf '| root: time receiving + unpacking them | %.4f s |\n' "$seconds"
printf '| root gather rate | %.0f MB/s, %.0f tiles/s |\n' "$(calc "$bytes / $seconds / 1e6")" \
  "$(calc "$messages / $seconds")"
