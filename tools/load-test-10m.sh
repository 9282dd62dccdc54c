#!/usr/bin/env bash
# Load test: a ~10M-triangle binary PLY (a wavy height field), rendered by the real CLI at a
# small size. Prints the time to load the mesh and build the BVH, the render time and the peak
# resident memory, then deletes the generated files. Not part of CI (about a minute).
#   tools/load-test-10m.sh [BUILD_DIR]      default build/ (tools/setup.sh builds it)
# The render must either succeed within memory or be refused with a message (memory_budget.h).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build}
[ -x "$build_dir/adaptrace" ] || build_dir=$(tools/setup.sh)
work=$(mktemp -d /tmp/adaptrace-load-test.XXXXXX)
trap 'rm -rf "$work"' EXIT

# 2237 x 2237 vertices: 2 * 2236^2 = 9,999,392 triangles.
python3 - "$work/terrain.ply" <<'EOF'
import math, struct, sys
n = 2237
with open(sys.argv[1], "wb") as f:
    f.write((f"ply\nformat binary_little_endian 1.0\nelement vertex {n * n}\n"
             "property float x\nproperty float y\nproperty float z\n"
             f"element face {2 * (n - 1) ** 2}\nproperty list uchar uint vertex_indices\n"
             "end_header\n").encode())
    for i in range(n):
        z = -1 + 2 * i / (n - 1)
        row = []
        for j in range(n):
            x = -1 + 2 * j / (n - 1)
            row += (x, 0.05 * math.sin(40 * x) * math.cos(30 * z), z)
        f.write(struct.pack(f"<{3 * n}f", *row))
    face = struct.Struct("<B3I")
    for i in range(n - 1):
        out = bytearray()
        for j in range(n - 1):
            a = i * n + j
            out += face.pack(3, a, a + n, a + 1)
            out += face.pack(3, a + 1, a + n, a + n + 1)
        f.write(out)
EOF
cat > "$work/scene.json" <<'EOF'
{
  "camera": {"eye": [0, 1.6, 2.2], "target": [0, 0, 0], "fov": 45},
  "image": {"width": 160, "height": 120},
  "materials": {"ground": {"diffuse": [0.6, 0.55, 0.5]}},
  "lights": [{"type": "point", "position": [1, 3, 2], "intensity": 12}],
  "objects": [{"type": "mesh", "file": "terrain.ply", "material": "ground"}]
}
EOF
echo "load test: $(du -h "$work/terrain.ply" | cut -f1) PLY, 9999392 triangles" >&2

status=0
if [ -x /usr/bin/time ]; then
  /usr/bin/time -v "$build_dir/adaptrace" render "$work/scene.json" -q -o "$work/out.png" \
    --stats "$work/stats.json" 2>"$work/time.txt" || status=$?
  wall=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$work/time.txt")
  rss_kib=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$work/time.txt")
else
  start=$(date +%s.%N)
  "$build_dir/adaptrace" render "$work/scene.json" -q -o "$work/out.png" \
    --stats "$work/stats.json" 2>"$work/time.txt" &
  pid=$!
  rss_kib=0
  while kill -0 $pid 2>/dev/null; do
    hwm=$(sed -n 's/^VmHWM:[[:space:]]*\([0-9]*\) kB/\1/p' /proc/$pid/status 2>/dev/null || true)
    [ -n "$hwm" ] && rss_kib=$hwm
    sleep 0.2
  done
  wait $pid || status=$?
  wall=$(echo "$(date +%s.%N) - $start" | bc)
fi
if [ $status -ne 0 ]; then
  echo "load test: adaptrace exited with $status:" >&2
  grep -v "^\s" "$work/time.txt" | grep -v "Command being timed" >&2 || true
  exit $status
fi
render_s=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["time_s"])' "$work/stats.json")
python3 - "$wall" "$render_s" "$rss_kib" <<'EOF'
import sys
wall, render, rss = sys.argv[1], float(sys.argv[2]), int(sys.argv[3])
parts = [float(p) for p in wall.split(":")]
seconds = sum(p * 60 ** (len(parts) - 1 - i) for i, p in enumerate(parts))
print(f"triangles: 9999392")
print(f"load + BVH + write: {seconds - render:.1f} s")
print(f"render (160x120):   {render:.2f} s")
print(f"total wall:         {seconds:.1f} s")
print(f"peak RSS:           {rss / 1024 / 1024:.2f} GiB ({rss / 9999392 * 1024:.0f} bytes per triangle)")
EOF
