// The cell's wiring: threads, the controller, the loop, the jog, and swapping them on request.
#include "cell/Cell.h"

#include "calibration/ArmCalibrationCell.h"
#include "calibration/CalibrationWorker.h"
#include "calibration/SimulatedBoardCamera.h"
#include "cell/ArmCalibrationWorker.h"
#include "cell/CellSimulation.h"
#include "cell/Documents.h"
#include "cell/FruitRecords.h"
#include "cell/JogSolver.h"
#include "cell/SortingLoop.h"
#include "core/Kinematics.h"
#include "io/CameraService.h"
#include "io/FrameSource.h"
#include "servo/ssc32/SimulatedServoController.h"

#include <QCoreApplication>
#include <QFileInfo>
#include <QPointer>
#include <QSysInfo>
#include <QTimer>

#include <utility>

namespace sorter {

template <class F> void Cell::toLoop(F f) {
    QMetaObject::invokeMethod(loop_, f, Qt::QueuedConnection);
}

Cell::Cell(const CellSetup& setup, QObject* parent)
    : QObject(parent), setup_(setup), config_(setup.config), cellFile_(setup.cellFile) {
    registerLoopMetaTypes();
    registerJogMetaTypes();
    registerArmCalibrationMetaTypes();
    qRegisterMetaType<SourceSettings>();
    ControllerSpec first = controllerSpec(QStringLiteral("simulated"), {}, 115200, config_.map);
    // The simulated arm is parked at its waiting pose, folded up out of the camera's way, as an
    // operator leaves a real one.
    if (const Result<ServoPulses> parked = waitingPulses(config_.map, config_.pick))
        first.startPulses = parked.value();
    Result<std::unique_ptr<ServoController>> made = makeController(first);
    if (!made) // the servo map was checked when the cell file was read
        qFatal("the simulated controller cannot be built: %s", made.error().c_str());
    ServoController* servo = made.value().release();
    servos_ = servo;
    simulated_ = qobject_cast<SimulatedServoController*>(servo);
    servo->moveToThread(&servoThread_);

    Scene scene;
    scene.seed = setup.seed;
    auto source = std::make_unique<SyntheticCameraSource>(setup.camera, scene);
    Scene& rendered = source->scene(); // the simulation changes what the camera renders
    camera_ = CameraService::create(std::move(source));
    loop_ = new SortingLoop(config_, camera_, servo);
    cameraModel_ = setup.camera;
    armStands_ = config_.layout.misplaced(setup.baseErrorMm, setup.baseErrorDeg, setup.seed);
    loop_->setEnvironment(std::make_unique<CellSimulation>(loop_->config(), rendered, setup.camera,
                                                           simulated_, ClawModel{}, setup.worldSeed,
                                                           armStands_));
    loop_->moveToThread(&loopThread_);
    connect(&loopThread_, &QThread::finished, loop_, &QObject::deleteLater);
    jogSolver_ = new JogSolver(config_.arm, config_.map);
    jogSolver_->moveToThread(&loopThread_);
    connect(&loopThread_, &QThread::finished, jogSolver_, &QObject::deleteLater);

    // What the loop and the jog say, as values in this thread.
    connect(loop_, &SortingLoop::stateChanged, this, [this](LoopState st, const QString& m) {
        shownState_ = st;
        emit loopStateChanged(st, m);
    });
    connect(loop_, &SortingLoop::liveFrame, this, &Cell::liveFrame);
    connect(loop_, &SortingLoop::tableColourMeasured, this, &Cell::tableColourMeasured);
    connect(loop_, &SortingLoop::cycleFinished, this, &Cell::cycleFinished);
    connect(loop_, &SortingLoop::testRecorded, this, [this](const CycleReport& r) {
        emit testRecorded(r);
        recordCycle(r);
    });
    connect(loop_, &SortingLoop::statisticsChanged, this, &Cell::statisticsChanged);
    connect(loop_, &SortingLoop::cellChanged, this, &Cell::cellChanged);
    connect(loop_, &SortingLoop::logMessage, this, &Cell::logMessage);
    connect(loop_, &SortingLoop::cameraOpened, this, &Cell::cameraOpened);
    connect(jogSolver_, &JogSolver::solved, this, &Cell::jogAnswered);
    connect(jogSolver_, &JogSolver::poseChanged, this, &Cell::poseChanged);
    watch(servo);

    // The simulated arm moves smoothly in the drawing: its real angles, 30 times a second. Read
    // here, where the controller is replaced, so that it is never read after it has gone.
    documents_ = new Documents(this);
    armTimer_ = new QTimer(this);
    connect(armTimer_, &QTimer::timeout, this, [this] {
        if (simulated_)
            emit armMoved(simulated_->actualAngles());
    });
    armTimer_->start(33);

    startRecords();
    servoThread_.setObjectName(QStringLiteral("servo"));
    loopThread_.setObjectName(QStringLiteral("cell"));
    calibrationThread_ = std::make_unique<QThread>();
    calibrationThread_->setObjectName(QStringLiteral("calibration"));
    servoThread_.start();
    loopThread_.start();
    calibrationThread_->start();
}

Cell::~Cell() {
    // Stop the arm where it is, let go of the port, then end the threads (bounded waits).
    ServoController* servos = servos_.load();
    if (armRun_)
        armRun_->cancelled = true; // the run ends after the move under way
    servos->emergencyStop();
    QMetaObject::invokeMethod(servos, &ServoController::disconnectController,
                              Qt::BlockingQueuedConnection);
    // A wizard's worker still there is deleted with its thread's last events; the window (and
    // so the wizard) went first and cancelled its calibrations, which stop within one round.
    calibrationThread_->quit();
    if (!calibrationThread_->wait(30000)) {
        qWarning("the calibration thread did not finish in 30 s; left to the process's exit");
        (void)calibrationThread_.release(); // destroying a running QThread would abort
    }
    loopThread_.quit();
    loopThread_.wait(5000);
    if (records_) { // the last records written (or put in the log), then the file closed
        // The loop's last reports still queued here become records first.
        QCoreApplication::sendPostedEvents(this, QEvent::MetaCall);
        QMetaObject::invokeMethod(records_, &RecordKeeper::finish, Qt::BlockingQueuedConnection);
        recordsThread_.quit();
        recordsThread_.wait(5000);
    }
    if (sender_) { // what it has not sent waits in the file's outbox for the next start
        lineThread_->quit();
        if (!lineThread_->wait(15000)) { // a send under way ends within its timeouts
            qWarning("the line server's sender did not finish in 15 s; left to the exit");
            (void)lineThread_.release(); // destroying a running QThread would abort
        }
    }
    // The controller in use and those replaced before (kept until now: another thread may still
    // have been stopping one of them), deleted in their thread.
    QMetaObject::invokeMethod(
        servos,
        [servos, retired = retired_] {
            for (ServoController* r : retired)
                delete r;
            delete servos;
        },
        Qt::BlockingQueuedConnection);
    servoThread_.quit();
    servoThread_.wait(5000);
}

void Cell::watch(ServoController* servos) {
    for (const auto& c : servoConnections_)
        disconnect(c);
    servoConnections_.clear();
    servoConnections_ << connect(
        servos, &ServoController::stateChanged, this,
        [this, servos](ServoState s, const QString& message) {
            if (servos != servos_.load())
                return; // a late report of a controller since let go
            emit servoStateChanged(s, message);
            // Every change of the controller's life, with its port, goes to the log.
            const LogLevel level = s == ServoState::Faulted    ? LogLevel::Error
                                   : s == ServoState::EStopped ? LogLevel::Warning
                                                               : LogLevel::Info;
            emit logMessage(level, tr("servo controller %1: %2").arg(servoStateWord(s), message));
            // Only the controller of the start: one put in later is enabled by the operator.
            if (s == ServoState::Connected && simulated_ && setup_.autoEnable && firstController_)
                QMetaObject::invokeMethod(servos, &ServoController::enable, Qt::QueuedConnection);
            if (s == ServoState::Enabled && simulated_ && setup_.autoStart && !autoStarted_) {
                autoStarted_ = true;
                start(); // as the operator would: only once the records can be kept
            }
        });
    servoConnections_ << connect(servos, &ServoController::pulsesChanged, jogSolver_,
                                 &JogSolver::describePulses);
    QMetaObject::invokeMethod(
        jogSolver_, [j = jogSolver_, p = servos->lastPulses()] { j->describePulses(p); },
        Qt::QueuedConnection);
}

LoopState Cell::loopState() const {
    return shownState_;
}

ServoState Cell::servoState() const {
    return servos_.load()->state();
}

QString Cell::servoMessage() const {
    return servos_.load()->lastMessage();
}

ServoPulses Cell::servoPulses() const {
    return servos_.load()->lastPulses();
}

SortStatistics Cell::statistics() const {
    return loop_->statistics();
}

std::optional<std::array<double, kServoCount>> Cell::servoErrorsDeg() const {
    if (!simulated_)
        return std::nullopt;
    std::array<double, kServoCount> e{};
    for (int i = 0; i < kServoCount; ++i)
        e[std::size_t(i)] = simulated_->servoErrorDeg(i);
    return e;
}

std::optional<CellLayout> Cell::simulatedLayout() const {
    // Set in the loop's thread only at rest (setCell), which is when a caller asks.
    return loop_->simulatedLayout();
}

ServoAngles Cell::simulatedAngles() const {
    return simulated_ ? simulated_->actualAngles() : ServoAngles{};
}

std::optional<CellSnapshot> Cell::simulationSnapshot() const {
    return loop_->simulationSnapshot();
}

ServoPulses Cell::simulatedPulses() const {
    return simulated_ ? simulated_->generatedPulses() : ServoPulses{};
}

void Cell::begin() {
    addFruit(std::exchange(setup_.initialFruit, 0));
    grabFrame();
    connectController();
}

void Cell::start() {
    if (armCalibrating_.load()) {
        emit logMessage(LogLevel::Warning, tr("start refused: the arm's calibration is running"));
        return;
    }
    if (records_ && (!recordsHeard_ || !recordsView_.ready)) {
        // Sorting only while the records can be kept: the keeper tries the file (and what it
        // kept back) again, and the loop starts when it says it can.
        startWhenRecords_ = true;
        if (recordsHeard_)
            toRecords([k = records_] { k->retry(); });
        return;
    }
    toLoop([l = loop_] { l->start(); });
}

template <class F> void Cell::toRecords(F f) {
    QMetaObject::invokeMethod(records_, f, Qt::QueuedConnection);
}

void Cell::startRecords() {
    if (setup_.recordsPath.isEmpty())
        return;
    if (setup_.cellName.isEmpty())
        setup_.cellName = QSysInfo::machineHostName();
    records_ = new RecordKeeper;
    records_->moveToThread(&recordsThread_);
    connect(&recordsThread_, &QThread::finished, records_, &QObject::deleteLater);
    connect(records_, &RecordKeeper::changed, this, &Cell::onRecords);
    connect(records_, &RecordKeeper::saved, this, &Cell::recordsSaved);
    connect(records_, &RecordKeeper::logLine, this, [this](const QString& text, bool error) {
        emit logMessage(error ? LogLevel::Error : LogLevel::Info, text);
    });
    connect(records_, &RecordKeeper::readiness, this, [this](const QString& error) {
        if (error.isEmpty())
            startLineSender(); // once the file is made: the sender opens it too
        recordsHeard_ = true;
        recordsView_.ready = error.isEmpty();
        recordsView_.error = error;
        if (!std::exchange(startWhenRecords_, false))
            return;
        if (error.isEmpty())
            toLoop([l = loop_] { l->start(); });
        else
            emit logMessage(LogLevel::Error, tr("start refused: %1").arg(error));
    });
    // A record refused mid-run: the loop pauses after the fruit in hand, nothing is dropped.
    connect(records_, &RecordKeeper::failed, this, [this](const QString& error) {
        recordsView_.ready = false;
        recordsView_.error = error;
        const LoopState s = loop_->state();
        if (s != LoopState::Idle && s != LoopState::Paused && s != LoopState::EStopped &&
            s != LoopState::Faulted)
            pause();
    });
    recordsThread_.setObjectName(QStringLiteral("records"));
    recordsThread_.start();
    if (setup_.lineServer)
        toRecords([k = records_] { k->keepOutbox(); });
    toRecords([k = records_, path = setup_.recordsPath] { k->open(path); });
}

void Cell::startLineSender() {
    if (!setup_.lineServer || sender_)
        return;
    sender_ = new LineSender(*setup_.lineServer, setup_.recordsPath);
    lineThread_ = std::make_unique<QThread>();
    sender_->moveToThread(lineThread_.get());
    connect(lineThread_.get(), &QThread::finished, sender_, &QObject::deleteLater);
    connect(sender_, &LineSender::logLine, this, [this](const QString& text, bool error) {
        emit logMessage(error ? LogLevel::Warning : LogLevel::Info, text);
    });
    connect(sender_, &LineSender::state, this,
            [this](const QString& server, const QString& error, int waiting) {
                recordsView_.server = server;
                recordsView_.serverError = error;
                if (waiting >= 0)
                    recordsView_.outbox = waiting;
                emit recordsChanged(recordsView_);
            });
    // A record on file, or a lot changed: the sender looks at the outbox.
    connect(records_, &RecordKeeper::written, sender_, &LineSender::nudge);
    connect(records_, &RecordKeeper::changed, sender_, &LineSender::nudge);
    lineThread_->setObjectName(QStringLiteral("line server"));
    lineThread_->start();
    QMetaObject::invokeMethod(sender_, &LineSender::start, Qt::QueuedConnection);
}

void Cell::onRecords(const RecordsView& view) {
    // The keeper's view, with the line server as its sender last said.
    const QString server = recordsView_.server, serverError = recordsView_.serverError;
    recordsView_ = view;
    if (setup_.lineServer) {
        recordsView_.server = server.isEmpty() ? setup_.lineServer->describe() : server;
        recordsView_.serverError = serverError;
    }
    emit recordsChanged(recordsView_);
}

void Cell::recordCycle(const CycleReport& report) {
    if (!records_)
        return;
    const FruitRecord record = recordOf(report, config_.detector.grading.table, setup_.cellName);
    toRecords([k = records_, record] { k->append(record); });
}

void Cell::openLot(const QString& name, const QString& grower, const QString& variety,
                   const QString& note) {
    if (!records_) {
        emit logMessage(LogLevel::Warning, tr("no records are kept: start with a records file"));
        return;
    }
    toRecords(
        [k = records_, name, grower, variety, note] { k->openLot(name, grower, variety, note); });
}

void Cell::closeLot() {
    if (records_)
        toRecords([k = records_] { k->closeLot(); });
}

void Cell::exportRecords(qint64 lotId, const QString& csvPath) {
    if (!records_) {
        emit recordsSaved(csvPath, tr("no records are kept: start with a records file"));
        return;
    }
    toRecords([k = records_, lotId, csvPath] { k->exportCsv(lotId, csvPath); });
}

void Cell::saveLotReport(qint64 lotId, const QString& path) {
    if (!records_) {
        emit recordsSaved(path, tr("no records are kept: start with a records file"));
        return;
    }
    toRecords([k = records_, lotId, path] { k->saveReport(lotId, path); });
}

void Cell::pause() {
    toLoop([l = loop_] { l->pause(); });
}

void Cell::stop() {
    toLoop([l = loop_] { l->stop(); });
}

void Cell::step() {
    toLoop([l = loop_] { l->step(); });
}

void Cell::rearm() {
    const LoopState s = loop_->state();
    if (s == LoopState::EStopped || s == LoopState::Faulted)
        toLoop([l = loop_] { l->rearm(); });
    else if (servoState() == ServoState::EStopped || servoState() == ServoState::Connected)
        enableController();
}

void Cell::resetStatistics() {
    toLoop([l = loop_] { l->resetStatistics(); });
}

void Cell::addFruit(int count) {
    toLoop([l = loop_, count] { l->addFruit(count); });
}

void Cell::connectController() {
    if (!sources_.serialPort.isEmpty())
        emit logMessage(LogLevel::Info, tr("servo controller: connecting to %1 at %2 baud (%3)")
                                            .arg(sources_.serialPort)
                                            .arg(sources_.baudRate)
                                            .arg(sources_.controllerKind()));
    QMetaObject::invokeMethod(servos_.load(), &ServoController::connectController,
                              Qt::QueuedConnection);
}

void Cell::disconnectController() {
    QMetaObject::invokeMethod(servos_.load(), &ServoController::disconnectController,
                              Qt::QueuedConnection);
}

void Cell::enableController() {
    QMetaObject::invokeMethod(servos_.load(), &ServoController::enable, Qt::QueuedConnection);
}

void Cell::emergencyStop() {
    // The controller first, from this thread (it is thread-safe and puts the stop on the wire at
    // once); then the loop, which drops its cycle.
    servos_.load()->emergencyStop();
    toLoop([l = loop_] { l->eStop(); });
}

void Cell::jog(const ServoAngles& target) {
    if (armCalibrating_.load()) {
        emit logMessage(LogLevel::Warning, tr("jog refused: the arm's calibration is running"));
        return;
    }
    const LoopState s = loop_->state(); // the loop's own state, not a copy
    if (s != LoopState::Idle && s != LoopState::Paused) {
        emit logMessage(LogLevel::Warning, tr("jog refused: the loop is %1").arg(loopStateWord(s)));
        return;
    }
    ServoController* servos = servos_.load();
    const Result<ServoSegment> segment = segmentTo(config_.map, servos->lastPulses(), target);
    if (!segment) {
        emit logMessage(LogLevel::Warning,
                        tr("jog refused: %1").arg(QString::fromStdString(segment.error())));
        return;
    }
    const QList<ServoSegment> segs{segment.value()};
    const quint64 id = ++jogId_;
    QMetaObject::invokeMethod(
        servos, [servos, id, segs] { servos->move(id, segs); }, Qt::QueuedConnection);
}

void Cell::jogCartesian(const CartesianJog& request) {
    QMetaObject::invokeMethod(
        jogSolver_, [j = jogSolver_, request] { j->solve(request); }, Qt::QueuedConnection);
}

void Cell::setGrading(const DetectorConfig& config) {
    config_.detector = config;
    toLoop([l = loop_, config] { l->setDetectorConfig(config); });
}

void Cell::setTargetOrder(TargetOrder order) {
    config_.order = order;
    toLoop([l = loop_, order] { l->setTargetOrder(order); });
}

void Cell::setThumbnails(bool keep) {
    config_.thumbnails = keep;
    toLoop([l = loop_, keep] { l->setThumbnails(keep); });
}

void Cell::setCameraModel(const CameraModel& camera) {
    cameraModel_ = camera;
    toLoop([l = loop_, camera] { l->setCameraModel(camera); });
}

void Cell::setFruitKind(FruitKind kind) {
    config_.batchSpec.kind = kind;
    toLoop([l = loop_, kind] { l->setFruitKind(kind); });
}

void Cell::measureTableColour() {
    toLoop([l = loop_] { l->measureTableColour(); });
}

void Cell::layGreyCard(bool lay) {
    toLoop([l = loop_, lay] { l->layGreyCard(lay); });
}

void Cell::grabFrame() {
    toLoop([l = loop_] { l->grabLiveFrame(); });
}

bool Cell::cameraShared() const {
    return camera_->clients() > 0;
}

std::unique_ptr<FrameSource> Cell::shareCamera() {
    return camera_->share();
}

std::optional<CellLayout> Cell::simulatedBase() const {
    if (!simulated_)
        return std::nullopt;
    return armStands_;
}

ArmCalibrationWorker* Cell::newArmCalibrationWorker(int poses, QString* why) {
    const auto refuse = [why](const QString& text) -> ArmCalibrationWorker* {
        if (why)
            *why = text;
        return nullptr;
    };
    if (!atRest(loop_->state()))
        return refuse(tr("stop sorting first: the arm's calibration moves the arm"));
    if (armCalibrating_.load())
        return refuse(tr("the arm's calibration is already running"));
    ServoController* servos = servos_.load();
    if (servos->state() != ServoState::Enabled)
        return refuse(tr("enable the arm first (it is %1)").arg(servoStateWord(servos->state())));
    ArmCalibrationJob job;
    job.cell = cellFile_;
    job.arm = config_.arm;
    job.poses = poses;
    std::unique_ptr<FrameSource> source;
    if (sources_.camera == SourceSettings::Camera::Synthetic) {
        if (!simulated_)
            return refuse(tr("the synthetic camera sees only the simulated arm: choose the "
                             "simulated controller, or a real camera"));
        job.camera = setup_.camera;
        job.settleMs = 0;
        const SimulatedServoController* arm = simulated_;
        const Eigen::Isometry3d T = armStands_.T_table_base;
        const ArmModel model = config_.arm;
        const Eigen::Vector3d marker = cellFile_.markerInToolMm;
        source = std::make_unique<SimulatedMarkerCamera>(
            setup_.camera,
            [arm, T, model, marker] {
                return Eigen::Vector3d(
                    T * (forwardKinematics(model, arm->actualAngles().jointsRad) * marker));
            },
            cellFile_.markerDiameterMm, setup_.seed);
    } else if (sources_.camera == SourceSettings::Camera::Device) {
        if (!cameraModel_.metric || cameraModel_.generic)
            return refuse(tr("calibrate the camera first (the wizard, then its table pose): the "
                             "arm is measured through it"));
        job.camera = cameraModel_;
        source = camera_->share();
    } else {
        return refuse(tr("the arm's calibration needs a live camera, not a recording"));
    }
    armCalibrating_ = true;
    auto* worker = new ArmCalibrationWorker(std::move(job), servos, std::move(source),
                                            [this] { armCalibrating_ = false; });
    worker->moveToThread(calibrationThread_.get());
    armRun_ = worker->shared();
    return worker;
}

Result<CellFile> Cell::applyArmCalibration(const ArmRunReport& report, const QString& dateUtc) {
    if (!report.calibration)
        return Result<CellFile>::failure(report.refusal.empty() ? "no calibration to apply"
                                                                : report.refusal);
    if (armCalibrating_.load())
        return Result<CellFile>::failure("the arm's calibration is still running");
    if (!atRest(loop_->state()))
        return Result<CellFile>::failure("stop sorting first: the cell changes only at rest");
    const Result<CellFile> next = sorter::applyArmCalibration(
        cellFile_, *report.calibration, report.heldOut, dateUtc.toStdString());
    if (next)
        applyCell(next.value());
    return next;
}

CalibrationWorker* Cell::newCalibrationWorker(QString* why) {
    using Camera = SourceSettings::Camera;
    std::unique_ptr<FrameSource> source;
    switch (sources_.camera) {
    case Camera::Synthetic:
        source = std::make_unique<SimulatedBoardCamera>(setup_.camera);
        break;
    case Camera::Device:
        // The one the loop reads, through the service (which refuses it while the loop sorts).
        if (!atRest(loop_->state())) {
            if (why)
                *why = tr("stop sorting first: the calibration wizard needs the camera");
            return nullptr;
        }
        source = camera_->share();
        break;
    case Camera::VideoFile:
        source = std::make_unique<VideoCaptureSource>(sources_.cameraPath.toStdString(),
                                                      sources_.controls);
        break;
    case Camera::ImageFolder:
        source = std::make_unique<ImageFolderSource>(sources_.cameraPath.toStdString());
        break;
    }
    auto* worker = new CalibrationWorker(std::move(source));
    worker->moveToThread(calibrationThread_.get());
    return worker;
}

QList<ControllerChoice> Cell::controllerChoices() {
    QList<ControllerChoice> out;
    for (const ControllerKind& k : controllerKinds())
        out.push_back({k.name, k.description, k.onPort, k.defaultBaud});
    return out;
}

QString Cell::applySources(const SourceSettings& s) {
    if (armCalibrating_.load())
        return tr("the arm's calibration is running: wait for it to end");
    if (!atRest(loop_->state()))
        return tr("stop sorting first: sources change only while the loop is idle");
    // The camera is checked first: a refusal changes nothing, the controller included.
    using Camera = SourceSettings::Camera;
    std::unique_ptr<FrameSource> source;
    switch (s.camera) {
    case Camera::Synthetic:
        // The simulated table stays as it is; once a real camera has replaced it, the
        // simulation's physics are gone and only a new start brings them back.
        if (sources_.camera != Camera::Synthetic)
            return tr("the synthetic camera comes back only with a new start of sorter (the "
                      "simulated table cannot be restored under way)");
        break;
    case Camera::Device:
    case Camera::VideoFile:
        if (s.cameraPath.isEmpty())
            return tr("give the camera device (0, /dev/video0) or the video file");
        source = std::make_unique<VideoCaptureSource>(s.cameraPath.toStdString(), s.controls);
        break;
    case Camera::ImageFolder:
        if (s.cameraPath.isEmpty())
            return tr("give the image folder");
        source = std::make_unique<ImageFolderSource>(s.cameraPath.toStdString());
        break;
    }
    // The controller: another kind, or another port (checked before anything changes).
    // A port without a kind (settings from before kinds) is on the cell file's board.
    const QString kind = s.controller.isEmpty() && !s.serialPort.isEmpty()
                             ? QString::fromStdString(cellFile_.board)
                             : s.controllerKind();
    const std::optional<ControllerKind> k = controllerKind(kind);
    if (!k)
        return tr("no servo controller of kind '%1'").arg(kind);
    const QString port = s.serialPort.trimmed();
    if (k->onPort && port.isEmpty())
        return tr("name the serial port of the %1 (/dev/ttyUSB0, /dev/serial/by-id/..., or the "
                  "path servo-sim printed)")
            .arg(k->description);
    if (k->onPort && !QFileInfo::exists(port))
        return tr("there is no %1: check the name, and that the board is plugged in and powered")
            .arg(port);
    if (kind != sources_.controllerKind() || k->onPort) {
        if (k->onPort)
            emit logMessage(LogLevel::Info, tr("servo controller: connecting to %1 at %2 baud (%3)")
                                                .arg(port)
                                                .arg(s.baudRate)
                                                .arg(kind));
        replaceController(kind, port, s.baudRate, config_.map, std::nullopt);
    }
    if (source) // the loop takes it over (and discards it if it is not idle)
        toLoop([l = loop_, camera = source.release()] { l->setCamera(camera); });
    sources_ = s;
    sources_.controller = kind;
    sources_.serialPort = k->onPort ? port : QString();
    emit sourcesApplied(sources_);
    return {};
}

void Cell::applyCell(const CellFile& cell) {
    if (armCalibrating_.load()) {
        emit cellRefused(tr("the arm's calibration is running: wait for it to end"));
        return;
    }
    if (!atRest(loop_->state())) {
        emit cellRefused(tr("stop sorting first: the cell changes only while the loop is idle"));
        return;
    }
    LoopConfig next = config_;
    applyCellFile(cell, next);
    replaceController(sources_.controllerKind(), sources_.serialPort, sources_.baudRate, next.map,
                      cell);
}

ControllerSpec Cell::controllerSpec(const QString& kind, const QString& port, int baud,
                                    const ServoMap& map) const {
    ControllerSpec spec;
    spec.kind = kind;
    spec.port = port;
    spec.baudRate = baud;
    spec.map = map;
    spec.seed = setup_.seed;
    spec.servoErrorDeg = setup_.servoErrorDeg;
    spec.timeScale = setup_.timeScale;
    spec.simulatedArm = setup_.config.map; // the simulated arm was built to the first cell file
    return spec;
}

void Cell::replaceController(const QString& kind, const QString& port, int baud,
                             const ServoMap& map, std::optional<CellFile> cell) {
    ServoController* old = servos_.load();
    ControllerSpec spec = controllerSpec(kind, port, baud, map);
    // A board starts silent servos at the waiting pose of the cell it will run on.
    LoopConfig runOn = config_;
    if (cell)
        applyCellFile(*cell, runOn);
    if (const Result<ServoPulses> rest = waitingPulses(map, runOn.pick))
        spec.restPulses = rest.value();
    if (simulated_) // the same simulated arm: it stays where the old controller left it
        spec.startPulses = simulated_->generatedPulses();
    Result<std::unique_ptr<ServoController>> made = makeController(spec);
    if (!made) {
        const QString why = QString::fromStdString(made.error());
        if (cell)
            emit cellRefused(why);
        else
            emit logMessage(LogLevel::Warning, tr("controller not changed: %1").arg(why));
        return;
    }
    ServoController* next = made.value().release();
    auto* nextSim = qobject_cast<SimulatedServoController*>(next);
    next->moveToThread(&servoThread_);
    // In the loop's thread, where its state cannot change under the check: the loop takes the
    // cell and the controller only at rest. Then this object switches over, and only then does
    // the old controller go.
    toLoop([this, l = loop_, j = jogSolver_, old, next, nextSim, map, cell] {
        if (!atRest(l->state())) {
            next->deleteLater();
            QMetaObject::invokeMethod(
                this,
                [this, cell] {
                    const QString why = tr("the loop started before the change could be made; "
                                           "stop it and try again");
                    if (cell)
                        emit cellRefused(why);
                    else
                        emit logMessage(LogLevel::Warning,
                                        tr("controller not changed: %1").arg(why));
                },
                Qt::QueuedConnection);
            return;
        }
        if (cell) {
            l->setCell(*cell);
            j->setMap(map); // the jog's solver lives in this thread too
        }
        old->emergencyStop();
        l->setServos(next);
        QMetaObject::invokeMethod(
            this,
            [this, old, next, nextSim, cell] {
                servos_ = next;
                simulated_ = nextSim;
                firstController_ = false;
                watch(next);
                if (cell) {
                    applyCellFile(*cell, config_);
                    cellFile_ = *cell;
                }
                emit controllerReplaced(nextSim != nullptr);
                emit servoStateChanged(next->state(), next->lastMessage());
                if (cell)
                    emit cellApplied(*cell);
                // Neither the loop nor this object uses the old controller now: it lets go of
                // its port in its own thread, and the new one connects after it there. It is
                // deleted with the cell, since emergencyStop() from another thread may have
                // taken it just before the switch.
                retired_.push_back(old);
                QMetaObject::invokeMethod(
                    old,
                    [old, next] {
                        old->disconnectController();
                        next->connectController();
                    },
                    Qt::QueuedConnection);
            },
            Qt::QueuedConnection);
    });
}

} // namespace sorter
