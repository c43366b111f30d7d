#include "fbm/joints/joint_centre.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include <random>

#include <ceres/covariance.h>
#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "fbm/core/error.h"
#include "fbm/joints/cost_functions/joint_gap_cost.h"
#include "fbm/joints/cost_functions/sphere_cost.h"
#include "fbm/stats/quantile.h"
#include "fbm/stats/rigid_fit.h"
#include "fbm/stats/sphere_fit.h"

namespace fbm {
namespace {

constexpr double kRadToDeg = 57.29577951308232;
const Eigen::Vector3d kNaN3 = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());

double AngleDeg(const Eigen::Matrix3d& r) {
  return Eigen::AngleAxisd(r).angle() * kRadToDeg;
}

// The directions of least and most signal over noise: the generalised eigenvectors of
// (signal, noise); returns sqrt of the smallest eigenvalue (the spread along that direction in
// units of its noise), sets *direction to it (normalised) and *largest to sqrt of the largest.
// Without a usable noise matrix: infinity for both, and *direction is left alone.
double LeastSignalToNoise(const Eigen::Matrix3d& signal, const Eigen::Matrix3d& noise, Eigen::Vector3d* direction,
                          double* largest) {
  if (!noise.allFinite() || Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(noise).eigenvalues()(0) <= 0.0) {
    *largest = std::numeric_limits<double>::infinity();
    return std::numeric_limits<double>::infinity();
  }
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix3d> g(signal, noise);
  *direction = g.eigenvectors().col(0).normalized();
  *largest = std::sqrt(std::max(0.0, g.eigenvalues()(2)));
  return std::sqrt(std::max(0.0, g.eigenvalues()(0)));
}

ceres::LossFunction* MakeLoss(double scale) { return scale > 0.0 ? new ceres::HuberLoss(scale) : nullptr; }

// Fills has_covariance and the two blocks; on failure adds a note to the message.
void ComputeCovariance(ceres::Problem* problem, double* block_a, double* block_b, double residual_variance,
                       Eigen::Matrix3d* cov_a, Eigen::Matrix3d* cov_b, JointCentre* result) {
  ceres::Covariance::Options copt;
  copt.algorithm_type = ceres::DENSE_SVD;
  copt.null_space_rank = -1;  // rank-deficient: report failure instead of a pseudo-inverse
  ceres::Covariance covariance(copt);
  std::vector<std::pair<const double*, const double*>> blocks = {{block_a, block_a}};
  if (block_b != nullptr) blocks.push_back({block_b, block_b});
  if (!covariance.Compute(blocks, problem)) {
    result->message += result->message.empty() ? "" : "; ";
    result->message += "covariance not computable (rank-deficient Jacobian)";
    return;
  }
  double c[9];
  covariance.GetCovarianceBlock(block_a, block_a, c);
  *cov_a = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(c) * residual_variance;
  if (block_b != nullptr) {
    covariance.GetCovarianceBlock(block_b, block_b, c);
    *cov_b = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(c) * residual_variance;
  }
  result->has_covariance = true;
}


// ---- Hinges ----------------------------------------------------------------------------------

// The blocks of a moving-block bootstrap over n time-ordered samples: n / 20 samples per block,
// at least 10 (at most n), block starts uniform; returns the resampled indices (n of them).
std::vector<std::size_t> BlockResample(std::size_t n, std::mt19937_64& rng) {
  const std::size_t block = std::min(n, std::max<std::size_t>(10, n / 20));
  std::uniform_int_distribution<std::size_t> start(0, n - block);
  std::vector<std::size_t> idx;
  idx.reserve(n + block);
  while (idx.size() < n) {
    const std::size_t s = start(rng);
    for (std::size_t i = 0; i < block && idx.size() < n; ++i) idx.push_back(s + i);
  }
  return idx;
}

double LineAngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(std::abs(a.normalized().dot(b.normalized())), 0.0, 1.0)) * kRadToDeg;
}

// A unit vector's sign fixed so that its largest component is positive (axes are lines).
Eigen::Vector3d CanonicalAxis(const Eigen::Vector3d& a) {
  Eigen::Index k = 0;
  a.cwiseAbs().maxCoeff(&k);
  return a(k) < 0.0 ? Eigen::Vector3d(-a) : a;
}

