// Forward kinematics: the product of the four D-H transforms, eq. (1)-(3).
#include "Kinematics.h"

#include <cmath>

namespace sorter {

Eigen::Isometry3d dhTransform(const DhRow& row, double qRad) {
    const double theta = qRad + row.thetaOffsetRad;
    const double ct = std::cos(theta), st = std::sin(theta);
    const double ca = std::cos(row.alphaRad), sa = std::sin(row.alphaRad);
    Eigen::Isometry3d T;
    T.matrix() << ct, -st * ca, st * sa, row.aMm * ct, //
        st, ct * ca, -ct * sa, row.aMm * st,           //
        0, sa, ca, row.dMm,                            //
        0, 0, 0, 1;
    return T;
}

Eigen::Isometry3d forwardKinematics(const ArmModel& arm, const JointVector& q) {
    Eigen::Isometry3d T = dhTransform(arm.dh[0], q[0]);
    for (int i = 1; i < kArmJoints; ++i)
        T = T * dhTransform(arm.dh[i], q[i]);
    return T;
}

double toolPitch(const Eigen::Isometry3d& T_base_tool, double azimuthRad) {
    const Eigen::Vector3d x4 = T_base_tool.linear().col(0);
    const double outward = x4.x() * std::cos(azimuthRad) + x4.y() * std::sin(azimuthRad);
    return std::atan2(x4.z(), outward);
}

} // namespace sorter
