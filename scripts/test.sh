#!/usr/bin/env bash
# The whole test suite: the same set-up as scripts/run.sh, plus what the
# tests need; the tests build in build-check/ at -O2 with every assertion on
# (CGAL's included), then run under ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --tests
cmake -S . -B build-check -DCMAKE_BUILD_TYPE=Check -DFAISCEAU_TESTS=ON >/dev/null
cmake --build build-check -j2
cd build-check
ctest --output-on-failure -j2 --timeout 1200
