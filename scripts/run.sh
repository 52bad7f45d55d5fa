#!/usr/bin/env bash
# The main job on the default scene: set up, build Release, describe the
# Cornell box and its 3-G-map, then compute its exact image map and draw it
# (SVG, PDF, and the exact raster as PNG).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
mkdir -p out
scene=data/scenes/cornell-box.json
build/bin/faisceau info "$scene"
build/bin/faisceau map "$scene" -o out/cornell-box.json
build/bin/faisceau check out/cornell-box.json | tail -n 1
build/bin/faisceau render "$scene" -o out/cornell-box.svg
build/bin/faisceau render "$scene" -o out/cornell-box.pdf
build/bin/faisceau render "$scene" -o out/cornell-box.png
echo "wrote out/cornell-box.json, out/cornell-box.svg, out/cornell-box.pdf, out/cornell-box.png"
