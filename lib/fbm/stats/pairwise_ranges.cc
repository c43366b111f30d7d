#include "fbm/stats/pairwise_ranges.h"

#include <algorithm>
#include <array>
#include <bit>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <memory_resource>

#include "fbm/core/error.h"
#include "fbm/core/internal/parallel.h"
#include "fbm/stats/internal/counted_selection.h"
#include "fbm/stats/internal/pair_kernels.h"
#include "fbm/stats/internal/select.h"
#include "fbm/stats/streaming_tails.h"

namespace fbm {
namespace {

// Markers per tile and frames per block: a tile pair's filter blocks (2 x 32 markers x 256 frames
// x 7 floats and 2 bytes, 480 KB) stay in L2 while its 1 024 pairs are computed, and each
// position is read from memory once per tile pair instead of once per pair. Tiles of 32 rather
// than 16 halve how often the capture is read (at 1 000 x 100 000 it is far larger than any cache
// and the filling was a third of the time): R^E alone 66 -> 56 s there, 400 x 30 000 5.2 -> 4.9
// s (auto) and 8.2 -> 7.1 s (paper); tiles of 64 (blocks of 128) and blocks of 512 were slower.
constexpr int kTile = 32;
constexpr std::size_t kBlock = 256;
static_assert(kBlock % 64 == 0, "a block starts at a word of the validity bits");
// Series of at least kSampleFrom frames first look at about kSampleSize evenly spaced frames
// (every 16th at least): the sample's order statistics beyond the rank a tail needs seed its
// threshold, so that the full pass keeps a few times the values it must instead of every value
// of a trend towards the extremes. A seed that proves too tight (StreamingTails::Exact) makes
// the pair run again (kSecondLooseness). From 256 frames (16 samples) on, seeding paid at every
// size of the benchmark sweep (1 000 markers x 1 000 frames: 3.8 s unseeded, 2.0 s seeded).
// About 1 024 rather than 512 samples: at 400 x 30 000 (R^E and R^c) the pairs offered 561 and
// 1 090 exact values to their tails instead of 687 and 1 283, 1.4 % of them ran again instead of
// 3.9 %, and the pass took 2.23 s against 2.29-2.38 s (alternating); R^E alone was level (0.87-0.89
// s); 768 and 1 536 were no better. Below 16 384 frames the stride's floor of 16 decides.
constexpr std::size_t kSampleFrom = 256;
constexpr std::size_t kSampleSize = 1024;
// The seeds sit at 1.5 times the ranks a tail needs; a pair whose seed proves too tight runs again
// seeded at 4 times, and only if that fails too, unseeded. At 400 x 30 000 (R^E alone) the
// seeds at twice the ranks (the rule before, with no second chance) kept 2.7 times the values a
// tail needs and 0.06 % of the pairs ran again; at 1.5 times 2.8 % run again, none a third time,
// and the whole pass took 1.12 s against 1.21 s (the same run; both exact).
constexpr double kFirstLooseness = 1.5;
constexpr double kSecondLooseness = 4.0;

// The blocks of the markers of one tile, `length` frames each: the float arrays and the gradient's
// usability bytes of the filter (FillFilterBlock), or the double arrays of the exact values
// (FillMarkerBlock, for the samples); the other pointers stay null. Not zeroed: the kernels read
// only what the fills wrote.
struct TileBlocks {
  enum class Kind { kFilter, kExact };
  template <typename T>
  using Buffer = std::vector<T, internal::DefaultInitAllocator<T>>;
  Buffer<double> doubles;
  Buffer<float> floats;
  Buffer<std::uint8_t> bytes;
  std::vector<internal::MarkerBlock> blocks;

