#include "fbm/stats/sphere_fit.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "fbm/stats/internal/sphere_kernels.h"

namespace fbm {
namespace {

// Points of three markers on spheres of radii 90, 140 and 200 mm about one centre, each over a
// cap of +-35 deg about its own direction (a joint's range of motion, not the whole sphere).
std::vector<std::vector<Eigen::Vector3d>> Caps(const Eigen::Vector3d& centre, double noise_mm, std::uint64_t seed,
                                               bool hinge = false) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-35.0 * M_PI / 180, 35.0 * M_PI / 180);
  std::normal_distribution<double> g(0.0, noise_mm);
  const double radii[3] = {90, 140, 200};
  const Eigen::Vector3d dirs[3] = {{0, 0, -1}, {0.3, 0.2, -0.93}, {-0.2, 0.4, -0.9}};
  std::vector<std::vector<Eigen::Vector3d>> points(3);
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 400; ++i) {
      const Eigen::Matrix3d r = (Eigen::AngleAxisd(u(rng), Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(hinge ? 0.0 : u(rng), Eigen::Vector3d::UnitX())).toRotationMatrix();
      const Eigen::Vector3d p = centre + r * (radii[j] * dirs[j].normalized());
      points[j].push_back(p + Eigen::Vector3d(g(rng), g(rng), g(rng)));
    }
  }
  return points;
}

TEST(ConcentricSpheres, ExactPointsGiveTheCentreAndRadii) {
  const Eigen::Vector3d c(12, -40, 300);
  for (const auto& fit : {FitConcentricSpheresAlgebraic(Caps(c, 0.0, 1)), FitConcentricSpheres(Caps(c, 0.0, 1))}) {
    ASSERT_TRUE(fit.ok);
    EXPECT_LT((fit.centre - c).norm(), 1e-6);
    EXPECT_NEAR(fit.radii_mm[0], 90, 1e-6);
    EXPECT_NEAR(fit.radii_mm[1], 140, 1e-6);
    EXPECT_NEAR(fit.radii_mm[2], 200, 1e-6);
    EXPECT_LT(fit.rms_mm, 1e-6);
  }
}

TEST(ConcentricSpheres, NoisyPointsLeaveTheirNoiseInTheResidual) {
  // Radial noise of isotropic noise sd 1 mm is 1 mm sd; the fit's 6 parameters take a little.
  const Eigen::Vector3d c(12, -40, 300);
  const ConcentricSpheres fit = FitConcentricSpheres(Caps(c, 1.0, 2));
  ASSERT_TRUE(fit.ok);
  EXPECT_NEAR(fit.rms_mm, 1.0, 0.08);
  EXPECT_LT((fit.centre - c).norm(), 5.0);
  // The geometric fit is the least-squares minimum: the algebraic start is no better.
  EXPECT_LE(fit.rms_mm, FitConcentricSpheresAlgebraic(Caps(c, 1.0, 2)).rms_mm + 1e-12);
  EXPECT_GT(fit.iterations, 0);
}

TEST(ConcentricSpheres, AHingeFitsItsCirclesWithTheCentreOnItsAxis) {
  // Rotation about y only: circles about the y axis through c; any point of that axis fits.
  const Eigen::Vector3d c(12, -40, 300);
  const ConcentricSpheres fit = FitConcentricSpheres(Caps(c, 0.0, 3, true));
  ASSERT_TRUE(fit.ok);
  EXPECT_LT(fit.rms_mm, 1e-6);
  const Eigen::Vector3d off = fit.centre - c;
  EXPECT_LT(std::hypot(off.x(), off.z()), 1e-6);  // on the axis, wherever along it
}

// The vectorised sums of a Gauss-Newton step against the same sums taken point by point in
// long double, for counts around the vector width, with a point exactly at the centre.
TEST(ConcentricSpheres, StepSumsAreThoseOfEachPoint) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 100.0);
  const double cx = 12, cy = -40, cz = 300, r = 150;
  for (std::size_t n : {0u, 1u, 3u, 4u, 5u, 7u, 8u, 17u, 500u}) {
    std::vector<double> x(n), y(n), z(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = cx + g(rng), y[i] = cy + g(rng), z[i] = cz + g(rng);
    if (n > 2) x[2] = cx, y[2] = cy, z[2] = cz;  // no direction: counts for its residual only
    long double expected[internal::kSphereStepSums] = {};
    for (std::size_t i = 0; i < n; ++i) {
      const long double dx = cx - x[i], dy = cy - y[i], dz = cz - z[i];
      const long double d = std::sqrt(dx * dx + dy * dy + dz * dz);
      const long double ux = d > 0 ? dx / d : 0, uy = d > 0 ? dy / d : 0, uz = d > 0 ? dz / d : 0, e = d - r;
      const long double terms[] = {ux * ux, uy * uy, uz * uz, ux * uy, ux * uz, uy * uz, ux,
                                   uy,      uz,      ux * e,  uy * e,  uz * e,  e};
      for (int k = 0; k < internal::kSphereStepSums; ++k) expected[k] += terms[k];
    }
    double sums[internal::kSphereStepSums];
    internal::SphereStepSums(x.data(), y.data(), z.data(), n, cx, cy, cz, r, sums);
    for (int k = 0; k < internal::kSphereStepSums; ++k) {
      // Sums of n terms of size up to max(1, |e|): rounding of order n ulp of that.
      EXPECT_NEAR(sums[k], static_cast<double>(expected[k]), 1e-13 * (1.0 + static_cast<double>(n)) * 400.0)
          << "n " << n << " sum " << k;
    }
  }
}

TEST(ConcentricSpheres, TooFewPointsAreNotAFit) {
  std::vector<std::vector<Eigen::Vector3d>> points(2);
  points[0] = {{0, 0, 1}, {0, 1, 0}};
  points[1] = {{1, 0, 0}};
  EXPECT_FALSE(FitConcentricSpheres(points).ok);  // 3 points, 5 unknowns
  EXPECT_FALSE(FitConcentricSpheres({}).ok);
}

}  // namespace
}  // namespace fbm
