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

RigidFit FitRigidTransform(const Eigen::Ref<const Eigen::Matrix3Xd>& a, const Eigen::Ref<const Eigen::Matrix3Xd>& b,
                           double min_spread_mm) {
  FBM_CHECK(a.cols() == b.cols());
  RigidFit fit;
  const Eigen::Index n = a.cols();
  if (n < 3) return fit;
  const Eigen::Vector3d ca = a.rowwise().mean();
  const Eigen::Vector3d cb = b.rowwise().mean();
  const Eigen::Matrix3Xd a0 = a.colwise() - ca;
  const Eigen::Matrix3Xd b0 = b.colwise() - cb;
  // Spread of a: the singular values of a0 are sqrt of the eigenvalues of a0 a0^T.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> spread(a0 * a0.transpose(), Eigen::EigenvaluesOnly);
  fit.spread_mm = std::sqrt(std::max(0.0, spread.eigenvalues()(1)) / static_cast<double>(n));
  if (!(fit.spread_mm >= min_spread_mm)) return fit;

  const Eigen::Matrix3d r = NearestRotation(b0 * a0.transpose());
  fit.b_from_a.linear() = r;
  fit.b_from_a.translation() = cb - r * ca;
  fit.rms_mm = std::sqrt(((r * a0) - b0).colwise().squaredNorm().mean());
  fit.ok = true;
  return fit;
}

}  // namespace fbm
