// The manipulator model: D-H rows, joint limits and the inverse-kinematics settings of one arm.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

namespace sorter {

constexpr int kArmJoints = 4;
using JointVector = Eigen::Matrix<double, kArmJoints, 1>; // radians

// One standard D-H row: T = Rz(theta) Tz(d) Tx(a) Rx(alpha), theta = q + thetaOffset.
struct DhRow {
    double aMm = 0;
    double dMm = 0;
    double alphaRad = 0;
    double thetaOffsetRad = 0;
};

struct JointLimit {
    double minRad = 0;
    double maxRad = 0;
    bool contains(double qRad) const { return qRad >= minRad && qRad <= maxRad; }
};

struct ArmModel {
    std::string name = "paper";
    std::array<DhRow, kArmJoints> dh{};
    std::array<JointLimit, kArmJoints> limits{};
    int servoCount = 5; // base, shoulder, elbow, wrist, gripper

    // Tool pitch range the IK may search when the requested pitch is out of reach.
    double pitchSearchMinRad = 0;
    double pitchSearchMaxRad = 0;
    double pitchSearchStepRad = 0;

    // The paper's Table 1 with joint limits of +-90 deg around each zero, as hobby servos allow.
    static ArmModel paper();

    // Empty when the model is usable; otherwise what is wrong with it.
    std::string validate() const;

    // The closed-form IK needs this arm class: a base yaw joint (alpha1 = +-90 deg handled as +90)
    // followed by a planar shoulder-elbow-wrist chain (alpha2 = alpha3 = 0, d2 = d3 = d4 = 0).
    bool supportsClosedFormIk() const;

    // Longest reach of the wrist point from the shoulder axis, and the radius of the dead zone.
    double wristReachMaxMm() const;
    double wristReachMinMm() const;
};

} // namespace sorter
