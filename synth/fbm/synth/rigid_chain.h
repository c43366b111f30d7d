#pragma once
// A rigid kinematic chain with known structure: the smallest synthetic body, for tests, the demo
// and scaling runs until the full body generator (bodies as data, artefacts) arrives.
//
// Segment 0 is the root, at the top (2 m up, like a head); segment i > 0 hangs below segment
// i - 1 by a ball joint at the parent's distal end (segment axis: local -z). Each joint turns through smooth, non-periodic angles (a sum of sinusoids with
// random frequencies and phases, amplitude `amplitude_deg` per axis), and the root drifts and
// turns slowly. Markers sit at random offsets around each segment's long axis, at least
// `min_offset_mm` from it, so that no three markers of a segment are collinear. Optional white
// noise (sigma `noise_mm`) is added to every coordinate. Frame 0 is a still rest pose.

#include <cstdint>
#include <vector>

#include "fbm/core/capture.h"

namespace fbm::synth {

struct RigidChainOptions {
  int num_segments = 4;             // >= 1
  int markers_per_segment = 3;      // >= 1
  double segment_length_mm = 300.0; // distance between consecutive joints
  double min_offset_mm = 40.0;      // marker distance from the segment axis, at least
  double max_offset_mm = 90.0;
  double amplitude_deg = 45.0;      // joint rotation amplitude per axis
  double noise_mm = 0.0;            // white measurement noise, sigma
  double seconds = 20.0;
  double rate_hz = 100.0;
  std::uint64_t seed = 1;

  bool IsValid(std::string* error) const;
};

struct RigidChainTruth {
  std::vector<int> marker_segment;  // per marker
  std::vector<int> segment_parent;  // per segment, -1 for the root
  // World positions of the joint centres (joint i joins segment i to i - 1), mm,
  // num_segments x num_frames; joint 0 is the root origin.
  std::vector<std::vector<Eigen::Vector3d>> joint_centres_mm;
};

// The capture (labels "S<segment>M<marker>", valid everywhere) and its truth.
Capture GenerateRigidChain(const RigidChainOptions& options, RigidChainTruth* truth = nullptr);

}  // namespace fbm::synth
