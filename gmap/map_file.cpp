#include "gmap/map_file.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "gmap/input_file.h"
#include "gmap/json_reader.h"

namespace faisceau {
namespace {

using json = nlohmann::json;

// ---------------------------------------------------------------------------
// Writing: text is produced directly (no DOM), in 64 KiB chunks.

class Writer {
 public:
  explicit Writer(std::ostream& out) : out_(out) { buf_.reserve(kChunk + 1024); }
  ~Writer() = default;

  void raw(const char* s) {
    buf_ += s;
    maybe_flush();
  }
  void raw(char c) { buf_ += c; }

  // The shortest decimal form that reads back as the same double
  // (std::to_chars: locale-independent, integers without a fraction).
  // Negative zero keeps its sign through a reader that parses "-0" as the
  // integer 0.
  void number(double x) {
    if (x == 0 && std::signbit(x)) {
      buf_ += "-0.0";
      return;
    }
    if (!std::isfinite(x)) throw std::runtime_error("map writer: non-finite number");
    char tmp[32];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, x);
    buf_.append(tmp, r.ptr);
    maybe_flush();
  }
  void integer(long x) {
    char tmp[24];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, x);
    buf_.append(tmp, r.ptr);
  }
  void string(const std::string& s) {
    buf_ += '"';
    for (const char c : s) {
      const auto u = static_cast<unsigned char>(c);
      if (c == '"') buf_ += "\\\"";
      else if (c == '\\') buf_ += "\\\\";
      else if (c == '\n') buf_ += "\\n";
      else if (c == '\t') buf_ += "\\t";
      else if (c == '\r') buf_ += "\\r";
      else if (u < 0x20) {
        static const char* hex = "0123456789abcdef";
        buf_ += "\\u00";
        buf_ += hex[u >> 4];
        buf_ += hex[u & 15];
      } else {
        buf_ += c;
      }
    }
    buf_ += '"';
    maybe_flush();
  }
  void point(const glm::dvec2& p) {
    raw('[');
    number(p.x);
    raw(", ");
    number(p.y);
    raw(']');
  }
  void vec3(const glm::dvec3& v) {
    raw('[');
    number(v.x);
    raw(", ");
    number(v.y);
    raw(", ");
    number(v.z);
    raw(']');
  }
  void finish() {
    out_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    buf_.clear();
  }

 private:
  static constexpr std::size_t kChunk = 1 << 16;
  void maybe_flush() {
    if (buf_.size() >= kChunk) finish();
  }
  std::ostream& out_;
  std::string buf_;
};

void write_path(Writer& w, const std::vector<PathElement>& path) {
  w.raw('[');
  for (std::size_t i = 0; i < path.size(); ++i) {
    const PathElement& e = path[i];
    if (i) w.raw(", ");
    w.raw("{\"face\": ");
    w.integer(e.face);
    w.raw(", \"object\": ");
    w.string(e.object);
    w.raw(", \"event\": \"");
    w.raw(path_event_name(e.event));
    w.raw('"');
    if (e.lit) {
      w.raw(", \"lit\": [");
      for (std::size_t k = 0; k < e.lit->size(); ++k) {
        if (k) w.raw(", ");
        w.number((*e.lit)[k]);
      }
      w.raw(']');
    }
    if (e.truncated) w.raw(", \"truncated\": true");
    if (!e.transmitted.empty()) {
      w.raw(", \"transmitted\": ");
      write_path(w, e.transmitted);
    }
    w.raw('}');
  }
  w.raw(']');
}

void write_region(Writer& w, const Region& r) {
  w.raw("    {\"id\": ");
  w.integer(r.id);
  w.raw(", \"path\": ");
  write_path(w, r.path);
  w.raw(", \"color\": ");
  w.vec3(r.color);
  w.raw(", \"rings\": [");
  for (std::size_t k = 0; k < r.rings.size(); ++k) {
    if (k) w.raw(", ");
    w.raw('[');
    const Ring& ring = r.rings[k];
    for (std::size_t i = 0; i < ring.size(); ++i) {
      if (i) w.raw(", ");
      w.point(ring[i]);
    }
    w.raw(']');
  }
  w.raw("]}");
}

