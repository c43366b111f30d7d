#pragma once
// A body as data: segments joined by joints, and markers fixed in segments.
//
// Frames and units: every segment has a local frame whose origin is its proximal joint centre
// and whose axes are parallel to the world axes in the rest pose (world: x anterior, y left,
// z up; mm). `joint_in_parent_mm` places a segment's origin in its parent's frame at rest;
// `offset_in_segment_mm` places a marker in its segment's frame.
//
// Joints: a ball joint turns by R = Rz(c) Ry(b) Rx(a) with (a, b, c) each within its limits;
// a hinge turns about its axis (in the parent's frame at rest) within its limits; a fixed
// joint does not move. Limits in degrees, lo <= 0 <= hi so that the rest pose is allowed.
//
// JSON (schema in README.md): {"name", "segments": [{"name", "parent", "joint_in_parent_mm",
// "joint": {"type": "ball"|"hinge"|"fixed", "axis", "limits_deg"}, "sta", "chest"}],
// "markers": [{"name", "segment", "offset_in_segment_mm"}], "head": "<segment>"}.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace fbm::synth {

enum class JointType { kBall, kHinge, kFixed };

struct Joint {
  JointType type = JointType::kBall;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();  // hinge only, unit
  // Ball: limits per rotation (x, y, z); hinge: limits[0] only. Degrees.
  std::array<std::array<double, 2>, 3> limits_deg{{{-45, 45}, {-45, 45}, {-45, 45}}};
  int NumAngles() const { return type == JointType::kBall ? 3 : type == JointType::kHinge ? 1 : 0; }
};

struct Segment {
  std::string name;
  int parent = -1;  // index; -1 for the anatomical root
  Eigen::Vector3d joint_in_parent_mm = Eigen::Vector3d::Zero();
  Joint joint;
  bool sta = false;    // carries soft-tissue artefact (thigh, shank, upper arm)
  bool chest = false;  // its markers on the anterior side move with breathing
};

struct Marker {
  std::string name;
  int segment = 0;
  Eigen::Vector3d offset_in_segment_mm = Eigen::Vector3d::Zero();
};

struct Body {
  std::string name;
  std::vector<Segment> segments;  // a parent comes before its children
  std::vector<Marker> markers;
  int head = 0;  // the segment FBM should find as its root (the head, or the chain's top)

  int FindSegment(const std::string& name) const;
  // Throws fbm::Error describing the first problem (unknown parent, a parent after its child,
  // a limit that excludes the rest pose, a marker on an unknown segment, ...).
  void Validate() const;
};

// Built-in bodies: "human" (15 segments, 43 Plug-in-Gait-like markers), "human-dense" (the same
// skeleton, 6-10 markers per segment), "dog" (19 segments), "chain" (num_segments x
// markers_per_segment, hanging down from the top).
std::vector<std::string> BuiltinBodyNames();
// Throws fbm::Error for an unknown name.
Body BuiltinBody(const std::string& name, int chain_segments = 5, int chain_markers = 3);

Body BodyFromJson(const nlohmann::json& json, const std::string& source);
// The text of a body JSON file; fbm::Error naming `source` for anything that is not a valid body.
Body ParseBodyJson(std::string_view text, const std::string& source);
nlohmann::json BodyToJson(const Body& body);
// A built-in name, or a path to a JSON file.
Body LoadBody(const std::string& name_or_path);

struct AnthropometryOptions {
  // Each segment's joint offsets scale by a factor uniform in [1 - length, 1 + length]; the
  // literature's between-subject spread of segment lengths is about 5-8 % (Winter 2009).
  double length_variation = 0.06;
  // Each marker offset moves by a uniform vector of at most this length (placement error of
  // anatomical markers, about 10 mm; Della Croce et al. 1999).
  double offset_variation_mm = 10.0;
};

// The body of one synthetic subject: lengths and marker offsets perturbed with the seed.
Body PerturbBody(const Body& body, const AnthropometryOptions& options, std::uint64_t seed);

}  // namespace fbm::synth
