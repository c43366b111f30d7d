#include "fbm/stats/rigid_fit.h"

#include <random>

#include <Eigen/SVD>

#include <gtest/gtest.h>

namespace fbm {
namespace {

constexpr double kExactMm = 1e-9;  // double round-off on coordinates of a few hundred mm

Eigen::Matrix3Xd RandomPoints(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  Eigen::Matrix3Xd p(3, n);
  for (int i = 0; i < n; ++i) p.col(i) = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return p;
}

Eigen::Isometry3d RandomIsometry(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
  t.translation() = 500.0 * Eigen::Vector3d(g(rng), g(rng), g(rng));
  return t;
}

TEST(RigidFit, RecoversAnExactTransform) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Matrix3Xd a = RandomPoints(3 + trial % 5, rng);
    const Eigen::Isometry3d truth = RandomIsometry(rng);
    const RigidFit fit = FitRigidTransform(a, truth * a);
    ASSERT_TRUE(fit.ok);
    EXPECT_LT((fit.b_from_a.matrix() - truth.matrix()).cwiseAbs().maxCoeff(), 1e-9 * 500.0);
    EXPECT_LT(fit.rms_mm, kExactMm * 100.0);
    EXPECT_NEAR(fit.b_from_a.linear().determinant(), 1.0, 1e-12);
  }
}

