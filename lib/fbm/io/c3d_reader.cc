#include "fbm/io/c3d_reader.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <sstream>
#include <type_traits>

#include "fbm/core/error.h"
#include "fbm/io/file.h"
#include "fbm/core/internal/parallel.h"
#include "fbm/io/internal/binary.h"
#include "fbm/io/internal/text.h"

namespace fbm {
namespace {

using internal::Decoder;
using internal::Processor;

constexpr std::size_t kBlock = 512;

struct Context {
  std::span<const std::uint8_t> bytes;
  const std::string& name;
  [[noreturn]] void Fail(const std::string& what) const { throw Error(name + ": " + what); }
};

std::string Printable(const std::uint8_t* p, std::size_t n) {
  std::string s(reinterpret_cast<const char*>(p), n);
  for (char c : s) {
    if (static_cast<unsigned char>(c) < 0x20 && c != '\0') return "";  // binary junk
  }
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
  return s;
}

bool IsNameChar(std::uint8_t c) { return std::isalnum(c) || c == '_' || c == '-' || c == ' '; }

// Whether byte `at` (after the entry at `after`) starts a parameter or group entry with a
// plausible name, or the section's terminating zero.
bool StartsEntry(std::span<const std::uint8_t> b, std::size_t at, std::size_t after) {
  if (at <= after || at + 2 > b.size()) return false;
  const auto nchars = static_cast<std::int8_t>(b[at]);
  if (nchars == 0) return true;
  const std::size_t len = static_cast<std::size_t>(std::abs(nchars));
  if (b[at + 1] == 0 || at + 2 + len + 2 > b.size()) return false;
  for (std::size_t i = 0; i < len; ++i) {
    if (!IsNameChar(b[at + 2 + i])) return false;
  }
  return true;
}

// Where an entry ends by its own content (type, dimensions, data, description), or 0 when that
// runs past the file.
std::size_t EntryEnd(std::span<const std::uint8_t> b, std::size_t body, bool is_group) {
  std::size_t q = body;
  if (!is_group) {
    if (q + 2 > b.size()) return 0;
    const auto type = static_cast<std::int8_t>(b[q]);
    const std::size_t ndims = b[q + 1];
    q += 2;
    if (q + ndims > b.size()) return 0;
    std::uint64_t count = 1;
    for (std::size_t d = 0; d < ndims; ++d) count *= b[q + d];
    q += ndims + count * static_cast<std::uint64_t>(std::abs(type));
  }
  if (q + 1 > b.size()) return 0;
  q += 1 + b[q];
  return q <= b.size() ? q : 0;
}

// Parses the parameter section that starts at byte `start` (its 4-byte header included).
ParameterSet ParseParameters(const Context& ctx, std::size_t start, const Decoder& dec,
                             std::vector<std::string>* warnings) {
  const auto& b = ctx.bytes;
  const std::size_t end = b.size();
  std::map<int, ParameterGroup> by_id;
  std::vector<int> order;
  auto group_of = [&](int id) -> ParameterGroup& {
    auto [it, inserted] = by_id.try_emplace(id);
    if (inserted) {
      it->second.id = id;
      it->second.name = "GROUP" + std::to_string(id);
      order.push_back(id);
    }
    return it->second;
  };

  std::size_t pos = start + 4;
  while (pos + 2 <= end) {
    const auto nchars = static_cast<std::int8_t>(b[pos]);
    const auto id = static_cast<std::int8_t>(b[pos + 1]);
    if (nchars == 0 || id == 0) break;
    const std::size_t len = static_cast<std::size_t>(std::abs(nchars));
    const std::size_t off_pos = pos + 2 + len;
    if (off_pos + 2 > end) ctx.Fail("parameter section runs past the end of the file");
    std::string name(reinterpret_cast<const char*>(&b[pos + 2]), len);
    const std::uint16_t offset = dec.Uint16(&b[off_pos]);
    const std::size_t body = off_pos + 2;
    std::size_t next = offset == 0 ? end : off_pos + offset;
    if (offset != 0 && !StartsEntry(b, next, pos)) {
      // Some writers get the pointer wrong (the SGI files of c3d.org sample02 store one
      // little-endian); fall back on the size the entry's own content gives, then on the
      // byte-swapped pointer, and only fail when neither leads to an entry.
      const std::size_t own = EntryEnd(b, body, id < 0);
      const std::size_t swapped = off_pos + static_cast<std::uint16_t>((offset >> 8) | (offset << 8));
      std::size_t chosen = 0;
      for (std::size_t candidate : {own, swapped}) {
        if (candidate != 0 && StartsEntry(b, candidate, pos)) {
          chosen = candidate;
          break;
        }
      }
      if (chosen == 0 && next > pos && next + 2 <= end) {
        chosen = next;  // an odd name, but the pointer is all there is to follow
      } else if (chosen == 0) {
        std::ostringstream m;
        m << "corrupted parameter section: the pointer of entry '" << Printable(&b[pos + 2], len)
          << "' at byte " << off_pos << " leads to byte " << next
          << (next > end ? ", past the end of the file" : next <= pos ? ", backwards" : ", which is no entry");
        ctx.Fail(m.str());
      }
      if (chosen != next) {
        warnings->push_back("the parameter pointer of '" + Printable(&b[pos + 2], len) +
                            "' is wrong; the entry's own size was used");
      }
      next = chosen;
    }
    const std::size_t body_end = std::max(body, next);
    if (id < 0) {
      ParameterGroup& g = group_of(-id);
      g.name = name;
      g.locked = nchars < 0;
      if (body < body_end) {
        const std::size_t dlen = std::min<std::size_t>(b[body], body_end - body - 1);
        g.description = Printable(&b[body + 1], dlen);
      }
    } else {
      if (body + 2 > body_end) ctx.Fail("parameter '" + name + "' is cut short");
      Parameter p;
      p.name = name;
      p.locked = nchars < 0;
      const auto type = static_cast<std::int8_t>(b[body]);
      const std::size_t ndims = b[body + 1];
      if (type != -1 && type != 1 && type != 2 && type != 4) {
        warnings->push_back("parameter '" + name + "' has an invalid type code " +
                            std::to_string(type) + "; skipped");
        if (offset == 0) break;
        pos = next;
        continue;
      }
      p.type = static_cast<ParameterType>(type);
      std::size_t q = body + 2;
      if (q + ndims > body_end) ctx.Fail("parameter '" + name + "' is cut short");
      std::uint64_t count = 1;
      // The product saturates at 2^40 elements (far beyond any file) so that 255 dimensions of
      // 255 cannot wrap it; a zero dimension makes it 0 wherever it comes.
      constexpr std::uint64_t kSaturated = std::uint64_t{1} << 40;
      for (std::size_t d = 0; d < ndims; ++d) {
        p.dimensions.push_back(b[q + d]);
        count = std::min(kSaturated, count * b[q + d]);
      }
      q += ndims;
      const std::uint64_t width = static_cast<std::uint64_t>(std::abs(type));
      const std::uint64_t nbytes = count * width;
      if (nbytes > body_end - q) {
        std::ostringstream m;
        m << "parameter '" << name << "' claims " << nbytes << " bytes of data but only "
          << (body_end - q) << " remain before the next entry";
        ctx.Fail(m.str());
      }
      p.data.resize(nbytes);
      for (std::uint64_t i = 0; i < count; ++i) {
        const std::uint8_t* src = &b[q + i * width];
        std::uint8_t* dst = &p.data[i * width];
        if (width == 1) {
          dst[0] = src[0];
        } else if (width == 2) {
          internal::PutUint16(dst, dec.Uint16(src));
        } else {
          internal::PutFloat(dst, dec.Float(src));
        }
      }
      q += nbytes;
      if (q < body_end) {
        const std::size_t dlen = std::min<std::size_t>(b[q], body_end - q - 1);
        p.description = Printable(&b[q + 1], dlen);
      }
      group_of(id).parameters.push_back(std::move(p));
    }
    if (offset == 0) break;
    pos = next;
  }
  ParameterSet set;
  for (int id : order) set.groups.push_back(std::move(by_id[id]));
  return set;
}

std::vector<std::string> ConcatenatedStrings(const ParameterSet& params, const char* group,
                                             const char* base) {
  std::vector<std::string> out;
  for (int k = 1;; ++k) {
    const std::string name = k == 1 ? std::string(base) : std::string(base) + std::to_string(k);
    const Parameter* p = params.Find(group, name);
    if (p == nullptr) {
      if (k == 1) continue;  // LABELS may be absent while LABELS2 is not: unusual, but harmless
      break;
    }
    auto s = p->AsStrings();
    out.insert(out.end(), s.begin(), s.end());
  }
  return out;
}

// A parameter's number for a message: as an integer where it is one that fits (a REAL parameter
// may hold any float, and casting one beyond long long is undefined behaviour).
std::string ParameterNumberText(double x) {
  return std::abs(x) < 1e15 ? std::to_string(static_cast<long long>(x)) : std::to_string(x);
}

std::optional<double> NumberParam(const ParameterSet& params, const char* group, const char* name) {
  const Parameter* p = params.Find(group, name);
  if (p == nullptr || p->type == ParameterType::kChar || p->NumElements() == 0 || p->data.empty()) {
    return std::nullopt;
  }
  if (p->type == ParameterType::kInt16) return p->AsUint16(0);
  return p->AsDouble(0);
}

// TRIAL:ACTUAL_START_FIELD / END_FIELD: two unsigned int16 words, low then high.
std::optional<std::uint32_t> FieldParam(const ParameterSet& params, const char* name) {
  const Parameter* p = params.Find("TRIAL", name);
  if (p == nullptr || p->type != ParameterType::kInt16 || p->NumElements() < 2) return std::nullopt;
  return std::uint32_t{p->AsUint16(0)} + 65536u * std::uint32_t{p->AsUint16(1)};
}

// Where ParseC3d's samples are and where they go: the frames' bytes from `data` on, each kept
// marker's four words at `offsets[k]` in a frame; the capture's points (and, when kept, the
// residual and camera bytes, marker-major like the points).
struct SampleBlock {
  const std::uint8_t* data = nullptr;
  std::size_t frame_bytes = 0;
  const std::size_t* offsets = nullptr;
  double coord_scale = 1.0;
  bool zero_is_missing = true;
  Trajectories* points = nullptr;
  std::uint8_t* residual_steps = nullptr;  // null: not kept
  std::uint8_t* camera_masks = nullptr;
};

// The samples of frames [c0, c1) of kept markers [k_begin, k_end), with processor P's words
// (floats when kFloat, else 16-bit integers). Frames are stored frame-major and held
// marker-major: decoded in tiles of frames and, within a tile, kMarkers markers at a time frame
// by frame, so that each cache line of a frame that is read (4 float samples) serves all its
// markers at once while each marker's samples are written contiguously (marker by marker over
// the tile, every line was read again for each of its markers: at 1 000 x 100 000 the read took
// about 1 s more). A gap, a non-finite value or one beyond float stays missing; returns how many
// were beyond float.
template <Processor P, bool kFloat>
long DecodeSamples(const SampleBlock& block, int c0, int c1, int k_begin, int k_end) {
  constexpr int kTile = 256;
  constexpr int kMarkers = 8;
  // Frames ahead whose words are prefetched: the words of a marker block are a few lines of each
  // frame, a frame apart, and the hardware's prefetchers do not follow them across pages. On
  // the dense human (1 920-byte frames) a read took 9-11 ms instead of 15-18, the 400 x 30 000
  // chain 0.19-0.24 s instead of 0.29-0.40, the 1 000 x 100 000 chain 1.25-1.3 s instead of
  // 2.1-3.0 (2, 4, 8 and 16 frames ahead alike).
  constexpr int kAhead = 8;
  constexpr std::size_t kWordBytes = kFloat ? 4 : 2;
  const std::uint8_t* const data = block.data;
  const std::size_t frame_bytes = block.frame_bytes;
  const std::size_t* const offsets = block.offsets;
  const double scale = block.coord_scale;
  const bool zero_is_missing = block.zero_is_missing;
  Trajectories& points = *block.points;
  const std::size_t nf = static_cast<std::size_t>(points.NumFrames());
  std::uint8_t* const residual_steps = block.residual_steps;
  std::uint8_t* const camera_masks = block.camera_masks;
  const Decoder dec(P);
  long beyond_float = 0;
  for (int f0 = c0; f0 < c1; f0 += kTile) {
    const int f1 = std::min(c1, f0 + kTile);
    for (int kb = k_begin; kb < k_end; kb += kMarkers) {
      const int ke = std::min(k_end, kb + kMarkers);
      // The first and last byte of the block's words in a frame.
      const std::size_t first = offsets[kb], last = offsets[ke - 1] + 4 * kWordBytes - 1;
      for (int f = f0; f < f1; ++f) {
        const std::uint8_t* const frame = data + static_cast<std::size_t>(f) * frame_bytes;
        if (f + kAhead < f1) {
          const std::uint8_t* const ahead = frame + kAhead * frame_bytes;
          __builtin_prefetch(ahead + first);
          __builtin_prefetch(ahead + std::min(first + 64, last));
          __builtin_prefetch(ahead + last);
        }
        for (int k = kb; k < ke; ++k) {
          const std::uint8_t* w = frame + offsets[k];
          double x, y, z;
          long residual_word;
          if constexpr (kFloat) {
            x = internal::DecodeFloat<P>(w);
            y = internal::DecodeFloat<P>(w + 4);
            z = internal::DecodeFloat<P>(w + 8);
            const float r = internal::DecodeFloat<P>(w + 12);
            residual_word = (r >= 0.0f && r < 32768.0f) ? static_cast<long>(r) : -1;
          } else {
            x = dec.Int16(w);
            y = dec.Int16(w + 2);
            z = dec.Int16(w + 4);
            residual_word = dec.Int16(w + 6);
          }
          const bool zero = x == 0.0 && y == 0.0 && z == 0.0;
          if (residual_word < 0 || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z) || (zero && zero_is_missing)) {
            continue;
          }
          const Eigen::Vector3d p = Eigen::Vector3d(x, y, z) * scale;
          if (!Trajectories::Storable(p)) {
            ++beyond_float;
            continue;
          }
          points.SetPosition(k, f, p);
          if (residual_steps == nullptr) continue;
          const std::size_t i = static_cast<std::size_t>(k) * nf + static_cast<std::size_t>(f);
          residual_steps[i] = static_cast<std::uint8_t>(residual_word & 0xFF);
          camera_masks[i] = static_cast<std::uint8_t>((residual_word >> 8) & 0x7F);
        }
      }
    }
  }
  return beyond_float;
}

}  // namespace

