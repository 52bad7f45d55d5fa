// How linear colour values are stored for viewing (docs/cli.md,
// "Images"): PNG, SVG, PDF and the inspector encode them with the sRGB
// transfer function by default, or keep them linear (`--linear`); PFM is
// always linear.
#pragma once

#include <algorithm>
#include <cmath>

namespace faisceau {

enum class ColorEncoding { linear, srgb };

// A linear channel clamped to [0, 1] (NaN: 0), then encoded.
inline double encoded(double linear, ColorEncoding encoding) {
  const double v = std::clamp(std::isnan(linear) ? 0.0 : linear, 0.0, 1.0);
  if (encoding == ColorEncoding::linear) return v;
  return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
}

}  // namespace faisceau
