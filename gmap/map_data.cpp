#include "gmap/map_data.h"

#include <algorithm>
#include <array>

namespace faisceau {
namespace {

struct KindName {
  EdgeKind kind;
  const char* name;
};

// docs/map-format.md, `edges[].kind`.
constexpr std::array<KindName, 8> kKindNames{{
    {EdgeKind::silhouette, "silhouette"},
    {EdgeKind::crease, "crease"},
    {EdgeKind::boundary, "boundary"},
    {EdgeKind::intersection, "intersection"},
    {EdgeKind::shadow, "shadow"},
    {EdgeKind::reflection, "reflection"},
    {EdgeKind::refraction, "refraction"},
    {EdgeKind::screen, "screen"},
}};

}  // namespace

const char* path_event_name(PathEvent event) {
  switch (event) {
    case PathEvent::eye: return "eye";
    case PathEvent::reflect: return "reflect";
    case PathEvent::refract: return "refract";
  }
  return "eye";  // unreachable: every enumerator is listed
}

const char* edge_kind_name(EdgeKind kind) {
  for (const auto& k : kKindNames)
    if (k.kind == kind) return k.name;
  return "silhouette";  // unreachable: every enumerator is listed
}

std::optional<EdgeKind> edge_kind_from_name(const std::string& name) {
  for (const auto& k : kKindNames)
    if (name == k.name) return k.kind;
  return std::nullopt;
}

// The plain shoelace formula 0.5 * sum(x_i * y_{i+1} - x_{i+1} * y_i), with
// the coordinates taken relative to the first vertex: the same value
// mathematically (the translation terms cancel around a closed ring), with
// far less cancellation in double precision. With y pointing down, the
// contract's outer rings (e.g. [[10.5,20.25],[30,20.25],[30,40]]) are
// positive: they turn clockwise as seen on the screen.
double ring_area(const Ring& ring) {
  const std::size_t n = ring.size();
  if (n < 3) return 0.0;
  const glm::dvec2 o = ring[0];
  double twice = 0.0;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const glm::dvec2 p = ring[i] - o, q = ring[i + 1] - o;
    twice += p.x * q.y - q.x * p.y;
  }
  return 0.5 * twice;
}

}  // namespace faisceau

namespace faisceau {

const ShadingFace* MapShading::find(int source_face) const {
  const auto it = std::lower_bound(faces.begin(), faces.end(), source_face,
                                   [](const ShadingFace& f, int face) { return f.face < face; });
  return it != faces.end() && it->face == source_face ? &*it : nullptr;
}

}  // namespace faisceau
