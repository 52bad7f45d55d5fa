#include "gmap/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <type_traits>

#include <glm/geometric.hpp>

#include "gmap/atomic_file.h"
#include "gmap/diagnostics.h"
#include "gmap/input_file.h"

namespace faisceau {

void MeshData::add_face(const std::vector<std::uint32_t>& face) {
  corners.insert(corners.end(), face.begin(), face.end());
  face_offsets.push_back(static_cast<std::uint32_t>(corners.size()));
}

namespace {

using std::string_view;

std::string quoted(string_view s) { return "'" + std::string(s) + "'"; }

// "found 'x'" or "found end of file", for messages about unexpected words.
std::string found(string_view w) { return w.empty() ? "found end of file" : "found " + quoted(w); }

std::string end_of_file(long long done, long long total, const char* items) {
  return "unexpected end of file (" + std::to_string(done) + " of " + std::to_string(total) +
         " " + items + ")";
}

std::string out_of_range(long long index, std::size_t vertex_count) {
  return "face index " + std::to_string(index) + " out of range (" +
         std::to_string(vertex_count) + " vertices)";
}

// ---------------------------------------------------------------------------
// Numbers: std::from_chars, so the locale never matters.

// from_chars reports overflow and underflow alike; they are ~630 decimal
// orders apart, so the mantissa's magnitude plus the exponent tells them apart.
bool overflows(string_view s) {
  long long magnitude = 0;  // digits before the point, minus zeros just after it
  bool point = false, nonzero = false;
  std::size_t i = 0;
  for (; i < s.size() && s[i] != 'e' && s[i] != 'E'; ++i) {
    const char c = s[i];
    if (c == '.') point = true;
    if (!std::isdigit(static_cast<unsigned char>(c))) continue;
    nonzero = nonzero || c != '0';
    if (!point && nonzero) ++magnitude;
    if (point && !nonzero) --magnitude;
  }
  if (i + 1 >= s.size()) return magnitude > 0;
  string_view e = s.substr(i + 1);
  const bool negative = e[0] == '-';
  if (e[0] == '+' || e[0] == '-') e.remove_prefix(1);
  long long exponent = 0;
  if (std::from_chars(e.data(), e.data() + e.size(), exponent).ec != std::errc())
    exponent = 1LL << 40;  // absurdly long exponent: only its sign matters
  return magnitude + (negative ? -exponent : exponent) > 0;
}

// A whole token as a double; overflow gives ±inf, underflow ±0.
std::optional<double> to_double(string_view s) {
  if (s.size() > 1 && s[0] == '+' && s[1] != '-') s.remove_prefix(1);
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (end != s.data() + s.size() || s.empty()) return std::nullopt;
  if (ec == std::errc::result_out_of_range)
    v = std::copysign(overflows(s) ? HUGE_VAL : 0.0, s[0] == '-' ? -1.0 : 1.0);
  else if (ec != std::errc())
    return std::nullopt;
  return v;
}

std::optional<long long> to_integer(string_view s) {
  if (s.size() > 1 && s[0] == '+' && s[1] != '-') s.remove_prefix(1);
  long long v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || s.empty()) return std::nullopt;
  return v;
}

// ---------------------------------------------------------------------------
// Text formats (OBJ, OFF, PLY header and ASCII data, ASCII STL): words on
// numbered lines; errors name "<display>:<line>".
class TextReader {
 public:
  TextReader(string_view text, std::string display, char comment)
      : text_(text), display_(std::move(display)), comment_(comment) {}

  // The next word on the current line, or "" at its end.
  string_view word() {
    std::size_t b = 0;
    while (b < rest_.size() && is_space(rest_[b])) ++b;
    std::size_t e = b;
    while (e < rest_.size() && !is_space(rest_[e])) ++e;
    const string_view w = rest_.substr(b, e - b);
    rest_.remove_prefix(e);
    return w;
  }

  // The rest of the current line, without surrounding spaces.
  string_view rest() {
    string_view r = rest_;
    rest_ = {};
    while (!r.empty() && is_space(r.front())) r.remove_prefix(1);
    while (!r.empty() && is_space(r.back())) r.remove_suffix(1);
    return r;
  }

  // The next word, crossing lines (stream-like formats); "" at end of text.
  string_view any_word() {
    for (;;) {
      if (const string_view w = word(); !w.empty()) return w;
      if (!next_line()) return {};
    }
  }

  // Drops the rest of the current line, then the first word of the next
  // line that has one (line-oriented formats); "" at end of text.
  string_view first_word() {
    rest_ = {};
    return any_word();
  }

