// Hard cases of direct visibility, each checked against the reference ray
// cast (labels at interior points of every region), with visible areas
// worked out by hand (exact projections of hand-made 3D polygons), and run
// at unit scale, translated by 2^20, scaled by 2^-20 and both (camera and
// near with them) wherever the coordinates stay exact doubles: the maps
// must then have the same regions, paths and vertices (within 1e-9 px).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <optional>

#include <glm/geometric.hpp>

#include <CGAL/intersections.h>

#include "gmap/map_check.h"
#include "hard/hard_scene.h"
#include "support/reference_map_checks.h"
#include "support/reference_ray_cast.h"

namespace faisceau {
namespace {

using namespace reference;
using hard::HardObject;
using hard::HardScene;
using hard::Polygon;

struct Variant {
  std::string name;
  double scale, offset;  // p' = scale p + offset (x, y and z)
  Vec3 at(const Vec3& p) const { return p * scale + Vec3(offset); }
  bool exact(const Vec3& p) const {
    for (int k = 0; k < 3; ++k) {
      const double s = p[k] * scale, q = s + offset;
      if (s / scale != p[k] || q - offset != s) return false;
    }
    return true;
  }
};

const Variant kVariants[] = {{"unit", 1, 0},
                             {"translated 2^20", 1, 0x1p20},
                             {"scaled 2^-20", 0x1p-20, 0},
                             {"scaled 2^-20 and translated 2^20", 0x1p-20, 0x1p20}};

// The scene's JSON in a variant, or nothing if a coordinate is not exact.
std::optional<std::string> scene_text(const HardScene& h, const Variant& v) {
  HardScene placed = h;
  auto place = [&](Vec3& p) {
    if (!v.exact(p)) return false;
    p = v.at(p);
    return true;
  };
  if (!place(placed.eye) || !place(placed.look_at)) return std::nullopt;
  placed.near *= v.scale;
  placed.view_height *= v.scale;
  for (HardObject& o : placed.objects)
    for (Polygon& polygon : o.polygons)
      for (Vec3& p : polygon)
        if (!place(p)) return std::nullopt;
  return hard::scene_json(placed);
}

struct CaseRun {
  Variant variant;
  Scene scene;
  MapData map;
  LabelReport rep;
  std::unique_ptr<ReferenceRayCast> ray;

