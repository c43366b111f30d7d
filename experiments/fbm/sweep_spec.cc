#include "experiments/fbm/sweep_spec.h"

#include <algorithm>
#include <set>

#include "experiments/fbm/commands.h"
#include "fbm/core/error.h"
#include "fbm/io/file.h"
#include "fbm/io/internal/json_text.h"

namespace fbm::cli {
namespace {

using ordered_json = nlohmann::ordered_json;

constexpr long kMaxTasks = 10'000'000;

// The options a command declares, for looking names up.
struct OptionTable {
  CLI::App app;
  synth::SynthOptions synth;
  std::string motion;
  InferArgs infer;
  explicit OptionTable(bool is_synth) {
    if (is_synth) {
      AddSynthOptions(&app, &synth, &motion);
    } else {
      AddInferOptions(&app, &infer);
    }
  }
  const CLI::Option* Find(const std::string& name) const {
    if (name.empty() || name == "help" || name == "h") return nullptr;
    return app.get_option_no_throw("--" + name);
  }
};

const OptionTable& SynthTable() {
  static const OptionTable t(true);
  return t;
}
const OptionTable& InferTable() {
  static const OptionTable t(false);
  return t;
}

// Resolves `name` to (synth?, option, flag?).
SweepAxis Resolve(const std::string& name, const std::string& where) {
  SweepAxis a;
  a.name = name;
  std::string option = name;
  int side = 0;  // 1 synth, 2 infer, 0 either
  if (name.rfind("synth.", 0) == 0) side = 1, option = name.substr(6);
  if (name.rfind("infer.", 0) == 0) side = 2, option = name.substr(6);
  const CLI::Option* s = side != 2 ? SynthTable().Find(option) : nullptr;
  const CLI::Option* i = side != 1 ? InferTable().Find(option) : nullptr;
  if (option == "seed" && side != 2) {
    throw Error(where + ": '" + name + "': the captures' seeds are the spec's \"seeds\" (the mixture seed is infer.seed)");
  }
  if (s != nullptr && i != nullptr) throw Error(where + ": '" + name + "' is an option of both fbm synth and fbm infer: write synth." + option + " or infer." + option);
  if (s == nullptr && i == nullptr) throw Error(where + ": '" + name + "' is not an option of fbm synth or fbm infer");
  a.synth = s != nullptr;
  a.option = option;
  a.flag = (s != nullptr ? s : i)->get_expected_min() == 0;  // a flag takes no value
  return a;
}

// The argument for one value of an option ("" for a false flag).
std::string Argument(const SweepAxis& a, const ordered_json& v, const std::string& where) {
  if (a.flag) {
    if (!v.is_boolean()) throw Error(where + ": '" + a.name + "' is a flag: its values are true or false");
    return v.get<bool>() ? "--" + a.option : "";
  }
  if (v.is_string()) return "--" + a.option + "=" + v.get<std::string>();
  if (v.is_number()) return "--" + a.option + "=" + v.dump();
  throw Error(where + ": '" + a.name + "': a value must be a number or a string, got " + v.dump());
}

std::vector<std::string> FixedArguments(const ordered_json& j, bool synth, const std::string& where) {
  std::vector<std::string> out;
  if (j.is_null()) return out;
  if (!j.is_object()) throw Error(where + ": expected an object of options");
  for (const auto& [name, value] : j.items()) {
    SweepAxis a = Resolve(name, where);
    if (a.synth != synth) throw Error(where + ": '" + name + "' is not an option of fbm " + (synth ? "synth" : "infer"));
    const std::string arg = Argument(a, value, where);
    if (!arg.empty()) out.push_back(arg);
  }
  return out;
}

void ParseArguments(CLI::App* app, std::vector<std::string> args, const std::string& where) {
  std::reverse(args.begin(), args.end());  // CLI11 takes them last first
  try {
    app->parse(args);
  } catch (const CLI::ParseError& e) {
    throw Error(where + ": " + e.what());
  }
}

// Odometer over the axes `which` (the last fastest): the index of each axis for combination k.
void Decode(const SweepSpec& spec, const std::vector<int>& which, long k, std::vector<int>* level) {
  for (auto it = which.rbegin(); it != which.rend(); ++it) {
    const long n = static_cast<long>(spec.axes[*it].values.size());
    (*level)[*it] = static_cast<int>(k % n);
    k /= n;
  }
}

std::string TaskWhere(const SweepSpec& spec, const SweepTask& t) { return spec.file + ": task " + std::to_string(t.id); }

}  // namespace

SweepSpec ParseSweepSpec(const std::string& text, const std::string& file) {
  SweepSpec spec;
  spec.file = file;
  try {
    internal::ParseJsonText(text, file);  // the message for text that is not JSON, the depth limit
    spec.json = ordered_json::parse(text);  // keeping the spec's order
  } catch (const nlohmann::json::exception& e) {
    throw Error(file + ": " + e.what());
  }
  const ordered_json& j = spec.json;
  if (!j.is_object()) throw Error(file + ": a sweep spec is a JSON object");
  for (const auto& [key, value] : j.items()) {
    if (key != "seeds" && key != "synth" && key != "infer" && key != "axes" && key != "name" && key != "description") {
      throw Error(file + ": unknown key '" + key + "' (seeds, synth, infer, axes, name, description)");
    }
  }
  // Seeds.
  if (!j.contains("seeds")) throw Error(file + ": no \"seeds\"");
  const ordered_json& seeds = j["seeds"];
  if (seeds.is_number_unsigned() && seeds.get<std::uint64_t>() >= 1 && seeds.get<std::uint64_t>() <= 1'000'000) {
    for (std::uint64_t s = 1; s <= seeds.get<std::uint64_t>(); ++s) spec.seeds.push_back(s);
  } else if (seeds.is_object() && seeds.size() == 2 && seeds.contains("first") && seeds.contains("count") &&
             seeds["first"].is_number_unsigned() && seeds["count"].is_number_unsigned() &&
             seeds["count"].get<std::uint64_t>() >= 1 && seeds["count"].get<std::uint64_t>() <= 1'000'000) {
    const std::uint64_t first = seeds["first"], count = seeds["count"];
    for (std::uint64_t s = 0; s < count; ++s) spec.seeds.push_back(first + s);
  } else if (seeds.is_array() && !seeds.empty()) {
    std::set<std::uint64_t> seen;
    for (const auto& s : seeds) {
      if (!s.is_number_unsigned()) throw Error(file + ": \"seeds\": a seed is a non-negative integer, got " + s.dump());
      if (!seen.insert(s.get<std::uint64_t>()).second) throw Error(file + ": \"seeds\": " + s.dump() + " twice");
      spec.seeds.push_back(s);
    }
  } else {
    throw Error(file + ": \"seeds\": expected a count (1 to 1000000), a list of seeds, or {\"first\": F, \"count\": N}");
  }
  spec.synth_fixed = FixedArguments(j.value("synth", ordered_json()), true, file + ": \"synth\"");
  spec.infer_fixed = FixedArguments(j.value("infer", ordered_json()), false, file + ": \"infer\"");
  // Axes.
  if (j.contains("axes")) {
    if (!j["axes"].is_array()) throw Error(file + ": \"axes\": expected a list of {\"name\": ..., \"values\": [...]}");
    std::set<std::string> names;
    for (const auto& a : j["axes"]) {
      if (!a.is_object() || !a.contains("name") || !a["name"].is_string() || !a.contains("values") || !a["values"].is_array() ||
          a["values"].empty() || a.size() != 2) {
        throw Error(file + ": \"axes\": each axis is {\"name\": \"option\", \"values\": [at least one value]}, got " + a.dump());
      }
      const std::string where = file + ": axis '" + a["name"].get<std::string>() + "'";
      SweepAxis axis = Resolve(a["name"], where);
      if (!names.insert(axis.option + (axis.synth ? "/s" : "/i")).second) throw Error(where + ": named twice");
      std::set<std::string> values;
      for (const auto& v : a["values"]) {
        Argument(axis, v, where);  // checks the type
        if (!values.insert(v.dump()).second) throw Error(where + ": value " + v.dump() + " twice");
        axis.values.push_back(v);
      }
      spec.axes.push_back(std::move(axis));
    }
  }
  for (int k = 0; k < static_cast<int>(spec.axes.size()); ++k) {
    auto& which = spec.axes[k].synth ? spec.synth_axes : spec.infer_axes;
    auto& count = spec.axes[k].synth ? spec.num_synth_combinations : spec.num_infer_combinations;
    which.push_back(k);
    count *= static_cast<long>(spec.axes[k].values.size());
    if (count > kMaxTasks) throw Error(file + ": more than " + std::to_string(kMaxTasks) + " combinations");
  }
  if (spec.NumCaptures() > kMaxTasks || spec.NumTasks() > kMaxTasks) {
    throw Error(file + ": more than " + std::to_string(kMaxTasks) + " tasks");
  }
  // Every combination of options as the commands would take it (one seed is enough: seeds
  // change nothing the options are checked for).
  for (long c = 0; c < spec.num_synth_combinations; ++c) {
    const SweepTask t = TaskOf(spec, c * static_cast<long>(spec.seeds.size()) * spec.num_infer_combinations);
    const synth::SynthOptions o = SynthOptionsOf(spec, t);
    try {
      synth::NominalBody(o);  // a body file that cannot be read
    } catch (const Error& e) {
      throw Error(TaskWhere(spec, t) + ": " + e.what());
    }
  }
  for (long c = 0; c < spec.num_infer_combinations; ++c) {
    const SweepTask t = TaskOf(spec, c);
    try {
      InferOptionsFromArgs(InferArgsOf(spec, t));
    } catch (const Error& e) {
      throw Error(file + ": fbm infer " + [&] {
        std::string s;
        for (const auto& a : InferArguments(spec, t)) s += a + " ";
        return s;
      }() + ": " + e.what());
    }
  }
  return spec;
}

SweepSpec ReadSweepSpec(const std::string& path) {
  const MappedFile f(path);
  return ParseSweepSpec(std::string(f.text()), path);
}

SweepTask TaskOf(const SweepSpec& spec, long id) {
  SweepTask t;
  t.id = id;
  t.level.assign(spec.axes.size(), 0);
  const long infer = id % spec.num_infer_combinations;
  t.capture = id / spec.num_infer_combinations;
  const long seed = t.capture % static_cast<long>(spec.seeds.size());
  const long synth = t.capture / static_cast<long>(spec.seeds.size());
  t.seed = spec.seeds[static_cast<std::size_t>(seed)];
  Decode(spec, spec.synth_axes, synth, &t.level);
  Decode(spec, spec.infer_axes, infer, &t.level);
  return t;
}

namespace {

std::vector<std::string> Arguments(const SweepSpec& spec, const SweepTask& t, bool synth) {
  std::vector<std::string> out = synth ? spec.synth_fixed : spec.infer_fixed;
  for (int k : synth ? spec.synth_axes : spec.infer_axes) {
    const std::string a = Argument(spec.axes[k], spec.axes[k].values[t.level[k]], spec.file);
    if (!a.empty()) out.push_back(a);
  }
  if (synth) out.push_back("--seed=" + std::to_string(t.seed));
  return out;
}

}  // namespace

std::vector<std::string> SynthArguments(const SweepSpec& spec, const SweepTask& t) { return Arguments(spec, t, true); }
std::vector<std::string> InferArguments(const SweepSpec& spec, const SweepTask& t) { return Arguments(spec, t, false); }

synth::SynthOptions SynthOptionsOf(const SweepSpec& spec, const SweepTask& t) {
  CLI::App app;
  synth::SynthOptions o;
  std::string motion = "rom";
  AddSynthOptions(&app, &o, &motion);
  const std::string where = TaskWhere(spec, t) + ": fbm synth";
  ParseArguments(&app, SynthArguments(spec, t), where);
  try {
    ApplyMotion(motion, &o);
  } catch (const Error& e) {
    throw Error(where + ": " + e.what());
  }
  return o;
}

InferArgs InferArgsOf(const SweepSpec& spec, const SweepTask& t) {
  CLI::App app;
  InferArgs a;
  AddInferOptions(&app, &a);
  ParseArguments(&app, InferArguments(spec, t), TaskWhere(spec, t) + ": fbm infer");
  return a;
}

ordered_json TaskInputs(const SweepSpec& spec, const SweepTask& t) {
  ordered_json j = ordered_json::object();
  for (std::size_t k = 0; k < spec.axes.size(); ++k) j[spec.axes[k].name] = spec.axes[k].values[t.level[k]];
  return j;
}

void ForEachTaskLine(std::string_view text, const std::string& path, long num_tasks, const std::string& spec_name,
                     const std::function<void(const std::string& where, long id, const nlohmann::json& line)>& fn) {
  const std::size_t end = text.rfind('\n');
  const std::size_t whole = end == std::string_view::npos ? 0 : end + 1;
  std::size_t start = 0;
  for (int line = 1; start < whole; ++line) {
    const std::size_t nl = text.find('\n', start);
    const std::string_view l = text.substr(start, nl - start);
    start = nl + 1;
    if (l.empty()) continue;
    const std::string where = path + ":" + std::to_string(line);
    const nlohmann::json j = nlohmann::json::parse(l, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("task") || !j["task"].is_number_integer()) {
      throw Error(where + ": not a task line of fbm sweep");
    }
    const long id = j["task"];
    if (id < 0 || id >= num_tasks) throw Error(where + ": task " + std::to_string(id) + " is not in " + spec_name);
    fn(where, id, j);
  }
}

}  // namespace fbm::cli
