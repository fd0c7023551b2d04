// Servo mapping and the pick-and-place motion: exact pulse round trips, refusals that name the
// servo, synchronised timing, straight Cartesian segments, and a whole cycle that stays in limits.
#include "core/Angles.h"
#include "core/Kinematics.h"
#include "core/motion/PickPlace.h"

#include <QtTest>

#include <random>

using namespace sorter;

class TestMotion : public QObject {
    Q_OBJECT
  private slots:
    void pulsesRoundTripExactly();
    void outOfLimitAnglesAreRefusedNotClamped();
    void synchronisedMoveTakesTheSlowestJointsTime();
    void straightLineStaysOnTheLine();
    void pickAndPlaceCycleStaysWithinLimits();
    void unreachableFruitIsRefusedWithTheStep();
    void plansKeepToServoLimitsACalibratedZeroNarrowed();
    void blendedPlanRunsOnWhereItNeedNotStop();
    void theGripperOpensOverTheBinOnTheWayIn();
    void theLowerBoundIsTheUnavoidableLegsAtTheSpeedLimits();
};

void TestMotion::pulsesRoundTripExactly() {
    const ServoMap map = ServoMap::defaults(ArmModel::paper());
    QVERIFY(map.validate().empty());
    // Every whole pulse of the joints' range maps to an angle and back to itself.
    for (int us = 600; us <= 2400; ++us) {
        ServoPulses p{us, us, us, us, 1500};
        const auto a = pulsesToAngles(map, p);
        QVERIFY(a.ok());
        const auto back = anglesToPulses(map, a.value());
        QVERIFY2(back.ok(), back.error().c_str());
        QCOMPARE(back.value(), p);
    }
    // Angles come back within half a pulse step (0.045 deg for 11.1 us/deg).
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-90, 90);
    for (int i = 0; i < 1000; ++i) {
        ServoAngles a{
            JointVector(degToRad(u(rng)), degToRad(u(rng)), degToRad(u(rng)), degToRad(u(rng))),
            30};
        const auto p = anglesToPulses(map, a);
        QVERIFY(p.ok());
        const auto back = pulsesToAngles(map, p.value());
        QVERIFY(back.ok());
        QVERIFY(radToDeg((back->jointsRad - a.jointsRad).cwiseAbs().maxCoeff()) <=
                0.5 / map.servos[0].usPerDeg + 1e-9);
    }
}

void TestMotion::outOfLimitAnglesAreRefusedNotClamped() {
    ServoMap map = ServoMap::defaults(ArmModel::paper());
    ServoAngles a{JointVector(0, degToRad(95), 0, 0), 0};
    auto r = anglesToPulses(map, a);
    QVERIFY(!r.ok());
    QVERIFY2(QString::fromStdString(r.error()).contains(QLatin1String("shoulder")),
             r.error().c_str());
    // Within the angle limits but past the pulse limits: refused too, naming the pulse.
    map.servos[2].maxPulseUs = 2000;
    a = {JointVector(0, 0, degToRad(60), 0), 0};
    r = anglesToPulses(map, a);
    QVERIFY(!r.ok());
    QVERIFY(QString::fromStdString(r.error()).contains(QLatin1String("elbow")));
    QVERIFY(QString::fromStdString(r.error()).contains(QLatin1String("pulse limits")));
    QVERIFY(!pulsesToAngles(map, ServoPulses{1500, 1500, 2100, 1500, 1500}).ok());
    // The sign of us per degree turns a servo round.
    map = ServoMap::defaults(ArmModel::paper());
    map.servos[0].usPerDeg = -map.servos[0].usPerDeg;
    const auto p = anglesToPulses(map, {JointVector(degToRad(45), 0, 0, 0), 0});
    QVERIFY(p.ok());
    QCOMPARE(p.value()[0], 1000);
}

