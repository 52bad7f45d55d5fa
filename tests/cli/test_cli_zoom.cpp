// `render` to PNG and PFM and `zoom` on the command line (docs/cli.md,
// "Images"): zoom reads nothing but the map, PFM and PNG hold the
// raster's values (PNG sRGB-encoded x255 rounded; linear with --linear), bad
// --window / --size / combinations exit 2 with no output file.
#include <gtest/gtest.h>

#include <cairo/cairo.h>

#include <cstdint>
#include <filesystem>

#include "gmap/map_file.h"
#include "render/image.h"
#include "render/raster.h"
#include "support/test_support.h"

namespace faisceau {
namespace {

using test::run_faisceau;
namespace fs = std::filesystem;

// The Cornell box (polygons only: one file) copied into `dir`, and its map.
std::string cornell_map(const std::string& dir) {
  fs::copy_file(test::data_path("scenes/cornell-box.json"), dir + "/s.json");
  const auto r = run_faisceau("map " + dir + "/s.json --size 64x64 -o " + dir + "/m.json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return dir + "/m.json";
}

Image pfm(const std::string& path) { return read_pfm(test::read_file(path), path); }

// The 8-bit channels of a PNG, decoded by Cairo (RGB24: 0x00RRGGBB words).
std::vector<std::uint8_t> png_channels(const std::string& path, int& width, int& height) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  EXPECT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS) << path;
  width = cairo_image_surface_get_width(s), height = cairo_image_surface_get_height(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  std::vector<std::uint8_t> out;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::uint32_t p = reinterpret_cast<const std::uint32_t*>(data + std::ptrdiff_t(y) * stride)[x];
      out.insert(out.end(), {std::uint8_t(p >> 16), std::uint8_t(p >> 8), std::uint8_t(p)});
    }
  cairo_surface_destroy(s);
  return out;
}

TEST(CliZoom, ReadsNothingButTheMap) {
  const std::string dir = test::scratch_dir();
  const std::string map = cornell_map(dir);
  const auto render = run_faisceau("render " + dir + "/s.json --size 64x64 -o " + dir + "/r.pfm");
  ASSERT_EQ(render.exit_code, 0) << render.err;
  fs::remove(dir + "/s.json");
  // Lit: camera, lights and faces come from the map itself.
  const auto zoom = run_faisceau("zoom " + map + " --window 0,0,64,64 -o " + dir + "/z.pfm");
  ASSERT_EQ(zoom.exit_code, 0) << zoom.err;
  const Image r = pfm(dir + "/r.pfm"), z = pfm(dir + "/z.pfm");
  ASSERT_EQ(z.width, 64);
  ASSERT_EQ(z.height, 64);
  EXPECT_EQ(r.pixels, z.pixels);
  // Not a black or flat picture: the lit walls vary.
  EXPECT_NE(z.at(5, 32), z.at(5, 10));
}

TEST(CliZoom, PfmHoldsTheRasterAndPngItsChannels) {
  const std::string dir = test::scratch_dir();
  const std::string map = cornell_map(dir);
  const std::string window = " --window 10.5,20.25,40.5,50.25 --size 48x40 --shading flat -o " + dir;
  for (const char* out : {"/z.pfm", "/z.png", "/zl.png --linear"}) {
    const auto r = run_faisceau("zoom " + map + window + out);
    ASSERT_EQ(r.exit_code, 0) << out << r.err;
    EXPECT_EQ(r.err, "") << out;
  }
  // --srgb, the default since v1.1: the same bytes, and a warning.
  const auto srgb = run_faisceau("zoom " + map + window + "/zs.png --srgb");
  ASSERT_EQ(srgb.exit_code, 0) << srgb.err;
  EXPECT_EQ(srgb.err, "faisceau: warning: --srgb: sRGB is the default now: the option does nothing and will be removed\n");
  EXPECT_EQ(test::read_file(dir + "/zs.png"), test::read_file(dir + "/z.png"));
  const Image expected = rasterize(read_map_file(map, nullptr), ShadingMode::flat,
                                   {glm::dvec4(10.5, 20.25, 40.5, 50.25), 48, 40}, nullptr);
  const Image z = pfm(dir + "/z.pfm");
  ASSERT_EQ(z.width, 48);
  ASSERT_EQ(z.height, 40);
  for (std::size_t i = 0; i < z.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) ASSERT_EQ(z.pixels[i][c], double(float(expected.pixels[i][c]))) << i;
  for (const auto& [file, encoding] : {std::pair<const char*, ColorEncoding>{"/z.png", ColorEncoding::srgb},
                                       {"/zl.png", ColorEncoding::linear}}) {
    int w = 0, h = 0;
    const auto channels = png_channels(dir + file, w, h);
    ASSERT_EQ(w, 48);
    ASSERT_EQ(h, 40);
    int differing_from_linear = 0;
    for (std::size_t i = 0; i < expected.pixels.size(); ++i)
      for (int c = 0; c < 3; ++c) {
        const double v = expected.pixels[i][c];
        ASSERT_EQ(channels[3 * i + c], png_channel(v, encoding)) << file << " " << i;
        differing_from_linear += channels[3 * i + c] != png_channel(v, ColorEncoding::linear);
      }
    if (encoding == ColorEncoding::srgb) {
      EXPECT_GT(differing_from_linear, 1000) << "sRGB is not linear";
    }
  }
  EXPECT_EQ(png_channel(0.5, ColorEncoding::linear), 128);  // x255 rounded, no gamma
  EXPECT_EQ(png_channel(0.5, ColorEncoding::srgb), 188);
}

TEST(CliZoom, RenderWritesTheRasterToo) {
  const std::string dir = test::scratch_dir();
  const std::string map = cornell_map(dir);
  for (const char* out : {"/r.png", "/r.pfm"}) {
    const auto r = run_faisceau("render " + dir + "/s.json --size 64x64 --shading flat -o " + dir + out);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_EQ(test::read_file(dir + "/r.png").substr(1, 3), "PNG");
  const Image expected = rasterize(read_map_file(map, nullptr), ShadingMode::flat, {}, nullptr);
  const Image r = pfm(dir + "/r.pfm");
  for (std::size_t i = 0; i < r.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) ASSERT_EQ(r.pixels[i][c], double(float(expected.pixels[i][c]))) << i;
}

TEST(CliZoom, VectorWindows) {
  const std::string dir = test::scratch_dir();
  const std::string map = cornell_map(dir);
  const auto r = run_faisceau("zoom " + map + " --window 0,0,32,16 --size 200x100 --edges -o " + dir + "/z.svg");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(test::read_file(dir + "/z.svg").find("width=\"200\" height=\"100\""), std::string::npos);
  EXPECT_EQ(run_faisceau("zoom " + map + " --window 0,0,32,16 -o " + dir + "/z.pdf").exit_code, 0);
}

TEST(CliZoom, MapWithoutShadingDataIsDrawnFlatWithAWarning) {
  const std::string dir = test::scratch_dir();
  test::write_file(dir + "/m.json", R"({"format": "faisceau-map", "version": 1, "width": 4, "height": 2,
      "background": [0, 0, 0], "lights": 0, "regions": [
      {"id": 0, "path": [], "color": [0.25, 0.5, 1], "rings": [[[0, 0], [4, 0], [4, 2], [0, 2]]]}]})");
  const auto r = run_faisceau("zoom " + dir + "/m.json --window 1,0,3,2 -o " + dir + "/z.pfm");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("faisceau: warning: --shading: the map carries no shading data"), std::string::npos) << r.err;
  const Image z = pfm(dir + "/z.pfm");
  EXPECT_EQ(z.at(3, 1), glm::dvec3(0.25, 0.5, 1));
}

