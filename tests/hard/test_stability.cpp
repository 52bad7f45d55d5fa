// The numerical stability suite: seeded near-degenerate scenes
// (hard/degenerate_scenes.h; half of them lit), each through the direct
// map and every check of hard/seed_check.h (shadows against the exact
// tracer where there are lights); in batches so that ctest -j2 spreads
// them. Seeds known to fail (hard/known_failures.json, with the bug each
// shows and its minimized scene) are reported but not counted while their
// bug is open; each is a regression test, skipped until its bug is fixed.
#include <gtest/gtest.h>

#include <cctype>
#include <chrono>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "gmap/map_file.h"
#include "hard/degenerate_scenes.h"
#include "hard/seed_check.h"
#include "support/reference_map_checks.h"
#include "support/reference_ray_cast.h"
#include "support/test_support.h"

namespace faisceau::hard {
namespace {

constexpr int kBatches = 10;
constexpr int kSeedsPerBatch = 100;

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

struct KnownFailure {
  std::uint64_t seed = 0;
  std::string bug, name;  // the bug's key in the file's "bugs", the minimized configuration
  std::string failure;    // how the bug shows: the first line of SeedResult::failure
  std::string minimized;  // scene JSON
  bool fixed = false;     // its bug has a "fixed" entry: a regression test that must pass
};

void PrintTo(const KnownFailure& k, std::ostream* out) { *out << "seed " << k.seed << " (" << k.bug << ")"; }

// hard/known_failures.json (next to this file; data/ is its sibling).
const std::vector<KnownFailure>& known_failures() {
  static const std::vector<KnownFailure> list = [] {
    const nlohmann::json file = nlohmann::json::parse(test::read_file(test::data_path("../tests/hard/known_failures.json")));
    std::vector<KnownFailure> out;
    for (const nlohmann::json& f : file.at("failures")) {
      const std::string bug = f.at("bug");
      if (!file.at("bugs").contains(bug)) throw std::runtime_error("known_failures.json: unknown bug " + bug);
      const nlohmann::json& about = file.at("bugs").at(bug);
      out.push_back({f.at("seed"), bug, f.at("name"), about.at("failure"), f.at("scene").dump(), about.contains("fixed")});
    }
    return out;
  }();
  return list;
}

// The seed's entry while its bug is not fixed.
const KnownFailure* known_failure(std::uint64_t seed) {
  for (const KnownFailure& k : known_failures())
    if (k.seed == seed && !k.fixed) return &k;
  return nullptr;
}

class StabilitySeeds : public testing::TestWithParam<int> {};

TEST_P(StabilitySeeds, MapIsValidPartitionsTheScreenAndAgreesWithTheRayCastAndTheTracer) {
  const auto start = std::chrono::steady_clock::now();
  const std::uint64_t first = 1 + std::uint64_t(GetParam()) * kSeedsPerBatch;
  DegeneracyCount degenerate;
  std::size_t failed = 0, known = 0, regions = 0, points = 0, polygons = 0, dropped = 0, boundary = 0;
  std::size_t lit_seeds = 0, lit_passed = 0, shadow_points = 0, shadowed = 0;
  double map_seconds = 0, shadow_seconds = 0;
  for (std::uint64_t seed = first; seed < first + kSeedsPerBatch; ++seed) {
    const SeedResult r = check_seed(seed);
    degenerate += r.degeneracies;
    regions += r.regions;
    points += r.label_points;
    polygons += r.polygons;
    dropped += r.dropped;
    boundary += r.boundary_mismatches;
    map_seconds += r.map_seconds;
    shadow_seconds += r.shadow_seconds;
    if (r.lights) {
      ++lit_seeds;
      lit_passed += r.ok();
      shadow_points += r.shadow_points;
      shadowed += r.shadowed;
    }
    const KnownFailure* k = known_failure(seed);
    if (k && r.ok()) {
      std::printf("seed %llu, listed as failing (%s), passes now: drop it from known_failures.json if its "
                  "minimized scene passes too\n", (unsigned long long)seed, k->bug.c_str());
    } else if (k && r.failure.compare(0, k->failure.size(), k->failure) == 0) {
      ++known;
    } else if (!r.ok()) {  // a new failure, or a known seed failing in a new way
      ++failed;
      ADD_FAILURE() << r.name << ":\n" << r.failure << "--- scene ---\n" << r.json;
    }
  }
  std::printf(
      "seeds %llu..%llu: %zu failed, %zu known failures; %zu polygons (%zu dropped as degenerate), %zu regions, %zu label points "
      "(%zu mismatches within 1e-9 px of a boundary); exactly degenerate predicates: collinear %zu of %zu, "
      "coplanar %zu of %zu, edge-on faces %zu; %zu seeds with lights (%zu passed), %zu shadow points (%zu lights "
      "shadowed), lights on a face's plane %zu, on an edge's line %zu, above a corner %zu; maps %.1f s, shadow "
      "checks %.1f s, total %.1f s\n",
      (unsigned long long)first, (unsigned long long)(first + kSeedsPerBatch - 1), failed, known, polygons, dropped,
      regions, points, boundary, degenerate.collinear, degenerate.collinear_tested, degenerate.coplanar,
      degenerate.coplanar_tested, degenerate.edge_on, lit_seeds, lit_passed, shadow_points, shadowed,
      degenerate.light_coplanar, degenerate.light_collinear, degenerate.light_above, map_seconds, shadow_seconds,
      seconds_since(start));
  // The generator does make exact degeneracies, of every kind counted.
  EXPECT_GT(degenerate.collinear, 0u);
  EXPECT_GT(degenerate.coplanar, 0u);
  EXPECT_GT(degenerate.edge_on, 0u);
  EXPECT_GT(degenerate.light_coplanar, 0u);
  EXPECT_GT(degenerate.light_collinear, 0u);
  EXPECT_GT(degenerate.light_above, 0u);
  // Half the seeds are lit (the odd ones), and their shadows were checked.
  EXPECT_EQ(lit_seeds, std::size_t(kSeedsPerBatch / 2));
  EXPECT_GT(shadowed, 0u);
}

INSTANTIATE_TEST_SUITE_P(Batch, StabilitySeeds, testing::Range(0, kBatches));

// The eye's view is painted in tiles on every thread: the same written map,
// byte for byte but for its stats, on one thread and on two, on the
// suite's near-degenerate scenes (huge and tiny coordinates, slivers, fans,
// coplanar faces, edges on the tiles' sides), lit or not. (Checked on 800
// seeds when written; 80 here.)
TEST(StabilityThreads, TheMapIsTheSameOnOneThreadAndTwo) {
  const auto written = [](const Scene& scene, int threads) {
    try {
      MapData map = reference::direct_map(scene, scene.camera.width, scene.camera.height, nullptr, Kernel::exact,
                                          threads);
      map.stats.clear();
      std::ostringstream out;
      write_map_json(map, out);
      return out.str();
    } catch (const std::exception& e) {
      return std::string("failed: ") + e.what();
    }
  };
  std::size_t compared = 0;
  for (std::uint64_t seed = 1; seed <= 80; ++seed) {
    const DegenerateScene d = degenerate_scene(seed);
    const Scene scene = reference::scene_from_json(scene_json(d.scene));
    const std::string one = written(scene, 1);
    EXPECT_EQ(one, written(scene, 2)) << "seed " << seed << " (" << d.name << ")";
    compared += one.rfind("failed", 0) != 0;
  }
  EXPECT_GE(compared, 70u);
}

TEST(DegenerateScenes, SameSeedSameSceneOtherSeedOtherScene) {
  const DegenerateScene a = degenerate_scene(17), b = degenerate_scene(17), c = degenerate_scene(18);
  EXPECT_EQ(scene_json(a.scene), scene_json(b.scene));
  EXPECT_EQ(a.name, b.name);
  EXPECT_NE(scene_json(a.scene), scene_json(c.scene));
  EXPECT_GE(a.scene.polygon_count(), 4u);
  EXPECT_LE(a.scene.polygon_count(), 41u + kConcaveBudget);  // up to 40, the backdrop, the concave configuration
}

// The odd seeds have one or two lights, the even ones none; about half
// the seeds have a concave configuration, each with a face that is not
// convex (that every face is exactly planar, each seed's check tells).
TEST(DegenerateScenes, OddSeedsAreLitAndHalfHaveConcaveFaces) {
  std::size_t concave_seeds = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const DegenerateScene d = degenerate_scene(seed);
    EXPECT_EQ(has_lights(seed), seed % 2 == 1);
    EXPECT_EQ(d.scene.lights.empty(), !has_lights(seed)) << seed;
    EXPECT_LE(d.scene.lights.size(), 2u);
    EXPECT_EQ(d.name.find("lights(") != std::string::npos, has_lights(seed));
    bool concave = false;
    for (const HardObject& o : d.scene.objects) {
      if (o.name.rfind("concave", 0) != 0) continue;
      concave = true;
      // A reflex corner: the turn there against the polygon's orientation.
      bool reflex = false;
      for (const Polygon& p : o.polygons) {
        Vec3 sum(0, 0, 0);  // the fan's normal, relative to a corner (the scene may be far from 0)
        for (std::size_t k = 1; k + 1 < p.size(); ++k) sum += glm::cross(p[k] - p[0], p[k + 1] - p[0]);
        for (std::size_t k = 0; k < p.size(); ++k) {
          const Vec3 &a = p[k], &b = p[(k + 1) % p.size()], &c = p[(k + 2) % p.size()];
          reflex |= glm::dot(glm::cross(b - a, c - b), sum) < 0;
        }
      }
      EXPECT_TRUE(reflex) << "seed " << seed << ": " << o.name;
    }
    concave_seeds += concave;
    EXPECT_EQ(d.name.find("concave(") != std::string::npos, concave);
  }
  EXPECT_GT(concave_seeds, 70u);  // 100 expected; 70 is 4 standard deviations below
  EXPECT_LT(concave_seeds, 130u);
}

// Counts worked out by hand on a small orthographic scene (the projection
// is then (x, y) up to an exact affine map): a square Q, a triangle T on
// its right edge, a triangle U at z = -1 with a corner on the line of Q's
// bottom edge, and a triangle V in the plane y = 2, seen edge-on.
TEST(DegenerateScenes, CountsExactlyDegeneratePredicates) {
  HardScene h;
  h.ortho = true;
  h.eye = {0, 0, 4};
  h.view_height = 8;
  h.width = 64;
  h.height = 48;
  h.objects = {{"Q", {{{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}}}},
               {"T", {{{1, -1, 0}, {2, 0, 0}, {1, 1, 0}}}},
               {"U", {{{0, -1, -1}, {0.5, -2, -1}, {-0.5, -2, -1}}}},
               {"V", {{{-1, 2, 0}, {1, 2, 0}, {0, 2, -1}}}}};
  h.lights = {{1, 3, 0}};
  const Scene scene = reference::scene_from_json(scene_json(h));
  const reference::ReferenceRayCast ray(scene, h.width, h.height);
  const DegeneracyCount c = count_degeneracies(scene, ray);
  // Collinear (edge: vertices on its line): Q bottom: (0,-1); U's edge
  // y = -2x - 1: (-1,1); U's edge y = 2x - 1: (1,1); V's three edges on
  // y = 2: the third corner each; Q left x = -1: (-1,2); Q right x = 1:
  // (1,2); T's edge y = 2 - x: (0,2).
  EXPECT_EQ(c.collinear, 9u);
  // 11 distinct points, 12 distinct edges (Q and T share one), each
  // against the 9 points not its ends.
  EXPECT_EQ(c.collinear_tested, 12u * 9);
  // Coplanar (face: points on its plane): Q (z = 0): (2,0,0), (-1,2,0),
  // (1,2,0); T: (-1,-1,0), (-1,1,0), (-1,2,0), (1,2,0); U (z = -1):
  // (0,2,-1).
  EXPECT_EQ(c.coplanar, 8u);
  EXPECT_EQ(c.coplanar_tested, 7u + 8 + 8 + 8);  // each face against the points not its corners
  EXPECT_EQ(c.edge_on, 1u);  // V
  // The light (1, 3, 0): in the plane z = 0 of Q and T, on the line x = 1
  // of their shared edge, and two coordinates (x, z) equal to those of
  // (1, -1, 0), (1, 1, 0) and (1, 2, 0).
  EXPECT_EQ(c.light_coplanar, 2u);
  EXPECT_EQ(c.light_collinear, 1u);
  EXPECT_EQ(c.light_above, 3u);
}

// --- Regressions: the known failures, one test per seed ----------------------

class KnownFailures : public testing::TestWithParam<KnownFailure> {};

TEST_P(KnownFailures, SeedAndItsMinimizedScenePass) {
  const KnownFailure& k = GetParam();
  if (!k.fixed) GTEST_SKIP() << "known bug, not fixed yet: " << k.bug;
  const SeedResult seed = check_seed(k.seed);
  EXPECT_TRUE(seed.ok()) << seed.name << ":\n" << seed.failure;
  const SeedResult minimized = check_scene_json(k.minimized, "seed " + std::to_string(k.seed) + " minimized");
  EXPECT_TRUE(minimized.ok()) << minimized.failure << "--- scene ---\n" << minimized.json;
}

// Each seed showed a bug, named in its test name and described in
// known_failures.json's "bugs"; skipped until that bug is fixed.
INSTANTIATE_TEST_SUITE_P(Regression, KnownFailures, testing::ValuesIn(known_failures()),
                         [](const testing::TestParamInfo<KnownFailure>& info) {
                           std::string name = "seed" + std::to_string(info.param.seed) + "_" + info.param.bug + "_" +
                                              info.param.name;
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

TEST(KnownFailures, ListIsSortedAndWithinTheSuitesSeeds) {
  std::uint64_t previous = 0;
  for (const KnownFailure& k : known_failures()) {
    EXPECT_GT(k.seed, previous);
    EXPECT_LE(k.seed, std::uint64_t(kBatches) * kSeedsPerBatch);
    previous = k.seed;
  }
}

}  // namespace
}  // namespace faisceau::hard
