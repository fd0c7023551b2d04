// The application's cell: a start's options into the Cell, and the window's view of it.
#include "CellRuntime.h"

#include "ui/LogPanel.h"

#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
#include <QStandardPaths>

namespace sorter::app {

CellRuntime::CellRuntime(const RuntimeOptions& options, QObject* parent)
    : QObject(parent), options_(options),
      camera_(CameraModel::paper().scaledTo(options.width, options.height)) {
    CellSetup setup;
    LoopConfig& config = setup.config;
    config.detector.grading.mode =
        GradingMode::Paper; // the paper's thresholds, as an operator knows them
    config.liveFps = options.liveFps;
    config.thumbnails = options.thumbnails;
    config.batchSpec.seed = options.seed;
    config.batchSpec.varyLighting = false;
    // The simulated fruit's shape until a profile says otherwise.
    config.detector.shape = flatteningOf(config.batchSpec);
    setup.cellFile = options.cell ? *options.cell : CellFile::defaults(config.arm);
    cellPath_ = options.cell ? options.cellPath : QString();
    if (options.cell)
        applyCellFile(*options.cell, config);
    setup.camera = camera_;
    setup.seed = setup.worldSeed = options.seed;
    setup.servoErrorDeg = options.servoErrorDeg;
    setup.baseErrorMm = options.baseErrorMm;
    setup.baseErrorDeg = options.baseErrorDeg;
    setup.timeScale = options.timeScale;
    setup.initialFruit = options.initialFruit;
    setup.autoEnable = true;
    setup.autoStart = options.autoStart;
    setup.recordsPath = options.recordsPath;
    setup.cellName = options.cellName;
    setup.lineServer = options.lineServer;
    cell_ = std::make_unique<Cell>(setup);
    connect(cell_.get(), &Cell::sourcesApplied, this, &CellRuntime::sourcesApplied);
}

CellRuntime::~CellRuntime() = default;

ui::CellHandles CellRuntime::handles() const {
    ui::CellHandles h;
    h.cell = cell_.get();
    h.cellPath = cellPath_;
    h.camera = camera_;
    h.viewMm = visibleTableArea(camera_, 0.0);
    // Shipped profiles: installed beside the binary's prefix (a package), else the source
    // tree's (a build); then the operator's own.
    const QString installed = QDir::cleanPath(QCoreApplication::applicationDirPath() +
                                              QStringLiteral("/../share/sorter/profiles"));
    h.profileFolders << (QFileInfo(installed).isDir()
                             ? installed
                             : QStringLiteral(SORTER_SOURCE_RESOURCES "/profiles"))
                     << QStandardPaths::writableLocation(QStandardPaths::AppLocalDataLocation) +
                            QStringLiteral("/profiles");
    // "Open table..." starts in the shipped grade tables, beside the first shipped profiles
    // folder that exists.
    for (const QString& f : h.profileFolders) {
        const QString grades = QDir::cleanPath(QDir(f).filePath(QStringLiteral("../grades")));
        if (QFileInfo(grades).isDir()) {
            h.gradeTableFolder = grades;
            break;
        }
    }
    const QString data = QStandardPaths::writableLocation(QStandardPaths::AppLocalDataLocation);
    h.calibrationPath = data + QStringLiteral("/calibration.yaml");
    return h;
}

void CellRuntime::start() {
    cell_->begin();
}

QString CellRuntime::apply(const SourceSettings& settings) {
    return cell_->applySources(settings);
}

void CellRuntime::attach(ui::MainWindow* window) {
    connect(window, &ui::MainWindow::sourcesChangeRequested, this,
            [this, window](const SourceSettings& s) {
                if (const QString e = apply(s); !e.isEmpty())
                    window->logPanel()->append(LogLevel::Warning, e);
            });
    connect(window, &ui::MainWindow::cellUseRequested, cell_.get(), &Cell::applyCell);
}

} // namespace sorter::app
