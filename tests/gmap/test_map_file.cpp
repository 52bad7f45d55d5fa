// Map files against docs/map-format.md: the writer's exact text, bit-exact
// round trips, and the strict reader's errors (JSON pointers) and warnings.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <sstream>

#include "gmap/map_data.h"
#include "gmap/map_file.h"

namespace faisceau {
namespace {

struct Collected {
  std::vector<std::string> warnings;
  WarningSink sink() {
    return [this](const std::string& where, const std::string& what) { warnings.push_back(where + ": " + what); };
  }
};

std::string to_text(const MapData& map) {
  std::ostringstream out;
  write_map_json(map, out);
  return out.str();
}

MapData from_text(const std::string& text, Collected* c = nullptr) {
  Collected local;
  return read_map_json(text, "m.json", (c ? *c : local).sink());
}

std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

// The contract's example, verbatim.
const char* kContractExample = R"({
  "format": "faisceau-map", "version": 1,
  "width": 640, "height": 480,
  "background": [0, 0, 0],
  "lights": 1,
  "regions": [
    {"id": 0,
     "path": [{"face": 12, "object": "floor", "event": "eye",     "lit": [1]},
              {"face": 40, "object": "bunny", "event": "reflect", "lit": [0]}],
     "color": [0.8, 0.8, 0.8],
     "rings": [[[10.5, 20.25], [30, 20.25], [30, 40]], [[15, 25], [16, 26], [15, 26]]]}
  ],
  "edges": [{"a": [10.5, 20.25], "b": [30, 20.25], "left": 0, "right": 3, "kind": "silhouette"}],
  "stats": {"darts": 0, "vertices": 0, "edges": 0, "faces": 0, "valid": true,
            "seconds": 0.0}
})";

TEST(MapData, EdgeKindNames) {
  for (const char* name : {"silhouette", "crease", "boundary", "intersection", "shadow", "reflection",
                           "refraction", "screen"}) {
    const auto k = edge_kind_from_name(name);
    ASSERT_TRUE(k) << name;
    EXPECT_STREQ(edge_kind_name(*k), name);
  }
  EXPECT_FALSE(edge_kind_from_name("Silhouette"));
  EXPECT_FALSE(edge_kind_from_name(""));
}

TEST(MapData, RingAreaSignFollowsTheContract) {
  // docs/map-format.md: this outer ring has positive area.
  EXPECT_DOUBLE_EQ(ring_area({{10.5, 20.25}, {30, 20.25}, {30, 40}}), 0.5 * 19.5 * 19.75);
  EXPECT_DOUBLE_EQ(ring_area({{0, 0}, {4, 0}, {4, 3}, {0, 3}}), 12);
  EXPECT_DOUBLE_EQ(ring_area({{0, 0}, {0, 3}, {4, 3}, {4, 0}}), -12);
  EXPECT_EQ(ring_area({{0, 0}, {1, 1}}), 0);
  // Far from the origin, still exact on this input.
  EXPECT_DOUBLE_EQ(ring_area({{1e6, 1e6}, {1e6 + 1, 1e6}, {1e6 + 1, 1e6 + 1}}), 0.5);
}

