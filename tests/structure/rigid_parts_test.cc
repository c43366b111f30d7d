#include "fbm/structure/rigid_parts.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <set>
#include <string>

#include <boost/math/distributions/chi_squared.hpp>
#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "fbm/stats/pairwise_ranges.h"
#include "fbm/synth/rigid_chain.h"

namespace fbm {
namespace {

// A rigid body of `n` markers (random places within 100 mm) that turns and moves through
// `frames` frames, with white noise of `sigma_mm` per coordinate.
Trajectories NoisyRigidBody(int n, int frames, double sigma_mm, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> place(-100, 100);
  std::normal_distribution<double> noise(0, sigma_mm);
  std::vector<Eigen::Vector3d> shape(n);
  for (auto& p : shape) p = Eigen::Vector3d(place(rng), place(rng), place(rng));
  Trajectories t(n, frames);
  for (int f = 0; f < frames; ++f) {
    const double a = 0.01 * f;
    const Eigen::Matrix3d r = (Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.7 * a, Eigen::Vector3d::UnitX())).toRotationMatrix();
    const Eigen::Vector3d shift(500 * std::sin(0.003 * f), 200.0, 1000 + 100 * std::cos(0.002 * f));
    for (int m = 0; m < n; ++m) {
      t.SetPosition(m, f, r * shape[m] + shift + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
    }
  }
  return t;
}

// A chain of segments of three markers with 0.5 mm noise (synth/rigid_chain.h).
Capture NoisyChain(int segments, synth::RigidChainTruth* truth) {
  synth::RigidChainOptions c;
  c.num_segments = segments;
  c.markers_per_segment = 3;
  c.noise_mm = 0.5;
  return synth::GenerateRigidChain(c, truth);
}

RigidPartsOptions NoiseOnly() {
  RigidPartsOptions o;
  o.soft_tissue_mm = 1e-6;  // the variance is the noise's alone
  return o;
}

// The weighted residual of a part's fit is chi-squared with 3n - 6 degrees of freedom per frame
// when the error is the noise the weights assume: its mean over frames is 3n - 6 (less the few
// degrees of freedom the shape itself takes from 500 frames).
TEST(RigidParts, ResidualOfARigidBodyIsItsNoisesChiSquared) {
  constexpr double kTolerance = 0.05;  // relative: the mean of 500 chi-squared values of 3-12 dof
  const std::vector<double> sigma(6, 0.3);
  const Trajectories t = NoisyRigidBody(6, 1000, 0.3, 3);
  const RigidPartModel model(NoiseOnly(), t, sigma);
  for (int n : {3, 4, 6}) {
    std::vector<int> part(n);
    std::iota(part.begin(), part.end(), 0);
    const RigidPartModel::Fit fit = model.FitPart(part);
    const double mean = std::accumulate(fit.rss.begin(), fit.rss.end(), 0.0) / fit.rss.size();
    EXPECT_NEAR(mean / (3 * n - 6), 1.0, kTolerance) << n;
  }
}

// Two halves of one rigid body: the merge cost is the frame percentile of the extra residual
// per degree of freedom, chi-squared with 6 dof over 6 under the noise: its 90th percentile is
// the chi-squared quantile (Boost) over 6.
TEST(RigidParts, MergeCostOfOneBodyIsTheChiSquaredQuantile) {
  constexpr double kTolerance = 0.08;  // relative: a 90th percentile of 500 values
  const std::vector<double> sigma(6, 0.5);
  const Trajectories t = NoisyRigidBody(6, 1000, 0.5, 5);
  const RigidPartModel model(NoiseOnly(), t, sigma);
  const double cost = model.MergeCost({0, 1, 2}, {3, 4, 5});
  const double expected = boost::math::quantile(boost::math::chi_squared(6), 0.9) / 6;
  EXPECT_NEAR(cost / expected, 1.0, kTolerance);
}

// Across a moving joint the extra residual is the lever arm times the rotation: far above 1;
// within a segment it is noise plus soft tissue: below 1.
TEST(RigidParts, JointsSeparateAndSegmentsJoin) {
  const Capture cap = NoisyChain(2, nullptr);
  const std::vector<double> sigma(6, 0.5);
  const RigidPartModel model(RigidPartsOptions{}, cap.points, sigma);
  EXPECT_LT(model.MergeCost({0, 1}, {2}), 1.0);
  EXPECT_GT(model.MergeCost({0, 1, 2}, {3, 4, 5}), 1.0);
  EXPECT_GT(model.MergeCost({0, 1, 2}, {3}), 1.0);
}

// Markers seen in too few frames together cannot be judged: they do not merge.
TEST(RigidParts, PartsSeenApartCostInfinity) {
  Trajectories t = NoisyRigidBody(4, 200, 0.3, 7);
  for (int f = 0; f < 200; ++f) {
    if (f < 190) t.SetMissing(3, f);
  }
  for (int f = 190; f < 200; ++f) t.SetMissing(0, f), t.SetMissing(1, f), t.SetMissing(2, f);
  const RigidPartModel model(NoiseOnly(), t, std::vector<double>(4, 0.3));
  EXPECT_TRUE(std::isinf(model.MergeCost({0, 1, 2}, {3})));
}

std::set<std::set<int>> AsSets(const std::vector<std::vector<int>>& parts) {
  std::set<std::set<int>> s;
  for (const auto& p : parts) s.insert(std::set<int>(p.begin(), p.end()));
  return s;
}

// The chain's segments come out as the parts, whatever order the markers are given in.
TEST(RigidParts, ChainSegmentsAreThePartsInAnyOrder) {
  synth::RigidChainTruth truth;
  const Capture cap = NoisyChain(4, &truth);
  const PairwiseRanges ranges = ComputePairwiseRanges(PairwiseRangeOptions{}, cap.points);
  const RigidPartModel model(RigidPartsOptions{}, cap.points, std::vector<double>(12, 0.5));
  std::vector<std::vector<int>> expected(4);
  for (int m = 0; m < 12; ++m) expected[truth.marker_segment[m]].push_back(m);
  std::vector<int> markers(12);
  std::iota(markers.begin(), markers.end(), 0);
  std::mt19937_64 rng(11);
  for (int round = 0; round < 5; ++round) {
    const RigidPartsResult r = ComputeRigidParts(RigidPartsOptions{}, model, ranges.distance_range, markers);
    EXPECT_EQ(AsSets(r.parts), AsSets(expected)) << round;
    EXPECT_EQ(r.merge_costs.size(), 8u);
    std::shuffle(markers.begin(), markers.end(), rng);
  }
}

TEST(RigidParts, RejectsInvalidOptions) {
  std::string error;
  RigidPartsOptions o;
  EXPECT_TRUE(o.IsValid(&error));
  o.soft_tissue_mm = -1;
  EXPECT_FALSE(o.IsValid(&error));
  o = RigidPartsOptions{};
  o.frame_percentile = 0;
  EXPECT_FALSE(o.IsValid(&error));
  o = RigidPartsOptions{};
  o.candidates = 0;
  EXPECT_FALSE(o.IsValid(&error));
}

}  // namespace
}  // namespace fbm
