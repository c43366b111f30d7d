#include "fbm/io/model_io.h"

#include <charconv>
#include <cmath>

#include "fbm/core/error.h"
#include "fbm/io/file.h"
#include "fbm/io/internal/json_text.h"
#include "fbm/io/internal/text.h"

namespace fbm {
namespace {

nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
double NumberOr(const nlohmann::json& j, double fallback = NAN) { return j.is_number() ? j.get<double>() : fallback; }

nlohmann::json ThresholdToJson(const FbmThreshold& t) {
  nlohmann::json comps = nlohmann::json::array();
  for (const auto& c : t.components) comps.push_back({{"weight", c.weight}, {"mean", c.mean}, {"sd", c.sd}});
  return {{"value", Number(t.value)}, {"s", t.s}, {"mu1", Number(t.mu1)}, {"o", Number(t.crossing)},
          {"selector", t.selector}, {"transform", t.transform}, {"num_values", t.num_values}, {"criterion_path", t.criterion_path},
          {"components", comps}, {"note", t.note}};
}

FbmThreshold ThresholdFromJson(const nlohmann::json& j, const std::string& criterion) {
  FbmThreshold t;
  t.criterion = criterion;
  t.value = NumberOr(j.at("value"));
  t.s = j.at("s").get<double>();
  t.mu1 = NumberOr(j.at("mu1"));
  t.crossing = NumberOr(j.at("o"));
  t.selector = j.value("selector", "");
  t.transform = j.value("transform", "identity");
  t.num_values = internal::JsonIntOr(j, "num_values", 0);
  t.criterion_path = j.value("criterion_path", std::vector<double>{});
  for (const auto& c : j.at("components")) t.components.push_back({c.at("weight"), c.at("mean"), c.at("sd")});
  t.note = j.value("note", "");
  return t;
}

}  // namespace

nlohmann::json ModelToJson(const FbmModel& m) {
  const auto& L = m.markers;
  nlohmann::json order = nlohmann::json::array();
  for (const auto& e : m.tdcb) order.push_back({{"marker", L[e.marker]}, {"d_td", e.d_td}, {"d_cb", e.d_cb}, {"bucket", e.bucket}});
  nlohmann::json groups = nlohmann::json::array();
  for (const auto& g : m.groups) {
    nlohmann::json markers = nlohmann::json::array(), votes = nlohmann::json::object();
    for (int k : g.markers) markers.push_back(L[k]);
    for (const auto& [h, n] : g.votes) votes[std::to_string(h)] = n;
    groups.push_back({{"id", g.id}, {"markers", markers}, {"initial", L[g.initial]},
                      {"parent", g.parent < 0 ? nlohmann::json(nullptr) : nlohmann::json(g.parent)}, {"votes", votes}});
  }
  nlohmann::json unknown = nlohmann::json::array();
  for (const auto& [a, b] : m.unknown_pairs) unknown.push_back({L[a], L[b]});
  nlohmann::json unassigned = nlohmann::json::array(), noise = nlohmann::json::array();
  for (int k : m.unassigned) unassigned.push_back(L[k]);
  nlohmann::json computed = nlohmann::json::array();
  for (int k : m.computed) computed.push_back(L[k]);
  nlohmann::json axis = nlohmann::json::array();
  for (int k : m.axis_markers) axis.push_back(L[k]);
  for (double v : m.marker_noise_mm) noise.push_back(Number(v));
  return {{"schema", "fbm-model"},
          {"schema_version", m.schema_version},
          {"fbm_version", m.fbm_version},
          {"source", {{"file", m.source.file}, {"format", m.source.format}, {"frames", m.source.frames},
                      {"markers", m.source.markers}, {"rate_hz", m.source.rate_hz},
                      {"vertical_convention", m.source.vertical_convention}, {"notes", m.source.notes}}},
          {"markers", L},
          {"tdcb", {{"up", m.up_axis}, {"static_frame", m.static_frame}, {"peak_marker", L[m.peak_marker]}, {"order", order}}},
          {"method", m.method},
          {"vertical", m.vertical},
          {"groups", groups},
          {"root_group", m.root_group},
          {"unassigned", unassigned},
          {"computed", computed},
          {"axis_markers", axis},
          {"unseen", m.unseen},
          {"marker_noise_mm", noise},
          {"decisions", m.decisions},
          {"thresholds", {{"distance", ThresholdToJson(m.distance_threshold)},
                          {"coherence", ThresholdToJson(m.coherence_threshold)}}},
          {"unknown_pairs", unknown},
          {"notes", m.notes},
          {"options", m.options}};
}

FbmModel ModelFromJson(const nlohmann::json& j, const std::string& name) {
  try {
    if (j.value("schema", "") != "fbm-model") throw Error(name + ": not an fbm model (no \"schema\": \"fbm-model\")");
    FbmModel m;
    m.schema_version = internal::JsonInt(j.at("schema_version"), "schema_version");
    if (m.schema_version != kFbmModelSchemaVersion) {
      throw Error(name + ": fbm model schema version " + std::to_string(m.schema_version) + " is not supported (expected " +
                  std::to_string(kFbmModelSchemaVersion) + ")");
    }
    m.fbm_version = j.value("fbm_version", "");
    const auto& s = j.at("source");
    m.source = {s.value("file", ""), s.value("format", ""), internal::JsonIntOr(s, "frames", 0), internal::JsonIntOr(s, "markers", 0), s.value("rate_hz", 0.0),
                s.value("vertical_convention", nlohmann::json::object()), s.value("notes", std::vector<std::string>{})};
    m.markers = j.at("markers").get<std::vector<std::string>>();
    auto index = [&](const std::string& label) {
      for (std::size_t i = 0; i < m.markers.size(); ++i) {
        if (m.markers[i] == label) return static_cast<int>(i);
      }
      throw Error(name + ": model refers to an unknown marker '" + label + "'");
    };
    const auto& t = j.at("tdcb");
    m.up_axis = t.value("up", "z");
    m.static_frame = internal::JsonIntOr(t, "static_frame", 0);
    m.peak_marker = index(t.at("peak_marker"));
    for (const auto& e : t.at("order")) m.tdcb.push_back({index(e.at("marker")), e.at("d_td"), e.at("d_cb"), internal::JsonInt(e.at("bucket"), "a TDCB bucket")});
    for (const auto& g : j.at("groups")) {
      FbmGroup group;
      group.id = internal::JsonInt(g.at("id"), "a group id");
      for (const auto& l : g.at("markers")) group.markers.push_back(index(l));
      group.initial = index(g.at("initial"));
      group.parent = g.at("parent").is_null() ? -1 : internal::JsonInt(g.at("parent"), "a group's parent");
      for (const auto& [k, v] : g.at("votes").items()) {
        int voted = -1;
        const auto [end, ec] = std::from_chars(k.data(), k.data() + k.size(), voted);
        if (ec != std::errc() || end != k.data() + k.size() || voted < 0) {
          throw Error(name + ": malformed fbm model: group " + std::to_string(group.id) + " votes for '" +
                      internal::TextAsUtf8(k) + "', not a group id");
        }
        group.votes[voted] = internal::JsonInt(v, "a vote count");
      }
      m.groups.push_back(std::move(group));
    }
    m.root_group = internal::JsonInt(j.at("root_group"), "root_group");
    // The groups as later stages index them: ids 0, 1, ... in order, parents in range, one tree
    // rooted at root_group.
    const int n = static_cast<int>(m.groups.size());
    for (int g = 0; g < n; ++g) {
      const FbmGroup& group = m.groups[static_cast<std::size_t>(g)];
      if (group.id != g) throw Error(name + ": malformed fbm model: group " + std::to_string(g) + " has id " + std::to_string(group.id));
      if (group.parent < -1 || group.parent >= n || group.parent == g) {
        throw Error(name + ": malformed fbm model: group " + std::to_string(g) + " has parent " + std::to_string(group.parent));
      }
      if ((group.parent < 0) != (g == m.root_group)) {
        throw Error(name + ": malformed fbm model: group " + std::to_string(g) +
                    (group.parent < 0 ? " has no parent but is not the root" : " is the root but has a parent"));
      }
      int steps = 0;
      for (int a = g; a >= 0; a = m.groups[static_cast<std::size_t>(a)].parent) {
        if (++steps > n) throw Error(name + ": malformed fbm model: the parents of group " + std::to_string(g) + " form a cycle");
      }
    }
    if (n > 0 && (m.root_group < 0 || m.root_group >= n)) throw Error(name + ": malformed fbm model: root_group out of range");
    // Each marker in one group at most; a group's initial marker is one of its own.
    std::vector<int> group_of(m.markers.size(), -1);
    for (const FbmGroup& group : m.groups) {
      for (const int k : group.markers) {
        int& g = group_of[static_cast<std::size_t>(k)];
        if (g >= 0) {
          throw Error(name + ": malformed fbm model: marker '" + m.markers[static_cast<std::size_t>(k)] + "' is in groups " +
                      std::to_string(g) + " and " + std::to_string(group.id));
        }
        g = group.id;
      }
      if (group_of[static_cast<std::size_t>(group.initial)] != group.id) {
        throw Error(name + ": malformed fbm model: the initial marker of group " + std::to_string(group.id) +
                    " is not one of its markers");
      }
    }
    m.distance_threshold = ThresholdFromJson(j.at("thresholds").at("distance"), "distance");
    m.coherence_threshold = ThresholdFromJson(j.at("thresholds").at("coherence"), "coherence");
    for (const auto& p : j.value("unknown_pairs", nlohmann::json::array())) {
      // A const json's [i] does not check its bounds: a pair must be two labels.
      if (!p.is_array() || p.size() != 2) throw Error(name + ": malformed fbm model: an unknown pair is not two marker labels");
      m.unknown_pairs.emplace_back(index(p[0]), index(p[1]));
    }
    m.notes = j.value("notes", std::vector<std::string>{});
    m.method = j.value("method", "paper");
    m.vertical = j.value("vertical", nlohmann::json::object());
    for (const auto& l : j.value("unassigned", nlohmann::json::array())) m.unassigned.push_back(index(l));
    for (const auto& l : j.value("computed", nlohmann::json::array())) m.computed.push_back(index(l));
    for (const auto& l : j.value("axis_markers", nlohmann::json::array())) m.axis_markers.push_back(index(l));
    m.unseen = j.value("unseen", std::vector<std::string>{});
    for (const auto& v : j.value("marker_noise_mm", nlohmann::json::array())) m.marker_noise_mm.push_back(NumberOr(v));
    m.decisions = j.value("decisions", nlohmann::json::object());
    m.options = j.value("options", nlohmann::json::object());
    return m;
  } catch (const nlohmann::json::exception& e) {
    throw Error(name + ": malformed fbm model: " + e.what());
  }
}

void WriteModelJson(const FbmModel& model, const std::string& path) {
  WriteFileAtomically(path, ModelToJson(model).dump(2) + "\n");
}

FbmModel ParseModelJson(std::string_view text, const std::string& name) {
  return ModelFromJson(internal::ParseJsonText(text, name), name);
}

FbmModel ReadModelJson(const std::string& path) {
  const MappedFile file(path);
  return ParseModelJson(file.text(), path);
}

std::string ModelToDot(const FbmModel& m) {
  auto quote = [](const std::string& s) {
    std::string q;
    for (char c : s) {
      if (c == '"' || c == '\\') q += '\\';
      q += c;
    }
    return q;
  };
  std::string out = "digraph fbm {\n  node [shape=box, fontname=\"Helvetica\"];\n";
  for (const auto& g : m.groups) {
    std::string label = "G" + std::to_string(g.id) + (g.id == m.root_group ? " (root)" : "") + "\\n";
    for (std::size_t k = 0; k < g.markers.size(); ++k) label += (k ? ", " : "") + quote(m.markers[g.markers[k]]);
    out += "  g" + std::to_string(g.id) + " [label=\"" + label + "\"];\n";
  }
  for (const auto& g : m.groups) {
    if (g.parent < 0) continue;
    const auto it = g.votes.find(g.parent);
    const int n = it == g.votes.end() ? 0 : it->second;
    int total = 0;
    for (const auto& [h, c] : g.votes) total += c;
    out += "  g" + std::to_string(g.parent) + " -> g" + std::to_string(g.id) + " [label=\"" + std::to_string(n) + "/" +
           std::to_string(total) + "\"];\n";
  }
  out += "}\n";
  return out;
}

std::string EncodeLabelledMatrixCsv(const std::vector<std::string>& labels, const Eigen::MatrixXd& x) {
  std::string out;
  for (const auto& l : labels) out += "," + internal::CsvField(l);
  out += '\n';
  for (int r = 0; r < x.rows(); ++r) {
    out += internal::CsvField(labels[r]);
    for (int c = 0; c < x.cols(); ++c) {
      out += ',';
      if (std::isfinite(x(r, c))) internal::AppendNumber(&out, x(r, c));
    }
    out += '\n';
  }
  return out;
}

}  // namespace fbm