TEST(MapFile, ContractExampleParses) {
  Collected c;
  const MapData m = from_text(kContractExample, &c);
  EXPECT_TRUE(c.warnings.empty());
  EXPECT_EQ(m.width, 640);
  EXPECT_EQ(m.height, 480);
  EXPECT_EQ(m.lights, 1);
  ASSERT_EQ(m.regions.size(), 1u);
  const Region& r = m.regions[0];
  EXPECT_EQ(r.id, 0);
  ASSERT_EQ(r.path.size(), 2u);
  EXPECT_EQ(r.path[0].face, 12);
  EXPECT_EQ(r.path[0].object, "floor");
  EXPECT_EQ(r.path[0].event, PathEvent::eye);
  ASSERT_TRUE(r.path[0].lit);
  EXPECT_EQ(*r.path[0].lit, std::vector<double>{1});
  EXPECT_EQ(r.path[1].event, PathEvent::reflect);
  EXPECT_FALSE(r.path[1].truncated);
  EXPECT_EQ(r.color, glm::dvec3(0.8, 0.8, 0.8));
  ASSERT_EQ(r.rings.size(), 2u);
  EXPECT_EQ(r.rings[0][0], glm::dvec2(10.5, 20.25));
  EXPECT_EQ(r.rings[1].size(), 3u);
  ASSERT_TRUE(m.edges);
  ASSERT_EQ(m.edges->size(), 1u);
  EXPECT_EQ((*m.edges)[0].left, 0);
  EXPECT_EQ((*m.edges)[0].right, 3);
  EXPECT_EQ((*m.edges)[0].kind, EdgeKind::silhouette);
  ASSERT_EQ(m.stats.size(), 5u);
  EXPECT_EQ(m.stats[0].first, "darts");
  EXPECT_EQ(m.stats[3].first, "faces");
  EXPECT_EQ(m.stats[4].first, "seconds");  // file order, numbers apart from flags
  ASSERT_EQ(m.flags.size(), 1u);
  EXPECT_EQ(m.flags[0], std::make_pair(std::string("valid"), true));
}

MapData sample_map() {
  MapData m;
  m.width = 4096;
  m.height = 3;
  m.background = {0.1, 1.0 / 3, 0};
  m.lights = 2;
  Region bg;
  bg.id = 0;
  bg.color = m.background;
  bg.rings = {{{0, 0}, {4096, 0}, {4096, 3}, {0, 3}},
              {{0.1, 1.0 / 3}, {1e-300, 2}, {4096 - std::ldexp(1.0, -40), 2.5}, {5e-324, 1}}};
  Region a;
  a.id = 7;
  a.color = {0.8, 0.25, -0.0};
  PathElement e0;
  e0.face = 12;
  e0.object = "floor \"quoted\" \\ \x01 é";
  e0.event = PathEvent::eye;
  e0.lit = std::vector<double>{1, 0.1};
  PathElement t;
  t.face = 3;
  t.object = "glass";
  t.event = PathEvent::refract;
  t.truncated = true;
  e0.transmitted = {t};
  PathElement e1;
  e1.face = 40;
  e1.object = "bunny";
  e1.event = PathEvent::reflect;
  e1.lit = std::vector<double>{};
  e1.truncated = true;
  a.path = {e0, e1};
  a.rings = {{{1, 1}, {2, 1}, {1.5, 2}}};
  m.regions = {bg, a};
  m.edges = std::vector<MapEdge>{{{0, 0}, {4096, 0}, -1, 0, EdgeKind::screen},
                                 {{1, 1}, {2, 1}, 7, 0, EdgeKind::shadow}};
  m.stats = {{"darts", 16}, {"seconds", 0.125}, {"beams", 1e20}};
  m.flags = {{"valid", true}, {"merged", false}};
  return m;
}

TEST(MapFile, RoundTripIsBitExact) {
  const MapData m = sample_map();
  const std::string text = to_text(m);
  Collected c;
  const MapData back = from_text(text, &c);
  EXPECT_TRUE(c.warnings.empty()) << c.warnings.front();
  EXPECT_EQ(to_text(back), text);

  const Ring& in = m.regions[0].rings[1];
  const Ring& out = back.regions[0].rings[1];
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(bits(out[i].x), bits(in[i].x)) << i;
    EXPECT_EQ(bits(out[i].y), bits(in[i].y)) << i;
  }
  EXPECT_EQ(bits(back.background.y), bits(1.0 / 3));
  EXPECT_EQ(bits(back.regions[1].color.z), bits(-0.0));  // negative zero survives
  EXPECT_EQ(back.regions[1].path[0].object, m.regions[1].path[0].object);
  ASSERT_EQ(back.regions[1].path[0].transmitted.size(), 1u);
  EXPECT_TRUE(back.regions[1].path[0].transmitted[0].truncated);
  EXPECT_EQ(back.regions[1].path[0].transmitted[0].event, PathEvent::refract);
  ASSERT_TRUE(back.regions[1].path[1].lit);
  EXPECT_TRUE(back.regions[1].path[1].lit->empty());
  EXPECT_EQ(back.stats, m.stats);
  EXPECT_EQ(back.flags, m.flags);
  ASSERT_TRUE(back.edges);
  EXPECT_EQ((*back.edges)[0].left, -1);
  EXPECT_EQ((*back.edges)[1].kind, EdgeKind::shadow);
}

