#include "geometry/mesh_simplification.h"

#include <algorithm>
#include <array>
#include <functional>
#include <queue>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "geometry/errors.h"

namespace arapedit {
namespace {

// Symmetric 4×4 error quadric of planes n·x + d = 0, stored as its upper triangle:
// a² ab ac ad b² bc bd c² cd d².
using Quadric = std::array<double, 10>;

void add_plane(Quadric& q, const Eigen::Vector3d& n, double d) {
  const double a = n.x(), b = n.y(), c = n.z();
  const Quadric p = {a * a, a * b, a * c, a * d, b * b, b * c, b * d, c * c, c * d, d * d};
  for (std::size_t k = 0; k < q.size(); ++k) q[k] += p[k];
}

double evaluate(const Quadric& q, const Quadric& r, const Eigen::Vector3d& p) {
  Quadric s;
  for (std::size_t k = 0; k < s.size(); ++k) s[k] = q[k] + r[k];
  const double x = p.x(), y = p.y(), z = p.z();
  return s[0] * x * x + 2 * s[1] * x * y + 2 * s[2] * x * z + 2 * s[3] * x + s[4] * y * y + 2 * s[5] * y * z +
         2 * s[6] * y + s[7] * z * z + 2 * s[8] * z + s[9];
}

// Beyond this valence a vertex is kept: the fan walk and the per-collapse neighbour lists are
// O(valence²), and a hostile fan around one vertex must not make the build quadratic.
constexpr int kMaxRemovableValence = 64;
// Prefers short edges among equally flat ones, so flat regions coarsen evenly, not into slivers.
constexpr double kEdgeLengthWeight = 1e-3;
// Up to this valence, neighbour lists are deduplicated and intersected by linear scans.
constexpr std::size_t kLinearScanValence = 24;

class Simplifier {
 public:
  Simplifier(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const SimplificationOptions& options)
      : V_(V), options_(options) {
    const auto nv = static_cast<std::size_t>(V.rows());
    faces_.resize(static_cast<std::size_t>(F.rows()));
    face_alive_.assign(faces_.size(), 1);
    vertex_faces_.resize(nv);
    quadrics_.assign(nv, Quadric{});
    removable_.assign(nv, 1);
    stamp_.assign(nv, 0);
    for (std::size_t f = 0; f < faces_.size(); ++f) {
      const auto row = static_cast<Eigen::Index>(f);
      faces_[f] = {F(row, 0), F(row, 1), F(row, 2)};
      const auto& t = faces_[f];
      const bool degenerate = t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
      for (int w : t) {
        vertex_faces_[static_cast<std::size_t>(w)].push_back(static_cast<int>(f));
        if (degenerate) removable_[static_cast<std::size_t>(w)] = 0;
      }
      if (degenerate) continue;
      const Eigen::Vector3d n = (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0]));
      const double length = n.norm();
      if (!(length > 0.0)) continue;  // zero-area faces carry no plane
      const Eigen::Vector3d unit = n / length;
      for (int w : t) add_plane(quadrics_[static_cast<std::size_t>(w)], unit, -unit.dot(p(t[0])));
    }
    alive_faces_ = static_cast<int>(faces_.size());
    for (std::size_t w = 0; w < nv; ++w)
      if (removable_[w] != 0) removable_[w] = is_interior_manifold(static_cast<int>(w)) ? 1 : 0;
  }

  SimplifiedTriangles run() {
    SimplifiedTriangles out;
    if (alive_faces_ > options_.target_faces) {
      for (int w = 0; w < static_cast<int>(V_.rows()); ++w) push_best(w);
      while (alive_faces_ > options_.target_faces && !heap_.empty()) {
        const Candidate c = heap_.top();
        heap_.pop();
        const auto u = static_cast<std::size_t>(c.u);
        if (removable_[u] == 0 || c.stamp != stamp_[u] || vertex_faces_[u].empty()) continue;
        if (!collapse_is_valid(c.u, c.v)) {  // its neighbourhood changed since it was queued
          ++stamp_[u];
          push_best(c.u);
          continue;
        }
        collapse(c.u, c.v);
        ++out.removed_vertices;
        out.max_collapse_error = std::max(out.max_collapse_error, c.cost);
      }
    }
    out.F.resize(alive_faces_, 3);
    Eigen::Index row = 0;
    for (std::size_t f = 0; f < faces_.size(); ++f)
      if (face_alive_[f] != 0) out.F.row(row++) << faces_[f][0], faces_[f][1], faces_[f][2];
    return out;
  }

