#pragma once
// The result of FBM inference as data: what `model.json` holds (schema in README.md) and what
// later stages (scoring, joint fits) read. Plain data; structure/pipeline.h computes it,
// io/model_io.h reads and writes it.

#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "fbm/core/gaussian_component.h"

namespace fbm {

inline constexpr int kFbmModelSchemaVersion = 1;

struct FbmGroup {
  int id = 0;                // 0, 1, ... in the order the clustering formed the groups
  std::vector<int> markers;  // marker indices (file order of FbmModel::markers), in TDCB order
  int initial = 0;           // the marker that started the group
  int parent = -1;           // group id, -1 for the root
  std::map<int, int> votes;  // group id -> candidates it received from this group's markers
};

struct FbmThreshold {
  std::string criterion;  // "distance" (R^E) or "coherence" (R^c)
  double value = 0.0;     // T(s), eq. (5)
  double s = 1.0;
  double mu1 = 0.0;
  double crossing = 0.0;  // o(g1, g2)
  std::vector<GaussianComponent> components;  // sorted by mean
  std::string selector;                       // "fj", "bic", "aic", "fixed:K"
  std::string transform = "identity";         // "log": components, mu1 and o are of log(R + 1e-6)
  std::vector<double> criterion_path;         // FJ message lengths, or BIC/AIC for k = 1, 2, ...
  int num_values = 0;                         // known pairs fitted
  std::string note;                           // degenerate cases, "" otherwise
};

struct FbmTdcbEntry {
  int marker = 0;
  double d_td = 0.0;  // top-down distance, mm (eq. 4)
  double d_cb = 0.0;  // centre-to-boundary distance, mm (eq. 4)
  int bucket = 0;
};

struct FbmModel {
  int schema_version = kFbmModelSchemaVersion;
  std::string fbm_version;
  struct Source {
    std::string file;
    std::string format;
    int frames = 0;
    int markers = 0;
    double rate_hz = 0.0;
    // What the file's format implies for the vertical and how the vertical used compares (see
    // README), and notes about the file (e.g. the vertical used disagrees with its convention):
    // facts of the file, not of the FBM, so they live here.
    nlohmann::json vertical_convention = nlohmann::json::object();
    std::vector<std::string> notes;
  } source;
  std::vector<std::string> markers;  // labels in file order
  std::vector<FbmTdcbEntry> tdcb;    // in TDCB order
  int peak_marker = 0;               // P0
  int static_frame = 0;              // the most static frame (0-based)
  std::string up_axis;               // "x", "y" or "z"
  nlohmann::json vertical = nlohmann::json::object();  // how the vertical was found (see README)
  std::string method = "paper";      // "paper" (the seed's method) or "auto"
  std::vector<FbmGroup> groups;
  int root_group = 0;
  FbmThreshold distance_threshold;
  FbmThreshold coherence_threshold;
  std::vector<std::pair<int, int>> unknown_pairs;  // marker pairs without statistics
  std::vector<std::string> notes;                  // degenerate outcomes worth a look
  std::vector<int> unassigned;                     // markers in no group (auto: ghosts, fragments)
  std::vector<int> computed;                       // points computed, not measured (auto); they ride in the group of the point they follow
  std::vector<int> axis_markers;                   // markers on a joint's axis, rigid with both parts it links (auto); in the parent's group
  std::vector<std::string> unseen;                 // labels dropped because never seen
  std::vector<double> marker_noise_mm;             // per marker (auto), NaN when unknown; empty for paper
  nlohmann::json decisions = nlohmann::json::object();  // what the method decided, method-specific
  nlohmann::json options;                          // every option used

  // The group holding a marker, or -1.
  int GroupOf(int marker) const;
};

}  // namespace fbm
