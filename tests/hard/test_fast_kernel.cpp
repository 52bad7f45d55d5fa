// The stability suite has teeth (issue 6, item 4): the fast kernel, outside
// the contract (constructions rounded to doubles, visibility/kernel.h),
// fails seeds and hard cases that the exact kernel passes, under the very
// checks of hard/seed_check.h, while its maps stay valid planar maps that
// partition the screen.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "hard/degenerate_scenes.h"
#include "hard/hard_scene.h"
#include "hard/seed_check.h"

namespace faisceau::hard {
namespace {

constexpr std::uint64_t kSeeds = 1000;  // the stability suite's seeds, 1..1000

// The first line of a failure report.
std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

TEST(FastKernel, FailsSeedsTheExactKernelPassesWithValidMaps) {
  std::size_t fast_failed = 0, exact_failed = 0;
  std::vector<std::string> caught;  // "seed: what failed", seeds the exact kernel passes
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const SeedResult fast = check_seed(seed, Kernel::fast);
    EXPECT_TRUE(fast.valid_partition) << fast.name << ", fast kernel:\n" << fast.failure;
    if (fast.ok()) continue;
    ++fast_failed;
    // Only the seeds the fast kernel fails need the exact map here: the
    // stability suite checks every seed with it.
    if (!check_seed(seed).ok()) {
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

// The scene moved by `offset` along every axis, camera included (the
// coordinates used below stay exact doubles).
HardScene translated(HardScene h, double offset) {
  auto move = [&](Vec3& p) { p += Vec3(offset); };
  move(h.eye);
  move(h.look_at);
  for (HardObject& o : h.objects)
    for (Polygon& polygon : o.polygons)
      for (Vec3& p : polygon) move(p);
  return h;
}

// An oblique perspective camera, so that projections are not exact doubles.
HardScene oblique() {
  HardScene h;
  h.eye = {1.25, 0.75, 4.5};
  h.look_at = {0.125, -0.0625, 0};
  h.width = 128;
  h.height = 96;
  return h;
}

struct HardCase {
  std::string name;
  HardScene scene;
};

std::vector<HardCase> hard_cases() {
  std::vector<HardCase> out;
  const Polygon backdrop = rect_z(-4, -4, 4, 4, -1);
  {  // Coplanar overlapping quads on a tilted plane: the lowest source index wins.
    HardScene h = oblique();
    auto tilted = [](const Polygon& p) {
      Polygon q = p;
      for (Vec3& c : q) c.z = c.x / 4 + c.y / 8;
      return q;
    };
    h.objects = {{"backdrop", {backdrop}},
                 {"low", {tilted(rect_z(-1, -1, 0.5, 0.5, 0))}},
                 {"high", {tilted(rect_z(-0.5, -0.75, 1, 1, 0))}}};
    out.push_back({"coplanar tilted", h});
    out.push_back({"coplanar tilted, translated 2^20", translated(h, 0x1p20)});
  }
  {  // A triangle a few ulps in front of another, across it.
    HardScene h = oblique();
    const Polygon under = {{-1, -1, 0.25}, {1, -0.75, 0.34375}, {0, 1, 0.53125}};  // z = 1/4 + (x+1)/32 + (y+1)/8
    Polygon over = {{-0.5, -1.25, 0}, {1.25, 0.5, 0}, {-0.75, 0.75, 0}};
    for (Vec3& c : over) c.z = std::nextafter(std::nextafter(0.25 + (c.x + 1) / 32 + (c.y + 1) / 8, 1.0), 1.0);
    h.objects = {{"backdrop", {backdrop}}, {"under", {under}}, {"over", {over}}};
    out.push_back({"ulps in front", h});
  }
  {  // Nearly collinear edges: B's left edge crosses A's right one at 2^-40.
    HardScene h = oblique();
    const double d = 0x1p-40;
    h.objects = {{"backdrop", {backdrop}},
                 {"a", {rect_z(0, 0, 1, 1, 0)}},
                 {"b", {{{1 - d, -1, -0.5}, {3, -1, -0.5}, {3, 2, -0.5}, {1 + d, 2, -0.5}}}}};
    out.push_back({"nearly collinear 2^-40", h});
  }
  {  // Slivers 2^-20 wide crossing each other.
    HardScene h = oblique();
    const double w = 0x1p-20;
    h.objects = {{"backdrop", {backdrop}},
                 {"h", {rect_z(-1, 0, 1, w, 0.25)}},
                 {"v", {rect_z(0, -1, w, 1, 0.125)}}};
    out.push_back({"slivers", h});
    out.push_back({"slivers, translated 2^20", translated(h, 0x1p20)});
  }
  return out;
}

TEST(FastKernel, HardCasesStayValidAndSomeFail) {
  std::size_t caught = 0;
  for (const HardCase& c : hard_cases()) {
    const std::string json = scene_json(c.scene);
    const SeedResult exact = check_scene_json(json, c.name);
    const SeedResult fast = check_scene_json(json, c.name + ", fast kernel", Kernel::fast);
    EXPECT_TRUE(exact.ok()) << c.name << ", exact kernel:\n" << exact.failure;
    EXPECT_TRUE(fast.valid_partition) << c.name << ", fast kernel:\n" << fast.failure;
    std::printf("[%s] fast kernel: %s\n", c.name.c_str(), fast.ok() ? "passes" : first_line(fast.failure).c_str());
    caught += exact.ok() && !fast.ok();
  }
  EXPECT_GE(caught, 1u) << "no hard case tells the fast kernel from the exact one";
}

}  // namespace
}  // namespace faisceau::hard