void TestMotion::synchronisedMoveTakesTheSlowestJointsTime() {
    ServoMap map = ServoMap::defaults(ArmModel::paper());
    map.servos[0].maxSpeedDegPerS = 120;
    map.servos[1].maxSpeedDegPerS = 60; // a slow shoulder
    const ServoAngles from{JointVector::Zero(), 0};
    const ServoAngles to{JointVector(degToRad(90), degToRad(45), 0, 0), 0};
    // Base: 90 deg at 120 deg/s = 0.75 s; shoulder: 45 deg at 60 deg/s = 0.75 s; both 0.75 s.
    QVERIFY(std::abs(synchronizedDurationS(map, from, to) - 0.75) < 1e-12);
    const ServoAngles to2{JointVector(degToRad(30), degToRad(45), 0, 0), 0};
    QVERIFY(std::abs(synchronizedDurationS(map, from, to2) - 0.75) < 1e-12); // the shoulder decides
}

void TestMotion::straightLineStaysOnTheLine() {
    const ArmModel arm = ArmModel::paper();
    const Eigen::Vector3d a(120, -40, 48), b(120, -40, 28);
    const auto l = straightLine(arm, a, b, degToRad(-90), 5, JointVector::Zero());
    QVERIFY2(l.ok(), l.error().c_str());
    QCOMPARE(int(l->size()), 5);
    for (std::size_t k = 0; k < l->size(); ++k) {
        const Eigen::Vector3d p = forwardKinematics(arm, l.value()[k]).translation();
        const Eigen::Vector3d expect = a + (b - a) * (double(k) / 4);
        QVERIFY((p - expect).norm() < 1e-9);
        if (k > 0) // continuous branch: neighbouring samples are close in joint space
            QVERIFY((l.value()[k] - l.value()[k - 1]).cwiseAbs().maxCoeff() < degToRad(10));
    }
    // Through the dead zone or out of reach, the sample that fails is named.
    const auto bad = straightLine(arm, Eigen::Vector3d(150, 0, 30), Eigen::Vector3d(400, 0, 30),
                                  degToRad(-90), 10, JointVector::Zero());
    QVERIFY(!bad.ok());
    QVERIFY(QString::fromStdString(bad.error()).startsWith(QLatin1String("sample")));
}

void TestMotion::pickAndPlaceCycleStaysWithinLimits() {
    const ArmModel arm = ArmModel::paper();
    const ServoMap map = ServoMap::defaults(arm);
    const PickPlaceConfig config;
    const ServoAngles start{config.waitPose, config.gripperOpenDeg};
    for (int bin = 0; bin < 3; ++bin) {
        const Eigen::Vector3d fruit(140, 30, 28);
        const auto plan = planPickAndPlace(arm, map, config, fruit, bin, start);
        QVERIFY2(plan.ok(), plan.error().c_str());
        QStringList names;
        double sum = 0;
        int kind = 0;
        for (const MotionStep& s : plan->steps) {
            QCOMPARE(int(s.kind), kind++); // the kinds in their order, each named
            QCOMPARE(s.name, std::string(stepName(s.kind)));
            names << QString::fromStdString(s.name);
            sum += s.durationS;
            QCOMPARE(s.waypoints.size(), s.pulses.size());
            for (const ServoPulses& p : s.pulses)
                for (int i = 0; i < kServoCount; ++i)
                    QVERIFY(p[i] >= map.servos[i].minPulseUs && p[i] <= map.servos[i].maxPulseUs);
        }
        QCOMPARE(names, QStringList({"approach", "descend", "close gripper", "lift",
                                     "move to the bin", "release"}));
        QVERIFY(std::abs(plan->cycleTimeS - sum) < 1e-12);
        // The grasp (end of the descent) is the fruit's centre; the release happens over the bin.
        const Eigen::Vector3d grasp =
            forwardKinematics(arm, plan->steps[1].waypoints.back().jointsRad).translation();
        QVERIFY((grasp - fruit).norm() < 1e-6);
        const Eigen::Vector3d drop =
            forwardKinematics(arm, plan->steps[5].waypoints.back().jointsRad).translation();
        QVERIFY((drop - config.binsMm[std::size_t(bin)]).norm() < 1e-6);
        QCOMPARE(plan->steps[2].waypoints.back().gripperDeg, config.gripperClosedDeg);
        QVERIFY(plan->steps[2].durationS >= config.gripperTimeS);
        qInfo("bin %d: cycle %.2f s", bin + 1, plan->cycleTimeS);
    }
}