struct ScoreHinge {
  Eigen::Vector3d axis_child, axis_parent, c_child, c_parent;
};

// The hinge of the relative poses (R_t, p_t) (child in the parent frame) over the frames idx:
// the axis a of least eigenvalue of M = sum (R_t - R_mean)^T (R_t - R_mean), the least-squares
// centre in the two other directions, and along a the point nearest the midpoint of the child's
// centroid (its origin) and the parent's centroid in the child frame, mean_t -R_t^T p_t.
ScoreHinge FitScoreHinge(const std::vector<Eigen::Matrix3d>& rot, const std::vector<Eigen::Vector3d>& pos,
                         const std::vector<std::size_t>& idx) {
  const double n = static_cast<double>(idx.size());
  Eigen::Matrix3d r_mean = Eigen::Matrix3d::Zero();
  Eigen::Vector3d p_mean = Eigen::Vector3d::Zero(), parent_origin = Eigen::Vector3d::Zero();
  for (std::size_t i : idx) {
    r_mean += rot[i];
    p_mean += pos[i];
    parent_origin -= rot[i].transpose() * pos[i];
  }
  r_mean /= n;
  p_mean /= n;
  parent_origin /= n;
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (std::size_t i : idx) {
    const Eigen::Matrix3d dr = rot[i] - r_mean;
    m += dr.transpose() * dr;
    rhs -= dr.transpose() * (pos[i] - p_mean);
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m);
  ScoreHinge h;
  h.axis_child = CanonicalAxis(eig.eigenvectors().col(0).normalized());
  Eigen::Vector3d c0 = Eigen::Vector3d::Zero();
  for (int k = 1; k < 3; ++k) {
    if (eig.eigenvalues()(k) > 0.0) c0 += eig.eigenvectors().col(k) * (eig.eigenvectors().col(k).dot(rhs) / eig.eigenvalues()(k));
  }
  const Eigen::Vector3d midpoint = 0.5 * parent_origin;
  h.c_child = c0 + h.axis_child * h.axis_child.dot(midpoint - c0);
  h.c_parent = r_mean * h.c_child + p_mean;
  h.axis_parent = CanonicalAxis((NearestRotation(r_mean) * h.axis_child).normalized());
  return h;
}

