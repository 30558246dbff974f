#include "solver/supernodal_symbolic.h"

#include <algorithm>
#include <cstddef>
#include <limits>
#include <string>

#include "geometry/errors.h"

namespace arapedit {
namespace {

using Index = std::size_t;

// Per position k, the positions of unknown order[k]'s neighbours that come before k (`after`
// false: column k's rows in the upper triangle) or after it (true: in the lower triangle), as
// compressed columns. Columns are produced in order, so one pass writes them in place.
void positioned_pattern(const SymmetricAdjacency& pattern, const int* order, const std::vector<int>& position,
                        bool after, std::vector<int>& start, std::vector<int>& rows) {
  const int n = pattern.size();
  start.resize(static_cast<Index>(n) + 1);
  // Each edge once, plus one slot: every neighbour is written and kept only when it belongs
  // (half of them do, unpredictably: a branch there mispredicts half the time).
  rows.resize(pattern.neighbour.size() / 2 + 1);
  const int* neighbour = pattern.neighbour.data();
  const int* position_of = position.data();
  int* row_out = rows.data();
  int out = 0;
  start[0] = 0;
  for (int k = 0; k < n; ++k) {
    const int u = order[k];
    const int end = pattern.start[static_cast<Index>(u) + 1];
    for (int p = pattern.start[static_cast<Index>(u)]; p < end; ++p) {
      const int q = position_of[neighbour[p]];
      row_out[out] = q;
      out += static_cast<int>(after ? q > k : q < k);
    }
    start[static_cast<Index>(k) + 1] = out;
  }
  rows.pop_back();
}

// Nonzeros of each column of L, diagonal included, in O(|A| α(n)) (Gilbert, Ng & Peyton 1994):
// row i's pattern in L is the row subtree spanned by the columns j < i with A(i, j) ≠ 0, so
// column j's count is the number of row subtrees it lies in. Each leaf of a row subtree adds 1
// at itself and takes 1 back at the least common ancestor with the subtree's previous leaf;
// summing these differences up the tree counts every subtree once. `parent` must follow its
// children and each subtree be a range of columns (a postordered etree); the lower pattern
// holds, per column j, its rows i > j.
std::vector<int> column_counts(int n, const std::vector<int>& parent, const std::vector<int>& lower_start,
                               const std::vector<int>& lower_row) {
  const Index un = static_cast<Index>(n);
  std::vector<int> delta(un, 0), first(un, -1);
  for (int k = 0; k < n; ++k) {
    if (first[static_cast<Index>(k)] == -1) delta[static_cast<Index>(k)] = 1;  // an etree leaf: its diagonal
    for (int j = k; j != -1 && first[static_cast<Index>(j)] == -1; j = parent[static_cast<Index>(j)])
      first[static_cast<Index>(j)] = k;  // first descendant: the subtree of j is [first[j], j]
  }
  std::vector<int> max_first(un, -1), previous_leaf(un, -1), ancestor(un);
  for (int i = 0; i < n; ++i) ancestor[static_cast<Index>(i)] = i;
  for (int j = 0; j < n; ++j) {
    const int p = parent[static_cast<Index>(j)];
    if (p != -1) --delta[static_cast<Index>(p)];  // j's own count is not its parent's
    for (int e = lower_start[static_cast<Index>(j)]; e < lower_start[static_cast<Index>(j) + 1]; ++e) {
      const int i = lower_row[static_cast<Index>(e)];
      // j is a leaf of row subtree i unless a column met earlier for i lies in j's subtree.
      if (first[static_cast<Index>(j)] <= max_first[static_cast<Index>(i)]) continue;
      max_first[static_cast<Index>(i)] = first[static_cast<Index>(j)];
      const int previous = previous_leaf[static_cast<Index>(i)];
      previous_leaf[static_cast<Index>(i)] = j;
      ++delta[static_cast<Index>(j)];
      if (previous == -1) continue;
      // The least common ancestor of the two leaves: the root of `previous` in the forest of
      // finished subtrees (path compression keeps the walks short).
      int q = previous;
      while (q != ancestor[static_cast<Index>(q)]) q = ancestor[static_cast<Index>(q)];
      for (int v = previous; v != q;) {
        const int next = ancestor[static_cast<Index>(v)];
        ancestor[static_cast<Index>(v)] = q;
        v = next;
      }
      --delta[static_cast<Index>(q)];
    }
    if (p != -1) ancestor[static_cast<Index>(j)] = p;
  }
  for (int j = 0; j < n; ++j) {
    const int p = parent[static_cast<Index>(j)];
    if (p != -1) delta[static_cast<Index>(p)] += delta[static_cast<Index>(j)];
  }
  return delta;
}

// CHOLMOD's default relaxation (nrelax 4/16/48, zrelax 0.8/0.1/0.05): merge a supernode into
// its parent when the result stays small or gains few explicit zeros.
bool worth_merging(long long columns, double zero_fraction) {
  return columns <= 4 || (columns <= 16 && zero_fraction < 0.8) || (columns <= 48 && zero_fraction < 0.1) ||
         zero_fraction < 0.05;
}

// Entries of a dense lower-trapezoidal block with `columns` columns and `rows` rows.
long long block_entries(long long columns, long long rows) { return columns * rows - columns * (columns - 1) / 2; }

}  // namespace

SymmetricAdjacency symmetric_adjacency(int n, const int* column_start, const int* row) {
  SymmetricAdjacency a;
  const Index un = static_cast<Index>(n);
  a.start.assign(un + 1, 0);
  long long entries = 0;  // both triangles: checked against int's range before any offset is summed
  for (int c = 0; c < n; ++c)
    for (int p = column_start[c]; p < column_start[c + 1]; ++p) {
      const int r = row[p];
      if (r < 0 || r >= n || (p > column_start[c] && r <= row[p - 1]))
        throw SolverError("analyze: column " + std::to_string(c) + " of the pattern has row " + std::to_string(r) +
                          (r < 0 || r >= n ? " outside [0, " + std::to_string(n) + ")" : " out of increasing order"));
      if (r > c) {
        ++a.start[static_cast<Index>(c) + 1];
        ++a.start[static_cast<Index>(r) + 1];
        entries += 2;
      }
    }
  // Refused here, before the offsets' sums overflow.
  if (amd_workspace_size(entries, n) > std::numeric_limits<int>::max())
    throw SolverError("fill-reducing ordering: the " + std::to_string(n) + "-row system has too many entries (" +
                      std::to_string(entries) + ") for AMD's 32-bit indices");
  for (Index v = 0; v < un; ++v) a.start[v + 1] += a.start[v];
  a.neighbour.resize(static_cast<Index>(a.start[un]));
  std::vector<int> cursor(a.start.begin(), a.start.end() - 1);
  for (int c = 0; c < n; ++c)
    for (int p = column_start[c]; p < column_start[c + 1]; ++p)
      if (const int r = row[p]; r > c) {
        a.neighbour[static_cast<Index>(cursor[static_cast<Index>(c)]++)] = r;
        a.neighbour[static_cast<Index>(cursor[static_cast<Index>(r)]++)] = c;
      }
  return a;
}

SupernodalStructure supernodal_symbolic(int n, const int* column_start, const int* row, const int* ordering) {
  return supernodal_symbolic(symmetric_adjacency(n, column_start, row), ordering);
}

SupernodalStructure supernodal_symbolic(const SymmetricAdjacency& pattern, const int* ordering) {
  const int n = pattern.size();
  SupernodalStructure out;
  out.row_start.push_back(0);
  if (n == 0) {
    out.super.push_back(0);
    return out;
  }
  const Index un = static_cast<Index>(n);

  // Elimination tree of the permuted matrix (Liu's algorithm with path compression), from the
  // rows of each column's upper triangle.
  std::vector<int> position(un);
  for (int k = 0; k < n; ++k) position[static_cast<Index>(ordering[k])] = k;
  std::vector<int> upper_start, upper_row;
  positioned_pattern(pattern, ordering, position, false, upper_start, upper_row);
  std::vector<int> parent(un, -1), ancestor(un, -1);
  for (int k = 0; k < n; ++k)
    for (int p = upper_start[static_cast<Index>(k)]; p < upper_start[static_cast<Index>(k) + 1]; ++p) {
      for (int i = upper_row[static_cast<Index>(p)]; i != -1 && i < k;) {
        const int next = ancestor[static_cast<Index>(i)];
        ancestor[static_cast<Index>(i)] = k;
        if (next == -1) parent[static_cast<Index>(i)] = k;
        i = next;
      }
    }

  std::vector<int>().swap(upper_start);
  std::vector<int>().swap(upper_row);

  // Postorder (children in increasing order), so that every subtree is a range of columns.
  std::vector<int> first_child(un, -1), next_sibling(un, -1);
  for (int j = n - 1; j >= 0; --j) {
    const int p = parent[static_cast<Index>(j)];
    if (p < 0) continue;
    next_sibling[static_cast<Index>(j)] = first_child[static_cast<Index>(p)];
    first_child[static_cast<Index>(p)] = j;
  }
  std::vector<int> post;  // post[k]: the node at postorder position k
  post.reserve(un);
  std::vector<int> stack;
  for (int root = 0; root < n; ++root) {
    if (parent[static_cast<Index>(root)] != -1) continue;
    stack.push_back(root);
    while (!stack.empty()) {
      const int j = stack.back();
      const int child = first_child[static_cast<Index>(j)];
      if (child == -1) {
        post.push_back(j);
        stack.pop_back();
      } else {
        first_child[static_cast<Index>(j)] = next_sibling[static_cast<Index>(child)];
        stack.push_back(child);
      }
    }
  }
  std::vector<int> post_position(un);
  for (int k = 0; k < n; ++k) post_position[static_cast<Index>(post[static_cast<Index>(k)])] = k;
  out.perm.resize(un);
  std::vector<int> parent_post(un, -1), children(un, 0);
  for (int k = 0; k < n; ++k) {
    const int j = post[static_cast<Index>(k)];
    out.perm[static_cast<Index>(k)] = ordering[j];
    const int p = parent[static_cast<Index>(j)];
    if (p >= 0) {
      parent_post[static_cast<Index>(k)] = post_position[static_cast<Index>(p)];
      ++children[static_cast<Index>(parent_post[static_cast<Index>(k)])];
    }
  }

  // From here on unknowns are numbered by their final position (postorder of the etree), in
  // which every parent follows its children and every subtree is a range of columns.
  std::vector<int> final_position(un);
  for (int k = 0; k < n; ++k) final_position[static_cast<Index>(out.perm[static_cast<Index>(k)])] = k;
  std::vector<int> lower_start, lower_row;
  positioned_pattern(pattern, out.perm.data(), final_position, true, lower_start, lower_row);
  const std::vector<int> count_post = column_counts(n, parent_post, lower_start, lower_row);

  // Fundamental supernodes: a column joins the previous one's when it is that column's only
  // parent, its only child, and its count is one less.
  std::vector<int> fundamental;  // first column of each
  for (int k = 0; k < n; ++k)
    if (k == 0 || parent_post[static_cast<Index>(k) - 1] != k || count_post[static_cast<Index>(k) - 1] != count_post[static_cast<Index>(k)] + 1 ||
        children[static_cast<Index>(k)] != 1)
      fundamental.push_back(k);
  const int nf = static_cast<int>(fundamental.size());
  fundamental.push_back(n);
  std::vector<int> fundamental_of(un);
  for (int f = 0; f < nf; ++f)
    for (int k = fundamental[static_cast<Index>(f)]; k < fundamental[static_cast<Index>(f) + 1]; ++k) fundamental_of[static_cast<Index>(k)] = f;

  // Relaxed amalgamation, from the last supernode back: f merges into the block that starts
  // right after it when its parent lies in that block (in postorder only a last child can).
  std::vector<int> block_end(static_cast<Index>(nf));
  std::vector<long long> block_columns(static_cast<Index>(nf)), block_rows(static_cast<Index>(nf)), block_zeros(static_cast<Index>(nf), 0);
  std::vector<char> starts_block(static_cast<Index>(nf), 1);
  for (int f = 0; f < nf; ++f) {
    block_end[static_cast<Index>(f)] = f;
    block_columns[static_cast<Index>(f)] = fundamental[static_cast<Index>(f) + 1] - fundamental[static_cast<Index>(f)];
    block_rows[static_cast<Index>(f)] = count_post[static_cast<Index>(fundamental[static_cast<Index>(f)])];
  }
  for (int f = nf - 2; f >= 0; --f) {
    const Index uf = static_cast<Index>(f), g = uf + 1;
    const int last = fundamental[g] - 1;
    const int p = parent_post[static_cast<Index>(last)];
    if (p < 0) continue;
    const int pf = fundamental_of[static_cast<Index>(p)];
    if (pf < static_cast<int>(g) || pf > block_end[g]) continue;
    const long long cols_f = block_columns[uf], rows_f = block_rows[uf];
    const long long columns = cols_f + block_columns[g], rows = cols_f + block_rows[g];
    const long long entries = block_entries(columns, rows);
    const long long nonzeros = block_entries(cols_f, rows_f) + block_entries(block_columns[g], block_rows[g]) - block_zeros[g];
    const long long zeros = entries - nonzeros;
    if (!worth_merging(columns, static_cast<double>(zeros) / static_cast<double>(entries))) continue;
    block_end[uf] = block_end[g];
    block_columns[uf] = columns;
    block_rows[uf] = rows;
    block_zeros[uf] = zeros;
    starts_block[g] = 0;
  }
  std::int64_t total_rows = 0;  // each block's row count is known now: row_index is sized once
  for (int f = 0; f < nf; ++f)
    if (starts_block[static_cast<Index>(f)]) {
      out.super.push_back(fundamental[static_cast<Index>(f)]);
      total_rows += block_rows[static_cast<Index>(f)];
    }
  out.super.push_back(n);
  const int num_super = static_cast<int>(out.super.size()) - 1;
  std::vector<int> super_of(un);
  for (int s = 0; s < num_super; ++s)
    for (int k = out.super[static_cast<Index>(s)]; k < out.super[static_cast<Index>(s) + 1]; ++k) super_of[static_cast<Index>(k)] = s;

  // Row structure: a supernode's columns, then the union of its columns' rows below it and its
  // child supernodes' rows below it.
  std::vector<int> mark(un, -1);
  std::vector<int> child_head(static_cast<Index>(num_super), -1), child_next(static_cast<Index>(num_super), -1);
  // Rows are written unconditionally and kept when below the supernode and new to it (an
  // unpredictable test: branch-free, the pass took 2.2 ms on the armadillo). Marking a row
  // that is not kept is harmless: only rows below `last` are ever compared with s.
  std::vector<int> below(un + 1);
  int* below_out = below.data();
  int* mark_of = mark.data();
  const auto gather = [&](int r, int s, int last, int& count) {
    const int previous = mark_of[r];
    mark_of[r] = s;
    below_out[count] = r;
    count += static_cast<int>((r > last) & (previous != s));
  };
  out.row_index.reserve(static_cast<Index>(total_rows));
  out.row_start.reserve(static_cast<Index>(num_super) + 1);
  for (int s = 0; s < num_super; ++s) {
    const int first = out.super[static_cast<Index>(s)], last = out.super[static_cast<Index>(s) + 1] - 1;
    int count = 0;
    for (int p = lower_start[static_cast<Index>(first)]; p < lower_start[static_cast<Index>(last) + 1]; ++p)
      gather(lower_row[static_cast<Index>(p)], s, last, count);
    for (int t = child_head[static_cast<Index>(s)]; t != -1; t = child_next[static_cast<Index>(t)]) {
      const int t_cols = out.super[static_cast<Index>(t) + 1] - out.super[static_cast<Index>(t)];
      for (std::int64_t p = out.row_start[static_cast<Index>(t)] + t_cols; p < out.row_start[static_cast<Index>(t) + 1]; ++p)
        gather(out.row_index[static_cast<Index>(p)], s, last, count);
    }
    std::sort(below_out, below_out + count);
    for (int c = first; c <= last; ++c) out.row_index.push_back(c);
    out.row_index.insert(out.row_index.end(), below_out, below_out + count);
    out.row_start.push_back(static_cast<std::int64_t>(out.row_index.size()));
    if (count > 0) {
      const int p = super_of[static_cast<Index>(below_out[0])];
      child_next[static_cast<Index>(s)] = child_head[static_cast<Index>(p)];
      child_head[static_cast<Index>(p)] = s;
    }
  }
  return out;
}

}  // namespace arapedit