// The bits of some doubles: a key that tells -0 from 0, so that tables
// built from it keep every value as it was.
template <std::size_t N>
std::array<std::uint64_t, N> bits_of(const std::array<double, N>& values) {
  std::array<std::uint64_t, N> out;
  for (std::size_t i = 0; i < N; ++i) std::memcpy(&out[i], &values[i], sizeof(double));
  return out;
}

// Index of `key` in a table of first appearances.
template <class Key>
std::size_t index_in(std::map<Key, std::size_t>& table, const Key& key) {
  return table.emplace(key, table.size()).first->second;
}

// The `shading` member (an extension of the contract, see map_data.h).
// Materials and mesh vertices (a corner's point and normal) are written
// once, in tables, and faces refer to them by index: a mesh's vertex is
// shared by about six faces.
void write_shading(Writer& w, const MapShading& s) {
  using Material = std::array<std::uint64_t, 6>;
  using Vertex = std::array<std::uint64_t, 6>;
  std::map<Material, std::size_t> materials;
  std::map<Vertex, std::size_t> vertices;
  std::vector<std::size_t> face_material;
  std::vector<std::size_t> corner_vertex;
  std::vector<const ShadingFace*> material_faces;                      // first face of each material
  std::vector<std::pair<const ShadingFace*, std::size_t>> vertex_at;  // first corner of each vertex
  // Corners without one normal each are flat shading (shading_normal).
  const auto smooth = [](const ShadingFace& f) {
    return f.corners.size() >= 3 && f.corner_normals.size() == f.corners.size();
  };
  for (const ShadingFace& f : s.faces) {
    const std::size_t m = index_in(materials, bits_of<6>({f.color.r, f.color.g, f.color.b, f.reflect, f.transmit, f.ior}));
    if (m == material_faces.size()) material_faces.push_back(&f);
    face_material.push_back(m);
    for (std::size_t k = 0; smooth(f) && k < f.corners.size(); ++k) {
      const glm::dvec3 &p = f.corners[k], &n = f.corner_normals[k];
      const std::size_t v = index_in(vertices, bits_of<6>({p.x, p.y, p.z, n.x, n.y, n.z}));
      if (v == vertex_at.size()) vertex_at.emplace_back(&f, k);
      corner_vertex.push_back(v);
    }
  }
  const ShadingCamera& c = s.camera;
  w.raw(",\n  \"shading\": {\"camera\": {\"eye\": ");
  w.vec3(c.eye);
  w.raw(", \"f\": ");
  w.vec3(c.f);
  w.raw(", \"r\": ");
  w.vec3(c.r);
  w.raw(", \"u\": ");
  w.vec3(c.u);
  w.raw(", \"t\": ");
  w.number(c.t);
  w.raw(c.orthographic ? ", \"orthographic\": true},\n    \"lights\": ["
                       : ", \"orthographic\": false},\n    \"lights\": [");
  for (std::size_t i = 0; i < s.lights.size(); ++i) {
    w.raw(i ? ", {\"position\": " : "{\"position\": ");
    w.vec3(s.lights[i].position);
    w.raw(", \"color\": ");
    w.vec3(s.lights[i].color);
    w.raw(", \"intensity\": ");
    w.number(s.lights[i].intensity);
    w.raw('}');
  }
  w.raw("],\n    \"materials\": [");
  for (std::size_t i = 0; i < material_faces.size(); ++i) {
    const ShadingFace& f = *material_faces[i];
    w.raw(i ? ", {\"color\": " : "{\"color\": ");
    w.vec3(f.color);
    w.raw(", \"reflect\": ");
    w.number(f.reflect);
    w.raw(", \"transmit\": ");
    w.number(f.transmit);
    w.raw(", \"ior\": ");
    w.number(f.ior);
    w.raw('}');
  }
  w.raw("],\n    \"points\": [");
  for (std::size_t i = 0; i < vertex_at.size(); ++i) {
    if (i) w.raw(", ");
    w.vec3(vertex_at[i].first->corners[vertex_at[i].second]);
  }
  w.raw("],\n    \"normals\": [");
  for (std::size_t i = 0; i < vertex_at.size(); ++i) {
    if (i) w.raw(", ");
    w.vec3(vertex_at[i].first->corner_normals[vertex_at[i].second]);
  }
  w.raw("],\n    \"faces\": [");
  for (std::size_t i = 0, corner = 0; i < s.faces.size(); ++i) {
    const ShadingFace& f = s.faces[i];
    w.raw(i ? ",\n      {\"face\": " : "\n      {\"face\": ");
    w.integer(f.face);
    w.raw(", \"normal\": ");
    w.vec3(f.normal);
    w.raw(", \"offset\": ");
    w.number(f.offset);
    w.raw(", \"material\": ");
    w.integer(long(face_material[i]));
    if (smooth(f)) {
      w.raw(", \"corners\": [");
      for (std::size_t k = 0; k < f.corners.size(); ++k, ++corner) {
        if (k) w.raw(", ");
        w.integer(long(corner_vertex[corner]));
      }
      w.raw(']');
    }
    if (!f.pieces.empty()) {
      w.raw(", \"pieces\": [");
      for (std::size_t k = 0; k < f.pieces.size(); ++k) {
        const ShadingFace::Piece& p = f.pieces[k];
        w.raw(k ? ", {\"normal\": " : "{\"normal\": ");
        w.vec3(p.normal);
        w.raw(", \"offset\": ");
        w.number(p.offset);
        w.raw(", \"corners\": [");
        for (std::size_t c = 0; c < 3; ++c) {
          if (c) w.raw(", ");
          w.vec3(p.corners[c]);
        }
        w.raw("]}");
      }
      w.raw(']');
    }
    w.raw('}');
  }
  w.raw(s.faces.empty() ? "]}" : "\n    ]}");
}