  // A word that must be there: end of line is an error.
  string_view needed_word(const char* what) {
    const string_view w = word();
    if (w.empty()) fail("expected " + std::string(what));
    return w;
  }

  double coordinate(string_view w) const {
    const std::optional<double> v = to_double(w);
    if (!v) fail("malformed number " + quoted(w));
    if (!std::isfinite(*v)) fail("non-finite coordinate " + quoted(w));
    return *v;
  }

  long long integer(string_view w) const {
    const std::optional<long long> v = to_integer(w);
    if (!v) fail("malformed integer " + quoted(w));
    return *v;
  }

  // needed_word(what) read as a coordinate or an integer: in place when it
  // is a plain number followed by a space or the end of the line (the
  // common case, one pass over it), else through the word and its checks.
  double needed_coordinate(const char* what) {
    double v;
    if (in_place(v)) return v;
    return coordinate(needed_word(what));
  }
  long long needed_integer(const char* what) {
    long long v;
    if (in_place(v)) return v;
    return integer(needed_word(what));
  }

  std::size_t next_offset() const { return next_; }  // where the next line starts

  int line() const { return line_; }
  [[noreturn]] void fail(const std::string& what) const { fail_at(line_, what); }
  [[noreturn]] void fail_at(int line, const std::string& what) const {
    throw InputError(display_ + ":" + std::to_string(line), what);
  }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

  template <class T>
  bool in_place(T& v) {
    std::size_t b = 0;
    while (b < rest_.size() && is_space(rest_[b])) ++b;
    const char* const begin = rest_.data() + b;
    const char* const end = rest_.data() + rest_.size();
    const auto [stop, ec] = std::from_chars(begin, end, v);
    if (ec != std::errc() || stop == begin || (stop != end && !is_space(*stop))) return false;
    if constexpr (std::is_floating_point_v<T>)
      if (!std::isfinite(v)) return false;  // left for the word's own message
    rest_.remove_prefix(std::size_t(stop - rest_.data()));
    return true;
  }

  bool next_line() {
    if (next_ > text_.size()) return false;
    std::size_t end = text_.find('\n', next_);
    if (end == string_view::npos) end = text_.size();
    rest_ = text_.substr(next_, end - next_);
    next_ = end + 1;
    ++line_;
    if (comment_ != 0) rest_ = rest_.substr(0, rest_.find(comment_));
    return true;
  }

  string_view text_;
  std::string display_;
  char comment_;
  std::size_t next_ = 0;  // start of the line after the current one
  int line_ = 0;
  string_view rest_;      // unread part of the current line
};

// An unsigned integer of N bytes: a value's bit pattern, to order its bytes.
template <std::size_t N>
using Bits = std::conditional_t<N == 1, std::uint8_t,
             std::conditional_t<N == 2, std::uint16_t,
             std::conditional_t<N == 4, std::uint32_t, std::uint64_t>>>;

// ---------------------------------------------------------------------------
// Binary formats (binary OFF, PLY, STL): fixed-size values in either byte
// order; errors name "<display>: byte <offset>".
class ByteReader {
 public:
  ByteReader(string_view data, std::string display, std::size_t start, bool big_endian)
      : data_(data), display_(std::move(display)), pos_(std::min(start, data.size())),
        big_endian_(big_endian) {}

  template <class T>
  T get() {
    static_assert(std::is_arithmetic_v<T> && sizeof(T) <= 8);
    if (data_.size() - pos_ < sizeof(T)) fail_at(data_.size(), "unexpected end of file");
    std::uint64_t bits = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) {
      const std::size_t k = big_endian_ ? i : sizeof(T) - 1 - i;
      bits = bits << 8 | static_cast<unsigned char>(data_[pos_ + k]);
    }
    last_ = pos_;
    pos_ += sizeof(T);
    const Bits<sizeof(T)> narrow = static_cast<Bits<sizeof(T)>>(bits);
    T value;
    std::memcpy(&value, &narrow, sizeof(T));
    return value;
  }

  double finite(double v) const {
    if (!std::isfinite(v)) fail("non-finite coordinate");
    return v;
  }
  template <class T>
  double coordinate() { return finite(get<T>()); }

  void skip(std::size_t n) {
    if (data_.size() - pos_ < n) fail_at(data_.size(), "unexpected end of file");
    pos_ += n;
  }

  // Errors name the start of the last value read.
  [[noreturn]] void fail(const std::string& what) const { fail_at(last_, what); }
  [[noreturn]] void fail_at(std::size_t offset, const std::string& what) const {
    throw InputError(display_ + ": byte " + std::to_string(offset), what);
  }

