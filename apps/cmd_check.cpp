// faisceau check MAP: is the map file a valid image map (docs/cli.md,
// docs/map-format.md)? Exit 0 valid, 1 readable but invalid, 2 unreadable.
#include <chrono>
#include <cstdio>

#include "apps/command.h"
#include "apps/options.h"
#include "gmap/map_check.h"
#include "gmap/map_file.h"

namespace faisceau::app {
namespace {

int run_check(const Args& args) {
  const Options options(args, {}, {"--help"});
  if (options.flag("--help")) {
    std::printf(
        "usage: faisceau check MAP.json\n"
        "Reads a map file (as written by `faisceau map`) and checks it exactly:\n"
        "rings (at least 3 vertices, simple, outer positive and holes negative,\n"
        "holes inside their outer ring), vertices inside the screen, the regions\n"
        "partitioning the screen (every point covered exactly once), and the\n"
        "paths' form. Prints the counts, one line \"problem: ...\" per problem,\n"
        "and ends with \"valid: true\" or \"valid: false\". Warnings (e.g.\n"
        "neighbouring regions with the same path) go to stderr.\n"
        "Exit code: 0 valid, 1 readable but invalid, 2 not JSON or a required\n"
        "field missing or of the wrong type.\n");
    return 0;
  }
  options.expect_positional(1, "MAP");
  const std::string path = options.positional()[0];
  const MapData map = read_map_file(path, print_warning);

  const auto start = std::chrono::steady_clock::now();
  const MapCheckReport report = check_map(map);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const auto& w : report.warnings) print_warning(path, w);

  std::printf("map: %s\n", path.c_str());
  std::printf("size: %dx%d\n", map.width, map.height);
  std::printf("regions: %zu\nrings: %zu\nvertices: %zu\n", report.regions, report.rings, report.vertices);
  std::printf("area: %.17g (screen %.17g)\n", report.covered_area, report.screen_area);
  std::printf("arrangement: %zu vertices, %zu edges, %zu faces%s\n", report.arrangement_vertices,
              report.arrangement_edges, report.arrangement_faces,
              report.edges_cross ? " (edges cross: exact constructions)" : "");
  std::printf("check seconds: %.6f\n", seconds);
  for (const auto& p : report.problems) std::printf("problem: %s\n", p.c_str());
  if (report.problem_count > report.problems.size())
    std::printf("problem: ... and %zu more\n", report.problem_count - report.problems.size());
  std::printf("problems: %zu\n", report.problem_count);
  std::printf("valid: %s\n", report.valid ? "true" : "false");
  return report.valid ? 0 : 1;
}

}  // namespace

FAISCEAU_COMMAND(check, "check", "validity report of a map file (exit 0 valid, 1 invalid, 2 unreadable)", run_check);

}  // namespace faisceau::app
