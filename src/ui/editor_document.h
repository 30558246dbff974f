#pragma once
// EditorDocument: everything the user edits and undo restores — the rest mesh, the session
// (handle groups, their transforms, solver settings) and the vertex selection — plus the edit
// operations on it. One snapshot per undo entry: the mesh is shared (immutable), the groups
// and the selection are copied (a few bytes per vertex).
//
// Edits validate their arguments and throw InvalidInputError naming the field; a failed edit
// leaves the document unchanged.
// Thread-safety: a plain value; the functions are reentrant.
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "geometry/mesh.h"
#include "session/session.h"
#include "ui/gizmo.h"
#include "ui/selection.h"

namespace arapedit::ui {

struct EditorDocument {
  std::shared_ptr<const Mesh> rest;  ///< never null in an opened document
  Session session;                   ///< groups, transforms, solver settings
  Selection selection;               ///< one flag per rest vertex
  int active_group = -1;             ///< index into session.groups, −1 for none
  /// In the undo history only: the pose on screen when the user left this state (null: not
  /// kept). Undo and redo solve from it, so they come back to the pose that was seen: ARAP has
  /// several minima, and a solve from another pose can settle in another one.
  std::shared_ptr<const Eigen::MatrixX3d> pose;
  /// With `pose`: it was the solve's converged answer to this state (and its energy, NaN when
  /// unknown), so coming back shows it as it is, without solving on from it.
  bool pose_converged = false;
  double pose_energy = std::numeric_limits<double>::quiet_NaN();
};

/// Anderson history of a document the editor starts (a mesh opened without a session). Drags
/// settle about three times sooner than with the paper's plain iterations (armadillo ×4: 2.96 s
/// and 109 iterations against 9.08 s and 436, `bench live`), and a long drag no longer ends at the
/// iteration cap. Sessions keep the history they were saved with.
inline constexpr int kNewDocumentAndersonHistory = 5;

/// A document for `mesh`: no groups, nothing selected, the session's mesh path and fingerprint
/// set, Anderson acceleration on (kNewDocumentAndersonHistory). \throw InvalidInputError for a
/// null mesh.
EditorDocument make_document(std::shared_ptr<const Mesh> mesh,
                             const std::filesystem::path& mesh_path);

/// Makes a group from the selected vertices and makes it active. Selected vertices that belong
/// to other groups move to the new group (a vertex is in at most one group; groups left empty
/// are removed). `current` (#V×3, the displayed pose) gives the new group a best-fit rigid
/// transform (rest → current) so creating a group on a posed mesh does not snap it back to rest.
/// Returns the new group's index. \throw InvalidInputError when nothing is selected or
/// `current` has the wrong size.
int add_group_from_selection(EditorDocument& doc, HandleRole role, const std::string& name,
                             const Eigen::MatrixX3d& current);

/// A group that a new group made from the selection takes vertices from.
struct GroupTakenFrom {
  int group = -1;     ///< index into session.groups (before the new group is made)
  int vertices = 0;   ///< how many of its vertices are selected
  bool emptied = false;  ///< all of them: the group will be removed
};
/// What add_group_from_selection would take from existing groups, in group order (empty when
/// the selection touches no group), so the editor can say so instead of silently shrinking them.
std::vector<GroupTakenFrom> groups_taken_by_selection(const EditorDocument& doc);

/// \throw InvalidInputError for an index out of range (for all functions taking `group`).
void delete_group(EditorDocument& doc, int group);
/// What a change of a group's vertices did: the group's index afterwards (groups emptied by
/// the change are removed before it) and how many vertices it gained or lost.
struct GroupMembershipChange {
  int group = -1;
  int vertices = 0;
};
/// Adds the selected vertices that are not yet the group's (taking them from other groups, as
/// a new group does; groups left empty are removed) and makes it active. Its transform stays,
/// so an added vertex goes where the transform takes its rest position. \throw
/// InvalidInputError when no selected vertex is outside the group.
GroupMembershipChange add_selection_to_group(EditorDocument& doc, int group);
/// Removes the selected vertices from the group and makes it active. \throw InvalidInputError
/// when none of its vertices is selected, or all are (that is deleting it, said so).
GroupMembershipChange remove_selection_from_group(EditorDocument& doc, int group);
/// Blanks around `name` are dropped; a name left empty, or one another group has, is refused
/// (messages and the history name groups by name: two alike could not be told apart).
/// Returns the name given.
std::string rename_group(EditorDocument& doc, int group, const std::string& name);
/// A colour that is the old role's default becomes the new role's (see group_role_color); a
/// colour the user chose stays.
void set_group_role(EditorDocument& doc, int group, HandleRole role);
/// Selects exactly the group's vertices and makes it active.
void select_group(EditorDocument& doc, int group);
/// The group containing `vertex`, or −1.
int group_of_vertex(const EditorDocument& doc, int vertex);
/// Back to rest: translation 0, rotation identity.
void reset_group_transform(EditorDocument& doc, int group);

/// Where the gizmo of `group` sits: at its pivot's current position, with the world axes or the
/// group's rotated axes (local).
GizmoPose group_gizmo_pose(const HandleGroup& group, GizmoSpace space);
/// `start` moved by a gizmo delta about the current pivot position (the rotation composes on
/// the left: R_new = ΔR · R, translation adds).
HandleGroup apply_delta(const HandleGroup& start, const GizmoDelta& delta);

/// A fresh default name: "group 1", "group 2", … not yet used by the document.
std::string next_group_name(const EditorDocument& doc, HandleRole role);

/// Makes `positions` (#V×3) the new rest mesh: every group keeps its vertices, its transform is
/// reset and its pivot moved to where it was displayed, so the targets equal `positions` at the
/// handles and nothing jumps. The fingerprint is updated (the mesh must be saved with the
/// session). \throw InvalidInputError for a wrong size or non-finite positions.
void apply_as_rest_pose(EditorDocument& doc, const Eigen::MatrixX3d& positions);

/// Best rigid motion (rotation R, translation t, least squares) mapping `from` rows onto `to`
/// rows (Kabsch). Reflections are excluded. Shapes: N×3 each, N ≥ 1.
struct RigidFit {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
};
RigidFit fit_rigid(const Eigen::MatrixX3d& from, const Eigen::MatrixX3d& to);

}  // namespace arapedit::ui
