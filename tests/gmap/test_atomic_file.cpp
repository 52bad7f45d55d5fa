// write_files_atomically: whole files or none, the temporary files removed
// on every error and when a signal ends the run, the input registry.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "gmap/atomic_file.h"
#include "gmap/diagnostics.h"
#include "gmap/input_file.h"
#include "support/test_support.h"

namespace faisceau {
namespace {

namespace fs = std::filesystem;

std::size_t files_in(const std::string& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += !e.path().empty();
  return n;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(AtomicFile, AllFilesOrNone) {
  const std::string dir = test::scratch_dir();
  write_files_atomically({{dir + "/a", [](std::ostream& o) { o << "A"; }}, {dir + "/b", [](std::ostream& o) { o << "B"; }}});
  EXPECT_EQ(read_text(dir + "/a"), "A");
  EXPECT_EQ(read_text(dir + "/b"), "B");
  // The second throws: the first, renamed already, goes too; nothing else is left.
  EXPECT_THROW(write_files_atomically({{dir + "/c", [](std::ostream& o) { o << "C"; }},
                                       {dir + "/d", [](std::ostream&) { throw std::runtime_error("no"); }}}),
               std::runtime_error);
  EXPECT_EQ(files_in(dir), 2u);
  EXPECT_THROW(write_file_atomically(dir + "/none/x", [](std::ostream& o) { o << "x"; }), InputError);
  EXPECT_THROW(write_file_atomically(dir, [](std::ostream& o) { o << "x"; }), InputError);  // a folder
}

TEST(AtomicFile, NewFilesGetTheUsualMode) {
  const std::string dir = test::scratch_dir();
  const mode_t mask = ::umask(022);
  write_file_atomically(dir + "/new", [](std::ostream& o) { o << "n"; });
  ::umask(mask);
  EXPECT_EQ(fs::status(dir + "/new").permissions(), fs::perms(0644));  // not mkstemp's 0600
}

// A signal while the temporary file is open removes it, then ends the run
// as the signal would have.
TEST(AtomicFileDeathTest, SignalWhileWritingRemovesTheTemporaryFile) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  for (const int sig : {SIGTERM, SIGINT, SIGHUP}) {
    const std::string dir = test::scratch_dir();
    EXPECT_EXIT(write_file_atomically(dir + "/m.json",
                                      [&](std::ostream& o) {
                                        o << "partial";
                                        o.flush();
                                        std::raise(sig);
                                      }),
                testing::KilledBySignal(sig), "");
    EXPECT_EQ(files_in(dir), 0u) << sig;
  }
}

TEST(InputFile, RemembersInputsOnlyWhenAsked) {
  const std::string dir = test::scratch_dir();
  test::write_file(dir + "/in", "data");
  EXPECT_EQ(read_input_file(dir + "/in", "test file"), "data");
  EXPECT_FALSE(is_input_file(dir + "/in"));
  EXPECT_EXIT(
      {
        remember_inputs();
        read_input_file(dir + "/in", "test file");
        std::exit(is_input_file(dir + "/in") && !is_input_file(dir + "/other") ? 0 : 1);
      },
      testing::ExitedWithCode(0), "");
  EXPECT_THROW(read_input_file(dir, "test file"), InputError);  // a folder
  EXPECT_THROW(read_input_file(dir + "/missing", "test file"), InputError);
}

TEST(Diagnostics, DidYouMeanSuggestsOneCloseName) {
  const std::vector<std::string> fields{"camera", "cameras", "materials", "objects", "lights", "color"};
  EXPECT_EQ(spelling_distance("colour", "color"), 1u);
  EXPECT_EQ(spelling_distance("ligths", "lights"), 1u);  // a transposition counts once
  EXPECT_EQ(did_you_mean("colour", fields), " (did you mean \"color\"?)");
  EXPECT_EQ(did_you_mean("ligths", fields), " (did you mean \"lights\"?)");
  EXPECT_EQ(did_you_mean("objets", fields), " (did you mean \"objects\"?)");
  EXPECT_EQ(did_you_mean("camerax", fields), "");  // as close to "camera" as to "cameras": no guess
  EXPECT_EQ(did_you_mean("zoom", fields), "");     // nothing close
  EXPECT_EQ(did_you_mean("", fields), "");
}

TEST(Diagnostics, PrintableEscapesWhatATerminalWouldActOn) {
  EXPECT_EQ(printable("plain text, UTF-8: \xc3\xa9t\xc3\xa9 \xe2\x82\xac"), "plain text, UTF-8: \xc3\xa9t\xc3\xa9 \xe2\x82\xac");
  EXPECT_EQ(printable("\x1b[31mred\x07\x7f"), "\\x1b[31mred\\x07\\x7f");
  EXPECT_EQ(printable("c1 \xc2\x9b csi"), "c1 \\xc2\\x9b csi");  // U+009B, a C1 control
  EXPECT_EQ(printable("bad \xff\xc3"), "bad \\xff\\xc3");        // not UTF-8, cut sequence
}

}  // namespace
}  // namespace faisceau