 private:
  string_view data_;
  std::string display_;
  std::size_t pos_;
  std::size_t last_ = 0;
  bool big_endian_;
};

// Appends `value`'s bytes, little-endian (the binary formats faisceau writes).
template <class T>
void put(std::string& out, T value) {
  Bits<sizeof(T)> bits;
  std::memcpy(&bits, &value, sizeof(T));
  for (std::size_t i = 0; i < sizeof(T); ++i) out += static_cast<char>(bits >> (8 * i) & 0xff);
}

// ---------------------------------------------------------------------------
// OBJ

// The statements of the OBJ format (Wavefront's specification, polygonal
// and free-form geometry, grouping, display and rendering attributes).
bool obj_statement(string_view w) {
  static const string_view known[] = {"v", "vt", "vn", "vp", "f", "l", "p", "g", "o", "s", "mg", "usemtl",
                                      "mtllib", "maplib", "usemap", "cstype", "deg", "bmat", "step", "curv",
                                      "curv2", "surf", "parm", "trim", "hole", "scrv", "sp", "end", "con",
                                      "bevel", "c_interp", "d_interp", "lod", "shadow_obj", "trace_obj",
                                      "ctech", "stech", "call", "csh", "fo"};
  for (const string_view k : known)
    if (w == k) return true;
  return false;
}

void read_obj(string_view text, const std::string& display, MeshData& mesh) {
  TextReader in(text, display, '#');
  std::vector<std::uint32_t> face;
  ObjMaterialRefs& refs = mesh.obj_materials;
  std::map<std::string, int, std::less<>> material_index;
  int material = -1;  // the current usemtl's
  for (string_view w = in.first_word(); !w.empty(); w = in.first_word()) {
    if (w == "v") {
      glm::dvec3 p;
      for (int k = 0; k < 3; ++k) p[k] = in.needed_coordinate("3 vertex coordinates");
      mesh.vertices.push_back(p);
    } else if (w == "f") {
      face.clear();
      const long long n = static_cast<long long>(mesh.vertices.size());
      for (string_view c = in.word(); !c.empty(); c = in.word()) {
        const long long i = in.integer(c.substr(0, c.find('/')));  // "v/vt/vn": keep v
        if (i == 0) in.fail("face index 0 (OBJ indices start at 1)");
        const long long index = i > 0 ? i - 1 : n + i;  // negative: relative to the end
        if (index < 0 || index >= n) in.fail(out_of_range(i, mesh.vertices.size()));
        face.push_back(static_cast<std::uint32_t>(index));
      }
      if (face.size() < 3) in.fail("face with fewer than 3 corners");
      mesh.add_face(face);
      if (!refs.materials.empty()) {
        refs.face_material.resize(mesh.face_count() - 1, -1);  // the faces before the first usemtl
        refs.face_material.push_back(material);
      }
    } else if (w == "usemtl") {
      const string_view name = in.rest();
      if (name.empty()) in.fail("usemtl without a material name");
      const auto [it, added] = material_index.emplace(name, int(refs.materials.size()));
      if (added) refs.materials.push_back({std::string(name), in.line()});
      material = it->second;
    } else if (w == "mtllib") {
      for (string_view file = in.word(); !file.empty(); file = in.word())
        refs.libraries.push_back({std::string(file), in.line()});
    }
    // Other statements (vt vn g o l s ...) do not matter here; a word
    // that is none is not OBJ (a text file of another kind).
    else if (!obj_statement(w)) {
      in.fail("not an OBJ statement " + quoted(std::string(w.substr(0, 40))));
    }
  }
}

// ---------------------------------------------------------------------------
// OFF

void read_off_binary(string_view data, const std::string& display, std::size_t start,
                     int extra_floats, MeshData& mesh) {
  ByteReader in(data, display, start, /*big_endian=*/true);
  const std::int32_t nv = in.get<std::int32_t>();
  if (nv < 0) in.fail("negative vertex count");
  const std::int32_t nf = in.get<std::int32_t>();
  if (nf < 0) in.fail("negative face count");
  in.get<std::int32_t>();  // edge count, unused
  for (std::int32_t v = 0; v < nv; ++v) {
    glm::dvec3 p;
    for (int k = 0; k < 3; ++k) p[k] = in.coordinate<float>();
    in.skip(4 * static_cast<std::size_t>(extra_floats));
    mesh.vertices.push_back(p);
  }
  std::vector<std::uint32_t> face;
  for (std::int32_t f = 0; f < nf; ++f) {
    const std::int32_t n = in.get<std::int32_t>();
    if (n < 3) in.fail("face with fewer than 3 corners");
    face.clear();
    for (std::int32_t j = 0; j < n; ++j) {
      const std::int32_t i = in.get<std::int32_t>();
      if (i < 0 || i >= nv) in.fail(out_of_range(i, nv));
      face.push_back(static_cast<std::uint32_t>(i));
    }
    const std::int32_t colours = in.get<std::int32_t>();
    if (colours < 0 || colours > 4) in.fail("bad colour count " + std::to_string(colours));
    in.skip(4 * static_cast<std::size_t>(colours));
    mesh.add_face(face);
  }
}

