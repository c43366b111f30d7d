#pragma once
// C3D writer: Intel processor type, float (default) or scaled int16 storage, following the
// c3d.org specification:
//  - header: parameter section at block 2, key 0x50, point count, first/last frame (clamped to
//    65535 when longer), POINT:SCALE, data start block, rate, the 4-character-label key 12345;
//  - POINT:USED/SCALE/RATE/DATA_START/FRAMES/UNITS ("mm"), LABELS and DESCRIPTIONS continued in
//    LABELS2, LABELS3 ... beyond 255 points, POINT:LONG_FRAMES (float) and a float POINT:FRAMES
//    beyond 65535 frames, and TRIAL:ACTUAL_START_FIELD/END_FIELD (32-bit frame numbers);
//  - no analog data: ANALOG:USED and FORCE_PLATFORM:USED are set to 0;
//  - every other group and parameter of Capture::c3d_parameters is written back unchanged.
// A missing sample is written as Vicon and Qualisys do: coordinates 0 and residual word -1.
// A valid sample's residual word carries the camera mask and the residual in units of
// |POINT:SCALE| (the source's scale when known, else 0.1 mm), as the reader decodes it.

#include <string>

#include "fbm/core/capture.h"

namespace fbm {

enum class C3dStorage { kFloat, kInt16 };

struct C3dWriteOptions {
  // Float keeps coordinates to float precision, so write-then-read is exact for float data.
  // Int16 quantises to POINT:SCALE, chosen so that the largest |coordinate| fits in 32000 steps
  // (or the source's scale when that already fits).
  C3dStorage storage = C3dStorage::kFloat;
  bool IsValid(std::string* /*error*/) const { return true; }
};

// The file's bytes. Throws fbm::Error when the capture cannot be expressed in C3D (more than
// 65535 points, a label longer than 255 characters).
std::string EncodeC3d(const Capture& capture, const C3dWriteOptions& options = {});

// EncodeC3d, written atomically to `path` piece by piece (the file is never whole in memory).
void WriteC3d(const Capture& capture, const std::string& path, const C3dWriteOptions& options = {});

}  // namespace fbm
