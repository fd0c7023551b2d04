// Workspace queries: can the arm take a fruit at this table point, and how.
#pragma once

#include "ArmModel.h"
#include "InverseKinematics.h"

#include <Eigen/Geometry>

namespace sorter {

struct PickReach {
    bool pickable = false;  // reachable from above or at some pitch of the arm's search range
    bool fromAbove = false; // reachable with the tool pointing straight down
    IkResult ik;            // the solve behind the answer (its pitch, its reason when not pickable)
};

// `tablePointMm` is a point on the table (z ignored) in the table frame; the grasp point lies
// `graspHeightMm` above it (the fruit's centre). `T_base_table` places the table in the base frame.
PickReach queryPick(const ArmModel& arm, const Eigen::Isometry3d& T_base_table,
                    const Eigen::Vector3d& tablePointMm, double graspHeightMm,
                    const JointVector& qCurrent);

} // namespace sorter
