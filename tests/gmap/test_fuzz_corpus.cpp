// The byte-level fuzz targets' corpora and every input they found a bug
// with (tests/fuzz/corpus/TARGET, tests/fuzz/regressions/TARGET), replayed
// through the readers in every test run, with deterministic truncations
// and byte changes of each: a reader refuses bad input with InputError,
// never with a crash or another exception (scripts/fuzz.sh runs the
// coverage-guided fuzzers themselves).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "fuzz/fuzz_targets.h"

namespace faisceau {
namespace {

namespace fs = std::filesystem;

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool feed(const std::string& target, const std::string& bytes) {
  return fuzz::feed(target, reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
}

TEST(FuzzCorpus, EveryInputIsReadOrRefusedWithAnInputError) {
  const fs::path root = fs::path(FAISCEAU_DATA).parent_path() / "tests" / "fuzz";
  for (const std::string& target : fuzz::targets()) {
    std::size_t inputs = 0, accepted = 0;
    for (const char* kind : {"corpus", "regressions"}) {
      const fs::path dir = root / kind / target;
      if (!fs::is_directory(dir)) continue;
      for (const auto& entry : fs::directory_iterator(dir)) {
        const std::string bytes = bytes_of(entry.path());
        ++inputs;
        bool ok = false;
        EXPECT_NO_THROW(ok = feed(target, bytes)) << entry.path();
        accepted += ok && std::string(kind) == "corpus";
        // Cut anywhere, or with one byte changed: still read or refused.
        for (std::size_t cut = 0; cut < bytes.size(); cut += 1 + bytes.size() / 16)
          EXPECT_NO_THROW(feed(target, bytes.substr(0, cut))) << entry.path() << " cut at " << cut;
        for (std::size_t at = 0; at < bytes.size(); at += 1 + bytes.size() / 16)
          for (const char c : {'\0', '\xff', '9', '-', '[', '"'}) {
            std::string changed = bytes;
            changed[at] = c;
            EXPECT_NO_THROW(feed(target, changed)) << entry.path() << " byte " << at << " = " << int(c);
          }
      }
    }
    EXPECT_GT(inputs, 0u) << target;
    EXPECT_GT(accepted, 0u) << target << ": the corpus should hold valid inputs";
  }
}

}  // namespace
}  // namespace faisceau