  // Exact projected area (px^2) of a polygon given at unit scale.
  double proj(const Polygon& unit) const {
    Polygon p;
    for (const Vec3& c : unit) p.push_back(variant.at(c));
    return to_double(ray->projected_area(p));
  }
  ExactPoint project(const Vec3& unit) const { return ray->project(exact3(variant.at(unit))); }
  double area(int face) const { return rep.face_area.count(face) ? rep.face_area.at(face) : 0.0; }
  double perimeter(int face) const { return rep.face_perimeter.count(face) ? rep.face_perimeter.at(face) : 0.0; }
  int regions(int face) const { return rep.face_regions.count(face) ? rep.face_regions.at(face) : 0; }
};

void expect_area(const CaseRun& r, int face, double expected) {
  const double got = face < 0 ? r.rep.background_area : r.area(face);
  const double perimeter = face < 0 ? 0 : r.perimeter(face);
  if (expected == 0) {
    EXPECT_EQ(got, 0) << "face " << face << " should cover nothing";
    EXPECT_EQ(r.regions(face), 0) << "face " << face;
    return;
  }
  EXPECT_NEAR(got, expected, area_tolerance(expected, perimeter))
      << "face " << face << ": relative error " << std::abs(got - expected) / expected;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

void run_case(const std::string& name, const HardScene& h, const std::function<void(const CaseRun&)>& expect) {
  std::optional<CaseRun> unit;
  for (const Variant& v : kVariants) {
    const std::optional<std::string> text = scene_text(h, v);
    if (!text) {
      std::printf("[%s / %s] skipped: the coordinates are not exact doubles there\n", name.c_str(), v.name.c_str());
      continue;
    }
    SCOPED_TRACE(name + " / " + v.name);
    const auto start = std::chrono::steady_clock::now();
    CaseRun r;
    r.variant = v;
    std::vector<std::string> warnings;
    r.scene = scene_from_json(*text, &warnings);
    for (const std::string& w : warnings) std::printf("[%s / %s] warning: %s\n", name.c_str(), v.name.c_str(), w.c_str());
    double map_seconds = 0;
    try {
      r.map = direct_map(r.scene, h.width, h.height, &map_seconds);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "the map failed: " << e.what();
      continue;
    }
    r.ray = std::make_unique<ReferenceRayCast>(r.scene, h.width, h.height);
    r.rep = check_labels(r.map, *r.ray);
    std::printf("[%s / %s] map %.3f s, total %.3f s: %s\n", name.c_str(), v.name.c_str(), map_seconds,
                seconds_since(start), r.rep.summary().c_str());
    EXPECT_TRUE(r.rep.valid) << "check_map: " << r.rep.problem_count << " problems\n" << r.rep.mismatch_text();
    EXPECT_NEAR(r.rep.covered_area, r.rep.screen_area, 1e-9 * r.rep.screen_area);
    EXPECT_NEAR(r.rep.own_covered_area, r.rep.screen_area, 1e-9 * r.rep.screen_area);
    EXPECT_TRUE(r.rep.far.empty()) << "label mismatches inside regions:\n" << r.rep.mismatch_text();
    if (!r.rep.near.empty())
      std::printf("[%s / %s] %zu mismatches within 1e-9 px of a boundary:\n%s", name.c_str(), v.name.c_str(),
                  r.rep.near.size(), r.rep.mismatch_text(5).c_str());
    std::string paths;
    EXPECT_EQ(check_paths(r.map, r.scene, &paths), 0u) << paths;
    expect(r);
    if (unit) {
      const std::string diff = compare_maps(unit->map, r.map, 1e-9);
      EXPECT_EQ(diff, "") << "the map differs from the unit-scale one";
    } else {
      unit = std::move(r);
    }
  }
}

Polygon rect_z(double x0, double y0, double x1, double y1, double z) {
  return {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}};
}

// Area of the intersection of the screen boxes of two polygons whose
// projections are axis-aligned rectangles (planes facing the camera).
double box_overlap(const CaseRun& r, const Polygon& a, const Polygon& b) {
  auto box = [&](const Polygon& p) {
    ET x0 = r.project(p[0]).x, x1 = x0, y0 = r.project(p[0]).y, y1 = y0;
    for (const Vec3& c : p) {
      const ExactPoint s = r.project(c);
      x0 = CGAL::min(x0, s.x), x1 = CGAL::max(x1, s.x), y0 = CGAL::min(y0, s.y), y1 = CGAL::max(y1, s.y);
    }
    return std::array<ET, 4>{x0, y0, x1, y1};
  };
  const auto p = box(a), q = box(b);
  const ET w = CGAL::min(p[2], q[2]) - CGAL::max(p[0], q[0]), h = CGAL::min(p[3], q[3]) - CGAL::max(p[1], q[1]);
  return w > 0 && h > 0 ? to_double(w * h) : 0.0;
}

// --- Coplanar overlapping faces: the lowest source index wins ---------------

TEST(HardCases, CoplanarOverlapLowestIndexWins) {
  HardScene h;
  const Polygon back = rect_z(-1.5, -1.5, 1.5, 1.5, 0);  // reversed below: culled, never seen
  const Polygon low = rect_z(-1, -1, 0.5, 0.5, 0), high = rect_z(-0.5, -0.5, 1, 1, 0);
  const Polygon inner = rect_z(0.625, 0.625, 0.875, 0.875, 0), overlap = rect_z(-0.5, -0.5, 0.5, 0.5, 0);
  h.objects = {{"back", {Polygon(back.rbegin(), back.rend())}, true},
               {"low", {low}},
               {"high", {high}},
               {"inner", {inner}},
               {"low_again", {low}}};
  run_case("coplanar", h, [&](const CaseRun& r) {
    expect_area(r, 0, 0);
    expect_area(r, 1, r.proj(low));
    expect_area(r, 2, r.proj(high) - r.proj(overlap));
    expect_area(r, 3, 0);  // inside `high`, which has the lower index
    expect_area(r, 4, 0);  // an exact copy of `low`
    expect_area(r, -1, double(h.width) * h.height - r.proj(low) - r.proj(high) + r.proj(overlap));
  });
}

// --- Two interpenetrating triangles: split along their common line ---------

TEST(HardCases, InterpenetratingTrianglesSplitAlongTheirLine) {
  HardScene h;
  const Polygon t0 = {{-2, -2, 0}, {2, -2, 0}, {0, 2, 0}};
  // In the plane z = x/2: in front of t0 for x > 0, behind it for x < 0.
  const Polygon t1 = {{-0.5, -0.5, -0.25}, {0.5, -0.5, 0.25}, {0.5, 0.5, 0.25}};
  const Polygon t1_front = {{0, -0.5, 0}, {0.5, -0.5, 0.25}, {0.5, 0.5, 0.25}, {0, 0, 0}};
  h.objects = {{"t0", {t0}}, {"t1", {t1}}};
  run_case("interpenetrating", h, [&](const CaseRun& r) {
    expect_area(r, 1, r.proj(t1_front));
    expect_area(r, 0, r.proj(t0) - r.proj(t1_front));
    EXPECT_EQ(r.regions(0), 1);
    EXPECT_EQ(r.regions(1), 1);
  });
  // Listed the other way round: the same picture, labels swapped.
  h.objects = {{"t1", {t1}}, {"t0", {t0}}};
  run_case("interpenetrating swapped", h, [&](const CaseRun& r) {
    expect_area(r, 0, r.proj(t1_front));
    expect_area(r, 1, r.proj(t0) - r.proj(t1_front));
  });
}

// --- Three cyclically overlapping quads -------------------------------------

HardScene cyclic_scene() {
  HardScene h;
  // Bars each above the next at one end and below the previous at the other:
  // b0 on b1, b1 on b2, b2 on b0.
  h.objects = {{"b0", {{{0, 0, 0}, {8, 0, 1}, {8, 1, 1}, {0, 1, 0}}}},            // z = x/8
               {"b1", {{{6, 0, 0}, {7, 0, 0}, {7, 8, 1}, {6, 8, 1}}}},            // z = y/8
               {"b2", {{{0, 0, 0.875}, {1, 0, 0.875}, {7, 7, 0}, {6, 7, 0}}}}};  // z = (7 - y)/8
  return h;
}

TEST(HardCases, CyclicOverlapOrthographicExactAreas) {
  HardScene h = cyclic_scene();
  h.ortho = true;
  h.eye = {3.5, 3.5, 10};
  h.look_at = {3.5, 3.5, 0};
  h.view_height = 16;  // t = 8: 16 px per unit, 256 px^2 per unit^2
  h.width = h.height = 256;
  run_case("cyclic orthographic", h, [&](const CaseRun& r) {
    // Hidden: b1 under b0 on [6,7]x[0,1] (1), b2 under b1 where x >= 6
    // (a triangle of 7/12), b0 under b2 where y <= 1 (1).
    expect_area(r, 0, 7 * 256.0);
    expect_area(r, 1, 7 * 256.0);
    expect_area(r, 2, 77.0 / 12 * 256);
    // b2 cuts b0 across: a corner triangle (0,0) (0,1) (6/7,1) of b0 stays
    // visible on its left.
    EXPECT_EQ(r.regions(0), 2);
    EXPECT_EQ(r.regions(1), 1);
    EXPECT_EQ(r.regions(2), 1);
  });
}

TEST(HardCases, CyclicOverlapPerspectiveEachVisibleInPart) {
  HardScene h = cyclic_scene();
  h.eye = {3.5, 3.5, 12};
  h.look_at = {3.5, 3.5, 0};
  run_case("cyclic perspective", h, [&](const CaseRun& r) {
    for (int f = 0; f < 3; ++f) {
      const double full = r.proj(h.objects[f].polygons[0]);
      EXPECT_GT(r.area(f), 0.05 * full) << f;
      EXPECT_LT(r.area(f), 0.95 * full) << f;
      EXPECT_EQ(r.regions(f), f == 0 ? 2 : 1) << f;
    }
  });
}

// --- The eye in the plane of a face ------------------------------------------

TEST(HardCases, EyeInThePlaneOfAFaceCoversNothing) {
  HardScene h;
  const Polygon backdrop = rect_z(-3, -3, 3, 3, -2);
  h.objects = {{"backdrop", {backdrop}},
               {"edge_on", {{{-1, 0, -1}, {1, 0, -1}, {1, 0, 1}, {-1, 0, 1}}}},       // plane y = 0
               {"edge_on_through", {{{0, -1, -1}, {0, 1, -1}, {0, 0, 6}}}}};          // plane x = 0, behind the eye too
  run_case("eye in plane", h, [&](const CaseRun& r) {
    expect_area(r, 0, r.proj(backdrop));
    expect_area(r, 1, 0);
    expect_area(r, 2, 0);
    EXPECT_EQ(r.regions(0), 1);  // not cut by the edge-on faces
  });
}

// --- Faces crossing the plane of the eye: the near-plane cut ---------------

TEST(HardCases, FacesCrossingTheEyePlaneAreCutByTheNearPlane) {
  HardScene h;
  h.near = 1;  // the near plane is z = 3 in the scene
  const Polygon tilted = {{-0.5, -0.5, 3.5}, {0.5, -0.5, 3.5}, {0.5, 0.5, 2.5}, {-0.5, 0.5, 2.5}};
  const Polygon tilted_front = {{-0.5, 0, 3}, {0.5, 0, 3}, {0.5, 0.5, 2.5}, {-0.5, 0.5, 2.5}};
  const Polygon behind = rect_z(-1, -1, 1, 1, 6);
  h.objects = {{"floor", {{{-4, -1, -8}, {4, -1, -8}, {4, -1, 8}, {-4, -1, 8}}}},
               {"wall", {{{1.5, -1, -8}, {1.5, 2, -8}, {1.5, 2, 8}, {1.5, -1, 8}}}},
               {"tilted", {tilted}},
               {"behind", {behind}}};
  run_case("near plane", h, [&](const CaseRun& r) {
    expect_area(r, 2, r.proj(tilted_front));
    EXPECT_EQ(r.proj(tilted), r.proj(tilted_front));  // the oracle's own clipping agrees
    expect_area(r, 3, 0);
    EXPECT_GT(r.area(0), 0);
    EXPECT_GT(r.area(1), 0);
  });
}

// --- Slivers of aspect ratio 1e6 ---------------------------------------------

TEST(HardCases, SliversOfAspectRatioAMillion) {
  HardScene h;
  const double w = 0x1p-20;
  const Polygon backdrop = rect_z(-2, -2, 2, 2, -1);
  const Polygon horizontal = rect_z(-1, 0, 1, w, 0.25);  // 2 x 2^-20: 2.1e6
  const Polygon vertical = rect_z(0, -1, w, 1, 0.125);   // under `horizontal` where they cross
  const Polygon needle = {{-1.125, -0.5, 0.0625}, {-0.125, -0.5, 0.0625}, {-0.125, -0.5 + w, 0.0625}};
  h.objects = {{"backdrop", {backdrop}}, {"h", {horizontal}}, {"v", {vertical}}, {"needle", {needle}}};
  run_case("slivers", h, [&](const CaseRun& r) {
    const double crossing = box_overlap(r, horizontal, vertical);
    EXPECT_GT(crossing, 0);
    expect_area(r, 1, r.proj(horizontal));
    expect_area(r, 2, r.proj(vertical) - crossing);
    expect_area(r, 3, r.proj(needle));
    expect_area(r, 0, r.proj(backdrop) - r.proj(horizontal) - r.proj(vertical) + crossing - r.proj(needle));
    EXPECT_EQ(r.regions(1), 1);
    EXPECT_EQ(r.regions(2), 2);  // cut in two by `horizontal`
    EXPECT_EQ(r.regions(3), 1);
  });
}

// --- A fan of 1000 triangles around one vertex ------------------------------

TEST(HardCases, FanOfAThousandTriangles) {
  HardScene h;
  const int n = 1000;
  auto plane = [](double x, double y) { return Vec3(x, y, x / 4 + y / 8); };
  std::vector<Vec3> rim;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n;
    rim.push_back(plane(std::round(std::cos(a) * 0x1p28) * 0x1p-28, std::round(std::sin(a) * 0x1p28) * 0x1p-28));
  }
  HardObject fan{"fan", {}};
  for (int k = 0; k < n; ++k) fan.polygons.push_back({plane(0, 0), rim[k], rim[(k + 1) % n]});
  h.objects = {fan};
  run_case("fan", h, [&](const CaseRun& r) {
    double total = 0;
    int wrong_regions = 0;
    for (int k = 0; k < n; ++k) {
      const double a = r.proj(fan.polygons[k]);
      total += a;
      expect_area(r, k, a);
      if (r.regions(k) != 1) ++wrong_regions;
    }
    EXPECT_EQ(wrong_regions, 0);
    expect_area(r, -1, double(h.width) * h.height - total);
    EXPECT_EQ(r.rep.background_regions, 1);
  });
}

// --- T-junctions -------------------------------------------------------------

TEST(HardCases, TJunctions) {
  HardScene h;
  const Polygon backdrop = rect_z(-2, -2, 2, 2, -1);
  const Polygon b = rect_z(-1, -1, 1, 0, 0), c = rect_z(-1, 0, 0, 1, 0), d = rect_z(0, 0, 1, 1, 0);
  // c and d end on the middle of b's top edge; a triangle f has a vertex on
  // the middle of d's right edge; a quad e in front overlaps c.
  const Polygon e = rect_z(-0.75, 0.5, -0.25, 1.25, 0.5);
  const Polygon f = {{1, 0.5, 0}, {1.5, 0.25, 0}, {1.5, 0.75, 0}};
  h.objects = {{"backdrop", {backdrop}}, {"tiles", {b, c, d}}, {"e", {e}}, {"f", {f}}};
  run_case("t-junctions", h, [&](const CaseRun& r) {
    const double ec = box_overlap(r, e, c);
    EXPECT_GT(ec, 0);
    expect_area(r, 1, r.proj(b));
    expect_area(r, 2, r.proj(c) - ec);
    expect_area(r, 3, r.proj(d));
    expect_area(r, 4, r.proj(e));
    expect_area(r, 5, r.proj(f));
    for (int k = 1; k <= 5; ++k) EXPECT_EQ(r.regions(k), 1) << k;
    const double covered = r.proj(b) + r.proj(c) + r.proj(d) + r.proj(e) - ec + r.proj(f);
    expect_area(r, 0, r.proj(backdrop) - covered);
  });
}

// --- Nearly collinear projected edges ---------------------------------------

TEST(HardCases, NearlyCollinearProjectedEdges) {
  HardScene h;
  h.ortho = true;
  h.eye = {1, 0.5, 5};
  h.look_at = {1, 0.5, 0};
  h.view_height = 8;  // 32 px per unit
  h.width = h.height = 256;
  const double d = 0x1p-40;  // B's left edge crosses A's right edge at an angle of 2^-40
  const Polygon a = rect_z(0, 0, 1, 1, 0);
  const Polygon b = {{1 - d, -1, -1}, {3, -1, -1}, {3, 2, -1}, {1 + d, 2, -1}};
  // Two triangles sharing a vertex, edges from it 2^-38 apart at the far end
  // (directions differing by 1.2e-12).
  const double e = 0x1p-38;
  const Polygon ta = {{-2, 1.5, 0}, {-0.5, 1.5, 0}, {-0.5, 1.75, 0}};
  const Polygon tb = {{-2, 1.5, 0}, {-0.5, 1.25, 0}, {-0.5, 1.5 - e, 0}};
  h.objects = {{"a", {a}}, {"b", {b}}, {"ta", {ta}}, {"tb", {tb}}};
  run_case("nearly collinear", h, [&](const CaseRun& r) {
    const double px2 = 32.0 * 32.0;
    expect_area(r, 0, 1 * px2);
    expect_area(r, 1, (6 - d / 12) * px2);
    expect_area(r, 2, 0.1875 * px2);
    expect_area(r, 3, (0.25 - e) * 0.75 * px2);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(r.regions(k), 1) << k;
  });
}

// --- Hairline gaps between tiles (1e-9 px) ----------------------------------

TEST(HardCases, HairlineGapsBetweenTiles) {
  HardScene h;
  h.ortho = true;
  h.eye = {1, 1, 5};
  h.look_at = {1, 1, 0};
  h.view_height = 8;  // 32 px per unit: the gap 2^-35 is 2^-30 px = 9.3e-10 px
  h.width = h.height = 256;
  const double g = 0x1p-35;
  HardObject tiles{"tiles", {}};
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) tiles.polygons.push_back(rect_z(i / 2.0, j / 2.0, (i + 1) / 2.0 - g, (j + 1) / 2.0 - g, 0));
  h.objects = {{"backdrop", {rect_z(-1, -1, 3, 3, -1)}}, tiles};
  run_case("hairline gaps", h, [&](const CaseRun& r) {
    const double tile = (0.5 - g) * (0.5 - g) * 1024;
    for (int k = 1; k <= 16; ++k) {
      expect_area(r, k, tile);
      EXPECT_EQ(r.regions(k), 1) << k;
    }
    expect_area(r, 0, 16 * 1024 - 16 * tile);
    EXPECT_EQ(r.regions(0), 1);  // the gaps connect to the rest of the backdrop
    // The backdrop is seen exactly in the middle of a gap.
    const ExactPoint mid = r.project({0.5 - g / 2, 0.75, 0});
    EXPECT_EQ(r.ray->cast(mid), 0);
  });
}

