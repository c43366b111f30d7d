#include "fbm/structure/linkage_clusters.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fbm/core/error.h"

namespace fbm {

std::string LinkageName(Linkage linkage) {
  switch (linkage) {
    case Linkage::kAverage: return "average";
    case Linkage::kSingle: return "single";
    case Linkage::kComplete: return "complete";
  }
  return "average";
}

bool ParseLinkage(const std::string& name, Linkage* linkage) {
  for (Linkage l : {Linkage::kAverage, Linkage::kSingle, Linkage::kComplete}) {
    if (name == LinkageName(l)) {
      *linkage = l;
      return true;
    }
  }
  return false;
}

bool LinkageOptions::IsValid(std::string* error) const {
  if (!std::isfinite(threshold)) {
    *error = "linkage: threshold must be finite";
    return false;
  }
  if (!(max_share_above >= 0 && max_share_above <= 1)) {
    *error = "linkage: max_share_above must be in [0, 1]";
    return false;
  }
  if (!(min_known_fraction > 0 && min_known_fraction <= 1)) {
    *error = "linkage: min_known_fraction must be in (0, 1]";
    return false;
  }
  return true;
}

LinkageClusters ComputeLinkageClusters(const LinkageOptions& options, const Eigen::MatrixXd& d,
                                       const std::vector<int>& cannot_link) {
  std::string error;
  if (!options.IsValid(&error)) throw Error(error);
  FBM_CHECK(d.rows() == d.cols());
  const int M = static_cast<int>(d.rows());
  // Between active clusters i and j: the sum, the count, the minimum and the maximum of their
  // known pair dissimilarities (the Lance-Williams updates of all three linkages are sums,
  // minima and maxima of these).
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(M, M), lo(M, M), hi(M, M);
  Eigen::MatrixXi known = Eigen::MatrixXi::Zero(M, M), over = known;
  lo.setConstant(std::numeric_limits<double>::infinity());
  hi.setConstant(-std::numeric_limits<double>::infinity());
  for (int a = 0; a < M; ++a) {
    for (int b = 0; b < M; ++b) {
      if (a == b || std::isnan(d(a, b))) continue;
      sum(a, b) = d(a, b);
      known(a, b) = 1;
      over(a, b) = d(a, b) > options.threshold ? 1 : 0;
      lo(a, b) = hi(a, b) = d(a, b);
    }
  }
  FBM_CHECK(cannot_link.empty() || static_cast<int>(cannot_link.size()) == M);
  std::vector<std::vector<int>> members(M);
  std::vector<char> active(M, 1);
  std::vector<int> label(M, -1);  // per active cluster: the cannot-link label it carries
  for (int a = 0; a < M; ++a) members[a] = {a};
  if (!cannot_link.empty()) label = cannot_link;
  auto link = [&](int i, int j) {
    switch (options.linkage) {
      case Linkage::kAverage: return sum(i, j) / known(i, j);
      case Linkage::kSingle: return lo(i, j);
      case Linkage::kComplete: return hi(i, j);
    }
    return 0.0;
  };
  // Whether active clusters i < j may merge, with their linkage in *l.
  auto eligible = [&](int i, int j, double* l) {
    if (known(i, j) == 0) return false;
    if (label[i] >= 0 && label[j] >= 0 && label[i] != label[j]) return false;
    const double pairs = static_cast<double>(members[i].size() * members[j].size());
    if (known(i, j) < options.min_known_fraction * pairs) return false;
    if (over(i, j) > options.max_share_above * known(i, j)) return false;
    *l = link(i, j);
    return true;
  };
  // Each active cluster's best partner among the higher ones: the smallest linkage, the lowest
  // index among equal ones (-1 and infinity: none). The merge is then the best of the rows, the
  // lowest row among equal ones: the first pair of smallest linkage in the order (i, then j),
  // as a scan of every pair finds it, in O(M) per merge instead of O(M^2) (1 000 markers: the
  // scan took 0.79 and 0.40 s for the two clusterings of `--method auto`).
  std::vector<int> row_j(M, -1);
  std::vector<double> row_l(M, std::numeric_limits<double>::infinity());
  auto scan_row = [&](int i) {
    row_j[i] = -1;
    row_l[i] = std::numeric_limits<double>::infinity();
    for (int j = i + 1; j < M; ++j) {
      double l;
      if (active[j] && eligible(i, j, &l) && l < row_l[i]) row_l[i] = l, row_j[i] = j;  // strict: the lowest j wins ties
    }
  };
  for (int i = 0; i < M; ++i) scan_row(i);
  LinkageClusters r;
  while (true) {
    int bi = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < M; ++i) {
      if (active[i] && row_l[i] < best) best = row_l[i], bi = i;  // strict: the lowest row wins ties
    }
    if (bi < 0 || !(best <= options.threshold)) break;
    const int bj = row_j[bi];
    r.merge_heights.push_back(best);
    // Merge bj into bi (bi < bj, so the merged cluster keeps the lower index).
    for (int k = 0; k < M; ++k) {
      if (!active[k] || k == bi || k == bj) continue;
      sum(bi, k) = sum(k, bi) = sum(bi, k) + sum(bj, k);
      known(bi, k) = known(k, bi) = known(bi, k) + known(bj, k);
      over(bi, k) = over(k, bi) = over(bi, k) + over(bj, k);
      lo(bi, k) = lo(k, bi) = std::min(lo(bi, k), lo(bj, k));
      hi(bi, k) = hi(k, bi) = std::max(hi(bi, k), hi(bj, k));
    }
    if (label[bi] < 0) label[bi] = label[bj];
    members[bi].insert(members[bi].end(), members[bj].begin(), members[bj].end());
    members[bj].clear();
    active[bj] = 0;
    // The rows the merge changed: bi's own; a lower row's pair with bi (rescanned when its best
    // was bi or bj, else compared with its best); a row between them whose best was bj.
    scan_row(bi);
    for (int k = 0; k < bj; ++k) {
      if (!active[k] || k == bi) continue;
      if (row_j[k] == bi || row_j[k] == bj) {
        scan_row(k);
        continue;
      }
      double l;
      if (k < bi && eligible(k, bi, &l) && (l < row_l[k] || (l == row_l[k] && bi < row_j[k]))) row_l[k] = l, row_j[k] = bi;
    }
  }
  for (int i = 0; i < M; ++i) {
    if (!active[i]) continue;
    std::sort(members[i].begin(), members[i].end());
    r.clusters.push_back(members[i]);
  }
  return r;
}

