#include "session/dmat_import.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <string>

#include "geometry/errors.h"
#include "geometry/file_reading.h"
#include "geometry/number_parsing.h"

namespace arapedit {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& where, const std::string& what) {
  throw InvalidInputError(path + (where.empty() ? "" : ":" + where) + ": " + what);
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

// Cursor over the file text with line tracking for messages.
struct Cursor {
  std::string_view text;
  std::size_t pos = 0;
  int line = 1;

  void skip_space_in_line() {
    while (pos < text.size() && text[pos] != '\n' && is_space(text[pos])) ++pos;
  }
  void skip_space() {
    while (pos < text.size() && is_space(text[pos])) {
      if (text[pos] == '\n') ++line;
      ++pos;
    }
  }
  std::string token() {
    const std::size_t start = pos;
    while (pos < text.size() && !is_space(text[pos])) ++pos;
    return std::string(text.substr(start, pos - start));
  }
};

long long header_integer(const std::string& path, Cursor& c, const char* what) {
  c.skip_space_in_line();
  const std::string token = c.token();
  if (token.empty()) fail(path, std::to_string(c.line), std::string("header: missing ") + what + " (expected 'cols rows')");
  std::int64_t v = 0;
  if (!parse_int(token, v))
    fail(path, std::to_string(c.line),
         std::string("header: ") + what + " " + quoted_token(token) + " " + integer_refusal(token));
  if (v < 0) fail(path, std::to_string(c.line), std::string("header: ") + what + " " + token + " is negative");
  return v;
}

// Reads "cols rows" and the end of that line.
void read_header(const std::string& path, Cursor& c, long long& cols, long long& rows) {
  cols = header_integer(path, c, "column count");
  rows = header_integer(path, c, "row count");
  c.skip_space_in_line();
  if (c.pos < c.text.size() && c.text[c.pos] != '\n')
    fail(path, std::to_string(c.line), "header: unexpected text after 'cols rows'");
  if (c.pos < c.text.size()) {
    ++c.pos;  // exactly one '\n': binary data may start with bytes that look like whitespace
    ++c.line;
  }
}

// cols × rows without overflow, refused when it cannot fit in `available` items.
std::size_t checked_count(const std::string& path, long long cols, long long rows, std::size_t available,
                          const char* unit) {
  const auto c = static_cast<unsigned long long>(cols), r = static_cast<unsigned long long>(rows);
  if (c != 0 && r > available / c)
    fail(path, "", "declares " + std::to_string(cols) + "x" + std::to_string(rows) + " values but the file holds at most " +
                       std::to_string(available) + " " + unit);
  return static_cast<std::size_t>(c * r);
}

}  // namespace

DmatMatrix read_dmat_file(const std::filesystem::path& path) {
  return parse_dmat(read_regular_file(path), path.string());
}

