// The double-precision plane filter: whenever it decides, it agrees with
// CGAL's exact orientation; it decides the plain cases; it leaves points on
// the plane (and a few ulps off it) undecided rather than guessing.
#include <gtest/gtest.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cmath>
#include <random>

#include "beams/beam.h"
#include "beams/filtered_plane.h"

namespace faisceau {
namespace {

int exact_orientation(const Vec3& o, const Vec3& a, const Vec3& b, const Vec3& q) {
  using P = CGAL::Epick::Point_3;
  // orientation(o, a, b, q) = sign det[a - o, b - o, q - o] = sign (q - o) · ((a - o) × (b - o)).
  return int(CGAL::orientation(P(o.x, o.y, o.z), P(a.x, a.y, a.z), P(b.x, b.y, b.z), P(q.x, q.y, q.z)));
}

struct Tally {
  long decided = 0, total = 0;
};

void check(const Vec3& o, const Vec3& a, const Vec3& b, const Vec3& q, Tally& tally) {
  const int filtered = FilteredPlane(o, a, b).sign(q);
  ++tally.total;
  if (filtered == 0) return;
  ++tally.decided;
  ASSERT_EQ(filtered, exact_orientation(o, a, b, q))
      << "o " << o.x << " " << o.y << " " << o.z << " q " << q.x << " " << q.y << " " << q.z;
}

TEST(FilteredPlane, AgreesWithTheExactPredicateAtEveryScale) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1, 1);
  for (const double scale : {1.0, std::ldexp(1.0, 20), std::ldexp(1.0, -20), 1e80, 1e-80}) {
    for (const double offset : {0.0, std::ldexp(1.0, 20) * scale}) {
      Tally random, near;
      auto point = [&] { return Vec3(offset + scale * unit(rng), offset + scale * unit(rng), scale * unit(rng)); };
      for (int i = 0; i < 20000; ++i) {
        const Vec3 o = point(), a = point(), b = point();
        check(o, a, b, point(), random);
        // On the plane up to rounding, then nudged by a few ulps: the hard cases.
        const double s = unit(rng), t = unit(rng);
        Vec3 q = o + s * (a - o) + t * (b - o);
        for (int k = 0; k < 3; ++k)
          for (int nudge = 0; nudge < int(rng() % 4); ++nudge) q[k] = std::nextafter(q[k], rng() % 2 ? INFINITY : -INFINITY);
        check(o, a, b, q, near);
      }
      // Random points are decided all but never; near ones mostly go to
      // the exact test (far from the origin an ulp of q is large against
      // the differences, and the nudged points are plainly off the plane).
      EXPECT_GT(random.decided, random.total * 99 / 100) << "scale " << scale << " offset " << offset;
      if (offset == 0) {
        EXPECT_LT(near.decided, near.total / 2) << "scale " << scale;
      }
    }
  }
}

TEST(FilteredPlane, PointsOnThePlaneAreLeftToTheExactTest) {
  // Integer coordinates: the plane z = x + y holds exactly.
  const FilteredPlane plane({0, 0, 0}, {1, 0, 1}, {0, 1, 1});
  EXPECT_EQ(plane.sign({3, 4, 7}), 0);
  EXPECT_EQ(plane.sign({0, 0, 0}), 0);
  EXPECT_NE(plane.sign({3, 4, 8}), 0);
  EXPECT_EQ(plane.sign({3, 4, 8}), exact_orientation({0, 0, 0}, {1, 0, 1}, {0, 1, 1}, {3, 4, 8}));
}

TEST(FilteredPlane, OutOfRangeDifferencesAreNotDecided) {
  // Differences below 1e-100 or above 1e100 could underflow or overflow in the products.
  EXPECT_EQ(FilteredPlane({0, 0, 0}, {1e-120, 0, 0}, {0, 1e-120, 0}).sign({0, 0, 1}), 0);
  EXPECT_EQ(FilteredPlane({0, 0, 0}, {1, 0, 0}, {0, 1, 0}).sign({0, 0, 1e120}), 0);
  EXPECT_EQ(FilteredPlane({0, 0, 0}, {1, 0, 0}, {0, 1, 0}).sign({0, 0, 1}), 1);
  EXPECT_EQ(FilteredPlane().sign({0, 0, 1}), 0);
}

// A beam classifies the same with and without its filters: against an eye
// (a scene point: side and face filters) at unit scale and far from it.
TEST(FilteredPlane, BeamClassesMatchTheExactPredicates) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1, 1);
  for (const double scale : {1.0, std::ldexp(1.0, -20), std::ldexp(1.0, 20)}) {
    const Vec3 eye(0, 0, 10 * scale);
    const Apex apex = Apex::at(eye);
    const std::vector<Vec3> face{{-scale, -scale, 0}, {scale, -scale, 0}, {scale, scale, 0}, {-scale, scale, 0}};
    const Beam beam(apex, face);
    for (int i = 0; i < 5000; ++i) {
      // Points on the side planes and the face plane, exactly or by a nudge.
      const double t = unit(rng) * 2, z = 10 * scale * unit(rng);
      Vec3 q(scale * (1 - z / (10 * scale)), t * scale, z);  // x on the plane through the edge x = scale
      if (rng() % 2) q.x = std::nextafter(q.x, rng() % 2 ? INFINITY : -INFINITY);
      const Vec3 tri[3] = {q, q + Vec3(0, scale, 0), q + Vec3(0, 0, scale * 0.5)};
      const BeamClass c = beam.classify(tri, 3);
      // The same classification from the exact predicates alone.
      bool all_out = false, crossing = false;
      for (std::size_t k = 0; k < face.size(); ++k) {
        bool out = true, in = true;
        for (const Vec3& v : tri) {
          const int s = exact_orientation(face[k], eye, face[(k + 1) % face.size()], v) *
                        exact_orientation(face[k], eye, face[(k + 1) % face.size()], face[(k + 2) % face.size()]);
          out &= s <= 0;
          in &= s >= 0;
        }
        all_out |= out;
        crossing |= !in;
      }
      const BeamSide expected = all_out ? BeamSide::outside : crossing ? BeamSide::crossing : BeamSide::inside;
      ASSERT_EQ(int(c.beam), int(expected)) << "scale " << scale << " point " << i;
    }
  }
}

}  // namespace
}  // namespace faisceau
