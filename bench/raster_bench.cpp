// Speed of the exact raster (render/raster.h) against Cairo filling the
// same regions as paths (image surface, default antialiasing, nonzero
// winding), on map files written by `faisceau map`.
//   raster_bench [--runs N] [--size WxH]... MAP.json...
// Prints one Markdown table row per map and size: median wall times.
#include <cairo.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "gmap/map_file.h"
#include "render/raster.h"

namespace {

using namespace faisceau;

template <class Work>
double median_seconds(int runs, Work work) {
  std::vector<double> t;
  for (int i = 0; i < runs; ++i) {
    const auto start = std::chrono::steady_clock::now();
    work();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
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
  std::printf("| map | regions | size | raster flat (s) | raster lit (s) | Cairo fill (s) | flat / Cairo |\n");
  std::printf("|---|---:|---|---:|---:|---:|---:|\n");
  for (const std::string& path : maps) {
    const MapData map = read_map_file(path, nullptr);
    const std::string name = std::filesystem::path(path).stem().string();
    for (const auto& [w, h] : sizes) {
      const RasterView view{std::nullopt, w, h};
      const double flat = median_seconds(runs, [&] { rasterize(map, ShadingMode::flat, view, nullptr); });
      const double lit = median_seconds(runs, [&] { rasterize(map, ShadingMode::lit, view, nullptr); });
      const double cairo = median_seconds(runs, [&] { cairo_fill(map, w, h); });
      std::printf("| %s | %zu | %dx%d | %.3f | %.3f | %.3f | %.2f |\n", name.c_str(), map.regions.size(), w, h, flat,
                  lit, cairo, flat / cairo);
      std::fflush(stdout);
    }
  }
  return 0;
}