void read_off(string_view text, const std::string& display, MeshData& mesh) {
  TextReader in(text, display, '#');
  // Header "[ST][C][N]OFF [BINARY]": the prefixes add per-vertex fields.
  const string_view keyword = in.first_word();
  string_view k = keyword;
  int extra_floats = 0;  // per vertex in binary OFF: normal 3, colour 4, texture 2
  if (k.substr(0, 2) == "ST") k.remove_prefix(2), extra_floats += 2;
  if (k.substr(0, 1) == "C") k.remove_prefix(1), extra_floats += 4;
  if (k.substr(0, 1) == "N") k.remove_prefix(1), extra_floats += 3;
  if (k != "OFF") in.fail(keyword.empty() ? "empty file" : "not an OFF header: " + quoted(keyword));

  string_view w = in.word();
  if (w == "BINARY") return read_off_binary(text, display, in.next_offset(), extra_floats, mesh);
  if (w.empty()) w = in.first_word();
  if (w.empty()) in.fail("unexpected end of file (expected vertex and face counts)");
  const long long nv = in.integer(w);
  const long long nf = in.integer(in.needed_word("a face count"));
  if (nv < 0 || nf < 0) in.fail("negative count");
  // Room for the counts, within what the text can hold (a vertex takes 6
  // characters at least, a face 8): a false count costs no memory.
  mesh.vertices.reserve(std::size_t(std::min<long long>(nv, text.size() / 6)));
  mesh.face_offsets.reserve(std::size_t(std::min<long long>(nf, text.size() / 8)) + 1);

  for (long long v = 0; v < nv; ++v) {
    const string_view x = in.first_word();
    if (x.empty()) in.fail(end_of_file(v, nv, "vertices"));
    glm::dvec3 p(in.coordinate(x), 0, 0);
    for (int k = 1; k < 3; ++k) p[k] = in.needed_coordinate("3 vertex coordinates");
    mesh.vertices.push_back(p);  // anything after x y z (normal, colour) is ignored
  }
  std::vector<std::uint32_t> face;
  for (long long f = 0; f < nf; ++f) {
    const string_view first = in.first_word();
    if (first.empty()) in.fail(end_of_file(f, nf, "faces"));
    const long long n = in.integer(first);
    if (n < 3) in.fail("face with fewer than 3 corners");
    face.clear();
    for (long long j = 0; j < n; ++j) {
      const long long i = in.needed_integer("a vertex index");
      if (i < 0 || i >= nv) in.fail(out_of_range(i, nv));
      face.push_back(static_cast<std::uint32_t>(i));
    }  // colour fields after the indices are ignored
    mesh.add_face(face);
  }
}

// ---------------------------------------------------------------------------
// PLY

enum class PlyType { i8, u8, i16, u16, i32, u32, f32, f64 };

std::optional<PlyType> ply_type(string_view name) {
  using T = PlyType;
  static const std::pair<string_view, PlyType> names[] = {
      {"char", T::i8},   {"int8", T::i8},    {"uchar", T::u8},   {"uint8", T::u8},
      {"short", T::i16}, {"int16", T::i16},  {"ushort", T::u16}, {"uint16", T::u16},
      {"int", T::i32},   {"int32", T::i32},  {"uint", T::u32},   {"uint32", T::u32},
      {"float", T::f32}, {"float32", T::f32}, {"double", T::f64}, {"float64", T::f64}};
  for (const auto& [n, t] : names)
    if (name == n) return t;
  return std::nullopt;
}

std::size_t ply_size(PlyType t) {
  static const std::size_t sizes[] = {1, 1, 2, 2, 4, 4, 4, 8};
  return sizes[static_cast<int>(t)];
}

constexpr int kCorners = 3;  // PlyProperty::role of the face index list