void TestMotion::unreachableFruitIsRefusedWithTheStep() {
    const ArmModel arm = ArmModel::paper();
    const ServoMap map = ServoMap::defaults(arm);
    const PickPlaceConfig config;
    const ServoAngles start{config.waitPose, 0};
    auto plan = planPickAndPlace(arm, map, config, Eigen::Vector3d(400, 0, 30), 1, start);
    QVERIFY(!plan.ok());
    QVERIFY2(QString::fromStdString(plan.error()).startsWith(QLatin1String("grasp: no pitch")),
             plan.error().c_str());
    QVERIFY(QString::fromStdString(plan.error()).contains(QLatin1String("out of reach")));
    plan = planPickAndPlace(arm, map, config, Eigen::Vector3d(140, 30, 28), 5, start);
    QVERIFY(!plan.ok());
    QVERIFY2(plan.error().find("bin") != std::string::npos, plan.error().c_str());
}

void TestMotion::plansKeepToServoLimitsACalibratedZeroNarrowed() {
    // A wrist whose calibrated zero moved 3 deg (33 us): straight down (-90 deg) now needs 467 us,
    // below the servo's 500 us. The plan must take a pitch the servo reaches, for the grasp and
    // the bin alike, and never ask for a refused pulse.
    const ArmModel arm = ArmModel::paper();
    ServoMap map = ServoMap::defaults(arm);
    ServoChannel& wrist = map.servos[3];
    wrist.pulseAtZeroUs -= 3 * wrist.usPerDeg;
    const double wristMinDeg = (wrist.minPulseUs - wrist.pulseAtZeroUs) / wrist.usPerDeg;
    QVERIFY(std::abs(wristMinDeg - -87) < 1e-9);
    const ArmModel within = withinServoLimits(arm, map);
    QVERIFY(std::abs(radToDeg(within.limits[3].minRad) - wristMinDeg) < 1e-9);
    QCOMPARE(within.limits[3].maxRad, arm.limits[3].maxRad); // 93 deg is beyond the arm's 90
    for (int j : {0, 1, 2})
        QCOMPARE(within.limits[std::size_t(j)].minRad, arm.limits[std::size_t(j)].minRad);
    const PickPlaceConfig config;
    const ServoAngles start{config.waitPose, config.gripperOpenDeg};
    for (const Eigen::Vector3d& fruit :
         {Eigen::Vector3d(140, 30, 28), Eigen::Vector3d(180, -60, 25)})
        for (int bin = 0; bin < 3; ++bin) {
            const auto plan = planPickAndPlace(arm, map, config, fruit, bin, start);
            QVERIFY2(plan.ok(), plan.error().c_str());
            for (const MotionStep& s : plan->steps)
                for (const ServoAngles& a : s.waypoints)
                    QVERIFY(a.jointsRad[3] >= degToRad(wristMinDeg) - 1e-9);
            const Eigen::Vector3d drop =
                forwardKinematics(arm, plan->steps[5].waypoints.back().jointsRad).translation();
            QVERIFY((drop - config.binsMm[std::size_t(bin)]).norm() < 1e-6);
        }
}

