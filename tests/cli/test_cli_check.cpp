// `faisceau check MAP.json` against docs/cli.md: the report,
// exit codes 0 / 1 / 2, one-line errors naming the JSON pointer or the line
// and column, warnings on stderr.
#include <gtest/gtest.h>

#include "support/test_support.h"

namespace faisceau {
namespace {

using test::run_faisceau;

using test::lines_of;

// A 4x3 screen: the background with a triangular hole, and the triangle.
const std::string kBackground =
    R"({"id": 0, "path": [], "color": [0, 0, 0], "rings": [[[0, 0], [4, 0], [4, 3], [0, 3]], [[1, 1], [2, 2], [3, 1]]]})";
const std::string kTriangle =
    R"({"id": 1, "path": [{"face": 0, "object": "a", "event": "eye", "lit": [1]}], "color": [1, 1, 1], "rings": [[[1, 1], [3, 1], [2, 2]]]})";

std::string map_json(const std::string& regions, const std::string& extra = "") {
  return R"({"format": "faisceau-map", "version": 1, "width": 4, "height": 3, "background": [0, 0, 0], "lights": 1)" +
         extra + R"(, "regions": [)" + regions + R"(], "stats": {"valid": true}})";
}

test::RunResult check(const std::string& text) {
  const std::string dir = test::scratch_dir();
  test::write_file(dir + "/m.json", text);
  return run_faisceau("check '" + dir + "/m.json'");
}

void expect_input_error(const test::RunResult& r, const std::string& where, const std::string& what) {
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  const auto l = lines_of(r.err);
  ASSERT_EQ(l.size(), 1u) << r.err;
  EXPECT_EQ(l[0].rfind("faisceau: error: ", 0), 0u) << l[0];
  EXPECT_NE(l[0].find(where), std::string::npos) << l[0] << " should name " << where;
  EXPECT_NE(l[0].find(what), std::string::npos) << l[0];
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(CliCheck, ValidMap) {
  const auto r = check(map_json(kBackground + ", " + kTriangle));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  for (const char* line : {"regions: 2\n", "rings: 3\n", "vertices: 10\n", "area: 12 (screen 12)\n", "problems: 0\n"})
    EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n" << r.out;
  EXPECT_EQ(r.out.find("problem: "), std::string::npos) << r.out;
  ASSERT_GE(r.out.size(), 12u);
  EXPECT_EQ(r.out.substr(r.out.size() - 12), "valid: true\n");
}

TEST(CliCheck, InvalidMapExitsWithOne) {
  const auto r = check(map_json(kBackground));  // the hole is not filled
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("\nproblem: gap: an area of 1 px^2"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.substr(r.out.size() - 13), "valid: false\n");
  EXPECT_TRUE(r.err.empty()) << r.err;

  const auto p = check(map_json(kBackground + ", " +
                                R"({"id": 1, "path": [{"face": 0, "object": "a", "event": "reflect", "lit": [1, 1]}], "color": [1, 1, 1], "rings": [[[1, 1], [3, 1], [2, 2]]]})"));
  EXPECT_EQ(p.exit_code, 1);
  EXPECT_NE(p.out.find("problem: /regions/1/path/0/event: the first element of a path must be \"eye\""), std::string::npos) << p.out;
  EXPECT_NE(p.out.find("problem: /regions/1/path/0/lit: 2 values"), std::string::npos) << p.out;
}

// A vertex far off the screen (up to the largest double) is reported, not
// given to the arrangement, whose sweep crashed on it (issue 13).
TEST(CliCheck, HugeCoordinatesAreInvalidNotACrash) {
  for (const char* far : {"1e308", "-1e308", "1.7976931348623157e308"}) {
    const std::string triangle = std::string(R"({"id": 1, "path": [{"face": 0, "object": "a", "event": "eye", "lit": [1]}], "color": [1, 1, 1], "rings": [[[1, 1], [3, 1], [2, )") +
                                 far + "]]]}";
    const auto r = check(map_json(kBackground + ", " + triangle));
    EXPECT_EQ(r.exit_code, 1) << far << r.out << r.err;
    EXPECT_NE(r.out.find("problem: /regions/1/rings/0: 1 vertex(es) outside the screen"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.substr(r.out.size() - 13), "valid: false\n");
  }
}

// A ring whose exact area is 2^-105 px²: not zero, but its shoelace sum in
// doubles is (issue 13, item 6: the writer absorbs such slivers; check
// fails on them).
TEST(CliCheck, AreaBelowWhatDoublesResolveIsAProblem) {
  const std::string sliver =
      R"({"id": 1, "path": [{"face": 0, "object": "a", "event": "eye", "lit": [1]}], "color": [1, 1, 1], "rings": [[[0, 0], [1.0000000000000002, 1.0000000000000004], [1, 1.0000000000000002]]]})";
  const auto r = check(map_json(kBackground + ", " + sliver));
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("problem: /regions/1/rings/0: an area below what doubles resolve (the shoelace sum from its "
                       "first vertex gives 0 px^2"),
            std::string::npos)
      << r.out;
}

// Many same-path neighbours: the first 20 pairs named, the rest counted.
TEST(CliCheck, SamePathWarningsAreSummarised) {
  std::string regions;
  for (int i = 0; i < 30; ++i)
    regions += std::string(i ? ", " : "") + "{\"id\": " + std::to_string(i) +
               R"(, "path": [{"face": 0, "object": "a", "event": "eye"}], "color": [1, 1, 1], "rings": [[[)" +
               std::to_string(i) + ", 0], [" + std::to_string(i + 1) + ", 0], [" + std::to_string(i + 1) + ", 1], [" +
               std::to_string(i) + ", 1]]]}";
  const auto r = check(R"({"format": "faisceau-map", "version": 1, "width": 30, "height": 1, "background": [0, 0, 0], "lights": 0, "regions": [)" +
                       regions + R"(], "stats": {}})");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto l = lines_of(r.err);
  ASSERT_EQ(l.size(), 21u) << r.err;
  EXPECT_NE(l[0].find("/regions/0 and /regions/1 share an edge and have the same path"), std::string::npos) << l[0];
  EXPECT_NE(l[20].find("... and 9 more pairs of neighbouring regions with the same path (29 in all)"), std::string::npos)
      << l[20];
}

TEST(CliCheck, WarningsGoToStderr) {
  const std::string left = R"({"id": 0, "path": [], "color": [0, 0, 0], "rings": [[[0, 0], [2, 0], [2, 3], [0, 3]]]})";
  const std::string right = R"({"id": 1, "path": [], "color": [0, 0, 0], "rings": [[[2, 0], [4, 0], [4, 3], [2, 3]]]})";
  const auto r = check(map_json(left + ", " + right, R"(, "note": "x")"));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto l = lines_of(r.err);
  ASSERT_EQ(l.size(), 2u) << r.err;
  for (const auto& line : l) EXPECT_EQ(line.rfind("faisceau: warning: ", 0), 0u) << line;
  EXPECT_NE(r.err.find("m.json#/note: unknown field"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("m.json: /regions/0 and /regions/1 share an edge and have the same path"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("valid: true"), std::string::npos);
}

TEST(CliCheck, UnreadableMapsExitWithTwo) {
  expect_input_error(check("{\n  \"format\": \"faisceau-map\",\n  \"version\": 1,,\n}"), "m.json:3:16", "");
  expect_input_error(check("not json"), "m.json:1:", "");
  expect_input_error(check(R"({"format": "faisceau-map", "version": 1, "width": 4, "height": 3, "background": [0, 0, 0], "lights": 1})"),
                     "m.json", "missing field \"regions\"");
  expect_input_error(check(map_json(R"({"id": 0, "path": [], "color": [0, 0, 0]})")), "m.json#/regions/0",
                     "missing field \"rings\"");
  expect_input_error(check(map_json(R"({"id": 0, "path": [], "color": [0, 0, 0], "rings": [[[0, 0], [4, 0], [4, true]]]})")),
                     "m.json#/regions/0/rings/0/2/1", "expected a number");
  expect_input_error(check(map_json(R"({"id": 0, "path": {}, "color": [0, 0, 0], "rings": []})")),
                     "m.json#/regions/0/path", "expected an array");
  expect_input_error(check(R"({"format": "faisceau-map", "version": 3})"), "m.json#/version", "version 3");
  expect_input_error(run_faisceau("check /nonexistent/m.json"), "/nonexistent/m.json", "cannot open");
}

TEST(CliCheck, Usage) {
  const auto help = run_faisceau("check --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("usage: faisceau check MAP.json"), std::string::npos);
  expect_input_error(run_faisceau("check"), "MAP", "missing");
  expect_input_error(run_faisceau("check --bogus m.json"), "--bogus", "unknown option");
  EXPECT_NE(run_faisceau("--help").out.find("check"), std::string::npos);
}

}  // namespace
}  // namespace faisceau
