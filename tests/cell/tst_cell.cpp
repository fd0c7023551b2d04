// The simulated cell: the claw's contact model, and the sorting loop in its worker thread driving
// the simulated servos (in their own thread) over the synthetic camera, as the application runs
// it.
#include "cell/Cell.h"
#include "cell/CellEnvironment.h"
#include "cell/CellWorld.h"
#include "cell/Documents.h"
#include "cell/JogSolver.h"
#include "cell/SortingLoop.h"
#include "core/Angles.h"
#include "core/InverseKinematics.h"
#include "core/Kinematics.h"
#include "io/CameraService.h"
#include "io/FrameSource.h"
#include "servo/ssc32/SimulatedServoController.h"

#include "tests/support/PgServer.h"
#include "tests/support/SqlitePeek.h"
#include "tests/support/TestTime.h"

#include <opencv2/imgcodecs.hpp>

#include <QScopeGuard>
#include <QSignalSpy>
#include <QSqlDatabase>
#include <QSqlError>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QThread>
#include <QtTest>

#include <limits>
#include <memory>
#include <set>

using namespace sorter;

using sorter::testing::scaledMs;
using sorter::testing::sqliteScalar;

namespace {

// Joint angles that put the claw's centre at `tableMm` (table frame) pitched as a pick plans it.
JointVector clawAt(const CellLayout& layout, const Eigen::Vector3d& tableMm) {
    const ArmModel arm = ArmModel::paper();
    ServoAngles wait;
    wait.jointsRad = PickPlaceConfig().waitPose;
    const auto plan = planPickAndPlace(arm, ServoMap::defaults(arm), PickPlaceConfig(),
                                       layout.T_base_table() * tableMm, 1, wait);
    if (!plan)
        qFatal("no plan to (%f, %f, %f): %s", tableMm.x(), tableMm.y(), tableMm.z(),
               plan.error().c_str());
    return plan->steps[1].waypoints.back().jointsRad; // the end of the descent
}

SceneFruit fruitAt(int id, double x, double y, double diameter) {
    SceneFruit f;
    f.id = id;
    f.xyMm = {x, y};
    f.radiusMm = diameter / 2;
    return f;
}

// The cell as the application builds it: sorter::Cell over the synthetic camera and the simulated
// servos (40 times real time), connected and enabled.
struct Rig {
    std::unique_ptr<sorter::Cell> cell;
    std::unique_ptr<QSignalSpy> cycles, states;

    Rig(int fruits, std::uint64_t seed, double servoErrorDeg = 3.0, double timeScale = 40,
        const QString& recordsPath = {}, const QString& lineServer = {}, int runOf = 0) {
        CellSetup setup;
        setup.config.totalFruit = runOf; // fed in batches of 6 until this many came (0: none)
        setup.config.detector.grading.mode = GradingMode::Physical;
        setup.config.liveFps = 0;
        setup.config.batchSpec.seed = seed;
        setup.camera = CameraModel::paper().scaledTo(1000, 750);
        setup.seed = setup.worldSeed = seed;
        setup.servoErrorDeg = servoErrorDeg;
        setup.timeScale = timeScale;
        setup.autoEnable = true;
        setup.recordsPath = recordsPath;
        setup.cellName = QStringLiteral("test cell");
        if (!lineServer.isEmpty())
            setup.lineServer = LineServerSpec::parse(lineServer).value();
        cell = std::make_unique<sorter::Cell>(setup);
        cycles = std::make_unique<QSignalSpy>(cell.get(), &sorter::Cell::cycleFinished);
        states = std::make_unique<QSignalSpy>(cell.get(), &sorter::Cell::loopStateChanged);
        cell->addFruit(fruits);
        cell->connectController();
    }
    bool waitServo(ServoState s, int ms = 3000) {
        QElapsedTimer t;
        t.start();
        while (cell->servoState() != s && t.elapsed() < scaledMs(ms))
            QTest::qWait(5);
        return cell->servoState() == s;
    }
    bool waitLoop(LoopState s, int ms) {
        QElapsedTimer t;
        t.start();
        while (cell->loopState() != s && t.elapsed() < scaledMs(ms))
            QTest::qWait(5);
        return cell->loopState() == s;
    }
    std::vector<SceneFruit> onTable() const { return cell->simulationSnapshot()->onTable; }
};

} // namespace

class TestCell : public QObject {
    Q_OBJECT
  private slots:
    void clawTakesAFruitUnderIt();
    void jawLandingOnTheFruitPushesItAside();
    void clawRefusesWhatItCannotHold();
    void releasedFruitLandsInTheBinBelow();
    void aFruitLetGoOnTheMoveFliesOnAndMayMissTheBin();
    void framesThatChooseShowTheChosenFruitClearOfTheArm();
    void startSortsTheWholeTableAndTheStatisticsMatchTheBins();
    void theEmptyTableIsLearnedAndFruitAreSortedAgainstIt();
    void anUncalibratedCameraShowsPixelsAndDoesNotSort();
    void eachGradeGoesToItsBinWhenGradesShareBins();
    void fruitOutsideEveryGradeStayWithTheReason();
    void eStopStopsASortAtOnceAndNeedsRearming();
    void stepSortsOneFruitAndPauseHolds();
    void statisticsFollowThePapersTable();
    void jogSolverAnswersFromItsThread();
    void documentsAnswerLaterInOrderAndSayWhatFailed();
    void aSharedCameraStopsTheLoopUntilItIsBack();
    void aMissTheWorldCannotJudgeStopsInsteadOfRetrying();
    void aLockedRecordsFilePausesTheSortAndLosesNothing();
    void startIsRefusedWhileTheRecordsCannotBeKept();
    void theCellSendsEachRecordToItsLineServerOnce();
};