namespace {

// Fruit over the working area in front of the arm, each with a bin.
std::vector<std::pair<Eigen::Vector3d, int>> someFruit() {
    std::mt19937 rng(21);
    std::uniform_real_distribution<double> reach(110, 220), bearing(-60, 60), height(20, 34);
    std::vector<std::pair<Eigen::Vector3d, int>> out;
    for (int k = 0; k < 40; ++k) {
        const double r = reach(rng), b = degToRad(bearing(rng));
        out.push_back({Eigen::Vector3d(r * std::cos(b), r * std::sin(b), height(rng)), k % 3});
    }
    return out;
}

// Every servo within its speed limit in every segment of the plan, from `start`.
bool withinSpeedLimits(const ServoMap& map, const PickPlan& plan, QString& why) {
    ServoAngles prev = plan.start;
    for (const MotionStep& s : plan.steps)
        for (std::size_t k = 0; k < s.waypoints.size(); ++k) {
            const ServoAngles& w = s.waypoints[k];
            for (int i = 0; i < kServoCount; ++i) {
                const double travel = i < kArmJoints
                                          ? std::abs(radToDeg(w.jointsRad[i] - prev.jointsRad[i]))
                                          : std::abs(w.gripperDeg - prev.gripperDeg);
                if (travel > map.servos[std::size_t(i)].maxSpeedDegPerS * s.segmentS[k] + 1e-9) {
                    why = QStringLiteral("%1, segment %2: servo %3 turns %4 deg in %5 s")
                              .arg(QString::fromStdString(s.name))
                              .arg(k)
                              .arg(i)
                              .arg(travel)
                              .arg(s.segmentS[k]);
                    return false;
                }
            }
            prev = w;
        }
    return true;
}

} // namespace

void TestMotion::blendedPlanRunsOnWhereItNeedNotStop() {
    // Two moves: the approach runs on into the descent; after the stop at the grasp, the gripper
    // closes, the arm lifts, goes to the bin and releases in one more. Without blending, one
    // move a step. Every segment within the servos' speed limits either way.
    const ArmModel arm = ArmModel::paper();
    const ServoMap map = ServoMap::defaults(arm);
    PickPlaceConfig config;
    const ServoAngles start{config.waitPose, config.gripperOpenDeg};
    for (const auto& [fruit, bin] : someFruit()) {
        config.blend = true;
        const auto blended = planPickAndPlace(arm, map, config, fruit, bin, start);
        if (!blended)
            continue; // out of reach at this pitch: the planner's refusal is tested above
        const std::vector<StepRun> moves = blended->moves();
        QCOMPARE(moves.size(), std::size_t(2));
        QCOMPARE(moves[0].first, std::size_t(0));
        QCOMPARE(moves[0].last, std::size_t(StepKind::Descend));
        QCOMPARE(moves[1].first, std::size_t(StepKind::CloseGripper));
        QCOMPARE(moves[1].last, std::size_t(StepKind::Release));
        QString why;
        QVERIFY2(withinSpeedLimits(map, blended.value(), why), qPrintable(why));
        // The move to the bin in pieces no longer than asked (a frame may be taken between two).
        for (double t : blended->steps[std::size_t(StepKind::MoveToBin)].segmentS)
            QVERIFY(t <= config.binPieceS + 1e-9);
        config.blend = false;
        const auto plain = planPickAndPlace(arm, map, config, fruit, bin, start);
        QVERIFY(plain);
        QCOMPARE(plain->moves().size(), plain->steps.size());
        QVERIFY2(withinSpeedLimits(map, plain.value(), why), qPrintable(why));
        // The same poses; blending saves the gripper's opening on the way in, no more.
        QVERIFY((plain->overBin.jointsRad - blended->overBin.jointsRad).norm() < 1e-12);
        const double saved = plain->cycleTimeS - blended->cycleTimeS;
        QVERIFY2(saved > 0 && saved <= config.releaseLeadS + 1e-9,
                 qPrintable(QString::number(saved)));
    }
}

