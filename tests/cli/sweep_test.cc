// fbm sweep and fbm sweep merge, run as a user would: the shipped smoke spec whole, with
// --jobs 2, as 3 shards and killed-then-resumed gives the same merged table; a line is what the
// command line gives for its task; bad specs and reruns are refused with one line.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/cli/run_fbm.h"

namespace fbm {
namespace {

namespace fs = std::filesystem;
using testing::RunFbm;

const std::string kSmoke = std::string(FBM_SOURCE_DIR) + "/experiments/sweeps/smoke.json";

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The lines of a task file without their timings, by task id.
std::map<long, std::string> LinesWithoutTimings(const std::string& path) {
  std::map<long, std::string> out;
  std::istringstream in(Read(path));
  for (std::string line; std::getline(in, line);) {
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(line);
    j.erase("timings");
    out[j["task"].get<long>()] = j.dump();
  }
  return out;
}

class SweepTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fbm_sweep_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  // Runs the smoke sweep into OUT with ARGS, merges it, returns the merged table.
  std::string SweepAndMerge(const std::string& out, const std::string& args) {
    const auto r = RunFbm("sweep " + kSmoke + " --out " + Path(out) + " " + args);
    EXPECT_EQ(r.exit_code, 0) << r.out;
    return Merge(out);
  }
  std::string Merge(const std::string& out) {
    const auto m = RunFbm("sweep merge " + Path(out) + " -o " + Path(out + ".csv") + " --pair-by method");
    EXPECT_EQ(m.exit_code, 0) << m.out;
    return Read(Path(out + ".csv")) + Read(Path(out + "_paired.csv"));
  }
  fs::path dir_;
};

TEST_F(SweepTest, SameTableWholeWithJobsInShardsAndResumed) {
  const std::string whole = SweepAndMerge("whole", "");
  ASSERT_FALSE(whole.empty());
  // 2 bodies x 2 methods x 2 s = 8 cells of 3 seeds, and 4 comparisons x 6 scores.
  EXPECT_EQ(std::count(whole.begin(), whole.end(), '\n'), 1 + 8 + 1 + 4 * 6);
  EXPECT_EQ(SweepAndMerge("jobs", "--jobs 2"), whole);
  for (int i = 1; i <= 3; ++i) {
    const auto r = RunFbm("sweep " + kSmoke + " --out " + Path("shards") + " --shard " + std::to_string(i) + "/3");
    ASSERT_EQ(r.exit_code, 0) << r.out;
  }
  EXPECT_EQ(Merge("shards"), whole);
  // The same lines, apart from timings, in every way of running it.
  const auto lines = LinesWithoutTimings(Path("whole/tasks-1-of-1.jsonl"));
  EXPECT_EQ(lines.size(), 24u);
  EXPECT_EQ(LinesWithoutTimings(Path("jobs/tasks-1-of-1.jsonl")), lines);
  std::map<long, std::string> sharded;
  for (int i = 1; i <= 3; ++i) {
    const auto part = LinesWithoutTimings(Path("shards/tasks-" + std::to_string(i) + "-of-3.jsonl"));
    sharded.insert(part.begin(), part.end());
  }
  EXPECT_EQ(sharded, lines);

  // A run killed mid-line: the file ends in half a line. --resume cuts it and runs what is left.
  fs::create_directories(Path("killed"));
  fs::copy_file(Path("whole/spec.json"), Path("killed/spec.json"));
  const std::string text = Read(Path("whole/tasks-1-of-1.jsonl"));
  std::size_t cut = 0;
  for (int k = 0; k < 9; ++k) cut = text.find('\n', cut) + 1;  // nine whole lines
  {
    std::ofstream out(Path("killed/tasks-1-of-1.jsonl"), std::ios::binary);
    out << text.substr(0, cut + 40);  // and 40 bytes of the tenth
  }
  // Merging the torn file reads the nine lines and ignores the torn one.
  const auto partial = RunFbm("sweep merge " + Path("killed") + " -o " + Path("partial.csv"));
  EXPECT_EQ(partial.exit_code, 0) << partial.out;
  EXPECT_NE(partial.out.find("15 tasks missing"), std::string::npos) << partial.out;
  const auto again = RunFbm("sweep " + kSmoke + " --out " + Path("killed"));
  EXPECT_EQ(again.exit_code, 2) << again.out;
  EXPECT_NE(again.out.find("--resume"), std::string::npos) << again.out;
  const auto resumed = RunFbm("sweep " + kSmoke + " --out " + Path("killed") + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out;
  EXPECT_NE(resumed.out.find("15 tasks of 24"), std::string::npos) << resumed.out;
  EXPECT_EQ(LinesWithoutTimings(Path("killed/tasks-1-of-1.jsonl")), lines);
  EXPECT_EQ(Merge("killed"), whole);
  // Resuming a finished sweep runs nothing.
  const auto done = RunFbm("sweep " + kSmoke + " --out " + Path("killed") + " --resume");
  EXPECT_NE(done.out.find("0 tasks of 24"), std::string::npos) << done.out;
}

TEST_F(SweepTest, ALineIsWhatTheCommandLineGives) {
  const auto r = RunFbm("sweep " + kSmoke + " --out " + Path("one") + " --shard 6/12");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  std::istringstream in(Read(Path("one/tasks-6-of-12.jsonl")));
  std::string line;
  int checked = 0;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    std::string synth_args, infer_args;
    for (const auto& a : j["synth_args"]) synth_args += " " + a.get<std::string>();
    for (const auto& a : j["infer_args"]) infer_args += " " + a.get<std::string>();
    const std::string d = Path("cap" + std::to_string(checked));
    ASSERT_EQ(RunFbm("synth" + synth_args + " -o " + d + " --name c").exit_code, 0);
    ASSERT_EQ(RunFbm("infer " + d + "/c.c3d" + infer_args + " -o " + d + "/m.json").exit_code, 0);
    const auto score = RunFbm("score " + d + "/m.json " + d + "/truth.json --json");
    ASSERT_EQ(score.exit_code, 0) << score.out;
    const auto s = nlohmann::json::parse(score.out.substr(score.out.find('{')));
    EXPECT_DOUBLE_EQ(s["adjusted_rand_index"].get<double>(), j["scores"]["ari"].get<double>()) << line;
    EXPECT_DOUBLE_EQ(s["edges"]["f1"].get<double>(), j["scores"]["edge_f1"].get<double>()) << line;
    ++checked;
  }
  EXPECT_EQ(checked, 4);  // capture 5: human, seed 3, both methods at both s
}

TEST_F(SweepTest, BadSpecsAreOneLineAndExitTwo) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{\"seeds\": 2, \"axes\": [{\"name\": \"bogus\", \"values\": [1]}]}", "'bogus' is not an option of fbm synth or fbm infer"},
      {"{\"seeds\": 2, \"axes\": [{\"name\": \"seed\", \"values\": [1, 2]}]}", "\"seeds\""},
      {"{\"seeds\": 2, \"axes\": [{\"name\": \"method\", \"values\": [\"paper\", \"magic\"]}]}", "--method: expected paper or auto"},
      {"{\"seeds\": 2, \"axes\": [{\"name\": \"noise\", \"values\": [\"loud\"]}]}", "--noise"},
      {"{\"seeds\": 2, \"axes\": [{\"name\": \"no-anthropometry\", \"values\": [1]}]}", "is a flag"},
      {"{\"seeds\": 2, \"axes\": [{\"name\": \"s\", \"values\": [1, 1]}]}", "twice"},
      {"{\"seeds\": 0}", "\"seeds\""},
      {"{\"seeds\": 2, \"extra\": 1}", "unknown key 'extra'"},
      {"[1, 2", "not valid JSON"},
  };
  int k = 0;
  for (const auto& [text, message] : cases) {
    const std::string spec = Path("bad" + std::to_string(k++) + ".json");
    std::ofstream(spec) << text;
    const auto r = RunFbm("sweep " + spec + " --out " + Path("bad_out"));
    EXPECT_EQ(r.exit_code, 2) << text << "\n" << r.out;
    EXPECT_NE(r.out.find(spec), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(message), std::string::npos) << text << "\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_FALSE(fs::exists(Path("bad_out/tasks-1-of-1.jsonl")));
  }
  // Another spec into a folder that holds one.
  ASSERT_EQ(RunFbm("sweep " + kSmoke + " --out " + Path("a") + " --shard 12/12").exit_code, 0);
  const std::string other = Path("other.json");
  std::ofstream(other) << "{\"seeds\": 1, \"synth\": {\"seconds\": 10}}";
  const auto r = RunFbm("sweep " + other + " --out " + Path("a"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("another spec"), std::string::npos) << r.out;
  // Merge: an axis that is not there, a folder without lines.
  EXPECT_EQ(RunFbm("sweep merge " + Path("a") + " -o " + Path("t.csv") + " --pair-by nothing").exit_code, 2);
  fs::create_directories(Path("empty"));
  fs::copy_file(Path("a/spec.json"), Path("empty/spec.json"));
  const auto e = RunFbm("sweep merge " + Path("empty") + " -o " + Path("t.csv"));
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_NE(e.out.find("no tasks-"), std::string::npos) << e.out;
}

TEST_F(SweepTest, PairedTableHolmIsNoSmallerThanTheRawP) {
  SweepAndMerge("p", "");
  std::istringstream in(Read(Path("p_paired.csv")));
  std::string line;
  std::getline(in, line);
  ASSERT_EQ(line, "body,method,s,reference,score,n_pairs,mean_difference,ci_low,ci_high,median_difference,wilcoxon_statistic,nonzero,p_value,exact_p,p_holm");
  int rows = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    ASSERT_EQ(f.size(), 15u) << line;
    EXPECT_EQ(f[1], "auto");
    EXPECT_EQ(f[3], "paper");
    EXPECT_EQ(f[5], "3");
    EXPECT_GE(std::stod(f[14]), std::stod(f[12]) - 1e-12) << line;
    if (!f[7].empty()) {
      EXPECT_LE(std::stod(f[7]), std::stod(f[6]) + 1e-12) << line;
      EXPECT_GE(std::stod(f[8]), std::stod(f[6]) - 1e-12) << line;
    }
    ++rows;
  }
  EXPECT_EQ(rows, 24);
}

}  // namespace
}  // namespace fbm
