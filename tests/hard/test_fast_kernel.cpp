// The stability suite has teeth (issue 6, item 4): the fast kernel, outside
// the contract (constructions rounded to doubles, visibility/kernel.h),
// fails seeds and hard cases that the exact kernel passes, under the very
// checks of hard/seed_check.h, while its maps stay valid planar maps that
// partition the screen.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "hard/degenerate_scenes.h"
#include "hard/hard_scene.h"
#include "hard/seed_check.h"
#include "support/test_support.h"

namespace faisceau::hard {
namespace {

constexpr std::uint64_t kSeeds = 1000;  // the stability suite's seeds, 1..1000

// The first line of a failure report.
std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

// The seed's scene without its lights, as every seed was before some had
// lights: this test is about the direct map, whose validity the fast
// kernel keeps; with lights, its rounded constructions make the shadow
// pass fail on many seeds (fuzz_hard --fast-kernel shows them).
SeedResult check_unlit_seed(std::uint64_t seed, Kernel kernel) {
  DegenerateScene d = degenerate_scene(seed);
  d.scene.lights.clear();
  SeedResult r = check_scene_json(scene_json(d.scene), "seed " + std::to_string(seed) + " unlit (" + d.name + ")", kernel);
  r.seed = seed;
  return r;
}

TEST(FastKernel, FailsSeedsTheExactKernelPassesWithValidMaps) {
  std::size_t fast_failed = 0, exact_failed = 0;
  std::vector<std::string> caught;  // "seed: what failed", seeds the exact kernel passes
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const SeedResult fast = check_unlit_seed(seed, Kernel::fast);
    EXPECT_TRUE(fast.valid_partition) << fast.name << ", fast kernel:\n" << fast.failure;
    if (fast.ok()) continue;
    ++fast_failed;
    // Only the seeds the fast kernel fails need the exact map here: the
    // stability suite checks every seed with it.
    if (!check_unlit_seed(seed, Kernel::exact).ok()) {
      ++exact_failed;
      continue;
    }
    caught.push_back(std::to_string(seed) + ": " + first_line(fast.failure));
  }
  std::printf("fast kernel: %zu of %llu seeds fail (%zu of them fail with the exact kernel too); %zu fail with the "
              "fast kernel only, e.g.\n",
              fast_failed, (unsigned long long)kSeeds, exact_failed, caught.size());
  for (std::size_t k = 0; k < caught.size() && k < 5; ++k) std::printf("  seed %s\n", caught[k].c_str());
  EXPECT_GE(caught.size(), 1u) << "the suite no longer tells the fast kernel from the exact one";
}

Polygon rect_z(double x0, double y0, double x1, double y1, double z) {
  return {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}};
}

// The scene scaled by `scale` (a power of two) and moved by `offset` along
// every axis, camera included; nothing when a coordinate would round.
std::optional<HardScene> placed(HardScene h, double scale, double offset) {
  bool exact = true;
  auto place = [&](Vec3& p) {
    for (int k = 0; k < 3; ++k) {
      const double q = p[k] * scale + offset;
      exact &= q - offset == p[k] * scale;
      p[k] = q;
    }
  };
  place(h.eye);
  place(h.look_at);
  h.near *= scale;
  h.view_height *= scale;
  for (HardObject& o : h.objects)
    for (Polygon& polygon : o.polygons)
      for (Vec3& p : polygon) place(p);
  if (!exact) return std::nullopt;
  return h;
}

// A camera looking down -z, from the side (oblique: projections are not
// exact doubles) or straight.
HardScene camera(bool ortho, bool oblique) {
  HardScene h;
  h.ortho = ortho;
  h.eye = oblique ? Vec3(1.25, 0.75, 4.5) : Vec3(0.125, 0.25, 4.5);
  h.look_at = oblique ? Vec3(0.125, -0.0625, 0) : Vec3(0.125, 0.25, 0);
  h.width = 128;
  h.height = 96;
  return h;
}

struct HardCase {
  std::string name;
  std::string json;  // the scene file
};