void TestMotion::theGripperOpensOverTheBinOnTheWayIn() {
    const ArmModel arm = ArmModel::paper();
    const ServoMap map = ServoMap::defaults(arm);
    const PickPlaceConfig config;
    const ServoAngles start{config.waitPose, config.gripperOpenDeg};
    int checked = 0;
    for (const auto& [fruit, bin] : someFruit()) {
        const auto plan = planPickAndPlace(arm, map, config, fruit, bin, start);
        if (!plan)
            continue;
        const MotionStep& toBin = plan->steps[std::size_t(StepKind::MoveToBin)];
        const MotionStep& release = plan->steps[std::size_t(StepKind::Release)];
        // Closed all the way to where it starts opening: over the bin, within the distance asked.
        for (const ServoAngles& w : toBin.waypoints)
            QCOMPARE(w.gripperDeg, config.gripperClosedDeg);
        const Eigen::Vector3d opensAt =
            forwardKinematics(arm, toBin.waypoints.back().jointsRad).translation();
        const Eigen::Vector3d drop = config.binsMm[std::size_t(bin)];
        QVERIFY((opensAt.head<2>() - drop.head<2>()).norm() <= config.releaseWithinMm + 1e-6);
        // It opens on the last part of the way in (at most the lead before arriving), then at
        // the drop point until open; the opening takes at least the gripper's time.
        QVERIFY(release.waypoints.size() >= 1 && release.waypoints.size() <= 2);
        if (release.waypoints.size() == 2) {
            QVERIFY(release.segmentS[0] <= config.releaseLeadS + 1e-9);
            QVERIFY(release.waypoints[0].gripperDeg < config.gripperClosedDeg);
        }
        QVERIFY((release.waypoints.back().jointsRad - plan->overBin.jointsRad).norm() < 1e-12);
        QCOMPARE(release.waypoints.back().gripperDeg, config.gripperOpenDeg);
        QVERIFY(release.durationS >= config.gripperTimeS - 1e-12);
        ++checked;
    }
    QVERIFY(checked >= 20);
}

void TestMotion::theLowerBoundIsTheUnavoidableLegsAtTheSpeedLimits() {
    const ArmModel arm = ArmModel::paper();
    const ServoMap map = ServoMap::defaults(arm);
    PickPlaceConfig config;
    const ServoAngles start{config.waitPose, config.gripperOpenDeg};
    const double gripperS = std::abs(config.gripperClosedDeg - config.gripperOpenDeg) /
                            map.servos[kGripperServo].maxSpeedDegPerS;
    int checked = 0;
    for (const auto& [fruit, bin] : someFruit()) {
        config.blend = false;
        const auto plan = planPickAndPlace(arm, map, config, fruit, bin, start);
        if (!plan)
            continue;
        const double bound = cycleLowerBoundS(map, plan.value(), start, config);
        // By hand: the slowest joint of each leg.
        auto leg = [&](const JointVector& a, const JointVector& b) {
            double t = 0;
            for (int i = 0; i < kArmJoints; ++i)
                t = std::max(t, std::abs(radToDeg(b[i] - a[i])) /
                                    map.servos[std::size_t(i)].maxSpeedDegPerS);
            return t;
        };
        const double byHand = leg(start.jointsRad, plan->above.jointsRad) +
                              2 * leg(plan->above.jointsRad, plan->grasp.jointsRad) +
                              leg(plan->above.jointsRad, plan->overBin.jointsRad) + 2 * gripperS;
        QVERIFY2(std::abs(bound - byHand) < 1e-12, qPrintable(QString::number(bound - byHand)));
        // No plan beats it: a sampled line costs at least its chord, and the gripper at least
        // its travel. A blended one beats it by no more than the opening it overlaps.
        QVERIFY2(plan->cycleTimeS >= bound - 1e-9,
                 qPrintable(QStringLiteral("%1 < %2").arg(plan->cycleTimeS).arg(bound)));
        config.blend = true;
        const auto blended = planPickAndPlace(arm, map, config, fruit, bin, start);
        QVERIFY(blended);
        QVERIFY(blended->cycleTimeS >= bound - config.releaseLeadS - 1e-9);
        ++checked;
    }
    QVERIFY(checked >= 20);
}

QTEST_GUILESS_MAIN(TestMotion)
#include "tst_motion.moc"
