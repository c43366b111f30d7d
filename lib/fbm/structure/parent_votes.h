#pragma once
// Parent voting, step 3 of the seed paper.
//
// The groups are visited bottom-up: from the last formed (lowest in TDCB order) to the first.
// For a group g that is not the root, every marker a of g proposes its candidate: the marker b
// with the smallest R^E_ab among the markers outside g and outside the groups already below g
// in the tree (g's current subtree); markers whose R^E to every allowed marker is unknown
// abstain. g's parent is the group that received the most candidates.
//   Tie rule: among the tied groups, the one holding the candidate with the smallest R^E; then
//   the lower group id.
//   No candidate at all (every R^E unknown): the parent is the root, with a note.
// The root is the group holding P0 and gets no parent. Because a parent is never taken from
// the subtree, no cycle can form and the result is always a tree rooted at the root group.

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace fbm {

struct ParentVotesResult {
  std::vector<int> parent;               // per group; -1 for the root
  std::vector<std::map<int, int>> votes;  // per group: candidate group -> count
  std::vector<std::string> notes;
};

ParentVotesResult ComputeParentVotes(const std::vector<std::vector<int>>& groups, const Eigen::MatrixXd& distance_range,
                                     int root_group);

}  // namespace fbm
