#!/usr/bin/env bash
# Speed against error (issue 6, item 2).
#   bench/error_bench.sh OUT_DIR [RUNS] [SPP_LIST]   (Release build in build/; defaults 1 run, 1,4,16,64,256)
# Runs `faisceau bench-error` on the data scenes, then on generated ones
# (the sub-pixel triangles, the city of 1000 boxes from the street and from
# above, the 75k-triangle sphere), each at its camera's size. Prints both
# Markdown tables; writes OUT_DIR/data.csv and OUT_DIR/generated.csv, and the
# log-log plots (time against RMSE, a series per scene) OUT_DIR/data.svg,
# .png and OUT_DIR/generated.svg, .png.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: bench/error_bench.sh OUT_DIR [RUNS] [SPP_LIST]}
runs=${2:-1}
spp=${3:-1,4,16,64,256}
bin=build/bin/faisceau
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"

$bin generate subpixel -o "$work/subpixel.json" >/dev/null
$bin generate city --boxes 1000 --view street -o "$work/city1000-street.json" >/dev/null
$bin generate city --boxes 1000 --view above -o "$work/city1000-above.json" >/dev/null
$bin generate sphere --triangles 75000 -o "$work/sphere75k.json" >/dev/null

$bin bench-error data/scenes/cornell-box.json data/scenes/bunny.json data/scenes/teapot.json \
  data/scenes/polyhedra.json --spp "$spp" --runs "$runs" --quiet --csv "$out/data.csv" --plot "$out/data"
echo
$bin bench-error "$work/subpixel.json" "$work/city1000-street.json" "$work/city1000-above.json" \
  "$work/sphere75k.json" --spp "$spp" --runs "$runs" --quiet --csv "$out/generated.csv" --plot "$out/generated"
