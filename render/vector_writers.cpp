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
#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <glm/common.hpp>

namespace faisceau {
namespace {

constexpr std::size_t kEdgeKinds = static_cast<std::size_t>(EdgeKind::screen) + 1;

// Map screen coordinates to page pixels.
using Frame = ViewFrame;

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
  std::vector<Item> regions;                 // visible regions, in map order
  std::array<std::string, kEdgeKinds> edges;  // one path of segments per kind
};

Picture make_picture(const MapData& map, const VectorStyle& style, const Syntax& syntax) {
  if (!style.fill.empty() && style.fill.size() != map.regions.size())
    throw std::invalid_argument("vector picture: " + std::to_string(style.fill.size()) +
                                " fill colours for " + std::to_string(map.regions.size()) +
                                " regions");
  if (!(style.edge_width >= 0) || !(style.underlay_width >= 0) ||
      !std::isfinite(style.edge_width) || !std::isfinite(style.underlay_width))
    throw std::invalid_argument("vector picture: stroke widths must be finite and >= 0");
  Picture pic;
  pic.frame = view_frame(map, style.window, style.width, style.height);
  // One pixel more than the strokes reach, for antialiasing.
  const double region_margin = (style.underlay ? style.underlay_width / 2 : 0) + 1;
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
    pic.regions.push_back(std::move(item));
  }
  if (style.edges && map.edges) {
    const double edge_margin = style.edge_width / 2 + 1;
    for (const MapEdge& e : *map.edges) {
      const glm::dvec2 ab[2] = {e.a, e.b};
      if (on_page(ab, 2, pic.frame, edge_margin))
        append_points(pic.edges[static_cast<std::size_t>(e.kind)], ab, 2, false, pic.frame,
                      syntax);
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

}  // namespace

glm::dvec3 edge_kind_color(EdgeKind kind) {
  switch (kind) {
    case EdgeKind::silhouette: return {0, 0, 0};
    case EdgeKind::crease: return {0.3, 0.3, 0.3};
    case EdgeKind::boundary: return {0, 0.25, 1};
    case EdgeKind::intersection: return {0.9, 0, 0};
    case EdgeKind::shadow: return {0.55, 0, 0.75};
    case EdgeKind::reflection: return {0, 0.6, 0.2};
    case EdgeKind::refraction: return {0, 0.7, 0.8};
    case EdgeKind::screen: return {1, 0.55, 0};
  }
  return {0, 0, 0};
}

void write_svg(const MapData& map, const VectorStyle& style, std::ostream& out) {
  const Picture pic = make_picture(map, style, svg_syntax);
  std::string s;
  const std::string w = std::to_string(pic.frame.width), h = std::to_string(pic.frame.height);
  if (style.xml_declaration) s += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  s += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + w +
       "\" height=\"" + h + "\" viewBox=\"0 0 " + w + " " + h + "\">\n";
  auto stroke_group = [&](double width, const char* caps) {
    s += "<g fill=\"none\" stroke-width=\"";
    svg_number(s, width);
    s += std::string("\" stroke-linejoin=\"round\"") + caps + ">\n";
  };
  if (style.underlay) {
    stroke_group(style.underlay_width, "");
    for (const auto& r : pic.regions)
      s += "<path stroke=\"" + svg_color(r.color) + "\" d=\"" + r.path + "\"/>\n";
    s += "</g>\n";
  }
  s += "<g stroke=\"none\" fill-rule=\"nonzero\">\n";
  for (const auto& r : pic.regions) {
    s += "<path fill=\"" + svg_color(r.color);
    if (style.region_indices) s += "\" data-region=\"" + std::to_string(r.index);
    s += "\" d=\"" + r.path + "\"/>\n";
  }
  s += "</g>\n";
  if (style.edges && map.edges) {
    stroke_group(style.edge_width, " stroke-linecap=\"round\"");
    for (std::size_t k = 0; k < kEdgeKinds; ++k)
      if (!pic.edges[k].empty())
        s += "<path stroke=\"" + svg_color(edge_kind_color(static_cast<EdgeKind>(k))) +
             "\" d=\"" + pic.edges[k] + "\"/>\n";
    s += "</g>\n";
  }
  s += "</svg>\n";
  out.write(s.data(), static_cast<std::streamsize>(s.size()));
}

void write_pdf(const MapData& map, const VectorStyle& style, std::ostream& out) {
  const Picture pic = make_picture(map, style, pdf_syntax);
  const std::string w = std::to_string(pic.frame.width), h = std::to_string(pic.frame.height);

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
  auto paint_regions = [&](const char* color_op, const char* paint_op) {
    const glm::dvec3* last = nullptr;
    for (const auto& r : pic.regions) {
      if (!last || *last != r.color) color(r.color, color_op);
      last = &r.color;
      c += r.path;
      c += paint_op;
    }
  };
  if (style.underlay) {
    line_width(style.underlay_width);
    paint_regions("RG\n", "S\n");
  }
  paint_regions("rg\n", "f\n");  // f: nonzero winding
  if (style.edges && map.edges) {
    line_width(style.edge_width);
    for (std::size_t k = 0; k < kEdgeKinds; ++k)
      if (!pic.edges[k].empty()) {
        color(edge_kind_color(static_cast<EdgeKind>(k)), "RG\n");
        c += pic.edges[k];
        c += "S\n";
      }
  }

  // The file: header, four objects, cross-reference table, trailer.
  std::string f = "%PDF-1.4\n%\xE2\xE3\xCF\xD3\n";
  std::array<std::size_t, 4> offsets{};
  auto object = [&](int n, const std::string& body) {
    offsets[n - 1] = f.size();
    f += std::to_string(n) + " 0 obj\n" + body + "\nendobj\n";
  };
  object(1, "<< /Type /Catalog /Pages 2 0 R >>");
  object(2, "<< /Type /Pages /Kids [3 0 R] /Count 1 >>");
  object(3, "<< /Type /Page /Parent 2 0 R /MediaBox [0 0 " + w + " " + h +
                "] /Resources << >> /Contents 4 0 R >>");
  object(4, "<< /Length " + std::to_string(c.size()) + " >>\nstream\n" + c + "\nendstream");
  const std::size_t xref = f.size();
  f += "xref\n0 5\n0000000000 65535 f \n";
  for (std::size_t offset : offsets) {
    char entry[32];
    std::snprintf(entry, sizeof entry, "%010zu 00000 n \n", offset);
    f += entry;
  }
  f += "trailer\n<< /Size 5 /Root 1 0 R >>\nstartxref\n" + std::to_string(xref) + "\n%%EOF\n";
  out.write(f.data(), static_cast<std::streamsize>(f.size()));
}

}  // namespace faisceau
