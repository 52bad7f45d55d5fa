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

echo "| scene | triangles | info (s) | map (s) | map / info | load | 3-G-map | volumes built | prepare | order+beams+paint | output | faces classified | regions | classified / region |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
for scene in data/scenes/.plain-bunny.json "$work/sphere75k.json" "$work/city1000-street.json" "$work/city10000-street.json" \
             "$work/city1000-above.json" "$work/city10000-above.json" "$work/subpixel.json"; do
  name=$(basename "$scene" .json); name=${name#.plain-}
  info=$(for i in $(seq "$runs"); do seconds $bin info "$scene"; done | median)
  map=$(for i in $(seq "$runs"); do seconds $bin map "$scene" -o "$work/m.json"; done | median)
  faces=$(stat scene_faces "$work/m.json")
  load=$(stat seconds_load "$work/m.json")
  gmap=$(stat seconds_scene_map "$work/m.json")
  volumes="$(stat scene_volumes_built "$work/m.json") / $(stat scene_volumes "$work/m.json")"
  prep=$(stat seconds_prepare "$work/m.json")
  order=$(stat seconds_order "$work/m.json")
  paint=$(stat seconds_paint "$work/m.json")
  out=$(stat seconds_output "$work/m.json")
  classified=$(stat faces_classified "$work/m.json")
  regions=$(grep -o '"id": ' "$work/m.json" | wc -l)
  printf "| %s | %s | %.3f | %.3f | %.1f | %.3f | %.3f | %s | %.3f | %.3f | %.3f | %s | %s | %.1f |\n" "$name" "$faces" "$info" \
    "$map" "$(echo "$map / $info" | bc -l)" "$load" "$gmap" "$volumes" "$prep" "$(echo "$order + $paint" | bc -l)" "$out" \
    "$classified" "$regions" \
    "$(echo "$classified / $regions" | bc -l)"
done

# The street-city target (10k boxes within 3x the time of 1k): the two
# maps timed in turn, so that the machine's drift touches both alike, and
# the median of the RUNS paired ratios; end to end, and the visibility
# stages alone (prepare, loop, output: without loading and the 3-G-map).
for i in $(seq "$runs"); do
  t1=$(seconds $bin map "$work/city1000-street.json" -o "$work/m1.json")
  t10=$(seconds $bin map "$work/city10000-street.json" -o "$work/m10.json")
  v1=$(echo "$(stat seconds_prepare "$work/m1.json") + $(stat seconds_order "$work/m1.json") + $(stat seconds_paint "$work/m1.json") + $(stat seconds_output "$work/m1.json")" | bc -l)
  v10=$(echo "$(stat seconds_prepare "$work/m10.json") + $(stat seconds_order "$work/m10.json") + $(stat seconds_paint "$work/m10.json") + $(stat seconds_output "$work/m10.json")" | bc -l)
  echo "$(echo "$t10 / $t1" | bc -l) $(echo "$v10 / $v1" | bc -l)"
done >"$work/ratios"
printf "\nstreet city 10k / 1k, median of %s paired runs: %.1fx end to end, %.1fx the visibility stages\n" "$runs" \
  "$(cut -d' ' -f1 "$work/ratios" | median)" "$(cut -d' ' -f2 "$work/ratios" | median)"