  TileBlocks(int markers, std::size_t length, Kind kind) {
    const auto m = static_cast<std::size_t>(markers);
    if (kind == Kind::kExact) {
      doubles.resize(m * internal::kMarkerBlockDoubles * length);
    } else {
      floats.resize(m * internal::kMarkerBlockFloats * length);
      bytes.resize(m * internal::kMarkerBlockBytes * length);
    }
    for (std::size_t k = 0; k < m; ++k) {
      internal::MarkerBlock b{};
      if (kind == Kind::kExact) {
        double* d = &doubles[k * internal::kMarkerBlockDoubles * length];
        b.x = d, b.y = d + length, b.z = d + 2 * length, b.gx = d + 3 * length, b.gy = d + 4 * length, b.gz = d + 5 * length,
        b.norm = d + 6 * length;
      } else {
        float* f = &floats[k * internal::kMarkerBlockFloats * length];
        b.fx = f, b.fy = f + length, b.fz = f + 2 * length, b.fux = f + 3 * length, b.fuy = f + 4 * length,
        b.fuz = f + 5 * length, b.fnorm = f + 6 * length, b.gradient_ok = &bytes[k * internal::kMarkerBlockBytes * length];
      }
      blocks.push_back(b);
    }
  }
};

// Offers the exact values at the flagged frames of a block (PairBlockFlags' bits) to the tails.
template <typename Exact>
void OfferFlagged(const std::uint64_t* flags, std::size_t count, Exact exact, std::vector<double>* scratch, StreamingTails* tails) {
  scratch->clear();
  for (std::size_t w = 0; w < (count + 63) / 64; ++w) {
    for (std::uint64_t word = flags[w]; word != 0; word &= word - 1) {
      scratch->push_back(exact(64 * w + static_cast<std::size_t>(std::countr_zero(word))));
    }
  }
  if (!scratch->empty()) tails->Offer(scratch->data(), scratch->size());
}

// The values of `sample` ranked `from_low` from the bottom and `from_high` from the top, NaN
// skipped; false when there are too few. By counting (internal/counted_selection.h) when it can;
// otherwise, for ranks of a few, one pass keeps the lowest and highest few in order, and deeper
// ranks by selection. All give the same two values.
bool SampleThresholds(std::vector<double>& sample, std::size_t from_low, std::size_t from_high, double* below, double* above) {
  // Both ranks by counting when the sample allows (64-8 192 values, none missing): at 400 x
  // 30 000 the pass took 1.97-1.99 s against 2.00-2.04 s with the few kept in order below.
  if (sample.size() > from_low + from_high + 1) {
    const std::size_t top = sample.size() - 1 - from_high;
    const internal::RankPair ranks[2] = {{from_low, from_low}, {top, top}};
    double x[2], unused[2];
    if (internal::CountedOrderStatistics(sample, ranks, x, unused)) {
      *below = x[0];
      *above = x[1];
      return *below < *above;
    }
  }
  constexpr std::size_t kFew = 16;
  if (from_low < kFew && from_high < kFew) {
    std::array<double, kFew> low{}, high{};  // ascending, descending
    const std::size_t keep_low = from_low + 1, keep_high = from_high + 1;
    std::size_t n_low = 0, n_high = 0, valid = 0;
    auto insert = [](std::array<double, kFew>& kept, std::size_t& n, std::size_t keep, double x, auto before) {
      if (n == keep && !before(x, kept[n - 1])) return;
      std::size_t p = n < keep ? n++ : n - 1;
      for (; p > 0 && before(x, kept[p - 1]); --p) kept[p] = kept[p - 1];
      kept[p] = x;
    };
    for (const double x : sample) {
      if (x != x) continue;
      ++valid;
      insert(low, n_low, keep_low, x, std::less<>());
      insert(high, n_high, keep_high, x, std::greater<>());
    }
    if (valid <= from_low + from_high + 1) return false;
    *below = low[from_low];
    *above = high[from_high];
    return *below < *above;
  }
  sample.erase(std::remove_if(sample.begin(), sample.end(), [](double x) { return x != x; }), sample.end());
  if (sample.size() <= from_low + from_high + 1) return false;
  const std::size_t top = sample.size() - 1 - from_high;
  internal::SelectKth(sample.data(), sample.size(), from_low);
  *below = sample[from_low];
  // Every value after from_low is at least *below, and the top's rank lies among them.
  const std::size_t after = from_low + 1;
  internal::SelectKth(sample.data() + after, sample.size() - after, top - after);
  *above = sample[top];
  return *below < *above;
}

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

