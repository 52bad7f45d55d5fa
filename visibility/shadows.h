// Shadows from point lights (thesis §4.2.1.2): the
// visibility of a face from a light, with the light as apex and the face
// as screen. Every face blocks light, whatever `backfaces` says; the near
// plane does not clip light (docs/scene-format.md, "Light").
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <mutex>
#include <unordered_map>
#include <utility>
#include <vector>

#include "gmap/exact.h"
#include "beams/scene_grid.h"
#include "gmap/point_key.h"
#include "gmap/scene.h"

namespace faisceau {

struct ShadowStats {
  std::size_t beams = 0;       // light beams built (one per convex piece and light)
  std::size_t candidates = 0;  // faces classified against them
  std::size_t polygons = 0;    // shadow polygons cast
  std::size_t covered = 0;     // pieces wholly hidden from the light by one face
  std::size_t culled = 0;      // shadow polygons far from where their face shows
  std::size_t redundant = 0;   // occluders skipped: faces of a closed solid turned away from the light
  std::size_t unions = 0;      // faces and lights whose shadow polygons were joined into disjoint regions
  ShadowStats& operator+=(const ShadowStats& o);
};

// A corner of a shadow polygon, given by the point of the occluder that
// casts it: exact, and when it is a scene point its doubles. A scene point
// on the face's plane is its own shadow, so that its projection can be the
// one the face's own corners use.
struct ShadowCorner {
  ExactPoint3 point;
  bool scene_point = false;
  Vec3 original{0, 0, 0};
  bool on_plane = false;  // `original` (a scene point) is the shadow itself
  std::uint32_t planes = 0;  // bit c: on cut plane c (0 the piece's plane, 1 + k the side plane of its edge k)
};

// Where an occluder's edge (two scene points) meets the plane through the
// light and a receiving piece's edge (two scene points), one exact point
// for all the receivers that share that edge, so that the shadows cast on
// neighbouring faces meet at the very same point object. Per light.
class EdgeCuts {
 public:
  // The point, made by `make` the first time (by any thread).
  template <class Make>
  const ExactPoint3& get(const Vec3& r0, const Vec3& r1, const Vec3& o0, const Vec3& o1, const Make& make) {
    Key key{ordered(r0, r1), ordered(o0, o1)};
    Shard& shard = shards_[KeyHash()(key) % kShards];
    const std::lock_guard<std::mutex> lock(shard.mutex);
    auto it = shard.points.find(key);
    if (it == shard.points.end()) it = shard.points.emplace(key, make()).first;
    return it->second;
  }

 private:
  using Edge = std::pair<Vec3, Vec3>;
  static Edge ordered(const Vec3& a, const Vec3& b) {
    const bool less = a.x < b.x || (a.x == b.x && (a.y < b.y || (a.y == b.y && a.z < b.z)));
    return less ? Edge(a, b) : Edge(b, a);
  }
  struct Key {
    Edge receiver, occluder;
    bool operator==(const Key& o) const { return receiver == o.receiver && occluder == o.occluder; }
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      const PointKeyHash h;
      return h(PointKey(k.receiver.first)) ^ (h(PointKey(k.receiver.second)) * 3) ^
             (h(PointKey(k.occluder.first)) * 5) ^ (h(PointKey(k.occluder.second)) * 7);
    }
  };
  // Shards with a lock each, on cache lines of their own: threads working
  // on faces lit by one light seldom wait for each other.
  static constexpr std::size_t kShards = 64;
  struct alignas(64) Shard {
    std::mutex mutex;
    std::unordered_map<Key, ExactPoint3, KeyHash> points;
  };
  std::array<Shard, kShards> shards_;
};

// A shadow polygon: the central projection from the light onto the plane
// {x : normal·(x - on_plane) = 0} of the occluder's corners.
struct ShadowPolygon {
  std::vector<ShadowCorner> corners;
  ExactVector3 normal;
  ExactPoint3 on_plane;
  std::vector<Vec3> piece;  // the receiving piece's corners: cut plane 1 + k is through its edge k
  std::uint32_t piece_on_plane = 0;  // bit k: corner k exactly on the plane (a face planar only within tolerance may have corners off it)
  // Corner k's shadow, homogeneously as n / d with d > 0: one division
  // per screen coordinate once projected, instead of a chain of them.
  void shadow(std::size_t k, const ExactPoint3& light, ExactVector3& n, ExactFT& d) const;
};

// The parts of face `face`'s plane, inside the face, that the open segment
// to `light` finds blocked: one convex polygon per occluding face and
// convex piece, on the face's plane (they may overlap); or `covered` when
// one occluder per piece hides the whole face, without polygons. The light
// must be off the face's plane.
struct FaceShadow {
  bool covered = false;
  std::vector<ShadowPolygon> polygons;
};
// Occluder candidates come from the scene's grid: the faces of the cells
// the light beam (light to piece, front part) meets, but those for which
// `redundant(face)` holds (faces that block only where others do).
FaceShadow shadow_of(const SceneGrid& grid, int face, const Vec3& light, ShadowStats& stats,
                     const std::function<bool(int)>& redundant, EdgeCuts& edge_cuts);

// Twice the vector area of a scene face: the exact sum of its fan's cross
// products, along its normal (right-hand rule on the vertex order).
ExactVector3 fan_normal(const Scene& scene, const Face& face);

// Does the planar polygon turn one way only about `normal` (no reflex corner)?
bool convex(const std::vector<Vec3>& corners, const Vec3& normal);

// The convex pieces of a scene face: itself when convex, else triangles.
std::vector<std::vector<Vec3>> convex_pieces(const Scene& scene, const Face& face);

// The side of the face's plane a point is on: +1 the side its normal (the
// exact sum of the fan's cross products) points to, -1 the other, 0 on it.
int plane_side(const Scene& scene, const Face& face, const ExactPoint3& point);
// The same, in Epick for a triangle (exact, and cheaper than the sum).
int side_of(const Scene& scene, const Face& face, const Vec3& point);
// The same for a point at infinity in direction `toward`.
int plane_side_toward(const Scene& scene, const Face& face, const ExactVector3& toward);

}  // namespace faisceau
