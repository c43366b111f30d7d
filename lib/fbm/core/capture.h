#pragma once
// A motion capture as fbm holds it: labelled marker trajectories in millimetres, the frame rate,
// the first frame number, the unit the source used, optional per-sample quality (C3D residuals
// and camera masks) and what a writer needs to give the file back (C3D parameters, descriptions).

#include <cstdint>
#include <string>
#include <vector>

#include "fbm/core/parameter_set.h"
#include "fbm/core/trajectories.h"
#include "fbm/core/units.h"

namespace fbm {

// Where a capture came from, for `fbm info` and for the error messages of later stages.
struct SourceInfo {
  std::string path;
  std::string format;     // "c3d", "trc", "tsv", "synthetic"
  std::string processor;  // C3D only: "intel", "dec", "sgi"
  std::string storage;    // C3D only: "int16" or "float"
  // The unit text as the file gave it ("" when the file had none).
  std::string units_text;
  LengthUnit units = LengthUnit::kMillimetre;
  // Points present in the file but left out (non-marker outputs such as Vicon angles).
  std::vector<std::string> excluded_points;
  // Non-fatal oddities found while reading (duplicate labels made unique, a wrong DATA_START...).
  std::vector<std::string> warnings;
};

struct Capture {
  std::vector<std::string> labels;  // one per marker, unique
  Trajectories points;              // mm
  double rate_hz = 0.0;
  std::int64_t first_frame = 1;  // number of the first frame as the source counts frames

  // Optional, empty or NumMarkers() * NumFrames() entries, marker-major like `points`: the C3D
  // residual word of a valid sample, as the residual in steps of c3d_point_scale mm (its low
  // byte) and the camera mask (bits 8-14). Meaningless for a missing sample.
  std::vector<std::uint8_t> residual_steps;
  std::vector<std::uint8_t> camera_masks;
  // Optional, empty or one per marker.
  std::vector<std::string> descriptions;

  // Every C3D parameter of the source file (empty for other formats). The C3D writer rewrites
  // the POINT and TRIAL entries it owns and keeps the rest.
  ParameterSet c3d_parameters;
  // |POINT:SCALE| of a C3D source in mm: the unit of its residuals. 0 when unknown.
  double c3d_point_scale = 0.0;

  SourceInfo source;

  int NumMarkers() const { return points.NumMarkers(); }
  int NumFrames() const { return points.NumFrames(); }
  bool HasQuality() const { return !residual_steps.empty(); }
  double ResidualMm(int marker, int frame) const {
    return residual_steps[static_cast<std::size_t>(marker) * NumFrames() + frame] * c3d_point_scale;
  }
  // Index of a label, or -1.
  int FindMarker(const std::string& label) const;
};

}  // namespace fbm
