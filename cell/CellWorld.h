// The simulated cell's physics: where the arm really puts its gripper (the servos' static error
// included), whether the claw takes the fruit, and where a released fruit lands. It changes the
// scene the synthetic camera renders: a grasped fruit leaves the table, a knocked one moves. Pure
// computation, no clock and no threads.
#pragma once

#include "cell/CellLayout.h"
#include "core/ArmModel.h"
#include "core/motion/PickPlace.h"
#include "core/vision/SyntheticScene.h"

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace sorter {

// The claw: two jaws closing across the arm's vertical plane. Each jaw's pad is a strip
// `padLengthMm` long along the tool axis, centred on the tool point, and `padWidthMm` wide in the
// arm's plane.
struct ClawModel {
    double openingMm = 90; // between the open jaws
    double padWidthMm = 30;
    double padLengthMm = 36;
    // The pads hold the fruit if its equator lies on them with this much pad to spare, and if
    // they close within this fraction of its radius of its centre along the arm.
    double gripMarginMm = 4;
    double radialToleranceRatio = 0.35;
    double knockMm = 12; // how far a jaw landing on a fruit pushes it, at most
    // The gap between the jaws goes linearly from `openingMm` at the open angle to
    // `closedGapMm` at the closed one (with nothing between them); a held fruit lets go once the
    // gap is `letGoMarginMm` wider than it.
    double closedGapMm = 20;
    double letGoMarginMm = 2;
};

struct GraspOutcome {
    bool grasped = false;
    std::string reason;                                 // when not
    Eigen::Vector3d offsetMm = Eigen::Vector3d::Zero(); // fruit centre - claw centre: across,
                                                        // along the arm, up
};

struct ReleaseOutcome {
    int bin = -1; // 0 small, 1 medium, 2 large; -1 missed every bin
    std::string reason;
    Eigen::Vector2d landedMm = Eigen::Vector2d::Zero(); // where it came down (table frame)
    double speedMmS = 0;                                // the claw's speed as it let go
};

class CellWorld {
  public:
    CellWorld(Scene& scene, const ArmModel& arm, const CellLayout& layout,
              const PickPlaceConfig& pick, const ClawModel& claw, std::uint64_t seed);

    const CellLayout& layout() const { return layout_; }
    // Another cell file: other bins (their drop points in the base frame, their radius). The
    // base stays where the arm stands: a file does not move it. What lies on the table and in
    // the bins stays.
    void setCell(const CellLayout& layout, const PickPlaceConfig& pick);
    const ClawModel& claw() const { return claw_; }
    Scene& scene() { return scene_; }
    const Scene& scene() const { return scene_; }

    // The claw closes with the servos at `actual` (the angles they really reached). A fruit in
    // its grip leaves the table; one a jaw landed on is pushed aside.
    GraspOutcome closeClaw(const JointVector& actual);
    // The claw opens with the servos at `actual`: the held fruit drops into the bin below, if any.
    ReleaseOutcome openClaw(const JointVector& actual);
    // The claw opens along a motion: `actual` the servos' real angles every `dtS` seconds from
    // the moment the gripper starts opening. The fruit lets go when the jaws have opened past
    // it, leaves with the claw's velocity at that moment and lands where it falls (dropped from
    // its height onto the table's plane); the bin it lands in takes it.
    ReleaseOutcome releaseAlong(const std::vector<ServoAngles>& actual, double dtS);
    // The gap between the jaws at a gripper angle.
    double jawGapMm(double gripperDeg) const;

    std::optional<SceneFruit> held() const { return held_; }
    // After an e-stop: the operator takes the fruit out of the claw and puts it back where it lay.
    void returnHeldToTable();
    // Fruit in each bin, in the order they arrived.
    const std::array<std::vector<SceneFruit>, 3>& bins() const { return bins_; }
    int dropped() const { return dropped_; } // missed every bin
    Eigen::Vector3d binTableMm(int bin) const;

  private:
    Scene& scene_;
    ArmModel arm_;
    CellLayout layout_;
    PickPlaceConfig pick_;
    ClawModel claw_;
    std::mt19937_64 rng_;
    std::optional<SceneFruit> held_;
    std::array<std::vector<SceneFruit>, 3> bins_;
    int dropped_ = 0;
};

} // namespace sorter
