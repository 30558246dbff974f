#include "bench/bench_scenario.h"

#include <algorithm>

#include "bench/text_format.h"
#include "geometry/errors.h"
#include "geometry/mesh_io.h"
#include "geometry/procedural_shapes.h"
#include "session/constraints_file.h"
#include "solver/benchmark_scenario.h"

namespace arapedit::bench {
namespace {

/// Applies the shared rule (solver/benchmark_scenario.h) and splits fixed from handles.
BenchScenario scenario_from_rule(std::string name, Mesh mesh) {
  const BenchmarkScenario rule = make_benchmark_scenario(mesh);
  BenchScenario s;
  s.name = std::move(name);
  s.fixed = rule.fixed;
  s.handles = rule.handle;
  // The rule lists the fixed vertices' targets first, then the handles'.
  s.handle_targets = rule.constraints.targets.bottomRows(static_cast<Eigen::Index>(rule.handle.size()));
  s.cgal_iteration_cap = default_cgal_iteration_cap(mesh.num_vertices());
  s.description = count_text(mesh.num_vertices()) + " vertices, " + count_text(mesh.num_faces()) +
                  " triangles; lowest 5% by y fixed (" + count_text(static_cast<long long>(s.fixed.size())) +
                  "), highest 5% (" + count_text(static_cast<long long>(s.handles.size())) +
                  ") rotated 45° about z and moved 0.25 × bbox diagonal along +x";
  s.mesh = std::move(mesh);
  return s;
}

}  // namespace

const std::vector<std::string>& standard_scenario_names() {
  static const std::vector<std::string> names = {"armadillo", "armadillo4", "armadillo16"};
  return names;
}

int default_cgal_iteration_cap(int num_vertices) {
  if (num_vertices <= 100000) return 600;
  if (num_vertices <= 400000) return 200;
  return 50;
}

BenchScenario make_standard_scenario(const std::string& name,
                                     const std::filesystem::path& meshes_dir) {
  int levels = -1;
  if (name == "armadillo") levels = 0;
  if (name == "armadillo4") levels = 1;
  if (name == "armadillo16") levels = 2;
  if (levels < 0) {
    throw InvalidInputError("bench: unknown scenario '" + name +
                            "' (expected armadillo, armadillo4, armadillo16 or all)");
  }
  Mesh mesh = read_mesh(meshes_dir / "armadillo.obj");
  for (int k = 0; k < levels; ++k) mesh = subdivide_midpoint(mesh);
  BenchScenario s = scenario_from_rule(name, std::move(mesh));
  if (levels > 0) s.description = "armadillo subdivided " + std::string(levels == 1 ? "once" : "twice") + ": " + s.description;
  return s;
}

BenchScenario make_file_scenario(const std::filesystem::path& mesh_path,
                                 const std::filesystem::path& constraints_path) {
  BenchScenario s;
  s.mesh = read_mesh(mesh_path);
  std::vector<int> lines;
  const Constraints c = read_constraints_file(constraints_path, s.mesh.num_vertices(), &lines);
  refuse_far_targets(c, lines, s.mesh.V, constraints_path);
  std::vector<Eigen::Index> moved_rows;
  for (std::size_t k = 0; k < c.indices.size(); ++k) {
    const auto r = static_cast<Eigen::Index>(k);
    if (c.targets.row(r) == s.mesh.V.row(c.indices[k])) {
      s.fixed.push_back(c.indices[k]);
    } else {
      s.handles.push_back(c.indices[k]);
      moved_rows.push_back(r);
    }
  }
  s.handle_targets.resize(static_cast<Eigen::Index>(moved_rows.size()), 3);
  for (std::size_t k = 0; k < moved_rows.size(); ++k) {
    s.handle_targets.row(static_cast<Eigen::Index>(k)) = c.targets.row(moved_rows[k]);
  }
  s.name = mesh_path.stem().string();
  s.cgal_iteration_cap = default_cgal_iteration_cap(s.mesh.num_vertices());
  s.description = mesh_path.string() + " (" + count_text(s.mesh.num_vertices()) + " vertices, " +
                  count_text(s.mesh.num_faces()) + " triangles) with " + constraints_path.string() +
                  " (" + count_text(static_cast<long long>(s.fixed.size())) + " fixed, " +
                  count_text(static_cast<long long>(s.handles.size())) + " moved)";
  return s;
}

BenchScenario make_smoke_scenario() {
  // The demo bar stood upright (x → y, a proper rotation, so orientation is kept): the rule
  // then fixes its bottom end and twists and shifts its top end, the paper's bar test.
  Mesh bar = make_bar(BarShape{});
  const Eigen::MatrixX3d V = bar.V;
  bar.V.col(0) = -V.col(1);
  bar.V.col(1) = V.col(0);
  BenchScenario s = scenario_from_rule("smoke", std::move(bar));
  s.description = "generated upright bar: " + s.description;
  return s;
}

}  // namespace arapedit::bench
