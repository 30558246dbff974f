// Issue 9's degenerate inputs the other solver tests do not cover: non-manifold edges (three
// sheets on one edge), non-manifold vertices (two solids touching at one vertex), duplicate
// vertices (a seam of coincident, unconnected copies) and a triangle soup. Every energy
// variant must return finite positions, meet the constraints exactly, never raise the energy
// and say how it stopped.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "geometry/mesh_topology.h"
#include "geometry/procedural_shapes.h"
#include "solver/arap_solver.h"
#include "solver_test_helpers.h"

using namespace arapedit;

namespace {

// Appends `part` to `mesh`, its vertex i becoming `remap[i]` when given (>= 0), else new.
void append(Mesh& mesh, const Mesh& part, const std::vector<int>& remap = {}) {
  std::vector<int> index(static_cast<std::size_t>(part.V.rows()));
  std::vector<Eigen::RowVector3d> added;
  int next = static_cast<int>(mesh.V.rows());
  for (Eigen::Index i = 0; i < part.V.rows(); ++i) {
    const int shared = i < static_cast<Eigen::Index>(remap.size()) ? remap[static_cast<std::size_t>(i)] : -1;
    if (shared >= 0) {
      index[static_cast<std::size_t>(i)] = shared;
    } else {
      index[static_cast<std::size_t>(i)] = next++;
      added.push_back(part.V.row(i));
    }
  }
  Eigen::MatrixX3d V(mesh.V.rows() + static_cast<Eigen::Index>(added.size()), 3);
  V.topRows(mesh.V.rows()) = mesh.V;
  for (std::size_t k = 0; k < added.size(); ++k) V.row(mesh.V.rows() + static_cast<Eigen::Index>(k)) = added[k];
  Eigen::MatrixX3i F(mesh.F.rows() + part.F.rows(), 3);
  F.topRows(mesh.F.rows()) = mesh.F;
  for (Eigen::Index f = 0; f < part.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) F(mesh.F.rows() + f, k) = index[static_cast<std::size_t>(part.F(f, k))];
  mesh.V = V;
  mesh.F = F;
}

Mesh rotated_about_x(Mesh m, double degrees) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(degrees * M_PI / 180.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
  m.V = (m.V * R.transpose()).eval();
  return m;
}

// Three 8×5 sheets sharing their y = 0 row (a book with three pages): each of the 7 spine
// edges borders one triangle of every sheet, three in all, so they are non-manifold.
Mesh three_sheets_on_one_edge() {
  const Mesh sheet = make_plane_grid(8, 5, 2.0, 1.0);
  std::vector<int> spine(static_cast<std::size_t>(sheet.V.rows()), -1);
  for (int i = 0; i < 8; ++i) spine[static_cast<std::size_t>(i)] = i;  // row y = 0 comes first
  Mesh book = sheet;
  append(book, rotated_about_x(sheet, 120.0), spine);
  append(book, rotated_about_x(sheet, 240.0), spine);
  return book;
}

// Two bars touching at one corner vertex (a bowtie of solids).
Mesh two_bars_sharing_a_vertex(int& shared_vertex) {
  const Mesh a = make_bar({6, 2, 2, 3.0, 1.0, 1.0});
  Mesh b = a;
  // b's corner at the origin lands on a's corner at (3, 1, 1).
  b.V = (b.V.rowwise() + Eigen::RowVector3d(3.0, 1.0, 1.0)).eval();
  int corner_a = -1, corner_b = -1;
  for (int v = 0; v < a.num_vertices(); ++v) {
    if ((a.V.row(v) - Eigen::RowVector3d(3.0, 1.0, 1.0)).norm() < 1e-12) corner_a = v;
    if (a.V.row(v).norm() < 1e-12) corner_b = v;
  }
  REQUIRE(corner_a >= 0);
  REQUIRE(corner_b >= 0);
  std::vector<int> remap(static_cast<std::size_t>(b.V.rows()), -1);
  remap[static_cast<std::size_t>(corner_b)] = corner_a;
  Mesh both = a;
  append(both, b, remap);
  shared_vertex = corner_a;
  return both;
}

// A plane cut along x = 1 into two halves whose seam vertices are coincident copies.
Mesh plane_with_duplicated_seam() {
  Mesh left = make_plane_grid(5, 5, 1.0, 1.0);
  Mesh right = left;
  right.V.col(0).array() += 1.0;
  append(left, right);
  return left;
}

// Every triangle its own three vertices, many at identical positions.
Mesh triangle_soup() {
  const Mesh grid = make_plane_grid(6, 6, 1.0, 1.0);
  Mesh soup;
  soup.V.resize(grid.F.rows() * 3, 3);
  soup.F.resize(grid.F.rows(), 3);
  for (Eigen::Index f = 0; f < grid.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      soup.V.row(3 * f + k) = grid.V.row(grid.F(f, k));
      soup.F(f, k) = static_cast<int>(3 * f + k);
    }
  return soup;
}

// Vertices with x below `low` held, above `high` lifted along z by `lift` and turned 30°.
Constraints ends(const Mesh& mesh, double low, double high, double lift) {
  Constraints c;
  std::vector<Eigen::RowVector3d> targets;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI / 6.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const Eigen::Vector3d p = mesh.V.row(v).transpose();
    if (p.x() <= low) {
      c.indices.push_back(v);
      targets.push_back(p.transpose());
    } else if (p.x() >= high) {
      c.indices.push_back(v);
      targets.push_back((R * p + Eigen::Vector3d(0.0, 0.0, lift)).transpose());
    }
  }
  c.targets.resize(static_cast<Eigen::Index>(targets.size()), 3);
  for (std::size_t k = 0; k < targets.size(); ++k) c.targets.row(static_cast<Eigen::Index>(k)) = targets[k];
  return c;
}

