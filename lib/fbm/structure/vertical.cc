#include "fbm/structure/vertical.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include <Eigen/Eigenvalues>

#include "fbm/core/internal/parallel.h"
#include "fbm/stats/quantile.h"


namespace fbm {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The sampled frames' points, coordinate by coordinate (frame k's points are
// [offset[k], offset[k + 1]), in marker order), for the vectorised lowest-point search of
// FloorSpread: every `step`-th frame from 0 where at least half of the markers (and one) are
// valid. Filled marker by marker, each marker's samples read in the order they are stored.
struct FramePoints {
  std::vector<double> x, y, z;
  std::vector<std::size_t> offset{0};

  FramePoints(const Trajectories& t, int step) {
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
  }

  std::size_t NumFrames() const { return offset.size() - 1; }
  Eigen::Vector3d Point(std::size_t i) const { return {x[i], y[i], z[i]}; }
};

// Each frame's lowest height (nx x + ny y) + nz z of its points (frame f's are [offset[f],
// offset[f + 1]) of x, y, z) into lowest[f]: Eigen's order of operations for n.dot(p) of
// 3-vectors, so the same doubles as that. One call for all frames (the AVX2 clone is chosen once
// per direction, not per frame).
[[gnu::target_clones("avx2", "default")]] void LowestHeights(const double* __restrict x, const double* __restrict y,
                                                             const double* __restrict z, const std::size_t* __restrict offset,
                                                             std::size_t frames, double nx, double ny, double nz,
                                                             double* __restrict lowest) {
  // Running minima four at a time (GCC vector extensions: the minimum does not depend on the
  // order in which it is taken), then the rest one by one.
  typedef double V4 __attribute__((vector_size(32)));
  const V4 vx = {nx, nx, nx, nx}, vy = {ny, ny, ny, ny}, vz = {nz, nz, nz, nz};
  const double inf = std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < frames; ++f) {
    const std::size_t end = offset[f + 1];
    V4 lo = {inf, inf, inf, inf};
    std::size_t i = offset[f];
    for (; i + 4 <= end; i += 4) {
      V4 px, py, pz;
      std::memcpy(&px, x + i, sizeof px);
      std::memcpy(&py, y + i, sizeof py);
      std::memcpy(&pz, z + i, sizeof pz);
      const V4 h = (vx * px + vy * py) + vz * pz;
      lo = h < lo ? h : lo;
    }
    double m = inf;
    for (int k = 0; k < 4; ++k) m = lo[k] < m ? lo[k] : m;
    for (; i < end; ++i) {
      const double h = (nx * x[i] + ny * y[i]) + nz * z[i];
      m = h < m ? h : m;
    }
    lowest[f] = m;
  }
}

// P90 - P10 over the frames of the lowest marker's height along n.
double FloorSpread(const FramePoints& frames, const Eigen::Vector3d& n, std::vector<double>* scratch) {
  const std::size_t count = frames.NumFrames();
  scratch->resize(count);
  LowestHeights(frames.x.data(), frames.y.data(), frames.z.data(), frames.offset.data(), count, n.x(), n.y(), n.z(),
                scratch->data());
  return InterPercentileRange(*scratch, 10.0, 90.0);
}

// The lowest point along n of every frame (the first of equals).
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

// The covariance of the points about their mean (only those with keep[i] when `keep` is given;
// their number to *kept).
Eigen::Matrix3d Covariance(const std::vector<Eigen::Vector3d>& q, const std::vector<char>* keep = nullptr, int* kept = nullptr) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  int n = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (!keep || (*keep)[i]) centre += q[i], ++n;
  }
  if (kept) *kept = n;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  if (n == 0) return cov;
  centre /= n;
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (!keep || (*keep)[i]) cov += (q[i] - centre) * (q[i] - centre).transpose();
  }
  return cov / n;
}

struct Candidate {
  Eigen::Vector3d up;
  double spread = 0.0;
  double extent_mm = 0.0;  // the contact points' spread across the floor (second principal sd)
  bool spans_floor = false;
};

