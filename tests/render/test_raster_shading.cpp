// Lit shading in the raster: each pixel part shaded at its own centroid
// (checked against centroids and areas worked out by hand, and against
// supersampling: the error is second order in the pixel size), smooth
// corner normals of meshes (crease angle), and the map file's `shading`
// member (round trip, strict reading).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include <glm/geometric.hpp>

#include "gmap/map_file.h"
#include "gmap/scene.h"
#include "render/raster.h"
#include "render/shading.h"
#include "render/test_raster_reference.h"
#include "support/test_support.h"

namespace faisceau {
namespace {

using test::map_of;
using test::rect;
using test::region_of;
using test::reversed;

// A camera at z = 5 looking down -z at two faces on the plane z = 0 (one
// light off to the side, so that the colour varies across the screen).
MapShading plane_shading() {
  MapShading s;
  s.camera.eye = {0, 0, 5};
  s.camera.t = std::tan(20 * M_PI / 180);
  s.lights.push_back({{1, 2, 1.5}, {1, 1, 1}, 1});
  s.faces.push_back({0, {0, 0, 1}, 0, {0.9, 0.6, 0.3}, 0, 0, 1, {}, {}, {}});
  s.faces.push_back({1, {0, 0, 1}, 0, {0.2, 0.5, 0.8}, 0, 0, 1, {}, {}, {}});
  return s;
}

std::vector<PathElement> seen(int face) {
  PathElement e;
  e.face = face;
  e.object = "plane";
  e.lit = std::vector<double>{1};
  return {e};
}

MapData lit_map(int w, int h, std::vector<Region> regions) {
  MapData m = map_of(w, h, std::move(regions));
  m.lights = 1;
  m.shading = plane_shading();
  return m;
}

glm::dvec3 color_at(const MapData& m, int face, glm::dvec2 s) {
  return path_color(*m.shading, m.width, m.height, seen(face), s, m.background);
}

TEST(RasterShading, EachPixelPartIsShadedAtItsCentroid) {
  // Face 1 is the triangle (10, 5), (11, 5), (11, 6), half of pixel (10, 5);
  // face 0 the rest of the screen. Centroids (10 + 2/3, 5 + 1/3) and
  // (10 + 1/3, 5 + 2/3).
  const Ring tri{{10, 5}, {11, 5}, {11, 6}};
  Region rest = region_of({rect(0, 0, 20, 12), reversed(tri)}, {0, 0, 0});
  Region part = region_of({tri}, {0, 0, 0});
  rest.path = seen(0), part.path = seen(1);
  const MapData m = lit_map(20, 12, {rest, part});
  const Image image = rasterize(m, ShadingMode::lit, {}, nullptr);
  const glm::dvec3 expected =
      0.5 * color_at(m, 1, {10 + 2.0 / 3, 5 + 1.0 / 3}) + 0.5 * color_at(m, 0, {10 + 1.0 / 3, 5 + 2.0 / 3});
  // Rounding of the moments' sums of numbers below 1 (the centroid), then
  // of a smooth colour: well below 1e-12.
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(image.at(10, 5)[c], expected[c], 1e-12);
  // Whole pixels at their centres.
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(image.at(3, 7)[c], color_at(m, 0, {3.5, 7.5})[c], 1e-15);
  // The same parts in a zoom: map pixel (10, 5) onto 2 x 2 output pixels.
  // Output (1, 0) = [10.5, 11] x [5, 5.5] lies inside the triangle; output
  // (1, 1) = [10.5, 11] x [5.5, 6] is cut by its diagonal into the halves
  // (10.5, 5.5), (11, 5.5), (11, 6) (face 1) and (10.5, 5.5), (11, 6),
  // (10.5, 6) (face 0).
  const Image zoomed = rasterize(m, ShadingMode::lit, {glm::dvec4(10, 5, 11, 6), 2, 2}, nullptr);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(zoomed.at(1, 0)[c], color_at(m, 1, {10.75, 5.25})[c], 1e-12);
  const glm::dvec3 cut = 0.5 * color_at(m, 1, {10 + 5.0 / 6, 5.5 + 1.0 / 6}) +
                         0.5 * color_at(m, 0, {10 + 2.0 / 3, 5.5 + 1.0 / 3});
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(zoomed.at(1, 1)[c], cut[c], 1e-12);
}

// The mean of each k x k block of `fine`.
Image box_down(const Image& fine, int k) {
  Image out(fine.width / k, fine.height / k);
  for (int y = 0; y < fine.height; ++y)
    for (int x = 0; x < fine.width; ++x) out.at(x / k, y / k) += fine.at(x, y) / double(k * k);
  return out;
}

double max_difference(const Image& a, const Image& b) {
  double worst = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(a.pixels[i][c] - b.pixels[i][c]));
  return worst;
}

TEST(RasterShading, CentroidRuleErrorIsSecondOrder) {
  // A region boundary through pixels at an angle, lit by a near light: the
  // raster at W x H and at 2W x 2H against 32x supersampled rasters of the
  // same window (their own error is 1/32² of the coarse one's).
  const Ring left{{0, 0}, {7.3, 0}, {12.9, 12}, {0, 12}}, right{{7.3, 0}, {16, 0}, {16, 12}, {12.9, 12}};
  Region a = region_of({left}, {0, 0, 0}), b = region_of({right}, {0, 0, 0});
  a.path = seen(0), b.path = seen(1);
  const MapData m = lit_map(16, 12, {a, b});
  const glm::dvec4 window(2, 1, 14, 10);  // near the light: strong curvature
  const auto error = [&](int w, int h) {
    const Image coarse = rasterize(m, ShadingMode::lit, {window, w, h}, nullptr);
    const Image fine = box_down(rasterize(m, ShadingMode::lit, {window, 32 * w, 32 * h}, nullptr), 32);
    return max_difference(coarse, fine);
  };
  const double e1 = error(12, 9), e2 = error(24, 18);
  std::printf("lit raster against 32x supersampling: %.3g at 12x9, %.3g at 24x18 (ratio %.2f)\n", e1, e2, e1 / e2);
  EXPECT_GT(e1, 0);  // the colour is not affine: there is an error to see
  EXPECT_LT(e1, 0.02);
  EXPECT_GT(e1 / e2, 3.0);  // 4 for a second-order error
}

std::string write_obj(const std::string& dir, const std::string& text) {
  test::write_file(dir + "/m.obj", text);
  return dir;
}

Scene mesh_scene(const std::string& obj) {
  const std::string dir = write_obj(test::scratch_dir(), obj);
  return load_scene_text(R"({"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "fov_y_deg": 40, "width": 64, "height": 48},
      "materials": {"white": {"color": [1, 1, 1]}},
      "objects": [{"name": "m", "material": "white", "mesh": "m.obj"},
                  {"name": "p", "material": "white", "polygons": [[[5, 0, 0], [6, 0, 0], [5, 1, 0]]]}]})",
                         "s.json", dir, nullptr);
}

