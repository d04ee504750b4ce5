#pragma once
/// @file
/// Disjoint sets over 0..n-1 with path halving (internal to the modeling library).

#include <cstddef>
#include <numeric>
#include <vector>

namespace artisan::modeling::detail {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(static_cast<std::size_t>(n)) {
    std::iota(parent.begin(), parent.end(), 0);
  }
  int find(int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void join(int a, int b) { parent[find(a)] = find(b); }
};

}  // namespace artisan::modeling::detail
