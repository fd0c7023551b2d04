// The sorting loop: a worker object (moved to its own thread by the application) that takes a
// frame, detects, picks the next target, plans the pick and place, runs it on the servo
// controller and verifies it from the next frame. The next frame is taken on the arm's way to the
// bin, as soon as the arm's modelled outline (from the commanded poses, with a margin) leaves
// clear every fruit it knows of; fruit under the outline are not trusted until a clear frame
// shows them. From the bin the arm goes straight on to the next target; it returns to the
// waiting pose only when the table is empty, the loop stops or the view never clears. A state
// machine: Idle, Detecting, Picking, Placing, Homing, Paused, Faulted, EStopped. It reports its
// move events to its CellEnvironment, which in simulation answers them with the cell's physics;
// the loop itself does not know whether it runs on a simulated cell.
#pragma once

#include "cell/CellEnvironment.h"
#include "cell/CellTypes.h"
#include "cell/CycleVerdict.h"
#include "cell/TargetPicker.h"
#include "core/vision/ArmOutline.h"
#include "core/vision/EmptyTableLearner.h"
#include "io/CameraService.h"
#include "servo/ServoController.h"

#include <QElapsedTimer>
#include <QMutex>
#include <QObject>
#include <QTimer>

#include <atomic>
#include <memory>
#include <optional>
#include <vector>

namespace sorter {

class SortingLoop : public QObject {
    Q_OBJECT
  public:
    // `servos` lives in its own thread (or this one) and outlives the loop. `camera` is the
    // cell's camera service (shared with the calibration wizard's clients).
    SortingLoop(const LoopConfig& config, std::shared_ptr<CameraService> camera,
                ServoController* servos, QObject* parent = nullptr);
    ~SortingLoop() override;

    // What the loop learns beyond its camera and controller (a simulated cell's physics and
    // truth); a plain CellEnvironment (knowing nothing) until one is given. Before the loop
    // moves to its thread, or in that thread.
    void setEnvironment(std::unique_ptr<CellEnvironment> environment);
    const LoopConfig& config() const { return config_; }

    LoopState state() const { return state_.load(); }
    // Thread-safe copy.
    SortStatistics statistics() const;
    // The simulated cell as it is, and its layout (call at rest: the loop's thread changes them
    // while sorting). Nullopt on a real cell.
    std::optional<CellSnapshot> simulationSnapshot() const { return env_->snapshot(); }
    std::optional<CellLayout> simulatedLayout() const { return env_->layout(); }

  public slots:
    void start(); // from Idle or Paused
    void pause(); // after the current move
    void stop();  // after the current cycle
    void step();  // one fruit, then Idle
    void eStop(); // at once (also call the controller's emergencyStop() directly)
    void rearm(); // after an e-stop or a fault: enable the controller, back to Idle
    void resetStatistics();
    void setDetectorConfig(const sorter::DetectorConfig& config);
    void setTargetOrder(sorter::TargetOrder order);
    void setThumbnails(bool keep) { config_.thumbnails = keep; }
    // A calibration: the camera model detection locates and measures with.
    void setCameraModel(const sorter::CameraModel& camera);
    // Simulation: the fruit of the batches to come (a profile change).
    void setFruitKind(sorter::FruitKind kind);
    void grabLiveFrame(); // one frame for the view now
    // The table's colour in the last frame, as the white balance reads it: what to keep as its
    // calibrated colour (answered by tableColourMeasured()).
    void measureTableColour();
    // Simulation: a grey card laid on the table's free corner, or taken away (logged).
    void layGreyCard(bool lay);
    // Another camera (the service's source from now on) or controller, while at rest (atRest()).
    // Another camera ends the simulation of the cell's physics (it rendered the simulated table),
    // and so does a controller the environment cannot follow.
    void setCamera(sorter::FrameSource* camera);
    // (False, changing nothing, when not at rest.)
    bool setServos(sorter::ServoController* servos);
    // Another cell file (servo map, bins, waiting pose, base), while at rest; the application
    // gives the loop a controller built on the same servo map right after. Places given up are
    // tried again with the new arm (and counted again). False, changing nothing, when not at rest.
    bool setCell(const sorter::CellFile& cell);
    // The calibration wizard reads the camera through the service: while it does, the live view
    // waits and the loop does not start.
    bool cameraShared() const { return camera_->clients() > 0; }
    // Simulation: put `count` more fruit on the table (nothing on a real cell).
    void addFruit(int count);

