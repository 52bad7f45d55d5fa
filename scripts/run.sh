#!/usr/bin/env bash
# The main job on the default scene: set up, build Release, then describe
# the Cornell box and its 3-G-map.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
build/bin/faisceau info data/scenes/cornell-box.json
