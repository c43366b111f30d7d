#pragma once
// Sibling clustering, step 2 of the seed paper. Markers are scanned in TDCB order; the first
// free marker starts a cluster (its initial marker) and every later free marker joins it when
// both its R^E and its R^c to the initial marker are at or below the thresholds. There is no
// linkage update: membership is decided against the initial marker only. A pair with unknown
// statistics (NaN) never joins. A NaN threshold admits nobody.

#include <vector>

#include <Eigen/Core>

namespace fbm {

// Groups in the order they were formed, each listing its markers in TDCB order (the first is
// the initial marker). Every marker is in exactly one group.
std::vector<std::vector<int>> ComputeSiblingClusters(const std::vector<int>& tdcb_order,
                                                     const Eigen::MatrixXd& distance_range,
                                                     const Eigen::MatrixXd& coherence_range,
                                                     double distance_threshold, double coherence_threshold);

}  // namespace fbm
