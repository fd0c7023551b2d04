// The cell: the only place that builds and wires the threads, the camera, the servo controller, the
// sorting loop and the jog's solver. The window, `sorter-cli run-sim` and the tests drive this one
// object. It lives in its owner's thread (the GUI's), takes requests there and answers with
// signals that carry values only; nothing outside it holds a pointer to a worker or calls one
// across threads. emergencyStop() is callable from any thread and reaches the wire at once.
#pragma once

#include "cell/CellTypes.h"
#include "records/RecordKeeper.h"
#include "servo/ControllerFactory.h"
#include "servo/ServoController.h"

#include <QObject>
#include <QThread>

#include <atomic>
#include <memory>
#include <optional>

class QTimer;

namespace sorter {

class CameraService;
class Documents;
class FrameSource;

class ArmCalibrationWorker;
struct ArmRunReport;
struct ArmRunShared;
class CalibrationWorker;
class JogSolver;
class SimulatedServoController;
class SortingLoop;

struct CellSetup {
    LoopConfig config;
    CameraModel camera = CameraModel::paper(); // the synthetic camera's model
    CellFile cellFile;                         // the cell the arm runs on (shown, and re-applied)
    // The simulation: scene, servo errors and the claw's physics, all from these seeds.
    std::uint64_t seed = 1, worldSeed = 1;
    double servoErrorDeg = 3.0;
    // The simulated arm's base, set down off the cell file's place by up to this much (drawn
    // from `seed`); the arm's calibration finds it.
    double baseErrorMm = 0, baseErrorDeg = 0;
    double timeScale = 1.0; // the simulated servos' clock
    // The simulation's first batch, put on the table by begin(): after the grading the window
    // restores or is given, so a table grading by colour has fruit of every ripeness at once.
    int initialFruit = 0;
    // Simulated controller: enable it as soon as it has connected, and start sorting the first
    // time it is enabled.
    bool autoEnable = true, autoStart = false;
    // The records: a record per finished test in this SQLite file, under this cell's name. Empty:
    // none kept. When a file is given, sorting starts only while the records can be written.
    QString recordsPath;
    QString cellName;
    // With a records file: every record also goes to the packing line's server, through the
    // file's outbox (sent when the server is there; sorting never waits for it).
    std::optional<LineServerSpec> lineServer;
};

class Cell : public QObject {
    Q_OBJECT
  public:
    explicit Cell(const CellSetup& setup, QObject* parent = nullptr);
    ~Cell() override; // the arm stopped where it is, the port let go, the threads ended

    // What the cell knows now: the loop's state as its signals have told it in this thread (so
    // that every report sent before it has arrived too), and thread-safe copies.
    LoopState loopState() const;
    ServoState servoState() const;
    QString servoMessage() const;
    ServoPulses servoPulses() const; // the last pulses known to be generated
    SortStatistics statistics() const;
    bool simulatedController() const { return simulated_ != nullptr; }
    // The calibration wizard (or another client of shareCamera()) reads the camera: the live view
    // waits and the loop does not start.
    bool cameraShared() const;
    // The controller kinds an operator may choose, in the factory's order.
    static QList<ControllerChoice> controllerChoices();
    const SourceSettings& sources() const { return sources_; }
    const LoopConfig& config() const { return config_; }
    const CellFile& cellFile() const { return cellFile_; }
    // The simulation's truth: each servo's static error (deg); none on hardware.
    std::optional<std::array<double, kServoCount>> servoErrorsDeg() const;
    // The simulated cell's layout (where the base stands); none once the simulation has gone.
    std::optional<CellLayout> simulatedLayout() const;
    ServoPulses simulatedPulses() const; // what the simulated board generates (0 on hardware)
    ServoAngles simulatedAngles() const; // where the simulated arm really is (servo error in)
    // The simulated table and bins; ask at rest. None on hardware.
    std::optional<CellSnapshot> simulationSnapshot() const;

