#include "fbm/synth/rigid_chain.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include <Eigen/Geometry>

#include "fbm/core/error.h"

namespace fbm::synth {
namespace {

// Smooth non-periodic signal in [-1, 1]: three sinusoids of incommensurate random frequencies.
struct Wiggle {
  double f[3], phase[3];
  explicit Wiggle(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> freq(0.05, 0.6), ph(0.0, 2 * std::numbers::pi);
    for (int k = 0; k < 3; ++k) {
      f[k] = freq(rng);
      phase[k] = ph(rng);
    }
  }
  double operator()(double t) const {
    double s = 0;
    for (int k = 0; k < 3; ++k) s += std::sin(2 * std::numbers::pi * f[k] * t + phase[k]);
    return s / 3.0;
  }
};

}  // namespace

bool RigidChainOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* what) {
    *error = what;
    return false;
  };
  if (num_segments < 1) return fail("num_segments must be at least 1");
  if (markers_per_segment < 1) return fail("markers_per_segment must be at least 1");
  if (!(segment_length_mm > 0)) return fail("segment_length_mm must be positive");
  if (!(min_offset_mm >= 0 && max_offset_mm >= min_offset_mm)) return fail("need 0 <= min_offset_mm <= max_offset_mm");
  if (!(noise_mm >= 0)) return fail("noise_mm must be >= 0");
  if (!(seconds > 0 && rate_hz > 0)) return fail("seconds and rate_hz must be positive");
  if (seconds * rate_hz > 1e8) return fail("too many frames");
  return true;
}

Capture GenerateRigidChain(const RigidChainOptions& o, RigidChainTruth* truth) {
  std::string error;
  if (!o.IsValid(&error)) throw Error("rigid chain: " + error);
  std::mt19937_64 rng(o.seed);
  const int ns = o.num_segments, k = o.markers_per_segment;
  const int nf = static_cast<int>(std::lround(o.seconds * o.rate_hz));

  // Marker offsets in the segment frame (segment axis = local +z from its joint).
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Eigen::Vector3d> offsets;
  for (int s = 0; s < ns; ++s) {
    for (int m = 0; m < k; ++m) {
      const double angle = 2 * std::numbers::pi * (m + 0.5 * unit(rng)) / k;
      const double r = o.min_offset_mm + (o.max_offset_mm - o.min_offset_mm) * unit(rng);
      const double along = -o.segment_length_mm * (0.15 + 0.7 * unit(rng));
      offsets.emplace_back(r * std::cos(angle), r * std::sin(angle), along);
    }
  }
  std::vector<std::array<Wiggle, 3>> joint_wiggle;
  for (int s = 0; s < ns + 1; ++s) joint_wiggle.push_back({Wiggle(rng), Wiggle(rng), Wiggle(rng)});
  std::normal_distribution<double> noise(0.0, 1.0);

  Capture cap;
  cap.rate_hz = o.rate_hz;
  cap.source.format = "synthetic";
  cap.source.path = "rigid-chain";
  for (int s = 0; s < ns; ++s) {
    for (int m = 0; m < k; ++m) {
      char label[32];
      std::snprintf(label, sizeof label, "S%dM%d", s, m);
      cap.labels.emplace_back(label);
    }
  }
  cap.points = Trajectories(ns * k, nf);
  if (truth != nullptr) {
    truth->marker_segment.clear();
    for (int s = 0; s < ns; ++s) truth->marker_segment.insert(truth->marker_segment.end(), k, s);
    truth->segment_parent.resize(ns);
    for (int s = 0; s < ns; ++s) truth->segment_parent[s] = s - 1;
    truth->joint_centres_mm.assign(ns, std::vector<Eigen::Vector3d>(nf));
  }
  const double amp = o.amplitude_deg * std::numbers::pi / 180.0;
  for (int f = 0; f < nf; ++f) {
    const double t = f / o.rate_hz;
    // Ramp from the still rest pose over the first second.
    const double ramp = std::min(1.0, t);
    auto angles = [&](int j, double a) {
      return Eigen::AngleAxisd(ramp * a * joint_wiggle[j][0](t), Eigen::Vector3d::UnitX()) *
             Eigen::AngleAxisd(ramp * a * joint_wiggle[j][1](t), Eigen::Vector3d::UnitY()) *
             Eigen::AngleAxisd(ramp * a * joint_wiggle[j][2](t), Eigen::Vector3d::UnitZ());
    };
    // Root pose: slow turn and drift around a point 2 m up; the chain hangs down from it.
    Eigen::Quaterniond rotation(angles(ns, 0.5));
    Eigen::Vector3d origin(300.0 * ramp * joint_wiggle[ns][0](0.3 * t), 300.0 * ramp * joint_wiggle[ns][1](0.3 * t), 2000.0);
    for (int s = 0; s < ns; ++s) {
      if (s > 0) {
        origin = origin + rotation * Eigen::Vector3d(0, 0, -o.segment_length_mm);
        rotation = rotation * Eigen::Quaterniond(angles(s, amp));
      }
      if (truth != nullptr) truth->joint_centres_mm[s][f] = origin;
      for (int m = 0; m < k; ++m) {
        Eigen::Vector3d p = origin + rotation * offsets[s * k + m];
        if (o.noise_mm > 0) p += o.noise_mm * Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
        cap.points.SetPosition(s * k + m, f, p);
      }
    }
  }
  return cap;
}

}  // namespace fbm::synth
