// The solver's internal locality order: a permutation that brings mesh neighbours together,
// invisible at the interface (every result in the caller's vertex order, whatever that is).
#include <doctest/doctest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "geometry/procedural_shapes.h"
#include "solver/arap_solver.h"
#include "solver/vertex_locality_order.h"
#include "solver_test_helpers.h"

using namespace arapedit;
using namespace arapedit::test;

namespace {

// `mesh` with its vertices renumbered by `new_of` (old index → new).
Mesh renumbered(const Mesh& mesh, const std::vector<int>& new_of) {
  Mesh out;
  out.V.resize(mesh.V.rows(), 3);
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) out.V.row(new_of[static_cast<std::size_t>(v)]) = mesh.V.row(v);
  out.F = mesh.F;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) out.F(f, c) = new_of[static_cast<std::size_t>(mesh.F(f, c))];
  return out;
}

double mean_edge_index_distance(const Eigen::MatrixX3i& F, const std::vector<int>& new_of) {
  double sum = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c)
      sum += std::abs(new_of[static_cast<std::size_t>(F(f, c))] - new_of[static_cast<std::size_t>(F(f, (c + 1) % 3))]);
  return sum / (3.0 * static_cast<double>(F.rows()));
}

}  // namespace

TEST_CASE("the Morton order is a permutation that brings a shuffled mesh's neighbours together") {
  const Mesh bar = make_bar({});
  std::vector<int> shuffle(static_cast<std::size_t>(bar.num_vertices()));
  std::iota(shuffle.begin(), shuffle.end(), 0);
  std::shuffle(shuffle.begin(), shuffle.end(), std::mt19937(7));
  const Mesh shuffled = renumbered(bar, shuffle);

  const VertexOrder order = morton_vertex_order(shuffled.V);
  std::vector<int> sorted = order.external_of;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) REQUIRE(sorted[i] == static_cast<int>(i));
  for (std::size_t i = 0; i < order.external_of.size(); ++i)
    CHECK(order.internal_of[static_cast<std::size_t>(order.external_of[i])] == static_cast<int>(i));

  std::vector<int> identity(shuffle.size());
  std::iota(identity.begin(), identity.end(), 0);
  const double before = mean_edge_index_distance(shuffled.F, identity);
  const double after = mean_edge_index_distance(shuffled.F, order.internal_of);
  MESSAGE("mean |a - b| over edges: shuffled " << before << ", Morton " << after);
  CHECK(after < 0.1 * before);

  // The reordered mesh is the same surface: same triangles as vertex triples, same orientation.
  const Mesh internal = reordered_mesh(shuffled, order);
  REQUIRE(internal.F.rows() == shuffled.F.rows());
  for (Eigen::Index f = 0; f + 1 < internal.F.rows(); ++f)
    CHECK(internal.F.row(f).minCoeff() <= internal.F.row(f + 1).minCoeff());
  double area_shuffled = 0.0, area_internal = 0.0;
  for (Eigen::Index f = 0; f < shuffled.F.rows(); ++f) {
    auto area = [](const Mesh& m, Eigen::Index t) {
      const Eigen::Vector3d a = m.V.row(m.F(t, 0)), b = m.V.row(m.F(t, 1)), c = m.V.row(m.F(t, 2));
      return (b - a).cross(c - a);
    };
    area_shuffled += area(shuffled, f).norm();
    area_internal += area(internal, f).norm();
  }
  CHECK(area_internal == doctest::Approx(area_shuffled).epsilon(1e-12));

  // Degenerate inputs keep their order.
  CHECK(morton_vertex_order(Eigen::MatrixX3d::Zero(5, 3)).external_of == std::vector<int>{0, 1, 2, 3, 4});
  CHECK(morton_vertex_order(Eigen::MatrixX3d(0, 3)).external_of.empty());
}

