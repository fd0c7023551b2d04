// The application's cell: the options of a start into the Cell's set-up, the window's view of it,
// and the window's requests to it. The Cell owns the threads and the workers.
#pragma once

#include "cell/Cell.h"
#include "io/CellFile.h"
#include "ui/MainWindow.h"

#include <QObject>

#include <memory>
#include <optional>

namespace sorter::app {

struct RuntimeOptions {
    std::uint64_t seed = 1;
    int initialFruit = 8;
    int width = 1000, height = 750; // synthetic camera
    double servoErrorDeg = 3.0;
    // The simulated base set down off where the cell file puts it, by up to this much (seeded),
    // for the arm's calibration to find (0: where the file says).
    double baseErrorMm = 0, baseErrorDeg = 0;
    double timeScale = 1.0; // the simulated servos' clock
    int liveFps = 10;
    bool autoStart = true;        // in simulation: start sorting as soon as the arm is enabled
    std::optional<CellFile> cell; // the servo map, bins, waiting pose, base; else the defaults
    QString cellPath;             // the file it came from
    // The records: a record per finished test in this SQLite file (empty: none kept), under this
    // cell's name (empty: the computer's name).
    QString recordsPath;
    QString cellName;
    std::optional<LineServerSpec> lineServer; // the packing line's server, with records
    bool thumbnails = false;                  // a picture of each fruit with its record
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
    QString apply(const SourceSettings& settings);
    // The window's Apply sources and Use now go to the cell; a refusal is logged in the window.
    void attach(ui::MainWindow* window);
    Cell* cell() const { return cell_.get(); }

  signals:
    void sourcesApplied(const sorter::SourceSettings& settings);

  private:
    RuntimeOptions options_;
    QString cellPath_;
    CameraModel camera_;
    std::unique_ptr<Cell> cell_;
};

} // namespace sorter::app
