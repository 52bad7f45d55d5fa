// Readers and writers for the mesh formats of docs/scene-format.md:
// OBJ (v and f only), OFF, PLY and STL (ASCII or binary).
//
// Every reader reports bad input as an InputError naming the file and the
// line (text formats) or the byte offset (binary formats), and validates
// every face index. Vertices are returned as read: no welding (STL gives
// three fresh vertices per triangle), no transform.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

namespace faisceau {

// A polygon soup: face f has corners[face_offsets[f] .. face_offsets[f+1]).
struct MeshData {
  std::vector<glm::dvec3> vertices;
  std::vector<std::uint32_t> face_offsets{0};
  std::vector<std::uint32_t> corners;

  std::size_t face_count() const { return face_offsets.size() - 1; }
  std::size_t face_size(std::size_t f) const {
    return face_offsets[f + 1] - face_offsets[f];
  }
  void add_face(const std::vector<std::uint32_t>& face);
};

enum class MeshFormat { obj, off, ply_ascii, ply_binary, stl_ascii, stl_binary };

// Reads the mesh at `path`, format chosen by extension (.obj .off .ply .stl,
// case-insensitive). `display` is how errors name the file (defaults to path).
MeshData read_mesh(const std::string& path, const std::string& display = "");
// The same from the file's bytes: `format` is "obj", "off", "ply" or "stl".
MeshData parse_mesh(std::string_view data, const std::string& format, const std::string& display);

// The bytes of `mesh` in `format`; STL needs triangles (std::invalid_argument
// otherwise, and on a corner out of range). Used by the generators.
std::string mesh_bytes(const MeshData& mesh, MeshFormat format);
// Writes them to `path` (write_file_atomically). Used by round trips.
void write_mesh(const std::string& path, const MeshData& mesh, MeshFormat format);

}  // namespace faisceau
