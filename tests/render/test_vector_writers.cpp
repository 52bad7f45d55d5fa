// SVG and PDF writers (render/vector_picture.h): coordinates survive to
// 1e-9 px (SVG) and 5e-9 px (PDF), zoom windows, no seams between regions
// in real rasterisers (rsvg-convert, pdftoppm), a well-formed PDF, and
// deterministic bytes.
#include <gtest/gtest.h>

#include <cairo/cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/vector_picture.h"
#include "support/test_support.h"

namespace faisceau {
namespace {

namespace fs = std::filesystem;
using Subpath = std::vector<glm::dvec2>;

Ring rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};  // positive area, y down
}
Ring reversed(Ring r) { return Ring(r.rbegin(), r.rend()); }

Region region(std::vector<Ring> rings, glm::dvec3 color = {0.5, 0.5, 0.5}) {
  Region r;
  r.rings = std::move(rings);
  r.color = color;
  return r;
}

MapData map_of(int w, int h, std::vector<Region> regions) {
  MapData m;
  m.width = w, m.height = h;
  m.regions = std::move(regions);
  for (std::size_t i = 0; i < m.regions.size(); ++i) m.regions[i].id = static_cast<int>(i);
  return m;
}

std::string svg_of(const MapData& m, const VectorStyle& s = {}) {
  std::ostringstream out;
  write_svg(m, s, out);
  return out.str();
}
std::string pdf_of(const MapData& m, const VectorStyle& s = {}) {
  std::ostringstream out;
  write_pdf(m, s, out);
  return out.str();
}

// Every <path d="..."> of an SVG, as subpaths, in document order.
std::vector<std::vector<Subpath>> svg_paths(const std::string& svg) {
  std::vector<std::vector<Subpath>> paths;
  const std::regex d_attr(" d=\"([^\"]*)\"");
  for (std::sregex_iterator it(svg.begin(), svg.end(), d_attr), end; it != end; ++it) {
    const std::string d = (*it)[1];
    std::vector<Subpath> path;
    const char* p = d.c_str();
    while (*p) {
      const char op = *p++;
      if (op == 'Z') continue;
      EXPECT_TRUE(op == 'M' || op == 'L') << "unexpected path operator " << op;
      char* next;
      const double x = std::strtod(p, &next);
      EXPECT_EQ(*next, ' ');
      const double y = std::strtod(next + 1, &next);
      p = next;
      if (op == 'M') path.emplace_back();
      path.back().push_back({x, y});
    }
    paths.push_back(std::move(path));
  }
  return paths;
}

// The content stream of a PDF from write_pdf (uncompressed, /Length first).
std::string pdf_content(const std::string& pdf) {
  const std::size_t length_at = pdf.find("/Length ");
  const std::size_t stream_at = pdf.find("stream\n", length_at);
  if (length_at == std::string::npos || stream_at == std::string::npos)
    throw std::runtime_error("no content stream");
  const std::size_t length = std::stoul(pdf.substr(length_at + 8));
  EXPECT_EQ(pdf.compare(stream_at + 7 + length, 11, "\nendstream\n"), 0);
  return pdf.substr(stream_at + 7, length);
}

struct PdfPath {
  char paint;  // 'f' or 'S'
  std::vector<Subpath> subpaths;  // in page pixels, y down
};

