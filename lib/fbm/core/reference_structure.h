#pragma once
// The true structure of a capture, against which an inferred FBM is scored: which segment each
// marker rides on, and the segment tree rooted as FBM roots it (at the head). Written by the
// synthetic generator into truth.json; read by `fbm score` (io/truth_io.h).

#include <string>
#include <vector>

namespace fbm {

struct ReferenceStructure {
  std::vector<std::string> marker_labels;
  std::vector<int> marker_segment;      // per marker; -1 for a marker on no body part (a ghost)
  std::vector<std::string> segment_names;
  std::vector<int> segment_parent;      // rooted at `root_segment`; -1 for the root
  int root_segment = 0;

  int FindMarker(const std::string& label) const {
    for (std::size_t i = 0; i < marker_labels.size(); ++i) {
      if (marker_labels[i] == label) return static_cast<int>(i);
    }
    return -1;
  }
};

// Re-roots a tree (parent per node, one root) at `new_root`: the parent of each node becomes its
// neighbour on the path to new_root.
std::vector<int> RerootTree(const std::vector<int>& parent, int new_root);

}  // namespace fbm
