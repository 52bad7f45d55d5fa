// What `render` and `zoom` share: the picture options and writing a map's
// picture to .svg or .pdf (our vector writers) or .png or .pfm (the exact
// raster, render/raster.h).
#pragma once

#include <functional>
#include <set>
#include <string>

#include "apps/options.h"
#include "apps/scene_map_job.h"
#include "gmap/map_data.h"
#include "render/image.h"
#include "render/raster.h"
#include "render/shading.h"
#include "render/vector_picture.h"

namespace faisceau::app {

// Options every picture command accepts: valued, and flags.
extern const std::set<std::string> kPictureOptions;
extern const std::set<std::string> kPictureFlags;

// The options' help text, one line per option.
extern const char* const kPictureHelp;

struct PictureOutput {
  std::string path, extension;  // extension lower case with its dot
  ShadingMode mode = ShadingMode::lit;
  ColorEncoding encoding = ColorEncoding::srgb;  // .png, .svg, .pdf
  bool quiet = false;
  long long max_pixels = kMaxRasterPixels;  // --max-pixels
  EdgeKindSet edge_kinds{};                 // stroked: --edges, --edge-kinds
  std::array<EdgeStroke, kEdgeKindCount> edge_strokes = default_edge_strokes();  // --edge-style
  bool data_path = true;                    // not --no-data-path
  bool edges() const;                       // any kind stroked
};

// -o, --shading, --edges, --edge-kinds, --edge-style, --linear, --quiet
// checked before any work is done: an InputError naming the option when
// they do not fit together.
PictureOutput picture_output(const Options& options);

// --shading lit|flat (default lit); an InputError naming it otherwise.
ShadingMode shading_option(const Options& options);

// Draws `view` of `map` in the output's format to `out`; rasters take
// the regions' colours from `color_at` if given (vector pictures stay flat).
void draw_picture(const MapData& map, const PictureOutput& output, const RasterView& view, std::ostream& out,
                  const RegionColorAt* color_at = nullptr);

// draw_picture into the output file (whole, or not at all).
void write_picture(const MapData& map, const PictureOutput& output, const RasterView& view);

// -o OUT.png|OUT.pfm and --linear, for the commands that trace rasters
// (raytrace, beamtrace): an InputError naming the option when they do not fit.
struct RasterFile {
  std::string path, extension;  // extension lower case with its dot
  ColorEncoding encoding = ColorEncoding::srgb;
};
RasterFile raster_file(const Options& options);

// A columns x rows raster for `file` is refused before any work (exit 2)
// beyond `max_pixels`, or beyond what a PNG can hold.
void check_raster(const RasterFile& file, long long columns, long long rows, long long max_pixels);

// Writes `image` in the file's format to `out`.
void write_raster(const RasterFile& file, const Image& image, std::ostream& out);

// A traced raster of each view the options ask for (write_views: one, or
// one per camera), into `file`, refused before any work if too large:
// trace(view, width, height) gives the image (and reports what it did).
using TraceView = std::function<Image(const SceneView& view, int width, int height)>;
void write_traced_views(const Options& options, const RasterFile& file, const TraceView& trace);

}  // namespace faisceau::app
