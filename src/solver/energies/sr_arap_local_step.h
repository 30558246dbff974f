#pragma once
// The local step of SR-ARAP (Levi & Gotsman 2014, "Smooth rotation enhanced as-rigid-as-possible
// mesh animation"; CGAL's SRE_ARAP): the spokes energy plus a term that pulls neighbouring
// rotations together,
//   E = Σ_i Σ_j w_ij ‖(p'_i − p'_j) − R_i (p_i − p_j)‖²  +  Σ_{edges ij} γ_ij ‖R_i − R_j‖²_F,
//   γ_ij = ½ (β_i + β_j),  β_i = α · A · k_i / n_i,
// with A the total surface area, n_i the valence of i and k_i its painted stiffness. This is
// CGAL 5.5's formula read from Surface_mesh_deformation.h: its local step adds α·A·R_jᵀ/n_i to
// vertex i's covariance for every neighbour j. CGAL's per-vertex factor is not symmetric, so
// its update minimises no single energy; the symmetric γ_ij above is the nearest energy that
// has one, and equals CGAL's update wherever neighbouring valences agree.
//
// Minimising R_i with its neighbours fixed maximises tr(R_i (S_i + Σ_j γ_ij R_jᵀ)): one rotation
// fit. The rotations of adjacent vertices depend on each other, so a sweep updates one colour
// class of a proper vertex colouring at a time (parallel within the class). Each update is an
// exact block minimisation, so a sweep never raises E; the global step (which sees only the
// first term) never raises it either: the whole iteration is monotone.
//
// Thread-safety: not thread-safe (keeps scratch buffers); one instance per solver.
#include <vector>

#include <Eigen/Core>

#include "geometry/mesh.h"
#include "solver/arap_cells.h"
#include "solver/energies/cell_covariance.h"
#include "solver/energies/vertex_adjacency.h"
#include "solver/energies/vertex_coloring.h"
#include "solver/parallel_for.h"

namespace arapedit {

/// Total area of the triangles of `mesh` (what SR-ARAP's α is scaled by, as in CGAL).
double total_surface_area(const Mesh& mesh);

class SrArapLocalStep {
 public:
  /// `adjacency` of `mesh` (the rotation-coupling graph); α ≥ 0 (0 = plain spokes ARAP);
  /// `stiffness` empty or one k > 0 per vertex. \throw InvalidInputError for α < 0 or not finite.
  SrArapLocalStep(const Mesh& mesh, VertexAdjacency adjacency, double alpha, const std::vector<double>& stiffness);

  /// How the rotations start.
  enum class Start {
    fresh,  ///< each R_i fitted to its own cell alone, then one sweep
    warm,   ///< one sweep from the rotations in R (the previous iteration's)
    relax,  ///< fresh, then sweeps until E stops decreasing (E of a pose with its best rotations)
  };

  /// Updates the rotations for positions X (#V×3, row-major) of `cells` (spokes cells, cell c =
  /// vertex c) and returns E. R and basis are resized to the cell count when needed (then
  /// `warm` acts as `fresh`). per_cell (optional, sized #cells) receives each cell's share:
  /// its data term plus half of each coupling term it takes part in.
  double run(const ArapCells& cells, const RowPositions& X, std::vector<Eigen::Matrix3d>& R,
             std::vector<Eigen::Matrix3d>& basis, ParallelFor& pool, std::vector<double>* per_cell, Start start);

  [[nodiscard]] int num_colors() const { return coloring_.num_colors(); }

 private:
  void sweep(std::vector<Eigen::Matrix3d>& R, std::vector<Eigen::Matrix3d>& basis, ParallelFor& pool);
  double evaluate(const ArapCells& cells, const std::vector<Eigen::Matrix3d>& R, ParallelFor& pool,
                  std::vector<double>* per_cell);

  VertexAdjacency adjacency_;
  std::vector<double> gamma_;  // per adjacency entry (i → j): γ_ij
  VertexColoring coloring_;
  std::vector<Eigen::Matrix3d> covariance_;  // scratch: S_i at the current positions
  std::vector<double> deformed_sq_;          // scratch: Σ w ‖deformed edge‖² per cell
};

}  // namespace arapedit
