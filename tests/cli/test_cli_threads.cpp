// What a map command is asked to compute, and on how many threads: shadows
// only where they are asked for, and the same map on every thread count.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/test_support.h"

namespace faisceau {
namespace {

using test::run_faisceau;

std::string quoted(const std::string& path) { return "'" + path + "'"; }

// The map file without its stats (timings, peak memory: the contract lets
// them differ).
nlohmann::json without_stats(const std::string& path) {
  nlohmann::json map = nlohmann::json::parse(test::read_file(path));
  map.erase("stats");
  return map;
}

TEST(CliThreads, TheMapIsTheSameOnEveryThreadCount) {
  const std::string dir = test::scratch_dir();
  // The bunny with its light (shadows are joined on every thread), and the
  // polyhedra (closed solids, non-planar faces split).
  for (const char* scene : {"scenes/bunny.json", "scenes/polyhedra.json"}) {
    for (const char* threads : {"1", "2", "3"}) {
      const auto r = run_faisceau("map " + quoted(test::data_path(scene)) + " --quiet --threads " + threads + " -o " +
                                  dir + "/t" + threads + ".json");
      ASSERT_EQ(r.exit_code, 0) << r.err;
    }
    const nlohmann::json one = without_stats(dir + "/t1.json");
    EXPECT_EQ(one, without_stats(dir + "/t2.json")) << scene;
    EXPECT_EQ(one, without_stats(dir + "/t3.json")) << scene;
  }
  const auto bad = run_faisceau("map " + quoted(test::data_path("scenes/bunny.json")) + " --threads -1 -o " + dir + "/x.json");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--threads"), std::string::npos);
}

TEST(CliThreads, NoShadowsLeavesLitOutAndSaysSo) {
  const std::string dir = test::scratch_dir();
  const std::string scene = quoted(test::data_path("scenes/cornell-box.json"));
  ASSERT_EQ(run_faisceau("map " + scene + " --quiet -o " + dir + "/lit.json").exit_code, 0);
  const auto r = run_faisceau("map " + scene + " --quiet --no-shadows -o " + dir + "/plain.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json lit = nlohmann::json::parse(test::read_file(dir + "/lit.json"));
  const nlohmann::json plain = nlohmann::json::parse(test::read_file(dir + "/plain.json"));
  EXPECT_TRUE(lit["stats"]["shadows"].get<bool>());
  EXPECT_FALSE(plain["stats"]["shadows"].get<bool>());
  EXPECT_EQ(plain["stats"]["light_beams"].get<double>(), 0);
  EXPECT_GT(lit["stats"]["light_beams"].get<double>(), 0);
  EXPECT_GT(plain["stats"]["peak_memory_bytes"].get<double>(), 1e6);
  std::size_t with_lit = 0;
  for (const auto& region : lit["regions"])
    for (const auto& e : region["path"]) with_lit += e.contains("lit");
  EXPECT_GT(with_lit, 0u);
  for (const auto& region : plain["regions"])
    for (const auto& e : region["path"]) EXPECT_FALSE(e.contains("lit"));
  // Without shadows, regions that differed only in which lights reach them
  // are one: fewer regions, and no shadow edges.
  EXPECT_LT(plain["regions"].size(), lit["regions"].size());
  for (const auto& e : plain["edges"]) EXPECT_NE(e["kind"], "shadow");
  // The check accepts it, and a lit picture of it says its lights are unoccluded.
  EXPECT_EQ(run_faisceau("check " + dir + "/plain.json").exit_code, 0);
  const auto zoom = run_faisceau("zoom " + dir + "/plain.json --window 0,0,100,100 --size 16x16 -o " + dir + "/z.png");
  EXPECT_EQ(zoom.exit_code, 0) << zoom.err;
  EXPECT_NE(zoom.err.find("warning"), std::string::npos) << zoom.err;
}

}  // namespace
}  // namespace faisceau
