// The arm calibration and the cell file: the file's base and marker as the solver's start, and
// the result written back (the base's pose, each servo's pulse at zero, the record).
#pragma once

#include "ArmCalibration.h"
#include "io/CellFile.h"

#include <string>

namespace sorter {

// The placement the cell file states (no zero offsets: its pulses at zero are taken as right).
ArmPlacement placementOf(const CellFile& cell);

// The solver's input for `cell` on `arm`, without observations.
ArmCalibrationInput armCalibrationInput(const CellFile& cell, const ArmModel& arm,
                                        ArmCalibrationMethod method);

// `cell` with the calibration applied: the base's pose from it, and joints 2 - 4's pulses at zero
// moved by their offsets (a joint really at commanded + offset is commanded offset less, so the
// pulse for zero moves by -offset x us per degree); joint 1's offset is in the yaw. The record
// says when, how and how well. Refused when a pulse at zero would leave the servo's pulse
// limits or the waiting pose would leave them (nothing changed then). Link scales are not
// written: the arm model's file holds the links.
Result<CellFile> applyArmCalibration(const CellFile& cell, const ArmCalibration& calibration,
                                     const HeldOutError& heldOut, const std::string& dateUtc);

// A table point for touch-off, and the joints commanded when the tip was on it (when recorded).
struct TouchMark {
    Eigen::Vector3d tableMm = Eigen::Vector3d::Zero();
    std::optional<JointVector> commandedRad;
};

// A touch-off points file (YAML): `points: [{table_mm: [x, y, z], pulses_us: [5 pulses]} ...]`,
// or `joints_deg: [4 angles]` instead of the pulses, or neither (the points to touch). Pulses
// are turned into angles by `map`. Refused, with the point and the reason, when malformed.
Result<std::vector<TouchMark>> loadTouchPoints(const std::string& path, const ServoMap& map);

// Eight marks to touch: 160 and 200 mm from the base, at -60, -20, 20 and 60 deg from its x axis,
// on the table, where `cell` believes the base stands.
std::vector<TouchMark> defaultTouchMarks(const CellFile& cell);

// For a simulation whose truth is known (a simulated operator): the joints, as whole-us pulses on
// `cell`'s map read back, that put the real tip on `pointMm` (table frame) from the base really at
// `trueTableBase` with each servo off by `errorsDeg`; the pitch nearest `preferredPitchDeg` (within
// -90 to -30 deg) that the servos allow. Nullopt where none does.
std::optional<JointVector> jointsTouching(const ArmModel& arm, const CellFile& cell,
                                          const Eigen::Isometry3d& trueTableBase,
                                          const std::array<double, kServoCount>& errorsDeg,
                                          const Eigen::Vector3d& pointMm, double preferredPitchDeg);

// Where a claw really lands, for a simulation whose truth is known: the cell `believed` plans
// each target (the tool point at `target`, taken from above, as the loop grasps), its servo map
// turns the angles into whole-us pulses, and the real arm turns them by `trueLaw` plus each
// servo's error, from its base at `trueTableBase`.
// Per target, mm; NaN where `believed` cannot reach it within its servos' limits.
std::vector<double> clawErrorsAt(const ArmModel& arm, const CellFile& believed,
                                 const Eigen::Isometry3d& trueTableBase, const ServoMap& trueLaw,
                                 const std::array<double, kServoCount>& errorsDeg,
                                 const std::vector<Eigen::Vector3d>& targets);
struct ClawErrors {
    double rmsMm = 0, maxMm = 0;
    int reached = 0, unreachable = 0;
};
// RMS and max over the targets reached (and, given `alsoReached`, reached there too: before
// and after a calibration compared on the same targets).
ClawErrors summarize(const std::vector<double>& errors,
                     const std::vector<double>* alsoReached = nullptr);

// `n` fruit-centre targets (30 mm above the table) over the arm's working area as `cell` has it:
// 120 - 240 mm from the base's axis, within +-70 deg of its x axis.
std::vector<Eigen::Vector3d> workingAreaTargets(const CellFile& cell, int n, std::uint64_t seed);

} // namespace sorter