TEST(MapFile, WriterText) {
  MapData m;
  m.width = 4;
  m.height = 3;
  m.lights = 1;
  Region r;
  r.id = 0;
  PathElement e;
  e.face = 2;
  e.object = "a";
  e.lit = std::vector<double>{1};
  r.path = {e};
  r.color = {0.8, 0.1, 1};
  r.rings = {{{0, 0}, {4, 0}, {4, 3}, {0, 3}}};
  m.regions = {r};
  m.stats = {{"darts", 0}, {"seconds", 0.5}};
  m.flags = {{"valid", true}};
  const std::string text = to_text(m);
  EXPECT_EQ(text,
            "{\n"
            "  \"format\": \"faisceau-map\", \"version\": 1,\n"
            "  \"width\": 4, \"height\": 3,\n"
            "  \"background\": [0, 0, 0],\n"
            "  \"lights\": 1,\n"
            "  \"regions\": [\n"
            "    {\"id\": 0, \"path\": [{\"face\": 2, \"object\": \"a\", \"event\": \"eye\", \"lit\": [1]}], "
            "\"color\": [0.8, 0.1, 1], \"rings\": [[[0, 0], [4, 0], [4, 3], [0, 3]]]}\n"
            "  ],\n"
            "  \"stats\": {\"darts\": 0, \"seconds\": 0.5, \"valid\": true}\n"
            "}\n");
  // Absent `lit`, false `truncated` and empty `transmitted` are not written.
  m.regions[0].path[0].lit.reset();
  EXPECT_EQ(to_text(m).find("lit"), std::string::npos);
  EXPECT_EQ(to_text(m).find("truncated"), std::string::npos);
  EXPECT_EQ(to_text(m).find("transmitted"), std::string::npos);
  EXPECT_EQ(to_text(m).find("edges"), std::string::npos);
}

TEST(MapFile, ShortestRoundTripNumbers) {
  MapData m;
  m.width = 1;
  m.height = 1;
  const double values[] = {0.1, 1.0 / 3, 1e-300, 4096 - std::ldexp(1.0, -40), 5e-324, 1e300,
                           std::ldexp(1.0, 60), 123456789012345678.0, -2.5, 3};
  for (double v : values) m.stats.emplace_back("x" + std::to_string(m.stats.size()), v);
  const std::string text = to_text(m);
  EXPECT_NE(text.find("\"x0\": 0.1,"), std::string::npos) << text;
  EXPECT_NE(text.find("\"x9\": 3}"), std::string::npos) << text;
  EXPECT_NE(text.find("\"x8\": -2.5,"), std::string::npos) << text;
  const MapData back = from_text(text);
  ASSERT_EQ(back.stats.size(), std::size(values));
  for (std::size_t i = 0; i < back.stats.size(); ++i) {
    EXPECT_EQ(back.stats[i].first, m.stats[i].first);
    EXPECT_EQ(bits(back.stats[i].second), bits(values[i])) << values[i];
  }
  EXPECT_EQ(to_text(back), text);
}

// Errors name the file and the JSON pointer.
void expect_error(const std::string& text, const std::string& where, const std::string& what) {
  try {
    from_text(text);
    ADD_FAILURE() << "no error for " << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), where) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

std::string with_region(const std::string& region) {
  return R"({"format": "faisceau-map", "version": 1, "width": 4, "height": 3, "background": [0, 0, 0],
             "lights": 0, "regions": [)" +
         region + "]}";
}
const std::string kRegion = R"({"id": 0, "path": [], "color": [0, 0, 0], "rings": [[[0,0],[4,0],[4,3],[0,3]]]})";

