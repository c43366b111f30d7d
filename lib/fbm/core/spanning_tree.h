#pragma once
// The minimum spanning tree of a weighted graph (Prim), as a parent per node: the tree of the
// parts of `--method auto` (weights: joint residuals) and the relinked tree of `fbm joints`.

#include <vector>

#include <Eigen/Core>

namespace fbm {

struct SpanningForest {
  std::vector<int> parent;      // per node; -1 for the root and for the first node of every other tree
  std::vector<char> from_root;  // per node: 1 when the root's tree holds it
};

// `weight`: n x n, symmetric, +infinity (or NaN) for no edge; the diagonal is not read. Grows a
// tree from `root` (0 <= root < n), each step adding the node of the lightest edge to the tree
// (ties: the lower node, then the edge from the node added first); nodes it cannot reach grow
// trees of their own in the same way, each from its lowest node.
SpanningForest MinimumSpanningForest(const Eigen::MatrixXd& weight, int root);

}  // namespace fbm
