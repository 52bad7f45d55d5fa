#include "fuzz/fuzz_targets.h"

#include <string_view>

#include "gmap/diagnostics.h"
#include "gmap/map_file.h"
#include "gmap/mesh_io.h"
#include "gmap/scene.h"

namespace faisceau::fuzz {

const std::vector<std::string>& targets() {
  static const std::vector<std::string> all = {"scene", "obj", "off", "ply", "stl", "map"};
  return all;
}

bool feed(const std::string& target, const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    if (target == "scene") {
      // Mesh paths resolve in a folder that does not exist: only the JSON is fuzzed.
      load_scene_text(std::string(bytes), "fuzz.json", "/nonexistent-fuzz-folder", nullptr);
    } else if (target == "map") {
      read_map_json(std::string(bytes), "fuzz.json", nullptr);
    } else {
      parse_mesh(bytes, target, "fuzz." + target);
    }
    return true;
  } catch (const InputError&) {
    return false;
  }
}

}  // namespace faisceau::fuzz
