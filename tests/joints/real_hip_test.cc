// The joint stage on a real recording: btkdata's FunctionalLHip.c3d, a functional left-hip
// trial (pelvis markers RASI LASI RPSI LPSI, a five-marker thigh cluster LF01-LF05).
#include <gtest/gtest.h>

#include "fbm/io/capture_io.h"
#include "fbm/joints/model_joints.h"
#include "tests/support/test_data.h"

namespace fbm {
namespace {

FbmModel HandModel(const Capture& c, const std::vector<std::vector<std::string>>& groups) {
  FbmModel m;
  m.markers = c.labels;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    FbmGroup group;
    group.id = static_cast<int>(g);
    group.parent = g == 0 ? -1 : 0;
    for (const std::string& label : groups[g]) {
      const int i = c.FindMarker(label);
      EXPECT_GE(i, 0) << label;
      group.markers.push_back(i);
    }
    m.groups.push_back(group);
  }
  return m;
}

TEST(RealHip, FunctionalHipTrialGivesAPlausibleHipCentre) {
  const std::string path = testing::RealFile("btkdata/FunctionalLHip.c3d");
  FBM_REQUIRE_REAL_FILE(path);
  const Capture c = ReadCapture(path);
  const FbmModel m = HandModel(c, {{"RASI", "LASI", "RPSI", "LPSI"}, {"LF01", "LF02", "LF03", "LF04", "LF05"}});
  const ModelJoints j = FitModelJoints(ModelJointsOptions{}, c.points, m);
  const JointCentre& hip = j.links[1].joint;
  ASSERT_EQ(hip.method, JointMethod::kScore);
  ASSERT_TRUE(hip.IsUsable()) << hip.message;
  // A functional hip trial moves the thigh through tens of degrees in several planes.
  EXPECT_GT(hip.rom_deg, 20.0);
  EXPECT_GT(hip.weak_spread_ratio, 3.0);
  // Soft tissue on a real thigh: a few mm of joint gap, not tens.
  EXPECT_LT(hip.rms_gap_mm, 15.0);
  ASSERT_TRUE(hip.has_covariance);
  EXPECT_LT(std::sqrt(hip.covariance_parent_mm2.trace()), 2.0);
  // Anatomy (Bell et al. 1990, Harrington et al. 2007): the hip centre lies 50-150 mm from the
  // ipsilateral ASIS, closer to the left ASIS than to the right one.
  int frame = -1;
  for (int f = 0; f < c.NumFrames() && frame < 0; ++f) {
    if (hip.world_valid[static_cast<std::size_t>(f)] && c.points.IsValid(c.FindMarker("LASI"), f) &&
        c.points.IsValid(c.FindMarker("RASI"), f)) {
      frame = f;
    }
  }
  ASSERT_GE(frame, 0);
  const Eigen::Vector3d centre = hip.world_mm[static_cast<std::size_t>(frame)];
  const double to_lasi = (centre - c.points.Position(c.FindMarker("LASI"), frame)).norm();
  const double to_rasi = (centre - c.points.Position(c.FindMarker("RASI"), frame)).norm();
  EXPECT_GT(to_lasi, 50.0);
  EXPECT_LT(to_lasi, 150.0);
  EXPECT_LT(to_lasi, to_rasi);
}

}  // namespace
}  // namespace fbm
