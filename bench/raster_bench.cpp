// Speed of the exact raster (render/raster.h) against Cairo filling the
// same regions as paths (image surface, default antialiasing, nonzero
// winding), on map files written by `faisceau map`.
//   raster_bench [--runs N] [--size WxH]... MAP.json...
// Prints one Markdown table row per map and size: medians of the process's
// CPU time (user + system: page faults included), which a machine shared
// with other jobs disturbs far less than wall time; all of it is one
// thread.
#include <cairo.h>

#include <algorithm>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "gmap/map_file.h"
#include "render/raster.h"

namespace {

using namespace faisceau;

double cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

template <class Work>
double median_seconds(int runs, Work work) {
  std::vector<double> t;
  for (int i = 0; i < runs; ++i) {
    const double start = cpu_seconds();
    work();
    t.push_back(cpu_seconds() - start);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// Every region filled as one path, in map order, onto a fresh surface.
void cairo_fill(const MapData& map, int width, int height) {
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  cairo_t* cr = cairo_create(surface);
  cairo_scale(cr, double(width) / map.width, double(height) / map.height);
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
  for (const Region& r : map.regions) {
    for (const Ring& ring : r.rings) {
      cairo_move_to(cr, ring[0].x, ring[0].y);
      for (std::size_t i = 1; i < ring.size(); ++i) cairo_line_to(cr, ring[i].x, ring[i].y);
      cairo_close_path(cr);
    }
    cairo_set_source_rgb(cr, r.color.r, r.color.g, r.color.b);
    cairo_fill(cr);
  }
  cairo_surface_flush(surface);
  cairo_destroy(cr);
  cairo_surface_destroy(surface);
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 3;
  std::vector<std::pair<int, int>> sizes;
  std::vector<std::string> maps;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) runs = std::atoi(argv[++i]);
    else if (a == "--size" && i + 1 < argc) {
      int w = 0, h = 0;
      if (std::sscanf(argv[++i], "%dx%d", &w, &h) != 2 || w < 1 || h < 1) return 2;
      sizes.emplace_back(w, h);
    } else maps.push_back(a);
  }
  if (maps.empty() || runs < 1) {
    std::fprintf(stderr, "usage: raster_bench [--runs N] [--size WxH]... MAP.json...\n");
    return 2;
  }
  if (sizes.empty()) sizes = {{1024, 768}, {4096, 3072}};
  std::printf("| map | regions | size | raster flat (s) | raster lit (s) | Cairo fill (s) | flat / Cairo | double image alone (s) |\n");
  std::printf("|---|---:|---|---:|---:|---:|---:|---:|\n");
  for (const std::string& path : maps) {
    const MapData map = read_map_file(path, nullptr);
    const std::string name = std::filesystem::path(path).stem().string();
    for (const auto& [w, h] : sizes) {
      const RasterView view{std::nullopt, w, h};
      const double flat = median_seconds(runs, [&] { rasterize(map, ShadingMode::flat, view, nullptr); });
      const double lit = median_seconds(runs, [&] { rasterize(map, ShadingMode::lit, view, nullptr); });
      const double cairo = median_seconds(runs, [&] { cairo_fill(map, w, h); });
      // The floor under any double-precision raster: making its W x H image.
      const double memory = median_seconds(runs, [&] {
        const Image image(w, h);
        volatile double last = image.pixels.back().x;
        (void)last;
      });
      std::printf("| %s | %zu | %dx%d | %.3f | %.3f | %.3f | %.2f | %.3f |\n", name.c_str(), map.regions.size(), w, h,
                  flat, lit, cairo, flat / cairo, memory);
      std::fflush(stdout);
    }
  }
  return 0;
}
