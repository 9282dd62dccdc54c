#!/usr/bin/env bash
# The `auto` pixel methods against stratified sampling at equal error (issue 20), as a user
# would measure them: renders of a scene with uniform and auto settings, each diffed against
# a converged reference. Prints one line per render: label, camera rays, total rays, time,
# relMSE against the reference, the stats' estimated_relmse.
#
#   tools/auto-bench.sh BUILD OUT SCENE "COMMON FLAGS" "REFERENCE FLAGS" "RUN FLAGS" ...
# e.g.
#   tools/auto-bench.sh build /tmp/ab builtin:fig3 "--width 160 --height 120" \
#     "--aa stratified --aa-rays 1024" "--aa stratified --aa-rays 64" \
#     "--aa auto --aa-rays 1024 --target-error 1e-4"
set -euo pipefail
build=$1 out=$2 scene=$3 common=$4 reference=$5
shift 5
cli="$build/adaptrace"
mkdir -p "$out"
name=$(echo "$scene" | tr ':/' '__')
ref="$out/$name-reference.exr"
if [[ ! -f $ref ]]; then
  # shellcheck disable=SC2086
  "$cli" render "$scene" $common $reference --seed 99 -q -o '' --exr "$ref"
fi
for run in "$@"; do
  label=$(echo "$run" | tr -s ' -' '_')
  exr="$out/$name$label.exr" stats="$out/$name$label.json"
  # shellcheck disable=SC2086
  "$cli" render "$scene" $common $run --seed 1 -q -o '' --exr "$exr" --stats "$stats"
  relmse=$("$cli" diff "$exr" "$ref" --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["relmse"])')
  python3 - "$stats" "$relmse" "$run" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
est = s.get("estimated_relmse")
print(f'{sys.argv[3]:<60} camera {s["rays"]["camera"]:>10} total {s["rays"]["total"]:>11} '
      f'time {s["time_s"]:7.2f} s relmse {float(sys.argv[2]):.3e} estimated '
      + (f'{est:.3e}' if est is not None else '-'))
PY
done
