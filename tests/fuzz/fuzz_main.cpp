// One libFuzzer entry point per target, chosen at build time
// (FAISCEAU_FUZZ_TARGET, see tests/CMakeLists.txt and scripts/fuzz.sh).
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  faisceau::fuzz::feed(FAISCEAU_FUZZ_TARGET, data, size);
  return 0;
}
