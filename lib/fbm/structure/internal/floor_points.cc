#include "fbm/structure/internal/floor_points.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace fbm::internal {
namespace {

typedef double V4 __attribute__((vector_size(32)));

// The height of point i along (nx, ny, nz), in Eigen's order for a 3-vector dot product.
[[gnu::always_inline]] inline double Height(const double* x, const double* y, const double* z, std::size_t i, double nx, double ny,
                                             double nz) {
  return (nx * x[i] + ny * y[i]) + nz * z[i];
}

// The heights of points i..i+3 along (vx, vy, vz) (each lane the direction) into the running
// minima *lo, four lanes at once. Inlined into each kernel's clones.
[[gnu::always_inline]] inline void LowerFour(const double* x, const double* y, const double* z, std::size_t i, const V4& vx,
                                              const V4& vy, const V4& vz, V4* lo) {
  V4 px, py, pz;
  std::memcpy(&px, x + i, sizeof px);
  std::memcpy(&py, y + i, sizeof py);
  std::memcpy(&pz, z + i, sizeof pz);
  const V4 h = (vx * px + vy * py) + vz * pz;
  *lo = h < *lo ? h : *lo;
}

// The lowest height along n of the points [begin, end), and `lowest` itself: running minima four
// at a time (GCC vector extensions: the minimum does not depend on the order in which it is
// taken), then the rest one by one.
[[gnu::always_inline]] inline double LowestOf(const double* __restrict x, const double* __restrict y, const double* __restrict z,
                                               std::size_t begin, std::size_t end, double nx, double ny, double nz, double lowest) {
  const V4 vx = {nx, nx, nx, nx}, vy = {ny, ny, ny, ny}, vz = {nz, nz, nz, nz};
  const double inf = std::numeric_limits<double>::infinity();
  V4 lo = {inf, inf, inf, inf};
  std::size_t i = begin;
  for (; i + 4 <= end; i += 4) LowerFour(x, y, z, i, vx, vy, vz, &lo);
  double m = lowest;
  for (int k = 0; k < 4; ++k) m = lo[k] < m ? lo[k] : m;
  for (; i < end; ++i) {
    const double h = Height(x, y, z, i, nx, ny, nz);
    m = h < m ? h : m;
  }
  return m;
}

// LowestHeights' kernel: one call for all frames (the AVX2 clone is chosen once per direction,
// not per frame).
[[gnu::target_clones("avx2", "default")]] void LowestHeightsKernel(const double* __restrict x, const double* __restrict y,
                                                                   const double* __restrict z, const std::size_t* __restrict offset,
                                                                   std::size_t frames, double nx, double ny, double nz,
                                                                   double* __restrict lowest) {
  const double inf = std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < frames; ++f) lowest[f] = LowestOf(x, y, z, offset[f], offset[f + 1], nx, ny, nz, inf);
}

// The points of the frames that overflow a cap's slots, beyond them, into their lowest heights.
[[gnu::target_clones("avx2", "default")]] void OverflowHeightsKernel(const double* __restrict x, const double* __restrict y,
                                                                     const double* __restrict z, const std::size_t* __restrict offset,
                                                                     const std::size_t* __restrict overflow, std::size_t count,
                                                                     std::size_t skip, double nx, double ny, double nz,
                                                                     double* __restrict lowest) {
  for (std::size_t j = 0; j < count; ++j) {
    const std::size_t k = overflow[j];
    lowest[k] = LowestOf(x, y, z, offset[k] + skip, offset[k + 1], nx, ny, nz, lowest[k]);
  }
}

// LowestHeights on slots: four frames at a time, the running minimum over the slots (the
// minimum does not depend on the order in which it is taken; a repeated point changes nothing),
// then the frames left one by one.
[[gnu::target_clones("avx2", "default")]] void SlotHeightsKernel(const double* __restrict x, const double* __restrict y,
                                                                 const double* __restrict z, std::size_t frames, int slots,
                                                                 double nx, double ny, double nz, double* __restrict lowest) {
  const V4 vx = {nx, nx, nx, nx}, vy = {ny, ny, ny, ny}, vz = {nz, nz, nz, nz};
  const double inf = std::numeric_limits<double>::infinity();
  std::size_t f = 0;
  for (; f + 4 <= frames; f += 4) {
    V4 lo = {inf, inf, inf, inf};
    for (int s = 0; s < slots; ++s) LowerFour(x, y, z, static_cast<std::size_t>(s) * frames + f, vx, vy, vz, &lo);
    std::memcpy(lowest + f, &lo, sizeof lo);
  }
  for (; f < frames; ++f) {
    double m = inf;
    for (int s = 0; s < slots; ++s) {
      const double h = Height(x, y, z, static_cast<std::size_t>(s) * frames + f, nx, ny, nz);
      m = h < m ? h : m;
    }
    lowest[f] = m;
  }
}