struct PlyProperty {
  PlyType type;
  bool list = false;
  PlyType count_type = PlyType::u8;
  int role = -1;  // 0, 1, 2: vertex x, y, z; kCorners: face indices; -1: skipped
};

struct PlyElement {
  std::string name;
  long long count = 0;
  int line = 0;
  std::vector<PlyProperty> properties;
};

struct PlyHeader {
  std::string format;
  std::vector<PlyElement> elements;
  long long vertex_count = 0;
};

PlyHeader read_ply_header(TextReader& in) {
  PlyHeader h;
  if (in.first_word() != "ply" || !in.word().empty()) in.fail("not a PLY file (no 'ply' line)");
  const auto type = [&](string_view w) {
    const std::optional<PlyType> t = ply_type(w);
    if (!t) in.fail("unknown PLY type " + quoted(w));
    return *t;
  };
  for (;;) {
    const string_view w = in.first_word();
    if (w == "end_header") break;
    if (w.empty()) in.fail("unexpected end of file in the header (no end_header)");
    if (w == "format") {
      h.format = in.needed_word("a format");
      if (h.format != "ascii" && h.format != "binary_little_endian" && h.format != "binary_big_endian")
        in.fail("unknown PLY format " + quoted(h.format));
    } else if (w == "element") {
      PlyElement e;
      e.name = in.needed_word("an element name");
      e.count = in.integer(in.needed_word("an element count"));
      e.line = in.line();
      if (e.count < 0) in.fail("negative element count");
      if (e.name == "vertex") h.vertex_count = e.count;
      h.elements.push_back(std::move(e));
    } else if (w == "property") {
      if (h.elements.empty()) in.fail("property before any element");
      PlyElement& e = h.elements.back();
      PlyProperty p;
      string_view t = in.needed_word("a property type");
      p.list = t == "list";
      if (p.list) {
        p.count_type = type(in.needed_word("a list count type"));
        t = in.needed_word("a list item type");
      }
      p.type = type(t);
      const string_view name = in.needed_word("a property name");
      if (e.name == "vertex" && !p.list && name.size() == 1 && name[0] >= 'x' && name[0] <= 'z')
        p.role = name[0] - 'x';
      if (e.name == "face" && p.list && (name == "vertex_indices" || name == "vertex_index"))
        p.role = kCorners;
      for (const PlyProperty& q : e.properties)
        if (q.role == p.role) p.role = -1;  // a repeated property: the first one counts
      e.properties.push_back(p);
    } else if (w != "comment" && w != "obj_info") {
      in.fail("unknown PLY header line " + quoted(w));
    }
  }
  if (h.format.empty()) in.fail("PLY header without a format line");
  const auto has = [](const PlyElement& e, int role) {
    return std::any_of(e.properties.begin(), e.properties.end(),
                       [&](const PlyProperty& p) { return p.role == role; });
  };
  for (const PlyElement& e : h.elements) {
    for (int k = 0; k < 3 && e.name == "vertex"; ++k)
      if (!has(e, k)) in.fail_at(e.line, std::string("vertex element has no '") + char('x' + k) + "' property");
    if (e.name == "face" && !has(e, kCorners))
      in.fail_at(e.line, "face element has no vertex_indices list");
  }
  return h;
}

// ASCII data: one word per value.
struct PlyText {
  TextReader& in;
  string_view next() {
    const string_view w = in.any_word();
    if (w.empty()) in.fail("unexpected end of file");
    return w;
  }
  double coordinate(PlyType) { return in.coordinate(next()); }
  long long integer(PlyType) { return in.integer(next()); }
  void skip(PlyType) { next(); }
  [[noreturn]] void fail(const std::string& what) const { in.fail(what); }
};

// Binary data, either byte order.
struct PlyBinary {
  ByteReader in;
  double value(PlyType t) {
    switch (t) {
      case PlyType::i8: return in.get<std::int8_t>();
      case PlyType::u8: return in.get<std::uint8_t>();
      case PlyType::i16: return in.get<std::int16_t>();
      case PlyType::u16: return in.get<std::uint16_t>();
      case PlyType::i32: return in.get<std::int32_t>();
      case PlyType::u32: return in.get<std::uint32_t>();
      case PlyType::f32: return in.get<float>();
      case PlyType::f64: return in.get<double>();
    }
    return 0;
  }
  double coordinate(PlyType t) { return in.finite(value(t)); }
  long long integer(PlyType t) {
    const double v = value(t);  // exact for every integer type
    if (!(std::abs(v) < 0x1p62) || v != std::floor(v)) in.fail("list count or index is not an integer");
    return static_cast<long long>(v);
  }
  void skip(PlyType t) { in.skip(ply_size(t)); }
  [[noreturn]] void fail(const std::string& what) const { in.fail(what); }
};

