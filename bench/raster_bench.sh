#!/usr/bin/env bash
# Speed of the exact raster against Cairo (issue 5, item 5).
#   bench/raster_bench.sh [RUNS]   (Release build with -DFAISCEAU_BENCH=ON in build/, default 3 runs)
# Makes the maps of the benchmark scenes with `faisceau map`, then times
# rasterize (flat and lit) and Cairo filling the same regions at 1024x768
# and 4096x3072 (build/bin/raster_bench). Prints a Markdown table.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-3}
bin=build/bin
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

$bin/faisceau generate sphere --triangles 75000 -o "$work/sphere75k.json" >/dev/null
for n in 1000 10000; do
  for view in street above; do
    $bin/faisceau generate city --boxes $n --view $view -o "$work/city${n}-$view.json" >/dev/null
  done
done
maps=()
for scene in data/scenes/bunny.json data/scenes/cornell-box.json "$work/sphere75k.json" "$work/city1000-street.json" \
             "$work/city10000-street.json" "$work/city1000-above.json" "$work/city10000-above.json"; do
  name=$(basename "$scene" .json)
  $bin/faisceau map "$scene" -o "$work/$name.json"
  maps+=("$work/$name.json")
done
$bin/raster_bench --runs "$runs" "${maps[@]}"
