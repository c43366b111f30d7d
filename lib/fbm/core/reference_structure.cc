#include "fbm/core/reference_structure.h"

#include <queue>

#include "fbm/core/error.h"

namespace fbm {

std::vector<int> RerootTree(const std::vector<int>& parent, int new_root) {
  const int n = static_cast<int>(parent.size());
  FBM_CHECK(new_root >= 0 && new_root < n);
  std::vector<std::vector<int>> adjacent(n);
  for (int v = 0; v < n; ++v) {
    if (parent[v] >= 0) {
      adjacent[v].push_back(parent[v]);
      adjacent[parent[v]].push_back(v);
    }
  }
  std::vector<int> out(n, -2);
  out[new_root] = -1;
  std::queue<int> q;
  q.push(new_root);
  while (!q.empty()) {
    const int v = q.front();
    q.pop();
    for (int w : adjacent[v]) {
      if (out[w] == -2) {
        out[w] = v;
        q.push(w);
      }
    }
  }
  for (int v = 0; v < n; ++v) FBM_CHECK(out[v] != -2);  // the input was one tree
  return out;
}

}  // namespace fbm
