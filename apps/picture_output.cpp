#include "apps/picture_output.h"

#include "gmap/atomic_file.h"
#include "gmap/diagnostics.h"
#include "gmap/progress.h"
#include "render/image.h"
#include "render/vector_picture.h"

namespace faisceau::app {

const std::set<std::string> kPictureOptions = {"--shading", "--output", "--max-pixels"};
const std::set<std::string> kPictureFlags = {"--edges", "--linear", "--srgb", "--quiet"};

const char* const kPictureHelp =
    "  --shading lit|flat  lit (default): ambient + Lambert from the point lights, with\n"
    "                      shadows where the map has them, mirrors and glass along\n"
    "                      each region's path; flat: the material colours\n"
    "  --edges             (.svg, .pdf) stroke the map's visible edges by kind\n"
    "  --linear            (.png, .svg, .pdf) store linear values (default: sRGB-\n"
    "                      encoded for viewing; .pfm is always linear); --srgb, the\n"
    "                      default, is accepted with a warning\n"
    "  --quiet             no progress on stderr\n"
    "  --max-pixels N      (.png, .pfm) the largest raster allowed (default 2^28 =\n"
    "                      268435456 pixels, 6 GiB of memory)\n"
    ".svg and .pdf are vector pictures (coordinates to better than 1e-6 px, one\n"
    "colour per region, evaluated at one point inside it); .png and .pfm are the\n"
    "exact box filter of the picture: each pixel the area-weighted sum of the colours\n"
    "of the regions inside it; lit shading is evaluated at the centroid of each\n"
    "region's part of a pixel.\n";

PictureOutput picture_output(const Options& options) {
  PictureOutput out;
  out.path = options.output();
  out.extension = extension_of(out.path);
  const bool vector = out.extension == ".svg" || out.extension == ".pdf";
  const bool raster = out.extension == ".png" || out.extension == ".pfm";
  if (!vector && !raster) throw InputError("-o", "expected a .svg, .pdf, .png or .pfm file, got '" + out.path + "'");
  const std::string shading = options.value("--shading").value_or("lit");
  if (shading != "lit" && shading != "flat") throw InputError("--shading", "expected flat or lit, got '" + shading + "'");
  out.mode = shading == "lit" ? ShadingMode::lit : ShadingMode::flat;
  out.edges = options.flag("--edges");
  out.quiet = options.flag("--quiet");
  out.max_pixels = max_raster_pixels(options);
  if (out.edges && !vector) throw InputError("--edges", "applies to .svg and .pdf output only");
  out.encoding = color_encoding(options, out.extension);
  return out;
}

void draw_picture(const MapData& map, const PictureOutput& output, const RasterView& view, std::ostream& out,
                  const RegionColorAt* color_at) {
  if (output.extension == ".svg" || output.extension == ".pdf") {
    VectorStyle style;
    style.fill = region_colors(map, output.mode, print_warning);
    style.encoding = output.encoding;
    style.edges = output.edges;
    style.window = view.window;
    style.width = view.width;
    style.height = view.height;
    if (output.extension == ".svg") write_svg(map, style, out);
    else write_pdf(map, style, out);
    return;
  }
  const int columns = view.width != 0 ? view.width : map.width, rows = view.height != 0 ? view.height : map.height;
  check_raster_pixels(columns, rows, output.max_pixels);
  // Cairo's image surfaces, which write the PNG, stop at 32767 a side.
  if (output.extension == ".png" && (columns > 32767 || rows > 32767))
    throw InputError("--size", "a PNG is at most 32767 pixels a side (write a .pfm for larger rasters)");
  Progress progress("raster", "rows", std::size_t(rows), output.quiet);
  const Image image = color_at ? rasterize(map, *color_at, view, &progress)
                               : rasterize(map, output.mode, view, print_warning, &progress);
  progress.finish();
  if (output.extension == ".png") write_png(image, out, output.encoding);
  else write_pfm(image, out);
}

void write_picture(const MapData& map, const PictureOutput& output, const RasterView& view) {
  write_file_atomically(output.path, [&](std::ostream& out) { draw_picture(map, output, view, out); });
}

}  // namespace faisceau::app
