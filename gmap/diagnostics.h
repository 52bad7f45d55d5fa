// Errors and warnings about bad input, in the contract's format
// (CONTRACT.md section 1): "faisceau: error: <where>: <what>".
#pragma once

#include <functional>
#include <stdexcept>
#include <string>

namespace faisceau {

// Bad input or bad usage: the CLI reports it on one line and exits with 2.
// `where` names the place: "file:line", "file: byte N", a JSON pointer, or
// an option name.
class InputError : public std::runtime_error {
 public:
  InputError(std::string where, const std::string& what)
      : std::runtime_error(what), where_(std::move(where)) {}
  const std::string& where() const { return where_; }

 private:
  std::string where_;
};

// Receives warnings (they never change the exit code).
using WarningSink =
    std::function<void(const std::string& where, const std::string& what)>;

}  // namespace faisceau
