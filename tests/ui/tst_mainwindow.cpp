// The operator's window over the real cell in simulation (the loop and the simulated servos in
// their threads, as the application runs them), offscreen: grading sliders re-grade the overlay,
// jogging moves the simulated joint, an unreachable Cartesian jog says why, E-STOP stops a running
// sort and needs re-arming, Start sorts the table and the statistics match the bins.
#include "app/CellRuntime.h"
#include "app/Settings.h"
#include "calibration/ArmCalibrationCell.h"
#include "calibration/BoardRenderer.h"
#include "core/Angles.h"
#include "io/CalibrationFile.h"
#include "io/GradeTableFile.h"
#include "servo/PtyServoSimulator.h"
#include "ui/ArmCalibrationDialog.h"
#include "ui/CalibrationWizard.h"
#include "ui/CellPanel.h"
#include "ui/CellView.h"
#include "ui/ColourTeacher.h"
#include "ui/GradingPanel.h"
#include "ui/JogPanel.h"
#include "ui/LiveView.h"
#include "ui/LogPanel.h"
#include "ui/MainWindow.h"
#include "ui/SizeHistogram.h"
#include "ui/StateBanner.h"

#include "tests/support/ServoSimProcess.h"
#include "tests/support/TestTime.h"
#include "ui/StatisticsPanel.h"

#include <QScopeGuard>

#include <QAbstractItemView>
#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QPointer>
#include <QPushButton>
#include <QRadioButton>
#include <QScrollBar>
#include <QSettings>
#include <QSignalSpy>
#include <QSlider>
#include <QSpinBox>
#include <QTabWidget>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTextBrowser>
#include <QTextEdit>
#include <QTimer>
#include <QtTest>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <memory>
#include <thread>

using namespace sorter;

using sorter::testing::scaledMs;

namespace {

struct Rig {
    std::unique_ptr<app::CellRuntime> runtime;
    std::unique_ptr<ui::MainWindow> window;

    explicit Rig(int fruits, bool autoStart = false, double timeScale = 20, double baseErrorMm = 0,
                 double baseErrorDeg = 0, const QString& cellPath = {},
                 const QString& recordsPath = {}, const QString& gradeTablePath = {}) {
        app::RuntimeOptions o;
        o.recordsPath = recordsPath;
        o.cellName = QStringLiteral("window test");
        if (!cellPath.isEmpty()) {
            const Result<CellFile> cell = loadCellFile(cellPath.toStdString(), ArmModel::paper());
            if (!cell)
                qFatal("%s", cell.error().c_str());
            o.cell = cell.value();
            o.cellPath = cellPath;
        }
        o.baseErrorMm = baseErrorMm;
        o.baseErrorDeg = baseErrorDeg;
        o.seed = 21;
        o.initialFruit = fruits;
        o.autoStart = autoStart;
        o.timeScale = timeScale;
        o.liveFps = 10;
        runtime = std::make_unique<app::CellRuntime>(o);
        window = std::make_unique<ui::MainWindow>(runtime->handles());
        window->resize(1366, 768);
        window->show();
        runtime->attach(window.get());
        if (!gradeTablePath.isEmpty()) { // as --grade-table gives it: before the cell begins
            const Result<GradeTable> t = loadGradeTable(gradeTablePath.toStdString());
            if (!t)
                qFatal("%s", t.error().c_str());
            window->applyGradeTable(gradeTablePath, t.value());
        }
        runtime->start();
    }
    ~Rig() {
        window.reset();
        runtime.reset();
    }
    template <class T> T* find(const QString& name) const {
        T* w = window->findChild<T*>(name);
        if (!w)
            qFatal("no widget %s", qPrintable(name));
        return w;
    }
    bool waitFor(const std::function<bool()>& done, int ms) {
        QElapsedTimer t;
        t.start();
        while (!done() && t.elapsed() < scaledMs(ms))
            QTest::qWait(10);
        return done();
    }
    bool armEnabled(int ms = 3000) {
        return waitFor([&] { return runtime->cell()->servoState() == ServoState::Enabled; }, ms);
    }
    // Start pressed once the arm is enabled; true once the loop has picked and is idle again
    // (the whole table sorted).
    bool sortTheTable() {
        if (!armEnabled())
            return false;
        auto* start = find<QPushButton>(QStringLiteral("startButton"));
        if (!waitFor([&] { return start->isEnabled(); }, 5000))
            return false;
        start->click();
        Cell* cell = runtime->cell();
        return waitFor([&] { return cell->loopState() == LoopState::Picking; }, 5000) &&
               waitFor([&] { return cell->loopState() == LoopState::Idle; }, 90000);
    }
};

// What Finish on the wizard's save page came to: the file read back, the path the wizard said
// it saved (empty: none), and whether it closed (it deletes itself on closing).
struct Finished {
    Result<CalibrationRecord> back;
    QString savedPath;
    bool closed = false;
};

Finished finishWizard(const Rig& rig, ui::CalibrationWizard* wiz, const QString& path) {
    QPointer<ui::CalibrationWizard> alive = wiz;
    QSignalSpy saved(wiz, &ui::CalibrationWizard::calibrationSaved);
    rig.find<QLineEdit>(QStringLiteral("savePath"))->setText(path);
    wiz->button(QWizard::FinishButton)->click();
    // The worker writes and reads back in its thread; the page says when it has.
    QPointer<QLabel> status = rig.find<QLabel>(QStringLiteral("saveStatus"));
    (void)QTest::qWaitFor(
        [&] { return !status || !status->text().startsWith(QStringLiteral("Saving")); },
        scaledMs(5000));
    QTest::qWait(50); // a close and its deletion, if they come
    return {loadCalibration(path.toStdString()),
            saved.isEmpty() ? QString() : saved.first().first().toString(),
            !alive || !alive->isVisible()};
}

} // namespace

class TestMainWindow : public QObject {
    Q_OBJECT
  private slots:
    void showsTheHardwareModel();
    void gradingSlidersRegradeTheLiveOverlay();
    void theTableColourIsCalibratedFromTheCellMenu();
    void colourClassesAreTaughtByClickingFruit();
    void gradeTableEditorRegradesTheLiveOverlay();
    void jogSliderMovesTheSimulatedJoint();
    void unreachableCartesianJogShowsTheReason();
    void eStopStopsARunningSortAndNeedsRearming();
    void startSortsTheTableAndTheStatisticsMatchTheBins();
    void aTableByColourSortsEveryRipenessAndCountsItByStage();
    void aGreyCardIsChosenByDraggingInsideIt();
    void aGradesRipenessIsEditedInTheTable();
    void wizardRunsStartToSaveAndTheFileLoads();
    void wizardCalibratesFromAFolderOfPhotographs();
    void locateTheArmMeasuresAppliesAndTheModelTabShowsIt();
    void touchOffInTheDialogLocatesTheArm();
    void cellPanelSavesACellFileTheStartWouldTake();
    void cellPanelUseNowPutsTheArmOnTheEditedCell();
    void settingsRoundTripAndDamagedEntriesFallBack();
    void aProfileSwitchesTheGrading();
    void connectionPanelSwitchesToASerialPortAndBack();
    void aTypedPtyPathConnectsEnablesAndSortsAFruit();
    void recordsTabKeepsTheLotItStartedAndSavesItsReport();
    void theBannerSaysEachStateAndWhatToDoNext();
    void quitWhileSortingAsksThenStopsTheArm();
    void aCameraThatStopsSaysForHowLongInsteadOfARate();
    void helpShowsTheOperatorsGuide();
    void reArmShowsTheFruitFromTheClawBackOnTheTable();
    void everyTabFitsA1024By600Panel();
};

void TestMainWindow::connectionPanelSwitchesToASerialPortAndBack() {
    // A real serial device: the simulated SSC-32 on a pseudo-terminal, served from a thread.
    PtyServoSimulator sim(5, SimFault::None);
    QVERIFY2(sim.open(), sim.error().c_str());
    std::thread server([&] { sim.serve(); });
    // Stopped and joined however the test leaves (a failed check returns early).
    const auto joinServer = qScopeGuard([&] {
        sim.stop();
        server.join();
    });
    {
        Rig rig(0);
        QVERIFY(rig.armEnabled());
        ui::ConnectionSettings s;
        s.serialPort = QString::fromStdString(sim.devicePath());
        rig.window->connectionPanel()->setSettings(s);
        rig.find<QPushButton>(QStringLiteral("applySources"))->click();
        QVERIFY(rig.waitFor(
            [&] { return rig.runtime->cell()->servoState() == ServoState::Connected; }, 3000));
        QVERIFY(rig.runtime->cell()->servoMessage().contains(QLatin1String("SSC32")));
        QTRY_COMPARE(rig.find<QLabel>(QStringLiteral("servoState"))->text(),
                     QStringLiteral("connected")); // the signal follows the state
        rig.find<QPushButton>(QStringLiteral("enableServos"))->click();
        QVERIFY(rig.waitFor(
            [&] { return rig.runtime->cell()->servoState() == ServoState::Enabled; }, 3000));
        // A jog goes out on the wire, once the window lets the operator jog (it learns the arm's
        // and the loop's states from queued signals, after the controller itself).
        auto* slider = rig.find<QSlider>(QStringLiteral("jogSlider0"));
        QVERIFY2(rig.waitFor([&] { return slider->isEnabled(); }, 3000),
                 qPrintable(rig.find<QLabel>(QStringLiteral("jogDisabledReason"))->text()));
        sim.clearReceived();
        slider->setValue(200);
        QVERIFY(rig.waitFor(
            [&] {
                for (const auto& r : sim.received())
                    if (r.command.rfind("#0P1722", 0) == 0) // 20 deg: 1500 + 20 x 100/9 us
                        return true;
                return false;
            },
            3000));
        // And back to the simulation.
        rig.window->connectionPanel()->setSettings(ui::ConnectionSettings{});
        rig.find<QPushButton>(QStringLiteral("applySources"))->click();
        QVERIFY(rig.waitFor(
            [&] { return rig.runtime->cell()->servoState() == ServoState::Connected; }, 3000));
        QVERIFY(rig.runtime->cell()->servoMessage().contains(QLatin1String("simulated")));
    }
}

void TestMainWindow::aProfileSwitchesTheGrading() {
    Rig rig(6);
    auto* combo = rig.find<QComboBox>(QStringLiteral("profile"));
    // The profiles are listed off the GUI thread: the list comes soon after the window.
    QVERIFY(rig.waitFor([&] { return combo->findText(QStringLiteral("tomato")) >= 0; }, 5000));
    const int orange = combo->findText(QStringLiteral("orange"));
    QVERIFY(orange >= 0);
    ui::LiveView* view = rig.window->liveView();
    QVERIFY(rig.waitFor([&] { return view->frame().detections.size() >= 6; }, 5000));
    QSignalSpy changed(rig.window.get(), &ui::MainWindow::profileChanged);
    QSignalSpy refused(rig.window.get(), &ui::MainWindow::fileRefused);
    rig.window->loadProfileFile(combo->itemData(orange).toString());
    QVERIFY(changed.wait(5000));
    QCOMPARE(rig.window->currentProfile(), QStringLiteral("orange"));
    QCOMPARE(rig.find<QComboBox>(QStringLiteral("gradingMode"))->currentIndex(), 1); // physical
    // The overlay is graded by diameter now: each detection's grade is its diameter's class.
    const GradeTable table = GradeTable::threeClass();
    QVERIFY(rig.waitFor(
        [&] {
            for (const Detection& d : view->frame().detections)
                if (d.usable() && d.grade != table.classify(d.diameterMm))
                    return false;
            return !view->frame().detections.empty();
        },
        2000));
    rig.window->loadProfileFile(QStringLiteral("/nonexistent/profile.yaml"));
    QVERIFY(refused.wait(5000));
    QVERIFY2(refused.last().at(0).toString().contains(QLatin1String("profile not loaded")),
             qPrintable(refused.last().at(0).toString()));
    QCOMPARE(rig.window->currentProfile(), QStringLiteral("orange")); // nothing changed
    QCOMPARE(changed.count(), 1);
}

