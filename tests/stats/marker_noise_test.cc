#include "fbm/stats/marker_noise.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "fbm/core/error.h"
#include "fbm/synth/rigid_chain.h"

namespace fbm {
namespace {

// A generated chain with known white noise: the estimate must match the generator's sigma.
TEST(MarkerNoise, RecoversTheGeneratorsWhiteNoise) {
  // Robust sd of ~18 000 differences: sampling error ~1 %; smooth motion leaks a little more.
  constexpr double kRelativeTolerance = 0.05;
  for (double sigma : {0.2, 0.5, 1.5}) {
    synth::RigidChainOptions o;
    o.noise_mm = sigma;
    o.seed = 3;
    const Capture c = synth::GenerateRigidChain(o, nullptr);
    const MarkerNoise n = EstimateMarkerNoise({}, c.points);
    for (int m = 0; m < c.NumMarkers(); ++m) EXPECT_NEAR(n.sigma_mm[m], sigma, kRelativeTolerance * sigma) << m;
    EXPECT_NEAR(n.median_sigma_mm, sigma, kRelativeTolerance * sigma);
  }
}

// Markers are estimated one by one on the threads: the same doubles on 1, 2 and 3 threads.
TEST(MarkerNoise, TheThreadsChangeNothing) {
  synth::RigidChainOptions o;
  o.noise_mm = 0.4;
  o.seed = 9;
  const Capture c = synth::GenerateRigidChain(o, nullptr);
  MarkerNoiseOptions one;
  one.num_threads = 1;
  const MarkerNoise serial = EstimateMarkerNoise(one, c.points);
  for (int threads : {2, 3}) {
    MarkerNoiseOptions many;
    many.num_threads = threads;
    const MarkerNoise n = EstimateMarkerNoise(many, c.points);
    EXPECT_EQ(n.sigma_mm, serial.sigma_mm) << threads;
    EXPECT_EQ(n.differences, serial.differences) << threads;
    EXPECT_EQ(n.median_sigma_mm, serial.median_sigma_mm) << threads;
  }
  MarkerNoiseOptions bad;
  bad.num_threads = -1;
  EXPECT_THROW(EstimateMarkerNoise(bad, c.points), Error);
}

// A marker 4 times noisier than the rest is told apart.
TEST(MarkerNoise, PerMarkerNotPooled) {
  synth::RigidChainOptions o;
  o.noise_mm = 0.3;
  Capture c = synth::GenerateRigidChain(o, nullptr);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0, std::sqrt(1.2 * 1.2 - 0.3 * 0.3));
  for (int f = 0; f < c.NumFrames(); ++f) {
    c.points.SetPosition(2, f, c.points.Position(2, f) + Eigen::Vector3d(n(rng), n(rng), n(rng)));
  }
  const MarkerNoise e = EstimateMarkerNoise({}, c.points);
  EXPECT_NEAR(e.sigma_mm[2], 1.2, 0.06);
  EXPECT_NEAR(e.sigma_mm[0], 0.3, 0.015);
}

// Gaps break runs; a marker with too few runs of k + 1 valid frames has no estimate.
TEST(MarkerNoise, GapsAndTooFewFrames) {
  Trajectories t(1, 30);
  for (int f = 0; f < 30; f += 2) t.SetPosition(0, f, Eigen::Vector3d(f, 0, 0));  // no two consecutive
  const MarkerNoise e = EstimateMarkerNoise({}, t);
  EXPECT_TRUE(std::isnan(e.sigma_mm[0]));
  EXPECT_EQ(e.differences[0], 0);
  EXPECT_TRUE(std::isnan(e.median_sigma_mm));
}

// A noise-free polynomial of degree < k has exactly zero k-th differences.
TEST(MarkerNoise, SmoothMotionOfLowDegreeIsNotNoise) {
  Trajectories t(1, 100);
  for (int f = 0; f < 100; ++f) t.SetPosition(0, f, Eigen::Vector3d(0.01 * f * f, 3.0 * f, 1000.0));
  EXPECT_NEAR(EstimateMarkerNoise({}, t).sigma_mm[0], 0.0, 1e-3);
}

TEST(MarkerNoise, RejectsInvalidOptions) {
  MarkerNoiseOptions o;
  o.difference_order = 0;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
}

}  // namespace
}  // namespace fbm
