// Jog arithmetic: IK for Cartesian jogs, FK for the pose shown.
#include "JogSolver.h"

#include "core/Angles.h"
#include "core/InverseKinematics.h"
#include "core/Kinematics.h"

#include <cmath>

namespace sorter {

void registerJogMetaTypes() {
    registerServoMetaTypes();
    qRegisterMetaType<CartesianJog>();
    qRegisterMetaType<CartesianJogAnswer>();
    qRegisterMetaType<ArmPose>();
}

JogSolver::JogSolver(const ArmModel& arm, const ServoMap& map, QObject* parent)
    : QObject(parent), arm_(arm), map_(map) {
    registerJogMetaTypes();
}

void JogSolver::setMap(const ServoMap& map) {
    map_ = map;
}

CartesianJogAnswer JogSolver::answer(const CartesianJog& jog) const {
    CartesianJogAnswer a;
    a.id = jog.id;
    IkRequest req;
    req.positionMm = jog.positionMm;
    req.pitchRad = degToRad(jog.pitchDeg);
    req.searchPitch = true;
    const IkResult r = solveIk(arm_, req, jog.from.jointsRad);
    if (!r.ok()) {
        // The IK's own words ("out of reach: the wrist point would be ..."), said once.
        QString why = QString::fromStdString(describe(arm_, r));
        if (!why.isEmpty())
            why[0] = why[0].toUpper();
        a.message = why;
        return a;
    }
    a.target = jog.from;
    a.target.jointsRad = r.chosenSolution()->q;
    a.reachedPitchDeg = radToDeg(r.pitchRad);
    if (const auto p = anglesToPulses(map_, a.target); !p) {
        a.message = tr("Refused: %1").arg(QString::fromStdString(p.error()));
        return a;
    }
    a.ok = true;
    // The pitch search may have reached the point at another pitch: say so, to 0.1 deg shown.
    if (std::abs(a.reachedPitchDeg - jog.pitchDeg) > 0.05)
        a.message = tr("Reached at pitch %1 deg (the asked pitch is out of reach)")
                        .arg(a.reachedPitchDeg, 0, 'f', 1);
    return a;
}

ArmPose JogSolver::poseOf(const ServoPulses& pulses) const {
    ArmPose pose;
    const Result<ServoAngles> a = pulsesToAngles(map_, pulses);
    if (!a) {
        pose.why = QString::fromStdString(a.error());
        return pose;
    }
    const Eigen::Isometry3d T = forwardKinematics(arm_, a->jointsRad);
    pose.known = true;
    pose.angles = a.value();
    pose.toolMm = T.translation();
    pose.toolPitchDeg = radToDeg(toolPitch(T, std::atan2(pose.toolMm.y(), pose.toolMm.x())));
    return pose;
}

void JogSolver::solve(const CartesianJog& jog) {
    emit solved(answer(jog));
}

void JogSolver::describePulses(const ServoPulses& pulses) {
    emit poseChanged(poseOf(pulses));
}

} // namespace sorter
