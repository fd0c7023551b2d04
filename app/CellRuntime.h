// The application's wiring: the servo controller in its thread, the sorting loop in another, the
// camera the loop owns; built for the simulation by default and rebuilt when the operator picks
// another camera or serial port. The only place (with main.cpp) that creates threads.
#pragma once

#include "io/CellFile.h"
#include "servo/ControllerFactory.h"
#include "ui/MainWindow.h"

#include <atomic>
#include <memory>
#include <optional>

#include <QObject>
#include <QThread>

namespace sorter::app {

struct RuntimeOptions {
    std::uint64_t seed = 1;
    int initialFruit = 8;
    int width = 1000, height = 750; // synthetic camera
    double servoErrorDeg = 3.0;
    double timeScale = 1.0; // the simulated servos' clock
    int liveFps = 10;
    bool autoStart = true;        // in simulation: start sorting as soon as the arm is enabled
    std::optional<CellFile> cell; // the servo map, bins, waiting pose, base; else the defaults
    QString cellPath;             // the file it came from
};

class CellRuntime : public QObject {
    Q_OBJECT
  public:
    explicit CellRuntime(const RuntimeOptions& options, QObject* parent = nullptr);
    ~CellRuntime() override;

    ui::CellHandles handles() const;
    // Connects and enables the controller; in simulation starts sorting when enabled.
    void start();
    // Another camera or controller. Empty, or why it was refused.
    QString apply(const ui::ConnectionSettings& settings, ui::MainWindow* window);
    // Another cell (servo map, bins, waiting pose, base), while the loop is at rest: the loop
    // and the jog take it, on a new controller of the same kind built on its servo map (to be
    // enabled again). Empty when asked (the window hears cellApplied() or cellRefused()), or why
    // it was refused at once (nothing changed then).
    QString applyCell(const CellFile& cell, ui::MainWindow* window);
    // The window's Apply sources goes to apply(); a refusal is logged in the window.
    void attach(ui::MainWindow* window);
    // A worker for the calibration wizard, in the calibration thread, over the camera now chosen:
    // the simulation's board camera, the same video or folder, or the line's camera device (lent
    // by the loop until the worker goes). Null, with the reason, when the loop cannot lend it.
    CalibrationWorker* newCalibrationWorker(QString* why) const;

  signals:
    void sourcesApplied(const sorter::ui::ConnectionSettings& settings);
    // From the loop's thread: whether the camera lend `token` was granted.
    void cameraLendAnswered(quint64 token, bool granted);

  public:
    SortingLoop* loop() const { return loop_; }
    ServoController* servos() const { return servos_; }

  private:
    // The controller the window's sources ask for: the simulation, or an SSC-32 on `port`.
    ControllerSpec controllerSpec(bool simulated, const QString& port, int baud,
                                  const ServoMap& map) const;
    // A new controller of that kind on `map`, with `cell` (when given) for the loop and the jog;
    // taken in the loop's thread only if the loop is at rest there.
    void replaceController(bool simulated, const QString& port, int baud, const ServoMap& map,
                           ui::MainWindow* window, std::optional<CellFile> cell);

    RuntimeOptions options_;
    CellFile cell_; // the cell in use, and its file (empty: edited in the Cell tab, or built in)
    QString cellPath_;
    LoopConfig config_;
    CameraModel camera_;
    QThread servoThread_, loopThread_;
    std::unique_ptr<QThread> calibrationThread_;
    ui::ConnectionSettings sources_; // as last applied
    mutable std::atomic<quint64> lendToken_{0};
    ServoController* servos_ = nullptr;
    SimulatedServoController* simulated_ = nullptr;
    SortingLoop* loop_ = nullptr;
    JogSolver* jogSolver_ = nullptr; // in the loop's thread
    bool autoStarted_ = false;
};

} // namespace sorter::app
