#pragma once
// The least-squares rigid transform between two point sets (Kabsch / Arun, SVD), the building
// block of segment poses.
//
// Given points a_i (#points by 3, as columns of a 3 x n matrix) and their images b_i, finds the
// rotation R (det +1, never a reflection) and translation t minimising sum_i |R a_i + t - b_i|^2.
// The problem is well posed when the points a_i are not collinear: the second singular value of
// the centred a_i measures that, and below `min_spread_mm` the fit is refused.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace fbm {

struct RigidFit {
  Eigen::Isometry3d b_from_a = Eigen::Isometry3d::Identity();
  double rms_mm = 0.0;     // sqrt(mean_i |R a_i + t - b_i|^2)
  double spread_mm = 0.0;  // second singular value of the centred a_i over sqrt(n): the spread off a line
  bool ok = false;         // false: fewer than 3 points, or spread_mm < min_spread_mm
};

// The rotation nearest to m in the Frobenius norm (det +1; U diag(1, 1, det(U V^T)) V^T of m's
// SVD): the Kabsch solution for m = sum b_i a_i^T, and the chordal mean of rotations for their
// average.
//
// Computed as the orthogonal polar factor of x = m / |m| + cof(m / |m|) by Higham's scaled
// Newton iteration, X <- (g X + X^-T / g) / 2, in 4-6 steps: 2.6x faster than the SVD
// (`BM_NearestRotation`). With m = U S V^T, cof(x) = det(U V^T) U diag(s2 s3, s1 s3, s1 s2) V^T,
// so x's polar factor is
// U diag(1, 1, det(U V^T)) V^T unless det(U V^T) = -1 and s3 > s1 s2 (m / |m|'s singular values),
// rank 2 included (three markers, or any planar set, give a rank-2 m). Falls back to
// NearestRotationBySvd in that case (a clear reflection), when m has rank below 2 (or is not
// finite), or when the iteration does not end on a rotation; either way the result agrees with
// NearestRotationBySvd to round-off (tests/stats/rigid_fit_test.cc).
Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& m);

// The same rotation from m's SVD (Eigen::JacobiSVD): the reference, and the fallback.
Eigen::Matrix3d NearestRotationBySvd(const Eigen::Matrix3d& m);

// a, b: 3 x n, n >= 0, same n. min_spread_mm >= 0.
RigidFit FitRigidTransform(const Eigen::Ref<const Eigen::Matrix3Xd>& a, const Eigen::Ref<const Eigen::Matrix3Xd>& b,
                           double min_spread_mm = 1.0);

// FitRigidTransform from one reference shape `a` to many images b (a cluster's pose in every
// frame): a's centroid, centred points and spread are computed once, and Fit(b) gives the same
// doubles as FitRigidTransform(a, b, min_spread_mm).
class RigidFitter {
 public:
  explicit RigidFitter(const Eigen::Ref<const Eigen::Matrix3Xd>& a, double min_spread_mm = 1.0);
  RigidFit Fit(const Eigen::Ref<const Eigen::Matrix3Xd>& b) const;

 private:
  Eigen::Vector3d ca_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3Xd a0_;
  double spread_mm_ = 0.0;
  bool usable_ = false;  // 3 points or more, spread at least min_spread_mm
};

}  // namespace fbm
