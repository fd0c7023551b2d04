// The arm in the camera's picture: the modelled outline covers what the synthetic camera draws of
// it, the arm hides the fruit below it, and the default waiting pose leaves the table in view.
#include "core/Angles.h"
#include "core/CameraModel.h"
#include "core/motion/PickPlace.h"
#include "core/vision/ArmOutline.h"
#include "core/vision/SceneRenderer.h"

#include <QTest>

#include <opencv2/imgproc.hpp>

using namespace sorter;

namespace {

const CameraModel kCamera = CameraModel::paper().scaledTo(1000, 750);

// The base where the default cell stands it: at the near edge of the view, facing into it.
Eigen::Isometry3d tableBase() {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() << 0, -1, 0, 1, 0, 0, 0, 0, 1;
    T.translation() = Eigen::Vector3d(0, -250, 0);
    return T;
}

ServoAngles pose(double q0, double q1, double q2, double q3, double gripper = 0) {
    return ServoAngles{JointVector(degToRad(q0), degToRad(q1), degToRad(q2), degToRad(q3)),
                       gripper};
}

Scene quietScene() {
    Scene s;
    s.noiseSigma = 0; // pixels differ only where something is drawn
    s.blurSigmaPx = 0;
    return s;
}

} // namespace

class TestArmOutline : public QObject {
    Q_OBJECT
  private slots:
    void strokesCoverDiscsTheyReach();
    void sweptPosesStepNoJointFurtherThanAsked();
    void theOutlineCoversEverythingTheCameraDrawsOfTheArm();
    void theArmHidesTheFruitBelowIt();
    void theDefaultWaitingPoseLeavesTheTableInView();
};

void TestArmOutline::strokesCoverDiscsTheyReach() {
    // A capsule seen straight down from the camera: its stroke's radius is its own at that depth.
    ArmOutline outline(kCamera, 0);
    QVERIFY(outline.empty());
    const double z = 100; // mm above the table
    outline.add({Capsule{Eigen::Vector3d(-50, 0, z), Eigen::Vector3d(50, 0, z), 10}});
    QCOMPARE(outline.strokes().size(), std::size_t(1));
    const ArmOutline::Stroke& s = outline.strokes().front();
    // Off the optical axis the sphere's image is an ellipse, longer across the axis: at least
    // its size on the axis, and within the lens's slight distortion of the 1 / cos stretch.
    const double pxPerMm = std::sqrt(kCamera.fx * kCamera.fy) / (kCamera.heightAboveTableMm() - z);
    QVERIFY2(s.radiusA >= 10 * pxPerMm && s.radiusA < 10 * pxPerMm * 1.02,
             qPrintable(QStringLiteral("%1 px for %2").arg(s.radiusA).arg(10 * pxPerMm)));
    const Eigen::Vector2d mid = (s.a + s.b) / 2;
    // A disc whose edge comes within the stroke is covered; one just beyond is not.
    const Eigen::Vector2d up(0, 1);
    QVERIFY(outline.covers(mid + up * (s.radiusA + 4.9), 5));
    QVERIFY(!outline.covers(mid + up * (s.radiusA + 5.1), 5));
    // Past the ends, the rounded caps.
    const Eigen::Vector2d along = (s.b - s.a).normalized();
    QVERIFY(outline.covers(s.b + along * (s.radiusB + 0.9), 1));
    QVERIFY(!outline.covers(s.b + along * (s.radiusB + 1.1), 1));
    QVERIFY(outline.inView());
    // A margin widens it by the margin's size at that depth.
    ArmOutline wider(kCamera, 5);
    wider.add({Capsule{Eigen::Vector3d(-50, 0, z), Eigen::Vector3d(50, 0, z), 10}});
    QVERIFY(std::abs(wider.strokes().front().radiusA / s.radiusA - 1.5) < 0.01);
    // Behind the camera nothing is hidden on the table.
    ArmOutline behind(kCamera, 0);
    behind.add({Capsule{Eigen::Vector3d(0, 0, 2000), Eigen::Vector3d(10, 0, 2000), 10}});
    QVERIFY(behind.empty());
}

void TestArmOutline::sweptPosesStepNoJointFurtherThanAsked() {
    const ServoAngles a = pose(-60, 40, -80, -90, 70), b = pose(45, 60, -30, -60, 0);
    const std::vector<ServoAngles> p = sweptPoses(a, b, 3);
    QCOMPARE(p.size(), std::size_t(36)); // the base turns 105 deg: 35 steps of 3
    QVERIFY((p.front().jointsRad - a.jointsRad).norm() < 1e-12);
    QVERIFY((p.back().jointsRad - b.jointsRad).norm() < 1e-12);
    for (std::size_t k = 1; k < p.size(); ++k) {
        for (int j = 0; j < kArmJoints; ++j)
            QVERIFY(std::abs(radToDeg(p[k].jointsRad[j] - p[k - 1].jointsRad[j])) <= 3 + 1e-9);
        QVERIFY(std::abs(p[k].gripperDeg - p[k - 1].gripperDeg) <= 3 + 1e-9);
    }
}

