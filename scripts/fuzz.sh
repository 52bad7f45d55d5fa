#!/usr/bin/env bash
# Coverage-guided byte-level fuzzing of the readers (libFuzzer, Debian's
# clang): the scene loader, the OBJ, OFF, PLY and STL readers and the map
# reader, each for SECONDS (default 60), under AddressSanitizer and
# UndefinedBehaviorSanitizer, built in build-fuzz/. Each starts from
# tests/fuzz/corpus/TARGET and adds what it learns to a working copy;
# an input that crashes is copied to tests/fuzz/regressions/TARGET (keep
# it, fix the bug: test_gmap's FuzzCorpus replays both folders on every
# run). Not in CI.
#   scripts/fuzz.sh [SECONDS] [TARGET...]   (targets: scene obj off ply stl map)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scene obj off ply stl map)
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer"
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFAISCEAU_TESTS=ON -DFAISCEAU_FUZZ=ON \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
cmake --build build-fuzz -j2 $(printf -- "--target fuzz_%s " "${targets[@]}")
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1:suppressions=$PWD/scripts/ubsan.supp}
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
status=0
for t in "${targets[@]}"; do
  work=build-fuzz/corpus/$t crashes=build-fuzz/crashes/$t
  rm -rf "$crashes"  # this run's findings only
  mkdir -p "$work" "$crashes" tests/fuzz/regressions/$t
  cp -n tests/fuzz/corpus/$t/* "$work"/ 2>/dev/null || true
  echo "fuzz_$t: ${seconds} s"
  if ! build-fuzz/bin/fuzz_$t "$work" -max_total_time="$seconds" -max_len=65536 -timeout=10 -rss_limit_mb=4096 \
       -artifact_prefix="$crashes/" -print_final_stats=1 2> "build-fuzz/fuzz_$t.log"; then
    status=1
    tail -n 30 "build-fuzz/fuzz_$t.log"
  fi
  for c in "$crashes"/*; do
    [ -e "$c" ] || continue
    cp "$c" tests/fuzz/regressions/$t/ && echo "fuzz_$t: kept $(basename "$c") in tests/fuzz/regressions/$t"
  done
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "build-fuzz/fuzz_$t.log" | tr '\n' ' '; echo
done
exit $status
