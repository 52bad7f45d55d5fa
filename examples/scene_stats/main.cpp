#include <cstdio>
#include "gmap/scene.h"
#include "gmap/scene_map.h"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  faisceau::SceneMap map(faisceau::load_scene(argv[1], nullptr));
  const faisceau::SceneMapStats st = map.stats();
  std::printf("%zu faces, %zu darts, %zu boundary edges, valid: %s\n", map.scene().faces.size(),
              st.darts, st.boundary_edges, map.is_valid() ? "true" : "false");
}
