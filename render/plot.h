// Log-log scatter plots (speed against error, `bench-error`), drawn with
// Cairo to SVG and PNG: decade grid lines, one polyline of labelled points
// per series, and vertical lines for methods with no error to plot.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace faisceau {

struct PlotPoint {
  double x = 1, y = 1;  // both > 0 (others are not drawn)
  std::string label;    // written beside the point
};

struct PlotSeries {
  std::string name;  // in the legend (none when empty)
  glm::dvec3 color{0, 0, 0};
  std::vector<PlotPoint> points;  // joined in order
};

// A dashed vertical line at x, e.g. a method whose error is 0.
struct PlotMarker {
  double x = 1;
  std::string label;  // written along the line, if any
  glm::dvec3 color{0, 0, 0};
};

struct LogLogPlot {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
  std::vector<PlotMarker> markers;
  std::string marker_legend;  // what the dashed lines are, in the legend (if any)
};

// The plot is 780 x 460 (SVG points, PNG pixels). Both throw
// std::runtime_error if Cairo fails.
void write_plot_svg(const LogLogPlot& plot, std::ostream& out);
void write_plot_png(const LogLogPlot& plot, std::ostream& out);

}  // namespace faisceau