template <class Source>
void read_ply_data(Source& in, const PlyHeader& h, MeshData& mesh) {
  std::vector<std::uint32_t> face;
  for (const PlyElement& e : h.elements) {
    // An element without properties holds no data, whatever its count
    // (10^14 of them made the fuzzer's slowest input).
    if (e.properties.empty()) continue;
    for (long long item = 0; item < e.count; ++item) {
      glm::dvec3 p(0);
      for (const PlyProperty& prop : e.properties) {
        if (!prop.list) {
          if (prop.role >= 0) p[prop.role] = in.coordinate(prop.type);
          else in.skip(prop.type);
          continue;
        }
        const long long n = in.integer(prop.count_type);
        if (prop.role != kCorners) {
          if (n < 0) in.fail("negative list length");
          for (long long j = 0; j < n; ++j) in.skip(prop.type);
          continue;
        }
        if (n < 3) in.fail("face with fewer than 3 corners");
        face.clear();
        for (long long j = 0; j < n; ++j) {
          const long long i = in.integer(prop.type);
          if (i < 0 || i >= h.vertex_count) in.fail(out_of_range(i, h.vertex_count));
          face.push_back(static_cast<std::uint32_t>(i));
        }
        mesh.add_face(face);
      }
      if (e.name == "vertex") mesh.vertices.push_back(p);
    }
  }
}

void read_ply(string_view data, const std::string& display, MeshData& mesh) {
  TextReader text(data, display, 0);
  const PlyHeader h = read_ply_header(text);
  if (h.format == "ascii") {
    PlyText in{text};
    read_ply_data(in, h, mesh);
  } else {
    PlyBinary in{ByteReader(data, display, text.next_offset(), h.format == "binary_big_endian")};
    read_ply_data(in, h, mesh);
  }
}

// ---------------------------------------------------------------------------
// STL

void read_stl_ascii(string_view text, const std::string& display, MeshData& mesh) {
  TextReader in(text, display, 0);
  const auto next = [&] {
    const string_view w = in.any_word();
    if (w.empty()) in.fail("unexpected end of file");
    return w;
  };
  const auto expect = [&](const char* word) {
    const string_view w = in.any_word();
    if (w != word) in.fail("expected '" + std::string(word) + "', " + found(w));
  };
  expect("solid");
  string_view w = in.first_word();  // the rest of the "solid" line is a name
  for (;;) {
    if (w == "facet") {
      expect("normal");
      for (int k = 0; k < 3; ++k) next();  // recomputed by whoever needs it
      expect("outer");
      expect("loop");
      const auto n = static_cast<std::uint32_t>(mesh.vertices.size());
      for (int corner = 0; corner < 3; ++corner) {
        expect("vertex");
        glm::dvec3 p;
        for (int k = 0; k < 3; ++k) p[k] = in.coordinate(next());
        mesh.vertices.push_back(p);
      }
      expect("endloop");
      expect("endfacet");
      mesh.add_face({n, n + 1, n + 2});
      w = in.any_word();
    } else if (w == "endsolid") {
      w = in.first_word();  // skips the name; another solid may follow
      if (w.empty()) return;
      if (w != "solid") in.fail("expected 'solid' after 'endsolid', " + found(w));
      w = in.first_word();
    } else {
      in.fail("expected 'facet' or 'endsolid', " + found(w));
    }
  }
}

void read_stl(string_view data, const std::string& display, MeshData& mesh) {
  ByteReader in(data, display, 80, /*big_endian=*/false);
  const std::uint64_t count = data.size() >= 84 ? in.get<std::uint32_t>() : 0;
  const std::uint64_t binary_size = 84 + 50 * count;
  // Many binary files start with "solid" too: the size is the reliable sign,
  // and an ASCII file never holds a NUL byte.
  if (data.size() != binary_size) {
    const std::size_t b = std::min(data.find_first_not_of(" \t\r\n"), data.size());
    const string_view head = data.substr(b, 6);
    if (head.substr(0, 5) == "solid" && (head.size() == 5 || std::isspace(static_cast<unsigned char>(head[5]))) &&
        data.find('\0') == string_view::npos)
      return read_stl_ascii(data, display, mesh);
    if (data.size() < 84)
      in.fail_at(data.size(), "unexpected end of file (not ASCII STL, and binary STL has an 84-byte header)");
    if (data.size() > binary_size)
      in.fail_at(80, std::to_string(count) + " triangles need " + std::to_string(binary_size) +
                         " bytes, the file has " + std::to_string(data.size()));
  }
  for (std::uint64_t t = 0; t < count; ++t) {
    in.skip(12);  // the normal: implied by the vertices
    const auto n = static_cast<std::uint32_t>(mesh.vertices.size());
    for (int corner = 0; corner < 3; ++corner) {
      glm::dvec3 p;
      for (int k = 0; k < 3; ++k) p[k] = in.coordinate<float>();
      mesh.vertices.push_back(p);
    }
    in.skip(2);  // attribute byte count
    mesh.add_face({n, n + 1, n + 2});
  }
}

