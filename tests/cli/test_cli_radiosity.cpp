// faisceau radiosity: the picture shows the emitter brightest, --stats
// accounts for the energy, bad options and inputs are one-line errors.
#include <gtest/gtest.h>

#include <cairo.h>

#include <cstdint>
#include <filesystem>
#include <sstream>

#include "render/image.h"
#include "support/test_support.h"

namespace faisceau {
namespace {

namespace fs = std::filesystem;
using test::run_faisceau;

std::string box() { return "'" + test::data_path("scenes/radiosity-box.json") + "'"; }

// The mean of a PNG pixel's three 8-bit channels.
double png_value(cairo_surface_t* s, int x, int y) {
  const unsigned char* data = cairo_image_surface_get_data(s);
  const std::uint32_t p =
      reinterpret_cast<const std::uint32_t*>(data + std::ptrdiff_t(y) * cairo_image_surface_get_stride(s))[x];
  return (double((p >> 16) & 0xff) + double((p >> 8) & 0xff) + double(p & 0xff)) / 3;
}

TEST(CliRadiosity, PngShowsTheEmitterBrightest) {
  const std::string dir = test::scratch_dir();
  const auto r = run_faisceau("radiosity " + box() + " --size 64x64 --patch-size 0.2 --quiet -o " + dir + "/r.png");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  cairo_surface_t* s = cairo_image_surface_create_from_png((dir + "/r.png").c_str());
  ASSERT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  // The lamp (y = 0.999, x and z in [0.35, 0.65]) covers x 25-38, y 7-10 of the picture.
  const double lamp = png_value(s, 32, 8);
  EXPECT_EQ(lamp, 255);
  double brightest_elsewhere = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      if (y < 6 || y > 11 || x < 23 || x > 41) brightest_elsewhere = std::max(brightest_elsewhere, png_value(s, x, y));
  EXPECT_LT(brightest_elsewhere, lamp);
  EXPECT_GT(brightest_elsewhere, 0);  // the walls are lit by the lamp
  cairo_surface_destroy(s);
}

TEST(CliRadiosity, StatsAccountForTheEnergy) {
  const std::string dir = test::scratch_dir();
  const auto r = run_faisceau("radiosity " + box() + " --size 32x32 --patch-size 0.25 --iterations 40 --stats --quiet -o " +
                              dir + "/r.pfm");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = test::lines_of(r.out);
  ASSERT_EQ(lines.size(), 41u) << r.out;
  EXPECT_EQ(lines[0], "iteration,emitted,shot,unshot,absorbed,escaped");
  for (std::size_t i = 1; i < lines.size(); ++i) {
    std::istringstream row(lines[i]);
    double v[6];
    char comma;
    row >> v[0];
    for (int k = 1; k < 6; ++k) row >> comma >> v[k];
    EXPECT_EQ(v[0], double(i));
    EXPECT_NEAR(v[3] + v[4] + v[5], v[1], 1e-9 * v[1]) << lines[i];
  }
  const Image image = read_pfm(test::read_file(dir + "/r.pfm"), "r.pfm");
  EXPECT_EQ(image.width, 32);
}

TEST(CliRadiosity, RastersArePerPatchVectorPicturesPerFace) {
  const std::string dir = test::scratch_dir();
  const auto r = run_faisceau("radiosity " + box() + " --size 64x64 --patch-size 0.25 --quiet -o " + dir + "/r.pfm");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Image image = read_pfm(test::read_file(dir + "/r.pfm"), "r.pfm");
  // Two points of the back wall (z = 1, screen y 14 to 50) in its top and bottom rows of patches.
  const glm::dvec3 upper = image.at(32, 18), lower = image.at(32, 45);
  EXPECT_GT(upper.x, 0);
  EXPECT_NE(upper, lower);
}

TEST(CliRadiosity, SvgAndPdfAreWritten) {
  const std::string dir = test::scratch_dir();
  for (const char* ext : {".svg", ".pdf"}) {
    const auto r = run_faisceau("radiosity " + box() + " --size 32x32 --patch-size 0.25 --quiet -o " + dir + "/r" + ext);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_GT(fs::file_size(dir + "/r" + ext), 100u) << ext;
  }
}

TEST(CliRadiosity, NoEmitterWarnsAndDrawsBlack) {
  const std::string dir = test::scratch_dir();
  test::write_file(dir + "/s.json", R"({"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "fov_y_deg": 40, "width": 8, "height": 8},
    "materials": {"white": {"color": [1, 1, 1]}},
    "objects": [{"name": "a", "material": "white", "polygons": [[[-5, -5, 0], [5, -5, 0], [5, 5, 0], [-5, 5, 0]]]}]})");
  const auto r = run_faisceau("radiosity " + dir + "/s.json --quiet -o " + dir + "/r.pfm");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("faisceau: warning: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("emit"), std::string::npos) << r.err;
  const Image image = read_pfm(test::read_file(dir + "/r.pfm"), "r.pfm");
  for (const auto& p : image.pixels) EXPECT_EQ(p, glm::dvec3(0));
}

// One error line naming `where`, exit 2, no output left behind.
void expect_input_error(const std::string& args, const std::string& where, const std::string& output) {
  const auto r = run_faisceau(args);
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
  const auto lines = test::lines_of(r.err);
  ASSERT_EQ(lines.size(), 1u) << args << "\n" << r.err;
  EXPECT_EQ(lines[0].rfind("faisceau: error: ", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find(where), std::string::npos) << lines[0];
  EXPECT_FALSE(fs::exists(output)) << args;
}

TEST(CliRadiosity, BadOptionsAndInputsAreUsageErrors) {
  const std::string dir = test::scratch_dir(), out = dir + "/r.png";
  expect_input_error("radiosity " + box() + " --iterations 0 -o " + out, "--iterations", out);
  expect_input_error("radiosity " + box() + " --iterations many -o " + out, "--iterations", out);
  expect_input_error("radiosity " + box() + " --patch-size -1 -o " + out, "--patch-size", out);
  expect_input_error("radiosity " + box() + " --patch-size inf -o " + out, "--patch-size", out);
  expect_input_error("radiosity " + box() + " --shading lit -o " + out, "--shading", out);
  expect_input_error("radiosity " + box() + " -o " + dir + "/r.txt", "-o", dir + "/r.txt");
  expect_input_error("radiosity " + box(), "-o", out);
  expect_input_error("radiosity " + dir + "/missing.json -o " + out, "missing.json", out);
  test::write_file(dir + "/bad.json", R"({"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "fov_y_deg": 40, "width": 8, "height": 8},
    "materials": {"m": {"color": [1, 1, 1], "emit": [1, -1, 0]}}, "objects": []})");
  expect_input_error("radiosity " + dir + "/bad.json -o " + out, "/materials/m/emit", out);
}

}  // namespace
}  // namespace faisceau
