#!/usr/bin/env bash
# Rendering across processes (docs/distributed.md), measured on this machine:
#   1. overhead: the same render as 1 process x 2 threads and as mpirun -np 2 x 1 thread, in
#      REPS pairs (default 7), the order alternating from pair to pair so that a slow spell
#      of the shared machine falls on both; per pair and as medians: the process's wall time
#      (start-up, scene, BVH and output included; for mpirun, the whole job), the stats'
#      render time_s (root: from the first tile to the last gathered), and CPU time (user +
#      sys of every process: MPI and the communication threads included). The overhead is
#      the median of the pairs' ratios (each pair ran under the same load)
#   2. the wire: bytes per tile message (from the root's gather stats) with every effect's
#      counts on, and the root's gather rate: a cheap render over many small tiles from 3
#      ranks, the root's time spent receiving and unpacking them
#   tools/mpi-bench.sh [BUILD_DIR] [REPS]      prints a table; needs mpirun and jq
set -euo pipefail
build=${1:-build}
reps=${2:-7}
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
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
run_one() {
  /usr/bin/time -f "%e %U %S" -o "$out/one.time" "$bin" "${render[@]}" --threads 2 --stats "$out/one.json"
}
run_two() {
  /usr/bin/time -f "%e %U %S" -o "$out/two.time" \
    mpirun --oversubscribe -np 2 "$bin" "${render[@]}" --threads 1 --stats "$out/two.json"
}
: > "$out/pairs"
for r in $(seq "$reps"); do
  if [ $((r % 2)) = 1 ]; then run_one; run_two; else run_two; run_one; fi
  read -r w1 u1 s1 < "$out/one.time"
  read -r w2 u2 s2 < "$out/two.time"
  t1=$(jq .time_s "$out/one.json") t2=$(jq .time_s "$out/two.json")
  c1=$(calc "$u1 + $s1") c2=$(calc "$u2 + $s2")
  echo "$w1 $t1 $c1 $w2 $t2 $c2" >> "$out/pairs"
  echo "mpi-bench: pair $r: 1x2 threads wall $w1 s, render $t1 s, cpu $c1 s; 2 ranks x 1 thread wall $w2 s, render $t2 s, cpu $c2 s" >&2
  [ "$(jq .rays.total "$out/one.json")" = "$(jq .rays.total "$out/two.json")" ] ||
    { echo "mpi-bench: the two renders shot different rays" >&2; exit 1; }
done
col() { awk -v c="$1" '{ print $c }' "$out/pairs" | median; }
ratio() { awk -v a="$1" -v b="$2" '{ print ($b / $a - 1) * 100 }' "$out/pairs" | median; }

# The wire: every effect on, so that a tile carries every count layer; tiny work per pixel.
wire=(render builtin:default --width 1920 --height 1080 --aa uniform --aa-rays 1 --shadows uniform
  --shadow-rays 1 --glossy uniform --glossy-rays 1 --motion uniform --motion-rays 1 --dof uniform
  --dof-rays 1 --threads 1 -q -o "")
mpirun --oversubscribe -np 3 "$bin" "${wire[@]}" --stats "$out/wire.json" 2> /dev/null
messages=$(jq .gather.messages "$out/wire.json") bytes=$(jq .gather.bytes "$out/wire.json")
seconds=$(jq .gather.seconds "$out/wire.json")

printf '| measure (median of %d interleaved pairs) | 1 process x 2 threads | 2 ranks x 1 thread | overhead (median of the pairs) |\n|---|---|---|---|\n' "$reps"
printf '| wall time of the process / job | %.3f s | %.3f s | %+.1f %% |\n' "$(col 1)" "$(col 4)" "$(ratio 1 4)"
printf '| render time_s (stats) | %.3f s | %.3f s | %+.1f %% |\n' "$(col 2)" "$(col 5)" "$(ratio 2 5)"
printf '| CPU time, user + sys of every process | %.3f s | %.3f s | %+.1f %% |\n' "$(col 3)" "$(col 6)" "$(ratio 3 6)"
printf '\n| measure | value |\n|---|---|\n'
printf '| tile messages gathered (1920x1080, 16x16 tiles, all effects on, 3 ranks) | %d |\n' "$messages"
printf '| bytes per tile message (mean; a full 16x16 tile is 27,872) | %.0f |\n' "$(calc "$bytes / $messages")"
printf '| root: time receiving + unpacking them | %.4f s |\n' "$seconds"
printf '| root gather rate | %.0f MB/s, %.0f tiles/s |\n' "$(calc "$bytes / $seconds / 1e6")" \
  "$(calc "$messages / $seconds")"
