// Rules shared by load and save (validate_session), and what a session means for the solver.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>
#include <vector>

#include "geometry/number_parsing.h"
#include "geometry/errors.h"
#include "session/session.h"

namespace arapedit {
namespace {

[[noreturn]] void fail(const std::string& field, const std::string& problem) {
  throw InvalidInputError(field + ": " + problem);
}

void require_finite(const Eigen::Vector3d& v, const std::string& field) {
  for (int c = 0; c < 3; ++c)
    if (!std::isfinite(v[c])) fail(field + "[" + std::to_string(c) + "]", "is not finite (NaN or Inf)");
}

void validate_group_vectors(const HandleGroup& g, const std::string& at) {
  require_finite(g.translation, at + ".translation");
  require_finite(g.pivot, at + ".pivot");
  const Eigen::Vector4d q = g.rotation.coeffs();
  if (!q.allFinite()) fail(at + ".rotation", "is not finite (NaN or Inf)");
  if (q.stableNorm() < 1e-6) fail(at + ".rotation", "quaternion has zero length");
  require_finite(g.color, at + ".color");
  for (int c = 0; c < 3; ++c)
    if (g.color[c] < 0.0 || g.color[c] > 1.0)
      fail(at + ".color[" + std::to_string(c) + "]", "must be in [0, 1], got " + number_text(g.color[c]));
}

// Sort-based so the work is bounded by the listed vertices, not by a (possibly hostile)
// vertex count.
void validate_group_membership(const Session& s) {
  const int n = s.fingerprint.vertex_count;
  struct Entry { int vertex, group, position; };
  std::vector<Entry> entries;
  for (std::size_t gi = 0; gi < s.groups.size(); ++gi) {
    const auto& verts = s.groups[gi].vertices;
    for (std::size_t k = 0; k < verts.size(); ++k) {
      const int v = verts[k];
      if (v < 0 || v >= n)
        fail("groups[" + std::to_string(gi) + "].vertices[" + std::to_string(k) + "]",
             "vertex index " + std::to_string(v) + " is outside [0, " + std::to_string(n) +
                 ") (the mesh has " + std::to_string(n) + " vertices)");
      entries.push_back({v, static_cast<int>(gi), static_cast<int>(k)});
    }
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    return std::tie(a.vertex, a.group, a.position) < std::tie(b.vertex, b.group, b.position);
  });
  for (std::size_t i = 1; i < entries.size(); ++i) {
    const Entry& first = entries[i - 1];
    const Entry& again = entries[i];
    if (first.vertex != again.vertex) continue;
    const std::string at = "groups[" + std::to_string(again.group) + "].vertices[" + std::to_string(again.position) + "]";
    if (first.group == again.group)
      fail(at, "vertex " + std::to_string(again.vertex) + " is listed twice in this group (also at vertices[" +
                   std::to_string(first.position) + "])");
    fail(at, "vertex " + std::to_string(again.vertex) + " is already in groups[" + std::to_string(first.group) +
                 "] ('" + s.groups[static_cast<std::size_t>(first.group)].name + "'); a vertex can be in one group only");
  }
}

void validate_solver(const Session& s) {
  const SolverSettings& st = s.solver;
  const int n = s.fingerprint.vertex_count;
  if (s.max_iterations < 1) fail("solver.max_iterations", "must be >= 1, got " + std::to_string(s.max_iterations));
  if (!std::isfinite(s.tolerance) || s.tolerance < 0.0) fail("solver.tolerance", "must be a finite number >= 0");
  if (s.anderson_history < 0 || s.anderson_history > kMaxAndersonHistory)
    fail("solver.anderson_history",
         "must be in [0, " + std::to_string(kMaxAndersonHistory) + "], got " + std::to_string(s.anderson_history));
  // Every energy's parameter is saved; the upper bounds, the solver's, apply to the energy in
  // use only (a session made before them may carry a large value for an energy it does not use).
  if (!std::isfinite(st.sr_alpha) || st.sr_alpha < 0.0) fail("solver.sr_alpha", "must be a finite number >= 0");
  if (st.energy == EnergyVariant::sr_arap && st.sr_alpha > kMaxSrAlpha)
    fail("solver.sr_alpha", "must be in [0, " + number_text(kMaxSrAlpha) + "] for sr-arap, got " +
                                exact_number_text(st.sr_alpha));
  if (st.ring_radius < 1 || st.ring_radius > kMaxRingRadius)
    fail("solver.ring_radius",
         "must be in [1, " + std::to_string(kMaxRingRadius) + "], got " + std::to_string(st.ring_radius));
  if (!std::isfinite(st.material_lambda) || st.material_lambda <= 0.0)
    fail("solver.material_lambda", "must be a finite number > 0");
  if (st.energy == EnergyVariant::material && st.material_lambda > kMaxMaterialLambda)
    fail("solver.material_lambda", "must be in (0, " + number_text(kMaxMaterialLambda) + "] for material, got " +
                                       exact_number_text(st.material_lambda));
  if (!st.vertex_stiffness.empty()) {
    if (st.vertex_stiffness.size() != static_cast<std::size_t>(n))
      fail("solver.vertex_stiffness", "has " + std::to_string(st.vertex_stiffness.size()) +
                                          " entries but the mesh has " + std::to_string(n) + " vertices");
    for (std::size_t i = 0; i < st.vertex_stiffness.size(); ++i)
      if (!(st.vertex_stiffness[i] >= kMinVertexStiffness && st.vertex_stiffness[i] <= kMaxVertexStiffness))
        fail("solver.vertex_stiffness[" + std::to_string(i) + "]",
             "must be in [" + number_text(kMinVertexStiffness) + ", " + number_text(kMaxVertexStiffness) + "], got " +
                 exact_number_text(st.vertex_stiffness[i]));
  }
  if (!st.vertex_ring_radius.empty()) {
    if (st.vertex_ring_radius.size() != static_cast<std::size_t>(n))
      fail("solver.vertex_ring_radius", "has " + std::to_string(st.vertex_ring_radius.size()) +
                                            " entries but the mesh has " + std::to_string(n) + " vertices");
    for (std::size_t i = 0; i < st.vertex_ring_radius.size(); ++i)
      if (st.vertex_ring_radius[i] < 1 || st.vertex_ring_radius[i] > kMaxRingRadius)
        fail("solver.vertex_ring_radius[" + std::to_string(i) + "]",
             "must be in [1, " + std::to_string(kMaxRingRadius) + "], got " + std::to_string(st.vertex_ring_radius[i]));
  }
}

void validate_camera(const SessionCamera& c) {
  require_finite(c.target, "camera.target");
  if (!std::isfinite(c.yaw_degrees)) fail("camera.yaw_degrees", "is not finite (NaN or Inf)");
  if (!std::isfinite(c.pitch_degrees)) fail("camera.pitch_degrees", "is not finite (NaN or Inf)");
  if (!std::isfinite(c.distance) || c.distance <= 0.0) fail("camera.distance", "must be a finite number > 0");
  if (!std::isfinite(c.fov_degrees) || c.fov_degrees <= 0.0 || c.fov_degrees >= 180.0)
    fail("camera.fov_degrees", "must be in (0, 180)");
}

}  // namespace

