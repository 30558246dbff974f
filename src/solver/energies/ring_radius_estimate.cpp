#include "solver/energies/ring_radius_estimate.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "geometry/errors.h"
#include "solver/energies/ring_walker.h"

namespace arapedit {
namespace {

/// Undirected vertex adjacency in CSR form, from the triangles (no weights needed).
struct Adjacency {
  std::vector<int> begin, neighbor;
};

Adjacency adjacency_of(const Mesh& mesh) {
  const auto n = static_cast<std::size_t>(mesh.num_vertices());
  std::vector<std::pair<int, int>> half;
  half.reserve(6 * static_cast<std::size_t>(mesh.num_faces()));
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = mesh.F(f, c), b = mesh.F(f, (c + 1) % 3);
      half.emplace_back(a, b);
      half.emplace_back(b, a);
    }
  std::sort(half.begin(), half.end());
  half.erase(std::unique(half.begin(), half.end()), half.end());
  Adjacency adj;
  adj.begin.assign(n + 1, 0);
  adj.neighbor.reserve(half.size());
  for (const auto& [a, b] : half) {
    ++adj.begin[static_cast<std::size_t>(a) + 1];
    adj.neighbor.push_back(b);
  }
  for (std::size_t v = 0; v < n; ++v) adj.begin[v + 1] += adj.begin[v];
  return adj;
}

}  // namespace

RingRadiusEstimate estimate_ring_radius(const Mesh& mesh, double fraction, int max_radius) {
  if (!(fraction > 0.0 && fraction <= 1.0))
    throw InvalidInputError("ring radius estimate: fraction must be in (0, 1] of the bounding-box diagonal, got " +
                            std::to_string(fraction));
  if (max_radius < 1 || max_radius > kMaxEstimatedRingRadius)
    throw InvalidInputError("ring radius estimate: max_radius must be in [1, " +
                            std::to_string(kMaxEstimatedRingRadius) + "], got " + std::to_string(max_radius));
  const int n = mesh.num_vertices();
  if (n == 0) throw InvalidInputError("ring radius estimate: mesh has no vertices");
  for (int v = 0; v < n; ++v)
    if (!mesh.V.row(v).allFinite())
      throw InvalidInputError("ring radius estimate: vertex " + std::to_string(v) + " has a non-finite position");
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c)
      if (mesh.F(f, c) < 0 || mesh.F(f, c) >= n)
        throw InvalidInputError("ring radius estimate: face " + std::to_string(f) + " refers to vertex " +
                                std::to_string(mesh.F(f, c)) + " of " + std::to_string(n));
  // Over the triangles' vertices: a vertex in no triangle must not stretch the length r aims at.
  const double target = fraction * bounding_box_of_faces(mesh.V, mesh.F).diagonal();
  if (!(target > 0.0) || !std::isfinite(target))
    throw InvalidInputError("ring radius estimate: the mesh's triangles have no extent (their vertices coincide)");

  // h_v: mean edge length of v's incident triangles (each triangle's mean edge, averaged).
  std::vector<double> h(static_cast<std::size_t>(n), 0.0);
  std::vector<int> faces(static_cast<std::size_t>(n), 0);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    double perimeter = 0.0;
    for (int c = 0; c < 3; ++c) perimeter += (mesh.V.row(mesh.F(f, c)) - mesh.V.row(mesh.F(f, (c + 1) % 3))).norm();
    for (int c = 0; c < 3; ++c) {
      h[static_cast<std::size_t>(mesh.F(f, c))] += perimeter / 3.0;
      ++faces[static_cast<std::size_t>(mesh.F(f, c))];
    }
  }
  for (std::size_t v = 0; v < h.size(); ++v)
    if (faces[v] > 0) h[v] /= faces[v];

  const Adjacency adj = adjacency_of(mesh);
  RingRadiusEstimate out;
  out.target_length = target;
  out.radius.assign(static_cast<std::size_t>(n), 1);
  RingWalker rings(adj.begin, adj.neighbor);
  for (int i = 0; i < n; ++i) {
    if (faces[static_cast<std::size_t>(i)] == 0) continue;  // in no triangle: no cell to size
    rings.start(i);
    double covered = 0.0;
    int r = 0;
    while (r < max_radius) {
      double step = 0.0;
      for (int v : rings.ring()) step += h[static_cast<std::size_t>(v)];
      step /= static_cast<double>(rings.ring().size());
      // Ring r + 1 would cover `covered + step`: take it unless ring r is nearer the target.
      if (r >= 1 && covered + step - target > target - covered) break;
      if (!rings.advance()) break;  // the component ends: a larger r would add no edges
      covered += step;
      ++r;
      if (covered >= target) break;
    }
    out.radius[static_cast<std::size_t>(i)] = std::max(1, r);
  }
  return out;
}

}  // namespace arapedit
