// Times the scene grid (beams/scene_grid.h) against brute force on the
// bunny and generated cities, for a few values of λ
// (GridOptions::cells_per_face): building it; shadow segments (which faces
// a segment from a face's centroid to the light meets, decided exactly with
// CGAL's Epick); light beams (which faces Beam::classify puts in the front
// part of the beam from the light through a face: what may shadow it).
// Brute force runs the same exact test on every face (behind a bounding-box
// check for segments); the grid runs it on its candidates. Both must find
// the same faces, or the program says so and exits with 1.
//
//   build/bin/grid_bench [QUERIES]     (Release, -DFAISCEAU_BENCH=ON; default 2000)
// Prints a Markdown table (BENCHMARKS.md, "Scene grid"); every time is the
// fastest of 9 runs.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <glm/geometric.hpp>
#include <random>
#include <string>
#include <vector>

#include "beams/beam.h"
#include "beams/camera_frame.h"
#include "beams/scene_grid.h"
#include "gmap/scene.h"
#include "gmap/scene_generator.h"

namespace {

using namespace faisceau;
using K = CGAL::Epick;
using Clock = std::chrono::steady_clock;
constexpr int kRuns = 9;
constexpr double kInf = 1e300;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

K::Point_3 point(const Vec3& v) { return K::Point_3(v.x, v.y, v.z); }

std::vector<Vec3> corners_of(const Scene& s, std::uint32_t f) {
  std::vector<Vec3> out;
  for (std::uint32_t k = 0; k < s.faces[f].corner_count; ++k) out.push_back(s.corner(s.faces[f], k));
  return out;
}

Vec3 centroid(const std::vector<Vec3>& corners) {
  Vec3 c(0);
  for (const Vec3& p : corners) c += p / double(corners.size());
  return c;
}

// The exact test: does the closed segment meet the face (as a fan of triangles)?
bool segment_meets(const Scene& s, std::uint32_t f, const K::Segment_3& seg) {
  const Face& face = s.faces[f];
  for (std::uint32_t k = 1; k + 1 < face.corner_count; ++k)
    if (CGAL::do_intersect(
            seg, K::Triangle_3(point(s.corner(face, 0)), point(s.corner(face, k)), point(s.corner(face, k + 1)))))
      return true;
  return false;
}

// May face f shadow the beam's face: in the front part and not outside.
bool may_shadow(const Scene& s, const Beam& beam, std::uint32_t f) {
  const std::vector<Vec3> c = corners_of(s, f);
  const BeamClass k = beam.classify(c.data(), std::uint32_t(c.size()));
  return k.beam != BeamSide::outside && (k.depth == DepthSide::front || k.depth == DepthSide::straddles);
}

// A camera at the light looking at the face: the frame Beam needs.
CameraFrame light_frame(const Vec3& light, const Vec3& target) {
  Camera camera;
  camera.eye = light;
  camera.look_at = target;
  const Vec3 f = glm::normalize(target - light);
  camera.up = std::fabs(f.y) > 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
  return CameraFrame(camera, 1, 1);
}

struct Query {
  std::uint32_t face;
  Vec3 from;  // the face's centroid
};

struct Totals {
  double seconds = 0;
  std::size_t candidates = 0, hits = 0;
};

Totals segments_brute(const Scene& s, const Vec3& light, const std::vector<Query>& queries) {
  Totals t;
  const Clock::time_point start = Clock::now();
  for (const Query& q : queries) {
    const K::Segment_3 seg(point(q.from), point(light));
    const Vec3 lo = glm::min(q.from, light), hi = glm::max(q.from, light);
    for (std::uint32_t f = 0; f < s.faces.size(); ++f) {
      Vec3 flo = s.corner(s.faces[f], 0), fhi = flo;
      for (std::uint32_t k = 1; k < s.faces[f].corner_count; ++k) {
        flo = glm::min(flo, s.corner(s.faces[f], k));
        fhi = glm::max(fhi, s.corner(s.faces[f], k));
      }
      if (flo.x > hi.x || flo.y > hi.y || flo.z > hi.z || fhi.x < lo.x || fhi.y < lo.y || fhi.z < lo.z) continue;
      t.hits += segment_meets(s, f, seg);
    }
  }
  t.seconds = seconds_since(start);
  return t;
}

Totals segments_grid(const SceneGrid& grid, const Vec3& light, const std::vector<Query>& queries) {
  Totals t;
  const Clock::time_point start = Clock::now();
  for (const Query& q : queries) {
    const K::Segment_3 seg(point(q.from), point(light));
    const std::vector<std::uint32_t> found = grid.faces_in_segment(q.from, light);
    t.candidates += found.size();
    for (const std::uint32_t f : found) t.hits += segment_meets(grid.scene(), f, seg);
  }
  t.seconds = seconds_since(start);
  return t;
}

// The faces each query's beam may be shadowed by, per query, and the time.
struct BeamRun {
  double seconds = 0;
  std::size_t candidates = 0;
  std::vector<std::vector<std::uint32_t>> shadowing;
};

BeamRun beams_brute(const Scene& s, const Vec3& light, const std::vector<Query>& queries) {
  BeamRun run;
  const Clock::time_point start = Clock::now();
  for (const Query& q : queries) {
    const CameraFrame frame = light_frame(light, q.from);
    const Beam beam(frame, corners_of(s, q.face));
    std::vector<std::uint32_t>& out = run.shadowing.emplace_back();
    for (std::uint32_t f = 0; f < s.faces.size(); ++f)
      if (f != q.face && may_shadow(s, beam, f)) out.push_back(f);
  }
  run.seconds = seconds_since(start);
  return run;
}

BeamRun beams_grid(const SceneGrid& grid, const Vec3& light, const std::vector<Query>& queries) {
  BeamRun run;
  const Clock::time_point start = Clock::now();
  for (const Query& q : queries) {
    const std::vector<Vec3> corners = corners_of(grid.scene(), q.face);
    const CameraFrame frame = light_frame(light, q.from);
    const Beam beam(frame, corners);
    const std::vector<std::uint32_t> found =
        grid.faces_in_beam(ConvexBeam::from_apex(light, corners, BeamExtent::front));
    run.candidates += found.size();
    std::vector<std::uint32_t>& out = run.shadowing.emplace_back();
    for (const std::uint32_t f : found)
      if (f != q.face && may_shadow(grid.scene(), beam, f)) out.push_back(f);
  }
  run.seconds = seconds_since(start);
  return run;
}

// Beam::classify keeps faces no single side plane rejects, even beside the
// beam; the grid drops those. So: every face brute force keeps that truly
// meets the beam (exactly: the beam as tetrahedra) must be kept by the grid.
std::size_t missed_by_grid(const Scene& s, const Vec3& light, const std::vector<Query>& queries, const BeamRun& brute,
                           const BeamRun& grid) {
  std::size_t missed = 0;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const std::vector<Vec3> c = corners_of(s, queries[i].face);
    std::vector<K::Tetrahedron_3> beam;
    for (std::size_t k = 1; k + 1 < c.size(); ++k)
      beam.emplace_back(point(light), point(c[0]), point(c[k]), point(c[k + 1]));
    for (const std::uint32_t f : brute.shadowing[i]) {
      if (std::binary_search(grid.shadowing[i].begin(), grid.shadowing[i].end(), f)) continue;
      const Face& face = s.faces[f];
      for (std::uint32_t k = 1; k + 1 < face.corner_count; ++k)
        for (const K::Tetrahedron_3& t : beam)
          missed += CGAL::do_intersect(
              t, K::Triangle_3(point(s.corner(face, 0)), point(s.corner(face, k)), point(s.corner(face, k + 1))));
    }
  }
  return missed;
}