void write_region_ref(Writer& w, int id) {
  if (id < 0) w.raw("null");
  else w.integer(id);
}

// ---------------------------------------------------------------------------
// Reading.

const std::set<std::string> kTopFields{"format", "version", "width", "height", "background",
                                       "lights", "regions", "edges", "crease_angle", "shading", "stats"};
const std::set<std::string> kRegionFields{"id", "path", "color", "rings"};
const std::set<std::string> kElementFields{"face", "object", "event", "lit", "truncated", "transmitted"};
const std::set<std::string> kEdgeFields{"a", "b", "left", "right", "kind"};
const std::set<std::string> kShadingFields{"camera", "lights", "materials", "points", "normals", "faces"};
const std::set<std::string> kCameraFields{"eye", "f", "r", "u", "t", "orthographic"};
const std::set<std::string> kLightFields{"position", "color", "intensity"};
const std::set<std::string> kMaterialFields{"color", "reflect", "transmit", "ior"};
const std::set<std::string> kFaceFields{"face", "normal", "offset", "material", "corners", "pieces"};
const std::set<std::string> kPieceFields{"normal", "offset", "corners"};

int int_of(const JsonNode& node) {
  const long v = node.integer();
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    node.fail("integer out of range");
  return static_cast<int>(v);
}

bool bool_of(const JsonNode& node) {
  if (!node.value().is_boolean())
    node.fail(std::string("expected a boolean, got ") +
              (node.value().is_number() ? "a number" : node.value().is_string() ? "a string" : "another type"));
  return node.value().get<bool>();
}

glm::dvec2 point_of(const JsonNode& node) {
  // Fast path without building pointers; the slow path names what is wrong.
  const json& v = node.value();
  if (v.is_array() && v.size() == 2 && v[0].is_number() && v[1].is_number()) {
    const double x = v[0].get<double>(), y = v[1].get<double>();
    if (std::isfinite(x) && std::isfinite(y)) return {x, y};
  }
  if (!v.is_array() || v.size() != 2)
    node.fail("expected [x, y], got " + (v.is_array() ? "an array of " + std::to_string(v.size())
                                                       : std::string("something else")));
  return {node.at(0).number(), node.at(1).number()};
}

PathEvent event_of(const JsonNode& node) {
  const std::string s = node.string();
  if (s == "eye") return PathEvent::eye;
  if (s == "reflect") return PathEvent::reflect;
  if (s == "refract") return PathEvent::refract;
  node.fail("unknown event \"" + s + "\" (expected \"eye\", \"reflect\" or \"refract\")");
}

