// The symbolic factorization against brute force: on random sparse patterns, every entry of the
// true factor (boolean elimination in the returned order) must lie in its supernode's row
// structure, the order must be a permutation, the supernodes must tile the columns and each
// row list must start with the supernode's own columns and then increase.
#include <doctest/doctest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <set>
#include <vector>

#include "solver/supernodal_symbolic.h"

namespace {

struct Pattern {
  int n = 0;
  std::vector<int> start, row;  // both triangles, sorted columns, with the diagonal
};

Pattern random_pattern(int n, int extra_edges, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<std::set<int>> columns(static_cast<std::size_t>(n));
  for (int v = 0; v < n; ++v) columns[static_cast<std::size_t>(v)].insert(v);
  auto connect = [&](int a, int b) {
    columns[static_cast<std::size_t>(a)].insert(b);
    columns[static_cast<std::size_t>(b)].insert(a);
  };
  for (int v = 1; v < n; ++v)
    if (v % 17 != 0) connect(v, static_cast<int>(rng() % static_cast<unsigned>(v)));  // a forest with a few roots
  for (int e = 0; e < extra_edges; ++e) {
    const int a = static_cast<int>(rng() % static_cast<unsigned>(n)), b = static_cast<int>(rng() % static_cast<unsigned>(n));
    if (a != b) connect(a, b);
  }
  Pattern p;
  p.n = n;
  p.start.push_back(0);
  for (const auto& c : columns) {
    p.row.insert(p.row.end(), c.begin(), c.end());
    p.start.push_back(static_cast<int>(p.row.size()));
  }
  return p;
}

}  // namespace

TEST_CASE("supernodal symbolic factorization holds the true factor's pattern") {
  for (unsigned seed = 1; seed <= 12; ++seed) {
    const int n = 40 + static_cast<int>(seed) * 7;
    const Pattern p = random_pattern(n, n / 2, seed);
    CAPTURE(seed);
    // Any order will do: a random one stresses the tree more than AMD's.
    std::vector<int> order(static_cast<std::size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), std::mt19937(seed + 100));
    const arapedit::SupernodalStructure s = arapedit::supernodal_symbolic(n, p.start.data(), p.row.data(), order.data());

    std::vector<int> sorted = s.perm;
    std::sort(sorted.begin(), sorted.end());
    std::vector<int> identity(static_cast<std::size_t>(n));
    std::iota(identity.begin(), identity.end(), 0);
    REQUIRE(sorted == identity);
    REQUIRE(s.super.front() == 0);
    REQUIRE(s.super.back() == n);
    REQUIRE(s.row_start.size() == s.super.size());

    // Boolean elimination in the returned order.
    std::vector<int> position(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) position[static_cast<std::size_t>(s.perm[static_cast<std::size_t>(k)])] = k;
    std::vector<std::vector<char>> filled(static_cast<std::size_t>(n), std::vector<char>(static_cast<std::size_t>(n), 0));
    for (int c = 0; c < n; ++c)
      for (int q = p.start[static_cast<std::size_t>(c)]; q < p.start[static_cast<std::size_t>(c) + 1]; ++q) {
        const int a = position[static_cast<std::size_t>(p.row[static_cast<std::size_t>(q)])], b = position[static_cast<std::size_t>(c)];
        filled[static_cast<std::size_t>(std::max(a, b))][static_cast<std::size_t>(std::min(a, b))] = 1;
      }
    for (int k = 0; k < n; ++k)
      for (int i = k + 1; i < n; ++i)
        if (filled[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)])
          for (int j = k + 1; j < i; ++j)
            if (filled[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)]) filled[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = 1;

    long long true_nonzeros = 0, block_nonzeros = 0;
    for (std::size_t sn = 0; sn + 1 < s.super.size(); ++sn) {
      const int first = s.super[sn], last = s.super[sn + 1] - 1;
      REQUIRE(first <= last);
      const std::vector<int> rows(s.row_index.begin() + s.row_start[sn], s.row_index.begin() + s.row_start[sn + 1]);
      const int cols = last - first + 1;
      REQUIRE(static_cast<int>(rows.size()) >= cols);
      for (int c = 0; c < cols; ++c) CHECK(rows[static_cast<std::size_t>(c)] == first + c);
      CHECK(std::is_sorted(rows.begin(), rows.end()));
      CHECK(std::adjacent_find(rows.begin(), rows.end()) == rows.end());
      block_nonzeros += static_cast<long long>(rows.size()) * cols - static_cast<long long>(cols) * (cols - 1) / 2;
      for (int c = first; c <= last; ++c)
        for (int i = c + 1; i < n; ++i)
          if (filled[static_cast<std::size_t>(i)][static_cast<std::size_t>(c)]) {
            ++true_nonzeros;
            CHECK(std::binary_search(rows.begin(), rows.end(), i));
          }
    }
    true_nonzeros += n;
    // Relaxation adds explicit zeros, within CHOLMOD's bounds (≤ 80% in small supernodes).
    CHECK(block_nonzeros >= true_nonzeros);
    CHECK(block_nonzeros <= 3 * true_nonzeros);
  }
}

TEST_CASE("supernodal symbolic factorization: empty, diagonal and dense patterns") {
  const arapedit::SupernodalStructure empty = arapedit::supernodal_symbolic(0, std::vector<int>{0}.data(), nullptr, nullptr);
  CHECK(empty.super == std::vector<int>{0});
  CHECK(empty.row_index.empty());

  // Diagonal only: a forest of single columns, amalgamated in runs of at most 4 (nrelax[0]).
  const int n = 10;
  std::vector<int> start(n + 1), row(n), order(n);
  for (int k = 0; k < n; ++k) start[static_cast<std::size_t>(k) + 1] = k + 1, row[static_cast<std::size_t>(k)] = k, order[static_cast<std::size_t>(k)] = n - 1 - k;
  const arapedit::SupernodalStructure diagonal = arapedit::supernodal_symbolic(n, start.data(), row.data(), order.data());
  CHECK(diagonal.row_index.size() == static_cast<std::size_t>(n));  // no rows below any column

  // Dense: one supernode holding everything.
  std::vector<int> dense_start{0}, dense_row;
  for (int c = 0; c < n; ++c) {
    for (int r = 0; r < n; ++r) dense_row.push_back(r);
    dense_start.push_back(static_cast<int>(dense_row.size()));
  }
  const arapedit::SupernodalStructure dense = arapedit::supernodal_symbolic(n, dense_start.data(), dense_row.data(), order.data());
  CHECK(dense.super == std::vector<int>{0, n});
  CHECK(dense.row_index.size() == static_cast<std::size_t>(n));
}
