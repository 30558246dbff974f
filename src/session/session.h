#pragma once
// A posing session: the user's work on one mesh. It holds which vertices are grouped into
// handles, how each group is moved relative to rest, the solver settings and (optionally) the
// camera. Target positions are derived from the group transforms, never stored per vertex.
//
// On disk it is a JSON file (see session_file.cpp for the exact layout), format version
// "major.minor": a newer minor version loads with a warning per unknown field; another major
// version is refused. The mesh is referred to by a path relative to the session file plus a
// fingerprint, so a session is never silently applied to a different or edited mesh.
//
// Thread-safety: all functions are reentrant and share no state; a Session is a plain value.
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "geometry/errors.h"
#include "geometry/mesh.h"
#include "solver/arap_solver.h"
#include "solver/solver_settings.h"

namespace arapedit {

/// anchor: the group's vertices are held at their rest positions (its transform is kept in
/// the file but ignored, so toggling the role back restores the pose).
/// movable: targets are pivot + R (p − pivot) + translation.
enum class HandleRole { anchor, movable };
/// "anchor" / "movable" (the session-file spelling).
const char* to_string(HandleRole role);
/// \throw InvalidInputError naming the accepted values.
HandleRole handle_role_from_string(std::string_view name);

/// The colour of a group where nothing chose one (a file without colours, an import, a new
/// group in the editor), by its role and how many groups of that role come before it: anchors
/// in blues, movable groups in warm and green hues, so a colour tells the role at a glance.
Eigen::Vector3d group_role_color(HandleRole role, int index_within_role);
/// `color` is one of `role`'s default colours, or one of the defaults of the versions before
/// colours followed roles (a role switch then recolours the group; a colour the user chose stays).
bool is_role_default_color(HandleRole role, const Eigen::Vector3d& color);

/// A named set of vertices moved together. Vertex indices refer to the mesh's vertex order.
struct HandleGroup {
  std::string name;
  std::vector<int> vertices;  ///< distinct indices in [0, #V); no vertex is in two groups
  HandleRole role = HandleRole::movable;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  ///< unit quaternion
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();  ///< rotation centre, in rest coordinates
  Eigen::Vector3d color = Eigen::Vector3d(0.9, 0.5, 0.1);  ///< display colour, RGB in [0,1]
  bool visible = true;  ///< display only: hidden groups still constrain the solve

  /// Where a rest position p of this group goes: p itself for an anchor, else
  /// pivot + R (p − pivot) + translation (R from the normalised quaternion).
  [[nodiscard]] Eigen::Vector3d target_of(const Eigen::Vector3d& rest) const;
};

/// A default colour of `role` that no group in `groups` but `except` (an index, or -1) wears:
/// the palette's first free one, so a new group never looks like another after one was
/// deleted; where every one is worn, the palette's next by how many groups have the role.
Eigen::Vector3d unused_role_color(HandleRole role, const std::vector<HandleGroup>& groups, int except = -1);

/// Identifies the exact mesh a session was made for. The hash covers the vertex count, the
/// face count, the exact bits of every rest coordinate (row by row, x y z) and every face index,
/// so reordering, editing or re-exporting the mesh with rounding changes it.
struct MeshFingerprint {
  int vertex_count = 0;
  int face_count = 0;
  std::uint64_t hash = 0;  ///< FNV-1a 64; written to JSON as 16 lower-case hex digits

  friend bool operator==(const MeshFingerprint&, const MeshFingerprint&) = default;
};
MeshFingerprint fingerprint_of(const Mesh& mesh);
/// "620 vertices, 1236 faces, hash 0123456789abcdef" (used in mismatch messages).
std::string describe(const MeshFingerprint& fingerprint);

/// The editor's orbit camera as plain numbers (the session layer knows nothing of rendering).
/// Angles in degrees.
/// The vertical fields of view a camera takes, in degrees (session files, `render --fov`): near
/// 180° framing runs away (the view's edge tends to a tangent at infinity), below 1° a mesh
/// fills the picture only from thousands of its sizes away.
inline constexpr double kMinFovDegrees = 1.0;
inline constexpr double kMaxFovDegrees = 170.0;

struct SessionCamera {
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  ///< the point orbited
  double yaw_degrees = 0.0;
  double pitch_degrees = 0.0;
  double distance = 1.0;      ///< > 0, from target to eye
  double fov_degrees = 45.0;  ///< vertical field of view, in [kMinFovDegrees, kMaxFovDegrees]
  bool z_up = false;          ///< the world's up axis is +z (meshes modelled Z-up), else +y
};

/// The pose saved beside the session (session_pose.h): the positions the editor showed when it
/// was saved, which reopening continues from (ARAP has several minima: a solve from rest may
/// settle in another one than the user's drags found).
struct SessionPose {
  std::filesystem::path path;  ///< the pose file; resolved and written like mesh_path
  std::uint64_t hash = 0;      ///< pose_hash of its positions: a file that is not this save's is ignored
  /// The pose was the converged answer to this session's groups and settings when saved: the
  /// editor reopens it as it is, without solving on (see StartPoseSolve). Saved with
  /// answered_session_hash; a file edited since (settings, groups, mesh, the pose named) reads as
  /// not converged, and the pose is then only where the solve starts.
  bool converged = false;
  double energy = std::numeric_limits<double>::quiet_NaN();  ///< its energy when converged and known
};

struct Session {
  /// The mesh file. In memory it is usable as is (absolute, or relative to the current
  /// directory); save_session writes it relative to the session file's folder and
  /// load_session resolves it against that folder.
  std::filesystem::path mesh_path;
  MeshFingerprint fingerprint;
  std::vector<HandleGroup> groups;

