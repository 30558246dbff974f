#include "session/sel_def_import.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <Eigen/SVD>

#include "geometry/errors.h"
#include "geometry/file_reading.h"
#include "geometry/number_parsing.h"

namespace arapedit {
namespace {

[[noreturn]] void fail(const std::string& path, int line, const std::string& what) {
  throw InvalidInputError(path + ":" + std::to_string(line) + ": " + what);
}

// The whole file (text and binary modes read alike on POSIX).
std::string read_text(const std::filesystem::path& path) {
  std::string content = read_regular_file(path);
  // A UTF-8 byte-order mark (Windows editors add one) is not part of the first value.
  if (content.compare(0, 3, "\xEF\xBB\xBF") == 0) content.erase(0, 3);
  return content;
}

std::string without_comment(const std::string& line) { return line.substr(0, line.find('#')); }

Eigen::Vector3d centroid(const Mesh& mesh, const std::vector<int>& vertices) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int v : vertices) c += mesh.V.row(v).transpose();
  return vertices.empty() ? c : Eigen::Vector3d(c / static_cast<double>(vertices.size()));
}

}  // namespace

std::vector<int> read_sel_file(const std::filesystem::path& path, int num_vertices) {
  return parse_sel(read_text(path), path.string(), num_vertices);
}

std::vector<int> parse_sel(std::string_view text, const std::string& path, int num_vertices) {
  std::istringstream in{std::string(text)};
  std::vector<int> status;
  status.reserve(static_cast<std::size_t>(std::max(num_vertices, 0)));
  std::string line;
  int line_number = 0;
  // Statuses come one per line; a line with more is read, but named when the count is wrong,
  // as the likely cause (the count alone points at the file's end).
  std::string crowded;
  while (std::getline(in, line)) {
    ++line_number;
    std::istringstream tokens(without_comment(line));
    int on_line = 0;
    for (std::string token; tokens >> token;) {
      if (token != "0" && token != "1" && token != "2")
        fail(path, line_number, "vertex status " + quoted_token(token) + " is not 0 (fixed), 1 (free) or 2 (handle)");
      if (++on_line == 2 && crowded.empty())
        crowded = "; line " + std::to_string(line_number) + " holds more than one (one status per line is expected)";
      if (static_cast<long long>(status.size()) >= num_vertices)
        fail(path, line_number, "more statuses than the mesh's " + std::to_string(num_vertices) + " vertices" + crowded);
      status.push_back(token[0] - '0');
    }
  }
  if (status.empty())  // no line to name
    throw InvalidInputError(path + ": truncated: 0 statuses for a mesh of " + std::to_string(num_vertices) +
                            " vertices (one per vertex expected)");
  if (static_cast<long long>(status.size()) != num_vertices)
    fail(path, line_number, "truncated: " + std::to_string(status.size()) + " statuses for a mesh of " +
                                std::to_string(num_vertices) + " vertices (one per vertex expected)" + crowded);
  return status;
}

Eigen::Matrix4d read_def_file(const std::filesystem::path& path) {
  return parse_def(read_text(path), path.string());
}

Eigen::Matrix4d parse_def(std::string_view text, const std::string& path) {
  std::istringstream in{std::string(text)};
  Eigen::Matrix4d m;
  int count = 0;
  std::string line;
  int line_number = 0;
  std::string uneven;  // the first line that is not a row of four, named when the count is wrong
  while (std::getline(in, line)) {
    ++line_number;
    std::istringstream tokens(without_comment(line));
    int on_line = 0;
    for (std::string token; tokens >> token;) {
      if (++on_line == 5 && uneven.empty())
        uneven = "; line " + std::to_string(line_number) + " holds more than 4 (the matrix is 4 lines of 4)";
      if (count == 16) fail(path, line_number, "more than 16 numbers (expected one 4x4 matrix)" + uneven);
      double v = 0;
      const NumberStatus status = parse_double(token, v);
      if (status == NumberStatus::not_a_number) fail(path, line_number, quoted_token(token) + " is not a number");
      if (status == NumberStatus::not_finite) fail(path, line_number, quoted_token(token) + " is not finite");
      m(count / 4, count % 4) = v;
      ++count;
    }
    if (on_line > 0 && on_line < 4 && uneven.empty())
      uneven = "; line " + std::to_string(line_number) + " holds " + std::to_string(on_line) +
               " (the matrix is 4 lines of 4)";
  }
  if (count == 0) throw InvalidInputError(path + ": no numbers: expected a 4x4 matrix, row by row");
  if (count != 16)
    fail(path, line_number,
         "truncated: " + std::to_string(count) + " numbers, expected 16 (a 4x4 matrix, row by row)" + uneven);
  return m;
}