// The grid's part alone: faces_in_segment or faces_in_beam, in seconds.
double candidates_only(const SceneGrid& grid, const Vec3& light, const std::vector<Query>& queries, bool beams) {
  volatile std::size_t found = 0;  // keeps the calls
  const Clock::time_point start = Clock::now();
  for (const Query& q : queries) {
    const std::size_t n =
        beams ? grid.faces_in_beam(ConvexBeam::from_apex(light, corners_of(grid.scene(), q.face), BeamExtent::front))
                    .size()
              : grid.faces_in_segment(q.from, light).size();
    found = found + n;
  }
  return seconds_since(start);
}

struct NamedScene {
  std::string name;
  Scene scene;
};

int run(int query_count) {
  const std::filesystem::path work =
      std::filesystem::temp_directory_path() / ("faisceau-grid-bench-" + std::to_string(getpid()));
  std::filesystem::create_directories(work);
  std::vector<NamedScene> scenes;
  scenes.push_back({"bunny", load_scene(std::string(FAISCEAU_DATA) + "/scenes/bunny.json", nullptr)});
  for (const int boxes : {1000, 10000}) {
    GeneratorOptions o;
    o.kind = SceneKind::city;
    o.boxes = boxes;
    const std::string path = (work / ("city" + std::to_string(boxes) + ".json")).string();
    generate_scene(o, path);
    scenes.push_back({"city" + std::to_string(boxes), load_scene(path, nullptr)});
  }
  std::filesystem::remove_all(work);

  bool agree = true;
  std::string kept_table;
  std::printf(
      "| scene | faces | λ | cells | entries / face | build (ms) | segment: candidates | grid (µs) | + exact (µs) | "
      "brute (µs) | speed-up | beam: candidates | grid (µs) | + classify (µs) | brute (µs) | speed-up |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const NamedScene& named : scenes) {
    const Scene& s = named.scene;
    const Vec3 light = s.lights.at(0).position;
    // Queries: faces whose front side sees the light (those a light beam is built for).
    std::mt19937_64 rng(1);
    std::vector<Query> queries;
    while (int(queries.size()) < query_count) {
      const std::uint32_t f = std::uint32_t(rng() % s.faces.size());
      const std::vector<Vec3> c = corners_of(s, f);
      if (glm::dot(s.faces[f].normal, light - c[0]) > 0) queries.push_back({f, centroid(c)});
    }
    // Brute force on a tenth of the queries (it is slow); per-query times compare.
    const std::vector<Query> few(queries.begin(), queries.begin() + std::max<std::size_t>(1, queries.size() / 10));
    Totals seg_brute = segments_brute(s, light, few);
    BeamRun beam_brute = beams_brute(s, light, few);
    for (int r = 1; r < kRuns; ++r) {
      seg_brute.seconds = std::min(seg_brute.seconds, segments_brute(s, light, few).seconds);
      beam_brute.seconds = std::min(beam_brute.seconds, beams_brute(s, light, few).seconds);
    }
    for (const double lambda : {0.5, 1.0, 2.0, 4.0, 8.0}) {
      GridOptions options;
      options.cells_per_face = lambda;
      double build = kInf;
      for (int r = 0; r < kRuns; ++r) {
        const Clock::time_point start = Clock::now();
        const SceneGrid g(s, options);
        build = std::min(build, seconds_since(start));
      }
      const SceneGrid grid(s, options);
      // The fastest of a few runs: the machine is shared, slower runs measure the neighbours.
      Totals seg = segments_grid(grid, light, queries);
      BeamRun beam = beams_grid(grid, light, queries);
      double seg_only = kInf, beam_only = kInf;
      for (int r = 1; r < kRuns; ++r) {
        seg.seconds = std::min(seg.seconds, segments_grid(grid, light, queries).seconds);
        beam.seconds = std::min(beam.seconds, beams_grid(grid, light, queries).seconds);
      }
      for (int r = 0; r < kRuns; ++r) {
        seg_only = std::min(seg_only, candidates_only(grid, light, queries, false));
        beam_only = std::min(beam_only, candidates_only(grid, light, queries, true));
      }
      const Totals seg_few = segments_grid(grid, light, few);
      const BeamRun beam_few = beams_grid(grid, light, few);
      const std::size_t missed = missed_by_grid(s, light, few, beam_brute, beam_few);
      if (lambda == GridOptions().cells_per_face) {
        const auto kept = [](const BeamRun& r) {
          std::size_t n = 0;
          for (const auto& faces : r.shadowing) n += faces.size();
          return n;
        };
        char line[200];
        std::snprintf(line, sizeof line, "| %s | %zu | %zu | %zu |\n", named.name.c_str(), few.size(), kept(beam_brute),
                      kept(beam_few));
        kept_table += line;
      }
      if (seg_few.hits != seg_brute.hits || missed != 0) {
        std::fprintf(stderr, "grid_bench: %s, λ %g: the grid missed faces (segments: %zu hits of %zu; beams: %zu)\n",
                     named.name.c_str(), lambda, seg_few.hits, seg_brute.hits, missed);
        agree = false;
      }
      const double n = double(queries.size()), nf = double(few.size());
      const double seg_us = seg.seconds / n * 1e6, seg_brute_us = seg_brute.seconds / nf * 1e6;
      const double beam_us = beam.seconds / n * 1e6, beam_brute_us = beam_brute.seconds / nf * 1e6;
      std::printf(
          "| %s | %zu | %g | %u (%d×%d×%d) | %.1f | %.1f | %.1f | %.1f | %.1f | %.0f | %.0f× | %.1f | %.1f | %.1f | "
          "%.0f | "
          "%.0f× |\n",
          named.name.c_str(), s.faces.size(), lambda, grid.cell_count(), grid.dim(0), grid.dim(1), grid.dim(2),
          double(grid.entry_count()) / s.faces.size(), build * 1e3, seg.candidates / n, seg_only / n * 1e6, seg_us,
          seg_brute_us, seg_brute_us / seg_us, beam.candidates / n, beam_only / n * 1e6, beam_us, beam_brute_us,
          beam_brute_us / beam_us);
      std::fflush(stdout);
    }
  }
  std::printf(
      "\nFaces Beam::classify keeps (not outside, in front) at the default λ:\n\n"
      "| scene | beams | among all faces | among the grid's candidates |\n|---|---:|---:|---:|\n%s",
      kept_table.c_str());
  return agree ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const int queries = argc > 1 ? std::atoi(argv[1]) : 2000;
  if (queries < 1) {
    std::fprintf(stderr, "usage: grid_bench [QUERIES]\n");
    return 2;
  }
  return run(queries);
}
