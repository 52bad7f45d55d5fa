// `raytrace` on the command line: PNG and PFM outputs, flat pixels that
// are material colours, the same bytes on any thread count, and bad input
// (exit 2, a one-line error naming the option, no output file); and
// `bench-error`: its table, CSV and plots.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "render/image.h"
#include "support/test_support.h"

namespace faisceau {
namespace {

using test::run_faisceau;
namespace fs = std::filesystem;

std::string cornell() { return "'" + test::data_path("scenes/cornell-box.json") + "'"; }

TEST(CliRaytrace, WritesPfmAndPng) {
  const std::string dir = test::scratch_dir();
  const auto r = run_faisceau("raytrace " + cornell() + " --spp 1 --shading flat --size 40x30 -o " + dir + "/f.pfm");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("raytrace: 40x30, 1200 primary, 0 shadow, 0 secondary rays"), std::string::npos) << r.err;
  const Image image = read_pfm(test::read_file(dir + "/f.pfm"), "f.pfm");
  ASSERT_EQ(image.width, 40);
  ASSERT_EQ(image.height, 30);
  // One sample per pixel, flat: every pixel is a material colour of the
  // box (as a float) or its black background.
  const std::set<float> reds = {0.73f, 0.63f, 0.14f, 0.95f, 0.0f};
  for (const auto& p : image.pixels) EXPECT_EQ(reds.count(float(p.x)), 1u) << p.x;
  std::set<float> seen;
  for (const auto& p : image.pixels) seen.insert(float(p.x));
  EXPECT_GE(seen.size(), 3u);  // white, red and green walls at least

  const auto png = run_faisceau("raytrace " + cornell() + " --spp 2 --size 40x30 --quiet -o " + dir + "/l.png");
  ASSERT_EQ(png.exit_code, 0) << png.err;
  EXPECT_EQ(png.err, "");
  EXPECT_EQ(test::read_file(dir + "/l.png").substr(1, 3), "PNG");
}

TEST(CliRaytrace, SameBytesOnAnyThreadCount) {
  const std::string dir = test::scratch_dir();
  for (const char* threads : {"1", "2"}) {
    const auto r = run_faisceau("raytrace " + cornell() + " --spp 4 --size 32x32 --quiet --threads " + threads +
                                " -o " + dir + "/t" + threads + ".pfm");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_EQ(test::read_file(dir + "/t1.pfm"), test::read_file(dir + "/t2.pfm"));
}

TEST(CliRaytrace, BadInputExitsWithTwoAndLeavesNoFile) {
  const std::string dir = test::scratch_dir();
  test::write_file(dir + "/bad.json", "{\"camera\": 1}");
  const struct {
    std::string args, where;
  } cases[] = {
      {cornell() + " --spp 0", "--spp"},
      {cornell() + " --spp -4", "--spp"},
      {cornell() + " --spp many", "--spp"},
      {cornell() + " --spp 2000000", "--spp"},
      {cornell(), "--spp"},
      {cornell() + " --spp 1 --shading phong", "--shading"},
      {cornell() + " --spp 1 --threads -1", "--threads"},
      {cornell() + " --spp 1 --size 0x10", "--size"},
      {cornell() + " --spp 1 --max-depth 65", "--max-depth"},
      {cornell() + " --spp 1 --sharp", "--sharp"},
      {dir + "/bad.json --spp 1", "bad.json"},
  };
  for (const auto& c : cases) {
    const auto r = run_faisceau("raytrace " + c.args + " -o " + dir + "/x.pfm");
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_EQ(r.err.rfind("faisceau: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.where), std::string::npos) << r.err;
    EXPECT_EQ(test::lines_of(r.err).size(), 1u) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/x.pfm")) << c.args;
  }
  const auto gif = run_faisceau("raytrace " + cornell() + " --spp 1 -o " + dir + "/x.gif");
  EXPECT_EQ(gif.exit_code, 2);
  EXPECT_NE(gif.err.find("-o"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir + "/x.gif"));
  EXPECT_EQ(run_faisceau("raytrace " + cornell() + " --spp 1").exit_code, 2);  // no -o
  const auto help = run_faisceau("raytrace --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("usage: faisceau raytrace"), std::string::npos);
}

std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  for (std::string field; std::getline(s, field, ',');) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

TEST(CliBenchError, TableCsvAndPlot) {
  const std::string dir = test::scratch_dir();
  const auto r = run_faisceau("bench-error " + cornell() + " --size 48x48 --spp 1,16 --quiet --csv " + dir +
                              "/e.csv --plot " + dir + "/e");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("| cornell-box | exact map + raster | — |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| cornell-box | ray tracing | 16 |"), std::string::npos) << r.out;
  const auto lines = test::lines_of(test::read_file(dir + "/e.csv"));
  ASSERT_EQ(lines.size(), 5u);  // the exact map, the fast kernel's (tests/cli/test_cli_kernel.cpp), spp 1 and 16
  EXPECT_EQ(lines[0], "scene,method,spp,seconds,cpu_seconds,rmse,max_abs,pixels_off,faces_missed,visible_faces");
  const auto exact = csv_fields(lines[1]), one = csv_fields(lines[3]), sixteen = csv_fields(lines[4]);
  ASSERT_EQ(exact.size(), 10u);
  ASSERT_EQ(sixteen.size(), 10u);
  EXPECT_EQ(exact[1], "exact map + raster");
  EXPECT_EQ(exact[5], "0");  // the reference against itself
  EXPECT_EQ(one[2], "1");
  // Against the exact image: some error, less with more samples, and the
  // box's walls, floor, ceiling and blocks (11 faces) all hit.
  EXPECT_GT(std::stod(one[5]), 0);
  EXPECT_LT(std::stod(sixteen[5]), std::stod(one[5]));
  EXPECT_LE(std::stod(sixteen[6]), 1.0);
  EXPECT_EQ(sixteen[8], "0");
  EXPECT_EQ(sixteen[9], "11");
  EXPECT_NE(test::read_file(dir + "/e.svg").find("<svg"), std::string::npos);
  EXPECT_EQ(test::read_file(dir + "/e.png").substr(1, 3), "PNG");

  // Several scenes: one table, one CSV, a series each.
  const auto two = run_faisceau("bench-error " + cornell() + " '" + test::data_path("scenes/polyhedra.json") +
                                "' --size 16x16 --spp 1 --quiet --csv " + dir + "/two.csv");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  const auto rows = test::lines_of(test::read_file(dir + "/two.csv"));
  ASSERT_EQ(rows.size(), 7u);
  EXPECT_EQ(rows[4].rfind("polyhedra,exact map + raster,", 0), 0u);

  for (const char* bad : {"--spp 1,,4", "--spp 0", "--spp 4,x", "--runs 0"}) {
    const auto b = run_faisceau("bench-error " + cornell() + " --size 8x8 " + bad + " --csv " + dir + "/b.csv");
    EXPECT_EQ(b.exit_code, 2) << bad;
    EXPECT_EQ(test::lines_of(b.err).size(), 1u) << b.err;
    EXPECT_FALSE(fs::exists(dir + "/b.csv"));
  }
}

}  // namespace
}  // namespace faisceau
