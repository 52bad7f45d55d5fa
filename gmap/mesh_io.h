// Readers and writers for the mesh formats of docs/scene-format.md:
// OBJ (v and f; mtllib and usemtl noted for obj_materials), OFF, PLY and
// STL (ASCII or binary), and OBJ's MTL material libraries (Kd only).
//
// Every reader reports bad input as an InputError naming the file and the
// line (text formats) or the byte offset (binary formats), and validates
// every face index. Vertices are returned as read: no welding (STL gives
// three fresh vertices per triangle), no transform.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

namespace faisceau {

// A statement's argument and the line it is on: an OBJ's `mtllib` file or
// `usemtl` name, an MTL's `newmtl`.
struct NamedLine {
  std::string name;
  int line = 0;
};

// An OBJ's material statements, which only an object with
// "obj_materials": true uses (docs/scene-format.md).
struct ObjMaterialRefs {
  std::vector<NamedLine> libraries;  // `mtllib` files as written, in file order
  std::vector<NamedLine> materials;  // distinct `usemtl` names, at their first use
  std::vector<int> face_material;    // per face: into `materials`, -1 before any usemtl (empty: none)
};

// A polygon soup: face f has corners[face_offsets[f] .. face_offsets[f+1]).
struct MeshData {
  std::vector<glm::dvec3> vertices;
  std::vector<std::uint32_t> face_offsets{0};
  std::vector<std::uint32_t> corners;
  ObjMaterialRefs obj_materials;  // OBJ only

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

// A material of an MTL library: its `newmtl` name and line, and its
// diffuse colour `Kd` if it has one.
struct MtlMaterial {
  NamedLine name;
  std::optional<glm::dvec3> kd;
};

// The materials of an MTL file's text, in file order. Only `newmtl` and
// `Kd r [g b]` matter (g and b default to r); a Kd before any newmtl, a
// spectral or XYZ Kd, a negative or malformed component is an error naming
// `display` and the line.
std::vector<MtlMaterial> parse_mtl(std::string_view text, const std::string& display);

// The bytes of `mesh` in `format`; STL needs triangles (std::invalid_argument
// otherwise, and on a corner out of range). Used by the generators.
std::string mesh_bytes(const MeshData& mesh, MeshFormat format);
// Writes them to `path` (write_file_atomically). Used by round trips.
void write_mesh(const std::string& path, const MeshData& mesh, MeshFormat format);

}  // namespace faisceau