Capture ReadC3d(const std::string& path, const ReadOptions& options) {
  const MappedFile file(path);
  return ParseC3d(file.bytes(), path, options, &file);
}

Capture ParseC3d(std::span<const std::uint8_t> b, const std::string& name,
                 const ReadOptions& options, const MappedFile* source) {
  Context ctx{b, name};
  if (b.empty()) ctx.Fail("empty file");
  if (b.size() < kBlock) ctx.Fail("not a C3D file: shorter than one 512-byte header block");
  if (b[1] != 0x50) ctx.Fail("not a C3D file: byte 2 of the header is not 0x50");
  const std::size_t param_block = b[0];
  if (param_block == 0) ctx.Fail("not a C3D file: the parameter section pointer is 0");
  const std::size_t param_start = (param_block - 1) * kBlock;
  if (param_start + 4 > b.size()) {
    ctx.Fail("truncated: the parameter section (block " + std::to_string(param_block) +
             ") lies beyond the end of the file");
  }
  const std::uint8_t proc_byte = b[param_start + 3];
  if (proc_byte < 84 || proc_byte > 86) {
    ctx.Fail("unknown processor type " + std::to_string(proc_byte) +
             " in the parameter section (expected 84 Intel, 85 DEC or 86 SGI)");
  }
  const Decoder dec(static_cast<Processor>(proc_byte));

  Capture cap;
  SourceInfo& src = cap.source;
  src.path = name;
  src.format = "c3d";
  src.processor = std::string(internal::ProcessorName(dec.processor()));
  cap.c3d_parameters = ParseParameters(ctx, param_start, dec, &src.warnings);
  const ParameterSet& params = cap.c3d_parameters;

  auto word = [&](int w) { return dec.Uint16(&b[2 * (w - 1)]); };  // 1-based header words
  const std::size_t num_points = word(2);
  const std::size_t analog_words = word(3);
  const std::uint32_t header_first = word(4);
  const std::uint32_t header_last = word(5);
  const float header_scale = dec.Float(&b[2 * 6]);
  const std::size_t header_data_start = word(9);
  const float header_rate = dec.Float(&b[2 * 10]);

  if (auto used = NumberParam(params, "POINT", "USED"); used && *used != num_points) {
    src.warnings.push_back("POINT:USED is " + ParameterNumberText(*used) +
                           " but the header says " + std::to_string(num_points) +
                           " points; the header is used");
  }
  double scale = header_scale;
  if (auto s = NumberParam(params, "POINT", "SCALE"); s && (scale == 0.0 || !std::isfinite(scale))) {
    scale = *s;
  }
  if (!std::isfinite(scale) || scale == 0.0) ctx.Fail("invalid POINT:SCALE (0 or not finite)");
  const bool is_float = scale < 0;
  src.storage = is_float ? "float" : "int16";
  const std::size_t word_size = is_float ? 4 : 2;
  const std::size_t frame_bytes = (4 * num_points + analog_words) * word_size;

  // Frame count candidates: the header (16-bit), and the parameters that exist for longer files.
  std::int64_t first_frame = header_first;
  std::vector<std::uint64_t> frame_counts;
  if (header_last >= header_first && header_first > 0) {
    frame_counts.push_back(header_last - header_first + 1);
  }
  const auto start_field = FieldParam(params, "ACTUAL_START_FIELD");
  const auto end_field = FieldParam(params, "ACTUAL_END_FIELD");
  if (start_field && end_field && *end_field >= *start_field) {
    frame_counts.push_back(*end_field - *start_field + 1);
  }
  for (const char* p : {"LONG_FRAMES", "FRAMES"}) {
    if (auto f = NumberParam(params, "POINT", p); f && *f > 0 && *f < 2147483647.0) {
      frame_counts.push_back(static_cast<std::uint64_t>(*f));
    }
  }
  if (frame_counts.empty()) frame_counts.push_back(0);
  std::sort(frame_counts.begin(), frame_counts.end(), std::greater<>());

  // Data start candidates: header word 9 first, then POINT:DATA_START.
  std::vector<std::size_t> starts = {header_data_start};
  // A REAL parameter may hold any float: only a block number (1 to 2^32) is one (-39.28 cast to
  // size_t is undefined behaviour; fuzz_c3d, 2026-12-18).
  std::string wrong_data_start;  // a parameter that is no block number at all, for the warning
  if (auto d = NumberParam(params, "POINT", "DATA_START"); d && *d != header_data_start) {
    if (*d >= 1 && *d < 4294967296.0) {
      starts.push_back(static_cast<std::size_t>(*d));
    } else {
      wrong_data_start = ParameterNumberText(*d);
    }
  }
  std::size_t data_start_block = 0;
  std::uint64_t num_frames = 0;
  bool found = false;
  for (std::size_t s : starts) {
    if (s <= param_block) continue;
    const std::uint64_t offset = (s - 1) * kBlock;
    for (std::uint64_t n : frame_counts) {
      if (offset + n * frame_bytes <= b.size()) {
        data_start_block = s;
        num_frames = n;
        found = true;
        break;
      }
    }
    if (found) break;
  }
  if (!found) {
    std::ostringstream m;
    const std::size_t s = header_data_start > param_block ? header_data_start : starts.back();
    const std::uint64_t n = frame_counts.front();
    if (s <= param_block) {
      m << "invalid data start block " << header_data_start << " (the parameters start at block "
        << param_block << ")";
    } else {
      m << "truncated: " << n << " frames of " << num_points << " points need "
        << n * frame_bytes << " bytes from byte " << (s - 1) * kBlock << ", but the file has "
        << b.size() << " bytes";
    }
    ctx.Fail(m.str());
  }
  if (data_start_block != header_data_start) {
    src.warnings.push_back("header word 9 (data start " + std::to_string(header_data_start) +
                           ") disagrees with the file size; POINT:DATA_START " +
                           std::to_string(data_start_block) + " is used");
  } else if (starts.size() > 1 || !wrong_data_start.empty()) {
    src.warnings.push_back("POINT:DATA_START (" + (starts.size() > 1 ? std::to_string(starts[1]) : wrong_data_start) +
                           ") is wrong; header word 9 (" + std::to_string(header_data_start) +
                           ") agrees with the file size and is used");
  }
  if (num_frames > 0x7FFFFFFFull) ctx.Fail("absurd frame count " + std::to_string(num_frames));
  if (num_frames > 65535 && start_field && end_field && *end_field >= *start_field &&
      *end_field - *start_field + 1 == num_frames) {
    first_frame = *start_field;
  }
  cap.first_frame = first_frame;

  cap.rate_hz = header_rate;
  if (!(cap.rate_hz > 0) || !std::isfinite(cap.rate_hz)) {
    if (auto r = NumberParam(params, "POINT", "RATE"); r && *r > 0) cap.rate_hz = *r;
  }

  // Units.
  double unit_scale = 1.0;
  if (const Parameter* u = params.Find("POINT", "UNITS"); u != nullptr && !u->AsStrings().empty()) {
    src.units_text = u->AsStrings().front();
    if (auto unit = ParseLengthUnit(src.units_text)) {
      src.units = *unit;
      unit_scale = MillimetresPer(*unit);
    } else {
      src.warnings.push_back("unknown POINT:UNITS '" + src.units_text + "'; millimetres assumed");
    }
  } else {
    src.warnings.push_back("no POINT:UNITS; millimetres assumed");
  }

  // Labels and the points to keep.
  std::vector<std::string> raw_labels = ConcatenatedStrings(params, "POINT", "LABELS");
  std::vector<std::string> raw_desc = ConcatenatedStrings(params, "POINT", "DESCRIPTIONS");
  if (raw_labels.size() < num_points) {
    src.warnings.push_back(std::to_string(num_points - raw_labels.size()) +
                           " points have no label and were named Point<N>");
  }
  std::set<std::string> non_markers;
  for (const char* list : {"ANGLES", "FORCES", "MOMENTS", "POWERS", "MODELED", "REACTIONS"}) {
    if (const Parameter* p = params.Find("POINT", list)) {
      for (auto& s : p->AsStrings()) non_markers.insert(s);
    }
  }
  std::vector<int> kept;  // file indices of kept points
  std::vector<std::string> labels;
  for (std::size_t i = 0; i < num_points; ++i) {
    std::string label = i < raw_labels.size() ? internal::Trim(raw_labels[i]) : "";
    if (label.empty()) label = internal::UnnamedPointLabel(i);
    if (!options.keep_non_markers && non_markers.count(label) != 0) {
      src.excluded_points.push_back(label);
      continue;
    }
    kept.push_back(static_cast<int>(i));
    labels.push_back(options.strip_subject_prefix ? internal::StripSubjectPrefix(label) : label);
  }
  cap.labels = internal::MakeUnique(labels, &src.warnings);
  for (int i : kept) {
    cap.descriptions.push_back(static_cast<std::size_t>(i) < raw_desc.size() ? raw_desc[i] : "");
  }

  // The samples.
  const int nm = static_cast<int>(kept.size());
  const int nf = static_cast<int>(num_frames);
  cap.points = Trajectories(nm, nf);
  const std::size_t ns = static_cast<std::size_t>(nm) * static_cast<std::size_t>(nf);
  const bool quality = options.keep_quality;
  if (quality) {
    cap.residual_steps.assign(ns, 0);
    cap.camera_masks.assign(ns, 0);
  }
  const double abs_scale = std::abs(scale);
  cap.c3d_point_scale = abs_scale * unit_scale;
  const double coord_scale = (is_float ? 1.0 : scale) * unit_scale;
  const std::uint8_t* data = &b[(data_start_block - 1) * kBlock];
  // Chunks of frames are decoded in turn by DecodeSamples (markers shared out over threads within
  // a chunk, each thread writing only its own markers' samples), and a mapped file's pages are
  // released behind them.
  // A thread takes at least 65 536 samples (about 1 ms of decoding): the dense human's 129 x 4 000
  // read in 4.9-5.9 ms on two threads against 8.2-9.0 ms on one (at least 2^20 before).
  std::vector<std::size_t> offsets(kept.size());
  for (std::size_t k = 0; k < kept.size(); ++k) offsets[k] = static_cast<std::size_t>(kept[k]) * 4 * word_size;
  SampleBlock block;
  block.data = data;
  block.frame_bytes = frame_bytes;
  block.offsets = offsets.data();
  block.coord_scale = coord_scale;
  block.zero_is_missing = options.zero_is_missing;
  block.points = &cap.points;
  if (quality) block.residual_steps = cap.residual_steps.data(), block.camera_masks = cap.camera_masks.data();
  constexpr int kChunk = 16384;
  std::atomic<long> beyond_float{0};
  // Kept markers [k_begin, k_end) of frames [c0, c1), with the processor chosen once for the file
  // (`proc`, an integral_constant).
  auto decode_part = [&](auto proc, int c0, int c1, std::size_t k_begin, std::size_t k_end) {
    constexpr Processor kProcessor = decltype(proc)::value;
    const int kb = static_cast<int>(k_begin), ke = static_cast<int>(k_end);
    const long beyond = is_float ? DecodeSamples<kProcessor, true>(block, c0, c1, kb, ke)
                                 : DecodeSamples<kProcessor, false>(block, c0, c1, kb, ke);
    if (beyond > 0) beyond_float.fetch_add(beyond, std::memory_order_relaxed);
  };
  for (int c0 = 0; c0 < nf; c0 += kChunk) {
    const int c1 = std::min(nf, c0 + kChunk);
    internal::ParallelFor(static_cast<std::size_t>(nm), [&](std::size_t k_begin, std::size_t k_end) {
      switch (dec.processor()) {
        case Processor::kIntel:
          return decode_part(std::integral_constant<Processor, Processor::kIntel>{}, c0, c1, k_begin, k_end);
        case Processor::kDec: return decode_part(std::integral_constant<Processor, Processor::kDec>{}, c0, c1, k_begin, k_end);
        case Processor::kSgi: return decode_part(std::integral_constant<Processor, Processor::kSgi>{}, c0, c1, k_begin, k_end);
      }
    }, static_cast<std::size_t>(std::max(1, (1 << 16) / std::max(1, c1 - c0))));
    if (source != nullptr) {
      const std::size_t from = static_cast<std::size_t>(data - b.data()) + static_cast<std::size_t>(c0) * frame_bytes;
      source->Release(from, static_cast<std::size_t>(c1 - c0) * frame_bytes);
    }
  }
  internal::NoteBeyondFloat(beyond_float.load(), &cap);
  return cap;
}

}  // namespace fbm
