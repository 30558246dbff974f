#include "geometry/ply_io.h"

#include <algorithm>
#include <bit>
#include <climits>
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>

#include "geometry/mesh_io_common.h"

namespace arapedit::mesh_io_detail {
namespace {

enum class Type { i8, u8, i16, u16, i32, u32, f32, f64 };

bool type_from_name(std::string_view n, Type& t) {
  struct Entry {
    std::string_view name;
    Type type;
  };
  static constexpr Entry table[] = {
      {"char", Type::i8},    {"int8", Type::i8},     {"uchar", Type::u8},    {"uint8", Type::u8},
      {"short", Type::i16},  {"int16", Type::i16},   {"ushort", Type::u16},  {"uint16", Type::u16},
      {"int", Type::i32},    {"int32", Type::i32},   {"uint", Type::u32},    {"uint32", Type::u32},
      {"float", Type::f32},  {"float32", Type::f32}, {"double", Type::f64},  {"float64", Type::f64}};
  for (const Entry& e : table)
    if (e.name == n) {
      t = e.type;
      return true;
    }
  return false;
}

std::size_t type_size(Type t) {
  switch (t) {
    case Type::i8: case Type::u8: return 1;
    case Type::i16: case Type::u16: return 2;
    case Type::i32: case Type::u32: case Type::f32: return 4;
    case Type::f64: return 8;
  }
  return 8;
}

bool is_integer(Type t) { return t != Type::f32 && t != Type::f64; }

std::pair<std::int64_t, std::int64_t> integer_range(Type t) {
  switch (t) {
    case Type::i8: return {-128, 127};
    case Type::u8: return {0, 255};
    case Type::i16: return {-32768, 32767};
    case Type::u16: return {0, 65535};
    case Type::i32: return {INT32_MIN, INT32_MAX};
    case Type::u32: return {0, UINT32_MAX};
    case Type::f32: case Type::f64: break;
  }
  return {INT64_MIN, INT64_MAX};
}

/// The PLY spelling of `t` for messages (the short names: uchar, int, ...).
std::string type_name(Type t) {
  switch (t) {
    case Type::i8: return "char";
    case Type::u8: return "uchar";
    case Type::i16: return "short";
    case Type::u16: return "ushort";
    case Type::i32: return "int";
    case Type::u32: return "uint";
    case Type::f32: return "float";
    case Type::f64: return "double";
  }
  return "double";
}

struct Property {
  std::string name;
  Type type = Type::f32;
  bool is_list = false;
  Type count_type = Type::u8;
  std::size_t line = 0;  // of its header declaration
};

struct Element {
  std::string name;
  std::int64_t count = 0;
  std::size_t line = 0;
  std::vector<Property> props;
};

enum class Encoding { ascii, binary_le, binary_be };

/// Pulls values from the data section, ASCII or binary, and knows where it is for messages.
class ValueReader {
 public:
  ValueReader(const std::string& file, Encoding enc, const char* begin, const char* end,
              std::size_t line, const char* data_start)
      : file_(file), enc_(enc), p_(begin), end_(end), line_(line), start_(data_start), element_start_(begin) {}

  /// Names the element instance about to be read; binary messages give its start offset.
  void set_context(const char* element, std::int64_t index) {
    element_ = element;
    index_ = index;
    element_start_ = p_;
    values_in_element_ = 0;
  }

  /// ASCII: the element read must have been its line's last value. One value too many on a
  /// line would be read as the next element's first, shifting every value after it.
  void end_element() {
    if (enc_ != Encoding::ascii) return;
    while (p_ < end_ && is_space(*p_) && *p_ != '\r' && *p_ != '\n') ++p_;
    if (p_ < end_ && *p_ != '\n' && *p_ != '\r')
      fail_here("more values on the line than the header's " + std::string(element_) + " properties take (" +
                std::to_string(values_in_element_) + " read)");
  }