void check_every_energy(const Mesh& mesh, const Constraints& c, const std::string& what) {
  for (const EnergyVariant energy : test::all_variants()) {
    CAPTURE(what);
    CAPTURE(to_string(energy));
    const SolverSettings settings = test::settings_for(energy);
    SolveOptions options;
    options.max_iterations = 60;
    PrecomputeReport report;
    const SolveResult result = deform(mesh, c, settings, options, &report);
    REQUIRE(result.positions.rows() == mesh.V.rows());
    CHECK(result.positions.allFinite());
    CHECK((result.status == SolveStatus::converged || result.status == SolveStatus::iteration_cap));
    for (std::size_t k = 0; k < c.indices.size(); ++k)
      CHECK(result.positions.row(c.indices[k]) == c.targets.row(static_cast<Eigen::Index>(k)));
    CHECK(std::isfinite(result.energy));
    test::check_monotone(result, 1e-9);
    CHECK(result.energy < result.initial_energy);  // the pose did relax
  }
}

}  // namespace

TEST_CASE("non-manifold edges: three sheets on one spine deform in every energy") {
  const Mesh book = three_sheets_on_one_edge();
  REQUIRE_FALSE(is_closed_oriented(book.F));
  check_every_energy(book, ends(book, 1e-9, 2.0 - 1e-9, 0.4), "three sheets");
}

TEST_CASE("a non-manifold vertex: two bars touching at one corner deform in every energy") {
  int shared = -1;
  const Mesh bowtie = two_bars_sharing_a_vertex(shared);
  CHECK(bowtie.num_vertices() == 2 * make_bar({6, 2, 2, 3.0, 1.0, 1.0}).num_vertices() - 1);
  check_every_energy(bowtie, ends(bowtie, 1e-9, 6.0 - 1e-9, 0.5), "bowtie");
}

TEST_CASE("duplicate vertices: a seam of coincident copies; the half without constraints stays at rest") {
  const Mesh seam = plane_with_duplicated_seam();
  // Only the left half is constrained: its left edge held, its seam lifted.
  const Constraints c = ends(seam, 1e-9, 1.0 - 1e-9, 0.2);
  Constraints left;
  std::vector<Eigen::RowVector3d> targets;
  for (std::size_t k = 0; k < c.indices.size(); ++k) {
    if (c.indices[k] < 25) {  // the first grid's 5×5 vertices
      left.indices.push_back(c.indices[k]);
      targets.push_back(c.targets.row(static_cast<Eigen::Index>(k)));
    }
  }
  left.targets.resize(static_cast<Eigen::Index>(targets.size()), 3);
  for (std::size_t k = 0; k < targets.size(); ++k) left.targets.row(static_cast<Eigen::Index>(k)) = targets[k];
  check_every_energy(seam, left, "seam");
  PrecomputeReport report;
  const SolveResult result = deform(seam, left, {}, {}, &report);
  CHECK(report.unconstrained_components == 1);
  CHECK(result.positions.bottomRows(25) == seam.V.bottomRows(25));  // held where it was
}

TEST_CASE("a triangle soup: every triangle its own component") {
  const Mesh soup = triangle_soup();
  // Constrain two corners of every triangle: each moves rigidly with its constraints.
  Constraints c;
  c.targets.resize(2 * soup.F.rows(), 3);
  for (Eigen::Index f = 0; f < soup.F.rows(); ++f)
    for (int k = 0; k < 2; ++k) {
      c.indices.push_back(soup.F(f, k));
      c.targets.row(2 * f + k) = soup.V.row(soup.F(f, k)) + Eigen::RowVector3d(0.0, 0.0, 0.5);
    }
  for (const EnergyVariant energy : test::all_variants()) {
    CAPTURE(to_string(energy));
    const SolveResult result = deform(soup, c, test::settings_for(energy));
    REQUIRE(result.positions.allFinite());
    // Each triangle moves rigidly (its free corner may turn about the constrained edge: every
    // such pose has zero energy), so the free corner keeps its distances to the other two.
    double worst = 0.0;
    for (Eigen::Index f = 0; f < soup.F.rows(); ++f) {
      const int free = soup.F(f, 2);
      for (int k = 0; k < 2; ++k) {
        const int fixed = soup.F(f, k);
        const double rest = (soup.V.row(free) - soup.V.row(fixed)).norm();
        worst = std::max(worst, std::abs((result.positions.row(free) - result.positions.row(fixed)).norm() - rest) / rest);
      }
    }
    MESSAGE("worst relative edge-length change: " << worst);
    CHECK(worst < 1e-3);
  }
}