void TestArmOutline::theOutlineCoversEverythingTheCameraDrawsOfTheArm() {
    // The camera draws the arm's capsules; the outline of the same capsules (no margin) must
    // contain every pixel that changed, within the half pixel a pixel centre may lie off.
    const ArmModel arm = ArmModel::paper();
    const ArmBody body;
    SceneRenderer renderer(kCamera);
    Scene empty = quietScene();
    cv::Mat without, with;
    renderer.render(empty, without);
    int checked = 0;
    for (const ServoAngles& at : {pose(0, 60, -70, -80, 0), pose(40, 45, -60, -75, 70),
                                  pose(-70, 70, -90, -60, 35), pose(20, 20, -20, -70, 0)}) {
        const double opening = body.openingAt(at.gripperDeg, 0, 70);
        const std::vector<Capsule> parts =
            armCapsules(arm, body, at, opening, tableBase(), at.gripperDeg > 60 ? 55 : 0);
        Scene scene = quietScene();
        for (const Capsule& c : parts)
            scene.arm.push_back(SceneCapsule{c.a, c.b, c.radiusMm, Rgb{96, 98, 104}});
        renderer.render(scene, with);
        cv::Mat diff, changed;
        cv::absdiff(with, without, diff);
        cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
        cv::threshold(diff, changed, 0, 255, cv::THRESH_BINARY);
        const int drawn = cv::countNonZero(changed);
        QVERIFY2(drawn > 500, qPrintable(QString::number(drawn))); // the arm is in view
        ArmOutline outline(kCamera, 0);
        outline.add(parts);
        int outside = 0;
        for (int v = 0; v < changed.rows; ++v)
            for (int u = 0; u < changed.cols; ++u)
                if (changed.at<uchar>(v, u) && !outline.covers(Eigen::Vector2d(u, v), 0.75))
                    ++outside;
        QVERIFY2(outside == 0, qPrintable(QStringLiteral("%1 of %2 drawn pixels outside the "
                                                         "outline")
                                              .arg(outside)
                                              .arg(drawn)));
        // And the outline is the arm's, not a blanket: it covers a pixel far from it nowhere.
        QVERIFY(!outline.covers(Eigen::Vector2d(5, 5), 1));
        checked += drawn;
    }
    qInfo("%d drawn pixels of the arm, all within the outline", checked);
}

void TestArmOutline::theArmHidesTheFruitBelowIt() {
    // A fruit under the forearm loses the pixels the arm covers; a fruit away from it keeps all.
    const ArmModel arm = ArmModel::paper();
    const ArmBody body;
    const ServoAngles at = pose(0, 60, -70, -80);
    const std::vector<Capsule> parts = armCapsules(arm, body, at, 90, tableBase());
    const Eigen::Vector3d under = parts[2].a + 0.5 * (parts[2].b - parts[2].a); // the forearm
    Scene scene = quietScene();
    SceneFruit f1;
    f1.id = 1;
    f1.xyMm = under.head<2>();
    f1.radiusMm = 27;
    SceneFruit f2 = f1;
    f2.id = 2;
    f2.xyMm = Eigen::Vector2d(150, 100);
    scene.fruits = {f1, f2};
    SceneRenderer renderer(kCamera);
    cv::Mat bgr;
    std::vector<FruitTruth> clear, hidden;
    renderer.render(scene, bgr, nullptr, &clear);
    for (const Capsule& c : parts)
        scene.arm.push_back(SceneCapsule{c.a, c.b, c.radiusMm, Rgb{96, 98, 104}});
    renderer.render(scene, bgr, nullptr, &hidden);
    QVERIFY2(hidden[0].pixels < clear[0].pixels * 0.8,
             qPrintable(QStringLiteral("%1 of %2").arg(hidden[0].pixels).arg(clear[0].pixels)));
    QCOMPARE(hidden[1].pixels, clear[1].pixels);
    ArmOutline outline(kCamera, 0);
    outline.add(parts);
    QVERIFY(outline.covers(clear[0].centroidPx, 0));
    QVERIFY(!outline.covers(clear[1].centroidPx, std::sqrt(clear[1].pixels / 3.14159)));
}

void TestArmOutline::theDefaultWaitingPoseLeavesTheTableInView() {
    // The waiting pose is where the loop takes a clear frame when the arm hides fruit elsewhere:
    // with the loop's margin (25 mm), its outline may cover the table no further into the view
    // than around the base's column (30 mm and the margin), which looks the same at every turn
    // of the base. The pose of the cell files before (0, 80.2, -68.8, -68.8 deg: the hand hung
    // down in front of the base) hid the table 200 mm into the view.
    const ArmModel arm = ArmModel::paper();
    const ArmBody body;
    const PickPlaceConfig pick;
    auto reachInto = [&](const JointVector& q) {
        const std::vector<Capsule> parts = armCapsules(
            arm, body, ServoAngles{q, pick.gripperOpenDeg}, body.jawOpenMm, tableBase());
        ArmOutline outline(kCamera, 25);
        outline.add(parts);
        double farthest = -1e9; // mm in front of the base, along the base's x (table +y)
        for (double y = -350; y <= 250; y += 2)
            for (double x = -250; x <= 250; x += 2)
                if (const auto p = kCamera.tableToPixel(Eigen::Vector3d(x, y, 0)))
                    if (outline.covers(*p, 0))
                        farthest = std::max(farthest, y + 250);
        return farthest;
    };
    const double now = reachInto(pick.waitPose);
    QVERIFY2(now <= body.columnRadiusMm + 25 + 4, qPrintable(QString::number(now)));
    const double before = reachInto(JointVector(0, 1.4, -1.2, -1.2));
    QVERIFY2(before > 150, qPrintable(QString::number(before))); // the check can fail
}

QTEST_GUILESS_MAIN(TestArmOutline)
#include "tst_armoutline.moc"
