// Inputs real files carry that must never abort fbm: labels that are not UTF-8 (Latin-1 from
// Windows acquisition software) and coordinates beyond float range.
#include <gtest/gtest.h>

#include "fbm/core/error.h"
#include "fbm/io/c3d_reader.h"
#include "fbm/io/csv_writer.h"
#include "fbm/io/model_io.h"
#include "fbm/io/c3d_writer.h"
#include "fbm/io/internal/text.h"
#include "fbm/io/trc.h"
#include "fbm/io/tsv.h"
#include "tests/support/test_data.h"

namespace fbm {
namespace {

bool HasWarning(const Capture& c, const std::string& part) {
  for (const auto& w : c.source.warnings) {
    if (w.find(part) != std::string::npos) return true;
  }
  return false;
}

TEST(HostileInput, Utf8Validation) {
  EXPECT_TRUE(internal::IsUtf8("RKNE"));
  EXPECT_TRUE(internal::IsUtf8("\xC3\x89paule"));        // É
  EXPECT_TRUE(internal::IsUtf8("\xE2\x82\xAC"));         // €
  EXPECT_TRUE(internal::IsUtf8("\xF0\x9F\x98\x80"));     // U+1F600
  EXPECT_FALSE(internal::IsUtf8("\xC9paule"));           // Latin-1 É
  EXPECT_FALSE(internal::IsUtf8("\xC3"));                // truncated
  EXPECT_FALSE(internal::IsUtf8("\xC0\xAF"));            // overlong '/'
  EXPECT_FALSE(internal::IsUtf8("\xED\xA0\x80"));        // a surrogate
  EXPECT_FALSE(internal::IsUtf8("\xF4\x90\x80\x80"));    // beyond U+10FFFF
  EXPECT_FALSE(internal::IsUtf8("\xFF"));
  EXPECT_EQ(internal::Latin1ToUtf8("\xC9paule \xE9"), "\xC3\x89paule \xC3\xA9");
  EXPECT_EQ(internal::TextAsUtf8("\xC3\x89paule"), "\xC3\x89paule");  // UTF-8 stays as it is
}

// A C3D and a TRC with a Latin-1 label read as UTF-8 with a warning, and round-trip as such.
TEST(HostileInput, Latin1LabelsReadAsUtf8AndRoundTrip) {
  Capture cap = testing::MakeRandomCapture({.num_markers = 3, .num_frames = 40, .seed = 3});
  cap.labels = {"\xC9paule", "Genou", "Cheville"};
  const std::string utf8 = "\xC3\x89paule";
  const std::string path = testing::TempPath("latin1.c3d");
  WriteC3d(cap, path);
  const Capture c3d = ReadC3d(path);
  EXPECT_EQ(c3d.labels[0], utf8);
  EXPECT_TRUE(HasWarning(c3d, "not UTF-8")) << c3d.source.warnings.size();
  WriteC3d(c3d, path);
  const Capture again = ReadC3d(path);
  EXPECT_EQ(again.labels[0], utf8);
  EXPECT_FALSE(HasWarning(again, "not UTF-8"));
  const Capture trc = ParseTrc(EncodeTrc(cap, "x.trc"), "x.trc");
  EXPECT_EQ(trc.labels[0], utf8);
  EXPECT_EQ(ParseTrc(EncodeTrc(trc, "x.trc"), "x.trc").labels[0], utf8);
}

// A coordinate beyond float range is a gap, counted in a warning, in every text format.
TEST(HostileInput, CoordinatesBeyondFloatRangeAreGaps) {
  const std::string trc =
      "PathFileType\t4\t(X/Y/Z)\tx.trc\n"
      "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n"
      "100\t100\t2\t1\tm\t100\t1\t2\n"
      "Frame#\tTime\tA\t\t\n\t\tX1\tY1\tZ1\n\n"
      "1\t0\t1\t2\t3\n"
      "2\t0.01\t1e36\t2\t3\n";  // 1e39 mm
  const Capture t = ParseTrc(trc, "x.trc");
  EXPECT_TRUE(t.points.IsValid(0, 0));
  EXPECT_FALSE(t.points.IsValid(0, 1));
  EXPECT_TRUE(HasWarning(t, "beyond float range"));
  const std::string tsv = "NO_OF_FRAMES\t2\nNO_OF_MARKERS\t1\nFREQUENCY\t100\nMARKER_NAMES\tA\n1\t2\t3\n1e39\t2\t3\n";
  const Capture q = ParseTsv(tsv, "x.tsv");
  EXPECT_TRUE(q.points.IsValid(0, 0));
  EXPECT_FALSE(q.points.IsValid(0, 1));
  EXPECT_TRUE(HasWarning(q, "beyond float range"));
}

// Labels with commas, quotes or line breaks are quoted in CSV headers (RFC 4180); TRC and TSV,
// tab-separated, refuse a label with a tab or a line break instead of writing a broken file.
TEST(HostileInput, LabelsAreEscapedOrRefused) {
  EXPECT_EQ(internal::CsvField("RKNE"), "RKNE");
  EXPECT_EQ(internal::CsvField("a,b"), "\"a,b\"");
  EXPECT_EQ(internal::CsvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(internal::CsvField("two\nlines"), "\"two\nlines\"");
  Capture cap = testing::MakeRandomCapture({.num_markers = 2, .num_frames = 3, .seed = 4});
  cap.labels = {"L,1", "R\"2"};
  const std::string csv = EncodeCsv(cap);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "frame,time,\"L,1_X\",\"L,1_Y\",\"L,1_Z\",\"R\"\"2_X\",\"R\"\"2_Y\",\"R\"\"2_Z\"");
  const std::string matrix = EncodeLabelledMatrixCsv(cap.labels, Eigen::MatrixXd::Zero(2, 2));
  EXPECT_EQ(matrix.substr(0, matrix.find('\n')), ",\"L,1\",\"R\"\"2\"");
  cap.labels = {"ok", "tab\there"};
  EXPECT_THROW(EncodeTrc(cap, "x.trc"), Error);
  EXPECT_THROW(EncodeTsv(cap), Error);
}

}  // namespace
}  // namespace fbm