std::vector<PathElement> path_of(const JsonNode& node, const WarningSink& warn) {
  node.expect_array();
  std::vector<PathElement> path;
  path.reserve(node.size());
  for (std::size_t i = 0; i < node.size(); ++i) {
    const JsonNode e = node.at(i);
    e.expect_object();
    e.warn_unknown(kElementFields, warn);
    PathElement el;
    el.face = int_of(e["face"]);
    el.object = e["object"].string();
    el.event = event_of(e["event"]);
    if (e.has("lit")) {
      const JsonNode lit = e["lit"];
      lit.expect_array();
      std::vector<double> values(lit.size());
      for (std::size_t k = 0; k < lit.size(); ++k) values[k] = lit.at(k).number();
      el.lit = std::move(values);
    }
    if (e.has("truncated")) el.truncated = bool_of(e["truncated"]);
    if (e.has("transmitted")) el.transmitted = path_of(e["transmitted"], warn);
    path.push_back(std::move(el));
  }
  return path;
}

Region region_of(const JsonNode& node, const WarningSink& warn) {
  node.expect_object();
  node.warn_unknown(kRegionFields, warn);
  Region r;
  r.id = int_of(node["id"]);
  r.path = path_of(node["path"], warn);
  r.color = node["color"].vec3();
  const JsonNode rings = node["rings"];
  rings.expect_array();
  r.rings.resize(rings.size());
  for (std::size_t k = 0; k < rings.size(); ++k) {
    const JsonNode ring = rings.at(k);
    ring.expect_array();
    const std::size_t n = ring.size();
    Ring& out = r.rings[k];
    out.resize(n);
    const json& raw = ring.value();
    for (std::size_t i = 0; i < n; ++i) {
      const json& v = raw[i];
      if (v.is_array() && v.size() == 2 && v[0].is_number() && v[1].is_number()) {
        const double x = v[0].get<double>(), y = v[1].get<double>();
        if (std::isfinite(x) && std::isfinite(y)) {
          out[i] = {x, y};
          continue;
        }
      }
      out[i] = point_of(ring.at(i));
    }
  }
  return r;
}

MapEdge edge_of(const JsonNode& node) {
  node.expect_object();
  MapEdge e;
  e.a = point_of(node["a"]);
  e.b = point_of(node["b"]);
  const auto side = [&](const char* key) {
    const JsonNode s = node[key];
    if (s.value().is_null()) return -1;
    const int id = int_of(s);
    if (id < 0) s.fail("expected a region id (a non-negative integer) or null");
    return id;
  };
  e.left = side("left");
  e.right = side("right");
  const JsonNode kind = node["kind"];
  const auto k = edge_kind_from_name(kind.string());
  if (!k) kind.fail("unknown edge kind \"" + kind.string() + "\"");
  e.kind = *k;
  return e;
}

std::vector<glm::dvec3> vec3_list_of(const JsonNode& node) {
  node.expect_array();
  std::vector<glm::dvec3> out;
  out.reserve(node.size());
  for (std::size_t i = 0; i < node.size(); ++i) out.push_back(node.at(i).vec3());
  return out;
}

// An index into a table of `size` entries.
std::size_t index_of(const JsonNode& node, std::size_t size, const char* table) {
  const long i = node.integer();
  if (i < 0 || std::size_t(i) >= size)
    node.fail("expected an index into \"" + std::string(table) + "\" (0 to " + std::to_string(long(size) - 1) + ")");
  return std::size_t(i);
}

