// Progressive radiosity (visibility/radiosity.h) with the ray tracer's
// visibility rays (RayTracer::segment_blocked): the form factor against its
// closed form, energy accounting, and convergence in a closed box.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/geometric.hpp>

#include "gmap/scene.h"
#include "render/raytracer.h"
#include "visibility/radiosity.h"

namespace faisceau {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Differential area facing a rectangle a × b at distance c, on the normal
// through one of its corners (Howell's catalogue, C-11).
double corner_form_factor(double a, double b, double c) {
  const double x = a / c, y = b / c;
  return (x / std::sqrt(1 + x * x) * std::atan(y / std::sqrt(1 + x * x)) +
          y / std::sqrt(1 + y * y) * std::atan(x / std::sqrt(1 + y * y))) /
         (2 * kPi);
}

TEST(Radiosity, PointToUnitSquareMatchesTheClosedForm) {
  const glm::dvec3 n(0, 0, 1);
  const std::vector<glm::dvec3> centred = {{-0.5, -0.5, 1}, {0.5, -0.5, 1}, {0.5, 0.5, 1}, {-0.5, 0.5, 1}};
  EXPECT_NEAR(point_polygon_form_factor({0, 0, 0}, n, centred), 4 * corner_form_factor(0.5, 0.5, 1), 1e-12);
  const std::vector<glm::dvec3> cornered = {{0, 0, 1}, {0, 1, 1}, {1, 1, 1}, {1, 0, 1}};  // clockwise too
  EXPECT_NEAR(point_polygon_form_factor({0, 0, 0}, n, cornered), corner_form_factor(1, 1, 1), 1e-12);
  // Half behind the point's plane: only the front half counts.
  const std::vector<glm::dvec3> across = {{-0.5, -1, -1}, {0.5, -1, -1}, {0.5, -1, 1}, {-0.5, -1, 1}};
  const std::vector<glm::dvec3> front = {{-0.5, -1, 0}, {0.5, -1, 0}, {0.5, -1, 1}, {-0.5, -1, 1}};
  EXPECT_NEAR(point_polygon_form_factor({0, 0, 0}, n, across), point_polygon_form_factor({0, 0, 0}, n, front), 1e-15);
  EXPECT_GT(point_polygon_form_factor({0, 0, 0}, n, front), 0);
}

// A unit cube's six faces, reflectance rho; the floor emits `emit` upward (inside).
Scene cube(double rho, double emit) {
  const std::string grey = "[" + std::to_string(rho) + ", " + std::to_string(rho) + ", " + std::to_string(rho) + "]";
  const std::string json = R"({"camera": {"eye": [0.5, 0.5, 0.5], "look_at": [0.5, 0.5, 1], "fov_y_deg": 90, "width": 16, "height": 16},
    "materials": {"wall": {"color": )" + grey + R"(}, "lamp": {"color": )" + grey + R"(, "emit": [)" +
                           std::to_string(emit) + R"(, 0, 0]}},
    "objects": [
      {"name": "floor", "material": "lamp", "polygons": [[[0, 0, 0], [0, 0, 1], [1, 0, 1], [1, 0, 0]]]},
      {"name": "walls", "material": "wall", "polygons": [
        [[0, 1, 0], [1, 1, 0], [1, 1, 1], [0, 1, 1]], [[0, 0, 1], [0, 1, 1], [1, 1, 1], [1, 0, 1]],
        [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], [[0, 0, 0], [0, 1, 0], [0, 1, 1], [0, 0, 1]],
        [[1, 0, 0], [1, 0, 1], [1, 1, 1], [1, 1, 0]]]}]})";
  return load_scene_text(json, "cube.json", ".", [](const std::string&, const std::string&) {});
}

// The cube with an open front and a block inside: light escapes and is hidden.
Scene open_box() {
  const std::string json = R"({"camera": {"eye": [0.5, 0.5, -2], "look_at": [0.5, 0.5, 0], "fov_y_deg": 40, "width": 16, "height": 16},
    "materials": {"white": {"color": [0.7, 0.6, 0.5]}, "lamp": {"color": [0.5, 0.5, 0.5], "emit": [3, 2, 1]}},
    "objects": [
      {"name": "box", "material": "white", "polygons": [
        [[0, 0, 0], [0, 0, 1], [1, 0, 1], [1, 0, 0]], [[0, 1, 0], [1, 1, 0], [1, 1, 1], [0, 1, 1]],
        [[0, 0, 1], [0, 1, 1], [1, 1, 1], [1, 0, 1]], [[0, 0, 0], [0, 1, 0], [0, 1, 1], [0, 0, 1]],
        [[1, 0, 0], [1, 0, 1], [1, 1, 1], [1, 1, 0]]]},
      {"name": "block", "material": "white", "polygons": [[[0.2, 0.4, 0.2], [0.2, 0.4, 0.8], [0.8, 0.4, 0.8]]]},
      {"name": "lamp", "material": "lamp", "polygons": [[[0.4, 0.99, 0.4], [0.6, 0.99, 0.4], [0.6, 0.99, 0.6], [0.4, 0.99, 0.6]]]}]})";
  return load_scene_text(json, "open.json", ".", [](const std::string&, const std::string&) {});
}

