#!/usr/bin/env bash
# What the structured SVG and the chained edges cost in bytes (issue 16
# item 5: flat vector output under 2x the unstructured bytes, data-path
# excluded and reported apart).
#   bench/svg_size_bench.sh [BIN [BEFORE_BIN]]   (default build/bin/faisceau; BEFORE_BIN: a build of
#                                                 the writer to compare with, e.g. main's)
# Maps a generated 300k-triangle sphere (about 10^5 regions) and the bunny
# once with BIN (no shadows), then draws each map whole with `zoom --shading
# flat` to SVG and PDF: with BEFORE_BIN, and with BIN by default, with
# --no-data-path, and with --edges. Prints a Markdown table of bytes.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/bin/faisceau}
before=${2:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$bin" generate sphere --triangles 300000 -o "$work/sphere.json" >/dev/null
maps=(sphere300k bunny)
"$bin" map "$work/sphere.json" --no-shadows -q -o "$work/sphere300k.map.json"
"$bin" map data/scenes/bunny.json --no-shadows -q -o "$work/bunny.map.json"

size() { stat -c %s "$1"; }
regions() { python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['regions']))" "$1"; }
echo "| map | regions | output | before (bytes) | after, no data-path | after / before | data-path (bytes) | after, --edges | edges' share before / after |"
echo "|---|---:|---|---:|---:|---:|---:|---:|---:|"
for m in "${maps[@]}"; do
  map="$work/$m.map.json"
  window="0,0,$(python3 -c "import json,sys; m=json.load(open(sys.argv[1])); print(m['width'], m['height'], sep=',')" "$map")"
  for ext in svg pdf; do
    # (An older build warns of the map's crease_angle member it does not know.)
    z() { "$1" zoom "$map" --window "$window" --shading flat -q "${@:3}" -o "$work/$2.$ext" 2>/dev/null; size "$work/$2.$ext"; }
    lean_opt=(); [ "$ext" = svg ] && lean_opt=(--no-data-path)
    after=$(z "$bin" after); lean=$(z "$bin" lean "${lean_opt[@]}"); edges=$(z "$bin" edges --edges "${lean_opt[@]}")
    if [ -n "$before" ]; then
      old=$(z "$before" before); old_edges=$(z "$before" before-edges --edges)
      ratio=$(python3 -c "print(f'{$lean/$old:.3f}')")
      share="$(python3 -c "print(f'{($old_edges-$old)/1e3:.0f} kB / {($edges-$lean)/1e3:.0f} kB')")"
    else
      old="-" ratio="-" share="- / $(python3 -c "print(f'{($edges-$lean)/1e3:.0f} kB')")"
    fi
    echo "| $m | $(regions "$map") | .$ext | $old | $lean | $ratio | $((after - lean)) | $edges | $share |"
  done
done
