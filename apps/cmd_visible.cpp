// faisceau visible SCENE [-o OUT.csv]: the directly visible screen area of
// every source face (docs/cli.md).
#include <cstdio>
#include <iostream>
#include <sstream>

#include "apps/command.h"
#include "apps/scene_map_job.h"
#include "gmap/atomic_file.h"

namespace faisceau::app {
namespace {

// RFC 4180: a field with a comma, quote or line break is quoted.
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

int run_visible(const Args& args) {
  const Options options(args, kMapOptions, {"--help", "--quiet", "--no-shadows"});
  if (options.flag("--help")) {
    std::printf(
        "usage: faisceau visible SCENE.json [-o OUT.csv] [--size WxH] [--kernel exact|fast]\n"
        "                        [--threads N] [--quiet] [--max-depth N] [--no-shadows]\n"
        "                        [--camera NAME] [--eye X,Y,Z] [--look-at X,Y,Z] [--up X,Y,Z] [--fov DEG]\n"
        "Writes face,object,area: per source face index in order, the screen area in\n"
        "px^2 where the eye sees that face directly (0 for dropped or hidden faces).\n"
        "Direct visibility follows no mirror and casts no shadow: --max-depth and\n"
        "--no-shadows are accepted and change nothing. Progress goes to stderr after\n"
        "the first second unless --quiet.\n%s%s",
        kKernelHelp, kCameraHelp);
    return 0;
  }
  // Areas from the exact map, not the written one's rounded rings; they
  // need neither shadows nor shading.
  const SceneMapJob job = run_scene_map(options, {false, false, true});
  const std::vector<double>& area = job.visible_area;
  std::ostringstream csv;
  csv.precision(17);
  csv << "face,object,area\n";
  for (const auto& object : job.scene->scene().objects)
    for (int s = object.first_source; s < object.first_source + object.source_count; ++s)
      csv << s << "," << csv_field(object.name) << "," << area[std::size_t(s)] << "\n";
  const auto output = options.value("--output");
  if (output)
    write_file_atomically(*output, [&](std::ostream& out) { out << csv.str(); });
  else
    std::cout << csv.str();
  return 0;
}

}  // namespace

FAISCEAU_COMMAND(visible, "visible", "direct visible screen area per source face (CSV)", run_visible);

}  // namespace faisceau::app
