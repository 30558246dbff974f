#include "geometry/off_io.h"

#include <algorithm>
#include <climits>
#include <cmath>

#include "geometry/mesh_io_common.h"

namespace arapedit::mesh_io_detail {
namespace {

/// Next line with content after comments are cut; false at the end of the data.
bool next_significant(LineCursor& cursor, std::string_view& line) {
  std::string_view raw;
  while (cursor.next(raw)) {
    std::string_view s = strip_comment(raw);
    if (!is_blank(s)) {
      line = s;
      return true;
    }
  }
  return false;
}

bool is_count(std::string_view t) {
  std::int64_t x = 0;
  return parse_int(t, x);
}

struct Header {
  bool st = false, color = false, normal = false;
};

}  // namespace

Mesh read_off(const std::string& file, std::string_view data, MeshReadReport* report) {
  if (is_blank(data)) fail(file, 0, "empty file (expected an OFF header)");
  LineCursor cursor(data.data(), data.data() + data.size());
  std::string_view line;
  if (!next_significant(cursor, line)) fail(file, 0, "no OFF header (the file has only comments)");

  Header h;
  Tokens tokens(line);
  std::string_view tok;
  tokens.next(tok);
  std::string_view count_source;  // where the counts start
  if (is_count(tok)) {
    count_source = line;  // headerless OFF: the counts come first
  } else {
    std::string_view k = tok;
    if (k.substr(0, 2) == "ST") { h.st = true; k.remove_prefix(2); }
    if (!k.empty() && k[0] == 'C') { h.color = true; k.remove_prefix(1); }
    if (!k.empty() && k[0] == 'N') { h.normal = true; k.remove_prefix(1); }
    if (!k.empty() && (k[0] == '4' || k[0] == 'n') && k.substr(1).ends_with("OFF"))
      fail(file, cursor.line_number(),
           "'" + printable(tok) + "' (4D or n-dimensional vertices) is not supported");
    if (k != "OFF")
      fail(file, cursor.line_number(),
           "not an OFF file: expected a header like OFF, COFF, NOFF or STOFF, found '" +
               printable(tok) + "'");
    count_source = tokens.rest();
    Tokens peek(count_source);
    std::string_view first;
    if (peek.next(first) && first == "BINARY")
      fail(file, cursor.line_number(), "binary OFF is not supported (only ASCII OFF)");
    if (is_blank(count_source)) {
      if (!next_significant(cursor, count_source))
        fail(file, cursor.line_number(), "truncated: the header has no vertex and face counts");
    }
  }

  // Counts: vertices, faces, and an edge count that some writers fill in and we ignore.
  std::int64_t counts[3] = {0, 0, 0};
  int num_counts = 0;
  {
    Tokens ct(count_source);
    std::string_view t;
    while (ct.next(t)) {
      if (num_counts == 3)
        fail(file, cursor.line_number(), "expected 'vertices faces edges' counts, found an extra token '" +
                                             printable(t) + "'");
      if (!parse_int(t, counts[num_counts]))
        fail(file, cursor.line_number(),
             "expected integer vertex/face/edge counts, found '" + printable(t) + "'");
      ++num_counts;
    }
  }
  const std::size_t header_line = cursor.line_number();
  if (num_counts < 2)
    fail(file, header_line, "expected 'vertices faces edges' counts after the header");
  const std::int64_t nv = counts[0], nf = counts[1];
  if (nv < 0 || nf < 0 || counts[2] < 0) fail(file, header_line, "negative count in the header");
  if (nv > INT_MAX || nf > INT_MAX)
    fail(file, header_line, "header declares more than 2^31-1 vertices or faces");
  if (nv == 0) fail(file, header_line, "no vertices: the header declares 0 vertices");
  if (nf == 0) fail(file, header_line, "no faces: the header declares 0 faces");
  // Fail fast on absurd counts before reserving anything. Every vertex or face needs a line
  // of at least 2 bytes; a looser bound than the real one ("0 0 0\n" is 6) so that slightly
  // wrong files still get the precise message below. Reservations are capped by what the
  // remaining bytes can hold, so a lying header never allocates more than ~4x the file size.
  const std::size_t left = cursor.bytes_left();
  const auto min_bytes = static_cast<std::uint64_t>(nv + nf) * 2 - 1;
  if (min_bytes > left)
    fail(file, header_line,
         "truncated: the header declares " + std::to_string(nv) + " vertices and " +
             std::to_string(nf) + " faces, but only " + std::to_string(left) +
             " bytes follow (at least " + std::to_string(min_bytes) + " needed)");

  MeshBuilder b;
  const auto nvs = std::min(static_cast<std::size_t>(nv), left / 6);
  b.positions.reserve(3 * nvs);
  if (h.color) b.colors.reserve(3 * nvs);
  if (h.normal) b.normals.reserve(3 * nvs);
  if (h.st) b.uvs.reserve(2 * nvs);

  const int base = 3 + (h.normal ? 3 : 0) + (h.st ? 2 : 0);
  double values[16];
  double max_color = 0;
  bool integer_colors = true;  // every colour component written as an integer
  std::int64_t lines_with_extra_values = 0;  // 3-4 values past what the header declares
  for (std::int64_t i = 0; i < nv; ++i) {
    if (!next_significant(cursor, line))
      fail(file, cursor.line_number(),
           "truncated: expected " + std::to_string(nv) + " vertices, found " + std::to_string(i));
    Tokens vt(line);
    int n = 0;
    std::string_view t;
    const int wanted = h.color ? base + 4 : base;
    unsigned integer_tokens = 0;  // bit k: token k is written as an integer
    while (n < wanted && vt.next(t)) {
      if (t.find_first_not_of("+-0123456789") == std::string_view::npos) integer_tokens |= 1u << n;
      NumberStatus st = parse_double(t, values[n]);
      if (st == NumberStatus::not_a_number)
        fail(file, cursor.line_number(),
             "vertex " + std::to_string(i) + ": non-numeric token '" + printable(t) + "'");
      if (st == NumberStatus::not_finite)
        fail(file, cursor.line_number(),
             "vertex " + std::to_string(i) + ": coordinate '" + printable(t) + "' is not finite (NaN or Inf)");
      ++n;
    }
    // Values past the declared ones (colours or texture coordinates the header does not
    // announce) are ignored with a warning, unless the line reads as a face line: "k i1 .. ik",
    // integers, the first one counting the rest. That is a header whose vertex count is too
    // large, which would otherwise swallow faces silently.
    int extra = 0;
    for (std::string_view more; vt.next(more);) ++extra;
    if (extra > 0) {
      Tokens all(line);
      std::vector<double> v;
      bool integers = true;
      for (std::string_view tok; all.next(tok);) {
        double x = 0.0;
        integers = integers && parse_double(tok, x) == NumberStatus::ok && x == std::floor(x);
        v.push_back(x);
      }
      const bool face_like = integers && v[0] >= 3 && v[0] == static_cast<double>(v.size() - 1);
      if (face_like)
        fail(file, cursor.line_number(),
             "vertex " + std::to_string(i) + ": this line reads as a face of " + std::to_string(v.size() - 1) +
                 " vertices: is the header's vertex count (" + std::to_string(nv) + ") too large?");
      ++lines_with_extra_values;
    }
    const int ncolor = h.color ? n - base : 0;
    if (n < base || (h.color && ncolor != 3 && ncolor != 4))
      fail(file, cursor.line_number(),
           "vertex " + std::to_string(i) + ": expected x y z" + (h.normal ? " nx ny nz" : "") +
               (h.color ? " r g b [a]" : "") + (h.st ? " s t" : "") + ", found " +
               std::to_string(n) + " values");
    b.positions.insert(b.positions.end(), values, values + 3);
    int at = 3;
    if (h.normal) {
      b.normals.insert(b.normals.end(), values + at, values + at + 3);
      at += 3;
    }
    if (h.color) {
      for (int k = 0; k < ncolor; ++k) {
        max_color = std::max(max_color, values[at + k]);
        integer_colors = integer_colors && (integer_tokens >> (at + k) & 1u);
      }
      b.colors.insert(b.colors.end(), values + at, values + at + 3);
      at += ncolor;
    }
    if (h.st) b.uvs.insert(b.uvs.end(), values + at, values + at + 2);
  }
  if (lines_with_extra_values > 0)
    b.warnings.push_back("ignored values past the ones the header declares on " +
                         std::to_string(lines_with_extra_values) + " vertex lines");
  if (h.color) {
    // Geomview's rule: integers are 0..255, floats 0..1 (so "1 1 1 255" is near black). Floats
    // above 1, alpha included, are read as 0..255 too: no 0..1 file has them.
    // Divide (not multiply by 1/255) so k/255 reads back exactly what the writer rounds from.
    const double divisor = integer_colors || max_color > 1.0 ? 255.0 : 1.0;
    std::size_t clamped = 0;
    for (double& c : b.colors) {
      double s = c / divisor;
      if (s < 0.0 || s > 1.0) ++clamped;
      c = std::clamp(s, 0.0, 1.0);
    }
    if (clamped > 0)
      b.warnings.push_back("clamped " + std::to_string(clamped) +
                           " vertex colour components outside 0..255 / 0..1");
  }

  std::vector<int> poly;
  std::int64_t faces_with_extra_values = 0;
  std::size_t first_face_with_extra_values = 0;
  b.tris.reserve(3 * std::min(static_cast<std::size_t>(nf), cursor.bytes_left() / 8));
  for (std::int64_t f = 0; f < nf; ++f) {
    if (!next_significant(cursor, line))
      fail(file, cursor.line_number(),
           "truncated: expected " + std::to_string(nf) + " faces, found " + std::to_string(f));
    Tokens ft(line);
    std::string_view t;
    ft.next(t);
    std::int64_t n = 0;
    if (!parse_int(t, n))
      fail(file, cursor.line_number(),
           "face " + std::to_string(f) + ": expected a vertex count, found '" + printable(t) + "'");
    if (n < 3)
      fail(file, cursor.line_number(),
           "face " + std::to_string(f) + " has " + std::to_string(n) +
               " vertices (a face needs at least 3)");
    poly.clear();
    for (std::int64_t k = 0; k < n; ++k) {
      if (!ft.next(t))
        fail(file, cursor.line_number(),
             "face " + std::to_string(f) + " declares " + std::to_string(n) +
                 " vertex indices but the line has only " + std::to_string(k));
      std::int64_t idx = 0;
      if (!parse_int(t, idx))
        fail(file, cursor.line_number(),
             "face " + std::to_string(f) + ": non-integer vertex index '" + printable(t) + "'");
      if (idx < 0 || idx >= nv)
        fail(file, cursor.line_number(),
             "face index " + std::to_string(idx) + " out of range [0, " + std::to_string(nv) + ")");
      poly.push_back(static_cast<int>(idx));
    }
    // Anything after the indices is a per-face colour (or not one: "junk"), not kept: said, as
    // the vertex lines' extra values are.
    if (ft.next(t) && faces_with_extra_values++ == 0) first_face_with_extra_values = cursor.line_number();
    b.add_polygon(poly.data(), nullptr, nullptr, poly.size());
  }
  if (faces_with_extra_values > 0)
    b.warnings.push_back("ignored what follows the vertex indices (a per-face colour is not kept) on " +
                         std::to_string(faces_with_extra_values) + " face line(s), from line " +
                         std::to_string(first_face_with_extra_values));
  if (h.normal) b.tri_normal = b.tris;
  if (h.st) b.tri_uv = b.tris;

  std::size_t trailing = 0, first_trailing = 0;
  while (next_significant(cursor, line)) {
    if (trailing++ == 0) first_trailing = cursor.line_number();
  }
  if (trailing > 0)
    b.warnings.push_back("ignored " + std::to_string(trailing) +
                         " line(s) after the last declared face (from line " +
                         std::to_string(first_trailing) + ")");
  return b.build(file, report);
}

void write_off(std::FILE* f, const Mesh& mesh, const std::string& file) {
  const bool colors = mesh.vertex_colors.rows() == mesh.V.rows() && mesh.V.rows() > 0;
  std::string out;
  out += colors ? "COFF\n" : "OFF\n";
  append_int(out, mesh.V.rows());
  out += ' ';
  append_int(out, mesh.F.rows());
  out += " 0\n";
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (k) out += ' ';
      append_double(out, mesh.V(i, k));
    }
    if (colors) {
      for (int k = 0; k < 3; ++k) {
        out += ' ';
        append_int(out, std::lround(std::clamp(mesh.vertex_colors(i, k), 0.0, 1.0) * 255.0));
      }
      out += " 255";
    }
    out += '\n';
    flush_chunk(f, out, file);
  }
  for (Eigen::Index t = 0; t < mesh.F.rows(); ++t) {
    out += '3';
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      append_int(out, mesh.F(t, k));
    }
    out += '\n';
    flush_chunk(f, out, file);
  }
  flush_chunk(f, out, file, true);
}

}  // namespace arapedit::mesh_io_detail
