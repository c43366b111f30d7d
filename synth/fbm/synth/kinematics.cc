#include "fbm/synth/kinematics.h"

namespace fbm::synth {

Pose Pose::Rest(const Body& body) {
  Pose p;
  p.angles_rad.assign(body.segments.size(), {0.0, 0.0, 0.0});
  return p;
}

Eigen::Matrix3d JointRotation(const Joint& j, const std::array<double, 3>& a) {
  switch (j.type) {
    case JointType::kBall:
      return (Eigen::AngleAxisd(a[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(a[1], Eigen::Vector3d::UnitY()) *
              Eigen::AngleAxisd(a[0], Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
    case JointType::kHinge: return Eigen::AngleAxisd(a[0], j.axis).toRotationMatrix();
    case JointType::kFixed: return Eigen::Matrix3d::Identity();
  }
  return Eigen::Matrix3d::Identity();
}

double JointAngleFromRest(const Joint& j, const std::array<double, 3>& a) {
  return Eigen::AngleAxisd(JointRotation(j, a)).angle();
}

std::vector<Eigen::Isometry3d> ForwardKinematics(const Body& body, const Pose& pose) {
  std::vector<Eigen::Isometry3d> w(body.segments.size());
  for (std::size_t s = 0; s < body.segments.size(); ++s) {
    const Segment& seg = body.segments[s];
    Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
    if (seg.parent < 0) {
      local.translation() = seg.joint_in_parent_mm + pose.root_translation_mm;
      local.linear() = pose.root_rotation.toRotationMatrix();
      w[s] = local;
    } else {
      local.translation() = seg.joint_in_parent_mm;
      local.linear() = JointRotation(seg.joint, pose.angles_rad[s]);
      w[s] = w[seg.parent] * local;
    }
  }
  return w;
}

std::vector<Eigen::Vector3d> MarkerPositions(const Body& body, const std::vector<Eigen::Isometry3d>& w) {
  std::vector<Eigen::Vector3d> p;
  p.reserve(body.markers.size());
  for (const auto& m : body.markers) p.push_back(w[m.segment] * m.offset_in_segment_mm);
  return p;
}

}  // namespace fbm::synth
