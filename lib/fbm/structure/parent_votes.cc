#include "fbm/structure/parent_votes.h"

#include <cmath>

#include "fbm/core/error.h"

namespace fbm {

ParentVotesResult ComputeParentVotes(const std::vector<std::vector<int>>& groups, const Eigen::MatrixXd& re,
                                     int root) {
  const int G = static_cast<int>(groups.size());
  FBM_CHECK(root >= 0 && root < G);
  std::vector<int> group_of(static_cast<std::size_t>(re.rows()), -1);
  for (int g = 0; g < G; ++g) {
    for (int m : groups[g]) group_of[m] = g;
  }
  ParentVotesResult r;
  r.parent.assign(G, -1);
  r.votes.resize(G);
  // in_subtree(x, g): x is g or below g in the tree so far.
  auto in_subtree = [&](int x, int g) {
    for (int y = x; y >= 0; y = r.parent[y]) {
      if (y == g) return true;
    }
    return false;
  };
  for (int g = G - 1; g >= 0; --g) {
    if (g == root) continue;
    std::vector<char> excluded(G, 0);
    for (int h = 0; h < G; ++h) excluded[h] = in_subtree(h, g);
    std::map<int, double> best_candidate_range;  // group -> smallest R^E of a candidate in it
    for (int a : groups[g]) {
      int candidate = -1;
      for (int b = 0; b < re.rows(); ++b) {
        // Markers in no group (auto's unassigned ones) are no candidates.
        if (group_of[b] < 0 || excluded[group_of[b]] || std::isnan(re(a, b))) continue;
        if (candidate < 0 || re(a, b) < re(a, candidate)) candidate = b;
      }
      if (candidate < 0) continue;  // abstains
      const int h = group_of[candidate];
      ++r.votes[g][h];
      auto [it, inserted] = best_candidate_range.try_emplace(h, re(a, candidate));
      if (!inserted) it->second = std::min(it->second, re(a, candidate));
    }
    if (r.votes[g].empty()) {
      r.parent[g] = root;
      r.notes.push_back("group " + std::to_string(g) + " has no known distance range to any allowed marker; its parent is the root");
      continue;
    }
    int chosen = -1;
    for (const auto& [h, count] : r.votes[g]) {  // ascending group id
      if (chosen < 0 || count > r.votes[g][chosen] ||
          (count == r.votes[g][chosen] && best_candidate_range[h] < best_candidate_range[chosen])) {
        chosen = h;
      }
    }
    r.parent[g] = chosen;
  }
  return r;
}

}  // namespace fbm
