#pragma once
// Union-find over 0..n−1 with path halving; a set's root is its smallest element, so labels
// come out in the order of each set's first element. Thread-safety: none (one owner).
#include <algorithm>
#include <cstddef>
#include <numeric>
#include <vector>

namespace arapedit {

class DisjointSets {
 public:
  explicit DisjointSets(int n) : parent_(static_cast<std::size_t>(std::max(n, 0))) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }

  /// The root (smallest element) of v's set.
  int find(int v) {
    while (parent(v) != v) {
      parent(v) = parent(parent(v));
      v = parent(v);
    }
    return v;
  }

  void unite(int a, int b) {
    const int ra = find(a), rb = find(b);
    if (ra != rb) parent(std::max(ra, rb)) = std::min(ra, rb);
  }

  /// One label per element, 0..count−1 in the order of each set's smallest element.
  std::vector<int> labels(int& count) {
    std::vector<int> label(parent_.size(), -1), root_label(parent_.size(), -1);
    count = 0;
    for (int v = 0; v < static_cast<int>(parent_.size()); ++v) {
      int& root = root_label[static_cast<std::size_t>(find(v))];
      if (root < 0) root = count++;
      label[static_cast<std::size_t>(v)] = root;
    }
    return label;
  }

 private:
  int& parent(int v) { return parent_[static_cast<std::size_t>(v)]; }
  std::vector<int> parent_;
};

}  // namespace arapedit
