// fbm check as a user meets it: a synthetic capture with a known label swap and a jump put in,
// the table and the JSON name them with the file's frame numbers, a clean capture gives none,
// bad input is one line and exit 2.
#include <algorithm>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "fbm/io/capture_io.h"
#include "fbm/io/file.h"
#include "tests/cli/run_fbm.h"
#include "tests/support/test_data.h"

namespace fbm {
namespace {

using testing::RunFbm;
using testing::RunResult;

TEST(CliCheck, NamesASwapAndAJumpAndNothingOnACleanCapture) {
  const std::string dir = testing::TempPath("check_chain");
  ASSERT_EQ(RunFbm("synth -o " + dir + " --body chain --chain-segments 3 --chain-markers 4 --motion rom --seconds 10 --noise 0.3 --seed 5").exit_code, 0);
  const std::string clean = dir + "/chain_rom.c3d", model = dir + "/model.json";
  ASSERT_EQ(RunFbm("infer " + clean + " --method auto -o " + model).exit_code, 0);
  const RunResult none = RunFbm("check " + clean + " " + model);
  ASSERT_EQ(none.exit_code, 0) << none.out;
  EXPECT_NE(none.out.find("0 finding(s)"), std::string::npos) << none.out;

  Capture cap = ReadCapture(clean);
  for (int f = 200; f < 260; ++f) {  // markers 1 and 9 (segments 0 and 2) exchange labels
    const Eigen::Vector3d a = cap.points.Position(1, f), b = cap.points.Position(9, f);
    cap.points.SetPosition(1, f, b);
    cap.points.SetPosition(9, f, a);
  }
  for (int f = 500; f < 580; ++f) cap.points.SetPosition(6, f, cap.points.Position(6, f) + Eigen::Vector3d(0, 0, 90));
  const std::string bad = dir + "/artefacts.c3d", json = dir + "/check.json";
  WriteCapture(cap, bad);
  const RunResult table = RunFbm("check " + bad + " " + model + " -o " + json);
  ASSERT_EQ(table.exit_code, 0) << table.out;
  EXPECT_NE(table.out.find("2 finding(s): 1 swap, 1 jump"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find(cap.labels[1] + "<->" + cap.labels[9]), std::string::npos) << table.out;
  const auto bytes = ReadFileBytes(json);
  const nlohmann::json js = nlohmann::json::parse(std::string(bytes.begin(), bytes.end()));
  EXPECT_EQ(js["schema"], "fbm-check");
  ASSERT_EQ(js["findings"].size(), 2u);
  EXPECT_EQ(js["findings"][0]["kind"], "swap");
  EXPECT_EQ(js["findings"][0]["first_frame_number"], 201);  // the file counts frames from 1
  EXPECT_EQ(js["findings"][0]["last_frame_number"], 260);
  EXPECT_EQ(js["findings"][1]["kind"], "jump");
  EXPECT_EQ(js["findings"][1]["markers"][0], cap.labels[6]);
  EXPECT_EQ(js["findings"][1]["first_frame"], 500);
  EXPECT_EQ(js["findings"][1]["last_frame"], 579);
  // --json prints the same document.
  const RunResult printed = RunFbm("check " + bad + " " + model + " --json");
  ASSERT_EQ(printed.exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(printed.out.substr(printed.out.find('{')))["findings"], js["findings"]);

  // Bad input: one line, exit 2, nothing written.
  const std::string never = dir + "/never.json";
  for (const std::string& args : {bad + " " + bad + " -o " + never, bad + " " + model + " -o " + never + " --z-limit 0",
                                  bad + " " + model + " -o " + never + " --spike-frames 0", dir + "/missing.c3d " + model + " -o " + never,
                                  bad + " " + model + " -o " + bad}) {
    const RunResult r = RunFbm("check " + args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_FALSE(std::filesystem::exists(never)) << args;
  }
}

}  // namespace
}  // namespace fbm