// --- An orthographic view ----------------------------------------------------

TEST(HardCases, OrthographicBox) {
  HardScene h;
  h.ortho = true;
  h.eye = {4, 3, 5};
  h.look_at = {0, 0, 0};
  h.view_height = 4;
  const double s = 0.5;
  // Outward quads of the cube [-1/2, 1/2]^3 (culled), a floor under it that
  // reaches behind the eye, and a quad wholly behind the eye.
  HardObject box{"box", {}, true};
  box.polygons = {{{s, -s, -s}, {s, s, -s}, {s, s, s}, {s, -s, s}},      // +x
                  {{-s, -s, -s}, {-s, -s, s}, {-s, s, s}, {-s, s, -s}},  // -x
                  {{-s, s, -s}, {-s, s, s}, {s, s, s}, {s, s, -s}},      // +y
                  {{-s, -s, -s}, {s, -s, -s}, {s, -s, s}, {-s, -s, s}},  // -y
                  {{-s, -s, s}, {s, -s, s}, {s, s, s}, {-s, s, s}},      // +z
                  {{-s, -s, -s}, {-s, s, -s}, {s, s, -s}, {s, -s, -s}}}; // -z
  h.objects = {box,
               {"floor", {{{-3, -s, -3}, {-3, -s, 12}, {3, -s, 12}, {3, -s, -3}}}},
               {"behind", {rect_z(6, 4, 10, 8, 10)}}};
  run_case("orthographic", h, [&](const CaseRun& r) {
    const ContractFrame& c = r.ray->frame();
    const double a = double(h.width) / h.height;
    const double px2 = h.width / (2 * c.t * a) * (h.height / (2 * c.t));  // px^2 per unit^2 facing the view
    const Vec3 normals[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (int k = 0; k < 6; ++k) {
      const double facing = -glm::dot(normals[k], c.f);
      const double expected = facing > 0 ? (2 * s) * (2 * s) * r.variant.scale * r.variant.scale * facing * px2 : 0;
      SCOPED_TRACE("box face " + std::to_string(k));
      if (expected == 0)
        expect_area(r, k, 0);
      else
        EXPECT_NEAR(r.area(k), expected, std::max(1e-9 * expected, r.perimeter(k) * kSnapGrid));
    }
    EXPECT_GT(r.area(6), 0);
    expect_area(r, 7, 0);
  });
}

// --- A concave polygon -------------------------------------------------------

const Polygon kU = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {0.5, 1, 0}, {0.5, -0.5, 0}, {-0.5, -0.5, 0}, {-0.5, 1, 0}, {-1, 1, 0}};