// Paths of a content stream, after checking its preamble (1 unit = 1/1000
// px, y flipped) and that every number has at most 5 fractional digits.
std::vector<PdfPath> pdf_paths(const std::string& content, int height) {
  const std::string preamble = "0.001 0 0 -0.001 0 " + std::to_string(height) + " cm\n";
  EXPECT_EQ(content.compare(0, preamble.size(), preamble), 0) << content.substr(0, 80);
  std::vector<PdfPath> paths;
  PdfPath current;
  std::vector<double> operands;
  std::istringstream in(content.substr(preamble.size()));
  const std::regex number("-?[0-9]+(\\.[0-9]{1,5})?");
  for (std::string token; in >> token;) {
    if (token[0] == '/') {  // a name: /OC and a layer's
      operands.clear();
      continue;
    }
    if (std::isdigit(static_cast<unsigned char>(token.back()))) {
      EXPECT_TRUE(std::regex_match(token, number)) << "bad PDF number " << token;
      operands.push_back(std::stod(token));
      continue;
    }
    if (token == "m" || token == "l") {
      EXPECT_EQ(operands.size(), 2u);
      if (token == "m") current.subpaths.emplace_back();
      current.subpaths.back().push_back({operands[0] / 1000, operands[1] / 1000});
    } else if (token == "f" || token == "S") {
      current.paint = token[0];
      paths.push_back(std::move(current));
      current = {};
    }
    operands.clear();  // h, w, J, j, d, rg, RG, BDC, EMC, [, ]
  }
  return paths;
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

// How many subpaths equal `want` (same vertices, same order) within `tol`.
int count_matches(const std::vector<Subpath>& subpaths, const Subpath& want, double tol) {
  int n = 0;
  for (const Subpath& s : subpaths) {
    bool same = s.size() == want.size();
    for (std::size_t i = 0; same && i < s.size(); ++i)
      same = std::abs(s[i].x - want[i].x) <= tol && std::abs(s[i].y - want[i].y) <= tol;
    n += same;
  }
  return n;
}

std::vector<Subpath> all_subpaths(const std::vector<std::vector<Subpath>>& paths) {
  std::vector<Subpath> all;
  for (const auto& p : paths) all.insert(all.end(), p.begin(), p.end());
  return all;
}
std::vector<Subpath> all_subpaths(const std::vector<PdfPath>& paths) {
  std::vector<Subpath> all;
  for (const auto& p : paths) all.insert(all.end(), p.subpaths.begin(), p.subpaths.end());
  return all;
}

// A triangle 0.001 px across, off every 1/256 grid, in a hole of the screen.
const Ring tiny = {{20.123456789012345, 30.987654321098765},
                   {20.124456789012345, 30.987654321098765},
                   {20.123456789012345, 30.988654321098765}};

MapData tiny_map() {
  return map_of(64, 64, {region({rect(0, 0, 64, 64), reversed(tiny)}), region({tiny})});
}

TEST(VectorWriters, SvgKeepsTinyTriangleExactly) {
  const auto subpaths = all_subpaths(svg_paths(svg_of(tiny_map())));
  ASSERT_EQ(subpaths.size(), 6u);  // underlay and fill of 3 rings
  // Shortest round-trip strings: the doubles come back bit for bit.
  EXPECT_EQ(count_matches(subpaths, tiny, 0), 2);
  EXPECT_EQ(count_matches(subpaths, reversed(tiny), 0), 2);
  EXPECT_EQ(count_matches(subpaths, tiny, 1e-9), 2);
}

TEST(VectorWriters, PdfKeepsTinyTriangleTo5e9) {
  const auto paths = pdf_paths(pdf_content(pdf_of(tiny_map())), 64);
  ASSERT_EQ(paths.size(), 4u);
  EXPECT_EQ(paths[0].paint, 'S');  // underlays first
  EXPECT_EQ(paths[1].paint, 'S');
  EXPECT_EQ(paths[2].paint, 'f');
  EXPECT_EQ(paths[3].paint, 'f');
  // 5 fractional digits of 1/1000 px: half a quantum is 5e-9 px. (Cairo's
  // 24.8 fixed point would be off by up to 2e-3 px.)
  const double tol = 5e-9 + 1e-12;
  EXPECT_EQ(count_matches(paths[3].subpaths, tiny, tol), 1);
  EXPECT_EQ(count_matches(paths[2].subpaths, reversed(tiny), tol), 1);
  EXPECT_EQ(count_matches(all_subpaths(paths), tiny, tol), 2);
  EXPECT_EQ(count_matches(all_subpaths(paths), tiny, 1e-10), 0) << "test too lax?";
}

TEST(VectorWriters, ZoomWindowMapsOntoPage) {
  // Window [10, 30] x [20, 30] onto a 64 x 64 page: scale 3.2 by 6.4.
  const MapData m = map_of(64, 48, {region({{{20, 25}, {30, 30}, {10, 30}}}),  // centre, corners
                                    region({rect(40, 0, 50, 10)}),     // far outside: skipped
                                    region({rect(31, 25, 35, 27)}),    // 3.2 px right: skipped
                                    region({rect(28, 22, 40, 24)})});  // straddles: kept
  VectorStyle style;
  style.window = glm::dvec4(10, 20, 30, 30);
  style.width = style.height = 64;
  const Subpath want = {{32, 32}, {64, 64}, {0, 64}};
  const Subpath straddler = {{57.6, 12.8}, {96, 12.8}, {96, 25.6}, {57.6, 25.6}};

  const std::string svg = svg_of(m, style);
  EXPECT_NE(svg.find("width=\"64\" height=\"64\" viewBox=\"0 0 64 64\""), std::string::npos);
  const auto paths = svg_paths(svg);
  ASSERT_EQ(paths.size(), 4u);  // 2 regions x (underlay + fill)
  EXPECT_EQ(count_matches(paths[2], want, 1e-12), 1);
  EXPECT_EQ(count_matches(paths[3], straddler, 1e-12), 1);

  const std::string pdf = pdf_of(m, style);
  EXPECT_NE(pdf.find("/MediaBox [0 0 64 64]"), std::string::npos);
  const auto pdf_p = pdf_paths(pdf_content(pdf), 64);
  ASSERT_EQ(pdf_p.size(), 4u);
  EXPECT_EQ(count_matches(pdf_p[2].subpaths, want, 1e-12), 1);
  EXPECT_EQ(count_matches(pdf_p[3].subpaths, straddler, 5e-9), 1);

  // A window 1e-6 px wide (zoom 6.4e7) still centres its centre.
  style.window = glm::dvec4(20 - 5e-7, 25 - 5e-7, 20 + 5e-7, 25 + 5e-7);
  const auto deep = svg_paths(svg_of(m, style));
  ASSERT_EQ(deep.size(), 2u);
  ASSERT_FALSE(deep[1].empty());
  EXPECT_NEAR(deep[1][0][0].x, 32, 1e-6);
  EXPECT_NEAR(deep[1][0][0].y, 32, 1e-6);
}

TEST(VectorWriters, BadStylesAreRefused) {
  const MapData m = tiny_map();
  VectorStyle style;
  style.fill = {{1, 1, 1}};  // 2 regions
  EXPECT_THROW(svg_of(m, style), std::invalid_argument);
  style.fill.clear();
  style.window = glm::dvec4(10, 10, 10, 20);
  EXPECT_THROW(pdf_of(m, style), std::invalid_argument);
  style.window.reset();
  style.width = -3;
  EXPECT_THROW(svg_of(m, style), std::invalid_argument);
}

// ---- Rasterised by real viewers ----

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
  int max_channel(int x, int y) const {
    const std::uint8_t* p = &rgb[3 * (static_cast<std::size_t>(y) * width + x)];
    return std::max({p[0], p[1], p[2]});
  }
};