TEST_CASE("solver results come back in the caller's vertex order, whatever that order is") {
  const Mesh bar = make_bar({});
  const Constraints c = bend_bar(bar);
  const int n = bar.num_vertices();
  std::vector<int> shuffle(static_cast<std::size_t>(n));
  std::iota(shuffle.begin(), shuffle.end(), 0);
  std::shuffle(shuffle.begin(), shuffle.end(), std::mt19937(11));
  const Mesh shuffled = renumbered(bar, shuffle);
  Constraints c_shuffled = c;
  for (int& v : c_shuffled.indices) v = shuffle[static_cast<std::size_t>(v)];

  for (EnergyVariant variant : {EnergyVariant::spokes, EnergyVariant::r_ring, EnergyVariant::sr_arap}) {
    CAPTURE(to_string(variant));
    // Per-vertex settings that differ along the bar, so a wrong mapping changes the result.
    SolverSettings settings, settings_shuffled;
    settings.energy = settings_shuffled.energy = variant;
    settings.vertex_stiffness.resize(static_cast<std::size_t>(n));
    settings.vertex_ring_radius.resize(static_cast<std::size_t>(n));
    for (int v = 0; v < n; ++v) {
      settings.vertex_stiffness[static_cast<std::size_t>(v)] = bar.V(v, 0) > 5.0 ? 8.0 : 1.0;
      settings.vertex_ring_radius[static_cast<std::size_t>(v)] = bar.V(v, 0) > 5.0 ? 3 : 1;
    }
    settings_shuffled.vertex_stiffness.resize(settings.vertex_stiffness.size());
    settings_shuffled.vertex_ring_radius.resize(settings.vertex_ring_radius.size());
    for (int v = 0; v < n; ++v) {
      const auto to = static_cast<std::size_t>(shuffle[static_cast<std::size_t>(v)]);
      settings_shuffled.vertex_stiffness[to] = settings.vertex_stiffness[static_cast<std::size_t>(v)];
      settings_shuffled.vertex_ring_radius[to] = settings.vertex_ring_radius[static_cast<std::size_t>(v)];
    }

    SolveOptions options;
    options.max_iterations = 30;
    options.relative_tolerance = 0.0;
    Eigen::MatrixX3d last_seen;
    options.on_iteration = [&](const IterationReport&, const IteratePositions& X) {
      last_seen = X.get();
      return true;
    };
    ArapSolver solver(bar, settings);
    solver.set_constrained_vertices(c.indices);
    const SolveResult a = solver.solve(c.targets, nullptr, options);
    const Eigen::MatrixX3d seen_a = last_seen;
    ArapSolver solver_shuffled(shuffled, settings_shuffled);
    solver_shuffled.set_constrained_vertices(c_shuffled.indices);
    const SolveResult b = solver_shuffled.solve(c_shuffled.targets, nullptr, options);

    CHECK(solver_shuffled.constrained_vertices() == c_shuffled.indices);
    CHECK(solver_shuffled.rest_positions() == shuffled.V);
    CHECK(solver_shuffled.settings() == settings_shuffled);
    const Eigen::VectorXd cells_a = solver.cell_energies(a.positions), cells_b = solver_shuffled.cell_energies(b.positions);
    const Eigen::VectorXd strain_a = solver.vertex_distortion(a.positions);
    const Eigen::VectorXd strain_b = solver_shuffled.vertex_distortion(b.positions);
    for (int v = 0; v < n; ++v) {
      const int w = shuffle[static_cast<std::size_t>(v)];
      CHECK((a.positions.row(v) - b.positions.row(w)).norm() <= 1e-9);
      CHECK((seen_a.row(v) - last_seen.row(w)).norm() <= 1e-9);  // on_iteration in the caller's order too
      CHECK(cells_a[v] == doctest::Approx(cells_b[w]).epsilon(1e-6));
      CHECK(strain_a[v] == doctest::Approx(strain_b[w]).epsilon(1e-6));
    }
    CHECK(solver.energy(a.positions) == doctest::Approx(solver_shuffled.energy(b.positions)).epsilon(1e-9));
    // A warm start from a pose in the caller's order continues from that pose.
    const SolveResult warm = solver_shuffled.solve(c_shuffled.targets, &b.positions, options);
    CHECK(warm.initial_energy <= b.energy * (1.0 + 1e-9));
  }
}

TEST_CASE("the Morton order sorts by the interleaved code, z's bit highest, and keeps the caller's order on ties") {
  // A cube's corners, each twice, in a scrambled order, inside a unit box held by two more
  // points. The corners' grid coordinates (of 1023 per axis) differ in one bit alone, so the
  // order rests on that bit's place in the code (z's above y's above x's), and the two copies
  // of a corner (equal codes) must stay in the order the caller gave. One bit from each of the
  // radix sort's three digits: bit 0 (code bits 0–2), bit 5 (15–17), bit 9 (27–29).
  const int corner_of[16] = {7, 2, 5, 0, 3, 6, 1, 4, 4, 1, 6, 3, 0, 5, 2, 7};
  for (const int bit : {0, 5, 9}) {
    CAPTURE(bit);
    const double low = 100.5 / 1023.0, high = (100.5 + (1 << bit)) / 1023.0;
    Eigen::MatrixX3d V(18, 3);
    for (int v = 0; v < 16; ++v) {
      const int c = corner_of[v];
      V.row(v) << ((c & 1) ? high : low), ((c & 2) ? high : low), ((c & 4) ? high : low);
    }
    V.row(16) << 1.0, 1.0, 1.0;
    V.row(17) << 0.0, 0.0, 0.0;
    const VertexOrder order = morton_vertex_order(V);
    std::vector<int> expected{17};
    for (int c = 0; c < 8; ++c)
      for (int v = 0; v < 16; ++v)
        if (corner_of[v] == c) expected.push_back(v);
    expected.push_back(16);
    CHECK(order.external_of == expected);
  }
}
