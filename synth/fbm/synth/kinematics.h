#pragma once
// Forward kinematics of a Body. A pose gives the root's rotation and translation and each
// joint's angles (radians: ball (a, b, c) for R = Rz(c) Ry(b) Rx(a); hinge (theta) about its
// axis; fixed: none). world_from_segment[s] = world_from_segment[parent] *
// Translation(joint_in_parent) * R_joint(s); for the root,
// Translation(joint_in_parent + root_translation) * root_rotation.

#include <array>
#include <vector>

#include <Eigen/Geometry>

#include "fbm/synth/body.h"

namespace fbm::synth {

struct Pose {
  Eigen::Quaterniond root_rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d root_translation_mm = Eigen::Vector3d::Zero();
  std::vector<std::array<double, 3>> angles_rad;  // per segment; unused entries 0

  static Pose Rest(const Body& body);
};

Eigen::Matrix3d JointRotation(const Joint& joint, const std::array<double, 3>& angles_rad);

// The rotation angle (rad) of a joint's rotation: how far it is from rest.
double JointAngleFromRest(const Joint& joint, const std::array<double, 3>& angles_rad);

std::vector<Eigen::Isometry3d> ForwardKinematics(const Body& body, const Pose& pose);

// World positions of every marker (body.markers order), mm.
std::vector<Eigen::Vector3d> MarkerPositions(const Body& body, const std::vector<Eigen::Isometry3d>& world_from_segment);

}  // namespace fbm::synth
