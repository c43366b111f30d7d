#include "fbm/io/csv_writer.h"

#include <gtest/gtest.h>

#include "fbm/io/internal/text.h"

namespace fbm {
namespace {

TEST(Csv, HeaderRowsAndEmptyCellsForGaps) {
  Capture c;
  c.labels = {"A", "B"};
  c.rate_hz = 10;
  c.first_frame = 5;
  c.points = Trajectories(2, 2);
  c.points.SetPosition(0, 0, {1, 2, 3});
  c.points.SetPosition(1, 1, {-4, 5.5, 6});
  const std::string text = EncodeCsv(c);
  const auto lines = internal::Lines(text);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "frame,time,A_X,A_Y,A_Z,B_X,B_Y,B_Z");
  EXPECT_EQ(lines[1], "5,0.000000,1,2,3,,,");
  EXPECT_EQ(lines[2], "6,0.100000,,,,-4,5.5,6");
}

}  // namespace
}  // namespace fbm
