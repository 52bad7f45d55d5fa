// SVG and PDF writers (render/vector_picture.h). Both go through one path
// builder (Picture below); they differ only in number formatting, operator
// syntax and the file around the paths.
//
// Fill rule: nonzero. The contract's rings are oriented (outer ring positive
// shoelace area, holes negative, holes inside the outer ring with disjoint
// interiors), so the winding number of a point is the signed sum of the rings
// around it: 1 inside the region, 0 in a hole (+1 - 1) and outside. That is
// exactly the region whatever touches what (a hole touching the outer ring
// or another hole at a point is a measure-zero set for both rules). Even-odd
// would give the same picture for valid rings; nonzero is the rule that
// follows from the contract's orientation, and it is SVG's default and
// PDF's plain `f`.
//
// Seams: viewers (librsvg/Cairo, poppler/Splash, Chromium/Skia) antialias
// each path on its own and composite it over what is below (conflation), so
// a pixel split between two regions A and B with coverages a and 1 - a keeps
// (1 - a) * a of the page background: a visible seam along every shared
// edge, worst where many thin regions meet (0.25 of the background on a
// straight edge through the pixel centre). The writers therefore paint an
// underlay first: every region's rings stroked in the region's own colour,
// `underlay_width` output pixels wide, round joins, and only then all the
// fills, exactly on top. Wherever a pixel is covered by regions, the
// underlays of the regions around it cover it too, so partial fill coverage
// blends with neighbouring colours instead of the background; fully covered
// pixels show only the fills, so the geometry of the picture is unchanged
// (the underlay spills at most width/2 past a region, under its
// neighbours' fills). Default width 1.5 px: on a fan of 50 slivers the
// lightest seam left in rsvg-convert was 4/255 at 1 px, 1/255 at 1.5 px,
// 0 at 2 px (pdftoppm: 1/255 at 1 px); without an underlay, 89/255.
// Chosen over other fixes because it needs nothing from the viewer:
// expanding each polygon (changes the geometry, overlaps at slivers), a
// background rectangle of some average colour (wrong near colour
// contrasts), or disabling antialiasing (shape-rendering="crispEdges", no
// PDF equivalent, and jagged). The underlay can be turned off
// (VectorStyle::underlay) to see the seams.
//
// Structure: regions grouped by object (the object of their path's first
// face; the background's regions in a group of their own), so that an
// illustrator can select, hide or restyle one object: an SVG <g> per object
// and a PDF optional content group (layer) per object. The underlay is kept
// under every fill (an object's underlay drawn after another object's
// fills would cover 0.75 px of them), in one group per object too: hiding
// an object means hiding its group and its underlay's (SVG), or its one
// layer, which holds both (PDF).
//
// Edges: each kind's edges chained into polylines (edge_chains), one path
// per chain, so that a dash pattern runs on along a chain instead of
// restarting at every map edge, and joins are round joins, not two caps.
//
// Coordinates: the window transform is applied here in double precision;
// SVG numbers are the shortest strings that round-trip those doubles; PDF
// numbers are in 1/1000 px (`0.001 0 0 -0.001 0 H cm`, which also flips y)
// with at most 5 fractional digits, so they are off by at most 5e-9 px. A
// scale of 1/1000 rather than 1/1024 keeps the `cm` operand itself within
// 5 fractional digits.
#include "render/vector_picture.h"
#include "render/view_frame.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <glm/common.hpp>

