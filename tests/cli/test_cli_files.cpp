// What the command line reads and writes, as an attacker or an unlucky user
// would have it (issue 13): inputs must be regular files ("-" is standard
// input), outputs go through a temporary file created exclusively, special
// files are written directly, links are followed, inputs are never
// overwritten, every write error is exit 1 naming the target, and nothing
// from an input file reaches the terminal raw.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/test_support.h"

namespace faisceau {
namespace {

namespace fs = std::filesystem;
using test::lines_of;
using test::run_faisceau;

const std::string kScene = test::data_path("scenes/cornell-box.json");

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Files in `dir` other than `keep`: no temporary file left behind.
std::vector<std::string> others(const std::string& dir, const std::vector<std::string>& keep) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (std::find(keep.begin(), keep.end(), name) == keep.end()) out.push_back(name);
  }
  return out;
}

// `shell` run by sh with $F the executable: for redirections and limits
// run_faisceau does not give.
test::RunResult run_shell(const std::string& shell) {
  const std::string dir = test::scratch_dir();
  const std::string command = "F='" FAISCEAU_BIN "'; { " + shell + "; } >'" + dir + "/out' 2>'" + dir + "/err'";
  const int status = std::system(command.c_str());
  test::RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = read_text(dir + "/out");
  r.err = read_text(dir + "/err");
  fs::remove_all(dir);
  return r;
}

void expect_error(const test::RunResult& r, int code, const std::string& where, const std::string& what) {
  EXPECT_EQ(r.exit_code, code) << r.err;
  const auto l = lines_of(r.err);
  ASSERT_EQ(l.size(), 1u) << r.err;
  EXPECT_EQ(l[0].rfind("faisceau: error: " + where + ": ", 0), 0u) << l[0];
  EXPECT_NE(l[0].find(what), std::string::npos) << l[0];
}

TEST(CliFiles, InputsMustBeRegularFiles) {
  const std::string dir = test::scratch_dir();
  ASSERT_EQ(::mkfifo((dir + "/fifo.json").c_str(), 0600), 0);
  fs::create_symlink("/dev/zero", dir + "/zero.json");
  // A FIFO with no writer, a device and a link to one: refused at once
  // (the test would hang on the FIFO, or read without end, otherwise).
  expect_error(run_faisceau("map " + dir + "/fifo.json -o " + dir + "/m.json"), 2, dir + "/fifo.json", "is a FIFO");
  expect_error(run_faisceau("map " + dir + "/zero.json -o " + dir + "/m.json"), 2, dir + "/zero.json", "is a device");
  expect_error(run_faisceau("check " + dir + "/zero.json"), 2, dir + "/zero.json", "is a device");
  // A mesh the same way, named by the scene's mesh path.
  fs::create_symlink("/dev/urandom", dir + "/noise.obj");
  test::write_file(dir + "/s.json", R"({"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "fov_y_deg": 45,
      "width": 32, "height": 24}, "materials": {"m": {"color": [1, 1, 1]}},
      "objects": [{"name": "o", "material": "m", "mesh": "noise.obj"}]})");
  expect_error(run_faisceau("map " + dir + "/s.json -o " + dir + "/m.json"), 2, dir + "/noise.obj", "is a device");
  EXPECT_FALSE(fs::exists(dir + "/m.json"));
  // "-" is standard input.
  const auto piped = run_shell("$F map - -o " + dir + "/m.json --quiet < " + kScene);
  EXPECT_EQ(piped.exit_code, 0) << piped.err;
  const auto direct = run_faisceau("map " + kScene + " -o " + dir + "/d.json --quiet");
  const auto regions = [](const std::string& text) { return text.substr(0, text.find("\"stats\"")); };
  EXPECT_EQ(regions(read_text(dir + "/m.json")), regions(read_text(dir + "/d.json")));
}

