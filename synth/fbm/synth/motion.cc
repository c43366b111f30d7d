#include "fbm/synth/motion.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fbm/core/error.h"

namespace fbm::synth {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// A smooth non-periodic signal in about [-1, 1]: two sinusoids of random frequencies.
struct Wave {
  double f1, f2, p1, p2;
  Wave(std::mt19937_64& rng, double f_lo, double f_hi) {
    std::uniform_real_distribution<double> f(f_lo, f_hi), p(0, 2 * kPi);
    f1 = f(rng);
    f2 = f(rng);
    p1 = p(rng);
    p2 = p(rng);
  }
  double operator()(double t) const { return 0.6 * std::sin(2 * kPi * f1 * t + p1) + 0.4 * std::sin(2 * kPi * f2 * t + p2); }
};

// Maps s in [-1, 1] into [lo, hi] (degrees) with 0 at rest, as radians. A one-sided range (a
// knee: [0, 120]) folds s, so that the joint moves whatever the sign of the wave.
double ToRange(double s, const std::array<double, 2>& limits_deg) {
  s = std::clamp(s, -1.0, 1.0);
  if (limits_deg[0] == 0) s = std::abs(s);
  if (limits_deg[1] == 0) s = -std::abs(s);
  return (s >= 0 ? s * limits_deg[1] : -s * limits_deg[0]) * kDeg;
}

double Clamp(double a_rad, const std::array<double, 2>& limits_deg) {
  return std::clamp(a_rad, limits_deg[0] * kDeg, limits_deg[1] * kDeg);
}

std::vector<Pose> Rom(const Body& body, const MotionOptions& o, std::mt19937_64& rng) {
  const int n = o.NumFrames();
  std::vector<int> joints;
  for (int s = 1; s < static_cast<int>(body.segments.size()); ++s) {
    if (body.segments[s].joint.type != JointType::kFixed) joints.push_back(s);
  }
  std::shuffle(joints.begin(), joints.end(), rng);  // "in turn", in a random order
  std::vector<std::array<Wave, 3>> waves;
  for (std::size_t j = 0; j < joints.size(); ++j) waves.push_back({Wave(rng, 0.2, 0.7), Wave(rng, 0.2, 0.7), Wave(rng, 0.2, 0.7)});
  const Wave yaw(rng, 0.02, 0.06), drift_x(rng, 0.02, 0.05), drift_y(rng, 0.02, 0.05);
  const double active = std::max(1e-9, o.seconds - o.still_seconds);
  const double slot = active / std::max<std::size_t>(1, joints.size());
  std::vector<Pose> poses(n, Pose::Rest(body));
  for (int f = 0; f < n; ++f) {
    const double t = f / o.rate_hz;
    if (t < o.still_seconds) continue;  // the still rest pose
    const double ta = t - o.still_seconds;
    const double ramp = std::min(1.0, ta / 1.0);  // leave the rest pose over one second
    Pose& p = poses[f];
    for (std::size_t j = 0; j < joints.size(); ++j) {
      // The joint's turn: a sin^2 window two slots wide centred on its slot (so neighbouring
      // windows overlap by half), over a 15 % baseline.
      const double centre = (static_cast<double>(j) + 0.5) * slot;
      const double x = (ta - centre) / (2 * slot);
      const double window = std::abs(x) < 0.5 ? std::pow(std::cos(kPi * x), 2) : 0.0;
      const double envelope = ramp * o.amplitude_scale * (0.15 + 0.85 * window);
      const Joint& joint = body.segments[joints[j]].joint;
      for (int a = 0; a < joint.NumAngles(); ++a) {
        // 1.25 x the wave reaches the limits at its peaks (clamped there).
        p.angles_rad[joints[j]][a] = ToRange(1.25 * envelope * waves[j][a](t), joint.limits_deg[a]);
      }
    }
    p.root_rotation = Eigen::AngleAxisd(ramp * 25 * kDeg * yaw(t), Eigen::Vector3d::UnitZ());
    p.root_translation_mm = ramp * Eigen::Vector3d(300 * drift_x(t), 300 * drift_y(t), 0);
  }
  return poses;
}

void SetIfPresent(const Body& body, Pose& p, const std::string& segment, int axis, double rad) {
  const int s = body.FindSegment(segment);
  if (s < 0) return;
  const Joint& j = body.segments[s].joint;
  if (axis < j.NumAngles()) p.angles_rad[s][axis] = Clamp(rad, j.limits_deg[axis]);
}

std::vector<Pose> Gait(const Body& body, const MotionOptions& o, std::mt19937_64& rng) {
  const int n = o.NumFrames();
  std::vector<Pose> poses(n, Pose::Rest(body));
  const double a = o.amplitude_scale;
  const bool human = body.FindSegment("Lthigh") >= 0 && body.FindSegment("Lupperarm") >= 0 && body.FindSegment("Lshank") >= 0;
  const bool dog = body.FindSegment("Lcrus") >= 0;
  std::uniform_real_distribution<double> phase(0, 1);
  std::vector<double> phases(body.segments.size());
  for (double& ph : phases) ph = phase(rng);
  for (int f = 0; f < n; ++f) {
    const double t = f / o.rate_hz;
    const double cycle = o.stride_hz * t;
    Pose& p = poses[f];
    auto wave = [&](double offset) { return std::sin(2 * kPi * (cycle + offset)); };
    if (human) {
      for (int side : {+1, -1}) {
        const std::string s = side > 0 ? "L" : "R";
        const double off = side > 0 ? 0.0 : 0.5;
        // Hip flexion is a negative rotation about y; knee and ankle hinges about y.
        SetIfPresent(body, p, s + "thigh", 1, a * (-5 - 25 * wave(off)) * kDeg);
        SetIfPresent(body, p, s + "shank", 0, a * (35 - 30 * std::cos(2 * kPi * (cycle + off + 0.1))) * kDeg);
        SetIfPresent(body, p, s + "foot", 0, a * 12 * wave(off + 0.2) * kDeg);
        // Arms down from the T-pose (70 degrees about x), swinging opposite to the leg.
        SetIfPresent(body, p, s + "upperarm", 0, -side * 70 * kDeg);
        SetIfPresent(body, p, s + "upperarm", 1, a * 20 * wave(off + 0.5) * kDeg);
        SetIfPresent(body, p, s + "forearm", 0, a * (20 + 10 * wave(off + 0.6)) * kDeg);
      }
      SetIfPresent(body, p, "thorax", 2, a * 5 * wave(0.5) * kDeg);
      SetIfPresent(body, p, "head", 2, a * 3 * wave(0.25) * kDeg);
      p.root_rotation = Eigen::AngleAxisd(a * 5 * kDeg * wave(0), Eigen::Vector3d::UnitZ());
      p.root_translation_mm = Eigen::Vector3d(o.speed_mm_per_s * t, 0, a * 20 * std::sin(4 * kPi * cycle));
    } else if (dog) {
      const std::pair<const char*, double> legs[] = {{"L", 0.0}, {"R", 0.5}};
      for (const auto& [s, off] : legs) {
        const std::string side = s;
        SetIfPresent(body, p, side + "thigh", 1, a * 20 * wave(off) * kDeg);
        SetIfPresent(body, p, side + "crus", 0, a * (-25 + 20 * wave(off + 0.15)) * kDeg);
        SetIfPresent(body, p, side + "hindpaw", 0, a * (15 + 15 * wave(off + 0.3)) * kDeg);
        SetIfPresent(body, p, side + "upperarm", 1, a * 20 * wave(off + 0.25) * kDeg);
        SetIfPresent(body, p, side + "forearm", 0, a * (25 + 20 * wave(off + 0.4)) * kDeg);
        SetIfPresent(body, p, side + "forepaw", 0, a * (-10 + 10 * wave(off + 0.55)) * kDeg);
      }
      for (const char* tail : {"tail1", "tail2", "tail3"}) SetIfPresent(body, p, tail, 2, a * 25 * wave(0.1) * kDeg);
      SetIfPresent(body, p, "neck", 1, a * 8 * wave(0.5) * kDeg);
      SetIfPresent(body, p, "head", 2, a * 10 * wave(0.3) * kDeg);
      p.root_translation_mm = Eigen::Vector3d(o.speed_mm_per_s * t, 0, a * 10 * std::sin(4 * kPi * cycle));
    } else {
      for (std::size_t s = 1; s < body.segments.size(); ++s) {
        const Joint& j = body.segments[s].joint;
        for (int ax = 0; ax < j.NumAngles(); ++ax) {
          p.angles_rad[s][ax] = ToRange(0.5 * a * wave(phases[s] + 0.3 * ax), j.limits_deg[ax]);
        }
      }
      p.root_translation_mm = Eigen::Vector3d(o.speed_mm_per_s * t, 0, 0);
    }
  }
  return poses;
}

}  // namespace