namespace faisceau {
namespace {

// Map screen coordinates to page pixels.
using Frame = ViewFrame;

// Bottom to top: silhouettes last, over everything.
constexpr std::array<EdgeKind, kEdgeKindCount> kPaintOrder{
    EdgeKind::screen, EdgeKind::refraction,   EdgeKind::reflection, EdgeKind::shadow,
    EdgeKind::crease, EdgeKind::intersection, EdgeKind::boundary,   EdgeKind::silhouette};

void svg_number(std::string& out, double v) {
  if (!std::isfinite(v)) throw std::invalid_argument("vector picture: non-finite coordinate");
  if (v == 0) v = 0;  // no "-0"
  char buf[32];
  out.append(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

// At most 5 fractional digits, trailing zeros dropped; PDF has no exponents.
void pdf_number(std::string& out, double v) {
  if (!std::isfinite(v)) throw std::invalid_argument("vector picture: non-finite coordinate");
  char buf[400];  // fixed notation of up to 1.8e308
  char* end = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 5).ptr;
  while (end[-1] == '0') --end;
  if (end[-1] == '.') --end;
  const std::string_view s(buf, end - buf);
  out += s == "-0" ? std::string_view("0") : s;
}

struct Syntax {
  void (*number)(std::string&, double);
  double unit;                           // content units per page pixel
  std::array<const char*, 2> move, line;  // operator text before / after x y
  const char* close;
};
const Syntax svg_syntax{svg_number, 1.0, {"M", ""}, {"L", ""}, "Z"};
const Syntax pdf_syntax{pdf_number, 1000.0, {"", " m\n"}, {"", " l\n"}, "h\n"};

// The one path-emission routine: a polyline through `n` points, closed or not.
void append_points(std::string& out, const glm::dvec2* p, std::size_t n, bool closed,
                   const Frame& frame, const Syntax& syntax) {
  for (std::size_t i = 0; i < n; ++i) {
    const auto& op = i == 0 ? syntax.move : syntax.line;
    const glm::dvec2 q = frame.to_output(p[i]) * syntax.unit;
    out += op[0];
    syntax.number(out, q.x);
    out += ' ';
    syntax.number(out, q.y);
    out += op[1];
  }
  if (closed && n > 0) out += syntax.close;
}

// Does the page, grown by `margin` pixels, meet the bounding box of these
// points once transformed? (The transform is increasing on each axis.)
bool on_page(const glm::dvec2* p, std::size_t n, const Frame& frame, double margin) {
  if (n == 0) return false;
  glm::dvec2 lo = p[0], hi = p[0];
  for (std::size_t i = 1; i < n; ++i) lo = glm::min(lo, p[i]), hi = glm::max(hi, p[i]);
  lo = frame.to_output(lo), hi = frame.to_output(hi);
  return hi.x >= -margin && hi.y >= -margin && lo.x <= frame.width + margin &&
         lo.y <= frame.height + margin;
}

// What both writers draw, paths already in the output syntax.
struct Picture {
  Frame frame;
  struct Item {
    std::size_t index;  // in MapData::regions
    glm::dvec3 color;
    std::string path;
  };
  // The regions of one object (`name`), or of the background.
  struct Group {
    std::string name;
    bool background = false;
    std::vector<Item> items;  // visible regions, in map order
  };
  std::vector<Group> groups;  // in the order of their first visible region
  std::array<std::vector<std::string>, kEdgeKindCount> chains;  // one path per chain, by kind
};

Picture make_picture(const MapData& map, const VectorStyle& style, const Syntax& syntax) {
  if (!style.fill.empty() && style.fill.size() != map.regions.size())
    throw std::invalid_argument("vector picture: " + std::to_string(style.fill.size()) +
                                " fill colours for " + std::to_string(map.regions.size()) +
                                " regions");
  bool widths_ok = style.underlay_width >= 0 && std::isfinite(style.underlay_width);
  for (const EdgeStroke& e : style.edge_strokes)
    widths_ok = widths_ok && e.width >= 0 && std::isfinite(e.width) && e.dash >= 0 && std::isfinite(e.dash) &&
                e.gap >= 0 && std::isfinite(e.gap);
  if (!widths_ok) throw std::invalid_argument("vector picture: stroke widths and dashes must be finite and >= 0");
  Picture pic;
  pic.frame = view_frame(map, style.window, style.width, style.height);
  // One pixel more than the strokes reach, for antialiasing.
  const double region_margin = (style.underlay ? style.underlay_width / 2 : 0) + 1;
  std::unordered_map<std::string, std::size_t> object_group;
  std::size_t background_group = SIZE_MAX;
  for (std::size_t i = 0; i < map.regions.size(); ++i) {
    const Region& r = map.regions[i];
    if (r.rings.empty() ||
        !on_page(r.rings[0].data(), r.rings[0].size(), pic.frame, region_margin))
      continue;
    Picture::Item item;
    item.index = i;
    const glm::dvec3 c = style.fill.empty() ? r.color : style.fill[i];
    item.color = {encoded(c.r, style.encoding), encoded(c.g, style.encoding), encoded(c.b, style.encoding)};
    for (const Ring& ring : r.rings)
      append_points(item.path, ring.data(), ring.size(), true, pic.frame, syntax);
    std::size_t& g = r.path.empty() ? background_group
                                    : object_group.try_emplace(r.path[0].object, SIZE_MAX).first->second;
    if (g == SIZE_MAX) {
      g = pic.groups.size();
      pic.groups.push_back({r.path.empty() ? "background" : r.path[0].object, r.path.empty(), {}});
    }
    pic.groups[g].items.push_back(std::move(item));
  }
  if (map.edges) {
    for (std::size_t k = 0; k < kEdgeKindCount; ++k) {
      if (!style.edge_kinds[k]) continue;
      const double edge_margin = style.edge_strokes[k].width / 2 + 1;
      std::vector<std::array<glm::dvec2, 2>> segments;
      for (const MapEdge& e : *map.edges) {
        const std::array<glm::dvec2, 2> ab{e.a, e.b};
        if (std::size_t(e.kind) == k && on_page(ab.data(), 2, pic.frame, edge_margin)) segments.push_back(ab);
      }
      for (const EdgeChain& chain : edge_chains(segments)) {
        pic.chains[k].emplace_back();
        append_points(pic.chains[k].back(), chain.points.data(), chain.points.size(), chain.closed, pic.frame,
                      syntax);
      }
    }
  }
  return pic;
}

std::string svg_color(glm::dvec3 c) {
  std::string s = "rgb(";
  for (int k = 0; k < 3; ++k)
    s += std::to_string(std::lround(c[k] * 255)) + (k < 2 ? "," : ")");
  return s;
}

// Text for an XML attribute value or character data: markup characters as
// entities; characters XML 1.0 cannot hold (other controls) as U+FFFD.
std::string xml_escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\t': out += "&#9;"; break;
      case '\n': out += "&#10;"; break;
      case '\r': out += "&#13;"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) out += "\xEF\xBF\xBD";
        else out += c;
    }
  }
  return out;
}

