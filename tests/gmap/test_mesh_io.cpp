// Mesh readers and writers (gmap/mesh_io.h, docs/scene-format.md, "Mesh
// files"), cross-checked against CGAL's polygon-soup readers.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Simple_cartesian.h>

#include "gmap/diagnostics.h"
#include "gmap/mesh_io.h"
#include "support/test_support.h"

namespace faisceau {
namespace {

using test::write_file;

// One scratch folder for this file's tests, removed when they end.
class ScratchFolder : public ::testing::Environment {
 public:
  const std::string& path() {
    if (path_.empty()) path_ = test::scratch_dir();
    return path_;
  }
  void TearDown() override {
    if (!path_.empty()) std::filesystem::remove_all(path_);
  }

 private:
  std::string path_;
};
ScratchFolder* const scratch = static_cast<ScratchFolder*>(
    ::testing::AddGlobalTestEnvironment(new ScratchFolder));
std::string scratch_dir() { return scratch->path(); }
using Faces = std::vector<std::vector<std::uint32_t>>;

Faces faces_of(const MeshData& m) {
  Faces out;
  for (std::size_t f = 0; f < m.face_count(); ++f)
    out.emplace_back(m.corners.begin() + m.face_offsets[f], m.corners.begin() + m.face_offsets[f + 1]);
  return out;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same_vertices(const std::vector<glm::dvec3>& a, const std::vector<glm::dvec3>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_TRUE(same_bits(a[i][k], b[i][k])) << "vertex " << i << "[" << k << "]: " << a[i][k]
                                               << " vs " << b[i][k];
}

// Writes `content` as <scratch>/<name> and reads it, errors naming `name`.
MeshData read_text(const std::string& name, const std::string& content) {
  const std::string path = scratch_dir() + "/" + name;
  write_file(path, content);
  return read_mesh(path, name);
}

// The InputError reading `content` as `name` (fails the test if none).
InputError error_of(const std::string& name, const std::string& content) {
  try {
    read_text(name, content);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << name << " was accepted";
  return InputError("", "");
}

#define EXPECT_INPUT_ERROR(name, content, where_, what_part)                         \
  do {                                                                              \
    const InputError e_ = error_of(name, content);                                  \
    EXPECT_EQ(e_.where(), where_) << e_.what();                                     \
    EXPECT_NE(std::string(e_.what()).find(what_part), std::string::npos) << e_.what(); \
  } while (0)

// Byte strings for the binary formats.
struct Bytes {
  std::string s;
  template <class T>
  Bytes& put(T v, bool big_endian) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    for (std::size_t i = 0; i < sizeof(T); ++i) s += static_cast<char>(b[big_endian ? sizeof(T) - 1 - i : i]);
    return *this;
  }
  template <class T> Bytes& le(T v) { return put(v, false); }
  template <class T> Bytes& be(T v) { return put(v, true); }
  Bytes& text(const std::string& t) { s += t; return *this; }
};

// Awkward doubles: only a 17-digit or binary writer gives them back exactly.
MeshData sample_mesh() {
  MeshData m;
  m.vertices = {{0.1, 1.0 / 3, -2.0 / 7},  {1e300, -1e-300, 5e-324},
                {-0.0, 0.7071067811865476, 123456789.123456789},
                {std::nextafter(1.0, 2.0), -3.5, 2e-310}, {1, 2, 3}, {-1, -2, -3}};
  m.add_face({0, 1, 2});
  m.add_face({2, 3, 4, 5});
  m.add_face({5, 4, 3, 1, 0});
  return m;
}

MeshData triangle_mesh() {
  MeshData m;
  m.vertices = {{0.1, 0.2, 0.3}, {1.5, -2.25, 1e-3}, {-7, 8, 9.75}, {3.14159, 2.71828, -1.41421}};
  m.add_face({0, 1, 2});
  m.add_face({0, 2, 3});
  m.add_face({1, 3, 2});
  return m;
}

// ---------------------------------------------------------------------------
// The data meshes

TEST(MeshIo, ReadsTheDataMeshes) {
  const MeshData bunny = read_mesh(test::data_path("meshes/bunny.obj"));
  EXPECT_EQ(bunny.vertices.size(), 1839u);
  EXPECT_EQ(bunny.face_count(), 3674u);
  const MeshData teapot = read_mesh(test::data_path("meshes/teapot.obj"));
  EXPECT_EQ(teapot.vertices.size(), 792u);
  EXPECT_EQ(teapot.face_count(), 992u);
  const MeshData cube = read_mesh(test::data_path("meshes/ch-C-cube.obj"));
  ASSERT_EQ(cube.vertices.size(), 8u);
  ASSERT_EQ(cube.face_count(), 6u);
  for (std::size_t f = 0; f < 6; ++f) EXPECT_EQ(cube.face_size(f), 4u);
  EXPECT_EQ(cube.vertices[0], glm::dvec3(0.707, 0.707, 0.707));
  EXPECT_EQ(faces_of(cube)[0], (std::vector<std::uint32_t>{3, 0, 1, 2}));
}

TEST(MeshIo, ExtensionIsCaseInsensitive) {
  const MeshData m = read_text("m.OBJ", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_EQ(m.face_count(), 1u);
}

TEST(MeshIo, FileErrors) {
  try {
    read_mesh(scratch_dir() + "/missing.obj", "shown.obj");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "shown.obj");
    EXPECT_EQ(std::string(e.what()).rfind("cannot open file", 0), 0u) << e.what();
  }
  EXPECT_INPUT_ERROR("m.xyz", "", "m.xyz", "unknown mesh format");
  const std::string folder = scratch_dir() + "/folder.obj";
  std::filesystem::create_directories(folder);
  try {
    read_mesh(folder, "folder.obj");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "folder.obj");
    EXPECT_NE(std::string(e.what()).find("cannot"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------
// Round trips

TEST(MeshIo, DoubleFormatsRoundTripBitExactly) {
  const MeshData m = sample_mesh();
  const std::string dir = scratch_dir();
  const std::pair<MeshFormat, const char*> formats[] = {
      {MeshFormat::obj, "m.obj"}, {MeshFormat::off, "m.off"},
      {MeshFormat::ply_ascii, "a.ply"}, {MeshFormat::ply_binary, "b.ply"}};
  for (const auto& [format, name] : formats) {
    SCOPED_TRACE(name);
    write_mesh(dir + "/" + name, m, format);
    const MeshData back = read_mesh(dir + "/" + name);
    expect_same_vertices(back.vertices, m.vertices);
    EXPECT_EQ(faces_of(back), faces_of(m));
  }
  EXPECT_NE(test::read_file(dir + "/b.ply").find("property list uchar int vertex_indices"),
            std::string::npos);
}

TEST(MeshIo, PlyUsesIntCountsForFacesOver255Corners) {
  MeshData m;
  std::vector<std::uint32_t> big;
  for (int i = 0; i < 300; ++i) {
    m.vertices.push_back({i, 0.5 * i * i, -i});
    big.push_back(i);
  }
  m.add_face(big);
  const std::string dir = scratch_dir();
  for (MeshFormat format : {MeshFormat::ply_ascii, MeshFormat::ply_binary}) {
    write_mesh(dir + "/m.ply", m, format);
    EXPECT_NE(test::read_file(dir + "/m.ply").find("property list int int vertex_indices"),
              std::string::npos);
    const MeshData back = read_mesh(dir + "/m.ply");
    expect_same_vertices(back.vertices, m.vertices);
    EXPECT_EQ(faces_of(back), faces_of(m));
  }
}

TEST(MeshIo, StlRoundTripGivesFloatsAndFreshVertices) {
  const MeshData m = triangle_mesh();
  const std::string dir = scratch_dir();
  for (MeshFormat format : {MeshFormat::stl_ascii, MeshFormat::stl_binary}) {
    write_mesh(dir + "/m.stl", m, format);
    const MeshData back = read_mesh(dir + "/m.stl");
    ASSERT_EQ(back.face_count(), m.face_count());
    ASSERT_EQ(back.vertices.size(), 3 * m.face_count());
    for (std::size_t f = 0; f < m.face_count(); ++f)
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(back.corners[3 * f + c], 3 * f + c);
        const glm::dvec3 p = m.vertices[m.corners[3 * f + c]];
        // Rounded to float32, through memory: GCC 12 at -O2 with
        // -frounding-math (CGAL's flag) was seen to fold the round trip.
        volatile float fx = float(p.x), fy = float(p.y), fz = float(p.z);
        const glm::dvec3 rounded(fx, fy, fz);
        EXPECT_EQ(back.vertices[3 * f + c], rounded);
      }
  }
  // The binary header must not look like ASCII STL.
  EXPECT_NE(test::read_file(dir + "/m.stl").substr(0, 5), "solid");
}

TEST(MeshIo, StlWriterComputesNormals) {
  MeshData m;
  m.vertices = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}};
  m.add_face({0, 1, 2});
  const std::string path = scratch_dir() + "/m.stl";
  write_mesh(path, m, MeshFormat::stl_ascii);
  EXPECT_NE(test::read_file(path).find("facet normal 0 0 1\n"), std::string::npos);
  write_mesh(path, m, MeshFormat::stl_binary);
  const std::string bytes = test::read_file(path);
  ASSERT_EQ(bytes.size(), 84u + 50u);
  float normal[3];
  std::memcpy(normal, bytes.data() + 84, sizeof normal);  // little-endian host
  EXPECT_EQ(normal[0], 0.0f);
  EXPECT_EQ(normal[1], 0.0f);
  EXPECT_EQ(normal[2], 1.0f);
}

TEST(MeshIo, StlWriterNeedsTriangles) {
  const std::string path = scratch_dir() + "/m.stl";
  EXPECT_THROW(write_mesh(path, sample_mesh(), MeshFormat::stl_ascii), std::invalid_argument);
  EXPECT_THROW(write_mesh(path, sample_mesh(), MeshFormat::stl_binary), std::invalid_argument);
}

// ---------------------------------------------------------------------------
// OBJ

const char* kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

TEST(MeshIo, ObjSlashFormsAndNegativeIndices) {
  const MeshData m = read_text("m.obj", std::string(kTriangle) +
                                            "v 1 1 0\n"
                                            "f 1/1/1 2/2/2 3/3/3\n"
                                            "f 1//1 2//2 4//4\n"
                                            "f 1/1 3/3 4/4\n"
                                            "f -4 -3 -1\n"
                                            "f -1/1/1 -2//2 -3/3\n");
  EXPECT_EQ(faces_of(m), (Faces{{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {0, 1, 3}, {3, 2, 1}}));
}

TEST(MeshIo, ObjNegativeIndicesAreRelativeToVerticesReadSoFar) {
  const MeshData m = read_text("m.obj", std::string(kTriangle) + "f -3 -2 -1\n" + kTriangle + "f -3 -2 -1\n");
  EXPECT_EQ(faces_of(m), (Faces{{0, 1, 2}, {3, 4, 5}}));
}

TEST(MeshIo, ObjIgnoresEverythingButVAndF) {
  const MeshData m = read_text("m.obj",
                               "# comment\n"
                               "mtllib m.mtl\n"
                               "\n"
                               "o thing\n"
                               "g group\n"
                               "   \t\n"
                               "v 0 0 0 1\n"                 // w ignored
                               "v 1 0 0  # trailing comment\n"
                               "v 0 1 0\r\n"                 // CRLF
                               "vt 0.5 0.5\n"
                               "vn 0 0 1\n"
                               "usemtl red\n"
                               "s off\n"
                               "l 1 2\n"
                               "curv 0 1 1 2\n"              // unknown statement
                               "f 1/1/1 2/1/1 3/1/1\n");
  EXPECT_EQ(m.vertices.size(), 3u);
  EXPECT_EQ(m.vertices[1], glm::dvec3(1, 0, 0));
  EXPECT_EQ(faces_of(m), (Faces{{0, 1, 2}}));
}

TEST(MeshIo, ObjErrorsNameTheLine) {
  const std::string t = kTriangle;  // lines 1-3
  EXPECT_INPUT_ERROR("m.obj", t + "f 1 2 4\n", "m.obj:4", "face index 4 out of range (3 vertices)");
  EXPECT_INPUT_ERROR("m.obj", t + "\n# c\nf 0 1 2\n", "m.obj:6", "face index 0");
  EXPECT_INPUT_ERROR("m.obj", t + "f -1 -2 -4\n", "m.obj:4", "face index -4 out of range (3 vertices)");
  EXPECT_INPUT_ERROR("m.obj", t + "f 1 2\n", "m.obj:4", "fewer than 3 corners");
  EXPECT_INPUT_ERROR("m.obj", t + "f 1 2 x\n", "m.obj:4", "malformed integer 'x'");
  EXPECT_INPUT_ERROR("m.obj", t + "f 1 2 3.5\n", "m.obj:4", "malformed integer '3.5'");
  EXPECT_INPUT_ERROR("m.obj", t + "f 1 2 /3\n", "m.obj:4", "malformed integer");
  EXPECT_INPUT_ERROR("m.obj", "v 0 0\n", "m.obj:1", "3 vertex coordinates");
  EXPECT_INPUT_ERROR("m.obj", "v 0 0 0\nv 1 2.0.0 3\n", "m.obj:2", "malformed number '2.0.0'");
  EXPECT_INPUT_ERROR("m.obj", "v 0 0 0\nv 1 0 1e999\n", "m.obj:2", "non-finite coordinate '1e999'");
  EXPECT_INPUT_ERROR("m.obj", "v 0 0 nan\n", "m.obj:1", "non-finite");
  EXPECT_INPUT_ERROR("m.obj", "v -inf 0 0\n", "m.obj:1", "non-finite");
  // Indices are checked against the vertices read so far, as OBJ requires.
  EXPECT_INPUT_ERROR("m.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\n", "m.obj:3", "face index 3 out of range (2 vertices)");
}

TEST(MeshIo, NumbersAreParsedExactlyAndUnderflowIsZero) {
  const MeshData m = read_text("m.obj", "v 0.1 +2.5 -1e-400\nv 1E-5 .5 4.9e-324\n");
  EXPECT_TRUE(same_bits(m.vertices[0].x, 0.1));
  EXPECT_EQ(m.vertices[0].y, 2.5);
  EXPECT_TRUE(same_bits(m.vertices[0].z, -0.0));
  EXPECT_EQ(m.vertices[1].x, 1e-5);
  EXPECT_EQ(m.vertices[1].y, 0.5);
  EXPECT_EQ(m.vertices[1].z, std::numeric_limits<double>::denorm_min());
  EXPECT_INPUT_ERROR("m.obj", "v 1 1 -0.001e312\n", "m.obj:1", "non-finite");  // -1e309
  EXPECT_EQ(read_text("m.obj", "v 1000e-330 0 0\n").vertices[0].x, 0.0);      // 1e-327
  EXPECT_INPUT_ERROR("m.obj", "v 1 1 0x10\n", "m.obj:1", "malformed number");
}

// ---------------------------------------------------------------------------
// OFF

TEST(MeshIo, OffWithCommentsAndColours) {
  const MeshData m = read_text("m.off",
                               "# leading comment\n"
                               "COFF\n"
                               "4 2 0\n"
                               "0 0 0 255 0 0 255\n"
                               "1 0 0 0 255 0 255  # a comment\n"
                               "\n"
                               "0 1 0 0 0 255 255\n"
                               "1 1 0 9 9 9 9\n"
                               "3 0 1 2 0.5 0.5 0.5\n"
                               "3 1 3 2\n");
  EXPECT_EQ(m.vertices.size(), 4u);
  EXPECT_EQ(m.vertices[3], glm::dvec3(1, 1, 0));
  EXPECT_EQ(faces_of(m), (Faces{{0, 1, 2}, {1, 3, 2}}));
  const MeshData same_line = read_text("m.off", "OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(faces_of(same_line), (Faces{{0, 1, 2}}));
}

TEST(MeshIo, OffErrorsNameTheLine) {
  const std::string head = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n";  // lines 1-5
  EXPECT_INPUT_ERROR("m.off", head + "3 0 1 3\n", "m.off:6", "face index 3 out of range (3 vertices)");
  EXPECT_INPUT_ERROR("m.off", head + "3 0 -1 2\n", "m.off:6", "face index -1 out of range");
  EXPECT_INPUT_ERROR("m.off", head + "2 0 1\n", "m.off:6", "fewer than 3 corners");
  EXPECT_INPUT_ERROR("m.off", head + "3 0 1\n", "m.off:6", "expected a vertex index");
  EXPECT_INPUT_ERROR("m.off", head + "3 0 1 2.7\n", "m.off:6", "malformed integer '2.7'");
  EXPECT_INPUT_ERROR("m.off", head, "m.off:6", "unexpected end of file (0 of 1 faces)");
  EXPECT_INPUT_ERROR("m.off", "OFF\n3 1 0\n0 0 0\n1 0 0", "m.off:4", "unexpected end of file (2 of 3 vertices)");
  EXPECT_INPUT_ERROR("m.off", "OFF\n3 1 0\n0 0 0\n1 0\n", "m.off:4", "3 vertex coordinates");
  EXPECT_INPUT_ERROR("m.off", "OFF\n3 1 0\n0 0 0\n1 0 1e999\n", "m.off:4", "non-finite coordinate");
  EXPECT_INPUT_ERROR("m.off", "OFF\n3 1 0\n0 0 0\n1 0 z\n", "m.off:4", "malformed number 'z'");
  EXPECT_INPUT_ERROR("m.off", "OFF\n-3 1 0\n", "m.off:2", "negative count");
  EXPECT_INPUT_ERROR("m.off", "\n\nPLY\n", "m.off:3", "not an OFF header");
  EXPECT_INPUT_ERROR("m.off", "", "m.off:1", "empty file");
}

// Binary OFF: header line, then big-endian int32 counts, float32 coordinates,
// per face int32 n, n int32 indices, int32 colour count and float32 colours.
Bytes binary_off(int colours) {
  Bytes b;
  b.text("OFF BINARY\n").be<std::int32_t>(4).be<std::int32_t>(2).be<std::int32_t>(0);
  const float xyz[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.1f, 0.2f, 0.3f}};
  for (const auto& p : xyz)
    for (float c : p) b.be(c);
  b.be<std::int32_t>(3).be<std::int32_t>(0).be<std::int32_t>(1).be<std::int32_t>(2);
  b.be<std::int32_t>(colours);
  for (int i = 0; i < colours; ++i) b.be(0.5f);
  b.be<std::int32_t>(4).be<std::int32_t>(0).be<std::int32_t>(1).be<std::int32_t>(3).be<std::int32_t>(2);
  b.be<std::int32_t>(0);
  return b;
}

TEST(MeshIo, BinaryOff) {
  for (int colours : {0, 3, 4}) {
    const MeshData m = read_text("m.off", binary_off(colours).s);
    ASSERT_EQ(m.vertices.size(), 4u);
    EXPECT_EQ(m.vertices[3], glm::dvec3(0.1f, 0.2f, 0.3f));
    EXPECT_EQ(faces_of(m), (Faces{{0, 1, 2}, {0, 1, 3, 2}}));
  }
}

TEST(MeshIo, BinaryOffErrorsNameTheByte) {
  const std::string full = binary_off(0).s;  // 11 header + 12 counts + 48 vertices + ...
  EXPECT_INPUT_ERROR("m.off", full.substr(0, 50), "m.off: byte 50", "unexpected end of file");
  EXPECT_INPUT_ERROR("m.off", full.substr(0, full.size() - 2), "m.off: byte " + std::to_string(full.size() - 2),
                     "unexpected end of file");
  std::string bad = full;
  bad[71 + 12 + 3] = 9;  // third index of face 0 (offset 71 + 4 + 8) becomes 9
  EXPECT_INPUT_ERROR("m.off", bad, "m.off: byte 83", "face index 9 out of range (4 vertices)");
  std::string nan = full;
  const float q = std::numeric_limits<float>::quiet_NaN();
  Bytes nan_bytes;
  nan_bytes.be(q);
  nan.replace(11 + 12 + 4, 4, nan_bytes.s);  // y of vertex 0
  EXPECT_INPUT_ERROR("m.off", nan, "m.off: byte 27", "non-finite coordinate");
}

// ---------------------------------------------------------------------------
// PLY

const char* kPlyExtras =
    "ply\n"
    "format ascii 1.0\n"
    "comment made by hand\n"
    "obj_info extra elements and properties\n"
    "element vertex 4\n"
    "property uchar red\n"
    "property float32 x\n"
    "property list uchar float junk\n"
    "property double y\n"
    "property int16 z\n"
    "property float nx\n"
    "element material 2\n"
    "property list int uint8 ids\n"
    "property float shine\n"
    "element face 2\n"
    "property uint8 flags\n"
    "property list uint16 uint vertex_index\n"
    "property list uchar float texcoord\n"
    "element edge 1\n"
    "property int vertex1\n"
    "property int vertex2\n"
    "end_header\n"                      // line 22
    "255 0.5 2 9 9 -1.25 3 0.0\n"       // 23
    "0 1 0 1 0 0.5\n"                 // 24
    "1 0 1 9 1 7 0.5\n"
    "2 2.5 0 0 -4 0.5\n"
    "3 1 2 3 0.5\n"                     // material 0
    "0 0.5\n"
    "1 3 0 1 2 2 0.1 0.2\n"             // face 0
    "1 4 0 1 3 2 0\n"                   // 30: face 1
    "0 1\n";

TEST(MeshIo, PlyAsciiWithExtraPropertiesAndElements) {
  const MeshData m = read_text("m.ply", kPlyExtras);
  ASSERT_EQ(m.vertices.size(), 4u);
  EXPECT_EQ(m.vertices[0], glm::dvec3(0.5, -1.25, 3));
  EXPECT_EQ(m.vertices[1], glm::dvec3(1, 1, 0));
  EXPECT_EQ(m.vertices[2], glm::dvec3(0, 1, 7));
  EXPECT_EQ(m.vertices[3], glm::dvec3(2.5, 0, -4));
  EXPECT_EQ(faces_of(m), (Faces{{0, 1, 2}, {0, 1, 3, 2}}));
}

TEST(MeshIo, PlyAsciiErrorsNameTheLine) {
  const std::string text = kPlyExtras;
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  EXPECT_INPUT_ERROR("m.ply", replaced("1 4 0 1 3 2 0\n", "1 4 0 1 4 2 0\n"), "m.ply:30",
                     "face index 4 out of range (4 vertices)");
  EXPECT_INPUT_ERROR("m.ply", replaced("1 4 0 1 3 2 0\n", "1 2 0 1 0\n"), "m.ply:30", "fewer than 3 corners");
  EXPECT_INPUT_ERROR("m.ply", replaced("0 1 0 1 0 0.5\n", "0 1 0 1e999 0 0.5\n"), "m.ply:24", "non-finite coordinate");
  EXPECT_INPUT_ERROR("m.ply", replaced("0 1 0 1 0 0.5\n", "0 1 0 1,5 0 0.5\n"), "m.ply:24", "malformed number '1,5'");
  EXPECT_INPUT_ERROR("m.ply", replaced("1 4 0 1 3 2 0\n", "1 4 0 1 x 2 0\n"), "m.ply:30", "malformed integer 'x'");
  EXPECT_INPUT_ERROR("m.ply", text.substr(0, text.find("1 4 0 1 3")), "m.ply:30", "unexpected end of file");
  EXPECT_INPUT_ERROR("m.ply", replaced("property int16 z\n", "property int16 w\n"), "m.ply:5",
                     "vertex element has no 'z' property");
  EXPECT_INPUT_ERROR("m.ply", replaced("vertex_index", "corners"), "m.ply:15", "no vertex_indices list");
  EXPECT_INPUT_ERROR("m.ply", replaced("property float nx", "property float128 nx"), "m.ply:11",
                     "unknown PLY type 'float128'");
  EXPECT_INPUT_ERROR("m.ply", replaced("format ascii", "format binary"), "m.ply:2", "unknown PLY format");
  EXPECT_INPUT_ERROR("m.ply", text.substr(0, text.find("end_header")), "m.ply:22", "no end_header");
  EXPECT_INPUT_ERROR("m.ply", "solid\n", "m.ply:1", "not a PLY file");
}

// A big-endian PLY with mixed scalar types and extra data: vertex
// (uchar flag, float x, list uchar int16 junk, double y, short z), then face
// (list uint8 uint32 vertex_indices, int material).
Bytes big_endian_ply(std::size_t* index_offset = nullptr, std::size_t* y_offset = nullptr) {
  Bytes b;
  b.text("ply\r\nformat binary_big_endian 1.0\r\nelement vertex 3\r\nproperty uchar flag\r\n"
         "property float x\r\nproperty list uchar int16 junk\r\nproperty double y\r\n"
         "property short z\r\nelement face 1\r\nproperty list uint8 uint32 vertex_indices\r\n"
         "property int material\r\nend_header\r\n");
  const double ys[3] = {0.1, -2.5, 1e200};
  for (int v = 0; v < 3; ++v) {
    b.be<std::uint8_t>(7).be(float(v) + 0.5f).be<std::uint8_t>(2).be<std::int16_t>(-1).be<std::int16_t>(-2);
    if (v == 1 && y_offset) *y_offset = b.s.size();
    b.be(ys[v]).be<std::int16_t>(static_cast<std::int16_t>(-v));
  }
  b.be<std::uint8_t>(3).be<std::uint32_t>(2).be<std::uint32_t>(0);
  if (index_offset) *index_offset = b.s.size();
  b.be<std::uint32_t>(1).be<std::int32_t>(42);
  return b;
}

TEST(MeshIo, PlyBinaryBigEndianWithExtras) {
  const MeshData m = read_text("m.ply", big_endian_ply().s);
  ASSERT_EQ(m.vertices.size(), 3u);
  EXPECT_EQ(m.vertices[0], glm::dvec3(0.5, 0.1, 0));
  EXPECT_EQ(m.vertices[1], glm::dvec3(1.5, -2.5, -1));
  EXPECT_EQ(m.vertices[2], glm::dvec3(2.5, 1e200, -2));
  EXPECT_EQ(faces_of(m), (Faces{{2, 0, 1}}));
}

TEST(MeshIo, PlyBinaryErrorsNameTheByte) {
  std::size_t index_offset = 0, y_offset = 0;
  const std::string full = big_endian_ply(&index_offset, &y_offset).s;
  for (std::size_t cut : {full.size() - 1, full.size() - 4, index_offset + 2, y_offset + 3})
    EXPECT_INPUT_ERROR("m.ply", full.substr(0, cut), "m.ply: byte " + std::to_string(cut), "unexpected end of file");
  std::string bad = full;
  bad[index_offset + 3] = 3;
  EXPECT_INPUT_ERROR("m.ply", bad, "m.ply: byte " + std::to_string(index_offset), "face index 3 out of range (3 vertices)");
  Bytes inf;
  inf.be(std::numeric_limits<double>::infinity());
  bad = full;
  bad.replace(y_offset, 8, inf.s);
  EXPECT_INPUT_ERROR("m.ply", bad, "m.ply: byte " + std::to_string(y_offset), "non-finite coordinate");
}

// ---------------------------------------------------------------------------
// STL

const char* kAsciiStl =
    "solid thing\n"
    "  facet normal 0 0 1\n"
    "    outer loop\n"
    "      vertex 0 0 0\n"
    "      vertex 1 0 0\n"
    "      vertex 0 1 0\n"
    "    endloop\n"
    "  endfacet\n"
    "  facet normal 0 0 1 outer loop vertex 1 0 0 vertex 1 1 0 vertex 0 1 0 endloop endfacet\n"
    "endsolid thing\n";

TEST(MeshIo, AsciiStl) {
  const MeshData m = read_text("m.stl", kAsciiStl);
  ASSERT_EQ(m.vertices.size(), 6u);  // no welding
  EXPECT_EQ(m.vertices[4], glm::dvec3(1, 1, 0));
  EXPECT_EQ(faces_of(m), (Faces{{0, 1, 2}, {3, 4, 5}}));
  const MeshData two = read_text("m.stl", std::string(kAsciiStl) + kAsciiStl);  // two solids
  EXPECT_EQ(two.face_count(), 4u);
}

TEST(MeshIo, AsciiStlErrorsNameTheLine) {
  std::string text = kAsciiStl;
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  EXPECT_INPUT_ERROR("m.stl", replaced("vertex 1 0 0\n", "vertex 1 0 1e999\n"), "m.stl:5", "non-finite");
  EXPECT_INPUT_ERROR("m.stl", replaced("vertex 1 0 0\n", "vertex 1 0 O\n"), "m.stl:5", "malformed number 'O'");
  EXPECT_INPUT_ERROR("m.stl", replaced("    endloop\n", "      vertex 1 1 1\n    endloop\n"), "m.stl:7",
                     "expected 'endloop', found 'vertex'");
  EXPECT_INPUT_ERROR("m.stl", text.substr(0, text.find("endsolid")), "m.stl:10",
                     "expected 'facet' or 'endsolid', found end of file");
  EXPECT_INPUT_ERROR("m.stl", text.substr(0, text.find("      vertex 0 1 0")), "m.stl:6", "found end of file");
  EXPECT_INPUT_ERROR("m.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0", "m.stl:4",
                     "unexpected end of file");
}

// Binary STL: 80-byte header, uint32 count, then per triangle a normal, three
// vertices (float32 little-endian) and a uint16.
Bytes binary_stl(const std::string& header, std::uint32_t count) {
  Bytes b;
  b.text(header + std::string(80 - header.size(), ' ')).le(count);
  for (std::uint32_t t = 0; t < count; ++t) {
    b.le(0.f).le(0.f).le(1.f);
    const float v[9] = {0, 0, 0, 1, 0, 0, float(t), 1, 0.25f};
    for (float c : v) b.le(c);
    b.le<std::uint16_t>(0);
  }
  return b;
}

TEST(MeshIo, BinaryStlEvenWhenTheHeaderSaysSolid) {
  for (const std::string header : {"binary", "solid exported by some CAD program"}) {
    const MeshData m = read_text("m.stl", binary_stl(header, 3).s);
    ASSERT_EQ(m.face_count(), 3u);
    ASSERT_EQ(m.vertices.size(), 9u);
    EXPECT_EQ(m.vertices[8], glm::dvec3(2, 1, 0.25));
    EXPECT_EQ(faces_of(m)[2], (std::vector<std::uint32_t>{6, 7, 8}));
  }
}

TEST(MeshIo, BinaryStlErrorsNameTheByte) {
  const std::string full = binary_stl("binary", 3).s;  // 84 + 150 bytes
  for (std::size_t cut : {233u, 200u, 134u, 90u, 84u, 40u})
    EXPECT_INPUT_ERROR("m.stl", full.substr(0, cut), "m.stl: byte " + std::to_string(cut), "unexpected end of file");
  // Starts with "solid" but holds NUL bytes: a truncated binary file, not ASCII.
  const std::string solid = binary_stl("solid CAD", 3).s;
  EXPECT_INPUT_ERROR("m.stl", solid.substr(0, 200), "m.stl: byte 200", "unexpected end of file");
  EXPECT_INPUT_ERROR("m.stl", full + "xx", "m.stl: byte 80", "3 triangles need 234 bytes");
  std::string nan = full;
  Bytes q;
  q.le(std::numeric_limits<float>::infinity());
  nan.replace(84 + 50 + 12 + 16, 4, q.s);  // triangle 1, vertex 1, y
  EXPECT_INPUT_ERROR("m.stl", nan, "m.stl: byte 162", "non-finite coordinate");
}

// ---------------------------------------------------------------------------
// Against CGAL's readers

using CgalPoint = CGAL::Simple_cartesian<double>::Point_3;

struct CgalSoup {
  std::vector<CgalPoint> points;
  std::vector<std::vector<std::size_t>> polygons;
};

CgalSoup cgal_read(const std::string& path, bool* ok = nullptr) {
  CgalSoup soup;
  const bool read = CGAL::IO::read_polygon_soup(path, soup.points, soup.polygons);
  if (ok) *ok = read;
  else EXPECT_TRUE(read) << path;
  return soup;
}

void expect_same_as_cgal(const MeshData& m, const CgalSoup& soup) {
  ASSERT_EQ(m.vertices.size(), soup.points.size());
  for (std::size_t i = 0; i < m.vertices.size(); ++i)
    EXPECT_EQ(m.vertices[i], glm::dvec3(soup.points[i].x(), soup.points[i].y(), soup.points[i].z())) << i;
  const Faces faces = faces_of(m);
  ASSERT_EQ(faces.size(), soup.polygons.size());
  for (std::size_t f = 0; f < faces.size(); ++f)
    EXPECT_EQ(faces[f], std::vector<std::uint32_t>(soup.polygons[f].begin(), soup.polygons[f].end())) << f;
}

// CGAL's STL reader merges equal points: compare the triangles' geometry.
void expect_same_triangles_as_cgal(const MeshData& m, const CgalSoup& soup) {
  ASSERT_EQ(m.face_count(), soup.polygons.size());
  for (std::size_t f = 0; f < m.face_count(); ++f)
    for (int c = 0; c < 3; ++c) {
      const CgalPoint& p = soup.points[soup.polygons[f][c]];
      EXPECT_EQ(m.vertices[m.corners[3 * f + c]], glm::dvec3(p.x(), p.y(), p.z()));
    }
}

TEST(MeshIoCgal, SameAsCgalForEveryFormat) {
  const std::string dir = scratch_dir();
  for (const char* name : {"bunny.obj", "ch-A7-antiprism.obj", "ch-djmeD.obj"}) {
    SCOPED_TRACE(name);
    const std::string path = test::data_path(std::string("meshes/") + name);
    const MeshData m = read_mesh(path);
    expect_same_as_cgal(m, cgal_read(path));
    const std::pair<MeshFormat, const char*> formats[] = {
        {MeshFormat::obj, "m.obj"}, {MeshFormat::off, "m.off"},
        {MeshFormat::ply_ascii, "a.ply"}, {MeshFormat::ply_binary, "b.ply"}};
    for (const auto& [format, out] : formats) {
      SCOPED_TRACE(out);
      write_mesh(dir + "/" + out, m, format);
      expect_same_as_cgal(read_mesh(dir + "/" + out), cgal_read(dir + "/" + out));
    }
  }
  const MeshData bunny = read_mesh(test::data_path("meshes/bunny.obj"));
  for (MeshFormat format : {MeshFormat::stl_ascii, MeshFormat::stl_binary}) {
    write_mesh(dir + "/m.stl", bunny, format);
    const MeshData m = read_mesh(dir + "/m.stl");
    EXPECT_EQ(m.vertices.size(), 3 * bunny.face_count());
    expect_same_triangles_as_cgal(m, cgal_read(dir + "/m.stl"));
  }
}

TEST(MeshIoCgal, SameAsCgalForHandMadeFiles) {
  const std::string dir = scratch_dir();
  const std::pair<const char*, std::string> files[] = {
      {"slashes.obj", std::string(kTriangle) + "v 1 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2//1 -1/1\nf -4 -2 -1\n"},
      {"colours.off", "COFF\n4 2 0\n0 0 0 1 0 0 1\n1 0 0 0 1 0 1\n0 1 0 0 0 1 1\n1 1 0 1 1 1 1\n"
                      "3 0 1 2 255 0 0\n3 1 3 2\n"},
      // CGAL's PLY reader asserts on integer coordinates: z as float here.
      {"extras.ply", std::string(kPlyExtras).replace(std::string(kPlyExtras).find("int16 z"), 5, "float")},
  };
  for (const auto& [name, text] : files) {
    SCOPED_TRACE(name);
    write_file(dir + "/" + name, text);
    expect_same_as_cgal(read_mesh(dir + "/" + name), cgal_read(dir + "/" + name));
  }
  write_file(dir + "/m.stl", kAsciiStl);
  expect_same_triangles_as_cgal(read_mesh(dir + "/m.stl"), cgal_read(dir + "/m.stl"));
  write_file(dir + "/solid.stl", binary_stl("solid exported by some CAD program", 3).s);
  expect_same_triangles_as_cgal(read_mesh(dir + "/solid.stl"), cgal_read(dir + "/solid.stl"));
}

TEST(MeshIoCgal, BinaryOffAgainstCgal) {
  // CGAL 5.5's polygon-soup reader does not consume the per-face colour
  // count of binary OFF, so it misreads every face after the first: compare
  // the vertices and the first face only.
  const std::string path = scratch_dir() + "/m.off";
  write_file(path, binary_off(0).s);
  bool ok = false;
  const CgalSoup soup = cgal_read(path, &ok);
  const MeshData m = read_mesh(path);
  ASSERT_EQ(soup.points.size(), m.vertices.size());
  for (std::size_t i = 0; i < m.vertices.size(); ++i)
    EXPECT_EQ(m.vertices[i], glm::dvec3(soup.points[i].x(), soup.points[i].y(), soup.points[i].z()));
  ASSERT_FALSE(soup.polygons.empty());
  EXPECT_EQ(faces_of(m)[0], std::vector<std::uint32_t>(soup.polygons[0].begin(), soup.polygons[0].end()));
}

TEST(MeshIoCgal, CgalAcceptsAnOutOfRangeObjIndexThatWeReject) {
  const std::string path = scratch_dir() + "/m.obj";
  write_file(path, std::string(kTriangle) + "f 1 2 4\n");
  bool ok = false;
  const CgalSoup soup = cgal_read(path, &ok);
  // CGAL 5.5 compares the largest 0-based index with the vertex count using
  // ">", so index 3 of 3 vertices passes.
  EXPECT_TRUE(ok);
  ASSERT_EQ(soup.polygons.size(), 1u);
  EXPECT_EQ(soup.polygons[0][2], 3u);
  EXPECT_INPUT_ERROR("m.obj", std::string(kTriangle) + "f 1 2 4\n", "m.obj:4", "face index 4 out of range (3 vertices)");
}

}  // namespace
}  // namespace faisceau