void expect_refused(const std::string& args, const std::string& where) {
  const std::string dir = test::scratch_dir();
  const std::string map = cornell_map(dir);
  for (const char* out : {"/z.png", "/z.svg"}) {
    const auto r = run_faisceau("zoom " + map + " " + args + " -o " + dir + out);
    EXPECT_EQ(r.exit_code, 2) << args << r.err;
    const auto lines = test::lines_of(r.err);
    ASSERT_EQ(lines.size(), 1u) << args << r.err;
    EXPECT_EQ(lines[0].rfind("faisceau: error: " + where + ": ", 0), 0u) << lines[0];
    EXPECT_FALSE(fs::exists(dir + out)) << args;
  }
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.path().filename() != "s.json" && e.path().filename() != "m.json";
  EXPECT_EQ(files, 0u) << args;
}

TEST(CliZoom, BadWindowOrSizeExitsWithTwoAndWritesNothing) {
  for (const char* w : {"1,2,3", "1,2,3,4,5", "a,b,c,d", "0,0,1,nan", "0,0,inf,1", "3,0,1,4", "0,4,1,4", "0, 0,1,1",
                        "0,0,1e-320,1e-320"})
    expect_refused(std::string("--window '") + w + "'", "--window");
  expect_refused("", "--window");  // required
  for (const char* s : {"0x4", "12", "4x", "70000x10", "-3x4"})
    expect_refused(std::string("--window 0,0,1,1 --size ") + s, "--size");
  // Beyond what a PNG writer takes: refused before any work.
  const std::string dir = test::scratch_dir();
  const auto big = run_faisceau("zoom " + cornell_map(dir) + " --window 0,0,1,1 --size 40000x2 -o " + dir + "/z.png");
  EXPECT_EQ(big.exit_code, 2);
  EXPECT_NE(big.err.find("faisceau: error: --size: a PNG is at most 32767"), std::string::npos) << big.err;
  EXPECT_FALSE(fs::exists(dir + "/z.png"));
  expect_refused("--window 0,0,1,1 --shading phong", "--shading");
}