TEST(HardCases, ConcavePolygonsAreOneRegionWithoutConstructionEdges) {
  HardScene h;
  const Polygon backdrop = rect_z(-4, -4, 4, 4, -1);  // beyond the screen
  // A comb of 6 teeth (24 corners) beside the U.
  Polygon comb = {{1.25, -1, 0}, {2.625, -1, 0}};
  for (int k = 5; k >= 0; --k) {
    const double x0 = 1.25 + 0.25 * k, x1 = x0 + 0.125;
    comb.push_back({x1, 1, 0});
    comb.push_back({x0, 1, 0});
    if (k > 0) {
      comb.push_back({x0, -0.75, 0});
      comb.push_back({x0 - 0.125, -0.75, 0});
    }
  }
  h.objects = {{"backdrop", {backdrop}}, {"u", {kU}}, {"comb", {comb}}};
  run_case("concave", h, [&](const CaseRun& r) {
    expect_area(r, 1, r.proj(kU));
    expect_area(r, 2, r.proj(comb));
    expect_area(r, 0, r.proj(backdrop) - r.proj(kU) - r.proj(comb));
    ASSERT_EQ(r.regions(1), 1);
    ASSERT_EQ(r.regions(2), 1);
    for (const Region& g : r.map.regions) {
      if (g.path.empty() || g.path[0].face == 0) continue;
      EXPECT_EQ(g.rings.size(), 1u) << "face " << g.path[0].face;
      EXPECT_EQ(g.rings[0].size(), g.path[0].face == 1 ? kU.size() : comb.size())
          << "face " << g.path[0].face << ": construction vertices on the ring?";
    }
  });
}

