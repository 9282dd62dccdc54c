#!/usr/bin/env bash
# Sets up (packages + build, as needed) and renders the built-in default scene.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=$(tools/setup.sh)
mkdir -p out
"$build_dir/adaptrace" render -o out/default.png "$@"
echo "adaptrace: wrote $(pwd)/out/default.png"
