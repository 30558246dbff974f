#include "solver/affine_drag_response.h"

#include <string>
#include <utility>

#include "geometry/errors.h"

namespace arapedit {

std::vector<int> AffineDragResponse::changed_rows(const Eigen::MatrixX3d& previous, const Eigen::MatrixX3d& next,
                                                  double tolerance) {
  if (previous.rows() != next.rows()) throw InvalidInputError("changed_rows: the target matrices differ in size");
  std::vector<int> rows;
  for (Eigen::Index r = 0; r < next.rows(); ++r)
    if ((next.row(r) - previous.row(r)).cwiseAbs().maxCoeff() > tolerance) rows.push_back(static_cast<int>(r));
  return rows;
}

void AffineDragResponse::build(ArapSolver& solver, std::vector<int> rows, const Eigen::MatrixX3d& targets,
                               double scale) {
  reset();
  const Eigen::Index k = targets.rows();
  if (k != static_cast<Eigen::Index>(solver.constrained_vertices().size()))
    throw InvalidInputError("AffineDragResponse: " + std::to_string(k) + " target rows for " +
                            std::to_string(solver.constrained_vertices().size()) + " constrained vertices");
  if (rows.empty()) throw InvalidInputError("AffineDragResponse: no rows to drag");
  std::vector<char> in_rows(static_cast<std::size_t>(k), 0);
  Eigen::RowVector3d centre = Eigen::RowVector3d::Zero();
  for (const int r : rows) {
    if (r < 0 || r >= k)
      throw InvalidInputError("AffineDragResponse: row " + std::to_string(r) + " is outside [0, " + std::to_string(k) + ")");
    in_rows[static_cast<std::size_t>(r)] = 1;
    centre += targets.row(r);
  }
  centre /= static_cast<double>(rows.size());
  Eigen::MatrixXd basis(static_cast<Eigen::Index>(rows.size()), 4);
  Eigen::MatrixXd values = Eigen::MatrixXd::Zero(k, 4);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    basis.row(static_cast<Eigen::Index>(i)) << targets.row(rows[i]) - centre, 1.0;
    values.row(rows[i]) = basis.row(static_cast<Eigen::Index>(i));
  }
  response_ = solver.constrained_response(values);
  basis_qr_.compute(basis);
  basis_ = std::move(basis);
  rows_ = std::move(rows);
  in_rows_ = std::move(in_rows);
  constrained_ = solver.constrained_vertices();
  tolerance_ = 1e-9 * scale;
}

void AffineDragResponse::reset() {
  constrained_.clear();
  rows_.clear();
  in_rows_.clear();
  basis_.resize(0, 0);
  response_.resize(0, 0);
}

bool AffineDragResponse::predict(const Eigen::MatrixX3d& pose, const Eigen::MatrixX3d& previous,
                                 const Eigen::MatrixX3d& next, Eigen::MatrixX3d& out) const {
  if (!built() || previous.rows() != static_cast<Eigen::Index>(in_rows_.size()) || next.rows() != previous.rows() ||
      pose.rows() != response_.rows())
    return false;
  for (Eigen::Index r = 0; r < next.rows(); ++r)
    if (!in_rows_[static_cast<std::size_t>(r)] && (next.row(r) - previous.row(r)).cwiseAbs().maxCoeff() > tolerance_)
      return false;
  Eigen::MatrixXd move(static_cast<Eigen::Index>(rows_.size()), 3);
  for (std::size_t i = 0; i < rows_.size(); ++i) move.row(static_cast<Eigen::Index>(i)) = next.row(rows_[i]) - previous.row(rows_[i]);
  const Eigen::Matrix<double, 4, 3> D = basis_qr_.solve(move);
  if (!D.allFinite() || (basis_ * D - move).cwiseAbs().maxCoeff() > tolerance_) return false;  // not one affine body
  out.noalias() = response_ * D;
  out += pose;
  for (std::size_t k = 0; k < constrained_.size(); ++k) out.row(constrained_[k]) = next.row(static_cast<Eigen::Index>(k));
  return true;
}

}  // namespace arapedit