MapShading shading_of(const JsonNode& node, const WarningSink& warn) {
  node.expect_object();
  node.warn_unknown(kShadingFields, warn);
  MapShading s;
  const JsonNode camera = node["camera"];
  camera.expect_object();
  camera.warn_unknown(kCameraFields, warn);
  s.camera.eye = camera["eye"].vec3();
  s.camera.f = camera["f"].vec3();
  s.camera.r = camera["r"].vec3();
  s.camera.u = camera["u"].vec3();
  s.camera.t = camera["t"].number();
  s.camera.orthographic = bool_of(camera["orthographic"]);
  const JsonNode lights = node["lights"];
  lights.expect_array();
  for (std::size_t i = 0; i < lights.size(); ++i) {
    const JsonNode l = lights.at(i);
    l.expect_object();
    l.warn_unknown(kLightFields, warn);
    s.lights.push_back({l["position"].vec3(), l["color"].vec3(), l["intensity"].number()});
  }
  const JsonNode materials = node["materials"];
  materials.expect_array();
  std::vector<ShadingFace> material_of;  // the material fields only
  for (std::size_t i = 0; i < materials.size(); ++i) {
    const JsonNode m = materials.at(i);
    m.expect_object();
    m.warn_unknown(kMaterialFields, warn);
    ShadingFace f;
    f.color = m["color"].vec3();
    f.reflect = m["reflect"].number();
    f.transmit = m["transmit"].number();
    f.ior = m["ior"].number();
    material_of.push_back(f);
  }
  const std::vector<glm::dvec3> points = vec3_list_of(node["points"]);
  const std::vector<glm::dvec3> normals = vec3_list_of(node["normals"]);
  if (normals.size() != points.size())
    node["normals"].fail("expected one normal per point (" + std::to_string(points.size()) + ")");
  const JsonNode faces = node["faces"];
  faces.expect_array();
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const JsonNode f = faces.at(i);
    f.expect_object();
    f.warn_unknown(kFaceFields, warn);
    ShadingFace face = material_of[index_of(f["material"], material_of.size(), "materials")];
    face.face = int_of(f["face"]);
    // MapShading::find searches by face index.
    if (!s.faces.empty() && face.face <= s.faces.back().face)
      f["face"].fail("faces must be in increasing order of face index");
    face.normal = f["normal"].vec3();
    face.offset = f["offset"].number();
    if (f.has("corners")) {
      const JsonNode corners = f["corners"];
      corners.expect_array();
      if (corners.size() < 3) corners.fail("expected at least 3 corners");
      for (std::size_t k = 0; k < corners.size(); ++k) {
        const std::size_t v = index_of(corners.at(k), points.size(), "points");
        face.corners.push_back(points[v]);
        face.corner_normals.push_back(normals[v]);
      }
    }
    if (f.has("pieces")) {
      const JsonNode pieces = f["pieces"];
      pieces.expect_array();
      for (std::size_t k = 0; k < pieces.size(); ++k) {
        const JsonNode p = pieces.at(k);
        p.expect_object();
        p.warn_unknown(kPieceFields, warn);
        const std::vector<glm::dvec3> corners = vec3_list_of(p["corners"]);
        if (corners.size() != 3) p["corners"].fail("expected 3 corners (a piece is a triangle)");
        face.pieces.push_back({p["normal"].vec3(), p["offset"].number(), {corners[0], corners[1], corners[2]}});
      }
    }
    s.faces.push_back(std::move(face));
  }
  return s;
}

}  // namespace

void write_map_json(const MapData& map, std::ostream& out) {
  Writer w(out);
  w.raw("{\n  \"format\": \"faisceau-map\", \"version\": 1,\n  \"width\": ");
  w.integer(map.width);
  w.raw(", \"height\": ");
  w.integer(map.height);
  w.raw(",\n  \"background\": ");
  w.vec3(map.background);
  w.raw(",\n  \"lights\": ");
  w.integer(map.lights);
  w.raw(",\n  \"regions\": [");
  for (std::size_t i = 0; i < map.regions.size(); ++i) {
    w.raw(i ? ",\n" : "\n");
    write_region(w, map.regions[i]);
  }
  w.raw(map.regions.empty() ? "]" : "\n  ]");
  if (map.edges) {
    w.raw(",\n  \"edges\": [");
    for (std::size_t i = 0; i < map.edges->size(); ++i) {
      const MapEdge& e = (*map.edges)[i];
      w.raw(i ? ",\n    {\"a\": " : "\n    {\"a\": ");
      w.point(e.a);
      w.raw(", \"b\": ");
      w.point(e.b);
      w.raw(", \"left\": ");
      write_region_ref(w, e.left);
      w.raw(", \"right\": ");
      write_region_ref(w, e.right);
      w.raw(", \"kind\": \"");
      w.raw(edge_kind_name(e.kind));
      w.raw("\"}");
    }
    w.raw(map.edges->empty() ? "]" : "\n  ]");
  }
  if (map.crease_angle) {
    w.raw(",\n  \"crease_angle\": ");
    w.number(*map.crease_angle);
  }
  if (map.shading) write_shading(w, *map.shading);
  w.raw(",\n  \"stats\": {");
  bool first = true;
  for (const auto& [name, value] : map.stats) {
    w.raw(first ? "" : ", ");
    first = false;
    w.string(name);
    w.raw(": ");
    w.number(value);
  }
  for (const auto& [name, value] : map.flags) {
    w.raw(first ? "" : ", ");
    first = false;
    w.string(name);
    w.raw(value ? ": true" : ": false");
  }
  w.raw("}\n}\n");
  w.finish();
}

