#pragma once
// Options shared by every reader (C3D, TRC, TSV).

#include <string>

namespace fbm {

struct ReadOptions {
  // Keep C3D points that Vicon lists as model outputs (POINT:ANGLES, FORCES, MOMENTS, POWERS,
  // MODELED, REACTIONS). They are joint angles and kinetics, not markers, so by default they are
  // left out and listed in SourceInfo::excluded_points.
  bool keep_non_markers = false;
  // Strip a "Subject:" prefix from labels ("Matt:LASI" -> "LASI"). Off by default so that two
  // subjects in one file keep apart; a clash after stripping is made unique like any duplicate.
  bool strip_subject_prefix = false;
  // Treat a sample at exactly (0,0,0) as missing. Several C3D writers and old Qualisys TSV
  // exports store gaps that way, and a real marker at the lab origin to the last bit is
  // implausible; switch off for synthetic data that may sit at the origin.
  bool zero_is_missing = true;
  // Keep each C3D sample's residual and camera mask (Capture::residual_steps, camera_masks): one
  // byte each per sample, 200 MB at 1 000 markers x 100 000 frames. Only writing a capture back
  // out needs them (convert, fill); the commands that only analyse one (infer, joints, check, view,
  // info) leave them out.
  bool keep_quality = true;

  bool IsValid(std::string* /*error*/) const { return true; }
};

}  // namespace fbm
