#include "session/constraints_file.h"

#include <cmath>
#include <cstdint>
#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <unordered_set>
#include <vector>

#include "geometry/atomic_file.h"
#include "geometry/errors.h"
#include "geometry/file_reading.h"
#include "geometry/number_parsing.h"
#include "session/session.h"

namespace arapedit {
namespace {

// The whitespace-separated tokens of a line, up to a '#' comment: views into the file's text,
// at most `most` + 1 (a line with more is wrong, however long: it is not split further).
std::vector<std::string_view> tokens_of(std::string_view line, std::size_t most) {
  line = line.substr(0, line.find('#'));
  std::vector<std::string_view> out;
  constexpr std::string_view kBlanks = " \t\r\v\f";
  for (std::size_t i = line.find_first_not_of(kBlanks); i != std::string_view::npos && out.size() <= most;) {
    const std::size_t end = std::min(line.find_first_of(kBlanks, i), line.size());
    out.push_back(line.substr(i, end - i));
    i = line.find_first_not_of(kBlanks, end);
  }
  return out;
}

[[noreturn]] void fail(const std::filesystem::path& path, int line, const std::string& what) {
  throw InvalidInputError(path.string() + ":" + std::to_string(line) + ": " + what);
}

long long parse_integer(std::string_view token, const std::filesystem::path& path, int line,
                        const char* field) {
  std::int64_t value = 0;
  if (!parse_int(token, value))
    fail(path, line, std::string(field) + " " + quoted_token(token) + " " + integer_refusal(token));
  return value;
}

double parse_coordinate(std::string_view token, const std::filesystem::path& path, int line) {
  double value = 0;
  switch (parse_double(token, value)) {
    case NumberStatus::ok: return value;
    case NumberStatus::not_finite: fail(path, line, "coordinate " + quoted_token(token) + " is not finite");
    case NumberStatus::not_a_number: break;
  }
  fail(path, line, "coordinate " + quoted_token(token) + " is not a number");
}

// Lines are views into the file's text: a huge file is held once, not copied line by line.
Constraints parse_constraints(std::string_view text, const std::filesystem::path& path, int num_vertices,
                              std::vector<int>* lines) {
  refuse_nul_bytes(text, path.string(), "a constraints file");  // comments included
  std::string_view rest = text;
  int line_number = 0;
  long long count = -1;
  Constraints result;
  std::unordered_set<int> seen;
  while (!rest.empty()) {
    const std::size_t newline = rest.find('\n');
    std::string_view line = rest.substr(0, newline);
    rest = newline == std::string_view::npos ? std::string_view() : rest.substr(newline + 1);
    ++line_number;
    // A UTF-8 byte-order mark (Windows editors add one) is not part of the count.
    if (line_number == 1 && line.starts_with("\xEF\xBB\xBF")) line.remove_prefix(3);
    const std::vector<std::string_view> tokens = tokens_of(line, 4);
    if (tokens.empty()) continue;
    if (count < 0) {
      if (tokens.size() != 1) fail(path, line_number, "expected the constraint count K alone on the first line");
      count = parse_integer(tokens[0], path, line_number, "count");
      if (count < 0) fail(path, line_number, "constraint count is negative");
      if (count > num_vertices)
        fail(path, line_number, "constraint count " + std::to_string(count) + " exceeds the mesh's " +
                                    std::to_string(num_vertices) + " vertices");
      result.indices.reserve(static_cast<std::size_t>(count));
      result.targets.resize(count, 3);
      continue;
    }
    if (static_cast<long long>(result.indices.size()) == count)
      fail(path, line_number, "more constraint lines than the declared count " + std::to_string(count));
    if (tokens.size() != 4) fail(path, line_number, "expected 'vertex_index x y z'");
    long long index = parse_integer(tokens[0], path, line_number, "vertex index");
    if (index < 0 || index >= num_vertices)
      fail(path, line_number, "vertex index " + std::to_string(index) + " is outside [0, " +
                                  std::to_string(num_vertices) + ")");
    if (!seen.insert(static_cast<int>(index)).second)
      fail(path, line_number, "vertex index " + std::to_string(index) + " is constrained twice");
    const auto row = static_cast<Eigen::Index>(result.indices.size());
    for (int c = 0; c < 3; ++c) result.targets(row, c) = parse_coordinate(tokens[1 + c], path, line_number);
    result.indices.push_back(static_cast<int>(index));
    if (lines) lines->push_back(line_number);
  }
  if (count < 0)  // no line to name
    throw InvalidInputError(path.string() + ": empty constraints file (expected the count K first)");
  if (static_cast<long long>(result.indices.size()) != count)
    fail(path, line_number, "truncated: declared " + std::to_string(count) + " constraints, found " +
                                std::to_string(result.indices.size()));
  return result;
}

}  // namespace

Constraints read_constraints_file(const std::filesystem::path& path, int num_vertices, std::vector<int>* lines) {
  const std::string text = read_regular_file(
      path, [&](std::string_view head) { refuse_nul_bytes(head, path.string(), "a constraints file"); });
  if (lines) lines->clear();
  return parse_constraints(text, path, num_vertices, lines);
}

void write_constraints_file(const std::filesystem::path& path, const Constraints& constraints) {
  std::ostringstream out;
  out.precision(17);
  out << constraints.indices.size() << "\n";
  for (std::size_t k = 0; k < constraints.indices.size(); ++k) {
    const auto row = static_cast<Eigen::Index>(k);
    out << constraints.indices[k] << ' ' << constraints.targets(row, 0) << ' '
        << constraints.targets(row, 1) << ' ' << constraints.targets(row, 2) << "\n";
  }
  write_file_atomically(path, out.str());
}

void refuse_far_targets(const Constraints& constraints, const std::vector<int>& lines, const Eigen::MatrixX3d& rest,
                        const std::filesystem::path& path) {
  const BoundingBox box = bounding_box(rest);
  for (std::size_t k = 0; k < constraints.indices.size(); ++k)
    if (const std::string far =
            too_far_from_mesh(constraints.targets.row(static_cast<Eigen::Index>(k)).transpose(), box);
        !far.empty())
      throw InvalidInputError(path.string() + ":" + std::to_string(lines.at(k)) + ": the target of vertex " +
                              std::to_string(constraints.indices[k]) + " is " + far);
}

}  // namespace arapedit
