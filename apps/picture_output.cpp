#include "apps/picture_output.h"

#include <cmath>
#include <cstdlib>

#include "gmap/atomic_file.h"
#include "gmap/diagnostics.h"
#include "gmap/progress.h"
#include "render/vector_picture.h"

namespace faisceau::app {

const std::set<std::string> kPictureOptions = {"--shading", "--output", "--max-pixels", "--edge-kinds",
                                               "--edge-style", "--format"};
const std::set<std::string> kPictureFlags = {"--edges", "--linear", "--srgb", "--quiet", "--no-data-path"};

const char* const kPictureHelp =
    "  --shading lit|flat  lit (default): ambient + Lambert from the point lights, with\n"
    "                      shadows where the map has them, mirrors and glass along\n"
    "                      each region's path; flat: the material colours\n"
    "  --edges             (.svg, .pdf) stroke the map's silhouette, boundary and\n"
    "                      crease edges, each kind's edges chained into polylines\n"
    "  --edge-kinds LIST   (.svg, .pdf) stroke these kinds instead, e.g.\n"
    "                      silhouette,boundary,crease,shadow (kinds: silhouette,\n"
    "                      crease, boundary, intersection, shadow, reflection,\n"
    "                      refraction, screen; or all)\n"
    "  --edge-style KIND:width=W,color=#rrggbb,dash=A/B\n"
    "                      (repeatable) one kind's stroke (KIND may be all): width\n"
    "                      in output px, a display colour, dash and gap in px (or\n"
    "                      dash=none); any of the three\n"
    "  --no-data-path      (.svg) no data-path attribute on the regions\n"
    "  --linear            (.png, .svg, .pdf) store linear values (default: sRGB-\n"
    "                      encoded for viewing; .pfm is always linear); --srgb, the\n"
    "                      default, is accepted with a warning\n"
    "  --quiet             no progress on stderr\n"
    "  --format svg|pdf|png|pfm\n"
    "                      with -o - (standard output): what to write there\n"
    "  --max-pixels N      (.png, .pfm) the largest raster allowed (default 2^28 =\n"
    "                      268435456 pixels, 6 GiB of memory)\n"
    ".svg and .pdf are vector pictures (coordinates to better than 1e-6 px, one\n"
    "colour per region, evaluated at one point inside it); .png and .pfm are the\n"
    "exact box filter of the picture: each pixel the area-weighted sum of the colours\n"
    "of the regions inside it; lit shading is evaluated at the centroid of each\n"
    "region's part of a pixel.\n";

namespace {

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts(1);
  for (const char c : text) {
    if (c == separator) parts.emplace_back();
    else parts.back() += c;
  }
  return parts;
}

std::vector<std::string> kind_names() {
  std::vector<std::string> names;
  for (std::size_t k = 0; k < kEdgeKindCount; ++k) names.push_back(edge_kind_name(EdgeKind(k)));
  return names;
}

// A kind's name, or `all`: the kinds it names.
EdgeKindSet kinds_named(const std::string& option, const std::string& name) {
  EdgeKindSet kinds{};
  if (name == "all") {
    kinds.fill(true);
    return kinds;
  }
  const auto kind = edge_kind_from_name(name);
  if (!kind) {
    std::string list;
    for (const std::string& n : kind_names()) list += n + ", ";
    throw InputError(option, "unknown edge kind '" + name + "'" + did_you_mean(name, kind_names()) +
                                 " (kinds: " + list + "or all)");
  }
  kinds[std::size_t(*kind)] = true;
  return kinds;
}

EdgeKindSet edge_kinds_option(const Options& options) {
  const auto list = options.value("--edge-kinds");
  if (!list) return options.flag("--edges") ? default_edge_kinds() : EdgeKindSet{};
  EdgeKindSet kinds{};
  for (const std::string& name : split(*list, ','))
    for (std::size_t k = 0; k < kEdgeKindCount; ++k) kinds[k] = kinds[k] || kinds_named("--edge-kinds", name)[k];
  return kinds;
}

// A finite number >= 0 (> 0 if `positive`), all of `text`.
double length_of(const std::string& text, bool positive, const std::string& what) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v) || v < 0 || (positive && v == 0))
    throw InputError("--edge-style", what + ": expected a " + (positive ? "positive" : "non-negative") +
                                         " number of pixels, got '" + text + "'");
  return v;
}

// KIND:width=W,color=#rrggbb,dash=A/B (any of them), applied to `strokes`.
void apply_edge_style(const std::string& text, std::array<EdgeStroke, kEdgeKindCount>& strokes) {
  const auto colon = text.find(':');
  if (colon == std::string::npos || colon + 1 == text.size())
    throw InputError("--edge-style", "expected KIND:width=W,color=#rrggbb,dash=A/B, got '" + text + "'");
  const EdgeKindSet kinds = kinds_named("--edge-style", text.substr(0, colon));
  for (const std::string& item : split(text.substr(colon + 1), ',')) {
    const auto eq = item.find('=');
    const std::string key = item.substr(0, eq), value = eq == std::string::npos ? "" : item.substr(eq + 1);
    if (eq == std::string::npos || (key != "width" && key != "color" && key != "dash"))
      throw InputError("--edge-style", "unknown setting '" + item + "'" +
                                           did_you_mean(key, std::vector<std::string>{"width", "color", "dash"}) +
                                           " (settings: width=W, color=#rrggbb, dash=A/B or dash=none)");
    for (std::size_t k = 0; k < kEdgeKindCount; ++k) {
      if (!kinds[k]) continue;
      EdgeStroke& stroke = strokes[k];
      if (key == "width") {
        stroke.width = length_of(value, false, "width");
      } else if (key == "color") {
        const bool hex = value.size() == 7 && value[0] == '#' &&
                         value.find_first_not_of("0123456789abcdefABCDEF", 1) == std::string::npos;
        if (!hex) throw InputError("--edge-style", "color: expected #rrggbb, got '" + value + "'");
        for (int c = 0; c < 3; ++c) stroke.color[c] = std::stoi(value.substr(1 + 2 * c, 2), nullptr, 16) / 255.0;
      } else if (value == "none") {
        stroke.dash = stroke.gap = 0;
      } else {
        const std::vector<std::string> parts = split(value, '/');
        if (parts.size() != 2) throw InputError("--edge-style", "dash: expected A/B or none, got '" + value + "'");
        stroke.dash = length_of(parts[0], true, "dash");
        stroke.gap = length_of(parts[1], true, "dash");
      }
    }
  }
}

}  // namespace

