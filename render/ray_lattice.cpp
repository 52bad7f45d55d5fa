#include "render/ray_lattice.h"

#include <thread>

namespace faisceau {

RayLattice::RayLattice(int width, int height, int sub, int tile)
    : columns_(width * sub + 1), rows_(height * sub + 1), tile_points_(tile * sub),
      shards_(std::make_unique<Shard[]>(kShards)) {}

RayLattice::TileStore RayLattice::tile_store() const {
  TileStore store;
  store.entries_.resize(std::size_t(tile_points_ + 1) * std::size_t(tile_points_ + 1));
  return store;
}

void RayLattice::begin_tile(TileStore& store, int X0, int Y0) const {
  store.x0_ = X0;
  store.y0_ = Y0;
  if (++store.stamp_ == 0) {  // wrapped: forget every entry
    for (auto& e : store.entries_) e.stamp = 0;
    store.stamp_ = 1;
  }
}

bool RayLattice::shared(int X, int Y) const {
  return (X % tile_points_ == 0 && X > 0 && X < columns_ - 1) || (Y % tile_points_ == 0 && Y > 0 && Y < rows_ - 1);
}

const CornerRay& RayLattice::get(TileStore& store, int X, int Y, const Cast& cast) {
  if (shared(X, Y)) return get_shared(X, Y, cast);
  TileStore::Entry& e =
      store.entries_[std::size_t(Y - store.y0_) * std::size_t(tile_points_ + 1) + std::size_t(X - store.x0_)];
  if (e.stamp != store.stamp_) {
    cast(X, Y, e.ray);
    e.stamp = store.stamp_;
  }
  return e.ray;
}

const CornerRay& RayLattice::get_shared(int X, int Y, const Cast& cast) {
  const std::uint64_t key = std::uint64_t(Y) * std::uint64_t(columns_) + std::uint64_t(X);
  Shard& shard = shards_[(key * 0x9e3779b97f4a7c15ULL) >> 58];
  Shared* point;
  {
    const std::lock_guard<std::mutex> guard(shard.mutex);
    point = &shard.points[key];  // nodes never move: the pointer stays valid
  }
  for (;;) {
    const int state = point->state.load(std::memory_order_acquire);
    if (state == 2) return point->ray;
    int free = 0;
    if (state == 0 && point->state.compare_exchange_strong(free, 1, std::memory_order_acquire)) {
      try {
        cast(X, Y, point->ray);
      } catch (...) {
        point->state.store(0, std::memory_order_release);  // a waiting thread casts it, or fails too
        throw;
      }
      point->state.store(2, std::memory_order_release);
      return point->ray;
    }
    std::this_thread::yield();  // another thread is casting it
  }
}

}  // namespace faisceau
