#include "hard/hard_scene.h"

#include <cstdio>
#include <iterator>
#include <sstream>

namespace faisceau::hard {

std::size_t HardScene::polygon_count() const {
  std::size_t n = 0;
  for (const HardObject& o : objects) n += o.polygons.size();
  return n;
}

std::string json_number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

namespace {

std::string vec(const Vec3& v) {
  return "[" + json_number(v.x) + ", " + json_number(v.y) + ", " + json_number(v.z) + "]";
}

}  // namespace

std::string scene_json(const HardScene& h) {
  std::ostringstream s;
  s << R"({"camera": {"eye": )" << vec(h.eye) << R"(, "look_at": )" << vec(h.look_at) << R"(, "up": )"
    << vec(h.up) << R"(, "width": )" << h.width << R"(, "height": )" << h.height << R"(, "near": )"
    << json_number(h.near);
  if (h.ortho)
    s << R"(, "projection": "orthographic", "view_height": )" << json_number(h.view_height);
  else
    s << R"(, "fov_y_deg": )" << json_number(h.fov);
  // One material per object, colours from a fixed palette, so that a
  // rendered map shows which object is where.
  static const char* const kPalette[] = {"0.8, 0.8, 0.8", "0.9, 0.3, 0.2", "0.2, 0.6, 0.9", "0.3, 0.8, 0.3",
                                         "0.9, 0.8, 0.2", "0.7, 0.3, 0.8", "0.2, 0.8, 0.8", "0.9, 0.5, 0.7"};
  if (!h.lights.empty()) {
    s << R"(}, "lights": [)";
    for (std::size_t i = 0; i < h.lights.size(); ++i) s << (i ? ", " : "") << R"({"position": )" << vec(h.lights[i]) << "}";
    s << "]";
  } else {
    s << "}";
  }
  s << R"(, "materials": {)";
  for (std::size_t i = 0; i < h.objects.size(); ++i)
    s << (i ? ", " : "") << R"("m)" << i << R"(": {"color": [)" << kPalette[i % std::size(kPalette)] << "]}";
  s << R"(}, "objects": [)";
  for (std::size_t i = 0; i < h.objects.size(); ++i) {
    const HardObject& o = h.objects[i];
    s << (i ? ",\n  " : "\n  ") << R"({"name": ")" << o.name << R"(", "material": "m)" << i << R"(", )"
      << (o.culled ? R"("backfaces": "culled", )" : "") << R"("polygons": [)";
    for (std::size_t p = 0; p < o.polygons.size(); ++p) {
      s << (p ? ", " : "") << "[";
      for (std::size_t k = 0; k < o.polygons[p].size(); ++k) s << (k ? ", " : "") << vec(o.polygons[p][k]);
      s << "]";
    }
    s << "]}";
  }
  s << "]}\n";
  return s.str();
}

}  // namespace faisceau::hard