// Ids made from names: valid XML names that are also plain CSS and HTML ids
// (ASCII letters, digits, '-', '_'; any other byte as _HH, a leading digit
// or '-' after a '_'), made unique with -2, -3, ... in order of asking.
class IdMaker {
 public:
  explicit IdMaker(const std::set<std::string>& reserved) : taken_(reserved) {}
  std::string operator()(const std::string& name) {
    static const char* digits = "0123456789ABCDEF";
    std::string id;
    for (const char c : name) {
      const auto u = static_cast<unsigned char>(c);
      const bool digit = c >= '0' && c <= '9';
      if (digit || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '-' || c == '_') id += c;
      else id += {'_', digits[u >> 4], digits[u & 15]};
    }
    if (id.empty() || (id[0] >= '0' && id[0] <= '9') || id[0] == '-') id.insert(0, "_");
    std::string unique = id;
    for (int n = 2; !taken_.insert(unique).second; ++n) unique = id + "-" + std::to_string(n);
    return unique;
  }

 private:
  std::set<std::string> taken_;
};

// One edge kind's stroke as CSS declarations or as SVG presentation attributes.
std::string svg_stroke(const EdgeStroke& e, bool css) {
  std::string width, dash;
  svg_number(width, e.width);
  if (e.dash > 0) {
    svg_number(dash, e.dash);
    dash += ' ';
    svg_number(dash, e.gap);
  }
  const auto item = [css](const char* name, const std::string& value) {
    return css ? std::string(name) + ":" + value + ";" : " " + std::string(name) + "=\"" + value + "\"";
  };
  std::string s = item("stroke", svg_color(e.color)) + item("stroke-width", width);
  if (!dash.empty()) s += item("stroke-dasharray", dash);
  return s;
}

