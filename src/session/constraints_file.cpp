#include "session/constraints_file.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <unordered_set>
#include <vector>

#include "geometry/atomic_file.h"
#include "geometry/errors.h"
#include "geometry/file_reading.h"
#include "geometry/number_parsing.h"

namespace arapedit {
namespace {

// Splits a line into whitespace-separated tokens, dropping a trailing '#' comment.
std::vector<std::string> tokens_of(const std::string& line) {
  std::string content = line.substr(0, line.find('#'));
  std::istringstream in(content);
  std::vector<std::string> out;
  for (std::string token; in >> token;) out.push_back(token);
  return out;
}

[[noreturn]] void fail(const std::filesystem::path& path, int line, const std::string& what) {
  throw InvalidInputError(path.string() + ":" + std::to_string(line) + ": " + what);
}

long long parse_integer(const std::string& token, const std::filesystem::path& path, int line,
                        const char* field) {
  std::int64_t value = 0;
  if (!parse_int(token, value)) fail(path, line, std::string(field) + " " + quoted_token(token) + " is not an integer");
  return value;
}

double parse_coordinate(const std::string& token, const std::filesystem::path& path, int line) {
  double value = 0;
  switch (parse_double(token, value)) {
    case NumberStatus::ok: return value;
    case NumberStatus::not_finite: fail(path, line, "coordinate " + quoted_token(token) + " is not finite");
    case NumberStatus::not_a_number: break;
  }
  fail(path, line, "coordinate " + quoted_token(token) + " is not a number");
}

}  // namespace

Constraints read_constraints_file(const std::filesystem::path& path, int num_vertices) {
  std::istringstream in(read_regular_file(path));

  std::string line;
  int line_number = 0;
  long long count = -1;
  Constraints result;
  std::unordered_set<int> seen;
  while (std::getline(in, line)) {
    ++line_number;
    // A UTF-8 byte-order mark (Windows editors add one) is not part of the count.
    if (line_number == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);
    std::vector<std::string> tokens = tokens_of(line);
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
  }
  if (count < 0)  // no line to name
    throw InvalidInputError(path.string() + ": empty constraints file (expected the count K first)");
  if (static_cast<long long>(result.indices.size()) != count)
    fail(path, line_number, "truncated: declared " + std::to_string(count) + " constraints, found " +
                                std::to_string(result.indices.size()));
  return result;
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

}  // namespace arapedit
