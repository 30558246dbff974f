#pragma once
// Internal helpers shared by the OBJ, OFF and PLY readers and writers (not installed API):
// whole-file reading, a line cursor, error
// formatting "<file>:<line>: <what>", and MeshBuilder, which turns parsed polygons into a
// Mesh (fan triangulation, degenerate-face dropping, warnings).
// Thread-safety: everything here is reentrant; no shared state.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/mesh.h"
#include "geometry/mesh_io.h"
#include "geometry/number_parsing.h"

namespace arapedit::mesh_io_detail {

using arapedit::printable;  // geometry/number_parsing.h

/// Whether an attribute's corner indices `faces` are the triangles themselves, one value per
/// vertex: the only form PLY stores (write_ply keeps it, what_write_mesh_drops says the rest).
/// (Eigen's == on matrices of different sizes is undefined: the row counts are compared first.)
template <class Values>
bool indexed_by_vertex(const Mesh& mesh, const Values& values, const Eigen::MatrixX3i& faces) {
  return values.rows() == mesh.V.rows() && faces.rows() == mesh.F.rows() && faces == mesh.F;
}

/// \throw InvalidInputError "<file>:<line>: <what>" (line 0 omits the line).
[[noreturn]] void fail(const std::string& file, std::size_t line, const std::string& what);

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f' || c == '\r'; }

/// Splits a buffer into lines on "\n", "\r\n" or a lone "\r" (as tinyobjloader does), keeping
/// 1-based line numbers for messages.
class LineCursor {
 public:
  LineCursor(const char* begin, const char* end) : p_(begin), end_(end) {}
  /// Next raw line (without its terminator); false at the end of the buffer.
  bool next(std::string_view& line);
  [[nodiscard]] std::size_t line_number() const { return line_; }
  [[nodiscard]] const char* position() const { return p_; }
  [[nodiscard]] std::size_t bytes_left() const { return static_cast<std::size_t>(end_ - p_); }

 private:
  const char* p_;
  const char* end_;
  std::size_t line_ = 0;
};

/// Whitespace tokenizer over one line.
class Tokens {
 public:
  explicit Tokens(std::string_view line) : s_(line) {}
  bool next(std::string_view& token) {
    while (i_ < s_.size() && is_space(s_[i_])) ++i_;
    if (i_ >= s_.size()) return false;
    std::size_t start = i_;
    while (i_ < s_.size() && !is_space(s_[i_])) ++i_;
    token = s_.substr(start, i_ - start);
    return true;
  }
  [[nodiscard]] std::string_view rest() const { return s_.substr(i_); }

 private:
  std::string_view s_;
  std::size_t i_ = 0;
};

/// Cuts a line at the first '#'.
inline std::string_view strip_comment(std::string_view line) {
  std::size_t hash = line.find('#');
  return hash == std::string_view::npos ? line : line.substr(0, hash);
}

/// True when the text has nothing but whitespace (newlines included).
bool is_blank(std::string_view line);

/// Collects vertices and polygons, then builds the Mesh. Faces are fan-triangulated
/// (v0, vi, vi+1), which is deterministic and exact for the convex quads of real files.
/// Triangles with a repeated vertex index are dropped with a warning (they carry no area and
/// would give the solver zero-length edges); the rest keep file order.
struct MeshBuilder {
  std::vector<double> positions;  ///< 3 per vertex
  std::vector<double> colors;     ///< 3 per vertex in [0,1], or empty
  std::vector<double> uvs;        ///< 2 per texture coordinate
  std::vector<double> normals;    ///< 3 per normal
  std::vector<int> tris;          ///< 3 per triangle, into positions
  std::vector<int> tri_uv;        ///< 3 per triangle into uvs, or empty
  std::vector<int> tri_normal;    ///< 3 per triangle into normals, or empty
  std::size_t polygons_triangulated = 0;
  std::vector<std::string> warnings;

  /// Adds a polygon of n >= 3 corners (uv/normal pointers may be null).
  void add_polygon(const int* v, const int* uv, const int* n, std::size_t count);

  /// \throw InvalidInputError "<file>: no vertices" / "<file>: no faces ...".
  Mesh build(const std::string& file, MeshReadReport* report);
};

/// Appends the shortest decimal form of x that reads back exactly (std::to_chars).
inline void append_double(std::string& out, double x) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof(buf), x);
  out.append(buf, r.ptr);
}
inline void append_int(std::string& out, long long x) {
  char buf[24];
  auto r = std::to_chars(buf, buf + sizeof(buf), x);
  out.append(buf, r.ptr);
}

/// Writes out to f and clears it once it grows past a chunk; `force` flushes everything.
/// \throw IOError when fwrite fails (e.g. disk full), naming `file`.
void flush_chunk(std::FILE* f, std::string& out, const std::string& file, bool force = false);

}  // namespace arapedit::mesh_io_detail
