#!/usr/bin/env bash
# The test suite under AddressSanitizer and UndefinedBehaviorSanitizer: the
# Check flags (-O2, every assertion on) plus -fsanitize=address,undefined,
# built in build-asan/, then ctest. Slow (the sanitizers cost 2-4x, and the
# whole tree is built again); not in CI. Arguments go to ctest, e.g.
#   scripts/sanitize.sh -R 'HardCases|Batch'
# SANITIZE_TARGETS="test_hard" builds only those programs (with -R to run
# only their tests). scripts/ubsan.supp silences one report inside CGAL's
# own headers, scripts/lsan.supp fontconfig's cache (see there). The
# install test is left out: it builds an example without the sanitizers
# against the instrumented libraries, which cannot link. Then
# scripts/fuzz.sh runs the readers' fuzzers for FUZZ_SECONDS (default 60)
# each.
set -euo pipefail
cd "$(dirname "$0")/.."
flags="-fsanitize=address,undefined -fno-omit-frame-pointer"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Check -DFAISCEAU_TESTS=ON "${launcher[@]}" \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" -DCMAKE_SHARED_LINKER_FLAGS="$flags" >/dev/null
targets=()
for t in ${SANITIZE_TARGETS:-}; do targets+=(--target "$t"); done
cmake --build build-asan -j2 "${targets[@]}"
cd build-asan
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/../scripts/lsan.supp:print_suppressions=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1:suppressions=$PWD/../scripts/ubsan.supp}
ctest --output-on-failure -j2 --timeout 3600 -E install_and_find_package "$@"
# Then the readers' coverage-guided fuzzers, FUZZ_SECONDS each (0: none).
cd ..
if [ "${FUZZ_SECONDS:-60}" != 0 ]; then scripts/fuzz.sh "${FUZZ_SECONDS:-60}"; fi
