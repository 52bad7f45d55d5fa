// An RGB image in linear floating point, and its files (docs/cli.md,
// "Images"): PNG stores channels clamped to [0, 1], x255 rounded, no gamma
// unless sRGB encoding is asked for (for viewing); PFM stores the floats,
// three channels, little-endian, rows bottom to top.
#pragma once

#include <cstddef>
#include <ostream>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "render/color_encoding.h"

namespace faisceau {

struct Image {
  int width = 0, height = 0;
  std::vector<glm::dvec3> pixels;  // row-major, row 0 at the top

  Image() = default;
  Image(int w, int h, const glm::dvec3& fill = glm::dvec3(0))
      : width(w), height(h), pixels(std::size_t(w) * std::size_t(h), fill) {}
  glm::dvec3& at(int x, int y) { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
  const glm::dvec3& at(int x, int y) const { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
};

void write_png(const Image& image, std::ostream& out, ColorEncoding encoding = ColorEncoding::srgb);
void write_pfm(const Image& image, std::ostream& out);

// Reads a PFM written by write_pfm (or any 3-channel PFM, either byte
// order). Throws InputError naming `display` on a malformed file.
Image read_pfm(const std::string& bytes, const std::string& display);

// The 8-bit value a channel is stored as in a PNG.
unsigned char png_channel(double linear, ColorEncoding encoding);

}  // namespace faisceau
