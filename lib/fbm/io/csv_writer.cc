#include "fbm/io/csv_writer.h"

#include "fbm/io/file.h"
#include "fbm/io/internal/text.h"

namespace fbm {

std::string EncodeCsv(const Capture& cap) {
  const int nm = cap.NumMarkers();
  const int nf = cap.NumFrames();
  std::string out = "frame,time";
  for (const auto& l : cap.labels) out += "," + l + "_X," + l + "_Y," + l + "_Z";
  out += '\n';
  for (int f = 0; f < nf; ++f) {
    out += std::to_string(cap.first_frame + f);
    out += ',';
    internal::AppendNumber(&out, cap.rate_hz > 0 ? f / cap.rate_hz : 0.0, 6);
    for (int m = 0; m < nm; ++m) {
      if (!cap.points.IsValid(m, f)) {
        out += ",,,";
        continue;
      }
      const float* p = cap.points.MarkerData(m) + 3 * f;
      for (int c = 0; c < 3; ++c) {
        out += ',';
        internal::AppendNumber(&out, p[c], 6);
      }
    }
    out += '\n';
  }
  return out;
}

void WriteCsv(const Capture& capture, const std::string& path) {
  WriteFileAtomically(path, EncodeCsv(capture));
}

}  // namespace fbm