void TestMainWindow::settingsRoundTripAndDamagedEntriesFallBack() {
    QTemporaryDir dir;
    QSettings s(dir.filePath(QStringLiteral("sorter.ini")), QSettings::IniFormat);
    DetectorConfig c;
    c.grading.mode = GradingMode::Physical;
    c.grading.paper = {0.052, 0.074};
    c.grading.table = GradeTable::threeClass(48.5, 61.0);
    c.colour.tableWhite = Eigen::Vector3d(0.41, 0.40, 0.37);
    c.colour.greyCardPx = cv::Rect(16, 675, 53, 52);
    app::saveGrading(s, c);
    ui::ConnectionSettings k;
    k.camera = ui::ConnectionSettings::Camera::ImageFolder;
    k.cameraPath = QStringLiteral("/srv/frames");
    k.serialPort = QStringLiteral("/dev/ttyUSB0");
    k.baudRate = 57600;
    k.controls.lock = false;
    k.controls.exposure = 156;
    k.controls.whiteBalanceK = 4600;
    app::saveConnection(s, k);
    s.sync();
    const DetectorConfig back = app::loadGrading(s, DetectorConfig{});
    QCOMPARE(back.grading.mode, GradingMode::Physical);
    QCOMPARE(back.grading.paper.gMm2, 0.052);
    QCOMPARE(back.grading.table.grades[1].minMm, 48.5);
    QCOMPARE(back.grading.table.grades[2].minMm, 61.0);
    QVERIFY(back.colour.tableWhite &&
            (*back.colour.tableWhite - *c.colour.tableWhite).norm() < 1e-9);
    QVERIFY(back.colour.greyCardPx && *back.colour.greyCardPx == *c.colour.greyCardPx);
    // No card: the key goes, and none comes back.
    c.colour.greyCardPx.reset();
    app::saveGrading(s, c);
    QVERIFY(!app::loadGrading(s, DetectorConfig{}).colour.greyCardPx);
    app::saveGrading(s, back);
    const ui::ConnectionSettings kb = app::loadConnection(s);
    QCOMPARE(int(kb.camera), int(k.camera));
    QCOMPARE(kb.cameraPath, k.cameraPath);
    QCOMPARE(kb.serialPort, k.serialPort);
    QCOMPARE(kb.baudRate, 57600);
    QVERIFY(kb.controls == k.controls); // gain stays "as found"
    QVERIFY(!kb.controls.gain);
    // A table of seven grades into three bins comes back whole: names, bounds, colours, bins.
    const Result<GradeTable> codes =
        loadGradeTable(SORTER_RESOURCES "/grades/tomato-size-codes.yaml");
    QVERIFY2(codes.ok(), codes.error().c_str());
    c.grading.table = codes.value();
    app::saveGrading(s, c);
    const DetectorConfig seven = app::loadGrading(s, DetectorConfig{});
    QCOMPARE(seven.grading.table.grades.size(), size_t(7));
    for (std::size_t i = 0; i < 7; ++i) {
        QCOMPARE(seven.grading.table.grades[i].name, codes->grades[i].name);
        QCOMPARE(seven.grading.table.grades[i].minMm, codes->grades[i].minMm);
        QCOMPARE(seven.grading.table.grades[i].maxMm, codes->grades[i].maxMm);
        QCOMPARE(seven.grading.table.grades[i].color, codes->grades[i].color);
        QCOMPARE(seven.grading.table.grades[i].bin, codes->grades[i].bin);
    }
    // A damaged table setting: the defaults, not part of it, and the reason.
    s.setValue(QStringLiteral("grading/grade_table"), QStringLiteral("name: x\ngrades: [ {"));
    QString why;
    QCOMPARE(app::loadGrading(s, DetectorConfig{}, &why).grading.table.grades.size(), size_t(3));
    QVERIFY2(why.contains(QLatin1String("grade table setting")), qPrintable(why));
    QCOMPARE(app::loadGrading(s, DetectorConfig{}).grading.mode, DetectorConfig{}.grading.mode);
    app::saveGrading(s, c);
    // G above M is not a grading: the defaults stand, nothing half-applied.
    s.setValue(QStringLiteral("grading/g_mm2"), 0.09);
    const DetectorConfig damaged = app::loadGrading(s, DetectorConfig{});
    QCOMPARE(damaged.grading.paper.gMm2, DetectorConfig{}.grading.paper.gMm2);
    QCOMPARE(damaged.grading.mode, DetectorConfig{}.grading.mode);
}

void TestMainWindow::locateTheArmMeasuresAppliesAndTheModelTabShowsIt() {
    // The simulated arm (its servos off by up to 3 deg, its base set down up to 10 mm and 3 deg
    // off the cell file's place) located with the camera from the Model tab's button: progress, a
    // row per pose, the held-out error; Apply puts it into the cell, and the Model tab says so.
    Rig rig(0, false, 20, 10, 3);
    QVERIFY(rig.armEnabled());
    auto* armLabel = rig.find<QLabel>(QStringLiteral("armCalibration"));
    QVERIFY(armLabel->text().contains(QLatin1String("not measured")));
    QVERIFY(
        rig.find<QLabel>(QStringLiteral("cameraSource"))->text().contains(QLatin1String("none")));
    rig.window->showPanel(QStringLiteral("Model"));
    rig.find<QPushButton>(QStringLiteral("locateArm"))->click();
    ui::ArmCalibrationDialog* dialog = rig.window->findChild<ui::ArmCalibrationDialog*>();
    QVERIFY(dialog && dialog->isVisible());
    const auto child = [dialog](const char* name) {
        QWidget* w = dialog->findChild<QWidget*>(QLatin1String(name));
        if (!w)
            qFatal("no widget %s", name);
        return w;
    };
    auto* apply = static_cast<QPushButton*>(child("armApply"));
    auto* status = static_cast<QLabel*>(child("armStatus"));
    static_cast<QSpinBox*>(child("armPoses"))->setValue(16);
    static_cast<QPushButton*>(child("armStart"))->click();
    QVERIFY2(!static_cast<QPushButton*>(child("armStart"))->isEnabled(),
             qPrintable(status->text()));
    QVERIFY(rig.waitFor(
        [&] { return apply->isEnabled() || status->text().contains(QLatin1String("ended")); },
        120000));
    QVERIFY2(apply->isEnabled(), qPrintable(status->text()));
    QVERIFY(dialog->report() && dialog->report()->ok());
    QCOMPARE(static_cast<QTableWidget*>(child("armPosesTable"))->rowCount(),
             int(dialog->report()->poses.size()));
    const QString summary = static_cast<QLabel*>(child("armSummary"))->text();
    QVERIFY2(summary.contains(QLatin1String("held out")), qPrintable(summary));
    // The simulation's servos are off by up to 3 deg: the fit finds zeros of that size and the
    // held-out error stays at the marker finder's level (mm).
    QVERIFY2(dialog->report()->heldOut.rmsMm < 1.0, qPrintable(summary));
    // The base where the simulation really set it down: within 1 mm (the camera holds the
    // base's height at the file's, so its x and y are what it measures).
    const auto truth = rig.runtime->cell()->simulatedBase();
    QVERIFY(truth);
    const Eigen::Vector3d found = dialog->report()->calibration->placement.baseMm;
    const Eigen::Vector3d real = truth->T_table_base.translation();
    const Eigen::Vector3d believed = rig.runtime->cell()->cellFile().T_table_base().translation();
    qInfo("base: believed %.2f mm off, found %.2f mm off the truth",
          (believed - real).head<2>().norm(), (found - real).head<2>().norm());
    QVERIFY((believed - real).head<2>().norm() > 1.0); // the run had something to find
    QVERIFY2((found - real).head<2>().norm() < 1.0, qPrintable(summary));
    if (const QByteArray dir = qgetenv("SORTER_SCREENSHOTS"); !dir.isEmpty())
        dialog->grab().save(QString::fromLocal8Bit(dir) + QStringLiteral("/locate-arm.png"));
    apply->click();
    QTRY_VERIFY2(armLabel->text().contains(QLatin1String("by camera")),
                 qPrintable(armLabel->text()));
    QVERIFY(!apply->isEnabled());
}

void TestMainWindow::touchOffInTheDialogLocatesTheArm() {
    // Touch-off as an operator does it, in the dialog: for each mark, the arm jogged until its
    // real tip is on the mark (the simulation's truth plays the operator's eye: its base and its
    // servos' errors), Touched, then Solve and Apply, which also writes the cell file in use.
    QTemporaryDir cellDir;
    const QString cellPath = cellDir.filePath(QStringLiteral("cell.yaml"));
    QCOMPARE(saveCellFile(CellFile::defaults(ArmModel::paper()), cellPath.toStdString()),
             std::string());
    Rig rig(0, false, 20, 0, 0, cellPath);
    QVERIFY(rig.armEnabled());
    Cell* cell = rig.runtime->cell();
    QVERIFY(rig.waitFor([&] { return cell->loopState() == LoopState::Idle; }, 10000));
    ui::ArmCalibrationDialog* dialog = rig.window->openArmCalibration();
    QVERIFY(dialog);
    const auto child = [dialog](const char* name) {
        QWidget* w = dialog->findChild<QWidget*>(QLatin1String(name));
        if (!w)
            qFatal("no widget %s", name);
        return w;
    };
    static_cast<QTabWidget*>(child("armMethods"))->setCurrentIndex(1);
    const auto errors = cell->servoErrorsDeg();
    const auto base = cell->simulatedBase();
    QVERIFY(errors && base);
    auto* solve = static_cast<QPushButton*>(child("touchSolve"));
    const double pitches[] = {-90, -70, -55};
    int touched = 0;
    for (int i = 0; i < int(dialog->marks().size()); ++i) {
        const auto q =
            jointsTouching(cell->config().arm, cell->cellFile(), base->T_table_base, *errors,
                           dialog->marks()[std::size_t(i)].tableMm, pitches[i % 3]);
        if (!q)
            continue;
        QMetaObject::invokeMethod(cell, [cell, q] { cell->jog(ServoAngles{*q, 0}); });
        QVERIFY2(rig.waitFor(
                     [&] {
                         return dialog->lastPose().known &&
                                (dialog->lastPose().angles.jointsRad - *q).norm() < 1e-9;
                     },
                     10000),
                 qPrintable(QStringLiteral("mark %1 not reached").arg(i)));
        dialog->selectMark(i);
        static_cast<QPushButton*>(child("touchTouched"))->click();
        ++touched;
        QCOMPARE(solve->isEnabled(), touched >= 4);
    }
    QVERIFY(touched >= 8);
    solve->click();
    QVERIFY(dialog->report() && dialog->report()->ok());
    QCOMPARE(dialog->report()->input.method, ArmCalibrationMethod::Touch);
    // Tips placed exactly (to the pulses' 1 us): held out well under the 2 mm the issue asks of
    // points placed to 0.5 mm.
    QVERIFY2(dialog->report()->heldOut.rmsMm < 1.0,
             qPrintable(static_cast<QLabel*>(child("armSummary"))->text()));
    QVERIFY(static_cast<QLabel*>(child("armSummary"))->text().contains(QLatin1String("points")));
    if (const QByteArray dir = qgetenv("SORTER_SCREENSHOTS"); !dir.isEmpty())
        dialog->grab().save(QString::fromLocal8Bit(dir) + QStringLiteral("/touch-off.png"));
    static_cast<QPushButton*>(child("armApply"))->click();
    QTRY_VERIFY(rig.find<QLabel>(QStringLiteral("armCalibration"))
                    ->text()
                    .contains(QLatin1String("by touch")));
    // Written, in the Cell's file thread: the file reads back with the record and the new base.
    QTRY_VERIFY2(
        static_cast<QLabel*>(child("armStatus"))->text().contains(QLatin1String("written to")),
        qPrintable(static_cast<QLabel*>(child("armStatus"))->text()));
    const Result<CellFile> back = loadCellFile(cellPath.toStdString(), ArmModel::paper());
    QVERIFY2(back.ok(), back.error().c_str());
    QVERIFY(back->armCalibration && back->armCalibration->method == "touch");
    QVERIFY(std::abs(angleDiff(degToRad(back->baseYawDeg),
                               dialog->report()->calibration->placement.yawRad)) < 1e-6);
}

