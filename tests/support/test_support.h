// Shared helpers for the test programs: where the data and the executable
// are, scratch folders, and running the CLI.
#pragma once

#include <string>
#include <vector>

namespace faisceau::test {

std::string data_path(const std::string& relative);  // data/<relative>

// A fresh empty folder under the system temp folder, unique per call.
std::string scratch_dir();

// Writes `text` to `path` (creating folders).
void write_file(const std::string& path, const std::string& text);
std::string read_file(const std::string& path);

// The lines of a text, without their line breaks.
std::vector<std::string> lines_of(const std::string& text);

// A scene: a strip of six unit quads, each turned 10 degrees from the
// previous one about their shared vertical edge, facing the camera (160 x
// 120, no light); `flipped` quads list their corners the other way round (a
// mesh not consistently oriented). Seen whole: six regions on the background.
std::string folded_strip(const std::vector<bool>& flipped = std::vector<bool>(6, false));

struct RunResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

// Runs build/.../faisceau with `args` (a shell-quoted string), under
// `launcher` if given (a command and its arguments: "taskset -c 0").
RunResult run_faisceau(const std::string& args, const std::string& launcher = "");

}  // namespace faisceau::test