    // A calibration worker, in the calibration thread, over the camera now chosen: the
    // simulation's board camera, the same video or folder, or the line's camera device (read
    // through the cell's camera service). Null, with the reason, while the loop sorts.
    CalibrationWorker* newCalibrationWorker(QString* why);
    // The cell's camera as a frame source for another thread (the calibration worker's, for a
    // device): refused while the loop sorts; while it exists the loop does not start.
    std::unique_ptr<FrameSource> shareCamera();
    // The arm's camera-based calibration over `poses` poses, in the calibration thread, on the
    // enabled controller and the cell's camera (the simulation: one that sees the marker where
    // the simulated arm really holds it). Null, with the reason, unless the loop is at rest and
    // no other run is under way. While it exists the cell refuses jogs, sorting, and another
    // controller or cell file. Started by its run() slot (queued); it tells when it has ended.
    ArmCalibrationWorker* newArmCalibrationWorker(int poses, QString* why);
    bool armCalibrating() const { return armCalibrating_.load(); }
    // The simulated base's place on the table (its truth); none on hardware.
    std::optional<CellLayout> simulatedBase() const;
    // Whether records are kept (a records file was given), and the last the keeper said of them.
    bool keepsRecords() const { return !setup_.recordsPath.isEmpty(); }
    const RecordsView& records() const { return recordsView_; }
    // The profiles, grade tables and calibrations the operator opens and saves, read and written
    // off the caller's thread (in this object's thread; answers by its signals).
    Documents* documents() const { return documents_; }

  public slots:
    // Puts the first batch on the simulated table, connects the controller and takes a first
    // frame for the view.
    void begin();
    void start();
    void pause();
    void stop();
    void step();
    void rearm();
    void resetStatistics();
    void addFruit(int count); // simulation
    void connectController();
    void disconnectController();
    void enableController();
    // Thread-safe: the controller's stop goes out from the calling thread, then the loop drops
    // its cycle.
    void emergencyStop();
    // One move to `target`, only while the loop is idle or paused; a refusal is logged.
    void jog(const sorter::ServoAngles& target);
    void jogCartesian(const sorter::CartesianJog& request);
    void setGrading(const sorter::DetectorConfig& config);
    void setTargetOrder(sorter::TargetOrder order);
    // Keep a small picture of each fruit with its record (LoopConfig::thumbnails).
    void setThumbnails(bool keep);
    void setCameraModel(const sorter::CameraModel& camera);
    void setFruitKind(sorter::FruitKind kind);
    void grabFrame(); // one frame for the view now
    // The table's colour now, to keep as its calibrated colour (tableColourMeasured()).
    void measureTableColour();
    // Simulation: lay a grey card on the simulated table (or take it away); on hardware nothing.
    void layGreyCard(bool lay);
    // Lots and the records' files (answered by recordsChanged() and recordsSaved()).
    void openLot(const QString& name, const QString& grower, const QString& variety,
                 const QString& note);
    void closeLot();
    void exportRecords(qint64 lotId, const QString& csvPath);
    void saveLotReport(qint64 lotId, const QString& path); // .pdf, .html or .htm

  public:
    // Another camera or controller, only at rest. Empty, or why it was refused (nothing changed
    // then); sourcesApplied() follows when the change is made.
    QString applySources(const SourceSettings& sources);
    // Another cell (servo map, bins, waiting pose, base), only at rest: the loop and the jog
    // take it, on a new controller of the same kind built on its servo map (to be enabled
    // again). Answered by cellApplied() or cellRefused().
    void applyCell(const CellFile& cell);
    // A calibration's result into the cell file now in use (the base's pose, the servos' zeros,
    // the record), applied as applyCell() does: the new file, or why not (nothing changed). Like
    // applyCell(), the loop takes it asynchronously: cellApplied() or cellRefused() follows.
    Result<CellFile> applyArmCalibration(const ArmRunReport& report, const QString& dateUtc);

