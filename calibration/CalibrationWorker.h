// The calibration wizard's worker: it owns the camera the wizard calibrates (the simulation's
// board camera, a video, an image folder or the line's camera) and does the slow work in its
// thread: reading and board detection of each frame, the calibration (with progress, cancellable
// between rounds), the table pose and the undistorted preview. The application moves it to a
// thread; the wizard sends it requests and shows its answers.
#pragma once

#include "BoardDetector.h"
#include "BoardSpec.h"
#include "Calibrator.h"
#include "TablePose.h"
#include "Uncertainty.h"
#include "core/CameraModel.h"
#include "io/FrameSource.h"

#include <QObject>
#include <QString>

#include <atomic>
#include <memory>
#include <optional>

namespace sorter {

struct BoardFrame {
    cv::Mat grey; // full resolution; empty when the camera gave nothing (see error)
    BoardDetection detection;
    std::int64_t sequence = -1;
    // The board has not moved since the previous frame (its corners within kStillPx), or the
    // frame is a photograph (an image folder): a view safe to capture.
    bool still = false;
    QString error; // the camera's failure, with what to do
};

struct CalibrationJob {
    quint64 id = 1; // increasing per request: cancel(id) stops it, even while it waits its turn
    std::vector<CalibrationView> views;
    BoardSpec board;
    cv::Size imageSize;
    CalibrationOptions options;
};

struct CalibrationOutcome {
    bool ok = false, cancelled = false;
    QString error;
    CalibrationResult result;
    cv::Mat undistorted;        // the last frame seen, undistorted by the result (grey)
    UncertaintyMap uncertainty; // the projection uncertainty across the image (px)
};

struct TableJob {
    BoardSpec board;
    CameraModel calibrated; // the result applied to the nominal camera
    Eigen::Vector2d firstCornerMm = Eigen::Vector2d::Zero(); // where it lies, table frame
    CalibrationRecord record; // the result, for the uncertainty on the table (optional)
};

struct TableOutcome {
    BoardFrame frame;
    std::optional<TablePose> pose;
    QString error;
    UncertaintyMap uncertainty; // with the pose: in mm on the table too
};

class CalibrationWorker : public QObject {
    Q_OBJECT
  public:
    static constexpr double kStillPx = 1.0;

    // `source` is owned; it is opened on the first grab (and again after a failure). The line's
    // camera comes as a client of the cell's camera service, which may refuse it (the loop
    // sorts), saying so.
    explicit CalibrationWorker(std::unique_ptr<FrameSource> source, QObject* parent = nullptr);
    ~CalibrationWorker() override;

    // Fixed at construction: safe from any thread.
    const QString& sourceDescription() const { return description_; }
    bool simulated() const { return simulated_; }
    // From any thread: calibrations up to job `upTo` (all, by default) stop before their next
    // round, or do not start.
    void cancel(quint64 upTo = ~quint64(0)) { cancelledUpTo_.store(upTo); }

  public slots:
    void grab(const sorter::BoardSpec& board);
    void calibrate(const sorter::CalibrationJob& job);
    void findTable(const sorter::TableJob& job);

  public:
    // In the worker's thread: writes `record` to `path` atomically (its folder made on a first
    // save) and reads it back; answered by saved().
    void save(const CalibrationRecord& record, const QString& path);

  signals:
    void frameReady(const sorter::BoardFrame& frame);
    void progress(int round, int maxRounds);
    void calibrated(const sorter::CalibrationOutcome& outcome);
    void tableFound(const sorter::TableOutcome& outcome);
    // The file was written and reads back (error empty), or why not (nothing written then, or
    // the file as it was left, which does not read back).
    void saved(const QString& path, const QString& error);

  private:
    BoardFrame read(const BoardSpec& board);

    std::unique_ptr<FrameSource> source_;
    QString description_;
    bool simulated_ = false, photographs_ = false;
    std::atomic<quint64> cancelledUpTo_{0};
    Frame frame_;
    cv::Mat lastGrey_;
    std::vector<cv::Point2f> lastCorners_;
};

void registerCalibrationMetaTypes();

} // namespace sorter

Q_DECLARE_METATYPE(sorter::BoardSpec)
Q_DECLARE_METATYPE(sorter::BoardFrame)
Q_DECLARE_METATYPE(sorter::CalibrationJob)
Q_DECLARE_METATYPE(sorter::CalibrationOutcome)
Q_DECLARE_METATYPE(sorter::TableJob)
Q_DECLARE_METATYPE(sorter::TableOutcome)