// UTF-8 as a PDF text string (UTF-16BE with its byte order mark, in hex);
// a malformed sequence as U+FFFD.
std::string pdf_text(const std::string& utf8) {
  std::string out = "<FEFF";
  const auto unit = [&out](unsigned u) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "%04X", u);
    out += buf;
  };
  for (std::size_t i = 0; i < utf8.size();) {
    const auto b = static_cast<unsigned char>(utf8[i]);
    const int n = b < 0x80 ? 1 : (b >> 5) == 6 ? 2 : (b >> 4) == 14 ? 3 : (b >> 3) == 30 ? 4 : 0;
    unsigned cp = n == 1 ? b : n == 2 ? b & 0x1F : n == 3 ? b & 0x0F : b & 0x07;
    bool ok = n > 0 && i + std::size_t(n) <= utf8.size();
    for (int k = 1; ok && k < n; ++k) {
      const auto c = static_cast<unsigned char>(utf8[i + std::size_t(k)]);
      ok = (c >> 6) == 2;
      cp = cp << 6 | (c & 0x3F);
    }
    if (!ok || cp > 0x10FFFF || (cp >= 0xD800 && cp < 0xE000)) {
      unit(0xFFFD);
      ++i;
      continue;
    }
    i += std::size_t(n);
    if (cp >= 0x10000) {
      unit(0xD800 + ((cp - 0x10000) >> 10));
      unit(0xDC00 + ((cp - 0x10000) & 0x3FF));
    } else {
      unit(cp);
    }
  }
  return out + ">";
}

void append_compact(std::string& out, const std::vector<PathElement>& path) {
  for (std::size_t i = 0; i < path.size(); ++i) {
    const PathElement& e = path[i];
    if (i) out += ' ';
    out += e.event == PathEvent::eye ? 'e' : e.event == PathEvent::reflect ? 'r' : 't';
    out += std::to_string(e.face);
    if (e.lit && !e.lit->empty()) {
      out += ':';
      for (std::size_t k = 0; k < e.lit->size(); ++k) {
        if (k) out += ',';
        svg_number(out, (*e.lit)[k]);
      }
    }
    if (e.truncated) out += '!';
    if (!e.transmitted.empty()) {
      out += '(';
      append_compact(out, e.transmitted);
      out += ')';
    }
  }
}

}  // namespace

EdgeKindSet default_edge_kinds() {
  EdgeKindSet kinds{};
  for (const EdgeKind k : {EdgeKind::silhouette, EdgeKind::boundary, EdgeKind::crease}) kinds[std::size_t(k)] = true;
  return kinds;
}

EdgeStroke default_edge_stroke(EdgeKind kind) {
  switch (kind) {
    case EdgeKind::silhouette: return {{0, 0, 0}, 1.5};
    case EdgeKind::crease: return {{0.3, 0.3, 0.3}, 0.75};
    case EdgeKind::boundary: return {{0, 0.25, 1}, 1.25};
    case EdgeKind::intersection: return {{0.9, 0, 0}, 1};
    case EdgeKind::shadow: return {{0.55, 0, 0.75}, 0.75, 3, 2};
    case EdgeKind::reflection: return {{0, 0.6, 0.2}, 0.75};
    case EdgeKind::refraction: return {{0, 0.7, 0.8}, 0.75};
    case EdgeKind::screen: return {{1, 0.55, 0}, 1};
  }
  return {};
}

std::array<EdgeStroke, kEdgeKindCount> default_edge_strokes() {
  std::array<EdgeStroke, kEdgeKindCount> strokes;
  for (std::size_t k = 0; k < kEdgeKindCount; ++k) strokes[k] = default_edge_stroke(EdgeKind(k));
  return strokes;
}