// A floor needs contact points spread over an area: a single point that stays lowest (a marker
// at rest, the fixed point of a hanging body) says nothing about the floor's orientation. A point
// that moves over an area at a constant height does define a plane, even when it is always the
// same marker (a body that keeps one contact, or hangs from a point sliding along a ceiling: a
// case the rule cannot tell from a floor).
// The contacts must spread across the plane at least 10 times as far as their heights spread
// along it (and at least 5 mm).
constexpr double kMinExtentOverSpread = 10.0;
constexpr double kMinContactExtentMm = 5.0;
bool SpansFloor(double extent_mm, double spread_mm) {
  return extent_mm >= std::max(kMinContactExtentMm, kMinExtentOverSpread * spread_mm);
}

// The plane through points: the normal (oriented along `toward`) of a least-squares fit, refitted
// once to the points within 3 robust sd of the first plane (a few points off the floor, from
// flight phases or jumps, left out); its second principal sd to *extent_mm. False with fewer than
// 10 points.
bool FitPlane(const std::vector<Eigen::Vector3d>& q, const Eigen::Vector3d& toward, Eigen::Vector3d* normal, double* extent_mm) {
  std::vector<char> keep(q.size(), 1);
  for (int pass = 0; pass < 2; ++pass) {
    int kept = 0;
    const Eigen::Matrix3d cov = Covariance(q, &keep, &kept);
    if (kept < 10) return false;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    *normal = eig.eigenvectors().col(0);
    if (normal->dot(toward) < 0) *normal = -*normal;
    *extent_mm = std::sqrt(std::max(0.0, eig.eigenvalues()[1]));
    // Residuals about the plane through the origin: the median takes the offset out.
    std::vector<double> r(q.size()), dev;
    for (std::size_t i = 0; i < q.size(); ++i) r[i] = normal->dot(q[i]);
    std::vector<double> sorted = r;
    const double median = Percentile(sorted, 50.0);
    for (double x : r) dev.push_back(std::abs(x - median));
    const double band = 3.0 * std::max(1.4826 * Percentile(dev, 50.0), 0.5);
    for (std::size_t i = 0; i < q.size(); ++i) keep[i] = std::abs(r[i] - median) <= band;
  }
  return true;
}

// From a seed direction: the plane fitted to its contact points (FitPlane), iterated while that
// lowers the spread, then a pattern search on the spread itself.
Candidate Refine(const FramePoints& points, Eigen::Vector3d n, std::vector<double>* scratch) {
  Candidate c;
  double s = FloorSpread(points, n, scratch);
  for (int iteration = 0; iteration < 20; ++iteration) {
    Eigen::Vector3d normal;
    double extent = 0.0;
    if (!FitPlane(ContactPoints(points, n), n, &normal, &extent) || extent < kMinContactExtentMm) break;
    const double sn = FloorSpread(points, normal, scratch);
    if (sn >= s) break;
    const bool settled = normal.dot(n) > std::cos(1e-7);
    n = normal, s = sn;
    if (settled) break;
  }
  // At most kMaxMoves moves per step length (3 rad at the first): each move lowers the spread, but
  // on absurd coordinates (1e30 mm) rounding can keep lowering it by a last bit for ever.
  constexpr int kMaxMoves = 100;
  for (double step_rad = 0.03; step_rad > 1e-5; step_rad *= 0.5) {
    bool improved = true;
    for (int moves = 0; improved && moves < kMaxMoves; ++moves) {
      improved = false;
      const Eigen::Vector3d a = n.unitOrthogonal(), b = n.cross(a);
      for (const Eigen::Vector3d& d : {a, Eigen::Vector3d(-a), b, Eigen::Vector3d(-b)}) {
        const Eigen::Vector3d cand = (n + step_rad * d).normalized();
        const double sc = FloorSpread(points, cand, scratch);
        if (sc < s) s = sc, n = cand, improved = true;
      }
    }
  }
  c.up = n;
  c.spread = s;
  // The extent of the final contacts across the plane: the covariance with n projected out.
  const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - n * n.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(across * Covariance(ContactPoints(points, n)) * across);
  c.extent_mm = std::sqrt(std::max(0.0, eig.eigenvalues()[1]));  // [0] is ~0: along n
  c.spans_floor = SpansFloor(c.extent_mm, s);
  return c;
}

}  // namespace

