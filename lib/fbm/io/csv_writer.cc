#include "fbm/io/csv_writer.h"

#include "fbm/io/file.h"
#include "fbm/io/internal/text.h"

namespace fbm {

std::string EncodeCsv(const Capture& cap) {
  const int nf = cap.NumFrames();
  std::string out = "frame,time";
  for (const auto& l : cap.labels) {
    for (const char* axis : {"_X", "_Y", "_Z"}) out += "," + internal::CsvField(l + axis);
  }
  out += '\n';
  for (int f = 0; f < nf; ++f) internal::AppendFrameRow(&out, cap, f, ',');
  return out;
}

void WriteCsv(const Capture& capture, const std::string& path) {
  WriteFileAtomically(path, EncodeCsv(capture));
}

}  // namespace fbm