std::vector<EdgeChain> edge_chains(const std::vector<std::array<glm::dvec2, 2>>& segments) {
  // Points by their exact doubles (+0.0 for -0.0, which compares equal).
  struct Key {
    double x, y;
    bool operator==(const Key& o) const { return x == o.x && y == o.y; }
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t a, b;
      std::memcpy(&a, &k.x, 8);
      std::memcpy(&b, &k.y, 8);
      return std::hash<std::uint64_t>()(a * 0x9E3779B97F4A7C15ull ^ b);
    }
  };
  std::unordered_map<Key, std::uint32_t, KeyHash> ids;
  std::vector<glm::dvec2> points;
  const auto id_of = [&](const glm::dvec2& p) {
    const Key key{p.x + 0.0, p.y + 0.0};
    const auto [it, added] = ids.try_emplace(key, std::uint32_t(points.size()));
    if (added) points.push_back({key.x, key.y});
    return it->second;
  };
  std::vector<std::array<std::uint32_t, 2>> ends;  // per kept segment: its end points' ids
  for (const auto& s : segments)
    if (s[0] != s[1]) ends.push_back({id_of(s[0]), id_of(s[1])});
  // The segments at each point (compressed rows).
  std::vector<std::uint32_t> start(points.size() + 1, 0), at(2 * ends.size());
  for (const auto& e : ends) ++start[e[0] + 1], ++start[e[1] + 1];
  for (std::size_t v = 0; v < points.size(); ++v) start[v + 1] += start[v];
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::uint32_t i = 0; i < ends.size(); ++i) at[fill[ends[i][0]]++] = i, at[fill[ends[i][1]]++] = i;
  }
  const auto degree = [&](std::uint32_t v) { return start[v + 1] - start[v]; };
  // Through a point of degree 2: the other segment there.
  const auto other_at = [&](std::uint32_t v, std::uint32_t segment) {
    return at[start[v]] == segment ? at[start[v] + 1] : at[start[v]];
  };
  const auto far_end = [&](std::uint32_t segment, std::uint32_t v) {
    return ends[segment][0] == v ? ends[segment][1] : ends[segment][0];
  };
  std::vector<char> used(ends.size(), 0);
  std::vector<EdgeChain> chains;
  for (std::uint32_t first = 0; first < ends.size(); ++first) {
    if (used[first]) continue;
    // Back from `first` to where its chain starts, or round a loop.
    std::uint32_t segment = first, v = ends[first][0];
    bool closed = false;
    while (degree(v) == 2) {
      const std::uint32_t previous = other_at(v, segment);
      if (previous == first) {
        closed = true;
        break;
      }
      segment = previous;
      v = far_end(segment, v);
    }
    if (closed) segment = first, v = ends[first][0];
    // Forward from v along `segment`.
    EdgeChain chain;
    chain.closed = closed;
    chain.points.push_back(points[v]);
    for (;;) {
      used[segment] = 1;
      v = far_end(segment, v);
      if (closed && v == ends[first][0]) break;  // round the loop: its first point is not repeated
      chain.points.push_back(points[v]);
      if (degree(v) != 2) break;
      segment = other_at(v, segment);
    }
    chains.push_back(std::move(chain));
  }
  return chains;
}

std::string compact_path(const std::vector<PathElement>& path) {
  std::string out;
  append_compact(out, path);
  return out;
}

