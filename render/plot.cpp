#include "render/plot.h"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace faisceau {
namespace {

constexpr double kWidth = 780, kHeight = 460;
// Margins around the axes; the legend goes in the right one.
constexpr double kLeft = 72, kRight = 150, kTop = 36, kBottom = 52;

cairo_status_t to_stream(void* closure, const unsigned char* data, unsigned int length) {
  auto& out = *static_cast<std::ostream*>(closure);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(length));
  return out ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

// Whole decades [lo, hi] (powers of ten) holding every value, at least one apart.
void decades(const std::vector<double>& values, int& lo, int& hi) {
  double vmin = std::numeric_limits<double>::infinity(), vmax = 0;
  for (const double v : values)
    if (v > 0 && std::isfinite(v)) vmin = std::min(vmin, v), vmax = std::max(vmax, v);
  if (vmax == 0) vmin = vmax = 1;
  lo = int(std::floor(std::log10(vmin)));
  hi = int(std::ceil(std::log10(vmax)));
  if (hi <= lo) hi = lo + 1;
}

std::string decade_label(int k) {
  char s[32];
  if (k >= -3 && k <= 3) std::snprintf(s, sizeof s, "%g", std::pow(10.0, k));
  else std::snprintf(s, sizeof s, "1e%d", k);
  return s;
}

void set_color(cairo_t* cr, const glm::dvec3& c) { cairo_set_source_rgb(cr, c.x, c.y, c.z); }

void text_at(cairo_t* cr, const std::string& text, double x, double y, double align_x, double align_y) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  cairo_move_to(cr, x - align_x * e.width - e.x_bearing, y - align_y * e.height - e.y_bearing);
  cairo_show_text(cr, text.c_str());
}

void draw(cairo_t* cr, const LogLogPlot& plot) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);

  std::vector<double> xs, ys;
  for (const auto& s : plot.series)
    for (const auto& p : s.points)
      if (p.x > 0 && p.y > 0) xs.push_back(p.x), ys.push_back(p.y);
  for (const auto& m : plot.markers) xs.push_back(m.x);
  int x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  decades(xs, x0, x1);
  decades(ys, y0, y1);
  const double left = kLeft, right = kWidth - kRight, top = kTop, bottom = kHeight - kBottom;
  auto px = [&](double x) { return left + (std::log10(x) - x0) / (x1 - x0) * (right - left); };
  auto py = [&](double y) { return bottom - (std::log10(y) - y0) / (y1 - y0) * (bottom - top); };

  // Grid and decade labels.
  cairo_set_font_size(cr, 11);
  cairo_set_line_width(cr, 0.5);
  for (int k = x0; k <= x1; ++k) {
    const double x = px(std::pow(10.0, k));
    cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
    cairo_move_to(cr, x, top), cairo_line_to(cr, x, bottom), cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    text_at(cr, decade_label(k), x, bottom + 6, 0.5, 0);
  }
  for (int k = y0; k <= y1; ++k) {
    const double y = py(std::pow(10.0, k));
    cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
    cairo_move_to(cr, left, y), cairo_line_to(cr, right, y), cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    text_at(cr, decade_label(k), left - 6, y, 1, 0.5);
  }
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, left, top, right - left, bottom - top);
  cairo_stroke(cr);

  // Axis titles and the title.
  cairo_set_font_size(cr, 12);
  text_at(cr, plot.x_label, (left + right) / 2, kHeight - 8, 0.5, 1);
  cairo_save(cr);
  cairo_translate(cr, 16, (top + bottom) / 2);
  cairo_rotate(cr, -M_PI / 2);
  text_at(cr, plot.y_label, 0, 0, 0.5, 0.5);
  cairo_restore(cr);
  cairo_set_font_size(cr, 13);
  text_at(cr, plot.title, (left + right) / 2, 10, 0.5, 0);

  // Markers: dashed vertical lines, labelled along their top.
  cairo_set_font_size(cr, 10);
  for (const auto& m : plot.markers) {
    const double x = px(m.x);
    set_color(cr, m.color);
    const double dash[] = {4, 3};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_move_to(cr, x, top), cairo_line_to(cr, x, bottom), cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    if (m.label.empty()) continue;
    cairo_save(cr);
    cairo_translate(cr, x - 3, top + 4);
    cairo_rotate(cr, -M_PI / 2);
    text_at(cr, m.label, 0, 0, 1, 1);  // reads upwards, left of the line
    cairo_restore(cr);
  }

  // Series: polylines through labelled points.
  for (const auto& s : plot.series) {
    set_color(cr, s.color);
    cairo_set_line_width(cr, 1.2);
    bool first = true;
    for (const auto& p : s.points) {
      if (!(p.x > 0 && p.y > 0)) continue;
      if (first) cairo_move_to(cr, px(p.x), py(p.y));
      else cairo_line_to(cr, px(p.x), py(p.y));
      first = false;
    }
    cairo_stroke(cr);
    for (const auto& p : s.points) {
      if (!(p.x > 0 && p.y > 0)) continue;
      cairo_arc(cr, px(p.x), py(p.y), 3, 0, 2 * M_PI);
      cairo_fill(cr);
      text_at(cr, p.label, px(p.x) + 5, py(p.y) - 4, 0, 1);
    }
  }

  // Legend, right of the axes.
  cairo_set_font_size(cr, 11);
  double y = top + 6;
  for (const auto& s : plot.series) {
    if (s.name.empty()) continue;
    set_color(cr, s.color);
    cairo_arc(cr, right + 14, y, 3, 0, 2 * M_PI);
    cairo_fill(cr);
    text_at(cr, s.name, right + 22, y, 0, 0.5);
    y += 16;
  }
  if (!plot.marker_legend.empty()) {
    cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
    const double dash[] = {4, 3};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_set_line_width(cr, 1);
    cairo_move_to(cr, right + 14, y - 6), cairo_line_to(cr, right + 14, y + 6), cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    text_at(cr, plot.marker_legend, right + 22, y, 0, 0.5);
  }
}

void check(cairo_surface_t* surface, const char* what) {
  const cairo_status_t status = cairo_surface_status(surface);
  if (status != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(surface);
    throw std::runtime_error(std::string(what) + ": " + cairo_status_to_string(status));
  }
}

}  // namespace

void write_plot_svg(const LogLogPlot& plot, std::ostream& out) {
  cairo_surface_t* surface = cairo_svg_surface_create_for_stream(to_stream, &out, kWidth, kHeight);
  check(surface, "SVG plot");
  cairo_t* cr = cairo_create(surface);
  draw(cr, plot);
  cairo_destroy(cr);
  cairo_surface_finish(surface);  // writes the file
  check(surface, "SVG plot");
  cairo_surface_destroy(surface);
}

void write_plot_png(const LogLogPlot& plot, std::ostream& out) {
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, int(kWidth), int(kHeight));
  check(surface, "PNG plot");
  cairo_t* cr = cairo_create(surface);
  draw(cr, plot);
  cairo_destroy(cr);
  const cairo_status_t status = cairo_surface_write_to_png_stream(surface, to_stream, &out);
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS) throw std::runtime_error(std::string("PNG plot: ") + cairo_status_to_string(status));
}

}  // namespace faisceau
