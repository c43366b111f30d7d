#include "tests/benchmarks/bare_pass.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

namespace fbm::bench {
namespace {

[[gnu::target_clones("avx2", "default")]] void MinMax(const float* ax, const float* ay, const float* az, const float* bx,
                                                                  const float* by, const float* bz, std::size_t n, float* lo, float* hi) {
  float mn = *lo, mx = *hi;
  for (std::size_t i = 0; i < n; ++i) {
    const float dx = ax[i] - bx[i], dy = ay[i] - by[i], dz = az[i] - bz[i];
    const float d2 = dx * dx + dy * dy + dz * dz;
    mn = d2 < mn ? d2 : mn;
    mx = d2 > mx ? d2 : mx;
  }
  *lo = mn;
  *hi = mx;
}

}  // namespace

BarePassData PrepareBarePass(const Trajectories& t) {
  BarePassData d;
  d.markers = t.NumMarkers();
  d.frames = static_cast<std::size_t>(t.NumFrames());
  d.xyz.resize(static_cast<std::size_t>(d.markers));
  for (int m = 0; m < d.markers; ++m) {
    d.xyz[m].resize(3 * d.frames);
    const float* p = t.MarkerData(m);
    for (std::size_t f = 0; f < d.frames; ++f) {
      for (int c = 0; c < 3; ++c) d.xyz[m][c * d.frames + f] = p[3 * f + c];
    }
  }
  return d;
}

double BarePass(const BarePassData& d, int threads) {
  constexpr int kTile = 16;
  constexpr std::size_t kBlock = 512;
  const int M = d.markers;
  const std::size_t N = d.frames;
  const int tiles = (M + kTile - 1) / kTile;
  std::atomic<int> next{0};
  std::vector<double> partial(static_cast<std::size_t>(threads), 0.0);
  auto worker = [&](int id) {
    std::vector<float> lo(kTile * kTile), hi(kTile * kTile);
    for (int job; (job = next.fetch_add(1)) < tiles * tiles;) {
      const int ta = job / tiles, tb = job % tiles;
      if (tb < ta) continue;
      std::fill(lo.begin(), lo.end(), INFINITY);
      std::fill(hi.begin(), hi.end(), -INFINITY);
      for (std::size_t first = 0; first < N; first += kBlock) {
        const std::size_t count = std::min(kBlock, N - first);
        for (int a = ta * kTile; a < std::min(M, ta * kTile + kTile); ++a) {
          for (int b = std::max(tb * kTile, a + 1); b < std::min(M, tb * kTile + kTile); ++b) {
            const float *ax = &d.xyz[a][first], *bx = &d.xyz[b][first];
            const int k = (a - ta * kTile) * kTile + (b - tb * kTile);
            MinMax(ax, ax + N, ax + 2 * N, bx, bx + N, bx + 2 * N, count, &lo[k], &hi[k]);
          }
        }
      }
      for (int k = 0; k < kTile * kTile; ++k) {
        if (hi[k] >= lo[k]) partial[id] += std::sqrt(hi[k]) - std::sqrt(lo[k]);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(worker, k);
  worker(0);
  for (auto& th : pool) th.join();
  double sum = 0;
  for (double v : partial) sum += v;
  return sum;
}

}  // namespace fbm::bench