// Runs a shell command; returns its stdout and stderr.
std::string run(const std::string& command) {
  const std::string full = command + " 2>&1";
  FILE* pipe = ::popen(full.c_str(), "r");
  if (!pipe) throw std::runtime_error("popen failed");
  std::string output;
  char buf[256];
  while (std::fgets(buf, sizeof buf, pipe)) output += buf;
  const int status = ::pclose(pipe);
  EXPECT_EQ(status, 0) << command << ":\n" << output;
  return output;
}

// Runs a converter, which must say nothing (poppler reports syntax errors).
void convert(const std::string& command) { EXPECT_EQ(run(command), "") << command; }

bool have_tool(const std::string& name) {
  return std::system(("command -v " + name + " >/dev/null 2>&1").c_str()) == 0;
}

#define REQUIRE_TOOLS()                                                              \
  ASSERT_TRUE(have_tool("rsvg-convert") && have_tool("pdftoppm") && have_tool("pdfinfo")) \
      << "install rsvg-convert and pdftoppm/pdfinfo: apt-get install librsvg2-bin "   \
         "poppler-utils"

// rsvg-convert onto white, read back through Cairo's PNG reader.
Image rasterise_svg(const std::string& svg, const std::string& dir) {
  test::write_file(dir + "/in.svg", svg);
  Image img;
  convert("rsvg-convert -b white -o '" + dir + "/svg.png' '" + dir + "/in.svg'");
  cairo_surface_t* s = cairo_image_surface_create_from_png((dir + "/svg.png").c_str());
  EXPECT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
    img.width = cairo_image_surface_get_width(s);
    img.height = cairo_image_surface_get_height(s);
    const int stride = cairo_image_surface_get_stride(s);
    const unsigned char* data = cairo_image_surface_get_data(s);
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        const auto px = *reinterpret_cast<const std::uint32_t*>(data + y * stride + 4 * x);
        EXPECT_EQ(px >> 24, 0xFFu);  // opaque over the white background
        img.rgb.insert(img.rgb.end(), {std::uint8_t(px >> 16), std::uint8_t(px >> 8),
                                       std::uint8_t(px)});
      }
  }
  cairo_surface_destroy(s);
  return img;
}

// pdftoppm at 72 dpi (1 px per pt) on its white paper, as binary PPM.
Image rasterise_pdf(const std::string& pdf, const std::string& dir) {
  test::write_file(dir + "/in.pdf", pdf);
  convert("pdftoppm -r 72 -singlefile '" + dir + "/in.pdf' '" + dir + "/pdf'");
  const std::string ppm = test::read_file(dir + "/pdf.ppm");
  std::istringstream in(ppm);
  std::string magic;
  int maxval = 0;
  Image img;
  in >> magic >> img.width >> img.height >> maxval;
  in.get();
  EXPECT_EQ(magic, "P6");
  EXPECT_EQ(maxval, 255);
  const std::size_t n = 3 * static_cast<std::size_t>(img.width) * img.height;
  const std::size_t at = static_cast<std::size_t>(in.tellg());
  EXPECT_EQ(ppm.size(), at + n);
  img.rgb.assign(ppm.begin() + at, ppm.begin() + at + std::min(n, ppm.size() - at));
  return img;
}

// Black regions tiling the convex polygon `hull` (positive area), white
// outside. The paper under everything is white, so any seam between the
// black regions shows as a light pixel.
MapData seam_map(const std::vector<Ring>& pieces, const Ring& hull) {
  std::vector<Region> regions = {region({rect(0, 0, 64, 64), reversed(hull)}, {1, 1, 1})};
  for (const Ring& p : pieces) regions.push_back(region({p}, {0, 0, 0}));
  return map_of(64, 64, std::move(regions));
}

// The lightest pixel at least `margin` px inside the convex `hull`.
int lightest_inside(const Image& img, const Ring& hull, double margin = 2) {
  int lightest = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const glm::dvec2 c(x + 0.5, y + 0.5);
      bool inside = true;
      for (std::size_t i = 0; inside && i < hull.size(); ++i) {
        const glm::dvec2 a = hull[i], d = hull[(i + 1) % hull.size()] - a;
        inside = (d.x * (c.y - a.y) - d.y * (c.x - a.x)) / std::hypot(d.x, d.y) >= margin;
      }
      if (inside) lightest = std::max(lightest, img.max_channel(x, y));
    }
  return lightest;
}