 private:
  struct Candidate {
    double cost;
    int u, v;
    unsigned stamp;
    bool operator>(const Candidate& o) const { return cost > o.cost; }
  };

  [[nodiscard]] Eigen::Vector3d p(int v) const { return V_.row(v).transpose(); }

  // The distinct neighbours of w, in no particular order, into `out`.
  void neighbours(int w, std::vector<int>& out) const {
    out.clear();
    const auto& fan = vertex_faces_[static_cast<std::size_t>(w)];
    for (int f : fan)
      for (int x : faces_[static_cast<std::size_t>(f)])
        if (x != w) out.push_back(x);
    if (fan.size() > kLinearScanValence) {  // a big fan: sort, not the quadratic scan
      std::sort(out.begin(), out.end());
      out.erase(std::unique(out.begin(), out.end()), out.end());
      return;
    }
    // Each neighbour appears twice in a fan of a dozen entries: a scan beats a sort (this
    // function is most of the simplifier's time).
    std::size_t kept = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
      const int x = out[i];
      if (std::find(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(kept), x) ==
          out.begin() + static_cast<std::ptrdiff_t>(kept))
        out[kept++] = x;
    }
    out.resize(kept);
  }

  // One closed, consistently oriented fan: walking from each face to the one across its
  // "next" edge visits every face of w once and comes back.
  [[nodiscard]] bool is_interior_manifold(int w) const {
    const auto& fan = vertex_faces_[static_cast<std::size_t>(w)];
    if (fan.size() < 3 || fan.size() > static_cast<std::size_t>(kMaxRemovableValence)) return false;
    auto corner = [&](int f, int offset) {  // the vertex `offset` places after w in face f
      const auto& t = faces_[static_cast<std::size_t>(f)];
      const int k = t[0] == w ? 0 : (t[1] == w ? 1 : 2);
      return t[static_cast<std::size_t>((k + offset) % 3)];
    };
    int f = fan.front();
    for (std::size_t step = 0; step < fan.size(); ++step) {
      const int next = corner(f, 1);
      int following = -1, matches = 0;
      for (int g : fan)
        if (corner(g, 2) == next) {
          following = g;
          ++matches;
        }
      if (matches != 1) return false;  // a boundary, a non-manifold or a flipped edge
      f = following;
      if (f == fan.front()) return step + 1 == fan.size();
    }
    return false;
  }

  // Link condition (u and v share exactly the two vertices opposite their edge), no triangle
  // folded onto another, none flipped or turned by more than the allowed angle.
  // `neighbours_of_u`: neighbours(u), when the caller has them already.
  [[nodiscard]] bool collapse_is_valid(int u, int v, const std::vector<int>* neighbours_of_u = nullptr) {
    if (vertex_faces_[static_cast<std::size_t>(u)].size() > static_cast<std::size_t>(kMaxRemovableValence))
      return false;
    std::array<int, 2> opposite{};
    int shared_faces = 0;
    for (int f : vertex_faces_[static_cast<std::size_t>(u)]) {
      const auto& t = faces_[static_cast<std::size_t>(f)];
      if (t[0] != v && t[1] != v && t[2] != v) continue;
      if (shared_faces == 2) return false;
      for (int x : t)
        if (x != u && x != v) opposite[static_cast<std::size_t>(shared_faces)] = x;
      ++shared_faces;
    }
    if (shared_faces != 2 || opposite[0] == opposite[1]) return false;
    if (neighbours_of_u == nullptr) {
      neighbours(u, scratch_u_);
      neighbours_of_u = &scratch_u_;
    }
    const std::vector<int>& nu = *neighbours_of_u;
    neighbours(v, scratch_v_);
    std::size_t common = 0;
    if (nu.size() <= kLinearScanValence && scratch_v_.size() <= kLinearScanValence) {
      for (int a : nu) common += static_cast<std::size_t>(std::count(scratch_v_.begin(), scratch_v_.end(), a));
    } else {
      scratch_sorted_.assign(nu.begin(), nu.end());
      std::sort(scratch_sorted_.begin(), scratch_sorted_.end());
      for (int b : scratch_v_)
        common += std::binary_search(scratch_sorted_.begin(), scratch_sorted_.end(), b) ? 1 : 0;
    }
    if (common != 2) return false;
    const Eigen::Vector3d pv = p(v);
    for (int f : vertex_faces_[static_cast<std::size_t>(u)]) {
      const auto& t = faces_[static_cast<std::size_t>(f)];
      if (t[0] == v || t[1] == v || t[2] == v) continue;
      int others = 0;
      for (int x : t)
        if (x == opposite[0] || x == opposite[1]) ++others;
      if (others == 2) return false;  // (v, opposite…) exists already: the fold of a tetrahedron
      std::array<Eigen::Vector3d, 3> q = {p(t[0]), p(t[1]), p(t[2])};
      const Eigen::Vector3d before = (q[1] - q[0]).cross(q[2] - q[0]);
      for (std::size_t k = 0; k < 3; ++k)
        if (t[k] == u) q[k] = pv;
      const Eigen::Vector3d after = (q[1] - q[0]).cross(q[2] - q[0]);
      const double scale = before.norm() * after.norm();
      if (!(scale > 0.0) || before.dot(after) < options_.min_normal_cosine * scale) return false;
    }
    return true;
  }

  void push_best(int u) {
    if (removable_[static_cast<std::size_t>(u)] == 0 || vertex_faces_[static_cast<std::size_t>(u)].empty()) return;
    neighbours(u, scratch_targets_);
    std::vector<std::pair<double, int>>& ranked = scratch_ranked_;
    ranked.clear();
    const Eigen::Vector3d pu = p(u);
    for (int x : scratch_targets_) {
      const double cost = evaluate(quadrics_[static_cast<std::size_t>(u)], quadrics_[static_cast<std::size_t>(x)], p(x)) +
                          kEdgeLengthWeight * (p(x) - pu).squaredNorm();
      ranked.emplace_back(std::max(cost, 0.0), x);  // rounding can make a zero error negative
    }
    // Cheapest first; usually the first is valid, so no full sort.
    while (!ranked.empty()) {
      const auto best = std::min_element(ranked.begin(), ranked.end());
      const auto [cost, x] = *best;
      if (collapse_is_valid(u, x, &scratch_targets_)) {
        heap_.push({cost, u, x, stamp_[static_cast<std::size_t>(u)]});
        return;
      }
      *best = ranked.back();
      ranked.pop_back();
    }
  }

  void collapse(int u, int v) {
    auto& fan = vertex_faces_[static_cast<std::size_t>(u)];
    for (int f : fan) {
      auto& t = faces_[static_cast<std::size_t>(f)];
      if (t[0] == v || t[1] == v || t[2] == v) {
        face_alive_[static_cast<std::size_t>(f)] = 0;
        --alive_faces_;
        for (int x : t)
          if (x != u) std::erase(vertex_faces_[static_cast<std::size_t>(x)], f);
      } else {
        for (int& x : t)
          if (x == u) x = v;
        vertex_faces_[static_cast<std::size_t>(v)].push_back(f);
      }
    }
    fan.clear();
    fan.shrink_to_fit();
    removable_[static_cast<std::size_t>(u)] = 0;
    for (std::size_t k = 0; k < Quadric{}.size(); ++k)
      quadrics_[static_cast<std::size_t>(v)][k] += quadrics_[static_cast<std::size_t>(u)][k];
    std::vector<int>& affected = scratch_affected_;
    neighbours(v, affected);
    affected.push_back(v);
    for (int w : affected) {
      ++stamp_[static_cast<std::size_t>(w)];
      push_best(w);
    }
  }

  const Eigen::MatrixX3d& V_;
  const SimplificationOptions options_;
  std::vector<std::array<int, 3>> faces_;
  std::vector<char> face_alive_;
  std::vector<std::vector<int>> vertex_faces_;
  std::vector<Quadric> quadrics_;
  std::vector<char> removable_;  // alive, interior, manifold, small valence
  std::vector<unsigned> stamp_;  // bumped when a vertex's neighbourhood changes: older candidates are stale
  std::priority_queue<Candidate, std::vector<Candidate>, std::greater<>> heap_;
  int alive_faces_ = 0;
  std::vector<int> scratch_u_, scratch_v_, scratch_targets_, scratch_affected_, scratch_sorted_;
  std::vector<std::pair<double, int>> scratch_ranked_;
};

}  // namespace

SimplifiedTriangles simplify_by_vertex_removal(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                                               const SimplificationOptions& options) {
  if (options.target_faces < 0)
    throw InvalidInputError("simplify: target_faces must be >= 0, got " + std::to_string(options.target_faces));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (F(f, k) < 0 || F(f, k) >= V.rows())
        throw InvalidInputError("simplify: face " + std::to_string(f) + " has vertex index " +
                                std::to_string(F(f, k)) + " outside [0, " + std::to_string(V.rows()) + ")");
  return Simplifier(V, F, options).run();
}

}  // namespace arapedit
