#pragma once
// Importer for libigl's .dmat dense-matrix files used as vertex selections (libigl's ARAP
// tutorial): one value per vertex, the handle-group id, −1 = free.
//   ASCII:  "cols rows\n" then cols×rows numbers, column-major.
//   Binary: "0 0\n", then "cols rows\n", then cols×rows little-endian IEEE doubles, column-major.
// Sizes are checked against the file size before anything is allocated.
// Thread-safety: reentrant; the functions share no state.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/mesh.h"
#include "session/session.h"

namespace arapedit {

/// A dense matrix as stored: values in column-major order.
struct DmatMatrix {
  long long rows = 0, cols = 0;
  std::vector<double> values;  ///< rows×cols, column-major
};

/// \throw IOError if unreadable; InvalidInputError naming the file (and line in ASCII) for a
///        malformed header, negative sizes, fewer or more values than declared, a binary part
///        shorter than declared, or non-finite values.
DmatMatrix read_dmat_file(const std::filesystem::path& path);

/// read_dmat_file on bytes in memory (`source` names them in messages, like the path would).
/// \throw InvalidInputError as read_dmat_file.
DmatMatrix parse_dmat(std::string_view text, const std::string& source);

/// A session with one movable group per distinct id ≥ 0 (ascending, named "group <id>", pivot
/// at the group's rest centroid, starting at rest). The matrix must be #V×1 or 1×#V with
/// integer values ≥ −1. \throw as read_dmat_file; InvalidInputError for a wrong size or a
/// non-integer or < −1 value (naming the row).
Session import_dmat_selection(const Mesh& mesh, const std::filesystem::path& mesh_path,
                              const std::filesystem::path& dmat_path,
                              std::vector<std::string>* warnings = nullptr);

/// import_dmat_selection for a matrix already read (`source` names it in messages).
/// \throw InvalidInputError as import_dmat_selection.
Session session_from_dmat(const Mesh& mesh, const std::filesystem::path& mesh_path, const DmatMatrix& matrix,
                          const std::string& source, std::vector<std::string>* warnings = nullptr);

}  // namespace arapedit