TEST(MapFile, StrictReading) {
  EXPECT_NO_THROW(from_text(with_region(kRegion)));
  try {
    from_text("{\n  \"format\": ,\n}");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "m.json:2:13") << e.what();
  }
  expect_error("[1, 2]", "m.json", "expected an object");
  expect_error(R"({"format": "faisceau-scene", "version": 1})", "m.json#/format", "faisceau-map");
  expect_error(R"({"version": 1})", "m.json", "missing field \"format\"");
  expect_error(R"({"format": "faisceau-map", "version": 2})", "m.json#/version", "version 2");
  expect_error(R"({"format": "faisceau-map", "version": 1, "width": 4.5})", "m.json#/width", "integer");
  expect_error(R"({"format": "faisceau-map", "version": 1, "width": 4, "height": 0})", "m.json#/height", "positive");
  expect_error(R"({"format": "faisceau-map", "version": 1, "width": 4, "height": 3, "background": [0, 0, 0],
                   "lights": 0})",
               "m.json", "missing field \"regions\"");
  expect_error(with_region(R"({"id": 0, "path": [], "color": [0, 0, 0]})"), "m.json#/regions/0",
               "missing field \"rings\"");
  expect_error(with_region(R"({"id": "0", "path": [], "color": [0, 0, 0], "rings": []})"), "m.json#/regions/0/id",
               "expected a number");
  expect_error(with_region(R"({"id": 0, "path": [], "color": [0, 0], "rings": []})"), "m.json#/regions/0/color",
               "expected [x, y, z]");
  expect_error(with_region(R"({"id": 0, "path": [], "color": [0, 0, 0], "rings": [[[0,0],[4,"0"],[4,3]]]})"),
               "m.json#/regions/0/rings/0/1/1", "expected a number");
  expect_error(with_region(R"({"id": 0, "path": [], "color": [0, 0, 0], "rings": [[[0,0],[4,0,1],[4,3]]]})"),
               "m.json#/regions/0/rings/0/1", "expected [x, y]");
  expect_error(with_region(R"({"id": 0, "path": [{"face": 1, "object": "a"}], "color": [0, 0, 0], "rings": []})"),
               "m.json#/regions/0/path/0", "missing field \"event\"");
  expect_error(with_region(R"({"id": 0, "path": [{"face": 1, "object": "a", "event": "bounce"}], "color": [0, 0, 0], "rings": []})"),
               "m.json#/regions/0/path/0/event", "bounce");
  expect_error(with_region(R"({"id": 0, "path": [{"face": 1, "object": "a", "event": "eye", "lit": 1}], "color": [0, 0, 0], "rings": []})"),
               "m.json#/regions/0/path/0/lit", "expected an array");
  expect_error(with_region(R"({"id": 0, "path": [{"face": 1, "object": "a", "event": "eye", "truncated": 1}], "color": [0, 0, 0], "rings": []})"),
               "m.json#/regions/0/path/0/truncated", "boolean");
  expect_error(with_region(R"({"id": 0, "path": [{"face": 1, "object": "a", "event": "eye", "transmitted": [{"face": 2}]}], "color": [0, 0, 0], "rings": []})"),
               "m.json#/regions/0/path/0/transmitted/0", "missing field \"object\"");
  expect_error(with_region(kRegion).substr(0, with_region(kRegion).size() - 1) +
                   R"(, "edges": [{"a": [0, 0], "b": [1, 1], "left": null, "right": 0, "kind": "fold"}]})",
               "m.json#/edges/0/kind", "fold");
}

