#include "solver/energies/r_ring_cells.h"

#include <algorithm>
#include <string>

#include "geometry/errors.h"
#include "solver/energies/ring_walker.h"
#include "solver/solver_settings.h"
#include "solver/energies/vertex_adjacency.h"

namespace arapedit {

ArapCells build_r_ring_cells(const Mesh& mesh, const EdgeWeights& weights, int radius,
                             const std::vector<int>& vertex_radius, const std::vector<double>& stiffness) {
  const int n = mesh.num_vertices();
  if (radius < 1 || radius > kMaxRingRadius)
    throw InvalidInputError("ring_radius must be in [1, " + std::to_string(kMaxRingRadius) + "], got " +
                            std::to_string(radius));
  if (!vertex_radius.empty()) {
    if (static_cast<int>(vertex_radius.size()) != n)
      throw InvalidInputError("vertex_ring_radius has " + std::to_string(vertex_radius.size()) + " values for " +
                              std::to_string(n) + " vertices");
    for (std::size_t v = 0; v < vertex_radius.size(); ++v)
      if (vertex_radius[v] < 1 || vertex_radius[v] > kMaxRingRadius)
        throw InvalidInputError("vertex_ring_radius[" + std::to_string(v) + "] must be in [1, " +
                                std::to_string(kMaxRingRadius) + "], got " + std::to_string(vertex_radius[v]));
  }
  const VertexAdjacency adj = vertex_adjacency(n, weights);

  // Straight into the flat lists make_cells reads: large radii hold tens of millions of edges.
  CellEdgeLists lists;
  lists.cell_begin.reserve(static_cast<std::size_t>(n) + 1);
  // Stamps instead of clearing: edge_seen[e] == i means e is already in cell i.
  std::vector<int> edge_seen(weights.w.size(), -1);
  RingWalker rings(adj.begin, adj.neighbor);
  std::vector<int> ring;
  for (int i = 0; i < n; ++i) {
    const int r = vertex_radius.empty() ? radius : vertex_radius[static_cast<std::size_t>(i)];
    const double k = stiffness.empty() ? 1.0 : stiffness[static_cast<std::size_t>(i)];
    // `ring` collects the vertices within r − 1 rings of i, nearest first.
    rings.start(i);
    ring.assign(1, i);
    for (int depth = 1; depth < r && rings.advance(); ++depth)
      ring.insert(ring.end(), rings.ring().begin(), rings.ring().end());
    for (int v : ring)
      for (int s = adj.begin[static_cast<std::size_t>(v)]; s < adj.begin[static_cast<std::size_t>(v) + 1]; ++s) {
        const int e = adj.edge[static_cast<std::size_t>(s)];
        if (edge_seen[static_cast<std::size_t>(e)] == i) continue;
        edge_seen[static_cast<std::size_t>(e)] = i;
        // Oriented from the ring vertex met first: for r = 1 these are exactly the spokes (i, j).
        lists.add(v, adj.neighbor[static_cast<std::size_t>(s)], weights.w[static_cast<std::size_t>(e)] * k);
      }
    lists.end_cell();
    if (static_cast<long long>(lists.a.size()) > kMaxRingCellEdges)
      throw InvalidInputError("r-ring cells would hold more than " + std::to_string(kMaxRingCellEdges) +
                              " edges (radius " + std::to_string(r) + " where the count passed it" +
                              "): lower the ring radius (--ring-radius, or the session's solver.ring_radius / vertex_ring_radius)");
  }
  return make_cells(mesh.V, lists);
}

}  // namespace arapedit
