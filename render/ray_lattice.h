// The corner rays of the beam tracer (render/beam_tracer.h), one per point
// of the image's finest sub-pixel lattice, each cast at most once whatever
// beams, tiles and threads share it (the thesis cast a sub-beam's corners
// again for each neighbour: up to 1.75 rays per pixel where one suffices).
//
// The lattice has (W·sub + 1) × (H·sub + 1) points, point (X, Y) at screen
// point (X / sub, Y / sub). A point inside a tile (or on the image's
// border) belongs to that tile alone and is kept, while the tile is worked
// on, by the one thread working on it, with no locking; a point on a
// border between tiles is kept in a map shared by all threads, where the
// first thread to ask casts it and any other waits for it. A ray's value
// depends only on its point, so the image does not depend on which thread
// cast what.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <vector>

#include <glm/vec3.hpp>

namespace faisceau {

// A hit along the chain a sight line follows through mirrors (the
// reflected branch, which the ray tracer follows first).
struct ChainHit {
  glm::dvec3 point{0};
  int face = -1;          // scene face index; -1: the line left the scene
  std::uint64_t lit = 0;  // bit l when light l < 64 reaches the point
};
constexpr int kMirrorChain = 4;  // the first hit and up to three reflections

// What the beam tracer keeps of one sight line.
struct CornerRay {
  glm::dvec3 sight{0};  // the sight line's direction (perspective) or origin (orthographic)
  glm::dvec3 color{0};
  // The first hit, then while the face hit is a mirror the hit of its reflection.
  std::array<ChainHit, kMirrorChain> chain{};
  int chain_length = 1;
  std::uint64_t signature = 0;  // of the path after the first hit (faces, depths, lights): equal paths, equal signatures
};

class RayLattice {
 public:
  // Fills `ray` for lattice point (X, Y).
  using Cast = std::function<void(int X, int Y, CornerRay& ray)>;

  // `tile`: the tile side in pixels.
  RayLattice(int width, int height, int sub, int tile);

  // One thread's points of the tile it works on.
  class TileStore {
   public:
    TileStore() = default;

   private:
    friend class RayLattice;
    struct Entry {
      std::uint32_t stamp = 0;
      CornerRay ray;
    };
    std::vector<Entry> entries_;
    int x0_ = 0, y0_ = 0;       // the tile's first lattice point
    std::uint32_t stamp_ = 0;   // entries with another stamp are empty
  };

  TileStore tile_store() const;
  // Starts the tile whose first lattice point is (X0, Y0).
  void begin_tile(TileStore& store, int X0, int Y0) const;

  // The ray at (X, Y), a point of the store's tile, cast with `cast` by
  // this thread unless some thread already has (or is: then it waits).
  const CornerRay& get(TileStore& store, int X, int Y, const Cast& cast);

 private:
  struct Shared {
    std::atomic<int> state{0};  // 0 free, 1 being cast, 2 ready
    CornerRay ray;
  };
  struct Shard {
    std::mutex mutex;
    std::unordered_map<std::uint64_t, Shared> points;
  };
  static constexpr std::size_t kShards = 64;

  bool shared(int X, int Y) const;
  const CornerRay& get_shared(int X, int Y, const Cast& cast);

  int columns_, rows_;  // lattice points per row, per column: W·sub + 1, H·sub + 1
  int tile_points_;     // lattice steps per tile side: tile·sub
  std::unique_ptr<Shard[]> shards_;
};

}  // namespace faisceau