  [[noreturn]] void fail_here(const std::string& what) const {
    std::string where = std::string(element_) + " " + std::to_string(index_);
    if (enc_ == Encoding::ascii) fail(file_, line_, where + ": " + what);
    fail(file_, 0, where + " (byte offset " + std::to_string(element_start_ - start_) + "): " + what);
  }

  /// Reads one value. `finite` rejects NaN/Inf (coordinates); integer types must be integral,
  /// and with `in_range` (list counts, indices, kept values) within their declared type.
  double read(Type t, bool finite, bool in_range = true) {
    if (enc_ == Encoding::ascii) return read_ascii(t, finite, in_range);
    const std::size_t n = type_size(t);
    if (static_cast<std::size_t>(end_ - p_) < n)
      fail_here("truncated: the binary data ends inside this " + std::string(element_));
    unsigned char b[8];
    std::memcpy(b, p_, n);
    const bool swap = (enc_ == Encoding::binary_le) != (std::endian::native == std::endian::little);
    if (swap) std::reverse(b, b + n);
    double v = 0;
    switch (t) {
      case Type::i8: { std::int8_t x; std::memcpy(&x, b, 1); v = x; break; }
      case Type::u8: { std::uint8_t x; std::memcpy(&x, b, 1); v = x; break; }
      case Type::i16: { std::int16_t x; std::memcpy(&x, b, 2); v = x; break; }
      case Type::u16: { std::uint16_t x; std::memcpy(&x, b, 2); v = x; break; }
      case Type::i32: { std::int32_t x; std::memcpy(&x, b, 4); v = x; break; }
      case Type::u32: { std::uint32_t x; std::memcpy(&x, b, 4); v = x; break; }
      case Type::f32: { float x; std::memcpy(&x, b, 4); v = x; break; }
      case Type::f64: { double x; std::memcpy(&x, b, 8); v = x; break; }
    }
    if (finite && !std::isfinite(v)) {
      fail_here("value is not finite (NaN or Inf)");
    }
    p_ += n;
    return v;
  }

  [[nodiscard]] std::size_t bytes_left() const { return static_cast<std::size_t>(end_ - p_); }

  /// What is left after the last element: trailing tokens (ASCII) or bytes (binary).
  std::size_t trailing() {
    if (enc_ != Encoding::ascii) return bytes_left();
    std::size_t n = 0;
    std::string_view t;
    values_in_element_ = 0;  // tokens past the elements may span lines
    while (next_token(t)) ++n;
    return n;
  }

 private:
  bool next_token(std::string_view& tok) {
    for (;;) {
      while (p_ < end_ && is_space(*p_) && *p_ != '\r') ++p_;
      if (p_ >= end_) return false;
      if (*p_ == '\n' || *p_ == '\r') {
        // ASCII PLY has one element a line: a line that ends short is that line's error, not
        // the next line's (its first value would be taken as this element's last).
        if (values_in_element_ > 0)
          fail_here("the line ends after " + std::to_string(values_in_element_) + " value(s): the header's " +
                    std::string(element_) + " properties need more");
        if (*p_ == '\r' && p_ + 1 < end_ && p_[1] == '\n') ++p_;
        ++p_;
        ++line_;
        continue;
      }
      const char* s = p_;
      while (p_ < end_ && !is_space(*p_) && *p_ != '\n') ++p_;
      tok = std::string_view(s, static_cast<std::size_t>(p_ - s));
      return true;
    }
  }

