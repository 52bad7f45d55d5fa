#!/usr/bin/env bash
# The exact kernel against the fast one (issue 6, item 4).
#   bench/kernel_bench.sh [RUNS]     (Release build in build/, default 3 runs; needs python3)
# For each scene: the median wall time of `faisceau map --kernel exact` and
# `--kernel fast` over RUNS runs (load and 3-G-map included), and the
# stages of the last run from the map's own stats (paint: the front-to-back
# loop; shadows; output: merge, snap rounding, 2-G-map). The meshes and the
# generated scenes lose their lights (the direct map alone); the Cornell box
# and the lit bunny keep theirs (shadows). Prints a Markdown table.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-3}
bin=build/bin/faisceau
work=$(mktemp -d)
trap 'rm -rf "$work" data/scenes/.plain-bunny.json' EXIT

$bin generate sphere --triangles 75000 -o "$work/sphere75k.json" >/dev/null
$bin generate city --boxes 10000 --view street -o "$work/city10000-street.json" >/dev/null
$bin generate city --boxes 1000 --view above -o "$work/city1000-above.json" >/dev/null
for scene in "$work"/*.json; do bench/plain_scene.py "$scene" "$scene"; done
bench/plain_scene.py data/scenes/bunny.json data/scenes/.plain-bunny.json

source bench/timing.sh

echo "| scene | exact (s) | fast (s) | exact / fast | paint exact / fast (s) | shadows exact / fast (s) | output exact / fast (s) | regions exact / fast |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|"
for scene in data/scenes/.plain-bunny.json "$work/sphere75k.json" "$work/city10000-street.json" \
             "$work/city1000-above.json" data/scenes/polyhedra.json data/scenes/cornell-box.json data/scenes/bunny.json; do
  name=$(basename "$scene" .json)
  case $name in .plain-bunny) name=bunny ;; bunny) name="bunny, lit (shadows)" ;; cornell-box) name="cornell-box (shadows)" ;; esac
  for kernel in exact fast; do
    t=$(for i in $(seq "$runs"); do seconds $bin map "$scene" --kernel $kernel -o "$work/$kernel.json"; done | median)
    eval "t_$kernel=$t"
  done
  both() { printf "%.3f / %.3f" "$(stat "$1" "$work/exact.json")" "$(stat "$1" "$work/fast.json")"; }
  regions() { grep -o '"id": ' "$1" | wc -l; }
  printf "| %s | %.3f | %.3f | %.1f | %s | %s | %s | %s / %s |\n" "$name" "$t_exact" "$t_fast" \
    "$(echo "$t_exact / $t_fast" | bc -l)" "$(both seconds_paint)" "$(both seconds_shadows)" "$(both seconds_output)" \
    "$(regions "$work/exact.json")" "$(regions "$work/fast.json")"
done
