// Forward kinematics of the D-H chain, eq. (1)-(3).
#pragma once

#include "ArmModel.h"

#include <Eigen/Geometry>

namespace sorter {

// Homogeneous transform of one D-H row at joint angle q (radians).
Eigen::Isometry3d dhTransform(const DhRow& row, double qRad);

// T_base_tool = A1 A2 A3 A4, eq. (1). The tool frame is frame 4: the gripper points along x4.
Eigen::Isometry3d forwardKinematics(const ArmModel& arm, const JointVector& q);

// Tool pitch of a pose: the angle of x4 above the horizontal, measured in the vertical plane of the
// arm and signed so that 0 points away from the base axis and -90 deg points straight down.
// `azimuthRad` is the direction, seen from the base axis, that "away" means.
double toolPitch(const Eigen::Isometry3d& T_base_tool, double azimuthRad);

} // namespace sorter
