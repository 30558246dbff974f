#include "ui/editor_document.h"

#include <algorithm>
#include <set>
#include <string>

#include <Eigen/SVD>

#include "geometry/errors.h"
#include "geometry/text_blanks.h"

namespace arapedit::ui {

namespace {

void check_group(const EditorDocument& doc, int group) {
  if (group < 0 || group >= static_cast<int>(doc.session.groups.size())) {
    throw InvalidInputError("groups[" + std::to_string(group) + "]: no such group (there are " +
                            std::to_string(doc.session.groups.size()) + ")");
  }
}

Eigen::Vector3d rest_centroid(const Mesh& mesh, const std::vector<int>& vertices) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int v : vertices) c += mesh.V.row(v).transpose();
  return vertices.empty() ? c : Eigen::Vector3d(c / static_cast<double>(vertices.size()));
}

}  // namespace

EditorDocument make_document(std::shared_ptr<const Mesh> mesh,
                             const std::filesystem::path& mesh_path) {
  if (!mesh) throw InvalidInputError("document: no mesh");
  EditorDocument doc;
  doc.session.mesh_path = mesh_path;
  doc.session.fingerprint = fingerprint_of(*mesh);
  doc.session.anderson_history = kNewDocumentAndersonHistory;
  doc.selection = Selection(mesh->num_vertices());
  doc.rest = std::move(mesh);
  return doc;
}

RigidFit fit_rigid(const Eigen::MatrixX3d& from, const Eigen::MatrixX3d& to) {
  if (from.rows() != to.rows() || from.rows() == 0) {
    throw InvalidInputError("fit_rigid: need the same number (≥ 1) of points on both sides");
  }
  const Eigen::RowVector3d cf = from.colwise().mean(), ct = to.colwise().mean();
  const Eigen::Matrix3d H = (from.rowwise() - cf).transpose() * (to.rowwise() - ct);
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  RigidFit fit;
  fit.rotation = svd.matrixV() * D * svd.matrixU().transpose();
  fit.translation = ct.transpose() - fit.rotation * cf.transpose();
  return fit;
}

std::string next_group_name(const EditorDocument& doc, HandleRole role) {
  const std::string base = role == HandleRole::anchor ? "anchor " : "handle ";
  std::set<std::string> used;
  for (const auto& g : doc.session.groups) used.insert(g.name);
  for (int i = 1;; ++i) {
    std::string name = base + std::to_string(i);
    if (!used.count(name)) return name;
  }
}

int add_group_from_selection(EditorDocument& doc, HandleRole role, const std::string& name,
                             const Eigen::MatrixX3d& current) {
  if (doc.selection.empty()) throw InvalidInputError("new group: no vertices are selected");
  if (current.rows() != doc.rest->V.rows()) {
    throw InvalidInputError("new group: the displayed pose has " +
                            std::to_string(current.rows()) + " vertices, the mesh " +
                            std::to_string(doc.rest->V.rows()));
  }
  const std::vector<int> vertices = doc.selection.indices();
  std::vector<std::uint8_t> taken(static_cast<std::size_t>(doc.rest->num_vertices()), 0);
  for (int v : vertices) taken[static_cast<std::size_t>(v)] = 1;

  std::vector<HandleGroup> groups;
  for (HandleGroup g : doc.session.groups) {
    std::erase_if(g.vertices, [&](int v) { return taken[static_cast<std::size_t>(v)] != 0; });
    if (!g.vertices.empty()) groups.push_back(std::move(g));
  }

  HandleGroup group;
  group.name = name.empty() ? next_group_name(doc, role) : name;
  group.vertices = vertices;
  group.role = role;
  group.pivot = rest_centroid(*doc.rest, vertices);
  group.color = unused_role_color(role, groups);
  if (role == HandleRole::movable) {
    Eigen::MatrixX3d from(static_cast<Eigen::Index>(vertices.size()), 3);
    Eigen::MatrixX3d to(from.rows(), 3);
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      from.row(static_cast<Eigen::Index>(i)) = doc.rest->V.row(vertices[i]);
      to.row(static_cast<Eigen::Index>(i)) = current.row(vertices[i]);
    }
    if (from != to) {
      const RigidFit fit = fit_rigid(from, to);
      group.rotation = Eigen::Quaterniond(fit.rotation).normalized();
      // target = pivot + R (p − pivot) + t_group must equal R p + t_fit.
      group.translation = fit.rotation * group.pivot + fit.translation - group.pivot;
    }
  }
  groups.push_back(std::move(group));
  doc.session.groups = std::move(groups);
  doc.active_group = static_cast<int>(doc.session.groups.size()) - 1;
  return doc.active_group;
}

std::vector<GroupTakenFrom> groups_taken_by_selection(const EditorDocument& doc) {
  std::vector<GroupTakenFrom> taken;
  const auto& groups = doc.session.groups;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    int count = 0;
    for (int v : groups[g].vertices) count += doc.selection.contains(v) ? 1 : 0;
    if (count > 0)
      taken.push_back({static_cast<int>(g), count, count == static_cast<int>(groups[g].vertices.size())});
  }
  return taken;
}

