// Small option parser shared by the subcommands: `--name value`,
// `--name=value`, flags, and positional arguments. Unknown options are a
// usage error naming the option (exit code 2).
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "apps/command.h"
#include "render/color_encoding.h"

namespace faisceau::app {

class Options {
 public:
  // `valued`: options that take a value; `flags`: options that do not.
  Options(const Args& args, const std::set<std::string>& valued,
          const std::set<std::string>& flags);

  bool flag(const std::string& name) const { return flags_.count(name) > 0; }
  std::optional<std::string> value(const std::string& name) const;  // the last, if repeated
  std::vector<std::string> values(const std::string& name) const;    // all, in order
  const std::vector<std::string>& positional() const { return positional_; }

  // Exactly `n` positional arguments, else a usage error naming `what`.
  void expect_positional(std::size_t n, const std::string& what) const;

  int int_value(const std::string& name, int fallback) const;
  // `-o` / `--output`, a usage error when missing.
  std::string output() const;
  double double_value(const std::string& name, double fallback) const;

 private:
  std::map<std::string, std::vector<std::string>> values_;
  std::set<std::string> flags_;
  std::vector<std::string> positional_;
};

// `--size WxH` if given, else the defaults.
void image_size(const Options& options, int& width, int& height);

// Rasters beyond `--max-pixels` (default kMaxRasterPixels) are refused
// before any is allocated: a usage error (exit 2) saying the memory the
// image would take.
constexpr long long kMaxRasterPixels = 1LL << 28;
long long max_raster_pixels(const Options& options);
void check_raster_pixels(long long columns, long long rows, long long limit);

// --linear / --srgb for an output of `extension` (".png", ".svg", ".pdf",
// ".html"): sRGB unless --linear; --srgb is the default and only warns
// that it is; --linear on a PFM (always linear) is a usage error.
ColorEncoding color_encoding(const Options& options, const std::string& extension);

// The extension of an output path, lower case, with its dot (".svg").
std::string extension_of(const std::string& path);
// The output's format as an extension: the -o file's, or for "-" (standard
// output) "." + --format's value (a usage error without it, or with a file).
std::string output_extension(const Options& options);

// Standard warning printer for the CLI.
void print_warning(const std::string& where, const std::string& what);

}  // namespace faisceau::app
