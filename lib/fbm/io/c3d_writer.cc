#include "fbm/io/c3d_writer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <string_view>

#include "fbm/core/error.h"
#include "fbm/io/file.h"
#include "fbm/io/internal/binary.h"

namespace fbm {
namespace {

using internal::PutFloat;
using internal::PutUint16;

constexpr std::size_t kBlock = 512;
constexpr std::size_t kLabelsPerParameter = 255;  // a dimension is one byte
constexpr int kFourCharLabelKey = 12345;

void Append16(std::string* out, std::uint16_t v) {
  std::uint8_t b[2];
  PutUint16(b, v);
  out->append(reinterpret_cast<const char*>(b), 2);
}

// Serialises the parameter section (without its 4-byte header).
std::string EncodeParameters(const ParameterSet& set, const std::string& name) {
  std::string out;
  struct Entry {
    std::string bytes;  // everything after the offset word
    std::string name;
    int id;
    bool locked;
  };
  std::vector<Entry> entries;
  for (const auto& g : set.groups) {
    if (g.id <= 0 || g.id > 127) throw Error(name + ": C3D group '" + g.name + "' has id out of range");
    Entry e{"", g.name, -g.id, g.locked};
    const std::size_t dlen = std::min<std::size_t>(g.description.size(), 255);
    e.bytes.push_back(static_cast<char>(dlen));
    e.bytes.append(g.description, 0, dlen);
    entries.push_back(std::move(e));
  }
  for (const auto& g : set.groups) {
    for (const auto& p : g.parameters) {
      Entry e{"", p.name, g.id, p.locked};
      if (p.dimensions.size() > 7) throw Error(name + ": parameter '" + p.name + "' has too many dimensions");
      e.bytes.push_back(static_cast<char>(static_cast<std::int8_t>(p.type)));
      e.bytes.push_back(static_cast<char>(p.dimensions.size()));
      for (int d : p.dimensions) {
        if (d < 0 || d > 255) {
          throw Error(name + ": parameter '" + g.name + ":" + p.name + "' has a dimension of " + std::to_string(d) +
                      " (C3D allows 0-255)");
        }
        e.bytes.push_back(static_cast<char>(d));
      }
      e.bytes.append(reinterpret_cast<const char*>(p.data.data()), p.data.size());
      const std::size_t dlen = std::min<std::size_t>(p.description.size(), 255);
      e.bytes.push_back(static_cast<char>(dlen));
      e.bytes.append(p.description, 0, dlen);
      entries.push_back(std::move(e));
    }
  }
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const Entry& e = entries[i];
    const std::size_t len = std::min<std::size_t>(e.name.size(), 127);
    if (len == 0) throw Error(name + ": a C3D parameter or group has an empty name");
    const auto nchars = static_cast<std::int8_t>(e.locked ? -static_cast<int>(len) : static_cast<int>(len));
    out.push_back(static_cast<char>(nchars));
    out.push_back(static_cast<char>(static_cast<std::int8_t>(e.id)));
    out.append(e.name, 0, len);
    const std::size_t offset = 2 + e.bytes.size();
    if (offset > 0xFFFF) throw Error(name + ": C3D parameter '" + e.name + "' is larger than 64 KiB");
    Append16(&out, i + 1 == entries.size() ? 0 : static_cast<std::uint16_t>(offset));
    out += e.bytes;
  }
  return out;
}

void SetStringsSplit(ParameterGroup& g, const std::string& base, const std::vector<std::string>& values) {
  for (std::size_t k = 0, part = 1; k < values.size() || part == 1; k += kLabelsPerParameter, ++part) {
    const std::size_t e = std::min(values.size(), k + kLabelsPerParameter);
    std::vector<std::string> chunk(values.begin() + static_cast<long>(k), values.begin() + static_cast<long>(e));
    g.Set(Parameter::Strings(part == 1 ? base : base + std::to_string(part), chunk));
    if (e >= values.size()) break;
  }
}

// Removes LABELS, LABELS2, ... (likewise DESCRIPTIONS) before writing fresh ones.
void EraseNumbered(ParameterGroup& g, const std::string& base) {
  std::erase_if(g.parameters, [&](const Parameter& p) {
    if (p.name.rfind(base, 0) != 0) return false;
    const std::string rest = p.name.substr(base.size());
    return std::all_of(rest.begin(), rest.end(), [](unsigned char c) { return std::isdigit(c); });
  });
}

}  // namespace

