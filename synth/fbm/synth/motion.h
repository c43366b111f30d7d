#pragma once
// Motions: a pose per frame for a Body.
//
//  rom    a calibration range of motion: the rest pose (the T-pose of the human bodies) held
//         still for `still_seconds`, then every joint exercised in turn through its range, each
//         joint's window overlapping its neighbours' and every joint moving a little
//         throughout (15 % of its range), with angles from sums of sinusoids of random
//         frequencies (0.2-0.7 Hz: not periodic), and a slow whole-body turn and drift;
//  gait   cyclic locomotion at `stride_hz` with phase offsets between limbs (human: left and
//         right half a cycle apart, arms opposite to legs; dog: a walk, hind-left, fore-left,
//         hind-right, fore-right a quarter cycle apart); other bodies: every joint periodic
//         at the stride frequency with a random phase;
//  static the rest pose, still.
// `amplitude_scale` multiplies every joint excursion (a poor ROM of someone who can move
// little: 0.2). Angles never leave the joint limits.
//
// Posture and floor: the bodies are built upright (z up, facing +x). `posture` turns the whole
// motion: supine (lying on the back, face up: a -90 degree turn about y) or on its side (90
// degrees about x, the body's left side down). With `floor_contact` (the default) every frame
// is then raised or lowered so that its lowest marker's centre is `floor_clearance_mm` above the
// floor z = 0: the body stands, walks, crawls or lies on a floor, the contact passing from marker
// to marker as they move (the stance foot, a paw, the back), and the root's height follows from
// it. Without it the root keeps the height the motion gives it (a body hanging in space, as fbm's
// generator was before floor contact; a chain then hangs from its root 2 m up).

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "fbm/synth/body.h"
#include "fbm/synth/kinematics.h"

namespace fbm::synth {

enum class MotionType { kRom, kGait, kStatic };
enum class Posture { kUpright, kSupine, kSide };
std::string_view MotionName(MotionType type);
std::optional<MotionType> ParseMotion(std::string_view name);
std::string_view PostureName(Posture posture);  // "upright", "supine", "side"
std::optional<Posture> ParsePosture(std::string_view name);
// The turn of a posture, applied to every segment's world pose.
Eigen::Matrix3d PostureRotation(Posture posture);

struct MotionOptions {
  MotionType type = MotionType::kRom;
  double seconds = 60.0;   // > 0
  double rate_hz = 100.0;  // > 0
  double amplitude_scale = 1.0;  // (0, 1]
  double still_seconds = 2.0;    // rom: the still rest pose at the start
  double stride_hz = 0.9;        // gait: strides per second (human walking 0.8-1.0)
  double speed_mm_per_s = 1200;  // gait: forward speed of the root
  Posture posture = Posture::kUpright;
  bool floor_contact = true;
  double floor_clearance_mm = 10.0;  // the lowest marker's centre above the floor

  bool IsValid(std::string* error) const;
  int NumFrames() const;
};

std::vector<Pose> GenerateMotion(const Body& body, const MotionOptions& options, std::mt19937_64& rng);

}  // namespace fbm::synth
