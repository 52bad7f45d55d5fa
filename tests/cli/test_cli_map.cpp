// `map`, `render` and `visible` on the command line: outputs, determinism,
// exit codes, and no partial output on failure.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <sstream>

#include "support/test_support.h"

namespace faisceau {
namespace {

using test::run_faisceau;
namespace fs = std::filesystem;

std::string cornell() { return "'" + test::data_path("scenes/cornell-box.json") + "'"; }

// The map file without its timings and peak memory (the contract allows
// stats to differ).
std::string without_timings(std::string text) {
  return std::regex_replace(text, std::regex("\"(seconds[a-z_]*|peak_memory_bytes)\": [-0-9.e+]+"), "");
}

TEST(CliMap, MapIsValidAndDeterministic) {
  const std::string dir = test::scratch_dir();
  for (const char* name : {"a.json", "b.json"}) {
    const auto r = run_faisceau("map " + cornell() + " -o " + dir + "/" + name);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const std::string a = test::read_file(dir + "/a.json");
  EXPECT_EQ(without_timings(a), without_timings(test::read_file(dir + "/b.json")));
  EXPECT_NE(a.find("\"format\": \"faisceau-map\""), std::string::npos);
  EXPECT_NE(a.find("\"edges\""), std::string::npos);
  EXPECT_NE(a.find("\"beams_built\""), std::string::npos);
  // The image 2-G-map and the exact arrangement passed their own checks.
  EXPECT_NE(a.find("\"valid\": true"), std::string::npos);
  const auto check = run_faisceau("check " + dir + "/a.json");
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  EXPECT_NE(check.out.find("valid: true"), std::string::npos);
}

// Long maps show progress on stderr (gmap/progress.h, tested in
// test_render's progress tests); --quiet is accepted and keeps it silent.
TEST(CliMap, MapAndVisibleTakeQuiet) {
  const std::string dir = test::scratch_dir();
  const auto m = run_faisceau("map " + cornell() + " --quiet -o " + dir + "/m.json");
  EXPECT_EQ(m.exit_code, 0) << m.err;
  EXPECT_EQ(m.err, "");
  EXPECT_TRUE(fs::exists(dir + "/m.json"));
  const auto v = run_faisceau("visible " + cornell() + " --quiet -o " + dir + "/v.csv");
  EXPECT_EQ(v.exit_code, 0) << v.err;
  EXPECT_EQ(v.err, "");
  for (const char* command : {"map", "visible"})
    EXPECT_NE(run_faisceau(std::string(command) + " --help").out.find("--quiet"), std::string::npos) << command;
}

TEST(CliMap, SizeOptionChangesTheScreen) {
  const std::string dir = test::scratch_dir();
  const auto r = run_faisceau("map " + cornell() + " --size 64x32 -o " + dir + "/m.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string m = test::read_file(dir + "/m.json");
  EXPECT_NE(m.find("\"width\": 64, \"height\": 32"), std::string::npos);
  EXPECT_EQ(run_faisceau("check " + dir + "/m.json").exit_code, 0);
  const auto bad = run_faisceau("map " + cornell() + " --size 64 -o " + dir + "/n.json");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--size"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir + "/n.json"));
}

TEST(CliMap, RenderWritesSvgAndPdf) {
  const std::string dir = test::scratch_dir();
  for (const char* out : {"c.svg", "c.pdf"}) {
    const auto r = run_faisceau("render " + cornell() + " --shading flat --edges -o " + dir + "/" + out);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const std::string svg = test::read_file(dir + "/c.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  // The red wall's flat colour (0.63, 0.065, 0.05) appears as a fill,
  // sRGB-encoded for viewing (docs/cli.md, "Images").
  EXPECT_NE(svg.find("rgb(208,72,63)"), std::string::npos);
  EXPECT_EQ(test::read_file(dir + "/c.pdf").rfind("%PDF-1.5", 0), 0u);
  // Lit shading has the map's shadows: no warning, and the floor in the
  // blocks' shadow is ambient only, 0.73 x 0.15 = 0.1095: 93 of 255 in
  // sRGB, 28 with --linear.
  const auto lit = run_faisceau("render " + cornell() + " -o " + dir + "/l.svg");
  EXPECT_EQ(lit.exit_code, 0);
  EXPECT_EQ(lit.err, "");
  EXPECT_NE(test::read_file(dir + "/l.svg").find("rgb(93,93,93)"), std::string::npos);
  ASSERT_EQ(run_faisceau("render " + cornell() + " --linear -o " + dir + "/ll.svg").exit_code, 0);
  EXPECT_NE(test::read_file(dir + "/ll.svg").find("rgb(28,28,28)"), std::string::npos);
}

TEST(CliMap, FailuresLeaveNoOutput) {
  const std::string dir = test::scratch_dir();
  // Unsupported output type, unknown shading, bad scene: exit 2, no file.
  EXPECT_EQ(run_faisceau("render " + cornell() + " -o " + dir + "/x.gif").exit_code, 2);
  EXPECT_EQ(run_faisceau("render " + cornell() + " --shading phong -o " + dir + "/x.svg").exit_code, 2);
  test::write_file(dir + "/bad.json", "{\"camera\": 1}");
  EXPECT_EQ(run_faisceau("map " + dir + "/bad.json -o " + dir + "/x.json").exit_code, 2);
  EXPECT_EQ(run_faisceau("map " + cornell()).exit_code, 2);  // no -o
  // A folder that does not exist: the write fails, nothing is left.
  const auto r = run_faisceau("map " + cornell() + " -o " + dir + "/missing/x.json");
  EXPECT_EQ(r.exit_code, 2);
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.path().filename() != "bad.json";
  EXPECT_EQ(files, 0u);
}

TEST(CliMap, VisibleCsvListsEverySourceFace) {
  const auto r = run_faisceau("visible " + cornell());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream in(r.out);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "face,object,area");
  int rows = 0;
  double total = 0;
  while (std::getline(in, line)) {
    const auto last = line.rfind(',');
    EXPECT_EQ(line.substr(0, line.find(',')), std::to_string(rows));
    total += std::stod(line.substr(last + 1));
    ++rows;
  }
  EXPECT_EQ(rows, 16);
  // The box fills the screen except the black background beyond the open
  // front: the sum is below W*H and well above half of it.
  EXPECT_LT(total, 512.0 * 512.0);
  EXPECT_GT(total, 0.5 * 512.0 * 512.0);
}

// `visible` takes its areas from the exact map: a face seen only as a
// sliver thinner than the written map's snap-rounding grid (2^-32 px),
// which the rounded rings lose, keeps its area (issue 13, item 6). An
// orthographic view at 100 px a unit: a 1e-12 x 1 quad is 1e-10 px wide
// and 1e-8 px² in area.
TEST(CliMap, VisibleAreasOfSliversComeFromTheExactMap) {
  const std::string dir = test::scratch_dir();
  test::write_file(dir + "/s.json", R"({"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "projection": "orthographic",
      "view_height": 2, "width": 200, "height": 200}, "materials": {"m": {"color": [1, 1, 1]}},
      "objects": [{"name": "sliver", "material": "m", "polygons": [[[0, -0.5, 1], [1e-12, -0.5, 1], [1e-12, 0.5, 1], [0, 0.5, 1]]]},
                  {"name": "back", "material": "m", "polygons": [[[-0.5, -0.5, 0], [0.5, -0.5, 0], [0.5, 0.5, 0], [-0.5, 0.5, 0]]]}]})");
  const auto r = run_faisceau("visible " + dir + "/s.json --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream in(r.out);
  std::string header, sliver, back;
  std::getline(in, header);
  std::getline(in, sliver);
  std::getline(in, back);
  EXPECT_NEAR(std::stod(sliver.substr(sliver.rfind(',') + 1)), 1e-8, 1e-14) << sliver;
  EXPECT_NEAR(std::stod(back.substr(back.rfind(',') + 1)), 1e4 - 1e-8, 1e-6) << back;
}

}  // namespace
}  // namespace faisceau
