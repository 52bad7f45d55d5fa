// --kernel exact|fast on the commands that compute a map: the fast kernel
// (outside the contract, visibility/kernel.h) writes a valid map that says
// which kernel made it, close to the exact one; a bad value is a usage
// error; bench-error shows the fast kernel's row.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "support/test_support.h"

namespace faisceau {
namespace {

using test::run_faisceau;
namespace fs = std::filesystem;

std::string scene(const char* name) { return "'" + test::data_path(std::string("scenes/") + name) + "'"; }

// `visible`'s CSV: the area column, by row.
std::vector<double> areas(const std::string& csv) {
  std::vector<double> out;
  const auto lines = test::lines_of(csv);
  for (std::size_t k = 1; k < lines.size(); ++k) out.push_back(std::stod(lines[k].substr(lines[k].rfind(',') + 1)));
  return out;
}

TEST(CliKernel, FastWritesAValidMapThatSaysSo) {
  const std::string dir = test::scratch_dir();
  for (const char* kernel : {"exact", "fast"}) {
    const auto r = run_faisceau("map " + scene("cornell-box.json") + " --kernel " + kernel + " -o " + dir + "/" +
                                kernel + ".json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const auto check = run_faisceau("check " + dir + "/" + kernel + ".json");
    EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  }
  EXPECT_NE(test::read_file(dir + "/exact.json").find("\"exact_kernel\": true"), std::string::npos);
  EXPECT_NE(test::read_file(dir + "/fast.json").find("\"exact_kernel\": false"), std::string::npos);
  // The default is the exact kernel.
  ASSERT_EQ(run_faisceau("map " + scene("cornell-box.json") + " -o " + dir + "/default.json").exit_code, 0);
  EXPECT_NE(test::read_file(dir + "/default.json").find("\"exact_kernel\": true"), std::string::npos);
}

TEST(CliKernel, FastVisibleAreasAreCloseToTheExactOnes) {
  // The polyhedra have no coplanar ties for rounding to break: their faces
  // cover the same areas within what rounding each screen point to doubles
  // (about 1e-14 px here) and the written map's snap rounding (2^-32 px)
  // move them, about 1e-9 px^2 per face, far below 1e-6.
  const auto exact = run_faisceau("visible " + scene("polyhedra.json") + " --size 160x120 --kernel exact");
  const auto fast = run_faisceau("visible " + scene("polyhedra.json") + " --size 160x120 --kernel fast");
  ASSERT_EQ(exact.exit_code, 0) << exact.err;
  ASSERT_EQ(fast.exit_code, 0) << fast.err;
  const std::vector<double> a = areas(exact.out), b = areas(fast.out);
  ASSERT_EQ(a.size(), b.size());
  double total = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_NEAR(a[k], b[k], 1e-6) << "face " << k;
    total += a[k];
  }
  EXPECT_GT(total, 1000);  // the polyhedra do show
}

TEST(CliKernel, UnknownKernelIsAUsageError) {
  const std::string dir = test::scratch_dir();
  for (const std::string& command :
       {"map " + scene("cornell-box.json") + " -o " + dir + "/x.json",
        "render " + scene("cornell-box.json") + " -o " + dir + "/x.svg",
        "visible " + scene("cornell-box.json") + " -o " + dir + "/x.csv",
        "bench-error " + scene("cornell-box.json") + " --size 8x8 --spp 1 --csv " + dir + "/x.csv"}) {
    const auto r = run_faisceau(command + " --kernel approximate");
    EXPECT_EQ(r.exit_code, 2) << command;
    EXPECT_EQ(test::lines_of(r.err).size(), 1u) << r.err;
    EXPECT_EQ(r.err.rfind("faisceau: error: --kernel: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("approximate"), std::string::npos) << r.err;
  }
  EXPECT_TRUE(fs::is_empty(dir));
  // Commands that compute no map do not take it.
  EXPECT_EQ(run_faisceau("raytrace " + scene("cornell-box.json") + " --spp 1 --kernel fast -o " + dir + "/x.png")
                .exit_code,
            2);
}

TEST(CliKernel, HelpSaysTheFastKernelIsOutsideTheContract) {
  for (const char* command : {"map", "render", "visible", "bench-error"}) {
    const auto r = run_faisceau(std::string(command) + " --help");
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_NE(r.out.find("--kernel"), std::string::npos) << command;
    EXPECT_NE(r.out.find("OUTSIDE THE CONTRACT"), std::string::npos) << command;
  }
}

TEST(CliKernel, BenchErrorShowsBothKernels) {
  const std::string dir = test::scratch_dir();
  const auto r =
      run_faisceau("bench-error " + scene("polyhedra.json") + " --size 64x48 --spp 1 --quiet --csv " + dir + "/b.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("| polyhedra | fast map + raster | — |"), std::string::npos) << r.out;
  const auto lines = test::lines_of(test::read_file(dir + "/b.csv"));
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[1].rfind("polyhedra,exact map + raster,,", 0), 0u);
  EXPECT_EQ(lines[2].rfind("polyhedra,fast map + raster,,", 0), 0u);
  // Against the exact image: boundaries moved by about 1e-14 px change
  // pixels by about that fraction, no pixel by 1/255, and no face is lost.
  std::vector<std::string> fast;
  std::istringstream row(lines[2]);
  for (std::string field; std::getline(row, field, ',');) fast.push_back(field);
  ASSERT_EQ(fast.size(), 10u);
  EXPECT_LT(std::stod(fast[5]), 1e-6);  // RMSE
  EXPECT_EQ(fast[7], "0");              // pixels off by more than 1/255
  EXPECT_EQ(fast[8], "0");              // visible faces missed
  // --kernel exact: the reference alone, no fast row.
  const auto exact_only = run_faisceau("bench-error " + scene("polyhedra.json") +
                                       " --size 64x48 --spp 1 --kernel exact --quiet --csv " + dir + "/e.csv");
  ASSERT_EQ(exact_only.exit_code, 0) << exact_only.err;
  EXPECT_EQ(exact_only.out.find("fast map"), std::string::npos);
  EXPECT_EQ(test::lines_of(test::read_file(dir + "/e.csv")).size(), 3u);
}

}  // namespace
}  // namespace faisceau
