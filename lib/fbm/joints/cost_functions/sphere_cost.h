#pragma once
// The geometric residual of a sphere fit: a point p (mm, in the frame where the centre is
// fixed) lies at distance `radius` from `centre`:
//   r = |p - centre| - radius    (1 residual, mm).
// Parameters: centre (3, mm), radius (1, mm). The derivative is undefined at p = centre; a
// marker never sits at its own joint centre, and the fit starts from the algebraic solution.

#include <ceres/autodiff_cost_function.h>
#include <Eigen/Core>

namespace fbm::internal {

class SphereCost {
 public:
  explicit SphereCost(const Eigen::Vector3d& point) : point_(point) {}

  template <typename T>
  bool operator()(const T* centre, const T* radius, T* residual) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> c(centre);
    residual[0] = (point_.cast<T>() - c).norm() - radius[0];
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& point) {
    return new ceres::AutoDiffCostFunction<SphereCost, 1, 3, 1>(new SphereCost(point));
  }

 private:
  Eigen::Vector3d point_;
};

}  // namespace fbm::internal