// Sets the hinge of a SCoRE fit into *result (axis, centre, bootstrap interval and covariance).
void SetScoreHinge(const JointCentreOptions& options, const std::vector<Eigen::Matrix3d>& rot,
                   const std::vector<Eigen::Vector3d>& pos, JointCentre* result) {
  std::vector<std::size_t> all(rot.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  const ScoreHinge h = FitScoreHinge(rot, pos, all);
  result->axis_in_child = h.axis_child;
  result->axis_in_parent = h.axis_parent;
  result->centre_in_child = h.c_child;
  result->centre_in_parent = h.c_parent;
  if (options.hinge_bootstrap <= 0) return;
  std::mt19937_64 rng(options.bootstrap_seed);
  std::vector<double> angles;
  Eigen::Matrix<double, 6, 1> sum = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 6> sum_sq = Eigen::Matrix<double, 6, 6>::Zero();
  for (int b = 0; b < options.hinge_bootstrap; ++b) {
    const ScoreHinge r = FitScoreHinge(rot, pos, BlockResample(rot.size(), rng));
    angles.push_back(LineAngleDeg(r.axis_child, h.axis_child));
    Eigen::Matrix<double, 6, 1> x;
    x << r.c_parent - h.c_parent, r.c_child - h.c_child;
    sum += x;
    sum_sq += x * x.transpose();
  }
  const double nb = static_cast<double>(options.hinge_bootstrap);
  result->axis_ci_deg = Percentile(angles, 95.0);
  if (options.hinge_bootstrap >= 2) {
    const Eigen::Matrix<double, 6, 6> cov = (sum_sq - sum * sum.transpose() / nb) / (nb - 1.0);
    result->covariance_parent_mm2 = cov.topLeftCorner<3, 3>();
    result->covariance_child_mm2 = cov.bottomRightCorner<3, 3>();
    result->has_covariance = true;
  }
}

// A planar arc of the sphere fit as a hinge: circles about one axis along the arc's normal w
// (result->weak_direction, posed frame). Fits the circles' common centre in the plane (Kasa,
// then Ceres with the centre held in the plane) and accepts by the two tests of
// JointCentreOptions (min_hinge_explained, max_hinge_circle_ratio; point_noise_mm floors the
// radial noise). On success sets *centre (the axis point nearest the
// midpoint of the posed group's centroid, its origin, and the other group's mean point), the
// circle radii, rms_gap_mm, the axis, its bootstrap interval and the centre's covariance;
// otherwise says why in *why and leaves *result alone.
bool FitSphereHinge(const JointCentreOptions& options, const std::vector<std::vector<Eigen::Vector3d>>& points,
                    const Eigen::Matrix3d& noise, double point_noise_mm, bool child_is_posed, Eigen::Vector3d* centre,
                    JointCentre* result, std::string* why) {
  const Eigen::Vector3d w = result->weak_direction.normalized();
  const Eigen::Vector3d u = w.unitOrthogonal(), v = w.cross(u);
  const int k = static_cast<int>(points.size());
  std::size_t total = 0;
  double height = 0.0;
  Eigen::Vector3d mean_point = Eigen::Vector3d::Zero();
  for (const auto& pj : points) {
    for (const auto& p : pj) {
      height += w.dot(p);
      mean_point += p;
      ++total;
    }
  }
  height /= static_cast<double>(total);
  mean_point /= static_cast<double>(total);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(total), 2 + k);
  Eigen::VectorXd b(static_cast<Eigen::Index>(total));
  Eigen::Index row = 0;
  for (int j = 0; j < k; ++j) {
    for (const auto& p : points[static_cast<std::size_t>(j)]) {
      const double x = u.dot(p), y = v.dot(p);
      a(row, 0) = 2.0 * x;
      a(row, 1) = 2.0 * y;
      a(row, 2 + j) = 1.0;
      b(row) = x * x + y * y;
      ++row;
    }
  }
  const Eigen::VectorXd x0 = a.colPivHouseholderQr().solve(b);
  double c[3] = {x0(0), x0(1), 0.0};
  std::vector<double> radii(static_cast<std::size_t>(k), 0.0);
  ceres::Problem problem;
  for (int j = 0; j < k; ++j) {
    double& r = radii[static_cast<std::size_t>(j)];
    r = std::sqrt(std::max(0.0, x0(2 + j) + c[0] * c[0] + c[1] * c[1]));
    for (const auto& p : points[static_cast<std::size_t>(j)]) {
      problem.AddResidualBlock(internal::SphereCost::Create(Eigen::Vector3d(u.dot(p), v.dot(p), 0.0)),
                               MakeLoss(options.robust_loss_mm), c, &r);
    }
  }
  problem.SetManifold(c, new ceres::SubsetManifold(3, {2}));
  ceres::Solver::Summary summary;
  ceres::Solve(options.solver, &problem, &summary);
  if (!summary.IsSolutionUsable()) {
    *why = "; no circle fit (ceres: " + summary.message + ")";
    return false;
  }
  double sum_sq = 0.0;
  std::vector<double> abs_residual;
  abs_residual.reserve(total);
  for (int j = 0; j < k; ++j) {
    for (const auto& p : points[static_cast<std::size_t>(j)]) {
      const Eigen::Vector3d radial = ((u.dot(p) - c[0]) * u + (v.dot(p) - c[1]) * v).normalized();
      const double e = std::hypot(u.dot(p) - c[0], v.dot(p) - c[1]) - radii[static_cast<std::size_t>(j)];
      sum_sq += e * e;
      // In units of the noise along the point's radial direction (never below point_noise_mm).
      abs_residual.push_back(std::abs(e) / std::max(point_noise_mm, std::sqrt(std::max(0.0, radial.dot(noise * radial)))));
    }
  }
  const double rms = std::sqrt(sum_sq / static_cast<double>(total));
  const double p95 = Percentile(abs_residual, 95.0);
  // The share of the points' in-plane spread (about each marker's mean) that the circles explain.
  double in_plane_sq = 0.0;
  for (const auto& pj : points) {
    if (pj.empty()) continue;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& p : pj) mean += Eigen::Vector2d(u.dot(p), v.dot(p));
    mean /= static_cast<double>(pj.size());
    for (const auto& p : pj) in_plane_sq += (Eigen::Vector2d(u.dot(p), v.dot(p)) - mean).squaredNorm();
  }
  const double explained = in_plane_sq > 0.0 ? 1.0 - sum_sq / in_plane_sq : 0.0;
  if (!(explained >= options.min_hinge_explained)) {
    *why = "; not a hinge: circles about the normal explain " + std::to_string(explained) +
           " of the points' spread in its plane (RMS " + std::to_string(rms) + " mm; noise and a short cap look alike)";
    return false;
  }
  if (!(p95 <= options.max_hinge_circle_ratio)) {
    *why = "; not a hinge: 95 % of the points lie within " + std::to_string(p95) +
           " x their radial noise of circles about the normal (RMS " + std::to_string(rms) + " mm)";
    return false;
  }
  const Eigen::Vector3d in_plane = c[0] * u + c[1] * v + height * w;
  *centre = in_plane + w * w.dot(0.5 * mean_point - in_plane);
  result->radii_mm = radii;
  result->rms_gap_mm = rms;
  result->summary = summary;
  (child_is_posed ? result->axis_in_child : result->axis_in_parent) = CanonicalAxis(w);
  result->has_covariance = false;
  result->covariance_parent_mm2.setZero();
  result->covariance_child_mm2.setZero();
  if (options.compute_covariance) {
    const double dof = static_cast<double>(total) - 2.0 - k;
    Eigen::Matrix3d cov_plane;
    ComputeCovariance(&problem, c, nullptr, dof > 0.0 ? sum_sq / dof : 0.0, &cov_plane, nullptr, result);
    if (result->has_covariance) {
      Eigen::Matrix3d basis;
      basis << u, v, w;
      (child_is_posed ? result->covariance_child_mm2 : result->covariance_parent_mm2) = basis * cov_plane * basis.transpose();
    }
  }
  if (options.hinge_bootstrap > 0) {
    std::mt19937_64 rng(options.bootstrap_seed);
    std::vector<double> angles;
    for (int rep = 0; rep < options.hinge_bootstrap; ++rep) {
      Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
      for (const auto& pj : points) {
        if (pj.empty()) continue;
        const std::vector<std::size_t> idx = BlockResample(pj.size(), rng);
        Eigen::Vector3d mean = Eigen::Vector3d::Zero();
        for (std::size_t i : idx) mean += pj[i];
        mean /= static_cast<double>(idx.size());
        for (std::size_t i : idx) scatter += (pj[i] - mean) * (pj[i] - mean).transpose();
      }
      Eigen::Vector3d dir = w;
      double largest = 0.0;
      LeastSignalToNoise(scatter / static_cast<double>(total), noise, &dir, &largest);
      angles.push_back(LineAngleDeg(dir, w));
    }
    result->axis_ci_deg = Percentile(angles, 95.0);
  }
  return true;
}

}  // namespace

