#include "fbm/stats/sphere_fit.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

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

}  // namespace

ConcentricSpheres FitConcentricSpheresAlgebraic(const std::vector<std::vector<Eigen::Vector3d>>& points) {
  ConcentricSpheres fit;
  const int k = static_cast<int>(points.size());
  fit.points = CountPoints(points);
  fit.radii_mm.assign(points.size(), 0.0);
  if (fit.points == 0) return fit;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(fit.points, 3 + k);
  Eigen::VectorXd b(fit.points);
  Eigen::Index row = 0;
  for (int j = 0; j < k; ++j) {
    for (const auto& p : points[static_cast<std::size_t>(j)]) {
      a.block<1, 3>(row, 0) = 2.0 * p.transpose();
      a(row, 3 + j) = 1.0;
      b(row) = p.squaredNorm();
      ++row;
    }
  }
  const Eigen::VectorXd x = a.colPivHouseholderQr().solve(b);
  if (!x.allFinite()) return fit;
  fit.centre = x.head<3>();
  for (int j = 0; j < k; ++j) {
    fit.radii_mm[static_cast<std::size_t>(j)] = std::sqrt(std::max(0.0, x(3 + j) + fit.centre.squaredNorm()));
  }
  fit.rms_mm = RmsRadial(points, fit.centre, fit.radii_mm, fit.points);
  fit.ok = fit.points >= 4 + k;
  return fit;
}

ConcentricSpheres FitConcentricSpheres(const std::vector<std::vector<Eigen::Vector3d>>& points) {
  ConcentricSpheres fit = FitConcentricSpheresAlgebraic(points);
  if (!fit.ok) return fit;
  const int k = static_cast<int>(points.size());
  // Gauss-Newton on the normal equations J^T J x = -J^T r, accumulated point by point (J is
  // points x (3 + k); a row is [-(p - c)^T / |p - c|, -1 in the marker's column]), solved by the
  // pseudo-inverse of J^T J: the minimum-norm step, as J's own least-squares solution.
  Eigen::MatrixXd jtj(3 + k, 3 + k);
  Eigen::VectorXd jtr(3 + k);
  for (fit.iterations = 0; fit.iterations < 50;) {
    jtj.setZero();
    jtr.setZero();
    for (int j = 0; j < k; ++j) {
      Eigen::Matrix3d cc = Eigen::Matrix3d::Zero();
      Eigen::Vector3d cr = Eigen::Vector3d::Zero(), cu = Eigen::Vector3d::Zero();
      double rr = 0.0;
      for (const auto& p : points[static_cast<std::size_t>(j)]) {
        const Eigen::Vector3d d = p - fit.centre;
        const double n = d.norm();
        const Eigen::Vector3d u = n > 0 ? Eigen::Vector3d(-d / n) : Eigen::Vector3d::Zero();
        const double r = n - fit.radii_mm[static_cast<std::size_t>(j)];
        cc += u * u.transpose();
        cu += u;
        cr += u * r;
        rr += r;
      }
      const double count = static_cast<double>(points[static_cast<std::size_t>(j)].size());
      jtj.topLeftCorner<3, 3>() += cc;
      jtj.block(0, 3 + j, 3, 1) = -cu;
      jtj.block(3 + j, 0, 1, 3) = -cu.transpose();
      jtj(3 + j, 3 + j) = count;
      jtr.head<3>() += cr;
      jtr(3 + j) = -rr;
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(jtj);
    const Eigen::VectorXd& lambda = eig.eigenvalues();
    const double cutoff = 1e-12 * std::max(lambda.cwiseAbs().maxCoeff(), 1e-300);
    Eigen::VectorXd coef = eig.eigenvectors().transpose() * (-jtr);
    for (int i = 0; i < coef.size(); ++i) coef(i) = lambda(i) > cutoff ? coef(i) / lambda(i) : 0.0;
    const Eigen::VectorXd step = eig.eigenvectors() * coef;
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