void expect_no_seams(const std::vector<Ring>& pieces, const Ring& hull) {
  const MapData m = seam_map(pieces, hull);
  const std::string dir = test::scratch_dir();
  VectorStyle with, without;
  without.underlay = false;
  struct Case {
    const char* viewer;
    bool underlay;
    Image img;
  };
  const Case cases[] = {{"rsvg-convert", true, rasterise_svg(svg_of(m, with), dir)},
                        {"rsvg-convert", false, rasterise_svg(svg_of(m, without), dir)},
                        {"pdftoppm", true, rasterise_pdf(pdf_of(m, with), dir)},
                        {"pdftoppm", false, rasterise_pdf(pdf_of(m, without), dir)}};
  for (const Case& c : cases) {
    ASSERT_EQ(c.img.width, 64) << c.viewer;
    ASSERT_EQ(c.img.height, 64) << c.viewer;
    const int lightest = lightest_inside(c.img, hull);
    std::printf("  %s, underlay %s: lightest pixel inside %d/255\n", c.viewer,
                c.underlay ? "on " : "off", lightest);
    if (c.underlay)
      EXPECT_LE(lightest, 5) << c.viewer << " shows a seam with the underlay";
    else  // the test has teeth: without the underlay the seams show
      EXPECT_GT(lightest, 5) << c.viewer << " shows no seam even without the underlay";
  }
  fs::remove_all(dir);
}

TEST(VectorWriters, NoSeamsAlongASlantedSplit) {
  REQUIRE_TOOLS();
  const Ring hull = rect(8, 8, 56, 56);
  expect_no_seams({{{8, 8}, {56, 8}, {56, 44.91}, {8, 21.37}},
                   {{8, 21.37}, {56, 44.91}, {56, 56}, {8, 56}}},
                  hull);
}

TEST(VectorWriters, NoSeamsInAFanOfFiftyTriangles) {
  REQUIRE_TOOLS();
  const glm::dvec2 centre(31.37, 32.71);
  const double pi = std::acos(-1.0);
  Ring hull;
  for (int k = 0; k < 50; ++k) {
    const double t = 2 * pi * k / 50 + 0.1;  // increasing angle: positive area, y down
    hull.push_back(centre + 22.0 * glm::dvec2(std::cos(t), std::sin(t)));
  }
  std::vector<Ring> fan;
  for (int k = 0; k < 50; ++k) fan.push_back({centre, hull[k], hull[(k + 1) % 50]});
  expect_no_seams(fan, hull);
}

TEST(VectorWriters, PdfIsWellFormed) {
  REQUIRE_TOOLS();
  MapData m = map_of(80, 48, {region({rect(0, 0, 80, 48)})});
  m.edges = std::vector<MapEdge>{{{0, 0}, {80, 48}, 0, -1, EdgeKind::crease}};
  VectorStyle style;
  style.edge_kinds = default_edge_kinds();
  const std::string pdf = pdf_of(m, style);

  // startxref -> "xref", 7 entries of 20 bytes (catalog, pages, page,
  // content, the background's layer, the creases'), each at "N 0 obj".
  const std::size_t sx = pdf.rfind("startxref\n");
  ASSERT_NE(sx, std::string::npos);
  EXPECT_EQ(pdf.substr(pdf.size() - 6), "%%EOF\n");
  const std::size_t xref = std::stoul(pdf.substr(sx + 10));
  ASSERT_EQ(pdf.compare(xref, 9, "xref\n0 7\n"), 0);
  EXPECT_EQ(pdf.compare(xref + 9, 20, "0000000000 65535 f \n"), 0);
  for (int n = 1; n <= 6; ++n) {
    const std::string entry = pdf.substr(xref + 9 + 20 * n, 20);
    ASSERT_EQ(entry.substr(10), " 00000 n \n") << entry;
    const std::size_t offset = std::stoul(entry.substr(0, 10));
    const std::string obj = std::to_string(n) + " 0 obj\n";
    EXPECT_EQ(pdf.compare(offset, obj.size(), obj), 0) << "object " << n;
    EXPECT_EQ(pdf[offset - 1], '\n');
  }
  EXPECT_EQ(pdf.compare(xref + 9 + 140, 8, "trailer\n"), 0);

  const std::string dir = test::scratch_dir();
  test::write_file(dir + "/in.pdf", pdf);
  const std::string info = run("pdfinfo '" + dir + "/in.pdf'");
  EXPECT_EQ(info.find("rror"), std::string::npos) << info;
  EXPECT_TRUE(std::regex_search(info, std::regex("Page size: +80 x 48 pts"))) << info;
  EXPECT_TRUE(std::regex_search(info, std::regex("PDF version: +1\\.5"))) << info;
  const Image img = rasterise_pdf(pdf, dir);  // checks pdftoppm is silent
  EXPECT_EQ(img.width, 80);
  EXPECT_EQ(img.height, 48);
  // y is flipped correctly: the crease runs from the top-left corner.
  if (img.width == 80 && img.height == 48) {
    EXPECT_LT(img.max_channel(2, 1), 160);    // on the edge near (0, 0): dark grey
    EXPECT_GT(img.max_channel(2, 46), 100);   // far from it: the region's grey
    EXPECT_EQ(img.max_channel(2, 46), 188);   // 0.5, sRGB-encoded
  }
  fs::remove_all(dir);
}

