#include "session/session_pose.h"

#include <bit>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <string>
#include <system_error>

#include "geometry/atomic_file.h"
#include "geometry/errors.h"
#include "geometry/file_names.h"
#include "session/fnv1a_hash.h"

namespace arapedit {
namespace {

constexpr std::string_view kMagic = "arapedit-pose 1 ";

// Little-endian bytes of a double, whatever the host's order.
void put_double(std::string& out, double x) {
  const auto bits = std::bit_cast<std::uint64_t>(x);
  for (int b = 0; b < 8; ++b) out.push_back(static_cast<char>((bits >> (8 * b)) & 0xff));
}
double get_double(const unsigned char* p) {
  std::uint64_t bits = 0;
  for (int b = 0; b < 8; ++b) bits |= static_cast<std::uint64_t>(p[b]) << (8 * b);
  return std::bit_cast<double>(bits);
}

std::string header_for(Eigen::Index vertex_count) { return std::string(kMagic) + std::to_string(vertex_count) + "\n"; }

}  // namespace

std::uint64_t pose_hash(const Eigen::MatrixX3d& positions) {
  Fnv1a64 h;
  for (Eigen::Index v = 0; v < positions.rows(); ++v)
    for (int c = 0; c < 3; ++c) h.add(std::bit_cast<std::uint64_t>(positions(v, c)), 8);
  return h.state;
}

std::string session_stem(const std::filesystem::path& session_path) {
  std::string name = session_path.filename().string();
  for (const std::string suffix : {".session.json", ".json"}) {
    if (name.size() > suffix.size() && ascii_lower(name.substr(name.size() - suffix.size())) == suffix) {
      name.resize(name.size() - suffix.size());
      break;
    }
  }
  return name;
}

std::filesystem::path pose_path_for(const std::filesystem::path& session_path) {
  return session_path.parent_path() / (session_stem(session_path) + ".pose");
}

void write_pose_file(const std::filesystem::path& path, const Eigen::MatrixX3d& positions) {
  if (!positions.allFinite()) throw InvalidInputError(path.string() + ": the pose has non-finite positions");
  std::string bytes = header_for(positions.rows());
  bytes.reserve(bytes.size() + 24 * static_cast<std::size_t>(positions.rows()));
  for (Eigen::Index v = 0; v < positions.rows(); ++v)
    for (int c = 0; c < 3; ++c) put_double(bytes, positions(v, c));
  write_file_atomically(path, bytes);
}

namespace {

// The header line of `bytes` (the file's first bytes: the whole file or its start) checked
// against a pose for `vertex_count` vertices. Returns the header's length.
std::size_t check_pose_header(std::string_view bytes, const std::string& source, int vertex_count) {
  const std::string expected_header = header_for(vertex_count);
  if (bytes.substr(0, kMagic.size()) != kMagic)
    throw InvalidInputError(source + ": not an arapedit pose file (it must start with \"arapedit-pose 1 \")");
  const std::size_t end_of_line = bytes.find('\n');
  if (end_of_line == std::string_view::npos || end_of_line > 64)
    throw InvalidInputError(source + ":1: the header line has no end");
  if (bytes.substr(0, end_of_line + 1) != expected_header) {
    const std::string_view count = bytes.substr(kMagic.size(), end_of_line - kMagic.size());
    // The writer's form only: digits, no leading zero ("0674" is not 674 written another way).
    const bool digits = !count.empty() && count.find_first_not_of("0123456789") == std::string_view::npos &&
                        (count.size() == 1 || count[0] != '0');
    throw InvalidInputError(source + ":1: " +
                            (digits ? "the pose is for " + std::string(count) + " vertices, the mesh has " +
                                          std::to_string(vertex_count)
                                    : "the vertex count '" + std::string(count) +
                                          "' is not a decimal number as the editor writes it (digits, no leading zero)"));
  }
  return expected_header.size();
}

std::string size_mismatch(const std::string& source, std::size_t size, std::size_t expected) {
  return source + ": " + std::to_string(size) + " bytes, expected " + std::to_string(expected) +
         " (the header and 24 bytes per vertex): the file is cut short or has bytes after the pose";
}

}  // namespace

Eigen::MatrixX3d parse_pose(std::string_view bytes, const std::string& source, int vertex_count, std::uint64_t hash) {
  const std::size_t header_size = check_pose_header(bytes, source, vertex_count);
  const std::size_t expected_size = header_size + 24 * static_cast<std::size_t>(vertex_count);
  if (bytes.size() != expected_size) throw InvalidInputError(size_mismatch(source, bytes.size(), expected_size));
  Eigen::MatrixX3d positions(vertex_count, 3);
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + header_size);
  for (int v = 0; v < vertex_count; ++v) {
    for (int c = 0; c < 3; ++c, p += 8) {
      const double x = get_double(p);
      if (!std::isfinite(x))
        throw InvalidInputError(source + ": vertex " + std::to_string(v) + " has a non-finite coordinate");
      positions(v, c) = x;
    }
  }
  if (pose_hash(positions) != hash) {
    throw InvalidInputError(source + ": hash " + hex64(pose_hash(positions)) + ", the session expects " + hex64(hash) +
                            " (the pose file changed since it was saved, or is from another save)");
  }
  return positions;
}

bool is_saved_pose(const Eigen::MatrixX3d& positions, const Eigen::MatrixX3d& rest) {
  return positions.rows() == rest.rows() && positions != rest && positions.allFinite();
}

Eigen::MatrixX3d read_pose_file(const std::filesystem::path& path, int vertex_count, std::uint64_t hash) {
  const std::string source = path.string();
  std::error_code ec;
  // Only a regular file is opened: a FIFO named as the pose would block the open.
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status))
    throw IOError(source + ": cannot read the pose file (" + (ec ? ec.message() : std::string("No such file or directory")) + ")");
  if (!std::filesystem::is_regular_file(status))
    throw IOError(source + ": " + (std::filesystem::is_directory(status) ? "a directory" : "not a regular file") +
                  ", not a pose file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IOError(source + ": cannot open the pose file (" + std::strerror(errno) + ")");
  // The header first, then the size: a pose for another mesh is told as such, and a huge file
  // named as a pose is refused without allocating for it.
  std::string head(64, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  check_pose_header(head, source, vertex_count);
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw IOError(source + ": cannot read the pose file (" + ec.message() + ")");
  const std::size_t expected = header_for(vertex_count).size() + 24 * static_cast<std::size_t>(vertex_count);
  if (size != expected) throw InvalidInputError(size_mismatch(source, static_cast<std::size_t>(size), expected));
  in.clear();
  in.seekg(0);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (!in) throw IOError(source + ": read error");
  return parse_pose(bytes, source, vertex_count, hash);
}

}  // namespace arapedit
