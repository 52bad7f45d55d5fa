#!/usr/bin/env bash
# Installs what is missing (Debian packages), then builds Release into build/.
#   scripts/setup.sh           the packages the program needs
#   scripts/setup.sh --tests   also what the test suite needs
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(cmake g++ make pkg-config libcgal-dev libgmp-dev libmpfr-dev libboost-dev
          libglm-dev nlohmann-json3-dev libcairo2-dev libembree-dev libjemalloc-dev)
if [ "${1:-}" = "--tests" ]; then
  packages+=(libgtest-dev googletest librsvg2-bin poppler-utils chromium chromium-driver python3)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  as_root=()
  [ "$(id -u)" -eq 0 ] || as_root=(sudo)
  "${as_root[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j2
