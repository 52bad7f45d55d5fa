#include "hard/seed_check.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <optional>
#include <sstream>

#include <glm/geometric.hpp>

#include "support/exact_tracer.h"
#include "support/reference_map_checks.h"
#include "support/reference_ray_cast.h"

namespace faisceau::hard {
namespace {

using namespace reference;

// --- Crash report -------------------------------------------------------------

// The text to write if the process dies while a scene is checked; kept as
// a plain buffer, as a signal handler may only call write().
std::string crash_text;
const char* crash_data = nullptr;
std::size_t crash_size = 0;
constexpr int kCrashSignals[] = {SIGSEGV, SIGABRT, SIGFPE, SIGBUS};
struct sigaction previous[sizeof kCrashSignals / sizeof kCrashSignals[0]];

void on_crash(int sig) {
  if (crash_data) {
    const ssize_t written = ::write(STDERR_FILENO, crash_data, crash_size);
    (void)written;
  }
  // The previous handler takes over: a fault re-executes and faults again,
  // abort() raises again.
  for (std::size_t k = 0; k < std::size(kCrashSignals); ++k)
    if (kCrashSignals[k] == sig) sigaction(sig, &previous[k], nullptr);
}

class CrashGuard {
 public:
  explicit CrashGuard(const std::string& text) : text_(text) {
    static const bool installed = [] {
      for (std::size_t k = 0; k < std::size(kCrashSignals); ++k) {
        struct sigaction action;
        std::memset(&action, 0, sizeof action);
        action.sa_handler = on_crash;
        sigemptyset(&action.sa_mask);
        sigaction(kCrashSignals[k], &action, &previous[k]);
      }
      return true;
    }();
    (void)installed;
    set("");
  }
  ~CrashGuard() { crash_data = nullptr; }

  // Which step runs now, for the report: e.g. "the map", "the shadow check".
  void during(const std::string& step) { set(" (during " + step + ")"); }

 private:
  void set(const std::string& during) {
    crash_data = nullptr;  // never half a string
    const std::size_t name_end = std::min(text_.find('\n'), text_.size());
    crash_text = "\n*** crashed while checking " + text_.substr(0, name_end) + during + text_.substr(name_end);
    crash_data = crash_text.data();
    crash_size = crash_text.size();
  }