TEST(RasterShading, CornerNormalsBlendBelowTheCreaseAngle) {
  // A roof folded by 20° along the edge (0,0,0)-(0,1,0), and a box corner
  // (three faces at 90°) sharing nothing with it.
  const double fold = 20 * M_PI / 180;
  std::ostringstream obj;
  obj.precision(17);
  obj << "v 0 0 0\nv 0 1 0\nv -1 0 0\nv " << std::cos(fold) << " 0 " << std::sin(fold) << "\n"
      << "f 1 2 3\nf 2 1 4\n"
      << "v 10 0 0\nv 11 0 0\nv 10 1 0\nv 10 0 1\n"
      << "f 5 7 6\nf 5 6 8\nf 5 8 7\n";
  const Scene scene = mesh_scene(obj.str());
  const std::vector<ShadingFace> faces = shading_faces(scene);
  ASSERT_EQ(faces.size(), 6u);
  const Face& f0 = scene.faces[0];
  const Face& f1 = scene.faces[1];
  ASSERT_LT(std::acos(glm::dot(f0.normal, f1.normal)) * 180 / M_PI, 21.0);
  // Equal areas (1/2): the shared corners get the normalised mean.
  const glm::dvec3 mean = glm::normalize(f0.normal + f1.normal);
  ASSERT_EQ(faces[0].corners.size(), 3u);
  ASSERT_EQ(faces[0].corner_normals.size(), 3u);
  for (int k : {0, 1}) {
    EXPECT_LT(glm::length(faces[0].corner_normals[k] - mean), 1e-15) << k;
    EXPECT_LT(glm::length(faces[1].corner_normals[1 - k] - mean), 1e-15) << k;
  }
  EXPECT_LT(glm::length(faces[0].corner_normals[2] - f0.normal), 1e-15);  // its own corner
  // Interpolation: at a corner its normal, inside the normalised
  // barycentric mean, and the shading normal is what local_color uses.
  EXPECT_LT(glm::length(shading_normal(faces[0], faces[0].corners[2]) - f0.normal), 1e-15);
  const glm::dvec3 centre = (faces[0].corners[0] + faces[0].corners[1] + faces[0].corners[2]) / 3.0;
  const glm::dvec3 expected =
      glm::normalize(faces[0].corner_normals[0] + faces[0].corner_normals[1] + faces[0].corner_normals[2]);
  EXPECT_LT(glm::length(shading_normal(faces[0], centre) - expected), 1e-15);
  // The box corner: 90° between faces, every corner keeps its face's normal.
  for (std::size_t i = 2; i < 5; ++i)
    for (const auto& n : faces[i].corner_normals) EXPECT_LT(glm::length(n - scene.faces[i].normal), 1e-15) << i;
  // Polygons (not a mesh) stay flat.
  EXPECT_TRUE(faces[5].corners.empty());
  EXPECT_TRUE(faces[5].corner_normals.empty());
}