void TestMainWindow::wizardRunsStartToSaveAndTheFileLoads() {
    Rig rig(0);
    ui::CalibrationWizard* wiz = rig.window->openCalibrationWizard();
    QVERIFY(wiz);
    wiz->setFrameIntervalMs(20);
    QCOMPARE(wiz->currentId(), int(ui::CalibrationWizard::BoardPage));
    wiz->next();
    QCOMPARE(wiz->currentId(), int(ui::CalibrationWizard::CapturePage));
    // Next waits for as many views as the guidance asks for, which says so in sentences.
    auto* guidance = rig.find<QLabel>(QStringLiteral("captureGuidance"));
    QVERIFY(rig.waitFor([&] { return wiz->capturedViews() >= 3; }, 60000));
    if (wiz->capturedViews() < 10) {
        QVERIFY(!wiz->button(QWizard::NextButton)->isEnabled());
        QVERIFY2(guidance->text().contains(QLatin1String("Capture more views: ")) &&
                     guidance->text().endsWith(QLatin1Char('.')),
                 qPrintable(guidance->text()));
    }
    // Auto-capture fills up as the rendered board moves from pose to pose, over the whole image.
    QVERIFY(rig.waitFor([&] { return wiz->capturedViews() >= 12; }, 120000));
    QVERIFY(wiz->button(QWizard::NextButton)->isEnabled());
    QVERIFY2(!guidance->text().contains(QLatin1String("corners of the image")),
             qPrintable(guidance->text()));
    wiz->next();
    QCOMPARE(wiz->currentId(), int(ui::CalibrationWizard::CalibratePage));
    // It calibrates on arrival, off the GUI thread: this thread goes on.
    QVERIFY(wiz->busy());
    QVERIFY(!wiz->button(QWizard::NextButton)->isEnabled()); // not calibrated yet
    QVERIFY(rig.waitFor([&] { return wiz->result().has_value() && !wiz->busy(); }, 120000));
    const CameraModel truth = rig.runtime->handles().camera;
    // The synthetic views are rendered through the true camera: the focal length comes back to
    // well within 1 % (the issue-4 figures are 0.06 px at 4000 x 3000 from 20 views).
    QVERIFY2(std::abs(wiz->result()->fx - truth.fx) < 0.01 * truth.fx,
             qPrintable(QString::number(wiz->result()->fx)));
    wiz->next();
    QCOMPARE(wiz->currentId(), int(ui::CalibrationWizard::ResultsPage));
    QVERIFY(rig.find<QLabel>(QStringLiteral("intrinsics"))->text().contains(QLatin1String("fc =")));
    // The uncertainty map drawn, its worst value in the verdict.
    QVERIFY(!rig.find<QLabel>(QStringLiteral("uncertaintyMap"))->pixmap().isNull());
    QVERIFY(rig.find<QLabel>(QStringLiteral("verdict"))
                ->text()
                .contains(QLatin1String("Projection uncertainty: at worst")));
    wiz->next();
    QCOMPARE(wiz->currentId(), int(ui::CalibrationWizard::TablePage));
    // Not blank: the last view, and what to do.
    QVERIFY(!rig.find<QLabel>(QStringLiteral("tableImage"))->pixmap().isNull());
    QVERIFY2(rig.find<QLabel>(QStringLiteral("tableStatus"))
                 ->text()
                 .startsWith(QLatin1String("Lay the board flat")),
             qPrintable(rig.find<QLabel>(QStringLiteral("tableStatus"))->text()));
    rig.find<QPushButton>(QStringLiteral("findTable"))->click();
    // The worker lays the simulated board on the table and finds it, in its thread.
    QTRY_VERIFY2(wiz->tablePose().has_value(),
                 qPrintable(rig.find<QLabel>(QStringLiteral("tableStatus"))->text()));
    QVERIFY(std::abs(wiz->tablePose()->cameraHeightMm - truth.heightAboveTableMm()) < 10);
    QVERIFY(rig.find<QLabel>(QStringLiteral("tableStatus"))
                ->text()
                .contains(QLatin1String(" mm at worst")));
    wiz->next();
    QCOMPARE(wiz->currentId(), int(ui::CalibrationWizard::SavePage));
    QVERIFY(rig.find<QPushButton>(QStringLiteral("saveBrowse"))->isVisible());
    QVERIFY(wiz->button(QWizard::BackButton)->isVisible()); // a way back from the last page
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("calib.yaml"));
    // A folder where the file should be: refused with the reason, and the wizard stays.
    const Finished refused = finishWizard(rig, wiz, dir.path());
    QVERIFY(!refused.back.ok());
    QVERIFY(!refused.closed);
    QVERIFY(refused.savedPath.isEmpty());
    QVERIFY2(rig.find<QLabel>(QStringLiteral("saveStatus"))->text().startsWith("Not saved"),
             qPrintable(rig.find<QLabel>(QStringLiteral("saveStatus"))->text()));
    const double fx = wiz->result()->fx;
    const Finished done = finishWizard(rig, wiz, path); // the wizard goes on closing
    QCOMPARE(done.savedPath, path);
    QVERIFY(done.closed); // saved and read back: Finish closed it
    const Result<CalibrationRecord>& back = done.back;
    QVERIFY2(back.ok(), back.error().c_str());
    QVERIFY(back->hasTablePose);
    QCOMPARE(back->imageWidth, truth.imageWidth);
    QVERIFY(std::abs(back->fx - fx) < 1e-6);
    // The window applies it to detection at once (read back off the GUI thread).
    QVERIFY(rig.waitFor(
        [&] { return rig.window->logPanel()->text().contains(QLatin1String("applied")); }, 5000));
}

void TestMainWindow::wizardCalibratesFromAFolderOfPhotographs() {
    // A camera other than the simulation's: the wizard reads what the Connection panel chose, here
    // a folder of photographs of a board (rendered through a known camera, one unreadable file
    // among them), and calibrates from them.
    QTemporaryDir photos;
    const CameraModel truth = CameraModel::paper().scaledTo(800, 600);
    const BoardSpec board; // the wizard's default board, 9 x 6 corners of 25 mm
    const std::vector<BoardView> poses = randomBoardViews(truth, board, 14, 3);
    for (std::size_t i = 0; i < poses.size(); ++i) {
        cv::Mat colour; // as a camera saves them
        cv::cvtColor(renderBoard(truth, board, poses[i]), colour, cv::COLOR_GRAY2BGR);
        const QString name = QStringLiteral("board-%1.png").arg(i, 2, 10, QLatin1Char('0'));
        QVERIFY(cv::imwrite(photos.filePath(name).toStdString(), colour));
    }
    {
        QFile broken(photos.filePath(QStringLiteral("board-07b.png")));
        QVERIFY(broken.open(QIODevice::WriteOnly));
        broken.write("not a PNG at all");
    }
    Rig rig(0, false);
    ui::ConnectionSettings s;
    s.camera = ui::ConnectionSettings::Camera::ImageFolder;
    s.cameraPath = photos.path();
    QCOMPARE(rig.runtime->apply(s), QString());
    ui::CalibrationWizard* wiz = rig.window->openCalibrationWizard();
    QVERIFY(wiz);
    QVERIFY2(rig.find<QLabel>(QStringLiteral("wizardSource"))->text().contains(photos.path()),
             qPrintable(rig.find<QLabel>(QStringLiteral("wizardSource"))->text()));
    wiz->setFrameIntervalMs(20);
    wiz->next();
    QCOMPARE(wiz->currentId(), int(ui::CalibrationWizard::CapturePage));
    // Every photograph is a still view; each distinct one that adds coverage is captured once,
    // however often the folder plays round.
    QVERIFY2(rig.waitFor([&] { return wiz->capturedViews() >= 10; }, 60000),
             qPrintable(QStringLiteral("%1 views: %2 / %3")
                            .arg(wiz->capturedViews())
                            .arg(wiz->findChild<QLabel*>(QStringLiteral("captureGuidance"))->text(),
                                 wiz->findChild<QLabel*>(QStringLiteral("captureLive"))->text())));
    QTest::qWait(1500); // several rounds of the folder
    QVERIFY2(wiz->capturedViews() <= int(poses.size()),
             qPrintable(QString::number(wiz->capturedViews())));
    wiz->next(); // calibrates on arrival
    QVERIFY(rig.waitFor([&] { return wiz->result().has_value() && !wiz->busy(); }, 60000));
    QCOMPARE(wiz->result()->imageSize, cv::Size(800, 600)); // the photographs' size
    QVERIFY2(std::abs(wiz->result()->fx - truth.fx) < 0.01 * truth.fx,
             qPrintable(QString::number(wiz->result()->fx)));
    wiz->next(); // results
    wiz->next();
    QCOMPARE(wiz->currentId(), int(ui::CalibrationWizard::TablePage));
    wiz->next(); // the table pose is optional
    QCOMPARE(wiz->currentId(), int(ui::CalibrationWizard::SavePage));
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("calib.yaml"));
    const Finished done = finishWizard(rig, wiz, path); // the wizard goes on closing
    QCOMPARE(done.savedPath, path);
    const Result<CalibrationRecord>& back = done.back;
    QVERIFY2(back.ok(), back.error().c_str());
    QVERIFY(!back->hasTablePose);
    QCOMPARE(back->imageWidth, 800);
    // Back to the synthetic camera under way: refused with the reason, and nothing changes (the
    // controller stays, the wizard keeps the folder).
    QSignalSpy replaced(rig.runtime->cell(), &Cell::controllerReplaced);
    ui::ConnectionSettings simulated;
    simulated.serialPort = QStringLiteral("/dev/ttyUSB7"); // not even tried
    const QString refused = rig.runtime->apply(simulated);
    QVERIFY2(refused.contains(QLatin1String("new start")), qPrintable(refused));
    QTest::qWait(100);
    QCOMPARE(replaced.count(), 0);
    QString why;
    auto* worker = rig.runtime->cell()->newCalibrationWorker(&why);
    QVERIFY(worker);
    QVERIFY2(worker->sourceDescription().contains(photos.path()),
             qPrintable(worker->sourceDescription()));
    worker->deleteLater();
}

void TestMainWindow::cellPanelSavesACellFileTheStartWouldTake() {
    Rig rig(0);
    QVERIFY(rig.window->showPanel(QStringLiteral("cell")));
    auto* panel = rig.window->findChild<ui::CellPanel*>(QStringLiteral("cellPanel"));
    QVERIFY(panel);
    QTemporaryDir dir;
    // A moved bin is saved; what nobody touched is saved as it was, to the last digit (the
    // boxes show 3 decimals of 11.111111 us/deg and 1 of the waiting pose's 80.214 deg).
    rig.find<QDoubleSpinBox>(QStringLiteral("cellBin1_0"))->setValue(105.5);
    const QString path = dir.filePath(QStringLiteral("cell.yaml"));
    QSignalSpy saved(rig.window.get(), &ui::MainWindow::cellFileSaved);
    QCOMPARE(panel->saveTo(path), QString());
    QCOMPARE(saved.count(), 1);
    const Result<CellFile> back = loadCellFile(path.toStdString(), ArmModel::paper());
    QVERIFY2(back.ok(), back.error().c_str());
    const CellFile defaults = CellFile::defaults(ArmModel::paper());
    QCOMPARE(back->pick.binsMm[1].x(), 105.5);
    QCOMPARE(back->pick.binsMm[0].x(), defaults.pick.binsMm[0].x());
    QCOMPARE(back->map.servos[2].usPerDeg, defaults.map.servos[2].usPerDeg);
    QVERIFY(std::abs(back->pick.waitPose[1] - defaults.pick.waitPose[1]) < 1e-12);
    // A servo map a start would refuse (the pulse range upside down) is not written.
    rig.find<QDoubleSpinBox>(QStringLiteral("cellServo0_2"))->setValue(2550);
    const QString bad = dir.filePath(QStringLiteral("bad.yaml"));
    const QString why = panel->saveTo(bad);
    QVERIFY2(why.startsWith(QLatin1String("Not saved")), qPrintable(why));
    QVERIFY(!QFile::exists(bad));
    QCOMPARE(saved.count(), 1);
    QCOMPARE(panel->status(), why);
    // Exact also for values a box cannot show as they are: a rounding tie at its decimals, more
    // digits than it has, beyond its range (clamped when shown).
    CellFile odd = defaults;
    odd.pick.binsMm[0].y() = -125.05;
    odd.map.servos[3].pulseAtZeroUs = 1487.25;
    odd.pick.approachAboveMm = 1234.5; // the box stops at 1000
    odd.pick.waitPose[2] = -1.2000000000000002;
    ui::CellPanel oddPanel(ArmModel::paper(), odd, QString());
    const CellFile same = oddPanel.edited();
    QCOMPARE(same.pick.binsMm[0].y(), -125.05);
    QCOMPARE(same.map.servos[3].pulseAtZeroUs, 1487.25);
    QCOMPARE(same.pick.approachAboveMm, 1234.5);
    QCOMPARE(same.pick.waitPose[2], -1.2000000000000002);
    // Revert brings back the cell in use.
    rig.find<QPushButton>(QStringLiteral("cellRevert"))->click();
    QCOMPARE(rig.find<QDoubleSpinBox>(QStringLiteral("cellServo0_2"))->value(),
             defaults.map.servos[0].minPulseUs);
    QCOMPARE(rig.find<QDoubleSpinBox>(QStringLiteral("cellBin1_0"))->value(),
             defaults.pick.binsMm[1].x());
}

