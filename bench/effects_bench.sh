#!/usr/bin/env bash
# Cost of shadows and mirrors (effects issue, item 7), and that a scene
# pays only for what it uses.
#   bench/effects_bench.sh [RUNS]     (Release build in build/, default 3 runs; needs python3)
# For each scene with lights or mirrors: the median wall time of
# `faisceau map` as it is, and of the same scene without its lights and
# with its mirrors and glass made plain (the direct map alone), measured in
# the same script; the ratio against the goal of (1 + lights).
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-3}
bin=build/bin/faisceau
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

source bench/timing.sh

echo "| scene | lights | views | map (s) | direct only (s) | ratio | goal | shadows (s) | shadow polygons |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|"
for scene in data/scenes/cornell-box.json data/scenes/cornell-mirror.json data/scenes/facing-mirrors.json \
             data/scenes/glass-slab.json data/scenes/polyhedra.json data/scenes/teapot.json data/scenes/bunny.json; do
  name=$(basename "$scene" .json)
  plain="$(dirname "$scene")/.plain-$name.json"  # beside it, so that mesh paths hold
  bench/plain_scene.py "$scene" "$plain"
  full=$(for i in $(seq "$runs"); do seconds $bin map "$scene" -o "$work/m.json"; done | median)
  direct=$(for i in $(seq "$runs"); do seconds $bin map "$plain" -o "$work/d.json"; done | median)
  rm -f "$plain"
  lights=$(python3 -c "import json,sys; print(len(json.load(open(sys.argv[1])).get('lights', [])))" "$scene")
  printf "| %s | %s | %s | %.3f | %.3f | %.1f | %s | %.3f | %s |\n" "$name" "$lights" "$(stat views "$work/m.json")" \
    "$full" "$direct" "$(echo "$full / $direct" | bc -l)" "$((1 + lights))" \
    "$(stat seconds_shadows "$work/m.json")" "$(stat shadow_polygons "$work/m.json")"
done