TEST(RasterShading, QuadsInterpolateOverAFan) {
  ShadingFace quad{0, {0, 0, 1}, 0, {1, 1, 1}, 0, 0, 1, {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}}, {}, {}};
  quad.corner_normals = {glm::normalize(glm::dvec3(-1, -1, 4)), glm::normalize(glm::dvec3(1, -1, 4)),
                         glm::normalize(glm::dvec3(1, 1, 4)), glm::normalize(glm::dvec3(-1, 1, 4))};
  for (std::size_t k = 0; k < 4; ++k)
    EXPECT_LT(glm::length(shading_normal(quad, quad.corners[k]) - quad.corner_normals[k]), 1e-15) << k;
  // (0.5, 1.5) is in the second fan triangle (c0, c2, c3): barycentric
  // (0.25, 0.25, 0.5) there.
  const glm::dvec3 expected = glm::normalize(0.25 * quad.corner_normals[0] + 0.25 * quad.corner_normals[2] +
                                             0.5 * quad.corner_normals[3]);
  EXPECT_LT(glm::length(shading_normal(quad, {0.5, 1.5, 0}) - expected), 1e-15);
}

TEST(RasterShading, MapsFromScenesCarryCornerNormalsForMeshes) {
  const MapData map = test::data_scene_map("bunny", "128x96");
  ASSERT_TRUE(map.shading);
  int smooth = 0, flat = 0;
  for (const ShadingFace& f : map.shading->faces) {
    if (f.corners.empty()) {
      ++flat;
    } else {
      ++smooth;
      EXPECT_EQ(f.corner_normals.size(), f.corners.size());
    }
  }
  EXPECT_EQ(flat, 1);  // the floor, a polygon
  EXPECT_GT(smooth, 100);
}

