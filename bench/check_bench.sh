#!/usr/bin/env bash
# `check` and map reading on large maps (issue 13 item 8): grids of N x N
# unit-square regions (bench/grid_map.py), N*N = 10^3 to 10^6. For each:
# `faisceau check` and `faisceau zoom` of a 10x10 window (reading the map
# is most of it): wall and CPU seconds, peak resident memory and bytes
# per region. Prints a Markdown table.
#   bench/check_bench.sh [N...]      (Release build in build/; default 32 100 316 1000)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=build/bin/faisceau
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sizes=("$@")
[ ${#sizes[@]} -eq 0 ] && sizes=(32 100 316 1000)
measure() {  # prints "wall cpu peak_kb"
  /usr/bin/time -f "%e %U %S %M" -o "$work/t" "$@" >/dev/null 2>&1 || true
  read -r wall user sys peak < "$work/t"
  echo "$wall $(echo "$user + $sys" | bc -l) $peak"
}
echo "| regions | map file (MB) | check wall (s) | check CPU (s) | check peak (MB) | bytes / region | read (zoom) wall (s) | read peak (MB) |"
echo "|---:|---:|---:|---:|---:|---:|---:|---:|"
for n in "${sizes[@]}"; do
  bench/grid_map.py "$n" "$work/m.json"
  regions=$((n * n))
  mb=$(echo "$(stat -c %s "$work/m.json") / 1000000" | bc -l)
  $bin check "$work/m.json" | grep -q "valid: true"
  read -r cw cc cp < <(measure $bin check "$work/m.json")
  read -r zw zc zp < <(measure $bin zoom "$work/m.json" --window 0,0,10,10 --size 10x10 -o "$work/z.png" --quiet)
  printf "| %d | %.1f | %.2f | %.2f | %.0f | %.0f | %.2f | %.0f |\n" "$regions" "$mb" "$cw" "$cc" \
    "$(echo "$cp / 1000" | bc -l)" "$(echo "$cp * 1024 / $regions" | bc -l)" "$zw" "$(echo "$zp / 1000" | bc -l)"
done
