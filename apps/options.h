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

namespace faisceau::app {

class Options {
 public:
  // `valued`: options that take a value; `flags`: options that do not.
  Options(const Args& args, const std::set<std::string>& valued,
          const std::set<std::string>& flags);

  bool flag(const std::string& name) const { return flags_.count(name) > 0; }
  std::optional<std::string> value(const std::string& name) const;
  const std::vector<std::string>& positional() const { return positional_; }

  // Exactly `n` positional arguments, else a usage error naming `what`.
  void expect_positional(std::size_t n, const std::string& what) const;

  int int_value(const std::string& name, int fallback) const;
  // `-o` / `--output`, a usage error when missing.
  std::string output() const;
  double double_value(const std::string& name, double fallback) const;

 private:
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
  std::vector<std::string> positional_;
};

// `--size WxH` if given, else the defaults.
void image_size(const Options& options, int& width, int& height);

// The extension of an output path, lower case, with its dot (".svg").
std::string extension_of(const std::string& path);

// Standard warning printer for the CLI.
void print_warning(const std::string& where, const std::string& what);

}  // namespace faisceau::app