TEST(VectorWriters, EdgesAreStrokedByKindAfterTheFills) {
  MapData m = tiny_map();
  m.edges = std::vector<MapEdge>{{{1, 2}, {3, 4}, 0, -1, EdgeKind::boundary},
                                 {{5, 6}, {7, 8}, 0, 1, EdgeKind::silhouette},
                                 {{500, 6}, {700, 8}, 0, 1, EdgeKind::intersection}};  // off page
  VectorStyle style;
  style.edge_kinds.fill(true);
  style.edge_strokes[std::size_t(EdgeKind::boundary)].width = 2;
  const std::string svg = svg_of(m, style);
  // Silhouettes over boundaries, both over the fills.
  const std::size_t boundary_at = svg.find("<g class=\"edges boundary\" fill=\"none\" stroke=\"rgb(0,64,255)\" "
                                           "stroke-width=\"2\" stroke-linejoin=\"round\" stroke-linecap=\"round\">\n"
                                           "<path d=\"M1 2L3 4\"/>\n</g>\n");
  const std::size_t silhouette_at = svg.find("<g class=\"edges silhouette\" fill=\"none\" stroke=\"rgb(0,0,0)\" "
                                             "stroke-width=\"1.5\" stroke-linejoin=\"round\" "
                                             "stroke-linecap=\"round\">\n<path d=\"M5 6L7 8\"/>\n</g>\n");
  ASSERT_NE(boundary_at, std::string::npos) << svg;
  ASSERT_NE(silhouette_at, std::string::npos) << svg;
  EXPECT_GT(boundary_at, svg.rfind("fill=\"rgb("));
  EXPECT_GT(silhouette_at, boundary_at);
  EXPECT_EQ(svg.find("intersection"), std::string::npos);  // culled: no group, no rule
  // One style rule per kind drawn, the same stroke as the attributes.
  EXPECT_NE(svg.find("<style>\n.edges.boundary{stroke:rgb(0,64,255);stroke-width:2;}\n"
                     ".edges.silhouette{stroke:rgb(0,0,0);stroke-width:1.5;}\n</style>\n"),
            std::string::npos) << svg;
  style.edge_kinds = {};
  EXPECT_EQ(svg_of(m, style).find("M5 6L7 8"), std::string::npos);
  EXPECT_EQ(svg_of(m, style).find("<style>"), std::string::npos);
  style.edge_kinds[std::size_t(EdgeKind::boundary)] = true;  // the one kind asked
  EXPECT_EQ(svg_of(m, style).find("M5 6L7 8"), std::string::npos);
  EXPECT_NE(svg_of(m, style).find("M1 2L3 4"), std::string::npos);

  style.edge_kinds.fill(true);
  const std::string content = pdf_content(pdf_of(m, style));
  const std::size_t pdf_edges = content.find("2000 w\n");
  ASSERT_NE(pdf_edges, std::string::npos);
  EXPECT_GT(pdf_edges, content.rfind("f\n"));
  EXPECT_NE(content.find("/OC /L1 BDC\n2000 w\n0 0.25 1 RG\n[ ] 0 d\n1000 2000 m\n3000 4000 l\nS\nEMC\n",
                         content.rfind("f\n")), std::string::npos) << content;
  // Every kind has its own colour.
  for (int a = 0; a <= static_cast<int>(EdgeKind::screen); ++a)
    for (int b = 0; b < a; ++b)
      EXPECT_NE(default_edge_stroke(EdgeKind(a)).color, default_edge_stroke(EdgeKind(b)).color);
}

// Fills are clamped and sRGB-encoded by default (0.5 -> 188, 0.25 -> 137,
// 0.75 -> 225 of 255), linear on request.
TEST(VectorWriters, ColoursAreEncodedAndClamped) {
  const MapData m = tiny_map();
  VectorStyle style;
  style.fill = {{0.5, -1, 2}, {0.25, 0.75, 1}};
  const std::string srgb = svg_of(m, style);
  EXPECT_NE(srgb.find("fill=\"rgb(188,0,255)\""), std::string::npos) << srgb;
  EXPECT_NE(srgb.find("fill=\"rgb(137,225,255)\""), std::string::npos);
  EXPECT_NE(pdf_content(pdf_of(m, style)).find("0.73536 0 1 rg\n"), std::string::npos)
      << pdf_content(pdf_of(m, style));
  style.encoding = ColorEncoding::linear;
  const std::string svg = svg_of(m, style);
  EXPECT_NE(svg.find("fill=\"rgb(128,0,255)\""), std::string::npos);  // no gamma
  EXPECT_NE(svg.find("fill=\"rgb(64,191,255)\""), std::string::npos);
  const std::string content = pdf_content(pdf_of(m, style));
  EXPECT_NE(content.find("0.5 0 1 rg\n"), std::string::npos);
  EXPECT_NE(content.find("0.25 0.75 1 rg\n"), std::string::npos);
  EXPECT_NE(content.find("0.5 0 1 RG\n"), std::string::npos);
}

TEST(VectorWriters, SameInputSameBytes) {
  MapData m = tiny_map();
  m.edges = std::vector<MapEdge>{{{1, 2}, {3, 4}, 0, -1, EdgeKind::shadow}};
  VectorStyle style;
  style.edge_kinds.fill(true);
  style.window = glm::dvec4(1.5, 2.25, 40.125, 33);
  const std::string svg = svg_of(m, style), pdf = pdf_of(m, style);
  EXPECT_EQ(svg_of(m, style), svg);
  EXPECT_EQ(pdf_of(m, style), pdf);
  EXPECT_EQ(svg_of(tiny_map()), svg_of(tiny_map()));
  EXPECT_EQ(pdf_of(tiny_map()), pdf_of(tiny_map()));
}


// ---- Edges chained, styled; structured SVG; PDF layers ----

using Segment = std::array<glm::dvec2, 2>;

