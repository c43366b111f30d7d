#include "fbm/io/csv_writer.h"

#include "fbm/io/file.h"
#include "fbm/io/internal/text.h"

namespace fbm {

std::string EncodeCsv(const Capture& cap) {
  const int nf = cap.NumFrames();
  std::string out = "frame,time";
  for (const auto& l : cap.labels) out += "," + l + "_X," + l + "_Y," + l + "_Z";
  out += '\n';
  for (int f = 0; f < nf; ++f) internal::AppendFrameRow(&out, cap, f, ',');
  return out;
}

void WriteCsv(const Capture& capture, const std::string& path) {
  WriteFileAtomically(path, EncodeCsv(capture));
}

}  // namespace fbm
