// faisceau bench-error SCENE... [--spp 1,4,16,64,256] [--kernel exact,fast]
// [--csv OUT.csv] [--plot PREFIX]: speed against error. The exact flat
// image (the map, then its exact raster) is the reference; the fast
// kernel's map with the same raster, and the ray tracer at each spp, are
// timed and measured against it. A Markdown table on stdout, the same rows
// as CSV, a log-log plot of time against RMSE, one series per scene (SVG
// and PNG).
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <sys/resource.h>

#include "apps/command.h"
#include "apps/scene_map_job.h"
#include "gmap/atomic_file.h"
#include "gmap/progress.h"
#include "render/beam_tracer.h"
#include "render/plot.h"
#include "render/raster.h"
#include "render/raytracer.h"
#include "visibility/direct_visibility.h"

namespace faisceau::app {
namespace {

const char* const kHelp =
    "usage: faisceau bench-error SCENE.json... [--spp 1,4,16,64,256] [--max-sub 4,8] [--kernel exact,fast]\n"
    "                           [--csv OUT.csv] [--plot PREFIX] [--size WxH] [--runs N]\n"
    "                           [--threads T] [--seed S] [--quiet] [--camera NAME]\n"
    "                           [--eye X,Y,Z] [--look-at X,Y,Z] [--up X,Y,Z] [--fov DEG]\n"
    "Speed against error, per scene. The reference is the exact flat image: the\n"
    "exact map (3-G-map, direct visibility) and its exact raster, timed together.\n"
    "Then, if --kernel lists fast (the default list is exact,fast; the exact kernel\n"
    "always runs, as the reference), the same with the fast kernel's map, which is\n"
    "OUTSIDE THE CONTRACT (constructions rounded to doubles: `faisceau map --help`).\n"
    "Then the ray tracer (--shading flat, BVH build included) at each spp, and\n"
    "the beam tracer (flat, BVH and grid included) at each --max-sub (default none;\n"
    "e.g. 4,8: points labelled bt4, bt8 in the plot). For\n"
    "each: the wall time and the process CPU time (medians of --runs, default 1),\n"
    "and against the exact image the RMSE over all channels, the max abs error,\n"
    "the pixels off by more than 1/255 in some channel, and the visible faces\n"
    "(area > 0 in the exact map) that no ray sample hit (CSG objects' faces are\n"
    "not counted: rays meet their true surfaces), or that have no area in\n"
    "the fast map. Scene loading is not timed. The table goes to stdout\n"
    "(Markdown), --csv writes it as CSV, --plot PREFIX draws wall time against\n"
    "RMSE, log-log, one series per scene (and a point per scene for the fast\n"
    "kernel), to PREFIX.svg and PREFIX.png.\n"
    "--threads is the tracers' (default: every core; the map runs on one, with its\n"
    "scene's 3-G-map topology found on a second thread beside it).\n";

constexpr double kOff = 1.0 / 255;  // one step of an 8-bit channel

struct Row {
  std::string scene, method;
  int spp = 0;      // 0: not the ray tracer
  int max_sub = 0;  // the beam tracer's limit; 0: not the beam tracer
  double seconds = 0, cpu_seconds = 0, rmse = 0, max_abs = 0;
  long pixels_off = 0, faces_missed = 0, visible_faces = 0;
};

// A comma-separated list of integers from 1 to `most` (empty when the
// option is absent and `fallback` is empty).
std::vector<int> int_list(const Options& options, const std::string& name, const std::string& fallback, int most) {
  const std::string text = options.value(name).value_or(fallback);
  std::vector<int> out;
  std::size_t start = 0;
  while (!text.empty() && start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    int n = 0;
    const auto [ptr, error] = std::from_chars(text.data() + start, text.data() + end, n);
    if (error != std::errc() || ptr != text.data() + end || n < 1 || n > most)
      throw InputError(name, "expected a comma-separated list of integers from 1 to " + std::to_string(most) +
                                 ", got '" + text + "'");
    out.push_back(n);
    start = end + 1;
  }
  return out;
}

// --kernel: a comma-separated list of exact and fast; true when it lists fast.
bool fast_listed(const Options& options) {
  const std::string text = options.value("--kernel").value_or("exact,fast");
  bool fast = false;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::optional<Kernel> kernel = kernel_named(text.substr(start, end - start));
    if (!kernel) throw InputError("--kernel", "expected a comma-separated list of exact and fast, got '" + text + "'");
    fast |= *kernel == Kernel::fast;
    start = end + 1;
  }
  return fast;
}

// The map of `scene` by `kernel` and its flat raster.
struct FlatImage {
  std::unique_ptr<SceneMap> scene;
  MapData map;
  Image image;
  std::vector<double> area;  // per source face: where the eye sees it, from the exact map (direct_areas)
};
FlatImage flat_image(const Scene& loaded, int width, int height, Kernel kernel) {
  FlatImage out;
  out.scene = std::make_unique<SceneMap>(loaded);
  VisibilityOptions what(kernel);
  what.shadows = false;  // the flat image has none
  DirectVisibility visibility = compute_direct_visibility(*out.scene, width, height, what);
  out.area = direct_areas(out.scene->scene(), visibility);
  out.map = direct_map_data(*out.scene, visibility, width, height);
  out.image = rasterize(out.map, ShadingMode::flat, RasterView{}, print_warning);
  return out;
}

// Process CPU time (every thread, user and system), in seconds.
double cpu_seconds() {
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// Runs `work` `runs` times; the row gets the median wall and CPU times.
template <class Work>
void time_runs(int runs, Row& row, Work work) {
  std::vector<double> wall, cpu;
  for (int i = 0; i < runs; ++i) {
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = cpu_seconds();
    work();
    wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    cpu.push_back(cpu_seconds() - cpu_start);
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  row.seconds = wall[wall.size() / 2];
  row.cpu_seconds = cpu[cpu.size() / 2];
}

void compare(const Image& image, const Image& exact, Row& row) {
  double sum = 0;
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    double worst = 0;
    for (int c = 0; c < 3; ++c) {
      const double e = std::fabs(image.pixels[i][c] - exact.pixels[i][c]);
      sum += e * e;
      worst = std::max(worst, e);
    }
    row.max_abs = std::max(row.max_abs, worst);
    if (worst > kOff) ++row.pixels_off;
  }
  row.rmse = std::sqrt(sum / (3.0 * double(image.pixels.size())));
}

std::string number(double x) {
  char s[32];
  std::snprintf(s, sizeof s, "%.4g", x);
  return s;
}

// The rows of one scene: the exact method, the fast kernel's (if `fast`),
// then the ray tracer at each spp.
std::vector<Row> bench_scene(const Options& options, const std::string& path, const std::vector<int>& spps,
                             const std::vector<int>& max_subs, bool fast, int runs, RaytraceSettings settings,
                             bool quiet) {
  int width = 0, height = 0;
  const Scene loaded = load_scene_option(options, path, width, height);
  settings.width = width, settings.height = height;
  Row exact_row{std::filesystem::path(path).stem().string(), "exact map + raster"};

  // The exact flat image, timed from a copy of the loaded scene to the raster.
  FlatImage reference;
  time_runs(runs, exact_row, [&] { reference = flat_image(loaded, width, height, Kernel::exact); });
  const Image& exact = reference.image;
  const std::vector<double>& area = reference.area;
  exact_row.visible_faces = long(std::count_if(area.begin(), area.end(), [](double a) { return a > 0; }));
  std::printf("%s: %dx%d, %zu scene faces, %ld visible (area > 0 in the exact map)\n", exact_row.scene.c_str(), width,
              height, loaded.faces.size(), exact_row.visible_faces);

  std::vector<Row> rows = {exact_row};
  if (fast) {
    Row row = exact_row;
    row.method = "fast map + raster";
    FlatImage approximate;
    time_runs(runs, row, [&] { approximate = flat_image(loaded, width, height, Kernel::fast); });
    compare(approximate.image, exact, row);
    const std::vector<double>& fast_area = approximate.area;
    for (std::size_t f = 0; f < area.size(); ++f)
      if (area[f] > 0 && !(fast_area[f] > 0)) ++row.faces_missed;
    rows.push_back(row);
  }
  // The ray tracer meets CSG objects on their true surfaces, never their
  // tessellated faces: those are not counted as missed.
  std::vector<bool> traced_as_csg(area.size(), false);
  for (const Object& o : loaded.objects)
    if (o.csg >= 0) std::fill_n(traced_as_csg.begin() + o.first_source, o.source_count, true);
  for (const int spp : spps) {
    settings.spp = spp;
    RaytraceResult result;
    Row row = exact_row;
    row.method = "ray tracing", row.spp = spp;
    time_runs(runs, row, [&] {
      Progress progress(exact_row.scene + ": raytrace --spp " + std::to_string(spp), "rows", std::size_t(height), quiet);
      settings.progress = &progress;
      const RayTracer tracer(loaded, ShadingMode::flat);
      result = tracer.render(settings);
    });
    compare(result.image, exact, row);
    for (std::size_t f = 0; f < area.size(); ++f)
      if (area[f] > 0 && !result.seen[f] && !traced_as_csg[f]) ++row.faces_missed;
    rows.push_back(row);
  }
  for (const int max_sub : max_subs) {
    BeamTraceSettings beam;
    beam.width = width, beam.height = height, beam.max_sub = max_sub, beam.threads = settings.threads;
    BeamTraceResult result;
    Row row = exact_row;
    row.method = "beam tracing", row.max_sub = max_sub;
    time_runs(runs, row, [&] {
      Progress progress(exact_row.scene + ": beamtrace --max-sub " + std::to_string(max_sub), "tiles",
                        std::size_t(BeamTracer::tile_count(width, height)), quiet);
      beam.progress = &progress;
      const BeamTracer tracer(loaded, ShadingMode::flat);
      result = tracer.render(beam);
    });
    compare(result.image, exact, row);
    for (std::size_t f = 0; f < area.size(); ++f)
      if (area[f] > 0 && !result.seen[f]) ++row.faces_missed;
    rows.push_back(row);
  }
  return rows;
}

// One colour per scene in the plot.
glm::dvec3 palette(std::size_t i) {
  static const glm::dvec3 colours[] = {{0.80, 0.20, 0.10}, {0.10, 0.35, 0.80}, {0.15, 0.60, 0.20}, {0.55, 0.25, 0.65},
                                       {0.90, 0.55, 0.00}, {0.00, 0.60, 0.65}, {0.45, 0.30, 0.15}, {0.85, 0.30, 0.60}};
  return colours[i % (sizeof colours / sizeof colours[0])];
}

int run_bench_error(const Args& args) {
  std::set<std::string> valued = kCameraOptions;
  valued.insert(
      {"--size", "--max-depth", "--spp", "--max-sub", "--kernel", "--csv", "--plot", "--runs", "--threads", "--seed"});
  const Options options(args, valued, {"--help", "--quiet"});
  if (options.flag("--help")) {
    std::fputs(kHelp, stdout);
    std::fputs(kCameraHelp, stdout);
    return 0;
  }
  if (options.positional().empty()) throw InputError("SCENE", "missing argument");
  const std::vector<int> spps = int_list(options, "--spp", "1,4,16,64,256", 1 << 20);
  const std::vector<int> max_subs = int_list(options, "--max-sub", "", 16);
  for (const int max_sub : max_subs) check_max_sub(max_sub);
  const bool fast = fast_listed(options);
  const int runs = options.int_value("--runs", 1);
  if (runs < 1 || runs > 100) throw InputError("--runs", "must be between 1 and 100");
  RaytraceSettings settings;
  settings.threads = threads_option(options);
  const int seed = options.int_value("--seed", 0);
  if (seed < 0) throw InputError("--seed", "must be 0 or more");
  settings.seed = std::uint64_t(seed);
  const bool quiet = options.flag("--quiet");

  std::vector<std::vector<Row>> scenes;
  for (const std::string& path : options.positional())
    scenes.push_back(bench_scene(options, path, spps, max_subs, fast, runs, settings, quiet));

  std::printf("\n| scene | method | spp | seconds | CPU seconds | RMSE | max abs error | pixels off > 1/255 | visible "
              "faces missed |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|\n");
  std::ostringstream csv;
  csv.precision(17);
  csv << "scene,method,spp,seconds,cpu_seconds,rmse,max_abs,pixels_off,faces_missed,visible_faces\n";
  for (const auto& rows : scenes)
    for (const Row& r : rows) {
      const std::string spp = r.spp ? std::to_string(r.spp) : "";
      const std::string method = r.max_sub ? r.method + " (max-sub " + std::to_string(r.max_sub) + ")" : r.method;
      std::printf("| %s | %s | %s | %.3f | %.3f | %s | %s | %ld | %ld |\n", r.scene.c_str(), method.c_str(),
                  r.spp ? spp.c_str() : "—", r.seconds, r.cpu_seconds, number(r.rmse).c_str(),
                  number(r.max_abs).c_str(), r.pixels_off, r.faces_missed);
      csv << r.scene << "," << method << "," << spp << "," << r.seconds << "," << r.cpu_seconds << "," << r.rmse
          << "," << r.max_abs << "," << r.pixels_off << "," << r.faces_missed << "," << r.visible_faces << "\n";
    }
  if (const auto path = options.value("--csv"))
    write_file_atomically(*path, [&](std::ostream& out) { out << csv.str(); });
  if (const auto prefix = options.value("--plot")) {
    LogLogPlot plot;
    plot.title = fast ? "speed against error: the fast kernel and ray tracing (flat, Embree) against the exact image"
                      : "speed against error: ray tracing (flat, Embree) against the exact image";
    plot.x_label = fast ? "wall time (s); points labelled with samples per pixel, or \"fast\" for the fast kernel"
                        : "wall time (s); points labelled with samples per pixel";
    if (!max_subs.empty()) {
      plot.title += ", and beam tracing";
      plot.x_label += "; btN: the beam tracer at max-sub N";
    }
    plot.y_label = "RMSE against the exact flat image";
    plot.marker_legend = "exact (error 0)";
    for (std::size_t i = 0; i < scenes.size(); ++i) {
      PlotSeries traced{scenes[i].front().scene, palette(i), {}};
      for (const Row& r : scenes[i])
        if (r.spp) traced.points.push_back({r.seconds, r.rmse, std::to_string(r.spp)});
      plot.series.push_back(traced);
      // The beam tracer: its own line in the scene's colour, labelled by max-sub.
      PlotSeries beams{"", palette(i), {}};
      for (const Row& r : scenes[i])
        if (r.max_sub) beams.points.push_back({r.seconds, r.rmse, "bt" + std::to_string(r.max_sub)});
      if (!beams.points.empty()) plot.series.push_back(beams);
      plot.markers.push_back({scenes[i].front().seconds, "", palette(i)});
      // The fast kernel: a point labelled "fast" in the scene's colour (no
      // legend entry of its own), or a labelled line when it made no error.
      if (fast && scenes[i][1].rmse > 0)
        plot.series.push_back({"", palette(i), {{scenes[i][1].seconds, scenes[i][1].rmse, "fast"}}});
      else if (fast)
        plot.markers.push_back({scenes[i][1].seconds, "fast", palette(i)});
    }
    write_file_atomically(*prefix + ".svg", [&](std::ostream& out) { write_plot_svg(plot, out); });
    write_file_atomically(*prefix + ".png", [&](std::ostream& out) { write_plot_png(plot, out); });
  }
  return 0;
}

}  // namespace

FAISCEAU_COMMAND(bench_error, "bench-error", "speed against error: ray tracing against the exact image",
                 run_bench_error);

}  // namespace faisceau::app
