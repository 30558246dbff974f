#include "solver/energies/ring_walker.h"

#include <algorithm>

namespace arapedit {

RingWalker::RingWalker(std::span<const int> begin, std::span<const int> neighbor)
    : begin_(begin), neighbor_(neighbor), seen_(begin.empty() ? 0 : begin.size() - 1, 0) {}

void RingWalker::start(int center) {
  if (++stamp_ == 0) {  // wrapped after 2³² centres: old stamps could match again
    std::fill(seen_.begin(), seen_.end(), 0u);
    stamp_ = 1;
  }
  seen_[static_cast<std::size_t>(center)] = stamp_;
  ring_.assign(1, center);
}

bool RingWalker::advance() {
  next_.clear();
  for (int v : ring_)
    for (int s = begin_[static_cast<std::size_t>(v)]; s < begin_[static_cast<std::size_t>(v) + 1]; ++s) {
      const int u = neighbor_[static_cast<std::size_t>(s)];
      if (seen_[static_cast<std::size_t>(u)] == stamp_) continue;
      seen_[static_cast<std::size_t>(u)] = stamp_;
      next_.push_back(u);
    }
  if (next_.empty()) return false;
  ring_.swap(next_);
  return true;
}

}  // namespace arapedit
