// faisceau: parse the command line, run one subcommand, map failures to the
// contract's exit codes (CONTRACT.md section 1).
#include <cstdio>
#include <exception>
#include <new>
#include <string>

#include "apps/command.h"
#include "gmap/diagnostics.h"

namespace faisceau::app {
std::vector<Command>& commands() {
  static std::vector<Command> all;
  return all;
}
}  // namespace faisceau::app

namespace {

void print_usage(std::FILE* to) {
  std::fprintf(to, "usage: faisceau COMMAND [options]   (faisceau COMMAND --help)\n\ncommands:\n");
  for (const auto& c : faisceau::app::commands())
    std::fprintf(to, "  %-10s %s\n", c.name, c.summary);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace faisceau;
  if (argc < 2) {
    print_usage(stderr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    print_usage(stdout);
    return 0;
  }
  for (const auto& c : app::commands()) {
    if (name != c.name) continue;
    try {
      return c.run(app::Args(argv + 2, argv + argc));
    } catch (const InputError& e) {
      std::fprintf(stderr, "faisceau: error: %s: %s\n", e.where().c_str(), e.what());
      return 2;
    } catch (const std::bad_alloc&) {
      std::fprintf(stderr, "faisceau: error: %s: out of memory\n", name.c_str());
      return 1;
    } catch (const std::exception& e) {
      // One line, as the contract wants, even for CGAL's multi-line
      // assertion messages.
      std::string what = e.what();
      for (char& ch : what)
        if (ch == '\n' || ch == '\r') ch = ' ';
      while (!what.empty() && what.back() == ' ') what.pop_back();
      std::fprintf(stderr, "faisceau: error: %s: %s\n", name.c_str(), what.c_str());
      return 1;
    }
  }
  std::fprintf(stderr, "faisceau: error: %s: unknown command (faisceau --help)\n", name.c_str());
  return 2;
}