GroupMembershipChange add_selection_to_group(EditorDocument& doc, int group) {
  check_group(doc, group);
  const std::string name = doc.session.groups[static_cast<std::size_t>(group)].name;
  std::vector<std::uint8_t> in_group(static_cast<std::size_t>(doc.rest->num_vertices()), 0);
  for (int v : doc.session.groups[static_cast<std::size_t>(group)].vertices) in_group[static_cast<std::size_t>(v)] = 1;
  std::vector<int> added;
  for (int v : doc.selection.indices())
    if (!in_group[static_cast<std::size_t>(v)]) added.push_back(v);
  if (added.empty())
    throw InvalidInputError(doc.selection.empty() ? "add to '" + name + "': no vertices are selected"
                                                  : "add to '" + name + "': every selected vertex is in it already");
  std::vector<std::uint8_t> moving(in_group.size(), 0);
  for (int v : added) moving[static_cast<std::size_t>(v)] = 1;
  std::vector<HandleGroup> groups;
  int index = -1;
  for (std::size_t g = 0; g < doc.session.groups.size(); ++g) {
    HandleGroup kept = doc.session.groups[g];
    if (static_cast<int>(g) == group) {
      kept.vertices.insert(kept.vertices.end(), added.begin(), added.end());
      std::sort(kept.vertices.begin(), kept.vertices.end());
      index = static_cast<int>(groups.size());
    } else {
      std::erase_if(kept.vertices, [&](int v) { return moving[static_cast<std::size_t>(v)] != 0; });
      if (kept.vertices.empty()) continue;
    }
    groups.push_back(std::move(kept));
  }
  doc.session.groups = std::move(groups);
  doc.active_group = index;
  return {index, static_cast<int>(added.size())};
}

GroupMembershipChange remove_selection_from_group(EditorDocument& doc, int group) {
  check_group(doc, group);
  HandleGroup& g = doc.session.groups[static_cast<std::size_t>(group)];
  std::vector<int> kept;
  for (int v : g.vertices)
    if (!doc.selection.contains(v)) kept.push_back(v);
  const int removed = static_cast<int>(g.vertices.size() - kept.size());
  if (removed == 0) throw InvalidInputError("remove from '" + g.name + "': none of its vertices is selected");
  if (kept.empty())
    throw InvalidInputError("remove from '" + g.name + "': every one of its vertices is selected (delete the group instead)");
  g.vertices = std::move(kept);
  doc.active_group = group;
  return {group, removed};
}

void delete_group(EditorDocument& doc, int group) {
  check_group(doc, group);
  doc.session.groups.erase(doc.session.groups.begin() + group);
  if (doc.active_group == group) {
    doc.active_group = -1;
  } else if (doc.active_group > group) {
    --doc.active_group;
  }
}

std::string rename_group(EditorDocument& doc, int group, const std::string& typed) {
  check_group(doc, group);
  const std::string name(trim_blanks(typed));
  if (name.empty()) throw InvalidInputError("a group needs a name");
  for (std::size_t g = 0; g < doc.session.groups.size(); ++g)
    if (static_cast<int>(g) != group && doc.session.groups[g].name == name)
      throw InvalidInputError("another group is already named '" + name + "'");
  doc.session.groups[static_cast<std::size_t>(group)].name = name;
  return name;
}

void set_group_role(EditorDocument& doc, int group, HandleRole role) {
  check_group(doc, group);
  HandleGroup& g = doc.session.groups[static_cast<std::size_t>(group)];
  if (g.role == role) return;
  // A default colour follows the role (an orange anchor reads as movable); a chosen one stays.
  if (is_role_default_color(g.role, g.color)) g.color = unused_role_color(role, doc.session.groups, group);
  g.role = role;
}

void select_group(EditorDocument& doc, int group) {
  check_group(doc, group);
  doc.selection.apply(SelectionOp::replace, doc.session.groups[static_cast<std::size_t>(group)].vertices);
  doc.active_group = group;
}

int group_of_vertex(const EditorDocument& doc, int vertex) {
  for (std::size_t g = 0; g < doc.session.groups.size(); ++g) {
    const auto& vs = doc.session.groups[g].vertices;
    if (std::find(vs.begin(), vs.end(), vertex) != vs.end()) return static_cast<int>(g);
  }
  return -1;
}

void reset_group_transform(EditorDocument& doc, int group) {
  check_group(doc, group);
  auto& g = doc.session.groups[static_cast<std::size_t>(group)];
  g.translation.setZero();
  g.rotation = Eigen::Quaterniond::Identity();
}

GizmoPose group_gizmo_pose(const HandleGroup& group, GizmoSpace space) {
  GizmoPose pose;
  pose.origin = group.pivot + group.translation;
  if (space == GizmoSpace::local) pose.axes = group.rotation.normalized().toRotationMatrix();
  return pose;
}

HandleGroup apply_delta(const HandleGroup& start, const GizmoDelta& delta) {
  HandleGroup g = start;
  if (delta.angle != 0.0) g.rotation = (delta.rotation * start.rotation).normalized();
  g.translation = start.translation + delta.translation;
  return g;
}

void apply_as_rest_pose(EditorDocument& doc, const Eigen::MatrixX3d& positions) {
  if (positions.rows() != doc.rest->V.rows()) {
    throw InvalidInputError("apply as rest pose: the pose has " + std::to_string(positions.rows()) +
                            " vertices, the mesh " + std::to_string(doc.rest->V.rows()));
  }
  if (!positions.allFinite()) throw InvalidInputError("apply as rest pose: the pose is not finite");
  auto mesh = std::make_shared<Mesh>(*doc.rest);
  mesh->V = positions;
  // Normals read from the file describe the old shape; the renderer recomputes its own.
  mesh->N.resize(0, 3);
  mesh->F_normal.resize(0, 3);
  for (auto& g : doc.session.groups) {
    if (g.role == HandleRole::movable) g.pivot = g.pivot + g.translation;
    g.translation.setZero();
    g.rotation = Eigen::Quaterniond::Identity();
  }
  doc.session.fingerprint = fingerprint_of(*mesh);
  doc.rest = std::move(mesh);
}

}  // namespace arapedit::ui
