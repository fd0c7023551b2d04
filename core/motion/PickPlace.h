// Motion of the pick-and-place cycle as data: synchronised joint moves (every joint starts and
// arrives together, the slowest at its speed limit), straight Cartesian descents and lifts sampled
// through the IK, and the sequence approach - descend - close - lift - to the bin - release - wait.
#pragma once

#include "ServoMap.h"
#include "core/Angles.h"
#include "core/ArmModel.h"
#include "core/Result.h"

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace sorter {

// Time of a synchronised move: the largest joint travel over that joint's speed limit.
double synchronizedDurationS(const ServoMap& map, const ServoAngles& from, const ServoAngles& to);

// Joint waypoints along the straight line from `fromMm` to `toMm` at a constant tool pitch, one
// every `stepMm` (both ends included), each solved by IK and checked against the joint limits. The
// branch is kept continuous: each sample is solved nearest to the previous one.
Result<std::vector<JointVector>> straightLine(const ArmModel& arm, const Eigen::Vector3d& fromMm,
                                              const Eigen::Vector3d& toMm, double pitchRad,
                                              double stepMm, const JointVector& qStart);

struct PickPlaceConfig {
    double approachAboveMm =
        40; // approach and lift this far above the grasp point (the paper arm is small)
    // Drop points per grade (small, medium, large) in the base frame, on the arm's right within the
    // reach of joint 1's +-90 deg.
    std::array<Eigen::Vector3d, 3> binsMm = {Eigen::Vector3d(30, -150, 90),
                                             Eigen::Vector3d(100, -115, 90),
                                             Eigen::Vector3d(150, -40, 90)};
    // rad: the arm raised, its forearm and hand up over the base, out of the camera's way (the
    // base stands at the near edge of the view: from the table only its column shows).
    JointVector waitPose = JointVector(0, degToRad(80), degToRad(-10), 0);
    double gripperOpenDeg = 0, gripperClosedDeg = 70;
    double gripperTimeS = 0.25; // at least, to close on the fruit or open
    double stepMm = 5;          // Cartesian sampling
    // Blending. On: the approach runs on into the descent and the lift into the move to the bin
    // (each pair one move on the controller: no stop between them), the gripper starts opening
    // `releaseLeadS` before the arm arrives over the bin (no sooner than the tool is within
    // `releaseWithinMm` of the drop point: the fruit is over the bin), and the move to the bin
    // comes in pieces of at most `binPieceS` (the loop may take a frame between two). Off: every
    // step is a move of its own and the gripper opens at the drop point.
    bool blend = true;
    double releaseLeadS = 0.06;
    double releaseWithinMm = 40;
    double binPieceS = 0.05;
};

// The steps of a pick and place, in their order.
enum class StepKind { Approach, Descend, CloseGripper, Lift, MoveToBin, Release, ReturnToWait };
// "approach", "descend", "close gripper", "lift", "move to the bin", "release", "return to wait".
// The step's name, in English (the JSON's "name"); marked for translation in the context "Step",
// so that said("Step", stepName(kind)) (core/Text.h) gives it in a person's language.
const char* stepName(StepKind kind);

struct MotionStep {
    StepKind kind = StepKind::Approach;
    std::string name;                   // stepName(kind), for people
    std::vector<ServoAngles> waypoints; // the step ends at the last one
    std::vector<ServoPulses> pulses;    // the same, as pulses
    std::vector<double> segmentS;       // time to reach each waypoint from the one before
    double durationS = 0;               // their sum
    // The arm runs on into the next step without stopping: both go to the controller as one
    // move, their segments back to back.
    bool joinsNext = false;
};

// The steps of a plan that go to the controller together: [first, last] (last joins nothing).
struct StepRun {
    std::size_t first = 0, last = 0;
};

struct PickPlan {
    std::vector<MotionStep> steps; // approach to release: the arm ends over the bin
    double cycleTimeS = 0;
    double pitchRad = 0; // the grasp pitch the IK found
    // The cycle's poses: where it starts, above the fruit (open), at the grasp (open), over the
    // bin (closed, before the release).
    ServoAngles start, above, grasp, overBin;
    std::vector<StepRun> moves() const;
};

// The least time the servos need, each at its speed limit, for the part of a cycle no plan can
// avoid: from `from` (where the previous cycle released) to above the fruit, down to the grasp,
// the gripper closing, up to above the fruit, to the bin, the gripper opening; each leg point to
// point (a straight line in joint space) at the pace of its slowest joint, nothing overlapped.
double cycleLowerBoundS(const ServoMap& map, const PickPlan& plan, const ServoAngles& from,
                        const PickPlaceConfig& config);

// The step that takes the arm from `from` back to the waiting pose (gripper open), out of the
// camera's view: refused when the waiting pose is outside the map.
Result<MotionStep> returnToWait(const ServoMap& map, const PickPlaceConfig& config,
                                const ServoAngles& from);

// The waiting pose with the gripper open, as the servo map's pulses (where a controller starts
// servos that generate nothing yet), or why it is outside the map.
Result<ServoPulses> waitingPulses(const ServoMap& map, const PickPlaceConfig& pick);

// Plans the cycle for a fruit whose centre is at `fruitMm` (base frame), dropped into `bin` (0, 1
// or 2: an index into `config.binsMm`), from `current`: approach, descend, close, lift, to the
// bin, release; the arm ends over the bin (the next cycle starts there; returnToWait() takes it
// out of the view). Refused with the step and the reason when any part of it cannot be reached or
// leaves a servo's limits.
Result<PickPlan> planPickAndPlace(const ArmModel& arm, const ServoMap& map,
                                  const PickPlaceConfig& config, const Eigen::Vector3d& fruitMm,
                                  int bin, const ServoAngles& current);

} // namespace sorter