// ---------------------------------------------------------------------------
// Writers

void append(std::string& out, double v) {
  char buf[32];
  out.append(buf, std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17).ptr);
}

void append_xyz(std::string& out, const char* prefix, const glm::dvec3& p) {
  out += prefix;
  for (int k = 0; k < 3; ++k) {
    if (k > 0) out += ' ';
    append(out, p[k]);
  }
  out += '\n';
}

void append_face(std::string& out, const MeshData& mesh, std::size_t f, std::uint32_t base) {
  for (std::size_t j = mesh.face_offsets[f]; j < mesh.face_offsets[f + 1]; ++j)
    out += ' ' + std::to_string(mesh.corners[j] + base);
  out += '\n';
}

std::string obj_text(const MeshData& mesh) {
  std::string out;
  for (const glm::dvec3& p : mesh.vertices) append_xyz(out, "v ", p);
  for (std::size_t f = 0; f < mesh.face_count(); ++f) out += 'f', append_face(out, mesh, f, 1);
  return out;
}

std::string off_text(const MeshData& mesh) {
  std::string out = "OFF\n" + std::to_string(mesh.vertices.size()) + " " +
                    std::to_string(mesh.face_count()) + " 0\n";
  for (const glm::dvec3& p : mesh.vertices) append_xyz(out, "", p);
  for (std::size_t f = 0; f < mesh.face_count(); ++f)
    out += std::to_string(mesh.face_size(f)), append_face(out, mesh, f, 0);
  return out;
}

bool small_faces(const MeshData& mesh) {
  for (std::size_t f = 0; f < mesh.face_count(); ++f)
    if (mesh.face_size(f) > 255) return false;
  return true;
}

std::string ply_data(const MeshData& mesh, bool binary) {
  const bool small = small_faces(mesh);  // uchar counts only when they fit
  std::string out = std::string("ply\nformat ") + (binary ? "binary_little_endian" : "ascii") +
                    " 1.0\ncomment written by faisceau\nelement vertex " +
                    std::to_string(mesh.vertices.size()) +
                    "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
                    std::to_string(mesh.face_count()) + "\nproperty list " + (small ? "uchar" : "int") +
                    " int vertex_indices\nend_header\n";
  if (!binary) {
    for (const glm::dvec3& p : mesh.vertices) append_xyz(out, "", p);
    for (std::size_t f = 0; f < mesh.face_count(); ++f)
      out += std::to_string(mesh.face_size(f)), append_face(out, mesh, f, 0);
    return out;
  }
  for (const glm::dvec3& p : mesh.vertices)
    for (int k = 0; k < 3; ++k) put(out, p[k]);
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    if (small) put(out, static_cast<std::uint8_t>(mesh.face_size(f)));
    else put(out, static_cast<std::int32_t>(mesh.face_size(f)));
    for (std::size_t j = mesh.face_offsets[f]; j < mesh.face_offsets[f + 1]; ++j)
      put(out, static_cast<std::int32_t>(mesh.corners[j]));
  }
  return out;
}

// Rounds to float32. Through a volatile: GCC 12 at -O2 with -frounding-math
// (a flag CGAL adds) was seen to drop the double -> float -> double trip.
glm::dvec3 to_float32(const glm::dvec3& p) {
  volatile float x = static_cast<float>(p.x), y = static_cast<float>(p.y), z = static_cast<float>(p.z);
  return {x, y, z};
}

