// fbm info FILE [--json]: what a capture file holds.
#include <cmath>
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "experiments/fbm/commands.h"
#include "fbm/structure/vertical.h"
#include "fbm/core/gaps.h"
#include "fbm/io/capture_io.h"

namespace fbm::cli {
namespace {

struct InfoArgs {
  std::string file;
  bool json = false;
  ReadOptions read{.keep_quality = false};  // no capture is written back
};

nlohmann::json InfoJson(const Capture& cap) {
  nlohmann::json j;
  j["file"] = cap.source.path;
  j["format"] = cap.source.format;
  if (!cap.source.processor.empty()) j["processor"] = cap.source.processor;
  if (!cap.source.storage.empty()) j["storage"] = cap.source.storage;
  j["frames"] = cap.NumFrames();
  j["first_frame"] = cap.first_frame;
  j["rate_hz"] = cap.rate_hz;
  j["duration_s"] = cap.rate_hz > 0 ? cap.NumFrames() / cap.rate_hz : 0.0;
  j["units"] = "mm";
  j["source_units"] = cap.source.units_text;
  j["excluded_points"] = cap.source.excluded_points;
  j["warnings"] = cap.source.warnings;
  nlohmann::json markers = nlohmann::json::array();
  std::int64_t total_gaps = 0;
  int never_seen = 0;
  for (int m = 0; m < cap.NumMarkers(); ++m) {
    const GapStatistics g = ComputeGapStatistics(cap.points, m);
    total_gaps += g.num_gaps;
    never_seen += g.num_valid == 0;
    markers.push_back({{"label", cap.labels[m]},
                       {"valid_fraction", g.ValidFraction(cap.NumFrames())},
                       {"gaps", g.num_gaps},
                       {"longest_gap_frames", g.longest_gap},
                       {"mean_gap_frames", g.mean_gap}});
  }
  j["markers"] = markers;
  const double samples = static_cast<double>(cap.NumMarkers()) * cap.NumFrames();
  j["valid_fraction"] = samples > 0 ? cap.points.NumValidSamples() / samples : 0.0;
  j["gaps"] = total_gaps;
  j["markers_never_seen"] = never_seen;
  // The vertical: the format's convention, what a C3D file shows upwards, and the floor rule.
  const Eigen::Vector3d conv = ConventionalVertical(cap);
  nlohmann::json v = {{"convention", {conv.x(), conv.y(), conv.z()}}};
  if (const auto screen = StatedScreenVertical(cap)) v["c3d_y_screen"] = {screen->x(), screen->y(), screen->z()};
  if (const auto x = StatedScreenAxis(cap, "X_SCREEN")) v["c3d_x_screen"] = {x->x(), x->y(), x->z()};
  if (cap.NumMarkers() > 0 && cap.NumFrames() > 0) {
    const VerticalEstimate e = EstimateVertical(cap.points);
    v["estimate"] = {{"up", {e.up.x(), e.up.y(), e.up.z()}}, {"nearest_axis", e.nearest_axis},
                     {"angle_to_axis_deg", e.angle_to_axis_deg}, {"confident", e.confident},
                     {"ratio_opposite", e.ratio_opposite}, {"ratio_other", e.ratio_other}};
  }
  j["vertical"] = v;
  return j;
}

void PrintInfo(const nlohmann::json& j) {
  std::printf("file:      %s\n", j["file"].get<std::string>().c_str());
  std::string format = j["format"];
  if (j.contains("processor")) {
    format += " (" + j["processor"].get<std::string>() + ", " + j["storage"].get<std::string>() + ")";
  }
  std::printf("format:    %s\n", format.c_str());
  std::printf("frames:    %d (first %lld) at %.4g Hz, %.2f s\n", j["frames"].get<int>(),
              static_cast<long long>(j["first_frame"].get<std::int64_t>()), j["rate_hz"].get<double>(),
              j["duration_s"].get<double>());
  const std::string su = j["source_units"];
  std::printf("units:     mm (file: %s)\n", su.empty() ? "none given" : su.c_str());
  std::printf("markers:   %zu, %d never seen; %.2f %% of samples valid, %lld gaps\n", j["markers"].size(),
              j["markers_never_seen"].get<int>(), 100.0 * j["valid_fraction"].get<double>(),
              static_cast<long long>(j["gaps"].get<std::int64_t>()));
  if (!j["excluded_points"].empty()) {
    std::printf("excluded:  %zu non-marker points (use --keep-non-markers)\n", j["excluded_points"].size());
  }
  for (const auto& w : j["warnings"]) std::printf("warning:   %s\n", w.get<std::string>().c_str());
  const auto& v = j["vertical"];
  auto axis = [](const nlohmann::json& a) {
    return NearestAxisName(Eigen::Vector3d(a[0].get<double>(), a[1].get<double>(), a[2].get<double>()));
  };
  std::string vertical = "convention " + axis(v["convention"]);
  if (v.contains("c3d_y_screen")) vertical += ", POINT:Y_SCREEN " + axis(v["c3d_y_screen"]);
  if (v.contains("estimate")) {
    char buf[160];
    std::snprintf(buf, sizeof buf, ", floor rule %s (%.1f deg off the axis, %s)",
                  v["estimate"]["nearest_axis"].get<std::string>().c_str(), v["estimate"]["angle_to_axis_deg"].get<double>(),
                  v["estimate"]["confident"].get<bool>() ? "confident" : "not confident");
    vertical += buf;
  }
  std::printf("vertical:  %s\n", vertical.c_str());
  std::printf("\n%-24s %8s %6s %8s %8s\n", "marker", "valid %", "gaps", "longest", "mean");
  for (const auto& m : j["markers"]) {
    std::printf("%-24s %8.2f %6d %8d %8.1f\n", m["label"].get<std::string>().c_str(),
                100.0 * m["valid_fraction"].get<double>(), m["gaps"].get<int>(),
                m["longest_gap_frames"].get<int>(), m["mean_gap_frames"].get<double>());
  }
}

}  // namespace

void AddInfoCommand(CLI::App& app) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* cmd = app.add_subcommand("info", "show what a capture file (.c3d, .trc, .tsv) holds");
  cmd->add_option("FILE", args->file, "capture file")->required();
  cmd->add_flag("--json", args->json, "print JSON instead of a table");
  AddReadOptions(cmd, &args->read);
  cmd->callback([args] {
    const Capture cap = ReadCapture(args->file, args->read);
    const nlohmann::json j = InfoJson(cap);
    if (args->json) {
      std::cout << j.dump(2) << "\n";
    } else {
      PrintInfo(j);
    }
  });
}

}  // namespace fbm::cli
