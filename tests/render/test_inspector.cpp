// The inspector page (render/inspector.h) and `faisceau inspect`: the
// embedded region table, escaping of names and title, one data-region per
// region, a self-contained page, and the CLI's exit codes. Its behaviour in
// a browser is tests/render/inspector_smoke.py's job.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "gmap/map_file.h"
#include "render/inspector.h"
#include "render/vector_picture.h"
#include "support/test_support.h"

namespace faisceau {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

const std::string kOddName = "</script><!--<b title=\"x\">&amp;'\n";

PathElement element(int face, std::string object, PathEvent event) {
  PathElement e;
  e.face = face;
  e.object = std::move(object);
  e.event = event;
  return e;
}

// 8 x 4: the background (x in [0, 4]) with a 1 x 1 hole, a triangle filling
// the hole, and the right half, seen through a mirror that also transmits.
MapData sample_map() {
  MapData m;
  m.width = 8, m.height = 4;
  m.lights = 2;
  Region background;
  background.id = 0;
  background.color = {0.1, 0.2, 0.3};
  background.rings = {{{0, 0}, {4, 0}, {4, 4}, {0, 4}}, {{1, 1}, {1, 2}, {2, 2}, {2, 1}}};
  Region hole;
  hole.id = 1;
  hole.color = {1, 0, 0};
  hole.rings = {{{1, 1}, {2, 1}, {2, 2}, {1, 2}}};
  hole.path = {element(12, kOddName, PathEvent::eye)};
  Region right;
  right.id = 7;
  right.color = {0.5, 0.5, 0.5};
  right.rings = {{{4, 0}, {8, 0}, {8, 4}, {4, 4}}};
  right.path = {element(40, "mirror", PathEvent::eye), element(3, "floor", PathEvent::reflect)};
  right.path[0].lit = std::vector<double>{1, 0};
  right.path[1].lit = std::vector<double>{0, 0.25};
  right.path[1].truncated = true;
  right.path[0].transmitted = {element(5, "wall", PathEvent::refract)};
  m.regions = {background, hole, right};
  return m;
}

std::string page_of(const MapData& m, const InspectorOptions& options = {}) {
  std::ostringstream out;
  write_inspector(m, options, out);
  return out.str();
}

// The embedded region table, parsed.
json table_of(const std::string& page) {
  const std::string open = "<script type=\"application/json\" id=\"regions\">";
  const auto begin = page.find(open);
  EXPECT_NE(begin, std::string::npos);
  const auto end = page.find("</script>", begin);
  EXPECT_NE(end, std::string::npos);
  return json::parse(page.substr(begin + open.size(), end - begin - open.size()));
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(Inspector, PageHoldsTheRegionTable) {
  const json table = table_of(page_of(sample_map()));
  ASSERT_TRUE(table.is_array());
  ASSERT_EQ(table.size(), 3u);

  EXPECT_EQ(table[0]["id"], 0);
  EXPECT_EQ(table[0]["path"], json::array());
  EXPECT_EQ(table[0]["color"], json({0.1, 0.2, 0.3}));  // round-trips the doubles
  EXPECT_EQ(table[0]["area"], 15.0);                    // 16 minus the hole

  EXPECT_EQ(table[1]["id"], 1);
  EXPECT_EQ(table[1]["area"], 1.0);
  EXPECT_EQ(table[1]["path"], json::parse(R"([{"face": 12, "object": )" + json(kOddName).dump() +
                                           R"(, "event": "eye"}])"));  // no lit: not computed

  EXPECT_EQ(table[2]["id"], 7);
  EXPECT_EQ(table[2]["area"], 16.0);
  EXPECT_EQ(table[2]["path"], json::parse(R"([
      {"face": 40, "object": "mirror", "event": "eye", "lit": [1, 0],
       "transmitted": [{"face": 5, "object": "wall", "event": "refract"}]},
      {"face": 3, "object": "floor", "event": "reflect", "lit": [0, 0.25], "truncated": true}])"));
}

TEST(Inspector, NamesAndTitleAreEscaped) {
  InspectorOptions options;
  options.title = "<h1>&\"map\"</h1>";
  MapData m = sample_map();
  m.regions[2].path[1].object = "bad \xff utf-8";
  const std::string page = page_of(m, options);
  // The name's "</script>" and "<!--" cannot end or disturb the script element...
  EXPECT_EQ(count(page, "</script>"), 2u);
  EXPECT_EQ(page.find("<!--"), std::string::npos);
  EXPECT_EQ(page.find("<b title"), std::string::npos);
  // ...and the table still gives the name back exactly.
  const json table = table_of(page);
  EXPECT_EQ(table[1]["path"][0]["object"], kOddName);
  EXPECT_EQ(table[2]["path"][1]["object"], "bad \xEF\xBF\xBD utf-8");  // U+FFFD
  // The title, as text in <title> and <h1>.
  const std::string escaped = "&lt;h1&gt;&amp;&quot;map&quot;&lt;/h1&gt;";
  EXPECT_EQ(count(page, escaped), 2u);
  EXPECT_NE(page.find("<title>" + escaped), std::string::npos);
  EXPECT_NE(page.find("<h1>" + escaped + "</h1>"), std::string::npos);
  EXPECT_EQ(page.find("<h1><h1>"), std::string::npos);
  EXPECT_EQ(page.find("&\"map\""), std::string::npos);
}

TEST(Inspector, OneDataRegionPerRegionOnItsFill) {
  InspectorOptions options;
  options.fill = {{1, 1, 1}, {0, 0, 1}, {0, 1, 0}};
  const std::string page = page_of(sample_map(), options);
  const std::regex tagged("<path fill=\"([^\"]*)\" data-region=\"([0-9]+)\"[^>]* d=\"");
  std::vector<std::string> seen;
  for (std::sregex_iterator it(page.begin(), page.end(), tagged), end; it != end; ++it)
    seen.push_back((*it)[2].str() + " " + (*it)[1].str());
  EXPECT_EQ(seen, (std::vector<std::string>{"0 rgb(255,255,255)", "1 rgb(0,0,255)", "2 rgb(0,255,0)"}));
  EXPECT_EQ(count(page, "data-region=\""), 3u);  // none on the underlay strokes
  // One SVG for the map, inline (no XML declaration), plus the outline's overlay.
  EXPECT_EQ(page.find("<?xml"), std::string::npos);
  EXPECT_EQ(count(page, "<svg "), 2u);
  EXPECT_THROW(page_of(sample_map(), InspectorOptions{{{1, 1, 1}}, false, ""}), std::invalid_argument);
}

TEST(Inspector, EdgesOnlyWhenAsked) {
  MapData m = sample_map();
  m.edges = std::vector<MapEdge>{{{4, 0}, {4, 4}, 0, 7, EdgeKind::silhouette}};
  EXPECT_EQ(page_of(m).find("stroke-linecap"), std::string::npos);
  InspectorOptions options;
  options.edges = true;
  const std::string page = page_of(m, options);
  const std::size_t group = page.find("<g class=\"edges silhouette\" fill=\"none\" stroke=\"rgb(0,0,0)\"");
  ASSERT_NE(group, std::string::npos) << page;
  EXPECT_EQ(page.find("<path d=\"M4 0L4 4\"/>", group), page.find(">\n", group) + 2);
}

TEST(Inspector, PageIsSelfContained) {
  const std::string page = page_of(sample_map());
  EXPECT_EQ(page.rfind("<!DOCTYPE html>\n", 0), 0u);
  for (const char* reference : {" src=", "href", "url(", "@import", "fetch(", "XMLHttpRequest"})
    EXPECT_EQ(page.find(reference), std::string::npos) << reference;
  // The only URLs are the SVG namespace (a name, never fetched).
  EXPECT_EQ(count(page, "http"), count(page, "http://www.w3.org/2000/svg"));
}

TEST(Inspector, SvgDefaultsAreUnchanged) {
  std::ostringstream out;
  write_svg(sample_map(), {}, out);
  EXPECT_EQ(out.str().rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg ", 0), 0u);
  EXPECT_EQ(out.str().find("data-region"), std::string::npos);
}

// The command line.

std::string write_sample(const std::string& dir) {
  std::ostringstream out;
  write_map_json(sample_map(), out);
  test::write_file(dir + "/m.json", out.str());
  return dir + "/m.json";
}

TEST(CliInspect, WritesThePage) {
  const std::string dir = test::scratch_dir();
  const std::string map = write_sample(dir);
  const auto r = test::run_faisceau("inspect '" + map + "' -o '" + dir + "/v.html' --edges");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("faisceau: warning: --edges: the map has no edges"), std::string::npos) << r.err;
  const std::string page = test::read_file(dir + "/v.html");
  EXPECT_EQ(table_of(page).size(), 3u);
  EXPECT_EQ(count(page, "data-region=\""), 3u);
  EXPECT_NE(page.find("<h1>" + map + "</h1>"), std::string::npos);
  const auto help = test::run_faisceau("inspect --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--shading flat"), std::string::npos) << help.out;
}

// Lit by default, as render is (issue 16).
TEST(CliInspect, LitByDefault) {
  const std::string dir = test::scratch_dir();
  ASSERT_EQ(test::run_faisceau("map " + test::data_path("scenes/cornell-box.json") + " -o " + dir + "/m.json --quiet").exit_code, 0);
  for (const auto& [name, shading] : {std::pair<const char*, const char*>{"default", ""}, {"lit", " --shading lit"},
                                      {"flat", " --shading flat"}}) {
    const auto r = test::run_faisceau("inspect " + dir + "/m.json" + shading + " -o " + dir + "/" + name + ".html");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "");
  }
  const std::string plain = test::read_file(dir + "/default.html");
  ASSERT_FALSE(plain.empty());
  EXPECT_TRUE(plain == test::read_file(dir + "/lit.html"));
  EXPECT_TRUE(plain != test::read_file(dir + "/flat.html"));
}

