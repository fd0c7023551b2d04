// Kinematics: the paper's examples, FK-IK-FK round trips, reasons for unreachable targets, the
// choice policy, the pitch search and the workspace query.
#include "core/Angles.h"
#include "core/InverseKinematics.h"
#include "core/Kinematics.h"
#include "core/Workspace.h"

#include <QtTest>

#include <cmath>
#include <random>

using namespace sorter;

namespace {

JointVector deg(double a, double b, double c, double d) {
    return JointVector(degToRad(a), degToRad(b), degToRad(c), degToRad(d));
}

// The paper's closed form, eq. (2)-(3), written out independently of the D-H product.
Eigen::Matrix4d paperClosedForm(const JointVector& q) {
    const double c1 = std::cos(q[0]), s1 = std::sin(q[0]);
    const double phi = q[1] + q[2] + q[3];
    const double reach =
        112.36 * std::cos(phi) + 91.92 * std::cos(q[1] + q[2]) + 80 * std::cos(q[1]);
    Eigen::Matrix4d T;
    T << c1 * std::cos(phi), s1, c1 * std::sin(phi), c1 * reach, //
        s1 * std::cos(phi), -c1, s1 * std::sin(phi), s1 * reach, //
        std::sin(phi), 0, -std::cos(phi),
        112.36 * std::sin(phi) + 91.92 * std::sin(q[1] + q[2]) + 80 * std::sin(q[1]) + 95, //
        0, 0, 0, 1;
    return T;
}

double worldPitch(const Eigen::Isometry3d& T) {
    const Eigen::Vector3d p = T.translation();
    return toolPitch(T, std::atan2(p.y(), p.x()));
}

bool containsConfiguration(const IkResult& r, const JointVector& q, double tolRad,
                           double* bestErr = nullptr) {
    double best = INFINITY;
    for (int i = 0; i < r.count; ++i) {
        double worst = 0;
        for (int j = 0; j < kArmJoints; ++j)
            worst = std::max(worst, std::abs(angleDiff(r.solutions[i].q[j], q[j])));
        best = std::min(best, worst);
    }
    if (bestErr)
        *bestErr = best;
    return best <= tolRad;
}

bool allFinite(const IkResult& r) {
    if (!std::isfinite(r.pitchRad) || !std::isfinite(r.requestedPitchRad) ||
        !std::isfinite(r.wristDistanceMm))
        return false;
    for (int i = 0; i < r.count; ++i)
        if (!r.solutions[i].q.allFinite() || !std::isfinite(r.solutions[i].pitchRad))
            return false;
    return true;
}

} // namespace

class TestKinematics : public QObject {
    Q_OBJECT
  private slots:
    void paperExampleMatchesCorrectedMatrix();
    void forwardKinematicsMatchesPaperClosedForm();
    void secondPaperExampleRoundTrips();
    void roundTripOverRandomConfigurations();
    void roundTripNearElbowSingularity();
    void unreachableTargetsReportReasonNeverNaN();
    void deadZoneIsReported();
    void jointLimitNamesTheJoint();
    void nonFiniteInputIsInvalidTarget();
    void unsupportedArmIsReported();
    void policyPrefersElbowUpThenSmallestMotion();
    void targetOnBaseAxisKeepsCurrentBaseAngle();
    void pitchSearchFindsNearestReachablePitch();
    void pitchSearchCanBeDisabled();
    void workspaceQueryTellsFromAboveOrTilted();
    void thetaOffsetsAreHonoured();
    void elbowLabelMatchesGeometry();
    void pitchSearchMatchesBruteForce();
    void pitchIsTakenModuloATurn();
    void solutionOnAJointLimitIsWithinIt();
};

void TestKinematics::paperExampleMatchesCorrectedMatrix() {
    const Eigen::Isometry3d T = forwardKinematics(ArmModel::paper(), deg(-33, 42, -47, 29));
    // MISSION.md's corrected values (the paper prints a_y = -0.0015 and p_x, p_y for q1 ~ -33.23).
    Eigen::Matrix3d R;
    R << 0.7662, -0.5446, 0.3411, -0.4976, -0.8387, -0.2215, 0.4067, 0, -0.9135;
    const Eigen::Vector3d p(212.7437, -138.1574, 186.2200);
    // The reference is printed to 4 decimals: it is within 5e-5 of the exact value; 1e-4 is the
    // acceptance tolerance.
    QVERIFY2((T.linear() - R).cwiseAbs().maxCoeff() < 1e-4, "rotation differs from MISSION.md");
    QVERIFY((T.translation() - p).cwiseAbs().maxCoeff() < 1e-4);
    QCOMPARE(std::round(T.translation().z() * 100) / 100, 186.22); // the paper's p_z
}