void TestCell::aSharedCameraStopsTheLoopUntilItIsBack() {
    // The calibration wizard reads the line's camera through the cell's camera service: the loop
    // shows no frame and will not start while it does, and carries on when it is done.
    Rig cell(2, 5);
    QVERIFY(cell.waitServo(ServoState::Enabled));
    QSignalSpy frames(cell.cell.get(), &sorter::Cell::liveFrame);
    QSignalSpy logs(cell.cell.get(), &sorter::Cell::logMessage);
    std::unique_ptr<sorter::FrameSource> wizard = cell.cell->shareCamera();
    QVERIFY(cell.cell->cameraShared());
    QVERIFY(wizard->open());
    sorter::Frame frame;
    QVERIFY(wizard->read(frame)); // the loop's own camera, at rest: the wizard sees the table
    QVERIFY(!frame.bgr.empty());
    cell.cell->grabFrame();
    cell.cell->start();
    QTest::qWait(300);
    QCOMPARE(frames.count(), 0);
    QCOMPARE(cell.cell->loopState(), LoopState::Idle);
    bool refused = false;
    for (const auto& args : logs)
        refused |=
            args.at(1).toString().contains(QLatin1String("calibration wizard has the camera"));
    QVERIFY(refused);
    // A second client (a new wizard while the old one's worker has not gone yet): the first
    // one's going leaves the camera shared.
    std::unique_ptr<sorter::FrameSource> second = cell.cell->shareCamera();
    wizard.reset();
    cell.cell->grabFrame();
    QTest::qWait(200);
    QVERIFY(cell.cell->cameraShared());
    QCOMPARE(frames.count(), 0);
    second.reset(); // back, with a frame at once
    cell.cell->grabFrame();
    QTRY_VERIFY(frames.count() >= 1);
    QVERIFY(!cell.cell->cameraShared());
    // Not while it sorts: a client made as it starts picking is refused, saying why, and the
    // sort goes on.
    std::unique_ptr<sorter::FrameSource> late;
    bool lateOpened = true;
    connect(cell.cell.get(), &sorter::Cell::loopStateChanged, this, [&](LoopState st) {
        if (st == LoopState::Picking && !late) {
            late = cell.cell->shareCamera();
            lateOpened = late->open();
        }
    });
    cell.cell->start();
    QTRY_VERIFY_WITH_TIMEOUT(late != nullptr, scaledMs(10000));
    QVERIFY(!lateOpened);
    QVERIFY2(late->message().find("stop it to calibrate") != std::string::npos,
             late->message().c_str());
    QTRY_VERIFY_WITH_TIMEOUT(cell.cycles->count() >= 1, scaledMs(30000));
    late.reset();
}

void TestCell::documentsAnswerLaterInOrderAndSayWhatFailed() {
    // Requests return before their answers; the answers come in this thread, in the order
    // asked: a profile written (its folder made), the folder listed with it, read back, and a
    // file that is no profile refused with the reason.
    QTemporaryDir dir;
    const QString folder = dir.filePath(QStringLiteral("new/profiles"));
    sorter::Documents docs;
    std::vector<QString> order;
    sorter::Profile read;
    QString readError, badError;
    sorter::ProfileList listed;
    connect(&docs, &sorter::Documents::profileWritten, this,
            [&](const QString& path, const sorter::Profile&, const QString& e) {
                QCOMPARE(QThread::currentThread(), thread());
                QVERIFY2(e.isEmpty(), qPrintable(e));
                QVERIFY(QFile::exists(path));
                order.push_back(QStringLiteral("written"));
            });
    connect(&docs, &sorter::Documents::profilesListed, this,
            [&](const sorter::ProfileList& p, const QStringList&, int tag) {
                QCOMPARE(tag, 7);
                listed = p;
                order.push_back(QStringLiteral("listed"));
            });
    connect(&docs, &sorter::Documents::profileRead, this,
            [&](const QString& path, const sorter::Profile& p, const QString& e) {
                if (path.endsWith(QLatin1String("bad.yaml"))) {
                    badError = e;
                    order.push_back(QStringLiteral("bad"));
                } else {
                    read = p;
                    readError = e;
                    order.push_back(QStringLiteral("read"));
                }
            });
    sorter::Profile p;
    p.name = "plum";
    p.fruit = sorter::FruitKind::Orange;
    p.grading.mode = sorter::GradingMode::Physical;
    p.grading.table = sorter::GradeTable::threeClass(45, 62);
    docs.writeProfile(p, folder, QStringLiteral("plum.yaml"));
    docs.listProfiles({folder}, 7);
    docs.readProfile(folder + QStringLiteral("/plum.yaml"));
    QFile bad(dir.filePath(QStringLiteral("bad.yaml")));
    QVERIFY(bad.open(QIODevice::WriteOnly));
    bad.write("fruit: [unclosed\n");
    bad.close();
    docs.readProfile(bad.fileName());
    QVERIFY(order.empty()); // nothing answered within the requests
    QTRY_COMPARE(order.size(), std::size_t(4));
    QCOMPARE(order, (std::vector<QString>{QStringLiteral("written"), QStringLiteral("listed"),
                                          QStringLiteral("read"), QStringLiteral("bad")}));
    QCOMPARE(listed.size(), std::size_t(1));
    QCOMPARE(listed[0].first, std::string("plum"));
    QVERIFY2(readError.isEmpty(), qPrintable(readError));
    QCOMPARE(read.name, std::string("plum"));
    QCOMPARE(read.fruit, sorter::FruitKind::Orange);
    QCOMPARE(read.grading.table.grades.size(), p.grading.table.grades.size());
    QVERIFY(!badError.isEmpty());
}