TEST(CliInspect, BadInputExitsWithTwoAndWritesNothing) {
  const std::string dir = test::scratch_dir();
  const std::string map = write_sample(dir);
  test::write_file(dir + "/broken.json", test::read_file(map).substr(0, 100));
  test::write_file(dir + "/no-regions.json",
                   R"({"format": "faisceau-map", "version": 1, "width": 4, "height": 3})");
  struct Case {
    std::string args, where;
  };
  const Case cases[] = {
      {"'" + dir + "/broken.json'", dir + "/broken.json"},
      {"'" + dir + "/no-regions.json'", "regions"},
      {"'" + dir + "/missing.json'", dir + "/missing.json"},
      {"'" + map + "' --shading phong", "--shading"},
      {"'" + map + "' --bogus", "--bogus"},
  };
  for (const Case& c : cases) {
    const auto r = test::run_faisceau("inspect " + c.args + " -o '" + dir + "/v.html'");
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    const auto lines = test::lines_of(r.err);
    ASSERT_EQ(lines.size(), 1u) << r.err;
    EXPECT_EQ(lines[0].rfind("faisceau: error: ", 0), 0u) << lines[0];
    EXPECT_NE(lines[0].find(c.where), std::string::npos) << lines[0] << " should name " << c.where;
    EXPECT_FALSE(fs::exists(dir + "/v.html")) << c.args;
  }
  const auto no_output = test::run_faisceau("inspect '" + map + "'");
  EXPECT_EQ(no_output.exit_code, 2);
  EXPECT_NE(no_output.err.find("-o"), std::string::npos) << no_output.err;
  // Nothing but the inputs is left in the folder (no temporary files).
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) files += entry.is_regular_file();
  EXPECT_EQ(files, 3u);
}

}  // namespace
}  // namespace faisceau
