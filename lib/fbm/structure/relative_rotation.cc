#include "fbm/structure/relative_rotation.h"

#include <algorithm>
#include <cmath>

#include "fbm/core/internal/parallel.h"
#include "fbm/stats/quantile.h"
#include "fbm/stats/rigid_fit.h"
#include "fbm/stats/sphere_fit.h"

namespace fbm {
namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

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

double RmsRadius(const Eigen::Matrix3Xd& p) {
  const Eigen::Vector3d c = p.rowwise().mean();
  return std::sqrt((p.colwise() - c).squaredNorm() / static_cast<double>(p.cols()));
}

}  // namespace

namespace {

// ComputeRelativeRotation, with the poses of the cluster it fits (`a`, three or more markers)
// taken from `posed` when given and they start from the frame it starts from.
RelativeRotation RelativeRotationOf(const Trajectories& t, const ClusterPoses* posed, const std::vector<int>& a_in,
                                    const std::vector<int>& b_in, double sigma, int reference_frame, int max_frames) {
  RelativeRotation r;
  const bool swap = a_in.size() < 3;
  const std::vector<int>& a = swap ? b_in : a_in;
  const std::vector<int>& b = swap ? a_in : b_in;
  if (a.size() < 3 || b.size() < 2) return r;
  std::vector<int> both = a;
  both.insert(both.end(), b.begin(), b.end());
  const int ref = ReferenceFrame(t, both, reference_frame);
  if (ref < 0) return r;
  const Eigen::Matrix3Xd a_ref = Positions(t, a, ref), b_ref = Positions(t, b, ref);
  const double ra = RmsRadius(a_ref), rb = RmsRadius(b_ref);
  if (!(ra > 0 && rb > 0)) return r;
  std::vector<double> angles;
  const RigidFitter fit_b(b_ref);
  Eigen::Matrix3Xd pa, pb;
  // b in a's reference frame at frame f, given the transform there from world to it.
  auto add = [&](int f, const Eigen::Isometry3d& reference_from_world) {
    PositionsInto(t, b, f, &pb);
    const Eigen::Matrix3Xd q = reference_from_world * pb;
    double angle = 0;
    if (b.size() >= 3) {
      const RigidFit fb = fit_b.Fit(q);
      if (!fb.ok) return;
      angle = Eigen::AngleAxisd(fb.b_from_a.rotation()).angle();
    } else {
      const Eigen::Vector3d u = (b_ref.col(1) - b_ref.col(0)).normalized(), v = (q.col(1) - q.col(0)).normalized();
      angle = std::acos(std::clamp(u.dot(v), -1.0, 1.0));
    }
    angles.push_back(angle * kDeg);
  };
  if (posed != nullptr && posed->reference_frame == ref && posed->max_frames == max_frames) {
    // The poses' frames are the sampled frames where a is valid and its fit succeeded, in order,
    // each fitted from a's shape at ref as below: those where b is valid are the frames below.
    for (std::size_t i = 0; i < posed->frames.size(); ++i) {
      if (AllValid(t, b, posed->frames[i])) add(posed->frames[i], posed->reference_from_world[i]);
    }
  } else {
    const RigidFitter fit_a(a_ref);
    ForSampledValidFrames(t, both, max_frames, [&](int f) {
      PositionsInto(t, a, f, &pa);
      const RigidFit fa = fit_a.Fit(pa);
      if (fa.ok) add(f, fa.b_from_a.inverse());
    });
  }
  r.frames_used = static_cast<int>(angles.size());
  if (angles.size() < 20) return r;
  r.p99_deg = Percentile(angles, 99.0);
  r.noise_sd_deg = std::sqrt(2.0) * sigma * (1.0 / ra + 1.0 / rb) * kDeg;
  r.radius_a_mm = swap ? rb : ra;
  r.radius_b_mm = swap ? ra : rb;
  r.ok = true;
  return r;
}

}  // namespace

RelativeRotation ComputeRelativeRotation(const Trajectories& t, const std::vector<int>& a, const std::vector<int>& b, double sigma,
                                         int reference_frame, int max_frames) {
  return RelativeRotationOf(t, nullptr, a, b, sigma, reference_frame, max_frames);
}

RelativeRotation ComputeRelativeRotation(const Trajectories& t, const ClusterPoses& posed, const std::vector<int>& a,
                                         const std::vector<int>& b, double sigma, int reference_frame, int max_frames) {
  return RelativeRotationOf(t, &posed, a, b, sigma, reference_frame, max_frames);
}