// A raster is refused beyond --max-pixels (2^28 by default), saying the
// memory it would take, before any is allocated (issue 13: a map 1e9 px
// wide zoomed at its own size failed in vector::reserve).
TEST(CliZoom, RastersBeyondThePixelLimitAreRefused) {
  const std::string dir = test::scratch_dir();
  test::write_file(dir + "/wide.json",
                   R"({"format": "faisceau-map", "version": 1, "width": 1000000000, "height": 768, "background": [0, 0, 0],
                       "lights": 0, "regions": [{"id": 0, "path": [], "color": [0, 0, 0],
                       "rings": [[[0, 0], [1000000000, 0], [1000000000, 768], [0, 768]]]}], "stats": {}})");
  const auto wide = run_faisceau("zoom " + dir + "/wide.json --window 0,0,1000000000,768 -o " + dir + "/z.pfm");
  EXPECT_EQ(wide.exit_code, 2) << wide.err;
  EXPECT_NE(wide.err.find("faisceau: error: --size: a 1000000000x768 raster is 7.68e+11 pixels, 1.72e+04 GiB"),
            std::string::npos)
      << wide.err;
  EXPECT_FALSE(fs::exists(dir + "/z.pfm"));
  // The limit is the user's to move, both ways.
  const std::string map = cornell_map(dir);
  const auto small = run_faisceau("zoom " + map + " --window 0,0,8,8 --size 20x20 --max-pixels 399 -o " + dir + "/z.pfm");
  EXPECT_EQ(small.exit_code, 2);
  EXPECT_NE(small.err.find("over the limit of 399 pixels"), std::string::npos) << small.err;
  EXPECT_EQ(run_faisceau("zoom " + map + " --window 0,0,8,8 --size 20x20 --max-pixels 400 -o " + dir + "/z.pfm").exit_code, 0);
  EXPECT_EQ(run_faisceau("zoom " + map + " --window 0,0,8,8 --max-pixels 0 -o " + dir + "/y.pfm").exit_code, 2);
  const auto traced = run_faisceau("raytrace " + dir + "/s.json --spp 1 --size 65536x65536 -o " + dir + "/r.pfm");
  EXPECT_EQ(traced.exit_code, 2);
  EXPECT_NE(traced.err.find("faisceau: error: --size: a 65536x65536 raster"), std::string::npos) << traced.err;
}

TEST(CliZoom, OptionsThatDoNotFitTheOutput) {
  const std::string dir = test::scratch_dir();
  const std::string map = cornell_map(dir);
  const auto linear = run_faisceau("zoom " + map + " --window 0,0,8,8 --linear -o " + dir + "/z.pfm");
  EXPECT_EQ(linear.exit_code, 2);
  EXPECT_NE(linear.err.find("faisceau: error: --linear: a PFM is always linear"), std::string::npos) << linear.err;
  const auto edges = run_faisceau("zoom " + map + " --window 0,0,8,8 --edges -o " + dir + "/z.png");
  EXPECT_EQ(edges.exit_code, 2);
  EXPECT_NE(edges.err.find("--edges"), std::string::npos);
  EXPECT_EQ(run_faisceau("zoom " + map + " --window 0,0,8,8 -o " + dir + "/z.gif").exit_code, 2);
  const auto missing = run_faisceau("zoom " + dir + "/none.json --window 0,0,8,8 -o " + dir + "/z.png");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("none.json"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir + "/z.pfm") || fs::exists(dir + "/z.png") || fs::exists(dir + "/z.gif"));
  const auto help = run_faisceau("zoom --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("usage: faisceau zoom MAP.json --window X0,Y0,X1,Y1"), std::string::npos);
}

}  // namespace
}  // namespace faisceau