DmatMatrix parse_dmat(std::string_view text, const std::string& path) {
  if (text.empty()) fail(path, "", "empty file (expected a 'cols rows' header)");

  Cursor c{text};
  // A UTF-8 byte-order mark, as the other text formats take it (an editor on Windows adds one).
  if (text.starts_with("\xEF\xBB\xBF")) c.pos = 3;
  DmatMatrix m;
  read_header(path, c, m.cols, m.rows);
  if (m.cols == 0 && m.rows == 0 && c.pos < text.size()) {
    // Binary: a second ASCII header, then little-endian doubles.
    read_header(path, c, m.cols, m.rows);
    const std::size_t bytes = text.size() - c.pos;
    const std::size_t n = checked_count(path, m.cols, m.rows, bytes / 8, "doubles in its binary part");
    if (bytes != 8 * n)
      fail(path, "", "binary part has " + std::to_string(bytes) + " bytes, expected " + std::to_string(8 * n) +
                         " for " + std::to_string(m.cols) + "x" + std::to_string(m.rows) + " doubles");
    m.values.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      std::uint64_t word = 0;
      for (int b = 0; b < 8; ++b)
        word |= static_cast<std::uint64_t>(static_cast<unsigned char>(text[c.pos + 8 * i + static_cast<std::size_t>(b)])) << (8 * b);
      m.values[i] = std::bit_cast<double>(word);
      if (!std::isfinite(m.values[i])) fail(path, "", "binary value " + std::to_string(i) + " is not finite");
    }
    return m;
  }
  // ASCII: every value takes at least two bytes (digit and separator), bounding the count.
  const std::size_t n = checked_count(path, m.cols, m.rows, (text.size() - c.pos + 1) / 2, "values");
  m.values.reserve(n);
  for (;;) {
    c.skip_space();
    if (c.pos >= text.size()) break;
    const int line = c.line;
    const std::string token = c.token();
    if (m.values.size() == n)
      fail(path, std::to_string(line), "more values than the declared " + std::to_string(m.cols) + "x" + std::to_string(m.rows));
    double v = 0;
    const NumberStatus status = parse_double(token, v);
    if (status == NumberStatus::not_a_number) fail(path, std::to_string(line), quoted_token(token) + " is not a number");
    if (status == NumberStatus::not_finite) fail(path, std::to_string(line), quoted_token(token) + " is not finite");
    m.values.push_back(v);
  }
  if (m.values.size() != n)
    fail(path, std::to_string(c.line), "truncated: " + std::to_string(m.values.size()) + " values, declared " +
                                           std::to_string(m.cols) + "x" + std::to_string(m.rows) + " = " + std::to_string(n));
  return m;
}

Session import_dmat_selection(const Mesh& mesh, const std::filesystem::path& mesh_path,
                              const std::filesystem::path& dmat_path, std::vector<std::string>* warnings) {
  return session_from_dmat(mesh, mesh_path, read_dmat_file(dmat_path), dmat_path.string(), warnings);
}

Session session_from_dmat(const Mesh& mesh, const std::filesystem::path& mesh_path, const DmatMatrix& m,
                          const std::string& dmat_path, std::vector<std::string>* warnings) {
  const long long nv = mesh.num_vertices();
  if (!((m.rows == nv && m.cols == 1) || (m.rows == 1 && m.cols == nv)))
    fail(dmat_path, "", "selection is " + std::to_string(m.cols) + " column(s) x " + std::to_string(m.rows) +
                            " row(s); expected one value per vertex (" + std::to_string(nv) + "x1) for " +
                            mesh_path.string());
  std::map<long long, std::vector<int>> groups;  // ordered: groups come out by ascending id
  for (std::size_t v = 0; v < m.values.size(); ++v) {
    const double id = m.values[v];
    if (id != std::floor(id) || id < -1.0)
      fail(dmat_path, "", "vertex " + std::to_string(v) + ": group id " + number_text(id, 17) +
                              " is not an integer >= -1 (-1 = free)");
    if (id > 2147483647.0)
      fail(dmat_path, "", "vertex " + std::to_string(v) + ": group id " + number_text(id, 17) +
                              " is above 2147483647, the largest group id");
    if (id >= 0.0) groups[static_cast<long long>(id)].push_back(static_cast<int>(v));
  }
  if (warnings && groups.empty()) warnings->push_back(dmat_path + ": no vertex is selected (all ids are -1)");

  Session s;
  s.mesh_path = mesh_path;
  s.fingerprint = fingerprint_of(mesh);
  for (auto& [id, vertices] : groups) {
    HandleGroup g;
    g.name = "group " + std::to_string(id);
    g.role = HandleRole::movable;
    g.color = group_role_color(g.role, static_cast<int>(s.groups.size()));  // all movable
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int v : vertices) c += mesh.V.row(v).transpose();
    g.pivot = c / static_cast<double>(vertices.size());
    g.vertices = std::move(vertices);
    s.groups.push_back(std::move(g));
  }
  return s;
}

}  // namespace arapedit
