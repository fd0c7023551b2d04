// Runtime wiring: threads, the controller, the loop, and swapping them on the operator's request.
#include "CellRuntime.h"

#include "calibration/CalibrationWorker.h"
#include "calibration/SimulatedBoardCamera.h"
#include "core/Angles.h"
#include "io/FrameSource.h"
#include "servo/ControllerFactory.h"
#include "servo/ssc32/SimulatedServoController.h"
#include "ui/LogPanel.h"

#include <QCoreApplication>
#include <QPointer>
#include <QStandardPaths>

namespace sorter::app {

CellRuntime::CellRuntime(const RuntimeOptions& options, QObject* parent)
    : QObject(parent), options_(options),
      camera_(CameraModel::paper().scaledTo(options.width, options.height)) {
    registerLoopMetaTypes();
    config_.detector.mode = GradingMode::Paper; // the paper's thresholds, as an operator knows them
    config_.liveFps = options.liveFps;
    config_.batchSpec.seed = options.seed;
    config_.batchSpec.varyLighting = false;
    // The simulated fruit's shape until a profile says otherwise.
    config_.detector.shape = flatteningOf(config_.batchSpec);
    cell_ = options.cell ? *options.cell : CellFile::defaults(config_.arm);
    cellPath_ = options.cell ? options.cellPath : QString();
    if (options.cell)
        applyCellFile(*options.cell, config_);

    Result<std::unique_ptr<ServoController>> made =
        makeController(controllerSpec(true, {}, 115200, config_.map));
    if (!made) // the servo map was checked when the cell file was read
        qFatal("the simulated controller cannot be built: %s", made.error().c_str());
    servos_ = made.value().release();
    auto* sim = qobject_cast<SimulatedServoController*>(servos_);
    simulated_ = sim;
    servos_->moveToThread(&servoThread_);

    Scene scene;
    scene.seed = options.seed;
    auto source = std::make_unique<SyntheticCameraSource>(camera_, scene);
    loop_ = new SortingLoop(config_, std::move(source), servos_);
    loop_->enableSimulation(sim, ClawModel{}, options.seed);
    loop_->addFruit(options.initialFruit);
    loop_->moveToThread(&loopThread_);
    connect(&loopThread_, &QThread::finished, loop_, &QObject::deleteLater);
    jogSolver_ = new JogSolver(config_.arm, config_.map);
    jogSolver_->moveToThread(&loopThread_);
    connect(&loopThread_, &QThread::finished, jogSolver_, &QObject::deleteLater);
    servoThread_.setObjectName(QStringLiteral("servo"));
    loopThread_.setObjectName(QStringLiteral("cell"));
    calibrationThread_ = std::make_unique<QThread>();
    calibrationThread_->setObjectName(QStringLiteral("calibration"));
    servoThread_.start();
    loopThread_.start();
    calibrationThread_->start();
}

CellRuntime::~CellRuntime() {
    // Stop the arm where it is, let go of the port, then end the threads (bounded waits).
    servos_->emergencyStop();
    QMetaObject::invokeMethod(servos_, &ServoController::disconnectController,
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
    QMetaObject::invokeMethod(
        servos_, [s = servos_] { delete s; }, Qt::BlockingQueuedConnection);
    servoThread_.quit();
    servoThread_.wait(5000);
}

ui::CellHandles CellRuntime::handles() const {
    ui::CellHandles h;
    h.loop = loop_;
    h.servos = servos_;
    h.simulated = simulated_;
    h.jogSolver = jogSolver_;
    h.cellFile = cell_;
    h.cellPath = cellPath_;
    h.newCalibrationWorker = [this](QString* why) { return newCalibrationWorker(why); };
    h.config = config_;
    h.camera = camera_;
    h.viewMm = visibleTableArea(camera_, 0.0);
    // Shipped profiles: installed beside the binary's prefix, or in the source tree; then the
    // operator's own.
    const QString installed =
        QCoreApplication::applicationDirPath() + QStringLiteral("/../share/sorter/profiles");
    h.profileFolders << QStringLiteral(SORTER_SOURCE_RESOURCES "/profiles") << installed
                     << QStandardPaths::writableLocation(QStandardPaths::AppLocalDataLocation) +
                            QStringLiteral("/profiles");
    return h;
}

void CellRuntime::start() {
    connect(servos_, &ServoController::stateChanged, this, [this, first = servos_](ServoState s) {
        if (s == ServoState::Connected && simulated_ && first == servos_)
            QMetaObject::invokeMethod(first, &ServoController::enable, Qt::QueuedConnection);
        if (s == ServoState::Enabled && simulated_ && options_.autoStart && !autoStarted_) {
            autoStarted_ = true;
            QMetaObject::invokeMethod(loop_, &SortingLoop::start, Qt::QueuedConnection);
        }
    });
    QMetaObject::invokeMethod(loop_, &SortingLoop::grabLiveFrame, Qt::QueuedConnection);
    QMetaObject::invokeMethod(servos_, &ServoController::connectController, Qt::QueuedConnection);
}

void CellRuntime::attach(ui::MainWindow* window) {
    connect(window, &ui::MainWindow::sourcesChangeRequested, this,
            [this, window](const ui::ConnectionSettings& s) {
                const QString e = apply(s, window);
                if (!e.isEmpty())
                    window->logPanel()->append(LogLevel::Warning, e);
                else
                    emit sourcesApplied(s);
            });
    connect(window, &ui::MainWindow::cellUseRequested, this, [this, window](const CellFile& cell) {
        if (const QString e = applyCell(cell, window); !e.isEmpty())
            window->cellRefused(e);
    });
}

CalibrationWorker* CellRuntime::newCalibrationWorker(QString* why) const {
    using Camera = ui::ConnectionSettings::Camera;
    std::unique_ptr<FrameSource> source;
    const bool device = sources_.camera == Camera::Device;
    switch (sources_.camera) {
    case Camera::Synthetic:
        source = std::make_unique<SimulatedBoardCamera>(camera_);
        break;
    case Camera::Device:
    case Camera::VideoFile:
        source = std::make_unique<VideoCaptureSource>(sources_.cameraPath.toStdString(),
                                                      sources_.controls);
        break;
    case Camera::ImageFolder:
        source = std::make_unique<ImageFolderSource>(sources_.cameraPath.toStdString());
        break;
    }
    if (device && !atRest(loop_->state())) {
        if (why)
            *why = tr("stop sorting first: the calibration wizard needs the camera");
        return nullptr;
    }
    auto* worker = new CalibrationWorker(std::move(source), device);
    worker->moveToThread(calibrationThread_.get());
    if (device) {
        // The loop closes the device and only then lets the worker open it; if the loop has
        // begun sorting meanwhile, the wizard says so instead. The device goes back to the loop
        // when this worker, having closed it, goes (and only if this worker had it).
        // The answer reaches the worker through a signal: Qt drops it if the worker has gone.
        auto lent = std::make_shared<bool>(false); // touched in the loop's thread only
        const quint64 token = ++lendToken_;
        connect(this, &CellRuntime::cameraLendAnswered, worker,
                [worker, token](quint64 t, bool ok) {
                    if (t == token)
                        worker->grant(ok, ok ? QString()
                                             : tr("the loop began sorting and keeps the camera: "
                                                  "stop it, then close and reopen the wizard"));
                });
        QMetaObject::invokeMethod(
            loop_,
            [self = const_cast<CellRuntime*>(this), l = loop_, lent, token] {
                *lent = l->lendCamera(true);
                emit self->cameraLendAnswered(token, *lent);
            },
            Qt::QueuedConnection);
        connect(worker, &QObject::destroyed, loop_, [l = loop_, lent] {
            if (*lent)
                l->lendCamera(false);
        });
    }
    return worker;
}

QString CellRuntime::apply(const ui::ConnectionSettings& s, ui::MainWindow* window) {
    if (!atRest(loop_->state()))
        return tr("stop sorting first: sources change only while the loop is idle");
    // The camera is checked first: a refusal changes nothing, the controller included.
    using Camera = ui::ConnectionSettings::Camera;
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
    // The controller: another kind, or another port.
    const bool wantSim = s.serialPort.isEmpty();
    if (wantSim != (simulated_ != nullptr) || !wantSim)
        replaceController(wantSim, s.serialPort, s.baudRate, config_.map, window, std::nullopt);
    if (source) // the loop takes it over (and discards it if it is not idle)
        QMetaObject::invokeMethod(
            loop_, [l = loop_, camera = source.release()] { l->setCamera(camera); },
            Qt::QueuedConnection);
    sources_ = s;
    return {};
}

QString CellRuntime::applyCell(const CellFile& cell, ui::MainWindow* window) {
    if (!atRest(loop_->state()))
        return tr("stop sorting first: the cell changes only while the loop is idle");
    LoopConfig next = config_;
    applyCellFile(cell, next);
    replaceController(simulated_ != nullptr, sources_.serialPort, sources_.baudRate, next.map,
                      window, cell);
    return {}; // answered by window->cellApplied() or cellRefused()
}

ControllerSpec CellRuntime::controllerSpec(bool simulated, const QString& port, int baud,
                                           const ServoMap& map) const {
    ControllerSpec spec;
    spec.kind = simulated ? QStringLiteral("simulated") : QStringLiteral("ssc32");
    spec.port = port;
    spec.baudRate = baud;
    spec.map = map;
    spec.seed = options_.seed;
    spec.servoErrorDeg = options_.servoErrorDeg;
    spec.timeScale = options_.timeScale;
    return spec;
}

void CellRuntime::replaceController(bool simulated, const QString& port, int baud,
                                    const ServoMap& map, ui::MainWindow* window,
                                    std::optional<CellFile> cell) {
    ServoController* old = servos_;
    ControllerSpec spec = controllerSpec(simulated, port, baud, map);
    if (simulated_) // the same simulated arm: it stays where the old controller left it
        spec.startPulses = simulated_->generatedPulses();
    Result<std::unique_ptr<ServoController>> made = makeController(spec);
    if (!made) {
        const QString why = QString::fromStdString(made.error());
        if (window && cell)
            window->cellRefused(why);
        else if (window)
            window->logPanel()->append(LogLevel::Warning,
                                       tr("controller not changed: %1").arg(why));
        return;
    }
    ServoController* next = made.value().release();
    auto* nextSim = qobject_cast<SimulatedServoController*>(next);
    next->moveToThread(&servoThread_);
    // In the loop's thread, where its state cannot change under the check: the loop takes the
    // cell and the controller only at rest. Then the window switches over, and only then does
    // the old controller go (the window's timers read the simulated one).
    const QPointer<ui::MainWindow> w(window);
    QMetaObject::invokeMethod(
        loop_,
        [this, l = loop_, j = jogSolver_, old, next, nextSim, map, cell, w] {
            if (!atRest(l->state())) {
                next->deleteLater();
                QMetaObject::invokeMethod(
                    this,
                    [w, cell] {
                        const QString why = tr("the loop started before the change could be made; "
                                               "stop it and try again");
                        if (w && cell)
                            w->cellRefused(why);
                        else if (w)
                            w->logPanel()->append(LogLevel::Warning,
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
            l->setServos(next, nextSim);
            QMetaObject::invokeMethod(
                this,
                [this, old, next, nextSim, cell, w] {
                    servos_ = next;
                    simulated_ = nextSim;
                    if (cell) {
                        applyCellFile(*cell, config_);
                        cell_ = *cell;
                        cellPath_.clear();
                    }
                    if (w) {
                        w->setServos(next, nextSim);
                        if (cell)
                            w->cellApplied(*cell);
                    }
                    // Neither the loop nor the window holds the old controller now: it goes, in
                    // its own thread, and the new one connects after it there.
                    QMetaObject::invokeMethod(
                        old,
                        [old, next] {
                            old->disconnectController();
                            old->deleteLater();
                            next->connectController();
                        },
                        Qt::QueuedConnection);
                },
                Qt::QueuedConnection);
        },
        Qt::QueuedConnection);
}

} // namespace sorter::app