std::string NearestAxisName(const Eigen::Vector3d& d, double* angle_deg) {
  int k = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::abs(d[i]) > std::abs(d[k])) k = i;
  }
  if (angle_deg) *angle_deg = std::acos(std::min(1.0, std::abs(d[k]) / std::max(d.norm(), 1e-300))) * 180.0 / kPi;
  return std::string(d[k] >= 0 ? "+" : "-") + "xyz"[k];
}

VerticalEstimate EstimateVertical(const Trajectories& t, int num_threads) {
  VerticalEstimate r;
  constexpr int kMaxFrames = 300;
  const FramePoints points(t, std::max(1, t.NumFrames() / kMaxFrames));
  r.frames_used = static_cast<int>(points.NumFrames());
  if (points.NumFrames() < 3) {
    r.nearest_axis = NearestAxisName(r.up, &r.angle_to_axis_deg);
    return r;
  }
  std::vector<double> scratch;
  // 1. The lattice.
  constexpr int kDirections = 4000;
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  std::vector<Eigen::Vector3d> dirs(kDirections);
  std::vector<double> spread(kDirections);
  for (int i = 0; i < kDirections; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / kDirections, rho = std::sqrt(1.0 - z * z), phi = golden * i;
    dirs[i] = Eigen::Vector3d(rho * std::cos(phi), rho * std::sin(phi), z);
  }
  // Each direction's spread on its own (a scratch buffer per thread).
  internal::ParallelFor(kDirections, [&](std::size_t begin, std::size_t end) {
    std::vector<double> own;
    for (std::size_t i = begin; i < end; ++i) spread[i] = FloorSpread(points, dirs[i], &own);
  }, 64, static_cast<unsigned>(std::max(0, num_threads)));
  // 1b. A body that travels travels over the floor: the vertical is perpendicular to the path.
  //     Over a long walk the directions of small spread are a valley too narrow for the lattice
  //     (0.1 degree of tilt over 70 m of travel is 120 mm), so the great circle perpendicular to
  //     the path's principal direction joins it at 0.5 degree steps, and the normal of the path's
  //     plane when the path turns.
  {
    std::vector<Eigen::Vector3d> path;
    for (std::size_t k = 0; k < points.NumFrames(); ++k) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (std::size_t i = points.offset[k]; i < points.offset[k + 1]; ++i) c += points.Point(i);
      path.push_back(c / static_cast<double>(points.offset[k + 1] - points.offset[k]));
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(Covariance(path));
    constexpr double kTravelMm = 100.0;
    if (std::sqrt(std::max(0.0, eig.eigenvalues()[2])) > kTravelMm) {
      const Eigen::Vector3d a = eig.eigenvectors().col(0), b = eig.eigenvectors().col(1);
      for (int k = 0; k < 720; ++k) dirs.push_back((std::cos(k * kPi / 360.0) * a + std::sin(k * kPi / 360.0) * b).normalized());
    }
    if (std::sqrt(std::max(0.0, eig.eigenvalues()[1])) > kTravelMm) {
      dirs.push_back(eig.eigenvectors().col(0).normalized());
      dirs.push_back((-eig.eigenvectors().col(0)).normalized());
    }
    spread.resize(dirs.size());
    internal::ParallelFor(dirs.size() - kDirections, [&](std::size_t begin, std::size_t end) {
      std::vector<double> own;
      for (std::size_t i = kDirections + begin; i < kDirections + end; ++i) spread[i] = FloorSpread(points, dirs[i], &own);
    }, 64, static_cast<unsigned>(std::max(0, num_threads)));
  }
  const int num_directions = static_cast<int>(dirs.size());
  // 2. Candidates: the best directions at least 15 degrees apart.
  std::vector<int> by_spread(num_directions);
  for (int i = 0; i < num_directions; ++i) by_spread[i] = i;
  std::sort(by_spread.begin(), by_spread.end(), [&](int a, int b) { return spread[a] < spread[b] || (spread[a] == spread[b] && a < b); });
  constexpr int kCandidates = 12;
  const double cos15 = std::cos(15.0 * kPi / 180.0);
  std::vector<Eigen::Vector3d> seeds;
  for (int i : by_spread) {
    if (static_cast<int>(seeds.size()) == kCandidates) break;
    bool near = false;
    for (const auto& c : seeds) near = near || c.dot(dirs[i]) > cos15;
    if (!near) seeds.push_back(dirs[i]);
  }
  // 3. Each refined: the plane through its contact points, then a local search.
  // The refinements are independent and take unequal times: handed out one at a time.
  std::vector<Candidate> candidates(seeds.size());
  internal::ParallelForEachJob(seeds.size(), [&](std::size_t c) {
    std::vector<double> own;
    candidates[c] = Refine(points, seeds[c], &own);
  }, static_cast<unsigned>(std::max(0, num_threads)));
  // 4. The best candidate whose contact points span a floor; if none does, the best of all.
  int best = -1;
  for (int pass = 0; pass < 2 && best < 0; ++pass) {
    for (int c = 0; c < static_cast<int>(candidates.size()); ++c) {
      if (pass == 0 && !candidates[c].spans_floor) continue;
      if (best < 0 || candidates[c].spread < candidates[best].spread) best = c;
    }
  }
  const Candidate& chosen = candidates[best];
  r.up = chosen.up;
  r.floor_spread_mm = chosen.spread;
  r.contact_extent_mm = chosen.extent_mm;
  r.spans_floor = chosen.spans_floor;
  const double opposite = FloorSpread(points, -r.up, &scratch);
  double other = std::numeric_limits<double>::infinity();
  const double cos30 = std::cos(30.0 * kPi / 180.0);
  for (int i = 0; i < num_directions; ++i) {
    if (dirs[i].dot(r.up) < cos30) other = std::min(other, spread[i]);
  }
  for (const auto& c : candidates) {
    if (c.up.dot(r.up) < cos30 && c.spans_floor) other = std::min(other, c.spread);
  }
  r.ratio_opposite = opposite > 0 ? r.floor_spread_mm / opposite : 1.0;
  r.ratio_other = other > 0 && std::isfinite(other) ? r.floor_spread_mm / other : 1.0;
  r.confident = r.spans_floor && r.ratio_opposite < 0.5 && r.ratio_other < 0.5;
  r.nearest_axis = NearestAxisName(r.up, &r.angle_to_axis_deg);
  return r;
}

Eigen::Vector3d ConventionalVertical(const Capture& capture) {
  return capture.source.format == "trc" ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
}

std::optional<Eigen::Vector3d> StatedScreenVertical(const Capture& capture) { return StatedScreenAxis(capture, "Y_SCREEN"); }

std::optional<Eigen::Vector3d> StatedScreenAxis(const Capture& capture, const std::string& name) {
  const Parameter* p = capture.c3d_parameters.Find("POINT", name);
  if (!p) return std::nullopt;
  const auto s = p->AsStrings();
  if (s.empty() || s[0].size() < 2) return std::nullopt;
  const char sign = s[0][0];
  const char axis = static_cast<char>(std::tolower(static_cast<unsigned char>(s[0][1])));
  if ((sign != '+' && sign != '-') || axis < 'x' || axis > 'z') return std::nullopt;
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  v[axis - 'x'] = sign == '+' ? 1.0 : -1.0;
  return v;
}

}  // namespace fbm
