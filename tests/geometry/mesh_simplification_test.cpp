#include <doctest/doctest.h>

#include <algorithm>
#include <set>
#include <utility>

#include <Eigen/Geometry>

#include "geometry/errors.h"
#include "geometry/mesh_io.h"
#include "geometry/mesh_simplification.h"
#include "geometry/mesh_topology.h"
#include "geometry/procedural_shapes.h"
#include "test_support.h"

using arapedit::simplify_by_vertex_removal;
using arapedit::SimplificationOptions;

namespace {

double signed_volume(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  double volume = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    volume += V.row(F(f, 0)).dot(V.row(F(f, 1)).cross(V.row(F(f, 2)))) / 6.0;
  return volume;
}

double area(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  double total = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    total += 0.5 * (V.row(F(f, 1)) - V.row(F(f, 0))).cross(V.row(F(f, 2)) - V.row(F(f, 0))).norm();
  return total;
}

// Distance from p to triangle abc (Ericson, Real-Time Collision Detection, 5.1.5).
double point_triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

// The largest distance from an input vertex to the simplified surface (brute force).
double max_vertex_distance(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& coarse) {
  double worst = 0.0;
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    double best = 1e300;
    for (Eigen::Index f = 0; f < coarse.rows(); ++f)
      best = std::min(best, point_triangle_distance(V.row(v), V.row(coarse(f, 0)), V.row(coarse(f, 1)),
                                                    V.row(coarse(f, 2))));
    worst = std::max(worst, best);
  }
  return worst;
}

bool has_degenerate_face(const Eigen::MatrixX3i& F) {
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (F(f, 0) == F(f, 1) || F(f, 1) == F(f, 2) || F(f, 0) == F(f, 2)) return true;
  return false;
}

std::set<std::pair<int, int>> boundary_edges(const Eigen::MatrixX3i& F) {
  std::set<std::pair<int, int>> directed;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) directed.emplace(F(f, k), F(f, (k + 1) % 3));
  std::set<std::pair<int, int>> boundary;
  for (const auto& [a, b] : directed)
    if (!directed.contains({b, a})) boundary.emplace(a, b);
  return boundary;
}

}  // namespace

TEST_CASE("simplify: a closed mesh stays closed, outward and close to the original") {
  const arapedit::Mesh cactus = arapedit::make_cactus(1);
  REQUIRE(arapedit::is_closed_outward(cactus.V, cactus.F));
  const int target = static_cast<int>(cactus.F.rows() / 4);
  const auto coarse = simplify_by_vertex_removal(cactus.V, cactus.F, {.target_faces = target});

  CHECK(coarse.F.rows() <= target);
  CHECK(coarse.F.rows() >= target - 2);  // each collapse removes two triangles
  CHECK(coarse.removed_vertices == (cactus.F.rows() - coarse.F.rows()) / 2);
  CHECK(coarse.F.minCoeff() >= 0);
  CHECK(coarse.F.maxCoeff() < cactus.V.rows());
  CHECK_FALSE(has_degenerate_face(coarse.F));
  CHECK(arapedit::is_closed_outward(cactus.V, coarse.F));  // the renderer may keep culling

  const double diagonal = arapedit::bounding_box(cactus.V).diagonal();
  const double volume = signed_volume(cactus.V, cactus.F);
  CHECK(std::abs(signed_volume(cactus.V, coarse.F) - volume) < 0.02 * volume);
  const double distance = max_vertex_distance(cactus.V, coarse.F);
  MESSAGE("cactus ", cactus.F.rows(), " -> ", coarse.F.rows(), " triangles; farthest input vertex ",
          distance / diagonal, " of the diagonal");
  CHECK(distance < 0.01 * diagonal);
}

TEST_CASE("simplify: an open grid keeps its boundary and, being flat, its area exactly") {
  const arapedit::Mesh grid = arapedit::make_plane_grid(30, 20, 3.0, 2.0);
  const auto coarse = simplify_by_vertex_removal(grid.V, grid.F, {.target_faces = 200});
  CHECK(coarse.F.rows() <= 200);
  CHECK(boundary_edges(coarse.F) == boundary_edges(grid.F));
  CHECK(area(grid.V, coarse.F) == doctest::Approx(area(grid.V, grid.F)).epsilon(1e-12));
  // Winding kept: every triangle still faces the same way as the plane.
  for (Eigen::Index f = 0; f < coarse.F.rows(); ++f) {
    const Eigen::Vector3d n = (grid.V.row(coarse.F(f, 1)) - grid.V.row(coarse.F(f, 0)))
                                  .cross(grid.V.row(coarse.F(f, 2)) - grid.V.row(coarse.F(f, 0)));
    const Eigen::Vector3d reference = (grid.V.row(grid.F(0, 1)) - grid.V.row(grid.F(0, 0)))
                                          .cross(grid.V.row(grid.F(0, 2)) - grid.V.row(grid.F(0, 0)));
    CHECK(n.dot(reference) > 0.0);
  }
}