// The slots of a cap (FramePoints::slots): as many as cover all but a sixteenth of the frames,
// the frames with more points listed as overflow; none when that takes more than 4 (the points
// frame by frame then). The vertical alone with at most 4 slots, against none: 9.1 -> 8.2 ms on
// TESTAPI.c3d, 15.7 -> 13.8 ms on PiG_Motion-FlatFoot-Full.c3d, 15.2 -> 14.3 ms on Vicon.c3d,
// level on the dense human (12.7 / 12.5 ms); with at most 8, that one took 13.0 ms.
void FillSlots(FramePoints* cap) {
  const std::size_t frames = cap->NumFrames();
  constexpr int kMaxSlots = 4;
  std::size_t more_than[kMaxSlots + 1] = {};  // frames with more than s points
  for (std::size_t k = 0; k < frames; ++k) {
    const std::size_t n = cap->offset[k + 1] - cap->offset[k];
    for (int s = 0; s <= kMaxSlots; ++s) more_than[s] += n > static_cast<std::size_t>(s);
  }
  int slots = 1;
  while (slots <= kMaxSlots && 16 * more_than[slots] > frames) ++slots;
  cap->overflow.clear();
  if (slots > kMaxSlots) {
    cap->slots = 0;
    return;
  }
  cap->slots = slots;
  const std::size_t size = static_cast<std::size_t>(slots) * frames;
  if (cap->sx.size() < size) cap->sx.resize(size), cap->sy.resize(size), cap->sz.resize(size);
  for (std::size_t k = 0; k < frames; ++k) {
    const std::size_t begin = cap->offset[k], n = cap->offset[k + 1] - begin;
    for (int s = 0; s < slots; ++s) {
      const std::size_t from = begin + (static_cast<std::size_t>(s) < n ? static_cast<std::size_t>(s) : 0);
      const std::size_t to = static_cast<std::size_t>(s) * frames + k;
      cap->sx[to] = cap->x[from], cap->sy[to] = cap->y[from], cap->sz[to] = cap->z[from];
    }
    if (n > static_cast<std::size_t>(slots)) cap->overflow.push_back(k);
  }
}

// CapPoints' kernel, frame by frame: the heights along the centre, a lowest point q, each point's
// bound and whether it is kept, then the kept points copied (eight at a time skipped when none of
// them is kept, as most are not).
[[gnu::target_clones("avx2", "default")]] void CapKernel(const FramePoints& all, double cx, double cy, double cz, double chord,
                                                         double* __restrict kx, double* __restrict ky, double* __restrict kz,
                                                         std::size_t* __restrict offset, double* __restrict h,
                                                         std::uint8_t* __restrict keep) {
  const double *__restrict x = all.x.data(), *__restrict y = all.y.data(), *__restrict z = all.z.data();
  const double inf = std::numeric_limits<double>::infinity();
  std::size_t kept = 0;
  for (std::size_t k = 0; k < all.NumFrames(); ++k) {
    const std::size_t begin = all.offset[k], n = all.offset[k + 1] - begin;
    const double *__restrict fx = x + begin, *__restrict fy = y + begin, *__restrict fz = z + begin;
    for (std::size_t i = 0; i < n; ++i) h[i] = Height(fx, fy, fz, i, cx, cy, cz);
    V4 low4 = {inf, inf, inf, inf};  // running minima in four lanes, as LowestHeights
    std::size_t i = 0;
    for (; i + 4 <= n; i += 4) {
      V4 hi;
      std::memcpy(&hi, h + i, sizeof hi);
      low4 = hi < low4 ? hi : low4;
    }
    double lowest = inf;
    for (int l = 0; l < 4; ++l) lowest = low4[l] < lowest ? low4[l] : lowest;
    for (; i < n; ++i) lowest = h[i] < lowest ? h[i] : lowest;
    std::size_t q = 0;  // a lowest point (any point would do for the bound; the lowest makes it tight)
    while (q + 1 < n && !(h[q] == lowest)) ++q;
    const double qx = fx[q], qy = fy[q], qz = fz[q], limit = all.margin[k];
    for (std::size_t j = 0; j < n; ++j) {
      const double dx = fx[j] - qx, dy = fy[j] - qy, dz = fz[j] - qz;
      const double bound = ((cx * dx + cy * dy) + cz * dz) - chord * std::sqrt((dx * dx + dy * dy) + dz * dz);
      keep[j] = !(bound > limit);
    }
    std::size_t j = 0;
    for (; j + 8 <= n; j += 8) {
      std::uint64_t eight;
      std::memcpy(&eight, keep + j, sizeof eight);
      if (eight == 0) continue;
      for (std::size_t t = j; t < j + 8; ++t) {
        if (keep[t]) kx[kept] = fx[t], ky[kept] = fy[t], kz[kept] = fz[t], ++kept;
      }
    }
    for (; j < n; ++j) {
      if (keep[j]) kx[kept] = fx[j], ky[kept] = fy[j], kz[kept] = fz[j], ++kept;
    }
    offset[k + 1] = kept;
  }
}

}  // namespace