  std::string text_;
};

// --- Checks ---------------------------------------------------------------------

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Up to `max` lines of `text`.
std::string first_lines(const std::string& text, int max) {
  std::istringstream in(text);
  std::string line, out;
  for (int k = 0; k < max && std::getline(in, line); ++k) out += "  " + line + "\n";
  return out;
}

constexpr int kCell = 4;  // px: the ray cast's sampling grid
// px: farther than snap rounding moves a boundary (half the diagonal of a
// 2^-32 px grid cell, 1.6e-10 px).
constexpr double kSnapBand = 1e-9;

// The map's label at screen point p (the region whose rings wind around
// it), or nothing when p is within kSnapBand of a ring edge.
std::optional<int> map_label(const MapData& map, const glm::dvec2& p) {
  std::optional<int> label;
  for (const Region& region : map.regions) {
    int winding = 0;
    for (const Ring& ring : region.rings)
      for (std::size_t k = 0; k < ring.size(); ++k) {
        const glm::dvec2 a = ring[k], b = ring[(k + 1) % ring.size()];
        const glm::dvec2 ab = b - a, ap = p - a;
        const double t = std::clamp(glm::dot(ap, ab) / glm::dot(ab, ab), 0.0, 1.0);
        if (glm::length(ap - ab * t) <= kSnapBand) return std::nullopt;
        // Crossings of the ray from p towards +x, signed by the edge's direction.
        if ((a.y <= p.y) != (b.y <= p.y)) {
          const double cross = ab.x * ap.y - ab.y * ap.x;
          if (b.y > a.y && cross > 0) ++winding;
          if (b.y < a.y && cross < 0) --winding;
        }
      }
    if (winding != 0) label = region.path.empty() ? -1 : region.path[0].face;
  }
  return label;
}

// Whether the ray cast sees `label` at one of the corners of the square of
// half-side kSnapBand around (x, y): a true boundary passes within
// kSnapBand of the point, or a sliver thinner than the snap grid (which
// the map may drop) covers it.
bool seen_nearby(const ReferenceRayCast& ray, double x, double y, int label) {
  const ET band(kSnapBand);
  for (int k = 0; k < 4; ++k)
    if (ray.cast(ExactPoint{ET(x) + (k & 1 ? band : -band), ET(y) + (k & 2 ? band : -band)}) == label) return true;
  return false;
}

// The ray cast at the centre of every kCell px cell against the map's
// label there: faces the map lost show up here, not in check_labels (which
// samples the map's own regions). A centre may differ within kSnapBand of
// a boundary of the map or of the truth.
std::vector<std::string> grid_mismatches(const MapData& map, const ReferenceRayCast& ray) {
  std::vector<std::string> out;
  for (int y = kCell / 2; y < map.height; y += kCell)
    for (int x = kCell / 2; x < map.width; x += kCell) {
      const int seen = ray.cast(ExactPoint{ET(x), ET(y)});
      const std::optional<int> label = map_label(map, {x, y});
      if (!label || *label == seen || seen_nearby(ray, x, y, *label)) continue;
      std::ostringstream s;
      s << "(" << x << ", " << y << "): the map says face " << *label << ", the ray cast sees face " << seen;
      out.push_back(s.str());
    }
  return out;
}

// Interior points per region for the shadow check: the exact tracer costs
// about as much as the rest of a lit seed's checks at this number.
constexpr int kShadowPointsPerRegion = 4;

void check(SeedResult& r, const Scene& scene, Kernel kernel, CrashGuard& guard) {
  std::ostringstream fail;
  fail.precision(17);
  const int width = scene.camera.width, height = scene.camera.height;
  const ReferenceRayCast ray(scene, width, height);
  r.degeneracies = count_degeneracies(scene, ray);
  if (ray.non_planar_faces())
    fail << "generator: " << ray.non_planar_faces() << " faces not exactly planar (" << ray.off_plane()
         << " scene units off)\n";

  MapData map;
  guard.during("the map");
  try {
    map = direct_map(scene, width, height, &r.map_seconds, kernel);
  } catch (const std::exception& e) {
    r.failure = fail.str() + "the map failed: " + e.what() + "\n";
    if (!scene.lights.empty()) {  // the direct map, or its shadows?
      Scene unlit = scene;
      unlit.lights.clear();
      guard.during("the map without its lights");
      try {
        direct_map(unlit, width, height, nullptr, kernel);
        r.failure += "(without its lights the map is built: the shadows fail)\n";
      } catch (const std::exception&) {
        r.failure += "(without its lights too)\n";
      }
    }
    return;
  }
  guard.during("the visibility checks");
  const LabelReport rep = check_labels(map, ray);
  r.regions = rep.regions;
  r.label_points = rep.centroid_points + rep.random_points;
  r.boundary_mismatches = rep.near.size();
  double perimeter = 0;
  for (const auto& [face, length] : rep.face_perimeter) perimeter += length;
  if (!rep.valid) fail << "check_map: " << rep.problem_count << " problems\n" << first_lines(rep.mismatch_text(), 12);
  // The map's regions partition the screen exactly (check_map proves it);
  // their summed areas may differ from W*H by the rounding of the sums.
  const double screen = double(width) * height, tolerance = area_tolerance(screen, perimeter);
  const bool partition =
      std::abs(rep.covered_area - screen) <= tolerance && std::abs(rep.own_covered_area - screen) <= tolerance;
  if (!partition)
    fail << "partition: covered " << rep.covered_area << " (own sum " << rep.own_covered_area << ") of " << screen
         << " px^2\n";
  r.valid_partition = rep.valid && partition;
  // check_labels measures the distance to the map's boundary only; a
  // mismatch next to a true boundary is allowed too.
  LabelReport inside;  // only its mismatches, for mismatch_text
  for (const Mismatch& m : rep.far)
    if (!seen_nearby(ray, m.x, m.y, m.expected)) inside.far.push_back(m);
  if (!inside.far.empty())
    fail << inside.far.size() << " label mismatches inside regions\n" << first_lines(inside.mismatch_text(5), 5);
  std::string paths;
  if (check_paths(map, scene, &paths)) fail << "paths:\n" << first_lines(paths, 5);

  // Visible areas against the exact projections of each source face.
  std::map<int, double> projected;
  for (const Face& f : scene.faces) {
    std::vector<Vec3> corners;
    for (std::uint32_t k = 0; k < f.corner_count; ++k) corners.push_back(scene.corner(f, k));
    projected[f.source] += to_double(ray.projected_area(corners));
  }
  for (const auto& [face, area] : rep.face_area) {
    const double full = projected.count(face) ? projected.at(face) : 0.0;
    if (area > full + area_tolerance(full, rep.face_perimeter.at(face)))
      fail << "face " << face << " covers " << area << " px^2, more than its projection " << full << "\n";
  }
  const std::vector<std::string> grid = grid_mismatches(map, ray);
  if (!grid.empty()) {
    fail << grid.size() << " label mismatches at cell centres\n";
    for (std::size_t k = 0; k < grid.size() && k < 5; ++k) fail << "  " << grid[k] << "\n";
  }

  // Shadows: every region's path and each light's `lit` against the exact
  // tracer at interior points (1e-6 px inside; no mismatch is allowed).
  if (!scene.lights.empty()) {
    guard.during("the shadow check (exact tracer)");
    const auto start = std::chrono::steady_clock::now();
    try {
      const Agreement a = check_effects(scene, map, kShadowPointsPerRegion);
      r.shadow_points = a.points;
      r.shadowed = a.shadowed;
      if (a.mismatches)
        fail << "shadows: the exact tracer disagrees at " << a.mismatches << " of " << a.points
             << " interior points (path: face/lit per light)\n  " << a.first << "\n";
    } catch (const std::exception& e) {
      fail << "shadows: the exact tracer failed: " << e.what() << "\n";
    }
    r.shadow_seconds = seconds_since(start);
  }
  r.failure += fail.str();
}

}  // namespace

SeedResult check_scene_json(const std::string& json, const std::string& name, Kernel kernel) {
  const auto start = std::chrono::steady_clock::now();
  SeedResult r;
  r.name = name;
  r.json = json;
  CrashGuard guard(name + "\n" + json);
  try {
    const Scene scene = scene_from_json(json);
    r.polygons = scene.source_count;
    r.dropped = scene.dropped.size();
    r.lights = scene.lights.size();
    check(r, scene, kernel, guard);
  } catch (const std::exception& e) {
    r.failure += std::string("exception: ") + e.what() + "\n";
  }
  r.seconds = seconds_since(start);
  return r;
}

SeedResult check_seed(std::uint64_t seed, Kernel kernel) {
  const DegenerateScene d = degenerate_scene(seed);
  SeedResult r = check_scene_json(scene_json(d.scene), "seed " + std::to_string(seed) + " (" + d.name + ")", kernel);
  r.seed = seed;
  return r;
}

}  // namespace faisceau::hard