JointCentreOptions::JointCentreOptions() {
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = 50;
  solver.minimizer_progress_to_stdout = false;
  solver.logging_type = ceres::SILENT;
  solver.num_threads = 1;
}

bool JointCentreOptions::IsValid(std::string* error) const {
  std::string solver_error;
  if (!solver.IsValid(&solver_error)) {
    *error = "joint centre: " + solver_error;
    return false;
  }
  if (!(robust_loss_mm >= 0.0)) {
    *error = "joint centre: robust_loss_mm must be >= 0";
    return false;
  }
  if (min_frames < 2) {
    *error = "joint centre: min_frames must be >= 2";
    return false;
  }
  if (hinge_bootstrap < 0 || !(max_hinge_circle_ratio > 0.0) || !(min_hinge_explained >= 0.0 && min_hinge_explained <= 1.0)) {
    *error = "joint centre: hinge_bootstrap must be >= 0, max_hinge_circle_ratio > 0, min_hinge_explained in [0, 1]";
    return false;
  }
  if (!(min_rom_deg >= 0.0) || !(min_conditioning >= 0.0 && min_conditioning < 1.0) || !(min_weak_spread_ratio >= 0.0)) {
    *error = "joint centre: min_rom_deg and min_weak_spread_ratio must be >= 0, min_conditioning in [0, 1)";
    return false;
  }
  return true;
}

