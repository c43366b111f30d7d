#include "fbm/structure/vertical.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "fbm/structure/pipeline.h"
#include "fbm/synth/synthesize.h"

namespace fbm {
namespace {

TEST(Vertical, FileConvention) {
  Capture c;
  c.source.format = "trc";
  std::string source;
  EXPECT_EQ(FileVertical(c, &source), Eigen::Vector3d::UnitY());
  c.source.format = "c3d";
  EXPECT_EQ(FileVertical(c, &source), Eigen::Vector3d::UnitZ());
  c.c3d_parameters.Group("POINT").Set(Parameter::Strings("Y_SCREEN", {"-X"}));
  EXPECT_EQ(FileVertical(c, &source), -Eigen::Vector3d::UnitX());
  EXPECT_EQ(source, "POINT:Y_SCREEN -X");
}

}  // namespace
}  // namespace fbm
