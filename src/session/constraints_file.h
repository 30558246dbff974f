#pragma once
// The plain constraints format of `arapedit deform`, the interchange format for benchmarks and
// other tools: first line the count K, then K lines `vertex_index x y z` (0-based index into
// the mesh's vertex order, target position). '#' starts a comment; blank lines are ignored.
// Thread-safety: reentrant.
#include <filesystem>
#include <vector>

#include "solver/arap_solver.h"

namespace arapedit {

/// \throw IOError if the file cannot be opened; InvalidInputError naming file and line for a
///        missing/negative count, fewer or more lines than K, non-numeric or non-finite values,
///        an index outside [0, num_vertices) or an index given twice.
/// `lines`, when given, receives each constraint's line number (for messages about its values).
Constraints read_constraints_file(const std::filesystem::path& path, int num_vertices,
                                  std::vector<int>* lines = nullptr);

/// A target over a million mesh sizes from `rest`'s box (too_far_from_mesh, the rule a
/// session's groups follow) is a mistake: \throw InvalidInputError "PATH:LINE: the target of
/// vertex V is …", with `lines` as read_constraints_file gave them.
void refuse_far_targets(const Constraints& constraints, const std::vector<int>& lines, const Eigen::MatrixX3d& rest,
                        const std::filesystem::path& path);

/// Writes atomically with full double precision (round-trips exactly). \throw IOError.
void write_constraints_file(const std::filesystem::path& path, const Constraints& constraints);

}  // namespace arapedit
