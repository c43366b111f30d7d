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
#include "fbm/structure/internal/floor_points.h"


namespace fbm {
namespace {

constexpr double kPi = 3.14159265358979323846;

using internal::FramePoints;

// P90 - P10 over the frames of the lowest marker's height along n.
double FloorSpread(const FramePoints& frames, const Eigen::Vector3d& n, std::vector<double>* scratch) {
  const std::size_t count = frames.NumFrames();
  scratch->resize(count);
  internal::LowestHeights(frames, n, scratch->data());
  return InterPercentileRange(*scratch, 10.0, 90.0);
}

// The floor spreads along dirs[i] for i in [first, last) into (*spread)[i], the directions
// grouped into cells of about equal area (6 bands of z, each cut into arcs of about its own
// height: 76 cells some 20 degrees across) and each cell's spreads computed on the points of its
// cap (CapPoints; all the points without `caps`): the same doubles either way. The cells are
// handed out one at a time to `num_threads` threads. 6 bands: the dense human's search took 20
// ms with them against 23 ms with 4 bands, 28 ms with 10 and 30 ms without caps; a lab file of
// 113 markers (PiG_Motion-FlatFoot-Full.c3d) 27 ms against 30, 35 and 62 ms.
void CapSpreads(const FramePoints& points, const std::vector<Eigen::Vector3d>& dirs, std::size_t first, std::size_t last,
                bool caps, std::vector<double>* spread, int num_threads) {
  constexpr int kBands = 6;
  std::vector<int> sectors(kBands), cell_from(kBands + 1, 0);
  for (int b = 0; b < kBands; ++b) {
    const double z = -1.0 + (b + 0.5) * 2.0 / kBands;
    sectors[b] = std::max(1, static_cast<int>(std::lround(kPi * (1.0 - z * z) * kBands)));
    cell_from[b + 1] = cell_from[b] + sectors[b];
  }
  std::vector<std::vector<std::size_t>> cells(static_cast<std::size_t>(cell_from[kBands]));
  for (std::size_t i = first; i < last; ++i) {
    const Eigen::Vector3d& d = dirs[i];
    const int b = std::clamp(static_cast<int>((d.z() + 1.0) * 0.5 * kBands), 0, kBands - 1);
    const double turn = (std::atan2(d.y(), d.x()) + kPi) / (2.0 * kPi);  // in [0, 1]
    const int sector = std::clamp(static_cast<int>(turn * sectors[b]), 0, sectors[b] - 1);
    cells[static_cast<std::size_t>(cell_from[b] + sector)].push_back(i);
  }
  std::erase_if(cells, [](const auto& c) { return c.empty(); });
  // Each thread reuses its cap's arrays and its scratch from cell to cell.
  struct Worker {
    FramePoints cap;
    std::vector<double> scratch;
  };
  std::vector<Worker> workers(static_cast<std::size_t>(num_threads > 0 ? num_threads : internal::HardwareThreads()));
  internal::ParallelForEachJobOnWorkers(cells.size(), [&](std::size_t c, int worker) {
    Worker& w = workers[static_cast<std::size_t>(worker)];
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (std::size_t i : cells[c]) centre += dirs[i];
    centre.normalize();
    double chord = 0;  // the farthest of the cell's directions, a little more for rounding
    for (std::size_t i : cells[c]) chord = std::max(chord, (dirs[i] - centre).norm());
    if (caps) internal::CapPoints(points, centre, chord * (1 + 1e-12), &w.cap, &w.scratch);
    for (std::size_t i : cells[c]) (*spread)[i] = FloorSpread(caps ? w.cap : points, dirs[i], &w.scratch);
  }, static_cast<unsigned>(std::max(0, num_threads)));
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
Candidate Refine(internal::NearbyPoints* points, Eigen::Vector3d n, std::vector<double>* scratch) {
  Candidate c;
  double s = FloorSpread(points->For(n), n, scratch);
  for (int iteration = 0; iteration < 20; ++iteration) {
    Eigen::Vector3d normal;
    double extent = 0.0;
    if (!FitPlane(internal::ContactPoints(points->For(n), n), n, &normal, &extent) || extent < kMinContactExtentMm) break;
    const double sn = FloorSpread(points->For(normal), normal, scratch);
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
        const double sc = FloorSpread(points->For(cand), cand, scratch);
        if (sc < s) s = sc, n = cand, improved = true;
      }
    }
  }
  c.up = n;
  c.spread = s;
  // The extent of the final contacts across the plane: the covariance with n projected out.
  const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - n * n.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(across * Covariance(internal::ContactPoints(points->For(n), n)) * across);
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

VerticalEstimate EstimateVertical(const Trajectories& t, int num_threads) { return internal::EstimateVertical(t, num_threads, true); }

VerticalEstimate internal::EstimateVertical(const Trajectories& t, int num_threads, bool caps) {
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
  CapSpreads(points, dirs, 0, kDirections, caps, &spread, num_threads);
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
    CapSpreads(points, dirs, kDirections, dirs.size(), caps, &spread, num_threads);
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
    internal::NearbyPoints near(points, caps);
    candidates[c] = Refine(&near, seeds[c], &own);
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
