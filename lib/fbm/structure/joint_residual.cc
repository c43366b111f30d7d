#include "fbm/structure/joint_residual.h"

#include <algorithm>
#include <cmath>

#include "fbm/core/internal/parallel.h"
#include "fbm/stats/rigid_fit.h"
#include "fbm/stats/sphere_fit.h"

namespace fbm {
namespace {

// The markers' positions at frame f as the columns of *p (resized only when it must be, so
// that a loop over frames reuses one matrix).
void PositionsInto(const Trajectories& t, const std::vector<int>& markers, int f, Eigen::Matrix3Xd* p) {
  p->resize(3, static_cast<Eigen::Index>(markers.size()));
  for (std::size_t k = 0; k < markers.size(); ++k) {
    const float* xyz = t.MarkerData(markers[k]) + 3 * static_cast<std::size_t>(f);
    p->col(static_cast<Eigen::Index>(k)) << xyz[0], xyz[1], xyz[2];
  }
}

Eigen::Matrix3Xd Positions(const Trajectories& t, const std::vector<int>& markers, int f) {
  Eigen::Matrix3Xd p;
  PositionsInto(t, markers, f, &p);
  return p;
}

bool AllValid(const Trajectories& t, const std::vector<int>& markers, int f) {
  for (int m : markers) {
    if (!t.IsValid(m, f)) return false;
  }
  return true;
}

// The first frame from `reference_frame` on (wrapping around) with every marker valid; -1: none.
int ReferenceFrame(const Trajectories& t, const std::vector<int>& markers, int reference_frame) {
  const int N = t.NumFrames();
  for (int k = 0; k < N; ++k) {
    const int f = (std::max(0, reference_frame) + k) % N;
    if (AllValid(t, markers, f)) return f;
  }
  return -1;
}

// Calls fn(f) for about max_frames evenly spaced frames where every marker is valid.
template <typename Fn>
void ForSampledValidFrames(const Trajectories& t, const std::vector<int>& markers, int max_frames, Fn fn) {
  const int N = t.NumFrames();
  const int step = std::max(1, N / std::max(1, max_frames));
  for (int f = 0; f < N; f += step) {
    if (AllValid(t, markers, f)) fn(f);
  }
}

}  // namespace

ClusterPoses ComputeClusterPoses(const Trajectories& t, const std::vector<int>& cluster, int reference_frame,
                                 int max_frames, int num_threads) {
  ClusterPoses poses;
  if (cluster.size() < 3) return poses;
  const int ref = ReferenceFrame(t, cluster, reference_frame);
  if (ref < 0) return poses;
  poses.reference_frame = ref;
  poses.max_frames = max_frames;
  const RigidFitter fitter(Positions(t, cluster, ref));
  std::vector<int> frames;
  ForSampledValidFrames(t, cluster, max_frames, [&](int f) { frames.push_back(f); });
  // Each frame's fit on its own (on all threads when asked), kept in the frames' order.
  std::vector<RigidFit> fits(frames.size());
  internal::ParallelFor(frames.size(), [&](std::size_t begin, std::size_t end) {
    Eigen::Matrix3Xd p;
    for (std::size_t i = begin; i < end; ++i) {
      PositionsInto(t, cluster, frames[i], &p);
      fits[i] = fitter.Fit(p);
    }
  }, 128, static_cast<unsigned>(std::max(0, num_threads)));
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (!fits[i].ok) continue;
    poses.frames.push_back(frames[i]);
    poses.reference_from_world.push_back(fits[i].b_from_a.inverse());
  }
  return poses;
}

double ComputeJointResidual(const Trajectories& t, const ClusterPoses& posed, const std::vector<int>& other) {
  if (other.empty()) return NAN;
  // The posed frames where every marker of `other` is valid, then each marker's points at them,
  // marker by marker: one pass down each marker's samples (frame by frame across the markers,
  // every sample was a cache miss of its own on long captures).
  const std::size_t n = posed.frames.size();
  std::vector<char> used(n, 1);
  for (int m : other) {
    const std::uint8_t* valid = t.MarkerValidity(m);
    for (std::size_t i = 0; i < n; ++i) used[i] &= valid[posed.frames[i]];
  }
  const auto frames = static_cast<std::size_t>(std::count(used.begin(), used.end(), 1));
  if (frames < 20) return NAN;
  std::vector<std::vector<Eigen::Vector3d>> points(other.size());
  for (std::size_t j = 0; j < other.size(); ++j) {
    const float* xyz = t.MarkerData(other[j]);
    points[j].reserve(frames);
    for (std::size_t i = 0; i < n; ++i) {
      if (!used[i]) continue;
      const float* p = xyz + 3 * static_cast<std::size_t>(posed.frames[i]);
      points[j].push_back(posed.reference_from_world[i] * Eigen::Vector3d(p[0], p[1], p[2]));
    }
  }
  const ConcentricSpheres spheres = FitConcentricSpheres(points);
  return spheres.ok ? spheres.rms_mm : NAN;
}

double ComputeJointResidual(const Trajectories& t, const std::vector<int>& a, const std::vector<int>& b, int reference_frame,
                            int max_frames) {
  const bool a_posed = a.size() >= 3;
  return ComputeJointResidual(t, ComputeClusterPoses(t, a_posed ? a : b, reference_frame, max_frames), a_posed ? b : a);
}

}  // namespace fbm