const char* JointMethodName(JointMethod method) {
  switch (method) {
    case JointMethod::kScore: return "score";
    case JointMethod::kSphereInParent: return "sphere_in_parent";
    case JointMethod::kSphereInChild: return "sphere_in_child";
  }
  return "?";
}

const char* JointStatusName(JointStatus status) {
  switch (status) {
    case JointStatus::kOk: return "ok";
    case JointStatus::kHinge: return "hinge";
    case JointStatus::kNoPose: return "no_pose";
    case JointStatus::kTooFewFrames: return "too_few_frames";
    case JointStatus::kNoMotion: return "no_motion";
    case JointStatus::kDegenerate: return "degenerate";
    case JointStatus::kSolverFailed: return "solver_failed";
  }
  return "?";
}

JointCentre FitJointCentreScore(const JointCentreOptions& options, const SegmentPoses& parent, const SegmentPoses& child) {
  std::string error;
  if (!options.IsValid(&error)) throw Error(error);
  FBM_CHECK(parent.valid.size() == child.valid.size());
  JointCentre result;
  result.method = JointMethod::kScore;
  const std::size_t num_frames = parent.valid.size();
  result.world_mm.assign(num_frames, kNaN3);
  result.world_valid.assign(num_frames, 0);
  if (!parent.IsUsable() || !child.IsUsable()) {
    result.status = JointStatus::kNoPose;
    result.message = !parent.IsUsable() ? "parent has no pose: " + parent.message : "child has no pose: " + child.message;
    return result;
  }
  std::vector<std::size_t> frames;
  for (std::size_t f = 0; f < num_frames; ++f) {
    if (parent.valid[f] && child.valid[f]) frames.push_back(f);
  }
  result.frames_used = static_cast<int>(frames.size());
  if (result.frames_used < options.min_frames) {
    result.status = JointStatus::kTooFewFrames;
    result.message = std::to_string(frames.size()) + " frames with both poses; need " + std::to_string(options.min_frames);
    return result;
  }

  // The child's pose in the parent frame, and the linear start.
  const double n = static_cast<double>(frames.size());
  std::vector<Eigen::Matrix3d> rot(frames.size());
  std::vector<Eigen::Vector3d> pos(frames.size());
  Eigen::Matrix3d r_mean = Eigen::Matrix3d::Zero();
  Eigen::Vector3d p_mean = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Eigen::Isometry3d parent_from_child =
        parent.world_from_segment[frames[i]].inverse() * child.world_from_segment[frames[i]];
    rot[i] = parent_from_child.linear();
    pos[i] = parent_from_child.translation();
    r_mean += rot[i];
    p_mean += pos[i];
  }
  r_mean /= n;
  p_mean /= n;
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  const Eigen::Matrix3d r_centre = NearestRotation(r_mean);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Eigen::Matrix3d dr = rot[i] - r_mean;
    m += dr.transpose() * dr;
    rhs -= dr.transpose() * (pos[i] - p_mean);
    result.rom_deg = std::max(result.rom_deg, AngleDeg(r_centre.transpose() * rot[i]));
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m);
  const Eigen::Vector3d lambda = eig.eigenvalues().cwiseMax(0.0);
  result.conditioning = lambda(2) > 0.0 ? lambda(0) / lambda(2) : 0.0;
  result.weak_direction = eig.eigenvectors().col(0);
  // Minimum-norm solution over the directions the motion constrains: on a hinge, the point of
  // the axis nearest the child's marker centroid (the child frame's origin).
  Eigen::Vector3d c_child = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    if (lambda(k) > 1e-12 * std::max(lambda(2), 1e-300)) {
      c_child += eig.eigenvectors().col(k) * (eig.eigenvectors().col(k).dot(rhs) / lambda(k));
    }
  }
  Eigen::Vector3d c_parent = r_mean * c_child + p_mean;

  // Rotation noise d (covariance C, child frame) adds E[[d]x^T [d]x] = tr(C) I - C to M / N:
  // the direction of least signal over noise is the generalised eigenvector of (M / N, noise).
  const Eigen::Matrix3d c = child.rotation_covariance_rad2 + r_centre.transpose() * parent.rotation_covariance_rad2 * r_centre;
  double strongest = 0.0;
  result.weak_spread_ratio =
      LeastSignalToNoise(m / n, c.trace() * Eigen::Matrix3d::Identity() - c, &result.weak_direction, &strongest);
  if (result.rom_deg < options.min_rom_deg || strongest < options.min_weak_spread_ratio) {
    result.status = JointStatus::kNoMotion;
    result.message = strongest < options.min_weak_spread_ratio
                         ? "the relative rotation is within the poses' noise (" + std::to_string(strongest) + " x)"
                         : "the segments turned " + std::to_string(result.rom_deg) + " deg relative to each other; need " +
                               std::to_string(options.min_rom_deg);
  } else {
    if (result.conditioning < options.min_conditioning || result.weak_spread_ratio < options.min_weak_spread_ratio) {
      result.status = JointStatus::kDegenerate;
      result.message = "hinge-like motion: weak_direction (child frame) is not constrained (conditioning " +
                       std::to_string(result.conditioning) + ", spread " + std::to_string(result.weak_spread_ratio) +
                       " x its noise)";
      if (options.fit_hinges) {
        // The free direction of a rotation is its axis: the least-squares solution is a line.
        result.status = JointStatus::kHinge;
        result.message = "hinge: the motion turns about one axis (spread along it " +
                         std::to_string(result.weak_spread_ratio) + " x its noise); the centre is its point nearest both centroids";
        SetScoreHinge(options, rot, pos, &result);
        c_parent = result.centre_in_parent;
        c_child = result.centre_in_child;
      }
    }
  }

  if (result.status == JointStatus::kOk) {
    ceres::Problem problem;
    for (std::size_t f : frames) {
      problem.AddResidualBlock(internal::JointGapCost::Create(parent.world_from_segment[f], child.world_from_segment[f]),
                               MakeLoss(options.robust_loss_mm), c_parent.data(), c_child.data());
    }
    ceres::Solve(options.solver, &problem, &result.summary);
    if (!result.summary.IsSolutionUsable()) {
      result.status = JointStatus::kSolverFailed;
      result.message = "ceres: " + result.summary.message;
    } else if (options.compute_covariance) {
      const double dof = 3.0 * n - 6.0;
      const double variance = dof > 0.0 ? 2.0 * result.summary.final_cost / dof : 0.0;
      ComputeCovariance(&problem, c_parent.data(), c_child.data(), variance, &result.covariance_parent_mm2,
                        &result.covariance_child_mm2, &result);
    }
  }

  result.centre_in_parent = c_parent;
  result.centre_in_child = c_child;
  double sum_sq = 0.0;
  for (std::size_t f = 0; f < num_frames; ++f) {
    const bool p = parent.valid[f] != 0, c = child.valid[f] != 0;
    if (!p && !c) continue;
    const Eigen::Vector3d wp = parent.world_from_segment[f] * c_parent;
    const Eigen::Vector3d wc = child.world_from_segment[f] * c_child;
    result.world_mm[f] = p && c ? 0.5 * (wp + wc) : (p ? wp : wc);
    result.world_valid[f] = 1;
    if (p && c) sum_sq += (wp - wc).squaredNorm();
  }
  result.rms_gap_mm = std::sqrt(sum_sq / n);
  return result;
}

