#!/usr/bin/env bash
# Renders every method of every effect (and the built-in figure scenes) small, into a folder
# of EXR files (colour and ray-count layers), so that two builds can be byte-compared:
#   tools/render-matrix.sh BUILD_DIR OUT_DIR [-- FLAGS] render the matrix with BUILD_DIR/adaptrace,
#                                                       FLAGS added to every render (e.g.
#                                                       --light-sampling area)
#   tools/render-matrix.sh --compare DIR_A DIR_B        exit 1 unless every file is the same bits
# CI renders it with the default build and with -DADAPTRACE_CPU=default and compares them.
set -euo pipefail
usage() {
  echo "usage: tools/render-matrix.sh BUILD_DIR OUT_DIR [-- FLAGS] | --compare DIR_A DIR_B" >&2
  exit 2
}
if [ "${1:-}" = "--compare" ]; then
  [ $# -eq 3 ] || usage
  a=$2 b=$3 status=0 n=0
  shopt -s nullglob
  for f in "$a"/*.exr; do
    n=$((n + 1))
    name=$(basename "$f")
    if [ ! -f "$b/$name" ]; then
      echo "render-matrix: $name is in $a but not in $b" >&2
      status=1
    elif ! cmp -s "$f" "$b/$name"; then
      echo "render-matrix: $name differs between $a and $b" >&2
      status=1
    fi
  done
  [ "$n" -gt 0 ] || { echo "render-matrix: no renders in $a" >&2; exit 1; }
  for f in "$b"/*.exr; do
    [ -f "$a/$(basename "$f")" ] || { echo "render-matrix: $(basename "$f") is in $b but not in $a" >&2; status=1; }
  done
  [ $status -eq 0 ] && echo "render-matrix: $n renders, the same bits in $a and $b"
  exit $status
fi
[ $# -ge 2 ] || usage
bin=$1/adaptrace out=$2
shift 2
extra=()
if [ $# -gt 0 ]; then
  [ "$1" = "--" ] || usage
  shift
  extra=("$@")
fi
[ -x "$bin" ] || { echo "render-matrix: no $bin (build it first: tools/setup.sh)" >&2; exit 1; }
mkdir -p "$out"
size=(--width 64 --height 48 --threads 2 -q -o "")
run() {
  local name=$1
  shift
  "$bin" render "$@" "${size[@]}" ${extra[@]+"${extra[@]}"} --exr "$out/$name.exr"
}
for m in none uniform stratified sqm fum tum; do run "aa-$m" builtin:fig3 --aa "$m" --aa-rays 16; done
run aa-sqm-reuse builtin:fig3 --aa sqm --aa-sqm-reuse true
for m in hard uniform sqm fpm tpm; do run "shadows-$m" builtin:fig5 --shadows "$m" --shadow-rays 32; done
run shadows-uniform-few builtin:fig5 --shadows uniform --shadow-rays 3
for m in mirror uniform adaptive; do run "glossy-$m" builtin:fig7 --glossy "$m" --glossy-rays 32; done
for m in none uniform jittered adaptive; do run "motion-$m" builtin:fig8 --motion "$m" --motion-rays 16; done
# Depth of field needs a lens: the default scene with an aperture.
"$bin" scene export default -o "$out/lens.json" > /dev/null
sed -i 's/"aperture": 0,/"aperture": 0.12,/' "$out/lens.json"
grep -q '"aperture": 0.12,' "$out/lens.json" || { echo "render-matrix: no aperture in the lens scene" >&2; exit 1; }
for m in none uniform; do run "dof-$m" "$out/lens.json" --dof "$m" --dof-rays 8; done
for s in default fig1 fig2 fig11 fig12; do run "scene-$s" "builtin:$s"; done
run combined "$out/lens.json" --aa tum --shadows tpm --glossy adaptive --motion uniform --dof uniform --seed 7
