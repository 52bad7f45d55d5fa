#include "render/test_raster_reference.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <stdexcept>

#include <glm/common.hpp>

#include "gmap/map_file.h"
#include "support/test_support.h"

namespace faisceau::test {
namespace {

// Keeps the part of `in` where `inside` holds, cutting its edges where
// `f` (affine along them) crosses 0.
template <class Side>
Ring clip(const Ring& in, Side f) {
  Ring out;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const glm::dvec2 a = in[i], b = in[(i + 1) % in.size()];
    const double fa = f(a), fb = f(b);
    if (fa >= 0) out.push_back(a);
    if ((fa >= 0) != (fb >= 0)) out.push_back(a + (b - a) * (fa / (fa - fb)));
  }
  return out;
}

}  // namespace

double clipped_area(const Ring& ring, double x0, double y0, double x1, double y1) {
  Ring r = clip(ring, [&](glm::dvec2 p) { return p.x - x0; });
  r = clip(r, [&](glm::dvec2 p) { return x1 - p.x; });
  r = clip(r, [&](glm::dvec2 p) { return p.y - y0; });
  r = clip(r, [&](glm::dvec2 p) { return y1 - p.y; });
  return ring_area(r);
}

Image reference_raster(const MapData& map, const RasterFrame& frame) {
  Image image(frame.width, frame.height);
  for (const Region& region : map.regions)
    for (const Ring& screen_ring : region.rings) {
      Ring ring;
      glm::dvec2 lo(INFINITY), hi(-INFINITY);
      for (const auto& p : screen_ring) {
        ring.push_back(frame.to_output(p));
        lo = glm::min(lo, ring.back()), hi = glm::max(hi, ring.back());
      }
      const int x0 = std::max(0, int(std::floor(lo.x))), x1 = std::min(frame.width, int(std::ceil(hi.x)));
      const int y0 = std::max(0, int(std::floor(lo.y))), y1 = std::min(frame.height, int(std::ceil(hi.y)));
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) image.at(x, y) += clipped_area(ring, x, y, x + 1, y + 1) * region.color;
    }
  return image;
}

MapData map_of(int w, int h, std::vector<Region> regions) {
  MapData m;
  m.width = w, m.height = h;
  m.regions = std::move(regions);
  for (std::size_t i = 0; i < m.regions.size(); ++i) m.regions[i].id = int(i);
  return m;
}

Region region_of(std::vector<Ring> rings, glm::dvec3 color) {
  Region r;
  r.rings = std::move(rings);
  r.color = color;
  return r;
}

Ring rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }
Ring reversed(Ring r) { return Ring(r.rbegin(), r.rend()); }

MapData jittered_partition(int w, int h, int cells, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.4, 0.4), channel(0, 1);
  std::vector<glm::dvec2> v(std::size_t((cells + 1) * (cells + 1)));
  const auto at = [&](int i, int j) -> glm::dvec2& { return v[std::size_t(j * (cells + 1) + i)]; };
  for (int j = 0; j <= cells; ++j)
    for (int i = 0; i <= cells; ++i) {
      // Screen-boundary vertices stay on the boundary.
      const double dx = i == 0 || i == cells ? 0 : jitter(rng), dy = j == 0 || j == cells ? 0 : jitter(rng);
      at(i, j) = {(i + dx) * w / cells, (j + dy) * h / cells};
    }
  std::vector<Region> regions;
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i) {
      // Positive area (y down): clockwise on screen.
      regions.push_back(region_of({{at(i, j), at(i + 1, j), at(i + 1, j + 1)}},
                                  {channel(rng), channel(rng), channel(rng)}));
      regions.push_back(region_of({{at(i, j), at(i + 1, j + 1), at(i, j + 1)}},
                                  {channel(rng), channel(rng), channel(rng)}));
    }
  return map_of(w, h, std::move(regions));
}

MapData data_scene_map(const std::string& scene, const std::string& size) {
  static std::map<std::string, MapData> made;  // tests share the maps they ask for
  const auto known = made.find(scene + " " + size);
  if (known != made.end()) return known->second;
  const std::string dir = scratch_dir();
  const RunResult r = run_faisceau("map '" + data_path("scenes/" + scene + ".json") + "' --size " + size + " -o " +
                                   dir + "/m.json");
  if (r.exit_code != 0) throw std::runtime_error("faisceau map failed: " + r.err);
  return made[scene + " " + size] = read_map_file(dir + "/m.json", nullptr);
}

}  // namespace faisceau::test