void TestMainWindow::cellPanelUseNowPutsTheArmOnTheEditedCell() {
    {
        // Refused while sorting: nothing changes.
        Rig rig(6, true);
        QVERIFY(
            rig.waitFor([&] { return rig.window->liveView()->frame().targetIndex >= 0; }, 5000));
        QSignalSpy replaced(rig.runtime->cell(), &Cell::controllerReplaced);
        rig.find<QDoubleSpinBox>(QStringLiteral("cellServo0_0"))->setValue(1600);
        rig.find<QPushButton>(QStringLiteral("cellUseNow"))->click();
        auto* panel = rig.find<ui::CellPanel>(QStringLiteral("cellPanel"));
        QVERIFY2(panel->status().contains(QLatin1String("stop sorting first")),
                 qPrintable(panel->status()));
        QTest::qWait(200);
        QCOMPARE(replaced.count(), 0);
    }
    Rig rig(0);
    QVERIFY(rig.armEnabled());
    auto* slider = rig.find<QSlider>(QStringLiteral("jogSlider0"));
    QTRY_VERIFY(slider->isEnabled());
    slider->setValue(800); // the base at 80 deg, beyond the limit about to be set
    // The base's pulse at zero 1500 -> 1600 us, its upper limit 90 -> 60 deg; the base itself
    // 10 mm further along the table's x.
    rig.find<QDoubleSpinBox>(QStringLiteral("cellServo0_0"))->setValue(1600);
    rig.find<QDoubleSpinBox>(QStringLiteral("cellServo0_5"))->setValue(60);
    auto* baseX = rig.find<QDoubleSpinBox>(QStringLiteral("cellBaseX"));
    Cell* cell = rig.runtime->cell();
    const double x0 = cell->simulatedLayout()->T_table_base.translation().x();
    baseX->setValue(baseX->value() + 10);
    QSignalSpy replaced(cell, &Cell::controllerReplaced);
    QVERIFY(rig.waitFor([&] { return cell->simulatedPulses()[0] == 2389; }, 3000)); // 80 deg
    auto* jog = rig.find<ui::JogPanel>(QStringLiteral("jogPanel"));
    QSignalSpy jogs(jog, &ui::JogPanel::jogRequested);
    rig.find<QPushButton>(QStringLiteral("cellUseNow"))->click();
    // A new controller, on the new servo map; the cell believes the base moved, while the
    // simulated arm stands where it was set down (a file does not move hardware).
    QVERIFY(rig.waitFor([&] { return replaced.count() == 1; }, 3000));
    QCOMPARE(replaced.front().front().toBool(), true); // the simulation still
    auto* panel = rig.find<ui::CellPanel>(QStringLiteral("cellPanel"));
    QVERIFY2(panel->status().contains(QLatin1String("In use now")), qPrintable(panel->status()));
    QCOMPARE(cell->config().layout.T_table_base.translation().x(), x0 + 10);
    QCOMPARE(cell->simulatedLayout()->T_table_base.translation().x(), x0);
    QCOMPARE(slider->maximum(), 600);
    QCOMPARE(jogs.count(), 0); // the slider clamped to the new limit moves nothing by itself
    // The same simulated arm: the new controller holds the pulses the old one left.
    QCOMPARE(cell->simulatedPulses()[0], 2389);
    QVERIFY(rig.waitFor([&] { return rig.runtime->cell()->servoState() == ServoState::Connected; },
                        3000));
    // Enabled again by the operator, a jog of the base to 10 deg puts out 1600 + 10 x 11.11 us.
    rig.find<QPushButton>(QStringLiteral("enableServos"))->click();
    QVERIFY(rig.armEnabled());
    QTRY_VERIFY(slider->isEnabled());
    slider->setValue(100);
    QVERIFY(cell->simulatedController());
    // Pulses are whole microseconds: 1711.1 goes out as 1711.
    QVERIFY(rig.waitFor([&] { return cell->simulatedPulses()[0] == 1711; }, 3000));
    // And the pose shown is read through the new map too (the old one would say 19.0 deg).
    auto* pose = rig.find<QLabel>(QStringLiteral("armPose"));
    QVERIFY2(rig.waitFor([&] { return pose->text().contains(QLatin1String("q = (10.0,")); }, 3000),
             qPrintable(pose->text()));
}

void TestMainWindow::showsTheHardwareModel() {
    Rig rig(0);
    auto* table = rig.find<QTableWidget>(QStringLiteral("dhTable"));
    QCOMPARE(table->rowCount(), 4);
    QCOMPARE(table->item(2, 0)->text(), QStringLiteral("91.92"));
    QCOMPARE(table->item(0, 1)->text(), QStringLiteral("95.00"));
    QCOMPARE(table->item(1, 4)->text(), QStringLiteral("-90.0"));
}

void TestMainWindow::theTableColourIsCalibratedFromTheCellMenu() {
    Rig rig(4);
    ui::LiveView* view = rig.window->liveView();
    QVERIFY(rig.waitFor([&] { return view->frame().detections.size() >= 4; }, 5000));
    QVERIFY(!rig.runtime->cell()->config().detector.colour.tableWhite);
    QMenu* cell = rig.window->menuBar()->actions().value(1)->menu(); // Cell
    QVERIFY(cell);
    QAction* calibrate = nullptr;
    for (QAction* a : cell->actions())
        if (a->text() == QLatin1String("Calibrate the table's colour"))
            calibrate = a;
    QVERIFY(calibrate);
    calibrate->trigger();
    // Read off the frame by the loop, kept with the cell's grading: the simulated table is a
    // warm grey (its blue 10 levels below its red at about 170: 1.14 in linear light), red the
    // strongest.
    QVERIFY(rig.waitFor(
        [&] { return rig.runtime->cell()->config().detector.colour.tableWhite.has_value(); },
        5000));
    const Eigen::Vector3d w = *rig.runtime->cell()->config().detector.colour.tableWhite;
    QVERIFY2(w.minCoeff() > 0.2 && w.maxCoeff() < 1.0 && w.x() > w.y() && w.y() > w.z() &&
                 w.x() / w.z() < 1.2,
             qPrintable(QStringLiteral("%1 %2 %3").arg(w.x()).arg(w.y()).arg(w.z())));
}

void TestMainWindow::colourClassesAreTaughtByClickingFruit() {
    // The simulated tomatoes are all red (about 37 deg): three labelled pink and one red by
    // clicks, the red | pink bound is fitted between their hues, away from the default, and
    // applied to the cell's grading.
    Rig rig(4);
    ui::LiveView* view = rig.window->liveView();
    QVERIFY(rig.waitFor([&] { return view->frame().detections.size() >= 4; }, 5000));
    rig.window->showPanel(QStringLiteral("grading"));
    auto* teach = rig.find<QPushButton>(QStringLiteral("teachByClicking"));
    auto* cls = rig.find<QComboBox>(QStringLiteral("teachClass"));
    // A click on fruit i: at a widget point the view puts over it.
    auto clickFruit = [&](int i) {
        for (int y = 0; y < view->height(); y += 3)
            for (int x = 0; x < view->width(); x += 3)
                if (view->detectionAt(QPointF(x, y)) == i) {
                    QTest::mouseClick(view, Qt::LeftButton, {}, QPoint(x, y));
                    return true;
                }
        return false;
    };
    // Clicks while not teaching label nothing.
    QVERIFY(clickFruit(0));
    auto* teacher = rig.window->findChild<ui::ColourTeacher*>(QStringLiteral("colourTeacher"));
    QVERIFY(teacher);
    QCOMPARE(teacher->samples().size(), std::size_t(0));
    teach->setChecked(true);
    cls->setCurrentIndex(kClassPink);
    for (int i = 0; i < 3; ++i)
        QVERIFY(clickFruit(i));
    QCOMPARE(teacher->samples().size(), std::size_t(3));
    for (const ColourSample& s : teacher->samples())
        QCOMPARE(s.colourClass, int(kClassPink));
    // No red sample: the red | pink bound cannot be fitted and stays; label one red fruit red.
    cls->setCurrentIndex(kClassRed);
    QVERIFY(clickFruit(3));
    const auto fitted = teacher->fitted();
    QVERIFY(fitted[0] != ColourConfig{}.hueBoundsDeg[0]);
    rig.find<QPushButton>(QStringLiteral("applyColourBounds"))->click();
    QVERIFY(rig.waitFor(
        [&] { return rig.runtime->cell()->config().detector.colour.hueBoundsDeg == fitted; },
        2000));
}

void TestMainWindow::gradingSlidersRegradeTheLiveOverlay() {
    Rig rig(6);
    ui::LiveView* view = rig.window->liveView();
    QVERIFY(rig.waitFor([&] { return view->frame().detections.size() >= 6; }, 5000));
    auto grades = [&] {
        std::vector<int> g;
        for (const Detection& d : view->frame().detections)
            g.push_back(d.grade);
        return g;
    };
    const std::vector<int> before = grades();
    QVERIFY(std::count(before.begin(), before.end(), 0) < int(before.size())); // not all small
    // Sets the sliders in this order and waits for every live detection to take `grade`.
    auto slideAndWait = [&](const char* first, int firstValue, const char* second, int secondValue,
                            int grade) {
        rig.find<QSlider>(QLatin1String(first))->setValue(firstValue);
        rig.find<QSlider>(QLatin1String(second))->setValue(secondValue);
        return rig.waitFor(
            [&] {
                const std::vector<int> g = grades();
                return !g.empty() &&
                       std::all_of(g.begin(), g.end(), [&](int x) { return x == grade; });
            },
            2000);
    };
    // M to its top, then G above every fruit's area: everything becomes small (red).
    QVERIFY(slideAndWait("highSlider", 1500, "lowSlider", 1400, 0));
    for (const Detection& d : view->frame().detections)
        QCOMPARE(d.color, kSmallColor);
    // And G down below every fruit, M too: everything large (blue).
    QVERIFY(slideAndWait("lowSlider", 200, "highSlider", 210, 2));
    // G above M is refused, said, and not drawn; the next valid G takes the words away.
    auto* panel = rig.find<ui::GradingPanel>(QStringLiteral("gradingPanel"));
    auto* note = rig.find<QLabel>(QStringLiteral("gradingNote"));
    const auto inUse = panel->config().grading.paper;
    auto drawn = [&] {
        const auto& t = panel->histogram()->thresholds();
        return t.size() == 2 ? std::pair{t[0].at, t[1].at} : std::pair{-1.0, -1.0};
    };
    // In mm, as the diameters G and M mean on the axis at the camera's 712 mm.
    const CameraModel cam = CameraModel::paper();
    const double f = cam.fx * cam.pixelPitchXMm;
    auto mm = [&](double areaMm2) { return sphereDiameterForSensorAreaMm(areaMm2, f, 712.0); };
    const auto inUseDrawn = drawn();
    QVERIFY(std::abs(inUseDrawn.first - mm(inUse.gMm2)) < 0.01);
    QVERIFY(std::abs(inUseDrawn.second - mm(inUse.mMm2)) < 0.01);
    QVERIFY2(panel->histogram()->axisTitle().contains(QLatin1String("at 712 mm")),
             qPrintable(panel->histogram()->axisTitle()));
    rig.find<QSlider>(QStringLiteral("lowSlider"))->setValue(800);
    QVERIFY2(note->text().startsWith(QLatin1String("Not applied: G must stay below M")),
             qPrintable(note->text()));
    QCOMPARE(panel->config().grading.paper.gMm2, inUse.gMm2);
    QCOMPARE(drawn(), inUseDrawn);
    rig.find<QSlider>(QStringLiteral("lowSlider"))->setValue(205); // below M (210): valid
    QVERIFY2(!note->text().contains(QLatin1String("Not applied")), qPrintable(note->text()));
    QVERIFY(panel->config().grading.paper.gMm2 > inUse.gMm2);
    QVERIFY(std::abs(drawn().first - mm(panel->config().grading.paper.gMm2)) < 0.01);
    QCOMPARE(drawn().second, inUseDrawn.second);
}

