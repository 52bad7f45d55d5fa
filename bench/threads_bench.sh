#!/usr/bin/env bash
# What --threads buys the exact map.
#   bench/threads_bench.sh [RUNS] [SCENE...]   (Release build in build/; default 3 runs; needs python3)
# For each scene (default: the mesh scenes of data/mesh-scenes/), without
# its lights and with them: `faisceau map` with --threads 1 and with
# --threads 2, run in pairs (one of each, in turn, RUNS times), the median
# wall time of each and their ratio, and the medians of two stages' own
# times from the map's stats: the eye's view (seconds_paint: its loop and
# its painting, in tiles on two threads) and the shadow pass
# (seconds_shadows). Prints Markdown.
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
[ ${#scenes[@]} -gt 0 ] || scenes=(data/mesh-scenes/*.json)

echo "| scene | lights | 1 thread (s) | 2 threads (s) | 1 / 2 | eye's view, 1 / 2 threads (s) | shadow pass, 1 / 2 threads (s) |"
echo "|---|---|---:|---:|---:|---:|---:|"
for s in "${scenes[@]}"; do
  plain="$(dirname "$s")/.plain-$(basename "$s")"  # beside it, so that mesh paths hold
  bench/plain_scene.py "$s" "$plain"
  plain_files+=("$plain")
  for variant in plain lit; do
    scene=$s
    [ $variant = plain ] && scene=$plain
    for f in t1 t2 p1 p2 s1 s2; do : > "$work/$f"; done
    for i in $(seq "$runs"); do
      for t in 1 2; do
        seconds $bin map "$scene" -o "$work/m$t.json" --threads $t --quiet >> "$work/t$t"
        stat seconds_paint "$work/m$t.json" >> "$work/p$t"
        stat seconds_shadows "$work/m$t.json" >> "$work/s$t"
      done
    done
    one=$(median < "$work/t1"); two=$(median < "$work/t2")
    printf "| %s | %s | %.2f | %.2f | %.2f | %.2f / %.2f | %.2f / %.2f |\n" "$(basename "$s" .json)" \
      "$([ $variant = plain ] && echo none || echo 2)" "$one" "$two" "$(echo "$one / $two" | bc -l)" \
      "$(median < "$work/p1")" "$(median < "$work/p2")" "$(median < "$work/s1")" "$(median < "$work/s2")"
  done
done