TEST(HardCases, ConcavePolygonOccludedIntoTwoParts) {
  HardScene h;
  const Polygon backdrop = rect_z(-3, -3, 3, 3, -1);
  // At z = 1/2 (7/8 of the scale of z = 0 on screen) a bar hiding the U's
  // base and the bottom of its prongs: what shows of z = 0 behind it is
  // y in [-1.0625, -0.375].
  const Polygon bar = rect_z(-0.9296875, -0.9296875, 0.9296875, -0.328125, 0.5);
  const Polygon left = rect_z(-1, -0.375, -0.5, 1, 0), right = rect_z(0.5, -0.375, 1, 1, 0);
  h.objects = {{"backdrop", {backdrop}}, {"u", {kU}}, {"bar", {bar}}};
  run_case("concave occluded", h, [&](const CaseRun& r) {
    expect_area(r, 1, r.proj(left) + r.proj(right));
    expect_area(r, 2, r.proj(bar));
    EXPECT_EQ(r.regions(1), 2);  // one region per visible connected part
    EXPECT_EQ(r.regions(2), 1);
  });
}

// --- Found by the stability suite ---------------------------------------------

// A triangle through a floor, a backdrop behind both that the floor also
// crosses: the part of the triangle under the floor is hidden. (The image
// map once inserted the two depth-split lines one after the other and cut
// the second one short: 8.6 px^2 of the triangle showed under the floor.)
TEST(HardCases, TriangleThroughAFloorOverABackdrop) {
  HardScene h;
  h.eye = {0, 0, 6};
  h.fov = 90;
  h.width = 96;
  h.height = 72;
  h.near = 0.5;
  const Polygon triangle = {{1, -1.75, 0.25}, {2, -1.75, 0.25}, {2, -0.75, 0.25}};
  const Polygon above = {{1.25, -1.5, 0.25}, {2, -1.5, 0.25}, {2, -0.75, 0.25}};  // its part above y = -1.5
  h.objects = {{"backdrop", {rect_z(-8, -8, 8, 8, -2.5)}},
               {"triangle", {triangle}},
               {"floor", {{{-4, -1.5, -6}, {4, -1.5, -6}, {4, -1.5, 4}, {-4, -1.5, 4}}}}};
  run_case("triangle through a floor", h, [&](const CaseRun& r) {
    expect_area(r, 1, r.proj(above));
    EXPECT_EQ(r.regions(1), 1);
  });
}