void write_svg(const MapData& map, const VectorStyle& style, std::ostream& out) {
  const Picture pic = make_picture(map, style, svg_syntax);
  std::string s;
  const std::string w = std::to_string(pic.frame.width), h = std::to_string(pic.frame.height);
  if (style.xml_declaration) s += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  s += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + w +
       "\" height=\"" + h + "\" viewBox=\"0 0 " + w + " " + h + "\">\n";
  bool any_edges = false;
  for (const auto& kind_chains : pic.chains) any_edges = any_edges || !kind_chains.empty();
  if (any_edges) {
    s += "<style>\n";
    for (const EdgeKind kind : kPaintOrder)
      if (!pic.chains[std::size_t(kind)].empty())
        s += std::string(".edges.") + edge_kind_name(kind) + "{" +
             svg_stroke(style.edge_strokes[std::size_t(kind)], true) + "}\n";
    s += "</style>\n";
  }
  IdMaker make_id(style.reserved_ids);
  std::vector<std::string> ids;
  for (const auto& g : pic.groups) ids.push_back(make_id(g.name));
  if (style.underlay) {
    std::string width;
    svg_number(width, style.underlay_width);
    for (std::size_t g = 0; g < pic.groups.size(); ++g) {
      s += "<g id=\"" + make_id(ids[g] + "-underlay") + "\" class=\"underlay\" fill=\"none\" stroke-width=\"" +
           width + "\" stroke-linejoin=\"round\">\n";
      for (const auto& r : pic.groups[g].items) s += "<path stroke=\"" + svg_color(r.color) + "\" d=\"" + r.path + "\"/>\n";
      s += "</g>\n";
    }
  }
  for (std::size_t g = 0; g < pic.groups.size(); ++g) {
    const Picture::Group& group = pic.groups[g];
    s += "<g id=\"" + ids[g] + "\" class=\"" + (group.background ? "background" : "object") +
         "\" stroke=\"none\" fill-rule=\"nonzero\">\n";
    const std::string object = group.background ? "" : xml_escaped(group.name);
    for (const auto& r : group.items) {
      const Region& region = map.regions[r.index];
      s += "<path fill=\"" + svg_color(r.color);
      if (style.region_indices) s += "\" data-region=\"" + std::to_string(r.index);
      if (!group.background) {
        s += "\" data-face=\"" + std::to_string(region.path[0].face) + "\" data-object=\"" + object;
        if (style.data_path) {
          s += "\" data-path=\"";
          append_compact(s, region.path);
        }
      }
      s += "\" d=\"" + r.path + "\"/>\n";
    }
    s += "</g>\n";
  }
  for (const EdgeKind kind : kPaintOrder) {
    const auto& chains = pic.chains[std::size_t(kind)];
    if (chains.empty()) continue;
    s += std::string("<g class=\"edges ") + edge_kind_name(kind) + "\" fill=\"none\"" +
         svg_stroke(style.edge_strokes[std::size_t(kind)], false) +
         " stroke-linejoin=\"round\" stroke-linecap=\"round\">\n";
    for (const std::string& d : chains) s += "<path d=\"" + d + "\"/>\n";
    s += "</g>\n";
  }
  s += "</svg>\n";
  out.write(s.data(), static_cast<std::streamsize>(s.size()));
}

