#!/usr/bin/env bash
# The exact map on real meshes at ordinary image sizes, against sampling
# (the real-mesh issue, item 5).
#   bench/mesh_bench.sh [RUNS] [SCENE...]   (Release build in build/, default 3 runs; needs python3)
# For each scene of data/mesh-scenes/ (a CGAL sample mesh on a floor, two
# point lights; NAME at 320x240 and NAME-1280 at 1280x960), all in this one
# script, one thread each: `faisceau map` without the lights (the direct
# map) and with them, and `faisceau raytrace --spp 16` flat and lit, the
# median wall time of RUNS runs each, and their ratios. Then, for the
# unlit scenes at 320x240, the same map at 640x480, 1280x960 and
# 2560x1920 (--size): the exact map is the same picture scaled, its cost
# should not follow the pixels. Prints Markdown tables.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-3}
shift || true
bin=build/bin/faisceau
work=$(mktemp -d)
plain_files=()
trap 'rm -rf "$work" "${plain_files[@]}"' EXIT
source bench/timing.sh

scenes=("$@")
if [ ${#scenes[@]} -eq 0 ]; then
  for s in data/mesh-scenes/*.json; do
    case $(basename "$s") in .*) continue ;; esac
    scenes+=("$s")
  done
fi
plain_of() { echo "$(dirname "$1")/.plain-$(basename "$1")"; }  # beside it, so that mesh paths hold
for s in "${scenes[@]}"; do
  bench/plain_scene.py "$s" "$(plain_of "$s")"
  plain_files+=("$(plain_of "$s")")
done

time_map() { for i in $(seq "$runs"); do seconds $bin map "$@" -o "$work/m.json" --threads 1 --quiet; done | median; }
time_rt() { for i in $(seq "$runs"); do seconds $bin raytrace "$@" -o "$work/r.pfm" --spp 16 --threads 1 --quiet; done | median; }

echo "| scene | size | triangles | regions | map, no lights (s) | raytrace flat (s) | map / raytrace | map, 2 lights (s) | raytrace lit (s) | map / raytrace | lit / unlit map |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
for s in "${scenes[@]}"; do
  name=$(basename "$s" .json)
  plain=$(plain_of "$s")
  direct=$(time_map "$plain")
  regions=$(python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['regions']))" "$work/m.json")
  faces=$(stat scene_faces "$work/m.json")
  flat=$(time_rt "$plain" --shading flat)
  lit_map=$(time_map "$s")
  lit_rt=$(time_rt "$s" --shading lit)
  size=$(python3 -c "import json,sys; c=json.load(open(sys.argv[1]))['camera']; print('%dx%d' % (c['width'], c['height']))" "$s")
  printf "| %s | %s | %s | %s | %.2f | %.2f | %.1f | %.2f | %.2f | %.1f | %.1f |\n" "$name" "$size" "$faces" "$regions" \
    "$direct" "$flat" "$(echo "$direct / $flat" | bc -l)" "$lit_map" "$lit_rt" "$(echo "$lit_map / $lit_rt" | bc -l)" \
    "$(echo "$lit_map / $direct" | bc -l)"
done

echo
echo "| scene (no lights) | 320x240 (s) | 640x480 (s) | 1280x960 (s) | 2560x1920 (s) | slowest / fastest | faces visited per located point, 320 / 2560 |"
echo "|---|---:|---:|---:|---:|---:|---:|"
for s in "${scenes[@]}"; do
  name=$(basename "$s" .json)
  case $name in *-1280) continue ;; esac
  plain=$(plain_of "$s")
  times=()
  for size in 320x240 640x480 1280x960 2560x1920; do
    times+=("$(time_map "$plain" --size "$size")")
    cp "$work/m.json" "$work/m-$size.json"
  done
  ratio=$(printf "%s\n" "${times[@]}" | sort -g | awk 'NR==1 {lo=$1} {hi=$1} END {print hi / lo}')
  visited() { echo "$(stat located_faces_visited "$1") / ($(stat located_points "$1") + 1)" | bc -l; }
  printf "| %s | %.2f | %.2f | %.2f | %.2f | %.2f | %.1f / %.1f |\n" "$name" "${times[@]}" "$ratio" \
    "$(visited "$work/m-320x240.json")" "$(visited "$work/m-2560x1920.json")"
done