namespace {

// The file's bytes, handed to `sink` in pieces: the header and parameter blocks, then the frames
// in chunks of about 1 MiB, then the zeros that fill the last block.
void EncodeC3dTo(const Capture& cap, const C3dWriteOptions& options,
                 const std::function<void(std::string_view)>& sink) {
  const std::string& name = cap.source.path.empty() ? std::string("capture") : cap.source.path;
  const int nm = cap.NumMarkers();
  const int nf = cap.NumFrames();
  if (nm > 65535) throw Error(name + ": C3D cannot hold more than 65535 points");
  for (const auto& l : cap.labels) {
    if (l.size() > 255) throw Error(name + ": label '" + l.substr(0, 20) + "...' is longer than 255 characters");
  }
  const bool is_float = options.storage == C3dStorage::kFloat;
  const bool has_quality = cap.HasQuality();

  // Scale: float files keep the source's residual unit; int16 files need the coordinates to fit.
  double max_abs = 0.0;
  for (int m = 0; m < nm; ++m) {
    const float* d = cap.points.MarkerData(m);
    const std::uint8_t* v = cap.points.MarkerValidity(m);
    for (int f = 0; f < nf; ++f) {
      if (v[f])
        max_abs = std::max(
            {max_abs, std::abs(double{d[3 * f]}), std::abs(double{d[3 * f + 1]}), std::abs(double{d[3 * f + 2]})});
    }
  }
  double abs_scale = cap.c3d_point_scale > 0 ? cap.c3d_point_scale : 0.1;
  if (!is_float && max_abs / abs_scale > 32000.0) abs_scale = max_abs / 32000.0;
  abs_scale = static_cast<float>(abs_scale);  // quantise with the scale the file will hold
  const float scale = static_cast<float>(is_float ? -abs_scale : abs_scale);
  // Residual steps are in units of the source's scale; rescale when the written scale differs.
  const bool same_residual_unit = std::abs(abs_scale - cap.c3d_point_scale) <= 1e-6 * abs_scale;
  const double residual_rescale = cap.c3d_point_scale / abs_scale;

  // Parameters: keep the source's, then set what this writer owns.
  ParameterSet params = cap.c3d_parameters;
  ParameterGroup& point = params.Group("POINT");
  for (const char* p : {"USED", "SCALE", "RATE", "DATA_START", "FRAMES", "LONG_FRAMES", "UNITS"}) point.Erase(p);
  EraseNumbered(point, "LABELS");
  EraseNumbered(point, "DESCRIPTIONS");
  point.Set(Parameter::Int16s("USED", {nm}, true));
  point.Set(Parameter::Floats("SCALE", {scale}, true));
  point.Set(Parameter::Floats("RATE", {static_cast<float>(cap.rate_hz)}, true));
  point.Set(Parameter::Int16s("DATA_START", {0}, true));  // fixed below
  if (nf <= 65535) {
    point.Set(Parameter::Int16s("FRAMES", {nf}, true));
  } else {
    point.Set(Parameter::Floats("FRAMES", {static_cast<float>(nf)}, true));
    point.Set(Parameter::Floats("LONG_FRAMES", {static_cast<float>(nf)}, true));
  }
  point.Set(Parameter::Strings("UNITS", {"mm"}));
  SetStringsSplit(point, "LABELS", cap.labels);
  std::vector<std::string> desc = cap.descriptions;
  desc.resize(static_cast<std::size_t>(nm));
  SetStringsSplit(point, "DESCRIPTIONS", desc);

  const std::int64_t first = std::max<std::int64_t>(1, cap.first_frame);
  const std::int64_t last = first + std::max(nf, 1) - 1;
  ParameterGroup& trial = params.Group("TRIAL");
  auto split32 = [](std::int64_t v) {
    return std::vector<int>{static_cast<int>(v & 0xFFFF), static_cast<int>((v >> 16) & 0xFFFF)};
  };
  trial.Set(Parameter::Int16s("ACTUAL_START_FIELD", split32(first)));
  trial.Set(Parameter::Int16s("ACTUAL_END_FIELD", split32(last)));
  ParameterGroup& analog = params.Group("ANALOG");
  analog.Set(Parameter::Int16s("USED", {0}, true));
  if (analog.Find("RATE") == nullptr) analog.Set(Parameter::Floats("RATE", {static_cast<float>(cap.rate_hz)}, true));
  if (ParameterGroup* fp = params.FindGroup("FORCE_PLATFORM")) fp->Set(Parameter::Int16s("USED", {0}, true));

  std::string body = EncodeParameters(params, name);
  const std::size_t param_blocks = (4 + body.size() + kBlock - 1) / kBlock;
  const std::size_t data_start = 2 + param_blocks;
  if (data_start > 65535 || param_blocks > 255) throw Error(name + ": the C3D parameter section is too large");
  // Group() may have reallocated the group list since `point` was taken: look it up again.
  params.FindGroup("POINT")->Set(Parameter::Int16s("DATA_START", {static_cast<int>(data_start)}, true));
  body = EncodeParameters(params, name);  // same size: DATA_START has a fixed width

  const std::size_t word = is_float ? 4 : 2;
  const std::size_t frame_bytes = 4 * word * static_cast<std::size_t>(nm);
  const std::size_t data_bytes = frame_bytes * static_cast<std::size_t>(nf);
  const std::size_t data_blocks = (data_bytes + kBlock - 1) / kBlock;
  std::string head((data_start - 1) * kBlock, '\0');
  auto* u = reinterpret_cast<std::uint8_t*>(head.data());

  // Header (1-based 16-bit words).
  auto put_word = [&](int w, std::uint16_t v) { PutUint16(u + 2 * (w - 1), v); };
  u[0] = 2;
  u[1] = 0x50;
  put_word(2, static_cast<std::uint16_t>(nm));
  put_word(3, 0);
  put_word(4, static_cast<std::uint16_t>(std::min<std::int64_t>(first, 65535)));
  put_word(5, static_cast<std::uint16_t>(std::min<std::int64_t>(last, 65535)));
  put_word(6, 0);
  PutFloat(u + 12, scale);
  put_word(9, static_cast<std::uint16_t>(data_start));
  put_word(10, 0);
  PutFloat(u + 20, static_cast<float>(cap.rate_hz));
  put_word(150, kFourCharLabelKey);

  // Parameter section.
  std::uint8_t* ps = u + kBlock;
  ps[0] = 1;
  ps[1] = 0x50;
  ps[2] = static_cast<std::uint8_t>(param_blocks);
  ps[3] = 84;  // Intel
  std::memcpy(ps + 4, body.data(), body.size());

  sink(head);
  head = std::string();

  // Data, frames [f0, f1) at a time.
  const int chunk_frames =
      static_cast<int>(std::max<std::size_t>(1, (std::size_t{1} << 20) / std::max<std::size_t>(frame_bytes, 1)));
  std::string chunk;
  for (int f0 = 0; f0 < nf; f0 += chunk_frames) {
    const int f1 = std::min(nf, f0 + chunk_frames);
    chunk.assign(static_cast<std::size_t>(f1 - f0) * frame_bytes, '\0');
    std::uint8_t* data = reinterpret_cast<std::uint8_t*>(chunk.data());
    for (int m = 0; m < nm; ++m) {
      const float* d = cap.points.MarkerData(m);
      const std::uint8_t* v = cap.points.MarkerValidity(m);
      for (int f = f0; f < f1; ++f) {
        std::uint8_t* w =
            data + static_cast<std::size_t>(f - f0) * frame_bytes + static_cast<std::size_t>(m) * 4 * word;
        int residual_word = -1;
        if (v[f]) {
          residual_word = 0;
          if (has_quality) {
            const std::size_t i = static_cast<std::size_t>(m) * nf + f;
            const double r =
                same_residual_unit ? cap.residual_steps[i] : std::round(cap.residual_steps[i] * residual_rescale);
            residual_word = ((cap.camera_masks[i] & 0x7F) << 8) | static_cast<int>(std::clamp(r, 0.0, 255.0));
          }
        }
        for (int c = 0; c < 3; ++c) {
          const double x = v[f] ? double{d[3 * f + c]} : 0.0;
          if (is_float) {
            PutFloat(w + 4 * c, static_cast<float>(x));
          } else {
            const double q = std::clamp(std::round(x / abs_scale), -32768.0, 32767.0);
            PutUint16(w + 2 * c, static_cast<std::uint16_t>(static_cast<std::int16_t>(q)));
          }
        }
        if (is_float) {
          PutFloat(w + 12, static_cast<float>(residual_word));
        } else {
          PutUint16(w + 6, static_cast<std::uint16_t>(static_cast<std::int16_t>(residual_word)));
        }
      }
    }
    sink(chunk);
  }
  sink(std::string(data_blocks * kBlock - data_bytes, '\0'));
}

}  // namespace

std::string EncodeC3d(const Capture& cap, const C3dWriteOptions& options) {
  std::string out;
  EncodeC3dTo(cap, options, [&](std::string_view piece) { out.append(piece); });
  return out;
}

void WriteC3d(const Capture& capture, const std::string& path, const C3dWriteOptions& options) {
  AtomicFileWriter out(path);
  EncodeC3dTo(capture, options, [&](std::string_view piece) { out.Write(piece); });
  out.Commit();
}

}  // namespace fbm
