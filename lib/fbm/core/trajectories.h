#pragma once
// Marker trajectories: #markers x #frames samples of a 3-D position in millimetres, each with an
// explicit validity flag. An occluded (missing) sample is never stored as (0,0,0): its stored
// coordinates are NaN *and* its flag is false, and the checked accessors refuse to return it, so
// no later code can read a gap as data.
//
// Storage is marker-major (all frames of marker 0, then marker 1, ...) because every pairwise
// statistic of FBM walks two markers over all frames. Coordinates are stored as float: a 24-bit
// mantissa resolves 0.5 um at 8 m, the precision of C3D float files and far below any marker
// system's noise, and it halves the memory of long captures. Arithmetic is done in double.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "fbm/core/error.h"
#include "fbm/core/internal/parallel.h"

namespace fbm {

class Trajectories {
 public:
  Trajectories() = default;
  // All samples start missing.
  Trajectories(int num_markers, int num_frames);

  int NumMarkers() const { return num_markers_; }
  int NumFrames() const { return num_frames_; }

  bool IsValid(int marker, int frame) const { return valid_[Index(marker, frame)] != 0; }

  // The position of a valid sample, in mm. Aborts (FBM_CHECK) on a missing sample.
  Eigen::Vector3d Position(int marker, int frame) const;

  // Whether SetPosition can store the position: finite, and every coordinate within float range
  // (below 3e38 mm in magnitude). Readers turn other samples into gaps.
  static bool Storable(const Eigen::Vector3d& position_mm) {
    return position_mm.allFinite() && position_mm.cwiseAbs().maxCoeff() < 3e38;
  }

  // Stores a valid sample. Aborts on a position that is not Storable: readers turn those into gaps.
  // Inline: the readers store every sample through it.
  void SetPosition(int marker, int frame, const Eigen::Vector3d& position_mm) {
    FBM_CHECK(marker >= 0 && marker < num_markers_ && frame >= 0 && frame < num_frames_);
    FBM_CHECK(Storable(position_mm));
    const std::size_t i = Index(marker, frame);
    xyz_mm_[3 * i + 0] = static_cast<float>(position_mm.x());
    xyz_mm_[3 * i + 1] = static_cast<float>(position_mm.y());
    xyz_mm_[3 * i + 2] = static_cast<float>(position_mm.z());
    valid_[i] = 1;
  }
  void SetMissing(int marker, int frame);

  // Raw access for hot loops: 3 * NumFrames() floats, x y z per frame; NaN where missing.
  // Callers must consult MarkerValidity() before using a sample.
  const float* MarkerData(int marker) const { return &xyz_mm_[3 * Index(marker, 0)]; }
  // NumFrames() flags, 1 = valid.
  const std::uint8_t* MarkerValidity(int marker) const { return &valid_[Index(marker, 0)]; }

  int NumValid(int marker) const;
  // Number of valid samples over all markers and frames.
  std::int64_t NumValidSamples() const;

  // Keeps only the listed markers, in the listed order.
  Trajectories SelectMarkers(const std::vector<int>& markers) const;

  // Every valid sample p moved to rotation * p + shift_mm (gaps stay gaps): the same capture
  // seen in other coordinates.
  Trajectories RigidlyMoved(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& shift_mm) const;

 private:
  std::size_t Index(int marker, int frame) const {
    return static_cast<std::size_t>(marker) * static_cast<std::size_t>(num_frames_) +
           static_cast<std::size_t>(frame);
  }

  int num_markers_ = 0;
  int num_frames_ = 0;
  std::vector<float, internal::DefaultInitAllocator<float>> xyz_mm_;
  std::vector<std::uint8_t, internal::DefaultInitAllocator<std::uint8_t>> valid_;
};

}  // namespace fbm