void TestKinematics::forwardKinematicsMatchesPaperClosedForm() {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-std::numbers::pi, std::numbers::pi);
    for (int i = 0; i < 2000; ++i) {
        const JointVector q(u(rng), u(rng), u(rng), u(rng));
        const Eigen::Matrix4d diff =
            forwardKinematics(ArmModel::paper(), q).matrix() - paperClosedForm(q);
        // Same arithmetic in another order: rounding only (positions ~ 300 mm, eps ~ 2e-16).
        QVERIFY2(diff.cwiseAbs().maxCoeff() < 1e-11,
                 qPrintable(QString::number(diff.cwiseAbs().maxCoeff())));
    }
}

void TestKinematics::secondPaperExampleRoundTrips() {
    const ArmModel arm = ArmModel::paper();
    for (const JointVector& q : {deg(13, 42, 26, 47), deg(-33, 42, -47, 29)}) {
        const Eigen::Isometry3d T = forwardKinematics(arm, q);
        IkRequest req;
        req.positionMm = T.translation();
        req.pitchRad = worldPitch(T);
        req.searchPitch = false;
        const IkResult r = solveIk(arm, req, JointVector::Zero());
        QVERIFY2(r.ok(), describe(arm, r).c_str());
        QVERIFY(containsConfiguration(r, q, degToRad(1e-9)));
        const Eigen::Isometry3d back = forwardKinematics(arm, r.solutions[r.chosen].q);
        QVERIFY((back.translation() - T.translation()).norm() < 1e-9);
        QVERIFY((back.linear() - T.linear()).cwiseAbs().maxCoeff() < 1e-12);
    }
}

void TestKinematics::roundTripOverRandomConfigurations() {
    const ArmModel arm = ArmModel::paper();
    std::mt19937_64 rng(20201);
    std::uniform_real_distribution<double> u(degToRad(-90), degToRad(90));
    double maxPos = 0, maxPitch = 0, maxJoint = 0;
    const int n = 100000;
    for (int i = 0; i < n; ++i) {
        const JointVector q(u(rng), u(rng), u(rng), u(rng));
        const Eigen::Isometry3d T = forwardKinematics(arm, q);
        IkRequest req;
        req.positionMm = T.translation();
        req.pitchRad = worldPitch(T);
        req.searchPitch = false;
        const IkResult r = solveIk(arm, req, JointVector::Zero());
        QVERIFY2(r.ok(), describe(arm, r).c_str()); // q itself is a solution within the limits
        double jointErr = 0;
        containsConfiguration(r, q, 0, &jointErr);
        maxJoint = std::max(maxJoint, jointErr);
        for (int k = 0; k < r.count; ++k) {
            const Eigen::Isometry3d back = forwardKinematics(arm, r.solutions[k].q);
            maxPos = std::max(maxPos, (back.translation() - T.translation()).norm());
            maxPitch = std::max(maxPitch, std::abs(angleDiff(worldPitch(back), req.pitchRad)));
        }
    }
    qInfo("max over %d: position %.3g mm, pitch %.3g deg, joint %.3g deg", n, maxPos,
          radToDeg(maxPitch), radToDeg(maxJoint));
    QVERIFY(maxPos < 1e-9);
    QVERIFY(radToDeg(maxPitch) < 1e-9);
    // Every configuration is found: the joint angles are only as well determined as the pose
    // allows; 1e-6 deg holds away from exact singularities (the factored sin q3 keeps it there, see
    // below).
    QVERIFY2(radToDeg(maxJoint) < 1e-6, qPrintable(QString::number(radToDeg(maxJoint))));
}

void TestKinematics::roundTripNearElbowSingularity() {
    // A nearly stretched elbow: q3 down to 1e-6 rad. The position hardly depends on q3 there; the
    // factored form of sin q3 still recovers it.
    const ArmModel arm = ArmModel::paper();
    for (double q3 : {1e-3, 1e-5, 1e-6, -1e-6}) {
        const JointVector q(0.3, 0.4, q3, -0.9);
        const Eigen::Isometry3d T = forwardKinematics(arm, q);
        IkRequest req{T.translation(), worldPitch(T), false, ElbowPreference::Any};
        const IkResult r = solveIk(arm, req, q);
        QVERIFY(r.ok());
        double err = 0;
        containsConfiguration(r, q, 0, &err);
        // The wrist distance carries ~4e-14 mm of rounding (eps x 172 mm) against a gap to full
        // stretch of a2 a3 q3^2 / (2 (a2 + a3)) = 2e-11 mm at q3 = 1e-6: q3 is off by ~2e-9 rad.
        QVERIFY2(err < 1e-8, qPrintable(QString::number(err)));
    }
}

