#include "apps/options.h"

#include <cerrno>
#include <cstdio>
#include <cctype>
#include <cstdlib>

#include "gmap/diagnostics.h"

namespace faisceau::app {
namespace {
const std::string kHelpFlag = "--help", kQuietFlag = "--quiet";

InputError unknown_option(const std::string& name, const std::set<std::string>& valued,
                          const std::set<std::string>& flags) {
  std::vector<std::string> known(valued.begin(), valued.end());
  known.insert(known.end(), flags.begin(), flags.end());
  return InputError(name, "unknown option" + did_you_mean(name, known));
}
}  // namespace

Options::Options(const Args& args, const std::set<std::string>& valued,
                 const std::set<std::string>& flags) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    // -h and -q: --help and --quiet, where the command has them.
    const std::string& a = args[i] == "-h" && flags.count("--help")    ? kHelpFlag
                           : args[i] == "-q" && flags.count("--quiet") ? kQuietFlag
                                                                       : args[i];
    if (a.size() < 2 || a.compare(0, 2, "--") != 0) {
      if (a.size() == 2 && a[0] == '-' && a[1] == 'o') {  // -o is --output
        if (i + 1 >= args.size()) throw InputError("-o", "needs a value");
        values_["--output"].push_back(args[++i]);
        continue;
      }
      if (a.size() > 1 && a[0] == '-') throw unknown_option(a, valued, flags);
      positional_.push_back(a);
      continue;
    }
    std::string name = a, val;
    const auto eq = a.find('=');
    const bool inline_value = eq != std::string::npos;
    if (inline_value) {
      name = a.substr(0, eq);
      val = a.substr(eq + 1);
    }
    if (valued.count(name)) {
      if (!inline_value) {
        if (i + 1 >= args.size()) throw InputError(name, "needs a value");
        val = args[++i];
      }
      values_[name].push_back(val);
    } else if (flags.count(name) && !inline_value) {
      flags_.insert(name);
    } else {
      throw unknown_option(name, valued, flags);
    }
  }
}

std::optional<std::string> Options::value(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second.back();
}

std::vector<std::string> Options::values(const std::string& name) const {
  const auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

void Options::expect_positional(std::size_t n, const std::string& what) const {
  if (positional_.size() < n) throw InputError(what, "missing argument");
  if (positional_.size() > n)
    throw InputError(positional_[n], "unexpected argument");
}

std::string Options::output() const {
  const auto path = value("--output");
  if (!path) throw InputError("-o", "an output file is required");
  return *path;
}

int Options::int_value(const std::string& name, int fallback) const {
  const auto v = value(name);
  if (!v) return fallback;
  char* end = nullptr;
  errno = 0;
  const long x = std::strtol(v->c_str(), &end, 10);
  if (v->empty() || *end != '\0' || errno != 0 || x < -1000000000L || x > 1000000000L)
    throw InputError(name, "expected an integer, got '" + *v + "'");
  return static_cast<int>(x);
}

double Options::double_value(const std::string& name, double fallback) const {
  const auto v = value(name);
  if (!v) return fallback;
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(v->c_str(), &end);
  if (v->empty() || *end != '\0' || errno != 0)
    throw InputError(name, "expected a number, got '" + *v + "'");
  return x;
}

void image_size(const Options& options, int& width, int& height) {
  const auto size = options.value("--size");
  if (!size) return;
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(size->c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') ||
      w < 1 || h < 1 || w > 1 << 16 || h > 1 << 16)
    throw InputError("--size", "expected WxH with 1 <= W, H <= 65536, got '" + *size + "'");
  width = w;
  height = h;
}

long long max_raster_pixels(const Options& options) {
  long long limit = kMaxRasterPixels;
  if (const auto v = options.value("--max-pixels")) {
    char* end = nullptr;
    errno = 0;
    limit = std::strtoll(v->c_str(), &end, 10);
    if (v->empty() || *end != '\0' || errno != 0 || limit < 1)
      throw InputError("--max-pixels", "expected a positive whole number, got '" + *v + "'");
  }
  return limit;
}

void check_raster_pixels(long long columns, long long rows, long long limit) {
  const double pixels = double(columns) * double(rows);
  if (pixels <= double(limit)) return;
  char text[256];
  std::snprintf(text, sizeof text,
                "a %lldx%lld raster is %.3g pixels, %.3g GiB at 24 bytes a pixel: over the limit of %lld pixels "
                "(--max-pixels N allows more)",
                columns, rows, pixels, pixels * 24 / double(1LL << 30), limit);
  throw InputError("--size", text);
}

ColorEncoding color_encoding(const Options& options, const std::string& extension) {
  const bool linear = options.flag("--linear");
  if (options.flag("--srgb")) {
    if (linear) throw InputError("--srgb", "contradicts --linear");
    print_warning("--srgb", "sRGB is the default now: the option does nothing and will be removed");
  }
  if (linear && extension == ".pfm") throw InputError("--linear", "a PFM is always linear (applies to .png, .svg, .pdf)");
  return linear ? ColorEncoding::linear : ColorEncoding::srgb;
}

std::string extension_of(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::string output_extension(const Options& options) {
  const std::string path = options.output();
  const std::optional<std::string> format = options.value("--format");
  if (path != "-") {
    if (format) throw InputError("--format", "applies to -o - (standard output) only: the file's extension gives the format");
    return extension_of(path);
  }
  if (!format) throw InputError("-o", "standard output (-) needs --format to say what to write");
  return extension_of("." + *format);
}

void print_warning(const std::string& where, const std::string& what) {
  std::fprintf(stderr, "faisceau: warning: %s: %s\n", printable(where).c_str(), printable(what).c_str());
}

}  // namespace faisceau::app
