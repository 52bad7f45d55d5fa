// Exact-coordinate keys for hashing 3D points: equal doubles, equal keys
// (-0.0 and 0.0 fold together). Used to weld vertices and to cache per
// distinct point.
#pragma once

#include <cstdint>
#include <cstring>

#include <glm/vec3.hpp>

namespace faisceau {

struct PointKey {
  double x, y, z;
  explicit PointKey(const glm::dvec3& p) : x(p.x), y(p.y), z(p.z) {}
  bool operator==(const PointKey& o) const { return x == o.x && y == o.y && z == o.z; }
};

struct PointKeyHash {
  std::size_t operator()(const PointKey& k) const {
    std::uint64_t h = 1469598103934665603ull;
    for (double v : {k.x, k.y, k.z}) {
      if (v == 0) v = 0;  // folds -0.0
      std::uint64_t bits;
      std::memcpy(&bits, &v, sizeof bits);
      h = (h ^ bits) * 1099511628211ull;
      h ^= h >> 29;
    }
    return std::size_t(h);
  }
};

}  // namespace faisceau
