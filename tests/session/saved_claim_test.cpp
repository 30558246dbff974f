#include <doctest/doctest.h>

#include "session/saved_claim.h"
#include "session/session.h"
#include "session_test_helpers.h"
#include "solver/claimed_answer.h"

using namespace arapedit;
using namespace arapedit::test;

namespace {

struct Answer {
  Constraints constraints;
  Eigen::MatrixX3d pose;
  double energy = 0.0;
};

Answer solved(const SessionFixture& f, EnergyVariant energy, int anderson_history = 0) {
  Session s = f.session;
  s.solver.energy = energy;
  s.anderson_history = anderson_history;
  Answer a;
  a.constraints = session_constraints(s, f.mesh.V);
  SolveOptions options = session_solve_options(s);
  options.max_iterations = 2000;
  const SolveResult r = deform(f.mesh, a.constraints, s.solver, options);
  REQUIRE(r.status == SolveStatus::converged);
  a.pose = r.positions;
  a.energy = r.energy;
  return a;
}

}  // namespace

TEST_CASE("a saved claim holds for the solve's own answer, every energy") {
  const SessionFixture f = make_session_fixture("claim_answer");
  for (const EnergyVariant e : {EnergyVariant::spokes, EnergyVariant::spokes_rims, EnergyVariant::sr_arap,
                                EnergyVariant::r_ring, EnergyVariant::material}) {
    CAPTURE(to_string(e));
    SolverSettings settings = f.session.solver;
    settings.energy = e;
    const Answer a = solved(f, e);
    CHECK(saved_claim_problem(f.mesh, settings, a.constraints, a.pose, a.energy).empty());
    // The editor's documents solve with Anderson's extrapolation: its answers hold as well.
    const Answer accelerated = solved(f, e, 5);
    CHECK(saved_claim_problem(f.mesh, settings, accelerated.constraints, accelerated.pose, accelerated.energy).empty());
    // No energy stated: nothing to check the pose by, not believed.
    CHECK(saved_claim_problem(f.mesh, settings, a.constraints, a.pose, std::numeric_limits<double>::quiet_NaN()) ==
          "pose.converged: states no energy to check the pose by");
  }
}

TEST_CASE("a saved claim is not believed for a pose off its targets, or for another energy") {
  const SessionFixture f = make_session_fixture("claim_forged");
  const Answer a = solved(f, f.session.solver.energy);
  // The rest pose claimed as the answer: the tip's targets are far from it.
  const std::string rest = saved_claim_problem(f.mesh, f.session.solver, a.constraints, f.mesh.V, a.energy);
  CHECK(rest.starts_with("pose.converged: vertex "));
  CHECK(rest.find("of the saved pose is") != std::string::npos);
  // The answer with another energy stated, lower or higher.
  const std::string low = saved_claim_problem(f.mesh, f.session.solver, a.constraints, a.pose, 0.5 * a.energy);
  CHECK(low.starts_with("pose.converged.energy: the pose's energy is "));
  CHECK_FALSE(saved_claim_problem(f.mesh, f.session.solver, a.constraints, a.pose, 1.01 * a.energy).empty());
  // The caller's solver (deform and render solve with it when the claim fails) judges alike,
  // and solving with it afterwards gives the answer again.
  ArapSolver shared(f.mesh, f.session.solver);
  CHECK(saved_claim_problem(shared, a.constraints, a.pose, 0.5 * a.energy) == low);
  CHECK(saved_claim_problem(shared, a.constraints, f.mesh.V, a.energy) == rest);
  CHECK(saved_claim_problem(shared, a.constraints, a.pose, a.energy).empty());
  shared.set_constrained_vertices(a.constraints.indices);
  Session plain = f.session;
  plain.anderson_history = 0;  // as solved() ran it
  SolveOptions options = session_solve_options(plain);
  options.max_iterations = 2000;
  const SolveResult again = shared.solve(a.constraints.targets, nullptr, options);
  CHECK((again.positions - a.pose).cwiseAbs().maxCoeff() < 1e-9);
  CHECK(saved_claim_problem(shared, a.constraints, a.pose, a.energy).empty());
  // One constrained row moved by more than 1e-9 of the mesh's size.
  Eigen::MatrixX3d nudged = a.pose;
  nudged(a.constraints.indices.back(), 1) += 1e-7;
  CHECK(first_unmet_target(nudged, a.constraints.indices, a.constraints.targets, 4.3) ==
        static_cast<int>(a.constraints.indices.size()) - 1);
  CHECK(first_unmet_target(a.pose, a.constraints.indices, a.constraints.targets, 4.3) == -1);
}

TEST_CASE("a saved claim holds for a rigid motion of the rest pose, whose energy is rounding noise") {
  SessionFixture f = make_session_fixture("claim_rigid");
  // Every group moved by the same translation: the answer is the mesh moved, energy ~0.
  for (HandleGroup& g : f.session.groups) {
    g.role = HandleRole::movable;  // anchors stay at rest whatever their transform
    g.translation = Eigen::Vector3d(0.5, -0.25, 2.0);
    g.rotation = Eigen::Quaterniond::Identity();
  }
  const Constraints c = session_constraints(f.session, f.mesh.V);
  Eigen::MatrixX3d moved = f.mesh.V;
  moved.rowwise() += Eigen::RowVector3d(0.5, -0.25, 2.0);
  const std::string rigid = saved_claim_problem(f.mesh, f.session.solver, c, moved, 0.0);
  CHECK_MESSAGE(rigid.empty(), rigid);
  // A vertex thrown far away with no energy stated is not taken for an answer.
  Eigen::MatrixX3d thrown = moved;
  int free_vertex = 0;
  while (std::find(c.indices.begin(), c.indices.end(), free_vertex) != c.indices.end()) ++free_vertex;
  thrown(free_vertex, 1) += 50.0;
  CHECK_FALSE(saved_claim_problem(f.mesh, f.session.solver, c, thrown, 0.0).empty());
  CHECK_FALSE(saved_claim_problem(f.mesh, f.session.solver, c, thrown, std::numeric_limits<double>::quiet_NaN()).empty());
}