  /// What determines the factorization. `threads` is a property of the machine and is not
  /// saved; `vertex_stiffness` (painted rigidity) and `vertex_ring_radius` are saved when
  /// non-empty and must then have one entry per mesh vertex.
  SolverSettings solver;
  int max_iterations = 200;       ///< ≥ 1
  double tolerance = 1e-4;        ///< relative energy change to stop at, ≥ 0
  int anderson_history = 0;       ///< ≥ 0 (0 = the paper's plain iterations)

  std::optional<SessionPose> pose;
  std::optional<SessionCamera> camera;

  /// Fields of the file this build did not read (a newer minor version's, or misspelt): a
  /// save does not write them back, so the editor asks before it replaces the file. Not saved.
  std::vector<std::string> unread_fields;
};

/// The per-solve options a session asks for (max_iterations, tolerance, anderson_history).
SolveOptions session_solve_options(const Session& session);

/// How far from the mesh a target may lie, in mesh sizes (bounding-box diagonals): beyond, a
/// mistake (a transform typed wrong), not a pose.
inline constexpr double kFarTargetMeshSizes = 1e6;

/// "D from the mesh's centre, over a million times the mesh's size (S)" when `point` lies
/// farther than kFarTargetMeshSizes diagonals of `box` from its centre (a distance whose square
/// overflows is still measured), else empty: one rule and one wording for targets and poses.
std::string too_far_from_mesh(const Eigen::Vector3d& point, const BoundingBox& box);
/// "vertex V D from the mesh's centre, …" for the first of the group's vertices whose target
/// (or a non-finite one) session_constraints would refuse, else empty. `rest` is #V×3, `box`
/// its bounding box; the indices must be valid.
std::string far_target_of_group(const HandleGroup& group, const Eigen::MatrixX3d& rest, const BoundingBox& box);

/// Constraints derived from the groups, in group order then vertex order. `rest` is #V×3 and
/// must have fingerprint.vertex_count rows.
/// \throw InvalidInputError if rest has the wrong row count, an index is out of range, or a
///        group's transform puts a target over kFarTargetMeshSizes from the mesh (naming it).
/// `source` (the session file, say) starts the messages when given.
Constraints session_constraints(const Session& session, const Eigen::MatrixX3d& rest, const std::string& source = {});

/// Checks a session in memory with the same rules load_session applies (indices within the
/// fingerprint's vertex count, no vertex in two groups, finite numbers, non-zero quaternions,
/// settings in range). \throw InvalidInputError naming the field, e.g.
/// "groups[1].vertices[3]: vertex 17 is already in groups[0] ('fixed')".
void validate_session(const Session& session);

/// Serialises to the session JSON text; `session_dir` is the folder the file will live in
/// (the mesh path is written relative to it). Deterministic: equal sessions give equal bytes.
/// Quaternions are written normalised. \throw InvalidInputError as validate_session.
std::string session_to_json(const Session& session, const std::filesystem::path& session_dir);

/// What a pose's "converged" claim is about: FNV-1a 64 of the session's text without its
/// camera and pose, the mesh named by its fingerprint alone (not its path), then the pose's hash
/// and (format 1.3; `with_energy` false for 1.2's claims) the energy stated (its bits; NaN or
/// negative as one "unknown" value).
[[nodiscard]] std::uint64_t answered_session_hash(const Session& session, bool with_energy = true);

/// Parses session JSON text without touching the file system (the fuzzing entry point).
/// `source` names the text in messages (usually the file path); the mesh path is resolved
/// against `session_dir`. Warnings (unknown fields of a newer minor version, normalised
/// quaternions) are appended to `warnings` when non-null.
/// \throw InvalidInputError "SOURCE: FIELD: problem" for malformed JSON (with line and
///        column), wrong types, missing fields, unknown major versions and everything
///        validate_session checks.
Session parse_session(std::string_view json, const std::string& source,
                      const std::filesystem::path& session_dir,
                      std::vector<std::string>* warnings = nullptr);

/// The mesh a session names is not there (moved, renamed, deleted) or is not a file.
class MeshMissingError : public IOError {
 public:
  MeshMissingError(const std::string& message, std::filesystem::path mesh_path)
      : IOError(message), mesh_path_(std::move(mesh_path)) {}
  /// Where the session says its mesh is.
  [[nodiscard]] const std::filesystem::path& mesh_path() const { return mesh_path_; }

