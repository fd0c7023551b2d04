// Pickability: IK from above first, then the pitch search of the arm's range.
#include "Workspace.h"

namespace sorter {

PickReach queryPick(const ArmModel& arm, const Eigen::Isometry3d& T_base_table,
                    const Eigen::Vector3d& tablePointMm, double graspHeightMm,
                    const JointVector& qCurrent) {
    IkRequest req;
    req.positionMm =
        T_base_table * Eigen::Vector3d(tablePointMm.x(), tablePointMm.y(), graspHeightMm);
    req.pitchRad = -std::numbers::pi / 2;
    req.searchPitch = true;
    PickReach out;
    out.ik = solveIk(arm, req, qCurrent);
    out.pickable = out.ik.ok();
    out.fromAbove = out.ik.ok() && !out.ik.pitchAdjusted;
    return out;
}

} // namespace sorter
