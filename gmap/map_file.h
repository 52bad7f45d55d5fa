// Map files (docs/map-format.md): writing numbers in the shortest form
// that reads back as the same double (at most 17 significant digits), and
// strict reading for `check`, `zoom` and `inspect` (errors name the JSON
// pointer; exit code 2). Beyond the contract, a map may carry the
// `shading` member (MapData::shading: camera, lights, faces) that lit
// shading needs, so that `zoom` needs no scene.
#pragma once

#include <ostream>
#include <string>

#include "gmap/diagnostics.h"
#include "gmap/map_data.h"

namespace faisceau {

// The same MapData always gives the same bytes (stats values aside).
void write_map_json(const MapData& map, std::ostream& out);

// Reads a map file. Throws InputError when it is not JSON, or a required
// field is missing or of the wrong type. Geometry is not validated here
// (that is `check`'s job: see map_check.h).
MapData read_map_json(const std::string& text, const std::string& display,
                      const WarningSink& warn);
MapData read_map_file(const std::string& path, const WarningSink& warn);

}  // namespace faisceau
