#include "fbm/io/tsv.h"

#include <gtest/gtest.h>

#include "fbm/core/error.h"
#include "tests/support/test_data.h"

namespace fbm {
namespace {

const char* kHeader =
    "NO_OF_FRAMES\t3\nNO_OF_CAMERAS\t8\nNO_OF_MARKERS\t2\nFREQUENCY\t60\nNO_OF_ANALOG\t0\n"
    "DESCRIPTION\t--\nDATA_INCLUDED\t3D\nMARKER_NAMES\tHead\tToe\n";

TEST(Tsv, ReadsPlainRowsAndZeroGaps) {
  const std::string t = std::string(kHeader) +
                        "1.0\t2.0\t3.0\t4.0\t5.0\t6.0\n"
                        "0.000\t0.000\t0.000\t4.5\t5.5\t6.5\n"
                        "1.5\t2.5\t3.5\t\t\t\n";
  const Capture c = ParseTsv(t, "a.tsv");
  ASSERT_EQ(c.labels, (std::vector<std::string>{"Head", "Toe"}));
  ASSERT_EQ(c.NumFrames(), 3);
  EXPECT_EQ(c.rate_hz, 60.0);
  EXPECT_EQ(c.points.Position(1, 0), Eigen::Vector3d(4, 5, 6));
  EXPECT_FALSE(c.points.IsValid(0, 1));  // 0,0,0 is a gap by default
  EXPECT_FALSE(c.points.IsValid(1, 2));
  ReadOptions keep;
  keep.zero_is_missing = false;
  EXPECT_TRUE(ParseTsv(t, "a.tsv", keep).points.IsValid(0, 1));
}

// What fbm writes reads back as it was: labels, rate, first frame, gaps and every float.
TEST(Tsv, RoundTripKeepsEveryFloat) {
  Capture cap = testing::MakeAnyFloatCapture();
  cap.rate_hz = 148.5;
  cap.first_frame = 17;
  const Capture back = ParseTsv(EncodeTsv(cap), "x.tsv");
  ASSERT_EQ(back.labels, cap.labels);
  EXPECT_EQ(back.rate_hz, cap.rate_hz);
  EXPECT_EQ(back.first_frame, cap.first_frame);
  ASSERT_EQ(back.NumFrames(), cap.NumFrames());
  for (int m = 0; m < cap.NumMarkers(); ++m) {
    for (int f = 0; f < cap.NumFrames(); ++f) {
      ASSERT_EQ(back.points.IsValid(m, f), cap.points.IsValid(m, f));
      if (cap.points.IsValid(m, f)) {
        ASSERT_EQ(back.points.Position(m, f), cap.points.Position(m, f)) << m << " " << f;
      }
    }
  }
  cap.labels[0] = "a\tb";
  EXPECT_THROW(EncodeTsv(cap), Error);
}

TEST(Tsv, ReadsFrameAndTimeColumns) {
  const std::string t = std::string(kHeader) +
                        "Frame\tTime\tHead X\tHead Y\tHead Z\tToe X\tToe Y\tToe Z\n"
                        "10\t0.000\t1\t2\t3\t4\t5\t6\n"
                        "11\t0.017\t1\t2\t3\t4\t5\t6\n"
                        "12\t0.033\t1\t2\t3\t4\t5\t6\n";
  const Capture c = ParseTsv(t, "b.tsv");
  EXPECT_EQ(c.first_frame, 10);
  EXPECT_EQ(c.points.Position(0, 2), Eigen::Vector3d(1, 2, 3));
  const std::string u = std::string(kHeader) + "1\t0.0\t1\t2\t3\t4\t5\t6\n";
  EXPECT_EQ(ParseTsv(u, "c.tsv").points.Position(1, 0), Eigen::Vector3d(4, 5, 6));
}

TEST(Tsv, Errors) {
  auto error = [](const std::string& text) {
    try {
      ParseTsv(text, "bad.tsv");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error(""), "bad.tsv: empty file");
  EXPECT_NE(error("1\t2\t3\n").find("no MARKER_NAMES"), std::string::npos);
  EXPECT_NE(error("MARKER_NAMES\tA\n1\t2\t3\n").find("FREQUENCY"), std::string::npos);
  EXPECT_NE(error(std::string(kHeader) + "1\tx\t3\t4\t5\t6\n").find("'x' is not a number"), std::string::npos);
  EXPECT_NE(error(kHeader).find("no data rows"), std::string::npos);
}

TEST(Tsv, RealFilesLoad) {
  for (auto [file, frames] : {std::pair{"mocaptoolbox/dance1.tsv", 1500}, std::pair{"mocaptoolbox/walk2.tsv", 401}}) {
    const std::string path = testing::RealFile(file);
    FBM_REQUIRE_REAL_FILE(path);
    const Capture c = ReadTsv(path);
    EXPECT_EQ(c.NumMarkers(), 28);
    EXPECT_EQ(c.NumFrames(), frames);
    EXPECT_EQ(c.rate_hz, 60.0);
    EXPECT_EQ(c.points.NumValidSamples(), 28LL * frames);  // PROVENANCE.md: no missing samples
    EXPECT_EQ(c.labels.front(), "Head_FL");
  }
}

}  // namespace
}  // namespace fbm
