// The calibration worker: frames, calibration, table pose, in the worker's thread.
#include "CalibrationWorker.h"

#include "CaptureGuide.h"
#include "SimulatedBoardCamera.h"

#include "io/CalibrationFile.h"

#include <QDir>
#include <QFileInfo>

#include <opencv2/imgproc.hpp>

#include <cmath>

namespace sorter {

void registerCalibrationMetaTypes() {
    qRegisterMetaType<BoardSpec>();
    qRegisterMetaType<BoardFrame>();
    qRegisterMetaType<CalibrationJob>();
    qRegisterMetaType<CalibrationOutcome>();
    qRegisterMetaType<TableJob>();
    qRegisterMetaType<TableOutcome>();
}

CalibrationWorker::CalibrationWorker(std::unique_ptr<FrameSource> source, QObject* parent)
    : QObject(parent), source_(std::move(source)) {
    registerCalibrationMetaTypes();
    description_ = QString::fromStdString(source_->describe());
    simulated_ = dynamic_cast<SimulatedBoardCamera*>(source_.get()) != nullptr;
    photographs_ = dynamic_cast<ImageFolderSource*>(source_.get()) != nullptr;
}

CalibrationWorker::~CalibrationWorker() {
    source_->close(); // a video or folder; the shared line camera stays open for the loop
}

BoardFrame CalibrationWorker::read(const BoardSpec& board) {
    BoardFrame f;
    if (source_->state() != SourceState::Open && !source_->open()) {
        f.error = tr("camera: %1; check the device or path in Connection, or close whatever "
                     "else uses it")
                      .arg(QString::fromStdString(source_->message()));
        return f;
    }
    if (!source_->read(frame_)) {
        f.error = source_->state() == SourceState::EndOfStream
                      ? tr("the video has ended; it starts again from the first frame")
                      : tr("camera: %1").arg(QString::fromStdString(source_->message()));
        source_->close(); // reopened (a video from its start) on the next grab
        return f;
    }
    if (frame_.bgr.channels() == 3)
        cv::cvtColor(frame_.bgr, f.grey, cv::COLOR_BGR2GRAY);
    else
        f.grey = frame_.bgr.clone();
    f.sequence = frame_.sequence;
    f.detection =
        detectBoard(f.grey, board, photographs_ ? BoardSearch::batch() : BoardSearch::live());
    lastGrey_ = f.grey;
    if (f.detection.found) {
        double worst = photographs_ ? 0.0 : HUGE_VAL;
        if (!photographs_ && lastCorners_.size() == f.detection.corners.size()) {
            worst = 0;
            for (std::size_t i = 0; i < lastCorners_.size(); ++i)
                worst = std::max(worst, double(cv::norm(lastCorners_[i] - f.detection.corners[i])));
        }
        f.still = worst < kStillPx;
        lastCorners_ = f.detection.corners;
    } else {
        lastCorners_.clear();
    }
    return f;
}

void CalibrationWorker::grab(const BoardSpec& board) {
    if (auto* sim = dynamic_cast<SimulatedBoardCamera*>(source_.get()))
        sim->setBoard(board); // moving again, if it lay on the table
    emit frameReady(read(board));
}

void CalibrationWorker::calibrate(const CalibrationJob& job) {
    CalibrationOutcome out;
    const auto cancelled = [this, &job] { return cancelledUpTo_.load() >= job.id; };
    const Result<CalibrationResult> r = calibrateViews(
        job.views, job.board, job.imageSize, job.options, [this, &cancelled](int round, int max) {
            emit progress(round, max);
            return !cancelled();
        });
    if (!r) {
        out.cancelled = cancelled();
        out.error = QString::fromStdString(r.error());
        emit calibrated(out);
        return;
    }
    out.ok = true;
    out.result = r.value();
    out.uncertainty = projectionUncertainty(toRecord(out.result, job.board, ""));
    if (!lastGrey_.empty() && lastGrey_.size() == job.imageSize) {
        const CalibrationResult& c = out.result;
        const cv::Mat K = (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
        cv::Mat D(1, 5, CV_64F);
        for (int i = 0; i < 5; ++i)
            D.at<double>(i) = c.dist[std::size_t(i)];
        UndistortPreview(K, D, job.imageSize).apply(lastGrey_, out.undistorted);
    }
    emit progress(1, 1);
    emit calibrated(out);
}

void CalibrationWorker::findTable(const TableJob& job) {
    TableOutcome out;
    if (auto* sim = dynamic_cast<SimulatedBoardCamera*>(source_.get())) {
        sim->setBoard(job.board);
        sim->layOnTable(job.firstCornerMm);
    } else if (!photographs_ && source_->state() == SourceState::Open) {
        // A live camera queues a few frames: the board on the table is in the newest.
        for (int i = 0; i < 3; ++i)
            source_->read(frame_);
    }
    lastCorners_.clear();
    out.frame = read(job.board);
    if (!out.frame.error.isEmpty()) {
        out.error = out.frame.error;
    } else if (!out.frame.detection.found) {
        out.error =
            tr("No board on the table: %1").arg(QString::fromStdString(out.frame.detection.reason));
    } else {
        const Result<TablePose> pose =
            estimateTablePose(job.calibrated, job.board, out.frame.detection.corners,
                              Eigen::Vector3d(job.firstCornerMm.x(), job.firstCornerMm.y(), 0));
        if (pose) {
            out.pose = pose.value();
            CalibrationRecord withPose = job.record;
            withPose.hasTablePose = true;
            withPose.T_cam_table = pose->T_cam_table;
            out.uncertainty = projectionUncertainty(withPose);
        } else
            out.error = QString::fromStdString(pose.error());
    }
    emit tableFound(out);
}

void CalibrationWorker::save(const CalibrationRecord& record, const QString& path) {
    QDir().mkpath(QFileInfo(path).absolutePath()); // the app's data folder on a first save
    if (const std::string e = saveCalibration(record, path.toStdString()); !e.empty()) {
        emit saved(path, tr("Not saved: %1").arg(QString::fromStdString(e)));
        return;
    }
    const Result<CalibrationRecord> back = loadCalibration(path.toStdString());
    emit saved(
        path,
        back
            ? QString()
            : tr("Saved, but it does not read back: %1").arg(QString::fromStdString(back.error())));
}

} // namespace sorter
