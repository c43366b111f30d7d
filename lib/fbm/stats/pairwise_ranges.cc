#include "fbm/stats/pairwise_ranges.h"

#include <atomic>
#include <cmath>
#include <limits>
#include <thread>

#include "fbm/core/error.h"
#include "fbm/stats/internal/pair_kernels.h"
#include "fbm/stats/streaming_tails.h"

namespace fbm {
namespace {

// Markers per tile and frames per block: a tile pair's blocks (2 x 16 markers x 7 arrays x 512
// frames of doubles, 900 KB) stay in L2 while its 256 pairs are computed, and each position is
// read from memory once per tile pair instead of once per pair.
constexpr int kTile = 16;
constexpr std::size_t kBlock = 512;

// The blocks of the markers of one tile.
struct TileBlocks {
  std::vector<double> storage;
  std::vector<internal::MarkerBlock> blocks;

  explicit TileBlocks(int markers) : storage(static_cast<std::size_t>(markers) * internal::kMarkerBlockArrays * kBlock) {
    for (int m = 0; m < markers; ++m) {
      double* base = &storage[static_cast<std::size_t>(m) * internal::kMarkerBlockArrays * kBlock];
      blocks.push_back({base, base + kBlock, base + 2 * kBlock, base + 3 * kBlock, base + 4 * kBlock, base + 5 * kBlock,
                        base + 6 * kBlock});
    }
  }
};

}  // namespace

bool PairwiseRangeOptions::IsValid(std::string* error) const {
  auto levels_ok = [](double lo, double hi) { return lo >= 0 && lo < hi && hi <= 100; };
  if (gradient_lag_frames < 1) {
    *error = "gradient_lag_frames must be >= 1";
    return false;
  }
  if (!levels_ok(distance_low_percent, distance_high_percent)) {
    *error = "distance percentile levels must satisfy 0 <= low < high <= 100";
    return false;
  }
  if (!levels_ok(coherence_low_percent, coherence_high_percent)) {
    *error = "coherence percentile levels must satisfy 0 <= low < high <= 100";
    return false;
  }
  if (min_common_frames < 1) {
    *error = "min_common_frames must be at least 1";
    return false;
  }
  if (num_threads < 0) {
    *error = "num_threads must be >= 0";
    return false;
  }
  return true;
}

PairwiseRanges ComputePairwiseRanges(const PairwiseRangeOptions& o, const Trajectories& t) {
  std::string error;
  if (!o.IsValid(&error)) throw Error("pairwise ranges: " + error);
  const int M = t.NumMarkers();
  const std::size_t N = static_cast<std::size_t>(t.NumFrames());
  PairwiseRanges r;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.distance_range = Eigen::MatrixXd::Constant(M, M, nan);
  r.coherence_range = Eigen::MatrixXd::Constant(M, M, nan);
  r.common_frames = Eigen::MatrixXi::Zero(M, M);
  r.gradient_frames = Eigen::MatrixXi::Zero(M, M);
  const bool sum_denominator = o.cosine == CosineDenominator::kSumOfNorms;
  const auto lag = static_cast<std::size_t>(o.gradient_lag_frames);
  const auto min_frames = static_cast<std::size_t>(o.min_common_frames);

  // Tile pairs (ta <= tb), shared out one at a time; each holds up to kTile^2 pairs.
  const int tiles = (M + kTile - 1) / kTile;
  std::vector<std::pair<int, int>> tile_pairs;
  for (int ta = 0; ta < tiles; ++ta) {
    for (int tb = ta; tb < tiles; ++tb) tile_pairs.emplace_back(ta, tb);
  }
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    TileBlocks a_blocks(kTile), b_blocks(kTile);
    std::vector<double> squared_distance(kBlock), coherence(kBlock);
    std::vector<StreamingTails> distance_tails(kTile * kTile), coherence_tails(kTile * kTile);
    while (true) {
      const std::size_t job = next.fetch_add(1);
      if (job >= tile_pairs.size() || N == 0) return;
      const auto [ta, tb] = tile_pairs[job];
      const int a0 = ta * kTile, a1 = std::min(M, a0 + kTile), b0 = tb * kTile, b1 = std::min(M, b0 + kTile);
      const bool same_tile = ta == tb;
      for (int a = a0; a < a1; ++a) {
        for (int b = std::max(b0, a + 1); b < b1; ++b) {
          const int k = (a - a0) * kTile + (b - b0);
          distance_tails[k].Reset(N, o.distance_low_percent, o.distance_high_percent, o.quantile);
          coherence_tails[k].Reset(N, o.coherence_low_percent, o.coherence_high_percent, o.quantile);
        }
      }
      for (std::size_t first = 0; first < N; first += kBlock) {
        const std::size_t count = std::min(kBlock, N - first);
        for (int a = a0; a < a1; ++a) internal::FillMarkerBlock(t.MarkerData(a), first, count, lag, a_blocks.blocks[a - a0]);
        if (!same_tile) {
          for (int b = b0; b < b1; ++b) internal::FillMarkerBlock(t.MarkerData(b), first, count, lag, b_blocks.blocks[b - b0]);
        }
        const TileBlocks& bb = same_tile ? a_blocks : b_blocks;
        for (int a = a0; a < a1; ++a) {
          for (int b = std::max(b0, a + 1); b < b1; ++b) {
            internal::PairBlockValues(a_blocks.blocks[a - a0], bb.blocks[b - b0], count, sum_denominator, squared_distance.data(),
                                      coherence.data());
            const int k = (a - a0) * kTile + (b - b0);
            distance_tails[k].Add(squared_distance.data(), count);
            coherence_tails[k].Add(coherence.data(), count);
          }
        }
      }
      for (int a = a0; a < a1; ++a) {
        for (int b = std::max(b0, a + 1); b < b1; ++b) {
          const int k = (a - a0) * kTile + (b - b0);
          const std::size_t ne = distance_tails[k].Count(), nc = coherence_tails[k].Count();
          // Each pair's cells are written by this thread only.
          r.common_frames(a, b) = r.common_frames(b, a) = static_cast<int>(ne);
          r.gradient_frames(a, b) = r.gradient_frames(b, a) = static_cast<int>(nc);
          if (ne < min_frames || nc < min_frames) continue;
          // The order statistics of the squared distances are the squares of the distances'.
          const double re = distance_tails[k].Range([](double x) { return std::sqrt(x); });
          const double rc = coherence_tails[k].Range();
          r.distance_range(a, b) = r.distance_range(b, a) = re;
          r.coherence_range(a, b) = r.coherence_range(b, a) = rc;
        }
      }
    }
  };
  const int threads = o.num_threads > 0 ? o.num_threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int k = 1; k < std::min<int>(threads, static_cast<int>(tile_pairs.size())); ++k) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();

  for (int m = 0; m < M; ++m) {
    r.distance_range(m, m) = 0.0;
    r.coherence_range(m, m) = 0.0;
    r.common_frames(m, m) = t.NumValid(m);
  }
  for (int a = 0; a < M; ++a) {
    for (int b = a + 1; b < M; ++b) {
      if (std::isnan(r.distance_range(a, b))) r.unknown_pairs.emplace_back(a, b);
    }
  }
  return r;
}

}  // namespace fbm
