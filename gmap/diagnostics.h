// Errors and warnings about bad input, in the contract's format
// (docs/cli.md): "faisceau: error: <where>: <what>".
#pragma once

#include <algorithm>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace faisceau {

// An error that names its place: "file:line", "file: byte N", a JSON
// pointer, an option name, or an output's path.
class LocatedError : public std::runtime_error {
 public:
  LocatedError(std::string where, const std::string& what)
      : std::runtime_error(what), where_(std::move(where)) {}
  const std::string& where() const { return where_; }

 private:
  std::string where_;
};

// Bad input or bad usage: the CLI reports it on one line and exits with 2.
class InputError : public LocatedError {
  using LocatedError::LocatedError;
};

// An output that could not be written (disk full, no permission): the work
// failed, the CLI reports it naming the target and exits with 1.
class OutputError : public LocatedError {
  using LocatedError::LocatedError;
};

// `text` with every byte a terminal could act on (C0 and C1 controls,
// DEL, bytes that are not UTF-8) written as \xHH: what error and warning
// messages quote from input files reaches a terminal.
inline std::string printable(const std::string& text) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  const auto escape = [&](unsigned char c) {
    out += "\\x";
    out += hex[c >> 4];
    out += hex[c & 15];
  };
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      if (c < 0x20 || c == 0x7f) escape(c);
      else out += char(c);
      ++i;
      continue;
    }
    // A well-formed UTF-8 sequence, not a C1 control (U+0080..U+009F).
    const std::size_t n = c >= 0xf0 && c < 0xf5 ? 4 : c >= 0xe0 ? 3 : c >= 0xc2 && c < 0xe0 ? 2 : 0;
    bool ok = n > 0 && c < 0xf5 && i + n <= text.size();
    for (std::size_t k = 1; ok && k < n; ++k) ok = (static_cast<unsigned char>(text[i + k]) & 0xc0) == 0x80;
    if (ok && c == 0xc2 && static_cast<unsigned char>(text[i + 1]) < 0xa0) ok = false;
    if (!ok) {
      escape(c);
      ++i;
      continue;
    }
    out.append(text, i, n);
    i += n;
  }
  return out;
}

// Edit distance with transpositions (optimal string alignment): how far a
// misspelt name is from a known one.
inline std::size_t spelling_distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] != b[j - 1])});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

// " (did you mean \"colour\"?)" when exactly one of `known` is close to
// `given` (a third of its letters wrong at most), else "".
template <class Names>
std::string did_you_mean(const std::string& given, const Names& known) {
  if (given.size() > 64) return "";  // (the distance table is quadratic)
  const std::size_t limit = std::max<std::size_t>(1, given.size() / 3);
  std::size_t best = limit + 1, ties = 0;
  std::string name;
  for (const std::string& k : known) {
    const std::size_t d = spelling_distance(given, k);
    if (d < best) {
      best = d;
      ties = 1;
      name = k;
    } else if (d == best) {
      ++ties;
    }
  }
  return best <= limit && ties == 1 ? " (did you mean \"" + name + "\"?)" : "";
}

// Receives warnings (they never change the exit code).
using WarningSink =
    std::function<void(const std::string& where, const std::string& what)>;

}  // namespace faisceau
