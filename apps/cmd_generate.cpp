// faisceau generate KIND [options] -o DIR/NAME.json: the synthetic scenes,
// made on demand (gmap/scene_generator.h).
#include <charconv>
#include <cstdio>

#include "apps/command.h"
#include "apps/options.h"
#include "gmap/diagnostics.h"
#include "gmap/scene_generator.h"

namespace faisceau::app {
namespace {

const char* const kHelp =
    "usage: faisceau generate KIND [options] -o DIR/NAME.json\n"
    "Writes a synthetic scene, and beside it the mesh file it refers to (NAME.off or\n"
    "NAME.ply). Same kind, options and seed: byte-identical files.\n"
    "\n"
    "kinds:\n"
    "  city      --boxes N (1000) [--view street|above]\n"
    "            N boxes (buildings 5-60 tall on 20x20 lots, 2x2-lot blocks between\n"
    "            10-wide streets) in NAME.off, on a ground quad. street: eye 1.7 above\n"
    "            the ground in a street, looking along it (fov 60); above: high above\n"
    "            the centre looking down (fov 45).\n"
    "  subpixel  --triangles N (2000)\n"
    "            a wall facing the camera and N triangles in front of it, each under\n"
    "            0.2 px on screen, at least 1 px apart, at distinct depths.\n"
    "  sphere    --triangles N (75000)\n"
    "            a closed displaced sphere (octahedron of frequency n, 8n^2 >= N\n"
    "            triangles: 75000 -> 75272, 1000000 -> 1002528) in NAME.ply, on a floor.\n"
    "  terrain   --triangles N (100000)\n"
    "            a fractal height field, nx x nz cells, 2 nx nz >= N triangles, in\n"
    "            NAME.ply, seen at a grazing angle.\n"
    "\n"
    "options:\n"
    "  -o, --output DIR/NAME.json   the scene file (the folder must exist)\n"
    "  --seed S                     random seed, 0 to 2^64-1 (default 1)\n"
    "Images are 1024x768.\n";

std::uint64_t seed_value(const Options& options) {
  const auto v = options.value("--seed");
  if (!v) return 1;
  std::uint64_t seed = 0;
  const auto [end, error] = std::from_chars(v->data(), v->data() + v->size(), seed);
  if (v->empty() || error != std::errc() || end != v->data() + v->size())
    throw InputError("--seed", "expected an integer from 0 to 2^64-1, got '" + *v + "'");
  return seed;
}

int run_generate(const Args& args) {
  const Options options(args, {"--boxes", "--view", "--seed", "--triangles", "--output"}, {"--help"});
  if (options.flag("--help")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  options.expect_positional(1, "KIND");
  const std::string kind = options.positional()[0];
  GeneratorOptions g;
  if (kind == "city") g.kind = SceneKind::city;
  else if (kind == "subpixel") g.kind = SceneKind::subpixel;
  else if (kind == "sphere") g.kind = SceneKind::sphere;
  else if (kind == "terrain") g.kind = SceneKind::terrain;
  else throw InputError(kind, "unknown kind (city, subpixel, sphere, terrain)");
  const bool city = g.kind == SceneKind::city;
  for (const char* name : {"--boxes", "--view"})
    if (!city && options.value(name)) throw InputError(name, "only for city");
  if (city && options.value("--triangles")) throw InputError("--triangles", "not for city (--boxes)");

  g.boxes = options.int_value("--boxes", g.boxes);
  g.triangles = options.int_value("--triangles", 0);
  if (options.value("--triangles") && g.triangles < 1)
    throw InputError("--triangles", "must be at least 1, got " + std::to_string(g.triangles));
  if (const auto view = options.value("--view")) {
    if (*view == "street") g.view = CityView::street;
    else if (*view == "above") g.view = CityView::above;
    else throw InputError("--view", "expected street or above, got '" + *view + "'");
  }
  g.seed = seed_value(options);
  const auto output = options.value("--output");
  if (!output) throw InputError("-o", "missing: the scene file to write (-o DIR/NAME.json)");

  const auto written = generate_scene(g, *output);
  std::printf("scene: %s\n", written[0].c_str());
  for (std::size_t i = 1; i < written.size(); ++i) std::printf("mesh: %s\n", written[i].c_str());
  return 0;
}

}  // namespace

FAISCEAU_COMMAND(generate, "generate", "a synthetic scene: city, subpixel, sphere or terrain", run_generate);

}  // namespace faisceau::app