namespace {

// `marker` mapped into the reference frame of `cluster` (three or more markers) in every usable
// frame (at most max_frames), and its position there at the reference frame; empty when the
// cluster is too small, no frame has all of them, or fewer than 20 frames are usable.
std::vector<Eigen::Vector3d> MarkerInClusterFrame(const Trajectories& t, const std::vector<int>& cluster, int marker,
                                                  int reference_frame, int max_frames, Eigen::Vector3d* at_reference) {
  std::vector<Eigen::Vector3d> mapped;
  if (cluster.size() < 3) return mapped;
  std::vector<int> all = cluster;
  all.push_back(marker);
  const int ref = ReferenceFrame(t, all, reference_frame);
  if (ref < 0) return mapped;
  const Eigen::Matrix3Xd c_ref = Positions(t, cluster, ref);
  *at_reference = t.Position(marker, ref);
  const RigidFitter fitter(c_ref);
  Eigen::Matrix3Xd p;
  ForSampledValidFrames(t, all, max_frames, [&](int f) {
    PositionsInto(t, cluster, f, &p);
    const RigidFit fit = fitter.Fit(p);
    if (fit.ok) mapped.push_back(fit.b_from_a.inverse() * Eigen::Vector3d(t.Position(marker, f)));
  });
  if (mapped.size() < 20) mapped.clear();
  return mapped;
}

// The 99th percentile of the distances of `mapped` from `reference`; NaN when empty.
double DisplacementFromReference(const std::vector<Eigen::Vector3d>& mapped, const Eigen::Vector3d& reference) {
  if (mapped.empty()) return NAN;
  std::vector<double> moved;
  moved.reserve(mapped.size());
  for (const Eigen::Vector3d& q : mapped) moved.push_back((q - reference).norm());
  return Percentile(moved, 99.0);
}

// The 99th percentile of the distances of `mapped` from their per-coordinate median; NaN when
// empty.
double SpreadAboutMedian(const std::vector<Eigen::Vector3d>& mapped) {
  if (mapped.empty()) return NAN;
  Eigen::Vector3d median;
  std::vector<double> values(mapped.size());
  for (int k = 0; k < 3; ++k) {
    for (std::size_t i = 0; i < mapped.size(); ++i) values[i] = mapped[i][k];
    median[k] = Percentile(values, 50.0);
  }
  for (std::size_t i = 0; i < mapped.size(); ++i) values[i] = (mapped[i] - median).norm();
  return Percentile(values, 99.0);
}

// The marker mapped into the cluster's reference frame at the poses' frames where it is valid,
// and its position at the reference frame: what MarkerInClusterFrame gives. That starts from the
// first frame (from reference_frame on) where the cluster and the marker are valid and maps the
// marker at the sampled frames where all are valid and the fit succeeds: the poses' frames where
// the marker is valid, in the same order, when the poses start from that same frame. False when
// they do not (the marker is not valid at the poses' reference frame, or the poses are of other
// settings): then nothing is mapped.
bool MarkerFromPoses(const Trajectories& t, const ClusterPoses& posed, const std::vector<int>& cluster, int marker,
                     int reference_frame, int max_frames, std::vector<Eigen::Vector3d>* mapped, Eigen::Vector3d* at_reference) {
  if (posed.reference_frame < 0 || posed.max_frames != max_frames || !t.IsValid(marker, posed.reference_frame) ||
      ReferenceFrame(t, cluster, reference_frame) != posed.reference_frame) {
    return false;
  }
  *at_reference = t.Position(marker, posed.reference_frame);
  for (std::size_t i = 0; i < posed.frames.size(); ++i) {
    const int f = posed.frames[i];
    if (t.IsValid(marker, f)) mapped->push_back(posed.reference_from_world[i] * Eigen::Vector3d(t.Position(marker, f)));
  }
  if (mapped->size() < 20) mapped->clear();
  return true;
}

}  // namespace

double ComputeRelativeDisplacement(const Trajectories& t, const std::vector<int>& cluster, int marker, int reference_frame,
                                   int max_frames) {
  Eigen::Vector3d m_ref;
  const std::vector<Eigen::Vector3d> mapped = MarkerInClusterFrame(t, cluster, marker, reference_frame, max_frames, &m_ref);
  return DisplacementFromReference(mapped, m_ref);
}

double ComputeRelativeSpread(const Trajectories& t, const std::vector<int>& cluster, int marker, int reference_frame,
                             int max_frames) {
  Eigen::Vector3d m_ref;
  return SpreadAboutMedian(MarkerInClusterFrame(t, cluster, marker, reference_frame, max_frames, &m_ref));
}

double ComputeRelativeSpread(const Trajectories& t, const ClusterPoses& posed, const std::vector<int>& cluster, int marker,
                             int reference_frame, int max_frames) {
  std::vector<Eigen::Vector3d> mapped;
  Eigen::Vector3d m_ref;
  if (!MarkerFromPoses(t, posed, cluster, marker, reference_frame, max_frames, &mapped, &m_ref)) {
    return ComputeRelativeSpread(t, cluster, marker, reference_frame, max_frames);
  }
  return SpreadAboutMedian(mapped);
}

double ComputeRelativeDisplacement(const Trajectories& t, const ClusterPoses& posed, const std::vector<int>& cluster,
                                   int marker, int reference_frame, int max_frames) {
  std::vector<Eigen::Vector3d> mapped;
  Eigen::Vector3d m_ref;
  if (!MarkerFromPoses(t, posed, cluster, marker, reference_frame, max_frames, &mapped, &m_ref)) {
    return ComputeRelativeDisplacement(t, cluster, marker, reference_frame, max_frames);
  }
  return DisplacementFromReference(mapped, m_ref);
}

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