bool PictureOutput::edges() const {
  for (const bool k : edge_kinds)
    if (k) return true;
  return false;
}

ShadingMode shading_option(const Options& options) {
  const std::string shading = options.value("--shading").value_or("lit");
  if (shading != "lit" && shading != "flat") throw InputError("--shading", "expected flat or lit, got '" + shading + "'");
  return shading == "lit" ? ShadingMode::lit : ShadingMode::flat;
}

PictureOutput picture_output(const Options& options) {
  PictureOutput out;
  out.path = options.output();
  out.extension = output_extension(options);
  const bool vector = out.extension == ".svg" || out.extension == ".pdf";
  const bool raster = out.extension == ".png" || out.extension == ".pfm";
  if (!vector && !raster)
    throw InputError("-o", "expected a .svg, .pdf, .png or .pfm file, got '" +
                               (out.path == "-" ? "-' with --format " + *options.value("--format") : out.path + "'"));
  out.mode = shading_option(options);
  out.edge_kinds = edge_kinds_option(options);
  for (const std::string& style : options.values("--edge-style")) apply_edge_style(style, out.edge_strokes);
  out.data_path = !options.flag("--no-data-path");
  out.quiet = options.flag("--quiet");
  out.max_pixels = max_raster_pixels(options);
  for (const char* option : {"--edges", "--edge-kinds", "--edge-style"})
    if ((options.flag(option) || options.value(option)) && !vector)
      throw InputError(option, "applies to .svg and .pdf output only");
  if (options.flag("--no-data-path") && out.extension != ".svg")
    throw InputError("--no-data-path", "applies to .svg output only");
  out.encoding = color_encoding(options, out.extension);
  return out;
}

void draw_picture(const MapData& map, const PictureOutput& output, const RasterView& view, std::ostream& out,
                  const RegionColorAt* color_at) {
  if (output.extension == ".svg" || output.extension == ".pdf") {
    if (output.edges() && !map.edges) print_warning("--edges", "the map has no edges");
    VectorStyle style;
    style.fill = region_colors(map, output.mode, print_warning);
    style.encoding = output.encoding;
    style.edge_kinds = output.edge_kinds;
    style.edge_strokes = output.edge_strokes;
    style.data_path = output.data_path;
    style.window = view.window;
    style.width = view.width;
    style.height = view.height;
    if (output.extension == ".svg") write_svg(map, style, out);
    else write_pdf(map, style, out);
    return;
  }
  const int columns = view.width != 0 ? view.width : map.width, rows = view.height != 0 ? view.height : map.height;
  const RasterFile file{output.path, output.extension, output.encoding};
  check_raster(file, columns, rows, output.max_pixels);
  Progress progress("raster", "rows", std::size_t(rows), output.quiet);
  const Image image = color_at ? rasterize(map, *color_at, view, &progress)
                               : rasterize(map, output.mode, view, print_warning, &progress);
  progress.finish();
  write_raster(file, image, out);
}

void write_picture(const MapData& map, const PictureOutput& output, const RasterView& view) {
  write_file_atomically(output.path, [&](std::ostream& out) { draw_picture(map, output, view, out); });
}

RasterFile raster_file(const Options& options) {
  RasterFile file;
  file.path = options.output();
  file.extension = output_extension(options);
  if (file.extension != ".png" && file.extension != ".pfm") throw InputError("-o", "expected a .png or .pfm file");
  file.encoding = color_encoding(options, file.extension);
  return file;
}

void check_raster(const RasterFile& file, long long columns, long long rows, long long max_pixels) {
  check_raster_pixels(columns, rows, max_pixels);
  // Cairo's image surfaces, which write the PNG, stop at 32767 a side.
  if (file.extension == ".png" && (columns > 32767 || rows > 32767))
    throw InputError("--size", "a PNG is at most 32767 pixels a side (write a .pfm for larger rasters)");
}

void write_raster(const RasterFile& file, const Image& image, std::ostream& out) {
  if (file.extension == ".png") write_png(image, out, file.encoding);
  else write_pfm(image, out);
}

void write_traced_views(const Options& options, const RasterFile& file, const TraceView& trace) {
  write_views(options, file.path, [&](SceneView view, std::ostream& out) {
    check_raster(file, view.width, view.height, max_raster_pixels(options));
    write_raster(file, trace(view, view.width, view.height), out);
  });
}

}  // namespace faisceau::app