RigidMotion rigid_motion_from_matrix(const Eigen::Matrix4d& m, const std::string& source,
                                     std::vector<std::string>* warnings) {
  const Eigen::RowVector4d last = m.row(3);
  if ((last - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-6)
    throw InvalidInputError(source + ": the last row is " + number_text(last[0]) + " " + number_text(last[1]) + " " +
                            number_text(last[2]) + " " + number_text(last[3]) +
                            ", not 0 0 0 1: a projective transform cannot be a handle motion");
  const Eigen::Matrix3d a = m.topLeftCorner<3, 3>();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(a, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d sigma = svd.singularValues();
  if (a.determinant() <= 0.0)
    throw InvalidInputError(source + ": the 3x3 part has determinant " + number_text(a.determinant()) +
                            " (a reflection or a collapse), not a rotation");
  const double off = (sigma.array() - 1.0).abs().maxCoeff();
  const std::string sv = number_text(sigma[0]) + ", " + number_text(sigma[1]) + ", " + number_text(sigma[2]);
  if (off > 1e-3)
    throw InvalidInputError(source + ": the 3x3 part scales or shears (singular values " + sv +
                            "); a session stores only rotations and translations");
  if (off > 1e-5 && warnings)
    warnings->push_back(source + ": the 3x3 part is not exactly a rotation (singular values " + sv +
                        "); using the nearest rotation");
  RigidMotion motion;
  motion.rotation = svd.matrixU() * svd.matrixV().transpose();
  motion.translation = m.topRightCorner<3, 1>();
  return motion;
}

Session import_sel_def(const Mesh& mesh, const std::filesystem::path& mesh_path, const std::filesystem::path& sel_path,
                       const std::optional<std::filesystem::path>& def_path, std::vector<std::string>* warnings) {
  const std::vector<int> status = read_sel_file(sel_path, mesh.num_vertices());
  Session s;
  s.mesh_path = mesh_path;
  s.fingerprint = fingerprint_of(mesh);

  HandleGroup fixed, handle;
  fixed.name = "fixed";
  fixed.role = HandleRole::anchor;
  fixed.color = group_role_color(HandleRole::anchor, 0);
  handle.name = "handle";
  handle.role = HandleRole::movable;
  handle.color = group_role_color(HandleRole::movable, 0);
  for (std::size_t v = 0; v < status.size(); ++v) {
    if (status[v] == 0) fixed.vertices.push_back(static_cast<int>(v));
    if (status[v] == 2) handle.vertices.push_back(static_cast<int>(v));
  }
  if (warnings && handle.vertices.empty())
    warnings->push_back(sel_path.string() + ": no handle vertices (status 2); the handle group is empty");
  if (warnings && fixed.vertices.empty())
    warnings->push_back(sel_path.string() + ": no fixed vertices (status 0); the fixed group is empty");

  fixed.pivot = centroid(mesh, fixed.vertices);
  handle.pivot = centroid(mesh, handle.vertices);
  if (def_path) {
    const RigidMotion motion = rigid_motion_from_matrix(read_def_file(*def_path), def_path->string(), warnings);
    // R p + t  ==  c + R (p − c) + (R c + t − c): the same motion about the centroid c, which is
    // where a user expects the rotation gizmo to sit.
    handle.rotation = Eigen::Quaterniond(motion.rotation).normalized();
    handle.translation = motion.rotation * handle.pivot + motion.translation - handle.pivot;
  }
  s.groups.push_back(std::move(fixed));
  s.groups.push_back(std::move(handle));
  return s;
}

}  // namespace arapedit