// Each at unit scale, translated by 2^30, and scaled by 2^-20 then
// translated by 2^20 (far from the origin the doubles are coarse next to
// the scene: rounding what is built from them shows most there).
std::vector<HardCase> hand_made_cases() {
  struct Made {
    std::string name;
    HardScene scene;
  };
  std::vector<Made> cases;
  const Polygon backdrop = rect_z(-4, -4, 4, 4, -1);
  for (int k = 0; k < 4; ++k) {
    const bool ortho = k & 1, oblique = k & 2;
    const std::string name = std::string(ortho ? "orthographic" : "perspective") + (oblique ? " oblique, " : ", ");
    {  // Coplanar overlapping quads on a tilted plane: the lowest source index wins.
      HardScene h = camera(ortho, oblique);
      auto tilted = [](const Polygon& p) {
        Polygon q = p;
        for (Vec3& c : q) c.z = c.x / 4 + c.y / 8;
        return q;
      };
      h.objects = {{"backdrop", {backdrop}},
                   {"low", {tilted(rect_z(-1, -1, 0.5, 0.5, 0))}},
                   {"high", {tilted(rect_z(-0.5, -0.75, 1, 1, 0))}}};
      cases.push_back({name + "coplanar tilted", h});
    }
    {  // Two triangles through each other: split along their line of equal depth.
      HardScene h = camera(ortho, oblique);
      h.objects = {{"backdrop", {backdrop}},
                   {"t0", {{{-2, -2, 0}, {2, -2, 0}, {0, 2, 0}}}},
                   {"t1", {{{-0.5, -0.5, -0.25}, {0.5, -0.5, 0.25}, {0.5, 0.5, 0.25}}}}};  // z = x/2
      cases.push_back({name + "interpenetrating", h});
      h.objects[2].polygons = {{{-0.125, -0.5, -0.5}, {0.125, -0.5, 0.5}, {0.125, 0.5, 0.5}}};  // z = 4x
      cases.push_back({name + "interpenetrating steeply", h});
    }
    {  // A triangle two ulps in front of another, across it.
      HardScene h = camera(ortho, oblique);
      const Polygon under = {{-1, -1, 0.25}, {1, -0.75, 0.34375}, {0, 1, 0.53125}};  // z = 1/4 + (x+1)/32 + (y+1)/8
      Polygon over = {{-0.5, -1.25, 0}, {1.25, 0.5, 0}, {-0.75, 0.75, 0}};
      for (Vec3& c : over) c.z = std::nextafter(std::nextafter(0.25 + (c.x + 1) / 32 + (c.y + 1) / 8, 1.0), 1.0);
      h.objects = {{"backdrop", {backdrop}}, {"under", {under}}, {"over", {over}}};
      cases.push_back({name + "ulps in front", h});
    }
    {  // A floor from behind the eye to far in front, and a small triangle
       // with corners at depths near/2 and 3 near/2: both cut by the near plane.
      HardScene h = camera(ortho, oblique);
      h.near = 0x1p-7;
      const Vec3 c = h.eye - glm::normalize(h.eye - h.look_at) * h.near, side(h.near / 4, 0, 0), up(0, h.near / 4, 0);
      const Vec3 depth = glm::normalize(h.look_at - h.eye) * (h.near / 2);
      h.objects = {{"backdrop", {backdrop}},
                   {"floor", {{{-4, -1, -6}, {4, -1, -6}, {4, -1, 6}, {-4, -1, 6}}}},
                   {"across", {{c - side - up - depth, c + side - up - depth, c + up + depth}}}};
      cases.push_back({name + "near-plane cuts", h});
    }
    {  // Nearly collinear edges: B's left edge crosses A's right one at 2^-40.
      HardScene h = camera(ortho, oblique);
      const double d = 0x1p-40;
      h.objects = {{"backdrop", {backdrop}},
                   {"a", {rect_z(0, 0, 1, 1, 0)}},
                   {"b", {{{1 - d, -1, -0.5}, {3, -1, -0.5}, {3, 2, -0.5}, {1 + d, 2, -0.5}}}}};
      cases.push_back({name + "nearly collinear 2^-40", h});
    }
    {  // Slivers 2^-20 wide crossing each other.
      HardScene h = camera(ortho, oblique);
      const double w = 0x1p-20;
      h.objects = {{"backdrop", {backdrop}},
                   {"h", {rect_z(-1, 0, 1, w, 0.25)}},
                   {"v", {rect_z(0, -1, w, 1, 0.125)}}};
      cases.push_back({name + "slivers", h});
    }
  }
  std::vector<HardCase> out;
  for (const Made& c : cases) {
    out.push_back({c.name, scene_json(c.scene)});
    if (const auto far = placed(c.scene, 1, 0x1p30)) out.push_back({c.name + ", translated 2^30", scene_json(*far)});
    if (const auto far = placed(c.scene, 0x1p-20, 0x1p20))
      out.push_back({c.name + ", scaled 2^-20, translated 2^20", scene_json(*far)});
  }
  return out;
}

// hard/fast_kernel_cases.json: seeds the fast kernel failed, minimized.
std::vector<HardCase> minimized_cases() {
  const nlohmann::json file =
      nlohmann::json::parse(test::read_file(test::data_path("../tests/hard/fast_kernel_cases.json")));
  std::vector<HardCase> out;
  for (const nlohmann::json& c : file.at("cases")) out.push_back({c.at("name"), c.at("scene").dump()});
  return out;
}

// The hard cases' kinds (ties, interpenetration, near-plane cuts, nearly
// collinear edges, slivers) under four cameras and far from the origin,
// and the minimized seeds: the exact kernel passes every one, the fast
// kernel's maps stay valid, and it fails some.
TEST(FastKernel, HardCasesStayValidAndSomeFail) {
  std::vector<HardCase> cases = hand_made_cases();
  for (HardCase& c : minimized_cases()) cases.push_back(std::move(c));
  std::size_t caught = 0;
  for (const HardCase& c : cases) {
    const SeedResult exact = check_scene_json(c.json, c.name);
    const SeedResult fast = check_scene_json(c.json, c.name + ", fast kernel", Kernel::fast);
    EXPECT_TRUE(exact.ok()) << c.name << ", exact kernel:\n" << exact.failure;
    EXPECT_TRUE(fast.valid_partition) << c.name << ", fast kernel:\n" << fast.failure;
    std::printf("[%s] fast kernel: %s\n", c.name.c_str(), fast.ok() ? "passes" : first_line(fast.failure).c_str());
    caught += exact.ok() && !fast.ok();
  }
  EXPECT_GE(caught, 1u) << "no hard case tells the fast kernel from the exact one";
}

}  // namespace
}  // namespace faisceau::hard