void TestCell::jogSolverAnswersFromItsThread() {
    // The panel's requests go to the solver's thread and come back as answers: a reachable point
    // is reached (FK of the answer lands on it), an unreachable one says why, pulses give a pose.
    const ArmModel arm = ArmModel::paper();
    const ServoMap map = ServoMap::defaults(arm);
    QThread thread;
    auto* solver = new JogSolver(arm, map);
    solver->moveToThread(&thread);
    connect(&thread, &QThread::finished, solver, &QObject::deleteLater);
    thread.start();
    const auto joinThread = qScopeGuard([&] {
        thread.quit();
        thread.wait(5000);
    });
    QSignalSpy answers(solver, &JogSolver::solved);
    QSignalSpy poses(solver, &JogSolver::poseChanged);
    // A point the arm reaches within its limits: where a pick's descent ends.
    const JointVector q = clawAt(CellLayout(), {-30, -120, 27});
    const Eigen::Isometry3d T = forwardKinematics(arm, q);
    const Eigen::Vector3d goal = T.translation();
    CartesianJog jog;
    jog.id = 7;
    jog.positionMm = goal;
    jog.pitchDeg = radToDeg(toolPitch(T, std::atan2(goal.y(), goal.x())));
    jog.from.gripperDeg = 12;
    QMetaObject::invokeMethod(
        solver, [solver, jog] { solver->solve(jog); }, Qt::QueuedConnection);
    jog.id = 8;
    jog.positionMm = {500, 0, 40}; // beyond the arm's reach (about 300 mm)
    QMetaObject::invokeMethod(
        solver, [solver, jog] { solver->solve(jog); }, Qt::QueuedConnection);
    QTRY_COMPARE(answers.count(), 2);
    const auto a = answers.at(0).at(0).value<CartesianJogAnswer>();
    QCOMPARE(a.id, quint64(7));
    QVERIFY2(a.ok, qPrintable(a.message));
    QVERIFY2(a.message.isEmpty(), qPrintable(a.message)); // reached at the pitch asked
    // The closed-form IK is exact to rounding: 1e-9 mm over a 300 mm arm.
    const Eigen::Vector3d reached = forwardKinematics(arm, a.target.jointsRad).translation();
    QVERIFY2((reached - goal).norm() < 1e-9, qPrintable(QString::number((reached - goal).norm())));
    QCOMPARE(a.target.gripperDeg, 12.0); // the gripper stays as it is
    const auto b = answers.at(1).at(0).value<CartesianJogAnswer>();
    QCOMPARE(b.id, quint64(8));
    QVERIFY(!b.ok);
    QVERIFY2(b.message.startsWith(QLatin1String("Out of reach")), qPrintable(b.message));
    // Pulses to pose: the answer's own pulses describe the point it reaches.
    const auto pulses = anglesToPulses(map, a.target);
    QVERIFY(pulses);
    QMetaObject::invokeMethod(
        solver, [solver, p = pulses.value()] { solver->describePulses(p); }, Qt::QueuedConnection);
    QTRY_COMPARE(poses.count(), 1);
    const auto pose = poses.at(0).at(0).value<ArmPose>();
    QVERIFY(pose.known);
    // Pulses are whole microseconds (about 0.09 deg each): the pose is within 1 mm of the point.
    QVERIFY2((pose.toolMm - goal).norm() < 1.0,
             qPrintable(QString::number((pose.toolMm - goal).norm())));
    QVERIFY(std::abs(pose.toolPitchDeg - jog.pitchDeg) < 0.5);
    ServoPulses bad = pulses.value();
    bad[1] = 100; // far below any servo's pulse range
    QMetaObject::invokeMethod(
        solver, [solver, bad] { solver->describePulses(bad); }, Qt::QueuedConnection);
    QTRY_COMPARE(poses.count(), 2);
    QVERIFY(!poses.at(1).at(0).value<ArmPose>().known);
    QVERIFY(!poses.at(1).at(0).value<ArmPose>().why.isEmpty());
}

void TestCell::clawTakesAFruitUnderIt() {
    Scene scene;
    scene.fruits = {fruitAt(1, -40, -120, 54)};
    const CellLayout layout;
    CellWorld world(scene, ArmModel::paper(), layout, PickPlaceConfig(), ClawModel(), 1);
    const GraspOutcome g = world.closeClaw(clawAt(layout, scene.fruits[0].centreTableMm()));
    QVERIFY2(g.grasped, g.reason.c_str());
    QVERIFY(g.offsetMm.norm() < 1e-6);
    QVERIFY(scene.fruits.empty()); // it left the table
    QVERIFY(world.held() && world.held()->id == 1);
    QVERIFY(!world.closeClaw(clawAt(layout, {0, -120, 27})).grasped); // already holding one
}

void TestCell::jawLandingOnTheFruitPushesItAside() {
    const CellLayout layout;
    const ClawModel claw;
    // The claw closes across the arm: for a fruit straight in front of the base (table +y from
    // it), across is the table's x. 54 mm in a 90 mm claw leaves 18 mm each side.
    const Eigen::Vector3d at(0, -110, 27);
    for (const double off : {17.0, 19.0, -19.0}) {
        Scene scene;
        scene.fruits = {fruitAt(1, at.x() + off, at.y(), 54)};
        CellWorld world(scene, ArmModel::paper(), layout, PickPlaceConfig(), claw, 2);
        const GraspOutcome g = world.closeClaw(clawAt(layout, at));
        QCOMPARE(g.grasped, std::abs(off) < 18.0);
        if (g.grasped)
            continue;
        QVERIFY2(QString::fromStdString(g.reason).contains(QLatin1String("jaw landed")),
                 g.reason.c_str());
        const double moved = scene.fruits[0].xyMm.x() - (at.x() + off);
        QVERIFY(moved * off > 0); // pushed away from the claw
        QVERIFY(std::abs(moved) >= 0.3 * claw.knockMm - 1e-9 &&
                std::abs(moved) <= claw.knockMm + 1e-9);
        QVERIFY(std::abs(scene.fruits[0].xyMm.y() - at.y()) < 1e-6);
    }
}

void TestCell::clawRefusesWhatItCannotHold() {
    const CellLayout layout;
    Scene scene;
    scene.fruits = {fruitAt(1, 0, -110, 92)}; // wider than the open claw
    CellWorld world(scene, ArmModel::paper(), layout, PickPlaceConfig(), ClawModel(), 3);
    GraspOutcome g = world.closeClaw(clawAt(layout, scene.fruits[0].centreTableMm()));
    QVERIFY(!g.grasped && QString::fromStdString(g.reason).contains(QLatin1String("wider")));
    // Closing 20 mm above the equator: the pads (36 mm, 4 mm to spare) miss it.
    Scene s2;
    s2.fruits = {fruitAt(1, 0, -110, 54)};
    CellWorld w2(s2, ArmModel::paper(), layout, PickPlaceConfig(), ClawModel(), 3);
    g = w2.closeClaw(clawAt(layout, s2.fruits[0].centreTableMm() + Eigen::Vector3d(0, 0, 20)));
    QVERIFY2(!g.grasped && QString::fromStdString(g.reason).contains(QLatin1String("above")),
             g.reason.c_str());
    QCOMPARE(int(s2.fruits.size()), 1);
    g = w2.closeClaw(clawAt(layout, s2.fruits[0].centreTableMm() + Eigen::Vector3d(0, 0, 8)));
    QVERIFY2(g.grasped, g.reason.c_str()); // within the pad
    // Nothing under the claw.
    Scene s3;
    CellWorld w3(s3, ArmModel::paper(), layout, PickPlaceConfig(), ClawModel(), 3);
    QVERIFY(!w3.closeClaw(clawAt(layout, {0, -110, 27})).grasped);
}

