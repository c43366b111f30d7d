// The floor search's caps of directions (structure/internal/floor_points.h) against the search
// on all the points: the same lowest heights, contact points and vertical estimates, to the bit.
#include "fbm/structure/internal/floor_points.h"

#include <cmath>
#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include "fbm/io/capture_io.h"
#include "fbm/structure/vertical.h"
#include "fbm/synth/synthesize.h"
#include "tests/support/test_data.h"

namespace fbm::internal {
namespace {

// A tall body's frames: 40 markers over a box 400 x 300 x 1 800 mm whose base sits near z = 0
// and moves about, and which turns; two feet that take turns on the floor, and 8 markers on
// the feet 0-40 mm above it (many candidates for the lowest point along tilted directions);
// markers that coincide (ties for the lowest point); offset by `offset` mm (a lab's origin far
// away).
Trajectories TallBody(int frames, double offset, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  constexpr int kMarkers = 40;
  std::vector<Eigen::Vector3d> body(kMarkers);
  for (auto& p : body) p = Eigen::Vector3d(400 * u(rng) - 200, 300 * u(rng) - 150, 60 + 1740 * u(rng));
  for (int m = 2; m < 10; ++m) body[m] = Eigen::Vector3d(300 * u(rng) - 150, 250 * u(rng) - 125, 40 * u(rng));
  body[1] = body[0];  // coincident markers
  Trajectories t(kMarkers, frames);
  for (int f = 0; f < frames; ++f) {
    const double a = 0.02 * f;
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                                 Eigen::AngleAxisd(0.05 * std::sin(0.1 * f), Eigen::Vector3d::UnitX()).toRotationMatrix();
    const Eigen::Vector3d base(offset + 500 * std::cos(0.01 * f), offset + 300 * std::sin(0.013 * f), offset);
    for (int m = 2; m < kMarkers; ++m) t.SetPosition(m, f, base + turn * body[m]);
    t.SetPosition(0, f, base + turn * Eigen::Vector3d(-100, 0, 30 * std::max(0.0, std::sin(0.2 * f))));
    t.SetPosition(1, f, base + turn * Eigen::Vector3d(100, 0, 30 * std::max(0.0, -std::sin(0.2 * f))));
    if (f % 7 == 3) t.SetPosition(1, f, t.Position(0, f));  // the feet at the same point
  }
  return t;
}

// A unit direction at chord distance `chord` from the unit vector `centre`, towards `toward`.
Eigen::Vector3d AtChord(const Eigen::Vector3d& centre, const Eigen::Vector3d& toward, double chord) {
  const Eigen::Vector3d side = (toward - toward.dot(centre) * centre).normalized();
  // |cos(a) c + sin(a) s - c| = 2 sin(a / 2) = chord
  const double a = 2.0 * std::asin(chord / 2.0);
  return (std::cos(a) * centre + std::sin(a) * side).normalized();
}

// Every direction inside a cap, its edge included, finds the same lowest heights (the same
// doubles) and the same contact points (the first of equals) on the cap's points as on all of
// them, for caps of several sizes around directions all over the sphere, with the body near the
// origin and 10 km away.
TEST(FloorPoints, CapsGiveTheSameLowestHeightsAndContacts) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n;
  for (double offset : {0.0, 1e7}) {
    const FramePoints all(TallBody(300, offset, 3), 1);
    ASSERT_EQ(all.NumFrames(), 300u);
    FramePoints cap;
    std::vector<double> scratch, on_all(all.NumFrames()), on_cap(all.NumFrames());
    std::size_t kept = 0, total = 0;
    for (int trial = 0; trial < 60; ++trial) {
      const Eigen::Vector3d centre = trial == 0 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
      for (double chord : {0.0, 0.01, 0.1, 0.3, 1.0}) {
        CapPoints(all, centre, chord, &cap, &scratch);
        ASSERT_EQ(cap.NumFrames(), all.NumFrames());
        kept += cap.offset.back(), total += all.offset.back();
        for (int probe = 0; probe < 6; ++probe) {
          const Eigen::Vector3d toward(n(rng), n(rng), n(rng));
          const double at = probe == 0 ? chord : chord * std::uniform_real_distribution<double>(0.0, 1.0)(rng);
          const Eigen::Vector3d dir = AtChord(centre, toward, at);
          ASSERT_LE((dir - centre).norm(), chord * (1 + 1e-12) + 1e-15);
          LowestHeights(all, dir, on_all.data());
          LowestHeights(cap, dir, on_cap.data());
          for (std::size_t k = 0; k < all.NumFrames(); ++k) {
            ASSERT_EQ(on_cap[k], on_all[k]) << "offset " << offset << " trial " << trial << " chord " << chord << " frame " << k;
          }
          ASSERT_EQ(ContactPoints(cap, dir), ContactPoints(all, dir)) << "trial " << trial << " chord " << chord;
        }
      }
    }
    // The caps do leave points out: a third of them on average over these sizes.
    EXPECT_LT(static_cast<double>(kept), 0.5 * static_cast<double>(total)) << "offset " << offset;
  }
}

// The refinement's nearby points: walks of small steps from directions all over the sphere, each
// direction's lowest heights and contacts the same as on all the points, while the cap is
// rebuilt as a walk leaves it.
TEST(FloorPoints, NearbyPointsFollowAWalk) {
  const FramePoints all(TallBody(200, 2500.0, 8), 1);
  std::mt19937_64 rng(2);
  std::normal_distribution<double> n;
  std::vector<double> on_all(all.NumFrames()), on_near(all.NumFrames());
  int rebuilt = 0;
  for (int walk = 0; walk < 20; ++walk) {
    NearbyPoints near(all);
    Eigen::Vector3d dir = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    Eigen::Vector3d centre = dir;
    for (int step = 0; step < 100; ++step) {
      dir = (dir + 0.04 * Eigen::Vector3d(n(rng), n(rng), n(rng))).normalized();
      const FramePoints& points = near.For(dir);
      if (step == 0 || !((dir - centre).norm() <= NearbyPoints::kChord)) centre = dir, ++rebuilt;
      LowestHeights(all, dir, on_all.data());
      LowestHeights(points, dir, on_near.data());
      for (std::size_t k = 0; k < all.NumFrames(); ++k) ASSERT_EQ(on_near[k], on_all[k]) << "walk " << walk << " step " << step << " frame " << k;
      ASSERT_EQ(ContactPoints(points, dir), ContactPoints(all, dir)) << "walk " << walk << " step " << step;
      ASSERT_LT(points.offset.back(), all.offset.back());
    }
  }
  EXPECT_GT(rebuilt, 100);
}

// The whole estimate with the caps is the one without them, every field to the bit: generated bodies on a
// floor in random orientations (a human, a dog, a hanging chain), the tall body above, and real
// recordings when present.
TEST(FloorPoints, TheVerticalIsTheSameWithoutCaps) {
  std::mt19937_64 rng(17);
  std::normal_distribution<double> n;
  for (const char* body : {"human", "dog", "chain"}) {
    synth::SynthOptions o;
    o.body = body;
    o.motion.seconds = 20;
    o.artefacts.noise_mm = 0.5;
    o.seed = 9;
    const Trajectories t = synth::Synthesize(o).capture.points;
    const Eigen::Matrix3d R = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
    for (const Trajectories& moved : {t, t.RigidlyMoved(R, Eigen::Vector3d(300, -4000, 900))}) {
      EXPECT_TRUE(EstimateVertical(moved, 0, true) == EstimateVertical(moved, 0, false)) << body;
    }
  }
  EXPECT_TRUE(EstimateVertical(TallBody(600, 1e5, 4), 2, true) == EstimateVertical(TallBody(600, 1e5, 4), 2, false));
  for (const char* file : {"btkdata/PiG_Motion-FlatFoot-Full.c3d", "mocaptoolbox/walk2.tsv", "btkdata/MOTEK_T.trc"}) {
    const std::string path = fbm::testing::RealFile(file);
    if (!std::filesystem::exists(path)) continue;  // a real recording absent: the others still run
    const Trajectories t = ReadCapture(path).points;
    EXPECT_TRUE(EstimateVertical(t, 0, true) == EstimateVertical(t, 0, false)) << file;
  }
}

}  // namespace
}  // namespace fbm::internal
