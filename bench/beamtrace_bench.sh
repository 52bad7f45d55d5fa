#!/usr/bin/env bash
# The beam tracer against the ray tracer, speed and error (issue 15, item 4).
#   bench/beamtrace_bench.sh OUT_DIR [RUNS] [SCENE...]   (Release build in build/; default 1 run; needs python3)
# At 1024x768, one thread each, on the data scenes and four mesh scenes
# (or the scenes given): `faisceau bench-error` with the ray tracer at 1, 16
# and 64 spp and the beam tracer at max-sub 4 and 8, all flat, against the
# exact flat image (the map's box-filtered raster), times the medians of
# RUNS runs. Prints bench-error's table, then per scene the beam tracer at
# max-sub 8 against raytrace --spp 64 (CPU time ratio, RMSE ratio, pixels
# off by more than 1/255), then its counters (beamtrace --stats). Writes
# OUT_DIR/beamtrace.csv and the plot OUT_DIR/beamtrace.svg, .png.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: bench/beamtrace_bench.sh OUT_DIR [RUNS] [SCENE...]}
runs=${2:-1}
shift 2 || shift $#
bin=build/bin/faisceau
size=1024x768
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"

scenes=("$@")
if [ ${#scenes[@]} -eq 0 ]; then
  scenes=(data/scenes/*.json data/mesh-scenes/camel.json data/mesh-scenes/turbine.json
          data/mesh-scenes/bear.json data/mesh-scenes/mannequin-devil.json)
fi

$bin bench-error "${scenes[@]}" --size $size --spp 1,16,64 --max-sub 4,8 --kernel exact --threads 1 \
  --runs "$runs" --quiet --csv "$out/beamtrace.csv" --plot "$out/beamtrace"

echo
echo "| scene | beamtrace max-sub 8, CPU s | raytrace 64 spp, CPU s | speed-up | RMSE, beam / ray | pixels off > 1/255, beam / ray | target met |"
echo "|---|---:|---:|---:|---:|---:|---|"
python3 - "$out/beamtrace.csv" <<'EOF'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
for scene in dict.fromkeys(r["scene"] for r in rows):
    beam = next(r for r in rows if r["scene"] == scene and r["method"] == "beam tracing (max-sub 8)")
    ray = next(r for r in rows if r["scene"] == scene and r["spp"] == "64")
    speed = float(ray["cpu_seconds"]) / float(beam["cpu_seconds"])
    ok = speed >= 2 and float(beam["rmse"]) <= float(ray["rmse"])
    print("| %s | %.2f | %.2f | %.1f | %.4g / %.4g | %s / %s | %s |" % (
        scene, float(beam["cpu_seconds"]), float(ray["cpu_seconds"]), speed, float(beam["rmse"]),
        float(ray["rmse"]), beam["pixels_off"], ray["pixels_off"], "yes" if ok else "no"))
EOF

echo
echo "| scene | max-sub | rays per pixel | windows | uniform | at the limit | voxels swept | Rule 1: side / cap / edge / face | culled |"
echo "|---|---:|---:|---:|---:|---:|---:|---|---:|"
for s in "${scenes[@]}"; do
  for sub in 4 8; do
    line=$($bin beamtrace "$s" --shading flat --size $size --max-sub $sub --threads 1 --quiet --stats \
             -o "$work/b.pfm" 2>&1 | grep '^beamtrace stats:')
    field() { sed -E "s/.* $1 ([^ ]+).*/\1/" <<<"$line"; }
    printf "| %s | %s | %.3f | %s | %s | %s | %s | %s / %s / %s / %s | %s |\n" "$(basename "$s" .json)" "$sub" \
      "$(field rays_per_pixel)" "$(field windows)" "$(field uniform)" "$(field at_limit)" "$(field voxels_swept)" \
      "$(field rule1_side)" "$(field rule1_cap)" "$(field rule1_edge)" "$(field rule1_face)" "$(field culled)"
  done
done
