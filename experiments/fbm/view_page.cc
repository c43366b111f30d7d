// The page of `fbm view` (view_page.h): the scene as data, then the template filled in.
#include "experiments/fbm/view_page.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>

#include "experiments/fbm/commands.h"
#include "experiments/fbm/view_assets.h"
#include "fbm/core/error.h"
#include "fbm/joints/segment_poses.h"
#include "fbm/stats/pairwise_ranges.h"

namespace fbm::cli {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

std::string Base64(const void* data, std::size_t size) {
  static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < size; i += 3) {
    const unsigned v = (p[i] << 16) | (p[i + 1] << 8) | p[i + 2];
    out += kDigits[v >> 18];
    out += kDigits[(v >> 12) & 63];
    out += kDigits[(v >> 6) & 63];
    out += kDigits[v & 63];
  }
  if (i < size) {
    const unsigned v = (p[i] << 16) | (i + 1 < size ? p[i + 1] << 8 : 0);
    out += kDigits[v >> 18];
    out += kDigits[(v >> 12) & 63];
    out += i + 1 < size ? kDigits[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string Base64(std::string_view text) { return Base64(text.data(), text.size()); }

// JSON for a <script> block: '<' appears only inside strings, where \u003c means the same, so
// no "</script" or "<!--" can end or bend the block.
std::string JsonForScript(const nlohmann::json& j) {
  const std::string text = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == '<') {
      out += "\\u003c";
    } else {
      out += c;
    }
  }
  return out;
}

// A script's text goes into the page as it is when nothing in it can end or bend its <script>
// block ("</script", "<!--", case-insensitive; the parser would also turn a NUL or CR), else
// as base64.
bool SafeAsScriptText(std::string_view text) {
  std::string lower(text);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lower.find("</script") == std::string::npos && lower.find("<!--") == std::string::npos &&
         lower.find('\0') == std::string::npos && lower.find('\r') == std::string::npos;
}
std::string ScriptText(std::string_view text) { return SafeAsScriptText(text) ? std::string(text) : Base64(text); }
std::string ScriptEncoding(std::string_view text) { return SafeAsScriptText(text) ? "text" : "base64"; }

std::string HtmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// The template with every @@FBM_KEY@@ replaced, in one pass (an inserted value is never scanned).
std::string FillTemplate(std::string_view text, const std::map<std::string, std::string>& values) {
  std::string out;
  std::size_t at = 0;
  while (true) {
    const std::size_t open = text.find("@@FBM_", at);
    if (open == std::string_view::npos) break;
    const std::size_t close = text.find("@@", open + 6);
    FBM_CHECK(close != std::string_view::npos);
    const auto it = values.find(std::string(text.substr(open + 6, close - open - 6)));
    FBM_CHECK(it != values.end());
    out.append(text.substr(at, open - at));
    out += it->second;
    at = close + 2;
  }
  out.append(text.substr(at));
  return out;
}

nlohmann::json Finite(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

// The pairwise options the model recorded (fbm infer writes them all), defaults where absent.
PairwiseRangeOptions RangeOptionsOfModelUnchecked(const FbmModel& model) {
  PairwiseRangeOptions o;
  const nlohmann::json& j = model.options;
  if (!j.is_object()) return o;
  const auto pair = [&](const char* key, double* low, double* high) {
    const auto it = j.find(key);
    if (it != j.end() && it->is_array() && it->size() == 2 && (*it)[0].is_number() && (*it)[1].is_number()) {
      *low = (*it)[0].get<double>();
      *high = (*it)[1].get<double>();
    }
  };
  pair("distance_percentiles", &o.distance_low_percent, &o.distance_high_percent);
  pair("coherence_percentiles", &o.coherence_low_percent, &o.coherence_high_percent);
  if (j.value("cosine", std::string("product")) == "sum") o.cosine = CosineDenominator::kSumOfNorms;
  if (const auto it = j.find("gradient_lag_frames"); it != j.end() && it->is_number_integer()) {
    o.gradient_lag_frames = it->get<int>();
  }
  if (const auto it = j.find("quantile_method"); it != j.end() && it->is_string()) {
    if (const auto q = ParseQuantileMethod(it->get<std::string>())) o.quantile = *q;
  }
  if (const auto it = j.find("min_common_frames"); it != j.end() && it->is_number_integer()) {
    o.min_common_frames = it->get<int>();
  }
  std::string error;
  return o.IsValid(&error) ? o : PairwiseRangeOptions{};
}

// A joints.json vector [x, y, z] in mm; NaN for null or anything else.
Eigen::Vector3d VectorOf(const nlohmann::json& j) {
  Eigen::Vector3d v = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  if (j.is_array() && j.size() == 3 && j[0].is_number() && j[1].is_number() && j[2].is_number()) {
    v = {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
  }
  return v;
}

struct JointTrack {
  int child = 0, parent = -1;
  bool usable = false, flagged = false;
  std::string method, status, message;
  int best_candidate = -1;
  std::vector<float> world;  // 3 per page frame, NaN where the carrying segment has no pose
};

// Joint centres in world coordinates per page frame: the centre in the parent's segment frame
// carried by the parent's pose, else the centre in the child's frame by the child's pose, with
// the reference shape joints.json states (the poses are those `fbm joints` fitted).
std::vector<JointTrack> JointTracksUnchecked(const nlohmann::json& j, const FbmModel& model, const Trajectories& points,
                                    const std::vector<int>& page_frames, const std::string& name) {
  if (!j.is_object() || j.value("schema", std::string()) != "fbm-joints" || !j.contains("joints") ||
      !j["joints"].is_array() || !j.contains("groups") || !j["groups"].is_array()) {
    throw Error(name + ": not a joints.json of fbm joints (schema fbm-joints)");
  }
  const nlohmann::json& groups = j["groups"];
  if (groups.size() != model.groups.size()) {
    throw Error(name + ": " + std::to_string(groups.size()) + " groups, the model has " + std::to_string(model.groups.size()) +
                " (joints of another model?)");
  }
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const nlohmann::json& labels = groups[g].contains("markers") ? groups[g]["markers"] : nlohmann::json();
    bool same = labels.is_array() && labels.size() == model.groups[g].markers.size();
    for (std::size_t k = 0; same && k < labels.size(); ++k) {
      same = labels[k].is_string() &&
             labels[k].get<std::string>() == model.markers[static_cast<std::size_t>(model.groups[g].markers[k])];
    }
    if (!same) throw Error(name + ": group G" + std::to_string(g) + " has other markers than the model's (joints of another model?)");
  }
  SegmentPosesOptions pose_options;
  if (j.contains("options") && j["options"].is_object()) {
    const nlohmann::json& o = j["options"];
    if (o.value("reference_shape", std::string("static_frame")) == "mean") pose_options.reference = ReferenceShape::kMeanShape;
    if (o.contains("min_markers") && o["min_markers"].is_number_integer()) pose_options.min_markers = o["min_markers"].get<int>();
    if (o.contains("min_spread_mm") && o["min_spread_mm"].is_number()) pose_options.min_spread_mm = o["min_spread_mm"].get<double>();
    std::string error;
    if (!pose_options.IsValid(&error)) throw Error(name + ": " + error);
  }
  std::map<int, SegmentPoses> poses;
  const auto pose_of = [&](int g) -> const SegmentPoses& {
    auto it = poses.find(g);
    if (it == poses.end()) {
      it = poses.emplace(g, ComputeSegmentPoses(pose_options, points, model.groups[static_cast<std::size_t>(g)].markers,
                                                model.static_frame)).first;
    }
    return it->second;
  };
  const int num_groups = static_cast<int>(model.groups.size());
  std::vector<JointTrack> tracks;
  for (const nlohmann::json& l : j["joints"]) {
    if (!l.is_object() || !l.contains("child") || !l["child"].is_number_integer() || !l.contains("parent") ||
        !l["parent"].is_number_integer()) {
      throw Error(name + ": a joint without integer child and parent");
    }
    JointTrack t;
    t.child = l["child"].get<int>();
    t.parent = l["parent"].get<int>();
    if (t.parent < 0) continue;
    if (t.child >= num_groups || t.parent >= num_groups || t.child < 0) {
      throw Error(name + ": joint G" + std::to_string(t.child) + "-G" + std::to_string(t.parent) + " names a group the model lacks");
    }
    t.usable = l.value("usable", false);
    t.flagged = l.value("flagged", false);
    t.method = l.value("method", std::string());
    t.status = l.value("status", std::string());
    t.message = l.value("message", std::string());
    t.best_candidate = l.contains("best_candidate") && l["best_candidate"].is_number_integer() ? l["best_candidate"].get<int>() : -1;
    t.world.assign(3 * page_frames.size(), kNaN);
    const Eigen::Vector3d in_parent = VectorOf(l.value("centre_in_parent_mm", nlohmann::json()));
    const Eigen::Vector3d in_child = VectorOf(l.value("centre_in_child_mm", nlohmann::json()));
    const SegmentPoses* carrier = nullptr;
    Eigen::Vector3d centre;
    if (in_parent.allFinite() && pose_of(t.parent).IsUsable()) {
      carrier = &pose_of(t.parent);
      centre = in_parent;
    } else if (in_child.allFinite() && pose_of(t.child).IsUsable()) {
      carrier = &pose_of(t.child);
      centre = in_child;
    }
    if (carrier != nullptr && t.usable) {
      for (std::size_t k = 0; k < page_frames.size(); ++k) {
        const auto f = static_cast<std::size_t>(page_frames[k]);
        if (!carrier->valid[f]) continue;
        const Eigen::Vector3d w = carrier->world_from_segment[f] * centre;
        for (int d = 0; d < 3; ++d) t.world[3 * k + d] = static_cast<float>(w[d]);
      }
    }
    tracks.push_back(std::move(t));
  }
  return tracks;
}

// A value of the wrong type in a user's file (a string where a number belongs, ...) is that
// file's error, not fbm's.
PairwiseRangeOptions RangeOptionsOfModel(const FbmModel& model, const std::string& name) {
  try {
    return RangeOptionsOfModelUnchecked(model);
  } catch (const nlohmann::json::exception& e) {
    throw Error(name + ": options: " + e.what());
  }
}

std::vector<JointTrack> JointTracks(const nlohmann::json& j, const FbmModel& model, const Trajectories& points,
                                    const std::vector<int>& page_frames, const std::string& name) {
  try {
    return JointTracksUnchecked(j, model, points, page_frames, name);
  } catch (const nlohmann::json::exception& e) {
    throw Error(name + ": not a joints.json of fbm joints: " + e.what());
  }
}

}  // namespace

std::vector<int> MarkersDisagreeingWithTruth(const FbmModel& model, const std::vector<int>& truth_segment) {
  const int num_segments = truth_segment.empty() ? 0 : 1 + *std::max_element(truth_segment.begin(), truth_segment.end());
  const int num_groups = static_cast<int>(model.groups.size());
  // counts(g, s): markers of group g on segment s.
  std::vector<int> counts(static_cast<std::size_t>(num_groups) * std::max(num_segments, 1), 0);
  std::vector<int> group_of(model.markers.size(), -1);
  for (const FbmGroup& g : model.groups) {
    for (int m : g.markers) {
      group_of[static_cast<std::size_t>(m)] = g.id;
      const int s = truth_segment[static_cast<std::size_t>(m)];
      if (s >= 0) ++counts[static_cast<std::size_t>(g.id) * num_segments + s];
    }
  }
  // Majorities, ties to the lower id so that the result does not depend on container order.
  std::vector<int> group_segment(static_cast<std::size_t>(num_groups), -1), segment_group(static_cast<std::size_t>(num_segments), -1);
  for (int g = 0; g < num_groups; ++g) {
    for (int s = 0; s < num_segments; ++s) {
      const int c = counts[static_cast<std::size_t>(g) * num_segments + s];
      if (c > 0 && (group_segment[g] < 0 || c > counts[static_cast<std::size_t>(g) * num_segments + group_segment[g]])) group_segment[g] = s;
      if (c > 0 && (segment_group[s] < 0 || c > counts[static_cast<std::size_t>(segment_group[s]) * num_segments + s])) segment_group[s] = g;
    }
  }
  std::vector<int> flagged;
  for (std::size_t m = 0; m < model.markers.size(); ++m) {
    const int g = group_of[m], s = truth_segment[m];
    if (g < 0 || s < 0) continue;
    if (group_segment[static_cast<std::size_t>(g)] != s || segment_group[static_cast<std::size_t>(s)] != g) {
      flagged.push_back(static_cast<int>(m));
    }
  }
  return flagged;
}

ViewPage BuildViewPage(const ViewInput& in) {
  const ViewAssets& assets = EmbeddedViewAssets();
  if (!assets.HasThree()) {
    throw Error("fbm view: this build has no three.js (./fbm.sh build installs it with npm into experiments/fbm/view)");
  }
  const FbmModel& model = *in.model;
  const Trajectories points = MarkersOfModel(*in.capture, model, in.capture_name, in.model_name);
  const int num_markers = points.NumMarkers(), num_frames = points.NumFrames();
  if (num_frames < 1) throw Error(in.capture_name + ": no frames");
  if (in.step < 0) throw Error("--step: expected 0 (automatic) or a positive step, got " + std::to_string(in.step));
  ViewPage page;
  page.step = in.step > 0 ? in.step
                          : static_cast<int>(std::max<long>(1, (static_cast<long>(num_markers) * num_frames + kMaxViewSamples - 1) /
                                                                  kMaxViewSamples));
  std::vector<int> page_frames;
  for (int f = 0; f < num_frames; f += page.step) page_frames.push_back(f);
  page.frames = static_cast<int>(page_frames.size());

  std::vector<float> positions(3 * page_frames.size() * static_cast<std::size_t>(num_markers), kNaN);
  for (int m = 0; m < num_markers; ++m) {
    const float* xyz = points.MarkerData(m);
    const std::uint8_t* valid = points.MarkerValidity(m);
    for (std::size_t k = 0; k < page_frames.size(); ++k) {
      const auto f = static_cast<std::size_t>(page_frames[k]);
      if (!valid[f]) continue;
      std::memcpy(&positions[3 * (k * num_markers + m)], xyz + 3 * f, 3 * sizeof(float));
    }
  }

  // Per marker: its group, and R^E, R^c to the group's initial marker (the pair the paper's
  // clustering compared), with the options the model was inferred with.
  const PairwiseRangeOptions range_options = RangeOptionsOfModel(model, in.model_name);
  nlohmann::json markers = nlohmann::json::array();
  std::vector<int> truth_segment(static_cast<std::size_t>(num_markers), -1);
  if (in.truth != nullptr) {
    for (int m = 0; m < num_markers; ++m) {
      const int t = in.truth->FindMarker(model.markers[static_cast<std::size_t>(m)]);
      if (t >= 0) truth_segment[static_cast<std::size_t>(m)] = in.truth->marker_segment[static_cast<std::size_t>(t)];
    }
  }
  std::vector<char> is_flagged(static_cast<std::size_t>(num_markers), 0);
  if (in.truth != nullptr) {
    for (int m : MarkersDisagreeingWithTruth(model, truth_segment)) is_flagged[static_cast<std::size_t>(m)] = 1;
  }
  std::vector<std::string> role(static_cast<std::size_t>(num_markers), "marker");
  for (int m : model.unassigned) role[static_cast<std::size_t>(m)] = "unassigned";
  for (int m : model.computed) role[static_cast<std::size_t>(m)] = "computed";
  for (int m = 0; m < num_markers; ++m) {
    const int g = model.GroupOf(m);
    nlohmann::json e = {{"label", model.markers[static_cast<std::size_t>(m)]},
                        {"group", g},
                        {"role", role[static_cast<std::size_t>(m)]},
                        {"seen", points.NumValid(m)}};
    if (g >= 0) {
      const int initial = model.groups[static_cast<std::size_t>(g)].initial;
      e["initial"] = model.markers[static_cast<std::size_t>(initial)];
      if (initial != m) {
        PairwiseRangeOptions o = range_options;
        o.num_threads = 1;
        const PairwiseRanges r = ComputePairwiseRanges(o, points.SelectMarkers({m, initial}));
        e["distance_range_mm"] = Finite(r.distance_range(0, 1));
        e["coherence_range"] = Finite(r.coherence_range(0, 1));
      }
    }
    if (in.truth != nullptr) {
      e["segment"] = truth_segment[static_cast<std::size_t>(m)];
      e["flagged"] = is_flagged[static_cast<std::size_t>(m)] != 0;
      page.flagged += is_flagged[static_cast<std::size_t>(m)];
    }
    markers.push_back(std::move(e));
  }
  nlohmann::json groups = nlohmann::json::array();
  for (const FbmGroup& g : model.groups) groups.push_back({{"id", g.id}, {"markers", g.markers}, {"initial", g.initial}, {"parent", g.parent}});

  std::vector<float> joint_world;
  nlohmann::json joints = nullptr;
  if (in.joints != nullptr) {
    const std::vector<JointTrack> tracks = JointTracks(*in.joints, model, points, page_frames, in.joints_name);
    joints = nlohmann::json::array();
    // Only the centres seen in some frame take room in the page.
    std::vector<const JointTrack*> drawn;
    for (const JointTrack& jt : tracks) {
      const bool any = std::any_of(jt.world.begin(), jt.world.end(), [](float x) { return std::isfinite(x); });
      joints.push_back({{"child", jt.child}, {"parent", jt.parent}, {"usable", jt.usable}, {"flagged", jt.flagged},
                        {"method", jt.method}, {"status", jt.status}, {"message", jt.message}, {"best_candidate", jt.best_candidate},
                        {"track", any ? static_cast<int>(drawn.size()) : -1}});
      if (any) drawn.push_back(&jt);
    }
    joint_world.assign(3 * page_frames.size() * drawn.size(), kNaN);
    for (std::size_t t = 0; t < drawn.size(); ++t) {
      for (std::size_t k = 0; k < page_frames.size(); ++k) {
        std::memcpy(&joint_world[3 * (k * drawn.size() + t)], &drawn[t]->world[3 * k], 3 * sizeof(float));
      }
    }
    page.joint_tracks = static_cast<int>(drawn.size());
    page.joints = static_cast<int>(tracks.size());
  }

  nlohmann::json truth = nullptr;
  if (in.truth != nullptr) truth = {{"segments", in.truth->segment_names}, {"parents", in.truth->segment_parent}};
  const double rate = in.capture->rate_hz > 0 ? in.capture->rate_hz : 1.0;
  const nlohmann::json meta = {
      {"title", in.capture_name},
      {"fbm_version", FBM_VERSION},
      {"three_version", std::string(assets.three_version)},
      {"method", model.method},
      {"rate_hz", rate},
      {"rate_known", in.capture->rate_hz > 0},
      {"first_frame", in.capture->first_frame},
      {"step", page.step},
      {"frames", page.frames},
      {"source_frames", num_frames},
      {"static_frame", model.static_frame / page.step},
      {"up", model.up_axis.empty() ? std::string("z") : model.up_axis},
      {"root_group", model.root_group},
      {"markers", markers},
      {"groups", groups},
      {"truth", truth},
      {"joints", joints},
      {"joint_tracks", page.joint_tracks},
      {"range_percentiles", {{"distance", {range_options.distance_low_percent, range_options.distance_high_percent}},
                             {"coherence", {range_options.coherence_low_percent, range_options.coherence_high_percent}}}},
  };

  const std::map<std::string, std::string> values = {
      {"TITLE", HtmlEscape(in.capture_name)},
      {"THREE_CORE", ScriptText(assets.three_core_js)},
      {"THREE_CORE_ENCODING", ScriptEncoding(assets.three_core_js)},
      {"THREE_MODULE", ScriptText(assets.three_module_js)},
      {"THREE_MODULE_ENCODING", ScriptEncoding(assets.three_module_js)},
      {"ORBIT_CONTROLS", ScriptText(assets.orbit_controls_js)},
      {"ORBIT_CONTROLS_ENCODING", ScriptEncoding(assets.orbit_controls_js)},
      {"VIEWER", ScriptText(assets.viewer_js)},
      {"VIEWER_ENCODING", ScriptEncoding(assets.viewer_js)},
      {"JOINTS", Base64(joint_world.data(), joint_world.size() * sizeof(float))},
      {"POSITIONS", Base64(positions.data(), positions.size() * sizeof(float))},
      {"META", JsonForScript(meta)}};
  std::string html = FillTemplate(assets.page_html, values);
  page.html = std::move(html);
  return page;
}

}  // namespace fbm::cli
