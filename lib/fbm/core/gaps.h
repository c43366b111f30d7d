#pragma once
// Gap statistics of one marker's trajectory: a gap is a maximal run of missing frames. A run at
// the start or the end of the capture counts as a gap too (the marker was not yet or no longer
// seen).

#include "fbm/core/trajectories.h"

namespace fbm {

struct GapStatistics {
  int num_valid = 0;
  int num_gaps = 0;
  int longest_gap = 0;  // frames
  double mean_gap = 0.0;  // frames, 0 without gaps
  double ValidFraction(int num_frames) const {
    return num_frames > 0 ? static_cast<double>(num_valid) / num_frames : 0.0;
  }
};

GapStatistics ComputeGapStatistics(const Trajectories& trajectories, int marker);

}  // namespace fbm
