#!/usr/bin/env bash
# Sets up (packages + build, as needed) and renders the built-in default scene, with the
# heatmaps of where its adaptive methods spent their rays next to the image.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=$(tools/setup.sh)
mkdir -p out
# The summary (stderr) gives the rays per effect; the "wrote" lines (stdout) each file,
# the heatmaps with their scale.
"$build_dir/adaptrace" render -o out/default.png --heatmap out/default-heat.png "$@"
echo "adaptrace: the image is $(pwd)/out/default.png"
echo "adaptrace: where the rays went: $(pwd)/out/default-heat-combined.png (all rays per pixel)" \
  "and out/default-heat-<effect>.png per effect"
