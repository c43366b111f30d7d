#pragma once
// The residual of the functional joint centre at one frame (SCoRE, Ehrig et al. 2006, eq. 4):
// the joint centre is one point fixed in both segments, so its two world images,
//   r = world_from_parent * c_parent - world_from_child * c_child    (3 residuals, mm),
// vanish at the true centre. Parameters: c_parent (3, mm, parent frame), c_child (3, mm, child
// frame).

#include <ceres/autodiff_cost_function.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace fbm::internal {

class JointGapCost {
 public:
  JointGapCost(const Eigen::Isometry3d& world_from_parent, const Eigen::Isometry3d& world_from_child)
      : r_parent_(world_from_parent.linear()),
        t_parent_(world_from_parent.translation()),
        r_child_(world_from_child.linear()),
        t_child_(world_from_child.translation()) {}

  template <typename T>
  bool operator()(const T* c_parent, const T* c_child, T* residual) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> cp(c_parent);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> cc(c_child);
    Eigen::Map<Eigen::Matrix<T, 3, 1>> r(residual);
    r = (r_parent_.cast<T>() * cp + t_parent_.cast<T>()) - (r_child_.cast<T>() * cc + t_child_.cast<T>());
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Isometry3d& world_from_parent,
                                     const Eigen::Isometry3d& world_from_child) {
    return new ceres::AutoDiffCostFunction<JointGapCost, 3, 3, 3>(new JointGapCost(world_from_parent, world_from_child));
  }

 private:
  Eigen::Matrix3d r_parent_;
  Eigen::Vector3d t_parent_;
  Eigen::Matrix3d r_child_;
  Eigen::Vector3d t_child_;
};

}  // namespace fbm::internal