ProgressiveRadiosity solve(const Scene& scene, const RayTracer& tracer, double size, int threads = 1) {
  return ProgressiveRadiosity(
      mesh_patches(scene, size),
      [&](const glm::dvec3& from, int face, const glm::dvec3& to) { return tracer.segment_blocked(from, face, to); },
      threads);
}

TEST(Radiosity, MeshingCoversEveryFaceOnBothSides) {
  const Scene scene = open_box();
  const std::vector<Patch> patches = mesh_patches(scene, 0.1);
  std::vector<double> front(scene.faces.size(), 0), back(scene.faces.size(), 0);
  for (const Patch& p : patches) {
    (p.front ? front : back)[std::size_t(p.face)] += p.area;
    for (std::size_t k = 0; k < p.corners.size(); ++k)
      EXPECT_LE(glm::length(p.corners[(k + 1) % p.corners.size()] - p.corners[k]), 0.1 + 1e-12);
  }
  const double areas[] = {1, 1, 1, 1, 1, 0.18, 0.04};
  for (std::size_t f = 0; f < scene.faces.size(); ++f) {
    EXPECT_NEAR(front[f], areas[f], 1e-12) << f;
    EXPECT_NEAR(back[f], areas[f], 1e-12) << f;
  }
}

TEST(Radiosity, FormFactorsFromAPatchInAClosedBoxSumToOne) {
  const Scene scene = cube(0.5, 1);
  const RayTracer tracer(scene, ShadingMode::flat);
  const ProgressiveRadiosity solution = solve(scene, tracer, 0.25);
  int checked = 0;
  for (std::size_t i = 0; i < solution.patches().size(); ++i) {
    const Patch& p = solution.patches()[i];
    if (p.face != 0 || !p.front) continue;  // the floor's inside: a centre patch, edge and corner patches
    double sum = 0;
    for (const double f : solution.form_factors(i)) sum += f;
    EXPECT_NEAR(sum, 1, 1e-9) << "patch " << i;
    ++checked;
  }
  EXPECT_EQ(checked, 16);
}

TEST(Radiosity, EnergyIsAccountedForAfterEveryShooting) {
  const Scene scene = open_box();
  const RayTracer tracer(scene, ShadingMode::flat);
  ProgressiveRadiosity solution = solve(scene, tracer, 0.2, 2);
  const glm::dvec3 emitted = solution.energy().emitted;
  EXPECT_NEAR(emitted.x, 3 * 0.04, 1e-15);
  for (int k = 0; k < 300 && solution.shoot(); ++k) {
    const RadiosityEnergy& e = solution.energy();
    for (int c = 0; c < 3; ++c)
      ASSERT_NEAR(e.unshot[c] + e.absorbed[c] + e.escaped[c], emitted[c], 1e-9 * emitted[c])
          << "channel " << c << " after " << solution.shootings() << " shootings";
  }
  EXPECT_GT(total(solution.energy().escaped), 0);  // the open front
  EXPECT_GT(total(solution.energy().absorbed), 0);
}

TEST(Radiosity, ClosedBoxConvergesToTheGeometricSeries) {
  const double rho = 0.5, emit = 2;
  const Scene scene = cube(rho, emit);
  const RayTracer tracer(scene, ShadingMode::flat);
  ProgressiveRadiosity solution = solve(scene, tracer, 0.25);
  while (solution.energy().unshot.x > 1e-7 * solution.energy().emitted.x) ASSERT_TRUE(solution.shoot());
  double power = 0;
  for (std::size_t i = 0; i < solution.patches().size(); ++i)
    power += solution.radiosity()[i].x * solution.patches()[i].area;
  // Σ B·A = E·A / (1 − ρ) less the unshot part's later bounces (below 1e-7 × 2).
  EXPECT_NEAR(power, emit / (1 - rho), 1e-6 * emit / (1 - rho));
  EXPECT_LT(solution.energy().escaped.x, 1e-9 * emit);  // an enclosure loses nothing
}

TEST(Radiosity, ResultDoesNotDependOnTheThreadCount) {
  const Scene scene = open_box();
  const RayTracer tracer(scene, ShadingMode::flat);
  ProgressiveRadiosity one = solve(scene, tracer, 0.2, 1), two = solve(scene, tracer, 0.2, 2);
  for (int k = 0; k < 50; ++k) one.shoot(), two.shoot();
  EXPECT_EQ(one.radiosity(), two.radiosity());
  EXPECT_EQ(one.rays(), two.rays());
}

}  // namespace
}  // namespace faisceau