TEST_CASE("simplify: what cannot be simplified is returned as it was") {
  SUBCASE("target at or above the triangle count") {
    const arapedit::Mesh bar = arapedit::make_bar({});
    const auto same = simplify_by_vertex_removal(bar.V, bar.F, {.target_faces = static_cast<int>(bar.F.rows())});
    CHECK(same.F == bar.F);
    CHECK(same.removed_vertices == 0);
  }
  SUBCASE("a tetrahedron: every collapse would fold it") {
    Eigen::MatrixX3d V(4, 3);
    V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
    Eigen::MatrixX3i F(4, 3);
    F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
    REQUIRE(arapedit::is_closed_outward(V, F));
    const auto coarse = simplify_by_vertex_removal(V, F, {.target_faces = 0});
    CHECK(coarse.F.rows() == 4);
    CHECK(arapedit::is_closed_outward(V, coarse.F));
  }
  SUBCASE("a triangle soup has no interior vertex to remove") {
    Eigen::MatrixX3d V(6, 3);
    V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 2, 0, 0, 3, 0, 0, 2, 1, 0;
    Eigen::MatrixX3i F(2, 3);
    F << 0, 1, 2, 3, 4, 5;
    CHECK(simplify_by_vertex_removal(V, F, {.target_faces = 0}).F == F);
  }
  SUBCASE("empty") {
    CHECK(simplify_by_vertex_removal(Eigen::MatrixX3d(0, 3), Eigen::MatrixX3i(0, 3), {.target_faces = 0}).F.rows() == 0);
  }
}

TEST_CASE("simplify: degenerate and non-manifold vertices are kept") {
  const arapedit::Mesh grid = arapedit::make_plane_grid(8, 8, 1.0, 1.0);
  Eigen::MatrixX3i F = grid.F;
  const int centre = F(20, 0);
  F(20, 1) = centre;  // a degenerate face around `centre`
  const auto coarse = simplify_by_vertex_removal(grid.V, F, {.target_faces = 0});
  bool centre_used = false;
  for (Eigen::Index f = 0; f < coarse.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) centre_used |= coarse.F(f, k) == centre;
  CHECK(centre_used);
}

TEST_CASE("simplify: a vertex of huge valence does not make it quadratic or break it") {
  // A 2,000-spoke cone: the apex is never removed, the rim is boundary.
  constexpr int spokes = 2000;
  Eigen::MatrixX3d V(spokes + 1, 3);
  Eigen::MatrixX3i F(spokes, 3);
  V.row(0) << 0, 0, 1;
  for (int k = 0; k < spokes; ++k) {
    const double a = 2.0 * EIGEN_PI * k / spokes;
    V.row(k + 1) << std::cos(a), std::sin(a), 0;
    F.row(k) << 0, 1 + k, 1 + (k + 1) % spokes;
  }
  const auto coarse = simplify_by_vertex_removal(V, F, {.target_faces = 10});
  CHECK(coarse.F == F);
}

TEST_CASE("simplify: bad input is named") {
  const arapedit::Mesh bar = arapedit::make_bar({});
  Eigen::MatrixX3i F = bar.F;
  F(7, 2) = static_cast<int>(bar.V.rows());
  CHECK_THROWS_WITH_AS(simplify_by_vertex_removal(bar.V, F), doctest::Contains("face 7"), arapedit::InvalidInputError);
  CHECK_THROWS_WITH_AS(simplify_by_vertex_removal(bar.V, bar.F, {.target_faces = -1}),
                       doctest::Contains("target_faces"), arapedit::InvalidInputError);
}

TEST_CASE("simplify: the armadillo at a quarter of its triangles stays closed and outward") {
  const auto path = arapedit::test::shared_mesh("armadillo.obj");
  if (!path) return;
  const arapedit::Mesh mesh = arapedit::read_mesh(*path);
  const auto coarse = simplify_by_vertex_removal(mesh.V, mesh.F, {.target_faces = 20000});
  CHECK(coarse.F.rows() <= 20000);
  CHECK(coarse.F.rows() >= 19998);
  CHECK_FALSE(has_degenerate_face(coarse.F));
  CHECK(arapedit::is_closed_outward(mesh.V, coarse.F));
  const double volume = signed_volume(mesh.V, mesh.F);
  CHECK(std::abs(signed_volume(mesh.V, coarse.F) - volume) < 0.01 * volume);
}