void TestKinematics::unreachableTargetsReportReasonNeverNaN() {
    const ArmModel arm = ArmModel::paper();
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> dir(-1, 1),
        dist(arm.wristReachMaxMm() + arm.dh[3].aMm + 1, 2000);
    std::uniform_real_distribution<double> pitch(-std::numbers::pi, std::numbers::pi);
    for (int i = 0; i < 20000; ++i) {
        Eigen::Vector3d d(dir(rng), dir(rng), dir(rng));
        if (d.norm() < 1e-3)
            continue;
        // Farther from the shoulder than the arm plus the tool can stretch: out of reach at any
        // pitch.
        const Eigen::Vector3d shoulder(0, 0, arm.dh[0].dMm);
        IkRequest req{shoulder + d.normalized() * dist(rng), pitch(rng), true, ElbowPreference::Up};
        const IkResult r = solveIk(arm, req, JointVector::Zero());
        QCOMPARE(r.status, IkStatus::OutOfReach);
        QCOMPARE(r.chosen, -1);
        QVERIFY(allFinite(r));
        QVERIFY(QString::fromStdString(describe(arm, r)).startsWith(QLatin1String("out of reach")));
    }
    // Configurations outside the joint limits: either another solution is within them, or the
    // reason is a joint limit naming a joint; never NaN.
    std::uniform_real_distribution<double> wide(-std::numbers::pi, std::numbers::pi);
    int limitCount = 0;
    for (int i = 0; i < 20000; ++i) {
        JointVector q(wide(rng), wide(rng), wide(rng), wide(rng));
        const Eigen::Isometry3d T = forwardKinematics(arm, q);
        IkRequest req{T.translation(), worldPitch(T), false, ElbowPreference::Up};
        const IkResult r = solveIk(arm, req, JointVector::Zero());
        QVERIFY(allFinite(r));
        QVERIFY(r.count >= 1);
        QVERIFY(containsConfiguration(r, q, 1e-6));
        if (r.ok()) {
            QVERIFY(r.solutions[r.chosen].withinLimits);
        } else {
            QCOMPARE(r.status, IkStatus::JointLimit);
            QVERIFY(r.limitJoint >= 0 && r.limitJoint < kArmJoints);
            for (int k = 0; k < r.count; ++k)
                QVERIFY(!r.solutions[k].withinLimits);
            ++limitCount;
        }
    }
    QVERIFY(limitCount > 1000); // the sample really exercised the joint-limit path
}

void TestKinematics::deadZoneIsReported() {
    const ArmModel arm = ArmModel::paper();
    // Wrist point 5 mm from the shoulder (dead zone radius |a2 - a3| = 11.92 mm), tool straight
    // down.
    const double pitch = degToRad(-90);
    const Eigen::Vector3d target(60.0, 0.0, arm.dh[0].dMm + 3.0 - arm.dh[3].aMm);
    // wrist = (60 - a4 cos(-90), z - d1 - a4 sin(-90)) = (60, 3): 60 mm away, so move it in:
    const Eigen::Vector3d inside(4.0, 0.0, arm.dh[0].dMm + 3.0 - arm.dh[3].aMm);
    IkRequest req{inside, pitch, false, ElbowPreference::Up};
    const IkResult r = solveIk(arm, req, JointVector::Zero());
    QCOMPARE(r.status, IkStatus::InsideDeadZone);
    QVERIFY(std::abs(r.wristDistanceMm - 5.0) < 1e-9);
    QVERIFY(QString::fromStdString(describe(arm, r)).contains(QLatin1String("dead zone")));
    IkRequest fine{target, pitch, false, ElbowPreference::Up};
    QVERIFY(solveIk(arm, fine, JointVector::Zero()).status != IkStatus::InsideDeadZone);
}

