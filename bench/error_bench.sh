#!/usr/bin/env bash
# Speed against error (issue 6, item 2).
#   bench/error_bench.sh OUT_DIR [RUNS] [SPP_LIST]   (Release build in build/; defaults 1 run, 1,4,16,64,256)
# Runs `faisceau bench-error` on the data scenes and on generated ones (the
# sub-pixel triangles, the city of 1000 boxes from the street and from
# above, the 75k-triangle sphere), at each camera's size. Prints one
# Markdown table; writes OUT_DIR/bench-error.csv (all rows) and
# OUT_DIR/NAME.svg, OUT_DIR/NAME.png (time against RMSE, log-log) per scene.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: bench/error_bench.sh OUT_DIR [RUNS] [SPP_LIST]}
runs=${2:-1}
spp=${3:-1,4,16,64,256}
bin=build/bin/faisceau
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"
rm -f "$out/bench-error.csv.part"

$bin generate subpixel -o "$work/subpixel.json" >/dev/null
$bin generate city --boxes 1000 --view street -o "$work/city1000-street.json" >/dev/null
$bin generate city --boxes 1000 --view above -o "$work/city1000-above.json" >/dev/null
$bin generate sphere --triangles 75000 -o "$work/sphere75k.json" >/dev/null

first=1
for scene in data/scenes/cornell-box.json data/scenes/bunny.json data/scenes/teapot.json data/scenes/polyhedra.json \
             "$work/subpixel.json" "$work/city1000-street.json" "$work/city1000-above.json" "$work/sphere75k.json"; do
  name=$(basename "$scene" .json)
  $bin bench-error "$scene" --spp "$spp" --runs "$runs" --quiet --csv "$work/$name.csv" --plot "$out/$name" \
    >"$work/$name.md"
  # The table's header once, then every scene's rows.
  if [ $first = 1 ]; then grep '^|' "$work/$name.md"; first=0; else grep '^|' "$work/$name.md" | tail -n +3; fi
  grep -v '^|' "$work/$name.md" | grep . >>"$work/notes"
  if [ -f "$out/bench-error.csv.part" ]; then tail -n +2 "$work/$name.csv"; else cat "$work/$name.csv"; fi \
    >>"$out/bench-error.csv.part"
done
mv "$out/bench-error.csv.part" "$out/bench-error.csv"
echo
cat "$work/notes"