void TestMainWindow::gradeTableEditorRegradesTheLiveOverlay() {
    Rig rig(6);
    ui::LiveView* view = rig.window->liveView();
    QVERIFY(rig.waitFor([&] { return view->frame().detections.size() >= 6; }, 5000));
    const QString codesPath = QStringLiteral(SORTER_RESOURCES "/grades/tomato-size-codes.yaml");
    const Result<GradeTable> codes = loadGradeTable(codesPath.toStdString());
    QVERIFY2(codes.ok(), codes.error().c_str());
    // Every live detection carries the grade `table` gives its diameter.
    auto gradedBy = [&](const GradeTable& table) {
        return rig.waitFor(
            [&] {
                const auto& found = view->frame().detections;
                return !found.empty() &&
                       std::all_of(found.begin(), found.end(), [&](const Detection& d) {
                           return !d.usable() || d.grade == table.classify(d.diameterMm);
                       });
            },
            2000);
    };
    QSignalSpy refused(rig.window.get(), &ui::MainWindow::fileRefused);
    QSignalSpy applied(rig.window.get(), &ui::MainWindow::gradeTableApplied);
    rig.window->loadGradeTableFile(QStringLiteral("/nonexistent/grades.yaml"));
    QVERIFY(refused.wait(5000));
    QVERIFY(rig.window->gradingProblem().contains(QLatin1String("cannot open")));
    rig.window->loadGradeTableFile(codesPath);
    QVERIFY(applied.wait(5000));
    QCOMPARE(rig.find<QComboBox>(QStringLiteral("gradingMode"))->currentIndex(), 1); // physical
    auto* table = rig.find<QTableWidget>(QStringLiteral("gradeTable"));
    QCOMPARE(table->rowCount(), 7);
    QVERIFY(gradedBy(codes.value()));
    // The histogram: bars in their grade's colour, grey outside every grade, ticks on whole
    // multiples of 5 mm (each label the value it stands at).
    {
        auto* grading = rig.find<ui::GradingPanel>(QStringLiteral("gradingPanel"));
        const ui::SizeHistogram* h = grading->histogram();
        for (const Grade& g : codes->grades) {
            const double mid = std::isfinite(g.maxMm) ? 0.5 * (g.minMm + g.maxMm) : g.minMm + 1;
            QCOMPARE(h->barColorAt(mid), QColor(g.color.r, g.color.g, g.color.b));
        }
        QCOMPARE(h->barColorAt(codes->grades.front().minMm - 1), QColor(150, 150, 150));
        QCOMPARE(std::fmod(h->tickStepMm(), 5.0), 0.0);
        QCOMPARE(h->axisTitle(), QStringLiteral("diameter (mm)"));
        // Of the skin's hue: the colour classes' bands and their three bounds; back again.
        auto* measure = rig.find<QComboBox>(QStringLiteral("histogramMeasure"));
        measure->setCurrentIndex(1);
        QCOMPARE(h->measure(), ui::SizeHistogram::Measure::Hue);
        QCOMPARE(h->thresholds().size(), std::size_t(3));
        const std::array<double, 3> bounds = ColourConfig{}.hueBoundsDeg;
        for (std::size_t k = 0; k < 3; ++k)
            QCOMPARE(h->thresholds()[k].at, bounds[k]);
        QVERIFY(h->barColorAt(37) != h->barColorAt(58)); // red and pink bars apart
        QVERIFY(h->axisTitle().contains(QLatin1String("hue")));
        measure->setCurrentIndex(0);
        QCOMPARE(h->axisTitle(), QStringLiteral("diameter (mm)"));
    }
    // The fruit of this seed's table lie between 43 and 68 mm: some in code 4 (57 - 67 mm).
    auto count = [&](const GradeTable& t, const char* name) {
        int n = 0;
        for (const Detection& d : view->frame().detections)
            n += d.usable() && d.grade >= 0 && t.grades[std::size_t(d.grade)].name == name;
        return n;
    };
    const int code4 = count(codes.value(), "code 4");
    QVERIFY(code4 > 0);

    // The boundary slider moves code 4's lower bound, and code 5's upper bound with it: up to
    // 67.5 mm, above every fruit, code 4 is empty and code 5 holds what it had.
    table->selectRow(3);
    QVERIFY(rig.find<QLabel>(QStringLiteral("gradeTableTitle"))->text().contains("7 grades"));
    rig.find<QSlider>(QStringLiteral("boundarySlider"))->setValue(2 * 66);
    GradeTable moved = codes.value();
    moved.grades[2].maxMm = moved.grades[3].minMm = 66.0;
    QCOMPARE(rig.window->gradingProblem(), QString());
    QVERIFY(gradedBy(moved));
    QVERIFY(count(moved, "code 4") < code4); // fruit from 57 to 66 mm changed grade
    QCOMPARE(rig.find<QDoubleSpinBox>(QStringLiteral("gradeTo2"))->value(), 66.0);
    QCOMPARE(rig.find<QDoubleSpinBox>(QStringLiteral("gradeFrom3"))->value(), 66.0);

    // An edit that breaks the table is shown and not applied: code 4 from above its own end
    // (code 5 follows the shared bound, as it does back down below).
    rig.find<QDoubleSpinBox>(QStringLiteral("gradeFrom3"))->setValue(70.0);
    QCOMPARE(rig.find<QDoubleSpinBox>(QStringLiteral("gradeTo2"))->value(), 70.0);
    QVERIFY2(
        rig.window->gradingProblem().contains(QLatin1String("'code 4': From must be below To")),
        qPrintable(rig.window->gradingProblem()));
    QVERIFY(rig.find<QLabel>(QStringLiteral("gradingNote"))->text().startsWith("Not applied"));
    auto* panel = rig.find<ui::GradingPanel>(QStringLiteral("gradingPanel"));
    QCOMPARE(panel->config().grading.table.grades[3].minMm,
             66.0); // the table in use is the last valid
    rig.find<QDoubleSpinBox>(QStringLiteral("gradeFrom3"))->setValue(57.0);
    moved.grades[2].maxMm = moved.grades[3].minMm = 57.0; // the shared bound moved back too
    QCOMPARE(rig.window->gradingProblem(), QString());
    QVERIFY(gradedBy(moved));
    QCOMPARE(count(moved, "code 4"), code4);

    // A grade's bin: code 4 to bin 3. The statistics say which grades each bin takes.
    rig.find<QSpinBox>(QStringLiteral("gradeBin3"))->setValue(3);
    QCOMPARE(panel->config().grading.table.grades[3].bin, 2);
    auto* legend = rig.find<QLabel>(QStringLiteral("statisticsBins"));
    QVERIFY2(legend->text().contains(QLatin1String("bin 2 takes code 5;")),
             qPrintable(legend->text()));
    QVERIFY2(legend->text().contains(QLatin1String("bin 3 takes code 4, code 3, code 2, code 1")),
             qPrintable(legend->text()));
    // A renamed grade is applied (the overlay's labels and the statistics take the table's
    // names).
    table->item(3, 0)->setText(QStringLiteral("code four"));
    QCOMPARE(panel->config().grading.table.grades[3].name, std::string("code four"));
    QVERIFY(legend->text().contains(QLatin1String("bin 3 takes code four")));
    // Add a grade above the last, then take it away.
    rig.find<QPushButton>(QStringLiteral("addGrade"))->click();
    QCOMPARE(table->rowCount(), 8);
    QCOMPARE(rig.window->gradingProblem(), QString());
    QCOMPARE(panel->config().grading.table.grades.size(), size_t(8));
    QCOMPARE(panel->config().grading.table.grades[6].maxMm,
             112.0); // code 1 now ends where it begins
    // Only the last grade may be open above ("no limit" is 0 in its To box).
    QCOMPARE(rig.find<QDoubleSpinBox>(QStringLiteral("gradeTo7"))->specialValueText(),
             QStringLiteral("no limit"));
    QVERIFY(rig.find<QDoubleSpinBox>(QStringLiteral("gradeTo6"))->minimum() > 0);
    rig.find<QDoubleSpinBox>(QStringLiteral("gradeTo7"))->setValue(0);
    QVERIFY(std::isinf(panel->config().grading.table.grades[7].maxMm));
    rig.find<QPushButton>(QStringLiteral("removeGrade"))->click(); // the new one, selected
    QCOMPARE(table->rowCount(), 7);
    QCOMPARE(panel->config().grading.table.grades.back().name, std::string("code 1"));
    QCOMPARE(table->selectedItems().front()->row(), 6); // the new last grade, not another
    // A middle grade removed leaves a gap (fruit there stay on the table), not an error.
    table->selectRow(2);
    rig.find<QPushButton>(QStringLiteral("removeGrade"))->click();
    QCOMPARE(panel->config().grading.table.grades.size(), size_t(6));
    QCOMPARE(panel->config().grading.table.classify(50.0), -1);
    QCOMPARE(rig.window->gradingProblem(), QString());
    QCOMPARE(rig.window->gradingProblem(), QString());
}

void TestMainWindow::jogSliderMovesTheSimulatedJoint() {
    Rig rig(0);
    QVERIFY(rig.armEnabled());
    Cell* cell = rig.runtime->cell();
    QVERIFY(cell->simulatedController());
    auto* slider = rig.find<QSlider>(QStringLiteral("jogSlider0"));
    QTRY_VERIFY(slider->isEnabled());
    slider->setValue(300); // 30.0 deg, as a keyboard step would set it
    // One microsecond of pulse is 0.09 deg: the joint lands within 0.1 deg of the slider.
    const ServoMap map = cell->config().map;
    auto commandedDeg = [&] {
        const Result<ServoAngles> a = pulsesToAngles(map, cell->simulatedPulses());
        return a ? radToDeg(a->jointsRad[0]) : 1e9;
    };
    QVERIFY(rig.waitFor([&] { return std::abs(commandedDeg() - 30.0) < 0.1; }, 3000));
    // The real joint is there too, up to its static error.
    QVERIFY(std::abs(radToDeg(cell->simulatedAngles().jointsRad[0]) - 30.0) <=
            std::abs((*cell->servoErrorsDeg())[0]) + 0.1);
}

void TestMainWindow::unreachableCartesianJogShowsTheReason() {
    Rig rig(0);
    QVERIFY(rig.armEnabled());
    auto* jog = rig.window->findChild<ui::JogPanel*>(QStringLiteral("jogPanel"));
    QVERIFY(jog);
    rig.find<QDoubleSpinBox>(QStringLiteral("cartesian0"))->setValue(500);
    auto* go = rig.find<QPushButton>(QStringLiteral("cartesianGo"));
    QTRY_VERIFY(go->isEnabled());
    const ServoPulses before = rig.runtime->cell()->servoPulses();
    go->click();
    // The IK runs in the solver's thread; the panel says so until the answer comes.
    QTRY_VERIFY2(jog->reason().contains(QLatin1String("Out of reach")), qPrintable(jog->reason()));
    QVERIFY2(jog->reason().contains(QLatin1String("reaches")), qPrintable(jog->reason()));
    QVERIFY2(jog->reason().count(QLatin1String("out of reach"), Qt::CaseInsensitive) == 1,
             qPrintable(jog->reason())); // said once
    QTest::qWait(200);
    QCOMPARE(rig.runtime->cell()->servoPulses(), before); // nothing moved
    // A reachable target clears it and moves the arm there.
    rig.find<QDoubleSpinBox>(QStringLiteral("cartesian0"))->setValue(150);
    go->click();
    QTRY_VERIFY2(rig.runtime->cell()->servoPulses() != before, qPrintable(jog->reason()));
    QVERIFY2(!jog->reason().contains(QLatin1String("Out of reach")), qPrintable(jog->reason()));
    QVERIFY2(!jog->reason().contains(QLatin1String("Solving")), qPrintable(jog->reason()));
    // The pose shown comes from the controller's pulses, through the solver's FK: it ends at
    // the target (x 150 mm) once the move is done.
    QTRY_VERIFY2(
        rig.find<QLabel>(QStringLiteral("armPose"))->text().contains(QLatin1String("(150.")) ||
            rig.find<QLabel>(QStringLiteral("armPose"))->text().contains(QLatin1String("(149.")),
        qPrintable(rig.find<QLabel>(QStringLiteral("armPose"))->text()));
}