void validate_session(const Session& s) {
  if (s.mesh_path.empty()) fail("mesh.path", "is empty");
  if (s.fingerprint.vertex_count < 0) fail("mesh.vertex_count", "must be >= 0");
  if (s.fingerprint.face_count < 0) fail("mesh.face_count", "must be >= 0");
  validate_solver(s);
  for (std::size_t gi = 0; gi < s.groups.size(); ++gi)
    validate_group_vectors(s.groups[gi], "groups[" + std::to_string(gi) + "]");
  validate_group_membership(s);
  if (s.camera) validate_camera(*s.camera);
}

SolveOptions session_solve_options(const Session& session) {
  SolveOptions options;
  options.max_iterations = session.max_iterations;
  options.relative_tolerance = session.tolerance;
  options.anderson_history = session.anderson_history;
  return options;
}

std::string too_far_from_mesh(const Eigen::Vector3d& point, const BoundingBox& box) {
  const double size = std::max(box.diagonal(), 1e-300);
  const double distance = (point - box.center()).stableNorm();
  if (distance <= kFarTargetMeshSizes * size) return {};
  if (!(box.diagonal() > 0.0))
    return number_text(distance) + " from the mesh's centre, and the mesh has no extent (all its vertices coincide)";
  return number_text(distance) + " from the mesh's centre, over a million times the mesh's size (" + number_text(size) +
         ")";
}

std::string far_target_of_group(const HandleGroup& group, const Eigen::MatrixX3d& rest, const BoundingBox& box) {
  if (group.role == HandleRole::anchor) return {};  // at rest
  for (const int v : group.vertices) {
    const Eigen::Vector3d target = group.target_of(rest.row(v).transpose());
    if (!target.allFinite()) return "vertex " + std::to_string(v) + " at a target that is not finite";
    if (const std::string far = too_far_from_mesh(target, box); !far.empty())
      return "vertex " + std::to_string(v) + " " + far;
  }
  return {};
}

Constraints session_constraints(const Session& session, const Eigen::MatrixX3d& rest, const std::string& source) {
  if (!source.empty()) {
    try {
      return session_constraints(session, rest);
    } catch (const InvalidInputError& e) {
      throw InvalidInputError(source + ": " + e.what());
    }
  }
  if (rest.rows() != session.fingerprint.vertex_count)
    throw InvalidInputError("session constraints: the rest pose has " + std::to_string(rest.rows()) +
                            " vertices but the session's mesh has " +
                            std::to_string(session.fingerprint.vertex_count));
  std::size_t total = 0;
  for (const auto& g : session.groups) total += g.vertices.size();
  Constraints c;
  c.indices.reserve(total);
  c.targets.resize(static_cast<Eigen::Index>(total), 3);
  std::vector<char> taken(static_cast<std::size_t>(rest.rows()), 0);
  // A target over a million mesh sizes away is a mistyped transform, not a pose (as for a saved
  // pose's vertices): refused here, naming the group, for the editor, deform and render alike.
  const BoundingBox box = bounding_box(rest);
  for (std::size_t gi = 0; gi < session.groups.size(); ++gi) {
    const HandleGroup& g = session.groups[gi];
    for (std::size_t k = 0; k < g.vertices.size(); ++k) {
      const int v = g.vertices[k];
      const std::string at = "groups[" + std::to_string(gi) + "].vertices[" + std::to_string(k) + "]";
      if (v < 0 || v >= rest.rows())
        fail(at, "vertex index " + std::to_string(v) + " is outside [0, " + std::to_string(rest.rows()) + ")");
      if (taken[static_cast<std::size_t>(v)]) fail(at, "vertex " + std::to_string(v) + " is in two groups");
      taken[static_cast<std::size_t>(v)] = 1;
      const Eigen::Vector3d target = g.target_of(rest.row(v).transpose());
      if (!target.allFinite()) fail(at, "target is not finite (check the group's transform)");
      if (const std::string far = too_far_from_mesh(target, box); !far.empty())
        fail("groups[" + std::to_string(gi) + "] ('" + g.name + "')",
             "its transform puts vertex " + std::to_string(v) + " " + far);
      c.targets.row(static_cast<Eigen::Index>(c.indices.size())) = target.transpose();
      c.indices.push_back(v);
    }
  }
  return c;
}

}  // namespace arapedit
