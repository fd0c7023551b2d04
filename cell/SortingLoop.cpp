// The sorting loop's state machine. Everything here runs in the loop's thread; the servo
// controller answers through queued signals, so this thread never waits on the arm.
#include "SortingLoop.h"

#include "cell/CycleVerdict.h"

#include "core/Angles.h"
#include "core/Text.h"

#include <QCoreApplication>
#include <QDateTime>
#include <QMetaObject>
#include <QMutexLocker>
#include <QScopeGuard>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

namespace sorter {

namespace {

// The fruit cut from `bgr`: a square twice its diameter about its centre, scaled to at most
// LoopConfig::kThumbnailPx, as JPEG (empty when there is nothing to cut).
std::vector<std::uint8_t> thumbnailOf(const cv::Mat& bgr, const Detection& d) {
    if (bgr.empty() || d.diameterPx <= 0)
        return {};
    const int side = std::max(8, int(std::lround(2 * d.diameterPx)));
    const cv::Rect want(int(std::lround(d.centroidPx.x())) - side / 2,
                        int(std::lround(d.centroidPx.y())) - side / 2, side, side);
    const cv::Rect cut = want & cv::Rect(0, 0, bgr.cols, bgr.rows);
    if (cut.area() <= 0)
        return {};
    cv::Mat small;
    const double scale = std::min(1.0, double(LoopConfig::kThumbnailPx) / side);
    cv::resize(bgr(cut), small, cv::Size(), scale, scale, cv::INTER_AREA);
    std::vector<std::uint8_t> jpeg;
    cv::imencode(".jpg", small, jpeg, {cv::IMWRITE_JPEG_QUALITY, 80});
    return jpeg;
}

} // namespace

const char* loopStateName(LoopState state) {
    switch (state) {
    case LoopState::Idle:
        return QT_TRANSLATE_NOOP("LoopState", "idle");
    case LoopState::Detecting:
        return QT_TRANSLATE_NOOP("LoopState", "detecting");
    case LoopState::Picking:
        return QT_TRANSLATE_NOOP("LoopState", "picking");
    case LoopState::Placing:
        return QT_TRANSLATE_NOOP("LoopState", "placing");
    case LoopState::Homing:
        return QT_TRANSLATE_NOOP("LoopState", "homing");
    case LoopState::Paused:
        return QT_TRANSLATE_NOOP("LoopState", "paused");
    case LoopState::Faulted:
        return QT_TRANSLATE_NOOP("LoopState", "faulted");
    case LoopState::EStopped:
        return QT_TRANSLATE_NOOP("LoopState", "e-stopped");
    }
    return "unknown";
}

QString loopStateWord(LoopState state) {
    return QCoreApplication::translate("LoopState", loopStateName(state));
}

QString gradeWord(const std::string& name) {
    // The paper mode's grades, named in core/Grading.cpp; a grade table's own names are the
    // engineer's words and pass as they are (no translation of them is in the catalogue).
    static const char* const kBuiltIn[] = {QT_TRANSLATE_NOOP("Grade", "small"),
                                           QT_TRANSLATE_NOOP("Grade", "medium"),
                                           QT_TRANSLATE_NOOP("Grade", "large")};
    (void)kBuiltIn;
    return QCoreApplication::translate("Grade", name.c_str());
}

std::string LoopConfig::validate() const {
    if (const std::string e = map.validate(); !e.empty())
        return e;
    if (const std::string e = detector.validate(); !e.empty())
        return e;
    if (maxAttempts < 1)
        return "max attempts must be at least 1";
    if (!(matchRadiusMm > 0))
        return "the match radius must be positive";
    if (liveFps < 0 || liveFps > 120)
        return "the live frame rate must be 0 - 120";
    if (batchSize < 1 || totalFruit < 0)
        return "the batch size must be at least 1 and the fruit total not negative";
    return {};
}

void applyCellFile(const CellFile& c, LoopConfig& config) {
    config.map = c.map;
    const bool blend = config.pick.blend; // the loop's way of moving, not the cell's
    config.pick = c.pick;
    config.pick.blend = blend;
    config.layout.binRadiusMm = c.binRadiusMm;
    config.layout.T_table_base = c.T_table_base();
}

void registerLoopMetaTypes() {
    registerServoMetaTypes();
    qRegisterMetaType<LoopState>();
    qRegisterMetaType<LiveFrame>();
    qRegisterMetaType<CycleReport>();
    qRegisterMetaType<SortStatistics>();
    qRegisterMetaType<CellSnapshot>();
    qRegisterMetaType<LogLevel>();
    qRegisterMetaType<DetectorConfig>();
    qRegisterMetaType<TargetOrder>();
    qRegisterMetaType<CameraModel>();
}

SortingLoop::SortingLoop(const LoopConfig& config, std::shared_ptr<CameraService> camera,
                         ServoController* servos, QObject* parent)
    : QObject(parent), config_(config), camera_(std::move(camera)), servos_(servos),
      env_(std::make_unique<CellEnvironment>()), detector_(CameraModel::paper(), config.detector),
      picker_(pickerConfig()) {
    registerLoopMetaTypes();
    if (const std::optional<CameraModel> known = camera_->knownModel())
        detector_.setCamera(*known);
    watchServos();
    fpsClock_.start();
}

SortingLoop::~SortingLoop() = default;

void SortingLoop::watchServos() {
    connect(servos_, &ServoController::moveFinished, this, &SortingLoop::onMoveFinished);
    connect(servos_, &ServoController::stateChanged, this, &SortingLoop::onServoState);
    connect(servos_, &ServoController::segmentReached, this, &SortingLoop::onSegmentReached);
}

void SortingLoop::sendMove(const QList<ServoSegment>& segments) {
    moveInFlight_ = true;
    const quint64 id = ++moveId_;
    QMetaObject::invokeMethod(
        servos_, [c = servos_, id, segments] { c->move(id, segments); }, Qt::QueuedConnection);
}

void SortingLoop::setEnvironment(std::unique_ptr<CellEnvironment> environment) {
    env_ = environment ? std::move(environment) : std::make_unique<CellEnvironment>();
    env_->setLog([this](LogLevel level, const QString& text) { log(level, text); });
    QMutexLocker lock(&statsMutex_);
    stats_.simulated = env_->knowsTruth();
}

SortStatistics SortingLoop::statistics() const {
    QMutexLocker lock(&statsMutex_);
    return stats_;
}

void SortingLoop::setState(LoopState s, const QString& message) {
    state_ = s;
    if (atRest(s)) {
        camera_->endExclusive(); // the wizard may read it again
        // Before the state: a run ended is recorded whole. Still held: after a Stop the fruit
        // may yet be taken, and its report comes out of the statistics.
        for (const CycleReport& r : leftFlagged_.recordAll())
            emit testRecorded(r);
    }
    emit stateChanged(s, message);
    if (!message.isEmpty())
        log(s == LoopState::Faulted || s == LoopState::EStopped ? LogLevel::Error : LogLevel::Info,
            message);
}

void SortingLoop::log(LogLevel level, const QString& text) {
    emit logMessage(level, text);
}

void SortingLoop::startLive() {
    if (!liveTimer_ && config_.liveFps > 0) {
        liveTimer_ = new QTimer(this); // in the loop's thread
        connect(liveTimer_, &QTimer::timeout, this, &SortingLoop::liveTick);
        liveTimer_->start(1000 / config_.liveFps);
    }
}

void SortingLoop::start() {
    startLive();
    const LoopState s = state();
    if (s == LoopState::Paused) {
        setState(LoopState::Picking, tr("resumed"));
        if (current_)
            sendRun(); // the rest of the cycle it paused in
        else
            beginCycle(); // from the waiting pose it paused at
        return;
    }
    if (s != LoopState::Idle) {
        log(LogLevel::Warning, tr("start refused: the loop is %1").arg(loopStateWord(s)));
        return;
    }
    std::string busy;
    if (!camera_->beginExclusive(&busy)) {
        log(LogLevel::Warning, tr("start refused: %1").arg(busy.c_str()));
        return;
    }
    bool started = false; // a refusal below gives the camera back
    const auto giveBack = qScopeGuard([&] {
        if (!started)
            camera_->endExclusive();
    });
    if (!detector_.camera().metric) {
        log(LogLevel::Error,
            tr("start refused: the camera is not calibrated, so fruit can be neither "
               "measured in mm nor located on the table; calibrate it (Calibrate "
               "camera...) or load a calibration"));
        return;
    }
    if (servos_->state() != ServoState::Enabled) {
        log(LogLevel::Error, tr("start refused: the arm is %1; connect and enable it "
                                "first")
                                 .arg(servoStateWord(servos_->state())));
        return;
    }
    if (const std::string e = config_.validate(); !e.empty()) {
        log(LogLevel::Error, tr("start refused: the settings are unusable: %1").arg(e.c_str()));
        return;
    }
    if (camera_->state() != SourceState::Open && !openCamera()) {
        setState(
            LoopState::Faulted,
            tr("the camera cannot be opened: %1").arg(QString::fromStdString(camera_->message())));
        return;
    }
    stopRequested_ = pauseRequested_ = false;
    started = true;
    beginCycle();
}

void SortingLoop::pause() {
    const LoopState s = state();
    if (s == LoopState::Picking || s == LoopState::Placing || s == LoopState::Homing)
        pauseRequested_ = true;
}

void SortingLoop::stop() {
    const LoopState s = state();
    if (s == LoopState::Paused) {
        current_.reset(); // the cycle it paused in; a finished one's outcome stays to be seen
        dropNext();
        pauseRequested_ = stopRequested_ = singleStep_ = false;
        setState(LoopState::Idle, tr("stopped while paused; the arm holds where it is"));
    } else if (!atRest(s)) {
        stopRequested_ = true;
        log(LogLevel::Info, tr("stopping after this cycle"));
    }
}

void SortingLoop::step() {
    if (state() != LoopState::Idle)
        return;
    singleStep_ = true;
    start();
    if (state() == LoopState::Idle)
        singleStep_ = false; // refused
}

void SortingLoop::eStop() {
    servos_->emergencyStop(); // thread-safe, and first
    resetCycle();
    pauseRequested_ = stopRequested_ = singleStep_ = false;
    if (state() != LoopState::EStopped)
        setState(LoopState::EStopped, tr("E-STOP: sorting stopped; clear the cell, then Re-arm"));
}

void SortingLoop::rearm() {
    const LoopState s = state();
    if (s != LoopState::EStopped && s != LoopState::Faulted)
        return;
    if (moveInFlight_) {
        log(LogLevel::Warning, tr("re-arm refused: the arm is still finishing its move; wait for "
                                  "it to stop (or press E-STOP), then Re-arm"));
        return;
    }
    if (env_->returnHeld()) {
        log(LogLevel::Warning, tr("the fruit in the claw was put back on the table"));
        publishCell(); // the drawing shows it there, not in the claw
    }
    resetCycle();
    const ServoState ss = servos_->state();
    if (ss == ServoState::Enabled) {
        setState(LoopState::Idle, tr("re-armed"));
        return;
    }
    if (ss == ServoState::Connected || ss == ServoState::EStopped) {
        rearming_ = true;
        QMetaObject::invokeMethod(servos_, &ServoController::enable, Qt::QueuedConnection);
        return;
    }
    log(LogLevel::Error, tr("re-arm: the arm is %1; reconnect it first").arg(servoStateWord(ss)));
}

void SortingLoop::resetStatistics() {
    {
        QMutexLocker lock(&statsMutex_);
        const bool sim = stats_.simulated;
        stats_ = SortStatistics{};
        stats_.simulated = sim;
    }
    recordLeftFlagged(); // they stay in the records, which a reset does not touch
    // Fruit left outside every grade are counted again in the new statistics (and are never
    // taken off counts they were not in).
    picker_.forgetOutOfGrade();
    emit statisticsChanged(statistics());
}

void SortingLoop::setDetectorConfig(const DetectorConfig& config) {
    if (!config.validate().empty())
        return;
    if (config.colour.tableWhite != config_.detector.colour.tableWhite)
        tableDriftWarned_ = false; // against the new calibration from now on
    if (config.colour.greyCardPx != config_.detector.colour.greyCardPx) {
        cardWarned_ = false; // another card: told afresh
        cardBadFrames_ = cardGoodFrames_ = 0;
        env_->keepGreyCardUnder(config.colour.greyCardPx);
    }
    config_.detector = config;
    detector_.setConfig(config);
    // Graded by colour, the simulation's next batches are of every ripeness (as run-sim's).
    if (config.grading.mode == GradingMode::Physical && config.grading.table.byColour())
        config_.batchSpec.varyRipeness = true;
    // Fruit left as outside every grade are judged again by the new grading (a wider table
    // sorts them); until then they are not counted as left.
    if (const int left = picker_.outOfGradeCount(); left > 0) {
        QMutexLocker lock(&statsMutex_);
        stats_.judgeAgain(left);
        picker_.forgetOutOfGrade();
    }
    // Re-grade what is on screen at once; no new image work.
    for (Detection& d : lastDetections_)
        detector_.grade(d);
    if (!frame_.bgr.empty())
        publishFrame(lastDetections_, -1, 0);
}

void SortingLoop::setCamera(FrameSource* camera) {
    std::unique_ptr<FrameSource> owned(camera);
    const LoopState s = state();
    if (!owned || !atRest(s)) {
        log(LogLevel::Warning, tr("the camera can be changed only while idle"));
        return;
    }
    setEnvironment(nullptr); // the simulated cell was what the old camera showed
    camera_->replace(std::move(owned));
    forgetEmptyTable(); // another camera sees another table
    if (const std::optional<CameraModel> known = camera_->knownModel()) {
        detector_.setCamera(*known);
    } else if (!calibrated_) {
        // A real camera nobody has calibrated: its frames are described by the generic model
        // (any size; sizes in pixels) until a calibration comes. Sorting needs one.
        detector_.setCamera(CameraModel::genericFor(640, 480));
        log(LogLevel::Warning,
            tr("the camera is not calibrated: fruit are shown in pixels and cannot "
               "be sorted until it is (Calibrate camera..., or load a calibration)"));
    }
    lastDetections_.clear();
    hidden_.clear();
    if (!openCamera())
        log(LogLevel::Error, tr("camera: %1; check the device or path")
                                 .arg(QString::fromStdString(camera_->message())));
    if (state() == LoopState::Faulted)
        setState(LoopState::Idle, tr("camera changed"));
}

bool SortingLoop::setServos(ServoController* servos) {
    const LoopState s = state();
    if (!servos || !atRest(s))
        return false;
    disconnect(servos_, nullptr, this, nullptr);
    servos_ = servos;
    watchServos();
    if (!env_->followController(servos))
        setEnvironment(nullptr); // the physics of the simulated cell cannot follow a real arm
    resetCycle();
    if (s != LoopState::Idle)
        setState(LoopState::Idle, tr("controller changed"));
    return true;
}

bool SortingLoop::setCell(const CellFile& cell) {
    if (!atRest(state()))
        return false;
    applyCellFile(cell, config_);
    env_->setCell(config_.layout, config_.pick);
    resetCycle();
    if (retry_) { // a failed grasp's fruit is a test that ends here
        finishTest(*retry_, false, -1, "the cell changed before it was tried again");
        retry_.reset();
    }
    picker_.forgetGivenUp(); // judged for the old arm's reach: tried again
    log(LogLevel::Info, tr("the arm now runs on the new cell"));
    return true;
}

void SortingLoop::setCameraModel(const CameraModel& camera) {
    calibrated_ = true;
    detector_.setCamera(camera);
    log(LogLevel::Info, tr("camera model: fc = (%1, %2) px, %3 mm above the table")
                            .arg(camera.fx, 0, 'f', 2)
                            .arg(camera.fy, 0, 'f', 2)
                            .arg(camera.heightAboveTableMm(), 0, 'f', 1));
}

void SortingLoop::setFruitKind(FruitKind kind) {
    config_.batchSpec.kind = kind;
}

void SortingLoop::setTargetOrder(TargetOrder order) {
    config_.order = order;
    picker_.setOrder(order);
}

void SortingLoop::addFruit(int count) {
    if (count <= 0)
        return;
    env_->addFruit(count);
    publishCell();
}

bool SortingLoop::openCamera() {
    if (!camera_->open())
        return false;
    const QString what = QString::fromStdString(camera_->describe());
    log(LogLevel::Info,
        camera_->note().empty()
            ? tr("camera: %1").arg(what)
            : tr("camera: %1, %2").arg(what, QString::fromStdString(camera_->note())));
    if (!camera_->warning().empty())
        log(LogLevel::Warning, tr("camera: %1").arg(QString::fromStdString(camera_->warning())));
    emit cameraOpened(what, QString::fromStdString(camera_->note()),
                      QString::fromStdString(camera_->warning()));
    return true;
}

bool SortingLoop::grab(double& detectMs, const std::optional<ServoPulses>& armAt) {
    QElapsedTimer reading;
    reading.start();
    const double cpu0 = processingClock();
    env_->beforeFrame(armAt);
    const bool read = camera_->read(frame_);
    cameraClocks_.wallS += double(reading.nsecsElapsed()) / 1e9;
    cameraClocks_.cpuS += processingClock() - cpu0;
    if (!read) {
        setState(LoopState::Faulted, tr("the camera stopped: %1 (%2); reconnect it")
                                         .arg(QString::fromStdString(camera_->message()),
                                              QLatin1String(toString(camera_->state()))));
        return false;
    }
    QElapsedTimer t;
    t.start();
    // Into the same vector every frame: the detector reuses its slots.
    const std::string e = detector_.detect(frame_.bgr, lastDetections_);
    detectMs = double(t.nsecsElapsed()) / 1e6;
    if (!e.empty()) {
        setState(LoopState::Faulted, tr("the frame cannot be processed: %1").arg(e.c_str()));
        return false;
    }
    warnOfTableDrift();
    warnOfGreyCard();
    const LoopState s = state();
    if (config_.learnEmptyTable && (s == LoopState::Idle || s == LoopState::Detecting))
        learnEmptyTable();
    return true;
}

void SortingLoop::measureTableColour() {
    if (frame_.bgr.empty()) {
        emit tableColourMeasured(false, 0, 0, 0, tr("no frame yet: connect the camera first"));
        return;
    }
    const auto white = detector_.measureTableWhite(frame_.bgr);
    if (!white) {
        emit tableColourMeasured(false, 0, 0, 0,
                                 tr("the table's colour cannot be read from the frame"));
        return;
    }
    emit tableColourMeasured(true, white->x(), white->y(), white->z(), QString());
}

void SortingLoop::warnOfTableDrift() {
    // Once when the table's colour leaves its calibrated colour, and again only after it has come
    // back within two thirds of the limit: a light near the limit does not fill the log.
    const WhiteBalance& wb = detector_.whiteBalance();
    if (!wb.fromReference)
        return;
    const double limit = config_.detector.colour.driftWarnDeltaE;
    if (!tableDriftWarned_ && wb.driftDeltaE > limit) {
        tableDriftWarned_ = true;
        log(LogLevel::Warning,
            wb.fromCard
                ? tr("the table's colour is %1 Delta E from its calibrated colour: the light has "
                     "changed. Colours are balanced from the grey card; calibrate the table's "
                     "colour again if the new light stays")
                      .arg(wb.driftDeltaE, 0, 'f', 1)
                : tr("the table's colour is %1 Delta E from its calibrated colour: the light has "
                     "changed. Colours are balanced from the table; calibrate the table's colour "
                     "again if the new light stays")
                      .arg(wb.driftDeltaE, 0, 'f', 1));
    } else if (tableDriftWarned_ && wb.driftDeltaE < 2.0 / 3.0 * limit) {
        tableDriftWarned_ = false;
        log(LogLevel::Info, tr("the table's colour is back within %1 Delta E of its calibrated "
                               "colour")
                                .arg(wb.driftDeltaE, 0, 'f', 1));
    }
}

void SortingLoop::warnOfGreyCard() {
    // Once when the grey card has not been usable for kCardFrames frames in a row (the arm passing
    // over it is no news), and once when it has been clear as long again.
    if (!config_.detector.colour.greyCardPx) {
        cardBadFrames_ = cardGoodFrames_ = 0;
        cardWarned_ = false;
        return;
    }
    const WhiteBalance& wb = detector_.whiteBalance();
    if (wb.fromCard) {
        cardBadFrames_ = 0;
        if (cardWarned_ && ++cardGoodFrames_ >= kCardFrames) {
            cardWarned_ = false;
            log(LogLevel::Info, tr("the grey card is clear again: colours are balanced from it"));
        }
        return;
    }
    cardGoodFrames_ = 0;
    if (!cardWarned_ && ++cardBadFrames_ >= kCardFrames) {
        cardWarned_ = true;
        log(LogLevel::Warning, tr("grey card: %1").arg(QString::fromStdString(wb.card.reason)));
    }
}

void SortingLoop::layGreyCard(bool lay) {
    const std::optional<Eigen::AlignedBox2d> card = env_->layGreyCard(lay);
    if (lay && card)
        log(LogLevel::Info,
            tr("simulation: a grey card lies on the table at (%1, %2) - (%3, %4) mm")
                .arg(card->min().x(), 0, 'f', 0)
                .arg(card->min().y(), 0, 'f', 0)
                .arg(card->max().x(), 0, 'f', 0)
                .arg(card->max().y(), 0, 'f', 0));
    else if (lay && env_->knowsTruth())
        log(LogLevel::Warning, tr("simulation: no room for a grey card in a corner of the table: "
                                  "take some fruit away"));
}

void SortingLoop::learnEmptyTable() {
    // Clear: nothing found. Against a learned table, a fruit taken away from where it lay when
    // the table was learned leaves a ghost of the table's own colour (flagged, never picked);
    // then the table's colours alone decide, so that a ghost cannot keep the table from being
    // learned again.
    // Only with the arm parked at the waiting pose (what it shows of itself there, its column,
    // is part of the table's picture), and what lies under its outline is the arm.
    if (moveInFlight_)
        return;
    const ServoAngles now = armNow();
    if (!atWaitingPose())
        return;
    const ArmOutline arm = outlineOf({now}, 0);
    auto notArm = [&arm](const std::vector<Detection>& found) {
        return std::count_if(found.begin(), found.end(), [&arm](const Detection& d) {
            return !arm.covers(d.centroidPx, d.diameterPx / 2);
        });
    };
    bool clear = notArm(lastDetections_) == 0;
    if (!clear && detector_.usedBackground() &&
        std::none_of(lastDetections_.begin(), lastDetections_.end(),
                     [](const Detection& d) { return d.flags == kFlagNone; })) {
        detector_.setUseBackground(false);
        clear = detector_.detect(frame_.bgr, tableCheck_).empty() && notArm(tableCheck_) == 0;
        detector_.setUseBackground(true);
    }
    if (!emptyTableClock_.isValid())
        emptyTableClock_.start();
    if (!emptyTable_.offer(frame_.bgr, clear, double(emptyTableClock_.elapsed()) / 1000.0))
        return;
    const std::string e = detector_.setBackground(emptyTable_.emptyTable());
    if (!e.empty())
        log(LogLevel::Warning, tr("empty table not used: %1").arg(e.c_str()));
    else if (emptyTable_.learnings() == 1)
        log(LogLevel::Info,
            tr("learned the empty table (%1 x %2, from still frames with no fruit); "
               "fruit are now measured against it, and it is refreshed while the "
               "table is clear")
                .arg(frame_.bgr.cols)
                .arg(frame_.bgr.rows));
}

void SortingLoop::forgetEmptyTable() {
    emptyTable_.reset();
    detector_.setBackground({});
}

void SortingLoop::publishFrame(const std::vector<Detection>& detections, int target,
                               double detectMs) {
    const double dt = double(fpsClock_.nsecsElapsed()) / 1e9;
    fpsClock_.restart();
    if (dt > 0)
        fps_ = fps_ > 0 ? 0.8 * fps_ + 0.2 / dt : 1.0 / dt;
    LiveFrame f;
    f.frameSize = frame_.bgr.size();
    if (frame_.bgr.cols > LiveFrame::kMaxDisplayWidth) {
        f.displayScale = double(LiveFrame::kMaxDisplayWidth) / frame_.bgr.cols;
        cv::resize(frame_.bgr, f.bgr, cv::Size(), f.displayScale, f.displayScale, cv::INTER_AREA);
    } else {
        f.bgr = frame_.bgr.clone();
    }
    f.detections = detections;
    f.targetIndex = target;
    f.sequence = frame_.sequence;
    f.detectMs = detectMs;
    f.fps = fps_;
    f.underArm = hidden_;
    f.armSeen = env_->armInLastFrame();
    emit liveFrame(f);
}

void SortingLoop::grabLiveFrame() {
    startLive(); // the view runs at the camera's rate from the first frame on
    if (const bool shared = cameraShared(); shared != shownShared_) {
        shownShared_ = shared;
        log(LogLevel::Info, shared ? tr("the calibration wizard reads the camera; "
                                        "the live view waits")
                                   : tr("camera back from the calibration wizard"));
    }
    if (shownShared_)
        return;
    if (camera_->state() != SourceState::Open && !openCamera())
        return;
    double ms = 0;
    if (grab(ms)) {
        // What the arm hides where it stands, or anywhere on the move it is making: those are
        // not measured whole, and the view says so.
        hidden_.clear();
        {
            const ArmOutline arm = moveInFlight_ ? outlineOf(inFlightPath_, inFlightHeldMm_)
                                                 : outlineOf({armNow()}, 0);
            for (std::size_t k = 0; k < lastDetections_.size(); ++k)
                if (arm.covers(lastDetections_[k].centroidPx, lastDetections_[k].diameterPx / 2))
                    hidden_.push_back(int(k));
        }
        publishFrame(lastDetections_, -1, ms);
    }
}

void SortingLoop::liveTick() {
    // While a cycle detects, that frame is the live one; otherwise the camera keeps running.
    if (state() == LoopState::Detecting || state() == LoopState::Faulted)
        return;
    grabLiveFrame();
}

void SortingLoop::publishCell() {
    if (const std::optional<CellSnapshot> s = env_->snapshot())
        emit cellChanged(*s);
}

PickerConfig SortingLoop::pickerConfig() const {
    PickerConfig c;
    c.order = config_.order;
    c.matchRadiusMm = config_.matchRadiusMm;
    c.retryHeightStepMm = config_.retryHeightStepMm;
    return c;
}

QString SortingLoop::leftOnTable(const std::vector<Detection>& found) const {
    // What the operator must take away by hand, and why the loop would not.
    const std::map<std::string, int> why = picker_.whyLeft(found);
    if (why.empty())
        return {};
    QStringList parts;
    for (const auto& [reason, n] : why)
        parts << QStringLiteral("%1 %2").arg(n).arg(QString::fromStdString(reason));
    return tr("; left on the table for the operator to take away: ") +
           parts.join(QStringLiteral(", "));
}

ServoAngles SortingLoop::armNow() const {
    if (const auto a = pulsesToAngles(config_.map, servos_->lastPulses()))
        return a.value();
    return ServoAngles{config_.pick.waitPose, config_.pick.gripperOpenDeg};
}

double SortingLoop::processingClock() const {
    return threadCpuSeconds() + detector_.workerCpuSeconds();
}

ArmOutline SortingLoop::outlineOf(const std::vector<ServoAngles>& armPath, double heldMm) const {
    ArmOutline outline(detector_.camera(), config_.outlineMarginMm);
    const PickPlaceConfig& pick = config_.pick;
    for (const ServoAngles& a : armPath)
        outline.add(armCapsules(
            config_.arm, config_.body, a,
            config_.body.openingAt(a.gripperDeg, pick.gripperOpenDeg, pick.gripperClosedDeg),
            config_.layout.T_table_base, heldMm));
    return outline;
}

bool SortingLoop::takeFrame(const std::vector<ServoAngles>& armPath, double heldMm,
                            std::vector<Detection>& trusted, double& detectMs,
                            const std::optional<ServoPulses>& armAt) {
    if (!grab(detectMs, armAt))
        return false;
    // What the arm may hide: its outline anywhere along the path it is on while the frame is
    // taken (a frame on the way to the bin: from the mark to the drop point).
    const ArmOutline outline = outlineOf(armPath, heldMm);
    trusted.clear();
    hidden_.clear();
    for (std::size_t k = 0; k < lastDetections_.size(); ++k) {
        const Detection& d = lastDetections_[k];
        if (outline.covers(d.centroidPx, d.diameterPx / 2))
            hidden_.push_back(int(k));
        else
            trusted.push_back(d);
    }
    return true;
}

void SortingLoop::beginCycle() {
    // The arm stands still (at the waiting pose, or over the bin of the last cycle): the whole
    // processing of this frame is waited for.
    QElapsedTimer wall;
    wall.start();
    const double cpu0 = processingClock();
    setState(LoopState::Detecting, {});
    const ServoAngles now = armNow();
    std::vector<Detection> trusted;
    double ms = 0;
    const Clocks read0 = cameraClocks_;
    if (!takeFrame({now}, 0, trusted, ms))
        return;
    const bool atWait = atWaitingPose();
    // Whether a look from the waiting pose is possible at all (it may be outside the map).
    const bool canLook = !atWait && returnToWait(config_.map, config_.pick, now).ok();
    if (pending_ && canLook) {
        // The last cycle's place must be seen to judge it (on hardware, the frame is the only
        // witness): if the arm hides it from here, from the waiting pose.
        const Detection& d = pending_->target.detection;
        if (outlineOf({now}, 0).covers(d.centroidPx, d.diameterPx / 2)) {
            goHome(Then::Cycle);
            return;
        }
    }
    verify(trusted);
    if (!haltReason_.isEmpty()) {
        publishFrame(lastDetections_, -1, ms);
        singleStep_ = stopRequested_ = false;
        goHome(Then::Idle, tr("stopped: %1").arg(std::exchange(haltReason_, {})));
        return;
    }
    int chosen = -1;
    std::optional<Target> target = chooseTarget(trusted, now, chosen);
    publishFrame(lastDetections_, chosen, ms);
    // The camera's delivery of the frame is not the loop's processing (a real camera delivers
    // it meanwhile; the synthetic one renders it).
    const double p = env_->processingSeconds(
        double(wall.nsecsElapsed()) / 1e9 - (cameraClocks_.wallS - read0.wallS),
        processingClock() - cpu0 - (cameraClocks_.cpuS - read0.cpuS));
    if (!target) {
        lostProcessingS_ += p; // the arm waited for it all the same
        if (refill()) {        // fruit came (simulation): a frame of them from here
            QMetaObject::invokeMethod(this, &SortingLoop::beginCycle, Qt::QueuedConnection);
            return;
        }
        if (!hidden_.empty() && canLook) {
            // The arm's outline covers something from where it stands (fruit, or the arm
            // itself): a clear frame from the waiting pose before anything is called left.
            goHome(Then::Cycle);
            return;
        }
        const bool cleared = env_->clearLeftovers(picker_);
        if (cleared) // what was left is gone: no report of it to take back
            recordLeftFlagged();
        if (cleared && refill()) {
            QMetaObject::invokeMethod(this, &SortingLoop::beginCycle, Qt::QueuedConnection);
            return;
        }
        singleStep_ = stopRequested_ = false;
        if (env_->runOver()) {
            goHome(Then::Idle, tr("done: every fruit of the run has been handled"));
            return;
        }
        goHome(Then::Idle, tr("nothing left to pick on the table") + leftOnTable(trusted));
        return;
    }
    if (stopRequested_ || pauseRequested_) { // asked for while the arm went to look
        const bool pausing = pauseRequested_ && !stopRequested_;
        stopRequested_ = pauseRequested_ = false;
        if (target->attempt > 1 && !retry_) { // the retry waits for the next start
            retry_ = *target;
            retry_->attempt -= 1;
        }
        lostProcessingS_ += p;
        goHome(pausing ? Then::Pause : Then::Idle,
               pausing ? tr("paused; Start resumes") : tr("stopped"));
        return;
    }
    target->timing.processingS = p;
    target->timing.processingAllS = p;
    startCycle(std::move(*target));
}

void SortingLoop::startCycle(Target t) {
    t.timing.motionS += std::exchange(homeMotionS_, 0.0);
    t.timing.processingS += std::exchange(lostProcessingS_, 0.0);
    t.timing.lowerBoundS =
        cycleLowerBoundS(config_.map, t.plan, releasedAt_.value_or(t.plan.start), config_.pick);
    current_ = std::move(t);
    runs_ = current_->plan.moves();
    runIndex_ = 0;
    stepNext_ = 0;
    judged_.reset();
    after_ = After::Unknown;
    next_.reset();
    placeFrameMark();
    log(LogLevel::Info,
        tr("target: %1 fruit at (%2, %3) mm%4")
            .arg(gradeWord(detector_.gradeName(current_->detection)))
            .arg(current_->detection.tableMm.x(), 0, 'f', 1)
            .arg(current_->detection.tableMm.y(), 0, 'f', 1)
            .arg(current_->attempt > 1 ? tr(", attempt %1").arg(current_->attempt) : QString()));
    sendRun();
}

void SortingLoop::placeFrameMark() {
    // The earliest segment end of the last move (from the end of the lift on) at which the arm,
    // for as long as a frame may take to come (frameLatencyS of its planned motion from there),
    // leaves clear every fruit the frame that chose the target showed, and the target's own
    // place (which the frame must show empty or not). None: the next frame is taken when the
    // cycle is over.
    frameMark_ = -1;
    afterMarkS_ = 0;
    afterMarkPath_.clear();
    markPulses_.reset();
    const PickPlan& plan = current_->plan;
    const StepRun& last = runs_.back();
    std::vector<ServoAngles> poses; // the move's waypoints, from where it starts
    std::vector<double> segS;       // each segment's time, as the controller gets it
    std::vector<ServoPulses> pulses;
    std::vector<bool> markable;
    poses.push_back(last.first > 0 ? plan.steps[last.first - 1].waypoints.back() : plan.start);
    for (std::size_t k = last.first; k <= last.last; ++k) {
        const MotionStep& st = plan.steps[k];
        const QList<ServoSegment> segs = segmentsOf(st);
        for (std::size_t w = 0; w < st.waypoints.size(); ++w) {
            poses.push_back(st.waypoints[w]);
            pulses.push_back(st.pulses[w]);
            segS.push_back(segs[qsizetype(w)].durationMs / 1000.0);
            markable.push_back(st.kind >= StepKind::MoveToBin ||
                               (st.kind == StepKind::Lift && w + 1 == st.waypoints.size()));
        }
    }
    const int n = int(segS.size());
    const double heldMm = current_->detection.diameterMm;
    for (int j = 0; j + 1 < n; ++j) {
        if (!markable[std::size_t(j)])
            continue;
        // The poses the arm sweeps from the end of segment j for the frame's latency.
        std::vector<ServoAngles> window{poses[std::size_t(j + 1)]};
        double left = config_.frameLatencyS;
        for (int i = j + 1; i < n && left > 0; ++i) {
            const double f =
                segS[std::size_t(i)] > 0 ? std::min(1.0, left / segS[std::size_t(i)]) : 1.0;
            const ServoAngles& from = poses[std::size_t(i)];
            const ServoAngles& to = poses[std::size_t(i + 1)];
            const ServoAngles until{from.jointsRad + f * (to.jointsRad - from.jointsRad),
                                    from.gripperDeg + f * (to.gripperDeg - from.gripperDeg)};
            const std::vector<ServoAngles> sweep = sweptPoses(from, until);
            window.insert(window.end(), sweep.begin() + 1, sweep.end());
            left -= segS[std::size_t(i)];
        }
        const ArmOutline outline = outlineOf(window, heldMm);
        const bool clear = std::none_of(
            current_->knownPx.begin(), current_->knownPx.end(),
            [&](const Eigen::Vector3d& f) { return outline.covers(f.head<2>(), f.z()); });
        if (!clear)
            continue;
        frameMark_ = j;
        afterMarkPath_ = std::move(window);
        markPulses_ = pulses[std::size_t(j)];
        for (int i = j + 1; i < n; ++i)
            afterMarkS_ += segS[std::size_t(i)];
        return;
    }
}

void SortingLoop::stateForStep(StepKind kind) {
    if (state() == LoopState::Faulted)
        return; // the camera failed on the way: the cycle ends, nothing says it runs on
    const LoopState s = kind <= StepKind::Lift      ? LoopState::Picking
                        : kind <= StepKind::Release ? LoopState::Placing
                                                    : LoopState::Homing;
    if (state() != s)
        setState(s, {});
}

void SortingLoop::sendRun() {
    if (!current_)
        return;
    const PickPlan& plan = current_->plan;
    const StepRun& run = runs_[runIndex_];
    stateForStep(plan.steps[run.first].kind);
    QList<ServoSegment> segments = segmentsOf(plan, run);
    // Where each step of this move ends, and the frame's mark on the last move (its index there
    // counts from the move's first segment).
    stepEnds_.clear();
    int seg = -1;
    for (std::size_t k = run.first; k <= run.last; ++k) {
        seg += int(plan.steps[k].pulses.size());
        stepEnds_.push_back({seg, k});
    }
    if (runIndex_ + 1 == runs_.size() && frameMark_ >= 0 && frameMark_ < segments.size())
        segments[frameMark_].mark = true;
    // The poses this move sweeps, for the live view (the claw holds the fruit from the close on).
    ServoAngles from = run.first > 0 ? plan.steps[run.first - 1].waypoints.back() : plan.start;
    inFlightPath_.clear();
    for (std::size_t k = run.first; k <= run.last; ++k)
        for (const ServoAngles& w : plan.steps[k].waypoints) {
            const std::vector<ServoAngles> sweep = sweptPoses(from, w);
            inFlightPath_.insert(inFlightPath_.end(), sweep.begin(), sweep.end());
            from = w;
        }
    inFlightHeldMm_ =
        plan.steps[run.last].kind >= StepKind::CloseGripper ? current_->detection.diameterMm : 0.0;
    sendMove(segments);
}

void SortingLoop::stepDone(std::size_t step) {
    if (!current_ || step < stepNext_)
        return;
    const PickPlan& plan = current_->plan;
    for (; stepNext_ <= step; ++stepNext_) {
        ServoPulses from = servos_->lastPulses();
        if (stepNext_ > 0)
            from = plan.steps[stepNext_ - 1].pulses.back();
        else if (const Result<ServoPulses> p = anglesToPulses(config_.map, plan.start))
            from = p.value();
        env_->stepFinished(plan.steps[stepNext_], from);
    }
    publishCell();
    if (stepNext_ < plan.steps.size())
        stateForStep(plan.steps[stepNext_].kind);
}

void SortingLoop::onSegmentReached(quint64 id, int index) {
    if (!moveInFlight_ || id != moveId_ || !current_ || homing_)
        return;
    for (const auto& [segment, step] : stepEnds_)
        if (segment == index)
            stepDone(step);
    if (runIndex_ + 1 == runs_.size() && index == frameMark_)
        prepareNext();
}

void SortingLoop::prepareNext() {
    // The arm is on its way to the bin, clear of every fruit it knew of: the frame for the next
    // target now, processed while it moves on.
    QElapsedTimer wall;
    wall.start();
    const double cpu0 = processingClock();
    std::vector<Detection> trusted;
    double ms = 0;
    const double heldMm = current_->detection.diameterMm;
    const Clocks read0 = cameraClocks_;
    if (!takeFrame(afterMarkPath_, heldMm, trusted, ms, markPulses_))
        return;
    const Judged j = judgeFrom(*current_, env_->cycleSoFar(), trusted);
    settle(*current_, j, trusted);
    judged_ = j;
    int chosen = -1;
    std::optional<Target> next;
    double feedWallS = 0, feedCpuS = 0;
    bool fedNow = false;
    if (haltReason_.isEmpty() && !stopRequested_ && !singleStep_) {
        const ServoAngles from{current_->plan.overBin.jointsRad, config_.pick.gripperOpenDeg};
        next = chooseTarget(trusted, from, chosen);
        // No target in view: the table is fed while the arm is away (simulation). The fruit
        // that came are seen from over the bin once the cycle is over: from here the arm's
        // outline would hide those near its base. (The feeding is the world's, not the loop's
        // processing: its time is left out.)
        if (!next) {
            QElapsedTimer w;
            w.start();
            const double c0 = processingClock();
            fedNow = refill();
            feedWallS += double(w.nsecsElapsed()) / 1e9;
            feedCpuS += processingClock() - c0;
        }
    }
    publishFrame(lastDetections_, chosen, ms);
    const double p = env_->processingSeconds(
        double(wall.nsecsElapsed()) / 1e9 - feedWallS - (cameraClocks_.wallS - read0.wallS),
        processingClock() - cpu0 - feedCpuS - (cameraClocks_.cpuS - read0.cpuS));
    log(LogLevel::Debug, tr("frame for the next target taken %1 s before the cycle's end: %2 "
                            "detections, %3 under the arm's outline")
                             .arg(afterMarkS_, 0, 'f', 3)
                             .arg(lastDetections_.size())
                             .arg(hidden_.size()));
    if (next) {
        next->timing.processingAllS = p;
        next->timing.processingS = std::max(0.0, p - afterMarkS_); // what outlasts the motion
        next_ = std::move(next);
        after_ = After::Next;
    } else if (fedNow) {
        after_ = After::Unknown; // a frame from over the bin
    } else {
        after_ = After::Empty;
    }
}

void SortingLoop::finishCycle() {
    Target done = std::move(*current_);
    current_.reset();
    releasedAt_ = ServoAngles{done.plan.overBin.jointsRad, config_.pick.gripperOpenDeg};
    const CycleOutcome world = env_->takeCycle();
    log(LogLevel::Debug, tr("cycle over: %1 s of motion, %2 s waited for processing (%3 s in "
                            "all), lower bound %4 s")
                             .arg(done.timing.motionS, 0, 'f', 3)
                             .arg(done.timing.processingS, 0, 'f', 3)
                             .arg(done.timing.processingAllS, 0, 'f', 3)
                             .arg(done.timing.lowerBoundS, 0, 'f', 3));
    if (judged_) {
        record(done, *judged_, world);
        judged_.reset();
    } else {
        pending_ = Pending{std::move(done), world};
    }
    if (state() == LoopState::Faulted) {
        // The frame on the way failed (the camera stopped): the cycle was run to its end, the
        // fruit placed; nothing more until the operator deals with the fault.
        next_.reset();
        after_ = After::Unknown;
        return;
    }
    if (stopRequested_ || singleStep_ || !haltReason_.isEmpty()) {
        const bool wasStep = singleStep_;
        stopRequested_ = singleStep_ = false;
        dropNext();
        const QString halt = std::exchange(haltReason_, {});
        goHome(Then::Idle, !halt.isEmpty() ? tr("stopped: %1").arg(halt)
                           : wasStep       ? tr("one fruit done")
                                           : tr("stopped"));
        return;
    }
    if (pauseRequested_) { // at the waiting pose; Start looks again from there
        pauseRequested_ = false;
        dropNext();
        goHome(Then::Pause,
               tr("paused after '%1'; Start resumes")
                   .arg(QString::fromStdString(said("Step", stepName(StepKind::Release)))));
        return;
    }
    switch (after_) {
    case After::Next: {
        Target t = std::move(*next_);
        next_.reset();
        startCycle(std::move(t));
        return;
    }
    case After::Empty:
        goHome(Then::Cycle); // a clear frame from the waiting pose
        return;
    case After::Unknown:
        beginCycle(); // the view never cleared on the way: a frame from over the bin
        return;
    }
}

bool SortingLoop::atWaitingPose() const {
    // By the pulses, within what a board's read-back may be off (the SSC-32's QP reports the
    // pulse / 10): the waiting pose the controller last reported.
    const Result<ServoPulses> wait = waitingPulses(config_.map, config_.pick);
    if (!wait)
        return false;
    const ServoPulses now = servos_->lastPulses();
    for (std::size_t i = 0; i < now.size(); ++i)
        if (std::abs(now[i] - wait.value()[i]) > 12)
            return false;
    return true;
}

void SortingLoop::goHome(Then then, const QString& message, bool arrived) {
    afterHome_ = then;
    afterHomeMessage_ = message;
    const ServoAngles now = armNow();
    const Result<MotionStep> home = returnToWait(config_.map, config_.pick, now);
    const bool there = arrived || atWaitingPose();
    if (there || !home) {
        if (!home)
            log(LogLevel::Warning, tr("the arm stays where it is: %1").arg(home.error().c_str()));
        if (then == Then::Cycle) {
            beginCycle();
        } else if (then == Then::Pause) {
            setState(LoopState::Paused, message);
        } else {
            QString said = message;
            if (pending_) { // the last cycle's outcome, from a frame at rest
                double ms = 0;
                std::vector<Detection> trusted;
                if (!takeFrame({now}, 0, trusted, ms))
                    return;
                verify(trusted);
                publishFrame(lastDetections_, -1, ms);
                if (!haltReason_.isEmpty()) // that verdict stops the loop
                    said = tr("stopped: %1").arg(std::exchange(haltReason_, {}));
            }
            singleStep_ = stopRequested_ = false;
            setState(LoopState::Idle, said);
        }
        return;
    }
    log(LogLevel::Debug, then == Then::Cycle
                             ? tr("to the waiting pose for a clear view of the table")
                             : tr("to the waiting pose: %1").arg(message));
    setState(LoopState::Homing, {});
    homing_ = true;
    inFlightPath_ = sweptPoses(now, home->waypoints.back());
    inFlightHeldMm_ = 0;
    sendMove(segmentsOf(home.value()));
}

std::optional<SortingLoop::Target> SortingLoop::chooseTarget(const std::vector<Detection>& found,
                                                             const ServoAngles& from, int& chosen) {
    chosen = -1;
    PickContext context;
    context.arm = config_.arm;
    context.map = config_.map;
    context.pick = config_.pick;
    context.T_base_table = config_.layout.T_base_table();
    context.now = from;
    context.binOf = [this](int grade) { return config_.detector.grading.binOf(grade); };
    context.graspHeightCorrectionMm = graspHeightCorrectionMm_;
    std::optional<PendingRetry> retry;
    // A fruit to try again that lies under the arm in this frame is not gone: it waits for a
    // frame that shows it (the picker would end its test as vanished).
    const bool retryHidden = retry_ && std::any_of(hidden_.begin(), hidden_.end(), [&](int h) {
                                 return (lastDetections_[std::size_t(h)].tableMm.head<2>() -
                                         retry_->detection.tableMm.head<2>())
                                            .norm() < config_.matchRadiusMm;
                             });
    if (retry_ && !retryHidden)
        retry = PendingRetry{retry_->detection.tableMm.head<2>(), retry_->attempt};
    const PickChoice choice = picker_.choose(found, retry, context);

    for (const LeftFruit& left : choice.left) {
        Target t;
        if (left.retry && retry_) { // the failed grasp's test ends here
            t = *retry_;
            retry_.reset();
        } else {
            t.detection = left.detection;
            t.attempt = left.attempt;
            t.bin = left.bin;
            identify(t);
        }
        if (left.why != LeftFruit::Why::RetryVanished) {
            QMutexLocker lock(&statsMutex_);
            stats_.addSkipped();
        }
        if (left.why == LeftFruit::Why::Unreachable) {
            log(LogLevel::Warning, tr("skipped the fruit at (%1, %2) mm: %3")
                                       .arg(left.detection.tableMm.x(), 0, 'f', 1)
                                       .arg(left.detection.tableMm.y(), 0, 'f', 1)
                                       .arg(QString::fromStdString(left.reason)));
            t.positionedWell = false;
            t.unreachable = true;
        }
        t.timing = CycleTiming{};
        const bool flagged = left.why == LeftFruit::Why::Flagged;
        const CycleReport report = finishTest(t, false, -1, left.reason, !flagged);
        if (flagged)
            leftFlagged_.hold(report);
    }
    if (!choice.target)
        return std::nullopt;
    const PickTarget& p = *choice.target;
    Target t;
    t.detection = p.detection;
    t.baseMm = p.baseMm;
    t.plan = p.plan;
    t.attempt = p.attempt;
    t.bin = p.bin;
    t.heightOffsetMm = p.heightOffsetMm;
    // A fruit reported left flagged, clear now: the same fruit, its report withdrawn; those not
    // taken for long are left for good.
    std::vector<CycleReport> released;
    if (const std::optional<FlaggedReports::Taken> back =
            leftFlagged_.target(p.detection.tableMm.head<2>(), config_.matchRadiusMm, released)) {
        SortStatistics copy;
        {
            QMutexLocker lock(&statsMutex_);
            stats_.withdraw(back->report);
            copy = stats_;
        }
        emit statisticsChanged(copy);
        if (back->recorded)
            log(LogLevel::Info,
                tr("the fruit at (%1, %2) mm, recorded as left flagged before the sort stopped, is "
                   "taken now: the statistics count it once, the records keep both")
                    .arg(back->report.tableMm.x(), 0, 'f', 1)
                    .arg(back->report.tableMm.y(), 0, 'f', 1));
    }
    for (const CycleReport& r : released)
        emit testRecorded(r);
    if (p.isRetry && retry_) {
        t.fruitId = retry_->fruitId;
        t.trueDiameterMm = retry_->trueDiameterMm;
        t.trueColourKnown = retry_->trueColourKnown;
        t.trueStage = retry_->trueStage;
        t.trueCci = retry_->trueCci;
        judge(t); // by the grading in force now, as the plan's bin is
        t.positionedWell = retry_->positionedWell;
    } else {
        identify(t);
    }
    if (!retryHidden)
        retry_.reset();
    // The index among the frame's detections (the picker saw only those clear of the arm).
    chosen = p.index;
    for (int h : hidden_)
        if (h <= chosen)
            ++chosen;
    // The fruit this frame showed clearly (what lay under the arm may be the arm itself).
    for (const Detection& d : found)
        t.knownPx.push_back(Eigen::Vector3d(d.centroidPx.x(), d.centroidPx.y(), d.diameterPx / 2));
    if (config_.thumbnails)
        t.thumbnailJpeg = thumbnailOf(frame_.bgr, t.detection);
    return t;
}

void SortingLoop::identify(Target& t) const {
    // The truth behind the detection, where the environment knows it (on hardware: located and
    // planned counts as positioned).
    const FruitIdentity id = env_->identify(t.detection.tableMm, config_.matchRadiusMm);
    t.positionedWell = id.positioned;
    if (id.fruitId >= 0) {
        t.fruitId = id.fruitId;
        t.trueDiameterMm = id.diameterMm;
        t.trueColourKnown = id.colourKnown;
        t.trueStage = id.stage;
        t.trueCci = id.cci;
        judge(t);
    }
}

bool SortingLoop::refill() {
    if (!env_->refill())
        return false;
    publishCell();
    return true;
}

void SortingLoop::judge(Target& t) const {
    if (t.fruitId < 0)
        return;
    // Graded by the table in force (physical mode), or by the three classes' true diameters
    // (paper mode, whose area thresholds stand for them).
    static const GradeTable threeClasses = GradeTable::threeClass();
    const DetectorConfig& c = config_.detector;
    t.trueGrade = (c.grading.mode == GradingMode::Physical ? c.grading.table : threeClasses)
                      .classify(t.trueDiameterMm, t.trueColourKnown, t.trueStage, t.trueCci);
    t.trueBin = c.grading.binOf(t.trueGrade);
}

void SortingLoop::onMoveFinished(const MoveResult& r) {
    if (!moveInFlight_ || r.id != moveId_)
        return;
    moveInFlight_ = false;
    if (!r.ok) {
        const bool wasHoming = homing_;
        homing_ = false;
        if (!current_ && !wasHoming)
            return; // e-stopped meanwhile
        current_.reset();
        dropNext();
        if (r.stopped) {
            if (state() != LoopState::EStopped)
                setState(LoopState::EStopped,
                         tr("E-STOP: the move was stopped; clear the cell, then "
                            "Re-arm"));
        } else {
            setState(LoopState::Faulted, tr("the arm failed: %1").arg(r.error));
        }
        return;
    }
    if (homing_) {
        homing_ = false;
        homeMotionS_ += env_->moveSeconds(r);        // counted in the next cycle
        goHome(afterHome_, afterHomeMessage_, true); // there now: what was to follow
        return;
    }
    if (!current_)
        return;
    current_->timing.motionS += env_->moveSeconds(r);
    stepDone(runs_[runIndex_].last);
    if (++runIndex_ < runs_.size()) {
        if (pauseRequested_) {
            pauseRequested_ = false;
            const StepKind kind = current_->plan.steps[runs_[runIndex_ - 1].last].kind;
            setState(LoopState::Paused,
                     tr("paused after '%1'; Start resumes")
                         .arg(QString::fromStdString(said("Step", stepName(kind)))));
            return;
        }
        sendRun();
        return;
    }
    finishCycle();
}

SortingLoop::Judged SortingLoop::judgeFrom(const Target& t, const CycleOutcome& world,
                                           const std::vector<Detection>& detections) const {
    CycleRules rules;
    rules.maxAttempts = config_.maxAttempts;
    rules.learnGraspHeight = config_.learnGraspHeight;
    rules.matchRadiusMm = config_.matchRadiusMm;
    // The environment's truth where it has one; otherwise the frame.
    Judged j;
    j.verdict = judgeCycle(t.detection.tableMm.head<2>(), t.attempt, t.heightOffsetMm,
                           graspHeightCorrectionMm_, env_->stillOnTable(t.fruitId, world),
                           detections, rules);
    if (j.verdict.kind == CycleVerdict::Kind::TryAgain)
        j.notRetried = env_->missedGraspNote();
    return j;
}

void SortingLoop::settle(const Target& t, const Judged& j,
                         const std::vector<Detection>& detections) {
    // What the verdict changes before the next target is chosen.
    const Eigen::Vector2d at = t.detection.tableMm.head<2>();
    const CycleVerdict& v = j.verdict;
    switch (v.kind) {
    case CycleVerdict::Kind::Held:
        if (v.learnedCorrectionMm) {
            graspHeightCorrectionMm_ = *v.learnedCorrectionMm;
            {
                QMutexLocker lock(&statsMutex_);
                stats_.graspHeightCorrectionMm = graspHeightCorrectionMm_;
            }
            log(LogLevel::Info, tr("grasp height correction now %1 mm (the retry "
                                   "at that height held the fruit)")
                                    .arg(graspHeightCorrectionMm_, 0, 'f', 1));
        }
        return;
    case CycleVerdict::Kind::TryAgain: {
        if (!j.notRetried.isEmpty()) {
            log(LogLevel::Error, tr("the grasp missed the fruit at (%1, %2) mm; %3")
                                     .arg(at.x(), 0, 'f', 1)
                                     .arg(at.y(), 0, 'f', 1)
                                     .arg(j.notRetried));
            haltReason_ = j.notRetried;
            return;
        }
        Target again = t;
        if (v.seenAt >= 0) // where the fruit is now (a jaw may have pushed it)
            again.detection = detections[std::size_t(v.seenAt)];
        again.timing = CycleTiming{};
        retry_ = again;
        log(LogLevel::Warning, tr("the grasp missed the fruit at (%1, %2) mm; trying "
                                  "again")
                                   .arg(at.x(), 0, 'f', 1)
                                   .arg(at.y(), 0, 'f', 1));
        return;
    }
    case CycleVerdict::Kind::GiveUp:
        picker_.giveUp(at);
        return;
    }
}

void SortingLoop::record(const Target& t, const Judged& j, const CycleOutcome& world) {
    // The cycle is over: its time counts, and a test that ended with it is reported.
    const CycleVerdict& v = j.verdict;
    {
        QMutexLocker lock(&statsMutex_);
        stats_.addAttempt(t.timing, t.attempt, v.kind == CycleVerdict::Kind::Held);
    }
    switch (v.kind) {
    case CycleVerdict::Kind::Held:
        finishTest(t, true, world.releasedBin, {});
        return;
    case CycleVerdict::Kind::TryAgain:
        if (!j.notRetried.isEmpty())
            finishTest(t, false, -1, "not retried: " + j.notRetried.toStdString());
        else
            emit statisticsChanged(statistics());
        return;
    case CycleVerdict::Kind::GiveUp:
        finishTest(t, false, -1, v.reason);
        return;
    }
}

void SortingLoop::verify(const std::vector<Detection>& detections) {
    if (!pending_)
        return;
    const Pending p = std::move(*pending_);
    pending_.reset();
    const Judged j = judgeFrom(p.target, p.world, detections);
    settle(p.target, j, detections);
    record(p.target, j, p.world);
}

void SortingLoop::recordLeftFlagged() {
    for (const CycleReport& r : leftFlagged_.releaseAll())
        emit testRecorded(r);
}

CycleReport SortingLoop::finishTest(const Target& t, bool grasped, int bin,
                                    const std::string& reason, bool final) {
    CycleReport r;
    r.fruitId = t.fruitId;
    r.trueGrade = t.trueGrade;
    r.trueDiameterMm = t.trueDiameterMm;
    r.grade = t.detection.grade;
    r.diameterMm = t.detection.diameterMm;
    r.sensorAreaMm2 = t.detection.sensorAreaMm2;
    r.flattening = t.detection.flattening;
    r.hueDeg = t.detection.hueDeg;
    r.chroma = t.detection.chroma;
    r.fruitColourShare = t.detection.fruitColourShare;
    r.colourMeasured = t.detection.colour.measured;
    r.stage = int(t.detection.colour.stage);
    r.cci = t.detection.colour.cci;
    r.skinHueDeg = t.detection.colour.hueDeg;
    r.trueColourKnown = t.trueColourKnown;
    r.trueStage = t.trueStage;
    r.thumbnailJpeg = t.thumbnailJpeg;
    r.tableMm = t.detection.tableMm;
    r.attempt = t.attempt;
    r.positioned = t.positionedWell;
    r.grasped = grasped;
    // Counted by bin: where the fruit belongs (simulation; where it was sent when it belongs
    // nowhere) or where it was sent (hardware).
    const bool truth = env_->knowsTruth();
    r.countedBin = truth && t.trueBin >= 0 ? t.trueBin : t.bin;
    r.bin = grasped ? bin : -1;
    r.trueBin = truth ? t.trueBin : -1;
    r.simulated = truth;
    r.sorted = grasped && (truth ? bin >= 0 && bin == t.trueBin : true);
    r.classified = truth ? t.detection.grade == t.trueGrade : true;
    r.flagged = !grasped && t.detection.flags != kFlagNone;
    r.unreachable = !grasped && t.unreachable;
    r.reason = reason;
    r.endedMsUtc = QDateTime::currentMSecsSinceEpoch();
    r.timing = t.timing;
    r.cycleTimeS = t.timing.cycleS();
    SortStatistics copy;
    {
        QMutexLocker lock(&statsMutex_);
        stats_.addTest(r);
        copy = stats_;
    }
    if (!grasped)
        log(LogLevel::Warning, tr("fruit at (%1, %2) mm left: %3")
                                   .arg(r.tableMm.x(), 0, 'f', 1)
                                   .arg(r.tableMm.y(), 0, 'f', 1)
                                   .arg(QString::fromStdString(reason)));
    emit cycleFinished(r);
    if (final)
        emit testRecorded(r);
    emit statisticsChanged(copy);
    return r;
}

void SortingLoop::dropNext() {
    // A target chosen for a cycle that will not follow: a fruit to be tried again stays one.
    if (next_ && next_->attempt > 1 && !retry_) {
        retry_ = std::move(*next_);
        retry_->attempt -= 1; // the attempt that failed: the one to come is counted again
    }
    next_.reset();
    after_ = After::Unknown;
}

void SortingLoop::resetCycle() {
    dropNext();
    current_.reset();
    pending_.reset();
    haltReason_.clear();
    judged_.reset();
    after_ = After::Unknown;
    homing_ = false;
    moveInFlight_ = false;
}

void SortingLoop::onServoState(ServoState s, const QString& message) {
    // A queued report from a controller the loop has since let go of (the old one's e-stop on a
    // switch of controllers, delivered with no sender once that one is gone) is not about the
    // arm it drives now.
    if (sender() != servos_)
        return;
    if (s == ServoState::Enabled && rearming_) {
        rearming_ = false;
        setState(LoopState::Idle, tr("re-armed"));
        return;
    }
    const LoopState ls = state();
    const bool running = ls == LoopState::Detecting || ls == LoopState::Picking ||
                         ls == LoopState::Placing || ls == LoopState::Homing ||
                         ls == LoopState::Paused;
    if (s == ServoState::EStopped && ls != LoopState::EStopped) {
        resetCycle();
        pauseRequested_ = stopRequested_ = singleStep_ = false;
        setState(LoopState::EStopped, tr("E-STOP: sorting stopped; clear the cell, then Re-arm"));
    } else if (s == ServoState::Faulted && running) {
        resetCycle();
        setState(LoopState::Faulted, tr("the arm faulted: %1").arg(message));
    }
}

} // namespace sorter