std::string to_text(const MapData& m) {
  std::ostringstream out;
  write_map_json(m, out);
  return out.str();
}

TEST(RasterShading, MapFileCarriesTheShadingData) {
  MapData m = lit_map(4, 3, {region_of({rect(0, 0, 4, 3)}, {0.1, 0.2, 0.3})});
  m.regions[0].path = seen(1);
  m.shading->camera.orthographic = true;
  // Faces 1 and 2 share a corner (point and normal) and a material.
  m.shading->faces[1].corners = {{0, 0, 0}, {1, 0, 0}, {0, 1.0 / 3, 0}};
  m.shading->faces[1].corner_normals = {{0, 0, 1}, {0, 0.6, 0.8}, {0.6, 0, 0.8}};
  ShadingFace third = m.shading->faces[1];
  third.face = 7;
  third.corners[0] = {2, 0, 0};
  m.shading->faces.push_back(third);
  const std::string text = to_text(m);
  EXPECT_NE(text.find(",\n  \"shading\": {\"camera\": {\"eye\": [0, 0, 5], \"f\": [0, 0, -1], \"r\": [1, 0, 0], "
                      "\"u\": [0, 1, 0], \"t\": 0.36397023426620234, \"orthographic\": true},\n"
                      "    \"lights\": [{\"position\": [1, 2, 1.5], \"color\": [1, 1, 1], \"intensity\": 1}],\n"
                      "    \"materials\": [{\"color\": [0.9, 0.6, 0.3], \"reflect\": 0, \"transmit\": 0, \"ior\": 1}, "
                      "{\"color\": [0.2, 0.5, 0.8], \"reflect\": 0, \"transmit\": 0, \"ior\": 1}],\n"
                      "    \"points\": [[0, 0, 0], [1, 0, 0], [0, 0.3333333333333333, 0], [2, 0, 0]],\n"
                      "    \"normals\": [[0, 0, 1], [0, 0.6, 0.8], [0.6, 0, 0.8], [0, 0, 1]],\n"
                      "    \"faces\": [\n"
                      "      {\"face\": 0, \"normal\": [0, 0, 1], \"offset\": 0, \"material\": 0},\n"
                      "      {\"face\": 1, \"normal\": [0, 0, 1], \"offset\": 0, \"material\": 1, \"corners\": [0, 1, 2]},\n"
                      "      {\"face\": 7, \"normal\": [0, 0, 1], \"offset\": 0, \"material\": 1, \"corners\": [3, 1, 2]}\n"
                      "    ]},\n"
                      "  \"stats\""),
            std::string::npos)
      << text;
  std::vector<std::string> warnings;
  const MapData back = read_map_json(text, "m.json", [&](const std::string& w, const std::string& what) {
    warnings.push_back(w + ": " + what);
  });
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(to_text(back), text);  // byte for byte
  ASSERT_TRUE(back.shading);
  EXPECT_TRUE(back.shading->camera.orthographic);
  ASSERT_EQ(back.shading->faces.size(), 3u);
  EXPECT_TRUE(back.shading->faces[0].corners.empty());
  EXPECT_EQ(back.shading->faces[1].corners[2].y, 1.0 / 3);
  EXPECT_EQ(back.shading->faces[2].corners[0], glm::dvec3(2, 0, 0));
  EXPECT_EQ(back.shading->faces[2].corner_normals[1], glm::dvec3(0, 0.6, 0.8));
  EXPECT_EQ(back.shading->faces[2].color, glm::dvec3(0.2, 0.5, 0.8));
  EXPECT_EQ(back.shading->lights[0].position, glm::dvec3(1, 2, 1.5));

  const auto expect_error = [&](std::string edited, const std::string& where, const std::string& what) {
    try {
      read_map_json(edited, "m.json", nullptr);
      ADD_FAILURE() << "no error for " << where;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), where) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  expect_error(replaced("\"t\": 0.36397023426620234, ", ""), "m.json#/shading/camera", "missing field \"t\"");
  expect_error(replaced("{\"face\": 7,", "{\"face\": 1,"), "m.json#/shading/faces/2/face", "increasing order");
  expect_error(replaced(", [0, 0, 1]]", "]"), "m.json#/shading/normals", "one normal per point");
  expect_error(replaced("\"corners\": [3, 1, 2]", "\"corners\": [4, 1, 2]"), "m.json#/shading/faces/2/corners/0",
               "index into \"points\"");
  expect_error(replaced("\"material\": 1, \"corners\": [0", "\"material\": 2, \"corners\": [0"),
               "m.json#/shading/faces/1/material", "index into \"materials\"");
  expect_error(replaced("\"corners\": [0, 1, 2]", "\"corners\": [0, 1]"), "m.json#/shading/faces/1/corners",
               "at least 3");
  expect_error(replaced("\"intensity\": 1", "\"intensity\": \"1\""), "m.json#/shading/lights/0/intensity",
               "expected a number");
}

