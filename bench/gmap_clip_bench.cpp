// Times the two ways issue 3 item 3 names for the image map's cut and
// corefine, on the same work: the bunny's paints (data/scenes/bunny.json
// made plain, 1024x768; or another scene's), recorded from the pipeline and
// replayed over background, front to back, into
//  - ImageMap: CGAL's Arrangement_2 over Epeck with the 32-px construction
//    grid and its own point location (the product), and
//  - GMapClip: the prototype clip on a CGAL 2-G-map over Epeck
//    (bench/gmap_clip_map.h), with the same grid or none.
// Each run builds every map afresh in this process; times are medians over
// the runs, of the paints alone (the empty map's construction apart), by
// the wall clock and by this thread's CPU time. The
// maps must agree (area and regions per label, merged), or the program
// says so and exits with 1.
//
//   build/bin/gmap_clip_bench [RUNS] [SCENE] [grid-only]
// (Release, -DFAISCEAU_BENCH=ON; defaults 5 runs, data/scenes/bunny.json;
// grid-only skips the G-map without a grid, whose point location scans
// the whole map: minutes on the larger generated scenes.)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "bench/gmap_clip_replay.h"

namespace {

using namespace faisceau;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// This thread's CPU time: other sessions sharing the machine's two cores
// disturb it less than the wall clock.
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2;
}

struct Timing {
  std::vector<double> build, paint, paint_cpu;
};

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  const std::string scene = argc > 2 ? argv[2] : std::string(FAISCEAU_DATA) + "/scenes/bunny.json";
  const bool no_grid = !(argc > 3 && std::string(argv[3]) == "grid-only");
  const RecordedScene recorded = record_paints(scene);
  const std::vector<RecordedPaint>& paints = recorded.paints;
  const int w = recorded.width, h = recorded.height;

  Timing arrangement, gmap32, gmap_plain;
  bool agree = true;
  for (int run = 0; run < runs; ++run) {
    const bool last = run + 1 == runs;
    {
      Clock::time_point t = Clock::now();
      ImageMap map(w, h);
      arrangement.build.push_back(seconds_since(t));
      t = Clock::now();
      const double cpu = cpu_seconds();
      for (const RecordedPaint& p : paints) replay(map, p);
      arrangement.paint_cpu.push_back(cpu_seconds() - cpu);
      arrangement.paint.push_back(seconds_since(t));
      if (last) {
        const ImageMap::Counters& c = map.counters();
        std::printf("arrangement after %zu paints: %zu faces, %zu edges, %zu vertices; %zu segments inserted, "
                    "%zu faces relabelled, %zu edges removed\n",
                    paints.size(), map.face_count(), map.edge_count(), map.vertex_count(), c.cut_segments,
                    c.faces_relabelled, c.edges_removed);
      }
      if (!last) continue;
      GMapClip g(w, h, 32);
      for (const RecordedPaint& p : paints) replay(g, p);
      const LabelSummary sa = merged_summary(map), sg = merged_summary(g);
      for (const std::string& problem : disagreements(sa, sg, w, h)) {
        std::printf("DISAGREE (32-px grid): %s\n", problem.c_str());
        agree = false;
      }
      std::printf("merged: %zu labels; arrangement %zu faces, G-map %zu 2-cells\n", sa.area.size(), map.face_count(),
                  g.faces());
    }
    for (const double cell : {32.0, 0.0}) {
      if (cell == 0 && !no_grid) continue;
      Timing& timing = cell > 0 ? gmap32 : gmap_plain;
      const std::size_t count = paints.size();
      Clock::time_point t = Clock::now();
      GMapClip map(w, h, cell);
      timing.build.push_back(seconds_since(t));
      t = Clock::now();
      const double cpu = cpu_seconds();
      for (std::size_t k = 0; k < count; ++k) replay(map, paints[k]);
      timing.paint_cpu.push_back(cpu_seconds() - cpu);
      timing.paint.push_back(seconds_since(t));
      if (last) {
        const GMapClip::Counters& c = map.counters();
        std::printf("G-map %s after %zu paints: %zu 2-cells, %zu darts; %zu vertices located, %zu faces walked, "
                    "%zu edges scanned, %zu edges cut, %zu pieces inserted, %zu followed, %zu bridges, "
                    "%zu faces relabelled, %zu edges removed, %zu vertices removed; %zu exact orientations\n",
                    cell > 0 ? "32-px grid" : "no grid", count, map.faces(), map.darts(), c.located, c.faces_walked,
                    c.edges_scanned, c.edges_cut, c.edges_inserted, c.edges_followed, c.bridges,
                    c.faces_relabelled, c.edges_removed, c.vertices_removed, c.exact_orientations);
      }
      if (last && cell == 0) {
        ImageMap reference(w, h);
        for (std::size_t k = 0; k < count; ++k) replay(reference, paints[k]);
        for (const std::string& problem : disagreements(merged_summary(reference), merged_summary(map), w, h)) {
          std::printf("DISAGREE (no grid): %s\n", problem.c_str());
          agree = false;
        }
      }
    }
  }

  const std::string name = scene.substr(scene.find_last_of('/') + 1);
  std::printf("\n| map (%s, %dx%d, %zu paints, %d runs, medians) | empty map (ms) | paints (s) | per paint (µs) | per paint, CPU (µs) |\n",
              name.c_str(), w, h, paints.size(), runs);
  std::printf("|---|---:|---:|---:|---:|\n");
  auto row = [&](const char* name, const Timing& t, std::size_t count) {
    std::printf("| %s | %.1f | %.3f | %.0f | %.0f |\n", name, 1e3 * median(t.build), median(t.paint),
                1e6 * median(t.paint) / double(count), 1e6 * median(t.paint_cpu) / double(count));
  };
  row("ImageMap (Arrangement_2, 32-px grid)", arrangement, paints.size());
  row("GMapClip (2-G-map, 32-px grid)", gmap32, paints.size());
  if (no_grid) row("GMapClip (2-G-map, no grid)", gmap_plain, paints.size());
  if (!agree) {
    std::printf("the maps disagree\n");
    return 1;
  }
  return 0;
}