void TestMainWindow::eStopStopsARunningSortAndNeedsRearming() {
    Rig rig(4, false, 5);
    QVERIFY(rig.armEnabled());
    auto* start = rig.find<QPushButton>(QStringLiteral("startButton"));
    QTRY_VERIFY(start->isEnabled());
    QVERIFY(QTest::qWaitForWindowActive(rig.window.get()));
    ui::StateBanner* banner = rig.window->banner();
    QTRY_COMPARE(banner->text().title, QStringLiteral("Idle"));
    QTest::keyClick(rig.window.get(), Qt::Key_F5); // Start
    Cell* cell = rig.runtime->cell();
    QVERIFY(rig.waitFor([&] { return cell->loopState() == LoopState::Picking; }, 5000));
    QTRY_COMPARE(banner->text().title, QStringLiteral("Running"));
    QCOMPARE(banner->text().tone, ui::BannerText::Tone::Running);
    auto* estop = rig.find<QPushButton>(QStringLiteral("estopButton"));
    QVERIFY(!estop->property("stopped").toBool());
    QTest::qWait(50);
    QTest::keyClick(rig.window.get(), Qt::Key_Escape); // E-STOP
    // The controller stops on its next 2 ms tick; the bound leaves room for scheduling.
    QVERIFY(rig.waitFor([&] { return rig.runtime->cell()->servoState() == ServoState::EStopped; },
                        100));
    QVERIFY(rig.waitFor([&] { return cell->loopState() == LoopState::EStopped; }, 1000));
    const ServoPulses held = cell->simulatedPulses();
    QTest::qWait(200);
    QCOMPARE(cell->simulatedPulses(), held);
    QTRY_VERIFY(!start->isEnabled());
    // Stopped, unmistakably: the banner says so and what to do, the button shows it.
    QTRY_COMPARE(banner->text().title, QStringLiteral("E-STOPPED"));
    QCOMPARE(banner->text().tone, ui::BannerText::Tone::Stopped);
    QVERIFY2(banner->text().next.contains(QLatin1String("Re-arm (Ctrl+R)")),
             qPrintable(banner->text().next));
    QVERIFY(estop->property("stopped").toBool());
    QVERIFY2(estop->text().contains(QLatin1String("STOPPED")), qPrintable(estop->text()));
    if (const QByteArray dir = qgetenv("SORTER_SCREENSHOTS"); !dir.isEmpty())
        rig.window->grab().save(QString::fromLocal8Bit(dir) + QStringLiteral("/estopped.png"));
    auto* rearm = rig.find<QPushButton>(QStringLiteral("rearmButton"));
    QTRY_VERIFY(rearm->isEnabled());
    QVERIFY2(rearm->toolTip().contains(QLatin1String("Ctrl+R")), qPrintable(rearm->toolTip()));
    QTest::keyClick(rig.window.get(), Qt::Key_R, Qt::ControlModifier); // Re-arm
    QVERIFY(rig.waitFor([&] { return cell->loopState() == LoopState::Idle; }, 3000));
    QVERIFY(rig.armEnabled(1000));
    QTRY_VERIFY(start->isEnabled());
    QTRY_COMPARE(banner->text().title, QStringLiteral("Idle"));
    QVERIFY(!estop->property("stopped").toBool());
}

void TestMainWindow::startSortsTheTableAndTheStatisticsMatchTheBins() {
    Rig rig(5, false, 30);
    QVERIFY(rig.sortTheTable());
    Cell* cell = rig.runtime->cell();
    const std::optional<CellSnapshot> world = cell->simulationSnapshot();
    QVERIFY(world);
    QVERIFY(world->onTable.empty());
    auto* panel = rig.window->findChild<ui::StatisticsPanel*>(QStringLiteral("statisticsPanel"));
    QVERIFY(panel);
    QTest::qWait(100); // the last statistics signal
    int sortedShown = 0, testsShown = 0;
    for (int c = 0; c < 3; ++c) {
        // The window shows, per grade, as many sorted as that bin holds.
        QCOMPARE(panel->tableValue(c, 3), world->binCounts[std::size_t(c)]);
        sortedShown += panel->tableValue(c, 3);
        testsShown += panel->tableValue(c, 0);
    }
    QCOMPARE(testsShown, 5);
    QCOMPARE(sortedShown + world->dropped, 5);
    // The "all" row counts, the "rate" row gives shares (no count under "tests").
    QCOMPARE(panel->tableValue(3, 0), 5);
    QCOMPARE(panel->tableValue(3, 3), sortedShown);
    auto* table = rig.find<QTableWidget>(QStringLiteral("statisticsTable"));
    QCOMPARE(table->verticalHeaderItem(3)->text(), QStringLiteral("all"));
    QCOMPARE(table->verticalHeaderItem(4)->text(), QStringLiteral("rate"));
    QVERIFY(table->item(4, 0)->text().isEmpty());
    QVERIFY2(table->item(4, 3)->text().endsWith(QLatin1Char('%')),
             qPrintable(table->item(4, 3)->text()));
    // As tall as its rows: no empty row below the last.
    const int rows = table->verticalHeader()->length() + table->horizontalHeader()->height();
    QVERIFY2(std::abs(table->viewport()->height() + table->horizontalHeader()->height() - rows) <=
                 2,
             qPrintable(QStringLiteral("%1 px for %2 px of rows")
                            .arg(table->viewport()->height() + table->horizontalHeader()->height())
                            .arg(rows)));
}

void TestMainWindow::aTableByColourSortsEveryRipenessAndCountsItByStage() {
    // Given a table grading by stage before the cell begins, the simulation's first batch is of
    // every ripeness (not the plain red of a table by size), and the statistics count each fruit
    // under the stage it was measured at.
    Rig rig(6, false, 30, 0, 0, {}, {},
            QStringLiteral(SORTER_RESOURCES "/grades/tomato-stages.yaml"));
    QVERIFY(rig.sortTheTable());
    QTest::qWait(100); // the last statistics signal
    auto* colour = rig.find<QLabel>(QStringLiteral("statisticsColour"));
    QVERIFY(colour->isVisible());
    const QString text = colour->text();
    QVERIFY2(text.startsWith(QLatin1String("By stage as measured:")), qPrintable(text));
    // Each stage listed once with its fruit: six fruit, of more than one stage.
    int fruit = 0, stages = 0;
    const QRegularExpression entry(QStringLiteral(R"(([a-z ]+) (\d+) \((\d+) sorted)"));
    for (auto m = entry.globalMatch(text); m.hasNext(); ++stages)
        fruit += m.next().captured(2).toInt();
    QCOMPARE(fruit, 6);
    QVERIFY2(stages >= 2, qPrintable(text));
    QVERIFY2(text.contains(QLatin1String("stage right")), qPrintable(text)); // simulation: truth
}

void TestMainWindow::aGradesRipenessIsEditedInTheTable() {
    // The large grade made "light red to red" from its row's Ripeness button: the cell grades by
    // it at once; a CCI range upside down cannot be accepted.
    Rig rig(2);
    rig.window->showPanel(QStringLiteral("grading"));
    rig.find<QComboBox>(QStringLiteral("gradingMode"))->setCurrentIndex(1); // physical
    Cell* cell = rig.runtime->cell();
    QVERIFY(rig.waitFor(
        [&] { return cell->config().detector.grading.mode == GradingMode::Physical; }, 2000));
    auto* button = rig.find<QPushButton>(QStringLiteral("gradeRipeness2"));
    QCOMPARE(button->text(), QStringLiteral("any"));
    button->click();
    auto* dialog = rig.window->findChild<QDialog*>(QStringLiteral("ripenessDialog"));
    QVERIFY(dialog && dialog->isVisible());
    dialog->findChild<QRadioButton*>(QStringLiteral("ripenessStages"))->setChecked(true);
    dialog->findChild<QComboBox*>(QStringLiteral("ripenessStageFrom"))->setCurrentIndex(4);
    dialog->findChild<QComboBox*>(QStringLiteral("ripenessStageTo"))->setCurrentIndex(5);
    auto* ok = dialog->findChild<QDialogButtonBox*>()->button(QDialogButtonBox::Ok);
    QVERIFY(ok->isEnabled());
    if (qEnvironmentVariableIsSet("SORTER_SHOTS"))
        dialog->grab().save(qEnvironmentVariable("SORTER_SHOTS") + "/ripeness.png");
    ok->click();
    QVERIFY(rig.waitFor(
        [&] {
            const GradeTable& t = cell->config().detector.grading.table;
            return t.grades.size() == 3 && t.grades[2].colour.kind == ColourRange::Kind::Stages;
        },
        2000));
    const ColourRange& large = cell->config().detector.grading.table.grades[2].colour;
    QCOMPARE(large.stageFrom, int(TomatoStage::LightRed));
    QCOMPARE(large.stageTo, int(TomatoStage::Red));
    QCOMPARE(rig.find<QPushButton>(QStringLiteral("gradeRipeness2"))->text(),
             QStringLiteral("light red \u2013 red"));
    QCOMPARE(rig.window->gradingProblem(), QString());
    // CCI from 5 below 2: refused in the dialog, said why; Cancel changes nothing.
    rig.find<QPushButton>(QStringLiteral("gradeRipeness0"))->click();
    dialog = nullptr;
    for (QDialog* d : rig.window->findChildren<QDialog*>(QStringLiteral("ripenessDialog")))
        if (d->isVisible())
            dialog = d;
    QVERIFY(dialog);
    dialog->findChild<QRadioButton*>(QStringLiteral("ripenessCci"))->setChecked(true);
    dialog->findChild<QDoubleSpinBox*>(QStringLiteral("ripenessCciMin"))->setValue(5);
    dialog->findChild<QDoubleSpinBox*>(QStringLiteral("ripenessCciMax"))->setValue(2);
    QVERIFY(!dialog->findChild<QDialogButtonBox*>()->button(QDialogButtonBox::Ok)->isEnabled());
    QVERIFY(dialog->findChild<QLabel*>(QStringLiteral("ripenessNote"))
                ->text()
                .contains(QLatin1String("below the upper")));
    dialog->findChild<QDoubleSpinBox*>(QStringLiteral("ripenessCciMin"))->setValue(-100.5);
    QVERIFY(dialog->findChild<QDialogButtonBox*>()->button(QDialogButtonBox::Ok)->isEnabled());
    QCOMPARE(dialog->findChild<QLabel*>(QStringLiteral("ripenessNote"))->text(),
             QStringLiteral("Takes: CCI < 2"));
    // Both bounds open is no range (the table would refuse it): said, not accepted.
    dialog->findChild<QDoubleSpinBox*>(QStringLiteral("ripenessCciMax"))->setValue(-100.5);
    QVERIFY(!dialog->findChild<QDialogButtonBox*>()->button(QDialogButtonBox::Ok)->isEnabled());
    QVERIFY(dialog->findChild<QLabel*>(QStringLiteral("ripenessNote"))
                ->text()
                .contains(QLatin1String("at least one CCI bound")));
    dialog->findChild<QDialogButtonBox*>()->button(QDialogButtonBox::Cancel)->click();
    QTest::qWait(200);
    QCOMPARE(cell->config().detector.grading.table.grades[0].colour.kind, ColourRange::Kind::Any);
}

