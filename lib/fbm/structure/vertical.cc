#include "fbm/structure/vertical.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <vector>

#include "fbm/stats/quantile.h"

#include <cctype>


namespace fbm {
namespace {

constexpr double kPi = 3.14159265358979323846;

// P90 - P10 over the frames of the lowest marker's height along n.
double FloorSpread(const std::vector<std::vector<Eigen::Vector3d>>& frames, const Eigen::Vector3d& n,
                   std::vector<double>* scratch) {
  scratch->clear();
  for (const auto& f : frames) {
    double lo = std::numeric_limits<double>::infinity();
    for (const auto& p : f) lo = std::min(lo, n.dot(p));
    scratch->push_back(lo);
  }
  return InterPercentileRange(*scratch, 10.0, 90.0);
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

VerticalEstimate EstimateVertical(const Trajectories& t) {
  VerticalEstimate r;
  const int M = t.NumMarkers(), N = t.NumFrames();
  std::vector<std::vector<Eigen::Vector3d>> frames;
  constexpr int kMaxFrames = 300;
  const int step = std::max(1, N / kMaxFrames);
  for (int f = 0; f < N; f += step) {
    std::vector<Eigen::Vector3d> pts;
    for (int m = 0; m < M; ++m) {
      if (t.IsValid(m, f)) pts.push_back(t.Position(m, f));
    }
    if (2 * static_cast<int>(pts.size()) >= M && !pts.empty()) frames.push_back(std::move(pts));
  }
  r.frames_used = static_cast<int>(frames.size());
  if (frames.size() < 3) {
    r.nearest_axis = NearestAxisName(r.up, &r.angle_to_axis_deg);
    return r;
  }
  std::vector<double> scratch;
  constexpr int kDirections = 4000;
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  std::vector<Eigen::Vector3d> dirs(kDirections);
  std::vector<double> spread(kDirections);
  int best = 0;
  for (int i = 0; i < kDirections; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / kDirections, rho = std::sqrt(1.0 - z * z), phi = golden * i;
    dirs[i] = Eigen::Vector3d(rho * std::cos(phi), rho * std::sin(phi), z);
    spread[i] = FloorSpread(frames, dirs[i], &scratch);
    if (spread[i] < spread[best]) best = i;
  }
  Eigen::Vector3d n = dirs[best];
  double s = spread[best];
  for (double step_rad = 0.03; step_rad > 1e-4; step_rad *= 0.5) {
    bool improved = true;
    while (improved) {
      improved = false;
      const Eigen::Vector3d a = n.unitOrthogonal(), b = n.cross(a);
      for (const Eigen::Vector3d& d : {a, Eigen::Vector3d(-a), b, Eigen::Vector3d(-b)}) {
        const Eigen::Vector3d c = (n + step_rad * d).normalized();
        const double sc = FloorSpread(frames, c, &scratch);
        if (sc < s) s = sc, n = c, improved = true;
      }
    }
  }
  r.up = n;
  r.floor_spread_mm = s;
  const double opposite = FloorSpread(frames, -n, &scratch);
  double other = std::numeric_limits<double>::infinity();
  const double cos30 = std::cos(30.0 * kPi / 180.0);
  for (int i = 0; i < kDirections; ++i) {
    if (dirs[i].dot(n) < cos30) other = std::min(other, spread[i]);
  }
  r.ratio_opposite = opposite > 0 ? s / opposite : 1.0;
  r.ratio_other = other > 0 && std::isfinite(other) ? s / other : 1.0;
  r.confident = r.ratio_opposite < 0.5 && r.ratio_other < 0.5;
  r.nearest_axis = NearestAxisName(r.up, &r.angle_to_axis_deg);
  return r;
}
Eigen::Vector3d ConventionalVertical(const Capture& capture) {
  return capture.source.format == "trc" ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
}

std::optional<Eigen::Vector3d> StatedScreenVertical(const Capture& capture) {
  const Parameter* p = capture.c3d_parameters.Find("POINT", "Y_SCREEN");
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