void TestKinematics::jointLimitNamesTheJoint() {
    ArmModel arm = ArmModel::paper();
    arm.limits[0] = {degToRad(-10), degToRad(10)};
    // At 45 deg azimuth joint 1 needs 45 deg (or -135 over the back): both outside [-10, 10].
    IkRequest req{Eigen::Vector3d(100, 100, 40), degToRad(-90), false, ElbowPreference::Up};
    const IkResult r = solveIk(arm, req, JointVector::Zero());
    QCOMPARE(r.status, IkStatus::JointLimit);
    QCOMPARE(r.limitJoint, 0);
    QVERIFY(r.count > 0);
    const QString msg = QString::fromStdString(describe(arm, r));
    QVERIFY2(msg.contains(QLatin1String("joint 1")), qPrintable(msg));
}

void TestKinematics::nonFiniteInputIsInvalidTarget() {
    const ArmModel arm = ArmModel::paper();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    for (const IkRequest& req :
         {IkRequest{Eigen::Vector3d(nan, 0, 0), -1.0, true, ElbowPreference::Up},
          IkRequest{Eigen::Vector3d(100, inf, 0), -1.0, true, ElbowPreference::Up},
          IkRequest{Eigen::Vector3d(100, 0, 0), nan, true, ElbowPreference::Up}}) {
        const IkResult r = solveIk(arm, req, JointVector::Zero());
        QCOMPARE(r.status, IkStatus::InvalidTarget);
        QCOMPARE(r.count, 0);
    }
}

void TestKinematics::unsupportedArmIsReported() {
    ArmModel arm = ArmModel::paper();
    arm.dh[1].alphaRad = degToRad(90); // no longer a planar chain
    QVERIFY(!arm.validate().empty());
    const IkResult r = solveIk(arm, IkRequest{}, JointVector::Zero());
    QCOMPARE(r.status, IkStatus::UnsupportedArm);
}

void TestKinematics::policyPrefersElbowUpThenSmallestMotion() {
    ArmModel arm = ArmModel::paper();
    for (auto& l : arm.limits)
        l = {degToRad(-180), degToRad(180)}; // every branch within limits
    IkRequest req{Eigen::Vector3d(150, 30, 60), degToRad(-60), false, ElbowPreference::Up};
    IkResult r = solveIk(arm, req, JointVector::Zero());
    QVERIFY(r.ok());
    QCOMPARE(r.count, 4);
    QCOMPARE(r.solutions[r.chosen].elbow, Elbow::Up);
    QVERIFY(!r.solutions[r.chosen].baseFlipped); // the front elbow-up branch moves least from zero

    req.elbow = ElbowPreference::Down;
    r = solveIk(arm, req, JointVector::Zero());
    QCOMPARE(r.solutions[r.chosen].elbow, Elbow::Down);

    // With no elbow preference, the solution nearest the current pose wins, whichever it is.
    req.elbow = ElbowPreference::Any;
    for (int k = 0; k < r.count; ++k) {
        const JointVector current = r.solutions[k].q + JointVector::Constant(1e-3);
        const IkResult again = solveIk(arm, req, current);
        QVERIFY((again.solutions[again.chosen].q - r.solutions[k].q).norm() < 1e-9);
    }
}

void TestKinematics::targetOnBaseAxisKeepsCurrentBaseAngle() {
    const ArmModel arm = ArmModel::paper();
    // Straight up above the base with the tool pointing up along the axis is degenerate in q1.
    IkRequest req{Eigen::Vector3d(0, 0, 95 + 160 + 112.36), degToRad(90), false,
                  ElbowPreference::Any};
    const JointVector current = deg(25, 0, 0, 0);
    const IkResult r = solveIk(arm, req, current);
    QVERIFY2(r.ok(), describe(arm, r).c_str());
    QVERIFY(std::abs(r.solutions[r.chosen].q[0] - current[0]) < 1e-12);
    const Eigen::Isometry3d back = forwardKinematics(arm, r.solutions[r.chosen].q);
    QVERIFY((back.translation() - req.positionMm).norm() < 1e-9);
}

void TestKinematics::pitchSearchFindsNearestReachablePitch() {
    const ArmModel arm = ArmModel::paper();
    // 190 mm out at grasp height 30 mm: from above the wrist would be ~196 mm out, beyond 171.92.
    IkRequest req{Eigen::Vector3d(190, 0, 30), degToRad(-90), true, ElbowPreference::Up};
    const IkResult r = solveIk(arm, req, JointVector::Zero());
    QVERIFY2(r.ok(), describe(arm, r).c_str());
    QVERIFY(r.pitchAdjusted);
    QVERIFY(r.pitchRad >= arm.pitchSearchMinRad && r.pitchRad <= arm.pitchSearchMaxRad);
    const Eigen::Isometry3d back = forwardKinematics(arm, r.solutions[r.chosen].q);
    QVERIFY((back.translation() - req.positionMm).norm() < 1e-9);
    QVERIFY(std::abs(angleDiff(worldPitch(back), r.pitchRad)) < 1e-12);
    // Nearest: a pitch 0.01 deg closer to the request fails (the search refines to 1e-4 rad).
    IkRequest closer{req.positionMm, r.pitchRad - degToRad(0.01), false, ElbowPreference::Up};
    QVERIFY(!solveIk(arm, closer, JointVector::Zero()).ok());
}

