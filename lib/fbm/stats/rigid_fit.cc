#include "fbm/stats/rigid_fit.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "fbm/core/error.h"

namespace fbm {

Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& m) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) d(2, 2) = -1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

RigidFitter::RigidFitter(const Eigen::Ref<const Eigen::Matrix3Xd>& a, double min_spread_mm) {
  const Eigen::Index n = a.cols();
  if (n < 3) return;
  ca_ = a.rowwise().mean();
  a0_ = a.colwise() - ca_;
  // Spread of a: the singular values of a0 are sqrt of the eigenvalues of a0 a0^T.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> spread(a0_ * a0_.transpose(), Eigen::EigenvaluesOnly);
  spread_mm_ = std::sqrt(std::max(0.0, spread.eigenvalues()(1)) / static_cast<double>(n));
  usable_ = spread_mm_ >= min_spread_mm;
}

RigidFit RigidFitter::Fit(const Eigen::Ref<const Eigen::Matrix3Xd>& b) const {
  FBM_CHECK(a0_.cols() == b.cols() || a0_.cols() == 0);
  RigidFit fit;
  if (b.cols() < 3) return fit;
  fit.spread_mm = spread_mm_;
  if (!usable_) return fit;
  const Eigen::Vector3d cb = b.rowwise().mean();
  const Eigen::Matrix3Xd b0 = b.colwise() - cb;
  const Eigen::Matrix3d r = NearestRotation(b0 * a0_.transpose());
  fit.b_from_a.linear() = r;
  fit.b_from_a.translation() = cb - r * ca_;
  fit.rms_mm = std::sqrt(((r * a0_) - b0).colwise().squaredNorm().mean());
  fit.ok = true;
  return fit;
}

RigidFit FitRigidTransform(const Eigen::Ref<const Eigen::Matrix3Xd>& a, const Eigen::Ref<const Eigen::Matrix3Xd>& b,
                           double min_spread_mm) {
  FBM_CHECK(a.cols() == b.cols());
  return RigidFitter(a, min_spread_mm).Fit(b);
}

}  // namespace fbm
