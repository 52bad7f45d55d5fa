// The bunny's paints recorded from the direct-visibility pipeline
// (ImageMap::record_paints) and replayed, as the task "paint each polygon,
// front to back, where the map still shows background", into ImageMap's
// arrangement and into the G-map prototype (bench/gmap_clip_map.h); and the
// per-label summary both must agree on. Shared by bench/gmap_clip_bench and
// tests/gmap/test_gmap_clip.cpp.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "bench/gmap_clip_map.h"
#include "gmap/exact.h"
#include "gmap/image_map.h"

namespace faisceau {

struct RecordedPaint {
  std::vector<ExactPoint2> polygon;  // the pipeline's points themselves: shared vertices stay one object
  int label = 0;
};

struct RecordedScene {
  int width = 0, height = 0;
  std::vector<RecordedPaint> paints;
};

// Runs the pipeline on the scene made plain (no lights, no mirrors or
// glass: bench/plain_scene.py's change) at its camera's size, recording
// every paint.
RecordedScene record_paints(const std::string& scene_path);

// Paints over background only (everything painted is farther).
void replay(ImageMap& map, const RecordedPaint& paint);
inline void replay(GMapClip& map, const RecordedPaint& paint) { map.paint(paint.polygon, paint.label); }

// Per label (background included): exact area and number of regions,
// once the construction grid has been merged away.
struct LabelSummary {
  std::map<int, ExactFT> area;
  std::map<int, std::size_t> regions;
};
LabelSummary merged_summary(ImageMap& map);
LabelSummary merged_summary(GMapClip& map);

// What differs: areas beyond 1e-9 relative (of the larger), region counts,
// and either total against width·height. Empty when they agree.
std::vector<std::string> disagreements(const LabelSummary& arrangement, const LabelSummary& gmap, int width,
                                       int height);

}  // namespace faisceau