JointCentre FitJointCentreSphere(const JointCentreOptions& options, const SegmentPoses& posed,
                                 const Trajectories& trajectories, const std::vector<int>& markers,
                                 bool child_is_posed) {
  std::string error;
  if (!options.IsValid(&error)) throw Error(error);
  FBM_CHECK(static_cast<int>(posed.valid.size()) == trajectories.NumFrames());
  JointCentre result;
  result.method = child_is_posed ? JointMethod::kSphereInChild : JointMethod::kSphereInParent;
  const std::size_t num_frames = posed.valid.size();
  result.world_mm.assign(num_frames, kNaN3);
  result.world_valid.assign(num_frames, 0);
  if (!posed.IsUsable()) {
    result.status = JointStatus::kNoPose;
    result.message = "neither group has a pose: " + posed.message;
    return result;
  }
  if (markers.empty()) {
    result.status = JointStatus::kNoPose;
    result.message = "the other group has no markers";
    return result;
  }
  // Each marker's positions in the posed frame.
  const int k = static_cast<int>(markers.size());
  std::vector<std::vector<Eigen::Vector3d>> points(markers.size());
  std::vector<char> frame_used(num_frames, 0);
  for (std::size_t f = 0; f < num_frames; ++f) {
    if (!posed.valid[f]) continue;
    const Eigen::Isometry3d segment_from_world = posed.world_from_segment[f].inverse();
    for (int j = 0; j < k; ++j) {
      if (!trajectories.IsValid(markers[static_cast<std::size_t>(j)], static_cast<int>(f))) continue;
      points[static_cast<std::size_t>(j)].push_back(segment_from_world *
                                                    trajectories.Position(markers[static_cast<std::size_t>(j)], static_cast<int>(f)));
      frame_used[f] = 1;
    }
  }
  result.frames_used = static_cast<int>(std::count(frame_used.begin(), frame_used.end(), char{1}));
  std::size_t total = 0;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& pj : points) {
    total += pj.size();
    if (pj.empty()) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : pj) mean += p;
    mean /= static_cast<double>(pj.size());
    for (const auto& p : pj) scatter += (p - mean) * (p - mean).transpose();
  }
  if (result.frames_used < options.min_frames) {
    result.status = JointStatus::kTooFewFrames;
    result.message = std::to_string(result.frames_used) + " frames with a pose and a marker; need " +
                     std::to_string(options.min_frames);
    return result;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  const Eigen::Vector3d lambda = eig.eigenvalues().cwiseMax(0.0);
  result.conditioning = lambda(2) > 0.0 ? lambda(0) / lambda(2) : 0.0;
  result.weak_direction = eig.eigenvectors().col(0);

  // Algebraic start (Kasa, stats/sphere_fit.h).
  const ConcentricSpheres start = FitConcentricSpheresAlgebraic(points);
  Eigen::Vector3d centre = start.centre;
  result.radii_mm = start.radii_mm;
  auto rom = [&](const Eigen::Vector3d& c) {
    double deg = 0.0;
    for (const auto& pj : points) {
      if (pj.empty()) continue;
      Eigen::Vector3d mean_dir = Eigen::Vector3d::Zero();
      for (const auto& p : pj) mean_dir += (p - c).normalized();
      mean_dir.normalize();
      for (const auto& p : pj) {
        deg = std::max(deg, std::acos(std::clamp((p - c).normalized().dot(mean_dir), -1.0, 1.0)) * kRadToDeg);
      }
    }
    return deg;
  };
  result.rom_deg = rom(centre);
  auto rms_residual = [&](const Eigen::Vector3d& c) {
    double sum_sq = 0.0;
    for (int j = 0; j < k; ++j) {
      for (const auto& p : points[static_cast<std::size_t>(j)]) {
        const double r = (p - c).norm() - result.radii_mm[static_cast<std::size_t>(j)];
        sum_sq += r * r;
      }
    }
    return std::sqrt(sum_sq / static_cast<double>(total));
  };
  if (result.rom_deg < options.min_rom_deg) {
    result.status = JointStatus::kNoMotion;
    result.message = "the markers swept " + std::to_string(result.rom_deg) + " deg about the centre; need " +
                     std::to_string(options.min_rom_deg);
  }
  if (result.IsUsable()) {
    ceres::Problem problem;
    for (int j = 0; j < k; ++j) {
      for (const auto& p : points[static_cast<std::size_t>(j)]) {
        problem.AddResidualBlock(internal::SphereCost::Create(p), MakeLoss(options.robust_loss_mm), centre.data(),
                                 &result.radii_mm[static_cast<std::size_t>(j)]);
      }
    }
    ceres::Solve(options.solver, &problem, &result.summary);
    if (!result.summary.IsSolutionUsable()) {
      result.status = JointStatus::kSolverFailed;
      result.message = "ceres: " + result.summary.message;
    } else if (options.compute_covariance) {
      const double dof = static_cast<double>(total) - 3.0 - k;
      const double variance = dof > 0.0 ? 2.0 * result.summary.final_cost / dof : 0.0;
      Eigen::Matrix3d cov;
      ComputeCovariance(&problem, centre.data(), nullptr, variance, &cov, nullptr, &result);
      (child_is_posed ? result.covariance_child_mm2 : result.covariance_parent_mm2) = cov;
    }
    result.rom_deg = rom(centre);
  }
  (child_is_posed ? result.centre_in_child : result.centre_in_parent) = centre;
  result.rms_gap_mm = rms_residual(centre);
  // The residual is floored at 0.1 mm, below the resolution of any marker system, so that a
  // noise-free arc is caught too.
  // The noise along the weak direction w: the other group's marker noise and the posed group's
  // translation noise, plus its rotation noise acting at each point's lever arm (|w x p|). Without
  // a noise estimate (poses not from markers), the fit's residual stands in for it.
  // The noise covariance of a point: marker noise, the posed group's translation noise, and its
  // rotation noise d acting at the lever p (d x p = -[p]x d). Without an estimate (poses not from
  // markers) the fit's residual stands in, isotropic. Floored at 0.1 mm.
  Eigen::Matrix3d noise = Eigen::Matrix3d::Identity() * std::pow(std::max(result.rms_gap_mm, 0.1), 2);
  if (std::isfinite(posed.marker_noise_mm) && posed.rotation_covariance_rad2.allFinite()) {
    const double sigma2 = std::max(posed.marker_noise_mm * posed.marker_noise_mm, 0.01);
    noise = sigma2 * (1.0 + 1.0 / static_cast<double>(posed.markers.size())) * Eigen::Matrix3d::Identity();
    for (const auto& pj : points) {
      for (const auto& p : pj) {
        Eigen::Matrix3d px;
        px << 0, -p.z(), p.y(), p.z(), 0, -p.x(), -p.y(), p.x(), 0;
        noise += px * posed.rotation_covariance_rad2 * px.transpose() / static_cast<double>(total);
      }
    }
  }
  double strongest = 0.0;
  result.weak_spread_ratio = LeastSignalToNoise(scatter / static_cast<double>(total), noise, &result.weak_direction, &strongest);
  const double weak_spread_mm = std::sqrt(std::max(0.0, result.weak_direction.dot(scatter * result.weak_direction)) /
                                          static_cast<double>(total));
  const double noise_mm = std::sqrt(result.weak_direction.dot(noise * result.weak_direction));
  if (result.IsUsable() && !(strongest >= options.min_weak_spread_ratio)) {
    result.status = JointStatus::kNoMotion;
    result.message = "the markers move within their noise (" + std::to_string(strongest) + " x) in the posed frame";
  } else if (result.IsUsable() && !(result.weak_spread_ratio >= options.min_weak_spread_ratio)) {
    result.status = JointStatus::kDegenerate;
    result.message = "the points spread " + std::to_string(weak_spread_mm) + " mm along weak_direction, " +
                     std::to_string(result.weak_spread_ratio) + " x their noise " + std::to_string(noise_mm) +
                     " mm (a planar arc or a short cap)";
    if (options.fit_hinges) {
      std::string why;
      const double point_noise_mm = std::max(weak_spread_mm, 0.1);
      if (FitSphereHinge(options, points, noise, point_noise_mm, child_is_posed, &centre, &result, &why)) {
        result.status = JointStatus::kHinge;
        result.message = "hinge: the markers turn on circles about one axis (" + std::to_string(result.rms_gap_mm) +
                         " mm RMS from them); the centre is its point nearest both centroids";
        (child_is_posed ? result.centre_in_child : result.centre_in_parent) = centre;
      } else {
        result.message += why;
      }
    }
  }
  for (std::size_t f = 0; f < num_frames; ++f) {
    if (!posed.valid[f]) continue;
    result.world_mm[f] = posed.world_from_segment[f] * centre;
    result.world_valid[f] = 1;
  }
  return result;
}

JointCentre FitJointCentre(const JointCentreOptions& options, const SegmentPoses& parent, const SegmentPoses& child,
                           const Trajectories& trajectories) {
  if (parent.IsUsable() && child.IsUsable()) return FitJointCentreScore(options, parent, child);
  if (parent.IsUsable()) return FitJointCentreSphere(options, parent, trajectories, child.markers, false);
  if (child.IsUsable()) return FitJointCentreSphere(options, child, trajectories, parent.markers, true);
  JointCentre result;
  result.status = JointStatus::kNoPose;
  result.message = "neither group has a pose (parent: " + parent.message + "; child: " + child.message + ")";
  result.world_mm.assign(parent.valid.size(), kNaN3);
  result.world_valid.assign(parent.valid.size(), 0);
  return result;
}

}  // namespace fbm
