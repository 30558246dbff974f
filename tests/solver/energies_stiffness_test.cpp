// Painted rigidity (SolverSettings::vertex_stiffness): every variant scales cell i's energy by
// k_i. Rigid poses stay free, the energy stays monotone, a uniform k changes nothing, and a
// stiff region strains less than the same region unpainted.
#include <doctest/doctest.h>

#include "solver_test_helpers.h"
#include "geometry/errors.h"
#include "test_support.h"

using namespace arapedit;
using namespace arapedit::test;

namespace {

std::vector<double> painted(const Mesh& mesh, const std::vector<int>& region, double k) {
  std::vector<double> s(static_cast<std::size_t>(mesh.num_vertices()), 1.0);
  for (int v : region) s[static_cast<std::size_t>(v)] = k;
  return s;
}

}  // namespace

TEST_CASE("painted stiffness: rigid motions stay free of energy under every variant") {
  const Mesh bar = make_bar({20, 3, 3, 10.0, 1.0, 1.0});
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  const Constraints c = rigid_scene(bar, R, t);
  const Eigen::MatrixX3d expected = (bar.V * R.transpose()).rowwise() + t.transpose();
  const double diagonal = bounding_box(bar.V).diagonal();
  std::vector<double> stiffness(static_cast<std::size_t>(bar.num_vertices()));
  for (std::size_t v = 0; v < stiffness.size(); ++v) stiffness[v] = 0.2 + 0.1 * static_cast<double>(v % 50);
  for (EnergyVariant variant : all_variants()) {
    CAPTURE(to_string(variant));
    SolverSettings settings = settings_for(variant);
    settings.vertex_stiffness = stiffness;
    const ArapSolver solver(bar, settings);
    CHECK(solver.energy(expected) <= 1e-12 * diagonal * diagonal);
    SolveOptions options;
    options.max_iterations = 2500;
    options.relative_tolerance = 0.0;
    options.anderson_history = variant == EnergyVariant::sr_arap ? 0 : 5;
    const SolveResult result = deform(bar, c, settings, options);
    CHECK((result.positions - expected).rowwise().norm().maxCoeff() <= 1e-6 * diagonal);
  }
}

TEST_CASE("painted stiffness: the energy never increases, and a uniform k only scales the energy") {
  const Mesh bar = make_bar({});
  const Constraints c = bend_bar(bar);
  const auto middle = vertices_where(bar, [](const Eigen::Vector3d& p) { return p.x() > 3.0 && p.x() < 7.0; });
  for (EnergyVariant variant : all_variants()) {
    CAPTURE(to_string(variant));
    SolveOptions options;
    options.max_iterations = 50;
    options.relative_tolerance = 0.0;
    SolverSettings settings = settings_for(variant);
    settings.vertex_stiffness = painted(bar, middle, 10.0);
    check_monotone(deform(bar, c, settings, options));

    // k = 4 everywhere: the same minimiser (every term ×4; SR-ARAP's coupling too, and the
    // material penalty is relative to the scaled cell), the energy ×4.
    const SolveResult plain = deform(bar, c, settings_for(variant), options);
    settings.vertex_stiffness.assign(static_cast<std::size_t>(bar.num_vertices()), 4.0);
    const SolveResult scaled = deform(bar, c, settings, options);
    CHECK((plain.positions - scaled.positions).cwiseAbs().maxCoeff() <= 1e-8);
    CHECK(scaled.energy == doctest::Approx(4.0 * plain.energy).epsilon(1e-8));
  }
}

TEST_CASE("painted stiffness: a stiff middle strains far less, under every variant") {
  const Mesh bar = make_bar({});
  const Constraints c = bend_bar(bar);
  const auto middle = vertices_where(bar, [](const Eigen::Vector3d& p) { return p.x() > 3.0 && p.x() < 7.0; });
  std::vector<char> in_middle(static_cast<std::size_t>(bar.num_vertices()), 0);
  for (int v : middle) in_middle[static_cast<std::size_t>(v)] = 1;
  // Strain is judged by one yardstick for all runs: the plain spokes energy's distortion.
  const ArapSolver yardstick(bar);
  auto mean_strain = [&](const Eigen::MatrixX3d& X, bool inside) {
    const Eigen::VectorXd d = yardstick.vertex_distortion(X);
    double sum = 0.0;
    int count = 0;
    for (int v = 0; v < bar.num_vertices(); ++v)
      if ((in_middle[static_cast<std::size_t>(v)] != 0) == inside) {
        sum += d[v];
        ++count;
      }
    return sum / count;
  };
  for (EnergyVariant variant : all_variants()) {
    CAPTURE(to_string(variant));
    SolveOptions options;
    options.max_iterations = 4000;
    options.relative_tolerance = 1e-8;
    options.anderson_history = variant == EnergyVariant::sr_arap ? 0 : 5;
    const SolveResult plain = deform(bar, c, settings_for(variant), options);
    SolverSettings settings = settings_for(variant);
    settings.vertex_stiffness = painted(bar, middle, 10.0);
    const SolveResult stiff = deform(bar, c, settings, options);
    const double before = mean_strain(plain.positions, true), after = mean_strain(stiff.positions, true);
    MESSAGE(to_string(variant) << ": middle strain " << before << " unpainted, " << after << " at k = 10; outside "
                               << mean_strain(plain.positions, false) << " → " << mean_strain(stiff.positions, false));
    CHECK(after < 0.1 * before);
    // The bend has to go somewhere: the unpainted ends take more of it.
    CHECK(mean_strain(stiff.positions, false) > mean_strain(plain.positions, false));
  }
}

TEST_CASE("painted stiffness: wrong sizes and non-positive values are rejected by field") {
  const Mesh bar = make_bar({4, 2, 2, 4.0, 1.0, 1.0});
  SolverSettings settings = settings_for(EnergyVariant::spokes_rims);
  settings.vertex_stiffness.assign(3, 1.0);
  CHECK_THROWS_WITH_AS(ArapSolver(bar, settings), doctest::Contains("vertex_stiffness has 3 values"), InvalidInputError);
  settings.vertex_stiffness.assign(static_cast<std::size_t>(bar.num_vertices()), 1.0);
  settings.vertex_stiffness[5] = 0.0;
  CHECK_THROWS_WITH_AS(ArapSolver(bar, settings), doctest::Contains("vertex_stiffness[5]"), InvalidInputError);
  // A cell 1e18 times stiffer than the rest had decided the solve's zero energy: it stopped at
  // once, "converged", with the mesh torn.
  settings.vertex_stiffness[5] = 1e18;
  CHECK_THROWS_WITH_AS(ArapSolver(bar, settings), doctest::Contains("vertex_stiffness[5] must be in [1e-06, 1e+06]"),
                       InvalidInputError);
}

TEST_CASE("painted stiffness: the range's ends, 1e12 apart, still solve") {
  const Mesh bar = make_bar({});
  const Constraints c = bend_bar(bar);
  SolverSettings settings = settings_for(EnergyVariant::spokes);
  settings.vertex_stiffness.assign(static_cast<std::size_t>(bar.num_vertices()), kMinVertexStiffness);
  settings.vertex_stiffness[static_cast<std::size_t>(bar.num_vertices()) / 2] = kMaxVertexStiffness;
  SolveOptions options;
  options.max_iterations = 500;
  const SolveResult r = deform(bar, c, settings, options);
  CHECK(r.status == SolveStatus::converged);
  CHECK(r.iterations > 5);
  CHECK(r.energy < 0.1 * r.initial_energy);
  CHECK(r.positions.allFinite());
}