  signals:
    // The table's mean colour (linear sRGB, r, g, b) in the last frame, or why there is none.
    void tableColourMeasured(bool ok, double r, double g, double b, const QString& why);
    void stateChanged(sorter::LoopState state, const QString& message);
    void liveFrame(const sorter::LiveFrame& frame);
    void cycleFinished(const sorter::CycleReport& report);
    // A finished test as it stands for good, for the records: at once, but for a fruit left
    // flagged, which is held while the same fruit may yet be taken (withdrawn then, never
    // recorded): until FlaggedReports::kMemory targets later, the table cleared, the statistics
    // reset or the loop at rest.
    void testRecorded(const sorter::CycleReport& report);
    void statisticsChanged(const sorter::SortStatistics& statistics);
    void cellChanged(const sorter::CellSnapshot& snapshot);
    void logMessage(sorter::LogLevel level, const QString& text);
    // The camera opened: what it set (a device's locked exposure...) and what it could not.
    void cameraOpened(const QString& description, const QString& note, const QString& warning);

  private:
    QString leftOnTable(const std::vector<Detection>& found) const;
    struct Target {
        Detection detection;
        Eigen::Vector3d baseMm;
        PickPlan plan;
        int fruitId = -1, trueGrade = -1, attempt = 1;
        int bin = -1, trueBin = -1; // where it was sent, and where it belongs (simulation)
        double trueDiameterMm = 0;
        bool trueColourKnown = false; // and the true colour (simulation)
        int trueStage = 0;
        double trueCci = 0;
        double heightOffsetMm = 0; // added to the grasp height
        bool positionedWell = false;
        bool unreachable = false; // left: no plan reaches it
        std::vector<std::uint8_t> thumbnailJpeg;
        CycleTiming timing; // its cycle's: the processing before it, the bound
        // The fruit of the frame it was chosen in (image discs): the frame for the next target
        // waits until the arm's outline is clear of them all.
        std::vector<Eigen::Vector3d> knownPx; // (u, v, radius)
    };
    // The true grade and bin of a found fruit, by the grading in force (simulation).
    void judge(Target& t) const;
    // What a frame says of a cycle: its verdict, and why a miss is not retried (when it is not).
    struct Judged {
        CycleVerdict verdict;
        QString notRetried;
    };
    struct Pending { // a cycle whose outcome the next frame tells
        Target target;
        CycleOutcome world; // what the environment saw of it
    };
    // Where the next cycle comes from, as the frame on the way to the bin said: not known (a
    // frame from over the bin when the cycle is over), the target chosen, or no fruit left (a
    // frame from the waiting pose).
    enum class After { Unknown, Next, Empty };
    // What the loop does once the arm is back at the waiting pose.
    enum class Then { Cycle, Idle, Pause };

    void setState(LoopState s, const QString& message);
    void log(LogLevel level, const QString& text);
    void beginCycle();
    void startCycle(Target t);
    bool openCamera(); // opens it, and logs what it set and what it could not
    // The frame into frame_, its detections into lastDetections_; `armAt`: the pulses the arm
    // generates as it is taken, when the loop knows them (a mark on the way to the bin).
    bool grab(double& detectMs, const std::optional<ServoPulses>& armAt = std::nullopt);
    // A frame for choosing: grabbed with the arm somewhere along `armPath` (commanded poses,
    // holding a fruit of `heldMm` when > 0); the detections clear of its outline go into
    // `trusted`, the indices of the others into hidden_.
    bool takeFrame(const std::vector<ServoAngles>& armPath, double heldMm,
                   std::vector<Detection>& trusted, double& detectMs,
                   const std::optional<ServoPulses>& armAt = std::nullopt);
    ArmOutline outlineOf(const std::vector<ServoAngles>& armPath, double heldMm) const;
    void publishFrame(const std::vector<Detection>& detections, int target, double detectMs);
    Judged judgeFrom(const Target& t, const CycleOutcome& world,
                     const std::vector<Detection>& detections) const;
    void settle(const Target& t, const Judged& j, const std::vector<Detection>& detections);
    void record(const Target& t, const Judged& j, const CycleOutcome& world);
    void verify(const std::vector<Detection>& detections); // pending_, from this frame
    // `final`: recorded at once (else held in leftFlagged_ by the caller).
    CycleReport finishTest(const Target& t, bool grasped, int bin, const std::string& reason,
                           bool final = true);
    // The held reports of fruit left flagged, recorded now, and forgotten.
    void recordLeftFlagged();
    std::optional<Target> chooseTarget(const std::vector<Detection>& detections,
                                       const ServoAngles& from, int& chosen);
    void identify(Target& t) const; // the environment's fruit behind a detection
    // The cycle's moves: the next one out, one step's end reached, the frame for the next target
    // on the way to the bin, the cycle over.
    void sendRun();
    void placeFrameMark();
    void stepDone(std::size_t step);
    void prepareNext();
    void finishCycle();
    // `arrived`: the arm has just finished its way there (whatever a coarse read-back says).
    void goHome(Then then, const QString& message = {}, bool arrived = false);
    bool atWaitingPose() const;
    void stateForStep(StepKind kind);
    void onMoveFinished(const sorter::MoveResult& result);
    void onSegmentReached(quint64 id, int index);
    void onServoState(sorter::ServoState state, const QString& message);
    void resetCycle();  // no cycle, no next target, no move awaited
    void watchServos(); // the controller's moves, marks and states reach this loop
    void sendMove(const QList<ServoSegment>& segments); // the next move id, in flight
    void dropNext(); // the next target will not be taken now (a retry stays one)
    void publishCell();
    void liveTick();
    void startLive();
    bool refill();                  // the environment's next batch, shown
    ServoAngles armNow() const;     // the commanded pose the controller last reported
    double processingClock() const; // CPU seconds of this thread and the detector's workers
    struct Clocks {
        double wallS = 0, cpuS = 0;
    };
    Clocks cameraClocks_; // spent reading the camera so far (and drawing the simulated arm)

