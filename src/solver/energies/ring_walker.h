#pragma once
// RingWalker: the rings of one vertex after another, breadth-first over a CSR vertex adjacency —
// ring 0 is the centre, ring k the vertices k edges away. Used where every vertex's r-ring is
// visited (the r-ring cells, the ring-radius estimate). Stamps instead of clearing, so visiting
// all n vertices' rings costs what the rings hold, not n per vertex.
// Inputs: begin (#V+1 offsets) and neighbor (indices < #V), e.g. VertexAdjacency's; both must
// outlive the walker. Thread-safety: one walker per thread.
#include <span>
#include <vector>

namespace arapedit {

class RingWalker {
 public:
  RingWalker(std::span<const int> begin, std::span<const int> neighbor);

  /// Starts at `center`: ring() = {center}.
  void start(int center);
  /// Steps to the next ring; false (ring() unchanged) when it would be empty: the component ends.
  bool advance();
  /// The current ring's vertices, in the order first met.
  [[nodiscard]] const std::vector<int>& ring() const { return ring_; }

 private:
  std::span<const int> begin_, neighbor_;
  std::vector<unsigned> seen_;  // seen_[v] == stamp_: v is in a ring of the current centre
  unsigned stamp_ = 0;
  std::vector<int> ring_, next_;
};

}  // namespace arapedit
