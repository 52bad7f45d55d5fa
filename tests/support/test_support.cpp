#include "support/test_support.h"

#include <sys/wait.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace faisceau::test {

std::string data_path(const std::string& relative) {
  return std::string(FAISCEAU_DATA) + "/" + relative;
}

std::string scratch_dir() {
  static std::atomic<int> counter{0};
  fs::path dir = fs::temp_directory_path() /
                 ("faisceau-test-" + std::to_string(::getpid()) + "-" +
                  std::to_string(counter++));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

void write_file(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < text.size()) {
    const auto end = text.find('\n', start);
    out.push_back(text.substr(start, end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

std::string folded_strip(const std::vector<bool>& flipped) {
  std::string polygons;
  const auto corner = [](double x, double y, double z) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "[%.17g, %.17g, %.17g]", x, y, z);
    return std::string(buf);
  };
  double x = -2.9, z = 0;
  for (int i = 0; i < 6; ++i) {
    const double t = (10.0 * i - 25) * M_PI / 180;
    const double nx = x + std::cos(t), nz = z - std::sin(t);
    std::vector<std::string> c = {corner(x, 0, z), corner(nx, 0, nz), corner(nx, 1, nz), corner(x, 1, z)};
    if (flipped.at(std::size_t(i))) std::reverse(c.begin(), c.end());
    polygons += std::string(i ? ", [" : "[") + c[0] + ", " + c[1] + ", " + c[2] + ", " + c[3] + "]";
    x = nx, z = nz;
  }
  return R"({"camera": {"eye": [0, 0.5, 6], "look_at": [0, 0.5, 0], "fov_y_deg": 60, "width": 160, "height": 120},
             "materials": {"m": {"color": [1, 1, 1]}},
             "objects": [{"name": "strip", "material": "m", "polygons": [)" + polygons + "]}]}";
}

RunResult run_faisceau(const std::string& args, const std::string& launcher) {
  const std::string dir = scratch_dir();
  const std::string out = dir + "/stdout", err = dir + "/stderr";
  const std::string command = launcher + (launcher.empty() ? "" : " ") + "'" + FAISCEAU_BIN + "' " + args +
                              " >'" + out + "' 2>'" + err + "' </dev/null";
  const int status = std::system(command.c_str());
  RunResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = read_file(out);
  result.err = read_file(err);
  fs::remove_all(dir);
  return result;
}

}  // namespace faisceau::test
