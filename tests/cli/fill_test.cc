// fbm fill as a user meets it: the filled C3D marks what it filled (residual word 0), its report
// lists the runs, measured samples keep their residuals, bad input is one line and exit 2.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "fbm/io/capture_io.h"
#include "fbm/io/file.h"
#include "tests/cli/run_fbm.h"
#include "tests/support/test_data.h"

namespace fbm {
namespace {

using testing::RunFbm;
using testing::RunResult;

TEST(CliFill, FillsMarksAndReports) {
  const std::string dir = testing::TempPath("fill_chain");
  ASSERT_EQ(RunFbm("synth -o " + dir + " --body chain --chain-segments 3 --chain-markers 4 --motion rom --seconds 10 --noise 0.3 --seed 5").exit_code, 0);
  Capture cap = ReadCapture(dir + "/chain_rom.c3d");
  const Capture complete = cap;
  for (int f = 300; f < 360; ++f) cap.points.SetMissing(5, f);
  const std::string gapped = dir + "/gapped.c3d", model = dir + "/model.json", out = dir + "/filled.c3d";
  WriteCapture(cap, gapped);
  ASSERT_EQ(RunFbm("infer " + gapped + " --method auto -o " + model).exit_code, 0);
  const RunResult r = RunFbm("fill " + gapped + " " + model + " -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("wrote " + out + " (60 samples filled, 0 left missing)"), std::string::npos) << r.out;
  const Capture filled = ReadCapture(out);
  ASSERT_TRUE(filled.HasQuality());
  for (int f = 0; f < filled.NumFrames(); ++f) {
    ASSERT_TRUE(filled.points.IsValid(5, f)) << f;
    const std::size_t i = static_cast<std::size_t>(5) * filled.NumFrames() + f;
    if (f >= 300 && f < 360) {
      EXPECT_EQ(filled.residual_steps[i], 0) << f;  // "interpolated, filtered or otherwise modified"
      EXPECT_EQ(filled.camera_masks[i], 0) << f;
      EXPECT_LT((filled.points.Position(5, f) - complete.points.Position(5, f)).norm(), 2.0) << f;
    } else {
      EXPECT_GT(filled.residual_steps[i], 0) << f;  // measured
      EXPECT_EQ(filled.points.Position(5, f), cap.points.Position(5, f)) << f;
    }
  }
  const auto report = ReadFileBytes(out + ".fills.csv");
  const std::string text(report.begin(), report.end());
  EXPECT_EQ(text.substr(0, text.find('\n')), "marker,first_frame,last_frame,frames,method");
  EXPECT_NE(text.find(cap.labels[5] + ",301,360,60,"), std::string::npos) << text;  // frames as the file counts them

  // TRC output, and the report where asked.
  const RunResult trc = RunFbm("fill " + gapped + " " + model + " -o " + dir + "/filled.trc --report " + dir + "/runs.csv");
  ASSERT_EQ(trc.exit_code, 0) << trc.out;
  EXPECT_TRUE(std::filesystem::exists(dir + "/runs.csv"));
  EXPECT_EQ(ReadCapture(dir + "/filled.trc").points.NumValid(5), cap.NumFrames());

  // Bad input: one line, exit 2, nothing written.
  const std::string never = dir + "/never.c3d";
  for (const std::string& args : {gapped + " " + gapped + " -o " + never, gapped + " " + model + " -o " + never + " --min-donors 2",
                                  gapped + " " + model + " -o " + never + " --max-gap -1", gapped + " " + model + " -o " + gapped}) {
    const RunResult bad = RunFbm("fill " + args);
    EXPECT_EQ(bad.exit_code, 2) << args << "\n" << bad.out;
    EXPECT_EQ(std::count(bad.out.begin(), bad.out.end(), '\n'), 1) << bad.out;
    EXPECT_FALSE(std::filesystem::exists(never)) << args;
    EXPECT_FALSE(std::filesystem::exists(never + ".fills.csv")) << args;
  }
}

}  // namespace
}  // namespace fbm