 private:
  std::filesystem::path mesh_path_;
};

/// Reads and validates a session file without looking for its mesh (`session relink` and
/// Locate work on sessions whose mesh moved). A mesh file named where a session belongs is said
/// to be one. \throw IOError if the file cannot be read; InvalidInputError as parse_session.
Session read_session(const std::filesystem::path& path, std::vector<std::string>* warnings = nullptr);

/// read_session, and checks that the session's mesh file exists.
/// \throw MeshMissingError if the mesh file does not exist; IOError if the session file cannot
///        be read; InvalidInputError as parse_session.
Session load_session(const std::filesystem::path& path, std::vector<std::string>* warnings = nullptr);

/// Writes atomically (temporary file, fsync, rename): a failed save leaves the previous file.
/// Save → load → save gives byte-identical files.
/// \throw InvalidInputError as validate_session; IOError when the write fails.
void save_session(const std::filesystem::path& path, const Session& session);

/// Throws what save_session would for a session it refuses ("PATH: not saved: FIELD: ..."),
/// writing nothing: a save that writes a mesh or pose beside the session checks first, so a
/// refused session leaves no files of its own behind.
void check_session_savable(const std::filesystem::path& path, const Session& session);

struct LoadedSession {
  Session session;
  Mesh mesh;
  std::vector<std::string> warnings;  ///< from the session, the mesh reader and the pose file
  /// The saved pose (#V×3), when the session names one and it is this save's; a pose file
  /// that is missing, damaged or another save's is a warning, and the solve starts from rest.
  std::optional<Eigen::MatrixX3d> pose;
  bool relinked = false;  ///< the mesh had changed and was taken as it is (MeshChange::take_as_is)
  /// What the relink did (the mesh taken, a pose dropped): true until the session is saved.
  std::vector<std::string> relink_notes;
};

/// The session's mesh no longer matches its fingerprint (edited or replaced since the save).
class MeshMismatchError : public InvalidInputError {
 public:
  MeshMismatchError(const std::string& message, bool relinkable)
      : InvalidInputError(message), relinkable_(relinkable) {}
  /// The vertex count still matches, so relink_session could take the mesh as it is.
  [[nodiscard]] bool relinkable() const { return relinkable_; }

 private:
  bool relinkable_;
};

/// What open_session_with_mesh does with a mesh whose fingerprint is not the session's:
/// refuse it, or take it as it is when the vertex count matches (relink_session).
enum class MeshChange { refuse, take_as_is };

/// load_session + read_mesh + fingerprint check + the saved pose. With MeshChange::take_as_is
/// a changed mesh of the same vertex count is relinked (`relinked` set, relink_notes say so).
/// \throw MeshMismatchError when the mesh does not match the fingerprint (and is not taken):
///        "session S was made for a mesh with 620 vertices, 1236 faces, hash ...; but M has
///        ...". IOError and InvalidInputError from reading either file.
LoadedSession open_session_with_mesh(const std::filesystem::path& path, MeshChange change = MeshChange::refuse);

/// The session at `path` opened with the mesh at `mesh_path` in place of the one it names (gone,
/// or not the one it was made for): the user located the mesh. `relinked` is set and the
/// session names `mesh_path` from then on; relink_notes say what changed. A mesh that matches
/// the session's fingerprint keeps the saved pose; another of the same vertex count is taken
/// as it is (relink_session: the pose is dropped). The very file the session names opens as
/// open_session_with_mesh would (not relinked).
/// \throw MeshMismatchError (not relinkable) when the vertex count differs; IOError and
///        InvalidInputError from reading either file.
LoadedSession open_session_with_mesh_at(const std::filesystem::path& path, const std::filesystem::path& mesh_path);

/// Points `session` at `mesh_path`, whose mesh has fingerprint `actual` (an edited or moved copy
/// of the session's mesh: the groups name vertices by index): the fingerprint becomes `actual`
/// and a saved pose, made for the old mesh, is dropped; both, and a changed face count, are
/// added to `warnings`. \throw InvalidInputError when the vertex count differs (nothing changed).
void relink_session(Session& session, const std::filesystem::path& mesh_path, const MeshFingerprint& actual,
                    std::vector<std::string>& warnings);

/// The pose `session` (read from `session_path`, which messages name) names, for the mesh
/// whose rest positions are `rest`; nullopt when it names none, or when the file is missing,
/// damaged, another save's or absurdly far from the mesh: then a warning is added.
std::optional<Eigen::MatrixX3d> read_session_pose(const std::filesystem::path& session_path, const Session& session,
                                                  const Eigen::MatrixX3d& rest, std::vector<std::string>& warnings);

}  // namespace arapedit
