#pragma once
// Importer for the deformation benchmark format of Botsch & Sorkine 2008 (also used by CGAL's
// Surface_mesh_deformation examples):
//   .sel  one status per vertex, in vertex order: 0 = fixed, 1 = free (deformable), 2 = handle;
//         '#' starts a comment that runs to the end of the line.
//   .def  the handle's 4×4 transform, 16 numbers row by row ('#' comments allowed), applied to
//         column vectors: p' = M [p; 1]. Only rigid transforms are accepted.
// Thread-safety: reentrant; the functions share no state.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "geometry/mesh.h"
#include "session/session.h"

namespace arapedit {

/// Reads one status (0, 1 or 2) per vertex.
/// \throw IOError if unreadable; InvalidInputError naming file and line for a non-integer
///        token, a status other than 0/1/2, or a count different from num_vertices.
std::vector<int> read_sel_file(const std::filesystem::path& path, int num_vertices);

/// read_sel_file on text in memory (`source` names it in messages, like the path would).
/// \throw InvalidInputError as read_sel_file.
std::vector<int> parse_sel(std::string_view text, const std::string& source, int num_vertices);

/// Reads the 4×4 matrix (row-major in the file). \throw IOError; InvalidInputError naming file
/// and line for non-numeric or non-finite values and for other than 16 numbers.
Eigen::Matrix4d read_def_file(const std::filesystem::path& path);

/// read_def_file on text in memory. \throw InvalidInputError as read_def_file.
Eigen::Matrix4d parse_def(std::string_view text, const std::string& source);

/// A rigid motion p' = R p + t recovered from a 4×4 matrix.
struct RigidMotion {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
};

/// Splits M into rotation and translation. The 3×3 block is orthonormalised (nearest rotation)
/// because benchmark files carry ~6 digits; a warning is added when it was off by more than
/// 1e-5. \throw InvalidInputError (prefixed by `source`) when the last row is not 0 0 0 1, the
/// block is a reflection or singular, or it scales/shears by more than 1e-3 (a session stores
/// only rotations and translations).
RigidMotion rigid_motion_from_matrix(const Eigen::Matrix4d& m, const std::string& source,
                                     std::vector<std::string>* warnings = nullptr);

/// A session for `mesh` (saved later next to or away from `mesh_path`) with two groups:
/// "fixed" (anchor, status 0) and "handle" (movable, status 2). With a .def the handle's
/// transform is the file's, expressed about the handle's rest centroid as pivot (targets are
/// exactly R p + t up to rounding); without one the handle starts at rest.
/// \throw as read_sel_file, read_def_file and rigid_motion_from_matrix.
Session import_sel_def(const Mesh& mesh, const std::filesystem::path& mesh_path,
                       const std::filesystem::path& sel_path,
                       const std::optional<std::filesystem::path>& def_path,
                       std::vector<std::string>* warnings = nullptr);

}  // namespace arapedit
