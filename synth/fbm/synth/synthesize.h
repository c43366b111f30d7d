#pragma once
// A synthetic capture with its ground truth: body (perturbed per subject), motion, artefacts.
//
// Randomness: one seed. The subject's anthropometry, the motion and each artefact draw from
// their own generators derived from (seed, stream index), so that switching one artefact on or
// off leaves the others' draws unchanged.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "fbm/core/capture.h"
#include "fbm/core/reference_structure.h"
#include "fbm/synth/artefacts.h"
#include "fbm/synth/body.h"
#include "fbm/synth/motion.h"

namespace fbm::synth {

struct SynthOptions {
  std::string body = "human";  // a built-in name or a JSON file
  int chain_segments = 5;      // for body "chain"
  int chain_markers = 3;
  bool perturb_anthropometry = true;
  AnthropometryOptions anthropometry;
  MotionOptions motion;
  ArtefactOptions artefacts;
  std::uint64_t seed = 1;

  bool IsValid(std::string* error) const;
  nlohmann::json ToJson() const;
};

struct LabelSwap {
  int marker_a = 0, marker_b = 0;
  int first_frame = 0, last_frame = 0;  // inclusive, 0-based
};

// The segments' poses of every frame. Each is kept as the top three rows of its 4 x 4 matrix
// (96 bytes instead of Eigen::Isometry3d's 128: a 1 000 x 100 000 chain of 100 segments holds
// 0.96 GB of poses instead of 1.28 beside its 1.2 GB capture) and returned as the very
// Isometry3d that was stored: the bottom row of a rigid transform is exactly 0 0 0 1 (checked
// when stored), so every product and inverse is the one the full matrix gives.
class SegmentPoseTable {
 public:
  void Resize(int frames, int segments) {
    num_frames_ = frames, num_segments_ = segments;
    top_rows_.assign(static_cast<std::size_t>(frames) * static_cast<std::size_t>(segments), Eigen::Matrix<double, 3, 4>::Zero());
  }
  int NumFrames() const { return num_frames_; }
  int NumSegments() const { return num_segments_; }
  void Set(int frame, int segment, const Eigen::Isometry3d& world_from_segment);
  Eigen::Isometry3d operator()(int frame, int segment) const {
    Eigen::Isometry3d x;
    x.matrix().topRows<3>() = top_rows_[Index(frame, segment)];
    x.matrix().row(3) << 0, 0, 0, 1;
    return x;
  }

 private:
  std::size_t Index(int frame, int segment) const {
    return static_cast<std::size_t>(frame) * static_cast<std::size_t>(num_segments_) + static_cast<std::size_t>(segment);
  }
  int num_frames_ = 0, num_segments_ = 0;
  std::vector<Eigen::Matrix<double, 3, 4>> top_rows_;
};

struct Truth {
  ReferenceStructure structure;   // markers (ghosts: segment -1), segments, tree rooted at the head
  std::vector<int> anatomical_parent;  // per segment, rooted at the body's root (pelvis)
  int anatomical_root = 0;
  // Per frame, per segment: the segment's pose (world_from_segment) and the world position of
  // its proximal joint centre (its origin); mm.
  SegmentPoseTable world_from_segment;  // (frame, segment)
  // Per segment, per frame: the rotation of its proximal joint from rest (rad).
  std::vector<std::vector<double>> joint_angle_rad;
  std::vector<LabelSwap> swaps;
  nlohmann::json parameters;  // SynthOptions::ToJson(), with the seed
};

struct SynthResult {
  Body body;  // as perturbed
  Capture capture;
  Truth truth;
};

// The body `o` names, before the per-subject perturbation (the chain with its size).
Body NominalBody(const SynthOptions& o);

SynthResult Synthesize(const SynthOptions& options);

// Writes DIR/<name>.c3d, DIR/<name>.trc, DIR/truth.json, DIR/joint_centres.csv and
// DIR/segment_poses.csv (schemas in README.md); returns the capture paths written.
std::vector<std::string> WriteSynthOutput(const SynthResult& result, const std::string& dir, const std::string& name);

nlohmann::json TruthToJson(const SynthResult& result, const std::string& capture_name);

}  // namespace fbm::synth
