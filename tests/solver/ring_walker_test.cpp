#include <doctest/doctest.h>

#include <algorithm>
#include <vector>

#include "solver/energies/ring_walker.h"

namespace {

// CSR adjacency of an undirected graph on n vertices.
struct Graph {
  std::vector<int> begin, neighbor;
};

Graph graph(int n, const std::vector<std::pair<int, int>>& edges) {
  std::vector<std::vector<int>> lists(static_cast<std::size_t>(n));
  for (const auto& [a, b] : edges) {
    lists[static_cast<std::size_t>(a)].push_back(b);
    lists[static_cast<std::size_t>(b)].push_back(a);
  }
  Graph g;
  g.begin.push_back(0);
  for (auto& l : lists) {
    std::sort(l.begin(), l.end());
    g.neighbor.insert(g.neighbor.end(), l.begin(), l.end());
    g.begin.push_back(static_cast<int>(g.neighbor.size()));
  }
  return g;
}

std::vector<int> sorted(std::vector<int> v) {
  std::sort(v.begin(), v.end());
  return v;
}

}  // namespace

TEST_CASE("RingWalker: rings of a path and a cycle, one centre after another") {
  // A path 0-1-2-3-4-5 and, apart, a triangle 6-7-8.
  const Graph g = graph(9, {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}, {6, 7}, {7, 8}, {8, 6}});
  arapedit::RingWalker rings(g.begin, g.neighbor);

  rings.start(2);
  CHECK(rings.ring() == std::vector<int>{2});
  REQUIRE(rings.advance());
  CHECK(sorted(rings.ring()) == std::vector<int>{1, 3});
  REQUIRE(rings.advance());
  CHECK(sorted(rings.ring()) == std::vector<int>{0, 4});
  REQUIRE(rings.advance());
  CHECK(rings.ring() == std::vector<int>{5});
  CHECK_FALSE(rings.advance());  // the path ends
  CHECK(rings.ring() == std::vector<int>{5});

  // A new centre forgets the last one's rings (stamps, no clearing).
  rings.start(0);
  for (int expected = 1; expected <= 5; ++expected) {
    REQUIRE(rings.advance());
    CHECK(rings.ring() == std::vector<int>{expected});
  }
  CHECK_FALSE(rings.advance());

  rings.start(6);  // never leaves its component
  REQUIRE(rings.advance());
  CHECK(sorted(rings.ring()) == std::vector<int>{7, 8});
  CHECK_FALSE(rings.advance());

  rings.start(4);
  REQUIRE(rings.advance());
  CHECK(sorted(rings.ring()) == std::vector<int>{3, 5});
}
