#!/usr/bin/env bash
# How the map's cost grows with one polygon's corner count (issue 13: it
# was quadratic). A regular N-gon (a disc seen at an angle, 320x240), N =
# 10^3, 10^4, 10^5; `faisceau map --threads 1` RUNS times each, medians,
# and the ratio to the previous size. Prints Markdown.
#   bench/polygon_bench.sh [RUNS]   (Release build in build/; default 3)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-3}
bin=build/bin/faisceau
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source bench/timing.sh

echo "| corners | map (s) | × the previous size |"
echo "|---:|---:|---:|"
previous=""
for n in 1000 10000 100000; do
  python3 - "$n" > "$work/disc.json" <<'PY'
import json, math, sys
n = int(sys.argv[1])
pts = [[math.cos(2 * math.pi * i / n), math.sin(2 * math.pi * i / n), 0] for i in range(n)]
print(json.dumps({"camera": {"eye": [0.2, 0.3, 3], "look_at": [0, 0, 0], "fov_y_deg": 50, "width": 320, "height": 240},
                  "materials": {"m": {"color": [1, 1, 1]}},
                  "objects": [{"name": "disc", "material": "m", "polygons": [pts]}]}))
PY
  : > "$work/t"
  for i in $(seq "$runs"); do seconds $bin map "$work/disc.json" -o "$work/m.json" --threads 1 --quiet >> "$work/t"; done
  t=$(median < "$work/t")
  ratio=$([ -n "$previous" ] && printf "%.1f" "$(echo "$t / $previous" | bc -l)" || echo "")
  printf "| %d | %.2f | %s |\n" "$n" "$t" "$ratio"
  previous=$t
done