void TestMainWindow::aGreyCardIsChosenByDraggingInsideIt() {
    // Cell > Use a grey card: the simulation lays one on the table, the operator drags a
    // rectangle inside it, the grading keeps it (and the window draws it). A rectangle over a
    // fruit is no card: the log says so once it has not been clear for a while.
    Rig rig(3);
    ui::LiveView* view = rig.window->liveView();
    QVERIFY(rig.waitFor([&] { return view->frame().detections.size() >= 3; }, 5000));
    const cv::Mat before = view->frame().bgr.clone();
    rig.window->chooseGreyCard();
    QVERIFY(view->choosing());
    QVERIFY(rig.waitFor(
        [&] {
            return rig.window->logPanel()->text().contains(
                QLatin1String("simulation: a grey card lies on the table"));
        },
        3000));
    // The card in a frame taken after it was laid: what turned to its neutral grey.
    const std::int64_t laidBy = view->frame().sequence;
    QVERIFY(rig.waitFor([&] { return view->frame().sequence > laidBy + 1; }, 3000));
    if (qEnvironmentVariableIsSet("SORTER_SHOTS"))
        rig.window->grab().save(qEnvironmentVariable("SORTER_SHOTS") + "/grey-card-choosing.png");
    QRect card;
    {
        const cv::Mat& bgr = view->frame().bgr;
        QCOMPARE(bgr.size(), before.size());
        int x0 = bgr.cols, y0 = bgr.rows, x1 = -1, y1 = -1;
        for (int y = 0; y < bgr.rows; ++y)
            for (int x = 0; x < bgr.cols; ++x) {
                const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x), q = before.at<cv::Vec3b>(y, x);
                if (std::abs(p[1] - q[1]) > 20 && std::abs(p[0] - 128) < 12 &&
                    std::abs(p[1] - 128) < 12 && std::abs(p[2] - 128) < 12) {
                    x0 = std::min(x0, x), y0 = std::min(y0, y);
                    x1 = std::max(x1, x), y1 = std::max(y1, y);
                }
            }
        QVERIFY(x1 - x0 > 20 && y1 - y0 > 20);
        const double k = view->frame().displayScale;
        card = QRect(QPoint(int(x0 / k), int(y0 / k)), QPoint(int(x1 / k), int(y1 / k)));
        // The simulation's card is 60 x 60 mm: about 80 px across at this camera's scale.
        QVERIFY2(card.width() < 120 && card.height() < 120,
                 qPrintable(QStringLiteral("%1 x %2").arg(card.width()).arg(card.height())));
    }
    // A drag from 5 px inside one corner to 5 px inside the other, in widget coordinates.
    auto widgetAt = [&](QPointF framePx) {
        for (int y = 0; y < view->height(); ++y)
            for (int x = 0; x < view->width(); ++x)
                if (const auto q = view->toFramePixels(QPointF(x, y));
                    q && std::abs(q->x() - framePx.x()) < 1.5 &&
                    std::abs(q->y() - framePx.y()) < 1.5)
                    return QPoint(x, y);
        return QPoint(-1, -1);
    };
    auto drag = [&](QPoint from, QPoint to) {
        QTest::mousePress(view, Qt::LeftButton, {}, from);
        QTest::mouseMove(view, (from + to) / 2);
        QTest::mouseMove(view, to);
        QTest::mouseRelease(view, Qt::LeftButton, {}, to);
    };
    const QPoint from = widgetAt(card.topLeft() + QPointF(5, 5)),
                 to = widgetAt(card.bottomRight() - QPointF(5, 5));
    QVERIFY(from.x() >= 0 && to.x() >= 0);
    drag(from, to);
    QVERIFY(!view->choosing());
    Cell* cell = rig.runtime->cell();
    QVERIFY(
        rig.waitFor([&] { return cell->config().detector.colour.greyCardPx.has_value(); }, 2000));
    const cv::Rect chosen = *cell->config().detector.colour.greyCardPx;
    QVERIFY2(card.contains(QRect(chosen.x, chosen.y, chosen.width, chosen.height)),
             qPrintable(QStringLiteral("%1,%2 %3x%4")
                            .arg(chosen.x)
                            .arg(chosen.y)
                            .arg(chosen.width)
                            .arg(chosen.height)));
    QVERIFY(chosen.width >= card.width() - 14 && chosen.height >= card.height() - 14);
    if (qEnvironmentVariableIsSet("SORTER_SHOTS"))
        rig.window->grab().save(qEnvironmentVariable("SORTER_SHOTS") + "/grey-card.png");
    // Clear for 3 s (30 frames): no word of it in the log.
    QTest::qWait(scaledMs(3000));
    QVERIFY2(!rig.window->logPanel()->text().contains(QLatin1String("grey card: the")),
             qPrintable(rig.window->logPanel()->text()));
    // Over a fruit instead: not of one colour, said in the log.
    rig.window->chooseGreyCard();
    const Detection d = view->frame().detections[0];
    const QPointF c(d.centroidPx.x(), d.centroidPx.y());
    drag(widgetAt(c - QPointF(d.diameterPx / 2 + 4, d.diameterPx / 2 + 4)),
         widgetAt(c + QPointF(d.diameterPx / 2 + 4, d.diameterPx / 2 + 4)));
    QVERIFY(rig.waitFor(
        [&] {
            return rig.window->logPanel()->text().contains(QLatin1String("grey card is not clear"));
        },
        8000));
    // Stopped: no card in the grading.
    rig.window->stopUsingGreyCard();
    QVERIFY(rig.waitFor([&] { return !cell->config().detector.colour.greyCardPx; }, 2000));
}

namespace {

// Answers the file dialog the window is about to open with `path`.
void answerFileDialog(const QString& path) {
    QTimer::singleShot(scaledMs(300), [path] {
        auto* d = qobject_cast<QFileDialog*>(QApplication::activeModalWidget());
        if (!d)
            qFatal("no file dialog open");
        auto* name = d->findChild<QLineEdit*>(QStringLiteral("fileNameEdit"));
        if (!name)
            qFatal("the file dialog has no file name box");
        name->setText(path);                    // as typed
        QMetaObject::invokeMethod(d, "accept"); // a protected slot
    });
}

} // namespace

void TestMainWindow::recordsTabKeepsTheLotItStartedAndSavesItsReport() {
    // As an operator would: start a lot in the Records tab, sort, see the lot's report and last
    // records, and save its report (PDF and HTML) and its CSV.
    QTemporaryDir dir;
    Rig rig(3, false, 30, 0, 0, {}, dir.filePath(QStringLiteral("records.db")));
    QVERIFY(rig.armEnabled());
    auto* state = rig.find<QLabel>(QStringLiteral("recordsState"));
    QTRY_VERIFY_WITH_TIMEOUT(state->text().startsWith(QLatin1String("Records: ")), scaledMs(5000));
    rig.find<QLineEdit>(QStringLiteral("lotName"))->setText(QStringLiteral("L-42"));
    rig.find<QLineEdit>(QStringLiteral("lotGrower"))->setText(QStringLiteral("Greenhouse 7"));
    rig.find<QPushButton>(QStringLiteral("startLot"))->click();
    auto* current = rig.find<QLabel>(QStringLiteral("currentLot"));
    QTRY_VERIFY_WITH_TIMEOUT(current->text().contains(QLatin1String("L-42 (Greenhouse 7)")),
                             scaledMs(5000));
    Cell* cell = rig.runtime->cell();
    rig.find<QPushButton>(QStringLiteral("startButton"))->click();
    QVERIFY(rig.waitFor([&] { return cell->loopState() == LoopState::Picking; }, 5000));
    QVERIFY(rig.waitFor([&] { return cell->loopState() == LoopState::Idle; }, 60000));
    const int tests = cell->statistics().total().tests;
    QVERIFY(tests >= 1);
    auto* newest = rig.find<QTableWidget>(QStringLiteral("newestRecords"));
    QTRY_COMPARE_WITH_TIMEOUT(newest->rowCount(), tests, scaledMs(5000));
    QCOMPARE(newest->item(0, 0)->text(), QString::number(tests)); // newest first
    QVERIFY(current->text().contains(QStringLiteral("%1 fruit").arg(tests)));
    const QString report = rig.find<QTextBrowser>(QStringLiteral("lotReport"))->toPlainText();
    QVERIFY2(report.contains(QLatin1String("L-42")) &&
                 report.contains(QLatin1String("Greenhouse 7")),
             qPrintable(report));
    auto* saved = rig.find<QLabel>(QStringLiteral("recordsSaved"));
    for (const QString& name : {QStringLiteral("lot.pdf"), QStringLiteral("lot.html")}) {
        const QString path = dir.filePath(name);
        answerFileDialog(path);
        rig.find<QPushButton>(QStringLiteral("saveReport"))->click();
        QTRY_COMPARE_WITH_TIMEOUT(saved->text(), QStringLiteral("Written: %1").arg(path),
                                  scaledMs(10000));
        QFile f(path);
        QVERIFY(f.open(QIODevice::ReadOnly));
        const QByteArray bytes = f.readAll();
        if (name.endsWith(QLatin1String(".pdf")))
            QVERIFY(bytes.startsWith("%PDF-") && bytes.trimmed().endsWith("%%EOF"));
        else
            QVERIFY(bytes.contains("<h1>Lot 2: L-42</h1>") && bytes.contains("Greenhouse 7"));
    }
    const QString csv = dir.filePath(QStringLiteral("lot.csv"));
    answerFileDialog(csv);
    rig.find<QPushButton>(QStringLiteral("exportCsv"))->click();
    QTRY_COMPARE_WITH_TIMEOUT(saved->text(), QStringLiteral("Written: %1").arg(csv),
                              scaledMs(10000));
    QFile f(csv);
    QVERIFY(f.open(QIODevice::ReadOnly));
    QCOMPARE(f.readAll().count("\r\n"), tests + 1); // the header and a row per test
    // The same from the File menu, enabled now that there are records.
    QMenu* file = rig.window->menuBar()->actions().value(0)->menu(); // File
    QVERIFY(file);
    emit file->aboutToShow();
    QAction* exportAction = nullptr;
    for (QAction* a : file->actions())
        if (a->text() == QLatin1String("Export the lot as CSV..."))
            exportAction = a;
    QVERIFY(exportAction && exportAction->isEnabled());
    const QString again = dir.filePath(QStringLiteral("from-the-menu.csv"));
    answerFileDialog(again);
    exportAction->trigger();
    QTRY_COMPARE_WITH_TIMEOUT(saved->text(), QStringLiteral("Written: %1").arg(again),
                              scaledMs(10000));
    QVERIFY(QFileInfo(again).size() == QFileInfo(csv).size());
    if (!qEnvironmentVariableIsEmpty("SORTER_SCREENSHOTS")) {
        rig.window->showPanel(QStringLiteral("records"));
        QTest::qWait(200);
        rig.window->grab().save(qEnvironmentVariable("SORTER_SCREENSHOTS") +
                                QStringLiteral("/records-tab.png"));
    }
}

void TestMainWindow::aTypedPtyPathConnectsEnablesAndSortsAFruit() {
    // As a new user would: `sorter-cli servo-sim` prints its pty (no enumeration lists it), the
    // path is typed into the port box, Connect, Enable, then one fruit is sorted on the simulated
    // table, which follows the external arm by the pulses its board reports.
    sorter::testing::ServoSimProcess sim(QStringLiteral(SORTER_CLI), {"--seed", "6"});
    QVERIFY2(!sim.device.isEmpty(), "servo-sim did not start");
    const QString path = sim.device;
    Rig rig(1, false, 1);
    QVERIFY(rig.armEnabled());
    auto* kind = rig.find<QComboBox>(QStringLiteral("controllerKind"));
    const int ssc32 = kind->findData(QStringLiteral("ssc32"));
    QVERIFY(ssc32 >= 0);
    kind->setCurrentIndex(ssc32);
    auto* port = rig.find<QComboBox>(QStringLiteral("serialPort"));
    QVERIFY(port->isEditable() && port->isEnabled());
    QVERIFY2(port->findData(path) < 0, "the pty is not in the list: it must be typed");
    port->lineEdit()->clear();
    QTest::keyClicks(port->lineEdit(), path);
    rig.find<QPushButton>(QStringLiteral("connectServos"))->click();
    Cell* cell = rig.runtime->cell();
    QVERIFY2(rig.waitFor([&] { return cell->servoState() == ServoState::Connected; }, 5000),
             qPrintable(cell->servoMessage()));
    QVERIFY(cell->servoMessage().contains(path));
    QCOMPARE(cell->sources().serialPort, path); // remembered as applied
    QCOMPARE(cell->sources().controllerKind(), QStringLiteral("ssc32"));
    rig.find<QPushButton>(QStringLiteral("enableServos"))->click();
    QVERIFY(rig.waitFor([&] { return cell->servoState() == ServoState::Enabled; }, 5000));
    auto* step = rig.find<QPushButton>(QStringLiteral("stepButton"));
    QTRY_VERIFY_WITH_TIMEOUT(step->isEnabled(), 5000);
    step->click();
    QVERIFY(rig.waitFor([&] { return cell->loopState() == LoopState::Picking; }, 5000));
    QVERIFY(rig.waitFor([&] { return cell->loopState() == LoopState::Idle; }, 30000));
    const SortStatistics stats = cell->statistics();
    int tests = 0, sorted = 0;
    for (const ClassCounts& c : stats.perClass) {
        tests += c.tests;
        sorted += c.sorted;
    }
    QCOMPARE(tests, 1);
    QCOMPARE(sorted, 1);
    // The arm moved on the pty: the board reports the pose the pick ended in.
    QVERIFY(cell->servoState() == ServoState::Enabled);
    // The log says what happened to the connection, with the port.
    const QString log = rig.window->logPanel()->text();
    for (const QString& line :
         {QStringLiteral("connecting to %1").arg(path),
          QStringLiteral("servo controller connected: SSC32"),
          QStringLiteral("servo controller enabled: enabled on %1").arg(path)})
        QVERIFY2(log.contains(line), qPrintable(QStringLiteral("no '%1' in:\n%2").arg(line, log)));
}

