#include "fbm/stats/sphere_fit.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "fbm/stats/internal/sphere_kernels.h"

namespace fbm {
namespace {

int CountPoints(const std::vector<std::vector<Eigen::Vector3d>>& points) {
  int total = 0;
  for (const auto& pj : points) total += static_cast<int>(pj.size());
  return total;
}

double RmsRadial(const std::vector<std::vector<Eigen::Vector3d>>& points, const Eigen::Vector3d& c,
                 const std::vector<double>& r, int total) {
  double sum_sq = 0.0;
  for (std::size_t j = 0; j < points.size(); ++j) {
    for (const auto& p : points[j]) {
      const double e = (p - c).norm() - r[j];
      sum_sq += e * e;
    }
  }
  return total > 0 ? std::sqrt(sum_sq / total) : 0.0;
}

// The normal equations of both fits, [A B; B^T diag(d)] x = g: A (3 x 3) for the centre, b_j
// (column j of B) coupling it with marker j's unknown, d_j that marker's point count. Solved by
// eliminating the markers' unknowns: the centre's part from the Schur complement
// S = A - sum_j b_j b_j^T / d_j, pseudo-inverted (its eigenvalues below 1e-12 of the largest taken
// as zero: on a hinge the centre's part along the axis is 0, so the centre does not slide along
// it), then x_j = (g_j - b_j . x_c) / d_j; a marker without points (d_j = 0) gets 0. O(k) where an
// eigendecomposition of the whole (3 + k) x (3 + k) system cost O(k^3) per step.
Eigen::VectorXd SolveNormalEquations(const Eigen::Matrix3d& a, const Eigen::Matrix3Xd& b, const Eigen::VectorXd& d,
                                     const Eigen::VectorXd& g) {
  const Eigen::Index k = d.size();
  Eigen::Matrix3d s = a;
  Eigen::Vector3d gc = g.head<3>();
  for (Eigen::Index j = 0; j < k; ++j) {
    if (!(d(j) > 0)) continue;
    s -= b.col(j) * b.col(j).transpose() / d(j);
    gc -= b.col(j) * (g(3 + j) / d(j));
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(s);
  const Eigen::Vector3d& lambda = eig.eigenvalues();
  const double cutoff = 1e-12 * std::max(lambda.cwiseAbs().maxCoeff(), 1e-300);
  Eigen::Vector3d coef = eig.eigenvectors().transpose() * gc;
  for (int i = 0; i < 3; ++i) coef(i) = lambda(i) > cutoff ? coef(i) / lambda(i) : 0.0;
  Eigen::VectorXd x(3 + k);
  x.head<3>() = eig.eigenvectors() * coef;
  for (Eigen::Index j = 0; j < k; ++j) x(3 + j) = d(j) > 0 ? (g(3 + j) - b.col(j).dot(x.head<3>())) / d(j) : 0.0;
  return x;
}

// The algebraic fit; its RMS residual only `with_rms` (the geometric fit starts from it and
// computes its own).
ConcentricSpheres AlgebraicFit(const std::vector<std::vector<Eigen::Vector3d>>& points, bool with_rms) {
  ConcentricSpheres fit;
  const int k = static_cast<int>(points.size());
  fit.points = CountPoints(points);
  fit.radii_mm.assign(points.size(), 0.0);
  if (fit.points == 0) return fit;
  // In coordinates q = p - m about the points' mean m (so that the normal equations are well
  // scaled), the rows [2 q^T, e_j] x = |q|^2, x = (c - m, r_j^2 - |c - m|^2), summed into the
  // normal equations marker by marker (a QR of the points x (3 + k) rows cost 20 times the
  // Gauss-Newton fit that follows), solved as that fit's steps are (SolveNormalEquations).
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (const auto& pj : points) {
    for (const auto& p : pj) m += p;
  }
  m /= static_cast<double>(fit.points);
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Matrix3Xd b(3, k);
  Eigen::VectorXd d(k), atb = Eigen::VectorXd::Zero(3 + k);
  for (int j = 0; j < k; ++j) {
    Eigen::Matrix3d qq = Eigen::Matrix3d::Zero();
    Eigen::Vector3d sq = Eigen::Vector3d::Zero(), qn = Eigen::Vector3d::Zero();
    double nn = 0.0;
    for (const auto& p : points[static_cast<std::size_t>(j)]) {
      const Eigen::Vector3d q = p - m;
      const double n2 = q.squaredNorm();
      qq += q * q.transpose();
      sq += q;
      qn += q * n2;
      nn += n2;
    }
    a += 4.0 * qq;
    b.col(j) = 2.0 * sq;
    d(j) = static_cast<double>(points[static_cast<std::size_t>(j)].size());
    atb.head<3>() += 2.0 * qn;
    atb(3 + j) = nn;
  }
  const Eigen::VectorXd x = SolveNormalEquations(a, b, d, atb);
  if (!x.allFinite()) return fit;
  const Eigen::Vector3d c = x.head<3>();
  fit.centre = c + m;
  for (int j = 0; j < k; ++j) {
    fit.radii_mm[static_cast<std::size_t>(j)] = std::sqrt(std::max(0.0, x(3 + j) + c.squaredNorm()));
  }
  if (with_rms) fit.rms_mm = RmsRadial(points, fit.centre, fit.radii_mm, fit.points);
  fit.ok = fit.points >= 4 + k;
  return fit;
}

}  // namespace

ConcentricSpheres FitConcentricSpheresAlgebraic(const std::vector<std::vector<Eigen::Vector3d>>& points) {
  return AlgebraicFit(points, true);
}

ConcentricSpheres FitConcentricSpheres(const std::vector<std::vector<Eigen::Vector3d>>& points) {
  ConcentricSpheres fit = AlgebraicFit(points, false);
  if (!fit.ok) return FitConcentricSpheresAlgebraic(points);  // as it was: no start, the algebraic fit reported
  const int k = static_cast<int>(points.size());
  // Each marker's points as three arrays, so that the sums of a step are vectorised array sums.
  std::vector<Eigen::ArrayXd> px(points.size()), py(points.size()), pz(points.size());
  for (std::size_t j = 0; j < points.size(); ++j) {
    const auto n = static_cast<Eigen::Index>(points[j].size());
    px[j].resize(n), py[j].resize(n), pz[j].resize(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Vector3d& p = points[j][static_cast<std::size_t>(i)];
      px[j](i) = p.x(), py[j](i) = p.y(), pz[j](i) = p.z();
    }
  }
  // Gauss-Newton on the normal equations J^T J x = -J^T r, accumulated marker by marker (J is
  // points x (3 + k); a row is [u^T, -1 in the marker's column], u = -(p - c) / |p - c|, and
  // r = |p - c| - r_j), solved by eliminating the radii (SolveNormalEquations).
  Eigen::Matrix3d jtj;
  Eigen::Matrix3Xd coupling(3, k);
  Eigen::VectorXd counts(k), jtr(3 + k);
  double sums[internal::kSphereStepSums];
  for (fit.iterations = 0; fit.iterations < 50;) {
    jtj.setZero();
    coupling.setZero();
    counts.setZero();
    jtr.setZero();
    for (int j = 0; j < k; ++j) {
      const auto sj = static_cast<std::size_t>(j);
      const Eigen::Index n = px[sj].size();
      if (n == 0) continue;  // no points: its row and column stay zero
      internal::SphereStepSums(px[sj].data(), py[sj].data(), pz[sj].data(), static_cast<std::size_t>(n), fit.centre.x(),
                               fit.centre.y(), fit.centre.z(), fit.radii_mm[sj], sums);
      Eigen::Matrix3d cc;
      cc(0, 0) = sums[0], cc(1, 1) = sums[1], cc(2, 2) = sums[2];
      cc(0, 1) = cc(1, 0) = sums[3];
      cc(0, 2) = cc(2, 0) = sums[4];
      cc(1, 2) = cc(2, 1) = sums[5];
      jtj += cc;
      coupling.col(j) = -Eigen::Vector3d(sums[6], sums[7], sums[8]);
      counts(j) = static_cast<double>(n);
      jtr.head<3>() += Eigen::Vector3d(sums[9], sums[10], sums[11]);
      jtr(3 + j) = -sums[12];
    }
    const Eigen::VectorXd step = SolveNormalEquations(jtj, coupling, counts, -jtr);
    if (!step.allFinite()) break;
    fit.centre += step.head<3>();
    for (int j = 0; j < k; ++j) fit.radii_mm[static_cast<std::size_t>(j)] += step(3 + j);
    ++fit.iterations;
    if (step.head<3>().norm() < 1e-6) break;
  }
  fit.rms_mm = RmsRadial(points, fit.centre, fit.radii_mm, fit.points);
  fit.ok = fit.centre.allFinite() && std::isfinite(fit.rms_mm);
  return fit;
}

}  // namespace fbm
