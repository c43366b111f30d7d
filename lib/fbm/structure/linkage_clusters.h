#pragma once
// Agglomerative clustering of markers by a pairwise dissimilarity, and a marker-level
// refinement of the clusters: the linkage alternative to the seed paper's first-marker scan
// (structure/sibling_clusters.h), used by `--method auto`.
//
// Clustering: every marker starts as its own cluster; the two clusters of smallest linkage merge
// while that linkage is at or below `threshold`. The linkage between clusters A and B is, over
// their known pairs (a finite dissimilarity), the mean (average linkage, UPGMA), the minimum
// (single) or the maximum (complete). Unknown pairs (NaN) are no evidence either way: they are
// left out of the linkage, and two clusters merge only when at least `min_known_fraction` of
// their |A| |B| pairs are known. Ties merge the pair with the lowest smallest marker index first,
// so the result does not depend on anything but the matrix.
//
// Refinement: each marker is moved to the cluster whose members it is closest to on average
// (known pairs only) when that mean is at or below `threshold` and below the mean to the rest of
// its own cluster (a marker alone in its cluster has no such mean); repeated until nothing moves,
// at most `max_rounds` rounds. Average linkage merges whole clusters at once; this lets single
// markers that an early merge put on the wrong side of a joint go where they fit best.

#include <string>
#include <vector>

#include <Eigen/Core>

namespace fbm {

enum class Linkage { kAverage, kSingle, kComplete };
std::string LinkageName(Linkage linkage);
bool ParseLinkage(const std::string& name, Linkage* linkage);

struct LinkageOptions {
  Linkage linkage = Linkage::kAverage;
  // Clusters merge while their linkage is at or below this, in the dissimilarity's units.
  double threshold = 1.0;
  // Two clusters do not merge when more than this share of their known pairs is above
  // `threshold` on its own, whatever the linkage says; [0, 1]. 1: no such veto; 0: every pair
  // must be at or below the threshold (as complete linkage, in the order of the linkage).
  double max_share_above = 1.0;
  // Share of the pairs between two clusters that must be known for them to merge; (0, 1].
  double min_known_fraction = 0.5;

  bool IsValid(std::string* error) const;
};

struct LinkageClusters {
  std::vector<std::vector<int>> clusters;  // marker indices, ascending; clusters by smallest marker
  std::vector<double> merge_heights;       // linkage of each merge done, in order
};

// `dissimilarity` is M x M, symmetric, NaN for an unknown pair (the diagonal is ignored).
// `cannot_link` (empty, or one label per marker): markers of different labels >= 0 never end in
// one cluster; -1 is free to join anything.
LinkageClusters ComputeLinkageClusters(const LinkageOptions& options, const Eigen::MatrixXd& dissimilarity,
                                       const std::vector<int>& cannot_link = {});

// Moves markers between `clusters` as described above; returns the number of moves. Clusters
// left empty are removed. Markers with a `cannot_link` label >= 0 stay where they are.
int RefineClusters(const Eigen::MatrixXd& dissimilarity, double threshold, int max_rounds,
                   std::vector<std::vector<int>>* clusters, const std::vector<int>& cannot_link = {});

}  // namespace fbm
