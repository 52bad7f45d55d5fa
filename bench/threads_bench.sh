#!/usr/bin/env bash
# What --threads buys the exact map with shadows.
#   bench/threads_bench.sh [RUNS] [SCENE...]   (Release build in build/; default 3 runs)
# For each scene (default: the lit mesh scenes of data/mesh-scenes/),
# `faisceau map` with --threads 1 and with --threads 2, run in pairs (one
# of each, in turn, RUNS times), the median wall time of each, their ratio
# and the shadow pass's own time (seconds_shadows from the map's stats,
# median). Only the shadow pass runs on several threads. Prints Markdown.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-3}
shift || true
bin=build/bin/faisceau
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source bench/timing.sh

scenes=("$@")
[ ${#scenes[@]} -gt 0 ] || scenes=(data/mesh-scenes/*.json)

echo "| scene | 1 thread (s) | 2 threads (s) | 1 / 2 | shadow pass, 1 thread (s) | shadow pass, 2 threads (s) |"
echo "|---|---:|---:|---:|---:|---:|"
for s in "${scenes[@]}"; do
  : > "$work/t1"; : > "$work/t2"; : > "$work/s1"; : > "$work/s2"
  for i in $(seq "$runs"); do
    for t in 1 2; do
      seconds $bin map "$s" -o "$work/m$t.json" --threads $t --quiet >> "$work/t$t"
      stat seconds_shadows "$work/m$t.json" >> "$work/s$t"
    done
  done
  one=$(median < "$work/t1"); two=$(median < "$work/t2")
  printf "| %s | %.2f | %.2f | %.2f | %.2f | %.2f |\n" "$(basename "$s" .json)" "$one" "$two" \
    "$(echo "$one / $two" | bc -l)" "$(median < "$work/s1")" "$(median < "$work/s2")"
done
