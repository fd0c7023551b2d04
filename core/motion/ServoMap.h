// Joint angles <-> servo pulses for the five hobby servos (base, shoulder, elbow, wrist, gripper).
// Pulses outside a servo's limits are refused with which servo and why, never clamped.
#pragma once

#include "core/ArmModel.h"
#include "core/Result.h"

#include <array>
#include <string>

namespace sorter {

constexpr int kServoCount = 5; // four joints and the gripper
constexpr int kGripperServo = 4;

struct ServoChannel {
    std::string name;
    int channel = 0;                  // controller output
    double pulseAtZeroUs = 1500;      // pulse at the joint's zero angle
    double usPerDeg = 2000.0 / 180.0; // sign gives the direction
    double minPulseUs = 500, maxPulseUs = 2500;
    double minAngleDeg = -90, maxAngleDeg = 90;
    double maxSpeedDegPerS = 180; // loaded: a standard servo's 0.17 s / 60 deg is 350 unloaded
};

using ServoPulses =
    std::array<int, kServoCount>; // whole microseconds, as the controllers take them

struct ServoAngles {
    JointVector jointsRad = JointVector::Zero();
    double gripperDeg = 0;
};

struct ServoMap {
    std::array<ServoChannel, kServoCount> servos;

    // Standard hobby servos (500 - 2500 us over 180 deg) on channels 0 - 4, joint limits from the
    // arm.
    static ServoMap defaults(const ArmModel& arm);
    std::string validate() const; // empty when usable
};

// The arm with each joint's limits narrowed to what its servo takes: its angle limits and the
// angles its pulse limits give (a calibrated zero moves these). Plans solved on it never ask a
// servo for a pulse it refuses. A joint whose servo takes no angle within the arm's limits gets
// an empty range (min above max), which the inverse kinematics reports as a joint limit.
ArmModel withinServoLimits(const ArmModel& arm, const ServoMap& map);

// Refused (with the servo and the reason) when an angle is outside its servo's angle or pulse
// limits.
Result<ServoPulses> anglesToPulses(const ServoMap& map, const ServoAngles& angles);
// Refused when a pulse is outside its servo's pulse limits.
Result<ServoAngles> pulsesToAngles(const ServoMap& map, const ServoPulses& pulses);

} // namespace sorter