void TestCell::releasedFruitLandsInTheBinBelow() {
    const CellLayout layout;
    const PickPlaceConfig pick;
    const ArmModel arm = ArmModel::paper();
    for (int bin = 0; bin < 3; ++bin) {
        Scene scene;
        scene.fruits = {fruitAt(7, -40, -120, 54)};
        CellWorld world(scene, arm, layout, pick, ClawModel(), 4);
        QVERIFY(world.closeClaw(clawAt(layout, scene.fruits[0].centreTableMm())).grasped);
        IkRequest req;
        req.positionMm = pick.binsMm[std::size_t(bin)];
        const IkResult ik = solveIk(arm, req, pick.waitPose);
        QVERIFY(ik.ok());
        const ReleaseOutcome o = world.openClaw(ik.chosenSolution()->q);
        QCOMPARE(o.bin, bin);
        QCOMPARE(int(world.bins()[std::size_t(bin)].size()), 1);
        QVERIFY(!world.held());
    }
    // Released away from every bin: on the floor.
    Scene scene;
    scene.fruits = {fruitAt(7, -40, -120, 54)};
    CellWorld world(scene, arm, layout, pick, ClawModel(), 4);
    QVERIFY(world.closeClaw(clawAt(layout, scene.fruits[0].centreTableMm())).grasped);
    const ReleaseOutcome o = world.openClaw(clawAt(layout, {-40, -120, 27}));
    QCOMPARE(o.bin, -1);
    QCOMPARE(world.dropped(), 1);
}

void TestCell::aFruitLetGoOnTheMoveFliesOnAndMayMissTheBin() {
    // The claw opens along a motion: the fruit lets go when the jaws are wider than it, with the
    // claw's velocity then, and falls: at rest over the bin it lands in it; let go at speed far
    // enough before the bin it flies past the bin's far edge.
    const CellLayout layout;
    const PickPlaceConfig pick;
    const ArmModel arm = ArmModel::paper();
    const ClawModel claw;
    IkRequest req;
    req.positionMm = pick.binsMm[1];
    const IkResult ik = solveIk(arm, req, pick.waitPose);
    QVERIFY(ik.ok());
    const JointVector over = ik.chosenSolution()->q;
    auto run = [&](double sweepDeg, double seconds) {
        // The base sweeping across the bin, `sweepDeg` in all in `seconds` (centred on it),
        // while the gripper opens from closed to open at a steady pace: samples every 2 ms.
        Scene scene;
        scene.fruits = {fruitAt(7, -40, -120, 54)};
        CellWorld world(scene, arm, layout, pick, claw, 4);
        if (!world.closeClaw(clawAt(layout, scene.fruits[0].centreTableMm())).grasped)
            qFatal("not grasped");
        std::vector<ServoAngles> along;
        const int n = int(seconds / 0.002);
        for (int k = 0; k <= n; ++k) {
            const double f = double(k) / n;
            ServoAngles a{over, pick.gripperClosedDeg * (1 - f)};
            a.jointsRad[0] += degToRad(sweepDeg * (f - 0.5));
            along.push_back(a);
        }
        return world.releaseAlong(along, 0.002);
    };
    const Eigen::Vector2d binAt = (layout.T_table_base * pick.binsMm[1]).head<2>();
    // At rest over the bin: in it, where it was let go.
    const ReleaseOutcome still = run(0, 0.25);
    QCOMPARE(still.bin, 1);
    QVERIFY(still.speedMmS < 1e-9);
    QVERIFY((still.landedMm - binAt).norm() < 1);
    // Sweeping 80 deg across the bin in 0.25 s (about 850 mm/s at the drop point), let go near
    // its middle: it flies on past the far edge (60 mm), by the speed times the fall (about
    // 0.11 s from 90 mm less its radius), into the next bin.
    const ReleaseOutcome moving = run(80, 0.25);
    QVERIFY2(moving.speedMmS > 800, qPrintable(QString::number(moving.speedMmS)));
    const double flew = (moving.landedMm - binAt).norm();
    QVERIFY2(flew > layout.binRadiusMm && moving.bin != 1,
             qPrintable(QStringLiteral("landed %1 mm from the bin's centre, in bin %2")
                            .arg(flew)
                            .arg(moving.bin)));
    const double fallS = std::sqrt(2 * (pick.binsMm[1].z() - 27) / 9810.0);
    QVERIFY2(std::abs(flew - moving.speedMmS * fallS) < 0.15 * flew,
             qPrintable(QStringLiteral("%1 mm, %2 mm/s").arg(flew).arg(moving.speedMmS)));
    // Slower, 20 deg in 0.25 s: it still lands inside.
    QCOMPARE(run(20, 0.25).bin, 1);
}

void TestCell::framesThatChooseShowTheChosenFruitClearOfTheArm() {
    // The loop takes the frame for the next target on the arm's way to the bin. In every frame a
    // target was chosen from, the arm as the camera saw it (where the simulated arm really was,
    // its servos' errors in, holding a fruit as large as any) must leave the chosen fruit clear.
    // And most of those frames show the arm over the table, on its way: else this proves nothing.
    // A run of 30 fruit fed in batches of 6, as run-sim feeds them: a batch comes while the arm
    // is on its way to a bin, and is first seen with the arm in the picture.
    Rig cell(0, 31, 3.0, 200, {}, {}, 30);
    QSignalSpy frames(cell.cell.get(), &sorter::Cell::liveFrame);
    QSignalSpy reports(cell.cell.get(), &sorter::Cell::cycleFinished);
    QVERIFY(cell.waitServo(ServoState::Enabled));
    cell.cell->start();
    QVERIFY(cell.waitLoop(LoopState::Picking, 5000));
    QVERIFY(cell.waitLoop(LoopState::Idle, 120000));
    QCOMPARE(int(reports.count()), 30);
    QVERIFY2(cell.cell->statistics().total().sorted >= 29,
             qPrintable(QString::number(cell.cell->statistics().total().sorted)));
    const LoopConfig& config = cell.cell->config();
    const CameraModel camera = CameraModel::paper().scaledTo(1000, 750);
    const CellLayout stands = *cell.cell->simulatedLayout();
    const double pxPerMm = camera.pxPerMmOnAxis();
    int choosing = 0, armOver = 0, hiddenSome = 0;
    for (const QList<QVariant>& args : frames) {
        const LiveFrame f = args.at(0).value<LiveFrame>();
        if (f.targetIndex < 0)
            continue;
        ++choosing;
        QVERIFY(f.armSeen);
        const ServoAngles& at = *f.armSeen;
        const bool closed = at.gripperDeg > config.pick.gripperClosedDeg / 2;
        const std::vector<Capsule> parts =
            armCapsules(config.arm, config.body, at,
                        config.body.openingAt(at.gripperDeg, config.pick.gripperOpenDeg,
                                              config.pick.gripperClosedDeg),
                        stands.T_table_base, closed ? 68 : 0);
        ArmOutline seen(camera, 3); // the fruit's silhouette and the blur: 3 mm
        seen.add(parts);
        const Detection& d = f.detections[std::size_t(f.targetIndex)];
        const auto centre = camera.tableToPixel(d.tableMm);
        QVERIFY(centre);
        QVERIFY2(!seen.covers(*centre, d.diameterMm / 2 * pxPerMm),
                 qPrintable(QStringLiteral("frame %1: the arm covers the chosen fruit at (%2, %3)")
                                .arg(f.sequence)
                                .arg(d.tableMm.x())
                                .arg(d.tableMm.y())));
        armOver += (at.jointsRad - config.pick.waitPose).norm() > 0.1; // away from the waiting pose
        hiddenSome += !f.underArm.empty();
        for (int h : f.underArm)
            QVERIFY(h != f.targetIndex);
    }
    qInfo("%d frames chose a target: %d with the arm on its way, %d with detections under it",
          choosing, armOver, hiddenSome);
    QVERIFY(choosing >= 30);
    QVERIFY2(armOver * 2 >= choosing, "most frames should be taken on the arm's way to the bin");
    QVERIFY(hiddenSome >= 1);
}

