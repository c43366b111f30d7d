#include "tests/support/test_data.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <random>

namespace fbm::testing {

std::string RealFile(const std::string& relative) { return DataDir() + "/" + relative; }

Capture MakeRandomCapture(const RandomCaptureOptions& o) {
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> step(0.0, 2.0);
  std::uniform_real_distribution<double> start(-1500.0, 1500.0);
  std::uniform_int_distribution<int> run_length(1, 20);
  std::uniform_int_distribution<int> residual_steps(0, 60);
  std::uniform_int_distribution<int> mask(0, 127);
  Capture cap;
  cap.rate_hz = 100.0;
  cap.source.format = "synthetic";
  cap.points = Trajectories(o.num_markers, o.num_frames);
  const std::size_t n = static_cast<std::size_t>(o.num_markers) * o.num_frames;
  if (o.with_quality) {
    cap.residual_steps.assign(n, 0);
    cap.camera_masks.assign(n, 0);
    cap.c3d_point_scale = 0.1;
  }
  for (int m = 0; m < o.num_markers; ++m) {
    char label[16];
    std::snprintf(label, sizeof label, "M%03d", m);
    cap.labels.emplace_back(label);
    Eigen::Vector3d p(start(rng), start(rng), start(rng) + 1500.0);
    int gap_left = 0;
    std::bernoulli_distribution gap_starts(o.gap_fraction / 10.5);  // mean run length 10.5
    for (int f = 0; f < o.num_frames; ++f) {
      p += Eigen::Vector3d(step(rng), step(rng), step(rng));
      if (gap_left == 0 && gap_starts(rng)) gap_left = run_length(rng);
      if (gap_left > 0) {
        --gap_left;
        continue;
      }
      // Multiples of 1/256 mm below 2^16 mm have at most 24 significant bits: exact in float.
      const Eigen::Vector3d q = (p * 256.0).array().round().matrix() / 256.0;
      cap.points.SetPosition(m, f, q);
      if (o.with_quality) {
        const std::size_t i = static_cast<std::size_t>(m) * o.num_frames + f;
        cap.residual_steps[i] = static_cast<std::uint8_t>(residual_steps(rng));
        cap.camera_masks[i] = static_cast<std::uint8_t>(mask(rng));
      }
    }
  }
  return cap;
}

std::string TempPath(const std::string& name) {
  static int counter = 0;
  return ::testing::TempDir() + "fbm_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + "_" + name;
}

std::vector<int> IndicesOf(const std::vector<int>& values, int value) {
  std::vector<int> out;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (values[i] == value) out.push_back(static_cast<int>(i));
  }
  return out;
}

FbmModel ModelOfSegments(const std::vector<std::string>& labels, const std::vector<int>& marker_segment,
                         const std::vector<int>& segment_parent) {
  FbmModel m;
  m.markers = labels;
  for (int s = 0; s < static_cast<int>(segment_parent.size()); ++s) {
    FbmGroup g;
    g.id = s;
    g.parent = segment_parent[static_cast<std::size_t>(s)];
    g.markers = IndicesOf(marker_segment, s);
    g.initial = g.markers.front();
    m.groups.push_back(g);
  }
  m.root_group = 0;
  return m;
}

Capture MakeAnyFloatCapture() {
  Capture c = MakeRandomCapture({.num_markers = 5, .num_frames = 300, .gap_fraction = 0.1, .seed = 5});
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> exponent(-6, 5), sign(-1, 1);
  for (int m = 0; m < c.NumMarkers(); ++m) {
    for (int f = 0; f < c.NumFrames(); ++f) {
      if (!c.points.IsValid(m, f)) continue;
      Eigen::Vector3d p;
      for (int k = 0; k < 3; ++k) p[k] = (sign(rng) < 0 ? -1 : 1) * std::pow(10.0, exponent(rng));
      c.points.SetPosition(m, f, p);
    }
  }
  return c;
}

}  // namespace fbm::testing