void TestKinematics::pitchSearchCanBeDisabled() {
    const ArmModel arm = ArmModel::paper();
    IkRequest req{Eigen::Vector3d(190, 0, 30), degToRad(-90), false, ElbowPreference::Up};
    const IkResult r = solveIk(arm, req, JointVector::Zero());
    QCOMPARE(r.status, IkStatus::OutOfReach);
    QVERIFY(!r.pitchSearched);
    QVERIFY(r.wristDistanceMm > arm.wristReachMaxMm());
}

void TestKinematics::workspaceQueryTellsFromAboveOrTilted() {
    const ArmModel arm = ArmModel::paper();
    const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
    const PickReach near = queryPick(arm, I, Eigen::Vector3d(150, -40, 0), 30, JointVector::Zero());
    QVERIFY(near.pickable && near.fromAbove);
    const PickReach tilted = queryPick(arm, I, Eigen::Vector3d(190, 0, 0), 30, JointVector::Zero());
    QVERIFY(tilted.pickable && !tilted.fromAbove);
    const PickReach far = queryPick(arm, I, Eigen::Vector3d(320, 0, 0), 30, JointVector::Zero());
    QVERIFY(!far.pickable);
    QCOMPARE(far.ik.status, IkStatus::OutOfReach);
    // Behind the base, joint 1 cannot turn there within +-90 deg.
    const PickReach behind =
        queryPick(arm, I, Eigen::Vector3d(-150, 0, 0), 30, JointVector::Zero());
    QVERIFY(!behind.pickable);
    // A table placed 200 mm in front of the base moves the same table point out of reach.
    Eigen::Isometry3d shifted = I;
    shifted.translation() = Eigen::Vector3d(200, 0, 0);
    QVERIFY(
        !queryPick(arm, shifted, Eigen::Vector3d(150, -40, 0), 30, JointVector::Zero()).pickable);
}

void TestKinematics::thetaOffsetsAreHonoured() {
    ArmModel arm = ArmModel::paper();
    arm.dh[1].thetaOffsetRad = degToRad(90); // shoulder zero pointing up
    for (auto& l : arm.limits)
        l = {degToRad(-170), degToRad(170)};
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(degToRad(-80), degToRad(80));
    for (int i = 0; i < 5000; ++i) {
        const JointVector q(u(rng), u(rng), u(rng), u(rng));
        const Eigen::Isometry3d T = forwardKinematics(arm, q);
        IkRequest req{T.translation(), worldPitch(T), false, ElbowPreference::Any};
        const IkResult r = solveIk(arm, req, q);
        QVERIFY(r.ok());
        QVERIFY(containsConfiguration(r, q, 1e-9));
    }
}

void TestKinematics::elbowLabelMatchesGeometry() {
    const ArmModel arm = ArmModel::paper();
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> u(degToRad(-90), degToRad(90));
    int checked = 0;
    for (int i = 0; i < 5000; ++i) {
        const JointVector q(u(rng), u(rng), u(rng), u(rng));
        const Eigen::Isometry3d T = forwardKinematics(arm, q);
        IkRequest req{T.translation(), worldPitch(T), false, ElbowPreference::Any};
        const IkResult r = solveIk(arm, req, q);
        for (int k = 0; k < r.count; ++k) {
            const JointVector& s = r.solutions[k].q;
            // Shoulder, elbow and wrist are the origins of frames 1, 2 and 3.
            Eigen::Isometry3d A = dhTransform(arm.dh[0], s[0]);
            const Eigen::Vector3d S = A.translation();
            A = A * dhTransform(arm.dh[1], s[1]);
            const Eigen::Vector3d E = A.translation();
            A = A * dhTransform(arm.dh[2], s[2]);
            const Eigen::Vector3d W = A.translation();
            // The arm's plane: x1 (where joint 1 faces) and up.
            const Eigen::Vector3d facing(std::cos(s[0]), std::sin(s[0]), 0);
            const Eigen::Vector2d sw((W - S).dot(facing), (W - S).z()),
                se((E - S).dot(facing), (E - S).z());
            if (sw.x() < 5.0 || std::abs(s[2]) < 1e-6)
                continue; // the label speaks of a wrist in front of the shoulder
            const bool above = sw.x() * se.y() - sw.y() * se.x() > 0;
            QCOMPARE(r.solutions[k].elbow == Elbow::Up, above);
            ++checked;
        }
    }
    QVERIFY(checked > 5000);
}