void TestCell::startSortsTheWholeTableAndTheStatisticsMatchTheBins() {
    Rig cell(6, 11);
    QVERIFY(cell.waitServo(ServoState::Enabled));
    cell.cell->start();
    QVERIFY(cell.waitLoop(LoopState::Picking, 5000));
    QVERIFY(cell.waitLoop(LoopState::Idle, 60000));
    const SortStatistics stats = cell.cell->statistics();
    const ClassCounts t = stats.total();
    QCOMPARE(t.tests, 6);
    QCOMPARE(int(cell.cycles->count()), 6);
    const CellSnapshot world = *cell.cell->simulationSnapshot();
    QVERIFY(world.onTable.empty()); // the table is clear
    for (int c = 0; c < 3; ++c) {
        // Each bin holds exactly the fruit the statistics call sorted for that class, and only
        // fruit of that class.
        const auto& bin = world.inBins[std::size_t(c)];
        QCOMPARE(int(bin.size()), stats.perClass[std::size_t(c)].sorted);
        for (const SceneFruit& f : bin)
            QCOMPARE(trueGrade(f, GradeTable::threeClass()), c);
    }
    QCOMPARE(t.sorted + world.dropped + int(world.onTable.size()) + (t.grasped - t.sorted), 6);
    QVERIFY(stats.meanCycleS() > 0.5 && stats.meanCycleS() < 10);
}

void TestCell::theEmptyTableIsLearnedAndFruitAreSortedAgainstIt() {
    Rig cell(0, 12);
    QSignalSpy logs(cell.cell.get(), &sorter::Cell::logMessage);
    QVERIFY(cell.waitServo(ServoState::Enabled));
    auto learnedCount = [&] {
        int n = 0;
        for (const QList<QVariant>& l : logs)
            n += l.at(1).toString().startsWith(QStringLiteral("learned the empty table"));
        return n;
    };
    // The live view of an empty table while idle: five still frames with no fruit.
    for (int k = 0; k < 4; ++k)
        cell.cell->grabFrame();
    QTest::qWait(300);
    QCOMPARE(learnedCount(), 0); // the first frame has nothing to be still against: 3 so far
    for (int k = 0; k < 3; ++k)
        cell.cell->grabFrame();
    QTRY_COMPARE_WITH_TIMEOUT(learnedCount(), 1, scaledMs(5000));
    // Fruit dropped on it are found against it and sorted, each into its class's bin.
    QSignalSpy drawn(cell.cell.get(), &sorter::Cell::cellChanged);
    cell.cell->addFruit(6);
    QTRY_VERIFY_WITH_TIMEOUT(drawn.count() >= 1, scaledMs(2000));
    const int dropped = int(drawn.last().at(0).value<CellSnapshot>().onTable.size()); // of 6
    QVERIFY(dropped >= 3);
    cell.cell->start();
    QVERIFY(cell.waitLoop(LoopState::Picking, 5000));
    QVERIFY(cell.waitLoop(LoopState::Idle, 60000));
    const SortStatistics stats = cell.cell->statistics();
    QCOMPARE(stats.total().tests, dropped);
    const CellSnapshot world = *cell.cell->simulationSnapshot();
    QVERIFY(world.onTable.empty());
    for (int c = 0; c < 3; ++c)
        for (const SceneFruit& f : world.inBins[std::size_t(c)])
            QCOMPARE(trueGrade(f, GradeTable::threeClass()), c);
    for (const QList<QVariant>& l : logs)
        QVERIFY2(!l.at(1).toString().startsWith(QStringLiteral("empty table not used")),
                 qPrintable(l.at(1).toString()));
}