TEST(RigidFit, RotationByPi) {
  std::mt19937_64 rng(4);
  const Eigen::Matrix3Xd a = RandomPoints(4, rng);
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  truth.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const RigidFit fit = FitRigidTransform(a, truth * a);
  ASSERT_TRUE(fit.ok);
  EXPECT_LT((fit.b_from_a.matrix() - truth.matrix()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(RigidFit, NeverReturnsAReflection) {
  // Mirrored points: the best orthogonal map is a reflection; the fit must return a rotation.
  std::mt19937_64 rng(5);
  const Eigen::Matrix3Xd a = RandomPoints(6, rng);
  Eigen::Matrix3Xd b = a;
  b.row(0) *= -1.0;
  const RigidFit fit = FitRigidTransform(a, b);
  ASSERT_TRUE(fit.ok);
  EXPECT_NEAR(fit.b_from_a.linear().determinant(), 1.0, 1e-12);
  EXPECT_GT(fit.rms_mm, 1.0);
}

TEST(RigidFit, RefusesCollinearAndTooFewPoints) {
  Eigen::Matrix3Xd line(3, 4);
  line << 0, 10, 20, 30, 0, 10, 20, 30, 0, 0, 0, 0;
  EXPECT_FALSE(FitRigidTransform(line, line).ok);
  EXPECT_FALSE(FitRigidTransform(line.leftCols(2), line.leftCols(2), 0.0).ok);
  line(2, 1) = 3.0;  // 3 mm off the line: spread about 1.2 mm
  EXPECT_TRUE(FitRigidTransform(line, line, 1.0).ok);
  EXPECT_FALSE(FitRigidTransform(line, line, 2.0).ok);
}

TEST(RigidFit, RmsMatchesBruteForce) {
  std::mt19937_64 rng(6);
  std::normal_distribution<double> noise(0.0, 1.0);
  const Eigen::Matrix3Xd a = RandomPoints(8, rng);
  Eigen::Matrix3Xd b = RandomIsometry(rng) * a;
  for (int i = 0; i < b.cols(); ++i) b.col(i) += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  const RigidFit fit = FitRigidTransform(a, b);
  const Eigen::Matrix3Xd d = (fit.b_from_a * a) - b;
  EXPECT_NEAR(fit.rms_mm, std::sqrt(d.squaredNorm() / 8.0), 1e-9);
  // Any perturbation of the optimum raises the error.
  for (int k = 0; k < 20; ++k) {
    Eigen::Isometry3d p = fit.b_from_a;
    p.linear() = Eigen::AngleAxisd(1e-3, Eigen::Vector3d(noise(rng), noise(rng), noise(rng)).normalized()) * p.linear();
    p.translation() += 0.01 * Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    EXPECT_GT(((p * a) - b).squaredNorm(), d.squaredNorm());
  }
}

// m = U diag(s) V^T with random U, V (each a rotation, times -1 when `flip_u`).
Eigen::Matrix3d WithSingularValues(const Eigen::Vector3d& s, bool flip_u, std::mt19937_64& rng) {
  const Eigen::Matrix3d u = (flip_u ? -1.0 : 1.0) * RandomIsometry(rng).linear();
  return u * s.asDiagonal() * RandomIsometry(rng).linear().transpose();
}

// Both ways are backward stable, so they agree to round-off times the nearest rotation's
// condition number, s1 / (s2 + e s3) with e = sign(det m) (Higham, Functions of Matrices, 8.1).
void ExpectSameRotation(const Eigen::Matrix3d& m, const char* what) {
  const Eigen::Matrix3d fast = NearestRotation(m), svd = NearestRotationBySvd(m);
  const Eigen::Vector3d s = Eigen::JacobiSVD<Eigen::Matrix3d>(m).singularValues();
  const double condition = s(0) / (s(1) + (m.determinant() < 0 ? -s(2) : s(2)));
  EXPECT_LT((fast - svd).cwiseAbs().maxCoeff(), 1e-13 + 1e-15 * condition) << what << " (condition " << condition << ")\n" << m;
  EXPECT_NEAR(fast.determinant(), 1.0, 1e-12) << what;
  EXPECT_LT((fast.transpose() * fast - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-14) << what;
}

TEST(NearestRotation, AgreesWithTheSvdOnEveryKindOfMatrix) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const double scale = std::pow(10.0, 8.0 * u(rng) - 2.0);  // 0.01 .. 1e6, as mm^2 sums are
    // Full rank, conditioned from 1 to 1e8 (log-uniform), both signs of det(U V^T).
    const double s2 = std::pow(10.0, -4.0 * u(rng)), s3 = s2 * std::pow(10.0, -4.0 * u(rng));
    ExpectSameRotation(scale * WithSingularValues({1.0, s2, s3}, false, rng), "full rank");
    ExpectSameRotation(scale * WithSingularValues({1.0, s2, s3}, true, rng), "full rank, det < 0");
    // Rank 2 (three markers, or a planar set), either sign of det(U V^T).
    ExpectSameRotation(scale * WithSingularValues({1.0, s2, 0.0}, trial % 2 == 0, rng), "rank 2");
    // Reflections about the point where the iteration hands over to the SVD: s3 = s1 s2 / |m|^2,
    // that is y = s3^2 solving y^2 + (1 + t^2) y - t^2 = 0 for singular values (1, t, s3).
    const double t = 0.5 + 0.5 * u(rng), p = 1.0 + t * t;
    const double edge = std::sqrt(0.5 * (std::sqrt(p * p + 4.0 * t * t) - p));
    ExpectSameRotation(WithSingularValues({1.0, t, edge * (0.9 + 0.2 * u(rng))}, true, rng), "near s3 = s1 s2");
  }
  // A rotation is its own nearest rotation (by pi included), and so is a positive multiple.
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Matrix3d r = RandomIsometry(rng).linear();
    EXPECT_LT((NearestRotation(3.0 * r) - r).cwiseAbs().maxCoeff(), 1e-14);
  }
  const Eigen::Matrix3d pi = Eigen::AngleAxisd(M_PI, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_LT((NearestRotation(pi) - pi).cwiseAbs().maxCoeff(), 1e-14);
  // The cross-covariances of real fits: noisy 3- to 8-marker clusters, and mirrored ones.
  std::normal_distribution<double> noise(0.0, 2.0);
  for (int trial = 0; trial < 500; ++trial) {
    const Eigen::Matrix3Xd a = RandomPoints(3 + trial % 6, rng);
    Eigen::Matrix3Xd b = RandomIsometry(rng).linear() * a;
    for (int i = 0; i < b.cols(); ++i) b.col(i) += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    if (trial % 5 == 0) b.row(trial % 3) *= -1.0;
    const Eigen::Matrix3Xd a0 = a.colwise() - a.rowwise().mean(), b0 = b.colwise() - b.rowwise().mean();
    ExpectSameRotation(b0 * a0.transpose(), "fit");
  }
}

TEST(NearestRotation, DegenerateMatricesGoToTheSvd) {
  // Rank 1 (collinear points), zero, and non-finite matrices: the same answer as the SVD's,
  // whatever it is (the fits refuse these before asking).
  std::mt19937_64 rng(8);
  const Eigen::Matrix3d rank1 = WithSingularValues({5.0, 0.0, 0.0}, false, rng);
  EXPECT_TRUE(NearestRotation(rank1).isApprox(NearestRotationBySvd(rank1)));
  EXPECT_TRUE(NearestRotation(Eigen::Matrix3d::Zero()).isApprox(NearestRotationBySvd(Eigen::Matrix3d::Zero())));
  Eigen::Matrix3d nan = Eigen::Matrix3d::Identity();
  nan(1, 2) = NAN;
  EXPECT_EQ(NearestRotation(nan).allFinite(), NearestRotationBySvd(nan).allFinite());
}

}  // namespace
}  // namespace fbm
