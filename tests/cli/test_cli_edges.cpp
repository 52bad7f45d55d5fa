// Edges an illustrator can use, on the command line: --edges and
// --edge-kinds choose the kinds, each kind's edges chained into one path per
// polyline (counted on a cube, a folded strip and the polyhedra), styled by
// --edge-style; --crease-angle on `map` and `render` (recorded in the map);
// the structured SVG and the PDF's layers from real scenes; bad options
// exit 2 naming the option, with no output left behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <regex>
#include <string>

#include <nlohmann/json.hpp>

#include "support/test_support.h"

namespace faisceau {
namespace {

using test::run_faisceau;
namespace fs = std::filesystem;
using json = nlohmann::json;

// The ch-C-cube mesh seen from (3, 2.5, 4): three faces, six silhouette
// edges round them, three creases meeting at the nearest corner.
std::string cube_scene(const std::string& dir) {
  test::write_file(dir + "/cube.json",
                   R"({"camera": {"eye": [3, 2.5, 4], "look_at": [0, 0, 0], "fov_y_deg": 40, "width": 96, "height": 72},
                       "materials": {"m": {"color": [1, 1, 1]}},
                       "objects": [{"name": "cube", "material": "m", "backfaces": "culled", "mesh": ")" +
                       test::data_path("meshes/ch-C-cube.obj") + R"("}]})");
  return dir + "/cube.json";
}

// Paths per edge kind group of an SVG written by render or zoom.
std::map<std::string, int> paths_per_kind(const std::string& svg) {
  std::map<std::string, int> count;
  const std::regex group("<g class=\"edges ([a-z]+)\"[^>]*>\n((<path d=\"[^\"]*\"/>\n)*)</g>");
  for (std::sregex_iterator it(svg.begin(), svg.end(), group), end; it != end; ++it) {
    const std::string body = (*it)[2];
    int n = 0;
    for (std::size_t at = body.find("<path"); at != std::string::npos; at = body.find("<path", at + 1)) ++n;
    count[(*it)[1]] = n;
  }
  return count;
}

std::string render_svg(const std::string& scene, const std::string& options, const std::string& dir) {
  const auto r = run_faisceau("render " + scene + " --shading flat " + options + " -o " + dir + "/out.svg");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  return test::read_file(dir + "/out.svg");
}

TEST(CliEdges, CubeOnePathPerChain) {
  const std::string dir = test::scratch_dir();
  const std::string scene = cube_scene(dir);
  // --edges: silhouettes (one closed hexagon) and creases (three, meeting at
  // the corner, where three end); the cube has no boundary.
  EXPECT_EQ(paths_per_kind(render_svg(scene, "--edges", dir)),
            (std::map<std::string, int>{{"crease", 3}, {"silhouette", 1}}));
  const std::string all = render_svg(scene, "--edge-kinds all", dir);
  EXPECT_EQ(paths_per_kind(all), (std::map<std::string, int>{{"crease", 3}, {"screen", 1}, {"silhouette", 1}}));
  const std::regex hexagon("<g class=\"edges silhouette\"[^>]*>\n<path d=\"M[^LZ]*(L[^LZ]*){5}Z\"/>");
  EXPECT_TRUE(std::regex_search(all, hexagon)) << all;
  EXPECT_EQ(paths_per_kind(render_svg(scene, "--edge-kinds crease", dir)), (std::map<std::string, int>{{"crease", 3}}));
  // The cube's regions in one group, each with its face.
  EXPECT_NE(all.find("<g id=\"cube\" class=\"object\""), std::string::npos);
  const std::regex region("<path fill=\"[^\"]*\" data-face=\"[0-9]+\" data-object=\"cube\" data-path=\"e[0-9]+\" d=");
  EXPECT_EQ(std::distance(std::sregex_iterator(all.begin(), all.end(), region), std::sregex_iterator()), 3);
  // No edges, no edge groups.
  EXPECT_TRUE(paths_per_kind(render_svg(scene, "", dir)).empty());
  fs::remove_all(dir);
}

TEST(CliEdges, CreaseAngleOnAFoldedStrip) {
  const std::string dir = test::scratch_dir();
  test::write_file(dir + "/strip.json", test::folded_strip());
  // Its five shared edges (10 degrees) are no edges by default, creases at --crease-angle 5.
  for (const auto& [option, creases] : {std::pair<std::string, int>{"", 0}, {"--crease-angle 5", 5}, {"--crease-angle=15", 0}}) {
    const auto r = run_faisceau("map " + dir + "/strip.json " + option + " -o " + dir + "/m.json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json m = json::parse(test::read_file(dir + "/m.json"));
    int counted = 0;
    for (const auto& e : m["edges"]) counted += e["kind"] == "crease";
    EXPECT_EQ(counted, creases) << option;
    EXPECT_EQ(m["stats"]["smooth_edges"], 5 - creases) << option;
    EXPECT_EQ(m["crease_angle"], option.empty() ? 30.0 : creases ? 5.0 : 15.0) << option;
    EXPECT_EQ(run_faisceau("check " + dir + "/m.json").exit_code, 0) << option;
    // The outline: 14 boundary edges, one closed chain.
    const auto svg = render_svg(dir + "/strip.json", "--edges " + option, dir);
    EXPECT_EQ(paths_per_kind(svg), creases ? (std::map<std::string, int>{{"boundary", 1}, {"crease", 5}})
                                           : (std::map<std::string, int>{{"boundary", 1}}))
        << option;
    // zoom draws what the map has.
    ASSERT_EQ(run_faisceau("zoom " + dir + "/m.json --window 0,0,160,120 --edge-kinds crease,boundary -o " + dir + "/z.svg").exit_code, 0);
    EXPECT_EQ(paths_per_kind(test::read_file(dir + "/z.svg")), paths_per_kind(svg)) << option;
  }
  fs::remove_all(dir);
}

// data/scenes/polyhedra.json at 512 x 320, counted on its picture. The
// cube, the antiprism and the prism stand on the floor: each one's foot is
// an intersection edge (3), where their silhouettes end. A silhouette chain
// also ends where another outline passes behind it (a T: three silhouette
// edges meet). The antiprism, in front of the cube, has its outline cut
// where the cube's passes behind (2 chains) and leaves one piece of the
// cube's, from its foot (1); the dodecahedron's outline is whole (1); the
// djmeD, in front of the truncated icosahedron and of the prism, leaves one
// piece of each (2) and is cut at the three T's (3). The floor's outline (a
// lone polygon) is boundary: its two sides running off the screen, each
// with the far edge up to the first object, and the three pieces of the far
// edge seen between the objects.
TEST(CliEdges, PolyhedraChainsCheckedByHand) {
  const std::string dir = test::scratch_dir();
  const std::string svg = render_svg(test::data_path("scenes/polyhedra.json"), "--edges --size 512x320", dir);
  const auto count = paths_per_kind(svg);
  EXPECT_EQ(count.at("silhouette"), 2 + 1 + 1 + 2 + 3);
  EXPECT_EQ(count.at("boundary"), 2 + 3);
  EXPECT_EQ(paths_per_kind(render_svg(test::data_path("scenes/polyhedra.json"),
                                      "--edge-kinds intersection,screen --size 512x320", dir)),
            (std::map<std::string, int>{{"intersection", 3}, {"screen", 1}}));
  std::size_t objects = 0;
  for (std::size_t at = svg.find("class=\"object\""); at != std::string::npos; at = svg.find("class=\"object\"", at + 1)) ++objects;
  EXPECT_EQ(objects, 7u);  // the floor and the six polyhedra
  const auto pdf = run_faisceau("render " + test::data_path("scenes/polyhedra.json") +
                                " --shading flat --edges --size 512x320 -o " + dir + "/p.pdf");
  ASSERT_EQ(pdf.exit_code, 0) << pdf.err;
  const std::string file = test::read_file(dir + "/p.pdf");
  std::size_t layers = 0;
  for (std::size_t at = file.find("/Type /OCG"); at != std::string::npos; at = file.find("/Type /OCG", at + 1)) ++layers;
  EXPECT_EQ(layers, 7u + 1 + 3);  // objects, the background, three kinds
  fs::remove_all(dir);
}

TEST(CliEdges, EdgeStyleAppliesInOrder) {
  const std::string dir = test::scratch_dir();
  const std::string svg = render_svg(cube_scene(dir),
                                     "--edges --edge-style all:width=0.5 --edge-style crease:color=#FF8000,dash=6/2 "
                                     "--edge-style=silhouette:width=3,dash=1/1 --edge-style silhouette:dash=none",
                                     dir);
  EXPECT_NE(svg.find(".edges.crease{stroke:rgb(255,128,0);stroke-width:0.5;stroke-dasharray:6 2;}"), std::string::npos) << svg;
  EXPECT_NE(svg.find(".edges.silhouette{stroke:rgb(0,0,0);stroke-width:3;}"), std::string::npos) << svg;
  EXPECT_EQ(svg.find("data-path=\"e"), svg.find("data-path=\""));
  EXPECT_EQ(render_svg(cube_scene(dir), "--no-data-path", dir).find("data-path"), std::string::npos);
  fs::remove_all(dir);
}

TEST(CliEdges, ZoomOfAMapWithoutEdgesWarns) {
  const std::string dir = test::scratch_dir();
  ASSERT_EQ(run_faisceau("map " + cube_scene(dir) + " -o " + dir + "/m.json").exit_code, 0);
  json m = json::parse(test::read_file(dir + "/m.json"));
  m.erase("edges");
  test::write_file(dir + "/bare.json", m.dump());
  const auto r = run_faisceau("zoom " + dir + "/bare.json --window 0,0,96,72 --edges -o " + dir + "/z.svg");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "faisceau: warning: --edges: the map has no edges\n");
  EXPECT_TRUE(paths_per_kind(test::read_file(dir + "/z.svg")).empty());
  fs::remove_all(dir);
}

void expect_usage_error(const std::string& args, const std::string& where, const std::string& what,
                        const std::string& output) {
  const auto r = run_faisceau(args);
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
  const auto lines = test::lines_of(r.err);
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_EQ(lines[0].rfind("faisceau: error: " + where + ": ", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find(what), std::string::npos) << lines[0];
  EXPECT_FALSE(fs::exists(output)) << args;
}

TEST(CliEdges, BadOptionsExit2WithNoOutput) {
  const std::string dir = test::scratch_dir();
  const std::string scene = cube_scene(dir), out = dir + "/o.svg";
  const std::string render = "render " + scene + " -o " + out + " ";
  expect_usage_error(render + "--edge-kinds silhouete,crease", "--edge-kinds",
                     "unknown edge kind 'silhouete' (did you mean \"silhouette\"?) (kinds: silhouette, crease, "
                     "boundary, intersection, shadow, reflection, refraction, screen, or all)",
                     out);
  expect_usage_error(render + "--edge-kinds ,", "--edge-kinds", "unknown edge kind ''", out);
  expect_usage_error(render + "--edge-style crease", "--edge-style", "expected KIND:width=W", out);
  expect_usage_error(render + "--edge-style folds:width=1", "--edge-style", "unknown edge kind 'folds'", out);
  expect_usage_error(render + "--edge-style crease:widht=1", "--edge-style", "(did you mean \"width\"?)", out);
  expect_usage_error(render + "--edge-style crease:width=-1", "--edge-style", "width: expected a non-negative number", out);
  expect_usage_error(render + "--edge-style crease:color=red", "--edge-style", "color: expected #rrggbb", out);
  expect_usage_error(render + "--edge-style crease:dash=3", "--edge-style", "dash: expected A/B or none", out);
  expect_usage_error(render + "--edge-style crease:dash=0/2", "--edge-style", "dash: expected a positive number", out);
  expect_usage_error(render + "--crease-angle 181", "--crease-angle", "expected degrees from 0 to 180, got '181'", out);
  expect_usage_error(render + "--crease-angle nan", "--crease-angle", "expected degrees from 0 to 180", out);
  expect_usage_error(render + "--crease-angle x", "--crease-angle", "expected a number", out);
  expect_usage_error("map " + scene + " --crease-angle -1 -o " + dir + "/m.json", "--crease-angle", "from 0 to 180",
                     dir + "/m.json");
  const std::string png = dir + "/o.png";
  expect_usage_error("render " + scene + " --edge-kinds all -o " + png, "--edge-kinds", "applies to .svg and .pdf", png);
  expect_usage_error("render " + scene + " --edge-style crease:width=2 -o " + png, "--edge-style", "applies to .svg and .pdf", png);
  expect_usage_error("render " + scene + " --no-data-path -o " + dir + "/o.pdf", "--no-data-path", "applies to .svg",
                     dir + "/o.pdf");
  // zoom takes no crease angle: the map's edges are decided.
  expect_usage_error("zoom m.json --window 0,0,1,1 --crease-angle 5 -o " + out, "--crease-angle", "unknown option", out);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace faisceau
