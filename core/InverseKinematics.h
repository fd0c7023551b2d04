// Closed-form inverse kinematics of the 4-DOF arm, eq. (4)-(9) with the paper's errata fixed:
// position and tool pitch in, every solution out, each checked against the joint limits.
#pragma once

#include "ArmModel.h"

#include <Eigen/Core>
#include <array>
#include <numbers>
#include <string>

namespace sorter {

// Elbow up: q3 (D-H) <= 0, the elbow above the shoulder-wrist line when the wrist is in front of
// the shoulder in the direction joint 1 faces. Reaching over the back is told by
// IkSolution::baseFlipped.
enum class Elbow { Up, Down };
enum class ElbowPreference { Up, Down, Any };

enum class IkStatus {
    Ok,
    InvalidTarget,  // a coordinate or the pitch is not a finite number
    OutOfReach,     // the wrist point lies beyond a2 + a3 from the shoulder
    InsideDeadZone, // the wrist point lies within |a2 - a3| of the shoulder
    JointLimit,     // solutions exist, but each violates a joint limit
    UnsupportedArm, // the arm model is not of the class the closed form solves
};

const char* toString(IkStatus status); // stable machine-readable names: "out_of_reach", ...
const char* toString(Elbow elbow);     // "up" / "down"

struct IkRequest {
    Eigen::Vector3d positionMm = Eigen::Vector3d::Zero(); // tool point in the base frame
    // Tool pitch: x4 above the horizontal, 0 = pointing away from the base axis, -90 deg = down.
    double pitchRad = -std::numbers::pi / 2;
    bool searchPitch = true; // if the pitch fails, try the nearest pitch in the arm's search range
    ElbowPreference elbow = ElbowPreference::Up;
};

struct IkSolution {
    JointVector q = JointVector::Zero(); // radians; within the limits' range where one fits
    double pitchRad = 0;
    Elbow elbow = Elbow::Up;
    bool baseFlipped =
        false; // joint 1 faces away from the target and the arm reaches over the back
    bool withinLimits = false;
    int violatedJoint = -1;    // first joint (0-based) outside its limits, -1 if none
    double limitExcessRad = 0; // summed distance outside the limits
};

constexpr int kMaxIkSolutions = 4; // two base branches x two elbow branches

struct IkResult {
    IkStatus status = IkStatus::InvalidTarget;
    std::array<IkSolution, kMaxIkSolutions> solutions{};
    int count = 0;
    int chosen = -1;     // index into solutions, -1 when none is usable
    int limitJoint = -1; // for JointLimit: the joint that blocks the nearest solution
    double requestedPitchRad = 0;
    double pitchRad = 0; // the pitch the solutions reach (differs after a pitch search)
    bool pitchAdjusted = false;
    bool pitchSearched = false;
    double wristDistanceMm =
        0; // shoulder to wrist point, facing the target, at the requested pitch

    bool ok() const { return status == IkStatus::Ok; }
    const IkSolution* chosenSolution() const { return chosen >= 0 ? &solutions[chosen] : nullptr; }
};

// Solves for the requested pose. `qCurrent` seeds the choice (smallest motion) and joint 1 when the
// target lies on the base axis. Never throws, never returns NaN; failure is a status with a reason.
IkResult solveIk(const ArmModel& arm, const IkRequest& request, const JointVector& qCurrent);

// One line that says why a result failed (or what it chose), for people.
std::string describe(const ArmModel& arm, const IkResult& result);

} // namespace sorter