MapData read_map_json(const std::string& text, const std::string& display, const WarningSink& warn) {
  // Regions are read as they are parsed (the bulk of a map never exists as
  // one DOM); an error in one is reported after the header's, as if read
  // in order. The DOM sorts keys: `stats` keeps the file's order.
  MapData map;
  std::vector<MapEdge> edges;
  std::exception_ptr region_error, edge_error;
  // Each element is read as it completes; a member's first error is kept (its later elements are skipped).
  const auto reader = [&display](const char* member, auto& list, std::exception_ptr& error, auto read) {
    return [&list, &error, read, member, &display](std::size_t i, const json& element) {
      if (i == 0) {  // (again: a repeated member, of which the last one is used)
        list.clear();
        error = nullptr;
      }
      if (error) return;
      try {
        list.push_back(read(JsonNode(element, display, std::string("/") + member + "/" + std::to_string(i))));
      } catch (const InputError&) {
        error = std::current_exception();
      }
    };
  };
  // Their warnings come after the header's, as if read in order.
  std::vector<std::pair<std::string, std::string>> later;
  const WarningSink warn_later = [&](const std::string& where, const std::string& what) {
    if (warn) later.emplace_back(where, what);
  };
  std::vector<std::string> stats_order;
  JsonStreaming streaming;
  streaming.streamed["regions"] =
      reader("regions", map.regions, region_error, [&](const JsonNode& n) { return region_of(n, warn_later); });
  streaming.streamed["edges"] = reader("edges", edges, edge_error, [&](const JsonNode& n) {
    n.expect_object();
    n.warn_unknown(kEdgeFields, warn_later);
    return edge_of(n);
  });
  streaming.ordered_member = "stats";
  streaming.member_order = &stats_order;
  const json doc = parse_json(text, display, warn, streaming);
  const JsonNode root(doc, display);
  root.expect_object();
  // A scene given where a map is expected: say what to do.
  if (!root.has("format") && (root.has("camera") || root.has("objects")))
    throw InputError(display, "this is a scene file, not a map: run `faisceau map` on it first");
  root.warn_unknown(kTopFields, warn);

  const JsonNode format = root["format"];
  if (format.string() != "faisceau-map")
    format.fail("expected \"faisceau-map\", got \"" + format.string() + "\"");
  const JsonNode version = root["version"];
  if (version.integer() != 1)
    version.fail("unsupported version " + std::to_string(version.integer()) + " (this program reads version 1)");

  const JsonNode width = root["width"];
  map.width = int_of(width);
  if (map.width <= 0) width.fail("expected a positive integer");
  const JsonNode height = root["height"];
  map.height = int_of(height);
  if (map.height <= 0) height.fail("expected a positive integer");
  map.background = root["background"].vec3();
  const JsonNode lights = root["lights"];
  map.lights = int_of(lights);
  if (map.lights < 0) lights.fail("expected a non-negative integer");

  root["regions"].expect_array();
  if (region_error) std::rethrow_exception(region_error);
  for (const auto& [where, what] : later) warn(where, what);
  if (root.has("edges")) {
    root["edges"].expect_array();
    if (edge_error) std::rethrow_exception(edge_error);
    map.edges = std::move(edges);
  }

  if (root.has("crease_angle")) {
    const JsonNode angle = root["crease_angle"];
    map.crease_angle = angle.number();
    if (!(*map.crease_angle >= 0 && *map.crease_angle <= 180)) angle.fail("expected degrees from 0 to 180");
  }
  if (root.has("shading")) map.shading = shading_of(root["shading"], warn);

  if (root.has("stats")) {
    const JsonNode stats = root["stats"];
    stats.expect_object();
    std::set<std::string> seen;
    for (const auto& key : stats_order) {
      if (!seen.insert(key).second || !stats.has(key.c_str())) continue;  // a repeated key: its last value
      const JsonNode v = stats[key.c_str()];
      if (v.value().is_boolean()) map.flags.emplace_back(key, v.value().get<bool>());
      else if (v.value().is_number()) map.stats.emplace_back(key, v.number());
      else if (warn) warn(v.where(), "stats value is not a number or a boolean: ignored");
    }
  }
  return map;
}

MapData read_map_file(const std::string& path, const WarningSink& warn) {
  return read_map_json(read_input_file(path, "map file"), path, warn);
}

}  // namespace faisceau