void TestCell::anUncalibratedCameraShowsPixelsAndDoesNotSort() {
    // Photos of a table in a folder, 1280 x 720 (no 4:3 model fits them), and no calibration.
    QTemporaryDir dir;
    SceneSpec spec;
    spec.seed = 5;
    spec.fruits = 4;
    SceneRenderer renderer(CameraModel::paper().scaledTo(1280, 960));
    cv::Mat frame;
    renderer.render(generateScene(spec, CameraModel::paper().scaledTo(1280, 960)), frame);
    QVERIFY(cv::imwrite(dir.filePath(QStringLiteral("a.png")).toStdString(),
                        frame(cv::Rect(0, 120, 1280, 720))));
    Rig cell(0, 3);
    QVERIFY(cell.waitServo(ServoState::Enabled));
    QSignalSpy logs(cell.cell.get(), &sorter::Cell::logMessage);
    QSignalSpy frames(cell.cell.get(), &sorter::Cell::liveFrame);
    SourceSettings photos;
    photos.camera = SourceSettings::Camera::ImageFolder;
    photos.cameraPath = dir.path();
    QCOMPARE(cell.cell->applySources(photos), QString());
    cell.cell->grabFrame();
    QTRY_VERIFY_WITH_TIMEOUT(frames.count() >= 1, scaledMs(5000));
    const LiveFrame live = frames.last().at(0).value<LiveFrame>();
    QCOMPARE(int(live.detections.size()), 4);
    for (const Detection& d : live.detections) {
        QVERIFY(!d.located);
        QVERIFY(d.diameterPx > 20);
        QCOMPARE(d.grade, -1);
    }
    cell.cell->start();
    auto said = [&](const QString& start) {
        for (const QList<QVariant>& l : logs)
            if (l.at(1).toString().startsWith(start))
                return true;
        return false;
    };
    QTRY_VERIFY_WITH_TIMEOUT(said(QStringLiteral("start refused: the camera is not calibrated")),
                             scaledMs(5000));
    QVERIFY(said(QStringLiteral("the camera is not calibrated: fruit are shown in pixels")));
    QCOMPARE(cell.cell->loopState(), LoopState::Idle);
    // With a calibration the same frames are measured in mm.
    CameraModel calibrated = CameraModel::paper().scaledTo(1280, 960);
    calibrated.cy -= 120; // the middle 720 rows of that sensor
    calibrated.imageHeight = 720;
    cell.cell->setCameraModel(calibrated);
    cell.cell->grabFrame();
    QTRY_VERIFY_WITH_TIMEOUT(frames.last().at(0).value<LiveFrame>().detections.size() == 4 &&
                                 frames.last().at(0).value<LiveFrame>().detections[0].located,
                             scaledMs(5000));
}

void TestCell::eachGradeGoesToItsBinWhenGradesShareBins() {
    // Five grades into three bins, in an order neither "grade i, bin i" nor "the largest bins
    // share the last bin" would give.
    DetectorConfig c;
    c.grading.mode = GradingMode::Physical;
    const double inf = std::numeric_limits<double>::infinity();
    c.grading.table.name = "five";
    c.grading.table.grades = {{"A", 0, 47, kSmallColor, 2},
                              {"B", 47, 52, kMediumColor, 0},
                              {"C", 52, 57, kLargeColor, 1},
                              {"D", 57, 63, kSmallColor, 0},
                              {"E", 63, inf, kMediumColor, 2}};
    QCOMPARE(c.validate(), std::string());
    Rig cell(6, 11);
    QVERIFY(cell.waitServo(ServoState::Enabled));
    cell.cell->setGrading(c);
    cell.cell->start();
    QVERIFY(cell.waitLoop(LoopState::Picking, 5000));
    QVERIFY(cell.waitLoop(LoopState::Idle, 60000));
    const SortStatistics stats = cell.cell->statistics();
    QCOMPARE(stats.total().tests, 6);
    const CellSnapshot world = *cell.cell->simulationSnapshot();
    std::set<int> gradesSeen;
    for (int b = 0; b < kBinCount; ++b) {
        const auto& bin = world.inBins[std::size_t(b)];
        QCOMPARE(int(bin.size()), stats.perClass[std::size_t(b)].sorted);
        for (const SceneFruit& f : bin) {
            const int g = c.grading.table.classify(f.diameterMm());
            QVERIFY(g >= 0);
            QCOMPARE(c.grading.table.grades[std::size_t(g)].bin, b);
            gradesSeen.insert(g);
        }
    }
    // The seed's table holds fruit of at least three grades, so the mapping was exercised.
    QVERIFY2(gradesSeen.size() >= 3, std::to_string(gradesSeen.size()).c_str());
    QCOMPARE(stats.total().sorted, 6);
}

void TestCell::fruitOutsideEveryGradeStayWithTheReason() {
    // A table that takes only fruit under 30 mm: the simulated ones (43 mm and up) stay, and
    // the loop says why it stops.
    DetectorConfig c;
    c.grading.mode = GradingMode::Physical;
    c.grading.table.name = "tiny";
    c.grading.table.grades = {{"tiny", 0, 30, kSmallColor, 0}};
    Rig cell(3, 13);
    QVERIFY(cell.waitServo(ServoState::Enabled));
    cell.cell->setGrading(c);
    cell.cell->start();
    QTRY_VERIFY_WITH_TIMEOUT(
        cell.states->count() > 0 &&
            cell.states->last().at(1).toString().contains(QLatin1String("3 outside every grade")),
        scaledMs(5000));
    QCOMPARE(cell.cell->loopState(), LoopState::Idle);
    QCOMPARE(int(cell.onTable().size()), 3);
    // Each is left once with its reason, and counted as left rightly (truly outside, too).
    QCOMPARE(cell.cycles->count(), 3);
    for (const auto& args : *cell.cycles) {
        const auto r = args.at(0).value<CycleReport>();
        QVERIFY(!r.grasped);
        QVERIFY2(QString::fromStdString(r.reason).contains(QLatin1String("outside every grade")),
                 r.reason.c_str());
    }
    const SortStatistics stats = cell.cell->statistics();
    QCOMPARE(stats.outOfGrade, 3);
    QCOMPARE(stats.skipped, 3);
    QCOMPARE(stats.total().tests, 0);
    // Started again: the same fruit are not counted twice.
    const qsizetype stops = cell.states->count();
    cell.cell->start();
    QTRY_VERIFY_WITH_TIMEOUT(
        cell.states->count() > stops + 1 &&
            cell.states->last().at(1).toString().contains(QLatin1String("nothing left to pick")),
        scaledMs(5000));
    QCOMPARE(cell.cycles->count(), 3);
    QCOMPARE(cell.cell->statistics().outOfGrade, 3);
    // After a reset of the statistics they are counted again, once, and never below zero.
    cell.cell->resetStatistics();
    QTRY_COMPARE(cell.cell->statistics().outOfGrade, 0);
    const qsizetype cyclesBefore = cell.cycles->count();
    cell.cell->start();
    QTRY_COMPARE_WITH_TIMEOUT(cell.cell->statistics().outOfGrade, 3, scaledMs(5000));
    QTRY_VERIFY(cell.cell->loopState() == LoopState::Idle);
    QCOMPARE(cell.cycles->count(), cyclesBefore + 3);
    // A grade table that takes them: judged again, and sorted.
    DetectorConfig wide = c;
    wide.grading.table = GradeTable::threeClass();
    cell.cell->setGrading(wide);
    cell.cell->start();
    QVERIFY(cell.waitLoop(LoopState::Picking, 5000));
    QVERIFY(cell.waitLoop(LoopState::Idle, 60000));
    const SortStatistics after = cell.cell->statistics();
    QCOMPARE(after.outOfGrade, 0);
    QCOMPARE(after.skipped, 0);
    QCOMPARE(after.total().tests, 3);
    QCOMPARE(after.total().sorted, 3);
    QVERIFY(cell.onTable().empty());
}

