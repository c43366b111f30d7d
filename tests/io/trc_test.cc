#include "fbm/io/trc.h"

#include <gtest/gtest.h>

#include "fbm/core/error.h"
#include "tests/support/test_data.h"

namespace fbm {
namespace {


// The quirks of real files in one: CRLF, a header-value line with double tabs and padding,
// trailing tabs, a blank line, blank cells for a gap, NaN for another.
const char* kQuirky =
    "PathFileType  4\t(X/Y/Z) C:\\some\\path.trc\r\n"
    "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\r\n"
    "  50.0\t\t  50.0\t\t    3\t\t     2\t\t m\t  50.0\t      1\t    3\r\n"
    "Frame#\tTime\tA\t\t\tB\t\t\t\r\n"
    "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\t\r\n"
    "\r\n"
    "1\t0.00\t1.0\t2.0\t3.0\t0.5\t0.25\t0.125\t\r\n"
    "2\t0.02\t\t\t\t0.5\t0.25\t0.125\t\r\n"
    "3\t0.04\t1.5\t2.5\t3.5\tNaN\tNaN\tNaN\t\r\n";

TEST(Trc, ReadsQuirkyHeaderGapsAndUnits) {
  const Capture c = ParseTrc(kQuirky, "q.trc");
  ASSERT_EQ(c.labels, (std::vector<std::string>{"A", "B"}));
  ASSERT_EQ(c.NumFrames(), 3);
  EXPECT_EQ(c.rate_hz, 50.0);
  EXPECT_EQ(c.source.units_text, "m");
  EXPECT_EQ(c.points.Position(0, 0), Eigen::Vector3d(1000, 2000, 3000));  // m -> mm
  EXPECT_FALSE(c.points.IsValid(0, 1));
  EXPECT_TRUE(c.points.IsValid(1, 1));
  EXPECT_FALSE(c.points.IsValid(1, 2));
  EXPECT_TRUE(c.source.warnings.empty());
}

TEST(Trc, RoundTripKeepsGapsAndNeverWritesNan) {
  const Capture cap = testing::MakeRandomCapture({.num_markers = 6, .num_frames = 150, .gap_fraction = 0.2, .seed = 21});
  const std::string text = EncodeTrc(cap, "x.trc");
  EXPECT_EQ(text.find("nan"), std::string::npos);
  EXPECT_EQ(text.find("NaN"), std::string::npos);
  const Capture back = ParseTrc(text, "x.trc");
  ASSERT_EQ(back.labels, cap.labels);
  ASSERT_EQ(back.NumFrames(), cap.NumFrames());
  EXPECT_EQ(back.rate_hz, cap.rate_hz);
  for (int m = 0; m < cap.NumMarkers(); ++m) {
    for (int f = 0; f < cap.NumFrames(); ++f) {
      ASSERT_EQ(back.points.IsValid(m, f), cap.points.IsValid(m, f));
      if (cap.points.IsValid(m, f)) {
        ASSERT_EQ(back.points.Position(m, f), cap.points.Position(m, f));
      }
    }
  }
}

// Every stored float comes back bit for bit, whatever its magnitude.
TEST(Trc, RoundTripKeepsEveryFloat) {
  const Capture cap = testing::MakeAnyFloatCapture();
  const Capture back = ParseTrc(EncodeTrc(cap, "x.trc"), "x.trc");
  for (int m = 0; m < cap.NumMarkers(); ++m) {
    for (int f = 0; f < cap.NumFrames(); ++f) {
      ASSERT_EQ(back.points.IsValid(m, f), cap.points.IsValid(m, f));
      if (cap.points.IsValid(m, f)) {
        ASSERT_EQ(back.points.Position(m, f), cap.points.Position(m, f)) << m << " " << f;
      }
    }
  }
}

TEST(Trc, TrailingGapsMayBeCutOff) {
  std::string t = kQuirky;
  t += "4\t0.06\t1\t1\t1\r\n";  // B's cells left out entirely
  const Capture c = ParseTrc(t, "q.trc");
  EXPECT_EQ(c.NumFrames(), 4);
  EXPECT_FALSE(c.points.IsValid(1, 3));
  EXPECT_FALSE(c.source.warnings.empty());  // NumFrames says 3
}

TEST(Trc, ErrorsNameTheFileAndTheProblem) {
  auto error = [](const std::string& text) {
    try {
      ParseTrc(text, "bad.trc");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error(""), "bad.trc: empty file");
  EXPECT_NE(error("hello\n").find("not a TRC file"), std::string::npos);
  std::string t = kQuirky;
  t.replace(t.find("1.5"), 3, "abc");
  EXPECT_NE(error(t).find("line 9, column 3: 'abc' is not a number"), std::string::npos) << error(t);
  std::string u = kQuirky;
  u.replace(u.find(" m\t"), 3, " furlong\t");
  EXPECT_NE(error(u).find("unknown Units 'furlong'"), std::string::npos);
  EXPECT_NE(error(std::string(kQuirky).substr(0, 120)).find("bad.trc: "), std::string::npos);
}

TEST(Trc, RealFilesLoad) {
  struct Case {
    const char* file;
    int markers, frames;
    double rate;
  };
  for (const Case& k : {Case{"opensim-models/Rajagopal_motion_capture_walk.trc", 41, 238, 100.0},
                        Case{"opensim-models/Gait2354_subject01_walk1.trc", 41, 151, 60.0},
                        Case{"opensim-models/Hamner_subject02_running.trc", 41, 600, 60.0},
                        Case{"btkdata/MOTEK_T.trc", 41, 89, 30.0},
                        Case{"btkdata/MOTEK_ballet_reduced.trc", 41, 100, 30.0},
                        Case{"mouse-mocap-oist/MOS1aD_S2_M5_MC2_T2_TRM_5MMIN_E.trc", 11, 10500, 300.0}}) {
    const std::string path = testing::RealFile(k.file);
    FBM_REQUIRE_REAL_FILE(path);
    const Capture c = ReadTrc(path);
    EXPECT_EQ(c.NumMarkers(), k.markers) << k.file;
    EXPECT_EQ(c.NumFrames(), k.frames) << k.file;
    EXPECT_DOUBLE_EQ(c.rate_hz, k.rate) << k.file;
  }
  const std::string mouse = testing::RealFile("mouse-mocap-oist/MOS1aD_S2_M5_MC2_T2_TRM_5MMIN_E.trc");
  const Capture m = ReadTrc(mouse);
  const double valid = static_cast<double>(m.points.NumValidSamples()) / (11.0 * 10500.0);
  EXPECT_NEAR(valid, 0.7911, 5e-5);  // PROVENANCE.md
}

}  // namespace
}  // namespace fbm
