#!/usr/bin/env bash
# The ray tracer pays only for what a scene uses (issue 6, item 5).
#   bench/raytrace_bench.sh [RUNS] [SPP]     (Release build in build/; defaults 3 runs, 4 spp)
# The same scenes with and without their features (made with python3): flat
# shading; lit with no lights; lit with the scene's light; lit with the
# light and mirrors (every material reflect 0.5); lit with the light and
# glass (every material transmit 0.5, ior 1.5). For each: the median of the
# time `faisceau raytrace` reports (BVH build and tracing, not loading) and
# its ray counts. Prints a Markdown table.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-3}
spp=${2:-4}
bin=build/bin/faisceau
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cp data/scenes/cornell-box.json "$work/cornell-box.json"
$bin generate city --boxes 1000 --view street -o "$work/city1000-street.json" >/dev/null

source bench/timing.sh
# variant_of SCENE TOP MATERIAL: SCENE with TOP's members set and MATERIAL's
# members set in every material (both JSON objects), on stdout.
variant_of() {
  python3 -c 'import json, sys
scene = json.load(open(sys.argv[1]))
scene.update(json.loads(sys.argv[2]))
for m in scene.get("materials", {}).values(): m.update(json.loads(sys.argv[3]))
json.dump(scene, sys.stdout)' "$@"
}
# The summary line: "raytrace: WxH, P primary, S shadow, R secondary rays, T s (BVH and tracing)".
field() { sed -E "s/.* ([0-9]+) $1.*/\1/" <<<"$2"; }

echo "| scene | variant | seconds | primary rays | shadow rays | secondary rays |"
echo "|---|---|---:|---:|---:|---:|"
for scene in "$work/cornell-box.json" "$work/city1000-street.json"; do
  name=$(basename "$scene" .json)
  dir=$(dirname "$scene")
  variant_of "$scene" '{"lights": []}' '{}' >"$dir/$name-nolights.json"
  variant_of "$scene" '{}' '{"reflect": 0.5}' >"$dir/$name-mirrors.json"
  variant_of "$scene" '{}' '{"transmit": 0.5, "ior": 1.5}' >"$dir/$name-glass.json"
  for variant in "flat:$scene:flat" "lit, no lights:$dir/$name-nolights.json:lit" "lit, 1 light:$scene:lit" \
                 "lit, 1 light, mirrors:$dir/$name-mirrors.json:lit" "lit, 1 light, glass:$dir/$name-glass.json:lit"; do
    IFS=: read -r label file shading <<<"$variant"
    for i in $(seq "$runs"); do
      $bin raytrace "$file" --spp "$spp" --shading "$shading" -o "$work/out.pfm" 2>&1 >/dev/null | grep '^raytrace:'
    done >"$work/lines"
    seconds=$(sed -E 's/.* ([0-9.]+) s \(BVH.*/\1/' "$work/lines" | median)
    line=$(head -n 1 "$work/lines")
    printf "| %s | %s | %.3f | %s | %s | %s |\n" "$name" "$label" "$seconds" "$(field primary "$line")" \
      "$(field shadow "$line")" "$(field secondary "$line")"
  done
done
echo
echo "($spp spp, median of $runs runs)"