// The ray tracer's shading of a sight line that meets the faces of `path`
// in turn: at each element the nearest scene face of that source index
// whose polygon holds the hit (its own plane and normals: shading_faces,
// what the ray tracer shades with), through mirrors; nullopt when the path
// refracts (the map's approximation is not the tracer's Snell) or a face
// is not met.
std::optional<glm::dvec3> tracer_shading(const Scene& scene, const std::vector<ShadingFace>& faces,
                                         const std::vector<ShadingLight>& lights, const std::vector<PathElement>& path,
                                         std::size_t k, const SightLine& line) {
  if (k >= path.size()) return scene.background;
  const PathElement& e = path[k];
  long best = -1;
  double best_t = INFINITY;
  for (std::size_t i = 0; i < scene.faces.size(); ++i) {
    const Face& f = scene.faces[i];
    if (f.source != e.face) continue;
    const double along = glm::dot(f.normal, line.direction);
    if (along == 0) continue;
    const double t = (f.offset - glm::dot(f.normal, line.origin)) / along;
    if (!(t > 1e-9) || t >= best_t) continue;
    // Inside: the crossing number in the plane of the two axes off the normal's largest.
    const glm::dvec3 at = line.origin + t * line.direction, n = glm::abs(f.normal);
    const int drop = n.x > n.y ? (n.x > n.z ? 0 : 2) : (n.y > n.z ? 1 : 2), u = (drop + 1) % 3, v = (drop + 2) % 3;
    bool inside = false;
    for (std::uint32_t c = 0, d = f.corner_count - 1; c < f.corner_count; d = c++) {
      const glm::dvec3 &a = scene.corner(f, c), &b = scene.corner(f, d);
      if ((a[v] > at[v]) != (b[v] > at[v]) && at[u] < (b[u] - a[u]) * (at[v] - a[v]) / (b[v] - a[v]) + a[u])
        inside = !inside;
    }
    if (inside) best = long(i), best_t = t;
  }
  if (best < 0) return std::nullopt;
  const ShadingFace& face = faces[std::size_t(best)];
  if (face.transmit > 0) return std::nullopt;
  const glm::dvec3 at = line.origin + best_t * line.direction;
  glm::dvec3 color = local_color(face, at, line.direction, e.lit ? &*e.lit : nullptr, lights);
  if (face.reflect > 0 && !(e.truncated && k + 1 == path.size())) {
    const auto beyond = tracer_shading(scene, faces, lights, path, k + 1, reflected(line, face, at));
    if (!beyond) return std::nullopt;
    color += face.reflect * *beyond;
  }
  return color;
}

