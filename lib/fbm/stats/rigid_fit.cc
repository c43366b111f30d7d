#include "fbm/stats/rigid_fit.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "fbm/core/error.h"

namespace fbm {

Eigen::Matrix3d NearestRotationBySvd(const Eigen::Matrix3d& m) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) d(2, 2) = -1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

namespace {

// The cofactor matrix, det(x) x^-T: its columns are the cross products of x's columns.
Eigen::Matrix3d Cofactor(const Eigen::Matrix3d& x) {
  Eigen::Matrix3d c;
  c.col(0) = x.col(1).cross(x.col(2));
  c.col(1) = x.col(2).cross(x.col(0));
  c.col(2) = x.col(0).cross(x.col(1));
  return c;
}

}  // namespace

Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& m) {
  const double norm = m.norm();
  if (!(norm > 0.0) || !std::isfinite(norm)) return NearestRotationBySvd(m);
  Eigen::Matrix3d x = m / norm;
  x += Cofactor(x);
  // In m's singular vectors x is diag(s1 + e s2 s3, s2 + e s1 s3, s3 + e s1 s2) (of m / |m|,
  // e = det(U V^T)), and the iteration keeps those vectors and each entry's sign. When e = -1
  // and s3 > s1 s2 (a clear reflection), det(x) < 0 and the polar factor would be a reflection;
  // when s2 is tiny (a line of points) det(x) is tiny too. Both go to the SVD.
  constexpr double kMinDet = 1e-12;
  constexpr int kMaxIterations = 30;
  for (int it = 0; it < kMaxIterations; ++it) {
    const Eigen::Matrix3d c = Cofactor(x);
    const double det = x.col(0).dot(c.col(0));
    if (!(det > kMinDet)) return NearestRotationBySvd(m);
    const Eigen::Matrix3d inv_t = c / det;
    // Frobenius-norm scaling (Higham 1986): from far away, steps as long as the unscaled
    // iteration's from near; it tends to 1 as x nears its polar factor.
    const double g = std::sqrt(std::sqrt(inv_t.squaredNorm() / x.squaredNorm()));
    const Eigen::Matrix3d next = 0.5 * (g * x + inv_t / g);
    const double step = (next - x).squaredNorm();
    x = next;
    // Quadratic convergence: the error after a step of 1e-8 is round-off (about 1e-16).
    if (step < 1e-16) {
      if ((x.transpose() * x - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-12 && x.determinant() > 0.0) return x;
      break;
    }
  }
  return NearestRotationBySvd(m);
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