  double read_ascii(Type t, bool finite, bool in_range) {
    std::string_view tok;
    if (!next_token(tok)) fail_here(std::string("truncated: the file ends inside this ") + element_);
    ++values_in_element_;
    if (std::memchr(tok.data(), '\0', tok.size())) fail_here("NUL byte in ASCII PLY data (binary garbage?)");
    if (is_integer(t)) {
      std::int64_t x = 0;
      if (!parse_int(tok, x)) fail_here("expected an integer, found '" + printable(tok) + "'");
      // As binary could not hold it: a uchar of 300 is a header that does not describe the
      // data, not a value to take (a list count of 300 had been read as one, "truncated").
      if (const auto [low, high] = integer_range(t); in_range && (x < low || x > high))
        fail_here("value " + std::to_string(x) + " does not fit the header's " + type_name(t) + " [" +
                  std::to_string(low) + ", " + std::to_string(high) + "]");
      return static_cast<double>(x);
    }
    double v = 0;
    NumberStatus st = parse_double(tok, v);
    if (st == NumberStatus::not_a_number) fail_here("non-numeric token '" + printable(tok) + "'");
    if (st == NumberStatus::not_finite) {
      if (finite) fail_here("value '" + printable(tok) + "' is not finite (NaN or Inf)");
      v = 0;
    }
    return v;
  }

