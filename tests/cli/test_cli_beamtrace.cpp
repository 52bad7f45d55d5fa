// `beamtrace` on the command line: PFM and PNG outputs, the summary and
// --stats lines, the same bytes on any thread count, and bad input (exit
// 2, one error line naming the option, no output file).
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "render/image.h"
#include "support/test_support.h"

namespace faisceau {
namespace {

using test::run_faisceau;
namespace fs = std::filesystem;

std::string cornell() { return "'" + test::data_path("scenes/cornell-box.json") + "'"; }

// The "name value" pairs of the --stats line.
std::map<std::string, std::string> stats_of(const std::string& err) {
  std::map<std::string, std::string> out;
  for (const std::string& line : test::lines_of(err)) {
    if (line.rfind("beamtrace stats: ", 0) != 0) continue;
    std::istringstream in(line.substr(17));
    std::string name, value;
    while (in >> name >> value) out[name] = value;
  }
  return out;
}

TEST(CliBeamtrace, WritesPfmAndPngWithStats) {
  const std::string dir = test::scratch_dir();
  const auto r = run_faisceau("beamtrace " + cornell() + " --shading flat --size 40x30 --stats -o " + dir + "/f.pfm");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("beamtrace: 40x30, max-sub 8, "), std::string::npos) << r.err;
  const Image image = read_pfm(test::read_file(dir + "/f.pfm"), "f.pfm");
  ASSERT_EQ(image.width, 40);
  ASSERT_EQ(image.height, 30);
  const auto stats = stats_of(r.err);
  for (const char* field : {"rays_per_pixel", "corner_rays", "centre_rays", "windows", "uniform", "at_limit",
                            "voxels_swept", "rule1_side", "rule1_cap", "rule1_edge", "rule1_face", "rays_per_thread"})
    EXPECT_EQ(stats.count(field), 1u) << field << " in " << r.err;
  EXPECT_GT(std::stod(stats.at("rays_per_pixel")), 0.5);
  EXPECT_GT(std::stoull(stats.at("voxels_swept")), 0u);
  EXPECT_GT(std::stoull(stats.at("rule1_side")), 0u);

  const auto png = run_faisceau("beamtrace " + cornell() + " --max-sub 2 --size 40x30 --quiet -o " + dir + "/l.png");
  ASSERT_EQ(png.exit_code, 0) << png.err;
  EXPECT_EQ(png.err, "");
  EXPECT_EQ(test::read_file(dir + "/l.png").substr(1, 3), "PNG");
}

TEST(CliBeamtrace, SameBytesOnAnyThreadCount) {
  const std::string dir = test::scratch_dir();
  for (const char* threads : {"1", "2", "3"}) {
    const auto r = run_faisceau("beamtrace '" + test::data_path("scenes/cornell-mirror.json") +
                                "' --size 48x40 --quiet --threads " + threads + " -o " + dir + "/t" + threads + ".pfm");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_EQ(test::read_file(dir + "/t1.pfm"), test::read_file(dir + "/t2.pfm"));
  EXPECT_EQ(test::read_file(dir + "/t1.pfm"), test::read_file(dir + "/t3.pfm"));
}

TEST(CliBeamtrace, BadInputExitsWithTwoAndLeavesNoFile) {
  const std::string dir = test::scratch_dir();
  test::write_file(dir + "/bad.json", "{\"camera\": 1}");
  const struct {
    std::string args, where;
  } cases[] = {
      {cornell() + " --max-sub 3", "--max-sub"},
      {cornell() + " --max-sub 0", "--max-sub"},
      {cornell() + " --max-sub 32", "--max-sub"},
      {cornell() + " --max-sub -2", "--max-sub"},
      {cornell() + " --max-sub eight", "--max-sub"},
      {cornell() + " --shading phong", "--shading"},
      {cornell() + " --threads -1", "--threads"},
      {cornell() + " --size 0x10", "--size"},
      {cornell() + " --max-depth 65", "--max-depth"},
      {cornell() + " --spp 4", "--spp"},
      {cornell() + " --max-pixels 100", "--size"},
      {dir + "/bad.json", "bad.json"},
      {dir + "/missing.json", "missing.json"},
  };
  for (const auto& c : cases) {
    const auto r = run_faisceau("beamtrace " + c.args + " -o " + dir + "/x.pfm");
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_EQ(r.err.rfind("faisceau: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.where), std::string::npos) << r.err;
    EXPECT_EQ(test::lines_of(r.err).size(), 1u) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/x.pfm")) << c.args;
  }
  for (const std::string& output : {dir + "/x.svg", dir + "/x"}) {
    const auto r = run_faisceau("beamtrace " + cornell() + " -o " + output);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("-o"), std::string::npos) << r.err;
  }
  const auto linear = run_faisceau("beamtrace " + cornell() + " --linear -o " + dir + "/x.pfm");
  EXPECT_EQ(linear.exit_code, 2);
  EXPECT_NE(linear.err.find("--linear"), std::string::npos) << linear.err;
  EXPECT_FALSE(fs::exists(dir + "/x.pfm"));
}

TEST(CliBeamtrace, BenchErrorHasItsRows) {
  const std::string dir = test::scratch_dir();
  const auto r = run_faisceau("bench-error " + cornell() + " --size 48x48 --spp 16 --max-sub 2,8 --kernel exact --quiet "
                              "--csv " + dir + "/e.csv --plot " + dir + "/e");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("| cornell-box | beam tracing (max-sub 8) | — |"), std::string::npos) << r.out;
  const auto lines = test::lines_of(test::read_file(dir + "/e.csv"));
  ASSERT_EQ(lines.size(), 5u);  // header, exact, spp 16, max-sub 2 and 8
  EXPECT_EQ(lines[3].rfind("cornell-box,beam tracing (max-sub 2),,", 0), 0u) << lines[3];
  // Finer windows, less error; every visible face met by some ray.
  std::vector<std::string> two, eight;
  for (const auto& [line, fields] : {std::pair{lines[3], &two}, std::pair{lines[4], &eight}}) {
    std::istringstream s(line);
    for (std::string f; std::getline(s, f, ',');) fields->push_back(f);
  }
  ASSERT_EQ(eight.size(), 10u);
  EXPECT_LT(std::stod(eight[5]), std::stod(two[5]));
  EXPECT_EQ(eight[8], "0");
  EXPECT_NE(test::read_file(dir + "/e.svg").find("<svg"), std::string::npos);
  const auto bad = run_faisceau("bench-error " + cornell() + " --size 8x8 --max-sub 3 --csv " + dir + "/b.csv");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--max-sub"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir + "/b.csv"));
}

TEST(CliBeamtrace, HelpNamesItsOptions) {
  const auto r = run_faisceau("beamtrace --help");
  ASSERT_EQ(r.exit_code, 0);
  for (const char* option : {"--max-sub", "--shading", "--size", "--threads", "--max-depth", "--no-shadows", "--linear",
                             "--stats", "--quiet"})
    EXPECT_NE(r.out.find(option), std::string::npos) << option;
  const auto all = run_faisceau("--help");
  EXPECT_NE(all.out.find("beamtrace"), std::string::npos);
}

}  // namespace
}  // namespace faisceau