void write_pdf(const MapData& map, const VectorStyle& style, std::ostream& out) {
  const Picture pic = make_picture(map, style, pdf_syntax);
  const std::string w = std::to_string(pic.frame.width), h = std::to_string(pic.frame.height);

  // Layers: one per object, then one per edge kind drawn, as objects 5, 6, ...
  std::vector<std::string> layer_names;
  for (const auto& g : pic.groups) layer_names.push_back(g.name);
  std::array<std::size_t, kEdgeKindCount> kind_layer{};
  for (const EdgeKind kind : kPaintOrder)
    if (!pic.chains[std::size_t(kind)].empty()) {
      kind_layer[std::size_t(kind)] = layer_names.size();
      layer_names.push_back(std::string(edge_kind_name(kind)) + " edges");
    }
  const auto ref = [](std::size_t layer) { return std::to_string(layer + 5) + " 0 R"; };

  // Content stream: 1 unit = 1/1000 px, y down, round caps and joins.
  std::string c = "0.001 0 0 -0.001 0 " + h + " cm\n1 J\n1 j\n";
  auto color = [&](glm::dvec3 v, const char* op) {
    for (int k = 0; k < 3; ++k) pdf_number(c, v[k]), c += ' ';
    c += op;
  };
  auto line_width = [&](double px) {
    pdf_number(c, px * pdf_syntax.unit);
    c += " w\n";
  };
  auto begin_layer = [&](std::size_t layer) { c += "/OC /L" + std::to_string(layer) + " BDC\n"; };
  // Each layer sets its own colours: nothing depends on a hidden layer's state.
  auto paint_regions = [&](const char* color_op, const char* paint_op) {
    for (std::size_t g = 0; g < pic.groups.size(); ++g) {
      begin_layer(g);
      const glm::dvec3* last = nullptr;
      for (const auto& r : pic.groups[g].items) {
        if (!last || *last != r.color) color(r.color, color_op);
        last = &r.color;
        c += r.path;
        c += paint_op;
      }
      c += "EMC\n";
    }
  };
  if (style.underlay) {
    line_width(style.underlay_width);
    paint_regions("RG\n", "S\n");
  }
  paint_regions("rg\n", "f\n");  // f: nonzero winding
  for (const EdgeKind kind : kPaintOrder) {
    const auto& chains = pic.chains[std::size_t(kind)];
    if (chains.empty()) continue;
    const EdgeStroke& stroke = style.edge_strokes[std::size_t(kind)];
    begin_layer(kind_layer[std::size_t(kind)]);
    line_width(stroke.width);
    color(stroke.color, "RG\n");
    c += "[ ";
    if (stroke.dash > 0) {
      pdf_number(c, stroke.dash * pdf_syntax.unit);
      c += ' ';
      pdf_number(c, stroke.gap * pdf_syntax.unit);
      c += ' ';
    }
    c += "] 0 d\n";
    for (const std::string& chain : chains) c += chain + "S\n";
    c += "EMC\n";
  }

  // The file: header, catalog, page tree, page, content, layers; cross-reference table, trailer.
  std::string f = "%PDF-1.5\n%\xE2\xE3\xCF\xD3\n";
  std::vector<std::size_t> offsets(4 + layer_names.size());
  auto object = [&](std::size_t n, const std::string& body) {
    offsets[n - 1] = f.size();
    f += std::to_string(n) + " 0 obj\n" + body + "\nendobj\n";
  };
  std::string all, objects, edges, properties;
  for (std::size_t l = 0; l < layer_names.size(); ++l) {
    all += (l ? " " : "") + ref(l);
    (l < pic.groups.size() ? objects : edges) += " " + ref(l);
    properties += "/L" + std::to_string(l) + " " + ref(l) + " ";
  }
  std::string order;
  if (!objects.empty()) order += "[(Objects)" + objects + "]";
  if (!edges.empty()) order += std::string(order.empty() ? "" : " ") + "[(Edges)" + edges + "]";
  object(1, "<< /Type /Catalog /Pages 2 0 R /PageMode /UseOC\n   /OCProperties << /OCGs [" + all +
                "]\n   /D << /BaseState /ON /Order [" + order + "] >> >> >>");
  object(2, "<< /Type /Pages /Kids [3 0 R] /Count 1 >>");
  object(3, "<< /Type /Page /Parent 2 0 R /MediaBox [0 0 " + w + " " + h + "] /Resources << /Properties << " +
                properties + ">> >> /Contents 4 0 R >>");
  object(4, "<< /Length " + std::to_string(c.size()) + " >>\nstream\n" + c + "\nendstream");
  for (std::size_t l = 0; l < layer_names.size(); ++l)
    object(l + 5, "<< /Type /OCG /Name " + pdf_text(layer_names[l]) + " >>");
  const std::size_t xref = f.size();
  f += "xref\n0 " + std::to_string(offsets.size() + 1) + "\n0000000000 65535 f \n";
  for (std::size_t offset : offsets) {
    char entry[32];
    std::snprintf(entry, sizeof entry, "%010zu 00000 n \n", offset);
    f += entry;
  }
  f += "trailer\n<< /Size " + std::to_string(offsets.size() + 1) + " /Root 1 0 R >>\nstartxref\n" +
       std::to_string(xref) + "\n%%EOF\n";
  out.write(f.data(), static_cast<std::streamsize>(f.size()));
}

}  // namespace faisceau