void TestCell::eStopStopsASortAtOnceAndNeedsRearming() {
    Rig cell(4, 12, 3.0, 5); // slower motion: time to stop it mid-move
    QVERIFY(cell.waitServo(ServoState::Enabled));
    cell.cell->start();
    QVERIFY(cell.waitLoop(LoopState::Picking, 5000));
    QTest::qWait(30);
    // As the GUI does: the controller first (from this thread), then the loop.
    cell.cell->emergencyStop();
    QVERIFY(cell.waitServo(ServoState::EStopped, 100)); // one 2 ms tick, with scheduling slack
    QVERIFY(cell.waitLoop(LoopState::EStopped, 500));
    const ServoPulses held = cell.cell->simulatedPulses();
    QTest::qWait(200);
    QCOMPARE(cell.cell->simulatedPulses(), held); // nothing moves
    // Start is refused until re-armed.
    cell.cell->start();
    QTest::qWait(100);
    QCOMPARE(cell.cell->loopState(), LoopState::EStopped);
    cell.cell->rearm();
    QVERIFY(cell.waitLoop(LoopState::Idle, 2000));
    QCOMPARE(cell.cell->servoState(), ServoState::Enabled);
    cell.cell->start();
    QVERIFY(cell.waitLoop(LoopState::Picking, 5000));
    QVERIFY(cell.waitLoop(LoopState::Idle, 60000));
    QVERIFY(cell.onTable().empty()); // the rest was sorted after the stop
}

void TestCell::stepSortsOneFruitAndPauseHolds() {
    Rig cell(3, 13);
    QVERIFY(cell.waitServo(ServoState::Enabled));
    cell.cell->step();
    QVERIFY(cell.waitLoop(LoopState::Picking, 5000));
    QVERIFY(cell.waitLoop(LoopState::Idle, 20000));
    QCOMPARE(int(cell.cycles->count()), 1);
    QCOMPARE(int(cell.onTable().size()), 2);
    // Pause during a pick: the arm stops after its move; Start resumes and finishes.
    cell.cell->start();
    QVERIFY(cell.waitLoop(LoopState::Picking, 5000));
    cell.cell->pause();
    QVERIFY(cell.waitLoop(LoopState::Paused, 5000));
    const ServoPulses held = cell.cell->simulatedPulses();
    QTest::qWait(150);
    QCOMPARE(cell.cell->simulatedPulses(), held);
    cell.cell->start();
    QVERIFY(cell.waitLoop(LoopState::Idle, 60000));
    QCOMPARE(int(cell.cycles->count()), 3);
}

void TestCell::statisticsFollowThePapersTable() {
    SortStatistics s;
    s.perClass[0] = {60, 57, 55, 54, 60};
    s.perClass[2] = {60, 60, 56, 56, 59};
    s.cycleTimesS = {1.0, 2.0, 3.0, 4.0};
    QCOMPARE(s.total().tests, 120);
    QCOMPARE(s.total().sorted, 110);
    QCOMPARE(s.meanCycleS(), 2.5);
    QCOMPARE(s.percentileCycleS(95), 4.0);
    QCOMPARE(s.percentileCycleS(50), 2.0);
    QCOMPARE(s.fruitPerMinute(), 110 * 60.0 / 10.0);
}

void TestCell::aMissTheWorldCannotJudgeStopsInsteadOfRetrying() {
    // A world that does not see where the arm really is (the simulated table under a board on a
    // port): a grasp it judges missed is not retried; the loop stops and says why.
    struct Blind final : CellEnvironment {
        std::optional<bool> stillOnTable(int, const CycleOutcome&) const override { return true; }
        QString missedGraspNote() const override {
            return QStringLiteral("this world cannot see the arm");
        }
    };
    LoopConfig config;
    config.detector.grading.mode = GradingMode::Physical;
    config.liveFps = 0;
    const CameraModel camera = CameraModel::paper().scaledTo(1000, 750);
    Scene scene;
    scene.seed = 3;
    scene.fruits = {fruitAt(1, 20, -100, 55)};
    auto service = CameraService::create(std::make_unique<SyntheticCameraSource>(camera, scene));
    SimulatedServoController servos(config.map, 3, 0.0);
    servos.setTimeScale(40);
    SortingLoop loop(config, service, &servos);
    loop.setEnvironment(std::make_unique<Blind>());
    QSignalSpy states(&loop, &SortingLoop::stateChanged);
    servos.connectController();
    servos.enable();
    QTRY_COMPARE(servos.state(), ServoState::Enabled);
    loop.start();
    QTRY_VERIFY_WITH_TIMEOUT(loop.state() == LoopState::Picking, 5000);
    QTRY_VERIFY_WITH_TIMEOUT(loop.state() == LoopState::Idle, scaledMs(20000));
    const QString last = states.last().at(1).toString();
    QVERIFY2(last.contains(QLatin1String("this world cannot see the arm")), qPrintable(last));
    const SortStatistics stats = loop.statistics();
    QCOMPARE(stats.attempts, 1); // not tried again
    int tests = 0, grasped = 0;
    for (const ClassCounts& c : stats.perClass) {
        tests += c.tests;
        grasped += c.grasped;
    }
    QCOMPARE(tests, 1);
    QCOMPARE(grasped, 0);
}

