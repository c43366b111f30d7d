#pragma once
// The sweep specification of `fbm sweep` (README "fbm sweep"): fixed options of `fbm synth` and
// `fbm infer`, axes whose values are swept, and seeds. The product of the axes and the seeds is
// the task list, in a stable order: the synth axes in spec order (the last varying fastest), then
// the seed, then the infer axes; a task's id is its index in that order. Each (synth values,
// seed) is one capture, synthesized once and shared by that capture's tasks.
//
//   {"seeds": {"first": 1, "count": 50},            // or a list [1, 2, 3]
//    "synth": {"artefacts": "demo", "seconds": 30},  // any `fbm synth` option, fixed
//    "infer": {"gmm": "bic"},                        // any `fbm infer` option, fixed
//    "axes": [{"name": "body", "values": ["human", "dog"]},
//             {"name": "method", "values": ["paper", "auto"]},
//             {"name": "s-distance", "values": [0.5, 1, 1.5]}]}
//
// Names are the command-line options without "--"; a name both commands have must be prefixed
// "synth." or "infer." (only `seed`: the synth seed is the spec's `seeds`, the mixture seed
// `infer.seed`). Flags take true or false. `artefacts` ("demo" or "none") starts the synth
// options from the artefacts of `fbm demo`.

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/fbm/infer_options.h"
#include "fbm/synth/synthesize.h"

namespace fbm::cli {

struct SweepAxis {
  std::string name;    // as in the spec
  bool synth = false;  // an option of fbm synth (else fbm infer)
  std::string option;  // without "--"
  bool flag = false;
  std::vector<nlohmann::ordered_json> values;
};

struct SweepSpec {
  std::string file;
  nlohmann::ordered_json json;  // as read
  std::vector<std::uint64_t> seeds;
  std::vector<std::string> synth_fixed, infer_fixed;  // argument lists of the fixed options
  std::vector<SweepAxis> axes;
  std::vector<int> synth_axes, infer_axes;  // indices into axes
  long num_synth_combinations = 1, num_infer_combinations = 1;

  long NumCaptures() const { return num_synth_combinations * static_cast<long>(seeds.size()); }
  long NumTasks() const { return NumCaptures() * num_infer_combinations; }
};

struct SweepTask {
  long id = 0, capture = 0;
  std::uint64_t seed = 0;
  std::vector<int> level;  // per axis, the index of its value
};

// Throws fbm::Error naming `file` and the offending entry; every task's options are checked.
SweepSpec ParseSweepSpec(const std::string& text, const std::string& file);
SweepSpec ReadSweepSpec(const std::string& path);

SweepTask TaskOf(const SweepSpec& spec, long id);

// The arguments of `fbm synth` / `fbm infer` a task runs with (--name=value), in spec order.
std::vector<std::string> SynthArguments(const SweepSpec& spec, const SweepTask& task);
std::vector<std::string> InferArguments(const SweepSpec& spec, const SweepTask& task);

// Those arguments parsed as the commands parse them.
synth::SynthOptions SynthOptionsOf(const SweepSpec& spec, const SweepTask& task);
InferArgs InferArgsOf(const SweepSpec& spec, const SweepTask& task);

// The task's values by axis, in spec order.
nlohmann::ordered_json TaskInputs(const SweepSpec& spec, const SweepTask& task);

// The whole lines of a tasks-*.jsonl text (the bytes after its last newline, a torn line, are
// not read), each as `fn(where, id, line)` with where = "PATH:LINE"; empty lines are skipped.
// fbm::Error naming the line for one that is not a task line, or whose task is not among the
// spec's `num_tasks` (named `spec_name` in the message).
void ForEachTaskLine(std::string_view text, const std::string& path, long num_tasks, const std::string& spec_name,
                     const std::function<void(const std::string& where, long id, const nlohmann::json& line)>& fn);

}  // namespace fbm::cli
