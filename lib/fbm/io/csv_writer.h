#pragma once
// CSV export for spreadsheets and scripts: a header row "frame,time,<label>_X,<label>_Y,<label>_Z,..."
// then one row per frame (frame number as the source counts, time in s from the first frame,
// coordinates in mm with 6 decimals); a gap is an empty cell.

#include <string>

#include "fbm/core/capture.h"

namespace fbm {

std::string EncodeCsv(const Capture& capture);
void WriteCsv(const Capture& capture, const std::string& path);

}  // namespace fbm