QTEST_GUILESS_MAIN(TestCell)
void TestCell::aLockedRecordsFilePausesTheSortAndLosesNothing() {
    // Another program holds the records file's write lock (a backup, a long report): the record
    // of the next finished test cannot be written. The sort pauses, the records wait in order,
    // and Start writes them before sorting on; at the end every test is on file, once, in order.
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("records.db"));
    Rig rig(8, 11, 3.0, 5, path);
    QVERIFY(rig.waitServo(ServoState::Enabled));
    QTRY_VERIFY_WITH_TIMEOUT(rig.cell->records().ready, scaledMs(5000));
    QSqlDatabase other = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), "other");
    auto closeOther = qScopeGuard([&] {
        other.close();
        other = QSqlDatabase();
        QSqlDatabase::removeDatabase(QStringLiteral("other"));
    });
    other.setDatabaseName(path);
    QVERIFY(other.open());
    QSqlQuery lock(other);
    QVERIFY2(lock.exec(QStringLiteral("BEGIN EXCLUSIVE")), qPrintable(lock.lastError().text()));
    QSignalSpy refused(rig.cell.get(), &Cell::recordsChanged);
    rig.cell->start();
    // The first record waits out the file's 2 s busy timeout, then the loop pauses after the
    // fruit in hand.
    QVERIFY(rig.waitLoop(LoopState::Paused, 15000));
    QVERIFY(!rig.cell->records().ready);
    QVERIFY2(rig.cell->records().error.contains(QLatin1String("could not be written")),
             qPrintable(rig.cell->records().error));
    const int doneWhilePaused = int(rig.cycles->count());
    QVERIFY(doneWhilePaused >= 1 && doneWhilePaused < 8);
    QVERIFY(lock.exec(QStringLiteral("ROLLBACK")));
    rig.cell->start(); // writes the records kept back, then sorts on
    QVERIFY(rig.waitLoop(LoopState::Picking, 10000));
    QVERIFY(rig.waitLoop(LoopState::Idle, 60000));
    QTRY_VERIFY_WITH_TIMEOUT(rig.cell->records().ready && rig.cell->records().pending == 0,
                             scaledMs(5000));
    const int n = int(rig.cycles->count());
    // The last test's record reaches the keeper's thread after the loop says Idle: wait for it
    // on file rather than on the view, which may not have heard of it yet.
    QSqlQuery q(other);
    auto onFile = [&] {
        return q.exec(QStringLiteral("SELECT COUNT(*) FROM records WHERE cell = 'test cell'")) &&
                       q.next()
                   ? q.value(0).toInt()
                   : -1;
    };
    QTRY_COMPARE_WITH_TIMEOUT(onFile(), n, scaledMs(5000));
    QVERIFY(
        q.exec(QStringLiteral("SELECT COUNT(*), MIN(sequence), MAX(sequence), "
                              "COUNT(DISTINCT sequence) FROM records WHERE cell = 'test cell'")));
    QVERIFY(q.next());
    // Every fruit's test (a retried fruit is one test), as the statistics count them.
    QCOMPARE(rig.cell->statistics().total().tests, n);
    QVERIFY2(n > doneWhilePaused, qPrintable(QStringLiteral("%1 tests").arg(n)));
    QCOMPARE(q.value(0).toInt(), n);
    QCOMPARE(q.value(1).toInt(), 1);
    QCOMPARE(q.value(2).toInt(), n);
    QCOMPARE(q.value(3).toInt(), n);
    // The diameters in the order the tests ended.
    QVERIFY(q.exec(QStringLiteral("SELECT diameter_mm FROM records ORDER BY sequence")));
    for (int i = 0; i < n; ++i) {
        QVERIFY(q.next());
        const double d = rig.cycles->at(i).at(0).value<CycleReport>().diameterMm;
        QVERIFY2(std::abs(q.value(0).toDouble() - d) < 1e-9, qPrintable(QString::number(i)));
    }
}

void TestCell::startIsRefusedWhileTheRecordsCannotBeKept() {
    // A records file where none can be made (not even by root): Start is refused, saying where,
    // and nothing moves.
    Rig rig(3, 11, 3.0, 40, QStringLiteral("/proc/sorter-no-such-folder/records.db"));
    QVERIFY(rig.waitServo(ServoState::Enabled));
    QSignalSpy log(rig.cell.get(), &Cell::logMessage);
    rig.cell->start();
    QTRY_VERIFY_WITH_TIMEOUT(
        [&] {
            for (const QList<QVariant>& l : log)
                if (l.at(1).toString().startsWith(QLatin1String("start refused: records cannot "
                                                                "be kept in /proc/")))
                    return true;
            return false;
        }(),
        scaledMs(5000));
    QTest::qWait(300);
    QCOMPARE(rig.cell->loopState(), LoopState::Idle);
    QCOMPARE(int(rig.cycles->count()), 0);
    QVERIFY(!rig.cell->records().ready);
}

void TestCell::theCellSendsEachRecordToItsLineServerOnce() {
    // The window's way to a line: the cell given a server sends each record through its file's
    // outbox from the sender's own thread, and the view says where they go (no password).
    sorter::testing::PgServer pg;
    QVERIFY2(pg.ok(), qPrintable(pg.why()));
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("records.db"));
    Rig rig(5, 13, 3.0, 5, path, pg.url());
    QVERIFY(rig.waitServo(ServoState::Enabled));
    QTRY_VERIFY_WITH_TIMEOUT(rig.cell->records().ready, scaledMs(5000));
    const RecordsView before = rig.cell->records();
    QVERIFY2(before.server.contains(QLatin1String("127.0.0.1")), qPrintable(before.server));
    QVERIFY2(!before.server.contains(QLatin1String(sorter::testing::PgServer::kPassword)),
             qPrintable(before.server));
    rig.cell->start();
    QVERIFY(rig.waitLoop(LoopState::Picking, 10000));
    QVERIFY(rig.waitLoop(LoopState::Idle, 60000));
    const int tests = int(rig.cycles->count());
    QVERIFY(tests >= 5);
    // Each on file, then on the server within the sender's 5 s retry, nothing left waiting.
    QTRY_COMPARE_WITH_TIMEOUT(
        sqliteScalar(path, QStringLiteral("SELECT COUNT(*) FROM records")).toInt(), tests,
        scaledMs(5000));
    LineServer server(LineServerSpec::parse(pg.url()).value());
    QVERIFY(server.connect().ok());
    auto seqs = server.sequences(QStringLiteral("test cell"));
    QTRY_VERIFY_WITH_TIMEOUT((seqs = server.sequences(QStringLiteral("test cell"))).ok() &&
                                 int(seqs->size()) >= tests,
                             scaledMs(15000));
    QTRY_VERIFY_WITH_TIMEOUT(rig.cell->records().outbox == 0, scaledMs(5000));
    QVERIFY2(rig.cell->records().serverError.isEmpty(),
             qPrintable(rig.cell->records().serverError));
    QCOMPARE(int(seqs->size()), tests);
    for (int i = 0; i < tests; ++i)
        QCOMPARE(seqs.value()[std::size_t(i)], qint64(i + 1));
}

#include "tst_cell.moc"
