#include "fbm/stats/rigid_fit.h"

#include <random>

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

}  // namespace
}  // namespace fbm