std::size_t segment_count(const std::vector<EdgeChain>& chains) {
  std::size_t n = 0;
  for (const EdgeChain& c : chains) n += c.points.size() - (c.closed ? 0 : 1);
  return n;
}

TEST(EdgeChains, RunThroughPointsOfTwoAndStopAtOthers) {
  // A square given in no order and both directions: one closed chain.
  const std::vector<Segment> square = {
      {{{1, 0}, {1, 1}}}, {{{0, 0}, {1, 0}}}, {{{0, 1}, {0, 0}}}, {{{0, 1}, {1, 1}}}};
  const auto loop = edge_chains(square);
  ASSERT_EQ(loop.size(), 1u);
  EXPECT_TRUE(loop[0].closed);
  EXPECT_EQ(loop[0].points.size(), 4u);
  EXPECT_EQ(segment_count(loop), 4u);

  // A line of three with a branch at (2, 0): three chains, each ending there.
  const std::vector<Segment> branch = {{{{0, 0}, {1, 0}}}, {{{2, 0}, {1, 0}}}, {{{2, 0}, {3, 0}}}, {{{2, 0}, {2, 1}}}};
  const auto parts = edge_chains(branch);
  ASSERT_EQ(parts.size(), 3u);
  EXPECT_EQ(parts[0].points, (std::vector<glm::dvec2>{{0, 0}, {1, 0}, {2, 0}}));
  EXPECT_FALSE(parts[0].closed);
  EXPECT_EQ(segment_count(parts), 4u);
  for (const EdgeChain& c : parts) EXPECT_TRUE(c.points.front() == glm::dvec2(2, 0) || c.points.back() == glm::dvec2(2, 0));

  // Exact equality: -0 is 0, the next double is another point; no zero-length segment.
  const double next = std::nextafter(1.0, 2.0);
  const auto exact = edge_chains({{{{-0.0, 0}, {1, 0}}}, {{{0, 0}, {0, 1}}}, {{{1, 0}, {1, 0}}}, {{{next, 0}, {2, 0}}}});
  ASSERT_EQ(exact.size(), 2u);
  EXPECT_EQ(exact[0].points.size(), 3u);  // (1, 0), (0, 0), (0, 1)
  EXPECT_EQ(exact[1].points, (std::vector<glm::dvec2>{{next, 0}, {2, 0}}));

  // Two segments between the same two points: a loop of two.
  const auto pair = edge_chains({{{{0, 0}, {1, 1}}}, {{{1, 1}, {0, 0}}}});
  ASSERT_EQ(pair.size(), 1u);
  EXPECT_TRUE(pair[0].closed);
  EXPECT_EQ(pair[0].points.size(), 2u);
  EXPECT_TRUE(edge_chains({}).empty());
}

// The same chains whatever order the segments come in, up to where they start.
TEST(EdgeChains, CoverEverySegmentOnceInAnyOrder) {
  std::vector<Segment> star;  // 12 rays from the centre, each of 3 segments, plus a ring through their ends
  const glm::dvec2 c(10, 10);
  for (int k = 0; k < 12; ++k) {
    const glm::dvec2 d(std::cos(k * M_PI / 6), std::sin(k * M_PI / 6));
    for (int i = 0; i < 3; ++i) star.push_back({c + double(i) * d, c + double(i + 1) * d});
    const glm::dvec2 e(std::cos((k + 1) * M_PI / 6), std::sin((k + 1) * M_PI / 6));
    star.push_back({c + 3.0 * d, c + 3.0 * e});
  }
  for (int shuffle = 0; shuffle < 3; ++shuffle) {
    if (shuffle) std::rotate(star.begin(), star.begin() + 7 * shuffle, star.end());
    const auto chains = edge_chains(star);
    // The centre and the ring's 12 points (degree 3) end every chain: 12
    // rays and 12 arcs.
    EXPECT_EQ(chains.size(), 24u);
    EXPECT_EQ(segment_count(chains), star.size());
    std::size_t rays = 0;
    for (const EdgeChain& ch : chains) rays += ch.points.size() == 4;
    EXPECT_EQ(rays, 12u);
  }
}

TEST(VectorWriters, CompactPathText) {
  std::vector<PathElement> path(2);
  path[0].face = 12, path[0].object = "mirror", path[0].lit = std::vector<double>{1, 0};
  path[1].face = 40, path[1].event = PathEvent::reflect, path[1].lit = std::vector<double>{0.25, 1};
  path[1].truncated = true;
  path[0].transmitted.resize(1);
  path[0].transmitted[0].face = 5, path[0].transmitted[0].event = PathEvent::refract;
  EXPECT_EQ(compact_path(path), "e12:1,0(t5) r40:0.25,1!");
  EXPECT_EQ(compact_path({}), "");
}

// A chain of one kind drawn as one path: the map's six crease edges round a
// hexagon (one closed path), two silhouettes meeting end to end (one open
// path), three boundaries meeting at a point (three paths).
MapData edge_map() {
  MapData m = map_of(64, 64, {region({rect(0, 0, 64, 64)})});
  std::vector<MapEdge> edges;
  const glm::dvec2 c(32, 32);
  std::vector<glm::dvec2> corners;
  for (int k = 0; k < 6; ++k) corners.push_back(c + 20.0 * glm::dvec2(std::cos(k * M_PI / 3), std::sin(k * M_PI / 3)));
  for (std::size_t k = 0; k < 6; ++k) {
    const glm::dvec2 a = corners[k], b = corners[(k + 1) % 6];
    edges.push_back({k % 2 ? b : a, k % 2 ? a : b, 0, 0, EdgeKind::crease});
  }
  edges.push_back({{1, 1}, {5, 1}, 0, 0, EdgeKind::silhouette});
  edges.push_back({{9, 3}, {5, 1}, 0, 0, EdgeKind::silhouette});
  for (const glm::dvec2 end : {glm::dvec2(50, 60), glm::dvec2(60, 60), glm::dvec2(55, 50)})
    edges.push_back({{55, 57}, end, 0, 0, EdgeKind::boundary});
  m.edges = edges;
  return m;
}

