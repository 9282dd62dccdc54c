#!/usr/bin/env bash
# Rendering across processes (docs/distributed.md), measured on this machine:
#   1. overhead: the same render as 1 process x 2 threads and as mpirun -np 2 x 1 thread, in
#      REPS pairs (default 7), the order alternating from pair to pair so that a slow spell
#      of the shared machine falls on both; per pair and as medians: the process's wall time
#      (start-up, scene, BVH and output included; for mpirun, the whole job), the stats'
#      render time_s (root: from the first tile to the last gathered), and CPU time (user +
#      sys of every process: MPI and the communication threads included). The overhead is
#      the median of the pairs' ratios (each pair ran under the same load). Each pair also
#      runs an 8x8 render both ways, the fixed cost of the launch (mpirun, MPI start-up), and
#      the overhead net of it: (CPU 2 ranks - CPU 1 process) - (the same for the 8x8), over
#      the 1-process CPU time. AA_RAYS=64 makes the render 4x longer
#   2. the wire: bytes per tile message (from the root's gather stats) with every effect's
#      counts on, and the root's gather rate: a cheap render over many small tiles from 3
#      ranks, the root's time spent receiving and unpacking them
#   3. compare: a small comparison (reference, runs, uniform curve) as 1 process x 2 threads
#      and as 2 ranks x 1 thread, COMPARE_REPS pairs (default 3, 0 to skip), alternated; the
#      job's wall time and CPU time, medians and the median of the pairs' ratios, and that
#      both reports have the same relMSE (docs/distributed.md, "Comparisons and figures")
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
render=(render builtin:default --width 320 --height 240 --aa stratified --aa-rays "${AA_RAYS:-16}"
  --shadows uniform --shadow-rays 8 -q -o "")
tiny=(render builtin:default --width 8 --height 8 -q -o "")
calc() { awk "BEGIN { printf \"%.6f\", $1 }"; }
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
run_one() {
  /usr/bin/time -f "%e %U %S" -o "$out/one.time" "$bin" "${render[@]}" --threads 2 --stats "$out/one.json"
}
run_two() {
  /usr/bin/time -f "%e %U %S" -o "$out/two.time" \
    mpirun --oversubscribe -np 2 "$bin" "${render[@]}" --threads 1 --stats "$out/two.json"
}
run_tiny() {
  /usr/bin/time -f "%e %U %S" -o "$out/tiny-one.time" "$bin" "${tiny[@]}" --threads 2
  /usr/bin/time -f "%e %U %S" -o "$out/tiny-two.time" \
    mpirun --oversubscribe -np 2 "$bin" "${tiny[@]}" --threads 1
}
: > "$out/pairs"
for r in $(seq "$reps"); do
  if [ $((r % 2)) = 1 ]; then run_one; run_two; else run_two; run_one; fi
  run_tiny
  read -r w1 u1 s1 < "$out/one.time"
  read -r w2 u2 s2 < "$out/two.time"
  read -r tw1 tu1 ts1 < "$out/tiny-one.time"
  read -r tw2 tu2 ts2 < "$out/tiny-two.time"
  t1=$(jq .time_s "$out/one.json") t2=$(jq .time_s "$out/two.json")
  c1=$(calc "$u1 + $s1") c2=$(calc "$u2 + $s2")
  launch=$(calc "$tu2 + $ts2 - $tu1 - $ts1") launch_wall=$(calc "$tw2 - $tw1")
  net=$(calc "($c2 - $c1 - $launch) / $c1 * 100")
  echo "$w1 $t1 $c1 $w2 $t2 $c2 $launch $launch_wall $net" >> "$out/pairs"
  echo "mpi-bench: pair $r: 1x2 threads wall $w1 s, render $t1 s, cpu $c1 s; 2 ranks x 1 thread wall $w2 s, render $t2 s, cpu $c2 s; launch +$launch cpu-s +$launch_wall s wall; net $net %" >&2
  [ "$(jq .rays.total "$out/one.json")" = "$(jq .rays.total "$out/two.json")" ] ||
    { echo "mpi-bench: the two renders shot different rays" >&2; exit 1; }
done
col() { awk -v c="$1" '{ print $c }' "$out/pairs" | median; }
ratio() { awk -v a="$1" -v b="$2" '{ print ($b / $a - 1) * 100 }' "$out/pairs" | median; }

# A comparison: 7 renders (a 64-ray reference, uniform and TUM at 16, a curve of 1-8 rays).
compare_reps=${COMPARE_REPS:-3}
compare=(compare builtin:fig3 --effect aa --methods uniform,tum --max 16 --curve-max 8
  --reference-rays 64 --width 160 --height 120 --no-cache -q)
compare_one() {
  /usr/bin/time -f "%e %U %S" -o "$out/c1.time" "$bin" "${compare[@]}" --threads 2 --out "$out/c1"
}
compare_two() {
  /usr/bin/time -f "%e %U %S" -o "$out/c2.time" \
    mpirun --oversubscribe -np 2 "$bin" "${compare[@]}" --threads 1 --out "$out/c2" > /dev/null
}
: > "$out/compare-pairs"
for r in $(seq "$compare_reps"); do
  if [ $((r % 2)) = 1 ]; then compare_one > /dev/null; compare_two; else compare_two; compare_one > /dev/null; fi
  read -r w1 u1 s1 < "$out/c1.time"
  read -r w2 u2 s2 < "$out/c2.time"
  c1=$(calc "$u1 + $s1") c2=$(calc "$u2 + $s2")
  echo "$w1 $c1 $w2 $c2" >> "$out/compare-pairs"
  echo "mpi-bench: compare pair $r: 1x2 threads wall $w1 s, cpu $c1 s; 2 ranks x 1 thread wall $w2 s, cpu $c2 s" >&2
  [ "$(jq -c '[.runs[].relmse]' "$out/c1/results.json")" = "$(jq -c '[.runs[].relmse]' "$out/c2/results.json")" ] ||
    { echo "mpi-bench: the two comparisons measured different errors" >&2; exit 1; }
done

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
printf '| fixed cost of the launch (an 8x8 render both ways): CPU, wall | | +%.3f s, %+.3f s | |\n' "$(col 7)" "$(col 8)"
printf '| CPU overhead net of the launch | | | %+.1f %% |\n' "$(col 9)"
if [ "$compare_reps" -gt 0 ]; then
  ccol() { awk -v c="$1" '{ print $c }' "$out/compare-pairs" | median; }
  cratio() { awk -v a="$1" -v b="$2" '{ print ($b / $a - 1) * 100 }' "$out/compare-pairs" | median; }
  printf '| compare (7 renders), wall time of the job (median of %d pairs) | %.3f s | %.3f s | %+.1f %% |\n' "$compare_reps" "$(ccol 1)" "$(ccol 3)" "$(cratio 1 3)"
  printf '| compare (7 renders), CPU time | %.3f s | %.3f s | %+.1f %% |\n' "$(ccol 2)" "$(ccol 4)" "$(cratio 2 4)"
fi
printf '\n| measure | value |\n|---|---|\n'
printf '| tile messages gathered (1920x1080, 16x16 tiles, all effects on, 3 ranks) | %d |\n' "$messages"
printf '| bytes per tile message (mean; a full 16x16 tile is 33,032) | %.0f |\n' "$(calc "$bytes / $messages")"
printf '| root: time receiving + unpacking them | %.4f s |\n' "$seconds"
printf '| root gather rate | %.0f MB/s, %.0f tiles/s |\n' "$(calc "$bytes / $seconds / 1e6")" \
  "$(calc "$messages / $seconds")"