// Regions are read while the text is parsed (no DOM of the whole map): the
// errors and their order stay those of a reader of the whole document.
TEST(MapFile, StreamedRegionsReadAsAWhole) {
  const std::string bad_third = with_region(kRegion + "," + kRegion + "," +
                                            R"({"id": 2, "path": [], "color": [0, 0, 0], "rings": [[[0,0],[4,0],[4,true]]]})");
  expect_error(bad_third, "m.json#/regions/2/rings/0/2/1", "expected a number");
  // The header is checked first, wherever the regions are in the text.
  expect_error(R"({"regions": [{"id": "x"}], "format": "faisceau-map", "version": 3})", "m.json#/version", "version 3");
  expect_error(R"({"format": "faisceau-map", "version": 1, "width": 4, "height": 3, "background": [0, 0, 0],
                   "lights": 0, "regions": {"id": 0}})",
               "m.json#/regions", "expected an array");
  // A repeated member: the last one is used, as for every other key.
  Collected c;
  const MapData m = from_text(R"({"format": "faisceau-map", "version": 1, "width": 4, "height": 3,
      "background": [0, 0, 0], "lights": 0, "regions": [{"id": 7}],
      "regions": [)" + kRegion + "," + kRegion + R"(], "stats": {"zeta": 1, "alpha": 2, "mid": true}})", &c);
  ASSERT_EQ(m.regions.size(), 2u);
  EXPECT_EQ(m.regions[1].rings[0][2], glm::dvec2(4, 3));
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_NE(c.warnings[0].find("duplicate key \"regions\""), std::string::npos) << c.warnings[0];
  // `stats` in the file's order.
  ASSERT_EQ(m.stats.size(), 2u);
  EXPECT_EQ(m.stats[0].first, "zeta");
  EXPECT_EQ(m.stats[1].first, "alpha");
  ASSERT_EQ(m.flags.size(), 1u);
  EXPECT_EQ(m.flags[0].first, "mid");
}

TEST(MapFile, UnknownFieldsWarn) {
  Collected c;
  const std::string text = R"({"format": "faisceau-map", "version": 1, "width": 4, "height": 3,
      "background": [0, 0, 0], "lights": 0, "colour": 1,
      "regions": [{"id": 0, "path": [{"face": 1, "object": "a", "event": "eye", "why": 2}],
                   "color": [0, 0, 0], "rings": [], "area": 3}],
      "stats": {"note": "hi", "darts": 3}})";
  const MapData m = from_text(text, &c);
  ASSERT_EQ(c.warnings.size(), 4u);
  EXPECT_NE(c.warnings[0].find("m.json#/colour"), std::string::npos) << c.warnings[0];
  EXPECT_NE(c.warnings[1].find("m.json#/regions/0/area"), std::string::npos) << c.warnings[1];
  EXPECT_NE(c.warnings[2].find("m.json#/regions/0/path/0/why"), std::string::npos) << c.warnings[2];
  EXPECT_NE(c.warnings[3].find("m.json#/stats/note"), std::string::npos) << c.warnings[3];
  ASSERT_EQ(m.stats.size(), 1u);
  EXPECT_EQ(m.stats[0].first, "darts");
}


// The crease angle the edges were decided with: written after `edges`,
// read back, refused outside [0, 180]; absent in older maps.
TEST(MapFile, CreaseAngleMember) {
  MapData m = sample_map();
  m.crease_angle = 12.5;
  const std::string text = to_text(m);
  EXPECT_NE(text.find("\n  ],\n  \"crease_angle\": 12.5,\n"), std::string::npos) << text;
  EXPECT_EQ(from_text(text).crease_angle, 12.5);
  m.crease_angle.reset();
  EXPECT_EQ(to_text(m).find("crease_angle"), std::string::npos);
  EXPECT_FALSE(from_text(to_text(m)).crease_angle.has_value());
  const std::string bad = with_region(kRegion).substr(0, with_region(kRegion).size() - 1);
  expect_error(bad + R"(, "crease_angle": 181})", "m.json#/crease_angle", "expected degrees from 0 to 180");
  expect_error(bad + R"(, "crease_angle": "30"})", "m.json#/crease_angle", "expected a number");
  Collected c;
  EXPECT_EQ(from_text(bad + R"(, "crease_angle": 0})", &c).crease_angle, 0.0);
  EXPECT_TRUE(c.warnings.empty());  // a known member: no warning
}
}  // namespace
}  // namespace faisceau
