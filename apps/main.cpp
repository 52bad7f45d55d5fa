// faisceau: parse the command line, run one subcommand, map failures to the
// contract's exit codes (docs/cli.md).
#include <csignal>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <exception>
#include <new>
#include <string>

#include "apps/command.h"
#include "gmap/diagnostics.h"
#include "gmap/input_file.h"

namespace faisceau::app {
std::vector<Command>& commands() {
  static std::vector<Command> all;
  return all;
}
}  // namespace faisceau::app

namespace {

void print_usage(std::FILE* to) {
  std::fprintf(to, "usage: faisceau COMMAND [options]   (faisceau COMMAND --help; faisceau --version)\n\ncommands:\n");
  for (const auto& c : faisceau::app::commands())
    std::fprintf(to, "  %-10s %s\n", c.name, c.summary);
}

// Standard output flushed, and its failure (a full disk, a closed pipe)
// the run's: exit 1, as for any output.
int finish(int code) {
  errno = 0;
  std::cout.flush();
  if (std::fflush(stdout) != 0 || std::ferror(stdout) || !std::cout) {
    std::fprintf(stderr, "faisceau: error: stdout: cannot write: %s\n", errno ? std::strerror(errno) : "write failed");
    return code == 0 ? 1 : code;
  }
  return code;
}

void report(const char* where, const std::string& what) {
  // One line, as the contract wants, even for CGAL's multi-line assertion
  // messages; nothing from an input file reaches the terminal raw.
  std::string line = what;
  for (char& ch : line)
    if (ch == '\n' || ch == '\r') ch = ' ';
  while (!line.empty() && line.back() == ' ') line.pop_back();
  std::fprintf(stderr, "faisceau: error: %s: %s\n", faisceau::printable(where).c_str(),
               faisceau::printable(line).c_str());
}

}  // namespace

int main(int argc, char** argv) {
  using namespace faisceau;
  std::signal(SIGPIPE, SIG_IGN);  // a closed pipe is a write error, reported
  remember_inputs();              // -o naming an input is refused
  if (argc < 2) {
    print_usage(stderr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    print_usage(stdout);
    return finish(0);
  }
  if (name == "--version" || name == "-V") {
    std::printf("faisceau " FAISCEAU_VERSION " (scene format 1.1; map version 1)\n");
    return finish(0);
  }
  for (const auto& c : app::commands()) {
    if (name != c.name) continue;
    try {
      return finish(c.run(app::Args(argv + 2, argv + argc)));
    } catch (const InputError& e) {
      report(e.where().c_str(), e.what());
      return 2;
    } catch (const OutputError& e) {
      report(e.where().c_str(), e.what());
      return 1;
    } catch (const std::bad_alloc&) {
      report(name.c_str(), "out of memory");
      return 1;
    } catch (const std::exception& e) {
      report(name.c_str(), e.what());
      return 1;
    }
  }
  report(name.c_str(), "unknown command (faisceau --help)");
  return 2;
}
