#include "fbm/core/spanning_tree.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>
#include <set>
#include <tuple>
#include <utility>

#include <gtest/gtest.h>

namespace fbm {
namespace {

constexpr double kNone = std::numeric_limits<double>::infinity();

// Kruskal's algorithm: the edges of the minimum spanning forest, each as (lower, higher) node.
std::set<std::pair<int, int>> KruskalEdges(const Eigen::MatrixXd& w) {
  const int n = static_cast<int>(w.rows());
  std::vector<std::tuple<double, int, int>> edges;
  for (int u = 0; u < n; ++u) {
    for (int v = u + 1; v < n; ++v) {
      if (w(u, v) < kNone) edges.push_back({w(u, v), u, v});
    }
  }
  std::sort(edges.begin(), edges.end());
  std::vector<int> set(n);
  std::iota(set.begin(), set.end(), 0);
  auto find = [&](int x) {
    while (set[x] != x) x = set[x];
    return x;
  };
  std::set<std::pair<int, int>> tree;
  for (const auto& [weight, u, v] : edges) {
    if (find(u) == find(v)) continue;
    set[find(u)] = find(v);
    tree.insert({u, v});
  }
  return tree;
}

// Random graphs with distinct weights (so the minimum spanning forest is unique), some edges
// missing: the forest's edges are Kruskal's, and the root's tree holds exactly what it reaches.
TEST(SpanningTree, AgreesWithKruskalOnRandomGraphs) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 12;
    Eigen::MatrixXd w = Eigen::MatrixXd::Constant(n, n, kNone);
    for (int a = 0; a < n; ++a) {
      for (int b = a + 1; b < n; ++b) {
        if (u(rng) < 0.5) w(a, b) = w(b, a) = u(rng);
      }
    }
    const int root = static_cast<int>(rng() % n);
    const SpanningForest f = MinimumSpanningForest(w, root);
    std::set<std::pair<int, int>> edges;
    for (int v = 0; v < n; ++v) {
      if (f.parent[v] >= 0) edges.insert({std::min(v, f.parent[v]), std::max(v, f.parent[v])});
    }
    EXPECT_EQ(edges, KruskalEdges(w)) << trial;
    EXPECT_EQ(f.parent[root], -1);
    for (int v = 0; v < n; ++v) {
      int x = v, hops = 0;
      while (f.parent[x] >= 0 && hops <= n) x = f.parent[x], ++hops;
      EXPECT_LE(hops, n) << "a cycle";
      EXPECT_EQ(f.from_root[v] != 0, x == root) << trial << " node " << v;
    }
  }
}

// Equal weights: the lower node joins first, from the node that entered the tree first.
TEST(SpanningTree, TiesGoToTheLowerNode) {
  Eigen::MatrixXd w = Eigen::MatrixXd::Constant(4, 4, 1.0);
  const SpanningForest f = MinimumSpanningForest(w, 2);
  EXPECT_EQ(f.parent, (std::vector<int>{2, 2, -1, 2}));
  Eigen::MatrixXd none = Eigen::MatrixXd::Constant(3, 3, kNone);
  const SpanningForest apart = MinimumSpanningForest(none, 1);
  EXPECT_EQ(apart.parent, (std::vector<int>{-1, -1, -1}));
  EXPECT_EQ(apart.from_root, (std::vector<char>{0, 1, 0}));
}

}  // namespace
}  // namespace fbm