int RefineClusters(const Eigen::MatrixXd& d, double threshold, int max_rounds, std::vector<std::vector<int>>* clusters,
                   const std::vector<int>& cannot_link) {
  const int M = static_cast<int>(d.rows());
  std::vector<int> cluster_of(M, -1);
  for (std::size_t c = 0; c < clusters->size(); ++c) {
    for (int m : (*clusters)[c]) cluster_of[m] = static_cast<int>(c);
  }
  const int C = static_cast<int>(clusters->size());
  int moves = 0;
  for (int round = 0; round < max_rounds; ++round) {
    bool moved = false;
    for (int m = 0; m < M; ++m) {
      if (cluster_of[m] < 0 || (!cannot_link.empty() && cannot_link[m] >= 0)) continue;
      std::vector<double> sum(C, 0.0);
      std::vector<int> count(C, 0);
      for (int b = 0; b < M; ++b) {
        if (b == m || cluster_of[b] < 0 || std::isnan(d(m, b))) continue;
        sum[cluster_of[b]] += d(m, b);
        ++count[cluster_of[b]];
      }
      const int own = cluster_of[m];
      double own_mean = count[own] > 0 ? sum[own] / count[own] : std::numeric_limits<double>::infinity();
      int best = own;
      double best_mean = own_mean;
      for (int c = 0; c < C; ++c) {
        if (c == own || count[c] == 0) continue;
        const double mean = sum[c] / count[c];
        if (mean <= threshold && mean < best_mean) best = c, best_mean = mean;
      }
      if (best != own) {
        cluster_of[m] = best;
        ++moves;
        moved = true;
      }
    }
    if (!moved) break;
  }
  std::vector<std::vector<int>> out(C);
  for (int m = 0; m < M; ++m) {
    if (cluster_of[m] >= 0) out[cluster_of[m]].push_back(m);
  }
  clusters->clear();
  for (auto& c : out) {
    if (!c.empty()) clusters->push_back(std::move(c));
  }
  return moves;
}

}  // namespace fbm