    LoopConfig config_;
    std::shared_ptr<CameraService> camera_;
    ServoController* servos_;
    std::unique_ptr<CellEnvironment> env_; // after camera_: it may refer to the camera's scene
    Detector detector_;
    bool calibrated_ = false; // a calibration was given (setCameraModel)
    EmptyTableLearner emptyTable_;
    QElapsedTimer emptyTableClock_;
    std::vector<Detection> tableCheck_; // detections without the empty table (see grab)
    // Tells the operator when the table's colour drifts from its calibration (the light).
    void warnOfTableDrift();
    void warnOfGreyCard();
    void learnEmptyTable();
    void forgetEmptyTable();
    QTimer* liveTimer_ = nullptr;

    std::atomic<LoopState> state_{LoopState::Idle};
    bool shownShared_ = false; // the log said the wizard has the camera
    QString haltReason_;       // why the loop stops after this cycle (a verdict it cannot retry)
    bool pauseRequested_ = false, stopRequested_ = false, singleStep_ = false;
    std::optional<Target> current_;
    std::optional<Pending> pending_;
    std::optional<Target> retry_; // a missed fruit to take again first
    bool rearming_ = false;
    // The cycle under way: its moves (runs of steps), the one out now, the first step of it not
    // yet passed, and where each step of it ends (the move's segment index).
    std::vector<StepRun> runs_;
    std::size_t runIndex_ = 0, stepNext_ = 0;
    std::vector<std::pair<int, std::size_t>> stepEnds_; // (segment, step) of the move out
    int frameMark_ = -1;    // segment of the last move after which the next frame is taken
    double afterMarkS_ = 0; // the planned motion from that mark to the cycle's end
    std::vector<ServoAngles> afterMarkPath_; // the poses the frame may show the arm at
    std::optional<ServoPulses> markPulses_;  // where the arm is at the mark
    std::optional<Judged> judged_; // the cycle under way, judged from the frame on the way
    After after_ = After::Unknown;
    std::optional<Target> next_;
    bool homing_ = false;
    Then afterHome_ = Then::Cycle;
    QString afterHomeMessage_;
    std::optional<ServoAngles> releasedAt_; // where the last cycle let go (the bound's start)
    quint64 moveId_ = 0;
    bool moveInFlight_ = false;
    std::vector<int> hidden_;               // detections of the last frame under the arm's outline
    std::vector<ServoAngles> inFlightPath_; // the poses the move out now sweeps
    // Time spent between cycles (ways to the waiting pose, frames that chose nothing): the next
    // cycle's.
    double homeMotionS_ = 0, lostProcessingS_ = 0;
    double inFlightHeldMm_ = 0;
    // Which fruit next; it remembers the places of fruit left on the table.
    TargetPicker picker_;
    PickerConfig pickerConfig() const;
    double graspHeightCorrectionMm_ = 0; // learned from retries that succeeded

    Frame frame_;
    std::vector<Detection> lastDetections_;
    QElapsedTimer fpsClock_;
    double fps_ = 0;

    mutable QMutex statsMutex_;
    SortStatistics stats_;
    // Fruit reported left flagged, while the same fruit may yet be taken (see FlaggedReports).
    FlaggedReports leftFlagged_;
    // The table's colour far from its calibrated colour has been told (warnOfTableDrift).
    bool tableDriftWarned_ = false;
    // The grey card's state as told in the log.
    static constexpr int kCardFrames = 20;
    int cardBadFrames_ = 0, cardGoodFrames_ = 0;
    bool cardWarned_ = false;
};

} // namespace sorter