TEST(CliFiles, TextThatIsNotItsFormatIsAnErrorAndControlBytesAreEscaped) {
  const std::string dir = test::scratch_dir();
  test::write_file(dir + "/s.json", R"({"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "fov_y_deg": 45,
      "width": 32, "height": 24}, "materials": {"m": {"color": [1, 1, 1]}},
      "objects": [{"name": "o", "material": "m", "mesh": "m.obj"}]})");
  test::write_file(dir + "/m.obj", "root:x:0:0:root:/root:/bin/bash\n");
  expect_error(run_faisceau("map " + dir + "/s.json -o " + dir + "/o.json"), 2, dir + "/m.obj:1",
               "not an OBJ statement 'root:x:0:0:root:/root:/bin/bash'");
  test::write_file(dir + "/m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 \x1b[31mRED\x1b]0;PWNED\x07\n");
  const auto r = run_faisceau("map " + dir + "/s.json -o " + dir + "/o.json");
  expect_error(r, 2, dir + "/m.obj:4", "'\\x1b[31mRED\\x1b]0;PWNED\\x07'");
  for (const char c : r.err) EXPECT_TRUE(c == '\n' || (c >= 0x20 && c != 0x7f)) << int(c);
  // A mesh with no faces is a warning naming the file; the map is made.
  test::write_file(dir + "/m.obj", "v 0 0 0\n");
  const auto empty = run_faisceau("map " + dir + "/s.json -o " + dir + "/o.json --quiet");
  EXPECT_EQ(empty.exit_code, 0) << empty.err;
  EXPECT_NE(empty.err.find("faisceau: warning: " + dir + "/m.obj: mesh file with no faces"), std::string::npos)
      << empty.err;
}

TEST(CliFiles, SpecialFilesAreWrittenDirectlyAndTheirErrorsReported) {
  if (::geteuid() != 0) GTEST_SKIP() << "mknod needs root";
  const std::string dir = test::scratch_dir();
  // Device nodes of our own (never the real /dev/null as root); a
  // container may forbid making or opening them.
  for (const auto& [name, minor] : {std::pair<const char*, int>{"null", 3}, {"full", 7}}) {
    const std::string path = dir + "/" + name;
    if (::mknod(path.c_str(), S_IFCHR | 0666, makedev(1, minor)) != 0) GTEST_SKIP() << "mknod: " << std::strerror(errno);
    const int fd = ::open(path.c_str(), O_WRONLY);
    if (fd < 0) GTEST_SKIP() << "open " << path << ": " << std::strerror(errno);
    ::close(fd);
  }
  const auto null = run_faisceau("map " + kScene + " -o " + dir + "/null --quiet");
  EXPECT_EQ(null.exit_code, 0) << null.err;
  struct stat st;
  ASSERT_EQ(::stat((dir + "/null").c_str(), &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));  // still the device, not a regular file put in its place
  expect_error(run_faisceau("map " + kScene + " -o " + dir + "/full --quiet"), 1, dir + "/full",
               "No space left on device");
  ASSERT_EQ(::stat((dir + "/full").c_str(), &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  EXPECT_EQ(others(dir, {"null", "full"}), std::vector<std::string>{});
}

TEST(CliFiles, LinksAreFollowedAndInputsNeverOverwritten) {
  const std::string dir = test::scratch_dir();
  fs::create_directory(dir + "/real");
  test::write_file(dir + "/real/old.json", "old");
  fs::create_symlink("real/old.json", dir + "/link.json");
  const auto r = run_faisceau("map " + kScene + " -o " + dir + "/link.json --quiet");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir + "/link.json"));
  EXPECT_EQ(read_text(dir + "/real/old.json").rfind("{\n  \"format\": \"faisceau-map\"", 0), 0u);
  EXPECT_EQ(others(dir + "/real", {"old.json"}), std::vector<std::string>{});
  // The input itself, by its name or through a link: exit 2, untouched.
  fs::copy_file(kScene, dir + "/s.json");
  fs::create_symlink("s.json", dir + "/also.svg");
  const std::string scene = read_text(dir + "/s.json");
  expect_error(run_faisceau("map " + dir + "/s.json -o " + dir + "/s.json --quiet"), 2, dir + "/s.json",
               "is an input of this run");
  expect_error(run_faisceau("render " + dir + "/s.json -o " + dir + "/also.svg --quiet"), 2, dir + "/also.svg",
               "is an input of this run");
  EXPECT_EQ(read_text(dir + "/s.json"), scene);
  // A map read by zoom, the same.
  ASSERT_EQ(run_faisceau("map " + kScene + " -o " + dir + "/m.json --quiet").exit_code, 0);
  fs::create_symlink("m.json", dir + "/m.png");
  expect_error(run_faisceau("zoom " + dir + "/m.json --window 0,0,10,10 -o " + dir + "/m.png"), 2,
               dir + "/m.png", "is an input of this run");
}

