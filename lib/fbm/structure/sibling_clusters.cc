#include "fbm/structure/sibling_clusters.h"

#include "fbm/core/error.h"

namespace fbm {

std::vector<std::vector<int>> ComputeSiblingClusters(const std::vector<int>& order, const Eigen::MatrixXd& re,
                                                     const Eigen::MatrixXd& rc, double te, double tc) {
  const auto n = static_cast<int>(order.size());
  FBM_CHECK(re.rows() == n && re.cols() == n && rc.rows() == n && rc.cols() == n);
  std::vector<char> taken(n, 0);
  std::vector<std::vector<int>> groups;
  for (int i = 0; i < n; ++i) {
    const int a = order[i];
    if (taken[a]) continue;
    taken[a] = 1;
    groups.push_back({a});
    for (int j = i + 1; j < n; ++j) {
      const int b = order[j];
      // Comparisons with NaN are false: unknown pairs and NaN thresholds never join.
      if (!taken[b] && re(a, b) <= te && rc(a, b) <= tc) {
        taken[b] = 1;
        groups.back().push_back(b);
      }
    }
  }
  return groups;
}

}  // namespace fbm
