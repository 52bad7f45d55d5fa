#include "bench/gmap_clip_replay.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "gmap/scene.h"
#include "gmap/scene_map.h"
#include "visibility/direct_visibility.h"

namespace faisceau {

RecordedScene record_paints(const std::string& scene_path) {
  Scene scene = load_scene(scene_path, nullptr);
  scene.lights.clear();
  for (Material& m : scene.materials) m.reflect = m.transmit = 0;
  RecordedScene out;
  out.width = scene.camera.width;
  out.height = scene.camera.height;
  const SceneMap scene_map(std::move(scene));
  ImageMap::record_paints([&](const std::vector<ExactPoint2>& polygon, int label) {
    out.paints.push_back({polygon, label});
  });
  compute_direct_visibility(scene_map, out.width, out.height);
  ImageMap::record_paints(nullptr);
  return out;
}

void replay(ImageMap& map, const RecordedPaint& paint) {
  map.paint(paint.polygon, [&](int existing) {
    ImageMap::Comparison c;
    c.label = paint.label;
    c.kind = existing == ImageMap::kBackground ? ImageMap::Comparison::nearer : ImageMap::Comparison::farther;
    return c;
  });
}

LabelSummary merged_summary(ImageMap& map) {
  map.merge_equal([](int label) { return long(label); });
  LabelSummary out;
  // Green's formula over the edges: each side's label gets its part.
  // (Entries start at an explicit 0: a default Lazy_exact_nt is not zero.)
  for (const ImageMap::Edge& e : map.edges()) {
    const ExactFT twice = e.a.x() * e.b.y() - e.b.x() * e.a.y();
    if (e.left != ImageMap::kOutside) out.area.emplace(e.left, 0).first->second += twice / 2;
    if (e.right != ImageMap::kOutside) out.area.emplace(e.right, 0).first->second -= twice / 2;
  }
  for (const ImageMap::LabelBox& b : map.label_boxes()) ++out.regions[b.label];
  return out;
}

LabelSummary merged_summary(GMapClip& map) {
  map.merge_grid();
  return {map.areas(), map.regions()};
}

std::vector<std::string> disagreements(const LabelSummary& arrangement, const LabelSummary& gmap, int width,
                                       int height) {
  std::vector<std::string> out;
  std::set<int> labels;
  for (const auto* s : {&arrangement, &gmap}) {
    for (const auto& [label, area] : s->area) labels.insert(label);
    for (const auto& [label, count] : s->regions) labels.insert(label);
  }
  auto get = [](const auto& map, int label, auto zero) {
    const auto it = map.find(label);
    return it == map.end() ? zero : it->second;
  };
  // Exact areas of one region computed two ways; 1e-9 relative is the
  // agreement asked for (to_double refines the lazy difference as needed).
  for (const int label : labels) {
    const ExactFT a = get(arrangement.area, label, ExactFT(0)), g = get(gmap.area, label, ExactFT(0));
    const double scale = std::max(std::fabs(CGAL::to_double(a)), std::fabs(CGAL::to_double(g)));
    if (std::fabs(CGAL::to_double(a - g)) > 1e-9 * scale)
      out.push_back("label " + std::to_string(label) + ": area " + std::to_string(CGAL::to_double(a)) +
                    " (arrangement) vs " + std::to_string(CGAL::to_double(g)) + " (G-map)");
    const std::size_t ra = get(arrangement.regions, label, std::size_t(0)), rg = get(gmap.regions, label, std::size_t(0));
    if (ra != rg)
      out.push_back("label " + std::to_string(label) + ": " + std::to_string(ra) + " regions (arrangement) vs " +
                    std::to_string(rg) + " (G-map)");
  }
  const double screen = double(width) * height;
  for (const auto& [name, s] : {std::pair<const char*, const LabelSummary*>{"arrangement", &arrangement}, {"G-map", &gmap}}) {
    ExactFT total = 0;
    for (const auto& [label, area] : s->area) total += area;
    if (std::fabs(CGAL::to_double(total) - screen) > 1e-9 * screen)
      out.push_back(std::string(name) + ": areas sum to " + std::to_string(CGAL::to_double(total)) + ", not W·H");
  }
  return out;
}

}  // namespace faisceau
