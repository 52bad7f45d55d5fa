// The subcommands of the `faisceau` executable. Each lives in its own
// cmd_*.cpp and registers itself with FAISCEAU_COMMAND; main() dispatches.
#pragma once

#include <string>
#include <vector>

namespace faisceau::app {

using Args = std::vector<std::string>;  // arguments after the command name

struct Command {
  const char* name;
  const char* summary;  // one line for `faisceau --help`
  int (*run)(const Args& args);
};

std::vector<Command>& commands();

struct Registrar {
  explicit Registrar(Command c) { commands().push_back(c); }
};

#define FAISCEAU_COMMAND(ident, name, summary, fn) \
  static ::faisceau::app::Registrar ident##_registrar({name, summary, fn})

}  // namespace faisceau::app
