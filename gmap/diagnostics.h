// Errors and warnings about bad input, in the contract's format
// (docs/cli.md): "faisceau: error: <where>: <what>".
#pragma once

#include <functional>
#include <stdexcept>
#include <string>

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

// Receives warnings (they never change the exit code).
using WarningSink =
    std::function<void(const std::string& where, const std::string& what)>;

}  // namespace faisceau