std::string_view MotionName(MotionType type) {
  switch (type) {
    case MotionType::kRom: return "rom";
    case MotionType::kGait: return "gait";
    case MotionType::kStatic: return "static";
  }
  return "?";
}

std::optional<MotionType> ParseMotion(std::string_view name) {
  for (auto t : {MotionType::kRom, MotionType::kGait, MotionType::kStatic}) {
    if (MotionName(t) == name) return t;
  }
  return std::nullopt;
}

std::string_view PostureName(Posture posture) {
  switch (posture) {
    case Posture::kUpright: return "upright";
    case Posture::kSupine: return "supine";
    case Posture::kSide: return "side";
  }
  return "?";
}

std::optional<Posture> ParsePosture(std::string_view name) {
  for (auto p : {Posture::kUpright, Posture::kSupine, Posture::kSide}) {
    if (PostureName(p) == name) return p;
  }
  return std::nullopt;
}

Eigen::Matrix3d PostureRotation(Posture posture) {
  switch (posture) {
    case Posture::kUpright: break;
    case Posture::kSupine: return Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
    case Posture::kSide: return Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  }
  return Eigen::Matrix3d::Identity();
}

bool MotionOptions::IsValid(std::string* error) const {
  if (!(seconds > 0 && rate_hz > 0) || seconds * rate_hz > 5e7) {
    *error = "motion: seconds and rate must be positive (and at most 5e7 frames)";
    return false;
  }
  if (!(amplitude_scale > 0 && amplitude_scale <= 1)) {
    *error = "motion: the amplitude scale must be in (0, 1]";
    return false;
  }
  if (!(floor_clearance_mm >= 0 && floor_clearance_mm < 1e4)) {
    *error = "motion: the floor clearance must be in [0, 10 m)";
    return false;
  }
  if (!(still_seconds >= 0) || !(stride_hz > 0) || !(speed_mm_per_s >= 0)) {
    *error = "motion: still_seconds >= 0, stride_hz > 0 and speed >= 0 are required";
    return false;
  }
  return true;
}

int MotionOptions::NumFrames() const { return static_cast<int>(std::lround(seconds * rate_hz)); }

std::vector<Pose> GenerateMotion(const Body& body, const MotionOptions& o, std::mt19937_64& rng) {
  std::string error;
  if (!o.IsValid(&error)) throw Error(error);
  switch (o.type) {
    case MotionType::kRom: return Rom(body, o, rng);
    case MotionType::kGait: return Gait(body, o, rng);
    case MotionType::kStatic: return std::vector<Pose>(o.NumFrames(), Pose::Rest(body));
  }
  return {};
}

}  // namespace fbm::synth