  // Each marker's frames with a position and with a gradient, as bits: a pair's counts of frames
  // where both are known are popcounts of the AND of its two markers' words, block by block.
  const std::size_t words = (N + 63) / 64;
  std::vector<std::uint64_t> position_bits(static_cast<std::size_t>(M) * words), gradient_bits(position_bits.size());
  internal::ParallelFor(static_cast<std::size_t>(M), [&](std::size_t b, std::size_t e) {
    for (std::size_t m = b; m < e; ++m) {
      internal::FillValidityBits(t.MarkerData(static_cast<int>(m)), N, lag, &position_bits[m * words], &gradient_bits[m * words]);
    }
  }, 1, static_cast<unsigned>(o.num_threads));
  auto common = [&](const std::vector<std::uint64_t>& bits, int a, int b, std::size_t first, std::size_t count) {
    return internal::CountCommonBits(&bits[static_cast<std::size_t>(a) * words], &bits[static_cast<std::size_t>(b) * words], first / 64,
                                     (first + count + 63) / 64);
  };

  // Tile pairs (ta <= tb), shared out one at a time; each holds up to kTile^2 pairs.
  const int tiles = (M + kTile - 1) / kTile;
  std::vector<std::pair<int, int>> tile_pairs;
  for (int ta = 0; ta < tiles; ++ta) {
    for (int tb = ta; tb < tiles; ++tb) tile_pairs.emplace_back(ta, tb);
  }
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    TileBlocks a_blocks(kTile, kBlock, TileBlocks::Kind::kFilter), b_blocks(kTile, kBlock, TileBlocks::Kind::kFilter);
    const std::size_t stride = std::max<std::size_t>(16, N / kSampleSize);
    const std::size_t sample_length = N >= kSampleFrom ? (N + stride - 1) / stride : 0;
    const int sampled = sample_length > 0 ? kTile : 0;
    TileBlocks a_sample(sampled, sample_length, TileBlocks::Kind::kExact), b_sample(sampled, sample_length, TileBlocks::Kind::kExact);
    // The sample's exact values; SampleThresholds reorders and shortens them.
    std::vector<double> squared_distance, coherence;
    // The tails' buffers together on huge pages (about 100 MB per thread at 100 000 frames, each
    // tail's end touched in turn for every block): at 1 000 x 100 000 (paper) 50.4 / 51.2 -> 48.3 /
    // 50.5 s alternating, about what glibc's own huge-page arenas (GLIBC_TUNABLES=glibc.malloc.hugetlb=1) gave.
    internal::HugePageResource huge_pages;
    const std::size_t most = std::max<std::size_t>(N, 1);  // (no frames: no tail is used)
    std::size_t tail_values = StreamingTails::ReservedValues(most, o.distance_low_percent, o.distance_high_percent, o.quantile);
    if (o.coherence) tail_values += StreamingTails::ReservedValues(most, o.coherence_low_percent, o.coherence_high_percent, o.quantile);
    // The reservations of a tile's tails and a few huge pages more for the buffers that grow
    // (a block offers more than the reserve's margin once a tail is near its compaction).
    std::pmr::monotonic_buffer_resource tail_memory(kTile * kTile * tail_values * sizeof(double) + 4 * internal::kHugePage,
                                                    &huge_pages);
    std::vector<StreamingTails> distance_tails, coherence_tails;
    distance_tails.reserve(kTile * kTile);
    for (int k = 0; k < kTile * kTile; ++k) distance_tails.emplace_back(&tail_memory);
    if (o.coherence) {
      coherence_tails.reserve(kTile * kTile);
      for (int k = 0; k < kTile * kTile; ++k) coherence_tails.emplace_back(&tail_memory);
    }
    // Each pair's frames with both gradients defined: needed without R^c too (a pair needs
    // enough of them either way), and then no coherence tail is allocated.
    std::vector<std::size_t> gradient_count(kTile * kTile);
    // Each pair's filter bounds as last converted to float (NaN: none yet; Reset starts them again).
    std::vector<internal::FilterBounds> bounds_seen(kTile * kTile);
    std::vector<internal::FloatBounds> float_bounds(kTile * kTile);
    std::vector<std::pair<int, int>> pairs, again;
    std::vector<std::uint64_t> distance_flag(kBlock / 64), coherence_flag(kBlock / 64);
    std::vector<double> offered;
    // Streams every block of the listed pairs through their tails.
    auto stream = [&](const std::vector<std::pair<int, int>>& list, int a0, int b0, bool same_tile) {
      for (std::size_t first = 0; first < N; first += kBlock) {
        const std::size_t count = std::min(kBlock, N - first);
        std::array<bool, kTile> filled_a{}, filled_b{};  // each marker the list needs, once per block
        for (const auto& [a, b] : list) {
          if (!filled_a[a - a0]) {
            internal::FillFilterBlock(t.MarkerData(a), first, count, lag, a_blocks.blocks[a - a0], o.coherence);
            filled_a[a - a0] = true;
          }
          if (!same_tile && !filled_b[b - b0]) {
            internal::FillFilterBlock(t.MarkerData(b), first, count, lag, b_blocks.blocks[b - b0], o.coherence);
            filled_b[b - b0] = true;
          }
        }
        if (same_tile) {  // b's block is a's tile's
          for (const auto& [a, b] : list) {
            if (!filled_a[b - a0]) {
              internal::FillFilterBlock(t.MarkerData(b), first, count, lag, a_blocks.blocks[b - a0], o.coherence);
              filled_a[b - a0] = true;
            }
          }
        }
        const TileBlocks& bb = same_tile ? a_blocks : b_blocks;
        for (const auto& [a, b] : list) {
          const internal::MarkerBlock &ma = a_blocks.blocks[a - a0], &mb = bb.blocks[b - b0];
          const int k = (a - a0) * kTile + (b - b0);
          StreamingTails& dt = distance_tails[k];
          // The float filter flags the frames that may matter; only those are computed exactly.
          internal::FilterBounds bounds{dt.SmallThreshold(), dt.LargeThreshold(), 0, 0};
          if (o.coherence) {
            bounds.coherence_low = coherence_tails[k].SmallThreshold();
            bounds.coherence_high = coherence_tails[k].LargeThreshold();
          }
          internal::FilterBounds& seen = bounds_seen[k];
          if (!(seen.distance_low == bounds.distance_low && seen.distance_high == bounds.distance_high &&
                seen.coherence_low == bounds.coherence_low && seen.coherence_high == bounds.coherence_high)) {
            seen = bounds;
            float_bounds[k] = internal::ToFloatBounds(bounds);
          }
          internal::PairBlockFlags(ma, mb, count, sum_denominator, float_bounds[k], distance_flag.data(),
                                   o.coherence ? coherence_flag.data() : nullptr);
          dt.AddCount(common(position_bits, a, b, first, count));
          // Without R^c too: a pair needs enough frames with both gradients defined either way.
          const std::size_t gradients = common(gradient_bits, a, b, first, count);
          gradient_count[k] += gradients;
          if (o.coherence) coherence_tails[k].AddCount(gradients);
          const float *pa = t.MarkerData(a), *pb = t.MarkerData(b);
          OfferFlagged(distance_flag.data(), count,
                       [&](std::size_t i) { return internal::ExactSquaredDistance(pa, pb, first + i); }, &offered, &dt);
          if (!o.coherence) continue;
          OfferFlagged(coherence_flag.data(), count,
                       [&](std::size_t i) { return internal::ExactCoherence(pa, pb, first + i, lag, sum_denominator); }, &offered,
                       &coherence_tails[k]);
        }
      }
    };
    auto reset = [&](int a, int b, int a0, int b0) {
      const int k = (a - a0) * kTile + (b - b0);
      distance_tails[k].Reset(N, o.distance_low_percent, o.distance_high_percent, o.quantile);
      gradient_count[k] = 0;
      bounds_seen[k] = {NAN, NAN, NAN, NAN};
      if (o.coherence) coherence_tails[k].Reset(N, o.coherence_low_percent, o.coherence_high_percent, o.quantile);
    };
    while (true) {
      const std::size_t job = next.fetch_add(1);
      if (job >= tile_pairs.size() || N == 0) return;
      const auto [ta, tb] = tile_pairs[job];
      const int a0 = ta * kTile, a1 = std::min(M, a0 + kTile), b0 = tb * kTile, b1 = std::min(M, b0 + kTile);
      const bool same_tile = ta == tb;
      pairs.clear();
      for (int a = a0; a < a1; ++a) {
        for (int b = std::max(b0, a + 1); b < b1; ++b) pairs.emplace_back(a, b);
      }
      if (pairs.empty()) continue;
      for (const auto& [a, b] : pairs) reset(a, b, a0, b0);
      if (sample_length > 0) {
        for (int a = a0; a < a1; ++a) {
          internal::FillMarkerBlock(t.MarkerData(a), 0, sample_length, stride, lag, a_sample.blocks[a - a0], o.coherence);
        }
        if (!same_tile) {
          for (int b = b0; b < b1; ++b) {
            internal::FillMarkerBlock(t.MarkerData(b), 0, sample_length, stride, lag, b_sample.blocks[b - b0], o.coherence);
          }
        }
      }
      // Seeds each listed pair's tails from its sample at `looseness` times the ranks they need.
      auto seed = [&](const std::vector<std::pair<int, int>>& list, double looseness) {
        if (sample_length == 0) return;
        const TileBlocks& bs = same_tile ? a_sample : b_sample;
        for (const auto& [a, b] : list) {
          squared_distance.resize(sample_length);
          coherence.resize(sample_length);
          internal::PairBlockValues(a_sample.blocks[a - a0], bs.blocks[b - b0], sample_length, sum_denominator, squared_distance.data(),
                                    o.coherence ? coherence.data() : nullptr);
          const int k = (a - a0) * kTile + (b - b0);
          double below, above;
          for (auto [tails, values] : {std::pair{&distance_tails[k], &squared_distance},
                                       std::pair{o.coherence ? &coherence_tails[k] : nullptr, &coherence}}) {
            if (tails == nullptr) continue;
            auto rank = [&](std::size_t kept) {
              return static_cast<std::size_t>(looseness * static_cast<double>(kept) / static_cast<double>(stride)) + 2;
            };
            if (SampleThresholds(*values, rank(tails->KeptSmall()), rank(tails->KeptLarge()), &below, &above)) {
              tails->Seed(below, above);
            }
          }
        }
      };
      auto inexact = [&](const std::vector<std::pair<int, int>>& list) {
        std::vector<std::pair<int, int>> out;
        for (const auto& [a, b] : list) {
          const int k = (a - a0) * kTile + (b - b0);
          if (!distance_tails[k].Exact() || (o.coherence && !coherence_tails[k].Exact())) out.emplace_back(a, b);
        }
        return out;
      };
      seed(pairs, kFirstLooseness);
      stream(pairs, a0, b0, same_tile);
      again = inexact(pairs);
      if (!again.empty()) {  // a second chance from the same sample, looser, before none at all
        for (const auto& [a, b] : again) reset(a, b, a0, b0);
        seed(again, kSecondLooseness);
        stream(again, a0, b0, same_tile);
        again = inexact(again);
      }
      if (!again.empty()) {
        for (const auto& [a, b] : again) reset(a, b, a0, b0);
        stream(again, a0, b0, same_tile);
      }
      for (const auto& [a, b] : pairs) {
        const int k = (a - a0) * kTile + (b - b0);
        const std::size_t ne = distance_tails[k].Count(), nc = gradient_count[k];
        // Each pair's cells are written by this thread only.
        r.common_frames(a, b) = r.common_frames(b, a) = static_cast<int>(ne);
        r.gradient_frames(a, b) = r.gradient_frames(b, a) = static_cast<int>(nc);
        if (ne < min_frames || nc < min_frames) continue;
        // The order statistics of the squared distances are the squares of the distances'.
        const double re = distance_tails[k].Range([](double x) { return std::sqrt(x); });
        r.distance_range(a, b) = r.distance_range(b, a) = re;
        if (o.coherence) r.coherence_range(a, b) = r.coherence_range(b, a) = coherence_tails[k].Range();
      }
      if (o.on_pairs_done) o.on_pairs_done(pairs.size());
    }
  };
  const int threads = o.num_threads > 0 ? o.num_threads : internal::HardwareThreads();
  internal::RunOnThreads(std::max(1, std::min<int>(threads, static_cast<int>(tile_pairs.size()))), [&](int) { worker(); });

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
