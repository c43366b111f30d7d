#include "fbm/core/trajectories.h"

#include <cmath>
#include <limits>
#include <numeric>

#include "fbm/core/error.h"

namespace fbm {

Trajectories::Trajectories(int num_markers, int num_frames)
    : num_markers_(num_markers), num_frames_(num_frames) {
  FBM_CHECK(num_markers >= 0 && num_frames >= 0);
  const std::size_t n = static_cast<std::size_t>(num_markers) * static_cast<std::size_t>(num_frames);
  xyz_mm_.resize(3 * n);
  valid_.resize(n);
  internal::ParallelFor(n, [&](std::size_t b, std::size_t e) {
    std::fill(xyz_mm_.begin() + static_cast<long>(3 * b), xyz_mm_.begin() + static_cast<long>(3 * e),
              std::numeric_limits<float>::quiet_NaN());
    std::fill(valid_.begin() + static_cast<long>(b), valid_.begin() + static_cast<long>(e), 0);
  }, std::size_t{1} << 20);
}

Eigen::Vector3d Trajectories::Position(int marker, int frame) const {
  FBM_CHECK(marker >= 0 && marker < num_markers_ && frame >= 0 && frame < num_frames_);
  FBM_CHECK(IsValid(marker, frame));
  const float* p = &xyz_mm_[3 * Index(marker, frame)];
  return {p[0], p[1], p[2]};
}

void Trajectories::SetMissing(int marker, int frame) {
  FBM_CHECK(marker >= 0 && marker < num_markers_ && frame >= 0 && frame < num_frames_);
  const std::size_t i = Index(marker, frame);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  xyz_mm_[3 * i + 0] = nan;
  xyz_mm_[3 * i + 1] = nan;
  xyz_mm_[3 * i + 2] = nan;
  valid_[i] = 0;
}

int Trajectories::NumValid(int marker) const {
  const std::uint8_t* v = MarkerValidity(marker);
  return std::accumulate(v, v + num_frames_, 0);
}

std::int64_t Trajectories::NumValidSamples() const {
  return std::accumulate(valid_.begin(), valid_.end(), std::int64_t{0});
}

Trajectories Trajectories::SelectMarkers(const std::vector<int>& markers) const {
  Trajectories out(static_cast<int>(markers.size()), num_frames_);
  for (std::size_t k = 0; k < markers.size(); ++k) {
    const int m = markers[k];
    FBM_CHECK(m >= 0 && m < num_markers_);
    std::copy_n(&xyz_mm_[3 * Index(m, 0)], 3 * static_cast<std::size_t>(num_frames_),
                &out.xyz_mm_[3 * out.Index(static_cast<int>(k), 0)]);
    std::copy_n(&valid_[Index(m, 0)], num_frames_, &out.valid_[out.Index(static_cast<int>(k), 0)]);
  }
  return out;
}

Trajectories Trajectories::RigidlyMoved(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& shift_mm) const {
  Trajectories out(num_markers_, num_frames_);
  for (int m = 0; m < num_markers_; ++m) {
    for (int f = 0; f < num_frames_; ++f) {
      if (IsValid(m, f)) out.SetPosition(m, f, rotation * Position(m, f) + shift_mm);
    }
  }
  return out;
}

}  // namespace fbm