// subnormal-arrangement-assertion (known_failures.json, "bugs"): one corner
// the smallest subnormal above the plane y = 0, which holds the eye: the
// projection was a sliver about 1e-322 px thick on which CGAL's segment
// traits asserted; the loader now flushes subnormals to 0 (the polygon is
// then degenerate and dropped).
TEST(HardCases, SubnormalOffTheEyePlane) {
  HardScene h;
  h.eye = {0, 0, 6};
  h.fov = 30;
  h.width = 160;
  h.height = 120;
  h.near = 0.015625;
  const double tiny = std::nextafter(0.0, 1.0);
  h.objects = {{"sliver", {{{2.125, 0, 0}, {2.5, tiny, 0.375}, {2.125, 0, 0.375}}}}};
  run_case("subnormal", h, [&](const CaseRun& r) { EXPECT_LE(r.area(0), 1e-9); });
}

// The cause, in CGAL 5.5 alone: two Epeck lines through a common point,
// almost parallel (their determinant is 3.5e-323, a subnormal), have no
// intersection according to CGAL::intersection. The interval filter
// divides by an interval of subnormals, overflows, takes the infinite
// point for "no intersection", and the lazy kernel trusts it without an
// exact check. Arr_segment_traits_2 then asserts that two segments which
// meet have intersecting lines.
TEST(HardCases, DISABLED_CgalIntersectsLinesWithASubnormalDeterminant) {
  using K = CGAL::Epeck;
  const ET x = ET(384480725473170800.0) / ET(2413471766374059.0);  // a screen x where the image map failed
  const ET tiny = ET(1e-322) / 3;                                 // not a double
  const K::Point_2 b(EFT(x), 60), a(160, 60), c(160, EFT(ET(60) - tiny));
  const K::Line_2 ab(a, b), bc(b, c);
  ASSERT_NE(CGAL::exact(ab.a()) * CGAL::exact(bc.b()) - CGAL::exact(bc.a()) * CGAL::exact(ab.b()), 0);
  EXPECT_TRUE(bool(CGAL::intersection(ab, bc)));
}

