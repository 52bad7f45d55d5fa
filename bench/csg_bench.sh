#!/usr/bin/env bash
# What the exact map's tessellation of CSG objects costs, in error and time
# (docs/scene-format.md, "CSG objects").
#   bench/csg_bench.sh [SEGMENTS...]   (Release build in build/; default 16 32 64 128 256)
# For data/scenes/csg-part.json at each "segments": the faces of the
# boolean's result, the load time (tessellation, exact booleans, rounding:
# the median of 3 `faisceau info` runs), the exact map and raster's time,
# and against `raytrace --shading flat --spp 256` of the true primitives
# (bench-error, one thread) the RMSE, the max error and the pixels off by
# more than 1/255 of the exact flat raster. At 640x480.
set -euo pipefail
cd "$(dirname "$0")/.."
source bench/timing.sh
bin=build/bin/faisceau
segments=("$@")
[ ${#segments[@]} -gt 0 ] || segments=(16 32 64 128 256)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The ray tracer's row of a bench-error CSV: rmse, max_abs, pixels_off.
traced() { awk -F, '$2 == "ray tracing" {print $6, $7, $8}' "$1"; }
mapped() { awk -F, '$2 == "exact map + raster" {print $4}' "$1"; }

echo "| segments | faces | load s | map + raster s | RMSE | max abs | pixels off |"
echo "|---:|---:|---:|---:|---:|---:|---:|"
for n in "${segments[@]}"; do
  scene=$work/csg-part-$n.json
  sed "s/\"backfaces\": \"culled\",/\"backfaces\": \"culled\", \"segments\": $n,/" data/scenes/csg-part.json >"$scene"
  faces=$($bin info "$scene" | awk '/^polygons:/ {print $2 - 1}')  # less the floor
  load=$(for r in 1 2 3; do $bin info "$scene" | awk '/^load seconds:/ {print $3}'; done | median)
  $bin bench-error "$scene" --spp 256 --kernel exact --threads 1 --quiet --csv "$work/$n.csv" >/dev/null
  read -r rmse max off < <(traced "$work/$n.csv")
  printf "| %s | %s | %.3f | %.2f | %.5f | %.3f | %s |\n" "$n" "$faces" "$load" "$(mapped "$work/$n.csv")" \
    "$rmse" "$max" "$off"
done