void TestKinematics::pitchSearchMatchesBruteForce() {
    // The search against a dense scan of the range: it finds a pitch as near as the nearest the
    // scan finds (within the scan's 0.05 deg spacing), and finds one whenever the scan does.
    ArmModel arm = ArmModel::paper();
    arm.pitchSearchMinRad = degToRad(-90);
    arm.pitchSearchMaxRad = degToRad(-20);
    arm.pitchSearchStepRad = degToRad(0.25);
    std::mt19937_64 rng(23);
    std::uniform_real_distribution<double> r(0, 260), a(degToRad(-100), degToRad(100)), z(-40, 260);
    std::uniform_real_distribution<double> pitch(-180, 180);
    int searched = 0, outside = 0;
    for (int i = 0; i < 300; ++i) {
        const double rr = r(rng), aa = a(rng);
        IkRequest req{Eigen::Vector3d(rr * std::cos(aa), rr * std::sin(aa), z(rng)),
                      degToRad(pitch(rng)), true, ElbowPreference::Up};
        const IkResult res = solveIk(arm, req, JointVector::Zero());
        QVERIFY(allFinite(res));
        if (!res.pitchSearched)
            continue;
        ++searched;
        const double p0 = radToDeg(req.pitchRad);
        if (p0 < -90 || p0 > -20)
            ++outside;
        double bestScan = INFINITY;
        for (double p = -90; p <= -20 + 1e-9; p += 0.05) {
            IkRequest exact{req.positionMm, degToRad(p), false, ElbowPreference::Up};
            if (solveIk(arm, exact, JointVector::Zero()).ok())
                bestScan = std::min(bestScan, std::abs(angleDiff(degToRad(p), req.pitchRad)));
        }
        if (res.ok()) {
            QVERIFY(res.pitchRad >= arm.pitchSearchMinRad && res.pitchRad <= arm.pitchSearchMaxRad);
            const double found = std::abs(angleDiff(res.pitchRad, req.pitchRad));
            QVERIFY2(found <= bestScan + degToRad(0.051),
                     qPrintable(QStringLiteral("p0 %1: search %2 deg away, scan %3")
                                    .arg(p0)
                                    .arg(radToDeg(found))
                                    .arg(radToDeg(bestScan))));
        } else {
            QVERIFY2(
                std::isinf(bestScan),
                qPrintable(
                    QStringLiteral("p0 %1: the scan found a pitch the search missed").arg(p0)));
        }
    }
    QVERIFY(searched > 100);
    QVERIFY(outside > 50); // requests outside the range were exercised
}

void TestKinematics::pitchIsTakenModuloATurn() {
    const ArmModel arm = ArmModel::paper();
    IkRequest down{Eigen::Vector3d(190, 0, 30), degToRad(-90), true, ElbowPreference::Up};
    IkRequest turned = down;
    turned.pitchRad = degToRad(270);
    const IkResult a = solveIk(arm, down, JointVector::Zero()),
                   b = solveIk(arm, turned, JointVector::Zero());
    QVERIFY(a.ok() && b.ok());
    QVERIFY(std::abs(angleDiff(a.pitchRad, b.pitchRad)) < 1e-12);
}

void TestKinematics::solutionOnAJointLimitIsWithinIt() {
    const ArmModel arm = ArmModel::paper();
    const JointVector q = deg(90, 90, -45, -90);
    const Eigen::Isometry3d T = forwardKinematics(arm, q);
    IkRequest req{T.translation(), worldPitch(T), false, ElbowPreference::Up};
    const IkResult r = solveIk(arm, req, q);
    QVERIFY2(r.ok(), describe(arm, r).c_str());
    QVERIFY(containsConfiguration(r, q, 1e-9));
    for (int k = 0; k < r.count; ++k)
        if (r.solutions[k].withinLimits)
            for (int j = 0; j < kArmJoints; ++j)
                QVERIFY(arm.limits[j].contains(r.solutions[k].q[j]));
}

QTEST_GUILESS_MAIN(TestKinematics)
#include "tst_kinematics.moc"