  const std::string& file_;
  Encoding enc_;
  const char* p_;
  const char* end_;
  std::size_t line_;
  const char* start_;
  const char* element_ = "header";
  const char* element_start_;
  std::int64_t index_ = 0;
  int values_in_element_ = 0;  // ASCII: read since set_context
};

// The property read for a value that goes by `names` (aliases), or -1. Two of them (a name
// declared twice, or "red" beside "diffuse_red") would have one column read and the other
// ignored, and which one the file meant is not knowable: an error naming both lines. Properties
// this reader does not read may repeat.
int find_prop(const std::string& file, const Element& e, std::initializer_list<std::string_view> names) {
  int found = -1;
  for (std::size_t i = 0; i < e.props.size(); ++i) {
    if (std::find(names.begin(), names.end(), e.props[i].name) == names.end()) continue;
    if (found >= 0) {
      const Property& first = e.props[static_cast<std::size_t>(found)];
      fail(file, e.props[i].line,
           "element '" + printable(e.name) + "' declares property '" + printable(e.props[i].name) + "' beside '" +
               printable(first.name) + "' (line " + std::to_string(first.line) + "): which one to read is ambiguous");
    }
    found = static_cast<int>(i);
  }
  return found;
}

}  // namespace

Mesh read_ply(const std::string& file, std::string_view data, MeshReadReport* report) {
  if (is_blank(data)) fail(file, 0, "empty file (expected a PLY header)");
  LineCursor cursor(data.data(), data.data() + data.size());
  std::string_view line;
  cursor.next(line);
  {
    Tokens t(line);
    std::string_view magic;
    if (!t.next(magic) || magic != "ply" || !is_blank(t.rest()))
      fail(file, 1, "not a PLY file: the first line must be 'ply', found '" + printable(line) + "'");
  }

  Encoding enc = Encoding::ascii;
  bool have_format = false, have_end = false;
  std::vector<Element> elements;
  while (cursor.next(line)) {
    const std::size_t ln = cursor.line_number();
    if (std::memchr(line.data(), '\0', line.size())) fail(file, ln, "NUL byte in the PLY header");
    Tokens t(line);
    std::string_view kw;
    if (!t.next(kw)) continue;
    if (kw == "comment" || kw == "obj_info") continue;
    if (kw == "end_header") {
      have_end = true;
      break;
    }
    std::vector<std::string_view> args;
    std::string_view a;
    while (t.next(a)) args.push_back(a);
    if (kw == "format") {
      if (args.size() != 2)
        fail(file, ln, "expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      if (args[0] == "ascii") enc = Encoding::ascii;
      else if (args[0] == "binary_little_endian") enc = Encoding::binary_le;
      else if (args[0] == "binary_big_endian") enc = Encoding::binary_be;
      else fail(file, ln, "unknown PLY format '" + printable(args[0]) + "'");
      if (args[1] != "1.0") fail(file, ln, "unsupported PLY version '" + printable(args[1]) + "'");
      have_format = true;
    } else if (kw == "element") {
      Element e;
      if (args.size() != 2 || !parse_int(args[1], e.count) || e.count < 0)
        fail(file, ln, "expected 'element <name> <count>' with a non-negative integer count");
      e.name = std::string(args[0]);
      e.line = ln;
      if (e.name == "vertex" || e.name == "face")  // other elements are skipped, repeats and all
        for (const Element& earlier : elements)
          if (earlier.name == e.name)
            fail(file, ln, "a second '" + e.name + "' element (the first is on line " + std::to_string(earlier.line) +
                               "): which one holds the mesh is ambiguous");
      elements.push_back(std::move(e));
    } else if (kw == "property") {
      if (elements.empty()) fail(file, ln, "'property' before any 'element'");
      Property p;
      if (!args.empty() && args[0] == "list") {
        if (args.size() != 4 || !type_from_name(args[1], p.count_type) || !type_from_name(args[2], p.type))
          fail(file, ln, "expected 'property list <count type> <item type> <name>'");
        if (!is_integer(p.count_type)) fail(file, ln, "a list count type must be an integer type");
        p.is_list = true;
        p.name = std::string(args[3]);
      } else {
        if (args.size() != 2 || !type_from_name(args[0], p.type))
          fail(file, ln, "expected 'property <type> <name>' with a known type, found '" + printable(line) + "'");
        p.name = std::string(args[1]);
      }
      p.line = ln;
      elements.back().props.push_back(std::move(p));
    } else {
      fail(file, ln, "unknown PLY header keyword '" + printable(kw) + "'");
    }
  }
  if (!have_end) fail(file, cursor.line_number(), "truncated: the PLY header has no 'end_header'");
  if (!have_format) fail(file, 0, "the PLY header has no 'format' line");

  const Element* ve = nullptr;
  const Element* fe = nullptr;
  for (const Element& e : elements) {
    if (e.name == "vertex" && !ve) ve = &e;
    if (e.name == "face" && !fe) fe = &e;
  }
  if (!ve || ve->count == 0) fail(file, 0, "no vertices: the PLY has no (or an empty) 'vertex' element");
  if (!fe || fe->count == 0) fail(file, 0, "no faces: the PLY has no (or an empty) 'face' element");
  if (ve->count > INT_MAX || fe->count > INT_MAX)
    fail(file, 0, "more than 2^31-1 vertices or faces");
  const int ix = find_prop(file, *ve, {"x"}), iy = find_prop(file, *ve, {"y"}), iz = find_prop(file, *ve, {"z"});
  if (ix < 0 || iy < 0 || iz < 0) fail(file, ve->line, "the vertex element lacks an x, y or z property");
  const int ir = find_prop(file, *ve, {"red", "diffuse_red"}), ig = find_prop(file, *ve, {"green", "diffuse_green"}),
            ib = find_prop(file, *ve, {"blue", "diffuse_blue"});
  const int inx = find_prop(file, *ve, {"nx"}), iny = find_prop(file, *ve, {"ny"}), inz = find_prop(file, *ve, {"nz"});
  const int iu = find_prop(file, *ve, {"u", "s", "texture_u", "texture_s"});
  const int iv = find_prop(file, *ve, {"v", "t", "texture_v", "texture_t"});
  const int ifl = find_prop(file, *fe, {"vertex_indices", "vertex_index"});
  if (ifl < 0 || !fe->props[static_cast<std::size_t>(ifl)].is_list)
    fail(file, fe->line, "the face element lacks a 'vertex_indices' list property");
  for (int i : {ix, iy, iz, ir, ig, ib, inx, iny, inz, iu, iv})
    if (i >= 0 && ve->props[static_cast<std::size_t>(i)].is_list)
      fail(file, ve->line, "vertex property '" + ve->props[static_cast<std::size_t>(i)].name +
                               "' is a list; a scalar is expected");
  const bool colors = ir >= 0 && ig >= 0 && ib >= 0;
  const bool normals = inx >= 0 && iny >= 0 && inz >= 0;
  const bool uvs = iu >= 0 && iv >= 0;

  // Fail fast on counts the file cannot hold, before any allocation: every property takes
  // at least its size in binary, or 2 bytes ("0 ") in ASCII.
  const std::size_t header_lines = cursor.line_number();
  const char* data_start = cursor.position();
  {
    std::uint64_t left = cursor.bytes_left() + 1;
    for (const Element& e : elements) {
      std::uint64_t per = 0;
      for (const Property& p : e.props)
        per += enc == Encoding::ascii ? 2 : type_size(p.is_list ? p.count_type : p.type);
      if (per == 0) continue;
      if (static_cast<std::uint64_t>(e.count) > left / per)
        fail(file, e.line,
             "truncated: the header declares " + std::to_string(e.count) + " '" + e.name +
                 "' elements, which need at least " + std::to_string(per) + " bytes each, but only " +
                 std::to_string(cursor.bytes_left()) + " bytes of data follow");
      left -= static_cast<std::uint64_t>(e.count) * per;
    }
  }

  MeshBuilder b;
  const auto nv = static_cast<std::size_t>(ve->count);
  const std::int64_t nvi = ve->count;
  ValueReader r(file, enc, data_start, data.data() + data.size(), header_lines + 1, data_start);
  std::vector<double> scalars;
  std::vector<int> poly;
  bool color_is_integer = colors && is_integer(ve->props[static_cast<std::size_t>(ir)].type);
  std::size_t clamped = 0;
  for (const Element& e : elements) {
    // An element without properties holds no data, whatever its count: nothing to read (its
    // count is unbounded by the file size, so looping over it could take forever).
    if (e.props.empty()) continue;
    const bool is_v = &e == ve, is_f = &e == fe;
    if (is_v) {
      b.positions.reserve(3 * nv);  // bounded by the file size above
      if (colors) b.colors.reserve(3 * nv);
    }
    scalars.assign(e.props.size(), 0.0);
    // Vertex properties we keep must be finite (and, in ASCII, within their type); others are
    // skipped whatever they hold.
    std::vector<char> used(e.props.size(), 0);
    if (is_v) {
      for (int c : {ix, iy, iz}) used[static_cast<std::size_t>(c)] = 1;
      if (colors) for (int c : {ir, ig, ib}) used[static_cast<std::size_t>(c)] = 1;
      if (normals) for (int c : {inx, iny, inz}) used[static_cast<std::size_t>(c)] = 1;
      if (uvs) for (int c : {iu, iv}) used[static_cast<std::size_t>(c)] = 1;
    }
    for (std::int64_t i = 0; i < e.count; ++i) {
      r.set_context(e.name.c_str(), i);
      for (std::size_t k = 0; k < e.props.size(); ++k) {
        const Property& p = e.props[k];
        if (!p.is_list) {
          scalars[k] = r.read(p.type, is_v && used[k], is_v && used[k]);
          continue;
        }
        const double cd = r.read(p.count_type, false);
        if (cd < 0) r.fail_here("negative list length " + std::to_string(static_cast<long long>(cd)));
        const auto count = static_cast<std::uint64_t>(cd);
        const std::uint64_t min_bytes = count * (enc == Encoding::ascii ? 2 : type_size(p.type));
        if (min_bytes > r.bytes_left() + 1)
          r.fail_here("truncated: a list of " + std::to_string(count) + " items does not fit in the " +
                      std::to_string(r.bytes_left()) + " bytes left");
        const bool indices = is_f && static_cast<int>(k) == ifl;
        if (indices) {
          if (count < 3)
            r.fail_here("face has " + std::to_string(count) + " vertices (a face needs at least 3)");
          poly.clear();
        }
        for (std::uint64_t j = 0; j < count; ++j) {
          const double x = r.read(p.type, indices, indices);
          if (!indices) continue;
          // Checked as a double: casting 1e30 (or NaN) to an integer would be undefined.
          if (x != std::floor(x)) r.fail_here("vertex index " + std::to_string(x) + " is not an integer");
          if (x < 0.0 || x >= static_cast<double>(nvi)) {
            std::string shown;
            append_double(shown, x);
            r.fail_here("face index " + shown + " out of range [0, " + std::to_string(nvi) + ")");
          }
          const auto idx = static_cast<std::int64_t>(x);
          poly.push_back(static_cast<int>(idx));
        }
        if (indices) b.add_polygon(poly.data(), nullptr, nullptr, poly.size());
      }
      r.end_element();
      if (is_v) {
        b.positions.insert(b.positions.end(), {scalars[static_cast<std::size_t>(ix)],
                                               scalars[static_cast<std::size_t>(iy)],
                                               scalars[static_cast<std::size_t>(iz)]});
        if (colors)
          for (int c : {ir, ig, ib}) {
            double v = scalars[static_cast<std::size_t>(c)] / (color_is_integer ? 255.0 : 1.0);
            if (v < 0.0 || v > 1.0) ++clamped;
            b.colors.push_back(std::clamp(v, 0.0, 1.0));
          }
        if (normals)
          for (int c : {inx, iny, inz}) b.normals.push_back(scalars[static_cast<std::size_t>(c)]);
        if (uvs)
          for (int c : {iu, iv}) b.uvs.push_back(scalars[static_cast<std::size_t>(c)]);
      }
    }
  }
  if (normals) b.tri_normal = b.tris;
  if (uvs) b.tri_uv = b.tris;
  if (clamped > 0)
    b.warnings.push_back("clamped " + std::to_string(clamped) + " vertex colour components outside 0..1");
  if (std::size_t extra = r.trailing(); extra > 0)
    b.warnings.push_back("ignored " + std::to_string(extra) +
                         (enc == Encoding::ascii ? " token(s)" : " byte(s)") + " after the last element");
  return b.build(file, report);
}

namespace {
template <typename T>
void put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if constexpr (std::endian::native != std::endian::little) std::reverse(b, b + sizeof(T));
  out.append(b, sizeof(T));
}
}  // namespace

void write_ply(std::FILE* f, const Mesh& mesh, const std::string& file) {
  const Eigen::Index nv = mesh.V.rows();
  const bool colors = mesh.vertex_colors.rows() == nv && nv > 0;
  // Per-vertex attributes only: PLY has no separate UV/normal indexing.
  const bool normals = indexed_by_vertex(mesh, mesh.N, mesh.F_normal);
  const bool uvs = indexed_by_vertex(mesh, mesh.UV, mesh.F_uv);
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment written by arapedit\nelement vertex ";
  append_int(out, nv);
  out += "\nproperty double x\nproperty double y\nproperty double z\n";
  if (normals) out += "property double nx\nproperty double ny\nproperty double nz\n";
  if (uvs) out += "property double u\nproperty double v\n";
  if (colors) out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out += "element face ";
  append_int(out, mesh.F.rows());
  out += "\nproperty list uchar int vertex_indices\nend_header\n";
  for (Eigen::Index i = 0; i < nv; ++i) {
    for (int k = 0; k < 3; ++k) put(out, mesh.V(i, k));
    if (normals)
      for (int k = 0; k < 3; ++k) put(out, mesh.N(i, k));
    if (uvs)
      for (int k = 0; k < 2; ++k) put(out, mesh.UV(i, k));
    if (colors)
      for (int k = 0; k < 3; ++k)
        put(out, static_cast<std::uint8_t>(std::lround(std::clamp(mesh.vertex_colors(i, k), 0.0, 1.0) * 255.0)));
    flush_chunk(f, out, file);
  }
  for (Eigen::Index t = 0; t < mesh.F.rows(); ++t) {
    put(out, std::uint8_t{3});
    for (int k = 0; k < 3; ++k) put(out, static_cast<std::int32_t>(mesh.F(t, k)));
    flush_chunk(f, out, file);
  }
  flush_chunk(f, out, file, true);
}

}  // namespace arapedit::mesh_io_detail