void TestMainWindow::theBannerSaysEachStateAndWhatToDoNext() {
    using ui::BannerText;
    using ui::StateBanner;
    struct Case {
        LoopState loop;
        ServoState arm;
        const char* title;
        BannerText::Tone tone;
        const char* next; // a part of what to do
    };
    const Case cases[] = {
        {LoopState::Idle, ServoState::Enabled, "Idle", BannerText::Tone::Idle, "Start (F5)"},
        {LoopState::Idle, ServoState::Connected, "Idle: the arm is not enabled",
         BannerText::Tone::Idle, "Re-arm (Ctrl+R)"},
        {LoopState::Idle, ServoState::Disconnected, "Idle: the arm is not connected",
         BannerText::Tone::Idle, "Connection tab"},
        {LoopState::Picking, ServoState::Enabled, "Running", BannerText::Tone::Running,
         "Esc stops at once"},
        {LoopState::Detecting, ServoState::Enabled, "Running", BannerText::Tone::Running,
         "Pause (F6)"},
        {LoopState::Paused, ServoState::Enabled, "Paused", BannerText::Tone::Paused, "Start (F5)"},
        {LoopState::EStopped, ServoState::EStopped, "E-STOPPED", BannerText::Tone::Stopped,
         "Re-arm (Ctrl+R) when the arm is clear"},
        // The arm stopped on its own (its board's stop) while the loop still says Picking.
        {LoopState::Picking, ServoState::EStopped, "E-STOPPED", BannerText::Tone::Stopped,
         "Re-arm"},
        {LoopState::Faulted, ServoState::Enabled, "FAULTED", BannerText::Tone::Faulted,
         "then press Re-arm (Ctrl+R)"},
        {LoopState::Idle, ServoState::Faulted, "FAULTED", BannerText::Tone::Faulted, "Re-arm"},
    };
    for (const Case& c : cases) {
        const BannerText t = StateBanner::textFor(c.loop, c.arm, QStringLiteral("the reason"));
        const QString what = QStringLiteral("%1 / %2").arg(QLatin1String(loopStateName(c.loop)),
                                                           QLatin1String(servoStateName(c.arm)));
        QVERIFY2(t.title == QLatin1String(c.title), qPrintable(what + ": " + t.title));
        QVERIFY2(t.tone == c.tone, qPrintable(what));
        QVERIFY2(t.next.contains(QLatin1String(c.next)), qPrintable(what + ": " + t.next));
    }
    // Running says what it does, not the last message; a stop without a reason gets one.
    QCOMPARE(
        StateBanner::textFor(LoopState::Placing, ServoState::Enabled, QStringLiteral("old")).reason,
        QStringLiteral("placing the fruit in its bin"));
    QVERIFY(!StateBanner::textFor(LoopState::EStopped, ServoState::EStopped, {}).reason.isEmpty());
    // A long reason is cut, what to do never is; the whole stays in the tooltip.
    StateBanner banner;
    banner.resize(1000, 30);
    banner.show();
    const QString longReason = QStringLiteral("nothing left to pick on the table; left on the "
                                              "table for the operator to take away: ") +
                               QString(40, QLatin1Char('x'));
    banner.showState(LoopState::Idle, ServoState::Enabled, longReason);
    auto* detail = banner.findChild<QLabel*>(QStringLiteral("bannerDetail"));
    QVERIFY(detail);
    QTRY_VERIFY(detail->text().endsWith(banner.text().next));
    QVERIFY2(detail->text().contains(QChar(0x2026)), qPrintable(detail->text())); // elided
    QVERIFY(detail->toolTip().contains(longReason));
    QVERIFY(detail->fontMetrics().horizontalAdvance(detail->text()) <= detail->width());
}

void TestMainWindow::quitWhileSortingAsksThenStopsTheArm() {
    Rig rig(6, false, 5);
    QVERIFY(rig.armEnabled());
    Cell* cell = rig.runtime->cell();
    cell->start();
    QVERIFY(rig.waitFor([&] { return cell->loopState() == LoopState::Picking; }, 5000));
    auto answer = [](QMessageBox::StandardButton button, bool& asked) {
        QTimer::singleShot(100, [button, &asked] {
            auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
            asked = box && box->text().contains(QLatin1String("sorting"));
            if (box)
                box->button(button)->click();
        });
    };
    // No: the sort goes on.
    bool asked = false;
    answer(QMessageBox::No, asked);
    rig.window->close();
    QVERIFY(asked);
    QVERIFY(rig.window->isVisible());
    QVERIFY(!atRest(cell->loopState()));
    QVERIFY(cell->servoState() == ServoState::Enabled);
    // Yes (Ctrl+Q): the arm stops where it is, then the window closes.
    asked = false;
    answer(QMessageBox::Yes, asked);
    rig.window->activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(rig.window.get()));
    QTest::keyClick(rig.window.get(), Qt::Key_Q, Qt::ControlModifier);
    QVERIFY(asked);
    QVERIFY(rig.waitFor([&] { return !rig.window->isVisible(); }, 3000));
    QCOMPARE(cell->servoState(), ServoState::EStopped);
    QVERIFY(atRest(cell->loopState()));
    const ServoPulses held = cell->simulatedPulses();
    QTest::qWait(200);
    QCOMPARE(cell->simulatedPulses(), held);
    const QString log = rig.window->logPanel()->text();
    QVERIFY2(log.contains(QLatin1String("quit cancelled: the sort goes on")), qPrintable(log));
    QVERIFY2(log.contains(QLatin1String("quit while sorting: the arm is stopped first")),
             qPrintable(log));
    QVERIFY2(log.contains(QLatin1String("window closed")), qPrintable(log));
}

void TestMainWindow::aCameraThatStopsSaysForHowLongInsteadOfARate() {
    Rig rig(3, false, 20);
    ui::LiveView* live = rig.window->liveView();
    QVERIFY(rig.waitFor([&] { return live->framesShown() >= 2; }, 5000));
    QVERIFY(live->staleNotice().isEmpty());
    // Another client takes the camera: the live view gets no frames.
    std::unique_ptr<FrameSource> other = rig.runtime->cell()->shareCamera();
    QVERIFY(rig.waitFor(
        [&] { return live->staleNotice().startsWith(QLatin1String("no frames for")); }, 5000));
    const int shown = live->framesShown();
    // The count goes on in whole seconds, told once a second: it passes 3 s (a late tick may
    // step from "2 s" straight to "4 s").
    QVERIFY(rig.waitFor(
        [&] {
            const QString n = live->staleNotice();
            return n.startsWith(QLatin1String("no frames for ")) &&
                   n.mid(14).section(QLatin1Char(' '), 0, 0).toInt() >= 3;
        },
        3000));
    QCOMPARE(live->framesShown(), shown);
    auto labels = rig.window->findChildren<QLabel*>();
    const bool rateSaysIt = std::any_of(labels.begin(), labels.end(), [](const QLabel* l) {
        return l->text().startsWith(QLatin1String("no frames for"));
    });
    QVERIFY(rateSaysIt);
    QVERIFY(std::none_of(labels.begin(), labels.end(), [](const QLabel* l) {
        return l->isVisible() && l->text().contains(QLatin1String(" fps,"));
    }));
    // Back: the next frame clears it.
    other.reset();
    rig.runtime->cell()->grabFrame();
    QVERIFY(rig.waitFor([&] { return live->framesShown() > shown; }, 5000));
    QVERIFY(live->staleNotice().isEmpty());
}

void TestMainWindow::helpShowsTheOperatorsGuide() {
    QFile readme(QStringLiteral(":/sorter/help/README.md"));
    QVERIFY(readme.open(QIODevice::ReadOnly));
    const QString guide = ui::operatorGuideMarkdown(QString::fromUtf8(readme.readAll()));
    QVERIFY(guide.startsWith(QLatin1String("## The operator application")));
    QVERIFY(guide.contains(QLatin1String("## Calibration wizard")));
    QVERIFY(!guide.contains(QLatin1String("## Packaging")));
    QVERIFY(!guide.contains(QLatin1String("![")));
    QVERIFY(ui::operatorGuideMarkdown(QStringLiteral("# Other\n## Else\n")).isEmpty());
    Rig rig(0, false, 20);
    QVERIFY(QTest::qWaitForWindowActive(rig.window.get()));
    QTest::keyClick(rig.window.get(), Qt::Key_F1);
    QDialog* dialog = nullptr;
    QTRY_VERIFY((dialog = rig.window->findChild<QDialog*>(QStringLiteral("operatorGuide"))));
    auto* text = dialog->findChild<QTextBrowser*>();
    QVERIFY(text);
    QVERIFY(text->toPlainText().contains(QLatin1String("E-STOP")));
    dialog->close();
}

void TestMainWindow::reArmShowsTheFruitFromTheClawBackOnTheTable() {
    Rig rig(3, false, 5);
    QVERIFY(rig.armEnabled());
    Cell* cell = rig.runtime->cell();
    auto* view = rig.window->findChild<ui::CellView*>();
    QVERIFY(view);
    cell->start();
    QVERIFY(rig.waitFor([&] { return cell->loopState() == LoopState::Placing; }, 10000));
    QTRY_VERIFY(view->snapshot().held.has_value()); // drawn in the claw
    const int onTable = int(view->snapshot().onTable.size());
    rig.window->emergencyStop();
    QVERIFY(rig.waitFor([&] { return cell->loopState() == LoopState::EStopped; }, 1000));
    cell->rearm();
    QVERIFY(rig.waitFor([&] { return cell->loopState() == LoopState::Idle; }, 3000));
    // The fruit was put back on the table, and the drawing says so as the camera does.
    QTRY_VERIFY(!view->snapshot().held.has_value());
    QCOMPARE(int(view->snapshot().onTable.size()), onTable + 1);
    QCOMPARE(int(cell->simulationSnapshot()->onTable.size()), onTable + 1);
}

void TestMainWindow::everyTabFitsA1024By600Panel() {
    // A common panel PC: the window fits, and in every tab no widget is cut off by the window or
    // needs a horizontal scroll bar (a panel taller than the tab scrolls down, as a page does).
    Rig rig(4, false, 20);
    rig.window->resize(1024, 600);
    QVERIFY(QTest::qWaitForWindowExposed(rig.window.get()));
    QTest::qWait(200);
    QStringList problems;
    if (rig.window->width() > 1024 || rig.window->height() > 600)
        problems << QStringLiteral("the window is %1 x %2 (minimum %3 x %4)")
                        .arg(rig.window->width())
                        .arg(rig.window->height())
                        .arg(rig.window->minimumSizeHint().width())
                        .arg(rig.window->minimumSizeHint().height());
    auto* tabs = rig.find<QTabWidget>(QStringLiteral("panels"));
    const QRect window = rig.window->rect();
    if (qEnvironmentVariableIsSet("SORTER_LAYOUT_DEBUG")) {
        for (QWidget* w : rig.window->findChildren<QWidget*>())
            if (w->minimumSizeHint().height() > 150 || w->minimumHeight() > 100)
                qInfo("%s '%s' min %d x %d (set %d) parent %s", w->metaObject()->className(),
                      qPrintable(w->objectName()), w->minimumSizeHint().width(),
                      w->minimumSizeHint().height(), w->minimumHeight(),
                      w->parentWidget() ? w->parentWidget()->metaObject()->className() : "-");
    }
    for (int t = 0; t < tabs->count(); ++t) {
        tabs->setCurrentIndex(t);
        QTest::qWait(100);
        for (QWidget* w : rig.window->findChildren<QWidget*>()) {
            if (!w->isVisible() || w->isWindow())
                continue;
            bool scrolled = false; // inside a scroll area, the area clips it
            for (QWidget* p = w->parentWidget(); p && p != rig.window.get(); p = p->parentWidget())
                scrolled = scrolled || qobject_cast<QAbstractScrollArea*>(p) != nullptr;
            if (auto* area = qobject_cast<QAbstractScrollArea*>(w);
                area && area->horizontalScrollBar()->isVisible() && !qobject_cast<QTextEdit*>(w) &&
                !qobject_cast<QPlainTextEdit*>(w) && !qobject_cast<QAbstractItemView*>(w))
                problems << QStringLiteral("%1: %2 scrolls sideways")
                                .arg(tabs->tabText(t), QLatin1String(w->metaObject()->className()));
            if (scrolled)
                continue;
            const QRect r(w->mapTo(rig.window.get(), QPoint(0, 0)), w->size());
            if (!window.contains(r))
                problems << QStringLiteral("%1: %2 '%3' at %4,%5 %6x%7 outside the window")
                                .arg(tabs->tabText(t), QLatin1String(w->metaObject()->className()),
                                     w->objectName())
                                .arg(r.x())
                                .arg(r.y())
                                .arg(r.width())
                                .arg(r.height());
        }
    }
    problems.removeDuplicates();
    QVERIFY2(problems.isEmpty(), qPrintable(problems.join(QLatin1Char('\n'))));
}

QTEST_MAIN(TestMainWindow)
#include "tst_mainwindow.moc"
