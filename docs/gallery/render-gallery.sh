#!/bin/sh
# Renders the glTF gallery (docs/gallery.md) from Debian's assimp-testmodels:
#   docs/gallery/render-gallery.sh [BUILD_DIR]   (default: build)
# Each model is rendered as `adaptrace render MODEL` sees it (its own camera or framed, its
# lights or the default one) at 160x120, with 4 stratified camera rays per pixel; prints a
# Markdown table row per model: file, triangles, textures, load + BVH time (wall time minus
# the render's own), render time, peak memory (maximum resident set size).
set -eu
build=${1:-build}
models=/usr/share/assimp/models/glTF2
out=$(dirname "$0")
for entry in \
  "box-textured BoxTextured-glTF/BoxTextured.gltf" \
  "box-textured-glb BoxTextured-glTF-Binary/BoxTextured.glb" \
  "box-textured-embedded BoxTextured-glTF-Embedded/BoxTextured.gltf" \
  "box-textured-specgloss BoxTextured-glTF-pbrSpecularGlossiness/BoxTextured.gltf" \
  "box-textured-webgl BoxTextured-glTF-techniqueWebGL/BoxTextured.gltf" \
  "box-texcoords BoxTexcoords-glTF/boxTexcoords.gltf" \
  "box-bad-normals BoxBadNormals-glTF-Binary/BoxBadNormals.glb" \
  "engine 2CylinderEngine-glTF-Binary/2CylinderEngine.glb" \
  "cameras cameras/Cameras.gltf" \
  "clearcoat ClearCoat-glTF/ClearCoatTest.gltf" \
  "texture-transform textureTransform/TextureTransformTest.gltf" \
  "morph-cube glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf" \
  "simple-skin simple_skin/simple_skin.gltf" \
  "primitive-mode glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_13.gltf"; do
  name=${entry%% *}
  file=${entry#* }
  log=$(mktemp)
  /usr/bin/time -f "TIME %e %M" "$build/adaptrace" render "$models/$file" -o "$out/$name.png" \
    --width 160 --height 120 --aa stratified --aa-rays 4 --threads 1 --stats "$log.json" \
    >"$log" 2>&1 || { echo "| $file | failed: $(head -1 "$log") |"; continue; }
  wall=$(awk '/^TIME/ {print $2}' "$log")
  rss=$(awk '/^TIME/ {printf "%.0f", $3 / 1024}' "$log")
  render=$(sed -n 's/.* in \([0-9.]*\) s on .*/\1/p' "$log")
  load=$(awk -v w="$wall" -v r="$render" 'BEGIN {printf "%.2f", w - r}')
  notes=$(sed -n 's/^  import  //p' "$log" | paste -sd ';' | sed 's/;/; /g')
  echo "| [$name]($name.png) | \`$file\` | $load | $render | $rss | $notes |"
  rm -f "$log" "$log.json"
done
