// The values the cell publishes and takes: the loop's states, its configuration, the frames for
// the view, the drawing's snapshot, log levels and the jog's requests and answers. No worker here:
// whoever shows the cell (the window, the command line, a test) includes this and cell/Cell.h.
#pragma once

#include "cell/CellLayout.h"
#include "cell/SortStatistics.h"
#include "cell/TargetPicker.h"
#include "core/ArmModel.h"
#include "core/CameraModel.h"
#include "core/motion/PickPlace.h"
#include "core/motion/ServoMap.h"
#include "core/vision/ArmOutline.h"
#include "core/vision/Detector.h"
#include "core/vision/SyntheticScene.h"
#include "io/CameraControls.h"
#include "io/CellFile.h"

#include <QMetaType>
#include <QString>

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace sorter {

enum class LoopState { Idle, Detecting, Picking, Placing, Homing, Paused, Faulted, EStopped };
// The state's name for files, JSON and logs read by programs ("idle"), and the same word for a
// person in the window's language.
const char* loopStateName(LoopState state);
QString loopStateWord(LoopState state);
// A grade's name for a person: the paper mode's (small, medium, large) in the window's language,
// a grade table's as the table names it.
QString gradeWord(const std::string& name);
// Not sorting and not in a paused cycle: Idle, Faulted or E-stopped. Only then may the camera,
// the controller or the camera's loan to the calibration wizard change.
constexpr bool atRest(LoopState s) {
    return s == LoopState::Idle || s == LoopState::Faulted || s == LoopState::EStopped;
}

struct LoopConfig {
    ArmModel arm = ArmModel::paper();
    ServoMap map = ServoMap::defaults(ArmModel::paper());
    PickPlaceConfig pick;
    CellLayout layout;
    DetectorConfig detector;
    TargetOrder order = TargetOrder::SoonestFirst;
    int maxAttempts = 3; // a fruit still on the table after this many is left, with the reason
    // A retry grasps higher, then lower, by this step; the height at which a retry succeeds is
    // kept for the fruit after (the servos' static error shifts the claw's height systematically).
    double retryHeightStepMm = 10;
    bool learnGraspHeight = true;
    // Learn the empty table from still frames with no fruit (Idle or waiting for fruit), refresh
    // it while the table stays clear, and measure fruit against it.
    bool learnEmptyTable = true;
    double matchRadiusMm = 20; // a detection this close to the last target is that fruit
    // The arm as the camera sees it, and the margin of its modelled outline: what the servos'
    // static error (3 deg at 280 mm of reach is 15 mm) and the camera's error may move it by.
    ArmBody body;
    double outlineMarginMm = 25;
    // A frame asked for as the arm passes a point shows it at most this much later on its way
    // (the camera's next frame and its delivery).
    double frameLatencyS = 0.15;
    int liveFps = 10; // frames for the view between and during cycles; 0: none
    // Keep a small picture of each fruit with its record (a JPEG of at most kThumbnailPx square,
    // cut from the frame it was chosen in). Off by default: about 3 kB a fruit.
    bool thumbnails = false;
    static constexpr int kThumbnailPx = 96;
    // Simulation: fruit arrive in batches of this many while fewer than `totalFruit` have come
    // (0: the table is not refilled).
    int batchSize = 6;
    int totalFruit = 0;
    SceneSpec batchSpec;

    std::string validate() const;
};

// The cell file's servo map, bins, waiting pose, gripper and base, into a loop configuration.
void applyCellFile(const CellFile& cell, LoopConfig& config);

// What the view shows: the frame, its detections, the next target.
struct LiveFrame {
    // The frame for display, reduced in the loop's thread to at most kMaxDisplayWidth pixels
    // across (so that the GUI thread converts and paints a bounded image whatever the camera);
    // not shared with the camera. Detections stay in full-resolution pixels.
    static constexpr int kMaxDisplayWidth = 1600;
    cv::Mat bgr;
    double displayScale = 1.0; // display pixels per frame pixel
    cv::Size frameSize;        // the full frame's (empty: that of bgr)
    std::vector<Detection> detections;
    int targetIndex = -1;
    std::int64_t sequence = -1;
    double detectMs = 0;
    double fps = 0;
    // Detections under the arm's modelled outline (not trusted until a clear frame shows them).
    std::vector<int> underArm;
    // Where the arm really was in the frame, when the cell knows it (simulation).
    std::optional<ServoAngles> armSeen;
};

// What the drawing of the simulated cell shows.
struct CellSnapshot {
    ServoAngles actual;
    std::optional<SceneFruit> held;
    std::array<int, 3> binCounts{};
    std::vector<SceneFruit> onTable;
    int dropped = 0;                                       // released over no bin
    std::array<std::vector<SceneFruit>, kBinCount> inBins; // what each bin holds
};

enum class LogLevel { Debug, Info, Warning, Error };

// A Cartesian jog: where the tool should go, solved in the cell's thread.
struct CartesianJog {
    quint64 id = 0;
    Eigen::Vector3d positionMm = Eigen::Vector3d::Zero(); // tool point, base frame
    double pitchDeg = -90;
    ServoAngles from; // where the arm is: seeds the IK's choice; the gripper stays as it is
};

struct CartesianJogAnswer {
    quint64 id = 0;
    bool ok = false;
    ServoAngles target;
    double reachedPitchDeg = 0;
    QString message; // why not (ok == false), or a note on what was reached instead
};

struct ArmPose {
    bool known = false;
    QString why; // when not known
    ServoAngles angles;
    Eigen::Vector3d toolMm = Eigen::Vector3d::Zero();
    double toolPitchDeg = 0;
};

// Where the cell's frames and motion come from: the camera, and the servo controller.
struct SourceSettings {
    enum class Camera { Synthetic, Device, VideoFile, ImageFolder };
    Camera camera = Camera::Synthetic;
    QString cameraPath;             // device ("0", "/dev/video0"), file or folder
    CameraControlSettings controls; // a device's exposure, gain and white balance
    // The servo controller: a kind of servo/ControllerFactory ("simulated", "ssc32", ...); empty:
    // "simulated" without a port, "ssc32" with one (as settings written before kinds read).
    QString controller;
    QString serialPort; // for kinds on a port: any path ("/dev/ttyUSB0", a pty)
    qint32 baudRate = 115200;
    QString controllerKind() const {
        if (!controller.isEmpty())
            return controller;
        return serialPort.isEmpty() ? QStringLiteral("simulated") : QStringLiteral("ssc32");
    }
};

// A servo controller the operator may choose: a kind of servo/ControllerFactory as a value.
struct ControllerChoice {
    QString name;        // "ssc32"
    QString description; // "Lynxmotion SSC-32 / SSC-32U on a serial port"
    bool onPort = false;
    int defaultBaud = 115200;
};

void registerLoopMetaTypes();
void registerJogMetaTypes();

} // namespace sorter

Q_DECLARE_METATYPE(sorter::LoopState)
Q_DECLARE_METATYPE(sorter::LiveFrame)
Q_DECLARE_METATYPE(sorter::CycleReport)
Q_DECLARE_METATYPE(sorter::SortStatistics)
Q_DECLARE_METATYPE(sorter::CellSnapshot)
Q_DECLARE_METATYPE(sorter::LogLevel)
Q_DECLARE_METATYPE(sorter::DetectorConfig)
Q_DECLARE_METATYPE(sorter::TargetOrder)
Q_DECLARE_METATYPE(sorter::CameraModel)
Q_DECLARE_METATYPE(sorter::CartesianJog)
Q_DECLARE_METATYPE(sorter::CartesianJogAnswer)
Q_DECLARE_METATYPE(sorter::ArmPose)
Q_DECLARE_METATYPE(sorter::SourceSettings)
