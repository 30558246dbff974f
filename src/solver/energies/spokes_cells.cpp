#include "solver/energies/spokes_cells.h"

#include "solver/energies/vertex_adjacency.h"

namespace arapedit {

ArapCells build_spokes_cells(const Mesh& mesh, const EdgeWeights& weights, const std::vector<double>& stiffness) {
  const int n = mesh.num_vertices();
  // Cell i = the spokes (i, j) of its one-ring, in increasing j (the adjacency comes sorted).
  const VertexAdjacency adjacency = vertex_adjacency(n, weights);
  CellEdgeLists lists;
  lists.cell_begin.reserve(static_cast<std::size_t>(n) + 1);
  lists.a.reserve(adjacency.neighbor.size());
  lists.b.reserve(adjacency.neighbor.size());
  lists.w.reserve(adjacency.neighbor.size());
  for (int i = 0; i < n; ++i) {
    const double k = stiffness.empty() ? 1.0 : stiffness[static_cast<std::size_t>(i)];
    for (int s = adjacency.begin[static_cast<std::size_t>(i)]; s < adjacency.begin[static_cast<std::size_t>(i) + 1]; ++s)
      lists.add(i, adjacency.neighbor[static_cast<std::size_t>(s)],
                weights.w[static_cast<std::size_t>(adjacency.edge[static_cast<std::size_t>(s)])] * k);
    lists.end_cell();
  }
  return make_cells(mesh.V, lists);
}

}  // namespace arapedit
