#pragma once
// The pose file saved beside a session: the deformed positions the editor showed when the
// session was saved, so reopening it (and `deform` / `render --session`) continues from what the
// user saw rather than solving from rest into possibly another of ARAP's minima.
//
// Format: the line "arapedit-pose 1 <vertex count>\n", then the positions as little-endian IEEE
// doubles, x y z per vertex. Binary rather than in the session JSON: 24 bytes a vertex instead of
// ~60 of text, and the session file stays small and diff-friendly. The session names the file
// together with pose_hash of its positions, so a pose file that is not that save's (a crash
// between the two renames of a save, a file copied from elsewhere) is recognised.
// Thread-safety: reentrant.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include <Eigen/Core>

namespace arapedit {

/// FNV-1a 64 of the positions' bits in file order (x y z per vertex).
[[nodiscard]] std::uint64_t pose_hash(const Eigen::MatrixX3d& positions);

/// A session file's name without ".session.json" or ".json" (any case), else its whole name:
/// "arm.session.json" → "arm", "pose.json" → "pose". What the files saved beside it are named after.
[[nodiscard]] std::string session_stem(const std::filesystem::path& session_path);

/// The pose file beside a session: "arm.session.json" → "arm.pose", "pose.json" → "pose.pose".
[[nodiscard]] std::filesystem::path pose_path_for(const std::filesystem::path& session_path);

/// A pose worth a file beside its session: one finite row per rest vertex, not the rest
/// positions themselves (a session at rest names no pose, and reopening starts from rest).
[[nodiscard]] bool is_saved_pose(const Eigen::MatrixX3d& positions, const Eigen::MatrixX3d& rest);

/// Writes atomically (temporary file, fsync, rename). \throw InvalidInputError for non-finite
/// positions; IOError when the write fails (the previous file stays).
void write_pose_file(const std::filesystem::path& path, const Eigen::MatrixX3d& positions);

/// Reads a pose for a mesh of `vertex_count` vertices whose session expects `hash`. Checks the
/// size before reading. \throw IOError if unreadable; InvalidInputError naming the file for a
/// bad header, another vertex count, a wrong size, non-finite values or another hash.
Eigen::MatrixX3d read_pose_file(const std::filesystem::path& path, int vertex_count, std::uint64_t hash);

/// read_pose_file on bytes in memory (`source` names them in messages; the fuzzing entry point).
Eigen::MatrixX3d parse_pose(std::string_view bytes, const std::string& source, int vertex_count,
                            std::uint64_t hash);

}  // namespace arapedit
