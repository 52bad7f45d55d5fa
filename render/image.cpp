#include "render/image.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>

#include <cairo.h>

#include "gmap/diagnostics.h"

namespace faisceau {
namespace {

cairo_status_t to_stream(void* closure, const unsigned char* data, unsigned int length) {
  auto* out = static_cast<std::ostream*>(closure);
  out->write(reinterpret_cast<const char*>(data), std::streamsize(length));
  return *out ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

bool little_endian_host() {
  const std::uint32_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

}  // namespace

unsigned char png_channel(double v, ColorEncoding encoding) {
  return static_cast<unsigned char>(std::lround(encoded(v, encoding) * 255));
}

void write_png(const Image& image, std::ostream& out, ColorEncoding encoding) {
  // Cairo's RGB24 surface: one native-endian 32-bit word per pixel, 0x00RRGGBB.
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, image.width, image.height);
  cairo_surface_flush(surface);
  unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int y = 0; y < image.height; ++y) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + std::ptrdiff_t(y) * stride);
    for (int x = 0; x < image.width; ++x) {
      const glm::dvec3& c = image.at(x, y);
      row[x] = std::uint32_t(png_channel(c.r, encoding)) << 16 | std::uint32_t(png_channel(c.g, encoding)) << 8 |
               std::uint32_t(png_channel(c.b, encoding));
    }
  }
  cairo_surface_mark_dirty(surface);
  const cairo_status_t status = cairo_surface_write_to_png_stream(surface, to_stream, &out);
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS) throw std::runtime_error(std::string("PNG: ") + cairo_status_to_string(status));
}

void write_pfm(const Image& image, std::ostream& out) {
  out << "PF\n" << image.width << ' ' << image.height << "\n-1.0\n";  // negative scale: little-endian
  std::vector<float> row(std::size_t(image.width) * 3);
  for (int y = image.height - 1; y >= 0; --y) {
    for (int x = 0; x < image.width; ++x)
      for (int c = 0; c < 3; ++c) row[std::size_t(x) * 3 + c] = float(image.at(x, y)[c]);
    if (!little_endian_host())
      for (float& v : row) {
        std::uint32_t bits;
        std::memcpy(&bits, &v, 4);
        bits = __builtin_bswap32(bits);
        std::memcpy(&v, &bits, 4);
      }
    out.write(reinterpret_cast<const char*>(row.data()), std::streamsize(row.size() * sizeof(float)));
  }
}

Image read_pfm(const std::string& bytes, const std::string& display) {
  std::istringstream in(bytes);
  std::string magic;
  int w = 0, h = 0;
  double scale = 0;
  if (!(in >> magic >> w >> h >> scale) || magic != "PF" || w <= 0 || h <= 0 || scale == 0)
    throw InputError(display, "not a 3-channel PFM file");
  in.get();  // the single whitespace after the header
  const std::size_t offset = std::size_t(in.tellg());
  const std::size_t need = std::size_t(w) * std::size_t(h) * 12;
  if (bytes.size() < offset + need) throw InputError(display, "truncated PFM data");
  const bool swap = (scale < 0) != little_endian_host();
  Image image(w, h);
  const char* p = bytes.data() + offset;
  for (int y = h - 1; y >= 0; --y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c, p += 4) {
        std::uint32_t bits;
        std::memcpy(&bits, p, 4);
        if (swap) bits = __builtin_bswap32(bits);
        float v;
        std::memcpy(&v, &bits, 4);
        image.at(x, y)[c] = v;
      }
  return image;
}

}  // namespace faisceau
