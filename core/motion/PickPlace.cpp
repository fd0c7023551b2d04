// Pick-and-place planning over the IK and the servo map.
#include "PickPlace.h"

#include "core/Angles.h"
#include "core/InverseKinematics.h"
#include "core/Kinematics.h"
#include "core/Text.h"

#include <algorithm>
#include <cmath>

namespace sorter {

namespace {
constexpr const char* kWords = "PickPlace";
} // namespace

double synchronizedDurationS(const ServoMap& map, const ServoAngles& from, const ServoAngles& to) {
    double t = 0;
    for (int i = 0; i < kServoCount; ++i) {
        const double travel = i < kArmJoints
                                  ? std::abs(radToDeg(to.jointsRad[i] - from.jointsRad[i]))
                                  : std::abs(to.gripperDeg - from.gripperDeg);
        t = std::max(t, travel / map.servos[i].maxSpeedDegPerS);
    }
    return t;
}

Result<std::vector<JointVector>> straightLine(const ArmModel& arm, const Eigen::Vector3d& fromMm,
                                              const Eigen::Vector3d& toMm, double pitchRad,
                                              double stepMm, const JointVector& qStart) {
    const double length = (toMm - fromMm).norm();
    const int n = std::max(1, int(std::ceil(length / std::max(stepMm, 1e-3))));
    std::vector<JointVector> out;
    JointVector q = qStart;
    for (int k = 0; k <= n; ++k) {
        IkRequest req;
        req.positionMm = fromMm + (toMm - fromMm) * (double(k) / n);
        req.pitchRad = pitchRad;
        req.searchPitch = false; // a straight segment keeps its pitch
        req.elbow = ElbowPreference::Any;
        const IkResult r = solveIk(arm, req, q);
        if (!r.ok())
            return Result<std::vector<JointVector>>::failure(
                said(kWords, QT_TRANSLATE_NOOP("PickPlace", "sample %1 of %2: %3"),
                     {std::to_string(k), std::to_string(n), describe(arm, r)}));
        q = r.chosenSolution()->q;
        out.push_back(q);
    }
    return Result<std::vector<JointVector>>::success(out);
}

const char* stepName(StepKind kind) {
    switch (kind) {
    case StepKind::Approach:
        return QT_TRANSLATE_NOOP("Step", "approach");
    case StepKind::Descend:
        return QT_TRANSLATE_NOOP("Step", "descend");
    case StepKind::CloseGripper:
        return QT_TRANSLATE_NOOP("Step", "close gripper");
    case StepKind::Lift:
        return QT_TRANSLATE_NOOP("Step", "lift");
    case StepKind::MoveToBin:
        return QT_TRANSLATE_NOOP("Step", "move to the bin");
    case StepKind::Release:
        return QT_TRANSLATE_NOOP("Step", "release");
    case StepKind::ReturnToWait:
        return QT_TRANSLATE_NOOP("Step", "return to wait");
    }
    return "?";
}

namespace {

// A step from the last pose: its waypoints as angles and pulses, its time at the speed limits.
// A step with a minimum time (the gripper closing) is slowed to take it: every segment evenly,
// or only the last (`stretchLast`: the gripper finishing at a standstill).
Result<MotionStep> makeStep(const ServoMap& map, StepKind kind, const ServoAngles& from,
                            const std::vector<ServoAngles>& waypoints, double minDurationS,
                            bool stretchLast = false) {
    MotionStep s;
    s.kind = kind;
    s.name = stepName(kind);
    const std::string& name = s.name;
    ServoAngles prev = from;
    for (const ServoAngles& w : waypoints) {
        const Result<ServoPulses> p = anglesToPulses(map, w);
        if (!p)
            return Result<MotionStep>::failure(name + ": " + p.error());
        s.waypoints.push_back(w);
        s.pulses.push_back(p.value());
        s.segmentS.push_back(synchronizedDurationS(map, prev, w));
        s.durationS += s.segmentS.back();
        prev = w;
    }
    if (s.durationS < minDurationS && !s.segmentS.empty()) {
        if (stretchLast || !(s.durationS > 0))
            s.segmentS.back() += minDurationS - s.durationS;
        else
            for (double& t : s.segmentS)
                t *= minDurationS / s.durationS;
        s.durationS = minDurationS;
    }
    return Result<MotionStep>::success(s);
}

ServoAngles lerp(const ServoAngles& a, const ServoAngles& b, double f) {
    return ServoAngles{a.jointsRad + f * (b.jointsRad - a.jointsRad),
                       a.gripperDeg + f * (b.gripperDeg - a.gripperDeg)};
}

} // namespace

std::vector<StepRun> PickPlan::moves() const {
    std::vector<StepRun> out;
    for (std::size_t k = 0; k < steps.size(); ++k) {
        if (out.empty() || !steps[out.back().last].joinsNext)
            out.push_back({k, k});
        else
            out.back().last = k;
    }
    return out;
}

double cycleLowerBoundS(const ServoMap& map, const PickPlan& plan, const ServoAngles& from,
                        const PickPlaceConfig& c) {
    const ServoAngles aboveOpen{plan.above.jointsRad, c.gripperOpenDeg};
    const ServoAngles graspOpen{plan.grasp.jointsRad, c.gripperOpenDeg};
    const ServoAngles graspClosed{plan.grasp.jointsRad, c.gripperClosedDeg};
    const ServoAngles aboveClosed{plan.above.jointsRad, c.gripperClosedDeg};
    const ServoAngles binClosed{plan.overBin.jointsRad, c.gripperClosedDeg};
    const ServoAngles binOpen{plan.overBin.jointsRad, c.gripperOpenDeg};
    const ServoAngles start{from.jointsRad, c.gripperOpenDeg}; // it released there
    return synchronizedDurationS(map, start, aboveOpen) +
           synchronizedDurationS(map, aboveOpen, graspOpen) +
           synchronizedDurationS(map, graspOpen, graspClosed) +
           synchronizedDurationS(map, graspClosed, aboveClosed) +
           synchronizedDurationS(map, aboveClosed, binClosed) +
           synchronizedDurationS(map, binClosed, binOpen);
}

Result<MotionStep> returnToWait(const ServoMap& map, const PickPlaceConfig& c,
                                const ServoAngles& from) {
    return makeStep(map, StepKind::ReturnToWait, from, {ServoAngles{c.waitPose, c.gripperOpenDeg}},
                    0);
}

Result<ServoPulses> waitingPulses(const ServoMap& map, const PickPlaceConfig& pick) {
    ServoAngles wait;
    wait.jointsRad = pick.waitPose;
    wait.gripperDeg = pick.gripperOpenDeg;
    return anglesToPulses(map, wait);
}

Result<PickPlan> planPickAndPlace(const ArmModel& armModel, const ServoMap& map,
                                  const PickPlaceConfig& c, const Eigen::Vector3d& fruitMm, int bin,
                                  const ServoAngles& current) {
    if (bin < 0 || bin >= int(c.binsMm.size()))
        return Result<PickPlan>::failure(said(
            kWords,
            QT_TRANSLATE_NOOP("PickPlace", "the bin must be 1, 2 or 3 (index 0 - 2), not index %1"),
            {std::to_string(bin)}));
    if (const std::string bad = map.validate(); !bad.empty())
        return Result<PickPlan>::failure(bad);
    // Every pose is solved within what the servos take, so that a servo whose calibrated zero
    // has moved its pulse limits inward makes the plan choose another pitch, not fail.
    const ArmModel arm = withinServoLimits(armModel, map);
    PickPlan plan;
    plan.start = current;

    // The grasp pitch: the steepest in the arm's range (from -90 deg, straight down) at which the
    // whole descent, from `approachAboveMm` back along the tool axis down to the fruit, is
    // reachable.
    const Eigen::Vector3d radial = Eigen::Vector3d(fruitMm.x(), fruitMm.y(), 0).normalized();
    std::vector<JointVector> descent;
    Eigen::Vector3d above;
    std::string lastReason;
    const double step = arm.pitchSearchStepRad;
    for (double p = std::max(degToRad(-90), arm.pitchSearchMinRad);
         p <= arm.pitchSearchMaxRad + 1e-12; p += step) {
        const Eigen::Vector3d toolAxis =
            std::cos(p) * radial + std::sin(p) * Eigen::Vector3d::UnitZ();
        const Eigen::Vector3d start = fruitMm - c.approachAboveMm * toolAxis;
        const auto line = straightLine(arm, start, fruitMm, p, c.stepMm, current.jointsRad);
        if (line) {
            descent = line.value();
            above = start;
            plan.pitchRad = p;
            break;
        }
        if (lastReason.empty())
            lastReason = line.error(); // the reason at the steepest pitch
    }
    if (descent.empty())
        return Result<PickPlan>::failure(said(
            kWords,
            QT_TRANSLATE_NOOP("PickPlace",
                              "grasp: no pitch in the arm's range reaches the fruit and the %1 mm "
                              "above it (at the steepest: %2)"),
            {std::to_string(int(c.approachAboveMm)), lastReason}));

    auto angles = [](const JointVector& q, double gripper) { return ServoAngles{q, gripper}; };
    ServoAngles pose = current;
    auto add = [&](StepKind kind, const std::vector<ServoAngles>& wps, double minS,
                   bool stretchLast = false) -> std::string {
        Result<MotionStep> s = makeStep(map, kind, pose, wps, minS, stretchLast);
        if (!s)
            return s.error();
        pose = s->waypoints.back();
        plan.cycleTimeS += s->durationS;
        plan.steps.push_back(std::move(s.value()));
        return {};
    };
    auto line = [&](const Eigen::Vector3d& from, const Eigen::Vector3d& to, double gripper,
                    std::vector<ServoAngles>& out) -> std::string {
        const auto l = straightLine(arm, from, to, plan.pitchRad, c.stepMm, pose.jointsRad);
        if (!l)
            return l.error();
        for (const JointVector& q : l.value())
            out.push_back(angles(q, gripper));
        return {};
    };

    std::string err;
    std::vector<ServoAngles> wps;
    plan.above = angles(descent.front(), c.gripperOpenDeg);
    plan.grasp = angles(descent.back(), c.gripperOpenDeg);
    if (!(err = add(StepKind::Approach, {plan.above}, 0)).empty())
        return Result<PickPlan>::failure(err);
    for (std::size_t k = 1; k < descent.size(); ++k)
        wps.push_back(angles(descent[k], c.gripperOpenDeg));
    if (!(err = add(StepKind::Descend, wps, 0)).empty())
        return Result<PickPlan>::failure(
            said(kWords, QT_TRANSLATE_NOOP("PickPlace", "descend: %1"), {err}));
    if (!(err = add(StepKind::CloseGripper, {angles(pose.jointsRad, c.gripperClosedDeg)},
                    c.gripperTimeS))
             .empty())
        return Result<PickPlan>::failure(err);
    wps.clear();
    if (!(err = line(fruitMm, above, c.gripperClosedDeg, wps)).empty() ||
        !(err = add(StepKind::Lift, wps, 0)).empty())
        return Result<PickPlan>::failure(
            said(kWords, QT_TRANSLATE_NOOP("PickPlace", "lift: %1"), {err}));
    IkRequest drop;
    drop.positionMm = c.binsMm[std::size_t(bin)];
    const IkResult b = solveIk(arm, drop, pose.jointsRad);
    if (!b.ok())
        return Result<PickPlan>::failure(said(
            kWords, QT_TRANSLATE_NOOP("PickPlace", "move to the bin: %1"), {describe(arm, b)}));
    const ServoAngles lifted = pose;
    plan.overBin = angles(b.chosenSolution()->q, c.gripperClosedDeg);
    // The move to the bin is one straight line in joint space (every servo at a steady pace);
    // with blending the gripper starts opening on its last part, once the tool is over the bin.
    const double binS = synchronizedDurationS(map, lifted, plan.overBin);
    double openFrom = 1; // the fraction of the way where the gripper starts opening
    if (c.blend && binS > 0) {
        openFrom = std::clamp(1 - c.releaseLeadS / binS, 0.0, 1.0);
        const Eigen::Vector2d dropXy = drop.positionMm.head<2>();
        const int kSamples = 200;
        for (int k = int(std::ceil(openFrom * kSamples)); k <= kSamples; ++k) {
            const double f = double(k) / kSamples;
            const Eigen::Vector3d tool =
                forwardKinematics(arm, lerp(lifted, plan.overBin, f).jointsRad).translation();
            if ((tool.head<2>() - dropXy).norm() <= c.releaseWithinMm) {
                openFrom = std::max(openFrom, f);
                break;
            }
            if (k == kSamples)
                openFrom = 1;
        }
    }
    wps.clear();
    const int pieces =
        std::max(1, int(std::ceil(openFrom * binS / std::max(c.binPieceS, 1e-3) - 1e-9)));
    for (int k = 1; k <= pieces; ++k)
        wps.push_back(lerp(lifted, plan.overBin, openFrom * k / pieces));
    if (!(err = add(StepKind::MoveToBin, wps, 0)).empty())
        return Result<PickPlan>::failure(err);
    wps.clear();
    if (openFrom < 1) {
        // The rest of the way with the gripper opening at its own pace, then the rest of the
        // opening at the drop point.
        const double restS = (1 - openFrom) * binS;
        const double gripperSpeed = map.servos[kGripperServo].maxSpeedDegPerS;
        const double toward = c.gripperOpenDeg < c.gripperClosedDeg ? -1 : 1;
        double mid = c.gripperClosedDeg + toward * gripperSpeed * restS;
        if ((mid - c.gripperOpenDeg) * toward > 0)
            mid = c.gripperOpenDeg;
        wps.push_back(angles(plan.overBin.jointsRad, mid));
    }
    wps.push_back(angles(plan.overBin.jointsRad, c.gripperOpenDeg));
    if (!(err = add(StepKind::Release, wps, c.gripperTimeS, true)).empty())
        return Result<PickPlan>::failure(err);
    if (c.blend) {
        plan.steps[std::size_t(StepKind::Approach)].joinsNext = true;
        for (StepKind k : {StepKind::CloseGripper, StepKind::Lift, StepKind::MoveToBin})
            plan.steps[std::size_t(k)].joinsNext = true;
    }
    return Result<PickPlan>::success(plan);
}

} // namespace sorter