// Filled marker by marker, each marker's samples read in the order they are stored.
FramePoints::FramePoints(const Trajectories& t, int step) {
  const int M = t.NumMarkers(), N = t.NumFrames();
  std::vector<int> sampled, valid;
  for (int f = 0; f < N; f += step) sampled.push_back(f);
  valid.assign(sampled.size(), 0);
  for (int m = 0; m < M; ++m) {
    const std::uint8_t* ok = t.MarkerValidity(m);
    for (std::size_t k = 0; k < sampled.size(); ++k) valid[k] += ok[sampled[k]];
  }
  std::vector<int> kept;  // the sampled frames' indices that are used
  for (std::size_t k = 0; k < sampled.size(); ++k) {
    if (2 * valid[k] >= M && valid[k] > 0) {
      kept.push_back(sampled[k]);
      offset.push_back(offset.back() + static_cast<std::size_t>(valid[k]));
    }
  }
  x.resize(offset.back()), y.resize(offset.back()), z.resize(offset.back());
  std::vector<std::size_t> next(offset.begin(), offset.end() - 1);
  for (int m = 0; m < M; ++m) {
    const std::uint8_t* ok = t.MarkerValidity(m);
    const float* xyz = t.MarkerData(m);
    for (std::size_t k = 0; k < kept.size(); ++k) {
      const auto f = static_cast<std::size_t>(kept[k]);
      if (!ok[f]) continue;
      const std::size_t i = next[k]++;
      x[i] = xyz[3 * f], y[i] = xyz[3 * f + 1], z[i] = xyz[3 * f + 2];
    }
  }
  margin.resize(NumFrames());
  for (std::size_t k = 0; k < NumFrames(); ++k) {
    double size = 0;
    for (std::size_t i = offset[k]; i < offset[k + 1]; ++i) size = std::max(size, std::abs(x[i]) + std::abs(y[i]) + std::abs(z[i]));
    margin[k] = 1e-9 * size;
  }
}

void LowestHeights(const FramePoints& frames, const Eigen::Vector3d& n, double* lowest) {
  if (frames.slots == 0) {
    LowestHeightsKernel(frames.x.data(), frames.y.data(), frames.z.data(), frames.offset.data(), frames.NumFrames(), n.x(), n.y(),
                        n.z(), lowest);
    return;
  }
  SlotHeightsKernel(frames.sx.data(), frames.sy.data(), frames.sz.data(), frames.NumFrames(), frames.slots, n.x(), n.y(), n.z(),
                    lowest);
  OverflowHeightsKernel(frames.x.data(), frames.y.data(), frames.z.data(), frames.offset.data(), frames.overflow.data(),
                        frames.overflow.size(), static_cast<std::size_t>(frames.slots), n.x(), n.y(), n.z(), lowest);
}

std::vector<Eigen::Vector3d> ContactPoints(const FramePoints& frames, const Eigen::Vector3d& n) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(frames.NumFrames());
  for (std::size_t k = 0; k < frames.NumFrames(); ++k) {
    std::size_t lo = frames.offset[k];
    double lowest = n.dot(frames.Point(lo));
    for (std::size_t i = lo + 1; i < frames.offset[k + 1]; ++i) {
      const double h = n.dot(frames.Point(i));
      if (h < lowest) lo = i, lowest = h;
    }
    out.push_back(frames.Point(lo));
  }
  return out;
}

void CapPoints(const FramePoints& all, const Eigen::Vector3d& centre, double chord, FramePoints* cap, std::vector<double>* scratch) {
  const std::size_t total = all.x.size();
  if (cap->x.size() < total) cap->x.resize(total), cap->y.resize(total), cap->z.resize(total);
  cap->offset.resize(all.offset.size());
  cap->offset[0] = 0;
  cap->margin = all.margin;
  std::size_t most = 0;  // the largest frame
  for (std::size_t k = 0; k < all.NumFrames(); ++k) most = std::max(most, all.offset[k + 1] - all.offset[k]);
  if (scratch->size() < 2 * most) scratch->resize(2 * most);  // the heights, then the keep bytes
  CapKernel(all, centre.x(), centre.y(), centre.z(), chord, cap->x.data(), cap->y.data(), cap->z.data(), cap->offset.data(),
            scratch->data(), reinterpret_cast<std::uint8_t*>(scratch->data() + most));
  FillSlots(cap);
}

const FramePoints& NearbyPoints::For(const Eigen::Vector3d& n) {
  if (!caps_) return all_;
  if (!built_ || !((n - centre_).norm() <= kChord)) {
    CapPoints(all_, n, kChord, &cap_, &scratch_);
    centre_ = n, built_ = true;
  }
  return cap_;
}

}  // namespace fbm::internal