// The paths inside `<g class="edges KIND" ...>`.
std::vector<std::string> kind_paths(const std::string& svg, const std::string& kind) {
  std::vector<std::string> ds;
  const std::size_t at = svg.find("<g class=\"edges " + kind + "\"");
  if (at == std::string::npos) return ds;
  const std::size_t end = svg.find("</g>", at);
  const std::regex d("<path d=\"([^\"]*)\"/>");
  for (std::sregex_iterator it(svg.begin() + long(at), svg.begin() + long(end), d), stop; it != stop; ++it)
    ds.push_back((*it)[1]);
  return ds;
}

TEST(VectorWriters, EdgesChainedOnePathPerChainWithTheirStyle) {
  const MapData m = edge_map();
  VectorStyle style;
  style.edge_kinds = default_edge_kinds();
  style.edge_strokes[std::size_t(EdgeKind::crease)] = {{1, 0, 0}, 2.5, 4, 1.5};
  const std::string svg = svg_of(m, style);
  const auto creases = kind_paths(svg, "crease");
  ASSERT_EQ(creases.size(), 1u);
  EXPECT_EQ(std::count(creases[0].begin(), creases[0].end(), 'L'), 5);
  EXPECT_EQ(creases[0].back(), 'Z');
  EXPECT_EQ(kind_paths(svg, "silhouette"), (std::vector<std::string>{"M1 1L5 1L9 3"}));
  EXPECT_EQ(kind_paths(svg, "boundary").size(), 3u);
  EXPECT_NE(svg.find("<g class=\"edges crease\" fill=\"none\" stroke=\"rgb(255,0,0)\" stroke-width=\"2.5\" "
                     "stroke-dasharray=\"4 1.5\""),
            std::string::npos);
  EXPECT_NE(svg.find(".edges.crease{stroke:rgb(255,0,0);stroke-width:2.5;stroke-dasharray:4 1.5;}"), std::string::npos);
  EXPECT_EQ(svg.find("stroke-dasharray", svg.find("edges boundary")), std::string::npos);  // solid

  // PDF: one stroke per chain, the dash in 1/1000 px; the hexagon closed.
  const std::string content = pdf_content(pdf_of(m, style));
  const std::size_t crease_at = content.find("2500 w\n1 0 0 RG\n[ 4000 1500 ] 0 d\n");
  ASSERT_NE(crease_at, std::string::npos) << content;
  const auto paths = pdf_paths(content, 64);
  std::size_t strokes = 0;
  for (const PdfPath& p : paths) strokes += p.paint == 'S';
  EXPECT_EQ(strokes, 1u + 1 + 1 + 3);  // the region's underlay, the hexagon, the silhouette, three boundaries
  EXPECT_NE(content.find("h\nS\n", crease_at), std::string::npos);
  EXPECT_NE(content.find("[ ] 0 d\n"), std::string::npos);  // the others solid
}

MapData object_map() {
  // Five regions: the background, two of "box", one of an odd name, one of "stage".
  MapData m = map_of(40, 10, {region({rect(0, 0, 8, 10)}), region({rect(8, 0, 16, 10)}), region({rect(16, 0, 24, 10)}),
                              region({rect(24, 0, 32, 10)}), region({rect(32, 0, 40, 10)})});
  const auto seen = [](int face, const std::string& object) {
    PathElement e;
    e.face = face;
    e.object = object;
    e.lit = std::vector<double>{1};
    return std::vector<PathElement>{e};
  };
  m.regions[1].path = seen(3, "box");
  m.regions[2].path = seen(9, "2 <odd> & \"name\"\x01");
  m.regions[3].path = seen(4, "box");
  m.regions[4].path = seen(11, "stage");
  return m;
}

