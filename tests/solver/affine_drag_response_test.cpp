// AffineDragResponse: a dragged handle's next global step from the last one plus the response
// to its affine motion, and the moves it must refuse.
#include <doctest/doctest.h>

#include <Eigen/Geometry>

#include "geometry/errors.h"
#include "geometry/procedural_shapes.h"
#include "solver/affine_drag_response.h"
#include "solver/arap_solver.h"
#include "solver_test_helpers.h"

using namespace arapedit;
using namespace arapedit::test;

namespace {

/// The bar's left end fixed and its right end (the dragged rows) moved by p ↦ R p + t.
struct DragScene {
  Mesh bar = make_bar({20, 3, 3, 10.0, 1.0, 1.0});
  std::vector<int> left = vertices_where(bar, [](const Eigen::Vector3d& p) { return p.x() < 1e-9; });
  std::vector<int> right = vertices_where(bar, [](const Eigen::Vector3d& p) { return p.x() > 10.0 - 1e-9; });
  std::vector<int> constrained() const {
    std::vector<int> all = left;
    all.insert(all.end(), right.begin(), right.end());
    return all;
  }
  std::vector<int> dragged_rows() const {
    std::vector<int> rows;
    for (std::size_t i = 0; i < right.size(); ++i) rows.push_back(static_cast<int>(left.size() + i));
    return rows;
  }
  Eigen::MatrixX3d targets(double angle, const Eigen::Vector3d& t) const {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, Eigen::Vector3d(0.2, 0.3, 1.0).normalized()).toRotationMatrix();
    return concat(rigid_constraints(bar, left, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()),
                  rigid_constraints(bar, right, R, t))
        .targets;
  }
};

}  // namespace

TEST_CASE("changed rows are those that moved beyond the tolerance") {
  Eigen::MatrixX3d a = Eigen::MatrixX3d::Zero(5, 3), b = a;
  b(1, 2) = 1e-3;
  b(3, 0) = 1e-12;
  CHECK(AffineDragResponse::changed_rows(a, b, 1e-9) == std::vector<int>{1});
  CHECK(AffineDragResponse::changed_rows(a, b, 0.0) == std::vector<int>{1, 3});
  CHECK_THROWS_AS(AffineDragResponse::changed_rows(a, Eigen::MatrixX3d(4, 3), 0.0), InvalidInputError);
}

TEST_CASE("a drag's next global step is the last one plus the response to the handle's motion") {
  const DragScene scene;
  const Eigen::MatrixX3d start = scene.targets(0.6, {-2.0, 2.0, 0.0});
  const Eigen::MatrixX3d previous = scene.targets(0.7, {-2.2, 2.3, 0.1});
  const Eigen::MatrixX3d next = scene.targets(0.8, {-2.5, 2.5, 0.3});
  for (EnergyVariant variant : all_variants()) {
    CAPTURE(to_string(variant));
    // Two solvers in the same state: one takes `previous`, one `next`, from the same rotations.
    ArapSolver a(scene.bar, settings_for(variant)), b(scene.bar, settings_for(variant));
    a.set_constrained_vertices(scene.constrained());
    b.set_constrained_vertices(scene.constrained());
    SolveOptions warm_up;
    warm_up.max_iterations = 10;
    const SolveResult pose = a.solve(start, nullptr, warm_up);
    b.solve(start, nullptr, warm_up);
    SolveOptions one_step;
    one_step.max_iterations = 1;
    one_step.continue_rotations = true;
    Eigen::MatrixX3d step_previous, step_next;
    one_step.on_first_global_step = [&](const Eigen::MatrixX3d& X) { step_previous = X; };
    a.solve(previous, &pose.positions, one_step);
    one_step.on_first_global_step = [&](const Eigen::MatrixX3d& X) { step_next = X; };
    b.solve(next, &pose.positions, one_step);

    AffineDragResponse response;
    CHECK_FALSE(response.built());
    response.build(a, scene.dragged_rows(), start, 10.0);  // built at the drag's first targets
    REQUIRE(response.built());
    Eigen::MatrixX3d predicted;
    REQUIRE(response.predict(step_previous, previous, next, predicted));
    CHECK((predicted - step_next).cwiseAbs().maxCoeff() < 1e-9);
    for (std::size_t k = 0; k < scene.constrained().size(); ++k)
      CHECK(predicted.row(scene.constrained()[k]) == next.row(static_cast<Eigen::Index>(k)));
  }
}

TEST_CASE("moves that are not one affine motion of the dragged rows are refused") {
  const DragScene scene;
  ArapSolver solver(scene.bar);
  solver.set_constrained_vertices(scene.constrained());
  const Eigen::MatrixX3d previous = scene.targets(0.3, {1.0, 0.0, 0.0});
  AffineDragResponse response;
  response.build(solver, scene.dragged_rows(), previous, 10.0);
  const Eigen::MatrixX3d pose = solver.solve(previous, nullptr).positions;
  Eigen::MatrixX3d out = Eigen::MatrixX3d::Constant(pose.rows(), 3, 7.0);

  Eigen::MatrixX3d bent = scene.targets(0.4, {1.0, 0.5, 0.0});
  bent(scene.dragged_rows().back(), 1) += 0.01;  // one vertex of the handle leaves the body
  CHECK_FALSE(response.predict(pose, previous, bent, out));
  Eigen::MatrixX3d anchor_moved = scene.targets(0.4, {1.0, 0.5, 0.0});
  anchor_moved(0, 2) += 0.01;  // a row outside the dragged ones
  CHECK_FALSE(response.predict(pose, previous, anchor_moved, out));
  CHECK(out == Eigen::MatrixX3d::Constant(pose.rows(), 3, 7.0));  // untouched
  CHECK_FALSE(response.predict(pose, previous, Eigen::MatrixX3d(2, 3), out));
  CHECK(response.predict(pose, previous, previous, out));  // no motion: the pose itself
  CHECK((out - pose).cwiseAbs().maxCoeff() < 1e-12);
  response.reset();
  CHECK_FALSE(response.predict(pose, previous, scene.targets(0.4, {1.0, 0.5, 0.0}), out));

  // One dragged vertex can only be translated (its basis has rank 1): still exact.
  std::vector<int> one_row{scene.dragged_rows().front()};
  response.build(solver, one_row, previous, 10.0);
  Eigen::MatrixX3d nudged = previous;
  nudged.row(one_row[0]) += Eigen::RowVector3d(0.1, -0.2, 0.05);
  const Eigen::MatrixXd unit = [&] {
    Eigen::MatrixXd w = Eigen::MatrixXd::Zero(previous.rows(), 3);
    w.row(one_row[0]) = Eigen::RowVector3d(0.1, -0.2, 0.05);
    return w;
  }();
  REQUIRE(response.predict(pose, previous, nudged, out));
  CHECK((out - pose - solver.constrained_response(unit)).cwiseAbs().maxCoeff() < 1e-12);
  CHECK_THROWS_AS(response.build(solver, {static_cast<int>(previous.rows())}, previous, 10.0), InvalidInputError);

  // Every vertex constrained: nothing responds but the constrained rows themselves.
  std::vector<int> all(static_cast<std::size_t>(scene.bar.num_vertices()));
  for (int v = 0; v < scene.bar.num_vertices(); ++v) all[static_cast<std::size_t>(v)] = v;
  ArapSolver pinned(scene.bar);
  pinned.set_constrained_vertices(all);
  const Eigen::MatrixXd moved = Eigen::MatrixXd::Constant(scene.bar.num_vertices(), 4, 0.5);
  CHECK(pinned.constrained_response(moved) == moved);
}
