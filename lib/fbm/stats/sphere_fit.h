#pragma once
// Concentric spheres: points of k markers, each marker's points at its own distance r_j from one
// common centre c (the markers of one body part, seen in the frame of another, about the joint
// between them).
//
// FitConcentricSpheresAlgebraic (Kasa): |p|^2 = 2 p.c + (r_j^2 - |c|^2) is linear in c and one
//   constant per marker; least squares by the normal equations about the points' mean, the
//   constants eliminated and the centre's part pseudo-inverted (so a hinge's free axis gives the
//   point of the axis nearest that mean). Biased toward small spheres on short arcs: a start.
// FitConcentricSpheres: from that start, the geometric fit, minimising
//   sum_j sum_i (|p_ji - c| - r_j)^2
//   by Gauss-Newton, each step solved the same way (on a hinge the centre may slide along the
//   axis at no cost, and the step does not), until the step
//   moves the centre by less than 1e-6 mm or 50 iterations. rms_mm is the RMS of the radial residuals.
// A marker without points gets radius 0 and does not count.

#include <vector>

#include <Eigen/Core>

namespace fbm {

struct ConcentricSpheres {
  bool ok = false;  // false: fewer than 4 + k points in all (the algebraic fit still solves), or not finite
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  std::vector<double> radii_mm;  // per marker
  double rms_mm = 0.0;           // RMS radial residual over all points
  int points = 0;
  int iterations = 0;  // Gauss-Newton steps (0 for the algebraic fit)
};

ConcentricSpheres FitConcentricSpheresAlgebraic(const std::vector<std::vector<Eigen::Vector3d>>& points);
ConcentricSpheres FitConcentricSpheres(const std::vector<std::vector<Eigen::Vector3d>>& points);

}  // namespace fbm