TEST(VectorWriters, SvgGroupsRegionsByObjectWithValidUniqueIds) {
  VectorStyle style;
  style.reserved_ids = {"stage"};
  const std::string svg = svg_of(object_map(), style);
  // Groups: ids valid XML names, unique, none reserved; classes.
  const std::regex group("<g id=\"([^\"]*)\" class=\"([a-z]*)\"");
  std::vector<std::string> ids, classes;
  for (std::sregex_iterator it(svg.begin(), svg.end(), group), end; it != end; ++it) {
    ids.push_back((*it)[1]);
    classes.push_back((*it)[2]);
  }
  EXPECT_EQ(ids, (std::vector<std::string>{"background-underlay", "box-underlay", "_2_20_3Codd_3E_20_26_20_22name_22_01-underlay",
                                           "stage-2-underlay", "background", "box", "_2_20_3Codd_3E_20_26_20_22name_22_01",
                                           "stage-2"}));
  EXPECT_EQ(classes, (std::vector<std::string>{"underlay", "underlay", "underlay", "underlay", "background", "object",
                                               "object", "object"}));
  const std::regex xml_name("[A-Za-z_][A-Za-z0-9_.-]*");
  std::set<std::string> unique;
  for (const std::string& id : ids) {
    EXPECT_TRUE(std::regex_match(id, xml_name)) << id;
    EXPECT_TRUE(unique.insert(id).second) << id;
  }
  // The box group holds both its regions, in map order, with their data.
  const std::size_t box = svg.find("<g id=\"box\"");
  EXPECT_NE(svg.find("<path fill=\"rgb(188,188,188)\" data-face=\"3\" data-object=\"box\" data-path=\"e3:1\" d=\"M8 0L16 0L16 10L8 10Z\"/>\n"
                     "<path fill=\"rgb(188,188,188)\" data-face=\"4\" data-object=\"box\" data-path=\"e4:1\" d=\"M24 0",
                     box),
            std::string::npos) << svg;
  // Attribute values escaped; a control character (no XML for it) as U+FFFD.
  EXPECT_NE(svg.find("data-object=\"2 &lt;odd&gt; &amp; &quot;name&quot;\xEF\xBF\xBD\""), std::string::npos);
  // The background's regions carry none of them.
  EXPECT_NE(svg.find("<g id=\"background\" class=\"background\" stroke=\"none\" fill-rule=\"nonzero\">\n"
                     "<path fill=\"rgb(188,188,188)\" d=\"M0 0"),
            std::string::npos);
  style.data_path = false;
  const std::string lean = svg_of(object_map(), style);
  EXPECT_EQ(lean.find("data-path"), std::string::npos);
  EXPECT_NE(lean.find("data-face=\"9\""), std::string::npos);
}

TEST(VectorWriters, SvgIsWellFormedAndDrawsTheSameWithItsStructure) {
  REQUIRE_TOOLS();
  const std::string dir = test::scratch_dir();
  MapData m = object_map();
  m.edges = std::vector<MapEdge>{{{8, 0}, {8, 10}, 0, 1, EdgeKind::silhouette}};
  VectorStyle style;
  style.edge_kinds = default_edge_kinds();
  const Image img = rasterise_svg(svg_of(m, style), dir);  // rsvg-convert refuses malformed XML
  ASSERT_EQ(img.width, 40);
  EXPECT_EQ(img.max_channel(4, 5), 188);   // a fill
  EXPECT_EQ(img.max_channel(12, 5), 188);
  EXPECT_LT(img.max_channel(8, 5), 100);   // the silhouette, styled by its <style> rule as by its attributes
  fs::remove_all(dir);
}

TEST(VectorWriters, PdfHasOneLayerPerObjectAndEdgeKind) {
  REQUIRE_TOOLS();
  MapData m = object_map();
  m.edges = std::vector<MapEdge>{{{8, 0}, {8, 10}, 0, 1, EdgeKind::silhouette}, {{16, 0}, {16, 10}, 1, 2, EdgeKind::crease}};
  VectorStyle style;
  style.edge_kinds = default_edge_kinds();
  const std::string pdf = pdf_of(m, style);
  EXPECT_EQ(pdf.rfind("%PDF-1.5\n", 0), 0u);
  // Four objects and two kinds; names in UTF-16BE.
  for (int n = 5; n <= 10; ++n) EXPECT_NE(pdf.find(std::to_string(n) + " 0 obj\n<< /Type /OCG /Name <FEFF"), std::string::npos) << n;
  EXPECT_EQ(pdf.find("11 0 obj"), std::string::npos);
  EXPECT_NE(pdf.find("<FEFF0062006F0078>"), std::string::npos);  // "box"
  EXPECT_NE(pdf.find("/Order [[(Objects) 5 0 R 6 0 R 7 0 R 8 0 R] [(Edges) 9 0 R 10 0 R]]"), std::string::npos);
  EXPECT_NE(pdf.find("/Properties << /L0 5 0 R /L1 6 0 R /L2 7 0 R /L3 8 0 R /L4 9 0 R /L5 10 0 R >>"), std::string::npos);
  const std::string content = pdf_content(pdf);
  // Each object's layer holds its underlay and its fills; each kind's its strokes.
  EXPECT_EQ(count_of(content, "/OC /L1 BDC\n"), 2u);
  EXPECT_EQ(count_of(content, "/OC /L4 BDC\n"), 1u);
  EXPECT_EQ(count_of(content, " BDC\n"), count_of(content, "EMC\n"));

  // poppler honours them: with every layer off, only the paper shows.
  const std::string dir = test::scratch_dir();
  const Image on = rasterise_pdf(pdf, dir);
  std::string off = pdf;
  const std::size_t base = off.find("/BaseState /ON ");
  ASSERT_NE(base, std::string::npos);
  off.replace(base, 15, "/BaseState /OFF");  // same length: the offsets hold
  const Image hidden = rasterise_pdf(off, dir);
  ASSERT_EQ(on.width, 40);
  ASSERT_EQ(hidden.width, 40);
  EXPECT_EQ(on.max_channel(12, 5), 188);
  EXPECT_LT(on.max_channel(8, 5), 100);
  for (int x = 0; x < 40; ++x) EXPECT_EQ(hidden.max_channel(x, 5), 255) << x;
  fs::remove_all(dir);
}
}  // namespace
}  // namespace faisceau
