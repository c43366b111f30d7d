#include "fbm/structure/tdcb.h"

#include <gtest/gtest.h>

namespace fbm {
namespace {

// A hand-placed upright figure, symmetric about x = 0 so that PC1 is exactly the z axis.
//   0 head (0,0,1800)  1 chin (50,0,1750)  2 shoulder L (-200,0,1500)  3 shoulder R (200,0,1500)
//   4 pelvis (0,0,1000)  5 knee L (-100,0,500)  6 knee R (100,0,500)  7 foot L (-100,0,50)
//   8 foot R (100,0,50)  9 mirror of the chin (-50,0,1750)
const std::vector<Eigen::Vector3d> kFigure = {{0, 0, 1800},   {50, 0, 1750},  {-200, 0, 1500}, {200, 0, 1500},
                                              {0, 0, 1000},   {-100, 0, 500}, {100, 0, 500},   {-100, 0, 50},
                                              {100, 0, 50},   {-50, 0, 1750}};

// Frames 0-9: the figure, moving except between frames 4 and 5 (the most static frame is 5).
Trajectories Figure(const std::vector<Eigen::Vector3d>& pose, bool flip = false) {
  const int M = static_cast<int>(pose.size());
  Trajectories t(M, 10);
  for (int f = 0; f < 10; ++f) {
    const double shift = f <= 4 ? f : f - 1;
    for (int m = 0; m < M; ++m) {
      Eigen::Vector3d p = pose[m] + Eigen::Vector3d(0, 10.0 * shift * (m % 3), 0);
      if (f == 4 || f == 5) p = pose[m];
      if (flip) p.z() = -p.z();
      t.SetPosition(m, f, p);
    }
  }
  return t;
}

TEST(Tdcb, HandPlacedFigure) {
  const TdcbResult r = ComputeTdcbOrder({}, Figure(kFigure));
  EXPECT_EQ(r.static_frame, 5);
  EXPECT_TRUE(r.static_frame_complete);
  EXPECT_EQ(r.peak_marker, 0);
  EXPECT_NEAR(std::abs(r.principal_axis.z()), 1.0, 1e-12);
  EXPECT_GT(r.principal_axis.z(), 0.0);
  // D^TD = 1800 - z, D^CB = |x|; buckets of width 1750 / 10 = 175.
  EXPECT_NEAR(r.d_td[4], 800, 1e-9);
  EXPECT_NEAR(r.d_cb[2], 200, 1e-9);
  EXPECT_EQ(r.bucket[0], 0);
  EXPECT_EQ(r.bucket[2], 1);
  EXPECT_EQ(r.bucket[4], 4);
  EXPECT_EQ(r.bucket[5], 7);
  EXPECT_EQ(r.bucket[8], 9);
  EXPECT_EQ(r.order, (std::vector<int>{0, 1, 9, 2, 3, 4, 5, 6, 7, 8}));
}

TEST(Tdcb, TheTopIsUpWhateverTheSignOfTheEigenvector) {
  const TdcbResult r = ComputeTdcbOrder({}, Figure(kFigure, /*flip=*/true));  // upside down
  EXPECT_TRUE(r.peak_marker == 7 || r.peak_marker == 8);  // the feet are now highest
  EXPECT_GT(r.principal_axis.z(), 0.0);
}

TEST(Tdcb, HorizontalBodyUsesTheHighestMarker) {
  // A quadruped along x: head at x = 800 held high, tail at x = -600 low.
  std::vector<Eigen::Vector3d> dog = {{-600, 0, 400}, {-300, 50, 500}, {0, -50, 500}, {300, 50, 520},
                                      {800, 0, 700},  {600, 0, 600}};
  const TdcbResult r = ComputeTdcbOrder({}, Figure(dog));
  EXPECT_EQ(r.peak_marker, 4);
  EXPECT_GT(r.principal_axis.x(), 0.9);
}

TEST(Tdcb, RootOverrideAndUpAxis) {
  TdcbOptions o;
  o.root_marker = 4;
  const TdcbResult r = ComputeTdcbOrder(o, Figure(kFigure));
  EXPECT_EQ(r.peak_marker, 4);
  EXPECT_EQ(r.order.front(), 4);
  EXPECT_NEAR(r.d_td[0], 800, 1e-9);  // distance along PC1, either side
  // The same figure standing along y, with y declared as up.
  std::vector<Eigen::Vector3d> rotated;
  for (const auto& p : kFigure) rotated.emplace_back(p.x(), p.z(), p.y());
  TdcbOptions y;
  y.up = Axis::kY;
  EXPECT_EQ(ComputeTdcbOrder(y, Figure(rotated)).peak_marker, 0);
}

TEST(Tdcb, FallbackWhenNoFrameIsComplete) {
  Trajectories t = Figure(kFigure);
  for (int f = 0; f < 10; f += 2) t.SetMissing(0, f);
  for (int f = 1; f < 10; f += 2) t.SetMissing(1, f);
  const TdcbResult r = ComputeTdcbOrder({}, t);
  EXPECT_FALSE(r.static_frame_complete);
  EXPECT_FALSE(r.note.empty());
  EXPECT_EQ(r.order.size(), 10u);
}

TEST(Tdcb, ParseAxis) {
  EXPECT_EQ(ParseAxis("y"), Axis::kY);
  EXPECT_FALSE(ParseAxis("w").has_value());
}

}  // namespace
}  // namespace fbm