TEST(CliFiles, TemporaryFilesAreNewAndNeverLeftBehind) {
  const std::string dir = test::scratch_dir();
  // Links planted at the names the old temporary files had: never followed.
  test::write_file(dir + "/victim", "victim");
  for (int pid = 1; pid < 64; ++pid) fs::create_symlink("victim", dir + "/.m.json.tmp" + std::to_string(pid));
  ASSERT_EQ(run_faisceau("map " + kScene + " -o " + dir + "/m.json --quiet").exit_code, 0);
  EXPECT_EQ(read_text(dir + "/victim"), "victim");
  for (int pid = 1; pid < 64; ++pid) fs::remove(dir + "/.m.json.tmp" + std::to_string(pid));
  // A file-size limit: a write error (exit 1, naming the target), not a
  // kill by SIGXFSZ leaving the temporary file.
  expect_error(run_shell("ulimit -f 8; $F map " + kScene + " -o " + dir + "/big.json --quiet"), 1, dir + "/big.json",
               "File too large");
  EXPECT_EQ(others(dir, {"m.json", "victim"}), std::vector<std::string>{});
}

// Standard output that cannot be written is a failure too.
TEST(CliFiles, FailedWritesToStandardOutputExitOne) {
  for (const std::string& args : {std::string("--help"), "info " + kScene, "visible " + kScene + " --quiet"}) {
    const auto r = run_shell("$F " + args + " > /dev/full");
    expect_error(r, 1, "stdout", "No space left on device");
  }
}

// "-o -" writes the whole output to standard output, the same bytes as a
// file gets, in the format --format names for pictures; no file "-" is
// made; what cannot work is a usage error; a failed write exits 1.
TEST(CliFiles, DashWritesToStandardOutput) {
  const std::string dir = test::scratch_dir();
  struct Case {
    std::string command, file, format;
  };
  const std::vector<Case> cases = {
      {"map " + kScene + " --quiet", "m.json", ""},
      {"render " + kScene + " --quiet --size 40x30", "r.svg", "svg"},
      {"render " + kScene + " --quiet --size 40x30", "r.png", "png"},
      {"raytrace " + kScene + " --quiet --size 20x15 --spp 1", "t.pfm", "pfm"},
  };
  for (const Case& c : cases) {
    ASSERT_EQ(run_faisceau(c.command + " -o " + dir + "/" + c.file).exit_code, 0) << c.command;
    const auto r = run_shell("cd '" + dir + "' && $F " + c.command + " -o -" + (c.format.empty() ? "" : " --format " + c.format));
    ASSERT_EQ(r.exit_code, 0) << c.command << r.err;
    std::string expected = read_text(dir + "/" + c.file), got = r.out;
    if (c.file == "m.json") {  // the stats differ (timings): compare the rest
      const auto cut = [](std::string& text) { text = text.substr(0, text.find("\"stats\"")); };
      cut(expected);
      cut(got);
    }
    EXPECT_FALSE(got.empty()) << c.command;
    EXPECT_EQ(got, expected) << c.command;
    EXPECT_FALSE(fs::exists(dir + "/-")) << c.command;
  }
  // A picture needs its format; a file takes its format from its name.
  expect_error(run_faisceau("render " + kScene + " --quiet -o -"), 2, "-o", "--format");
  expect_error(run_faisceau("render " + kScene + " --quiet -o " + dir + "/x.svg --format png"), 2, "--format",
               "standard output");
  expect_error(run_faisceau("render " + kScene + " --quiet -o - --format gif"), 2, "-o", "expected");
  EXPECT_FALSE(fs::exists(dir + "/x.svg"));
  // Standard output that cannot take it.
  expect_error(run_shell("$F map " + kScene + " --quiet -o - > /dev/full"), 1, "standard output",
               "No space left on device");
}

}  // namespace
}  // namespace faisceau
