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
                                     "move to the bin", "release", "return to wait"}));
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

QTEST_GUILESS_MAIN(TestMotion)
#include "tst_motion.moc"
