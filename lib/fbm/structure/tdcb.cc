#include "fbm/structure/tdcb.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Eigenvalues>

#include "fbm/core/error.h"
#include "fbm/core/internal/parallel.h"

namespace fbm {
namespace {

Eigen::Vector3d UpVector(Axis a) {
  switch (a) {
    case Axis::kX: return Eigen::Vector3d::UnitX();
    case Axis::kY: return Eigen::Vector3d::UnitY();
    case Axis::kZ: return Eigen::Vector3d::UnitZ();
  }
  return Eigen::Vector3d::UnitZ();
}

// |p(f) - p(f - 1)| for a marker's samples at frame f (`xyz`: its x y z, the frame before's
// just before), both valid: Position's doubles without its checks.
double GradientNorm(const float* xyz) {
  return (Eigen::Vector3d(xyz[0], xyz[1], xyz[2]) - Eigen::Vector3d(xyz[-3], xyz[-2], xyz[-1])).norm();
}

}  // namespace

std::string_view AxisName(Axis a) {
  switch (a) {
    case Axis::kX: return "x";
    case Axis::kY: return "y";
    case Axis::kZ: return "z";
  }
  return "?";
}

Eigen::Vector3d AxisVector(Axis a) { return UpVector(a); }

std::optional<Axis> ParseAxis(std::string_view name) {
  if (name == "x" || name == "X") return Axis::kX;
  if (name == "y" || name == "Y") return Axis::kY;
  if (name == "z" || name == "Z") return Axis::kZ;
  return std::nullopt;
}

bool TdcbOptions::IsValid(std::string* error) const {
  if (num_buckets < 1) {
    *error = "TDCB needs at least one bucket";
    return false;
  }
  if (num_threads < 0) {
    *error = "TDCB num_threads must be >= 0";
    return false;
  }
  return true;
}

TdcbResult ComputeTdcbOrder(const TdcbOptions& options, const Trajectories& t) {
  std::string error;
  if (!options.IsValid(&error)) throw Error(error);
  const int M = t.NumMarkers(), N = t.NumFrames();
  FBM_CHECK(M >= 1);
  for (int m = 0; m < M; ++m) FBM_CHECK(t.NumValid(m) > 0);
  FBM_CHECK(options.root_marker < M);
  TdcbResult r;

  // 1. The most static frame. Each frame's sums over the markers in marker order, taken marker
  // by marker (the trajectories are stored so: one pass down each), on all threads by frames.
  std::vector<double> sum(N, 0.0);
  std::vector<int> valid(N, 0), with_gradient(N, 0);
  internal::ParallelFor(static_cast<std::size_t>(N), [&](std::size_t begin, std::size_t end) {
    for (int m = 0; m < M; ++m) {
      const float* xyz = t.MarkerData(m);
      const std::uint8_t* ok = t.MarkerValidity(m);
      for (std::size_t f = begin; f < end; ++f) {
        if (!ok[f]) continue;
        ++valid[f];
        if (f > 0 && ok[f - 1]) {
          ++with_gradient[f];
          sum[f] += GradientNorm(xyz + 3 * f);
        }
      }
    }
  }, 1024, static_cast<unsigned>(options.num_threads));
  int best = -1;
  double best_score = INFINITY;
  for (int f = 1; f < N; ++f) {
    if (with_gradient[f] == M && sum[f] < best_score) {  // every marker there and in the frame before
      best_score = sum[f];
      best = f;
    }
  }
  std::vector<Eigen::Vector3d> pose(M);
  if (best >= 0) {
    for (int m = 0; m < M; ++m) pose[m] = t.Position(m, best);
  } else {
    r.static_frame_complete = false;
    int most = -1;
    double best_mean = INFINITY;
    for (int f = 0; f < N; ++f) {
      const double mean = with_gradient[f] > 0 ? sum[f] / with_gradient[f] : INFINITY;
      if (valid[f] > most || (valid[f] == most && mean < best_mean)) {
        most = valid[f];
        best_mean = mean;
        best = f;
      }
    }
    int filled = 0;
    for (int m = 0; m < M; ++m) {
      if (t.IsValid(m, best)) {
        pose[m] = t.Position(m, best);
        continue;
      }
      ++filled;
      for (int d = 1;; ++d) {
        if (best - d >= 0 && t.IsValid(m, best - d)) {
          pose[m] = t.Position(m, best - d);
          break;
        }
        if (best + d < N && t.IsValid(m, best + d)) {
          pose[m] = t.Position(m, best + d);
          break;
        }
      }
    }
    r.note = "no frame has every marker; frame " + std::to_string(best) + " has the most, and " +
             std::to_string(filled) + " markers took their nearest valid position";
  }
  r.static_frame = best;

  // 2. PCA.
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : pose) c += p;
  c /= M;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pose) cov += (p - c) * (p - c).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Vector3d e1 = eig.eigenvectors().col(2);  // largest eigenvalue last
  const Eigen::Vector3d up = options.up_direction ? options.up_direction->normalized() : UpVector(options.up);
  r.up_used = up;
  constexpr double kSin10Deg = 0.17364817766693033;
  if (std::abs(e1.dot(up)) >= kSin10Deg) {
    if (e1.dot(up) < 0) e1 = -e1;
  } else {
    int top = 0;
    for (int m = 1; m < M; ++m) {
      if (pose[m].dot(up) > pose[top].dot(up)) top = m;
    }
    if (e1.dot(pose[top] - c) < 0) e1 = -e1;
  }
  r.principal_axis = e1;

  // 3. P0.
  int p0 = 0;
  for (int m = 1; m < M; ++m) {
    if (e1.dot(pose[m]) > e1.dot(pose[p0])) p0 = m;
  }
  if (options.root_marker >= 0) p0 = options.root_marker;
  r.peak_marker = p0;

  // 4. Eq. (4).
  r.d_td.resize(M);
  r.d_cb.resize(M);
  for (int m = 0; m < M; ++m) {
    r.d_td[m] = std::abs(e1.dot(pose[p0] - pose[m]));
    const Eigen::Vector3d q = pose[m] - c;
    r.d_cb[m] = (q - q.dot(e1) * e1).norm();
  }

  // 5. Buckets and order.
  const auto [lo_it, hi_it] = std::minmax_element(r.d_td.begin(), r.d_td.end());
  const double lo = *lo_it, width = (*hi_it - lo) / options.num_buckets;
  r.bucket.resize(M);
  for (int m = 0; m < M; ++m) {
    r.bucket[m] = width > 0 ? std::min(options.num_buckets - 1, static_cast<int>(std::floor((r.d_td[m] - lo) / width)))
                            : 0;
  }
  r.order.resize(M);
  std::iota(r.order.begin(), r.order.end(), 0);
  std::sort(r.order.begin(), r.order.end(), [&](int a, int b) {
    if (r.bucket[a] != r.bucket[b]) return r.bucket[a] < r.bucket[b];
    if (r.d_cb[a] != r.d_cb[b]) return r.d_cb[a] < r.d_cb[b];
    return a < b;
  });
  return r;
}

}  // namespace fbm
