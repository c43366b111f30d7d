#include "fbm/core/spanning_tree.h"

#include <limits>

#include "fbm/core/error.h"

namespace fbm {

SpanningForest MinimumSpanningForest(const Eigen::MatrixXd& weight, int root) {
  const int n = static_cast<int>(weight.rows());
  FBM_CHECK(weight.cols() == n && root >= 0 && root < n);
  constexpr double kNone = std::numeric_limits<double>::infinity();
  SpanningForest forest{std::vector<int>(n, -1), std::vector<char>(n, 0)};
  std::vector<double> key(n, kNone);
  std::vector<char> in(n, 0);
  auto add = [&](int u) {
    in[u] = 1;
    for (int v = 0; v < n; ++v) {
      const double w = weight(u, v);
      if (!in[v] && w < key[v]) key[v] = w, forest.parent[v] = u;  // NaN: never
    }
  };
  add(root);
  bool from_root = true;
  forest.from_root[root] = 1;
  for (int step = 1; step < n; ++step) {
    int next = -1;
    for (int v = 0; v < n; ++v) {
      if (!in[v] && key[v] < kNone && (next < 0 || key[v] < key[next])) next = v;
    }
    if (next < 0) {  // the tree is complete: the lowest node left starts the next
      from_root = false;
      for (int v = 0; v < n && next < 0; ++v) {
        if (!in[v]) next = v;
      }
      forest.parent[next] = -1;
    }
    forest.from_root[next] = from_root;
    add(next);
  }
  return forest;
}

}  // namespace fbm