// The raster's lit shading (path_color on the map's shading data) is the
// ray tracer's at interior points of every region of every data scene:
// the same model, the same normals, the same face met. Split non-planar
// polygons (the polyhedra's) are shaded on the piece the sight line meets
// (issue 13: the violet ball's top octagon was shaded on its first piece's
// plane, facing away from the light, and drawn at ambient only).
TEST(RasterShading, LitShadingIsTheRayTracersOnEveryDataScene) {
  for (const char* name : {"bunny", "cornell-box", "cornell-mirror", "facing-mirrors", "glass-slab", "polyhedra",
                           "teapot"}) {
    const Scene scene = load_scene(test::data_path(std::string("scenes/") + name + ".json"), nullptr);
    const std::string size = std::to_string(scene.camera.width) + "x" + std::to_string(scene.camera.height);
    const MapData map = test::data_scene_map(name, size);
    ASSERT_TRUE(map.shading);
    const std::vector<ShadingFace> faces = shading_faces(scene);
    std::size_t compared = 0, split = 0;
    for (const Region& r : map.regions) {
      if (r.path.empty()) continue;
      const glm::dvec2 s = shading_point(r);
      const SightLine line = sight_line(map.shading->camera, map.width, map.height, s);
      const auto want = tracer_shading(scene, faces, map.shading->lights, r.path, 0, line);
      if (!want) continue;
      const glm::dvec3 got = path_color(*map.shading, map.width, map.height, r.path, s, map.background);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], (*want)[c], 1e-6) << name << " region " << r.id;
      ++compared;
      split += std::count(scene.split.begin(), scene.split.end(), r.path[0].face) > 0;
    }
    // Most regions; the glass slab's, seen through it, refract.
    EXPECT_GT(compared, std::string(name) == "glass-slab" ? map.regions.size() / 4 : map.regions.size() / 2) << name;
    if (std::string(name) == "polyhedra") {
      EXPECT_GT(split, 6u);  // the violet ball's seven regions, and more
    }
  }
}

// A split polygon's pieces go through the map file and back.
TEST(RasterShading, MapFileCarriesTheSplitPolygonsPieces) {
  MapData m = lit_map(4, 3, {region_of({rect(0, 0, 4, 3)}, {0.1, 0.2, 0.3})});
  m.shading->faces[1].pieces = {{{0, 0, 1}, 0, {glm::dvec3(0, 0, 0), {1, 0, 0}, {0, 1, 0}}},
                                {{0, 0.6, 0.8}, 0.25, {glm::dvec3(1, 0, 0), {1, 1, 0.5}, {0, 1, 0}}}};
  const std::string text = to_text(m);
  EXPECT_NE(text.find("\"pieces\": [{\"normal\": [0, 0, 1], \"offset\": 0, \"corners\": [[0, 0, 0], [1, 0, 0], "
                      "[0, 1, 0]]}, {\"normal\": [0, 0.6, 0.8], \"offset\": 0.25, \"corners\": [[1, 0, 0], "
                      "[1, 1, 0.5], [0, 1, 0]]}]"),
            std::string::npos)
      << text;
  const MapData back = read_map_json(text, "m.json", nullptr);
  EXPECT_EQ(to_text(back), text);
  ASSERT_EQ(back.shading->faces[1].pieces.size(), 2u);
  EXPECT_EQ(back.shading->faces[1].pieces[1].corners[1], glm::dvec3(1, 1, 0.5));
  std::string bad = text;
  bad.replace(bad.find("[1, 1, 0.5], "), 13, "");
  try {
    read_map_json(bad, "m.json", nullptr);
    ADD_FAILURE() << "a piece of two corners was read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "m.json#/shading/faces/1/pieces/1/corners") << e.what();
  }
  // Shaded on the piece met: above (0.75, 0.75) the second piece's plane.
  const SightLine down{{0.75, 0.75, 5}, {0, 0, -1}};
  EXPECT_EQ(piece_met(down, back.shading->faces[1]).normal, glm::dvec3(0, 0.6, 0.8));
  EXPECT_EQ(piece_met({{0.25, 0.25, 5}, {0, 0, -1}}, back.shading->faces[1]).normal, glm::dvec3(0, 0, 1));
}

}  // namespace
}  // namespace faisceau
