#!/usr/bin/env bash
# Installs the build tree into a scratch prefix, checks that the user
# documentation is there, builds examples/scene_stats against it with
# find_package(faisceau), and runs it on the Cornell box.
set -euo pipefail
build=$1 source=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
for doc in scene-format.md map-format.md cli.md; do
  cmp "$source/docs/$doc" "$work/prefix/share/doc/faisceau/$doc"
done
cmake -S "$source/examples/scene_stats" -B "$work/example" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/example" -j2 >/dev/null
out=$("$work/example/scene_stats" "$source/data/scenes/cornell-box.json")
echo "$out"
[ "$out" = "17 faces, 132 darts, 32 boundary edges, valid: true" ]
