// fuzz_hard: the stability suite's long run, outside ctest. Checks seeds
// FIRST .. FIRST+COUNT-1 of the near-degenerate scene generator
// (hard/seed_check.h), with progress on stderr; stops at the first failure
// and prints its seed, what failed and the scene JSON on stdout. With
// --minimize SEED, shrinks a failing seed's scene light by light and
// polygon by polygon while it still fails the same way, for a bug report.
#include <cctype>
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hard/seed_check.h"

namespace {

const char kUsage[] =
    "usage: fuzz_hard FIRST COUNT [--keep-going] [--fast-kernel]\n"
    "       fuzz_hard --minimize SEED [--fast-kernel]\n"
    "       fuzz_hard --scene SEED\n"
    "       fuzz_hard --check SCENE.json\n"
    "Checks the stability suite's seeds FIRST .. FIRST+COUNT-1: each seed's near-degenerate\n"
    "scene goes through the direct map, which must be valid, partition the screen and agree\n"
    "with the exact reference ray cast; where the scene has lights (odd seeds), its shadows\n"
    "must agree with the exact tracer. Progress and totals on stderr (seeds, exactly\n"
    "degenerate orientation predicates, seeds with lights, failures, time). At the first\n"
    "failure: its seed, what failed and its scene JSON on stdout, exit 1.\n"
    "  --keep-going  check every seed; list the failing ones at the end (exit 1 if any)\n"
    "  --minimize    remove the seed's lights, then polygons, one at a time while the scene\n"
    "                still fails with the same first line (numbers aside); print what is left\n"
    "  --scene       print the seed's scene JSON (its configuration on stderr)\n"
    "  --check       run the same checks on a scene file (e.g. a minimized one, edited); exit 1 if one fails\n"
    "  --fast-kernel compute the maps with the fast kernel (outside the contract: the suite\n"
    "                should catch it, see tests/hard/test_fast_kernel.cpp)\n";

faisceau::Kernel kernel = faisceau::Kernel::exact;

bool parse(const char* text, std::uint64_t& out) {
  char* end = nullptr;
  out = std::strtoull(text, &end, 10);
  return *text && *end == 0;
}

void print_failure(const faisceau::hard::SeedResult& r) {
  std::printf("seed %" PRIu64 " failed: %s\n%s--- scene ---\n%s", r.seed, r.name.c_str(), r.failure.c_str(),
              r.json.c_str());
  std::fflush(stdout);
}

// A failure's first line without its numbers: what kind of failure it is.
std::string failure_kind(const std::string& failure) {
  std::string kind;
  for (const char c : failure.substr(0, failure.find('\n')))
    if (!std::isdigit(static_cast<unsigned char>(c)) && c != '.' && c != '-') kind += c;
  return kind;
}

int minimize(std::uint64_t seed) {
  using namespace faisceau::hard;
  const DegenerateScene d = degenerate_scene(seed);
  HardScene scene = d.scene;
  SeedResult r = check_seed(seed, kernel);
  if (r.ok()) {
    std::fprintf(stderr, "fuzz_hard: seed %" PRIu64 " passes: nothing to minimize\n", seed);
    return 0;
  }
  const std::string kind = failure_kind(r.failure);
  std::fprintf(stderr, "minimizing seed %" PRIu64 " (%zu polygons, %zu lights), failing with: %s\n", seed,
               scene.polygon_count(), scene.lights.size(), kind.c_str());
  for (bool shrunk = true; shrunk;) {
    shrunk = false;
    for (std::size_t l = 0; l < scene.lights.size(); ++l) {
      HardScene smaller = scene;
      smaller.lights.erase(smaller.lights.begin() + l);
      const SeedResult s = check_scene_json(scene_json(smaller), r.name, kernel);
      if (s.ok() || failure_kind(s.failure) != kind) continue;
      scene = smaller;
      r = s;
      shrunk = true;
      --l;
    }
    for (std::size_t o = 0; o < scene.objects.size(); ++o)
      for (std::size_t p = 0; p < scene.objects[o].polygons.size(); ++p) {
        HardScene smaller = scene;
        smaller.objects[o].polygons.erase(smaller.objects[o].polygons.begin() + p);
        if (smaller.objects[o].polygons.empty()) smaller.objects.erase(smaller.objects.begin() + o);
        const SeedResult s = check_scene_json(scene_json(smaller), r.name, kernel);
        if (s.ok() || failure_kind(s.failure) != kind) continue;
        scene = smaller;
        r = s;
        shrunk = true;
        --p;  // the next polygon now has this index
        if (o >= scene.objects.size()) break;
      }
  }
  r.seed = seed;
  std::fprintf(stderr, "left: %zu polygons, %zu lights\n", scene.polygon_count(), scene.lights.size());
  print_failure(r);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  bool keep_going = false, minimize_seed = false, print_scene = false, check_file = false;
  std::vector<std::string> numbers;
  for (const std::string& a : args) {
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (a == "--keep-going")
      keep_going = true;
    else if (a == "--minimize")
      minimize_seed = true;
    else if (a == "--scene")
      print_scene = true;
    else if (a == "--check")
      check_file = true;
    else if (a == "--fast-kernel")
      kernel = faisceau::Kernel::fast;
    else
      numbers.push_back(a);
  }
  std::uint64_t first = 0, count = 0;
  if (check_file) {
    if (numbers.size() != 1) {
      std::fprintf(stderr, "fuzz_hard: error: --check: expected one SCENE.json\n%s", kUsage);
      return 2;
    }
    std::ifstream in(numbers[0], std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    if (!in) {
      std::fprintf(stderr, "fuzz_hard: error: %s: cannot read\n", numbers[0].c_str());
      return 2;
    }
    const faisceau::hard::SeedResult r = faisceau::hard::check_scene_json(text.str(), numbers[0], kernel);
    std::printf("%s: %s\n%s", numbers[0].c_str(), r.ok() ? "ok" : "failed", r.failure.c_str());
    return r.ok() ? 0 : 1;
  }
  if (minimize_seed || print_scene) {
    if (numbers.size() != 1 || !parse(numbers[0].c_str(), first)) {
      std::fprintf(stderr, "fuzz_hard: error: %s: expected one SEED\n%s", minimize_seed ? "--minimize" : "--scene",
                   kUsage);
      return 2;
    }
    if (minimize_seed) return minimize(first);
    const faisceau::hard::DegenerateScene d = faisceau::hard::degenerate_scene(first);
    std::fprintf(stderr, "%s\n", d.name.c_str());
    std::fputs(faisceau::hard::scene_json(d.scene).c_str(), stdout);
    return 0;
  }
  if (numbers.size() != 2 || !parse(numbers[0].c_str(), first) || !parse(numbers[1].c_str(), count)) {
    std::fprintf(stderr, "fuzz_hard: error: arguments: expected FIRST COUNT\n%s", kUsage);
    return 2;
  }

  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  faisceau::hard::DegeneracyCount degenerate;
  std::vector<std::uint64_t> failed;
  std::uint64_t done = 0, slowest = first, lit = 0, lit_failed = 0, shadow_points = 0;
  double slowest_seconds = 0, last_report = 0;
  auto report = [&](const char* what) {
    std::fprintf(stderr,
                 "%s: %" PRIu64 " seeds from %" PRIu64 ", %zu failed, degenerate predicates: collinear %zu (of %zu), "
                 "coplanar %zu (of %zu), edge-on faces %zu, lights on a plane %zu, on an edge line %zu, above a "
                 "corner %zu; %" PRIu64 " seeds with lights (%" PRIu64 " failed, %" PRIu64
                 " shadow points); %.1f s (%.1f ms per seed; slowest seed %" PRIu64 ", %.2f s)\n",
                 what, done, first, failed.size(), degenerate.collinear, degenerate.collinear_tested,
                 degenerate.coplanar, degenerate.coplanar_tested, degenerate.edge_on, degenerate.light_coplanar,
                 degenerate.light_collinear, degenerate.light_above, lit, lit_failed, shadow_points, elapsed(),
                 done ? 1000 * elapsed() / double(done) : 0.0, slowest, slowest_seconds);
  };
  for (std::uint64_t seed = first; seed < first + count; ++seed) {
    const faisceau::hard::SeedResult r = faisceau::hard::check_seed(seed, kernel);
    ++done;
    degenerate += r.degeneracies;
    if (r.lights) {
      ++lit;
      lit_failed += !r.ok();
      shadow_points += r.shadow_points;
    }
    if (r.seconds > slowest_seconds) slowest_seconds = r.seconds, slowest = seed;
    if (!r.ok()) {
      failed.push_back(seed);
      print_failure(r);
      if (!keep_going) break;
    }
    if (elapsed() - last_report >= 10) {
      last_report = elapsed();
      report("progress");
    }
  }
  report("done");
  if (!failed.empty()) {
    std::string list;
    for (const std::uint64_t s : failed) list += " " + std::to_string(s);
    std::fprintf(stderr, "failing seeds:%s\n", list.c_str());
  }
  return failed.empty() ? 0 : 1;
}