  signals:
    void tableColourMeasured(bool ok, double r, double g, double b, const QString& why);
    void loopStateChanged(sorter::LoopState state, const QString& message);
    void servoStateChanged(sorter::ServoState state, const QString& message);
    void liveFrame(const sorter::LiveFrame& frame);
    void cycleFinished(const sorter::CycleReport& report);
    // The same for the records: a fruit left flagged only once it stays left (see
    // SortingLoop::testRecorded).
    void testRecorded(const sorter::CycleReport& report);
    void statisticsChanged(const sorter::SortStatistics& statistics);
    void cellChanged(const sorter::CellSnapshot& snapshot);
    void logMessage(sorter::LogLevel level, const QString& text);
    void cameraOpened(const QString& description, const QString& note, const QString& warning);
    // The simulated arm where it really is (servo error included), 30 times a second.
    void armMoved(const sorter::ServoAngles& actual);
    void jogAnswered(const sorter::CartesianJogAnswer& answer);
    void poseChanged(const sorter::ArmPose& pose);
    // The controller was replaced (another port, the simulation, another cell).
    void controllerReplaced(bool simulated);
    void sourcesApplied(const sorter::SourceSettings& sources);
    void cellApplied(const sorter::CellFile& cell);
    void cellRefused(const QString& why);
    void recordsChanged(const sorter::RecordsView& view);
    void recordsSaved(const QString& path, const QString& error);

  private:
    ControllerSpec controllerSpec(const QString& kind, const QString& port, int baud,
                                  const ServoMap& map) const;
    // A new controller of that kind on `map`, with `cell` (when given) for the loop and the jog;
    // taken in the loop's thread only if the loop is at rest there.
    void replaceController(const QString& kind, const QString& port, int baud, const ServoMap& map,
                           std::optional<CellFile> cell);
    void watch(ServoController* servos);
    void startRecords();
    void startLineSender();
    void onRecords(const RecordsView& view);
    void recordCycle(const CycleReport& report);
    template <class F> void toRecords(F f);
    template <class F> void toLoop(F f);

    CellSetup setup_;
    LoopConfig config_;
    CellFile cellFile_;
    SourceSettings sources_; // as last applied
    QThread servoThread_, loopThread_, recordsThread_;
    std::unique_ptr<QThread> lineThread_; // made with the sender
    RecordKeeper* records_ = nullptr;     // in recordsThread_; null when no records are kept
    LineSender* sender_ = nullptr;        // in lineThread_; null without a line server
    RecordsView recordsView_;
    bool recordsHeard_ = false; // the keeper has answered once (the file opened, or not)
    bool startWhenRecords_ = false;
    std::unique_ptr<QThread> calibrationThread_;
    // In servoThread_; read from any thread (emergencyStop), written in this one.
    std::atomic<ServoController*> servos_{nullptr};
    QList<ServoController*> retired_;               // replaced controllers, deleted with the cell
    SimulatedServoController* simulated_ = nullptr; // the same, when it is the simulation
    std::shared_ptr<CameraService> camera_;         // the loop reads it in loopThread_
    SortingLoop* loop_ = nullptr;                   // in loopThread_
    JogSolver* jogSolver_ = nullptr;                // in loopThread_
    QTimer* armTimer_ = nullptr;
    Documents* documents_ = nullptr; // a child: in this object's thread
    QList<QMetaObject::Connection> servoConnections_;
    quint64 jogId_ = quint64(1) << 40; // distinct from the loop's move ids
    LoopState shownState_ = LoopState::Idle;
    bool autoStarted_ = false, firstController_ = true;
    CameraModel cameraModel_; // what the loop measures through (as last set)
    CellLayout armStands_;    // the simulated base's true place
    std::atomic<bool> armCalibrating_{false};
    std::shared_ptr<ArmRunShared> armRun_; // the last run's cancel flag
};

} // namespace sorter
