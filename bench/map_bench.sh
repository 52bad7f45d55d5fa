#!/usr/bin/env bash
# Speed of the exact image map (issue: direct visibility, item 8).
#   bench/map_bench.sh [RUNS]     (Release build in build/, default 3 runs)
# For each benchmark scene, without its lights (the direct map; shadows
# are measured by bench/effects_bench.sh): the median wall time of `faisceau map` over RUNS
# runs, its stages from the map's own stats, faces classified against faces
# visible, and as a baseline measured in the same script the median time of
# `faisceau info` (load + 3-G-map) on the same scene. Prints a Markdown table.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-3}
bin=build/bin/faisceau
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

$bin generate sphere --triangles 75000 -o "$work/sphere75k.json" >/dev/null
for n in 1000 10000; do
  for view in street above; do
    $bin generate city --boxes $n --view $view -o "$work/city${n}-$view.json" >/dev/null
  done
done
$bin generate subpixel -o "$work/subpixel.json" >/dev/null
# The direct map alone: the generated scenes lose their lights (shadows
# are bench/effects_bench.sh's); the bunny's plain copy sits beside it.
for scene in "$work"/*.json; do bench/plain_scene.py "$scene" "$scene"; done
bench/plain_scene.py data/scenes/bunny.json data/scenes/.plain-bunny.json
trap 'rm -rf "$work" data/scenes/.plain-bunny.json' EXIT

source bench/timing.sh

echo "| scene | triangles | info (s) | map (s) | map / info | load | 3-G-map | prepare | order+beams+paint | output | faces classified | regions | classified / region |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
for scene in data/scenes/.plain-bunny.json "$work/sphere75k.json" "$work/city1000-street.json" "$work/city10000-street.json" \
             "$work/city1000-above.json" "$work/city10000-above.json" "$work/subpixel.json"; do
  name=$(basename "$scene" .json); name=${name#.plain-}
  info=$(for i in $(seq "$runs"); do seconds $bin info "$scene"; done | median)
  map=$(for i in $(seq "$runs"); do seconds $bin map "$scene" -o "$work/m.json"; done | median)
  faces=$(stat scene_faces "$work/m.json")
  load=$(stat seconds_load "$work/m.json")
  gmap=$(stat seconds_scene_map "$work/m.json")
  prep=$(stat seconds_prepare "$work/m.json")
  order=$(stat seconds_order "$work/m.json")
  paint=$(stat seconds_paint "$work/m.json")
  out=$(stat seconds_output "$work/m.json")
  classified=$(stat faces_classified "$work/m.json")
  regions=$(grep -o '"id": ' "$work/m.json" | wc -l)
  printf "| %s | %s | %.3f | %.3f | %.1f | %.3f | %.3f | %.3f | %.3f | %.3f | %s | %s | %.1f |\n" "$name" "$faces" "$info" \
    "$map" "$(echo "$map / $info" | bc -l)" "$load" "$gmap" "$prep" "$(echo "$order + $paint" | bc -l)" "$out" \
    "$classified" "$regions" \
    "$(echo "$classified / $regions" | bc -l)"
done
