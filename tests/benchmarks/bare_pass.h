#pragma once
// The bound of issue 11: a bare pass over every pair-frame of a capture that keeps only the
// running minimum and maximum of the squared distance (the least work any R^E needs), in float,
// structure of arrays, tiled like fbm (16 markers x 2 048 frames in cache), vectorised (AVX2
// where the CPU has it), on `threads` threads. The layout is prepared once, outside the timing.

#include <vector>

#include "fbm/core/trajectories.h"

namespace fbm::bench {

struct BarePassData {
  int markers = 0;
  std::size_t frames = 0;
  std::vector<std::vector<float>> xyz;  // per marker: all x, then all y, then all z
};

BarePassData PrepareBarePass(const Trajectories& t);
// Returns the sum over pairs of the range of the distance, so that nothing is optimised away.
double BarePass(const BarePassData& data, int threads);

}  // namespace fbm::bench