std::string stl_data(const MeshData& mesh, bool binary) {
  std::string out = binary ? std::string(80, '\0') : "solid faisceau\n";
  if (binary) {
    out.replace(0, 20, "binary STL, faisceau");  // must not start with "solid"
    put(out, static_cast<std::uint32_t>(mesh.face_count()));
  }
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    if (mesh.face_size(f) != 3) throw std::invalid_argument("STL holds triangles only");
    glm::dvec3 v[3];  // rounded to float, as STL stores them
    for (int k = 0; k < 3; ++k) {
      v[k] = to_float32(mesh.vertices[mesh.corners[mesh.face_offsets[f] + k]]);
      if (!std::isfinite(v[k].x) || !std::isfinite(v[k].y) || !std::isfinite(v[k].z))
        throw std::invalid_argument("STL coordinate beyond float range");
    }
    const glm::dvec3 cross = glm::cross(v[1] - v[0], v[2] - v[0]);
    const double length = glm::length(cross);
    const glm::dvec3 normal = length > 0 ? to_float32(cross / length) : glm::dvec3(0);
    if (binary) {
      for (int k = 0; k < 3; ++k) put(out, static_cast<float>(normal[k]));
      for (const glm::dvec3& p : v)
        for (int k = 0; k < 3; ++k) put(out, static_cast<float>(p[k]));
      put(out, std::uint16_t{0});
    } else {  // 17 digits: the ASCII file reads back as the same floats
      append_xyz(out, "facet normal ", normal);
      out += "  outer loop\n";
      for (const glm::dvec3& p : v) append_xyz(out, "    vertex ", p);
      out += "  endloop\nendfacet\n";
    }
  }
  if (!binary) out += "endsolid faisceau\n";
  return out;
}

std::string extension(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  const std::size_t slash = path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

using MeshReader = void (*)(string_view, const std::string&, MeshData&);

MeshReader reader_for(const std::string& ext) {
  return ext == "obj" ? read_obj : ext == "off" ? read_off : ext == "ply" ? read_ply : ext == "stl" ? read_stl : nullptr;
}

MeshData read_mesh(const std::string& path, const std::string& display_name) {
  const std::string& display = display_name.empty() ? path : display_name;
  const std::string ext = extension(path);
  if (reader_for(ext) == nullptr)
    throw InputError(display, "unknown mesh format " + quoted(ext.empty() ? path : "." + ext) +
                                  " (expected .obj, .off, .ply or .stl)");
  return parse_mesh(read_input_file(path, "file", display), ext, display);
}

std::vector<MtlMaterial> parse_mtl(std::string_view text, const std::string& display) {
  TextReader in(text, display, '#');
  std::vector<MtlMaterial> out;
  for (string_view w = in.first_word(); !w.empty(); w = in.first_word()) {
    if (w == "newmtl") {
      const string_view name = in.rest();
      if (name.empty()) in.fail("newmtl without a material name");
      out.push_back({{std::string(name), in.line()}, std::nullopt});
    } else if (w == "Kd") {
      if (out.empty()) in.fail("Kd before any newmtl");
      const string_view first = in.needed_word("a colour");
      if (first == "spectral" || first == "xyz")
        in.fail("Kd " + std::string(first) + " is not supported (Kd r g b only)");
      glm::dvec3 kd(in.coordinate(first));
      const string_view g = in.word();
      if (!g.empty()) {
        kd.y = in.coordinate(g);
        kd.z = in.needed_coordinate("3 colour components");
      }
      if (std::min({kd.x, kd.y, kd.z}) < 0) in.fail("Kd components must be non-negative");
      out.back().kd = kd;
    }
    // Everything else (Ka Ks Ns d illum map_Kd ...) does not matter here.
  }
  return out;
}

MeshData parse_mesh(std::string_view data, const std::string& format, const std::string& display) {
  const MeshReader read = reader_for(format);
  if (read == nullptr) throw InputError(display, "unknown mesh format " + quoted(format));
  MeshData mesh;
  read(data, display, mesh);
  return mesh;
}

std::string mesh_bytes(const MeshData& mesh, MeshFormat format) {
  for (std::uint32_t c : mesh.corners)
    if (c >= mesh.vertices.size()) throw std::invalid_argument("write_mesh: corner index out of range");
  switch (format) {
    case MeshFormat::obj: return obj_text(mesh);
    case MeshFormat::off: return off_text(mesh);
    case MeshFormat::ply_ascii: return ply_data(mesh, false);
    case MeshFormat::ply_binary: return ply_data(mesh, true);
    case MeshFormat::stl_ascii: return stl_data(mesh, false);
    case MeshFormat::stl_binary: return stl_data(mesh, true);
  }
  return {};
}

void write_mesh(const std::string& path, const MeshData& mesh, MeshFormat format) {
  const std::string data = mesh_bytes(mesh, format);
  write_file_atomically(path, [&](std::ostream& out) { out.write(data.data(), std::streamsize(data.size())); });
}

}  // namespace faisceau