// --- Slivers thinner than the written map's grid ----------------------------

// Coplanar tiles, tilted, with gaps of 1e-12 (about 1e-10 px) in front of a
// back face: the back face seen through the gaps makes regions thinner
// than the 2^-32 px snap-rounding grid, which rounded to rings of zero or
// negative shoelace area (issue 13, item 6). They join a neighbour first:
// the written map is valid, and every ring's plain shoelace sum in doubles
// has the contract's sign.
TEST(HardCases, SliversThinnerThanTheGridJoinANeighbour) {
  std::string tiles;
  const double c = std::cos(0.5), s = std::sin(0.5), gap = 1e-12;
  const auto corner = [&](double x, double y) {
    char text[128];
    std::snprintf(text, sizeof text, "[%.17g, %.17g, %.17g]", c * x - s * y, s * x + c * y, 0.5 + 0.1 * x);
    return std::string(text);
  };
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j) {
      const double x0 = i * 0.08 - 0.5, x1 = x0 + 0.08 - gap, y0 = j * 0.08 - 0.5, y1 = y0 + 0.08 - gap;
      tiles += std::string(tiles.empty() ? "" : ", ") + "[" + corner(x0, y0) + ", " + corner(x1, y0) + ", " +
               corner(x1, y1) + ", " + corner(x0, y1) + "]";
    }
  const Scene scene = scene_from_json(
      R"({"camera": {"eye": [0.3, 0.2, 5], "look_at": [0, 0, 0], "fov_y_deg": 30, "width": 320, "height": 240},
          "materials": {"a": {"color": [1, 0, 0]}, "b": {"color": [0, 0, 1]}},
          "objects": [{"name": "tiles", "material": "a", "polygons": [)" +
      tiles + R"(]}, {"name": "back", "material": "b", "polygons": [[[-2, -2, 0], [2, -2, 0], [2, 2, 0], [-2, 2, 0]]]}]})");
  const MapData map = direct_map(scene, 320, 240);
  std::map<std::string, double> stats(map.stats.begin(), map.stats.end());
  EXPECT_GT(stats.at("slivers_absorbed"), 50);
  const MapCheckReport report = check_map(map);
  EXPECT_TRUE(report.valid) << (report.problems.empty() ? "" : report.problems.front());
  for (const Region& r : map.regions)
    for (std::size_t k = 0; k < r.rings.size(); ++k) {
      double twice = 0;
      const Ring& ring = r.rings[k];
      for (std::size_t i = 0; i < ring.size(); ++i)
        twice += ring[i].x * ring[(i + 1) % ring.size()].y - ring[(i + 1) % ring.size()].x * ring[i].y;
      EXPECT_TRUE(k == 0 ? twice > 0 : twice < 0) << "region " << r.id << " ring " << k << ": " << twice / 2;
    }
}

}  // namespace
}  // namespace faisceau
