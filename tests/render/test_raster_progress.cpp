// The progress reporter the raster commands use (gmap/progress.h): plain
// lines at every tenth off a terminal, silence for quick runs and --quiet.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "gmap/progress.h"
#include "support/test_support.h"

namespace faisceau {
namespace {

std::string lines_written(std::size_t total, std::size_t steps, bool quiet, std::chrono::milliseconds silent) {
  std::FILE* f = std::tmpfile();
  {
    Progress progress("raster", "regions", total, quiet, f, silent);
    for (std::size_t i = 0; i < steps; ++i) progress.advance();
  }
  std::string text;
  std::rewind(f);
  for (int c; (c = std::fgetc(f)) != EOF;) text += char(c);
  std::fclose(f);
  return text;
}

TEST(RasterProgress, PlainLinesAtEveryTenth) {
  const auto lines = test::lines_of(lines_written(20, 20, false, std::chrono::milliseconds(0)));
  ASSERT_EQ(lines.size(), 10u);
  EXPECT_EQ(lines[0].rfind("faisceau: raster:   5% (1/20 regions), ", 0), 0u) << lines[0];
  EXPECT_EQ(lines[1].rfind("faisceau: raster:  20% (4/20 regions), ", 0), 0u) << lines[1];
  EXPECT_EQ(lines[8].rfind("faisceau: raster:  90% (18/20 regions), ", 0), 0u) << lines[8];
  EXPECT_EQ(lines[9].rfind("faisceau: raster: 100% (20/20 regions), done in ", 0), 0u) << lines[9];
}

TEST(RasterProgress, SilentWhenQuickOrQuiet) {
  EXPECT_EQ(lines_written(20, 20, false, std::chrono::milliseconds(60000)), "");
  EXPECT_EQ(lines_written(20, 20, true, std::chrono::milliseconds(0)), "");
}

}  // namespace
}  // namespace faisceau
