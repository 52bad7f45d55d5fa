// The documents of docs/ against the program: every option a command's
// --help lists is in docs/cli.md under that command, every field the scene
// and map readers know is in docs/scene-format.md and docs/map-format.md,
// their examples run as written, and no tracked file refers to files
// outside the project.
#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/test_support.h"

namespace faisceau {
namespace {

namespace fs = std::filesystem;
using test::run_faisceau;

std::string source_path(const std::string& relative) { return std::string(FAISCEAU_SOURCE) + "/" + relative; }
std::string doc(const std::string& name) { return test::read_file(source_path("docs/" + name)); }

// The heading level of a Markdown line ("## x": 2), 0 if it is none.
int heading_level(const std::string& line) {
  std::size_t n = 0;
  while (n < line.size() && line[n] == '#') ++n;
  return n > 0 && n < line.size() && line[n] == ' ' ? int(n) : 0;
}

// The lines under the heading line `heading`, up to the next heading of
// its level or above, fenced code included (a `#` line in a fence is no
// heading); empty when there is no such heading.
std::vector<std::string> section(const std::string& text, const std::string& heading) {
  std::vector<std::string> out;
  int level = 0;
  bool fenced = false;
  for (const std::string& line : test::lines_of(text)) {
    const bool fence = line.rfind("```", 0) == 0;
    const int h = fenced || fence ? 0 : heading_level(line);
    if (fence) fenced = !fenced;
    if (level > 0 && h > 0 && h <= level) break;
    if (level > 0) out.push_back(line);
    if (level == 0 && line == heading) level = h;
  }
  return out;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

// The first ```json block under `heading`.
std::string json_block(const std::string& text, const std::string& heading) {
  std::string block;
  bool in = false;
  for (const std::string& line : section(text, heading)) {
    if (!in && line == "```json") {
      in = true;
    } else if (in && line == "```") {
      return block;
    } else if (in) {
      block += line + "\n";
    }
  }
  ADD_FAILURE() << "no ```json block under \"" << heading << "\"";
  return "";
}

// Does `text` hold `word` with no letter, digit, '_' or '-' on either side?
bool has_word(const std::string& text, const std::string& word) {
  for (auto at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) {
    const auto part = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'; };
    const bool before = at > 0 && part(text[at - 1]);
    const bool after = at + word.size() < text.size() && part(text[at + word.size()]);
    if (!before && !after) return true;
  }
  return false;
}

// The options a help text names: `--long-name`, and single letters `-o`.
std::set<std::string> options_in(const std::string& help) {
  static const std::regex option(R"((?:^|[^\w-])(--[a-z][a-z0-9-]*|-[A-Za-z])(?![\w-]))");
  std::set<std::string> out;
  for (auto it = std::sregex_iterator(help.begin(), help.end(), option); it != std::sregex_iterator(); ++it)
    out.insert((*it)[1]);
  return out;
}

// The commands `faisceau --help` lists, after its "commands:" line.
std::vector<std::string> commands() {
  const auto r = run_faisceau("--help");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> out;
  bool listed = false;
  static const std::regex entry(R"(^  (\S+) +\S.*)");
  for (const std::string& line : test::lines_of(r.out)) {
    std::smatch m;
    if (listed && std::regex_match(line, m, entry)) out.push_back(m[1]);
    listed = listed || line == "commands:";
  }
  return out;
}

TEST(CliDoc, EveryCommandHasItsSectionWithEveryOptionItsHelpLists) {
  const std::string cli = doc("cli.md");
  const std::vector<std::string> names = commands();
  ASSERT_GE(names.size(), 10u) << "faisceau --help should list the commands";
  std::size_t checked = 0;
  for (const std::string& name : names) {
    const auto r = run_faisceau(name + " --help");
    EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
    const std::string text = joined(section(cli, "## faisceau " + name));
    ASSERT_FALSE(text.empty()) << "docs/cli.md has no section \"## faisceau " << name << "\"";
    for (const std::string& option : options_in(r.out)) {
      EXPECT_TRUE(has_word(text, option)) << "docs/cli.md, \"## faisceau " << name << "\", does not mention " << option;
      ++checked;
    }
  }
  EXPECT_GE(checked, 50u) << "the --help texts should list the options";
  const std::string usage = joined(section(cli, "## Usage"));
  for (const std::string& option : options_in(run_faisceau("--help").out))
    EXPECT_TRUE(has_word(usage, option)) << "docs/cli.md, \"## Usage\", does not mention " << option;
}

// The field names a reader knows, from its code: the string literals of its
// warn_unknown({...}) lists, or of the named sets it passes to warn_unknown.
std::set<std::string> known_fields(const std::string& code) {
  static const std::regex call(R"(\.warn_unknown\(\s*(\{[^}]*\}|\w+))");
  static const std::regex literal(R"re("([^"\\]*)")re");
  std::set<std::string> out;
  for (auto it = std::sregex_iterator(code.begin(), code.end(), call); it != std::sregex_iterator(); ++it) {
    std::string list = (*it)[1];
    if (list[0] != '{') {
      std::smatch definition;
      EXPECT_TRUE(std::regex_search(code, definition, std::regex(list + R"(\s*=?\s*(\{[^}]*\}))")))
          << "no definition of the field list " << list;
      list = definition[1];
    }
    for (auto f = std::sregex_iterator(list.begin(), list.end(), literal); f != std::sregex_iterator(); ++f)
      out.insert((*f)[1]);
  }
  return out;
}

// Each of `fields` appears in `text` as `name` (backquoted, as a field).
void expect_documented(const std::set<std::string>& fields, const std::string& text, const std::string& where) {
  for (const std::string& field : fields)
    EXPECT_TRUE(text.find("`" + field + "`") != std::string::npos) << where << " does not document the field " << field;
}

TEST(SceneDoc, EveryFieldTheSceneReaderKnowsIsDocumented) {
  // The scene's readers: every warn_unknown of gmap/ but the map reader's.
  std::set<std::string> fields;
  for (const auto& entry : fs::directory_iterator(source_path("gmap"))) {
    const fs::path& p = entry.path();
    if (p.extension() != ".cpp" || p.filename() == "map_file.cpp") continue;
    for (const std::string& f : known_fields(test::read_file(p.string()))) fields.insert(f);
  }
  ASSERT_GE(fields.size(), 25u);
  ASSERT_TRUE(fields.count("fov_y_deg") && fields.count("backfaces") && fields.count("max_depth"));
  expect_documented(fields, doc("scene-format.md"), "docs/scene-format.md");
}

TEST(MapDoc, EveryFieldTheMapReaderKnowsIsDocumented) {
  const std::set<std::string> fields = known_fields(test::read_file(source_path("gmap/map_file.cpp")));
  ASSERT_GE(fields.size(), 30u);
  ASSERT_TRUE(fields.count("rings") && fields.count("pieces") && fields.count("orthographic"));
  expect_documented(fields, doc("map-format.md"), "docs/map-format.md");
}

// Calls f on every element of a path, transmitted branches included.
void for_each_element(const nlohmann::json& path, const std::function<void(const nlohmann::json&)>& f) {
  for (const auto& e : path) {
    f(e);
    if (e.contains("transmitted")) for_each_element(e["transmitted"], f);
  }
}

TEST(SceneDoc, TheCompleteExampleLoadsAndMapsAsItSays) {
  const std::string scene = json_block(doc("scene-format.md"), "## A complete example");
  ASSERT_FALSE(scene.empty());
  // As if saved in data/scenes/ (the document says so): its meshes beside it.
  const std::string dir = test::scratch_dir();
  const std::string path = dir + "/scenes/example.json";
  test::write_file(path, scene);
  const nlohmann::json parsed = nlohmann::json::parse(scene);
  for (const auto& object : parsed["objects"])
    if (object.contains("mesh")) {
      const std::string mesh = object["mesh"];
      const fs::path copy = fs::path(dir + "/scenes/" + mesh).lexically_normal();
      test::write_file(copy.string(), test::read_file(test::data_path("scenes/" + mesh)));
    }
  const auto mapped = run_faisceau("map '" + path + "' -o '" + dir + "/map.json' --quiet");
  ASSERT_EQ(mapped.exit_code, 0) << mapped.err;
  EXPECT_TRUE(mapped.err.empty()) << "the example should give no warning: " << mapped.err;
  const auto checked = run_faisceau("check '" + dir + "/map.json'");
  EXPECT_EQ(checked.exit_code, 0) << checked.out;

  // What the document says it shows: the three objects, the cube's shadow,
  // the mirror showing the cube and the floor.
  const nlohmann::json map = nlohmann::json::parse(test::read_file(dir + "/map.json"));
  std::set<std::string> seen, reflected;
  bool shadow = false;
  for (const auto& region : map["regions"])
    for_each_element(region["path"], [&](const nlohmann::json& e) {
      seen.insert(e["object"]);
      if (e["event"] == "reflect") reflected.insert(e["object"]);
      if (e.contains("lit") && e["lit"] == nlohmann::json::array({0})) shadow = true;
    });
  EXPECT_EQ(seen, (std::set<std::string>{"floor", "mirror", "cube"}));
  EXPECT_EQ(reflected, (std::set<std::string>{"floor", "cube"}));
  EXPECT_TRUE(shadow);

  // Its source face indices: floor 0, mirror 1, the cube's six faces 2 to 7.
  const auto visible = run_faisceau("visible '" + path + "' --quiet");
  ASSERT_EQ(visible.exit_code, 0) << visible.err;
  const std::vector<std::string> rows = test::lines_of(visible.out);
  ASSERT_EQ(rows.size(), 9u) << visible.out;
  EXPECT_EQ(rows[1].rfind("0,floor,", 0), 0u) << rows[1];
  EXPECT_EQ(rows[2].rfind("1,mirror,", 0), 0u) << rows[2];
  for (int face = 2; face <= 7; ++face)
    EXPECT_EQ(rows[std::size_t(face) + 1].rfind(std::to_string(face) + ",cube,", 0), 0u) << rows[std::size_t(face) + 1];
  fs::remove_all(dir);
}

// A map's text without its `stats` line (timings differ between runs).
std::string without_stats(const std::string& map) {
  std::string out;
  for (const std::string& line : test::lines_of(map))
    if (line.rfind("  \"stats\": {", 0) != 0) out += line + "\n";
  return out;
}

TEST(MapDoc, TheExampleMapIsWhatTheProgramWritesForTheExampleScene) {
  const std::string text = doc("map-format.md");
  const std::string scene = json_block(text, "### The scene"), shown = json_block(text, "### Its map");
  ASSERT_FALSE(scene.empty());
  ASSERT_FALSE(shown.empty());
  const std::string dir = test::scratch_dir();
  test::write_file(dir + "/tiny.json", scene);
  const auto mapped = run_faisceau("map '" + dir + "/tiny.json' -o '" + dir + "/tiny-map.json' --quiet");
  ASSERT_EQ(mapped.exit_code, 0) << mapped.err;
  EXPECT_EQ(without_stats(shown), without_stats(test::read_file(dir + "/tiny-map.json")))
      << "docs/map-format.md's example map is not what `faisceau map` writes for its scene";
  EXPECT_NE(shown.find("  \"stats\": {"), std::string::npos);
  test::write_file(dir + "/shown.json", shown);
  const auto checked = run_faisceau("check '" + dir + "/shown.json'");
  EXPECT_EQ(checked.exit_code, 0) << checked.out;
  EXPECT_NE(checked.out.find("\nvalid: true\n"), std::string::npos) << checked.out;
  fs::remove_all(dir);
}

// The files git tracks in the source tree.
std::vector<std::string> tracked_files() {
  const std::string command = "git -C '" + std::string(FAISCEAU_SOURCE) + "' ls-files -z";
  std::FILE* pipe = ::popen(command.c_str(), "r");
  std::string listing;
  char buffer[4096];
  for (std::size_t n; pipe && (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) listing.append(buffer, n);
  const int status = pipe ? ::pclose(pipe) : -1;
  EXPECT_EQ(status, 0) << command << " failed: the test needs the git checkout";
  std::vector<std::string> files;
  for (std::size_t start = 0, end; (end = listing.find('\0', start)) != std::string::npos; start = end + 1)
    files.push_back(listing.substr(start, end - start));
  return files;
}

TEST(Docs, NoTrackedFileRefersToFilesOutsideTheProject) {
  // Spelt in parts, so that this file does not name them itself.
  const std::vector<std::string> outside = {std::string("..") + "/shared", std::string("SEED-") + "NOTES",
                                            std::string("CONTRACT") + ".md"};
  const std::vector<std::string> files = tracked_files();
  ASSERT_GT(files.size(), 100u);
  for (const std::string& file : files) {
    const std::string text = test::read_file(source_path(file));
    for (const std::string& name : outside) EXPECT_EQ(text.find(name), std::string::npos) << file << " mentions " << name;
  }
}

TEST(Docs, TheReadmeLinksTheDocumentsBeforeItsFirstSection) {
  std::string top;
  for (const std::string& line : test::lines_of(test::read_file(source_path("README.md")))) {
    if (line.rfind("## ", 0) == 0) break;
    top += line + "\n";
  }
  for (const char* name : {"docs/scene-format.md", "docs/map-format.md", "docs/cli.md"}) {
    EXPECT_NE(top.find(std::string("](") + name + ")"), std::string::npos) << "README.md should link " << name;
    EXPECT_TRUE(fs::is_regular_file(source_path(name))) << name;
  }
}

}  // namespace
}  // namespace faisceau
